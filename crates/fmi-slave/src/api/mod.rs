//! The body of every fmi2 Co-Simulation entry point, generic over the model. `export_fmi2!`
//! (export.rs) wraps each in a `#[no_mangle] extern "C"` function of the FMU's cdylib.
//!
//! Every state-dependent function goes through `call`: it checks the component pointer,
//! traces the call, checks the state table, catches panics (a panic becomes fmi2Error with a
//! log message and the instance goes to the error state, never crossing the C boundary), and
//! logs a failure as "<function>: <reason>". The per-function code is only what differs:
//! turning its C arguments into slices (each `unsafe` block says why that is sound) and the
//! instance method it calls. The typed get/set paths are written once (`get`, `set`), generic
//! over `value_type::FmiType`.

use crate::description::ModelDescription;
use crate::instance::{CallResult, Fault, Instance};
use crate::logger::{CATEGORY_ERROR, Level, Logger};
use crate::model::{FmuModel, StepOutcome};
use crate::state_machine::{Call, MachineState};
use crate::sys::*;
use std::ffi::{CStr, CString, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind};

mod fmu_state;
pub mod model_exchange;
mod status_kind;
mod values;

pub use fmu_state::{
    deserialize_fmu_state, free_fmu_state, get_fmu_state, serialize_fmu_state,
    serialized_fmu_state_size, set_fmu_state,
};
pub use status_kind::{get_status, status};
pub use values::{decode, get, set};

/// What differs between the interfaces the layer serves in the one dispatch path (`call`): the
/// handle's magic, the state table, the state names and where an error leads. The entry points
/// of both versions share everything else (the checks, the panic guard, the logging, the FMU
/// state functions).
pub trait Interface: 'static {
    /// The state-dependent functions of this interface.
    type Call: Copy + PartialEq;
    /// The first word of a handle of this interface (an FMI 2.0 handle passed to an FMI 3.0
    /// function, or the reverse, is refused like any foreign pointer).
    const MAGIC: u64;
    /// The call of the six FMU state functions (refused when the model cannot rewind).
    const FMU_STATE: Self::Call;
    /// Where an error (not fatal) leaves the instance.
    const ERROR_STATE: MachineState;
    /// Whether `call` may be made in `machine`.
    fn allowed(call: Self::Call, machine: MachineState) -> bool;
    /// The standard's name of `machine` in this interface.
    fn state_name(machine: MachineState) -> &'static str;
    /// Why an instance made for Model Exchange (`model_exchange`) or Co-Simulation refuses
    /// `call`, a function of the other interface; None when the call is its own.
    fn refuses(_call: Self::Call, _model_exchange: bool) -> Option<&'static str> {
        None
    }
}

/// FMI 2.0 Co-Simulation: the table of `state_machine`.
pub struct Fmi2;

impl Interface for Fmi2 {
    type Call = Call;
    const MAGIC: u64 = 0x464c_5841_524d_494e; // "FLXARMIN"
    const FMU_STATE: Call = Call::FmuState;
    const ERROR_STATE: MachineState = MachineState::Error;
    fn allowed(call: Call, machine: MachineState) -> bool {
        call.is_allowed_in(machine)
    }
    fn state_name(machine: MachineState) -> &'static str {
        machine.name()
    }
    fn refuses(call: Call, model_exchange: bool) -> Option<&'static str> {
        use crate::state_machine::Which;
        match (call.interface(), model_exchange) {
            (Which::CoSimulation, true) => Some(
                "a Co-Simulation function, and this instance was instantiated for Model Exchange",
            ),
            (Which::ModelExchange, false) => Some(
                "a Model Exchange function, and this instance was instantiated for Co-Simulation",
            ),
            _ => None,
        }
    }
}

/// What fmi2Component and fmi3Instance point to.
#[repr(C)]
pub struct Component<M: FmuModel> {
    magic: u64,
    guid: &'static str,
    /// The instance the importer's calls act on.
    pub instance: Instance<M>,
}

