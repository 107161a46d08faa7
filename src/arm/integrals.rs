//! Constants and modal integrals of the arm (docs/model.md, "Constants and
//! modal integrals"). Integrals over link 2 use Gauss-Legendre quadrature of degree 48, which
//! is exact to rounding for the hyperbolic/trigonometric shapes of the first modes.

use super::modes::ModeSet;
use super::params::{ArmParams, MAX_MODES};
use super::quadrature::quadrature;
use nalgebra::{DMatrix, SMatrix, SVector};
use serde::{Deserialize, Serialize};

/// A vector over the modes (MAX_MODES entries, those beyond n_modes zero).
pub type ModeVec = SVector<f64, MAX_MODES>;
/// A matrix over the modes.
pub type ModeMat = SMatrix<f64, MAX_MODES, MAX_MODES>;

/// The modal integrals of link 2 that the mass matrix, the stiffness and the tip kinematics use
/// (docs/model.md).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ModalIntegrals {
    /// a = J1 + (m_hub + rho L2 + m_tip) L1^2
    pub a: f64,
    /// I2 = J_hub + rho L2^3/3 + m_tip L2^2 + J_tip
    pub i2: f64,
    /// S2 = rho L2^2/2 + m_tip L2
    pub s2: f64,
    /// int rho phi_i dx
    pub int_rho_phi: ModeVec,
    /// int rho x phi_i dx
    pub int_rho_x_phi: ModeVec,
    /// c_i = int rho phi_i dx + m_tip phi_i(L2)
    pub c: ModeVec,
    /// v_i = int rho x phi_i dx + m_tip L2 phi_i(L2) + J_tip phi_i'(L2)
    pub v: ModeVec,
    /// Mb_ij = int rho phi_i phi_j dx + m_tip phi_i(L2) phi_j(L2)
    pub mb: ModeMat,
    /// Mqq = Mb + J_tip phi'(L2) phi'(L2)^T
    pub mqq: ModeMat,
    /// K_ij = int EI phi_i'' phi_j'' dx
    pub k: ModeMat,
    /// phi_i(L2), phi_i'(L2)
    pub phi_tip: ModeVec,
    /// phi_i'(L2).
    pub dphi_tip: ModeVec,
    /// Geometric stiffening from the spin of link 2:
    /// Kg_ij = int [rho (L2^2 - x^2)/2 + m_tip L2] phi_i' phi_j' dx.
    pub kg: ModeMat,
    /// Geometric stiffening from the motion of joint 2 (distance L1 from joint 1):
    /// Kc_ij = int [rho (L2 - x) + m_tip] phi_i' phi_j' dx.
    pub kc: ModeMat,
    /// Foreshortening: G_ij = int phi_i' phi_j' dx, the axial shortening of the bent link at its
    /// tip being -1/2 q^T G q to second order.
    pub g: ModeMat,
    /// Mqq^-1 over the active modes (zero elsewhere): Mqq is constant, so the equations of
    /// motion are solved through a 2 x 2 Schur complement (dynamics.rs).
    pub mqq_inv: ModeMat,
}

impl ModalIntegrals {
    /// Integrals of the first `p.n_modes` modes; entries of inactive modes are zero.
    pub fn compute(p: &ArmParams, modes: &ModeSet) -> Self {
        let quad = quadrature();
        let n = p.n_modes.min(MAX_MODES);
        let l = p.l2;
        let mut out = ModalIntegrals {
            a: p.j1 + (p.m_hub + p.rho * l + p.m_tip) * p.l1 * p.l1,
            i2: p.j_hub + p.rho * l.powi(3) / 3.0 + p.m_tip * l * l + p.j_tip,
            s2: p.rho * l * l / 2.0 + p.m_tip * l,
            int_rho_phi: ModeVec::zeros(),
            int_rho_x_phi: ModeVec::zeros(),
            c: ModeVec::zeros(),
            v: ModeVec::zeros(),
            mb: ModeMat::zeros(),
            mqq: ModeMat::zeros(),
            k: ModeMat::zeros(),
            phi_tip: ModeVec::zeros(),
            dphi_tip: ModeVec::zeros(),
            kg: ModeMat::zeros(),
            kc: ModeMat::zeros(),
            g: ModeMat::zeros(),
            mqq_inv: ModeMat::zeros(),
        };
        let m = &modes.modes;
        for i in 0..n {
            out.phi_tip[i] = m[i].phi(l);
            out.dphi_tip[i] = m[i].derivative(1, l);
            out.int_rho_phi[i] = quad.integrate(0.0, l, |x| p.rho * m[i].phi(x));
            out.int_rho_x_phi[i] = quad.integrate(0.0, l, |x| p.rho * x * m[i].phi(x));
            out.c[i] = out.int_rho_phi[i] + p.m_tip * out.phi_tip[i];
            out.v[i] =
                out.int_rho_x_phi[i] + p.m_tip * l * out.phi_tip[i] + p.j_tip * out.dphi_tip[i];
        }
        // Upper triangle, mirrored: the matrices are symmetric to the last bit.
        for i in 0..n {
            for j in i..n {
                out.mb[(i, j)] = quad.integrate(0.0, l, |x| p.rho * m[i].phi(x) * m[j].phi(x))
                    + p.m_tip * out.phi_tip[i] * out.phi_tip[j];
                out.mqq[(i, j)] = out.mb[(i, j)] + p.j_tip * out.dphi_tip[i] * out.dphi_tip[j];
                out.k[(i, j)] = quad.integrate(0.0, l, |x| {
                    p.ei * m[i].derivative(2, x) * m[j].derivative(2, x)
                });
                out.kg[(i, j)] = quad.integrate(0.0, l, |x| {
                    (p.rho * (l * l - x * x) / 2.0 + p.m_tip * l)
                        * m[i].derivative(1, x)
                        * m[j].derivative(1, x)
                });
                out.g[(i, j)] =
                    quad.integrate(0.0, l, |x| m[i].derivative(1, x) * m[j].derivative(1, x));
                out.kc[(i, j)] = quad.integrate(0.0, l, |x| {
                    (p.rho * (l - x) + p.m_tip) * m[i].derivative(1, x) * m[j].derivative(1, x)
                });
            }
        }
        for m in [
            &mut out.mb,
            &mut out.mqq,
            &mut out.k,
            &mut out.kg,
            &mut out.kc,
            &mut out.g,
        ] {
            for i in 0..n {
                for j in 0..i {
                    m[(i, j)] = m[(j, i)];
                }
            }
        }
        let active = DMatrix::from_fn(n, n, |i, j| out.mqq[(i, j)]);
        if let Some(inv) = active.cholesky().map(|c| c.inverse()) {
            for i in 0..n {
                for j in 0..n {
                    out.mqq_inv[(i, j)] = inv[(i, j)];
                }
            }
        } else {
            // Not positive definite (only for parameters at the edge of the representable
            // range): the model's finiteness check refuses it.
            out.mqq_inv[(0, 0)] = f64::NAN;
        }
        out
    }
}
