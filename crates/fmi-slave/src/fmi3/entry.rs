//! The bodies of the FMI 3.0 entry points that differ from FMI 2.0, generic over the model;
//! `export_fmi3!` wraps each (and the shared ones of `crate::dispatch`) in a `#[no_mangle] extern
//! "C"` function. Every state-dependent function goes through `crate::dispatch::call` with the
//! FMI 3.0 table (`Rules`), so the checks, the panic guard and the logging are those of FMI 2.0.

use super::sys::*;
use super::{Call, Rules, TIME_VALUE_REFERENCE, fmi2_value_reference, type_name};
use crate::core::value_type::FmiType;
use crate::core::{CallResult, Fault, Instance, Serves};
use crate::description::Fmi2Type;
use crate::dispatch::{Component, c_str, call, slice, slice_mut};
use crate::logger::{CATEGORY_ERROR, Level, Logger};
use crate::model::{FmuModel, StepOutcome};
use std::ffi::c_char;
use std::panic::{AssertUnwindSafe, catch_unwind};

const OK: fmi3Status = fmi3Status_fmi3OK;
const WARNING: fmi3Status = fmi3Status_fmi3Warning;

/// fmi3GetVersion: "3.0".
pub fn version() -> *const c_char {
    c"3.0".as_ptr()
}

/// The importer's requests that these models cannot honour, checked at instantiation.
fn refusal<M: FmuModel>(event_mode_used: bool, n_required_intermediate: usize) -> Option<String> {
    let id = M::DESCRIPTION.model_identifier;
    if event_mode_used {
        // FMI 3.0 section 2.3.1: "The flag may only be fmi3True, if hasEventMode = true,
        // otherwise the FMU must raise an error."
        return Some(format!(
            "eventModeUsed is true, but {id} declares hasEventMode=\"false\""
        ));
    }
    if n_required_intermediate > 0 {
        return Some(format!(
            "{n_required_intermediate} requiredIntermediateVariables given, but {id} provides no \
             intermediate update (no variable declares intermediateUpdate=\"true\")"
        ));
    }
    None
}

/// fmi3InstantiateCoSimulation. `earlyReturnAllowed` is accepted and never used (fmi3DoStep
/// always completes the step); `eventModeUsed = true` and required intermediate variables are
/// refused with the reason logged; a NULL `logMessage` means the importer takes no messages.
///
/// # Safety
/// FMI 3.0 fmi3InstantiateCoSimulation contract: the strings NULL or NUL-terminated,
/// `log_message` NULL or a callback to call with `environment`.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_co_simulation<M: FmuModel>(
    instance_name: fmi3String,
    token: fmi3String,
    _resource_path: fmi3String,
    _visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    event_mode_used: fmi3Boolean,
    _early_return_allowed: fmi3Boolean,
    _required_intermediate: *const fmi3ValueReference,
    n_required_intermediate: usize,
    environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    _intermediate_update: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    let result = catch_unwind(AssertUnwindSafe(|| {
        let desc = &M::DESCRIPTION;
        let logger = Logger::new_fmi3(log_message, environment, desc.log_categories, logging_on);
        let reject = |logger: &Logger, msg: String| {
            logger.log(
                Level::Error,
                CATEGORY_ERROR,
                &format!("fmi3InstantiateCoSimulation: {msg}"),
            );
            std::ptr::null_mut()
        };
        // SAFETY: NUL-terminated strings per the contract (or NULL, handled).
        let name = unsafe { c_str(instance_name) }.unwrap_or("");
        if name.trim().is_empty() {
            return reject(&logger, "instanceName is NULL or blank".into());
        }
        // SAFETY: as above.
        match unsafe { c_str(token) } {
            Some(t) if t == desc.guid => {}
            Some(t) => {
                return reject(
                    &logger,
                    format!("wrong instantiationToken {t}, this FMU is {}", desc.guid),
                );
            }
            None => return reject(&logger, "instantiationToken is NULL".into()),
        }
        if let Some(why) = refusal::<M>(event_mode_used, n_required_intermediate) {
            return reject(&logger, why);
        }
        match Instance::<M>::new(logger, Serves::Fmi3CoSimulation) {
            Ok(instance) => Component::into_handle::<Rules>(instance),
            Err(failed) => {
                let (logger, e) = *failed;
                reject(&logger, e)
            }
        }
    }));
    result.unwrap_or(std::ptr::null_mut())
}

