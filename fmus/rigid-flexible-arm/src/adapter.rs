//! The arm as an FMI model: maps the value references of modelDescription/RigidFlexibleArm.xml
//! onto `ArmParams`, `ArmModel` and `ArmRun`. The FMI mechanics (state machine, checks,
//! logging, FMU state) are in `fmi_slave`; this file only says what each variable means.
#![forbid(unsafe_code)]

use crate::description as md;
use flexarm::arm::dynamics::{ArmModel, ArmState};
use flexarm::arm::params::{ArmParams, MAX_MODES};
use flexarm::arm::simulator::{ArmRun, NX, StepLimits};
use flexarm::arm::validity::{ValidityEvent, ValidityLimit};
use fmi_slave::{ContinuousModel, FmuModel, Logger, ModelResult, StepOutcome, ValueError};
use md::vr::{boolean as b, integer as i, real as r};
use serde::{Deserialize, Serialize};

const CATEGORY_VALIDITY: &str = "logValidity";

/// Per-mode variables, mode k at index k - 1.
const Q_0: [u32; MAX_MODES] = [r::Q1_0, r::Q2_0, r::Q3_0, r::Q4_0, r::Q5_0, r::Q6_0];
const DQ_0: [u32; MAX_MODES] = [r::DQ1_0, r::DQ2_0, r::DQ3_0, r::DQ4_0, r::DQ5_0, r::DQ6_0];
const Q: [u32; MAX_MODES] = [r::Q1, r::Q2, r::Q3, r::Q4, r::Q5, r::Q6];
const DQ: [u32; MAX_MODES] = [r::DQ1, r::DQ2, r::DQ3, r::DQ4, r::DQ5, r::DQ6];
const F: [u32; MAX_MODES] = [r::F1, r::F2, r::F3, r::F4, r::F5, r::F6];

/// The Model Exchange state vector, in the order of `ArmRun::state_vector`: the XML's
/// ModelStructure/Derivatives must list the derivatives of these, in this order (checked at
/// compile time below).
const STATE_ORDER: [u32; NX] = [
    r::THETA1,
    r::THETA2,
    r::Q1,
    r::Q2,
    r::Q3,
    r::Q4,
    r::Q5,
    r::Q6,
    r::DTHETA1,
    r::DTHETA2,
    r::DQ1,
    r::DQ2,
    r::DQ3,
    r::DQ4,
    r::DQ5,
    r::DQ6,
    r::WORK_INPUT,
    r::ENERGY_DISSIPATED,
];

const _: () = {
    let states = md::CONTINUOUS_STATES;
    assert!(
        states.len() == NX,
        "the XML declares one state per entry of the state vector"
    );
    let mut k = 0;
    while k < NX {
        assert!(
            states[k].state == STATE_ORDER[k],
            "ModelStructure/Derivatives is in the order of ArmRun::state_vector"
        );
        k += 1;
    }
};

/// The index in the state vector of the derivative variable `vr`.
fn derivative_of(vr: u32) -> Option<usize> {
    md::CONTINUOUS_STATES
        .iter()
        .position(|s| s.derivative == vr)
}

/// The mode a per-mode value reference belongs to (0-based).
/// The name of Real parameter `vr` (the arm's parameters are set and read by name, through
/// `ArmParams`, the one setter both FMUs share). None for any other variable, found by the
/// generated table's match alone: the getter asks for every output it serves.
fn real_name(vr: u32) -> Option<&'static str> {
    md::DESCRIPTION
        .variable(fmi_slave::description::Fmi2Type::Real, vr)
        .filter(|v| v.causality == fmi_slave::description::Causality::Parameter)
        .map(|v| v.name)
}

fn mode_of(table: &[u32; MAX_MODES], vr: u32) -> Option<usize> {
    table.iter().position(|&v| v == vr)
}

