//! The truth-model study (docs/truth-model.md), as a function from a [`TruthConfig`] to a
//! [`TruthReport`] (the command line `flexarm-cosim truth` is `cli/truth.rs`). Each controller,
//! designed on its nominal model (2 modes, or 1 for IFNTSMC-1, no stiffening), runs against
//! three plants through the master and the FMUs: the plant it was designed on; the middle rung,
//! the same assumed-modes arm with 6 modes and geometric stiffening (`systems/params/truth.ssv`,
//! the study's truth before the exact plant existed); and the truth, the geometrically exact
//! arm (ExactArm.fmu, `systems/params/exact.ssv`, docs/exact-model.md). The report puts the
//! figures side by side, measures the spillover beyond mode 2 (their share of the tip
//! deflection and of the modal energy) and states, by a named criterion, whether the paper's
//! claim "the 2-mode model is adequate, the 1-mode is not" holds against the truth, and what the
//! middle rung would have said.
//!
//! Criterion (`ADEQUACY_TOLERANCE`): a nominal model is adequate for a controller when moving
//! from the design plant to the truth changes none of joint 2's settling time, the RMS tip
//! deflection and the total torque variation by more than the tolerance (relative), and the
//! truth run settles.

use crate::compare::{RECORDED, read_columns, read_series, recorded_run};
use crate::metrics::{Figures, Series, figures};
use anyhow::{Context, Result, bail};
use cosim_engine::{System, run, ssp};
use flexarm::arm::{ArmModel, ArmParams, MAX_MODES};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// (design-plant system, stiffened 6-mode system, exact-plant system, label).
pub const PAIRS: &[(&str, &str, &str, &str)] = &[
    ("smc2", "smc2-truth", "smc2-exact", "SMC-2"),
    ("ntsmc2", "ntsmc2-truth", "ntsmc2-exact", "NTSMC-2"),
    ("fntsmc2", "fntsmc2-truth", "fntsmc2-exact", "FNTSMC-2"),
    ("ifntsmc2", "ifntsmc2-truth", "ifntsmc2-exact", "IFNTSMC-2"),
    ("ifntsmc1", "ifntsmc1-truth", "ifntsmc1-exact", "IFNTSMC-1"),
    (
        "rig-ifntsmc2-sensors",
        "rig-ifntsmc2-sensors-truth",
        "rig-ifntsmc2-sensors-exact",
        "IFNTSMC-2 rig geometry, sensors",
    ),
];

/// Largest relative change of a figure between the design plant and the truth that still
/// counts as "the nominal model is adequate" (a named choice: the paper gives no number).
pub const ADEQUACY_TOLERANCE: f64 = 0.10;

/// The plant parameters the modal bookkeeping needs, recorded beside the figures.
const SHAPE_PARAMETERS: [&str; 4] = ["plant.rho", "plant.EI", "plant.m_tip", "plant.J_tip"];

/// What the study runs.
#[derive(Clone, Debug)]
pub struct TruthConfig {
    /// Where the assembled systems are (fmu-pack writes target/ssp).
    pub ssp_dir: PathBuf,
    /// Where each run's CSV goes.
    pub out_dir: PathBuf,
    /// Simulated time per run (s); the paper's case is 5 s.
    pub duration: f64,
}

/// The recorded modal coordinates and rates of all six modes.
fn modal_variables() -> Vec<String> {
    (1..=MAX_MODES)
        .map(|k| format!("plant.q{k}"))
        .chain((1..=MAX_MODES).map(|k| format!("plant.dq{k}")))
        .collect()
}

/// Modes 3-6 in a truth run.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Spillover {
    /// RMS and peak of sum_{k>=3} phi_k(L2) q_k (m).
    pub rms_w_high: f64,
    /// Peak of the same (m).
    pub peak_w_high: f64,
    /// rms_w_high / RMS of the whole tip deflection.
    pub w_share: f64,
    /// int E_high dt / int E_modal dt, E_k = 1/2 m_k dq_k^2 + 1/2 K_kk q_k^2.
    pub energy_share: f64,
    /// Peak of E_high (J).
    pub peak_energy_high: f64,
}

