//! The engine on modelica/Reference-FMUs (interop/reference-fmus): every Co-Simulation FMU,
//! FMI 2.0 and 3.0, through `flexarm-cosim simulate X.fmu` against fmpy. The repository does
//! not vendor Reference-FMUs: with REFERENCE_FMUS_SRC unset the test says so and passes without
//! running anything; with it set, the FMUs must have been built by
//! `REFERENCE_FMUS_SRC=... bash interop/reference-fmus/run.sh`, and every row of the table
//! must agree on every output (docs/reference-fmus.md: 14 of 14).

use std::path::Path;
use std::process::Command;

#[test]
fn every_reference_fmu_runs_as_fmpy_runs_it() {
    let Some(src) = std::env::var_os("REFERENCE_FMUS_SRC") else {
        eprintln!(
            "skipped: REFERENCE_FMUS_SRC is not set (a modelica/Reference-FMUs source tree; `REFERENCE_FMUS_SRC=... bash interop/reference-fmus/run.sh` builds the FMUs and prints the table)"
        );
        return;
    };
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let built = root.join("target/reference-fmus");
    for v in [
        "build2/fmus/BouncingBall.fmu",
        "build3/fmus/BouncingBall.fmu",
    ] {
        assert!(
            built.join(v).exists(),
            "{} is missing: run `REFERENCE_FMUS_SRC={} bash interop/reference-fmus/run.sh` first",
            built.join(v).display(),
            Path::new(&src).display()
        );
    }
    let out = Command::new(root.join(".venv/bin/python"))
        .arg(root.join("interop/reference-fmus/compare.py"))
        .args([built.join("build2/fmus"), built.join("build3/fmus")])
        .arg(env!("CARGO_BIN_EXE_flexarm-cosim"))
        .output()
        .expect("the Python venv of scripts/setup.sh");
    let text = String::from_utf8_lossy(&out.stdout);
    println!("{text}");
    let rows: Vec<&str> = text
        .lines()
        .filter(|l| l.starts_with("| ") && !l.starts_with("| FMU"))
        .collect();
    assert!(rows.len() >= 14, "{text}");
    for row in rows {
        assert!(row.ends_with("| agrees |"), "{row}");
    }
    assert!(out.status.success(), "{text}");
}
