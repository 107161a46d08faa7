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
