//! What the engine needs from an FMU's modelDescription.xml: identity, kind (FMI 2.0 or 3.0
//! Co-Simulation), variables with their types and units, and the output dependencies of
//! ModelStructure (the feedthrough graph). Read by the project's one reader
//! (`model_description::parse_any`), kept here in the form the engine looks things up in (by
//! name, dependencies by name); the fmi crate's schema types do not carry units. An FMI 3.0
//! variable is seen with the FMI 2.0 type it exchanges as (Float64 as Real, Int32 as Integer)
//! and its own value reference (unique per FMU in 3.0).

use crate::Causality;
use crate::Result;
use crate::error::{Context as _, err};
use std::collections::HashMap;

/// A variable's type as the engine exchanges it: the schema's, shared with the description
/// reader (FMI 2.0's four, then the types FMI 3.0 adds).
pub use model_description::VarType;

/// One variable.
#[derive(Clone, Debug)]
pub struct Variable {
    /// Its name.
    pub name: String,
    /// Its value reference.
    pub vr: u32,
    /// Its type (Enumeration is read as Integer).
    pub ty: VarType,
    /// Its causality (`local` when absent).
    pub causality: Causality,
    /// The unit of its type element, if any.
    pub unit: Option<String>,
}

impl Variable {
    /// A variable without a unit.
    pub fn new(name: &str, vr: u32, ty: VarType, causality: Causality) -> Self {
        Variable {
            name: name.to_string(),
            vr,
            ty,
            causality,
            unit: None,
        }
    }

    /// The same variable with `unit`.
    pub fn with_unit(mut self, unit: &str) -> Self {
        self.unit = Some(unit.to_string());
        self
    }
}

/// The FMI version of an FMU: which importer and which entry points the engine uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FmiVersion {
    /// FMI 2.0 Co-Simulation.
    Fmi2,
    /// FMI 3.0 Co-Simulation.
    Fmi3,
}

/// What identifies an FMU's binary and how it logs: the FMI-only part of its description.
#[derive(Clone, Debug)]
pub struct FmiIdentity {
    /// The FMI version.
    pub fmi_version: FmiVersion,
    /// The guid (FMI 3.0: the instantiationToken) the binary must accept.
    pub guid: String,
    /// The Co-Simulation modelIdentifier (the binary's name).
    pub model_identifier: String,
    /// The LogCategories' names.
    pub log_categories: Vec<String>,
    /// FMI 3.0: the elements of array variables, sorted by the value reference the engine gives
    /// each (empty for FMI 2.0, which has no arrays).
    pub array_elements: Vec<ArrayElement>,
}

/// One element of an FMI 3.0 array variable, as the engine addresses it: a value reference of
/// its own, after every reference the FMU declares (the FMU knows only the array's).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ArrayElement {
    /// The value reference the engine gives the element.
    pub vr: u32,
    /// The array variable's value reference.
    pub array: u32,
    /// The element's place in the array's values (row-major), from 0.
    pub index: usize,
    /// How many elements the array has.
    pub len: usize,
}

/// What the engine knows of a model: its variables with types, causalities and units, which
/// inputs each output depends on directly (the feedthrough graph), a default step. Read from an
/// FMU's modelDescription.xml, or written in code for a model in Rust
/// ([`ModelDescription::new`]).
#[derive(Clone, Debug)]
pub struct ModelDescription {
    /// The model's name (an FMU's modelName).
    pub name: String,
    /// Every variable, in the order of the file (index k is variable k + 1).
    pub variables: Vec<Variable>,
    by_name: HashMap<String, usize>,
    /// Output name -> the inputs it depends on directly (None: on every input).
    pub output_dependencies: HashMap<String, Option<Vec<String>>>,
    /// DefaultExperiment stepSize, if given.
    pub default_step: Option<f64>,
    /// DefaultExperiment startTime, if given.
    pub default_start: Option<f64>,
    /// DefaultExperiment stopTime, if given.
    pub default_stop: Option<f64>,
    /// Variables of the FMU the engine leaves out, as (name, why): FMI 3.0 types beyond FMI
    /// 2.0's and arrays. A system that uses one is refused naming it (`missing`); the FMU runs
    /// with the rest.
    pub unsupported: Vec<(String, String)>,
}