/// The plant as an FMI model: the arm's parameters, its run and its outputs, served by value
/// reference.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ArmFmu {
    params: ArmParams,
    /// Output-redefinition parameter of y2 (tunable).
    alpha: f64,
    thickness: f64,
    gauge_x: [f64; 2],
    initial: ArmState,
    max_internal_step: f64,
    min_internal_step: f64,
    max_substeps: usize,
    deflection_limit: f64,
    validity_hold_time: f64,
    /// Whether a step that leaves the validity domain returns Warning (else OK, the message
    /// logged the same): `validity_returns_warning`.
    validity_returns_warning: bool,
    /// Inputs u and d, held over a communication step.
    u: [f64; 2],
    d: [f64; 2],
    /// Time-dependent part; None until the parameters are final enough to build it.
    run: Option<ArmRun>,
    /// Model Exchange: when the validity monitor last looked at the run (the start time, then
    /// each completed integrator step).
    observed_at: f64,
    /// Derived from `params`; rebuilt after deserialization (deterministic).
    #[serde(skip)]
    model: Option<ArmModel>,
}

impl ArmFmu {
    /// Builds the model and the run from the current parameters if they are not built yet.
    fn ensure_ready(&mut self) -> ModelResult<(&ArmModel, &ArmRun)> {
        if self.model.is_none() {
            self.run = None;
            self.model = Some(self.build_model()?);
        }
        let model = self.model.as_ref().expect("built above");
        if self.run.is_none() {
            let mut run = ArmRun::new(model, self.initial, self.deflection_limit);
            run.validity.hold_time = self.validity_hold_time;
            self.run = Some(run);
        }
        Ok((model, self.run.as_ref().expect("built above")))
    }

    fn build_model(&self) -> ModelResult<ArmModel> {
        let model = ArmModel::new(&self.params).map_err(|e| format!("parameter {e}"))?;
        for (k, &x) in self.gauge_x.iter().enumerate() {
            if !(0.0..=self.params.l2).contains(&x) {
                return Err(format!(
                    "parameter gauge{}_x = {x} m lies outside link 2 [0, L2 = {}]",
                    k + 1,
                    self.params.l2
                ));
            }
        }
        let n = self.params.n_modes;
        for k in n..MAX_MODES {
            let (q0, dq0) = (self.initial.pos[2 + k], self.initial.vel[2 + k]);
            if q0 != 0.0 || dq0 != 0.0 {
                return Err(format!(
                    "parameters q{m}_0 = {q0} and dq{m}_0 = {dq0} must be 0 when n_modes = {n} (mode {m} is not in the model)",
                    m = k + 1
                ));
            }
        }
        Ok(model)
    }

    /// A parameter's or an input's value: what needs no model (None for the outputs).
    fn setting(&self, vr: u32) -> Option<f64> {
        match vr {
            r::U1 => Some(self.u[0]),
            r::U2 => Some(self.u[1]),
            r::D1 => Some(self.d[0]),
            r::D2 => Some(self.d[1]),
            r::ALPHA => Some(self.alpha),
            r::THICKNESS => Some(self.thickness),
            r::GAUGE1_X => Some(self.gauge_x[0]),
            r::GAUGE2_X => Some(self.gauge_x[1]),
            r::THETA1_0 => Some(self.initial.pos[0]),
            r::THETA2_0 => Some(self.initial.pos[1]),
            r::DTHETA1_0 => Some(self.initial.vel[0]),
            r::DTHETA2_0 => Some(self.initial.vel[1]),
            r::MAX_INTERNAL_STEP => Some(self.max_internal_step),
            r::DEFLECTION_LIMIT => Some(self.deflection_limit),
            r::VALIDITY_HOLD_TIME => Some(self.validity_hold_time),
            r::MIN_INTERNAL_STEP => Some(self.min_internal_step),
            _ => real_name(vr)
                .and_then(|name| self.params.real(name))
                .or_else(|| mode_of(&Q_0, vr).map(|k| self.initial.pos[2 + k]))
                .or_else(|| mode_of(&DQ_0, vr).map(|k| self.initial.vel[2 + k])),
        }
    }

