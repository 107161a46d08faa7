//! The geometrically exact arm (docs/exact-model.md): its mass matrix against the kinetic energy
//! of the centreline computed by brute force, its velocity terms against the Christoffel form,
//! the small-deflection limit against the assumed-modes model, the clamped frequencies, the
//! energy ledger and the refusals.

mod common;
use common::*;

use flexarm::arm::exact::{ExactModel, ExactRun, StructuralDamping};
use flexarm::arm::simulator::{ArmRun, StepLimits};
use flexarm::arm::{ArmModel, ArmParams, ArmState, DOF, GMat, GVec, MAX_MODES};
use nalgebra::DMatrix;

fn exact(n: usize) -> ExactModel {
    let mut p = ArmParams::set_a();
    p.n_modes = n;
    ExactModel::new(&p, StructuralDamping::Modal, 16).unwrap()
}

/// A large deflection: the first shape function alone turns the tip by about 0.8 rad.
fn bent(n: usize) -> ArmState {
    let mut s = excited_state();
    s.pos[2] = 0.3;
    for k in 1..MAX_MODES {
        s.pos[2 + k] = 0.02 / (k * k) as f64 * if k % 2 == 0 { 1.0 } else { -1.0 };
        s.vel[2 + k] = 0.3 / k as f64;
    }
    s.vel[2] = -0.7;
    for k in n..MAX_MODES {
        s.pos[2 + k] = 0.0;
        s.vel[2 + k] = 0.0;
    }
    s
}

fn dm_dq(m: &ExactModel, pos: &GVec, i: usize) -> GMat {
    let h = 1e-6;
    let mut p = *pos;
    p[i] += h;
    let plus = m.mass_matrix(&p);
    p[i] -= 2.0 * h;
    let minus = m.mass_matrix(&p);
    (plus - minus) / (2.0 * h)
}

/// The kinetic energy of the arm at `s` by brute force: the centreline integrated by the
/// midpoint rule on 20 000 cells, velocities by central differences in time along Qdot, none of
/// the model's grid or Jacobians.
fn brute_force_kinetic_energy(p: &ArmParams, s: &ArmState) -> f64 {
    let modes = ArmModel::new(p).unwrap().modes;
    let cells = 20_000;
    let ds = p.l2 / cells as f64;
    let points = |pos: &GVec| -> (Vec<[f64; 2]>, f64) {
        let (th1, phi) = (pos[0], pos[0] + pos[1]);
        let slope = |x: f64| {
            (0..p.n_modes)
                .map(|i| pos[2 + i] * modes.modes[i].derivative(1, x))
                .sum::<f64>()
        };
        let mut r = [p.l1 * th1.cos(), p.l1 * th1.sin()];
        let mut out = vec![r];
        for c in 0..cells {
            let ang = phi + slope((c as f64 + 0.5) * ds);
            r = [r[0] + ds * ang.cos(), r[1] + ds * ang.sin()];
            out.push(r);
        }
        (out, phi + slope(p.l2))
    };
    let dt = 1e-6;
    let (plus, tip_plus) = points(&(s.pos + s.vel * dt));
    let (minus, tip_minus) = points(&(s.pos - s.vel * dt));
    let v = |k: usize| {
        let d = [
            (plus[k][0] - minus[k][0]) / (2.0 * dt),
            (plus[k][1] - minus[k][1]) / (2.0 * dt),
        ];
        d[0] * d[0] + d[1] * d[1]
    };
    // trapezoid over the node velocities: the beam
    let mut beam = 0.0;
    for k in 0..cells {
        beam += 0.5 * (v(k) + v(k + 1)) * ds;
    }
    let om = s.vel[0] + s.vel[1];
    let tip_rate = (tip_plus - tip_minus) / (2.0 * dt);
    0.5 * (p.j1 * s.vel[0].powi(2)
        + p.m_hub * v(0)
        + p.j_hub * om * om
        + p.rho * beam
        + p.m_tip * v(cells)
        + p.j_tip * tip_rate * tip_rate)
}

#[test]
fn the_kinetic_energy_is_that_of_the_bent_centreline() {
    for n in [1, 2, 4, 6] {
        let m = exact(n);
        let s = bent(n);
        let t = m.kinetic_energy(&s);
        let brute = brute_force_kinetic_energy(&m.params, &s);
        assert!(
            ((t - brute) / brute).abs() < 1e-7,
            "n = {n}: 1/2 Qdot' M Qdot = {t}, brute force {brute}"
        );
    }
}

