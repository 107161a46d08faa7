//! Core library of the rigid-flexible arm co-simulation project.
pub mod arm;
pub mod fmi2;
pub mod generated;
