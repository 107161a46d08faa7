//! The checks and effects of every request: each CFG_ against the slave description, each
//! STC_ through the state table, and the completeness of the configuration before STC_prepare.

use super::*;
use crate::dcpx::{UdpEndpoints, Variable};
use crate::pdu::Ipv4Endpoint;

impl Slave {
    /// Checks and carries out a request; returns the response to send, or the error code. An
    /// INF_ request is answered with what it asks; a CFG_ one is carried out in Configuration
    /// only (`configure`); an STC_ one goes through the state table (`control`).
    pub(super) fn execute(
        &mut self,
        pdu: &Pdu,
        bind: &mut dyn FnMut(u16) -> bool,
    ) -> Result<Pdu, ErrorCode> {
        let seq = pdu.request_header().map_or(0, |h| h.pdu_seq_id);
        match pdu {
            Pdu::InfState { .. } => {
                return Ok(Pdu::RspStateAck {
                    resp_seq_id: seq,
                    sender: self.id,
                    state_id: self.state as u8,
                });
            }
            Pdu::InfError { .. } => {
                return Ok(Pdu::RspErrorAck {
                    resp_seq_id: seq,
                    sender: self.id,
                    error_code: self.last_error as u16,
                });
            }
            Pdu::InfLog { .. } => return Err(ErrorCode::NotSupportedLogOnRequest),
            _ => {}
        }
        if (type_id::CFG_TIME_RES..=type_id::CFG_SCOPE).contains(&pdu.type_id()) {
            if self.state != State::Configuration {
                return Err(ErrorCode::ProtocolErrorPduNotAllowedInThisState);
            }
            self.configure(pdu, bind)?;
        } else {
            self.control(pdu)?;
        }
        Ok(Pdu::RspAck {
            resp_seq_id: seq,
            sender: self.id,
        })
    }

    /// A CFG_ request in Configuration, each checked against the slave description when it
    /// arrives.
    fn configure(&mut self, pdu: &Pdu, bind: &mut dyn FnMut(u16) -> bool) -> Result<(), ErrorCode> {
        let desc = &self.settings.description;
        match pdu {
            Pdu::CfgTimeRes {
                numerator,
                denominator,
                ..
            } => {
                if !desc.resolutions.contains(&(*numerator, *denominator)) {
                    return Err(ErrorCode::InvalidTimeResolution);
                }
                self.config.time_res = Some((*numerator, *denominator));
            }
            Pdu::CfgSteps { steps, data_id, .. } => {
                if *steps == 0 {
                    return Err(ErrorCode::InvalidSteps);
                }
                self.config.steps.insert(*data_id, *steps);
            }
            Pdu::CfgInput {
                data_id,
                pos,
                target_vr,
                source_data_type,
                ..
            } => {
                let t = checked_type(desc, *target_vr, *source_data_type, |v| {
                    v.causality == Causality::Input
                })?;
                place(&mut self.config.inputs, *data_id, *pos, *target_vr, t)?;
            }
            Pdu::CfgOutput {
                data_id,
                pos,
                source_vr,
                ..
            } => {
                desc.by_vr(*source_vr)
                    .filter(|v| v.causality == Causality::Output && payload::supported(v.data_type))
                    .ok_or(ErrorCode::InvalidValueReference)?;
                let elsewhere = self.config.outputs.iter().any(|(&id, m)| {
                    m.iter()
                        .any(|(&q, &vr)| vr == *source_vr && (id, q) != (*data_id, *pos))
                });
                if elsewhere {
                    return Err(ErrorCode::InvalidValueReference);
                }
                self.config
                    .outputs
                    .entry(*data_id)
                    .or_default()
                    .insert(*pos, *source_vr);
            }
            Pdu::CfgScope { data_id, scope, .. } => {
                let s = Scope::from_repr(*scope).ok_or(ErrorCode::InvalidScope)?;
                self.config.scopes.insert(*data_id, s);
            }
            Pdu::CfgTargetNetworkInformation {
                data_id, endpoint, ..
            } => {
                if endpoint.transport_protocol != 0 {
                    return Err(ErrorCode::InvalidTransportProtocol);
                }
                if endpoint.port == 0 {
                    return Err(ErrorCode::InvalidNetworkInformation);
                }
                self.config.targets.insert(*data_id, endpoint.socket_addr());
            }
            Pdu::CfgSourceNetworkInformation {
                data_id, endpoint, ..
            } => {
                let offered = |u: &UdpEndpoints, port| u.offers_data_port(port);
                let port = self.receive_port(endpoint, offered, false, bind)?;
                self.config.sources.insert(*data_id, port);
            }
            Pdu::CfgParameter {
                parameter_vr,
                source_data_type,
                payload: bytes,
                ..
            } => {
                let v = desc
                    .by_vr(*parameter_vr)
                    .filter(|v| v.causality == Causality::Parameter)
                    .ok_or(ErrorCode::InvalidValueReference)?;
                let t = DataType::from_repr(*source_data_type)
                    .filter(|&t| t == v.data_type)
                    .ok_or(ErrorCode::InvalidSourceDataType)?;
                let x = payload::read(&[t], bytes).map_err(|_| ErrorCode::InvalidPayload)?;
                self.values.insert(*parameter_vr, x[0]);
            }
            Pdu::CfgClear { .. } => self.reset_run(),
            Pdu::CfgTunableParameter {
                param_id,
                pos,
                parameter_vr,
                source_data_type,
                ..
            } => {
                let t = checked_type(desc, *parameter_vr, *source_data_type, |v| {
                    v.causality == Causality::Parameter && v.tunable
                })?;
                place(&mut self.config.tunables, *param_id, *pos, *parameter_vr, t)?;
            }
            Pdu::CfgParamNetworkInformation {
                param_id, endpoint, ..
            } => {
                let offered = |u: &UdpEndpoints, port| u.offers_param_port(port);
                let port = self.receive_port(endpoint, offered, true, bind)?;
                self.config.param_sources.insert(*param_id, port);
            }
            // CFG_logging and any CFG_ the table may gain
            _ => return Err(ErrorCode::NotSupportedPdu),
        }
        Ok(())
    }

