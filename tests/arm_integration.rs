//! Time integration of the arm (docs/model.md): energy conservation and balance, the
//! integrator's order and one-step accuracy, one mode, the sub-step count, and the validity
//! monitor.

mod common;
use common::*;

use flexarm::arm::simulator::{ArmRun, DEFAULT_MAX_INTERNAL_STEP, STABILITY_FACTOR, StepError};
use flexarm::arm::{ArmModel, ArmParams, ArmState, MAX_MODES};

/// Max |H(t) - H(0)| / H(0) over a free run of `seconds` with sub-step `h`.
fn free_run_drift(h: f64, seconds: f64) -> f64 {
    let m = ArmModel::new(&ArmParams::set_a().undamped()).unwrap();
    let s0 = excited_state();
    let h0 = m.energy(&s0);
    let mut run = ArmRun::new(&m, s0, 0.1);
    let dt = 0.002;
    let steps = (seconds / dt).round() as usize;
    let mut worst: f64 = 0.0;
    for k in 0..steps {
        run.step(&m, [0.0, 0.0], dt, h, k as f64 * dt).unwrap();
        worst = worst.max((m.energy(&run.state) - h0).abs() / h0);
    }
    worst
}

#[test]
fn free_undamped_energy_drift_is_small_and_falls_at_sixth_order() {
    let default = free_run_drift(DEFAULT_MAX_INTERNAL_STEP, 10.0);
    assert!(
        default < 1e-8,
        "energy drift with default settings over 10 s: {default:e}"
    );
    // Sub-steps below the accuracy bound STABILITY_FACTOR / omega_2 = 2 ms (a larger
    // max_internal_step would be capped to it), large enough that the drift stays far above
    // rounding.
    let coarse = free_run_drift(2.0 * DEFAULT_MAX_INTERNAL_STEP, 10.0);
    let half = default;
    let fine = free_run_drift(0.5 * DEFAULT_MAX_INTERNAL_STEP, 10.0);
    let order1 = (coarse / half).log2();
    let order2 = (half / fine).log2();
    println!(
        "drift: h=2ms {coarse:e}, 1ms {half:e}, 0.5ms {fine:e}; observed orders {order1:.2}, {order2:.2}"
    );
    // The RK6's global error is O(h^6) in phase; its error in the energy (amplitude) of an
    // oscillation is O(h^7). The drift must fall at least at the method's order 6 (with RK4
    // in its place the default drift alone already fails).
    for order in [order1, order2] {
        assert!(
            (5.8..7.6).contains(&order),
            "observed order {order} (drifts {coarse:e}, {half:e}, {fine:e})"
        );
    }
}

#[test]
fn energy_balance_holds_with_damping_and_input_for_every_mode_count_with_and_without_stiffening() {
    for n in 1..=MAX_MODES {
        for stiffening in [false, true] {
            let mut p = ArmParams::set_a();
            p.n_modes = n;
            p.geometric_stiffening = stiffening;
            let m = ArmModel::new(&p).unwrap();
            let mut s0 = excited_state();
            for k in 2..MAX_MODES {
                s0.pos[2 + k] = if k < n { 2e-4 / k as f64 } else { 0.0 };
                s0.vel[2 + k] = if k < n { 0.01 } else { 0.0 };
            }
            if n < 2 {
                s0.pos[3] = 0.0;
                s0.vel[3] = 0.0;
            }
            let mut run = ArmRun::new(&m, s0, 0.1);
            let h0 = m.energy(&s0);
            let dt = 0.002;
            let mut scale: f64 = h0;
            let mut worst: f64 = 0.0;
            for k in 0..1500 {
                let t = k as f64 * dt;
                let tau = [0.3 * (3.0 * t).sin(), -0.2 * (5.0 * t).cos() + 0.05];
                run.step(&m, tau, dt, DEFAULT_MAX_INTERNAL_STEP, t).unwrap();
                let h = m.energy(&run.state);
                scale = scale.max(h);
                let balance = h - h0 - (run.ledger.work_input - run.ledger.dissipated);
                worst = worst.max(balance.abs() / scale);
                assert!(
                    balance.abs() < 1e-8 * scale,
                    "n = {n}, stiffening {stiffening}, t = {t}: H - H0 - (W - D) = {balance:e}"
                );
            }
            println!(
                "n = {n}, stiffening {stiffening}: worst |H - H0 - (W - D)| / H = {worst:.1e}"
            );
            assert!(run.ledger.dissipated > 0.0 && run.ledger.work_input.abs() > 1e-3);
        }
    }
}

