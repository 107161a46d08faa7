//! The master's protocol state toward one slave (sequence ids, the slave's state as last seen,
//! the data and parameter sequences, the heartbeat, the counters) and what it does without
//! waiting: the checks of a binding against the slave description, the PDUs of inputs and
//! tunable parameters, sealing and queueing a datagram. The operations that wait are in
//! `operations`, `request` and `configure`; they run as the session's coroutine.

use super::PARAMETER_COPIES;
use super::wire::WireEnd;
use super::{Binding, INPUT_DATA_ID, LinkError, MasterCounters, MasterSettings, PARAM_ID};
use crate::auth::{AuthCounters, Authenticator, Direction};
use crate::dcpx::{Causality, SlaveDescription};
use crate::ids::{DataType, ErrorCode, State};
use crate::payload;
use crate::pdu::Pdu;
use std::net::SocketAddrV4;
use std::time::{Duration, Instant};

/// The master's state toward one slave.
pub(super) struct Link {
    pub wire: WireEnd,
    pub s: MasterSettings,
    /// The address the slave sends the outputs to (CFG_target_network_information).
    pub reply_to: SocketAddrV4,
    pub seq: u16,
    pub register_seq: u16,
    pub state: State,
    pub input_types: Vec<DataType>,
    pub output_types: Vec<DataType>,
    pub in_seq: u16,
    pub out_last: Option<u16>,
    pub outputs: Vec<f64>,
    pub fresh_outputs: bool,
    pub counters: MasterCounters,
    pub last_error_code: ErrorCode,
    pub auth: Option<Authenticator>,
    /// The heartbeat period in force (None: none).
    pub heartbeat: Option<Duration>,
    /// When the last INF_state was sent.
    pub last_beat: Instant,
    /// States the slave reported (notifications and INF_state answers), counted.
    pub state_reports: u64,
    pub tunable_types: Vec<DataType>,
    /// The tunable parameters' values as last set (bit patterns compared for a change).
    pub tunable_values: Vec<f64>,
    pub param_seq: u16,
    /// The newest DAT_parameter and how many more steps send it.
    pub param_pdu: Option<Vec<u8>>,
    pub param_copies_left: u32,
}

impl Link {
    /// The link for `binding`, checked against the slave description (operating mode, time
    /// resolution, every variable's causality and type); nothing is sent yet.
    pub fn new(
        s: MasterSettings,
        reply_to: SocketAddrV4,
        desc: &SlaveDescription,
        binding: &Binding,
        wire: WireEnd,
    ) -> Result<Link, LinkError> {
        check(&s, desc, binding)?;
        let tunable_values = binding
            .tunables
            .iter()
            .map(|&(vr, _)| {
                let set = binding.parameters.iter().find(|p| p.0 == vr).map(|p| p.2);
                set.or_else(|| desc.by_vr(vr).and_then(|v| v.start))
                    .unwrap_or(0.0)
            })
            .collect();
        let auth = match &s.key {
            None => None,
            Some(k) => {
                Some(Authenticator::new(k, Direction::MasterToSlave).map_err(LinkError::Config)?)
            }
        };
        let now = wire.now();
        Ok(Link {
            wire,
            auth,
            reply_to,
            input_types: binding.inputs.iter().map(|x| x.1).collect(),
            output_types: binding.outputs.iter().map(|x| x.1).collect(),
            s,
            seq: 0,
            register_seq: 0,
            state: State::Alive,
            in_seq: 0,
            out_last: None,
            outputs: vec![0.0; binding.outputs.len()],
            fresh_outputs: false,
            counters: MasterCounters::default(),
            last_error_code: ErrorCode::None,
            heartbeat: None,
            last_beat: now,
            state_reports: 0,
            tunable_types: binding.tunables.iter().map(|x| x.1).collect(),
            tunable_values,
            param_seq: 0,
            param_pdu: None,
            param_copies_left: 0,
        })
    }

    /// The driver's time at its last call.
    pub fn now(&self) -> Instant {
        self.wire.now()
    }

    /// Datagrams the authenticated mode dropped.
    pub fn auth_counters(&self) -> AuthCounters {
        self.auth.as_ref().map(|a| a.counters).unwrap_or_default()
    }

    /// Queues one PDU's bytes (sealed in the authenticated mode).
    pub fn send(&mut self, pdu: &[u8], to: SocketAddrV4) -> Result<(), LinkError> {
        let bytes = match self.auth.as_mut() {
            Some(a) => a.seal(pdu),
            None => pdu.to_vec(),
        };
        self.wire.send(bytes, to)
    }

