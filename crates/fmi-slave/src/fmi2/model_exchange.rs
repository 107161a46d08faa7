//! The bodies of the ten FMI 2.0 Model Exchange entry points (FMI 2.0.4 section 3.2), generic
//! over a [`ContinuousModel`]; `export_fmi2_me!` wraps each in a `#[no_mangle] extern "C"`
//! function. Each goes through `call` like every other entry point: the state table of
//! `state_table` (its Model Exchange columns), the check that the instance was made for Model
//! Exchange, the panic guard and the logging. What is left here is turning C arguments into
//! slices (each `unsafe` block says why that is sound).

use super::entry::ok_or_warning;
use super::{Call, Rules};
use crate::core::{Fault, Instance};
use crate::dispatch::{OK, call, slice, slice_mut};
use crate::model::ContinuousModel;
use crate::sys::*;

fn boolean(b: bool) -> fmi2Boolean {
    b as fmi2Boolean
}

/// # Safety
/// FMI 2.0 contract: `c` NULL or ours.
pub unsafe fn enter_event_mode<M: ContinuousModel>(c: fmi2Component) -> fmi2Status {
    let f = |inst: &mut Instance<M>| inst.enter_event_mode().map(|_| OK);
    // SAFETY: `c` is NULL or ours per the contract.
    unsafe { call::<M, Rules>(c, "fmi2EnterEventMode", Call::EnterEventMode, f) }
}

/// # Safety
/// FMI 2.0 contract: `c` NULL or ours; `info` NULL or writable.
pub unsafe fn new_discrete_states<M: ContinuousModel>(
    c: fmi2Component,
    info: *mut fmi2EventInfo,
) -> fmi2Status {
    let f = |inst: &mut Instance<M>| {
        // SAFETY: `info` is NULL (refused) or a writable fmi2EventInfo per the contract.
        let out = unsafe { info.as_mut() }.ok_or_else(|| Fault::error("fmi2EventInfo is NULL"))?;
        let e = inst.new_discrete_states()?;
        *out = fmi2EventInfo {
            newDiscreteStatesNeeded: boolean(e.new_discrete_states_needed),
            terminateSimulation: boolean(e.terminate_simulation),
            nominalsOfContinuousStatesChanged: boolean(e.nominals_of_continuous_states_changed),
            valuesOfContinuousStatesChanged: boolean(e.values_of_continuous_states_changed),
            nextEventTimeDefined: boolean(e.next_event_time_defined),
            nextEventTime: e.next_event_time,
        };
        Ok(OK)
    };
    // SAFETY: `c` is NULL or ours per the contract.
    unsafe { call::<M, Rules>(c, "fmi2NewDiscreteStates", Call::NewDiscreteStates, f) }
}

/// # Safety
/// FMI 2.0 contract: `c` NULL or ours.
pub unsafe fn enter_continuous_time_mode<M: ContinuousModel>(c: fmi2Component) -> fmi2Status {
    let f = |inst: &mut Instance<M>| inst.enter_continuous_time_mode().map(|_| OK);
    // SAFETY: `c` is NULL or ours per the contract.
    unsafe {
        call::<M, Rules>(
            c,
            "fmi2EnterContinuousTimeMode",
            Call::EnterContinuousTimeMode,
            f,
        )
    }
}

/// # Safety
/// FMI 2.0 contract: `c` NULL or ours; the two flags NULL or writable.
pub unsafe fn completed_integrator_step<M: ContinuousModel>(
    c: fmi2Component,
    _no_set_fmu_state_prior: fmi2Boolean,
    enter_event_mode: *mut fmi2Boolean,
    terminate_simulation: *mut fmi2Boolean,
) -> fmi2Status {
    let f = |inst: &mut Instance<M>| {
        // SAFETY: each pointer is NULL (refused) or a writable fmi2Boolean per the contract.
        let (enter, terminate) =
            unsafe { (enter_event_mode.as_mut(), terminate_simulation.as_mut()) };
        let (Some(enter), Some(terminate)) = (enter, terminate) else {
            return Err(Fault::error(
                "enterEventMode or terminateSimulation is NULL",
            ));
        };
        let done = inst.completed_integrator_step()?;
        *enter = boolean(done.enter_event_mode);
        *terminate = boolean(done.terminate_simulation);
        Ok(ok_or_warning(done.outcome))
    };
    // SAFETY: `c` is NULL or ours per the contract.
    unsafe {
        call::<M, Rules>(
            c,
            "fmi2CompletedIntegratorStep",
            Call::CompletedIntegratorStep,
            f,
        )
    }
}

