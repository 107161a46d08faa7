//! The robustness study at a small size, through its report and through `flexarm-cosim robust`:
//! the report has per regime the tuned gains, an outcome per method and held-out scenario on the
//! exact arm and on the middle rung, the paired comparisons on each with verdicts that follow
//! from their intervals and the orderings that follow from the verdicts; the markdown and the per-scenario table written by the command
//! line agree with each other (recomputed here), the box plots are drawn; bad sizes are refused
//! naming the option.

use flexarm_cosim::robust::{COMPARED, METHODS, RobustConfig, fmt, study, verdict};
use flexarm_cosim::scenario::REGIMES;
use std::path::PathBuf;
use std::process::Command;

fn robust(out: &PathBuf, extra: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_flexarm-cosim"))
        .args(["robust", "--jobs", "2", "--out-dir"])
        .arg(out)
        .args(extra)
        .output()
        .unwrap()
}

#[test]
fn robust_writes_the_report_the_table_and_the_box_plots() {
    let out = test_support::scratch_dir("flexarm-robust", "report");
    let o = robust(&out, &["--train", "1", "--test", "4"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let report = std::fs::read_to_string(out.join("robust.md")).unwrap();
    assert_eq!(report.matches("## Torque limit").count(), 2, "{report}");
    for needle in [
        "0.48 N m",
        "5 N m",
        "kq21 = ",
        "Grid searches ended:",
        "| SMC | ",
        "| NTSMC | ",
        "| FNTSMC | ",
        "| IFNTSMC | ",
        "| IFNTSMC - FNTSMC |",
        "| FNTSMC - SMC |",
        "The paper's ordering IFNTSMC > FNTSMC > SMC",
    ] {
        assert!(report.contains(needle), "no {needle:?}:\n{report}");
    }
    // each verdict line is one of the three outcomes
    let verdicts: Vec<&str> = report.lines().filter(|l| l.starts_with("- ")).collect();
    assert_eq!(verdicts.len(), 12, "{report}");
    for v in verdicts {
        assert!(
            v.contains(": holds (") || v.contains(": does NOT hold (") || v.contains(": undecided"),
            "{v}"
        );
    }
    let table = std::fs::read_to_string(out.join("robust.csv")).unwrap();
    assert_eq!(table.lines().count(), 1 + 2 * 2 * 4 * 4);
    report_agrees_with_the_table(&report, &table, 4);
    for svg in ["robust-1.svg", "robust-2.svg"] {
        let text = std::fs::read_to_string(out.join(svg)).unwrap();
        assert!(
            text.starts_with("<svg") && text.contains("IFNTSMC"),
            "{svg}"
        );
    }
}

#[test]
fn the_report_holds_every_outcome_and_verdicts_that_follow_from_its_intervals() {
    let cfg = RobustConfig {
        train: 1,
        test: 4,
        seed: 2022,
        jobs: 2,
    };
    let report = study(&cfg).unwrap();
    assert_eq!(report.regimes.len(), REGIMES.len());
    for r in &report.regimes {
        assert_eq!(r.test.len(), 4);
        assert_eq!(r.results.len(), METHODS.len());
        assert!(r.results.iter().all(|res| res.len() == 4));
        assert_eq!(r.stiffened.len(), METHODS.len());
        assert!(r.stiffened.iter().all(|res| res.len() == 4));
        // two plants, two sets of outcomes
        assert_ne!(r.results, r.stiffened);
        for (comparisons, ordering) in [
            (&r.comparisons, &r.ordering),
            (&r.stiffened_comparisons, &r.stiffened_ordering),
        ] {
            assert_eq!(comparisons.len(), COMPARED.len());
            for (cmp, &(x, y)) in comparisons.iter().zip(&COMPARED) {
                assert_eq!((cmp.x, cmp.y), (x, y));
                for k in 0..3 {
                    let (point, lo, hi) = cmp.intervals[k];
                    assert!(lo <= point && point <= hi, "{cmp:?}");
                    assert_eq!(cmp.verdicts[k], verdict(cmp.intervals[k]));
                }
            }
            for (k, got) in ordering.iter().enumerate() {
                let steps = [comparisons[0].verdicts[k], comparisons[1].verdicts[k]];
                let want = if steps == ["better", "better"] {
                    "holds"
                } else if steps.contains(&"worse") {
                    "does NOT hold"
                } else {
                    "undecided (an interval contains 0)"
                };
                assert_eq!(*got, want);
            }
        }
        assert!(
            r.outcomes(flexarm::control::Method::Ifntsmc)
                .iter()
                .all(|o| o.rms_w > 0.0)
        );
    }
    assert_eq!(report.per_scenario_csv().lines().count(), 1 + 2 * 2 * 4 * 4);
    let md = report.markdown(&[]);
    assert_eq!(md.matches("## Torque limit").count(), 2);
}

#[test]
fn sizes_that_cannot_give_a_statistic_are_refused() {
    let bad = |train, test, jobs| {
        study(&RobustConfig {
            train,
            test,
            seed: 1,
            jobs,
        })
        .err()
        .unwrap()
        .to_string()
    };
    assert!(bad(0, 4, 1).contains("train must be in 1..=1000"));
    assert!(bad(1, 1, 1).contains("test in 2..=100000"));
    assert!(bad(1, 4, 0).contains("jobs 0: between 1 and 256"));
    let out = test_support::scratch_dir("flexarm-robust", "bad");
    for (args, needle) in [
        (&["--train", "0"][..], "--train must be in 1..=1000"),
        (&["--test", "1"][..], "--test in 2..=100000"),
        (&["--test", "1000000000"][..], "(got 12 and 1000000000)"),
    ] {
        let o = robust(&out, args);
        assert!(!o.status.success());
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(needle), "{args:?}: {err}");
    }
    // --jobs is checked too
    let o = Command::new(env!("CARGO_BIN_EXE_flexarm-cosim"))
        .args([
            "robust",
            "--jobs",
            "0",
            "--train",
            "1",
            "--test",
            "2",
            "--out-dir",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("--jobs 0: between 1 and 256"), "{err}");
}

/// One held-out scenario of one method: settling, RMS w, TV, and whether it settled.
type Row = ([f64; 3], bool);

/// Type-7 quantile of a sorted sample (written out here, apart from the study's own).
fn quantile7(sorted: &[f64], q: f64) -> f64 {
    let pos = q * (sorted.len() - 1) as f64;
    let i = pos.floor() as usize;
    let frac = pos - i as f64;
    match sorted.get(i + 1) {
        Some(&b) if frac > 0.0 => sorted[i] + frac * (b - sorted[i]),
        _ => sorted[i],
    }
}

fn sorted(mut v: Vec<f64>) -> Vec<f64> {
    v.sort_by(f64::total_cmp);
    v
}

/// The report's summary rows, comparison points and verdicts, recomputed from the
/// per-scenario table: settled counts, median [IQR] worst of every figure, the median of the
/// paired differences, each verdict's agreement with its printed interval, and each ordering
/// line's agreement with its two verdicts.
fn report_agrees_with_the_table(report: &str, table: &str, n: usize) {
    let methods = ["SMC", "NTSMC", "FNTSMC", "IFNTSMC"];
    // (regime, method) -> rows by scenario: [settling, rms_w, tv], settled; one map per plant
    type Rows = std::collections::BTreeMap<(String, String), Vec<Row>>;
    let (mut rows, mut stiffened): (Rows, Rows) = Default::default();
    for line in table.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        assert_eq!(f.len(), 9, "{line}");
        let x = |i: usize| f[i].parse::<f64>().unwrap();
        let map = match f[1] {
            "exact" => &mut rows,
            "stiffened" => &mut stiffened,
            p => panic!("plant {p} in {line}"),
        };
        let r = map.entry((f[0].to_string(), f[2].to_string())).or_default();
        assert_eq!(
            f[3].parse::<usize>().unwrap(),
            r.len(),
            "scenarios in order: {line}"
        );
        assert!(f[8] == "0" || f[8] == "1", "{line}");
        r.push(([x(4), x(5), x(6)], f[8] == "1"));
    }
    let sections: Vec<&str> = report.split("## Torque limit ").skip(1).collect();
    let regimes: Vec<String> = rows
        .keys()
        .map(|k| k.0.clone())
        .collect::<std::collections::BTreeSet<_>>()
        .into_iter()
        .collect();
    assert_eq!(sections.len(), regimes.len());
    for section in sections {
        // the section's regime: its torque limit, as the table writes it
        let limit = section.split(' ').next().unwrap();
        let regime = regimes
            .iter()
            .find(|r| *r == limit)
            .unwrap_or_else(|| panic!("regime {limit}"));
        let get = |m: &str| &rows[&(regime.clone(), m.to_string())];
        // the middle rung's medians, recomputed from its rows
        for m in methods {
            let r = &stiffened[&(regime.clone(), m.to_string())];
            let settled = r.iter().filter(|x| x.1).count();
            let medians: Vec<String> = (0..3)
                .map(|k| {
                    fmt(
                        k,
                        quantile7(&sorted(r.iter().map(|x| x.0[k]).collect()), 0.5),
                        false,
                    )
                })
                .collect();
            let row = format!(
                "| {m} | {settled} / {n} | {} | {} | {} |",
                medians[0], medians[1], medians[2]
            );
            assert!(section.contains(&row), "no {row:?} in\n{section}");
        }
        for m in methods {
            let r = get(m);
            assert_eq!(r.len(), n);
            let settled = r.iter().filter(|x| x.1).count();
            let cells: Vec<String> = (0..3)
                .map(|k| {
                    let v = sorted(r.iter().map(|x| x.0[k]).collect());
                    format!(
                        "{} [{}, {}] {}",
                        fmt(k, quantile7(&v, 0.5), false),
                        fmt(k, quantile7(&v, 0.25), false),
                        fmt(k, quantile7(&v, 0.75), false),
                        fmt(k, v[v.len() - 1], false)
                    )
                })
                .collect();
            let row = format!(
                "| {m} | {settled} / {n} | {} | {} | {} |",
                cells[0], cells[1], cells[2]
            );
            assert!(section.contains(&row), "no {row:?} in\n{section}");
        }
        let mut verdicts = std::collections::HashMap::new();
        for (x, y) in [
            ("IFNTSMC", "FNTSMC"),
            ("FNTSMC", "SMC"),
            ("IFNTSMC", "SMC"),
            ("FNTSMC", "NTSMC"),
        ] {
            let head = format!("| {x} - {y} | ");
            let line = section
                .lines()
                .find(|l| l.starts_with(&head))
                .unwrap_or_else(|| panic!("{head}"));
            let cells: Vec<&str> = line.trim_end_matches(" |").split(" | ").skip(1).collect();
            assert_eq!(cells.len(), 3, "{line}");
            for (k, cell) in cells.iter().enumerate() {
                let d = sorted(
                    get(x)
                        .iter()
                        .zip(get(y))
                        .map(|(a, b)| a.0[k] - b.0[k])
                        .collect(),
                );
                let point = fmt(k, quantile7(&d, 0.5), true);
                assert!(
                    cell.starts_with(&format!("{point} [")),
                    "{cell} (median {point})"
                );
                let inner = &cell[cell.find('[').unwrap() + 1..cell.find(']').unwrap()];
                let (lo, hi) = inner.split_once(", ").unwrap();
                let (lo, hi): (f64, f64) = (lo.parse().unwrap(), hi.parse().unwrap());
                assert!(lo <= hi, "{cell}");
                let verdict = cell.rsplit(' ').next().unwrap();
                match verdict {
                    "better" => assert!(hi <= 0.0, "{cell}"),
                    "worse" => assert!(lo >= 0.0, "{cell}"),
                    "undecided" => assert!(lo <= 0.0 && hi >= 0.0, "{cell}"),
                    v => panic!("verdict {v} in {cell}"),
                }
                verdicts.insert((x, y, k), verdict.to_string());
            }
        }
        let ordering: Vec<&str> = section.lines().filter(|l| l.starts_with("- ")).collect();
        assert_eq!(
            ordering.len(),
            6,
            "the exact arm's three, then the middle rung's"
        );
        // the middle rung's lines follow from the verdicts they name
        for line in &ordering[3..] {
            let both_better = line.contains("IFNTSMC vs FNTSMC better, FNTSMC vs SMC better");
            let a_worse = line.contains("vs FNTSMC worse") || line.contains("vs SMC worse");
            let expect = if both_better {
                ": holds"
            } else if a_worse {
                ": does NOT hold"
            } else {
                ": undecided"
            };
            assert!(line.contains(expect), "{line}");
        }
        for (k, line) in ordering[..3].iter().enumerate() {
            let (a, b) = (
                &verdicts[&("IFNTSMC", "FNTSMC", k)],
                &verdicts[&("FNTSMC", "SMC", k)],
            );
            let expect = if a == "better" && b == "better" {
                "holds"
            } else if a == "worse" || b == "worse" {
                "does NOT hold"
            } else {
                "undecided"
            };
            assert!(
                line.contains(&format!(": {expect}"))
                    && line.contains(&format!("(IFNTSMC vs FNTSMC {a}, FNTSMC vs SMC {b})")),
                "{line}: {a}, {b}"
            );
        }
    }
}
