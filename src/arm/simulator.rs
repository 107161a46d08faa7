//! Time integration of the arm over one communication step, with the energy bookkeeping and
//! the validity monitor. Used by the FMU (fmus/rigid-flexible-arm) and by in-process loops alike.
//!
//! Integrator: Butcher's explicit 7-stage Runge-Kutta method of order 6 (`rk6_step`), fixed
//! step, with the inputs held over the step (zero-order hold). A communication step `dt` is
//! split into `ceil(dt / h - 1e-9)` equal sub-steps with h = min(max_internal_step,
//! STABILITY_FACTOR / omega_max), so the master never has to take small steps and a mode added
//! by the user cannot push the method out of its accurate range. With the default h = 1 ms on
//! set A (two sub-steps per 2 ms step, omega_2 h = 0.1) one step is within 2.4e-11 of the
//! converged one; tests/arm_integration.rs measures that against a 64x finer run, and the
//! sixth-order fall of the state error and of the energy drift. (Until this integrator, the
//! plant took 8 RK4 sub-steps of 0.25 ms: 32 right-hand sides per step against 14 now, for
//! 1.1e-10 against 2.4e-11.)

use super::dynamics::{ArmModel, ArmState, GVec};
use super::validity::{ValidityEvent, ValidityMonitor};
use nalgebra::SVector;
use serde::{Deserialize, Serialize};

/// omega_max * h never exceeds this. The RK6's stability interval on the imaginary axis is far
/// wider; 0.2 bounds its phase error per sub-step near (omega h)^7 / 7! ~ 2.5e-9 relative,
/// what RK4 had at its former bound 0.05: with 6 modes (omega_6 = 1809 rad/s on set A, 19
/// sub-steps) one 2 ms step is within 7.5e-9 of the converged one and the energy balance holds
/// to 5e-10 of H (tests/arm_integration.rs). For n_modes <= 2 on set A the default sub-step
/// rules.
pub const STABILITY_FACTOR: f64 = 0.2;

/// The default largest sub-step: two RK6 sub-steps per 2 ms communication step (one would
/// leave the paper's 2-mode model 1.6e-9 from the converged step, above the 5e-10 contract;
/// two leave it 2.4e-11).
pub const DEFAULT_MAX_INTERNAL_STEP: f64 = 1e-3;

/// Relative slack in the sub-step count: `dt / h` within this of an integer needs no extra
/// sub-step.
pub const SUBSTEP_TOLERANCE: f64 = 1e-9;

/// Length of the integrated state: Q (DOF), Qdot (DOF), work input, dissipated energy.
pub const NX: usize = 2 * super::dynamics::DOF + 2;
type X = SVector<f64, NX>;

/// One step of Butcher's explicit Runge-Kutta method of order 6 with 7 stages (J. C. Butcher,
/// 1964; the tableau as printed in Hairer, Norsett and Wanner, Solving Ordinary Differential
/// Equations I, 2nd ed., section II.5), the fewest stages any explicit order-6 method has.
/// Nodes c = 0, 1/3, 2/3, 1/3, 5/6, 1/6, 1; weights b = 13/200, 0, 11/40, 11/40, 4/25, 4/25,
/// 13/200. tests/arm_integration.rs measures its order (6) on the arm.
pub fn rk6_step<const N: usize>(
    x: &SVector<f64, N>,
    h: f64,
    f: impl Fn(&SVector<f64, N>) -> SVector<f64, N>,
) -> SVector<f64, N> {
    let k1 = f(x);
    let k2 = f(&(x + k1 * (h / 3.0)));
    let k3 = f(&(x + k2 * (h * 2.0 / 3.0)));
    let k4 = f(&(x + (k1 * (1.0 / 12.0) + k2 * (1.0 / 3.0) - k3 * (1.0 / 12.0)) * h));
    let k5 = f(&(x
        + (k1 * (25.0 / 48.0) - k2 * (55.0 / 24.0) + k3 * (35.0 / 48.0) + k4 * (15.0 / 8.0)) * h));
    let k6 = f(&(x
        + (k1 * (3.0 / 20.0) - k2 * (11.0 / 24.0) - k3 * (1.0 / 8.0)
            + k4 * (1.0 / 2.0)
            + k5 * (1.0 / 10.0))
            * h));
    let k7 = f(&(x
        + (k1 * (-261.0 / 260.0) + k2 * (33.0 / 13.0) + k3 * (43.0 / 156.0)
            - k4 * (118.0 / 39.0)
            + k5 * (32.0 / 195.0)
            + k6 * (80.0 / 39.0))
            * h));
    x + ((k1 + k7) * (13.0 / 200.0) + (k3 + k4) * (11.0 / 40.0) + (k5 + k6) * (4.0 / 25.0)) * h
}

