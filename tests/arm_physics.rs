//! Physics checks of the arm core (../shared/spec/plant-model.md): test vectors of set A,
//! frequency equation against the boundary determinant, Christoffel form of F, energy
//! conservation and balance, integrator order and accuracy, validity domain.

use flexarm::arm::modes::{boundary_determinant, frequency_equation, frequency_roots};
use flexarm::arm::simulator::ArmRun;
use flexarm::arm::{ArmModel, ArmParams, ArmState, DOF, GMat, GVec};

/// `actual` rounds to the spec's printed value: within half a unit of its last printed digit.
/// The spec prints 4 to 6 significant digits (phi2(L2) = -0.0693: 3), so this is at least a
/// 4-significant-digit check wherever the spec gives 4 digits.
fn sig4(actual: f64, printed: &str, what: &str) {
    let expected: f64 = printed.parse().unwrap();
    let decimals = printed.split('.').nth(1).map_or(0, str::len) as i32;
    let tol = 0.5 * 10f64.powi(-decimals) * (1.0 + 1e-9);
    assert!(
        (actual - expected).abs() <= tol,
        "{what}: {actual} does not round to spec value {printed}"
    );
}

fn set_a() -> ArmModel {
    ArmModel::new(&ArmParams::set_a()).unwrap()
}

#[test]
fn set_a_test_vectors_match_the_spec() {
    let m = set_a();
    let k = &m.ints;
    let modes = &m.modes.modes;
    sig4(modes[0].lambda, "1.23703", "lambda1");
    sig4(modes[1].lambda, "3.34360", "lambda2");
    let two_pi = 2.0 * std::f64::consts::PI;
    sig4(modes[0].omega / two_pi, "2.178", "f1");
    sig4(modes[1].omega / two_pi, "15.915", "f2");
    sig4(k.k[(0, 0)], "18.733", "K11");
    sig4(k.k[(1, 1)], "999.88", "K22");
    sig4(k.phi_tip[0], "0.8833", "phi1(L2)");
    sig4(k.phi_tip[1], "-0.0693", "phi2(L2)");
    sig4(k.dphi_tip[0], "2.6413", "phi1'(L2)");
    sig4(k.dphi_tip[1], "-10.8526", "phi2'(L2)");
    sig4(k.int_rho_phi[0], "0.0333", "int rho phi1");
    sig4(k.int_rho_phi[1], "0.0544", "int rho phi2");
    sig4(k.int_rho_x_phi[0], "0.0122", "int rho x phi1");
    sig4(k.int_rho_x_phi[1], "0.0156", "int rho x phi2");
    sig4(k.c[0], "0.12159", "c1");
    sig4(k.c[1], "0.04747", "c2");
    sig4(k.v[0], "0.05767", "v1");
    sig4(k.v[1], "0.00668", "v2");
    sig4(k.i2, "0.13383", "I2");
    sig4(k.s2, "0.075", "S2");
    sig4(k.a, "0.40833", "a");
}

#[test]
fn modes_are_orthogonal_and_normalised_and_k_is_diagonal() {
    let m = set_a();
    let k = &m.ints;
    for i in 0..2 {
        assert!(
            (k.mqq[(i, i)] - 0.1).abs() < 1e-12,
            "modal mass {i}: {}",
            k.mqq[(i, i)]
        );
        let expected = m.modes.modes[i].omega.powi(2) * k.mqq[(i, i)];
        assert!(
            (k.k[(i, i)] - expected).abs() < 1e-9 * expected,
            "K{i}{i} = omega^2 m"
        );
    }
    assert!(
        k.mqq[(0, 1)].abs() < 1e-12,
        "Mqq off-diagonal {}",
        k.mqq[(0, 1)]
    );
    assert!(k.k[(0, 1)].abs() < 1e-9, "K off-diagonal {}", k.k[(0, 1)]);
}

