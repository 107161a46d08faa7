//! `flexarm-cosim compare`: runs a set of systems through the master, writes the paper's Table 4
//! form (joint-2 response improvement and end-vibration reduction of each method against
//! SMC-2), a table of every run's figures with its validity flag, a sensitivity table for the
//! choices the paper leaves open (SMC slope, fuzzy output universe), and overlaid plots.
//!
//! Metrics (docs/results.md): settling time to the 2 % band of the step; overshoot in % of
//! the step; RMS and peak of w(L2) over the run, the peak also relative to L2; torque total
//! variation per second; peak torque. Response improvement of X = (ts2(SMC-2) - ts2(X)) /
//! ts2(SMC-2); vibration reduction = (RMS_w(SMC-2) - RMS_w(X)) / RMS_w(SMC-2).

use crate::metrics::{Figures, Series, figures};
use crate::plots;
use anyhow::{Context, Result, bail};
use cosim_engine::{AlgorithmKind, RunOptions, System, run, ssp};
use flexarm::arm::{ArmModel, ArmParams, ArmState};
use flexarm::closed_loop::{LoopConfig, simulate, step_metrics};
use flexarm::control::{Controller, ControllerParams, Method};
use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

/// The systems of the paper's comparison (target/ssp names).
pub const PAPER_SYSTEMS: &[&str] = &["smc2", "ntsmc2", "fntsmc2", "ifntsmc2", "ifntsmc1"];
/// The torque-limited variants of the comparison.
pub const LIMITED_SYSTEMS: &[&str] = &[
    "smc2-limited",
    "ntsmc2-limited",
    "fntsmc2-limited",
    "ifntsmc2-limited",
];
/// The variables the figures need (record them with `simulate --variables`).
pub const RECORDED: &[&str] = &[
    "plant.theta1",
    "plant.theta2",
    "plant.w_tip",
    "controller.u1",
    "controller.u2",
    "controller.yd1",
    "controller.yd2",
    "plant.L2",
    "plant.validity_warning",
];

/// `table`: the figures of recorded step runs.
#[derive(clap::Args)]
pub struct TableArgs {
    /// Result CSVs of step runs (simulate --variables with the columns of `RECORDED`:
    /// plant.theta1, plant.theta2, plant.w_tip, controller.u1, controller.u2, controller.yd1,
    /// controller.yd2, plant.L2, plant.validity_warning); each row is named by its file stem.
    #[arg(required = true)]
    pub csv: Vec<PathBuf>,
}

/// `flexarm-cosim table`: the figures table of the comparison for any recorded runs (the rig
/// variant beside the simulation variant, for instance).
pub fn table_cli(a: &TableArgs) -> Result<()> {
    let mut rows = Vec::new();
    for path in &a.csv {
        let name = path
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or("?")
            .to_string();
        let s = read_series(&name, path)?;
        let f = figures(&s);
        rows.push((s, f, f64::NAN));
    }
    print!("{}", figures_table(&rows));
    Ok(())
}

/// `compare`: the paper's comparison.
#[derive(clap::Args)]
pub struct CompareArgs {
    /// Where the assembled systems are (fmu-pack writes target/ssp).
    #[arg(long, default_value = "target/ssp")]
    pub ssp_dir: PathBuf,
    /// Print every FMU message as it arrives (they always go to a .log beside each CSV).
    #[arg(long)]
    pub verbose: bool,
    /// Output directory for CSVs, tables and plots.
    #[arg(long, default_value = "out/compare")]
    pub out_dir: PathBuf,
    /// Simulated time per run (s); the paper's case is 5 s.
    #[arg(long, default_value_t = 5.0)]
    pub duration: f64,
}

