//! What changes a run from outside, behind a trait (libcosim's manipulators): at every
//! communication point, after the exchange and before the observers see the point, each
//! manipulator may set parameters and unconnected inputs through a [`Writer`]; if any did, the
//! links are exchanged again, so a change reaches the inputs it feeds through direct
//! feedthrough before the next step. [`Scenario`] is the built-in one: sets scheduled at times
//! (the setpoint step of a study) or made once a condition on the run holds.

use crate::ssp::Value;
use crate::variable::{Kind, Var};
use crate::view::{View, Writer};
use crate::{Error, Result};
use std::any::Any;

/// What a manipulator's call returns (an error stops the run like an FMU's, kind `Observer`).
pub type ManipulatorResult = std::result::Result<(), Box<dyn std::error::Error + Send + Sync>>;

/// Changes a run (module documentation). Called at every communication point in the order
/// the manipulators were added, the start point included.
pub trait Manipulator: Any + Send {
    /// At the communication point `time` (`steps` steps from the start): set what the next
    /// step starts from.
    fn at_point(&mut self, time: f64, steps: u64, slaves: &mut Writer<'_, '_>)
    -> ManipulatorResult;
}

/// A set of one variable to one value, its type erased.
type SetFn = dyn Fn(&mut Writer<'_, '_>) -> Result<()> + Send;

/// One set a scenario makes: a variable (type erased) and its value.
struct Action {
    set: Box<SetFn>,
    label: String,
}

impl Action {
    fn new<T: Kind>(var: &Var<T>, value: T) -> Self {
        let var = var.clone();
        let label = format!("{} = {}", var.name(), value.clone().into_value());
        Action {
            set: Box::new(move |w| w.set(&var, value.clone())),
            label,
        }
    }
}

type Condition = Box<dyn FnMut(f64, &mut View<'_, '_>) -> Result<bool> + Send>;

/// Scheduled and conditional sets (module documentation). A scheduled set happens at the first
/// communication point at or after its time (within a part in 10^9 of it, so that `1.0` meets
/// the point 500 x 0.002); a conditional one at the first point where its condition holds,
/// once. Each set is kept with the time it was made (`log`).
#[derive(Default)]
pub struct Scenario {
    /// (time, action), in the order of time (stable for equal times).
    scheduled: Vec<(f64, Action)>,
    next: usize,
    conditional: Vec<(Condition, Action, bool)>,
    log: Vec<(f64, String)>,
}

impl Scenario {
    /// An empty scenario.
    pub fn new() -> Self {
        Scenario::default()
    }

    /// Sets `var` to `value` at time `t` (finite).
    pub fn at<T: Kind>(mut self, t: f64, var: &Var<T>, value: T) -> Result<Self> {
        if !t.is_finite() {
            return Err(Error::Variable(format!(
                "scenario: {} at t = {t}: the time must be finite",
                var.name()
            )));
        }
        let k = self.scheduled.partition_point(|(s, _)| *s <= t);
        self.scheduled.insert(k, (t, Action::new(var, value)));
        Ok(self)
    }

    /// Sets `var` to `value` at the first point where `condition(time, view)` is true.
    pub fn when<T: Kind>(
        mut self,
        condition: impl FnMut(f64, &mut View<'_, '_>) -> Result<bool> + Send + 'static,
        var: &Var<T>,
        value: T,
    ) -> Self {
        self.conditional
            .push((Box::new(condition), Action::new(var, value), false));
        self
    }

    /// The sets made so far: (time, `name = value`).
    pub fn log(&self) -> &[(f64, String)] {
        &self.log
    }
}

impl Manipulator for Scenario {
    fn at_point(&mut self, time: f64, _steps: u64, w: &mut Writer<'_, '_>) -> ManipulatorResult {
        let reached = |t: f64| time >= t - 1e-9 * t.abs().max(1.0);
        while let Some((t, action)) = self.scheduled.get(self.next) {
            if !reached(*t) {
                break;
            }
            (action.set)(w).map_err(|e| format!("scenario at t = {t}: {e}"))?;
            self.log.push((time, action.label.clone()));
            self.next += 1;
        }
        for (condition, action, done) in &mut self.conditional {
            if *done {
                continue;
            }
            if condition(time, &mut w.view).map_err(|e| format!("scenario condition: {e}"))? {
                (action.set)(w).map_err(|e| format!("scenario at t = {time}: {e}"))?;
                self.log.push((time, action.label.clone()));
                *done = true;
            }
        }
        Ok(())
    }
}

/// `Value` of a kind, for the log's labels.
impl std::fmt::Display for Value {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Value::Real(x) => write!(f, "{x}"),
            Value::Integer(x) => write!(f, "{x}"),
            Value::Boolean(x) => write!(f, "{x}"),
            Value::String(x) => write!(f, "{x:?}"),
            Value::Binary(x) => write!(f, "0x{}", crate::value::to_hex(x)),
            other => f.write_str(&other.to_text()),
        }
    }
}
