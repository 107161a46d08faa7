//! Unit tests of the configuration checks and the refused requests.

use super::*;

#[test]
fn cfg_clear_forgets_the_configuration() {
    let t0 = Instant::now();
    let (mut s, mut out) = registered(t0, OpMode::Nrt);
    let send = |s: &mut Slave, out: &mut Outbox, p: Pdu| {
        out.datagrams.clear();
        s.handle(&p.encode(), MASTER, t0, out);
        Pdu::decode(&out.datagrams[0].1).unwrap()
    };
    let ack = |seq| Pdu::RspAck {
        resp_seq_id: seq,
        sender: 0,
    };
    let res = Pdu::CfgTimeRes {
        pdu_seq_id: 1,
        receiver: 0,
        numerator: 1,
        denominator: 1000,
    };
    assert_eq!(send(&mut s, &mut out, res), ack(1));
    assert_eq!(
        send(
            &mut s,
            &mut out,
            Pdu::CfgClear {
                pdu_seq_id: 2,
                receiver: 0
            }
        ),
        ack(2)
    );
    // after CFG_clear the slave expects the STC_register's id + 1 again, and has no
    // time resolution any more
    let prepare = Pdu::StcPrepare {
        pdu_seq_id: 1,
        receiver: 0,
        state_id: State::Configuration as u8,
    };
    assert_eq!(
        send(&mut s, &mut out, prepare),
        Pdu::RspNack {
            resp_seq_id: 1,
            sender: 0,
            exp_seq_id: 2,
            error_code: ErrorCode::IncompleteConfigTimeResolution as u16
        }
    );
}

#[test]
fn requests_the_slave_cannot_carry_out_are_refused_with_their_codes() {
    let mut r = Session::new(OpMode::Nrt);
    let refused = |r: &mut Session, p: &dyn Fn(u16, u8) -> Pdu, code: ErrorCode| {
        let seq = r.seq;
        assert_eq!(r.req(p), nack(0, seq, seq + 1, code), "request {seq}");
    };
    // an input fed from another type than its own, although that type is supported
    refused(
        &mut r,
        &|q, _| Pdu::CfgInput {
            pdu_seq_id: q,
            receiver: 0,
            data_id: 3,
            pos: 0,
            target_vr: 1,
            source_data_type: DataType::Int32 as u8,
        },
        ErrorCode::InvalidSourceDataType,
    );
    // an input configured as an output
    refused(
        &mut r,
        &|q, _| Pdu::CfgOutput {
            pdu_seq_id: q,
            receiver: 0,
            data_id: 1,
            pos: 0,
            source_vr: 1,
        },
        ErrorCode::InvalidValueReference,
    );
    // an operating mode the slave does not offer (NRT only), and HRT even where offered
    for (modes, asked) in [
        (vec![OpMode::Nrt], OpMode::Srt),
        (vec![OpMode::Nrt, OpMode::Hrt], OpMode::Hrt),
    ] {
        let mut d = desc();
        d.op_modes = modes;
        let mut s = Slave::new(SlaveSettings::new(d, 9), Instant::now());
        let mut out = Outbox::default();
        let reg = Pdu::StcRegister {
            pdu_seq_id: 0,
            receiver: 0,
            state_id: 0,
            slave_uuid: *b"unit-test-slave!",
            op_mode: asked as u8,
            major_version: 1,
            minor_version: 0,
        };
        s.handle(&reg.encode(), MASTER, Instant::now(), &mut out);
        assert_eq!(
            Pdu::decode(&out.datagrams[0].1).unwrap(),
            nack(0, 0, 0, ErrorCode::InvalidOpMode),
            "{asked:?}"
        );
        assert_eq!(s.master(), None);
    }
}

/// STC_register of another DCP major version is refused with INVALID_MAJOR_VERSION and
/// leaves the slave unregistered; version 1 then registers.
#[test]
fn a_register_of_another_major_version_is_refused_by_its_code() {
    let t0 = Instant::now();
    let mut s = Slave::new(SlaveSettings::new(desc(), 9), t0);
    let mut out = Outbox::default();
    let reg = |major| Pdu::StcRegister {
        pdu_seq_id: 3,
        receiver: 0,
        state_id: 0,
        slave_uuid: *b"unit-test-slave!",
        op_mode: OpMode::Nrt as u8,
        major_version: major,
        minor_version: 0,
    };
    s.handle(&reg(2).encode(), MASTER, t0, &mut out);
    assert_eq!(
        Pdu::decode(&out.datagrams[0].1).unwrap(),
        nack(0, 3, 0, ErrorCode::InvalidMajorVersion)
    );
    assert_eq!((s.master(), s.state()), (None, State::Alive));
    out.datagrams.clear();
    s.handle(&reg(1).encode(), MASTER, t0, &mut out);
    assert_eq!(s.state(), State::Configuration);
}

