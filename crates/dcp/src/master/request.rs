//! The request machinery under every operation: a CFG_ or STC_ request sent, resent as the
//! same bytes and answered (the recovery rules of the module documentation), the slave's state
//! waited for, and one datagram received and authenticated. Every wait is on the wire
//! (`WireEnd::receive`) up to a deadline of the driver's clock.

use super::link::Link;
use super::wire::Arrival;
use super::{LinkError, OUTPUT_DATA_ID, Reply};
use crate::ids::{ErrorCode, State};
use crate::payload;
use crate::pdu::Pdu;
use crate::slave_state;
use std::time::Instant;

/// What one datagram read from the wire was, for the caller.
pub(super) enum Received {
    /// The deadline passed.
    Deadline,
    /// Taken in (a notification, outputs) or dropped: nothing for the caller.
    Taken,
    /// Any other PDU from the slave: a response (RSP_*), which the caller matches to its
    /// request by `Pdu::response_seq_id`; the rest (logs, data of another id) matches nothing.
    Pdu(Pdu),
}

impl Link {
    pub(super) async fn cfg(
        &mut self,
        name: &str,
        build: impl Fn(u16) -> Pdu,
    ) -> Result<(), LinkError> {
        self.heartbeat_if_due().await?;
        let bytes = build(self.seq).encode();
        self.exchange_request(name, &bytes).await.map(|_| ())
    }

    /// An STC request built for the current sequence id and slave state; a stale state id is
    /// corrected once after asking the slave.
    pub(super) async fn stc(
        &mut self,
        name: &str,
        build: impl Fn(u16, u8) -> Pdu,
    ) -> Result<(), LinkError> {
        self.heartbeat_if_due().await?;
        // the slave's state table decides what may be sent: a request it would refuse is not
        // sent (after asking the state once, in case our view is stale)
        let type_id = build(0, 0).type_id();
        if slave_state::on_request(self.state, type_id, self.s.op_mode).is_err() {
            self.poll_state().await?;
            if slave_state::on_request(self.state, type_id, self.s.op_mode).is_err() {
                if matches!(
                    self.state,
                    State::Alive | State::ErrorHandling | State::ErrorResolved
                ) {
                    // the slave left the session (restarted, or stopped on a fault): say so,
                    // with the first state the request is for
                    let expected = (0..=18u8)
                        .filter_map(State::from_repr)
                        .find(|&st| slave_state::on_request(st, type_id, self.s.op_mode).is_ok())
                        .unwrap_or(self.state);
                    return Err(LinkError::SlaveState {
                        expected,
                        actual: self.state,
                    });
                }
                return Err(LinkError::NotAllowed {
                    request: name.to_string(),
                    state: self.state,
                    op_mode: self.s.op_mode,
                });
            }
        }
        let bytes = build(self.seq, self.state as u8).encode();
        let r = match self.exchange_request(name, &bytes).await {
            Err(LinkError::Refused {
                code: ErrorCode::InvalidStateId,
                ..
            }) => {
                // our view was stale (a notification lost, or the slave changed state on
                // its own): ask, and send it once more with the state the slave has
                self.poll_state().await?;
                let bytes = build(self.seq, self.state as u8).encode();
                self.exchange_request(name, &bytes).await
            }
            r => r,
        };
        match r {
            Ok(_) => Ok(()),
            Err(e) => Err(self.explain(e).await),
        }
    }

    /// A refusal with 0x1003 (not allowed in this state) or 0x200D (the state id the request
    /// names is not the slave's) asks the slave's state, to say why: a slave that restarted
    /// (ALIVE) or fell into its error state is reported as such. (A slave whose watchdog trips
    /// between STC_do_step and STC_send_outputs answers the latter with 0x200D.)
    pub(super) async fn explain(&mut self, e: LinkError) -> LinkError {
        if let LinkError::Refused {
            request,
            code: ErrorCode::ProtocolErrorPduNotAllowedInThisState,
        } = &e
            && request == "STC_register"
        {
            // a slave that is not ALIVE answers only its own master's INF_state: asking would
            // time out
            return LinkError::Taken;
        }
        let LinkError::Refused {
            code: ErrorCode::ProtocolErrorPduNotAllowedInThisState | ErrorCode::InvalidStateId,
            ..
        } = &e
        else {
            return e;
        };
        let before = self.state;
        if let Err(poll) = self.poll_state().await {
            return poll;
        }
        if self.state != before
            || matches!(
                self.state,
                State::Alive | State::ErrorHandling | State::ErrorResolved
            )
        {
            return LinkError::SlaveState {
                expected: before,
                actual: self.state,
            };
        }
        e
    }

    pub(super) async fn poll_state(&mut self) -> Result<(), LinkError> {
        self.counters.state_polls += 1;
        self.inf_state().await
    }

    /// INF_state, answered with the slave's state (each one is a heartbeat too).
    pub(super) async fn inf_state(&mut self) -> Result<(), LinkError> {
        let rx = self.s.slave_id;
        self.last_beat = self.now();
        let bytes = Pdu::InfState {
            pdu_seq_id: self.seq,
            receiver: rx,
        }
        .encode();
        if let Reply::StateAck(s) = self.exchange_request("INF_state", &bytes).await? {
            self.set_state(s);
        }
        Ok(())
    }