/// The spillover of a recorded run: `q` and `dq` per sample (6 modes each), with the modal data
/// of `model` (6 active modes; Mqq and K are diagonal for the clamped-mass modes).
pub fn spillover(model: &ArmModel, q: &[[f64; MAX_MODES]], dq: &[[f64; MAX_MODES]]) -> Spillover {
    let ints = &model.ints;
    let energy = |k: usize, q: &[f64; MAX_MODES], dq: &[f64; MAX_MODES]| {
        0.5 * ints.mqq[(k, k)] * dq[k].powi(2) + 0.5 * ints.k[(k, k)] * q[k].powi(2)
    };
    let (mut sum_w2, mut sum_high2, mut peak_high, mut e_high, mut e_all, mut peak_e) =
        (0.0, 0.0, 0.0f64, 0.0, 0.0, 0.0f64);
    for (qi, dqi) in q.iter().zip(dq) {
        let w_high: f64 = (2..MAX_MODES).map(|k| ints.phi_tip[k] * qi[k]).sum();
        let w: f64 = (0..MAX_MODES).map(|k| ints.phi_tip[k] * qi[k]).sum();
        sum_w2 += w * w;
        sum_high2 += w_high * w_high;
        peak_high = peak_high.max(w_high.abs());
        let high: f64 = (2..MAX_MODES).map(|k| energy(k, qi, dqi)).sum();
        e_high += high;
        e_all += (0..MAX_MODES).map(|k| energy(k, qi, dqi)).sum::<f64>();
        peak_e = peak_e.max(high);
    }
    let n = q.len().max(1) as f64;
    let rms_w = (sum_w2 / n).sqrt();
    let rms_w_high = (sum_high2 / n).sqrt();
    Spillover {
        rms_w_high,
        peak_w_high: peak_high,
        w_share: if rms_w > 0.0 { rms_w_high / rms_w } else { 0.0 },
        energy_share: if e_all > 0.0 { e_high / e_all } else { 0.0 },
        peak_energy_high: peak_e,
    }
}

/// One recorded run: its series, figures and (for a plant with 6 modes) spillover.
pub struct TruthRun {
    /// Its time series.
    pub series: Series,
    /// Its figures.
    pub figures: Figures,
    /// Modes 3-6 (None for a plant with fewer modes).
    pub spillover: Option<Spillover>,
}

fn run_one(ssp_dir: &Path, name: &str, out_dir: &Path, duration: f64) -> Result<TruthRun> {
    let path = ssp_dir.join(format!("{name}.ssp"));
    let system = System::resolve(ssp::open(&path)?)?;
    let mut opts = recorded_run(&system, 0.0, duration);
    let modal = modal_variables();
    let mut variables: Vec<String> = RECORDED.iter().map(|s| s.to_string()).collect();
    variables.extend(modal.iter().cloned());
    variables.extend(SHAPE_PARAMETERS.iter().map(|s| s.to_string()));
    opts.variables = Some(variables);
    let csv = out_dir.join(format!("{name}.csv"));
    run(system, &opts, &csv).with_context(|| format!("system {name}"))?;
    let series = read_series(name, &csv)?;
    let figures = figures(&series);
    let cols = read_columns(&csv, &modal.iter().map(String::as_str).collect::<Vec<_>>())?;
    let n_samples = series.t.len();
    let q: Vec<[f64; MAX_MODES]> = (0..n_samples)
        .map(|i| std::array::from_fn(|k| cols[k][i]))
        .collect();
    let dq: Vec<[f64; MAX_MODES]> = (0..n_samples)
        .map(|i| std::array::from_fn(|k| cols[MAX_MODES + k][i]))
        .collect();
    let has_high_modes = q.iter().any(|r| r[2..].iter().any(|&x| x != 0.0));
    let spillover = if has_high_modes {
        let p = read_columns(&csv, &SHAPE_PARAMETERS)?;
        let mut params = ArmParams::set_a();
        params.l2 = series.l2;
        params.rho = p[0][0];
        params.ei = p[1][0];
        params.m_tip = p[2][0];
        params.j_tip = p[3][0];
        params.n_modes = MAX_MODES;
        let model = ArmModel::new(&params).map_err(|e| anyhow::anyhow!("{name}: {e}"))?;
        Some(spillover(&model, &q, &dq))
    } else {
        None
    };
    Ok(TruthRun {
        series,
        figures,
        spillover,
    })
}

fn rel(design: f64, truth: f64) -> f64 {
    (truth - design) / design
}

