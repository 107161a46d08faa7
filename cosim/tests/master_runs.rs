//! The master on the assembled systems: Jacobi ordering runs and differs from Gauss-Seidel by
//! the one-sample delay it adds; real-time pacing reports its statistics; every subcommand has
//! --help. (Gauss-Seidel against fmpy: tests/fmpy/test_systems.py.)

use std::sync::Arc;
use test_support::packed_ssp as ssp;

fn run(args: &[&str]) -> (bool, String, String) {
    let r = test_support::run(env!("CARGO_BIN_EXE_flexarm-cosim"), args);
    (r.success, r.stdout, r.stderr)
}

fn column(csv: &str, name: &str) -> Vec<f64> {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let k = header.iter().position(|h| *h == name).unwrap();
    lines
        .map(|l| l.split(',').nth(k).unwrap().parse().unwrap())
        .collect()
}

#[test]
fn jacobi_runs_and_feeds_the_plant_the_previous_samples_torque() {
    let dir = test_support::scratch_dir("flexarm-master-runs", "jacobi");
    let (gs, js) = (dir.join("gs.csv"), dir.join("jacobi.csv"));
    // NTSMC: its torque does not depend on the controller's memory, so under Jacobi the
    // plant's torque at sample k is exactly the controller's torque of sample k - 1.
    let sys = ssp("ntsmc2");
    let s = sys.to_str().unwrap();
    let vars = "--variables=plant.u1,controller.u1,plant.theta2";
    let (ok, out, err) = run(&[
        "simulate",
        s,
        "--stop",
        "1.0",
        vars,
        "--out",
        gs.to_str().unwrap(),
    ]);
    assert!(ok && out.contains("(propagating)"), "{err}");
    let (ok, out, err) = run(&[
        "simulate",
        s,
        "--stop",
        "1.0",
        vars,
        "--algorithm",
        "jacobi",
        "--out",
        js.to_str().unwrap(),
    ]);
    assert!(ok && out.contains("(jacobi)"), "{err}");
    // the older option name, by its old meaning
    let old = dir.join("old-jacobi.csv");
    let (ok, _, err) = run(&[
        "simulate",
        s,
        "--stop",
        "1.0",
        vars,
        "--ordering",
        "jacobi",
        "--out",
        old.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    assert_eq!(
        std::fs::read_to_string(&old).unwrap(),
        std::fs::read_to_string(&js).unwrap()
    );
    let (a, b) = (
        std::fs::read_to_string(gs).unwrap(),
        std::fs::read_to_string(js).unwrap(),
    );
    let (ua, ub) = (column(&a, "plant.u1"), column(&b, "plant.u1"));
    // Gauss-Seidel: the plant gets the torque computed from its own current outputs. Jacobi:
    // the torque read before the controller's inputs were updated, i.e. from the previous sample.
    assert_eq!(ua, column(&a, "controller.u1"));
    let cb = column(&b, "controller.u1");
    assert_eq!(
        ub[0], cb[0],
        "initialisation propagates in dependency order for both"
    );
    assert!(ub[1..].iter().zip(&cb[1..]).all(|(p, c)| p != c));
    assert_eq!(
        &ub[1..],
        &cb[..cb.len() - 1],
        "Jacobi delays the torque by exactly one sample"
    );
    let (ta, tb) = (column(&a, "plant.theta2"), column(&b, "plant.theta2"));
    assert!(ta.last() != tb.last() && (ta.last().unwrap() - tb.last().unwrap()).abs() < 0.05);
    let (ok, _, err) = run(&["simulate", s, "--ordering", "sideways"]);
    assert!(!ok && err.contains("unknown ordering"));
    let (ok, _, err) = run(&["simulate", s, "--algorithm", "sideways"]);
    assert!(
        !ok && err.contains("unknown algorithm \"sideways\""),
        "{err}"
    );
    let bad_out = dir.join("bad.csv");
    let (ok, _, err) = run(&[
        "simulate",
        s,
        "--variables=plant.nothing",
        "--out",
        bad_out.to_str().unwrap(),
    ]);
    assert!(
        !ok && err.contains("plant has no variable nothing"),
        "{err}"
    );
}

#[test]
fn real_time_pacing_reports_step_statistics() {
    let out_csv = test_support::scratch_dir("flexarm-master-runs", "realtime").join("rt.csv");
    let (ok, out, err) = run(&[
        "simulate",
        ssp("ifntsmc2").to_str().unwrap(),
        "--stop",
        "0.2",
        "--realtime",
        "2.0",
        "--out",
        out_csv.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    assert!(
        out.contains("real-time factor 2: ") && out.contains("overruns") && out.contains("p99"),
        "{out}"
    );
    // 0.2 s simulated at twice real time cannot take less than 0.1 s of wall time (unpaced,
    // the run takes about 1 ms)
    let wall: f64 = out
        .split(" s wall")
        .next()
        .and_then(|head| head.rsplit(' ').next())
        .and_then(|w| w.parse().ok())
        .unwrap_or_else(|| panic!("no wall time in {out}"));
    assert!(wall >= 0.099, "paced run took {wall} s");
}

#[test]
fn every_subcommand_has_help() {
    for sub in ["simulate", "pulse", "loop", "tune"] {
        let (ok, out, _) = run(&[sub, "--help"]);
        assert!(ok && out.contains("Usage"), "{sub} --help: {out}");
    }
}

/// Pacing, through the library: each step waits until its due time (k + 1) h / f after the
/// start, so 0.2 s simulated at half real time (f = 0.5) takes at least 0.4 s of wall time,
/// with at most 30 of the 100 steps late even on a busy machine (a step has 4 ms and takes
/// about 10 us; sleeping too long makes 95 late); at a factor no machine keeps up with (1e9:
/// 2 ps per step) every step is counted as an overrun. Wall time is bounded from below only,
/// and the bound on late steps is loose, so the test does not depend on the machine's speed.
#[test]
fn pacing_waits_for_each_steps_due_time_and_counts_overruns() {
    use cosim_engine::{Execution, Output, RunOptions, System, run_on};
    let system = Arc::new(System::open(&ssp("ifntsmc2")).unwrap());
    let options = |f: f64| RunOptions {
        stop: 0.2,
        realtime: Some(f),
        variables: Some(vec!["plant.theta2".into()]),
        ..RunOptions::default()
    };
    let mut exec = Execution::new(Arc::clone(&system), 0.002).unwrap();
    // The wall time around the whole run: the pacing's clock starts inside the initialisation
    // (at the observers' `started`), before the report's `wall` does, so only a clock started
    // before the run is sure to see the full 0.4 s (the report's fell 0.4 ms short once).
    let before = std::time::Instant::now();
    let (paced, _) = run_on(&mut exec, &options(0.5), &Output::Memory).unwrap();
    let wall = before.elapsed();
    assert_eq!(paced.steps, 100);
    assert!(
        wall >= std::time::Duration::from_millis(400),
        "0.2 s at f = 0.5 took {wall:?}"
    );
    assert!(paced.overruns <= 30, "{} of 100 steps late", paced.overruns);
    let (hopeless, _) = run_on(&mut exec, &options(1e9), &Output::Memory).unwrap();
    assert_eq!(hopeless.overruns, 100, "every step is late at f = 1e9");
}
