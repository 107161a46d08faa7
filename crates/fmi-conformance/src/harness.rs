//! The harness of the conformance suite (usable by any test of an FMU of this layer).
//!
//! - `LogSink` + `callbacks()`: an fmi2CallbackFunctions whose logger records every message of
//!   an instance (routed through componentEnvironment, so tests running in parallel never see
//!   each other's messages, and forwarding of the environment is checked on the way).
//! - `Fmi2Api`: the FMI 2.0 entry points as function pointers, either from an FMU crate linked
//!   into the test (`fmi2_api!(crate_name)`) or from a shared library loaded with dlopen.
//! - `Instance`: a thin, checked wrapper over one instance for concise tests.

use fmi_slave::sys::*;
use std::ffi::{CStr, CString, c_char, c_void};
use std::sync::Mutex;

/// One message the FMU logged.
#[derive(Clone, Debug)]
pub struct LogEntry {
    /// The instance name it came with.
    pub instance: String,
    /// Its status.
    pub status: fmi2Status,
    /// Its category.
    pub category: String,
    /// The raw format string passed by the FMU (must be "%s").
    pub format: String,
    /// The message.
    pub text: String,
}

/// The messages of one instance, collected by the harness's C logger.
#[derive(Default)]
pub struct LogSink {
    entries: Mutex<Vec<LogEntry>>,
}

impl LogSink {
    /// An empty sink, boxed: its address is the callback environment.
    pub fn new() -> Box<Self> {
        Box::default()
    }
    /// Every message so far.
    pub fn entries(&self) -> Vec<LogEntry> {
        self.entries.lock().unwrap().clone()
    }
    /// Records a message (the FMI 3.0 harness's callback, which needs no C shim).
    pub fn push(&self, entry: LogEntry) {
        self.entries.lock().unwrap().push(entry);
    }
    /// Forgets the messages.
    pub fn clear(&self) {
        self.entries.lock().unwrap().clear();
    }
    /// All messages joined, for assertion messages.
    pub fn dump(&self) -> String {
        self.entries()
            .iter()
            .map(|e| format!("[{} {} {}] {}", e.instance, e.status, e.category, e.text))
            .collect::<Vec<_>>()
            .join("\n")
    }
    /// The first error message whose text contains every needle.
    pub fn find(&self, needles: &[&str]) -> Option<LogEntry> {
        self.entries()
            .into_iter()
            .find(|e| needles.iter().all(|n| e.text.contains(n)))
    }
}

unsafe extern "C" {
    fn fmi2_conformance_logger(
        env: fmi2ComponentEnvironment,
        instance_name: fmi2String,
        status: fmi2Status,
        category: fmi2String,
        message: fmi2String,
        ...
    );
}

fn lossy(p: *const c_char) -> String {
    if p.is_null() {
        "<NULL>".into()
    } else {
        // SAFETY: the FMU passes NUL-terminated strings; C side guarantees `text` is one.
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    }
}

/// Called by logger.c for every message.
///
/// # Safety
/// `env` is the `LogSink` given to `callbacks`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2_conformance_sink(
    env: *mut c_void,
    instance_name: *const c_char,
    status: fmi2Status,
    category: *const c_char,
    format: *const c_char,
    text: *const c_char,
) {
    if env.is_null() {
        return;
    }
    // SAFETY: env is the LogSink handed to `callbacks`, alive for the instance's lifetime.
    let sink = unsafe { &*(env as *const LogSink) };
    sink.entries.lock().unwrap().push(LogEntry {
        instance: lossy(instance_name),
        status,
        category: lossy(category),
        format: lossy(format),
        text: lossy(text),
    });
}

/// Callback functions that log into `sink`.
pub fn callbacks(sink: &LogSink) -> fmi2CallbackFunctions {
    fmi2CallbackFunctions {
        logger: Some(fmi2_conformance_logger),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: sink as *const LogSink as *mut c_void,
    }
}

