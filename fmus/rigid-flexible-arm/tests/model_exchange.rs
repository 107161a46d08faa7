//! The plant through FMI 2.0 Model Exchange, what only this model can show (the layer's suite,
//! run in conformance.rs, is model-agnostic): the disturbance adds to the torque in the
//! right-hand side as in the Co-Simulation step, and the validity monitor, looking at the
//! completed integrator steps, counts the time outside the domain as Co-Simulation's watch of
//! every sub-step does.

use fmi_conformance::model_exchange::{self, rk4};
use fmi_conformance::{Instance, OK};
use rigid_flexible_arm::description::{self as md, vr::real as r};

fn target() -> model_exchange::Target {
    model_exchange::Target {
        api: fmi_conformance::fmi2_api!(rigid_flexible_arm),
        me: fmi_conformance::fmi2_me_api!(rigid_flexible_arm),
        description: md::DESCRIPTION,
    }
}

#[test]
fn the_disturbance_adds_to_the_torque_in_both_interfaces() {
    // u + d = 0.125 both ways, exactly, on each joint
    for (u_vr, d_vr) in [(r::U1, r::D1), (r::U2, r::D2)] {
        let run_me = |u: f64, d: f64| {
            let m = target().running("me-d");
            assert_eq!(m.s.set_real(u_vr, u), OK);
            assert_eq!(m.s.set_real(d_vr, d), OK);
            m.dx().unwrap()
        };
        assert_eq!(run_me(0.25, -0.125), run_me(0.125, 0.0));
        assert_ne!(run_me(0.25, -0.125), run_me(0.25, 0.0));
        let run_cs = |u: f64, d: f64| {
            let s = Instance::new(target().api, "cs-d", md::GUID);
            s.initialize();
            assert_eq!(s.set_real(u_vr, u), OK);
            assert_eq!(s.set_real(d_vr, d), OK);
            assert_eq!(s.do_step(0.0, 0.002), OK);
            s.get_reals(&[r::THETA1, r::THETA2, r::DTHETA1, r::DTHETA2, r::WORK_INPUT])
        };
        assert_eq!(run_cs(0.25, -0.125), run_cs(0.125, 0.0));
        assert_ne!(run_cs(0.25, -0.125), run_cs(0.25, 0.0));
    }
}

/// The validity summary's "T s outside in total" of a run.
fn time_outside(s: &Instance) -> f64 {
    let e = s
        .log
        .find(&["validity summary", "s outside in total"])
        .unwrap_or_else(|| panic!("no validity summary:\n{}", s.log.dump()));
    let before = e.text.split(" s outside in total").next().unwrap();
    before.rsplit(' ').next().unwrap().parse().unwrap()
}

#[test]
fn the_time_outside_the_domain_is_counted_as_in_co_simulation() {
    // a small-deflection bound of 0.9 % of L2, which the excited first mode crosses at 0.162 s
    // and leaves for a while (docs/fmi.md, "Model Exchange")
    let setup = |s: &Instance| {
        for (vr, x) in [
            (r::THETA2_0, 0.3),
            (r::Q1_0, 0.002),
            (r::DEFLECTION_LIMIT, 0.009),
        ] {
            assert_eq!(s.set_real(vr, x), OK);
        }
    };
    let m = target().instance("me-validity");
    setup(&m.s);
    m.start(0.0);
    for (vr, x) in [(r::U1, 0.2), (r::U2, 0.05)] {
        assert_eq!(m.s.set_real(vr, x), OK);
    }
    // RK4 steps of 0.1 ms, a completed step each 1 ms: the observations of the CS watch
    rk4(&m, 0.0, 1e-4, 10_000, 10);
    assert_eq!(m.s.terminate(), OK);
    let me = time_outside(&m.s);

    let cs = Instance::new(target().api, "cs-validity", md::GUID);
    setup(&cs);
    cs.initialize();
    for (vr, x) in [(r::U1, 0.2), (r::U2, 0.05)] {
        assert_eq!(cs.set_real(vr, x), OK);
    }
    for k in 0..500 {
        let st = cs.do_step(k as f64 * 0.002, 0.002);
        assert!(st == OK || st == fmi_conformance::WARNING);
    }
    assert_eq!(cs.terminate(), OK);
    let cs = time_outside(&cs);
    assert!(cs > 0.01, "the run leaves the domain for a while: {cs} s");
    // the same observation instants, states a 1e-10 apart: the same count to the 1 ms grid
    assert!(
        (me - cs).abs() <= 1e-3 + 1e-9,
        "ME {me} s outside, CS {cs} s"
    );
}
