//! FMI 3.0 Co-Simulation, served from the same [`FmuModel`](crate::FmuModel) and the same
//! instance (`core::Instance`) as FMI 2.0 (FMI 3.0.2, chapters 2 and 4; the
//! project's notes are in docs/fmi.md, "FMI 3.0 Co-Simulation"). An FMU's cdylib calls
//! [`export_fmi3!`](crate::export_fmi3) beside `export_fmi2!`: one binary, both sets of entry
//! points, one model.
//!
//! What differs from FMI 2.0, and only that, lives here:
//! - value references: unique per FMU in 3.0, per type in 2.0. A variable's FMI 3.0 reference
//!   is its 2.0 one plus a fixed offset per type ([`value_reference`]); the independent
//!   variable `time` that 3.0 declares is Float64 [`TIME_VALUE_REFERENCE`]. The rule is
//!   written once, in `fmi-schema`, which the description writer (`model_description::fmi3`)
//!   applies too.
//! - fmi3Boolean is a C `bool` where fmi2Boolean is an int ([`Boolean`]); the other scalar
//!   types are FMI 2.0's under new names (`core::value_type`).
//! - the state table (`Call`): fmi3Get* is legal in Instantiated (start values), an
//!   fmi3Error leads to Terminated instead of an error state (section 2.3.1), and there is no
//!   fmi3SetupExperiment (fmi3EnterInitializationMode takes its arguments).
//! - the functions of capabilities these models do not declare (event mode, clocks,
//!   intermediate update, configuration mode, directional and adjoint derivatives, output
//!   derivatives, Model Exchange and Scheduled Execution through a Co-Simulation instance)
//!   exist and answer fmi3Error with the reason.

use crate::core::MachineState;
use crate::core::value_type::FmiType;
use crate::description::Fmi2Type;
use crate::dispatch::Interface;
use crate::model::{FmuModel, ModelResult};
use std::ffi::CString;

pub mod entry;
mod export;
/// The C types of the official FMI 3.0.2 headers (bindgen's output).
pub use crate::sys::fmi3 as sys;

pub use fmi_schema::fmi3::{
    TIME_VALUE_REFERENCE, TYPE_OFFSET_STRIDE, fmi2_value_reference, offset, type_name,
    value_reference,
};

/// The states of FMI 3.0 Co-Simulation without event mode, configuration mode or intermediate
/// update (sections 2.3 and 4.2), as a view of the instance's [`MachineState`]: the layer keeps
/// one state variable for both interfaces.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum State {
    /// After fmi3InstantiateCoSimulation or fmi3Reset.
    Instantiated,
    /// Between fmi3EnterInitializationMode and fmi3ExitInitializationMode.
    InitializationMode,
    /// Ready for the next fmi3DoStep.
    StepMode,
    /// After fmi3Terminate, or after any function returned fmi3Error.
    Terminated,
    /// After fmi3Fatal: only fmi3FreeInstance.
    Fatal,
}

impl State {
    /// The FMI 3.0 state of an instance in `machine`.
    pub const fn of(machine: MachineState) -> State {
        match machine {
            MachineState::Instantiated => State::Instantiated,
            MachineState::InitializationMode => State::InitializationMode,
            MachineState::StepComplete => State::StepMode,
            MachineState::Fatal => State::Fatal,
            // Error (a state restored from an FMI 2.0 snapshot) and the FMI 2.0 step states
            // this layer never enters are, in FMI 3.0 terms, terminated.
            MachineState::StepInProgress
            | MachineState::StepFailed
            | MachineState::StepCanceled
            | MachineState::Terminated
            | MachineState::Error => State::Terminated,
            // FMI 2.0 Model Exchange states: an FMI 3.0 instance refuses a snapshot taken in
            // them (`Instance::restore`), so none is ever here; terminated keeps the view total.
            MachineState::EventMode | MachineState::ContinuousTimeMode => State::Terminated,
        }
    }

    /// The standard's name of the state.
    pub const fn name(self) -> &'static str {
        match self {
            State::Instantiated => "Instantiated",
            State::InitializationMode => "InitializationMode",
            State::StepMode => "StepMode",
            State::Terminated => "Terminated",
            State::Fatal => "Fatal",
        }
    }

    const fn bit(self) -> u8 {
        1 << self as u8
    }
}

const I: u8 = State::Instantiated.bit();
const IM: u8 = State::InitializationMode.bit();
const SM: u8 = State::StepMode.bit();
const T: u8 = State::Terminated.bit();

