//! What passes between a `Session` and the operation it runs: the datagrams received and not
//! yet read, the datagrams to send, the time the driver last gave, the deadline the operation
//! waits for, and a send that failed. The operation reads it only through `Wire::receive` (a
//! future that is ready with a datagram, at its deadline, or with the failure) and writes it
//! through `Wire::send`; nothing here touches a socket or a clock.

use super::error::LinkError;
use std::collections::VecDeque;
use std::future::Future;
use std::net::SocketAddrV4;
use std::pin::Pin;
use std::sync::{Arc, Mutex, MutexGuard};
use std::task::{Context, Poll};
use std::time::Instant;

/// How many received datagrams wait to be read at most; more are dropped (counted in
/// `MasterCounters::overflow`), as a full socket buffer would drop them.
pub const INBOX_LIMIT: usize = 256;

/// A datagram for the driver to send.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Transmit {
    /// Where to.
    pub to: SocketAddrV4,
    /// The datagram, sealed in the authenticated mode.
    pub bytes: Vec<u8>,
}

/// The state both sides of the wire share.
#[derive(Debug)]
pub(super) struct Wire {
    /// The driver's time at its last call.
    pub now: Instant,
    /// Received datagrams not yet read, oldest first.
    pub inbox: VecDeque<(SocketAddrV4, Vec<u8>)>,
    /// Datagrams not yet handed to the driver, oldest first.
    pub outbox: VecDeque<Transmit>,
    /// The deadline of the wait the operation is in (None: not waiting).
    pub deadline: Option<Instant>,
    /// A send the driver reported failed, not yet reported to the operation.
    pub failure: Option<LinkError>,
    /// Datagrams dropped because the inbox was full.
    pub overflow: u64,
}

/// The wire as the operation holds it (one clone; the session holds the other).
#[derive(Clone, Debug)]
pub(super) struct WireEnd(Arc<Mutex<Wire>>);

/// What one wait on the wire gave.
pub(super) enum Arrival {
    /// A datagram, and its sender.
    Datagram(SocketAddrV4, Vec<u8>),
    /// The deadline passed with nothing received.
    Deadline,
}

impl WireEnd {
    pub fn new(now: Instant) -> Self {
        WireEnd(Arc::new(Mutex::new(Wire {
            now,
            inbox: VecDeque::new(),
            outbox: VecDeque::new(),
            deadline: None,
            failure: None,
            overflow: 0,
        })))
    }

    /// The shared state. A panic while it was held (none is expected: nothing in this module
    /// panics) leaves plain data behind, so a poisoned lock is taken as it is.
    pub fn lock(&self) -> MutexGuard<'_, Wire> {
        self.0.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// The driver's time at its last call.
    pub fn now(&self) -> Instant {
        self.lock().now
    }

    /// Queues a datagram; an earlier failed send is reported here, if not yet.
    pub fn send(&self, bytes: Vec<u8>, to: SocketAddrV4) -> Result<(), LinkError> {
        let mut w = self.lock();
        if let Some(e) = w.failure.take() {
            return Err(e);
        }
        w.outbox.push_back(Transmit { to, bytes });
        Ok(())
    }

    /// The oldest datagram received and not yet read, else `Deadline` once the driver's time
    /// reaches `until`; a failed send first.
    pub fn receive(&self, until: Instant) -> Receive<'_> {
        Receive { wire: self, until }
    }
}

/// The future of `WireEnd::receive`.
pub(super) struct Receive<'a> {
    wire: &'a WireEnd,
    until: Instant,
}

impl Future for Receive<'_> {
    type Output = Result<Arrival, LinkError>;

    fn poll(self: Pin<&mut Self>, _: &mut Context<'_>) -> Poll<Self::Output> {
        let mut w = self.wire.lock();
        if let Some(e) = w.failure.take() {
            w.deadline = None;
            return Poll::Ready(Err(e));
        }
        if let Some((from, bytes)) = w.inbox.pop_front() {
            w.deadline = None;
            return Poll::Ready(Ok(Arrival::Datagram(from, bytes)));
        }
        if w.now >= self.until {
            w.deadline = None;
            return Poll::Ready(Ok(Arrival::Deadline));
        }
        w.deadline = Some(self.until);
        Poll::Pending
    }
}
