//! The request machinery under every operation: a CFG_ or STC_ request sent, resent as the
//! same bytes and answered (the recovery rules of the module documentation), the slave's state
//! waited for, and one datagram received and authenticated.

use super::*;

impl Master {
    pub(super) fn cfg(&mut self, name: &str, build: impl Fn(u16) -> Pdu) -> Result<(), LinkError> {
        self.heartbeat_if_due()?;
        let bytes = build(self.seq).encode();
        self.exchange_request(name, &bytes).map(|_| ())
    }

    /// An STC request built for the current sequence id and slave state; a stale state id is
    /// corrected once after asking the slave.
    pub(super) fn stc(
        &mut self,
        name: &str,
        build: impl Fn(u16, u8) -> Pdu,
    ) -> Result<(), LinkError> {
        self.heartbeat_if_due()?;
        // the slave's state table decides what may be sent: a request it would refuse is not
        // sent (after asking the state once, in case our view is stale)
        let type_id = build(0, 0).type_id();
        if slave_state::on_request(self.state, type_id, self.s.op_mode).is_err() {
            self.poll_state()?;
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
        let r = match self.exchange_request(name, &bytes) {
            Err(LinkError::Refused {
                code: ErrorCode::InvalidStateId,
                ..
            }) => {
                // our view was stale (a notification lost, or the slave changed state on
                // its own): ask, and send it once more with the state the slave has
                self.poll_state()?;
                let bytes = build(self.seq, self.state as u8).encode();
                self.exchange_request(name, &bytes)
            }
            r => r,
        };
        match r {
            Ok(_) => Ok(()),
            Err(e) => Err(self.explain(e)),
        }
    }

    /// A refusal with 0x1003 (not allowed in this state) or 0x200D (the state id the request
    /// names is not the slave's) asks the slave's state, to say why: a slave that restarted
    /// (ALIVE) or fell into its error state is reported as such. (A slave whose watchdog trips
    /// between STC_do_step and STC_send_outputs answers the latter with 0x200D.)
    pub(super) fn explain(&mut self, e: LinkError) -> LinkError {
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
        if let Err(poll) = self.poll_state() {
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

    pub(super) fn poll_state(&mut self) -> Result<(), LinkError> {
        self.counters.state_polls += 1;
        self.inf_state()
    }

    /// INF_state, answered with the slave's state (each one is a heartbeat too).
    pub(super) fn inf_state(&mut self) -> Result<(), LinkError> {
        let rx = self.s.slave_id;
        self.last_beat = Instant::now();
        let bytes = Pdu::InfState {
            pdu_seq_id: self.seq,
            receiver: rx,
        }
        .encode();
        if let Reply::StateAck(s) = self.exchange_request("INF_state", &bytes)? {
            self.set_state(s);
        }
        Ok(())
    }

    pub(super) fn set_state(&mut self, s: u8) {
        if let Some(st) = State::from_repr(s) {
            self.state = st;
            self.state_reports += 1;
        }
    }

    /// Waits for the slave to reach `target`, asking with INF_state when no notification
    /// comes; fails when the slave is in its error state or nothing answers.
    pub(super) fn wait_state(&mut self, target: State) -> Result<(), LinkError> {
        // An error state seen before this wait began is stale for it: the request just
        // acknowledged (STC_reset, STC_deregister) leads out of it, and the notification of
        // the new state is still on its way.
        let stale_error = matches!(self.state, State::ErrorHandling | State::ErrorResolved);
        let seen = self.state_reports;
        for _ in 0..=self.s.retries {
            let end = Instant::now() + self.s.reply_timeout;
            while self.state != target {
                let fresh = !stale_error || self.state_reports != seen;
                if fresh && matches!(self.state, State::ErrorHandling | State::ErrorResolved) {
                    return Err(LinkError::SlaveState {
                        expected: target,
                        actual: self.state,
                    });
                }
                let Some(wait) = end.checked_duration_since(Instant::now()) else {
                    break;
                };
                self.receive_one(wait)?;
            }
            if self.state == target {
                return Ok(());
            }
            self.poll_state()?;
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
    pub(super) fn exchange_request(
        &mut self,
        name: &str,
        bytes: &[u8],
    ) -> Result<Reply, LinkError> {
        let seq = self.seq;
        let started = Instant::now();
        for attempt in 0..=self.s.retries {
            if attempt > 0 {
                self.counters.resends += 1;
            }
            self.send(bytes, self.s.slave)?;
            let end = Instant::now() + self.s.reply_timeout;
            while let Some(wait) = end.checked_duration_since(Instant::now()) {
                let Some(reply) = self.receive_one(wait)? else {
                    continue;
                };
                // only an answer to this request (not a late copy of an earlier one's)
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
            waited: started.elapsed(),
        })
    }

    /// Datagrams the authenticated mode dropped.
    pub fn auth_counters(&self) -> AuthCounters {
        self.auth.as_ref().map(|a| a.counters).unwrap_or_default()
    }

    /// Sends one PDU's bytes (sealed in the authenticated mode).
    pub(super) fn send(&mut self, pdu: &[u8], to: SocketAddrV4) -> Result<(), LinkError> {
        let r = match self.auth.as_mut() {
            Some(a) => self.sock.send_to(&a.seal(pdu), to),
            None => self.sock.send_to(pdu, to),
        };
        r.map(|_| ()).map_err(io)
    }

    /// Receives at most one datagram within `wait`; notifications and data are taken in
    /// here, responses (RSP_*) are returned to the caller, anything else is dropped.
    pub(super) fn receive_one(&mut self, wait: Duration) -> Result<Option<Pdu>, LinkError> {
        let Some((n, from)) = recv_within(&self.sock, &mut self.buf, wait).map_err(io)? else {
            return Ok(None);
        };
        if from.ip() != self.s.slave.ip()
            || (from.port() != self.s.slave.port() && from.port() != self.s.slave_data_port)
        {
            self.counters.foreign += 1;
            return Ok(None);
        }
        let bytes = match self.auth.as_mut() {
            None => &self.buf[..n],
            Some(a) => match a.open(&self.buf[..n]) {
                Ok(p) => p,
                Err(_) => return Ok(None),
            },
        };
        let pdu = match Pdu::decode(bytes) {
            Ok(p) => p,
            Err(_) => {
                self.counters.malformed += 1;
                return Ok(None);
            }
        };
        if pdu.sender().is_some_and(|id| id != self.s.slave_id) {
            // another slave's answer or notification from the same address
            self.counters.misaddressed += 1;
            return Ok(None);
        }
        match &pdu {
            Pdu::NtfStateChanged { state_id, .. } => {
                self.set_state(*state_id);
                Ok(None)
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
                        return Ok(None);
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
                Ok(None)
            }
            // anything else but a response (the slave's logs, data of another id) is not for
            // the caller either
            _ => Ok(pdu.response_seq_id().is_some().then_some(pdu)),
        }
    }
}
