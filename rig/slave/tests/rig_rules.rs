//! The rig slave's own rules, through a DCP master on loopback: each input clamped to its own
//! range (and counted), the rig program's fault zeroing the inputs and stopping the run, the
//! heartbeat monitor's fault kept for the program (`last_fault`), and the authenticated mode
//! switched on by `set_key`.

use dcp::dcpx::{Causality, UdpEndpoints, Variable};
use dcp::master::{Binding, Master, MasterSettings};
use dcp::{DataType, ErrorCode, OpMode, SlaveDescription, State};
use rig_slave::{RigConfig, RigEvent, RigSlave};
use std::net::{Ipv4Addr, SocketAddrV4};
use std::sync::mpsc;
use std::thread;
use std::time::Duration;

const U1: u64 = 1;
const U2: u64 = 2;
const Y: u64 = 10;

fn description(heartbeat_ms: u32) -> SlaveDescription {
    let var = |name: &str, vr, causality, start, range: Option<(f64, f64)>| Variable {
        start,
        min: range.map(|r| r.0),
        max: range.map(|r| r.1),
        ..Variable::new(name, vr, causality, DataType::Float64)
    };
    SlaveDescription {
        name: "two-ranges".into(),
        uuid: *b"rig-rules-uuid-0",
        description: String::new(),
        op_modes: vec![OpMode::Nrt],
        resolutions: vec![(1, 1000)],
        default_steps: 2,
        heartbeat: Some((heartbeat_ms, 1000)),
        udp: Some(UdpEndpoints {
            control_host: Some("127.0.0.1".into()),
            control_port: None,
            data_ports: vec![],
            param_ports: vec![],
            max_pdu_size: 65_507,
        }),
        can_monitor_heartbeat: true,
        can_handle_reset: true,
        variables: vec![
            // two inputs with different ranges: each is clamped to its own
            var("u1", U1, Causality::Input, Some(0.0), Some((-1.0, 1.0))),
            var("u2", U2, Causality::Input, Some(0.0), Some((-5.0, 5.0))),
            var("y", Y, Causality::Output, None, None),
        ],
    }
}

/// What the rig program saw at each step: the inputs as it must apply them.
type Seen = Vec<(f64, f64)>;

/// A rig program's run: what it saw, its clamp count, its last fault, its final state, the
/// inputs as they read after the run and the datagrams the authenticated mode dropped.
type RigRun = (Seen, u64, Option<String>, State, (f64, f64), u64);

/// A rig program: applies u1 + u2 as the output, calls `fail` at step `fail_at` (if any),
/// and returns what it saw, its clamp count, its last fault and its final state.
fn rig_program(
    desc: SlaveDescription,
    key: Option<Vec<u8>>,
    fail_at: Option<usize>,
    ready: mpsc::Sender<u16>,
) -> thread::JoinHandle<RigRun> {
    thread::spawn(move || {
        let mut rig = RigSlave::open(RigConfig {
            description: desc,
            bind: SocketAddrV4::new(Ipv4Addr::LOCALHOST, 0),
            silence_timeout: None,
            forget_after: Some(Duration::from_millis(300)),
            faults: dcp::udp::Faults::none(),
            key: None,
        })
        .unwrap();
        if let Some(k) = &key {
            rig.set_key(Some(k)).unwrap();
        }
        ready.send(rig.port()).unwrap();
        let mut seen = Vec::new();
        let end = std::time::Instant::now() + Duration::from_secs(10);
        while std::time::Instant::now() < end {
            let Some(ev) = rig.wait(Duration::from_millis(20)).unwrap() else {
                continue;
            };
            match ev {
                RigEvent::Initialize => {
                    rig.set_output(Y, 0.0);
                    rig.initialized();
                }
                RigEvent::Step { steps, dt } => {
                    // the step's length in seconds: its ticks at the 1 ms resolution
                    assert_eq!(dt, f64::from(steps) * 1e-3, "{steps} ticks");
                    let (a, b) = (rig.input(U1), rig.input(U2));
                    seen.push((a, b));
                    if fail_at == Some(seen.len()) {
                        rig.fail(ErrorCode::ProtocolErrorGeneric);
                        continue;
                    }
                    rig.set_output(Y, a + b);
                    rig.step_done();
                }
                RigEvent::Reset if rig.state() == State::Alive => break,
                _ => {}
            }
        }
        let after = (rig.input(U1), rig.input(U2));
        let fault = rig.last_fault().map(|f| f.1.clone());
        let auth = rig.auth_counters();
        let dropped = auth.bad_tag + auth.replayed;
        (
            seen,
            rig.clamped_inputs(),
            fault,
            rig.state(),
            after,
            dropped,
        )
    })
}

