//! `flexarm-cosim sweep` and `merge` end to end on a shipped system: one process, two jobs,
//! and four shards run as separate processes then merged give the same table byte for byte;
//! each case gets its own parameters; a case that fails is a row naming the error.

use std::path::{Path, PathBuf};
use std::process::Command;

fn ssp(name: &str) -> PathBuf {
    test_support::packed_ssp(name).canonicalize().unwrap()
}

fn cosim(args: &[&str]) -> (bool, String, String) {
    let r = test_support::run(env!("CARGO_BIN_EXE_flexarm-cosim"), args);
    (r.success, r.stdout, r.stderr)
}

fn write_spec(dir: &Path, extra: &str) -> PathBuf {
    std::fs::create_dir_all(dir).unwrap();
    let spec = dir.join("spec.toml");
    std::fs::write(
        &spec,
        format!(
            "system = {:?}\nstop = 0.4\nsamples = 2\nseed = 3\n[[grid]]\nname = \"controller.ks1\"\nvalues = [60.0, 80.0, 100.0]\n[[random]]\nname = \"controller.eps\"\nmin = 0.005\nmax = 0.02\n{extra}",
            ssp("smc2").display().to_string()
        ),
    )
    .unwrap();
    spec
}

fn dir(name: &str) -> PathBuf {
    Path::new(env!("CARGO_TARGET_TMPDIR")).join(name)
}

#[test]
fn jobs_and_shards_give_the_table_of_one_process() {
    let d = dir("sweep");
    let spec = write_spec(&d, "");
    let s = spec.to_str().unwrap();
    let one = d.join("one");
    let (ok, out, err) = cosim(&["sweep", s, "--out", one.to_str().unwrap()]);
    assert!(ok, "{err}");
    assert!(out.contains("6 cases (0 failed)"), "{out}");
    let table = std::fs::read_to_string(one.join("sweep.csv")).unwrap();
    let svg = std::fs::read_to_string(one.join("sweep.svg")).unwrap();
    assert!(
        svg.contains("RMS tip deflection against controller.eps"),
        "the summary plot"
    );
    assert_eq!(
        svg.matches("<circle").count(),
        4 * 6,
        "one point per case in each of 4 panels"
    );
    let lines: Vec<&str> = table.lines().collect();
    assert_eq!(lines.len(), 7);
    assert!(
        lines[0].starts_with("case,controller.ks1,controller.eps,settle1,"),
        "{}",
        lines[0]
    );
    // each case ran with its own parameters: the grid value is in its row, and the figures
    // differ between cases
    let col = |l: &str, k: usize| l.split(',').nth(k).unwrap().to_string();
    assert_eq!(col(lines[1], 1), "60.0");
    assert_eq!(col(lines[6], 1), "100.0");
    let rms: std::collections::HashSet<String> = lines[1..].iter().map(|l| col(l, 7)).collect();
    assert_eq!(rms.len(), 6, "every case is its own run: {table}");

    let two = d.join("two");
    let (ok, _, err) = cosim(&["sweep", s, "--out", two.to_str().unwrap(), "--jobs", "2"]);
    assert!(ok, "{err}");
    assert_eq!(
        std::fs::read_to_string(two.join("sweep.csv")).unwrap(),
        table
    );

    let shards = d.join("shards");
    let mut parts = Vec::new();
    for i in 1..=4 {
        let (ok, _, err) = cosim(&[
            "sweep",
            s,
            "--out",
            shards.to_str().unwrap(),
            "--shard",
            &format!("{i}/4"),
        ]);
        assert!(ok, "{err}");
        parts.push(shards.join(format!("shard-{i}-of-4.csv")));
    }
    let merged = shards.join("merged.csv");
    let mut args = vec!["merge".to_string()];
    args.extend(parts.iter().map(|p| p.display().to_string()));
    args.extend(["--out".to_string(), merged.display().to_string()]);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let (ok, _, err) = cosim(&args);
    assert!(ok, "{err}");
    assert_eq!(std::fs::read_to_string(merged).unwrap(), table);
}

