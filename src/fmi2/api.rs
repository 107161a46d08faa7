//! The body of every fmi2 Co-Simulation entry point, generic over the model. `export_fmi2!`
//! (export.rs) wraps each in a `#[no_mangle] extern "C"` function of the FMU's cdylib.
//!
//! Every function: checks the component pointer, catches panics (a panic becomes fmi2Error
//! with a log message and the instance goes to the error state, never crossing the C
//! boundary), checks pointer arguments, and logs a failure as "<function>: <reason>".

use super::description::ModelDescription;
use super::fmu_state::{self, BoxedState, STATE_MAGIC};
use super::instance::{CallResult, Fault, Instance};
use super::logger::{CATEGORY_ERROR, Level, Logger};
use super::model::{Fmi2Model, StepOutcome};
use super::state_machine::{Call, MachineState};
use super::sys::*;
use std::ffi::{CStr, CString, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind};

const INSTANCE_MAGIC: u64 = 0x464c_5841_524d_494e; // "FLXARMIN"

/// What fmi2Component points to.
#[repr(C)]
pub struct Component<M: Fmi2Model> {
    magic: u64,
    guid: &'static str,
    pub instance: Instance<M>,
}

const OK: fmi2Status = fmi2Status_fmi2OK;
const WARNING: fmi2Status = fmi2Status_fmi2Warning;
const ERROR: fmi2Status = fmi2Status_fmi2Error;
const FATAL: fmi2Status = fmi2Status_fmi2Fatal;

fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        s.to_string()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic payload".into()
    }
}

/// Resolves the component pointer, or None for NULL or a pointer that is not one of ours.
///
/// # Safety
/// `c` must be NULL or a pointer returned by `instantiate::<M>` and not yet freed.
unsafe fn component<'a, M: Fmi2Model>(c: fmi2Component) -> Option<&'a mut Component<M>> {
    if c.is_null() {
        return None;
    }
    // SAFETY: per the contract above; the magic and guid guard against a component of another
    // FMU type or a freed one (best effort).
    let comp = unsafe { &mut *(c as *mut Component<M>) };
    (comp.magic == INSTANCE_MAGIC && comp.guid == M::DESCRIPTION.guid).then_some(comp)
}

/// Runs `f` on the instance behind `c` with panic protection and error reporting.
///
/// # Safety
/// As for `component`.
pub unsafe fn call<M: Fmi2Model>(
    c: fmi2Component,
    function: &str,
    f: impl FnOnce(&mut Instance<M>) -> CallResult<fmi2Status>,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    let Some(comp) = (unsafe { component::<M>(c) }) else {
        return ERROR;
    };
    let inst = &mut comp.instance;
    if inst.machine == MachineState::Fatal {
        return FATAL;
    }
    let result = catch_unwind(AssertUnwindSafe(|| {
        inst.trace(function, String::new);
        f(inst)
    }));
    match result {
        Ok(Ok(status)) => status,
        Ok(Err(fault)) => {
            inst.fail(function, &fault);
            if fault.fatal { FATAL } else { ERROR }
        }
        Err(panic) => {
            let fault = Fault::error(format!(
                "internal error (panic): {}",
                panic_message(&*panic)
            ));
            inst.fail(function, &fault);
            ERROR
        }
    }
}

/// A slice from a C array, or a fault naming the argument when it is NULL with n > 0.
///
/// # Safety
/// `ptr` must be NULL or point to `n` valid elements.
unsafe fn slice<'a, T>(ptr: *const T, n: usize, what: &str) -> CallResult<&'a [T]> {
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
unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize, what: &str) -> CallResult<&'a mut [T]> {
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
unsafe fn c_str<'a>(p: *const c_char) -> Option<&'a str> {
    if p.is_null() {
        return None;
    }
    // SAFETY: non-null NUL-terminated string per the FMI contract.
    unsafe { CStr::from_ptr(p) }.to_str().ok()
}

fn ok_or_warning(outcome: StepOutcome) -> fmi2Status {
    match outcome {
        StepOutcome::Ok => OK,
        StepOutcome::Warning => WARNING,
    }
}

pub fn types_platform() -> *const c_char {
    c"default".as_ptr()
}

pub fn version() -> *const c_char {
    c"2.0".as_ptr()
}

