//! A master and a slave on loopback: the whole NRT life cycle, the configuration checks, and
//! the recovery rules under injected faults. The slave is a toy (y += k u dt): the protocol
//! is under test, not a model. Every wait is bounded by the settings below.

use dcp::dcpx::{Causality, UdpEndpoints, Variable};
use dcp::master::{Binding, LinkError, Master, MasterSettings};
use dcp::udp::{Faults, SlaveSocket};
use dcp::{DataType, ErrorCode, Event, OpMode, Pdu, Slave, SlaveDescription, SlaveSettings, State};
use std::net::{Ipv4Addr, SocketAddrV4};
use std::thread;
use std::time::{Duration, Instant};

const U: u64 = 1;
const Y: u64 = 2;
const K: u64 = 3;

fn description(port: u16) -> SlaveDescription {
    let var = |name: &str, vr, causality, start| Variable {
        name: name.into(),
        vr,
        causality,
        data_type: DataType::Float64,
        start,
        min: None,
        max: None,
        max_consec_missed_pdus: None,
        tunable: false,
        description: String::new(),
    };
    SlaveDescription {
        name: "toy".into(),
        uuid: *b"0123456789abcdef",
        description: String::new(),
        op_modes: vec![OpMode::Nrt, OpMode::Srt],
        resolutions: vec![(1, 1000)],
        default_steps: 2,
        heartbeat: Some((1, 2)),
        udp: Some(UdpEndpoints {
            control_host: Some("127.0.0.1".into()),
            control_port: Some(port),
            data_ports: vec![(port, port)],
            param_ports: vec![],
            max_pdu_size: 65_507,
        }),
        can_monitor_heartbeat: true,
        can_handle_reset: true,
        variables: vec![
            var("u", U, Causality::Input, Some(0.0)),
            var("y", Y, Causality::Output, None),
            var("k", K, Causality::Parameter, Some(1.0)),
        ],
    }
}

type SlaveRun = (State, dcp::slave::Counters, Vec<Event>);

/// Runs the toy slave for at most `life`; returns its final state and counters.
fn spawn_slave(faults: Faults, life: Duration) -> (u16, thread::JoinHandle<SlaveRun>) {
    spawn_instance_with(faults, life, |_| {})
}

/// `spawn_slave` with its settings (description included) changed by `tweak`.
fn spawn_instance_with(
    faults: Faults,
    life: Duration,
    tweak: impl FnOnce(&mut SlaveSettings) + Send + 'static,
) -> (u16, thread::JoinHandle<SlaveRun>) {
    let mut sock = SlaveSocket::bind(SocketAddrV4::new(Ipv4Addr::LOCALHOST, 0)).unwrap();
    sock.set_faults(faults);
    let port = sock.local_port().unwrap();
    let h = thread::spawn(move || {
        let mut settings = SlaveSettings::new(description(port), port);
        tweak(&mut settings);
        let mut slave = Slave::new(settings, Instant::now());
        let end = Instant::now() + life;
        let mut events = Vec::new();
        let mut y = 0.0;
        while Instant::now() < end {
            let Some(ev) = sock
                .next_event(&mut slave, Duration::from_millis(20))
                .unwrap()
            else {
                continue;
            };
            match &ev {
                Event::Initialize => {
                    y = 0.0;
                    slave.set_output(Y, y);
                    slave.initialized(sock.outbox());
                }
                Event::Step { steps } => {
                    let dt = slave.time_resolution().unwrap() * f64::from(*steps);
                    y += slave.value(K).unwrap() * slave.value(U).unwrap() * dt;
                    slave.set_output(Y, y);
                    slave.step_done(sock.outbox());
                }
                _ => {}
            }
            sock.flush();
            let done = ev == Event::Reset && slave.state() == State::Alive;
            events.push(ev);
            if done {
                break;
            }
        }
        (slave.state(), slave.counters(), events)
    });
    (port, h)
}

/// Without injected faults nothing is lost on loopback, so a reply timeout only fires when the
/// slave thread did not get the CPU in time: 250 ms keeps a loaded machine (a build beside the
/// tests) from looking like a lost datagram, and costs nothing when the answers come.
fn settings(port: u16) -> MasterSettings {
    MasterSettings {
        reply_timeout: Duration::from_millis(250),
        retries: 8,
        ..MasterSettings::new(SocketAddrV4::new(Ipv4Addr::LOCALHOST, port))
    }
}

fn binding(k: f64) -> Binding {
    Binding {
        inputs: vec![(U, DataType::Float64)],
        outputs: vec![(Y, DataType::Float64)],
        parameters: vec![(K, DataType::Float64, k)],
        tunables: vec![],
    }
}

/// The toy's exact result for n steps of u = 1..n, k, dt = 2 ms (same float operations).
fn expected(n: usize, k: f64) -> Vec<f64> {
    let mut y = 0.0;
    (1..=n)
        .map(|i| {
            y += k * (i as f64) * 0.002;
            y
        })
        .collect()
}

fn run_steps(m: &mut Master, n: usize) -> Result<Vec<f64>, LinkError> {
    (1..=n)
        .map(|i| m.step(&[i as f64], 2).map(|o| o[0]))
        .collect()
}

#[test]
fn an_nrt_run_from_register_to_deregister_is_exact() {
    let (port, slave) = spawn_slave(Faults::none(), Duration::from_secs(30));
    let desc = description(port);
    let mut m = Master::connect(settings(port), &desc, &binding(0.5)).unwrap();
    assert_eq!(m.slave_state(), State::Configured);
    assert_eq!(m.initialize(&[0.0]).unwrap(), vec![0.0]);
    m.run(0).unwrap();
    assert_eq!(m.slave_state(), State::Running);
    let ys = run_steps(&mut m, 200).unwrap();
    assert_eq!(ys, expected(200, 0.5), "float64 carried exactly, lock-step");
    m.stop().unwrap();
    m.deregister().unwrap();
    assert_eq!(m.slave_state(), State::Alive);
    let c = m.counters();
    assert_eq!((c.resends, c.input_resends, c.foreign), (0, 0, 0), "{c:?}");
    drop(m);
    let (state, counters, events) = slave.join().unwrap();
    assert_eq!(state, State::Alive);
    assert_eq!(counters.refused, 0, "{counters:?}");
    let steps = events
        .iter()
        .filter(|e| matches!(e, Event::Step { steps: 2 }))
        .count();
    assert_eq!(steps, 200);
    assert_eq!(events.first(), Some(&Event::Configure));
}

#[test]
fn loss_duplication_and_reordering_are_recovered_bit_for_bit() {
    for seed in [7, 8, 9] {
        lossy_run(seed);
    }
}

