//! Logging through the importer's fmi2CallbackLogger (FMI 2.0.4 section 2.1.5; docs/fmi.md, "Errors and
//! logging"). The text always goes through a "%s" format (never as the format itself), '#'
//! is escaped as "##" (importers expand #r12# value references), only declared categories
//! are used, and errors are always reported.
//!
//! Category switches: at fmi2Instantiate every declared category is on except `logCalls`,
//! which follows `loggingOn`. fmi2SetDebugLogging(on, 0, NULL) switches all categories;
//! with a list it switches the named ones. `logStatusError` cannot be switched off.

use super::sys;
use std::ffi::{CString, c_char};

/// The category of error messages.
pub const CATEGORY_ERROR: &str = "logStatusError";
/// The category of warnings.
pub const CATEGORY_WARNING: &str = "logStatusWarning";
/// The category of the call trace (off unless loggingOn).
pub const CATEGORY_CALLS: &str = "logCalls";

/// A message's status, as the importer's callback receives it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Level {
    /// fmi2OK (information).
    Ok,
    /// fmi2Warning.
    Warning,
    /// fmi2Error.
    Error,
    /// fmi2Fatal.
    Fatal,
}

impl Level {
    fn status(self) -> sys::fmi2Status {
        match self {
            Level::Ok => sys::fmi2Status_fmi2OK,
            Level::Warning => sys::fmi2Status_fmi2Warning,
            Level::Error => sys::fmi2Status_fmi2Error,
            Level::Fatal => sys::fmi2Status_fmi2Fatal,
        }
    }
}

/// A Rust receiver of log messages (level, category, text), for running a model outside an
/// FMI importer (the rig emulator).
pub type Sink = std::sync::Arc<dyn Fn(Level, &str, &str) + Send + Sync>;

/// An FMI 3.0 importer's fmi3LogMessageCallback (not variadic: the message is passed as is).
pub type Fmi3Callback = crate::sys::fmi3::fmi3LogMessageCallback;

/// An instance's logger: the importer's callback (FMI 2.0 or 3.0, or a Rust sink) and which
/// categories are on.
pub struct Logger {
    callback: sys::fmi2CallbackLogger,
    callback3: Fmi3Callback,
    sink: Option<Sink>,
    environment: sys::fmi2ComponentEnvironment,
    instance_name: CString,
    categories: &'static [&'static str],
    category_names: Vec<CString>,
    enabled: Vec<bool>,
}

// SAFETY: the environment pointer belongs to the importer, which calls us from one thread at a time
// per instance (FMI 2.0); the logger itself holds no shared mutable state.
unsafe impl Send for Logger {}

