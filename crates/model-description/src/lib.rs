//! An FMI 2.0 modelDescription.xml read into plain data: the model's identity, its
//! Co-Simulation capabilities, its log categories and default experiment, every
//! ScalarVariable with the attributes FMI 2.0 defaults filled in (section 2.2.7), and
//! ModelStructure's Outputs, Derivatives and InitialUnknowns with their dependencies; whether
//! it also declares Model Exchange (and with how many event indicators).
//!
//! The one reader of the project: the code generator (`fmi2-codegen`) turns it into an FMU's
//! Rust tables, the engine (`cosim-engine`) reads imported FMUs with it, the packer
//! (`fmu-pack`) takes the model identifier and the documentation page from it, and
//! [`fmi3::from_fmi2`] writes a model's FMI 3.0 description from its FMI 2.0 one. The reader
//! judges only what it must to give the data a meaning (the root, the FMI version, the
//! Co-Simulation element, each variable's name, value reference and type); what a project
//! requires beyond FMI, and the checks the schema cannot express, are the caller's
//! (`fmi2_codegen::check`). The XSD itself is checked elsewhere (fmpy's validator in the
//! project's tests).
//!
//! ```
//! let xml = r#"<fmiModelDescription fmiVersion="2.0" modelName="M" guid="{1}">
//!   <CoSimulation modelIdentifier="M"/>
//!   <ModelVariables>
//!     <ScalarVariable name="y" valueReference="0" causality="output"><Real unit="m"/></ScalarVariable>
//!   </ModelVariables>
//!   <ModelStructure><Outputs><Unknown index="1" dependencies=""/></Outputs></ModelStructure>
//! </fmiModelDescription>"#;
//! let md = model_description::parse(xml).unwrap();
//! assert_eq!(md.model_identifier, "M");
//! assert_eq!(md.variables[0].unit.as_deref(), Some("m"));
//! assert_eq!(md.variables[0].variability.name(), "continuous"); // FMI's default, filled in
//! ```
#![deny(missing_docs)]

pub mod fmi3;
mod read3;

pub use fmi_schema::{Causality, Fmi2Type, Initial, VarType, Variability};
pub use read3::{MAX_ARRAY_ELEMENTS, parse as parse_fmi3};

/// Reads an FMI 2.0 or an FMI 3.0 Co-Simulation description, by its fmiVersion ([`parse`],
/// [`parse_fmi3`]); any other version is an error of kind [`ErrorKind::WrongKind`].
pub fn parse_any(text: &str) -> Result<ModelDescription, Error> {
    let doc = roxmltree::Document::parse(text).map_err(|e| format!("not well-formed XML: {e}"))?;
    match doc.root_element().attribute("fmiVersion") {
        Some(v) if v.starts_with("3.") => parse_fmi3(text),
        Some("2.0") => parse(text),
        other => Err(wrong_kind(format!(
            "fmiVersion {}, neither 2.0 nor 3.0",
            other.unwrap_or("(none)")
        ))),
    }
}

/// Why a model description cannot be read.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Error {
    /// Whether the file is a model description of another kind (another FMI version, no
    /// Co-Simulation) rather than a broken one.
    pub kind: ErrorKind,
    /// What is wrong, naming the element or variable at fault.
    pub message: String,
}

/// The two kinds of [`Error`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ErrorKind {
    /// Well formed, but not an FMI 2.0 Co-Simulation description.
    WrongKind,
    /// Not a readable model description.
    Invalid,
}