#[test]
fn the_velocity_terms_are_the_christoffel_form_of_the_mass_matrix() {
    for n in [1, 2, 3, 6] {
        let m = exact(n);
        let s = bent(n);
        let (_, f) = m.mass_and_velocity_terms(&s);
        let dm: Vec<GMat> = (0..DOF).map(|i| dm_dq(&m, &s.pos, i)).collect();
        for k in 0..DOF {
            let mut c = 0.0;
            for i in 0..DOF {
                for j in 0..DOF {
                    c += (dm[i][(k, j)] - 0.5 * dm[k][(i, j)]) * s.vel[i] * s.vel[j];
                }
            }
            assert!(
                (f[k] - c).abs() < 1e-7 * (1.0 + c.abs()),
                "n = {n}: F[{k}] = {} vs Christoffel {c}",
                f[k]
            );
        }
    }
}

/// The torque profile of the tests: a push and a brake on both joints, then free motion.
fn push(t: f64, scale: f64) -> [f64; 2] {
    let u = if t < 0.2 {
        3.0
    } else if t < 0.4 {
        -3.0
    } else {
        0.0
    };
    [u * scale, 0.5 * u * scale]
}

/// w_tip every 2 ms over `seconds` of the push, undamped, with sub-steps of at most `h`.
fn exact_tip_history(n: usize, nodes: usize, h: f64, scale: f64, seconds: f64) -> Vec<f64> {
    let mut p = ArmParams::set_a().undamped();
    p.n_modes = n;
    let m = ExactModel::new(&p, StructuralDamping::Modal, nodes).unwrap();
    let mut run = ExactRun::new(ArmState::at_rest());
    let limits = StepLimits::with_max_internal_step(h);
    let dt = 0.002;
    (0..(seconds / dt).round() as usize)
        .map(|k| {
            let t = k as f64 * dt;
            run.step(&m, push(t, scale), dt, &limits, t).unwrap();
            ExactModel::tip_in_hub_frame(&m.shape(&run.state.pos))[1]
        })
        .collect()
}

fn am_tip_history(n: usize, scale: f64, seconds: f64) -> Vec<f64> {
    let mut p = ArmParams::set_a().undamped();
    p.n_modes = n;
    let m = ArmModel::new(&p).unwrap();
    let mut run = ArmRun::new(&m, ArmState::at_rest(), 0.1);
    let dt = 0.002;
    (0..(seconds / dt).round() as usize)
        .map(|k| {
            let t = k as f64 * dt;
            run.step(&m, push(t, scale), dt, 1e-3, t).unwrap();
            m.tip_deflection(&run.state.q())
        })
        .collect()
}

/// max |a - b| over the peak of |b|.
fn relative_error(a: &[f64], b: &[f64]) -> f64 {
    let peak = b.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / peak
}

#[test]
fn in_the_small_deflection_limit_it_is_the_assumed_modes_model() {
    // peak w 0.43 mm (w / L2 ~ 1e-3): the geometric terms are of order (w/L2)^2
    for n in [2, 6] {
        let exact = exact_tip_history(n, 16, 1e-3, 3e-3, 1.0);
        let am = am_tip_history(n, 3e-3, 1.0);
        let peak = am.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let e = relative_error(&exact, &am);
        println!("n = {n}: peak w {peak:.3e} m, exact vs assumed modes {e:.2e} of the peak");
        assert!(peak > 3e-4 && peak < 1e-3, "peak {peak}");
        assert!(e < 2e-5, "n = {n}: {e:e}");
    }
    // and at 0.14 m (w / L2 = 0.28) the two differ by percent: the geometry the exact model adds
    let big = relative_error(
        &am_tip_history(6, 1.0, 1.0),
        &exact_tip_history(6, 16, 1e-3, 1.0, 1.0),
    );
    assert!(big > 0.01, "{big}");
}

#[test]
fn the_clamped_frequencies_are_those_of_the_beam_with_tip_mass_and_inertia() {
    // the a-block of M at rest against K: the beam clamped at the hub (joints locked)
    let m = exact(6);
    let mass = m.mass_matrix(&GVec::zeros());
    let k = &m.linear.ints.k;
    let maa = DMatrix::from_fn(6, 6, |i, j| mass[(2 + i, 2 + j)]);
    let kaa = DMatrix::from_fn(6, 6, |i, j| k[(i, j)]);
    let l = maa.clone().cholesky().unwrap().l();
    let li = l.try_inverse().unwrap();
    let a = &li * kaa * li.transpose();
    let mut ev: Vec<f64> = ((&a + a.transpose()) * 0.5)
        .symmetric_eigenvalues()
        .iter()
        .map(|x| x.sqrt() / (2.0 * std::f64::consts::PI))
        .collect();
    ev.sort_by(f64::total_cmp);
    println!("clamped frequencies (Hz): {ev:?}");
    // a converged cable-element model of the same beam: 2.17833 and 15.9145 Hz
    assert!((ev[0] - 2.17833).abs() < 5e-5, "{}", ev[0]);
    assert!((ev[1] - 15.9145).abs() < 5e-4, "{}", ev[1]);
}