#[test]
fn one_communication_step_is_accurate_to_the_stated_tolerance_for_every_mode_count() {
    // docs/plant.md: with the default sub-step (1 ms) one 2 ms step of set A from an excited state
    // is within 5e-10 (rad, m, rad/s, m/s) of a 64x finer integration for the paper's 1 and 2
    // modes (measured 5.6e-15 and 2.4e-11). With more, the sub-step is STABILITY_FACTOR /
    // omega_max and the error is that of the highest mode at omega h = 0.2, so it grows with
    // how hard that mode is excited: here mode k starts at (1e-3 / k^2 m, 0.05 / k m/s), and
    // the bound is 2e-8 (measured: 5.1e-10, 1.8e-9, 1.6e-9, 7.5e-9 for 3 to 6 modes).
    for n in 1..=MAX_MODES {
        for stiffening in [false, true] {
            let mut p = ArmParams::set_a();
            p.n_modes = n;
            p.geometric_stiffening = stiffening;
            let m = ArmModel::new(&p).unwrap();
            let mut s0 = excited_state();
            for k in 2..MAX_MODES {
                s0.pos[2 + k] = if k < n {
                    s0.pos[2 + k].max(1e-3 / (k * k) as f64)
                } else {
                    0.0
                };
                s0.vel[2 + k] = if k < n {
                    s0.vel[2 + k].max(0.05 / k as f64)
                } else {
                    0.0
                };
            }
            if n < 2 {
                s0.pos[3] = 0.0;
                s0.vel[3] = 0.0;
            }
            let substeps = ArmRun::substeps(&m, 0.002, DEFAULT_MAX_INTERNAL_STEP);
            let mut coarse = ArmRun::new(&m, s0, 0.1);
            let mut fine = ArmRun::new(&m, s0, 0.1);
            coarse
                .step(&m, [0.2, -0.1], 0.002, DEFAULT_MAX_INTERNAL_STEP, 0.0)
                .unwrap();
            fine.step(&m, [0.2, -0.1], 0.002, 0.002 / (64 * substeps) as f64, 0.0)
                .unwrap();
            let err = (coarse.state.pos - fine.state.pos)
                .abs()
                .max()
                .max((coarse.state.vel - fine.state.vel).abs().max());
            println!(
                "n = {n}, stiffening {stiffening}: one 2 ms step in {substeps} sub-steps, max state error {err:e}"
            );
            let bound = if n <= 2 { 5e-10 } else { 2e-8 };
            assert!(err < bound, "n = {n}: state error of one step {err:e}");
        }
    }
}

#[test]
fn with_one_mode_the_second_modal_coordinate_stays_exactly_zero() {
    let mut p = ArmParams::set_a();
    p.n_modes = 1;
    let m = ArmModel::new(&p).unwrap();
    let mut s = excited_state();
    s.pos[3] = 0.0;
    s.vel[3] = 0.0;
    let mut run = ArmRun::new(&m, s, 0.1);
    for k in 0..500 {
        run.step(
            &m,
            [0.1, 0.1],
            0.002,
            DEFAULT_MAX_INTERNAL_STEP,
            k as f64 * 0.002,
        )
        .unwrap();
        assert_eq!(run.state.pos[3], 0.0);
        assert_eq!(run.state.vel[3], 0.0);
    }
    assert!(run.state.pos[2] != 0.0);
}

#[test]
fn global_state_error_falls_at_sixth_order() {
    let m = set_a();
    let run_with = |h: f64| {
        let mut run = ArmRun::new(&m, excited_state(), 0.1);
        for k in 0..250 {
            run.step(&m, [0.2, -0.1], 0.002, h, k as f64 * 0.002)
                .unwrap();
        }
        run.state
    };
    let reference = run_with(1e-3 / 32.0);
    let err = |h: f64| {
        let s = run_with(h);
        (s.pos - reference.pos)
            .abs()
            .max()
            .max((s.vel - reference.vel).abs().max())
    };
    // below the accuracy bound 2 ms (see the drift test)
    let (e1, e2) = (err(2e-3), err(1e-3));
    let order = (e1 / e2).log2();
    println!("state error after 0.5 s: h=2ms {e1:e}, 1ms {e2:e}, order {order:.2}");
    assert!((5.7..6.5).contains(&order), "observed order {order}");
}

