//! The paper's comparison through its report (short runs on the assembled systems): both groups
//! with every system, the orderings' verdicts following from their figures, a figure recomputed
//! from the run's CSV, the sensitivity rows; and `flexarm-cosim compare` writes the report's
//! markdown (wall times aside) with the overlaid plots.

use flexarm_cosim::compare::{CompareConfig, LIMITED_SYSTEMS, PAPER_SYSTEMS, headline, study};
use std::process::Command;

fn config(name: &str) -> CompareConfig {
    CompareConfig {
        ssp_dir: test_support::packed_ssp("ifntsmc2")
            .parent()
            .unwrap()
            .to_path_buf(),
        out_dir: test_support::scratch_dir("flexarm-compare", name),
        duration: 1.0,
        echo_messages: false,
    }
}

/// The markdown with every wall-time figure replaced, for comparing two runs' reports.
fn without_wall_times(md: &str) -> String {
    md.lines()
        .map(|l| {
            if l.starts_with("Total time of the comparison") {
                "Total time".to_string()
            } else if let Some(at) = l.find("run time ") {
                l[..at].to_string()
            } else if l.starts_with("| ") && l.ends_with(" |") && l.matches('|').count() == 11 {
                l[..l[..l.len() - 2].rfind('|').unwrap()].to_string()
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn the_report_holds_both_groups_verdicts_from_their_figures_and_the_sensitivity() {
    let cfg = config("fields");
    let report = study(&cfg).unwrap();
    let names = |g: usize| -> Vec<&str> {
        report.groups[g]
            .runs
            .iter()
            .map(|r| r.series.name.as_str())
            .collect()
    };
    assert_eq!(names(0), PAPER_SYSTEMS);
    assert_eq!(names(1), LIMITED_SYSTEMS);
    for g in &report.groups {
        let o = g.ordering.as_ref().expect("all three ran");
        assert_eq!(
            o.response_holds,
            o.settle[0] < o.settle[1] && o.settle[1] < o.settle[2]
        );
        assert_eq!(
            o.vibration_holds,
            o.rms_w[0] < o.rms_w[1] && o.rms_w[1] < o.rms_w[2]
        );
        for r in &g.runs {
            assert!(r.wall > 0.0 && r.series.t.len() == 501, "{}", r.series.name);
            // every run's model error against the exact arm: measured, of the size
            // (the paper's torques bend link 2 well past small deflections), the tips apart
            let m = r.model_error.unwrap_or_else(|| panic!("{}", r.series.name));
            assert!(m.peak_w_exact > 0.0, "{}: {m:?}", r.series.name);
            assert!(
                m.w_error > 1e-3 && m.w_error < 0.5,
                "{}: {m:?}",
                r.series.name
            );
            assert!(
                m.tip_error > 1e-4 && m.tip_error < 0.1,
                "{}: {m:?}",
                r.series.name
            );
        }
    }
    // the stronger controller bends the arm further, and its model is further off
    let error = |n: &str| report.run(n).unwrap().model_error.unwrap();
    assert!(error("smc2").peak_w_exact > error("ifntsmc2").peak_w_exact);
    assert!(error("smc2").w_error > error("ifntsmc2").w_error);
    assert!(report.rig.model_error.is_some());
    // the limited group's torques stay within 5 N m
    for r in &report.groups[1].runs {
        assert!(
            r.figures.peak_u.iter().all(|&u| u <= 5.0 + 1e-9),
            "{}",
            r.series.name
        );
    }
    // a figure recomputed from the run's CSV: the RMS tip deflection of smc2
    let csv = std::fs::read_to_string(cfg.out_dir.join("smc2.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = header.iter().position(|h| *h == "plant.w_tip").unwrap();
    let w: Vec<f64> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(col).unwrap().parse().unwrap())
        .collect();
    let rms = (w.iter().map(|x| x * x).sum::<f64>() / w.len() as f64).sqrt();
    let smc2 = report.run("smc2").unwrap();
    assert!(
        (smc2.figures.rms_w - rms).abs() <= 1e-12 * rms,
        "{} vs {rms}",
        smc2.figures.rms_w
    );
    assert_eq!(report.rig.series.name, "rig-ifntsmc2");
    // the sensitivity: four slopes, five universes; the tuned universe (Y = 3) is IFNTSMC-2
    let s = &report.sensitivity;
    assert_eq!(s.slope.len(), 4);
    assert_eq!(
        s.universe.iter().map(|u| u.0).collect::<Vec<_>>(),
        [0.01, 0.1, 1.0, 3.0, 10.0]
    );
    let tuned = s.universe.iter().find(|u| u.0 == 3.0).unwrap().1;
    assert_eq!(headline(&s.smc, &tuned), headline(&s.smc, &s.ifntsmc));
    let md = report.markdown(&[]);
    for needle in [
        "| method vs smc2 | joint-2 response improvement",
        "25.1 % / 30.5 %",
        "Ordering ifntsmc2 > fntsmc2 > smc2",
        "| smc2-limited |",
        "SMC slope c",
        "Fuzzy output universe Y",
    ] {
        assert!(md.contains(needle), "{needle:?} missing:\n{md}");
    }
}

#[test]
fn the_command_line_writes_the_reports_markdown_and_the_plots() {
    let cfg = config("cli");
    let o = Command::new(env!("CARGO_BIN_EXE_flexarm-cosim"))
        .args(["compare", "--duration", "1.0", "--ssp-dir"])
        .arg(&cfg.ssp_dir)
        .arg("--out-dir")
        .arg(&cfg.out_dir)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stdout).contains("comparison.md"));
    let written = std::fs::read_to_string(cfg.out_dir.join("comparison.md")).unwrap();
    let plots = ["paper.svg", "limited.svg"].map(|f| cfg.out_dir.join(f));
    let other = config("cli-again");
    let again = study(&other).unwrap().markdown(&plots);
    // the .log files the messages name lie in each run's own folder
    let again = again.replace(
        &*other.out_dir.to_string_lossy(),
        &cfg.out_dir.to_string_lossy(),
    );
    assert_eq!(without_wall_times(&written), without_wall_times(&again));
    for svg in plots {
        let text = std::fs::read_to_string(&svg).unwrap();
        assert!(
            text.starts_with("<svg")
                && text.contains("ifntsmc2")
                && text.matches("<polyline").count() >= 20,
            "{}",
            svg.display()
        );
    }
}