impl std::fmt::Display for Error {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for Error {}

impl From<String> for Error {
    fn from(message: String) -> Self {
        Error {
            kind: ErrorKind::Invalid,
            message,
        }
    }
}

impl From<&str> for Error {
    fn from(message: &str) -> Self {
        Error::from(message.to_string())
    }
}

fn wrong_kind(message: String) -> Error {
    Error {
        kind: ErrorKind::WrongKind,
        message,
    }
}

/// One ScalarVariable.
#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    /// Its name.
    pub name: String,
    /// Its value reference.
    pub vr: u32,
    /// The type: Real, Integer (also for an FMI 2.0 Enumeration), Boolean or String; for FMI
    /// 3.0, Float64 is a Real and Int32 an Integer, the other types are their element's
    /// (Float32, Int8, UInt8, Int16, UInt16, UInt32, Int64, UInt64, Binary), and an
    /// Enumeration is an Int64 (its accessors in FMI 3.0).
    pub ty: VarType,
    /// The type element as written ("Enumeration" stays visible here).
    pub element: String,
    /// The causality, `local` when absent.
    pub causality: Causality,
    /// The variability, `continuous` when absent (FMI 3.0: `discrete` for a type other than
    /// Float64 and Float32).
    pub variability: Variability,
    /// The initial attribute, the standard's default for the causality and variability when
    /// absent (FMI 2.0 section 2.2.7, FMI 3.0 section 2.4.7.5).
    pub initial: Initial,
    /// The start value as written.
    pub start: Option<String>,
    /// The least value as written; for an Enumeration without one, its least item.
    pub min: Option<String>,
    /// The largest value as written; for an Enumeration without one, its largest item.
    pub max: Option<String>,
    /// The unit of the type element, if any.
    pub unit: Option<String>,
    /// The item values of an Enumeration's declared type, in file order (empty otherwise).
    pub items: Vec<i64>,
    /// The description, empty when absent.
    pub description: String,
    /// The `derivative` attribute: the 1-based index of the variable this one is the time
    /// derivative of (FMI 2.0 writes the index, FMI 3.0 the value reference; both read as the
    /// index).
    pub derivative: Option<usize>,
    /// FMI 3.0: this variable is one element of an array variable of fixed size, whose value
    /// reference it shares (None for a scalar).
    pub array: Option<ArrayElement>,
}

/// One element of an FMI 3.0 array variable (FMI 3.0.2 section 2.4.7.9): the array is read as
/// one variable per element, named `a[i]` (`a[i,j]`, ...: 1-based indices, as the structured
/// naming convention writes them), in row-major order, the order of fmi3Get/fmi3Set.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ArrayElement {
    /// The element's position in the array's values, from 0.
    pub index: usize,
    /// How many elements the array has.
    pub len: usize,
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
    /// What it depends on.
    pub dependencies: Dependency,
}

/// An FMI 2.0 Co-Simulation model description.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelDescription {
    /// The guid the binary must accept.
    pub guid: String,
    /// The modelName.
    pub model_name: String,
    /// The root's description, empty when absent.
    pub description: String,
    /// The fmiVersion attribute (always "2.0" once read).
    pub fmi_version: String,
    /// CoSimulation/@modelIdentifier (the binary's name).
    pub model_identifier: String,
    /// CoSimulation/@canGetAndSetFMUstate (FMI's default: false).
    pub can_get_and_set_fmu_state: bool,
    /// CoSimulation/@canSerializeFMUstate (FMI's default: false).
    pub can_serialize_fmu_state: bool,
    /// The names of LogCategories, in order.
    pub log_categories: Vec<String>,
    /// DefaultExperiment/@stepSize as written.
    pub default_step_size: Option<String>,
    /// DefaultExperiment/@startTime as written.
    pub default_start_time: Option<String>,
    /// DefaultExperiment/@stopTime as written.
    pub default_stop_time: Option<String>,
    /// Every ScalarVariable, in the order of the file (index k is variable k + 1).
    pub variables: Vec<Variable>,
    /// FMI 3.0 variables this reader leaves out, as (name, why): a type FMI 2.0 has no
    /// counterpart of (Float32, the other integer widths, Binary, Clock) or an array. They are
    /// not in `variables` and the ModelStructure entries that name them are dropped; an
    /// importer refuses them only when something uses them (always empty for FMI 2.0).
    pub unsupported: Vec<(String, String)>,
    /// ModelStructure/Outputs.
    pub outputs: Vec<Unknown>,
    /// ModelStructure/InitialUnknowns.
    pub initial_unknowns: Vec<Unknown>,
    /// ModelStructure/Derivatives (FMI 3.0: ContinuousStateDerivative), in the order of the
    /// continuous-state vector.
    pub derivatives: Vec<Unknown>,
    /// ModelExchange/@modelIdentifier when the description declares Model Exchange (FMI 2.0
    /// only: the FMI 3.0 reader is for Co-Simulation).
    pub model_exchange_identifier: Option<String>,
    /// The root's numberOfEventIndicators (FMI 2.0; 0 when absent).
    pub number_of_event_indicators: u32,
}

