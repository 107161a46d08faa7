//! Reading an FMI 3.0 Co-Simulation description (FMI 3.0.2 section 2.4) into the same
//! [`ModelDescription`] as FMI 2.0, for an importer that runs both: variables of every FMI 3.0
//! type but Clock (Float64 as "Real", Int32 as "Integer", an Enumeration as "Int64", the others
//! under their own names), value references as written (unique per FMU in 3.0), and
//! ModelStructure's `Output` / `InitialUnknown` elements, whose value references become the
//! 1-based variable indices FMI 2.0 uses.
//!
//! An array variable (with `Dimension`s) whose every size is known from the description (a
//! `start`, or the start value of the structural parameter or constant its `valueReference`
//! names) is read as one variable per element, `a[1]`, `a[2]`, ... (`a[1,1]`, `a[1,2]`, ... in
//! row-major order), each marked with its place ([`crate::ArrayElement`]); a ModelStructure
//! entry naming the array names every element. A Clock, a String or Binary array, and an array
//! of a size the description does not fix are left out and listed in
//! [`ModelDescription::unsupported`] with the reason, and so are the ModelStructure entries
//! naming them: an importer refuses them by name only when a system uses them, while the FMU
//! runs with the rest. An `<Alias>` is read as one more variable of its variable's value
//! reference, type and causality, after every variable of the file.

use crate::{
    Causality, Dependency, Error, Initial, ModelDescription, Unknown, VarType, Variability,
    Variable, word, wrong_kind,
};
use std::collections::HashMap;

