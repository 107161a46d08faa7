//! Typed variable handles and an execution that owns its system, on the engine's test FMU
//! (`common`): a handle is resolved once and checked for its type; another system's handle is
//! refused; an input's start value set by handle before initialisation is the one the run
//! starts from (as `set_parameter`'s); an execution is `Send` and runs on another thread;
//! Integer, Boolean and String come back typed.

mod common;

use common::*;
use cosim_engine::{Error, Execution, System, Value};
use std::sync::Arc;

#[test]
fn a_handle_is_checked_for_its_type_and_its_system() {
    let system = chain("handle-type");
    let e = system.var::<i32>("b.x").unwrap_err();
    assert!(
        matches!(&e, Error::Variable(m) if m.contains("b.x is a Real variable; the handle asked for a Integer")),
        "{e}"
    );
    let e = system.var::<f64>("b.nothing").unwrap_err();
    assert!(e.to_string().contains("b has no variable nothing"), "{e}");

    let other = chain("handle-other");
    let theirs = other.var::<f64>("b.x").unwrap();
    let mut exec = Execution::new(Arc::clone(&system), H).unwrap();
    let e = exec.get(&theirs).unwrap_err();
    assert!(e.to_string().contains("comes from another system"), "{e}");
}

#[test]
fn integer_boolean_and_string_handles_read_their_own_types() {
    let system = chain("handle-kinds");
    let order = system.var::<i32>("a.order").unwrap();
    let positive = system.var::<bool>("a.positive").unwrap();
    let negative = system.var::<bool>("b.positive").unwrap();
    let label = system.var::<String>("a.label").unwrap();
    let b_label = system.var::<String>("b.label").unwrap();
    let mut exec = Execution::new(Arc::clone(&system), H).unwrap();
    exec.simulate_until(0.1, 100).unwrap();
    assert_eq!(exec.get(&order).unwrap(), 2, "the .ssv's value");
    assert!(exec.get(&positive).unwrap(), "a.x > 0");
    assert!(
        exec.get(&negative).unwrap(),
        "b.x > 0 too (its gain is what is negative)"
    );
    assert_eq!(exec.get(&label).unwrap(), "lead");
    assert_eq!(
        exec.get(&b_label).unwrap(),
        "tiny",
        "the model's start value"
    );
}

/// b.x after 0.2 s of a run set up one way or another.
fn bx_after(system: &Arc<System>, set: impl FnOnce(&mut Execution)) -> u64 {
    let x = system.var::<f64>("b.x").unwrap();
    let mut exec = Execution::new(Arc::clone(system), H).unwrap();
    set(&mut exec);
    exec.simulate_until(0.2, 1000).unwrap();
    exec.get(&x).unwrap().to_bits()
}

#[test]
fn an_inputs_start_value_set_by_handle_before_initialisation_is_the_runs() {
    let system = chain("handle-start");
    let u = system.var::<f64>("a.u").unwrap();
    assert_eq!(u.causality(), cosim_engine::Causality::Input);
    let by_handle = bx_after(&system, |e| e.set(&u, 0.3).unwrap());
    let by_name = bx_after(&system, |e| {
        e.set_parameter("a.u", Value::Real(0.3)).unwrap()
    });
    let by_value = bx_after(&system, |e| e.set_value("a.u", Value::Real(0.3)).unwrap());
    let default = bx_after(&system, |_| {});
    assert_eq!(by_handle, by_name);
    assert_eq!(by_value, by_name);
    // linear in the held input: 0.3 of the run with U_A = 1
    let (a, d) = (f64::from_bits(by_handle), f64::from_bits(default));
    assert!((a - 0.3 * d / U_A).abs() < 1e-14, "{a} against 0.3 x {d}");
    // an output has no start value to set
    let y = system.var::<f64>("a.y").unwrap();
    let mut exec = Execution::new(Arc::clone(&system), H).unwrap();
    let e = exec.set(&y, 1.0).unwrap_err();
    assert!(e.to_string().contains("not a parameter or an input"), "{e}");
}

/// What a program keeps: the system and its execution in one struct, moved to a thread.
struct Rig {
    x: cosim_engine::Var<f64>,
    exec: Execution,
}

#[test]
fn an_execution_owns_its_system_and_runs_on_another_thread() {
    fn is_send<T: Send>(_: &T) {}
    let system = chain("handle-thread");
    let mut rig = Rig {
        x: system.var("a.x").unwrap(),
        exec: Execution::new(system, H).unwrap(),
    };
    is_send(&rig);
    rig.exec.initialize().unwrap();
    let there = std::thread::spawn(move || {
        for _ in 0..25 {
            rig.exec.step().unwrap();
        }
        let x = rig.exec.get(&rig.x).unwrap();
        (rig, x)
    });
    let (mut rig, x) = there.join().unwrap();
    assert_close(&[x], &[lead(25)[25]], "a.x(0.25 s)");
    assert_eq!(rig.exec.steps(), 25);
    rig.exec.terminate().unwrap();
}