#[test]
fn roots_agree_with_the_boundary_determinant() {
    for (mu, j) in [(0.0, 0.0), (1.0, 0.01), (0.3, 0.0), (0.0, 0.05), (2.0, 0.2)] {
        let roots = frequency_roots(mu, j, 3).unwrap();
        for &l in &roots {
            // The determinant changes sign across each root of the closed form ...
            let (a, b) = (
                boundary_determinant(l - 1e-6, mu, j),
                boundary_determinant(l + 1e-6, mu, j),
            );
            assert!(
                a * b < 0.0,
                "mu {mu} j {j}: determinant has no sign change at lambda {l}"
            );
        }
        // ... and has no other root in between: count its sign changes on the same scan.
        let mut changes = 0;
        let mut prev = boundary_determinant(1e-3, mu, j);
        let mut x = 1e-3;
        while x < roots[2] + 1e-3 {
            x += 1e-3;
            let d = boundary_determinant(x, mu, j);
            if d * prev < 0.0 {
                changes += 1;
            }
            prev = d;
        }
        assert_eq!(
            changes, 3,
            "mu {mu} j {j}: determinant roots vs closed form {roots:?}"
        );
        assert!(frequency_equation(roots[0], mu, j).abs() < 1e-12);
    }
    let cf = frequency_roots(0.0, 0.0, 2).unwrap();
    assert!(
        (cf[0] - 1.8751).abs() < 1e-4 && (cf[1] - 4.6941).abs() < 1e-4,
        "clamped-free roots {cf:?}"
    );
}

