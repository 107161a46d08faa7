//! Compiles the FMI 2.0 logger shim (src/fmi2_logger.c).

fn main() {
    println!("cargo:rerun-if-changed=src/fmi2_logger.c");
    cc::Build::new()
        .file("src/fmi2_logger.c")
        .warnings(true)
        .extra_warnings(true)
        .compile("fmi_import_fmi2_logger");
}
