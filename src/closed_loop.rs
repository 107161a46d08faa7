//! The closed loop in-process: plant and controller (`Controller`) code coupled with a
//! zero-order hold at the communication step, in the order a Gauss-Seidel master uses:
//! at each t_k the controller reads the plant outputs, its torque is applied, the plant steps
//! to t_k+1 and the controller commits its memory. The FMU pair coupled by a master must give
//! the same numbers (tests/fmpy/test_closed_loop.py). The plant is anything behind
//! [`LoopPlant`]: the assumed-modes arm ([`AssumedModesPlant`], what [`simulate`] runs) or the
//! geometrically exact one ([`ExactPlant`]). Also the metrics of a step response.

use crate::arm::exact::{ExactModel, ExactRun};
use crate::arm::{ArmModel, ArmRun, ArmState, GVec, StepLimits};
use crate::control::{ControlInputs, Controller, Memory};
use crate::estimator::{EstimatorMemory, StateEstimator};
use crate::sensors::{SensorModel, Sensors};

/// One in-process closed-loop run: plant, controller sample time, reference and disturbance.
pub struct LoopConfig<'a> {
    /// Communication step (s).
    pub h: f64,
    /// Length of the run (s).
    pub duration: f64,
    /// The plant.
    pub plant: &'a ArmModel,
    /// Its state at t = 0.
    pub initial: ArmState,
    /// The plant's largest internal sub-step (s).
    pub max_internal_step: f64,
    /// The step reference of y (rad).
    pub yd: [f64; 2],
    /// Disturbance torque d(t) on the joints.
    pub disturbance: &'a dyn Fn(f64) -> [f64; 2],
}

/// The loop at one sample.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Sample {
    /// Time (s).
    pub t: f64,
    /// Joint angles (rad).
    pub theta: [f64; 2],
    /// Redefined outputs (rad).
    pub y: [f64; 2],
    /// Torques applied from this sample on (N m).
    pub u: [f64; 2],
    /// The fuzzy compensation part of the torques (N m).
    pub u_m: [f64; 2],
    /// Sliding variables.
    pub s: [f64; 2],
    /// Tip deflection w(L2) (m).
    pub w_tip: f64,
}

/// Most samples one in-process run keeps (about 180 MB of trace): a longer run is an error
/// before anything is allocated.
pub const MAX_SAMPLES: usize = 2_000_000;

/// The sensor path: the controller sees the state the estimator rebuilds from the encoder
/// angles and the strains at the gauges (computed from the plant's state as its strain
/// outputs are), instead of the plant's state; `sensors` quantises the angles and adds strain
/// noise (`SensorModel::default()`: exact measurements).
pub struct Measured<'a> {
    /// The estimator that rebuilds the state.
    pub estimator: &'a StateEstimator,
    /// Thickness of link 2 (m), for the strains.
    pub thickness: f64,
    /// Gauge positions along link 2 (m).
    pub gauge_x: [f64; 2],
    /// The measurement errors.
    pub sensors: SensorModel,
}

/// What the loop needs of a plant, in the terms of the plant FMUs' outputs.
pub trait LoopPlant {
    /// The state as the controller reads it: the joint angles and rates, the modal coordinates
    /// and their rates (`q_i`, `dq_i`; on the exact arm the projections of its deflection on
    /// the clamped modes).
    fn observed(&self) -> ArmState;
    /// The curvature of link 2 at `x` (1/m), for the strain gauges.
    fn curvature(&self, x: f64) -> f64;
    /// The tip deflection w(L2) (m).
    fn tip_deflection(&self) -> f64;
    /// Advances by `h` from `t` with the joint torques `tau` held.
    fn step(&mut self, tau: [f64; 2], h: f64, t: f64) -> Result<(), String>;
}

/// The assumed-modes arm as the loop's plant.
pub struct AssumedModesPlant<'a> {
    model: &'a ArmModel,
    run: ArmRun,
    max_internal_step: f64,
}

impl<'a> AssumedModesPlant<'a> {
    /// `model` from `initial`, integrated with sub-steps of at most `max_internal_step`.
    pub fn new(model: &'a ArmModel, initial: ArmState, max_internal_step: f64) -> Self {
        AssumedModesPlant {
            model,
            run: ArmRun::new(model, initial, 0.1),
            max_internal_step,
        }
    }
}

