//! A co-simulation algorithm of the program's own, behind the engine's `Algorithm` trait: the
//! controller sampled every N-th communication step (its torques held in between, as a slower
//! digital controller's would be), the plant stepped at every one. The engine calls the
//! algorithm at each stage; the algorithm gets, sets and steps through `Instances`.
//!
//! `cargo run --release -p cosim-engine --example multirate -- 2` (N = 2: the controller at
//! 4 ms) from the workspace root, after `cargo run --release -p fmu-pack`.

use cosim_engine::{Algorithm, Error, Execution, Instances, Link, Result, System, VarType};
use std::path::Path;
use std::sync::Arc;

/// Component `slow` steps every `every` communication steps; the others at each.
struct MultiRate {
    slow: String,
    every: u64,
    slow_index: usize,
    links: Vec<Link>,
    steps: u64,
}

impl MultiRate {
    /// Whether component `c` starts a step of its own at the current communication point.
    fn due(&self, c: usize) -> bool {
        c != self.slow_index || self.steps.is_multiple_of(self.every)
    }

    /// Every Real link into a component that is due, in the system's feedthrough order.
    fn transfer(&mut self, fmus: &mut Instances<'_>, all: bool) -> Result<()> {
        for l in &self.links {
            if !(all || self.due(l.to.0)) {
                continue;
            }
            let mut x = [0.0];
            fmus.get_real(l.from.0, &[l.from.1], &mut x)?;
            fmus.set_real(l.to.0, &[l.to.1], &x)?;
        }
        Ok(())
    }
}

impl Algorithm for MultiRate {
    fn name(&self) -> &str {
        "multirate"
    }

    fn setup(&mut self, system: &System) -> Result<()> {
        self.slow_index = system
            .component(&self.slow)
            .ok_or_else(|| Error::System(format!("multirate: no component {}", self.slow)))?;
        if let Some(l) = system.links.iter().find(|l| l.ty != VarType::Real) {
            return Err(Error::System(format!(
                "multirate: {} is not a Real connection",
                l.label
            )));
        }
        self.links = system.links.clone();
        self.steps = 0;
        Ok(())
    }

    fn initialize(&mut self, fmus: &mut Instances<'_>, _t: f64) -> Result<()> {
        self.transfer(fmus, true)
    }

    fn exchange(&mut self, fmus: &mut Instances<'_>, _t: f64) -> Result<()> {
        self.transfer(fmus, false)
    }

    fn do_step(&mut self, fmus: &mut Instances<'_>, t: f64, h: f64) -> Result<()> {
        for c in 0..fmus.len() {
            if c != self.slow_index {
                fmus.do_step(c, t, h)?;
            } else if self.due(c) {
                fmus.do_step(c, t, self.every as f64 * h)?;
            }
        }
        self.steps += 1;
        Ok(())
    }
}

fn main() -> std::result::Result<(), Box<dyn std::error::Error>> {
    let every: u64 = std::env::args().nth(1).map_or(Ok(2), |s| s.parse())?;
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let system = Arc::new(System::open(&root.join("target/ssp/ifntsmc2.ssp"))?);
    let theta2 = system.var::<f64>("plant.theta2")?;
    let mut finals = Vec::new();
    for n in [1, every] {
        let mut exec = Execution::new(Arc::clone(&system), 0.002)?;
        exec.set_algorithm(Box::new(MultiRate {
            slow: "controller".into(),
            every: n,
            slow_index: 0,
            links: Vec::new(),
            steps: 0,
        }))?;
        exec.simulate_until(3.0, 10_000)?;
        let x = exec.get(&theta2)?;
        exec.terminate()?;
        println!(
            "controller every {n} step(s) ({} ms): theta2(3 s) = {x:.6} rad",
            2 * n
        );
        finals.push(x);
    }
    // at every step it is the built-in propagating algorithm, bit for bit
    let mut exec = Execution::new(Arc::clone(&system), 0.002)?;
    exec.simulate_until(3.0, 10_000)?;
    let built_in = exec.get(&theta2)?;
    if built_in.to_bits() != finals[0].to_bits() {
        return Err(format!("N = 1 gives {}, propagating {built_in}", finals[0]).into());
    }
    // sampled slower, the loop still reaches the 0.5 rad target
    if finals.iter().any(|x| (x - 0.5).abs() > 0.01) {
        return Err(format!("theta2(3 s) = {finals:?}, not within 0.01 of 0.5 rad").into());
    }
    Ok(())
}
