//! The plant's own parameter checks: non-physical values named, a gauge outside the link.

mod common;
use common::*;

use fmi_conformance::{OK, assert_error_logged};
use rigid_flexible_arm::description::vr;

#[test]
fn non_physical_parameters_are_rejected_naming_the_parameter() {
    let cases: &[(u32, f64, &str)] = &[
        (vr::real::M_TIP, -0.1, "(m_tip)"),
        (vr::real::M_HUB, -1.0, "(m_hub)"),
        (vr::real::EI, -1.0, "(EI)"),
        (vr::real::EI, 0.0, "(EI)"),
        (vr::real::RHO, 0.0, "(rho)"),
        (vr::real::L2, -0.5, "(L2)"),
        (vr::real::ALPHA, 1.5, "(alpha)"),
    ];
    for (k, &(r, x, name)) in cases.iter().enumerate() {
        let s = instance(&format!("nonphysical-{k}"));
        let st = s.set_real(r, x);
        assert_error_logged(&s, st, &["fmi2SetReal", name]);
    }
    // A gauge outside the link is only known to be wrong once L2 is final: initialization.
    let s = instance("gauge");
    assert_eq!(s.set_real(vr::real::GAUGE2_X, 0.8), OK);
    assert_eq!(s.setup(0.0), OK);
    let st = s.enter_init();
    assert_error_logged(&s, st, &["fmi2EnterInitializationMode", "gauge2_x", "0.8"]);
}
