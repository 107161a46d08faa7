//! Unit tests of the data sequence: inputs, tunable parameters and outputs.

use super::*;

#[test]
fn data_sequence_ids_compare_with_wrap_around() {
    assert!(newer(1, 0) && newer(0, 65_535) && newer(0x7FFF, 0));
    assert!(!newer(0, 0) && !newer(65_535, 0) && !newer(0x8000, 0));
}

#[test]
fn input_data_is_taken_when_new_configured_and_well_formed_and_counted_otherwise() {
    let mut r = Session::new(OpMode::Nrt);
    let count = |r: &Session| {
        let c = r.s.counters();
        (c.foreign, c.malformed, c.stale_data, c.refused)
    };
    let x = |v: f64| v.to_le_bytes().to_vec();
    // a data id nobody configured
    r.data(0, 3, x(1.0));
    assert_eq!(count(&r), (0, 1, 0, 0));
    r.configure();
    r.data(0, 5, x(1.0));
    assert_eq!(count(&r), (0, 2, 0, 0), "data id 5 is not an input");
    r.data(10, 3, x(0.75));
    assert_eq!(r.s.value(1), Some(0.75));
    assert_eq!(count(&r), (0, 2, 0, 0));
    // the same sequence id again, and an older one: stale, the value stays
    r.data(10, 3, x(2.0));
    r.data(9, 3, x(3.0));
    assert_eq!(count(&r), (0, 2, 2, 0));
    assert_eq!(r.s.value(1), Some(0.75));
    // a payload of the wrong length: malformed, the value stays, and the id is not
    // taken as seen (the next well-formed PDU of that id is new)
    r.data(11, 3, vec![0; 4]);
    assert_eq!(count(&r), (0, 3, 2, 0));
    assert_eq!(r.s.value(1), Some(0.75));
    r.data(11, 3, x(-0.5));
    assert_eq!(r.s.value(1), Some(-0.5));
    // after STC_stop the slave takes no input
    r.ack(|q, st| Pdu::StcStop {
        pdu_seq_id: q,
        receiver: 0,
        state_id: st,
    });
    assert_eq!(r.s.state(), State::Stopped);
    r.data(12, 3, x(5.0));
    assert_eq!(count(&r), (0, 4, 2, 0));
    assert_eq!(r.s.value(1), Some(-0.5));
}

#[test]
fn data_sequence_gaps_count_toward_max_consec_missed_pdus_and_duplicates_never_do() {
    let x = |v: f64| v.to_le_bytes().to_vec();
    let mut r = Session::new(OpMode::Nrt);
    let u =
        r.s.settings
            .description
            .variables
            .iter()
            .position(|v| v.name == "u");
    r.s.settings.description.variables[u.unwrap()].max_consec_missed_pdus = Some(2);
    r.configure();
    // the wrap 65535 -> 0 is no gap; duplicates and older ids are dropped, no fault
    for seq in [65534u16, 65535, 0, 0, 65535, 1, 1] {
        r.data(seq, 3, x(f64::from(seq)));
    }
    assert_eq!(r.s.value(1), Some(1.0));
    let c = r.s.counters();
    assert_eq!((c.stale_data, c.missed_data), (3, 0));
    assert_eq!(r.s.state(), State::Configured);
    // two missing (1 -> 4): within the limit of 2, taken
    r.data(4, 3, x(4.0));
    assert_eq!(r.s.value(1), Some(4.0));
    assert_eq!(r.s.counters().missed_data, 2);
    assert_eq!(r.s.state(), State::Configured);
    // three missing (4 -> 8): the error state, the PDU not taken, a fault event
    r.out.datagrams.clear();
    let p = Pdu::DatInputOutput {
        pdu_seq_id: 8,
        data_id: 3,
        payload: x(8.0),
    };
    let ev = r.s.handle(&p.encode(), MASTER, r.t, &mut r.out);
    let Some(Event::Fault { code, cause }) = ev else {
        panic!("{ev:?}");
    };
    assert_eq!(code, ErrorCode::ProtocolErrorGeneric);
    assert!(
        cause.contains("3 consecutive input PDUs of data id 3 missing (maxConsecMissedPdus 2)"),
        "{cause}"
    );
    assert_eq!(r.s.value(1), Some(4.0));
    assert_eq!(r.s.state(), State::ErrorResolved);
    assert_eq!(r.s.counters().missed_data, 5);
    // without a limit a gap is only counted
    let mut r = Session::new(OpMode::Nrt);
    r.configure();
    r.data(0, 3, x(1.0));
    r.data(1000, 3, x(2.0));
    assert_eq!(r.s.value(1), Some(2.0));
    assert_eq!(r.s.counters().missed_data, 999);
    assert_eq!(r.s.state(), State::Configured);
}