/// # Safety
/// FMI 2.0 fmi2Instantiate contract.
pub unsafe fn instantiate<M: Fmi2Model>(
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
        if fmu_type != fmi2Type_fmi2CoSimulation {
            return reject(format!(
                "fmuType {fmu_type} is not supported: {} provides Co-Simulation only",
                desc.model_identifier
            ));
        }
        // SAFETY: as above.
        match unsafe { c_str(guid) } {
            Some(g) if g == desc.guid => {}
            Some(g) => return reject(format!("wrong guid {g}, this FMU is {}", desc.guid)),
            None => return reject("fmuGUID is NULL".into()),
        }
        match Instance::<M>::new(logger) {
            Ok(instance) => {
                let comp = Box::new(Component {
                    magic: INSTANCE_MAGIC,
                    guid: desc.guid,
                    instance,
                });
                Box::into_raw(comp) as fmi2Component
            }
            Err((logger, e)) => {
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

/// # Safety
/// `c` is NULL or from `instantiate::<M>`; it must not be used afterwards.
pub unsafe fn free_instance<M: Fmi2Model>(c: fmi2Component) {
    // SAFETY: forwarded contract.
    if let Some(comp) = unsafe { component::<M>(c) } {
        comp.instance.trace("fmi2FreeInstance", String::new);
        comp.magic = 0;
        // SAFETY: the pointer came from Box::into_raw in `instantiate`.
        let boxed = unsafe { Box::from_raw(c as *mut Component<M>) };
        let _ = catch_unwind(AssertUnwindSafe(move || drop(boxed)));
    }
}

/// # Safety
/// FMI 2.0 contract for fmi2SetDebugLogging.
pub unsafe fn set_debug_logging<M: Fmi2Model>(
    c: fmi2Component,
    on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2SetDebugLogging", |inst| {
            inst.check_state(Call::SetDebugLogging)?;
            let cats = slice(categories, n, "categories")?;
            let names = cats
                .iter()
                .map(|&p| {
                    c_str(p)
                        .map(str::to_string)
                        .ok_or_else(|| Fault::error("a category name is NULL or not UTF-8"))
                })
                .collect::<CallResult<Vec<_>>>()?;
            inst.logger.set_debug_logging(on != 0, &names)?;
            Ok(OK)
        })
    }
}

/// # Safety
/// FMI 2.0 contract.
pub unsafe fn setup_experiment<M: Fmi2Model>(
    c: fmi2Component,
    tolerance_defined: fmi2Boolean,
    tolerance: fmi2Real,
    start: fmi2Real,
    stop_defined: fmi2Boolean,
    stop: fmi2Real,
) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2SetupExperiment", |inst| {
            inst.setup_experiment(
                (tolerance_defined != 0).then_some(tolerance),
                start,
                (stop_defined != 0).then_some(stop),
            )?;
            Ok(OK)
        })
    }
}

/// # Safety
/// FMI 2.0 contract.
pub unsafe fn enter_initialization_mode<M: Fmi2Model>(c: fmi2Component) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2EnterInitializationMode", |inst| {
            inst.enter_initialization_mode().map(|_| OK)
        })
    }
}

/// # Safety
/// FMI 2.0 contract.
pub unsafe fn exit_initialization_mode<M: Fmi2Model>(c: fmi2Component) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2ExitInitializationMode", |inst| {
            inst.exit_initialization_mode().map(|_| OK)
        })
    }
}

/// # Safety
/// FMI 2.0 contract.
pub unsafe fn terminate<M: Fmi2Model>(c: fmi2Component) -> fmi2Status {
    unsafe { call::<M>(c, "fmi2Terminate", |inst| inst.terminate().map(|_| OK)) }
}

/// # Safety
/// FMI 2.0 contract.
pub unsafe fn reset<M: Fmi2Model>(c: fmi2Component) -> fmi2Status {
    unsafe { call::<M>(c, "fmi2Reset", |inst| inst.reset().map(|_| OK)) }
}

/// # Safety
/// FMI 2.0 contract.
pub unsafe fn get_real<M: Fmi2Model>(
    c: fmi2Component,
    vr: *const u32,
    n: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2GetReal", |inst| {
            inst.get_real(slice(vr, n, "vr")?, slice_mut(value, n, "value")?)?;
            Ok(OK)
        })
    }
}

