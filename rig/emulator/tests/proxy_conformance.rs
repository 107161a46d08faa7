//! The layer's FMI 2.0 conformance suite run against RigProxy through its C entry points (the
//! proxy linked in-process, so that a change to its code is tested without re-packing), each
//! instance served by its own rig-emulator process (this crate's binary, on a free loopback
//! port), as the plant's and the controller's suites run against them.
//!
//! What the suite adapts to, from the proxy's description rather than from this file: no FMU
//! state (canGetAndSetFMUstate="false": the six functions are refused, the state table
//! expects fmi2Error where they are legal), and no tunable parameter. The emulator's clock is
//! 2000 ticks per second, so that every step the suite takes (h/2, 1.5 h, h plus the layer's
//! time tolerance) is a whole number of ticks, within that tolerance.
//!
//! This test binary must not link the `rig_emulator` library: it carries the plant's FMI
//! entry points, whose names are the proxy's.
// The proxy's C entry points are linked into this test and called through raw pointers.
#![allow(unsafe_code)]

mod common;

use common::{Emulator, write_description};
use fmi_slave::conformance::suite::Target;
use fmi_slave::conformance::{Peer, Slave};
use rig_proxy::description::vr;
use std::ffi::CString;
use std::path::PathBuf;
use std::sync::OnceLock;

const TICKS_PER_SECOND: &str = "2000";

/// The emulator's description at 2000 ticks per second, written once per test run.
fn description_file() -> &'static str {
    static PATH: OnceLock<String> = OnceLock::new();
    PATH.get_or_init(|| {
        let path = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("proxy-conformance.dcpx");
        write_description(&path, &["--ticks-per-second", TICKS_PER_SECOND]);
        path.to_str().unwrap().to_string()
    })
}

/// Points the instance at a fresh emulator: rig_port and rig_description, again after every
/// fmi2Reset with a new emulator, so that what one call sequence left in a rig (a fault, a
/// master it still holds) cannot reach the next; the rig's own recovery is tested in
/// proxy_link.rs and in the DCPLib harness.
fn prepare(s: &Slave, peer: &mut Option<Peer>) {
    *peer = None; // the previous emulator is stopped before the next starts
    let emulator = peer.insert(Box::new(Emulator::start(&[
        "--ticks-per-second",
        TICKS_PER_SECOND,
    ])));
    let port = emulator.downcast_ref::<Emulator>().unwrap().port;
    assert_eq!(s.set_integer(vr::integer::RIG_PORT, i32::from(port)), 0);
    let path = CString::new(description_file()).unwrap();
    let refs = [vr::string::RIG_DESCRIPTION];
    let values = [path.as_ptr()];
    // SAFETY: s.c is a live instance; one value reference and one NUL-terminated string.
    let st = unsafe { (s.api.set_string)(s.c, refs.as_ptr(), 1, values.as_ptr()) };
    assert_eq!(st, 0, "{}", s.log.dump());
}

fn target() -> Target {
    Target {
        prepare: Some(prepare),
        ..Target::new(
            fmi_slave::fmi2_api!(rig_proxy),
            rig_proxy::description::DESCRIPTION,
            0.002,
        )
    }
}

fmi_slave::conformance_tests!(target());
