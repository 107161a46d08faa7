//! The FMI 3.0 Co-Simulation description of a model, written from its FMI 2.0 description
//! (the one XML per model stays the single source of truth). FMI 3.0 chapter 2.4 and 4:
//!
//! - the root: `guid` becomes `instantiationToken`; `numberOfEventIndicators` (gone in 3.0) is
//!   dropped; the other attributes are kept;
//! - `CoSimulation`: the capability flags FMI 3.0 kept, renamed where it renamed them
//!   (`canGetAndSetFMUstate` -> `canGetAndSetFMUState`, `providesDirectionalDerivative` ->
//!   `providesDirectionalDerivatives`), those it dropped left out, and
//!   `providesIntermediateUpdate`, `mightReturnEarlyFromDoStep`, `hasEventMode` false;
//! - `UnitDefinitions`, `LogCategories`, `DefaultExperiment` as they are;
//! - each `ScalarVariable` becomes a `Float64`, `Int32`, `Boolean` or `String` element with the
//!   same name, causality, variability, initial, description, unit, min, max, nominal and start
//!   (a String's start as a `<Start value=..>` child);
//! - value references, unique per type in 2.0 and per FMU in 3.0, become
//!   [`value_reference`]`(type, vr)`: the Reals keep theirs, the others move by a fixed offset
//!   per type; the independent variable `time`, which 3.0 requires, is [`TIME_VALUE_REFERENCE`];
//! - a `derivative` attribute (the state's index in 2.0) names the state's value reference;
//! - ModelStructure's `Unknown index=..` become `Output`, `ContinuousStateDerivative` and
//!   `InitialUnknown` elements naming value references, their dependencies (indices in 2.0)
//!   value references too (FMI 3.0 section 2.4.8: a Co-Simulation importer ignores the state
//!   derivatives while providesDirectionalDerivatives is false);
//! - a `ModelExchange` element is left out: the FMI 3.0 description is for Co-Simulation
//!   (the project's FMI 3.0 archives serve only that interface).
//!
//! An attribute the conversion does not know is an error naming it, so that a new attribute in
//! a model's XML cannot be dropped from its FMI 3.0 description unnoticed.
//!
//! ```
//! let fmi2 = r#"<fmiModelDescription fmiVersion="2.0" modelName="M" guid="{1}">
//!   <CoSimulation modelIdentifier="M" canGetAndSetFMUstate="true"/>
//!   <ModelVariables>
//!     <ScalarVariable name="k" valueReference="0" causality="parameter" variability="fixed"><Integer start="3"/></ScalarVariable>
//!     <ScalarVariable name="y" valueReference="0" causality="output"><Real unit="m"/></ScalarVariable>
//!   </ModelVariables>
//!   <ModelStructure><Outputs><Unknown index="2" dependencies="1"/></Outputs></ModelStructure>
//! </fmiModelDescription>"#;
//! let fmi3 = model_description::fmi3::from_fmi2(fmi2).unwrap();
//! assert!(fmi3.contains(r#"<Int32 name="k" valueReference="10000""#));
//! assert!(fmi3.contains(r#"<Output valueReference="0" dependencies="10000"/>"#));
//! assert!(fmi3.contains(r#"canGetAndSetFMUState="true""#));
//! ```

use crate::{Dependency, Error, ModelDescription, Unknown, parse};
use std::fmt::Write;

use fmi_schema::VarType;
pub use fmi_schema::fmi3::{TIME_VALUE_REFERENCE, TYPE_OFFSET_STRIDE};

/// The FMI 3.0 value reference of the FMI 2.0 variable of type `ty` (one of FMI 2.0's four)
/// and value reference `vr` (the rule of `fmi_schema::fmi3`); None for another type or a `vr`
/// outside the type's range.
pub fn value_reference(ty: VarType, vr: u32) -> Option<u32> {
    fmi_schema::fmi3::checked_value_reference(ty.fmi2()?, vr)
}

/// The FMI 3.0 element of an FMI 2.0 type.
fn element(ty: VarType) -> &'static str {
    ty.fmi2().map_or("?", fmi_schema::fmi3::type_name)
}

