//! What a model implements to become an FMI 2.0 Co-Simulation slave. The generic layer
//! (`core`, `dispatch`) owns the state machine, the argument checks and the logging; a
//! model only sees value references it declared in its XML, already checked for causality,
//! variability, range and finiteness.

use super::description::ModelDescription;
use super::logger::Logger;
use serde::{Serialize, de::DeserializeOwned};

/// How a step ended, when it did not fail.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StepOutcome {
    /// Completed.
    Ok,
    /// Completed, but something worth a warning happened (already logged by the model).
    Warning,
    /// Completed, and the model asks to end the simulation here: Co-Simulation FMI 2.0
    /// fmi2DoStep returns fmi2Discard with the status fmi2Terminated true and
    /// fmi2LastSuccessfulTime the step's end (FMI 2.0.4 section 4.2.3), FMI 3.0 fmi3DoStep
    /// returns fmi3OK with terminateSimulation true; Model Exchange
    /// fmi2CompletedIntegratorStep sets terminateSimulation. The importer then terminates.
    Terminate,
}

/// A model error: the layer logs it with the function name and returns fmi2Error.
pub type ModelResult<T> = Result<T, String>;

/// A model error in a request for several values: which of them (its index in the request) and
/// why. The layer names the variable at that index in its log message.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ValueError {
    /// The index in the request of the value reference at fault.
    pub index: usize,
    /// Why its value could not be given.
    pub message: String,
}

impl ValueError {
    /// The error of the value at `index`.
    pub fn at(index: usize, message: impl Into<String>) -> Self {
        ValueError {
            index,
            message: message.into(),
        }
    }
}

/// A model the layer serves as an FMI 2.0 Co-Simulation slave (module documentation). The getters
/// and setters see only value references of the type and causality the XML declares; the defaults
/// refuse a type the model has no variables of.
pub trait FmuModel: Clone + Serialize + DeserializeOwned + Send + 'static {
    /// The variable table generated from the model's XML by build.rs.
    const DESCRIPTION: ModelDescription;

    /// Whether the FMU state functions work: what the XML's canGetAndSetFMUstate (and
    /// canSerializeFMUstate) declare, read by the code generator. A model that talks to
    /// hardware cannot rewind and declares false: the layer then refuses the six FMU state
    /// functions with fmi2Error.
    const CAN_GET_AND_SET_FMU_STATE: bool = Self::DESCRIPTION.can_get_and_set_fmu_state;

    /// A fresh model. The layer applies every declared start value through the setters right
    /// after (at fmi2Instantiate and fmi2Reset), so start values live only in the XML.
    fn new() -> Self;

    /// The Real with value reference `vr`.
    fn get_real(&mut self, vr: u32) -> ModelResult<f64>;
    /// Sets the Real `vr` (already checked against the XML's causality, variability and range).
    fn set_real(&mut self, vr: u32, value: f64) -> ModelResult<()>;

    /// The Reals of a whole fmi2GetReal request: `out[k]` for `vrs[k]` (both as long, every
    /// reference a Real of the XML, checked by the layer). The default asks
    /// [`get_real`](Self::get_real) per value; a model whose outputs share work (a
    /// kinematics evaluated once for several outputs, a lazily built state read once) answers
    /// the request in one pass. The layer checks the values for finiteness afterwards.
    fn get_reals(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), ValueError> {
        for (index, (&vr, slot)) in vrs.iter().zip(out).enumerate() {
            *slot = self
                .get_real(vr)
                .map_err(|message| ValueError { index, message })?;
        }
        Ok(())
    }

    /// The Integer `vr`.
    fn get_integer(&mut self, vr: u32) -> ModelResult<i32> {
        Err(format!("no Integer variable with value reference {vr}"))
    }
    /// Sets the Integer `vr`.
    fn set_integer(&mut self, vr: u32, _value: i32) -> ModelResult<()> {
        Err(format!("no Integer variable with value reference {vr}"))
    }
    /// The Boolean `vr`.
    fn get_boolean(&mut self, vr: u32) -> ModelResult<bool> {
        Err(format!("no Boolean variable with value reference {vr}"))
    }
    /// Sets the Boolean `vr`.
    fn set_boolean(&mut self, vr: u32, _value: bool) -> ModelResult<()> {
        Err(format!("no Boolean variable with value reference {vr}"))
    }
    /// The String `vr`.
    fn get_string(&mut self, vr: u32) -> ModelResult<String> {
        Err(format!("no String variable with value reference {vr}"))
    }
    /// Sets the String `vr`.
    fn set_string(&mut self, vr: u32, _value: &str) -> ModelResult<()> {
        Err(format!("no String variable with value reference {vr}"))
    }

    /// fmi2EnterInitializationMode: parameters are final enough to compute initial outputs.
    /// Parameters may still change until exit; a model recomputes what depends on them.
    fn enter_initialization(&mut self, start_time: f64, log: &Logger) -> ModelResult<()>;

    /// fmi2ExitInitializationMode: last chance to reject the parameter set.
    fn exit_initialization(&mut self, log: &Logger) -> ModelResult<()>;

    /// fmi2Terminate: the run is over; a model may log a summary here.
    fn terminate(&mut self, _log: &Logger) -> ModelResult<()> {
        Ok(())
    }

    /// fmi2DoStep from `t` to `t + h` with the inputs set before the call.
    fn do_step(&mut self, t: f64, h: f64, log: &Logger) -> ModelResult<StepOutcome>;

    /// Called after the model was restored from a serialized FMU state, to rebuild anything
    /// marked `#[serde(skip)]`. The rebuild must be deterministic (bit-for-bit continuation).
    fn restored(&mut self) -> ModelResult<()> {
        Ok(())
    }
}