/// STC_run at a negative time is refused with INVALID_START_TIME, the slave staying
/// CONFIGURED; the same request at time 0 then runs.
#[test]
fn a_run_at_a_negative_time_is_refused_by_its_code() {
    let t0 = Instant::now();
    let (mut s, mut out) = registered(t0, OpMode::Nrt);
    let mut seq = 1u16;
    let mut ask = |s: &mut Slave, out: &mut Outbox, p: &dyn Fn(u16, u8) -> Pdu| {
        out.datagrams.clear();
        s.handle(&p(seq, s.state() as u8).encode(), MASTER, t0, out);
        let reply = Pdu::decode(&out.datagrams[0].1).unwrap();
        seq += 1;
        reply
    };
    let ack = |seq| Pdu::RspAck {
        resp_seq_id: seq,
        sender: 0,
    };
    assert_eq!(
        ask(&mut s, &mut out, &|q, _| Pdu::CfgTimeRes {
            pdu_seq_id: q,
            receiver: 0,
            numerator: 1,
            denominator: 1000,
        }),
        ack(1)
    );
    assert_eq!(
        ask(&mut s, &mut out, &|q, st| Pdu::StcPrepare {
            pdu_seq_id: q,
            receiver: 0,
            state_id: st,
        }),
        ack(2)
    );
    assert_eq!(
        ask(&mut s, &mut out, &|q, st| Pdu::StcConfigure {
            pdu_seq_id: q,
            receiver: 0,
            state_id: st,
        }),
        ack(3)
    );
    assert_eq!(s.state(), State::Configured);
    let run = |time: i64| {
        move |q, st| Pdu::StcRun {
            pdu_seq_id: q,
            receiver: 0,
            state_id: st,
            time,
        }
    };
    assert_eq!(
        ask(&mut s, &mut out, &run(-1)),
        nack(0, 4, 5, ErrorCode::InvalidStartTime)
    );
    assert_eq!(s.state(), State::Configured);
    assert_eq!(ask(&mut s, &mut out, &run(0)), ack(5));
}

#[test]
fn an_output_lives_at_one_place_and_that_place_may_be_configured_again() {
    let mut r = Session::new(OpMode::Nrt);
    let output = |data_id: u16, pos: u16| {
        move |q, _| Pdu::CfgOutput {
            pdu_seq_id: q,
            receiver: 0,
            data_id,
            pos,
            source_vr: 2,
        }
    };
    r.ack(output(1, 0));
    // the same place again (a master that reconfigures): taken
    r.ack(output(1, 0));
    // the same output at another place, of this data id or another: refused
    for (data_id, pos) in [(1, 1), (2, 0)] {
        let seq = r.seq;
        assert_eq!(
            r.req(output(data_id, pos)),
            nack(0, seq, seq + 1, ErrorCode::InvalidValueReference),
            "({data_id}, {pos})"
        );
    }
}

#[test]
fn tunable_parameters_live_at_one_place_each() {
    let t = Instant::now();
    let mut d = desc_tunable();
    for v in d.variables.iter_mut().filter(|v| v.vr == 21) {
        v.tunable = true;
    }
    let (s, out) = registered_with(d, t, OpMode::Nrt);
    let mut r = Session { s, out, seq: 1, t };
    let tunable = |pos: u16, vr: u64| {
        move |q, _| Pdu::CfgTunableParameter {
            pdu_seq_id: q,
            receiver: 0,
            param_id: 0,
            pos,
            parameter_vr: vr,
            source_data_type: DataType::Float64 as u8,
        }
    };
    // two parameters at two places; the first's place again
    r.ack(tunable(0, 20));
    r.ack(tunable(1, 21));
    r.ack(tunable(0, 20));
    // a parameter at a second place: refused
    let seq = r.seq;
    assert_eq!(
        r.req(tunable(2, 20)),
        nack(0, seq, seq + 1, ErrorCode::InvalidValueReference)
    );
}
