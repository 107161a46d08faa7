//! The tuning procedure (README "Tuning"): one documented, deterministic procedure gives every
//! gain the paper leaves open, for every method, with the same cost. `flexarm-cosim tune` runs
//! it and prints the values that are the start values of modelDescription/IFNTSMC.xml.
//!
//! 1. Kq, Kqd (shared by all methods): the entries acting through joint 2 on mode 1
//!    (kq21, kqd21) on a grid; among the pairs whose linearised sampled closed loop of the NTSMC
//!    law at the target is stable (stability.rs), the fastest slowest-mode decay rate; pairs
//!    within TIE_TOLERANCE of it count as equal and the smallest gains win.
//! 2. The step cost J of one 5 s step run on the nominal model:
//!    J = sum_j int |e_j| dt / |step_j| + int |w(L2)| dt / (0.1 L2) + 1e-3 sum_j TV(u_j) / (1 N m),
//!    a run that fails or leaves |w| < L2 is J = infinity.
//! 3. SMC slope c (both joints): grid search on J.
//! 4. Fuzzy universes: D_s = |s(0)| of the step; D_sd from the one-sample loop-gain bound
//!    2 G_max max|du_m/ds_dot| <= LOOP_GAIN_TARGET, with G_max = max_th2 ||Z||_inf *
//!    max ds/de_dot over the NTSMC step run; Y (FNTSMC) and Y, tau, xi (IFNTSMC) by grid search on J.

// `!(x < bound)` is deliberate throughout: a NaN must fail the check.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use super::fuzzy;
use super::io_form::gamma_and_z;
use super::law::Controller;
use super::params::{ControllerParams, Method};
use super::stability::linearised_closed_loop;
use super::surface::ds_de_dot;
use crate::arm::{ArmModel, ArmState};
use crate::closed_loop::{LoopConfig, Sample, simulate};

pub const STEP_TARGET: [f64; 2] = [0.5, 0.5];
pub const H: f64 = 0.002;
pub const DURATION: f64 = 5.0;
pub const MAX_INTERNAL_STEP: f64 = 2.5e-4;
/// Upper bound of the fuzzy path's one-sample loop gain (< 1 rules out the period-2 cycle).
pub const LOOP_GAIN_TARGET: f64 = 0.5;
pub const KQ21_GRID: [f64; 9] = [-80.0, -40.0, -20.0, -10.0, 0.0, 10.0, 20.0, 40.0, 80.0];
/// Candidates within this fraction of the fastest decay rate count as equally fast.
pub const TIE_TOLERANCE: f64 = 0.01;
pub const KQD21_GRID: [f64; 9] = [-4.0, -2.0, -1.0, -0.5, 0.0, 0.5, 1.0, 2.0, 4.0];
pub const C_GRID: [f64; 9] = [0.5, 1.0, 2.0, 3.0, 5.0, 8.0, 10.0, 15.0, 20.0];
pub const Y_GRID: [f64; 7] = [0.01, 0.03, 0.1, 0.3, 1.0, 3.0, 10.0];
pub const TAU_GRID: [f64; 3] = [0.3, 0.5, 0.7];
pub const XI_GRID: [f64; 3] = [0.05, 0.1, 0.2];

/// Step run on the controller's own nominal model.
pub fn step_run(c: &Controller) -> Result<Vec<Sample>, String> {
    let cfg = LoopConfig {
        h: H,
        duration: DURATION,
        plant: &c.nominal,
        initial: ArmState::at_rest(),
        max_internal_step: MAX_INTERNAL_STEP,
        yd: STEP_TARGET,
        disturbance: &|_| [0.0, 0.0],
    };
    simulate(c, &cfg)
}

/// The cost J of step 2.
pub fn cost(c: &Controller) -> f64 {
    let Ok(trace) = step_run(c) else {
        return f64::INFINITY;
    };
    let l2 = c.nominal.params.l2;
    let mut j = 0.0;
    for w in trace.windows(2) {
        let s = &w[0];
        if !(s.w_tip.abs() < l2) {
            return f64::INFINITY;
        }
        for k in 0..2 {
            j += (STEP_TARGET[k] - s.theta[k]).abs() / STEP_TARGET[k] * H;
            j += 1e-3 * (w[1].u[k] - w[0].u[k]).abs();
        }
        j += s.w_tip.abs() / (0.1 * l2) * H;
    }
    j
}

fn with(
    base: &ControllerParams,
    nominal: &ArmModel,
    f: impl FnOnce(&mut ControllerParams),
) -> Controller {
    let mut p = base.clone();
    f(&mut p);
    Controller::new(p, nominal.clone())
}

/// max over th2 in [-pi, pi] of ||Z||_inf at rest (q = 0).
pub fn z_norm_max(c: &Controller) -> f64 {
    (0..=72)
        .map(|k| {
            let mut s = ArmState::at_rest();
            s.pos[1] = -std::f64::consts::PI + k as f64 * std::f64::consts::PI / 36.0;
            let (_, z) = gamma_and_z(&c.nominal, &c.d, &s);
            (0..2)
                .map(|r| z[(r, 0)].abs() + z[(r, 1)].abs())
                .fold(0.0, f64::max)
        })
        .fold(0.0, f64::max)
}

/// The result of the procedure.
#[derive(Clone, Debug, PartialEq)]
pub struct Tuned {
    pub kq21: f64,
    pub kqd21: f64,
    pub slowest_rate: f64,
    pub c: f64,
    pub d_s: f64,
    /// D_sd of IFNTSMC (variable universes) and of FNTSMC (fixed universes).
    pub d_sd: f64,
    pub d_sd_fntsmc: f64,
    pub g_max: f64,
    pub y_fntsmc: f64,
    pub y_ifntsmc: f64,
    pub tau: f64,
    pub xi: f64,
    pub costs: Vec<(Method, f64)>,
}

