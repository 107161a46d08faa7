//! The plant's tunable parameter alpha through RigProxy to the rig: set in step mode, it goes
//! out as DCP's DAT_parameter before the next step's inputs, and the emulator's plant uses it
//! from that step on (the redefined output y2 = theta2 + alpha / L2 * w_tip of each step holds
//! the alpha set before it; tests/fmpy/test_rig_proxy.py compares the run with the plant FMU
//! bit for bit, which cannot be done here: the plant's FMI symbols would collide with the
//! proxy's in one test binary). A rig whose description declares alpha fixed, and a change
//! during initialisation once the rig is configured, are refused with the reason; a DCP master
//! that sends alpha outside the plant's range stops the emulator's run instead of stepping on
//! it.
// The proxy's C entry points are linked into this test and called through raw pointers.
#![allow(unsafe_code)]

mod common;

use common::{Emulator, proxy_instance as instance, write_description};
use dcp::master::{Binding, Master, MasterSettings};
use dcp::{DataType, SlaveDescription};
use fmi_conformance::{ERROR, OK};
use rig_proxy::description::vr;
use std::net::{Ipv4Addr, SocketAddrV4};
use std::path::PathBuf;

const H: f64 = 0.002;

fn description(name: &str) -> PathBuf {
    let path = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    write_description(&path, &[]);
    path
}

fn torque(k: usize) -> (f64, f64) {
    let x = k as f64 * 0.01;
    (0.4 * x.sin(), -0.3 * (0.7 * x).cos())
}

/// alpha before step k (0-based): the plant's start value 0.7, then the changes.
const CHANGES: [(usize, f64); 3] = [(100, 0.1), (101, -0.5), (250, 1.0)];

fn alpha_at(k: usize) -> Option<f64> {
    CHANGES.iter().find(|c| c.0 == k).map(|c| c.1)
}

const WATCHED: [u32; 3] = [vr::real::THETA2, vr::real::W_TIP, vr::real::Y2];

