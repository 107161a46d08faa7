//! The messages of an execution's slaves, kept per execution. Each FMU instance is made with
//! its own sink (fmi-import: the sink sits behind the instance's environment pointer, so the
//! FMU's logger callback finds it on any thread); the sink is a [`MessageLog`] naming the
//! component and holding the execution's store. No process-wide logger is installed: a program
//! keeps its own (`env_logger`, anything), before or after, and every message still reaches
//! `Execution::take_messages`. Each store is bounded (`MAX_MESSAGES`, the rest counted). A
//! message can also be passed on as it arrives ([`Forward`]): printed to stderr, or given to
//! the `log` crate's logger of the program (target: the component's name).

use std::collections::BTreeMap;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU8, Ordering};
use std::sync::{Arc, Mutex};

/// Messages kept per execution; beyond this they are only counted.
pub const MAX_MESSAGES: usize = 100_000;
/// Messages printed with a run's summary.
pub const FIRST_FEW: usize = 3;

/// One message a slave logged.
#[derive(Clone, Debug)]
pub struct Message {
    /// The instance that logged it (the component's name).
    pub component: String,
    /// Error for Error and Fatal, Warn for Warning and Discard, Info for OK.
    pub level: log::Level,
    /// The FMU's log category (empty when it gave none).
    pub category: String,
    /// The text.
    pub text: String,
}

/// Where messages go besides the execution's store, as they arrive.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Forward {
    /// Only kept (the default).
    #[default]
    Nowhere,
    /// Also printed to stderr, `[LEVEL component] text`.
    Stderr,
    /// Also given to the program's `log` logger, with the component's name as target.
    Log,
}

#[derive(Default)]
struct Store {
    messages: Vec<Message>,
    dropped: usize,
}

/// Where the messages of one execution go.
#[derive(Default)]
pub(crate) struct Capture {
    store: Mutex<Store>,
    forward: AtomicU8,
}

impl Capture {
    fn push(&self, m: Message) {
        match self.forward() {
            Forward::Nowhere => {}
            Forward::Stderr => eprintln!("[{} {}] {}", m.level, m.component, m.text),
            Forward::Log => log::logger().log(
                &log::Record::builder()
                    .args(format_args!("{}", m.text))
                    .level(m.level)
                    .target(&m.component)
                    .module_path_static(Some("cosim_engine::messages"))
                    .build(),
            ),
        }
        let mut store = self.store.lock().unwrap_or_else(|p| p.into_inner());
        if store.messages.len() < MAX_MESSAGES {
            store.messages.push(m);
        } else {
            store.dropped += 1;
        }
    }

    pub(crate) fn set_forward(&self, f: Forward) {
        let code = match f {
            Forward::Nowhere => 0,
            Forward::Stderr => 1,
            Forward::Log => 2,
        };
        self.forward.store(code, Ordering::Relaxed);
    }

    pub(crate) fn forward(&self) -> Forward {
        match self.forward.load(Ordering::Relaxed) {
            1 => Forward::Stderr,
            2 => Forward::Log,
            _ => Forward::Nowhere,
        }
    }

    /// Takes everything collected since the last call.
    pub(crate) fn take(&self) -> Messages {
        let mut store = self.store.lock().unwrap_or_else(|p| p.into_inner());
        let s = std::mem::take(&mut *store);
        Messages {
            messages: s.messages,
            dropped: s.dropped,
            file: None,
        }
    }
}

/// Where one component's messages go: its execution's store, under its name. An FMU's
/// instance gets one as its sink; a slave written in Rust gets one to log with.
#[derive(Clone)]
pub struct MessageLog {
    capture: Arc<Capture>,
    component: Arc<str>,
}

impl std::fmt::Debug for MessageLog {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MessageLog")
            .field("component", &self.component)
            .finish_non_exhaustive()
    }
}

impl MessageLog {
    pub(crate) fn new(capture: &Arc<Capture>, component: &str) -> Self {
        MessageLog {
            capture: Arc::clone(capture),
            component: Arc::from(component),
        }
    }

    /// Keeps one message of the component.
    pub fn log(&self, level: log::Level, category: &str, text: &str) {
        self.capture.push(Message {
            component: self.component.to_string(),
            level,
            category: category.to_string(),
            text: text.to_string(),
        });
    }

    /// The component's name.
    pub fn component(&self) -> &str {
        &self.component
    }
}

impl fmi_import::Sink for MessageLog {
    fn message(&self, status: fmi_import::Status, category: &str, text: &str) {
        use fmi_import::Status as S;
        let level = match status {
            S::Ok => log::Level::Info,
            S::Error | S::Fatal => log::Level::Error,
            S::Warning | S::Discard | S::Pending | S::Unknown(_) => log::Level::Warn,
        };
        self.log(level, category, text);
    }
}

/// What an execution's FMUs logged.
#[derive(Clone, Debug, Default)]
pub struct Messages {
    /// The messages kept, in the order they came.
    pub messages: Vec<Message>,
    /// Messages beyond `MAX_MESSAGES`, not kept.
    pub dropped: usize,
    /// Where they were written.
    pub file: Option<PathBuf>,
}

impl Messages {
    /// Writes every message, one per line, to `path`.
    pub fn write(&mut self, path: &Path) -> std::io::Result<()> {
        let mut f = std::io::BufWriter::new(std::fs::File::create(path)?);
        for m in &self.messages {
            writeln!(f, "[{} {}] {}", m.level, m.component, m.text)?;
        }
        if self.dropped > 0 {
            writeln!(f, "({} further messages not kept)", self.dropped)?;
        }
        f.flush()?;
        self.file = Some(path.to_path_buf());
        Ok(())
    }

    /// Per component: (errors, warnings, other).
    pub fn counts(&self) -> BTreeMap<&str, [usize; 3]> {
        let mut c: BTreeMap<&str, [usize; 3]> = BTreeMap::new();
        for m in &self.messages {
            let slot = match m.level {
                log::Level::Error => 0,
                log::Level::Warn => 1,
                _ => 2,
            };
            c.entry(m.component.as_str()).or_default()[slot] += 1;
        }
        c
    }

    /// One line: "FMU messages: plant 1 warning, 1 other; in out/x.log" (empty when none).
    pub fn summary_line(&self) -> String {
        if self.messages.is_empty() {
            return String::new();
        }
        let parts: Vec<String> = self
            .counts()
            .iter()
            .map(|(comp, [e, w, o])| {
                let mut kinds = Vec::new();
                for (n, what) in [(e, "error"), (w, "warning"), (o, "other")] {
                    if *n > 0 {
                        kinds.push(format!("{n} {what}{}", if *n == 1 { "" } else { "s" }));
                    }
                }
                format!("{comp} {}", kinds.join(", "))
            })
            .collect();
        let file = self
            .file
            .as_ref()
            .map_or(String::new(), |f| format!("; all in {}", f.display()));
        format!("FMU messages: {}{file}", parts.join("; "))
    }

    /// The summary line and the first few messages, for a terminal.
    pub fn summary(&self) -> String {
        let mut s = self.summary_line();
        for m in self.messages.iter().take(FIRST_FEW) {
            s.push_str(&format!("\n  [{} {}] {}", m.level, m.component, m.text));
        }
        if self.messages.len() > FIRST_FEW {
            s.push_str(&format!(
                "\n  ... ({} more)",
                self.messages.len() - FIRST_FEW
            ));
        }
        s
    }
}

/// `results.csv` -> `results.log`.
pub fn log_path(results: &Path) -> PathBuf {
    results.with_extension("log")
}
