//! `flexarm-cosim compare` end to end on the assembled systems (short runs): the Table 4 form,
//! every run's figures with its validity flag, the ordering verdict, the sensitivity tables and
//! the overlaid plots are written.

use std::path::PathBuf;
use std::process::Command;

#[test]
fn compare_writes_the_tables_and_the_plots() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let ssp = root.join("target/ssp");
    assert!(
        ssp.join("ifntsmc2.ssp").exists(),
        "run `cargo run --release -p fmu-pack` first"
    );
    let out = std::env::temp_dir().join(format!("flexarm-compare-{}", std::process::id()));
    let o = Command::new(env!("CARGO_BIN_EXE_flexarm-cosim"))
        .args(["compare", "--duration", "1.0", "--ssp-dir"])
        .arg(&ssp)
        .arg("--out-dir")
        .arg(&out)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let report = std::fs::read_to_string(out.join("comparison.md")).unwrap();
    for needle in [
        "| method vs smc2 | joint-2 response improvement",
        "| ifntsmc2 |",
        "25.1 % / 30.5 %",
        "13.6 % / 19.1 %",
        "Ordering ifntsmc2 > fntsmc2 > smc2",
        "Torque-limited",
        "| smc2-limited |",
        "Rig geometry",
        "SMC slope c",
        "Fuzzy output universe Y",
        "validity",
    ] {
        assert!(
            report.contains(needle),
            "comparison.md lacks {needle:?}:\n{report}"
        );
    }
    assert!(stdout.contains("comparison.md"));
    for svg in ["paper.svg", "limited.svg"] {
        let text = std::fs::read_to_string(out.join(svg)).unwrap();
        assert!(
            text.starts_with("<svg")
                && text.contains("ifntsmc2")
                && text.matches("<polyline").count() >= 20,
            "{svg}"
        );
    }
    assert!(out.join("ifntsmc1.csv").exists());
}
