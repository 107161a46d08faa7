//! The checks of the FMI 3.0 suite (module documentation of `conformance::fmi3`). Each takes
//! a [`Target`] and panics with the FMU's log when the FMU does not do what FMI 3.0.2 says.

use super::*;
use fmi_slave::description::{Causality, Fmi2Type, Start, Variability, Variable};
use fmi_slave::fmi3::{TIME_VALUE_REFERENCE, value_reference};
use proptest::prelude::*;
use proptest::test_runner::{Config, TestCaseError, TestRunner};

fn vr3(v: &Variable) -> u32 {
    value_reference(v.ty, v.vr)
}

impl Target {
    fn vars(&self) -> impl Iterator<Item = &'static Variable> + '_ {
        self.description.variables.iter()
    }

    fn real_inputs(&self) -> Vec<&'static Variable> {
        self.vars()
            .filter(|v| v.ty == Fmi2Type::Real && v.causality == Causality::Input)
            .collect()
    }

    /// Every Real the FMU can be asked for (all but none: every Real is readable).
    fn reals(&self) -> Vec<u32> {
        self.vars()
            .filter(|v| v.ty == Fmi2Type::Real)
            .map(|v| v.vr)
            .collect()
    }

    /// The value of input `i` at step `k`: a small deterministic stimulus inside min/max.
    fn stimulus(&self, v: &Variable, i: usize, k: usize) -> f64 {
        let start = match v.start {
            Start::Real(x) => x,
            _ => 0.0,
        };
        let t = k as f64 * self.step;
        let mut x = start + 0.02 * ((1.0 + 0.37 * i as f64) * 5.0 * t).sin();
        if let Some(min) = v.min {
            x = x.max(min);
        }
        if let Some(max) = v.max {
            x = x.min(max);
        }
        x
    }
}

/// Drives a fresh instance to `state` (0 Instantiated, 1 InitializationMode, 2 StepMode,
/// 3 Terminated).
fn in_state(t: &Target, state: usize) -> Instance {
    let s = t.instance("probe");
    if state >= 1 {
        assert_eq!(s.enter_init(0.0, None), OK, "{}", s.log.dump());
    }
    if state >= 2 {
        assert_eq!(s.exit_init(), OK, "{}", s.log.dump());
    }
    if state >= 3 {
        assert_eq!(s.terminate(), OK, "{}", s.log.dump());
    }
    s
}

const STATE_NAMES: [&str; 4] = [
    "Instantiated",
    "InitializationMode",
    "StepMode",
    "Terminated",
];

/// fmi3GetVersion is "3.0"; fmi3InstantiateCoSimulation refuses what it must (a blank name, a
/// wrong or NULL token, eventModeUsed without event mode, required intermediate variables),
/// each with the reason logged, and accepts earlyReturnAllowed and a NULL logger; the Model
/// Exchange and Scheduled Execution instantiations answer NULL with the reason.
pub fn fmi3_version_and_instantiation(t: &Target) {
    // SAFETY: fmi3GetVersion returns a static NUL-terminated string.
    let v = unsafe { CStr::from_ptr((t.api.get_version.unwrap())()) };
    assert_eq!(v.to_str().unwrap(), "3.0");
    let token = t.description.guid;
    let good = Instantiation {
        name: "ok",
        token: Some(token),
        logging_on: false,
        event_mode_used: false,
        early_return_allowed: false,
        required: &[],
        with_logger: true,
    };
    let refused = [
        (Instantiation { name: "  ", ..good }, "instanceName"),
        (
            Instantiation {
                token: Some("{00000000-0000-0000-0000-000000000000}"),
                ..good
            },
            "wrong instantiationToken",
        ),
        (
            Instantiation {
                token: None,
                ..good
            },
            "instantiationToken is NULL",
        ),
        (
            Instantiation {
                event_mode_used: true,
                ..good
            },
            "hasEventMode",
        ),
        (
            Instantiation {
                required: &[0],
                ..good
            },
            "requiredIntermediateVariables",
        ),
    ];
    for (how, needle) in refused {
        match Instance::with(t.api, how) {
            Ok(_) => panic!("{how:?} was accepted"),
            Err(log) => {
                let e = log
                    .find(&["fmi3InstantiateCoSimulation", needle])
                    .unwrap_or_else(|| {
                        panic!("{how:?}: no message with {needle}:\n{}", log.dump())
                    });
                assert_eq!(e.status, ERROR);
            }
        }
    }
    for how in [
        Instantiation {
            early_return_allowed: true,
            ..good
        },
        Instantiation {
            with_logger: false,
            ..good
        },
    ] {
        let s = t
            .instance_with(how)
            .unwrap_or_else(|l| panic!("{how:?}:\n{}", l.dump()));
        s.initialize(0.0);
        let r = s.do_step(0.0, t.step);
        assert!(r.status == OK || r.status == WARNING, "{how:?}: {r:?}");
        assert!(!r.early_return);
    }
    other_instantiations_are_refused(t, token);
}

