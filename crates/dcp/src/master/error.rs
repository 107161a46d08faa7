//! What a link call reports when it fails, worded for the operator.

use crate::ids::{ErrorCode, OpMode, State};
use std::time::Duration;

/// Why a link call failed.
#[derive(Clone, Debug, PartialEq)]
pub enum LinkError {
    /// No answer after every resend.
    Timeout {
        /// The request that got no answer.
        request: String,
        /// How many times it was sent.
        attempts: u32,
        /// How long was waited in all.
        waited: Duration,
    },
    /// The slave refused a request.
    Refused {
        /// The request refused.
        request: String,
        /// The slave's error code.
        code: ErrorCode,
    },
    /// The slave is in its error state (or left the run).
    SlaveState {
        /// The state the master waited for.
        expected: State,
        /// The state the slave reported.
        actual: State,
    },
    /// The slave's state table does not allow this request in the slave's current state (not
    /// sent).
    NotAllowed {
        /// The request not sent.
        request: String,
        /// The slave's state.
        state: State,
        /// The operating mode of the run.
        op_mode: OpMode,
    },
    /// STC_register refused with 0x1003: the slave is not ALIVE, it serves another master.
    Taken,
    /// The socket failed.
    Io(String),
    /// A configuration the master cannot carry out (names the variable or setting).
    Config(String),
    /// A `Session` asked for an operation (named) while another one was in flight.
    Busy(String),
}

impl std::fmt::Display for LinkError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LinkError::Timeout {
                request,
                attempts,
                waited,
            } => write!(
                f,
                "{request}: no answer from the slave after {attempts} attempts ({:.0} ms)",
                waited.as_secs_f64() * 1e3
            ),
            LinkError::Refused { request, code } => {
                write!(
                    f,
                    "{request} refused by the slave: {code:?} (0x{:04X})",
                    *code as u16
                )
            }
            LinkError::SlaveState {
                expected,
                actual: State::Alive,
            } => write!(
                f,
                "the slave is ALIVE, expected {expected:?}: it restarted, or dropped this master"
            ),
            LinkError::SlaveState { expected, actual }
                if matches!(actual, State::ErrorHandling | State::ErrorResolved) =>
            {
                write!(
                    f,
                    "the slave is in its error state {actual:?}: it stopped the run on a fault it detected (its watchdog after master silence, for one; the slave's log names it)"
                )?;
                if expected != actual {
                    write!(f, "; expected {expected:?}")?;
                }
                Ok(())
            }
            LinkError::SlaveState { expected, actual } => {
                write!(f, "the slave is in state {actual:?}, expected {expected:?}")
            }
            LinkError::NotAllowed {
                request,
                state,
                op_mode,
            } => write!(
                f,
                "{request} is not allowed in state {state:?} ({op_mode:?}) by the slave state machine (DCP 1.0 section 3.2.5); not sent"
            ),
            LinkError::Taken => write!(
                f,
                "STC_register refused (0x1003, not allowed in the slave's state): the slave is registered to another master; it takes a new one once that master deregisters or has sent nothing for the slave's forget time (this project's slaves: 60 s unless --forget-after-ms)"
            ),
            LinkError::Io(e) => write!(f, "socket: {e}"),
            LinkError::Config(e) => write!(f, "configuration: {e}"),
            LinkError::Busy(op) => write!(
                f,
                "{op} asked while another operation of the DCP session is in flight (one at a time; take its outcome first)"
            ),
        }
    }
}

impl std::error::Error for LinkError {}

pub(super) fn io(e: std::io::Error) -> LinkError {
    LinkError::Io(e.to_string())
}
