//! The configuration of a connected slave: STC_register, every CFG_ request the binding
//! needs (time resolution, steps, inputs, outputs, scopes, network information, tunable
//! parameters), STC_prepare and STC_configure; and the abandonment of a link that failed.

use super::*;

impl Master {
    /// The body of `connect` once the socket is bound and the binding checked.
    pub(super) fn register_and_configure(
        &mut self,
        desc: &SlaveDescription,
        binding: &Binding,
        reply_to: SocketAddrV4,
    ) -> Result<(), LinkError> {
        let m = self;
        let rx = m.s.slave_id;
        let uuid = desc.uuid;
        let op_mode = m.s.op_mode as u8;
        m.register_seq = m.seq;
        m.stc("STC_register", |seq, st| Pdu::StcRegister {
            pdu_seq_id: seq,
            receiver: rx,
            state_id: st,
            slave_uuid: uuid,
            op_mode,
            major_version: 1,
            minor_version: 0,
        })?;
        m.heartbeat = m.s.heartbeat_period.or_else(|| {
            desc.heartbeat_seconds()
                .map(|t| Duration::from_secs_f64(t / 2.0))
        });
        m.last_beat = Instant::now();
        m.wait_state(State::Configuration)?;
        let (n, d) = m.s.time_res;
        m.cfg("CFG_time_res", |seq| Pdu::CfgTimeRes {
            pdu_seq_id: seq,
            receiver: rx,
            numerator: n,
            denominator: d,
        })?;
        m.configure_inputs(&binding.inputs)?;
        m.configure_outputs(&binding.outputs, reply_to)?;
        m.configure_parameters(binding)?;
        m.stc("STC_prepare", |seq, st| Pdu::StcPrepare {
            pdu_seq_id: seq,
            receiver: rx,
            state_id: st,
        })?;
        m.wait_state(State::Prepared)?;
        m.stc("STC_configure", |seq, st| Pdu::StcConfigure {
            pdu_seq_id: seq,
            receiver: rx,
            state_id: st,
        })?;
        m.wait_state(State::Configured)
    }

    /// CFG_input for each input, then its scope and where the slave receives them.
    fn configure_inputs(&mut self, inputs: &[(u64, DataType)]) -> Result<(), LinkError> {
        if inputs.is_empty() {
            return Ok(());
        }
        let m = self;
        let rx = m.s.slave_id;
        let endpoint_slave = Ipv4Endpoint::new(
            TransportProtocol::UdpIpv4 as u8,
            SocketAddrV4::new(*m.s.slave.ip(), m.s.slave_data_port),
        );
        for (pos, &(vr, t)) in inputs.iter().enumerate() {
            m.cfg("CFG_input", |seq| Pdu::CfgInput {
                pdu_seq_id: seq,
                receiver: rx,
                data_id: INPUT_DATA_ID,
                pos: pos as u16,
                target_vr: vr,
                source_data_type: t as u8,
            })?;
        }
        m.cfg("CFG_scope", |seq| Pdu::CfgScope {
            pdu_seq_id: seq,
            receiver: rx,
            data_id: INPUT_DATA_ID,
            scope: Scope::InitializationRunNonRealTime as u8,
        })?;
        m.cfg("CFG_source_network_information", |seq| {
            Pdu::CfgSourceNetworkInformation {
                pdu_seq_id: seq,
                receiver: rx,
                data_id: INPUT_DATA_ID,
                endpoint: endpoint_slave,
            }
        })?;
        Ok(())
    }

    /// CFG_output for each output, then their steps, scope and where the master receives them.
    fn configure_outputs(
        &mut self,
        outputs: &[(u64, DataType)],
        reply_to: SocketAddrV4,
    ) -> Result<(), LinkError> {
        if outputs.is_empty() {
            return Ok(());
        }
        let m = self;
        let rx = m.s.slave_id;
        let endpoint_master = Ipv4Endpoint::new(TransportProtocol::UdpIpv4 as u8, reply_to);
        for (pos, &(vr, _)) in outputs.iter().enumerate() {
            m.cfg("CFG_output", |seq| Pdu::CfgOutput {
                pdu_seq_id: seq,
                receiver: rx,
                data_id: OUTPUT_DATA_ID,
                pos: pos as u16,
                source_vr: vr,
            })?;
        }
        let steps = m.s.steps;
        m.cfg("CFG_steps", |seq| Pdu::CfgSteps {
            pdu_seq_id: seq,
            receiver: rx,
            steps,
            data_id: OUTPUT_DATA_ID,
        })?;
        m.cfg("CFG_scope", |seq| Pdu::CfgScope {
            pdu_seq_id: seq,
            receiver: rx,
            data_id: OUTPUT_DATA_ID,
            scope: Scope::InitializationRunNonRealTime as u8,
        })?;
        m.cfg("CFG_target_network_information", |seq| {
            Pdu::CfgTargetNetworkInformation {
                pdu_seq_id: seq,
                receiver: rx,
                data_id: OUTPUT_DATA_ID,
                endpoint: endpoint_master,
            }
        })?;
        Ok(())
    }

