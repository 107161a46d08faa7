//! The master's session (`dcp::master::Session`) against an in-memory slave on a clock of the
//! test's own: no socket, no thread, no sleep. Every datagram is delivered at once and in
//! order unless the slave's script or its faults say otherwise; the clock moves only when
//! nothing is in flight, straight to the next deadline of the session or of the slave. A run
//! is therefore the same on every machine, however loaded, and a reply timeout fires only
//! where a datagram was lost on purpose.

#![allow(dead_code)] // each test file uses its part

use dcp::dcpx::{Causality, UdpEndpoints, Variable};
use dcp::master::{
    Binding, LinkError, MasterCounters, MasterSettings, Operation, Outcome, Session,
};
use dcp::pdu::type_id::DAT_INPUT_OUTPUT;
use dcp::slave::{Counters, Outbox};
use dcp::udp::Faults;
use dcp::{DataType, ErrorCode, Event, OpMode, Slave, SlaveDescription, SlaveSettings, State};
use std::collections::VecDeque;
use std::net::{Ipv4Addr, SocketAddrV4};
use std::time::{Duration, Instant};

pub const U: u64 = 1;
pub const Y: u64 = 2;
pub const K: u64 = 3;

/// The master's address (where the slave sends its outputs and answers).
pub const MASTER: SocketAddrV4 = SocketAddrV4::new(Ipv4Addr::new(10, 0, 0, 1), 40_000);
/// The slave's control address.
pub const SLAVE: SocketAddrV4 = SocketAddrV4::new(Ipv4Addr::new(10, 0, 0, 2), 7_000);
/// The slave's data address when data has a port of its own (`Script::data_port`).
pub const SLAVE_DATA: SocketAddrV4 = SocketAddrV4::new(Ipv4Addr::new(10, 0, 0, 2), 7_001);

/// The toy: y += k u dt, control and data on `port`, NRT and SRT, heartbeat 0.5 s.
pub fn description(port: u16) -> SlaveDescription {
    let var = |name: &str, vr, causality, start| Variable {
        start,
        ..Variable::new(name, vr, causality, DataType::Float64)
    };
    SlaveDescription {
        name: "toy".into(),
        uuid: *b"0123456789abcdef",
        description: String::new(),
        op_modes: vec![OpMode::Nrt, OpMode::Srt],
        resolutions: vec![(1, 1000)],
        default_steps: 2,
        heartbeat: Some((1, 2)),
        udp: Some(UdpEndpoints::one_port(SLAVE.ip().to_string(), port)),
        can_monitor_heartbeat: true,
        can_handle_reset: true,
        variables: vec![
            var("u", U, Causality::Input, Some(0.0)),
            var("y", Y, Causality::Output, None),
            var("k", K, Causality::Parameter, Some(1.0)),
        ],
    }
}

/// Master settings toward the in-memory slave: 50 ms per reply, 3 resends.
pub fn quick() -> MasterSettings {
    MasterSettings {
        reply_timeout: Duration::from_millis(50),
        retries: 3,
        ..MasterSettings::new(SLAVE)
    }
}

pub fn binding(k: f64) -> Binding {
    Binding {
        inputs: vec![(U, DataType::Float64)],
        outputs: vec![(Y, DataType::Float64)],
        parameters: vec![(K, DataType::Float64, k)],
        tunables: vec![],
    }
}

/// The toy's exact result for n steps of u = 1..n, k, dt = 2 ms (same float operations).
pub fn expected(n: usize, k: f64) -> Vec<f64> {
    let mut y = 0.0;
    (1..=n)
        .map(|i| {
            y += k * (i as f64) * 0.002;
            y
        })
        .collect()
}

/// A datagram on the in-memory network.
#[derive(Clone, Debug)]
pub struct Sent {
    pub from: SocketAddrV4,
    pub to: SocketAddrV4,
    pub bytes: Vec<u8>,
}

/// The other end of the master's link.
pub trait Peer {
    /// A datagram from `from`, sent to `to`; what the peer sends back.
    fn receive(
        &mut self,
        now: Instant,
        from: SocketAddrV4,
        to: SocketAddrV4,
        bytes: &[u8],
    ) -> Vec<Sent>;
    /// The passing of time; what the peer sends.
    fn tick(&mut self, now: Instant) -> Vec<Sent>;
    /// When the peer next needs `tick` (None: never).
    fn deadline(&self, now: Instant) -> Option<Instant>;
}

