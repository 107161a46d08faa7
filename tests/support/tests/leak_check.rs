//! valgrind over 1000 instantiate/step/state/free cycles of the release RigidFlexibleArm
//! library: no definitely or indirectly lost bytes, no invalid access. Needs valgrind and the
//! release library (`cargo run --release -p fmu-pack`); the README's test command has both.

use std::path::PathBuf;
use std::process::Command;

#[test]
fn thousand_cycles_lose_nothing_under_valgrind() {
    let lib = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../target/release/librigid_flexible_arm.so");
    assert!(
        lib.exists(),
        "{} is missing: run `cargo run --release -p fmu-pack` first",
        lib.display()
    );
    let out = Command::new("valgrind")
        .args([
            "--leak-check=full",
            "--errors-for-leak-kinds=definite,indirect",
            "--show-leak-kinds=definite,indirect",
            "--error-exitcode=99",
            "--quiet",
        ])
        .arg(env!("CARGO_BIN_EXE_fmu-cycles"))
        .arg(&lib)
        .arg(flexarm::generated::rigid_flexible_arm::GUID)
        .arg("1000")
        .output()
        .expect("valgrind must be installed (apt-get install valgrind)");
    let stderr = String::from_utf8_lossy(&out.stderr);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "valgrind found problems ({}):\n{stderr}",
        out.status
    );
    assert!(stdout.contains("1000 cycles done"), "{stdout}\n{stderr}");
}
