//! The master toward one slave without input or output of its own ("sans I/O"): events in
//! (`handle_datagram`, `handle_timeout`, `handle_io_error`, each with the time now),
//! datagrams and deadlines out (`poll_transmit`, `poll_timeout`), and the outcome of the
//! operation asked for (`start`, `poll_outcome`). `Master` drives it on a UDP socket; a test
//! drives it against an in-memory slave on a clock of its own.
//!
//! Each operation (connect, step, stop, ...) is written as a sequence of requests and waits,
//! as the protocol reads, in an `async fn` over the link; the session is its executor: it
//! polls the operation's future whenever an event comes, and the future waits only on the
//! wire (`wire::Receive`), ready with a datagram, at its deadline, or with a failed send. No
//! runtime, no thread, no waker is involved: the future is polled with a no-op waker because
//! the session knows when it can make progress (after every event). The future owns the link
//! while it runs and gives it back with its result.

use super::configure::Registration;
use super::link::Link;
use super::wire::{INBOX_LIMIT, Transmit, WireEnd};
use super::{Binding, LinkError, MasterCounters, MasterSettings};
use crate::auth::AuthCounters;
use crate::dcpx::SlaveDescription;
use crate::ids::{ErrorCode, State};
use std::future::Future;
use std::net::SocketAddrV4;
use std::pin::Pin;
use std::task::{Context, Poll, Waker};
use std::time::{Duration, Instant};

/// An operation of a configured link (`Session::start`); `Master` has a method for each.
#[derive(Clone, Debug, PartialEq)]
pub enum Operation {
    /// `Master::initialize`: the initial outputs for these inputs.
    Initialize {
        /// The inputs, in the binding's order.
        inputs: Vec<f64>,
    },
    /// `Master::run`: STC_run until RUNNING.
    Run {
        /// The start time sent (0: now).
        start: i64,
    },
    /// `Master::step`: one NRT step.
    Step {
        /// The inputs, in the binding's order.
        inputs: Vec<f64>,
        /// How many ticks.
        steps: u32,
    },
    /// `Master::exchange`: SRT inputs now, the newest outputs until `until`.
    Exchange {
        /// The inputs, in the binding's order.
        inputs: Vec<f64>,
        /// Until when outputs are taken.
        until: Instant,
    },
    /// `Master::wait_outputs`: SRT outputs newer than the last ones, until `until`.
    WaitOutputs {
        /// The latest time.
        until: Instant,
    },
    /// `Master::heartbeat`.
    Heartbeat,
    /// `Master::heartbeat_if_due`.
    HeartbeatIfDue,
    /// `Master::stop`.
    Stop,
    /// `Master::deregister`.
    Deregister,
    /// `Master::query_error`.
    QueryError,
}

/// What a finished operation gave.
#[derive(Clone, Debug, PartialEq)]
pub enum Outcome {
    /// Connected (the slave CONFIGURED), run, stopped or deregistered.
    Done,
    /// The outputs (initialisation, NRT step), in the binding's order.
    Outputs(Vec<f64>),
    /// SRT outputs, if new ones arrived.
    NewOutputs(Option<Vec<f64>>),
    /// The slave's state (a heartbeat).
    State(State),
    /// Whether a heartbeat was due and sent.
    Beat(bool),
    /// The slave's error code (INF_error).
    ErrorCode(ErrorCode),
}

type Running = Pin<Box<dyn Future<Output = (Link, Result<Outcome, LinkError>)> + Send>>;

enum Phase {
    /// No operation in flight.
    Idle(Box<Link>),
    /// An operation in flight; it holds the link.
    Busy(Running),
    /// An operation finished; its result not yet taken.
    Finished(Box<Link>, Result<Outcome, LinkError>),
    /// Only while the phase changes.
    Moving,
}

