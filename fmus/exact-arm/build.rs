//! The variable table of this FMU, generated from its model description by fmi2-codegen
//! (the file is the one named in Cargo.toml, `[package.metadata.fmu] model-description`).
//! Project policy: every FMU declares the log categories the slave layer logs in.

fn main() {
    let policy = fmi2_codegen::Policy {
        required_log_categories: ["logStatusError", "logStatusWarning", "logCalls"]
            .map(String::from)
            .to_vec(),
    };
    fmi2_codegen::build_fmu_description("../../modelDescription/ExactArm.xml", &policy);
}