fn lossy_run(seed: u64) {
    let faults = Faults {
        loss: 0.10,
        duplicate: 0.05,
        reorder: 0.05,
        seed,
        ..Faults::none()
    };
    let (port, slave) = spawn_slave(faults, Duration::from_secs(20));
    let desc = description(port);
    let mut s = settings(port);
    // 20 ms per attempt keeps the many losses cheap; up to 200 resends (4 s) per request
    // keep a slave thread starved by a loaded machine from looking like a dead link (seen
    // with 20 resends: 21 attempts in 428 ms while two builds ran beside the tests). Resends
    // are harmless: deduplicating them is what this test tests.
    s.reply_timeout = Duration::from_millis(20);
    s.retries = 200;
    let mut m = Master::connect(s, &desc, &binding(2.0)).unwrap();
    m.initialize(&[0.0]).unwrap();
    m.run(0).unwrap();
    let ys = run_steps(&mut m, 200).unwrap();
    assert_eq!(ys, expected(200, 2.0), "seed {seed}");
    let c = m.counters();
    assert!(
        c.resends > 10 && c.input_resends > 0,
        "faults were injected: {c:?}"
    );
    m.stop().unwrap();
    m.deregister().unwrap();
    drop(m);
    let (_, counters, _) = slave.join().unwrap();
    assert!(
        counters.stale_data > 0 || counters.refused > 0,
        "{counters:?}"
    );
}

#[test]
fn configuration_errors_name_the_cause() {
    let (port, _slave) = spawn_slave(Faults::none(), Duration::from_secs(2));
    let desc = description(port);
    // an output the slave does not have
    let mut b = binding(1.0);
    b.outputs.push((99, DataType::Float64));
    let e = Master::connect(settings(port), &desc, &b).err().unwrap();
    assert!(
        e.to_string().contains("no output with value reference 99"),
        "{e}"
    );
    // one of its outputs with the wrong type, and one of its inputs bound as an output
    for (vr, t) in [(Y, DataType::Float32), (U, DataType::Float64)] {
        let mut b = binding(1.0);
        b.outputs = vec![(vr, t)];
        let e = Master::connect(settings(port), &desc, &b).err().unwrap();
        assert_eq!(
            e.to_string(),
            format!(
                "configuration: the slave toy has no output with value reference {vr} of type {t:?}"
            )
        );
    }
    // a resolution the slave does not offer
    let mut s = settings(port);
    s.time_res = (1, 500);
    let e = Master::connect(s, &desc, &binding(1.0)).err().unwrap();
    assert!(e.to_string().contains("time resolution 1/500"), "{e}");
    // the slave refuses a wrong uuid with INVALID_UUID
    let mut wrong = desc.clone();
    wrong.uuid = *b"fedcba9876543210";
    let e = Master::connect(settings(port), &wrong, &binding(1.0))
        .err()
        .unwrap();
    assert_eq!(
        e,
        LinkError::Refused {
            request: "STC_register".into(),
            code: ErrorCode::InvalidUuid
        }
    );
}

#[test]
fn a_silent_slave_is_a_timeout_that_names_the_request() {
    // a bound socket that never answers
    let mute = std::net::UdpSocket::bind("127.0.0.1:0").unwrap();
    let port = mute.local_addr().unwrap().port();
    let mut s = settings(port);
    s.retries = 2;
    s.reply_timeout = Duration::from_millis(20);
    let t0 = Instant::now();
    let e = Master::connect(s, &description(port), &binding(1.0))
        .err()
        .unwrap();
    assert!(
        matches!(&e, LinkError::Timeout { request, attempts: 3, .. } if request == "STC_register"),
        "{e}"
    );
    assert!(t0.elapsed() < Duration::from_secs(2));
    // the mute socket got the same bytes three times, then the master's release of a
    // registration it could not see (STC_deregister with the next id, sent twice at most)
    let mut buf = [0u8; 64];
    let mut got = Vec::new();
    mute.set_read_timeout(Some(Duration::from_millis(50)))
        .unwrap();
    while let Ok(n) = mute.recv(&mut buf) {
        got.push(buf[..n].to_vec());
    }
    assert_eq!(got.len(), 5);
    assert!(got[..3].iter().all(|g| *g == got[0]));
    let register_seq = match Pdu::decode(&got[0]).unwrap() {
        Pdu::StcRegister { pdu_seq_id, .. } => pdu_seq_id,
        p => panic!("{p:?}"),
    };
    for g in &got[3..] {
        assert!(
            matches!(Pdu::decode(g).unwrap(), Pdu::StcDeregister { pdu_seq_id, state_id, .. }
                if pdu_seq_id == register_seq.wrapping_add(1) && state_id == State::Configuration as u8),
            "{:?}",
            Pdu::decode(g)
        );
    }
}

#[test]
fn a_silent_master_trips_the_heartbeat_monitor_and_is_forgotten_only_after_the_limit() {
    let (port, slave) = spawn_instance_with(Faults::none(), Duration::from_secs(20), |s| {
        s.forget_after = Duration::from_millis(1500);
    });
    let desc = description(port);
    let mut m = Master::connect(settings(port), &desc, &binding(1.0)).unwrap();
    m.initialize(&[0.0]).unwrap();
    m.run(0).unwrap();
    run_steps(&mut m, 5).unwrap();
    let silent_from = Instant::now();
    drop(m); // silence: heartbeat 0.5 s in the description
    let (state, _, events) = slave.join().unwrap();
    let forgotten_after = silent_from.elapsed();
    let fault = events
        .iter()
        .find_map(|e| match e {
            Event::Fault { code, cause } => Some((*code, cause.clone())),
            _ => None,
        })
        .expect("the heartbeat monitor fired");
    assert_eq!(fault.0, ErrorCode::ProtocolErrorHeartbeatMissed);
    assert!(fault.1.contains("no heartbeat (INF_state)"), "{}", fault.1);
    assert_eq!(events.last(), Some(&Event::Reset), "then forgotten");
    assert_eq!(state, State::Alive);
    // the forget limit of silence counts from the fault on
    assert!(
        forgotten_after >= Duration::from_millis(1500),
        "forgotten after {forgotten_after:?}"
    );
}

/// The toy's description with a heartbeat of `ms` milliseconds.
fn heartbeat_ms(ms: u32) -> impl FnOnce(&mut SlaveSettings) + Send + 'static {
    move |s: &mut SlaveSettings| {
        s.description.heartbeat = Some((ms, 1000));
        s.heartbeat_timeout = Some(Duration::from_millis(u64::from(ms)));
    }
}

#[test]
fn the_master_keeps_the_heartbeat_while_it_steps_and_without_it_the_slave_trips() {
    // a heartbeat of 150 ms and steps for 0.6 s: only INF_state counts, so the steps alone
    // do not hold the slave (150 ms: a loaded machine may hold a thread back for tens of ms)
    for (period, holds) in [(None, true), (Some(Duration::from_secs(10)), false)] {
        let (port, slave) =
            spawn_instance_with(Faults::none(), Duration::from_secs(20), heartbeat_ms(150));
        let mut desc = description(port);
        desc.heartbeat = Some((150, 1000));
        let s = MasterSettings {
            heartbeat_period: period,
            ..settings(port)
        };
        let mut m = Master::connect(s, &desc, &binding(1.0)).unwrap();
        assert_eq!(
            m.heartbeat_period(),
            Some(period.unwrap_or(Duration::from_millis(75)))
        );
        m.initialize(&[0.0]).unwrap();
        m.run(0).unwrap();
        let t0 = Instant::now();
        let mut k = 0;
        let mut failed = None;
        while t0.elapsed() < Duration::from_millis(600) {
            k += 1;
            if let Err(e) = m.step(&[k as f64], 2) {
                failed = Some(e);
                break;
            }
            thread::sleep(Duration::from_millis(1));
        }
        if holds {
            assert!(failed.is_none(), "{failed:?}");
            assert!(m.counters().heartbeats >= 6, "{:?}", m.counters());
            m.stop().unwrap();
            m.deregister().unwrap();
        } else {
            let e = failed.expect("the slave trips without heartbeats");
            assert!(e.to_string().contains("error state"), "{e}");
            assert_eq!(
                m.query_error().unwrap(),
                ErrorCode::ProtocolErrorHeartbeatMissed
            );
            m.deregister().unwrap();
        }
        drop(m);
        let (state, _, events) = slave.join().unwrap();
        assert_eq!(state, State::Alive);
        let faults = events
            .iter()
            .filter(|e| matches!(e, Event::Fault { .. }))
            .count();
        assert_eq!(faults, usize::from(!holds), "{events:?}");
    }
}

