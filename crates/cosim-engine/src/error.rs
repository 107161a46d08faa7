//! The engine's errors, by kind: a caller matches on the kind and prints the message, which
//! names the file, line, component, variable or function at fault.

/// What went wrong, and where.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A system description (SSP archive, SystemStructure.ssd, an .ssv parameter file) or the
    /// system it describes is refused: a missing file, a dangling reference, a connector or
    /// connection that does not match the FMUs, an algebraic loop.
    #[error("{0}")]
    System(String),
    /// An FMU cannot be loaded: missing file, broken archive, wrong kind, no binary for this
    /// platform, a missing entry point, a model description the engine cannot read.
    #[error("{0}")]
    Load(String),
    /// A variable named by a caller (`component.variable`) does not exist, has the wrong
    /// type or causality, or a value does not parse as its type.
    #[error("{0}")]
    Variable(String),
    /// A slave's call failed: an FMU function returned Error, Discard or Fatal (or
    /// instantiation failed), or a model in Rust returned an error. The execution's messages,
    /// if any, end the text.
    #[error("{component}: {function}{at}: {message}")]
    Fmu {
        /// The component (the slave's instance name) whose call failed.
        component: String,
        /// The function, e.g. `fmi2DoStep` (a model in Rust: `do_step`).
        function: &'static str,
        /// ` at t = ...` when the call belongs to a communication point, else empty.
        at: String,
        /// What the FMU returned, and what the engine did about it.
        message: String,
    },
    /// A bound the engine puts on its input was exceeded: file sizes, the number of steps,
    /// the real-time factor, an in-memory recording's size (docs/limits.md).
    #[error("{0}")]
    Limit(String),
    /// The execution was asked something its state does not allow (a parameter after
    /// initialisation, a step after a failure or after terminate).
    #[error("{0}")]
    State(String),
    /// An observer or a manipulator failed (a recorder that cannot write its file, a scenario
    /// set refused).
    #[error("{0}")]
    Observer(String),
}

/// The engine's result type.
pub type Result<T, E = Error> = std::result::Result<T, E>;

impl Error {
    /// This error with `context` in front of its text (the kind kept; an FMU error keeps its
    /// component and function first and takes the context after its message).
    pub fn context(self, context: impl std::fmt::Display) -> Error {
        self.map(
            |m| format!("{context}: {m}"),
            |m| format!("{m} ({context})"),
        )
    }

    /// The same error with `text` appended (the FMU messages of a failed execution).
    pub fn with_appendix(self, text: &str) -> Error {
        if text.is_empty() {
            return self;
        }
        let append = |m: String| format!("{m}\n{text}");
        self.map(append, append)
    }

    /// The error with its text rewritten by `text`, or for `Fmu` its message by `fmu`.
    fn map(self, text: impl FnOnce(String) -> String, fmu: impl FnOnce(String) -> String) -> Error {
        match self {
            Error::System(m) => Error::System(text(m)),
            Error::Load(m) => Error::Load(text(m)),
            Error::Variable(m) => Error::Variable(text(m)),
            Error::Limit(m) => Error::Limit(text(m)),
            Error::State(m) => Error::State(text(m)),
            Error::Observer(m) => Error::Observer(text(m)),
            Error::Fmu {
                component,
                function,
                at,
                message,
            } => Error::Fmu {
                component,
                function,
                at,
                message: fmu(message),
            },
        }
    }
}

/// `return Err(Error::Kind(format!(..)))`: `fail!(System, "{file}: ...")`.
macro_rules! fail {
    ($kind:ident, $($t:tt)*) => {
        return Err($crate::Error::$kind(format!($($t)*)))
    };
}

/// `Error::Kind(format!(..))`, for `map_err` and `ok_or_else`.
macro_rules! err {
    ($kind:ident, $($t:tt)*) => {
        $crate::Error::$kind(format!($($t)*))
    };
}

pub(crate) use {err, fail};

/// What went wrong under what the engine was doing: `with_kind(Error::Load, || "cannot open
/// x")` turns any error into `kind("cannot open x: <error>")`; an engine error keeps its own
/// kind and gets the text in front (`Error::context`). A `None` becomes `kind(text)`.
pub(crate) trait Context<T> {
    fn with_kind(self, kind: fn(String) -> Error, what: impl FnOnce() -> String) -> Result<T>;
}

impl<T, E: std::fmt::Display + 'static> Context<T> for std::result::Result<T, E> {
    fn with_kind(self, kind: fn(String) -> Error, what: impl FnOnce() -> String) -> Result<T> {
        self.map_err(|e| {
            let any: Box<dyn std::any::Any> = Box::new(e);
            match any.downcast::<Error>() {
                Ok(engine) => engine.context(what()),
                Err(other) => {
                    // not an engine error: E, shown as it displays
                    let e = other
                        .downcast::<E>()
                        .map(|b| b.to_string())
                        .unwrap_or_default();
                    kind(format!("{}: {e}", what()))
                }
            }
        })
    }
}

impl<T> Context<T> for Option<T> {
    fn with_kind(self, kind: fn(String) -> Error, what: impl FnOnce() -> String) -> Result<T> {
        self.ok_or_else(|| kind(what()))
    }
}