    /// The outputs of the current state, after `ensure_ready` succeeded.
    fn readout(&self) -> Readout<'_> {
        let (model, run) = (
            self.model.as_ref().expect("ensure_ready built the model"),
            self.run.as_ref().expect("ensure_ready built the run"),
        );
        Readout {
            model,
            run,
            alpha: self.alpha,
            thickness: self.thickness,
            gauge_x: self.gauge_x,
            q: run.state.q(),
            tau: self.tau(),
            tip: None,
            y: None,
            rate: None,
        }
    }

    /// The joint torques u + d.
    fn tau(&self) -> [f64; 2] {
        [self.u[0] + self.d[0], self.u[1] + self.d[1]]
    }

    /// The model and the run, after `ensure_ready` succeeded.
    fn ready(&mut self) -> ModelResult<(&ArmModel, &mut ArmRun)> {
        self.ensure_ready()?;
        Ok((
            self.model.as_ref().expect("ensured"),
            self.run.as_mut().expect("ensured"),
        ))
    }

    /// A parameter that the model depends on changed: rebuild lazily.
    fn invalidate(&mut self) {
        self.model = None;
        self.run = None;
    }

    /// A step's status: Warning when it entered an episode outside the validity domain and
    /// `validity_returns_warning` is set (the standard's status for a result of doubtful
    /// validity), else OK. The episode's message is logged either way.
    fn outcome(&self, events: &[ValidityEvent]) -> StepOutcome {
        if self.validity_returns_warning && events.iter().any(|e| e.entered) {
            StepOutcome::Warning
        } else {
            StepOutcome::Ok
        }
    }

    /// The start of an episode outside the validity domain (its end is not logged: the
    /// summary at fmi2Terminate says how long the run spent outside).
    fn log_entry(log: &Logger, e: &ValidityEvent, omega_soft: f64, bound: f64, hold: f64) {
        let text = match e.limit {
            ValidityLimit::Softening => format!(
                "t = {:.6} s: |dtheta1 + dtheta2| reached {:.3} x omega_soft = {omega_soft:.4} rad/s; beyond it the model (no geometric stiffening) predicts a spurious centrifugal-softening instability (further crossings within {hold} s are not reported again)",
                e.time, e.ratio
            ),
            ValidityLimit::Deflection => format!(
                "t = {:.6} s: |w_tip| reached {:.3} x the small-deflection bound {bound:.4} m; results beyond it are outside the model's assumptions (further crossings within {hold} s are not reported again)",
                e.time, e.ratio
            ),
        };
        log.warning(CATEGORY_VALIDITY, &text);
    }
}

/// The Real outputs of one state, each computed from the same modal coordinates; the tip
/// position and the redefined outputs, each shared by two outputs, computed once per request.
struct Readout<'a> {
    model: &'a ArmModel,
    run: &'a ArmRun,
    alpha: f64,
    thickness: f64,
    gauge_x: [f64; 2],
    q: flexarm::arm::integrals::ModeVec,
    tau: [f64; 2],
    tip: Option<[f64; 2]>,
    y: Option<[f64; 2]>,
    rate: Option<[f64; NX]>,
}

