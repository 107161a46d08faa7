//! The release FMU libraries export the 34 FMI 2.0 common and Co-Simulation functions, the 75
//! functions of FMI 3.0's fmi3Functions.h, the plant the 10 FMI 2.0 Model Exchange functions
//! too, and nothing else (`nm -D --defined-only`, binutils): no Rust symbol, no stray C symbol such as
//! fmi-sys's `callback_log`. Needs the release libraries (`cargo run --release -p fmu-pack`).

use std::process::Command;

fn exported(lib_name: &str) -> Vec<String> {
    let lib = fmu_leak_check::release_library(lib_name);
    let out = Command::new("nm")
        .args(["-D", "--defined-only"])
        .arg(&lib)
        .output()
        .expect("nm (binutils) must be installed");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut names: Vec<String> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter_map(|l| l.split_whitespace().nth(2).map(str::to_string))
        .collect();
    names.sort();
    names
}

#[test]
fn each_fmu_library_exports_exactly_the_entry_points_of_its_interfaces() {
    let mut expected: Vec<String> = fmi_slave::ENTRY_POINTS
        .iter()
        .chain(fmi_slave::fmi3::ENTRY_POINTS)
        .map(|s| s.to_string())
        .collect();
    expected.sort();
    assert_eq!(expected.len(), 34 + 75);
    for lib in ["ifntsmc", "rig_proxy"] {
        assert_eq!(exported(lib), expected, "lib{lib}.so");
    }
    expected.extend(
        fmi_slave::MODEL_EXCHANGE_ENTRY_POINTS
            .iter()
            .map(|s| s.to_string()),
    );
    expected.sort();
    assert_eq!(expected.len(), 34 + 75 + 10);
    for lib in ["rigid_flexible_arm", "exact_arm"] {
        assert_eq!(exported(lib), expected, "lib{lib}.so");
    }
}
