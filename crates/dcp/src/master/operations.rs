//! The operations of a configured link, each one a coroutine the session runs (`Operation`):
//! initialisation, run, NRT step, SRT exchange, heartbeat, stop, deregistration, the error
//! query. Configuration (STC_register to STC_configure) is in `configure`.

use super::LinkError;
use super::Reply;
use super::link::Link;
use super::request::Received;
use crate::ids::{ErrorCode, State};
use crate::pdu::Pdu;
use std::time::Instant;

impl Link {
    /// Initial outputs: STC_initialize, then STC_send_outputs from INITIALIZED. `inputs` are
    /// sent first (scope initialization).
    pub(super) async fn initialize(&mut self, inputs: &[f64]) -> Result<Vec<f64>, LinkError> {
        let rx = self.s.slave_id;
        self.send_parameters()?;
        self.send_inputs(inputs)?;
        self.stc("STC_initialize", |seq, st| Pdu::StcInitialize {
            pdu_seq_id: seq,
            receiver: rx,
            state_id: st,
        })
        .await?;
        self.wait_state(State::Initialized).await?;
        self.fetch_outputs(State::Configured).await?;
        Ok(self.outputs.clone())
    }

    /// STC_run (twice, as DCPLib: CONFIGURED -> SYNCHRONIZING -> SYNCHRONIZED -> RUNNING).
    pub(super) async fn run(&mut self, start: i64) -> Result<(), LinkError> {
        let rx = self.s.slave_id;
        for target in [State::Synchronized, State::Running] {
            if self.state == State::Running {
                break;
            }
            self.stc("STC_run", |seq, st| Pdu::StcRun {
                pdu_seq_id: seq,
                receiver: rx,
                state_id: st,
                time: start,
            })
            .await?;
            self.wait_state(target).await?;
        }
        Ok(())
    }

    /// NRT: one lock-step communication step of `steps` ticks; the outputs at its end.
    pub(super) async fn step(&mut self, inputs: &[f64], steps: u32) -> Result<Vec<f64>, LinkError> {
        let rx = self.s.slave_id;
        // A refused step gets the same input PDU again, with the same data sequence id: if
        // the first copy was only late, whichever copy comes second is stale to the slave, so
        // it cannot pass for the next step's inputs (a new id would: the next STC_do_step,
        // arriving before its own inputs, would run on this step's).
        self.heartbeat_if_due().await?;
        self.send_parameters()?;
        let input = self.input_pdu(inputs)?;
        let mut attempts = 0;
        loop {
            self.send_input_pdu(input.as_deref())?;
            let r = self
                .stc("STC_do_step", |seq, st| Pdu::StcDoStep {
                    pdu_seq_id: seq,
                    receiver: rx,
                    state_id: st,
                    steps,
                })
                .await;
            match r {
                Err(LinkError::Refused {
                    code: ErrorCode::ProtocolErrorGeneric,
                    ..
                }) if attempts < self.s.retries => {
                    attempts += 1;
                    self.counters.input_resends += 1;
                }
                other => {
                    other?;
                    break;
                }
            }
        }
        self.wait_state(State::Computed).await?;
        self.fetch_outputs(State::Running).await?;
        Ok(self.outputs.clone())
    }

    /// SRT: sends the inputs now and returns the newest outputs that arrived until `until`
    /// (None if none arrived since the last call).
    pub(super) async fn exchange(
        &mut self,
        inputs: &[f64],
        until: Instant,
    ) -> Result<Option<Vec<f64>>, LinkError> {
        self.heartbeat_if_due().await?;
        self.send_parameters()?;
        self.send_inputs(inputs)?;
        self.fresh_outputs = false;
        while !matches!(self.receive_one(until).await?, Received::Deadline) {}
        if matches!(
            self.state,
            State::ErrorHandling | State::ErrorResolved | State::Alive
        ) {
            return Err(LinkError::SlaveState {
                expected: State::Running,
                actual: self.state,
            });
        }
        Ok(self.fresh_outputs.then(|| self.outputs.clone()))
    }

    /// SRT: waits until outputs newer than the last ones returned arrive, or until `until`.
    pub(super) async fn wait_outputs(
        &mut self,
        until: Instant,
    ) -> Result<Option<Vec<f64>>, LinkError> {
        while !self.fresh_outputs {
            if let Received::Deadline = self.receive_one(until).await? {
                break;
            }
        }
        Ok(std::mem::take(&mut self.fresh_outputs).then(|| self.outputs.clone()))
    }

    /// The heartbeat now: INF_state, answered with the slave's state.
    pub(super) async fn heartbeat(&mut self) -> Result<State, LinkError> {
        self.counters.heartbeats += 1;
        self.inf_state().await?;
        Ok(self.state)
    }