/// Picks datagrams (given their bytes) for a scripted slave to lose.
pub type Filter = Box<dyn FnMut(&[u8]) -> bool>;

/// Gives the datagram to send instead of one (given its bytes), or None to send it as it is.
pub type Rewrite = Box<dyn FnMut(&[u8]) -> Option<Vec<u8>>>;

/// What the toy does wrong on purpose.
#[derive(Default)]
pub struct Script {
    /// Request types whose first copy gets no answer (everything sent for it is dropped).
    pub drop_first_answer_to: &'static [u8],
    /// Received datagrams never heard (given the bytes).
    pub lose_in: Option<Filter>,
    /// Sent datagrams never sent (given the bytes).
    pub lose_out: Option<Filter>,
    /// The application fails (Slave::fail) when this input PDU of the run arrives (1 = first).
    pub fail_at_input: Option<u32>,
    /// The first request of this type is not handled but refused with this code (and the
    /// sequence id it had as the expected one: nothing was executed).
    pub forge_refusal: Option<(u8, ErrorCode)>,
    /// The application never finishes its initialisation (the slave stays INITIALIZING).
    pub never_initialized: bool,
    /// A resent copy of the last request is answered as DCPLib does, with INVALID_SEQUENCE_ID
    /// and the next expected id, instead of the first answer again.
    pub dcplib_resend_answers: bool,
    /// These datagrams are sent to the master before every answer.
    pub garbage_before_answers: Vec<Vec<u8>>,
    /// Data (DAT_input_output) on a port of its own (`SLAVE_DATA`), apart from control.
    pub data_port: bool,
    /// Every input PDU of the run is handled only after the request that follows it: the
    /// worst order the network may deliver data and control in.
    pub data_behind_control: bool,
    /// Sent datagrams sent twice (given the bytes).
    pub duplicate_out: Option<Filter>,
    /// Sent datagrams replaced by others (given the bytes; None: sent as they are).
    pub rewrite_out: Option<Rewrite>,
}

/// The toy slave (y += k u dt; initial y = the initial u) following its script, with the
/// faults of `dcp::udp::Faults` (loss, duplication, reordering) drawn as `SlaveSocket` draws
/// them. It records the application events and the request types it dropped answers to.
pub struct Toy {
    pub slave: Slave,
    pub script: Script,
    pub faults: Faults,
    rng: fastrand::Rng,
    held_out: Option<Sent>,
    out: Outbox,
    y: f64,
    run_inputs: u32,
    last_request: Option<Vec<u8>>,
    held_in: Vec<(Vec<u8>, SocketAddrV4)>,
    pub events: Vec<Event>,
    pub dropped: Vec<u8>,
    /// Every datagram the toy received (before its script or faults), in order.
    pub heard: Vec<Vec<u8>>,
}

impl Toy {
    /// The toy as described by `description(SLAVE port)`, changed by `tweak`.
    pub fn new(script: Script, tweak: impl FnOnce(&mut SlaveSettings)) -> Toy {
        let data = if script.data_port { SLAVE_DATA } else { SLAVE };
        let mut desc = description(SLAVE.port());
        desc.udp.as_mut().unwrap().data_ports = vec![(data.port(), data.port())];
        // the slave's inputs arrive on the data port: that is the port it checks
        let mut settings = SlaveSettings::new(desc, data.port());
        tweak(&mut settings);
        Toy {
            slave: Slave::new(settings, Instant::now()),
            script,
            faults: Faults::none(),
            rng: fastrand::Rng::with_seed(1),
            held_out: None,
            out: Outbox::default(),
            y: 0.0,
            run_inputs: 0,
            last_request: None,
            held_in: Vec::new(),
            events: Vec::new(),
            dropped: Vec::new(),
            heard: Vec::new(),
        }
    }

    /// The toy without a script.
    pub fn plain() -> Toy {
        Toy::new(Script::default(), |_| {})
    }

    /// With these faults from now on (as `SlaveSocket::set_faults`).
    pub fn with_faults(mut self, faults: Faults) -> Toy {
        self.rng = fastrand::Rng::with_seed(faults.seed);
        self.faults = faults;
        self
    }

    pub fn state(&self) -> State {
        self.slave.state()
    }

    pub fn counters(&self) -> Counters {
        self.slave.counters()
    }