    /// Waits for the slave to reach `target`, asking with INF_state when no notification
    /// comes; fails when the slave is in its error state or nothing answers.
    pub(super) async fn wait_state(&mut self, target: State) -> Result<(), LinkError> {
        // An error state seen before this wait began is stale for it: the request just
        // acknowledged (STC_reset, STC_deregister) leads out of it, and the notification of
        // the new state is still on its way.
        let stale_error = matches!(self.state, State::ErrorHandling | State::ErrorResolved);
        let seen = self.state_reports;
        for _ in 0..=self.s.retries {
            let end = self.now() + self.s.reply_timeout;
            while self.state != target {
                let fresh = !stale_error || self.state_reports != seen;
                if fresh && matches!(self.state, State::ErrorHandling | State::ErrorResolved) {
                    return Err(LinkError::SlaveState {
                        expected: target,
                        actual: self.state,
                    });
                }
                if let Received::Deadline = self.receive_one(end).await? {
                    break;
                }
            }
            if self.state == target {
                return Ok(());
            }
            self.poll_state().await?;
            if self.state == target {
                return Ok(());
            }
        }
        Err(LinkError::SlaveState {
            expected: target,
            actual: self.state,
        })
    }

    /// Sends a request (the same bytes on every attempt) and waits for its response.
    pub(super) async fn exchange_request(
        &mut self,
        name: &str,
        bytes: &[u8],
    ) -> Result<Reply, LinkError> {
        let seq = self.seq;
        let started = self.now();
        for attempt in 0..=self.s.retries {
            if attempt > 0 {
                self.counters.resends += 1;
            }
            self.send(bytes, self.s.slave)?;
            let end = self.now() + self.s.reply_timeout;
            loop {
                let reply = match self.receive_one(end).await? {
                    Received::Deadline => break,
                    Received::Taken => continue,
                    Received::Pdu(reply) => reply,
                };
                // only an answer to this request (not a late copy of an earlier one's, nor a
                // PDU that answers nothing)
                if reply.response_seq_id() != Some(seq) {
                    continue;
                }
                match reply {
                    Pdu::RspAck { .. } => {
                        self.seq = seq.wrapping_add(1);
                        return Ok(Reply::Ack);
                    }
                    Pdu::RspStateAck { state_id, .. } => {
                        self.seq = seq.wrapping_add(1);
                        self.set_state(state_id);
                        return Ok(Reply::StateAck(state_id));
                    }
                    Pdu::RspErrorAck { error_code, .. } => {
                        self.seq = seq.wrapping_add(1);
                        return Ok(Reply::ErrorAck(error_code));
                    }
                    Pdu::RspNack {
                        exp_seq_id,
                        error_code,
                        ..
                    } => {
                        let code = ErrorCode::from_repr(error_code)
                            .unwrap_or(ErrorCode::ProtocolErrorGeneric);
                        if code == ErrorCode::InvalidSequenceId && exp_seq_id == seq.wrapping_add(1)
                        {
                            // our earlier copy was executed; its answer was lost
                            self.seq = exp_seq_id;
                            return Ok(Reply::Ack);
                        }
                        self.seq = exp_seq_id;
                        return Err(LinkError::Refused {
                            request: name.to_string(),
                            code,
                        });
                    }
                    // RSP_log_ack: this master never asks for logs
                    _ => {}
                }
            }
        }
        Err(LinkError::Timeout {
            request: name.to_string(),
            attempts: self.s.retries + 1,
            waited: self.now().saturating_duration_since(started),
        })
    }

    /// Reads at most one datagram, waiting until `until`; notifications and data are taken
    /// in here, responses (RSP_*) are returned to the caller, anything else is dropped.
    pub(super) async fn receive_one(&mut self, until: Instant) -> Result<Received, LinkError> {
        let (from, datagram) = match self.wire.receive(until).await? {
            Arrival::Deadline => return Ok(Received::Deadline),
            Arrival::Datagram(from, datagram) => (from, datagram),
        };
        if from.ip() != self.s.slave.ip()
            || (from.port() != self.s.slave.port() && from.port() != self.s.slave_data_port)
        {
            self.counters.foreign += 1;
            return Ok(Received::Taken);
        }
        let bytes = match self.auth.as_mut() {
            None => &datagram[..],
            Some(a) => match a.open(&datagram) {
                Ok(p) => p,
                Err(_) => return Ok(Received::Taken),
            },
        };
        let pdu = match Pdu::decode(bytes) {
            Ok(p) => p,
            Err(_) => {
                self.counters.malformed += 1;
                return Ok(Received::Taken);
            }
        };
        if pdu.sender().is_some_and(|id| id != self.s.slave_id) {
            // another slave's answer or notification from the same address
            self.counters.misaddressed += 1;
            return Ok(Received::Taken);
        }
        match &pdu {
            Pdu::NtfStateChanged { state_id, .. } => {
                self.set_state(*state_id);
                Ok(Received::Taken)
            }
            Pdu::DatInputOutput {
                pdu_seq_id,
                data_id,
                payload: bytes,
            } if *data_id == OUTPUT_DATA_ID => {
                if let Some(last) = self.out_last {
                    let d = pdu_seq_id.wrapping_sub(last);
                    if d == 0 || d >= 0x8000 {
                        self.counters.stale_outputs += 1;
                        return Ok(Received::Taken);
                    }
                }
                match payload::read(&self.output_types, bytes) {
                    Ok(v) => {
                        self.outputs = v;
                        self.out_last = Some(*pdu_seq_id);
                        self.fresh_outputs = true;
                    }
                    Err(_) => self.counters.malformed += 1,
                }
                Ok(Received::Taken)
            }
            _ => Ok(Received::Pdu(pdu)),
        }
    }
}