/// Escapes an attribute value.
fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\n' => out.push_str("&#10;"),
            '\t' => out.push_str("&#9;"),
            '\r' => out.push_str("&#13;"),
            c => out.push(c),
        }
    }
    out
}

/// ` name="value"` for each pair.
fn attributes(pairs: &[(&str, &str)]) -> String {
    pairs
        .iter()
        .map(|(k, v)| format!(" {k}=\"{}\"", escape(v)))
        .collect()
}

/// Every attribute of `node` in file order, refused when not in `known`; `rename` maps a 2.0
/// name to its 3.0 name (None: dropped).
fn copied<'a>(
    node: roxmltree::Node<'a, 'a>,
    what: &str,
    known: &[(&str, Option<&'a str>)],
) -> Result<Vec<(&'a str, &'a str)>, Error> {
    let mut out = Vec::new();
    for a in node.attributes() {
        let Some((_, to)) = known.iter().find(|(from, _)| *from == a.name()) else {
            return Err(format!(
                "{what}: attribute {} has no FMI 3.0 counterpart the conversion knows",
                a.name()
            )
            .into());
        };
        if let Some(to) = to {
            out.push((*to, a.value()));
        }
    }
    Ok(out)
}

const ROOT: &[(&str, Option<&str>)] = &[
    ("fmiVersion", None),
    ("guid", Some("instantiationToken")),
    ("modelName", Some("modelName")),
    ("description", Some("description")),
    ("author", Some("author")),
    ("version", Some("version")),
    ("copyright", Some("copyright")),
    ("license", Some("license")),
    ("generationTool", Some("generationTool")),
    ("generationDateAndTime", Some("generationDateAndTime")),
    ("variableNamingConvention", Some("variableNamingConvention")),
    ("numberOfEventIndicators", None),
];

const CO_SIMULATION: &[(&str, Option<&str>)] = &[
    ("modelIdentifier", Some("modelIdentifier")),
    ("needsExecutionTool", Some("needsExecutionTool")),
    (
        "canHandleVariableCommunicationStepSize",
        Some("canHandleVariableCommunicationStepSize"),
    ),
    ("canInterpolateInputs", None),
    ("maxOutputDerivativeOrder", Some("maxOutputDerivativeOrder")),
    ("canRunAsynchronuously", None),
    (
        "canBeInstantiatedOnlyOncePerProcess",
        Some("canBeInstantiatedOnlyOncePerProcess"),
    ),
    ("canNotUseMemoryManagementFunctions", None),
    ("canGetAndSetFMUstate", Some("canGetAndSetFMUState")),
    ("canSerializeFMUstate", Some("canSerializeFMUState")),
    (
        "providesDirectionalDerivative",
        Some("providesDirectionalDerivatives"),
    ),
];

const SCALAR_VARIABLE: &[(&str, Option<&str>)] = &[
    ("name", Some("name")),
    ("valueReference", None),
    ("description", Some("description")),
    ("causality", Some("causality")),
    ("variability", Some("variability")),
    ("initial", Some("initial")),
];

const TYPE_ELEMENT: &[(&str, Option<&str>)] = &[
    ("declaredType", Some("declaredType")),
    ("quantity", Some("quantity")),
    ("unit", Some("unit")),
    ("displayUnit", Some("displayUnit")),
    ("relativeQuantity", Some("relativeQuantity")),
    ("min", Some("min")),
    ("max", Some("max")),
    ("nominal", Some("nominal")),
    ("unbounded", Some("unbounded")),
    ("start", Some("start")),
    ("derivative", Some("derivative")),
];

/// Copies an element and its subtree as it is (UnitDefinitions, LogCategories,
/// DefaultExperiment have the same form in both versions).
fn copy_subtree(node: roxmltree::Node, indent: usize, out: &mut String) {
    let pad = "  ".repeat(indent);
    let attrs: Vec<(&str, &str)> = node.attributes().map(|a| (a.name(), a.value())).collect();
    let children: Vec<_> = node.children().filter(|c| c.is_element()).collect();
    let name = node.tag_name().name();
    if children.is_empty() {
        let _ = writeln!(out, "{pad}<{name}{}/>", attributes(&attrs));
    } else {
        let _ = writeln!(out, "{pad}<{name}{}>", attributes(&attrs));
        for c in children {
            copy_subtree(c, indent + 1, out);
        }
        let _ = writeln!(out, "{pad}</{name}>");
    }
}

/// The FMI 3.0 Co-Simulation description of the FMI 2.0 Co-Simulation description `fmi2`.
/// Errors name what cannot be converted.
pub fn from_fmi2(fmi2: &str) -> Result<String, Error> {
    let md = parse(fmi2)?;
    let doc = roxmltree::Document::parse(fmi2).map_err(|e| format!("not well-formed XML: {e}"))?;
    let root = doc.root_element();
    let vrs = fmi3_value_references(&md)?;
    let mut out = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        out,
        "<fmiModelDescription fmiVersion=\"3.0\"{}>",
        attributes(&copied(root, "fmiModelDescription", ROOT)?)
    );
    for node in root.children().filter(|n| n.is_element()) {
        match node.tag_name().name() {
            "CoSimulation" => {
                let mut attrs = copied(node, "CoSimulation", CO_SIMULATION)?;
                attrs.extend([
                    ("providesIntermediateUpdate", "false"),
                    ("mightReturnEarlyFromDoStep", "false"),
                    ("hasEventMode", "false"),
                ]);
                let _ = writeln!(out, "  <CoSimulation{}/>", attributes(&attrs));
            }
            "UnitDefinitions" | "LogCategories" | "DefaultExperiment" => {
                copy_subtree(node, 1, &mut out)
            }
            "ModelVariables" | "ModelStructure" | "ModelExchange" => {}
            other => {
                return Err(format!(
                    "element {other} has no FMI 3.0 counterpart the conversion knows"
                )
                .into());
            }
        }
    }

    write_variables(root, &md, &vrs, &mut out)?;
    write_structure(&md, &vrs, &mut out)?;
    Ok(out)
}

