//! RigidFlexibleArm.fmu: the arm model of `flexarm::arm` as an FMI 2.0 Co-Simulation slave.
//! Variables: modelDescription/RigidFlexibleArm.xml. Packed by `cargo run --release -p fmu-pack`.

flexarm::export_fmi2!(flexarm::arm::fmu::ArmFmu);
