//! Equations of motion of the arm (docs/model.md): the closed-form F against the Christoffel
//! form of M, and M symmetric positive definite.

mod common;
use common::*;

use flexarm::arm::{ArmModel, ArmParams, ArmState, DOF, GMat, GVec, MAX_MODES};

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

/// The excited state with the higher modes moving too (inactive ones zeroed).
fn excited(n: usize) -> ArmState {
    let mut s = excited_state();
    for k in 2..MAX_MODES {
        s.pos[2 + k] = 1e-3 / (k * k) as f64 * if k % 2 == 0 { 1.0 } else { -1.0 };
        s.vel[2 + k] = 0.02 / k as f64;
    }
    for k in n..MAX_MODES {
        s.pos[2 + k] = 0.0;
        s.vel[2 + k] = 0.0;
    }
    s
}

fn model(n: usize, stiffening: bool) -> ArmModel {
    let mut p = ArmParams::set_a();
    p.n_modes = n;
    p.geometric_stiffening = stiffening;
    ArmModel::new(&p).unwrap()
}

#[test]
fn closed_form_f_equals_the_christoffel_form() {
    for n in [1, 2, 3, 6] {
        for stiffening in [false, true] {
            let m = model(n, stiffening);
            let s = excited(n);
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
                    "n = {n}, stiffening {stiffening}: F[{k}] = {} vs Christoffel {c}",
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
    }
}

#[test]
fn the_stiffening_terms_are_those_of_the_foreshortening_energy() {
    // M with stiffening minus M without equals the Hessian in Qdot of the extra kinetic energy
    // -1/2 Omega^2 q'Kg q - 1/2 L1 cos th2 th1_dot Omega q'Kc q - L1 sin th2 th1_dot q'Kc q_dot,
    // written here from its definition (docs/model.md) and differentiated numerically.
    let (plain, stiff) = (model(6, false), model(6, true));
    let s = excited(6);
    let k = &stiff.ints;
    let l1 = stiff.params.l1;
    let extra = |v: &GVec| {
        let q = s.q();
        let qd: flexarm::arm::integrals::ModeVec = v.fixed_rows::<MAX_MODES>(2).into_owned();
        let (s2, c2) = s.pos[1].sin_cos();
        let omega = v[0] + v[1];
        -0.5 * omega * omega * q.dot(&(k.kg * q))
            - 0.5 * l1 * c2 * v[0] * omega * q.dot(&(k.kc * q))
            - l1 * s2 * v[0] * q.dot(&(k.kc * qd))
    };
    let diff = stiff.mass_matrix(&s.pos) - plain.mass_matrix(&s.pos);
    let h = 1e-3; // exact for a quadratic form, up to rounding
    for i in 0..DOF {
        for j in 0..DOF {
            let e = |di: f64, dj: f64| {
                let mut v = GVec::zeros();
                v[i] += di;
                v[j] += dj;
                extra(&v)
            };
            let hess = (e(h, h) - e(h, -h) - e(-h, h) + e(-h, -h)) / (4.0 * h * h);
            assert!(
                (diff[(i, j)] - hess).abs() < 1e-9,
                "M[{i}][{j}]: {} vs {hess}",
                diff[(i, j)]
            );
        }
    }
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

/// The modal parts of the state are the generalised coordinates after the two joints, in
/// order, for positions and velocities alike; an arm at rest has every coordinate zero.
#[test]
fn the_modal_coordinates_are_the_entries_after_the_joints() {
    let mut s = ArmState::at_rest();
    assert_eq!(s.pos, GVec::zeros());
    assert_eq!(s.vel, GVec::zeros());
    for k in 0..DOF {
        s.pos[k] = 1.0 + k as f64;
        s.vel[k] = -10.0 - k as f64;
    }
    let (q, q_dot) = (s.q(), s.q_dot());
    for i in 0..MAX_MODES {
        assert_eq!(q[i], 3.0 + i as f64, "q{}", i + 1);
        assert_eq!(q_dot[i], -12.0 - i as f64, "dq{}", i + 1);
    }
}

/// The equation of motion the plant integrates, M(Q) Qddot + F(Q, Qdot) = the applied forces
/// [tau - E1 th_dot; -E2 q_dot - K q], holds for the accelerations it computes (1, 2, 3 and 6
/// modes, with and without stiffening), and the applied forces are the torque minus the joint
/// damping on the joints: with the arm at rest exactly the torque, and nothing on the modes.
#[test]
fn accelerations_satisfy_the_equation_of_motion_with_the_applied_forces() {
    let tau = [1.5, -0.7];
    for n in [1, 2, 3, 6] {
        for stiffening in [false, true] {
            let m = model(n, stiffening);
            let s = excited(n);
            let acc = m.acceleration(&s, tau);
            let lhs = m.mass_matrix(&s.pos) * acc + m.velocity_terms(&s.pos, &s.vel);
            let rhs = m.applied_forces(&s, tau);
            let scale = rhs.amax().max(1.0);
            for i in 0..2 + n {
                assert!(
                    (lhs[i] - rhs[i]).abs() < 1e-10 * scale,
                    "{n} modes, stiffening {stiffening}: row {i}: M a + F = {}, applied {}",
                    lhs[i],
                    rhs[i]
                );
            }
            let rest = m.applied_forces(&ArmState::at_rest(), tau);
            assert_eq!((rest[0], rest[1]), (tau[0], tau[1]));
            assert!(rest.iter().skip(2).all(|&x| x == 0.0), "{rest:?}");
        }
    }
}

/// The factored mass matrix solves M x = r on the active coordinates (what the controller's
/// input-output form uses), and its joint columns are those of M^-1: M times them gives the
/// first two unit columns.
#[test]
fn the_mass_factor_solves_with_m_and_its_joint_columns_invert_it() {
    for n in [1, 2, 3, 6] {
        let m = model(n, false);
        let s = excited(n);
        let f = m.factor(&s.pos).expect("M is positive definite");
        let mut r = GVec::zeros();
        for i in 0..2 + n {
            r[i] = 1.0 + 0.5 * i as f64 * if i % 2 == 0 { 1.0 } else { -1.0 };
        }
        let x = f.solve(&m.ints.mqq_inv, &r);
        let mm = m.mass_matrix(&s.pos);
        let back = mm * x;
        let h = mm * f.joint_columns();
        for i in 0..2 + n {
            assert!(
                (back[i] - r[i]).abs() < 1e-10,
                "{n} modes: row {i}: {} vs {}",
                back[i],
                r[i]
            );
            for j in 0..2 {
                let unit = if i == j { 1.0 } else { 0.0 };
                assert!(
                    (h[(i, j)] - unit).abs() < 1e-10,
                    "{n} modes: (M H)[{i}, {j}] = {}",
                    h[(i, j)]
                );
            }
        }
    }
}
