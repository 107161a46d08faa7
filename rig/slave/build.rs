//! Generates the C header of the slave's C ABI (src/ffi.rs) with cbindgen into OUT_DIR; the
//! test `the_checked_in_header_is_current` compares it with include/rig_slave.h, the copy
//! a rig program includes.

fn main() {
    let dir = std::env::var("CARGO_MANIFEST_DIR").expect("set by cargo");
    let out = std::path::PathBuf::from(std::env::var("OUT_DIR").expect("set by cargo"));
    println!("cargo:rerun-if-changed=src/ffi.rs");
    println!("cargo:rerun-if-changed=cbindgen.toml");
    let config = cbindgen::Config::from_file(format!("{dir}/cbindgen.toml"))
        .expect("rig/slave/cbindgen.toml");
    cbindgen::Builder::new()
        .with_config(config)
        .with_src(format!("{dir}/src/ffi.rs"))
        .generate()
        .expect("cbindgen on src/ffi.rs")
        .write_to_file(out.join("rig_slave.h"));
}