/// The FMI 2.0 common and Co-Simulation functions of one FMU.
#[derive(Clone, Copy)]
pub struct Fmi2Api {
    /// `fmi2GetTypesPlatform`.
    pub get_types_platform: unsafe extern "C" fn() -> *const c_char,
    /// `fmi2GetVersion`.
    pub get_version: unsafe extern "C" fn() -> *const c_char,
    /// `fmi2SetDebugLogging`.
    pub set_debug_logging:
        unsafe extern "C" fn(fmi2Component, fmi2Boolean, usize, *const fmi2String) -> fmi2Status,
    /// `fmi2Instantiate`.
    pub instantiate: unsafe extern "C" fn(
        fmi2String,
        fmi2Type,
        fmi2String,
        fmi2String,
        *const fmi2CallbackFunctions,
        fmi2Boolean,
        fmi2Boolean,
    ) -> fmi2Component,
    /// `fmi2FreeInstance`.
    pub free_instance: unsafe extern "C" fn(fmi2Component),
    /// `fmi2SetupExperiment`.
    pub setup_experiment: unsafe extern "C" fn(
        fmi2Component,
        fmi2Boolean,
        fmi2Real,
        fmi2Real,
        fmi2Boolean,
        fmi2Real,
    ) -> fmi2Status,
    /// `fmi2EnterInitializationMode`.
    pub enter_initialization_mode: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    /// `fmi2ExitInitializationMode`.
    pub exit_initialization_mode: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    /// `fmi2Terminate`.
    pub terminate: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    /// `fmi2Reset`.
    pub reset: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    /// `fmi2GetReal`.
    pub get_real:
        unsafe extern "C" fn(fmi2Component, *const u32, usize, *mut fmi2Real) -> fmi2Status,
    /// `fmi2GetInteger`.
    pub get_integer:
        unsafe extern "C" fn(fmi2Component, *const u32, usize, *mut fmi2Integer) -> fmi2Status,
    /// `fmi2GetBoolean`.
    pub get_boolean:
        unsafe extern "C" fn(fmi2Component, *const u32, usize, *mut fmi2Boolean) -> fmi2Status,
    /// `fmi2GetString`.
    pub get_string:
        unsafe extern "C" fn(fmi2Component, *const u32, usize, *mut fmi2String) -> fmi2Status,
    /// `fmi2SetReal`.
    pub set_real:
        unsafe extern "C" fn(fmi2Component, *const u32, usize, *const fmi2Real) -> fmi2Status,
    /// `fmi2SetInteger`.
    pub set_integer:
        unsafe extern "C" fn(fmi2Component, *const u32, usize, *const fmi2Integer) -> fmi2Status,
    /// `fmi2SetBoolean`.
    pub set_boolean:
        unsafe extern "C" fn(fmi2Component, *const u32, usize, *const fmi2Boolean) -> fmi2Status,
    /// `fmi2SetString`.
    pub set_string:
        unsafe extern "C" fn(fmi2Component, *const u32, usize, *const fmi2String) -> fmi2Status,
    /// `fmi2GetFMUstate`.
    pub get_fmu_state: unsafe extern "C" fn(fmi2Component, *mut fmi2FMUstate) -> fmi2Status,
    /// `fmi2SetFMUstate`.
    pub set_fmu_state: unsafe extern "C" fn(fmi2Component, fmi2FMUstate) -> fmi2Status,
    /// `fmi2FreeFMUstate`.
    pub free_fmu_state: unsafe extern "C" fn(fmi2Component, *mut fmi2FMUstate) -> fmi2Status,
    /// `fmi2SerializedFMUstateSize`.
    pub serialized_fmu_state_size:
        unsafe extern "C" fn(fmi2Component, fmi2FMUstate, *mut usize) -> fmi2Status,
    /// `fmi2SerializeFMUstate`.
    pub serialize_fmu_state:
        unsafe extern "C" fn(fmi2Component, fmi2FMUstate, *mut fmi2Byte, usize) -> fmi2Status,
    /// `fmi2DeserializeFMUstate`.
    pub deserialize_fmu_state: unsafe extern "C" fn(
        fmi2Component,
        *const fmi2Byte,
        usize,
        *mut fmi2FMUstate,
    ) -> fmi2Status,
    /// `fmi2GetDirectionalDerivative`.
    pub get_directional_derivative: unsafe extern "C" fn(
        fmi2Component,
        *const u32,
        usize,
        *const u32,
        usize,
        *const fmi2Real,
        *mut fmi2Real,
    ) -> fmi2Status,
    /// `fmi2SetRealInputDerivatives`.
    pub set_real_input_derivatives: unsafe extern "C" fn(
        fmi2Component,
        *const u32,
        usize,
        *const fmi2Integer,
        *const fmi2Real,
    ) -> fmi2Status,
    /// `fmi2GetRealOutputDerivatives`.
    pub get_real_output_derivatives: unsafe extern "C" fn(
        fmi2Component,
        *const u32,
        usize,
        *const fmi2Integer,
        *mut fmi2Real,
    ) -> fmi2Status,
    /// `fmi2DoStep`.
    pub do_step: unsafe extern "C" fn(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean) -> fmi2Status,
    /// `fmi2CancelStep`.
    pub cancel_step: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    /// `fmi2GetStatus`.
    pub get_status:
        unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2Status) -> fmi2Status,
    /// `fmi2GetRealStatus`.
    pub get_real_status:
        unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2Real) -> fmi2Status,
    /// `fmi2GetIntegerStatus`.
    pub get_integer_status:
        unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2Integer) -> fmi2Status,
    /// `fmi2GetBooleanStatus`.
    pub get_boolean_status:
        unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2Boolean) -> fmi2Status,
    /// `fmi2GetStringStatus`.
    pub get_string_status:
        unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2String) -> fmi2Status,
}

