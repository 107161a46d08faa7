//! RigidFlexibleArm through its C entry points, in-process: lifecycle, agreement with the
//! physics core, the bad-input suite of ../shared/spec/fmi2-cs.md, FMU state, validity
//! warnings, threads.

use flexarm::arm::{ArmModel, ArmParams, ArmRun, ArmState};
use flexarm::generated::rigid_flexible_arm::{self as md, vr};
use fmi_test_support::sys::*;
use fmi_test_support::{ERROR, Fmi2Api, OK, Slave, WARNING, assert_error_logged, fmi2_api};
use std::ffi::CString;

fn api() -> Fmi2Api {
    fmi2_api!(rigid_flexible_arm)
}

fn slave(name: &str) -> Slave {
    Slave::new(api(), name, md::GUID)
}

const OUTPUTS: &[u32] = &[
    vr::real::THETA1,
    vr::real::THETA2,
    vr::real::DTHETA1,
    vr::real::DTHETA2,
    vr::real::Q1,
    vr::real::Q2,
    vr::real::DQ1,
    vr::real::DQ2,
    vr::real::W_TIP,
    vr::real::ENERGY,
];

#[test]
fn xml_start_values_are_parameter_set_a() {
    let s = slave("starts");
    assert_eq!(s.setup(0.0), OK);
    assert_eq!(s.enter_init(), OK);
    let p = ArmParams::set_a();
    let pairs = [
        (vr::real::L1, p.l1),
        (vr::real::L2, p.l2),
        (vr::real::J1, p.j1),
        (vr::real::M_HUB, p.m_hub),
        (vr::real::J_HUB, p.j_hub),
        (vr::real::RHO, p.rho),
        (vr::real::EI, p.ei),
        (vr::real::M_TIP, p.m_tip),
        (vr::real::J_TIP, p.j_tip),
        (vr::real::ZETA1, p.zeta[0]),
        (vr::real::ZETA2, p.zeta[1]),
        (vr::real::MU1, p.mu[0]),
        (vr::real::MU2, p.mu[1]),
    ];
    for (r, expected) in pairs {
        assert_eq!(s.get_real(r).unwrap(), expected, "start value of vr {r}");
    }
    // Calculated parameters are available in initialization mode.
    let f1 = s.get_real(vr::real::F1).unwrap();
    assert!((f1 - 2.178).abs() < 1e-3, "f1 = {f1}");
    let alpha_star = s.get_real(vr::real::ALPHA_STAR).unwrap();
    assert!((alpha_star - 0.99).abs() < 0.005, "alpha* = {alpha_star}");
}

#[test]
fn a_torque_run_equals_the_physics_core_bit_for_bit() {
    let s = slave("core");
    assert_eq!(s.set_real(vr::real::THETA2_0, 0.2), OK);
    s.initialize();
    let model = ArmModel::new(&ArmParams::set_a()).unwrap();
    let mut init = ArmState::at_rest();
    init.pos[1] = 0.2;
    let mut run = ArmRun::new(&model, init, 0.1);
    let h = 0.002;
    for k in 0..1000 {
        let t = k as f64 * h;
        let u = if t < 0.2 { [0.05, 0.02] } else { [0.0, 0.0] };
        assert_eq!(s.set_real(vr::real::U1, u[0]), OK);
        assert_eq!(s.set_real(vr::real::U2, u[1]), OK);
        assert_eq!(s.do_step(t, h), OK, "{}", s.log.dump());
        run.step(&model, u, h, 2.5e-4, t).unwrap();
    }
    let out = s.get_reals(OUTPUTS);
    let expected = [
        run.state.pos[0],
        run.state.pos[1],
        run.state.vel[0],
        run.state.vel[1],
        run.state.pos[2],
        run.state.pos[3],
        run.state.vel[2],
        run.state.vel[3],
        model.tip_deflection(&run.state.q()),
        model.energy(&run.state),
    ];
    assert_eq!(out, expected);
    assert!(out[0] > 0.01, "the torque pulse moved joint 1: {}", out[0]);
    // energy bookkeeping outputs: H - H0 = W - D
    let [w, d, e] = [
        vr::real::WORK_INPUT,
        vr::real::ENERGY_DISSIPATED,
        vr::real::ENERGY,
    ]
    .map(|r| s.get_real(r).unwrap());
    assert!(
        (e - (w - d)).abs() < 1e-9 * w.abs(),
        "H = {e}, W - D = {}",
        w - d
    );
    let mut t_end = 0.0;
    assert_eq!(
        unsafe { (s.api.get_real_status)(s.c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut t_end) },
        OK
    );
    assert!((t_end - 2.0).abs() < 1e-9);
}

