//! RigProxy's link as an importer sees it, the proxy in-process (a change to its code is
//! tested without re-packing) against rig-emulator processes whose heartbeat monitor is
//! short (200 ms: no INF_state for 200 ms trips the slave, whatever else it receives):
//! heartbeats at their period while the importer steps and while it pauses for seconds, a
//! heartbeat that fails in a pause reported by the next doStep, the link's report at
//! fmi2Terminate, and the rig's own account of the run.
// The proxy's C entry points are linked into this test and called through raw pointers.
#![allow(unsafe_code)]

mod common;

use common::{Emulator, proxy_instance, set_string, write_description};
use fmi_conformance::{ERROR, Instance, OK};
use rig_proxy::description::vr;
use std::path::PathBuf;
use std::time::{Duration, Instant};

const H: f64 = 0.002;

/// A proxy instance pointed at `port` through the description in `dcpx`, with short reply
/// timeouts; not initialised yet.
fn instance(port: u16, dcpx: &std::path::Path) -> Instance {
    let s = proxy_instance(port, dcpx);
    assert_eq!(s.set_integer(vr::integer::RIG_RETRIES, 2), OK);
    assert_eq!(s.set_real(vr::real::RIG_REPLY_TIMEOUT, 0.02), OK);
    s
}

/// `instance`, initialised.
fn proxy(emulator: &Emulator, dcpx: &std::path::Path) -> Instance {
    let s = instance(emulator.port, dcpx);
    s.initialize();
    s
}

/// fmi2ExitInitializationMode's status and the log of an instance set up by `setup`.
fn connect(s: &Instance) -> u32 {
    assert_eq!(s.setup(0.0), OK);
    assert_eq!(s.enter_init(), OK);
    s.exit_init()
}

/// A UDP port nobody uses right now (bound and released).
fn free_port() -> u16 {
    std::net::UdpSocket::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

fn description_with(name: &str, args: &[&str]) -> PathBuf {
    let path = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    write_description(&path, args);
    path
}

fn description(name: &str, heartbeat_ms: &str) -> PathBuf {
    description_with(name, &["--heartbeat-ms", heartbeat_ms])
}

/// Steps `n` times from step `k`, each with its own torque, sleeping `gap` after each; the
/// first status that is not OK and its step.
fn steps(s: &Instance, k: &mut usize, n: usize, gap: Duration) -> Result<(), (usize, u32)> {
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
    for pause in [1000, 500] {
        std::thread::sleep(Duration::from_millis(pause));
        let r = steps(&s, &mut k, 50, Duration::ZERO);
        assert_eq!(r, Ok(()), "{}", s.log.dump());
    }
    assert_eq!(s.terminate(), OK, "{}", s.log.dump());
    let log = s.log.dump();
    assert!(log.contains("rig link: 250 steps"), "{log}");
    // the connection reported at initialisation; the emulator offers every proxy variable
    assert!(
        log.contains("connected to RigidFlexibleArmRig at 127.0.0.1:"),
        "{log}"
    );
    assert!(!log.contains("not offered by the slave"), "{log}");
    // step times in milliseconds: an NRT step on loopback is a round trip, not nothing and
    // not seconds; the SRT figures are not reported for an NRT run
    let median: f64 = log
        .split("step time mean ")
        .nth(1)
        .and_then(|t| t.split(" ms, median ").nth(1))
        .and_then(|t| t.split(' ').next())
        .and_then(|m| m.parse().ok())
        .unwrap_or_else(|| panic!("no median step time in {log}"));
    assert!(median > 0.0 && median < 1000.0, "median {median} ms: {log}");
    assert!(!log.contains("SRT:"), "{log}");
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
        took < Duration::from_millis(50),
        "the failed step took {took:?}"
    );
}

