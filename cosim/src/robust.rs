//! The robustness study (docs/robustness.md), as a function from a [`RobustConfig`] to a
//! [`RobustReport`] (the command line `flexarm-cosim robust` is `cli/robust.rs`). Per
//! torque-limit regime,
//! every method is tuned by the one tuning procedure (cosim/src/tuning/mod.rs) on a training set of
//! seeded scenarios on the 2-mode design model, then evaluated on a held-out set on the truth,
//! the geometrically exact arm, and on the middle rung (the assumed-modes arm with 6 modes and
//! geometric stiffening, the study's truth before the exact arm), all on the sensor path
//! (quantised encoders, noisy strains, the controller's estimator). The report gives per method
//! and regime the median, interquartile range and worst case of settling time, RMS tip
//! deflection and torque variation on the exact arm, paired bootstrap confidence intervals of the
//! differences, and the verdict on the paper's ordering IFNTSMC > FNTSMC > SMC with how sure it
//! is; the same verdicts and the medians on the middle rung; box plots per regime.
//!
//! The runs are the in-process loop (bit-identical to the FMU pair, tests/fmpy), in parallel on
//! `jobs` threads.

use crate::plots::COLOURS;
use crate::scenario::{Outcome, REGIMES, Regime, Scenario, outcome, run, run_exact, truth_params};
use crate::tuning::{Tuned, e_dot_max, tune_with};
use anyhow::{Result, anyhow};
use flexarm::arm::{ArmModel, ArmParams};
use flexarm::control::{Controller, ControllerParams, Method};
use plotters::prelude::*;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The methods compared, in table order.
pub const METHODS: [Method; 4] = [Method::Smc, Method::Ntsmc, Method::Fntsmc, Method::Ifntsmc];
/// Bootstrap resamples per confidence interval, and the interval's level.
pub const BOOTSTRAP: usize = 2000;
/// The confidence intervals' level.
pub const CONFIDENCE: f64 = 0.95;
/// The held-out set's seed is the training seed plus this (the two sets never share a scenario).
pub const HELD_OUT_SEED_OFFSET: u64 = 1_000_003;
/// Most scenarios per set and most threads one study accepts (each held-out scenario is four
/// 5 s runs on the exact arm and four on the middle rung, about 0.6 s of work; the bounds keep a
/// typo from asking for days of work or gigabytes of tables).
pub const MAX_TRAIN: usize = 1_000;
/// Most held-out scenarios (see `MAX_TRAIN`).
pub const MAX_TEST: usize = 100_000;
/// Most threads.
pub const MAX_JOBS: usize = 256;

/// What the study runs.
#[derive(Clone, Copy, Debug)]
pub struct RobustConfig {
    /// Training scenarios per regime (the tuning's cost is their mean J), 1..=`MAX_TRAIN`.
    pub train: usize,
    /// Held-out scenarios per regime, run on the exact arm and the middle rung, 2..=`MAX_TEST`.
    pub test: usize,
    /// Seed of the training set (the held-out set uses seed + `HELD_OUT_SEED_OFFSET`).
    pub seed: u64,
    /// Threads, 1..=`MAX_JOBS`.
    pub jobs: usize,
}

/// The controller of `method` with the tuned gains.
pub fn tuned_params(base: &ControllerParams, t: &Tuned, method: Method) -> ControllerParams {
    let mut p = base.clone();
    p.method = method;
    p.kq[(1, 0)] = t.kq21;
    p.kqd[(1, 0)] = t.kqd21;
    p.c = [t.c; 2];
    p.fuzzy.d_s = t.d_s;
    match method {
        Method::Fntsmc => {
            p.fuzzy.y = t.y_fntsmc;
            p.fuzzy.d_sd = t.d_sd_fntsmc;
        }
        _ => {
            p.fuzzy.y = t.y_ifntsmc;
            p.fuzzy.d_sd = t.d_sd;
            p.fuzzy.tau = t.tau;
            p.fuzzy.xi = t.xi;
        }
    }
    p
}

/// A failed run counts as the worst outcome on every figure.
fn failed() -> Outcome {
    Outcome {
        settling: f64::INFINITY,
        rms_w: f64::INFINITY,
        tv: f64::INFINITY,
        cost: f64::INFINITY,
        settled: false,
    }
}

fn evaluate(c: &Controller, plant_base: &ArmParams, s: &Scenario) -> Outcome {
    let Ok(plant) = s.plant(plant_base) else {
        return failed();
    };
    match run(c, &plant, s) {
        Ok(trace) => outcome(&trace, plant.params.l2),
        Err(_) => failed(),
    }
}

fn evaluate_exact(c: &Controller, base: &ArmParams, s: &Scenario) -> Outcome {
    let Ok(plant) = s.exact_plant(base) else {
        return failed();
    };
    match run_exact(c, &plant, s) {
        Ok(trace) => outcome(&trace, plant.params.l2),
        Err(_) => failed(),
    }
}

