//! RigidFlexibleArm through its C entry points agrees with the physics core: XML start values
//! are set A, a torque run equals `flexarm::arm` bit for bit, the energy ledger closes, and
//! one mode keeps the padded coordinate at zero.

mod common;
use common::*;

use flexarm::arm::{ArmModel, ArmParams, ArmRun, ArmState};
use fmi_conformance::{OK, assert_error_logged};
use fmi_slave::sys::*;
use rigid_flexible_arm::description::vr;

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
    let s = instance("starts");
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
    let s = instance("core");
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
        run.step(
            &model,
            u,
            h,
            flexarm::arm::simulator::DEFAULT_MAX_INTERNAL_STEP,
            t,
        )
        .unwrap();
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
    // the derived outputs, from the core's functions with the XML's start values of alpha
    // (0.7), thickness (1.5 mm) and the gauges (0.02 m, 0.25 m)
    let derived = s.get_reals(&[
        vr::real::X_TIP,
        vr::real::Y_TIP,
        vr::real::Y1,
        vr::real::Y2,
        vr::real::STRAIN1,
        vr::real::STRAIN2,
    ]);
    let tip = model.tip_position(&run.state.pos);
    let y = model.redefined_output(&run.state.pos, 0.7);
    let strain = |x: f64| 0.5 * 1.5e-3 * model.curvature(x, &run.state.q());
    assert_eq!(
        derived,
        [tip[0], tip[1], y[0], y[1], strain(0.02), strain(0.25)]
    );
    assert!(
        derived[4] != 0.0 && derived[4] != derived[5],
        "the gauges see the bending"
    );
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
    let s = instance("one-mode");
    assert_eq!(s.set_integer(vr::integer::N_MODES, 1), OK);
    s.initialize();
    assert_eq!(s.set_real(vr::real::U2, 0.1), OK);
    for k in 0..100 {
        assert_eq!(s.do_step(k as f64 * 0.002, 0.002), OK);
    }
    assert_eq!(s.get_real(vr::real::Q2).unwrap(), 0.0);
    assert_eq!(s.get_real(vr::real::DQ2).unwrap(), 0.0);
    assert!(s.get_real(vr::real::Q1).unwrap() != 0.0);
    for bad in [0, 7, -1] {
        let s = instance(&format!("n-modes-{bad}"));
        let st = s.set_integer(vr::integer::N_MODES, bad);
        assert_error_logged(&s, st, &["fmi2SetInteger", "n_modes", &bad.to_string()]);
    }
}