#[test]
fn nrt_refuses_inputs_offered_only_on_other_ports_unless_the_importer_accepts_the_risk() {
    let data = free_port().to_string();
    let range = format!("{data}-{data}");
    let args = ["--data-ports", range.as_str()];
    let dcpx = description_with("link-separate-port.dcpx", &args);
    let emulator = Emulator::start(&args);
    // refused at connection, with the reason and the way out
    let s = instance(emulator.port, &dcpx);
    assert_eq!(connect(&s), ERROR);
    let e = s
        .log
        .find(&["only on ports other than its Control port"])
        .unwrap_or_else(|| panic!("{}", s.log.dump()));
    assert!(
        e.text.contains("rig_allow_separate_data_port"),
        "{}",
        e.text
    );
    drop(s);
    // accepted: the inputs go to the offered port, and the run steps
    let s = instance(emulator.port, &dcpx);
    assert_eq!(
        s.set_boolean(vr::boolean::RIG_ALLOW_SEPARATE_DATA_PORT, true),
        OK
    );
    assert_eq!(connect(&s), OK, "{}", s.log.dump());
    let mut k = 0;
    assert_eq!(
        steps(&s, &mut k, 20, Duration::ZERO),
        Ok(()),
        "{}",
        s.log.dump()
    );
    // SRT has no lock-step to lose: accepted without the flag
    drop(s);
    let s = instance(emulator.port, &dcpx);
    assert_eq!(s.set_integer(vr::integer::RIG_MODE, 1), OK);
    assert_eq!(connect(&s), OK, "{}", s.log.dump());
}

#[test]
fn a_rig_that_does_not_answer_is_named_and_a_wrong_key_is_suspected_only_with_a_key() {
    let key = "00112233445566778899aabbccddeeff";
    let other = "ffeeddccbbaa99887766554433221100";
    let dcpx = description("link-key.dcpx", "500");
    let emulator = Emulator::start(&["--key", key]);
    let s = instance(emulator.port, &dcpx);
    set_string(&s, vr::string::RIG_KEY, other);
    assert_eq!(connect(&s), ERROR);
    assert!(
        s.log.find(&["STC_register", "check rig_key"]).is_some(),
        "{}",
        s.log.dump()
    );
    // no key, nobody there: the address and the request, and no word of a key
    let s = instance(free_port(), &dcpx);
    assert_eq!(connect(&s), ERROR);
    let e = s
        .log
        .find(&["STC_register", "no answer"])
        .unwrap_or_else(|| panic!("{}", s.log.dump()));
    assert!(e.text.contains("127.0.0.1:"), "{}", e.text);
    assert!(!e.text.contains("rig_key"), "{}", e.text);
    // every later read of an output gets the same error at once, not another round of
    // resends (40 outputs would wait 40 times)
    let asked = Instant::now();
    assert_eq!(s.get_real(vr::real::THETA1), Err(ERROR));
    assert!(
        asked.elapsed() < Duration::from_millis(30),
        "{:?}",
        asked.elapsed()
    );
    assert!(
        s.log
            .find(&["STC_register", "the connection failed before"])
            .is_some(),
        "{}",
        s.log.dump()
    );
}

#[test]
fn in_srt_a_step_returns_at_its_deadline_and_waits_for_missing_outputs_half_a_step_at_most() {
    // a 2 s heartbeat, so that the run is over before a heartbeat finds the slave gone; the
    // slave falls silent after 150 datagrams: its outputs stop in the middle of the run
    let dcpx = description("link-srt.dcpx", "2000");
    let emulator = Emulator::start(&["--heartbeat-ms", "2000", "--mute-after", "150"]);
    let s = instance(emulator.port, &dcpx);
    assert_eq!(s.set_integer(vr::integer::RIG_MODE, 1), OK);
    // an importer's clock that does not start at zero: the deadlines count from its start
    let t0 = 10.0;
    assert_eq!(s.setup(t0), OK);
    assert_eq!(s.enter_init(), OK);
    assert_eq!(s.exit_init(), OK, "{}", s.log.dump());
    let started = Instant::now();
    let (mut worst, mut stale, mut previous) = (Duration::ZERO, 0, f64::NAN);
    for k in 0..200 {
        assert_eq!(s.set_real(vr::real::U1, 0.01), OK);
        if k == 100 {
            // the importer comes 10 ms late for this step: counted as a late step
            std::thread::sleep(Duration::from_millis(10));
        }
        let st = s.do_step(t0 + k as f64 * H, H);
        let back = started.elapsed();
        assert_eq!(st, OK, "step {k}: {}", s.log.dump());
        // never before the step's wall-clock end, and at most half a step after it (with
        // room for a loaded machine), whether the outputs came or not
        let deadline = Duration::from_secs_f64((k + 1) as f64 * H);
        assert!(
            back + Duration::from_micros(200) >= deadline,
            "step {k} back at {back:?}"
        );
        worst = worst.max(back.saturating_sub(deadline));
        let theta1 = s.get_real(vr::real::THETA1).unwrap();
        stale += usize::from(theta1 == previous);
        previous = theta1;
    }
    assert!(
        stale >= 50,
        "the muted slave's steps keep the last outputs: {stale}"
    );
    // half a step is 1 ms; the bound leaves a loaded machine room (a step that waited for the
    // missing outputs a whole second, or for ever, is what it is there to catch)
    assert!(
        worst < Duration::from_millis(250),
        "a step returned {worst:?} after its deadline"
    );
    // the link's report agrees: the late step and the 4 or 5 after it that catch up on the
    // schedule (and whatever a loaded machine adds), the steps without new outputs
    assert_eq!(s.terminate(), OK, "{}", s.log.dump());
    let log = s.log.dump();
    let figure = |name: &str| -> usize {
        log.split(name)
            .nth(1)
            .and_then(|t| t.split(|c: char| !c.is_ascii_digit()).next())
            .and_then(|n| n.parse().ok())
            .unwrap_or_else(|| panic!("no {name:?} in {log}"))
    };
    // (no upper bound: on a loaded machine half the steps can be late; 104 of 200 were seen
    // while the whole test command ran)
    let late = figure("late steps ");
    assert!(late >= 4, "{late} late steps of 200: {log}");
    assert!(figure("steps without new outputs ") >= stale, "{log}");
}

