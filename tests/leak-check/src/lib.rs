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