/// The FMI 3.0 value reference of every variable, in order; an Enumeration, a reference
/// outside its type's range or a variable named `time` is an error.
fn fmi3_value_references(md: &ModelDescription) -> Result<Vec<u32>, Error> {
    let mut vrs = Vec::with_capacity(md.variables.len());
    for v in &md.variables {
        if v.element == "Enumeration" {
            return Err(format!(
                "{}: an Enumeration (FMI 3.0 gives it Int64 accessors) is not converted",
                v.name
            )
            .into());
        }
        let vr3 = value_reference(v.ty, v.vr).ok_or_else(|| {
            format!(
                "{}: value reference {} is not below {TYPE_OFFSET_STRIDE}, the width of a type's range in FMI 3.0",
                v.name, v.vr
            )
        })?;
        if v.name == "time" {
            return Err(
                "a variable is named time, the name of FMI 3.0's independent variable".into(),
            );
        }
        vrs.push(vr3);
    }
    Ok(vrs)
}

/// `<ModelVariables>`: `time`, then each ScalarVariable as its FMI 3.0 element.
fn write_variables(
    root: roxmltree::Node,
    md: &ModelDescription,
    vrs: &[u32],
    out: &mut String,
) -> Result<(), Error> {
    out.push_str("  <ModelVariables>\n");
    let _ = writeln!(
        *out,
        "    <Float64 name=\"time\" valueReference=\"{TIME_VALUE_REFERENCE}\" causality=\"independent\" variability=\"continuous\" description=\"Simulation time\"/>"
    );
    let scalars = root
        .children()
        .find(|n| n.has_tag_name("ModelVariables"))
        .into_iter()
        .flat_map(|n| n.children().filter(|c| c.has_tag_name("ScalarVariable")));
    for ((sv, v), vr3) in scalars.zip(&md.variables).zip(vrs) {
        let what = format!("variable {}", v.name);
        let mut attrs = copied(sv, &what, SCALAR_VARIABLE)?;
        let typed = sv
            .children()
            .find(|n| n.is_element())
            .ok_or(format!("{what}: no type element"))?;
        let mut type_attrs = copied(typed, &what, TYPE_ELEMENT)?;
        let state_vr = match v.derivative {
            None => String::new(),
            Some(index) => index
                .checked_sub(1)
                .and_then(|i| vrs.get(i))
                .ok_or(format!("{what}: derivative {index} names no variable"))?
                .to_string(),
        };
        for (k, value) in type_attrs.iter_mut() {
            if *k == "derivative" {
                *value = &state_vr;
            }
        }
        let string_start = if v.ty == VarType::String {
            let at = type_attrs.iter().position(|(k, _)| *k == "start");
            at.map(|i| type_attrs.remove(i).1)
        } else {
            None
        };
        attrs.append(&mut type_attrs);
        let vr3 = vr3.to_string();
        attrs.insert(1, ("valueReference", &vr3));
        let el = element(v.ty);
        match string_start {
            Some(start) => {
                let _ = writeln!(
                    *out,
                    "    <{el}{}><Start value=\"{}\"/></{el}>",
                    attributes(&attrs),
                    escape(start)
                );
            }
            None => {
                let _ = writeln!(*out, "    <{el}{}/>", attributes(&attrs));
            }
        }
    }
    out.push_str("  </ModelVariables>\n");
    Ok(())
}

