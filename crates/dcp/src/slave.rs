//! A DCP slave without input or output of its own ("sans I/O"): `Slave::handle` takes one
//! received datagram and its sender, `Slave::poll` the passing of time; both append the
//! datagrams to send to an `Outbox` and may return an `Event` for the application (the rig
//! program or the emulator), which answers through `set_output`, `initialized`, `step_done`
//! and `fail`. `crate::udp::SlaveSocket` runs it on a UDP socket.
//!
//! What it enforces (section 3.2.5 through `slave_state`, section 3.3.7 for the PDUs, and the
//! interop notes of docs/dcp.md):
//! - requests only from the master that registered, data only from its address: anything
//!   else is dropped and counted (`Counters::foreign`), and another master's STC_register
//!   refused (0x1003), so that it learns the slave is taken; before a master registers, INF_state
//!   is answered and every request but STC_register refused (0x1003), so that a master
//!   whose slave restarted finds out at once;
//! - control sequence ids exactly last + 1, else RSP_nack INVALID_SEQUENCE_ID with the
//!   expected id (and nothing executed); every STC_* must carry the current state id;
//! - the configuration is complete before STC_prepare is acknowledged (time resolution, a
//!   scope for every data id, steps for every output, gap-free positions, network
//!   information), each CFG_* is checked against the slave description when it arrives;
//! - NRT lock-step, strict: STC_do_step is refused (RSP_nack PROTOCOL_ERROR_GENERIC) unless a
//!   new DAT_input_output arrived for every input data id since the previous step, so a lost
//!   input PDU can never make the slave compute with stale inputs (an extension: the standard
//!   says nothing about it; a master that does not resend sees the refusal, not a wrong step);
//! - data PDUs as old as or older than the newest one received (duplicated, reordered) are
//!   dropped and counted, never a fault; a gap in the data sequence ids counts its missing
//!   PDUs, and more consecutive ones than the inputs' `maxConsecMissedPdus` put the slave
//!   into its error state (uint16 arithmetic: 65535 -> 0 is no gap);
//! - the slave's DCP id is the `receiver` of the accepted STC_register: every response and
//!   notification carries it as `sender`, and a request to another receiver is dropped and
//!   counted (`Counters::misaddressed`); before registration a request is answered with its
//!   own receiver as sender, as DCPLib does;
//! - data ports: inputs are received on the control port or on any port the description
//!   offers for DAT_input_output (AvailablePort, AvailablePortRange), bound by the I/O layer
//!   when CFG_source_network_information names it (`Slave::handle_binding`); tunable
//!   parameters the same way, on the ports of the DAT_parameter element;
//! - tunable parameters (CFG_tunable_parameter, CFG_param_network_information, DAT_parameter):
//!   only a parameter the description declares tunable, taken from CONFIGURED to COMPUTED
//!   with the inputs' sequence rules, and read by the application at its next step; DCP 1.0
//!   acknowledges no DAT PDU, so a lost DAT_parameter is seen only as the gap before the next
//!   one (the project's master sends each change with several steps, docs/dcp.md);
//! - the heartbeat monitor of DCP 1.0 section 3.4.9.2: from STC_register on, more than the
//!   description's MaximumPeriodicInterval between two INF_state (other traffic does not
//!   count, as in DCPLib) puts the slave into its error state, and the application gets
//!   `Event::Fault` at once (command safe values: zero torque); `silence_timeout`, an
//!   extension, does the same for a master that sends nothing at all for that long;
//! - after a fault the master stays registered in ERROR_RESOLVED and may recover the slave
//!   the standard's way (INF_error, STC_reset, STC_deregister); only a master that sends
//!   nothing at all for `forget_after` is forgotten (the slave goes back to ALIVE, a project
//!   rule outside the state table), so that a restarted master can register.

use crate::dcpx::{Causality, SlaveDescription};
use crate::ids::{DataType, ErrorCode, OpMode, Scope, State};
use crate::payload;
use crate::pdu::{Pdu, RequestHeader, type_id};
use crate::slave_state::{self, Signal};
use std::collections::{BTreeMap, HashMap};
use std::net::SocketAddrV4;
use std::time::{Duration, Instant};

/// What the application must do now.
#[derive(Clone, Debug, PartialEq)]
pub enum Event {
    /// CONFIGURING: the parameters the master sent are in (`value`); build the model.
    Configure,
    /// INITIALIZING: compute the initial outputs (`set_output`), then call `initialized`.
    Initialize,
    /// NRT: the master asked for `steps` ticks; SRT: the slave's own clock ticked `steps`
    /// (more than the configured steps after a missed deadline). Read the inputs (`value`),
    /// compute, `set_output`, then call `step_done`.
    Step {
        /// How many ticks.
        steps: u32,
    },
    /// The run started (RUNNING).
    Running,
    /// STC_stop: the run is over; hold safe values.
    Stopped,
    /// The error state was entered: command safe values now (zero torque).
    Fault {
        /// The error code the slave reports.
        code: ErrorCode,
        /// Why, in words.
        cause: String,
    },
    /// STC_reset, STC_deregister, or a master that was forgotten: drop the run.
    Reset,
}

/// The two kinds of data PDU a slave receives, which share their sequence rules.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Data {
    /// DAT_input_output, by data id.
    Inputs,
    /// DAT_parameter, by param id.
    Tunables,
}

/// Datagrams to send, in order.
#[derive(Debug, Default)]
pub struct Outbox {
    /// (destination, PDU bytes).
    pub datagrams: Vec<(SocketAddrV4, Vec<u8>)>,
}

impl Outbox {
    fn push(&mut self, to: SocketAddrV4, pdu: &Pdu) {
        self.datagrams.push((to, pdu.encode()));
    }
}

/// What was dropped, by reason.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Counters {
    /// From an address or port other than the registered master's.
    pub foreign: u64,
    /// Not a PDU (wrong length, unknown type), or a response/notification sent to a slave.
    pub malformed: u64,
    /// Data PDUs older than the newest one received for their data id.
    pub stale_data: u64,
    /// Requests refused (every RSP_nack sent).
    pub refused: u64,
    /// SRT: ticks whose deadline had passed before they were served.
    pub missed_ticks: u64,
    /// Requests from the registered master's address addressed to another receiver id.
    pub misaddressed: u64,
    /// Input PDUs missing from the data sequence (the sum of the gaps seen).
    pub missed_data: u64,
    /// Requests that came one sequence id early and were held for the one before them.
    pub held: u64,
}

/// How long a slave with nothing to watch waits before it polls again (a bound on each wait,
/// not a limit of anything).
pub const IDLE_WAKE: Duration = Duration::from_secs(1);

/// How long a request that came one sequence id early waits for the one before it.
pub const REORDER_HOLD: Duration = Duration::from_millis(5);

/// In the error state, a master that sends nothing at all for this long is forgotten, by
/// default (a named limit, much longer than any heartbeat: a master that recovers the slave
/// answers within seconds).
pub const FORGET_AFTER: Duration = Duration::from_secs(60);

/// How a slave runs: its description, its port and its monitors.
#[derive(Clone, Debug)]
pub struct SlaveSettings {
    /// What the slave offers.
    pub description: SlaveDescription,
    /// The UDP port the slave receives on (the only port CFG_source_network_information may
    /// name for its inputs).
    pub local_port: u16,
    /// DCP 1.0 section 3.4.9.2: the longest time between two INF_state from the registered
    /// master before the slave enters its error state; only INF_state counts. Defaults to
    /// the description's MaximumPeriodicInterval; None: not monitored.
    pub heartbeat_timeout: Option<Duration>,
    /// An extension: the longest time without any PDU from the registered master before the
    /// slave enters its error state. Defaults to None when the heartbeat is monitored, else
    /// 1 s; a rig may set it shorter than the heartbeat for a faster stop.
    pub silence_timeout: Option<Duration>,
    /// In the error state, a master that sends nothing at all for this long is forgotten
    /// (default `FORGET_AFTER`).
    pub forget_after: Duration,
}

impl SlaveSettings {
    /// Settings for `description` on `local_port`, the monitors from the description (module
    /// documentation).
    pub fn new(description: SlaveDescription, local_port: u16) -> Self {
        let heartbeat_timeout = description.heartbeat_seconds().map(Duration::from_secs_f64);
        SlaveSettings {
            description,
            local_port,
            heartbeat_timeout,
            silence_timeout: match heartbeat_timeout {
                Some(_) => None,
                None => Some(Duration::from_secs(1)),
            },
            forget_after: FORGET_AFTER,
        }
    }
}

#[derive(Clone, Debug, Default)]
struct Config {
    time_res: Option<(u32, u32)>,
    steps: BTreeMap<u16, u32>,
    /// data id -> position -> (value reference, source type)
    inputs: BTreeMap<u16, BTreeMap<u16, (u64, DataType)>>,
    outputs: BTreeMap<u16, BTreeMap<u16, u64>>,
    scopes: BTreeMap<u16, Scope>,
    targets: BTreeMap<u16, SocketAddrV4>,
    sources: BTreeMap<u16, u16>,
    /// param id -> position -> (value reference, source type): the tunable parameters
    tunables: BTreeMap<u16, BTreeMap<u16, (u64, DataType)>>,
    /// param id -> the port its DAT_parameter arrives on
    param_sources: BTreeMap<u16, u16>,
}

/// A DCP slave without I/O: datagrams in, datagrams (`Outbox`) and application events out.
pub struct Slave {
    settings: SlaveSettings,
    state: State,
    op_mode: OpMode,
    master: Option<SocketAddrV4>,
    /// The DCP id the master gave this slave (the receiver of its STC_register).
    id: u8,
    register_seq: u16,
    next_seq: u16,
    /// A request that came one sequence id early (id, bytes, sender, arrival), held for
    /// `REORDER_HOLD` until the request before it comes.
    early: Option<(u16, Vec<u8>, SocketAddrV4, Instant)>,
    /// After STC_reset or CFG_clear: the other sequence id accepted for the next request.
    /// DCPLib's slave expects the STC_register's id + 1 again, DCPLib's master sends the
    /// reset's id + 1; the slave takes either once (docs/dcp.md).
    alt_seq: Option<u16>,
    config: Config,
    values: HashMap<u64, f64>,
    out_seq: BTreeMap<u16, u16>,
    last_in_seq: BTreeMap<u16, u16>,
    /// param id -> the newest DAT_parameter's sequence id
    last_param_seq: BTreeMap<u16, u16>,
    fresh: BTreeMap<u16, bool>,
    resume: State,
    last_contact: Instant,
    /// The last INF_state from the master (the heartbeat), or the registration.
    last_beat: Instant,
    next_tick: Option<Instant>,
    last_error: ErrorCode,
    counters: Counters,
    /// The last request answered (its sequence id and bytes) and what was sent for it.
    last_request: Option<(u16, Vec<u8>)>,
    last_replies: Vec<(SocketAddrV4, Vec<u8>)>,
    /// The master silence measured when the watchdog last fired.
    last_silence: Option<Duration>,
}

fn nack(sender: u8, resp_seq_id: u16, exp_seq_id: u16, code: ErrorCode) -> Pdu {
    Pdu::RspNack {
        resp_seq_id,
        sender,
        exp_seq_id,
        error_code: code as u16,
    }
}

/// `a` is newer than `b` in uint16 sequence arithmetic.
fn newer(a: u16, b: u16) -> bool {
    let d = a.wrapping_sub(b);
    d != 0 && d < 0x8000
}

impl Slave {
    /// A slave in state ALIVE, its clocks starting at `now`.
    pub fn new(settings: SlaveSettings, now: Instant) -> Self {
        let mut s = Slave {
            settings,
            state: State::Alive,
            op_mode: OpMode::Nrt,
            master: None,
            id: 0,
            register_seq: 0,
            next_seq: 0,
            alt_seq: None,
            early: None,
            config: Config::default(),
            values: HashMap::new(),
            out_seq: BTreeMap::new(),
            last_in_seq: BTreeMap::new(),
            last_param_seq: BTreeMap::new(),
            fresh: BTreeMap::new(),
            resume: State::Running,
            last_contact: now,
            last_beat: now,
            next_tick: None,
            last_error: ErrorCode::None,
            counters: Counters::default(),
            last_request: None,
            last_replies: Vec::new(),
            last_silence: None,
        };
        s.load_start_values();
        s
    }

