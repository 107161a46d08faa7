//! RigProxy's link as an importer sees it, the proxy in-process (a change to its code is
//! tested without re-packing) against rig-emulator processes whose heartbeat monitor is
//! short (200 ms: no INF_state for 200 ms trips the slave, whatever else it receives):
//! heartbeats at their period while the importer steps and while it pauses for seconds, a
//! heartbeat that fails in a pause reported by the next doStep, the link's report at
//! fmi2Terminate, and the rig's own account of the run.

mod common;

use common::{Emulator, write_description};
use fmi2_slave::conformance::{ERROR, OK, Slave};
use rig_proxy::description::{DESCRIPTION, vr};
use std::ffi::CString;
use std::path::PathBuf;
use std::time::{Duration, Instant};

const H: f64 = 0.002;

/// A proxy instance (logging on, so its logRig messages are kept) pointed at `emulator`
/// through the description in `dcpx`, with short reply timeouts, initialised.
fn proxy(emulator: &Emulator, dcpx: &std::path::Path) -> Slave {
    let (s, log) = Slave::try_new(
        fmi2_slave::fmi2_api!(rig_proxy),
        "proxy",
        DESCRIPTION.guid,
        true,
    );
    let s = s.unwrap_or_else(|| panic!("{}", log.dump()));
    assert_eq!(
        s.set_integer(vr::integer::RIG_PORT, i32::from(emulator.port)),
        OK
    );
    assert_eq!(s.set_integer(vr::integer::RIG_RETRIES, 2), OK);
    assert_eq!(s.set_real(vr::real::RIG_REPLY_TIMEOUT, 0.02), OK);
    let path = CString::new(dcpx.to_str().unwrap()).unwrap();
    let (refs, values) = ([vr::string::RIG_DESCRIPTION], [path.as_ptr()]);
    // SAFETY: s.c is a live instance; one value reference and one NUL-terminated string.
    let st = unsafe { (s.api.set_string)(s.c, refs.as_ptr(), 1, values.as_ptr()) };
    assert_eq!(st, OK, "{}", s.log.dump());
    s.initialize();
    s
}

fn description(name: &str, heartbeat_ms: &str) -> PathBuf {
    let path = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    write_description(&path, &["--heartbeat-ms", heartbeat_ms]);
    path
}

/// Steps `n` times from step `k`, each with its own torque, sleeping `gap` after each; the
/// first status that is not OK and its step.
fn steps(s: &Slave, k: &mut usize, n: usize, gap: Duration) -> Result<(), (usize, u32)> {
    for _ in 0..n {
        assert_eq!(s.set_real(vr::real::U1, 0.1 * (*k as f64 * 0.01).sin()), OK);
        let st = s.do_step(*k as f64 * H, H);
        if st != OK {
            return Err((*k, st));
        }
        *k += 1;
        std::thread::sleep(gap);
    }
    Ok(())
}

/// "heartbeats N (M while paused)" from the link's report at fmi2Terminate.
fn heartbeats(log: &str) -> (u64, u64) {
    let at = log.find("heartbeats ").expect("the link's report");
    let mut words = log[at + "heartbeats ".len()..].split([' ', '(']);
    let all = words.next().unwrap().parse().unwrap();
    let paused = words
        .find(|w| !w.is_empty())
        .unwrap()
        .parse()
        .unwrap_or_else(|_| panic!("{}", &log[at..]));
    (all, paused)
}

#[test]
fn the_heartbeat_holds_a_monitoring_slave_while_the_importer_steps_and_pauses() {
    let dcpx = description("link-heartbeat.dcpx", "200");
    let emulator = Emulator::start(&["--heartbeat-ms", "200", "--max-runs", "1"]);
    let s = proxy(&emulator, &dcpx);
    let mut k = 0;
    let started = Instant::now();
    // stepping without a pause for well over the monitor's 200 ms
    let r = steps(&s, &mut k, 150, Duration::from_millis(2));
    assert_eq!(r, Ok(()), "{}", s.log.dump());
    assert!(started.elapsed() > Duration::from_millis(300));
    // the importer away for 1 s and 0.5 s between doSteps
    std::thread::sleep(Duration::from_secs(1));
    assert_eq!(
        steps(&s, &mut k, 50, Duration::ZERO),
        Ok(()),
        "{}",
        s.log.dump()
    );
    std::thread::sleep(Duration::from_millis(500));
    assert_eq!(
        steps(&s, &mut k, 50, Duration::ZERO),
        Ok(()),
        "{}",
        s.log.dump()
    );
    assert_eq!(s.terminate(), OK, "{}", s.log.dump());
    let log = s.log.dump();
    assert!(log.contains("rig link: 250 steps"), "{log}");
    // every 100 ms (half the slave's interval): at least 12 of the 15 due in 1.5 s of pauses
    let (all, paused) = heartbeats(&log);
    assert!(paused >= 12, "{paused} heartbeats while paused: {log}");
    assert!(
        all >= paused + 2,
        "{all} heartbeats in all, {paused} paused: {log}"
    );
    drop(s);
    let report = emulator.report();
    assert!(
        report.contains("runs 1 steps 250 ") && report.contains(" faults 0 "),
        "the rig's account: {report}"
    );
}

#[test]
fn a_heartbeat_that_fails_in_a_pause_is_reported_at_the_next_do_step() {
    let dcpx = description("link-heartbeat-fails.dcpx", "200");
    let mut emulator = Emulator::start(&["--heartbeat-ms", "200"]);
    let s = proxy(&emulator, &dcpx);
    let mut k = 0;
    assert_eq!(
        steps(&s, &mut k, 20, Duration::ZERO),
        Ok(()),
        "{}",
        s.log.dump()
    );
    // the rig goes away while the importer is away: the heartbeat thread finds out (3 tries
    // of 20 ms, due every 100 ms), and the next doStep says so at once
    emulator.kill();
    std::thread::sleep(Duration::from_millis(500));
    let asked = Instant::now();
    let st = s.do_step(k as f64 * H, H);
    let took = asked.elapsed();
    assert_eq!(st, ERROR, "{}", s.log.dump());
    let e = s
        .log
        .find(&["fmi2DoStep", "heartbeat"])
        .unwrap_or_else(|| panic!("no heartbeat failure reported: {}", s.log.dump()));
    assert!(e.text.contains("INF_state: no answer"), "{}", e.text);
    // reported, not found again: no reply timeout was waited
    assert!(
        took < Duration::from_millis(20),
        "the failed step took {took:?}"
    );
}