#[test]
fn a_rig_that_restarts_ends_the_run_with_an_error_that_says_so() {
    let dcpx = description("link-restart.dcpx", "500");
    let emulator = Emulator::start(&["--restart-after-steps", "50", "--max-runs", "1"]);
    let s = proxy(&emulator, &dcpx);
    let mut k = 0;
    let r = steps(&s, &mut k, 100, Duration::ZERO);
    // 49 steps served; the rig reboots as it finishes the 50th, whose outputs go down with it
    assert_eq!(r, Err((49, ERROR)), "{}", s.log.dump());
    assert!(
        s.log.find(&["fmi2DoStep", "restarted"]).is_some(),
        "{}",
        s.log.dump()
    );
    drop(s);
    // the rebooted rig serves the next importer, whose run is the one the rig counts
    let s = proxy(&emulator, &dcpx);
    let mut k = 0;
    assert_eq!(
        steps(&s, &mut k, 20, Duration::ZERO),
        Ok(()),
        "{}",
        s.log.dump()
    );
    assert_eq!(s.terminate(), OK, "{}", s.log.dump());
    drop(s);
    let report = emulator.report();
    assert!(
        report.contains("runs 1 steps ") && report.contains(" restarts 1 "),
        "the rig's account: {report}"
    );
}

/// A communication step is a whole number of the slave's ticks (1 ms here), within the
/// rounding a master makes in its communication points (1e-9 relative to the time): far from
/// time zero that rounding is larger than a nanosecond, and a step of 2.5 ticks is refused
/// with the reason instead of being rounded to 2 or 3.
#[test]
fn a_step_is_whole_ticks_within_the_masters_rounding_and_otherwise_refused() {
    let dcpx = description("link-ticks.dcpx", "500");
    let emulator = Emulator::start(&["--max-runs", "1"]);
    let s = instance(emulator.port, &dcpx);
    let t0 = 1000.0;
    assert_eq!(s.setup(t0), OK);
    assert_eq!(s.enter_init(), OK);
    assert_eq!(s.exit_init(), OK, "{}", s.log.dump());
    // 2 ms + 0.5 us: 0.5 us off whole ticks, within 1e-9 x 1000 s
    let h = H + 5e-7;
    assert_eq!(s.do_step(t0, h), OK, "{}", s.log.dump());
    // 2.5 ticks
    assert_eq!(s.do_step(t0 + h, 0.0025), ERROR);
    let e = s
        .log
        .find(&["fmi2DoStep", "not a whole number of the slave's ticks"])
        .unwrap_or_else(|| panic!("{}", s.log.dump()));
    assert!(e.text.contains("communication step 0.0025 s"), "{}", e.text);
}

