//! `flexarm-cosim loop`: the closed loop in-process (plant and controller code, no FMI), the
//! reference the FMU co-simulations are compared with (tests/fmpy/test_closed_loop.py).

use anyhow::{Context, Result, bail};
use flexarm::arm::exact::{ExactModel, StructuralDamping};
use flexarm::arm::{ArmModel, ArmParams, ArmState, StepLimits};
use flexarm::closed_loop::{
    ExactPlant, LoopConfig, Timing, simulate, simulate_plant, step_metrics,
};
use flexarm::control::{Controller, ControllerParams, Method};
use std::path::PathBuf;

/// `loop`: the closed loop in-process.
#[derive(clap::Args)]
pub struct LoopArgs {
    /// Control law: SMC, NTSMC, FNTSMC or IFNTSMC.
    #[arg(long, default_value = "IFNTSMC")]
    pub method: String,
    /// Number of modes of plant and controller model (1 uses the paper's 1-mode gains).
    #[arg(long, default_value_t = 2)]
    pub modes: usize,
    /// Simulated time (s).
    #[arg(long, default_value_t = 5.0)]
    pub duration: f64,
    /// Communication step (s).
    #[arg(long, default_value_t = 0.002)]
    pub step: f64,
    /// Output CSV.
    #[arg(long, default_value = "out/loop.csv")]
    pub out: PathBuf,
    /// Override the SMC slope c of both joints (the FMU parameters c1, c2).
    #[arg(long)]
    pub c: Option<f64>,
    /// Override the joint-2 torque gain on the mode-1 rate (the FMU parameter kqd21).
    #[arg(long)]
    pub kqd21: Option<f64>,
    /// Override the fuzzy output universe Y (the FMU parameter fz_Y).
    #[arg(long)]
    pub fuzzy_y: Option<f64>,
    /// The plant: `assumed-modes` (RigidFlexibleArm.fmu's model, with `--modes` modes) or
    /// `exact` (ExactArm.fmu's, at its default resolution: 3 shape functions on 8 nodes, modal
    /// damping).
    #[arg(long, default_value = "assumed-modes")]
    pub plant: String,
}

/// The method named `name` (SMC, NTSMC, FNTSMC, IFNTSMC; any case).
pub fn method_by_name(name: &str) -> Result<Method> {
    (1..=4)
        .filter_map(Method::from_index)
        .find(|m| m.name().eq_ignore_ascii_case(name))
        .with_context(|| format!("unknown method {name:?} (SMC, NTSMC, FNTSMC, IFNTSMC)"))
}

/// Runs `loop`.
pub fn run(a: &LoopArgs) -> Result<()> {
    if !(a.step > 0.0 && a.duration > 0.0) {
        bail!("--step and --duration must be > 0");
    }
    let mut params = match a.modes {
        1 => ControllerParams::paper_one_mode(),
        2 => ControllerParams::paper_two_mode(),
        n => bail!("--modes must be 1 or 2, got {n}"),
    };
    params.method = method_by_name(&a.method)?;
    if let Some(c) = a.c {
        params.c = [c; 2];
    }
    if let Some(k) = a.kqd21 {
        params.kqd[(1, 0)] = k;
    }
    if let Some(y) = a.fuzzy_y {
        params.fuzzy.y = y;
    }
    let mut plant_params = ArmParams::set_a();
    plant_params.n_modes = a.modes;
    let plant = ArmModel::new(&plant_params).map_err(|e| anyhow::anyhow!("{e}"))?;
    let nominal = ArmModel::new(&params.nominal).map_err(|e| anyhow::anyhow!("{e}"))?;
    let yd = [0.5, 0.5];
    let c = Controller::new(params, nominal);
    let trace = match a.plant.as_str() {
        "assumed-modes" => {
            let cfg = LoopConfig {
                h: a.step,
                duration: a.duration,
                plant: &plant,
                initial: ArmState::at_rest(),
                max_internal_step: flexarm::arm::simulator::DEFAULT_MAX_INTERNAL_STEP,
                yd,
                disturbance: &|_| [0.0, 0.0],
            };
            simulate(&c, &cfg)
        }
        "exact" => {
            let mut p = ArmParams::set_a();
            p.n_modes = flexarm_cosim::model_error::EXACT_MODES;
            let exact = ExactModel::new(
                &p,
                StructuralDamping::Modal,
                flexarm_cosim::model_error::EXACT_NODES,
            )
            .map_err(|e| anyhow::anyhow!("{e}"))?;
            let mut plant = ExactPlant::new(&exact, ArmState::at_rest(), StepLimits::DEFAULT);
            let timing = Timing {
                h: a.step,
                duration: a.duration,
                yd,
                disturbance: &|_| [0.0, 0.0],
            };
            simulate_plant(&c, &mut plant, &timing, None)
        }
        other => bail!("--plant {other:?}: assumed-modes or exact"),
    }
    .map_err(|e| anyhow::anyhow!("{e}"))?;
    if let Some(dir) = a.out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    }
    let mut w = csv::Writer::from_path(&a.out)
        .with_context(|| format!("cannot write {}", a.out.display()))?;
    w.write_record([
        "time", "theta1", "theta2", "u1", "u2", "w_tip", "s1", "s2", "um1", "um2",
    ])?;
    for s in &trace {
        let row = [
            s.t, s.theta[0], s.theta[1], s.u[0], s.u[1], s.w_tip, s.s[0], s.s[1], s.u_m[0],
            s.u_m[1],
        ];
        w.write_record(row.iter().map(|v| format!("{v:e}")))?;
    }
    w.flush()?;
    let m = step_metrics(&trace, yd);
    println!(
        "{}: {} {}-mode, settling {:.3} / {:.3} s, overshoot {:.2} / {:.2} %, peak |w_tip| {:.4} m ({:.1} % of L2)",
        a.out.display(),
        c.params.method.name(),
        a.modes,
        m.settling_time[0],
        m.settling_time[1],
        m.overshoot_pct[0],
        m.overshoot_pct[1],
        m.peak_tip,
        100.0 * m.peak_tip / plant.params.l2
    );
    Ok(())
}
