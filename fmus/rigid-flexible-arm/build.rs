//! The variable table of this FMU, generated from its model description by fmi2-codegen
//! (the file is the one named in Cargo.toml, `[package.metadata.fmu] model-description`), under
//! the slave layer's policy: it declares the categories the layer logs in.

fn main() {
    fmi2_codegen::build_fmu_description(
        "../../modelDescription/RigidFlexibleArm.xml",
        &fmi2_codegen::Policy::slave_layer(&[]),
    );
}