impl<M: FmuModel> Component<M> {
    /// A handle of interface `I` for `instance`, boxed: what the importer gets.
    pub(crate) fn into_handle<I: Interface>(instance: Instance<M>) -> *mut std::ffi::c_void {
        Box::into_raw(Box::new(Component {
            magic: I::MAGIC,
            guid: M::DESCRIPTION.guid,
            instance,
        })) as *mut std::ffi::c_void
    }
}

const OK: fmi2Status = fmi2Status_fmi2OK;
const WARNING: fmi2Status = fmi2Status_fmi2Warning;
const DISCARD: fmi2Status = fmi2Status_fmi2Discard;
const ERROR: fmi2Status = fmi2Status_fmi2Error;
const FATAL: fmi2Status = fmi2Status_fmi2Fatal;

pub(crate) fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        s.to_string()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic payload".into()
    }
}

/// Resolves the handle, or None for NULL or a pointer that is not one of ours of interface `I`.
///
/// # Safety
/// `c` must be NULL or a handle returned by an instantiate function of this layer for `M` and
/// not yet freed.
unsafe fn component<'a, M: FmuModel, I: Interface>(
    c: *mut std::ffi::c_void,
) -> Option<&'a mut Component<M>> {
    if c.is_null() {
        return None;
    }
    // SAFETY: per the contract `c` points to at least a Component (repr(C), the magic first);
    // only that first word is read before the magic says the rest is one of ours.
    if unsafe { (c as *const u64).read_unaligned() } != I::MAGIC {
        return None;
    }
    // SAFETY: the magic matched: `c` is a live Component of some FMU of this layer, and the
    // guid sits at the same offset for every model type (repr(C)); it is read through the raw
    // pointer, no reference is made before it says the type is `M`.
    let guid = unsafe { (*(c as *const Component<M>)).guid };
    if guid != M::DESCRIPTION.guid {
        return None;
    }
    // SAFETY: magic and guid matched: `c` is a live Component<M>, used by one thread at a time.
    Some(unsafe { &mut *(c as *mut Component<M>) })
}

/// The one place that every state-dependent entry point goes through: resolves the handle,
/// traces the call (`logCalls`), checks the state table of interface `I` for `allowed`, runs
/// `f` with panic protection, and turns a fault or a panic into a logged error (or fatal) with
/// the state transition the standard prescribes. FMI 2.0 and 3.0 share the status codes (OK 0,
/// Warning 1, Discard 2, Error 3, Fatal 4; a unit test checks them).
///
/// # Safety
/// As for `component`.
pub(crate) unsafe fn call<M: FmuModel, I: Interface>(
    c: *mut std::ffi::c_void,
    function: &str,
    allowed: I::Call,
    f: impl FnOnce(&mut Instance<M>) -> CallResult<fmi2Status>,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    let Some(comp) = (unsafe { component::<M, I>(c) }) else {
        return ERROR;
    };
    let inst = &mut comp.instance;
    if inst.machine == MachineState::Fatal {
        return FATAL;
    }
    let result = catch_unwind(AssertUnwindSafe(|| {
        if let Some(why) = I::refuses(allowed, inst.model_exchange) {
            return Err(Fault::error(why));
        }
        if !I::allowed(allowed, inst.machine) {
            return Err(Fault::error(format!(
                "illegal call sequence (called in state {})",
                I::state_name(inst.machine)
            )));
        }
        if allowed == I::FMU_STATE && !M::CAN_GET_AND_SET_FMU_STATE {
            return Err(Fault::error(format!(
                "{} declares canGetAndSetFMUstate=\"false\"",
                M::DESCRIPTION.model_identifier
            )));
        }
        f(inst)
    }));
    let status = match result {
        Ok(Ok(status)) => status,
        Ok(Err(fault)) => {
            inst.fail(function, &fault, I::ERROR_STATE);
            if fault.fatal { FATAL } else { ERROR }
        }
        Err(panic) => {
            let fault = Fault::error(format!(
                "internal error (panic): {}",
                panic_message(&*panic)
            ));
            inst.fail(function, &fault, I::ERROR_STATE);
            ERROR
        }
    };
    // the call trace says what the call returned, after it (never "OK" before a failure)
    inst.trace(function, outcome(status));
    status
}

