//! Turns every `modelDescription/*.xml` into a Rust module with the model's identity (guid,
//! model identifier, log categories), its variable table and one value-reference constant per
//! variable, so the code and the XML cannot drift apart. The generated file for
//! `modelDescription/Foo.xml` is `$OUT_DIR/model_description_foo.rs`; `src/generated.rs`
//! includes it. The checks here are the ones a schema cannot express (value references unique
//! per type, ModelStructure indices that point at the right variables, start values where FMI
//! requires them); the XSD itself is checked by fmpy in tests/fmpy.

use std::collections::{BTreeMap, HashSet};
use std::fmt::Write as _;
use std::path::Path;

fn main() {
    generate_fmi2_bindings();
    let dir = Path::new("modelDescription");
    println!("cargo::rerun-if-changed=modelDescription");
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .expect("modelDescription/ must exist")
        .map(|e| e.expect("readable directory entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "xml"))
        .collect();
    entries.sort();
    let out_dir = std::env::var("OUT_DIR").expect("OUT_DIR is set by cargo");
    for path in entries {
        println!("cargo::rerun-if-changed={}", path.display());
        let text = std::fs::read_to_string(&path).expect("readable XML");
        let code = match generate(&text) {
            Ok(code) => code,
            Err(e) => panic!("{}: {e}", path.display()),
        };
        let stem = path.file_stem().unwrap().to_string_lossy();
        let file = Path::new(&out_dir).join(format!("model_description_{}.rs", snake(&stem)));
        std::fs::write(file, code).expect("writable OUT_DIR");
    }
}

/// Rust types of the official FMI 2.0.4 headers (src/fmi2/headers, BSD-2-Clause, Modelica
/// Association), by bindgen: the fmi2*TYPE function typedefs that export.rs asserts every entry
/// point against, and the status, type and callback definitions. Only the typedef header is
/// bound, so no C function is declared or linked. (The fmi-sys crate binds the same headers but
/// also exports a `callback_log` symbol from any cdylib linking it, so an FMU must not.)
fn generate_fmi2_bindings() {
    let header = "src/fmi2/headers/fmi2FunctionTypes.h";
    println!("cargo::rerun-if-changed=src/fmi2/headers");
    let bindings = bindgen::Builder::default()
        .header(header)
        .clang_arg("-Isrc/fmi2/headers")
        .allowlist_type("fmi2.*")
        .allowlist_var("fmi2.*")
        .derive_default(true)
        .generate()
        .expect("bindgen of the FMI 2.0 headers (libclang must be installed)");
    let out = Path::new(&std::env::var("OUT_DIR").expect("OUT_DIR")).join("fmi2_types.rs");
    bindings.write_to_file(out).expect("writable OUT_DIR");
}

fn snake(s: &str) -> String {
    let mut out = String::new();
    for (i, ch) in s.chars().enumerate() {
        if ch.is_ascii_uppercase() {
            let prev_lower = i > 0 && s.as_bytes()[i - 1].is_ascii_lowercase();
            if prev_lower {
                out.push('_');
            }
            out.push(ch.to_ascii_lowercase());
        } else {
            out.push(ch);
        }
    }
    out
}

fn const_name(var: &str) -> String {
    var.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_uppercase()
            } else {
                '_'
            }
        })
        .collect()
}

struct Var {
    name: String,
    vr: u32,
    ty: &'static str,
    causality: String,
    variability: String,
    initial: String,
    start: Option<String>,
    min: Option<String>,
    max: Option<String>,
    description: String,
}

fn default_initial(causality: &str, variability: &str) -> &'static str {
    // FMI 2.0 section 2.2.7, table of default `initial` values.
    match (causality, variability) {
        ("parameter", _) | ("input", _) => "exact",
        ("calculatedParameter", _) => "calculated",
        (_, "constant") => "exact",
        ("output", _) | ("local", _) => "calculated",
        _ => "none",
    }
}

