//! Stepping: communication point, step size and stopTime; reset; instances on threads.

use super::*;

/// Conformance check: communication point and step size are checked.
pub fn communication_point_and_step_size_are_checked(t: &Target) {
    let h = t.step;
    let s = t.instance("cp");
    s.initialize();
    assert_eq!(s.do_step(0.0, h), OK, "{}", s.log.dump());
    let st = s.do_step(0.0, h);
    assert_error_logged(&s, st, &["fmi2DoStep", "currentCommunicationPoint 0"]);
    for (k, bad) in [0.0, -h, f64::NAN].into_iter().enumerate() {
        let s = t.instance(&format!("h-{k}"));
        s.initialize();
        let st = s.do_step(0.0, bad);
        assert_error_logged(&s, st, &["fmi2DoStep", "communicationStepSize"]);
    }
    // A variable step size is fine, and rounding in the master's time is tolerated.
    let s = t.instance("variable-h");
    s.initialize();
    assert_eq!(s.do_step(0.0, h / 2.0), OK, "{}", s.log.dump());
    assert_eq!(s.do_step(h / 2.0 + 1e-15, 1.5 * h), OK, "{}", s.log.dump());
    // A declared stopTime is enforced.
    let s = t.instance("stop");
    // SAFETY: s.c is live.
    let st = unsafe { (s.api.setup_experiment)(s.c, 0, 0.0, 0.0, 1, h) };
    assert_eq!(st, OK);
    assert_eq!(s.enter_init(), OK);
    assert_eq!(s.exit_init(), OK, "{}", s.log.dump());
    assert_eq!(s.do_step(0.0, h), OK);
    let st = s.do_step(h, h);
    assert_error_logged(&s, st, &["fmi2DoStep", "stopTime"]);
    communication_point_tolerance_is_relative_and_inclusive(t);
}

/// The communication point may differ from the end of the last step by TIME_TOLERANCE times
/// max(|time|, 1), boundary included, and a step may end that far past stopTime: at the
/// boundary the call succeeds, twice as far it is refused. The relative part is checked on a
/// clock at 1e6 s, where the tolerance is 1e-3 s.
fn communication_point_tolerance_is_relative_and_inclusive(t: &Target) {
    use fmi_slave::TIME_TOLERANCE as TOL;
    let h = t.step;
    let s = t.instance("cp-boundary");
    s.initialize();
    assert_eq!(s.do_step(TOL, h), OK, "{}", s.log.dump());
    let s = t.instance("cp-beyond");
    s.initialize();
    let st = s.do_step(2.0 * TOL, h);
    assert_error_logged(
        &s,
        st,
        &["fmi2DoStep", "does not match the end of the last step"],
    );
    for (name, offset, accepted) in [
        ("late-clock-near", 0.5e-3, true),
        ("late-clock-far", 2e-3, false),
    ] {
        let s = t.instance(name);
        assert_eq!(s.setup(1e6), OK);
        assert_eq!(s.enter_init(), OK);
        assert_eq!(s.exit_init(), OK, "{}", s.log.dump());
        let st = s.do_step(1e6 + offset, h);
        if accepted {
            assert_eq!(
                st,
                OK,
                "offset {offset} at t = 1e6 is inside 1e-9 x 1e6; {}",
                s.log.dump()
            );
        } else {
            assert_error_logged(
                &s,
                st,
                &["fmi2DoStep", "does not match the end of the last step"],
            );
        }
    }
    // stopTime's tolerance: exactly at the boundary near 0, and relative on a late clock
    // (stopTime 1e6 + h, tolerance about 1e-3 s)
    let late = 1e6;
    let stops = [
        ("stop-boundary", 0.0, TOL, true),
        ("stop-beyond", 0.0, 2.0 * TOL, false),
        ("late-stop-near", late, 0.5e-3, true),
        ("late-stop-far", late, 2e-3, false),
    ];
    for (name, start, past, accepted) in stops {
        let s = t.instance(name);
        // SAFETY: s.c is live.
        let st = unsafe { (s.api.setup_experiment)(s.c, 0, 0.0, start, 1, start + h) };
        assert_eq!(st, OK);
        assert_eq!(s.enter_init(), OK);
        assert_eq!(s.exit_init(), OK, "{}", s.log.dump());
        let st = s.do_step(start, h + past);
        if accepted {
            assert_eq!(
                st,
                OK,
                "a step ending {past} past stopTime {}; {}",
                start + h,
                s.log.dump()
            );
        } else {
            assert_error_logged(&s, st, &["fmi2DoStep", "stopTime"]);
        }
    }
}

