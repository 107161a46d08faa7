//! The exact arm as an FMI model: maps the value references of modelDescription/ExactArm.xml (the
//! plant's interface) onto `ArmParams`, `ExactModel` and `ExactRun`. The FMI mechanics are in
//! `fmi_slave`; this file only says what each variable means (docs/exact-model.md, "The FMU").
#![forbid(unsafe_code)]

use crate::description as md;
use flexarm::arm::dynamics::ArmState;
use flexarm::arm::exact::{DEFAULT_NODES, ExactModel, ExactRun, Shape, StructuralDamping};
use flexarm::arm::params::{ArmParams, MAX_MODES};
use flexarm::arm::simulator::NX;
use flexarm::arm::simulator::StepLimits;
use flexarm::arm::validity::ValidityMonitor;
use fmi_slave::{ContinuousModel, FmuModel, Logger, ModelResult, StepOutcome, ValueError};
use md::vr::{boolean as b, integer as i, real as r};
use serde::{Deserialize, Serialize};

const CATEGORY_VALIDITY: &str = "logValidity";

/// The resolution the FMU starts with (the XML's start value of n_modes).
pub const DEFAULT_SHAPE_FUNCTIONS: usize = 3;

/// Per-mode variables, mode k at index k - 1.
const Q_0: [u32; MAX_MODES] = [r::Q1_0, r::Q2_0, r::Q3_0, r::Q4_0, r::Q5_0, r::Q6_0];
const DQ_0: [u32; MAX_MODES] = [r::DQ1_0, r::DQ2_0, r::DQ3_0, r::DQ4_0, r::DQ5_0, r::DQ6_0];
const Q: [u32; MAX_MODES] = [r::Q1, r::Q2, r::Q3, r::Q4, r::Q5, r::Q6];
const DQ: [u32; MAX_MODES] = [r::DQ1, r::DQ2, r::DQ3, r::DQ4, r::DQ5, r::DQ6];
const F: [u32; MAX_MODES] = [r::F1, r::F2, r::F3, r::F4, r::F5, r::F6];
const A: [u32; MAX_MODES] = [r::A1, r::A2, r::A3, r::A4, r::A5, r::A6];
const DA: [u32; MAX_MODES] = [r::DA1, r::DA2, r::DA3, r::DA4, r::DA5, r::DA6];

/// The Model Exchange state vector, in the order of `ExactRun::state_vector`: the XML's
/// ModelStructure/Derivatives lists the derivatives of these, in this order (checked at compile
/// time below).
const STATE_ORDER: [u32; NX] = [
    r::THETA1,
    r::THETA2,
    r::A1,
    r::A2,
    r::A3,
    r::A4,
    r::A5,
    r::A6,
    r::DTHETA1,
    r::DTHETA2,
    r::DA1,
    r::DA2,
    r::DA3,
    r::DA4,
    r::DA5,
    r::DA6,
    r::WORK_INPUT,
    r::ENERGY_DISSIPATED,
];

