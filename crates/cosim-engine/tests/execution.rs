//! The engine through its public API alone, on its test FMU (`common`): an execution stepped
//! by hand gives the one-call run bit for bit and the exact solution of the chain;
//! `simulate_until` and the state rules; the three algorithms as their definitions say, to the
//! exact solution; several observers at once; the FMU messages of two executions on two
//! threads kept apart; errors by kind.

mod common;

use common::*;
use cosim_engine::{
    AlgorithmKind, Error, Execution, Observer, ObserverResult, Output, Point, Recorder, RunOptions,
    StepDone, StepTimes, System, Table, Value, run_on,
};
use std::sync::Arc;

/// b's state at every point when its input over step n is `u(n)`.
fn lag(u: impl Fn(usize) -> f64, steps: usize) -> Vec<f64> {
    let mut x = vec![0.0];
    for n in 0..steps {
        x.push(tiny_step(x[n], u(n), K_B, H));
    }
    x
}

#[test]
fn stepping_by_hand_gives_the_one_call_run_bit_for_bit_and_the_exact_solution() {
    let system = chain("by-hand");
    let recorded = ["a.x", "a.y", "b.u", "b.x", "b.y"];
    let hand = by_hand(&system, AlgorithmKind::Propagating, 100, &recorded);
    let mut exec = Execution::new(Arc::clone(&system), H).unwrap();
    let opts = RunOptions {
        stop: 1.0,
        step: H,
        variables: Some(names(&recorded)),
        ..RunOptions::default()
    };
    let (report, table) = run_on(&mut exec, &opts, &Output::Memory).unwrap();
    let table = table.unwrap();
    assert_eq!((report.steps, report.rows), (100, 101));
    assert_eq!(report.algorithm, "propagating");
    assert_eq!(hand.header, table.header);
    for n in &recorded {
        assert_eq!(bits(&hand, n), bits(&table, n), "{n}");
    }
    let t = hand.column("time").unwrap();
    assert_eq!((t[0], t[100]), (0.0, H * 100.0));
    // the exact solution: a follows U_A; b follows a.y of the same point (no feedthrough)
    let xa = lead(100);
    assert_close(hand.column("a.x").unwrap(), &xa, "a.x");
    assert_close(hand.column("b.u").unwrap(), &xa, "b.u");
    let xb = lag(|n| xa[n], 100);
    assert_close(hand.column("b.x").unwrap(), &xb, "b.x");
    let yb: Vec<f64> = xb.iter().map(|x| GAIN_B * x).collect();
    assert_close(hand.column("b.y").unwrap(), &yb, "b.y");
    assert!(xb[100] > 0.5, "b moved: {}", xb[100]);
}

#[test]
fn simulate_until_counts_steps_from_the_start_and_the_state_rules_hold() {
    let system = chain("until");
    let mut exec = Execution::new(Arc::clone(&system), H).unwrap();
    exec.set_parameter("b.k", Value::Real(0.5)).unwrap();
    // a wrong type or a name the system lacks is a Variable error, before anything runs
    let e = exec.set_parameter("b.k", Value::Boolean(true)).unwrap_err();
    assert!(matches!(e, Error::Variable(_)), "{e}");
    let e = exec
        .set_parameter("nobody.k", Value::Real(1.0))
        .unwrap_err();
    assert!(
        matches!(&e, Error::Variable(m) if m.contains("no component nobody")),
        "{e}"
    );
    exec.simulate_until(0.1, 1_000_000).unwrap();
    assert_eq!(exec.steps(), 10);
    assert!((exec.time() - 0.1).abs() < 1e-15);
    exec.simulate_until(0.2, 1_000_000).unwrap();
    assert_eq!(exec.steps(), 20);
    let xa = lead(20);
    let slow = exec.value("b.x").unwrap();
    let mut want = 0.0;
    for x in &xa[..20] {
        want = tiny_step(want, *x, 0.5, H);
    }
    assert!((slow - want).abs() < 1e-14, "{slow} against {want}");
    // a fixed parameter belongs before initialisation; after terminate nothing steps
    let e = exec.set_parameter("b.k", Value::Real(2.0)).unwrap_err();
    assert!(matches!(e, Error::State(_)), "{e}");
    exec.terminate().unwrap();
    assert!(matches!(exec.step().unwrap_err(), Error::State(_)));
    // a reset execution runs again, from the system's own parameters
    exec.reset().unwrap();
    exec.simulate_until(0.2, 1_000_000).unwrap();
    let default = exec.value("b.x").unwrap();
    let want = lag(|n| xa[n], 20)[20];
    assert!(
        (default - want).abs() < 1e-14,
        "k = 0.5 was undone: {default}"
    );
    // a bound the caller set is a Limit error
    let mut other = Execution::new(Arc::clone(&system), H).unwrap();
    let e = other.simulate_until(10.0, 100).unwrap_err();
    assert!(matches!(e, Error::Limit(_)), "{e}");
}

