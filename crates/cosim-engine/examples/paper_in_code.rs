//! The paper's system (Xu et al., Electronics 2022, 11, 1263) built in code, the way a program
//! that owns its logging and its run would do it:
//!
//! - the program installs env_logger first; the engine takes no logger, and every FMU message
//!   of the execution still comes back from `take_messages`;
//! - the plant and controller FMUs are added under names, connected output to input, and given
//!   the parameter files' values by name (`SystemBuilder`), with the checks of the SSP reader;
//! - a `Scenario` steps the joint-2 reference yd2 from 0.5 to 0.8 rad at t = 1 s;
//! - an observer of the program's own tracks the peak tip deflection and when theta2 settles
//!   within 2 % of the new target, reading by handle (a read-only view).
//!
//! `cargo run --release -p cosim-engine --example paper_in_code` from the workspace root, after
//! `cargo run --release -p fmu-pack` (the README's test command runs it).

use cosim_engine::{
    Execution, Forward, Observer, ObserverResult, Point, Scenario, SystemBuilder, Var, ssp,
};
use std::path::Path;

/// The peak |w_tip| after the step and the last time theta2 was outside the 2 % band.
struct Settling {
    theta2: Var<f64>,
    w_tip: Var<f64>,
    step_at: f64,
    target: f64,
    peak_w: f64,
    last_outside: f64,
}

impl Observer for Settling {
    fn observe(&mut self, point: &mut Point<'_, '_>) -> ObserverResult {
        if point.time < self.step_at {
            return Ok(());
        }
        let theta2 = point.get(&self.theta2)?;
        self.peak_w = self.peak_w.max(point.get(&self.w_tip)?.abs());
        if (theta2 - self.target).abs() > 0.02 * (self.target - 0.5).abs() {
            self.last_outside = point.time;
        }
        Ok(())
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    env_logger::init();
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let fmu = |name: &str| root.join(format!("target/fmu/{name}.fmu"));
    let params = |name: &str| root.join(format!("systems/params/{name}.ssv"));

    let mut b = SystemBuilder::new("paper");
    b.add_fmu("plant", &fmu("RigidFlexibleArm"))?
        .add_fmu("controller", &fmu("IFNTSMC"))?;
    for y in [
        "theta1", "theta2", "dtheta1", "dtheta2", "q1", "q2", "dq1", "dq2",
    ] {
        b.connect(&format!("plant.{y}"), &format!("controller.{y}"))?;
    }
    b.connect("controller.u1", "plant.u1")?
        .connect("controller.u2", "plant.u2")?;
    // the arm's data for both (the controller's nominal model), the tuned gains for the law
    for (component, files) in [
        ("plant", &["setA-2modes"][..]),
        ("controller", &["setA-2modes", "ifntsmc2"][..]),
    ] {
        for file in files {
            let path = params(file);
            for p in ssp::read_ssv(&path, &path.display().to_string())? {
                let known = b
                    .components()
                    .iter()
                    .any(|c| c.name == component && c.description().variable(&p.name).is_some());
                if known {
                    b.set_parameter(&format!("{component}.{}", p.name), p.value)?;
                }
            }
        }
    }
    let system = b.step_size(0.002).stop_time(4.0).build()?;

    let yd2 = system.var::<f64>("controller.yd2")?;
    let settling = Settling {
        theta2: system.var("plant.theta2")?,
        w_tip: system.var("plant.w_tip")?,
        step_at: 1.0,
        target: 0.8,
        peak_w: 0.0,
        last_outside: 1.0,
    };
    let mut exec = Execution::new(system, 0.002)?;
    exec.forward_messages(Forward::Log);
    exec.set(&yd2, 0.5)?;
    let scenario = exec.add_manipulator(Scenario::new().at(1.0, &yd2, 0.8)?);
    let watch = exec.add_observer(settling);
    exec.simulate_until(4.0, 10_000)?;
    exec.terminate()?;

    let s = exec
        .remove_observer::<Settling>(watch)
        .ok_or("the observer is gone")?;
    let log = exec
        .manipulator::<Scenario>(scenario)
        .ok_or("no scenario")?
        .log()
        .to_vec();
    let messages = exec.take_messages();
    println!("setpoint step: {log:?}");
    println!(
        "after the step: theta2 within 2 % of 0.8 rad from t = {:.3} s, peak |w_tip| {:.2} mm",
        s.last_outside,
        s.peak_w * 1e3
    );
    println!(
        "FMU messages of this execution: {} ({} dropped)",
        messages.messages.len(),
        messages.dropped
    );
    if s.last_outside >= 4.0 - 0.002 || !s.peak_w.is_finite() {
        return Err("theta2 did not settle after the setpoint step".into());
    }
    Ok(())
}
