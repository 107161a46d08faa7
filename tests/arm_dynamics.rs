//! Equations of motion of the arm (docs/model.md): the closed-form F against the Christoffel
//! form of M, and M symmetric positive definite.

mod common;
use common::*;

use flexarm::arm::{ArmModel, DOF, GMat, GVec};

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

#[test]
fn tip_kinematics_curvature_and_redefined_output_follow_their_definitions() {
    // docs/model.md: x_tip = L1 cos th1 + L2 cos(th1 + th2) - w(L2) sin(th1 + th2),
    // y_tip = L1 sin th1 + L2 sin(th1 + th2) + w(L2) cos(th1 + th2), w(x) = sum phi_i(x) q_i,
    // y = (th1, th2 + alpha / L2 w(L2)); strain needs w''(x) = sum phi_i''(x) q_i, checked
    // here against a central difference of phi itself.
    let m = set_a();
    let s = excited_state();
    let (l1, l2) = (m.params.l1, m.params.l2);
    let q = s.q();
    let w = |x: f64| (0..2).map(|i| m.modes.modes[i].phi(x) * q[i]).sum::<f64>();
    assert!((m.tip_deflection(&q) - w(l2)).abs() < 1e-12);
    let (th1, th2) = (s.pos[0], s.pos[1]);
    let [x, y] = m.tip_position(&s.pos);
    assert!(
        (x - (l1 * th1.cos() + l2 * (th1 + th2).cos() - w(l2) * (th1 + th2).sin())).abs() < 1e-12
    );
    assert!(
        (y - (l1 * th1.sin() + l2 * (th1 + th2).sin() + w(l2) * (th1 + th2).cos())).abs() < 1e-12
    );
    let alpha = 0.65;
    let out = m.redefined_output(&s.pos, alpha);
    assert_eq!(out[0], th1);
    assert!((out[1] - (th2 + alpha / l2 * w(l2))).abs() < 1e-12);
    for xg in [0.02, 0.25, 0.4] {
        let h = 1e-4;
        let fd = (w(xg + h) - 2.0 * w(xg) + w(xg - h)) / (h * h);
        let c = m.curvature(xg, &q);
        assert!(
            (c - fd).abs() < 1e-5 * c.abs().max(1e-3),
            "w''({xg}) = {c}, difference quotient {fd}"
        );
    }
}
