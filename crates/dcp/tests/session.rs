//! The master's protocol without sockets: its session (`dcp::master::Session`) against the
//! toy slave in memory (tests/memory), on the test's own clock. The whole NRT and SRT life
//! cycle, the configuration checks, the heartbeat, and the recovery rules under injected
//! faults; every timing is exact, so counts of resends and state queries are asserted
//! exactly. tests/loopback.rs keeps what needs real sockets (the socket driver, the
//! authenticated mode, ports the slave binds, several slaves behind one socket).

mod memory;

use dcp::master::{Binding, LinkError, MasterSettings, Operation, PARAMETER_COPIES};
use dcp::pdu::type_id::{
    DAT_INPUT_OUTPUT, NTF_STATE_CHANGED, STC_DEREGISTER, STC_INITIALIZE, STC_PREPARE, STC_RESET,
    STC_SEND_OUTPUTS, STC_STOP,
};
use dcp::udp::Faults;
use dcp::{DataType, ErrorCode, Event, OpMode, Pdu, SlaveDescription, SlaveSettings, State};
use memory::*;
use std::net::{Ipv4Addr, SocketAddrV4};
use std::time::Duration;

/// A counter that picks the `k`-th datagram (1 = first) of PDU type `ty`, or every one after
/// the `k - 1`-th with `every`.
fn pick(ty: u8, k: u32, every: bool) -> Filter {
    let mut seen = 0;
    Box::new(move |d: &[u8]| {
        if d[0] != ty {
            return false;
        }
        seen += 1;
        if every { seen >= k } else { seen == k }
    })
}

fn scripted(script: Script) -> Net<Toy> {
    let data = if script.data_port { SLAVE_DATA } else { SLAVE };
    let s = MasterSettings {
        slave_data_port: data.port(),
        ..quick()
    };
    Net::connected(Toy::new(script, |_| {}), s, &binding(1.0))
}

#[test]
fn an_nrt_run_from_register_to_deregister_is_exact_and_takes_no_time_lost() {
    let mut m = Net::connected(Toy::plain(), quick(), &binding(0.5));
    let t0 = m.now;
    assert_eq!(m.slave_state(), State::Configured);
    assert_eq!(m.initialize(&[0.0]).unwrap(), vec![0.0]);
    m.run(0).unwrap();
    assert_eq!(m.slave_state(), State::Running);
    assert_eq!(m.run_steps(200).unwrap(), expected(200, 0.5));
    m.stop().unwrap();
    m.deregister().unwrap();
    assert_eq!(m.slave_state(), State::Alive);
    // nothing lost, nothing waited for: the clock never moved
    assert_eq!(m.now, t0);
    let c = m.counters();
    assert_eq!(
        (c.resends, c.input_resends, c.state_polls, c.foreign),
        (0, 0, 0, 0),
        "{c:?}"
    );
    assert_eq!(m.peer.state(), State::Alive);
    assert_eq!(m.peer.counters().refused, 0);
    let steps = m
        .peer
        .events
        .iter()
        .filter(|e| matches!(e, Event::Step { steps: 2 }))
        .count();
    assert_eq!(steps, 200);
    assert_eq!(m.peer.events.first(), Some(&Event::Configure));
}

#[test]
fn loss_duplication_and_reordering_are_recovered_bit_for_bit() {
    for seed in [7, 8, 9, 10, 11] {
        let faults = Faults {
            loss: 0.10,
            duplicate: 0.05,
            reorder: 0.05,
            seed,
            ..Faults::none()
        };
        let s = MasterSettings {
            reply_timeout: Duration::from_millis(20),
            retries: 20,
            ..quick()
        };
        let mut m = Net::connected(Toy::plain().with_faults(faults), s, &binding(2.0));
        m.initialize(&[0.0]).unwrap();
        m.run(0).unwrap();
        assert_eq!(m.run_steps(200).unwrap(), expected(200, 2.0), "seed {seed}");
        let c = m.counters();
        assert!(
            c.resends > 10 && c.input_resends > 0,
            "faults were injected: {c:?}"
        );
        m.stop().unwrap();
        m.deregister().unwrap();
        let sc = m.peer.counters();
        assert!(sc.stale_data > 0 || sc.refused > 0, "{sc:?}");
    }
}