    /// New values of the binding's tunable parameters (`Master::set_tunables`).
    pub fn set_tunables(&mut self, values: &[f64]) -> Result<bool, LinkError> {
        if values.len() != self.tunable_types.len() {
            return Err(LinkError::Config(format!(
                "{} tunable parameter values for {} configured tunable parameters",
                values.len(),
                self.tunable_types.len()
            )));
        }
        let same = values
            .iter()
            .zip(&self.tunable_values)
            .all(|(a, b)| a.to_bits() == b.to_bits());
        if same {
            return Ok(false);
        }
        let mut bytes = Vec::with_capacity(8 * values.len());
        for (&t, &x) in self.tunable_types.iter().zip(values) {
            payload::put(&mut bytes, t, x);
        }
        let pdu = Pdu::DatParameter {
            pdu_seq_id: self.param_seq,
            param_id: PARAM_ID,
            payload: bytes,
        };
        self.param_seq = self.param_seq.wrapping_add(1);
        self.param_pdu = Some(pdu.encode());
        self.param_copies_left = PARAMETER_COPIES;
        self.tunable_values = values.to_vec();
        Ok(true)
    }

    /// The newest DAT_parameter, while it has copies left to send (`set_tunables`).
    pub fn send_parameters(&mut self) -> Result<(), LinkError> {
        if self.param_copies_left == 0 {
            return Ok(());
        }
        let Some(bytes) = self.param_pdu.clone() else {
            return Ok(());
        };
        self.param_copies_left -= 1;
        self.counters.parameter_pdus += 1;
        let to = SocketAddrV4::new(*self.s.slave.ip(), self.s.slave_param_port);
        self.send(&bytes, to)
    }

    /// The input PDU for these values with the next data sequence id (None without inputs).
    pub fn input_pdu(&mut self, inputs: &[f64]) -> Result<Option<Vec<u8>>, LinkError> {
        if self.input_types.is_empty() {
            return Ok(None);
        }
        if inputs.len() != self.input_types.len() {
            return Err(LinkError::Config(format!(
                "{} input values for {} configured inputs",
                inputs.len(),
                self.input_types.len()
            )));
        }
        let mut bytes = Vec::with_capacity(8 * inputs.len());
        for (&t, &x) in self.input_types.iter().zip(inputs) {
            payload::put(&mut bytes, t, x);
        }
        let pdu = Pdu::DatInputOutput {
            pdu_seq_id: self.in_seq,
            data_id: INPUT_DATA_ID,
            payload: bytes,
        };
        self.in_seq = self.in_seq.wrapping_add(1);
        Ok(Some(pdu.encode()))
    }

    pub fn send_input_pdu(&mut self, pdu: Option<&[u8]>) -> Result<(), LinkError> {
        match pdu {
            Some(bytes) => {
                let to = SocketAddrV4::new(*self.s.slave.ip(), self.s.slave_data_port);
                self.send(bytes, to)
            }
            None => Ok(()),
        }
    }

    pub fn send_inputs(&mut self, inputs: &[f64]) -> Result<(), LinkError> {
        let pdu = self.input_pdu(inputs)?;
        self.send_input_pdu(pdu.as_deref())
    }

    pub fn set_state(&mut self, s: u8) {
        if let Some(st) = State::from_repr(s) {
            self.state = st;
            self.state_reports += 1;
        }
    }
}

/// The binding checked against the slave description and the settings.
fn check(s: &MasterSettings, desc: &SlaveDescription, binding: &Binding) -> Result<(), LinkError> {
    if !desc.op_modes.contains(&s.op_mode) {
        return Err(LinkError::Config(format!(
            "the slave {} does not offer operating mode {:?} (it offers {:?})",
            desc.name, s.op_mode, desc.op_modes
        )));
    }
    if !desc.resolutions.contains(&s.time_res) {
        return Err(LinkError::Config(format!(
            "the slave {} does not offer the time resolution {}/{} s (it offers {:?})",
            desc.name, s.time_res.0, s.time_res.1, desc.resolutions
        )));
    }
    for (what, list, want) in [
        ("input", &binding.inputs, Causality::Input),
        ("output", &binding.outputs, Causality::Output),
    ] {
        for &(vr, t) in list.iter() {
            let ok = desc
                .by_vr(vr)
                .is_some_and(|v| v.causality == want && v.data_type == t);
            if !ok || !payload::supported(t) {
                return Err(LinkError::Config(format!(
                    "the slave {} has no {what} with value reference {vr} of type {t:?}",
                    desc.name
                )));
            }
        }
    }
    for &(vr, t) in &binding.tunables {
        let ok = desc
            .by_vr(vr)
            .is_some_and(|v| v.causality == Causality::Parameter && v.tunable && v.data_type == t);
        if !ok || !payload::supported(t) {
            return Err(LinkError::Config(format!(
                "the slave {} has no tunable parameter with value reference {vr} of type {t:?}",
                desc.name
            )));
        }
    }
    Ok(())
}