/// # Safety
/// FMI 2.0 contract: `c` NULL or ours.
pub unsafe fn set_time<M: ContinuousModel>(c: fmi2Component, time: fmi2Real) -> fmi2Status {
    let f = |inst: &mut Instance<M>| inst.set_time(time).map(|_| OK);
    // SAFETY: `c` is NULL or ours per the contract.
    unsafe { call::<M, Rules>(c, "fmi2SetTime", Call::SetTime, f) }
}

/// # Safety
/// FMI 2.0 contract: `c` NULL or ours; `x` NULL or `nx` elements.
pub unsafe fn set_continuous_states<M: ContinuousModel>(
    c: fmi2Component,
    x: *const fmi2Real,
    nx: usize,
) -> fmi2Status {
    let f = |inst: &mut Instance<M>| {
        // SAFETY: `x` holds `nx` elements per the contract (NULL checked in `slice`).
        let x = unsafe { slice(x, nx, "x")? };
        inst.set_continuous_states(x).map(|_| OK)
    };
    // SAFETY: `c` is NULL or ours per the contract.
    unsafe { call::<M, Rules>(c, "fmi2SetContinuousStates", Call::SetContinuousStates, f) }
}

/// The three getters of a state-sized vector.
#[derive(Clone, Copy)]
enum Vector {
    States,
    Derivatives,
    Nominals,
}

/// # Safety
/// FMI 2.0 contract: `c` NULL or ours; `out` NULL or `n` writable elements.
unsafe fn get_vector<M: ContinuousModel>(
    c: fmi2Component,
    which: Vector,
    out: *mut fmi2Real,
    n: usize,
) -> fmi2Status {
    let (function, allowed, what) = match which {
        Vector::States => ("fmi2GetContinuousStates", Call::GetStates, "x"),
        Vector::Derivatives => ("fmi2GetDerivatives", Call::GetStates, "derivatives"),
        Vector::Nominals => (
            "fmi2GetNominalsOfContinuousStates",
            Call::GetNominals,
            "x_nominal",
        ),
    };
    let f = |inst: &mut Instance<M>| {
        // SAFETY: `out` holds `n` writable elements per the contract (NULL checked).
        let out = unsafe { slice_mut(out, n, what)? };
        match which {
            Vector::States => inst.get_continuous_states(out),
            Vector::Derivatives => inst.get_derivatives(out),
            Vector::Nominals => inst.get_nominals(out),
        }
        .map(|_| OK)
    };
    // SAFETY: `c` is NULL or ours per the contract.
    unsafe { call::<M, Rules>(c, function, allowed, f) }
}

/// # Safety
/// FMI 2.0 contract: `c` NULL or ours; `x` NULL or `nx` writable elements.
pub unsafe fn get_continuous_states<M: ContinuousModel>(
    c: fmi2Component,
    x: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { get_vector::<M>(c, Vector::States, x, nx) }
}

/// # Safety
/// FMI 2.0 contract: `c` NULL or ours; `dx` NULL or `nx` writable elements.
pub unsafe fn get_derivatives<M: ContinuousModel>(
    c: fmi2Component,
    dx: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { get_vector::<M>(c, Vector::Derivatives, dx, nx) }
}

/// # Safety
/// FMI 2.0 contract: `c` NULL or ours; `x` NULL or `nx` writable elements.
pub unsafe fn get_nominals<M: ContinuousModel>(
    c: fmi2Component,
    x: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { get_vector::<M>(c, Vector::Nominals, x, nx) }
}

/// # Safety
/// FMI 2.0 contract: `c` NULL or ours; `z` NULL or `ni` writable elements.
pub unsafe fn get_event_indicators<M: ContinuousModel>(
    c: fmi2Component,
    z: *mut fmi2Real,
    ni: usize,
) -> fmi2Status {
    let f = |inst: &mut Instance<M>| {
        // SAFETY: `z` holds `ni` writable elements per the contract (NULL checked).
        let _ = unsafe { slice_mut(z, ni, "eventIndicators")? };
        inst.get_event_indicators(ni).map(|_| OK)
    };
    // SAFETY: `c` is NULL or ours per the contract.
    unsafe { call::<M, Rules>(c, "fmi2GetEventIndicators", Call::GetStates, f) }
}
