//! A generic slave layer, written once for every FMU of the project: FMI 2.0 Co-Simulation
//! (FMI 2.0.4, chapters 2 and 4), FMI 2.0 Model Exchange (chapter 3) and FMI 3.0
//! Co-Simulation (FMI 3.0.2 chapters 2 and 4) from one model trait; the project's notes are in
//! docs/fmi.md. A model implements [`FmuModel`] against the variable table that `fmi2-codegen`
//! generates from its modelDescription.xml, and [`ContinuousModel`] when it exposes its
//! continuous states; its cdylib calls [`export_fmi2!`], [`export_fmi3!`] and, for Model
//! Exchange, [`export_fmi2_me!`]. Nothing here knows what the model simulates.
//!
//! The layers, each using only those below it:
//! - `core`: one instance (state variable, clock, logger, model, every argument check), the FMU
//!   state's serialised form, the value types; structured faults, no C, no FMI version;
//! - `dispatch`: the handle, the one call path (handle checks, state table, panic guard, call
//!   trace, a fault worded in the interface's terms), and the functions both versions share;
//! - `fmi2` and `fmi3`, side by side: each interface's state table, value references and the
//!   bodies of its own entry points, and the macro that exports them.
//!
//! A model author needs only what is public here: the model traits ([`model`]), the generated
//! table's types ([`description`]), the logger ([`logger`]), the C types ([`sys`],
//! [`fmi3::sys`]) and the macros. The macros reach the front ends through one hidden module.
//!
//! All `unsafe` code of the project's slave side lives in this crate (`dispatch`, the front
//! ends, `logger`), each block with the reason it is sound (`clippy::undocumented_unsafe_blocks`
//! is denied).
#![deny(missing_docs)]

mod core;
pub mod description;
mod dispatch;
pub mod fmi2;
pub mod fmi3;
pub mod logger;
pub mod model;

#[allow(missing_docs)] // bindgen's output: the types of the official headers, as named there
pub mod sys;

pub use core::fmu_state::FORMAT_VERSION as FMU_STATE_FORMAT_VERSION;
pub use core::instance::{TIME_TOLERANCE, fresh_model};
pub use description::ModelDescription;
pub use fmi2::{ENTRY_POINTS, MODEL_EXCHANGE_ENTRY_POINTS};
pub use logger::Logger;
pub use model::{ContinuousModel, FmuModel, ModelResult, StepOutcome, ValueError};

/// What the export macros expand to, and the layer's own tests reach: the front ends' entry
/// bodies, the shared dispatch, the value types. Not an API: its names change with the layer.
#[doc(hidden)]
pub mod __private {
    pub use crate::core::value_type;
    pub use crate::core::{Instance, Snapshot};

    /// The handle and the functions both interfaces share.
    pub mod dispatch {
        pub use crate::dispatch::*;
    }

    /// The FMI 2.0 front end.
    pub mod fmi2 {
        pub use crate::dispatch::*;
        pub use crate::fmi2::entry::*;
        pub use crate::fmi2::model_exchange;
        pub use crate::fmi2::status_kind::{get_status, status};
        pub use crate::fmi2::values::{get, set};
        pub use crate::fmi2::{Call, Rules, Which};
    }

    /// The FMI 3.0 front end.
    pub mod fmi3 {
        pub use crate::fmi3::entry::*;
        pub use crate::fmi3::{Boolean, Call, Rules, State};
    }
}

#[cfg(test)]
mod tests {
    use crate::dispatch::Interface;

    /// A handle of one interface passed to the other's functions is refused by its magic.
    #[test]
    fn the_interfaces_handles_have_different_magics() {
        assert_ne!(crate::fmi3::Rules::MAGIC, crate::fmi2::Rules::MAGIC);
    }
}