/// The three algorithms on a chain with direct feedthrough in the middle (a, the Rust gain g
/// with y = 3 u, b): propagating takes a.y -> g.u before g.y -> b.u, so b gets 3 a.y of the same
/// point; Jacobi reads every output first, so b gets g.y of the point before; the sequential
/// Gauss-Seidel steps a, then g, then b, each after its inputs are set, so b integrates over
/// each step the 3 a.y of the step's end. Each is the exact solution of its definition.
#[test]
fn the_three_algorithms_are_their_definitions_to_the_exact_solution() {
    let system = {
        let mut b = cosim_engine::SystemBuilder::new("feedthrough");
        b.add_fmu("a", &tiny()).unwrap();
        b.add_model("g", Gain::new(3.0)).unwrap();
        b.add_fmu("b", &tiny()).unwrap();
        b.connect("a.y", "g.u").unwrap();
        b.connect("g.y", "b.u").unwrap();
        b.set_parameter("a.u", Value::Real(U_A)).unwrap();
        b.set_parameter("a.k", Value::Real(K_A)).unwrap();
        b.set_parameter("b.k", Value::Real(K_B)).unwrap();
        Arc::new(b.step_size(H).build().unwrap())
    };
    let rec = ["a.y", "g.y", "b.u", "b.x"];
    let xa = lead(100);
    let p = by_hand(&system, AlgorithmKind::Propagating, 100, &rec);
    assert_eq!(bits(&p, "b.u"), bits(&p, "g.y"), "the same point's torque");
    assert_close(
        p.column("b.x").unwrap(),
        &lag(|n| 3.0 * xa[n], 100),
        "propagating b.x",
    );

    let j = by_hand(&system, AlgorithmKind::Jacobi, 100, &rec);
    let (ju, jg) = (j.column("b.u").unwrap(), j.column("g.y").unwrap());
    assert_eq!(&ju[1..], &jg[..jg.len() - 1], "the point before's");
    let jacobi = lag(|n| if n == 0 { 0.0 } else { 3.0 * xa[n - 1] }, 100);
    assert_close(j.column("b.x").unwrap(), &jacobi, "Jacobi b.x");

    let g = by_hand(&system, AlgorithmKind::GaussSeidel, 100, &rec);
    let again = by_hand(&system, AlgorithmKind::GaussSeidel, 100, &rec);
    assert_eq!(bits(&g, "b.x"), bits(&again, "b.x"), "deterministic");
    let gauss = lag(|n| 3.0 * xa[n + 1], 100);
    assert_close(g.column("b.x").unwrap(), &gauss, "Gauss-Seidel b.x");
    // three different runs
    let last = |t: &Table| *t.column("b.x").unwrap().last().unwrap();
    assert!(last(&j) < last(&p) && last(&p) < last(&g));
}

/// An observer of the test's own, beside the built-in ones: it sees the start point and every
/// step's end, in order, with the FMUs readable.
#[derive(Default)]
struct Probe {
    times: Vec<f64>,
    x: Vec<f64>,
    completed: Vec<u64>,
    finished: bool,
}

impl Observer for Probe {
    fn observe(&mut self, point: &mut Point<'_, '_>) -> ObserverResult {
        let mut x = [0.0];
        point.get_real(0, &[3], &mut x)?;
        self.times.push(point.time);
        self.x.push(x[0]);
        Ok(())
    }
    fn step_complete(&mut self, step: &StepDone) -> ObserverResult {
        self.completed.push(step.steps);
        Ok(())
    }
    fn finished(&mut self) -> ObserverResult {
        self.finished = true;
        Ok(())
    }
}

/// An observer that fails at its third point.
struct Failing(u32);

impl Observer for Failing {
    fn observe(&mut self, _point: &mut Point<'_, '_>) -> ObserverResult {
        self.0 += 1;
        if self.0 == 3 {
            return Err("the disk is full".into());
        }
        Ok(())
    }
}

