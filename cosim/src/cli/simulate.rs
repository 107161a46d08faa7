//! `flexarm-cosim simulate SYSTEM`: runs an SSP system (directory, .ssd or .ssp) or a bare .fmu
//! (a system of that one component) and writes the results as CSV.

use anyhow::{Context, Result, bail};
use cosim_engine::{AlgorithmKind, Forward, RunOptions, System, plan, run};
use std::path::PathBuf;

/// `simulate`: one system run.
#[derive(clap::Args)]
pub struct SimulateArgs {
    /// The system: an .ssp archive, a SystemStructure.ssd, a directory holding one, or a bare
    /// .fmu (FMI 2.0 or 3.0 Co-Simulation): one component named after the file, its
    /// DefaultExperiment the run's defaults.
    pub system: PathBuf,
    /// Communication step (s); default: the SSD's stepping annotation, else the FMUs'
    /// DefaultExperiment stepSize, else 0.002. A bare .fmu takes fmpy's default: its stepSize,
    /// doubled while the run would take more than 1000 steps, else a round step that divides
    /// the run into 500 to 1000 steps.
    #[arg(long)]
    pub step: Option<f64>,
    /// Stop time (s); default: the SSD's DefaultExperiment stopTime (a bare FMU's).
    #[arg(long)]
    pub stop: Option<f64>,
    /// propagating (default: every FMU steps from the same point, the links taken along the
    /// feedthrough order before), jacobi (all outputs read, then all inputs set) or
    /// gauss-seidel (sequential: the FMUs step one after the other, in the SSD's order, each
    /// on the freshest outputs); default: the SSD's stepping annotation, else propagating.
    #[arg(long)]
    pub algorithm: Option<String>,
    /// The older name of --algorithm, by its old meaning: gauss-seidel (or gs) is what is now
    /// called propagating, jacobi is jacobi.
    #[arg(long, hide = true)]
    pub ordering: Option<String>,
    /// Pace the run: simulated seconds per wall second (1 = real time, within [1e-6, 1e9]);
    /// reports overruns.
    #[arg(long)]
    pub realtime: Option<f64>,
    /// Output CSV; default out/<system name>.csv.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Draw a progress bar on stderr.
    #[arg(long)]
    pub progress: bool,
    /// Recorded variables, comma-separated component.variable (default: every output).
    #[arg(long, value_delimiter = ',')]
    pub variables: Option<Vec<String>>,
    /// Print every FMU message as it arrives (they always go to <out>.log beside the CSV).
    #[arg(long)]
    pub verbose: bool,
    /// Most communication steps the run may take; a longer run is refused before it starts.
    #[arg(long, default_value_t = cosim_engine::limits::DEFAULT_MAX_STEPS)]
    pub max_steps: u64,
    /// Accept component sources and parameter files outside the system's folder or archive
    /// (absolute paths, ..). Without it they are an error: a system file cannot make the master
    /// load code you did not hand it.
    #[arg(long)]
    pub allow_outside_references: bool,
    /// Set a parameter, or the start value of an input no connection feeds, after the system's
    /// parameter files: component.variable=value, read as the variable's type (a number, a
    /// Boolean as true/false/1/0, a String as is, a Binary in hexadecimal; an array element
    /// as c.y[2]; repeatable), e.g. --set plant.rig_port=8401.
    #[arg(long = "set", value_name = "COMPONENT.VARIABLE=VALUE")]
    pub set: Vec<String>,
}

/// The algorithm a run uses: --algorithm, else the older --ordering by its old meaning, else
/// the SSD's stepping annotation, else propagating.
pub fn algorithm(a: &SimulateArgs, system: &System) -> Result<AlgorithmKind> {
    if let Some(name) = &a.algorithm {
        return Ok(AlgorithmKind::parse(name)?);
    }
    if let Some(old) = &a.ordering {
        return Ok(match old.as_str() {
            "gauss-seidel" | "gs" => AlgorithmKind::Propagating,
            "jacobi" => AlgorithmKind::Jacobi,
            other => bail!("unknown ordering {other:?} (gauss-seidel or jacobi; see --algorithm)"),
        });
    }
    match &system.experiment.algorithm {
        Some(name) => AlgorithmKind::parse(name)
            .with_context(|| format!("{}: the stepping annotation's algorithm", system.origin())),
        None => Ok(AlgorithmKind::default()),
    }
}

/// Runs `simulate`.
pub fn run_cli(a: &SimulateArgs) -> Result<()> {
    let (mut system, is_fmu) = plan::open_any(&a.system, a.allow_outside_references)?;
    let name = system.name.clone();
    for item in &a.set {
        system.set_parameter_text(item, "--set")?;
    }
    let plan::Plan { start, stop, step } = plan::plan(&system, is_fmu, a.stop, a.step)?;
    let algorithm = algorithm(a, &system)?;
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("out/{name}.csv")));
    let opts = RunOptions {
        start,
        stop,
        step,
        algorithm,
        realtime: a.realtime,
        progress: a.progress,
        variables: a.variables.clone(),
        max_steps: a.max_steps,
        forward: if a.verbose {
            Forward::Stderr
        } else {
            Forward::Nowhere
        },
    };
    let report = run(system, &opts, &out)?;
    if let Some(e) = &report.ended {
        println!(
            "{}: {e}, before the stop time {stop}: the run is complete to that point",
            out.display()
        );
    }
    let summary = report.messages.summary();
    if !summary.is_empty() && !a.verbose {
        eprintln!("{summary}");
    }
    println!(
        "{}: {} steps of {step} s ({}), {} rows, {:.3} s wall; step time mean {:.1} us, p99 {:.1} us, max {:.1} us{}",
        out.display(),
        report.steps,
        report.algorithm,
        report.rows,
        report.wall.as_secs_f64(),
        report.step_time_mean.as_secs_f64() * 1e6,
        report.step_time_p99.as_secs_f64() * 1e6,
        report.step_time_max.as_secs_f64() * 1e6,
        match a.realtime {
            Some(f) => format!("; real-time factor {f}: {} overruns", report.overruns),
            None => String::new(),
        }
    );
    Ok(())
}