    fn load_start_values(&mut self) {
        self.values = self
            .settings
            .description
            .variables
            .iter()
            .map(|v| (v.vr, v.start.unwrap_or(0.0)))
            .collect();
    }

    /// Its state.
    pub fn state(&self) -> State {
        self.state
    }
    /// The operating mode of the registration (NRT before one).
    pub fn op_mode(&self) -> OpMode {
        self.op_mode
    }
    /// The registered master's address, if any.
    pub fn master(&self) -> Option<SocketAddrV4> {
        self.master
    }
    /// What was dropped so far, by reason.
    pub fn counters(&self) -> Counters {
        self.counters
    }
    /// What the slave offers.
    pub fn description(&self) -> &SlaveDescription {
        &self.settings.description
    }
    /// Seconds per tick, once configured.
    pub fn time_resolution(&self) -> Option<f64> {
        self.config.time_res.map(|(n, d)| n as f64 / d as f64)
    }

    /// The current value of a variable (input, output or parameter).
    pub fn value(&self, vr: u64) -> Option<f64> {
        self.values.get(&vr).copied()
    }

    /// Sets an output (or any variable; the application owns its outputs).
    pub fn set_output(&mut self, vr: u64, x: f64) {
        if let Some(v) = self.values.get_mut(&vr) {
            *v = x;
        }
    }

    /// The master silence measured when the watchdog last fired (the time from the master's
    /// last PDU, or for the heartbeat monitor its last INF_state, to the error state, where
    /// the inputs read zero).
    pub fn last_silence(&self) -> Option<Duration> {
        self.last_silence
    }

    /// The DCP id the master gave this slave (0 before registration).
    pub fn id(&self) -> u8 {
        self.id
    }

    /// The ports other than the control port that CFG_source_network_information configured
    /// for inputs, or CFG_param_network_information for tunable parameters: the I/O layer
    /// receives on these too.
    pub fn data_ports(&self) -> Vec<u16> {
        let mut ports: Vec<u16> = self
            .config
            .sources
            .values()
            .chain(self.config.param_sources.values())
            .copied()
            .filter(|&p| p != self.settings.local_port)
            .collect();
        ports.sort_unstable();
        ports.dedup();
        ports
    }

    fn in_error(&self) -> bool {
        matches!(self.state, State::ErrorHandling | State::ErrorResolved)
    }

    /// When the slave must next be polled even if nothing arrives, at `now`. With nothing to
    /// watch (no master, or a master without heartbeat or silence limit) that is `IDLE_WAKE`
    /// from now: never a time in the past that would make a poll loop spin (an idle slave
    /// used to burn a core once its last contact was a second old).
    pub fn next_deadline(&self, now: Instant) -> Instant {
        let idle = now + IDLE_WAKE;
        let watch = if self.master.is_none() {
            idle
        } else if self.in_error() {
            self.last_contact + self.settings.forget_after
        } else {
            let beat = self.settings.heartbeat_timeout.map(|t| self.last_beat + t);
            let silence = self.settings.silence_timeout.map(|t| self.last_contact + t);
            match (beat, silence) {
                (Some(a), Some(b)) => a.min(b),
                (Some(a), None) | (None, Some(a)) => a,
                (None, None) => idle,
            }
        };
        let watch = match &self.early {
            Some(e) => watch.min(e.3 + REORDER_HOLD),
            None => watch,
        };
        match self.next_tick {
            Some(t) if self.state == State::Running => t.min(watch),
            _ => watch,
        }
    }

    fn notify(&mut self, out: &mut Outbox) {
        if let Some(m) = self.master {
            out.push(
                m,
                &Pdu::NtfStateChanged {
                    sender: self.id,
                    state_id: self.state as u8,
                },
            );
        }
    }

    fn enter(&mut self, s: State, out: &mut Outbox) {
        self.state = s;
        self.notify(out);
    }

    fn signal(&mut self, sig: Signal, out: &mut Outbox) {
        if let Some(s) = slave_state::on_signal(self.state, sig, self.resume) {
            self.enter(s, out);
        }
    }

    /// The application finished the initial outputs (INITIALIZING -> INITIALIZED).
    pub fn initialized(&mut self, out: &mut Outbox) {
        self.signal(Signal::Initialized, out);
    }

    /// The application finished a step: NRT COMPUTING -> COMPUTED; SRT the outputs leave now.
    pub fn step_done(&mut self, out: &mut Outbox) {
        match (self.op_mode, self.state) {
            (OpMode::Nrt, State::Computing) => self.signal(Signal::StepDone, out),
            (OpMode::Srt | OpMode::Hrt, State::Running) => self.send_outputs(false, out),
            _ => {}
        }
    }

    /// The application failed: the error state, with `cause` kept for INF_error.
    pub fn fail(&mut self, code: ErrorCode, out: &mut Outbox) {
        self.last_error = code;
        self.signal(Signal::Error, out);
        self.signal(Signal::Resolved, out);
    }

    /// Enters the error state on a fault the slave detected, for the application's event.
    fn trip(&mut self, code: ErrorCode, cause: String, out: &mut Outbox) -> Option<Event> {
        if self.in_error() {
            return None;
        }
        self.fail(code, out);
        Some(Event::Fault { code, cause })
    }

    fn send_outputs(&mut self, initialization: bool, out: &mut Outbox) {
        for (&id, positions) in &self.config.outputs {
            let scope = self.config.scopes.get(&id).copied();
            let wanted = match scope {
                Some(Scope::InitializationRunNonRealTime) | None => true,
                Some(Scope::Initialization) => initialization,
                Some(Scope::RunNonRealTime) => !initialization,
            };
            let Some(&to) = self.config.targets.get(&id) else {
                continue;
            };
            if !wanted {
                continue;
            }
            let desc = &self.settings.description;
            let mut payload_bytes = Vec::with_capacity(8 * positions.len());
            for &vr in positions.values() {
                let t = desc.by_vr(vr).map_or(DataType::Float64, |v| v.data_type);
                payload::put(
                    &mut payload_bytes,
                    t,
                    self.values.get(&vr).copied().unwrap_or(0.0),
                );
            }
            let seq = self.out_seq.entry(id).or_insert(0);
            let pdu = Pdu::DatInputOutput {
                pdu_seq_id: *seq,
                data_id: id,
                payload: payload_bytes,
            };
            *seq = seq.wrapping_add(1);
            out.push(to, &pdu);
        }
    }

    fn reset_run(&mut self) {
        self.early = None;
        self.config = Config::default();
        self.out_seq.clear();
        self.last_in_seq.clear();
        self.last_param_seq.clear();
        self.fresh.clear();
        self.next_tick = None;
        self.load_start_values();
    }

    /// The passing of time: the heartbeat monitor, the silence watchdog, forgetting a master
    /// that left, and, in SRT, the slave's clock.
    pub fn poll(&mut self, now: Instant, out: &mut Outbox) -> Option<Event> {
        if let Some(e) = self.serve_early(now, out, &mut |_| false) {
            return Some(e);
        }
        if let Some((seq, _, from, since)) = &self.early
            && now.saturating_duration_since(*since) >= REORDER_HOLD
        {
            // the request before it never came: the gap is refused as it would have been
            let answer = nack(self.id, *seq, self.next_seq, ErrorCode::InvalidSequenceId);
            self.counters.refused += 1;
            out.push(*from, &answer);
            self.early = None;
        }
        if self.master.is_some() {
            let silent = now.saturating_duration_since(self.last_contact);
            if self.in_error() {
                if silent > self.settings.forget_after {
                    // forgotten: a restarted master may register again
                    self.master = None;
                    self.id = 0;
                    self.state = State::Alive;
                    self.reset_run();
                    self.last_contact = now;
                    return Some(Event::Reset);
                }
            } else {
                let unbeaten = now.saturating_duration_since(self.last_beat);
                let fault = if let Some(limit) = self
                    .settings
                    .heartbeat_timeout
                    .filter(|&limit| unbeaten > limit)
                {
                    Some((
                        unbeaten,
                        format!(
                            "no heartbeat (INF_state) from the master for {:.1} ms (limit {:.1} ms): safe state",
                            unbeaten.as_secs_f64() * 1e3,
                            limit.as_secs_f64() * 1e3
                        ),
                    ))
                } else {
                    self.settings
                        .silence_timeout
                        .filter(|&limit| silent > limit)
                        .map(|limit| {
                            (
                                silent,
                                format!(
                                    "master silent for {:.1} ms (limit {:.1} ms): safe state",
                                    silent.as_secs_f64() * 1e3,
                                    limit.as_secs_f64() * 1e3
                                ),
                            )
                        })
                };
                if let Some((measured, cause)) = fault {
                    self.last_silence = Some(measured);
                    self.last_contact = now;
                    return self.trip(ErrorCode::ProtocolErrorHeartbeatMissed, cause, out);
                }
            }
        }
        if self.state == State::Running
            && self.op_mode != OpMode::Nrt
            && let (Some(tick), Some(period)) = (self.next_tick, self.tick_period())
            && now >= tick
        {
            // serve every tick that is due as one step of several ticks
            let mut steps = 0u32;
            let mut t = tick;
            while t <= now && steps < 1_000_000 {
                t += period;
                steps += 1;
            }
            self.counters.missed_ticks += u64::from(steps - 1);
            self.next_tick = Some(t);
            let base = self.run_steps();
            return Some(Event::Step {
                steps: base * steps,
            });
        }
        None
    }

    /// Ticks per run step (the smallest CFG_steps of the outputs).
    fn run_steps(&self) -> u32 {
        self.config
            .steps
            .values()
            .copied()
            .min()
            .unwrap_or(1)
            .max(1)
    }

    fn tick_period(&self) -> Option<Duration> {
        let (n, d) = self.config.time_res?;
        Some(Duration::from_secs_f64(
            f64::from(n) / f64::from(d) * f64::from(self.run_steps()),
        ))
    }

    /// One received datagram, for a slave that receives on its control port only (a data
    /// port other than that is refused).
    pub fn handle(
        &mut self,
        bytes: &[u8],
        from: SocketAddrV4,
        now: Instant,
        out: &mut Outbox,
    ) -> Option<Event> {
        self.handle_binding(bytes, from, now, out, &mut |_| false)
    }

    /// One received datagram. `bind` is asked to open a data port the description offers
    /// when CFG_source_network_information names it (true: receiving there from now on);
    /// the port is refused with INVALID_NETWORK_INFORMATION when it cannot.
    pub fn handle_binding(
        &mut self,
        bytes: &[u8],
        from: SocketAddrV4,
        now: Instant,
        out: &mut Outbox,
        bind: &mut dyn FnMut(u16) -> bool,
    ) -> Option<Event> {
        let event = self.handle_one(bytes, from, now, out, bind);
        if event.is_some() {
            // a held request waits for the next poll
            return event;
        }
        self.serve_early(now, out, bind)
    }

    /// The request held because it came one sequence id early, once its turn has come.
    fn serve_early(
        &mut self,
        now: Instant,
        out: &mut Outbox,
        bind: &mut dyn FnMut(u16) -> bool,
    ) -> Option<Event> {
        if self.early.as_ref().is_some_and(|e| e.0 == self.next_seq) {
            let (_, bytes, from, _) = self.early.take()?;
            return self.handle_one(&bytes, from, now, out, bind);
        }
        None
    }