fn excited_state() -> ArmState {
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

/// dM/dQ_i by central differences.
fn dm_dq(m: &ArmModel, pos: &GVec, i: usize) -> GMat {
    let h = 1e-6;
    let mut p = *pos;
    p[i] += h;
    let plus = m.mass_matrix(&p);
    p[i] -= 2.0 * h;
    let minus = m.mass_matrix(&p);
    (plus - minus) / (2.0 * h)
}

#[test]
fn closed_form_f_equals_the_christoffel_form() {
    let m = set_a();
    let s = excited_state();
    let f = m.velocity_terms(&s.pos, &s.vel);
    let dm: Vec<GMat> = (0..DOF).map(|i| dm_dq(&m, &s.pos, i)).collect();
    for k in 0..DOF {
        let mut c = 0.0;
        for i in 0..DOF {
            for j in 0..DOF {
                c += (dm[i][(k, j)] - 0.5 * dm[k][(i, j)]) * s.vel[i] * s.vel[j];
            }
        }
        assert!(
            (f[k] - c).abs() < 1e-8 * (1.0 + c.abs()),
            "F[{k}] = {} vs Christoffel {c}",
            f[k]
        );
    }
    // Qdot^T F = 1/2 Qdot^T Mdot Qdot
    let mdot: GMat = (0..DOF)
        .map(|i| dm[i] * s.vel[i])
        .fold(GMat::zeros(), |a, b| a + b);
    let lhs = s.vel.dot(&f);
    let rhs = 0.5 * s.vel.dot(&(mdot * s.vel));
    assert!(
        (lhs - rhs).abs() < 1e-8 * (1.0 + rhs.abs()),
        "Qdot^T F = {lhs}, 1/2 Qdot^T Mdot Qdot = {rhs}"
    );
}

#[test]
fn mass_matrix_is_symmetric_positive_definite() {
    let m = set_a();
    let s = excited_state();
    let mm = m.mass_matrix(&s.pos);
    assert!((mm - mm.transpose()).abs().max() == 0.0);
    assert!(mm.cholesky().is_some());
}

/// Max |H(t) - H(0)| / H(0) over a free run of `seconds` with RK4 sub-step `h`.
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
fn free_undamped_energy_drift_is_small_and_falls_at_fourth_order() {
    let default = free_run_drift(2.5e-4, 10.0);
    assert!(
        default < 1e-6,
        "energy drift with default settings over 10 s: {default:e}"
    );
    let coarse = free_run_drift(1e-3, 10.0);
    let half = free_run_drift(5e-4, 10.0);
    let order1 = (coarse / half).log2();
    let order2 = (half / default).log2();
    println!(
        "drift: h=1ms {coarse:e}, 0.5ms {half:e}, 0.25ms {default:e}; observed orders {order1:.2}, {order2:.2}"
    );
    // RK4's global error is O(h^4) in phase; its error in the energy (amplitude) of an
    // oscillation is O(h^5). The drift must fall at least at the method's order 4.
    for order in [order1, order2] {
        assert!(
            (3.8..5.5).contains(&order),
            "observed order {order} (drifts {coarse:e}, {half:e}, {default:e})"
        );
    }
}

#[test]
fn energy_balance_holds_with_damping_and_input() {
    let m = set_a();
    let s0 = excited_state();
    let mut run = ArmRun::new(&m, s0, 0.1);
    let h0 = m.energy(&s0);
    let dt = 0.002;
    let mut scale: f64 = h0;
    for k in 0..2500 {
        let t = k as f64 * dt;
        let tau = [0.3 * (3.0 * t).sin(), -0.2 * (5.0 * t).cos() + 0.05];
        run.step(&m, tau, dt, 2.5e-4, t).unwrap();
        let h = m.energy(&run.state);
        scale = scale.max(h);
        let balance = h - h0 - (run.ledger.work_input - run.ledger.dissipated);
        assert!(
            balance.abs() < 1e-8 * scale,
            "t = {t}: H - H0 - (W - D) = {balance:e}"
        );
    }
    assert!(run.ledger.dissipated > 0.0 && run.ledger.work_input.abs() > 1e-3);
}

#[test]
fn one_communication_step_is_accurate_to_the_stated_tolerance() {
    // README: with the default sub-step (0.25 ms) one 2 ms step of set A from an excited
    // state is within 5e-10 (rad, m, rad/s, m/s) of a 64x finer integration.
    let m = set_a();
    let s0 = excited_state();
    let mut coarse = ArmRun::new(&m, s0, 0.1);
    let mut fine = ArmRun::new(&m, s0, 0.1);
    coarse.step(&m, [0.2, -0.1], 0.002, 2.5e-4, 0.0).unwrap();
    fine.step(&m, [0.2, -0.1], 0.002, 2.5e-4 / 64.0, 0.0)
        .unwrap();
    let err = (coarse.state.pos - fine.state.pos)
        .abs()
        .max()
        .max((coarse.state.vel - fine.state.vel).abs().max());
    println!("one 2 ms step, default sub-step: max state error {err:e}");
    assert!(err < 5e-10, "state error of one step {err:e}");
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
        run.step(&m, [0.1, 0.1], 0.002, 2.5e-4, k as f64 * 0.002)
            .unwrap();
        assert_eq!(run.state.pos[3], 0.0);
        assert_eq!(run.state.vel[3], 0.0);
    }
    assert!(run.state.pos[2] != 0.0);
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
        events.extend(run.step(&m, tau, 0.002, 2.5e-4, k as f64 * 0.002).unwrap());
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
            run.step(&m, [0.0, 2.0], 0.002, 2.5e-4, k as f64 * 0.002)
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
fn invalid_parameters_name_the_parameter() {
    let mut p = ArmParams::set_a();
    p.ei = -1.0;
    assert_eq!(ArmModel::new(&p).unwrap_err().parameter, "EI");
    let mut p = ArmParams::set_a();
    p.m_tip = -0.1;
    assert_eq!(ArmModel::new(&p).unwrap_err().parameter, "m_tip");
    let mut p = ArmParams::set_a();
    p.n_modes = 3;
    assert_eq!(ArmModel::new(&p).unwrap_err().parameter, "n_modes");
}

#[test]
fn global_state_error_falls_at_fourth_order() {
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
    let (e1, e2) = (err(1e-3), err(5e-4));
    let order = (e1 / e2).log2();
    println!("state error after 0.5 s: h=1ms {e1:e}, 0.5ms {e2:e}, order {order:.2}");
    assert!((3.7..4.4).contains(&order), "observed order {order}");
}
