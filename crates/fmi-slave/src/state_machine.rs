//! The FMI 2.0 Co-Simulation state machine as a table (FMI 2.0.4 section 4.3.1; docs/fmi.md, "State
//! machine"): each function has one mask of the states it may be called in.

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
    /// fmi2SetDebugLogging.
    SetDebugLogging,
    /// fmi2FreeInstance.
    FreeInstance,
    /// fmi2Reset.
    Reset,
    /// The six FMU state functions.
    FmuState,
    /// fmi2SetupExperiment.
    SetupExperiment,
    /// fmi2EnterInitializationMode.
    EnterInitializationMode,
    /// fmi2ExitInitializationMode.
    ExitInitializationMode,
    /// fmi2Terminate.
    Terminate,
    /// The fmi2Get* value functions.
    Get,
    /// The fmi2Set* value functions.
    Set,
    /// fmi2GetDirectionalDerivative.
    GetDirectionalDerivative,
    /// fmi2SetRealInputDerivatives.
    SetRealInputDerivatives,
    /// fmi2GetRealOutputDerivatives.
    GetRealOutputDerivatives,
    /// fmi2DoStep.
    DoStep,
    /// fmi2CancelStep.
    CancelStep,
    /// The fmi2Get*Status functions.
    GetStatus,
}

impl Call {
    /// The mask of the states the function may be called in.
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

    /// Whether the function may be called in `state`.
    pub fn is_allowed_in(self, state: MachineState) -> bool {
        self.allowed() & state.bit() != 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The table of FMI 2.0.4 section 4.3.1 (Co-Simulation), written out row by row from the
    /// standard, one column per state in the order instantiated, initializationMode,
    /// stepComplete, stepInProgress, stepFailed, stepCanceled, terminated, error, fatal ("x" =
    /// may be called). It covers the states this layer never enters too (stepInProgress,
    /// stepFailed, stepCanceled), which the conformance suite cannot reach through the C ABI.
    #[test]
    fn every_mask_is_the_row_of_the_standards_table() {
        const STATES: [MachineState; 9] = [
            S::Instantiated,
            S::InitializationMode,
            S::StepComplete,
            S::StepInProgress,
            S::StepFailed,
            S::StepCanceled,
            S::Terminated,
            S::Error,
            S::Fatal,
        ];
        #[rustfmt::skip]
        let rows: [(Call, &str); 16] = [
            //                                  I  IM SC SIP SF SCA T  E  F
            (Call::SetDebugLogging,           "x  x  x  x   x  x   x  x  ."),
            (Call::FreeInstance,              "x  x  x  .   x  x   x  x  ."),
            (Call::Reset,                     "x  x  x  .   x  x   x  x  ."),
            (Call::FmuState,                  "x  x  x  .   x  x   x  x  ."),
            (Call::SetupExperiment,           "x  .  .  .   .  .   .  .  ."),
            (Call::EnterInitializationMode,   "x  .  .  .   .  .   .  .  ."),
            (Call::ExitInitializationMode,    ".  x  .  .   .  .   .  .  ."),
            (Call::Terminate,                 ".  .  x  .   x  .   .  .  ."),
            (Call::Get,                       ".  x  x  .   x  x   x  x  ."),
            (Call::Set,                       "x  x  x  .   .  .   .  .  ."),
            (Call::GetDirectionalDerivative,  ".  x  x  .   x  x   x  x  ."),
            (Call::SetRealInputDerivatives,   "x  x  x  .   .  .   .  .  ."),
            (Call::GetRealOutputDerivatives,  ".  .  x  .   x  x   x  x  ."),
            (Call::DoStep,                    ".  .  x  .   .  .   .  .  ."),
            (Call::CancelStep,                ".  .  .  x   .  .   .  .  ."),
            (Call::GetStatus,                 ".  .  x  x   x  .   x  .  ."),
        ];
        for (call, row) in rows {
            let marks: Vec<&str> = row.split_whitespace().collect();
            assert_eq!(marks.len(), STATES.len(), "{call:?}: row {row:?}");
            for (state, mark) in STATES.iter().zip(marks) {
                assert_eq!(
                    call.is_allowed_in(*state),
                    mark == "x",
                    "{call:?} in {}: the standard's table says {mark:?}",
                    state.name()
                );
            }
        }
    }

    /// Every state has its own bit and the name the standard gives it (the name appears in the
    /// "illegal call sequence (called in state ...)" message).
    #[test]
    fn states_have_distinct_bits_and_the_standards_names() {
        let names = [
            (S::Instantiated, "instantiated"),
            (S::InitializationMode, "initializationMode"),
            (S::StepComplete, "stepComplete"),
            (S::StepInProgress, "stepInProgress"),
            (S::StepFailed, "stepFailed"),
            (S::StepCanceled, "stepCanceled"),
            (S::Terminated, "terminated"),
            (S::Error, "error"),
            (S::Fatal, "fatal"),
        ];
        let mut seen = 0u16;
        for (state, name) in names {
            assert_eq!(state.name(), name);
            let bit = state.bit();
            assert_eq!(bit.count_ones(), 1, "{name}: bit {bit:#b}");
            assert_eq!(seen & bit, 0, "{name} shares its bit");
            seen |= bit;
        }
    }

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
