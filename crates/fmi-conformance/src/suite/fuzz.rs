//! Random call sequences over the C ABI (proptest): any order of entry points, any value
//! references (declared or not), any values (NaN, infinities, the extremes of f64, values
//! outside min/max), any step sizes and communication points, garbage FMU states. Every call
//! must return a defined status in bounded time; an fmi2OK from fmi2GetReal carries finite
//! numbers; and whatever happened, fmi2Reset brings the instance back to a working one.

use super::*;
use proptest::prelude::*;
use proptest::test_runner::{Config, TestCaseError, TestRunner};
use std::time::{Duration, Instant};

/// Cases per FMU and the longest sequence; with the per-call budget below this bounds the
/// harness's run time.
const CASES: u32 = 200;
const MAX_CALLS: usize = 40;
/// A single call taking longer than this fails the case (the work limits make every call
/// short; a loop without a bound would show here).
const CALL_BUDGET: Duration = Duration::from_secs(10);

#[derive(Clone, Debug)]
enum Op {
    Setup(f64),
    Enter,
    Exit,
    Terminate,
    Reset,
    SetReal(usize, f64),
    SetInteger(usize, i32),
    GetReal(usize),
    GetBoolean(usize),
    DoStep(f64, f64),
    GetSetFreeState,
    DeserializeGarbage(Vec<u8>),
    SerializeRoundTrip,
}

/// A hostile or ordinary f64: the values every random sequence draws from (the Model Exchange
/// sequences too).
pub(crate) fn value() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(0.0),
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(f64::MAX),
        Just(f64::MIN_POSITIVE),
        Just(5e-324),
        Just(1e300),
        -10.0..10.0f64,
        -1e9..1e9f64,
    ]
}

fn op() -> impl Strategy<Value = Op> {
    prop_oneof![
        value().prop_map(Op::Setup),
        Just(Op::Enter),
        Just(Op::Exit),
        Just(Op::Terminate),
        Just(Op::Reset),
        (any::<usize>(), value()).prop_map(|(i, x)| Op::SetReal(i, x)),
        (any::<usize>(), any::<i32>()).prop_map(|(i, x)| Op::SetInteger(i, x)),
        any::<usize>().prop_map(Op::GetReal),
        any::<usize>().prop_map(Op::GetBoolean),
        (
            value(),
            prop_oneof![Just(0.002), Just(1e6), Just(-1.0), value()]
        )
            .prop_map(|(t, h)| Op::DoStep(t, h)),
        Just(Op::GetSetFreeState),
        proptest::collection::vec(any::<u8>(), 0..64).prop_map(Op::DeserializeGarbage),
        Just(Op::SerializeRoundTrip),
    ]
}

/// A value reference of type `ty`: mostly declared ones, sometimes an unknown one.
fn pick(t: &Target, ty: Fmi2Type, i: usize) -> u32 {
    let vrs: Vec<u32> = t.vars().filter(|v| v.ty == ty).map(|v| v.vr).collect();
    if vrs.is_empty() || i.is_multiple_of(7) {
        t.unknown_vr(ty)
    } else {
        vrs[i % vrs.len()]
    }
}

fn valid(status: fmi2Status) -> bool {
    (OK..=fmi2Status_fmi2Pending).contains(&status)
}

fn apply(t: &Target, s: &Instance, op: &Op) -> Result<(), TestCaseError> {
    let started = Instant::now();
    let status = match op {
        // SAFETY: s.c is a live instance.
        Op::Setup(start) => unsafe { (s.api.setup_experiment)(s.c, 0, 0.0, *start, 0, 0.0) },
        Op::Enter => s.enter_init(),
        Op::Exit => s.exit_init(),
        Op::Terminate => s.terminate(),
        Op::Reset => s.reset(),
        Op::SetReal(i, x) => s.set_real(pick(t, Fmi2Type::Real, *i), *x),
        Op::SetInteger(i, x) => s.set_integer(pick(t, Fmi2Type::Integer, *i), *x),
        Op::GetReal(i) => match s.get_real(pick(t, Fmi2Type::Real, *i)) {
            Ok(x) => {
                prop_assert!(x.is_finite(), "fmi2GetReal returned OK with {x}");
                OK
            }
            Err(st) => st,
        },
        Op::GetBoolean(i) => s
            .get_boolean(pick(t, Fmi2Type::Boolean, *i))
            .map_or_else(|st| st, |_| OK),
        Op::DoStep(time, h) => s.do_step(*time, *h),
        Op::GetSetFreeState => match s.get_state() {
            Ok(mut st) => {
                let r = s.set_state(st);
                s.free_state(&mut st);
                r
            }
            Err(e) => e,
        },
        Op::DeserializeGarbage(bytes) => {
            let mut st: fmi2FMUstate = std::ptr::null_mut();
            let r = s.deserialize(bytes, &mut st);
            prop_assert!(r != OK || !st.is_null());
            if !st.is_null() {
                s.free_state(&mut st);
            }
            r
        }
        Op::SerializeRoundTrip => match s.get_state() {
            Ok(mut st) => {
                let bytes = s.serialize(st);
                let mut back: fmi2FMUstate = std::ptr::null_mut();
                let r = s.deserialize(&bytes, &mut back);
                prop_assert_eq!(r, OK, "a state this FMU serialised must deserialise");
                s.free_state(&mut back);
                s.free_state(&mut st);
                r
            }
            Err(e) => e,
        },
    };
    prop_assert!(valid(status), "{op:?} returned status {status}");
    prop_assert!(
        started.elapsed() < CALL_BUDGET,
        "{op:?} took {:?}",
        started.elapsed()
    );
    Ok(())
}

/// The whole harness runs on a thread watched from here: a call that never returns fails the
/// test after `WATCHDOG` instead of hanging it.
const WATCHDOG: Duration = Duration::from_secs(300);

/// Conformance check: random call sequences end in defined states.
pub fn random_call_sequences_end_in_defined_states(t: &Target) {
    let t = *t;
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let result = std::panic::catch_unwind(|| run_sequences(&t));
        let _ = tx.send(result);
    });
    match rx.recv_timeout(WATCHDOG) {
        Ok(Ok(())) => {}
        Ok(Err(panic)) => std::panic::resume_unwind(panic),
        Err(_) => {
            panic!("random call sequences: no answer within {WATCHDOG:?} (a call does not return)")
        }
    }
}

fn run_sequences(t: &Target) {
    let mut runner = TestRunner::new(Config {
        cases: CASES,
        failure_persistence: None,
        ..Config::default()
    });
    let strategy = proptest::collection::vec(op(), 1..MAX_CALLS);
    runner
        .run(&strategy, |ops| {
            let s = t.instance("fuzz");
            for op in &ops {
                apply(t, &s, op)?;
            }
            // whatever happened, reset gives a working instance
            prop_assert_eq!(s.reset(), OK, "{}", s.log.dump());
            s.initialize();
            prop_assert_eq!(s.do_step(0.0, t.step), OK, "{}", s.log.dump());
            for e in s.log.entries() {
                prop_assert_eq!(&e.format, "%s");
            }
            Ok(())
        })
        .unwrap_or_else(|e| panic!("{e}"));
}
