//! The rig emulator: the arm behind the rig slave library, so that the rig variant of a
//! system runs without the rig. The model is the plant FMU's own adapter
//! (`rigid_flexible_arm::adapter::ArmFmu`, driven through the `FmuModel` trait exactly as the
//! FMI layer drives it), so that in NRT the rig variant's results equal the simulation's bit
//! for bit.
//!
//! - `description`: the emulator's .dcpx, derived from the plant's variable table: the
//!   plant's inputs, outputs and parameters under their names (`dcp_vr` maps value
//!   references), torque inputs clamped to `torque_limit`.
//! - `sensors`: what a rig measures instead of exact states: encoder angles quantised to a
//!   resolution, strains with seeded Gaussian noise (off unless asked for).
//! - `emulator`: the loop that serves masters one after another, with fault injection (loss,
//!   duplication, reordering, delay spikes, silence, restart).

#![deny(missing_docs)]

pub mod description;
pub mod emulator;
/// The rig-like measurements live in the physics crate (the robustness study uses them too).
pub use flexarm::sensors;

pub use emulator::{Emulator, EmulatorConfig, Summary};
