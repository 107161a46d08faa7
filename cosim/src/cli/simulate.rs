//! `flexarm-cosim simulate SYSTEM`: runs an SSP system (directory, .ssd or .ssp) or a bare .fmu
//! (a system of that one component) and writes the results as CSV.

use anyhow::{Context, Result, bail};
use cosim_engine::{AlgorithmKind, Forward, RunOptions, System, run, ssp};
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

/// fmpy's communication step for a lone FMU over a run of `span` seconds (fmpy 0.3
/// `simulate_fmu`): the declared step doubled while it gives more than 1000 steps, else
/// `auto_interval`, a power of ten near span / 1000 scaled into 500 to 1000 steps. None for a
/// span that is not finite and > 0.
fn fmpy_step(span: f64, declared: Option<f64>) -> Option<f64> {
    if !(span > 0.0 && span.is_finite()) {
        return None;
    }
    if let Some(mut h) = declared.filter(|h| *h > 0.0 && h.is_finite()) {
        while span / h > 1000.0 {
            h *= 2.0;
        }
        return Some(h);
    }
    let mut h = 10f64.powf(span.log10().round() - 3.0);
    let n = span / h;
    if n >= 2500.0 {
        h *= 5.0;
    } else if n >= 2000.0 {
        h *= 4.0;
    } else if n >= 1000.0 {
        h *= 2.0;
    } else if n <= 200.0 {
        h /= 5.0;
    } else if n <= 250.0 {
        h /= 4.0;
    } else if n <= 500.0 {
        h /= 2.0;
    }
    Some(h)
}

/// Runs `simulate`.
pub fn run_cli(a: &SimulateArgs) -> Result<()> {
    let is_fmu = a
        .system
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("fmu"));
    let (name, mut system) = if is_fmu {
        // the component is named after the file, without the dots a component name may not have
        let name = a
            .system
            .file_stem()
            .map(|s| s.to_string_lossy().replace('.', "_"))
            .filter(|s| !s.is_empty())
            .unwrap_or_else(|| "fmu".to_string());
        let system = System::from_fmu(&a.system, &name)?;
        (name, system)
    } else {
        let spec = ssp::open_with(&a.system, a.allow_outside_references)?;
        let name = spec.name.clone();
        (name, System::resolve(spec)?)
    };
    for item in &a.set {
        system.set_parameter_text(item, "--set")?;
    }
    let span = a
        .stop
        .or(system.experiment.stop_time)
        .map(|t| t - system.experiment.start_time);
    let step = a
        .step
        .or(if is_fmu {
            span.and_then(|span| fmpy_step(span, system.experiment.step_size))
        } else {
            None
        })
        .or(system.experiment.step_size)
        .or_else(|| {
            system
                .components
                .iter()
                .filter_map(|c| c.description().default_step)
                .reduce(f64::min)
        })
        .unwrap_or(0.002);
    let stop = a.stop.or(system.experiment.stop_time).with_context(|| {
        format!(
            "{}: no stop time (DefaultExperiment stopTime or --stop)",
            system.origin()
        )
    })?;
    let algorithm = algorithm(a, &system)?;
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("out/{name}.csv")));
    let opts = RunOptions {
        start: system.experiment.start_time,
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

#[cfg(test)]
mod tests {
    use super::fmpy_step;

    /// The values fmpy 0.3.32 computes (`fmpy.simulation.auto_interval`, and `simulate_fmu`'s
    /// doubling of a declared step) for the Reference-FMUs' experiments.
    #[test]
    fn the_default_step_of_a_lone_fmu_is_fmpys() {
        let near = |got: Option<f64>, want: f64| {
            let got = got.unwrap();
            assert!((got - want).abs() <= 1e-12 * want, "{got} against {want}");
        };
        near(fmpy_step(20.0, Some(0.01)), 0.02); // VanDerPol: 2000 steps, doubled
        near(fmpy_step(10.0, Some(0.2)), 0.2); // Stair
        near(fmpy_step(3.0, Some(0.01)), 0.01); // BouncingBall
        // no stepSize: fmpy.simulation.auto_interval
        near(fmpy_step(2.0, None), 0.004);
        near(fmpy_step(1.0, None), 0.002);
        near(fmpy_step(10.0, None), 0.02);
        near(fmpy_step(3.0, None), 0.005);
        near(fmpy_step(1e8 - 1e-5, None), 1e5); // Roberts
        assert_eq!(fmpy_step(0.0, None), None);
        assert_eq!(fmpy_step(f64::NAN, Some(0.1)), None);
    }
}