    /// CFG_parameter for each parameter value, CFG_tunable_parameter for each tunable one and
    /// where the slave receives their DAT_parameter.
    fn configure_parameters(&mut self, binding: &Binding) -> Result<(), LinkError> {
        let m = self;
        let rx = m.s.slave_id;
        for &(vr, t, x) in &binding.parameters {
            let mut bytes = Vec::with_capacity(8);
            payload::put(&mut bytes, t, x);
            m.cfg("CFG_parameter", |seq| Pdu::CfgParameter {
                pdu_seq_id: seq,
                receiver: rx,
                parameter_vr: vr,
                source_data_type: t as u8,
                payload: bytes.clone(),
            })?;
        }
        if !binding.tunables.is_empty() {
            for (pos, &(vr, t)) in binding.tunables.iter().enumerate() {
                m.cfg("CFG_tunable_parameter", |seq| Pdu::CfgTunableParameter {
                    pdu_seq_id: seq,
                    receiver: rx,
                    param_id: PARAM_ID,
                    pos: pos as u16,
                    parameter_vr: vr,
                    source_data_type: t as u8,
                })?;
            }
            let endpoint_param = Ipv4Endpoint::new(
                TransportProtocol::UdpIpv4 as u8,
                SocketAddrV4::new(*m.s.slave.ip(), m.s.slave_param_port),
            );
            m.cfg("CFG_param_network_information", |seq| {
                Pdu::CfgParamNetworkInformation {
                    pdu_seq_id: seq,
                    receiver: rx,
                    param_id: PARAM_ID,
                    endpoint: endpoint_param,
                }
            })?;
        }
        Ok(())
    }

    /// After a failed `connect`: takes the slave back to ALIVE if it registered this master,
    /// best effort, each request sent twice at most, so that the next master (a reset
    /// importer's, on a new socket) finds it free instead of held for the slave's forget time.
    /// Without it, a master whose wait for the answer to STC_register ended before the answer
    /// came left the slave registered to a socket that was gone, and the next STC_register
    /// went unanswered (`a_connection_that_gave_up_leaves_the_rig_free_for_the_next_one` in
    /// rig/emulator/tests/proxy_link.rs; seen once in the proxy's random call sequences). A
    /// slave that never registered this master refuses what is sent, or never sees it.
    pub(super) fn abandon(&mut self, why: &LinkError) {
        if self.state == State::Alive && !matches!(why, LinkError::Timeout { .. }) {
            // STC_register was refused (a taken slave, another UUID, ...): nothing registered
            return;
        }
        if matches!(why, LinkError::Timeout { .. }) {
            // the unanswered request may have been executed and its answer lost: count it
            // done (with its own id, a slave of this project would answer the copy of a
            // request it executed, and DCPLib's would call it done, without executing this one)
            self.seq = self.seq.wrapping_add(1);
        }
        if self.state == State::Alive {
            // the lost answer may be STC_register's: the slave is then in CONFIGURATION
            self.state = State::Configuration;
        }
        // one resend at most: a dead or mute slave costs little more than the failed request
        self.s.retries = self.s.retries.min(1);
        for _ in 0..2 {
            if self.state != State::Configuration {
                let _ = self.stop();
            }
            match self.deregister() {
                // wrong about the id (the request was not executed after all): the slave
                // named the one it expects, which is ours now
                Err(LinkError::Refused {
                    code: ErrorCode::InvalidSequenceId,
                    ..
                }) => continue,
                _ => break,
            }
        }
    }
}