/// `<ModelStructure>`: outputs, state derivatives and initial unknowns by value reference.
fn write_structure(md: &ModelDescription, vrs: &[u32], out: &mut String) -> Result<(), Error> {
    out.push_str("  <ModelStructure>\n");
    let vr_at = |index: usize, section: &str| -> Result<u32, Error> {
        index
            .checked_sub(1)
            .and_then(|i| vrs.get(i).copied())
            .ok_or_else(|| format!("{section}: index {index} names no variable").into())
    };
    let unknown = |u: &Unknown, section: &str, element: &str, out: &mut String| {
        let vr = vr_at(u.index, section)?;
        let deps = match &u.dependencies {
            Dependency::All => String::new(),
            Dependency::On(list) => {
                let deps = list
                    .iter()
                    .map(|&d| vr_at(d, section).map(|vr| vr.to_string()))
                    .collect::<Result<Vec<_>, Error>>()?;
                format!(" dependencies=\"{}\"", deps.join(" "))
            }
        };
        let _ = writeln!(out, "    <{element} valueReference=\"{vr}\"{deps}/>");
        Ok::<(), Error>(())
    };
    for u in &md.outputs {
        unknown(u, "Outputs", "Output", out)?;
    }
    for u in &md.derivatives {
        unknown(u, "Derivatives", "ContinuousStateDerivative", out)?;
    }
    for u in &md.initial_unknowns {
        unknown(u, "InitialUnknowns", "InitialUnknown", out)?;
    }
    out.push_str("  </ModelStructure>\n</fmiModelDescription>\n");
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const FMI2: &str = r#"<fmiModelDescription fmiVersion="2.0" modelName="M" guid="{g}" description="a &amp; b" numberOfEventIndicators="0">
      <CoSimulation modelIdentifier="M" canGetAndSetFMUstate="true" canInterpolateInputs="false"/>
      <UnitDefinitions><Unit name="m"><BaseUnit m="1"/></Unit></UnitDefinitions>
      <LogCategories><Category name="logStatusError" description="errors"/></LogCategories>
      <DefaultExperiment startTime="0" stopTime="5" stepSize="0.002"/>
      <ModelVariables>
        <ScalarVariable name="u" valueReference="0" causality="input"><Real start="0" min="-1" max="1"/></ScalarVariable>
        <ScalarVariable name="n" valueReference="0" causality="parameter" variability="fixed"><Integer start="2"/></ScalarVariable>
        <ScalarVariable name="on" valueReference="0" causality="parameter" variability="fixed"><Boolean start="true"/></ScalarVariable>
        <ScalarVariable name="host" valueReference="1" causality="parameter" variability="fixed"><String start="a&lt;b"/></ScalarVariable>
        <ScalarVariable name="y" valueReference="1" causality="output"><Real unit="m"/></ScalarVariable>
      </ModelVariables>
      <ModelStructure>
        <Outputs><Unknown index="5" dependencies="1 2"/></Outputs>
        <InitialUnknowns><Unknown index="5"/></InitialUnknowns>
      </ModelStructure>
    </fmiModelDescription>"#;

    #[test]
    fn every_part_is_carried_over_with_value_references_unique_per_fmu() {
        let fmi3 = from_fmi2(FMI2).unwrap();
        let doc = roxmltree::Document::parse(&fmi3).unwrap();
        let root = doc.root_element();
        assert_eq!(root.attribute("fmiVersion"), Some("3.0"));
        assert_eq!(root.attribute("instantiationToken"), Some("{g}"));
        assert_eq!(root.attribute("description"), Some("a & b"));
        assert_eq!(root.attribute("numberOfEventIndicators"), None);
        let cs = root
            .children()
            .find(|n| n.has_tag_name("CoSimulation"))
            .unwrap();
        assert_eq!(cs.attribute("canGetAndSetFMUState"), Some("true"));
        assert_eq!(cs.attribute("canInterpolateInputs"), None);
        assert_eq!(cs.attribute("hasEventMode"), Some("false"));
        let vars: Vec<_> = root
            .descendants()
            .filter(|n| {
                n.is_element() && n.parent().is_some_and(|p| p.has_tag_name("ModelVariables"))
            })
            .map(|n| {
                (
                    n.tag_name().name().to_string(),
                    n.attribute("name").unwrap().to_string(),
                    n.attribute("valueReference")
                        .unwrap()
                        .parse::<u32>()
                        .unwrap(),
                )
            })
            .collect();
        let expect = [
            ("Float64", "time", TIME_VALUE_REFERENCE),
            ("Float64", "u", 0),
            ("Int32", "n", 10_000),
            ("Boolean", "on", 20_000),
            ("String", "host", 30_001),
            ("Float64", "y", 1),
        ];
        let got: Vec<_> = vars
            .iter()
            .map(|(e, n, v)| (e.as_str(), n.as_str(), *v))
            .collect();
        assert_eq!(got, expect);
        let host = root
            .descendants()
            .find(|n| n.attribute("name") == Some("host"))
            .unwrap();
        assert_eq!(host.attribute("start"), None);
        assert_eq!(
            host.children()
                .find(|n| n.has_tag_name("Start"))
                .unwrap()
                .attribute("value"),
            Some("a<b")
        );
        let u = root
            .descendants()
            .find(|n| n.attribute("name") == Some("u"))
            .unwrap();
        assert_eq!(
            (u.attribute("min"), u.attribute("max")),
            (Some("-1"), Some("1"))
        );
        assert!(
            fmi3.contains(r#"<Output valueReference="1" dependencies="0 10000"/>"#),
            "{fmi3}"
        );
        assert!(
            fmi3.contains(r#"<InitialUnknown valueReference="1"/>"#),
            "{fmi3}"
        );
        assert!(
            fmi3.contains(r#"<DefaultExperiment startTime="0" stopTime="5" stepSize="0.002"/>"#)
        );
        assert!(fmi3.contains(r#"<Unit name="m">"#) && fmi3.contains(r#"<BaseUnit m="1"/>"#));
    }

    #[test]
    fn what_the_conversion_does_not_know_is_an_error_naming_it() {
        let e =
            from_fmi2(&FMI2.replace("<Real unit=\"m\"/>", "<Real unit=\"m\" reinit=\"true\"/>"))
                .unwrap_err();
        assert!(e.message.contains("variable y: attribute reinit"), "{e}");
        let e = from_fmi2(&FMI2.replace(
            "valueReference=\"1\" causality=\"output\"",
            "valueReference=\"10000\" causality=\"output\"",
        ))
        .unwrap_err();
        assert!(
            e.message
                .contains("y: value reference 10000 is not below 10000"),
            "{e}"
        );
        let e = from_fmi2(&FMI2.replace("name=\"y\"", "name=\"time\"")).unwrap_err();
        assert!(e.message.contains("named time"), "{e}");
        let e = from_fmi2(&FMI2.replace("<LogCategories>", "<VendorAnnotations/><LogCategories>"))
            .unwrap_err();
        assert!(e.message.contains("element VendorAnnotations"), "{e}");
        assert_eq!(value_reference(VarType::Real, 9_999), Some(9_999));
        assert_eq!(value_reference(VarType::Boolean, 3), Some(20_003));
        assert_eq!(value_reference(VarType::Real, TYPE_OFFSET_STRIDE), None);
        // FMI 3.0's own types have no FMI 2.0 reference to map
        assert_eq!(value_reference(VarType::Int64, 3), None);
    }
}