/// The FMI 3.0 functions whose legality depends on the state (fmi3GetVersion and the
/// instantiate functions are always legal, fmi3FreeInstance too).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Call {
    /// fmi3SetDebugLogging.
    SetDebugLogging,
    /// fmi3Reset.
    Reset,
    /// The six FMU state functions.
    FmuState,
    /// fmi3EnterInitializationMode.
    EnterInitializationMode,
    /// fmi3ExitInitializationMode.
    ExitInitializationMode,
    /// fmi3Terminate.
    Terminate,
    /// The fmi3Get{VariableType} functions.
    Get,
    /// The fmi3Set{VariableType} functions.
    Set,
    /// fmi3DoStep.
    DoStep,
    /// fmi3GetDirectionalDerivative and fmi3GetAdjointDerivative.
    GetDerivatives,
    /// fmi3GetOutputDerivatives.
    GetOutputDerivatives,
    /// The functions of a capability the models do not declare (event mode, clocks,
    /// configuration mode, dependencies, Model Exchange, Scheduled Execution): legal in every
    /// state but fatal, they answer fmi3Error with the capability that is missing.
    Unsupported,
}

impl Call {
    /// The mask of the states the function may be called in.
    pub const fn allowed(self) -> u8 {
        match self {
            Call::SetDebugLogging | Call::Reset | Call::FmuState | Call::Get => I | IM | SM | T,
            Call::Unsupported => I | IM | SM | T,
            Call::EnterInitializationMode => I,
            Call::ExitInitializationMode => IM,
            Call::Terminate | Call::DoStep => SM,
            Call::Set => I | IM | SM,
            Call::GetDerivatives => IM | SM | T,
            Call::GetOutputDerivatives => SM | T,
        }
    }

    /// Whether the function may be called in `state`.
    pub const fn is_allowed_in(self, state: State) -> bool {
        self.allowed() & state.bit() != 0
    }
}

/// FMI 3.0 Co-Simulation: the table of [`Call`], errors to Terminated.
pub struct Rules;

impl Interface for Rules {
    type Call = Call;
    const MAGIC: u64 = 0x464c_5841_524d_3349; // "FLXARM3I"
    const FMU_STATE: Call = Call::FmuState;
    const ERROR_STATE: MachineState = MachineState::Terminated;
    fn allowed(call: Call, machine: MachineState) -> bool {
        call.is_allowed_in(State::of(machine))
    }
    fn state_name(machine: MachineState) -> &'static str {
        State::of(machine).name()
    }
    fn reference(ty: Fmi2Type, vr: u32) -> u32 {
        value_reference(ty, vr)
    }
    fn type_name(ty: Fmi2Type) -> &'static str {
        type_name(ty)
    }
}

/// Every FMI 3.0 function of the official header fmi3Functions.h: what an FMU of this project
/// exports (importers bind them all; the ones of capabilities not declared answer fmi3Error).
pub const ENTRY_POINTS: &[&str] = &[
    "fmi3GetVersion",
    "fmi3SetDebugLogging",
    "fmi3InstantiateModelExchange",
    "fmi3InstantiateCoSimulation",
    "fmi3InstantiateScheduledExecution",
    "fmi3FreeInstance",
    "fmi3EnterInitializationMode",
    "fmi3ExitInitializationMode",
    "fmi3EnterEventMode",
    "fmi3Terminate",
    "fmi3Reset",
    "fmi3GetFloat32",
    "fmi3GetFloat64",
    "fmi3GetInt8",
    "fmi3GetUInt8",
    "fmi3GetInt16",
    "fmi3GetUInt16",
    "fmi3GetInt32",
    "fmi3GetUInt32",
    "fmi3GetInt64",
    "fmi3GetUInt64",
    "fmi3GetBoolean",
    "fmi3GetString",
    "fmi3GetBinary",
    "fmi3GetClock",
    "fmi3SetFloat32",
    "fmi3SetFloat64",
    "fmi3SetInt8",
    "fmi3SetUInt8",
    "fmi3SetInt16",
    "fmi3SetUInt16",
    "fmi3SetInt32",
    "fmi3SetUInt32",
    "fmi3SetInt64",
    "fmi3SetUInt64",
    "fmi3SetBoolean",
    "fmi3SetString",
    "fmi3SetBinary",
    "fmi3SetClock",
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetVariableDependencies",
    "fmi3GetFMUState",
    "fmi3SetFMUState",
    "fmi3FreeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState",
    "fmi3GetDirectionalDerivative",
    "fmi3GetAdjointDerivative",
    "fmi3EnterConfigurationMode",
    "fmi3ExitConfigurationMode",
    "fmi3GetIntervalDecimal",
    "fmi3GetIntervalFraction",
    "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction",
    "fmi3SetIntervalDecimal",
    "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction",
    "fmi3EvaluateDiscreteStates",
    "fmi3UpdateDiscreteStates",
    "fmi3EnterContinuousTimeMode",
    "fmi3CompletedIntegratorStep",
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfContinuousStates",
    "fmi3EnterStepMode",
    "fmi3GetOutputDerivatives",
    "fmi3DoStep",
    "fmi3ActivateModelPartition",
];

