//! IFNTSMC.fmu on the sensor path (state_source = 1): the law runs on the state the estimator
//! rebuilds from theta1, theta2, strain1, strain2 (src/estimator.rs with the nominal model),
//! the other state inputs are ignored, the estimator's memory advances at doStep, and gauges
//! that cannot resolve the modes are refused at initialisation with a message.

mod common;
use common::*;

use flexarm::arm::ArmModel;
use flexarm::control::{ControlInputs, Controller, ControllerParams, Memory};
use flexarm::estimator::{EstimatorMemory, EstimatorParams, StateEstimator};
use fmi_conformance::{OK, assert_error_logged};
use ifntsmc::description::vr;

const SENSING: EstimatorParams = EstimatorParams {
    thickness: 0.0015,
    gauge_x: [0.02, 0.25],
    cutoff_hz: 50.0,
};

#[test]
fn the_law_runs_on_the_estimated_state_and_ignores_the_state_inputs() {
    let s = instance("sensors");
    assert_eq!(s.set_integer(vr::integer::STATE_SOURCE, 1), OK);
    s.initialize();
    let p = ControllerParams::paper_two_mode();
    let nominal = ArmModel::new(&p.nominal).unwrap();
    let c = Controller::new(p, nominal.clone());
    let est = StateEstimator::new(&nominal, &SENSING).unwrap();
    let samples = [
        ([0.10, -0.20], [1.0e-4, -2.0e-5]),
        ([0.11, -0.19], [1.2e-4, -1.0e-5]),
        ([0.13, -0.17], [0.9e-4, 0.5e-5]),
    ];
    let (mut mem, mut est_mem, mut h) = (Memory::default(), EstimatorMemory::default(), 0.0);
    for (k, (theta, strain)) in samples.iter().enumerate() {
        for (r, x) in [
            (vr::real::THETA1, theta[0]),
            (vr::real::THETA2, theta[1]),
            (vr::real::STRAIN1, strain[0]),
            (vr::real::STRAIN2, strain[1]),
            // state inputs a rig does not have: ignored on the sensor path
            (vr::real::Q1, 99.0),
            (vr::real::DTHETA1, -99.0),
        ] {
            assert_eq!(s.set_real(r, x), OK);
        }
        let (state, next) = est.estimate(*theta, *strain, h, &est_mem);
        let inp = ControlInputs {
            state,
            yd: [0.5, 0.5],
            dyd: [0.0; 2],
            ddyd: [0.0; 2],
        };
        let out = c.evaluate(&inp, &mem);
        let got = s.get_reals(&[vr::real::U1, vr::real::U2, vr::real::S1, vr::real::S2]);
        assert_eq!(
            got,
            vec![out.u[0], out.u[1], out.s[0], out.s[1]],
            "sample {k}"
        );
        assert_eq!(s.do_step(0.002 * k as f64, 0.002), OK);
        mem = Controller::commit(&out, 0.002);
        est_mem = next;
        h = 0.002;
    }
}

#[test]
fn gauges_that_cannot_resolve_the_modes_are_refused_at_initialisation() {
    let s = instance("bad-gauges");
    assert_eq!(s.set_integer(vr::integer::STATE_SOURCE, 1), OK);
    assert_eq!(s.set_real(vr::real::GAUGE1_X, 0.1), OK);
    assert_eq!(s.set_real(vr::real::GAUGE2_X, 0.1), OK);
    assert_eq!(s.setup(0.0), OK);
    let status = s.enter_init();
    assert_error_logged(&s, status, &["state estimator", "cannot resolve 2 mode(s)"]);
    // with the state inputs the gauges are not used: no error
    let s = instance("bad-gauges-unused");
    assert_eq!(s.set_real(vr::real::GAUGE1_X, 0.1), OK);
    assert_eq!(s.set_real(vr::real::GAUGE2_X, 0.1), OK);
    s.initialize();
}
