//! A program that installs its own logger (env_logger) before the engine runs: the engine
//! installs none, so the program's stays, and every FMU message of an execution still reaches
//! `take_messages`, attributed to its component; with `Forward::Log` the messages also reach
//! the program's logger. (A test binary of its own: the process's logger is set once.)

mod common;

use common::{H, chain};
use cosim_engine::{Error, Execution, Forward, System, Value};
use std::sync::Arc;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

/// The program's logger: env_logger's, wrapped to count what reaches it from the engine.
struct Counting {
    inner: env_logger::Logger,
    from_b: AtomicUsize,
    texts: Mutex<Vec<String>>,
}

impl log::Log for Counting {
    fn enabled(&self, m: &log::Metadata) -> bool {
        self.inner.enabled(m) || m.target() == "b"
    }
    fn log(&self, r: &log::Record) {
        if r.target() == "b" {
            self.from_b.fetch_add(1, Ordering::SeqCst);
            self.texts.lock().unwrap().push(r.args().to_string());
        }
        self.inner.log(r);
    }
    fn flush(&self) {}
}

static LOGGER: std::sync::OnceLock<&'static Counting> = std::sync::OnceLock::new();

fn install() -> &'static Counting {
    LOGGER.get_or_init(|| {
        let inner = env_logger::Builder::new()
            .filter_level(log::LevelFilter::Warn)
            .is_test(true)
            .build();
        let logger: &'static Counting = Box::leak(Box::new(Counting {
            inner,
            from_b: AtomicUsize::new(0),
            texts: Mutex::new(Vec::new()),
        }));
        log::set_logger(logger).expect("nothing installed a logger before the program");
        log::set_max_level(log::LevelFilter::Info);
        logger
    })
}

/// Runs the chain with a rate `b` refuses (below its minimum 0): it fails at initialisation and
/// says why.
fn refused_run(system: &Arc<System>, forward: Forward) -> Vec<cosim_engine::Message> {
    let mut exec = Execution::new(Arc::clone(system), H).unwrap();
    exec.forward_messages(forward);
    exec.set_parameter("b.k", Value::Real(-1.0)).unwrap();
    let e = exec.simulate_until(0.01, 100).unwrap_err();
    assert!(matches!(e, Error::Fmu { .. }), "{e}");
    exec.take_messages().messages
}

#[test]
fn the_programs_logger_stays_and_every_fmu_message_reaches_its_execution() {
    let logger = install();
    let system = chain("logger_first");

    let kept = refused_run(&system, Forward::Nowhere);
    assert!(!kept.is_empty(), "b said why");
    assert!(
        kept.iter()
            .all(|m| m.component == "b" && m.text.contains("(k)")),
        "{kept:?}"
    );
    assert_eq!(
        logger.from_b.load(Ordering::SeqCst),
        0,
        "kept only: nothing forwarded"
    );

    let forwarded = refused_run(&system, Forward::Log);
    assert_eq!(forwarded.len(), kept.len(), "forwarding keeps them as well");
    assert_eq!(logger.from_b.load(Ordering::SeqCst), forwarded.len());
    let texts = logger.texts.lock().unwrap().clone();
    let mine: Vec<String> = forwarded.iter().map(|m| m.text.clone()).collect();
    assert_eq!(texts, mine, "the program's logger got the same texts");
    // the engine never took the logger: it is still the program's
    assert!(std::ptr::addr_eq(
        log::logger(),
        *LOGGER.get().unwrap() as &dyn log::Log
    ));
}
