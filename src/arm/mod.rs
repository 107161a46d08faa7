//! The rigid-flexible two-link arm: parameters, clamped-mass modes, modal integrals, equations
//! of motion, time integration and validity domain (docs/model.md).
//! Nothing here knows about FMI; fmus/rigid-flexible-arm adapts it to the slave layer.

pub mod dynamics;
pub mod exact;
pub mod integrals;
pub mod modes;
pub mod params;
mod quadrature;
pub mod simulator;
pub mod validity;

pub use dynamics::{ArmModel, ArmState, DOF, GMat, GVec};
pub use params::{ArmParams, MAX_MODES, ParamError};
pub use simulator::{ArmRun, StepError, StepLimits};