#[test]
fn after_a_fault_the_master_recovers_the_slave_the_standard_way() {
    let (port, slave) =
        spawn_instance_with(Faults::none(), Duration::from_secs(20), heartbeat_ms(50));
    let mut desc = description(port);
    desc.heartbeat = Some((50, 1000));
    let s = MasterSettings {
        heartbeat_period: Some(Duration::from_secs(10)),
        ..settings(port)
    };
    let mut m = Master::connect(s, &desc, &binding(1.0)).unwrap();
    m.initialize(&[0.0]).unwrap();
    m.run(0).unwrap();
    run_steps(&mut m, 3).unwrap();
    // the master pauses past the heartbeat limit: the slave trips, keeps the master, and
    // answers INF_state, INF_error, then STC_reset and STC_deregister
    thread::sleep(Duration::from_millis(150));
    assert_eq!(m.heartbeat().unwrap(), State::ErrorResolved);
    assert_eq!(
        m.query_error().unwrap(),
        ErrorCode::ProtocolErrorHeartbeatMissed
    );
    m.deregister().unwrap();
    assert_eq!(m.slave_state(), State::Alive);
    drop(m);
    let (state, counters, events) = slave.join().unwrap();
    assert_eq!(state, State::Alive);
    assert_eq!(counters.refused, 0, "nothing of the recovery was refused");
    let kinds: Vec<&str> = events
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
fn inputs_on_an_offered_port_of_their_own_are_received_there() {
    // a free port for the data, offered by the description and not the control port
    let free = std::net::UdpSocket::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port();
    let (port, slave) = spawn_instance_with(Faults::none(), Duration::from_secs(20), move |s| {
        s.description.udp.as_mut().unwrap().data_ports = vec![(free, free)];
    });
    let mut desc = description(port);
    desc.udp.as_mut().unwrap().data_ports = vec![(free, free)];
    assert_eq!(
        dcp::master::input_port(&desc, port),
        dcp::master::InputPort::Separate(free)
    );
    let s = MasterSettings {
        slave_data_port: free,
        ..settings(port)
    };
    let mut m = Master::connect(s, &desc, &binding(1.0)).unwrap();
    m.initialize(&[0.0]).unwrap();
    m.run(0).unwrap();
    assert_eq!(run_steps(&mut m, 20).unwrap(), expected(20, 1.0));
    m.stop().unwrap();
    m.deregister().unwrap();
    drop(m);
    let (state, counters, _) = slave.join().unwrap();
    assert_eq!(state, State::Alive);
    assert_eq!(counters.foreign, 0);
    // a port the description does not offer is refused
    let (port, slave) = spawn_slave(Faults::none(), Duration::from_secs(20));
    let s = MasterSettings {
        slave_data_port: free,
        ..settings(port)
    };
    let e = Master::connect(s, &description(port), &binding(1.0))
        .err()
        .unwrap();
    assert_eq!(
        e.to_string(),
        "CFG_source_network_information refused by the slave: InvalidNetworkInformation (0x2007)"
    );
    drop(slave);
}

#[test]
fn two_slaves_behind_one_master_socket_answer_as_the_ids_they_were_given() {
    use dcp::Pdu;
    // (this raw master sends no heartbeat: the slaves do not watch it)
    let unwatched = |s: &mut SlaveSettings| s.heartbeat_timeout = None;
    let (a, slave_a) = spawn_instance_with(Faults::none(), Duration::from_secs(5), unwatched);
    let (b, slave_b) = spawn_instance_with(Faults::none(), Duration::from_secs(5), unwatched);
    let master = std::net::UdpSocket::bind("127.0.0.1:0").unwrap();
    let mut buf = dcp::udp::pdu_buffer();
    let mut ask = |to: u16, pdu: Pdu| -> Vec<Pdu> {
        master
            .send_to(&pdu.encode(), SocketAddrV4::new(Ipv4Addr::LOCALHOST, to))
            .unwrap();
        let mut got = Vec::new();
        while let Some((n, _)) =
            dcp::udp::recv_within(&master, &mut buf, Duration::from_millis(200)).unwrap()
        {
            got.push(Pdu::decode(&buf[..n]).unwrap());
        }
        got
    };
    let uuid = description(a).uuid;
    let register = |receiver| Pdu::StcRegister {
        pdu_seq_id: 0,
        receiver,
        state_id: State::Alive as u8,
        slave_uuid: uuid,
        op_mode: OpMode::Nrt as u8,
        major_version: 1,
        minor_version: 0,
    };
    // before registration an answer carries the request's receiver
    assert_eq!(
        ask(
            a,
            Pdu::InfState {
                pdu_seq_id: 9,
                receiver: 5
            }
        ),
        [Pdu::RspStateAck {
            resp_seq_id: 9,
            sender: 5,
            state_id: State::Alive as u8
        }]
    );
    for (port, id) in [(a, 1u8), (b, 2u8)] {
        assert_eq!(
            ask(port, register(id)),
            [
                Pdu::RspAck {
                    resp_seq_id: 0,
                    sender: id
                },
                Pdu::NtfStateChanged {
                    sender: id,
                    state_id: State::Configuration as u8
                }
            ]
        );
    }
    // a request to the wrong receiver is dropped; to the right one, answered as that id
    assert_eq!(
        ask(
            a,
            Pdu::InfState {
                pdu_seq_id: 1,
                receiver: 2
            }
        ),
        []
    );
    assert_eq!(
        ask(
            a,
            Pdu::InfState {
                pdu_seq_id: 1,
                receiver: 1
            }
        ),
        [Pdu::RspStateAck {
            resp_seq_id: 1,
            sender: 1,
            state_id: State::Configuration as u8
        }]
    );
    assert_eq!(
        ask(
            b,
            Pdu::InfState {
                pdu_seq_id: 1,
                receiver: 2
            }
        ),
        [Pdu::RspStateAck {
            resp_seq_id: 1,
            sender: 2,
            state_id: State::Configuration as u8
        }]
    );
    for (port, id) in [(a, 1u8), (b, 2u8)] {
        let r = ask(
            port,
            Pdu::StcDeregister {
                pdu_seq_id: 2,
                receiver: id,
                state_id: State::Configuration as u8,
            },
        );
        assert_eq!(
            r[0],
            Pdu::RspAck {
                resp_seq_id: 2,
                sender: id
            }
        );
    }
    let (_, ca, _) = slave_a.join().unwrap();
    let (_, cb, _) = slave_b.join().unwrap();
    assert_eq!((ca.misaddressed, cb.misaddressed), (1, 0));
}

#[test]
fn a_spoofed_sender_is_dropped_and_counted() {
    let (port, slave) = spawn_slave(Faults::none(), Duration::from_secs(20));
    let desc = description(port);
    let mut m = Master::connect(settings(port), &desc, &binding(1.0)).unwrap();
    m.initialize(&[0.0]).unwrap();
    m.run(0).unwrap();
    // another socket on the same host sends a stop and inputs
    let spoof = std::net::UdpSocket::bind("127.0.0.1:0").unwrap();
    let to = SocketAddrV4::new(Ipv4Addr::LOCALHOST, port);
    for seq in 0..20u16 {
        let stop = dcp::Pdu::StcStop {
            pdu_seq_id: seq,
            receiver: 1,
            state_id: State::Running as u8,
        };
        spoof.send_to(&stop.encode(), to).unwrap();
        let dat = dcp::Pdu::DatInputOutput {
            pdu_seq_id: 1000 + seq,
            data_id: 0,
            payload: 1e6f64.to_le_bytes().to_vec(),
        };
        spoof.send_to(&dat.encode(), to).unwrap();
    }
    let ys = run_steps(&mut m, 10).unwrap();
    assert_eq!(ys, expected(10, 1.0), "the spoofed inputs were not used");
    m.stop().unwrap();
    m.deregister().unwrap();
    drop(m);
    let (_, counters, _) = slave.join().unwrap();
    assert_eq!(counters.foreign, 40);
}

fn keyed_slave(
    key: &[u8],
    faults: Faults,
    life: Duration,
) -> (u16, thread::JoinHandle<(u64, u64, u64)>) {
    let mut sock = SlaveSocket::bind(SocketAddrV4::new(Ipv4Addr::LOCALHOST, 0)).unwrap();
    sock.set_key(Some(key)).unwrap();
    sock.set_faults(faults);
    let port = sock.local_port().unwrap();
    let h = thread::spawn(move || {
        let mut slave = Slave::new(SlaveSettings::new(description(port), port), Instant::now());
        let end = Instant::now() + life;
        let mut steps = 0;
        while Instant::now() < end {
            match sock
                .next_event(&mut slave, Duration::from_millis(20))
                .unwrap()
            {
                Some(Event::Initialize) => slave.initialized(sock.outbox()),
                Some(Event::Step { .. }) => {
                    steps += 1;
                    let y = slave.value(U).unwrap();
                    slave.set_output(Y, y);
                    slave.step_done(sock.outbox());
                }
                Some(Event::Reset) if slave.state() == State::Alive => break,
                _ => {}
            }
            sock.flush();
        }
        let a = sock.auth_counters();
        (steps, a.bad_tag, a.replayed)
    });
    (port, h)
}

#[test]
fn the_authenticated_mode_runs_and_drops_forged_and_replayed_datagrams() {
    let key = b"a pre-shared key of 32 bytes ...";
    // every third datagram arrives twice: the copies are replays of sealed datagrams
    let dup = Faults {
        duplicate: 0.3,
        seed: 5,
        ..Faults::none()
    };
    let (port, slave) = keyed_slave(key, dup, Duration::from_secs(30));
    let mut s = settings(port);
    s.key = Some(key.to_vec());
    let mut m = Master::connect(s, &description(port), &binding(1.0)).unwrap();
    m.initialize(&[0.0]).unwrap();
    m.run(0).unwrap();
    // an attacker without the key can only send plain (or badly sealed) PDUs
    let attacker = std::net::UdpSocket::bind("127.0.0.1:0").unwrap();
    let to = SocketAddrV4::new(Ipv4Addr::LOCALHOST, port);
    let plain = dcp::Pdu::StcStop {
        pdu_seq_id: 0,
        receiver: 1,
        state_id: State::Running as u8,
    };
    attacker.send_to(&plain.encode(), to).unwrap();
    // and a plain NTF to the master: from a socket of its own, so foreign before any seal
    // is checked
    let plain_ntf = dcp::Pdu::NtfStateChanged {
        sender: 1,
        state_id: State::ErrorResolved as u8,
    };
    attacker
        .send_to(&plain_ntf.encode(), m.local_addr().unwrap())
        .unwrap();
    for k in 1..=5 {
        assert_eq!(m.step(&[k as f64], 2).unwrap(), vec![k as f64]);
    }
    assert_eq!(m.slave_state(), State::Running);
    assert_eq!(m.counters().foreign, 1);
    // the slave's duplicated datagrams are replays to the master's authenticator too
    assert!(m.auth_counters().replayed > 0, "{:?}", m.auth_counters());
    m.stop().unwrap();
    m.deregister().unwrap();
    drop(m);
    let (steps, bad_tag, replayed) = slave.join().unwrap();
    assert_eq!(steps, 5, "no replayed request was executed twice");
    assert_eq!(bad_tag, 1, "the attacker's plain STC_stop");
    assert!(replayed > 3, "{replayed} replays dropped");
}

#[test]
fn a_master_without_the_key_is_not_heard() {
    let (port, slave) = keyed_slave(
        b"the slave's key, 16+ bytes long",
        Faults::none(),
        Duration::from_secs(2),
    );
    let mut s = settings(port);
    s.retries = 2;
    s.reply_timeout = Duration::from_millis(20);
    let e = Master::connect(s.clone(), &description(port), &binding(1.0))
        .err()
        .unwrap();
    assert!(
        matches!(e, LinkError::Timeout { ref request, .. } if request == "STC_register"),
        "{e}"
    );
    s.key = Some(b"another key, also 16+ bytes".to_vec());
    let e = Master::connect(s, &description(port), &binding(1.0))
        .err()
        .unwrap();
    assert!(matches!(e, LinkError::Timeout { .. }), "{e}");
    let (steps, bad_tag, _) = slave.join().unwrap();
    assert_eq!(steps, 0);
    assert_eq!(
        bad_tag, 10,
        "3 plain + 3 wrongly keyed registrations and 2 + 2 releases, all dropped"
    );
}

#[test]
fn the_master_does_not_send_what_the_state_table_forbids() {
    let (port, slave) = spawn_slave(Faults::none(), Duration::from_secs(20));
    let desc = description(port);
    let mut m = Master::connect(settings(port), &desc, &binding(1.0)).unwrap();
    // CONFIGURED: STC_do_step is not allowed before the run
    let e = m.step(&[1.0], 2).unwrap_err();
    assert!(
        matches!(&e, LinkError::NotAllowed { request, state: State::Configured, .. } if request == "STC_do_step"),
        "{e}"
    );
    assert!(e.to_string().contains("section 3.2.5"), "{e}");
    m.initialize(&[0.0]).unwrap();
    m.run(0).unwrap();
    assert_eq!(run_steps(&mut m, 3).unwrap(), expected(3, 1.0));
    m.stop().unwrap();
    m.deregister().unwrap();
    drop(m);
    let (_, counters, _) = slave.join().unwrap();
    assert_eq!(
        counters.refused, 0,
        "nothing was refused: the master did not send it"
    );
}

#[test]
fn srt_the_slave_steps_on_its_own_clock_and_the_outputs_follow() {
    let (port, slave) = spawn_slave(Faults::none(), Duration::from_secs(30));
    let desc = description(port);
    let mut s = settings(port);
    s.op_mode = OpMode::Srt;
    let mut m = Master::connect(s, &desc, &binding(1.0)).unwrap();
    m.initialize(&[0.0]).unwrap();
    m.run(0).unwrap();
    let t0 = Instant::now();
    let (mut fresh, mut last) = (0, 0.0);
    for k in 1..=100u32 {
        // the SRT exchange: inputs now, the newest outputs until the step's wall-clock end
        if let Some(out) = m
            .exchange(&[1.0], t0 + Duration::from_millis(2 * u64::from(k)))
            .unwrap()
        {
            fresh += 1;
            assert!(out[0] >= last, "y = integral of u dt only grows");
            last = out[0];
        }
    }
    // the slave's clock ran about 0.2 s with u = 1, k = 1 (loose: wall-clock timing)
    assert!(fresh >= 40, "{fresh} of 100 steps brought new outputs");
    assert!((0.1..0.3).contains(&last), "y = {last}");
    // waiting for outputs returns each newer one once: the slave keeps integrating u = 1
    let soon = || Instant::now() + Duration::from_millis(500);
    let a = m
        .wait_outputs(soon())
        .unwrap()
        .expect("outputs within 0.5 s");
    let b = m
        .wait_outputs(soon())
        .unwrap()
        .expect("outputs within 0.5 s");
    assert!(a[0] >= last && b[0] > a[0], "{last} {a:?} {b:?}");
    m.stop().unwrap();
    m.deregister().unwrap();
    drop(m);
    let (_, _, events) = slave.join().unwrap();
    let ticks: u32 = events
        .iter()
        .filter_map(|e| match e {
            Event::Step { steps } => Some(*steps),
            _ => None,
        })
        .sum();
    // ticks of 1 ms, served in steps of 2 (more after a late poll): about 200 in 0.2 s
    assert!((150..=260).contains(&ticks), "{ticks} ticks");
}

/// Picks datagrams (given their bytes) for a scripted slave to lose.
type Filter = Box<dyn FnMut(&[u8]) -> bool + Send>;

/// What a scripted slave does wrong on purpose.
#[derive(Default)]
struct Script {
    /// Request types whose first copy gets no answer (everything sent for it is dropped).
    drop_first_answer_to: &'static [u8],
    /// Received datagrams never heard (given the bytes).
    lose_in: Option<Filter>,
    /// Sent datagrams never sent (given the bytes).
    lose_out: Option<Filter>,
    /// The application fails (Slave::fail) when this input PDU of the run arrives (1 = first).
    fail_at_input: Option<u32>,
    /// The first request of this type is not handled but refused with this code (and the
    /// sequence id it had as the expected one: nothing was executed).
    forge_refusal: Option<(u8, ErrorCode)>,
    /// The application never finishes its initialisation (the slave stays INITIALIZING).
    never_initialized: bool,
    /// A resent copy of the last request is answered as DCPLib does, with INVALID_SEQUENCE_ID
    /// and the next expected id, instead of the first answer again.
    dcplib_resend_answers: bool,
    /// These datagrams are sent to the master before every answer.
    garbage_before_answers: Vec<Vec<u8>>,
    /// Data (DAT_input_output) on a socket of its own, apart from the control socket.
    data_socket: bool,
    /// Every input PDU of the run is handled only after the request that follows it: the
    /// worst order the network may deliver data and control in.
    data_behind_control: bool,
    /// Sent datagrams sent twice (given the bytes).
    duplicate_out: Option<Filter>,
}

/// The toy slave of `spawn_slave` (y += k u dt; initial y = the initial u) on a plain socket,
/// following `script`; it serves until `stop` is set (or for 20 s), so that it can answer
/// the master's resends after it returned to ALIVE. Returns the request types it dropped
/// answers to.
fn scripted_slave(
    mut script: Script,
    stop: std::sync::Arc<std::sync::atomic::AtomicBool>,
) -> (ScriptedPorts, thread::JoinHandle<Vec<u8>>) {
    use dcp::pdu::type_id::DAT_INPUT_OUTPUT;
    let control = std::net::UdpSocket::bind("127.0.0.1:0").unwrap();
    let data = script
        .data_socket
        .then(|| std::net::UdpSocket::bind("127.0.0.1:0").unwrap());
    let port = control.local_addr().unwrap().port();
    let data_port = data
        .as_ref()
        .map_or(port, |d| d.local_addr().unwrap().port());
    let h = thread::spawn(move || {
        let mut desc = description(port);
        desc.udp.as_mut().unwrap().data_ports = vec![(data_port, data_port)];
        // the slave's inputs arrive on the data port: that is the port it checks
        let mut slave = Slave::new(SlaveSettings::new(desc, data_port), Instant::now());
        let mut out = dcp::slave::Outbox::default();
        let mut buf = dcp::udp::pdu_buffer();
        let mut dropped = Vec::new();
        let mut last_request: Option<Vec<u8>> = None;
        let mut held: Vec<(Vec<u8>, SocketAddrV4)> = Vec::new();
        let mut y = 0.0;
        let mut run_inputs = 0;
        let end = Instant::now() + Duration::from_secs(20);
        while Instant::now() < end && !stop.load(std::sync::atomic::Ordering::Relaxed) {
            // data first: the master sends the inputs before the step that needs them, but on
            // two sockets nothing keeps that order; taking the data first keeps it here
            let wait = Duration::from_millis(5);
            let mut got = match &data {
                Some(d) => dcp::udp::recv_within(d, &mut buf, Duration::ZERO).unwrap(),
                None => None,
            };
            if got.is_none() {
                got = dcp::udp::recv_within(&control, &mut buf, wait).unwrap();
            }
            let Some((n, from)) = got else {
                slave.poll(Instant::now(), &mut out);
                continue;
            };
            if script.lose_in.as_mut().is_some_and(|f| f(&buf[..n])) {
                continue;
            }
            let ty = buf[0];
            let request = ty < 0xB0 && n >= 3;
            if script.data_behind_control
                && ty == DAT_INPUT_OUTPUT
                && slave.state() == State::Running
            {
                held.push((buf[..n].to_vec(), from));
                continue;
            }
            if let Some((t, code)) = script.forge_refusal
                && t == ty
                && request
            {
                script.forge_refusal = None;
                let seq = u16::from_le_bytes([buf[1], buf[2]]);
                let nack = dcp::Pdu::RspNack {
                    resp_seq_id: seq,
                    sender: 1,
                    exp_seq_id: seq,
                    error_code: code as u16,
                };
                control.send_to(&nack.encode(), from).unwrap();
                continue;
            }
            if script.dcplib_resend_answers && request && last_request.as_deref() == Some(&buf[..n])
            {
                let seq = u16::from_le_bytes([buf[1], buf[2]]);
                let nack = dcp::Pdu::RspNack {
                    resp_seq_id: seq,
                    sender: 1,
                    exp_seq_id: seq.wrapping_add(1),
                    error_code: ErrorCode::InvalidSequenceId as u16,
                };
                control.send_to(&nack.encode(), from).unwrap();
                continue;
            }
            if request {
                last_request = Some(buf[..n].to_vec());
                for g in &script.garbage_before_answers {
                    control.send_to(g, from).unwrap();
                }
            }
            if let Some(Event::Step { steps }) =
                slave.handle(&buf[..n], from, Instant::now(), &mut out)
            {
                let dt = slave.time_resolution().unwrap() * f64::from(steps);
                y += slave.value(K).unwrap() * slave.value(U).unwrap() * dt;
                slave.set_output(Y, y);
                slave.step_done(&mut out);
            }
            if request {
                for (d, f) in held.drain(..) {
                    slave.handle(&d, f, Instant::now(), &mut out);
                }
            }
            if slave.state() == State::Initializing && !script.never_initialized {
                y = slave.value(U).unwrap();
                slave.set_output(Y, y);
                slave.initialized(&mut out);
            }
            if ty == DAT_INPUT_OUTPUT && slave.state() == State::Running {
                run_inputs += 1;
                if script.fail_at_input == Some(run_inputs) {
                    slave.fail(ErrorCode::InvalidPayload, &mut out);
                }
            }
            if script.drop_first_answer_to.contains(&ty) && !dropped.contains(&ty) {
                dropped.push(ty);
                out.datagrams.clear();
            }
            for (to, d) in out.datagrams.drain(..) {
                if !script.lose_out.as_mut().is_some_and(|f| f(&d)) {
                    let sock = match &data {
                        Some(ds) if d[0] == DAT_INPUT_OUTPUT => ds,
                        _ => &control,
                    };
                    sock.send_to(&d, to).unwrap();
                    if script.duplicate_out.as_mut().is_some_and(|f| f(&d)) {
                        sock.send_to(&d, to).unwrap();
                    }
                }
            }
        }
        dropped
    });
    (
        ScriptedPorts {
            control: port,
            data: data_port,
        },
        h,
    )
}

/// The ports of a scripted slave (equal unless `Script::data_socket`).
#[derive(Clone, Copy)]
struct ScriptedPorts {
    control: u16,
    data: u16,
}

/// Master settings for a scripted slave: `s` for its control port, with its data port.
fn for_ports(s: impl FnOnce(u16) -> MasterSettings, p: ScriptedPorts) -> MasterSettings {
    MasterSettings {
        slave_data_port: p.data,
        ..s(p.control)
    }
}

/// Runs `scripted_slave(script)` under `f(master)` (connected with `s`), then stops it.
fn with_scripted_slave<T>(
    script: Script,
    s: impl FnOnce(u16) -> MasterSettings,
    f: impl FnOnce(&mut Master) -> T,
) -> (T, Vec<u8>) {
    let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    let (ports, slave) = scripted_slave(script, stop.clone());
    let mut m = Master::connect(
        for_ports(s, ports),
        &description(ports.control),
        &binding(1.0),
    )
    .unwrap();
    let r = f(&mut m);
    drop(m);
    stop.store(true, std::sync::atomic::Ordering::Relaxed);
    (r, slave.join().unwrap())
}

fn quick(port: u16) -> MasterSettings {
    MasterSettings {
        reply_timeout: Duration::from_millis(50),
        retries: 3,
        ..settings(port)
    }
}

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

#[test]
fn a_lost_answer_to_stop_reset_or_deregister_does_not_fail_the_session() {
    use dcp::pdu::type_id::{STC_DEREGISTER, STC_RESET, STC_STOP};
    let script = Script {
        drop_first_answer_to: &[STC_STOP, STC_RESET, STC_DEREGISTER],
        ..Script::default()
    };
    let ((), dropped) = with_scripted_slave(script, quick, |m| {
        m.initialize(&[0.0]).unwrap();
        m.run(0).unwrap();
        assert_eq!(run_steps(m, 3).unwrap(), expected(3, 1.0));
        m.stop().unwrap();
        assert_eq!(m.slave_state(), State::Stopped);
        // the slave executed STC_deregister and forgot this master; the resent copy is
        // refused as from a stranger (0x1003), and INF_state says ALIVE: deregistered
        m.deregister().unwrap();
        assert_eq!(m.slave_state(), State::Alive);
        assert!(m.counters().resends >= 3, "{:?}", m.counters());
    });
    assert_eq!(dropped, vec![STC_STOP, STC_RESET, STC_DEREGISTER]);
}

#[test]
fn the_initial_outputs_are_those_of_the_initialisation_exchange() {
    with_scripted_slave(Script::default(), settings, |m| {
        assert_eq!(m.initialize(&[0.25]).unwrap(), vec![0.25]);
        m.run(0).unwrap();
        assert_eq!(m.step(&[1.0], 2).unwrap(), vec![0.25 + 0.002]);
        m.stop().unwrap();
        m.deregister().unwrap();
        let c = m.counters();
        assert_eq!((c.resends, c.state_polls), (0, 0), "{c:?}");
    });
}

#[test]
fn a_step_whose_inputs_never_arrive_is_refused_after_the_set_number_of_resends() {
    use dcp::pdu::type_id::DAT_INPUT_OUTPUT;
    // the slave hears the initial inputs (sent before STC_initialize), no input of the run
    let script = Script {
        lose_in: Some(pick(DAT_INPUT_OUTPUT, 2, true)),
        ..Script::default()
    };
    with_scripted_slave(script, quick, |m| {
        m.initialize(&[0.0]).unwrap();
        m.run(0).unwrap();
        let e = m.step(&[1.0], 2).unwrap_err();
        assert_eq!(
            e,
            LinkError::Refused {
                request: "STC_do_step".into(),
                code: ErrorCode::ProtocolErrorGeneric
            }
        );
        // the inputs and the step sent again `retries` times, then the refusal is the answer
        assert_eq!(m.counters().input_resends, 3, "{:?}", m.counters());
        assert_eq!(m.slave_state(), State::Running, "nothing was computed");
    });
}

#[test]
fn a_lost_output_pdu_is_asked_for_again_and_comes_back_the_same() {
    use dcp::pdu::type_id::DAT_INPUT_OUTPUT;
    // the slave's second output PDU (the first step's; the first is the initial output) is lost
    let script = Script {
        lose_out: Some(pick(DAT_INPUT_OUTPUT, 2, false)),
        ..Script::default()
    };
    with_scripted_slave(script, quick, |m| {
        m.initialize(&[0.0]).unwrap();
        m.run(0).unwrap();
        assert_eq!(run_steps(m, 3).unwrap(), expected(3, 1.0));
        let c = m.counters();
        assert_eq!((c.resends, c.state_polls), (1, 0), "{c:?}");
        assert_eq!(m.slave_state(), State::Running);
    });
}

#[test]
fn outputs_that_never_come_fail_the_step_naming_them() {
    use dcp::pdu::type_id::DAT_INPUT_OUTPUT;
    let script = Script {
        lose_out: Some(pick(DAT_INPUT_OUTPUT, 2, true)),
        ..Script::default()
    };
    with_scripted_slave(script, quick, |m| {
        m.initialize(&[0.0]).unwrap();
        m.run(0).unwrap();
        let t0 = Instant::now();
        let e = m.step(&[1.0], 2).unwrap_err();
        assert_eq!(
            e,
            LinkError::Timeout {
                request: "STC_send_outputs (the outputs)".into(),
                attempts: 4,
                waited: Duration::from_millis(200),
            }
        );
        assert!(t0.elapsed() >= Duration::from_millis(200));
        assert_eq!(m.counters().resends, 3);
    });
}

#[test]
fn a_lost_notification_after_the_outputs_is_asked_for() {
    use dcp::pdu::type_id::NTF_STATE_CHANGED;
    // notifications: CONFIGURATION, PREPARING, PREPARED, CONFIGURING, CONFIGURED, INITIALIZING,
    // INITIALIZED, SENDING_I, CONFIGURED, SYNCHRONIZING, SYNCHRONIZED, RUNNING, COMPUTING,
    // COMPUTED, SENDING_D, RUNNING: the 16th (RUNNING after the first step's outputs) is lost
    let script = Script {
        lose_out: Some(pick(NTF_STATE_CHANGED, 16, false)),
        ..Script::default()
    };
    with_scripted_slave(script, quick, |m| {
        m.initialize(&[0.0]).unwrap();
        m.run(0).unwrap();
        assert_eq!(m.counters().state_polls, 0);
        assert_eq!(run_steps(m, 2).unwrap(), expected(2, 1.0));
        let c = m.counters();
        assert_eq!((c.resends, c.state_polls), (0, 1), "{c:?}");
    });
}

#[test]
fn a_step_without_outputs_needs_only_the_state() {
    let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    let (ports, slave) = scripted_slave(Script::default(), stop.clone());
    let mut b = binding(1.0);
    b.outputs.clear();
    let mut s = quick(ports.control);
    s.reply_timeout = Duration::from_secs(2);
    let mut m = Master::connect(s, &description(ports.control), &b).unwrap();
    let t0 = Instant::now();
    assert_eq!(m.initialize(&[0.0]).unwrap(), Vec::<f64>::new());
    m.run(0).unwrap();
    for k in 1..=3 {
        assert_eq!(m.step(&[f64::from(k)], 2).unwrap(), Vec::<f64>::new());
    }
    // no step waits for outputs that cannot come (each such wait would be a reply timeout)
    assert!(t0.elapsed() < Duration::from_secs(2), "{:?}", t0.elapsed());
    let c = m.counters();
    assert_eq!((c.resends, c.state_polls), (0, 0), "{c:?}");
    drop(m);
    stop.store(true, std::sync::atomic::Ordering::Relaxed);
    slave.join().unwrap();
}

#[test]
fn a_slave_that_failed_between_steps_is_reported_in_its_error_state() {
    // the application fails when the second step's inputs arrive; the notifications of
    // ERROR_HANDLING and ERROR_RESOLVED are lost, so the STC_do_step that follows carries the
    // stale RUNNING; refused with INVALID_STATE_ID, the master asks the state and sends it
    // again with ERROR_RESOLVED, which the state table refuses (0x1003): the error state
    let script = Script {
        fail_at_input: Some(2),
        lose_out: Some(Box::new(|d: &[u8]| {
            matches!(
                dcp::Pdu::decode(d),
                Ok(dcp::Pdu::NtfStateChanged { state_id, .. })
                    if state_id == State::ErrorHandling as u8 || state_id == State::ErrorResolved as u8
            )
        })),
        ..Script::default()
    };
    with_scripted_slave(script, quick, |m| {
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
    });
}

#[test]
fn an_outputs_request_refused_for_its_state_id_asks_the_slaves_state() {
    use dcp::pdu::type_id::STC_SEND_OUTPUTS;
    // a slave whose watchdog trips between STC_do_step and STC_send_outputs answers the latter
    // with INVALID_STATE_ID (its state is no longer COMPUTED): the master asks the state, to
    // report an error state as such (crates/dcp/tests/loopback.rs's heartbeat test meets it
    // when its timing falls that way); here the first STC_send_outputs, the initial outputs',
    // is refused while the slave is INITIALIZED, so the refusal is the error, after one state
    // query
    let script = Script {
        forge_refusal: Some((STC_SEND_OUTPUTS, ErrorCode::InvalidStateId)),
        ..Script::default()
    };
    with_scripted_slave(script, quick, |m| {
        let polls = m.counters().state_polls;
        let e = m.initialize(&[0.0]).unwrap_err();
        assert_eq!(
            e,
            LinkError::Refused {
                request: "STC_send_outputs".into(),
                code: ErrorCode::InvalidStateId
            }
        );
        assert_eq!(m.counters().state_polls, polls + 1, "{:?}", m.counters());
        assert_eq!(m.slave_state(), State::Initialized);
    });
}

#[test]
fn a_refusal_the_slaves_state_does_not_explain_is_reported_as_the_refusal() {
    use dcp::pdu::type_id::STC_INITIALIZE;
    // STC_initialize refused once with 0x1003 although the slave is CONFIGURED (as a slave
    // with another reading of the state table might): INF_state finds the state unchanged
    // and not an error state, so the refusal itself is the error; the next try works
    let script = Script {
        forge_refusal: Some((
            STC_INITIALIZE,
            ErrorCode::ProtocolErrorPduNotAllowedInThisState,
        )),
        ..Script::default()
    };
    with_scripted_slave(script, quick, |m| {
        let e = m.initialize(&[0.0]).unwrap_err();
        assert_eq!(
            e,
            LinkError::Refused {
                request: "STC_initialize".into(),
                code: ErrorCode::ProtocolErrorPduNotAllowedInThisState
            }
        );
        assert_eq!(m.counters().state_polls, 1);
        assert_eq!(m.slave_state(), State::Configured);
        assert_eq!(m.initialize(&[0.5]).unwrap(), vec![0.5]);
    });
}

#[test]
fn a_slave_that_never_reaches_the_awaited_state_is_reported_in_the_state_it_stays_in() {
    let script = Script {
        never_initialized: true,
        ..Script::default()
    };
    with_scripted_slave(script, quick, |m| {
        let e = m.initialize(&[0.0]).unwrap_err();
        assert_eq!(
            e,
            LinkError::SlaveState {
                expected: State::Initialized,
                actual: State::Initializing
            }
        );
        // one state query after each of the 1 + retries waits for a notification
        assert_eq!(m.counters().state_polls, 4, "{:?}", m.counters());
    });
}

#[test]
fn a_resent_request_answered_as_dcplib_does_counts_as_done() {
    use dcp::pdu::type_id::STC_PREPARE;
    // the answer to STC_prepare (and its notifications) lost; the resent copy gets
    // INVALID_SEQUENCE_ID with our id + 1 as the expected one: executed, so done
    let script = Script {
        drop_first_answer_to: &[STC_PREPARE],
        dcplib_resend_answers: true,
        ..Script::default()
    };
    let ((), dropped) = with_scripted_slave(script, quick, |m| {
        assert_eq!(m.slave_state(), State::Configured);
        let c = m.counters();
        assert_eq!(c.resends, 1, "{c:?}");
        assert!(c.state_polls >= 1, "PREPARED asked for: {c:?}");
        m.initialize(&[0.0]).unwrap();
        m.run(0).unwrap();
        assert_eq!(run_steps(m, 2).unwrap(), expected(2, 1.0));
    });
    assert_eq!(dropped, vec![STC_PREPARE]);
}

#[test]
fn data_on_a_port_of_its_own_is_the_slaves_and_garbage_from_it_is_counted() {
    // control and data on two ports of the slave; before each answer an undecodable datagram
    // and an output PDU whose payload is 4 bytes short (its sequence id newer than any real one)
    let short_output = dcp::Pdu::DatInputOutput {
        pdu_seq_id: 30_000,
        data_id: dcp::master::OUTPUT_DATA_ID,
        payload: vec![0; 4],
    };
    let script = Script {
        data_socket: true,
        garbage_before_answers: vec![vec![0xEE, 0x01, 0x02], short_output.encode()],
        ..Script::default()
    };
    with_scripted_slave(script, quick, |m| {
        let before = m.counters().malformed;
        assert!(before > 10, "two per answer of the configuration: {before}");
        m.initialize(&[0.0]).unwrap();
        m.run(0).unwrap();
        assert_eq!(run_steps(m, 3).unwrap(), expected(3, 1.0));
        let c = m.counters();
        // initialize: 2 requests; run: 2; each step: 2, and 1 more per refused STC_do_step
        // (on two sockets a step may overtake its inputs: refused, then sent again); 2 each
        assert_eq!(
            c.malformed,
            before + 2 * (4 + 3 * 2 + c.input_resends),
            "{c:?}"
        );
        assert_eq!((c.foreign, c.resends), (0, 0), "{c:?}");
    });
}

#[test]
fn inputs_overtaken_by_their_step_are_never_taken_for_the_next_steps() {
    // every input PDU arrives after the STC_do_step behind it: each step is refused once, and
    // the inputs and the step are sent again. The copy of the inputs (late too, after the step
    // ran on the first) has the first's data sequence id, so the slave drops it as stale; with
    // a new id it would pass for the next step's inputs, which would then run on these.
    let script = Script {
        data_behind_control: true,
        ..Script::default()
    };
    with_scripted_slave(script, quick, |m| {
        m.initialize(&[0.0]).unwrap();
        m.run(0).unwrap();
        assert_eq!(run_steps(m, 5).unwrap(), expected(5, 1.0));
        assert_eq!(m.counters().input_resends, 5, "{:?}", m.counters());
    });
}

#[test]
fn the_master_drops_and_counts_what_others_send_it() {
    use dcp::Pdu;
    with_scripted_slave(Script::default(), quick, |m| {
        m.initialize(&[0.0]).unwrap();
        m.run(0).unwrap();
        // another socket on the same host sends the master a stop notification, an answer to
        // its next request and outputs
        let spoof = std::net::UdpSocket::bind("127.0.0.1:0").unwrap();
        let to = m.local_addr().unwrap();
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
                spoof.send_to(&p.encode(), to).unwrap();
            }
        }
        assert_eq!(run_steps(m, 3).unwrap(), expected(3, 1.0));
        assert_eq!(m.slave_state(), State::Running);
        assert_eq!(m.counters().foreign, 30, "{:?}", m.counters());
    });
}

