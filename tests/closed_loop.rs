//! Plant and controller in-process (docs/controller.md): every method's step converges and the
//! tip vibration decays, the fuzzy one-sample loop stays free of period-2 oscillation, robustness
//! to model error and disturbance, and the linearised closed loop separating stable from
//! unstable PD gains as the simulation does.

mod common;
use common::*;

use flexarm::arm::{ArmModel, ArmParams, ArmState};
use flexarm::closed_loop::{LoopConfig, Sample, simulate, step_metrics};
use flexarm::control::stability::linearised_closed_loop;
use flexarm::control::{Controller, Method};

fn step(
    c: &Controller,
    plant: &ArmModel,
    duration: f64,
    disturbance: &dyn Fn(f64) -> [f64; 2],
) -> Vec<Sample> {
    let cfg = LoopConfig {
        h: 0.002,
        duration,
        plant,
        initial: ArmState::at_rest(),
        max_internal_step: flexarm::arm::simulator::DEFAULT_MAX_INTERNAL_STEP,
        yd: [0.5, 0.5],
        disturbance,
    };
    simulate(c, &cfg).unwrap()
}

/// Amplitude of a period-2 oscillation of u_j: half the largest |u_k - (u_k-1 + u_k+1)/2|
/// (a period-2 cycle of amplitude A gives 2A; a smooth signal gives about h^2 |u''|).
fn period_two_amplitude(trace: &[Sample], j: usize) -> f64 {
    trace
        .windows(3)
        .map(|w| (w[1].u[j] - 0.5 * (w[0].u[j] + w[2].u[j])).abs() / 2.0)
        .fold(0.0, f64::max)
}

#[test]
fn every_method_converges_to_the_step_and_the_tip_vibration_decays() {
    let plant = ArmModel::new(&ArmParams::set_a()).unwrap();
    println!(
        "method   settle1 settle2  over1%  over2%  peak|w|/L2  rms|w|    TV1/s    TV2/s   peak|u1| peak|u2|  final e2"
    );
    for method in [Method::Smc, Method::Ntsmc, Method::Fntsmc, Method::Ifntsmc] {
        let c = controller(method);
        let trace = step(&c, &plant, 8.0, &|_| [0.0, 0.0]);
        let m = step_metrics(&trace, [0.5, 0.5]);
        println!(
            "{:8} {:7.3} {:7.3} {:7.2} {:7.2} {:10.4} {:9.2e} {:8.2} {:8.2} {:8.2} {:8.2} {:9.2e}",
            method.name(),
            m.settling_time[0],
            m.settling_time[1],
            m.overshoot_pct[0],
            m.overshoot_pct[1],
            m.peak_tip / 0.5,
            m.rms_tip,
            m.torque_tv_per_s[0],
            m.torque_tv_per_s[1],
            m.peak_torque[0],
            m.peak_torque[1],
            m.final_error[1]
        );
        for j in 0..2 {
            assert!(
                m.final_error[j].abs() < 5e-3,
                "{}: joint {j} final error {}",
                method.name(),
                m.final_error[j]
            );
            // Regression bounds, about 10 % above the figures measured on this code with the
            // tuned defaults (joint 1 / joint 2: SMC 2.22 / 1.20 s, NTSMC 2.49 / 2.73 s, FNTSMC
            // 2.26 / 1.79 s, IFNTSMC 2.26 / 1.76 s); an 8 s run would let anything pass.
            let bound = match (method, j) {
                (Method::Smc, 0) => 2.45,
                (Method::Smc, _) => 1.35,
                (Method::Ntsmc, 0) => 2.75,
                (Method::Ntsmc, _) => 3.0,
                (Method::Fntsmc, 0) => 2.5,
                (Method::Fntsmc, _) => 2.0,
                (_, 0) => 2.5,
                _ => 1.95,
            };
            assert!(
                m.settling_time[j] < bound,
                "{}: joint {j} settles in {} s, bound {bound} s",
                method.name(),
                m.settling_time[j]
            );
        }
        let late: Vec<f64> = trace
            .iter()
            .filter(|s| s.t > 7.0)
            .map(|s| s.w_tip.abs())
            .collect();
        let late_peak = late.iter().fold(0.0f64, |a, &b| a.max(b));
        assert!(
            late_peak < 0.05 * m.peak_tip,
            "{}: tip still at {late_peak} of peak {}",
            method.name(),
            m.peak_tip
        );
    }
}

#[test]
fn the_tuned_s_dot_universe_keeps_the_fuzzy_loop_free_of_period_two_oscillation() {
    // sgn(s) in the reaching law chatters at the sample rate by itself (NTSMC has no fuzzy
    // path); the fuzzy compensator must not add to it.
    let plant = ArmModel::new(&ArmParams::set_a()).unwrap();
    let amplitude = |c: &Controller| {
        let trace = step(c, &plant, 3.0, &|_| [0.0, 0.0]);
        let tail = &trace[trace.len() - 500..];
        period_two_amplitude(tail, 0).max(period_two_amplitude(tail, 1))
    };
    let tuned = controller(Method::Ifntsmc);
    let (a_ntsmc, a_tuned) = (amplitude(&controller(Method::Ntsmc)), amplitude(&tuned));
    // The counter-example: a 100x narrower s_dot universe and a larger output universe put the
    // loop gain far above 1.
    let mut narrow = tuned.clone();
    narrow.params.fuzzy.d_sd /= 100.0;
    narrow.params.fuzzy.y = 1.0;
    let a_narrow = amplitude(&narrow);
    println!(
        "period-2 torque amplitude over the last second: NTSMC {a_ntsmc:.3e} N m, IFNTSMC tuned {a_tuned:.3e} N m, narrow s_dot universe {a_narrow:.3e} N m"
    );
    assert!(
        a_tuned <= 1.5 * a_ntsmc + 1e-6,
        "the fuzzy path adds a period-2 oscillation: {a_tuned} vs {a_ntsmc}"
    );
    assert!(
        a_narrow > 20.0 * a_tuned,
        "the narrow universe must chatter ({a_narrow}) for this test to mean anything"
    );
}

