//! Hostile peers (proptest).
//!
//! A hostile master at the slave: random and mutated PDU sequences, mixed with well-formed
//! requests that follow the slave's own state (so that runs reach RUNNING and the error
//! states), data PDUs with any sequence id, datagrams from strangers, and time passing.
//! Whatever comes: no panic, a bounded answer to every datagram, a fault only ever into
//! ERROR_RESOLVED, no answer to a stranger (but a refusal of its STC_register: the slave is
//! taken), only offered data ports bound.
//!
//! A hostile slave at the master, on loopback: a real slave whose every datagram out may be
//! dropped, cut, flipped, duplicated, misaddressed or followed by a random notification or
//! junk. Whatever comes: no panic, every call returns, the whole session within its bound.
//!
//! 64 and 12 cases by default (part of the test command); more with
//! `PROPTEST_CASES=5000 cargo test --release -p dcp --test hostile` (the second takes about
//! 0.13 s a case).

use dcp::dcpx::{Causality, UdpEndpoints, Variable};
use dcp::pdu::Ipv4Endpoint;
use dcp::slave::Outbox;
use dcp::{DataType, Event, OpMode, Pdu, Slave, SlaveDescription, SlaveSettings, State};
use proptest::prelude::*;
use std::net::{Ipv4Addr, SocketAddrV4};
use std::time::{Duration, Instant};

const MASTER: SocketAddrV4 = SocketAddrV4::new(Ipv4Addr::LOCALHOST, 5000);
const STRANGER: SocketAddrV4 = SocketAddrV4::new(Ipv4Addr::LOCALHOST, 5001);
const PORT: u16 = 9;

fn description() -> SlaveDescription {
    let var = |name: &str, vr, causality, start, missed| Variable {
        start,
        max_consec_missed_pdus: missed,
        ..Variable::new(name, vr, causality, DataType::Float64)
    };
    SlaveDescription {
        name: "hostile".into(),
        uuid: *b"0123456789abcdef",
        description: String::new(),
        op_modes: vec![OpMode::Nrt, OpMode::Srt],
        resolutions: vec![(1, 1000)],
        default_steps: 2,
        heartbeat: Some((1, 10)),
        udp: Some(UdpEndpoints {
            control_host: Some("127.0.0.1".into()),
            control_port: Some(PORT),
            data_ports: vec![(PORT, PORT), (9100, 9110)],
            param_ports: vec![],
            max_pdu_size: 65_507,
        }),
        can_monitor_heartbeat: true,
        can_handle_reset: true,
        variables: vec![
            var("u", 1, Causality::Input, Some(0.0), Some(3)),
            var("v", 2, Causality::Input, Some(0.0), None),
            var("y", 10, Causality::Output, None, None),
            var("k", 20, Causality::Parameter, Some(1.0), None),
        ],
    }
}

/// One move of the hostile master.
#[derive(Clone, Debug)]
enum Move {
    /// A well-formed request of kind `kind` (mod the list below), with the slave's state id
    /// unless `wrong_state`, the expected sequence id plus `seq_skew`, receiver `receiver`.
    Request {
        kind: u8,
        seq_skew: i8,
        wrong_state: bool,
        receiver: u8,
        a: u16,
        b: u16,
        vr: u8,
    },
    /// A data PDU.
    Data { seq: u16, data_id: u16, len: u8 },
    /// A well-formed request with one byte changed, or cut short.
    Mutated {
        kind: u8,
        at: u8,
        byte: u8,
        cut: bool,
    },
    /// Bytes of any kind.
    Noise(Vec<u8>),
    /// From another address.
    Stranger(u8),
    /// Time passes (milliseconds), and the slave is polled.
    Wait(u16),
    /// A well-behaved master's whole set-up, from STC_register to RUNNING (NRT or SRT), as
    /// far as the slave's state allows: the way into the deep states.
    Session { srt: bool },
}

