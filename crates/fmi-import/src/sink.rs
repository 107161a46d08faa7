//! Where an instance's messages go: a [`Sink`] the importer gives each instance, reached from
//! the logger callback through the instance's environment pointer.

use std::ffi::{CStr, c_char};
use std::sync::Arc;

/// The longest message text passed on, in bytes; the rest is cut (and the text says so).
pub const MAX_MESSAGE_BYTES: usize = 65536;

/// An FMI status, as a function returns it or a message carries it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Status {
    /// fmi2OK / fmi3OK.
    Ok,
    /// fmi2Warning / fmi3Warning.
    Warning,
    /// fmi2Discard / fmi3Discard.
    Discard,
    /// fmi2Error / fmi3Error.
    Error,
    /// fmi2Fatal / fmi3Fatal.
    Fatal,
    /// fmi2Pending (FMI 2.0 only: an asynchronous fmi2DoStep).
    Pending,
    /// A value the standard does not define.
    Unknown(i64),
}

impl Status {
    /// FMI 2.0's fmi2Status (OK 0, Warning 1, Discard 2, Error 3, Fatal 4, Pending 5).
    pub fn from_fmi2(s: impl Into<i64>) -> Status {
        match s.into() {
            0 => Status::Ok,
            1 => Status::Warning,
            2 => Status::Discard,
            3 => Status::Error,
            4 => Status::Fatal,
            5 => Status::Pending,
            other => Status::Unknown(other),
        }
    }

    /// FMI 3.0's fmi3Status (OK 0, Warning 1, Discard 2, Error 3, Fatal 4).
    pub fn from_fmi3(s: impl Into<i64>) -> Status {
        match s.into() {
            5 => Status::Unknown(5),
            other => Status::from_fmi2(other),
        }
    }

    /// Whether a call that returned it succeeded (OK or Warning).
    pub fn succeeded(self) -> bool {
        matches!(self, Status::Ok | Status::Warning)
    }
}

impl std::fmt::Display for Status {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Status::Ok => f.write_str("OK"),
            Status::Warning => f.write_str("Warning"),
            Status::Discard => f.write_str("Discard"),
            Status::Error => f.write_str("Error"),
            Status::Fatal => f.write_str("Fatal"),
            Status::Pending => f.write_str("Pending"),
            Status::Unknown(s) => write!(f, "an undefined status ({s})"),
        }
    }
}

/// Receives the messages of one instance. Called from the FMU's logger callback, on whichever
/// thread the FMU logs from (its own threads too), so it must be `Send + Sync`; it must not
/// call back into the instance.
pub trait Sink: Send + Sync {
    /// One message: its status, its category (empty when the FMU gave none) and its text
    /// (FMI 2.0: formatted; at most [`MAX_MESSAGE_BYTES`] long).
    fn message(&self, status: Status, category: &str, text: &str);
}

/// What an instance's environment pointer points at.
pub(crate) struct Environment {
    pub(crate) sink: Arc<dyn Sink>,
}

/// A C string from an FMU as text (lossy UTF-8; empty for null), at most `MAX_MESSAGE_BYTES`.
///
/// # Safety
/// `p` is null or points at a NUL-terminated string that stays valid for the call.
pub(crate) unsafe fn text_of(p: *const c_char) -> String {
    if p.is_null() {
        return String::new();
    }
    // SAFETY: not null, NUL-terminated and valid for this call (the caller's contract)
    let bytes = unsafe { CStr::from_ptr(p) }.to_bytes();
    cut(bytes, bytes.len() > MAX_MESSAGE_BYTES)
}

/// `bytes` (at most `MAX_MESSAGE_BYTES` of them) as text, with a note when more were cut.
pub(crate) fn cut(bytes: &[u8], truncated: bool) -> String {
    let kept = &bytes[..bytes.len().min(MAX_MESSAGE_BYTES)];
    let mut s = String::from_utf8_lossy(kept).into_owned();
    if truncated {
        s.push_str(" [message cut at 65536 bytes]");
    }
    s
}

/// Hands one message to the sink behind `environment` (null: the message is dropped, as no
/// instance of this crate has a null environment). A panicking sink is contained: no unwind
/// crosses back into the FMU.
///
/// # Safety
/// `environment` is null or the pointer an instance of this crate was made with, alive.
pub(crate) unsafe fn deliver(
    environment: *const Environment,
    status: Status,
    category: String,
    text: String,
) {
    if environment.is_null() {
        return;
    }
    // SAFETY: the instance owns the Environment box and frees it only after fmi2/fmi3
    // FreeInstance has returned, so while the FMU can call its logger the box is alive
    let env = unsafe { &*environment };
    let _ = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        env.sink.message(status, &category, &text)
    }));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn statuses_read_as_the_standards_number_them() {
        let names: Vec<String> = (0..7)
            .map(|s: i32| Status::from_fmi2(s).to_string())
            .collect();
        assert_eq!(
            names,
            [
                "OK",
                "Warning",
                "Discard",
                "Error",
                "Fatal",
                "Pending",
                "an undefined status (6)"
            ]
        );
        assert_eq!(Status::from_fmi3(5u32), Status::Unknown(5));
        assert!(Status::Warning.succeeded() && !Status::Discard.succeeded());
    }

    #[test]
    fn long_texts_are_cut_and_say_so() {
        let long = vec![b'x'; MAX_MESSAGE_BYTES + 10];
        let s = cut(&long, true);
        assert!(s.ends_with("[message cut at 65536 bytes]"));
        assert_eq!(
            s.len(),
            MAX_MESSAGE_BYTES + " [message cut at 65536 bytes]".len()
        );
        assert_eq!(cut(b"ab\xffc", false), "ab\u{fffd}c");
    }
}
