//! SSP 1.0 system descriptions (SSP 1.0, Modelica Association): an `.ssp` archive or a directory with
//! SystemStructure.ssd, components referencing `.fmu` files, connections, parameter bindings
//! to `.ssv` files, DefaultExperiment. Errors name the file, the element (with its line) and
//! the connector at fault.
//!
//! Supported subset: one flat system of FMU components; connectors of type Real, Integer,
//! Boolean; parameter bindings on the system or on a component, each naming an .ssv file whose
//! parameters are matched by variable name (a binding on the system applies to every
//! component; a parameter no bound component has is an error). The communication step and the
//! algorithm come from the annotation `org.cosim-engine.stepping` of DefaultExperiment
//! (`<engine:Stepping xmlns:engine="urn:cosim-engine:ssp:stepping" stepSize="0.002"
//! algorithm="propagating"/>`), the command line, or the FMUs' DefaultExperiment stepSize, in
//! that order of precedence (command line first). Other annotations are skipped, as SSP 1.0
//! section 6 allows. An `ordering` attribute on Stepping (a meaning this reader no longer has)
//! is refused by name.

use crate::Result;
use crate::error::{Context as _, err, fail};
use std::path::{Path, PathBuf};

mod resolve;
pub mod write;

pub(crate) use resolve::resolve;

/// The annotation type of DefaultExperiment that carries the communication step and the
/// algorithm.
pub const STEPPING_ANNOTATION: &str = "org.cosim-engine.stepping";

/// A connector's kind (SSP 1.0 section 5.3.5).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ConnectorKind {
    /// `input`
    Input,
    /// `output`
    Output,
    /// `parameter`
    Parameter,
    /// `calculatedParameter`
    CalculatedParameter,
    /// any other kind (matched against any causality)
    Other,
}

/// A component's Connector.
#[derive(Clone, Debug)]
pub struct ConnectorSpec {
    /// The FMU variable it names.
    pub name: String,
    /// Its kind.
    pub kind: ConnectorKind,
    /// The type element's name when the SSD declares it: SSP 1.0's "Real", "Integer",
    /// "Boolean", "String", "Enumeration", "Binary", or an FMI 3.0 type's name (SSP 2.0).
    pub ty: Option<String>,
    /// The unit, when declared.
    pub unit: Option<String>,
}

/// A Component element.
#[derive(Clone, Debug)]
pub struct ComponentSpec {
    /// Its name.
    pub name: String,
    /// Its source (the .fmu), relative to the system's root.
    pub source: String,
    /// Its connectors (may be empty: every variable is then a connector).
    pub connectors: Vec<ConnectorSpec>,
    /// The .ssv files bound to it.
    pub parameter_sources: Vec<String>,
    /// Its line in the SSD.
    pub line: u32,
}

/// A Connection element.
#[derive(Clone, Debug)]
pub struct ConnectionSpec {
    /// startElement
    pub start_element: String,
    /// startConnector
    pub start_connector: String,
    /// endElement
    pub end_element: String,
    /// endConnector
    pub end_connector: String,
    /// Its line in the SSD.
    pub line: u32,
}

/// One Parameter of an .ssv file.
#[derive(Clone, Debug)]
pub struct ParameterValue {
    /// The variable it sets.
    pub name: String,
    /// Its value.
    pub value: Value,
    /// Its unit, if given.
    pub unit: Option<String>,
    /// The file, as the SSD names it.
    pub file: String,
    /// Its line there.
    pub line: u32,
}

pub use crate::value::Value;

/// An SSD as read: the system before its FMUs are loaded.
#[derive(Clone, Debug)]
pub struct SystemSpec {
    /// The system's name.
    pub name: String,
    /// Directory the relative sources resolve against (the unpacked .ssp).
    pub root: PathBuf,
    /// The SSD's path (inside the archive for an .ssp).
    pub ssd_path: PathBuf,
    /// Its components.
    pub components: Vec<ComponentSpec>,
    /// Its connections.
    pub connections: Vec<ConnectionSpec>,
    /// The .ssv files bound to the system (they apply to every component).
    pub system_parameter_sources: Vec<String>,
    /// DefaultExperiment startTime (0 when absent).
    pub start_time: f64,
    /// DefaultExperiment stopTime.
    pub stop_time: Option<f64>,
    /// The stepping annotation's stepSize.
    pub step_size: Option<f64>,
    /// The stepping annotation's algorithm.
    pub algorithm: Option<String>,
    /// Keeps an unpacked archive alive.
    pub(crate) _unpacked: Option<std::sync::Arc<TempDir>>,
}

