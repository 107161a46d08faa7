//! The FMI 2.0 front end (FMI 2.0.4: the common functions of chapter 2, Co-Simulation of
//! chapter 4, Model Exchange of chapter 3) over the shared dispatch path: its state table
//! ([`state_table`]), the bodies of its entry points (`entry`, `values`, `status_kind`,
//! `model_exchange`) and the macros that export them (`export_fmi2!`, `export_fmi2_me!`). Value
//! references and type names are the model description's own.

use crate::core::MachineState;
use crate::description::Fmi2Type;
use crate::dispatch::Interface;

pub mod entry;
mod export;
pub mod model_exchange;
pub mod state_table;
pub mod status_kind;
pub mod values;

pub use state_table::{Call, Which};

/// FMI 2.0 (Co-Simulation and Model Exchange): the table of `state_table`, the value
/// references and type names of the model description as they are.
pub struct Rules;

impl Interface for Rules {
    type Call = Call;
    const MAGIC: u64 = 0x464c_5841_524d_494e; // "FLXARMIN"
    const FMU_STATE: Call = Call::FmuState;
    const ERROR_STATE: MachineState = MachineState::Error;
    fn allowed(call: Call, machine: MachineState) -> bool {
        call.is_allowed_in(machine)
    }
    fn state_name(machine: MachineState) -> &'static str {
        machine.name()
    }
    fn refuses(call: Call, model_exchange: bool) -> Option<&'static str> {
        match (call.interface(), model_exchange) {
            (Which::CoSimulation, true) => Some(
                "a Co-Simulation function, and this instance was instantiated for Model Exchange",
            ),
            (Which::ModelExchange, false) => Some(
                "a Model Exchange function, and this instance was instantiated for Co-Simulation",
            ),
            _ => None,
        }
    }
    fn reference(_ty: Fmi2Type, vr: u32) -> u32 {
        vr
    }
    fn type_name(ty: Fmi2Type) -> &'static str {
        ty.name()
    }
}

/// Every FMI 2.0 common and Co-Simulation function: what an FMU of this project exports and what
/// an importer (fmpy among them) binds.
pub const ENTRY_POINTS: &[&str] = &[
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

/// The ten FMI 2.0 Model Exchange functions: what an FMU whose XML declares `ModelExchange`
/// exports besides [`ENTRY_POINTS`] (`export_fmi2_me!`).
pub const MODEL_EXCHANGE_ENTRY_POINTS: &[&str] = &[
    "fmi2EnterEventMode",
    "fmi2NewDiscreteStates",
    "fmi2EnterContinuousTimeMode",
    "fmi2CompletedIntegratorStep",
    "fmi2SetTime",
    "fmi2SetContinuousStates",
    "fmi2GetEventIndicators",
    "fmi2GetContinuousStates",
    "fmi2GetDerivatives",
    "fmi2GetNominalsOfContinuousStates",
];