impl Readout<'_> {
    /// The output `vr`, None for a variable that is not one.
    fn output(&mut self, vr: u32) -> Option<f64> {
        let (model, run) = (self.model, self.run);
        let s = &run.state;
        Some(match vr {
            r::THETA1 => s.pos[0],
            r::THETA2 => s.pos[1],
            r::DTHETA1 => s.vel[0],
            r::DTHETA2 => s.vel[1],
            r::W_TIP => model.tip_deflection(&self.q),
            r::X_TIP => self.tip()[0],
            r::Y_TIP => self.tip()[1],
            r::Y1 => self.y()[0],
            r::Y2 => self.y()[1],
            r::ENERGY => model.energy(s),
            // strain = (thickness/2) w''(x_g) (docs/model.md, "Sensors and the state estimator")
            r::STRAIN1 => 0.5 * self.thickness * model.curvature(self.gauge_x[0], &self.q),
            r::STRAIN2 => 0.5 * self.thickness * model.curvature(self.gauge_x[1], &self.q),
            r::WORK_INPUT => run.ledger.work_input,
            r::ENERGY_DISSIPATED => run.ledger.dissipated,
            r::OMEGA_RATIO => run.validity.omega_ratio,
            r::DEFLECTION_RATIO => run.validity.deflection_ratio,
            // no softening at any rate (stiffening on): the largest finite double, since an
            // FMI output must be finite
            r::OMEGA_SOFT => run.validity.omega_soft.min(f64::MAX),
            r::ALPHA_STAR => model.alpha_star(),
            _ => {
                if let Some(k) = mode_of(&Q, vr) {
                    s.pos[2 + k]
                } else if let Some(k) = mode_of(&DQ, vr) {
                    s.vel[2 + k]
                } else if let Some(k) = mode_of(&F, vr) {
                    model.mode_frequencies()[k] / (2.0 * std::f64::consts::PI)
                } else if let Some(k) = derivative_of(vr) {
                    self.rate()[k]
                } else {
                    return None;
                }
            }
        })
    }

    fn tip(&mut self) -> [f64; 2] {
        let (model, pos) = (self.model, &self.run.state.pos);
        *self.tip.get_or_insert_with(|| model.tip_position(pos))
    }

    /// The state vector's time derivative, computed once per request.
    fn rate(&mut self) -> [f64; NX] {
        let (model, run, tau) = (self.model, self.run, self.tau);
        *self.rate.get_or_insert_with(|| run.state_rate(model, tau))
    }

    fn y(&mut self) -> [f64; 2] {
        let (model, pos, alpha) = (self.model, &self.run.state.pos, self.alpha);
        *self
            .y
            .get_or_insert_with(|| model.redefined_output(pos, alpha))
    }
}

fn positive(name: &str, x: f64) -> ModelResult<f64> {
    if x > 0.0 {
        Ok(x)
    } else {
        Err(format!(
            "{name} must be > 0 (not physical otherwise), got {x}"
        ))
    }
}

impl FmuModel for ArmFmu {
    const DESCRIPTION: fmi_slave::ModelDescription = md::DESCRIPTION;

    fn new() -> Self {
        ArmFmu {
            params: ArmParams::set_a(),
            alpha: 0.0,
            thickness: 0.0,
            gauge_x: [0.0; 2],
            initial: ArmState::at_rest(),
            max_internal_step: flexarm::arm::simulator::DEFAULT_MAX_INTERNAL_STEP,
            min_internal_step: 1e-7,
            max_substeps: 100_000,
            validity_returns_warning: true,
            deflection_limit: 0.1,
            validity_hold_time: 0.5,
            u: [0.0; 2],
            d: [0.0; 2],
            run: None,
            observed_at: 0.0,
            model: None,
        }
    }

    fn set_real(&mut self, vr: u32, x: f64) -> ModelResult<()> {
        let p = &mut self.params;
        match vr {
            r::U1 => self.u[0] = x,
            r::U2 => self.u[1] = x,
            r::D1 => self.d[0] = x,
            r::D2 => self.d[1] = x,
            r::ALPHA => self.alpha = x,
            _ => {
                if let Some(set) = real_name(vr).and_then(|name| p.set_real(name, x)) {
                    set?;
                    self.invalidate();
                    return Ok(());
                }
                match vr {
                    r::THICKNESS => self.thickness = x,
                    r::GAUGE1_X => self.gauge_x[0] = x,
                    r::GAUGE2_X => self.gauge_x[1] = x,
                    r::THETA1_0 => self.initial.pos[0] = x,
                    r::THETA2_0 => self.initial.pos[1] = x,
                    r::DTHETA1_0 => self.initial.vel[0] = x,
                    r::DTHETA2_0 => self.initial.vel[1] = x,
                    r::MAX_INTERNAL_STEP => {
                        self.max_internal_step = positive("max_internal_step", x)?
                    }
                    r::DEFLECTION_LIMIT => self.deflection_limit = positive("deflection_limit", x)?,
                    r::VALIDITY_HOLD_TIME => self.validity_hold_time = x,
                    r::MIN_INTERNAL_STEP => self.min_internal_step = x,
                    _ => {
                        if let Some(k) = mode_of(&Q_0, vr) {
                            self.initial.pos[2 + k] = x;
                        } else if let Some(k) = mode_of(&DQ_0, vr) {
                            self.initial.vel[2 + k] = x;
                        } else {
                            return Err(format!("value reference {vr} is not settable"));
                        }
                    }
                }
                self.invalidate();
            }
        }
        Ok(())
    }

