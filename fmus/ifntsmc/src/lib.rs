//! IFNTSMC.fmu: the controller of `flexarm::control` as an FMI 2.0 Co-Simulation slave.
//! Variables: modelDescription/IFNTSMC.xml (its table is generated into `description`).
//! `adapter` says what each variable means; everything else is the layer's.
//! Packed by `cargo run --release -p fmu-pack`.

#![deny(missing_docs)]

pub mod adapter;

/// The variable table generated from modelDescription/IFNTSMC.xml.
pub mod description {
    include!(concat!(env!("OUT_DIR"), "/model_description.rs"));
}

fmi_slave::export_fmi2!(adapter::ControllerFmu);
fmi_slave::export_fmi3!(adapter::ControllerFmu);
