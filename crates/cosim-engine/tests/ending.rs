//! An FMU that ends the simulation (the engine's test FMU Counter: FMI 2.0 fmi2Discard with
//! fmi2Terminated, FMI 3.0 terminateSimulation, at its end_time) ends the run normally, in
//! both versions: the point at its last successful time is recorded, the report names who
//! ended it and when, stepping on is refused, a reset runs it again; a bare .fmu is a system
//! whose experiment is the FMU's DefaultExperiment.

use cosim_engine::{Error, Execution, Output, RunOptions, System, Value, run_on};
use std::sync::Arc;

fn counter(version: u8) -> Arc<System> {
    let path = match version {
        2 => test_support::test_fmu("Counter"),
        _ => test_support::test_fmu3("Counter"),
    };
    Arc::new(System::from_fmu(&path, "counter").unwrap())
}

#[test]
fn a_bare_fmus_experiment_is_its_default_experiment() {
    for v in [2, 3] {
        let s = counter(v);
        let e = &s.experiment;
        assert_eq!(
            (e.start_time, e.stop_time, e.step_size),
            (0.0, Some(10.0), Some(0.2))
        );
    }
    let tiny = System::from_fmu(&test_support::test_fmu("Tiny"), "tiny").unwrap();
    assert_eq!(tiny.experiment.stop_time, Some(1.0));
    assert_eq!(tiny.experiment.step_size, Some(0.01));
}

#[test]
fn an_fmu_that_ends_the_simulation_ends_the_run_normally_at_its_last_successful_time() {
    for v in [2, 3] {
        let system = counter(v);
        let mut exec = Execution::new(Arc::clone(&system), 0.2).unwrap();
        let opts = RunOptions {
            stop: 10.0,
            step: 0.2,
            ..RunOptions::default()
        };
        let (report, table) = run_on(&mut exec, &opts, &Output::Memory).unwrap();
        let ended = report.ended.clone().expect("the FMU ended the run");
        assert_eq!(ended.component, "counter", "FMI {v}");
        assert!((ended.time - 9.0).abs() < 1e-12, "FMI {v}: {ended}");
        assert_eq!(
            ended.to_string(),
            format!("counter ended the simulation at t = {}", ended.time)
        );
        assert_eq!(report.steps, 45, "FMI {v}");
        let table = table.unwrap();
        let t = table.column("time").unwrap();
        assert_eq!(t.len(), 46, "FMI {v}: the end point is recorded");
        assert!((t[45] - 9.0).abs() < 1e-12);
        let counter = table.column("counter.counter").unwrap();
        assert_eq!((counter[0], counter[45]), (0.0, 9.0), "FMI {v}");
        // after the end, stepping is refused by name; a reset runs again
        let mut exec = Execution::new(Arc::clone(&system), 0.2).unwrap();
        exec.set_parameter("counter.end_time", Value::Real(1.0))
            .unwrap();
        exec.simulate_until(10.0, 1000).unwrap();
        assert_eq!(exec.steps(), 5);
        assert!((exec.time() - 1.0).abs() < 1e-12);
        let e = exec.step().unwrap_err();
        assert!(
            matches!(&e, Error::State(m) if m.contains("counter ended the simulation at t = 1")),
            "{e}"
        );
        exec.terminate().unwrap();
        exec.reset().unwrap();
        assert!(exec.ended().is_none());
        exec.simulate_until(0.4, 100).unwrap();
        assert_eq!(
            exec.steps(),
            2,
            "the parameters back to the system's: end at 9"
        );
        assert!(exec.ended().is_none());
    }
}
