//! The models without FMI: one communication step (RK6 sub-steps) of the arm (2 ms, every n_modes) and of the
//! exact arm (per resolution), one
//! evaluation of the control law per method, and one update of the state estimator. `bash scripts/bench.sh` runs every benchmark and
//! prints the figures side by side.

use criterion::{Criterion, criterion_group, criterion_main};
use flexarm::arm::{ArmModel, ArmParams, ArmRun, ArmState};
use flexarm::control::{ControlInputs, Controller, ControllerParams, Memory, Method};
use std::hint::black_box;

fn plant_step(c: &mut Criterion) {
    let cases = (1..=flexarm::arm::MAX_MODES)
        .map(|n| (n, false))
        .chain([(2, true), (6, true)]);
    for (n, stiffening) in cases {
        let mut p = ArmParams::set_a();
        p.n_modes = n;
        p.geometric_stiffening = stiffening;
        let model = ArmModel::new(&p).unwrap();
        let mut run = ArmRun::new(&model, ArmState::at_rest(), 0.1);
        let mut t = 0.0;
        let name = if stiffening {
            format!("core/plant step 2 ms n_modes={n} stiffened")
        } else {
            format!("core/plant step 2 ms n_modes={n}")
        };
        c.bench_function(&name, |b| {
            b.iter(|| {
                run.step(
                    &model,
                    black_box([0.01, 0.005]),
                    0.002,
                    flexarm::arm::simulator::DEFAULT_MAX_INTERNAL_STEP,
                    t,
                )
                .unwrap();
                t += 0.002;
            })
        });
    }
}

/// One 2 ms step of the exact arm (docs/exact-model.md, "Speed") per resolution, from a bent and
/// moving state so that the work is that of a large-deflection run.
fn exact_step(c: &mut Criterion) {
    use flexarm::arm::exact::{ExactModel, ExactRun, StructuralDamping};
    use flexarm::arm::simulator::StepLimits;
    for (n, nodes) in [(2, 8), (3, 8), (3, 12), (4, 12), (6, 16)] {
        let mut p = ArmParams::set_a();
        p.n_modes = n;
        let model = ExactModel::new(&p, StructuralDamping::Modal, nodes).unwrap();
        let mut start = ArmState::at_rest();
        start.pos[2] = 0.15;
        start.vel[0] = 1.0;
        let mut run = ExactRun::new(start);
        let mut t = 0.0;
        c.bench_function(
            &format!("core/exact arm step 2 ms n_modes={n} n_nodes={nodes}"),
            |b| {
                b.iter(|| {
                    run.step(
                        &model,
                        black_box([0.01, 0.005]),
                        0.002,
                        &StepLimits::DEFAULT,
                        t,
                    )
                    .unwrap();
                    t += 0.002;
                })
            },
        );
    }
}

fn controller_evaluation(c: &mut Criterion) {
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
    let mem = Memory {
        s_prev: Some([0.28, 0.35]),
        h_prev: 0.002,
    };
    for method in [Method::Smc, Method::Ntsmc, Method::Fntsmc, Method::Ifntsmc] {
        let mut p = ControllerParams::paper_two_mode();
        p.method = method;
        let nominal = ArmModel::new(&p.nominal).unwrap();
        let ctl = Controller::new(p, nominal);
        c.bench_function(
            &format!("core/controller evaluate {}", method.name()),
            |b| b.iter(|| ctl.evaluate(black_box(&inp), black_box(&mem))),
        );
    }
}

fn estimator_update(c: &mut Criterion) {
    use flexarm::estimator::{EstimatorMemory, EstimatorParams, StateEstimator};
    let model = ArmModel::new(&ArmParams::set_a()).unwrap();
    let est = StateEstimator::new(
        &model,
        &EstimatorParams {
            thickness: 0.0015,
            gauge_x: [0.02, 0.25],
            cutoff_hz: 50.0,
        },
    )
    .unwrap();
    let (_, mem) = est.estimate(
        [0.1, 0.2],
        [1e-4, -2e-5],
        0.002,
        &EstimatorMemory::default(),
    );
    c.bench_function("core/state estimator update", |b| {
        b.iter(|| {
            est.estimate(
                black_box([0.1002, 0.2001]),
                black_box([1.01e-4, -2.1e-5]),
                0.002,
                black_box(&mem),
            )
        })
    });
}

criterion_group!(
    benches,
    plant_step,
    exact_step,
    controller_evaluation,
    estimator_update
);
criterion_main!(benches);