#[test]
fn alpha_set_in_step_mode_reaches_the_rig_at_the_next_step() {
    let n = 300;
    let dcpx = description("tunable.dcpx");
    let text = std::fs::read_to_string(&dcpx).unwrap();
    assert!(text.contains(r#"name="alpha" valueReference="113" variability="tunable""#));
    let emulator = Emulator::start(&["--max-runs", "1"]);
    let s = instance(emulator.port, &dcpx);
    s.initialize();
    let mut rows = Vec::new();
    for k in 0..n {
        if let Some(a) = alpha_at(k) {
            assert_eq!(s.set_real(vr::real::ALPHA, a), OK, "{}", s.log.dump());
        }
        let (u1, u2) = torque(k);
        assert_eq!(s.set_real(vr::real::U1, u1), OK);
        assert_eq!(s.set_real(vr::real::U2, u2), OK);
        assert_eq!(s.do_step(k as f64 * H, H), OK, "{}", s.log.dump());
        rows.push(s.get_reals(&WATCHED));
    }
    assert_eq!(s.terminate(), OK);
    let log = s.log.dump();
    assert!(log.contains("(1 of them tunable during the run)"), "{log}");
    // three changes, each sent with up to three steps, the last two copies duplicates to the
    // rig: the first only once, as the second came with the next step (1 + 3 + 3)
    assert!(log.contains("DAT_parameter sent 7\n"), "{log}");
    // each step's y2 holds the alpha set before it (L2 = 0.5 m, the start value)
    let mut alpha = 0.7;
    for (k, r) in rows.iter().enumerate() {
        alpha = alpha_at(k).unwrap_or(alpha);
        let (theta2, w_tip, y2) = (r[0], r[1], r[2]);
        let want = theta2 + alpha / 0.5 * w_tip;
        assert!(
            (y2 - want).abs() <= 1e-12 * want.abs().max(1e-9),
            "step {k}: y2 {y2}, theta2 + {alpha} / L2 * w_tip = {want}"
        );
    }
    assert!(
        rows[120][1].abs() > 1e-6,
        "a deflection for alpha to act on"
    );
    drop(s);
    let report = emulator.report();
    assert!(report.contains(" faults 0 "), "{report}");
    // the rig saw each copy after the first as a duplicate
    assert!(report.contains(" stale-data 4\n"), "{report}");
}

#[test]
fn alpha_fixed_in_the_rigs_description_or_during_initialisation_is_refused_with_the_reason() {
    // a rig that declares alpha fixed takes it at configuration only
    let dcpx = description("fixed-alpha.dcpx");
    let text = std::fs::read_to_string(&dcpx).unwrap().replace(
        r#"name="alpha" valueReference="113" variability="tunable""#,
        r#"name="alpha" valueReference="113" variability="fixed""#,
    );
    std::fs::write(&dcpx, text).unwrap();
    let emulator = Emulator::start(&[]);
    let s = instance(emulator.port, &dcpx);
    assert_eq!(
        s.set_real(vr::real::ALPHA, 0.2),
        OK,
        "before the connection"
    );
    s.initialize();
    assert_eq!(s.do_step(0.0, H), OK);
    assert_eq!(s.set_real(vr::real::ALPHA, 0.3), ERROR);
    let e = s.log.find(&["alpha"]).expect("the refusal is logged");
    assert!(
        e.text.contains("parameter alpha cannot change")
            && e.text.contains("does not declare it tunable"),
        "{}",
        e.text
    );
    drop(s);
    drop(emulator);

    // a tunable alpha, but the rig configured during initialisation (an output was read)
    let dcpx = description("tunable-init.dcpx");
    let emulator = Emulator::start(&[]);
    let s = instance(emulator.port, &dcpx);
    assert_eq!(s.setup(0.0), OK);
    assert_eq!(s.enter_init(), OK);
    assert!(s.get_real(vr::real::THETA1).is_ok(), "{}", s.log.dump());
    assert_eq!(s.set_real(vr::real::ALPHA, 0.3), ERROR);
    let e = s.log.find(&["alpha"]).expect("the refusal is logged");
    assert!(e.text.contains("during initialisation"), "{}", e.text);
}

#[test]
fn a_dcp_master_that_sends_alpha_outside_its_range_stops_the_run() {
    // (the master leaves without deregistering: forgotten after 0.5 s, the run is over)
    let emulator = Emulator::start(&["--max-runs", "1", "--forget-after-ms", "500"]);
    let dcpx = description("range.dcpx");
    let desc = SlaveDescription::parse(&std::fs::read_to_string(&dcpx).unwrap()).unwrap();
    let vr_of = |name: &str| desc.variable(name).unwrap().vr;
    let binding = Binding {
        inputs: ["u1", "u2", "d1", "d2"]
            .iter()
            .map(|n| (vr_of(n), DataType::Float64))
            .collect(),
        outputs: vec![(vr_of("y2"), DataType::Float64)],
        parameters: vec![],
        tunables: vec![(vr_of("alpha"), DataType::Float64)],
    };
    let settings = MasterSettings::new(SocketAddrV4::new(Ipv4Addr::LOCALHOST, emulator.port));
    let mut m = Master::connect(settings, &desc, &binding).unwrap();
    m.initialize(&[0.0; 4]).unwrap();
    m.run(0).unwrap();
    m.step(&[0.1, 0.0, 0.0, 0.0], 2).unwrap();
    assert!(m.set_tunables(&[5.0]).unwrap());
    let e = m.step(&[0.1, 0.0, 0.0, 0.0], 2).unwrap_err().to_string();
    assert!(e.contains("error state"), "{e}");
    drop(m);
    let report = emulator.report();
    assert!(
        report.contains("alpha = 5 from DAT_parameter is outside its range [-1, 1]"),
        "{report}"
    );
}
