//! `flexarm-cosim simulate X.fmu`: a bare FMU is a system of one component named after the
//! file, run on its DefaultExperiment (the test FMUs Tiny and Counter, FMI 2.0 and 3.0);
//! `--set` gives an input its start value; an FMU that ends the simulation ends the run with
//! exit 0, the end point recorded and the reason printed.

fn simulate(args: &[&str]) -> test_support::Run {
    let mut all = vec!["simulate"];
    all.extend_from_slice(args);
    test_support::run(env!("CARGO_BIN_EXE_flexarm-cosim"), &all)
}

fn column(csv: &str, name: &str) -> Vec<f64> {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let i = header
        .iter()
        .position(|h| *h == name)
        .unwrap_or_else(|| panic!("no {name} in {header:?}"));
    lines
        .map(|l| l.split(',').nth(i).unwrap().parse().unwrap())
        .collect()
}

#[test]
fn a_bare_fmu_runs_on_its_default_experiment_with_an_input_set() {
    let d = test_support::scratch_dir("bare-fmu", "tiny");
    for (v, fmu) in [
        (2, test_support::test_fmu("Tiny")),
        (3, test_support::test_fmu3("Tiny")),
    ] {
        let out = d.join(format!("tiny{v}.csv"));
        let r = simulate(&[
            fmu.to_str().unwrap(),
            "--set",
            "Tiny.u=1",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(r.success, "FMI {v}: {}", r.stderr);
        assert!(r.stdout.contains("100 steps of 0.01 s"), "{}", r.stdout);
        let csv = std::fs::read_to_string(&out).unwrap();
        let t = column(&csv, "time");
        let x = column(&csv, "Tiny.x");
        assert_eq!(t.len(), 101);
        // the exact solution of x' = 2 (1 - x), x(0) = 0, at t = 1
        let want = 1.0 - (-2.0f64).exp();
        assert!(
            (x[100] - want).abs() < 1e-12,
            "FMI {v}: {} against {want}",
            x[100]
        );
    }
    let r = simulate(&[
        test_support::test_fmu("Tiny").to_str().unwrap(),
        "--set",
        "Tiny.y=1",
    ]);
    assert!(!r.success);
    assert!(
        r.stderr
            .contains("Tiny.y is a output, not a parameter or an input"),
        "{}",
        r.stderr
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn an_fmu_that_ends_the_simulation_ends_the_run_with_exit_0() {
    let d = test_support::scratch_dir("bare-fmu", "counter");
    for (v, fmu) in [
        (2, test_support::test_fmu("Counter")),
        (3, test_support::test_fmu3("Counter")),
    ] {
        let out = d.join(format!("counter{v}.csv"));
        let r = simulate(&[fmu.to_str().unwrap(), "--out", out.to_str().unwrap()]);
        assert!(r.success, "FMI {v}: {}", r.stderr);
        assert!(
            r.stdout.contains("Counter ended the simulation at t = 9")
                && r.stdout.contains("before the stop time 10"),
            "{}",
            r.stdout
        );
        let csv = std::fs::read_to_string(&out).unwrap();
        let t = column(&csv, "time");
        let c = column(&csv, "Counter.counter");
        assert_eq!(t.len(), 46);
        assert!((t[45] - 9.0).abs() < 1e-12 && c[45] == 9.0, "{t:?} {c:?}");
    }
    let _ = std::fs::remove_dir_all(&d);
}
