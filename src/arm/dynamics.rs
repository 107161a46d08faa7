//! Equations of motion of the arm (docs/model.md, "Equations of motion", "Velocity
//! terms F", "Equations of motion and damping", "Energy"), paper eq. (1):
//!
//!   M(th2, q) [th_ddot; q_ddot] + F(Q, Qdot) + [E1 th_dot; E2 q_dot + K q] = [u + d; 0].
//!
//! Generalised coordinates Q = (th1, th2, q_1..q_MAX). Matrices are fixed-size; modes beyond
//! `n_modes` are padded as decoupled unit-mass coordinates with no force, so they stay exactly 0.

use super::integrals::{ModalIntegrals, ModeMat, ModeVec};
use super::modes::ModeSet;
use super::params::{ArmParams, MAX_MODES, ParamError};
use nalgebra::{DMatrix, Matrix2, SMatrix, SVector};
use serde::{Deserialize, Serialize};

/// `m v` over the first `n` rows and columns (0 beyond): the per-step products run over the
/// active modes only, not the fixed storage.
#[inline(always)]
fn mat_vec(m: &ModeMat, v: &ModeVec, n: usize) -> ModeVec {
    let mut out = ModeVec::zeros();
    for i in 0..n {
        let mut s = 0.0;
        for j in 0..n {
            s += m[(i, j)] * v[j];
        }
        out[i] = s;
    }
    out
}

/// `a . b` over the first `n` entries.
#[inline(always)]
fn dot(a: &ModeVec, b: &ModeVec, n: usize) -> f64 {
    let mut s = 0.0;
    for i in 0..n {
        s += a[i] * b[i];
    }
    s
}

/// Calls the const-generic kernel `$m::<N>` of `$self` for N = `$n` (1..=MAX_MODES), so that
/// the loops over the active modes have constant bounds and unroll.
macro_rules! by_modes {
    ($self:ident . $m:ident ( $($a:expr),* ), $n:expr) => {
        match $n {
            1 => $self.$m::<1>($($a),*),
            2 => $self.$m::<2>($($a),*),
            3 => $self.$m::<3>($($a),*),
            4 => $self.$m::<4>($($a),*),
            5 => $self.$m::<5>($($a),*),
            _ => $self.$m::<6>($($a),*),
        }
    };
}
const _: () = assert!(MAX_MODES == 6, "by_modes! dispatches 1..=6");

/// Degrees of freedom: two joints plus MAX_MODES modal coordinates.
pub const DOF: usize = 2 + MAX_MODES;
/// A vector of the generalised coordinates (theta1, theta2, q1..q6).
pub type GVec = SVector<f64, DOF>;
/// A matrix over the generalised coordinates (mass, stiffness, damping).
pub type GMat = SMatrix<f64, DOF, DOF>;

/// Positions Q and velocities Qdot.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ArmState {
    /// Q: theta1, theta2, then the modal coordinates (those beyond n_modes stay 0).
    pub pos: GVec,
    /// Qdot, in the same order.
    pub vel: GVec,
}

impl ArmState {
    /// Every coordinate and rate zero.
    pub fn at_rest() -> Self {
        ArmState {
            pos: GVec::zeros(),
            vel: GVec::zeros(),
        }
    }
    /// The modal coordinates q.
    pub fn q(&self) -> ModeVec {
        self.pos.fixed_rows::<MAX_MODES>(2).into_owned()
    }
    /// The modal rates q_dot.
    pub fn q_dot(&self) -> ModeVec {
        self.vel.fixed_rows::<MAX_MODES>(2).into_owned()
    }
}

/// The arm's physics for one parameter set: modes, modal integrals and damping, precomputed.
#[derive(Clone, Debug, PartialEq)]
pub struct ArmModel {
    /// The parameter set.
    pub params: ArmParams,
    /// The clamped-mass mode shapes of link 2.
    pub modes: ModeSet,
    /// The modal integrals of the mass and stiffness terms.
    pub ints: ModalIntegrals,
    /// Structural damping delta_i = 2 zeta_i omega_i m_i (E2 = diag(delta)).
    pub delta: ModeVec,
}