/// The requests of a complete set-up (kind numbers of `request`, with their fields).
const SESSION: [(u8, u16, u16, u8); 17] = [
    (0, 0, 0, 0),
    (1, 1, 0, 0),
    (2, 0, 0, 1),
    (2, 0, 1, 2),
    (4, 0, 0, 0),
    (6, 0, 0, 0),
    (3, 1, 0, 10),
    (5, 1, 2, 0),
    (4, 1, 0, 0),
    (7, 1, 0, 0),
    (8, 0, 0, 20),
    (9, 0, 0, 0),
    (10, 0, 0, 0),
    (11, 0, 0, 0),
    (15, 0, 0, 0),
    (12, 1, 0, 0),
    (12, 1, 0, 0),
];

fn moves() -> impl Strategy<Value = Move> {
    prop_oneof![
        6 => (any::<u8>(), -2i8..=2, prop::bool::weighted(0.1), prop::sample::select(vec![0u8, 0, 0, 1]),
              0u16..4, 0u16..4, any::<u8>())
            .prop_map(|(kind, seq_skew, wrong_state, receiver, a, b, vr)| Move::Request {
                kind, seq_skew, wrong_state, receiver, a, b, vr }),
        2 => (any::<u16>(), 0u16..4, 0u8..24).prop_map(|(seq, data_id, len)| Move::Data { seq, data_id, len }),
        1 => (any::<u8>(), any::<u8>(), any::<u8>(), any::<bool>())
            .prop_map(|(kind, at, byte, cut)| Move::Mutated { kind, at, byte, cut }),
        1 => prop::collection::vec(any::<u8>(), 0..40).prop_map(Move::Noise),
        1 => any::<u8>().prop_map(Move::Stranger),
        2 => prop_oneof![4 => 0u16..40, 1 => 0u16..300].prop_map(Move::Wait),
        1 => any::<bool>().prop_map(|srt| Move::Session { srt }),
    ]
}

