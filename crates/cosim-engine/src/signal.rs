//! A model in Rust that ships with the engine: [`Signal`], Real outputs computed from time by
//! a closure (a reference profile, a disturbance, a test input), a component like an FMU's.
//! It is also the worked example of the [`Model`] / [`Slave`] seam.

use crate::Causality;
use crate::Result;
use crate::description::{ModelDescription, VarType, Variable};
use crate::messages::MessageLog;
use crate::model::Model;
use crate::slave::{Slave, SlaveResult};
use std::sync::Arc;

type SignalFn = dyn Fn(f64, &mut [f64]) + Send + Sync;

/// Real outputs `y[k] = f(t)[k]` at each communication point, no inputs (module documentation).
pub struct Signal {
    description: ModelDescription,
    f: Arc<SignalFn>,
}

impl Signal {
    /// A signal named `name` with the outputs `outputs` (value references 0, 1, ... in that
    /// order); `f(t, y)` writes their values at time `t`.
    pub fn new(
        name: &str,
        outputs: &[&str],
        f: impl Fn(f64, &mut [f64]) + Send + Sync + 'static,
    ) -> Result<Self> {
        let mut description = ModelDescription::new(name);
        for (k, o) in outputs.iter().enumerate() {
            description =
                description.with(Variable::new(o, k as u32, VarType::Real, Causality::Output))?;
        }
        Ok(Signal {
            description,
            f: Arc::new(f),
        })
    }
}

impl Model for Signal {
    fn description(&self) -> &ModelDescription {
        &self.description
    }

    fn instantiate(&self, _name: &str, _log: &MessageLog) -> Result<Box<dyn Slave>> {
        Ok(Box::new(SignalSlave {
            f: Arc::clone(&self.f),
            y: vec![0.0; self.description.variables.len()],
        }))
    }

    fn source(&self) -> String {
        format!("signal {}", self.description.name)
    }
}

struct SignalSlave {
    f: Arc<SignalFn>,
    y: Vec<f64>,
}

impl SignalSlave {
    fn at(&mut self, t: f64) {
        (self.f)(t, &mut self.y);
    }
}

impl Slave for SignalSlave {
    fn setup_experiment(&mut self, start: f64) -> SlaveResult {
        self.at(start);
        Ok(())
    }
    fn do_step(&mut self, t: f64, h: f64) -> SlaveResult {
        self.at(t + h);
        Ok(())
    }
    fn reset(&mut self) -> SlaveResult {
        self.at(0.0);
        Ok(())
    }
    fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> SlaveResult {
        for (o, &vr) in out.iter_mut().zip(vrs) {
            *o = *self
                .y
                .get(vr as usize)
                .ok_or_else(|| format!("no output with value reference {vr}"))?;
        }
        Ok(())
    }
    fn set_real(&mut self, _: &[u32], _: &[f64]) -> SlaveResult {
        Err("a signal's outputs cannot be set".into())
    }
}
