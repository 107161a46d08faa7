//! Time integration of the exact arm over one communication step, with the energy ledger: the
//! assumed-modes plant's integrator (Butcher's RK6, inputs held over the step, the same sub-step
//! rule and work limits, `simulator.rs`) on the exact right-hand side.

use super::model::ExactModel;
use crate::arm::dynamics::{ArmState, GVec};
use crate::arm::simulator::{
    ArmDynamics, EnergyLedger, NX, StepError, StepLimits, derivative, pack, rk6_step, unpack,
};
use nalgebra::SVector;
use serde::{Deserialize, Serialize};

type X = SVector<f64, NX>;

/// The largest |psi| (rad) a step may reach: beyond a half turn against the clamp link 2 would
/// fold back through itself, which the elastica (no contact) does not represent. A sub-step that
/// ends past it fails naming the time.
pub const MAX_ANGLE: f64 = std::f64::consts::PI;

/// The exact arm's state and ledger: Q = (th1, th2, a_1..a_6) (a beyond n_modes stays 0).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ExactRun {
    /// Positions and rates.
    pub state: ArmState,
    /// Work in and energy dissipated since the start.
    pub ledger: EnergyLedger,
}

impl ArmDynamics for ExactModel {
    fn acceleration(&self, state: &ArmState, tau: [f64; 2]) -> GVec {
        ExactModel::acceleration(self, state, tau)
    }
    fn input_power(&self, state: &ArmState, tau: [f64; 2]) -> f64 {
        ExactModel::input_power(self, state, tau)
    }
    fn dissipation_power(&self, state: &ArmState) -> f64 {
        ExactModel::dissipation_power(self, state)
    }
}

impl ExactRun {
    /// A run from `state`.
    pub fn new(state: ArmState) -> Self {
        ExactRun {
            state,
            ledger: EnergyLedger::default(),
        }
    }

    /// Sub-steps for a step of `dt` under `limits` (the assumed-modes rule on the
    /// linearisation's highest frequency), or why the limits forbid it.
    pub fn substeps(model: &ExactModel, dt: f64, limits: &StepLimits) -> Result<usize, StepError> {
        crate::arm::simulator::ArmRun::substeps_within(&model.linear, dt, limits)
    }

    /// Advance by `dt` with joint torques `tau` (= u + d) held; `t0` the step's start, for the
    /// error messages. On an error the run keeps the state it had before the step.
    pub fn step(
        &mut self,
        model: &ExactModel,
        tau: [f64; 2],
        dt: f64,
        limits: &StepLimits,
        t0: f64,
    ) -> Result<(), StepError> {
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(StepError::BadStep(format!(
                "step size must be finite and > 0, got {dt}"
            )));
        }
        let n = Self::substeps(model, dt, limits)?;
        let h = dt / n as f64;
        let mut x = pack(&self.state, &self.ledger);
        for k in 0..n {
            x = rk6_step(&x, h, |x| derivative(model, x, tau));
            let time = t0 + (k + 1) as f64 * h;
            if !x.iter().all(|v| v.is_finite()) {
                return Err(StepError::NonFiniteState { time });
            }
            let (state, _) = unpack(&x);
            let turn = model.largest_angle(&state.pos);
            if turn > MAX_ANGLE {
                return Err(StepError::BadStep(format!(
                    "near t = {time} s link 2 turned {turn:.3} rad against its clamp, past the half turn (pi) the elastica represents (it would fold through itself)"
                )));
            }
        }
        let (state, ledger) = unpack(&x);
        self.state = state;
        self.ledger = ledger;
        Ok(())
    }

    /// The integrated state as one vector: Q, Qdot, work input, dissipated energy.
    pub fn state_vector(&self) -> [f64; NX] {
        pack(&self.state, &self.ledger).into()
    }

    /// Takes `x` (the order of [`state_vector`](Self::state_vector)) as the integrated state;
    /// the coefficients beyond `n_modes` are held at 0, whatever `x` says.
    pub fn set_state_vector(&mut self, n_modes: usize, x: &[f64; NX]) {
        let (mut state, ledger) = unpack(&X::from(*x));
        for k in n_modes..crate::arm::params::MAX_MODES {
            state.pos[2 + k] = 0.0;
            state.vel[2 + k] = 0.0;
        }
        self.state = state;
        self.ledger = ledger;
    }

    /// The time derivative of [`state_vector`](Self::state_vector).
    pub fn state_rate(&self, model: &ExactModel, tau: [f64; 2]) -> [f64; NX] {
        derivative(model, &pack(&self.state, &self.ledger), tau).into()
    }
}