/// fmi3InstantiateModelExchange and fmi3InstantiateScheduledExecution answer NULL, the reason
/// logged.
fn other_instantiations_are_refused(t: &Target, token: &str) {
    let name = CString::new("me").unwrap();
    let tok = CString::new(token).unwrap();
    let log = LogSink::new();
    let env = &*log as *const LogSink as *mut c_void;
    // SAFETY: valid strings, the sink alive for the call.
    let me = unsafe {
        (t.api.instantiate_model_exchange.unwrap())(
            name.as_ptr(),
            tok.as_ptr(),
            std::ptr::null(),
            false,
            false,
            env,
            Some(log_message),
        )
    };
    assert!(me.is_null());
    assert!(
        log.find(&["fmi3InstantiateModelExchange", "ModelExchange"])
            .is_some(),
        "{}",
        log.dump()
    );
    // SAFETY: as above.
    let se = unsafe {
        (t.api.instantiate_scheduled_execution.unwrap())(
            name.as_ptr(),
            tok.as_ptr(),
            std::ptr::null(),
            false,
            false,
            env,
            Some(log_message),
            None,
            None,
            None,
        )
    };
    assert!(se.is_null());
    assert!(
        log.find(&["ScheduledExecution"]).is_some(),
        "{}",
        log.dump()
    );
}

type Probe = fn(&Target, &Instance) -> fmi3Status;
type Call = fn(&Instance) -> fmi3Status;

fn probe_get(_: &Target, s: &Instance) -> fmi3Status {
    s.get_f64(&[]).err().unwrap_or(OK)
}
fn probe_set(_: &Target, s: &Instance) -> fmi3Status {
    s.set_f64(&[], &[])
}
fn probe_logging(_: &Target, s: &Instance) -> fmi3Status {
    s.set_debug_logging(true, &[])
}
fn probe_reset(_: &Target, s: &Instance) -> fmi3Status {
    s.reset()
}
fn probe_state(_: &Target, s: &Instance) -> fmi3Status {
    match s.get_state() {
        Ok(mut st) => s.free_state(&mut st),
        Err(e) => e,
    }
}
fn probe_enter(_: &Target, s: &Instance) -> fmi3Status {
    s.enter_init(0.0, None)
}
fn probe_exit(_: &Target, s: &Instance) -> fmi3Status {
    s.exit_init()
}
fn probe_terminate(_: &Target, s: &Instance) -> fmi3Status {
    s.terminate()
}
fn probe_step(t: &Target, s: &Instance) -> fmi3Status {
    s.do_step(0.0, t.step).status
}
fn probe_directional(_: &Target, s: &Instance) -> fmi3Status {
    let mut out = [0.0];
    // SAFETY: a live instance; empty inputs, a one-element output the FMU does not touch.
    unsafe {
        (s.api.get_directional_derivative.unwrap())(
            s.c,
            std::ptr::null(),
            0,
            std::ptr::null(),
            0,
            std::ptr::null(),
            0,
            out.as_mut_ptr(),
            0,
        )
    }
}
fn probe_output_derivatives(_: &Target, s: &Instance) -> fmi3Status {
    // SAFETY: a live instance and an empty request.
    unsafe {
        (s.api.get_output_derivatives.unwrap())(
            s.c,
            std::ptr::null(),
            0,
            std::ptr::null(),
            std::ptr::null_mut(),
            0,
        )
    }
}
fn probe_event_mode(_: &Target, s: &Instance) -> fmi3Status {
    // SAFETY: a live instance.
    unsafe { (s.api.enter_event_mode.unwrap())(s.c) }
}