/// A temporary directory removed on drop.
#[derive(Debug)]
pub(crate) struct TempDir(PathBuf);

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Line numbers of a text, found by binary search over the line starts computed once, so
/// that naming the line of every element costs O(log n), not a scan from the start each time
/// (which made a 40 000-connection SSD take 13 s).
pub(crate) struct Lines(Vec<usize>);

impl Lines {
    pub(crate) fn new(text: &str) -> Self {
        let starts = std::iter::once(0)
            .chain(text.match_indices('\n').map(|(i, _)| i + 1))
            .collect();
        Lines(starts)
    }

    /// The 1-based line of `node`'s start.
    pub(crate) fn of(&self, node: roxmltree::Node) -> u32 {
        let pos = node.range().start;
        self.0.partition_point(|&start| start <= pos) as u32
    }
}

/// Opens `path`: a directory containing SystemStructure.ssd, an .ssd file, or an .ssp archive.
/// Components and parameter files must lie inside the system (see `open_with`).
pub fn open(path: &Path) -> crate::Result<SystemSpec> {
    open_with(path, false)
}

/// `open`, optionally accepting component sources and parameter files outside the system's
/// folder (absolute paths, `..`): without `allow_outside` they are an error, so that a system
/// file cannot make the master load code the user did not hand it. An archive is never
/// extracted whole: only the members the SSD references, each and all together within
/// `limits::MAX_SSP_MEMBER_BYTES` and `MAX_SSP_TOTAL_BYTES`.
pub fn open_with(path: &Path, allow_outside: bool) -> crate::Result<SystemSpec> {
    open_chain(path, allow_outside)
}

fn open_chain(path: &Path, allow_outside: bool) -> Result<SystemSpec> {
    if !path.exists() {
        fail!(System, "system not found: {}", path.display());
    }
    if path.is_dir() {
        return read_ssd(
            &path.join("SystemStructure.ssd"),
            path.to_path_buf(),
            None,
            allow_outside,
        );
    }
    if path.extension().is_some_and(|e| e == "ssd") {
        let root = path.parent().unwrap_or(Path::new(".")).to_path_buf();
        return read_ssd(path, root, None, allow_outside);
    }
    let file = std::fs::File::open(path).with_kind(crate::Error::System, || {
        format!("cannot open {}", path.display())
    })?;
    let mut zip = zip::ZipArchive::new(file).with_kind(crate::Error::System, || {
        format!("{}: broken archive (not a zip file)", path.display())
    })?;
    let dir = std::env::temp_dir().join(format!(
        "cosim-engine-ssp-{}-{}",
        std::process::id(),
        unique()
    ));
    std::fs::create_dir_all(&dir).with_kind(crate::Error::System, || {
        format!("cannot create {}", dir.display())
    })?;
    let guard = std::sync::Arc::new(TempDir(dir.clone()));
    let shown = path.display().to_string();
    let ssd_text = {
        let member = zip.by_name("SystemStructure.ssd").map_err(|_| {
            err!(
                System,
                "{shown}: broken archive: no SystemStructure.ssd at its root"
            )
        })?;
        crate::limits::read_capped_from(
            member,
            crate::limits::MAX_SSD_BYTES,
            &format!("{shown}: SystemStructure.ssd"),
        )?
    };
    std::fs::write(dir.join("SystemStructure.ssd"), &ssd_text)
        .with_kind(crate::Error::System, || {
            format!("cannot write into {}", dir.display())
        })?;
    let mut total = 0u64;
    for reference in referenced_sources(&ssd_text) {
        let name = reference.trim_start_matches("./");
        if !crate::limits::stays_inside(name) {
            continue; // read_ssd names it (or accepts it with allow_outside)
        }
        let Ok(member) = zip.by_name(name) else {
            continue; // a dangling reference: System::resolve names it
        };
        let cap =
            crate::limits::MAX_SSP_MEMBER_BYTES.min(crate::limits::MAX_SSP_TOTAL_BYTES - total);
        let target = dir.join(name);
        if let Some(parent) = target.parent() {
            std::fs::create_dir_all(parent).with_kind(crate::Error::System, || {
                format!("cannot create {}", parent.display())
            })?;
        }
        let mut out = std::fs::File::create(&target).with_kind(crate::Error::System, || {
            format!("cannot write {}", target.display())
        })?;
        let copied = std::io::copy(&mut std::io::Read::take(member, cap + 1), &mut out)
            .with_kind(crate::Error::System, || {
                format!("{shown}: broken archive member {name}")
            })?;
        if copied > cap {
            fail!(
                System,
                "{shown}: member {name} is larger than the limit of {cap} bytes (at most {} per member, {} per archive)",
                crate::limits::MAX_SSP_MEMBER_BYTES,
                crate::limits::MAX_SSP_TOTAL_BYTES
            );
        }
        total += copied;
    }
    let mut spec = read_ssd(
        &dir.join("SystemStructure.ssd"),
        dir.clone(),
        Some(guard),
        allow_outside,
    )?;
    spec.ssd_path = path.join("SystemStructure.ssd");
    Ok(spec)
}