    /// The port a CFG_source_network_information or CFG_param_network_information names, if
    /// data can arrive there: the control port (one socket: data keep their order with the
    /// requests), or a port the description offers (`offered`) that is already open for
    /// inputs (or, with `parameters`, for tunable parameters too) or that the I/O layer can
    /// open (`bind`).
    fn receive_port(
        &self,
        endpoint: &Ipv4Endpoint,
        offered: impl Fn(&UdpEndpoints, u16) -> bool,
        parameters: bool,
        bind: &mut dyn FnMut(u16) -> bool,
    ) -> Result<u16, ErrorCode> {
        if endpoint.transport_protocol != 0 {
            return Err(ErrorCode::InvalidTransportProtocol);
        }
        let port = endpoint.port;
        let desc = &self.settings.description;
        let offered = desc.udp.as_ref().is_some_and(|u| offered(u, port));
        let open = |p: &u16| *p == port;
        let usable = port == self.settings.local_port
            || (port != 0
                && offered
                && (self.config.sources.values().any(open)
                    || (parameters && self.config.param_sources.values().any(open))
                    || bind(port)));
        if usable {
            Ok(port)
        } else {
            Err(ErrorCode::InvalidNetworkInformation)
        }
    }

    /// An STC_ request: the state table (section 3.2.5) and each one's own checks.
    fn control(&mut self, pdu: &Pdu) -> Result<(), ErrorCode> {
        let desc = &self.settings.description;
        match pdu {
            Pdu::StcRegister {
                slave_uuid,
                op_mode,
                major_version,
                ..
            } => {
                slave_state::on_request(self.state, type_id::STC_REGISTER, OpMode::Nrt)?;
                if *slave_uuid != desc.uuid {
                    return Err(ErrorCode::InvalidUuid);
                }
                if *major_version != 1 {
                    return Err(ErrorCode::InvalidMajorVersion);
                }
                let mode = OpMode::from_repr(*op_mode)
                    .filter(|m| desc.op_modes.contains(m) && *m != OpMode::Hrt)
                    .ok_or(ErrorCode::InvalidOpMode)?;
                self.op_mode = mode;
            }
            Pdu::StcPrepare { .. } => {
                slave_state::on_request(self.state, type_id::STC_PREPARE, self.op_mode)?;
                self.check_complete()?;
            }
            Pdu::StcDoStep { steps, .. } => {
                slave_state::on_request(self.state, type_id::STC_DO_STEP, self.op_mode)?;
                if *steps == 0 {
                    return Err(ErrorCode::InvalidSteps);
                }
                let stale = self.config.inputs.keys().any(|id| {
                    let run = !matches!(self.config.scopes.get(id), Some(Scope::Initialization));
                    run && !self.fresh.get(id).copied().unwrap_or(false)
                });
                if stale {
                    return Err(ErrorCode::ProtocolErrorGeneric);
                }
            }
            Pdu::StcRun { time, .. } => {
                slave_state::on_request(self.state, type_id::STC_RUN, self.op_mode)?;
                if *time < 0 {
                    return Err(ErrorCode::InvalidStartTime);
                }
            }
            other => {
                slave_state::on_request(self.state, other.type_id(), self.op_mode)?;
            }
        }
        Ok(())
    }