/// `fmi2_api!(crate)`: the entry points of an FMU crate linked into the test binary
/// (`fmi_slave::fmi2_api!(my_fmu)`).
#[macro_export]
macro_rules! fmi2_api {
    ($c:ident) => {
        $crate::Fmi2Api {
            get_types_platform: $c::fmi2GetTypesPlatform,
            get_version: $c::fmi2GetVersion,
            set_debug_logging: $c::fmi2SetDebugLogging,
            instantiate: $c::fmi2Instantiate,
            free_instance: $c::fmi2FreeInstance,
            setup_experiment: $c::fmi2SetupExperiment,
            enter_initialization_mode: $c::fmi2EnterInitializationMode,
            exit_initialization_mode: $c::fmi2ExitInitializationMode,
            terminate: $c::fmi2Terminate,
            reset: $c::fmi2Reset,
            get_real: $c::fmi2GetReal,
            get_integer: $c::fmi2GetInteger,
            get_boolean: $c::fmi2GetBoolean,
            get_string: $c::fmi2GetString,
            set_real: $c::fmi2SetReal,
            set_integer: $c::fmi2SetInteger,
            set_boolean: $c::fmi2SetBoolean,
            set_string: $c::fmi2SetString,
            get_fmu_state: $c::fmi2GetFMUstate,
            set_fmu_state: $c::fmi2SetFMUstate,
            free_fmu_state: $c::fmi2FreeFMUstate,
            serialized_fmu_state_size: $c::fmi2SerializedFMUstateSize,
            serialize_fmu_state: $c::fmi2SerializeFMUstate,
            deserialize_fmu_state: $c::fmi2DeSerializeFMUstate,
            get_directional_derivative: $c::fmi2GetDirectionalDerivative,
            set_real_input_derivatives: $c::fmi2SetRealInputDerivatives,
            get_real_output_derivatives: $c::fmi2GetRealOutputDerivatives,
            do_step: $c::fmi2DoStep,
            cancel_step: $c::fmi2CancelStep,
            get_status: $c::fmi2GetStatus,
            get_real_status: $c::fmi2GetRealStatus,
            get_integer_status: $c::fmi2GetIntegerStatus,
            get_boolean_status: $c::fmi2GetBooleanStatus,
            get_string_status: $c::fmi2GetStringStatus,
        }
    };
}

/// fmi2OK.
pub const OK: fmi2Status = fmi2Status_fmi2OK;
/// fmi2Warning.
pub const WARNING: fmi2Status = fmi2Status_fmi2Warning;
/// fmi2Error.
pub const ERROR: fmi2Status = fmi2Status_fmi2Error;

/// What a `Prepare` hook keeps alive for one instance (a peer the FMU talks to, such as a
/// DCP slave process); dropped after the instance is freed.
pub type Peer = Box<dyn std::any::Any + Send>;

/// Called right after fmi2Instantiate and after every fmi2Reset that returned OK (which puts
/// the parameters back at their start values), for an FMU that needs more than its entry
/// points: RigProxy needs a DCP slave to talk to, and its rig_* parameters pointing at it.
/// The slot is empty at the first call and keeps what the hook put there.
pub type Prepare = fn(&Instance, &mut Option<Peer>);