#[test]
fn configuration_errors_name_the_cause() {
    let desc = description(SLAVE.port());
    let fails = |s: MasterSettings, d: &SlaveDescription, b: &Binding| {
        Net::new(Toy::plain()).connect(s, d, b).unwrap_err()
    };
    let mut b = binding(1.0);
    b.outputs.push((99, DataType::Float64));
    let e = fails(quick(), &desc, &b);
    assert!(
        e.to_string().contains("no output with value reference 99"),
        "{e}"
    );
    // one of its outputs with the wrong type, and one of its inputs bound as an output
    for (vr, t) in [(Y, DataType::Float32), (U, DataType::Float64)] {
        let mut b = binding(1.0);
        b.outputs = vec![(vr, t)];
        assert_eq!(
            fails(quick(), &desc, &b).to_string(),
            format!(
                "configuration: the slave toy has no output with value reference {vr} of type {t:?}"
            )
        );
    }
    let s = MasterSettings {
        time_res: (1, 500),
        ..quick()
    };
    let e = fails(s, &desc, &binding(1.0));
    assert!(e.to_string().contains("time resolution 1/500"), "{e}");
    let s = MasterSettings {
        op_mode: OpMode::Hrt,
        ..quick()
    };
    let e = fails(s, &desc, &binding(1.0));
    assert!(
        e.to_string().contains("does not offer operating mode Hrt"),
        "{e}"
    );
    // the slave refuses a wrong uuid with INVALID_UUID; nothing registered, nothing to release:
    // the STC_register is all the slave heard
    let mut wrong = desc.clone();
    wrong.uuid = *b"fedcba9876543210";
    let mut net = Net::new(Toy::plain());
    assert_eq!(
        net.connect(quick(), &wrong, &binding(1.0)).unwrap_err(),
        LinkError::Refused {
            request: "STC_register".into(),
            code: ErrorCode::InvalidUuid
        }
    );
    assert_eq!(net.peer.heard.len(), 1);
    // a data port the description does not offer is refused by the slave; the master then
    // releases the registration: the slave is free for the next master
    let s = MasterSettings {
        slave_data_port: SLAVE.port() + 5,
        ..quick()
    };
    let mut net = Net::new(Toy::plain());
    assert_eq!(
        net.connect(s, &desc, &binding(1.0))
            .unwrap_err()
            .to_string(),
        "CFG_source_network_information refused by the slave: InvalidNetworkInformation (0x2007)"
    );
    assert_eq!(net.peer.state(), State::Alive);
    assert_eq!(net.peer.events.last(), Some(&Event::Reset));
}

#[test]
fn a_connection_that_timed_out_releases_the_slave_whatever_became_of_the_lost_request() {
    use dcp::pdu::type_id::CFG_TIME_RES;
    // CFG_time_res never reaches the slave: the master cannot know whether it was executed,
    // takes it as executed (its answer lost) and sends STC_deregister with the next id; the
    // slave expected that id's predecessor (INVALID_SEQUENCE_ID, naming it), so the release
    // is sent again with the id the slave named, and the slave is ALIVE
    let mut net = Net::new(Toy::new(
        Script {
            lose_in: Some(pick(CFG_TIME_RES, 1, true)),
            ..Script::default()
        },
        |_| {},
    ));
    let e = net
        .connect(quick(), &description(SLAVE.port()), &binding(1.0))
        .unwrap_err();
    assert!(
        matches!(&e, LinkError::Timeout { request, attempts: 4, .. } if request == "CFG_time_res"),
        "{e}"
    );
    assert_eq!(net.peer.state(), State::Alive);
    assert_eq!(
        net.peer.counters().refused,
        1,
        "the first release, for its id"
    );
    let deregisters = net.sent.iter().filter(|d| d[0] == STC_DEREGISTER).count();
    assert_eq!(deregisters, 2);
}

#[test]
fn a_binding_may_tune_only_what_the_slave_declares_tunable() {
    let b = Binding {
        tunables: vec![(K, DataType::Float64)],
        ..binding(0.5)
    };
    let mut net = Net::new(Mute::default());
    let e = net
        .connect(quick(), &description(SLAVE.port()), &b)
        .unwrap_err();
    assert!(
        e.to_string()
            .contains("no tunable parameter with value reference 3"),
        "{e}"
    );
    assert!(
        net.peer.heard.is_empty(),
        "nothing sent for a binding refused"
    );
}

#[test]
fn a_silent_slave_is_a_timeout_that_names_the_request_and_the_time_waited() {
    let s = MasterSettings {
        retries: 2,
        reply_timeout: Duration::from_millis(20),
        ..quick()
    };
    let mut net = Net::new(Mute::default());
    let t0 = net.now;
    let e = net
        .connect(s, &description(SLAVE.port()), &binding(1.0))
        .unwrap_err();
    assert_eq!(
        e,
        LinkError::Timeout {
            request: "STC_register".into(),
            attempts: 3,
            waited: Duration::from_millis(60),
        }
    );
    // three attempts, then the release (STC_deregister with the next id), twice at 20 ms
    assert_eq!(net.now - t0, Duration::from_millis(100));
    let got = &net.peer.heard;
    assert_eq!(got.len(), 5);
    assert!(got[..3].iter().all(|g| *g == got[0]));
    let Pdu::StcRegister { pdu_seq_id, .. } = Pdu::decode(&got[0]).unwrap() else {
        panic!("{:?}", Pdu::decode(&got[0]))
    };
    for g in &got[3..] {
        assert!(
            matches!(Pdu::decode(g).unwrap(), Pdu::StcDeregister { pdu_seq_id: id, state_id, .. }
                if id == pdu_seq_id.wrapping_add(1) && state_id == State::Configuration as u8),
            "{:?}",
            Pdu::decode(g)
        );
    }
}

#[test]
fn a_silent_master_trips_the_heartbeat_monitor_and_is_forgotten_only_after_the_limit() {
    let toy = Toy::new(Script::default(), |s| {
        s.forget_after = Duration::from_millis(1500)
    });
    let mut m = Net::connected(toy, quick(), &binding(1.0));
    m.initialize(&[0.0]).unwrap();
    m.run(0).unwrap();
    m.run_steps(5).unwrap();
    // silence: heartbeat 0.5 s in the description; the fault comes at 0.5 s and the master is
    // forgotten 1.5 s after it
    m.sleep(Duration::from_millis(499));
    assert_eq!(m.peer.state(), State::Running);
    m.sleep(Duration::from_millis(2));
    assert_eq!(m.peer.state(), State::ErrorResolved);
    let Some(Event::Fault { code, cause }) = m.peer.events.last().cloned() else {
        panic!("{:?}", m.peer.events.last())
    };
    assert_eq!(code, ErrorCode::ProtocolErrorHeartbeatMissed);
    assert!(cause.contains("no heartbeat (INF_state)"), "{cause}");
    m.sleep(Duration::from_millis(1497));
    assert_eq!(
        m.peer.state(),
        State::ErrorResolved,
        "not forgotten before the limit"
    );
    m.sleep(Duration::from_millis(4));
    assert_eq!(m.peer.state(), State::Alive);
    assert_eq!(m.peer.events.last(), Some(&Event::Reset));
    // the session, woken, finds the slave left it
    let e = m.step(&[1.0], 2).unwrap_err();
    assert!(e.to_string().contains("the slave is ALIVE"), "{e}");
}