    /// The application's answer to an event.
    fn serve(&mut self, ev: Option<Event>) {
        let Some(ev) = ev else { return };
        if let Event::Step { steps } = ev {
            let dt = self.slave.time_resolution().unwrap() * f64::from(steps);
            self.y += self.slave.value(K).unwrap() * self.slave.value(U).unwrap() * dt;
            self.slave.set_output(Y, self.y);
            self.slave.step_done(&mut self.out);
        }
        self.events.push(ev);
    }

    /// What the toy queued, through its script and faults.
    fn flush(&mut self) -> Vec<Sent> {
        let mut sent = Vec::new();
        for (to, d) in std::mem::take(&mut self.out.datagrams) {
            let d = match self.script.rewrite_out.as_mut().and_then(|f| f(&d)) {
                Some(other) => other,
                None => d,
            };
            if self.script.lose_out.as_mut().is_some_and(|f| f(&d)) {
                continue;
            }
            let from = if self.script.data_port && d[0] == DAT_INPUT_OUTPUT {
                SLAVE_DATA
            } else {
                SLAVE
            };
            let twice = self.script.duplicate_out.as_mut().is_some_and(|f| f(&d));
            let s = Sent { from, to, bytes: d };
            let f = self.faults;
            if f.loss > 0.0 && self.rng.f64() < f.loss {
                continue;
            }
            if f.reorder > 0.0 && self.held_out.is_none() && self.rng.f64() < f.reorder {
                self.held_out = Some(s);
                continue;
            }
            sent.push(s.clone());
            if twice || (f.duplicate > 0.0 && self.rng.f64() < f.duplicate) {
                sent.push(s);
            }
            if let Some(h) = self.held_out.take() {
                sent.push(h);
            }
        }
        sent
    }

    /// One datagram through the script: the script's answer instead, or the slave's.
    fn handle(&mut self, now: Instant, from: SocketAddrV4, bytes: &[u8]) -> Vec<Sent> {
        let ty = bytes[0];
        let request = ty < 0xB0 && bytes.len() >= 3;
        if self.script.data_behind_control
            && ty == DAT_INPUT_OUTPUT
            && self.slave.state() == State::Running
        {
            self.held_in.push((bytes.to_vec(), from));
            return Vec::new();
        }
        let seq = || u16::from_le_bytes([bytes[1], bytes[2]]);
        if let Some((t, code)) = self.script.forge_refusal
            && t == ty
            && request
        {
            self.script.forge_refusal = None;
            return vec![nack(from, seq(), seq(), code)];
        }
        if self.script.dcplib_resend_answers
            && request
            && self.last_request.as_deref() == Some(bytes)
        {
            return vec![nack(
                from,
                seq(),
                seq().wrapping_add(1),
                ErrorCode::InvalidSequenceId,
            )];
        }
        let mut sent = Vec::new();
        if request {
            self.last_request = Some(bytes.to_vec());
            for g in &self.script.garbage_before_answers {
                sent.push(Sent {
                    from: SLAVE,
                    to: from,
                    bytes: g.clone(),
                });
            }
        }
        let ev = self.slave.handle(bytes, from, now, &mut self.out);
        self.serve(ev);
        if request {
            for (d, f) in std::mem::take(&mut self.held_in) {
                let ev = self.slave.handle(&d, f, now, &mut self.out);
                self.serve(ev);
            }
        }
        if self.slave.state() == State::Initializing && !self.script.never_initialized {
            self.y = self.slave.value(U).unwrap();
            self.slave.set_output(Y, self.y);
            self.slave.initialized(&mut self.out);
        }
        if ty == DAT_INPUT_OUTPUT && self.slave.state() == State::Running {
            self.run_inputs += 1;
            if self.script.fail_at_input == Some(self.run_inputs) {
                self.slave.fail(ErrorCode::InvalidPayload, &mut self.out);
            }
        }
        if self.script.drop_first_answer_to.contains(&ty) && !self.dropped.contains(&ty) {
            self.dropped.push(ty);
            self.out.datagrams.clear();
        }
        sent.extend(self.flush());
        sent
    }
}

fn nack(to: SocketAddrV4, seq: u16, expected: u16, code: ErrorCode) -> Sent {
    let bytes = dcp::Pdu::RspNack {
        resp_seq_id: seq,
        sender: 1,
        exp_seq_id: expected,
        error_code: code as u16,
    }
    .encode();
    Sent {
        from: SLAVE,
        to,
        bytes,
    }
}