impl ModelDescription {
    /// A description written in code: the model `name` with no variables yet (`with`).
    pub fn new(name: &str) -> Self {
        ModelDescription {
            name: name.to_string(),
            variables: Vec::new(),
            by_name: HashMap::new(),
            output_dependencies: HashMap::new(),
            default_step: None,
            default_start: None,
            default_stop: None,
            unsupported: Vec::new(),
        }
    }

    /// Adds `variable`; a name or (per type) a value reference used twice is refused.
    pub fn with(mut self, variable: Variable) -> crate::Result<Self> {
        if self.by_name.contains_key(&variable.name) {
            return Err(crate::Error::Variable(format!(
                "model {}: variable {} declared twice",
                self.name, variable.name
            )));
        }
        if let Some(o) = self
            .variables
            .iter()
            .find(|o| o.vr == variable.vr && o.ty == variable.ty)
        {
            return Err(crate::Error::Variable(format!(
                "model {}: {} and {} share the {} value reference {}",
                self.name,
                o.name,
                variable.name,
                variable.ty.name(),
                variable.vr
            )));
        }
        self.by_name
            .insert(variable.name.clone(), self.variables.len());
        self.variables.push(variable);
        Ok(self)
    }

    /// Declares that `output` depends directly on exactly `inputs` (none: no feedthrough). An
    /// output without a declaration depends on every input.
    pub fn with_dependencies(mut self, output: &str, inputs: &[&str]) -> crate::Result<Self> {
        let bad = |m: String| crate::Error::Variable(format!("model {}: {m}", self.name));
        match self.variable(output) {
            Some(v) if v.causality == Causality::Output => {}
            _ => return Err(bad(format!("{output} is not an output"))),
        }
        for i in inputs {
            match self.variable(i) {
                Some(v) if v.causality == Causality::Input => {}
                _ => {
                    return Err(bad(format!(
                        "{output} depends on {i}, which is not an input"
                    )));
                }
            }
        }
        self.output_dependencies.insert(
            output.to_string(),
            Some(inputs.iter().map(|s| s.to_string()).collect()),
        );
        Ok(self)
    }

    /// The default communication step.
    pub fn with_default_step(mut self, h: f64) -> Self {
        self.default_step = Some(h);
        self
    }

    /// Reads an FMU's `xml`; `origin` names it in errors (the .fmu's path).
    pub(crate) fn parse_fmu(xml: &str, origin: &str) -> crate::Result<(Self, FmiIdentity)> {
        Self::parse_chain(xml, origin)
    }

