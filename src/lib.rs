//! Core library of the rigid-flexible arm co-simulation project.
// Numeric code here indexes several parallel per-joint and per-mode arrays with one index.
#![allow(clippy::needless_range_loop)]
pub mod arm;
pub mod closed_loop;
pub mod control;
pub mod fmi2;
pub mod generated;
