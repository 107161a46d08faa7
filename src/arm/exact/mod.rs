//! The arm with link 2 geometrically exact (docs/exact-model.md): an inextensible
//! Euler-Bernoulli elastica of any deflection, its angle field a Ritz sum of the clamped modes'
//! slopes, beside the assumed-modes model of `dynamics`. Plain Rust, no FMI; the FMU is
//! fmus/exact-arm.

pub mod grid;
pub mod model;
pub mod run;

pub use model::{DEFAULT_NODES, ExactModel, Shape, StructuralDamping};
pub use run::ExactRun;
