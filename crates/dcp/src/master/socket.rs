//! `Master`: the session (`Session`) on a UDP socket, blocking until each operation ends. The
//! driver sends what the session queues, waits on the socket until the session's deadline
//! (`udp::recv_within`, to the microsecond) and hands in what arrives or that the deadline
//! passed; the protocol is all in the session.

use super::error::io;
use super::session::{Operation, Outcome, Session};
use super::{Binding, LinkError, MasterCounters, MasterSettings};
use crate::auth::AuthCounters;
use crate::dcpx::SlaveDescription;
use crate::ids::{ErrorCode, State};
use crate::udp::{pdu_buffer, recv_within};
use std::net::{SocketAddrV4, UdpSocket};
use std::time::{Duration, Instant};

/// The master toward one slave over UDP: registers, configures, steps or exchanges, keeps the
/// heartbeat, stops; every wait bounded.
pub struct Master {
    sock: UdpSocket,
    buf: Vec<u8>,
    session: Session,
}

impl Master {
    /// Registers with the slave and configures it for `binding`: time resolution, steps,
    /// inputs, outputs, scopes, network information, parameters; then STC_prepare and
    /// STC_configure. The slave is CONFIGURED on return.
    pub fn connect(
        s: MasterSettings,
        desc: &SlaveDescription,
        binding: &Binding,
    ) -> Result<Master, LinkError> {
        let sock = UdpSocket::bind(s.bind).map_err(io)?;
        let local = v4(sock.local_addr().map_err(io)?)?;
        // the address the slave sends our data to: the bound one, or loopback for 0.0.0.0
        let reply_to = if local.ip().is_unspecified() {
            SocketAddrV4::new(*s.slave.ip(), local.port())
        } else {
            local
        };
        let session = Session::connect(s, reply_to, desc, binding, Instant::now())?;
        let mut m = Master {
            sock,
            buf: pdu_buffer(),
            session,
        };
        m.finish()?;
        Ok(m)
    }

    /// What the master dropped or repeated so far.
    pub fn counters(&self) -> MasterCounters {
        self.session.counters()
    }

    /// The address the master receives on (the slave's answers, notifications and outputs).
    pub fn local_addr(&self) -> Result<SocketAddrV4, LinkError> {
        v4(self.sock.local_addr().map_err(io)?)
    }

    /// The slave's state as last seen.
    pub fn slave_state(&self) -> State {
        self.session.slave_state()
    }

    /// The error code the slave reported last (INF_error), if asked.
    pub fn last_error_code(&self) -> ErrorCode {
        self.session.last_error_code()
    }

    /// Datagrams the authenticated mode dropped.
    pub fn auth_counters(&self) -> AuthCounters {
        self.session.auth_counters()
    }

    /// Initial outputs: STC_initialize, then STC_send_outputs from INITIALIZED. `inputs` are
    /// sent first (scope initialization).
    pub fn initialize(&mut self, inputs: &[f64]) -> Result<Vec<f64>, LinkError> {
        let inputs = inputs.to_vec();
        match self.operate(Operation::Initialize { inputs })? {
            Outcome::Outputs(y) => Ok(y),
            other => Err(unexpected(other)),
        }
    }

    /// STC_run (twice, as DCPLib: CONFIGURED -> SYNCHRONIZING -> SYNCHRONIZED -> RUNNING).
    /// `start` is the start time sent (0: now).
    pub fn run(&mut self, start: i64) -> Result<(), LinkError> {
        self.operate(Operation::Run { start }).map(|_| ())
    }

    /// NRT: one lock-step communication step of `steps` ticks with these inputs; returns the
    /// outputs at its end.
    pub fn step(&mut self, inputs: &[f64], steps: u32) -> Result<Vec<f64>, LinkError> {
        let inputs = inputs.to_vec();
        match self.operate(Operation::Step { inputs, steps })? {
            Outcome::Outputs(y) => Ok(y),
            other => Err(unexpected(other)),
        }
    }

    /// SRT: sends the inputs now and returns the newest outputs that arrived until `until`
    /// (None if none arrived since the last call).
    pub fn exchange(
        &mut self,
        inputs: &[f64],
        until: Instant,
    ) -> Result<Option<Vec<f64>>, LinkError> {
        let inputs = inputs.to_vec();
        match self.operate(Operation::Exchange { inputs, until })? {
            Outcome::NewOutputs(y) => Ok(y),
            other => Err(unexpected(other)),
        }
    }

    /// SRT: waits until outputs newer than the last ones `exchange` or this call returned
    /// arrive, or until `until`; returns them (None at `until`).
    pub fn wait_outputs(&mut self, until: Instant) -> Result<Option<Vec<f64>>, LinkError> {
        match self.operate(Operation::WaitOutputs { until })? {
            Outcome::NewOutputs(y) => Ok(y),
            other => Err(unexpected(other)),
        }
    }

