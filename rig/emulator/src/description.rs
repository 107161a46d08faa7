//! The emulator's slave description, from the plant's variable table (generated from
//! modelDescription/RigidFlexibleArm.xml). DCP has one value-reference space, FMI one per
//! type: Real variables keep their value reference, Integer ones get 1000 + vr, Boolean ones
//! 2000 + vr (sent as uint8). Parameters become DCP parameters with the plant's start
//! values (tunable ones tunable, received on the control port), calculated parameters and outputs DCP outputs, inputs DCP inputs; the torques
//! (u1, u2) are clamped by the slave to +-`torque_limit`.

use dcp::dcpx::{Causality, UdpEndpoints, Variable};
use dcp::{DataType, OpMode, SlaveDescription};
use fmi_slave::description::{Causality as FmiCausality, Fmi2Type, Start, Variability};
use rigid_flexible_arm::description::DESCRIPTION;

/// The emulator's uuid (fixed: the proxy checks it at STC_register).
pub const UUID: &str = "6b1d0f3a-7c2e-4e59-a8d4-3f0e9b2c5a17";

/// The Control port of the shipped description.
pub const DEFAULT_PORT: u16 = 8400;

/// The torque inputs.
pub const TORQUES: [&str; 2] = ["u1", "u2"];

/// The emulator's DCP value reference of the plant variable (`ty`, `vr`): Reals keep their value
/// reference, Integers and Booleans are offset into ranges of their own, Strings have none.
pub fn dcp_vr(ty: Fmi2Type, vr: u32) -> Option<u64> {
    match ty {
        Fmi2Type::Real => Some(u64::from(vr)),
        Fmi2Type::Integer => Some(1000 + u64::from(vr)),
        Fmi2Type::Boolean => Some(2000 + u64::from(vr)),
        Fmi2Type::String => None,
    }
}

/// The description of the emulated rig on `host:port`, with torque limits of +-`torque_limit`
/// N.m and a heartbeat (master-silence limit) of `heartbeat_ms`.
pub fn arm_rig(host: &str, port: u16, torque_limit: f64, heartbeat_ms: u32) -> SlaveDescription {
    let mut variables = Vec::new();
    for v in DESCRIPTION.variables {
        let Some(vr) = dcp_vr(v.ty, v.vr) else {
            continue;
        };
        let causality = match v.causality {
            FmiCausality::Input => Causality::Input,
            FmiCausality::Output | FmiCausality::CalculatedParameter => Causality::Output,
            FmiCausality::Parameter => Causality::Parameter,
            _ => continue,
        };
        let data_type = match v.ty {
            Fmi2Type::Real => DataType::Float64,
            Fmi2Type::Integer => DataType::Int32,
            _ => DataType::Uint8,
        };
        let start = match (causality, v.start) {
            (Causality::Output, _) => None,
            (_, Start::Real(x)) => Some(x),
            (_, Start::Integer(i)) => Some(f64::from(i)),
            (_, Start::Boolean(b)) => Some(f64::from(u8::from(b))),
            _ => Some(0.0),
        };
        let torque = TORQUES.contains(&v.name);
        variables.push(Variable {
            name: v.name.to_string(),
            vr,
            causality,
            data_type,
            start,
            min: if torque { Some(-torque_limit) } else { None },
            max: if torque { Some(torque_limit) } else { None },
            max_consec_missed_pdus: None,
            tunable: causality == Causality::Parameter && v.variability == Variability::Tunable,
            description: v.description.to_string(),
        });
    }
    // tunable parameters arrive on the control port, as the inputs do
    let param_ports = if variables.iter().any(|v| v.tunable) {
        vec![(port, port)]
    } else {
        Vec::new()
    };
    SlaveDescription {
        name: "RigidFlexibleArmRig".into(),
        uuid: dcp::dcpx::parse_uuid(UUID).expect("a valid literal"),
        description: "The two-link rigid-flexible arm rig (or its emulator): inputs are the joint torques and disturbances, outputs what the plant FMU outputs".into(),
        op_modes: vec![OpMode::Srt, OpMode::Nrt],
        resolutions: vec![(1, 1000)],
        default_steps: 2,
        heartbeat: Some((heartbeat_ms.max(1), 1000)),
        udp: Some(UdpEndpoints {
            control_host: Some(host.to_string()),
            control_port: Some(port),
            data_ports: vec![(port, port)],
            param_ports,
            max_pdu_size: 65_507,
        }),
        can_monitor_heartbeat: true,
        can_handle_reset: true,
        variables,
    }
}

/// The description shipped with RigProxy.fmu (resources/RigidFlexibleArmRig.dcpx): the
/// emulator on 127.0.0.1:8400, +-1000 N.m, a 500 ms heartbeat.
pub fn shipped() -> SlaveDescription {
    arm_rig("127.0.0.1", DEFAULT_PORT, 1000.0, 500)
}