#[test]
fn substep_count_tolerates_floating_point_noise_in_the_step() {
    let model = ArmModel::new(&ArmParams::set_a()).unwrap();
    // 0.002 / 0.00025 = 8 sub-steps; an importer's time arithmetic may hand over h one ulp
    // above 0.002 (0.0020000000000000018 was seen), which must not add a ninth.
    assert_eq!(ArmRun::substeps(&model, 0.002, 2.5e-4), 8);
    assert_eq!(ArmRun::substeps(&model, 0.002 * (1.0 + 1e-15), 2.5e-4), 8);
    assert_eq!(ArmRun::substeps(&model, 0.0020000000000000018, 2.5e-4), 8);
    // a step really longer than 8 sub-steps still gets 9
    assert_eq!(ArmRun::substeps(&model, 0.002 * (1.0 + 1e-6), 2.5e-4), 9);
    // the same at the default sub-step: 2, not 3
    let d = DEFAULT_MAX_INTERNAL_STEP;
    assert_eq!(ArmRun::substeps(&model, 0.002, d), 2);
    assert_eq!(ArmRun::substeps(&model, 0.0020000000000000018, d), 2);
    assert_eq!(ArmRun::substeps(&model, 0.002 * (1.0 + 1e-6), d), 3);
}

#[test]
fn validity_monitor_flags_fast_spin_and_large_deflection_but_not_a_gentle_run() {
    let m = set_a();
    let omega_soft = m.softening_rate();
    assert!(
        (13.5..14.5).contains(&omega_soft),
        "spec: about 14 rad/s, got {omega_soft}"
    );
    // gentle: small torque pulse
    let mut run = ArmRun::new(&m, ArmState::at_rest(), 0.1);
    let mut events = vec![];
    for k in 0..1000 {
        let tau = if k < 50 { [0.1, 0.05] } else { [0.0, 0.0] };
        events.extend(
            run.step(&m, tau, 0.002, DEFAULT_MAX_INTERNAL_STEP, k as f64 * 0.002)
                .unwrap(),
        );
    }
    assert!(
        events.is_empty() && !run.validity.any_exceeded(),
        "gentle run flagged: {events:?}"
    );
    // fast spin: strong constant torque on joint 2 spins link 2 past omega_soft
    let mut run = ArmRun::new(&m, ArmState::at_rest(), 0.1);
    let mut events = vec![];
    for k in 0..1000 {
        events.extend(
            run.step(
                &m,
                [0.0, 2.0],
                0.002,
                DEFAULT_MAX_INTERNAL_STEP,
                k as f64 * 0.002,
            )
            .unwrap(),
        );
        if run.validity.softening_exceeded {
            break;
        }
    }
    assert!(
        run.validity.softening_exceeded,
        "omega ratio only {}",
        run.validity.omega_ratio
    );
    assert!(
        events
            .iter()
            .any(|e| e.entered && e.limit == flexarm::arm::validity::ValidityLimit::Softening)
    );
    // large deflection: start with w_tip beyond L2/10
    let mut s = ArmState::at_rest();
    s.pos[2] = 0.07 / m.ints.phi_tip[0];
    let run = ArmRun::new(&m, s, 0.1);
    assert!(run.validity.deflection_exceeded && run.validity.deflection_ratio > 1.0);
}

#[test]
fn a_stiff_beam_gets_the_stability_bound_on_the_sub_step() {
    // h_int = min(max_internal_step, STABILITY_FACTOR / omega_max): for set A the first bound
    // rules (2 sub-steps of 1 ms); a beam 10^4 times stiffer has omega_max 100 times higher,
    // and the second bound must take over so that the RK6 stays accurate.
    let mut p = ArmParams::set_a();
    p.ei *= 1e4;
    let stiff = ArmModel::new(&p).unwrap();
    let omega = stiff.highest_mode_frequency();
    let expected = (0.002 / (STABILITY_FACTOR / omega) - 1e-9).ceil() as usize;
    assert!(expected > 2);
    assert_eq!(
        ArmRun::substeps(&stiff, 0.002, DEFAULT_MAX_INTERNAL_STEP),
        expected
    );
    assert_eq!(
        ArmRun::substeps(&set_a(), 0.002, DEFAULT_MAX_INTERNAL_STEP),
        2
    );
}

