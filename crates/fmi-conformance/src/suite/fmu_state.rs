//! FMU state: round trips, re-use, and refused states.

use super::state_table::{E, I, IM, SC, T, instance_in};
use super::*;

/// For an FMU that declares canGetAndSetFMUstate="false": each of the six FMU state functions,
/// called where the state table allows it with arguments that would otherwise be valid,
/// returns fmi2Error and says that the FMU declares no FMU state; nothing is written to the
/// caller's state slot.
#[allow(clippy::undocumented_unsafe_blocks)] // one SAFETY note covers every call below
pub fn fmu_state_functions_are_refused(t: &Target) {
    assert!(!t.has_fmu_state());
    let needle = "canGetAndSetFMUstate=\"false\"";
    let mut fake = [0u64; 8];
    let st = fake.as_mut_ptr() as fmi2FMUstate;
    let bytes = [0u8; 16];
    // SAFETY (all calls): s.c is a live instance; every pointer is a local of the length given.
    type Call = fn(&Instance, fmi2FMUstate, &[u8]) -> fmi2Status;
    let calls: [(&str, Call); 6] = [
        ("fmi2GetFMUstate", |s, _, _| {
            let mut out: fmi2FMUstate = std::ptr::null_mut();
            let r = unsafe { (s.api.get_fmu_state)(s.c, &mut out) };
            assert!(out.is_null(), "fmi2GetFMUstate wrote a state");
            r
        }),
        ("fmi2SetFMUstate", |s, st, _| s.set_state(st)),
        ("fmi2FreeFMUstate", |s, _, _| {
            let mut none: fmi2FMUstate = std::ptr::null_mut();
            unsafe { (s.api.free_fmu_state)(s.c, &mut none) }
        }),
        ("fmi2SerializedFMUstateSize", |s, st, _| {
            let mut n = 0;
            unsafe { (s.api.serialized_fmu_state_size)(s.c, st, &mut n) }
        }),
        ("fmi2SerializeFMUstate", |s, st, _| {
            let mut buf = [0u8; 16];
            unsafe {
                (s.api.serialize_fmu_state)(s.c, st, buf.as_mut_ptr() as *mut fmi2Byte, buf.len())
            }
        }),
        ("fmi2DeSerializeFMUstate", |s, _, b| {
            let mut out: fmi2FMUstate = std::ptr::null_mut();
            let r = s.deserialize(b, &mut out);
            assert!(out.is_null(), "fmi2DeSerializeFMUstate wrote a state");
            r
        }),
    ];
    for (function, call) in calls {
        for initialized in [false, true] {
            let s = t.instance(&format!("no-state-{function}"));
            if initialized {
                s.initialize();
            }
            let status = call(&s, st, &bytes);
            assert_error_logged(&s, status, &[function, needle]);
        }
    }
}

/// Conformance check: fmu state round trips bit for bit.
pub fn fmu_state_round_trips_bit_for_bit(t: &Target) {
    if !t.has_fmu_state() {
        return fmu_state_functions_are_refused(t);
    }
    let outputs = t.real_outputs();
    let a = t.instance("state-a");
    a.initialize();
    t.run_steps(&a, 0, 150, 0);
    let mut st = a.get_state().unwrap();
    let bytes = a.serialize(st);
    t.run_steps(&a, 150, 300, 0);
    let reference = a.get_reals(&outputs);
    // Back in time on the same instance: right after the restore, with the next inputs set,
    // the outputs equal those of an uninterrupted run at that point (a direct-feedthrough
    // output that depends on memory, such as a backward difference, must see the restored
    // memory, not a reset one), and the continuation equals the first run.
    let b = t.instance("state-b");
    b.initialize();
    t.run_steps(&b, 0, 150, 0);
    let after_restore = |s: &Instance| {
        t.stimulate(s, 150, 0);
        s.get_reals(&outputs)
    };
    let at_snapshot = after_restore(&b);
    assert_eq!(a.set_state(st), OK);
    assert_eq!(
        after_restore(&a),
        at_snapshot,
        "outputs right after fmi2SetFMUstate"
    );
    t.run_steps(&a, 150, 300, 0);
    assert_eq!(a.get_reals(&outputs), reference);
    assert_eq!(a.free_state(&mut st), OK);
    assert!(st.is_null());
    // A fresh instance restored from the bytes.
    let c = t.instance("state-c");
    let mut st2: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(c.deserialize(&bytes, &mut st2), OK, "{}", c.log.dump());
    assert_eq!(c.set_state(st2), OK);
    assert_eq!(
        after_restore(&c),
        at_snapshot,
        "outputs right after a deserialized restore"
    );
    t.run_steps(&c, 150, 300, 0);
    assert_eq!(c.get_reals(&outputs), reference);
    // Deserializing into an existing state re-uses it (no new allocation, no leak).
    let before = st2;
    assert_eq!(c.deserialize(&bytes, &mut st2), OK);
    assert_eq!(st2, before);
    assert_eq!(c.set_state(st2), OK);
    t.run_steps(&c, 150, 300, 0);
    assert_eq!(c.get_reals(&outputs), reference);
    c.free_state(&mut st2);
}

const FUTURE: &str = "is not supported (this FMU reads version";

