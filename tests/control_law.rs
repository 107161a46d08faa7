//! The control law without FMI (docs/controller.md): finite torques within the limits over
//! random states (u the limited sum of its parts), each method's fuzzy path, the switching
//! function (sgn(0) = 0, the boundary layer), and a singular Z refused.

mod common;
use common::*;

use flexarm::arm::ArmState;
use flexarm::control::fuzzy::compensation;
use flexarm::control::stability::check_z;
use flexarm::control::{ControlInputs, Controller, Memory, Method, Switching};
use proptest::prelude::*;

fn arb_state() -> impl Strategy<Value = ArmState> {
    let angle = prop_oneof![Just(0.0), -10.0..10.0f64];
    let rate = prop_oneof![Just(0.0), -50.0..50.0f64];
    let q = prop_oneof![Just(0.0), -0.05..0.05f64];
    let qd = prop_oneof![Just(0.0), -5.0..5.0f64];
    (
        angle.clone(),
        angle,
        rate.clone(),
        rate,
        q.clone(),
        q,
        qd.clone(),
        qd,
    )
        .prop_map(|(a, b, c, d, e, f, g, h)| {
            let mut s = ArmState::at_rest();
            s.pos[0] = a;
            s.pos[1] = b;
            s.vel[0] = c;
            s.vel[1] = d;
            s.pos[2] = e;
            s.pos[3] = f;
            s.vel[2] = g;
            s.vel[3] = h;
            s
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, failure_persistence: None, ..ProptestConfig::default() })]
    #[test]
    fn the_law_is_finite_and_within_the_torque_limits_for_any_finite_input(
        state in arb_state(),
        yd in prop_oneof![Just([0.0, 0.0]), Just([0.5, 0.5]), any::<[i8; 2]>().prop_map(|v| [v[0] as f64 * 0.05, v[1] as f64 * 0.05])],
        s_prev in prop_oneof![Just(None), any::<[i8; 2]>().prop_map(|v| Some([v[0] as f64 * 0.1, v[1] as f64 * 0.1]))],
        method in 1..=4i32,
    ) {
        let c = controller(Method::from_index(method).unwrap());
        // e = 0 and e_dot = 0 exactly: the singular set of the printed law.
        let mut at_target = state;
        let (y, y_dot) = flexarm::control::io_form::output(&c.d, &state);
        let cases = [
            ControlInputs { state, yd, dyd: [0.0; 2], ddyd: [0.0; 2] },
            ControlInputs { state, yd: [y[0], y[1]], dyd: [y_dot[0], y_dot[1]], ddyd: [0.0; 2] },
            { at_target.vel.fill(0.0); ControlInputs { state: at_target, yd, dyd: [0.0; 2], ddyd: [0.0; 2] } },
        ];
        for inp in cases {
            let out = c.evaluate(&inp, &Memory { s_prev, h_prev: 0.002 });
            for j in 0..2 {
                prop_assert!(out.u[j].is_finite() && out.s[j].is_finite() && out.u_m[j].is_finite() && out.s_dot[j].is_finite());
                // u is the sum of its parts, limited: not just "some finite bounded number"
                let raw = out.u_ex[j] + out.u_in[j] + out.u_m[j];
                let limit = c.params.torque_limit[j];
                prop_assert_eq!(out.u[j], raw.clamp(-limit, limit));
            }
            prop_assert!(!out.invalid);
        }
    }
}

#[test]
fn check_z_refuses_a_singular_z() {
    let mut c = controller(Method::Ifntsmc);
    assert!(check_z(&c, [0.5, 0.5]).is_ok());
    // det Z is affine in alpha; find its root by bisection.
    let det = |alpha: f64, c: &mut Controller| {
        c.params.alpha = alpha;
        *c = Controller::new(c.params.clone(), c.nominal.clone());
        let mut s = ArmState::at_rest();
        s.pos[0] = 0.5;
        s.pos[1] = 0.5;
        flexarm::control::io_form::gamma_and_z(&c.nominal, &c.d, &s)
            .1
            .determinant()
    };
    let (mut lo, mut hi) = (0.5, 1.5);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if det(mid, &mut c) > 0.0 {
            lo = mid
        } else {
            hi = mid
        }
    }
    det(lo, &mut c);
    let err = check_z(&c, [0.5, 0.5]).unwrap_err();
    assert!(
        err.contains("Z is singular") && err.contains("det Z"),
        "{err}"
    );
}

/// A state away from the target with a sliding memory, so that s and s_dot are not zero.
fn moving() -> (ControlInputs, Memory) {
    let mut state = ArmState::at_rest();
    state.pos[0] = 0.2;
    state.pos[1] = 0.1;
    state.vel[0] = 0.3;
    state.vel[1] = 0.5;
    state.pos[2] = 0.004;
    let inp = ControlInputs {
        state,
        yd: [0.5, 0.5],
        dyd: [0.0; 2],
        ddyd: [0.0; 2],
    };
    (
        inp,
        Memory {
            s_prev: Some([0.28, 0.35]),
            h_prev: 0.002,
        },
    )
}

