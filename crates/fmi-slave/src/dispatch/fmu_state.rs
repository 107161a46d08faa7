//! fmi2GetFMUstate and its relatives: boxed snapshots behind the opaque pointer, and their
//! serialised form (crate::fmu_state).

use super::*;
use crate::core::fmu_state::{self, BoxedState, STATE_MAGIC};

/// # Safety
/// `state` must be NULL or a pointer produced by this FMU's get/deserialize functions.
unsafe fn boxed_state<'a, M: FmuModel>(state: fmi2FMUstate) -> CallResult<&'a mut BoxedState<M>> {
    if state.is_null() {
        return Err(Fault::error("FMUstate is NULL"));
    }
    let foreign = || Fault::error("FMUstate was not created by this FMU (or was already freed)");
    // nothing is read through a pointer this library did not hand out (or already freed)
    if !fmu_state::is_live(state as usize) {
        return Err(foreign());
    }
    // SAFETY: `state` is a live state of this library (registered by `put_state`, not yet
    // freed): a BoxedState, repr(C) with the magic first.
    if unsafe { (state as *const u64).read_unaligned() } != STATE_MAGIC {
        return Err(foreign());
    }
    // SAFETY: the magic matched, so `state` is a live BoxedState of this layer; the guid is
    // at the same offset for every model type (repr(C)) and read through the raw pointer.
    if unsafe { (*(state as *const BoxedState<M>)).guid } != M::DESCRIPTION.guid {
        return Err(foreign());
    }
    // SAFETY: magic and guid matched: a live BoxedState<M>.
    Ok(unsafe { &mut *(state as *mut BoxedState<M>) })
}

/// Stores a snapshot behind `*slot`: a new boxed state when `*slot` is NULL, otherwise the
/// existing state of ours is overwritten (FMI 2.0 lets an importer hand a state back for re-use).
///
/// # Safety
/// `slot` is NULL or valid; `*slot` is NULL or a state of this FMU.
unsafe fn put_state<M: FmuModel>(
    slot: *mut fmi2FMUstate,
    snapshot: crate::core::Snapshot<M>,
) -> CallResult {
    if slot.is_null() {
        return Err(Fault::error("FMUstate pointer is NULL"));
    }
    // SAFETY: `slot` is non-null and valid per the contract.
    let current = unsafe { *slot };
    if current.is_null() {
        let b = Box::new(BoxedState {
            magic: STATE_MAGIC,
            guid: M::DESCRIPTION.guid,
            snapshot,
        });
        let p = Box::into_raw(b);
        if let Err(e) = fmu_state::register(p as usize) {
            // SAFETY: `p` came from Box::into_raw just above and was handed to nobody.
            drop(unsafe { Box::from_raw(p) });
            return Err(Fault::error(e));
        }
        // SAFETY: as above.
        unsafe { *slot = p as fmi2FMUstate };
    } else {
        // SAFETY: `*slot` is NULL (handled) or a state of ours per the contract.
        unsafe { boxed_state::<M>(current) }?.snapshot = snapshot;
    }
    Ok(())
}

/// # Safety
/// The standard's contract (FMI 2.0 or 3.0, the same here): `c` NULL or ours; `state` NULL or valid, `*state` NULL or ours.
pub unsafe fn get_fmu_state<M: FmuModel, I: Interface>(
    c: *mut std::ffi::c_void,
    function: &str,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    let f = |inst: &mut Instance<M>| {
        // SAFETY: per the contract.
        unsafe { put_state::<M>(state, inst.snapshot())? };
        Ok(OK)
    };
    // SAFETY: `c` is NULL or ours per the contract.
    unsafe { call::<M, I>(c, function, I::FMU_STATE, f) }
}

/// # Safety
/// The standard's contract (FMI 2.0 or 3.0, the same here): `c` NULL or ours; `state` NULL or a state of ours.
pub unsafe fn set_fmu_state<M: FmuModel, I: Interface>(
    c: *mut std::ffi::c_void,
    function: &str,
    state: fmi2FMUstate,
) -> fmi2Status {
    let f = |inst: &mut Instance<M>| {
        // SAFETY: per the contract.
        let s = unsafe { boxed_state::<M>(state)? };
        inst.restore(s.snapshot.clone())?;
        Ok(OK)
    };
    // SAFETY: `c` is NULL or ours per the contract.
    unsafe { call::<M, I>(c, function, I::FMU_STATE, f) }
}

