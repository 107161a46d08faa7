//! `flexarm-cosim robust` end to end at a small size: the report has one section per regime with
//! the tuned gains, a summary row per method, the paired comparisons and the ordering verdicts;
//! the per-scenario table has a row per regime, method and held-out scenario; the box plots are
//! drawn; and bad sizes are refused naming the option.

use std::path::PathBuf;
use std::process::Command;

fn robust(out: &PathBuf, extra: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_flexarm-cosim"))
        .args(["robust", "--jobs", "2", "--out-dir"])
        .arg(out)
        .args(extra)
        .output()
        .unwrap()
}

#[test]
fn robust_writes_the_report_the_table_and_the_box_plots() {
    let out = std::env::temp_dir().join(format!("flexarm-robust-{}", std::process::id()));
    let o = robust(&out, &["--train", "1", "--test", "4"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let report = std::fs::read_to_string(out.join("robust.md")).unwrap();
    assert_eq!(report.matches("## Torque limit").count(), 2, "{report}");
    for needle in [
        "0.48 N m",
        "5 N m",
        "kq21 = ",
        "Grid searches ended:",
        "| SMC | ",
        "| NTSMC | ",
        "| FNTSMC | ",
        "| IFNTSMC | ",
        "| IFNTSMC - FNTSMC |",
        "| FNTSMC - SMC |",
        "The paper's ordering IFNTSMC > FNTSMC > SMC",
    ] {
        assert!(report.contains(needle), "no {needle:?}:\n{report}");
    }
    // each verdict line is one of the three outcomes
    let verdicts: Vec<&str> = report.lines().filter(|l| l.starts_with("- ")).collect();
    assert_eq!(verdicts.len(), 6, "{report}");
    for v in verdicts {
        assert!(
            v.contains(": holds (") || v.contains(": does NOT hold (") || v.contains(": undecided"),
            "{v}"
        );
    }
    let table = std::fs::read_to_string(out.join("robust.csv")).unwrap();
    assert_eq!(table.lines().count(), 1 + 2 * 4 * 4);
    for svg in ["robust-1.svg", "robust-2.svg"] {
        let text = std::fs::read_to_string(out.join(svg)).unwrap();
        assert!(
            text.starts_with("<svg") && text.contains("IFNTSMC"),
            "{svg}"
        );
    }
}

#[test]
fn sizes_that_cannot_give_a_statistic_are_refused() {
    let out = std::env::temp_dir().join(format!("flexarm-robust-bad-{}", std::process::id()));
    for (args, needle) in [
        (&["--train", "0"][..], "--train must be in 1..=1000"),
        (&["--test", "1"][..], "--test in 2..=100000"),
        (&["--test", "1000000000"][..], "(got 12 and 1000000000)"),
    ] {
        let o = robust(&out, args);
        assert!(!o.status.success());
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(needle), "{args:?}: {err}");
    }
    // --jobs is checked too
    let o = Command::new(env!("CARGO_BIN_EXE_flexarm-cosim"))
        .args([
            "robust",
            "--jobs",
            "0",
            "--train",
            "1",
            "--test",
            "2",
            "--out-dir",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("--jobs 0: between 1 and 256"), "{err}");
}