/// Points a reset instance at the rig again, as an importer does after fmi2Reset (which
/// returns every parameter to its start value).
fn point_again(s: &Instance, port: u16, dcpx: &std::path::Path) {
    assert_eq!(s.set_integer(vr::integer::RIG_PORT, i32::from(port)), OK);
    assert_eq!(s.set_integer(vr::integer::RIG_RETRIES, 2), OK);
    assert_eq!(s.set_real(vr::real::RIG_REPLY_TIMEOUT, 0.02), OK);
    set_string(s, vr::string::RIG_DESCRIPTION, dcpx.to_str().unwrap());
}

/// Runs until the rig's fault ends a doStep with fmi2Error (at most `n` steps, `gap` apart,
/// with `pause` before the step `pause_at`), then fmi2Reset on the same instance, points it at
/// the same rig and runs again: the new run connects at once (the reset's close took the rig
/// out of its error state: STC_reset, STC_deregister; it does not wait for the rig to forget
/// the old master, 60 s) and its 40 steps and fmi2Terminate are OK.
fn fault_then_reset(
    emulator: &Emulator,
    dcpx: &std::path::Path,
    faulty: impl Fn(&Instance),
    pause: (usize, Duration),
) -> String {
    let s = instance(emulator.port, dcpx);
    faulty(&s);
    s.initialize();
    let mut k = 0;
    let mut failed = None;
    for _ in 0..2000 {
        if k == pause.0 {
            std::thread::sleep(pause.1);
        }
        if let Err(e) = steps(&s, &mut k, 1, Duration::from_millis(1)) {
            failed = Some(e);
            break;
        }
    }
    let (at, st) = failed.unwrap_or_else(|| panic!("the rig never faulted: {}", s.log.dump()));
    assert_eq!(st, ERROR, "step {at}: {}", s.log.dump());
    let fault = s
        .log
        .find(&["fmi2DoStep", "the rig at t"])
        .map(|e| e.text)
        .unwrap_or_default();
    let began = Instant::now();
    assert_eq!(s.reset(), OK, "{}", s.log.dump());
    point_again(&s, emulator.port, dcpx);
    assert_eq!(
        connect(&s),
        OK,
        "after the fault: {fault}\n{}",
        s.log.dump()
    );
    let reconnect = began.elapsed();
    assert!(
        reconnect < Duration::from_secs(3),
        "reset and reconnect took {reconnect:?}: {}",
        s.log.dump()
    );
    let mut k = 0;
    assert_eq!(
        steps(&s, &mut k, 40, Duration::ZERO),
        Ok(()),
        "{}",
        s.log.dump()
    );
    assert_eq!(s.terminate(), OK, "{}", s.log.dump());
    fault
}

/// `fault_then_reset`'s fault says one of `fault_says`, and the rig's account at its end has
/// every one of `account`.
fn fault_and_account(emulator: Emulator, fault: &str, fault_says: &[&str], account: &[&str]) {
    assert!(fault_says.iter().any(|w| fault.contains(w)), "{fault}");
    let report = emulator.report();
    assert!(
        account.iter().all(|w| report.contains(w)),
        "the rig's account: {report}"
    );
}

#[test]
fn after_the_heartbeat_monitor_trips_a_reset_instance_reconnects_to_the_rig_at_once() {
    let dcpx = description("link-reset-heartbeat.dcpx", "200");
    let emulator = Emulator::start(&["--heartbeat-ms", "200", "--max-runs", "2"]);
    // a heartbeat every second for a monitor of 200 ms: the rig trips while the importer steps
    let fault = fault_then_reset(
        &emulator,
        &dcpx,
        |s| assert_eq!(s.set_real(vr::real::RIG_HEARTBEAT_PERIOD, 1.0), OK),
        (usize::MAX, Duration::ZERO),
    );
    fault_and_account(
        emulator,
        &fault,
        &["error state", "ERROR"],
        &["runs 2 ", " faults 1 "],
    );
}

#[test]
fn after_the_silence_limit_trips_a_reset_instance_reconnects_to_the_rig_at_once() {
    let dcpx = description("link-reset-silence.dcpx", "500");
    let emulator = Emulator::start(&["--silence-ms", "50", "--max-runs", "2"]);
    // the importer away for 400 ms: the heartbeat thread sends every 250 ms, more than the
    // rig's 50 ms silence limit
    let fault = fault_then_reset(&emulator, &dcpx, |_| {}, (30, Duration::from_millis(400)));
    fault_and_account(
        emulator,
        &fault,
        &["error state", "ERROR"],
        &["runs 2 ", " faults 1 "],
    );
}

