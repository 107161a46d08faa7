//! Helpers shared by this FMU's test files: its entry points linked in-process, a checked
//! instance, and the stepping loop the plant tests share.
#![allow(dead_code)]

use fmi_conformance::{Fmi2Api, Instance, OK};
use rigid_flexible_arm::description::{self as md, vr};

pub fn api() -> Fmi2Api {
    fmi_conformance::fmi2_api!(rigid_flexible_arm)
}

pub fn instance(name: &str) -> Instance {
    Instance::new(api(), name, md::GUID)
}

/// Steps `from..to` at 2 ms with small sinusoidal torques, asserting OK.
pub fn run_steps(s: &Instance, from: usize, to: usize) {
    for k in from..to {
        let t = k as f64 * 0.002;
        assert_eq!(s.set_real(vr::real::U1, 0.2 * (5.0 * t).sin()), OK);
        assert_eq!(s.set_real(vr::real::U2, 0.1 * (3.0 * t).cos()), OK);
        assert_eq!(s.do_step(t, 0.002), OK, "{}", s.log.dump());
    }
}
