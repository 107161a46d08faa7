//! Typed variable handles and an execution that owns its system: a handle is resolved once and
//! checked for its type; another system's handle is refused; an input's start value set by
//! handle before initialisation is the one the run starts from (as `set_parameter`'s); an
//! execution is `Send` and runs on another thread; Integer and Boolean come back typed.

use cosim_engine::{Error, Execution, System, Value};
use std::sync::Arc;
use test_support::packed_ssp as ssp;

fn open() -> Arc<System> {
    Arc::new(System::open(&ssp("ifntsmc2")).unwrap())
}

#[test]
fn a_handle_is_checked_for_its_type_and_its_system() {
    let system = open();
    let e = system.var::<i32>("plant.theta2").unwrap_err();
    assert!(
        matches!(&e, Error::Variable(m) if m.contains("plant.theta2 is a Real variable; the handle asked for a Integer")),
        "{e}"
    );
    let e = system.var::<f64>("plant.nothing").unwrap_err();
    assert!(
        e.to_string().contains("plant has no variable nothing"),
        "{e}"
    );

    let other = open();
    let theirs = other.var::<f64>("plant.theta2").unwrap();
    let mut exec = Execution::new(Arc::clone(&system), 0.002).unwrap();
    let e = exec.get(&theirs).unwrap_err();
    assert!(e.to_string().contains("comes from another system"), "{e}");
}

#[test]
fn integer_and_boolean_handles_read_their_own_types() {
    let system = open();
    let n = system.var::<i32>("plant.n_modes").unwrap();
    let stiff = system.var::<bool>("plant.geometric_stiffening").unwrap();
    let warn = system.var::<bool>("plant.validity_warning").unwrap();
    let mut exec = Execution::new(Arc::clone(&system), 0.002).unwrap();
    exec.simulate_until(0.01, 100).unwrap();
    assert_eq!(exec.get(&n).unwrap(), 2);
    assert!(!exec.get(&stiff).unwrap());
    assert!(!exec.get(&warn).unwrap());
}

/// theta2 after 0.5 s of a run whose controller.yd2 starts at `yd2`, set one way or the other.
fn theta2_after(system: &Arc<System>, set: impl FnOnce(&mut Execution)) -> u64 {
    let theta2 = system.var::<f64>("plant.theta2").unwrap();
    let mut exec = Execution::new(Arc::clone(system), 0.002).unwrap();
    set(&mut exec);
    exec.simulate_until(0.5, 1000).unwrap();
    exec.get(&theta2).unwrap().to_bits()
}

#[test]
fn an_inputs_start_value_set_by_handle_before_initialisation_is_the_runs() {
    let system = open();
    let yd2 = system.var::<f64>("controller.yd2").unwrap();
    assert_eq!(yd2.causality(), "input");
    let by_handle = theta2_after(&system, |e| e.set(&yd2, 0.3).unwrap());
    let by_name = theta2_after(&system, |e| {
        e.set_parameter("controller.yd2", Value::Real(0.3)).unwrap()
    });
    let by_value = theta2_after(&system, |e| {
        e.set_value("controller.yd2", Value::Real(0.3)).unwrap()
    });
    let default = theta2_after(&system, |_| {});
    assert_eq!(by_handle, by_name);
    assert_eq!(by_value, by_name);
    assert_ne!(by_handle, default, "the start value took effect");
    // an output has no start value to set
    let u1 = system.var::<f64>("controller.u1").unwrap();
    let mut exec = Execution::new(Arc::clone(&system), 0.002).unwrap();
    let e = exec.set(&u1, 1.0).unwrap_err();
    assert!(e.to_string().contains("not a parameter or an input"), "{e}");
}

/// What a program keeps: the system and its execution in one struct, moved to a thread.
struct Rig {
    theta2: cosim_engine::Var<f64>,
    exec: Execution,
}

#[test]
fn an_execution_owns_its_system_and_runs_on_another_thread() {
    fn is_send<T: Send>(_: &T) {}
    let system = open();
    let mut rig = Rig {
        theta2: system.var("plant.theta2").unwrap(),
        exec: Execution::new(system, 0.002).unwrap(),
    };
    is_send(&rig);
    rig.exec.initialize().unwrap();
    let there = std::thread::spawn(move || {
        for _ in 0..250 {
            rig.exec.step().unwrap();
        }
        let x = rig.exec.get(&rig.theta2).unwrap();
        (rig, x)
    });
    let (mut rig, x) = there.join().unwrap();
    assert!(x.is_finite() && x != 0.0, "theta2(0.5 s) = {x}");
    assert_eq!(rig.exec.steps(), 250);
    rig.exec.terminate().unwrap();
}
