//! Which proxy variable goes to which slave variable: matched by name against the slave's
//! description, so that the proxy drives any DCP slave that names its variables like the
//! plant (a third-party rig offers a subset). Rules (docs/dcp.md, "RigProxy.fmu"):
//! - a proxy input goes to the slave input of the same name; a proxy output or calculated
//!   parameter comes from the slave output of that name; a proxy parameter is sent with
//!   CFG_parameter to the slave parameter of that name; a proxy parameter that is tunable,
//!   matched with a slave parameter its description declares tunable, is also configured
//!   with CFG_tunable_parameter, and a change during the run goes out as DAT_parameter;
//! - a proxy variable the slave does not offer keeps its start value, and is listed at
//!   initialisation (`Ports::missing`);
//! - a slave input no proxy input feeds is an error (the slave would run on its start value
//!   without anyone knowing), and so is a name with the wrong causality or a type that
//!   cannot carry the FMI type.

use dcp::dcpx::{Causality as DcpCausality, SlaveDescription};
use dcp::{Binding, DataType};
use fmi_slave::description::{Causality, Fmi2Type, ModelDescription, Variability, Variable};

/// A proxy variable and the slave variable it is matched with.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Port {
    /// The FMI type.
    pub ty: Fmi2Type,
    /// The proxy's value reference.
    pub fmi_vr: u32,
    /// The slave's value reference.
    pub dcp_vr: u64,
    /// The DCP type the value travels as.
    pub data_type: DataType,
}

/// The proxy's variables matched with the slave's.
#[derive(Clone, Debug, Default)]
pub struct Ports {
    /// Proxy inputs sent with each step.
    pub inputs: Vec<Port>,
    /// Proxy outputs (and calculated parameters) received.
    pub outputs: Vec<Port>,
    /// Proxy parameters sent in configuration.
    pub parameters: Vec<Port>,
    /// The tunable ones among them that the slave also declares tunable: sent again with
    /// DAT_parameter when they change during the run.
    pub tunables: Vec<Port>,
    /// Proxy variables the slave does not offer (they keep their start values).
    pub missing: Vec<&'static str>,
}

fn carries(ty: Fmi2Type, t: DataType) -> bool {
    use DataType::*;
    match ty {
        Fmi2Type::Real => matches!(t, Float64 | Float32),
        Fmi2Type::Integer => matches!(t, Int8 | Int16 | Int32 | Uint8 | Uint16),
        Fmi2Type::Boolean => matches!(t, Uint8),
        Fmi2Type::String => false,
    }
}

/// Matches the proxy's variables (all but its own `rig_*` parameters) with the slave's.
pub fn match_ports(md: &ModelDescription, slave: &SlaveDescription) -> Result<Ports, String> {
    let mut ports = Ports::default();
    let own = |v: &Variable| v.name.starts_with("rig_");
    for v in md.variables.iter().filter(|v| !own(v)) {
        let want = match v.causality {
            Causality::Input => DcpCausality::Input,
            Causality::Output | Causality::CalculatedParameter => DcpCausality::Output,
            Causality::Parameter => DcpCausality::Parameter,
            _ => continue,
        };
        let Some(s) = slave.variable(v.name) else {
            ports.missing.push(v.name);
            continue;
        };
        if s.causality != want {
            return Err(format!(
                "the slave's {} is a {:?}, but the proxy's {} is a {:?} (it needs a slave {:?})",
                s.name, s.causality, v.name, v.causality, want
            ));
        }
        if !carries(v.ty, s.data_type) {
            return Err(format!(
                "the slave's {} is {:?}, which cannot carry the proxy's {} variable {}",
                s.name,
                s.data_type,
                v.ty.name(),
                v.name
            ));
        }
        let port = Port {
            ty: v.ty,
            fmi_vr: v.vr,
            dcp_vr: s.vr,
            data_type: s.data_type,
        };
        match want {
            DcpCausality::Input => ports.inputs.push(port),
            DcpCausality::Output => ports.outputs.push(port),
            DcpCausality::Parameter => {
                if v.variability == Variability::Tunable && s.tunable {
                    ports.tunables.push(port);
                }
                ports.parameters.push(port);
            }
        }
    }
    for s in slave
        .variables
        .iter()
        .filter(|s| s.causality == DcpCausality::Input)
    {
        if !ports.inputs.iter().any(|p| p.dcp_vr == s.vr) {
            return Err(format!(
                "the slave's input {} has no proxy input of that name to feed it",
                s.name
            ));
        }
    }
    Ok(ports)
}

impl Ports {
    /// The DCP binding for these ports, with the parameter values `value` gives.
    pub fn binding(&self, mut value: impl FnMut(&Port) -> f64) -> Binding {
        Binding {
            inputs: self
                .inputs
                .iter()
                .map(|p| (p.dcp_vr, p.data_type))
                .collect(),
            outputs: self
                .outputs
                .iter()
                .map(|p| (p.dcp_vr, p.data_type))
                .collect(),
            parameters: self
                .parameters
                .iter()
                .map(|p| (p.dcp_vr, p.data_type, value(p)))
                .collect(),
            tunables: self
                .tunables
                .iter()
                .map(|p| (p.dcp_vr, p.data_type))
                .collect(),
        }
    }
}
