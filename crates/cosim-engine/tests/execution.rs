//! The engine through its public API alone, on the project's packed systems (they are plain
//! .ssp files to the engine; `cargo run --release -p fmu-pack` makes them, the README's test
//! command does it first): an execution stepped by hand gives the one-call run bit for bit;
//! `simulate_until` and the state rules; the three algorithms; several observers at once; the
//! FMU messages of two executions on two threads kept apart; errors by kind.

use cosim_engine::{
    AlgorithmKind, Error, Execution, Observer, ObserverResult, Output, Point, Recorder, RunOptions,
    StepDone, StepTimes, System, Table, Value, run_on,
};
use std::sync::Arc;

use test_support::packed_ssp as ssp;

fn vars(list: &[&str]) -> Vec<String> {
    list.iter().map(|s| s.to_string()).collect()
}

/// Runs `system` by hand for `steps` steps of 2 ms with `algorithm`, recording `recorded`.
fn by_hand(system: &Arc<System>, algorithm: AlgorithmKind, steps: u64, recorded: &[&str]) -> Table {
    let mut exec = Execution::new(Arc::clone(system), 0.002).unwrap();
    exec.set_algorithm(algorithm.build()).unwrap();
    let names = vars(recorded);
    let rec = exec.add_observer(Recorder::new(system, &Output::Memory, Some(&names)).unwrap());
    exec.initialize().unwrap();
    for _ in 0..steps {
        exec.step().unwrap();
    }
    exec.terminate().unwrap();
    exec.remove_observer::<Recorder>(rec)
        .and_then(Recorder::into_table)
        .unwrap()
}

fn bits(t: &Table, name: &str) -> Vec<u64> {
    t.column(name)
        .unwrap()
        .iter()
        .map(|x| x.to_bits())
        .collect()
}

#[test]
fn stepping_by_hand_gives_the_one_call_run_bit_for_bit() {
    let system = Arc::new(System::open(&ssp("ifntsmc2")).unwrap());
    let recorded = [
        "plant.theta1",
        "plant.theta2",
        "plant.w_tip",
        "controller.u1",
    ];
    let hand = by_hand(&system, AlgorithmKind::Propagating, 500, &recorded);
    let mut exec = Execution::new(Arc::clone(&system), 0.002).unwrap();
    let opts = RunOptions {
        stop: 1.0,
        variables: Some(vars(&recorded)),
        ..RunOptions::default()
    };
    let (report, table) = run_on(&mut exec, &opts, &Output::Memory).unwrap();
    let table = table.unwrap();
    assert_eq!(report.steps, 500);
    assert_eq!(report.rows, 501);
    assert_eq!(report.algorithm, "propagating");
    assert_eq!(hand.header, table.header);
    for n in &recorded {
        assert_eq!(bits(&hand, n), bits(&table, n), "{n}");
    }
    let t = hand.column("time").unwrap();
    assert_eq!((t[0], t[500]), (0.0, 0.002 * 500.0));
}

#[test]
fn simulate_until_counts_steps_from_the_start_and_the_state_rules_hold() {
    let system = Arc::new(System::open(&ssp("ifntsmc2")).unwrap());
    let mut exec = Execution::new(Arc::clone(&system), 0.002).unwrap();
    exec.set_parameter("controller.kqd21", Value::Real(0.5))
        .unwrap();
    // a wrong type or a name the system lacks is a Variable error, before anything runs
    let e = exec
        .set_parameter("controller.kqd21", Value::Boolean(true))
        .unwrap_err();
    assert!(matches!(e, Error::Variable(_)), "{e}");
    let e = exec
        .set_parameter("nobody.c1", Value::Real(1.0))
        .unwrap_err();
    assert!(
        matches!(&e, Error::Variable(m) if m.contains("no component nobody")),
        "{e}"
    );
    exec.simulate_until(0.1, 1_000_000).unwrap();
    assert_eq!(exec.steps(), 50);
    assert!((exec.time() - 0.1).abs() < 1e-15);
    exec.simulate_until(0.2, 1_000_000).unwrap();
    assert_eq!(exec.steps(), 100);
    let theta2 = exec.value("plant.theta2").unwrap();
    assert!(theta2.is_finite() && theta2 != 0.0, "{theta2}");
    // parameters belong before initialisation; after terminate nothing steps
    let e = exec
        .set_parameter("controller.kqd21", Value::Real(2.0))
        .unwrap_err();
    assert!(matches!(e, Error::State(_)), "{e}");
    exec.terminate().unwrap();
    assert!(matches!(exec.step().unwrap_err(), Error::State(_)));
    // a reset execution runs again, from the system's own parameters
    exec.reset().unwrap();
    exec.simulate_until(0.2, 1_000_000).unwrap();
    let default_theta2 = exec.value("plant.theta2").unwrap();
    assert_ne!(
        default_theta2.to_bits(),
        theta2.to_bits(),
        "kqd21 = 0.5 was undone"
    );
    // a bound the caller set is a Limit error
    let mut other = Execution::new(Arc::clone(&system), 0.002).unwrap();
    let e = other.simulate_until(10.0, 100).unwrap_err();
    assert!(matches!(e, Error::Limit(_)), "{e}");
}