/// The log level of a returned status (Discard, an unusable state, logs as a warning).
fn outcome(status: fmi2Status) -> Level {
    match status {
        OK => Level::Ok,
        ERROR => Level::Error,
        FATAL => Level::Fatal,
        _ => Level::Warning,
    }
}

/// A slice from a C array, or a fault naming the argument when it is NULL with n > 0.
///
/// # Safety
/// `ptr` must be NULL or point to `n` valid elements.
pub(crate) unsafe fn slice<'a, T>(ptr: *const T, n: usize, what: &str) -> CallResult<&'a [T]> {
    if n == 0 {
        return Ok(&[]);
    }
    if ptr.is_null() {
        return Err(Fault::error(format!("{what} is NULL with {n} elements")));
    }
    // SAFETY: non-null and, per the FMI contract, n elements long.
    Ok(unsafe { std::slice::from_raw_parts(ptr, n) })
}

/// # Safety
/// As for `slice`, writable.
pub(crate) unsafe fn slice_mut<'a, T>(
    ptr: *mut T,
    n: usize,
    what: &str,
) -> CallResult<&'a mut [T]> {
    if n == 0 {
        return Ok(&mut []);
    }
    if ptr.is_null() {
        return Err(Fault::error(format!("{what} is NULL with {n} elements")));
    }
    // SAFETY: non-null and, per the FMI contract, n writable elements.
    Ok(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
}

/// # Safety
/// `p` must be NULL or a NUL-terminated string.
pub(crate) unsafe fn c_str<'a>(p: *const c_char) -> Option<&'a str> {
    if p.is_null() {
        return None;
    }
    // SAFETY: non-null NUL-terminated string per the FMI contract.
    unsafe { CStr::from_ptr(p) }.to_str().ok()
}

/// The status of a completed step (Model Exchange: of a completed integrator step, whose
/// request to terminate travels in its flag, so it is OK there).
fn ok_or_warning(outcome: StepOutcome) -> fmi2Status {
    match outcome {
        StepOutcome::Ok | StepOutcome::Terminate => OK,
        StepOutcome::Warning => WARNING,
    }
}

/// fmi2DoStep's status: a model that ends the simulation makes it fmi2Discard, with
/// fmi2Terminated true (`status_kind`).
fn step_status(outcome: StepOutcome) -> fmi2Status {
    match outcome {
        StepOutcome::Terminate => DISCARD,
        other => ok_or_warning(other),
    }
}

/// fmi2GetTypesPlatform: "default".
pub fn types_platform() -> *const c_char {
    c"default".as_ptr()
}

/// fmi2GetVersion: "2.0".
pub fn version() -> *const c_char {
    c"2.0".as_ptr()
}