/// fmi3InstantiateModelExchange and fmi3InstantiateScheduledExecution: these FMUs declare only
/// a CoSimulation element; the reason goes to `log_message` and the answer is NULL.
///
/// # Safety
/// `log_message` NULL or a callback to call with `environment`.
pub unsafe fn instantiate_other<M: FmuModel>(
    function: &str,
    element: &str,
    environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
) -> fmi3Instance {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        let logger = Logger::new_fmi3(
            log_message,
            environment,
            M::DESCRIPTION.log_categories,
            false,
        );
        logger.error(&format!(
            "{function}: {} has no {element} element (it is a Co-Simulation FMU)",
            M::DESCRIPTION.model_identifier
        ));
    }));
    std::ptr::null_mut()
}

/// fmi3EnterInitializationMode: fmi2SetupExperiment's checks and fmi2EnterInitializationMode.
///
/// # Safety
/// FMI 3.0 contract: `c` NULL or ours.
pub unsafe fn enter_initialization_mode<M: FmuModel>(
    c: fmi3Instance,
    tolerance_defined: fmi3Boolean,
    tolerance: fmi3Float64,
    start: fmi3Float64,
    stop_defined: fmi3Boolean,
    stop: fmi3Float64,
) -> fmi3Status {
    let f = |inst: &mut Instance<M>| {
        inst.setup_experiment(
            tolerance_defined.then_some(tolerance),
            start,
            stop_defined.then_some(stop),
        )?;
        inst.enter_initialization_mode()?;
        Ok(OK)
    };
    // SAFETY: `c` is NULL or ours per the contract.
    unsafe {
        call::<M, Rules>(
            c,
            "fmi3EnterInitializationMode",
            Call::EnterInitializationMode,
            f,
        )
    }
}

/// fmi3ExitInitializationMode: to StepMode (event mode is never used).
///
/// # Safety
/// FMI 3.0 contract: `c` NULL or ours.
pub unsafe fn exit_initialization_mode<M: FmuModel>(c: fmi3Instance) -> fmi3Status {
    let f = |inst: &mut Instance<M>| inst.exit_initialization_mode().map(|_| OK);
    // SAFETY: `c` is NULL or ours per the contract.
    unsafe {
        call::<M, Rules>(
            c,
            "fmi3ExitInitializationMode",
            Call::ExitInitializationMode,
            f,
        )
    }
}

/// A writable output argument, or a fault naming it.
///
/// # Safety
/// `p` NULL or writable.
unsafe fn out<'a, T>(p: *mut T, what: &str) -> CallResult<&'a mut T> {
    // SAFETY: NULL or writable per the contract.
    unsafe { p.as_mut() }.ok_or_else(|| Fault::error(format!("{what} is NULL")))
}

/// fmi3DoStep: the step of FMI 2.0 (the same checks of the communication point, the step size
/// and the stop time). The step always completes: `eventHandlingNeeded` and `earlyReturn` are
/// false, `terminateSimulation` is the model's request, `lastSuccessfulTime` the FMU's time
/// after the call (the end of the step, or its start when the step failed).
///
/// # Safety
/// FMI 3.0 contract: `c` NULL or ours; the four output pointers NULL (refused) or writable.
#[allow(clippy::too_many_arguments)]
pub unsafe fn do_step<M: FmuModel>(
    c: fmi3Instance,
    t: fmi3Float64,
    h: fmi3Float64,
    _no_set_prior: fmi3Boolean,
    event_handling_needed: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    early_return: *mut fmi3Boolean,
    last_successful_time: *mut fmi3Float64,
) -> fmi3Status {
    let f = |inst: &mut Instance<M>| {
        // SAFETY: each pointer is NULL (refused) or writable per the contract.
        let (event, terminate, early, last) = unsafe {
            (
                out(event_handling_needed, "eventHandlingNeeded")?,
                out(terminate_simulation, "terminateSimulation")?,
                out(early_return, "earlyReturn")?,
                out(last_successful_time, "lastSuccessfulTime")?,
            )
        };
        let outcome = inst.do_step(t, h);
        *event = false;
        *early = false;
        *terminate = inst.terminated;
        *last = inst.time;
        Ok(match outcome? {
            StepOutcome::Ok | StepOutcome::Terminate => OK,
            StepOutcome::Warning => WARNING,
        })
    };
    // SAFETY: `c` is NULL or ours per the contract.
    unsafe { call::<M, Rules>(c, "fmi3DoStep", Call::DoStep, f) }
}