impl ArmModel {
    /// The model of `params` (validated: the error names the parameter at fault).
    pub fn new(params: &ArmParams) -> Result<Self, ParamError> {
        params.validate()?;
        let modes = ModeSet::compute(params)?;
        let ints = ModalIntegrals::compute(params, &modes);
        let mut delta = ModeVec::zeros();
        for i in 0..params.n_modes {
            delta[i] = 2.0 * params.zeta[i] * modes.modes[i].omega * ints.mqq[(i, i)];
        }
        let model = ArmModel {
            params: params.clone(),
            modes,
            ints,
            delta,
        };
        model.check_finite()?;
        Ok(model)
    }

    /// Every derived quantity the equations use is finite (and omega_soft is a number): a
    /// parameter set at the edge of the representable range (EI = 5e-324) must fail here,
    /// not leave NaN in the validity monitor or the state.
    fn check_finite(&self) -> Result<(), ParamError> {
        let bad = |what: &str, x: f64| ParamError {
            parameter: "the parameter set",
            message: format!(
                "{what} is not finite ({x}): the parameters are outside what the model can represent"
            ),
        };
        for (i, m) in self.modes.modes[..self.n_modes()].iter().enumerate() {
            if !(m.omega.is_finite() && m.omega > 0.0) {
                return Err(bad(&format!("omega_{}", i + 1), m.omega));
            }
        }
        let ints = &self.ints;
        let all = [ints.a, ints.i2, ints.s2]
            .into_iter()
            .chain(ints.c.iter().copied())
            .chain(ints.v.iter().copied())
            .chain(ints.mb.iter().copied())
            .chain(ints.mqq.iter().copied())
            .chain(ints.k.iter().copied())
            .chain(ints.kg.iter().copied())
            .chain(ints.kc.iter().copied())
            .chain(ints.g.iter().copied())
            .chain(ints.mqq_inv.iter().copied())
            .chain(self.delta.iter().copied());
        for x in all {
            if !x.is_finite() {
                return Err(bad("a modal integral", x));
            }
        }
        let soft = self.softening_rate();
        if soft.is_nan() {
            return Err(bad("omega_soft", soft));
        }
        Ok(())
    }

    /// The number of active assumed modes.
    pub fn n_modes(&self) -> usize {
        self.params.n_modes
    }

    /// The stiffening switch as a factor (1 or 0), so the paper's model is the same code.
    fn stiffening(&self) -> f64 {
        if self.params.geometric_stiffening {
            1.0
        } else {
            0.0
        }
    }

    /// The state-dependent blocks of M: the joint block M_thth and the coupling M_thq
    /// (2 x MAX_MODES, zero beyond n_modes). M_qq = ints.mqq is constant.
    ///
    /// With stiffening (docs/model.md, "Geometric stiffening"), the kinetic energy gains
    /// -1/2 Omega^2 q'Kg q - 1/2 L1 cos th2 th1_dot Omega q'Kc q - L1 sin th2 th1_dot q'Kc q_dot,
    /// which enters b, h and M_thq as below.
    pub fn joint_blocks(&self, pos: &GVec) -> (Matrix2<f64>, SMatrix<f64, 2, MAX_MODES>) {
        let trig = pos[1].sin_cos();
        by_modes!(self.joint_blocks_n(pos, trig), self.n_modes())
    }

    /// `joint_blocks` with (sin th2, cos th2) given: one sin_cos serves M and F in a
    /// right-hand side.
    #[inline(always)]
    fn joint_blocks_n<const N: usize>(
        &self,
        pos: &GVec,
        (s2, c2): (f64, f64),
    ) -> (Matrix2<f64>, SMatrix<f64, 2, MAX_MODES>) {
        let k = &self.ints;
        let l1 = self.params.l1;
        let q: ModeVec = pos.fixed_rows::<MAX_MODES>(2).into_owned();
        let n = N;
        let mut b = k.i2 + dot(&q, &mat_vec(&k.mb, &q, n), n);
        let mut h = l1 * (k.s2 * c2 - dot(&k.c, &q, n) * s2);
        let mut coupling = SMatrix::<f64, 2, MAX_MODES>::zeros();
        for i in 0..n {
            coupling[(0, i)] = k.v[i] + l1 * k.c[i] * c2;
            coupling[(1, i)] = k.v[i];
        }
        if self.params.geometric_stiffening {
            let r = mat_vec(&k.kc, &q, n);
            b -= dot(&q, &mat_vec(&k.kg, &q, n), n);
            h -= 0.5 * l1 * c2 * dot(&q, &r, n);
            for i in 0..n {
                coupling[(0, i)] -= l1 * s2 * r[i];
            }
        }
        let joints = Matrix2::new(k.a + b + 2.0 * h, b + h, b + h, b);
        (joints, coupling)
    }

