//! Modes and parameters of the arm (docs/model.md): set-A test vectors, orthonormal modes and a
//! diagonal K, roots of the frequency equation against the boundary determinant, and invalid
//! parameters named.

mod common;
use common::*;

use flexarm::arm::modes::{boundary_determinant, frequency_equation, frequency_roots};
use flexarm::arm::{ArmModel, ArmParams};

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

#[test]
fn invalid_parameters_name_the_parameter() {
    let mut p = ArmParams::set_a();
    p.ei = -1.0;
    assert_eq!(ArmModel::new(&p).unwrap_err().parameter, "EI");
    let mut p = ArmParams::set_a();
    p.m_tip = -0.1;
    assert_eq!(ArmModel::new(&p).unwrap_err().parameter, "m_tip");
    for n in [0, 7] {
        let mut p = ArmParams::set_a();
        p.n_modes = n;
        assert_eq!(ArmModel::new(&p).unwrap_err().parameter, "n_modes");
    }
    let mut p = ArmParams::set_a();
    p.zeta[5] = -0.01;
    assert_eq!(ArmModel::new(&p).unwrap_err().parameter, "zeta6");
}

#[test]
fn parameters_at_the_edge_of_the_representable_range_are_refused_when_the_model_is_built() {
    // Denormal values pass the simple sign checks but leave frequencies or modal integrals
    // non-finite; the model refuses them instead of carrying NaN into the validity monitor.
    for (what, edit, expected) in [
        (
            "rho = 5e-324",
            Box::new(|p: &mut ArmParams| p.rho = 5e-324) as Box<dyn Fn(&mut ArmParams)>,
            "roots of the frequency equation",
        ),
        (
            "EI = 5e-324",
            Box::new(|p: &mut ArmParams| p.ei = 5e-324),
            "omega_soft is not finite",
        ),
        (
            "EI = 1e308",
            Box::new(|p: &mut ArmParams| p.ei = 1e308),
            "omega_1 is not finite",
        ),
    ] {
        let mut p = ArmParams::set_a();
        edit(&mut p);
        match ArmModel::new(&p) {
            Err(e) => assert!(e.to_string().contains(expected), "{what}: {e}"),
            Ok(m) => panic!("{what}: accepted, omega_soft = {}", m.softening_rate()),
        }
    }
}

#[test]
fn alpha_star_and_the_mode_frequencies_match_docs_model_md() {
    // alpha* = L2 / (phi(L2)^T Mqq^-1 v): about 0.98 (one mode), 0.99 (two modes), 0.88 with
    // one mode and no tip load (docs/model.md); for two modes Mqq is diagonal (m_i = rho L2),
    // so the formula written out here needs no solver.
    let m = set_a();
    let k = &m.ints;
    let by_hand = m.params.l2
        / (0..2)
            .map(|i| k.phi_tip[i] * k.v[i] / k.mqq[(i, i)])
            .sum::<f64>();
    assert!(
        (m.alpha_star() - by_hand).abs() < 1e-12,
        "{} vs {by_hand}",
        m.alpha_star()
    );
    sig4(m.alpha_star(), "0.99", "alpha* (2 modes)");
    let mut p = ArmParams::set_a();
    p.n_modes = 1;
    sig4(
        ArmModel::new(&p).unwrap().alpha_star(),
        "0.98",
        "alpha* (1 mode)",
    );
    p.m_tip = 0.0;
    p.j_tip = 0.0;
    sig4(
        ArmModel::new(&p).unwrap().alpha_star(),
        "0.88",
        "alpha* (1 mode, no tip load)",
    );
    // mode_frequencies are the omegas in rad/s: 2 pi x (2.178, 15.915) Hz
    let two_pi = 2.0 * std::f64::consts::PI;
    let w = m.mode_frequencies();
    sig4(w[0] / two_pi, "2.178", "f1");
    sig4(w[1] / two_pi, "15.915", "f2");
    // the higher clamped-mass modes as docs/model.md ("More modes") prints them
    for (k, printed) in [(2, "40.10"), (3, "92.61"), (4, "175.88"), (5, "287.86")] {
        sig4(w[k] / two_pi, printed, &format!("f{}", k + 1));
    }
}
