//! One FMU instance: the state machine, the checks every call needs, and value-reference
//! dispatch to the model. Safe Rust only, and no FMI version's wording: the front ends turn C
//! pointers into the slices used here, `dispatch::call` checks the state table before any
//! method here runs, and words the [`Fault`]s returned here in its interface's terms.

use super::machine::MachineState;
use super::value_type::FmiType;
use crate::description::{Causality, Fmi2Type, Variability, Variable};
use crate::logger::{CATEGORY_CALLS, Level, Logger};
use crate::model::{FmuModel, StepOutcome};
use serde::{Deserialize, Serialize};

/// What went wrong in a call, as data: the front end that reports it (`dispatch::Interface`)
/// words a value reference in its version's terms (FMI 2.0: per type; FMI 3.0: unique per FMU).
#[derive(Debug)]
pub enum FaultKind {
    /// A message that names nothing a front end would word differently.
    Message(String),
    /// No variable of type `ty` has the model's value reference `vr`.
    UnknownReference {
        /// The variable's type.
        ty: Fmi2Type,
        /// The model's (FMI 2.0) value reference.
        vr: u32,
    },
    /// The variable `var` refused what the call asked of it.
    Variable {
        /// The variable.
        var: &'static Variable,
        /// Why (the front end puts the variable's reference and name before it).
        reason: String,
    },
}

/// An error of a call: logged as "<function>: <message>", returned as Error (the instance then
/// goes to its interface's error state) or, for `fatal`, Fatal.
#[derive(Debug)]
pub struct Fault {
    /// What went wrong.
    pub kind: FaultKind,
    /// Fatal instead of Error.
    pub fatal: bool,
}

impl Fault {
    /// A fault that returns Error.
    pub fn error(message: impl Into<String>) -> Self {
        Fault {
            kind: FaultKind::Message(message.into()),
            fatal: false,
        }
    }

    /// A value reference no variable of type `ty` has.
    pub fn unknown_reference(ty: Fmi2Type, vr: u32) -> Self {
        Fault {
            kind: FaultKind::UnknownReference { ty, vr },
            fatal: false,
        }
    }

    /// A variable that refused a call, with the reason.
    pub fn variable(var: &'static Variable, reason: impl Into<String>) -> Self {
        Fault {
            kind: FaultKind::Variable {
                var,
                reason: reason.into(),
            },
            fatal: false,
        }
    }

    /// The fault's message, value references worded by `reference` (the model's reference and
    /// type to the one the interface shows) and types by `type_name`.
    pub fn message(
        &self,
        reference: fn(Fmi2Type, u32) -> u32,
        type_name: fn(Fmi2Type) -> &'static str,
    ) -> String {
        match &self.kind {
            FaultKind::Message(text) => text.clone(),
            FaultKind::UnknownReference { ty, vr } => format!(
                "unknown value reference {} for type {}",
                reference(*ty, *vr),
                type_name(*ty)
            ),
            FaultKind::Variable { var, reason } => format!(
                "value reference {} ({}): {reason}",
                reference(var.ty, var.vr),
                var.name
            ),
        }
    }
}

impl From<String> for Fault {
    fn from(message: String) -> Self {
        Fault::error(message)
    }
}

/// The result of a call of the layer.
pub type CallResult<T = ()> = Result<T, Fault>;

/// The interface an instance was instantiated for: what its state transitions and its FMU
/// states depend on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Serves {
    /// FMI 2.0 Co-Simulation (fmi2Instantiate with fmi2CoSimulation).
    Fmi2CoSimulation,
    /// FMI 2.0 Model Exchange (fmi2Instantiate with fmi2ModelExchange): after initialisation
    /// the instance is in eventMode or continuousTimeMode, and the importer integrates its
    /// continuous states (`fmi2::model_exchange`).
    Fmi2ModelExchange,
    /// FMI 3.0 Co-Simulation (fmi3InstantiateCoSimulation).
    Fmi3CoSimulation,
}

impl Serves {
    /// Whether the importer integrates the continuous states (FMI 2.0 Model Exchange).
    pub fn is_model_exchange(self) -> bool {
        self == Serves::Fmi2ModelExchange
    }
}

