//! RigidFlexibleArm.fmu's fmi2DoStep of 2 ms through its C entry points (in-process), for
//! every n_modes, with the inputs set each step as a master does; one fmi2GetReal of every
//! Real output after a step (what a master recording every output reads); and that fmi2GetReal
//! alone, at one point, whose time over the number of outputs is the layer's per-value cost
//! (scripts/bench.sh prints it); and through Model Exchange, one right-hand side as a solver
//! asks for it (fmi2SetContinuousStates, fmi2GetDerivatives), per n_modes.

use criterion::{Criterion, criterion_group, criterion_main};
use fmi_conformance::{Instance, OK};
use rigid_flexible_arm::description::{self as md, vr};

/// The value references of every Real output, in the order of the XML.
fn real_outputs() -> Vec<u32> {
    use fmi_slave::description::{Causality, Fmi2Type};
    md::VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Output && v.ty == Fmi2Type::Real)
        .map(|v| v.vr)
        .collect()
}

fn do_step(c: &mut Criterion) {
    for n in 1..=6 {
        let s = Instance::new(
            fmi_conformance::fmi2_api!(rigid_flexible_arm),
            "bench",
            md::GUID,
        );
        assert_eq!(s.set_integer(vr::integer::N_MODES, n), OK);
        s.initialize();
        let mut k = 0u64;
        c.bench_function(&format!("fmu/plant doStep 2 ms n_modes={n}"), |b| {
            b.iter(|| {
                let t = k as f64 * 0.002;
                assert_eq!(s.set_real(vr::real::U1, 0.01 * (t * 3.0).sin()), OK);
                assert_eq!(s.do_step(t, 0.002), OK);
                k += 1;
            })
        });
    }
}

fn get_outputs(c: &mut Criterion) {
    let s = Instance::new(
        fmi_conformance::fmi2_api!(rigid_flexible_arm),
        "bench",
        md::GUID,
    );
    s.initialize();
    let vrs = real_outputs();
    let mut out = vec![0.0; vrs.len()];
    let mut k = 0u64;
    c.bench_function(
        &format!(
            "fmu/plant doStep 2 ms + fmi2GetReal of all {} Real outputs",
            vrs.len()
        ),
        |b| {
            b.iter(|| {
                let t = k as f64 * 0.002;
                assert_eq!(s.set_real(vr::real::U1, 0.01 * (t * 3.0).sin()), OK);
                assert_eq!(s.do_step(t, 0.002), OK);
                // SAFETY: a live instance; `out` has one slot per value reference.
                let st =
                    unsafe { (s.api.get_real)(s.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
                assert_eq!(st, OK);
                k += 1;
            })
        },
    );
}

/// fmi2GetReal of every Real output at one point (no step in between: the values are the same
/// each time, the work of computing them is not cached by the plant).
fn get_outputs_alone(c: &mut Criterion) {
    let s = Instance::new(
        fmi_conformance::fmi2_api!(rigid_flexible_arm),
        "bench",
        md::GUID,
    );
    s.initialize();
    assert_eq!(s.set_real(vr::real::U1, 0.01), OK);
    assert_eq!(s.do_step(0.0, 0.002), OK);
    let vrs = real_outputs();
    let mut out = vec![0.0; vrs.len()];
    c.bench_function(
        &format!("fmu/plant fmi2GetReal of all {} Real outputs", vrs.len()),
        |b| {
            b.iter(|| {
                // SAFETY: a live instance; `out` has one slot per value reference.
                let st =
                    unsafe { (s.api.get_real)(s.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
                assert_eq!(st, OK);
                std::hint::black_box(&out);
            })
        },
    );
}

/// The same request through the FMI 3.0 entry point of the same library: fmi3GetFloat64 of
/// every Real output (their FMI 3.0 value references are the FMI 2.0 ones, so no mapping is
/// copied), to show what the FMI 3.0 layer adds per value.
fn get_outputs_alone_fmi3(c: &mut Criterion) {
    use fmi_conformance::fmi3;
    let s = fmi3::Instance::new(
        fmi_conformance::fmi3_api!(rigid_flexible_arm),
        "bench",
        md::GUID,
    );
    s.initialize(0.0);
    assert_eq!(s.set_f64(&[vr::real::U1], &[0.01]), fmi3::OK);
    assert_eq!(s.do_step(0.0, 0.002).status, fmi3::OK);
    let vrs = real_outputs();
    let mut out = vec![0.0; vrs.len()];
    let get = s.api.get_float64.unwrap();
    c.bench_function(
        &format!("fmu/plant fmi3GetFloat64 of all {} Real outputs", vrs.len()),
        |b| {
            b.iter(|| {
                // SAFETY: a live instance; `out` has one slot per value reference.
                let st = unsafe { get(s.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len()) };
                assert_eq!(st, fmi3::OK);
                std::hint::black_box(&out);
            })
        },
    );
}

/// One right-hand side through Model Exchange, as an importer's solver evaluates it: the 18
/// states set (a state moved a little each time, so nothing can be cached), the 18 derivatives
/// read. The Co-Simulation step above takes 14 right-hand sides inside the model (two RK6
/// sub-steps of 7 stages) for n_modes <= 2.
fn model_exchange_rhs(c: &mut Criterion) {
    use fmi_conformance::model_exchange;
    let t = model_exchange::Target {
        api: fmi_conformance::fmi2_api!(rigid_flexible_arm),
        me: fmi_conformance::fmi2_me_api!(rigid_flexible_arm),
        description: md::DESCRIPTION,
    };
    for n in [2, 6] {
        let m = t.instance("bench-me");
        assert_eq!(m.s.set_integer(vr::integer::N_MODES, n), OK);
        m.start(0.0);
        assert_eq!(m.s.set_real(vr::real::U1, 0.01), OK);
        let mut x = m.x().unwrap();
        let mut dx = vec![0.0; x.len()];
        let mut k = 0u64;
        c.bench_function(
            &format!("fmu/plant Model Exchange right-hand side n_modes={n}"),
            |b| {
                b.iter(|| {
                    k += 1;
                    x[1] = 1e-6 * (k % 1000) as f64;
                    // SAFETY: a live Model Exchange instance; both buffers hold one slot per state.
                    let st = unsafe {
                        (t.me.set_continuous_states)(m.s.c, x.as_ptr(), x.len());
                        (t.me.get_derivatives)(m.s.c, dx.as_mut_ptr(), dx.len())
                    };
                    assert_eq!(st, OK);
                    std::hint::black_box(&dx);
                })
            },
        );
    }
}

criterion_group!(
    benches,
    do_step,
    get_outputs,
    get_outputs_alone,
    get_outputs_alone_fmi3,
    model_exchange_rhs
);
criterion_main!(benches);