/// The tuning's cost on a training set: the mean J of `c` over the scenarios, each on the
/// design model with its tip mass (a failed run is J = infinity).
pub fn mean_cost(c: &Controller, design: &ArmParams, train: &[Scenario], jobs: usize) -> f64 {
    let js = crate::parallel::par_map(train, jobs, |s| evaluate(c, design, s).cost);
    js.iter().sum::<f64>() / js.len() as f64
}

/// The largest e_dot of `c` over the training runs (for G_max); the first failed run's error.
pub fn max_e_dot(
    c: &Controller,
    design: &ArmParams,
    train: &[Scenario],
    jobs: usize,
) -> Result<f64, String> {
    let runs = crate::parallel::par_map(train, jobs, |s| {
        let plant = s.plant(design)?;
        run(c, &plant, s).map(|t| e_dot_max(&t))
    });
    runs.into_iter()
        .try_fold(0.0f64, |m, r| r.map(|x| m.max(x)))
}

/// Tunes every method for `regime` on the training scenarios (2-mode design model with each
/// scenario's tip mass; mean J).
pub fn tune_regime(regime: &Regime, train: &[Scenario], jobs: usize) -> Result<Tuned> {
    let mut base = ControllerParams::paper_two_mode();
    base.torque_limit = [regime.torque_limit; 2];
    let design = base.nominal.clone();
    let cost = |c: &Controller| mean_cost(c, &design, train, jobs);
    let e_dot = |c: &Controller| max_e_dot(c, &design, train, jobs);
    tune_with(&base, &cost, &e_dot).map_err(|e| anyhow!("{}: {e}", regime.name))
}

/// Sorted copy; quantile by linear interpolation (type 7).
fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let pos = q * (sorted.len() - 1) as f64;
    let (i, frac) = (pos.floor() as usize, pos - pos.floor());
    if i + 1 < sorted.len() {
        let (a, b) = (sorted[i], sorted[i + 1]);
        if frac == 0.0 { a } else { a + frac * (b - a) }
    } else {
        sorted[i]
    }
}

fn sorted(v: &[f64]) -> Vec<f64> {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    s
}

/// Median, quartiles and worst case of a sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Summary {
    /// The median.
    pub median: f64,
    /// The first quartile.
    pub q1: f64,
    /// The third quartile.
    pub q3: f64,
    /// The largest value.
    pub worst: f64,
}

/// The summary of `v` (NaN for an empty sample).
pub fn summary(v: &[f64]) -> Summary {
    let s = sorted(v);
    Summary {
        median: quantile(&s, 0.5),
        q1: quantile(&s, 0.25),
        q3: quantile(&s, 0.75),
        worst: s.last().copied().unwrap_or(f64::NAN),
    }
}

/// Percentile bootstrap interval (level `CONFIDENCE`) of the median of the paired differences
/// a_i - b_i, seeded: (median, lower, upper).
pub fn paired_median_difference(a: &[f64], b: &[f64], seed: u64) -> (f64, f64, f64) {
    let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
    let point = quantile(&sorted(&d), 0.5);
    let medians = bootstrap_medians(&d, seed);
    let tail = (1.0 - CONFIDENCE) / 2.0;
    (
        point,
        quantile(&medians, tail),
        quantile(&medians, 1.0 - tail),
    )
}

/// The medians of `BOOTSTRAP` resamples (with replacement, seeded) of `d`, sorted.
fn bootstrap_medians(d: &[f64], seed: u64) -> Vec<f64> {
    let mut rng = fastrand::Rng::with_seed(seed);
    let mut medians: Vec<f64> = (0..BOOTSTRAP)
        .map(|_| {
            let sample: Vec<f64> = (0..d.len()).map(|_| d[rng.usize(..d.len())]).collect();
            quantile(&sorted(&sample), 0.5)
        })
        .collect();
    medians.sort_by(f64::total_cmp);
    medians
}

/// The verdict on "x beats y" (lower is better) from the interval of x - y.
pub fn verdict(ci: (f64, f64, f64)) -> &'static str {
    if ci.2 < 0.0 {
        "better"
    } else if ci.1 > 0.0 {
        "worse"
    } else {
        "undecided"
    }
}

const FIGURES: [(&str, &str); 3] = [
    ("settling time (later joint, s)", "s"),
    ("RMS tip deflection (m)", "m"),
    ("torque variation (N m/s)", "N m/s"),
];

/// A figure's value as the report prints it (settling in ms resolution, deflection in 4
/// significant digits, torque variation to 0.1 N m/s); `k` indexes settling, RMS w, TV.
pub fn fmt(k: usize, x: f64, signed: bool) -> String {
    match (k, signed) {
        (0, false) => format!("{x:.3}"),
        (0, true) => format!("{x:+.3}"),
        (1, false) => format!("{x:.3e}"),
        (1, true) => format!("{x:+.3e}"),
        (_, false) => format!("{x:.1}"),
        (_, true) => format!("{x:+.1}"),
    }
}

fn pick(o: &Outcome, k: usize) -> f64 {
    [o.settling, o.rms_w, o.tv][k]
}

