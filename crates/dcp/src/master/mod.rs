//! The DCP master toward one slave, over UDP/IPv4, blocking with bounded waits. Every request
//! is sent, and resent as the same bytes after `reply_timeout`, at most `retries` times, then
//! the call fails with `LinkError::Timeout` naming the request. Recovery rules (docs/dcp.md):
//! - an RSP_nack INVALID_SEQUENCE_ID whose expected id is ours + 1 means our earlier copy was
//!   executed and its RSP_ack lost: the request counts as done;
//! - a refusal for INVALID_STATE_ID (our view of the slave's state was stale because an
//!   NTF_state_changed was lost) asks the state (INF_state) and sends the request again;
//! - a state the master waits for is taken from NTF_state_changed, or asked for with
//!   INF_state when no notification came within `reply_timeout`;
//! - STC_deregister refused with 0x1003 and the slave then ALIVE means an earlier copy was
//!   executed and its answer lost: the slave forgot this master, so it is deregistered;
//! - NRT: STC_do_step refused with PROTOCOL_ERROR_GENERIC (this project's slaves: an input
//!   PDU was lost or overtaken by the step) sends the same input PDU again (same data sequence
//!   id) and then the step; outputs that did not arrive are asked again by resending the same
//!   STC_send_outputs.
//!
//! Datagrams from anyone but the slave's address are dropped and counted. The master keeps
//! its view of the slave's state and consults the slave's state table (`slave_state`) before
//! every STC request: one the slave would refuse is not sent (`LinkError::NotAllowed`).

use crate::auth::{AuthCounters, Authenticator, Direction};
use crate::dcpx::{Causality, SlaveDescription, UdpEndpoints};
use crate::ids::{DataType, ErrorCode, OpMode, Scope, State, TransportProtocol};
use crate::payload;
use crate::pdu::{Ipv4Endpoint, Pdu};
use crate::slave_state;
use crate::udp::{pdu_buffer, recv_within};
use std::net::{SocketAddrV4, UdpSocket};
use std::time::{Duration, Instant};

mod configure;
mod error;
mod request;

pub use error::LinkError;
use error::io;

/// The data id of the master's inputs to the slave.
pub const INPUT_DATA_ID: u16 = 0;
/// The data id of the slave's outputs to the master.
pub const OUTPUT_DATA_ID: u16 = 1;
/// The param id of the master's tunable parameters (DAT_parameter).
pub const PARAM_ID: u16 = 0;
/// How many steps carry a change of the tunable parameters: the DAT_parameter goes out
/// before the inputs of the first step after the change and again, the same bytes (same
/// sequence id, a duplicate the slave drops), before the inputs of the next ones. DCP 1.0
/// acknowledges no DAT PDU; with a fraction p of datagrams lost, a change reaches the slave
/// one step late with probability about p, and not at all with about p^3 (docs/dcp.md).
pub const PARAMETER_COPIES: u32 = 3;

/// How the master reaches and drives one slave.
#[derive(Clone, Debug)]
pub struct MasterSettings {
    /// The slave's control endpoint.
    pub slave: SocketAddrV4,
    /// The slave's data port (DAT_input_output); often its control port.
    pub slave_data_port: u16,
    /// The slave's port for tunable parameters (DAT_parameter); often its control port.
    pub slave_param_port: u16,
    /// The master's own address (port 0: any).
    pub bind: SocketAddrV4,
    /// The operating mode asked for in STC_register.
    pub op_mode: OpMode,
    /// Seconds per tick, as numerator / denominator.
    pub time_res: (u32, u32),
    /// Ticks per communication step.
    pub steps: u32,
    /// How long to wait for each reply before resending.
    pub reply_timeout: Duration,
    /// How many times a request is resent before the call fails.
    pub retries: u32,
    /// The authenticated mode's pre-shared key (crate::auth), or None for plain DCP 1.0.
    pub key: Option<Vec<u8>>,
    /// The DCP id given to the slave in STC_register and sent as `receiver` in every
    /// request; only responses and notifications with this `sender` are taken.
    pub slave_id: u8,
    /// The heartbeat: an INF_state at least this often from STC_register to STC_deregister,
    /// sent before any other request once it is due (a slave that monitors the heartbeat
    /// counts only INF_state, DCP 1.0 section 3.4.9.2). None: half the description's
    /// MaximumPeriodicInterval, and no heartbeat if it has none.
    pub heartbeat_period: Option<Duration>,
}