/// The integrated quantities besides the mechanical state.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct EnergyLedger {
    /// int th_dot^T (u + d) dt since the start.
    pub work_input: f64,
    /// int (th_dot^T E1 th_dot + q_dot^T E2 q_dot) dt since the start.
    pub dissipated: f64,
}

/// Mechanical state plus ledger and validity bookkeeping: everything that evolves in time.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ArmRun {
    /// The mechanical state.
    pub state: ArmState,
    /// The energy bookkeeping (work in, energy dissipated).
    pub ledger: EnergyLedger,
    /// The validity-domain monitor.
    pub validity: ValidityMonitor,
}

/// What bounds the work of one communication step (docs/limits.md).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct StepLimits {
    /// Largest RK6 sub-step (s).
    pub max_internal_step: f64,
    /// Smallest sub-step accepted: a bound STABILITY_FACTOR / omega_max below it is an error.
    pub min_internal_step: f64,
    /// Most sub-steps in one communication step.
    pub max_substeps: usize,
}

impl StepLimits {
    /// The FMU's defaults: 1 ms, 1e-7 s, 100 000 sub-steps.
    pub const DEFAULT: StepLimits = StepLimits {
        max_internal_step: DEFAULT_MAX_INTERNAL_STEP,
        min_internal_step: 1e-7,
        max_substeps: 100_000,
    };

    /// The defaults with another largest sub-step.
    pub fn with_max_internal_step(max_internal_step: f64) -> Self {
        StepLimits {
            max_internal_step,
            ..Self::DEFAULT
        }
    }
}

/// Why a step could not be completed.
#[derive(Clone, Debug, PartialEq)]
pub enum StepError {
    /// The state stopped being finite.
    NonFiniteState {
        /// Near when (s).
        time: f64,
    },
    /// The step asked for cannot be taken (a non-finite or non-positive size, a non-finite input).
    BadStep(String),
    /// The step would need more sub-steps than `max_substeps`, or a sub-step below
    /// `min_internal_step`.
    TooMuchWork(String),
}

impl std::fmt::Display for StepError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            StepError::NonFiniteState { time } => {
                write!(f, "the arm state became non-finite near t = {time} s")
            }
            StepError::BadStep(m) | StepError::TooMuchWork(m) => f.write_str(m),
        }
    }
}

impl ArmRun {
    /// A run from `state`, its monitor bounding the tip deflection at `deflection_limit` times L2.
    pub fn new(model: &ArmModel, state: ArmState, deflection_limit: f64) -> Self {
        let validity = ValidityMonitor::new(model, deflection_limit);
        let mut run = ArmRun {
            state,
            ledger: EnergyLedger::default(),
            validity,
        };
        let _ = run.validity.observe(model, &run.state, 0.0);
        run
    }

    /// Number of sub-steps for a communication step of length `dt`.
    pub fn substeps(model: &ArmModel, dt: f64, max_internal_step: f64) -> usize {
        Self::substeps_within(
            model,
            dt,
            &StepLimits::with_max_internal_step(max_internal_step),
        )
        .unwrap_or(usize::MAX)
    }