impl LoopPlant for AssumedModesPlant<'_> {
    fn observed(&self) -> ArmState {
        self.run.state
    }
    fn curvature(&self, x: f64) -> f64 {
        self.model.curvature(x, &self.run.state.q())
    }
    fn tip_deflection(&self) -> f64 {
        self.model.tip_deflection(&self.run.state.q())
    }
    fn step(&mut self, tau: [f64; 2], h: f64, t: f64) -> Result<(), String> {
        self.run
            .step(self.model, tau, h, self.max_internal_step, t)
            .map(|_| ())
            .map_err(|e| e.to_string())
    }
}

/// The geometrically exact arm as the loop's plant, read as ExactArm.fmu reads it out: the
/// modal coordinates are the mass-weighted projections of the deflection on the clamped modes.
pub struct ExactPlant<'a> {
    model: &'a ExactModel,
    run: ExactRun,
    limits: StepLimits,
}

impl<'a> ExactPlant<'a> {
    /// `model` from `initial` (its a_i in the modal slots), integrated within `limits`.
    pub fn new(model: &'a ExactModel, initial: ArmState, limits: StepLimits) -> Self {
        ExactPlant {
            model,
            run: ExactRun::new(initial),
            limits,
        }
    }
}

impl LoopPlant for ExactPlant<'_> {
    fn observed(&self) -> ArmState {
        let s = &self.run.state;
        let shape = self.model.shape(&s.pos);
        let (q, dq) = self.model.modal_projection(s, &shape);
        let mut pos = GVec::zeros();
        let mut vel = GVec::zeros();
        pos[0] = s.pos[0];
        pos[1] = s.pos[1];
        vel[0] = s.vel[0];
        vel[1] = s.vel[1];
        for k in 0..q.len() {
            pos[2 + k] = q[k];
            vel[2 + k] = dq[k];
        }
        ArmState { pos, vel }
    }
    fn curvature(&self, x: f64) -> f64 {
        self.model.curvature(x, &self.run.state.pos)
    }
    fn tip_deflection(&self) -> f64 {
        ExactModel::tip_in_hub_frame(&self.model.shape(&self.run.state.pos))[1]
    }
    fn step(&mut self, tau: [f64; 2], h: f64, t: f64) -> Result<(), String> {
        self.run
            .step(self.model, tau, h, &self.limits, t)
            .map_err(|e| e.to_string())
    }
}

/// Runs the loop; samples are taken at every t_k (the torque is the one applied from t_k).
pub fn simulate(c: &Controller, cfg: &LoopConfig) -> Result<Vec<Sample>, String> {
    simulate_with(c, cfg, None)
}

/// The loop with the controller on the sensor path (`Measured`) when one is given.
pub fn simulate_with(
    c: &Controller,
    cfg: &LoopConfig,
    measured: Option<&Measured>,
) -> Result<Vec<Sample>, String> {
    let mut plant = AssumedModesPlant::new(cfg.plant, cfg.initial, cfg.max_internal_step);
    let timing = Timing {
        h: cfg.h,
        duration: cfg.duration,
        yd: cfg.yd,
        disturbance: cfg.disturbance,
    };
    simulate_plant(c, &mut plant, &timing, measured)
}

/// The loop's schedule and reference, whatever the plant.
pub struct Timing<'a> {
    /// Communication step (s).
    pub h: f64,
    /// Length of the run (s).
    pub duration: f64,
    /// The step reference of y (rad).
    pub yd: [f64; 2],
    /// Disturbance torque d(t) on the joints.
    pub disturbance: &'a dyn Fn(f64) -> [f64; 2],
}