/// Relative tolerance for "the communication point equals the end of the last step".
pub const TIME_TOLERANCE: f64 = 1e-9;

/// What of an instance an FMU state holds: the model and the simulation clock.
#[derive(Clone, Serialize, Deserialize)]
pub struct Snapshot<M> {
    /// The state machine's state.
    pub machine: MachineState,
    /// The current communication point.
    pub time: f64,
    /// fmi2SetupExperiment's startTime.
    pub start_time: f64,
    /// fmi2SetupExperiment's stopTime, if defined.
    pub stop_time: Option<f64>,
    /// Whether the model asked to end the simulation.
    pub terminated: bool,
    /// Model Exchange: the time of the last event (initialisation or fmi2EnterEventMode), before
    /// which fmi2SetTime may not go.
    pub event_time: f64,
    /// The model.
    pub model: M,
}

/// One FMU instance: the state machine, the clock, the logger and the model, with every check of
/// FMI 2.0 applied before the model is called.
pub struct Instance<M: FmuModel> {
    /// The instance's logger (the importer's callback and the enabled categories).
    pub logger: Logger,
    /// The state machine's state.
    pub machine: MachineState,
    /// The current communication point.
    pub time: f64,
    /// fmi2SetupExperiment's startTime.
    pub start_time: f64,
    /// fmi2SetupExperiment's stopTime, if defined.
    pub stop_time: Option<f64>,
    /// Whether the model asked to end the simulation.
    pub terminated: bool,
    /// The model.
    pub model: M,
    /// Keeps the strings returned by fmi2GetString alive until the next call.
    pub string_buffer: Vec<std::ffi::CString>,
    /// The interface the instance was instantiated for.
    pub serves: Serves,
    /// Model Exchange: the time of the last event (initialisation or fmi2EnterEventMode).
    pub event_time: f64,
}

impl<M: FmuModel> Instance<M> {
    /// fmi2Instantiate: a fresh model with its start values; on failure the logger back with the
    /// reason.
    pub fn new(logger: Logger, serves: Serves) -> Result<Self, Box<(Logger, String)>> {
        let model = match fresh_model::<M>() {
            Ok(m) => m,
            Err(e) => return Err(Box::new((logger, e))),
        };
        Ok(Instance {
            logger,
            machine: MachineState::Instantiated,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            terminated: false,
            model,
            string_buffer: Vec::new(),
            serves,
            event_time: 0.0,
        })
    }

    /// Logs a call when `logCalls` is on: `function()` at the level of `outcome`, the status
    /// it returned (written after the call, so the log says what the call did: a failed
    /// fmi3ExitInitializationMode is `[Error] fmi3ExitInitializationMode(): Error`).
    pub fn trace(&self, function: &str, outcome: Level) {
        if self.logger.is_enabled(CATEGORY_CALLS) {
            let said = match outcome {
                Level::Ok => "OK",
                Level::Warning => "Warning",
                Level::Error => "Error",
                Level::Fatal => "Fatal",
            };
            self.logger
                .log_call(outcome, &format!("{function}(): {said}"));
        }
    }

    /// Logs a fault, worded by the front end (`message`), and applies its state transition:
    /// Fatal -> fatal, an error -> `error_state` (FMI 2.0: error; FMI 3.0 section 2.3.1:
    /// terminated).
    pub fn fail(&mut self, function: &str, message: &str, fatal: bool, error_state: MachineState) {
        let level = if fatal { Level::Fatal } else { Level::Error };
        self.logger
            .log(level, "", &format!("{function}: {message}"));
        self.machine = if fatal {
            MachineState::Fatal
        } else {
            error_state
        };
    }

    /// fmi2SetupExperiment: start, stop and tolerance checked; the tolerance is not used further.
    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> CallResult {
        if !start.is_finite() {
            return Err(Fault::error(format!(
                "startTime must be finite, got {start}"
            )));
        }
        if let Some(stop) = stop
            && !(stop.is_finite() && stop >= start)
        {
            return Err(Fault::error(format!(
                "stopTime {stop} must be finite and >= startTime {start}"
            )));
        }
        if let Some(tol) = tolerance
            && !(tol.is_finite() && tol > 0.0)
        {
            return Err(Fault::error(format!(
                "tolerance must be finite and > 0, got {tol}"
            )));
        }
        self.start_time = start;
        self.time = start;
        self.event_time = start;
        self.stop_time = stop;
        Ok(())
    }

