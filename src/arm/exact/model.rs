//! Equations of motion of the arm with link 2 as an inextensible elastica (docs/exact-model.md).
//!
//! Coordinates Q = (th1, th2, a_1..a_n): the angle of link 2's centreline against its clamped
//! tangent is psi(s) = sum_i a_i chi_i(s) with chi_i = phi_i', the slopes of the clamped-mass
//! modes of the assumed-modes model. The centreline in the hub frame is
//! r(s) = int_0^s (cos psi, sin psi) ds', exact for any deflection of an inextensible beam;
//! linearised, y(s) = sum a_i phi_i(s), so the model's linearisation is the assumed-modes
//! model's with q = a. The kinetic energy sums rho |v|^2 over the grid's nodes (weights w_k),
//! the tip mass at r(L), the tip inertia on th1 + th2 + psi(L), the hub and link 1; the elastic
//! energy is 1/2 int EI psi'^2 = 1/2 a^T K a with the assumed-modes K. The equations follow
//! from d'Alembert's principle over those points: M(Q) Qdd + F(Q, Qdot) = forces with
//! M = sum m_p J_p^T J_p and F = sum m_p J_p^T (Jdot_p Qdot), J_p = d r_p / d Q.

use super::grid::{Grid, MAX_NODES};
use crate::arm::dynamics::{ArmModel, ArmState, DOF, GMat, GVec};
use crate::arm::integrals::ModeMat;
use crate::arm::params::{ArmParams, MAX_MODES, ParamError};

/// The structural damping law of link 2 (docs/exact-model.md, "Damping").
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum StructuralDamping {
    /// A viscous law on the modal components of the curvature rate: the generalised force
    /// -diag(2 zeta_i omega_i m_i) adot, the assumed-modes plant's E2 on the same modes, so the two
    /// plants agree in the small-deflection limit. The default.
    Modal,
    /// Kelvin-Voigt on the curvature rate, bending moment EI (psi' + eta psi'_dot) with
    /// eta = 2 zeta1 / omega_1: mode 1 has the damping ratio zeta1, mode i has
    /// zeta1 omega_i / omega_1 (stiffness-proportional).
    KelvinVoigt,
}

impl StructuralDamping {
    /// The law of the FMU's Integer parameter `damping_law` (0 modal, 1 Kelvin-Voigt).
    pub fn from_code(code: i32) -> Option<Self> {
        match code {
            0 => Some(StructuralDamping::Modal),
            1 => Some(StructuralDamping::KelvinVoigt),
            _ => None,
        }
    }

    /// The inverse of [`from_code`](Self::from_code).
    pub fn code(self) -> i32 {
        match self {
            StructuralDamping::Modal => 0,
            StructuralDamping::KelvinVoigt => 1,
        }
    }
}

/// Default number of grid nodes, the FMU's: with 3 shape functions, 8 nodes are within 0.02 %
/// of peak w_tip of the converged setting on the SMC-2 replay, as close as 12 nodes
/// (docs/exact-model.md, "Speed").
pub const DEFAULT_NODES: usize = 8;

/// Points of the kinematics: the N nodes and the tip.
const P: usize = MAX_NODES + 1;

/// Integrands per node: the tangent, the curl term, and one normal per shape function.
const INTEGRANDS: usize = 4 + 2 * MAX_MODES;

/// The shape of link 2 at one configuration: the centreline and its derivatives in the a_i.
pub struct Shape {
    /// Points used: N nodes, then the tip.
    pub points: usize,
    /// psi at the nodes.
    psi: [f64; MAX_NODES],
    /// (cos psi, sin psi) at the nodes.
    tangent: [[f64; 2]; MAX_NODES],
    /// psi(L).
    pub psi_tip: f64,
    /// r at the nodes and the tip, hub frame (x along the clamped tangent).
    pub r: [[f64; 2]; P],
    /// d r / d a_i at the nodes and the tip.
    pub ri: [[[f64; 2]; P]; MAX_MODES],
}

