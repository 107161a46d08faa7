//! Systems built in code: components (an FMU, FMI 2.0 or 3.0, or any [`Model`]) under names,
//! connections from outputs to inputs, parameters and start values, the experiment; every
//! step checked as the SSP reader checks it, each error naming the variable at fault. The SSP
//! reader builds its systems through this API (`ssp::resolve`).
//!
//! ```no_run
//! use cosim_engine::{SystemBuilder, Value};
//!
//! # fn main() -> cosim_engine::Result<()> {
//! let mut b = SystemBuilder::new("paper");
//! b.add_fmu("plant", "target/fmu/RigidFlexibleArm.fmu".as_ref())?
//!     .add_fmu("controller", "target/fmu/IFNTSMC.fmu".as_ref())?;
//! for y in ["theta1", "theta2", "dtheta1", "dtheta2", "q1", "q2", "dq1", "dq2"] {
//!     b.connect(&format!("plant.{y}"), &format!("controller.{y}"))?;
//! }
//! b.connect("controller.u1", "plant.u1")?
//!     .connect("controller.u2", "plant.u2")?
//!     .set_parameter("controller.yd2", Value::Real(0.5))?;
//! let system = b.step_size(0.002).stop_time(5.0).build()?;
//! # Ok(())
//! # }
//! ```

use crate::Causality;
use crate::algorithm::AlgorithmKind;
use crate::description::{VarType, Variable};
use crate::fmu::Fmu;
use crate::model::Model;
use crate::ssp::Value;
use crate::system::{Component, Experiment, Link, Parameter, System, next_system_id};
use crate::{Error, Result};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// A system being put together (module documentation).
pub struct SystemBuilder {
    name: String,
    source: Option<PathBuf>,
    experiment: Experiment,
    components: Vec<Component>,
    links: Vec<Link>,
    /// (component, input value reference) -> where the connection feeding it was made.
    fed: HashMap<(usize, u32), String>,
}

impl SystemBuilder {
    /// An empty system called `name`, starting at 0.
    pub fn new(name: &str) -> Self {
        SystemBuilder {
            name: name.to_string(),
            source: None,
            experiment: Experiment::default(),
            components: Vec::new(),
            links: Vec::new(),
            fed: HashMap::new(),
        }
    }

    /// Records the file the system was read from (for errors and reports).
    pub fn source(&mut self, path: &Path) -> &mut Self {
        self.source = Some(path.to_path_buf());
        self
    }

    /// Loads the FMU (FMI 2.0 or 3.0 Co-Simulation) at `path` as the component `name`.
    pub fn add_fmu(&mut self, name: &str, path: &Path) -> Result<&mut Self> {
        self.check_name(name)?;
        let fmu = Fmu::load(path).map_err(|e| e.context(format!("component {name}")))?;
        self.add_model(name, Arc::new(fmu))
    }

    /// Adds `model` as the component `name` (any [`Model`]: an FMU, a model in Rust).
    pub fn add_model(&mut self, name: &str, model: Arc<dyn Model>) -> Result<&mut Self> {
        self.check_name(name)?;
        self.components.push(Component {
            name: name.to_string(),
            model,
            parameters: Vec::new(),
        });
        Ok(self)
    }

    fn check_name(&self, name: &str) -> Result<()> {
        if name.is_empty() || name.contains('.') {
            return Err(Error::System(format!(
                "component name {name:?}: give a non-empty name without a dot"
            )));
        }
        if self.components.iter().any(|c| c.name == name) {
            return Err(Error::System(format!("component {name} is added twice")));
        }
        Ok(())
    }

    /// The index of the component `name`.
    pub(crate) fn index(&self, name: &str) -> Option<usize> {
        self.components.iter().position(|c| c.name == name)
    }

    /// The components added so far.
    pub fn components(&self) -> &[Component] {
        &self.components
    }

    /// Connects the output `from` to the input `to`, both `component.variable`: the ends must
    /// exist, be an output and an input of one type and (if both declare one) one unit, and the
    /// input must not be fed already.
    pub fn connect(&mut self, from: &str, to: &str) -> Result<&mut Self> {
        let end = |s: &str, role: &str| -> Result<(usize, String)> {
            let (c, v) = s.split_once('.').ok_or_else(|| {
                Error::System(format!(
                    "connect {from} -> {to}: the {role} {s:?} is not component.variable"
                ))
            })?;
            let ci = self.index(c).ok_or_else(|| {
                Error::System(format!(
                    "connect {from} -> {to}: connection {role} {s}: unknown component {c}"
                ))
            })?;
            Ok((ci, v.to_string()))
        };
        let (si, sv) = end(from, "start")?;
        let (ei, ev) = end(to, "end")?;
        let at = format!("connect {from} -> {to}");
        self.connect_at(&at, &format!("connect({from}, {to})"), (si, &sv), (ei, &ev))?;
        Ok(self)
    }

