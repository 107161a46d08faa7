//! The one dispatch path every entry point of every interface goes through, generic over the
//! model and over the interface ([`Interface`]): the handle an importer holds ([`Component`]),
//! its checks (NULL, foreign pointer, another interface's handle, another FMU's), the state
//! table, the panic guard (a panic becomes Error with a log message and the instance goes to
//! its interface's error state, never crossing the C boundary), the call trace, and the
//! wording of a fault as "<function>: <reason>" in the interface's terms. The functions whose
//! arguments are the same in FMI 2.0 and 3.0 (free, debug logging, terminate, reset, the FMU
//! state functions) are written here once; the front ends (`fmi2`, `fmi3`) keep only what
//! differs: turning their C arguments into slices (each `unsafe` block says why that is sound)
//! and the instance method they call.

use crate::core::{CallResult, Fault, Instance, MachineState};
use crate::description::Fmi2Type;
use crate::logger::Level;
use crate::model::FmuModel;
use crate::sys::*;
use std::ffi::{CStr, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind};

mod fmu_state;
mod lifecycle;

pub use fmu_state::{
    deserialize_fmu_state, free_fmu_state, get_fmu_state, serialize_fmu_state,
    serialized_fmu_state_size, set_fmu_state,
};
pub use lifecycle::{free_instance, reset, set_debug_logging, terminate, unsupported};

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
    /// The value reference this interface shows for the model's reference `vr` of type `ty`.
    fn reference(ty: Fmi2Type, vr: u32) -> u32;
    /// This interface's name of the type `ty`.
    fn type_name(ty: Fmi2Type) -> &'static str;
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

pub(crate) const OK: fmi2Status = fmi2Status_fmi2OK;
pub(crate) const WARNING: fmi2Status = fmi2Status_fmi2Warning;
pub(crate) const DISCARD: fmi2Status = fmi2Status_fmi2Discard;
pub(crate) const ERROR: fmi2Status = fmi2Status_fmi2Error;
pub(crate) const FATAL: fmi2Status = fmi2Status_fmi2Fatal;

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
pub(crate) unsafe fn component<'a, M: FmuModel, I: Interface>(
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
        if let Some(why) = I::refuses(allowed, inst.serves.is_model_exchange()) {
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
            let message = fault.message(I::reference, I::type_name);
            inst.fail(function, &message, fault.fatal, I::ERROR_STATE);
            if fault.fatal { FATAL } else { ERROR }
        }
        Err(panic) => {
            let message = format!("internal error (panic): {}", panic_message(&*panic));
            inst.fail(function, &message, false, I::ERROR_STATE);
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

/// Decoders for the set functions of both versions (FMI 3.0 adds its C Boolean): the numeric
/// ones are plain conversions.
pub mod decode {
    use super::c_str;
    use crate::core::{CallResult, Fault};
    use crate::sys::*;
    /// # Safety
    /// Always sound (a plain value).
    pub unsafe fn real(x: fmi2Real) -> CallResult<f64> {
        Ok(x)
    }
    /// # Safety
    /// Always sound (a plain value).
    pub unsafe fn integer(x: fmi2Integer) -> CallResult<i32> {
        Ok(x)
    }
    /// # Safety
    /// Always sound (a plain value).
    pub unsafe fn boolean(x: fmi2Boolean) -> CallResult<bool> {
        Ok(x != 0)
    }
    /// # Safety
    /// `p` is NULL or a NUL-terminated string.
    pub unsafe fn string(p: fmi2String) -> CallResult<String> {
        // SAFETY: per the contract.
        unsafe { c_str(p) }
            .map(str::to_string)
            .ok_or_else(|| Fault::error("a string value is NULL or not UTF-8"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The call trace's level for each status a call returns: Discard and an unusable
    /// status (the state was not one the layer serves) as a warning. Fatal is never returned
    /// by the models of this project (no fault is fatal), so no suite reaches its row.
    #[test]
    fn each_returned_status_is_traced_at_its_level() {
        assert_eq!(outcome(OK), Level::Ok);
        assert_eq!(outcome(WARNING), Level::Warning);
        assert_eq!(outcome(DISCARD), Level::Warning);
        assert_eq!(outcome(ERROR), Level::Error);
        assert_eq!(outcome(FATAL), Level::Fatal);
        assert_eq!(outcome(99), Level::Warning);
    }
}
