//! The FMI 2.0 conformance suite of this layer, reusable by every FMU built on it, and the
//! harness it runs on (feature `conformance`, tests only).
//!
//! An FMU's test file calls [`suite::run_all`] with its entry points and its generated
//! variable table; the suite derives what to probe from the table (a fixed parameter, a
//! tunable one, an input, an output, a calculated parameter, min/max bounds), so it needs no
//! knowledge of the model. The layer's own tests run it against a tiny test model.

pub mod fmi3;
mod harness;
pub mod model_exchange;
pub mod suite;

pub use harness::*;
