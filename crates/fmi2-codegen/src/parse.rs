//! modelDescription.xml -> plain data. Only what the generated tables need is read; the XSD
//! itself is checked elsewhere (fmpy's validator in the project's tests).

/// One ScalarVariable.
#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    pub name: String,
    pub vr: u32,
    /// "Real", "Integer" (also for Enumeration), "Boolean" or "String".
    pub ty: &'static str,
    /// The type element as written ("Enumeration" stays visible here).
    pub element: String,
    pub causality: String,
    pub variability: String,
    pub initial: String,
    pub start: Option<String>,
    pub min: Option<String>,
    pub max: Option<String>,
    pub description: String,
}

/// The `dependencies` attribute of a ModelStructure Unknown.
#[derive(Clone, Debug, PartialEq)]
pub enum Dependency {
    /// Attribute absent: depends on every known (FMI 2.0 section 2.2.8).
    All,
    /// The listed 1-based variable indices (empty: depends on nothing).
    On(Vec<usize>),
}

/// One `<Unknown index=.. dependencies=..>`.
#[derive(Clone, Debug, PartialEq)]
pub struct Unknown {
    /// 1-based index into ModelVariables.
    pub index: usize,
    pub dependencies: Dependency,
}

#[derive(Clone, Debug, PartialEq)]
pub struct ModelDescription {
    pub guid: String,
    pub model_name: String,
    pub model_identifier: String,
    /// CoSimulation/@canGetAndSetFMUstate (FMI's default: false). The layer implements the
    /// FMU state functions as one capability, so canSerializeFMUstate must say the same.
    pub can_get_and_set_fmu_state: bool,
    pub log_categories: Vec<String>,
    pub default_step_size: Option<String>,
    pub variables: Vec<Variable>,
    pub outputs: Vec<Unknown>,
    pub initial_unknowns: Vec<Unknown>,
}

/// FMI 2.0 section 2.2.7, the table of default `initial` values.
fn default_initial(causality: &str, variability: &str) -> &'static str {
    match (causality, variability) {
        ("parameter", _) | ("input", _) => "exact",
        ("calculatedParameter", _) => "calculated",
        (_, "constant") => "exact",
        ("output", _) | ("local", _) => "calculated",
        _ => "none",
    }
}