const _: () = {
    let states = md::CONTINUOUS_STATES;
    assert!(
        states.len() == NX,
        "one state per entry of the state vector"
    );
    let mut k = 0;
    while k < NX {
        assert!(
            states[k].state == STATE_ORDER[k],
            "ModelStructure/Derivatives is in the order of ExactRun::state_vector"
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

fn mode_of(table: &[u32; MAX_MODES], vr: u32) -> Option<usize> {
    table.iter().position(|&v| v == vr)
}

/// The name of Real parameter `vr` if it is one of the arm's (set through `ArmParams`).
fn real_name(vr: u32) -> Option<&'static str> {
    md::DESCRIPTION
        .variable(fmi_slave::description::Fmi2Type::Real, vr)
        .filter(|v| v.causality == fmi_slave::description::Causality::Parameter)
        .map(|v| v.name)
}

/// The exact plant as an FMI model.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ExactArmFmu {
    params: ArmParams,
    damping: StructuralDamping,
    nodes: usize,
    alpha: f64,
    thickness: f64,
    gauge_x: [f64; 2],
    initial: ArmState,
    limits: StepLimits,
    deflection_limit: f64,
    /// Model Exchange: when the monitor last looked at the run (the start time, then each
    /// completed integrator step).
    observed_at: f64,
    validity_hold_time: f64,
    /// The plant's `validity_returns_warning`, kept for its getter: this plant has no validity
    /// limit, so no step of it returns Warning whatever its value.
    validity_returns_warning: bool,
    u: [f64; 2],
    d: [f64; 2],
    run: Option<ExactRun>,
    /// Watches |w_tip| against the assumed-modes bound (information, no limit of this plant).
    monitor: Option<ValidityMonitor>,
    #[serde(skip)]
    model: Option<ExactModel>,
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

impl ExactArmFmu {
    fn build_model(&self) -> ModelResult<ExactModel> {
        let model = ExactModel::new(&self.params, self.damping, self.nodes)
            .map_err(|e| format!("parameter {e}"))?;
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
                    "parameters q{m}_0 = {q0} and dq{m}_0 = {dq0} must be 0 when n_modes = {n} (shape function {m} is not in the model)",
                    m = k + 1
                ));
            }
        }
        let turn = model.largest_angle(&self.initial.pos);
        if turn.is_nan() || turn > flexarm::arm::exact::run::MAX_ANGLE {
            return Err(format!(
                "the initial q1_0..q6_0 turn link 2 by {turn} rad against its clamp, past the half turn the elastica represents"
            ));
        }
        Ok(model)
    }

    fn ensure_ready(&mut self) -> ModelResult<()> {
        if self.model.is_none() {
            self.run = None;
            self.model = Some(self.build_model()?);
        }
        if self.run.is_none() {
            let model = self.model.as_ref().expect("built above");
            let mut monitor = ValidityMonitor::new(&model.linear, self.deflection_limit);
            monitor.omega_soft = f64::INFINITY;
            monitor.hold_time = self.validity_hold_time;
            let shape = model.shape(&self.initial.pos);
            let w = ExactModel::tip_in_hub_frame(&shape)[1];
            let _ = monitor.observe_values(0.0, w, 0.0);
            self.monitor = Some(monitor);
            self.run = Some(ExactRun::new(self.initial));
        }
        Ok(())
    }

    fn invalidate(&mut self) {
        self.model = None;
        self.run = None;
        self.monitor = None;
    }

    fn tau(&self) -> [f64; 2] {
        [self.u[0] + self.d[0], self.u[1] + self.d[1]]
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
            r::MAX_INTERNAL_STEP => Some(self.limits.max_internal_step),
            r::MIN_INTERNAL_STEP => Some(self.limits.min_internal_step),
            r::DEFLECTION_LIMIT => Some(self.deflection_limit),
            r::VALIDITY_HOLD_TIME => Some(self.validity_hold_time),
            _ => real_name(vr)
                .and_then(|name| self.params.real(name))
                .or_else(|| mode_of(&Q_0, vr).map(|k| self.initial.pos[2 + k]))
                .or_else(|| mode_of(&DQ_0, vr).map(|k| self.initial.vel[2 + k])),
        }
    }

    fn readout(&self) -> Readout<'_> {
        let model = self.model.as_ref().expect("ensure_ready built the model");
        let run = self.run.as_ref().expect("ensure_ready built the run");
        Readout {
            model,
            run,
            monitor: self
                .monitor
                .as_ref()
                .expect("ensure_ready built the monitor"),
            alpha: self.alpha,
            thickness: self.thickness,
            gauge_x: self.gauge_x,
            tau: self.tau(),
            shape: None,
            projection: None,
            rate: None,
        }
    }
}

/// The outputs of one state; the centreline and the modal projection computed once per request.
struct Readout<'a> {
    model: &'a ExactModel,
    run: &'a ExactRun,
    monitor: &'a ValidityMonitor,
    alpha: f64,
    thickness: f64,
    gauge_x: [f64; 2],
    tau: [f64; 2],
    shape: Option<Shape>,
    projection: Option<([f64; MAX_MODES], [f64; MAX_MODES])>,
    rate: Option<[f64; NX]>,
}