/// fmi3Boolean: a C `bool` where fmi2Boolean is an int; the same model methods. (FMI 3.0's
/// Float64, Int32 and String elements are FMI 2.0's Real, Integer and String ones.)
pub struct Boolean;

impl FmiType for Boolean {
    const TYPE: Fmi2Type = Fmi2Type::Boolean;
    type C = bool;
    type Value = bool;
    fn model_get<M: FmuModel>(m: &mut M, vr: u32) -> ModelResult<bool> {
        m.get_boolean(vr)
    }
    fn model_set<M: FmuModel>(m: &mut M, vr: u32, v: bool) -> ModelResult<()> {
        m.set_boolean(vr, v)
    }
    fn as_number(_: &bool) -> Option<f64> {
        None
    }
    fn encode(v: bool, _: &mut Vec<CString>) -> bool {
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The table of FMI 3.0.2 sections 2.3 and 4.2 for a Co-Simulation FMU without event mode
    /// (the "allowed function calls" of each state), one column per state in the order
    /// Instantiated, InitializationMode, StepMode, Terminated, Fatal.
    #[test]
    fn every_mask_is_the_row_of_the_standards_states() {
        const STATES: [State; 5] = [
            State::Instantiated,
            State::InitializationMode,
            State::StepMode,
            State::Terminated,
            State::Fatal,
        ];
        #[rustfmt::skip]
        let rows: [(Call, &str); 12] = [
            //                                I  IM SM T  F
            (Call::SetDebugLogging,         "x  x  x  x  ."),
            (Call::Reset,                   "x  x  x  x  ."),
            (Call::FmuState,                "x  x  x  x  ."),
            (Call::EnterInitializationMode, "x  .  .  .  ."),
            (Call::ExitInitializationMode,  ".  x  .  .  ."),
            (Call::Terminate,               ".  .  x  .  ."),
            (Call::Get,                     "x  x  x  x  ."),
            (Call::Set,                     "x  x  x  .  ."),
            (Call::DoStep,                  ".  .  x  .  ."),
            (Call::GetDerivatives,          ".  x  x  x  ."),
            (Call::GetOutputDerivatives,    ".  .  x  x  ."),
            (Call::Unsupported,             "x  x  x  x  ."),
        ];
        for (call, row) in rows {
            let marks: Vec<&str> = row.split_whitespace().collect();
            assert_eq!(marks.len(), STATES.len());
            for (state, mark) in STATES.iter().zip(marks) {
                assert_eq!(
                    call.is_allowed_in(*state),
                    mark == "x",
                    "{call:?} in {}",
                    state.name()
                );
            }
        }
    }

    #[test]
    fn an_error_leads_to_terminated_and_the_step_states_read_as_the_standard_names_them() {
        assert_eq!(State::of(Rules::ERROR_STATE), State::Terminated);
        assert_eq!(State::of(MachineState::Error), State::Terminated);
        assert_eq!(State::of(MachineState::StepComplete), State::StepMode);
        assert_eq!(Rules::state_name(MachineState::StepComplete), "StepMode");
    }

    /// FMI 2.0 and 3.0 share the status codes the dispatch path returns for both.
    #[test]
    fn the_status_codes_of_both_versions_are_the_same_numbers() {
        use crate::sys::*;
        use sys::*;
        assert_eq!(fmi3Status_fmi3OK, fmi2Status_fmi2OK);
        assert_eq!(fmi3Status_fmi3Warning, fmi2Status_fmi2Warning);
        assert_eq!(fmi3Status_fmi3Discard, fmi2Status_fmi2Discard);
        assert_eq!(fmi3Status_fmi3Error, fmi2Status_fmi2Error);
        assert_eq!(fmi3Status_fmi3Fatal, fmi2Status_fmi2Fatal);
    }
}
