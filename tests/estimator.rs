//! The state estimator (src/estimator.rs) on what a rig measures: fed the plant's strains and
//! angles along a closed-loop step it tracks q to rounding and the rates within the stated
//! error; the closed loop on the estimator converges, and what it costs against the loop on
//! the exact state is printed and bounded.

mod common;
use common::*;

use flexarm::arm::{ArmModel, ArmParams, ArmState};
use flexarm::closed_loop::{LoopConfig, Measured, simulate, simulate_with, step_metrics};
use flexarm::control::Method;
use flexarm::estimator::{EstimatorMemory, EstimatorParams, StateEstimator};

const GAUGES: EstimatorParams = EstimatorParams {
    thickness: 0.0015,
    gauge_x: [0.02, 0.25],
    cutoff_hz: 50.0,
};

fn cfg<'a>(plant: &'a ArmModel, d: &'a dyn Fn(f64) -> [f64; 2]) -> LoopConfig<'a> {
    LoopConfig {
        h: 0.002,
        duration: 5.0,
        plant,
        initial: ArmState::at_rest(),
        max_internal_step: flexarm::arm::simulator::DEFAULT_MAX_INTERNAL_STEP,
        yd: [0.5, 0.5],
        disturbance: d,
    }
}

#[test]
fn fed_the_plants_strains_the_estimator_tracks_q_and_its_rates() {
    let plant = ArmModel::new(&ArmParams::set_a()).unwrap();
    let est = StateEstimator::new(&plant, &GAUGES).unwrap();
    // the exact-state loop, replayed through the plant run to get the true states
    let c = controller(Method::Ifntsmc);
    let no_d = |_: f64| [0.0, 0.0];
    let trace = simulate(&c, &cfg(&plant, &no_d)).unwrap();
    // re-run the plant with the recorded torques, estimating along the way
    let mut run = flexarm::arm::ArmRun::new(&plant, ArmState::at_rest(), 0.1);
    let mut mem = EstimatorMemory::default();
    let (mut eq, mut nq, mut edq, mut ndq, mut edth, mut ndth) =
        (0.0f64, 0.0f64, 0.0, 0.0, 0.0, 0.0);
    for (k, s) in trace.iter().enumerate() {
        let q = run.state.q();
        let strain = GAUGES
            .gauge_x
            .map(|x| 0.5 * GAUGES.thickness * plant.curvature(x, &q));
        let (e, m) = est.estimate([run.state.pos[0], run.state.pos[1]], strain, 0.002, &mem);
        mem = m;
        eq = eq.max((e.q() - q).norm());
        nq = nq.max(q.norm());
        if k > 10 {
            edq += (e.q_dot() - run.state.q_dot()).norm_squared();
            ndq += run.state.q_dot().norm_squared();
            edth += (e.vel[0] - run.state.vel[0]).powi(2) + (e.vel[1] - run.state.vel[1]).powi(2);
            ndth += run.state.vel[0].powi(2) + run.state.vel[1].powi(2);
        }
        run.step(
            &plant,
            s.u,
            0.002,
            flexarm::arm::simulator::DEFAULT_MAX_INTERNAL_STEP,
            s.t,
        )
        .unwrap();
    }
    let rel_dq = (edq / ndq).sqrt();
    let rel_dth = (edth / ndth).sqrt();
    println!(
        "estimator, IFNTSMC-2 step, 5 s: max |q error| {eq:.2e} (max |q| {nq:.2e}); RMS rate error / RMS rate: modal {:.2} %, joints {:.2} % (cut-off {} Hz)",
        100.0 * rel_dq,
        100.0 * rel_dth,
        GAUGES.cutoff_hz
    );
    assert!(eq <= 1e-12 * nq, "q from the strains to rounding: {eq:e}");
    // the stated errors (measured 15.9 % and 9.2 %: mostly the lag of the backward difference,
    // h / 2, plus the low-pass's tau = 3.2 ms; docs/model.md)
    assert!(rel_dq < 0.18, "modal rates within 18 % RMS: {rel_dq}");
    assert!(rel_dth < 0.12, "joint rates within 12 % RMS: {rel_dth}");
}

#[test]
fn the_closed_loop_on_the_estimator_converges_and_its_cost_is_bounded() {
    let plant = ArmModel::new(&ArmParams::set_a()).unwrap();
    let est = StateEstimator::new(&plant, &GAUGES).unwrap();
    let no_d = |_: f64| [0.0, 0.0];
    for method in [Method::Smc, Method::Ifntsmc] {
        let c = controller(method);
        let exact = step_metrics(&simulate(&c, &cfg(&plant, &no_d)).unwrap(), [0.5, 0.5]);
        let m = Measured {
            estimator: &est,
            thickness: GAUGES.thickness,
            gauge_x: GAUGES.gauge_x,
            sensors: Default::default(),
        };
        let trace = simulate_with(&c, &cfg(&plant, &no_d), Some(&m)).unwrap();
        let sensed = step_metrics(&trace, [0.5, 0.5]);
        println!(
            "{:8} exact state: settle {:.3} / {:.3} s, RMS w {:.3e} m, TV {:.1} / {:.1} N m/s | estimator: settle {:.3} / {:.3} s, RMS w {:.3e} m, TV {:.1} / {:.1} N m/s",
            method.name(),
            exact.settling_time[0],
            exact.settling_time[1],
            exact.rms_tip,
            exact.torque_tv_per_s[0],
            exact.torque_tv_per_s[1],
            sensed.settling_time[0],
            sensed.settling_time[1],
            sensed.rms_tip,
            sensed.torque_tv_per_s[0],
            sensed.torque_tv_per_s[1]
        );
        let last = trace.last().unwrap();
        assert!((last.theta[0] - 0.5).abs() < 5e-3 && (last.theta[1] - 0.5).abs() < 5e-3);
        for j in 0..2 {
            assert!(
                sensed.settling_time[j] < exact.settling_time[j] * 1.2 + 0.05,
                "{method:?} joint {j}"
            );
        }
        assert!(sensed.rms_tip < exact.rms_tip * 1.5, "{method:?}");
    }
}
