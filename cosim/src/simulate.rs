//! `flexarm-cosim simulate SYSTEM`: runs an SSP system (directory, .ssd or .ssp) and writes the
//! results as CSV.

use crate::master::{Ordering, RunOptions, run};
use crate::ssp;
use crate::system::System;
use anyhow::{Context, Result};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct SimulateArgs {
    /// The system: an .ssp archive, a SystemStructure.ssd, or a directory holding one.
    pub system: PathBuf,
    /// Communication step (s); default: the SSD's stepping annotation, else the FMUs'
    /// DefaultExperiment stepSize, else 0.002.
    #[arg(long)]
    pub step: Option<f64>,
    /// Stop time (s); default: the SSD's DefaultExperiment stopTime.
    #[arg(long)]
    pub stop: Option<f64>,
    /// gauss-seidel (default: along the feedthrough order) or jacobi.
    #[arg(long)]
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
    #[arg(long, default_value_t = crate::limits::DEFAULT_MAX_STEPS)]
    pub max_steps: u64,
    /// Accept component sources and parameter files outside the system's folder or archive
    /// (absolute paths, ..). Without it they are an error: a system file cannot make the master
    /// load code you did not hand it.
    #[arg(long)]
    pub allow_outside_references: bool,
    /// Set a parameter after the system's parameter files: component.variable=value (Real,
    /// Integer, Boolean or String; repeatable), e.g. --set plant.rig_port=8401.
    #[arg(long = "set", value_name = "COMPONENT.VARIABLE=VALUE")]
    pub set: Vec<String>,
}

/// Applies one --set: the component and variable must exist, the variable must be a
/// parameter, the value must parse as its type.
pub fn apply_set(system: &mut System, item: &str) -> Result<()> {
    use crate::model_info::VarType;
    use crate::ssp::Value;
    let (lhs, value) = item
        .split_once('=')
        .with_context(|| format!("--set {item}: expected component.variable=value"))?;
    let (comp, var) = lhs
        .split_once('.')
        .with_context(|| format!("--set {item}: expected component.variable=value"))?;
    let c = system
        .components
        .iter_mut()
        .find(|c| c.name == comp)
        .with_context(|| format!("--set {item}: no component {comp}"))?;
    let v = c
        .fmu
        .info
        .variable(var)
        .with_context(|| format!("--set {item}: {comp} has no variable {var}"))?
        .clone();
    anyhow::ensure!(
        v.causality == "parameter",
        "--set {item}: {comp}.{var} is a {}, not a parameter",
        v.causality
    );
    let bad = || anyhow::anyhow!("--set {item}: {value:?} is not a {:?} value", v.ty);
    let value = match v.ty {
        VarType::Real => Value::Real(value.trim().parse().map_err(|_| bad())?),
        VarType::Integer => Value::Integer(value.trim().parse().map_err(|_| bad())?),
        VarType::Boolean => Value::Boolean(match value.trim() {
            "true" | "1" => true,
            "false" | "0" => false,
            _ => return Err(bad()),
        }),
        VarType::String => Value::String(value.to_string()),
    };
    c.parameters.push((v, value, "--set".into()));
    Ok(())
}

pub fn run_cli(a: &SimulateArgs) -> Result<()> {
    let spec = ssp::open_with(&a.system, a.allow_outside_references)?;
    let name = spec.name.clone();
    let mut system = System::resolve(spec)?;
    for item in &a.set {
        apply_set(&mut system, item)?;
    }
    let step = a
        .step
        .or(system.spec.step_size)
        .or_else(|| {
            system
                .components
                .iter()
                .filter_map(|c| c.fmu.info.default_step)
                .reduce(f64::min)
        })
        .unwrap_or(0.002);
    let stop = a.stop.or(system.spec.stop_time).with_context(|| {
        format!(
            "{}: no stop time (DefaultExperiment stopTime or --stop)",
            system.spec.ssd_path.display()
        )
    })?;
    let ordering = Ordering::parse(
        a.ordering
            .as_deref()
            .or(system.spec.ordering.as_deref())
            .unwrap_or("gauss-seidel"),
    )?;
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("out/{name}.csv")));
    let opts = RunOptions {
        start: system.spec.start_time,
        stop,
        step,
        ordering,
        realtime: a.realtime,
        progress: a.progress,
        variables: a.variables.clone(),
        max_steps: a.max_steps,
    };
    crate::fmu_log::install(a.verbose);
    let report = run(&system, &opts, &out)?;
    let summary = report.messages.summary();
    if !summary.is_empty() && !a.verbose {
        eprintln!("{summary}");
    }
    println!(
        "{}: {} steps of {step} s ({:?}), {} rows, {:.3} s wall; step time mean {:.1} us, p99 {:.1} us, max {:.1} us{}",
        out.display(),
        report.steps,
        ordering,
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