/// The toy's description with a heartbeat of `ms` milliseconds.
fn heartbeat_ms(ms: u32) -> impl FnOnce(&mut SlaveSettings) {
    move |s: &mut SlaveSettings| {
        s.description.heartbeat = Some((ms, 1000));
        s.heartbeat_timeout = Some(Duration::from_millis(u64::from(ms)));
    }
}

#[test]
fn the_master_keeps_the_heartbeat_while_it_steps_and_without_it_the_slave_trips() {
    // a heartbeat of 150 ms and steps for 0.6 s: only INF_state counts, so the steps alone
    // do not hold the slave
    for (period, holds) in [(None, true), (Some(Duration::from_secs(10)), false)] {
        let mut desc = description(SLAVE.port());
        desc.heartbeat = Some((150, 1000));
        let s = MasterSettings {
            heartbeat_period: period,
            ..quick()
        };
        let mut m = Net::new(Toy::new(Script::default(), heartbeat_ms(150)));
        m.connect(s, &desc, &binding(1.0)).unwrap();
        let expected_period = period.unwrap_or(Duration::from_millis(75));
        assert_eq!(m.session().heartbeat_period(), Some(expected_period));
        m.initialize(&[0.0]).unwrap();
        m.run(0).unwrap();
        let t0 = m.now;
        let mut k = 0;
        let mut failed = None;
        while m.now - t0 < Duration::from_millis(600) {
            k += 1;
            if let Err(e) = m.step(&[k as f64], 2) {
                failed = Some(e);
                break;
            }
            m.sleep(Duration::from_millis(1));
        }
        if holds {
            assert!(failed.is_none(), "{failed:?}");
            // one every 75 ms of the 600 ms of steps (STC_register's INF_state at 0 ms)
            assert_eq!(m.counters().heartbeats, 7, "{:?}", m.counters());
            m.stop().unwrap();
            m.deregister().unwrap();
        } else {
            let e = failed.expect("the slave trips without heartbeats");
            assert!(e.to_string().contains("error state"), "{e}");
            // it tripped 150 ms after STC_register's last INF_state: about 150 steps in
            assert!((140..=152).contains(&k), "failed at step {k}");
            assert_eq!(
                m.query_error().unwrap(),
                ErrorCode::ProtocolErrorHeartbeatMissed
            );
            m.deregister().unwrap();
        }
        assert_eq!(m.peer.state(), State::Alive);
        let faults = m
            .peer
            .events
            .iter()
            .filter(|e| matches!(e, Event::Fault { .. }))
            .count();
        assert_eq!(faults, usize::from(!holds), "{:?}", m.peer.events);
    }
}

#[test]
fn after_a_fault_the_master_recovers_the_slave_the_standard_way() {
    let mut desc = description(SLAVE.port());
    desc.heartbeat = Some((50, 1000));
    let s = MasterSettings {
        heartbeat_period: Some(Duration::from_secs(10)),
        ..quick()
    };
    let mut m = Net::new(Toy::new(Script::default(), heartbeat_ms(50)));
    m.connect(s, &desc, &binding(1.0)).unwrap();
    m.initialize(&[0.0]).unwrap();
    m.run(0).unwrap();
    m.run_steps(3).unwrap();
    // the master pauses past the heartbeat limit: the slave trips, keeps the master, and
    // answers INF_state, INF_error, then STC_reset and STC_deregister
    m.sleep(Duration::from_millis(150));
    assert_eq!(m.heartbeat().unwrap(), State::ErrorResolved);
    assert_eq!(
        m.query_error().unwrap(),
        ErrorCode::ProtocolErrorHeartbeatMissed
    );
    m.deregister().unwrap();
    assert_eq!(m.slave_state(), State::Alive);
    assert_eq!(m.peer.state(), State::Alive);
    assert_eq!(
        m.peer.counters().refused,
        0,
        "nothing of the recovery was refused"
    );
    let kinds: Vec<&str> = m
        .peer
        .events
        .iter()
        .filter_map(|e| match e {
            Event::Fault { .. } => Some("fault"),
            Event::Reset => Some("reset"),
            _ => None,
        })
        .collect();
    // STC_reset, then STC_deregister: each a Reset for the application
    assert_eq!(kinds, ["fault", "reset", "reset"]);
}

