//! The FMI 2.0 Co-Simulation state machine as a table (FMI 2.0.4 section 4.3.1; docs/fmi.md, "State
//! machine"): each function has one mask of the states it may be called in.

use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum MachineState {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepInProgress,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
    Fatal,
}

impl MachineState {
    pub const fn bit(self) -> u16 {
        1 << (self as u16)
    }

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
        }
    }
}

use MachineState as S;
const I: u16 = S::Instantiated.bit();
const IM: u16 = S::InitializationMode.bit();
const SC: u16 = S::StepComplete.bit();
const SIP: u16 = S::StepInProgress.bit();
const SF: u16 = S::StepFailed.bit();
const SCA: u16 = S::StepCanceled.bit();
const T: u16 = S::Terminated.bit();
const E: u16 = S::Error.bit();

/// The functions whose legality depends on the state (GetVersion, GetTypesPlatform and
/// Instantiate are always legal).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Call {
    SetDebugLogging,
    FreeInstance,
    Reset,
    FmuState,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Get,
    Set,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
}

impl Call {
    pub const fn allowed(self) -> u16 {
        match self {
            Call::SetDebugLogging => I | IM | SC | SIP | SF | SCA | T | E,
            Call::FreeInstance | Call::Reset | Call::FmuState => I | IM | SC | SF | SCA | T | E,
            Call::SetupExperiment | Call::EnterInitializationMode => I,
            Call::ExitInitializationMode => IM,
            Call::Terminate => SC | SF,
            Call::Get | Call::GetDirectionalDerivative => IM | SC | SF | SCA | T | E,
            Call::Set => I | IM | SC,
            Call::SetRealInputDerivatives => I | IM | SC,
            Call::GetRealOutputDerivatives => SC | SF | SCA | T | E,
            Call::DoStep => SC,
            Call::CancelStep => SIP,
            Call::GetStatus => SC | SIP | SF | T,
        }
    }

    pub fn is_allowed_in(self, state: MachineState) -> bool {
        self.allowed() & state.bit() != 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn error_and_fatal_states_allow_only_what_the_spec_lists() {
        assert!(Call::Reset.is_allowed_in(S::Error));
        assert!(Call::Get.is_allowed_in(S::Error));
        assert!(!Call::DoStep.is_allowed_in(S::Error));
        assert!(!Call::Set.is_allowed_in(S::Error));
        for call in [
            Call::FreeInstance,
            Call::Reset,
            Call::Get,
            Call::DoStep,
            Call::SetDebugLogging,
        ] {
            assert!(
                !call.is_allowed_in(S::Fatal),
                "{call:?} must not be legal after fmi2Fatal"
            );
        }
    }
}