    fn parse_chain(xml: &str, origin: &str) -> Result<(Self, FmiIdentity)> {
        let md = model_description::parse_any(xml).map_err(|e| match e.kind {
            model_description::ErrorKind::WrongKind => err!(Load,
                "{origin}: an FMU of the wrong kind: {e}; the engine runs FMI 2.0 and FMI 3.0 Co-Simulation FMUs"
            ),
            model_description::ErrorKind::Invalid => {
                err!(Load, "{origin}: modelDescription.xml: {e}")
            }
        })?;
        // an array element gets a value reference of its own after every declared one; an
        // alias of an element, its element's
        let mut next = md
            .variables
            .iter()
            .map(|v| v.vr)
            .max()
            .map_or(0, |m| u64::from(m) + 1);
        let mut array_elements: Vec<ArrayElement> = Vec::new();
        let mut variables: Vec<Variable> = Vec::with_capacity(md.variables.len());
        for v in &md.variables {
            let vr = match v.array {
                None => v.vr,
                Some(e) => match array_elements
                    .iter()
                    .find(|a| a.array == v.vr && a.index == e.index)
                {
                    Some(a) => a.vr,
                    None => {
                        let vr = u32::try_from(next).map_err(|_| {
                            err!(Load, "{origin}: {}: no value reference left for the elements of the arrays", v.name)
                        })?;
                        next += 1;
                        array_elements.push(ArrayElement {
                            vr,
                            array: v.vr,
                            index: e.index,
                            len: e.len,
                        });
                        vr
                    }
                },
            };
            variables.push(Variable {
                name: v.name.clone(),
                vr,
                ty: v.ty,
                causality: v.causality,
                unit: v.unit.clone(),
            });
        }
        let by_name = variables
            .iter()
            .enumerate()
            .map(|(i, v)| (v.name.clone(), i))
            .collect();
        let name_at = |k: usize| md.at_index(k).map(|v| v.name.clone());
        let mut output_dependencies = HashMap::new();
        for u in &md.outputs {
            let var = name_at(u.index).with_kind(crate::Error::Load, || {
                format!("{origin}: Outputs/Unknown index {} out of range", u.index)
            })?;
            let deps = match &u.dependencies {
                model_description::Dependency::All => None,
                model_description::Dependency::On(list) => Some(
                    list.iter()
                        .map(|&d| {
                            name_at(d).with_kind(crate::Error::Load, || {
                                format!("{origin}: dependency {d} of {var} is not a variable index")
                            })
                        })
                        .collect::<Result<Vec<_>>>()?,
                ),
            };
            output_dependencies.insert(var, deps);
        }
        let time = |t: &Option<String>, what: &str| -> Result<Option<f64>> {
            match t.as_deref() {
                None => Ok(None),
                Some(s) => match s.trim().parse::<f64>() {
                    Ok(x) if x.is_finite() => Ok(Some(x)),
                    _ => Err(crate::Error::Load(format!(
                        "{origin}: DefaultExperiment {what} {s:?} is not a finite number"
                    ))),
                },
            }
        };
        let default_step = md.default_step_size.as_deref().and_then(|s| s.parse().ok());
        let default_start = time(&md.default_start_time, "startTime")?;
        let default_stop = time(&md.default_stop_time, "stopTime")?;
        let identity = FmiIdentity {
            fmi_version: if md.fmi_version.starts_with('3') {
                FmiVersion::Fmi3
            } else {
                FmiVersion::Fmi2
            },
            guid: md.guid,
            model_identifier: md.model_identifier,
            log_categories: md.log_categories,
            array_elements,
        };
        let description = ModelDescription {
            name: md.model_name,
            variables,
            by_name,
            output_dependencies,
            default_step,
            default_start,
            default_stop,
            unsupported: md.unsupported,
        };
        Ok((description, identity))
    }

    /// Why `component.name` is not a variable the engine can use: one it leaves out (with the
    /// reason), or none by that name.
    pub fn missing(&self, component: &str, name: &str) -> String {
        match self.unsupported.iter().find(|(n, _)| n == name) {
            Some((_, why)) => format!("{component}.{name}: {why}; the engine leaves it out"),
            None => format!("{component} has no variable {name}"),
        }
    }

    /// The variable named `name`.
    pub fn variable(&self, name: &str) -> Option<&Variable> {
        self.by_name.get(name).map(|&i| &self.variables[i])
    }

    /// The variables of causality output, in file order.
    pub fn outputs(&self) -> impl Iterator<Item = &Variable> {
        self.variables
            .iter()
            .filter(|v| v.causality == Causality::Output)
    }

    /// Whether `output` depends directly on `input` (direct feedthrough).
    pub fn depends_on(&self, output: &str, input: &str) -> bool {
        match self.output_dependencies.get(output) {
            Some(Some(list)) => list.iter().any(|d| d == input),
            Some(None) | None => self
                .variable(input)
                .is_some_and(|v| v.causality == Causality::Input),
        }
    }
}
