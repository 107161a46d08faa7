//! The controller core without FMI (../shared/spec/controller.md): Table 1 against the paper's
//! text, fuzzy-map properties, finiteness over random states, the stability checks, the
//! closed-loop step of every method (figures printed), the one-sample fuzzy loop, robustness,
//! and the tuning procedure reproducing the defaults.

use flexarm::arm::{ArmModel, ArmParams, ArmState};
use flexarm::closed_loop::{LoopConfig, Sample, simulate, step_metrics};
use flexarm::control::fuzzy::{LABELS, TABLE_1_AS_PRINTED, compensation, infer_normalised, rule};
use flexarm::control::stability::{check_z, linearised_closed_loop};
use flexarm::control::{ControlInputs, Controller, ControllerParams, FuzzyParams, Memory, Method};
use proptest::prelude::*;

fn controller(method: Method) -> Controller {
    let mut p = ControllerParams::paper_two_mode();
    p.method = method;
    let nominal = ArmModel::new(&p.nominal).unwrap();
    Controller::new(p, nominal)
}

#[test]
fn rule_table_equals_table_1_of_the_paper_cell_by_cell() {
    let paper = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../shared/paper/xu2022-ifntsmc-rigid-flexible-manipulators.txt"
    ))
    .expect("the paper text in ../shared/paper");
    let start = paper
        .find("Table 1. Control rule base.")
        .expect("Table 1 in the paper");
    let rows: Vec<&str> = paper[start..].lines().skip(3).take(7).collect();
    let index = |label: &str| {
        LABELS
            .iter()
            .position(|l| *l == label)
            .map(|k| k as i8 - 3)
            .unwrap_or_else(|| panic!("label {label}"))
    };
    let expected_rows = ["PB", "PM", "PS", "ZO", "NS", "NM", "NB"];
    for (r, line) in rows.iter().enumerate() {
        let cells: Vec<&str> = line.split_whitespace().collect();
        assert_eq!(cells.len(), 8, "row {r}: {line}");
        assert_eq!(cells[0], expected_rows[r]);
        for (c, cell) in cells[1..].iter().enumerate() {
            assert_eq!(
                TABLE_1_AS_PRINTED[r][c],
                index(cell),
                "row s = {}, column s_dot = {}",
                cells[0],
                LABELS[c]
            );
        }
    }
    // and the table is output = sat(i + j, -3..3)
    for i in -3..=3i8 {
        for j in -3..=3i8 {
            assert_eq!(rule(i, j), (i + j).clamp(-3, 3));
        }
    }
}

fn grid() -> impl Iterator<Item = (f64, f64)> {
    (0..=40).flat_map(|a| (0..=40).map(move |b| (-1.2 + 0.06 * a as f64, -1.2 + 0.06 * b as f64)))
}

#[test]
fn fuzzy_map_is_zero_at_the_origin_odd_bounded_and_monotone_within_tolerance() {
    let f = FuzzyParams {
        d_s: 0.5,
        d_sd: 4.0,
        y: 2.0,
        tau: 0.4,
        xi: 0.1,
    };
    for variable in [false, true] {
        assert_eq!(compensation(0.0, 0.0, &f, variable), 0.0);
        let bound = f.y * if variable { 1.0 + f.xi } else { 1.0 };
        for (a, b) in grid() {
            let (s, sd) = (a * f.d_s, b * f.d_sd);
            let u = compensation(s, sd, &f, variable);
            assert!(
                (u + compensation(-s, -sd, &f, variable)).abs() < 1e-12,
                "odd at ({s}, {sd})"
            );
            assert!(u.abs() <= bound, "|u_m| = {u} > {bound}");
        }
    }
    // Max-min inference with centroid: monotone to within 0.5 % of the output bound.
    let tol = 0.005;
    let mut worst: f64 = 0.0;
    for k in 0..=200 {
        let x = -1.0 + 0.01 * k as f64;
        let mut prev_s = infer_normalised(-1.0, x);
        let mut prev_sd = infer_normalised(x, -1.0);
        for m in 1..=400 {
            let y = -1.0 + 0.005 * m as f64;
            let us = infer_normalised(y, x);
            let usd = infer_normalised(x, y);
            worst = worst.max(prev_s - us).max(prev_sd - usd);
            prev_s = us;
            prev_sd = usd;
        }
    }
    println!("largest decrease of the normalised fuzzy map along an input: {worst:.5}");
    assert!(worst <= tol, "not monotone within {tol}: decrease {worst}");
    assert!(infer_normalised(1.0, 1.0) > 0.5 && infer_normalised(0.5, 0.0) > 0.0);
}

