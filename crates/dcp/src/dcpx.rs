//! The DCP slave description (.dcpx, DCP 1.0 section 4): what a slave offers. Read with
//! `SlaveDescription::parse`, written with `SlaveDescription::to_xml`.
//!
//! The schemas are XSD 1.1. What XSD 1.0 can say (element names, required attributes, value
//! types) a validator checks on the files the project ships; the rules XSD 1.0 cannot say
//! are checked here, in `parse`: unique variable names and value references, a start value
//! on every input and parameter, at least one operating mode, at least one time resolution,
//! non-zero denominators, a UDP port range with from <= to. Only the parts a master needs
//! are kept: identity, operating modes, time resolutions, heartbeat, the UDP/IPv4 endpoints
//! and the variables. Input is bounded (`MAX_DCPX_BYTES`).

use crate::ids::{DataType, OpMode};
use std::fmt::Write as _;

/// The largest .dcpx accepted (a description of thousands of variables is far smaller).
pub const MAX_DCPX_BYTES: usize = 4 << 20;

/// A .dcpx that cannot be used, with what is wrong and where.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DcpxError(pub String);

impl std::fmt::Display for DcpxError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "slave description: {}", self.0)
    }
}

impl std::error::Error for DcpxError {}

fn err<T>(msg: impl Into<String>) -> Result<T, DcpxError> {
    Err(DcpxError(msg.into()))
}

/// A variable's causality in the description.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    /// Set by the master (DAT_input_output).
    Input,
    /// Sent to the master.
    Output,
    /// Set in configuration (CFG_parameter).
    Parameter,
}

impl Causality {
    fn element(self) -> &'static str {
        match self {
            Causality::Input => "Input",
            Causality::Output => "Output",
            Causality::Parameter => "Parameter",
        }
    }
}

/// One variable of the slave.
#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    /// Its name.
    pub name: String,
    /// Its value reference.
    pub vr: u64,
    /// Its causality.
    pub causality: Causality,
    /// Its data type.
    pub data_type: DataType,
    /// The start value (required for inputs and parameters), numeric types only.
    pub start: Option<f64>,
    /// The range the slave accepts (numeric types): a slave clamps inputs to it.
    pub min: Option<f64>,
    /// The largest value the slave accepts (see `min`).
    pub max: Option<f64>,
    /// Inputs and parameters: the most consecutive data PDUs that may go missing (a gap in
    /// the data sequence ids) before the slave enters its error state (`maxConsecMissedPdus`
    /// of the Variable element); None: no limit.
    pub max_consec_missed_pdus: Option<u32>,
    /// Parameters: `variability="tunable"`, so that a master may change it during the run
    /// (CFG_tunable_parameter, then DAT_parameter); false for a fixed parameter, which only
    /// CFG_parameter sets, and for every input and output.
    pub tunable: bool,
    /// Its description, empty when absent.
    pub description: String,
}

impl Variable {
    /// A variable with only what every variable has: no start value, no range, no limit on
    /// missed PDUs, not tunable, no description. Set the other fields on the result, e.g.
    /// `Variable { start: Some(0.0), ..Variable::new("u", 1, Causality::Input, DataType::Float64) }`.
    pub fn new(
        name: impl Into<String>,
        vr: u64,
        causality: Causality,
        data_type: DataType,
    ) -> Self {
        Variable {
            name: name.into(),
            vr,
            causality,
            data_type,
            start: None,
            min: None,
            max: None,
            max_consec_missed_pdus: None,
            tunable: false,
            description: String::new(),
        }
    }
}

/// UDP/IPv4 endpoints of the slave (the `TransportProtocols/UDP_IPv4` element).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UdpEndpoints {
    /// The host of the control endpoint, if given.
    pub control_host: Option<String>,
    /// The control port (STC, CFG and INF PDUs), if given.
    pub control_port: Option<u16>,
    /// Ports the slave can receive DAT_input_output on (ranges expanded lazily: from, to).
    pub data_ports: Vec<(u16, u16)>,
    /// Ports the slave can receive DAT_parameter on (the DAT_parameter element), as
    /// `data_ports`.
    pub param_ports: Vec<(u16, u16)>,
    /// The largest PDU the slave accepts (maxPduSize).
    pub max_pdu_size: u32,
}

impl UdpEndpoints {
    /// Control and inputs on one port of `host`, no DAT_parameter ports listed (a master then
    /// sends tunable parameters to the control port too), PDUs up to the largest UDP payload
    /// over IPv4 (65,507 bytes).
    pub fn one_port(host: impl Into<String>, port: u16) -> Self {
        UdpEndpoints {
            control_host: Some(host.into()),
            control_port: Some(port),
            data_ports: vec![(port, port)],
            param_ports: vec![],
            max_pdu_size: 65_507,
        }
    }