/// The loop on any plant, with the controller on the sensor path when `measured` is given.
pub fn simulate_plant(
    c: &Controller,
    plant: &mut dyn LoopPlant,
    cfg: &Timing,
    measured: Option<&Measured>,
) -> Result<Vec<Sample>, String> {
    let n = (cfg.duration / cfg.h).round();
    if !(cfg.h > 0.0 && cfg.h.is_finite() && cfg.duration > 0.0 && n < MAX_SAMPLES as f64) {
        return Err(format!(
            "a run of {} s at {} s per sample is {n:e} samples; it must be positive and below {MAX_SAMPLES}",
            cfg.duration, cfg.h
        ));
    }
    let mut mem = Memory::default();
    let mut est_mem = EstimatorMemory::default();
    let mut sensors = measured.map(|m| Sensors::new(m.sensors));
    let steps = n as usize;
    let mut trace = Vec::with_capacity(steps + 1);
    for k in 0..=steps {
        let t = k as f64 * cfg.h;
        let observed = plant.observed();
        let state = match measured {
            None => observed,
            Some(m) => {
                let sensed = sensors.as_mut().expect("built with `measured`");
                let strain = m
                    .gauge_x
                    .map(|x| sensed.strain(0.5 * m.thickness * plant.curvature(x)));
                let theta = [
                    sensed.encoder(observed.pos[0]),
                    sensed.encoder(observed.pos[1]),
                ];
                let (est, next) = m.estimator.estimate(theta, strain, cfg.h, &est_mem);
                est_mem = next;
                est
            }
        };
        let inp = ControlInputs {
            state,
            yd: cfg.yd,
            dyd: [0.0; 2],
            ddyd: [0.0; 2],
        };
        let out = c.evaluate(&inp, &mem);
        trace.push(Sample {
            t,
            theta: [observed.pos[0], observed.pos[1]],
            y: out.y,
            u: out.u,
            u_m: out.u_m,
            s: out.s,
            w_tip: plant.tip_deflection(),
        });
        if k == steps {
            break;
        }
        let d = (cfg.disturbance)(t);
        plant.step([out.u[0] + d[0], out.u[1] + d[1]], cfg.h, t)?;
        mem = Controller::commit(&out, cfg.h);
    }
    Ok(trace)
}

/// Figures of a step response (docs/results.md): per joint settling time to the 2 % band of
/// the step and overshoot in % of the step; peak and RMS of w(L2) over the run; torque total
/// variation per second sum |u_k - u_k-1| / T; final joint error.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepMetrics {
    /// Time to enter the 2 % band for good, per joint (s).
    pub settling_time: [f64; 2],
    /// Overshoot in % of the step, per joint.
    pub overshoot_pct: [f64; 2],
    /// Peak |w(L2)| (m).
    pub peak_tip: f64,
    /// RMS of w(L2) (m).
    pub rms_tip: f64,
    /// Torque total variation per second, per joint (N m/s).
    pub torque_tv_per_s: [f64; 2],
    /// Joint error at the end of the run (rad).
    pub final_error: [f64; 2],
    /// Largest |u| per joint (N m).
    pub peak_torque: [f64; 2],
}
/// The figures of a step response to `target` (see `StepMetrics`).
pub fn step_metrics(trace: &[Sample], target: [f64; 2]) -> StepMetrics {
    let mut m = StepMetrics::default();
    let (first, last) = (trace[0], trace[trace.len() - 1]);
    let duration = last.t - first.t;
    for j in 0..2 {
        let step = target[j] - first.theta[j];
        let band = 0.02 * step.abs();
        m.settling_time[j] = trace
            .iter()
            .rev()
            .find(|s| (s.theta[j] - target[j]).abs() > band)
            .map_or(0.0, |s| s.t + (trace[1].t - trace[0].t));
        let peak = trace
            .iter()
            .map(|s| (s.theta[j] - first.theta[j]) / step)
            .fold(f64::NEG_INFINITY, f64::max);
        m.overshoot_pct[j] = ((peak - 1.0) * 100.0).max(0.0);
        m.torque_tv_per_s[j] = trace
            .windows(2)
            .map(|w| (w[1].u[j] - w[0].u[j]).abs())
            .sum::<f64>()
            / duration;
        m.final_error[j] = target[j] - last.theta[j];
        m.peak_torque[j] = trace.iter().map(|s| s.u[j].abs()).fold(0.0, f64::max);
    }
    m.peak_tip = trace.iter().map(|s| s.w_tip.abs()).fold(0.0, f64::max);
    m.rms_tip = (trace.iter().map(|s| s.w_tip * s.w_tip).sum::<f64>() / trace.len() as f64).sqrt();
    m
}