#[test]
fn a_failing_case_is_a_row_with_its_error_and_a_bad_spec_is_named() {
    let d = dir("sweep-errors");
    std::fs::create_dir_all(&d).unwrap();
    let spec = d.join("bad-name.toml");
    std::fs::write(
        &spec,
        format!(
            "system = {:?}\nstop = 0.1\n[[grid]]\nname = \"controller.no_such\"\nvalues = [1.0]\n",
            ssp("smc2").display().to_string()
        ),
    )
    .unwrap();
    let out_dir = d.join("out");
    let (ok, out, err) = cosim(&[
        "sweep",
        spec.to_str().unwrap(),
        "--out",
        out_dir.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    assert!(out.contains("1 cases (1 failed)"), "{out}");
    let table = std::fs::read_to_string(out_dir.join("sweep.csv")).unwrap();
    assert!(
        table.contains("controller has no variable no_such"),
        "{table}"
    );
    let bad = d.join("bad.toml");
    std::fs::write(&bad, "system = \"x.ssp\"\nsamples = 0\n").unwrap();
    let (ok, _, err) = cosim(&[
        "sweep",
        bad.to_str().unwrap(),
        "--out",
        out_dir.to_str().unwrap(),
    ]);
    assert!(!ok && err.contains("samples must be at least 1"), "{err}");
    let (ok, _, err) = cosim(&["sweep", spec.to_str().unwrap(), "--shard", "3/2"]);
    assert!(!ok && err.contains("1 <= i <= N"), "{err}");
}

/// The cluster scripts run as plain processes, with the variables the schedulers set.
#[test]
fn the_slurm_and_kubernetes_entry_points_run_shards_that_merge_to_one_table() {
    let d = dir("sweep-cluster");
    let spec = write_spec(&d, "");
    let s = spec.to_str().unwrap();
    let one = d.join("one");
    let (ok, _, err) = cosim(&["sweep", s, "--out", one.to_str().unwrap()]);
    assert!(ok, "{err}");
    let table = std::fs::read_to_string(one.join("sweep.csv")).unwrap();
    let deploy = Path::new(env!("CARGO_MANIFEST_DIR")).join("../deploy");
    type Vars = fn(usize) -> Vec<(&'static str, String)>;
    let slurm: Vars = |i| {
        vec![
            ("SLURM_ARRAY_TASK_ID", (i + 1).to_string()),
            ("SLURM_ARRAY_TASK_COUNT", "3".to_string()),
        ]
    };
    let k8s: Vars = |i| {
        vec![
            ("JOB_COMPLETION_INDEX", i.to_string()),
            ("SWEEP_SHARDS", "3".to_string()),
        ]
    };
    for (script, out, vars) in [
        ("sweep-slurm.sh", d.join("slurm"), slurm),
        ("sweep-k8s-entry.sh", d.join("k8s"), k8s),
    ] {
        for i in 0..3 {
            let mut c = Command::new("bash");
            c.arg(deploy.join(script))
                .env("FLEXARM_COSIM", env!("CARGO_BIN_EXE_flexarm-cosim"))
                .env("SWEEP_SPEC", s)
                .env("SWEEP_OUT", &out);
            if script == "sweep-slurm.sh" {
                c.arg(s).arg(&out);
            }
            for (k, v) in vars(i) {
                c.env(k, v);
            }
            let o = c.output().unwrap();
            assert!(
                o.status.success(),
                "{script} {i}: {}",
                String::from_utf8_lossy(&o.stderr)
            );
        }
        let merged = out.join("sweep.csv");
        let parts: Vec<String> = (1..=3)
            .map(|i| {
                out.join(format!("shard-{i}-of-3.csv"))
                    .display()
                    .to_string()
            })
            .collect();
        let mut args = vec!["merge".to_string()];
        args.extend(parts);
        args.extend(["--out".to_string(), merged.display().to_string()]);
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let (ok, _, err) = cosim(&args);
        assert!(ok, "{err}");
        assert_eq!(std::fs::read_to_string(merged).unwrap(), table, "{script}");
    }
    // outside a scheduler the scripts say what is missing
    let o = Command::new("bash")
        .arg(deploy.join("sweep-slurm.sh"))
        .args([s, "x"])
        .env_remove("SLURM_ARRAY_TASK_ID")
        .output()
        .unwrap();
    assert!(
        !o.status.success() && String::from_utf8_lossy(&o.stderr).contains("SLURM_ARRAY_TASK_ID")
    );
}

/// Runs shard i of n of `spec` into `out`.
fn shard(spec: &str, out: &Path, i: usize, n: usize) {
    let (ok, _, err) = cosim(&[
        "sweep",
        spec,
        "--out",
        out.to_str().unwrap(),
        "--shard",
        &format!("{i}/{n}"),
    ]);
    assert!(ok, "{err}");
}

fn merge(parts: &[PathBuf], out: &Path, extra: &[&str]) -> (bool, String, String) {
    let mut args = vec!["merge".to_string()];
    args.extend(parts.iter().map(|p| p.display().to_string()));
    args.extend(["--out".to_string(), out.display().to_string()]);
    args.extend(extra.iter().map(|s| s.to_string()));
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    cosim(&args)
}

/// Merge refuses a set of shards that is not one whole sweep, naming what is wrong, and writes
/// nothing; --allow-partial writes what is there and names what is missing; a whole set gives
/// the unsharded run's CSV byte for byte, and its Parquet table and plot too.
#[test]
fn merge_refuses_a_partial_or_mixed_set_of_shards_naming_what_is_wrong() {
    let d = dir("sweep-merge-checks");
    let _ = std::fs::remove_dir_all(&d); // a fresh folder: nothing of an earlier run
    let spec = write_spec(&d, "");
    let s = spec.to_str().unwrap();
    let one = d.join("one");
    let (ok, _, err) = cosim(&["sweep", s, "--out", one.to_str().unwrap()]);
    assert!(ok, "{err}");
    let out = d.join("shards");
    for i in 1..=3 {
        shard(s, &out, i, 3);
    }
    let part = |i: usize| out.join(format!("shard-{i}-of-3.csv"));
    let manifest = std::fs::read_to_string(out.join("shard-2-of-3.toml")).unwrap();
    assert!(
        manifest.contains("shard = 2")
            && manifest.contains("spec_sha256")
            && manifest.contains("held = [1, 4]"),
        "{manifest}"
    );
    // a missing shard
    let merged = d.join("merged.csv");
    let (ok, _, err) = merge(&[part(1), part(3)], &merged, &[]);
    assert!(
        !ok && err.contains("shard(s) 2 of 3 missing") && err.contains("case 1, 4"),
        "{err}"
    );
    assert!(!merged.exists(), "nothing written");
    let (ok, out_text, err) = merge(&[part(1), part(3)], &merged, &["--allow-partial"]);
    assert!(
        ok && out_text.contains("4 of 6 cases") && err.contains("shard(s) 2 of 3 missing"),
        "{out_text} {err}"
    );
    std::fs::remove_file(&merged).unwrap();
    // a shard of another spec (another seed) among them
    let foreign_dir = d.join("foreign");
    let other = write_spec(&foreign_dir, "").to_str().unwrap().to_string();
    std::fs::write(
        &other,
        std::fs::read_to_string(&other)
            .unwrap()
            .replace("seed = 3", "seed = 4"),
    )
    .unwrap();
    shard(&other, &foreign_dir, 2, 3);
    let (ok, _, err) = merge(
        &[part(1), foreign_dir.join("shard-2-of-3.csv"), part(3)],
        &merged,
        &[],
    );
    assert!(
        !ok && err.contains("foreign/shard-2-of-3.csv is a shard of another sweep")
            && err.contains("spec"),
        "{err}"
    );
    assert!(!merged.exists());
    // a shard of another split, a table without its manifest, one shard given twice
    shard(s, &foreign_dir, 1, 2);
    let (ok, _, err) = merge(
        &[part(1), foreign_dir.join("shard-1-of-2.csv")],
        &merged,
        &[],
    );
    assert!(!ok && err.contains("shard count N is 2, not 3"), "{err}");
    std::fs::copy(part(3), d.join("loose.csv")).unwrap();
    let (ok, _, err) = merge(&[part(1), d.join("loose.csv")], &merged, &[]);
    assert!(!ok && err.contains("has no manifest"), "{err}");
    let (ok, _, err) = merge(&[part(1), part(1)], &merged, &[]);
    assert!(!ok && err.contains("given twice"), "{err}");
    // a table cut short behind its manifest's back
    let cut = d.join("cut");
    shard(s, &cut, 3, 3);
    let text = std::fs::read_to_string(cut.join("shard-3-of-3.csv")).unwrap();
    let first_two: Vec<&str> = text.lines().take(2).collect();
    std::fs::write(cut.join("shard-3-of-3.csv"), first_two.join("\n") + "\n").unwrap();
    let (ok, _, err) = merge(
        &[part(1), part(2), cut.join("shard-3-of-3.csv")],
        &merged,
        &[],
    );
    assert!(
        !ok && err.contains("does not hold the cases its manifest lists"),
        "{err}"
    );
    // the whole set: what the unsharded run writes
    let (ok, _, err) = merge(&[part(3), part(1), part(2)], &merged, &[]);
    assert!(ok, "{err}");
    assert_eq!(
        std::fs::read_to_string(&merged).unwrap(),
        std::fs::read_to_string(one.join("sweep.csv")).unwrap()
    );
    assert_eq!(
        std::fs::read(d.join("merged.parquet")).unwrap(),
        std::fs::read(one.join("sweep.parquet")).unwrap()
    );
    assert!(
        std::fs::read_to_string(d.join("merged.svg"))
            .unwrap()
            .contains("<svg")
    );
}

/// The Slurm script maps any array range onto shards 1..N, refuses a list, puts its log in the
/// output folder and names FLEXARM_COSIM when the binary is missing.
#[test]
fn the_slurm_script_takes_any_range_and_names_what_is_wrong() {
    let d = dir("sweep-slurm-ranges");
    let _ = std::fs::remove_dir_all(&d);
    let spec = write_spec(&d, "");
    let s = spec.to_str().unwrap();
    let one = d.join("one");
    let (ok, _, err) = cosim(&["sweep", s, "--out", one.to_str().unwrap()]);
    assert!(ok, "{err}");
    let table = std::fs::read_to_string(one.join("sweep.csv")).unwrap();
    let deploy = Path::new(env!("CARGO_MANIFEST_DIR")).join("../deploy");
    let task = |out: &Path, id: usize, range: (usize, usize, usize), count: usize, bin: &str| {
        Command::new("bash")
            .arg(deploy.join("sweep-slurm.sh"))
            .args([s, out.to_str().unwrap()])
            .env("FLEXARM_COSIM", bin)
            .env("SLURM_ARRAY_JOB_ID", "77")
            .env("SLURM_ARRAY_TASK_ID", id.to_string())
            .env("SLURM_ARRAY_TASK_COUNT", count.to_string())
            .env("SLURM_ARRAY_TASK_MIN", range.0.to_string())
            .env("SLURM_ARRAY_TASK_MAX", range.1.to_string())
            .env("SLURM_ARRAY_TASK_STEP", range.2.to_string())
            .output()
            .unwrap()
    };
    let bin = env!("CARGO_BIN_EXE_flexarm-cosim");
    for (name, range) in [("zero-based", (0, 2, 1)), ("stepped", (1, 5, 2))] {
        let out = d.join(name);
        for id in (range.0..=range.1).step_by(range.2) {
            let o = task(&out, id, range, 3, bin);
            assert!(
                o.status.success(),
                "{name} {id}: {}",
                String::from_utf8_lossy(&o.stderr)
            );
            assert!(out.join(format!("flexarm-sweep-77_{id}.log")).exists());
        }
        let parts: Vec<PathBuf> = (1..=3)
            .map(|i| out.join(format!("shard-{i}-of-3.csv")))
            .collect();
        let (ok, _, err) = merge(&parts, &out.join("sweep.csv"), &[]);
        assert!(ok, "{err}");
        assert_eq!(
            std::fs::read_to_string(out.join("sweep.csv")).unwrap(),
            table,
            "{name}"
        );
    }
    // --array=1,5,9: min 1, max 9, step 1 (Slurm sets no step for a list), 3 tasks
    let o = task(&d.join("list"), 5, (1, 9, 1), 3, bin);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && err.contains("not one range"),
        "{err}"
    );
    let o = task(
        &d.join("nobin"),
        1,
        (1, 3, 1),
        3,
        "/nonexistent/flexarm-cosim",
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(127));
    assert!(
        err.contains("FLEXARM_COSIM") && err.contains("/nonexistent/flexarm-cosim"),
        "{err}"
    );
}

#[test]
fn a_spec_whose_system_does_not_open_leaves_no_output_folder() {
    let d = dir("sweep-no-system");
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    let spec = d.join("spec.toml");
    std::fs::write(&spec, "system = \"missing.ssp\"\n").unwrap();
    let out = d.join("out");
    for extra in [&[][..], &["--shard", "1/2"][..]] {
        let mut args = vec![
            "sweep",
            spec.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ];
        args.extend(extra);
        let (ok, _, err) = cosim(&args);
        assert!(!ok && err.contains("missing.ssp"), "{err}");
        assert!(!out.exists(), "{extra:?}");
    }
}
