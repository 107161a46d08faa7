//! Loads an SSP system, steps it by hand, reads a variable between steps and records two
//! others in memory:
//! `cargo run -p cosim-engine --example step_by_hand -- target/ssp/ifntsmc2.ssp plant.theta2 controller.u2`
//! (after `cargo run --release -p fmu-pack`); any system of FMI 2.0 Co-Simulation FMUs will do,
//! with its own variable names.

use cosim_engine::{Execution, Output, Recorder, System};
use std::sync::Arc;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let path = args
        .next()
        .unwrap_or_else(|| "target/ssp/ifntsmc2.ssp".to_string());
    let mut names: Vec<String> = args.collect();
    if names.is_empty() {
        names = vec!["plant.theta2".into(), "controller.u2".into()];
    }
    let system = Arc::new(System::open(path.as_ref())?);
    let mut exec = Execution::new(Arc::clone(&system), 0.002)?;
    let recorder = exec.add_observer(Recorder::new(&system, &Output::Memory, Some(&names))?);
    exec.initialize()?;
    for k in 1..=500 {
        exec.step()?;
        if k % 100 == 0 {
            let x = exec.value(&names[0])?;
            println!("t = {:.3} s: {} = {x:.6}", exec.time(), names[0]);
        }
    }
    exec.terminate()?;
    let table = exec
        .remove_observer::<Recorder>(recorder)
        .and_then(Recorder::into_table)
        .ok_or("an in-memory recorder returns its table")?;
    println!(
        "{} rows of {:?} recorded ({} algorithm)",
        table.columns[0].len(),
        table.header,
        exec.algorithm()
    );
    Ok(())
}