/// A request of one of 21 kinds, with fields from the move.
fn request(kind: u8, seq: u16, receiver: u8, state_id: u8, a: u16, b: u16, vr: u8) -> Pdu {
    let vr = u64::from(vr % 24);
    let endpoint = |port| Ipv4Endpoint::new(0, SocketAddrV4::new(Ipv4Addr::LOCALHOST, port));
    match kind % 21 {
        0 => Pdu::StcRegister {
            pdu_seq_id: seq,
            receiver,
            state_id,
            slave_uuid: if a == 3 {
                [0; 16]
            } else {
                *b"0123456789abcdef"
            },
            op_mode: if b % 2 == 1 { 1 } else { 2 },
            major_version: 1,
            minor_version: 0,
        },
        1 => Pdu::CfgTimeRes {
            pdu_seq_id: seq,
            receiver,
            numerator: 1,
            denominator: if a == 0 { 7 } else { 1000 },
        },
        2 => Pdu::CfgInput {
            pdu_seq_id: seq,
            receiver,
            data_id: a,
            pos: b,
            target_vr: vr,
            source_data_type: 9,
        },
        3 => Pdu::CfgOutput {
            pdu_seq_id: seq,
            receiver,
            data_id: a,
            pos: b,
            source_vr: vr,
        },
        4 => Pdu::CfgScope {
            pdu_seq_id: seq,
            receiver,
            data_id: a,
            scope: (b % 4) as u8,
        },
        5 => Pdu::CfgSteps {
            pdu_seq_id: seq,
            receiver,
            steps: u32::from(b),
            data_id: a,
        },
        6 => Pdu::CfgSourceNetworkInformation {
            pdu_seq_id: seq,
            receiver,
            data_id: a,
            endpoint: endpoint([PORT, 9100, 9105, 7][b as usize % 4]),
        },
        7 => Pdu::CfgTargetNetworkInformation {
            pdu_seq_id: seq,
            receiver,
            data_id: a,
            endpoint: endpoint(5000),
        },
        8 => Pdu::CfgParameter {
            pdu_seq_id: seq,
            receiver,
            parameter_vr: vr,
            source_data_type: 9,
            payload: 2.0f64.to_le_bytes().to_vec(),
        },
        9 => Pdu::StcPrepare {
            pdu_seq_id: seq,
            receiver,
            state_id,
        },
        10 => Pdu::StcConfigure {
            pdu_seq_id: seq,
            receiver,
            state_id,
        },
        11 => Pdu::StcInitialize {
            pdu_seq_id: seq,
            receiver,
            state_id,
        },
        12 => Pdu::StcRun {
            pdu_seq_id: seq,
            receiver,
            state_id,
            time: i64::from(a) - 1,
        },
        13 | 14 => Pdu::StcDoStep {
            pdu_seq_id: seq,
            receiver,
            state_id,
            steps: u32::from(b),
        },
        15 => Pdu::StcSendOutputs {
            pdu_seq_id: seq,
            receiver,
            state_id,
        },
        16 => Pdu::StcStop {
            pdu_seq_id: seq,
            receiver,
            state_id,
        },
        17 => Pdu::StcReset {
            pdu_seq_id: seq,
            receiver,
            state_id,
        },
        18 => Pdu::StcDeregister {
            pdu_seq_id: seq,
            receiver,
            state_id,
        },
        19 => Pdu::InfError {
            pdu_seq_id: seq,
            receiver,
        },
        _ => Pdu::InfState {
            pdu_seq_id: seq,
            receiver,
        },
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn a_hostile_master_never_breaks_the_slave(seq_moves in prop::collection::vec(moves(), 1..250)) {
        let t0 = Instant::now();
        let mut t = t0;
        let desc = description();
        let mut slave = Slave::new(SlaveSettings::new(desc.clone(), PORT), t);
        let mut out = Outbox::default();
        // the master's view of the next sequence id: the slave's answers tell it
        let mut next: u16 = 0;
        let mut bound: Vec<u16> = Vec::new();
        for m in seq_moves {
            out.datagrams.clear();
            let before = slave.state();
            let id_before = slave.master().map(|_| slave.id());
            let state_now = slave.state() as u8;
            let ev = match m {
                Move::Request { kind, seq_skew, wrong_state, receiver, a, b, vr } => {
                    let seq = next.wrapping_add(seq_skew as u16);
                    let sid = if wrong_state { state_now ^ 1 } else { state_now };
                    let bytes = request(kind, seq, receiver, sid, a, b, vr).encode();
                    let mut bind = |p: u16| { bound.push(p); p != 9105 };
                    slave.handle_binding(&bytes, MASTER, t, &mut out, &mut bind)
                }
                Move::Data { seq, data_id, len } => {
                    let pdu = Pdu::DatInputOutput { pdu_seq_id: seq, data_id, payload: vec![0x3f; len as usize] };
                    slave.handle(&pdu.encode(), MASTER, t, &mut out)
                }
                Move::Mutated { kind, at, byte, cut } => {
                    let mut bytes = request(kind, next, 0, state_now, 0, 0, 1).encode();
                    let i = at as usize % bytes.len();
                    if cut { bytes.truncate(i) } else { bytes[i] = byte }
                    slave.handle(&bytes, MASTER, t, &mut out)
                }
                Move::Noise(bytes) => slave.handle(&bytes, MASTER, t, &mut out),
                Move::Stranger(kind) => {
                    let bytes = request(kind, next, 0, state_now, 0, 0, 1).encode();
                    let n = slave.counters().foreign;
                    let before_master = slave.master();
                    let ev = slave.handle(&bytes, STRANGER, t, &mut out);
                    if before_master == Some(MASTER) {
                        prop_assert_eq!(slave.counters().foreign, n + 1);
                        prop_assert_eq!(slave.master(), Some(MASTER));
                        // a stranger gets no answer, but for STC_register a refusal (0x1003):
                        // the slave is taken
                        let to_stranger: Vec<Pdu> = out.datagrams.iter()
                            .filter(|d| d.0 == STRANGER)
                            .map(|d| Pdu::decode(&d.1).expect("well-formed"))
                            .collect();
                        match Pdu::decode(&bytes) {
                            Ok(Pdu::StcRegister { pdu_seq_id, receiver, .. }) => prop_assert_eq!(
                                to_stranger,
                                vec![Pdu::RspNack { resp_seq_id: pdu_seq_id, sender: receiver, exp_seq_id: 0, error_code: 0x1003 }]
                            ),
                            _ => prop_assert!(to_stranger.is_empty(), "a stranger got an answer: {:?}", to_stranger),
                        }
                    }
                    ev
                }
                Move::Wait(ms) => {
                    t += Duration::from_millis(u64::from(ms));
                    slave.poll(t, &mut out)
                }
                Move::Session { srt } => {
                    let mut ev = None;
                    for &(kind, a, b, vr) in &SESSION {
                        // the heartbeat first, as a master that keeps it
                        for (k, a, b) in [(20, 0, 0), (kind, a, b + u16::from(kind == 0 && srt))] {
                            let bytes = request(k, next, 0, slave.state() as u8, a, b, vr).encode();
                            let mut local = Outbox::default();
                            let e = slave.handle(&bytes, MASTER, t, &mut local);
                            if let Some(Event::Initialize) = e {
                                slave.initialized(&mut local);
                            }
                            ev = ev.or(e);
                            for (_, d) in &local.datagrams {
                                match Pdu::decode(d) {
                                    Ok(Pdu::RspNack { exp_seq_id, .. }) => next = exp_seq_id,
                                    Ok(p) => if let Some(q) = p.response_seq_id() { next = q.wrapping_add(1) },
                                    Err(_) => prop_assert!(false, "a malformed answer"),
                                }
                            }
                        }
                    }
                    ev
                }
            };
            // the application answers as a rig program does
            match ev {
                Some(Event::Initialize) => slave.initialized(&mut out),
                Some(Event::Step { .. }) => slave.step_done(&mut out),
                _ => {}
            }
            // every datagram gets a bounded answer: its response, the notifications of the
            // states it passes through, and at most the outputs of one exchange
            prop_assert!(out.datagrams.len() <= 12, "{} datagrams for one move", out.datagrams.len());
            for (to, d) in &out.datagrams {
                prop_assert!(d.len() <= 64, "a {}-byte datagram", d.len());
                let p = Pdu::decode(d).expect("the slave sends well-formed PDUs");
                // registered before and after: every answer carries the id it was given
                if let (Some(id), Some(_), Some(sender), true) = (id_before, slave.master(), p.sender(), slave.master() == Some(*to)) {
                    prop_assert_eq!(sender, id);
                }
                prop_assert!(*to == MASTER || *to == STRANGER || to.port() == 5000);
                if slave.master().is_some_and(|m| m != *to) {
                    continue; // the refusal of a stranger's STC_register: not the master's sequence
                }
                if let Some(q) = p.response_seq_id() {
                    if let Pdu::RspNack { exp_seq_id, .. } = p {
                        next = exp_seq_id;
                    } else {
                        next = q.wrapping_add(1);
                    }
                }
            }
            if let Some(Event::Fault { .. }) = ev {
                prop_assert_eq!(slave.state(), State::ErrorResolved, "a fault from {:?}", before);
            }
            if slave.state() == State::ErrorHandling {
                prop_assert!(false, "the slave stays in ERROR_HANDLING");
            }
            // only offered ports are ever bound, and one that could not be is not used
            prop_assert!(bound.iter().all(|p| (9100..=9110).contains(p)), "{:?}", bound);
            prop_assert!(slave.data_ports().iter().all(|&p| p == 9100), "{:?}", slave.data_ports());
        }
    }
}

/// A hostile slave at the master: a real slave (sans-I/O) behind a socket whose every
/// outgoing datagram may be dropped, cut, bit-flipped, duplicated, sent with another sender
/// id, or followed by a random notification or random bytes (seeded).
fn hostile_slave(
    seed: u64,
    stop: std::sync::Arc<std::sync::atomic::AtomicBool>,
) -> (u16, std::thread::JoinHandle<()>) {
    let sock = std::net::UdpSocket::bind("127.0.0.1:0").unwrap();
    let port = sock.local_addr().unwrap().port();
    let h = std::thread::spawn(move || {
        let mut rng = fastrand::Rng::with_seed(seed);
        let mut desc = description();
        desc.udp.as_mut().unwrap().control_port = Some(port);
        desc.udp.as_mut().unwrap().data_ports = vec![(port, port)];
        let mut slave = Slave::new(SlaveSettings::new(desc, port), Instant::now());
        let mut buf = dcp::udp::pdu_buffer();
        let end = Instant::now() + Duration::from_secs(20);
        while Instant::now() < end && !stop.load(std::sync::atomic::Ordering::Relaxed) {
            let mut out = Outbox::default();
            let got = dcp::udp::recv_within(&sock, &mut buf, Duration::from_millis(2)).unwrap();
            let ev = match got {
                Some((n, from)) => slave.handle(&buf[..n], from, Instant::now(), &mut out),
                None => slave.poll(Instant::now(), &mut out),
            };
            match ev {
                Some(Event::Initialize) => slave.initialized(&mut out),
                Some(Event::Step { .. }) => slave.step_done(&mut out),
                _ => {}
            }
            for (to, mut d) in out.datagrams {
                match rng.u8(0..20) {
                    0 => continue,
                    1 => d.truncate(rng.usize(0..d.len().max(1))),
                    2 => {
                        let i = rng.usize(0..d.len());
                        d[i] ^= 1 << rng.u8(0..8);
                    }
                    3 => {
                        let _ = sock.send_to(&d, to);
                    }
                    4 if d.len() > 3 && d[0] >= 0xB0 => d[3] = d[3].wrapping_add(1),
                    5 => {
                        let ntf = Pdu::NtfStateChanged {
                            sender: 1,
                            state_id: rng.u8(0..25),
                        };
                        let _ = sock.send_to(&ntf.encode(), to);
                    }
                    6 => {
                        let junk: Vec<u8> = (0..rng.usize(0..30)).map(|_| rng.u8(..)).collect();
                        let _ = sock.send_to(&junk, to);
                    }
                    _ => {}
                }
                let _ = sock.send_to(&d, to);
            }
        }
    });
    (port, h)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, ..ProptestConfig::default() })]

    #[test]
    fn a_hostile_slave_never_hangs_or_breaks_the_master(seed in any::<u64>()) {
        use dcp::master::{Binding, Master, MasterSettings};
        let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
        let (port, slave) = hostile_slave(seed, stop.clone());
        let mut desc = description();
        desc.udp.as_mut().unwrap().control_port = Some(port);
        desc.udp.as_mut().unwrap().data_ports = vec![(port, port)];
        let settings = MasterSettings {
            reply_timeout: Duration::from_millis(5),
            retries: 3,
            ..MasterSettings::new(SocketAddrV4::new(Ipv4Addr::LOCALHOST, port))
        };
        let binding = Binding {
            inputs: vec![(1, DataType::Float64), (2, DataType::Float64)],
            outputs: vec![(10, DataType::Float64)],
            parameters: vec![(20, DataType::Float64, 2.0)],
            tunables: vec![],
        };
        let t0 = Instant::now();
        let mut steps = 0;
        if let Ok(mut m) = Master::connect(settings, &desc, &binding) {
            if m.initialize(&[0.0, 0.0]).is_ok() && m.run(0).is_ok() {
                for k in 0..20 {
                    match m.step(&[k as f64, 0.0], 2) {
                        Ok(y) => { prop_assert_eq!(y.len(), 1); steps += 1; }
                        Err(_) => break,
                    }
                }
            }
            let _ = m.stop();
            let _ = m.deregister();
        }
        stop.store(true, std::sync::atomic::Ordering::Relaxed);
        slave.join().unwrap();
        // every wait is bounded: (retries + 1) x reply_timeout per request, a few per step
        prop_assert!(t0.elapsed() < Duration::from_secs(10), "{:?} for {} steps", t0.elapsed(), steps);
    }
}
