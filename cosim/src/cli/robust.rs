//! `flexarm-cosim robust`: the robustness study's command line (the study is
//! `flexarm_cosim::robust::study`): the arguments, the box plots, the report and the table.

use anyhow::{Context, Result};
use flexarm_cosim::robust;
use std::path::PathBuf;

/// `robust`: the robustness study.
#[derive(clap::Args, Clone)]
pub struct RobustArgs {
    /// Training scenarios per regime (the tuning's cost is their mean J).
    #[arg(long, default_value_t = 12)]
    pub train: usize,
    /// Held-out scenarios per regime, run on the truth model.
    #[arg(long, default_value_t = 200)]
    pub test: usize,
    /// Seed of the training set (the held-out set uses seed + 1000003).
    #[arg(long, default_value_t = 2022)]
    pub seed: u64,
    /// Threads (default: all cores).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Output directory for the report, the per-scenario table and the box plots.
    #[arg(long, default_value = "out/robust")]
    pub out_dir: PathBuf,
}

/// Runs the study, draws one box plot per regime, writes `robust.md` and `robust.csv`.
pub fn run(a: &RobustArgs) -> Result<()> {
    let jobs = a
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let report = robust::study(&robust::RobustConfig {
        train: a.train,
        test: a.test,
        seed: a.seed,
        jobs,
    })?;
    std::fs::create_dir_all(&a.out_dir)
        .with_context(|| format!("cannot create {}", a.out_dir.display()))?;
    let mut plots = Vec::new();
    for (ri, r) in report.regimes.iter().enumerate() {
        let plot = a.out_dir.join(format!("robust-{}.svg", ri + 1));
        robust::box_plot(&plot, r)?;
        plots.push(plot);
    }
    let markdown = report.markdown(&plots);
    let path = a.out_dir.join("robust.md");
    std::fs::write(&path, &markdown).with_context(|| format!("cannot write {}", path.display()))?;
    let table = a.out_dir.join("robust.csv");
    std::fs::write(&table, report.per_scenario_csv())
        .with_context(|| format!("cannot write {}", table.display()))?;
    println!(
        "{markdown}\nReport: {}\nPer-scenario table: {}",
        path.display(),
        table.display()
    );
    Ok(())
}
