//! Every state-dependent entry point in each reachable state (FMI 2.0.4 section 4.3.1).

use super::*;

pub(super) const I: &str = "instantiated";
pub(super) const IM: &str = "initializationMode";
pub(super) const SC: &str = "stepComplete";
pub(super) const T: &str = "terminated";
pub(super) const E: &str = "error";

/// A fresh instance driven into `state`.
pub(super) fn instance_in(t: &Target, state: &str) -> Instance {
    let s = t.instance(&format!("state-{state}"));
    match state {
        I => {}
        IM => {
            assert_eq!(s.setup(0.0), OK);
            assert_eq!(s.enter_init(), OK);
        }
        SC => s.initialize(),
        T => {
            s.initialize();
            assert_eq!(s.terminate(), OK);
        }
        E => {
            s.initialize();
            assert_eq!(s.set_real(t.unknown_vr(Fmi2Type::Real), 0.0), ERROR);
        }
        _ => unreachable!(),
    }
    s.log.clear();
    s
}

type Probe<'a> = Box<dyn Fn(&Instance) -> fmi2Status + 'a>;

/// Every state-dependent entry point called in each of the five reachable states, against
/// the table of FMI 2.0.4 section 4.3.1, written out here independently of the layer's own
/// table. The states stepInProgress, stepFailed and stepCanceled cannot be reached by this
/// layer (no asynchronous steps, no fmi2Discard), so the reachable five are probed. Where a
/// call is legal it must not be refused as illegal; where it is supported it must succeed.
#[allow(clippy::undocumented_unsafe_blocks)] // one SAFETY note covers every probe below
// A table (one probe per function and state, in the standard's order), hence its length.
pub fn state_table(t: &Target) {
    // FMU state calls use a real state where the FMU has them; without, they must be refused
    // with fmi2Error where the table allows them (and as illegal where it does not)
    let fmu_state = t.has_fmu_state();
    let donor = t.instance("state-donor");
    donor.initialize();
    let mut donor_state = if fmu_state {
        donor.get_state().unwrap()
    } else {
        std::ptr::null_mut()
    };
    let bytes = if fmu_state {
        donor.serialize(donor_state)
    } else {
        vec![0; 16]
    };
    let st = donor_state as usize;
    let size = bytes.len();
    let first = |ty: Fmi2Type, c: Option<Causality>| {
        t.first(|v| v.ty == ty && c.is_none_or(|c| v.causality == c))
            .map(|v| v.vr)
    };
    let out_real = first(Fmi2Type::Real, Some(Causality::Output));
    let any_int = first(Fmi2Type::Integer, None);
    let any_bool = first(Fmi2Type::Boolean, None);
    let input = t.real_inputs().first().map(|v| (v.vr, v.start));
    // (function, allowed states, supported: OK expected where allowed, probe). Every probe
    // passes valid pointers of the stated lengths (or n = 0 with NULL arrays).
    // SAFETY (all probes): s.c is a live instance; arrays are locals of length n.
    let probes: Vec<(&str, &[&str], bool, Probe)> = vec![
        (
            "fmi2SetDebugLogging",
            &[I, IM, SC, T, E],
            true,
            Box::new(|s| unsafe { (s.api.set_debug_logging)(s.c, 0, 0, std::ptr::null()) }),
        ),
        (
            "fmi2SetupExperiment",
            &[I],
            true,
            Box::new(|s| s.setup(0.0)),
        ),
        (
            "fmi2EnterInitializationMode",
            &[I],
            true,
            Box::new(|s| s.enter_init()),
        ),
        (
            "fmi2ExitInitializationMode",
            &[IM],
            true,
            Box::new(|s| s.exit_init()),
        ),
        ("fmi2Terminate", &[SC], true, Box::new(|s| s.terminate())),
        (
            "fmi2Reset",
            &[I, IM, SC, T, E],
            true,
            Box::new(|s| s.reset()),
        ),
        (
            "fmi2GetReal",
            &[IM, SC, T, E],
            true,
            Box::new(move |s| {
                let (v, n) = (out_real.unwrap_or(0), out_real.is_some() as usize);
                let mut x = [0.0];
                unsafe { (s.api.get_real)(s.c, &v, n, x.as_mut_ptr()) }
            }),
        ),
        (
            "fmi2GetInteger",
            &[IM, SC, T, E],
            true,
            Box::new(move |s| {
                let (v, n) = (any_int.unwrap_or(0), any_int.is_some() as usize);
                let mut x = [0];
                unsafe { (s.api.get_integer)(s.c, &v, n, x.as_mut_ptr()) }
            }),
        ),
        (
            "fmi2GetBoolean",
            &[IM, SC, T, E],
            true,
            Box::new(move |s| {
                let (v, n) = (any_bool.unwrap_or(0), any_bool.is_some() as usize);
                let mut x = [0];
                unsafe { (s.api.get_boolean)(s.c, &v, n, x.as_mut_ptr()) }
            }),
        ),
        (
            "fmi2GetString",
            &[IM, SC, T, E],
            true,
            Box::new(|s| unsafe {
                (s.api.get_string)(s.c, std::ptr::null(), 0, std::ptr::null_mut())
            }),
        ),
        (
            "fmi2SetReal",
            &[I, IM, SC],
            true,
            Box::new(move |s| match input {
                Some((vr, Start::Real(x))) => s.set_real(vr, x),
                _ => unsafe { (s.api.set_real)(s.c, std::ptr::null(), 0, std::ptr::null()) },
            }),
        ),
        (
            "fmi2SetInteger",
            &[I, IM, SC],
            true,
            Box::new(|s| unsafe {
                (s.api.set_integer)(s.c, std::ptr::null(), 0, std::ptr::null())
            }),
        ),
        (
            "fmi2SetBoolean",
            &[I, IM, SC],
            true,
            Box::new(|s| unsafe {
                (s.api.set_boolean)(s.c, std::ptr::null(), 0, std::ptr::null())
            }),
        ),
        (
            "fmi2SetString",
            &[I, IM, SC],
            true,
            Box::new(|s| unsafe { (s.api.set_string)(s.c, std::ptr::null(), 0, std::ptr::null()) }),
        ),
        (
            "fmi2GetFMUstate",
            &[I, IM, SC, T, E],
            fmu_state,
            Box::new(|s| match s.get_state() {
                Ok(mut st) => {
                    s.free_state(&mut st);
                    OK
                }
                Err(e) => e,
            }),
        ),
        (
            "fmi2SetFMUstate",
            &[I, IM, SC, T, E],
            fmu_state,
            Box::new(move |s| s.set_state(st as fmi2FMUstate)),
        ),
        (
            "fmi2FreeFMUstate",
            &[I, IM, SC, T, E],
            fmu_state,
            Box::new(|s| {
                let mut none: fmi2FMUstate = std::ptr::null_mut();
                s.free_state(&mut none)
            }),
        ),
        (
            "fmi2SerializedFMUstateSize",
            &[I, IM, SC, T, E],
            fmu_state,
            Box::new(move |s| {
                let mut n = 0;
                unsafe { (s.api.serialized_fmu_state_size)(s.c, st as fmi2FMUstate, &mut n) }
            }),
        ),
        (
            "fmi2SerializeFMUstate",
            &[I, IM, SC, T, E],
            fmu_state,
            Box::new(move |s| {
                let mut buf = vec![0u8; size];
                unsafe {
                    (s.api.serialize_fmu_state)(
                        s.c,
                        st as fmi2FMUstate,
                        buf.as_mut_ptr() as *mut fmi2Byte,
                        buf.len(),
                    )
                }
            }),
        ),
        (
            "fmi2DeSerializeFMUstate",
            &[I, IM, SC, T, E],
            fmu_state,
            Box::new(|s| {
                let mut out: fmi2FMUstate = std::ptr::null_mut();
                let r = s.deserialize(&bytes, &mut out);
                if r == OK {
                    s.free_state(&mut out);
                }
                r
            }),
        ),
        (
            "fmi2GetDirectionalDerivative",
            &[IM, SC, T, E],
            false,
            Box::new(|s| unsafe {
                (s.api.get_directional_derivative)(
                    s.c,
                    std::ptr::null(),
                    0,
                    std::ptr::null(),
                    0,
                    std::ptr::null(),
                    std::ptr::null_mut(),
                )
            }),
        ),
        (
            "fmi2SetRealInputDerivatives",
            &[I, IM, SC],
            false,
            Box::new(|s| unsafe {
                (s.api.set_real_input_derivatives)(
                    s.c,
                    std::ptr::null(),
                    0,
                    std::ptr::null(),
                    std::ptr::null(),
                )
            }),
        ),
        (
            "fmi2GetRealOutputDerivatives",
            &[SC, T, E],
            false,
            Box::new(|s| unsafe {
                (s.api.get_real_output_derivatives)(
                    s.c,
                    std::ptr::null(),
                    0,
                    std::ptr::null(),
                    std::ptr::null_mut(),
                )
            }),
        ),
        (
            "fmi2DoStep",
            &[SC],
            true,
            Box::new(|s| s.do_step(0.0, t.step)),
        ),
        (
            "fmi2CancelStep",
            &[],
            false,
            Box::new(|s| unsafe { (s.api.cancel_step)(s.c) }),
        ),
        (
            "fmi2GetStatus",
            &[SC, T],
            false,
            Box::new(|s| {
                let mut x = OK;
                unsafe { (s.api.get_status)(s.c, fmi2StatusKind_fmi2DoStepStatus, &mut x) }
            }),
        ),
        (
            "fmi2GetRealStatus",
            &[SC, T],
            true,
            Box::new(|s| {
                let mut x = 0.0;
                unsafe {
                    (s.api.get_real_status)(s.c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut x)
                }
            }),
        ),
        (
            "fmi2GetIntegerStatus",
            &[SC, T],
            false,
            Box::new(|s| {
                let mut x = 0;
                unsafe { (s.api.get_integer_status)(s.c, fmi2StatusKind_fmi2DoStepStatus, &mut x) }
            }),
        ),
        (
            "fmi2GetBooleanStatus",
            &[SC, T],
            true,
            Box::new(|s| {
                let mut x = 0;
                unsafe { (s.api.get_boolean_status)(s.c, fmi2StatusKind_fmi2Terminated, &mut x) }
            }),
        ),
        (
            "fmi2GetStringStatus",
            &[SC, T],
            false,
            Box::new(|s| {
                let mut x: fmi2String = std::ptr::null();
                unsafe { (s.api.get_string_status)(s.c, fmi2StatusKind_fmi2PendingStatus, &mut x) }
            }),
        ),
    ];
    assert_eq!(
        probes.len() + 4,
        fmi_slave::ENTRY_POINTS.len(),
        "every entry point except GetVersion, GetTypesPlatform, Instantiate/FreeInstance is probed"
    );
    for (function, allowed, supported, probe) in &probes {
        for state in [I, IM, SC, T, E] {
            let s = instance_in(t, state);
            let status = probe(&s);
            let illegal = s.log.find(&[function, "illegal call sequence"]);
            if allowed.contains(&state) {
                assert!(
                    illegal.is_none(),
                    "{function} in {state} is allowed; log:\n{}",
                    s.log.dump()
                );
                if *supported {
                    assert_eq!(status, OK, "{function} in {state}; log:\n{}", s.log.dump());
                } else {
                    assert_error_logged(&s, status, &[function]);
                }
            } else {
                assert_eq!(status, ERROR, "{function} in {state} must be refused");
                let e = illegal.unwrap_or_else(|| {
                    panic!(
                        "{function} in {state}: no 'illegal call sequence' message; log:\n{}",
                        s.log.dump()
                    )
                });
                assert!(
                    e.text.contains(&format!("(called in state {state})")),
                    "the message names the state: {}",
                    e.text
                );
            }
        }
    }
    if fmu_state {
        donor.free_state(&mut donor_state);
    }
}