/// The arm with an exact link 2 for one parameter set, with everything constant precomputed.
#[derive(Clone, Debug, PartialEq)]
pub struct ExactModel {
    /// The parameters (`n_modes`: the number of shape functions; `geometric_stiffening` is not
    /// used, the kinematics being exact).
    pub params: ArmParams,
    /// The assumed-modes model of the same arm without stiffening: its modes, K, frequencies.
    pub linear: ArmModel,
    /// The structural damping law.
    pub damping: StructuralDamping,
    /// The material grid of link 2.
    pub grid: Grid,
    /// chi_i(s_k) = phi_i'(s_k).
    chi: [[f64; MAX_NODES]; MAX_MODES],
    /// chi_i(L).
    chi_tip: [f64; MAX_MODES],
    /// phi_i(s_k), for the modal projections.
    phi: [[f64; MAX_NODES]; MAX_MODES],
    /// rho w_k at the nodes, then m_tip.
    mass: [f64; P],
    /// Generalised structural damping matrix over the a_i.
    damping_matrix: ModeMat,
}

/// Solves M x = b over the leading `k` rows and columns of a symmetric positive definite M by
/// Cholesky (M = L L^T, column by column); the rows beyond k are M's unit diagonal and b's
/// entries there (0). None if M is not positive definite or not finite.
fn solve_spd(m: &GMat, b: &GVec, k: usize) -> Option<GVec> {
    let mut l = [[0.0; DOF]; DOF];
    for j in 0..k {
        let mut d = m[(j, j)];
        for c in 0..j {
            d -= l[j][c] * l[j][c];
        }
        if !(d > 0.0 && d.is_finite()) {
            return None;
        }
        let djj = d.sqrt();
        l[j][j] = djj;
        for i in j + 1..k {
            let mut s = m[(i, j)];
            for c in 0..j {
                s -= l[i][c] * l[j][c];
            }
            l[i][j] = s / djj;
        }
    }
    let mut x = *b;
    for i in 0..k {
        let mut s = x[i];
        for c in 0..i {
            s -= l[i][c] * x[c];
        }
        x[i] = s / l[i][i];
    }
    for i in (0..k).rev() {
        let mut s = x[i];
        for c in i + 1..k {
            s -= l[c][i] * x[c];
        }
        x[i] = s / l[i][i];
    }
    Some(x)
}