/// The value axis of a box plot: the finite values' range padded by 5 % on each side; a
/// single value gets +-1 around it, no finite value at all (every run failed) the range 0..1.
fn value_range(data: &[Vec<f64>]) -> (f64, f64) {
    let (lo, hi) = data
        .iter()
        .flatten()
        .filter(|x| x.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    if lo < hi {
        (lo - 0.05 * (hi - lo), hi + 0.05 * (hi - lo))
    } else if lo == hi {
        (lo - 1.0, lo + 1.0)
    } else {
        (0.0, 1.0)
    }
}

/// One box of a box plot at abscissa `x`, from a sorted sample: the quartile box (0.6 wide),
/// and the lines: the median across it, the whiskers from the quartiles to the extremes, and
/// the whiskers' caps (0.3 wide). None for an empty sample.
#[derive(Debug, PartialEq)]
struct BoxShape {
    quartiles: [(f64, f64); 2],
    lines: [[(f64, f64); 2]; 5],
}

fn box_shape(x: f64, sorted: &[f64]) -> Option<BoxShape> {
    let (&w_lo, &w_hi) = (sorted.first()?, sorted.last()?);
    let (q1, med, q3) = (
        quantile(sorted, 0.25),
        quantile(sorted, 0.5),
        quantile(sorted, 0.75),
    );
    Some(BoxShape {
        quartiles: [(x - 0.3, q1), (x + 0.3, q3)],
        lines: [
            [(x - 0.3, med), (x + 0.3, med)],
            [(x, q3), (x, w_hi)],
            [(x, q1), (x, w_lo)],
            [(x - 0.15, w_hi), (x + 0.15, w_hi)],
            [(x - 0.15, w_lo), (x + 0.15, w_lo)],
        ],
    })
}

/// The training set (seed `seed`) and the held-out set (seed `seed + HELD_OUT_SEED_OFFSET`).
pub fn scenario_sets(
    seed: u64,
    train: usize,
    test: usize,
    torque_limit: f64,
) -> (Vec<Scenario>, Vec<Scenario>) {
    let set = |seed: u64, n: usize| -> Vec<Scenario> {
        (0..n as u64)
            .map(|i| Scenario::draw(seed, i, torque_limit))
            .collect()
    };
    (set(seed, train), set(seed + HELD_OUT_SEED_OFFSET, test))
}

/// The abscissa of a box plot: one unit per method, box i centred on i.
fn x_axis() -> std::ops::Range<f64> {
    -0.5..METHODS.len() as f64 - 0.5
}

/// The colour of method i's box (the plots' palette, in order).
fn method_colour(i: usize) -> RGBColor {
    COLOURS[i % COLOURS.len()]
}

/// The verdict on the paper's ordering IFNTSMC > FNTSMC > SMC for one figure, from the
/// verdicts of its two steps: it holds only if both are "better".
fn ordering(ifntsmc_vs_fntsmc: &str, fntsmc_vs_smc: &str) -> &'static str {
    let steps = [ifntsmc_vs_fntsmc, fntsmc_vs_smc];
    if steps.iter().all(|&v| v == "better") {
        "holds"
    } else if steps.contains(&"worse") {
        "does NOT hold"
    } else {
        "undecided (an interval contains 0)"
    }
}

/// The box plots of one regime's held-out results (one panel per figure) into `path`.
pub fn box_plot(path: &Path, r: &RegimeReport) -> Result<()> {
    let title = format!(
        "Held-out scenarios on the exact arm, torque limit {}",
        r.regime.name
    );
    let (title, results) = (title.as_str(), &r.results);
    let root = SVGBackend::new(path, (1500, 460)).into_drawing_area();
    root.fill(&WHITE)
        .map_err(|e| anyhow!("{}: {e}", path.display()))?;
    let root = root
        .titled(title, ("sans-serif", 18))
        .map_err(|e| anyhow!("{}: {e}", path.display()))?;
    for (k, area) in root.split_evenly((1, 3)).iter().enumerate() {
        let data: Vec<Vec<f64>> = results
            .iter()
            .map(|r| {
                sorted(
                    &r.iter()
                        .map(|o| pick(o, k))
                        .filter(|x| x.is_finite())
                        .collect::<Vec<_>>(),
                )
            })
            .collect();
        let (lo, hi) = value_range(&data);
        let mut chart = ChartBuilder::on(area)
            .caption(FIGURES[k].0, ("sans-serif", 15))
            .margin(10)
            .x_label_area_size(28)
            .y_label_area_size(70)
            .build_cartesian_2d(x_axis(), lo..hi)
            .map_err(|e| anyhow!("box plot: {e}"))?;
        chart
            .configure_mesh()
            .x_labels(4)
            .x_label_formatter(&|x| {
                let i = x.round() as usize;
                METHODS
                    .get(i)
                    .map_or(String::new(), |m| m.name().to_string())
            })
            .y_desc(FIGURES[k].1)
            .draw()
            .map_err(|e| anyhow!("box plot: {e}"))?;
        for (i, v) in data.iter().enumerate() {
            let Some(b) = box_shape(i as f64, v) else {
                continue;
            };
            let c = method_colour(i);
            chart
                .draw_series([Rectangle::new(b.quartiles, c.stroke_width(2))])
                .map_err(|e| anyhow!("box plot: {e}"))?;
            for seg in b.lines {
                chart
                    .draw_series([PathElement::new(seg.to_vec(), c.stroke_width(2))])
                    .map_err(|e| anyhow!("box plot: {e}"))?;
            }
        }
    }
    root.present()
        .map_err(|e| anyhow!("{}: {e}", path.display()))?;
    Ok(())
}