/// # Safety
/// The standard's contract (FMI 2.0 or 3.0, the same here): `c` NULL or ours; `state` NULL or valid, `*state` NULL or ours.
pub unsafe fn free_fmu_state<M: FmuModel, I: Interface>(
    c: *mut std::ffi::c_void,
    function: &str,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    let f = |_: &mut Instance<M>| {
        if state.is_null() {
            return Ok(OK);
        }
        // an importer that passes the state where the address of its variable belongs (fmusim
        // 0.0.39 does in fmi3FreeFMUState): refused before `*state` would read the state's
        // first word as a pointer
        if fmu_state::is_live(state as usize) {
            return Err(Fault::error(format!(
                "{function} was given the FMU state itself, not the address of the variable that holds it; nothing freed"
            )));
        }
        // SAFETY: `state` is valid per the contract (and not one of our states, checked above).
        if unsafe { (*state).is_null() } {
            return Ok(OK);
        }
        // SAFETY: `*state` is checked against the live states before it is read through.
        let s = unsafe { boxed_state::<M>(*state)? };
        s.magic = 0;
        fmu_state::unregister(s as *mut BoxedState<M> as usize);
        // SAFETY: the pointer came from Box::into_raw in `put_state` and is freed once: the
        // magic is cleared and the importer's pointer set to NULL.
        unsafe {
            drop(Box::from_raw(*state as *mut BoxedState<M>));
            *state = std::ptr::null_mut();
        }
        Ok(OK)
    };
    // SAFETY: `c` is NULL or ours per the contract.
    unsafe { call::<M, I>(c, function, I::FMU_STATE, f) }
}

/// # Safety
/// The standard's contract (FMI 2.0 or 3.0, the same here): `c` NULL or ours; `state` NULL or ours; `size` NULL or writable.
pub unsafe fn serialized_fmu_state_size<M: FmuModel, I: Interface>(
    c: *mut std::ffi::c_void,
    function: &str,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    let f = |_: &mut Instance<M>| {
        // SAFETY: per the contract.
        let s = unsafe { boxed_state::<M>(state)? };
        // SAFETY: `size` is NULL (checked) or writable per the contract.
        let size = unsafe { size.as_mut() }.ok_or_else(|| Fault::error("size is NULL"))?;
        *size = fmu_state::serialize(&s.snapshot)?.len();
        Ok(OK)
    };
    // SAFETY: `c` is NULL or ours per the contract.
    unsafe { call::<M, I>(c, function, I::FMU_STATE, f) }
}

/// # Safety
/// The standard's contract (FMI 2.0 or 3.0, the same here): `c` NULL or ours; `state` NULL or ours; `out` NULL or `size` bytes.
pub unsafe fn serialize_fmu_state<M: FmuModel, I: Interface>(
    c: *mut std::ffi::c_void,
    function: &str,
    state: fmi2FMUstate,
    out: *mut u8,
    size: usize,
) -> fmi2Status {
    let f = |_: &mut Instance<M>| {
        // SAFETY: per the contract.
        let s = unsafe { boxed_state::<M>(state)? };
        let bytes = fmu_state::serialize(&s.snapshot)?;
        if size < bytes.len() {
            return Err(Fault::error(format!(
                "buffer of {size} bytes is too small, {} needed",
                bytes.len()
            )));
        }
        // SAFETY: `out` holds `size` >= bytes.len() bytes per the contract (NULL checked).
        let out = unsafe { slice_mut(out, bytes.len(), "serializedState")? };
        out.copy_from_slice(&bytes);
        Ok(OK)
    };
    // SAFETY: `c` is NULL or ours per the contract.
    unsafe { call::<M, I>(c, function, I::FMU_STATE, f) }
}

/// # Safety
/// The standard's contract (FMI 2.0 or 3.0, the same here): `c` NULL or ours; `data` NULL or `size` bytes; `state` NULL or valid,
/// `*state` NULL or ours.
pub unsafe fn deserialize_fmu_state<M: FmuModel, I: Interface>(
    c: *mut std::ffi::c_void,
    function: &str,
    data: *const u8,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    let f = |_: &mut Instance<M>| {
        // SAFETY: `data` holds `size` bytes per the contract (NULL checked).
        let bytes = unsafe { slice(data, size, "serializedState")? };
        let mut snapshot = fmu_state::deserialize::<M>(bytes)?;
        snapshot.model.restored()?;
        // SAFETY: per the contract.
        unsafe { put_state::<M>(state, snapshot)? };
        Ok(OK)
    };
    // SAFETY: `c` is NULL or ours per the contract.
    unsafe { call::<M, I>(c, function, I::FMU_STATE, f) }
}