/// Runs the whole procedure for a base parameter set (the paper's 2- or 1-mode set).
pub fn tune(base: &ControllerParams) -> Result<Tuned, String> {
    let nominal = ArmModel::new(&base.nominal).map_err(|e| e.to_string())?;
    // 1. Kq, Kqd on the NTSMC law.
    let mut stable = Vec::new();
    for &kq in &KQ21_GRID {
        for &kqd in &KQD21_GRID {
            let c = with(base, &nominal, |p| {
                p.method = Method::Ntsmc;
                p.kq[(1, 0)] = kq;
                p.kqd[(1, 0)] = kqd;
            });
            let lin = linearised_closed_loop(&c, STEP_TARGET, H, MAX_INTERNAL_STEP, 1e-4)?;
            if lin.spectral_radius < 1.0 {
                stable.push((lin.slowest_rate, kq, kqd));
            }
        }
    }
    let fastest = stable.iter().map(|c| c.0).fold(f64::INFINITY, f64::min);
    if !fastest.is_finite() {
        return Err("no Kq, Kqd on the grid gives a stable linearised closed loop".into());
    }
    // Within 1 % of the fastest decay, the smallest gains (normalised by the grid's extent).
    let size = |c: &(f64, f64, f64)| c.1.abs() / KQ21_GRID[8] + c.2.abs() / KQD21_GRID[8];
    let (slowest_rate, kq21, kqd21) = stable
        .into_iter()
        .filter(|c| c.0 <= fastest * (1.0 - TIE_TOLERANCE))
        .min_by(|a, b| size(a).total_cmp(&size(b)))
        .expect("the fastest candidate itself qualifies");
    let base = {
        let mut p = base.clone();
        p.kq[(1, 0)] = kq21;
        p.kqd[(1, 0)] = kqd21;
        p
    };
    // 3. SMC slope.
    let grid_min = |cands: Vec<(f64, Controller)>| -> Result<(f64, f64), String> {
        cands
            .into_iter()
            .map(|(x, c)| (cost(&c), x))
            .filter(|(j, _)| j.is_finite())
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .map(|(j, x)| (x, j))
            .ok_or_else(|| "every candidate on the grid failed".to_string())
    };
    let (c_best, j_smc) = grid_min(
        C_GRID
            .iter()
            .map(|&c| {
                (
                    c,
                    with(&base, &nominal, |p| {
                        p.method = Method::Smc;
                        p.c = [c; 2];
                    }),
                )
            })
            .collect(),
    )?;
    // 4. Fuzzy: D_s, D_sd from the NTSMC run.
    let ntsmc = with(&base, &nominal, |p| p.method = Method::Ntsmc);
    let j_ntsmc = cost(&ntsmc);
    let trace = step_run(&ntsmc)?;
    let d_s = STEP_TARGET.iter().fold(0.0f64, |a, &b| a.max(b.abs()));
    let r = base.p[0] as f64 / base.v[0] as f64;
    let e_dot_max = trace
        .windows(2)
        .map(|w| {
            ((w[1].y[0] - w[0].y[0]) / H)
                .abs()
                .max(((w[1].y[1] - w[0].y[1]) / H).abs())
        })
        .fold(0.0, f64::max);
    let g_max =
        z_norm_max(&ntsmc) * ds_de_dot(e_dot_max, Some((base.beta[0].max(base.beta[1]), r)));
    let d_sd_for = |y: f64, tau: f64, xi: f64, variable: bool| {
        let mut f = base.fuzzy;
        f.d_s = d_s;
        f.d_sd = 1.0;
        f.y = y;
        f.tau = tau;
        f.xi = xi;
        2.0 * g_max * fuzzy::max_slope_in_s_dot(&f, variable) / LOOP_GAIN_TARGET
    };
    let fuzzy_ctl = |method: Method, y: f64, tau: f64, xi: f64| {
        let d_sd = d_sd_for(y, tau, xi, method == Method::Ifntsmc);
        with(&base, &nominal, |p| {
            p.method = method;
            p.fuzzy.d_s = d_s;
            p.fuzzy.d_sd = d_sd;
            p.fuzzy.y = y;
            p.fuzzy.tau = tau;
            p.fuzzy.xi = xi;
        })
    };
    let (y_f, j_f) = grid_min(
        Y_GRID
            .iter()
            .map(|&y| {
                (
                    y,
                    fuzzy_ctl(Method::Fntsmc, y, base.fuzzy.tau, base.fuzzy.xi),
                )
            })
            .collect(),
    )?;
    let mut best_if = (f64::INFINITY, 0.0, 0.0, 0.0);
    for &y in &Y_GRID {
        for &tau in &TAU_GRID {
            for &xi in &XI_GRID {
                let j = cost(&fuzzy_ctl(Method::Ifntsmc, y, tau, xi));
                if j < best_if.0 {
                    best_if = (j, y, tau, xi);
                }
            }
        }
    }
    let (j_if, y_if, tau, xi) = best_if;
    Ok(Tuned {
        kq21,
        kqd21,
        slowest_rate,
        c: c_best,
        d_s,
        d_sd: d_sd_for(y_if, tau, xi, true),
        d_sd_fntsmc: d_sd_for(y_f, base.fuzzy.tau, base.fuzzy.xi, false),
        g_max,
        y_fntsmc: y_f,
        y_ifntsmc: y_if,
        tau,
        xi,
        costs: vec![
            (Method::Smc, j_smc),
            (Method::Ntsmc, j_ntsmc),
            (Method::Fntsmc, j_f),
            (Method::Ifntsmc, j_if),
        ],
    })
}