/// The named columns of a recorded CSV (the master's output), as numbers.
pub fn read_columns(path: &std::path::Path, names: &[&str]) -> Result<Vec<Vec<f64>>> {
    let mut r =
        csv::Reader::from_path(path).with_context(|| format!("cannot read {}", path.display()))?;
    let header: Vec<String> = r.headers()?.iter().map(str::to_string).collect();
    let idx: Vec<usize> = names
        .iter()
        .map(|n| {
            header
                .iter()
                .position(|h| h == n)
                .with_context(|| format!("{}: no column {n}", path.display()))
        })
        .collect::<Result<_>>()?;
    let mut cols: Vec<Vec<f64>> = vec![Vec::new(); idx.len()];
    for rec in r.records() {
        let rec = rec?;
        for (c, &i) in cols.iter_mut().zip(&idx) {
            c.push(
                rec[i]
                    .parse()
                    .with_context(|| format!("{}: bad number {}", path.display(), &rec[i]))?,
            );
        }
    }
    Ok(cols)
}

/// The step-run series `name` from a result CSV with the columns of `RECORDED`.
pub fn read_series(name: &str, path: &std::path::Path) -> Result<Series> {
    let names: Vec<&str> = std::iter::once("time")
        .chain(RECORDED.iter().copied())
        .collect();
    let cols = read_columns(path, &names)?;
    series_from_columns(name, cols)
}

/// The figures' series from an in-memory recording of `recorded_run` (the sweep's cases).
pub fn series_from_table(name: &str, table: &cosim_engine::Table) -> Result<Series> {
    let cols = std::iter::once("time")
        .chain(RECORDED.iter().copied())
        .map(|n| {
            table
                .column(n)
                .map(<[f64]>::to_vec)
                .with_context(|| format!("{name}: no column {n} recorded"))
        })
        .collect::<Result<Vec<_>>>()?;
    series_from_columns(name, cols)
}

/// `time` and the `RECORDED` columns, in that order, as a Series.
fn series_from_columns(name: &str, cols: Vec<Vec<f64>>) -> Result<Series> {
    if cols[0].is_empty() {
        bail!("{name}: no rows recorded");
    }
    Ok(Series {
        name: name.to_string(),
        t: cols[0].clone(),
        theta: [cols[1].clone(), cols[2].clone()],
        w_tip: cols[3].clone(),
        u: [cols[4].clone(), cols[5].clone()],
        target: [cols[6][0], cols[7][0]],
        l2: cols[8][0],
        left_validity: cols[9].iter().any(|&v| v != 0.0),
    })
}

/// A propagating run of `system` from `start` to `stop` at its step that records what the
/// figures need (`RECORDED`): the comparison's and the sweep's runs.
pub fn recorded_run(system: &System, start: f64, stop: f64) -> RunOptions {
    RunOptions {
        start,
        stop,
        step: system.experiment.step_size.unwrap_or(0.002),
        algorithm: AlgorithmKind::Propagating,
        variables: Some(RECORDED.iter().map(|s| s.to_string()).collect()),
        ..RunOptions::default()
    }
}

/// One line per system whose FMUs logged something, for the report's last section.
static MESSAGES: std::sync::Mutex<Vec<String>> = std::sync::Mutex::new(Vec::new());

fn run_system(
    ssp_dir: &std::path::Path,
    name: &str,
    out_dir: &std::path::Path,
    duration: f64,
    verbose: bool,
) -> Result<(Series, f64)> {
    let path = ssp_dir.join(format!("{name}.ssp"));
    let system = System::resolve(ssp::open(&path)?)?;
    let mut opts = recorded_run(&system, 0.0, duration);
    if verbose {
        opts.forward = cosim_engine::Forward::Stderr;
    }
    let csv = out_dir.join(format!("{name}.csv"));
    let started = Instant::now();
    let report = run(system, &opts, &csv).with_context(|| format!("system {name}"))?;
    let wall = started.elapsed().as_secs_f64();
    let line = report.messages.summary_line();
    if !line.is_empty() {
        MESSAGES
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .push(format!("{name}: {line}"));
    }
    Ok((read_series(name, &csv)?, wall))
}

fn pct(base: f64, x: f64) -> f64 {
    100.0 * (base - x) / base
}

/// Headline figures of `x` against the baseline: (response improvement, vibration reduction).
pub fn headline(base: &Figures, x: &Figures) -> (f64, f64) {
    (pct(base.settle[1], x.settle[1]), pct(base.rms_w, x.rms_w))
}