    /// M(th2, q), symmetric positive definite, order 2 + MAX_MODES (inactive modes: unit
    /// diagonal, no coupling).
    pub fn mass_matrix(&self, pos: &GVec) -> GMat {
        let (joints, coupling) = self.joint_blocks(pos);
        let mut m = GMat::zeros();
        m.fixed_view_mut::<2, 2>(0, 0).copy_from(&joints);
        m.fixed_view_mut::<2, MAX_MODES>(0, 2).copy_from(&coupling);
        m.fixed_view_mut::<MAX_MODES, 2>(2, 0)
            .copy_from(&coupling.transpose());
        m.fixed_view_mut::<MAX_MODES, MAX_MODES>(2, 2)
            .copy_from(&self.ints.mqq);
        for i in self.n_modes()..MAX_MODES {
            m[(2 + i, 2 + i)] = 1.0;
        }
        m
    }

    /// M factored through its constant block M_qq: W = M_thq M_qq^-1 and the inverse of the
    /// Schur complement S = M_thth - W M_qth. Exact (no approximation), O(n^2) per call.
    pub fn factor(&self, pos: &GVec) -> Option<MassFactor> {
        let trig = pos[1].sin_cos();
        by_modes!(self.factor_n(pos, trig), self.n_modes())
    }

    #[inline(always)]
    fn factor_n<const N: usize>(&self, pos: &GVec, trig: (f64, f64)) -> Option<MassFactor> {
        let (joints, coupling) = self.joint_blocks_n::<N>(pos, trig);
        let n = N;
        let inv = &self.ints.mqq_inv;
        let mut w = SMatrix::<f64, 2, MAX_MODES>::zeros();
        let mut schur = joints;
        for r in 0..2 {
            for j in 0..n {
                let mut s = 0.0;
                for i in 0..n {
                    s += coupling[(r, i)] * inv[(i, j)];
                }
                w[(r, j)] = s;
            }
            for c in 0..2 {
                let mut s = 0.0;
                for j in 0..n {
                    s += w[(r, j)] * coupling[(c, j)];
                }
                schur[(r, c)] -= s;
            }
        }
        let s_inv = spd_inverse_2x2(&schur)?;
        Some(MassFactor { w, s_inv, n })
    }

    /// Velocity terms F = [F_th1, F_th2, F_q] (Coriolis and centrifugal; with stiffening, also
    /// the terms of the foreshortening energy).
    pub fn velocity_terms(&self, pos: &GVec, vel: &GVec) -> GVec {
        let trig = pos[1].sin_cos();
        by_modes!(self.velocity_terms_n(pos, vel, trig), self.n_modes())
    }

    #[inline(always)]
    fn velocity_terms_n<const N: usize>(
        &self,
        pos: &GVec,
        vel: &GVec,
        (s2, c2): (f64, f64),
    ) -> GVec {
        let k = &self.ints;
        let l1 = self.params.l1;
        let q: ModeVec = pos.fixed_rows::<MAX_MODES>(2).into_owned();
        let qd: ModeVec = vel.fixed_rows::<MAX_MODES>(2).into_owned();
        let (t1d, t2d) = (vel[0], vel[1]);
        let omega = t1d + t2d;
        let n = N;
        let g = l1 * (k.s2 * s2 + dot(&k.c, &q, n) * c2);
        let mbq = mat_vec(&k.mb, &q, n);
        let qmbqd = dot(&mbq, &qd, n);
        let mut f = GVec::zeros();
        f[0] = 2.0 * qmbqd * omega
            - g * (2.0 * t1d * t2d + t2d * t2d)
            - 2.0 * l1 * s2 * dot(&k.c, &qd, n) * omega;
        f[1] = 2.0 * qmbqd * omega + g * t1d * t1d;
        for i in 0..n {
            f[2 + i] = l1 * k.c[i] * s2 * t1d * t1d - mbq[i] * omega * omega;
        }
        if self.params.geometric_stiffening {
            let kgq = mat_vec(&k.kg, &q, n);
            let r = mat_vec(&k.kc, &q, n);
            let gdot = 2.0 * dot(&kgq, &qd, n); // d/dt q'Kg q
            let qkcq = dot(&q, &r, n);
            let r_qd = dot(&r, &qd, n);
            f[0] += -omega * gdot + 0.5 * l1 * s2 * t2d * (omega + t1d) * qkcq
                - 2.0 * l1 * c2 * omega * r_qd
                - l1 * s2 * dot(&qd, &mat_vec(&k.kc, &qd, n), n);
            f[1] += -omega * gdot - 0.5 * l1 * s2 * t1d * t1d * qkcq;
            for i in 0..n {
                f[2 + i] += omega * omega * kgq[i] + l1 * c2 * t1d * t1d * r[i];
            }
        }
        f
    }

