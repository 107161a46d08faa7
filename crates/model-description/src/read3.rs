//! Reading an FMI 3.0 Co-Simulation description (FMI 3.0.2 section 2.4) into the same
//! [`ModelDescription`] as FMI 2.0, for an importer that runs both: the scalar variables of the
//! four types FMI 2.0 has (Float64 as "Real", Int32 and Enumeration as "Integer", Boolean,
//! String), value references as written (unique per FMU in 3.0), and ModelStructure's
//! `Output` / `InitialUnknown` elements, whose value references become the 1-based variable
//! indices FMI 2.0 uses. A variable of another type (Float32, the other integer widths, Binary,
//! Clock) or with a `Dimension` (an array) is left out and listed in
//! [`ModelDescription::unsupported`] with the reason, and so are the ModelStructure entries
//! naming it: the importer has no way to exchange it, and refuses it by name only when a
//! system uses it, while the FMU runs with the rest. An `<Alias>` is read as one more variable
//! of its variable's value reference, type and causality, after every variable of the file.

use crate::{Dependency, Error, ModelDescription, Unknown, Variable, wrong_kind};
use std::collections::HashMap;

/// FMI 3.0 section 2.4.7.5, the default `initial` (the table of FMI 2.0, and none for the
/// independent variable).
fn default_initial(causality: &str, variability: &str) -> &'static str {
    match (causality, variability) {
        ("independent", _) => "none",
        ("parameter", _) | ("input", _) | ("structuralParameter", _) => "exact",
        ("calculatedParameter", _) => "calculated",
        (_, "constant") => "exact",
        ("output", _) | ("local", _) => "calculated",
        _ => "none",
    }
}

/// Reads an FMI 3.0 description; another version or no CoSimulation element is an error of
/// kind [`ErrorKind::WrongKind`](crate::ErrorKind::WrongKind).
pub fn parse(text: &str) -> Result<ModelDescription, Error> {
    let doc = roxmltree::Document::parse(text).map_err(|e| format!("not well-formed XML: {e}"))?;
    let root = doc.root_element();
    if root.tag_name().name() != "fmiModelDescription" {
        return Err("the root element is not fmiModelDescription".into());
    }
    let fmi_version = root.attribute("fmiVersion").unwrap_or("?");
    if !fmi_version.starts_with("3.") {
        return Err(wrong_kind(format!("fmiVersion {fmi_version}, not 3.0")));
    }
    let child = |name: &str| root.children().find(|n| n.has_tag_name(name));
    let common = crate::common(
        root,
        "instantiationToken",
        ["canGetAndSetFMUState", "canSerializeFMUState"],
    )?;
    let model_vars = child("ModelVariables").ok_or("no ModelVariables")?;
    let mut variables = Vec::new();
    let mut nodes = Vec::new();
    let mut unsupported = Vec::new();
    let mut left_out: std::collections::HashSet<u32> = std::collections::HashSet::new();
    for n in model_vars.children().filter(|n| n.is_element()) {
        match variable(root, n)? {
            Read::Scalar(v) => {
                variables.push(*v);
                nodes.push(n);
            }
            Read::Unsupported { name, vr, why } => {
                left_out.insert(vr);
                unsupported.push((name, why));
            }
        }
    }
    let mut index_of: HashMap<u32, usize> = HashMap::new();
    for (k, v) in variables.iter().enumerate() {
        if index_of.insert(v.vr, k + 1).is_some() {
            return Err(format!(
                "value reference {} is used twice (FMI 3.0 section 2.4.7: unique per FMU)",
                v.vr
            )
            .into());
        }
    }
    let structure = child("ModelStructure").ok_or("no ModelStructure")?;
    let names_left_out = |vr: &str| vr.parse::<u32>().is_ok_and(|vr| left_out.contains(&vr));
    let unknowns = |element: &str| -> Result<Vec<Unknown>, Error> {
        structure
            .children()
            .filter(|n| n.has_tag_name(element))
            .filter(|u| !u.attribute("valueReference").is_some_and(names_left_out))
            .map(|u| {
                let index_at = |vr: &str, what: &str| -> Result<usize, Error> {
                    vr.parse::<u32>()
                        .ok()
                        .and_then(|vr| index_of.get(&vr).copied())
                        .ok_or_else(|| {
                            format!("{element}: {what} {vr:?} is no variable's value reference")
                                .into()
                        })
                };
                let vr = u
                    .attribute("valueReference")
                    .ok_or(format!("{element} without valueReference"))?;
                let index = index_at(vr, "valueReference")?;
                let dependencies = match u.attribute("dependencies") {
                    None => Dependency::All,
                    Some(list) => Dependency::On(
                        list.split_whitespace()
                            .filter(|d| !names_left_out(d))
                            .map(|d| index_at(d, "dependency"))
                            .collect::<Result<_, _>>()?,
                    ),
                };
                Ok(Unknown {
                    index,
                    dependencies,
                })
            })
            .collect()
    };
    let outputs = unknowns("Output")?;
    let initial_unknowns = unknowns("InitialUnknown")?;
    let derivatives = unknowns("ContinuousStateDerivative")?;
    // `derivative` names the state by value reference in FMI 3.0: read as its index.
    for (v, node) in variables.iter_mut().zip(nodes.iter()) {
        if let Some(d) = node.attribute("derivative") {
            let index = d
                .parse::<u32>()
                .ok()
                .and_then(|vr| index_of.get(&vr).copied());
            v.derivative = Some(index.ok_or_else(|| {
                format!(
                    "{}: derivative {d:?} is no variable's value reference",
                    v.name
                )
            })?);
        }
    }
    // FMI 3.0 section 2.4.7.6: an <Alias> is another name of its variable (same value
    // reference, type and causality). Aliases go after every variable, so that the indices of
    // the ModelStructure stay those of the file's variables, and an alias of an output gets
    // the output's entry again under its own index.
    let mut outputs = outputs;
    for (k, node) in nodes.iter().enumerate() {
        for a in node.children().filter(|n| n.has_tag_name("Alias")) {
            let name = a
                .attribute("name")
                .ok_or(format!("{}: an Alias without name", variables[k].name))?;
            let mut alias = variables[k].clone();
            alias.name = name.to_string();
            alias.description = a.attribute("description").unwrap_or("").to_string();
            alias.derivative = None;
            variables.push(alias);
            let index = variables.len();
            if let Some(u) = outputs.iter().find(|u| u.index == k + 1).cloned() {
                outputs.push(Unknown {
                    index,
                    dependencies: u.dependencies,
                });
            }
        }
    }
    let mut md = common.with(fmi_version, variables, outputs, initial_unknowns);
    md.derivatives = derivatives;
    md.unsupported = unsupported;
    Ok(md)
}

