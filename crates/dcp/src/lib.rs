//! The Distributed Co-Simulation Protocol, DCP 1.0 (Modelica Association, 2019), as plain
//! Rust: the identifiers of the standard (states, error codes, data types, operating modes,
//! scopes, transport protocols; `ids`) and every PDU of its section 3.3.7 with its
//! little-endian wire format (`pdu`). Decoding never panics: malformed, truncated or oversized
//! input is a `DecodeError` carrying the DCP error code a slave answers with. Nothing here
//! knows what the slave simulates; docs/dcp.md has the project's notes on the standard and on
//! interoperability with DCPLib.
//!
//! `slave_state` is the slave state machine as a table (section 3.2.5). The master side, the
//! UDP transport and the heartbeat build on this.

pub mod ids;
pub mod pdu;
pub mod slave_state;

pub use ids::{DataType, ErrorCode, OpMode, Scope, State, TransportProtocol};
pub use pdu::{DecodeError, MAX_PDU_SIZE, Pdu};
