//! The C ABI from C: examples/c/motor_rig.c is compiled against the generated header and
//! the static library, started, and driven by the DCP master over loopback. Checks: the
//! header in include/ is the one cbindgen generates, the motor follows the clamped torque
//! exactly, and the program sees the master's parameter J, and its change during the run
//! (tunable: DAT_parameter) from the next step on.

use dcp::dcpx::{Causality, UdpEndpoints, Variable};
use dcp::master::{Binding, Master, MasterSettings};
use dcp::{DataType, OpMode, SlaveDescription};
use std::io::{BufRead, BufReader};
use std::net::{Ipv4Addr, SocketAddrV4};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

fn generated_header() -> PathBuf {
    Path::new(env!("OUT_DIR")).join("rig_slave.h")
}

#[test]
fn the_checked_in_header_is_current() {
    let generated = std::fs::read_to_string(generated_header()).unwrap();
    let checked_in = include_str!("../include/rig_slave.h");
    assert!(
        generated == checked_in,
        "include/rig_slave.h is stale: copy {} over it",
        generated_header().display()
    );
}

fn description() -> SlaveDescription {
    let var = |name: &str, vr, causality, start, range: Option<(f64, f64)>| Variable {
        start,
        min: range.map(|r| r.0),
        max: range.map(|r| r.1),
        ..Variable::new(name, vr, causality, DataType::Float64)
    };
    SlaveDescription {
        name: "motor".into(),
        uuid: *b"motor-rig-uuid-0",
        description: "examples/c/motor_rig.c".into(),
        op_modes: vec![OpMode::Nrt],
        resolutions: vec![(1, 1000)],
        default_steps: 2,
        heartbeat: Some((1, 1)),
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
            var("tau", 1, Causality::Input, Some(0.0), Some((-2.0, 2.0))),
            var("angle", 10, Causality::Output, None, None),
            var("omega", 11, Causality::Output, None, None),
            var("tau_applied", 12, Causality::Output, None, None),
            Variable {
                tunable: true,
                ..var("J", 20, Causality::Parameter, Some(1.0), None)
            },
        ],
    }
}

/// The release static library, as a rig program links it (scripts/test.sh builds it with
/// `cargo build --release -p rig-slave` before the tests).
fn static_lib() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/release/librig_slave.a")
}

#[test]
fn the_c_example_serves_a_run() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("c_example");
    std::fs::create_dir_all(&dir).unwrap();
    let exe = dir.join("motor_rig");
    let lib = static_lib();
    assert!(
        lib.exists(),
        "{} is missing: run `cargo build --release -p rig-slave` first",
        lib.display()
    );
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/c/motor_rig.c");
    let status = Command::new("cc")
        .args([
            "-std=c99",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-O2",
            "-D_POSIX_C_SOURCE=200809L",
        ])
        .arg("-I")
        .arg(generated_header().parent().unwrap())
        .arg(&src)
        .arg(&lib)
        .args(["-lpthread", "-ldl", "-lm", "-o"])
        .arg(&exe)
        .status()
        .expect("a C compiler (cc)");
    assert!(status.success(), "compiling {}", src.display());

    let dcpx = dir.join("motor.dcpx");
    let desc = description();
    std::fs::write(&dcpx, desc.to_xml()).unwrap();
    let mut child = Command::new(&exe)
        .arg(&dcpx)
        .arg("20")
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    let mut lines = BufReader::new(child.stdout.take().unwrap()).lines();
    let first = lines.next().unwrap().unwrap();
    let port: u16 = first.strip_prefix("port ").unwrap().parse().unwrap();

    let settings = MasterSettings::new(SocketAddrV4::new(Ipv4Addr::LOCALHOST, port));
    let binding = Binding {
        inputs: vec![(1, DataType::Float64)],
        outputs: vec![
            (10, DataType::Float64),
            (11, DataType::Float64),
            (12, DataType::Float64),
        ],
        parameters: vec![(20, DataType::Float64, 0.5)],
        tunables: vec![(20, DataType::Float64)],
    };
    let mut m = Master::connect(settings, &desc, &binding).unwrap();
    assert_eq!(m.initialize(&[0.0]).unwrap(), vec![0.0, 0.0, 0.0]);
    m.run(0).unwrap();
    // 50 steps at 1 N.m, then 50 steps asking for 10 N.m: the slave clamps to 2; J halved
    // from step 70 on
    let (mut angle, mut omega) = (0.0f64, 0.0f64);
    for k in 0..100 {
        let asked = if k < 50 { 1.0 } else { 10.0 };
        if k == 70 {
            assert!(m.set_tunables(&[0.25]).unwrap());
        }
        let inertia = if k < 70 { 0.5 } else { 0.25 };
        let out = m.step(&[asked], 2).unwrap();
        let tau = asked.min(2.0);
        omega += tau / inertia * 0.002;
        angle += omega * 0.002;
        assert_eq!(out, vec![angle, omega, tau], "step {k}");
    }
    m.stop().unwrap();
    m.deregister().unwrap();
    let last = lines.next().unwrap().unwrap();
    assert_eq!(last, "done 100 0");
    assert!(child.wait().unwrap().success());
}