/// Every `source` of a Component or ParameterBinding in an SSD text (best effort: an SSD that
/// does not parse yields none, and read_ssd reports why).
fn referenced_sources(ssd: &str) -> Vec<String> {
    write::referenced_sources(ssd).unwrap_or_default()
}

fn unique() -> u64 {
    use std::sync::atomic::{AtomicU64, Ordering};
    static N: AtomicU64 = AtomicU64::new(0);
    N.fetch_add(1, Ordering::Relaxed)
}

fn read_ssd(
    ssd: &Path,
    root: PathBuf,
    unpacked: Option<std::sync::Arc<TempDir>>,
    allow_outside: bool,
) -> Result<SystemSpec> {
    let text = crate::limits::read_capped(
        ssd,
        crate::limits::MAX_SSD_BYTES,
        &ssd.display().to_string(),
    )?;
    let doc = roxmltree::Document::parse(&text).with_kind(crate::Error::System, || {
        format!("{}: not well-formed XML", ssd.display())
    })?;
    let lines = Lines::new(&text);
    let f = ssd.display();
    let top = doc.root_element();
    if top.tag_name().name() != "SystemStructureDescription" {
        fail!(
            System,
            "{f}: the root element is {}, not SystemStructureDescription",
            top.tag_name().name()
        );
    }
    let system = top
        .children()
        .find(|n| n.has_tag_name("System"))
        .with_kind(crate::Error::System, || format!("{f}: no System element"))?;
    let fs = f.to_string();
    let components = read_components(&lines, system, &fs, allow_outside)?;
    let connections = read_connections(&lines, system, &fs)?;
    let system_parameter_sources = read_bindings(&lines, system, &fs, "the system", allow_outside)?;
    let (start_time, stop_time, step_size, algorithm) = read_experiment(&lines, top, &fs)?;
    Ok(SystemSpec {
        name: system.attribute("name").unwrap_or("system").to_string(),
        root,
        ssd_path: ssd.to_path_buf(),
        components,
        connections,
        system_parameter_sources,
        start_time,
        stop_time,
        step_size,
        algorithm,
        _unpacked: unpacked,
    })
}

/// The components of the system's Elements: flat FMU components only, names unique.
fn read_components(
    lines: &Lines,
    system: roxmltree::Node,
    f: &str,
    allow_outside: bool,
) -> Result<Vec<ComponentSpec>> {
    let mut components = Vec::new();
    if let Some(elements) = system.children().find(|n| n.has_tag_name("Elements")) {
        for e in elements.children().filter(|n| n.is_element()) {
            let line = lines.of(e);
            match e.tag_name().name() {
                "Component" => {}
                other => fail!(
                    System,
                    "{f}:{line}: element {other} is not supported (only flat systems of FMU components)"
                ),
            }
            let name = e
                .attribute("name")
                .with_kind(crate::Error::System, || {
                    format!("{f}:{line}: Component without name")
                })?
                .to_string();
            let ty = e
                .attribute("type")
                .unwrap_or("application/x-fmu-sharedlibrary");
            if ty != "application/x-fmu-sharedlibrary" {
                fail!(
                    System,
                    "{f}:{line}: component {name} has type {ty}; only FMUs (application/x-fmu-sharedlibrary) are supported"
                );
            }
            let source = e
                .attribute("source")
                .with_kind(crate::Error::System, || {
                    format!("{f}:{line}: component {name} has no source")
                })?
                .to_string();
            if !allow_outside && !crate::limits::stays_inside(&source) {
                fail!(
                    System,
                    "{f}:{line}: component {name}: source {source} points outside the system (an absolute path or ..); run with --allow-outside-references to load it"
                );
            }
            let connectors = read_connectors(lines, e, f, &name)?;
            let parameter_sources = read_bindings(lines, e, f, &name, allow_outside)?;
            if components.iter().any(|c: &ComponentSpec| c.name == name) {
                fail!(System, "{f}:{line}: component name {name} is used twice");
            }
            components.push(ComponentSpec {
                name,
                source,
                connectors,
                parameter_sources,
                line,
            });
        }
    }
    if components.is_empty() {
        fail!(System, "{f}: the system has no components");
    }
    Ok(components)
}

