//! Turns an FMI 2.0 modelDescription.xml into Rust: the model's identity (guid, model
//! identifier, log categories), its variable table with one value-reference constant per
//! variable, and its ModelStructure, so that an FMU's code and its XML cannot drift apart.
//!
//! Three steps, each usable alone: [`parse`] reads the XML into [`ModelDescription`] (plain
//! data, by the `model-description` crate), [`check`] finds what the XSD cannot express (value references unique per type,
//! ModelStructure indices that point at the right variables, start values where FMI requires
//! them, dependencies only on knowns), [`emit`] writes the Rust module that
//! `fmi_slave::description` types describe. Project policy (which log categories a
//! project requires, a default step) is the caller's: pass it in [`Policy`].
//!
//! ```no_run
//! // build.rs of an FMU crate
//! fmi2_codegen::build_fmu_description("../../modelDescription/Foo.xml",
//!     &fmi2_codegen::Policy::default());
//! ```

#![deny(missing_docs)]

mod check;
mod emit;

pub use check::check;
pub use emit::emit;
pub use model_description::{Dependency, ModelDescription, Unknown, Variable};

/// Reads a model description (the project's one reader, `model_description::parse`).
pub fn parse(text: &str) -> Result<ModelDescription, String> {
    model_description::parse(text).map_err(|e| e.message)
}

use std::path::Path;

/// What a project requires of every model description beyond FMI 2.0 itself.
#[derive(Clone, Debug, Default)]
pub struct Policy {
    /// Log categories every model must declare (the layer logs in them).
    pub required_log_categories: Vec<String>,
}

/// The categories fmi-slave logs in (errors, warnings, the call trace): every model served by
/// the layer declares them.
pub const SLAVE_LAYER_LOG_CATEGORIES: [&str; 3] =
    ["logStatusError", "logStatusWarning", "logCalls"];

impl Policy {
    /// The policy of a model served by fmi-slave: the layer's log categories, and `own`, the
    /// categories the model itself logs in.
    pub fn slave_layer(own: &[&str]) -> Policy {
        Policy {
            required_log_categories: SLAVE_LAYER_LOG_CATEGORIES
                .iter()
                .chain(own)
                .map(|c| c.to_string())
                .collect(),
        }
    }
}

/// parse + check + emit of one file; the error names the file.
pub fn generate_file(path: &Path, policy: &Policy) -> Result<String, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let md = parse(&text).map_err(|e| format!("{}: {e}", path.display()))?;
    check(&md, policy).map_err(|e| format!("{}: {e}", path.display()))?;
    emit(&md).map_err(|e| format!("{}: {e}", path.display()))
}

/// For an FMU crate's build.rs: generates the module for `xml` (relative to the crate) into
/// `$OUT_DIR/model_description.rs` (include it with
/// `include!(concat!(env!("OUT_DIR"), "/model_description.rs"))`) and tells cargo to rerun when
/// the XML changes. Panics with the file's name and the reason when the XML is inconsistent,
/// which is how a build script fails.
pub fn build_fmu_description(xml: &str, policy: &Policy) {
    let path = Path::new(xml);
    println!("cargo::rerun-if-changed={}", path.display());
    let code = generate_file(path, policy).unwrap_or_else(|e| panic!("{e}"));
    let out = std::env::var("OUT_DIR").expect("OUT_DIR is set by cargo for build scripts");
    let file = Path::new(&out).join("model_description.rs");
    std::fs::write(&file, code).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
}

/// `FooBar` -> `foo_bar`: the module and file name of a model.
pub fn snake(s: &str) -> String {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn snake_case_of_model_names() {
        assert_eq!(snake("RigidFlexibleArm"), "rigid_flexible_arm");
        assert_eq!(snake("IFNTSMC"), "ifntsmc");
        assert_eq!(snake("RigProxy"), "rig_proxy");
    }
}