fn figures_table(rows: &[(Series, Figures, f64)]) -> String {
    let mut t = String::from(
        "| system | settle 1 / 2 (s) | overshoot 1 / 2 (%) | RMS w (m) | peak w (m) | peak w / L2 | TV u1 / u2 (N m/s) | peak u1 / u2 (N m) | validity | run time (s) |\n|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for (s, f, wall) in rows {
        writeln!(
            t,
            "| {} | {:.3} / {:.3} | {:.2} / {:.2} | {:.3e} | {:.4} | {:.3} | {:.1} / {:.1} | {:.2} / {:.2} | {} | {} |",
            s.name,
            f.settle[0],
            f.settle[1],
            f.overshoot[0],
            f.overshoot[1],
            f.rms_w,
            f.peak_w,
            f.peak_w_rel,
            f.tv[0],
            f.tv[1],
            f.peak_u[0],
            f.peak_u[1],
            if s.left_validity { "LEFT the domain" } else { "inside" },
            if wall.is_nan() { "-".to_string() } else { format!("{wall:.3}") }
        )
        .unwrap();
    }
    t
}

fn table4(rows: &[(Series, Figures, f64)], baseline: &str) -> Result<String> {
    let base = rows
        .iter()
        .find(|r| r.0.name == baseline)
        .with_context(|| format!("baseline {baseline} was not run"))?
        .1;
    let paper = |n: &str| match n {
        "ifntsmc2" | "ifntsmc2-limited" => "25.1 % / 30.5 %",
        "fntsmc2" | "fntsmc2-limited" => "13.6 % / 19.1 %",
        _ => "-",
    };
    let mut t = format!(
        "| method vs {baseline} | joint-2 response improvement | end-vibration reduction (RMS w) | peak-w reduction | paper (rig, Table 4) |\n|---|---|---|---|---|\n"
    );
    for (s, f, _) in rows.iter().filter(|r| r.0.name != baseline) {
        let (resp, vib) = headline(&base, f);
        writeln!(
            t,
            "| {} | {resp:.1} % | {vib:.1} % | {:.1} % | {} |",
            s.name,
            pct(base.peak_w, f.peak_w),
            paper(&s.name)
        )
        .unwrap();
    }
    Ok(t)
}

fn ordering_verdict(rows: &[(Series, Figures, f64)], names: [&str; 3]) -> String {
    let get = |n: &str| rows.iter().find(|r| r.0.name == n).map(|r| r.1);
    let (Some(i), Some(f), Some(s)) = (get(names[0]), get(names[1]), get(names[2])) else {
        return "ordering: not all of the three systems ran".into();
    };
    let resp = i.settle[1] < f.settle[1] && f.settle[1] < s.settle[1];
    let vib = i.rms_w < f.rms_w && f.rms_w < s.rms_w;
    format!(
        "Ordering {} > {} > {}: joint-2 settling {} ({:.3} / {:.3} / {:.3} s); RMS tip vibration {} ({:.3e} / {:.3e} / {:.3e} m).",
        names[0],
        names[1],
        names[2],
        if resp { "holds" } else { "does NOT hold" },
        i.settle[1],
        f.settle[1],
        s.settle[1],
        if vib { "holds" } else { "does NOT hold" },
        i.rms_w,
        f.rms_w,
        s.rms_w
    )
}

/// In-process step run (bit-identical to the FMU pair, tests/fmpy/test_closed_loop.py).
fn in_process_figures(params: ControllerParams, duration: f64) -> Result<Figures> {
    let plant = ArmModel::new(&ArmParams::set_a()).map_err(|e| anyhow::anyhow!("{e}"))?;
    let nominal = ArmModel::new(&params.nominal).map_err(|e| anyhow::anyhow!("{e}"))?;
    let c = Controller::new(params, nominal);
    let cfg = LoopConfig {
        h: 0.002,
        duration,
        plant: &plant,
        initial: ArmState::at_rest(),
        max_internal_step: flexarm::arm::simulator::DEFAULT_MAX_INTERNAL_STEP,
        yd: [0.5, 0.5],
        disturbance: &|_| [0.0, 0.0],
    };
    let tr = simulate(&c, &cfg).map_err(|e| anyhow::anyhow!("{e}"))?;
    Ok(Figures::from_step_metrics(
        &step_metrics(&tr, [0.5, 0.5]),
        ArmParams::set_a().l2,
    ))
}