/// fmi2SetupExperiment refuses a start time, stop time or tolerance it cannot honour, naming
/// the argument; it accepts a stop time equal to the start time and any finite positive
/// tolerance. An argument flagged as not defined is not checked.
pub fn setup_experiment_arguments_are_checked(t: &Target) {
    let nan = f64::NAN;
    let inf = f64::INFINITY;
    // (tolerance defined, tolerance, start, stop defined, stop, refused argument or None)
    type Case = (i32, f64, f64, i32, f64, Option<&'static str>);
    let cases: [Case; 14] = [
        (0, 0.0, nan, 0, 0.0, Some("startTime")),
        (0, 0.0, inf, 0, 0.0, Some("startTime")),
        (0, 0.0, 0.0, 1, inf, Some("stopTime")),
        (0, 0.0, 0.0, 1, nan, Some("stopTime")),
        (0, 0.0, 1.0, 1, 0.5, Some("stopTime")),
        (0, 0.0, 1.0, 1, 1.0, None),
        (1, 0.0, 0.0, 0, 0.0, Some("tolerance")),
        (1, -1e-6, 0.0, 0, 0.0, Some("tolerance")),
        (1, nan, 0.0, 0, 0.0, Some("tolerance")),
        (1, inf, 0.0, 0, 0.0, Some("tolerance")),
        (1, 1e-6, 0.0, 0, 0.0, None),
        (1, 1e300, 0.0, 0, 0.0, None),
        (0, nan, 0.0, 0, 0.0, None),
        (0, 0.0, 0.0, 0, nan, None),
    ];
    for (k, (td, tol, start, sd, stop, refused)) in cases.into_iter().enumerate() {
        let s = t.instance(&format!("setup-{k}"));
        // SAFETY: s.c is live; the arguments are plain values.
        let st = unsafe { (s.api.setup_experiment)(s.c, td, tol, start, sd, stop) };
        match refused {
            Some(what) => assert_error_logged(&s, st, &["fmi2SetupExperiment", what]),
            None => assert_eq!(
                st,
                OK,
                "case {k}: tolerance {tol} ({td}), start {start}, stop {stop} ({sd}); {}",
                s.log.dump()
            ),
        }
    }
}

/// Conformance check: reset returns to start values.
pub fn reset_returns_to_start_values(t: &Target) {
    let s = t.instance("reset");
    let inputs = t.real_inputs();
    s.initialize();
    t.run_steps(&s, 0, 10, 3);
    let fresh = t.instance("reset-fresh");
    fresh.initialize();
    let all: Vec<u32> = t
        .vars()
        .filter(|v| v.ty == Fmi2Type::Real && v.causality != Causality::Local)
        .map(|v| v.vr)
        .collect();
    assert_ne!(
        s.get_reals(&all),
        fresh.get_reals(&all),
        "the run moved something"
    );
    assert_eq!(s.reset(), OK);
    s.initialize();
    assert_eq!(
        s.get_reals(&all),
        fresh.get_reals(&all),
        "after reset, as new"
    );
    for v in inputs {
        if let Start::Real(x) = v.start {
            assert_eq!(
                s.get_real(v.vr).unwrap(),
                x,
                "{} back at its start value",
                v.name
            );
        }
    }
    t.run_steps(&s, 0, 10, 3);
}

/// Conformance check: threads equal serial runs.
pub fn threads_equal_serial_runs(t: &Target) {
    let outputs = t.real_outputs();
    let run = |k: usize| -> Vec<f64> {
        let s = t.instance(&format!("thread-{k}"));
        s.initialize();
        t.run_steps(&s, 0, 500, k);
        s.get_reals(&outputs)
    };
    let serial: Vec<Vec<f64>> = (0..4).map(run).collect();
    let parallel: Vec<Vec<f64>> = std::thread::scope(|sc| {
        let handles: Vec<_> = (0..4).map(|k| sc.spawn(move || run(k))).collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert_eq!(serial, parallel);
    if !t.real_inputs().is_empty() {
        assert_ne!(
            serial[0], serial[1],
            "different stimuli give different runs"
        );
    }
}