    /// Whether the description offers `port` for DAT_input_output (an AvailablePort, or a
    /// port of an AvailablePortRange).
    pub fn offers_data_port(&self, port: u16) -> bool {
        self.data_ports
            .iter()
            .any(|&(a, b)| (a..=b).contains(&port))
    }

    /// Whether the description offers `port` for DAT_parameter.
    pub fn offers_param_port(&self, port: u16) -> bool {
        self.param_ports
            .iter()
            .any(|&(a, b)| (a..=b).contains(&port))
    }
}

/// A slave description (.dcpx): identity, capabilities, time resolution, transport and variables.
#[derive(Clone, Debug, PartialEq)]
pub struct SlaveDescription {
    /// dcpSlaveName.
    pub name: String,
    /// The uuid (STC_register carries it).
    pub uuid: [u8; 16],
    /// The description attribute, empty when absent.
    pub description: String,
    /// The operating modes offered (NRT, SRT, HRT).
    pub op_modes: Vec<OpMode>,
    /// Fixed resolutions offered, (numerator, denominator) seconds per tick.
    pub resolutions: Vec<(u32, u32)>,
    /// NRT: steps per STC_do_step by default.
    pub default_steps: u32,
    /// The longest interval between two heartbeats (INF_state) the slave tolerates, seconds.
    pub heartbeat: Option<(u32, u32)>,
    /// The UDP/IPv4 transport, if offered.
    pub udp: Option<UdpEndpoints>,
    /// canMonitorHeartbeat.
    pub can_monitor_heartbeat: bool,
    /// canHandleReset.
    pub can_handle_reset: bool,
    /// The variables, in file order.
    pub variables: Vec<Variable>,
}

/// The element name of a data type in a .dcpx (`<Float64 .../>`).
pub fn type_element(t: DataType) -> &'static str {
    use DataType::*;
    match t {
        Uint8 => "Uint8",
        Uint16 => "Uint16",
        Uint32 => "Uint32",
        Uint64 => "Uint64",
        Int8 => "Int8",
        Int16 => "Int16",
        Int32 => "Int32",
        Int64 => "Int64",
        Float32 => "Float32",
        Float64 => "Float64",
        String => "String",
        Binary => "Binary",
    }
}

fn type_from_element(name: &str) -> Option<DataType> {
    DataType::ALL
        .iter()
        .copied()
        .find(|&t| type_element(t) == name)
}

/// Parses a uuid written as 8-4-4-4-12 hex digits into its 16 bytes (in writing order).
pub fn parse_uuid(s: &str) -> Option<[u8; 16]> {
    let hex: Vec<u8> = s.bytes().filter(|&b| b != b'-').collect();
    let groups: Vec<usize> = s.split('-').map(str::len).collect();
    if hex.len() != 32 || groups != [8, 4, 4, 4, 12] {
        return None;
    }
    let mut out = [0u8; 16];
    for (k, pair) in hex.chunks(2).enumerate() {
        let txt = std::str::from_utf8(pair).ok()?;
        out[k] = u8::from_str_radix(txt, 16).ok()?;
    }
    Some(out)
}

/// The uuid in its text form (8-4-4-4-12 lowercase hex digits).
pub fn format_uuid(u: &[u8; 16]) -> String {
    let h: String = u.iter().map(|b| format!("{b:02x}")).collect();
    format!(
        "{}-{}-{}-{}-{}",
        &h[0..8],
        &h[8..12],
        &h[12..16],
        &h[16..20],
        &h[20..32]
    )
}

fn attr<T: std::str::FromStr>(
    node: roxmltree::Node,
    name: &str,
    what: &str,
) -> Result<Option<T>, DcpxError> {
    match node.attribute(name) {
        None => Ok(None),
        Some(s) => s
            .trim()
            .parse()
            .map(Some)
            .map_err(|_| DcpxError(format!("{what}: attribute {name}=\"{s}\" is not valid"))),
    }
}

fn child<'a, 'i>(node: roxmltree::Node<'a, 'i>, name: &str) -> Option<roxmltree::Node<'a, 'i>> {
    node.children().find(|c| c.has_tag_name(name))
}

/// The operating modes `<OpMode>` offers, and NonRealTime's defaultSteps (1 if absent).
fn op_modes(root: roxmltree::Node) -> Result<(Vec<OpMode>, u32), DcpxError> {
    let op = child(root, "OpMode").ok_or_else(|| DcpxError("<OpMode> is missing".into()))?;
    let mut op_modes = Vec::new();
    let mut default_steps = 1;
    for (tag, mode) in [
        ("HardRealTime", OpMode::Hrt),
        ("SoftRealTime", OpMode::Srt),
        ("NonRealTime", OpMode::Nrt),
    ] {
        if let Some(n) = child(op, tag) {
            op_modes.push(mode);
            if mode == OpMode::Nrt {
                default_steps = attr(n, "defaultSteps", "NonRealTime")?.unwrap_or(1);
            }
        }
    }
    if op_modes.is_empty() {
        return err("<OpMode> offers no operating mode");
    }
    Ok((op_modes, default_steps))
}

