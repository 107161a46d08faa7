//! The variable table of this FMU, generated from its model description by fmi2-codegen.

fn main() {
    let policy = fmi2_codegen::Policy {
        required_log_categories: ["logStatusError", "logStatusWarning", "logCalls", "logRig"]
            .map(String::from)
            .to_vec(),
    };
    fmi2_codegen::build_fmu_description("../../modelDescription/RigProxy.xml", &policy);
}
