//! The project's studies and command line over the co-simulation engine (`cosim-engine`):
//! running a system (`simulate`), the paper's comparison (`compare`, `metrics`, `plots`), the
//! parameter sweep (`sweep`), the truth-model and robustness studies (`truth`, `robust`) and
//! the helper runs (`pulse`, `in_process`, `tune`). The binary `flexarm-cosim` (src/main.rs)
//! is its command line; tests drive the same functions directly.

#![deny(missing_docs)]

pub mod compare;
pub mod in_process;
pub mod metrics;
pub mod parallel;
pub mod plots;
pub mod pulse;
pub mod robust;
pub mod scenario;
pub mod shard;
pub mod simulate;
pub mod sweep;
pub mod truth;
pub mod tune;
pub mod tuning;