/// Every state-dependent function in every state of a Co-Simulation FMU without event mode,
/// against the "allowed function calls" of FMI 3.0.2 sections 2.3 and 4.2 written out here: an
/// illegal call is fmi3Error with "illegal call sequence (called in state <name>)" and leaves
/// the instance in Terminated (section 2.3.1); a legal one is not refused for its state (it may
/// still fail for a capability the FMU lacks).
pub fn fmi3_state_table(t: &Target) {
    #[rustfmt::skip]
    let rows: [(&str, Probe, &str); 12] = [
        //                                                        I  IM SM T
        ("fmi3GetFloat64",                probe_get,              "x  x  x  x"),
        ("fmi3SetFloat64",                probe_set,              "x  x  x  ."),
        ("fmi3SetDebugLogging",           probe_logging,          "x  x  x  x"),
        ("fmi3Reset",                     probe_reset,            "x  x  x  x"),
        ("fmi3GetFMUState",               probe_state,            "x  x  x  x"),
        ("fmi3EnterInitializationMode",   probe_enter,            "x  .  .  ."),
        ("fmi3ExitInitializationMode",    probe_exit,             ".  x  .  ."),
        ("fmi3Terminate",                 probe_terminate,        ".  .  x  ."),
        ("fmi3DoStep",                    probe_step,             ".  .  x  ."),
        ("fmi3GetDirectionalDerivative",  probe_directional,      ".  x  x  x"),
        ("fmi3GetOutputDerivatives",      probe_output_derivatives, ".  .  x  x"),
        ("fmi3EnterEventMode",            probe_event_mode,       "x  x  x  x"),
    ];
    for (function, probe, row) in rows {
        for (state, mark) in row.split_whitespace().enumerate() {
            let s = in_state(t, state);
            s.log.clear();
            let status = probe(t, &s);
            let illegal = s.logged(&["illegal call sequence"]);
            if mark == "x" {
                assert!(
                    !illegal,
                    "{function} in {}: refused for its state\n{}",
                    STATE_NAMES[state],
                    s.log.dump()
                );
            } else {
                let needle = format!(
                    "illegal call sequence (called in state {})",
                    STATE_NAMES[state]
                );
                s.assert_error(status, &[function, &needle]);
                s.log.clear();
                let after = s.set_f64(&[], &[]);
                s.assert_error(after, &["called in state Terminated"]);
            }
        }
    }
}

/// After an fmi3Error the instance is Terminated (section 2.3.1): values can still be read,
/// nothing can be set or stepped, and fmi3Reset brings back a working instance with its start
/// values.
pub fn fmi3_an_error_leads_to_terminated_and_reset_recovers(t: &Target) {
    let s = t.instance("error");
    s.initialize(0.0);
    s.assert_error(
        s.get_f64(&[9_999]).unwrap_err(),
        &["unknown value reference 9999 for type Float64"],
    );
    let reals = t.reals();
    let read = s
        .get_f64(&reals)
        .unwrap_or_else(|e| panic!("get after error: {e}\n{}", s.log.dump()));
    assert!(read.iter().all(|x| x.is_finite()));
    s.log.clear();
    s.assert_error(
        s.do_step(0.0, t.step).status,
        &["called in state Terminated"],
    );
    assert_eq!(s.reset(), OK, "{}", s.log.dump());
    let fresh = t.instance("fresh");
    assert_eq!(
        s.get_f64(&reals).unwrap(),
        fresh.get_f64(&reals).unwrap(),
        "after fmi3Reset the start values must be back"
    );
    s.initialize(0.0);
    let r = s.do_step(0.0, t.step);
    assert!(r.status == OK || r.status == WARNING, "{}", s.log.dump());
}

