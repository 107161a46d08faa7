//! A generic FMI 2.0 Co-Simulation slave layer, written once for every FMU of the project
//! (../shared/spec/fmi2-cs.md). A model implements `Fmi2Model`; its cdylib calls
//! `export_fmi2!(Model)`. Nothing here knows what the model simulates.

pub mod api;
pub mod description;
pub mod export;
pub mod fmu_state;
pub mod instance;
pub mod logger;
pub mod model;
pub mod state_machine;

pub mod sys;
pub use logger::Logger;
pub use model::{Fmi2Model, ModelResult, StepOutcome};
