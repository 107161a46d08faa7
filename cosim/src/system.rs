//! A system ready to run: the SSP description resolved against its FMUs (every component
//! loaded, every connector, connection and parameter checked) and the propagation order of the
//! feedthrough graph.

use crate::fmu_loader::LoadedFmu;
use crate::model_info::{VarInfo, VarType};
use crate::ssp::{ConnectorKind, SystemSpec, Value, read_ssv};
use anyhow::{Result, bail};
use std::collections::HashMap;

pub struct Component {
    pub name: String,
    pub fmu: LoadedFmu,
    /// Parameter values to set before initialisation: (variable, value, "file:line").
    pub parameters: Vec<(VarInfo, Value, String)>,
}

/// One connection: a source output feeding a target input.
#[derive(Clone, Debug)]
pub struct Link {
    pub from: (usize, u32),
    pub to: (usize, u32),
    pub ty: VarType,
    pub label: String,
}

pub struct System {
    pub spec: SystemSpec,
    pub components: Vec<Component>,
    /// Links in the order that respects direct feedthrough (Gauss-Seidel propagation).
    pub links: Vec<Link>,
}

fn ssd_type_matches(declared: &str, ty: VarType) -> bool {
    matches!(
        (declared, ty),
        ("Real", VarType::Real)
            | ("Integer", VarType::Integer)
            | ("Enumeration", VarType::Integer)
            | ("Boolean", VarType::Boolean)
            | ("String", VarType::String)
    )
}

fn kind_matches(kind: ConnectorKind, causality: &str) -> bool {
    matches!(
        (kind, causality),
        (ConnectorKind::Input, "input")
            | (ConnectorKind::Output, "output")
            | (ConnectorKind::Parameter, "parameter")
            | (ConnectorKind::CalculatedParameter, "calculatedParameter")
            | (ConnectorKind::Other, _)
    )
}

/// Most threads that load a system's FMUs at once.
pub const LOAD_THREADS: usize = 8;

