//! Helpers shared by the integration tests of `flexarm` (each test file includes this module
//! and uses what it needs).
#![allow(dead_code)]

use flexarm::arm::{ArmModel, ArmParams, ArmState};
use flexarm::control::{Controller, ControllerParams, Method};

pub fn set_a() -> ArmModel {
    ArmModel::new(&ArmParams::set_a()).unwrap()
}

pub fn excited_state() -> ArmState {
    let mut s = ArmState::at_rest();
    s.pos[0] = 0.3;
    s.pos[1] = -0.7;
    s.pos[2] = 0.012;
    s.pos[3] = -0.002;
    s.vel[0] = 1.1;
    s.vel[1] = -1.6;
    s.vel[2] = 0.05;
    s.vel[3] = 0.08;
    s
}

/// The paper's 2-mode controller with `method`.
pub fn controller(method: Method) -> Controller {
    let mut p = ControllerParams::paper_two_mode();
    p.method = method;
    let nominal = ArmModel::new(&p.nominal).unwrap();
    Controller::new(p, nominal)
}
