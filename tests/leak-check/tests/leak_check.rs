//! valgrind over instantiate/step/state/free cycles of the release FMU libraries (1000 for the
//! plant, 300 more through its FMI 3.0 and 300 through its Model Exchange entry points, 100 for
//! the controller, whose initialisation runs the closed-loop linearisation, 20
//! for RigProxy against the release rig emulator: connection, heartbeat thread, DCP steps,
//! stop and deregister): no definitely or indirectly lost bytes, no invalid access. Needs
//! valgrind and the release libraries (`cargo run --release -p fmu-pack`, `cargo build
//! --release -p rig-emulator`); the README's test command has both. (A Vec forgotten in the
//! proxy's Link::open, put in by hand, fails it: 20 000 bytes in 20 blocks definitely lost.)

use std::process::Command;

fn cycles_lose_nothing_under_valgrind(lib_name: &str, guid: &str, cycles: usize) {
    cycles_lose_nothing_under_valgrind_with(lib_name, guid, cycles, &[]);
}

fn cycles_lose_nothing_under_valgrind_with(
    lib_name: &str,
    guid: &str,
    cycles: usize,
    extra: &[String],
) {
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
        .args(extra)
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
        &fmu_leak_check::guid("RigidFlexibleArm"),
        1000,
    );
}

/// The same through the FMI 3.0 entry points of the same library.
#[test]
fn plant_fmi3_cycles_lose_nothing_under_valgrind() {
    cycles_lose_nothing_under_valgrind_with(
        "rigid_flexible_arm",
        &fmu_leak_check::guid("RigidFlexibleArm"),
        300,
        &["--fmi3".to_string()],
    );
}

/// The same through the FMI 2.0 Model Exchange entry points of the same library.
#[test]
fn plant_model_exchange_cycles_lose_nothing_under_valgrind() {
    let md = fmu_leak_check::description("RigidFlexibleArm");
    cycles_lose_nothing_under_valgrind_with(
        "rigid_flexible_arm",
        &md.guid,
        300,
        &["--me".to_string(), md.derivatives.len().to_string()],
    );
}

/// The exact plant: FMI 2.0 and FMI 3.0 Co-Simulation, FMI 2.0 Model Exchange.
#[test]
fn exact_plant_cycles_lose_nothing_under_valgrind() {
    let md = fmu_leak_check::description("ExactArm");
    cycles_lose_nothing_under_valgrind("exact_arm", &md.guid, 200);
    cycles_lose_nothing_under_valgrind_with("exact_arm", &md.guid, 100, &["--fmi3".to_string()]);
    cycles_lose_nothing_under_valgrind_with(
        "exact_arm",
        &md.guid,
        100,
        &["--me".to_string(), md.derivatives.len().to_string()],
    );
}

#[test]
fn controller_fmi3_cycles_lose_nothing_under_valgrind() {
    cycles_lose_nothing_under_valgrind_with(
        "ifntsmc",
        &fmu_leak_check::guid("IFNTSMC"),
        50,
        &["--fmi3".to_string()],
    );
}

#[test]
fn controller_cycles_lose_nothing_under_valgrind() {
    cycles_lose_nothing_under_valgrind("ifntsmc", &fmu_leak_check::guid("IFNTSMC"), 100);
}

#[test]
fn rig_proxy_cycles_against_the_emulator_lose_nothing_under_valgrind() {
    // the release emulator (scripts/test.sh builds it), serving the cycles one after another
    let emulator = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../target/release/rig-emulator");
    assert!(
        emulator.exists(),
        "{} is missing: run `cargo build --release -p rig-emulator` first",
        emulator.display()
    );
    let cycles = 20;
    let mut emu = Command::new(&emulator)
        .args(["--port", "0", "--max-seconds", "600"])
        .args(["--max-runs", &cycles.to_string()])
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = String::new();
    std::io::BufRead::read_line(
        &mut std::io::BufReader::new(emu.stdout.as_mut().unwrap()),
        &mut first,
    )
    .unwrap();
    let port = first.trim().rsplit(':').next().unwrap().to_string();
    let extra = [
        "--rig".to_string(),
        port,
        fmu_leak_check::vr("RigProxy", "rig_port").to_string(),
        fmu_leak_check::vr("RigProxy", "rig_reply_timeout").to_string(),
    ];
    let run = std::panic::catch_unwind(|| {
        cycles_lose_nothing_under_valgrind_with(
            "rig_proxy",
            &fmu_leak_check::guid("RigProxy"),
            cycles,
            &extra,
        )
    });
    let _ = emu.kill();
    let _ = emu.wait();
    if let Err(e) = run {
        std::panic::resume_unwind(e);
    }
}