/// # Safety
/// FMI 2.0 contract.
pub unsafe fn get_integer<M: Fmi2Model>(
    c: fmi2Component,
    vr: *const u32,
    n: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2GetInteger", |inst| {
            inst.get_integer(slice(vr, n, "vr")?, slice_mut(value, n, "value")?)?;
            Ok(OK)
        })
    }
}

/// # Safety
/// FMI 2.0 contract.
pub unsafe fn get_boolean<M: Fmi2Model>(
    c: fmi2Component,
    vr: *const u32,
    n: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2GetBoolean", |inst| {
            let vrs = slice(vr, n, "vr")?;
            let out = slice_mut(value, n, "value")?;
            let mut tmp = vec![false; n];
            inst.get_boolean(vrs, &mut tmp)?;
            for (o, b) in out.iter_mut().zip(tmp) {
                *o = b as fmi2Boolean;
            }
            Ok(OK)
        })
    }
}

/// # Safety
/// FMI 2.0 contract. The returned strings stay valid until the next call on this instance.
pub unsafe fn get_string<M: Fmi2Model>(
    c: fmi2Component,
    vr: *const u32,
    n: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2GetString", |inst| {
            let vrs = slice(vr, n, "vr")?;
            let out = slice_mut(value, n, "value")?;
            let strings = inst.get_strings(vrs)?;
            inst.string_buffer = strings
                .into_iter()
                .map(|s| CString::new(s).unwrap_or_default())
                .collect();
            for (o, s) in out.iter_mut().zip(&inst.string_buffer) {
                *o = s.as_ptr();
            }
            Ok(OK)
        })
    }
}

/// # Safety
/// FMI 2.0 contract.
pub unsafe fn set_real<M: Fmi2Model>(
    c: fmi2Component,
    vr: *const u32,
    n: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2SetReal", |inst| {
            inst.set_real(slice(vr, n, "vr")?, slice(value, n, "value")?)?;
            Ok(OK)
        })
    }
}

/// # Safety
/// FMI 2.0 contract.
pub unsafe fn set_integer<M: Fmi2Model>(
    c: fmi2Component,
    vr: *const u32,
    n: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2SetInteger", |inst| {
            inst.set_integer(slice(vr, n, "vr")?, slice(value, n, "value")?)?;
            Ok(OK)
        })
    }
}

/// # Safety
/// FMI 2.0 contract.
pub unsafe fn set_boolean<M: Fmi2Model>(
    c: fmi2Component,
    vr: *const u32,
    n: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2SetBoolean", |inst| {
            let vals: Vec<bool> = slice(value, n, "value")?.iter().map(|&b| b != 0).collect();
            inst.set_boolean(slice(vr, n, "vr")?, &vals)?;
            Ok(OK)
        })
    }
}

/// # Safety
/// FMI 2.0 contract.
pub unsafe fn set_string<M: Fmi2Model>(
    c: fmi2Component,
    vr: *const u32,
    n: usize,
    value: *const fmi2String,
) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2SetString", |inst| {
            let vals = slice(value, n, "value")?
                .iter()
                .map(|&p| {
                    c_str(p).ok_or_else(|| Fault::error("a string value is NULL or not UTF-8"))
                })
                .collect::<CallResult<Vec<_>>>()?;
            inst.set_string(slice(vr, n, "vr")?, &vals)?;
            Ok(OK)
        })
    }
}

/// # Safety
/// `state` must be NULL or a pointer produced by this FMU's get/deserialize functions.
unsafe fn boxed_state<'a, M: Fmi2Model>(state: fmi2FMUstate) -> CallResult<&'a mut BoxedState<M>> {
    if state.is_null() {
        return Err(Fault::error("FMUstate is NULL"));
    }
    // SAFETY: BoxedState is repr(C) with the magic first; checked before use.
    let s = unsafe { &mut *(state as *mut BoxedState<M>) };
    if s.magic != STATE_MAGIC || s.guid != M::DESCRIPTION.guid {
        return Err(Fault::error(
            "FMUstate was not created by this FMU (or was already freed)",
        ));
    }
    Ok(s)
}