/// The Connections between components' connectors.
fn read_connections(
    lines: &Lines,
    system: roxmltree::Node,
    f: &str,
) -> Result<Vec<ConnectionSpec>> {
    let mut connections = Vec::new();
    if let Some(conns) = system.children().find(|n| n.has_tag_name("Connections")) {
        for c in conns.children().filter(|n| n.has_tag_name("Connection")) {
            let line = lines.of(c);
            let get = |a: &str| c.attribute(a).map(str::to_string);
            let (Some(se), Some(ee)) = (get("startElement"), get("endElement")) else {
                fail!(
                    System,
                    "{f}:{line}: connections to system connectors (no startElement or endElement) are not supported"
                );
            };
            connections.push(ConnectionSpec {
                start_element: se,
                start_connector: get("startConnector").with_kind(crate::Error::System, || {
                    format!("{f}:{line}: Connection without startConnector")
                })?,
                end_element: ee,
                end_connector: get("endConnector").with_kind(crate::Error::System, || {
                    format!("{f}:{line}: Connection without endConnector")
                })?,
                line,
            });
        }
    }
    Ok(connections)
}

/// DefaultExperiment's start and stop time, and its stepping annotation's step size and
/// algorithm.
type DefaultExperiment = (f64, Option<f64>, Option<f64>, Option<String>);

/// DefaultExperiment: start and stop time, and the stepping annotation's step size and
/// algorithm.
fn read_experiment(lines: &Lines, top: roxmltree::Node, f: &str) -> Result<DefaultExperiment> {
    let (mut start_time, mut stop_time, mut step_size, mut algorithm) = (0.0, None, None, None);
    if let Some(de) = top.children().find(|n| n.has_tag_name("DefaultExperiment")) {
        let line = lines.of(de);
        let num = |a: &str| -> Result<Option<f64>> {
            de.attribute(a)
                .map(|v| {
                    v.parse::<f64>().with_kind(crate::Error::System, || {
                        format!("{f}:{line}: DefaultExperiment {a}=\"{v}\" is not a number")
                    })
                })
                .transpose()
        };
        start_time = num("startTime")?.unwrap_or(0.0);
        stop_time = num("stopTime")?;
        let annotations = de.descendants().filter(|n| {
            n.has_tag_name("Annotation") && n.attribute("type") == Some(STEPPING_ANNOTATION)
        });
        for s in annotations.flat_map(|a| a.children().filter(|n| n.has_tag_name("Stepping"))) {
            let line = lines.of(s);
            if let Some(v) = s.attribute("stepSize") {
                step_size = Some(v.parse::<f64>().with_kind(crate::Error::System, || {
                    format!("{f}:{line}: Stepping stepSize=\"{v}\" is not a number")
                })?);
            }
            if let Some(o) = s.attribute("ordering") {
                fail!(
                    System,
                    "{f}:{line}: Stepping ordering=\"{o}\" is not read (its meaning changed): write algorithm=\"propagating\", \"jacobi\" or \"gauss-seidel\""
                );
            }
            if let Some(a) = s.attribute("algorithm") {
                algorithm = Some(a.to_string());
            }
        }
    }
    Ok((start_time, stop_time, step_size, algorithm))
}

fn read_connectors(
    lines: &Lines,
    e: roxmltree::Node,
    f: &str,
    owner: &str,
) -> Result<Vec<ConnectorSpec>> {
    let mut out = Vec::new();
    let Some(list) = e.children().find(|n| n.has_tag_name("Connectors")) else {
        return Ok(out);
    };
    for c in list.children().filter(|n| n.has_tag_name("Connector")) {
        let line = lines.of(c);
        let name = c
            .attribute("name")
            .with_kind(crate::Error::System, || {
                format!("{f}:{line}: Connector of {owner} without name")
            })?
            .to_string();
        let kind = match c.attribute("kind") {
            Some("input") => ConnectorKind::Input,
            Some("output") => ConnectorKind::Output,
            Some("parameter") => ConnectorKind::Parameter,
            Some("calculatedParameter") => ConnectorKind::CalculatedParameter,
            Some(_) => ConnectorKind::Other,
            None => fail!(System, "{f}:{line}: connector {owner}.{name} has no kind"),
        };
        let t = c.children().find(|n| {
            n.is_element()
                && (n.tag_name().name() == "Enumeration"
                    || crate::VarType::from_any_name(n.tag_name().name()).is_some())
        });
        out.push(ConnectorSpec {
            name,
            kind,
            ty: t.map(|t| t.tag_name().name().to_string()),
            unit: t.and_then(|t| t.attribute("unit")).map(str::to_string),
        });
    }
    Ok(out)
}

