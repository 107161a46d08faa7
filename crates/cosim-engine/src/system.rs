//! A system ready to run: the SSP description resolved against its FMUs (every component
//! loaded, every connector, connection and parameter checked) and the propagation order of the
//! feedthrough graph.

use crate::description::{VarType, Variable};
use crate::fmu::Fmu;
use crate::ssp::{ConnectorKind, SystemSpec, Value, read_ssv};
use anyhow::{Context, Result, bail};
use std::collections::HashMap;
use std::path::Path;

/// A value set on a variable before initialisation.
#[derive(Clone, Debug)]
pub struct Parameter {
    /// The variable (a parameter or an input).
    pub variable: Variable,
    /// The value, of the variable's type.
    pub value: Value,
    /// Where it comes from: `file:line` of an .ssv, or what the caller named.
    pub origin: String,
}

/// One FMU of a system.
#[derive(Debug)]
pub struct Component {
    /// The component's name in the SSD (also the FMU instance's name).
    pub name: String,
    /// The loaded FMU.
    pub fmu: Fmu,
    /// Values to set before initialisation, in order (later ones win).
    pub parameters: Vec<Parameter>,
}

/// One connection: a source output feeding a target input.
#[derive(Clone, Debug)]
pub struct Link {
    /// The source: (component index, output value reference).
    pub from: (usize, u32),
    /// The target: (component index, input value reference).
    pub to: (usize, u32),
    /// The type both ends share.
    pub ty: VarType,
    /// `a.x -> b.y`, for errors.
    pub label: String,
}

/// A system ready to run.
#[derive(Debug)]
pub struct System {
    /// The system description as read.
    pub spec: SystemSpec,
    /// Its components, in the SSD's order.
    pub components: Vec<Component>,
    /// Links in the order that respects direct feedthrough: every input is set only after
    /// every input its source output depends on.
    pub links: Vec<Link>,
    /// Tells this system's variable handles from another's.
    pub(crate) id: u64,
}

/// The next system's id.
static NEXT_SYSTEM: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);