/// # Safety
/// FMI 2.0 fmi2Instantiate contract.
pub unsafe fn instantiate<M: FmuModel>(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    guid: fmi2String,
    _resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    let result = catch_unwind(AssertUnwindSafe(|| {
        if functions.is_null() {
            return std::ptr::null_mut();
        }
        // SAFETY: non-null, points to the importer's callback struct; we copy what we need.
        let functions = unsafe { &*functions };
        if functions.logger.is_none() {
            return std::ptr::null_mut();
        }
        let desc: &ModelDescription = &M::DESCRIPTION;
        // SAFETY: NUL-terminated strings per the FMI contract (or NULL, handled).
        let name = unsafe { c_str(instance_name) }.unwrap_or("");
        let logger = Logger::new(
            functions.logger,
            functions.componentEnvironment,
            CString::new(if name.is_empty() { "?" } else { name }).unwrap_or_default(),
            desc.log_categories,
            logging_on != 0,
        );
        let reject = |msg: String| {
            logger.log(
                Level::Error,
                CATEGORY_ERROR,
                &format!("fmi2Instantiate: {msg}"),
            );
            std::ptr::null_mut()
        };
        if name.is_empty() {
            return reject("instanceName is NULL or empty".into());
        }
        let model_exchange = match fmu_type {
            t if t == fmi2Type_fmi2CoSimulation => false,
            t if t == fmi2Type_fmi2ModelExchange && desc.model_exchange => true,
            t if t == fmi2Type_fmi2ModelExchange => {
                return reject(format!(
                    "fmuType fmi2ModelExchange is not supported: {} provides Co-Simulation only",
                    desc.model_identifier
                ));
            }
            other => {
                return reject(format!(
                    "fmuType {other} is neither fmi2ModelExchange (0) nor fmi2CoSimulation (1)"
                ));
            }
        };
        // SAFETY: as above.
        match unsafe { c_str(guid) } {
            Some(g) if g == desc.guid => {}
            Some(g) => return reject(format!("wrong guid {g}, this FMU is {}", desc.guid)),
            None => return reject("fmuGUID is NULL".into()),
        }
        match Instance::<M>::new(logger) {
            Ok(mut instance) => {
                instance.model_exchange = model_exchange;
                Component::into_handle::<Fmi2>(instance)
            }
            Err(failed) => {
                let (logger, e) = *failed;
                logger.log(
                    Level::Error,
                    CATEGORY_ERROR,
                    &format!("fmi2Instantiate: {e}"),
                );
                std::ptr::null_mut()
            }
        }
    }));
    result.unwrap_or(std::ptr::null_mut())
}

/// fmi2FreeInstance / fmi3FreeInstance.
///
/// # Safety
/// `c` is NULL or a handle of interface `I` for `M`; it must not be used afterwards.
pub unsafe fn free_instance<M: FmuModel, I: Interface>(c: *mut std::ffi::c_void, function: &str) {
    // SAFETY: forwarded contract.
    if let Some(comp) = unsafe { component::<M, I>(c) } {
        comp.instance.trace(function, Level::Ok);
        comp.magic = 0;
        // SAFETY: the pointer came from Box::into_raw in `instantiate`.
        let boxed = unsafe { Box::from_raw(c as *mut Component<M>) };
        let _ = catch_unwind(AssertUnwindSafe(move || drop(boxed)));
    }
}

/// fmi2SetDebugLogging / fmi3SetDebugLogging (the same arguments; `on` as a bool).
///
/// # Safety
/// The standard's contract: `c` NULL or ours, `categories` NULL or `n` NUL-terminated strings.
pub unsafe fn set_debug_logging<M: FmuModel, I: Interface>(
    c: *mut std::ffi::c_void,
    function: &str,
    allowed: I::Call,
    on: bool,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    let f = |inst: &mut Instance<M>| {
        // SAFETY: `categories` holds `n` pointers per the contract (NULL checked in `slice`).
        let cats = unsafe { slice(categories, n, "categories")? };
        let names = cats
            .iter()
            .map(|&p| {
                // SAFETY: each entry is NULL or a NUL-terminated string per the contract.
                unsafe { c_str(p) }
                    .map(str::to_string)
                    .ok_or_else(|| Fault::error("a category name is NULL or not UTF-8"))
            })
            .collect::<CallResult<Vec<_>>>()?;
        inst.logger.set_debug_logging(on, &names)?;
        Ok(OK)
    };
    // SAFETY: `c` is NULL or ours per the contract.
    unsafe { call::<M, I>(c, function, allowed, f) }
}