#[test]
fn each_output_leaves_in_the_scope_it_was_configured_for() {
    let mut r = Session::new(OpMode::Nrt);
    r.configure();
    // initialisation: STC_initialize, the application's initial outputs, STC_send_outputs
    r.ack(|q, st| Pdu::StcInitialize {
        pdu_seq_id: q,
        receiver: 0,
        state_id: st,
    });
    r.s.initialized(&mut r.out);
    assert_eq!(r.s.state(), State::Initialized);
    r.send_outputs();
    assert_eq!(r.sent_data_ids(), vec![1], "the Initialization-only output");
    assert_eq!(r.s.state(), State::Configured);
    // run: STC_run twice, a step with fresh input, then STC_send_outputs
    r.run();
    assert_eq!(r.s.state(), State::Running);
    r.data(0, 3, 1.0f64.to_le_bytes().to_vec());
    r.ack(|q, st| Pdu::StcDoStep {
        pdu_seq_id: q,
        receiver: 0,
        state_id: st,
        steps: 1,
    });
    r.s.step_done(&mut r.out);
    assert_eq!(r.s.state(), State::Computed);
    r.send_outputs();
    assert_eq!(r.sent_data_ids(), vec![2], "the Run-only output");
    assert_eq!(r.s.state(), State::Running);
}