/// The FMI 2.0 references of an FMI 3.0 request of type `T`, or a fault naming the first
/// reference outside the type's range. Float64 references are the Real ones unchanged, so the
/// request is borrowed, not copied.
fn mapped<'a, T: FmiType>(vrs: &'a [u32]) -> CallResult<std::borrow::Cow<'a, [u32]>> {
    let unknown = |vr: u32| {
        Fault::error(format!(
            "unknown value reference {vr} for type {}",
            type_name(T::TYPE)
        ))
    };
    if T::TYPE == Fmi2Type::Real {
        return match vrs
            .iter()
            .find(|&&vr| fmi2_value_reference(T::TYPE, vr).is_none())
        {
            Some(&vr) => Err(unknown(vr)),
            None => Ok(std::borrow::Cow::Borrowed(vrs)),
        };
    }
    vrs.iter()
        .map(|&vr| fmi2_value_reference(T::TYPE, vr).ok_or_else(|| unknown(vr)))
        .collect::<CallResult<Vec<u32>>>()
        .map(std::borrow::Cow::Owned)
}

/// FMI 3.0 passes the number of values beside the number of references (arrays have several
/// values per reference); these models have scalars only, so both must be equal.
fn check_counts(n_vrs: usize, n_values: usize) -> CallResult {
    if n_vrs == n_values {
        Ok(())
    } else {
        Err(Fault::error(format!(
            "nValues {n_values} differs from nValueReferences {n_vrs} (every variable is a scalar)"
        )))
    }
}

/// fmi3Get{Float64, Int32, Boolean, String}: the references mapped to the model's, then
/// `Instance::get` (one model call for the request, values checked for finiteness). Float64
/// also answers `time` ([`TIME_VALUE_REFERENCE`]) with the FMU's current time.
///
/// # Safety
/// FMI 3.0 contract: `c` NULL or ours; `vr` NULL or `nvr` elements, `value` NULL or `n_values`
/// writable elements.
pub unsafe fn get<M: FmuModel, T: FmiType>(
    c: fmi3Instance,
    function: &str,
    vr: *const fmi3ValueReference,
    nvr: usize,
    value: *mut T::C,
    n_values: usize,
) -> fmi3Status {
    let f = |inst: &mut Instance<M>| {
        check_counts(nvr, n_values)?;
        // SAFETY: both arrays hold `nvr` elements per the contract (NULL checked in `slice`).
        let (vrs, out) = unsafe { (slice(vr, nvr, "vr")?, slice_mut(value, nvr, "values")?) };
        get_with_time::<M, T>(inst, vrs, out)?;
        Ok(OK)
    };
    // SAFETY: `c` is NULL or ours per the contract.
    unsafe { call::<M, Rules>(c, function, Call::Get, f) }
}

