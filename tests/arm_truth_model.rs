//! The arm as a truth model (docs/model.md, "More modes" and "Geometric stiffening"): natural
//! frequencies against closed-form beam solutions for 1 to 6 modes, the in-plane Southwell
//! coefficient of a spinning cantilever, and a spin above omega_soft with and without
//! stiffening.

use flexarm::arm::modes::frequency_roots;
use flexarm::arm::simulator::ArmRun;
use flexarm::arm::{ArmModel, ArmParams, ArmState, MAX_MODES};
use nalgebra::DMatrix;

fn model(n: usize, stiffening: bool, edit: impl Fn(&mut ArmParams)) -> ArmModel {
    let mut p = ArmParams::set_a();
    p.n_modes = n;
    p.geometric_stiffening = stiffening;
    edit(&mut p);
    ArmModel::new(&p).unwrap()
}

/// Eigenvalues of the pencil (K, M), ascending (M symmetric positive definite).
fn pencil_eigenvalues(k: &DMatrix<f64>, m: &DMatrix<f64>) -> Vec<f64> {
    let l = m.clone().cholesky().unwrap().l();
    let linv = l.try_inverse().unwrap();
    let a = &linv * k * linv.transpose();
    let a = (&a + a.transpose()) * 0.5;
    let mut e: Vec<f64> = a.symmetric_eigenvalues().iter().copied().collect();
    e.sort_by(f64::total_cmp);
    e
}

