//! FMI 2.0 and FMI 3.0 Co-Simulation instances for an importer, on the raw bindgen bindings of
//! the `fmi-sys` crate (the `fmi` crate's FFI layer), made so that every
//! message an instance logs reaches the importer's own sink for that instance.
//!
//! Why not the `fmi` crate's instances: they pass a null environment pointer and a logger
//! callback of their own that forwards every message to the `log` crate's process-wide logger.
//! An importer that keeps messages per instance (per execution) then has to own the process's
//! logger. Here each instance is made with a boxed [`Sink`] as its environment pointer
//! (FMI 2.0.4 section 2.1.5 `componentEnvironment`, FMI 3.0.2 section 2.3.1
//! `instanceEnvironment`), and the logger callback finds the sink through it, on whichever
//! thread the FMU calls it. Nothing is installed globally.
//!
//! The crate knows no model and no engine: a library (`Fmi2Library`, `Fmi3Library`) is one
//! dlopen of a binary, with the check of its entry points; an instance is the calls an
//! importer makes on it, each returning the FMU's status. Every `unsafe` block says why it is
//! sound; the contract behind all of them is the standard's: the library is an FMU binary of
//! the version its bindings are for, and an instance is not called from two threads at once
//! (`&mut self` on every call).

#![deny(missing_docs)]

pub mod fmi2;
pub mod fmi3;
mod sink;

pub use sink::{MAX_MESSAGE_BYTES, Sink, Status};

/// How a communication step ended when the call succeeded.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StepEnd {
    /// The step reached t + h.
    Completed,
    /// The FMU ended the simulation: FMI 2.0 fmi2DoStep returned fmi2Discard with the status
    /// fmi2Terminated true, FMI 3.0 fmi3DoStep set terminateSimulation. `at` is its last
    /// successful time (fmi2LastSuccessfulTime, lastSuccessfulTime), the end of the run.
    Terminated {
        /// The FMU's last successful time.
        at: f64,
    },
}

/// Why a call did not succeed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum CallError {
    /// The FMU returned this status (Discard, Error, Fatal, or Pending, which this importer
    /// never asks for).
    Status(Status),
    /// The call was refused before it reached the FMU: the arguments do not fit (lengths that
    /// differ, a text holding a NUL byte).
    Arguments(String),
}

impl std::fmt::Display for CallError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CallError::Status(s) => write!(f, "{s}"),
            CallError::Arguments(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for CallError {}

/// What a call returns: Ok for OK and Warning (the message, if any, went to the sink).
pub type CallResult<T = ()> = Result<T, CallError>;

fn lengths(what: &str, vrs: usize, values: usize) -> CallResult {
    if vrs == values {
        Ok(())
    } else {
        Err(CallError::Arguments(format!(
            "{what}: {vrs} value references but room for {values} values"
        )))
    }
}

fn c_texts(values: &[&str]) -> CallResult<Vec<std::ffi::CString>> {
    values
        .iter()
        .map(|v| {
            std::ffi::CString::new(*v).map_err(|_| {
                CallError::Arguments(format!("the String value {v:?} holds a NUL byte"))
            })
        })
        .collect()
}

fn c_text(what: &str, text: &str) -> Result<std::ffi::CString, String> {
    std::ffi::CString::new(text).map_err(|_| format!("the {what} {text:?} holds a NUL byte"))
}