fn generate(text: &str) -> Result<String, String> {
    let doc = roxmltree::Document::parse(text).map_err(|e| format!("XML parse error: {e}"))?;
    let root = doc.root_element();
    if root.tag_name().name() != "fmiModelDescription" {
        return Err("root element must be fmiModelDescription".into());
    }
    if root.attribute("fmiVersion") != Some("2.0") {
        return Err("fmiVersion must be 2.0".into());
    }
    let guid = root.attribute("guid").ok_or("missing guid")?;
    let model_name = root.attribute("modelName").ok_or("missing modelName")?;
    let cs = root
        .children()
        .find(|n| n.has_tag_name("CoSimulation"))
        .ok_or("missing CoSimulation element")?;
    let model_identifier = cs
        .attribute("modelIdentifier")
        .ok_or("missing modelIdentifier")?;
    let categories: Vec<String> = root
        .children()
        .filter(|n| n.has_tag_name("LogCategories"))
        .flat_map(|n| n.children().filter(|c| c.has_tag_name("Category")))
        .map(|c| c.attribute("name").unwrap_or_default().to_string())
        .collect();
    for required in ["logStatusError", "logStatusWarning", "logCalls"] {
        if !categories.iter().any(|c| c == required) {
            return Err(format!("LogCategories must declare {required}"));
        }
    }
    let step_size = root
        .children()
        .find(|n| n.has_tag_name("DefaultExperiment"))
        .and_then(|n| n.attribute("stepSize"))
        .unwrap_or("0.002")
        .to_string();

    let model_vars = root
        .children()
        .find(|n| n.has_tag_name("ModelVariables"))
        .ok_or("missing ModelVariables")?;
    let mut vars = Vec::new();
    for sv in model_vars
        .children()
        .filter(|n| n.has_tag_name("ScalarVariable"))
    {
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
        let ty = match tnode.tag_name().name() {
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
        let start = tnode.attribute("start").map(str::to_string);
        let (mut min, mut max) = (
            tnode.attribute("min").map(str::to_string),
            tnode.attribute("max").map(str::to_string),
        );
        if tnode.tag_name().name() == "Enumeration" {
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
            let (lo, hi) = (
                items
                    .iter()
                    .min()
                    .ok_or(format!("{name}: type {declared} has no items"))?,
                items.iter().max().unwrap(),
            );
            if (*hi - *lo + 1) as usize != items.len() {
                return Err(format!(
                    "{name}: the items of {declared} must be contiguous values"
                ));
            }
            min = min.or(Some(lo.to_string()));
            max = max.or(Some(hi.to_string()));
        }
        if (initial == "exact" || initial == "approx" || causality == "input") && start.is_none() {
            return Err(format!(
                "{name}: initial={initial} (causality {causality}) needs a start value"
            ));
        }
        vars.push(Var {
            name,
            vr,
            ty,
            causality,
            variability,
            initial,
            start,
            min,
            max,
            description: sv.attribute("description").unwrap_or("").to_string(),
        });
    }

    let mut seen_names = HashSet::new();
    let mut seen_vr = HashSet::new();
    for v in &vars {
        if !seen_names.insert(v.name.clone()) {
            return Err(format!("variable name {} is not unique", v.name));
        }
        if !seen_vr.insert((v.ty, v.vr)) {
            return Err(format!(
                "{}: value reference {} is used twice for type {}",
                v.name, v.vr, v.ty
            ));
        }
    }

    // ModelStructure: every output listed once, indices in range and pointing at outputs.
    let structure = root
        .children()
        .find(|n| n.has_tag_name("ModelStructure"))
        .ok_or("missing ModelStructure")?;
    let listed = |section: &str| -> Vec<usize> {
        structure
            .children()
            .filter(|n| n.has_tag_name(section))
            .flat_map(|n| n.children().filter(|c| c.has_tag_name("Unknown")))
            .filter_map(|u| u.attribute("index").and_then(|i| i.parse().ok()))
            .collect()
    };
    let outputs: Vec<usize> = listed("Outputs");
    let expected: Vec<usize> = vars
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == "output")
        .map(|(i, _)| i + 1)
        .collect();
    if outputs != expected {
        return Err(format!(
            "ModelStructure/Outputs lists indices {outputs:?}, the outputs are at {expected:?}"
        ));
    }
    let initial_unknowns: Vec<usize> = listed("InitialUnknowns");
    let expected_iu: Vec<usize> = vars
        .iter()
        .enumerate()
        .filter(|(_, v)| {
            (v.causality == "output" && (v.initial == "calculated" || v.initial == "approx"))
                || v.causality == "calculatedParameter"
        })
        .map(|(i, _)| i + 1)
        .collect();
    if initial_unknowns != expected_iu {
        return Err(format!(
            "ModelStructure/InitialUnknowns lists indices {initial_unknowns:?}, expected {expected_iu:?}"
        ));
    }

    let mut code = String::new();
    writeln!(
        code,
        "// @generated by build.rs from modelDescription/{model_name}.xml; do not edit."
    )
    .unwrap();
    writeln!(code, "use crate::fmi2::description::*;").unwrap();
    writeln!(code, "pub const GUID: &str = {guid:?};").unwrap();
    writeln!(code, "pub const MODEL_NAME: &str = {model_name:?};").unwrap();
    writeln!(
        code,
        "pub const MODEL_IDENTIFIER: &str = {model_identifier:?};"
    )
    .unwrap();
    writeln!(
        code,
        "pub const DEFAULT_STEP_SIZE: f64 = {};",
        float_lit(&step_size)?
    )
    .unwrap();
    writeln!(code, "pub const LOG_CATEGORIES: &[&str] = &{categories:?};").unwrap();
    writeln!(code, "pub const VARIABLES: &[Variable] = &[").unwrap();
    for v in &vars {
        let start = match (&v.start, v.ty) {
            (None, _) => "Start::None".to_string(),
            (Some(s), "Real") => format!("Start::Real({})", float_lit(s)?),
            (Some(s), "Integer") => format!(
                "Start::Integer({})",
                s.parse::<i32>()
                    .map_err(|_| format!("{}: bad Integer start", v.name))?
            ),
            (Some(s), "Boolean") => format!("Start::Boolean({})", s == "true" || s == "1"),
            (Some(s), _) => format!("Start::String({s:?})"),
        };
        let opt = |x: &Option<String>| -> Result<String, String> {
            Ok(match x {
                None => "None".into(),
                Some(s) => format!("Some({})", float_lit(s)?),
            })
        };
        writeln!(
            code,
            "    Variable {{ name: {:?}, vr: {}, ty: VarType::{}, causality: Causality::{}, variability: Variability::{}, initial: Initial::{}, start: {start}, min: {}, max: {}, description: {:?} }},",
            v.name,
            v.vr,
            v.ty,
            camel(&v.causality),
            camel(&v.variability),
            camel(&v.initial),
            opt(&v.min)?,
            opt(&v.max)?,
            v.description
        )
        .unwrap();
    }
    writeln!(code, "];").unwrap();

    // O(1) look-up by (type, value reference): a match per type, index into VARIABLES.
    let mut by_type: BTreeMap<&str, Vec<(u32, usize)>> = BTreeMap::new();
    for (i, v) in vars.iter().enumerate() {
        by_type.entry(v.ty).or_default().push((v.vr, i));
    }
    writeln!(
        code,
        "pub fn lookup(ty: VarType, vr: u32) -> Option<&'static Variable> {{"
    )
    .unwrap();
    writeln!(code, "    let index = match ty {{").unwrap();
    for (ty, list) in &by_type {
        writeln!(code, "        VarType::{ty} => match vr {{").unwrap();
        for (vr, i) in list {
            writeln!(code, "            {vr} => {i},").unwrap();
        }
        writeln!(code, "            _ => return None,\n        }},").unwrap();
    }
    writeln!(
        code,
        "        #[allow(unreachable_patterns)]\n        _ => return None,\n    }};"
    )
    .unwrap();
    writeln!(code, "    Some(&VARIABLES[index])\n}}").unwrap();
    writeln!(
        code,
        "pub const DESCRIPTION: ModelDescription = ModelDescription {{ guid: GUID, model_name: MODEL_NAME, model_identifier: MODEL_IDENTIFIER, log_categories: LOG_CATEGORIES, variables: VARIABLES, lookup }};"
    )
    .unwrap();

    writeln!(
        code,
        "/// Value references, one constant per variable, grouped by type."
    )
    .unwrap();
    writeln!(code, "pub mod vr {{").unwrap();
    for (ty, list) in &by_type {
        writeln!(code, "    pub mod {} {{", ty.to_lowercase()).unwrap();
        for (vr, i) in list {
            writeln!(code, "        /// {}", vars[*i].description).unwrap();
            writeln!(
                code,
                "        pub const {}: u32 = {vr};",
                const_name(&vars[*i].name)
            )
            .unwrap();
        }
        writeln!(code, "    }}").unwrap();
    }
    writeln!(code, "}}").unwrap();
    Ok(code)
}

fn float_lit(s: &str) -> Result<String, String> {
    let x: f64 = s.parse().map_err(|_| format!("not a number: {s}"))?;
    if !x.is_finite() {
        return Err(format!("not a finite number: {s}"));
    }
    Ok(format!("{x:?}_f64"))
}

fn camel(s: &str) -> String {
    let mut c = s.chars();
    match c.next() {
        Some(f) => f.to_ascii_uppercase().to_string() + c.as_str(),
        None => String::new(),
    }
}
