//! The tuning procedure (docs/controller-fmu.md, "Tuning"): one documented, deterministic procedure gives every
//! gain the paper leaves open, for every method, with the same cost. `flexarm-cosim tune` runs
//! it and prints the values that are the start values of modelDescription/IFNTSMC.xml.
//!
//! 1. Kq, Kqd (shared by all methods): the entries acting through joint 2 on mode 1
//!    (kq21, kqd21) on a grid; among the pairs that pass the FMU's initialisation check (the
//!    linearised sampled closed loop of the NTSMC law stable at the target, at the FMU's secant
//!    amplitude `CHECK_AMPLITUDE`), the smallest step cost J of the NTSMC law. J is measured on
//!    the nonlinear run, so the ranking depends on no linearisation amplitude (the check is the
//!    FMU's own admission test, not a ranking).
//! 2. The step cost J of one 5 s step run on the nominal model:
//!    J = sum_j int |e_j| dt / |step_j| + int |w(L2)| dt / (0.1 L2) + 1e-3 sum_j TV(u_j) / (1 N m),
//!    a run that fails or leaves |w| < L2 is J = infinity.
//! 3. SMC slope c (both joints): grid search on J.
//! 4. Fuzzy universes: D_s = |s(0)| of the step; D_sd from the one-sample loop-gain bound
//!    2 G_max max|du_m/ds_dot| = LOOP_GAIN_TARGET, with G_max = max_th2 ||Z||_inf *
//!    max ds/de_dot over the NTSMC step run; Y (FNTSMC) and Y, tau, xi (IFNTSMC) by grid search on J.
//!
//! Every grid widens while its optimum sits on an edge (`Axis`): one more value beyond that
//! edge, until the optimum is interior, the next value would leave the parameter's domain, or
//! `MAX_WIDENINGS` values were added on that side. `Tuned::edges` says, per parameter, which
//! of the three ended the search.
// Numeric code here indexes several parallel per-joint arrays with one index.
#![allow(clippy::needless_range_loop)]
// `!(x < bound)` is deliberate throughout: a NaN must fail the check.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod grid;

use flexarm::arm::{ArmModel, ArmState};
use flexarm::closed_loop::{LoopConfig, Sample, simulate};
use flexarm::control::fuzzy;
use flexarm::control::law::Controller;
use flexarm::control::params::{ControllerParams, Method};
use flexarm::control::stability::{linearised_closed_loop, z_norm_max};
use flexarm::control::surface::ds_de_dot;
use grid::{Axis, Edge, Growth, Search, search};

/// The step reference the procedure tunes for (rad).
pub const STEP_TARGET: [f64; 2] = [0.5, 0.5];
/// The communication step (s).
pub const H: f64 = 0.002;
/// The run length (s).
pub const DURATION: f64 = 5.0;
/// The plant's largest internal sub-step (s).
pub const MAX_INTERNAL_STEP: f64 = flexarm::arm::simulator::DEFAULT_MAX_INTERNAL_STEP;
/// Upper bound of the fuzzy path's one-sample loop gain (< 1 rules out the period-2 cycle).
pub const LOOP_GAIN_TARGET: f64 = 0.5;
/// The starting grid of kq21.
pub const KQ21_GRID: [f64; 9] = [-80.0, -40.0, -20.0, -10.0, 0.0, 10.0, 20.0, 40.0, 80.0];
/// Secant amplitude of the FMU's closed-loop check (its `lin_amplitude` default).
pub const CHECK_AMPLITUDE: f64 = 1e-4;
/// Most values a grid may add beyond one of its edges.
pub const MAX_WIDENINGS: usize = 8;
/// The starting grid of kqd21.
pub const KQD21_GRID: [f64; 9] = [-4.0, -2.0, -1.0, -0.5, 0.0, 0.5, 1.0, 2.0, 4.0];
/// The starting grid of the SMC slope c.
pub const C_GRID: [f64; 9] = [0.5, 1.0, 2.0, 3.0, 5.0, 8.0, 10.0, 15.0, 20.0];
/// The starting grid of the fuzzy output universe Y.
pub const Y_GRID: [f64; 7] = [0.01, 0.03, 0.1, 0.3, 1.0, 3.0, 10.0];
/// Y grows by half decades beyond its grid.
pub const Y_FACTOR: f64 = 3.1622776601683795;
/// tau grows by this step beyond its grid, inside (0, 1).
pub const TAU_STEP: f64 = 0.2;
/// The starting grid of tau.
pub const TAU_GRID: [f64; 3] = [0.3, 0.5, 0.7];
/// The starting grid of xi.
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