    /// The heartbeat now: INF_state, answered with the slave's state.
    pub fn heartbeat(&mut self) -> Result<State, LinkError> {
        match self.operate(Operation::Heartbeat)? {
            Outcome::State(s) => Ok(s),
            other => Err(unexpected(other)),
        }
    }

    /// The heartbeat if its period has passed since the last INF_state (registered slaves
    /// only); true if one was sent. Every request path calls it first, so a master that
    /// steps keeps the heartbeat; an importer that pauses calls it from a thread.
    pub fn heartbeat_if_due(&mut self) -> Result<bool, LinkError> {
        match self.operate(Operation::HeartbeatIfDue)? {
            Outcome::Beat(b) => Ok(b),
            other => Err(unexpected(other)),
        }
    }

    /// The heartbeat period in force (None: no heartbeat).
    pub fn heartbeat_period(&self) -> Option<Duration> {
        self.session.heartbeat_period()
    }

    /// STC_stop (from any running state), waiting for STOPPED.
    pub fn stop(&mut self) -> Result<(), LinkError> {
        self.operate(Operation::Stop).map(|_| ())
    }

    /// STC_reset (from STOPPED or ERROR_RESOLVED) then STC_deregister: the slave is ALIVE.
    pub fn deregister(&mut self) -> Result<(), LinkError> {
        self.operate(Operation::Deregister).map(|_| ())
    }

    /// Asks the slave why it is in its error state (INF_error).
    pub fn query_error(&mut self) -> Result<ErrorCode, LinkError> {
        match self.operate(Operation::QueryError)? {
            Outcome::ErrorCode(c) => Ok(c),
            other => Err(unexpected(other)),
        }
    }

    /// New values of the binding's tunable parameters, in its order; true if any changed.
    /// A change is sent as one DAT_parameter (the next param sequence id) before the inputs
    /// of the next `initialize`, `step` or `exchange`, and again before those of the
    /// `PARAMETER_COPIES - 1` after it; the slave takes it at once, so the step it precedes
    /// runs on it unless the datagram is lost or overtaken (DCP 1.0 acknowledges no DAT PDU).
    pub fn set_tunables(&mut self, values: &[f64]) -> Result<bool, LinkError> {
        self.session.set_tunables(values)
    }

    /// The tunable parameters' values as last set.
    pub fn tunables(&self) -> &[f64] {
        self.session.tunables()
    }

    fn operate(&mut self, op: Operation) -> Result<Outcome, LinkError> {
        self.session.start(Instant::now(), op)?;
        self.finish()
    }

    /// Drives the operation in flight to its end: every queued datagram sent, then one wait
    /// on the socket until the session's deadline. Ends because every wait of the session
    /// has a deadline and every operation a bounded number of waits; a session that stays on
    /// a deadline already passed is reported, not spun on.
    fn finish(&mut self) -> Result<Outcome, LinkError> {
        loop {
            while let Some(t) = self.session.poll_transmit() {
                if let Err(e) = self.sock.send_to(&t.bytes, t.to) {
                    self.session.handle_io_error(Instant::now(), &e);
                }
            }
            if let Some(r) = self.session.poll_outcome() {
                return r;
            }
            let Some(deadline) = self.session.poll_timeout() else {
                // neither finished nor waiting: cannot happen (the operation waits only on
                // the wire, with a deadline); say so rather than spin
                return Err(LinkError::Io(
                    "the DCP session neither finished nor waits".into(),
                ));
            };
            let wait = deadline.saturating_duration_since(Instant::now());
            match recv_within(&self.sock, &mut self.buf, wait) {
                Ok(Some((n, from))) => {
                    self.session
                        .handle_datagram(Instant::now(), from, &self.buf[..n])
                }
                Ok(None) => {
                    let now = Instant::now();
                    self.session.handle_timeout(now);
                    if now >= deadline && self.session.poll_timeout() == Some(deadline) {
                        // the session ignored its own deadline: a bug, reported rather than
                        // waited on forever (no wait left: the loop would spin)
                        return Err(LinkError::Io(
                            "the DCP session did not act on its deadline".into(),
                        ));
                    }
                }
                Err(e) => self.session.handle_io_error(Instant::now(), &e),
            }
        }
    }
}

fn v4(a: std::net::SocketAddr) -> Result<SocketAddrV4, LinkError> {
    match a {
        std::net::SocketAddr::V4(a) => Ok(a),
        std::net::SocketAddr::V6(a) => {
            Err(LinkError::Config(format!("bound to an IPv6 address {a}")))
        }
    }
}

/// An outcome of another operation's kind: the session answered the wrong question, a bug.
fn unexpected(o: Outcome) -> LinkError {
    LinkError::Io(format!(
        "the DCP session gave an outcome of another operation: {o:?}"
    ))
}
