//! A system ready to run: components (each made from a [`Model`]: an FMU or a model in Rust),
//! every connection, parameter and start value checked against them, the links in the
//! propagation order of the feedthrough graph, and the experiment (start, stop, step,
//! algorithm). Built in code (`SystemBuilder`) or read from SSP (`System::open`), which builds
//! through the same API.

use crate::Causality;
use crate::description::{ModelDescription, VarType, Variable};
use crate::model::Model;
use crate::ssp::{SystemSpec, Value};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// A value set on a variable before initialisation.
#[derive(Clone, Debug)]
pub struct Parameter {
    /// The variable (a parameter or an input).
    pub variable: Variable,
    /// The value, of the variable's type.
    pub value: Value,
    /// Where it comes from: `file:line` of an .ssv, or what the caller named.
    pub origin: String,
}

/// One component of a system.
pub struct Component {
    /// The component's name (also the FMU instance's name).
    pub name: String,
    /// What it is made from.
    pub model: Arc<dyn Model>,
    /// Values to set before initialisation, in order (later ones win).
    pub parameters: Vec<Parameter>,
}

impl Component {
    /// Its model's description.
    pub fn description(&self) -> &ModelDescription {
        self.model.description()
    }
}

impl std::fmt::Debug for Component {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Component")
            .field("name", &self.name)
            .field("model", &self.model.source())
            .field("parameters", &self.parameters.len())
            .finish()
    }
}

/// One connection: a source output feeding a target input.
#[derive(Clone, Debug)]
pub struct Link {
    /// The source: (component index, output value reference).
    pub from: (usize, u32),
    /// The target: (component index, input value reference).
    pub to: (usize, u32),
    /// The type both ends share.
    pub ty: VarType,
    /// `a.x -> b.y`, for errors.
    pub label: String,
}

/// How a system is run unless a caller says otherwise: an SSD's DefaultExperiment and
/// stepping annotation, or what the builder was told.
#[derive(Clone, Debug, Default)]
pub struct Experiment {
    /// Start time (0 by default).
    pub start_time: f64,
    /// Stop time.
    pub stop_time: Option<f64>,
    /// Communication step.
    pub step_size: Option<f64>,
    /// Algorithm, by name (`AlgorithmKind::parse`).
    pub algorithm: Option<String>,
}

/// A system ready to run.
#[derive(Debug)]
pub struct System {
    /// Its name.
    pub name: String,
    /// The file it was read from (an .ssd, an .ssp, an .fmu), if any.
    pub source: Option<PathBuf>,
    /// How it is run by default.
    pub experiment: Experiment,
    /// Its components, in the order they were added (an SSD's order).
    pub components: Vec<Component>,
    /// Links in the order that respects direct feedthrough: every input is set only after
    /// every input its source output depends on.
    pub links: Vec<Link>,
    /// Tells this system's variable handles from another's.
    pub(crate) id: u64,
}

/// The next system's id.
static NEXT_SYSTEM: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);

pub(crate) fn next_system_id() -> u64 {
    NEXT_SYSTEM.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
}

/// `component.variable=value` read against `system`: the component's index and the parameter.
pub(crate) fn parse_setting(
    system: &System,
    item: &str,
    origin: &str,
) -> crate::Result<(usize, Parameter)> {
    let bad = |m: String| crate::Error::Variable(format!("{origin} {item}: {m}"));
    let (lhs, value) = item
        .split_once('=')
        .ok_or_else(|| bad("expected component.variable=value".into()))?;
    let (comp, var) = lhs
        .split_once('.')
        .ok_or_else(|| bad("expected component.variable=value".into()))?;
    let ci = system
        .component(comp)
        .ok_or_else(|| bad(format!("no component {comp}")))?;
    let d = system.components[ci].description();
    let v = d
        .variable(var)
        .ok_or_else(|| bad(d.missing(comp, var)))?
        .clone();
    if !matches!(v.causality, Causality::Parameter | Causality::Input) {
        return Err(bad(format!(
            "{comp}.{var} is a {}, not a parameter or an input",
            v.causality
        )));
    }
    if let Some(l) = system
        .links
        .iter()
        .find(|l| l.to == (ci, v.vr) && l.ty == v.ty)
    {
        return Err(bad(format!(
            "{comp}.{var} is fed by the connection {}: its start value would be overwritten",
            l.label
        )));
    }
    let value = Value::parse(v.ty, value)
        .ok_or_else(|| bad(format!("{value:?} is not a {:?} value", v.ty)))?;
    Ok((
        ci,
        Parameter {
            variable: v,
            value,
            origin: origin.to_string(),
        },
    ))
}