    /// The heartbeat if its period has passed since the last INF_state (registered slaves
    /// only); true if one was sent.
    pub(super) async fn heartbeat_if_due(&mut self) -> Result<bool, LinkError> {
        match self.heartbeat {
            Some(p)
                if self.state != State::Alive
                    && self.now().saturating_duration_since(self.last_beat) >= p =>
            {
                self.heartbeat().await?;
                Ok(true)
            }
            _ => Ok(false),
        }
    }

    /// STC_stop (from any running state), waiting for STOPPED.
    pub(super) async fn stop(&mut self) -> Result<(), LinkError> {
        let rx = self.s.slave_id;
        if matches!(
            self.state,
            State::Stopped | State::Alive | State::ErrorResolved
        ) {
            return Ok(());
        }
        self.stc("STC_stop", |seq, st| Pdu::StcStop {
            pdu_seq_id: seq,
            receiver: rx,
            state_id: st,
        })
        .await?;
        self.wait_state(State::Stopped).await
    }

    /// STC_reset (from STOPPED or ERROR_RESOLVED) then STC_deregister: the slave is ALIVE.
    pub(super) async fn deregister(&mut self) -> Result<(), LinkError> {
        let rx = self.s.slave_id;
        if self.state == State::Alive {
            return Ok(());
        }
        if matches!(self.state, State::Stopped | State::ErrorResolved) {
            self.stc("STC_reset", |seq, st| Pdu::StcReset {
                pdu_seq_id: seq,
                receiver: rx,
                state_id: st,
            })
            .await?;
            // after STC_reset the slave expects the STC_register's id + 1 again (DCPLib)
            self.seq = self.register_seq.wrapping_add(1);
            self.wait_state(State::Configuration).await?;
        }
        let r = self
            .stc("STC_deregister", |seq, st| Pdu::StcDeregister {
                pdu_seq_id: seq,
                receiver: rx,
                state_id: st,
            })
            .await;
        match r {
            // The slave executed an earlier copy and forgot this master, but its answer was
            // lost: the resent copy is refused as from a stranger (0x1003) and INF_state,
            // asked by `explain`, says ALIVE. Deregistered, which is what was asked.
            Err(LinkError::SlaveState {
                actual: State::Alive,
                ..
            }) => return Ok(()),
            r => r?,
        }
        self.wait_state(State::Alive).await
    }

    /// Asks the slave why it is in its error state (INF_error).
    pub(super) async fn query_error(&mut self) -> Result<ErrorCode, LinkError> {
        let rx = self.s.slave_id;
        self.heartbeat_if_due().await?;
        let seq = self.seq;
        let bytes = Pdu::InfError {
            pdu_seq_id: seq,
            receiver: rx,
        }
        .encode();
        if let Reply::ErrorAck(code) = self.exchange_request("INF_error", &bytes).await? {
            self.last_error_code =
                ErrorCode::from_repr(code).unwrap_or(ErrorCode::ProtocolErrorGeneric);
        }
        Ok(self.last_error_code)
    }

    /// STC_send_outputs from `COMPUTED`/`INITIALIZED`, waiting for the outputs and for the
    /// state `then`; a lost output PDU is asked again by resending the same request.
    async fn fetch_outputs(&mut self, then: State) -> Result<(), LinkError> {
        let rx = self.s.slave_id;
        self.heartbeat_if_due().await?;
        self.fresh_outputs = false;
        let seq = self.seq;
        let bytes = Pdu::StcSendOutputs {
            pdu_seq_id: seq,
            receiver: rx,
            state_id: self.state as u8,
        }
        .encode();
        if let Err(e) = self.exchange_request("STC_send_outputs", &bytes).await {
            return Err(self.explain(e).await);
        }
        if self.output_types.is_empty() {
            // no output PDU to wait for (none is configured)
            return self.wait_state(then).await;
        }
        let mut attempts = 0;
        loop {
            let end = self.now() + self.s.reply_timeout;
            while !self.fresh_outputs {
                if let Received::Deadline = self.receive_one(end).await? {
                    break;
                }
            }
            if self.fresh_outputs {
                // the outputs are in; the state follows (asked for if its notification is lost)
                return self.wait_state(then).await;
            }
            if attempts >= self.s.retries {
                return Err(LinkError::Timeout {
                    request: "STC_send_outputs (the outputs)".into(),
                    attempts: attempts + 1,
                    waited: self.s.reply_timeout * (attempts + 1),
                });
            }
            attempts += 1;
            self.counters.resends += 1;
            self.send(&bytes, self.s.slave)?;
        }
    }
}
