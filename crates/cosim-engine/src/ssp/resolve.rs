//! An SSP system description resolved into a [`System`] through [`SystemBuilder`]: what only
//! SSP has is checked here (component sources inside the system, the SSD's declared
//! connectors, .ssv files and their unused entries); connections, parameters, types, units and
//! the feedthrough order are the builder's checks, with the SSD's file and line in front.

use crate::Causality;
use crate::builder::SystemBuilder;
use crate::description::VarType;
use crate::fmu::Fmu;
use crate::ssp::{ConnectorKind, ParameterValue, SystemSpec, read_ssv};
use crate::system::{Experiment, LOAD_THREADS, System};
use crate::{Error, Result};
use std::collections::HashMap;
use std::sync::Arc;

/// Whether a connector's declared type names the variable's: SSP 1.0's Real, Integer,
/// Boolean, String, Enumeration (an FMI 2.0 one is an Integer, an FMI 3.0 one an Int64) and
/// Binary, and the FMI 3.0 type names (Float64, Float32, Int8, ... UInt64) SSP 2.0 adds.
fn ssd_type_matches(declared: &str, ty: VarType) -> bool {
    match declared {
        "Enumeration" => matches!(ty, VarType::Integer | VarType::Int64),
        other => VarType::from_any_name(other) == Some(ty),
    }
}

fn kind_matches(kind: ConnectorKind, causality: Causality) -> bool {
    matches!(
        (kind, causality),
        (ConnectorKind::Input, Causality::Input)
            | (ConnectorKind::Output, Causality::Output)
            | (ConnectorKind::Parameter, Causality::Parameter)
            | (
                ConnectorKind::CalculatedParameter,
                Causality::CalculatedParameter
            )
            | (ConnectorKind::Other, _)
    )
}

/// Loads every FMU of `paths` on at most `threads` threads (consecutive runs of the paths per
/// thread), the results in the paths' order.
fn load_all(paths: &[std::path::PathBuf], threads: usize) -> Vec<Result<Fmu>> {
    let per_thread = paths.len().div_ceil(threads.max(1)).max(1);
    std::thread::scope(|s| {
        let runs: Vec<_> = paths
            .chunks(per_thread)
            .map(|run| s.spawn(move || run.iter().map(|p| Fmu::load(p)).collect::<Vec<_>>()))
            .collect();
        runs.into_iter()
            .flat_map(|h| h.join().unwrap_or_else(|p| std::panic::resume_unwind(p)))
            .collect()
    })
}

/// The system `spec` describes (module documentation).
pub(crate) fn resolve(spec: SystemSpec) -> Result<System> {
    let f = spec.ssd_path.display().to_string();
    let bad = |m: String| Error::System(m);
    let mut paths = Vec::with_capacity(spec.components.len());
    for c in &spec.components {
        let rel = c.source.trim_start_matches("./");
        let path = spec.root.join(rel);
        if !path.is_file() {
            return Err(bad(format!(
                "{f}:{}: component {}: FMU {} not found (dangling path, resolved to {})",
                c.line,
                c.name,
                c.source,
                path.display()
            )));
        }
        paths.push(path);
    }
    // Unpacking (inflating the binaries) and loading dominate opening a system: one
    // component per core at a time; the first error in component order is reported.
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let loaded = load_all(&paths, cores.min(LOAD_THREADS));
    let mut b = SystemBuilder::new(&spec.name);
    b.source(&spec.ssd_path);
    for (c, fmu) in spec.components.iter().zip(loaded) {
        let fmu = fmu.map_err(|e| e.context(format!("{f}:{}: component {}", c.line, c.name)))?;
        check_connectors(&f, c, &fmu)?;
        b.add_model(&c.name, Arc::new(fmu))
            .map_err(|e| e.context(format!("{f}:{}", c.line)))?;
    }

    connect(&mut b, &spec, &f)?;
    bind_parameters(&mut b, &spec)?;
    b.experiment(Experiment {
        start_time: spec.start_time,
        stop_time: spec.stop_time,
        step_size: spec.step_size,
        algorithm: spec.algorithm.clone(),
    });
    b.build().map_err(|e| match e {
        // an algebraic loop or a bad experiment: the SSD is the place to look
        Error::System(m) => Error::System(format!("{f}: {m}")),
        other => other,
    })
}

