//! The layer's FMI 2.0 and FMI 3.0 conformance suites run against RigProxy through its C entry points (the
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
use fmi_conformance::suite::Target;
use fmi_conformance::{Instance, Peer};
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

/// Points the instance at its emulator: rig_port and rig_description, again after every
/// fmi2Reset at the same emulator, which is the instance's for its life. So whatever a call
/// sequence left in the rig (a fault, a connection that gave up, a master it still holds),
/// the reset instance must reconnect to it at once: the random sequences end with a reset
/// and a step. (Until the master released a slave after a failed connection, 1 run in 6
/// failed here: STC_register unanswered after a reset.)
fn prepare(s: &Instance, peer: &mut Option<Peer>) {
    let emulator = peer.get_or_insert_with(|| {
        Box::new(Emulator::start(&["--ticks-per-second", TICKS_PER_SECOND]))
    });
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
            fmi_conformance::fmi2_api!(rig_proxy),
            rig_proxy::description::DESCRIPTION,
            0.002,
        )
    }
}

fmi_conformance::conformance_tests!(target());

/// The FMI 3.0 suite against the proxy's FMI 3.0 entry points, each instance (FMI 3.0, and the
/// FMI 2.0 ones it is compared with) served by its own emulator, across resets, as above.
mod fmi3 {
    use super::*;
    use fmi_conformance::fmi3;
    use fmi_slave::description::Fmi2Type;
    use fmi_slave::fmi3::value_reference;

    fn prepare3(s: &fmi3::Instance, peer: &mut Option<Peer>) {
        let emulator = peer.get_or_insert_with(|| {
            Box::new(Emulator::start(&["--ticks-per-second", TICKS_PER_SECOND]))
        });
        let port = emulator.downcast_ref::<Emulator>().unwrap().port;
        let port_vr = value_reference(Fmi2Type::Integer, vr::integer::RIG_PORT);
        assert_eq!(
            s.set_i32(&[port_vr], &[i32::from(port)]),
            fmi3::OK,
            "{}",
            s.log.dump()
        );
        let description_vr = value_reference(Fmi2Type::String, vr::string::RIG_DESCRIPTION);
        assert_eq!(
            s.set_str(&[description_vr], &[description_file()]),
            fmi3::OK,
            "{}",
            s.log.dump()
        );
    }

    fn target() -> fmi3::Target {
        fmi3::Target {
            prepare: Some(prepare3),
            prepare2: Some(prepare),
            own_per_instance: &["rig_port"],
            ..fmi3::Target::new(
                fmi_conformance::fmi3_api!(rig_proxy),
                fmi_conformance::fmi2_api!(rig_proxy),
                rig_proxy::description::DESCRIPTION,
                0.002,
            )
        }
    }

    fmi_conformance::conformance3_tests!(target());
}
