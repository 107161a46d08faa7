//! The paper's comparison as a function from a [`CompareConfig`] to a [`CompareReport`] (the
//! command line `flexarm-cosim compare` is `cli/compare.rs`): runs a set of systems through the
//! master; the report renders the paper's Table 4 form (joint-2 response improvement and end-vibration reduction of each method against
//! SMC-2), a table of every run's figures with its validity flag, a sensitivity table for the
//! choices the paper leaves open (SMC slope, fuzzy output universe), and overlaid plots.
//!
//! Metrics (docs/results.md): settling time to the 2 % band of the step; overshoot in % of
//! the step; RMS and peak of w(L2) over the run, the peak also relative to L2; torque total
//! variation per second; peak torque. Response improvement of X = (ts2(SMC-2) - ts2(X)) /
//! ts2(SMC-2); vibration reduction = (RMS_w(SMC-2) - RMS_w(X)) / RMS_w(SMC-2).

use crate::metrics::{Figures, Series, figures};
use crate::model_error::{ModelError, plant_params, replay};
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

/// What the comparison runs.
#[derive(Clone, Debug)]
pub struct CompareConfig {
    /// Where the assembled systems are (fmu-pack writes target/ssp).
    pub ssp_dir: PathBuf,
    /// Where each run's CSV and .log go.
    pub out_dir: PathBuf,
    /// Simulated time per run (s); the paper's case is 5 s.
    pub duration: f64,
    /// Print every FMU message to stderr as it arrives (they always go to the .log files).
    pub echo_messages: bool,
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

/// One system's run: its series, figures and wall time, and the summary of its FMU messages.
pub struct CompareRun {
    /// The recorded series (named by the system).
    pub series: Series,
    /// Its figures.
    pub figures: Figures,
    /// The run's wall time (s); NaN when not measured (`table`).
    pub wall: f64,
    /// One line of what its FMUs logged (empty when nothing).
    pub messages: String,
    /// How far its plant model is from the exact arm on its torques (`model_error`); None for
    /// a recording whose plant is not known (`table`).
    pub model_error: Option<ModelError>,
}

fn run_system(
    ssp_dir: &std::path::Path,
    name: &str,
    out_dir: &std::path::Path,
    duration: f64,
    verbose: bool,
) -> Result<CompareRun> {
    let path = ssp_dir.join(format!("{name}.ssp"));
    let system = System::resolve(ssp::open(&path)?)?;
    let mut opts = recorded_run(&system, 0.0, duration);
    if verbose {
        opts.forward = cosim_engine::Forward::Stderr;
    }
    let csv = out_dir.join(format!("{name}.csv"));
    let params = plant_params(&system, "plant").with_context(|| format!("system {name}"))?;
    let started = Instant::now();
    let report = run(system, &opts, &csv).with_context(|| format!("system {name}"))?;
    let wall = started.elapsed().as_secs_f64();
    let series = read_series(name, &csv)?;
    let model_error = series_model_error(&params, &series)
        .with_context(|| format!("system {name}: the replay into the exact arm"))?;
    Ok(CompareRun {
        figures: figures(&series),
        series,
        wall,
        messages: report.messages.summary_line(),
        model_error: Some(model_error),
    })
}

/// Largest difference between the run's recorded tip deflection and its torques replayed into
/// its own plant model, as a share of the peak: beyond it the replay is not the run (a plant
/// parameter the replay does not know, a disturbance) and the model error is refused.
pub const REPLAY_TOLERANCE: f64 = 1e-6;

/// The model error of a recorded run: its torques replayed into its plant's model and the exact
/// arm (`model_error::replay`), at the run's sampling step; the replay into the plant's own
/// model must give the recorded tip deflection (`REPLAY_TOLERANCE`).
pub fn series_model_error(params: &ArmParams, s: &Series) -> Result<ModelError> {
    let h = match s.t.as_slice() {
        [t0, t1, ..] => t1 - t0,
        _ => bail!("{}: fewer than two samples", s.name),
    };
    if s.t
        .windows(2)
        .any(|w| ((w[1] - w[0]) - h).abs() > 1e-9 * h.max(1.0))
    {
        bail!("{}: not sampled at a constant step", s.name);
    }
    let torques: Vec<[f64; 2]> = (0..s.t.len()).map(|k| [s.u[0][k], s.u[1][k]]).collect();
    let (error, w_model) = replay(params, h, &torques)?;
    let peak = s.w_tip.iter().fold(0.0f64, |m, w| m.max(w.abs()));
    let apart = w_model
        .iter()
        .zip(&s.w_tip)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    if apart > REPLAY_TOLERANCE * peak.max(f64::MIN_POSITIVE) {
        bail!(
            "{}: the torques replayed into the run's own plant model give a tip deflection {apart:.3e} m from the recorded one (peak {peak:.3e} m): the replay is not the run",
            s.name
        );
    }
    Ok(error)
}

/// The table of every run's model error against the exact arm.
pub fn model_error_table(rows: &[CompareRun]) -> String {
    let mut t = String::from(
        "| system | peak w exact (m) | w_tip error (% of peak) | tip position error (mm) | joint-angle drift (rad) | first > 1 % of peak (s) |\n|---|---|---|---|---|---|\n",
    );
    for r in rows {
        let Some(m) = &r.model_error else { continue };
        writeln!(
            t,
            "| {} | {:.4} | {:.2} % | {:.1} | {:.1e} | {} |",
            r.series.name,
            m.peak_w_exact,
            100.0 * m.w_error,
            1e3 * m.tip_error,
            m.angle_drift,
            m.first_crossing
                .map_or("never".to_string(), |t| format!("{t:.3}"))
        )
        .unwrap();
    }
    t
}

fn pct(base: f64, x: f64) -> f64 {
    100.0 * (base - x) / base
}

/// Headline figures of `x` against the baseline: (response improvement, vibration reduction).
pub fn headline(base: &Figures, x: &Figures) -> (f64, f64) {
    (pct(base.settle[1], x.settle[1]), pct(base.rms_w, x.rms_w))
}

/// The table of every run's figures (the `table` command prints it for recorded CSVs).
pub fn figures_table(rows: &[CompareRun]) -> String {
    let mut t = String::from(
        "| system | settle 1 / 2 (s) | overshoot 1 / 2 (%) | RMS w (m) | peak w (m) | peak w / L2 | TV u1 / u2 (N m/s) | peak u1 / u2 (N m) | validity | run time (s) |\n|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for CompareRun {
        series: s,
        figures: f,
        wall,
        ..
    } in rows
    {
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

fn table4(rows: &[CompareRun], baseline: &str) -> String {
    let Some(base) = rows
        .iter()
        .find(|r| r.series.name == baseline)
        .map(|r| r.figures)
    else {
        return format!("baseline {baseline} was not run\n");
    };
    let paper = |n: &str| match n {
        "ifntsmc2" | "ifntsmc2-limited" => "25.1 % / 30.5 %",
        "fntsmc2" | "fntsmc2-limited" => "13.6 % / 19.1 %",
        _ => "-",
    };
    let mut t = format!(
        "| method vs {baseline} | joint-2 response improvement | end-vibration reduction (RMS w) | peak-w reduction | paper (rig, Table 4) |\n|---|---|---|---|---|\n"
    );
    for CompareRun {
        series: s,
        figures: f,
        ..
    } in rows.iter().filter(|r| r.series.name != baseline)
    {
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
    t
}

/// The paper's ordering (IFNTSMC > FNTSMC > SMC) on one group's runs.
#[derive(Clone, Debug, PartialEq)]
pub struct Ordering {
    /// The three systems, best claimed first.
    pub names: [String; 3],
    /// Their joint-2 settling times (s).
    pub settle: [f64; 3],
    /// Their RMS tip deflections (m).
    pub rms_w: [f64; 3],
    /// Whether settling is ordered as claimed.
    pub response_holds: bool,
    /// Whether the RMS tip deflection is.
    pub vibration_holds: bool,
}

/// The ordering of `names` on `rows` (None: not all three ran).
pub fn ordering(rows: &[CompareRun], names: [&str; 3]) -> Option<Ordering> {
    let get = |n: &str| rows.iter().find(|r| r.series.name == n).map(|r| r.figures);
    let (i, f, s) = (get(names[0])?, get(names[1])?, get(names[2])?);
    Some(Ordering {
        names: names.map(str::to_string),
        settle: [i.settle[1], f.settle[1], s.settle[1]],
        rms_w: [i.rms_w, f.rms_w, s.rms_w],
        response_holds: i.settle[1] < f.settle[1] && f.settle[1] < s.settle[1],
        vibration_holds: i.rms_w < f.rms_w && f.rms_w < s.rms_w,
    })
}

fn ordering_verdict(o: Option<&Ordering>) -> String {
    let Some(o) = o else {
        return "ordering: not all of the three systems ran".into();
    };
    let said = |holds: bool| if holds { "holds" } else { "does NOT hold" };
    format!(
        "Ordering {} > {} > {}: joint-2 settling {} ({:.3} / {:.3} / {:.3} s); RMS tip vibration {} ({:.3e} / {:.3e} / {:.3e} m).",
        o.names[0],
        o.names[1],
        o.names[2],
        said(o.response_holds),
        o.settle[0],
        o.settle[1],
        o.settle[2],
        said(o.vibration_holds),
        o.rms_w[0],
        o.rms_w[1],
        o.rms_w[2]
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

/// The sensitivity to the choices the paper leaves open, on the in-process loop.
pub struct Sensitivity {
    /// IFNTSMC-2 at its tuned gains.
    pub ifntsmc: Figures,
    /// SMC-2 at the tuned slope.
    pub smc: Figures,
    /// SMC-2 at each slope c (or why it failed).
    pub slope: Vec<(f64, std::result::Result<Figures, String>)>,
    /// IFNTSMC-2 at each fuzzy output universe Y.
    pub universe: Vec<(f64, Figures)>,
}

/// The sensitivity runs of `duration` s each.
pub fn sensitivity(duration: f64) -> Result<Sensitivity> {
    let two = ControllerParams::paper_two_mode();
    let ifntsmc = in_process_figures(two.clone(), duration)?;
    let mut slope = Vec::new();
    for c in [0.5, 1.0, 2.0, 5.0] {
        let mut p = two.clone();
        p.method = Method::Smc;
        p.c = [c; 2];
        slope.push((
            c,
            in_process_figures(p, duration).map_err(|e| e.to_string()),
        ));
    }
    let mut smc = two.clone();
    smc.method = Method::Smc;
    let smc = in_process_figures(smc, duration)?;
    let mut universe = Vec::new();
    for y in [0.01, 0.1, 1.0, 3.0, 10.0] {
        let mut p = two.clone();
        p.fuzzy.d_sd *= y / p.fuzzy.y;
        p.fuzzy.y = y;
        universe.push((y, in_process_figures(p, duration)?));
    }
    Ok(Sensitivity {
        ifntsmc,
        smc,
        slope,
        universe,
    })
}

fn sensitivity_tables(s: &Sensitivity) -> String {
    let ifntsmc = s.ifntsmc;
    let mut t = String::from(
        "SMC slope c (IFNTSMC-2 fixed at its tuned gains):\n\n| c | SMC-2 settle 2 (s) | SMC-2 RMS w (m) | IFNTSMC-2 response improvement | IFNTSMC-2 vibration reduction |\n|---|---|---|---|---|\n",
    );
    for (c, run) in &s.slope {
        match run {
            Ok(smc) => {
                let (r, v) = headline(smc, &ifntsmc);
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
    let smc = s.smc;
    t.push_str("\nFuzzy output universe Y of IFNTSMC-2 (tuned: 3; D_sd scaled with Y, so the one-sample loop gain bound stays 0.5), against SMC-2 with the tuned c:\n\n| Y (N m) | settle 2 (s) | RMS w (m) | response improvement | vibration reduction |\n|---|---|---|---|---|\n");
    for (y, f) in &s.universe {
        let (r, v) = headline(&smc, f);
        writeln!(
            t,
            "| {y} | {:.3} | {:.3e} | {r:.1} % | {v:.1} % |",
            f.settle[1], f.rms_w
        )
        .unwrap();
    }
    t
}

/// One group of the comparison: its title, its runs (the baseline first), the ordering.
pub struct Group {
    /// The group's title.
    pub title: &'static str,
    /// A short name for its files (`paper`, `limited`).
    pub stem: &'static str,
    /// Its runs, in the order of its systems; the first is the baseline.
    pub runs: Vec<CompareRun>,
    /// The paper's ordering IFNTSMC > FNTSMC > SMC on it.
    pub ordering: Option<Ordering>,
}

/// What the comparison measured.
pub struct CompareReport {
    /// The paper's step and the torque-limited variant.
    pub groups: Vec<Group>,
    /// IFNTSMC-2 on the rig geometry.
    pub rig: CompareRun,
    /// The sensitivity study.
    pub sensitivity: Sensitivity,
    /// The whole comparison's wall time (s).
    pub wall: f64,
}

impl CompareReport {
    /// The run of `system`, in any group.
    pub fn run(&self, system: &str) -> Option<&CompareRun> {
        self.groups
            .iter()
            .flat_map(|g| &g.runs)
            .chain(std::iter::once(&self.rig))
            .find(|r| r.series.name == system)
    }

    /// The report as markdown; `plots[k]` is the plot file of group k, named under its tables.
    pub fn markdown(&self, plots: &[PathBuf]) -> String {
        let mut report =
            String::from("# Comparison (measured on this code; set A unless named otherwise)\n\n");
        for (k, g) in self.groups.iter().enumerate() {
            writeln!(
                report,
                "## {}\n\n{}\n{}\n",
                g.title,
                table4(&g.runs, &g.runs[0].series.name),
                figures_table(&g.runs)
            )
            .unwrap();
            writeln!(report, "{}\n", ordering_verdict(g.ordering.as_ref())).unwrap();
            writeln!(
                report,
                "How far each run's plant model is from the geometrically exact arm: its torques replayed open loop into both from rest (exact model: {} shape functions on {} nodes, the plant's modal damping).\n\n{}",
                crate::model_error::EXACT_MODES,
                crate::model_error::EXACT_NODES,
                model_error_table(&g.runs)
            )
            .unwrap();
            if let Some(plot) = plots.get(k) {
                writeln!(report, "Plot: {}\n", plot.display()).unwrap();
            }
        }
        let (rig, rf) = (&self.rig.series, &self.rig.figures);
        writeln!(
            report,
            "## Rig geometry (L1 = 0.33 m, L2 = 0.30 m, targets 28.130 / 29.868 deg), IFNTSMC-2\n\nsettling {:.3} / {:.3} s, peak w / L2 = {:.3} ({}), peak torque {:.2} / {:.2} N m, run time {:.3} s\n",
            rf.settle[0],
            rf.settle[1],
            rf.peak_w_rel,
            if rig.left_validity { "left the validity domain" } else { "inside the validity domain" },
            rf.peak_u[0],
            rf.peak_u[1],
            self.rig.wall
        )
        .unwrap();
        writeln!(
            report,
            "Its plant model against the exact arm (the same replay):\n\n{}",
            model_error_table(std::slice::from_ref(&self.rig))
        )
        .unwrap();
        writeln!(report, "## Sensitivity to the choices the paper leaves open (in-process loop, bit-identical to the FMU pair)\n\n{}", sensitivity_tables(&self.sensitivity)).unwrap();
        let messages: Vec<String> = self
            .groups
            .iter()
            .flat_map(|g| &g.runs)
            .chain(std::iter::once(&self.rig))
            .filter(|r| !r.messages.is_empty())
            .map(|r| format!("- {}: {}", r.series.name, r.messages))
            .collect();
        if !messages.is_empty() {
            writeln!(
                report,
                "## FMU messages (validity warnings and summaries; one .log beside each CSV)\n\n{}\n",
                messages.join("\n")
            )
            .unwrap();
        }
        writeln!(report, "Total time of the comparison: {:.2} s", self.wall).unwrap();
        report
    }
}

/// The comparison: the paper's systems and their torque-limited variants, the rig geometry and
/// the sensitivity runs; each run's CSV and .log in `cfg.out_dir`.
pub fn study(cfg: &CompareConfig) -> Result<CompareReport> {
    if !cfg.ssp_dir.join("smc2.ssp").exists() {
        bail!(
            "{} has no systems: run `cargo run --release -p fmu-pack` first",
            cfg.ssp_dir.display()
        );
    }
    std::fs::create_dir_all(&cfg.out_dir)
        .with_context(|| format!("cannot create {}", cfg.out_dir.display()))?;
    let started = Instant::now();
    let run = |n: &str| {
        run_system(
            &cfg.ssp_dir,
            n,
            &cfg.out_dir,
            cfg.duration,
            cfg.echo_messages,
        )
    };
    let mut groups = Vec::new();
    for (title, names, stem) in [
        (
            "The paper's step, y_d = (0.5, 0.5) rad, torque limit 100 N m",
            PAPER_SYSTEMS,
            "paper",
        ),
        ("Torque-limited: |u| <= 5 N m", LIMITED_SYSTEMS, "limited"),
    ] {
        let runs = names.iter().map(|n| run(n)).collect::<Result<Vec<_>>>()?;
        let ordering = ordering(&runs, [names[3], names[2], names[0]]);
        groups.push(Group {
            title,
            stem,
            runs,
            ordering,
        });
    }
    let rig = run("rig-ifntsmc2")?;
    let sensitivity = sensitivity(cfg.duration)?;
    Ok(CompareReport {
        groups,
        rig,
        sensitivity,
        wall: started.elapsed().as_secs_f64(),
    })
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
