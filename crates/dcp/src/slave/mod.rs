//! A DCP slave without input or output of its own ("sans I/O"): `Slave::handle` takes one
//! received datagram and its sender, `Slave::poll` the passing of time; both append the
//! datagrams to send to an `Outbox` and may return an `Event` for the application (the rig
//! program or the emulator), which answers through `set_output`, `initialized`, `step_done`
//! and `fail`. `crate::udp::SlaveSocket` runs it on a UDP socket. By concern: `control` (the
//! control sequence), `data` (the data sequence), `config` (each request's checks and effects),
//! `timers` (the clock: deadlines, watchdogs, the SRT tick).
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

mod config;
mod control;
mod data;
mod timers;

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
mod tests;