/// Every variable answers at its FMI 3.0 value reference (the FMI 2.0 one plus its type's
/// offset) through the getter of its FMI 3.0 type, with the value the FMI 2.0 interface gives;
/// the same number through another type's getter is unknown; a message about a variable names
/// its FMI 3.0 reference.
pub fn fmi3_value_references_follow_the_offset_rule(t: &Target) {
    let s = t.instance("values");
    assert_eq!(s.enter_init(0.0, None), OK, "{}", s.log.dump());
    let two = t.fmi2_instance("values2");
    assert_eq!(two.setup(0.0), crate::OK);
    assert_eq!(two.enter_init(), crate::OK);
    for v in t.vars() {
        let r = vr3(v);
        if t.own_per_instance.contains(&v.name) {
            continue;
        }
        match v.ty {
            Fmi2Type::Real => {
                let x3 = s
                    .get_f64(&[r])
                    .unwrap_or_else(|e| panic!("{}: {e}\n{}", v.name, s.log.dump()))[0];
                let x2 = two.get_real(v.vr).unwrap();
                assert_eq!(x3.to_bits(), x2.to_bits(), "{}", v.name);
                s.log.clear();
            }
            Fmi2Type::Integer => {
                let x3 = s
                    .get_i32(&[r])
                    .unwrap_or_else(|e| panic!("{}: {e}\n{}", v.name, s.log.dump()))[0];
                assert_eq!(x3, two.get_integer(v.vr).unwrap(), "{}", v.name);
            }
            Fmi2Type::Boolean => {
                let x3 = s
                    .get_bool(&[r])
                    .unwrap_or_else(|e| panic!("{}: {e}\n{}", v.name, s.log.dump()))[0];
                assert_eq!(x3, two.get_boolean(v.vr).unwrap(), "{}", v.name);
            }
            Fmi2Type::String => {
                s.get_str(&[r])
                    .unwrap_or_else(|e| panic!("{}: {e}\n{}", v.name, s.log.dump()));
            }
        }
    }
    // the reference of a Real through the Int32 getter is another type's: unknown
    if let Some(real) = t.vars().find(|v| v.ty == Fmi2Type::Real) {
        let r = vr3(real);
        let st = s.get_i32(&[r]).unwrap_err();
        s.assert_error(
            st,
            &[&format!("unknown value reference {r} for type Int32")],
        );
    }
    // a value outside min/max is named by its FMI 3.0 reference
    let bounded = t.vars().find(|v| {
        v.max.is_some()
            && matches!(v.causality, Causality::Parameter | Causality::Input)
            && v.variability != Variability::Constant
            && matches!(v.ty, Fmi2Type::Real | Fmi2Type::Integer)
    });
    if let Some(v) = bounded {
        let s = t.instance("bounds");
        let over = v.max.unwrap() + 1.0;
        let st = match v.ty {
            Fmi2Type::Real => s.set_f64(&[vr3(v)], &[over]),
            _ => s.set_i32(&[vr3(v)], &[over as i32]),
        };
        s.assert_error(
            st,
            &[
                &format!("value reference {} ({})", vr3(v), v.name),
                "outside",
            ],
        );
    }
    // a parameter set through FMI 3.0 reads back
    if let Some(p) = t.vars().find(|v| {
        v.ty == Fmi2Type::Real
            && v.causality == Causality::Parameter
            && v.variability != Variability::Constant
    }) {
        let s = t.instance("param");
        let x = match (p.min, p.max) {
            (Some(a), Some(b)) => 0.5 * (a + b),
            (Some(a), None) => a + 1.0,
            (None, Some(b)) => b - 1.0,
            (None, None) => 0.75,
        };
        assert_eq!(
            s.set_f64(&[vr3(p)], &[x]),
            OK,
            "{}: {}",
            p.name,
            s.log.dump()
        );
        assert_eq!(s.get_f64(&[vr3(p)]).unwrap(), vec![x], "{}", p.name);
    }
}

/// `time` (Float64, value reference 40000) reads as the FMU's time in every state, alone or in
/// a request with model variables (which keep their values), and cannot be set.
pub fn fmi3_time_is_the_independent_variable(t: &Target) {
    let s = t.instance("time");
    assert_eq!(s.get_f64(&[TIME_VALUE_REFERENCE]).unwrap(), vec![0.0]);
    assert_eq!(s.enter_init(0.25, None), OK, "{}", s.log.dump());
    assert_eq!(s.get_f64(&[TIME_VALUE_REFERENCE]).unwrap(), vec![0.25]);
    assert_eq!(s.exit_init(), OK);
    let reals = t.reals();
    for k in 0..5 {
        let t0 = 0.25 + k as f64 * t.step;
        let r = s.do_step(t0, t.step);
        assert!(r.status == OK || r.status == WARNING, "{}", s.log.dump());
    }
    let now = s.get_f64(&[TIME_VALUE_REFERENCE]).unwrap()[0];
    // the end of the last step: its communication point plus its size
    let expected = (0.25 + 4.0 * t.step) + t.step;
    assert_eq!(now.to_bits(), expected.to_bits());
    let alone = s.get_f64(&reals).unwrap();
    let mut mixed = vec![TIME_VALUE_REFERENCE];
    mixed.extend(&reals);
    mixed.push(TIME_VALUE_REFERENCE);
    let both = s.get_f64(&mixed).unwrap();
    assert_eq!(both[0], now);
    assert_eq!(both[both.len() - 1], now);
    assert_eq!(&both[1..both.len() - 1], &alone[..]);
    s.assert_error(
        s.set_f64(&[TIME_VALUE_REFERENCE], &[1.0]),
        &["40000 (time)", "cannot be set"],
    );
}

