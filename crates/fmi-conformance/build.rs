//! The harness's capturing variadic C logger (`src/logger.c`): an FMI 2.0 logger callback is
//! variadic, which stable Rust cannot define, so it is written in C and compiled here.

fn main() {
    println!("cargo::rerun-if-changed=src/logger.c");
    cc::Build::new()
        .file("src/logger.c")
        .compile("fmi2_conformance_logger");
}