    /// `connect` of component indices and variable names; `at` prefixes every error,
    /// `origin` names this connection if another one later feeds the same input.
    pub(crate) fn connect_at(
        &mut self,
        at: &str,
        origin: &str,
        (si, start): (usize, &str),
        (ei, end): (usize, &str),
    ) -> Result<()> {
        let bad = |m: String| Error::System(format!("{at}: {m}"));
        let var = |ci: usize, name: &str, role: &str| -> Result<Variable> {
            let c = &self.components[ci];
            c.description().variable(name).cloned().ok_or_else(|| {
                match c.description().unsupported.iter().find(|(n, _)| n == name) {
                    Some((_, why)) => bad(format!(
                        "connection {role}: connector {}.{name}: {why}; the engine leaves it out",
                        c.name
                    )),
                    None => bad(format!(
                        "connection {role}: unknown connector {}.{name} (no such variable in {})",
                        c.name,
                        c.model.source()
                    )),
                }
            })
        };
        let sv = var(si, start, "start")?;
        let ev = var(ei, end, "end")?;
        let label = format!(
            "{}.{start} -> {}.{end}",
            self.components[si].name, self.components[ei].name
        );
        if sv.causality != Causality::Output {
            return Err(bad(format!(
                "connection {label}: the start connector has causality {}, not output",
                sv.causality
            )));
        }
        if ev.causality != Causality::Input {
            return Err(bad(format!(
                "connection {label}: the end connector has causality {}, not input",
                ev.causality
            )));
        }
        if sv.ty != ev.ty {
            return Err(bad(format!(
                "connection {label}: type mismatch ({} to {})",
                sv.ty.name(),
                ev.ty.name()
            )));
        }
        if let (Some(a), Some(b)) = (&sv.unit, &ev.unit)
            && a != b
        {
            return Err(bad(format!(
                "connection {label}: unit mismatch ({a} to {b})"
            )));
        }
        if let Some(prev) = self.fed.get(&(ei, ev.vr)) {
            return Err(bad(format!(
                "input {}.{end} is fed twice (also by the connection at {prev})",
                self.components[ei].name
            )));
        }
        self.fed.insert((ei, ev.vr), origin.to_string());
        self.links.push(Link {
            from: (si, sv.vr),
            to: (ei, ev.vr),
            ty: sv.ty,
            label,
        });
        Ok(())
    }

    /// Sets `component.variable` (a parameter or an input: its start value) to `value` at
    /// initialisation; later settings of one variable win.
    pub fn set_parameter(&mut self, name: &str, value: Value) -> Result<&mut Self> {
        let (c, v) = name.split_once('.').ok_or_else(|| {
            Error::Variable(format!("set_parameter {name:?}: write component.variable"))
        })?;
        let ci = self
            .index(c)
            .ok_or_else(|| Error::Variable(format!("set_parameter {name}: no component {c}")))?;
        let at = format!("set_parameter {name}");
        if !self.push_parameter(ci, v, v, value, None, &at)? {
            let why = self.components[ci].description().missing(c, v);
            return Err(Error::Variable(format!("{at}: {why}")));
        }
        Ok(self)
    }

    /// A value for the variable `var` of component `ci` (false: it has none of that name),
    /// checked for causality, type and `unit`; `shown` is the name the caller gave it (an
    /// .ssv's), `at` where it comes from.
    pub(crate) fn push_parameter(
        &mut self,
        ci: usize,
        var: &str,
        shown: &str,
        value: Value,
        unit: Option<&str>,
        at: &str,
    ) -> Result<bool> {
        let c = &self.components[ci];
        let Some(v) = c.description().variable(var).cloned() else {
            return Ok(false);
        };
        let bad = |m: String| Error::System(format!("{at}: {m}"));
        if !matches!(v.causality, Causality::Parameter | Causality::Input) {
            return Err(bad(format!(
                "parameter {shown} targets {}.{}, which has causality {}",
                c.name, v.name, v.causality
            )));
        }
        let Some(value) = value.to_type(v.ty) else {
            return Err(bad(format!(
                "parameter {shown}: type mismatch with {}.{} ({})",
                c.name,
                v.name,
                v.ty.name()
            )));
        };
        if let (Some(a), Some(b)) = (unit, &v.unit)
            && a != b
        {
            return Err(bad(format!(
                "parameter {shown}: unit mismatch with {}.{} ({a} vs {b})",
                c.name, v.name
            )));
        }
        self.components[ci].parameters.push(Parameter {
            variable: v,
            value,
            origin: at.to_string(),
        });
        Ok(true)
    }