/// FMI 3.0 section 2.4.7.5, the default `initial` (the table of FMI 2.0, and none for the
/// independent variable).
fn default_initial(causality: Causality, variability: Variability) -> Initial {
    use Causality as C;
    match (causality, variability) {
        (C::Independent, _) => Initial::None,
        (C::Parameter | C::Input | C::StructuralParameter, _) => Initial::Exact,
        (C::CalculatedParameter, _) => Initial::Calculated,
        (_, Variability::Constant) => Initial::Exact,
        (C::Output | C::Local, _) => Initial::Calculated,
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
    let elements: Vec<roxmltree::Node> = model_vars.children().filter(|n| n.is_element()).collect();
    let mut variables = Vec::new();
    // each kept ModelVariables element and the 0-based indices of the variables it became
    let mut nodes: Vec<(roxmltree::Node, std::ops::Range<usize>)> = Vec::new();
    let mut unsupported = Vec::new();
    let mut left_out: std::collections::HashSet<u32> = std::collections::HashSet::new();
    for &n in &elements {
        match variable(root, n, &elements)? {
            Read::Kept(vs) => {
                let from = variables.len();
                variables.extend(vs);
                nodes.push((n, from..variables.len()));
            }
            Read::Unsupported { name, vr, why } => {
                left_out.insert(vr);
                unsupported.push((name, why));
            }
        }
    }
    // value reference -> the 1-based indices of its variable (an array: of every element)
    let mut index_of: HashMap<u32, Vec<usize>> = HashMap::new();
    for (_, range) in &nodes {
        let vr = variables[range.start].vr;
        if index_of
            .insert(vr, range.clone().map(|k| k + 1).collect())
            .is_some()
        {
            return Err(format!(
                "value reference {vr} is used twice (FMI 3.0 section 2.4.7: unique per FMU)"
            )
            .into());
        }
    }
    let structure = child("ModelStructure").ok_or("no ModelStructure")?;
    let unknowns = |element: &str| unknowns(structure, element, &index_of, &left_out);
    let outputs = unknowns("Output")?;
    let initial_unknowns = unknowns("InitialUnknown")?;
    let derivatives = unknowns("ContinuousStateDerivative")?;
    link_derivatives(&nodes, &index_of, &mut variables)?;
    let mut outputs = outputs;
    add_aliases(&nodes, &mut variables, &mut outputs)?;
    let mut md = common.with(fmi_version, variables, outputs, initial_unknowns);
    md.derivatives = derivatives;
    md.unsupported = unsupported;
    Ok(md)
}

/// The ModelStructure entries `element` (Output, InitialUnknown, ContinuousStateDerivative)
/// as indices: a value reference of an array stands for each of its elements; entries and
/// dependencies naming a variable the reader left out are dropped.
fn unknowns(
    structure: roxmltree::Node,
    element: &str,
    index_of: &HashMap<u32, Vec<usize>>,
    left_out: &std::collections::HashSet<u32>,
) -> Result<Vec<Unknown>, Error> {
    let names_left_out = |vr: &str| vr.parse::<u32>().is_ok_and(|vr| left_out.contains(&vr));
    let indices_of = |vr: &str, what: &str| -> Result<&Vec<usize>, Error> {
        vr.parse::<u32>()
            .ok()
            .and_then(|vr| index_of.get(&vr))
            .ok_or_else(|| {
                format!("{element}: {what} {vr:?} is no variable's value reference").into()
            })
    };
    let mut out = Vec::new();
    for u in structure
        .children()
        .filter(|n| n.has_tag_name(element))
        .filter(|u| !u.attribute("valueReference").is_some_and(names_left_out))
    {
        let vr = u
            .attribute("valueReference")
            .ok_or(format!("{element} without valueReference"))?;
        let dependencies = match u.attribute("dependencies") {
            None => Dependency::All,
            Some(list) => {
                let mut on = Vec::new();
                for d in list.split_whitespace().filter(|d| !names_left_out(d)) {
                    on.extend(indices_of(d, "dependency")?);
                }
                Dependency::On(on)
            }
        };
        for &index in indices_of(vr, "valueReference")? {
            out.push(Unknown {
                index,
                dependencies: dependencies.clone(),
            });
        }
    }
    Ok(out)
}

/// `derivative` names the state by value reference in FMI 3.0: read as its index (an array's
/// element k is the derivative of its state's element k).
fn link_derivatives(
    nodes: &[(roxmltree::Node, std::ops::Range<usize>)],
    index_of: &HashMap<u32, Vec<usize>>,
    variables: &mut [Variable],
) -> Result<(), Error> {
    for (node, range) in nodes {
        if let Some(d) = node.attribute("derivative") {
            let states = d.parse::<u32>().ok().and_then(|vr| index_of.get(&vr));
            for (j, k) in range.clone().enumerate() {
                let index = states.and_then(|s| (s.len() == range.len()).then(|| s[j]));
                variables[k].derivative = Some(index.ok_or_else(|| {
                    format!(
                        "{}: derivative {d:?} is no variable's value reference of its size",
                        variables[k].name
                    )
                })?);
            }
        }
    }
    Ok(())
}

/// FMI 3.0 section 2.4.7.6: an <Alias> is another name of its variable (same value reference,
/// type and causality). Aliases go after every variable, so that the indices of the
/// ModelStructure stay those of the file's variables, and an alias of an output gets the
/// output's entry again under its own index. An alias of an array names its elements as the
/// array's are named.
fn add_aliases(
    nodes: &[(roxmltree::Node, std::ops::Range<usize>)],
    variables: &mut Vec<Variable>,
    outputs: &mut Vec<Unknown>,
) -> Result<(), Error> {
    for (node, range) in nodes {
        for a in node.children().filter(|n| n.has_tag_name("Alias")) {
            let name = a.attribute("name").ok_or(format!(
                "{}: an Alias without name",
                variables[range.start].name
            ))?;
            for k in range.clone() {
                let mut alias = variables[k].clone();
                let own = &variables[range.start].name;
                alias.name = match alias.array {
                    None => name.to_string(),
                    Some(_) => format!("{name}{}", &alias.name[own.find('[').unwrap_or(0)..]),
                };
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
    }
    Ok(())
}

/// One ModelVariables element: the variables the reader keeps (one, or an array's elements),
/// or why it leaves it out.
enum Read {
    Kept(Vec<Variable>),
    Unsupported { name: String, vr: u32, why: String },
}

/// The most elements an array variable is read as: more is refused as a limit, not read.
pub const MAX_ARRAY_ELEMENTS: usize = 1 << 16;

/// The sizes of an array's `Dimension`s (None: a scalar), or why they are not fixed.
fn dimensions(
    name: &str,
    node: roxmltree::Node,
    elements: &[roxmltree::Node],
) -> Result<Option<Vec<usize>>, String> {
    let dims: Vec<roxmltree::Node> = node
        .children()
        .filter(|n| n.has_tag_name("Dimension"))
        .collect();
    if dims.is_empty() {
        return Ok(None);
    }
    let mut sizes = Vec::new();
    for d in dims {
        let size = match (d.attribute("start"), d.attribute("valueReference")) {
            (Some(s), _) => s.trim().to_string(),
            (None, Some(vr)) => {
                let p = elements
                    .iter()
                    .find(|e| e.attribute("valueReference") == Some(vr))
                    .ok_or(format!(
                        "a Dimension names value reference {vr}, which no variable has"
                    ))?;
                let fixed = matches!(p.attribute("causality"), Some("structuralParameter"))
                    || p.attribute("variability") == Some("constant");
                match (fixed, p.attribute("start")) {
                    (true, Some(s)) => s.trim().to_string(),
                    _ => {
                        return Err(format!(
                            "an array sized by {}, which is neither a structural parameter nor a constant with a start value",
                            p.attribute("name").unwrap_or("?")
                        ));
                    }
                }
            }
            (None, None) => return Err("a Dimension with neither start nor valueReference".into()),
        };
        sizes.push(
            size.parse::<usize>()
                .map_err(|_| format!("{name}: Dimension size {size:?} is not a count"))?,
        );
    }
    let total = sizes
        .iter()
        .try_fold(1usize, |a, &b| a.checked_mul(b))
        .filter(|&n| n <= MAX_ARRAY_ELEMENTS)
        .ok_or(format!(
            "an array of more than {MAX_ARRAY_ELEMENTS} elements"
        ))?;
    if total == 0 {
        return Err("an array of no elements".into());
    }
    Ok(Some(sizes))
}

/// The names of an array's elements in row-major order: `a[1]`, ... or `a[1,1]`, `a[1,2]`, ...
fn element_names(name: &str, sizes: &[usize]) -> Vec<String> {
    let total: usize = sizes.iter().product();
    (0..total)
        .map(|flat| {
            let mut rest = flat;
            let mut idx = vec![0; sizes.len()];
            for (k, &n) in sizes.iter().enumerate().rev() {
                idx[k] = rest % n + 1;
                rest /= n;
            }
            let idx: Vec<String> = idx.iter().map(usize::to_string).collect();
            format!("{name}[{}]", idx.join(","))
        })
        .collect()
}

fn variable(
    root: roxmltree::Node,
    node: roxmltree::Node,
    elements: &[roxmltree::Node],
) -> Result<Read, Error> {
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
    let Some(ty) = type_of(&element) else {
        let why = format!("type {element} is not supported (every FMI 3.0 type but Clock is)");
        return Ok(Read::Unsupported { name, vr, why });
    };
    let sizes = match dimensions(&name, node, elements) {
        Ok(s) => s,
        Err(why) => return Ok(Read::Unsupported { name, vr, why }),
    };
    if sizes.is_some() && matches!(ty, VarType::String | VarType::Binary) {
        let why = format!("a {element} array; arrays of numbers and Booleans are supported");
        return Ok(Read::Unsupported { name, vr, why });
    }
    let causality = word(
        node,
        "causality",
        Causality::Local,
        Causality::from_name,
        &name,
    )?;
    let continuous = if matches!(ty, VarType::Real | VarType::Float32) {
        Variability::Continuous
    } else {
        Variability::Discrete
    };
    let variability = word(
        node,
        "variability",
        continuous,
        Variability::from_name,
        &name,
    )?;
    let initial = word(
        node,
        "initial",
        default_initial(causality, variability),
        Initial::from_name,
        &name,
    )?;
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
    let items = declared_type(root, node, &element, &name, &mut min, &mut max, &mut unit)?;
    let scalar = Variable {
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
        array: None,
    };
    let Some(sizes) = sizes else {
        return Ok(Read::Kept(vec![scalar]));
    };
    Ok(Read::Kept(array_elements(&scalar, &sizes)))
}

/// The reader's name of the FMI 3.0 type element `element` (Float64 and Int32 as FMI 2.0 calls
/// them, an Enumeration read as Int64); None for Clock and any other.
fn type_of(element: &str) -> Option<VarType> {
    match element {
        // an Enumeration's accessors are fmi3GetInt64 / fmi3SetInt64
        "Enumeration" => Some(VarType::Int64),
        "Real" | "Integer" => None, // FMI 2.0's names: not FMI 3.0 elements
        other => VarType::from_any_name(other),
    }
}

/// What the variable's declaredType adds: an Enumeration's items (and its min and max when
/// the variable gives none), another type's unit when the variable gives none.
fn declared_type(
    root: roxmltree::Node,
    node: roxmltree::Node,
    element: &str,
    name: &str,
    min: &mut Option<String>,
    max: &mut Option<String>,
    unit: &mut Option<String>,
) -> Result<Vec<i64>, Error> {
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
            *min = min.take().or(Some(lo.to_string()));
            *max = max.take().or(Some(hi.to_string()));
        } else if let Some(t) = types {
            *unit = unit
                .take()
                .or_else(|| t.attribute("unit").map(str::to_string));
        }
    }
    Ok(items)
}

/// The elements of an array variable `scalar` of `sizes`, named `y[1]`, `A[2,3]`: an array's
/// start is its elements' values, space-separated, in row-major order (one value: every
/// element's).
fn array_elements(scalar: &Variable, sizes: &[usize]) -> Vec<Variable> {
    let names = element_names(&scalar.name, sizes);
    let len = names.len();
    let starts: Option<Vec<&str>> = scalar
        .start
        .as_deref()
        .map(|s| s.split_whitespace().collect());
    names
        .into_iter()
        .enumerate()
        .map(|(index, name)| Variable {
            name,
            start: match &starts {
                Some(s) if s.len() == len => Some(s[index].to_string()),
                Some(s) if s.len() == 1 => Some(s[0].to_string()),
                _ => None,
            },
            array: Some(crate::ArrayElement { index, len }),
            ..scalar.clone()
        })
        .collect()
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
            (time.vr, time.ty, time.causality.name()),
            (
                crate::fmi3::TIME_VALUE_REFERENCE,
                VarType::Real,
                "independent"
            )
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
            (alias.vr, alias.ty, alias.causality.name()),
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
    fn every_type_but_clock_is_read_and_fixed_size_arrays_as_their_elements() {
        let doc = |vars: &str| {
            format!(
                r#"<fmiModelDescription fmiVersion="3.0" modelName="M" instantiationToken="t"><CoSimulation modelIdentifier="M"/><TypeDefinitions><EnumerationType name="E"><Item name="a" value="1"/><Item name="b" value="4"/></EnumerationType></TypeDefinitions><ModelVariables>{vars}</ModelVariables><ModelStructure/></fmiModelDescription>"#
            )
        };
        let md = parse(&doc(
            r#"<Float32 name="f" valueReference="1" causality="output"/><UInt64 name="n" valueReference="2" causality="structuralParameter" variability="fixed" start="2"/><Float64 name="a" valueReference="3" causality="output"><Dimension start="3"/><Dimension valueReference="2"/></Float64><Float64 name="x" valueReference="4" causality="input" start="1 2"><Dimension valueReference="2"/></Float64><Clock name="c" valueReference="5"/><String name="s" valueReference="6"><Dimension start="2"/></String><Float64 name="z" valueReference="7"><Dimension valueReference="4"/></Float64><Enumeration name="e" declaredType="E" valueReference="8" start="4"/><Binary name="b" valueReference="9"/>"#,
        )
        .replace(
            "<ModelStructure/>",
            r#"<ModelStructure><Output valueReference="1" dependencies="5 4"/><Output valueReference="3" dependencies="4"/></ModelStructure>"#,
        ))
        .unwrap();
        let got: Vec<(&str, &str, u32)> = md
            .variables
            .iter()
            .map(|v| (v.name.as_str(), v.ty.name(), v.vr))
            .collect();
        assert_eq!(
            got,
            [
                ("f", "Float32", 1),
                ("n", "UInt64", 2),
                ("a[1,1]", "Real", 3),
                ("a[1,2]", "Real", 3),
                ("a[2,1]", "Real", 3),
                ("a[2,2]", "Real", 3),
                ("a[3,1]", "Real", 3),
                ("a[3,2]", "Real", 3),
                ("x[1]", "Real", 4),
                ("x[2]", "Real", 4),
                ("e", "Int64", 8),
                ("b", "Binary", 9),
            ]
        );
        assert_eq!(md.variables[0].variability.name(), "continuous"); // a float's default
        let a21 = &md.variables[4];
        assert_eq!(a21.array, Some(crate::ArrayElement { index: 2, len: 6 }));
        let x2 = &md.variables[9];
        assert_eq!(
            (x2.start.as_deref(), x2.causality.name()),
            (Some("2"), "input")
        );
        assert_eq!(md.variables[10].element, "Enumeration");
        assert_eq!(md.variables[10].max.as_deref(), Some("4"));
        let why = |n: &str| {
            md.unsupported
                .iter()
                .find(|(m, _)| m == n)
                .unwrap()
                .1
                .clone()
        };
        assert!(
            why("c").contains("type Clock is not supported"),
            "{:?}",
            md.unsupported
        );
        assert!(why("s").contains("a String array"), "{:?}", md.unsupported);
        assert!(why("z").contains("sized by x"), "{:?}", md.unsupported);
        // an entry naming the array names each element; a dependency on it, every element;
        // the left-out Clock drops out of the list
        let on_x = Dependency::On(vec![9, 10]);
        assert_eq!(md.outputs.len(), 7);
        assert_eq!(
            md.outputs[0],
            Unknown {
                index: 1,
                dependencies: on_x.clone()
            }
        );
        assert_eq!(
            md.outputs[1],
            Unknown {
                index: 3,
                dependencies: on_x.clone()
            }
        );
        assert_eq!(
            md.outputs[6],
            Unknown {
                index: 8,
                dependencies: on_x
            }
        );
        let e = parse(&doc(
            r#"<Float64 name="big" valueReference="1"><Dimension start="65537"/></Float64>"#,
        ))
        .unwrap();
        assert!(e.variables.is_empty() && e.unsupported[0].1.contains("more than 65536"));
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
        assert!(e.message.contains("(ModelExchange only)"), "{e}");
        let e = parse(&doc("").replace(
            r#"<CoSimulation modelIdentifier="M"/>"#,
            r#"<ScheduledExecution modelIdentifier="M"/>"#,
        ))
        .unwrap_err();
        assert_eq!(e.kind, ErrorKind::WrongKind);
        assert!(e.message.contains("(ScheduledExecution only)"), "{e}");
    }
}
