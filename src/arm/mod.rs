//! The rigid-flexible two-link arm: parameters, clamped-mass modes, modal integrals, equations
//! of motion, time integration and validity domain (../shared/spec/plant-model.md).
//! Nothing here knows about FMI; `fmu` adapts it to the generic slave layer in `crate::fmi2`.

pub mod dynamics;
pub mod fmu;
pub mod integrals;
pub mod modes;
pub mod params;
pub mod simulator;
pub mod validity;

pub use dynamics::{ArmModel, ArmState, DOF, GMat, GVec};
pub use params::{ArmParams, MAX_MODES, ParamError};
pub use simulator::{ArmRun, StepError};
