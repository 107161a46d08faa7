//! `flexarm-cosim compare` and `table`: the comparison's command line (the study is
//! `flexarm_cosim::compare::study`): the arguments, the plots, the report file.

use anyhow::{Context, Result};
use flexarm_cosim::compare::{self, CompareRun};
use flexarm_cosim::{metrics, plots};
use std::path::PathBuf;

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

/// Runs the comparison, draws one plot per group, writes `comparison.md`, prints the report.
pub fn run(a: &CompareArgs) -> Result<()> {
    let report = compare::study(&compare::CompareConfig {
        ssp_dir: a.ssp_dir.clone(),
        out_dir: a.out_dir.clone(),
        duration: a.duration,
        echo_messages: a.verbose,
    })?;
    let mut plot_files = Vec::new();
    for g in &report.groups {
        let plot = a.out_dir.join(format!("{}.svg", g.stem));
        let series: Vec<&metrics::Series> = g.runs.iter().map(|r| &r.series).collect();
        plots::overlay(&plot, g.title, &series)?;
        plot_files.push(plot);
    }
    let markdown = report.markdown(&plot_files);
    let table = a.out_dir.join("comparison.md");
    std::fs::write(&table, &markdown)
        .with_context(|| format!("cannot write {}", table.display()))?;
    println!(
        "{markdown}\nTables: {}\nPlots and CSVs: {}",
        table.display(),
        a.out_dir.display()
    );
    Ok(())
}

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
pub fn table(a: &TableArgs) -> Result<()> {
    let mut rows = Vec::new();
    for path in &a.csv {
        let name = path
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or("?")
            .to_string();
        let series = compare::read_series(&name, path)?;
        rows.push(CompareRun {
            figures: metrics::figures(&series),
            series,
            wall: f64::NAN,
            messages: String::new(),
            model_error: None,
        });
    }
    print!("{}", compare::figures_table(&rows));
    Ok(())
}
