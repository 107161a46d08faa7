//! ExactArm.fmu: the arm of `flexarm::arm::exact` (link 2 an inextensible elastica of any
//! deflection) behind the plant's interface, as FMI 2.0 and FMI 3.0 Co-Simulation slaves and an FMI
//! 2.0 Model Exchange model, from one library. Variables: modelDescription/ExactArm.xml (generated from the plant's by
//! scripts/gen-exactarm-xml.py; its table is generated into `description`). `adapter` says what
//! each variable means; everything else is the layer's. Packed by `cargo run --release -p fmu-pack`.

#![deny(missing_docs)]

pub mod adapter;

/// The variable table generated from modelDescription/ExactArm.xml.
pub mod description {
    include!(concat!(env!("OUT_DIR"), "/model_description.rs"));
}

fmi_slave::export_fmi2!(adapter::ExactArmFmu);
fmi_slave::export_fmi2_me!(adapter::ExactArmFmu);
fmi_slave::export_fmi3!(adapter::ExactArmFmu);