#[test]
fn the_master_does_not_send_what_the_state_table_forbids() {
    let mut m = Net::connected(Toy::plain(), quick(), &binding(1.0));
    let sent = m.sent.len();
    // CONFIGURED: STC_do_step is not allowed before the run
    let e = m.step(&[1.0], 2).unwrap_err();
    assert!(
        matches!(&e, LinkError::NotAllowed { request, state: State::Configured, .. } if request == "STC_do_step"),
        "{e}"
    );
    assert!(e.to_string().contains("section 3.2.5"), "{e}");
    // what went out: the inputs and one INF_state to check the view of the state, no step
    let types: Vec<u8> = m.sent[sent..].iter().map(|d| d[0]).collect();
    assert_eq!(types, [DAT_INPUT_OUTPUT, dcp::pdu::type_id::INF_STATE]);
    m.initialize(&[0.0]).unwrap();
    m.run(0).unwrap();
    assert_eq!(m.run_steps(3).unwrap(), expected(3, 1.0));
    m.stop().unwrap();
    m.deregister().unwrap();
    assert_eq!(
        m.peer.counters().refused,
        0,
        "nothing was refused: the master did not send it"
    );
}

#[test]
fn one_operation_at_a_time() {
    let mut m = Net::connected(Toy::plain(), quick(), &binding(1.0));
    let now = m.now;
    let session = m.session();
    session.start(now, Operation::Heartbeat).unwrap();
    assert!(session.is_busy());
    let e = session.start(now, Operation::Stop).unwrap_err();
    assert!(
        e.to_string()
            .starts_with("Stop asked while another operation"),
        "{e}"
    );
    assert!(matches!(session.set_tunables(&[]), Err(LinkError::Busy(_))));
    // the heartbeat is waiting for its answer: handed the slave's reply, it ends
    let t = session.poll_transmit().unwrap();
    assert_eq!(t.to, SLAVE);
    assert!(session.poll_timeout().is_some());
    let back = m.peer.receive(now, MASTER, SLAVE, &t.bytes);
    let session = m.session();
    for s in back {
        session.handle_datagram(now, s.from, &s.bytes);
    }
    assert_eq!(
        session.poll_outcome(),
        Some(Ok(dcp::master::Outcome::State(State::Configured)))
    );
    assert_eq!(session.poll_outcome(), None, "taken once");
    assert!(!session.is_busy() && session.poll_timeout().is_none());
}

#[test]
fn a_socket_that_fails_ends_the_operation_with_its_error() {
    let mut m = Net::connected(Toy::plain(), quick(), &binding(1.0));
    let now = m.now;
    let session = m.session();
    session.start(now, Operation::Heartbeat).unwrap();
    let _ = session.poll_transmit().expect("the INF_state");
    let e = std::io::Error::new(std::io::ErrorKind::PermissionDenied, "sendto: denied");
    session.handle_io_error(now, &e);
    assert_eq!(
        session.poll_outcome(),
        Some(Err(LinkError::Io("sendto: denied".into()))),
        "at once, not after a reply timeout"
    );
    // the failure was reported once: the next operation runs
    assert_eq!(m.heartbeat().unwrap(), State::Configured);
}

#[test]
fn srt_the_slave_steps_on_its_own_clock_and_the_outputs_follow() {
    let s = MasterSettings {
        op_mode: OpMode::Srt,
        ..quick()
    };
    let mut m = Net::connected(Toy::plain(), s, &binding(1.0));
    m.initialize(&[0.0]).unwrap();
    m.run(0).unwrap();
    let t0 = m.now;
    let (mut fresh, mut last) = (0, 0.0);
    for k in 1..=100u32 {
        // the SRT exchange: inputs now, the newest outputs until the step's end, half-way
        // between two of the slave's ticks (every 2 ms from STC_run): one tick per window
        let until = t0 + Duration::from_micros(2000 * u64::from(k) + 1000);
        if let Some(out) = m.exchange(&[1.0], until).unwrap() {
            fresh += 1;
            assert!(out[0] > last, "y = integral of u dt grows with u = 1");
            last = out[0];
        }
        assert_eq!(m.now, until, "the exchange takes what comes until its end");
    }
    // y = t with u = k = 1: 0.002 per tick, 100 ticks
    assert_eq!(fresh, 100, "every window brought new outputs");
    assert!((last - 0.2).abs() < 1e-12, "y = {last}");
    // waiting for outputs returns each newer one once
    let soon = m.now + Duration::from_millis(500);
    let a = m.wait_outputs(soon).unwrap().expect("outputs within 0.5 s");
    let b = m.wait_outputs(soon).unwrap().expect("outputs within 0.5 s");
    assert!(a[0] >= last && b[0] > a[0], "{last} {a:?} {b:?}");
    assert!(
        (b[0] - a[0] - 0.002).abs() < 1e-12,
        "one tick apart: {a:?} {b:?}"
    );
    m.stop().unwrap();
    m.deregister().unwrap();
    let ticks: u32 = m
        .peer
        .events
        .iter()
        .filter_map(|e| match e {
            Event::Step { steps } => Some(*steps),
            _ => None,
        })
        .sum();
    // ticks of 1 ms, in steps of 2, for the 0.2 s of exchanges and the two waits
    assert!((200..=206).contains(&ticks), "{ticks} ticks");
}

#[test]
fn a_spoofed_sender_is_dropped_and_counted_by_the_slave() {
    let mut m = Net::connected(Toy::plain(), quick(), &binding(1.0));
    m.initialize(&[0.0]).unwrap();
    m.run(0).unwrap();
    // another address sends a stop and inputs
    let spoof = SocketAddrV4::new(Ipv4Addr::new(10, 0, 0, 9), 40_000);
    for seq in 0..20u16 {
        let stop = Pdu::StcStop {
            pdu_seq_id: seq,
            receiver: 1,
            state_id: State::Running as u8,
        };
        assert!(m.send_to_slave(spoof, &stop.encode()).is_empty());
        let dat = Pdu::DatInputOutput {
            pdu_seq_id: 1000 + seq,
            data_id: 0,
            payload: 1e6f64.to_le_bytes().to_vec(),
        };
        assert!(m.send_to_slave(spoof, &dat.encode()).is_empty());
    }
    assert_eq!(
        m.run_steps(10).unwrap(),
        expected(10, 1.0),
        "the spoofed inputs were not used"
    );
    assert_eq!(m.peer.counters().foreign, 40);
}