#[test]
fn duplicated_outputs_are_dropped_and_counted() {
    use dcp::pdu::type_id::DAT_INPUT_OUTPUT;
    let script = Script {
        duplicate_out: Some(pick(DAT_INPUT_OUTPUT, 1, true)),
        ..Script::default()
    };
    with_scripted_slave(script, quick, |m| {
        m.initialize(&[0.0]).unwrap();
        m.run(0).unwrap();
        assert_eq!(run_steps(m, 4).unwrap(), expected(4, 1.0));
        // the initial outputs and those of the first three steps were read before their
        // copies; the last copy may still be in flight
        let stale = m.counters().stale_outputs;
        assert!((4..=5).contains(&stale), "{:?}", m.counters());
    });
}

/// The master's check of the answering id (`Pdu::sender` against its slave id) removed whole
/// is what this catches (a hand mutant; cargo-mutants mutates inside the condition, not the
/// condition): from the slave's own address, before every answer, a notification of
/// ERROR_HANDLING and
/// a refusal of the request just sent arrive as sender 9. Taken as this slave's, the first
/// would put the master's view of the slave in ERROR_HANDLING and the second would refuse
/// registration; dropped and counted, the run is exact.
#[test]
fn another_ids_answers_from_the_slaves_address_are_dropped_and_counted() {
    let mut wrong = Vec::new();
    for seq in 0..8u16 {
        wrong.push(
            dcp::Pdu::RspNack {
                resp_seq_id: seq,
                sender: 9,
                exp_seq_id: seq,
                error_code: ErrorCode::InvalidSequenceId as u16,
            }
            .encode(),
        );
    }
    wrong.push(
        dcp::Pdu::NtfStateChanged {
            sender: 9,
            state_id: State::ErrorHandling as u8,
        }
        .encode(),
    );
    let script = Script {
        garbage_before_answers: wrong,
        ..Script::default()
    };
    let (counters, _) = with_scripted_slave(script, settings, |m| {
        m.initialize(&[0.0]).unwrap();
        m.run(0).unwrap();
        assert_eq!(run_steps(m, 5).unwrap(), expected(5, 1.0));
        assert_eq!(m.slave_state(), State::Running);
        m.stop().unwrap();
        m.deregister().unwrap();
        m.counters()
    });
    // nine misaddressed datagrams before each of at least the 10 answers of the session
    assert!(counters.misaddressed >= 90, "{counters:?}");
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
    let (port, slave) = spawn_instance_with(Faults::none(), Duration::from_secs(30), |s| {
        make_tunable(&mut s.description)
    });
    let mut desc = description(port);
    make_tunable(&mut desc);
    let b = Binding {
        tunables: vec![(K, DataType::Float64)],
        ..binding(0.5)
    };
    let mut m = Master::connect(settings(port), &desc, &b).unwrap();
    assert_eq!(m.tunables(), [0.5], "the configured value");
    m.initialize(&[0.0]).unwrap();
    m.run(0).unwrap();
    let mut y = 0.0;
    for i in 1..=200 {
        if i == 101 {
            assert!(m.set_tunables(&[2.0]).unwrap(), "a change");
        }
        if i == 150 {
            assert!(
                !m.set_tunables(&[2.0]).unwrap(),
                "the same value is no change"
            );
        }
        let k = if i <= 100 { 0.5 } else { 2.0 };
        y += k * (i as f64) * 0.002;
        assert_eq!(m.step(&[i as f64], 2).unwrap(), [y], "step {i}");
    }
    let sent = m.counters().parameter_pdus;
    assert_eq!(sent, u64::from(dcp::master::PARAMETER_COPIES));
    let e = m.set_tunables(&[1.0, 2.0]).unwrap_err().to_string();
    assert!(e.contains("2 tunable parameter values for 1"), "{e}");
    m.stop().unwrap();
    m.deregister().unwrap();
    drop(m);
    let (state, counters, _) = slave.join().unwrap();
    assert_eq!(state, State::Alive);
    // the copies after the first are duplicates to the slave: dropped, counted
    assert_eq!(counters.stale_data, sent - 1, "{counters:?}");
    assert_eq!(
        (counters.refused, counters.missed_data),
        (0, 0),
        "{counters:?}"
    );
}

#[test]
fn a_binding_may_tune_only_what_the_slave_declares_tunable() {
    let desc = description(9);
    let b = Binding {
        tunables: vec![(K, DataType::Float64)],
        ..binding(0.5)
    };
    let e = match Master::connect(settings(9), &desc, &b) {
        Err(e) => e.to_string(),
        Ok(_) => panic!("a fixed parameter was configured as tunable"),
    };
    assert!(
        e.contains("no tunable parameter with value reference 3"),
        "{e}"
    );
}
