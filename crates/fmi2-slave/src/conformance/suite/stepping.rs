//! Stepping: communication point, step size and stopTime; reset; instances on threads.

use super::*;

pub fn communication_point_and_step_size_are_checked(t: &Target) {
    let h = t.step;
    let s = t.slave("cp");
    s.initialize();
    assert_eq!(s.do_step(0.0, h), OK, "{}", s.log.dump());
    let st = s.do_step(0.0, h);
    assert_error_logged(&s, st, &["fmi2DoStep", "currentCommunicationPoint 0"]);
    for (k, bad) in [0.0, -h, f64::NAN].into_iter().enumerate() {
        let s = t.slave(&format!("h-{k}"));
        s.initialize();
        let st = s.do_step(0.0, bad);
        assert_error_logged(&s, st, &["fmi2DoStep", "communicationStepSize"]);
    }
    // A variable step size is fine, and rounding in the master's time is tolerated.
    let s = t.slave("variable-h");
    s.initialize();
    assert_eq!(s.do_step(0.0, h / 2.0), OK, "{}", s.log.dump());
    assert_eq!(s.do_step(h / 2.0 + 1e-15, 1.5 * h), OK, "{}", s.log.dump());
    // A declared stopTime is enforced.
    let s = t.slave("stop");
    // SAFETY: s.c is live.
    let st = unsafe { (s.api.setup_experiment)(s.c, 0, 0.0, 0.0, 1, h) };
    assert_eq!(st, OK);
    assert_eq!(s.enter_init(), OK);
    assert_eq!(s.exit_init(), OK, "{}", s.log.dump());
    assert_eq!(s.do_step(0.0, h), OK);
    let st = s.do_step(h, h);
    assert_error_logged(&s, st, &["fmi2DoStep", "stopTime"]);
}

pub fn reset_returns_to_start_values(t: &Target) {
    let s = t.slave("reset");
    let inputs = t.real_inputs();
    s.initialize();
    t.run_steps(&s, 0, 10, 3);
    let fresh = t.slave("reset-fresh");
    fresh.initialize();
    let all: Vec<u32> = t
        .vars()
        .filter(|v| v.ty == VarType::Real && v.causality != Causality::Local)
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

pub fn threads_equal_serial_runs(t: &Target) {
    let outputs = t.real_outputs();
    let run = |k: usize| -> Vec<f64> {
        let s = t.slave(&format!("thread-{k}"));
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
