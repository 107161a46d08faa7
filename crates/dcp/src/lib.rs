//! The Distributed Co-Simulation Protocol, DCP 1.0 (Modelica Association, 2019), as plain
//! Rust, knowing nothing of what the slave simulates:
//! - `ids`: the numbers of the standard (states, error codes, data types, operating modes,
//!   scopes, transport protocols);
//! - `pdu`: every PDU of section 3.3.7 with its little-endian wire format; decoding never
//!   panics (malformed, truncated or oversized input is a `DecodeError` with the DCP code);
//! - `payload`: values in DAT and CFG_parameter payloads;
//! - `dcpx`: the slave description (.dcpx), read and written;
//! - `slave_state`: the slave state machine of section 3.2.5 as a table;
//! - `slave`: a slave without I/O (datagrams in, datagrams and application events out);
//! - `udp`: UDP/IPv4 transport with bounded waits, and the slave on a socket;
//! - `auth`: the authenticated mode, an extension outside the standard (HMAC tags, replay
//!   window);
//! - `master`: the master toward one slave (register, configure, NRT steps, SRT exchange,
//!   heartbeat, stop), every wait bounded: `Session` without I/O, `Master` on a socket.
//!
//! docs/dcp.md has the project's notes on the standard, its extensions and the
//! interoperability observations against DCPLib.

#![deny(missing_docs)]

pub mod auth;
pub mod dcpx;
pub mod ids;
pub mod master;
pub mod payload;
pub mod pdu;
pub mod slave;
pub mod slave_state;
pub mod udp;

pub use dcpx::SlaveDescription;
pub use ids::{DataType, ErrorCode, OpMode, Scope, State, TransportProtocol};
pub use master::{Binding, LinkError, Master, MasterSettings, Session};
pub use pdu::{DecodeError, MAX_PDU_SIZE, Pdu};
pub use slave::{Event, Slave, SlaveSettings};