#[inline(always)]
fn dot2(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

impl ExactModel {
    /// The model of `params` with `nodes` grid nodes; an error names the parameter at fault.
    pub fn new(
        params: &ArmParams,
        damping: StructuralDamping,
        nodes: usize,
    ) -> Result<Self, ParamError> {
        let mut lin_params = params.clone();
        lin_params.geometric_stiffening = false;
        let linear = ArmModel::new(&lin_params)?;
        let grid = Grid::new(nodes, params.l2).map_err(|message| ParamError {
            parameter: "n_nodes",
            message,
        })?;
        let n = params.n_modes;
        let modes = &linear.modes.modes;
        let mut chi = [[0.0; MAX_NODES]; MAX_MODES];
        let mut phi = [[0.0; MAX_NODES]; MAX_MODES];
        let mut chi_tip = [0.0; MAX_MODES];
        for i in 0..n {
            for k in 0..grid.n {
                chi[i][k] = modes[i].derivative(1, grid.s[k]);
                phi[i][k] = modes[i].phi(grid.s[k]);
            }
            chi_tip[i] = modes[i].derivative(1, params.l2);
        }
        let mut mass = [0.0; P];
        for k in 0..grid.n {
            mass[k] = params.rho * grid.w[k];
        }
        mass[grid.n] = params.m_tip;
        let mut damping_matrix = ModeMat::zeros();
        match damping {
            StructuralDamping::Modal => {
                for i in 0..n {
                    damping_matrix[(i, i)] = linear.delta[i];
                }
            }
            StructuralDamping::KelvinVoigt => {
                let eta = 2.0 * params.zeta[0] / modes[0].omega;
                for i in 0..n {
                    for j in 0..n {
                        damping_matrix[(i, j)] = eta * linear.ints.k[(i, j)];
                    }
                }
            }
        }
        Ok(ExactModel {
            params: params.clone(),
            linear,
            damping,
            grid,
            chi,
            chi_tip,
            phi,
            mass,
            damping_matrix,
        })
    }

    /// The number of shape functions of the angle field.
    pub fn n_modes(&self) -> usize {
        self.params.n_modes
    }

    /// The centreline at the configuration `pos` (its a_i from index 2).
    pub fn shape(&self, pos: &GVec) -> Shape {
        let (n, g) = (self.n_modes(), &self.grid);
        let nn = g.n;
        let mut s = Shape {
            points: nn + 1,
            psi: [0.0; MAX_NODES],
            tangent: [[0.0; 2]; MAX_NODES],
            psi_tip: 0.0,
            r: [[0.0; 2]; P],
            ri: [[[0.0; 2]; P]; MAX_MODES],
        };
        for i in 0..n {
            let a = pos[2 + i];
            for k in 0..nn {
                s.psi[k] += a * self.chi[i][k];
            }
            s.psi_tip += a * self.chi_tip[i];
        }
        // chi_i (-sin psi, cos psi): the integrand of d r / d a_i
        let mut normal = [[[0.0; 2]; MAX_NODES]; MAX_MODES];
        for k in 0..nn {
            let (sn, cs) = s.psi[k].sin_cos();
            s.tangent[k] = [cs, sn];
            for i in 0..n {
                normal[i][k] = [-sn * self.chi[i][k], cs * self.chi[i][k]];
            }
        }
        for j in 0..=nn {
            let row = g.row(j);
            let mut r = [0.0; 2];
            for k in 0..nn {
                r[0] += row[k] * s.tangent[k][0];
                r[1] += row[k] * s.tangent[k][1];
            }
            s.r[j] = r;
            for i in 0..n {
                let mut d = [0.0; 2];
                for k in 0..nn {
                    d[0] += row[k] * normal[i][k][0];
                    d[1] += row[k] * normal[i][k][1];
                }
                s.ri[i][j] = d;
            }
        }
        s
    }

    /// The mass matrix (order 2 + n; the rows of inactive shape functions are unit diagonal) and
    /// the velocity terms F at the state, from one shape evaluation.
    pub fn mass_and_velocity_terms(&self, state: &ArmState) -> (GMat, GVec) {
        match self.n_modes() {
            1 => self.terms::<1>(state),
            2 => self.terms::<2>(state),
            3 => self.terms::<3>(state),
            4 => self.terms::<4>(state),
            5 => self.terms::<5>(state),
            _ => self.terms::<6>(state),
        }
    }

    /// M and F for NM shape functions, the centreline integrated row by row: per node the
    /// integrands (cos psi, sin psi), chi_i (-sin psi, cos psi) and psidot^2 (cos psi, sin psi),
    /// their integrals to each point by one row of the cumulative matrix, and the point's terms
    /// added at once (no shape is stored).
    #[inline(always)]
    fn terms<const NM: usize>(&self, state: &ArmState) -> (GMat, GVec) {
        let p = &self.params;
        let nn = self.grid.n;
        let (pos, vel) = (&state.pos, &state.vel);
        let (s2, c2) = pos[1].sin_cos();
        let (t1d, t2d) = (vel[0], vel[1]);
        let om = t1d + t2d;
        // J_th1 = L1 e + E r, J_th2 = E r, J_ai = r_i (hub frame, E the quarter turn)
        let e = [p.l1 * s2, p.l1 * c2];
        // the bias acceleration's joint part: -L1 th1d^2 (cos th2, -sin th2)
        let joint_acc = [-p.l1 * t1d * t1d * c2, p.l1 * t1d * t1d * s2];
        let mut a = [0.0; NM];
        let mut ad = [0.0; NM];
        for i in 0..NM {
            a[i] = pos[2 + i];
            ad[i] = vel[2 + i];
        }
        // per node: [t_x, t_y, c_x, c_y, n_1x, n_1y, ..]
        let mut integrand = [[0.0; INTEGRANDS]; MAX_NODES];
        for k in 0..nn {
            let (mut psi, mut pd) = (0.0, 0.0);
            for i in 0..NM {
                psi += a[i] * self.chi[i][k];
                pd += ad[i] * self.chi[i][k];
            }
            let (sn, cs) = psi.sin_cos();
            let row = &mut integrand[k];
            row[0] = cs;
            row[1] = sn;
            row[2] = pd * pd * cs;
            row[3] = pd * pd * sn;
            for i in 0..NM {
                row[4 + 2 * i] = -sn * self.chi[i][k];
                row[5 + 2 * i] = cs * self.chi[i][k];
            }
        }
        let width = 4 + 2 * NM;
        let mut m = GMat::zeros();
        let mut f = GVec::zeros();
        for j in 0..=nn {
            let mp = self.mass[j];
            let row = self.grid.row(j);
            let mut v = [0.0; INTEGRANDS];
            for (k, &rk) in row.iter().enumerate() {
                let col = &integrand[k];
                for c in 0..width {
                    v[c] += rk * col[c];
                }
            }
            let r = [v[0], v[1]];
            let cc = [v[2], v[3]];
            let mut ri = [[0.0; 2]; NM];
            let mut rdot = [0.0; 2];
            for i in 0..NM {
                ri[i] = [v[4 + 2 * i], v[5 + 2 * i]];
                rdot[0] += ad[i] * ri[i][0];
                rdot[1] += ad[i] * ri[i][1];
            }
            let er = [-r[1], r[0]];
            let j1 = [e[0] + er[0], e[1] + er[1]];
            // a_b = -L1 th1d^2 e' + 2 om E rdot - om^2 r - c
            let ab = [
                joint_acc[0] - 2.0 * om * rdot[1] - om * om * r[0] - cc[0],
                joint_acc[1] + 2.0 * om * rdot[0] - om * om * r[1] - cc[1],
            ];
            m[(0, 0)] += mp * dot2(j1, j1);
            m[(0, 1)] += mp * dot2(j1, er);
            m[(1, 1)] += mp * dot2(er, er);
            f[0] += mp * dot2(j1, ab);
            f[1] += mp * dot2(er, ab);
            for i in 0..NM {
                m[(0, 2 + i)] += mp * dot2(j1, ri[i]);
                m[(1, 2 + i)] += mp * dot2(er, ri[i]);
                for l in i..NM {
                    m[(2 + i, 2 + l)] += mp * dot2(ri[i], ri[l]);
                }
                f[2 + i] += mp * dot2(ri[i], ab);
            }
        }
        // the rigid bodies: link 1 with hub 1, the hub mass and inertia, the tip inertia
        let spin = p.j_hub + p.j_tip;
        m[(0, 0)] += p.j1 + p.m_hub * p.l1 * p.l1 + spin;
        m[(0, 1)] += spin;
        m[(1, 1)] += spin;
        for i in 0..NM {
            m[(0, 2 + i)] += p.j_tip * self.chi_tip[i];
            m[(1, 2 + i)] += p.j_tip * self.chi_tip[i];
            for l in i..NM {
                m[(2 + i, 2 + l)] += p.j_tip * self.chi_tip[i] * self.chi_tip[l];
            }
        }
        for i in 0..DOF {
            for l in 0..i {
                m[(i, l)] = m[(l, i)];
            }
        }
        for i in NM..MAX_MODES {
            m[(2 + i, 2 + i)] = 1.0;
        }
        (m, f)
    }

    /// The mass matrix M(Q).
    pub fn mass_matrix(&self, pos: &GVec) -> GMat {
        let state = ArmState {
            pos: *pos,
            vel: GVec::zeros(),
        };
        self.mass_and_velocity_terms(&state).0
    }

    /// [tau - E1 th_dot; -D adot - K a].
    pub fn applied_forces(&self, state: &ArmState, tau: [f64; 2]) -> GVec {
        let mut r = GVec::zeros();
        r[0] = tau[0] - self.params.mu[0] * state.vel[0];
        r[1] = tau[1] - self.params.mu[1] * state.vel[1];
        let (k, d) = (&self.linear.ints.k, &self.damping_matrix);
        for i in 0..self.n_modes() {
            let mut s = 0.0;
            for l in 0..self.n_modes() {
                s += k[(i, l)] * state.pos[2 + l] + d[(i, l)] * state.vel[2 + l];
            }
            r[2 + i] = -s;
        }
        r
    }

    /// Qddot for joint torques tau = u + d; NaN where M is not positive definite (a state far
    /// outside anything physical), which the integrator reports.
    pub fn acceleration(&self, state: &ArmState, tau: [f64; 2]) -> GVec {
        let (m, f) = self.mass_and_velocity_terms(state);
        let rhs = self.applied_forces(state, tau) - f;
        solve_spd(&m, &rhs, 2 + self.n_modes()).unwrap_or(GVec::repeat(f64::NAN))
    }

    /// H = 1/2 Qdot^T M Qdot + 1/2 a^T K a.
    pub fn energy(&self, state: &ArmState) -> f64 {
        self.kinetic_energy(state) + self.elastic_energy(state)
    }

    /// 1/2 Qdot^T M(Q) Qdot.
    pub fn kinetic_energy(&self, state: &ArmState) -> f64 {
        0.5 * state.vel.dot(&(self.mass_matrix(&state.pos) * state.vel))
    }

    /// 1/2 a^T K a = 1/2 int EI psi'^2 ds.
    pub fn elastic_energy(&self, state: &ArmState) -> f64 {
        self.linear.elastic_energy(state)
    }

    /// th_dot^T tau.
    pub fn input_power(&self, state: &ArmState, tau: [f64; 2]) -> f64 {
        state.vel[0] * tau[0] + state.vel[1] * tau[1]
    }

    /// th_dot^T E1 th_dot + adot^T D adot.
    pub fn dissipation_power(&self, state: &ArmState) -> f64 {
        let p = &self.params;
        let mut s = p.mu[0] * state.vel[0].powi(2) + p.mu[1] * state.vel[1].powi(2);
        let n = self.n_modes();
        for i in 0..n {
            for l in 0..n {
                s += state.vel[2 + i] * self.damping_matrix[(i, l)] * state.vel[2 + l];
            }
        }
        s
    }

    /// Curvature psi'(x) at arc length x: exact for the inextensible beam.
    pub fn curvature(&self, x: f64, pos: &GVec) -> f64 {
        (0..self.n_modes())
            .map(|i| self.linear.modes.modes[i].derivative(2, x) * pos[2 + i])
            .sum()
    }

    /// The tip in the hub frame: (L2 + axial displacement, transverse deflection w_tip).
    pub fn tip_in_hub_frame(shape: &Shape) -> [f64; 2] {
        shape.r[shape.points - 1]
    }

    /// The tip in the plane.
    pub fn tip_position(&self, pos: &GVec, shape: &Shape) -> [f64; 2] {
        let p = &self.params;
        let r = Self::tip_in_hub_frame(shape);
        let (s1, c1) = pos[0].sin_cos();
        let (s12, c12) = (pos[0] + pos[1]).sin_cos();
        [
            p.l1 * c1 + c12 * r[0] - s12 * r[1],
            p.l1 * s1 + s12 * r[0] + c12 * r[1],
        ]
    }

    /// The modal coordinates of the deflection and their rates: the mass-weighted projections
    /// q_i = <phi_i, y> / m_i and dq_i = <phi_i, ydot> / m_i, with
    /// <f, y> = int rho f y ds + m_tip f(L) y(L) + J_tip f'(L) psi(L) (the inner product in which
    /// the clamped modes are orthogonal, y the transverse displacement in the hub frame, psi(L) the
    /// tip body's rotation). In the small-deflection limit q = a.
    pub fn modal_projection(
        &self,
        state: &ArmState,
        shape: &Shape,
    ) -> ([f64; MAX_MODES], [f64; MAX_MODES]) {
        let p = &self.params;
        let (n, nn) = (self.n_modes(), self.grid.n);
        let mut ydot = [0.0; P];
        for j in 0..=nn {
            for i in 0..n {
                ydot[j] += state.vel[2 + i] * shape.ri[i][j][1];
            }
        }
        let psidot_tip: f64 = (0..n).map(|i| state.vel[2 + i] * self.chi_tip[i]).sum();
        let ints = &self.linear.ints;
        let mut q = [0.0; MAX_MODES];
        let mut dq = [0.0; MAX_MODES];
        for i in 0..n {
            let (mut a, mut b) = (0.0, 0.0);
            for k in 0..nn {
                a += self.mass[k] * self.phi[i][k] * shape.r[k][1];
                b += self.mass[k] * self.phi[i][k] * ydot[k];
            }
            a += p.m_tip * ints.phi_tip[i] * shape.r[nn][1]
                + p.j_tip * self.chi_tip[i] * shape.psi_tip;
            b += p.m_tip * ints.phi_tip[i] * ydot[nn] + p.j_tip * self.chi_tip[i] * psidot_tip;
            q[i] = a / ints.mqq[(i, i)];
            dq[i] = b / ints.mqq[(i, i)];
        }
        (q, dq)
    }

    /// The largest |psi| over the nodes and the tip at `pos`: how far link 2 is turned against
    /// its clamp.
    pub fn largest_angle(&self, pos: &GVec) -> f64 {
        let n = self.n_modes();
        let angle = |shape: &dyn Fn(usize) -> f64| -> f64 {
            (0..n).map(|i| pos[2 + i] * shape(i)).sum::<f64>().abs()
        };
        (0..self.grid.n).fold(angle(&|i| self.chi_tip[i]), |m, k| {
            m.max(angle(&|i| self.chi[i][k]))
        })
    }

    /// Highest frequency of the linearisation among the active shape functions (rad/s).
    pub fn highest_mode_frequency(&self) -> f64 {
        self.linear.highest_mode_frequency()
    }
}