    pub(super) fn check_complete(&self) -> Result<(), ErrorCode> {
        let c = &self.config;
        if c.time_res.is_none() {
            return Err(ErrorCode::IncompleteConfigTimeResolution);
        }
        let ids: Vec<u16> = c.inputs.keys().chain(c.outputs.keys()).copied().collect();
        if ids.iter().any(|id| !c.scopes.contains_key(id)) {
            return Err(ErrorCode::IncompleteConfigScope);
        }
        if c.outputs.keys().any(|id| !c.steps.contains_key(id)) {
            return Err(ErrorCode::IncompleteConfigSteps);
        }
        let gap_free =
            |keys: &mut dyn Iterator<Item = u16>| keys.enumerate().all(|(k, p)| k == p as usize);
        if !c.inputs.values().all(|m| gap_free(&mut m.keys().copied())) {
            return Err(ErrorCode::IncompleteConfigGapInputPos);
        }
        if !c.outputs.values().all(|m| gap_free(&mut m.keys().copied())) {
            return Err(ErrorCode::IncompleteConfigGapOutputPos);
        }
        if c.outputs.keys().any(|id| !c.targets.contains_key(id)) {
            return Err(ErrorCode::IncompleteConfigNwInfoOutput);
        }
        if c.inputs.keys().any(|id| !c.sources.contains_key(id)) {
            return Err(ErrorCode::IncompleteConfigNwInfoInput);
        }
        if !c
            .tunables
            .values()
            .all(|m| gap_free(&mut m.keys().copied()))
        {
            return Err(ErrorCode::IncompleteConfigGapTunablePos);
        }
        if c.tunables
            .keys()
            .any(|id| !c.param_sources.contains_key(id))
        {
            return Err(ErrorCode::IncompleteConfigNwInfoTunable);
        }
        // every input and output of the description is configured at most once
        let mut seen = std::collections::HashSet::new();
        let all_in = c.inputs.values().flat_map(|m| m.values().map(|x| x.0));
        let all_out = c.outputs.values().flat_map(|m| m.values().copied());
        for vr in all_in.chain(all_out) {
            if !seen.insert(vr) {
                return Err(ErrorCode::InvalidValueReference);
            }
        }
        Ok(())
    }
}

/// The type a CFG_input or CFG_tunable_parameter gives the variable `vr`: it must be a
/// variable of the description that `wanted` accepts, of that type, and one the payloads carry.
fn checked_type(
    desc: &SlaveDescription,
    vr: u64,
    source_data_type: u8,
    wanted: impl Fn(&Variable) -> bool,
) -> Result<DataType, ErrorCode> {
    let v = desc
        .by_vr(vr)
        .filter(|v| wanted(v))
        .ok_or(ErrorCode::InvalidValueReference)?;
    DataType::from_repr(source_data_type)
        .filter(|&t| t == v.data_type && payload::supported(t))
        .ok_or(ErrorCode::InvalidSourceDataType)
}

/// Puts `vr` at position `pos` of the payload `id` (inputs or tunable parameters): each
/// variable once, at one place, so the configuration stays as small as the description
/// whatever a master sends.
fn place(
    map: &mut BTreeMap<u16, BTreeMap<u16, (u64, DataType)>>,
    id: u16,
    pos: u16,
    vr: u64,
    t: DataType,
) -> Result<(), ErrorCode> {
    let elsewhere = map
        .iter()
        .any(|(&i, m)| m.iter().any(|(&q, x)| x.0 == vr && (i, q) != (id, pos)));
    if elsewhere {
        return Err(ErrorCode::InvalidValueReference);
    }
    map.entry(id).or_default().insert(pos, (vr, t));
    Ok(())
}