/// The fixed resolutions `<TimeRes>` offers (seconds as numerator / denominator).
fn resolutions(root: roxmltree::Node) -> Result<Vec<(u32, u32)>, DcpxError> {
    let time_res =
        child(root, "TimeRes").ok_or_else(|| DcpxError("<TimeRes> is missing".into()))?;
    let mut resolutions = Vec::new();
    for r in time_res.children().filter(|c| c.has_tag_name("Resolution")) {
        let num = attr(r, "numerator", "Resolution")?.unwrap_or(1u32);
        let den = attr(r, "denominator", "Resolution")?.unwrap_or(1000u32);
        if num == 0 || den == 0 {
            return err(format!("Resolution {num}/{den} s has a zero part"));
        }
        resolutions.push((num, den));
    }
    if resolutions.is_empty() {
        return err("<TimeRes> offers no fixed <Resolution> (ranges are not supported)");
    }
    Ok(resolutions)
}

/// `<Heartbeat><MaximumPeriodicInterval>`, if declared.
fn heartbeat(root: roxmltree::Node) -> Result<Option<(u32, u32)>, DcpxError> {
    let heartbeat = match child(root, "Heartbeat").and_then(|h| child(h, "MaximumPeriodicInterval"))
    {
        None => None,
        Some(m) => {
            let num = attr(m, "numerator", "MaximumPeriodicInterval")?.unwrap_or(1u32);
            let den = attr(m, "denominator", "MaximumPeriodicInterval")?.unwrap_or(1u32);
            if num == 0 || den == 0 {
                return err(format!("heartbeat interval {num}/{den} s has a zero part"));
            }
            Some((num, den))
        }
    };
    Ok(heartbeat)
}

/// `<TransportProtocols><UDP_IPv4>`, if declared.
fn udp_endpoints(root: roxmltree::Node) -> Result<Option<UdpEndpoints>, DcpxError> {
    let udp = match child(root, "TransportProtocols").and_then(|t| child(t, "UDP_IPv4")) {
        None => None,
        Some(u) => {
            let control = child(u, "Control");
            let data_ports = match child(u, "DAT_input_output") {
                Some(d) => port_list(d)?,
                None => Vec::new(),
            };
            let param_ports = match child(u, "DAT_parameter") {
                Some(d) => port_list(d)?,
                None => Vec::new(),
            };
            Some(UdpEndpoints {
                control_host: control.and_then(|c| c.attribute("host")).map(String::from),
                control_port: match control {
                    Some(c) => attr(c, "port", "Control")?,
                    None => None,
                },
                data_ports,
                param_ports,
                max_pdu_size: attr(u, "maxPduSize", "UDP_IPv4")?.unwrap_or(65_507),
            })
        }
    };
    Ok(udp)
}

/// Every `<Variable>` of `<Variables>`, each checked (module documentation); names and value
/// references unique.
fn variables(root: roxmltree::Node) -> Result<Vec<Variable>, DcpxError> {
    let vars =
        child(root, "Variables").ok_or_else(|| DcpxError("<Variables> is missing".into()))?;
    let mut variables: Vec<Variable> = Vec::new();
    for v in vars.children().filter(|c| c.has_tag_name("Variable")) {
        let vname = v
            .attribute("name")
            .ok_or_else(|| DcpxError("a <Variable> has no name".into()))?
            .to_string();
        let what = format!("variable {vname}");
        let vr: u64 = attr(v, "valueReference", &what)?
            .ok_or_else(|| DcpxError(format!("{what} has no valueReference")))?;
        let kind = v
            .children()
            .find(|c| c.is_element())
            .ok_or_else(|| DcpxError(format!("{what} has no causality element")))?;
        let causality = match kind.tag_name().name() {
            "Input" => Causality::Input,
            "Output" => Causality::Output,
            "Parameter" => Causality::Parameter,
            other => {
                return err(format!(
                    "{what}: causality <{other}> is not supported (Input, Output, Parameter)"
                ));
            }
        };
        let ty_node = kind
            .children()
            .find(|c| c.is_element())
            .ok_or_else(|| DcpxError(format!("{what} has no data type element")))?;
        let data_type = type_from_element(ty_node.tag_name().name()).ok_or_else(|| {
            DcpxError(format!(
                "{what}: <{}> is not a DCP data type",
                ty_node.tag_name().name()
            ))
        })?;
        let start: Option<f64> = if data_type.size().is_some() {
            attr(ty_node, "start", &what)?
        } else {
            None
        };
        if causality != Causality::Output && data_type.size().is_some() && start.is_none() {
            return err(format!("{what}: an input or parameter needs a start value"));
        }
        let (min, max): (Option<f64>, Option<f64>) = if data_type.size().is_some() {
            (attr(ty_node, "min", &what)?, attr(ty_node, "max", &what)?)
        } else {
            (None, None)
        };
        if let (Some(lo), Some(hi)) = (min, max)
            && lo > hi
        {
            return err(format!("{what}: min {lo} > max {hi}"));
        }
        let max_consec_missed_pdus: Option<u32> = attr(v, "maxConsecMissedPdus", &what)?;
        if max_consec_missed_pdus.is_some() && causality == Causality::Output {
            return err(format!(
                "{what}: maxConsecMissedPdus is for inputs and parameters, not outputs"
            ));
        }
        if causality == Causality::Output {
            check_output_initialization(kind, &what)?;
        }
        let tunable = match (v.attribute("variability"), causality) {
            (Some("tunable"), Causality::Parameter) => true,
            (Some("tunable"), _) => {
                return err(format!(
                    "{what}: variability=\"tunable\" is for parameters, not a {causality:?}"
                ));
            }
            _ => false,
        };
        if variables.iter().any(|x| x.name == vname) {
            return err(format!("{what} is declared twice"));
        }
        if let Some(x) = variables.iter().find(|x| x.vr == vr) {
            return err(format!(
                "{what} has valueReference {vr}, already used by {}",
                x.name
            ));
        }
        variables.push(Variable {
            name: vname,
            vr,
            causality,
            data_type,
            start,
            min,
            max,
            max_consec_missed_pdus,
            tunable,
            description: v.attribute("description").unwrap_or("").to_string(),
        });
    }
    Ok(variables)
}