/// A component's declared connectors against its FMU's variables: each must exist, with a
/// matching causality, type and unit.
fn check_connectors(f: &str, c: &super::ComponentSpec, fmu: &Fmu) -> Result<()> {
    let bad = |m: String| Error::System(m);
    for k in &c.connectors {
        let Some(v) = fmu.description.variable(&k.name) else {
            return Err(bad(format!(
                "{f}: component {}: connector {} is not a variable of {}",
                c.name, k.name, c.source
            )));
        };
        if !kind_matches(k.kind, v.causality) {
            return Err(bad(format!(
                "{f}: component {}: connector {} is declared {:?} but the FMU variable has causality {}",
                c.name, k.name, k.kind, v.causality
            )));
        }
        if let Some(t) = &k.ty
            && !ssd_type_matches(t, v.ty)
        {
            return Err(bad(format!(
                "{f}: component {}: type mismatch at connector {}: the SSD declares {t}, the FMU has {}",
                c.name,
                k.name,
                v.ty.name()
            )));
        }
        if let (Some(a), Some(u)) = (&k.unit, &v.unit)
            && a != u
        {
            return Err(bad(format!(
                "{f}: component {}: unit mismatch at connector {}: the SSD declares {a}, the FMU has {u}",
                c.name, k.name
            )));
        }
    }
    Ok(())
}

/// The system's connections, each end a known component (and, where the component declares
/// connectors, one of them).
fn connect(b: &mut SystemBuilder, spec: &SystemSpec, f: &str) -> Result<()> {
    let bad = |m: String| Error::System(m);
    for conn in &spec.connections {
        let at = format!("{f}:{}", conn.line);
        let end = |element: &str, connector: &str, role: &str| -> Result<usize> {
            let Some(ci) = b.index(element) else {
                return Err(bad(format!(
                    "{at}: connection {role} {element}.{connector}: unknown component {element}"
                )));
            };
            let declared = &spec.components[ci].connectors;
            if !declared.is_empty() && !declared.iter().any(|k| k.name == connector) {
                return Err(bad(format!(
                    "{at}: connection {role}: unknown connector {element}.{connector} (not among the component's Connectors)"
                )));
            }
            Ok(ci)
        };
        let si = end(&conn.start_element, &conn.start_connector, "start")?;
        let ei = end(&conn.end_element, &conn.end_connector, "end")?;
        b.connect_at(
            &at,
            &format!("line {}", conn.line),
            (si, &conn.start_connector),
            (ei, &conn.end_connector),
        )?;
    }
    Ok(())
}

/// The parameters: the system's .ssv files apply to every component, a component's to it; a
/// parameter that matches no variable of a component it is bound to is an error.
fn bind_parameters(b: &mut SystemBuilder, spec: &SystemSpec) -> Result<()> {
    let bad = |m: String| Error::System(m);
    let mut sources: Vec<(usize, String)> = Vec::new();
    for (ci, c) in spec.components.iter().enumerate() {
        for s in &spec.system_parameter_sources {
            sources.push((ci, s.clone()));
        }
        for s in &c.parameter_sources {
            sources.push((ci, s.clone()));
        }
    }
    let mut files: HashMap<String, Vec<ParameterValue>> = HashMap::new();
    let mut used: HashMap<(String, String), (bool, Vec<String>)> = HashMap::new();
    for (ci, src) in &sources {
        if !files.contains_key(src) {
            let path = spec.root.join(src.trim_start_matches("./"));
            files.insert(src.clone(), read_ssv(&path, src)?);
        }
        for p in &files[src] {
            let component = b.components()[*ci].name.clone();
            let entry = used
                .entry((src.clone(), p.name.clone()))
                .or_insert((false, Vec::new()));
            entry.1.push(component);
            let at = format!("{}:{}", p.file, p.line);
            if b.push_parameter(
                *ci,
                &p.name,
                &p.name,
                p.value.clone(),
                p.unit.as_deref(),
                &at,
            )? {
                entry.0 = true;
            }
        }
    }
    let mut unused: Vec<String> = used
        .iter()
        .filter(|(_, (hit, _))| !hit)
        .map(|((file, name), (_, comps))| {
            format!("{name} in {file} (bound to {})", comps.join(", "))
        })
        .collect();
    unused.sort();
    if !unused.is_empty() {
        return Err(bad(format!(
            "parameters that match no variable of the components they are bound to: {}",
            unused.join("; ")
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_declared_connector_type_names_ssp_1_and_fmi_3_types() {
        assert!(ssd_type_matches("Real", VarType::Real));
        assert!(ssd_type_matches("Float64", VarType::Real));
        assert!(ssd_type_matches("Float32", VarType::Float32));
        assert!(!ssd_type_matches("Real", VarType::Float32));
        assert!(ssd_type_matches("Integer", VarType::Integer));
        assert!(ssd_type_matches("Int32", VarType::Integer));
        assert!(!ssd_type_matches("Integer", VarType::Int64));
        assert!(ssd_type_matches("Enumeration", VarType::Integer));
        assert!(ssd_type_matches("Enumeration", VarType::Int64));
        assert!(ssd_type_matches("UInt64", VarType::UInt64));
        assert!(ssd_type_matches("Binary", VarType::Binary));
        assert!(!ssd_type_matches("Clock", VarType::Boolean));
    }
}