/// The relative changes design -> truth of the criterion's figures: joint-2 settling time,
/// RMS tip deflection, total torque variation.
pub fn criterion_changes(design: &Figures, truth: &Figures) -> [f64; 3] {
    [
        rel(design.settle[1], truth.settle[1]),
        rel(design.rms_w, truth.rms_w),
        rel(design.tv[0] + design.tv[1], truth.tv[0] + truth.tv[1]),
    ]
}

/// The largest |relative change| of the criterion's figures: the smallest tolerance at which
/// the nominal model would count as adequate (infinite when the truth run does not settle).
pub fn largest_change(design: &Figures, truth: &Figures) -> f64 {
    if !truth.settle[1].is_finite() {
        return f64::INFINITY;
    }
    criterion_changes(design, truth)
        .iter()
        .fold(0.0, |m: f64, c| m.max(c.abs()))
}

/// Adequate: the truth run settles and no criterion figure moves by more than the tolerance.
pub fn adequate(design: &Figures, truth: &Figures) -> bool {
    truth.settle[1].is_finite()
        && criterion_changes(design, truth)
            .iter()
            .all(|c| c.abs() <= ADEQUACY_TOLERANCE)
}

/// One controller on its design plant, on the middle rung and on the truth (the exact arm).
pub struct TruthPair {
    /// The method's label (`IFNTSMC-2`).
    pub label: &'static str,
    /// The run on the design plant.
    pub design: TruthRun,
    /// The run on the assumed-modes arm with 6 modes and geometric stiffening (the middle
    /// rung).
    pub stiffened: TruthRun,
    /// The run on the geometrically exact arm (the truth).
    pub truth: TruthRun,
}

impl TruthPair {
    /// The relative changes design -> middle rung: what the study said before the exact plant.
    pub fn stiffened_changes(&self) -> [f64; 3] {
        criterion_changes(&self.design.figures, &self.stiffened.figures)
    }

    /// The largest of them.
    pub fn stiffened_largest_change(&self) -> f64 {
        largest_change(&self.design.figures, &self.stiffened.figures)
    }

    /// Whether the nominal model counts as adequate against the middle rung.
    pub fn stiffened_adequate(&self) -> bool {
        adequate(&self.design.figures, &self.stiffened.figures)
    }

    /// How far the middle rung is from the truth: the largest relative change middle rung ->
    /// exact of the criterion's figures.
    pub fn stiffened_error(&self) -> f64 {
        largest_change(&self.stiffened.figures, &self.truth.figures)
    }

    /// The relative changes of the criterion's figures (`criterion_changes`).
    pub fn changes(&self) -> [f64; 3] {
        criterion_changes(&self.design.figures, &self.truth.figures)
    }

    /// The largest of them (`largest_change`).
    pub fn largest_change(&self) -> f64 {
        largest_change(&self.design.figures, &self.truth.figures)
    }

    /// Whether the nominal model is adequate for this controller (`adequate`).
    pub fn adequate(&self) -> bool {
        adequate(&self.design.figures, &self.truth.figures)
    }
}

/// The paper's claim, judged on the truth model (IFNTSMC-2 against IFNTSMC-1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Claim {
    /// "The 2-mode model is adequate": IFNTSMC-2's nominal model is.
    pub two_mode_adequate: bool,
    /// "The 1-mode model is not": IFNTSMC-1's is not.
    pub one_mode_inadequate: bool,
    /// Its evidence, on the truth plant: IFNTSMC-1 varies its torque more than IFNTSMC-2.
    pub more_jitter_with_one_mode: bool,
    /// And has the larger peak tip deflection.
    pub larger_amplitude_with_one_mode: bool,
}

/// What the study measured.
pub struct TruthReport {
    /// The simulated time per run (s).
    pub duration: f64,
    /// One row per controller, in the order of `PAIRS`.
    pub pairs: Vec<TruthPair>,
}

impl TruthReport {
    /// The pair labelled `label`.
    pub fn pair(&self, label: &str) -> Option<&TruthPair> {
        self.pairs.iter().find(|p| p.label == label)
    }

    /// The paper's claim judged on the truth (the exact arm), when both IFNTSMC pairs ran.
    pub fn claim(&self) -> Option<Claim> {
        let (two, one) = (self.pair("IFNTSMC-2")?, self.pair("IFNTSMC-1")?);
        Some(claim_between(two, one, |p| &p.truth))
    }

