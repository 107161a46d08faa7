//! A program that installs its logger after the engine has run: the engine took no logger, so
//! env_logger's installation succeeds, and the messages of an execution before and after are
//! the execution's. (A test binary of its own: the process's logger is set once.)

mod common;

use common::{H, chain};
use cosim_engine::{Execution, System, Value};
use std::sync::Arc;

fn refused_run_messages(system: &Arc<System>) -> usize {
    let mut exec = Execution::new(Arc::clone(system), H).unwrap();
    exec.set_parameter("b.k", Value::Real(-1.0)).unwrap();
    exec.simulate_until(0.01, 100).unwrap_err();
    let m = exec.take_messages().messages;
    assert!(m.iter().all(|m| m.component == "b"), "{m:?}");
    m.len()
}

#[test]
fn env_logger_installs_after_a_run_and_the_messages_stay_the_executions() {
    let system = chain("logger_after");
    let before = refused_run_messages(&system);
    assert!(before > 0, "b said why");
    env_logger::Builder::new()
        .is_test(true)
        .try_init()
        .expect("the engine installed no logger, so the program's installs");
    assert_eq!(refused_run_messages(&system), before);
}