    /// Right-hand side without M and F: [tau - E1 th_dot; -E2 q_dot - K q].
    pub fn applied_forces(&self, state: &ArmState, tau: [f64; 2]) -> GVec {
        by_modes!(self.applied_forces_n(state, tau), self.n_modes())
    }

    #[inline(always)]
    fn applied_forces_n<const N: usize>(&self, state: &ArmState, tau: [f64; 2]) -> GVec {
        let mut r = GVec::zeros();
        r[0] = tau[0] - self.params.mu[0] * state.vel[0];
        r[1] = tau[1] - self.params.mu[1] * state.vel[1];
        let n = N;
        let kq = mat_vec(&self.ints.k, &state.q(), n);
        for i in 0..n {
            r[2 + i] = -self.delta[i] * state.vel[2 + i] - kq[i];
        }
        r
    }

    /// Accelerations Qddot for joint torques tau = u + d. Non-finite if M is singular, which
    /// cannot happen for validated parameters; the caller checks finiteness.
    pub fn acceleration(&self, state: &ArmState, tau: [f64; 2]) -> GVec {
        by_modes!(self.acceleration_n(state, tau), self.n_modes())
    }

    fn acceleration_n<const N: usize>(&self, state: &ArmState, tau: [f64; 2]) -> GVec {
        let trig = state.pos[1].sin_cos();
        let rhs = self.applied_forces_n::<N>(state, tau)
            - self.velocity_terms_n::<N>(&state.pos, &state.vel, trig);
        match self.factor_n::<N>(&state.pos, trig) {
            Some(f) => f.solve_n::<N>(&self.ints.mqq_inv, &rhs),
            None => GVec::repeat(f64::NAN),
        }
    }

    /// H = 1/2 Qdot^T M Qdot + 1/2 q^T K q.
    pub fn energy(&self, state: &ArmState) -> f64 {
        self.kinetic_energy(state) + self.elastic_energy(state)
    }

    /// Kinetic energy 1/2 Qdot^T M(Q) Qdot.
    pub fn kinetic_energy(&self, state: &ArmState) -> f64 {
        0.5 * state.vel.dot(&(self.mass_matrix(&state.pos) * state.vel))
    }

    /// Elastic energy 1/2 q^T K q.
    pub fn elastic_energy(&self, state: &ArmState) -> f64 {
        let q = state.q();
        0.5 * q.dot(&(self.ints.k * q))
    }

    /// th_dot^T tau: power delivered by the joint torques.
    pub fn input_power(&self, state: &ArmState, tau: [f64; 2]) -> f64 {
        state.vel[0] * tau[0] + state.vel[1] * tau[1]
    }

    /// th_dot^T E1 th_dot + q_dot^T E2 q_dot.
    pub fn dissipation_power(&self, state: &ArmState) -> f64 {
        let mut p =
            self.params.mu[0] * state.vel[0].powi(2) + self.params.mu[1] * state.vel[1].powi(2);
        for i in 0..self.n_modes() {
            p += self.delta[i] * state.vel[2 + i].powi(2);
        }
        p
    }

    /// w''(x): curvature of link 2.
    pub fn curvature(&self, x: f64, q: &ModeVec) -> f64 {
        (0..self.n_modes())
            .map(|i| self.modes.modes[i].derivative(2, x) * q[i])
            .sum()
    }

    /// w(L2).
    pub fn tip_deflection(&self, q: &ModeVec) -> f64 {
        self.ints.phi_tip.dot(q)
    }

