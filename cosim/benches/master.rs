//! The master on the shipped ifntsmc2 system: runs of 0.2 s and 2.2 s recording only time (the
//! stepping and propagation cost), every output to CSV and every output to Parquet; opening
//! and loading the .ssp alone; and the paper's 5 s case end to end from the .ssp archive to a
//! CSV and to a Parquet file. Needs `cargo run --release -p fmu-pack` (scripts/bench.sh does it).
// The bare loop calls the FMUs' C entry points directly: the floor any master is measured against.
#![allow(unsafe_code)]

use cosim_engine::{RunOptions, System, run, ssp};
use criterion::{Criterion, criterion_group, criterion_main};
use std::path::PathBuf;
use std::sync::Arc;

fn system_path() -> PathBuf {
    test_support::packed_ssp("ifntsmc2")
}

fn options(stop: f64, variables: Option<Vec<String>>) -> RunOptions {
    RunOptions {
        stop,
        variables,
        ..RunOptions::default()
    }
}

fn master(c: &mut Criterion) {
    let path = system_path();
    assert!(
        path.exists(),
        "{} is missing: run `cargo run --release -p fmu-pack`",
        path.display()
    );
    let out = std::env::temp_dir().join(format!("flexarm-bench-{}.csv", std::process::id()));
    let system = Arc::new(System::resolve(ssp::open(&path).unwrap()).unwrap());
    let mut g = c.benchmark_group("master");
    g.sample_size(20);
    // Two lengths per recording mode: the difference divided by 1000 steps is the cost of a
    // step without instantiation and initialisation (which includes the controller's
    // closed-loop check).
    let out_pq = out.with_extension("parquet");
    for (label, vars, file) in [
        ("time only", Some(Vec::new()), &out),
        ("every output", None, &out),
        ("every output to Parquet", None, &out_pq),
    ] {
        for stop in [0.2, 2.2] {
            g.bench_function(format!("run of {stop} s, recording {label}"), |b| {
                b.iter(|| run(Arc::clone(&system), &options(stop, vars.clone()), file).unwrap())
            });
        }
    }
    g.bench_function("open and load the .ssp (unpack, parse, dlopen)", |b| {
        b.iter(|| System::resolve(ssp::open(&path).unwrap()).unwrap())
    });
    for (label, file) in [("CSV", &out), ("Parquet", &out_pq)] {
        g.bench_function(format!("5 s paper case end to end, .ssp to {label}"), |b| {
            b.iter(|| {
                let system = System::resolve(ssp::open(&path).unwrap()).unwrap();
                run(system, &options(5.0, None), file).unwrap()
            })
        });
    }
    g.finish();
    for f in [&out, &out_pq] {
        let _ = std::fs::remove_file(f);
        let _ = std::fs::remove_file(f.with_extension("log"));
    }
}

/// The floor any master can reach: both FMU libraries loaded with dlopen and the
/// Gauss-Seidel exchange written out by hand over their C entry points (8 plant outputs to the
/// controller, 2 torques back, two doSteps per step), nothing recorded; runs of 0.2 s and
/// 2.2 s from fmi2Reset.
fn bare_loop(c: &mut Criterion) {
    use fmi_conformance::{Instance, LoadedFmu, OK};
    let lib = |name: &str| {
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("../target/release/lib{name}.so"))
    };
    let xml = |name: &str| {
        std::fs::read_to_string(
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("../modelDescription/{name}")),
        )
        .unwrap()
    };
    let (plant_xml, ctl_xml) = (xml("RigidFlexibleArm.xml"), xml("IFNTSMC.xml"));
    let guid = |text: &str| {
        let doc = roxmltree::Document::parse(text).unwrap();
        doc.root_element().attribute("guid").unwrap().to_string()
    };
    let vrs = |text: &str, names: &[&str]| -> Vec<u32> {
        let doc = roxmltree::Document::parse(text).unwrap();
        names
            .iter()
            .map(|n| {
                doc.descendants()
                    .find(|v| v.has_tag_name("ScalarVariable") && v.attribute("name") == Some(n))
                    .and_then(|v| v.attribute("valueReference"))
                    .unwrap()
                    .parse()
                    .unwrap()
            })
            .collect()
    };
    // SAFETY: the project's own FMU libraries, built by fmu-pack.
    let (plant_lib, ctl_lib) = unsafe {
        (
            LoadedFmu::load(&lib("rigid_flexible_arm")).unwrap(),
            LoadedFmu::load(&lib("ifntsmc")).unwrap(),
        )
    };
    let plant = Instance::new(plant_lib.fmi2().unwrap(), "plant", &guid(&plant_xml));
    let ctl = Instance::new(ctl_lib.fmi2().unwrap(), "controller", &guid(&ctl_xml));
    let state = [
        "theta1", "theta2", "dtheta1", "dtheta2", "q1", "q2", "dq1", "dq2",
    ];
    let (plant_out, ctl_in) = (vrs(&plant_xml, &state), vrs(&ctl_xml, &state));
    let (u_ctl, u_plant) = (vrs(&ctl_xml, &["u1", "u2"]), vrs(&plant_xml, &["u1", "u2"]));
    let mut x = vec![0.0; 8];
    let mut u = [0.0; 2];
    // One Gauss-Seidel exchange: plant state to the controller, torques back.
    let mut exchange = || {
        // SAFETY: live instances; arrays of the stated lengths.
        unsafe {
            assert_eq!(
                (plant.api.get_real)(plant.c, plant_out.as_ptr(), 8, x.as_mut_ptr()),
                OK
            );
            assert_eq!(
                (ctl.api.set_real)(ctl.c, ctl_in.as_ptr(), 8, x.as_ptr()),
                OK
            );
            assert_eq!(
                (ctl.api.get_real)(ctl.c, u_ctl.as_ptr(), 2, u.as_mut_ptr()),
                OK
            );
            assert_eq!(
                (plant.api.set_real)(plant.c, u_plant.as_ptr(), 2, u.as_ptr()),
                OK
            );
        }
    };
    // Runs of 0.2 s and 2.2 s from a reset, as the master's: the difference over 1000 steps
    // is the cost of a step along the same trajectory (the first seconds of the step
    // response cost more per step than the arm at rest).
    let mut g = c.benchmark_group("bare loop");
    g.sample_size(20);
    for stop in [0.2, 2.2] {
        g.bench_function(
            format!("run of {stop} s of plant + IFNTSMC over the C ABI"),
            |b| {
                b.iter(|| {
                    for s in [&plant, &ctl] {
                        assert_eq!(s.reset(), OK);
                        assert_eq!(s.setup(0.0), OK);
                        assert_eq!(s.enter_init(), OK);
                    }
                    exchange();
                    for s in [&plant, &ctl] {
                        assert_eq!(s.exit_init(), OK);
                    }
                    let steps = (stop / 0.002f64).round() as usize;
                    for k in 0..steps {
                        let t = k as f64 * 0.002;
                        exchange();
                        // fmi2Warning (1) when the plant enters a validity episode
                        assert!(ctl.do_step(t, 0.002) <= 1);
                        assert!(plant.do_step(t, 0.002) <= 1);
                    }
                })
            },
        );
    }
    g.finish();
}

criterion_group!(benches, master, bare_loop);
criterion_main!(benches);