/// Stores a snapshot behind `*slot`: a new boxed state when `*slot` is NULL, otherwise the
/// existing state of ours is overwritten (FMI 2.0 lets an importer hand a state back for re-use).
///
/// # Safety
/// `slot` is a valid, non-null pointer; `*slot` is NULL or a state of this FMU.
unsafe fn put_state<M: Fmi2Model>(
    slot: *mut fmi2FMUstate,
    snapshot: super::instance::Snapshot<M>,
) -> CallResult {
    // SAFETY: per the contract.
    unsafe {
        if (*slot).is_null() {
            let b = Box::new(BoxedState {
                magic: STATE_MAGIC,
                guid: M::DESCRIPTION.guid,
                snapshot,
            });
            *slot = Box::into_raw(b) as fmi2FMUstate;
        } else {
            boxed_state::<M>(*slot)?.snapshot = snapshot;
        }
    }
    Ok(())
}

/// # Safety
/// FMI 2.0 contract.
pub unsafe fn get_fmu_state<M: Fmi2Model>(
    c: fmi2Component,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2GetFMUstate", |inst| {
            inst.check_state(Call::FmuState)?;
            if state.is_null() {
                return Err(Fault::error("FMUstate pointer is NULL"));
            }
            let snapshot = inst.snapshot();
            put_state::<M>(state, snapshot)?;
            Ok(OK)
        })
    }
}

/// # Safety
/// FMI 2.0 contract.
pub unsafe fn set_fmu_state<M: Fmi2Model>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2SetFMUstate", |inst| {
            inst.check_state(Call::FmuState)?;
            let s = boxed_state::<M>(state)?;
            inst.restore(s.snapshot.clone());
            Ok(OK)
        })
    }
}

/// # Safety
/// FMI 2.0 contract.
pub unsafe fn free_fmu_state<M: Fmi2Model>(
    c: fmi2Component,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2FreeFMUstate", |inst| {
            inst.check_state(Call::FmuState)?;
            if state.is_null() || (*state).is_null() {
                return Ok(OK);
            }
            let s = boxed_state::<M>(*state)?;
            s.magic = 0;
            drop(Box::from_raw(*state as *mut BoxedState<M>));
            *state = std::ptr::null_mut();
            Ok(OK)
        })
    }
}

/// # Safety
/// FMI 2.0 contract.
pub unsafe fn serialized_fmu_state_size<M: Fmi2Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2SerializedFMUstateSize", |inst| {
            inst.check_state(Call::FmuState)?;
            let s = boxed_state::<M>(state)?;
            if size.is_null() {
                return Err(Fault::error("size is NULL"));
            }
            *size = fmu_state::serialize(&s.snapshot)?.len();
            Ok(OK)
        })
    }
}

/// # Safety
/// FMI 2.0 contract.
pub unsafe fn serialize_fmu_state<M: Fmi2Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    out: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2SerializeFMUstate", |inst| {
            inst.check_state(Call::FmuState)?;
            let s = boxed_state::<M>(state)?;
            let bytes = fmu_state::serialize(&s.snapshot)?;
            if size < bytes.len() {
                return Err(Fault::error(format!(
                    "buffer of {size} bytes is too small, {} needed",
                    bytes.len()
                )));
            }
            let out = slice_mut(out as *mut u8, bytes.len(), "serializedState")?;
            out.copy_from_slice(&bytes);
            Ok(OK)
        })
    }
}

/// # Safety
/// FMI 2.0 contract.
pub unsafe fn deserialize_fmu_state<M: Fmi2Model>(
    c: fmi2Component,
    data: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2DeSerializeFMUstate", |inst| {
            inst.check_state(Call::FmuState)?;
            if state.is_null() {
                return Err(Fault::error("FMUstate pointer is NULL"));
            }
            let bytes = slice(data as *const u8, size, "serializedState")?;
            let mut snapshot = fmu_state::deserialize::<M>(bytes)?;
            snapshot.model.restored()?;
            put_state::<M>(state, snapshot)?;
            Ok(OK)
        })
    }
}

/// # Safety
/// FMI 2.0 contract.
pub unsafe fn get_directional_derivative<M: Fmi2Model>(c: fmi2Component) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2GetDirectionalDerivative", |inst| {
            inst.check_state(Call::GetDirectionalDerivative)?;
            Err(Fault::error(
                "not supported: providesDirectionalDerivative is false",
            ))
        })
    }
}