impl Readout<'_> {
    fn shape(&mut self) -> &Shape {
        let (model, pos) = (self.model, &self.run.state.pos);
        self.shape.get_or_insert_with(|| model.shape(pos))
    }

    fn tip(&mut self) -> [f64; 2] {
        ExactModel::tip_in_hub_frame(self.shape())
    }

    fn projection(&mut self) -> ([f64; MAX_MODES], [f64; MAX_MODES]) {
        if self.projection.is_none() {
            let (model, state) = (self.model, &self.run.state);
            let p = model.modal_projection(state, self.shape());
            self.projection = Some(p);
        }
        self.projection.expect("set above")
    }

    /// The state vector's time derivative, computed once per request.
    fn rate(&mut self) -> [f64; NX] {
        let (model, run, tau) = (self.model, self.run, self.tau);
        *self.rate.get_or_insert_with(|| run.state_rate(model, tau))
    }

    fn output(&mut self, vr: u32) -> Option<f64> {
        let (model, run) = (self.model, self.run);
        let s = &run.state;
        Some(match vr {
            r::THETA1 => s.pos[0],
            r::THETA2 => s.pos[1],
            r::DTHETA1 => s.vel[0],
            r::DTHETA2 => s.vel[1],
            r::W_TIP => self.tip()[1],
            r::X_TIP | r::Y_TIP => {
                let pos = s.pos;
                let xy = model.tip_position(&pos, self.shape());
                xy[usize::from(vr == r::Y_TIP)]
            }
            r::Y1 => s.pos[0],
            r::Y2 => s.pos[1] + self.alpha / model.params.l2 * self.tip()[1],
            r::ENERGY => model.energy(s),
            r::STRAIN1 => 0.5 * self.thickness * model.curvature(self.gauge_x[0], &s.pos),
            r::STRAIN2 => 0.5 * self.thickness * model.curvature(self.gauge_x[1], &s.pos),
            r::WORK_INPUT => run.ledger.work_input,
            r::ENERGY_DISSIPATED => run.ledger.dissipated,
            r::OMEGA_RATIO => 0.0,
            r::DEFLECTION_RATIO => self.monitor.deflection_ratio,
            r::OMEGA_SOFT => f64::MAX,
            r::ALPHA_STAR => model.linear.alpha_star(),
            _ => {
                if let Some(k) = mode_of(&Q, vr) {
                    self.projection().0[k]
                } else if let Some(k) = mode_of(&DQ, vr) {
                    self.projection().1[k]
                } else if let Some(k) = mode_of(&F, vr) {
                    model.linear.mode_frequencies()[k] / (2.0 * std::f64::consts::PI)
                } else if let Some(k) = mode_of(&A, vr) {
                    s.pos[2 + k]
                } else if let Some(k) = mode_of(&DA, vr) {
                    s.vel[2 + k]
                } else if let Some(k) = derivative_of(vr) {
                    self.rate()[k]
                } else {
                    return None;
                }
            }
        })
    }
}

impl FmuModel for ExactArmFmu {
    const DESCRIPTION: fmi_slave::ModelDescription = md::DESCRIPTION;

    fn new() -> Self {
        let mut params = ArmParams::set_a();
        params.n_modes = DEFAULT_SHAPE_FUNCTIONS;
        params.geometric_stiffening = true;
        ExactArmFmu {
            params,
            damping: StructuralDamping::Modal,
            nodes: DEFAULT_NODES,
            alpha: 0.0,
            thickness: 0.0,
            gauge_x: [0.0; 2],
            initial: ArmState::at_rest(),
            limits: StepLimits::DEFAULT,
            deflection_limit: 0.1,
            observed_at: 0.0,
            validity_hold_time: 0.5,
            validity_returns_warning: true,
            u: [0.0; 2],
            d: [0.0; 2],
            run: None,
            monitor: None,
            model: None,
        }
    }

    fn set_real(&mut self, vr: u32, x: f64) -> ModelResult<()> {
        match vr {
            r::U1 => self.u[0] = x,
            r::U2 => self.u[1] = x,
            r::D1 => self.d[0] = x,
            r::D2 => self.d[1] = x,
            r::ALPHA => self.alpha = x,
            _ => {
                if let Some(set) = real_name(vr).and_then(|name| self.params.set_real(name, x)) {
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
                        self.limits.max_internal_step = positive("max_internal_step", x)?
                    }
                    r::MIN_INTERNAL_STEP => self.limits.min_internal_step = x,
                    r::DEFLECTION_LIMIT => self.deflection_limit = positive("deflection_limit", x)?,
                    r::VALIDITY_HOLD_TIME => self.validity_hold_time = x,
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
            b::GEOMETRIC_STIFFENING if x => Ok(()),
            b::GEOMETRIC_STIFFENING => Err(
                "geometric_stiffening = false is refused: the exact plant includes every geometric effect (the paper's model without them is RigidFlexibleArm.fmu)"
                    .into(),
            ),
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
                self.params.n_modes = usize::try_from(x)
                    .map_err(|_| format!("n_modes must be 1 to {MAX_MODES}, got {x}"))?;
            }
            i::N_NODES => {
                self.nodes =
                    usize::try_from(x).map_err(|_| format!("n_nodes must be 4 to 24, got {x}"))?;
            }
            i::DAMPING_LAW => {
                self.damping = StructuralDamping::from_code(x).ok_or_else(|| {
                    format!("damping_law must be 0 (modal) or 1 (Kelvin-Voigt), got {x}")
                })?;
            }
            // the XML bounds it to 1..=10^7
            i::MAX_SUBSTEPS => {
                self.limits.max_substeps = usize::try_from(x).unwrap_or(1);
                return Ok(());
            }
            _ => return Err(format!("value reference {vr} is not settable")),
        }
        self.invalidate();
        Ok(())
    }