impl SlaveDescription {
    /// Reads a .dcpx (at most `MAX_DCPX_BYTES`); the error names the element or attribute at fault.
    pub fn parse(text: &str) -> Result<SlaveDescription, DcpxError> {
        if text.len() > MAX_DCPX_BYTES {
            return err(format!(
                "{} bytes, more than the {MAX_DCPX_BYTES} accepted",
                text.len()
            ));
        }
        let doc = roxmltree::Document::parse(text).map_err(|e| DcpxError(e.to_string()))?;
        let root = doc.root_element();
        if !root.has_tag_name("dcpSlaveDescription") {
            return err(format!(
                "the root element is <{}>, not <dcpSlaveDescription>",
                root.tag_name().name()
            ));
        }
        let major: Option<u8> = attr(root, "dcpMajorVersion", "dcpSlaveDescription")?;
        if major != Some(1) {
            return err(format!("dcpMajorVersion {major:?}, only 1 is supported"));
        }
        let name = root
            .attribute("dcpSlaveName")
            .ok_or_else(|| DcpxError("dcpSlaveName is missing".into()))?
            .to_string();
        let uuid_text = root
            .attribute("uuid")
            .ok_or_else(|| DcpxError("uuid is missing".into()))?;
        let uuid = parse_uuid(uuid_text)
            .ok_or_else(|| DcpxError(format!("uuid \"{uuid_text}\" is not 8-4-4-4-12 hex")))?;

        let (op_modes, default_steps) = op_modes(root)?;

        let resolutions = resolutions(root)?;
        let heartbeat = heartbeat(root)?;
        let udp = udp_endpoints(root)?;

        let flags = child(root, "CapabilityFlags");
        let flag = |n: &str| {
            flags
                .and_then(|f| f.attribute(n))
                .is_some_and(|v| v == "true" || v == "1")
        };

        let variables = variables(root)?;

        Ok(SlaveDescription {
            name,
            uuid,
            description: root.attribute("description").unwrap_or("").to_string(),
            op_modes,
            resolutions,
            default_steps,
            heartbeat,
            udp,
            can_monitor_heartbeat: flag("canMonitorHeartbeat"),
            can_handle_reset: flag("canHandleReset"),
            variables,
        })
    }

    /// The variable named `name`.
    pub fn variable(&self, name: &str) -> Option<&Variable> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// The variable with value reference `vr`.
    pub fn by_vr(&self, vr: u64) -> Option<&Variable> {
        self.variables.iter().find(|v| v.vr == vr)
    }

    /// The heartbeat interval in seconds, if the slave asks for one.
    pub fn heartbeat_seconds(&self) -> Option<f64> {
        self.heartbeat.map(|(n, d)| n as f64 / d as f64)
    }