fn sensitivity(duration: f64) -> Result<String> {
    let two = ControllerParams::paper_two_mode();
    let ifntsmc = in_process_figures(two.clone(), duration)?;
    let mut t = String::from(
        "SMC slope c (IFNTSMC-2 fixed at its tuned gains):\n\n| c | SMC-2 settle 2 (s) | SMC-2 RMS w (m) | IFNTSMC-2 response improvement | IFNTSMC-2 vibration reduction |\n|---|---|---|---|---|\n",
    );
    for c in [0.5, 1.0, 2.0, 5.0] {
        let mut p = two.clone();
        p.method = Method::Smc;
        p.c = [c; 2];
        match in_process_figures(p, duration) {
            Ok(smc) => {
                let (r, v) = headline(&smc, &ifntsmc);
                writeln!(
                    t,
                    "| {c} | {:.3} | {:.3e} | {r:.1} % | {v:.1} % |",
                    smc.settle[1], smc.rms_w
                )
                .unwrap();
            }
            Err(e) => writeln!(t, "| {c} | failed: {e} | | | |").unwrap(),
        }
    }
    let mut smc = two.clone();
    smc.method = Method::Smc;
    let smc = in_process_figures(smc, duration)?;
    t.push_str("\nFuzzy output universe Y of IFNTSMC-2 (tuned: 3; D_sd scaled with Y, so the one-sample loop gain bound stays 0.5), against SMC-2 with the tuned c:\n\n| Y (N m) | settle 2 (s) | RMS w (m) | response improvement | vibration reduction |\n|---|---|---|---|---|\n");
    for y in [0.01, 0.1, 1.0, 3.0, 10.0] {
        let mut p = two.clone();
        p.fuzzy.d_sd *= y / p.fuzzy.y;
        p.fuzzy.y = y;
        let f = in_process_figures(p, duration)?;
        let (r, v) = headline(&smc, &f);
        writeln!(
            t,
            "| {y} | {:.3} | {:.3e} | {r:.1} % | {v:.1} % |",
            f.settle[1], f.rms_w
        )
        .unwrap();
    }
    Ok(t)
}