    /// fmi2EnterInitializationMode.
    pub fn enter_initialization_mode(&mut self) -> CallResult {
        self.model
            .enter_initialization(self.start_time, &self.logger)?;
        self.machine = MachineState::InitializationMode;
        Ok(())
    }

    /// fmi2ExitInitializationMode.
    pub fn exit_initialization_mode(&mut self) -> CallResult {
        self.model.exit_initialization(&self.logger)?;
        // FMI 2.0 section 3.2.3: Model Exchange enters Event Mode directly.
        self.machine = if self.serves.is_model_exchange() {
            MachineState::EventMode
        } else {
            MachineState::StepComplete
        };
        self.event_time = self.time;
        Ok(())
    }

    /// fmi2Terminate.
    pub fn terminate(&mut self) -> CallResult {
        self.model.terminate(&self.logger)?;
        self.machine = MachineState::Terminated;
        Ok(())
    }

    /// fmi2Reset: a fresh model with its start values, the state machine back to instantiated.
    pub fn reset(&mut self) -> CallResult {
        self.model = fresh_model::<M>()?;
        self.machine = MachineState::Instantiated;
        self.time = 0.0;
        self.start_time = 0.0;
        self.stop_time = None;
        self.terminated = false;
        self.event_time = 0.0;
        Ok(())
    }