#[test]
fn several_observers_see_every_point_and_a_failing_one_stops_the_run() {
    let system = chain("observers");
    let mut exec = Execution::new(Arc::clone(&system), H).unwrap();
    let probe = exec.add_observer(Probe::default());
    let times = exec.add_observer(StepTimes::default());
    exec.simulate_until(0.1, 1000).unwrap();
    exec.terminate().unwrap();
    assert!(
        exec.remove_observer::<StepTimes>(probe).is_none(),
        "an id names one observer of one type"
    );
    let p = exec.remove_observer::<Probe>(probe).unwrap();
    assert_eq!(p.times.len(), 11);
    assert_close(&p.x, &lead(10), "a.x seen by the probe");
    assert_eq!(p.completed, (1..=10).collect::<Vec<_>>());
    assert!(p.finished);
    assert_eq!(exec.observer::<StepTimes>(times).unwrap().count(), 10);

    exec.reset().unwrap();
    exec.add_observer(Failing(0));
    let e = exec.simulate_until(0.1, 1000).unwrap_err();
    assert!(
        matches!(&e, Error::Observer(m) if m.contains("the disk is full") && m.contains("t = 0.02")),
        "{e}"
    );
}

/// Two executions on two threads at once, one whose `b` refuses its parameter (and says so)
/// and one that runs cleanly, twenty times each: every message lands in the execution whose
/// call made the FMU log it.
#[test]
fn two_executions_on_two_threads_keep_their_fmu_messages_apart() {
    let system = chain("threads");
    std::thread::scope(|s| {
        let bad = s.spawn(|| {
            for _ in 0..20 {
                let mut exec = Execution::new(Arc::clone(&system), H).unwrap();
                exec.set_parameter("b.k", Value::Real(-1.0)).unwrap();
                let e = exec.simulate_until(0.05, 100).unwrap_err();
                assert!(
                    matches!(&e, Error::Fmu { component, .. } if component == "b"),
                    "{e}"
                );
                let m = exec.take_messages();
                assert!(!m.messages.is_empty(), "b said why");
                assert!(
                    m.messages
                        .iter()
                        .all(|m| m.component == "b" && m.text.contains("(k)")),
                    "{:?}",
                    m.messages
                );
            }
        });
        let good = s.spawn(|| {
            for _ in 0..20 {
                let mut exec = Execution::new(Arc::clone(&system), H).unwrap();
                exec.simulate_until(0.05, 100).unwrap();
                exec.terminate().unwrap();
                let m = exec.take_messages();
                assert!(m.messages.is_empty(), "{:?}", m.messages);
            }
        });
        bad.join().unwrap();
        good.join().unwrap();
    });
}

#[test]
fn a_system_that_cannot_be_opened_says_why_by_kind() {
    let e = System::open("no/such/system.ssp".as_ref()).unwrap_err();
    assert!(
        matches!(&e, Error::System(m) if m.contains("system not found")),
        "{e}"
    );
    let e = System::from_fmu("no/such/plant.fmu".as_ref(), "plant").unwrap_err();
    assert!(matches!(&e, Error::Load(_) | Error::System(_)), "{e}");
    let system = chain("errors");
    let e = Execution::new(Arc::clone(&system), 0.0).err().unwrap();
    assert!(matches!(e, Error::Limit(_)), "{e}");
    let e = Recorder::new(&system, &Output::Memory, Some(&names(&["a.nothing"])))
        .err()
        .unwrap();
    assert!(
        matches!(&e, Error::Variable(m) if m.contains("a has no variable nothing")),
        "{e}"
    );
}

/// The recorder reads what the exchange has read at the same point from the engine's table:
/// a.y (the source of b.u) at every point without an FMU call, a.x and b.y (connected nowhere)
/// never; the values recorded are the FMUs' all the same (the one-call run above records
/// through the same path and meets the exact solution).
#[test]
fn a_recorder_takes_the_values_the_exchange_read_without_asking_the_fmu_again() {
    let system = chain("cache");
    let served = |recorded: &[&str], steps: u64| {
        let mut exec = Execution::new(Arc::clone(&system), H).unwrap();
        let names = names(recorded);
        exec.add_observer(Recorder::new(&system, &Output::Memory, Some(&names)).unwrap());
        exec.initialize().unwrap();
        for _ in 0..steps {
            exec.step().unwrap();
        }
        exec.cached_reads()
    };
    let none = served(&[], 10);
    let unconnected = served(&["a.x", "b.y"], 10);
    let exchanged = served(&["a.x", "a.y", "b.y"], 10);
    assert_eq!(unconnected, none, "a.x and b.y are read by nobody else");
    // one value at each of the 11 points (the start and 10 steps)
    assert_eq!(exchanged, none + 11, "{exchanged} against {none}");
    assert_eq!(served(&["a.y"], 20), served(&[], 20) + 21);
}