#[test]
fn the_master_drops_and_counts_what_others_send_it() {
    let mut m = Net::connected(Toy::plain(), quick(), &binding(1.0));
    m.initialize(&[0.0]).unwrap();
    m.run(0).unwrap();
    // another address, and another port of the slave's host, send a stop notification, an
    // answer to the next request and outputs
    for from in [
        SocketAddrV4::new(Ipv4Addr::new(10, 0, 0, 9), 7_000),
        SocketAddrV4::new(*SLAVE.ip(), 7_777),
    ] {
        for seq in 0..10u16 {
            let forged: [Pdu; 3] = [
                Pdu::NtfStateChanged {
                    sender: 1,
                    state_id: State::ErrorResolved as u8,
                },
                Pdu::RspNack {
                    resp_seq_id: seq,
                    sender: 1,
                    exp_seq_id: seq,
                    error_code: ErrorCode::InvalidPayload as u16,
                },
                Pdu::DatInputOutput {
                    pdu_seq_id: 100 + seq,
                    data_id: 1,
                    payload: 1e6f64.to_le_bytes().to_vec(),
                },
            ];
            for p in forged {
                m.send_to_master(from, p.encode());
            }
        }
    }
    assert_eq!(m.run_steps(3).unwrap(), expected(3, 1.0));
    assert_eq!(m.slave_state(), State::Running);
    assert_eq!(m.counters().foreign, 60, "{:?}", m.counters());
}

#[test]
fn a_lost_answer_to_stop_reset_or_deregister_does_not_fail_the_session() {
    let mut m = scripted(Script {
        drop_first_answer_to: &[STC_STOP, STC_RESET, STC_DEREGISTER],
        ..Script::default()
    });
    m.initialize(&[0.0]).unwrap();
    m.run(0).unwrap();
    assert_eq!(m.run_steps(3).unwrap(), expected(3, 1.0));
    m.stop().unwrap();
    assert_eq!(m.slave_state(), State::Stopped);
    // the slave executed STC_deregister and forgot this master; the resent copy is refused
    // as from a stranger (0x1003), and INF_state says ALIVE: deregistered
    m.deregister().unwrap();
    assert_eq!(m.slave_state(), State::Alive);
    assert_eq!(m.counters().resends, 3, "{:?}", m.counters());
    assert_eq!(m.peer.dropped, vec![STC_STOP, STC_RESET, STC_DEREGISTER]);
}

#[test]
fn the_initial_outputs_are_those_of_the_initialisation_exchange() {
    let mut m = scripted(Script::default());
    assert_eq!(m.initialize(&[0.25]).unwrap(), vec![0.25]);
    m.run(0).unwrap();
    assert_eq!(m.step(&[1.0], 2).unwrap(), vec![0.25 + 0.002]);
    m.stop().unwrap();
    m.deregister().unwrap();
    let c = m.counters();
    assert_eq!((c.resends, c.state_polls), (0, 0), "{c:?}");
}

#[test]
fn a_step_whose_inputs_never_arrive_is_refused_after_the_set_number_of_resends() {
    // the slave hears the initial inputs (sent before STC_initialize), no input of the run
    let mut m = scripted(Script {
        lose_in: Some(pick(DAT_INPUT_OUTPUT, 2, true)),
        ..Script::default()
    });
    m.initialize(&[0.0]).unwrap();
    m.run(0).unwrap();
    assert_eq!(
        m.step(&[1.0], 2).unwrap_err(),
        LinkError::Refused {
            request: "STC_do_step".into(),
            code: ErrorCode::ProtocolErrorGeneric
        }
    );
    // the inputs and the step sent again `retries` times, then the refusal is the answer
    assert_eq!(m.counters().input_resends, 3, "{:?}", m.counters());
    assert_eq!(m.slave_state(), State::Running, "nothing was computed");
}

#[test]
fn a_lost_output_pdu_is_asked_for_again_and_comes_back_the_same() {
    // the slave's second output PDU (the first step's; the first is the initial output) is lost
    let mut m = scripted(Script {
        lose_out: Some(pick(DAT_INPUT_OUTPUT, 2, false)),
        ..Script::default()
    });
    m.initialize(&[0.0]).unwrap();
    m.run(0).unwrap();
    let t0 = m.now;
    assert_eq!(m.run_steps(3).unwrap(), expected(3, 1.0));
    assert_eq!(m.now - t0, Duration::from_millis(50), "one reply timeout");
    let c = m.counters();
    assert_eq!((c.resends, c.state_polls), (1, 0), "{c:?}");
    assert_eq!(m.slave_state(), State::Running);
}