/// One ModelVariables element: a scalar the reader keeps, or one it leaves out and why.
enum Read {
    Scalar(Box<Variable>),
    Unsupported { name: String, vr: u32, why: String },
}

fn variable(root: roxmltree::Node, node: roxmltree::Node) -> Result<Read, Error> {
    let element = node.tag_name().name().to_string();
    let name = node
        .attribute("name")
        .ok_or(format!("a {element} variable without name"))?
        .to_string();
    let vr: u32 = node
        .attribute("valueReference")
        .ok_or(format!("{name}: no valueReference"))?
        .parse()
        .map_err(|_| format!("{name}: valueReference is not an unsigned integer"))?;
    let ty = match element.as_str() {
        "Float64" => "Real",
        "Int32" | "Enumeration" => "Integer",
        "Boolean" => "Boolean",
        "String" => "String",
        other => {
            let why = format!(
                "type {other} is not supported (Float64, Int32, Enumeration, Boolean and String are)"
            );
            return Ok(Read::Unsupported { name, vr, why });
        }
    };
    if node.children().any(|n| n.has_tag_name("Dimension")) {
        let why = "an array (Dimension); only scalar variables are supported".to_string();
        return Ok(Read::Unsupported { name, vr, why });
    }
    let causality = node.attribute("causality").unwrap_or("local").to_string();
    let variability = node
        .attribute("variability")
        .unwrap_or(if ty == "Real" {
            "continuous"
        } else {
            "discrete"
        })
        .to_string();
    let initial = node
        .attribute("initial")
        .unwrap_or(default_initial(&causality, &variability))
        .to_string();
    let start = match node.attribute("start") {
        Some(s) => Some(s.to_string()),
        None => node
            .children()
            .find(|n| n.has_tag_name("Start"))
            .and_then(|n| n.attribute("value"))
            .map(str::to_string),
    };
    let mut min = node.attribute("min").map(str::to_string);
    let mut max = node.attribute("max").map(str::to_string);
    let mut unit = node.attribute("unit").map(str::to_string);
    let mut items = Vec::new();
    if let Some(declared) = node.attribute("declaredType") {
        let types = root
            .children()
            .filter(|n| n.has_tag_name("TypeDefinitions"))
            .flat_map(|t| t.children().filter(|n| n.is_element()))
            .find(|t| t.attribute("name") == Some(declared));
        if element == "Enumeration" {
            let t = types.ok_or(format!("{name}: no type definition {declared}"))?;
            items = t
                .children()
                .filter(|n| n.has_tag_name("Item"))
                .filter_map(|i| i.attribute("value").and_then(|v| v.parse::<i64>().ok()))
                .collect();
            let (Some(lo), Some(hi)) = (items.iter().min(), items.iter().max()) else {
                return Err(format!("{name}: type {declared} has no items").into());
            };
            min = min.or(Some(lo.to_string()));
            max = max.or(Some(hi.to_string()));
        } else if let Some(t) = types {
            unit = unit.or_else(|| t.attribute("unit").map(str::to_string));
        }
    }
    Ok(Read::Scalar(Box::new(Variable {
        description: node.attribute("description").unwrap_or("").to_string(),
        name,
        vr,
        ty,
        element,
        causality,
        variability,
        initial,
        start,
        min,
        max,
        unit,
        items,
        derivative: None,
    })))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ErrorKind;

    /// The FMI 3.0 description the project writes from an FMI 2.0 one reads back as the FMI 2.0
    /// one does, but for the value references (moved by the type's offset), the variable `time`
    /// (added first), the version and the element names.
    #[test]
    fn a_written_description_reads_back_as_its_fmi2_source() {
        let fmi2 = r#"<fmiModelDescription fmiVersion="2.0" modelName="M" guid="{1}">
          <ModelExchange modelIdentifier="M"/>
          <CoSimulation modelIdentifier="M" canGetAndSetFMUstate="true" canSerializeFMUstate="true"/>
          <LogCategories><Category name="logStatusError"/></LogCategories>
          <DefaultExperiment stepSize="0.002"/>
          <ModelVariables>
            <ScalarVariable name="k" valueReference="0" causality="parameter" variability="fixed"><Integer start="3" min="1" max="6"/></ScalarVariable>
            <ScalarVariable name="u" valueReference="0" causality="input"><Real start="0" unit="N.m"/></ScalarVariable>
            <ScalarVariable name="y" valueReference="1" causality="output"><Real unit="m"/></ScalarVariable>
            <ScalarVariable name="w" valueReference="0" causality="output" variability="discrete"><Boolean/></ScalarVariable>
            <ScalarVariable name="s" valueReference="0" causality="parameter" variability="fixed"><String start="a b"/></ScalarVariable>
            <ScalarVariable name="der(y)" valueReference="2"><Real derivative="3"/></ScalarVariable>
          </ModelVariables>
          <ModelStructure>
            <Outputs><Unknown index="3" dependencies="2"/><Unknown index="4" dependencies=""/></Outputs>
            <Derivatives><Unknown index="6" dependencies="2 3"/></Derivatives>
            <InitialUnknowns><Unknown index="3"/><Unknown index="6"/></InitialUnknowns>
          </ModelStructure>
        </fmiModelDescription>"#;
        let two = crate::parse(fmi2).unwrap();
        let three = parse(&crate::fmi3::from_fmi2(fmi2).unwrap()).unwrap();
        assert_eq!(three.fmi_version, "3.0");
        assert_eq!(
            (three.guid.as_str(), three.model_identifier.as_str()),
            ("{1}", "M")
        );
        assert!(three.can_get_and_set_fmu_state && three.can_serialize_fmu_state);
        assert_eq!(three.log_categories, two.log_categories);
        assert_eq!(three.default_step_size.as_deref(), Some("0.002"));
        let time = three.variable("time").unwrap();
        assert_eq!(
            (time.vr, time.ty, time.causality.as_str()),
            (crate::fmi3::TIME_VALUE_REFERENCE, "Real", "independent")
        );
        for v in &two.variables {
            let w = three.variable(&v.name).unwrap();
            assert_eq!(
                Some(w.vr),
                crate::fmi3::value_reference(v.ty, v.vr),
                "{}",
                v.name
            );
            assert_eq!(
                (
                    w.ty,
                    &w.causality,
                    &w.variability,
                    &w.initial,
                    &w.start,
                    &w.min,
                    &w.max,
                    &w.unit
                ),
                (
                    v.ty,
                    &v.causality,
                    &v.variability,
                    &v.initial,
                    &v.start,
                    &v.min,
                    &v.max,
                    &v.unit
                ),
                "{}",
                v.name
            );
        }
        let names = |md: &ModelDescription, us: &[Unknown]| -> Vec<(String, Option<Vec<String>>)> {
            us.iter()
                .map(|u| {
                    let deps = match &u.dependencies {
                        Dependency::All => None,
                        Dependency::On(l) => Some(
                            l.iter()
                                .map(|&d| md.at_index(d).unwrap().name.clone())
                                .collect(),
                        ),
                    };
                    (md.at_index(u.index).unwrap().name.clone(), deps)
                })
                .collect()
        };
        assert_eq!(names(&three, &three.outputs), names(&two, &two.outputs));
        assert_eq!(
            names(&three, &three.initial_unknowns),
            names(&two, &two.initial_unknowns)
        );
        assert_eq!(
            names(&three, &three.derivatives),
            names(&two, &two.derivatives)
        );
        let state_of = |md: &ModelDescription, name: &str| {
            let d = md.variable(name).unwrap().derivative.unwrap();
            md.at_index(d).unwrap().name.clone()
        };
        assert_eq!(state_of(&two, "der(y)"), "y");
        assert_eq!(state_of(&three, "der(y)"), "y");
    }

    #[test]
    fn an_alias_is_another_name_of_its_variable_after_every_variable() {
        let md = parse(
            r#"<fmiModelDescription fmiVersion="3.0" modelName="M" instantiationToken="t"><CoSimulation modelIdentifier="M"/><ModelVariables><Float64 name="h" valueReference="1" causality="output" unit="m"><Alias name="h_ft" description="in feet"/></Float64><Float64 name="v" valueReference="2" causality="input"/></ModelVariables><ModelStructure><Output valueReference="1" dependencies="2"/></ModelStructure></fmiModelDescription>"#,
        )
        .unwrap();
        let names: Vec<&str> = md.variables.iter().map(|v| v.name.as_str()).collect();
        assert_eq!(names, ["h", "v", "h_ft"]);
        let (h, alias) = (&md.variables[0], &md.variables[2]);
        assert_eq!(
            (alias.vr, alias.ty, alias.causality.as_str()),
            (h.vr, h.ty, "output")
        );
        assert_eq!(
            (alias.unit.as_deref(), alias.description.as_str()),
            (Some("m"), "in feet")
        );
        // the output's entry again, under the alias's index, with the same dependencies
        assert_eq!(
            md.outputs,
            vec![
                Unknown {
                    index: 1,
                    dependencies: Dependency::On(vec![2])
                },
                Unknown {
                    index: 3,
                    dependencies: Dependency::On(vec![2])
                }
            ]
        );
    }

    #[test]
    fn what_an_fmi2_importer_cannot_exchange_is_left_out_by_name_and_the_rest_is_read() {
        let doc = |vars: &str| {
            format!(
                r#"<fmiModelDescription fmiVersion="3.0" modelName="M" instantiationToken="t"><CoSimulation modelIdentifier="M"/><ModelVariables>{vars}</ModelVariables><ModelStructure/></fmiModelDescription>"#
            )
        };
        let md = parse(&doc(
            r#"<Float32 name="f" valueReference="1"/><Float64 name="a" valueReference="2"><Dimension start="3"/></Float64><Float64 name="x" valueReference="3" causality="output"/>"#,
        )
        .replace(
            "<ModelStructure/>",
            r#"<ModelStructure><Output valueReference="1"/><Output valueReference="3" dependencies="1 2"/></ModelStructure>"#,
        ))
        .unwrap();
        assert_eq!(md.variables.len(), 1);
        assert_eq!(md.variables[0].name, "x");
        assert_eq!(md.unsupported.len(), 2);
        assert_eq!(md.unsupported[0].0, "f");
        assert!(
            md.unsupported[0]
                .1
                .contains("type Float32 is not supported"),
            "{:?}",
            md.unsupported
        );
        assert_eq!(md.unsupported[1].0, "a");
        assert!(
            md.unsupported[1].1.contains("an array"),
            "{:?}",
            md.unsupported
        );
        // the structure keeps x, at its new index, and drops what names the left-out ones
        assert_eq!(
            md.outputs,
            vec![Unknown {
                index: 1,
                dependencies: Dependency::On(vec![])
            }]
        );
        let e = parse(&doc(
            r#"<Float64 name="a" valueReference="1"/><Int32 name="b" valueReference="1"/>"#,
        ))
        .unwrap_err();
        assert!(e.message.contains("value reference 1 is used twice"), "{e}");
        let e = parse(&doc("").replace(
            "<ModelStructure/>",
            r#"<ModelStructure><Output valueReference="7"/></ModelStructure>"#,
        ))
        .unwrap_err();
        assert!(e.message.contains("Output: valueReference \"7\""), "{e}");
        let e =
            parse(r#"<fmiModelDescription fmiVersion="2.0" modelName="M" guid="g"/>"#).unwrap_err();
        assert_eq!(e.kind, ErrorKind::WrongKind);
        let e = parse(&doc("").replace(
            r#"<CoSimulation modelIdentifier="M"/>"#,
            r#"<ModelExchange modelIdentifier="M"/>"#,
        ))
        .unwrap_err();
        assert_eq!(e.kind, ErrorKind::WrongKind);
    }
}