fn arb_state() -> impl Strategy<Value = ArmState> {
    let angle = prop_oneof![Just(0.0), -10.0..10.0f64];
    let rate = prop_oneof![Just(0.0), -50.0..50.0f64];
    let q = prop_oneof![Just(0.0), -0.05..0.05f64];
    let qd = prop_oneof![Just(0.0), -5.0..5.0f64];
    (
        angle.clone(),
        angle,
        rate.clone(),
        rate,
        q.clone(),
        q,
        qd.clone(),
        qd,
    )
        .prop_map(|(a, b, c, d, e, f, g, h)| {
            let mut s = ArmState::at_rest();
            s.pos[0] = a;
            s.pos[1] = b;
            s.vel[0] = c;
            s.vel[1] = d;
            s.pos[2] = e;
            s.pos[3] = f;
            s.vel[2] = g;
            s.vel[3] = h;
            s
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, failure_persistence: None, ..ProptestConfig::default() })]
    #[test]
    fn the_law_is_finite_and_within_the_torque_limits_for_any_finite_input(
        state in arb_state(),
        yd in prop_oneof![Just([0.0, 0.0]), Just([0.5, 0.5]), any::<[i8; 2]>().prop_map(|v| [v[0] as f64 * 0.05, v[1] as f64 * 0.05])],
        s_prev in prop_oneof![Just(None), any::<[i8; 2]>().prop_map(|v| Some([v[0] as f64 * 0.1, v[1] as f64 * 0.1]))],
        method in 1..=4i32,
    ) {
        let c = controller(Method::from_index(method).unwrap());
        // e = 0 and e_dot = 0 exactly: the singular set of the printed law.
        let mut at_target = state;
        let (y, y_dot) = flexarm::control::io_form::output(&c.d, &state);
        let cases = [
            ControlInputs { state, yd, dyd: [0.0; 2], ddyd: [0.0; 2] },
            ControlInputs { state, yd: [y[0], y[1]], dyd: [y_dot[0], y_dot[1]], ddyd: [0.0; 2] },
            { at_target.vel.fill(0.0); ControlInputs { state: at_target, yd, dyd: [0.0; 2], ddyd: [0.0; 2] } },
        ];
        for inp in cases {
            let out = c.evaluate(&inp, &Memory { s_prev, h_prev: 0.002 });
            for j in 0..2 {
                prop_assert!(out.u[j].is_finite() && out.s[j].is_finite() && out.u_m[j].is_finite() && out.s_dot[j].is_finite());
                prop_assert!(out.u[j].abs() <= c.params.torque_limit[j]);
            }
            prop_assert!(!out.invalid);
        }
    }
}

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
        max_internal_step: 2.5e-4,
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
            assert!(
                m.settling_time[j] < 8.0,
                "{}: joint {j} did not settle",
                method.name()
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
fn check_z_refuses_a_singular_z() {
    let mut c = controller(Method::Ifntsmc);
    assert!(check_z(&c, [0.5, 0.5]).is_ok());
    // det Z is affine in alpha; find its root by bisection.
    let det = |alpha: f64, c: &mut Controller| {
        c.params.alpha = alpha;
        *c = Controller::new(c.params.clone(), c.nominal.clone());
        let mut s = ArmState::at_rest();
        s.pos[0] = 0.5;
        s.pos[1] = 0.5;
        flexarm::control::io_form::gamma_and_z(&c.nominal, &c.d, &s)
            .1
            .determinant()
    };
    let (mut lo, mut hi) = (0.5, 1.5);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if det(mid, &mut c) > 0.0 {
            lo = mid
        } else {
            hi = mid
        }
    }
    det(lo, &mut c);
    let err = check_z(&c, [0.5, 0.5]).unwrap_err();
    assert!(
        err.contains("Z is singular") && err.contains("det Z"),
        "{err}"
    );
}

#[test]
fn linearised_closed_loop_separates_stable_from_unstable_pd_gains() {
    let c = controller(Method::Ntsmc);
    let stable = linearised_closed_loop(&c, [0.5, 0.5], 0.002, 2.5e-4, 1e-4);
    assert!(stable.spectral_radius < 1.0, "{}", stable.spectral_radius);
    let mut bad = c.clone();
    bad.params.kqd[(1, 0)] = -4.0;
    let unstable = linearised_closed_loop(&bad, [0.5, 0.5], 0.002, 2.5e-4, 1e-4);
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
fn the_tuning_procedure_reproduces_the_defaults() {
    let t = flexarm::control::tuning::tune(&ControllerParams::paper_two_mode()).unwrap();
    println!("{t:#?}");
    let p = ControllerParams::paper_two_mode();
    assert_eq!(p.kq[(1, 0)], t.kq21);
    assert_eq!(p.kqd[(1, 0)], t.kqd21);
    assert_eq!(p.c, [t.c; 2]);
    assert_eq!(
        p.fuzzy,
        FuzzyParams {
            d_s: t.d_s,
            d_sd: t.d_sd,
            y: t.y_ifntsmc,
            tau: t.tau,
            xi: t.xi
        }
    );
    // and the XML's start values are the same numbers
    let start = |name: &str| match flexarm::generated::ifntsmc::DESCRIPTION
        .by_name(name)
        .unwrap()
        .start
    {
        flexarm::fmi2::description::Start::Real(x) => x,
        other => panic!("{other:?}"),
    };
    assert_eq!(start("kq21"), t.kq21);
    assert_eq!(start("kqd21"), t.kqd21);
    assert_eq!(start("c1"), t.c);
    assert_eq!(start("c2"), t.c);
    assert_eq!(start("fz_Ds"), t.d_s);
    assert_eq!(start("fz_Dsd"), t.d_sd);
    assert_eq!(start("fz_Y"), t.y_ifntsmc);
    assert_eq!(start("vu_tau"), t.tau);
    assert_eq!(start("vu_xi"), t.xi);
    // the 1-mode set
    let t1 = flexarm::control::tuning::tune(&ControllerParams::paper_one_mode()).unwrap();
    let p1 = ControllerParams::paper_one_mode();
    assert_eq!(
        (p1.kq[(1, 0)], p1.kqd[(1, 0)], p1.c),
        (t1.kq21, t1.kqd21, [t1.c; 2])
    );
    assert_eq!(
        p1.fuzzy,
        FuzzyParams {
            d_s: t1.d_s,
            d_sd: t1.d_sd,
            y: t1.y_ifntsmc,
            tau: t1.tau,
            xi: t1.xi
        }
    );
}