#[test]
fn outputs_that_never_come_fail_the_step_naming_them() {
    let mut m = scripted(Script {
        lose_out: Some(pick(DAT_INPUT_OUTPUT, 2, true)),
        ..Script::default()
    });
    m.initialize(&[0.0]).unwrap();
    m.run(0).unwrap();
    let t0 = m.now;
    assert_eq!(
        m.step(&[1.0], 2).unwrap_err(),
        LinkError::Timeout {
            request: "STC_send_outputs (the outputs)".into(),
            attempts: 4,
            waited: Duration::from_millis(200),
        }
    );
    assert_eq!(m.now - t0, Duration::from_millis(200));
    assert_eq!(m.counters().resends, 3);
}

#[test]
fn a_lost_notification_after_the_outputs_is_asked_for() {
    // notifications: CONFIGURATION, PREPARING, PREPARED, CONFIGURING, CONFIGURED, INITIALIZING,
    // INITIALIZED, SENDING_I, CONFIGURED, SYNCHRONIZING, SYNCHRONIZED, RUNNING, COMPUTING,
    // COMPUTED, SENDING_D, RUNNING: the 16th (RUNNING after the first step's outputs) is lost
    let mut m = scripted(Script {
        lose_out: Some(pick(NTF_STATE_CHANGED, 16, false)),
        ..Script::default()
    });
    m.initialize(&[0.0]).unwrap();
    m.run(0).unwrap();
    assert_eq!(m.counters().state_polls, 0);
    assert_eq!(m.run_steps(2).unwrap(), expected(2, 1.0));
    let c = m.counters();
    assert_eq!((c.resends, c.state_polls), (0, 1), "{c:?}");
}

#[test]
fn a_step_without_outputs_needs_only_the_state() {
    let mut b = binding(1.0);
    b.outputs.clear();
    let mut m = Net::connected(Toy::plain(), quick(), &b);
    let t0 = m.now;
    assert_eq!(m.initialize(&[0.0]).unwrap(), Vec::<f64>::new());
    m.run(0).unwrap();
    for k in 1..=3 {
        assert_eq!(m.step(&[f64::from(k)], 2).unwrap(), Vec::<f64>::new());
    }
    // no step waits for outputs that cannot come (each such wait would be a reply timeout)
    assert_eq!(m.now, t0);
    let c = m.counters();
    assert_eq!((c.resends, c.state_polls), (0, 0), "{c:?}");
}

#[test]
fn a_slave_that_failed_between_steps_is_reported_in_its_error_state() {
    // the application fails when the second step's inputs arrive; the notifications of
    // ERROR_HANDLING and ERROR_RESOLVED are lost, so the STC_do_step that follows carries the
    // stale RUNNING; refused with INVALID_STATE_ID, the master asks the state and sends it
    // again with ERROR_RESOLVED, which the state table refuses (0x1003): the error state
    let mut m = scripted(Script {
        fail_at_input: Some(2),
        lose_out: Some(Box::new(|d: &[u8]| {
            matches!(
                Pdu::decode(d),
                Ok(Pdu::NtfStateChanged { state_id, .. })
                    if state_id == State::ErrorHandling as u8 || state_id == State::ErrorResolved as u8
            )
        })),
        ..Script::default()
    });
    m.initialize(&[0.0]).unwrap();
    m.run(0).unwrap();
    assert_eq!(m.step(&[1.0], 2).unwrap(), vec![0.002]);
    let e = m.step(&[2.0], 2).unwrap_err();
    assert_eq!(
        e,
        LinkError::SlaveState {
            expected: State::ErrorResolved,
            actual: State::ErrorResolved
        }
    );
    assert!(e.to_string().contains("error state ErrorResolved"), "{e}");
    // one state query for the refused state id, one to explain the refusal
    assert_eq!(m.counters().state_polls, 2, "{:?}", m.counters());
    assert_eq!(m.query_error().unwrap(), ErrorCode::InvalidPayload);
}

#[test]
fn an_error_state_reported_after_stc_reset_is_reported_at_once() {
    // the slave's fault persists: after STC_reset it reports ERROR_RESOLVED again (its
    // notification of CONFIGURATION, the second of the session, replaced). That report came
    // after the request, so it is fresh: the master reports the error state at once, with no
    // state query that might find the slave elsewhere
    let mut configurations = 0;
    let rewrite = move |d: &[u8]| match Pdu::decode(d) {
        Ok(Pdu::NtfStateChanged { sender, state_id }) if state_id == State::Configuration as u8 => {
            configurations += 1;
            (configurations == 2).then(|| {
                Pdu::NtfStateChanged {
                    sender,
                    state_id: State::ErrorResolved as u8,
                }
                .encode()
            })
        }
        _ => None,
    };
    let mut m = scripted(Script {
        fail_at_input: Some(1),
        rewrite_out: Some(Box::new(rewrite)),
        ..Script::default()
    });
    m.initialize(&[0.0]).unwrap();
    m.run(0).unwrap();
    let e = m.step(&[1.0], 2).unwrap_err();
    assert!(e.to_string().contains("error state ErrorResolved"), "{e}");
    let (t0, polls) = (m.now, m.counters().state_polls);
    assert_eq!(
        m.deregister().unwrap_err(),
        LinkError::SlaveState {
            expected: State::Configuration,
            actual: State::ErrorResolved
        }
    );
    assert_eq!(
        (m.now, m.counters().state_polls),
        (t0, polls),
        "at once, unasked"
    );
}