#[test]
fn one_mode_keeps_q2_at_zero_and_n_modes_out_of_range_is_an_error() {
    let s = slave("one-mode");
    assert_eq!(s.set_integer(vr::integer::N_MODES, 1), OK);
    s.initialize();
    assert_eq!(s.set_real(vr::real::U2, 0.1), OK);
    for k in 0..100 {
        assert_eq!(s.do_step(k as f64 * 0.002, 0.002), OK);
    }
    assert_eq!(s.get_real(vr::real::Q2).unwrap(), 0.0);
    assert_eq!(s.get_real(vr::real::DQ2).unwrap(), 0.0);
    assert!(s.get_real(vr::real::Q1).unwrap() != 0.0);
    for bad in [0, 3, -1] {
        let s = slave(&format!("n-modes-{bad}"));
        let st = s.set_integer(vr::integer::N_MODES, bad);
        assert_error_logged(&s, st, &["fmi2SetInteger", "n_modes", &bad.to_string()]);
    }
}

#[test]
fn unknown_value_references_are_errors_that_name_the_reference() {
    let s = slave("unknown-vr");
    s.initialize();
    let st = s.set_real(999, 1.0);
    assert_error_logged(&s, st, &["fmi2SetReal", "unknown value reference 999"]);
    let s = slave("unknown-vr-get");
    s.initialize();
    let st = s.get_real(4242).unwrap_err();
    assert_error_logged(&s, st, &["fmi2GetReal", "4242"]);
    let s = slave("unknown-vr-bool");
    s.initialize();
    let st = s.get_boolean(77).unwrap_err();
    assert_error_logged(&s, st, &["fmi2GetBoolean", "77", "Boolean"]);
}

#[test]
fn nan_and_infinite_inputs_are_rejected_naming_the_variable() {
    for (i, bad) in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY]
        .into_iter()
        .enumerate()
    {
        let s = slave(&format!("nan-{i}"));
        s.initialize();
        let st = s.set_real(vr::real::U1, bad);
        assert_error_logged(&s, st, &["fmi2SetReal", "(u1)", "not finite"]);
    }
}

#[test]
fn fixed_parameters_cannot_change_after_initialization_but_tunable_ones_can() {
    let s = slave("fixed");
    s.initialize();
    assert_eq!(s.set_real(vr::real::ALPHA, 0.5), OK, "alpha is tunable");
    assert_eq!(s.get_real(vr::real::ALPHA).unwrap(), 0.5);
    let st = s.set_real(vr::real::EI, 2.0);
    assert_error_logged(&s, st, &["fmi2SetReal", "(EI)", "fixed parameter"]);
    let s = slave("output-set");
    s.initialize();
    let st = s.set_real(vr::real::THETA1, 1.0);
    assert_error_logged(&s, st, &["fmi2SetReal", "(theta1)", "output"]);
    let s = slave("calc-set");
    let st = s.set_real(vr::real::F1, 1.0);
    assert_error_logged(&s, st, &["fmi2SetReal", "(f1)", "calculated parameter"]);
}

#[test]
fn non_physical_parameters_are_rejected_naming_the_parameter() {
    let cases: &[(u32, f64, &str)] = &[
        (vr::real::M_TIP, -0.1, "(m_tip)"),
        (vr::real::M_HUB, -1.0, "(m_hub)"),
        (vr::real::EI, -1.0, "(EI)"),
        (vr::real::EI, 0.0, "(EI)"),
        (vr::real::RHO, 0.0, "(rho)"),
        (vr::real::L2, -0.5, "(L2)"),
        (vr::real::ALPHA, 1.5, "(alpha)"),
    ];
    for (k, &(r, x, name)) in cases.iter().enumerate() {
        let s = slave(&format!("nonphysical-{k}"));
        let st = s.set_real(r, x);
        assert_error_logged(&s, st, &["fmi2SetReal", name]);
    }
    // A gauge outside the link is only known to be wrong once L2 is final: initialization.
    let s = slave("gauge");
    assert_eq!(s.set_real(vr::real::GAUGE2_X, 0.8), OK);
    assert_eq!(s.setup(0.0), OK);
    let st = s.enter_init();
    assert_error_logged(&s, st, &["fmi2EnterInitializationMode", "gauge2_x", "0.8"]);
}