    fn variable(&self, ty: Fmi2Type, vr: u32) -> CallResult<&'static Variable> {
        M::DESCRIPTION
            .variable(ty, vr)
            .ok_or_else(|| Fault::unknown_reference(ty, vr))
    }

    /// Whether `var` may be set in the current state (`why_not_settable`).
    fn check_settable(&self, var: &'static Variable) -> CallResult {
        match why_not_settable(var.causality, var.variability, self.machine) {
            Some(reason) => Err(Fault::variable(var, reason)),
            None => Ok(()),
        }
    }

    fn check_range(var: &'static Variable, x: f64) -> CallResult {
        if !x.is_finite() {
            return Err(Fault::variable(var, format!("value {x} is not finite")));
        }
        if var.min.is_some_and(|min| x < min) || var.max.is_some_and(|max| x > max) {
            return Err(Fault::variable(
                var,
                format!(
                    "value {x} is outside [{}, {}]",
                    var.min.map_or("-inf".into(), |m| m.to_string()),
                    var.max.map_or("inf".into(), |m| m.to_string())
                ),
            ));
        }
        Ok(())
    }

    /// fmi2Set<Type>: each value is checked (known reference, settable now, finite and inside
    /// min/max) before the model sees it. `values` yields the decoded C values lazily (a string
    /// that is NULL or not UTF-8 is an error there).
    pub fn set<T: FmiType>(
        &mut self,
        vrs: &[u32],
        values: impl IntoIterator<Item = CallResult<T::Value>>,
    ) -> CallResult {
        for (&vr, x) in vrs.iter().zip(values) {
            let var = self.variable(T::TYPE, vr)?;
            self.check_settable(var)?;
            let x = x?;
            if let Some(number) = T::as_number(&x) {
                Self::check_range(var, number)?;
            }
            T::model_set(&mut self.model, vr, x).map_err(|e| Fault::variable(var, e))?;
        }
        Ok(())
    }

    /// fmi2Get<Type> into `out` (as long as `vrs`): every reference checked first, then the
    /// whole request to the model in one call (`FmiType::model_get_all`). A non-finite number
    /// is an error naming the variable, never an fmi2OK with NaN or infinity in it.
    pub fn get<T: FmiType>(&mut self, vrs: &[u32], out: &mut [T::C]) -> CallResult {
        self.string_buffer.clear();
        let n = vrs.len().min(out.len());
        let (vrs, out) = (&vrs[..n], &mut out[..n]);
        for &vr in vrs {
            self.variable(T::TYPE, vr)?;
        }
        if let Err(e) = T::model_get_all(&mut self.model, vrs, out, &mut self.string_buffer) {
            // An index outside the request (a model's slip) names no variable.
            let var = vrs
                .get(e.index)
                .and_then(|&vr| M::DESCRIPTION.variable(T::TYPE, vr));
            return Err(match var {
                Some(var) => Fault::variable(var, e.message),
                None => Fault::error(e.message),
            });
        }
        for (&vr, slot) in vrs.iter().zip(out.iter()) {
            if let Some(x) = T::c_number(slot)
                && !x.is_finite()
            {
                return Err(Fault::variable(
                    self.variable(T::TYPE, vr)?,
                    format!(
                        "the model computed a non-finite value ({x}) from the current inputs and parameters"
                    ),
                ));
            }
        }
        Ok(())
    }

    /// fmi2DoStep from `t` by `h` (the communication point checked against the last step's end).
    pub fn do_step(&mut self, t: f64, h: f64) -> CallResult<StepOutcome> {
        if !(h.is_finite() && h > 0.0) {
            return Err(Fault::error(format!(
                "communicationStepSize must be finite and > 0, got {h}"
            )));
        }
        if !(t + h).is_finite() {
            return Err(Fault::error(format!(
                "currentCommunicationPoint {t} + communicationStepSize {h} is not finite"
            )));
        }
        // Relative to the clock only: a huge h must not widen what counts as "the end of the
        // last step".
        let tol = TIME_TOLERANCE * self.time.abs().max(1.0);
        if !t.is_finite() || (t - self.time).abs() > tol {
            return Err(Fault::error(format!(
                "currentCommunicationPoint {t} does not match the end of the last step {} (tolerance {tol:e})",
                self.time
            )));
        }
        if let Some(stop) = self.stop_time
            && t + h > stop + TIME_TOLERANCE * stop.abs().max(1.0)
        {
            return Err(Fault::error(format!(
                "step to {} would pass stopTime {stop}",
                t + h
            )));
        }
        let outcome = self.model.do_step(t, h, &self.logger)?;
        self.time = t + h;
        // a model that ends the simulation: FMI 2.0's fmi2Discard leaves the instance in
        // stepFailed (only status queries, getters, terminate, reset and free remain), FMI 3.0
        // goes on in Step Mode with terminateSimulation raised, for the importer to terminate
        self.machine =
            if outcome == StepOutcome::Terminate && self.serves != Serves::Fmi3CoSimulation {
                MachineState::StepFailed
            } else {
                MachineState::StepComplete
            };
        if outcome == StepOutcome::Terminate {
            self.terminated = true;
        }
        Ok(outcome)
    }

    /// The instance's state, for fmi2GetFMUstate.
    pub fn snapshot(&self) -> Snapshot<M> {
        Snapshot {
            machine: self.machine,
            time: self.time,
            start_time: self.start_time,
            stop_time: self.stop_time,
            terminated: self.terminated,
            event_time: self.event_time,
            model: self.model.clone(),
        }
    }

    /// Back to a snapshot (fmi2SetFMUstate / fmi3SetFMUState). A snapshot taken in a state of
    /// the other interface (a Co-Simulation step state into a Model Exchange instance, or the
    /// reverse, FMI 3.0 being Co-Simulation) is refused: the instance could not go on from it.
    pub fn restore(&mut self, s: Snapshot<M>) -> CallResult {
        let model_exchange = self.serves.is_model_exchange();
        if (model_exchange && s.machine.is_co_simulation_only())
            || (!model_exchange && s.machine.is_model_exchange_only())
        {
            return Err(Fault::error(format!(
                "the FMU state was taken in state {} of {}, and this instance serves {}",
                s.machine.name(),
                if model_exchange {
                    "Co-Simulation"
                } else {
                    "Model Exchange"
                },
                if model_exchange {
                    "Model Exchange"
                } else {
                    "Co-Simulation"
                }
            )));
        }
        self.event_time = s.event_time;
        self.machine = s.machine;
        self.time = s.time;
        self.start_time = s.start_time;
        self.stop_time = s.stop_time;
        self.terminated = s.terminated;
        self.model = s.model;
        Ok(())
    }
}