impl MasterSettings {
    /// Settings for the slave at `slave` (control and data on one port), NRT, with the
    /// project's defaults: 1/1000 s ticks, 2 per step (the 2 ms step), 50 ms per reply, 10
    /// resends, plain DCP; bound to 127.0.0.1 for a loopback slave, else to every address.
    pub fn new(slave: SocketAddrV4) -> Self {
        let bind_ip = if slave.ip().is_loopback() {
            std::net::Ipv4Addr::LOCALHOST
        } else {
            std::net::Ipv4Addr::UNSPECIFIED
        };
        MasterSettings {
            slave,
            slave_data_port: slave.port(),
            slave_param_port: slave.port(),
            bind: SocketAddrV4::new(bind_ip, 0),
            op_mode: OpMode::Nrt,
            time_res: (1, 1000),
            steps: 2,
            reply_timeout: Duration::from_millis(50),
            retries: 10,
            key: None,
            slave_id: 1,
            heartbeat_period: None,
        }
    }
}

/// Where a master sends its inputs (DAT_input_output).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InputPort {
    /// The slave's control port: one socket, so the slave reads the inputs before the
    /// STC_do_step sent after them.
    Control,
    /// The description offers only ports other than the control port for inputs: DCP 1.0
    /// gives no order between datagrams to two sockets, and a slave may run a step on the
    /// previous step's inputs (DCPLib does, silently).
    Separate(u16),
}

/// The input port for a slave whose control PDUs go to port `control`: the control port
/// whenever the description allows it (no DAT_input_output ports listed, or the control port
/// among them: the description's own Control port, which follows the port actually used, or
/// `control` itself), else the first port it offers.
pub fn input_port(desc: &SlaveDescription, control: u16) -> InputPort {
    data_port(desc, control, |u| &u.data_ports)
}

/// The port for tunable parameters (DAT_parameter), by the rule of `input_port` applied to
/// the description's DAT_parameter ports.
pub fn param_port(desc: &SlaveDescription, control: u16) -> InputPort {
    data_port(desc, control, |u| &u.param_ports)
}

/// The rule of `input_port` over the port ranges `offered` picks from the description.
fn data_port(
    desc: &SlaveDescription,
    control: u16,
    offered: impl Fn(&UdpEndpoints) -> &Vec<(u16, u16)>,
) -> InputPort {
    let Some(u) = desc.udp.as_ref() else {
        return InputPort::Control;
    };
    let ports = offered(u);
    let offers = |port: u16| ports.iter().any(|&(a, b)| (a..=b).contains(&port));
    let described = u.control_port.unwrap_or(control);
    match ports.first() {
        None => InputPort::Control,
        Some(_) if offers(described) || offers(control) => InputPort::Control,
        Some(&(first, _)) => InputPort::Separate(first),
    }
}

/// Which slave variables the master exchanges: value references with their types, in the
/// order of the values passed to and returned from `step`.
#[derive(Clone, Debug, Default)]
pub struct Binding {
    /// Inputs sent with each step: (value reference, data type).
    pub inputs: Vec<(u64, DataType)>,
    /// Outputs received with each step: (value reference, data type).
    pub outputs: Vec<(u64, DataType)>,
    /// Parameters sent in configuration: (value reference, data type, value).
    pub parameters: Vec<(u64, DataType, f64)>,
    /// Tunable parameters the master may change during the run (`Master::set_tunables`), in
    /// the order of the values passed there: (value reference, data type). Each must be a
    /// tunable parameter of the slave; its value at configuration is the one `parameters`
    /// gives it, else the description's start value.
    pub tunables: Vec<(u64, DataType)>,
}