/// A model whose continuous states an importer's own solver integrates: FMI 2.0 Model Exchange
/// (FMI 2.0.4 chapter 3). The layer serves it beside Co-Simulation from the same instance type,
/// for a model whose XML declares a `ModelExchange` element and its states
/// (`ModelStructure/Derivatives`, read into `DESCRIPTION.continuous_states`). Every slice below
/// is as long as that list and in its order (the layer checks the importer's `nx`); the layer
/// checks the importer's states for finiteness before, and the model's values after, each call.
/// No event indicators: `numberOfEventIndicators` must be 0 (fmi2-codegen refuses others).
pub trait ContinuousModel: FmuModel {
    /// The continuous-state vector now, into `x`.
    fn continuous_states(&mut self, x: &mut [f64]) -> ModelResult<()>;
    /// Takes `x` as the continuous-state vector (fmi2SetContinuousStates: the integrator's
    /// trial or accepted states).
    fn set_continuous_states(&mut self, x: &[f64]) -> ModelResult<()>;
    /// The time derivative of the state vector at the current states, inputs and time.
    fn derivatives(&mut self, dx: &mut [f64]) -> ModelResult<()>;
    /// The nominal magnitude of each state (an importer scales its error control by them).
    /// The default: 1.0, FMI's default `nominal`.
    fn nominals(&mut self, nominals: &mut [f64]) -> ModelResult<()> {
        nominals.fill(1.0);
        Ok(())
    }
    /// fmi2SetTime: the independent variable (already checked: finite, not before the last
    /// event). The default ignores it, for a model without explicit time dependence.
    fn set_time(&mut self, _t: f64) -> ModelResult<()> {
        Ok(())
    }
    /// fmi2CompletedIntegratorStep at time `t`: the importer accepted the current states. A
    /// model watches its run here (what Co-Simulation's do_step watches per sub-step);
    /// `StepOutcome::Warning` for something logged.
    fn completed_integrator_step(&mut self, t: f64, log: &Logger) -> ModelResult<StepOutcome>;
}
