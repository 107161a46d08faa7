//! Manipulators and read-only observers, on the engine's test FMU (`common`): a step of the
//! lead's input (u from 1 to 0.2 at t = 0.5 s) made by a `Scenario` gives the run of a system
//! whose source component steps at that time, bit for bit, and the exact solution of a stepped
//! input; a conditional set happens once, at the first point its condition holds; a connected
//! input is refused by name; an observer of the program's own reads by handle.

mod common;

use common::*;
use cosim_engine::{
    Error, Execution, Observer, ObserverResult, Output, Point, Recorder, Scenario, Signal, System,
    SystemBuilder, Table, Value, Var,
};
use std::sync::Arc;

const STEP_AT: f64 = 0.5;
const AFTER: f64 = 0.2;

/// An observer of the test's own: the peak of b.x and a.u at every point, read by handle.
struct Peak {
    x: Var<f64>,
    u: Var<f64>,
    peak: f64,
    u_seen: Vec<(f64, f64)>,
}

impl Observer for Peak {
    fn observe(&mut self, point: &mut Point<'_, '_>) -> ObserverResult {
        self.peak = self.peak.max(point.get(&self.x)?);
        let u = point.get(&self.u)?;
        self.u_seen.push((point.time, u));
        Ok(())
    }
}

fn run(exec: &mut Execution, seconds: f64) -> Table {
    let names = names(&["a.x", "b.x"]);
    let rec = Recorder::new(exec.system(), &Output::Memory, Some(&names)).unwrap();
    let rec = exec.add_observer(rec);
    exec.simulate_until(seconds, 10_000).unwrap();
    exec.terminate().unwrap();
    exec.remove_observer::<Recorder>(rec)
        .and_then(Recorder::into_table)
        .unwrap()
}

#[test]
fn a_scheduled_step_is_the_run_of_a_stepping_source_and_the_exact_solution() {
    let system = Arc::new(chain_in_code().build().unwrap());
    let u = system.var::<f64>("a.u").unwrap();
    let mut exec = Execution::new(Arc::clone(&system), H).unwrap();
    let scenario = exec.add_manipulator(Scenario::new().at(STEP_AT, &u, AFTER).unwrap());
    let peak = exec.add_observer(Peak {
        x: system.var("b.x").unwrap(),
        u: u.clone(),
        peak: 0.0,
        u_seen: Vec::new(),
    });
    let manipulated = run(&mut exec, 1.0);
    let log = exec
        .manipulator::<Scenario>(scenario)
        .unwrap()
        .log()
        .to_vec();
    assert_eq!(log.len(), 1, "{log:?}");
    assert!(
        (log[0].0 - STEP_AT).abs() < 1e-12 && log[0].1 == "a.u = 0.2",
        "{log:?}"
    );
    let p = exec.remove_observer::<Peak>(peak).unwrap();
    for &(t, u) in &p.u_seen {
        let want = if t < STEP_AT - 1e-9 { U_A } else { AFTER };
        assert_eq!(u, want, "a.u at t = {t}");
    }
    // the exact solution: a follows 1 up to t = 0.5, then 0.2
    let mut xa = vec![0.0];
    for n in 0..100 {
        let u = if n < 50 { U_A } else { AFTER };
        xa.push(tiny_step(xa[n], u, K_A, H));
    }
    assert_close(manipulated.column("a.x").unwrap(), &xa, "a.x");
    let bx = manipulated.column("b.x").unwrap();
    assert!(p.peak == bx.iter().cloned().fold(0.0, f64::max) && p.peak > 0.3);

    // the same step from a source component connected to a.u
    let stepping = {
        let mut b = SystemBuilder::new("stepping");
        b.add_fmu("a", &tiny()).unwrap();
        b.add_fmu("b", &tiny()).unwrap();
        let source = Signal::new("source", &["u"], |t, y| {
            y[0] = if t >= STEP_AT - 1e-9 { AFTER } else { U_A }
        })
        .unwrap();
        b.add_model("source", Arc::new(source)).unwrap();
        b.connect("source.u", "a.u").unwrap();
        b.connect("a.y", "b.u").unwrap();
        for (p, v) in [("a.k", K_A), ("b.k", K_B), ("b.gain", GAIN_B)] {
            b.set_parameter(p, Value::Real(v)).unwrap();
        }
        b.step_size(H).build().unwrap()
    };
    let mut other = Execution::new(stepping, H).unwrap();
    let fed = run(&mut other, 1.0);
    for n in ["a.x", "b.x"] {
        assert_eq!(bits(&manipulated, n), bits(&fed, n), "{n}");
    }
    // and it is a step: the run without it differs after t = 0.5 s only
    let mut plain = Execution::new(Arc::clone(&system), H).unwrap();
    let unstepped = run(&mut plain, 1.0);
    let (a, b) = (bits(&manipulated, "a.x"), bits(&unstepped, "a.x"));
    assert_eq!(a[..=50], b[..=50], "the same up to t = 0.5 s");
    assert_ne!(a[51..], b[51..]);
}

#[test]
fn a_conditional_set_happens_once_where_its_condition_first_holds() {
    let system: Arc<System> = Arc::new(chain_in_code().build().unwrap());
    let u = system.var::<f64>("a.u").unwrap();
    let bx = system.var::<f64>("b.x").unwrap();
    let mut exec = Execution::new(Arc::clone(&system), H).unwrap();
    let watch = bx.clone();
    let id = exec.add_manipulator(Scenario::new().when(
        move |_, view| Ok(view.get(&watch)? > 0.25),
        &u,
        0.0,
    ));
    exec.simulate_until(1.0, 10_000).unwrap();
    let log = exec.manipulator::<Scenario>(id).unwrap().log().to_vec();
    assert_eq!(log.len(), 1, "{log:?}");
    // the first point where b.x > 0.25 on the unmanipulated exact solution
    let xa = lead(100);
    let mut x = vec![0.0];
    for n in 0..100 {
        x.push(tiny_step(x[n], xa[n], K_B, H));
    }
    let first = x.iter().position(|&x| x > 0.25).unwrap();
    assert!(
        (log[0].0 - first as f64 * H).abs() < 1e-9,
        "{log:?}, first {first}"
    );
    assert_eq!(exec.get(&u).unwrap(), 0.0);
}

#[test]
fn a_manipulator_may_not_set_an_input_a_connection_feeds() {
    let system = Arc::new(chain_in_code().build().unwrap());
    let bu = system.var::<f64>("b.u").unwrap();
    let mut exec = Execution::new(Arc::clone(&system), H).unwrap();
    exec.add_manipulator(Scenario::new().at(0.05, &bu, 1.0).unwrap());
    let e = exec.simulate_until(0.1, 100).unwrap_err();
    assert!(
        matches!(&e, Error::Observer(m) if m.contains("b.u: fed by the connection a.y -> b.u")
            && m.contains("t = 0.05")),
        "{e}"
    );
}