/// One paired comparison of two methods on the held-out set.
#[derive(Clone, Debug, PartialEq)]
pub struct Comparison {
    /// The method whose figures come first (x - y).
    pub x: Method,
    /// The other.
    pub y: Method,
    /// Per figure (settling, RMS w, TV): the median of the paired differences and its
    /// bootstrap interval (point, low, high).
    pub intervals: [(f64, f64, f64); 3],
    /// Per figure: `better`, `worse` or undecided (`verdict`).
    pub verdicts: [&'static str; 3],
}

/// The pairs compared, in table order; the first two are the ordering's steps.
pub const COMPARED: [(Method, Method); 4] = [
    (Method::Ifntsmc, Method::Fntsmc),
    (Method::Fntsmc, Method::Smc),
    (Method::Ifntsmc, Method::Smc),
    (Method::Fntsmc, Method::Ntsmc),
];

/// One torque-limit regime: the tuning, the held-out results, the comparisons, the ordering.
pub struct RegimeReport {
    /// The regime.
    pub regime: Regime,
    /// The gains the procedure chose on the training set.
    pub tuned: Tuned,
    /// Wall time of the tuning (s).
    pub tune_seconds: f64,
    /// Wall time of the evaluation (s).
    pub eval_seconds: f64,
    /// The held-out scenarios.
    pub test: Vec<Scenario>,
    /// Per method of `METHODS`, the outcome of each held-out scenario on the exact arm.
    pub results: Vec<Vec<Outcome>>,
    /// The paired comparisons of `COMPARED` on the exact arm.
    pub comparisons: Vec<Comparison>,
    /// Per figure, the verdict on the paper's ordering IFNTSMC > FNTSMC > SMC on the exact arm.
    pub ordering: [&'static str; 3],
    /// The same scenarios on the middle rung (6 modes, geometric stiffening), per method.
    pub stiffened: Vec<Vec<Outcome>>,
    /// The paired comparisons on the middle rung.
    pub stiffened_comparisons: Vec<Comparison>,
    /// The ordering's verdicts on the middle rung.
    pub stiffened_ordering: [&'static str; 3],
}

impl RegimeReport {
    /// The outcomes of `method`.
    pub fn outcomes(&self, method: Method) -> &[Outcome] {
        let i = METHODS.iter().position(|&m| m == method).expect("a method");
        &self.results[i]
    }
}

/// What the study measured.
pub struct RobustReport {
    /// What it ran.
    pub config: RobustConfig,
    /// One per regime of `REGIMES`.
    pub regimes: Vec<RegimeReport>,
    /// The whole study's wall time (s).
    pub wall: f64,
}

/// The bootstrap seeds of the exact arm's comparisons are the middle rung's xor this (the
/// middle rung keeps the seeds it had as the study's truth, so its intervals are those).
const EXACT_SEED: u64 = 0xE7AC_7A2A;

/// The paired comparisons of `COMPARED` on one set of results (per method of `METHODS`) and
/// the ordering's verdict per figure; the bootstrap seeded by `seed`, the regime and the pair.
fn compare_methods(
    results: &[Vec<Outcome>],
    seed: u64,
    ri: usize,
) -> (Vec<Comparison>, [&'static str; 3]) {
    let idx = |m: Method| METHODS.iter().position(|&x| x == m).expect("a method");
    let comparisons: Vec<Comparison> = COMPARED
        .iter()
        .enumerate()
        .map(|(pi, &(x, y))| {
            let intervals: [(f64, f64, f64); 3] = std::array::from_fn(|k| {
                let ax: Vec<f64> = results[idx(x)].iter().map(|o| pick(o, k)).collect();
                let ay: Vec<f64> = results[idx(y)].iter().map(|o| pick(o, k)).collect();
                paired_median_difference(&ax, &ay, seed ^ ((ri * 16 + pi * 4 + k) as u64))
            });
            Comparison {
                x,
                y,
                verdicts: intervals.map(verdict),
                intervals,
            }
        })
        .collect();
    let ordering =
        std::array::from_fn(|k| ordering(comparisons[0].verdicts[k], comparisons[1].verdicts[k]));
    (comparisons, ordering)
}

/// The study (module documentation); an error names the size out of its range.
pub fn study(cfg: &RobustConfig) -> Result<RobustReport> {
    if !(1..=MAX_TRAIN).contains(&cfg.train) || !(2..=MAX_TEST).contains(&cfg.test) {
        return Err(anyhow!(
            "--train must be in 1..={MAX_TRAIN} and --test in 2..={MAX_TEST} (got {} and {})",
            cfg.train,
            cfg.test
        ));
    }
    if !(1..=MAX_JOBS).contains(&cfg.jobs) {
        return Err(anyhow!("--jobs {}: between 1 and {MAX_JOBS}", cfg.jobs));
    }
    let (jobs, started) = (cfg.jobs, std::time::Instant::now());
    let stiffened_params = truth_params();
    let mut regimes = Vec::new();
    for (ri, regime) in REGIMES.iter().enumerate() {
        let (train, test) = scenario_sets(cfg.seed, cfg.train, cfg.test, regime.torque_limit);
        let t0 = std::time::Instant::now();
        let tuned = tune_regime(regime, &train, jobs)?;
        let tune_seconds = t0.elapsed().as_secs_f64();
        let mut base = ControllerParams::paper_two_mode();
        base.torque_limit = [regime.torque_limit; 2];
        let nominal = ArmModel::new(&base.nominal).map_err(|e| anyhow!("{e}"))?;
        let exact_base = base.nominal.clone();
        let t1 = std::time::Instant::now();
        let controllers: Vec<Controller> = METHODS
            .iter()
            .map(|&m| Controller::new(tuned_params(&base, &tuned, m), nominal.clone()))
            .collect();
        let results: Vec<Vec<Outcome>> = controllers
            .iter()
            .map(|c| crate::parallel::par_map(&test, jobs, |s| evaluate_exact(c, &exact_base, s)))
            .collect();
        let stiffened: Vec<Vec<Outcome>> = controllers
            .iter()
            .map(|c| crate::parallel::par_map(&test, jobs, |s| evaluate(c, &stiffened_params, s)))
            .collect();
        let eval_seconds = t1.elapsed().as_secs_f64();
        let (comparisons, ordering) = compare_methods(&results, cfg.seed ^ EXACT_SEED, ri);
        let (stiffened_comparisons, stiffened_ordering) = compare_methods(&stiffened, cfg.seed, ri);
        regimes.push(RegimeReport {
            regime: *regime,
            tuned,
            tune_seconds,
            eval_seconds,
            test,
            results,
            comparisons,
            ordering,
            stiffened,
            stiffened_comparisons,
            stiffened_ordering,
        });
    }
    Ok(RobustReport {
        config: *cfg,
        regimes,
        wall: started.elapsed().as_secs_f64(),
    })
}

impl RobustReport {
    /// The per-scenario table: regime, plant (`exact`, `stiffened`), method, scenario and its
    /// figures, one row each.
    pub fn per_scenario_csv(&self) -> String {
        let mut rows_csv =
            String::from("regime,plant,method,scenario,settling,rms_w,tv,cost,settled\n");
        for r in &self.regimes {
            for (plant, results) in [("exact", &r.results), ("stiffened", &r.stiffened)] {
                for (m, res) in METHODS.iter().zip(results) {
                    for (s, o) in r.test.iter().zip(res) {
                        writeln!(
                            rows_csv,
                            "{},{plant},{},{},{},{},{},{},{}",
                            r.regime.torque_limit,
                            m.name(),
                            s.index,
                            o.settling,
                            o.rms_w,
                            o.tv,
                            o.cost,
                            u8::from(o.settled)
                        )
                        .unwrap();
                    }
                }
            }
        }
        rows_csv
    }

    /// The report as markdown; `plots[k]` is the box-plot file of regime k, named under it.
    pub fn markdown(&self, plots: &[PathBuf]) -> String {
        let c = &self.config;
        let mut report = format!(
            "# Robustness study (set A, the paper's 0.5 rad step, 5 s)\n\n\
             Per regime: tuned on {} training scenarios (seed {}) on the 2-mode design model, evaluated on {} held-out scenarios (seed {}) on the truth, the geometrically exact arm, and on the middle rung (the assumed-modes arm with 6 modes and geometric stiffening, the study's truth before the exact arm); every run on the sensor path. Lower is better for every figure; intervals are {:.0} % paired percentile bootstraps ({} resamples) of the median difference.\n\n",
            c.train,
            c.seed,
            c.test,
            c.seed + HELD_OUT_SEED_OFFSET,
            100.0 * CONFIDENCE,
            BOOTSTRAP
        );
        for (ri, r) in self.regimes.iter().enumerate() {
            regime_markdown(&mut report, r);
            if let Some(plot) = plots.get(ri) {
                writeln!(
                    report,
                    "\nBox plots (box: quartiles, line: median, whiskers: extremes): {}\n",
                    plot.display()
                )
                .unwrap();
            }
        }
        writeln!(
            report,
            "Total time: {:.1} s on {} threads.",
            self.wall, c.jobs
        )
        .unwrap();
        report
    }
}

fn regime_markdown(report: &mut String, r: &RegimeReport) {
    let tuned = &r.tuned;
    writeln!(
        report,
        "## Torque limit {}\n\nTuned (tuning {:.1} s, evaluation {:.1} s): kq21 = {}, kqd21 = {}, c = {}, FNTSMC Y = {} (D_sd {:.4}), IFNTSMC Y = {}, tau = {}, xi = {} (D_sd {:.4}); training J: {}. Grid searches ended: {}.\n",
        r.regime.name,
        r.tune_seconds,
        r.eval_seconds,
        tuned.kq21,
        tuned.kqd21,
        tuned.c,
        tuned.y_fntsmc,
        tuned.d_sd_fntsmc,
        tuned.y_ifntsmc,
        tuned.tau,
        tuned.xi,
        tuned.d_sd,
        tuned
            .costs
            .iter()
            .map(|(m, j)| format!("{} {j:.4}", m.name()))
            .collect::<Vec<_>>()
            .join(", "),
        tuned
            .edges
            .iter()
            .map(|(n, e)| format!("{n} {e:?}"))
            .collect::<Vec<_>>()
            .join(", ")
    )
    .unwrap();
    report.push_str("| method | settled | settling median [IQR] worst (s) | RMS w median [IQR] worst (m) | TV median [IQR] worst (N m/s) |\n|---|---|---|---|---|\n");
    for (m, res) in METHODS.iter().zip(&r.results) {
        let cells: Vec<String> = (0..3)
            .map(|k| {
                let s = summary(&res.iter().map(|o| pick(o, k)).collect::<Vec<_>>());
                format!(
                    "{} [{}, {}] {}",
                    fmt(k, s.median, false),
                    fmt(k, s.q1, false),
                    fmt(k, s.q3, false),
                    fmt(k, s.worst, false)
                )
            })
            .collect();
        writeln!(
            report,
            "| {} | {} / {} | {} | {} | {} |",
            m.name(),
            res.iter().filter(|o| o.settled).count(),
            res.len(),
            cells[0],
            cells[1],
            cells[2]
        )
        .unwrap();
    }
    report.push_str("\n| comparison (x - y) | settling | RMS w | TV |\n|---|---|---|---|\n");
    for cmp in &r.comparisons {
        let cells: Vec<String> = (0..3)
            .map(|k| {
                let ci = cmp.intervals[k];
                format!(
                    "{} [{}, {}] {}",
                    fmt(k, ci.0, true),
                    fmt(k, ci.1, true),
                    fmt(k, ci.2, true),
                    cmp.verdicts[k]
                )
            })
            .collect();
        writeln!(
            report,
            "| {} - {} | {} | {} | {} |",
            cmp.x.name(),
            cmp.y.name(),
            cells[0],
            cells[1],
            cells[2]
        )
        .unwrap();
    }
    report.push_str("\nThe paper's ordering IFNTSMC > FNTSMC > SMC on the exact arm, per figure (both steps must be \"better\" with the interval clear of 0):\n\n");
    ordering_lines(report, &r.comparisons, &r.ordering);
    report.push_str("\nOn the middle rung (6 modes, geometric stiffening), the same scenarios: medians, settled runs and the ordering.\n\n| method | settled | settling median (s) | RMS w median (m) | TV median (N m/s) |\n|---|---|---|---|---|\n");
    for (m, res) in METHODS.iter().zip(&r.stiffened) {
        let medians: Vec<String> = (0..3)
            .map(|k| {
                let s = summary(&res.iter().map(|o| pick(o, k)).collect::<Vec<_>>());
                fmt(k, s.median, false)
            })
            .collect();
        writeln!(
            report,
            "| {} | {} / {} | {} | {} | {} |",
            m.name(),
            res.iter().filter(|o| o.settled).count(),
            res.len(),
            medians[0],
            medians[1],
            medians[2]
        )
        .unwrap();
    }
    report.push('\n');
    ordering_lines(report, &r.stiffened_comparisons, &r.stiffened_ordering);
    let same = r.ordering == r.stiffened_ordering;
    writeln!(
        report,
        "\nThe exact arm {} the middle rung's verdicts on the ordering.",
        if same { "keeps" } else { "changes" }
    )
    .unwrap();
}

fn ordering_lines(report: &mut String, comparisons: &[Comparison], ordering: &[&str; 3]) {
    for (k, (figure, _)) in FIGURES.iter().enumerate() {
        let (a1, a2) = (comparisons[0].verdicts[k], comparisons[1].verdicts[k]);
        writeln!(
            report,
            "- {figure}: {} (IFNTSMC vs FNTSMC {a1}, FNTSMC vs SMC {a2})",
            ordering[k]
        )
        .unwrap();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_summary_and_the_bootstrap_interval_follow_their_definitions() {
        let v: Vec<f64> = (1..=9).map(f64::from).collect();
        let s = summary(&v);
        assert_eq!((s.median, s.q1, s.q3, s.worst), (5.0, 3.0, 7.0, 9.0));
        assert_eq!(quantile(&[1.0, 2.0], 0.5), 1.5);
        // the ends are the extremes, one value is every quantile, none is NaN
        assert_eq!((quantile(&v, 0.0), quantile(&v, 1.0)), (1.0, 9.0));
        assert_eq!(quantile(&[3.0], 0.5), 3.0);
        assert!(quantile(&[], 0.5).is_nan());
        // a shift of every pair by -1 is "better" with an interval at exactly -1
        let a: Vec<f64> = (0..50).map(|i| f64::from(i) * 0.1).collect();
        let b: Vec<f64> = a.iter().map(|x| x + 1.0).collect();
        let ci = paired_median_difference(&a, &b, 1);
        assert!(
            (ci.0 + 1.0).abs() < 1e-12 && (ci.1 + 1.0).abs() < 1e-12 && (ci.2 + 1.0).abs() < 1e-12
        );
        assert_eq!(verdict(ci), "better");
        assert_eq!(verdict((1.0, 0.5, 2.0)), "worse");
        // differences centred on 0 leave it undecided
        let c: Vec<f64> = (0..60)
            .map(|i| if i % 2 == 0 { 1.0 } else { -1.0 })
            .collect();
        let zeros = vec![0.0; 60];
        assert_eq!(
            verdict(paired_median_difference(&c, &zeros, 3)),
            "undecided"
        );
        // the interval is the 2.5 % and 97.5 % quantiles of the resampled medians of the
        // differences (100 differences 0, 0.1, ..., 9.9 against 0)
        let spread: Vec<f64> = (0..100).map(|i| f64::from(i) * 0.1).collect();
        let ci = paired_median_difference(&spread, &[0.0; 100], 9);
        let m = bootstrap_medians(&spread, 9);
        assert_eq!(m.len(), BOOTSTRAP);
        assert!(m.windows(2).all(|w| w[0] <= w[1]));
        assert!((ci.1 - quantile(&m, 0.025)).abs() < 1e-9, "{ci:?}");
        assert!((ci.2 - quantile(&m, 0.975)).abs() < 1e-9, "{ci:?}");
        assert!(
            (ci.0 - 4.95).abs() < 1e-12 && ci.1 < ci.0 && ci.0 < ci.2,
            "{ci:?}"
        );
        assert!(
            ci.2 - ci.1 < 3.0,
            "a 95 % interval of the median, not the range: {ci:?}"
        );
        // an interval that touches 0 does not clear it
        assert_eq!(verdict((-1.0, -2.0, 0.0)), "undecided");
        assert_eq!(verdict((1.0, 0.0, 2.0)), "undecided");
        // the same seed gives the same interval
        assert_eq!(
            paired_median_difference(&c, &zeros, 3),
            paired_median_difference(&c, &zeros, 3)
        );
    }

    #[test]
    fn a_scenario_whose_plant_cannot_be_built_is_the_worst_outcome() {
        let base = ControllerParams::paper_two_mode();
        let c = Controller::new(base.clone(), ArmModel::new(&base.nominal).unwrap());
        let mut s = Scenario::draw(1, 0, 5.0);
        let ok = evaluate(&c, &base.nominal, &s);
        let plant = s.plant(&base.nominal).unwrap();
        let direct = outcome(&run(&c, &plant, &s).unwrap(), plant.params.l2);
        assert_eq!(ok, direct);
        assert!(ok.settling.is_finite() && ok.cost.is_finite());
        // a negative tip mass: no plant, and every figure is the worst
        s.tip_mass_factor = -1.0;
        let bad = evaluate(&c, &base.nominal, &s);
        assert_eq!(
            (bad.settling, bad.rms_w, bad.tv, bad.cost, bad.settled),
            (
                f64::INFINITY,
                f64::INFINITY,
                f64::INFINITY,
                f64::INFINITY,
                false
            )
        );
    }

    #[test]
    fn the_training_cost_is_the_mean_j_and_g_max_uses_the_largest_e_dot() {
        let base = ControllerParams::paper_two_mode();
        let c = Controller::new(base.clone(), ArmModel::new(&base.nominal).unwrap());
        let train: Vec<Scenario> = (0..3).map(|i| Scenario::draw(7, i, 5.0)).collect();
        let alone: Vec<f64> = train
            .iter()
            .map(|s| evaluate(&c, &base.nominal, s).cost)
            .collect();
        let mean = (alone[0] + alone[1] + alone[2]) / 3.0;
        assert!((mean_cost(&c, &base.nominal, &train, 2) - mean).abs() < 1e-12 * mean);
        let e: Vec<f64> = train
            .iter()
            .map(|s| e_dot_max(&run(&c, &s.plant(&base.nominal).unwrap(), s).unwrap()))
            .collect();
        assert_eq!(
            max_e_dot(&c, &base.nominal, &train, 2).unwrap(),
            e[0].max(e[1]).max(e[2])
        );
        // a scenario without a plant: the cost is infinite, and G_max has no e_dot
        let mut bad = train.clone();
        bad[1].tip_mass_factor = -1.0;
        assert_eq!(mean_cost(&c, &base.nominal, &bad, 2), f64::INFINITY);
        assert!(max_e_dot(&c, &base.nominal, &bad, 2).is_err());
    }

    #[test]
    fn the_held_out_set_is_drawn_from_its_own_seed_and_shares_no_scenario() {
        let (train, test) = scenario_sets(2022, 5, 7, 5.0);
        assert_eq!((train.len(), test.len()), (5, 7));
        for (i, s) in train.iter().enumerate() {
            assert_eq!(*s, Scenario::draw(2022, i as u64, 5.0));
        }
        for (i, s) in test.iter().enumerate() {
            assert_eq!(*s, Scenario::draw(2022 + 1_000_003, i as u64, 5.0));
            assert!(train.iter().all(|t| t.tip_mass_factor != s.tip_mass_factor));
        }
    }

    #[test]
    fn each_method_gets_its_own_tuned_gains() {
        use crate::tuning::grid::Edge;
        let base = ControllerParams::paper_two_mode();
        let t = Tuned {
            kq21: 11.0,
            kqd21: 12.0,
            kq_cost: 1.0,
            c: 13.0,
            d_s: 14.0,
            d_sd: 15.0,
            d_sd_fntsmc: 16.0,
            g_max: 1.0,
            y_fntsmc: 17.0,
            y_ifntsmc: 18.0,
            tau: 0.19,
            xi: 0.2,
            costs: vec![],
            edges: vec![("c", Edge::Interior)],
        };
        for m in METHODS {
            let p = tuned_params(&base, &t, m);
            assert_eq!(p.method, m);
            assert_eq!((p.kq[(1, 0)], p.kqd[(1, 0)], p.c), (11.0, 12.0, [13.0; 2]));
            // the other entries of Kq, Kqd stay the base's
            let (mut kq, mut kqd) = (p.kq, p.kqd);
            kq[(1, 0)] = base.kq[(1, 0)];
            kqd[(1, 0)] = base.kqd[(1, 0)];
            assert_eq!((kq, kqd), (base.kq, base.kqd), "{m:?}");
            assert_eq!(p.fuzzy.d_s, 14.0);
            let f = p.fuzzy;
            if m == Method::Fntsmc {
                // fixed universes: its own Y and D_sd, the base's tau and xi (unused)
                assert_eq!(
                    (f.y, f.d_sd, f.tau, f.xi),
                    (17.0, 16.0, base.fuzzy.tau, base.fuzzy.xi)
                );
            } else {
                assert_eq!((f.y, f.d_sd, f.tau, f.xi), (18.0, 15.0, 0.19, 0.2), "{m:?}");
            }
        }
    }

    #[test]
    fn the_ordering_holds_only_when_both_steps_are_better() {
        assert_eq!(ordering("better", "better"), "holds");
        for (a, b) in [
            ("better", "worse"),
            ("worse", "better"),
            ("worse", "undecided"),
        ] {
            assert_eq!(ordering(a, b), "does NOT hold", "{a}, {b}");
        }
        for (a, b) in [("better", "undecided"), ("undecided", "better")] {
            assert_eq!(
                ordering(a, b),
                "undecided (an interval contains 0)",
                "{a}, {b}"
            );
        }
    }

    #[test]
    fn a_box_spans_the_quartiles_and_its_whiskers_the_extremes() {
        let v: Vec<f64> = (1..=9).map(f64::from).collect();
        let b = box_shape(2.0, &v).unwrap();
        let close = |p: (f64, f64), q: (f64, f64)| (p.0 - q.0).abs() < 1e-12 && p.1 == q.1;
        let expect_box = [(1.7, 3.0), (2.3, 7.0)];
        assert!(close(b.quartiles[0], expect_box[0]) && close(b.quartiles[1], expect_box[1]));
        let expect_lines = [
            [(1.7, 5.0), (2.3, 5.0)],
            [(2.0, 7.0), (2.0, 9.0)],
            [(2.0, 3.0), (2.0, 1.0)],
            [(1.85, 9.0), (2.15, 9.0)],
            [(1.85, 1.0), (2.15, 1.0)],
        ];
        for (got, want) in b.lines.iter().zip(&expect_lines) {
            assert!(close(got[0], want[0]) && close(got[1], want[1]), "{got:?}");
        }
        assert_eq!(box_shape(0.0, &[]), None);
        // every method's box fits the abscissa, each in a colour of its own
        let axis = x_axis();
        for i in 0..METHODS.len() {
            let b = box_shape(i as f64, &v).unwrap();
            let xs = b
                .quartiles
                .iter()
                .chain(b.lines.iter().flatten())
                .map(|p| p.0);
            assert!(xs.clone().all(|x| axis.contains(&x)), "box {i}");
            for j in 0..i {
                assert_ne!(method_colour(i), method_colour(j), "boxes {i} and {j}");
            }
        }
        // the value axis: 5 % beyond the finite extremes; one value +-1; nothing finite 0..1
        let (lo, hi) = value_range(&[vec![1.0, 2.0], vec![3.0, 5.0, f64::INFINITY]]);
        assert!(
            (lo - 0.8).abs() < 1e-12 && (hi - 5.2).abs() < 1e-12,
            "{lo} {hi}"
        );
        assert_eq!(value_range(&[vec![2.0, 2.0]]), (1.0, 3.0));
        assert_eq!(value_range(&[vec![f64::INFINITY], vec![]]), (0.0, 1.0));
    }

    #[test]
    fn figures_print_at_their_resolution() {
        assert_eq!(fmt(0, 1.23456, false), "1.235");
        assert_eq!(fmt(0, 1.23456, true), "+1.235");
        assert_eq!(fmt(1, 0.000123456, false), "1.235e-4");
        assert_eq!(fmt(1, -0.000123456, true), "-1.235e-4");
        assert_eq!(fmt(2, 12.34, false), "12.3");
        assert_eq!(fmt(2, 12.34, true), "+12.3");
    }
}