#[test]
fn an_outputs_request_refused_for_its_state_id_asks_the_slaves_state() {
    // a slave whose watchdog trips between STC_do_step and STC_send_outputs answers the latter
    // with INVALID_STATE_ID (its state is no longer COMPUTED): the master asks the state, to
    // report an error state as such; here the first STC_send_outputs, the initial outputs',
    // is refused while the slave is INITIALIZED, so the refusal is the error, after one state
    // query
    let mut m = scripted(Script {
        forge_refusal: Some((STC_SEND_OUTPUTS, ErrorCode::InvalidStateId)),
        ..Script::default()
    });
    let polls = m.counters().state_polls;
    assert_eq!(
        m.initialize(&[0.0]).unwrap_err(),
        LinkError::Refused {
            request: "STC_send_outputs".into(),
            code: ErrorCode::InvalidStateId
        }
    );
    assert_eq!(m.counters().state_polls, polls + 1, "{:?}", m.counters());
    assert_eq!(m.slave_state(), State::Initialized);
}

#[test]
fn a_refusal_the_slaves_state_does_not_explain_is_reported_as_the_refusal() {
    // STC_initialize refused once with 0x1003 although the slave is CONFIGURED (as a slave
    // with another reading of the state table might): INF_state finds the state unchanged
    // and not an error state, so the refusal itself is the error; the next try works
    let mut m = scripted(Script {
        forge_refusal: Some((
            STC_INITIALIZE,
            ErrorCode::ProtocolErrorPduNotAllowedInThisState,
        )),
        ..Script::default()
    });
    assert_eq!(
        m.initialize(&[0.0]).unwrap_err(),
        LinkError::Refused {
            request: "STC_initialize".into(),
            code: ErrorCode::ProtocolErrorPduNotAllowedInThisState
        }
    );
    assert_eq!(m.counters().state_polls, 1);
    assert_eq!(m.slave_state(), State::Configured);
    assert_eq!(m.initialize(&[0.5]).unwrap(), vec![0.5]);
}

#[test]
fn a_slave_that_never_reaches_the_awaited_state_is_reported_in_the_state_it_stays_in() {
    let mut m = scripted(Script {
        never_initialized: true,
        ..Script::default()
    });
    let t0 = m.now;
    assert_eq!(
        m.initialize(&[0.0]).unwrap_err(),
        LinkError::SlaveState {
            expected: State::Initialized,
            actual: State::Initializing
        }
    );
    // one state query after each of the 1 + retries waits for a notification
    assert_eq!(m.counters().state_polls, 4, "{:?}", m.counters());
    assert_eq!(m.now - t0, Duration::from_millis(200));
}

#[test]
fn a_resent_request_answered_as_dcplib_does_counts_as_done() {
    // the answer to STC_prepare (and its notifications) lost; the resent copy gets
    // INVALID_SEQUENCE_ID with our id + 1 as the expected one: executed, so done
    let mut m = scripted(Script {
        drop_first_answer_to: &[STC_PREPARE],
        dcplib_resend_answers: true,
        ..Script::default()
    });
    assert_eq!(m.slave_state(), State::Configured);
    let c = m.counters();
    assert_eq!(
        (c.resends, c.state_polls),
        (1, 1),
        "PREPARED asked for: {c:?}"
    );
    m.initialize(&[0.0]).unwrap();
    m.run(0).unwrap();
    assert_eq!(m.run_steps(2).unwrap(), expected(2, 1.0));
    assert_eq!(m.peer.dropped, vec![STC_PREPARE]);
}

#[test]
fn data_on_a_port_of_its_own_is_the_slaves_and_garbage_from_it_is_counted() {
    // control and data on two ports of the slave; before each answer an undecodable datagram,
    // an output PDU whose payload is 4 bytes short, and a well-formed data PDU of another data
    // id (both with sequence ids newer than any real one): counted malformed, ignored
    let short_output = Pdu::DatInputOutput {
        pdu_seq_id: 30_000,
        data_id: dcp::master::OUTPUT_DATA_ID,
        payload: vec![0; 4],
    };
    let other_id = Pdu::DatInputOutput {
        pdu_seq_id: 30_001,
        data_id: 7,
        payload: 1e6f64.to_le_bytes().to_vec(),
    };
    let mut m = scripted(Script {
        data_port: true,
        garbage_before_answers: vec![
            vec![0xEE, 0x01, 0x02],
            short_output.encode(),
            other_id.encode(),
        ],
        ..Script::default()
    });
    let before = m.counters().malformed;
    // 12 requests of the configuration (register, time res, input, scope, source network
    // information, output, steps, scope, target network information, parameter, prepare,
    // configure), 2 garbage datagrams before each answer
    assert_eq!(before, 2 * 12, "{:?}", m.counters());
    m.initialize(&[0.0]).unwrap();
    m.run(0).unwrap();
    assert_eq!(m.run_steps(3).unwrap(), expected(3, 1.0));
    let c = m.counters();
    // initialize: 2 requests; run: 2; each step: 2; in order, nothing overtaken here
    assert_eq!(
        (c.malformed, c.input_resends),
        (before + 2 * (4 + 3 * 2), 0),
        "{c:?}"
    );
    assert_eq!((c.foreign, c.resends), (0, 0), "{c:?}");
}

#[test]
fn inputs_overtaken_by_their_step_are_never_taken_for_the_next_steps() {
    // every input PDU arrives after the STC_do_step behind it: each step is refused once, and
    // the inputs and the step are sent again. The copy of the inputs (late too, after the step
    // ran on the first) has the first's data sequence id, so the slave drops it as stale; with
    // a new id it would pass for the next step's inputs, which would then run on these.
    let mut m = scripted(Script {
        data_behind_control: true,
        ..Script::default()
    });
    m.initialize(&[0.0]).unwrap();
    m.run(0).unwrap();
    assert_eq!(m.run_steps(5).unwrap(), expected(5, 1.0));
    assert_eq!(m.counters().input_resends, 5, "{:?}", m.counters());
}

