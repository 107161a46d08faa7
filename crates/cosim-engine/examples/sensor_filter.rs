//! A model written in Rust taking part in a run like an FMU (the `Model` / `Slave` seam): a
//! first-order sensor filter on the measured joint-2 angle, put between the plant and the
//! controller of the paper's system, which is otherwise the packed SSP's. The filter's output
//! is its state (no direct feedthrough), integrated exactly over each step:
//! y' = (u - y) / tau, y(t + h) = u + (y(t) - u) exp(-h / tau) with u held.
//!
//! `cargo run --release -p cosim-engine --example sensor_filter -- 0.01` (tau = 10 ms) from the
//! workspace root, after `cargo run --release -p fmu-pack`.

use cosim_engine::{
    Causality, Execution, MessageLog, Model, ModelDescription, Slave, SlaveResult, System,
    SystemBuilder, VarType, Variable,
};
use std::path::Path;
use std::sync::Arc;

struct Lag {
    description: ModelDescription,
    tau: f64,
}

impl Lag {
    fn new(tau: f64) -> cosim_engine::Result<Self> {
        let description = ModelDescription::new("Lag")
            .with(Variable::new("u", 0, VarType::Real, Causality::Input).with_unit("rad"))?
            .with(Variable::new("y", 1, VarType::Real, Causality::Output).with_unit("rad"))?
            .with_dependencies("y", &[])?;
        Ok(Lag { description, tau })
    }
}

struct LagSlave {
    tau: f64,
    u: f64,
    y: f64,
    log: MessageLog,
}

impl Model for Lag {
    fn description(&self) -> &ModelDescription {
        &self.description
    }
    fn instantiate(&self, _: &str, log: &MessageLog) -> cosim_engine::Result<Box<dyn Slave>> {
        Ok(Box::new(LagSlave {
            tau: self.tau,
            u: 0.0,
            y: 0.0,
            log: log.clone(),
        }))
    }
    fn source(&self) -> String {
        format!("a first-order lag, tau = {} s", self.tau)
    }
}

impl Slave for LagSlave {
    /// The filter starts settled on its initial input.
    fn exit_initialization_mode(&mut self) -> SlaveResult {
        self.y = self.u;
        Ok(())
    }
    fn do_step(&mut self, _t: f64, h: f64) -> SlaveResult {
        self.y = self.u + (self.y - self.u) * (-h / self.tau).exp();
        Ok(())
    }
    fn terminate(&mut self) -> SlaveResult {
        self.log.log(
            log::Level::Info,
            "",
            &format!("filtered to y = {:.6}", self.y),
        );
        Ok(())
    }
    fn reset(&mut self) -> SlaveResult {
        (self.u, self.y) = (0.0, 0.0);
        Ok(())
    }
    fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> SlaveResult {
        for (o, &vr) in out.iter_mut().zip(vrs) {
            *o = match vr {
                0 => self.u,
                1 => self.y,
                _ => return Err(format!("no Real variable {vr}")),
            };
        }
        Ok(())
    }
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> SlaveResult {
        for (&vr, &x) in vrs.iter().zip(values) {
            match vr {
                0 => self.u = x,
                _ => return Err(format!("only u (0) is set, not {vr}")),
            }
        }
        Ok(())
    }
}

/// The packed system with plant.theta2 -> lag -> controller.theta2 instead of the direct link.
fn filtered(root: &Path, tau: f64) -> Result<System, Box<dyn std::error::Error>> {
    let like = System::open(&root.join("target/ssp/ifntsmc2.ssp"))?;
    let mut b = SystemBuilder::new("filtered");
    for c in &like.components {
        b.add_model(&c.name, Arc::clone(&c.model))?;
        for p in &c.parameters {
            b.set_parameter(&format!("{}.{}", c.name, p.variable.name), p.value.clone())?;
        }
    }
    b.add_model("sensor", Arc::new(Lag::new(tau)?))?;
    for l in &like.links {
        let (from, to) = l.label.split_once(" -> ").ok_or("a link label")?;
        if to == "controller.theta2" {
            b.connect(from, "sensor.u")?.connect("sensor.y", to)?;
        } else {
            b.connect(from, to)?;
        }
    }
    Ok(b.build()?)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let tau: f64 = std::env::args().nth(1).map_or(Ok(0.01), |s| s.parse())?;
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut peaks = Vec::new();
    for (what, system) in [
        (
            "direct",
            System::open(&root.join("target/ssp/ifntsmc2.ssp"))?,
        ),
        ("filtered", filtered(&root, tau)?),
    ] {
        let w_tip = system.var::<f64>("plant.w_tip")?;
        let theta2 = system.var::<f64>("plant.theta2")?;
        let mut exec = Execution::new(system, 0.002)?;
        exec.initialize()?;
        let mut peak: f64 = 0.0;
        for _ in 0..1500 {
            exec.step()?;
            peak = peak.max(exec.get(&w_tip)?.abs());
        }
        let end = exec.get(&theta2)?;
        exec.terminate()?;
        let messages = exec.take_messages();
        let said: Vec<&str> = messages
            .messages
            .iter()
            .filter(|m| m.component == "sensor")
            .map(|m| m.text.as_str())
            .collect();
        println!(
            "{what}: peak |w_tip| {:.2} mm, theta2(3 s) = {end:.5} rad {said:?}",
            peak * 1e3
        );
        peaks.push((peak, end));
    }
    if (peaks[1].1 - 0.5).abs() > 0.01 {
        return Err(format!("the filtered loop ends at {} rad", peaks[1].1).into());
    }
    Ok(())
}