/// What the link reported when it was last given back (read while an operation runs).
#[derive(Clone, Debug)]
struct Seen {
    counters: MasterCounters,
    state: State,
    last_error_code: ErrorCode,
    auth: AuthCounters,
    heartbeat: Option<Duration>,
}

/// The master toward one slave, sans I/O (module documentation).
pub struct Session {
    wire: WireEnd,
    phase: Phase,
    seen: Seen,
}

impl Session {
    /// Checks `binding` against the slave description and starts the connection (STC_register
    /// through STC_configure, `Master::connect`); `reply_to` is the address the slave is to
    /// send the outputs to (the driver's). The outcome is `Outcome::Done` with the slave
    /// CONFIGURED; a failed connection first takes a slave that registered this master back
    /// to ALIVE (best effort), then reports the failure.
    pub fn connect(
        settings: MasterSettings,
        reply_to: SocketAddrV4,
        desc: &SlaveDescription,
        binding: &Binding,
        now: Instant,
    ) -> Result<Session, LinkError> {
        let wire = WireEnd::new(now);
        let link = Link::new(settings, reply_to, desc, binding, wire.clone())?;
        let registration = Registration {
            uuid: desc.uuid,
            heartbeat_seconds: desc.heartbeat_seconds(),
        };
        let binding = binding.clone();
        let mut session = Session {
            seen: seen(&link),
            wire,
            phase: Phase::Moving,
        };
        session.run(Box::pin(async move {
            let mut link = link;
            let r = link.register_and_configure(&registration, &binding).await;
            let r = match r {
                Ok(()) => Ok(Outcome::Done),
                Err(e) => {
                    link.abandon(&e).await;
                    Err(e)
                }
            };
            (link, r)
        }));
        Ok(session)
    }

    /// Starts an operation; refused (`LinkError::Busy`) while another one is in flight or its
    /// outcome not yet taken.
    pub fn start(&mut self, now: Instant, op: Operation) -> Result<(), LinkError> {
        let link = match std::mem::replace(&mut self.phase, Phase::Moving) {
            Phase::Idle(link) => *link,
            other => {
                self.phase = other;
                return Err(LinkError::Busy(format!("{op:?}")));
            }
        };
        self.wire.lock().now = now;
        self.run(Box::pin(async move {
            let mut link = link;
            let r = run(&mut link, op).await;
            (link, r)
        }));
        Ok(())
    }

    /// A datagram received from `from`. Up to `INBOX_LIMIT` wait while no operation reads
    /// them (as in a socket's buffer); more are dropped and counted.
    pub fn handle_datagram(&mut self, now: Instant, from: SocketAddrV4, datagram: &[u8]) {
        {
            let mut w = self.wire.lock();
            w.now = now;
            if w.inbox.len() < INBOX_LIMIT {
                w.inbox.push_back((from, datagram.to_vec()));
            } else {
                w.overflow += 1;
            }
        }
        self.advance();
    }

    /// The time passed (the deadline of `poll_timeout`, or later).
    pub fn handle_timeout(&mut self, now: Instant) {
        self.wire.lock().now = now;
        self.advance();
    }

    /// A datagram of `poll_transmit` could not be sent: the operation fails with this error at
    /// its next send or wait.
    pub fn handle_io_error(&mut self, now: Instant, error: &std::io::Error) {
        {
            let mut w = self.wire.lock();
            w.now = now;
            w.failure = Some(LinkError::Io(error.to_string()));
        }
        self.advance();
    }

    /// The next datagram to send.
    pub fn poll_transmit(&mut self) -> Option<Transmit> {
        self.wire.lock().outbox.pop_front()
    }

    /// When the operation in flight next needs `handle_timeout` (None: none in flight, or it
    /// is finished).
    pub fn poll_timeout(&self) -> Option<Instant> {
        match self.phase {
            Phase::Busy(_) => self.wire.lock().deadline,
            _ => None,
        }
    }