#[test]
fn instantiate_rejects_bad_arguments_with_a_reason() {
    let (s, log) = Slave::try_new(
        api(),
        "guid",
        "{00000000-0000-0000-0000-000000000000}",
        false,
    );
    assert!(s.is_none());
    assert!(
        log.find(&["fmi2Instantiate", "wrong guid"]).is_some(),
        "{}",
        log.dump()
    );
    let (s, log) = Slave::try_new(api(), "", md::GUID, false);
    assert!(s.is_none());
    assert!(log.find(&["instanceName"]).is_some(), "{}", log.dump());

    let a = api();
    let sink = fmi_test_support::LogSink::new();
    let cb = fmi_test_support::callbacks(&sink);
    let guid = CString::new(md::GUID).unwrap();
    unsafe {
        let c = (a.instantiate)(
            c"me".as_ptr(),
            fmi2Type_fmi2ModelExchange,
            guid.as_ptr(),
            std::ptr::null(),
            &cb,
            0,
            0,
        );
        assert!(c.is_null());
        assert!(
            sink.find(&["fmuType", "Co-Simulation only"]).is_some(),
            "{}",
            sink.dump()
        );
        assert!(
            (a.instantiate)(
                c"x".as_ptr(),
                1,
                guid.as_ptr(),
                std::ptr::null(),
                std::ptr::null(),
                0,
                0
            )
            .is_null()
        );
        let no_logger = fmi2CallbackFunctions { logger: None, ..cb };
        assert!(
            (a.instantiate)(
                c"x".as_ptr(),
                1,
                guid.as_ptr(),
                std::ptr::null(),
                &no_logger,
                0,
                0
            )
            .is_null()
        );
        assert!(
            (a.instantiate)(
                c"x".as_ptr(),
                1,
                std::ptr::null(),
                std::ptr::null(),
                &cb,
                0,
                0
            )
            .is_null()
        );
        assert!(
            (a.instantiate)(
                std::ptr::null(),
                1,
                guid.as_ptr(),
                std::ptr::null(),
                &cb,
                0,
                0
            )
            .is_null()
        );
    }
}

#[test]
fn null_pointers_are_errors_not_crashes() {
    let a = api();
    unsafe {
        assert_eq!((a.do_step)(std::ptr::null_mut(), 0.0, 0.002, 1), ERROR);
        assert_eq!((a.enter_initialization_mode)(std::ptr::null_mut()), ERROR);
        (a.free_instance)(std::ptr::null_mut());
    }
    let s = slave("null-arrays");
    s.initialize();
    let st = unsafe { (a.get_real)(s.c, std::ptr::null(), 3, [0.0; 3].as_mut_ptr()) };
    assert_error_logged(&s, st, &["fmi2GetReal", "vr is NULL"]);
    let s = slave("null-values");
    s.initialize();
    let v = [vr::real::U1];
    let st = unsafe { (a.set_real)(s.c, v.as_ptr(), 1, std::ptr::null()) };
    assert_error_logged(&s, st, &["fmi2SetReal", "value is NULL"]);
    let s = slave("null-zero");
    s.initialize();
    assert_eq!(
        unsafe { (a.get_real)(s.c, std::ptr::null(), 0, std::ptr::null_mut()) },
        OK,
        "nvr = 0 needs no arrays"
    );
    let s = slave("null-state");
    s.initialize();
    let st = unsafe { (a.get_fmu_state)(s.c, std::ptr::null_mut()) };
    assert_error_logged(&s, st, &["fmi2GetFMUstate", "NULL"]);
}

#[test]
fn communication_point_and_step_size_are_checked() {
    let s = slave("cp");
    s.initialize();
    assert_eq!(s.do_step(0.0, 0.002), OK);
    let st = s.do_step(0.0, 0.002);
    assert_error_logged(
        &s,
        st,
        &["fmi2DoStep", "currentCommunicationPoint 0", "0.002"],
    );
    for (k, h) in [0.0, -0.002, f64::NAN].into_iter().enumerate() {
        let s = slave(&format!("h-{k}"));
        s.initialize();
        let st = s.do_step(0.0, h);
        assert_error_logged(&s, st, &["fmi2DoStep", "communicationStepSize"]);
    }
    // A variable step size is fine, and rounding in the master's time is tolerated.
    let s = slave("variable-h");
    s.initialize();
    assert_eq!(s.do_step(0.0, 0.001), OK);
    assert_eq!(s.do_step(0.001 + 1e-15, 0.003), OK);
}

