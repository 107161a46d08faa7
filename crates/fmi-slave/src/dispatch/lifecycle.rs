//! The lifecycle functions whose arguments FMI 2.0 and 3.0 share: free, debug logging,
//! terminate, reset, and the answer of a capability the layer does not provide.

use super::Interface;
use super::{Component, OK, c_str, call, component, slice};
use crate::core::{CallResult, Fault, Instance};
use crate::logger::Level;
use crate::model::FmuModel;
use crate::sys::{fmi2Status, fmi2String};
use std::panic::{AssertUnwindSafe, catch_unwind};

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
