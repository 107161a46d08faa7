//! The configuration of a connected slave: STC_register, every CFG_ request the binding
//! needs (time resolution, steps, inputs, outputs, scopes, network information, tunable
//! parameters), STC_prepare and STC_configure; and the abandonment of a link that failed.

use super::link::Link;
use super::{Binding, INPUT_DATA_ID, LinkError, OUTPUT_DATA_ID, PARAM_ID};
use crate::ids::{DataType, ErrorCode, Scope, State, TransportProtocol};
use crate::payload;
use crate::pdu::{Ipv4Endpoint, Pdu};
use std::net::SocketAddrV4;
use std::time::Duration;

/// What configuration needs of the slave description.
pub(super) struct Registration {
    /// The slave's UUID (STC_register).
    pub uuid: [u8; 16],
    /// The description's MaximumPeriodicInterval in seconds, if it has one.
    pub heartbeat_seconds: Option<f64>,
}

impl Link {
    /// The body of `connect` once the binding is checked.
    pub(super) async fn register_and_configure(
        &mut self,
        desc: &Registration,
        binding: &Binding,
    ) -> Result<(), LinkError> {
        let m = self;
        let rx = m.s.slave_id;
        let uuid = desc.uuid;
        let reply_to = m.reply_to;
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
        })
        .await?;
        m.heartbeat = m.s.heartbeat_period.or_else(|| {
            desc.heartbeat_seconds
                .map(|t| Duration::from_secs_f64(t / 2.0))
        });
        m.last_beat = m.now();
        m.wait_state(State::Configuration).await?;
        let (n, d) = m.s.time_res;
        m.cfg("CFG_time_res", |seq| Pdu::CfgTimeRes {
            pdu_seq_id: seq,
            receiver: rx,
            numerator: n,
            denominator: d,
        })
        .await?;
        m.configure_inputs(&binding.inputs).await?;
        m.configure_outputs(&binding.outputs, reply_to).await?;
        m.configure_parameters(binding).await?;
        m.stc("STC_prepare", |seq, st| Pdu::StcPrepare {
            pdu_seq_id: seq,
            receiver: rx,
            state_id: st,
        })
        .await?;
        m.wait_state(State::Prepared).await?;
        m.stc("STC_configure", |seq, st| Pdu::StcConfigure {
            pdu_seq_id: seq,
            receiver: rx,
            state_id: st,
        })
        .await?;
        m.wait_state(State::Configured).await
    }

    /// CFG_input for each input, then its scope and where the slave receives them.
    async fn configure_inputs(&mut self, inputs: &[(u64, DataType)]) -> Result<(), LinkError> {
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
            })
            .await?;
        }
        m.cfg("CFG_scope", |seq| Pdu::CfgScope {
            pdu_seq_id: seq,
            receiver: rx,
            data_id: INPUT_DATA_ID,
            scope: Scope::InitializationRunNonRealTime as u8,
        })
        .await?;
        m.cfg("CFG_source_network_information", |seq| {
            Pdu::CfgSourceNetworkInformation {
                pdu_seq_id: seq,
                receiver: rx,
                data_id: INPUT_DATA_ID,
                endpoint: endpoint_slave,
            }
        })
        .await?;
        Ok(())
    }

    /// CFG_output for each output, then their steps, scope and where the master receives them.
    async fn configure_outputs(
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
            })
            .await?;
        }
        let steps = m.s.steps;
        m.cfg("CFG_steps", |seq| Pdu::CfgSteps {
            pdu_seq_id: seq,
            receiver: rx,
            steps,
            data_id: OUTPUT_DATA_ID,
        })
        .await?;
        m.cfg("CFG_scope", |seq| Pdu::CfgScope {
            pdu_seq_id: seq,
            receiver: rx,
            data_id: OUTPUT_DATA_ID,
            scope: Scope::InitializationRunNonRealTime as u8,
        })
        .await?;
        m.cfg("CFG_target_network_information", |seq| {
            Pdu::CfgTargetNetworkInformation {
                pdu_seq_id: seq,
                receiver: rx,
                data_id: OUTPUT_DATA_ID,
                endpoint: endpoint_master,
            }
        })
        .await?;
        Ok(())
    }

    /// CFG_parameter for each parameter value, CFG_tunable_parameter for each tunable one and
    /// where the slave receives their DAT_parameter.
    async fn configure_parameters(&mut self, binding: &Binding) -> Result<(), LinkError> {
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
            })
            .await?;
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
                })
                .await?;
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
            })
            .await?;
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
    pub(super) async fn abandon(&mut self, why: &LinkError) {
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
                let _ = self.stop().await;
            }
            match self.deregister().await {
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
