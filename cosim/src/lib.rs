//! The project's studies over the co-simulation engine (`cosim-engine`), as functions from a
//! typed config to a typed report: the paper's comparison (`compare`, with `metrics` and
//! `plots`), the truth-model and robustness studies (`truth`, `robust`, with `scenario` and
//! `tuning`), and the parameter sweep (`sweep`, `shard`). The binary `flexarm-cosim`
//! (src/main.rs, src/cli/) is the command line over them: it owns the arguments and the files;
//! tests drive the same functions directly.

#![deny(missing_docs)]

pub mod compare;
pub mod metrics;
pub mod model_error;
pub mod parallel;
pub mod plots;
pub mod robust;
pub mod scenario;
pub mod shard;
pub mod sweep;
pub mod truth;
pub mod tuning;