#[test]
fn each_method_uses_its_own_fuzzy_path() {
    let (inp, mem) = moving();
    let out = |m: Method| controller(m).evaluate(&inp, &mem);
    let (n, f, i) = (
        out(Method::Ntsmc),
        out(Method::Fntsmc),
        out(Method::Ifntsmc),
    );
    assert_eq!(out(Method::Smc).u_m, [0.0; 2]);
    assert_eq!(n.u_m, [0.0; 2], "NTSMC has no fuzzy compensator");
    let p = &controller(Method::Fntsmc).params.fuzzy;
    for j in 0..2 {
        assert!(f.s_dot[j] != 0.0 && f.s[j] != 0.0);
        // FNTSMC: fixed universes; IFNTSMC: variable universes (values in tests/fuzzy_compensator.rs)
        assert_eq!(
            f.u_m[j],
            compensation(f.s[j], f.s_dot[j], p, false),
            "joint {j}"
        );
        assert_eq!(
            i.u_m[j],
            compensation(i.s[j], i.s_dot[j], p, true),
            "joint {j}"
        );
        assert!(f.u_m[j] != 0.0 && i.u_m[j] != 0.0 && f.u_m[j] != i.u_m[j]);
        // u_m enters the torque, outside Z^-1 (the paper's structure)
        assert_eq!(f.u[j], f.u_ex[j] + f.u_in[j] + f.u_m[j]);
        assert_eq!(
            f.u_ex[j], n.u_ex[j],
            "u_ex does not depend on the fuzzy path"
        );
    }
}

#[test]
fn at_rest_on_the_target_the_law_applies_no_torque() {
    // e = 0, e_dot = 0, q = 0: s = 0, Gamma = 0, so u = Z^-1 eps sw(0) must be 0: sgn(0) = 0.
    for method in [Method::Smc, Method::Ntsmc, Method::Fntsmc, Method::Ifntsmc] {
        let c = controller(method);
        let mut state = ArmState::at_rest();
        state.pos[0] = 0.5;
        state.pos[1] = 0.5;
        let inp = ControlInputs {
            state,
            yd: [0.5, 0.5],
            dyd: [0.0; 2],
            ddyd: [0.0; 2],
        };
        let out = c.evaluate(
            &inp,
            &Memory {
                s_prev: Some([0.0; 2]),
                h_prev: 0.002,
            },
        );
        assert_eq!(out.s, [0.0; 2], "{}", method.name());
        assert_eq!(out.u, [0.0; 2], "{}: {:?}", method.name(), out);
    }
}

#[test]
fn the_boundary_layer_replaces_sgn_inside_the_layer_only() {
    let (inp, mem) = moving();
    let sign = controller(Method::Ntsmc);
    let with_phi = |phi: f64| {
        let mut c = sign.clone();
        c.params.switching = Switching::BoundaryLayer { phi };
        c.evaluate(&inp, &mem)
    };
    let s = sign.evaluate(&inp, &mem);
    // a layer much wider than |s| scales the switching term down: u changes
    let wide = with_phi(100.0 * s.s[0].abs().max(s.s[1].abs()));
    assert!(
        wide.u_ex != s.u_ex,
        "boundary layer inside |s| < phi must differ from sgn"
    );
    // a layer much thinner than |s| is sgn(s) there: u is the same
    let thin = with_phi(1e-6 * s.s[0].abs().min(s.s[1].abs()));
    for j in 0..2 {
        assert!((thin.u_ex[j] - s.u_ex[j]).abs() <= 1e-12 * s.u_ex[j].abs().max(1.0));
    }
}

#[test]
fn a_memory_without_a_step_length_gives_no_s_dot() {
    // s_dot is the backward difference (s - s_prev) / h_prev; a memory whose step length is
    // not positive (never produced by commit, but constructible) must give s_dot = 0, not a
    // division by zero.
    let (inp, _) = moving();
    let c = controller(Method::Ifntsmc);
    for h_prev in [0.0, -0.002] {
        let out = c.evaluate(
            &inp,
            &Memory {
                s_prev: Some([0.28, 0.35]),
                h_prev,
            },
        );
        assert_eq!(out.s_dot, [0.0; 2], "h_prev = {h_prev}");
        assert!(out.u.iter().all(|u| u.is_finite()));
    }
    let out = c.evaluate(
        &inp,
        &Memory {
            s_prev: Some([0.28, 0.35]),
            h_prev: 0.002,
        },
    );
    assert!(
        out.s_dot.iter().all(|x| *x != 0.0),
        "a positive step length gives a difference"
    );
}
