//! The project's packed FMUs and systems through the co-simulation engine (the engine's own
//! tests run its test FMU, not these): every system over the FMI 3.0 archives runs as over the
//! FMI 2.0 ones, bit for bit; a system mixes FMI 2.0 and 3.0 components of the arm; both
//! versions log the same; the paper's system built in code from its two FMUs with the packed
//! system's parameters runs bit for bit like the SSP.

use cosim_engine::{Execution, Output, Recorder, System, SystemBuilder, Table};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use test_support::{packed_fmu, packed_fmu3, packed_ssp, packed_ssp3, workspace_root};

/// `seconds` of `system` at 2 ms, every output of every component recorded.
fn run(system: &Path, seconds: f64) -> Table {
    let system =
        Arc::new(System::open(system).unwrap_or_else(|e| panic!("{}: {e}", system.display())));
    let mut exec = Execution::new(Arc::clone(&system), 0.002).unwrap();
    let rec = exec.add_observer(Recorder::new(&system, &Output::Memory, None).unwrap());
    exec.simulate_until(seconds, 1_000_000).unwrap();
    exec.terminate().unwrap();
    exec.remove_observer::<Recorder>(rec)
        .and_then(Recorder::into_table)
        .unwrap()
}

fn assert_bitwise_equal(a: &Table, b: &Table, what: &str) {
    assert_eq!(a.header, b.header, "{what}");
    assert!(a.columns[0].len() > 100, "{what}: a run of some length");
    for (name, (x, y)) in a.header.iter().zip(a.columns.iter().zip(&b.columns)) {
        let xb: Vec<u64> = x.iter().map(|v| v.to_bits()).collect();
        let yb: Vec<u64> = y.iter().map(|v| v.to_bits()).collect();
        assert!(xb == yb, "{what}: {name} differs");
    }
}

#[test]
fn systems_over_the_fmi3_archives_run_as_over_the_fmi2_ones_bit_for_bit() {
    for name in ["ifntsmc2", "smc2", "fntsmc2-limited", "ifntsmc2-truth"] {
        let two = run(&packed_ssp(name), 1.0);
        let three = run(&packed_ssp3(name), 1.0);
        assert_bitwise_equal(&two, &three, name);
        let theta = two.column("plant.theta1").unwrap();
        assert!(
            theta.last().unwrap() - theta[0] > 0.1,
            "{name}: the arm moves"
        );
    }
}

/// A system directory: the ifntsmc2 system with the plant and the controller archives given.
fn system_with(name: &str, plant: &Path, controller: &Path) -> PathBuf {
    let d = test_support::scratch_dir("fmi3-import", name);
    std::fs::copy(plant, d.join("resources/RigidFlexibleArm.fmu")).unwrap();
    std::fs::copy(controller, d.join("resources/IFNTSMC.fmu")).unwrap();
    let root = workspace_root();
    for e in std::fs::read_dir(root.join("systems/params")).unwrap() {
        let p = e.unwrap().path();
        std::fs::copy(&p, d.join("resources").join(p.file_name().unwrap())).unwrap();
    }
    std::fs::copy(
        root.join("systems/ifntsmc2/SystemStructure.ssd"),
        d.join("SystemStructure.ssd"),
    )
    .unwrap();
    d
}

#[test]
fn a_system_may_mix_fmi2_and_fmi3_components() {
    let reference = run(&packed_ssp("ifntsmc2"), 1.0);
    let (arm2, arm3) = (
        packed_fmu("RigidFlexibleArm"),
        packed_fmu3("RigidFlexibleArm"),
    );
    let (ctl2, ctl3) = (packed_fmu("IFNTSMC"), packed_fmu3("IFNTSMC"));
    for (name, plant, controller) in [("plant3", &arm3, &ctl2), ("controller3", &arm2, &ctl3)] {
        let d = system_with(name, plant, controller);
        assert_bitwise_equal(&reference, &run(&d, 1.0), name);
    }
}

/// What the FMUs log (warnings and information too, not only errors) is the same through
/// either version: the paper's case leaves the small-deflection domain, and both plants say so.
#[test]
fn an_fmi3_system_logs_what_its_fmi2_twin_logs() {
    let messages = |path: &Path| {
        let system = Arc::new(System::open(path).unwrap());
        let mut exec = Execution::new(Arc::clone(&system), 0.002).unwrap();
        exec.simulate_until(1.0, 1_000).unwrap();
        exec.terminate().unwrap();
        exec.take_messages()
            .messages
            .into_iter()
            .map(|m| (m.component, m.level, m.text))
            .collect::<Vec<_>>()
    };
    let two = messages(&packed_ssp("ifntsmc2"));
    assert!(
        two.iter()
            .any(|(c, l, _)| c == "plant" && l.to_string() == "WARN"),
        "{two:?}"
    );
    assert_eq!(messages(&packed_ssp3("ifntsmc2")), two);
}

const OUTPUTS: [&str; 8] = [
    "theta1", "theta2", "dtheta1", "dtheta2", "q1", "q2", "dq1", "dq2",
];

/// The paper's loop in code: plant and controller, measured outputs to the controller, the
/// torques back, the parameters of `like` (the packed system's .ssv values) set by name.
fn paper_in_code(like: &System) -> SystemBuilder {
    let mut b = SystemBuilder::new("paper");
    b.add_fmu("plant", &packed_fmu("RigidFlexibleArm"))
        .unwrap()
        .add_fmu("controller", &packed_fmu("IFNTSMC"))
        .unwrap();
    for y in OUTPUTS {
        b.connect(&format!("plant.{y}"), &format!("controller.{y}"))
            .unwrap();
    }
    b.connect("controller.u1", "plant.u1")
        .unwrap()
        .connect("controller.u2", "plant.u2")
        .unwrap();
    for c in &like.components {
        for p in &c.parameters {
            b.set_parameter(&format!("{}.{}", c.name, p.variable.name), p.value.clone())
                .unwrap();
        }
    }
    b.step_size(0.002).stop_time(2.0);
    b
}

fn run_recorded(system: System, seconds: f64, recorded: &[&str]) -> Table {
    let mut exec = Execution::new(system, 0.002).unwrap();
    let names: Vec<String> = recorded.iter().map(|s| s.to_string()).collect();
    let rec = Recorder::new(exec.system(), &Output::Memory, Some(&names)).unwrap();
    let rec = exec.add_observer(rec);
    exec.simulate_until(seconds, 10_000).unwrap();
    exec.terminate().unwrap();
    exec.remove_observer::<Recorder>(rec)
        .and_then(Recorder::into_table)
        .unwrap()
}

fn bits(t: &Table, name: &str) -> Vec<u64> {
    t.column(name)
        .unwrap()
        .iter()
        .map(|x| x.to_bits())
        .collect()
}

#[test]
fn the_paper_system_built_in_code_runs_bit_for_bit_like_its_ssp() {
    let from_ssp = System::open(&packed_ssp("ifntsmc2")).unwrap();
    let in_code = paper_in_code(&from_ssp).build().unwrap();
    assert_eq!(in_code.links.len(), from_ssp.links.len());
    for (a, b) in in_code.links.iter().zip(&from_ssp.links) {
        assert_eq!((a.from, a.to, &a.label), (b.from, b.to, &b.label));
    }
    assert_eq!(in_code.origin(), "system paper (built in code)");
    let rec = ["plant.theta2", "plant.w_tip", "controller.u2"];
    let a = run_recorded(in_code, 1.0, &rec);
    let b = run_recorded(from_ssp, 1.0, &rec);
    for r in rec {
        assert_eq!(bits(&a, r), bits(&b, r), "{r}");
    }
}