/// What the master saw, for reports.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct MasterCounters {
    /// Datagrams from other senders (dropped).
    pub foreign: u64,
    /// Undecodable datagrams from the slave.
    pub malformed: u64,
    /// Requests sent again after a timeout.
    pub resends: u64,
    /// Input PDUs sent again because the slave did not have them.
    pub input_resends: u64,
    /// Output PDUs that arrived older than the newest one (dropped).
    pub stale_outputs: u64,
    /// State queries (INF_state) because a notification did not come.
    pub state_polls: u64,
    /// Heartbeats (INF_state sent because the heartbeat period had passed).
    pub heartbeats: u64,
    /// Responses and notifications from the slave's address with another sender id
    /// (ignored).
    pub misaddressed: u64,
    /// DAT_parameter datagrams sent (every copy, `PARAMETER_COPIES`).
    pub parameter_pdus: u64,
}

/// The master toward one slave over UDP: registers, configures, steps or exchanges, keeps the
/// heartbeat, stops; every wait bounded.
pub struct Master {
    sock: UdpSocket,
    s: MasterSettings,
    seq: u16,
    register_seq: u16,
    state: State,
    input_types: Vec<DataType>,
    output_types: Vec<DataType>,
    in_seq: u16,
    out_last: Option<u16>,
    outputs: Vec<f64>,
    fresh_outputs: bool,
    buf: Vec<u8>,
    counters: MasterCounters,
    last_error_code: ErrorCode,
    auth: Option<Authenticator>,
    /// The heartbeat period in force (None: none).
    heartbeat: Option<Duration>,
    /// When the last INF_state was sent.
    last_beat: Instant,
    /// States the slave reported (notifications and INF_state answers), counted.
    state_reports: u64,
    tunable_types: Vec<DataType>,
    /// The tunable parameters' values as last set (bit patterns compared for a change).
    tunable_values: Vec<f64>,
    param_seq: u16,
    /// The newest DAT_parameter and how many more steps send it.
    param_pdu: Option<Vec<u8>>,
    param_copies_left: u32,
}

