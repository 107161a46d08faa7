//! The controller's initialisation checks (alpha < alpha*, p and v odd with 1 < p/v < 2, a
//! stable linearised closed loop) and its parameter checks, each an fmi2Error naming the value.

mod common;
use common::*;

use fmi_conformance::{OK, assert_error_logged};
use ifntsmc::description::vr;

#[test]
fn alpha_at_or_beyond_alpha_star_is_refused_at_initialization() {
    let s = instance("alpha");
    assert_eq!(s.set_real(vr::real::ALPHA, 0.995), OK);
    assert_eq!(s.setup(0.0), OK);
    let st = s.enter_init();
    assert_error_logged(
        &s,
        st,
        &[
            "fmi2EnterInitializationMode",
            "alpha = 0.995",
            "alpha* = 0.990",
        ],
    );
}

#[test]
fn p_over_v_outside_one_two_or_even_exponents_are_refused() {
    type Case<'a> = (&'a [(u32, i32)], &'a [&'a str]);
    let cases: &[Case] = &[
        (&[(vr::integer::P1, 8)], &["p1 = 8", "odd"]),
        (&[(vr::integer::V2, 4)], &["v2 = 4", "odd"]),
        (
            &[(vr::integer::P1, 3), (vr::integer::V1, 1)],
            &["p1/v1 = 3/1", "(1, 2)"],
        ),
        (
            &[(vr::integer::P2, 5), (vr::integer::V2, 7)],
            &["p2/v2 = 5/7", "(1, 2)"],
        ),
    ];
    for (k, (sets, needles)) in cases.iter().enumerate() {
        let s = instance(&format!("pv-{k}"));
        for &(r, x) in *sets {
            assert_eq!(s.set_integer(r, x), OK);
        }
        assert_eq!(s.setup(0.0), OK);
        let st = s.enter_init();
        assert_error_logged(&s, st, needles);
    }
}

#[test]
fn an_unstable_linearised_closed_loop_is_refused_with_its_spectral_radius() {
    let s = instance("unstable");
    assert_eq!(s.set_real(vr::real::KQD21, -4.0), OK);
    assert_eq!(s.setup(0.0), OK);
    assert_eq!(s.enter_init(), OK);
    let st = s.exit_init();
    assert_error_logged(
        &s,
        st,
        &[
            "fmi2ExitInitializationMode",
            "unstable",
            "spectral radius 1.0",
            "Pi_B",
        ],
    );
}

#[test]
fn controller_parameters_are_checked_naming_the_parameter() {
    let s = instance("method-range");
    let st = s.set_integer(vr::integer::METHOD, 5);
    assert_error_logged(&s, st, &["fmi2SetInteger", "(method)", "outside [1, 4]"]);

    let s = instance("n-modes");
    let st = s.set_integer(vr::integer::N_MODES, 3);
    assert_error_logged(&s, st, &["fmi2SetInteger", "(n_modes)"]);

    let s = instance("nonphysical");
    let st = s.set_real(vr::real::EI, -1.0);
    assert_error_logged(&s, st, &["fmi2SetReal", "(EI)"]);

    let s = instance("tau");
    let st = s.set_real(vr::real::VU_TAU, 1.0);
    assert_error_logged(&s, st, &["fmi2SetReal", "(vu_tau)"]);

    let s = instance("fixed");
    s.initialize();
    let st = s.set_real(vr::real::KS1, 10.0);
    assert_error_logged(&s, st, &["fmi2SetReal", "(ks1)", "fixed parameter"]);
}