/// Roots lambda = b L of the beam pinned at a hub of inertia `jh` (all in units of rho L^3),
/// with tip mass `mu` (rho L) and tip inertia `jt` (rho L^3): y(0) = 0,
/// EI y''(0) = -omega^2 J_hub y'(0), EI y''(L) = omega^2 J_tip y'(L),
/// EI y'''(L) = -omega^2 m_tip y(L). A 3 x 3 determinant in the coefficients of cosh - cos,
/// sinh and sin, scanned for sign changes and bisected; written from the boundary conditions
/// alone, independent of the modal code.
fn pinned_hub_roots(jh: f64, mu: f64, jt: f64, count: usize) -> Vec<f64> {
    let det = |l: f64| {
        let (s, c) = l.sin_cos();
        let (sh, ch) = (l.sinh(), l.cosh());
        let l3 = l.powi(3);
        // rows: hub moment, tip moment, tip shear; columns: A (cosh - cos), B sinh, D sin;
        // the tip rows divided by cosh to stay O(1)
        let r1 = [2.0, jh * l3, jh * l3];
        let y0 = [ch - c, sh, s];
        let y1 = [sh + s, ch, c];
        let y2 = [ch + c, sh, -s];
        let y3 = [sh - s, ch, -c];
        let r2: Vec<f64> = (0..3).map(|i| (y2[i] - jt * l3 * y1[i]) / ch).collect();
        let r3: Vec<f64> = (0..3).map(|i| (y3[i] + mu * l * y0[i]) / ch).collect();
        r1[0] * (r2[1] * r3[2] - r2[2] * r3[1]) - r1[1] * (r2[0] * r3[2] - r2[2] * r3[0])
            + r1[2] * (r2[0] * r3[1] - r2[1] * r3[0])
    };
    let mut roots = Vec::new();
    let step = 1e-3;
    let mut a = 0.05;
    while roots.len() < count {
        let b = a + step;
        assert!(b < 40.0, "only {} roots below 40", roots.len());
        let (fa, fb) = (det(a), det(b));
        if fa * fb < 0.0 {
            let (mut lo, mut hi) = (a, b);
            for _ in 0..100 {
                let mid = 0.5 * (lo + hi);
                if det(lo) * det(mid) <= 0.0 {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            roots.push(0.5 * (lo + hi));
        }
        a = b;
    }
    roots
}

/// The flexible frequencies (rad/s) of the arm with joint 1 locked and joint 2 free, linearised
/// at rest: the pencil of K_red = diag(0, K) and M_red = [[I2, v'], [v, Mqq]].
fn pinned_hub_ritz(m: &ArmModel) -> Vec<f64> {
    let n = m.n_modes();
    let k = &m.ints;
    let mm = DMatrix::from_fn(n + 1, n + 1, |i, j| match (i, j) {
        (0, 0) => k.i2,
        (0, j) => k.v[j - 1],
        (i, 0) => k.v[i - 1],
        (i, j) => k.mqq[(i - 1, j - 1)],
    });
    let kk = DMatrix::from_fn(n + 1, n + 1, |i, j| {
        if i > 0 && j > 0 {
            k.k[(i - 1, j - 1)]
        } else {
            0.0
        }
    });
    let e = pencil_eigenvalues(&kk, &mm);
    assert!(e[0].abs() < 1e-9 * e[n], "rigid-body eigenvalue {}", e[0]);
    e[1..].iter().map(|x| x.sqrt()).collect()
}

#[test]
fn clamped_frequencies_are_exact_and_the_modes_orthonormal_for_every_mode_count() {
    for n in 1..=MAX_MODES {
        let m = model(n, false, |_| {});
        let p = &m.params;
        let mu = p.m_tip / (p.rho * p.l2);
        let j = p.j_tip / (p.rho * p.l2.powi(3));
        let roots = frequency_roots(mu, j, n).unwrap();
        let k = DMatrix::from_fn(n, n, |i, j| m.ints.k[(i, j)]);
        let mqq = DMatrix::from_fn(n, n, |i, j| m.ints.mqq[(i, j)]);
        let e = pencil_eigenvalues(&k, &mqq);
        for i in 0..n {
            let exact = (roots[i] / p.l2).powi(2) * (p.ei / p.rho).sqrt();
            let ritz = e[i].sqrt();
            assert!(
                (ritz - exact).abs() < 1e-10 * exact,
                "n = {n}, mode {}: {ritz} vs exact {exact}",
                i + 1
            );
            for jj in 0..n {
                let expected = if i == jj { p.rho * p.l2 } else { 0.0 };
                assert!(
                    (mqq[(i, jj)] - expected).abs() < 1e-11 * p.rho * p.l2,
                    "Mqq[{i}][{jj}] = {}",
                    mqq[(i, jj)]
                );
                if i != jj {
                    assert!(k[(i, jj)].abs() < 1e-10 * k[(n - 1, n - 1)]);
                }
            }
        }
    }
}

#[test]
fn pinned_hub_frequencies_converge_from_above_to_the_exact_beam_values() {
    let base = model(1, false, |_| {});
    let p = &base.params;
    let rho_l3 = p.rho * p.l2.powi(3);
    let exact: Vec<f64> = pinned_hub_roots(
        p.j_hub / rho_l3,
        p.m_tip / (p.rho * p.l2),
        p.j_tip / rho_l3,
        5,
    )
    .iter()
    .map(|l| (l / p.l2).powi(2) * (p.ei / p.rho).sqrt())
    .collect();
    let ritz: Vec<Vec<f64>> = (1..=MAX_MODES)
        .map(|n| pinned_hub_ritz(&model(n, false, |_| {})))
        .collect();
    for (k, w) in exact.iter().enumerate() {
        let errors: Vec<f64> = ritz
            .iter()
            .filter(|r| r.len() > k)
            .map(|r| r[k] / w - 1.0)
            .collect();
        println!(
            "pinned-hub mode {}: exact {w:.6} rad/s; relative error for n = {}..6: {:?}",
            k + 1,
            k + 1,
            errors
                .iter()
                .map(|e| format!("{e:.2e}"))
                .collect::<Vec<_>>()
        );
        // Rayleigh-Ritz: an upper bound that can only fall as the basis grows
        for pair in errors.windows(2) {
            assert!(
                pair[0] >= -1e-12 && pair[1] <= pair[0] + 1e-12,
                "{errors:?}"
            );
        }
        assert!(*errors.last().unwrap() >= -1e-12);
    }
    // the fundamental: within 0.1 % at the paper's 2 modes, and far closer at 6
    let e1: Vec<f64> = ritz.iter().map(|r| r[0] / exact[0] - 1.0).collect();
    assert!(e1[1] < 1e-3, "{e1:?}");
    assert!(e1[5] < 0.1 * e1[1], "{e1:?}");
}

#[test]
fn stiffening_gives_the_in_plane_southwell_coefficient_of_a_spinning_cantilever() {
    // Uniform cantilever without tip body, spinning about its root at Omega (joint 1 at rest):
    // in the rotating frame the q equation is Mqq q'' + (K + Omega^2 (Kg - Mb)) q = 0, so
    // omega1^2 = omega01^2 + (K1 - 1) Omega^2 with the flapwise Southwell coefficient K1 =
    // 1.1933 of the uniform cantilever (Wright, Smith, Thresher and Wang, J. Appl. Mech. 49,
    // 1982, Table 1); the -1 is the in-plane softening.
    let m = model(MAX_MODES, true, |p| {
        p.m_tip = 0.0;
        p.j_tip = 0.0;
    });
    let n = MAX_MODES;
    let k = &m.ints;
    // small against omega01 = 31 rad/s: K1 is the slope of omega1^2 in Omega^2 at Omega = 0
    let omega: f64 = 0.5;
    let stiff = DMatrix::from_fn(n, n, |i, j| {
        k.k[(i, j)] + omega * omega * (k.kg[(i, j)] - k.mb[(i, j)])
    });
    let mqq = DMatrix::from_fn(n, n, |i, j| k.mqq[(i, j)]);
    let w1 = pencil_eigenvalues(&stiff, &mqq)[0];
    let w01 = m.modes.modes[0].omega.powi(2);
    let coefficient = 1.0 + (w1 - w01) / (omega * omega);
    println!("Southwell coefficient (6 modes): {coefficient:.5}");
    assert!((coefficient - 1.1933).abs() < 5e-4, "{coefficient}");
}

/// Link 2 spun at `rate_factor` x omega_soft about joint 2 from w_tip ~ 1e-4 m, no torque, with
/// joint 1 made a near-fixed base (J1 = 1e4 kg m^2, so the spin is a rotating beam and not an
/// exchange of momentum between the links) and no damping (the joint's viscous torque would
/// decelerate the spin and bend the beam quasi-statically): the peak |w_tip| over 2 s, omega_soft, whether
/// the monitor flagged the spin, and the final link-2 rate.
fn spin(stiffening: bool, rate_factor: f64) -> (f64, f64, bool, f64) {
    let edit = |p: &mut ArmParams| {
        *p = p.clone().undamped();
        p.j1 = 1e4;
    };
    let m = model(2, stiffening, edit);
    let soft = model(2, false, edit).softening_rate();
    let mut s = ArmState::at_rest();
    s.vel[1] = rate_factor * soft;
    s.pos[2] = 1e-4;
    let mut run = ArmRun::new(&m, s, 0.1);
    let mut peak: f64 = 0.0;
    for k in 0..1000 {
        if run
            .step(
                &m,
                [0.0; 2],
                0.002,
                flexarm::arm::simulator::DEFAULT_MAX_INTERNAL_STEP,
                k as f64 * 0.002,
            )
            .is_err()
        {
            return (
                peak,
                m.softening_rate(),
                run.validity.softening_exceeded,
                f64::NAN,
            );
        }
        peak = peak.max(m.tip_deflection(&run.state.q()).abs());
    }
    (
        peak,
        m.softening_rate(),
        run.validity.softening_exceeded,
        run.state.vel[0] + run.state.vel[1],
    )
}

#[test]
fn with_stiffening_a_spin_above_omega_soft_stays_bounded_and_is_not_flagged() {
    let (free_peak, soft, flagged, _) = spin(false, 1.5);
    let (stiff_peak, stiff_soft, stiff_flagged, rate) = spin(true, 1.5);
    println!(
        "spin at 1.5 omega_soft = {:.3} rad/s for 2 s from w_tip ~ 1e-4 m: peak |w_tip| {free_peak:.3e} m (paper's model), {stiff_peak:.3e} m (stiffened; final link-2 rate {rate:.3} rad/s)",
        1.5 * soft
    );
    assert!(flagged, "the paper's model flags the spin");
    assert!(
        free_peak > 0.05,
        "the paper's model diverges (spurious softening): {free_peak}"
    );
    assert!(stiff_soft.is_infinite() || stiff_soft > 1e6, "{stiff_soft}");
    assert!(!stiff_flagged);
    // the initial |w_tip| is phi1(L2) 1e-4 = 8.8e-5 m: the stiffened spin only oscillates
    assert!(stiff_peak < 2e-4, "stiffened peak {stiff_peak}");
}