    /// The outcome of the operation started last, once it is finished (taken once).
    pub fn poll_outcome(&mut self) -> Option<Result<Outcome, LinkError>> {
        match std::mem::replace(&mut self.phase, Phase::Moving) {
            Phase::Finished(link, r) => {
                self.phase = Phase::Idle(link);
                Some(r)
            }
            other => {
                self.phase = other;
                None
            }
        }
    }

    /// True while an operation is in flight.
    pub fn is_busy(&self) -> bool {
        matches!(self.phase, Phase::Busy(_))
    }

    /// New values of the binding's tunable parameters (`Master::set_tunables`); refused while
    /// an operation is in flight.
    pub fn set_tunables(&mut self, values: &[f64]) -> Result<bool, LinkError> {
        match &mut self.phase {
            Phase::Idle(link) | Phase::Finished(link, _) => link.set_tunables(values),
            _ => Err(LinkError::Busy("set_tunables".into())),
        }
    }

    /// The tunable parameters' values as last set (empty while an operation is in flight).
    pub fn tunables(&self) -> &[f64] {
        match &self.phase {
            Phase::Idle(link) | Phase::Finished(link, _) => &link.tunable_values,
            _ => &[],
        }
    }

    /// What the master dropped or repeated, as of the last operation's end.
    pub fn counters(&self) -> MasterCounters {
        self.seen.counters
    }

    /// The slave's state as last seen (as of the last operation's end).
    pub fn slave_state(&self) -> State {
        self.seen.state
    }

    /// The error code the slave reported last (INF_error), if asked.
    pub fn last_error_code(&self) -> ErrorCode {
        self.seen.last_error_code
    }

    /// Datagrams the authenticated mode dropped.
    pub fn auth_counters(&self) -> AuthCounters {
        self.seen.auth
    }

    /// The heartbeat period in force (None: no heartbeat).
    pub fn heartbeat_period(&self) -> Option<Duration> {
        self.seen.heartbeat
    }

    fn run(&mut self, op: Running) {
        self.phase = Phase::Busy(op);
        self.advance();
    }

    /// Polls the operation in flight, if any, once: it runs until it waits or finishes.
    fn advance(&mut self) {
        let Phase::Busy(op) = &mut self.phase else {
            return;
        };
        let mut cx = Context::from_waker(Waker::noop());
        if let Poll::Ready((link, r)) = op.as_mut().poll(&mut cx) {
            let mut seen_now = seen(&link);
            seen_now.counters.overflow = self.wire.lock().overflow;
            self.seen = seen_now;
            self.phase = Phase::Finished(Box::new(link), r);
        }
    }
}

fn seen(link: &Link) -> Seen {
    Seen {
        counters: link.counters,
        state: link.state,
        last_error_code: link.last_error_code,
        auth: link.auth_counters(),
        heartbeat: link.heartbeat,
    }
}

/// The coroutine of one operation.
async fn run(link: &mut Link, op: Operation) -> Result<Outcome, LinkError> {
    Ok(match op {
        Operation::Initialize { inputs } => Outcome::Outputs(link.initialize(&inputs).await?),
        Operation::Run { start } => {
            link.run(start).await?;
            Outcome::Done
        }
        Operation::Step { inputs, steps } => Outcome::Outputs(link.step(&inputs, steps).await?),
        Operation::Exchange { inputs, until } => {
            Outcome::NewOutputs(link.exchange(&inputs, until).await?)
        }
        Operation::WaitOutputs { until } => Outcome::NewOutputs(link.wait_outputs(until).await?),
        Operation::Heartbeat => Outcome::State(link.heartbeat().await?),
        Operation::HeartbeatIfDue => Outcome::Beat(link.heartbeat_if_due().await?),
        Operation::Stop => {
            link.stop().await?;
            Outcome::Done
        }
        Operation::Deregister => {
            link.deregister().await?;
            Outcome::Done
        }
        Operation::QueryError => Outcome::ErrorCode(link.query_error().await?),
    })
}
