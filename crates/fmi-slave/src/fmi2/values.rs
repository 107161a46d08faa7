//! fmi2Get<Type> and fmi2Set<Type>, written once for all four types (`core::value_type::FmiType`).

use super::{Call, Rules};
use crate::core::value_type::FmiType;
use crate::core::{CallResult, Instance};
use crate::dispatch::{OK, call, slice, slice_mut};
use crate::model::FmuModel;
use crate::sys::*;

/// fmi2Get<Type>, for every type.
///
/// # Safety
/// FMI 2.0 contract: `c` NULL or ours; `vr` and `value` NULL or `n` elements long.
pub unsafe fn get<M: FmuModel, T: FmiType>(
    c: fmi2Component,
    function: &str,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *mut T::C,
) -> fmi2Status {
    let f = |inst: &mut Instance<M>| {
        // SAFETY: both arrays hold `n` elements per the contract (NULL checked in `slice`).
        let (vrs, out) = unsafe { (slice(vr, n, "vr")?, slice_mut(value, n, "value")?) };
        inst.get::<T>(vrs, out)?;
        Ok(OK)
    };
    // SAFETY: `c` is NULL or ours per the contract.
    unsafe { call::<M, Rules>(c, function, Call::Get, f) }
}

/// fmi2Set<Type>, for every type; `decode` turns one C element into the model's value.
///
/// # Safety
/// FMI 2.0 contract: `c` NULL or ours; `vr` and `value` NULL or `n` elements long; `decode`
/// is sound for every element of `value`.
pub unsafe fn set<M: FmuModel, T: FmiType>(
    c: fmi2Component,
    function: &str,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *const T::C,
    decode: unsafe fn(T::C) -> CallResult<T::Value>,
) -> fmi2Status {
    let f = |inst: &mut Instance<M>| {
        // SAFETY: both arrays hold `n` elements per the contract (NULL checked in `slice`).
        let (vrs, values) = unsafe { (slice(vr, n, "vr")?, slice(value, n, "value")?) };
        // SAFETY: `decode` is sound for the elements of `value` per the contract.
        let decoded = values.iter().map(|&x| unsafe { decode(x) });
        inst.set::<T>(vrs, decoded)?;
        Ok(OK)
    };
    // fmi2SetReal has its own row in the Model Exchange table (continuous inputs in
    // continuousTimeMode).
    let allowed = if T::TYPE == crate::description::Fmi2Type::Real {
        Call::SetReal
    } else {
        Call::Set
    };
    // SAFETY: `c` is NULL or ours per the contract.
    unsafe { call::<M, Rules>(c, function, allowed, f) }
}