    /// The axial shortening of link 2 at its tip, u(L2) = -1/2 int w'^2 dx = -1/2 q^T G q, kept
    /// with geometric stiffening (the model it belongs to); 0 without it, the paper's linear
    /// kinematics (docs/model.md, "Geometric stiffening").
    pub fn tip_foreshortening(&self, q: &ModeVec) -> f64 {
        if !self.params.geometric_stiffening {
            return 0.0;
        }
        let n = self.n_modes();
        -0.5 * dot(q, &mat_vec(&self.ints.g, q, n), n)
    }

    /// Tip position in the plane: x_tip = L1 cos th1 + (L2 + u) cos(th1 + th2) - w sin(th1 + th2)
    /// and likewise y_tip, u the foreshortening (0 without stiffening).
    pub fn tip_position(&self, pos: &GVec) -> [f64; 2] {
        let p = &self.params;
        let q = pos.fixed_rows::<MAX_MODES>(2).into_owned();
        let w = self.tip_deflection(&q);
        let axial = p.l2 + self.tip_foreshortening(&q);
        let (s1, c1) = pos[0].sin_cos();
        let (s12, c12) = (pos[0] + pos[1]).sin_cos();
        [
            p.l1 * c1 + axial * c12 - w * s12,
            p.l1 * s1 + axial * s12 + w * c12,
        ]
    }

    /// Redefined outputs y = th + D q, y2 = th2 + (alpha/L2) w(L2) (paper eqs. 4-6).
    pub fn redefined_output(&self, pos: &GVec, alpha: f64) -> [f64; 2] {
        let w = self.tip_deflection(&pos.fixed_rows::<MAX_MODES>(2).into_owned());
        [pos[0], pos[1] + alpha / self.params.l2 * w]
    }

    /// alpha* = L2 / (phi(L2)^T Mqq^-1 v) over the active modes: the zero dynamics of the
    /// redefined output are stable for alpha < alpha* (docs/model.md, "Output redefinition").
    pub fn alpha_star(&self) -> f64 {
        let n = self.n_modes();
        let mqq = DMatrix::from_fn(n, n, |i, j| self.ints.mqq[(i, j)]);
        let v = nalgebra::DVector::from_fn(n, |i, _| self.ints.v[i]);
        let phi = nalgebra::DVector::from_fn(n, |i, _| self.ints.phi_tip[i]);
        match mqq.cholesky() {
            Some(ch) => self.params.l2 / phi.dot(&ch.solve(&v)),
            None => f64::NAN,
        }
    }

    /// The link-2 rate Omega at which K - Omega^2 Mb (with stiffening: K - Omega^2 (Mb - Kg))
    /// stops being positive definite: the onset of the spurious centrifugal-softening
    /// instability (docs/model.md, "Validity domain"). With stiffening Kg - Mb is positive
    /// definite (docs/model.md proves it), so the rate is infinite up to rounding.
    pub fn softening_rate(&self) -> f64 {
        let n = self.n_modes();
        let s = self.stiffening();
        let mb = DMatrix::from_fn(n, n, |i, j| self.ints.mb[(i, j)] - s * self.ints.kg[(i, j)]);
        let k = DMatrix::from_fn(n, n, |i, j| self.ints.k[(i, j)]);
        // Smallest s with det(K - s Mb) = 0: s = 1 / lambda_max(Lk^-1 Mb Lk^-T), K = Lk Lk^T.
        let Some(ch) = k.cholesky() else { return 0.0 };
        let l = ch.l();
        let Some(linv) = l.clone().try_inverse() else {
            return 0.0;
        };
        let a = &linv * mb * linv.transpose();
        let sym = (&a + a.transpose()) * 0.5;
        let lmax = sym.symmetric_eigenvalues().max();
        if lmax <= 0.0 {
            f64::INFINITY
        } else {
            (1.0 / lmax).sqrt()
        }
    }

    /// Highest natural frequency among the active modes (rad/s).
    pub fn highest_mode_frequency(&self) -> f64 {
        self.modes.modes[..self.n_modes()]
            .iter()
            .map(|m| m.omega)
            .fold(0.0, f64::max)
    }

    /// Clamped-mass natural frequencies of all computed modes (rad/s), also the inactive ones.
    pub fn mode_frequencies(&self) -> [f64; MAX_MODES] {
        std::array::from_fn(|i| self.modes.modes[i].omega)
    }
}