    fn handle_one(
        &mut self,
        bytes: &[u8],
        from: SocketAddrV4,
        now: Instant,
        out: &mut Outbox,
        bind: &mut dyn FnMut(u16) -> bool,
    ) -> Option<Event> {
        if let Some(m) = self.master
            && from != m
        {
            self.counters.foreign += 1;
            // Another master's STC_register is refused (0x1003: the slave is not ALIVE), so
            // that it learns the slave is taken instead of timing out; nothing else from a
            // stranger is answered. The answer is sent as the receiver it asked for.
            if let Ok(Pdu::StcRegister {
                pdu_seq_id,
                receiver,
                ..
            }) = Pdu::decode(bytes)
            {
                let code = ErrorCode::ProtocolErrorPduNotAllowedInThisState;
                out.push(from, &nack(receiver, pdu_seq_id, 0, code));
            }
            return None;
        }
        let pdu = match Pdu::decode(bytes) {
            Ok(p) => p,
            Err(e) => {
                self.counters.malformed += 1;
                // a request whose sequence id is readable gets the error code, unless its
                // receiver byte is there and names another slave
                let to_us = bytes.get(3).is_none_or(|&r| r == self.id);
                if let (Some(m), true) = (self.master, bytes.len() >= 3 && bytes[0] < 0xB0 && to_us)
                {
                    let seq = u16::from_le_bytes([bytes[1], bytes[2]]);
                    self.counters.refused += 1;
                    out.push(m, &nack(self.id, seq, self.next_seq, e.code));
                }
                return None;
            }
        };
        let data = match &pdu {
            Pdu::DatInputOutput {
                pdu_seq_id,
                data_id,
                payload,
            } => Some((Data::Inputs, *pdu_seq_id, *data_id, payload)),
            Pdu::DatParameter {
                pdu_seq_id,
                param_id,
                payload,
            } => Some((Data::Tunables, *pdu_seq_id, *param_id, payload)),
            _ => None,
        };
        if let Some((kind, seq, id, payload)) = data {
            if self.master.is_none() {
                self.counters.foreign += 1;
                return None;
            }
            self.last_contact = now;
            return self.on_data(kind, seq, id, payload, out);
        }
        let Some(RequestHeader {
            pdu_seq_id: seq,
            receiver,
            state_id,
        }) = pdu.request_header()
        else {
            self.counters.malformed += 1;
            return None;
        };
        let Some(master) = self.master.or(match pdu {
            Pdu::StcRegister { .. } => Some(from),
            _ => None,
        }) else {
            // Not registered: only STC_register is executed. INF_state is answered and any
            // other request refused with 0x1003, so that a master whose slave restarted
            // learns it at once instead of timing out; the answer carries the request's
            // receiver as its sender (the slave has no id yet), as DCPLib's does.
            self.counters.refused += 1;
            let answer = match pdu {
                Pdu::InfState { .. } => Pdu::RspStateAck {
                    resp_seq_id: seq,
                    sender: receiver,
                    state_id: self.state as u8,
                },
                _ => nack(
                    receiver,
                    seq,
                    0,
                    ErrorCode::ProtocolErrorPduNotAllowedInThisState,
                ),
            };
            out.push(from, &answer);
            return None;
        };
        let is_register = matches!(pdu, Pdu::StcRegister { .. }) && self.master.is_none();
        if !is_register && receiver != self.id {
            // for another slave behind the same master address: not ours to answer
            self.counters.misaddressed += 1;
            return None;
        }
        if !is_register {
            self.last_contact = now;
            if matches!(pdu, Pdu::InfState { .. }) {
                // the heartbeat: any INF_state of the registered master proves it alive
                self.last_beat = now;
            }
        }
        let me = if is_register { receiver } else { self.id };
        if !is_register && self.alt_seq == Some(seq) {
            // the master counted on from the reset (or clear): so be it from here on
            self.next_seq = seq;
        }
        if !is_register && seq != self.next_seq {
            // A resent copy of the last request (its answer was lost) gets the same answer
            // again, and a resent STC_send_outputs the same output PDUs (same data sequence
            // ids); nothing is executed twice. DCPLib answers INVALID_SEQUENCE_ID instead,
            // which the master here also understands (docs/dcp.md).
            if self
                .last_request
                .as_ref()
                .is_some_and(|(s, b)| *s == seq && b == bytes)
            {
                self.counters.refused += 1;
                for d in &self.last_replies {
                    out.datagrams.push(d.clone());
                }
                return None;
            }
            if seq == self.next_seq.wrapping_add(1) && self.early.is_none() {
                // One ahead: a master that sends from two threads (DCPLib's heartbeat thread
                // beside its requests) can put two requests on the wire in the other order.
                // Held for REORDER_HOLD: served in order if the missing one comes, refused
                // as a gap if not.
                self.counters.held += 1;
                self.early = Some((seq, bytes.to_vec(), from, now));
                return None;
            }
            self.counters.refused += 1;
            out.push(
                master,
                &nack(me, seq, self.next_seq, ErrorCode::InvalidSequenceId),
            );
            return None;
        }
        if let Some(sid) = state_id
            && sid != self.state as u8
        {
            self.counters.refused += 1;
            let answer = nack(me, seq, seq.wrapping_add(1), ErrorCode::InvalidStateId);
            if !is_register {
                self.next_seq = seq.wrapping_add(1);
                self.last_request = Some((seq, bytes.to_vec()));
                self.last_replies = vec![(master, answer.encode())];
            }
            out.push(master, &answer);
            return None;
        }
        if is_register {
            // the id the answers carry from here on (a refused registration keeps none)
            self.id = receiver;
        }
        match self.execute(&pdu, bind) {
            Err(code) => {
                self.counters.refused += 1;
                if is_register {
                    self.id = 0;
                } else {
                    self.next_seq = seq.wrapping_add(1);
                }
                let answer = nack(me, seq, self.next_seq, code);
                out.push(master, &answer);
                if !is_register {
                    self.last_request = Some((seq, bytes.to_vec()));
                    self.last_replies = vec![(master, answer.encode())];
                }
                None
            }
            Ok(reply) => {
                if is_register {
                    self.master = Some(from);
                    self.register_seq = seq;
                    self.last_contact = now;
                    self.last_beat = now;
                }
                self.next_seq = seq.wrapping_add(1);
                self.alt_seq = None;
                if matches!(pdu, Pdu::CfgClear { .. } | Pdu::StcReset { .. }) {
                    // after CFG_clear and STC_reset the slave expects the STC_register's
                    // id + 1 again (DCPLib's slave), or this request's id + 1 (DCPLib's master)
                    self.alt_seq = Some(self.next_seq);
                    self.next_seq = self.register_seq.wrapping_add(1);
                }
                let first = out.datagrams.len();
                out.push(master, &reply);
                let event = self.after(&pdu, out);
                self.last_request = Some((seq, bytes.to_vec()));
                // the answer and any output PDUs, for a resent copy (not the notifications)
                self.last_replies = out.datagrams[first..]
                    .iter()
                    .filter(|d| d.1.first() != Some(&type_id::NTF_STATE_CHANGED))
                    .cloned()
                    .collect();
                event
            }
        }
    }

    /// The most consecutive data PDUs carrying `positions` that may go missing: the smallest
    /// `maxConsecMissedPdus` of the variables configured there.
    fn missed_limit(&self, positions: &BTreeMap<u16, (u64, DataType)>) -> Option<u32> {
        let desc = &self.settings.description;
        positions
            .values()
            .filter_map(|&(vr, _)| desc.by_vr(vr).and_then(|v| v.max_consec_missed_pdus))
            .min()
    }

    /// Whether data PDUs (inputs, tunable parameters) are taken in the current state: from
    /// CONFIGURED to COMPUTED, the states of a configured run.
    fn receives_data(&self) -> bool {
        matches!(
            self.state,
            State::Configured
                | State::Initializing
                | State::Initialized
                | State::Synchronizing
                | State::Synchronized
                | State::Running
                | State::Computing
                | State::Computed
        )
    }

    /// A data PDU: DAT_input_output (`Data::Inputs`) or DAT_parameter (`Data::Tunables`),
    /// taken at once; the application reads the values with `value` at its next step. One set
    /// of sequence rules for both: a duplicate or older PDU is dropped and counted, never a
    /// fault; a gap is counted and limited by the smallest `maxConsecMissedPdus` of the
    /// variables the PDU carries. DCP 1.0 acknowledges no DAT PDU: a lost one is known to the
    /// slave only by the gap the next one shows (docs/dcp.md, "Tunable parameters").
    fn on_data(
        &mut self,
        kind: Data,
        seq: u16,
        id: u16,
        payload_bytes: &[u8],
        out: &mut Outbox,
    ) -> Option<Event> {
        // (fields, not methods: the configuration stays borrowed while the counters change)
        let (table, last_seen) = match kind {
            Data::Inputs => (&self.config.inputs, &self.last_in_seq),
            Data::Tunables => (&self.config.tunables, &self.last_param_seq),
        };
        let Some(positions) = table.get(&id) else {
            self.counters.malformed += 1;
            return None;
        };
        if !self.receives_data() {
            self.counters.malformed += 1;
            return None;
        }
        let missed = match last_seen.get(&id) {
            Some(&last) if !newer(seq, last) => {
                self.counters.stale_data += 1;
                return None;
            }
            Some(&last) => u32::from(seq.wrapping_sub(last)) - 1,
            None => 0,
        };
        let types: Vec<DataType> = positions.values().map(|&(_, t)| t).collect();
        let limit = self.missed_limit(positions);
        let Ok(values) = payload::read(&types, payload_bytes) else {
            self.counters.malformed += 1;
            return None;
        };
        self.counters.missed_data += u64::from(missed);
        match kind {
            Data::Inputs => self.last_in_seq.insert(id, seq),
            Data::Tunables => self.last_param_seq.insert(id, seq),
        };
        if let Some(limit) = limit
            && missed > limit
        {
            let (pdus, of) = match kind {
                Data::Inputs => ("input", "data id"),
                Data::Tunables => ("DAT_parameter", "param id"),
            };
            return self.trip(
                ErrorCode::ProtocolErrorGeneric,
                format!(
                    "{missed} consecutive {pdus} PDUs of {of} {id} missing (maxConsecMissedPdus {limit}): safe state"
                ),
                out,
            );
        }
        let table = match kind {
            Data::Inputs => &self.config.inputs,
            Data::Tunables => &self.config.tunables,
        };
        for (&(vr, _), x) in table.get(&id)?.values().zip(values) {
            self.values.insert(vr, x);
        }
        if kind == Data::Inputs {
            self.fresh.insert(id, true);
        }
        None
    }

