//! The rig's safety rules, on the emulator in-process with a DCP master on loopback: zero
//! torque within 20 ms of master silence, torques clamped on the slave whatever the master
//! sends, spoofed commands dropped and counted. Plus: the description shipped with
//! RigProxy.fmu is the emulator's.

use dcp::dcpx::Causality;
use dcp::master::{Binding, Master, MasterSettings};
use dcp::udp::Faults;
use dcp::{Pdu, SlaveDescription, State};
use rig_emulator::description::{arm_rig, shipped};
use rig_emulator::sensors::SensorModel;
use rig_emulator::{Emulator, EmulatorConfig, Summary};
use std::net::{Ipv4Addr, SocketAddrV4};
use std::thread::JoinHandle;
use std::time::Duration;

#[test]
fn the_description_shipped_with_the_proxy_is_the_emulators() {
    let file = include_str!("../../../fmus/rig-proxy/resources/RigidFlexibleArmRig.dcpx");
    assert!(
        file == shipped().to_xml(),
        "stale: run `cargo run -p rig-emulator -- --write-dcpx fmus/rig-proxy/resources/RigidFlexibleArmRig.dcpx`"
    );
    assert_eq!(SlaveDescription::parse(file).unwrap(), shipped());
}

fn start(desc: SlaveDescription) -> (u16, JoinHandle<Summary>) {
    let emu = Emulator::new(EmulatorConfig {
        bind: SocketAddrV4::new(Ipv4Addr::LOCALHOST, 0),
        description: desc,
        silence_timeout: None,
        forget_after: Some(Duration::from_millis(300)),
        faults: Faults::none(),
        sensors: SensorModel::default(),
        restart_after_steps: None,
        max_runs: Some(1),
        max_time: Duration::from_secs(20),
        key: None,
        trace: None,
    })
    .unwrap();
    let port = emu.port();
    (port, std::thread::spawn(move || emu.run()))
}

fn connect(desc: &SlaveDescription, port: u16) -> Master {
    connect_with(desc, port, vec![])
}

/// `connect` with parameters sent at configuration: (DCP value reference, type, value).
fn connect_with(
    desc: &SlaveDescription,
    port: u16,
    parameters: Vec<(u64, dcp::DataType, f64)>,
) -> Master {
    try_connect(desc, port, parameters).unwrap()
}

/// `connect_with`, its failure returned.
fn try_connect(
    desc: &SlaveDescription,
    port: u16,
    parameters: Vec<(u64, dcp::DataType, f64)>,
) -> Result<Master, dcp::LinkError> {
    let settings = MasterSettings::new(SocketAddrV4::new(Ipv4Addr::LOCALHOST, port));
    let of = |c: Causality| -> Vec<_> {
        desc.variables
            .iter()
            .filter(|v| v.causality == c)
            .map(|v| (v.vr, v.data_type))
            .collect()
    };
    let binding = Binding {
        inputs: of(Causality::Input),
        outputs: vec![(desc.variable("theta1").unwrap().vr, dcp::DataType::Float64)],
        parameters,
        tunables: vec![],
    };
    let mut m = Master::connect(settings, desc, &binding)?;
    m.initialize(&[0.0; 4])?;
    m.run(0)?;
    Ok(m)
}

