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
    /// An FMU function returned Error, Discard or Fatal (or instantiation failed). The FMU's
    /// messages of the execution, if any, end the text.
    #[error("{component}: {function}{at}: {message}")]
    Fmu {
        /// The component (FMU instance) whose call failed.
        component: String,
        /// The FMI function, e.g. `fmi2DoStep`.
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
    /// An observer failed (a recorder that cannot write its file).
    #[error("{0}")]
    Observer(String),
}

/// The engine's result type.
pub type Result<T, E = Error> = std::result::Result<T, E>;

impl Error {
    /// An error of kind `kind` from an `anyhow` chain, keeping every cause in the text.
    pub(crate) fn from_chain(kind: fn(String) -> Error, e: anyhow::Error) -> Error {
        kind(format!("{e:#}"))
    }

    /// This error with `context` in front of its text (the kind kept; an FMU error keeps its
    /// component and function first and takes the context after its message).
    pub fn context(self, context: impl std::fmt::Display) -> Error {
        self.map(
            |m| format!("{context}: {m}"),
            |m| format!("{m} ({context})"),
        )
    }

    /// The same error with `text` appended (the FMU messages of a failed execution).
    pub(crate) fn with_appendix(self, text: &str) -> Error {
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