impl System {
    pub fn resolve(spec: SystemSpec) -> Result<Self> {
        let f = spec.ssd_path.display().to_string();
        let mut paths = Vec::with_capacity(spec.components.len());
        for c in &spec.components {
            let rel = c.source.trim_start_matches("./");
            let path = spec.root.join(rel);
            if !path.is_file() {
                bail!(
                    "{f}:{}: component {}: FMU {} not found (dangling path, resolved to {})",
                    c.line,
                    c.name,
                    c.source,
                    path.display()
                );
            }
            paths.push(path);
        }
        // Unpacking (inflating the binaries) and loading dominate opening a system: one
        // component per core at a time; the first error in component order is reported.
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        let loaded =
            crate::parallel::par_map(&paths, cores.min(LOAD_THREADS), |p| LoadedFmu::load(p));
        let mut components = Vec::new();
        for (c, fmu) in spec.components.iter().zip(loaded) {
            let fmu =
                fmu.map_err(|e| e.context(format!("{f}:{}: component {}", c.line, c.name)))?;
            for k in &c.connectors {
                let Some(v) = fmu.info.variable(&k.name) else {
                    bail!(
                        "{f}: component {}: connector {} is not a variable of {}",
                        c.name,
                        k.name,
                        c.source
                    );
                };
                if !kind_matches(k.kind, &v.causality) {
                    bail!(
                        "{f}: component {}: connector {} is declared {:?} but the FMU variable has causality {}",
                        c.name,
                        k.name,
                        k.kind,
                        v.causality
                    );
                }
                if let Some(t) = &k.ty
                    && !ssd_type_matches(t, v.ty)
                {
                    bail!(
                        "{f}: component {}: type mismatch at connector {}: the SSD declares {t}, the FMU has {}",
                        c.name,
                        k.name,
                        v.ty.name()
                    );
                }
                if let (Some(a), Some(b)) = (&k.unit, &v.unit)
                    && a != b
                {
                    bail!(
                        "{f}: component {}: unit mismatch at connector {}: the SSD declares {a}, the FMU has {b}",
                        c.name,
                        k.name
                    );
                }
            }
            components.push(Component {
                name: c.name.clone(),
                fmu,
                parameters: Vec::new(),
            });
        }
        let index: HashMap<&str, usize> = spec
            .components
            .iter()
            .enumerate()
            .map(|(i, c)| (c.name.as_str(), i))
            .collect();

        // Connections.
        let mut links = Vec::new();
        let mut fed: HashMap<(usize, String), u32> = HashMap::new();
        for conn in &spec.connections {
            let at = format!("{f}:{}", conn.line);
            let end = |element: &str, connector: &str, role: &str| -> Result<(usize, VarInfo)> {
                let Some(&ci) = index.get(element) else {
                    bail!(
                        "{at}: connection {role} {element}.{connector}: unknown component {element}"
                    );
                };
                let declared = &spec.components[ci].connectors;
                if !declared.is_empty() && !declared.iter().any(|k| k.name == connector) {
                    bail!(
                        "{at}: connection {role}: unknown connector {element}.{connector} (not among the component's Connectors)"
                    );
                }
                let Some(v) = components[ci].fmu.info.variable(connector) else {
                    bail!(
                        "{at}: connection {role}: unknown connector {element}.{connector} (no such variable in the FMU)"
                    );
                };
                Ok((ci, v.clone()))
            };
            let (si, sv) = end(&conn.start_element, &conn.start_connector, "start")?;
            let (ei, ev) = end(&conn.end_element, &conn.end_connector, "end")?;
            let label = format!(
                "{}.{} -> {}.{}",
                conn.start_element, conn.start_connector, conn.end_element, conn.end_connector
            );
            if sv.causality != "output" {
                bail!(
                    "{at}: connection {label}: the start connector has causality {}, not output",
                    sv.causality
                );
            }
            if ev.causality != "input" {
                bail!(
                    "{at}: connection {label}: the end connector has causality {}, not input",
                    ev.causality
                );
            }
            if sv.ty != ev.ty {
                bail!(
                    "{at}: connection {label}: type mismatch ({} to {})",
                    sv.ty.name(),
                    ev.ty.name()
                );
            }
            if let (Some(a), Some(b)) = (&sv.unit, &ev.unit)
                && a != b
            {
                bail!("{at}: connection {label}: unit mismatch ({a} to {b})");
            }
            if let Some(prev) = fed.insert((ei, ev.name.clone()), conn.line) {
                bail!(
                    "{at}: input {}.{} is fed twice (also by the connection at line {prev})",
                    conn.end_element,
                    conn.end_connector
                );
            }
            links.push(Link {
                from: (si, sv.vr),
                to: (ei, ev.vr),
                ty: sv.ty,
                label,
            });
        }

        // Parameters.
        let mut sources: Vec<(usize, String)> = Vec::new();
        for (ci, c) in spec.components.iter().enumerate() {
            for s in &spec.system_parameter_sources {
                sources.push((ci, s.clone()));
            }
            for s in &c.parameter_sources {
                sources.push((ci, s.clone()));
            }
        }
        let mut files: HashMap<String, Vec<crate::ssp::ParameterValue>> = HashMap::new();
        let mut used: HashMap<(String, String), (bool, Vec<String>)> = HashMap::new();
        for (ci, src) in &sources {
            if !files.contains_key(src) {
                let path = spec.root.join(src.trim_start_matches("./"));
                files.insert(src.clone(), read_ssv(&path, src)?);
            }
            for p in &files[src] {
                let entry = used
                    .entry((src.clone(), p.name.clone()))
                    .or_insert((false, Vec::new()));
                entry.1.push(components[*ci].name.clone());
                let Some(v) = components[*ci].fmu.info.variable(&p.name) else {
                    continue;
                };
                let at = format!("{}:{}", p.file, p.line);
                if !(v.causality == "parameter" || v.causality == "input") {
                    bail!(
                        "{at}: parameter {} targets {}.{}, which has causality {}",
                        p.name,
                        components[*ci].name,
                        v.name,
                        v.causality
                    );
                }
                let ok = matches!(
                    (&p.value, v.ty),
                    (Value::Real(_), VarType::Real)
                        | (Value::Integer(_), VarType::Integer)
                        | (Value::Boolean(_), VarType::Boolean)
                        | (Value::String(_), VarType::String)
                );
                if !ok {
                    bail!(
                        "{at}: parameter {}: type mismatch with {}.{} ({})",
                        p.name,
                        components[*ci].name,
                        v.name,
                        v.ty.name()
                    );
                }
                if let (Some(a), Some(b)) = (&p.unit, &v.unit)
                    && a != b
                {
                    bail!(
                        "{at}: parameter {}: unit mismatch with {}.{} ({a} vs {b})",
                        p.name,
                        components[*ci].name,
                        v.name
                    );
                }
                entry.0 = true;
                let var = v.clone();
                components[*ci].parameters.push((var, p.value.clone(), at));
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
            bail!(
                "parameters that match no variable of the components they are bound to: {}",
                unused.join("; ")
            );
        }

        let links = feedthrough_order(&components, links)?;
        Ok(System {
            spec,
            components,
            links,
        })
    }
}

/// Orders the links so that every input is set only after every input its source output
/// depends on (direct feedthrough, ModelStructure/Outputs): a topological sort of the
/// variable graph. A cycle is an algebraic loop, reported with its path.
fn feedthrough_order(components: &[Component], links: Vec<Link>) -> Result<Vec<Link>> {
    // Link j must come after link i if link i's target input feeds (through feedthrough) the
    // output that is link j's source.
    let n = links.len();
    let name_of = |c: usize, vr: u32, want: &str| {
        components[c]
            .fmu
            .info
            .variables
            .iter()
            .find(|v| v.vr == vr && v.causality == want)
            .map(|v| v.name.clone())
            .unwrap_or_default()
    };
    let mut after: Vec<Vec<usize>> = vec![Vec::new(); n];
    for (j, lj) in links.iter().enumerate() {
        let (c, out_vr) = lj.from;
        let out = name_of(c, out_vr, "output");
        for (i, li) in links.iter().enumerate() {
            if li.to.0 == c {
                let input = name_of(c, li.to.1, "input");
                if components[c].fmu.info.depends_on(&out, &input) {
                    after[j].push(i);
                }
            }
        }
    }
    // Depth-first topological sort with cycle detection.
    let mut state = vec![0u8; n];
    let mut order = Vec::with_capacity(n);
    let mut stack: Vec<usize> = Vec::new();
    fn visit(
        j: usize,
        after: &[Vec<usize>],
        state: &mut [u8],
        order: &mut Vec<usize>,
        stack: &mut Vec<usize>,
        links: &[Link],
    ) -> Result<()> {
        match state[j] {
            2 => return Ok(()),
            1 => {
                let start = stack.iter().position(|&k| k == j).unwrap_or(0);
                let path: Vec<&str> = stack[start..]
                    .iter()
                    .map(|&k| links[k].label.as_str())
                    .collect();
                bail!(
                    "algebraic loop through direct feedthrough: {} -> (back to {})",
                    path.join(" -> "),
                    links[j].label
                );
            }
            _ => {}
        }
        state[j] = 1;
        stack.push(j);
        for &i in &after[j] {
            visit(i, after, state, order, stack, links)?;
        }
        stack.pop();
        state[j] = 2;
        order.push(j);
        Ok(())
    }
    for j in 0..n {
        visit(j, &after, &mut state, &mut order, &mut stack, &links)?;
    }
    Ok(order.into_iter().map(|j| links[j].clone()).collect())
}