impl Peer for Toy {
    fn receive(
        &mut self,
        now: Instant,
        from: SocketAddrV4,
        _to: SocketAddrV4,
        bytes: &[u8],
    ) -> Vec<Sent> {
        self.heard.push(bytes.to_vec());
        if bytes.is_empty() || self.script.lose_in.as_mut().is_some_and(|f| f(bytes)) {
            return Vec::new();
        }
        let f = self.faults;
        if f.loss > 0.0 && self.rng.f64() < f.loss {
            return Vec::new();
        }
        let copies = if f.duplicate > 0.0 && self.rng.f64() < f.duplicate {
            2
        } else {
            1
        };
        let mut sent = Vec::new();
        for _ in 0..copies {
            sent.extend(self.handle(now, from, bytes));
        }
        sent
    }

    fn tick(&mut self, now: Instant) -> Vec<Sent> {
        let ev = self.slave.poll(now, &mut self.out);
        self.serve(ev);
        self.flush()
    }

    fn deadline(&self, now: Instant) -> Option<Instant> {
        Some(self.slave.next_deadline(now))
    }
}

/// A peer that hears everything and answers nothing.
#[derive(Default)]
pub struct Mute {
    pub heard: Vec<Vec<u8>>,
}

impl Peer for Mute {
    fn receive(&mut self, _: Instant, _: SocketAddrV4, _: SocketAddrV4, b: &[u8]) -> Vec<Sent> {
        self.heard.push(b.to_vec());
        Vec::new()
    }
    fn tick(&mut self, _: Instant) -> Vec<Sent> {
        Vec::new()
    }
    fn deadline(&self, _: Instant) -> Option<Instant> {
        None
    }
}

/// The session and its peer on one clock; the master's side of the link as `Master` has it,
/// each call driven to its end.
pub struct Net<P: Peer> {
    pub now: Instant,
    pub peer: P,
    session: Option<Session>,
    to_master: VecDeque<Sent>,
    /// Every datagram the session sent, in order.
    pub sent: Vec<Vec<u8>>,
}

/// How many events one operation may take before the harness calls it a hang.
const EVENT_LIMIT: usize = 1_000_000;

impl<P: Peer> Net<P> {
    pub fn new(peer: P) -> Self {
        Net {
            now: Instant::now(),
            peer,
            session: None,
            to_master: VecDeque::new(),
            sent: Vec::new(),
        }
    }

    /// `Master::connect` on the in-memory network.
    pub fn connect(
        &mut self,
        s: MasterSettings,
        desc: &SlaveDescription,
        b: &Binding,
    ) -> Result<(), LinkError> {
        self.session = Some(Session::connect(s, MASTER, desc, b, self.now)?);
        self.drive().map(|_| ())
    }

    /// `connect` with the toy's description, or panics.
    pub fn connected(peer: P, s: MasterSettings, b: &Binding) -> Self {
        let mut net = Net::new(peer);
        net.connect(s, &description(SLAVE.port()), b).unwrap();
        net
    }

    pub fn session(&mut self) -> &mut Session {
        self.session.as_mut().expect("connected")
    }

    fn op(&mut self, op: Operation) -> Result<Outcome, LinkError> {
        let now = self.now;
        self.session().start(now, op)?;
        self.drive()
    }

    /// Runs the operation in flight to its end.
    fn drive(&mut self) -> Result<Outcome, LinkError> {
        for _ in 0..EVENT_LIMIT {
            self.deliver_to_slave();
            if let Some(r) = self.session().poll_outcome() {
                return r;
            }
            if let Some(d) = self.to_master.pop_front() {
                let now = self.now;
                self.session().handle_datagram(now, d.from, &d.bytes);
                continue;
            }
            let due = self
                .session()
                .poll_timeout()
                .expect("a waiting session has a deadline");
            self.advance_to(due);
            let now = self.now;
            self.session().handle_timeout(now);
        }
        panic!("the operation did not end within {EVENT_LIMIT} events");
    }

    fn deliver_to_slave(&mut self) {
        while let Some(t) = self.session().poll_transmit() {
            self.sent.push(t.bytes.clone());
            let now = self.now;
            let back = self.peer.receive(now, MASTER, t.to, &t.bytes);
            self.to_master.extend(back);
        }
    }