    fn get_real(&mut self, vr: u32) -> ModelResult<f64> {
        if let Some(v) = self.setting(vr) {
            return Ok(v);
        }
        self.ensure_ready()?;
        self.readout()
            .output(vr)
            .ok_or_else(|| format!("value reference {vr} has no getter"))
    }

    fn get_reals(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), ValueError> {
        // The settings before the first output need no model; from there on, one readout of
        // the state serves every output (a setting among them is served as such).
        let mut first = vrs.len();
        for (index, (&vr, slot)) in vrs.iter().zip(out.iter_mut()).enumerate() {
            match self.setting(vr) {
                Some(v) => *slot = v,
                None => {
                    first = index;
                    break;
                }
            }
        }
        if first == vrs.len() {
            return Ok(());
        }
        self.ensure_ready()
            .map_err(|message| ValueError::at(first, message))?;
        let mut readout = self.readout();
        for (index, (&vr, slot)) in vrs.iter().zip(out).enumerate().skip(first) {
            *slot = readout
                .output(vr)
                .or_else(|| self.setting(vr))
                .ok_or_else(|| {
                    ValueError::at(index, format!("value reference {vr} has no getter"))
                })?;
        }
        Ok(())
    }

    fn set_boolean(&mut self, vr: u32, x: bool) -> ModelResult<()> {
        match vr {
            b::GEOMETRIC_STIFFENING => {
                self.params.geometric_stiffening = x;
                self.invalidate();
                Ok(())
            }
            b::VALIDITY_RETURNS_WARNING => {
                self.validity_returns_warning = x;
                Ok(())
            }
            _ => Err(format!("value reference {vr} is not settable")),
        }
    }

    fn set_integer(&mut self, vr: u32, x: i32) -> ModelResult<()> {
        match vr {
            i::N_MODES => {
                self.params.n_modes =
                    usize::try_from(x).map_err(|_| format!("n_modes must be 1 to 6, got {x}"))?;
                self.invalidate();
                Ok(())
            }
            // the XML bounds it to 1..=10^7
            i::MAX_SUBSTEPS => {
                self.max_substeps = usize::try_from(x).unwrap_or(1);
                Ok(())
            }
            _ => Err(format!("value reference {vr} is not settable")),
        }
    }

    fn get_integer(&mut self, vr: u32) -> ModelResult<i32> {
        match vr {
            i::N_MODES => Ok(self.params.n_modes as i32),
            i::MAX_SUBSTEPS => Ok(self.max_substeps as i32),
            _ => Err(format!("value reference {vr} has no getter")),
        }
    }

    fn get_boolean(&mut self, vr: u32) -> ModelResult<bool> {
        match vr {
            b::GEOMETRIC_STIFFENING => return Ok(self.params.geometric_stiffening),
            b::VALIDITY_RETURNS_WARNING => return Ok(self.validity_returns_warning),
            _ => {}
        }
        let (_, run) = self.ensure_ready()?;
        let v = &run.validity;
        match vr {
            b::VALIDITY_WARNING => Ok(v.any_exceeded()),
            b::SOFTENING_EXCEEDED => Ok(v.softening_exceeded),
            b::DEFLECTION_EXCEEDED => Ok(v.deflection_exceeded),
            _ => Err(format!("value reference {vr} has no getter")),
        }
    }

    fn enter_initialization(&mut self, start_time: f64, _log: &Logger) -> ModelResult<()> {
        self.observed_at = start_time;
        self.ensure_ready().map(|_| ())
    }

