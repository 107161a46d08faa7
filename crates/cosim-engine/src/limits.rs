//! Every bound the master puts on what an input can make it do (docs/limits.md): file and
//! archive-member sizes, the number of steps of a run, the real-time factor, and where a system
//! may point its components and parameter files.

// `!(x <= bound)` on purpose throughout: a NaN must fail every check.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use crate::{Error, Result};
use std::io::Read;
use std::path::{Component, Path};

/// Largest SystemStructure.ssd read (bytes).
pub const MAX_SSD_BYTES: u64 = 64 << 20;
/// Largest .ssv parameter file read (bytes).
pub const MAX_SSV_BYTES: u64 = 16 << 20;
/// Largest modelDescription.xml read from an FMU (bytes).
pub const MAX_MODEL_DESCRIPTION_BYTES: u64 = 64 << 20;
/// Largest member extracted from an .ssp archive (bytes; an FMU with its binaries).
pub const MAX_SSP_MEMBER_BYTES: u64 = 1 << 30;
/// Most bytes extracted from one .ssp archive in total.
pub const MAX_SSP_TOTAL_BYTES: u64 = 4 << 30;
/// Default for `--max-steps`: communication steps of one run.
pub const DEFAULT_MAX_STEPS: u64 = 100_000_000;
/// Largest FMI 3.0 Binary value taken from an FMU (bytes); a longer one is an error naming it.
pub const MAX_BINARY_BYTES: usize = 16 << 20;
/// The real-time factor (simulated seconds per wall second) accepted by `--realtime`.
pub const REALTIME_RANGE: (f64, f64) = (1e-6, 1e9);

/// Reads at most `cap` bytes of `path` as UTF-8; a longer file (or an endless device) is an
/// error naming it, not an exhausted memory.
pub fn read_capped(path: &Path, cap: u64, what: &str) -> Result<String> {
    let file = std::fs::File::open(path)
        .map_err(|e| Error::System(format!("cannot read {what} ({}): {e}", path.display())))?;
    read_capped_from(file, cap, what)
}

/// As `read_capped`, from any reader.
pub fn read_capped_from(reader: impl Read, cap: u64, what: &str) -> Result<String> {
    let mut bytes = Vec::new();
    reader
        .take(cap + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| Error::System(format!("cannot read {what}: {e}")))?;
    if bytes.len() as u64 > cap {
        return Err(Error::Limit(format!(
            "{what} is larger than the limit of {cap} bytes"
        )));
    }
    String::from_utf8(bytes).map_err(|e| Error::System(format!("{what} is not UTF-8: {e}")))
}

/// Whether a reference from a system file stays inside the system's folder or archive: a
/// relative path with no `..` (and no root, prefix or drive).
pub fn stays_inside(reference: &str) -> bool {
    let p = Path::new(reference);
    !reference.contains('\\')
        && !reference.contains(':')
        && p.components()
            .all(|c| matches!(c, Component::Normal(_) | Component::CurDir))
}

/// The number of communication steps from `start` to `stop` at `step`, checked in f64 against
/// `max_steps` before any integer conversion or allocation.
pub fn step_count(start: f64, stop: f64, step: f64, max_steps: u64) -> Result<u64> {
    let limit = |m: String| Err(Error::Limit(m));
    if !(step.is_finite() && step > 0.0) {
        return limit(format!(
            "the communication step must be finite and > 0, got {step}"
        ));
    }
    if !(start.is_finite() && stop.is_finite()) {
        return limit(format!(
            "start time {start} and stop time {stop} must be finite"
        ));
    }
    if stop <= start {
        return limit(format!("stop time {stop} must be after start time {start}"));
    }
    let n = ((stop - start) / step).round();
    if !(n <= max_steps as f64) {
        return limit(format!(
            "{stop} s at a step of {step} s is {n:e} steps, more than --max-steps = {max_steps}"
        ));
    }
    Ok((n as u64).max(1))
}

/// A real-time factor inside `REALTIME_RANGE`.
pub fn check_realtime(f: f64) -> Result<f64> {
    let (lo, hi) = REALTIME_RANGE;
    if !(f >= lo && f <= hi) {
        return Err(Error::Limit(format!(
            "--realtime {f} is outside [{lo:e}, {hi:e}] simulated seconds per wall second"
        )));
    }
    Ok(f)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn references_outside_the_system_are_recognised() {
        for inside in ["resources/a.fmu", "./resources/b.ssv", "x.fmu"] {
            assert!(stays_inside(inside), "{inside}");
        }
        for outside in [
            "/etc/passwd",
            "../other.fmu",
            "resources/../../x.fmu",
            "C:\\x.fmu",
            "c:x",
            "file:///x",
        ] {
            assert!(!stays_inside(outside), "{outside}");
        }
    }

    #[test]
    fn step_counts_and_factors_are_checked_before_use() {
        assert_eq!(
            step_count(0.0, 5.0, 0.002, DEFAULT_MAX_STEPS).unwrap(),
            2500
        );
        for (stop, step) in [
            (f64::INFINITY, 0.002),
            (1e308, 0.002),
            (1e12, 0.002),
            (5.0, 1e-300),
            (5.0, 1e-12),
            (5.0, 0.0),
            (5.0, f64::NAN),
        ] {
            assert!(
                step_count(0.0, stop, step, DEFAULT_MAX_STEPS).is_err(),
                "{stop} / {step}"
            );
        }
        for bad in [0.0, f64::NAN, 1e-300, -1.0, f64::INFINITY] {
            assert!(check_realtime(bad).is_err(), "{bad}");
        }
        assert_eq!(check_realtime(2.0).unwrap(), 2.0);
    }

    #[test]
    fn capped_reads_stop_at_the_cap() {
        let endless = std::io::repeat(b'x');
        let e = read_capped_from(endless, 1000, "the zero device").unwrap_err();
        assert!(
            e.to_string()
                .contains("larger than the limit of 1000 bytes"),
            "{e}"
        );
        assert_eq!(read_capped_from(&b"abc"[..], 3, "x").unwrap(), "abc");
    }
}