/// The three algorithms on the NTSMC system (its torque has no memory, so the sample a torque
/// belongs to shows in the recording): propagating feeds the plant the controller's torque of
/// the same point, Jacobi that of the point before. The sequential Gauss-Seidel (plant first,
/// then the controller on the plant's outputs at the end of the step) equals propagating bit
/// for bit here, since a law without memory gives at each point the torque of that point's
/// inputs whatever it saw during the step; on IFNTSMC, whose law has memory, the two differ.
/// All stay close (0.05 rad on joint 2 after 1 s) and each is deterministic.
#[test]
fn the_three_algorithms_differ_as_their_definitions_say_and_stay_close() {
    let system = Arc::new(System::open(&ssp("ntsmc2")).unwrap());
    let rec = ["plant.theta2", "plant.u1", "controller.u1"];
    let p = by_hand(&system, AlgorithmKind::Propagating, 500, &rec);
    let j = by_hand(&system, AlgorithmKind::Jacobi, 500, &rec);
    let g = by_hand(&system, AlgorithmKind::GaussSeidel, 500, &rec);
    let g2 = by_hand(&system, AlgorithmKind::GaussSeidel, 500, &rec);
    assert_eq!(bits(&g, "plant.theta2"), bits(&g2, "plant.theta2"));
    // propagating: the plant's torque is the controller's of the same point
    assert_eq!(bits(&p, "plant.u1"), bits(&p, "controller.u1"));
    // Jacobi: the torque of the point before
    let (ju, jc) = (
        j.column("plant.u1").unwrap(),
        j.column("controller.u1").unwrap(),
    );
    assert_eq!(&ju[1..], &jc[..jc.len() - 1]);
    let last = |t: &Table| *t.column("plant.theta2").unwrap().last().unwrap();
    assert_ne!(last(&j).to_bits(), last(&p).to_bits());
    assert!(
        (last(&j) - last(&p)).abs() < 0.05,
        "{} vs {}",
        last(&j),
        last(&p)
    );
    assert_eq!(bits(&g, "plant.theta2"), bits(&p, "plant.theta2"));
    assert_eq!(bits(&g, "plant.u1"), bits(&p, "plant.u1"));

    let memory = Arc::new(System::open(&ssp("ifntsmc2")).unwrap());
    let p = by_hand(&memory, AlgorithmKind::Propagating, 500, &rec);
    let g = by_hand(&memory, AlgorithmKind::GaussSeidel, 500, &rec);
    assert_ne!(last(&g).to_bits(), last(&p).to_bits());
    assert!(
        (last(&g) - last(&p)).abs() < 0.05,
        "{} vs {}",
        last(&g),
        last(&p)
    );
}

/// An observer of the test's own, beside the built-in ones: it sees the start point and every
/// step's end, in order, with the FMUs readable.
#[derive(Default)]
struct Probe {
    times: Vec<f64>,
    completed: Vec<u64>,
    finished: bool,
}