/// Most threads that load a system's FMUs at once.
pub const LOAD_THREADS: usize = 8;

impl System {
    /// Opens and resolves the system at `path` (an .ssp, an .ssd or a folder holding
    /// SystemStructure.ssd); components and parameter files must lie inside it.
    pub fn open(path: &Path) -> crate::Result<Self> {
        System::resolve(crate::ssp::open(path)?)
    }

    /// Loads every component of `spec` and checks its connectors, connections and parameter
    /// files against the FMUs (through `SystemBuilder`); orders the links along the
    /// feedthrough graph.
    pub fn resolve(spec: SystemSpec) -> crate::Result<Self> {
        crate::ssp::resolve(spec)
    }

    /// A system of one FMU and nothing else: the component `name` from the .fmu at `path`,
    /// no connections, no parameter files; its experiment the FMU's DefaultExperiment (start
    /// time, else 0; stop time and step size when it gives them).
    pub fn from_fmu(path: &Path, name: &str) -> crate::Result<Self> {
        let mut b = crate::SystemBuilder::new(name);
        b.source(path).add_fmu(name, path)?;
        let d = b.components()[0].description().clone();
        b.start_time(d.default_start.unwrap_or(0.0));
        if let Some(t) = d.default_stop {
            b.stop_time(t);
        }
        if let Some(h) = d.default_step {
            b.step_size(h);
        }
        b.build()
    }

    /// Where it comes from, for messages: the file, or `system NAME (built in code)`.
    pub fn origin(&self) -> String {
        match &self.source {
            Some(p) => p.display().to_string(),
            None => format!("system {} (built in code)", self.name),
        }
    }

    /// The component named `name`: its index.
    pub fn component(&self, name: &str) -> Option<usize> {
        self.components.iter().position(|c| c.name == name)
    }

    /// A handle of the variable `component.variable` of type `T` (`f64` Real, `i32` Integer,
    /// `bool` Boolean, `String` String), resolved once: an error names the variable, a missing
    /// component, or the type it has.
    pub fn var<T: crate::Kind>(&self, name: &str) -> crate::Result<crate::Var<T>> {
        let (ci, v) = self.variable(name)?;
        crate::Var::new(self.id, ci, v, name)
    }

    /// `component.variable`: the component's index and the variable.
    pub fn variable(&self, name: &str) -> crate::Result<(usize, &Variable)> {
        let (comp, var) = name.split_once('.').ok_or_else(|| {
            crate::Error::Variable(format!("variable {name:?}: write component.variable"))
        })?;
        let ci = self.component(comp).ok_or_else(|| {
            crate::Error::Variable(format!("variable {name}: no component {comp}"))
        })?;
        let d = self.components[ci].description();
        let v = d.variable(var).ok_or_else(|| {
            crate::Error::Variable(format!("variable {name}: {}", d.missing(comp, var)))
        })?;
        Ok((ci, v))
    }

    /// Sets a parameter or an input's start value from text, after the system's parameter
    /// files: `component.variable=value`. The variable must be a parameter or an input no
    /// connection feeds, and the value must parse as its type (`Value::parse`: a number in its
    /// type's range, Boolean as true/false/1/0, String as is, Binary in hexadecimal). `origin` names the setting in later errors (e.g. `--set`).
    pub fn set_parameter_text(&mut self, item: &str, origin: &str) -> crate::Result<()> {
        let (ci, p) = parse_setting(self, item, origin)?;
        self.components[ci].parameters.push(p);
        Ok(())
    }
}