/// # Safety
/// FMI 2.0 contract: `c` NULL or ours.
pub unsafe fn setup_experiment<M: FmuModel>(
    c: fmi2Component,
    tolerance_defined: fmi2Boolean,
    tolerance: fmi2Real,
    start: fmi2Real,
    stop_defined: fmi2Boolean,
    stop: fmi2Real,
) -> fmi2Status {
    let f = |inst: &mut Instance<M>| {
        inst.setup_experiment(
            (tolerance_defined != 0).then_some(tolerance),
            start,
            (stop_defined != 0).then_some(stop),
        )?;
        Ok(OK)
    };
    // SAFETY: `c` is NULL or ours per the contract.
    unsafe { call::<M, Fmi2>(c, "fmi2SetupExperiment", Call::SetupExperiment, f) }
}

/// # Safety
/// FMI 2.0 contract: `c` NULL or ours.
pub unsafe fn enter_initialization_mode<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    let f = |inst: &mut Instance<M>| inst.enter_initialization_mode().map(|_| OK);
    // SAFETY: `c` is NULL or ours per the contract.
    unsafe {
        call::<M, Fmi2>(
            c,
            "fmi2EnterInitializationMode",
            Call::EnterInitializationMode,
            f,
        )
    }
}

/// # Safety
/// FMI 2.0 contract: `c` NULL or ours.
pub unsafe fn exit_initialization_mode<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    let f = |inst: &mut Instance<M>| inst.exit_initialization_mode().map(|_| OK);
    // SAFETY: `c` is NULL or ours per the contract.
    unsafe {
        call::<M, Fmi2>(
            c,
            "fmi2ExitInitializationMode",
            Call::ExitInitializationMode,
            f,
        )
    }
}

/// fmi2Terminate / fmi3Terminate.
///
/// # Safety
/// The standard's contract: `c` NULL or ours.
pub unsafe fn terminate<M: FmuModel, I: Interface>(
    c: *mut std::ffi::c_void,
    function: &str,
    allowed: I::Call,
) -> fmi2Status {
    let f = |inst: &mut Instance<M>| inst.terminate().map(|_| OK);
    // SAFETY: `c` is NULL or ours per the contract.
    unsafe { call::<M, I>(c, function, allowed, f) }
}

/// fmi2Reset / fmi3Reset.
///
/// # Safety
/// The standard's contract: `c` NULL or ours.
pub unsafe fn reset<M: FmuModel, I: Interface>(
    c: *mut std::ffi::c_void,
    function: &str,
    allowed: I::Call,
) -> fmi2Status {
    let f = |inst: &mut Instance<M>| inst.reset().map(|_| OK);
    // SAFETY: `c` is NULL or ours per the contract.
    unsafe { call::<M, I>(c, function, allowed, f) }
}

/// An entry point whose capability this layer does not provide: legal-state check, then an
/// error with the reason.
///
/// # Safety
/// `c` NULL or ours.
pub unsafe fn unsupported<M: FmuModel, I: Interface>(
    c: *mut std::ffi::c_void,
    function: &str,
    allowed: I::Call,
    reason: &'static str,
) -> fmi2Status {
    let f = |_: &mut Instance<M>| Err(Fault::error(format!("not supported: {reason}")));
    // SAFETY: `c` is NULL or ours per the contract.
    unsafe { call::<M, I>(c, function, allowed, f) }
}

/// # Safety
/// FMI 2.0 contract: `c` NULL or ours.
pub unsafe fn do_step<M: FmuModel>(
    c: fmi2Component,
    t: fmi2Real,
    h: fmi2Real,
    _no_set_prior: fmi2Boolean,
) -> fmi2Status {
    let f = |inst: &mut Instance<M>| inst.do_step(t, h).map(step_status);
    // SAFETY: `c` is NULL or ours per the contract.
    unsafe { call::<M, Fmi2>(c, "fmi2DoStep", Call::DoStep, f) }
}
