//! The FMUs' log messages, kept per execution. The fmi crate forwards every message an FMU
//! logs to the `log` facade, with the instance name as target and no trace of the execution
//! it belongs to. The engine installs a collector as the process's logger and routes each
//! message to the execution whose call into the FMU is running on the logging thread (each
//! execution marks its calls with a thread-local scope), so two executions on two threads keep
//! their messages apart. A message logged outside every scope (an FMU's own thread) is kept
//! in a process-wide store, `unattributed()`. Each store is bounded (`MAX_MESSAGES`, the rest
//! counted); `install(true)` also echoes every message to stderr as it arrives.

use std::cell::RefCell;
use std::collections::BTreeMap;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};

/// Messages kept per execution; beyond this they are only counted.
pub const MAX_MESSAGES: usize = 100_000;
/// Messages printed with a run's summary.
pub const FIRST_FEW: usize = 3;

/// One message an FMU logged.
#[derive(Clone, Debug)]
pub struct Message {
    /// The instance that logged it (the component's name).
    pub component: String,
    /// Error for fmi2Error and fmi2Fatal, Warn for fmi2Warning, Info for fmi2OK.
    pub level: log::Level,
    /// The text.
    pub text: String,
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
}

impl Capture {
    fn push(&self, m: Message) {
        let mut store = self.store.lock().unwrap_or_else(|p| p.into_inner());
        if store.messages.len() < MAX_MESSAGES {
            store.messages.push(m);
        } else {
            store.dropped += 1;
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

thread_local! {
    /// The capture of the execution whose FMU call runs on this thread.
    static CURRENT: RefCell<Option<Arc<Capture>>> = const { RefCell::new(None) };
    /// The component whose FMI 3.0 call runs on this thread (the fmi crate's FMI 3.0 callback
    /// names the log category, not the instance).
    static COMPONENT: RefCell<Option<Arc<str>>> = const { RefCell::new(None) };
}

/// While alive, messages logged on this thread are attributed to `component`.
pub(crate) struct ComponentScope {
    previous: Option<Arc<str>>,
}

/// Attributes this thread's messages to `component` until the returned scope is dropped.
pub(crate) fn component(component: &Arc<str>) -> ComponentScope {
    let previous = COMPONENT.with(|c| c.replace(Some(Arc::clone(component))));
    ComponentScope { previous }
}

impl Drop for ComponentScope {
    fn drop(&mut self) {
        let previous = self.previous.take();
        COMPONENT.with(|c| *c.borrow_mut() = previous);
    }
}

/// While alive, messages logged on this thread go to one execution's capture.
pub(crate) struct Scope {
    previous: Option<Arc<Capture>>,
}

/// Routes this thread's messages to `capture` until the returned scope is dropped (scopes
/// nest: the previous one is restored).
pub(crate) fn scope(capture: &Arc<Capture>) -> Scope {
    let previous = CURRENT.with(|c| c.replace(Some(Arc::clone(capture))));
    Scope { previous }
}

impl Drop for Scope {
    fn drop(&mut self) {
        let previous = self.previous.take();
        CURRENT.with(|c| *c.borrow_mut() = previous);
    }
}

struct Collector {
    unattributed: Capture,
    verbose: AtomicBool,
}

static COLLECTOR: Collector = Collector {
    unattributed: Capture {
        store: Mutex::new(Store {
            messages: Vec::new(),
            dropped: 0,
        }),
    },
    verbose: AtomicBool::new(false),
};

impl log::Log for Collector {
    fn enabled(&self, m: &log::Metadata) -> bool {
        m.level() <= log::Level::Info
    }
    fn log(&self, r: &log::Record) {
        if !self.enabled(r.metadata()) {
            return;
        }
        let text = r.args().to_string();
        let component = COMPONENT
            .try_with(|c| c.borrow().as_deref().map(str::to_string))
            .ok()
            .flatten()
            .unwrap_or_else(|| r.target().to_string());
        if self.verbose.load(Ordering::Relaxed) {
            eprintln!("[{} {component}] {text}", r.level());
        }
        let m = Message {
            component,
            level: r.level(),
            text,
        };
        let current = CURRENT.try_with(|c| c.borrow().clone()).ok().flatten();
        match current {
            Some(capture) => capture.push(m),
            None => self.unattributed.push(m),
        }
    }
    fn flush(&self) {}
}

/// Installs the collector as the process's logger (the first call; an execution calls it
/// too) and sets whether each message is echoed to stderr. Returns false if another logger
/// was installed first: the FMUs' messages then go to that logger and no execution sees them.
pub fn install(verbose: bool) -> bool {
    COLLECTOR.verbose.store(verbose, Ordering::Relaxed);
    install_quietly()
}

/// Installs the collector without changing the echo setting.
pub(crate) fn install_quietly() -> bool {
    if log::set_logger(&COLLECTOR).is_ok() {
        log::set_max_level(log::LevelFilter::Info);
        return true;
    }
    // set_logger fails also when the collector itself is installed: compare the addresses
    std::ptr::addr_eq(log::logger(), &COLLECTOR as &dyn log::Log)
}

/// Takes the messages logged outside every execution's calls (an FMU's own threads, or FMUs
/// driven without an execution) since the last call.
pub fn unattributed() -> Messages {
    COLLECTOR.unattributed.take()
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