/// Runs `compare`.
pub fn run_cli(a: &CompareArgs) -> Result<()> {
    if !a.ssp_dir.join("smc2.ssp").exists() {
        bail!(
            "{} has no systems: run `cargo run --release -p fmu-pack` first",
            a.ssp_dir.display()
        );
    }
    std::fs::create_dir_all(&a.out_dir)
        .with_context(|| format!("cannot create {}", a.out_dir.display()))?;
    let started = Instant::now();
    let mut report =
        String::from("# Comparison (measured on this code; set A unless named otherwise)\n\n");
    let mut groups = Vec::new();
    for (title, names, stem) in [
        (
            "The paper's step, y_d = (0.5, 0.5) rad, torque limit 100 N m",
            PAPER_SYSTEMS,
            "paper",
        ),
        ("Torque-limited: |u| <= 5 N m", LIMITED_SYSTEMS, "limited"),
    ] {
        let mut rows = Vec::new();
        for n in names {
            let (s, wall) = run_system(&a.ssp_dir, n, &a.out_dir, a.duration, a.verbose)?;
            let f = figures(&s);
            rows.push((s, f, wall));
        }
        writeln!(
            report,
            "## {title}\n\n{}\n{}\n",
            table4(&rows, names[0])?,
            figures_table(&rows)
        )
        .unwrap();
        let order = [names[3], names[2], names[0]];
        writeln!(report, "{}\n", ordering_verdict(&rows, order)).unwrap();
        let plot = a.out_dir.join(format!("{stem}.svg"));
        plots::overlay(&plot, title, &rows.iter().map(|r| &r.0).collect::<Vec<_>>())?;
        writeln!(report, "Plot: {}\n", plot.display()).unwrap();
        groups.push(rows);
    }
    let (rig, wall) = run_system(
        &a.ssp_dir,
        "rig-ifntsmc2",
        &a.out_dir,
        a.duration,
        a.verbose,
    )?;
    let rf = figures(&rig);
    writeln!(
        report,
        "## Rig geometry (L1 = 0.33 m, L2 = 0.30 m, targets 28.130 / 29.868 deg), IFNTSMC-2\n\nsettling {:.3} / {:.3} s, peak w / L2 = {:.3} ({}), peak torque {:.2} / {:.2} N m, run time {wall:.3} s\n",
        rf.settle[0],
        rf.settle[1],
        rf.peak_w_rel,
        if rig.left_validity { "left the validity domain" } else { "inside the validity domain" },
        rf.peak_u[0],
        rf.peak_u[1]
    )
    .unwrap();
    writeln!(report, "## Sensitivity to the choices the paper leaves open (in-process loop, bit-identical to the FMU pair)\n\n{}", sensitivity(a.duration)?).unwrap();
    let messages = std::mem::take(&mut *MESSAGES.lock().unwrap_or_else(|p| p.into_inner()));
    if !messages.is_empty() {
        writeln!(
            report,
            "## FMU messages (validity warnings and summaries; one .log beside each CSV)\n\n{}\n",
            messages
                .iter()
                .map(|m| format!("- {m}"))
                .collect::<Vec<_>>()
                .join("\n")
        )
        .unwrap();
    }
    writeln!(
        report,
        "Total time of the comparison: {:.2} s",
        started.elapsed().as_secs_f64()
    )
    .unwrap();
    let table = a.out_dir.join("comparison.md");
    std::fs::write(&table, &report).with_context(|| format!("cannot write {}", table.display()))?;
    println!(
        "{report}\nTables: {}\nPlots and CSVs: {}",
        table.display(),
        a.out_dir.display()
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn series(theta2: impl Fn(f64) -> f64, w: impl Fn(f64) -> f64) -> Series {
        let t: Vec<f64> = (0..=1000).map(|k| k as f64 * 0.005).collect();
        Series {
            name: "synthetic".into(),
            theta: [
                t.iter().map(|_| 0.5).collect(),
                t.iter().map(|&x| theta2(x)).collect(),
            ],
            w_tip: t.iter().map(|&x| w(x)).collect(),
            u: [
                t.iter().map(|&x| if x < 1.0 { 1.0 } else { 0.0 }).collect(),
                t.iter().map(|_| 0.0).collect(),
            ],
            target: [0.5, 0.5],
            l2: 0.5,
            left_validity: false,
            t,
        }
    }

    #[test]
    fn figures_follow_their_definitions() {
        // first order: |0.5 e^-t| < 0.01 from t = ln 50 = 3.912 s
        let s = series(|t| 0.5 * (1.0 - (-t).exp()), |t| 0.02 * (10.0 * t).sin());
        let f = figures(&s);
        assert!((f.settle[1] - 50f64.ln()).abs() < 0.006, "{}", f.settle[1]);
        assert_eq!(f.overshoot[1], 0.0);
        assert!((f.rms_w - 0.02 / 2f64.sqrt()).abs() < 5e-4, "{}", f.rms_w);
        assert!((f.peak_w_rel - 0.04).abs() < 1e-3);
        assert!((f.tv[0] - 1.0 / 5.0).abs() < 1e-12, "one unit jump in 5 s");
        // 20 % overshoot
        let s = series(
            |t| {
                if t == 0.0 {
                    0.0
                } else if t < 1.0 {
                    0.6
                } else {
                    0.5
                }
            },
            |_| 0.0,
        );
        assert!((figures(&s).overshoot[1] - 20.0).abs() < 1e-9);
        let base = Figures {
            settle: [1.0, 4.0],
            rms_w: 0.02,
            ..Default::default()
        };
        let x = Figures {
            settle: [1.0, 3.0],
            rms_w: 0.03,
            ..Default::default()
        };
        let (r, v) = headline(&base, &x);
        assert!(
            (r - 25.0).abs() < 1e-12 && (v + 50.0).abs() < 1e-12,
            "{r} {v}"
        );
    }
}