enum Reply {
    Ack,
    StateAck(u8),
    ErrorAck(u16),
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
        let local = match sock.local_addr().map_err(io)? {
            std::net::SocketAddr::V4(a) => a,
            std::net::SocketAddr::V6(a) => {
                return Err(LinkError::Config(format!("bound to an IPv6 address {a}")));
            }
        };
        // the address the slave sends our data to: the bound one, or loopback for 0.0.0.0
        let reply_to = if local.ip().is_unspecified() {
            SocketAddrV4::new(*s.slave.ip(), local.port())
        } else {
            local
        };
        if !desc.op_modes.contains(&s.op_mode) {
            return Err(LinkError::Config(format!(
                "the slave {} does not offer operating mode {:?} (it offers {:?})",
                desc.name, s.op_mode, desc.op_modes
            )));
        }
        if !desc.resolutions.contains(&s.time_res) {
            return Err(LinkError::Config(format!(
                "the slave {} does not offer the time resolution {}/{} s (it offers {:?})",
                desc.name, s.time_res.0, s.time_res.1, desc.resolutions
            )));
        }
        for (what, list, want) in [
            ("input", &binding.inputs, Causality::Input),
            ("output", &binding.outputs, Causality::Output),
        ] {
            for &(vr, t) in list.iter() {
                let ok = desc
                    .by_vr(vr)
                    .is_some_and(|v| v.causality == want && v.data_type == t);
                if !ok || !payload::supported(t) {
                    return Err(LinkError::Config(format!(
                        "the slave {} has no {what} with value reference {vr} of type {t:?}",
                        desc.name
                    )));
                }
            }
        }
        for &(vr, t) in &binding.tunables {
            let ok = desc.by_vr(vr).is_some_and(|v| {
                v.causality == Causality::Parameter && v.tunable && v.data_type == t
            });
            if !ok || !payload::supported(t) {
                return Err(LinkError::Config(format!(
                    "the slave {} has no tunable parameter with value reference {vr} of type {t:?}",
                    desc.name
                )));
            }
        }
        let tunable_values = binding
            .tunables
            .iter()
            .map(|&(vr, _)| {
                let set = binding.parameters.iter().find(|p| p.0 == vr).map(|p| p.2);
                set.or_else(|| desc.by_vr(vr).and_then(|v| v.start))
                    .unwrap_or(0.0)
            })
            .collect();
        let auth = match &s.key {
            None => None,
            Some(k) => {
                Some(Authenticator::new(k, Direction::MasterToSlave).map_err(LinkError::Config)?)
            }
        };
        let mut m = Master {
            auth,
            sock,
            input_types: binding.inputs.iter().map(|x| x.1).collect(),
            output_types: binding.outputs.iter().map(|x| x.1).collect(),
            s,
            seq: 0,
            register_seq: 0,
            state: State::Alive,
            in_seq: 0,
            out_last: None,
            outputs: vec![0.0; binding.outputs.len()],
            fresh_outputs: false,
            buf: pdu_buffer(),
            counters: MasterCounters::default(),
            last_error_code: ErrorCode::None,
            heartbeat: None,
            last_beat: Instant::now(),
            state_reports: 0,
            tunable_types: binding.tunables.iter().map(|x| x.1).collect(),
            tunable_values,
            param_seq: 0,
            param_pdu: None,
            param_copies_left: 0,
        };
        match m.register_and_configure(desc, binding, reply_to) {
            Ok(()) => Ok(m),
            Err(e) => {
                m.abandon(&e);
                Err(e)
            }
        }
    }

    /// What the master dropped or repeated so far.
    pub fn counters(&self) -> MasterCounters {
        self.counters
    }

    /// The address the master receives on (the slave's answers, notifications and outputs).
    pub fn local_addr(&self) -> Result<SocketAddrV4, LinkError> {
        match self.sock.local_addr().map_err(io)? {
            std::net::SocketAddr::V4(a) => Ok(a),
            std::net::SocketAddr::V6(a) => {
                Err(LinkError::Config(format!("bound to an IPv6 address {a}")))
            }
        }
    }

    /// The slave's state as last seen.
    pub fn slave_state(&self) -> State {
        self.state
    }

    /// The error code the slave reported last (INF_error), if asked.
    pub fn last_error_code(&self) -> ErrorCode {
        self.last_error_code
    }

    /// Initial outputs: STC_initialize, then STC_send_outputs from INITIALIZED. `inputs` are
    /// sent first (scope initialization).
    pub fn initialize(&mut self, inputs: &[f64]) -> Result<Vec<f64>, LinkError> {
        let rx = self.s.slave_id;
        self.send_parameters()?;
        self.send_inputs(inputs)?;
        self.stc("STC_initialize", |seq, st| Pdu::StcInitialize {
            pdu_seq_id: seq,
            receiver: rx,
            state_id: st,
        })?;
        self.wait_state(State::Initialized)?;
        self.fetch_outputs(State::Configured)?;
        Ok(self.outputs.clone())
    }

    /// STC_run (twice, as DCPLib: CONFIGURED -> SYNCHRONIZING -> SYNCHRONIZED -> RUNNING).
    /// `start` is the start time sent (0: now).
    pub fn run(&mut self, start: i64) -> Result<(), LinkError> {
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
            })?;
            self.wait_state(target)?;
        }
        Ok(())
    }

    /// NRT: one lock-step communication step of `steps` ticks with these inputs; returns the
    /// outputs at its end.
    pub fn step(&mut self, inputs: &[f64], steps: u32) -> Result<Vec<f64>, LinkError> {
        let rx = self.s.slave_id;
        // A refused step gets the same input PDU again, with the same data sequence id: if
        // the first copy was only late, whichever copy comes second is stale to the slave, so
        // it cannot pass for the next step's inputs (a new id would: the next STC_do_step,
        // arriving before its own inputs, would run on this step's).
        self.heartbeat_if_due()?;
        self.send_parameters()?;
        let input = self.input_pdu(inputs)?;
        let mut attempts = 0;
        loop {
            self.send_input_pdu(input.as_deref())?;
            let r = self.stc("STC_do_step", |seq, st| Pdu::StcDoStep {
                pdu_seq_id: seq,
                receiver: rx,
                state_id: st,
                steps,
            });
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
        self.wait_state(State::Computed)?;
        self.fetch_outputs(State::Running)?;
        Ok(self.outputs.clone())
    }

    /// SRT: sends the inputs now and returns the newest outputs that arrived until `until`
    /// (None if none arrived since the last call).
    pub fn exchange(
        &mut self,
        inputs: &[f64],
        until: Instant,
    ) -> Result<Option<Vec<f64>>, LinkError> {
        self.heartbeat_if_due()?;
        self.send_parameters()?;
        self.send_inputs(inputs)?;
        self.fresh_outputs = false;
        while let Some(wait) = until.checked_duration_since(Instant::now()) {
            self.receive_one(wait)?;
        }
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

    /// SRT: waits until outputs newer than the last ones `exchange` or this call returned
    /// arrive, or until `until`; returns them (None at `until`).
    pub fn wait_outputs(&mut self, until: Instant) -> Result<Option<Vec<f64>>, LinkError> {
        while !self.fresh_outputs {
            let Some(wait) = until.checked_duration_since(Instant::now()) else {
                break;
            };
            self.receive_one(wait)?;
        }
        Ok(std::mem::take(&mut self.fresh_outputs).then(|| self.outputs.clone()))
    }

    /// The heartbeat now: INF_state, answered with the slave's state.
    pub fn heartbeat(&mut self) -> Result<State, LinkError> {
        self.counters.heartbeats += 1;
        self.inf_state()?;
        Ok(self.state)
    }

    /// The heartbeat if its period has passed since the last INF_state (registered slaves
    /// only); true if one was sent. Every request path calls it first, so a master that
    /// steps keeps the heartbeat; an importer that pauses calls it from a thread.
    pub fn heartbeat_if_due(&mut self) -> Result<bool, LinkError> {
        match self.heartbeat {
            Some(p) if self.state != State::Alive && self.last_beat.elapsed() >= p => {
                self.heartbeat()?;
                Ok(true)
            }
            _ => Ok(false),
        }
    }

    /// The heartbeat period in force (None: no heartbeat).
    pub fn heartbeat_period(&self) -> Option<Duration> {
        self.heartbeat
    }

    /// STC_stop (from any running state), waiting for STOPPED.
    pub fn stop(&mut self) -> Result<(), LinkError> {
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
        })?;
        self.wait_state(State::Stopped)
    }

    /// STC_reset (from STOPPED or ERROR_RESOLVED) then STC_deregister: the slave is ALIVE.
    pub fn deregister(&mut self) -> Result<(), LinkError> {
        let rx = self.s.slave_id;
        if self.state == State::Alive {
            return Ok(());
        }
        if matches!(self.state, State::Stopped | State::ErrorResolved) {
            self.stc("STC_reset", |seq, st| Pdu::StcReset {
                pdu_seq_id: seq,
                receiver: rx,
                state_id: st,
            })?;
            // after STC_reset the slave expects the STC_register's id + 1 again (DCPLib)
            self.seq = self.register_seq.wrapping_add(1);
            self.wait_state(State::Configuration)?;
        }
        let r = self.stc("STC_deregister", |seq, st| Pdu::StcDeregister {
            pdu_seq_id: seq,
            receiver: rx,
            state_id: st,
        });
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
        self.wait_state(State::Alive)
    }

    /// Asks the slave why it is in its error state (INF_error).
    pub fn query_error(&mut self) -> Result<ErrorCode, LinkError> {
        let rx = self.s.slave_id;
        self.heartbeat_if_due()?;
        let seq = self.seq;
        let bytes = Pdu::InfError {
            pdu_seq_id: seq,
            receiver: rx,
        }
        .encode();
        if let Reply::ErrorAck(code) = self.exchange_request("INF_error", &bytes)? {
            self.last_error_code =
                ErrorCode::from_repr(code).unwrap_or(ErrorCode::ProtocolErrorGeneric);
        }
        Ok(self.last_error_code)
    }

    /// New values of the binding's tunable parameters, in its order; true if any changed.
    /// A change is sent as one DAT_parameter (the next param sequence id) before the inputs
    /// of the next `initialize`, `step` or `exchange`, and again before those of the
    /// `PARAMETER_COPIES - 1` after it; the slave takes it at once, so the step it precedes
    /// runs on it unless the datagram is lost or overtaken (DCP 1.0 acknowledges no DAT PDU).
    pub fn set_tunables(&mut self, values: &[f64]) -> Result<bool, LinkError> {
        if values.len() != self.tunable_types.len() {
            return Err(LinkError::Config(format!(
                "{} tunable parameter values for {} configured tunable parameters",
                values.len(),
                self.tunable_types.len()
            )));
        }
        let same = values
            .iter()
            .zip(&self.tunable_values)
            .all(|(a, b)| a.to_bits() == b.to_bits());
        if same {
            return Ok(false);
        }
        let mut bytes = Vec::with_capacity(8 * values.len());
        for (&t, &x) in self.tunable_types.iter().zip(values) {
            payload::put(&mut bytes, t, x);
        }
        let pdu = Pdu::DatParameter {
            pdu_seq_id: self.param_seq,
            param_id: PARAM_ID,
            payload: bytes,
        };
        self.param_seq = self.param_seq.wrapping_add(1);
        self.param_pdu = Some(pdu.encode());
        self.param_copies_left = PARAMETER_COPIES;
        self.tunable_values = values.to_vec();
        Ok(true)
    }

    /// The tunable parameters' values as last set.
    pub fn tunables(&self) -> &[f64] {
        &self.tunable_values
    }

    /// The newest DAT_parameter, while it has copies left to send (`set_tunables`).
    fn send_parameters(&mut self) -> Result<(), LinkError> {
        if self.param_copies_left == 0 {
            return Ok(());
        }
        let Some(bytes) = self.param_pdu.clone() else {
            return Ok(());
        };
        self.param_copies_left -= 1;
        self.counters.parameter_pdus += 1;
        let to = SocketAddrV4::new(*self.s.slave.ip(), self.s.slave_param_port);
        self.send(&bytes, to)
    }

    /// The input PDU for these values with the next data sequence id (None without inputs).
    fn input_pdu(&mut self, inputs: &[f64]) -> Result<Option<Vec<u8>>, LinkError> {
        if self.input_types.is_empty() {
            return Ok(None);
        }
        if inputs.len() != self.input_types.len() {
            return Err(LinkError::Config(format!(
                "{} input values for {} configured inputs",
                inputs.len(),
                self.input_types.len()
            )));
        }
        let mut bytes = Vec::with_capacity(8 * inputs.len());
        for (&t, &x) in self.input_types.iter().zip(inputs) {
            payload::put(&mut bytes, t, x);
        }
        let pdu = Pdu::DatInputOutput {
            pdu_seq_id: self.in_seq,
            data_id: INPUT_DATA_ID,
            payload: bytes,
        };
        self.in_seq = self.in_seq.wrapping_add(1);
        Ok(Some(pdu.encode()))
    }

    fn send_input_pdu(&mut self, pdu: Option<&[u8]>) -> Result<(), LinkError> {
        match pdu {
            Some(bytes) => {
                let to = SocketAddrV4::new(*self.s.slave.ip(), self.s.slave_data_port);
                self.send(bytes, to)
            }
            None => Ok(()),
        }
    }

    fn send_inputs(&mut self, inputs: &[f64]) -> Result<(), LinkError> {
        let pdu = self.input_pdu(inputs)?;
        self.send_input_pdu(pdu.as_deref())
    }

    /// STC_send_outputs from `COMPUTED`/`INITIALIZED`, waiting for the outputs and for the
    /// state `then`; a lost output PDU is asked again by resending the same request.
    fn fetch_outputs(&mut self, then: State) -> Result<(), LinkError> {
        let rx = self.s.slave_id;
        self.heartbeat_if_due()?;
        self.fresh_outputs = false;
        let seq = self.seq;
        let bytes = Pdu::StcSendOutputs {
            pdu_seq_id: seq,
            receiver: rx,
            state_id: self.state as u8,
        }
        .encode();
        if let Err(e) = self.exchange_request("STC_send_outputs", &bytes) {
            return Err(self.explain(e));
        }
        if self.output_types.is_empty() {
            // no output PDU to wait for (none is configured)
            return self.wait_state(then);
        }
        let mut attempts = 0;
        loop {
            let end = Instant::now() + self.s.reply_timeout;
            while !self.fresh_outputs {
                let Some(wait) = end.checked_duration_since(Instant::now()) else {
                    break;
                };
                self.receive_one(wait)?;
            }
            if self.fresh_outputs {
                // the outputs are in; the state follows (asked for if its notification is lost)
                return self.wait_state(then);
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

#[cfg(test)]
mod tests;
