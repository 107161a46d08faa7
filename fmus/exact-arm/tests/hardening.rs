//! Hostile input to the exact plant through its C entry points (docs/exact-model.md, "The FMU";
//! docs/limits.md): each case ends in an fmi2Error naming the parameter or the time, within a
//! bounded time, and a failed step loses nothing recorded before it.

use exact_arm::description::{self as md, vr};
use fmi_conformance::{Fmi2Api, Instance, OK, assert_error_logged, within};

fn api() -> Fmi2Api {
    fmi_conformance::fmi2_api!(exact_arm)
}

fn instance(name: &str) -> Instance {
    Instance::new(api(), name, md::GUID)
}

#[test]
fn a_resolution_out_of_range_is_refused_by_name() {
    for (r, x) in [
        (vr::integer::N_MODES, 0),
        (vr::integer::N_MODES, 7),
        (vr::integer::N_NODES, 3),
        (vr::integer::N_NODES, 25),
        (vr::integer::DAMPING_LAW, 2),
    ] {
        let s = instance("resolution");
        let st = s.set_integer(r, x);
        let name = md::DESCRIPTION
            .variable(fmi_slave::description::Fmi2Type::Integer, r)
            .unwrap()
            .name;
        assert_error_logged(&s, st, &["fmi2SetInteger", name]);
    }
}

#[test]
fn a_beam_that_cannot_exist_is_refused_naming_the_parameter() {
    for (r, name) in [
        (vr::real::EI, "EI"),
        (vr::real::RHO, "rho"),
        (vr::real::L2, "L2"),
    ] {
        for x in [0.0, -1.0] {
            let s = instance("beam");
            let st = s.set_real(r, x);
            assert_error_logged(&s, st, &["fmi2SetReal", name]);
        }
    }
    let s = instance("stiffening");
    let st = s.set_boolean(vr::boolean::GEOMETRIC_STIFFENING, false);
    assert_error_logged(&s, st, &["geometric_stiffening = false is refused"]);
    let s = instance("stiffening on");
    assert_eq!(s.set_boolean(vr::boolean::GEOMETRIC_STIFFENING, true), OK);
}

#[test]
fn an_initial_shape_past_a_half_turn_is_refused_at_initialisation() {
    let s = instance("folded");
    // a1 = 2 turns the tip by 2 phi_1'(L2) = 5.3 rad
    assert_eq!(s.set_real(vr::real::Q1_0, 2.0), OK);
    assert_eq!(s.setup(0.0), OK);
    let st = s.enter_init();
    assert_error_logged(&s, st, &["fmi2EnterInitializationMode", "half turn"]);
}

#[test]
fn a_step_that_folds_link_2_fails_naming_the_time_and_keeps_the_last_state() {
    let (s, failed_at, before, st) = within(20, "folding torque", || {
        let s = instance("fold");
        s.initialize();
        let outputs = [vr::real::THETA2, vr::real::W_TIP, vr::real::ENERGY];
        let mut before = s.get_reals(&outputs);
        let mut k = 0;
        loop {
            assert_eq!(s.set_real(vr::real::U2, 400.0), OK);
            let st = s.do_step(k as f64 * 0.002, 0.002);
            if st != OK || k > 2000 {
                return (s, k, before, st);
            }
            before = s.get_reals(&outputs);
            k += 1;
        }
    });
    assert!(failed_at < 2000, "400 N m on joint 2 folds link 2");
    assert_error_logged(&s, st, &["fmi2DoStep", "near t = ", "half turn"]);
    // the outputs still read the last completed step (FMI 2.0 allows getters after fmi2Error)
    let after = s.get_reals(&[vr::real::THETA2, vr::real::W_TIP, vr::real::ENERGY]);
    assert_eq!(after, before);
}

#[test]
fn a_huge_communication_step_is_refused_by_the_sub_step_limit() {
    let (s, st) = within(20, "doStep h = 1e6", || {
        let s = instance("huge-h");
        s.initialize();
        let st = s.do_step(0.0, 1e6);
        (s, st)
    });
    assert_error_logged(
        &s,
        st,
        &["fmi2DoStep", "sub-steps", "max_substeps = 100000"],
    );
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