/// One instance with its own log sink. Frees itself on drop.
pub struct Instance {
    /// The FMU's entry points.
    pub api: Fmi2Api,
    /// The fmi2Component.
    pub c: fmi2Component,
    /// The instance's messages.
    pub log: Box<LogSink>,
    _callbacks: Box<fmi2CallbackFunctions>,
    /// The instance name.
    pub name: String,
    prepare: Option<Prepare>,
    // declared after `c`'s owner fields; Drop frees the instance before this is dropped
    peer: Mutex<Option<Peer>>,
}

// SAFETY: the instance is used from one thread at a time (moved, never shared), which FMI 2.0
// allows; the log sink behind the environment pointer is a Mutex.
unsafe impl Send for Instance {}

impl Instance {
    /// Instantiates as Co-Simulation with the given guid; None if the FMU returned NULL
    /// (the sink then holds its reason).
    pub fn try_new(
        api: Fmi2Api,
        name: &str,
        guid: &str,
        logging_on: bool,
    ) -> (Option<Self>, Box<LogSink>) {
        Self::try_new_as(api, name, guid, logging_on, fmi2Type_fmi2CoSimulation)
    }

    /// As [`try_new`](Self::try_new), instantiated as `fmu_type` (fmi2ModelExchange or
    /// fmi2CoSimulation).
    pub fn try_new_as(
        api: Fmi2Api,
        name: &str,
        guid: &str,
        logging_on: bool,
        fmu_type: fmi2Type,
    ) -> (Option<Self>, Box<LogSink>) {
        let log = LogSink::new();
        let callbacks = Box::new(callbacks(&log));
        let cname = CString::new(name).unwrap();
        let cguid = CString::new(guid).unwrap();
        // SAFETY: valid strings and callbacks that outlive the instance (owned by Instance).
        let c = unsafe {
            (api.instantiate)(
                cname.as_ptr(),
                fmu_type,
                cguid.as_ptr(),
                c"file:///tmp".as_ptr(),
                &*callbacks,
                0,
                logging_on as i32,
            )
        };
        if c.is_null() {
            return (None, log);
        }
        (
            Some(Instance {
                api,
                c,
                log,
                _callbacks: callbacks,
                name: name.into(),
                prepare: None,
                peer: Mutex::new(None),
            }),
            LogSink::new(),
        )
    }

    /// A new instance (logging off) of the FMU with `guid`; panics with the FMU's messages if
    /// fmi2Instantiate returns NULL.
    pub fn new(api: Fmi2Api, name: &str, guid: &str) -> Self {
        let (s, log) = Self::try_new(api, name, guid, false);
        s.unwrap_or_else(|| panic!("fmi2Instantiate returned NULL:\n{}", log.dump()))
    }