#[test]
fn after_the_rig_restarts_a_reset_instance_reconnects_to_it_at_once() {
    let dcpx = description("link-reset-restart.dcpx", "500");
    let emulator = Emulator::start(&["--restart-after-steps", "50", "--max-runs", "1"]);
    let fault = fault_then_reset(&emulator, &dcpx, |_| {}, (usize::MAX, Duration::ZERO));
    fault_and_account(
        emulator,
        &fault,
        &["restarted"],
        &["runs 1 ", " restarts 1 "],
    );
}

#[test]
fn a_connection_that_gave_up_leaves_the_rig_free_for_the_next_one() {
    let dcpx = description("link-gave-up.dcpx", "500");
    // the rig takes 5 ms before it handles each datagram; the first master waits 0.1 ms for an
    // answer and never resends: the rig registers it after it has given up
    let emulator = Emulator::start(&["--spike-probability", "1", "--spike-ms", "5"]);
    let s = instance(emulator.port, &dcpx);
    assert_eq!(s.set_integer(vr::integer::RIG_RETRIES, 0), OK);
    assert_eq!(s.set_real(vr::real::RIG_REPLY_TIMEOUT, 1e-4), OK);
    assert_eq!(connect(&s), ERROR, "{}", s.log.dump());
    let gave_up = s
        .log
        .find(&["fmi2ExitInitializationMode", "the rig"])
        .unwrap()
        .text;
    let began = Instant::now();
    assert_eq!(s.reset(), OK, "{}", s.log.dump());
    point_again(&s, emulator.port, &dcpx);
    assert_eq!(connect(&s), OK, "after: {gave_up}\n{}", s.log.dump());
    assert!(
        began.elapsed() < Duration::from_secs(3),
        "{:?}",
        began.elapsed()
    );
    let mut k = 0;
    assert_eq!(
        steps(&s, &mut k, 20, Duration::ZERO),
        Ok(()),
        "{}",
        s.log.dump()
    );
    assert_eq!(s.terminate(), OK, "{}", s.log.dump());
}

#[test]
fn a_rig_serving_another_master_tells_a_second_one_so_and_keeps_serving_the_first() {
    let dcpx = description("link-taken.dcpx", "500");
    let emulator = Emulator::start(&[]);
    let first = proxy(&emulator, &dcpx);
    let second = instance(emulator.port, &dcpx);
    assert_eq!(connect(&second), ERROR, "{}", second.log.dump());
    let e = second
        .log
        .find(&["fmi2ExitInitializationMode", "the rig"])
        .unwrap()
        .text;
    // refused at once (0x1003), not three reply timeouts of silence
    assert!(
        e.contains("registered to another master") && !e.contains("no answer"),
        "{e}"
    );
    let mut k = 0;
    assert_eq!(
        steps(&first, &mut k, 20, Duration::ZERO),
        Ok(()),
        "{}",
        first.log.dump()
    );
    assert_eq!(first.terminate(), OK, "{}", first.log.dump());
}

#[test]
fn the_trace_has_each_steps_number_in_its_run_and_the_torques_it_ran_on() {
    let dcpx = description("link-trace.dcpx", "500");
    let trace = test_support::scratch_dir("rig-emulator", "trace").join("trace.csv");
    let emulator = Emulator::start(&["--trace", trace.to_str().unwrap(), "--max-runs", "2"]);
    for _ in 0..2 {
        let s = proxy(&emulator, &dcpx);
        let mut k = 0;
        assert_eq!(
            steps(&s, &mut k, 30, Duration::ZERO),
            Ok(()),
            "{}",
            s.log.dump()
        );
        assert_eq!(s.terminate(), OK, "{}", s.log.dump());
    }
    drop(emulator.report());
    let text = std::fs::read_to_string(&trace).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 60, "{text}");
    for (i, line) in lines.iter().enumerate() {
        let k = i % 30;
        let f: Vec<&str> = line.split(',').collect();
        // numbered from 1 in each run; the torque as set, to the bit
        assert_eq!(f[0], (k + 1).to_string(), "{line}");
        let u1: f64 = f[1].parse().unwrap();
        assert_eq!(
            u1.to_bits(),
            (0.1 * (k as f64 * 0.01).sin()).to_bits(),
            "{line}"
        );
        assert_eq!(f[2], "0.0", "{line}");
    }
}
