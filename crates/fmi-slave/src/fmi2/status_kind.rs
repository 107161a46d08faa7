//! fmi2Get<Type>Status: the last successful time and the terminate request; every other kind
//! is an error, since this layer never returns fmi2Pending.

use super::{Call, Rules};
use crate::core::{Fault, Instance};
use crate::dispatch::{OK, call};
use crate::model::FmuModel;
use crate::sys::*;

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

/// fmi2Get<Type>Status, for every type: `read` answers the kinds this FMU knows (the
/// last successful time as Real, terminated as Boolean); the others are errors, since this
/// FMU never returns fmi2Pending.
///
/// # Safety
/// FMI 2.0 contract: `c` NULL or ours; `value` NULL or writable.
pub unsafe fn get_status<M: FmuModel, V>(
    c: fmi2Component,
    function: &str,
    kind: fmi2StatusKind,
    value: *mut V,
    read: fn(&Instance<M>, fmi2StatusKind) -> Option<V>,
) -> fmi2Status {
    let f = |inst: &mut Instance<M>| {
        let Some(v) = read(inst, kind) else {
            return Err(Fault::error(format!(
                "{} ({kind}) is not available through {function}: this FMU never returns fmi2Pending",
                status_kind_name(kind)
            )));
        };
        // SAFETY: `value` is NULL (checked) or writable per the contract.
        let slot = unsafe { value.as_mut() }.ok_or_else(|| Fault::error("value is NULL"))?;
        *slot = v;
        Ok(OK)
    };
    // SAFETY: `c` is NULL or ours per the contract.
    unsafe { call::<M, Rules>(c, function, Call::GetStatus, f) }
}

/// The status kinds this FMU answers, by type.
pub mod status {
    use super::*;
    /// A status kind of no type this FMU answers.
    pub fn none<M: FmuModel, V>(_: &Instance<M>, _: fmi2StatusKind) -> Option<V> {
        None
    }
    /// fmi2LastSuccessfulTime: the time of the last completed step.
    pub fn real<M: FmuModel>(inst: &Instance<M>, kind: fmi2StatusKind) -> Option<fmi2Real> {
        (kind == fmi2StatusKind_fmi2LastSuccessfulTime).then_some(inst.time)
    }
    /// fmi2Terminated: whether the model asked to end the simulation.
    pub fn boolean<M: FmuModel>(inst: &Instance<M>, kind: fmi2StatusKind) -> Option<fmi2Boolean> {
        (kind == fmi2StatusKind_fmi2Terminated).then_some(inst.terminated as fmi2Boolean)
    }
}
