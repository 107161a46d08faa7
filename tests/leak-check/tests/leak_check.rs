//! valgrind over instantiate/step/state/free cycles of the release FMU libraries (1000 for the
//! plant, 100 for the controller, whose initialisation runs the closed-loop linearisation): no
//! definitely or indirectly lost bytes, no invalid access. Needs valgrind and the release
//! libraries (`cargo run --release -p fmu-pack`); the README's test command has both.

use std::process::Command;

fn cycles_lose_nothing_under_valgrind(lib_name: &str, guid: &str, cycles: usize) {
    let lib = fmu_leak_check::release_library(lib_name);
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
        .arg(guid)
        .arg(cycles.to_string())
        .output()
        .expect("valgrind must be installed (apt-get install valgrind)");
    let stderr = String::from_utf8_lossy(&out.stderr);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "valgrind found problems ({}):\n{stderr}",
        out.status
    );
    assert!(
        stdout.contains(&format!("{cycles} cycles done")),
        "{stdout}\n{stderr}"
    );
}

#[test]
fn plant_cycles_lose_nothing_under_valgrind() {
    cycles_lose_nothing_under_valgrind(
        "rigid_flexible_arm",
        rigid_flexible_arm::description::GUID,
        1000,
    );
}

#[test]
fn controller_cycles_lose_nothing_under_valgrind() {
    cycles_lose_nothing_under_valgrind("ifntsmc", ifntsmc::description::GUID, 100);
}
