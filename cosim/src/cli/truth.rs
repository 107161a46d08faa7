//! `flexarm-cosim truth`: the truth-model study's command line (the study is
//! `flexarm_cosim::truth::study`): the arguments, the report file and the plot.

use anyhow::{Context, Result};
use flexarm_cosim::{plots, truth};
use std::path::PathBuf;

/// `truth`: the truth-model study.
#[derive(clap::Args)]
pub struct TruthArgs {
    /// Where the assembled systems are (fmu-pack writes target/ssp).
    #[arg(long, default_value = "target/ssp")]
    pub ssp_dir: PathBuf,
    /// Output directory for CSVs, the report and the plot.
    #[arg(long, default_value = "out/truth")]
    pub out_dir: PathBuf,
    /// Simulated time per run (s); the paper's case is 5 s.
    #[arg(long, default_value_t = 5.0)]
    pub duration: f64,
}

/// Runs the study, writes `truth.md` and `truth.svg` into the output folder, prints the report.
pub fn run(a: &TruthArgs) -> Result<()> {
    let report = truth::study(&truth::TruthConfig {
        ssp_dir: a.ssp_dir.clone(),
        out_dir: a.out_dir.clone(),
        duration: a.duration,
    })?;
    let markdown = report.markdown();
    let plot = a.out_dir.join("truth.svg");
    plots::overlay(
        &plot,
        "IFNTSMC-2 and IFNTSMC-1 on their design plants, the 6-mode stiffened plant and the exact arm",
        &truth::plotted(&report),
    )?;
    let path = a.out_dir.join("truth.md");
    std::fs::write(&path, format!("{markdown}\nPlot: {}\n", plot.display()))
        .with_context(|| format!("cannot write {}", path.display()))?;
    println!(
        "{markdown}\nReport: {}\nPlot: {}",
        path.display(),
        plot.display()
    );
    Ok(())
}
