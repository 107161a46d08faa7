//! The rigid-flexible two-link arm of Xu et al., Electronics 2022, 11, 1263
//! (doi:10.3390/electronics11081263) and its controllers, as plain Rust: the assumed-modes
//! arm model (`arm`), the IFNTSMC controller and its baselines (`control`), and the two in a
//! closed loop in-process (`closed_loop`). No FMI types and no `unsafe` here: the FMU
//! adapters live next to their cdylibs in `fmus/`, the FMI layer in `crates/fmi-slave`.
#![forbid(unsafe_code)]
#![deny(missing_docs)]
// Numeric code here indexes several parallel per-joint and per-mode arrays with one index.
#![allow(clippy::needless_range_loop)]
pub mod arm;
pub mod closed_loop;
pub mod control;
pub mod estimator;
pub mod sensors;