#[test]
fn ifntsmc_is_robust_to_a_20_percent_tip_mass_error_and_a_bounded_disturbance() {
    let mut plant_params = ArmParams::set_a();
    plant_params.m_tip = 0.1 * 1.2; // the plant's tip is 20 % heavier than the controller thinks
    let plant = ArmModel::new(&plant_params).unwrap();
    let c = controller(Method::Ifntsmc);
    let d = |t: f64| [0.05 * (2.0 * t).sin(), 0.05 * (3.0 * t).cos()];
    let trace = step(&c, &plant, 8.0, &d);
    let tail: Vec<&Sample> = trace.iter().filter(|s| s.t > 6.0).collect();
    let bound = tail
        .iter()
        .map(|s| (0.5 - s.theta[0]).abs().max((0.5 - s.theta[1]).abs()))
        .fold(0.0, f64::max);
    println!("IFNTSMC, m_tip +20 %, |d| <= 0.05 N m: max |e| over t in [6, 8] s = {bound:.3e} rad");
    assert!(bound < 0.01, "error bound {bound}");
}

#[test]
fn linearised_closed_loop_separates_stable_from_unstable_pd_gains() {
    let c = controller(Method::Ntsmc);
    let stable = linearised_closed_loop(
        &c,
        [0.5, 0.5],
        0.002,
        flexarm::arm::simulator::DEFAULT_MAX_INTERNAL_STEP,
        1e-4,
    )
    .unwrap();
    assert!(stable.spectral_radius < 1.0, "{}", stable.spectral_radius);
    let mut bad = c.clone();
    bad.params.kqd[(1, 0)] = -4.0;
    let unstable = linearised_closed_loop(
        &bad,
        [0.5, 0.5],
        0.002,
        flexarm::arm::simulator::DEFAULT_MAX_INTERNAL_STEP,
        1e-4,
    )
    .unwrap();
    assert!(
        unstable.spectral_radius > 1.0,
        "{}",
        unstable.spectral_radius
    );
    // and the prediction holds in simulation: with the unstable gains the vibration does not
    // decay (the NTSM term's high small-signal gain sustains it), with the tuned ones it does.
    let plant = ArmModel::new(&ArmParams::set_a()).unwrap();
    let late = |c: &Controller| {
        let trace = step(c, &plant, 8.0, &|_| [0.0, 0.0]);
        trace
            .iter()
            .filter(|s| s.t > 7.0)
            .map(|s| s.w_tip.abs())
            .fold(0.0, f64::max)
    };
    let (good, poor) = (late(&c), late(&bad));
    println!("max |w_tip| in [7, 8] s: tuned gains {good:.3e} m, kqd21 = -4: {poor:.3e} m");
    assert!(
        poor > 10.0 * good,
        "kqd21 = -4 should keep the tip vibrating: {poor} vs {good}"
    );
}

#[test]
fn the_linearised_figures_hold_for_their_secant_amplitude_and_only_the_smooth_law_ignores_it() {
    // SMC is smooth at the target: its central secants converge, so the slowest rate does not
    // depend on the amplitude. The NTSM laws contain sig(e_dot)^(2 - r), which has no slope at
    // 0: their figure depends on the amplitude, which is why the FMU reports it together with
    // `lin_amplitude` and the tuning ranks by the cost J of the nonlinear run instead.
    let rates = |method: Method| -> Vec<f64> {
        [1e-3, 1e-4, 1e-6, 1e-8]
            .iter()
            .map(|&a| {
                linearised_closed_loop(
                    &controller(method),
                    [0.5, 0.5],
                    0.002,
                    flexarm::arm::simulator::DEFAULT_MAX_INTERNAL_STEP,
                    a,
                )
                .unwrap()
                .slowest_rate
            })
            .collect()
    };
    let (smc, ntsmc, ifntsmc) = (
        rates(Method::Smc),
        rates(Method::Ntsmc),
        rates(Method::Ifntsmc),
    );
    println!(
        "slowest rate (1/s) at secant amplitudes 1e-3 / 1e-4 / 1e-6 / 1e-8: SMC {smc:.4?}, NTSMC {ntsmc:.4?}, IFNTSMC {ifntsmc:.4?}"
    );
    let spread = |r: &[f64]| {
        let (lo, hi) = r
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                (a.min(x), b.max(x))
            });
        (hi - lo) / hi.abs().max(lo.abs())
    };
    assert!(spread(&smc) < 1e-3, "SMC {smc:?}");
    assert!(spread(&ntsmc) > 0.1, "NTSMC {ntsmc:?}");
    assert!(spread(&ifntsmc) > 0.1, "IFNTSMC {ifntsmc:?}");
}
