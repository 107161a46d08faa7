//! The torque-pulse run of the arm FMU: a system of that one FMU, stepped by hand with its
//! torque inputs set before each step.

use anyhow::{Context, Result, bail};
use cosim_engine::{Execution, System, Value, VarType};
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

/// `pulse`: the plant under a torque pulse.
#[derive(clap::Args)]
pub struct PulseArgs {
    /// The arm FMU.
    #[arg(long, default_value = "target/fmu/RigidFlexibleArm.fmu")]
    pub fmu: PathBuf,
    /// Output CSV (time column plus every Real output).
    #[arg(long, default_value = "out/pulse.csv")]
    pub out: PathBuf,
    /// Simulated time (s).
    #[arg(long, default_value_t = 5.0)]
    pub duration: f64,
    /// Communication step (s).
    #[arg(long, default_value_t = 0.002)]
    pub step: f64,
    /// Pulse torque on joint 1 (N m).
    #[arg(long, default_value_t = 0.1)]
    pub torque1: f64,
    /// Pulse torque on joint 2 (N m).
    #[arg(long, default_value_t = 0.05)]
    pub torque2: f64,
    /// Pulse length (s), starting at t = 0.
    #[arg(long, default_value_t = 0.2)]
    pub width: f64,
}

/// Runs `pulse`.
pub fn run(a: &PulseArgs) -> Result<()> {
    if !(a.step > 0.0 && a.duration > 0.0 && a.width >= 0.0) {
        bail!("--step and --duration must be > 0 and --width >= 0");
    }
    // The same loading path and checks as the master's components.
    let system = Arc::new(System::from_fmu(&a.fmu, "pulse")?);
    let description = &system.components[0].description();
    for name in ["u1", "u2"] {
        description
            .variable(name)
            .with_context(|| format!("{}: the FMU has no variable {name}", a.fmu.display()))?;
    }
    let outputs: Vec<(String, u32)> = description
        .outputs()
        .filter(|v| v.ty == VarType::Real)
        .map(|v| (v.name.clone(), v.vr))
        .collect();
    let vrs: Vec<u32> = outputs.iter().map(|o| o.1).collect();
    let steps = cosim_engine::limits::step_count(
        0.0,
        a.duration,
        a.step,
        cosim_engine::limits::DEFAULT_MAX_STEPS,
    )?;
    let mut exec = Execution::new(Arc::clone(&system), a.step)?;
    exec.initialize()?;

    if let Some(dir) = a.out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    }
    let mut csv = csv::Writer::from_path(&a.out)
        .with_context(|| format!("cannot write {}", a.out.display()))?;
    let mut header = vec!["time".to_string()];
    header.extend(outputs.iter().map(|o| o.0.clone()));
    csv.write_record(&header)?;
    let mut values = vec![0.0; vrs.len()];
    let w_tip = outputs.iter().position(|o| o.0 == "w_tip");
    let mut peak_w: f64 = 0.0;
    let started = Instant::now();
    let mut record = |exec: &mut Execution, t: f64, peak: &mut f64| -> Result<()> {
        exec.read(|f| f.get_real(0, &vrs, &mut values))?;
        if let Some(i) = w_tip {
            *peak = peak.max(values[i].abs());
        }
        let mut row = vec![format!("{t:.6}")];
        row.extend(values.iter().map(|v| format!("{v:.12e}")));
        csv.write_record(&row)?;
        Ok(())
    };
    record(&mut exec, 0.0, &mut peak_w)?;
    for k in 0..steps {
        let t = k as f64 * a.step;
        let on = t < a.width - 1e-12;
        let tau = if on {
            [a.torque1, a.torque2]
        } else {
            [0.0, 0.0]
        };
        exec.set_value("pulse.u1", Value::Real(tau[0]))?;
        exec.set_value("pulse.u2", Value::Real(tau[1]))?;
        exec.step()?;
        record(&mut exec, t + a.step, &mut peak_w)?;
    }
    let elapsed = started.elapsed();
    exec.terminate()?;
    drop(csv);
    println!(
        "{}: {steps} steps of {} s ({} s simulated) in {:.3} s wall; peak |w_tip| = {:.4e} m",
        a.out.display(),
        a.step,
        a.duration,
        elapsed.as_secs_f64(),
        peak_w
    );
    Ok(())
}
