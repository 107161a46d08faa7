//! The DCPLib interoperability cases (interop/dcplib/harness.py) from the Rust test suite.
//! They need DCPLib, which the repository does not vendor: with DCPLIB_SRC unset the test
//! says so and passes without running anything; with it set, the peers must have been built
//! by `DCPLIB_SRC=... bash interop/dcplib/run.sh` (which also runs every case).

use std::path::Path;
use std::process::Command;

#[test]
fn the_rig_link_interoperates_with_dcplib_in_both_directions() {
    let Some(src) = std::env::var_os("DCPLIB_SRC") else {
        eprintln!(
            "skipped: DCPLIB_SRC is not set (a DCPLib source tree; `DCPLIB_SRC=... bash interop/dcplib/run.sh` builds the peers and runs the cases)"
        );
        return;
    };
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let peers = root.join("target/dcplib");
    for p in ["dcplib_rig_slave", "dcplib_master", "dcplib_load_dcpx"] {
        assert!(
            peers.join(p).exists(),
            "{} is missing: run `DCPLIB_SRC={} bash interop/dcplib/run.sh` first",
            peers.join(p).display(),
            Path::new(&src).display()
        );
    }
    let out = Command::new(root.join(".venv/bin/python"))
        .arg(root.join("interop/dcplib/harness.py"))
        .output()
        .expect("the Python venv of scripts/setup.sh");
    let text = String::from_utf8_lossy(&out.stdout);
    println!("{text}");
    assert!(out.status.success(), "{text}");
    assert!(text.contains(" passed, 0 failed"), "{text}");
}
