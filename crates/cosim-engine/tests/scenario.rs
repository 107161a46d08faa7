//! Manipulators and read-only observers: the paper's setpoint step (yd2 from 0.5 to 0.8 rad at
//! t = 1 s) made by a `Scenario` gives the run of a system whose reference component steps at
//! that time, bit for bit (the manipulated input reaches the torques through feedthrough before
//! the step); a conditional set happens once, at the first point its condition holds; a
//! connected input is refused by name; an observer of the program's own reads by handle.

use cosim_engine::{
    Error, Execution, Observer, ObserverResult, Output, Point, Recorder, Scenario, Signal, System,
    SystemBuilder, Table, Var,
};
use std::sync::Arc;
use test_support::packed_ssp;

/// The packed paper system rebuilt in code, plus whatever `extra` adds.
fn paper(extra: impl FnOnce(&mut SystemBuilder)) -> System {
    let like = System::open(&packed_ssp("ifntsmc2")).unwrap();
    let mut b = SystemBuilder::new("paper");
    for c in &like.components {
        b.add_model(&c.name, Arc::clone(&c.model)).unwrap();
        for p in &c.parameters {
            b.set_parameter(&format!("{}.{}", c.name, p.variable.name), p.value.clone())
                .unwrap();
        }
    }
    for l in &like.links {
        let (from, to) = l.label.split_once(" -> ").unwrap();
        b.connect(from, to).unwrap();
    }
    extra(&mut b);
    b.build().unwrap()
}

/// An observer of the test's own: the peak |w_tip| and yd2 at every point, read by handle.
struct Peak {
    w_tip: Var<f64>,
    yd2: Var<f64>,
    peak: f64,
    yd2_seen: Vec<(f64, f64)>,
}

impl Observer for Peak {
    fn observe(&mut self, point: &mut Point<'_, '_>) -> ObserverResult {
        let w = point.get(&self.w_tip)?;
        self.peak = self.peak.max(w.abs());
        let y = point.get(&self.yd2)?;
        self.yd2_seen.push((point.time, y));
        Ok(())
    }
}

fn run(exec: &mut Execution, seconds: f64) -> Table {
    let names = vec!["plant.theta2".to_string(), "controller.u2".to_string()];
    let rec = Recorder::new(exec.system(), &Output::Memory, Some(&names)).unwrap();
    let rec = exec.add_observer(rec);
    exec.simulate_until(seconds, 10_000).unwrap();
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
fn a_scheduled_setpoint_step_is_the_run_of_a_stepping_reference() {
    let system = Arc::new(paper(|_| {}));
    let yd2 = system.var::<f64>("controller.yd2").unwrap();
    let mut exec = Execution::new(Arc::clone(&system), 0.002).unwrap();
    let scenario = exec.add_manipulator(Scenario::new().at(1.0, &yd2, 0.8).unwrap());
    let peak = exec.add_observer(Peak {
        w_tip: system.var("plant.w_tip").unwrap(),
        yd2: yd2.clone(),
        peak: 0.0,
        yd2_seen: Vec::new(),
    });
    let manipulated = {
        let names = vec!["plant.theta2".to_string(), "controller.u2".to_string()];
        let rec = exec.add_observer(Recorder::new(&system, &Output::Memory, Some(&names)).unwrap());
        exec.simulate_until(2.0, 10_000).unwrap();
        exec.terminate().unwrap();
        exec.remove_observer::<Recorder>(rec)
            .and_then(Recorder::into_table)
            .unwrap()
    };
    let log = exec
        .manipulator::<Scenario>(scenario)
        .unwrap()
        .log()
        .to_vec();
    assert_eq!(log.len(), 1, "{log:?}");
    assert!(
        (log[0].0 - 1.0).abs() < 1e-12 && log[0].1 == "controller.yd2 = 0.8",
        "{log:?}"
    );
    let p = exec.remove_observer::<Peak>(peak).unwrap();
    assert!(p.peak > 0.0 && p.peak.is_finite());
    for &(t, y) in &p.yd2_seen {
        let want = if t < 1.0 - 1e-9 { 0.5 } else { 0.8 };
        assert_eq!(y, want, "yd2 at t = {t}");
    }

    // the same step from a reference component connected to yd2
    let stepping = paper(|b| {
        let reference = Signal::new("reference", &["yd2"], |t, y| {
            y[0] = if t >= 1.0 - 1e-9 { 0.8 } else { 0.5 }
        })
        .unwrap();
        b.add_model("reference", Arc::new(reference))
            .unwrap()
            .connect("reference.yd2", "controller.yd2")
            .unwrap();
    });
    let mut other = Execution::new(stepping, 0.002).unwrap();
    let fed = run(&mut other, 2.0);
    assert_eq!(
        bits(&manipulated, "plant.theta2"),
        bits(&fed, "plant.theta2")
    );
    assert_eq!(
        bits(&manipulated, "controller.u2"),
        bits(&fed, "controller.u2")
    );
    // and it is a step: the run without it differs after 1 s only
    let mut plain = Execution::new(Arc::clone(&system), 0.002).unwrap();
    let unstepped = run(&mut plain, 2.0);
    let (a, b) = (
        bits(&manipulated, "plant.theta2"),
        bits(&unstepped, "plant.theta2"),
    );
    assert_eq!(a[..=500], b[..=500], "the same up to t = 1 s");
    assert_ne!(a[501..], b[501..]);
}

#[test]
fn a_conditional_set_happens_once_where_its_condition_first_holds() {
    let system = Arc::new(paper(|_| {}));
    let yd2 = system.var::<f64>("controller.yd2").unwrap();
    let theta2 = system.var::<f64>("plant.theta2").unwrap();
    let mut exec = Execution::new(Arc::clone(&system), 0.002).unwrap();
    let watch = theta2.clone();
    let id = exec.add_manipulator(Scenario::new().when(
        move |_, view| Ok(view.get(&watch)? > 0.25),
        &yd2,
        0.3,
    ));
    exec.simulate_until(2.0, 10_000).unwrap();
    let log = exec.manipulator::<Scenario>(id).unwrap().log().to_vec();
    assert_eq!(log.len(), 1, "{log:?}");
    assert!(log[0].0 > 0.0 && log[0].0 < 2.0, "{log:?}");
    assert_eq!(exec.get(&yd2).unwrap(), 0.3);
}

#[test]
fn a_manipulator_may_not_set_an_input_a_connection_feeds() {
    let system = Arc::new(paper(|_| {}));
    let theta1 = system.var::<f64>("controller.theta1").unwrap();
    let mut exec = Execution::new(Arc::clone(&system), 0.002).unwrap();
    exec.add_manipulator(Scenario::new().at(0.01, &theta1, 1.0).unwrap());
    let e = exec.simulate_until(0.1, 100).unwrap_err();
    assert!(
        matches!(&e, Error::Observer(m) if m.contains("controller.theta1: fed by the connection plant.theta1 -> controller.theta1")
            && m.contains("t = 0.01")),
        "{e}"
    );
}
