//! The FMI 2.0 state machines as one table (Co-Simulation: FMI 2.0.4 section 4.3.1; Model
//! Exchange: section 3.2.3; docs/fmi.md, "State machine"): each function has one mask of the
//! states it may be called in. The two interfaces share instantiated, initializationMode,
//! terminated, error and fatal, and agree on every function in those states, so one mask per
//! function holds both tables: a Co-Simulation instance never enters eventMode or
//! continuousTimeMode, a Model Exchange instance never a step state. Which functions belong to
//! which interface is [`Call::interface`].

use crate::core::MachineState;

/// The interface a function belongs to (FMI 2.0 names both in one header).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Which {
    /// Both interfaces (the common functions, chapter 2).
    Both,
    /// Co-Simulation only (chapter 4).
    CoSimulation,
    /// Model Exchange only (chapter 3).
    ModelExchange,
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
const EM: u16 = S::EventMode.bit();
const CTM: u16 = S::ContinuousTimeMode.bit();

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
    /// fmi2SetInteger, fmi2SetBoolean, fmi2SetString.
    Set,
    /// fmi2SetReal (Model Exchange also allows it in continuousTimeMode, for continuous inputs).
    SetReal,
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
    /// fmi2EnterEventMode.
    EnterEventMode,
    /// fmi2NewDiscreteStates.
    NewDiscreteStates,
    /// fmi2EnterContinuousTimeMode.
    EnterContinuousTimeMode,
    /// fmi2CompletedIntegratorStep.
    CompletedIntegratorStep,
    /// fmi2SetTime.
    SetTime,
    /// fmi2SetContinuousStates.
    SetContinuousStates,
    /// fmi2GetEventIndicators, fmi2GetContinuousStates, fmi2GetDerivatives.
    GetStates,
    /// fmi2GetNominalsOfContinuousStates.
    GetNominals,
}

impl Call {
    /// The mask of the states the function may be called in.
    pub const fn allowed(self) -> u16 {
        match self {
            Call::SetDebugLogging => I | IM | SC | SIP | SF | SCA | T | E | EM | CTM,
            Call::FreeInstance | Call::Reset | Call::FmuState => {
                I | IM | SC | SF | SCA | T | E | EM | CTM
            }
            Call::SetupExperiment | Call::EnterInitializationMode => I,
            Call::ExitInitializationMode => IM,
            Call::Terminate => SC | SF | EM | CTM,
            Call::Get | Call::GetDirectionalDerivative => IM | SC | SF | SCA | T | E | EM | CTM,
            Call::Set => I | IM | SC | EM,
            Call::SetReal => I | IM | SC | EM | CTM,
            Call::SetRealInputDerivatives => I | IM | SC,
            Call::GetRealOutputDerivatives => SC | SF | SCA | T | E,
            Call::DoStep => SC,
            Call::CancelStep => SIP,
            Call::GetStatus => SC | SIP | SF | T,
            Call::EnterEventMode => EM | CTM,
            Call::NewDiscreteStates | Call::EnterContinuousTimeMode => EM,
            // SetTime in eventMode is only for a pure discrete-time FMU (condition 8 of the
            // table), which a model with Model Exchange here is not: it has states.
            Call::CompletedIntegratorStep | Call::SetTime | Call::SetContinuousStates => CTM,
            Call::GetStates => IM | EM | CTM | T | E,
            Call::GetNominals => I | IM | EM | CTM | T | E,
        }
    }