    /// Number of sub-steps for a step of `dt`, or why the limits forbid it. Computed in f64
    /// and compared before any conversion, so an absurd `dt` cannot overflow.
    // `!(x <= bound)` on purpose: a NaN must fail the check.
    #[allow(clippy::neg_cmp_op_on_partial_ord)]
    pub fn substeps_within(
        model: &ArmModel,
        dt: f64,
        limits: &StepLimits,
    ) -> Result<usize, StepError> {
        let stability = STABILITY_FACTOR / model.highest_mode_frequency().max(1e-12);
        let h = limits.max_internal_step.min(stability);
        if !(h >= limits.min_internal_step) {
            return Err(StepError::TooMuchWork(format!(
                "the sub-step the model needs ({h:e} s, {STABILITY_FACTOR} / omega_max with omega_max = {:e} rad/s) is below min_internal_step = {:e} s",
                model.highest_mode_frequency(),
                limits.min_internal_step
            )));
        }
        // The tolerance keeps floating-point noise in dt (0.002 * (1 + 1e-15) from an
        // importer's time arithmetic) from adding a sub-step.
        let n = (dt / h - SUBSTEP_TOLERANCE).ceil().max(1.0);
        if !(n <= limits.max_substeps as f64) {
            return Err(StepError::TooMuchWork(format!(
                "a step of {dt:e} s needs {n:e} sub-steps of {h:e} s, more than max_substeps = {}",
                limits.max_substeps
            )));
        }
        Ok(n as usize)
    }

    /// Advance by `dt` with joint torques `tau` (= u + d) held constant. Returns the validity
    /// events that happened inside the step (entering or leaving the validity domain).
    pub fn step(
        &mut self,
        model: &ArmModel,
        tau: [f64; 2],
        dt: f64,
        max_internal_step: f64,
        t0: f64,
    ) -> Result<Vec<ValidityEvent>, StepError> {
        let limits = StepLimits::with_max_internal_step(max_internal_step);
        self.step_within(model, tau, dt, &limits, t0)
    }

    /// `step` with explicit work limits.
    pub fn step_within(
        &mut self,
        model: &ArmModel,
        tau: [f64; 2],
        dt: f64,
        limits: &StepLimits,
        t0: f64,
    ) -> Result<Vec<ValidityEvent>, StepError> {
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(StepError::BadStep(format!(
                "step size must be finite and > 0, got {dt}"
            )));
        }
        let n = Self::substeps_within(model, dt, limits)?;
        let h = dt / n as f64;
        let mut x = pack(&self.state, &self.ledger);
        let mut events = Vec::new();
        for k in 0..n {
            x = rk6_step(&x, h, |x| derivative(model, x, tau));
            let (state, _) = unpack(&x);
            if !x.iter().all(|v| v.is_finite()) {
                return Err(StepError::NonFiniteState {
                    time: t0 + (k + 1) as f64 * h,
                });
            }
            events.extend(self.validity.observe(model, &state, h).map(|mut e| {
                e.time = t0 + (k + 1) as f64 * h;
                e
            }));
        }
        let (state, ledger) = unpack(&x);
        self.state = state;
        self.ledger = ledger;
        Ok(events)
    }
}

/// The integrated quantities of a run as one vector, what an importer's solver integrates
/// through FMI Model Exchange; the order of [`ArmRun::state_vector`].
impl ArmRun {
    /// The integrated state as one vector: Q = (theta1, theta2, q1..q6), Qdot in the same
    /// order, the work input and the dissipated energy. The modes beyond n_modes are 0.
    pub fn state_vector(&self) -> [f64; NX] {
        pack(&self.state, &self.ledger).into()
    }

    /// Takes `x` (the order of [`state_vector`](Self::state_vector)) as the integrated state.
    /// The modes beyond the model's n_modes are not in the model: their entries are held at 0,
    /// whatever `x` says.
    pub fn set_state_vector(&mut self, model: &ArmModel, x: &[f64; NX]) {
        let (mut state, ledger) = unpack(&X::from(*x));
        for k in model.n_modes()..super::params::MAX_MODES {
            state.pos[2 + k] = 0.0;
            state.vel[2 + k] = 0.0;
        }
        self.state = state;
        self.ledger = ledger;
    }