    /// The same claim judged on the middle rung (what the study said before the exact plant).
    pub fn claim_on_stiffened(&self) -> Option<Claim> {
        let (two, one) = (self.pair("IFNTSMC-2")?, self.pair("IFNTSMC-1")?);
        Some(claim_between(two, one, |p| &p.stiffened))
    }

    /// The report as markdown (the tables and the verdict).
    pub fn markdown(&self) -> String {
        report(&self.pairs, self.duration)
    }
}

fn claim_between(two: &TruthPair, one: &TruthPair, on: impl Fn(&TruthPair) -> &TruthRun) -> Claim {
    let (f2, f1) = (&on(two).figures, &on(one).figures);
    let adequate = |p: &TruthPair| adequate(&p.design.figures, &on(p).figures);
    Claim {
        two_mode_adequate: adequate(two),
        one_mode_inadequate: !adequate(one),
        more_jitter_with_one_mode: f2.tv[0] + f2.tv[1] < f1.tv[0] + f1.tv[1],
        larger_amplitude_with_one_mode: f2.peak_w < f1.peak_w,
    }
}

/// The study: every pair of `PAIRS` run for `cfg.duration` s, each run's CSV in `cfg.out_dir`.
pub fn study(cfg: &TruthConfig) -> Result<TruthReport> {
    if !cfg.ssp_dir.join("ifntsmc2-exact.ssp").exists() {
        bail!(
            "{} has no truth systems: run `cargo run --release -p fmu-pack` first",
            cfg.ssp_dir.display()
        );
    }
    std::fs::create_dir_all(&cfg.out_dir)
        .with_context(|| format!("cannot create {}", cfg.out_dir.display()))?;
    let mut pairs = Vec::new();
    for &(design, stiffened, truth, label) in PAIRS {
        pairs.push(TruthPair {
            label,
            design: run_one(&cfg.ssp_dir, design, &cfg.out_dir, cfg.duration)?,
            stiffened: run_one(&cfg.ssp_dir, stiffened, &cfg.out_dir, cfg.duration)?,
            truth: run_one(&cfg.ssp_dir, truth, &cfg.out_dir, cfg.duration)?,
        });
    }
    Ok(TruthReport {
        duration: cfg.duration,
        pairs,
    })
}

/// The series of the two IFNTSMC pairs, as the study's plot overlays them.
pub fn plotted(report: &TruthReport) -> Vec<&Series> {
    report
        .pairs
        .iter()
        .filter(|p| p.label.starts_with("IFNTSMC"))
        .flat_map(|p| [&p.design.series, &p.stiffened.series, &p.truth.series])
        .collect()
}