/// `Instance::get` for FMI 3.0 references, with `time` answered by the layer: a request without
/// it goes to the model unchanged; one with it is split into the model's values and the time.
fn get_with_time<M: FmuModel, T: FmiType>(
    inst: &mut Instance<M>,
    vrs: &[u32],
    out: &mut [T::C],
) -> CallResult {
    let time = match T::time_value(inst.time) {
        Some(time) if vrs.contains(&TIME_VALUE_REFERENCE) => time,
        _ => return inst.get::<T>(&mapped::<T>(vrs)?, out),
    };
    let model_vrs: Vec<u32> = vrs
        .iter()
        .copied()
        .filter(|&vr| vr != TIME_VALUE_REFERENCE)
        .collect();
    let mut model_out = vec![time; model_vrs.len()];
    inst.get::<T>(&mapped::<T>(&model_vrs)?, &mut model_out)?;
    let mut from_model = model_out.into_iter();
    for (slot, &vr) in out.iter_mut().zip(vrs) {
        *slot = if vr == TIME_VALUE_REFERENCE {
            time
        } else {
            from_model.next().unwrap_or(time)
        };
    }
    Ok(())
}

/// fmi3Set{Float64, Int32, Boolean, String}: the references mapped to the model's, then
/// `Instance::set` (causality, variability, range and finiteness checked per value). `time`
/// cannot be set.
///
/// # Safety
/// FMI 3.0 contract: `c` NULL or ours; `vr` NULL or `nvr` elements, `value` NULL or `n_values`
/// elements; `decode` sound for every element of `value`.
pub unsafe fn set<M: FmuModel, T: FmiType>(
    c: fmi3Instance,
    function: &str,
    vr: *const fmi3ValueReference,
    nvr: usize,
    value: *const T::C,
    n_values: usize,
    decode: unsafe fn(T::C) -> CallResult<T::Value>,
) -> fmi3Status {
    let f = |inst: &mut Instance<M>| {
        check_counts(nvr, n_values)?;
        // SAFETY: both arrays hold `nvr` elements per the contract (NULL checked in `slice`).
        let (vrs, values) = unsafe { (slice(vr, nvr, "vr")?, slice(value, nvr, "values")?) };
        if T::TYPE == Fmi2Type::Real && vrs.contains(&TIME_VALUE_REFERENCE) {
            return Err(Fault::error(format!(
                "value reference {TIME_VALUE_REFERENCE} (time) is the independent variable and \
                 cannot be set"
            )));
        }
        let vrs = mapped::<T>(vrs)?;
        // SAFETY: `decode` is sound for the elements of `value` per the contract.
        let decoded = values.iter().map(|&x| unsafe { decode(x) });
        inst.set::<T>(&vrs, decoded)?;
        Ok(OK)
    };
    // SAFETY: `c` is NULL or ours per the contract.
    unsafe { call::<M, Rules>(c, function, Call::Set, f) }
}

/// fmi3Get/Set of a type no variable of these models has (Float32, the 8-, 16- and 64-bit
/// integers, Binary, Clock): an empty request is fine, any reference is unknown.
///
/// # Safety
/// FMI 3.0 contract: `c` NULL or ours; `vr` NULL or `nvr` elements.
pub unsafe fn no_variables<M: FmuModel>(
    c: fmi3Instance,
    function: &str,
    allowed: Call,
    type_name: &str,
    vr: *const fmi3ValueReference,
    nvr: usize,
) -> fmi3Status {
    let f = |_: &mut Instance<M>| {
        // SAFETY: `vr` holds `nvr` elements per the contract (NULL checked in `slice`).
        let vrs = unsafe { slice(vr, nvr, "vr")? };
        match vrs.first() {
            None => Ok(OK),
            Some(vr) => Err(Fault::error(format!(
                "unknown value reference {vr} for type {type_name} ({} has no {type_name} \
                 variables)",
                M::DESCRIPTION.model_identifier
            ))),
        }
    };
    // SAFETY: `c` is NULL or ours per the contract.
    unsafe { call::<M, Rules>(c, function, allowed, f) }
}

/// Decoders for `set`: FMI 2.0's where the C types are the same, and the Boolean (a C bool).
pub mod decode {
    use super::*;
    pub use crate::dispatch::decode::{integer, real, string};
    /// # Safety
    /// Always sound (a plain value).
    pub unsafe fn boolean(x: fmi3Boolean) -> CallResult<bool> {
        Ok(x)
    }
}