/// nValues must equal nValueReferences (every variable is a scalar); a NULL array with
/// elements and a NULL output of fmi3DoStep are errors naming the argument.
pub fn fmi3_counts_and_null_pointers_are_checked(t: &Target) {
    let reals = t.reals();
    let s = t.instance("counts");
    let mut out = vec![0.0; reals.len() + 1];
    // SAFETY: a live instance; `out` holds one more element than asked for.
    let st = unsafe {
        (t.api.get_float64.unwrap())(
            s.c,
            reals.as_ptr(),
            reals.len(),
            out.as_mut_ptr(),
            out.len(),
        )
    };
    s.assert_error(st, &["nValues", "nValueReferences"]);
    let s = t.instance("null");
    // SAFETY: a live instance; NULL arrays are what is checked.
    let st = unsafe { (t.api.get_float64.unwrap())(s.c, std::ptr::null(), 1, out.as_mut_ptr(), 1) };
    s.assert_error(st, &["vr is NULL"]);
    let s = t.instance("null-step");
    s.initialize(0.0);
    let (mut a, mut b, mut last) = (false, false, 0.0);
    // SAFETY: a live instance; eventHandlingNeeded is NULL on purpose.
    let st = unsafe {
        (t.api.do_step.unwrap())(
            s.c,
            0.0,
            t.step,
            false,
            std::ptr::null_mut(),
            &mut a,
            &mut b,
            &mut last,
        )
    };
    s.assert_error(st, &["eventHandlingNeeded is NULL"]);
}

/// fmi3DoStep completes every step: no event, no early return, no termination request, and
/// lastSuccessfulTime is t + h; a step from the wrong point or past the stop time is an error
/// that leaves lastSuccessfulTime at the FMU's time.
pub fn fmi3_do_step_reports_a_completed_step(t: &Target) {
    let s = t.instance("steps");
    assert_eq!(s.enter_init(0.0, Some(10.0 * t.step)), OK);
    assert_eq!(s.exit_init(), OK);
    let mut now = 0.0;
    for _ in 0..10 {
        let r = s.do_step(now, t.step);
        assert!(r.status == OK || r.status == WARNING, "{}", s.log.dump());
        assert!(
            !r.event_handling_needed && !r.early_return && !r.terminate_simulation,
            "{r:?}"
        );
        assert_eq!(r.last_successful_time.to_bits(), (now + t.step).to_bits());
        now += t.step;
    }
    let r = s.do_step(now, t.step);
    s.assert_error(r.status, &["stopTime"]);
    assert_eq!(r.last_successful_time, now);
    let s = t.instance("wrong-point");
    s.initialize(0.0);
    let r = s.do_step(1.0, t.step);
    s.assert_error(r.status, &["does not match the end of the last step"]);
    assert_eq!(r.last_successful_time, 0.0);
}

/// The FMI 3.0 and FMI 2.0 interfaces of one binary, driven alike, give the same value of every
/// Real at every communication point, bit for bit.
pub fn fmi3_runs_bit_for_bit_like_fmi2(t: &Target) {
    let three = t.instance("three");
    let two = t.fmi2_instance("two");
    three.initialize(0.0);
    assert_eq!(two.setup(0.0), crate::OK);
    assert_eq!(two.enter_init(), crate::OK);
    assert_eq!(two.exit_init(), crate::OK);
    let reals = t.reals();
    let inputs = t.real_inputs();
    for k in 0..200 {
        for (i, v) in inputs.iter().enumerate() {
            let x = t.stimulus(v, i, k);
            assert_eq!(three.set_f64(&[vr3(v)], &[x]), OK, "{}", three.log.dump());
            assert_eq!(two.set_real(v.vr, x), crate::OK);
        }
        let now = k as f64 * t.step;
        let r = three.do_step(now, t.step);
        assert!(
            r.status == OK || r.status == WARNING,
            "{}",
            three.log.dump()
        );
        let st = two.do_step(now, t.step);
        assert!(st == crate::OK || st == crate::WARNING);
        let a = three.get_f64(&reals).unwrap();
        let b = two.get_reals(&reals);
        for ((x, y), vr) in a.iter().zip(&b).zip(&reals) {
            assert_eq!(
                x.to_bits(),
                y.to_bits(),
                "Real {vr} at step {k}: {x} (FMI 3.0) vs {y} (FMI 2.0)"
            );
        }
    }
}

