//! The DCP master toward one slave. `Session` is the protocol without I/O (events in,
//! datagrams and deadlines out); `Master` drives it on a UDP/IPv4 socket, each call blocking
//! until its operation ends. By concern: `link` (the protocol state and what needs no wait),
//! `request` (a request sent, resent and answered; the state waited for; one datagram taken
//! in), `configure` (STC_register to STC_configure, and the release of a failed connection),
//! `operations` (initialize, run, step, exchange, heartbeat, stop, deregister), `session` (the
//! executor of one operation at a time), `wire` (what passes between the two), `socket` (the
//! driver).
//!
//! Every request is sent, and resent as the same bytes after `reply_timeout`, at most
//! `retries` times, then the call fails with `LinkError::Timeout` naming the request. Recovery
//! rules (docs/dcp.md):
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

use crate::dcpx::{SlaveDescription, UdpEndpoints};
use crate::ids::{DataType, OpMode};
use std::net::SocketAddrV4;
use std::time::Duration;

mod configure;
mod error;
mod link;
mod operations;
mod request;
mod session;
mod socket;
mod wire;

pub use error::LinkError;
pub use session::{Operation, Outcome, Session};
pub use socket::Master;
pub use wire::{INBOX_LIMIT, Transmit};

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
    /// Datagrams handed to a `Session` while `INBOX_LIMIT` others waited unread (dropped;
    /// never on a socket, whose driver hands in one at a time).
    pub overflow: u64,
}

/// A response the request machinery got (`request::exchange_request`).
pub(super) enum Reply {
    Ack,
    StateAck(u8),
    ErrorAck(u16),
}

#[cfg(test)]
mod tests;
