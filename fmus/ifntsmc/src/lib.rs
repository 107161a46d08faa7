//! IFNTSMC.fmu: the controller of `flexarm::control` as an FMI 2.0 Co-Simulation slave.
//! Variables: modelDescription/IFNTSMC.xml. Packed by `cargo run --release -p fmu-pack`.

flexarm::export_fmi2!(flexarm::control::fmu::ControllerFmu);
