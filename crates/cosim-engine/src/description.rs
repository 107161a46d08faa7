//! What the engine needs from an FMU's modelDescription.xml: identity, kind, variables with
//! their types and units, and the output dependencies of ModelStructure (the feedthrough graph).
//! Read with roxmltree: the fmi crate's schema types do not carry units.

use anyhow::{Context, Result, bail};
use std::collections::HashMap;

/// The FMI 2.0 variable types, shared with the FMUs' own layer.
pub use fmi2_slave::description::VarType;

/// One ScalarVariable.
#[derive(Clone, Debug)]
pub struct Variable {
    /// Its name.
    pub name: String,
    /// Its value reference.
    pub vr: u32,
    /// Its type (Enumeration is read as Integer).
    pub ty: VarType,
    /// Its causality as written (`local` when absent).
    pub causality: String,
    /// The unit of its type element, if any.
    pub unit: Option<String>,
}

/// The parts of an FMI 2.0 Co-Simulation model description the engine uses.
#[derive(Clone, Debug)]
pub struct ModelDescription {
    /// The guid the binary must accept.
    pub guid: String,
    /// The Co-Simulation modelIdentifier (the binary's name).
    pub model_identifier: String,
    /// Every ScalarVariable, in the order of the file (index k is variable k + 1).
    pub variables: Vec<Variable>,
    by_name: HashMap<String, usize>,
    /// Output name -> the inputs it depends on directly (None: on every input).
    pub output_dependencies: HashMap<String, Option<Vec<String>>>,
    /// DefaultExperiment stepSize, if given.
    pub default_step: Option<f64>,
}

impl ModelDescription {
    /// Reads `xml`; `origin` names it in errors (the .fmu's path).
    pub fn parse(xml: &str, origin: &str) -> crate::Result<Self> {
        Self::parse_chain(xml, origin).map_err(|e| crate::Error::from_chain(crate::Error::Load, e))
    }

    fn parse_chain(xml: &str, origin: &str) -> Result<Self> {
        let doc = roxmltree::Document::parse(xml)
            .with_context(|| format!("{origin}: modelDescription.xml is not well-formed XML"))?;
        let root = doc.root_element();
        if root.tag_name().name() != "fmiModelDescription" {
            bail!("{origin}: modelDescription.xml has no fmiModelDescription root");
        }
        let version = root.attribute("fmiVersion").unwrap_or("?");
        if version != "2.0" {
            bail!(
                "{origin}: an FMU of the wrong kind: fmiVersion {version}, the engine runs FMI 2.0 Co-Simulation FMUs"
            );
        }
        let Some(cs) = root.children().find(|n| n.has_tag_name("CoSimulation")) else {
            bail!(
                "{origin}: an FMU of the wrong kind: no CoSimulation element (Model Exchange only?)"
            );
        };
        let model_identifier = cs
            .attribute("modelIdentifier")
            .with_context(|| format!("{origin}: CoSimulation has no modelIdentifier"))?
            .to_string();
        let guid = root
            .attribute("guid")
            .with_context(|| format!("{origin}: no guid"))?
            .to_string();
        let mut variables = Vec::new();
        let mv = root
            .children()
            .find(|n| n.has_tag_name("ModelVariables"))
            .with_context(|| format!("{origin}: no ModelVariables"))?;
        for sv in mv.children().filter(|n| n.has_tag_name("ScalarVariable")) {
            let name = sv.attribute("name").unwrap_or_default().to_string();
            let vr = sv
                .attribute("valueReference")
                .and_then(|v| v.parse().ok())
                .with_context(|| {
                    format!("{origin}: variable {name} has no valid valueReference")
                })?;
            let t = sv
                .children()
                .find(|n| n.is_element())
                .with_context(|| format!("{origin}: variable {name} has no type"))?;
            let ty = match t.tag_name().name() {
                "Real" => VarType::Real,
                "Integer" | "Enumeration" => VarType::Integer,
                "Boolean" => VarType::Boolean,
                "String" => VarType::String,
                other => bail!("{origin}: variable {name} has unknown type {other}"),
            };
            variables.push(Variable {
                name,
                vr,
                ty,
                causality: sv.attribute("causality").unwrap_or("local").to_string(),
                unit: t.attribute("unit").map(str::to_string),
            });
        }
        let by_name = variables
            .iter()
            .enumerate()
            .map(|(i, v)| (v.name.clone(), i))
            .collect();
        let mut output_dependencies = HashMap::new();
        if let Some(outs) = root.descendants().find(|n| n.has_tag_name("Outputs")) {
            for u in outs.children().filter(|n| n.has_tag_name("Unknown")) {
                let idx: usize = u
                    .attribute("index")
                    .and_then(|i| i.parse().ok())
                    .with_context(|| format!("{origin}: Outputs/Unknown without index"))?;
                let var = variables.get(idx.wrapping_sub(1)).with_context(|| {
                    format!("{origin}: Outputs/Unknown index {idx} out of range")
                })?;
                let deps = match u.attribute("dependencies") {
                    None => None,
                    Some(list) => Some(
                        list.split_whitespace()
                            .map(|d| {
                                d.parse::<usize>()
                                    .ok()
                                    .and_then(|k| variables.get(k.wrapping_sub(1)))
                                    .map(|v| v.name.clone())
                                    .with_context(|| format!("{origin}: dependency {d} of {} is not a variable index", var.name))
                            })
                            .collect::<Result<Vec<_>>>()?,
                    ),
                };
                output_dependencies.insert(var.name.clone(), deps);
            }
        }
        let default_step = root
            .children()
            .find(|n| n.has_tag_name("DefaultExperiment"))
            .and_then(|d| d.attribute("stepSize"))
            .and_then(|s| s.parse().ok());
        Ok(ModelDescription {
            guid,
            model_identifier,
            variables,
            by_name,
            output_dependencies,
            default_step,
        })
    }

    /// The variable named `name`.
    pub fn variable(&self, name: &str) -> Option<&Variable> {
        self.by_name.get(name).map(|&i| &self.variables[i])
    }

    /// The variables of causality output, in file order.
    pub fn outputs(&self) -> impl Iterator<Item = &Variable> {
        self.variables.iter().filter(|v| v.causality == "output")
    }

    /// Whether `output` depends directly on `input` (direct feedthrough).
    pub fn depends_on(&self, output: &str, input: &str) -> bool {
        match self.output_dependencies.get(output) {
            Some(Some(list)) => list.iter().any(|d| d == input),
            Some(None) | None => self.variable(input).is_some_and(|v| v.causality == "input"),
        }
    }
}