impl ModelDescription {
    /// The variable named `name`.
    pub fn variable(&self, name: &str) -> Option<&Variable> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// The variable at a ModelStructure index (1-based).
    pub fn at_index(&self, index: usize) -> Option<&Variable> {
        index.checked_sub(1).and_then(|i| self.variables.get(i))
    }
}

/// FMI 2.0 section 2.2.7, the table of default `initial` values.
fn default_initial(causality: Causality, variability: Variability) -> Initial {
    use Causality as C;
    match (causality, variability) {
        (C::Parameter | C::Input, _) => Initial::Exact,
        (C::CalculatedParameter, _) => Initial::Calculated,
        (_, Variability::Constant) => Initial::Exact,
        (C::Output | C::Local, _) => Initial::Calculated,
        _ => Initial::None,
    }
}

/// The attribute `attribute` of `node` as a word of the schema (`read` its spelling), or
/// `default` when absent; another spelling is an error naming the variable `var`.
pub(crate) fn word<W>(
    node: roxmltree::Node,
    attribute: &str,
    default: W,
    read: fn(&str) -> Option<W>,
    var: &str,
) -> Result<W, Error> {
    match node.attribute(attribute) {
        None => Ok(default),
        Some(text) => read(text).ok_or_else(|| {
            format!("{var}: {attribute}=\"{text}\" is not a value of the standard").into()
        }),
    }
}