    fn get_integer(&mut self, vr: u32) -> ModelResult<i32> {
        match vr {
            i::N_MODES => Ok(self.params.n_modes as i32),
            i::N_NODES => Ok(self.nodes as i32),
            i::DAMPING_LAW => Ok(self.damping.code()),
            i::MAX_SUBSTEPS => Ok(self.limits.max_substeps as i32),
            _ => Err(format!("value reference {vr} has no getter")),
        }
    }

    fn get_boolean(&mut self, vr: u32) -> ModelResult<bool> {
        match vr {
            b::GEOMETRIC_STIFFENING => Ok(true),
            b::VALIDITY_RETURNS_WARNING => Ok(self.validity_returns_warning),
            b::VALIDITY_WARNING | b::SOFTENING_EXCEEDED => Ok(false),
            b::DEFLECTION_EXCEEDED => {
                self.ensure_ready()?;
                Ok(self.monitor.as_ref().expect("ensured").deflection_exceeded)
            }
            _ => Err(format!("value reference {vr} has no getter")),
        }
    }

    fn enter_initialization(&mut self, start_time: f64, _log: &Logger) -> ModelResult<()> {
        self.observed_at = start_time;
        self.ensure_ready()
    }

    fn exit_initialization(&mut self, _log: &Logger) -> ModelResult<()> {
        self.ensure_ready()
    }

    fn do_step(&mut self, t: f64, h: f64, _log: &Logger) -> ModelResult<StepOutcome> {
        let tau = self.tau();
        self.ensure_ready()?;
        let model = self.model.as_ref().expect("ensured");
        let run = self.run.as_mut().expect("ensured");
        run.step(model, tau, h, &self.limits, t)
            .map_err(|e| e.to_string())?;
        let shape = model.shape(&run.state.pos);
        let w = ExactModel::tip_in_hub_frame(&shape)[1];
        let omega = run.state.vel[0] + run.state.vel[1];
        let monitor = self.monitor.as_mut().expect("ensured");
        let _ = monitor.observe_values(omega, w, h);
        Ok(StepOutcome::Ok)
    }

    fn terminate(&mut self, log: &Logger) -> ModelResult<()> {
        if let Some(m) = &self.monitor {
            let stats = &m.stats[1];
            if stats.episodes > 0 {
                log.info(
                    CATEGORY_VALIDITY,
                    &format!(
                        "information: |w_tip| exceeded the assumed-modes models' small-deflection bound {:.4} m for {:.3} s in {} episode(s), peak ratio {:.3} (no limit of this plant)",
                        m.deflection_bound, stats.time_outside, stats.episodes, stats.peak_ratio
                    ),
                );
            }
        }
        Ok(())
    }

    fn restored(&mut self) -> ModelResult<()> {
        self.model = match self.run {
            None => None,
            Some(_) => Some(self.build_model()?),
        };
        Ok(())
    }
}

/// FMI 2.0 Model Exchange: the importer integrates `ExactRun::state_vector` (18 states: the joint
/// angles and the six shape-function coefficients a_k, their rates, the work input and the
/// dissipated energy; the a_k beyond n_modes held at 0) with the right-hand side the
/// Co-Simulation integrator uses; the deflection monitor looks at each completed integrator step.
impl ContinuousModel for ExactArmFmu {
    fn continuous_states(&mut self, x: &mut [f64]) -> ModelResult<()> {
        self.ensure_ready()?;
        x.copy_from_slice(&self.run.as_ref().expect("ensured").state_vector());
        Ok(())
    }

    fn set_continuous_states(&mut self, x: &[f64]) -> ModelResult<()> {
        let x: &[f64; NX] = x
            .try_into()
            .map_err(|_| format!("{} states given, the exact arm has {NX}", x.len()))?;
        self.ensure_ready()?;
        let n = self.params.n_modes;
        self.run.as_mut().expect("ensured").set_state_vector(n, x);
        Ok(())
    }

    fn derivatives(&mut self, dx: &mut [f64]) -> ModelResult<()> {
        let tau = self.tau();
        self.ensure_ready()?;
        let model = self.model.as_ref().expect("ensured");
        dx.copy_from_slice(&self.run.as_ref().expect("ensured").state_rate(model, tau));
        Ok(())
    }

    fn completed_integrator_step(&mut self, t: f64, _log: &Logger) -> ModelResult<StepOutcome> {
        let dt = (t - self.observed_at).max(0.0);
        self.ensure_ready()?;
        let model = self.model.as_ref().expect("ensured");
        let run = self.run.as_ref().expect("ensured");
        let w = ExactModel::tip_in_hub_frame(&model.shape(&run.state.pos))[1];
        let omega = run.state.vel[0] + run.state.vel[1];
        let monitor = self.monitor.as_mut().expect("ensured");
        let _ = monitor.observe_values(omega, w, dt);
        self.observed_at = t;
        Ok(StepOutcome::Ok)
    }
}