    /// fmi2SetupExperiment at `start`, no tolerance, no stop time.
    pub fn setup(&self, start: f64) -> fmi2Status {
        // SAFETY: `self.c` is a live instance of `self.api` (freed only in Drop); every pointer passed points to a value or buffer of the length given.
        unsafe { (self.api.setup_experiment)(self.c, 0, 0.0, start, 0, 0.0) }
    }
    /// fmi2EnterInitializationMode.
    pub fn enter_init(&self) -> fmi2Status {
        // SAFETY: `self.c` is a live instance of `self.api` (freed only in Drop); every pointer passed points to a value or buffer of the length given.
        unsafe { (self.api.enter_initialization_mode)(self.c) }
    }
    /// fmi2ExitInitializationMode.
    pub fn exit_init(&self) -> fmi2Status {
        // SAFETY: `self.c` is a live instance of `self.api` (freed only in Drop); every pointer passed points to a value or buffer of the length given.
        unsafe { (self.api.exit_initialization_mode)(self.c) }
    }
    /// setup(0), enter and exit initialisation, asserting OK.
    pub fn initialize(&self) {
        assert_eq!(self.setup(0.0), OK, "{}", self.log.dump());
        assert_eq!(self.enter_init(), OK, "{}", self.log.dump());
        assert_eq!(self.exit_init(), OK, "{}", self.log.dump());
    }
    /// fmi2SetReal of one value.
    pub fn set_real(&self, vr: u32, x: f64) -> fmi2Status {
        // SAFETY: `self.c` is a live instance of `self.api` (freed only in Drop); every pointer passed points to a value or buffer of the length given.
        unsafe { (self.api.set_real)(self.c, &vr, 1, &x) }
    }
    /// fmi2SetInteger of one value.
    pub fn set_integer(&self, vr: u32, x: i32) -> fmi2Status {
        // SAFETY: `self.c` is a live instance of `self.api` (freed only in Drop); every pointer passed points to a value or buffer of the length given.
        unsafe { (self.api.set_integer)(self.c, &vr, 1, &x) }
    }
    /// fmi2GetReal of one value, or the status it returned.
    pub fn get_real(&self, vr: u32) -> Result<f64, fmi2Status> {
        let mut x = f64::NAN;
        // SAFETY: `self.c` is a live instance of `self.api` (freed only in Drop); every pointer passed points to a value or buffer of the length given.
        match unsafe { (self.api.get_real)(self.c, &vr, 1, &mut x) } {
            OK => Ok(x),
            s => Err(s),
        }
    }
    /// fmi2GetReal of several values (panics unless OK).
    pub fn get_reals(&self, vrs: &[u32]) -> Vec<f64> {
        let mut out = vec![f64::NAN; vrs.len()];
        // SAFETY: `self.c` is a live instance of `self.api` (freed only in Drop); every pointer passed points to a value or buffer of the length given.
        let s = unsafe { (self.api.get_real)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        assert_eq!(s, OK, "{}", self.log.dump());
        out
    }
    /// fmi2GetBoolean of one value, or the status it returned.
    pub fn get_boolean(&self, vr: u32) -> Result<bool, fmi2Status> {
        let mut x = 0;
        // SAFETY: `self.c` is a live instance of `self.api` (freed only in Drop); every pointer passed points to a value or buffer of the length given.
        match unsafe { (self.api.get_boolean)(self.c, &vr, 1, &mut x) } {
            OK => Ok(x != 0),
            s => Err(s),
        }
    }
    /// fmi2GetInteger of one value, or the status it returned.
    pub fn get_integer(&self, vr: u32) -> Result<i32, fmi2Status> {
        let mut x = 0;
        // SAFETY: `self.c` is a live instance of `self.api` (freed only in Drop); every pointer passed points to a value or buffer of the length given.
        match unsafe { (self.api.get_integer)(self.c, &vr, 1, &mut x) } {
            OK => Ok(x),
            s => Err(s),
        }
    }
    /// fmi2SetBoolean of one value.
    pub fn set_boolean(&self, vr: u32, x: bool) -> fmi2Status {
        let x = x as fmi2Boolean;
        // SAFETY: `self.c` is a live instance of `self.api` (freed only in Drop); every pointer passed points to a value or buffer of the length given.
        unsafe { (self.api.set_boolean)(self.c, &vr, 1, &x) }
    }
    /// fmi2Terminate.
    pub fn terminate(&self) -> fmi2Status {
        // SAFETY: `self.c` is a live instance of `self.api` (freed only in Drop); every pointer passed points to a value or buffer of the length given.
        unsafe { (self.api.terminate)(self.c) }
    }
    /// Runs `prepare` now and after every successful `reset` (see [`Prepare`]).
    pub fn prepared_with(mut self, prepare: Prepare) -> Self {
        self.prepare = Some(prepare);
        self.run_prepare();
        self
    }

    fn run_prepare(&self) {
        if let Some(p) = self.prepare {
            let mut peer = self.peer.lock().unwrap_or_else(|e| e.into_inner());
            p(self, &mut peer);
        }
    }

    /// fmi2Reset; the `prepare` hook runs again when it returns OK.
    pub fn reset(&self) -> fmi2Status {
        // SAFETY: `self.c` is a live instance of `self.api` (freed only in Drop); every pointer passed points to a value or buffer of the length given.
        let st = unsafe { (self.api.reset)(self.c) };
        if st == OK {
            self.run_prepare();
        }
        st
    }
    /// fmi2GetFMUstate into a new state (NULL slot).
    pub fn get_state(&self) -> Result<fmi2FMUstate, fmi2Status> {
        let mut st: fmi2FMUstate = std::ptr::null_mut();
        // SAFETY: `self.c` is a live instance of `self.api` (freed only in Drop); every pointer passed points to a value or buffer of the length given.
        match unsafe { (self.api.get_fmu_state)(self.c, &mut st) } {
            OK => Ok(st),
            s => Err(s),
        }
    }
    // The state pointer is opaque to the caller and checked by the FMU (junk is legitimate
    // test input), so these wrappers stay safe to call.
    /// fmi2SetFMUstate.
    #[allow(clippy::not_unsafe_ptr_arg_deref)]
    pub fn set_state(&self, st: fmi2FMUstate) -> fmi2Status {
        // SAFETY: `self.c` is a live instance of `self.api` (freed only in Drop); every pointer passed points to a value or buffer of the length given.
        unsafe { (self.api.set_fmu_state)(self.c, st) }
    }
    // The state pointer is opaque to the caller and checked by the FMU (junk is legitimate
    // test input), so these wrappers stay safe to call.
    /// fmi2FreeFMUstate.
    #[allow(clippy::not_unsafe_ptr_arg_deref)]
    pub fn free_state(&self, st: &mut fmi2FMUstate) -> fmi2Status {
        // SAFETY: `self.c` is a live instance of `self.api` (freed only in Drop); every pointer passed points to a value or buffer of the length given.
        unsafe { (self.api.free_fmu_state)(self.c, st) }
    }
    /// fmi2SerializedFMUstateSize + fmi2SerializeFMUstate, asserting OK.
    // The state pointer is opaque to the caller and checked by the FMU (junk is legitimate
    // test input), so these wrappers stay safe to call.
    #[allow(clippy::not_unsafe_ptr_arg_deref)]
    pub fn serialize(&self, st: fmi2FMUstate) -> Vec<u8> {
        let mut size = 0;
        // SAFETY: `self.c` is a live instance of `self.api` (freed only in Drop); every pointer passed points to a value or buffer of the length given.
        let r = unsafe { (self.api.serialized_fmu_state_size)(self.c, st, &mut size) };
        assert_eq!(r, OK, "{}", self.log.dump());
        let mut bytes = vec![0u8; size];
        // SAFETY: `self.c` is a live instance of `self.api` (freed only in Drop); every pointer passed points to a value or buffer of the length given.
        let r = unsafe {
            (self.api.serialize_fmu_state)(self.c, st, bytes.as_mut_ptr() as *mut fmi2Byte, size)
        };
        assert_eq!(r, OK, "{}", self.log.dump());
        bytes
    }
    /// fmi2DeSerializeFMUstate into `*st` (NULL: a new state).
    pub fn deserialize(&self, bytes: &[u8], st: &mut fmi2FMUstate) -> fmi2Status {
        // SAFETY: `self.c` is a live instance of `self.api` (freed only in Drop); every pointer passed points to a value or buffer of the length given.
        unsafe {
            (self.api.deserialize_fmu_state)(
                self.c,
                bytes.as_ptr() as *const fmi2Byte,
                bytes.len(),
                st,
            )
        }
    }
    /// fmi2DoStep from `t` by `h` (noSetFMUStatePriorToCurrentPoint true).
    pub fn do_step(&self, t: f64, h: f64) -> fmi2Status {
        // SAFETY: `self.c` is a live instance of `self.api` (freed only in Drop); every pointer passed points to a value or buffer of the length given.
        unsafe { (self.api.do_step)(self.c, t, h, 1) }
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        // SAFETY: c came from instantiate and is freed once.
        unsafe { (self.api.free_instance)(self.c) };
    }
}

/// Asserts that a call returned fmi2Error and logged, in `logStatusError` through a "%s"
/// format and under the instance's name, a message containing every needle.
#[track_caller]
pub fn assert_error_logged(s: &Instance, status: fmi2Status, needles: &[&str]) {
    assert_eq!(status, ERROR, "expected fmi2Error; log:\n{}", s.log.dump());
    let e = s
        .log
        .find(needles)
        .unwrap_or_else(|| panic!("no log message with {needles:?}; log:\n{}", s.log.dump()));
    assert_eq!(e.status, fmi2Status_fmi2Error);
    assert_eq!(e.category, "logStatusError");
    assert_eq!(
        e.format, "%s",
        "the message must be passed as the argument of a %s format"
    );
    assert_eq!(e.instance, s.name);
}

/// Runs `f` on another thread and panics if it does not answer within `secs` seconds: a
/// call that never returns fails the test instead of hanging it.
pub fn within<T: Send + 'static>(
    secs: u64,
    what: &str,
    f: impl FnOnce() -> T + Send + 'static,
) -> T {
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(f());
    });
    rx.recv_timeout(std::time::Duration::from_secs(secs))
        .unwrap_or_else(|_| panic!("{what}: no answer within {secs} s"))
}
