//! Tiny.fmu: the slave layer's test model (an integrator with one variable of each kind,
//! `model`) packed as an FMU, for importers' tests: the co-simulation engine's own tests run it
//! instead of the arm. `cargo run --release -p fmu-pack` writes `target/test-fmu/Tiny.fmu`
//! (FMI 2.0, Co-Simulation and Model Exchange) and `target/test-fmu3/Tiny.fmu` (FMI 3.0
//! Co-Simulation) from `crates/tiny-fmu/Tiny.xml`, apart from the project's own FMUs.

#![deny(missing_docs)]

#[allow(missing_docs)]
mod model;

pub use model::Tiny;

fmi_slave::export_fmi2!(Tiny);
fmi_slave::export_fmi2_me!(Tiny);
fmi_slave::export_fmi3!(Tiny);