/// # Safety
/// FMI 2.0 contract.
pub unsafe fn set_real_input_derivatives<M: Fmi2Model>(c: fmi2Component) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2SetRealInputDerivatives", |inst| {
            inst.check_state(Call::SetRealInputDerivatives)?;
            Err(Fault::error("not supported: canInterpolateInputs is false"))
        })
    }
}

/// # Safety
/// FMI 2.0 contract.
pub unsafe fn get_real_output_derivatives<M: Fmi2Model>(c: fmi2Component) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2GetRealOutputDerivatives", |inst| {
            inst.check_state(Call::GetRealOutputDerivatives)?;
            Err(Fault::error("not supported: maxOutputDerivativeOrder is 0"))
        })
    }
}

/// # Safety
/// FMI 2.0 contract.
pub unsafe fn do_step<M: Fmi2Model>(
    c: fmi2Component,
    t: fmi2Real,
    h: fmi2Real,
    _no_set_prior: fmi2Boolean,
) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2DoStep", |inst| {
            inst.do_step(t, h).map(ok_or_warning)
        })
    }
}

/// # Safety
/// FMI 2.0 contract.
pub unsafe fn cancel_step<M: Fmi2Model>(c: fmi2Component) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2CancelStep", |inst| {
            inst.check_state(Call::CancelStep)?;
            Err(Fault::error(
                "no asynchronous step is in progress (canRunAsynchronuously is false)",
            ))
        })
    }
}

#[allow(non_upper_case_globals)]
fn status_kind_name(kind: fmi2StatusKind) -> &'static str {
    match kind {
        fmi2StatusKind_fmi2DoStepStatus => "fmi2DoStepStatus",
        fmi2StatusKind_fmi2PendingStatus => "fmi2PendingStatus",
        fmi2StatusKind_fmi2LastSuccessfulTime => "fmi2LastSuccessfulTime",
        fmi2StatusKind_fmi2Terminated => "fmi2Terminated",
        _ => "unknown status kind",
    }
}

fn no_such_status(kind: fmi2StatusKind, function: &str) -> Fault {
    Fault::error(format!(
        "{} ({kind}) is not available through {function}: this FMU never returns fmi2Pending",
        status_kind_name(kind)
    ))
}

/// # Safety
/// FMI 2.0 contract.
pub unsafe fn get_status<M: Fmi2Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    _value: *mut fmi2Status,
) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2GetStatus", |inst| {
            inst.check_state(Call::GetStatus)?;
            Err(no_such_status(kind, "fmi2GetStatus"))
        })
    }
}

/// # Safety
/// FMI 2.0 contract.
pub unsafe fn get_real_status<M: Fmi2Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2GetRealStatus", |inst| {
            inst.check_state(Call::GetStatus)?;
            if kind != fmi2StatusKind_fmi2LastSuccessfulTime {
                return Err(no_such_status(kind, "fmi2GetRealStatus"));
            }
            if value.is_null() {
                return Err(Fault::error("value is NULL"));
            }
            *value = inst.time;
            Ok(OK)
        })
    }
}

/// # Safety
/// FMI 2.0 contract.
pub unsafe fn get_integer_status<M: Fmi2Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    _value: *mut fmi2Integer,
) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2GetIntegerStatus", |inst| {
            inst.check_state(Call::GetStatus)?;
            Err(no_such_status(kind, "fmi2GetIntegerStatus"))
        })
    }
}

/// # Safety
/// FMI 2.0 contract.
pub unsafe fn get_boolean_status<M: Fmi2Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2GetBooleanStatus", |inst| {
            inst.check_state(Call::GetStatus)?;
            if kind != fmi2StatusKind_fmi2Terminated {
                return Err(no_such_status(kind, "fmi2GetBooleanStatus"));
            }
            if value.is_null() {
                return Err(Fault::error("value is NULL"));
            }
            *value = inst.terminated as fmi2Boolean;
            Ok(OK)
        })
    }
}

/// # Safety
/// FMI 2.0 contract.
pub unsafe fn get_string_status<M: Fmi2Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    _value: *mut fmi2String,
) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2GetStringStatus", |inst| {
            inst.check_state(Call::GetStatus)?;
            Err(no_such_status(kind, "fmi2GetStringStatus"))
        })
    }
}
