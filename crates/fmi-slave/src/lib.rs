//! A generic slave layer, written once for every FMU of the project: FMI 2.0 Co-Simulation
//! (FMI 2.0.4, chapters 2 and 4), FMI 2.0 Model Exchange ([`model_exchange`], chapter 3) and
//! FMI 3.0 Co-Simulation ([`fmi3`], FMI 3.0.2 chapters 2 and 4) from one model trait; the
//! project's notes are in docs/fmi.md. A model implements [`FmuModel`] against the variable
//! table that `fmi2-codegen` generates from its modelDescription.xml, and [`ContinuousModel`]
//! when it exposes its continuous states; its cdylib calls [`export_fmi2!`], [`export_fmi3!`]
//! and, for Model Exchange, [`export_fmi2_me!`]. Nothing here knows what the model simulates.
//!
//! All `unsafe` code of the project's slave side lives in this crate (`api`, `fmi3::api`,
//! `logger`), each block with the reason it is sound (`clippy::undocumented_unsafe_blocks` is
//! denied).
#![deny(missing_docs)]

pub mod api;
pub mod description;
pub mod export;
#[cfg(feature = "exports")]
pub mod exports;
pub mod fmi3;
pub mod fmu_state;
pub mod instance;
pub mod logger;
pub mod model;
pub mod model_exchange;
pub mod state_machine;
pub mod value_type;

#[cfg(feature = "conformance")]
pub mod conformance;
#[allow(missing_docs)] // bindgen's output: the types of the official headers, as named there
pub mod sys;

pub use description::ModelDescription;
pub use logger::Logger;
pub use model::{ContinuousModel, FmuModel, ModelResult, StepOutcome, ValueError};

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