/// Reads a model description. Errors name what is at fault; an FMI 3.0 or Model Exchange
/// only description is an error of kind [`ErrorKind::WrongKind`].
pub fn parse(text: &str) -> Result<ModelDescription, Error> {
    let doc = roxmltree::Document::parse(text).map_err(|e| format!("not well-formed XML: {e}"))?;
    let root = doc.root_element();
    if root.tag_name().name() != "fmiModelDescription" {
        return Err("the root element is not fmiModelDescription".into());
    }
    let fmi_version = root.attribute("fmiVersion").unwrap_or("?");
    if fmi_version != "2.0" {
        return Err(wrong_kind(format!("fmiVersion {fmi_version}, not 2.0")));
    }
    let child = |name: &str| root.children().find(|n| n.has_tag_name(name));
    let common = common(
        root,
        "guid",
        ["canGetAndSetFMUstate", "canSerializeFMUstate"],
    )?;

    let model_vars = child("ModelVariables").ok_or("no ModelVariables")?;
    let mut variables = Vec::new();
    for sv in model_vars
        .children()
        .filter(|n| n.has_tag_name("ScalarVariable"))
    {
        variables.push(variable(root, sv)?);
    }

    let structure = child("ModelStructure").ok_or("no ModelStructure")?;
    let unknowns = |section: &str| -> Result<Vec<Unknown>, Error> {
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
    let mut md = common.with(
        fmi_version,
        variables,
        unknowns("Outputs")?,
        unknowns("InitialUnknowns")?,
    );
    md.derivatives = unknowns("Derivatives")?;
    md.model_exchange_identifier = match child("ModelExchange") {
        None => None,
        Some(me) => Some(
            me.attribute("modelIdentifier")
                .ok_or("ModelExchange has no modelIdentifier")?
                .to_string(),
        ),
    };
    md.number_of_event_indicators = match root.attribute("numberOfEventIndicators") {
        None => 0,
        Some(n) => n
            .trim()
            .parse()
            .map_err(|_| format!("numberOfEventIndicators {n:?} is not a count"))?,
    };
    Ok(md)
}

/// What both FMI versions write alike: the root's identity (the guid or instantiation token
/// under `token`), the CoSimulation element's identifier and its two FMU state flags (`flags`,
/// spelt per version), the log categories and the default step.
pub(crate) struct Common {
    guid: String,
    model_name: String,
    description: String,
    model_identifier: String,
    can_get_and_set_fmu_state: bool,
    can_serialize_fmu_state: bool,
    log_categories: Vec<String>,
    default_step_size: Option<String>,
    default_start_time: Option<String>,
    default_stop_time: Option<String>,
}

/// Reads the [`Common`] parts of a description whose root is `root`.
pub(crate) fn common(
    root: roxmltree::Node,
    token: &str,
    flags: [&str; 2],
) -> Result<Common, Error> {
    let child = |name: &str| root.children().find(|n| n.has_tag_name(name));
    let guid = root
        .attribute(token)
        .ok_or(format!("no {token}"))?
        .to_string();
    let model_name = root
        .attribute("modelName")
        .ok_or("no modelName")?
        .to_string();
    let cs = child("CoSimulation").ok_or_else(|| {
        let offered: Vec<&str> = ["ModelExchange", "ScheduledExecution"]
            .into_iter()
            .filter(|k| child(k).is_some())
            .collect();
        wrong_kind(if offered.is_empty() {
            "no CoSimulation element, and no other interface".to_string()
        } else {
            format!("no CoSimulation element ({} only)", offered.join(" and "))
        })
    })?;
    let model_identifier = cs
        .attribute("modelIdentifier")
        .ok_or("CoSimulation has no modelIdentifier")?
        .to_string();
    let flag = |name: &str| -> Result<bool, Error> {
        match cs.attribute(name) {
            None | Some("false") => Ok(false),
            Some("true") => Ok(true),
            Some(x) => Err(format!("CoSimulation/@{name} is {x:?}, not true or false").into()),
        }
    };
    Ok(Common {
        guid,
        model_name,
        description: root.attribute("description").unwrap_or("").to_string(),
        model_identifier,
        can_get_and_set_fmu_state: flag(flags[0])?,
        can_serialize_fmu_state: flag(flags[1])?,
        log_categories: child("LogCategories")
            .into_iter()
            .flat_map(|n| n.children().filter(|c| c.has_tag_name("Category")))
            .map(|c| c.attribute("name").unwrap_or_default().to_string())
            .collect(),
        default_step_size: child("DefaultExperiment")
            .and_then(|n| n.attribute("stepSize"))
            .map(str::to_string),
        default_start_time: child("DefaultExperiment")
            .and_then(|n| n.attribute("startTime"))
            .map(str::to_string),
        default_stop_time: child("DefaultExperiment")
            .and_then(|n| n.attribute("stopTime"))
            .map(str::to_string),
    })
}

impl Common {
    /// The whole description, with the parts each version reads its own way.
    pub(crate) fn with(
        self,
        fmi_version: &str,
        variables: Vec<Variable>,
        outputs: Vec<Unknown>,
        initial_unknowns: Vec<Unknown>,
    ) -> ModelDescription {
        ModelDescription {
            guid: self.guid,
            model_name: self.model_name,
            description: self.description,
            fmi_version: fmi_version.to_string(),
            model_identifier: self.model_identifier,
            can_get_and_set_fmu_state: self.can_get_and_set_fmu_state,
            can_serialize_fmu_state: self.can_serialize_fmu_state,
            log_categories: self.log_categories,
            default_step_size: self.default_step_size,
            default_start_time: self.default_start_time,
            default_stop_time: self.default_stop_time,
            variables,
            unsupported: Vec::new(),
            outputs,
            initial_unknowns,
            derivatives: Vec::new(),
            model_exchange_identifier: None,
            number_of_event_indicators: 0,
        }
    }
}

fn variable(root: roxmltree::Node, sv: roxmltree::Node) -> Result<Variable, Error> {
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
        "Real" => VarType::Real,
        "Integer" | "Enumeration" => VarType::Integer,
        "Boolean" => VarType::Boolean,
        "String" => VarType::String,
        other => return Err(format!("{name}: unsupported type element {other}").into()),
    };
    let causality = word(
        sv,
        "causality",
        Causality::Local,
        Causality::from_name,
        &name,
    )?;
    if causality == Causality::StructuralParameter {
        return Err(
            format!("{name}: causality structuralParameter is FMI 3.0's, not FMI 2.0's").into(),
        );
    }
    let variability = word(
        sv,
        "variability",
        Variability::Continuous,
        Variability::from_name,
        &name,
    )?;
    let initial = word(
        sv,
        "initial",
        default_initial(causality, variability),
        Initial::from_name,
        &name,
    )?;
    let mut min = tnode.attribute("min").map(str::to_string);
    let mut max = tnode.attribute("max").map(str::to_string);
    let mut items: Vec<i64> = Vec::new();
    if element == "Enumeration" {
        // An enumeration's legal values are its items: min/max from the declared type.
        let declared = tnode
            .attribute("declaredType")
            .ok_or(format!("{name}: Enumeration without declaredType"))?;
        items = root
            .descendants()
            .filter(|n| n.has_tag_name("SimpleType") && n.attribute("name") == Some(declared))
            .flat_map(|t| t.descendants().filter(|n| n.has_tag_name("Item")))
            .filter_map(|i| i.attribute("value").and_then(|v| v.parse().ok()))
            .collect();
        let (Some(lo), Some(hi)) = (items.iter().min(), items.iter().max()) else {
            return Err(format!("{name}: type {declared} has no items").into());
        };
        min = min.or(Some(lo.to_string()));
        max = max.or(Some(hi.to_string()));
    }
    let derivative = match tnode.attribute("derivative") {
        None => None,
        Some(d) => Some(
            d.trim()
                .parse::<usize>()
                .ok()
                .filter(|&i| i > 0)
                .ok_or(format!("{name}: derivative {d:?} is not a variable index"))?,
        ),
    };
    Ok(Variable {
        derivative,
        start: tnode.attribute("start").map(str::to_string),
        unit: tnode.attribute("unit").map(str::to_string),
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
        items,
        array: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn doc(root_attrs: &str, body: &str) -> String {
        format!(
            r#"<fmiModelDescription {root_attrs}>{body}<ModelVariables/><ModelStructure/></fmiModelDescription>"#
        )
    }

    #[test]
    fn another_fmi_version_or_no_co_simulation_is_a_description_of_the_wrong_kind() {
        let e = parse(&doc(
            r#"fmiVersion="3.0" modelName="M" instantiationToken="x""#,
            "",
        ))
        .unwrap_err();
        assert_eq!(e.kind, ErrorKind::WrongKind);
        assert_eq!(e.message, "fmiVersion 3.0, not 2.0");
        let e = parse(&doc(
            r#"fmiVersion="2.0" modelName="M" guid="g""#,
            r#"<ModelExchange modelIdentifier="M"/>"#,
        ))
        .unwrap_err();
        assert_eq!(e.kind, ErrorKind::WrongKind);
        assert!(e.message.contains("no CoSimulation"), "{e}");
        let e = parse("<fmiModelDescription").unwrap_err();
        assert_eq!(e.kind, ErrorKind::Invalid);
        assert!(e.message.starts_with("not well-formed XML"), "{e}");
    }

    #[test]
    fn defaults_of_fmi_2_0_are_filled_in_and_enumerations_read_as_integers_with_their_items() {
        let xml = r#"<fmiModelDescription fmiVersion="2.0" modelName="M" guid="g" description="d">
          <TypeDefinitions><SimpleType name="Mode"><Enumeration>
            <Item name="a" value="2"/><Item name="b" value="3"/></Enumeration></SimpleType></TypeDefinitions>
          <CoSimulation modelIdentifier="M" canGetAndSetFMUstate="true"/>
          <ModelVariables>
            <ScalarVariable name="p" valueReference="4" causality="parameter" variability="fixed"><Real start="1" unit="kg"/></ScalarVariable>
            <ScalarVariable name="m" valueReference="0" causality="parameter" variability="fixed"><Enumeration declaredType="Mode" start="2"/></ScalarVariable>
            <ScalarVariable name="x" valueReference="1"><Real/></ScalarVariable>
          </ModelVariables>
          <ModelStructure><InitialUnknowns><Unknown index="3"/></InitialUnknowns></ModelStructure>
        </fmiModelDescription>"#;
        let md = parse(xml).unwrap();
        assert_eq!(md.description, "d");
        assert!(md.can_get_and_set_fmu_state && !md.can_serialize_fmu_state);
        let p = md.variable("p").unwrap();
        assert_eq!((p.initial.name(), p.unit.as_deref()), ("exact", Some("kg")));
        let m = md.variable("m").unwrap();
        assert_eq!(
            (m.ty, m.element.as_str()),
            (VarType::Integer, "Enumeration")
        );
        assert_eq!((m.min.as_deref(), m.max.as_deref()), (Some("2"), Some("3")));
        assert_eq!(m.items, [2, 3]);
        let x = md.at_index(3).unwrap();
        assert_eq!(
            (x.causality.name(), x.variability.name(), x.initial.name()),
            ("local", "continuous", "calculated")
        );
        assert_eq!(md.initial_unknowns[0].dependencies, Dependency::All);
        assert!(md.at_index(0).is_none() && md.at_index(4).is_none());
    }
}