    /// The time derivative of [`state_vector`](Self::state_vector) with joint torques `tau`
    /// (= u + d): the right-hand side the RK6 sub-steps of [`step`](Self::step) integrate.
    pub fn state_rate(&self, model: &ArmModel, tau: [f64; 2]) -> [f64; NX] {
        derivative(model, &pack(&self.state, &self.ledger), tau).into()
    }

    /// The validity monitor at the current state, reached `dt` seconds after its last
    /// observation, at time `t`: the events of [`step`](Self::step)'s per-sub-step watch, for an
    /// integrator outside (Model Exchange's completed integrator steps).
    pub fn observe(&mut self, model: &ArmModel, dt: f64, t: f64) -> Vec<ValidityEvent> {
        self.validity
            .observe(model, &self.state, dt)
            .map(|mut e| {
                e.time = t;
                e
            })
            .collect()
    }
}

/// The state vector of a run: Q, Qdot, work input, dissipated energy (the layout both the
/// assumed-modes and the exact arm integrate).
pub(crate) fn pack(s: &ArmState, l: &EnergyLedger) -> X {
    let mut x = X::zeros();
    x.fixed_rows_mut::<{ super::dynamics::DOF }>(0)
        .copy_from(&s.pos);
    x.fixed_rows_mut::<{ super::dynamics::DOF }>(super::dynamics::DOF)
        .copy_from(&s.vel);
    x[NX - 2] = l.work_input;
    x[NX - 1] = l.dissipated;
    x
}

/// The inverse of [`pack`].
pub(crate) fn unpack(x: &X) -> (ArmState, EnergyLedger) {
    let d = super::dynamics::DOF;
    let pos: GVec = x.fixed_rows::<{ super::dynamics::DOF }>(0).into_owned();
    let vel: GVec = x.fixed_rows::<{ super::dynamics::DOF }>(d).into_owned();
    (
        ArmState { pos, vel },
        EnergyLedger {
            work_input: x[NX - 2],
            dissipated: x[NX - 1],
        },
    )
}

/// What the integrator needs of an arm model: the accelerations and the ledger's two powers.
pub(crate) trait ArmDynamics {
    /// Qddot for joint torques tau.
    fn acceleration(&self, state: &ArmState, tau: [f64; 2]) -> GVec;
    /// th_dot^T tau.
    fn input_power(&self, state: &ArmState, tau: [f64; 2]) -> f64;
    /// The power the damping dissipates.
    fn dissipation_power(&self, state: &ArmState) -> f64;
}

impl ArmDynamics for ArmModel {
    fn acceleration(&self, state: &ArmState, tau: [f64; 2]) -> GVec {
        ArmModel::acceleration(self, state, tau)
    }
    fn input_power(&self, state: &ArmState, tau: [f64; 2]) -> f64 {
        ArmModel::input_power(self, state, tau)
    }
    fn dissipation_power(&self, state: &ArmState) -> f64 {
        ArmModel::dissipation_power(self, state)
    }
}

/// The time derivative of a packed state vector.
pub(crate) fn derivative(model: &impl ArmDynamics, x: &X, tau: [f64; 2]) -> X {
    let (state, _) = unpack(x);
    let acc = model.acceleration(&state, tau);
    let mut dx = X::zeros();
    let d = super::dynamics::DOF;
    dx.fixed_rows_mut::<{ super::dynamics::DOF }>(0)
        .copy_from(&state.vel);
    dx.fixed_rows_mut::<{ super::dynamics::DOF }>(d)
        .copy_from(&acc);
    dx[NX - 2] = model.input_power(&state, tau);
    dx[NX - 1] = model.dissipation_power(&state);
    dx
}