    fn exit_initialization(&mut self, log: &Logger) -> ModelResult<()> {
        let (_, run) = self.ensure_ready()?;
        let v = &run.validity;
        if v.omega_ratio >= 1.0 || v.deflection_ratio >= 1.0 {
            log.warning(
                CATEGORY_VALIDITY,
                &format!(
                    "the initial state is outside the validity domain (omega ratio {:.3}, deflection ratio {:.3})",
                    v.omega_ratio, v.deflection_ratio
                ),
            );
        }
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64, log: &Logger) -> ModelResult<StepOutcome> {
        let tau = self.tau();
        let limits = StepLimits {
            max_internal_step: self.max_internal_step,
            min_internal_step: self.min_internal_step,
            max_substeps: self.max_substeps,
        };
        self.ensure_ready()?;
        let model = self.model.as_ref().expect("ensured");
        let run = self.run.as_mut().expect("ensured");
        let events = run
            .step_within(model, tau, h, &limits, t)
            .map_err(|e| e.to_string())?;
        let v = &run.validity;
        for e in events.iter().filter(|e| e.entered) {
            Self::log_entry(log, e, v.omega_soft, v.deflection_bound, v.hold_time);
        }
        Ok(self.outcome(&events))
    }

    fn terminate(&mut self, log: &Logger) -> ModelResult<()> {
        let Some(run) = &self.run else { return Ok(()) };
        let v = &run.validity;
        for (stats, what) in v.stats.iter().zip([
            format!("omega_soft = {:.4} rad/s", v.omega_soft),
            format!("the small-deflection bound {:.4} m", v.deflection_bound),
        ]) {
            if stats.episodes > 0 {
                log.info(
                    CATEGORY_VALIDITY,
                    &format!(
                        "validity summary: {what} exceeded in {} episode(s), {:.3} s outside in total, peak ratio {:.3}",
                        stats.episodes, stats.time_outside, stats.peak_ratio
                    ),
                );
            }
        }
        Ok(())
    }

    fn restored(&mut self) -> ModelResult<()> {
        // Before initialisation there is no run to keep: the model is built lazily (and a
        // pending parameter that initialisation would refuse is refused there, as without a
        // restore). After it, the parameters were accepted, so the rebuild succeeds.
        self.model = match self.run {
            None => None,
            Some(_) => Some(self.build_model()?),
        };
        Ok(())
    }
}

/// FMI 2.0 Model Exchange: the importer integrates `ArmRun::state_vector` (18 states: the
/// joint angles and the six modal coordinates, their rates, the work input and the dissipated
/// energy; the modes beyond n_modes held at 0) with the right-hand side the Co-Simulation
/// integrator uses, and the validity monitor looks at each completed integrator step.
impl ContinuousModel for ArmFmu {
    fn continuous_states(&mut self, x: &mut [f64]) -> ModelResult<()> {
        let (_, run) = self.ready()?;
        x.copy_from_slice(&run.state_vector());
        Ok(())
    }

    fn set_continuous_states(&mut self, x: &[f64]) -> ModelResult<()> {
        let x: &[f64; NX] = x
            .try_into()
            .map_err(|_| format!("{} states given, the arm has {NX}", x.len()))?;
        let (model, run) = self.ready()?;
        run.set_state_vector(model, x);
        Ok(())
    }

    fn derivatives(&mut self, dx: &mut [f64]) -> ModelResult<()> {
        let tau = self.tau();
        let (model, run) = self.ready()?;
        dx.copy_from_slice(&run.state_rate(model, tau));
        Ok(())
    }

    fn completed_integrator_step(&mut self, t: f64, log: &Logger) -> ModelResult<StepOutcome> {
        let dt = (t - self.observed_at).max(0.0);
        let (model, run) = self.ready()?;
        let events = run.observe(model, dt, t);
        let v = &run.validity;
        for e in events.iter().filter(|e| e.entered) {
            Self::log_entry(log, e, v.omega_soft, v.deflection_bound, v.hold_time);
        }
        self.observed_at = t;
        Ok(self.outcome(&events))
    }
}
