//! The core every interface shares, with no C and no FMI version in it: one instance (state
//! variable, clock, logger, model, and every check of a call's arguments), the FMU state's
//! serialised form, and the four value types a model exchanges. Its faults are structured
//! ([`Fault`]): an unknown or refused value reference is kept as the model's reference and type,
//! and the front end that reports it words it in its version's terms (`dispatch::Interface`).

pub(crate) mod continuous_time;
pub(crate) mod fmu_state;
pub(crate) mod instance;
mod machine;
pub mod value_type;

pub use instance::{CallResult, Fault, Instance, Serves, Snapshot};
pub use machine::MachineState;