    /// The interface the function belongs to: an instance of the other one refuses it.
    pub const fn interface(self) -> Which {
        match self {
            Call::SetRealInputDerivatives
            | Call::GetRealOutputDerivatives
            | Call::DoStep
            | Call::CancelStep
            | Call::GetStatus => Which::CoSimulation,
            Call::EnterEventMode
            | Call::NewDiscreteStates
            | Call::EnterContinuousTimeMode
            | Call::CompletedIntegratorStep
            | Call::SetTime
            | Call::SetContinuousStates
            | Call::GetStates
            | Call::GetNominals => Which::ModelExchange,
            _ => Which::Both,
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
        let rows: [(Call, &str); 17] = [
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
            (Call::SetReal,                   "x  x  x  .   .  .   .  .  ."),
            (Call::GetDirectionalDerivative,  ".  x  x  .   x  x   x  x  ."),
            (Call::SetRealInputDerivatives,   "x  x  x  .   .  .   .  .  ."),
            (Call::GetRealOutputDerivatives,  ".  .  x  .   x  x   x  x  ."),
            (Call::DoStep,                    ".  .  x  .   .  .   .  .  ."),
            (Call::CancelStep,                ".  .  .  x   .  .   .  .  ."),
            (Call::GetStatus,                 ".  .  x  x   x  .   x  .  ."),
        ];
        assert_rows(&STATES, &rows);
    }

    /// Each row's marks ("x" = may be called) against the masks, one column per state.
    fn assert_rows(states: &[MachineState], rows: &[(Call, &str)]) {
        for &(call, row) in rows {
            let marks: Vec<&str> = row.split_whitespace().collect();
            assert_eq!(marks.len(), states.len(), "{call:?}: row {row:?}");
            for (state, mark) in states.iter().zip(marks) {
                assert_eq!(
                    call.is_allowed_in(*state),
                    mark == "x",
                    "{call:?} in {}: the standard's table says {mark:?}",
                    state.name()
                );
            }
        }
    }

    /// The table of FMI 2.0.4 section 3.2.3 (Model Exchange), row by row, columns
    /// instantiated, Initialization Mode, Event Mode, Continuous-Time Mode, terminated, error,
    /// fatal. A numbered condition of the standard's table is "x" here when the layer checks
    /// the condition per variable (`Instance::check_settable`): 1, 3, 4 and 5 for the setters,
    /// 2 and 7 for the getters; condition 8 (fmi2SetTime in Event Mode, for a pure
    /// discrete-time FMU) is "." since a model with Model Exchange here has states. The
    /// Co-Simulation functions are refused by a Model Exchange instance (`interface`).
    #[test]
    fn every_mask_is_the_row_of_the_model_exchange_table() {
        const STATES: [MachineState; 7] = [
            S::Instantiated,
            S::InitializationMode,
            S::EventMode,
            S::ContinuousTimeMode,
            S::Terminated,
            S::Error,
            S::Fatal,
        ];
        #[rustfmt::skip]
        let rows: [(Call, &str); 21] = [
            //                                  I  IM EM CTM T  E  F
            (Call::SetDebugLogging,           "x  x  x  x   x  x  ."),
            (Call::FreeInstance,              "x  x  x  x   x  x  ."),
            (Call::Reset,                     "x  x  x  x   x  x  ."),
            (Call::FmuState,                  "x  x  x  x   x  x  ."),
            (Call::SetupExperiment,           "x  .  .  .   .  .  ."),
            (Call::EnterInitializationMode,   "x  .  .  .   .  .  ."),
            (Call::ExitInitializationMode,    ".  x  .  .   .  .  ."),
            (Call::Terminate,                 ".  .  x  x   .  .  ."),
            (Call::Get,                       ".  x  x  x   x  x  ."),
            (Call::SetReal,                   "x  x  x  x   .  .  ."),
            (Call::Set,                       "x  x  x  .   .  .  ."),
            (Call::GetDirectionalDerivative,  ".  x  x  x   x  x  ."),
            (Call::EnterEventMode,            ".  .  x  x   .  .  ."),
            (Call::NewDiscreteStates,         ".  .  x  .   .  .  ."),
            (Call::EnterContinuousTimeMode,   ".  .  x  .   .  .  ."),
            (Call::CompletedIntegratorStep,   ".  .  .  x   .  .  ."),
            (Call::SetTime,                   ".  .  .  x   .  .  ."),
            (Call::SetContinuousStates,       ".  .  .  x   .  .  ."),
            (Call::GetStates,                 ".  x  x  x   x  x  ."),
            (Call::GetNominals,               "x  x  x  x   x  x  ."),
            (Call::GetStatus,                 ".  .  .  .   x  .  ."),
        ];
        // A Co-Simulation function passes the mask in terminated (GetStatus) but is refused
        // by interface: the row shows the mask.
        assert_rows(&STATES, &rows);
        assert_eq!(Call::GetStatus.interface(), Which::CoSimulation);
        // The Model Exchange functions are never legal in a Co-Simulation state, and the
        // reverse: the shared mask cannot let one interface's call through the other's states.
        for call in [
            Call::EnterEventMode,
            Call::NewDiscreteStates,
            Call::EnterContinuousTimeMode,
            Call::CompletedIntegratorStep,
            Call::SetTime,
            Call::SetContinuousStates,
        ] {
            assert_eq!(call.interface(), Which::ModelExchange);
            for state in [
                S::StepComplete,
                S::StepInProgress,
                S::StepFailed,
                S::StepCanceled,
            ] {
                assert!(!call.is_allowed_in(state), "{call:?} in {}", state.name());
            }
        }
        for call in [Call::DoStep, Call::CancelStep] {
            assert_eq!(call.interface(), Which::CoSimulation);
            for state in [S::EventMode, S::ContinuousTimeMode] {
                assert!(!call.is_allowed_in(state), "{call:?} in {}", state.name());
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
            (S::EventMode, "eventMode"),
            (S::ContinuousTimeMode, "continuousTimeMode"),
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