#[test]
fn master_silence_zeroes_the_torque_within_20_ms() {
    // a 10 ms heartbeat: the monitor fires at the first poll after 10 ms without INF_state
    let desc = arm_rig("127.0.0.1", 0, 1000.0, 10);
    // On a loaded machine the test's own master thread can be descheduled for more than the
    // 10 ms heartbeat between two steps; the slave then (rightly) stops the run before the
    // silence the test means. Such an attempt is repeated, at most five times: a watchdog
    // that fires too early fails every attempt, one that never fires fails the checks below.
    let mut starved = Vec::new();
    let s = loop {
        let (port, emu) = start(desc.clone());
        // (the connection itself can be starved past 10 ms as well: the same retry)
        let early = match try_connect(&desc, port, vec![]) {
            Ok(mut m) => {
                let early = (0..20)
                    .map(|_| m.step(&[5.0, -3.0, 0.0, 0.0], 2))
                    .find_map(Result::err);
                drop(m); // the master falls silent
                early
            }
            Err(e) => Some(e),
        };
        let s = emu.join().unwrap();
        match early {
            None => break s,
            Some(e) if starved.len() < 4 => starved.push(format!("{e} after {} steps", s.steps)),
            Some(e) => panic!("every attempt stopped before the silence: {starved:?}, {e}"),
        }
    };
    assert_eq!(s.steps, 20);
    assert!(
        s.faults
            .iter()
            .any(|f| f.contains("no heartbeat (INF_state)")),
        "{:?}",
        s.faults
    );
    let reaction = s.watchdog_reactions[0];
    println!("watchdog reaction: {:.3} ms", reaction.as_secs_f64() * 1e3);
    assert!(reaction >= Duration::from_millis(10), "{reaction:?}");
    assert!(
        reaction <= Duration::from_millis(20),
        "zero torque after {reaction:?}"
    );
    assert_eq!(s.last_torques, [0.0, 0.0], "the drive is told zero");
    assert_eq!(s.runs, 1, "then the silent master is forgotten");
}

#[test]
fn torques_are_clamped_by_the_slave_whatever_the_master_sends() {
    let desc = arm_rig("127.0.0.1", 0, 2.0, 500);
    let (port, emu) = start(desc.clone());
    let mut m = connect(&desc, port);
    for _ in 0..5 {
        m.step(&[1e6, -1e6, 0.0, 0.0], 2).unwrap();
    }
    let s_before_stop = m.step(&[f64::NAN, 1.5, 0.0, 0.0], 2);
    assert!(s_before_stop.is_ok());
    m.stop().unwrap();
    m.deregister().unwrap();
    let s = emu.join().unwrap();
    assert_eq!(s.steps, 6);
    // the last step: NaN -> 0, 1.5 within the limit
    assert!(s.clamped_inputs >= 10, "{}", s.clamped_inputs);
    assert!(s.faults.is_empty(), "{:?}", s.faults);
    let d = desc.variable("u1").unwrap();
    assert_eq!((d.min, d.max), (Some(-2.0), Some(2.0)));
}

#[test]
fn spoofed_commands_are_dropped_and_counted() {
    let desc = arm_rig("127.0.0.1", 0, 1000.0, 500);
    let (port, emu) = start(desc.clone());
    let mut m = connect(&desc, port);
    let spoof = std::net::UdpSocket::bind("127.0.0.1:0").unwrap();
    let to = SocketAddrV4::new(Ipv4Addr::LOCALHOST, port);
    for k in 0..50u16 {
        let mut payload = Vec::new();
        for x in [500.0f64, 500.0, 0.0, 0.0] {
            payload.extend_from_slice(&x.to_le_bytes());
        }
        let dat = Pdu::DatInputOutput {
            pdu_seq_id: 30_000 + k,
            data_id: 0,
            payload,
        };
        spoof.send_to(&dat.encode(), to).unwrap();
        let stop = Pdu::StcStop {
            pdu_seq_id: k,
            receiver: 0,
            state_id: State::Running as u8,
        };
        spoof.send_to(&stop.encode(), to).unwrap();
        m.step(&[1.0, 0.5, 0.0, 0.0], 2).unwrap();
    }
    assert_eq!(
        m.slave_state(),
        State::Running,
        "the spoofed stops did nothing"
    );
    m.stop().unwrap();
    m.deregister().unwrap();
    let s = emu.join().unwrap();
    assert_eq!(s.steps, 50);
    assert_eq!(s.dropped_foreign, 100);
}