    /// The start time (default 0); it must be finite.
    pub fn start_time(&mut self, t: f64) -> &mut Self {
        self.experiment.start_time = t;
        self
    }

    /// The stop time a run takes by default.
    pub fn stop_time(&mut self, t: f64) -> &mut Self {
        self.experiment.stop_time = Some(t);
        self
    }

    /// The communication step a run takes by default.
    pub fn step_size(&mut self, h: f64) -> &mut Self {
        self.experiment.step_size = Some(h);
        self
    }

    /// The algorithm a run takes by default.
    pub fn algorithm(&mut self, a: AlgorithmKind) -> &mut Self {
        self.experiment.algorithm = Some(a.name().to_string());
        self
    }

    pub(crate) fn experiment(&mut self, e: Experiment) -> &mut Self {
        self.experiment = e;
        self
    }

    /// The system: the links ordered along the feedthrough graph (an algebraic loop is refused
    /// with its path), the experiment checked.
    pub fn build(&mut self) -> Result<System> {
        let e = &self.experiment;
        if !e.start_time.is_finite() {
            return Err(Error::System(format!(
                "system {}: the start time must be finite, got {}",
                self.name, e.start_time
            )));
        }
        if let Some(t) = e.stop_time
            && !(t.is_finite() && t >= e.start_time)
        {
            return Err(Error::System(format!(
                "system {}: the stop time must be finite and not before the start, got {t}",
                self.name
            )));
        }
        if let Some(h) = e.step_size
            && !(h.is_finite() && h > 0.0)
        {
            return Err(Error::System(format!(
                "system {}: the step size must be finite and > 0, got {h}",
                self.name
            )));
        }
        if let Some(a) = &e.algorithm {
            AlgorithmKind::parse(a)?;
        }
        let links = feedthrough_order(&self.components, std::mem::take(&mut self.links))?;
        self.fed.clear();
        Ok(System {
            name: std::mem::take(&mut self.name),
            source: self.source.take(),
            experiment: std::mem::take(&mut self.experiment),
            components: std::mem::take(&mut self.components),
            links,
            id: next_system_id(),
        })
    }
}

/// Orders the links so that every input is set only after every input its source output
/// depends on (direct feedthrough, ModelStructure/Outputs): a topological sort of the
/// variable graph. A cycle is an algebraic loop, reported with its path.
fn feedthrough_order(components: &[Component], links: Vec<Link>) -> Result<Vec<Link>> {
    // Link j must come after link i if link i's target input feeds (through feedthrough) the
    // output that is link j's source.
    let n = links.len();
    let name_of = |c: usize, vr: u32, ty: VarType, want: Causality| {
        components[c]
            .description()
            .variables
            .iter()
            .find(|v| v.vr == vr && v.ty == ty && v.causality == want)
            .map(|v| v.name.clone())
            .unwrap_or_default()
    };
    let mut after: Vec<Vec<usize>> = vec![Vec::new(); n];
    for (j, lj) in links.iter().enumerate() {
        let (c, out_vr) = lj.from;
        let out = name_of(c, out_vr, lj.ty, Causality::Output);
        for (i, li) in links.iter().enumerate() {
            if li.to.0 == c {
                let input = name_of(c, li.to.1, li.ty, Causality::Input);
                if components[c].description().depends_on(&out, &input) {
                    after[j].push(i);
                }
            }
        }
    }
    // Depth-first topological sort with cycle detection (iterative: no recursion depth that
    // grows with the number of links).
    let mut state = vec![0u8; n];
    let mut order = Vec::with_capacity(n);
    for root in 0..n {
        if state[root] != 0 {
            continue;
        }
        // (link, next successor to visit)
        let mut stack: Vec<(usize, usize)> = vec![(root, 0)];
        state[root] = 1;
        while let Some(&mut (j, ref mut k)) = stack.last_mut() {
            if let Some(&i) = after[j].get(*k) {
                *k += 1;
                match state[i] {
                    0 => {
                        state[i] = 1;
                        stack.push((i, 0));
                    }
                    1 => {
                        let start = stack.iter().position(|&(s, _)| s == i).unwrap_or(0);
                        let path: Vec<&str> = stack[start..]
                            .iter()
                            .map(|&(s, _)| links[s].label.as_str())
                            .collect();
                        return Err(Error::System(format!(
                            "algebraic loop through direct feedthrough: {} -> (back to {})",
                            path.join(" -> "),
                            links[i].label
                        )));
                    }
                    _ => {}
                }
            } else {
                state[j] = 2;
                order.push(j);
                stack.pop();
            }
        }
    }
    Ok(order.into_iter().map(|j| links[j].clone()).collect())
}