/// The cost J of step 2, on the controller's own nominal model.
pub fn cost(c: &Controller) -> f64 {
    match step_run(c) {
        Ok(trace) => trace_cost(&trace, c.nominal.params.l2),
        Err(_) => f64::INFINITY,
    }
}

/// J of a recorded step run towards `STEP_TARGET` on an arm whose link 2 is `l2` long.
pub fn trace_cost(trace: &[Sample], l2: f64) -> f64 {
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

/// The result of the procedure.
#[derive(Clone, Debug, PartialEq)]
pub struct Tuned {
    /// The PD gain Kq(2,1).
    pub kq21: f64,
    /// The PD gain Kqd(2,1).
    pub kqd21: f64,
    /// The NTSMC cost J at the chosen kq21, kqd21 (the figure that ranked them).
    pub kq_cost: f64,
    /// The SMC slope.
    pub c: f64,
    /// The fuzzy input universe D_s (the largest step).
    pub d_s: f64,
    /// D_sd of IFNTSMC (variable universes) and of FNTSMC (fixed universes).
    pub d_sd: f64,
    /// D_sd of FNTSMC.
    pub d_sd_fntsmc: f64,
    /// The largest ||Z||_inf ds/de_dot along the NTSMC step (what D_sd is scaled by).
    pub g_max: f64,
    /// The output universe Y of FNTSMC.
    pub y_fntsmc: f64,
    /// The output universe Y of IFNTSMC.
    pub y_ifntsmc: f64,
    /// The variable-universe exponent tau.
    pub tau: f64,
    /// The variable-universe floor xi.
    pub xi: f64,
    /// The cost J of each method with the tuned gains.
    pub costs: Vec<(Method, f64)>,
    /// Per tuned parameter, what ended its grid search (`grid::Edge`).
    pub edges: Vec<(&'static str, Edge)>,
}

/// The largest |dy_j/dt| along a run (difference quotients of the redefined outputs).
pub fn e_dot_max(trace: &[Sample]) -> f64 {
    trace
        .windows(2)
        .map(|w| {
            ((w[1].y[0] - w[0].y[0]) / H)
                .abs()
                .max(((w[1].y[1] - w[0].y[1]) / H).abs())
        })
        .fold(0.0, f64::max)
}

/// Runs the whole procedure for a base parameter set (the paper's 2- or 1-mode set) on the
/// paper's case: one step run on the nominal model.
pub fn tune(base: &ControllerParams) -> Result<Tuned, String> {
    tune_with(base, &cost, &|c| step_run(c).map(|t| e_dot_max(&t)))
}

/// The procedure with another cost (the mean J over a training set of scenarios, for
/// instance) and another source of the largest e_dot of the NTSMC law (for G_max).
pub fn tune_with(
    base: &ControllerParams,
    cost: &dyn Fn(&Controller) -> f64,
    e_dot_max_of: &dyn Fn(&Controller) -> Result<f64, String>,
) -> Result<Tuned, String> {
    let nominal = ArmModel::new(&base.nominal).map_err(|e| e.to_string())?;
    let mut edges = Vec::new();
    let kq_search = search_pd_gains(base, &nominal, cost)?;
    edges.extend(kq_search.edges.iter().copied());
    let (kq21, kqd21, kq_cost) = (kq_search.best[0], kq_search.best[1], kq_search.cost);
    let base = {
        let mut p = base.clone();
        p.kq[(1, 0)] = kq21;
        p.kqd[(1, 0)] = kqd21;
        p
    };
    let c_search = search_smc_slope(&base, &nominal, cost)?;
    edges.extend(c_search.edges.iter().copied());
    let (c_best, j_smc) = (c_search.best[0], c_search.cost);
    // 4. Fuzzy: D_s, D_sd from the NTSMC run.
    let ntsmc = with(&base, &nominal, |p| p.method = Method::Ntsmc);
    let j_ntsmc = cost(&ntsmc);
    let e_dot_max = e_dot_max_of(&ntsmc)?;
    let d_s = STEP_TARGET.iter().fold(0.0f64, |a, &b| a.max(b.abs()));
    let r = base.p[0] as f64 / base.v[0] as f64;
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
    let y_axis = |name| {
        Axis::new(
            name,
            &Y_GRID,
            (0.0, f64::INFINITY),
            Growth::Factor(Y_FACTOR),
        )
    };
    let f_search = search(vec![y_axis("Y (FNTSMC)")], MAX_WIDENINGS, |x| {
        cost(&fuzzy_ctl(
            Method::Fntsmc,
            x[0],
            base.fuzzy.tau,
            base.fuzzy.xi,
        ))
    })
    .map_err(|e| format!("FNTSMC: {e}"))?;
    edges.extend(f_search.edges.iter().copied());
    let (y_f, j_f) = (f_search.best[0], f_search.cost);
    let i_search = search(
        vec![
            y_axis("Y (IFNTSMC)"),
            Axis::new("tau", &TAU_GRID, (0.0, 1.0), Growth::Step(TAU_STEP)),
            Axis::new("xi", &XI_GRID, (0.0, f64::INFINITY), Growth::Double),
        ],
        MAX_WIDENINGS,
        |x| cost(&fuzzy_ctl(Method::Ifntsmc, x[0], x[1], x[2])),
    )
    .map_err(|e| format!("IFNTSMC: {e}"))?;
    edges.extend(i_search.edges.iter().copied());
    let (j_if, y_if, tau, xi) = (
        i_search.cost,
        i_search.best[0],
        i_search.best[1],
        i_search.best[2],
    );
    Ok(Tuned {
        kq21,
        kqd21,
        kq_cost,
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
        edges,
    })
}

/// Step 1: Kq, Kqd on the NTSMC law: admitted by the FMU's check, ranked by J.
fn search_pd_gains(
    base: &ControllerParams,
    nominal: &ArmModel,
    cost: &dyn Fn(&Controller) -> f64,
) -> Result<Search, String> {
    search(
        vec![
            Axis::new(
                "kq21",
                &KQ21_GRID,
                (f64::NEG_INFINITY, f64::INFINITY),
                Growth::Double,
            ),
            Axis::new(
                "kqd21",
                &KQD21_GRID,
                (f64::NEG_INFINITY, f64::INFINITY),
                Growth::Double,
            ),
        ],
        MAX_WIDENINGS,
        |x| {
            let c = with(base, nominal, |p| {
                p.method = Method::Ntsmc;
                p.kq[(1, 0)] = x[0];
                p.kqd[(1, 0)] = x[1];
            });
            match linearised_closed_loop(&c, STEP_TARGET, H, MAX_INTERNAL_STEP, CHECK_AMPLITUDE) {
                Ok(lin) if lin.spectral_radius < 1.0 => cost(&c),
                _ => f64::INFINITY,
            }
        },
    )
    .map_err(|e| format!("Kq, Kqd: {e} (no pair passes the closed-loop check with a finite cost)"))
}

/// Step 3: the SMC slope c, with the gains of step 1.
fn search_smc_slope(
    base: &ControllerParams,
    nominal: &ArmModel,
    cost: &dyn Fn(&Controller) -> f64,
) -> Result<Search, String> {
    search(
        vec![Axis::new(
            "c",
            &C_GRID,
            (0.0, f64::INFINITY),
            Growth::Double,
        )],
        MAX_WIDENINGS,
        |x| {
            cost(&with(base, nominal, |p| {
                p.method = Method::Smc;
                p.c = [x[0]; 2];
            }))
        },
    )
    .map_err(|e| format!("SMC slope: {e}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The start grids ascend, finite and inside the domains the procedure gives their axes;
    /// the grids of the coupling gains kq21, kqd21 are symmetric about 0 (the procedure
    /// presumes no sign of the coupling); Y grows by half decades.
    #[test]
    fn the_start_grids_ascend_inside_their_domains_and_the_coupling_grids_are_symmetric() {
        let any = (f64::NEG_INFINITY, f64::INFINITY);
        let positive = (0.0, f64::INFINITY);
        for (name, grid, (lo, hi)) in [
            ("kq21", &KQ21_GRID[..], any),
            ("kqd21", &KQD21_GRID[..], any),
            ("c", &C_GRID[..], positive),
            ("Y", &Y_GRID[..], positive),
            ("tau", &TAU_GRID[..], (0.0, 1.0)),
            ("xi", &XI_GRID[..], positive),
        ] {
            assert!(grid.windows(2).all(|w| w[0] < w[1]), "{name} ascends");
            assert!(
                grid.iter().all(|x| x.is_finite() && *x > lo && *x < hi),
                "{name} inside its domain"
            );
        }
        for grid in [&KQ21_GRID, &KQD21_GRID] {
            assert!(grid.iter().all(|x| grid.contains(&-x)), "{grid:?}");
            assert!(grid.contains(&0.0), "no coupling is a candidate");
        }
        assert_eq!(Y_FACTOR, 10f64.sqrt());
    }

    fn sample(theta: [f64; 2], y: [f64; 2], u: [f64; 2], w_tip: f64) -> Sample {
        Sample {
            t: 0.0,
            theta,
            y,
            u,
            u_m: [0.0; 2],
            s: [0.0; 2],
            w_tip,
        }
    }

    /// J of a three-sample trace against the formula of step 2, worked by hand: the errors
    /// and |w| of the first two samples (each over one step H), the torque's total variation.
    #[test]
    fn the_step_cost_is_its_formula_and_a_tip_beyond_the_link_is_infinite() {
        let tr = [
            sample([0.0, 0.0], [0.0; 2], [0.0, 0.0], 0.01),
            sample([0.25, 0.1], [0.0; 2], [1.0, -2.0], -0.02),
            sample([0.5, 0.5], [0.0; 2], [0.0, 0.0], 0.0),
        ];
        // errors / 0.5: (1 + 1) + (0.5 + 0.8); |w| / (0.1 * 0.5): 0.2 + 0.4; TV: 3 + 3
        let j = (2.0 + 1.3 + 0.6) * H + 1e-3 * 6.0;
        assert!(
            (trace_cost(&tr, 0.5) - j).abs() < 1e-15,
            "{}",
            trace_cost(&tr, 0.5)
        );
        // |w| = L2 already fails (a tip at the link's length is no small deflection)
        let mut bent = tr;
        bent[1].w_tip = -0.5;
        assert_eq!(trace_cost(&bent, 0.5), f64::INFINITY);
        bent[1].w_tip = f64::NAN;
        assert_eq!(trace_cost(&bent, 0.5), f64::INFINITY);
    }

    #[test]
    fn e_dot_max_is_the_largest_output_rate_of_either_joint() {
        let tr = [
            sample([0.0; 2], [0.0, 0.0], [0.0; 2], 0.0),
            sample([0.0; 2], [0.001, -0.004], [0.0; 2], 0.0),
            sample([0.0; 2], [0.002, -0.005], [0.0; 2], 0.0),
        ];
        // joint 1: 0.5, 0.5 rad/s; joint 2: 2, 0.5 rad/s (in absolute value)
        assert!((e_dot_max(&tr) - 2.0).abs() < 1e-12, "{}", e_dot_max(&tr));
        let swapped: Vec<Sample> = tr
            .iter()
            .map(|s| sample(s.theta, [s.y[1], s.y[0]], s.u, s.w_tip))
            .collect();
        assert!((e_dot_max(&swapped) - 2.0).abs() < 1e-12);
    }

    /// The closed-loop check admits the pairs and the cost only ranks them: a cost that
    /// favours the corner kq21 = -80, kqd21 = -4 (spectral radius of the linearised loop
    /// 1.018: unstable) gets the nearest admitted pair instead, (-40, 2) (0.9996).
    #[test]
    fn the_closed_loop_check_refuses_a_pair_the_cost_would_choose() {
        let base = ControllerParams::paper_two_mode();
        let cost = |c: &Controller| match c.params.method {
            Method::Ntsmc => {
                (c.params.kq[(1, 0)] + 80.0).abs() + (c.params.kqd[(1, 0)] + 4.0).abs()
            }
            _ => 1.0,
        };
        let t = tune_with(&base, &cost, &|_| Ok(1.0)).unwrap();
        assert_eq!((t.kq21, t.kqd21, t.kq_cost), (-40.0, 2.0, 46.0));
        let admitted = |kq21: f64, kqd21: f64| {
            let c = with(&base, &ArmModel::new(&base.nominal).unwrap(), |p| {
                p.method = Method::Ntsmc;
                p.kq[(1, 0)] = kq21;
                p.kqd[(1, 0)] = kqd21;
            });
            linearised_closed_loop(&c, STEP_TARGET, H, MAX_INTERNAL_STEP, CHECK_AMPLITUDE)
                .unwrap()
                .spectral_radius
        };
        assert!(admitted(-80.0, -4.0) > 1.01 && admitted(-40.0, 2.0) < 1.0);
    }
}
