//! The FMUs' log messages during a run. The fmi crate forwards every message an FMU logs to
//! the `log` facade with the instance name as target; this collector keeps them (bounded:
//! `MAX_MESSAGES`, the rest counted), so the master can write them to a file beside the
//! results and print a short summary instead of a flood. `--verbose` also echoes each message
//! to stderr as it arrives.

use std::collections::BTreeMap;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};

/// Messages kept per run; beyond this they are only counted.
pub const MAX_MESSAGES: usize = 100_000;
/// Messages printed with a run's summary.
pub const FIRST_FEW: usize = 3;

#[derive(Clone, Debug)]
pub struct Message {
    pub component: String,
    pub level: log::Level,
    pub text: String,
}

#[derive(Default)]
struct Store {
    messages: Vec<Message>,
    dropped: usize,
}

struct Collector {
    store: Mutex<Store>,
    verbose: AtomicBool,
}

static COLLECTOR: Collector = Collector {
    store: Mutex::new(Store {
        messages: Vec::new(),
        dropped: 0,
    }),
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
        if self.verbose.load(Ordering::Relaxed) {
            eprintln!("[{} {}] {text}", r.level(), r.target());
        }
        let mut store = self.store.lock().unwrap_or_else(|p| p.into_inner());
        if store.messages.len() < MAX_MESSAGES {
            store.messages.push(Message {
                component: r.target().to_string(),
                level: r.level(),
                text,
            });
        } else {
            store.dropped += 1;
        }
    }
    fn flush(&self) {}
}

/// Installs the collector as the process's logger (once; later calls only set `verbose`).
pub fn install(verbose: bool) {
    COLLECTOR.verbose.store(verbose, Ordering::Relaxed);
    if log::set_logger(&COLLECTOR).is_ok() {
        log::set_max_level(log::LevelFilter::Info);
    }
}

/// What a run's FMUs logged.
#[derive(Clone, Debug, Default)]
pub struct Messages {
    pub messages: Vec<Message>,
    /// Messages beyond `MAX_MESSAGES`, not kept.
    pub dropped: usize,
    /// Where they were written.
    pub file: Option<PathBuf>,
}

impl Messages {
    /// Takes everything collected since the last call.
    pub fn take() -> Self {
        let mut store = COLLECTOR.store.lock().unwrap_or_else(|p| p.into_inner());
        let s = std::mem::take(&mut *store);
        Messages {
            messages: s.messages,
            dropped: s.dropped,
            file: None,
        }
    }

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