#[test]
fn duplicated_outputs_are_dropped_and_counted() {
    let mut m = scripted(Script {
        duplicate_out: Some(pick(DAT_INPUT_OUTPUT, 1, true)),
        ..Script::default()
    });
    m.initialize(&[0.0]).unwrap();
    m.run(0).unwrap();
    assert_eq!(m.run_steps(4).unwrap(), expected(4, 1.0));
    // the initial outputs and those of the four steps, each copy read after its original
    assert_eq!(m.counters().stale_outputs, 5, "{:?}", m.counters());
}

/// The master's check of the answering id (`Pdu::sender` against its slave id) removed whole
/// is what this catches (a hand mutant; cargo-mutants mutates inside the condition, not the
/// condition): from the slave's own address, before every answer, a notification of
/// ERROR_HANDLING and a refusal of the request just sent arrive as sender 9. Taken as this
/// slave's, the first would put the master's view of the slave in ERROR_HANDLING and the
/// second would refuse registration; dropped and counted, the run is exact.
#[test]
fn another_ids_answers_from_the_slaves_address_are_dropped_and_counted() {
    let mut wrong = Vec::new();
    for seq in 0..8u16 {
        wrong.push(
            Pdu::RspNack {
                resp_seq_id: seq,
                sender: 9,
                exp_seq_id: seq,
                error_code: ErrorCode::InvalidSequenceId as u16,
            }
            .encode(),
        );
    }
    wrong.push(
        Pdu::NtfStateChanged {
            sender: 9,
            state_id: State::ErrorHandling as u8,
        }
        .encode(),
    );
    let mut m = scripted(Script {
        garbage_before_answers: wrong,
        ..Script::default()
    });
    m.initialize(&[0.0]).unwrap();
    m.run(0).unwrap();
    assert_eq!(m.run_steps(5).unwrap(), expected(5, 1.0));
    assert_eq!(m.slave_state(), State::Running);
    m.stop().unwrap();
    m.deregister().unwrap();
    // nine misaddressed datagrams before each answer: 12 of the configuration, 4 of
    // initialize and run, 2 per step, 1 of stop and 2 of reset and deregister
    let c = m.counters();
    assert_eq!(c.misaddressed, 9 * (12 + 4 + 2 * 5 + 1 + 2), "{c:?}");
}

/// The toy with its parameter k tunable, received on the control port.
fn make_tunable(d: &mut SlaveDescription) {
    for v in d.variables.iter_mut().filter(|v| v.vr == K) {
        v.tunable = true;
    }
    if let Some(u) = d.udp.as_mut() {
        u.param_ports = u.data_ports.clone();
    }
}

#[test]
fn a_tunable_parameter_set_during_the_run_is_used_from_the_next_step_on() {
    let mut desc = description(SLAVE.port());
    make_tunable(&mut desc);
    let b = Binding {
        tunables: vec![(K, DataType::Float64)],
        ..binding(0.5)
    };
    let mut m = Net::new(Toy::new(Script::default(), |s| {
        make_tunable(&mut s.description)
    }));
    m.connect(quick(), &desc, &b).unwrap();
    assert_eq!(m.session().tunables(), [0.5], "the configured value");
    m.initialize(&[0.0]).unwrap();
    m.run(0).unwrap();
    let mut y = 0.0;
    for i in 1..=200 {
        if i == 101 {
            assert!(m.session().set_tunables(&[2.0]).unwrap(), "a change");
        }
        if i == 150 {
            assert!(
                !m.session().set_tunables(&[2.0]).unwrap(),
                "the same value is no change"
            );
        }
        let k = if i <= 100 { 0.5 } else { 2.0 };
        y += k * (i as f64) * 0.002;
        assert_eq!(m.step(&[i as f64], 2).unwrap(), [y], "step {i}");
    }
    let sent = m.counters().parameter_pdus;
    assert_eq!(sent, u64::from(PARAMETER_COPIES));
    let e = m
        .session()
        .set_tunables(&[1.0, 2.0])
        .unwrap_err()
        .to_string();
    assert!(e.contains("2 tunable parameter values for 1"), "{e}");
    m.stop().unwrap();
    m.deregister().unwrap();
    let c = m.peer.counters();
    // the copies after the first are duplicates to the slave: dropped, counted
    assert_eq!(c.stale_data, sent - 1, "{c:?}");
    assert_eq!((c.refused, c.missed_data), (0, 0), "{c:?}");
}

#[test]
fn a_full_inbox_drops_and_counts_what_no_operation_reads() {
    let mut m = Net::connected(Toy::plain(), quick(), &binding(1.0));
    m.initialize(&[0.0]).unwrap();
    let now = m.now;
    let junk = SocketAddrV4::new(Ipv4Addr::new(10, 0, 0, 9), 1);
    let n = dcp::master::INBOX_LIMIT + 10;
    for _ in 0..n {
        m.session().handle_datagram(now, junk, &[0xEE]);
    }
    // the next operation reads the ones kept, from a stranger: foreign, all of them
    m.run(0).unwrap();
    let c = m.counters();
    assert_eq!(
        (c.overflow, c.foreign),
        (10, dcp::master::INBOX_LIMIT as u64),
        "{c:?}"
    );
}