fn connect(
    port: u16,
    desc: &SlaveDescription,
    key: Option<Vec<u8>>,
) -> Result<Master, dcp::LinkError> {
    let settings = MasterSettings {
        reply_timeout: Duration::from_millis(100),
        retries: 3,
        key,
        ..MasterSettings::new(SocketAddrV4::new(Ipv4Addr::LOCALHOST, port))
    };
    let binding = Binding {
        inputs: vec![(U1, DataType::Float64), (U2, DataType::Float64)],
        outputs: vec![(Y, DataType::Float64)],
        parameters: vec![],
        tunables: vec![],
    };
    Master::connect(settings, desc, &binding)
}

/// A rig program for `desc` (see `rig_program`) and a master that has initialised and
/// started a run on it.
fn running(
    desc: &SlaveDescription,
    fail_at: Option<usize>,
) -> (thread::JoinHandle<RigRun>, Master) {
    let (tx, rx) = mpsc::channel();
    let rig = rig_program(desc.clone(), None, fail_at, tx);
    let port = rx.recv().unwrap();
    let mut m = connect(port, desc, None).unwrap();
    m.initialize(&[0.0, 0.0]).unwrap();
    m.run(0).unwrap();
    (rig, m)
}

#[test]
fn each_input_is_clamped_to_its_own_range_and_counted() {
    let desc = description(1000);
    let (rig, mut m) = running(&desc, None);
    // u1 past its range of 1, u2 within its range of 5; then both past theirs
    assert_eq!(m.step(&[3.0, 3.0], 2).unwrap(), vec![1.0 + 3.0]);
    assert_eq!(m.step(&[-9.0, 9.0], 2).unwrap(), vec![-1.0 + 5.0]);
    assert_eq!(m.step(&[0.5, -4.0], 2).unwrap(), vec![0.5 - 4.0]);
    m.stop().unwrap();
    m.deregister().unwrap();
    let (seen, clamped, fault, _, after, _) = rig.join().unwrap();
    assert_eq!(seen, [(1.0, 3.0), (-1.0, 5.0), (0.5, -4.0)]);
    assert_eq!(clamped, 3, "each clamped value counted once");
    assert_eq!(fault, None);
    assert_eq!(after, (0.0, 0.0), "outside a run the inputs read zero");
}

#[test]
fn the_rig_programs_fault_zeroes_the_inputs_and_ends_the_run() {
    let desc = description(1000);
    let (rig, mut m) = running(&desc, Some(3));
    m.step(&[0.5, 2.0], 2).unwrap();
    m.step(&[0.5, 2.0], 2).unwrap();
    let e = m.step(&[0.5, 2.0], 2).unwrap_err();
    assert!(e.to_string().contains("error state"), "{e}");
    assert_eq!(m.query_error().unwrap(), ErrorCode::ProtocolErrorGeneric);
    m.deregister().unwrap();
    let (seen, _, _, state, after, _) = rig.join().unwrap();
    assert_eq!(seen.len(), 3);
    assert_eq!(state, State::Alive);
    assert_eq!(after, (0.0, 0.0));
}

#[test]
fn a_missed_heartbeat_zeroes_the_inputs_and_is_kept_as_the_last_fault() {
    let desc = description(50);
    let (rig, mut m) = running(&desc, None);
    m.step(&[0.5, 2.0], 2).unwrap();
    drop(m); // silent: no INF_state for 50 ms, then forgotten after 300 ms more
    let (seen, _, fault, state, after, _) = rig.join().unwrap();
    assert_eq!(seen, [(0.5, 2.0)]);
    let fault = fault.expect("the fault is kept for the program");
    assert!(fault.contains("no heartbeat (INF_state)"), "{fault}");
    assert_eq!(state, State::Alive);
    assert_eq!(after, (0.0, 0.0));
}

#[test]
fn set_key_switches_the_authenticated_mode_on() {
    let desc = description(1000);
    let key = vec![0x5a; 32];
    // a master without the key is not heard at all
    let (tx, rx) = mpsc::channel();
    let rig = rig_program(desc.clone(), Some(key.clone()), None, tx);
    let port = rx.recv().unwrap();
    let e = connect(port, &desc, None)
        .err()
        .expect("no answer without the key");
    assert!(e.to_string().contains("STC_register: no answer"), "{e}");
    // with it, a run
    let mut m = connect(port, &desc, Some(key)).unwrap();
    m.initialize(&[0.0, 0.0]).unwrap();
    m.run(0).unwrap();
    assert_eq!(m.step(&[0.25, 0.5], 2).unwrap(), vec![0.75]);
    m.stop().unwrap();
    m.deregister().unwrap();
    let (seen, .., dropped) = rig.join().unwrap();
    assert_eq!(seen, [(0.25, 0.5)]);
    // the keyless master's STC_register and its 3 resends, then its release of a
    // registration it could not see (STC_deregister, twice), counted as bad tags
    assert_eq!(dropped, 6);
}