/// fmi3GetFMUState / fmi3SetFMUState and their serialised form continue a run bit for bit; an
/// FMU that declares canGetAndSetFMUstate false refuses them, naming the flag.
pub fn fmi3_fmu_state_round_trips_bit_for_bit(t: &Target) {
    let s = t.instance("state");
    s.initialize(0.0);
    if !t.description.can_get_and_set_fmu_state {
        s.assert_error(s.get_state().unwrap_err(), &["canGetAndSetFMUstate"]);
        return;
    }
    let reals = t.reals();
    let inputs = t.real_inputs();
    let run = |from: usize, to: usize| -> Vec<Vec<f64>> {
        (from..to)
            .map(|k| {
                for (i, v) in inputs.iter().enumerate() {
                    assert_eq!(s.set_f64(&[vr3(v)], &[t.stimulus(v, i, k)]), OK);
                }
                let r = s.do_step(k as f64 * t.step, t.step);
                assert!(r.status == OK || r.status == WARNING, "{}", s.log.dump());
                s.get_f64(&reals).unwrap()
            })
            .collect()
    };
    run(0, 50);
    let mut saved = s.get_state().unwrap();
    let bytes = s.serialize(saved).unwrap();
    let first = run(50, 100);
    assert_eq!(s.set_state(saved), OK, "{}", s.log.dump());
    let again = run(50, 100);
    assert_eq!(first, again, "fmi3SetFMUState must continue bit for bit");
    let mut back = s.deserialize(&bytes).unwrap();
    assert_eq!(s.set_state(back), OK);
    assert_eq!(
        run(50, 100),
        first,
        "a deserialised state must continue bit for bit"
    );
    assert_eq!(s.free_state(&mut back), OK);
    // the state itself where the address of its variable belongs (as fmusim 0.0.39 passes it):
    // an error that frees nothing, in an instance of its own (an error ends an instance)
    let wrong = t.instance("state-wrong-handle");
    wrong.initialize(0.0);
    // SAFETY: a live instance; `saved` is a live state, passed (wrongly) as the address of one.
    let status =
        unsafe { (wrong.api.free_fmu_state.unwrap())(wrong.c, saved as *mut fmi3FMUState) };
    wrong.assert_error(status, &["fmi3FreeFMUState", "the FMU state itself"]);
    assert_eq!(s.set_state(saved), OK, "the state survived");
    assert_eq!(s.free_state(&mut saved), OK);
    assert!(saved.is_null() && back.is_null());
    s.assert_error(
        s.deserialize(b"not a state").unwrap_err(),
        &["fmi3DeserializeFMUState"],
    );
}

/// loggingOn = false: no message but errors (section 2.3.1 disables logging; errors still go
/// out, as the Reference FMUs do). loggingOn = true: the call trace in logCalls.
/// fmi3SetDebugLogging switches categories and refuses an undeclared one by name.
pub fn fmi3_logging_follows_logging_on_and_set_debug_logging(t: &Target) {
    let quiet = t.instance("quiet");
    quiet.initialize(0.0);
    let _ = quiet.do_step(0.0, t.step);
    assert!(
        quiet.log.entries().is_empty(),
        "loggingOn=false, yet:\n{}",
        quiet.log.dump()
    );
    let _ = quiet.get_f64(&[9_999]);
    let e = quiet.log.entries();
    assert_eq!(e.len(), 1, "{}", quiet.log.dump());
    assert_eq!(
        (e[0].status, e[0].category.as_str()),
        (ERROR, "logStatusError")
    );

    let how = Instantiation {
        name: "loud",
        token: Some(t.description.guid),
        logging_on: true,
        event_mode_used: false,
        early_return_allowed: false,
        required: &[],
        with_logger: true,
    };
    let loud = t
        .instance_with(how)
        .unwrap_or_else(|l| panic!("{}", l.dump()));
    loud.initialize(0.0);
    let _ = loud.do_step(0.0, t.step);
    let trace = loud
        .log
        .find(&["fmi3DoStep"])
        .unwrap_or_else(|| panic!("no trace of fmi3DoStep:\n{}", loud.log.dump()));
    assert_eq!(trace.category, "logCalls");
    assert_eq!(loud.set_debug_logging(false, &[]), OK);
    loud.log.clear();
    let _ = loud.do_step(t.step, t.step);
    assert!(
        loud.log.find(&["fmi3DoStep"]).is_none(),
        "{}",
        loud.log.dump()
    );
    let st = loud.set_debug_logging(true, &["noSuchCategory"]);
    loud.assert_error(st, &["noSuchCategory"]);
}