/// The inverse of a symmetric positive definite 2x2 matrix in closed form, or None if it is not
/// positive definite (or not finite): the test Cholesky would make (a > 0, det > 0), at a
/// fraction of its cost.
#[inline(always)]
fn spd_inverse_2x2(s: &Matrix2<f64>) -> Option<Matrix2<f64>> {
    let (a, b, d) = (s[(0, 0)], s[(0, 1)], s[(1, 1)]);
    let det = a * d - b * b;
    if !(a > 0.0 && det > 0.0 && det.is_finite()) {
        return None;
    }
    let r = 1.0 / det;
    Some(Matrix2::new(d * r, -b * r, -b * r, a * r))
}

/// M factored through its constant block (ArmModel::factor).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MassFactor {
    /// W = M_thq M_qq^-1 (2 x MAX_MODES).
    pub w: SMatrix<f64, 2, MAX_MODES>,
    /// S^-1, S = M_thth - M_thq M_qq^-1 M_qth.
    pub s_inv: Matrix2<f64>,
    /// Active modes.
    pub n: usize,
}

impl MassFactor {
    /// M^-1 rhs: a_th = S^-1 (r_th - W r_q), a_q = M_qq^-1 r_q - W' a_th. Inactive modes get
    /// 0 (their rows of M_qq^-1 and W are 0).
    pub fn solve(&self, mqq_inv: &ModeMat, rhs: &GVec) -> GVec {
        by_modes!(self.solve_n(mqq_inv, rhs), self.n)
    }

    #[inline(always)]
    fn solve_n<const N: usize>(&self, mqq_inv: &ModeMat, rhs: &GVec) -> GVec {
        let n = N;
        let r_q: ModeVec = rhs.fixed_rows::<MAX_MODES>(2).into_owned();
        let mut r_th = nalgebra::Vector2::new(rhs[0], rhs[1]);
        for r in 0..2 {
            r_th[r] -= dot(&self.w.row(r).transpose(), &r_q, n);
        }
        let a_th = self.s_inv * r_th;
        let a_q = mat_vec(mqq_inv, &r_q, n);
        let mut a = GVec::zeros();
        a[0] = a_th[0];
        a[1] = a_th[1];
        for i in 0..n {
            a[2 + i] = a_q[i] - self.w[(0, i)] * a_th[0] - self.w[(1, i)] * a_th[1];
        }
        a
    }

    /// The joint columns of M^-1: [S^-1; -W' S^-1].
    pub fn joint_columns(&self) -> SMatrix<f64, DOF, 2> {
        let mut h = SMatrix::<f64, DOF, 2>::zeros();
        h.fixed_view_mut::<2, 2>(0, 0).copy_from(&self.s_inv);
        h.fixed_view_mut::<MAX_MODES, 2>(2, 0)
            .copy_from(&(-(self.w.transpose() * self.s_inv)));
        h
    }
}

#[cfg(test)]
mod tests {
    use super::spd_inverse_2x2;
    use nalgebra::Matrix2;

    #[test]
    fn the_closed_form_inverse_inverts_and_refuses_what_cholesky_refuses() {
        let s = Matrix2::new(2.0, 0.5, 0.5, 1.0);
        let inv = spd_inverse_2x2(&s).unwrap();
        assert!((s * inv - Matrix2::identity()).abs().max() < 1e-15);
        let by_cholesky = s.cholesky().unwrap().inverse();
        assert!((inv - by_cholesky).abs().max() < 1e-15);
        for (what, m) in [
            ("negative definite", Matrix2::new(-1.0, 0.0, 0.0, -1.0)),
            ("indefinite", Matrix2::new(1.0, 2.0, 2.0, 1.0)),
            ("singular", Matrix2::new(1.0, 1.0, 1.0, 1.0)),
            ("zero", Matrix2::zeros()),
            (
                "determinant overflows",
                Matrix2::new(1e200, 0.0, 0.0, 1e200),
            ),
            ("not a number", Matrix2::new(f64::NAN, 0.0, 0.0, 1.0)),
        ] {
            assert!(spd_inverse_2x2(&m).is_none(), "{what}: {m:?}");
            // nalgebra's Cholesky refuses the same, except the overflowing determinant: it
            // factors that one, refused here on purpose (det = inf is no inverse)
            match what {
                "determinant overflows" => assert!(m.cholesky().is_some()),
                "not a number" => {}
                _ => assert!(m.cholesky().is_none(), "{what}"),
            }
        }
    }
}