/// Drives a fresh instance into `state`.
fn instance_in(state: &str) -> Slave {
    let s = slave(&format!("state-{state}"));
    match state {
        "instantiated" => {}
        "initializationMode" => {
            assert_eq!(s.setup(0.0), OK);
            assert_eq!(s.enter_init(), OK);
        }
        "stepComplete" => s.initialize(),
        "terminated" => {
            s.initialize();
            assert_eq!(unsafe { (s.api.terminate)(s.c) }, OK);
        }
        "error" => {
            s.initialize();
            assert_eq!(s.set_real(12345, 0.0), ERROR);
        }
        _ => unreachable!(),
    }
    s.log.clear();
    s
}

/// A valid FMU state and its serialization, made by a helper instance (states are not bound
/// to the instance that made them).
struct StateFixture {
    donor: Slave,
    state: fmi2FMUstate,
    bytes: Vec<u8>,
}

impl StateFixture {
    fn new() -> Self {
        let donor = slave("state-donor");
        donor.initialize();
        let mut state: fmi2FMUstate = std::ptr::null_mut();
        let mut size = 0;
        unsafe {
            assert_eq!((donor.api.get_fmu_state)(donor.c, &mut state), OK);
            assert_eq!(
                (donor.api.serialized_fmu_state_size)(donor.c, state, &mut size),
                OK
            );
        }
        let mut bytes = vec![0u8; size];
        assert_eq!(
            unsafe {
                (donor.api.serialize_fmu_state)(
                    donor.c,
                    state,
                    bytes.as_mut_ptr() as *mut fmi2Byte,
                    size,
                )
            },
            OK
        );
        StateFixture {
            donor,
            state,
            bytes,
        }
    }
}

impl Drop for StateFixture {
    fn drop(&mut self) {
        unsafe { (self.donor.api.free_fmu_state)(self.donor.c, &mut self.state) };
    }
}