pub fn parse(text: &str) -> Result<ModelDescription, String> {
    let doc = roxmltree::Document::parse(text).map_err(|e| format!("XML parse error: {e}"))?;
    let root = doc.root_element();
    if root.tag_name().name() != "fmiModelDescription" {
        return Err("root element must be fmiModelDescription".into());
    }
    if root.attribute("fmiVersion") != Some("2.0") {
        return Err("fmiVersion must be 2.0".into());
    }
    let child = |name: &str| root.children().find(|n| n.has_tag_name(name));
    let guid = root.attribute("guid").ok_or("missing guid")?.to_string();
    let model_name = root
        .attribute("modelName")
        .ok_or("missing modelName")?
        .to_string();
    let cs = child("CoSimulation").ok_or("missing CoSimulation element")?;
    let model_identifier = cs
        .attribute("modelIdentifier")
        .ok_or("missing modelIdentifier")?
        .to_string();
    let flag = |name: &str| -> Result<bool, String> {
        match cs.attribute(name) {
            None | Some("false") => Ok(false),
            Some("true") => Ok(true),
            Some(x) => Err(format!("CoSimulation/@{name} is {x:?}, not true or false")),
        }
    };
    let can_get_and_set_fmu_state = flag("canGetAndSetFMUstate")?;
    if flag("canSerializeFMUstate")? != can_get_and_set_fmu_state {
        return Err(
            "canGetAndSetFMUstate and canSerializeFMUstate differ: the layer offers both or neither"
                .into(),
        );
    }
    let log_categories = child("LogCategories")
        .into_iter()
        .flat_map(|n| n.children().filter(|c| c.has_tag_name("Category")))
        .map(|c| c.attribute("name").unwrap_or_default().to_string())
        .collect();
    let default_step_size = child("DefaultExperiment")
        .and_then(|n| n.attribute("stepSize"))
        .map(str::to_string);

    let model_vars = child("ModelVariables").ok_or("missing ModelVariables")?;
    let mut variables = Vec::new();
    for sv in model_vars
        .children()
        .filter(|n| n.has_tag_name("ScalarVariable"))
    {
        variables.push(variable(root, sv)?);
    }

    let structure = child("ModelStructure").ok_or("missing ModelStructure")?;
    let unknowns = |section: &str| -> Result<Vec<Unknown>, String> {
        structure
            .children()
            .filter(|n| n.has_tag_name(section))
            .flat_map(|n| n.children().filter(|c| c.has_tag_name("Unknown")))
            .map(|u| {
                let index = u
                    .attribute("index")
                    .and_then(|i| i.parse().ok())
                    .ok_or(format!("{section}: Unknown without a valid index"))?;
                let dependencies = match u.attribute("dependencies") {
                    None => Dependency::All,
                    Some(list) => Dependency::On(
                        list.split_whitespace()
                            .map(|d| {
                                d.parse().map_err(|_| {
                                    format!("{section}: Unknown {index}: bad dependency {d:?}")
                                })
                            })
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
    Ok(ModelDescription {
        guid,
        model_name,
        model_identifier,
        can_get_and_set_fmu_state,
        log_categories,
        default_step_size,
        variables,
        outputs: unknowns("Outputs")?,
        initial_unknowns: unknowns("InitialUnknowns")?,
    })
}

fn variable(root: roxmltree::Node, sv: roxmltree::Node) -> Result<Variable, String> {
    let name = sv
        .attribute("name")
        .ok_or("ScalarVariable without name")?
        .to_string();
    let vr: u32 = sv
        .attribute("valueReference")
        .ok_or(format!("{name}: no valueReference"))?
        .parse()
        .map_err(|_| format!("{name}: valueReference is not an unsigned integer"))?;
    let tnode = sv
        .children()
        .find(|n| n.is_element())
        .ok_or(format!("{name}: no type element"))?;
    let element = tnode.tag_name().name().to_string();
    let ty = match element.as_str() {
        "Real" => "Real",
        "Integer" | "Enumeration" => "Integer",
        "Boolean" => "Boolean",
        "String" => "String",
        other => return Err(format!("{name}: unsupported type element {other}")),
    };
    let causality = sv.attribute("causality").unwrap_or("local").to_string();
    let variability = sv
        .attribute("variability")
        .unwrap_or("continuous")
        .to_string();
    let initial = sv
        .attribute("initial")
        .unwrap_or(default_initial(&causality, &variability))
        .to_string();
    let mut min = tnode.attribute("min").map(str::to_string);
    let mut max = tnode.attribute("max").map(str::to_string);
    if element == "Enumeration" {
        // An enumeration's legal values are its items: min/max from the declared type.
        let declared = tnode
            .attribute("declaredType")
            .ok_or(format!("{name}: Enumeration without declaredType"))?;
        let items: Vec<i64> = root
            .descendants()
            .filter(|n| n.has_tag_name("SimpleType") && n.attribute("name") == Some(declared))
            .flat_map(|t| t.descendants().filter(|n| n.has_tag_name("Item")))
            .filter_map(|i| i.attribute("value").and_then(|v| v.parse().ok()))
            .collect();
        let (Some(lo), Some(hi)) = (items.iter().min(), items.iter().max()) else {
            return Err(format!("{name}: type {declared} has no items"));
        };
        if (hi - lo + 1) as usize != items.len() {
            return Err(format!(
                "{name}: the items of {declared} must be contiguous values"
            ));
        }
        min = min.or(Some(lo.to_string()));
        max = max.or(Some(hi.to_string()));
    }
    Ok(Variable {
        start: tnode.attribute("start").map(str::to_string),
        description: sv.attribute("description").unwrap_or("").to_string(),
        name,
        vr,
        ty,
        element,
        causality,
        variability,
        initial,
        min,
        max,
    })
}