    /// Checks and carries out a request; returns the response to send, or the error code.
    fn execute(&mut self, pdu: &Pdu, bind: &mut dyn FnMut(u16) -> bool) -> Result<Pdu, ErrorCode> {
        let seq = pdu.request_header().map_or(0, |h| h.pdu_seq_id);
        let ack = Pdu::RspAck {
            resp_seq_id: seq,
            sender: self.id,
        };
        let desc = &self.settings.description;
        let configuring = self.state == State::Configuration;
        let cfg_allowed = || {
            if configuring {
                Ok(())
            } else {
                Err(ErrorCode::ProtocolErrorPduNotAllowedInThisState)
            }
        };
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
            Pdu::CfgTimeRes {
                numerator,
                denominator,
                ..
            } => {
                cfg_allowed()?;
                if !desc.resolutions.contains(&(*numerator, *denominator)) {
                    return Err(ErrorCode::InvalidTimeResolution);
                }
                self.config.time_res = Some((*numerator, *denominator));
            }
            Pdu::CfgSteps { steps, data_id, .. } => {
                cfg_allowed()?;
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
                cfg_allowed()?;
                let v = desc
                    .by_vr(*target_vr)
                    .filter(|v| v.causality == Causality::Input)
                    .ok_or(ErrorCode::InvalidValueReference)?;
                let t = DataType::from_repr(*source_data_type)
                    .filter(|&t| t == v.data_type && payload::supported(t))
                    .ok_or(ErrorCode::InvalidSourceDataType)?;
                // each input once, at one place: the configuration stays as small as the
                // description whatever a master sends
                let elsewhere = self.config.inputs.iter().any(|(&id, m)| {
                    m.iter()
                        .any(|(&q, x)| x.0 == *target_vr && (id, q) != (*data_id, *pos))
                });
                if elsewhere {
                    return Err(ErrorCode::InvalidValueReference);
                }
                self.config
                    .inputs
                    .entry(*data_id)
                    .or_default()
                    .insert(*pos, (*target_vr, t));
            }
            Pdu::CfgOutput {
                data_id,
                pos,
                source_vr,
                ..
            } => {
                cfg_allowed()?;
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
                cfg_allowed()?;
                let s = Scope::from_repr(*scope).ok_or(ErrorCode::InvalidScope)?;
                self.config.scopes.insert(*data_id, s);
            }
            Pdu::CfgTargetNetworkInformation {
                data_id, endpoint, ..
            } => {
                cfg_allowed()?;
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
                cfg_allowed()?;
                if endpoint.transport_protocol != 0 {
                    return Err(ErrorCode::InvalidTransportProtocol);
                }
                // the control port (one socket: inputs keep their order with the requests),
                // or a port the description offers, if the I/O layer can open it
                let port = endpoint.port;
                let offered = desc.udp.as_ref().is_some_and(|u| u.offers_data_port(port));
                let usable = port == self.settings.local_port
                    || (port != 0
                        && offered
                        && (self.config.sources.values().any(|&p| p == port) || bind(port)));
                if !usable {
                    return Err(ErrorCode::InvalidNetworkInformation);
                }
                self.config.sources.insert(*data_id, port);
            }
            Pdu::CfgParameter {
                parameter_vr,
                source_data_type,
                payload: bytes,
                ..
            } => {
                cfg_allowed()?;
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
            Pdu::CfgClear { .. } => {
                cfg_allowed()?;
                self.reset_run();
            }
            Pdu::CfgTunableParameter {
                param_id,
                pos,
                parameter_vr,
                source_data_type,
                ..
            } => {
                cfg_allowed()?;
                let v = desc
                    .by_vr(*parameter_vr)
                    .filter(|v| v.causality == Causality::Parameter && v.tunable)
                    .ok_or(ErrorCode::InvalidValueReference)?;
                let t = DataType::from_repr(*source_data_type)
                    .filter(|&t| t == v.data_type && payload::supported(t))
                    .ok_or(ErrorCode::InvalidSourceDataType)?;
                let elsewhere = self.config.tunables.iter().any(|(&id, m)| {
                    m.iter()
                        .any(|(&q, x)| x.0 == *parameter_vr && (id, q) != (*param_id, *pos))
                });
                if elsewhere {
                    return Err(ErrorCode::InvalidValueReference);
                }
                self.config
                    .tunables
                    .entry(*param_id)
                    .or_default()
                    .insert(*pos, (*parameter_vr, t));
            }
            Pdu::CfgParamNetworkInformation {
                param_id, endpoint, ..
            } => {
                cfg_allowed()?;
                if endpoint.transport_protocol != 0 {
                    return Err(ErrorCode::InvalidTransportProtocol);
                }
                // as for inputs: the control port, or a port the description offers for
                // DAT_parameter, if the I/O layer can open it
                let port = endpoint.port;
                let offered = desc.udp.as_ref().is_some_and(|u| u.offers_param_port(port));
                let open = |p: &u16| *p == port;
                let usable = port == self.settings.local_port
                    || (port != 0
                        && offered
                        && (self.config.sources.values().any(open)
                            || self.config.param_sources.values().any(open)
                            || bind(port)));
                if !usable {
                    return Err(ErrorCode::InvalidNetworkInformation);
                }
                self.config.param_sources.insert(*param_id, port);
            }
            Pdu::CfgLogging { .. } => {
                cfg_allowed()?;
                return Err(ErrorCode::NotSupportedPdu);
            }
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
        Ok(ack)
    }

    fn check_complete(&self) -> Result<(), ErrorCode> {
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

    /// The state changes an acknowledged request causes, and the event for the application.
    fn after(&mut self, pdu: &Pdu, out: &mut Outbox) -> Option<Event> {
        use State::*;
        let next = slave_state::on_request(self.state, pdu.type_id(), self.op_mode).ok()?;
        match pdu {
            Pdu::StcRegister { .. } => {
                self.enter(next, out);
                None
            }
            Pdu::StcPrepare { .. } => {
                self.enter(next, out);
                self.signal(Signal::Prepared, out);
                None
            }
            Pdu::StcConfigure { .. } => {
                self.enter(next, out);
                self.signal(Signal::Configured, out);
                Some(Event::Configure)
            }
            Pdu::StcInitialize { .. } => {
                self.enter(next, out);
                Some(Event::Initialize)
            }
            Pdu::StcSendOutputs { .. } => {
                self.enter(next, out);
                let init = next == SendingI;
                self.send_outputs(init, out);
                self.signal(Signal::SendComplete, out);
                None
            }
            Pdu::StcRun { .. } => {
                self.enter(next, out);
                if next == Synchronizing {
                    self.signal(Signal::Synchronized, out);
                    None
                } else {
                    self.next_tick = self.tick_period().map(|p| self.last_contact + p);
                    self.fresh.clear();
                    Some(Event::Running)
                }
            }
            Pdu::StcDoStep { steps, .. } => {
                self.resume = self.state;
                self.enter(next, out);
                for f in self.fresh.values_mut() {
                    *f = false;
                }
                Some(Event::Step { steps: *steps })
            }
            Pdu::StcStop { .. } => {
                self.enter(next, out);
                self.signal(Signal::Stopped, out);
                Some(Event::Stopped)
            }
            Pdu::StcReset { .. } => {
                // back in CONFIGURATION: the heartbeat is watched afresh, as from STC_register
                self.last_beat = self.last_contact;
                self.reset_run();
                self.enter(next, out);
                self.last_error = ErrorCode::None;
                Some(Event::Reset)
            }
            Pdu::StcDeregister { .. } => {
                self.enter(next, out);
                self.master = None;
                self.id = 0;
                self.reset_run();
                Some(Event::Reset)
            }
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dcpx::{UdpEndpoints, Variable};

    fn desc() -> SlaveDescription {
        SlaveDescription {
            name: "unit".into(),
            uuid: *b"unit-test-slave!",
            description: String::new(),
            op_modes: vec![OpMode::Nrt, OpMode::Srt],
            resolutions: vec![(1, 1000)],
            default_steps: 2,
            heartbeat: Some((1, 10)),
            udp: Some(UdpEndpoints {
                control_host: None,
                control_port: Some(9),
                data_ports: vec![],
                param_ports: vec![],
                max_pdu_size: 65_507,
            }),
            can_monitor_heartbeat: true,
            can_handle_reset: true,
            variables: vec![Variable {
                name: "y".into(),
                vr: 2,
                causality: Causality::Output,
                data_type: DataType::Float64,
                start: None,
                min: None,
                max: None,
                max_consec_missed_pdus: None,
                tunable: false,
                description: String::new(),
            }],
        }
    }

    const MASTER: SocketAddrV4 = SocketAddrV4::new(std::net::Ipv4Addr::LOCALHOST, 5000);

    fn registered(now: Instant, mode: OpMode) -> (Slave, Outbox) {
        registered_with(desc(), now, mode)
    }

    fn registered_with(d: SlaveDescription, now: Instant, mode: OpMode) -> (Slave, Outbox) {
        let mut s = Slave::new(SlaveSettings::new(d, 9), now);
        let mut out = Outbox::default();
        let reg = Pdu::StcRegister {
            pdu_seq_id: 0,
            receiver: 0,
            state_id: 0,
            slave_uuid: *b"unit-test-slave!",
            op_mode: mode as u8,
            major_version: 1,
            minor_version: 0,
        };
        s.handle(&reg.encode(), MASTER, now, &mut out);
        assert_eq!(s.state(), State::Configuration);
        (s, out)
    }

    #[test]
    fn data_sequence_ids_compare_with_wrap_around() {
        assert!(newer(1, 0) && newer(0, 65_535) && newer(0x7FFF, 0));
        assert!(!newer(0, 0) && !newer(65_535, 0) && !newer(0x8000, 0));
    }

    #[test]
    fn a_slave_with_nothing_to_watch_is_never_due_in_the_past() {
        // no master, a minute after the last contact: due IDLE_WAKE from now, not a minute ago
        // (a deadline in the past made the socket loop spin at 100 % of a core)
        let t0 = Instant::now();
        let s = Slave::new(SlaveSettings::new(desc(), 9), t0);
        let later = t0 + Duration::from_secs(60);
        assert_eq!(s.next_deadline(later), later + IDLE_WAKE);
        // a registered master with neither heartbeat nor silence limit: the same
        let mut settings = SlaveSettings::new(desc(), 9);
        settings.heartbeat_timeout = None;
        settings.silence_timeout = None;
        let mut s = Slave::new(settings, t0);
        let reg = Pdu::StcRegister {
            pdu_seq_id: 0,
            receiver: 0,
            state_id: 0,
            slave_uuid: *b"unit-test-slave!",
            op_mode: OpMode::Nrt as u8,
            major_version: 1,
            minor_version: 0,
        };
        s.handle(&reg.encode(), MASTER, t0, &mut Outbox::default());
        assert_eq!(s.master(), Some(MASTER));
        assert_eq!(s.next_deadline(later), later + IDLE_WAKE);
    }

    #[test]
    fn registration_names_the_master_and_arms_the_watchdog() {
        let t0 = Instant::now();
        let (s, out) = registered(t0, OpMode::Nrt);
        assert_eq!(s.master(), Some(MASTER));
        // RSP_ack, then NTF(CONFIGURATION), both to the master
        assert_eq!(out.datagrams.len(), 2);
        assert!(out.datagrams.iter().all(|d| d.0 == MASTER));
        assert_eq!(s.next_deadline(t0), t0 + Duration::from_millis(100));
        assert_eq!(s.last_silence(), None);
    }

    #[test]
    fn the_watchdog_measures_the_silence_and_fail_enters_the_error_state() {
        let t0 = Instant::now();
        let (mut s, mut out) = registered(t0, OpMode::Nrt);
        assert_eq!(
            s.poll(t0 + Duration::from_millis(100), &mut out),
            None,
            "not yet"
        );
        let ev = s.poll(t0 + Duration::from_millis(130), &mut out);
        assert!(matches!(
            ev,
            Some(Event::Fault {
                code: ErrorCode::ProtocolErrorHeartbeatMissed,
                ..
            })
        ));
        assert_eq!(s.last_silence(), Some(Duration::from_millis(130)));
        assert_eq!(s.state(), State::ErrorResolved);

        let (mut s, mut out) = registered(t0, OpMode::Nrt);
        s.fail(ErrorCode::InvalidPayload, &mut out);
        assert_eq!(s.state(), State::ErrorResolved);
        let inf = Pdu::InfError {
            pdu_seq_id: 1,
            receiver: 0,
        };
        out.datagrams.clear();
        s.handle(&inf.encode(), MASTER, t0, &mut out);
        let reply = Pdu::decode(&out.datagrams[0].1).unwrap();
        assert_eq!(
            reply,
            Pdu::RspErrorAck {
                resp_seq_id: 1,
                sender: 0,
                error_code: ErrorCode::InvalidPayload as u16
            }
        );
    }

    #[test]
    fn cfg_clear_forgets_the_configuration() {
        let t0 = Instant::now();
        let (mut s, mut out) = registered(t0, OpMode::Nrt);
        let send = |s: &mut Slave, out: &mut Outbox, p: Pdu| {
            out.datagrams.clear();
            s.handle(&p.encode(), MASTER, t0, out);
            Pdu::decode(&out.datagrams[0].1).unwrap()
        };
        let ack = |seq| Pdu::RspAck {
            resp_seq_id: seq,
            sender: 0,
        };
        let res = Pdu::CfgTimeRes {
            pdu_seq_id: 1,
            receiver: 0,
            numerator: 1,
            denominator: 1000,
        };
        assert_eq!(send(&mut s, &mut out, res), ack(1));
        assert_eq!(
            send(
                &mut s,
                &mut out,
                Pdu::CfgClear {
                    pdu_seq_id: 2,
                    receiver: 0
                }
            ),
            ack(2)
        );
        // after CFG_clear the slave expects the STC_register's id + 1 again, and has no
        // time resolution any more
        let prepare = Pdu::StcPrepare {
            pdu_seq_id: 1,
            receiver: 0,
            state_id: State::Configuration as u8,
        };
        assert_eq!(
            send(&mut s, &mut out, prepare),
            Pdu::RspNack {
                resp_seq_id: 1,
                sender: 0,
                exp_seq_id: 2,
                error_code: ErrorCode::IncompleteConfigTimeResolution as u16
            }
        );
    }

    #[test]
    fn srt_ticks_on_the_slaves_clock_and_counts_missed_deadlines() {
        use crate::pdu::Ipv4Endpoint;
        let t0 = Instant::now();
        let (mut s, mut out) = registered(t0, OpMode::Srt);
        let mut seq = 1u16;
        let mut send =
            |s: &mut Slave, out: &mut Outbox, p: &dyn Fn(u16, u8) -> Pdu, at: Instant| {
                out.datagrams.clear();
                let ev = s.handle(&p(seq, s.state() as u8).encode(), MASTER, at, out);
                let reply = Pdu::decode(&out.datagrams[0].1).unwrap();
                assert_eq!(
                    reply,
                    Pdu::RspAck {
                        resp_seq_id: seq,
                        sender: 0
                    },
                    "request {seq}"
                );
                seq += 1;
                ev
            };
        let target = Ipv4Endpoint::new(0, MASTER);
        send(
            &mut s,
            &mut out,
            &|q, _| Pdu::CfgTimeRes {
                pdu_seq_id: q,
                receiver: 0,
                numerator: 1,
                denominator: 1000,
            },
            t0,
        );
        send(
            &mut s,
            &mut out,
            &|q, _| Pdu::CfgOutput {
                pdu_seq_id: q,
                receiver: 0,
                data_id: 1,
                pos: 0,
                source_vr: 2,
            },
            t0,
        );
        send(
            &mut s,
            &mut out,
            &|q, _| Pdu::CfgSteps {
                pdu_seq_id: q,
                receiver: 0,
                steps: 2,
                data_id: 1,
            },
            t0,
        );
        send(
            &mut s,
            &mut out,
            &|q, _| Pdu::CfgScope {
                pdu_seq_id: q,
                receiver: 0,
                data_id: 1,
                scope: 0,
            },
            t0,
        );
        send(
            &mut s,
            &mut out,
            &|q, _| Pdu::CfgTargetNetworkInformation {
                pdu_seq_id: q,
                receiver: 0,
                data_id: 1,
                endpoint: target,
            },
            t0,
        );
        send(
            &mut s,
            &mut out,
            &|q, st| Pdu::StcPrepare {
                pdu_seq_id: q,
                receiver: 0,
                state_id: st,
            },
            t0,
        );
        assert_eq!(s.state(), State::Prepared);
        let ev = send(
            &mut s,
            &mut out,
            &|q, st| Pdu::StcConfigure {
                pdu_seq_id: q,
                receiver: 0,
                state_id: st,
            },
            t0,
        );
        assert_eq!(ev, Some(Event::Configure));
        send(
            &mut s,
            &mut out,
            &|q, st| Pdu::StcRun {
                pdu_seq_id: q,
                receiver: 0,
                state_id: st,
                time: 0,
            },
            t0,
        );
        assert_eq!(s.state(), State::Synchronized);
        let ev = send(
            &mut s,
            &mut out,
            &|q, st| Pdu::StcRun {
                pdu_seq_id: q,
                receiver: 0,
                state_id: st,
                time: 0,
            },
            t0,
        );
        assert_eq!((ev, s.state()), (Some(Event::Running), State::Running));
        // ticks of 1 ms, 2 per step: the first step is due 2 ms after STC_run
        let ms = |x: u64| t0 + Duration::from_micros(x);
        assert_eq!(
            s.next_deadline(t0),
            ms(2_000),
            "the next tick, before the watchdog"
        );
        assert_eq!(s.poll(ms(1_900), &mut out), None);
        assert_eq!(s.poll(ms(2_000), &mut out), Some(Event::Step { steps: 2 }));
        // the application answers: in SRT the outputs leave at once, to the configured target
        out.datagrams.clear();
        s.set_output(2, 0.25);
        s.step_done(&mut out);
        assert_eq!(out.datagrams.len(), 1);
        assert_eq!(out.datagrams[0].0, MASTER);
        assert!(matches!(
            Pdu::decode(&out.datagrams[0].1).unwrap(),
            Pdu::DatInputOutput { data_id: 1, .. }
        ));
        // served late, at 9 ms: the steps due at 4, 6 and 8 ms are one step of 6 ticks, and
        // two deadlines count as missed; the next is at 10 ms
        let ev = s.poll(ms(9_000), &mut out);
        assert_eq!(ev, Some(Event::Step { steps: 6 }));
        assert_eq!(s.counters().missed_ticks, 2);
        assert_eq!(s.next_deadline(ms(9_000)), ms(10_000));
    }

    #[test]
    fn malformed_and_stray_datagrams_are_counted_and_a_readable_request_is_answered() {
        let t0 = Instant::now();
        // before registration: data from anyone is foreign
        let mut s = Slave::new(SlaveSettings::new(desc(), 9), t0);
        let mut out = Outbox::default();
        let dat = Pdu::DatInputOutput {
            pdu_seq_id: 0,
            data_id: 0,
            payload: vec![],
        };
        s.handle(&dat.encode(), MASTER, t0, &mut out);
        assert_eq!(s.counters().foreign, 1);
        let (mut s, mut out) = registered(t0, OpMode::Nrt);
        // a truncated STC_prepare (type, sequence id 1, no state): INVALID_LENGTH to the master
        out.datagrams.clear();
        s.handle(&[0x03, 0x01, 0x00], MASTER, t0, &mut out);
        assert_eq!(
            Pdu::decode(&out.datagrams[0].1).unwrap(),
            Pdu::RspNack {
                resp_seq_id: 1,
                sender: 0,
                exp_seq_id: 1,
                error_code: ErrorCode::InvalidLength as u16
            }
        );
        // two bytes: no readable sequence id, nothing answered
        out.datagrams.clear();
        s.handle(&[0x03, 0x01], MASTER, t0, &mut out);
        assert!(out.datagrams.is_empty());
        // a broken response sent to a slave: not a request, nothing answered
        s.handle(&[0xB0, 0x01, 0x00], MASTER, t0, &mut out);
        assert!(out.datagrams.is_empty());
        // a well-formed notification is no request either
        let ntf = Pdu::NtfStateChanged {
            sender: 0,
            state_id: 0,
        };
        s.handle(&ntf.encode(), MASTER, t0, &mut out);
        assert!(out.datagrams.is_empty());
        let c = s.counters();
        assert_eq!((c.malformed, c.refused, c.foreign), (4, 1, 0), "{c:?}");
    }

    /// `desc()` with an input `u` (vr 1) and a second output `z` (vr 3).
    fn desc_io() -> SlaveDescription {
        let mut d = desc();
        let var = |name: &str, vr, causality| Variable {
            name: name.into(),
            vr,
            causality,
            data_type: DataType::Float64,
            start: None,
            min: None,
            max: None,
            max_consec_missed_pdus: None,
            tunable: false,
            description: String::new(),
        };
        d.variables.push(var("u", 1, Causality::Input));
        d.variables.push(var("z", 3, Causality::Output));
        d
    }

    /// A registered slave of `desc_io()` and the master's next sequence id.
    struct Session {
        s: Slave,
        out: Outbox,
        seq: u16,
        t: Instant,
    }

    impl Session {
        fn new(mode: OpMode) -> Self {
            let t = Instant::now();
            let (s, out) = registered_with(desc_io(), t, mode);
            Session { s, out, seq: 1, t }
        }

        /// Sends the request `p(seq, state)`; returns the first datagram answered, decoded.
        fn req(&mut self, p: impl Fn(u16, u8) -> Pdu) -> Pdu {
            self.out.datagrams.clear();
            let pdu = p(self.seq, self.s.state() as u8);
            self.s.handle(&pdu.encode(), MASTER, self.t, &mut self.out);
            self.seq += 1;
            Pdu::decode(&self.out.datagrams[0].1).unwrap()
        }

        fn ack(&mut self, p: impl Fn(u16, u8) -> Pdu) {
            let seq = self.seq;
            assert_eq!(
                self.req(p),
                Pdu::RspAck {
                    resp_seq_id: seq,
                    sender: 0
                },
                "request {seq}"
            );
        }

        /// STC_send_outputs in the slave's current state.
        fn send_outputs(&mut self) {
            self.ack(|q, st| Pdu::StcSendOutputs {
                pdu_seq_id: q,
                receiver: 0,
                state_id: st,
            });
        }

        /// STC_run twice (CONFIGURED -> SYNCHRONIZED -> RUNNING).
        fn run(&mut self) {
            for _ in 0..2 {
                self.ack(|q, st| Pdu::StcRun {
                    pdu_seq_id: q,
                    receiver: 0,
                    state_id: st,
                    time: 0,
                });
            }
            assert_eq!(self.s.state(), State::Running);
        }

        /// The data ids of the output PDUs in the outbox, in order.
        fn sent_data_ids(&self) -> Vec<u16> {
            self.out
                .datagrams
                .iter()
                .filter_map(|d| match Pdu::decode(&d.1) {
                    Ok(Pdu::DatInputOutput { data_id, .. }) => Some(data_id),
                    _ => None,
                })
                .collect()
        }

        fn data(&mut self, pdu_seq_id: u16, data_id: u16, payload: Vec<u8>) {
            let p = Pdu::DatInputOutput {
                pdu_seq_id,
                data_id,
                payload,
            };
            self.s.handle(&p.encode(), MASTER, self.t, &mut self.out);
        }

        /// Input u on data id 3 (both scopes); output y on data id 1 (Initialization only),
        /// output z on data id 2 (Run only); then STC_prepare and STC_configure: CONFIGURED.
        fn configure(&mut self) {
            use crate::pdu::Ipv4Endpoint;
            let target = Ipv4Endpoint::new(0, MASTER);
            let source = Ipv4Endpoint::new(0, SocketAddrV4::new(std::net::Ipv4Addr::LOCALHOST, 9));
            self.ack(|q, _| Pdu::CfgTimeRes {
                pdu_seq_id: q,
                receiver: 0,
                numerator: 1,
                denominator: 1000,
            });
            self.ack(|q, _| Pdu::CfgInput {
                pdu_seq_id: q,
                receiver: 0,
                data_id: 3,
                pos: 0,
                target_vr: 1,
                source_data_type: DataType::Float64 as u8,
            });
            self.ack(|q, _| Pdu::CfgSourceNetworkInformation {
                pdu_seq_id: q,
                receiver: 0,
                data_id: 3,
                endpoint: source,
            });
            for (id, vr, scope) in [
                (1, 2, Scope::Initialization),
                (2, 3, Scope::RunNonRealTime),
                (3, 0, Scope::InitializationRunNonRealTime),
            ] {
                if vr != 0 {
                    self.ack(|q, _| Pdu::CfgOutput {
                        pdu_seq_id: q,
                        receiver: 0,
                        data_id: id,
                        pos: 0,
                        source_vr: vr,
                    });
                    self.ack(|q, _| Pdu::CfgSteps {
                        pdu_seq_id: q,
                        receiver: 0,
                        steps: 1,
                        data_id: id,
                    });
                    self.ack(|q, _| Pdu::CfgTargetNetworkInformation {
                        pdu_seq_id: q,
                        receiver: 0,
                        data_id: id,
                        endpoint: target,
                    });
                }
                self.ack(|q, _| Pdu::CfgScope {
                    pdu_seq_id: q,
                    receiver: 0,
                    data_id: id,
                    scope: scope as u8,
                });
            }
            self.ack(|q, st| Pdu::StcPrepare {
                pdu_seq_id: q,
                receiver: 0,
                state_id: st,
            });
            self.ack(|q, st| Pdu::StcConfigure {
                pdu_seq_id: q,
                receiver: 0,
                state_id: st,
            });
            assert_eq!(self.s.state(), State::Configured);
        }
    }

    #[test]
    fn every_dropped_datagram_and_refused_request_is_counted_by_its_reason() {
        let t0 = Instant::now();
        let mut s = Slave::new(SlaveSettings::new(desc_io(), 9), t0);
        let mut out = Outbox::default();
        let count = |s: &Slave| {
            let c = s.counters();
            (c.foreign, c.malformed, c.stale_data, c.refused)
        };
        // Before registration INF_state is answered with the state, and refused
        let inf = Pdu::InfState {
            pdu_seq_id: 7,
            receiver: 0,
        };
        s.handle(&inf.encode(), MASTER, t0, &mut out);
        assert_eq!(
            Pdu::decode(&out.datagrams[0].1).unwrap(),
            Pdu::RspStateAck {
                resp_seq_id: 7,
                sender: 0,
                state_id: State::Alive as u8
            }
        );
        // any other request gets 0x1003, to whoever sent it
        let other = SocketAddrV4::new(std::net::Ipv4Addr::LOCALHOST, 6000);
        out.datagrams.clear();
        let res = Pdu::CfgTimeRes {
            pdu_seq_id: 8,
            receiver: 0,
            numerator: 1,
            denominator: 1000,
        };
        s.handle(&res.encode(), other, t0, &mut out);
        assert_eq!(out.datagrams[0].0, other);
        assert_eq!(
            Pdu::decode(&out.datagrams[0].1).unwrap(),
            nack(0, 8, 0, ErrorCode::ProtocolErrorPduNotAllowedInThisState)
        );
        assert_eq!(count(&s), (0, 0, 0, 2));
        // a refused STC_register (another slave's uuid) is answered to its sender, counted,
        // and leaves the slave unregistered, expecting any sequence id
        let reg = |seq, uuid: &[u8; 16]| Pdu::StcRegister {
            pdu_seq_id: seq,
            receiver: 0,
            state_id: 0,
            slave_uuid: *uuid,
            op_mode: OpMode::Nrt as u8,
            major_version: 1,
            minor_version: 0,
        };
        out.datagrams.clear();
        s.handle(&reg(40, b"another-slave!!!").encode(), other, t0, &mut out);
        assert_eq!(
            (
                out.datagrams[0].0,
                Pdu::decode(&out.datagrams[0].1).unwrap()
            ),
            (other, nack(0, 40, 0, ErrorCode::InvalidUuid))
        );
        assert_eq!((s.master(), s.state()), (None, State::Alive));
        assert_eq!(count(&s), (0, 0, 0, 3));
        out.datagrams.clear();
        s.handle(&reg(41, b"unit-test-slave!").encode(), MASTER, t0, &mut out);
        assert_eq!(
            Pdu::decode(&out.datagrams[0].1).unwrap(),
            Pdu::RspAck {
                resp_seq_id: 41,
                sender: 0
            }
        );
        assert_eq!(s.master(), Some(MASTER));
        // registered: a datagram from elsewhere is foreign, whatever it holds; unanswered,
        // but for another master's STC_register, refused (0x1003) so it learns the slave is
        // taken, with the receiver it asked for as sender; the slave stays this master's
        out.datagrams.clear();
        s.handle(&inf.encode(), other, t0, &mut out);
        assert_eq!(count(&s), (1, 0, 0, 3));
        assert!(out.datagrams.is_empty());
        s.handle(&reg(7, b"unit-test-slave!").encode(), other, t0, &mut out);
        assert_eq!(count(&s), (2, 0, 0, 3));
        assert_eq!(
            (
                out.datagrams[0].0,
                Pdu::decode(&out.datagrams[0].1).unwrap()
            ),
            (
                other,
                nack(0, 7, 0, ErrorCode::ProtocolErrorPduNotAllowedInThisState)
            )
        );
        assert_eq!(
            (s.master(), s.state(), out.datagrams.len()),
            (Some(MASTER), State::Configuration, 1)
        );
        // a request out of sequence: INVALID_SEQUENCE_ID with the expected id
        out.datagrams.clear();
        let inf_at = |seq| Pdu::InfState {
            pdu_seq_id: seq,
            receiver: 0,
        };
        s.handle(&inf_at(50).encode(), MASTER, t0, &mut out);
        assert_eq!(
            Pdu::decode(&out.datagrams[0].1).unwrap(),
            nack(0, 50, 42, ErrorCode::InvalidSequenceId)
        );
        assert_eq!(count(&s), (2, 0, 0, 4));
        // a state id that is not the slave's: INVALID_STATE_ID, and the sequence moves on
        out.datagrams.clear();
        let prepare = |seq, st: State| Pdu::StcPrepare {
            pdu_seq_id: seq,
            receiver: 0,
            state_id: st as u8,
        };
        s.handle(&prepare(42, State::Running).encode(), MASTER, t0, &mut out);
        assert_eq!(
            Pdu::decode(&out.datagrams[0].1).unwrap(),
            nack(0, 42, 43, ErrorCode::InvalidStateId)
        );
        assert_eq!(count(&s), (2, 0, 0, 5));
        // a request the slave cannot carry out: its error code, and the sequence moves on
        out.datagrams.clear();
        s.handle(
            &prepare(43, State::Configuration).encode(),
            MASTER,
            t0,
            &mut out,
        );
        assert_eq!(
            Pdu::decode(&out.datagrams[0].1).unwrap(),
            nack(0, 43, 44, ErrorCode::IncompleteConfigTimeResolution)
        );
        assert_eq!(count(&s), (2, 0, 0, 6));
        out.datagrams.clear();
        s.handle(&inf_at(44).encode(), MASTER, t0, &mut out);
        assert!(matches!(
            Pdu::decode(&out.datagrams[0].1).unwrap(),
            Pdu::RspStateAck {
                resp_seq_id: 44,
                ..
            }
        ));
        assert_eq!(count(&s), (2, 0, 0, 6), "an answered request is no refusal");
        // the same sequence id again with other bytes is no copy of the last request: not
        // its answer again, but INVALID_SEQUENCE_ID
        out.datagrams.clear();
        let other_request = Pdu::InfError {
            pdu_seq_id: 44,
            receiver: 0,
        };
        s.handle(&other_request.encode(), MASTER, t0, &mut out);
        assert_eq!(out.datagrams.len(), 1);
        assert_eq!(
            Pdu::decode(&out.datagrams[0].1).unwrap(),
            nack(0, 44, 45, ErrorCode::InvalidSequenceId)
        );
        assert_eq!(count(&s), (2, 0, 0, 7));
    }

    #[test]
    fn requests_the_slave_cannot_carry_out_are_refused_with_their_codes() {
        let mut r = Session::new(OpMode::Nrt);
        let refused = |r: &mut Session, p: &dyn Fn(u16, u8) -> Pdu, code: ErrorCode| {
            let seq = r.seq;
            assert_eq!(r.req(p), nack(0, seq, seq + 1, code), "request {seq}");
        };
        // an input fed from another type than its own, although that type is supported
        refused(
            &mut r,
            &|q, _| Pdu::CfgInput {
                pdu_seq_id: q,
                receiver: 0,
                data_id: 3,
                pos: 0,
                target_vr: 1,
                source_data_type: DataType::Int32 as u8,
            },
            ErrorCode::InvalidSourceDataType,
        );
        // an input configured as an output
        refused(
            &mut r,
            &|q, _| Pdu::CfgOutput {
                pdu_seq_id: q,
                receiver: 0,
                data_id: 1,
                pos: 0,
                source_vr: 1,
            },
            ErrorCode::InvalidValueReference,
        );
        // an operating mode the slave does not offer (NRT only), and HRT even where offered
        for (modes, asked) in [
            (vec![OpMode::Nrt], OpMode::Srt),
            (vec![OpMode::Nrt, OpMode::Hrt], OpMode::Hrt),
        ] {
            let mut d = desc();
            d.op_modes = modes;
            let mut s = Slave::new(SlaveSettings::new(d, 9), Instant::now());
            let mut out = Outbox::default();
            let reg = Pdu::StcRegister {
                pdu_seq_id: 0,
                receiver: 0,
                state_id: 0,
                slave_uuid: *b"unit-test-slave!",
                op_mode: asked as u8,
                major_version: 1,
                minor_version: 0,
            };
            s.handle(&reg.encode(), MASTER, Instant::now(), &mut out);
            assert_eq!(
                Pdu::decode(&out.datagrams[0].1).unwrap(),
                nack(0, 0, 0, ErrorCode::InvalidOpMode),
                "{asked:?}"
            );
            assert_eq!(s.master(), None);
        }
    }

    #[test]
    fn input_data_is_taken_when_new_configured_and_well_formed_and_counted_otherwise() {
        let mut r = Session::new(OpMode::Nrt);
        let count = |r: &Session| {
            let c = r.s.counters();
            (c.foreign, c.malformed, c.stale_data, c.refused)
        };
        let x = |v: f64| v.to_le_bytes().to_vec();
        // a data id nobody configured
        r.data(0, 3, x(1.0));
        assert_eq!(count(&r), (0, 1, 0, 0));
        r.configure();
        r.data(0, 5, x(1.0));
        assert_eq!(count(&r), (0, 2, 0, 0), "data id 5 is not an input");
        r.data(10, 3, x(0.75));
        assert_eq!(r.s.value(1), Some(0.75));
        assert_eq!(count(&r), (0, 2, 0, 0));
        // the same sequence id again, and an older one: stale, the value stays
        r.data(10, 3, x(2.0));
        r.data(9, 3, x(3.0));
        assert_eq!(count(&r), (0, 2, 2, 0));
        assert_eq!(r.s.value(1), Some(0.75));
        // a payload of the wrong length: malformed, the value stays, and the id is not
        // taken as seen (the next well-formed PDU of that id is new)
        r.data(11, 3, vec![0; 4]);
        assert_eq!(count(&r), (0, 3, 2, 0));
        assert_eq!(r.s.value(1), Some(0.75));
        r.data(11, 3, x(-0.5));
        assert_eq!(r.s.value(1), Some(-0.5));
        // after STC_stop the slave takes no input
        r.ack(|q, st| Pdu::StcStop {
            pdu_seq_id: q,
            receiver: 0,
            state_id: st,
        });
        assert_eq!(r.s.state(), State::Stopped);
        r.data(12, 3, x(5.0));
        assert_eq!(count(&r), (0, 4, 2, 0));
        assert_eq!(r.s.value(1), Some(-0.5));
    }

    #[test]
    fn data_sequence_gaps_count_toward_max_consec_missed_pdus_and_duplicates_never_do() {
        let x = |v: f64| v.to_le_bytes().to_vec();
        let mut r = Session::new(OpMode::Nrt);
        let u =
            r.s.settings
                .description
                .variables
                .iter()
                .position(|v| v.name == "u");
        r.s.settings.description.variables[u.unwrap()].max_consec_missed_pdus = Some(2);
        r.configure();
        // the wrap 65535 -> 0 is no gap; duplicates and older ids are dropped, no fault
        for seq in [65534u16, 65535, 0, 0, 65535, 1, 1] {
            r.data(seq, 3, x(f64::from(seq)));
        }
        assert_eq!(r.s.value(1), Some(1.0));
        let c = r.s.counters();
        assert_eq!((c.stale_data, c.missed_data), (3, 0));
        assert_eq!(r.s.state(), State::Configured);
        // two missing (1 -> 4): within the limit of 2, taken
        r.data(4, 3, x(4.0));
        assert_eq!(r.s.value(1), Some(4.0));
        assert_eq!(r.s.counters().missed_data, 2);
        assert_eq!(r.s.state(), State::Configured);
        // three missing (4 -> 8): the error state, the PDU not taken, a fault event
        r.out.datagrams.clear();
        let p = Pdu::DatInputOutput {
            pdu_seq_id: 8,
            data_id: 3,
            payload: x(8.0),
        };
        let ev = r.s.handle(&p.encode(), MASTER, r.t, &mut r.out);
        let Some(Event::Fault { code, cause }) = ev else {
            panic!("{ev:?}");
        };
        assert_eq!(code, ErrorCode::ProtocolErrorGeneric);
        assert!(
            cause.contains("3 consecutive input PDUs of data id 3 missing (maxConsecMissedPdus 2)"),
            "{cause}"
        );
        assert_eq!(r.s.value(1), Some(4.0));
        assert_eq!(r.s.state(), State::ErrorResolved);
        assert_eq!(r.s.counters().missed_data, 5);
        // without a limit a gap is only counted
        let mut r = Session::new(OpMode::Nrt);
        r.configure();
        r.data(0, 3, x(1.0));
        r.data(1000, 3, x(2.0));
        assert_eq!(r.s.value(1), Some(2.0));
        assert_eq!(r.s.counters().missed_data, 999);
        assert_eq!(r.s.state(), State::Configured);
    }

    /// STC_register of another DCP major version is refused with INVALID_MAJOR_VERSION and
    /// leaves the slave unregistered; version 1 then registers.
    #[test]
    fn a_register_of_another_major_version_is_refused_by_its_code() {
        let t0 = Instant::now();
        let mut s = Slave::new(SlaveSettings::new(desc(), 9), t0);
        let mut out = Outbox::default();
        let reg = |major| Pdu::StcRegister {
            pdu_seq_id: 3,
            receiver: 0,
            state_id: 0,
            slave_uuid: *b"unit-test-slave!",
            op_mode: OpMode::Nrt as u8,
            major_version: major,
            minor_version: 0,
        };
        s.handle(&reg(2).encode(), MASTER, t0, &mut out);
        assert_eq!(
            Pdu::decode(&out.datagrams[0].1).unwrap(),
            nack(0, 3, 0, ErrorCode::InvalidMajorVersion)
        );
        assert_eq!((s.master(), s.state()), (None, State::Alive));
        out.datagrams.clear();
        s.handle(&reg(1).encode(), MASTER, t0, &mut out);
        assert_eq!(s.state(), State::Configuration);
    }

    /// STC_run at a negative time is refused with INVALID_START_TIME, the slave staying
    /// CONFIGURED; the same request at time 0 then runs.
    #[test]
    fn a_run_at_a_negative_time_is_refused_by_its_code() {
        let t0 = Instant::now();
        let (mut s, mut out) = registered(t0, OpMode::Nrt);
        let mut seq = 1u16;
        let mut ask = |s: &mut Slave, out: &mut Outbox, p: &dyn Fn(u16, u8) -> Pdu| {
            out.datagrams.clear();
            s.handle(&p(seq, s.state() as u8).encode(), MASTER, t0, out);
            let reply = Pdu::decode(&out.datagrams[0].1).unwrap();
            seq += 1;
            reply
        };
        let ack = |seq| Pdu::RspAck {
            resp_seq_id: seq,
            sender: 0,
        };
        assert_eq!(
            ask(&mut s, &mut out, &|q, _| Pdu::CfgTimeRes {
                pdu_seq_id: q,
                receiver: 0,
                numerator: 1,
                denominator: 1000,
            }),
            ack(1)
        );
        assert_eq!(
            ask(&mut s, &mut out, &|q, st| Pdu::StcPrepare {
                pdu_seq_id: q,
                receiver: 0,
                state_id: st,
            }),
            ack(2)
        );
        assert_eq!(
            ask(&mut s, &mut out, &|q, st| Pdu::StcConfigure {
                pdu_seq_id: q,
                receiver: 0,
                state_id: st,
            }),
            ack(3)
        );
        assert_eq!(s.state(), State::Configured);
        let run = |time: i64| {
            move |q, st| Pdu::StcRun {
                pdu_seq_id: q,
                receiver: 0,
                state_id: st,
                time,
            }
        };
        assert_eq!(
            ask(&mut s, &mut out, &run(-1)),
            nack(0, 4, 5, ErrorCode::InvalidStartTime)
        );
        assert_eq!(s.state(), State::Configured);
        assert_eq!(ask(&mut s, &mut out, &run(0)), ack(5));
    }

    #[test]
    fn the_slave_answers_as_the_id_its_master_gave_it_and_ignores_other_receivers() {
        let t = Instant::now();
        let mut s = Slave::new(SlaveSettings::new(desc(), 9), t);
        let mut out = Outbox::default();
        let reg = Pdu::StcRegister {
            pdu_seq_id: 7,
            receiver: 4,
            state_id: State::Alive as u8,
            slave_uuid: desc().uuid,
            op_mode: OpMode::Nrt as u8,
            major_version: 1,
            minor_version: 0,
        };
        s.handle(&reg.encode(), MASTER, t, &mut out);
        assert_eq!(s.id(), 4);
        let sent: Vec<Pdu> = out
            .datagrams
            .iter()
            .map(|d| Pdu::decode(&d.1).unwrap())
            .collect();
        assert_eq!(
            sent,
            [
                Pdu::RspAck {
                    resp_seq_id: 7,
                    sender: 4
                },
                Pdu::NtfStateChanged {
                    sender: 4,
                    state_id: State::Configuration as u8
                }
            ]
        );
        // to receiver 3: dropped, counted, no answer, the sequence id not used up
        out.datagrams.clear();
        let inf = |receiver| Pdu::InfState {
            pdu_seq_id: 8,
            receiver,
        };
        s.handle(&inf(3).encode(), MASTER, t, &mut out);
        assert!(out.datagrams.is_empty());
        assert_eq!(s.counters().misaddressed, 1);
        s.handle(&inf(4).encode(), MASTER, t, &mut out);
        assert_eq!(
            Pdu::decode(&out.datagrams[0].1).unwrap(),
            Pdu::RspStateAck {
                resp_seq_id: 8,
                sender: 4,
                state_id: State::Configuration as u8
            }
        );
        // a refusal carries the id too
        out.datagrams.clear();
        let bad = Pdu::CfgTimeRes {
            pdu_seq_id: 9,
            receiver: 4,
            numerator: 1,
            denominator: 7,
        };
        s.handle(&bad.encode(), MASTER, t, &mut out);
        assert_eq!(
            Pdu::decode(&out.datagrams[0].1).unwrap(),
            nack(4, 9, 10, ErrorCode::InvalidTimeResolution)
        );
        // deregistered, the slave has no id: an answer carries the request's receiver
        out.datagrams.clear();
        let dereg = Pdu::StcDeregister {
            pdu_seq_id: 10,
            receiver: 4,
            state_id: State::Configuration as u8,
        };
        s.handle(&dereg.encode(), MASTER, t, &mut out);
        assert_eq!((s.state(), s.id()), (State::Alive, 0));
        out.datagrams.clear();
        s.handle(&inf(9).encode(), MASTER, t, &mut out);
        assert_eq!(
            Pdu::decode(&out.datagrams[0].1).unwrap(),
            Pdu::RspStateAck {
                resp_seq_id: 8,
                sender: 9,
                state_id: State::Alive as u8
            }
        );
    }

    #[test]
    fn only_inf_state_holds_the_heartbeat_and_a_fault_keeps_the_master_registered() {
        let (mut s, mut out) = registered(Instant::now(), OpMode::Nrt);
        let t0 = s.last_beat;
        // desc(): heartbeat 1/10 s. Requests other than INF_state keep coming: the monitor
        // trips all the same at 100 ms
        let mut seq = 1u16;
        for k in 1..=9u64 {
            let t = t0 + Duration::from_millis(10 * k);
            let bad = Pdu::CfgSteps {
                pdu_seq_id: seq,
                receiver: 0,
                steps: 2,
                data_id: 1,
            };
            s.handle(&bad.encode(), MASTER, t, &mut out);
            seq += 1;
            assert_eq!(s.poll(t, &mut out), None);
        }
        let ev = s.poll(t0 + Duration::from_millis(101), &mut out);
        assert!(
            matches!(
                ev,
                Some(Event::Fault {
                    code: ErrorCode::ProtocolErrorHeartbeatMissed,
                    ..
                })
            ),
            "{ev:?}"
        );
        assert_eq!(s.last_silence(), Some(Duration::from_millis(101)));
        assert_eq!(s.state(), State::ErrorResolved);
        // registered still: INF_error says why, long after the heartbeat limit
        let later = t0 + Duration::from_secs(30);
        assert_eq!(s.poll(later, &mut out), None);
        out.datagrams.clear();
        let q = Pdu::InfError {
            pdu_seq_id: seq,
            receiver: 0,
        };
        s.handle(&q.encode(), MASTER, later, &mut out);
        assert_eq!(
            Pdu::decode(&out.datagrams[0].1).unwrap(),
            Pdu::RspErrorAck {
                resp_seq_id: seq,
                sender: 0,
                error_code: ErrorCode::ProtocolErrorHeartbeatMissed as u16
            }
        );
        // silent for forget_after from then on: forgotten
        assert_eq!(s.poll(later + FORGET_AFTER, &mut out), None);
        assert_eq!(
            s.poll(later + FORGET_AFTER + Duration::from_millis(1), &mut out),
            Some(Event::Reset)
        );
        assert_eq!((s.state(), s.master()), (State::Alive, None));
        // with INF_state every 60 ms the monitor holds
        let (mut s, mut out) = registered(Instant::now(), OpMode::Nrt);
        let t0 = s.last_beat;
        for k in 1..=20u16 {
            let t = t0 + Duration::from_millis(60 * u64::from(k));
            let beat = Pdu::InfState {
                pdu_seq_id: k,
                receiver: 0,
            };
            assert_eq!(s.poll(t, &mut out), None);
            s.handle(&beat.encode(), MASTER, t, &mut out);
        }
        assert_eq!(s.state(), State::Configuration);
    }

    #[test]
    fn a_request_one_id_early_waits_for_its_predecessor_and_a_real_gap_is_refused() {
        let (mut s, mut out) = registered(Instant::now(), OpMode::Nrt);
        let t = s.last_beat;
        let inf = |q: u16| Pdu::InfState {
            pdu_seq_id: q,
            receiver: 0,
        };
        let answers = |out: &mut Outbox| -> Vec<Pdu> {
            out.datagrams
                .drain(..)
                .map(|d| Pdu::decode(&d.1).unwrap())
                .collect()
        };
        out.datagrams.clear();
        // 2 before 1 (two threads of one master): 2 is held, then both served in order
        s.handle(&inf(2).encode(), MASTER, t, &mut out);
        assert!(out.datagrams.is_empty());
        s.handle(&inf(1).encode(), MASTER, t, &mut out);
        let ack = |q| Pdu::RspStateAck {
            resp_seq_id: q,
            sender: 0,
            state_id: State::Configuration as u8,
        };
        assert_eq!(answers(&mut out), [ack(1), ack(2)]);
        assert_eq!((s.counters().held, s.counters().refused), (1, 0));
        // 4 without 3: held for REORDER_HOLD, then refused with the id expected
        s.handle(&inf(4).encode(), MASTER, t, &mut out);
        assert_eq!(s.next_deadline(t), t + REORDER_HOLD);
        assert_eq!(
            s.poll(t + REORDER_HOLD - Duration::from_micros(1), &mut out),
            None
        );
        assert!(out.datagrams.is_empty());
        s.poll(t + REORDER_HOLD, &mut out);
        assert_eq!(
            answers(&mut out),
            [nack(0, 4, 3, ErrorCode::InvalidSequenceId)]
        );
        assert_eq!(s.counters().refused, 1);
        // two ahead is refused at once
        s.handle(&inf(5).encode(), MASTER, t, &mut out);
        assert_eq!(
            answers(&mut out),
            [nack(0, 5, 3, ErrorCode::InvalidSequenceId)]
        );
    }

    #[test]
    fn after_stc_reset_either_masters_count_is_taken() {
        // DCPLib's slave expects STC_register's id + 1 after STC_reset, DCPLib's master sends
        // the reset's id + 1: the slave takes either, once
        for after_register in [true, false] {
            let mut r = Session::new(OpMode::Nrt);
            r.configure();
            r.ack(|q, st| Pdu::StcStop {
                pdu_seq_id: q,
                receiver: 0,
                state_id: st,
            });
            assert_eq!(r.s.state(), State::Stopped);
            let reset_seq = r.seq;
            r.ack(|q, st| Pdu::StcReset {
                pdu_seq_id: q,
                receiver: 0,
                state_id: st,
            });
            assert_eq!(r.s.state(), State::Configuration);
            r.seq = if after_register { 1 } else { reset_seq + 1 };
            r.ack(|q, st| Pdu::StcDeregister {
                pdu_seq_id: q,
                receiver: 0,
                state_id: st,
            });
            assert_eq!(r.s.state(), State::Alive, "after_register {after_register}");
        }
    }

    #[test]
    fn each_output_leaves_in_the_scope_it_was_configured_for() {
        let mut r = Session::new(OpMode::Nrt);
        r.configure();
        // initialisation: STC_initialize, the application's initial outputs, STC_send_outputs
        r.ack(|q, st| Pdu::StcInitialize {
            pdu_seq_id: q,
            receiver: 0,
            state_id: st,
        });
        r.s.initialized(&mut r.out);
        assert_eq!(r.s.state(), State::Initialized);
        r.send_outputs();
        assert_eq!(r.sent_data_ids(), vec![1], "the Initialization-only output");
        assert_eq!(r.s.state(), State::Configured);
        // run: STC_run twice, a step with fresh input, then STC_send_outputs
        r.run();
        assert_eq!(r.s.state(), State::Running);
        r.data(0, 3, 1.0f64.to_le_bytes().to_vec());
        r.ack(|q, st| Pdu::StcDoStep {
            pdu_seq_id: q,
            receiver: 0,
            state_id: st,
            steps: 1,
        });
        r.s.step_done(&mut r.out);
        assert_eq!(r.s.state(), State::Computed);
        r.send_outputs();
        assert_eq!(r.sent_data_ids(), vec![2], "the Run-only output");
        assert_eq!(r.s.state(), State::Running);
    }

    #[test]
    fn a_poll_after_a_long_stall_serves_at_most_a_million_ticks_at_once() {
        let mut r = Session::new(OpMode::Srt);
        // (no heartbeat monitor: this master sends data only)
        r.s.settings.heartbeat_timeout = None;
        r.configure();
        r.run();
        // the application stalled for 2000 s (2 million ticks of 1 ms) while the master kept
        // sending: the catch-up loop is bounded, the rest of the ticks wait for the next poll
        let late = r.t + Duration::from_secs(2000);
        let data = Pdu::DatInputOutput {
            pdu_seq_id: 0,
            data_id: 3,
            payload: 1.0f64.to_le_bytes().to_vec(),
        };
        r.s.handle(&data.encode(), MASTER, late, &mut r.out);
        assert_eq!(
            r.s.poll(late, &mut r.out),
            Some(Event::Step { steps: 1_000_000 })
        );
        assert_eq!(r.s.counters().missed_ticks, 999_999);
        assert_eq!(
            r.s.next_deadline(late),
            r.t + Duration::from_millis(1_000_001),
            "the next tick is the first not served"
        );
    }

    #[test]
    fn once_stopped_an_srt_slave_is_due_only_at_its_watchdog() {
        let mut r = Session::new(OpMode::Srt);
        r.configure();
        r.run();
        assert_eq!(r.s.state(), State::Running);
        assert_eq!(
            r.s.next_deadline(r.t),
            r.t + Duration::from_millis(1),
            "a tick"
        );
        r.ack(|q, st| Pdu::StcStop {
            pdu_seq_id: q,
            receiver: 0,
            state_id: st,
        });
        assert_eq!(r.s.state(), State::Stopped);
        // the tick is no deadline any more (it would be in the past, and a poll loop waiting
        // for it would spin)
        assert_eq!(r.s.next_deadline(r.t), r.t + Duration::from_millis(100));
    }

    /// `desc_io()` with a tunable parameter k (vr 20, start 1, at most 2 DAT_parameter PDUs
    /// missing in a row), a fixed one f (vr 21), and DAT_parameter offered on ports 9 and 30.
    fn desc_tunable() -> SlaveDescription {
        let mut d = desc_io();
        let param = |name: &str, vr, tunable: bool| Variable {
            name: name.into(),
            vr,
            causality: Causality::Parameter,
            data_type: DataType::Float64,
            start: Some(1.0),
            min: None,
            max: None,
            max_consec_missed_pdus: tunable.then_some(2),
            tunable,
            description: String::new(),
        };
        d.variables.push(param("k", 20, true));
        d.variables.push(param("f", 21, false));
        if let Some(u) = d.udp.as_mut() {
            u.param_ports = vec![(9, 9), (30, 30)];
        }
        d
    }

    #[test]
    fn tunable_parameters_are_checked_when_configured_and_taken_from_dat_parameter() {
        use crate::pdu::Ipv4Endpoint;
        let t = Instant::now();
        let (s, out) = registered_with(desc_tunable(), t, OpMode::Nrt);
        let mut m = Session { s, out, seq: 1, t };
        let code = |p: Pdu| match p {
            Pdu::RspNack { error_code, .. } => ErrorCode::from_repr(error_code),
            other => panic!("not a refusal: {other:?}"),
        };
        let tunable = |vr: u64, pos: u16, t: DataType| {
            move |q, _| Pdu::CfgTunableParameter {
                pdu_seq_id: q,
                receiver: 0,
                param_id: 4,
                pos,
                parameter_vr: vr,
                source_data_type: t as u8,
            }
        };
        let f64t = DataType::Float64;
        // only a parameter the description declares tunable, as its own type
        assert_eq!(
            code(m.req(tunable(21, 0, f64t))),
            Some(ErrorCode::InvalidValueReference)
        );
        assert_eq!(
            code(m.req(tunable(1, 0, f64t))),
            Some(ErrorCode::InvalidValueReference)
        );
        assert_eq!(
            code(m.req(tunable(99, 0, f64t))),
            Some(ErrorCode::InvalidValueReference)
        );
        assert_eq!(
            code(m.req(tunable(20, 0, DataType::Float32))),
            Some(ErrorCode::InvalidSourceDataType)
        );
        // at position 1 of param id 4: a gap before it, and no network information yet
        m.ack(tunable(20, 1, f64t));
        m.ack(|q, _| Pdu::CfgTimeRes {
            pdu_seq_id: q,
            receiver: 0,
            numerator: 1,
            denominator: 1000,
        });
        let prepare = |q, st| Pdu::StcPrepare {
            pdu_seq_id: q,
            receiver: 0,
            state_id: st,
        };
        assert_eq!(
            code(m.req(prepare)),
            Some(ErrorCode::IncompleteConfigGapTunablePos)
        );
        // each parameter at one place: k cannot also be at position 0
        assert_eq!(
            code(m.req(tunable(20, 0, f64t))),
            Some(ErrorCode::InvalidValueReference)
        );
        m.ack(|q, _| Pdu::CfgClear {
            pdu_seq_id: q,
            receiver: 0,
        });
        m.ack(|q, _| Pdu::CfgTimeRes {
            pdu_seq_id: q,
            receiver: 0,
            numerator: 1,
            denominator: 1000,
        });
        m.ack(tunable(20, 0, f64t));
        assert_eq!(
            code(m.req(prepare)),
            Some(ErrorCode::IncompleteConfigNwInfoTunable)
        );
        let net = |port: u16, protocol: u8| {
            move |q, _| Pdu::CfgParamNetworkInformation {
                pdu_seq_id: q,
                receiver: 0,
                param_id: 4,
                endpoint: Ipv4Endpoint::new(
                    protocol,
                    SocketAddrV4::new(std::net::Ipv4Addr::LOCALHOST, port),
                ),
            }
        };
        // a port the description does not offer for DAT_parameter, another transport
        assert_eq!(
            code(m.req(net(31, 0))),
            Some(ErrorCode::InvalidNetworkInformation)
        );
        assert_eq!(
            code(m.req(net(9, 1))),
            Some(ErrorCode::InvalidTransportProtocol)
        );
        // an offered port the I/O layer cannot open is refused as well (`handle` opens none)
        assert_eq!(
            code(m.req(net(30, 0))),
            Some(ErrorCode::InvalidNetworkInformation)
        );
        m.ack(net(9, 0));
        assert_eq!(
            m.s.value(20),
            Some(1.0),
            "the start value until a DAT_parameter"
        );
        m.configure();
        let param = |m: &mut Session, seq: u16, id: u16, x: f64| {
            let p = Pdu::DatParameter {
                pdu_seq_id: seq,
                param_id: id,
                payload: x.to_le_bytes().to_vec(),
            };
            m.s.handle(&p.encode(), MASTER, m.t, &mut m.out);
        };
        let before = m.s.counters();
        param(&mut m, 0, 4, 2.5);
        assert_eq!(m.s.value(20), Some(2.5), "taken at once in CONFIGURED");
        // a duplicate and an older PDU are dropped and counted, never applied
        param(&mut m, 0, 4, 7.0);
        param(&mut m, 65_535, 4, 7.0);
        assert_eq!(m.s.value(20), Some(2.5));
        // another param id, a payload of the wrong length: dropped as malformed
        param(&mut m, 1, 5, 7.0);
        let short = Pdu::DatParameter {
            pdu_seq_id: 1,
            param_id: 4,
            payload: vec![0; 4],
        };
        m.s.handle(&short.encode(), MASTER, m.t, &mut m.out);
        // from a stranger: dropped as foreign
        let stranger = SocketAddrV4::new(std::net::Ipv4Addr::LOCALHOST, 5001);
        let p = Pdu::DatParameter {
            pdu_seq_id: 1,
            param_id: 4,
            payload: 9.0f64.to_le_bytes().to_vec(),
        };
        m.s.handle(&p.encode(), stranger, m.t, &mut m.out);
        assert_eq!(m.s.value(20), Some(2.5));
        let c = m.s.counters();
        assert_eq!(
            (
                c.stale_data - before.stale_data,
                c.malformed - before.malformed,
                c.foreign - before.foreign
            ),
            (2, 2, 1)
        );
        // two PDUs missing (ids 1 and 2) is within maxConsecMissedPdus: taken, gap counted
        param(&mut m, 3, 4, 3.5);
        assert_eq!(m.s.value(20), Some(3.5));
        assert_eq!(m.s.counters().missed_data - before.missed_data, 2);
        assert_eq!(m.s.state(), State::Configured);
        // three missing in a row: the slave's error state, and the value is not taken
        m.out.datagrams.clear();
        param(&mut m, 7, 4, 4.5);
        assert_eq!(m.s.state(), State::ErrorResolved);
        assert_eq!(m.s.value(20), Some(3.5));
    }

    #[test]
    fn a_tunable_parameter_on_an_offered_port_is_received_there() {
        use crate::pdu::Ipv4Endpoint;
        let t = Instant::now();
        let (s, out) = registered_with(desc_tunable(), t, OpMode::Nrt);
        let mut m = Session { s, out, seq: 1, t };
        let mut opened = Vec::new();
        let p = Pdu::CfgTunableParameter {
            pdu_seq_id: 1,
            receiver: 0,
            param_id: 0,
            pos: 0,
            parameter_vr: 20,
            source_data_type: DataType::Float64 as u8,
        };
        m.s.handle_binding(&p.encode(), MASTER, t, &mut m.out, &mut |port| {
            opened.push(port);
            true
        });
        let p = Pdu::CfgParamNetworkInformation {
            pdu_seq_id: 2,
            receiver: 0,
            param_id: 0,
            endpoint: Ipv4Endpoint::new(0, SocketAddrV4::new(std::net::Ipv4Addr::LOCALHOST, 30)),
        };
        m.out.datagrams.clear();
        m.s.handle_binding(&p.encode(), MASTER, t, &mut m.out, &mut |port| {
            opened.push(port);
            true
        });
        assert_eq!(
            Pdu::decode(&m.out.datagrams[0].1).unwrap(),
            Pdu::RspAck {
                resp_seq_id: 2,
                sender: 0
            }
        );
        assert_eq!(opened, [30]);
        assert_eq!(m.s.data_ports(), [30]);
    }
}
