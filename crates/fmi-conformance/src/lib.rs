//! The conformance suites of the project's FMI slave layer, an importer of its own: the FMI
//! 2.0 Co-Simulation suite ([`suite`]), the FMI 2.0 Model Exchange suite ([`model_exchange`])
//! and the FMI 3.0 Co-Simulation suite ([`fmi3`]), the harness they run on (entry-point tables,
//! a checked instance wrapper per interface, a capturing variadic C logger) and the one table
//! of a library loaded with dlopen ([`LoadedFmu`]) that the leak check shares. Tests only
//! (`publish = false`): no FMU links it.
//!
//! An FMU's test file calls the suite's macro with its entry points and its generated variable
//! table; the suite derives what to probe from the table (a fixed parameter, a tunable one, an
//! input, an output, a calculated parameter, min/max bounds), so it needs no knowledge of the
//! model. The layer's own tests run it against a tiny test model. It touches only the public
//! items of `fmi-slave`.

pub mod fmi3;
mod harness;
mod loaded;
pub mod model_exchange;
pub mod suite;

pub use harness::*;
pub use loaded::LoadedFmu;
