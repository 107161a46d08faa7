//! The metrics of a run (docs/comparison.md, "Metrics"): one definition, shared by the
//! master's runs (a recorded `Series`) and the in-process loop (`closed_loop::step_metrics`).

use flexarm::closed_loop::{Sample, StepMetrics, step_metrics};

/// Time series of one run.
pub struct Series {
    pub name: String,
    pub t: Vec<f64>,
    pub theta: [Vec<f64>; 2],
    pub w_tip: Vec<f64>,
    pub u: [Vec<f64>; 2],
    pub target: [f64; 2],
    pub l2: f64,
    pub left_validity: bool,
}

#[derive(Clone, Copy, Debug, Default)]
pub struct Figures {
    pub settle: [f64; 2],
    pub overshoot: [f64; 2],
    pub rms_w: f64,
    pub peak_w: f64,
    pub peak_w_rel: f64,
    pub tv: [f64; 2],
    pub peak_u: [f64; 2],
}

impl Figures {
    /// Column names of `values`, for tables.
    pub const COLUMNS: [&'static str; 11] = [
        "settle1",
        "settle2",
        "overshoot1",
        "overshoot2",
        "rms_w",
        "peak_w",
        "peak_w_rel",
        "tv1",
        "tv2",
        "peak_u1",
        "peak_u2",
    ];

    /// Every figure, in the order of `COLUMNS`.
    pub fn values(&self) -> [f64; 11] {
        [
            self.settle[0],
            self.settle[1],
            self.overshoot[0],
            self.overshoot[1],
            self.rms_w,
            self.peak_w,
            self.peak_w_rel,
            self.tv[0],
            self.tv[1],
            self.peak_u[0],
            self.peak_u[1],
        ]
    }

    /// The figures of a step run, with the peak deflection also relative to `l2`.
    pub fn from_step_metrics(m: &StepMetrics, l2: f64) -> Self {
        Figures {
            settle: m.settling_time,
            overshoot: m.overshoot_pct,
            rms_w: m.rms_tip,
            peak_w: m.peak_tip,
            peak_w_rel: m.peak_tip / l2,
            tv: m.torque_tv_per_s,
            peak_u: m.peak_torque,
        }
    }
}

/// The figures of a recorded run, by the same definitions as the in-process loop.
pub fn figures(s: &Series) -> Figures {
    let trace: Vec<Sample> = (0..s.t.len())
        .map(|k| Sample {
            t: s.t[k],
            theta: [s.theta[0][k], s.theta[1][k]],
            y: [0.0; 2],
            u: [s.u[0][k], s.u[1][k]],
            u_m: [0.0; 2],
            s: [0.0; 2],
            w_tip: s.w_tip[k],
        })
        .collect();
    Figures::from_step_metrics(&step_metrics(&trace, s.target), s.l2)
}