/// A new model with every start value of the XML applied through the model's setters.
pub fn fresh_model<M: FmuModel>() -> Result<M, String> {
    use crate::description::Start;
    let mut m = M::new();
    for v in M::DESCRIPTION.variables {
        if !matches!(v.causality, Causality::Parameter | Causality::Input) {
            continue;
        }
        let r = match v.start {
            Start::Real(x) => m.set_real(v.vr, x),
            Start::Integer(x) => m.set_integer(v.vr, x),
            Start::Boolean(x) => m.set_boolean(v.vr, x),
            Start::String(x) => m.set_string(v.vr, x),
            Start::None => Ok(()),
        };
        r.map_err(|e| format!("start value of {} rejected by the model: {e}", v.name))?;
    }
    Ok(m)
}

/// Why a variable of `causality` and `variability` cannot be set in state `machine`, or None
/// if it can (FMI 2.0 section 4.2.4, section 3.2.3 for Model Exchange, and the table in
/// docs/fmi.md).
pub fn why_not_settable(
    causality: Causality,
    variability: Variability,
    machine: MachineState,
) -> Option<&'static str> {
    if variability == Variability::Constant {
        return Some("is a constant and cannot be set");
    }
    match causality {
        Causality::Parameter | Causality::Input => {}
        Causality::Output => return Some("is an output and cannot be set"),
        Causality::CalculatedParameter => {
            return Some("is a calculated parameter and cannot be set");
        }
        // (a structural parameter is FMI 3.0's, which the layer's tables never declare)
        Causality::Local | Causality::Independent | Causality::StructuralParameter => {
            return Some("cannot be set");
        }
    }
    let initialized = matches!(
        machine,
        MachineState::StepComplete | MachineState::EventMode | MachineState::ContinuousTimeMode
    );
    if initialized && causality == Causality::Parameter && variability != Variability::Tunable {
        return Some("is a fixed parameter and cannot be set after initialization");
    }
    // FMI 2.0 section 3.2.3, condition 5: the integrator runs, only continuous inputs change
    // (a tunable parameter waits for Event Mode).
    if machine == MachineState::ContinuousTimeMode
        && !(causality == Causality::Input && variability == Variability::Continuous)
    {
        return Some(
            "cannot be set in continuousTimeMode: only continuous inputs can (enter Event Mode first)",
        );
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use Causality::*;
    use MachineState::*;
    use Variability::*;

    /// The settable rules, case by case from FMI 2.0 sections 4.2.4 and 3.2.3 (condition 5).
    #[test]
    fn what_may_be_set_depends_on_causality_variability_and_state() {
        let settable = |c, v, m| why_not_settable(c, v, m).is_none();
        // inputs: in every state the layer serves, but in continuousTimeMode only continuous ones
        for m in [Instantiated, InitializationMode, StepComplete, EventMode] {
            assert!(settable(Input, Continuous, m), "{m:?}");
            assert!(settable(Input, Discrete, m), "{m:?}");
        }
        assert!(settable(Input, Continuous, ContinuousTimeMode));
        assert!(!settable(Input, Discrete, ContinuousTimeMode));
        // a fixed parameter until initialisation ends, a tunable one also after it, except
        // while the integrator runs
        for m in [Instantiated, InitializationMode] {
            assert!(settable(Parameter, Fixed, m), "{m:?}");
            assert!(settable(Parameter, Tunable, m), "{m:?}");
        }
        for m in [StepComplete, EventMode] {
            assert!(!settable(Parameter, Fixed, m), "{m:?}");
            assert!(settable(Parameter, Tunable, m), "{m:?}");
        }
        assert!(!settable(Parameter, Tunable, ContinuousTimeMode));
        assert_eq!(
            why_not_settable(Parameter, Fixed, StepComplete),
            Some("is a fixed parameter and cannot be set after initialization")
        );
        // never: constants, outputs, calculated parameters, locals, the independent variable
        for m in [Instantiated, InitializationMode, StepComplete] {
            assert!(!settable(Input, Constant, m), "{m:?}");
            assert!(!settable(Output, Continuous, m), "{m:?}");
            assert!(!settable(CalculatedParameter, Fixed, m), "{m:?}");
            assert!(!settable(Local, Continuous, m), "{m:?}");
            assert!(!settable(Independent, Continuous, m), "{m:?}");
        }
        assert_eq!(
            why_not_settable(Output, Discrete, Instantiated),
            Some("is an output and cannot be set")
        );
    }
}