impl Logger {
    /// A logger calling `callback` with `environment`; the call trace only if `logging_on`.
    pub fn new(
        callback: sys::fmi2CallbackLogger,
        environment: sys::fmi2ComponentEnvironment,
        instance_name: CString,
        categories: &'static [&'static str],
        logging_on: bool,
    ) -> Self {
        let category_names = categories
            .iter()
            .map(|c| CString::new(*c).unwrap_or_default())
            .collect();
        let enabled = categories
            .iter()
            .map(|c| *c != CATEGORY_CALLS || logging_on)
            .collect();
        Logger {
            callback,
            callback3: None,
            sink: None,
            environment,
            instance_name,
            categories,
            category_names,
            enabled,
        }
    }

    /// A logger that hands every enabled message to `sink` instead of an importer's callback.
    pub fn to_sink(categories: &'static [&'static str], logging_on: bool, sink: Sink) -> Self {
        let mut l = Logger::new(
            None,
            std::ptr::null_mut(),
            CString::default(),
            categories,
            logging_on,
        );
        l.sink = Some(sink);
        l
    }

    /// An FMI 3.0 logger calling `callback` (NULL: the importer takes no messages) with
    /// `environment`. FMI 3.0 section 2.3.1: `loggingOn = false` disables logging, so only
    /// `logStatusError` stays on (errors always go out, as in the Modelica Association's
    /// Reference FMUs: an fmi3Error without its reason helps nobody); `loggingOn = true` switches
    /// every category on, the call trace included.
    pub fn new_fmi3(
        callback: Fmi3Callback,
        environment: *mut std::ffi::c_void,
        categories: &'static [&'static str],
        logging_on: bool,
    ) -> Self {
        let mut l = Logger::new(
            None,
            environment,
            CString::default(),
            categories,
            logging_on,
        );
        l.callback3 = callback;
        l.enabled = categories
            .iter()
            .map(|c| logging_on || *c == CATEGORY_ERROR)
            .collect();
        l
    }

    fn index(&self, category: &str) -> Option<usize> {
        self.categories.iter().position(|c| *c == category)
    }

    /// Whether messages of `category` are logged.
    pub fn is_enabled(&self, category: &str) -> bool {
        self.index(category).is_some_and(|i| self.enabled[i])
    }

    /// fmi2SetDebugLogging. Unknown category names are an error naming the category.
    pub fn set_debug_logging(&mut self, on: bool, names: &[String]) -> Result<(), String> {
        if names.is_empty() {
            self.enabled.iter_mut().for_each(|e| *e = on);
        } else {
            for n in names {
                let i = self.index(n).ok_or_else(|| {
                    format!(
                        "unknown log category \"{n}\" (declared: {})",
                        self.categories.join(", ")
                    )
                })?;
                self.enabled[i] = on;
            }
        }
        if let Some(i) = self.index(CATEGORY_ERROR) {
            self.enabled[i] = true;
        }
        Ok(())
    }

    /// Sends a message in a declared category. Errors and fatal errors go out always, in
    /// `logStatusError`; anything else only when its category is switched on.
    pub fn log(&self, level: Level, category: &str, message: &str) {
        let category = if matches!(level, Level::Error | Level::Fatal) {
            CATEGORY_ERROR
        } else {
            category
        };
        self.log_in(level, category, message);
    }

    /// One entry of the call trace: in `logCalls` whatever its level (a failed call is traced
    /// with the status it returned, beside the error message `log` sent to logStatusError).
    pub fn log_call(&self, level: Level, message: &str) {
        self.log_in(level, CATEGORY_CALLS, message);
    }

    fn log_in(&self, level: Level, category: &str, message: &str) {
        let Some(i) = self.index(category) else {
            // A model asked for an undeclared category: report under warnings instead.
            if category != CATEGORY_WARNING {
                self.log(
                    level,
                    CATEGORY_WARNING,
                    &format!("[undeclared category {category}] {message}"),
                );
            }
            return;
        };
        if !(self.enabled[i] || matches!(level, Level::Error | Level::Fatal)) {
            return;
        }
        if let Some(sink) = &self.sink {
            sink(level, category, message);
            return;
        }
        let escaped = message.replace('#', "##").replace('\0', "\\0");
        let text = CString::new(escaped).unwrap_or_default();
        if let Some(callback) = self.callback3 {
            // SAFETY: the callback and its environment come from the importer's
            // fmi3InstantiateCoSimulation; category and message are valid NUL-terminated
            // strings that outlive the call (FMI 3.0 passes the message as is, no format).
            unsafe {
                callback(
                    self.environment,
                    level.status(),
                    self.category_names[i].as_ptr(),
                    text.as_ptr(),
                );
            }
            return;
        }
        let Some(callback) = self.callback else {
            return;
        };
        // SAFETY: the callback comes from the importer's fmi2CallbackFunctions; every pointer
        // passed is a valid NUL-terminated string that outlives the call, and the message is
        // passed as the argument of a "%s" format.
        unsafe {
            callback(
                self.environment,
                self.instance_name.as_ptr(),
                level.status(),
                self.category_names[i].as_ptr(),
                c"%s".as_ptr() as *const c_char,
                text.as_ptr(),
            );
        }
    }

    /// An informational message (status fmi2OK) in a declared category.
    pub fn info(&self, category: &str, message: &str) {
        self.log(Level::Ok, category, message);
    }

    /// Logs a warning in `category`.
    pub fn warning(&self, category: &str, message: &str) {
        self.log(Level::Warning, category, message);
    }

    /// Logs an error in logStatusError.
    pub fn error(&self, message: &str) {
        self.log(Level::Error, CATEGORY_ERROR, message);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::{Arc, Mutex};

    type Seen = Arc<Mutex<Vec<(Level, String, String)>>>;

    fn logger(categories: &'static [&'static str]) -> (Logger, Seen) {
        let seen: Seen = Arc::default();
        let into = seen.clone();
        let sink: Sink = Arc::new(move |level, category: &str, text: &str| {
            into.lock()
                .unwrap()
                .push((level, category.to_string(), text.to_string()));
        });
        (Logger::to_sink(categories, false, sink), seen)
    }

    /// A message in a category the model did not declare goes out as a warning that names the
    /// category; without a declared warning category, it is dropped (and does not recurse).
    #[test]
    fn an_undeclared_category_is_reported_under_warnings() {
        let (log, seen) = logger(&[CATEGORY_WARNING, CATEGORY_ERROR]);
        log.info("logNoSuch", "hello");
        assert_eq!(
            *seen.lock().unwrap(),
            [(
                Level::Ok,
                CATEGORY_WARNING.to_string(),
                "[undeclared category logNoSuch] hello".to_string()
            )]
        );
        let (log, seen) = logger(&[CATEGORY_ERROR]);
        log.warning("logNoSuch", "hello");
        log.warning(CATEGORY_WARNING, "again");
        assert!(seen.lock().unwrap().is_empty());
        // errors always go out, in the error category
        log.error("broken");
        assert_eq!(
            *seen.lock().unwrap(),
            [(
                Level::Error,
                CATEGORY_ERROR.to_string(),
                "broken".to_string()
            )]
        );
    }
}
