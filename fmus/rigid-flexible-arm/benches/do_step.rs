//! RigidFlexibleArm.fmu's fmi2DoStep of 2 ms through its C entry points (in-process), for
//! every n_modes, with the inputs set each step as a master does.

use criterion::{Criterion, criterion_group, criterion_main};
use fmi2_slave::conformance::{OK, Slave};
use rigid_flexible_arm::description::{self as md, vr};

fn do_step(c: &mut Criterion) {
    for n in 1..=6 {
        let s = Slave::new(fmi2_slave::fmi2_api!(rigid_flexible_arm), "bench", md::GUID);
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

criterion_group!(benches, do_step);
criterion_main!(benches);