impl Observer for Probe {
    fn observe(&mut self, point: &mut Point<'_, '_>) -> ObserverResult {
        let mut w = [0.0];
        point.get_real(0, &[0], &mut w)?;
        self.times.push(point.time);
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
    let system = Arc::new(System::open(&ssp("ifntsmc2")).unwrap());
    let mut exec = Execution::new(Arc::clone(&system), 0.002).unwrap();
    let probe = exec.add_observer(Probe::default());
    let times = exec.add_observer(StepTimes::default());
    exec.simulate_until(0.02, 1000).unwrap();
    exec.terminate().unwrap();
    assert!(
        exec.remove_observer::<StepTimes>(probe).is_none(),
        "an id names one observer of one type"
    );
    let p = exec.remove_observer::<Probe>(probe).unwrap();
    assert_eq!(p.times.len(), 11);
    assert_eq!(p.completed, (1..=10).collect::<Vec<_>>());
    assert!(p.finished);
    assert_eq!(exec.observer::<StepTimes>(times).unwrap().count(), 10);

    exec.reset().unwrap();
    exec.add_observer(Failing(0));
    let e = exec.simulate_until(0.02, 1000).unwrap_err();
    assert!(
        matches!(&e, Error::Observer(m) if m.contains("the disk is full") && m.contains("t = 0.004")),
        "{e}"
    );
}

/// Two executions on two threads at once, one whose plant refuses its parameter (and says
/// so) and one that runs cleanly, twenty times each: every message lands in the execution
/// whose call made the FMU log it.
#[test]
fn two_executions_on_two_threads_keep_their_fmu_messages_apart() {
    let system = Arc::new(System::open(&ssp("ifntsmc2")).unwrap());
    std::thread::scope(|s| {
        let bad = s.spawn(|| {
            for _ in 0..20 {
                let mut exec = Execution::new(Arc::clone(&system), 0.002).unwrap();
                exec.set_parameter("plant.EI", Value::Real(-1.0)).unwrap();
                let e = exec.simulate_until(0.01, 100).unwrap_err();
                assert!(matches!(e, Error::Fmu { .. }), "{e}");
                let m = exec.take_messages();
                assert!(!m.messages.is_empty(), "the plant said why");
                assert!(
                    m.messages
                        .iter()
                        .all(|m| m.component == "plant" && m.text.contains("EI")),
                    "{:?}",
                    m.messages
                );
            }
        });
        let good = s.spawn(|| {
            for _ in 0..20 {
                let mut exec = Execution::new(Arc::clone(&system), 0.002).unwrap();
                exec.simulate_until(0.01, 100).unwrap();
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
    let system = Arc::new(System::open(&ssp("ifntsmc2")).unwrap());
    let e = Execution::new(Arc::clone(&system), 0.0).err().unwrap();
    assert!(matches!(e, Error::Limit(_)), "{e}");
    let e = Recorder::new(&system, &Output::Memory, Some(&vars(&["plant.nothing"])))
        .err()
        .unwrap();
    assert!(
        matches!(&e, Error::Variable(m) if m.contains("plant has no variable nothing")),
        "{e}"
    );
}

/// The recorder reads what the exchange has read at the same point from the engine's table:
/// plant.theta2 (an input of the controller) and controller.u2 (an input of the plant) at
/// every point without an FMU call, plant.w_tip (connected nowhere) never; the recorded values
/// are the FMUs' all the same (the one-call run above records through the same path, and the
/// master's reports are byte-identical with and without the table).
#[test]
fn a_recorder_takes_the_values_the_exchange_read_without_asking_the_fmu_again() {
    let system = Arc::new(System::open(&ssp("ifntsmc2")).unwrap());
    let served = |recorded: &[&str], steps: u64| {
        let mut exec = Execution::new(Arc::clone(&system), 0.002).unwrap();
        let names = vars(recorded);
        exec.add_observer(Recorder::new(&system, &Output::Memory, Some(&names)).unwrap());
        exec.initialize().unwrap();
        for _ in 0..steps {
            exec.step().unwrap();
        }
        exec.cached_reads()
    };
    let none = served(&[], 10);
    let w_tip = served(&["plant.w_tip"], 10);
    let exchanged = served(&["plant.theta2", "controller.u2"], 10);
    assert_eq!(w_tip, none, "w_tip is read by nobody else");
    // two values at each of the 11 points (the start and 10 steps)
    assert_eq!(exchanged, none + 2 * 11, "{exchanged} against {none}");
    assert_eq!(
        served(&["plant.theta2", "controller.u2"], 20),
        none * 2 + 2 * 21 - none
    );
}
