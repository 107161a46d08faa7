//! The control law without FMI (docs/controller.md): finite torques within the limits over
//! random states, and a singular Z refused.

mod common;
use common::*;

use flexarm::arm::ArmState;
use flexarm::control::stability::check_z;
use flexarm::control::{ControlInputs, Controller, Memory, Method};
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
                prop_assert!(out.u[j].abs() <= c.params.torque_limit[j]);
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
