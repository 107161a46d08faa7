//! RigidFlexibleArm.fmu: the arm model of `flexarm::arm` as an FMI 2.0 Co-Simulation slave, an
//! FMI 2.0 Model Exchange model (the importer integrates its states) and an FMI 3.0
//! Co-Simulation slave, from one library.
//! Variables: modelDescription/RigidFlexibleArm.xml (its table is generated into
//! `description`). `adapter` says what each variable means; everything else is the layer's.
//! Packed by `cargo run --release -p fmu-pack`.

#![deny(missing_docs)]

pub mod adapter;

/// The variable table generated from modelDescription/RigidFlexibleArm.xml.
pub mod description {
    include!(concat!(env!("OUT_DIR"), "/model_description.rs"));
}

fmi_slave::export_fmi2!(adapter::ArmFmu);
fmi_slave::export_fmi2_me!(adapter::ArmFmu);
fmi_slave::export_fmi3!(adapter::ArmFmu);