#[test]
fn a_step_of_no_length_or_of_an_unusable_length_is_an_error_naming_it() {
    let m = set_a();
    for dt in [0.0, -0.002, f64::NAN, f64::INFINITY] {
        let mut run = ArmRun::new(&m, ArmState::at_rest(), 0.1);
        let e = run
            .step(&m, [0.1, 0.0], dt, DEFAULT_MAX_INTERNAL_STEP, 0.0)
            .unwrap_err();
        assert!(matches!(e, StepError::BadStep(_)), "dt = {dt}: {e:?}");
        assert!(
            e.to_string().contains("step size must be finite and > 0"),
            "dt = {dt}: {e}"
        );
        assert_eq!(run.state, ArmState::at_rest(), "nothing moved");
    }
    let mut run = ArmRun::new(&m, ArmState::at_rest(), 0.1);
    let e = run
        .step(&m, [0.1, 0.0], 1e6, DEFAULT_MAX_INTERNAL_STEP, 0.0)
        .unwrap_err();
    assert!(
        e.to_string().contains("more than max_substeps = 100000"),
        "{e}"
    );
}

#[test]
fn a_state_that_blows_up_is_reported_at_the_sub_step_where_it_did() {
    // 1e300 N m makes the accelerations overflow in the first sub-step (0.25 ms here) of the
    // step that starts at t0 = 1 s.
    let m = set_a();
    let mut run = ArmRun::new(&m, ArmState::at_rest(), 0.1);
    let e = run.step(&m, [1e300, 0.0], 0.002, 2.5e-4, 1.0).unwrap_err();
    let StepError::NonFiniteState { time } = e else {
        panic!("{e:?}")
    };
    assert!((time - 1.00025).abs() < 1e-12, "reported at {time}");
    assert!(e.to_string().contains("near t = 1.00025 s"), "{e}");
}

#[test]
fn validity_events_carry_the_time_of_the_sub_step_they_happened_in() {
    // A bent start with a velocity that takes the tip past the bound during the run: every
    // event lies inside its communication step, on the 0.25 ms sub-step grid.
    let m = set_a();
    let mut s = ArmState::at_rest();
    s.pos[2] = 0.05;
    s.vel[2] = 0.8;
    let mut run = ArmRun::new(&m, s, 0.1);
    run.validity.hold_time = 0.0;
    let mut seen = 0;
    for k in 0..500 {
        let t0 = k as f64 * 0.002;
        for e in run.step(&m, [0.0, 0.0], 0.002, 2.5e-4, t0).unwrap() {
            seen += 1;
            assert!(
                e.time > t0 && e.time <= t0 + 0.002 + 1e-12,
                "event at {} in step {t0}",
                e.time
            );
            let j = (e.time - t0) / 2.5e-4;
            assert!(
                (j - j.round()).abs() < 1e-9 && j.round() >= 1.0,
                "{} is not on the sub-step grid",
                e.time
            );
        }
    }
    assert!(seen >= 2, "the run crosses the bound ({seen} events)");
    // The exact sub-step: the same motion taken one sub-step per call (the same arithmetic)
    // must report each event at the end of the call whose final state is outside (its ratio
    // is the monitor's ratio after that call), and the 2 ms steps the same events at the
    // same times.
    let mut coarse = ArmRun::new(&m, s, 0.1);
    coarse.validity.hold_time = 0.0;
    let mut fine = coarse.clone();
    let (mut from_coarse, mut from_fine) = (Vec::new(), Vec::new());
    for k in 0..500 {
        let t0 = k as f64 * 0.002;
        from_coarse.extend(coarse.step(&m, [0.0, 0.0], 0.002, 2.5e-4, t0).unwrap());
        for j in 0..8 {
            let t = t0 + j as f64 * 2.5e-4;
            for e in fine.step(&m, [0.0, 0.0], 2.5e-4, 2.5e-4, t).unwrap() {
                assert!(
                    (e.time - (t + 2.5e-4)).abs() < 1e-12,
                    "event at {} from the sub-step [{t}, {}]",
                    e.time,
                    t + 2.5e-4
                );
                assert_eq!(e.ratio, fine.validity.deflection_ratio, "{e:?}");
                from_fine.push(e);
            }
        }
    }
    assert_eq!(
        coarse.state, fine.state,
        "one sub-step per call is the same arithmetic"
    );
    assert_eq!(from_coarse.len(), from_fine.len());
    for (c, f) in from_coarse.iter().zip(&from_fine) {
        assert!(
            (c.time - f.time).abs() < 1e-12,
            "event at {} in the 2 ms steps, at {} one sub-step at a time",
            c.time,
            f.time
        );
    }
}
