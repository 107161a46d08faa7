//! IFNTSMC.fmu through its C entry points, in-process: defaults, agreement with the control
//! core, sampling semantics, the initialisation checks of ../shared/spec/controller.md, and the
//! bad-input suite of ../shared/spec/fmi2-cs.md through the shared layer.

use flexarm::arm::{ArmModel, ArmState};
use flexarm::control::{ControlInputs, Controller, ControllerParams, Memory};
use flexarm::generated::ifntsmc::{self as md, vr};
use fmi_test_support::sys::*;
use fmi_test_support::{ERROR, Fmi2Api, OK, Slave, assert_error_logged, fmi2_api};

fn api() -> Fmi2Api {
    fmi2_api!(ifntsmc)
}

fn slave(name: &str) -> Slave {
    Slave::new(api(), name, md::GUID)
}

const STATE_INPUTS: [u32; 8] = [
    vr::real::THETA1,
    vr::real::THETA2,
    vr::real::Q1,
    vr::real::Q2,
    vr::real::DTHETA1,
    vr::real::DTHETA2,
    vr::real::DQ1,
    vr::real::DQ2,
];

fn set_state(s: &Slave, x: [f64; 8]) {
    for (r, v) in STATE_INPUTS.iter().zip(x) {
        assert_eq!(s.set_real(*r, v), OK, "{}", s.log.dump());
    }
}

fn core_state(x: [f64; 8]) -> ArmState {
    let mut st = ArmState::at_rest();
    st.pos[0] = x[0];
    st.pos[1] = x[1];
    st.pos[2] = x[2];
    st.pos[3] = x[3];
    st.vel[0] = x[4];
    st.vel[1] = x[5];
    st.vel[2] = x[6];
    st.vel[3] = x[7];
    st
}

#[test]
fn defaults_are_the_paper_two_mode_set_with_tuned_gains_and_pass_the_checks() {
    let s = slave("defaults");
    s.initialize();
    let p = ControllerParams::paper_two_mode();
    let pairs = [
        (vr::real::ALPHA, p.alpha),
        (vr::real::BETA1, p.beta[0]),
        (vr::real::KS2, p.ks[1]),
        (vr::real::EPS, p.eps),
        (vr::real::C1, p.c[0]),
        (vr::real::KQD21, p.kqd[(1, 0)]),
        (vr::real::FZ_DSD, p.fuzzy.d_sd),
        (vr::real::FZ_Y, p.fuzzy.y),
        (vr::real::VU_TAU, p.fuzzy.tau),
        (vr::real::M_TIP, p.nominal.m_tip),
        (vr::real::YD1, 0.5),
        (vr::real::YD2, 0.5),
    ];
    for (r, x) in pairs {
        assert_eq!(s.get_real(r).unwrap(), x, "vr {r}");
    }
    let mut m = 0;
    assert_eq!(
        unsafe { (s.api.get_integer)(s.c, &vr::integer::METHOD, 1, &mut m) },
        OK
    );
    assert_eq!(m, 4);
    let rho = s.get_real(vr::real::CL_SPECTRAL_RADIUS).unwrap();
    assert!(rho < 1.0 && rho > 0.9, "spectral radius {rho}");
    assert!(s.get_real(vr::real::CL_SLOWEST_RATE).unwrap() < 0.0);
    assert!(s.get_real(vr::real::PIB_MAX_REAL).unwrap().is_finite());
    let a = s.get_real(vr::real::ALPHA_STAR).unwrap();
    assert!((a - 0.9905).abs() < 1e-3, "alpha* {a}");
    let g = s.get_real(vr::real::FUZZY_LOOP_GAIN).unwrap();
    assert!(g > 0.0 && g < 1.0, "fuzzy loop gain bound {g}");
}