#[test]
fn reset_returns_to_start_values() {
    let s = instance("reset");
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
fn six_modes_with_stiffening_equal_the_physics_core_bit_for_bit() {
    let s = instance("truth");
    assert_eq!(s.set_integer(vr::integer::N_MODES, 6), OK);
    assert_eq!(s.set_boolean(vr::boolean::GEOMETRIC_STIFFENING, true), OK);
    assert_eq!(s.set_real(vr::real::Q5_0, 1e-4), OK);
    assert_eq!(s.set_real(vr::real::DQ6_0, -2e-3), OK);
    assert_eq!(s.set_real(vr::real::ZETA4, 0.05), OK);
    s.initialize();
    assert!(
        s.get_boolean(vr::boolean::GEOMETRIC_STIFFENING)
            .unwrap_or_else(|e| panic!("{e}: {}", s.log.dump()))
    );
    let mut p = ArmParams::set_a();
    p.n_modes = 6;
    p.geometric_stiffening = true;
    p.zeta[3] = 0.05;
    let model = ArmModel::new(&p).unwrap();
    let mut init = ArmState::at_rest();
    init.pos[6] = 1e-4;
    init.vel[7] = -2e-3;
    let mut run = ArmRun::new(&model, init, 0.1);
    let two_pi = 2.0 * std::f64::consts::PI;
    let f = [
        vr::real::F1,
        vr::real::F2,
        vr::real::F3,
        vr::real::F4,
        vr::real::F5,
        vr::real::F6,
    ];
    assert_eq!(
        s.get_reals(&f),
        model.mode_frequencies().map(|w| w / two_pi).to_vec()
    );
    // stiffening: Kg - Mb is positive definite, so no softening rate
    let soft = s.get_real(vr::real::OMEGA_SOFT);
    assert!(soft.is_ok_and(|w| w > 1e6), "{soft:?}: {}", s.log.dump());
    for k in 0..250 {
        let t = k as f64 * 0.002;
        assert_eq!(s.set_real(vr::real::U2, 0.3), OK);
        assert_eq!(s.do_step(t, 0.002), OK, "{}", s.log.dump());
        run.step(
            &model,
            [0.0, 0.3],
            0.002,
            flexarm::arm::simulator::DEFAULT_MAX_INTERNAL_STEP,
            t,
        )
        .unwrap();
    }
    let q = [
        vr::real::Q1,
        vr::real::Q2,
        vr::real::Q3,
        vr::real::Q4,
        vr::real::Q5,
        vr::real::Q6,
    ];
    let dq = [
        vr::real::DQ1,
        vr::real::DQ2,
        vr::real::DQ3,
        vr::real::DQ4,
        vr::real::DQ5,
        vr::real::DQ6,
    ];
    assert_eq!(
        s.get_reals(&q),
        run.state.q().iter().copied().collect::<Vec<_>>()
    );
    assert_eq!(
        s.get_reals(&dq),
        run.state.q_dot().iter().copied().collect::<Vec<_>>()
    );
    assert!(run.state.pos[7] != 0.0, "mode 6 moves");
    assert_eq!(
        s.get_real(vr::real::ENERGY).unwrap(),
        model.energy(&run.state)
    );
}

#[test]
fn an_initial_value_of_a_mode_outside_the_model_is_an_error_naming_it() {
    let s = instance("q3-with-2-modes");
    assert_eq!(s.set_real(vr::real::Q3_0, 1e-3), OK);
    assert_eq!(s.setup(0.0), OK);
    let st = s.enter_init();
    assert_error_logged(&s, st, &["q3_0 = 0.001", "n_modes = 2"]);
}

/// One fmi2GetReal of every Real variable (the plant answers it in one pass, sharing the tip
/// position and the redefined outputs) gives what one call per variable gives, bit for bit, at
/// every step of a torque run, for every n_modes, before and after initialisation.
#[test]
fn one_request_of_every_real_equals_one_request_per_variable_bit_for_bit() {
    use fmi_slave::description::Fmi2Type;
    let all: Vec<u32> = rigid_flexible_arm::description::VARIABLES
        .iter()
        .filter(|v| v.ty == Fmi2Type::Real)
        .map(|v| v.vr)
        .collect();
    let bits = |xs: &[f64]| xs.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    let one_by_one = |s: &fmi_conformance::Instance| {
        all.iter()
            .map(|&v| {
                s.get_real(v)
                    .unwrap_or_else(|e| panic!("vr {v}: status {e}"))
            })
            .collect::<Vec<_>>()
    };
    for n in 1..=6 {
        let s = instance(&format!("batch-{n}"));
        assert_eq!(s.set_integer(vr::integer::N_MODES, n), OK);
        assert_eq!(s.setup(0.0), OK);
        assert_eq!(s.enter_init(), OK);
        assert_eq!(
            bits(&s.get_reals(&all)),
            bits(&one_by_one(&s)),
            "n_modes {n}, initialising"
        );
        assert_eq!(s.exit_init(), OK);
        for k in 0..50 {
            let t = k as f64 * 0.002;
            assert_eq!(s.set_real(vr::real::U1, 0.3 * (t * 9.0).sin()), OK);
            assert_eq!(s.set_real(vr::real::U2, 0.1), OK);
            assert_eq!(s.do_step(t, 0.002), OK);
            let batch = s.get_reals(&all);
            assert_eq!(bits(&batch), bits(&one_by_one(&s)), "n_modes {n}, step {k}");
        }
    }
}
