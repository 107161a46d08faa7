//! The IFNTSMC controller of the paper and its baselines (docs/controller.md):
//! output redefinition, input-output form from a nominal model, sliding surfaces, the
//! non-singular law, PD stabilisation of the flexible dynamics, fuzzy compensator with fixed or
//! variable universes, torque limits, and the stability checks. Nothing here knows about FMI;
//! fmus/ifntsmc adapts it to the slave layer.

pub mod fuzzy;
pub mod io_form;
pub mod law;
pub mod params;
pub mod stability;
pub mod surface;

pub use law::{ControlInputs, ControlOutput, Controller, Memory};
pub use params::{ControllerParams, FuzzyParams, Method, Switching};