#[test]
fn tunable_parameters_are_checked_when_configured_and_taken_from_dat_parameter() {
    use crate::pdu::Ipv4Endpoint;
    let t = Instant::now();
    let (s, out) = registered_with(desc_tunable(), t, OpMode::Nrt);
    let mut m = Session { s, out, seq: 1, t };
    let code = |p: Pdu| match p {
        Pdu::RspNack { error_code, .. } => ErrorCode::from_repr(error_code),
        other => panic!("not a refusal: {other:?}"),
    };
    let tunable = |vr: u64, pos: u16, t: DataType| {
        move |q, _| Pdu::CfgTunableParameter {
            pdu_seq_id: q,
            receiver: 0,
            param_id: 4,
            pos,
            parameter_vr: vr,
            source_data_type: t as u8,
        }
    };
    let f64t = DataType::Float64;
    // only a parameter the description declares tunable, as its own type
    assert_eq!(
        code(m.req(tunable(21, 0, f64t))),
        Some(ErrorCode::InvalidValueReference)
    );
    assert_eq!(
        code(m.req(tunable(1, 0, f64t))),
        Some(ErrorCode::InvalidValueReference)
    );
    assert_eq!(
        code(m.req(tunable(99, 0, f64t))),
        Some(ErrorCode::InvalidValueReference)
    );
    assert_eq!(
        code(m.req(tunable(20, 0, DataType::Float32))),
        Some(ErrorCode::InvalidSourceDataType)
    );
    // at position 1 of param id 4: a gap before it, and no network information yet
    m.ack(tunable(20, 1, f64t));
    m.ack(|q, _| Pdu::CfgTimeRes {
        pdu_seq_id: q,
        receiver: 0,
        numerator: 1,
        denominator: 1000,
    });
    let prepare = |q, st| Pdu::StcPrepare {
        pdu_seq_id: q,
        receiver: 0,
        state_id: st,
    };
    assert_eq!(
        code(m.req(prepare)),
        Some(ErrorCode::IncompleteConfigGapTunablePos)
    );
    // each parameter at one place: k cannot also be at position 0
    assert_eq!(
        code(m.req(tunable(20, 0, f64t))),
        Some(ErrorCode::InvalidValueReference)
    );
    m.ack(|q, _| Pdu::CfgClear {
        pdu_seq_id: q,
        receiver: 0,
    });
    m.ack(|q, _| Pdu::CfgTimeRes {
        pdu_seq_id: q,
        receiver: 0,
        numerator: 1,
        denominator: 1000,
    });
    m.ack(tunable(20, 0, f64t));
    assert_eq!(
        code(m.req(prepare)),
        Some(ErrorCode::IncompleteConfigNwInfoTunable)
    );
    let net = |port: u16, protocol: u8| {
        move |q, _| Pdu::CfgParamNetworkInformation {
            pdu_seq_id: q,
            receiver: 0,
            param_id: 4,
            endpoint: Ipv4Endpoint::new(
                protocol,
                SocketAddrV4::new(std::net::Ipv4Addr::LOCALHOST, port),
            ),
        }
    };
    // a port the description does not offer for DAT_parameter, another transport
    assert_eq!(
        code(m.req(net(31, 0))),
        Some(ErrorCode::InvalidNetworkInformation)
    );
    assert_eq!(
        code(m.req(net(9, 1))),
        Some(ErrorCode::InvalidTransportProtocol)
    );
    // an offered port the I/O layer cannot open is refused as well (`handle` opens none)
    assert_eq!(
        code(m.req(net(30, 0))),
        Some(ErrorCode::InvalidNetworkInformation)
    );
    m.ack(net(9, 0));
    assert_eq!(
        m.s.value(20),
        Some(1.0),
        "the start value until a DAT_parameter"
    );
    m.configure();
    let param = |m: &mut Session, seq: u16, id: u16, x: f64| {
        let p = Pdu::DatParameter {
            pdu_seq_id: seq,
            param_id: id,
            payload: x.to_le_bytes().to_vec(),
        };
        m.s.handle(&p.encode(), MASTER, m.t, &mut m.out);
    };
    let before = m.s.counters();
    param(&mut m, 0, 4, 2.5);
    assert_eq!(m.s.value(20), Some(2.5), "taken at once in CONFIGURED");
    // a duplicate and an older PDU are dropped and counted, never applied
    param(&mut m, 0, 4, 7.0);
    param(&mut m, 65_535, 4, 7.0);
    assert_eq!(m.s.value(20), Some(2.5));
    // another param id, a payload of the wrong length: dropped as malformed
    param(&mut m, 1, 5, 7.0);
    let short = Pdu::DatParameter {
        pdu_seq_id: 1,
        param_id: 4,
        payload: vec![0; 4],
    };
    m.s.handle(&short.encode(), MASTER, m.t, &mut m.out);
    // from a stranger: dropped as foreign
    let stranger = SocketAddrV4::new(std::net::Ipv4Addr::LOCALHOST, 5001);
    let p = Pdu::DatParameter {
        pdu_seq_id: 1,
        param_id: 4,
        payload: 9.0f64.to_le_bytes().to_vec(),
    };
    m.s.handle(&p.encode(), stranger, m.t, &mut m.out);
    assert_eq!(m.s.value(20), Some(2.5));
    let c = m.s.counters();
    assert_eq!(
        (
            c.stale_data - before.stale_data,
            c.malformed - before.malformed,
            c.foreign - before.foreign
        ),
        (2, 2, 1)
    );
    // two PDUs missing (ids 1 and 2) is within maxConsecMissedPdus: taken, gap counted
    param(&mut m, 3, 4, 3.5);
    assert_eq!(m.s.value(20), Some(3.5));
    assert_eq!(m.s.counters().missed_data - before.missed_data, 2);
    assert_eq!(m.s.state(), State::Configured);
    // three missing in a row: the slave's error state, and the value is not taken
    m.out.datagrams.clear();
    param(&mut m, 7, 4, 4.5);
    assert_eq!(m.s.state(), State::ErrorResolved);
    assert_eq!(m.s.value(20), Some(3.5));
}

