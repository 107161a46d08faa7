//! The one state variable of an instance, for every interface the layer serves: the states
//! of FMI 2.0 (Co-Simulation, section 4.3.1, and Model Exchange, section 3.2.3), named as FMI
//! 2.0 names them. The FMI 2.0 table over them is `fmi2::state_table`; FMI 3.0 reads them
//! through its own view (`fmi3::State`).

use serde::{Deserialize, Serialize};

/// The states of FMI 2.0 section 4.3.1.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum MachineState {
    /// After fmi2Instantiate or fmi2Reset.
    Instantiated,
    /// Between fmi2EnterInitializationMode and fmi2ExitInitializationMode.
    InitializationMode,
    /// Ready for the next step.
    StepComplete,
    /// A step running asynchronously (not offered here).
    StepInProgress,
    /// A step that failed (fmi2Discard).
    StepFailed,
    /// A step canceled (not offered here).
    StepCanceled,
    /// After fmi2Terminate.
    Terminated,
    /// After fmi2Error: only reset, free, state and get calls remain.
    Error,
    /// After fmi2Fatal: only fmi2FreeInstance.
    Fatal,
    /// Model Exchange: after fmi2ExitInitializationMode or fmi2EnterEventMode.
    EventMode,
    /// Model Exchange: after fmi2EnterContinuousTimeMode, while the importer integrates.
    ContinuousTimeMode,
}

impl MachineState {
    /// The state's bit in a mask of `Call::allowed`.
    pub const fn bit(self) -> u16 {
        1 << (self as u16)
    }

    /// The standard's name of the state.
    pub fn name(self) -> &'static str {
        match self {
            MachineState::Instantiated => "instantiated",
            MachineState::InitializationMode => "initializationMode",
            MachineState::StepComplete => "stepComplete",
            MachineState::StepInProgress => "stepInProgress",
            MachineState::StepFailed => "stepFailed",
            MachineState::StepCanceled => "stepCanceled",
            MachineState::Terminated => "terminated",
            MachineState::Error => "error",
            MachineState::Fatal => "fatal",
            MachineState::EventMode => "eventMode",
            MachineState::ContinuousTimeMode => "continuousTimeMode",
        }
    }

    /// Whether only a Co-Simulation instance enters the state (the step states).
    pub fn is_co_simulation_only(self) -> bool {
        matches!(
            self,
            MachineState::StepComplete
                | MachineState::StepInProgress
                | MachineState::StepFailed
                | MachineState::StepCanceled
        )
    }

    /// Whether only a Model Exchange instance enters the state.
    pub fn is_model_exchange_only(self) -> bool {
        matches!(
            self,
            MachineState::EventMode | MachineState::ContinuousTimeMode
        )
    }
}
