//! Rust types of the official FMI 2.0.4 and FMI 3.0.2 headers (headers/, BSD-2-Clause, Modelica
//! Association), by bindgen: the fmi2*TYPE function typedefs that the export macro asserts
//! every entry point against, and the status, type and callback definitions. Only the typedef
//! header is bound, so no C function is declared or linked. (The fmi-sys crate binds the same
//! headers but also exports a `callback_log` symbol from any cdylib linking it, so an FMU
//! must not.)

use std::path::Path;

fn main() {
    println!("cargo::rerun-if-changed=headers");
    let bindings = bindgen::Builder::default()
        .header("headers/fmi2FunctionTypes.h")
        .clang_arg("-Iheaders")
        .allowlist_type("fmi2.*")
        .allowlist_var("fmi2.*")
        .derive_default(true)
        .generate()
        .expect("bindgen of the FMI 2.0 headers (libclang must be installed)");
    let out = Path::new(&std::env::var("OUT_DIR").expect("OUT_DIR")).join("fmi2_types.rs");
    bindings.write_to_file(out).expect("writable OUT_DIR");

    // FMI 3.0.2: the same, from its typedef header (which includes fmi3PlatformTypes.h).
    let bindings = bindgen::Builder::default()
        .header("headers/fmi3FunctionTypes.h")
        .clang_arg("-Iheaders")
        .allowlist_type("fmi3.*")
        .allowlist_var("fmi3.*")
        .derive_default(true)
        .generate()
        .expect("bindgen of the FMI 3.0 headers (libclang must be installed)");
    let out = Path::new(&std::env::var("OUT_DIR").expect("OUT_DIR")).join("fmi3_types.rs");
    bindings.write_to_file(out).expect("writable OUT_DIR");
}
