//! The bodies of the FMI 2.0 entry points that are its own (instantiation, the experiment
//! setup, initialisation, the step), generic over the model; `export_fmi2!` wraps each in a
//! `#[no_mangle] extern "C"` function.

use super::{Call, Rules};
use crate::core::{Instance, Serves};
use crate::description::ModelDescription;
use crate::dispatch::{Component, DISCARD, OK, WARNING, c_str, call};
use crate::logger::{CATEGORY_ERROR, Level, Logger};
use crate::model::{FmuModel, StepOutcome};
use crate::sys::*;
use std::ffi::{CString, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind};

/// The status of a completed step (Model Exchange: of a completed integrator step, whose
/// request to terminate travels in its flag, so it is OK there).
pub(crate) fn ok_or_warning(outcome: StepOutcome) -> fmi2Status {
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
        let serves = if model_exchange {
            Serves::Fmi2ModelExchange
        } else {
            Serves::Fmi2CoSimulation
        };
        match Instance::<M>::new(logger, serves) {
            Ok(instance) => Component::into_handle::<Rules>(instance),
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
/// fmi2SetDebugLogging / fmi3SetDebugLogging (the same arguments; `on` as a bool).
///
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
    unsafe { call::<M, Rules>(c, "fmi2SetupExperiment", Call::SetupExperiment, f) }
}

/// # Safety
/// FMI 2.0 contract: `c` NULL or ours.
pub unsafe fn enter_initialization_mode<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    let f = |inst: &mut Instance<M>| inst.enter_initialization_mode().map(|_| OK);
    // SAFETY: `c` is NULL or ours per the contract.
    unsafe {
        call::<M, Rules>(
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
        call::<M, Rules>(
            c,
            "fmi2ExitInitializationMode",
            Call::ExitInitializationMode,
            f,
        )
    }
}

/// fmi2Terminate / fmi3Terminate.
///
/// fmi2Reset / fmi3Reset.
///
/// An entry point whose capability this layer does not provide: legal-state check, then an
/// error with the reason.
///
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
    unsafe { call::<M, Rules>(c, "fmi2DoStep", Call::DoStep, f) }
}
