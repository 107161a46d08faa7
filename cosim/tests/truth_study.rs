//! The truth-model study through its report (short runs on the assembled systems): every pair
//! runs on its three plants (design, the stiffened 6-mode middle rung, the exact arm as truth),
//! the middle rung and the exact runs (and only they) carry spillover, the verdicts follow from
//! the figures by the stated criterion on the exact arm, and the middle rung's on it; the claim
//! is judged on both; and `flexarm-cosim truth` writes exactly the report's markdown, with the
//! plot.

use flexarm_cosim::truth::{ADEQUACY_TOLERANCE, PAIRS, TruthConfig, study};
use std::process::Command;

fn config(name: &str, duration: f64) -> TruthConfig {
    TruthConfig {
        ssp_dir: test_support::packed_ssp("ifntsmc2-exact")
            .parent()
            .unwrap()
            .to_path_buf(),
        out_dir: test_support::scratch_dir("flexarm-truth", name),
        duration,
    }
}

#[test]
fn the_report_holds_every_pair_its_spillover_and_verdicts_that_follow_from_its_figures() {
    let report = study(&config("fields", 2.0)).unwrap();
    assert_eq!(report.pairs.len(), PAIRS.len());
    for p in &report.pairs {
        // the design plants have 2 (or 1) modes: no spillover; the middle rung has modes 3-6
        // and the exact arm a deflection beyond mode 2, present but small
        assert!(p.design.spillover.is_none(), "{}", p.label);
        for run in [&p.stiffened, &p.truth] {
            let s = run.spillover.unwrap_or_else(|| panic!("{}", p.label));
            assert!(s.w_share > 0.0 && s.w_share < 0.05, "{}: {s:?}", p.label);
            assert!(
                s.energy_share > 0.0 && s.energy_share < 1.0,
                "{}: {s:?}",
                p.label
            );
        }
        // the three runs are three plants
        assert_ne!(
            p.stiffened.figures.rms_w, p.truth.figures.rms_w,
            "{}",
            p.label
        );
        assert_ne!(p.design.figures.rms_w, p.truth.figures.rms_w, "{}", p.label);
        // the verdict is the criterion applied to the figures
        let c = p.changes();
        let worst = c.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        if p.truth.figures.settle[1].is_finite() {
            assert_eq!(p.largest_change(), worst, "{}", p.label);
        } else {
            assert_eq!(p.largest_change(), f64::INFINITY);
        }
        assert_eq!(
            p.adequate(),
            p.largest_change() <= ADEQUACY_TOLERANCE,
            "{}",
            p.label
        );
        assert_eq!(
            p.stiffened_adequate(),
            p.stiffened_largest_change() <= ADEQUACY_TOLERANCE,
            "{}",
            p.label
        );
        assert!(p.stiffened_error().is_finite() || !p.stiffened.figures.settle[1].is_finite());
        for run in [&p.design, &p.stiffened, &p.truth] {
            assert_eq!(run.series.t.len(), 1001, "{}", p.label);
        }
    }
    let claim = report.claim().expect("both IFNTSMC pairs ran");
    let two = report.pair("IFNTSMC-2").unwrap();
    let one = report.pair("IFNTSMC-1").unwrap();
    assert_eq!(claim.two_mode_adequate, two.adequate());
    assert_eq!(claim.one_mode_inadequate, !one.adequate());
    assert_eq!(
        claim.larger_amplitude_with_one_mode,
        two.truth.figures.peak_w < one.truth.figures.peak_w
    );
    let before = report.claim_on_stiffened().unwrap();
    assert_eq!(before.two_mode_adequate, two.stiffened_adequate());
    assert_eq!(before.one_mode_inadequate, !one.stiffened_adequate());
    // the markdown renders the same report
    let md = report.markdown();
    for p in &report.pairs {
        for plant in ["design", "6 modes stiffened", "exact"] {
            assert!(md.contains(&format!("| {} | {plant} |", p.label)), "{md}");
        }
    }
    assert!(md.contains("the 2-mode model is adequate") && md.contains("the 1-mode model is not"));
    assert!(md.contains("on the middle rung the study said"), "{md}");
}

#[test]
fn the_command_line_writes_the_reports_markdown_and_the_plot() {
    let cfg = config("cli", 0.5);
    let o = Command::new(env!("CARGO_BIN_EXE_flexarm-cosim"))
        .args(["truth", "--duration", "0.5", "--ssp-dir"])
        .arg(&cfg.ssp_dir)
        .arg("--out-dir")
        .arg(&cfg.out_dir)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let written = std::fs::read_to_string(cfg.out_dir.join("truth.md")).unwrap();
    let again = study(&config("cli-again", 0.5)).unwrap().markdown();
    let plot = cfg.out_dir.join("truth.svg");
    assert_eq!(written, format!("{again}\nPlot: {}\n", plot.display()));
    let svg = std::fs::read_to_string(plot).unwrap();
    assert!(svg.contains("ifntsmc1-exact") && svg.contains("ifntsmc1-truth"));
    assert!(svg.matches("<polyline").count() >= 30);
    assert!(cfg.out_dir.join("ifntsmc2-exact.csv").exists());
}