#[test]
fn every_function_called_in_a_state_it_is_not_allowed_in_is_an_illegal_call_sequence() {
    // The table of ../shared/spec/fmi2-cs.md, written out independently of the layer's own
    // table. The states stepInProgress, stepFailed and stepCanceled cannot be reached with this
    // FMU (no asynchronous steps, no fmi2Discard), so the reachable five are probed.
    const I: &str = "instantiated";
    const IM: &str = "initializationMode";
    const SC: &str = "stepComplete";
    const T: &str = "terminated";
    const E: &str = "error";
    let fixture = StateFixture::new();
    let st = fixture.state as usize;
    let bytes = fixture.bytes.clone();
    type Probe<'a> = Box<dyn Fn(&Slave) -> fmi2Status + 'a>;
    let vr_theta1 = [vr::real::THETA1];
    let vr_n = [vr::integer::N_MODES];
    let vr_flag = [vr::boolean::VALIDITY_WARNING];
    // (function, allowed states, supported: OK expected where allowed)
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
        (
            "fmi2Terminate",
            &[SC],
            true,
            Box::new(|s| unsafe { (s.api.terminate)(s.c) }),
        ),
        (
            "fmi2Reset",
            &[I, IM, SC, T, E],
            true,
            Box::new(|s| unsafe { (s.api.reset)(s.c) }),
        ),
        (
            "fmi2GetReal",
            &[IM, SC, T, E],
            true,
            Box::new(move |s| {
                let mut x = [0.0];
                unsafe { (s.api.get_real)(s.c, vr_theta1.as_ptr(), 1, x.as_mut_ptr()) }
            }),
        ),
        (
            "fmi2GetInteger",
            &[IM, SC, T, E],
            true,
            Box::new(move |s| {
                let mut x = [0];
                unsafe { (s.api.get_integer)(s.c, vr_n.as_ptr(), 1, x.as_mut_ptr()) }
            }),
        ),
        (
            "fmi2GetBoolean",
            &[IM, SC, T, E],
            true,
            Box::new(move |s| {
                let mut x = [0];
                unsafe { (s.api.get_boolean)(s.c, vr_flag.as_ptr(), 1, x.as_mut_ptr()) }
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
            Box::new(|s| s.set_real(vr::real::U1, 0.1)),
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
            true,
            Box::new(|s| {
                let mut st: fmi2FMUstate = std::ptr::null_mut();
                let r = unsafe { (s.api.get_fmu_state)(s.c, &mut st) };
                if r == OK {
                    unsafe { (s.api.free_fmu_state)(s.c, &mut st) };
                }
                r
            }),
        ),
        (
            "fmi2SetFMUstate",
            &[I, IM, SC, T, E],
            true,
            Box::new(move |s| unsafe { (s.api.set_fmu_state)(s.c, st as fmi2FMUstate) }),
        ),
        (
            "fmi2FreeFMUstate",
            &[I, IM, SC, T, E],
            true,
            Box::new(|s| {
                let mut null: fmi2FMUstate = std::ptr::null_mut();
                unsafe { (s.api.free_fmu_state)(s.c, &mut null) }
            }),
        ),
        (
            "fmi2SerializedFMUstateSize",
            &[I, IM, SC, T, E],
            true,
            Box::new(move |s| {
                let mut n = 0;
                unsafe { (s.api.serialized_fmu_state_size)(s.c, st as fmi2FMUstate, &mut n) }
            }),
        ),
        (
            "fmi2SerializeFMUstate",
            &[I, IM, SC, T, E],
            true,
            Box::new(move |s| {
                let mut buf = vec![0u8; 4096];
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
            true,
            Box::new(move |s| {
                let mut out: fmi2FMUstate = std::ptr::null_mut();
                let r = unsafe {
                    (s.api.deserialize_fmu_state)(
                        s.c,
                        bytes.as_ptr() as *const fmi2Byte,
                        bytes.len(),
                        &mut out,
                    )
                };
                if r == OK {
                    unsafe { (s.api.free_fmu_state)(s.c, &mut out) };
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
            Box::new(|s| s.do_step(0.0, 0.002)),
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
        34,
        "every entry point except GetVersion, GetTypesPlatform, Instantiate/FreeInstance is probed"
    );
    for (function, allowed, supported, probe) in &probes {
        for state in [I, IM, SC, T, E] {
            let s = instance_in(state);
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
                assert!(
                    illegal.is_some(),
                    "{function} in {state}: no 'illegal call sequence' message; log:\n{}",
                    s.log.dump()
                );
            }
        }
    }
}

#[test]
fn unsupported_capabilities_answer_error_with_a_reason() {
    let s = slave("caps");
    s.initialize();
    let st = unsafe {
        (s.api.get_directional_derivative)(
            s.c,
            std::ptr::null(),
            0,
            std::ptr::null(),
            0,
            std::ptr::null(),
            std::ptr::null_mut(),
        )
    };
    assert_error_logged(
        &s,
        st,
        &[
            "fmi2GetDirectionalDerivative",
            "providesDirectionalDerivative",
        ],
    );
    let s = slave("caps2");
    s.initialize();
    let mut status = OK;
    let st = unsafe { (s.api.get_status)(s.c, fmi2StatusKind_fmi2DoStepStatus, &mut status) };
    assert_error_logged(&s, st, &["fmi2GetStatus", "fmi2DoStepStatus"]);
}

#[test]
fn set_debug_logging_checks_category_names_and_escapes_hashes() {
    let s = slave("cats");
    s.initialize();
    let good = [c"logCalls".as_ptr()];
    assert_eq!(
        unsafe { (s.api.set_debug_logging)(s.c, 1, 1, good.as_ptr()) },
        OK
    );
    assert_eq!(s.do_step(0.0, 0.002), OK);
    assert!(
        s.log
            .find(&["fmi2DoStep("])
            .is_some_and(|e| e.category == "logCalls"),
        "{}",
        s.log.dump()
    );
    let bad = [c"no#such".as_ptr()];
    let st = unsafe { (s.api.set_debug_logging)(s.c, 1, 1, bad.as_ptr()) };
    assert_error_logged(&s, st, &["fmi2SetDebugLogging", "\"no##such\""]);
    let declared: Vec<String> = md::LOG_CATEGORIES.iter().map(|c| c.to_string()).collect();
    for e in s.log.entries() {
        assert!(
            declared.contains(&e.category),
            "undeclared category {}",
            e.category
        );
    }
}

fn run_steps(s: &Slave, from: usize, to: usize) {
    for k in from..to {
        let t = k as f64 * 0.002;
        assert_eq!(s.set_real(vr::real::U1, 0.2 * (5.0 * t).sin()), OK);
        assert_eq!(s.set_real(vr::real::U2, 0.1 * (3.0 * t).cos()), OK);
        assert_eq!(s.do_step(t, 0.002), OK, "{}", s.log.dump());
    }
}

#[test]
fn fmu_state_get_set_and_serialize_continue_bit_for_bit() {
    let a = slave("state-a");
    a.initialize();
    run_steps(&a, 0, 300);
    let mut st: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(unsafe { (a.api.get_fmu_state)(a.c, &mut st) }, OK);
    let mut size = 0usize;
    assert_eq!(
        unsafe { (a.api.serialized_fmu_state_size)(a.c, st, &mut size) },
        OK
    );
    let mut bytes = vec![0u8; size];
    assert_eq!(
        unsafe { (a.api.serialize_fmu_state)(a.c, st, bytes.as_mut_ptr() as *mut fmi2Byte, size) },
        OK
    );
    run_steps(&a, 300, 600);
    let reference = a.get_reals(OUTPUTS);
    // Back in time on the same instance.
    assert_eq!(unsafe { (a.api.set_fmu_state)(a.c, st) }, OK);
    run_steps(&a, 300, 600);
    assert_eq!(a.get_reals(OUTPUTS), reference);
    assert_eq!(unsafe { (a.api.free_fmu_state)(a.c, &mut st) }, OK);
    assert!(st.is_null());
    // A fresh instance restored from the bytes.
    let b = slave("state-b");
    let mut st2: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(
        unsafe {
            (b.api.deserialize_fmu_state)(b.c, bytes.as_ptr() as *const fmi2Byte, size, &mut st2)
        },
        OK,
        "{}",
        b.log.dump()
    );
    assert_eq!(unsafe { (b.api.set_fmu_state)(b.c, st2) }, OK);
    run_steps(&b, 300, 600);
    assert_eq!(b.get_reals(OUTPUTS), reference);
    // Deserializing into an existing state re-uses it (no new allocation, no leak).
    let before = st2;
    assert_eq!(
        unsafe {
            (b.api.deserialize_fmu_state)(b.c, bytes.as_ptr() as *const fmi2Byte, size, &mut st2)
        },
        OK
    );
    assert_eq!(st2, before);
    assert_eq!(unsafe { (b.api.set_fmu_state)(b.c, st2) }, OK);
    run_steps(&b, 300, 600);
    assert_eq!(b.get_reals(OUTPUTS), reference);
    unsafe { (b.api.free_fmu_state)(b.c, &mut st2) };

    // Corrupt, foreign and future states are errors.
    let cases: Vec<(Vec<u8>, &str)> = vec![
        (bytes[..size / 2].to_vec(), "corrupt"),
        (b"not a state at all".to_vec(), "not a serialized state"),
        (
            {
                let mut v = bytes.clone();
                v[8] = 2; // format version (postcard varint right after the 8-byte magic)
                v
            },
            "format version 2",
        ),
        (
            {
                let mut v = bytes.clone();
                let g = md::GUID.as_bytes();
                let pos = v.windows(g.len()).position(|w| w == g).unwrap();
                v[pos + 1] = b'0';
                v[pos + 2] = b'0';
                v
            },
            "belongs to guid",
        ),
    ];
    for (k, (data, needle)) in cases.into_iter().enumerate() {
        let c = slave(&format!("state-bad-{k}"));
        let mut st3: fmi2FMUstate = std::ptr::null_mut();
        let status = unsafe {
            (c.api.deserialize_fmu_state)(
                c.c,
                data.as_ptr() as *const fmi2Byte,
                data.len(),
                &mut st3,
            )
        };
        assert_error_logged(&c, status, &["fmi2DeSerializeFMUstate", needle]);
        assert!(st3.is_null());
    }
    // A buffer that is too small.
    let d = slave("state-small");
    d.initialize();
    let mut st4: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(unsafe { (d.api.get_fmu_state)(d.c, &mut st4) }, OK);
    let mut small = [0u8; 4];
    let status =
        unsafe { (d.api.serialize_fmu_state)(d.c, st4, small.as_mut_ptr() as *mut fmi2Byte, 4) };
    assert_error_logged(&d, status, &["fmi2SerializeFMUstate", "too small"]);
    unsafe { (d.api.free_fmu_state)(d.c, &mut st4) };
}

#[test]
fn reset_returns_to_start_values() {
    let s = slave("reset");
    assert_eq!(s.set_real(vr::real::THETA1_0, 0.4), OK);
    s.initialize();
    run_steps(&s, 0, 10);
    assert_eq!(unsafe { (s.api.reset)(s.c) }, OK);
    s.initialize();
    assert_eq!(s.get_real(vr::real::THETA1).unwrap(), 0.0);
    assert_eq!(s.get_real(vr::real::THETA1_0).unwrap(), 0.0);
    run_steps(&s, 0, 10);
}

#[test]
fn validity_warning_fires_on_fast_spin_and_large_deflection_not_in_a_gentle_run() {
    // gentle
    let s = slave("gentle");
    s.initialize();
    run_steps(&s, 0, 1000);
    assert!(!s.get_boolean(vr::boolean::VALIDITY_WARNING).unwrap());
    assert!(s.log.entries().is_empty(), "{}", s.log.dump());
    // spin past omega_soft with a moderate joint-2 torque (small deflection, high rate)
    // Near omega_soft the softened stiffness lets the deflection grow, so the deflection
    // bound is widened here to see the softening limit on its own.
    let s = slave("spin");
    assert_eq!(s.set_real(vr::real::DEFLECTION_LIMIT, 2.0), OK);
    s.initialize();
    assert_eq!(s.set_real(vr::real::U2, 0.3), OK);
    let mut warnings = 0;
    for k in 0..5000 {
        match s.do_step(k as f64 * 0.002, 0.002) {
            OK => {}
            WARNING => warnings += 1,
            other => panic!("status {other}: {}", s.log.dump()),
        }
        if warnings > 0 {
            break;
        }
    }
    assert_eq!(warnings, 1);
    assert!(s.get_boolean(vr::boolean::SOFTENING_EXCEEDED).unwrap());
    assert!(s.get_boolean(vr::boolean::VALIDITY_WARNING).unwrap());
    assert!(!s.get_boolean(vr::boolean::DEFLECTION_EXCEEDED).unwrap());
    assert!(s.get_real(vr::real::OMEGA_RATIO).unwrap() >= 1.0);
    let e = s.log.find(&["omega_soft"]).expect("a validity warning");
    assert_eq!(
        (e.category.as_str(), e.status),
        ("logValidity", fmi2Status_fmi2Warning)
    );
    // deflection beyond L2/10: start bent
    let s = slave("bent");
    assert_eq!(s.set_real(vr::real::Q1_0, 0.07), OK);
    s.initialize();
    assert!(s.get_boolean(vr::boolean::DEFLECTION_EXCEEDED).unwrap());
    assert!(
        s.log.find(&["initial state is outside"]).is_some(),
        "{}",
        s.log.dump()
    );
}

#[test]
fn four_instances_on_four_threads_equal_serial_runs() {
    let run = |k: usize| -> Vec<f64> {
        let s = slave(&format!("thread-{k}"));
        assert_eq!(s.set_real(vr::real::THETA1_0, 0.1 * k as f64), OK);
        assert_eq!(s.set_real(vr::real::M_TIP, 0.1 + 0.05 * k as f64), OK);
        s.initialize();
        for i in 0..1500 {
            let t = i as f64 * 0.002;
            assert_eq!(
                s.set_real(vr::real::U1, 0.1 * ((k + 1) as f64 * t).sin()),
                OK
            );
            assert_eq!(s.do_step(t, 0.002), OK);
        }
        s.get_reals(OUTPUTS)
    };
    let serial: Vec<Vec<f64>> = (0..4).map(run).collect();
    let parallel: Vec<Vec<f64>> = std::thread::scope(|sc| {
        let handles: Vec<_> = (0..4).map(|k| sc.spawn(move || run(k))).collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert_eq!(serial, parallel);
    assert_ne!(serial[0], serial[1]);
}

#[test]
fn version_and_platform() {
    let a = api();
    unsafe {
        assert_eq!(
            std::ffi::CStr::from_ptr((a.get_version)())
                .to_str()
                .unwrap(),
            "2.0"
        );
        assert_eq!(
            std::ffi::CStr::from_ptr((a.get_types_platform)())
                .to_str()
                .unwrap(),
            "default"
        );
    }
}
