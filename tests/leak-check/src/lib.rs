//! Runs `fmu-cycles` (src/bin) under valgrind (tests/leak_check.rs) and checks the exported
//! symbols (tests/exports.rs) of the release FMU libraries.

use std::path::PathBuf;

/// `target/release/lib<name>.so`, asserting that fmu-pack has built it.
pub fn release_library(name: &str) -> PathBuf {
    let lib = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join(format!("../../target/release/lib{name}.so"));
    assert!(
        lib.exists(),
        "{} is missing: run `cargo run --release -p fmu-pack` first",
        lib.display()
    );
    lib
}

/// The description of `model` (modelDescription/<model>.xml): its guid and value references,
/// read from the XML rather than from the FMU crates, whose rlibs cannot all be linked into one
/// test binary (each defines the same `#[no_mangle]` entry points).
pub fn description(model: &str) -> model_description::ModelDescription {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join(format!("../../modelDescription/{model}.xml"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    model_description::parse(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The guid of `model`.
pub fn guid(model: &str) -> String {
    description(model).guid
}

/// The value reference of `model`'s variable `name`.
pub fn vr(model: &str, name: &str) -> u32 {
    description(model)
        .variable(name)
        .unwrap_or_else(|| panic!("{model} has no variable {name}"))
        .vr
}