    /// The clock moved on to `due`, or to the first earlier time the peer sends something.
    fn advance_to(&mut self, due: Instant) {
        for _ in 0..EVENT_LIMIT {
            match self.peer.deadline(self.now) {
                Some(p) if p < due => {
                    // a deadline already due is served now, then time moves on by a tick
                    self.now = if p <= self.now {
                        self.now + Duration::from_micros(1)
                    } else {
                        p
                    };
                    let now = self.now;
                    let back = self.peer.tick(now);
                    self.to_master.extend(back);
                    if !self.to_master.is_empty() {
                        return;
                    }
                }
                _ => {
                    self.now = self.now.max(due);
                    let now = self.now;
                    let back = self.peer.tick(now);
                    self.to_master.extend(back);
                    return;
                }
            }
        }
        panic!("the peer's clock did not reach {due:?}");
    }

    /// The master does nothing for `d`: the peer's clock runs, what it sends waits for the
    /// session (handed in, read by the next operation).
    pub fn sleep(&mut self, d: Duration) {
        let end = self.now + d;
        while self.now < end {
            self.advance_to(end);
            while let Some(s) = self.to_master.pop_front() {
                let now = self.now;
                self.session().handle_datagram(now, s.from, &s.bytes);
            }
        }
    }

    /// A datagram from `from` to the master, delivered before anything the peer sends next.
    pub fn send_to_master(&mut self, from: SocketAddrV4, bytes: Vec<u8>) {
        self.to_master.push_back(Sent {
            from,
            to: MASTER,
            bytes,
        });
    }

    /// A datagram from `from` to the slave (its answers go to `from`, not to the master).
    pub fn send_to_slave(&mut self, from: SocketAddrV4, bytes: &[u8]) -> Vec<Sent> {
        let now = self.now;
        self.peer.receive(now, from, SLAVE, bytes)
    }

    pub fn initialize(&mut self, inputs: &[f64]) -> Result<Vec<f64>, LinkError> {
        match self.op(Operation::Initialize {
            inputs: inputs.to_vec(),
        })? {
            Outcome::Outputs(y) => Ok(y),
            o => panic!("{o:?}"),
        }
    }

    pub fn run(&mut self, start: i64) -> Result<(), LinkError> {
        self.op(Operation::Run { start }).map(|_| ())
    }

    pub fn step(&mut self, inputs: &[f64], steps: u32) -> Result<Vec<f64>, LinkError> {
        match self.op(Operation::Step {
            inputs: inputs.to_vec(),
            steps,
        })? {
            Outcome::Outputs(y) => Ok(y),
            o => panic!("{o:?}"),
        }
    }

    /// Steps with u = 1..n; the outputs.
    pub fn run_steps(&mut self, n: usize) -> Result<Vec<f64>, LinkError> {
        (1..=n)
            .map(|i| self.step(&[i as f64], 2).map(|o| o[0]))
            .collect()
    }

    pub fn exchange(
        &mut self,
        inputs: &[f64],
        until: Instant,
    ) -> Result<Option<Vec<f64>>, LinkError> {
        match self.op(Operation::Exchange {
            inputs: inputs.to_vec(),
            until,
        })? {
            Outcome::NewOutputs(y) => Ok(y),
            o => panic!("{o:?}"),
        }
    }

    pub fn wait_outputs(&mut self, until: Instant) -> Result<Option<Vec<f64>>, LinkError> {
        match self.op(Operation::WaitOutputs { until })? {
            Outcome::NewOutputs(y) => Ok(y),
            o => panic!("{o:?}"),
        }
    }

    pub fn heartbeat(&mut self) -> Result<State, LinkError> {
        match self.op(Operation::Heartbeat)? {
            Outcome::State(s) => Ok(s),
            o => panic!("{o:?}"),
        }
    }

    pub fn stop(&mut self) -> Result<(), LinkError> {
        self.op(Operation::Stop).map(|_| ())
    }

    pub fn deregister(&mut self) -> Result<(), LinkError> {
        self.op(Operation::Deregister).map(|_| ())
    }

    pub fn query_error(&mut self) -> Result<ErrorCode, LinkError> {
        match self.op(Operation::QueryError)? {
            Outcome::ErrorCode(c) => Ok(c),
            o => panic!("{o:?}"),
        }
    }

    pub fn counters(&mut self) -> MasterCounters {
        self.session().counters()
    }

    pub fn slave_state(&mut self) -> State {
        self.session().slave_state()
    }
}