/// The types no variable has (Float32, UInt64, Binary) answer an empty request and refuse any
/// reference; the functions of capabilities the FMU does not declare answer fmi3Error naming
/// the capability.
pub fn fmi3_types_and_capabilities_the_model_lacks_are_refused(t: &Target) {
    let s = t.instance("types");
    let mut f = [0f32];
    let mut u = [0u64];
    // SAFETY: a live instance, empty requests.
    unsafe {
        assert_eq!(
            (t.api.get_float32.unwrap())(s.c, std::ptr::null(), 0, f.as_mut_ptr(), 0),
            OK
        );
        assert_eq!(
            (t.api.get_uint64.unwrap())(s.c, std::ptr::null(), 0, u.as_mut_ptr(), 0),
            OK
        );
    }
    // SAFETY: a live instance, one reference and a one-element output.
    let st = unsafe { (t.api.get_float32.unwrap())(s.c, [0u32].as_ptr(), 1, f.as_mut_ptr(), 1) };
    s.assert_error(st, &["no Float32 variables"]);
    let checks: [(&str, Probe); 1] = [("hasEventMode is false", probe_event_mode)];
    for (needle, probe) in checks {
        let s = in_state(t, 2);
        s.assert_error(probe(t, &s), &[needle]);
    }
    let unsupported: [(&str, Call); 5] = [
        ("hasEventMode", |s| {
            // SAFETY: a live instance.
            unsafe { (s.api.enter_step_mode.unwrap())(s.c) }
        }),
        ("Model Exchange", |s| {
            let mut x = [0.0];
            // SAFETY: a live instance and a one-element buffer.
            unsafe { (s.api.get_continuous_states.unwrap())(s.c, x.as_mut_ptr(), 1) }
        }),
        ("hasEventMode", |s| {
            let mut b = [false; 5];
            let mut next = 0.0;
            let p = b.as_mut_ptr();
            // SAFETY: a live instance and writable outputs.
            unsafe {
                (s.api.update_discrete_states.unwrap())(
                    s.c,
                    p,
                    p.add(1),
                    p.add(2),
                    p.add(3),
                    p.add(4),
                    &mut next,
                )
            }
        }),
        ("no clocks", |s| {
            // SAFETY: a live instance and an empty request.
            unsafe {
                (s.api.get_interval_decimal.unwrap())(
                    s.c,
                    std::ptr::null(),
                    0,
                    std::ptr::null_mut(),
                    std::ptr::null_mut(),
                )
            }
        }),
        ("no Binary variables", |s| {
            let sizes = [1usize];
            let data = [b"x".as_ptr()];
            // SAFETY: a live instance, one reference and one binary value.
            unsafe {
                (s.api.set_binary.unwrap())(
                    s.c,
                    [0u32].as_ptr(),
                    1,
                    sizes.as_ptr(),
                    data.as_ptr(),
                    1,
                )
            }
        }),
    ];
    for (needle, call) in unsupported {
        let s = in_state(t, 2);
        s.assert_error(call(&s), &[needle]);
    }
}

#[derive(Clone, Debug)]
enum Op {
    Enter(f64),
    Exit,
    Terminate,
    Reset,
    Step { on_time: bool, h: f64 },
    GetReal(usize),
    SetInput(usize, f64),
    StateRoundTrip,
    EventMode,
}

fn op() -> impl Strategy<Value = Op> {
    let value = prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(1e300),
        -1.0..1.0f64
    ];
    prop_oneof![
        prop_oneof![Just(0.0), Just(f64::NAN), Just(-1.0), 0.0..5.0f64].prop_map(Op::Enter),
        Just(Op::Exit),
        Just(Op::Terminate),
        Just(Op::Reset),
        (
            any::<bool>(),
            prop_oneof![Just(0.002), Just(0.0), Just(-1.0), Just(f64::NAN)]
        )
            .prop_map(|(on_time, h)| Op::Step { on_time, h }),
        any::<usize>().prop_map(Op::GetReal),
        (any::<usize>(), value).prop_map(|(i, x)| Op::SetInput(i, x)),
        Just(Op::StateRoundTrip),
        Just(Op::EventMode),
    ]
}