fn read_bindings(
    lines: &Lines,
    e: roxmltree::Node,
    f: &str,
    owner: &str,
    allow_outside: bool,
) -> Result<Vec<String>> {
    let mut out = Vec::new();
    let Some(list) = e.children().find(|n| n.has_tag_name("ParameterBindings")) else {
        return Ok(out);
    };
    for b in list
        .children()
        .filter(|n| n.has_tag_name("ParameterBinding"))
    {
        let line = lines.of(b);
        match b.attribute("source") {
            Some(s) if !allow_outside && !crate::limits::stays_inside(s) => fail!(
                System,
                "{f}:{line}: parameter file {s} of {owner} points outside the system (an absolute path or ..); run with --allow-outside-references to read it"
            ),
            Some(s) => out.push(s.to_string()),
            None => fail!(
                System,
                "{f}:{line}: inline ParameterValues of {owner} are not supported; reference an .ssv file with source"
            ),
        }
    }
    Ok(out)
}

/// Reads an .ssv parameter set; `shown_as` names it in errors.
pub fn read_ssv(path: &Path, shown_as: &str) -> crate::Result<Vec<ParameterValue>> {
    read_ssv_chain(path, shown_as)
}

fn read_ssv_chain(path: &Path, shown_as: &str) -> Result<Vec<ParameterValue>> {
    if !path.is_file() {
        fail!(
            System,
            "parameter file {shown_as} not found or unreadable ({})",
            path.display()
        );
    }
    let text = crate::limits::read_capped(
        path,
        crate::limits::MAX_SSV_BYTES,
        &format!("parameter file {shown_as}"),
    )?;
    let doc = roxmltree::Document::parse(&text).with_kind(crate::Error::System, || {
        format!("{shown_as}: not well-formed XML")
    })?;
    let lines = Lines::new(&text);
    let top = doc.root_element();
    if top.tag_name().name() != "ParameterSet" {
        fail!(
            System,
            "{shown_as}: the root element is {}, not ParameterSet",
            top.tag_name().name()
        );
    }
    let mut out = Vec::new();
    for p in top.descendants().filter(|n| n.has_tag_name("Parameter")) {
        let line = lines.of(p);
        let name = p
            .attribute("name")
            .with_kind(crate::Error::System, || {
                format!("{shown_as}:{line}: Parameter without name")
            })?
            .to_string();
        let v = p
            .children()
            .find(|n| n.is_element())
            .with_kind(crate::Error::System, || {
                format!("{shown_as}:{line}: parameter {name} has no value")
            })?;
        let raw = v.attribute("value").with_kind(crate::Error::System, || {
            format!("{shown_as}:{line}: parameter {name} has no value attribute")
        })?;
        let bad =
            |t: &str| format!("{shown_as}:{line}: parameter {name}: \"{raw}\" is not a valid {t}");
        let value = match v.tag_name().name() {
            "Real" => Value::Real(
                raw.parse()
                    .with_kind(crate::Error::System, || bad("Real"))?,
            ),
            "Integer" => Value::Integer(
                raw.parse()
                    .with_kind(crate::Error::System, || bad("Integer"))?,
            ),
            "Boolean" => Value::Boolean(match raw {
                "true" | "1" => true,
                "false" | "0" => false,
                _ => return Err(crate::Error::System(bad("Boolean"))),
            }),
            "String" => Value::String(raw.to_string()),
            // SSP 1.0's Binary (hexadecimal), and the FMI 3.0 type names of SSP 2.0
            other => match crate::VarType::from_any_name(other) {
                Some(ty) => Value::parse(ty, raw).with_kind(crate::Error::System, || bad(other))?,
                None => fail!(
                    System,
                    "{shown_as}:{line}: parameter {name}: type {other} is not supported (Real, Integer, Boolean, String, Binary, or an FMI 3.0 type's name)"
                ),
            },
        };
        out.push(ParameterValue {
            name,
            value,
            unit: v.attribute("unit").map(str::to_string),
            file: shown_as.to_string(),
            line,
        });
    }
    Ok(out)
}