#[test]
fn outputs_follow_the_inputs_directly_and_do_step_stores_the_sliding_memory() {
    let s = slave("sampling");
    s.initialize();
    let c = {
        let p = ControllerParams::paper_two_mode();
        let nominal = ArmModel::new(&p.nominal).unwrap();
        Controller::new(p, nominal)
    };
    let x0 = [0.1, -0.2, 0.003, -0.001, 0.4, 0.2, 0.01, -0.02];
    set_state(&s, x0);
    let inp0 = ControlInputs {
        state: core_state(x0),
        yd: [0.5, 0.5],
        dyd: [0.0; 2],
        ddyd: [0.0; 2],
    };
    let out0 = c.evaluate(&inp0, &Memory::default());
    let u = s.get_reals(&[vr::real::U1, vr::real::U2, vr::real::SDOT1, vr::real::S1]);
    assert_eq!(
        u,
        vec![out0.u[0], out0.u[1], 0.0, out0.s[0]],
        "first sample: s_dot = 0"
    );
    // direct feedthrough: a new input changes u without a step
    set_state(&s, [0.2, -0.2, 0.003, -0.001, 0.4, 0.2, 0.01, -0.02]);
    assert_ne!(s.get_real(vr::real::U1).unwrap(), out0.u[0]);
    set_state(&s, x0);
    assert_eq!(s.do_step(0.0, 0.002), OK);
    let x1 = [0.1008, -0.1996, 0.0031, -0.001, 0.41, 0.19, 0.012, -0.021];
    set_state(&s, x1);
    let mem = Controller::commit(&out0, 0.002);
    let out1 = c.evaluate(
        &ControlInputs {
            state: core_state(x1),
            ..inp0
        },
        &mem,
    );
    let got = s.get_reals(&[
        vr::real::U1,
        vr::real::U2,
        vr::real::SDOT1,
        vr::real::SDOT2,
        vr::real::UM1,
    ]);
    assert_eq!(
        got,
        vec![
            out1.u[0],
            out1.u[1],
            out1.s_dot[0],
            out1.s_dot[1],
            out1.u_m[0]
        ]
    );
    assert!((out1.s_dot[0] - (out1.s[0] - out0.s[0]) / 0.002).abs() < 1e-9);
}

#[test]
fn alpha_at_or_beyond_alpha_star_is_refused_at_initialization() {
    let s = slave("alpha");
    assert_eq!(s.set_real(vr::real::ALPHA, 0.995), OK);
    assert_eq!(s.setup(0.0), OK);
    let st = s.enter_init();
    assert_error_logged(
        &s,
        st,
        &[
            "fmi2EnterInitializationMode",
            "alpha = 0.995",
            "alpha* = 0.990",
        ],
    );
}

#[test]
fn p_over_v_outside_one_two_or_even_exponents_are_refused() {
    type Case<'a> = (&'a [(u32, i32)], &'a [&'a str]);
    let cases: &[Case] = &[
        (&[(vr::integer::P1, 8)], &["p1 = 8", "odd"]),
        (&[(vr::integer::V2, 4)], &["v2 = 4", "odd"]),
        (
            &[(vr::integer::P1, 3), (vr::integer::V1, 1)],
            &["p1/v1 = 3/1", "(1, 2)"],
        ),
        (
            &[(vr::integer::P2, 5), (vr::integer::V2, 7)],
            &["p2/v2 = 5/7", "(1, 2)"],
        ),
    ];
    for (k, (sets, needles)) in cases.iter().enumerate() {
        let s = slave(&format!("pv-{k}"));
        for &(r, x) in *sets {
            assert_eq!(s.set_integer(r, x), OK);
        }
        assert_eq!(s.setup(0.0), OK);
        let st = s.enter_init();
        assert_error_logged(&s, st, needles);
    }
}

#[test]
fn an_unstable_linearised_closed_loop_is_refused_with_its_spectral_radius() {
    let s = slave("unstable");
    assert_eq!(s.set_real(vr::real::KQD21, -4.0), OK);
    assert_eq!(s.setup(0.0), OK);
    assert_eq!(s.enter_init(), OK);
    let st = s.exit_init();
    assert_error_logged(
        &s,
        st,
        &[
            "fmi2ExitInitializationMode",
            "unstable",
            "spectral radius 1.0",
            "Pi_B",
        ],
    );
}