#[test]
fn a_tunable_parameter_on_an_offered_port_is_received_there() {
    use crate::pdu::Ipv4Endpoint;
    let t = Instant::now();
    let (s, out) = registered_with(desc_tunable(), t, OpMode::Nrt);
    let mut m = Session { s, out, seq: 1, t };
    let mut opened = Vec::new();
    let p = Pdu::CfgTunableParameter {
        pdu_seq_id: 1,
        receiver: 0,
        param_id: 0,
        pos: 0,
        parameter_vr: 20,
        source_data_type: DataType::Float64 as u8,
    };
    m.s.handle_binding(&p.encode(), MASTER, t, &mut m.out, &mut |port| {
        opened.push(port);
        true
    });
    let p = Pdu::CfgParamNetworkInformation {
        pdu_seq_id: 2,
        receiver: 0,
        param_id: 0,
        endpoint: Ipv4Endpoint::new(0, SocketAddrV4::new(std::net::Ipv4Addr::LOCALHOST, 30)),
    };
    m.out.datagrams.clear();
    m.s.handle_binding(&p.encode(), MASTER, t, &mut m.out, &mut |port| {
        opened.push(port);
        true
    });
    assert_eq!(
        Pdu::decode(&m.out.datagrams[0].1).unwrap(),
        Pdu::RspAck {
            resp_seq_id: 2,
            sender: 0
        }
    );
    assert_eq!(opened, [30]);
    assert_eq!(m.s.data_ports(), [30]);
}

#[test]
fn a_port_open_for_inputs_takes_the_tunable_parameters_without_a_second_bind() {
    use crate::pdu::Ipv4Endpoint;
    let t = Instant::now();
    let mut d = desc_tunable();
    d.udp.as_mut().unwrap().data_ports = vec![(30, 30)];
    let (s, out) = registered_with(d, t, OpMode::Nrt);
    let mut m = Session { s, out, seq: 1, t };
    // a port binds once, as a socket does (a second bind of it fails: in use)
    let mut opened: Vec<u16> = Vec::new();
    let mut send = |m: &mut Session, p: Pdu| {
        m.out.datagrams.clear();
        m.s.handle_binding(&p.encode(), MASTER, t, &mut m.out, &mut |port| {
            let fresh = !opened.contains(&port);
            opened.push(port);
            fresh
        });
        Pdu::decode(&m.out.datagrams[0].1).unwrap()
    };
    let endpoint = Ipv4Endpoint::new(0, SocketAddrV4::new(std::net::Ipv4Addr::LOCALHOST, 30));
    let requests = [
        Pdu::CfgInput {
            pdu_seq_id: 1,
            receiver: 0,
            data_id: 3,
            pos: 0,
            target_vr: 1,
            source_data_type: DataType::Float64 as u8,
        },
        Pdu::CfgSourceNetworkInformation {
            pdu_seq_id: 2,
            receiver: 0,
            data_id: 3,
            endpoint,
        },
        Pdu::CfgTunableParameter {
            pdu_seq_id: 3,
            receiver: 0,
            param_id: 0,
            pos: 0,
            parameter_vr: 20,
            source_data_type: DataType::Float64 as u8,
        },
        Pdu::CfgParamNetworkInformation {
            pdu_seq_id: 4,
            receiver: 0,
            param_id: 0,
            endpoint,
        },
    ];
    for p in requests {
        let seq = p.request_header().unwrap().pdu_seq_id;
        assert_eq!(
            send(&mut m, p),
            Pdu::RspAck {
                resp_seq_id: seq,
                sender: 0
            },
            "request {seq}"
        );
    }
    assert_eq!(opened, [30], "bound once, for the inputs");
    assert_eq!(m.s.data_ports(), [30]);
}