/// max |H - H0 - (W - D)| / H0 over `seconds` from the bent state.
fn ledger_error(p: &ArmParams, h: f64, seconds: f64, tau: [f64; 2]) -> f64 {
    let m = ExactModel::new(p, StructuralDamping::Modal, 12).unwrap();
    let s0 = bent(p.n_modes);
    let h0 = m.energy(&s0);
    let mut run = ExactRun::new(s0);
    let limits = StepLimits::with_max_internal_step(h);
    let dt = 0.002;
    let mut worst: f64 = 0.0;
    for k in 0..(seconds / dt).round() as usize {
        run.step(&m, tau, dt, &limits, k as f64 * dt).unwrap();
        let balance = m.energy(&run.state) - h0 - (run.ledger.work_input - run.ledger.dissipated);
        worst = worst.max(balance.abs() / h0);
    }
    worst
}

#[test]
fn the_energy_ledger_closes_and_its_error_falls_at_the_integrators_order() {
    let mut p = ArmParams::set_a().undamped();
    p.n_modes = 2;
    let coarse = ledger_error(&p, 2e-3, 2.0, [0.0, 0.0]);
    let fine = ledger_error(&p, 1e-3, 2.0, [0.0, 0.0]);
    let order = (coarse / fine).log2();
    println!("free undamped drift: h 2 ms {coarse:.2e}, 1 ms {fine:.2e}, order {order:.2}");
    assert!(fine < 1e-8, "{fine:e}");
    assert!((5.5..7.7).contains(&order), "order {order}");
    // damped, Kelvin-Voigt too, with torques: H - H0 = W - D
    for law in [StructuralDamping::Modal, StructuralDamping::KelvinVoigt] {
        let mut p = ArmParams::set_a();
        p.n_modes = 3;
        let m = ExactModel::new(&p, law, 12).unwrap();
        let s0 = bent(3);
        let h0 = m.energy(&s0);
        let mut run = ExactRun::new(s0);
        for k in 0..500 {
            let t = k as f64 * 0.002;
            run.step(&m, [0.4, -0.2], 0.002, &StepLimits::DEFAULT, t)
                .unwrap();
        }
        let l = &run.ledger;
        let gap = m.energy(&run.state) - h0 - (l.work_input - l.dissipated);
        assert!(
            l.dissipated > 0.01 * h0 && l.work_input.abs() > 0.0,
            "{law:?}: {l:?}"
        );
        assert!(gap.abs() < 1e-7 * h0, "{law:?}: {gap:e}");
    }
}

#[test]
fn kelvin_voigt_gives_mode_one_its_damping_ratio_and_the_others_stiffness_proportional_ones() {
    let p = ArmParams::set_a();
    let kv = ExactModel::new(&p, StructuralDamping::KelvinVoigt, 12).unwrap();
    let modal = ExactModel::new(&p, StructuralDamping::Modal, 12).unwrap();
    let mut s = ArmState::at_rest();
    let omega = kv.linear.mode_frequencies();
    for i in 0..2 {
        s.vel = GVec::zeros();
        s.vel[2 + i] = 1.0;
        let ratio = kv.dissipation_power(&s) / modal.dissipation_power(&s);
        let expected = if i == 0 { 1.0 } else { omega[i] / omega[0] };
        assert!(
            (ratio - expected).abs() < 1e-9 * expected,
            "mode {}: {ratio}",
            i + 1
        );
    }
}