/// The state of FMI 3.0 the suite predicts: 0 Instantiated, 1 InitializationMode, 2 StepMode,
/// 3 Terminated.
struct Prediction {
    state: usize,
    time: f64,
}

fn legal(op: &Op, state: usize) -> bool {
    match op {
        Op::Enter(_) => state == 0,
        Op::Exit => state == 1,
        Op::Terminate | Op::Step { .. } => state == 2,
        Op::SetInput(..) => state < 3,
        Op::Reset | Op::GetReal(_) | Op::StateRoundTrip | Op::EventMode => true,
    }
}

fn apply(t: &Target, s: &Instance, p: &mut Prediction, op: &Op) -> Result<(), TestCaseError> {
    s.log.clear();
    let reals = t.reals();
    let inputs = t.real_inputs();
    let status = match op {
        Op::Enter(start) => s.enter_init(*start, None),
        Op::Exit => s.exit_init(),
        Op::Terminate => s.terminate(),
        Op::Reset => s.reset(),
        Op::Step { on_time, h } => {
            let from = if *on_time { p.time } else { p.time + 1.0 };
            let r = s.do_step(from, *h);
            if r.status == OK || r.status == WARNING {
                prop_assert!(!r.early_return && !r.event_handling_needed);
                prop_assert_eq!(r.last_successful_time, from + h);
            }
            r.status
        }
        Op::GetReal(i) => {
            let vr = if reals.is_empty() || i % 5 == 0 {
                9_999
            } else {
                reals[i % reals.len()]
            };
            match s.get_f64(&[vr]) {
                Ok(x) => {
                    prop_assert!(x[0].is_finite(), "fmi3GetFloat64 crate::OK with {}", x[0]);
                    OK
                }
                Err(st) => st,
            }
        }
        Op::SetInput(i, x) => match inputs.get(i % inputs.len().max(1)) {
            Some(v) => s.set_f64(&[vr3(v)], &[*x]),
            None => s.set_f64(&[], &[]),
        },
        Op::StateRoundTrip => match s.get_state() {
            Ok(mut st) => {
                let r = s.set_state(st);
                prop_assert_eq!(s.free_state(&mut st), OK);
                r
            }
            Err(e) => e,
        },
        Op::EventMode => probe_event_mode(t, s),
    };
    prop_assert!(
        status == OK || status == WARNING || status == ERROR,
        "{op:?} returned {status}"
    );
    let was_legal = legal(op, p.state);
    if !was_legal {
        prop_assert_eq!(
            status,
            ERROR,
            "{:?} in {} must be refused",
            op,
            STATE_NAMES[p.state]
        );
        prop_assert!(s.logged(&["illegal call sequence"]), "{}", s.log.dump());
    }
    if status == ERROR {
        p.state = 3;
        return Ok(());
    }
    match op {
        Op::Enter(start) => {
            p.state = 1;
            p.time = *start;
        }
        Op::Exit => p.state = 2,
        Op::Terminate => p.state = 3,
        Op::Reset => {
            p.state = 0;
            p.time = 0.0;
        }
        Op::Step { h, .. } => p.time += h,
        _ => {}
    }
    Ok(())
}

/// Random sequences of FMI 3.0 calls with random arguments (NaN, infinities, wrong
/// communication points, unknown references): each call returns a defined status, a call the
/// state table forbids in the predicted state is refused as an illegal sequence, an error leads
/// to Terminated, and fmi3Reset always brings back an instance that runs.
pub fn fmi3_random_call_sequences_follow_the_state_table(t: &Target) {
    let mut runner = TestRunner::new(Config {
        cases: 100,
        failure_persistence: None,
        ..Config::default()
    });
    runner
        .run(&proptest::collection::vec(op(), 1..30), |ops| {
            let s = t.instance("random");
            let mut p = Prediction {
                state: 0,
                time: 0.0,
            };
            for op in &ops {
                apply(t, &s, &mut p, op)?;
            }
            prop_assert_eq!(s.reset(), OK, "{}", s.log.dump());
            s.initialize(0.0);
            let r = s.do_step(0.0, t.step);
            prop_assert!(r.status == OK || r.status == WARNING, "{}", s.log.dump());
            Ok(())
        })
        .unwrap_or_else(|e| panic!("{e}"));
}