/// What the rig program runs is the plant it was configured as: theta1 through DCP equals the
/// plant model stepped in-process with the same parameter and torques, bit for bit, with the
/// Boolean parameter geometric_stiffening false and true (DCP carries it as a uint8), and the
/// model's messages in the summary are the plant's, at the plant's times; the summary of a run
/// that ends mid-run names the torques of its last step, each joint in its own slot.
#[test]
fn the_rig_runs_the_configured_plant_and_reports_each_joints_last_torque() {
    use fmi_slave::FmuModel;
    use rigid_flexible_arm::adapter::ArmFmu;
    use rigid_flexible_arm::description::vr::{boolean as b, real as r};
    // the reference plant's messages, written as the emulator's summary writes them
    let heard = std::sync::Arc::new(std::sync::Mutex::new(Vec::<String>::new()));
    let sink = heard.clone();
    let log = fmi_slave::logger::Logger::to_sink(
        rigid_flexible_arm::description::DESCRIPTION.log_categories,
        false,
        std::sync::Arc::new(
            move |level: fmi_slave::logger::Level, category: &str, text: &str| {
                sink.lock()
                    .unwrap()
                    .push(format!("{level:?} {category}: {text}"));
            },
        ),
    );
    let mut last = Vec::new();
    for stiffening in [false, true] {
        // a 2 s heartbeat: the run ends at max_time, mid-run, before the monitor would trip
        let desc = arm_rig("127.0.0.1", 0, 1000.0, 2000);
        let emu = Emulator::new(EmulatorConfig {
            bind: SocketAddrV4::new(Ipv4Addr::LOCALHOST, 0),
            description: desc.clone(),
            silence_timeout: None,
            forget_after: None,
            faults: Faults::none(),
            sensors: SensorModel::default(),
            restart_after_steps: None,
            max_runs: None,
            max_time: Duration::from_millis(1500),
            key: None,
            trace: None,
        })
        .unwrap();
        let port = emu.port();
        let emu = std::thread::spawn(move || emu.run());
        let flag = desc.variable("geometric_stiffening").unwrap().vr;
        let mut m = connect_with(
            &desc,
            port,
            vec![(flag, dcp::DataType::Uint8, f64::from(u8::from(stiffening)))],
        );
        let mut plant: ArmFmu = fmi_slave::fresh_model().unwrap();
        plant
            .set_boolean(b::GEOMETRIC_STIFFENING, stiffening)
            .unwrap();
        plant.enter_initialization(0.0, &log).unwrap();
        plant.exit_initialization(&log).unwrap();
        let inputs: Vec<u64> = desc
            .variables
            .iter()
            .filter(|v| v.causality == Causality::Input)
            .map(|v| v.vr)
            .collect();
        let (u1, u2) = (
            desc.variable("u1").unwrap().vr,
            desc.variable("u2").unwrap().vr,
        );
        let torque = [40.0, -25.0];
        let values: Vec<f64> = inputs
            .iter()
            .map(|&vr| match vr {
                _ if vr == u1 => torque[0],
                _ if vr == u2 => torque[1],
                _ => 0.0,
            })
            .collect();
        let mut theta1 = 0.0;
        for k in 0..50 {
            let out = m.step(&values, 2).unwrap();
            theta1 = out[0];
            plant.set_real(r::U1, torque[0]).unwrap();
            plant.set_real(r::U2, torque[1]).unwrap();
            plant.do_step(k as f64 * 0.002, 0.002, &log).unwrap();
            let want = plant.get_real(r::THETA1).unwrap();
            assert_eq!(
                out[0].to_bits(),
                want.to_bits(),
                "stiffening {stiffening}, step {k}: {} against {want}",
                out[0]
            );
        }
        let s = emu.join().unwrap();
        drop(m);
        assert_eq!(s.steps, 50);
        assert_eq!(s.last_torques, torque, "stiffening {stiffening}");
        // and its model's messages are the plant's, at the plant's times
        let seen = std::mem::take(&mut *heard.lock().unwrap());
        assert!(
            !seen.is_empty(),
            "40 N m for 0.1 s leaves the validity domain"
        );
        assert_eq!(s.messages, seen, "stiffening {stiffening}");
        last.push(theta1);
    }
    assert_ne!(
        last[0], last[1],
        "the flag changes the run, so the check above can tell"
    );
}