/// The three runs of a pair, named as the report's rows name them.
fn rungs(p: &TruthPair) -> [(&'static str, &TruthRun); 3] {
    [
        ("design", &p.design),
        ("6 modes stiffened", &p.stiffened),
        ("exact", &p.truth),
    ]
}

fn verdict_line(claim: &Claim, two: f64, one: f64) -> String {
    format!(
        "\"the 2-mode model is adequate\" (IFNTSMC-2): {} (largest change {:.1} %); \"the 1-mode model is not\" (IFNTSMC-1): {} (largest change {:.1} %)",
        if claim.two_mode_adequate {
            "holds"
        } else {
            "does NOT hold"
        },
        100.0 * two,
        if claim.one_mode_inadequate {
            "holds"
        } else {
            "does NOT hold: the 1-mode design is adequate by the same criterion"
        },
        100.0 * one,
    )
}

fn report(rows: &[TruthPair], duration: f64) -> String {
    let mut r = format!(
        "# Truth-model study (set A, the paper's 0.5 rad step, {duration} s)\n\n\
         Design plant: the controller's own nominal model (2 modes; 1 for IFNTSMC-1), no stiffening.\n\
         Middle rung: the assumed-modes arm with 6 modes and geometric stiffening (the study's truth before the exact plant).\n\
         Truth: the geometrically exact arm (ExactArm, link 2 an inextensible elastica). Changes are relative to the design run.\n\n\
         | method | plant | settle 2 (s) | RMS w (m) | peak w / L2 | TV u1 + u2 (N m/s) | peak u1 / u2 (N m) | validity |\n\
         |---|---|---|---|---|---|---|---|\n"
    );
    for p in rows {
        for (which, x) in rungs(p) {
            let f = &x.figures;
            writeln!(
                r,
                "| {} | {which} | {:.3} | {:.4e} | {:.3} | {:.1} | {:.2} / {:.2} | {} |",
                p.label,
                f.settle[1],
                f.rms_w,
                f.peak_w_rel,
                f.tv[0] + f.tv[1],
                f.peak_u[0],
                f.peak_u[1],
                if x.series.left_validity {
                    "left"
                } else {
                    "inside"
                }
            )
            .unwrap();
        }
    }
    r.push_str(
        "\n## Spillover beyond mode 2 (modes 3-6 of the middle rung; the exact arm's deflection projected on the clamped modes 3 to its n_modes)\n\n\
         | method | plant | RMS w beyond mode 2 (m) | its share of RMS w | peak (m) | share of the modal energy (time integral) | peak energy beyond mode 2 (J) |\n\
         |---|---|---|---|---|---|---|\n",
    );
    for p in rows {
        for (which, x) in &rungs(p)[1..] {
            if let Some(s) = &x.spillover {
                writeln!(
                    r,
                    "| {} | {which} | {:.3e} | {:.2} % | {:.3e} | {:.3e} | {:.3e} |",
                    p.label,
                    s.rms_w_high,
                    100.0 * s.w_share,
                    s.peak_w_high,
                    s.energy_share,
                    s.peak_energy_high
                )
                .unwrap();
            }
        }
    }
    writeln!(
        r,
        "\n## Is the nominal model adequate? (tolerance {:.0} % on joint-2 settling, RMS w and torque variation; judged on the exact arm)\n\n\
         | method | settle 2 change | RMS w change | TV change | largest (the tolerance it needs) | adequate | on the middle rung: largest, adequate | middle rung against the exact arm: largest change |\n|---|---|---|---|---|---|---|---|",
        100.0 * ADEQUACY_TOLERANCE
    )
    .unwrap();
    let yes = |b: bool| if b { "yes" } else { "no" };
    for p in rows {
        let c = p.changes();
        writeln!(
            r,
            "| {} | {:+.1} % | {:+.1} % | {:+.1} % | {:.1} % | {} | {:.1} %, {} | {:.1} % |",
            p.label,
            100.0 * c[0],
            100.0 * c[1],
            100.0 * c[2],
            100.0 * p.largest_change(),
            yes(p.adequate()),
            100.0 * p.stiffened_largest_change(),
            yes(p.stiffened_adequate()),
            100.0 * p.stiffened_error(),
        )
        .unwrap();
    }
    let find = |l: &str| rows.iter().find(|r| r.label == l);
    if let (Some(two), Some(one)) = (find("IFNTSMC-2"), find("IFNTSMC-1")) {
        let on_exact = claim_between(two, one, |p| &p.truth);
        let on_stiffened = claim_between(two, one, |p| &p.stiffened);
        let (f2, f1) = (&two.truth.figures, &one.truth.figures);
        writeln!(
            r,
            "\nThe paper's claim, against the truth (the exact arm):\n\n\
             - {}.\n\
             - its evidence (section 6: IFNTSMC-1 has more torque jitter and a larger end amplitude than IFNTSMC-2), on the exact arm: torque variation {:.1} vs {:.1} N m/s ({}), peak |w| {:.4} vs {:.4} m ({}).\n\
             - on the middle rung the study said: {}; {}.",
            verdict_line(&on_exact, two.largest_change(), one.largest_change()),
            f2.tv[0] + f2.tv[1],
            f1.tv[0] + f1.tv[1],
            if on_exact.more_jitter_with_one_mode { "holds" } else { "does not hold" },
            f2.peak_w,
            f1.peak_w,
            if on_exact.larger_amplitude_with_one_mode { "holds" } else { "does not hold" },
            verdict_line(
                &on_stiffened,
                two.stiffened_largest_change(),
                one.stiffened_largest_change()
            ),
            if on_stiffened == on_exact {
                "the exact arm changes no verdict"
            } else {
                "the exact arm changes the verdict"
            },
        )
        .unwrap();
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spillover_of_a_pure_mode_3_signal_is_all_of_it_and_of_modes_1_2_none() {
        let mut p = ArmParams::set_a();
        p.n_modes = MAX_MODES;
        let m = ArmModel::new(&p).unwrap();
        let wave = |k: usize| -> (Vec<[f64; MAX_MODES]>, Vec<[f64; MAX_MODES]>) {
            let w = m.modes.modes[k].omega;
            let t: Vec<f64> = (0..2000).map(|i| i as f64 * 1e-4).collect();
            let q = t
                .iter()
                .map(|&t| std::array::from_fn(|j| if j == k { 1e-4 * (w * t).sin() } else { 0.0 }))
                .collect();
            let dq = t
                .iter()
                .map(|&t| {
                    std::array::from_fn(|j| {
                        if j == k {
                            1e-4 * w * (w * t).cos()
                        } else {
                            0.0
                        }
                    })
                })
                .collect();
            (q, dq)
        };
        let (q, dq) = wave(2);
        let s = spillover(&m, &q, &dq);
        assert!((s.w_share - 1.0).abs() < 1e-12 && (s.energy_share - 1.0).abs() < 1e-12);
        // a free mode-3 oscillation: E = 1/2 K33 (1e-4)^2, constant
        let e = 0.5 * m.ints.k[(2, 2)] * 1e-8;
        assert!(
            (s.peak_energy_high - e).abs() < 1e-9 * e,
            "{} vs {e}",
            s.peak_energy_high
        );
        assert!((s.peak_w_high - 1e-4 * m.ints.phi_tip[2].abs()).abs() < 1e-6 * 1e-4);
        let (q, dq) = wave(1);
        let s = spillover(&m, &q, &dq);
        assert_eq!((s.w_share, s.energy_share, s.peak_w_high), (0.0, 0.0, 0.0));
    }

    #[test]
    fn modal_energies_add_kinetic_and_elastic_parts_and_a_still_arm_has_no_shares() {
        let mut p = ArmParams::set_a();
        p.n_modes = MAX_MODES;
        let m = ArmModel::new(&p).unwrap();
        // mode 1 bent and still (elastic only), mode 3 moving through rest (kinetic only)
        let mut q = [0.0; MAX_MODES];
        let mut dq = [0.0; MAX_MODES];
        q[0] = 2e-3;
        dq[2] = 0.05;
        let s = spillover(&m, &[q], &[dq]);
        let e1 = 0.5 * m.ints.k[(0, 0)] * 4e-6;
        let e3 = 0.5 * m.ints.mqq[(2, 2)] * 2.5e-3;
        assert!((s.energy_share - e3 / (e1 + e3)).abs() < 1e-15, "{s:?}");
        assert!((s.peak_energy_high - e3).abs() < 1e-18);
        assert_eq!(s.w_share, 0.0);
        // an arm at rest: every share 0, not 0 / 0
        let z = [0.0; MAX_MODES];
        let s = spillover(&m, &[z, z], &[z, z]);
        assert_eq!((s.w_share, s.energy_share, s.rms_w_high), (0.0, 0.0, 0.0));
    }

    #[test]
    fn the_adequacy_criterion_uses_the_tolerance_on_each_figure() {
        let base = Figures {
            settle: [1.0, 2.0],
            rms_w: 1e-2,
            tv: [10.0, 10.0],
            ..Default::default()
        };
        assert!(adequate(&base, &base));
        let mut slower = base;
        slower.settle[1] = 2.0 * (1.0 + ADEQUACY_TOLERANCE) + 1e-9;
        assert!(!adequate(&base, &slower));
        let mut shakier = base;
        shakier.rms_w = 1e-2 * (1.0 + 0.9 * ADEQUACY_TOLERANCE);
        assert!(adequate(&base, &shakier));
        shakier.tv[0] = 10.0 + 20.0 * 1.01 * ADEQUACY_TOLERANCE;
        assert!(!adequate(&base, &shakier));
        let mut unsettled = base;
        unsettled.settle[1] = f64::INFINITY;
        assert!(!adequate(&base, &unsettled));
        assert_eq!(criterion_changes(&base, &slower)[1], 0.0);
        assert!((largest_change(&base, &slower) - (ADEQUACY_TOLERANCE + 5e-10)).abs() < 1e-12);
        assert_eq!(largest_change(&base, &unsettled), f64::INFINITY);
    }
}