pub(crate) fn next_system_id() -> u64 {
    NEXT_SYSTEM.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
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

/// `component.variable=value` read against `system`: the component's index and the parameter.
pub(crate) fn parse_setting(
    system: &System,
    item: &str,
    origin: &str,
) -> crate::Result<(usize, Parameter)> {
    let bad = |m: String| crate::Error::Variable(format!("{origin} {item}: {m}"));
    let (lhs, value) = item
        .split_once('=')
        .ok_or_else(|| bad("expected component.variable=value".into()))?;
    let (comp, var) = lhs
        .split_once('.')
        .ok_or_else(|| bad("expected component.variable=value".into()))?;
    let ci = system
        .component(comp)
        .ok_or_else(|| bad(format!("no component {comp}")))?;
    let v = system.components[ci]
        .fmu
        .description
        .variable(var)
        .ok_or_else(|| bad(format!("{comp} has no variable {var}")))?
        .clone();
    if v.causality != "parameter" {
        return Err(bad(format!(
            "{comp}.{var} is a {}, not a parameter",
            v.causality
        )));
    }
    let value = Value::parse(v.ty, value)
        .ok_or_else(|| bad(format!("{value:?} is not a {:?} value", v.ty)))?;
    Ok((
        ci,
        Parameter {
            variable: v,
            value,
            origin: origin.to_string(),
        },
    ))
}

/// Most threads that load a system's FMUs at once.
pub const LOAD_THREADS: usize = 8;

impl System {
    /// Opens and resolves the system at `path` (an .ssp, an .ssd or a folder holding
    /// SystemStructure.ssd); components and parameter files must lie inside it.
    pub fn open(path: &Path) -> crate::Result<Self> {
        System::resolve(crate::ssp::open(path)?)
    }

    /// Loads every component of `spec` and checks its connectors, connections and parameter
    /// files against the FMUs; orders the links along the feedthrough graph.
    pub fn resolve(spec: SystemSpec) -> crate::Result<Self> {
        Self::resolve_chain(spec).map_err(|e| {
            // an FMU that cannot be loaded keeps its kind, with the component named in front
            let kind = match e.root_cause().downcast_ref::<crate::Error>() {
                Some(crate::Error::Load(_)) => crate::Error::Load,
                _ => crate::Error::System,
            };
            crate::Error::from_chain(kind, e)
        })
    }

    /// A system of one FMU and nothing else: the component `name` from the .fmu at `path`,
    /// no connections, no parameter files, starting at 0.
    pub fn from_fmu(path: &Path, name: &str) -> crate::Result<Self> {
        let root = path.parent().unwrap_or(Path::new(".")).to_path_buf();
        let source = path
            .file_name()
            .map(|f| f.to_string_lossy().into_owned())
            .ok_or_else(|| crate::Error::Load(format!("{}: not a file name", path.display())))?;
        let spec = SystemSpec {
            name: name.to_string(),
            ssd_path: path.to_path_buf(),
            root,
            components: vec![crate::ssp::ComponentSpec {
                name: name.to_string(),
                source,
                connectors: Vec::new(),
                parameter_sources: Vec::new(),
                line: 0,
            }],
            connections: Vec::new(),
            system_parameter_sources: Vec::new(),
            start_time: 0.0,
            stop_time: None,
            step_size: None,
            algorithm: None,
            _unpacked: None,
        };
        System::resolve(spec)
    }

    /// The component named `name`: its index.
    pub fn component(&self, name: &str) -> Option<usize> {
        self.components.iter().position(|c| c.name == name)
    }

    /// A handle of the variable `component.variable` of type `T` (`f64` Real, `i32` Integer,
    /// `bool` Boolean, `String` String), resolved once: an error names the variable, a missing
    /// component, or the type it has.
    pub fn var<T: crate::Kind>(&self, name: &str) -> crate::Result<crate::Var<T>> {
        let (ci, v) = self.variable(name)?;
        crate::Var::new(self.id, ci, v, name)
    }

    /// `component.variable`: the component's index and the variable.
    pub fn variable(&self, name: &str) -> crate::Result<(usize, &Variable)> {
        let (comp, var) = name.split_once('.').ok_or_else(|| {
            crate::Error::Variable(format!("variable {name:?}: write component.variable"))
        })?;
        let ci = self.component(comp).ok_or_else(|| {
            crate::Error::Variable(format!("variable {name}: no component {comp}"))
        })?;
        let v = self.components[ci]
            .fmu
            .description
            .variable(var)
            .ok_or_else(|| {
                crate::Error::Variable(format!("variable {name}: {comp} has no variable {var}"))
            })?;
        Ok((ci, v))
    }

    /// Sets a parameter from text, after the system's parameter files:
    /// `component.variable=value`. The variable must be a parameter and the value must parse
    /// as its type (Real, Integer, Boolean as true/false/1/0, String as is). `origin` names
    /// the setting in later errors (e.g. `--set`).
    pub fn set_parameter_text(&mut self, item: &str, origin: &str) -> crate::Result<()> {
        let (ci, p) = parse_setting(self, item, origin)?;
        self.components[ci].parameters.push(p);
        Ok(())
    }

    fn resolve_chain(spec: SystemSpec) -> Result<Self> {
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
        let loaded = crate::parallel::par_map(&paths, cores.min(LOAD_THREADS), |p| Fmu::load(p));
        let mut components = Vec::new();
        for (c, fmu) in spec.components.iter().zip(loaded) {
            let fmu = fmu.with_context(|| format!("{f}:{}: component {}", c.line, c.name))?;
            for k in &c.connectors {
                let Some(v) = fmu.description.variable(&k.name) else {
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
            let end = |element: &str, connector: &str, role: &str| -> Result<(usize, Variable)> {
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
                let Some(v) = components[ci].fmu.description.variable(connector) else {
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
                let Some(v) = components[*ci].fmu.description.variable(&p.name) else {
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
                components[*ci].parameters.push(Parameter {
                    variable: var,
                    value: p.value.clone(),
                    origin: at,
                });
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
            id: next_system_id(),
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
            .description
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
                if components[c].fmu.description.depends_on(&out, &input) {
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
