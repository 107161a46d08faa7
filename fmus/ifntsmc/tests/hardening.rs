//! Hostile input to the controller through its C entry points (docs/limits.md): each case ends
//! in its named fmi2Error (or a finite answer), within a bounded time (a thread that must
//! answer within 20 s; before the limits, several of these stalled or never returned).

mod common;
use common::*;

use fmi_conformance::{ERROR, OK, assert_error_logged, within};
use ifntsmc::description::vr;

#[test]
fn absurd_gains_sub_steps_and_stiffness_are_refused_at_set() {
    for (r, x, name) in [
        (vr::real::MAX_INTERNAL_STEP, 1e-9, "(max_internal_step)"),
        (vr::real::EI, 1e12, "(EI)"),
        (vr::real::KQ22, 1.797e308, "(kq22)"),
        (vr::real::THETA1, 1.7e308, "(theta1)"),
        (vr::real::CHECK_STEP, 100.0, "(check_step)"),
    ] {
        let s = instance("absurd");
        let st = s.set_real(r, x);
        assert_error_logged(&s, st, &["fmi2SetReal", name, "outside"]);
    }
}

#[test]
fn a_nominal_model_too_stiff_for_the_closed_loop_check_is_an_error_in_bounded_time() {
    let (s, st) = within(20, "stiff nominal model", || {
        let s = instance("stiff");
        assert_eq!(s.set_real(vr::real::EI, 1e9), OK);
        assert_eq!(s.setup(0.0), OK);
        assert_eq!(s.enter_init(), OK, "{}", s.log.dump());
        let st = s.exit_init();
        (s, st)
    });
    assert_error_logged(
        &s,
        st,
        &[
            "fmi2ExitInitializationMode",
            "closed-loop check",
            "min_internal_step",
        ],
    );
}

#[test]
fn the_largest_allowed_gains_and_inputs_give_an_answer_in_bounded_time() {
    // kq22 at its bound makes Pi_B huge but finite: the eigenvalue solve must return.
    let (s, st) = within(20, "kq22 = 1e6", || {
        let s = instance("big-gain");
        assert_eq!(s.set_real(vr::real::KQ22, 1e6), OK);
        assert_eq!(s.setup(0.0), OK);
        assert_eq!(s.enter_init(), OK);
        let st = s.exit_init();
        (s, st)
    });
    assert!(st == OK || st == ERROR, "{}", s.log.dump());
    // inputs at their bounds: u is either finite (fmi2OK) or an error naming the variable,
    // never fmi2OK with a NaN or an infinity
    let s = instance("big-inputs");
    s.initialize();
    for r in [
        vr::real::THETA1,
        vr::real::DTHETA1,
        vr::real::DTHETA2,
        vr::real::YD2,
    ] {
        assert_eq!(s.set_real(r, 1e6), OK);
    }
    for out in [
        vr::real::U1,
        vr::real::U2,
        vr::real::S1,
        vr::real::S2,
        vr::real::SDOT2,
        vr::real::UM2,
    ] {
        match s.get_real(out) {
            Ok(x) => assert!(x.is_finite(), "vr {out}: {x}"),
            Err(st) => assert_error_logged(&s, st, &["fmi2GetReal", "non-finite"]),
        }
    }
}
