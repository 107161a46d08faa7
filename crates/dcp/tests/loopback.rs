//! A master and a slave on loopback sockets: what needs real sockets and a real clock. The
//! socket driver (`Master`) through the whole NRT life cycle, under the faults `SlaveSocket`
//! injects and against a mute socket, SRT on the wall clock, a data port the slave binds, two
//! slaves behind one master socket, the authenticated mode. The protocol's rules themselves
//! (configuration checks, heartbeat, every recovery rule) are tested without sockets on the
//! test's own clock, in tests/session.rs. The slave is a toy (y += k u dt): the protocol is
//! under test, not a model. Every wait is bounded by the settings below.

use dcp::dcpx::{Causality, UdpEndpoints, Variable};
use dcp::master::{Binding, LinkError, Master, MasterSettings};
use dcp::udp::{Faults, SlaveSocket};
use dcp::{DataType, Event, OpMode, Pdu, Slave, SlaveDescription, SlaveSettings, State};
use std::net::{Ipv4Addr, SocketAddrV4};
use std::thread;
use std::time::{Duration, Instant};

const U: u64 = 1;
const Y: u64 = 2;
const K: u64 = 3;

fn description(port: u16) -> SlaveDescription {
    let var = |name: &str, vr, causality, start| Variable {
        start,
        ..Variable::new(name, vr, causality, DataType::Float64)
    };
    SlaveDescription {
        name: "toy".into(),
        uuid: *b"0123456789abcdef",
        description: String::new(),
        op_modes: vec![OpMode::Nrt, OpMode::Srt],
        resolutions: vec![(1, 1000)],
        default_steps: 2,
        heartbeat: Some((1, 2)),
        udp: Some(UdpEndpoints::one_port("127.0.0.1", port)),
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
                    // initial y = the initial u
                    y = slave.value(U).unwrap();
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
fn an_nrt_run_from_register_to_deregister_is_exact() {
    // every operation of the socket driver once: the protocol behind it is tests/session.rs's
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
    assert_eq!(m.slave_state(), State::Configured);
    assert_eq!(m.local_addr().unwrap().ip(), &Ipv4Addr::LOCALHOST);
    // half the description's 0.5 s
    assert_eq!(m.heartbeat_period(), Some(Duration::from_millis(250)));
    assert_eq!(m.tunables(), [0.5]);
    assert_eq!(
        m.initialize(&[0.25]).unwrap(),
        vec![0.25],
        "the toy starts at u"
    );
    m.run(0).unwrap();
    assert_eq!(m.slave_state(), State::Running);
    let mut y = 0.25;
    for i in 1..=200 {
        if i == 101 {
            assert!(m.set_tunables(&[2.0]).unwrap(), "a change");
            assert!(
                !m.set_tunables(&[2.0]).unwrap(),
                "the same value is no change"
            );
            assert_eq!(m.tunables(), [2.0]);
        }
        let k = if i <= 100 { 0.5 } else { 2.0 };
        y += k * (i as f64) * 0.002;
        assert_eq!(
            m.step(&[i as f64], 2).unwrap(),
            [y],
            "step {i}: exact, lock-step"
        );
    }
    thread::sleep(Duration::from_millis(260));
    assert!(m.heartbeat_if_due().unwrap(), "a heartbeat after 260 ms");
    assert!(!m.heartbeat_if_due().unwrap(), "and not again at once");
    m.stop().unwrap();
    m.deregister().unwrap();
    assert_eq!(m.slave_state(), State::Alive);
    let c = m.counters();
    assert_eq!((c.resends, c.input_resends, c.foreign), (0, 0, 0), "{c:?}");
    assert_eq!(c.parameter_pdus, u64::from(dcp::master::PARAMETER_COPIES));
    assert_eq!(m.auth_counters(), dcp::auth::AuthCounters::default());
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
    // one seed on sockets (tests/session.rs runs five in memory)
    lossy_run(7);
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
