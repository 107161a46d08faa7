//! IFNTSMC.fmu through its C entry points: defaults and diagnostics, agreement with the control
//! core, sampling semantics (direct feedthrough, the sliding memory and its FMU state), the
//! initialisation checks (docs/controller.md) and the controller's own parameter checks. The
//! generic FMI behaviour is tests/conformance.rs.

mod common;
use common::*;

use flexarm::arm::{ArmModel, ArmState};
use flexarm::control::{ControlInputs, Controller, ControllerParams, Memory};
use fmi_conformance::{Instance, OK, assert_error_logged};
use fmi_slave::sys::*;
use ifntsmc::description::{self as md, vr};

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

fn set_state(s: &Instance, x: [f64; 8]) {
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
    let s = instance("defaults");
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
    // the loop gain per unit ds/de_dot, from an independent computation: 2 max ||Z||_inf
    // max |du_m/ds_dot| written out here with the tuning's Z scan and the fuzzy slope
    let g = s.get_real(vr::real::FUZZY_SLOPE_GAIN).unwrap();
    let c = {
        let p = ControllerParams::paper_two_mode();
        let nominal = ArmModel::new(&p.nominal).unwrap();
        Controller::new(p, nominal)
    };
    let expected = 2.0
        * flexarm::control::stability::z_norm_max(&c)
        * flexarm::control::fuzzy::max_slope_in_s_dot(&c.params.fuzzy, true);
    assert_eq!(g, expected, "fuzzy slope gain");
}

#[test]
fn outputs_follow_the_inputs_directly_and_do_step_stores_the_sliding_memory() {
    let s = instance("sampling");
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
fn a_restored_state_continues_bit_for_bit_including_the_sliding_memory() {
    let run = |s: &Instance, from: usize, to: usize| {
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
    let a = instance("state-a");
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
    // What a restored instance must answer before any step: the memory (s of the last sample,
    // its step) decides sdot and u_m at once.
    let probe = |s: &Instance| {
        set_state(s, [0.25, 0.2, 0.001, 0.0, 0.3, 0.2, 0.0, 0.0]);
        s.get_reals(&[
            vr::real::SDOT1,
            vr::real::SDOT2,
            vr::real::UM1,
            vr::real::UM2,
            vr::real::U1,
        ])
    };
    let at_snapshot = probe(&a);
    assert_ne!(
        at_snapshot[0], 0.0,
        "the memory is not empty at the snapshot"
    );
    let reference = run(&a, 50, 100);
    let b = instance("state-b");
    let mut st2: fmi2FMUstate = std::ptr::null_mut();
    unsafe {
        assert_eq!(
            (b.api.deserialize_fmu_state)(b.c, bytes.as_ptr() as *const fmi2Byte, size, &mut st2),
            OK
        );
        assert_eq!((b.api.set_fmu_state)(b.c, st2), OK);
        (b.api.free_fmu_state)(b.c, &mut st2);
    }
    assert_eq!(
        probe(&b),
        at_snapshot,
        "sdot and u_m right after the restore"
    );
    assert_eq!(run(&b, 50, 100), reference);
    // a plant state is not a controller state
    let plant_xml = include_str!("../../../modelDescription/RigidFlexibleArm.xml");
    let at = plant_xml.find("guid=\"").unwrap() + 6;
    let plant_guid = &plant_xml[at..at + plant_xml[at..].find('"').unwrap()];
    let pos = bytes
        .windows(md::GUID.len())
        .position(|w| w == md::GUID.as_bytes())
        .unwrap();
    let mut foreign = bytes.clone();
    foreign.splice(pos..pos + md::GUID.len(), plant_guid.bytes());
    let c = instance("state-foreign");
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