#[test]
fn the_solution_converges_in_shape_functions_nodes_and_step() {
    let seconds = 1.0;
    let reference = exact_tip_history(6, 16, 1e-4, 1.0, seconds);
    let by_modes: Vec<f64> = (2..=5)
        .map(|n| relative_error(&exact_tip_history(n, 12, 1e-3, 1.0, seconds), &reference))
        .collect();
    println!("error against 6 shape functions, 16 nodes, 0.1 ms: n = 2..5 {by_modes:?}");
    for w in by_modes.windows(2) {
        assert!(w[1] < w[0], "{by_modes:?}");
    }
    assert!(
        by_modes[0] < 1e-3,
        "two shape functions are within 0.1 %: {by_modes:?}"
    );
    let nodes_6 = relative_error(&exact_tip_history(6, 6, 1e-4, 1.0, seconds), &reference);
    let nodes_12 = relative_error(&exact_tip_history(6, 12, 1e-4, 1.0, seconds), &reference);
    println!("nodes 6: {nodes_6:.2e}, 12: {nodes_12:.2e}");
    assert!(
        nodes_12 < 1e-2 * nodes_6 && nodes_12 < 1e-6,
        "{nodes_6} {nodes_12}"
    );
}

#[test]
fn bad_input_is_refused_naming_the_parameter_or_the_time() {
    let p = ArmParams::set_a();
    for nodes in [0, 3, 25] {
        let e = ExactModel::new(&p, StructuralDamping::Modal, nodes).unwrap_err();
        assert_eq!(e.parameter, "n_nodes", "{e}");
    }
    for (name, value) in [("EI", 0.0), ("rho", -1.0), ("L2", f64::NAN)] {
        let mut q = p.clone();
        q.set_real(name, 1.0).unwrap().unwrap();
        match name {
            "EI" => q.ei = value,
            "rho" => q.rho = value,
            _ => q.l2 = value,
        }
        let e = ExactModel::new(&q, StructuralDamping::Modal, 12).unwrap_err();
        assert_eq!(e.parameter, name, "{e}");
    }
    for n in [0, 7] {
        let mut q = p.clone();
        q.n_modes = n;
        assert_eq!(
            ExactModel::new(&q, StructuralDamping::Modal, 12)
                .unwrap_err()
                .parameter,
            "n_modes"
        );
    }
    // a torque that folds link 2 back through itself: an error naming the time, the state before
    // the step kept
    let m = ExactModel::new(&p, StructuralDamping::Modal, 12).unwrap();
    let mut run = ExactRun::new(ArmState::at_rest());
    let mut failure = None;
    for k in 0..2000 {
        let before = run.clone();
        match run.step(
            &m,
            [0.0, 400.0],
            0.002,
            &StepLimits::DEFAULT,
            k as f64 * 0.002,
        ) {
            Ok(()) => {}
            Err(e) => {
                assert_eq!(run, before, "the failed step changed nothing");
                failure = Some(e.to_string());
                break;
            }
        }
    }
    let message = failure.expect("400 N m on joint 2 folds link 2");
    assert!(
        message.contains("near t = ") && message.contains("half turn"),
        "{message}"
    );
    for dt in [0.0, -1.0, f64::NAN] {
        assert!(
            run.step(&m, [0.0; 2], dt, &StepLimits::DEFAULT, 0.0)
                .is_err()
        );
    }
}

#[test]
fn the_stiffened_plants_tip_includes_the_foreshortening_the_exact_model_has_to_higher_order() {
    for a1 in [0.02, 0.04] {
        let mut p = ArmParams::set_a();
        p.n_modes = 2;
        let exact = ExactModel::new(&p, StructuralDamping::Modal, 16).unwrap();
        let mut pos = GVec::zeros();
        pos[0] = 0.3;
        pos[1] = 0.4;
        pos[2] = a1;
        pos[3] = -0.1 * a1;
        let shape = exact.shape(&pos);
        let [axial, _] = ExactModel::tip_in_hub_frame(&shape);
        let shortening = axial - p.l2;
        p.geometric_stiffening = true;
        let stiff = ArmModel::new(&p).unwrap();
        let q = pos.fixed_rows::<MAX_MODES>(2).into_owned();
        let u = stiff.tip_foreshortening(&q);
        // second order in the deflection: the rest is fourth order
        println!("a1 = {a1}: exact shortening {shortening:.4e} m, -1/2 q'Gq {u:.4e} m");
        assert!(
            u < 0.0 && ((u - shortening) / shortening).abs() < a1 * a1,
            "{u} {shortening}"
        );
        // the tip position carries it along the link's axis; without stiffening it does not
        let (s12, c12) = (pos[0] + pos[1]).sin_cos();
        p.geometric_stiffening = false;
        let linear = ArmModel::new(&p).unwrap();
        let (with, without) = (stiff.tip_position(&pos), linear.tip_position(&pos));
        assert!((with[0] - without[0] - u * c12).abs() < 1e-15);
        assert!((with[1] - without[1] - u * s12).abs() < 1e-15);
        assert_eq!(linear.tip_foreshortening(&q), 0.0);
    }
}
