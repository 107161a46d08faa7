//! Hostile input to the plant through its C entry points (docs/limits.md): every case ends in
//! its named fmi2Error, each within a bounded time (the call runs on a thread that must answer
//! within 20 s; before the limits, several of these never returned).

mod common;
use common::*;

use fmi_conformance::{Instance, OK, assert_error_logged, within};
use rigid_flexible_arm::description::vr;

#[test]
fn a_huge_communication_step_is_refused_by_the_sub_step_limit() {
    let s = within(20, "doStep h = 1e6", || {
        let s = instance("huge-h");
        s.initialize();
        let st = s.do_step(0.0, 1e6);
        (s, st)
    });
    assert_error_logged(
        &s.0,
        s.1,
        &["fmi2DoStep", "sub-steps", "max_substeps = 100000"],
    );
    // and a limit the user sets is the one that applies
    let s = instance("limit");
    assert_eq!(s.set_integer(vr::integer::MAX_SUBSTEPS, 1), OK);
    s.initialize();
    let st = s.do_step(0.0, 0.002);
    assert_error_logged(
        &s,
        st,
        &["fmi2DoStep", "needs 2e0 sub-steps", "max_substeps = 1"],
    );
}

#[test]
fn denormal_and_absurd_parameters_are_refused_at_set() {
    for (r, x, name) in [
        (vr::real::MAX_INTERNAL_STEP, 5e-324, "(max_internal_step)"),
        (vr::real::EI, 5e-324, "(EI)"),
        (vr::real::EI, 1e12, "(EI)"),
        (vr::real::RHO, 1e300, "(rho)"),
        (vr::real::U1, 1.7e308, "(u1)"),
        (vr::real::Q1_0, 1e3, "(q1_0)"),
    ] {
        let s = instance("absurd");
        let st = s.set_real(r, x);
        assert_error_logged(&s, st, &["fmi2SetReal", name, "outside"]);
    }
}

#[test]
fn a_beam_too_stiff_for_the_smallest_sub_step_is_an_error_not_an_endless_step() {
    let (s, st) = within(20, "stiff beam", || {
        let s = instance("stiff");
        assert_eq!(s.set_real(vr::real::EI, 1e9), OK);
        assert_eq!(s.set_real(vr::real::L2, 0.05), OK);
        assert_eq!(s.set_real(vr::real::GAUGE2_X, 0.04), OK);
        s.initialize();
        let st = s.do_step(0.0, 0.002);
        (s, st)
    });
    assert_error_logged(&s, st, &["fmi2DoStep", "below min_internal_step"]);
}

#[test]
fn a_stale_communication_point_is_refused_whatever_the_step_size() {
    let s = instance("stale");
    s.initialize();
    assert_eq!(s.do_step(0.0, 0.002), OK);
    let st = s.do_step(5.0, 1e300);
    assert_error_logged(
        &s,
        st,
        &["fmi2DoStep", "does not match the end of the last step"],
    );
    let s = instance("overflow");
    s.initialize();
    let st = s.do_step(0.0, f64::MAX);
    assert_error_logged(&s, st, &["fmi2DoStep"]);
}

#[test]
fn a_state_with_a_pending_parameter_that_initialisation_refuses_still_deserialises() {
    // gauge2_x = 0.8 m lies beyond L2 = 0.5 m, which only initialisation can know: the state
    // taken before it restores by bytes as it does by fmi2SetFMUstate, and initialising the
    // restored instance refuses the gauge as the original would.
    let a = instance("pending");
    assert_eq!(a.set_real(vr::real::GAUGE2_X, 0.8), OK);
    let mut st = a.get_state().unwrap();
    let bytes = a.serialize(st);
    let b = instance("restored");
    let mut st2 = std::ptr::null_mut();
    assert_eq!(b.deserialize(&bytes, &mut st2), OK, "{}", b.log.dump());
    assert_eq!(b.set_state(st2), OK);
    assert_eq!(b.setup(0.0), OK);
    let r = b.enter_init();
    assert_error_logged(&b, r, &["fmi2EnterInitializationMode", "gauge2_x", "0.8"]);
    b.free_state(&mut st2);
    a.free_state(&mut st);
    let _: &Instance = &a;
}
