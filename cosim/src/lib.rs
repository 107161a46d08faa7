//! The co-simulation master of the project as a library: SSP systems (`ssp`, `system`), FMU
//! import with checks (`fmu_loader`, `model_info`), stepping and recording (`master`), the
//! paper's comparison (`compare`, `metrics`, `plots`) and the helper runs (`pulse`,
//! `in_process`, `tune`). The binary `flexarm-cosim` (src/main.rs) is its command line; tests and
//! other crates drive the same functions directly.

pub mod compare;
pub mod fmu_loader;
pub mod fmu_log;
pub mod in_process;
pub mod limits;
pub mod master;
pub mod metrics;
pub mod model_info;
pub mod parallel;
pub mod plots;
pub mod pulse;
pub mod recording;
pub mod robust;
pub mod simulate;
pub mod ssp;
pub mod sweep;
pub mod system;
pub mod truth;
pub mod tune;