    /// Writes the description as a .dcpx (the element order of the schema's sequence). Both
    /// log flags are written although they default to false: the schema's assertion on them
    /// takes the canProvideLogOnNotification attribute node as a boolean, so it fails when
    /// the attribute is absent (docs/dcp.md).
    pub fn to_xml(&self) -> String {
        let mut x = String::new();
        let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
        let _ = writeln!(
            x,
            r#"<dcpSlaveDescription dcpMajorVersion="1" dcpMinorVersion="0" dcpSlaveName="{}" uuid="{}" description="{}" variableNamingConvention="flat">"#,
            esc(&self.name),
            format_uuid(&self.uuid),
            esc(&self.description)
        );
        x.push_str("  <OpMode>\n");
        for (mode, tag) in [
            (OpMode::Hrt, "HardRealTime"),
            (OpMode::Srt, "SoftRealTime"),
            (OpMode::Nrt, "NonRealTime"),
        ] {
            if self.op_modes.contains(&mode) {
                if mode == OpMode::Nrt {
                    let _ = writeln!(
                        x,
                        r#"    <{tag} defaultSteps="{}" fixedSteps="true"/>"#,
                        self.default_steps
                    );
                } else {
                    let _ = writeln!(x, "    <{tag}/>");
                }
            }
        }
        x.push_str("  </OpMode>\n  <TimeRes>\n");
        for (n, d) in &self.resolutions {
            let _ = writeln!(
                x,
                r#"    <Resolution numerator="{n}" denominator="{d}" fixed="true"/>"#
            );
        }
        x.push_str("  </TimeRes>\n");
        if let Some((n, d)) = self.heartbeat {
            let _ = writeln!(
                x,
                "  <Heartbeat>\n    <MaximumPeriodicInterval numerator=\"{n}\" denominator=\"{d}\"/>\n  </Heartbeat>"
            );
        }
        x.push_str("  <TransportProtocols>\n");
        if let Some(u) = &self.udp {
            let _ = writeln!(x, r#"    <UDP_IPv4 maxPduSize="{}">"#, u.max_pdu_size);
            let host = u
                .control_host
                .as_deref()
                .map(|h| format!(r#" host="{}""#, esc(h)))
                .unwrap_or_default();
            let port = u
                .control_port
                .map(|p| format!(r#" port="{p}""#))
                .unwrap_or_default();
            let _ = writeln!(x, "      <Control{host}{port}/>");
            let _ = writeln!(x, "      <DAT_input_output{host}>");
            write_ports(&mut x, &u.data_ports);
            x.push_str("      </DAT_input_output>\n");
            if !u.param_ports.is_empty() {
                let _ = writeln!(x, "      <DAT_parameter{host}>");
                write_ports(&mut x, &u.param_ports);
                x.push_str("      </DAT_parameter>\n");
            }
            x.push_str("    </UDP_IPv4>\n");
        }
        x.push_str("  </TransportProtocols>\n");
        let _ = writeln!(
            x,
            r#"  <CapabilityFlags canAcceptConfigPdus="true" canHandleReset="{}" canHandleVariableSteps="false" canMonitorHeartbeat="{}" canProvideLogOnRequest="false" canProvideLogOnNotification="false"/>"#,
            self.can_handle_reset, self.can_monitor_heartbeat
        );
        x.push_str("  <Variables>\n");
        for v in &self.variables {
            self.write_variable(&mut x, v);
        }
        x.push_str("  </Variables>\n</dcpSlaveDescription>\n");
        x
    }

    /// One `<Variable>` element of `to_xml`.
    fn write_variable(&self, x: &mut String, v: &Variable) {
        let desc = if v.description.is_empty() {
            String::new()
        } else {
            format!(r#" description="{}""#, esc(&v.description))
        };
        let variability = match (v.causality, v.data_type) {
            (Causality::Parameter, _) if v.tunable => "tunable",
            (Causality::Parameter, _) => "fixed",
            (_, DataType::Uint8) => "discrete",
            _ => "continuous",
        };
        let missed = v
            .max_consec_missed_pdus
            .map(|n| format!(r#" maxConsecMissedPdus="{n}""#))
            .unwrap_or_default();
        let _ = writeln!(
            x,
            r#"    <Variable name="{}" valueReference="{}" variability="{variability}"{desc}{missed}>"#,
            esc(&v.name),
            v.vr
        );
        let mut start = String::new();
        for (name, x) in [("start", v.start), ("min", v.min), ("max", v.max)] {
            if let Some(x) = x {
                let _ = write!(start, r#" {name}="{}""#, fmt_start(x, v.data_type));
            }
        }
        // The schema's assertions test these attributes as written, defaults or not.
        // `initialization="false"` is the one form of that attribute that the published
        // assertion (under XPath 2.0, with or without the schema default applied) and
        // DCPLib's reader both accept without a Dependencies element; the slaves still
        // send outputs at STC_send_outputs in INITIALIZED (docs/dcp.md).
        let extra = match v.causality {
            Causality::Output => format!(
                r#" defaultSteps="{}" fixedSteps="true" initialization="false""#,
                self.default_steps.max(1)
            ),
            _ => String::new(),
        };
        let _ = writeln!(
            x,
            "      <{c}{extra}><{t}{start}/></{c}>",
            c = v.causality.element(),
            t = type_element(v.data_type)
        );
        x.push_str("    </Variable>\n");
    }
}

/// `s` escaped for an attribute value.
fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The assertion of dcpVariable.xsd on an Output element, read with XPath 2.0's rules:
/// `(@initialization eq true() and count(./Dependencies/Run) eq 0) or @initialization eq
/// false()`. An absent attribute takes the schema default (false); a present one must be an
/// xs:boolean, and `true` may not come with run dependencies.
fn check_output_initialization(output: roxmltree::Node, what: &str) -> Result<(), DcpxError> {
    let init = match output.attribute("initialization") {
        None | Some("false") | Some("0") => false,
        Some("true") | Some("1") => true,
        Some(other) => {
            return err(format!(
                "{what}: initialization=\"{other}\" is not an xs:boolean"
            ));
        }
    };
    let run_dependencies = child(output, "Dependencies").is_some_and(|d| child(d, "Run").is_some());
    if init && run_dependencies {
        return err(format!(
            "{what}: an output with initialization=\"true\" may not list Dependencies/Run (dcpVariable.xsd: (@initialization eq true() and count(./Dependencies/Run) eq 0) or @initialization eq false())"
        ));
    }
    Ok(())
}

/// The AvailablePort / AvailablePortRange children of a DAT_input_output or DAT_parameter
/// element, as (from, to).
fn port_list(d: roxmltree::Node) -> Result<Vec<(u16, u16)>, DcpxError> {
    let mut ports = Vec::new();
    for p in d.children().filter(|c| c.is_element()) {
        let range = match p.tag_name().name() {
            "AvailablePort" => {
                let x = attr(p, "port", "AvailablePort")?.unwrap_or(0u16);
                (x, x)
            }
            "AvailablePortRange" => (
                attr(p, "from", "AvailablePortRange")?.unwrap_or(0u16),
                attr(p, "to", "AvailablePortRange")?.unwrap_or(0u16),
            ),
            _ => continue,
        };
        if range.0 > range.1 {
            return err(format!(
                "AvailablePortRange from {} > to {}",
                range.0, range.1
            ));
        }
        ports.push(range);
    }
    Ok(ports)
}

/// Writes port ranges as AvailablePort / AvailablePortRange elements.
fn write_ports(x: &mut String, ports: &[(u16, u16)]) {
    for &(a, b) in ports {
        if a == b {
            let _ = writeln!(x, r#"        <AvailablePort port="{a}"/>"#);
        } else {
            let _ = writeln!(x, r#"        <AvailablePortRange from="{a}" to="{b}"/>"#);
        }
    }
}

/// A start value as the schema's lexical form: shortest round-trip for floats, integer digits
/// for the integer types.
fn fmt_start(x: f64, t: DataType) -> String {
    match t {
        DataType::Float32 | DataType::Float64 => format!("{x:?}"),
        _ => format!("{}", x as i64),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> SlaveDescription {
        SlaveDescription {
            name: "demo".into(),
            uuid: parse_uuid("01234567-89ab-cdef-0123-456789abcdef").unwrap(),
            description: "a <demo> & more".into(),
            op_modes: vec![OpMode::Srt, OpMode::Nrt],
            resolutions: vec![(1, 1000)],
            default_steps: 2,
            heartbeat: Some((1, 100)),
            udp: Some(UdpEndpoints {
                control_host: Some("127.0.0.1".into()),
                control_port: Some(8100),
                data_ports: vec![(8100, 8100), (8101, 8110)],
                param_ports: vec![],
                max_pdu_size: 65_507,
            }),
            can_monitor_heartbeat: true,
            can_handle_reset: true,
            variables: vec![
                Variable {
                    name: "u".into(),
                    vr: 1,
                    causality: Causality::Input,
                    data_type: DataType::Float64,
                    start: Some(0.1),
                    min: Some(-2.0),
                    max: Some(2.5),
                    max_consec_missed_pdus: None,
                    tunable: false,
                    description: String::new(),
                },
                Variable {
                    name: "y".into(),
                    vr: 2,
                    causality: Causality::Output,
                    data_type: DataType::Float64,
                    start: None,
                    min: None,
                    max: None,
                    max_consec_missed_pdus: None,
                    tunable: false,
                    description: "out".into(),
                },
                Variable {
                    name: "n".into(),
                    vr: 3,
                    causality: Causality::Parameter,
                    data_type: DataType::Int32,
                    start: Some(2.0),
                    min: None,
                    max: None,
                    max_consec_missed_pdus: None,
                    tunable: false,
                    description: String::new(),
                },
            ],
        }
    }

    #[test]
    fn written_descriptions_read_back_equal() {
        let d = sample();
        let back = SlaveDescription::parse(&d.to_xml()).unwrap();
        assert_eq!(back, d);
        assert_eq!(back.heartbeat_seconds(), Some(0.01));
        assert_eq!(format_uuid(&d.uuid), "01234567-89ab-cdef-0123-456789abcdef");
    }

    #[test]
    fn the_writer_spells_out_what_the_schema_assertions_test() {
        let mut d = sample();
        d.variables.push(Variable {
            name: "flag".into(),
            vr: 4,
            causality: Causality::Output,
            data_type: DataType::Uint8,
            start: None,
            min: None,
            max: None,
            max_consec_missed_pdus: None,
            tunable: false,
            description: String::new(),
        });
        let x = d.to_xml();
        let line = |name: &str| {
            x.lines()
                .find(|l| l.contains(&format!("name=\"{name}\"")))
                .unwrap()
                .to_string()
        };
        assert!(line("n").contains(r#"variability="fixed""#), "a parameter");
        assert!(
            line("u").contains(r#"variability="continuous""#),
            "a float input"
        );
        assert!(
            line("flag").contains(r#"variability="discrete""#),
            "a uint8 output"
        );
        assert!(
            x.contains(r#"<Output defaultSteps="2" fixedSteps="true" initialization="false"><Float64/></Output>"#),
            "{x}"
        );
        // the form DCPLib's reader refuses (initialization="true" without a Dependencies
        // element) is written nowhere
        assert!(!x.contains(r#"initialization="true""#), "{x}");
        assert!(x.contains(r#"<Input><Float64 start="0.1" min="-2.0" max="2.5"/></Input>"#));
    }

    #[test]
    fn the_output_initialization_assertion_is_read_as_xpath_2_reads_it() {
        let x = sample().to_xml();
        let with = |output: &str| {
            x.replace(
                r#"<Output defaultSteps="2" fixedSteps="true" initialization="false"><Float64/></Output>"#,
                output,
            )
        };
        // absent: the schema default (false); true without run dependencies: both accepted
        for ok in [
            r#"<Output defaultSteps="2" fixedSteps="true"><Float64/></Output>"#,
            r#"<Output initialization="true"><Float64/></Output>"#,
            r#"<Output initialization="true"><Float64/><Dependencies><Initialization/></Dependencies></Output>"#,
            r#"<Output initialization="false"><Float64/><Dependencies><Run/></Dependencies></Output>"#,
        ] {
            SlaveDescription::parse(&with(ok)).unwrap_or_else(|e| panic!("{ok}: {e}"));
        }
        let e = SlaveDescription::parse(&with(
            r#"<Output initialization="true"><Float64/><Dependencies><Run/></Dependencies></Output>"#,
        ))
        .unwrap_err()
        .0;
        assert!(
            e.contains("variable y") && e.contains("Dependencies/Run"),
            "{e}"
        );
        let e =
            SlaveDescription::parse(&with(r#"<Output initialization="yes"><Float64/></Output>"#))
                .unwrap_err()
                .0;
        assert!(e.contains("not an xs:boolean"), "{e}");
    }

    #[test]
    fn max_consec_missed_pdus_round_trips_on_inputs_and_is_refused_on_outputs() {
        let mut d = sample();
        d.variables[0].max_consec_missed_pdus = Some(3);
        let x = d.to_xml();
        assert!(x.contains(r#"maxConsecMissedPdus="3""#), "{x}");
        assert_eq!(SlaveDescription::parse(&x).unwrap(), d);
        let y = d.variables.iter().position(|v| v.name == "y").unwrap();
        d.variables[0].max_consec_missed_pdus = None;
        d.variables[y].max_consec_missed_pdus = Some(1);
        let e = SlaveDescription::parse(&d.to_xml()).unwrap_err().0;
        assert!(e.contains("variable y") && e.contains("not outputs"), "{e}");
    }

    #[test]
    fn offered_data_ports_are_single_ports_and_ranges() {
        let u = sample().udp.unwrap();
        assert_eq!(u.data_ports, vec![(8100, 8100), (8101, 8110)]);
        for (port, offered) in [
            (8099, false),
            (8100, true),
            (8105, true),
            (8110, true),
            (8111, false),
        ] {
            assert_eq!(u.offers_data_port(port), offered, "port {port}");
        }
    }

    #[test]
    fn tunable_parameters_and_their_ports_round_trip_and_tunable_is_for_parameters_only() {
        let mut d = sample();
        let n = d.variables.iter().position(|v| v.name == "n").unwrap();
        d.variables[n].tunable = true;
        if let Some(u) = d.udp.as_mut() {
            u.param_ports = vec![(8100, 8100), (8200, 8210)];
        }
        let x = d.to_xml();
        assert!(
            x.contains(r#"name="n" valueReference="3" variability="tunable""#),
            "{x}"
        );
        assert!(
            x.contains("<DAT_parameter host=\"127.0.0.1\">\n        <AvailablePort port=\"8100\"/>\n        <AvailablePortRange from=\"8200\" to=\"8210\"/>\n      </DAT_parameter>\n    </UDP_IPv4>"),
            "{x}"
        );
        let back = SlaveDescription::parse(&x).unwrap();
        assert_eq!(back, d);
        let u = back.udp.unwrap();
        for (port, offered) in [(8100, true), (8101, false), (8205, true), (8211, false)] {
            assert_eq!(u.offers_param_port(port), offered, "port {port}");
        }
        // without tunable parameters the element is not written
        assert!(!sample().to_xml().contains("DAT_parameter"));
        let bad = sample().to_xml().replace(
            r#"name="u" valueReference="1" variability="continuous""#,
            r#"name="u" valueReference="1" variability="tunable""#,
        );
        let e = SlaveDescription::parse(&bad).unwrap_err().0;
        assert!(
            e.contains("variable u") && e.contains("for parameters"),
            "{e}"
        );
    }

    #[test]
    fn lookups_flags_and_boundaries() {
        let d = sample();
        assert_eq!(d.variable("u").map(|v| v.vr), Some(1));
        assert_eq!(d.variable("nope"), None);
        assert_eq!(d.by_vr(2).map(|v| v.name.as_str()), Some("y"));
        let text = d.to_xml();
        // flags: "1" is true, "false" false
        let t = text
            .replace(r#"canHandleReset="true""#, r#"canHandleReset="1""#)
            .replace(
                r#"canMonitorHeartbeat="true""#,
                r#"canMonitorHeartbeat="false""#,
            );
        let back = SlaveDescription::parse(&t).unwrap();
        assert!(back.can_handle_reset && !back.can_monitor_heartbeat);
        // min = max is a range of one value, not an error
        let one = text.replace(r#"min="-2.0" max="2.5""#, r#"min="1.0" max="1.0""#);
        assert_eq!(
            SlaveDescription::parse(&one).unwrap().variables[0].max,
            Some(1.0)
        );
        // a heartbeat with a zero numerator is refused
        let zero = text.replace(
            r#"<MaximumPeriodicInterval numerator="1" denominator="100"/>"#,
            r#"<MaximumPeriodicInterval numerator="0" denominator="100"/>"#,
        );
        assert!(
            SlaveDescription::parse(&zero)
                .unwrap_err()
                .0
                .contains("zero part")
        );
        // exactly the size limit is not refused for its size (only for not being XML)
        let at_limit = " ".repeat(MAX_DCPX_BYTES);
        let e = SlaveDescription::parse(&at_limit).unwrap_err().0;
        assert!(!e.contains("more than"), "{e}");
    }

    #[test]
    fn the_rules_xsd_1_0_cannot_say_are_checked() {
        let text = sample().to_xml();
        let cases = [
            (
                text.replace(
                    r#"name="y" valueReference="2""#,
                    r#"name="y" valueReference="1""#,
                ),
                "valueReference 1, already used by u",
            ),
            (
                text.replace(r#"name="y""#, r#"name="u""#),
                "variable u is declared twice",
            ),
            (
                text.replace(
                    r#"<Float64 start="0.1" min="-2.0" max="2.5"/>"#,
                    "<Float64/>",
                ),
                "needs a start value",
            ),
            (
                text.replace(r#"max="2.5""#, r#"max="-3""#),
                "min -2 > max -3",
            ),
            (
                text.replace(r#"denominator="1000""#, r#"denominator="0""#),
                "zero part",
            ),
            (
                text.replace(r#"from="8101" to="8110""#, r#"from="8111" to="8110""#),
                "from 8111 > to 8110",
            ),
            (
                text.replace("01234567-89ab", "0123456-789ab"),
                "is not 8-4-4-4-12 hex",
            ),
            (
                text.replace("<Float64/>", "<Float65/>"),
                "not a DCP data type",
            ),
            (
                text.replace(
                    "    <SoftRealTime/>\n    <NonRealTime defaultSteps=\"2\" fixedSteps=\"true\"/>\n",
                    "",
                ),
                "no operating mode",
            ),
            (
                text.replace("dcpMajorVersion=\"1\"", "dcpMajorVersion=\"2\""),
                "only 1",
            ),
            (
                "<fmiModelDescription/>".to_string(),
                "not <dcpSlaveDescription>",
            ),
            ("<dcp".to_string(), ""),
        ];
        for (bad, expect) in cases {
            let e = SlaveDescription::parse(&bad).expect_err(expect).to_string();
            assert!(e.contains(expect), "{e} should say {expect}");
        }
        let huge = " ".repeat(MAX_DCPX_BYTES + 1);
        assert!(
            SlaveDescription::parse(&huge)
                .unwrap_err()
                .0
                .contains("more than")
        );
    }
}