#[test]
fn the_shared_bad_input_suite_holds_for_the_controller_too() {
    let s = slave("unknown");
    s.initialize();
    let st = s.set_real(4242, 1.0);
    assert_error_logged(&s, st, &["fmi2SetReal", "unknown value reference 4242"]);

    let s = slave("nan");
    s.initialize();
    let st = s.set_real(vr::real::THETA1, f64::NAN);
    assert_error_logged(&s, st, &["fmi2SetReal", "(theta1)", "not finite"]);

    let s = slave("fixed");
    s.initialize();
    let st = s.set_real(vr::real::KS1, 10.0);
    assert_error_logged(&s, st, &["fmi2SetReal", "(ks1)", "fixed parameter"]);

    let s = slave("method-range");
    let st = s.set_integer(vr::integer::METHOD, 5);
    assert_error_logged(&s, st, &["fmi2SetInteger", "(method)", "outside [1, 4]"]);

    let s = slave("n-modes");
    let st = s.set_integer(vr::integer::N_MODES, 3);
    assert_error_logged(&s, st, &["fmi2SetInteger", "(n_modes)"]);

    let s = slave("nonphysical");
    let st = s.set_real(vr::real::EI, -1.0);
    assert_error_logged(&s, st, &["fmi2SetReal", "(EI)"]);

    let s = slave("tau");
    let st = s.set_real(vr::real::VU_TAU, 1.0);
    assert_error_logged(&s, st, &["fmi2SetReal", "(vu_tau)"]);

    let s = slave("sequence");
    let st = s.do_step(0.0, 0.002);
    assert_error_logged(&s, st, &["fmi2DoStep", "illegal call sequence"]);

    let s = slave("cp");
    s.initialize();
    assert_eq!(s.do_step(0.0, 0.002), OK);
    let st = s.do_step(0.004, 0.002);
    assert_error_logged(&s, st, &["fmi2DoStep", "currentCommunicationPoint"]);

    let s = slave("h");
    s.initialize();
    let st = s.do_step(0.0, -1.0);
    assert_error_logged(&s, st, &["fmi2DoStep", "communicationStepSize"]);

    let (none, log) = Slave::try_new(api(), "guid", "{not-this-fmu}", false);
    assert!(none.is_none() && log.find(&["wrong guid"]).is_some());
    assert_eq!(
        unsafe { (api().do_step)(std::ptr::null_mut(), 0.0, 0.002, 1) },
        ERROR
    );
}

#[test]
fn a_restored_state_continues_bit_for_bit_including_the_sliding_memory() {
    let run = |s: &Slave, from: usize, to: usize| {
        for k in from..to {
            let t = k as f64 * 0.002;
            set_state(
                s,
                [
                    0.3 * t,
                    0.2 * t,
                    0.001 * (7.0 * t).sin(),
                    0.0,
                    0.3,
                    0.2,
                    0.0,
                    0.0,
                ],
            );
            assert_eq!(s.do_step(t, 0.002), OK);
        }
        set_state(s, [0.25, 0.2, 0.001, 0.0, 0.3, 0.2, 0.0, 0.0]);
        s.get_reals(&[vr::real::U1, vr::real::U2, vr::real::SDOT1, vr::real::UM2])
    };
    let a = slave("state-a");
    a.initialize();
    run(&a, 0, 50);
    let mut st: fmi2FMUstate = std::ptr::null_mut();
    let mut size = 0;
    unsafe {
        assert_eq!((a.api.get_fmu_state)(a.c, &mut st), OK);
        assert_eq!((a.api.serialized_fmu_state_size)(a.c, st, &mut size), OK);
    }
    let mut bytes = vec![0u8; size];
    assert_eq!(
        unsafe { (a.api.serialize_fmu_state)(a.c, st, bytes.as_mut_ptr() as *mut fmi2Byte, size) },
        OK
    );
    unsafe { (a.api.free_fmu_state)(a.c, &mut st) };
    let reference = run(&a, 50, 100);
    let b = slave("state-b");
    let mut st2: fmi2FMUstate = std::ptr::null_mut();
    unsafe {
        assert_eq!(
            (b.api.deserialize_fmu_state)(b.c, bytes.as_ptr() as *const fmi2Byte, size, &mut st2),
            OK
        );
        assert_eq!((b.api.set_fmu_state)(b.c, st2), OK);
        (b.api.free_fmu_state)(b.c, &mut st2);
    }
    assert_eq!(run(&b, 50, 100), reference);
    // a plant state is not a controller state
    let plant_guid = flexarm::generated::rigid_flexible_arm::GUID;
    let pos = bytes
        .windows(md::GUID.len())
        .position(|w| w == md::GUID.as_bytes())
        .unwrap();
    let mut foreign = bytes.clone();
    foreign.splice(pos..pos + md::GUID.len(), plant_guid.bytes());
    let c = slave("state-foreign");
    let mut st3: fmi2FMUstate = std::ptr::null_mut();
    let status = unsafe {
        (c.api.deserialize_fmu_state)(
            c.c,
            foreign.as_ptr() as *const fmi2Byte,
            foreign.len(),
            &mut st3,
        )
    };
    assert_error_logged(&c, status, &["fmi2DeSerializeFMUstate", "belongs to guid"]);
}
