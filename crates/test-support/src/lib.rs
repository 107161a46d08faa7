//! What the project's integration tests share, so that each test file does not write it again:
//! the packed FMUs and systems (`target/fmu/*.fmu`, `target/ssp/*.ssp` and their FMI 3.0
//! twins in `target/fmu3/`, `target/ssp3/`, under the workspace root, where
//! `cargo run --release -p fmu-pack` writes them), the test FMUs beside them
//! (`target/test-fmu/`, `target/test-fmu3/`), a scratch directory per test and process, and a
//! binary run with its output captured.
//!
//! The packed artifacts are looked up under `<workspace>/target` whatever `CARGO_TARGET_DIR`
//! says: the tests run the archives the packer's default run made (scripts/mutants.sh copies
//! them into its scratch worktree's `target/` for the same reason).
#![deny(missing_docs)]

use std::path::{Path, PathBuf};
use std::process::Command;

/// The workspace root (this crate lives in `crates/test-support`).
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn packed(kind: &str, file: &str) -> PathBuf {
    let p = workspace_root().join("target").join(kind).join(file);
    assert!(
        p.is_file(),
        "{} is missing: run `cargo run --release -p fmu-pack` first",
        p.display()
    );
    p
}

/// `target/fmu/<name>.fmu`, e.g. `packed_fmu("RigidFlexibleArm")`; panics with the command
/// that makes it when it is missing.
pub fn packed_fmu(name: &str) -> PathBuf {
    packed("fmu", &format!("{name}.fmu"))
}

/// `target/ssp/<name>.ssp`, e.g. `packed_ssp("ifntsmc2")`; panics with the command that makes
/// it when it is missing.
pub fn packed_ssp(name: &str) -> PathBuf {
    packed("ssp", &format!("{name}.ssp"))
}

/// `target/fmu3/<name>.fmu`, the FMI 3.0 archive of the same FMU.
pub fn packed_fmu3(name: &str) -> PathBuf {
    packed("fmu3", &format!("{name}.fmu"))
}

/// `target/ssp3/<name>.ssp`, the system over the FMI 3.0 archives.
pub fn packed_ssp3(name: &str) -> PathBuf {
    packed("ssp3", &format!("{name}.ssp"))
}

/// `target/test-fmu/<name>.fmu`, a test FMU (an FMI 2.0 archive of a crate that declares
/// `[package.metadata.test-fmu]`, e.g. `test_fmu("Tiny")`, the slave layer's test model);
/// panics with the command that makes it when it is missing.
pub fn test_fmu(name: &str) -> PathBuf {
    packed("test-fmu", &format!("{name}.fmu"))
}

/// `target/test-fmu3/<name>.fmu`, the FMI 3.0 archive of the same test FMU.
pub fn test_fmu3(name: &str) -> PathBuf {
    packed("test-fmu3", &format!("{name}.fmu"))
}

/// Where every test's scratch directories live: `target/test-scratch/` of this checkout.
///
/// Inside the checkout's `target/` rather than the system's temporary directory, so that a test
/// run leaves nothing behind it outside the build tree and `cargo clean` takes it all; one
/// directory per test name rather than per process, so that each run replaces what the last run
/// of the same test left (kept until then, for a failure to be read) and the disk a run of the
/// whole suite takes is bounded by one run's files, however often it runs. Two runs of the same
/// test in one checkout at the same time would share a directory: the test command never starts
/// two.
pub fn scratch_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/test-scratch")
}

/// A fresh, empty directory `target/test-scratch/<prefix>-<name>` with an empty `resources/` in
/// it (a system's layout); what an earlier run of the same test left there is removed first.
pub fn scratch_dir(prefix: &str, name: &str) -> PathBuf {
    let d = scratch_root().join(format!("{prefix}-{name}"));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(d.join("resources"))
        .unwrap_or_else(|e| panic!("cannot create {}: {e}", d.display()));
    d
}

/// A finished run of a binary.
#[derive(Clone, Debug)]
pub struct Run {
    /// Whether it exited with status 0.
    pub success: bool,
    /// Its standard output, lossily decoded.
    pub stdout: String,
    /// Its standard error, lossily decoded.
    pub stderr: String,
}

/// Runs `binary` (a `CARGO_BIN_EXE_*` path) with `args` and waits for it.
pub fn run<S: AsRef<std::ffi::OsStr>>(binary: &str, args: &[S]) -> Run {
    let out = Command::new(binary)
        .args(args)
        .output()
        .unwrap_or_else(|e| panic!("cannot run {binary}: {e}"));
    Run {
        success: out.status.success(),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_root_is_the_workspace_and_a_missing_archive_says_how_to_make_it() {
        assert!(workspace_root().join("Cargo.toml").is_file());
        assert!(workspace_root().join("crates/test-support").is_dir());
        let e = std::panic::catch_unwind(|| packed_ssp("no-such-system")).unwrap_err();
        let text = e.downcast_ref::<String>().unwrap();
        assert!(
            text.contains("target/ssp/no-such-system.ssp is missing"),
            "{text}"
        );
        assert!(text.contains("cargo run --release -p fmu-pack"), "{text}");
    }

    #[test]
    fn a_scratch_directory_starts_empty_and_a_run_captures_both_streams() {
        let d = scratch_dir("test-support", "scratch");
        std::fs::write(d.join("left-over"), "x").unwrap();
        let d = scratch_dir("test-support", "scratch");
        assert!(d.join("resources").is_dir() && !d.join("left-over").exists());
        // in the checkout's build tree, named by the test alone (no process id to pile up)
        assert_eq!(d.parent(), Some(scratch_root().as_path()));
        assert!(scratch_root().ends_with("target/test-scratch"));
        assert_eq!(d.file_name().unwrap(), "test-support-scratch");
        std::fs::remove_dir_all(&d).unwrap();
        let r = run("sh", &["-c", "echo out; echo err >&2; exit 3"]);
        assert!(!r.success);
        assert_eq!((r.stdout.as_str(), r.stderr.as_str()), ("out\n", "err\n"));
    }
}