/// Conformance check: corrupt foreign and future states are refused.
pub fn corrupt_foreign_and_future_states_are_refused(t: &Target) {
    if !t.has_fmu_state() {
        return fmu_state_functions_are_refused(t);
    }
    let d = t.instance("state-donor");
    d.initialize();
    let mut st = d.get_state().unwrap();
    let bytes = d.serialize(st);
    let size = bytes.len();
    let guid = t.description.guid.as_bytes();
    let cases: Vec<(Vec<u8>, &str)> = vec![
        (bytes[..size / 2].to_vec(), "corrupt"),
        (b"not a state at all".to_vec(), "not a serialized state"),
        (
            {
                let mut v = bytes.clone();
                // the format version: a postcard varint right after the 8-byte magic
                v[8] = fmi_slave::FMU_STATE_FORMAT_VERSION as u8 + 1;
                v
            },
            FUTURE,
        ),
        (
            {
                let mut v = bytes.clone();
                let pos = v.windows(guid.len()).position(|w| w == guid).unwrap();
                v[pos + 1] ^= 0x01;
                v
            },
            "belongs to guid",
        ),
    ];
    for (k, (data, needle)) in cases.into_iter().enumerate() {
        let c = t.instance(&format!("state-bad-{k}"));
        let mut st3: fmi2FMUstate = std::ptr::null_mut();
        let status = c.deserialize(&data, &mut st3);
        assert_error_logged(&c, status, &["fmi2DeSerializeFMUstate", needle]);
        assert!(st3.is_null());
    }
    let mut small = [0u8; 4];
    // SAFETY: d.c is live; the buffer is 4 bytes, as passed.
    let status =
        unsafe { (d.api.serialize_fmu_state)(d.c, st, small.as_mut_ptr() as *mut fmi2Byte, 4) };
    assert_error_logged(&d, status, &["fmi2SerializeFMUstate", "too small"]);
    let e = t.instance("state-foreign-pointer");
    let mut fake = [0u64; 8];
    let status = e.set_state(fake.as_mut_ptr() as fmi2FMUstate);
    assert_error_logged(&e, status, &["fmi2SetFMUstate", "not created by this FMU"]);
    d.free_state(&mut st);
}

/// Conformance check: FMU-state handles an importer gets wrong are errors, not crashes. The
/// state itself passed to fmi2FreeFMUstate where the address of its variable belongs (fmusim
/// 0.0.39 does so in fmi3FreeFMUState) is refused and frees nothing; a freed state handed back
/// to fmi2SetFMUstate, fmi2SerializedFMUstateSize or fmi2FreeFMUstate is refused without being
/// read.
pub fn fmu_state_handles_an_importer_gets_wrong_are_refused(t: &Target) {
    if !t.has_fmu_state() {
        return fmu_state_functions_are_refused(t);
    }
    let s = t.instance("state-handles");
    s.initialize();
    let mut st = s.get_state().unwrap();
    // SAFETY: s.c is live; `st` is a live state, passed (wrongly) where its address belongs.
    let status = unsafe { (s.api.free_fmu_state)(s.c, st as *mut fmi2FMUstate) };
    assert_error_logged(
        &s,
        status,
        &["fmi2FreeFMUstate", "the FMU state itself", "nothing freed"],
    );
    // the state is still alive and restores (in a fresh instance: the first is in error now)
    let r = t.instance("state-handles-2");
    r.initialize();
    assert_eq!(r.set_state(st), OK, "{}", r.log.dump());
    let freed = st;
    assert_eq!(r.free_state(&mut st), OK);
    assert!(st.is_null());
    let u = t.instance("state-handles-3");
    u.initialize();
    let status = u.set_state(freed);
    assert_error_logged(&u, status, &["fmi2SetFMUstate", "already freed"]);
    let v = t.instance("state-handles-4");
    v.initialize();
    let mut n = 0usize;
    // SAFETY: v.c is live; `freed` is not read by the FMU (it is not a live state); `n` is local.
    let status = unsafe { (v.api.serialized_fmu_state_size)(v.c, freed, &mut n) };
    assert_error_logged(&v, status, &["fmi2SerializedFMUstateSize", "already freed"]);
    let w = t.instance("state-handles-5");
    w.initialize();
    let mut again = freed;
    let status = w.free_state(&mut again);
    assert_error_logged(&w, status, &["fmi2FreeFMUstate", "already freed"]);
}

/// A state taken in any reachable state, with inputs changed since the last step (pending
/// values), restores the same way through fmi2SetFMUstate and through its own serialisation:
/// fmi2DeSerializeFMUstate accepts whatever fmi2GetFMUstate captured.
pub fn states_from_every_state_restore_by_set_and_by_deserialize(t: &Target) {
    if !t.has_fmu_state() {
        return fmu_state_functions_are_refused(t);
    }
    let knowns: Vec<u32> = t
        .vars()
        .filter(|v| {
            v.ty == Fmi2Type::Real && matches!(v.causality, Causality::Input | Causality::Parameter)
        })
        .map(|v| v.vr)
        .collect();
    for state in [I, IM, SC, T, E] {
        let a = instance_in(t, state);
        if matches!(state, I | IM | SC) {
            t.stimulate(&a, 7, 2); // pending inputs, not yet stepped with
        }
        let mut st = a.get_state().unwrap();
        let bytes = a.serialize(st);
        let by_set = t.instance("restored-by-set");
        assert_eq!(by_set.set_state(st), OK, "{state}: {}", by_set.log.dump());
        let by_bytes = t.instance("restored-by-bytes");
        let mut st2: fmi2FMUstate = std::ptr::null_mut();
        let r = by_bytes.deserialize(&bytes, &mut st2);
        assert_eq!(
            r,
            OK,
            "a state taken in {state} must deserialise: {}",
            by_bytes.log.dump()
        );
        assert_eq!(
            by_bytes.set_state(st2),
            OK,
            "{state}: {}",
            by_bytes.log.dump()
        );
        if state != I {
            assert_eq!(
                by_set.get_reals(&knowns),
                by_bytes.get_reals(&knowns),
                "{state}"
            );
            assert_eq!(a.get_reals(&knowns), by_bytes.get_reals(&knowns), "{state}");
        }
        by_bytes.free_state(&mut st2);
        a.free_state(&mut st);
    }
}
