//! Output redefinition and the input-output form (docs/controller.md, paper eqs. 6-9):
//! y = th + D q and y_ddot = Gamma + Z u, with H = M^-1 partitioned like M,
//!   Gamma = -(H_thth + D H_qth)(F1 + E1 th_dot) - (H_thq + D H_qq)(F2 + E2 q_dot + K q)
//!   Z     =  H_thth + D H_qth
//! (the paper prints F1 in the second bracket; it is F2). Both come from the controller's own
//! nominal model, through the same physics code as the plant.

use crate::arm::{ArmModel, ArmState, MAX_MODES};
use nalgebra::{Matrix2, SMatrix, Vector2};

/// D = (alpha/L2) [0; phi(L2)^T]: only y2 sees the deflection.
pub fn redefinition_matrix(model: &ArmModel, alpha: f64) -> SMatrix<f64, 2, MAX_MODES> {
    let mut d = SMatrix::<f64, 2, MAX_MODES>::zeros();
    for i in 0..model.n_modes() {
        d[(1, i)] = alpha / model.params.l2 * model.ints.phi_tip[i];
    }
    d
}

/// y and y_dot for a state.
pub fn output(d: &SMatrix<f64, 2, MAX_MODES>, s: &ArmState) -> (Vector2<f64>, Vector2<f64>) {
    let y = Vector2::new(s.pos[0], s.pos[1]) + d * s.q();
    let yd = Vector2::new(s.vel[0], s.vel[1]) + d * s.q_dot();
    (y, yd)
}

/// Gamma and Z at a state. Gamma is y_ddot with u = 0; Z = [I D] H[:, joints].
pub fn gamma_and_z(
    model: &ArmModel,
    d: &SMatrix<f64, 2, MAX_MODES>,
    s: &ArmState,
) -> (Vector2<f64>, Matrix2<f64>) {
    let rhs = model.applied_forces(s, [0.0, 0.0]) - model.velocity_terms(&s.pos, &s.vel);
    let Some(factor) = model.factor(&s.pos) else {
        return (Vector2::repeat(f64::NAN), Matrix2::repeat(f64::NAN));
    };
    let acc = factor.solve(&model.ints.mqq_inv, &rhs);
    let h = factor.joint_columns(); // H[:, 0..2]
    let acc_q = acc.fixed_rows::<MAX_MODES>(2).into_owned();
    let gamma = Vector2::new(acc[0], acc[1]) + d * acc_q;
    let h_th: Matrix2<f64> = h.fixed_rows::<2>(0).into_owned();
    let h_q: SMatrix<f64, MAX_MODES, 2> = h.fixed_rows::<MAX_MODES>(2).into_owned();
    (gamma, h_th + d * h_q)
}
