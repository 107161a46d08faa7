//! Seeded scenarios for the robustness study (docs/robustness.md): what varies from one run of
//! the paper's step to the next on a real rig. Each scenario draws a tip-mass mismatch, a joint
//! disturbance torque, and the sensors' imperfections (encoder quantisation, strain noise) from
//! documented ranges; a regime fixes the torque limit. Everything is a named constant here.
// Numeric code here indexes several parallel per-joint arrays with one index.
#![allow(clippy::needless_range_loop)]

use flexarm::arm::exact::{ExactModel, StructuralDamping};
use flexarm::arm::{ArmModel, ArmParams, ArmState, MAX_MODES, StepLimits};
use flexarm::closed_loop::{
    AssumedModesPlant, ExactPlant, LoopPlant, Measured, Sample, Timing, simulate_plant,
};
use flexarm::control::Controller;
use flexarm::estimator::{EstimatorParams, StateEstimator};
use flexarm::sensors::SensorModel;

/// The plant's tip mass is the nominal one times a factor drawn from 1 +- this.
pub const TIP_MASS_MISMATCH: f64 = 0.2;
/// Disturbance torque on joint j: bias_j + amp_j sin(2 pi f_j t + phi_j), with |bias_j| and
/// amp_j up to these fractions of the regime's torque limit and f_j in `DISTURBANCE_HZ`.
pub const DISTURBANCE_BIAS: f64 = 0.02;
/// See `DISTURBANCE_BIAS`.
pub const DISTURBANCE_AMPLITUDE: f64 = 0.05;
/// See `DISTURBANCE_BIAS`.
pub const DISTURBANCE_HZ: (f64, f64) = (0.2, 2.0);
/// Encoder counts per joint revolution (a 4096-line quadrature encoder before any gearing).
pub const ENCODER_COUNTS: u32 = 16_384;
/// Strain noise: sigma drawn from [0, STRAIN_NOISE_MAX] (the step's strains reach about 4e-4).
pub const STRAIN_NOISE_MAX: f64 = 2e-6;
/// The gauges and the estimator: the plant FMU's defaults (1.5 mm strip, gauges at 0.02 and
/// 0.25 m) and the controller's 50 Hz differentiator.
pub const GAUGES: EstimatorParams = EstimatorParams {
    thickness: 1.5e-3,
    gauge_x: [0.02, 0.25],
    cutoff_hz: 50.0,
};
/// The paper's step and run length.
pub const TARGET: [f64; 2] = [0.5, 0.5];
/// See `TARGET`.
pub const DURATION: f64 = 5.0;
/// The communication step (s).
pub const H: f64 = 0.002;

/// A torque limit: the rig motors' maximum before their (unknown) reducers, or a geared one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Regime {
    /// How the tables name it.
    pub name: &'static str,
    /// |u_i| <= torque_limit (N m).
    pub torque_limit: f64,
}

/// The two regimes of the study.
pub const REGIMES: [Regime; 2] = [
    Regime {
        name: "0.48 N m (the rig motors, ungeared)",
        torque_limit: 0.48,
    },
    Regime {
        name: "5 N m (geared about 10:1)",
        torque_limit: 5.0,
    },
];

/// One drawn scenario.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scenario {
    /// Its index in the set.
    pub index: u64,
    /// The plant's tip mass over the nominal one.
    pub tip_mass_factor: f64,
    /// Disturbance bias per joint (N m).
    pub bias: [f64; 2],
    /// Disturbance amplitude per joint (N m).
    pub amplitude: [f64; 2],
    /// Disturbance frequency per joint (Hz).
    pub frequency: [f64; 2],
    /// Disturbance phase per joint (rad).
    pub phase: [f64; 2],
    /// The measurement errors.
    pub sensors: SensorModel,
}

impl Scenario {
    /// Scenario `index` of the set seeded by `seed`, for a regime with `torque_limit`: the same
    /// (seed, index) always gives the same scenario, whatever else is drawn.
    pub fn draw(seed: u64, index: u64, torque_limit: f64) -> Self {
        let mut rng = fastrand::Rng::with_seed(seed ^ index.wrapping_mul(0x9E37_79B9_7F4A_7C15));
        let mut u = |lo: f64, hi: f64| lo + (hi - lo) * rng.f64();
        let tip_mass_factor = u(1.0 - TIP_MASS_MISMATCH, 1.0 + TIP_MASS_MISMATCH);
        let b = DISTURBANCE_BIAS * torque_limit;
        let a = DISTURBANCE_AMPLITUDE * torque_limit;
        let bias = [u(-b, b), u(-b, b)];
        let amplitude = [u(0.0, a), u(0.0, a)];
        let frequency = [
            u(DISTURBANCE_HZ.0, DISTURBANCE_HZ.1),
            u(DISTURBANCE_HZ.0, DISTURBANCE_HZ.1),
        ];
        let phase = [u(0.0, std::f64::consts::TAU), u(0.0, std::f64::consts::TAU)];
        let strain_noise = u(0.0, STRAIN_NOISE_MAX);
        Scenario {
            index,
            tip_mass_factor,
            bias,
            amplitude,
            frequency,
            phase,
            sensors: SensorModel {
                encoder_counts: ENCODER_COUNTS,
                strain_noise,
                seed: seed ^ index,
            },
        }
    }

    /// The disturbance torque at `t`.
    pub fn disturbance(&self, t: f64) -> [f64; 2] {
        std::array::from_fn(|j| {
            self.bias[j]
                + self.amplitude[j]
                    * (std::f64::consts::TAU * self.frequency[j] * t + self.phase[j]).sin()
        })
    }

    /// The plant of this scenario: `base` (the nominal set, or the middle rung's) with its tip
    /// mass scaled.
    pub fn plant(&self, base: &ArmParams) -> Result<ArmModel, String> {
        let mut p = base.clone();
        p.m_tip *= self.tip_mass_factor;
        ArmModel::new(&p).map_err(|e| e.to_string())
    }

    /// The geometrically exact arm of this scenario: `base` with its tip mass scaled, at the
    /// resolution of `systems/params/exact.ssv` (`model_error::EXACT_MODES` shape functions on
    /// `EXACT_NODES` nodes) with the modal damping of `base`'s ratios.
    pub fn exact_plant(&self, base: &ArmParams) -> Result<ExactModel, String> {
        let mut p = base.clone();
        p.m_tip *= self.tip_mass_factor;
        p.n_modes = crate::model_error::EXACT_MODES;
        ExactModel::new(
            &p,
            StructuralDamping::Modal,
            crate::model_error::EXACT_NODES,
        )
        .map_err(|e| e.to_string())
    }
}

/// The figures of one run that the study compares.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Outcome {
    /// The later of the two joints' settling times to the 2 % band (s); the run's length when
    /// a joint never settles.
    pub settling: f64,
    /// RMS tip deflection over the run (m).
    pub rms_w: f64,
    /// Torque total variation per second, both joints (N m/s).
    pub tv: f64,
    /// The tuning cost J of the run.
    pub cost: f64,
    /// The run ended with both joints in their band.
    pub settled: bool,
}

/// The outcome of a trace (`None` if the run failed).
pub fn outcome(trace: &[Sample], l2: f64) -> Outcome {
    let m = flexarm::closed_loop::step_metrics(trace, TARGET);
    let settled = (0..2).all(|j| m.final_error[j].abs() <= 0.02 * TARGET[j].abs());
    Outcome {
        settling: m.settling_time[0].max(m.settling_time[1]),
        rms_w: m.rms_tip,
        tv: m.torque_tv_per_s[0] + m.torque_tv_per_s[1],
        cost: crate::tuning::trace_cost(trace, l2),
        settled,
    }
}

/// Runs `c` (its torque limit set by the caller) on the sensor path against `plant` in scenario
/// `s`: the controller's estimator is built on its own nominal model and sees the plant's
/// strains with the scenario's noise and its quantised encoder angles.
pub fn run(c: &Controller, plant: &ArmModel, s: &Scenario) -> Result<Vec<Sample>, String> {
    let max_step = flexarm::arm::simulator::DEFAULT_MAX_INTERNAL_STEP;
    run_on(
        c,
        &mut AssumedModesPlant::new(plant, ArmState::at_rest(), max_step),
        s,
    )
}

/// `run` on the geometrically exact arm `plant`, from rest, within the FMU's default step
/// limits.
pub fn run_exact(c: &Controller, plant: &ExactModel, s: &Scenario) -> Result<Vec<Sample>, String> {
    run_on(
        c,
        &mut ExactPlant::new(plant, ArmState::at_rest(), StepLimits::DEFAULT),
        s,
    )
}

/// `run` on any plant.
pub fn run_on(
    c: &Controller,
    plant: &mut dyn LoopPlant,
    s: &Scenario,
) -> Result<Vec<Sample>, String> {
    let gauges = GAUGES;
    let estimator = StateEstimator::new(&c.nominal, &gauges)?;
    let measured = Measured {
        estimator: &estimator,
        thickness: gauges.thickness,
        gauge_x: gauges.gauge_x,
        sensors: s.sensors,
    };
    let timing = Timing {
        h: H,
        duration: DURATION,
        yd: TARGET,
        disturbance: &|t| s.disturbance(t),
    };
    simulate_plant(c, plant, &timing, Some(&measured))
}

/// The middle rung's parameters: set A with 6 modes and geometric stiffening (the exact arm's
/// are set A, `Scenario::exact_plant`).
pub fn truth_params() -> ArmParams {
    let mut p = ArmParams::set_a();
    p.n_modes = MAX_MODES;
    p.geometric_stiffening = true;
    p
}

#[cfg(test)]
mod tests {
    use super::*;
    use flexarm::control::ControllerParams;

    #[test]
    fn draws_cover_their_ranges_on_both_sides_and_every_scenario_is_its_own() {
        let draws: Vec<Scenario> = (0..400).map(|i| Scenario::draw(2022, i, 1.0)).collect();
        let f: Vec<f64> = draws.iter().map(|s| s.tip_mass_factor).collect();
        let (lo, hi) = f
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                (a.min(x), b.max(x))
            });
        assert!(lo < 0.83 && hi > 1.17, "tip-mass factors span [{lo}, {hi}]");
        let mean = f.iter().sum::<f64>() / f.len() as f64;
        assert!((mean - 1.0).abs() < 0.02, "mean factor {mean}");
        for j in 0..2 {
            assert!(draws.iter().any(|s| s.bias[j] < -0.015));
            assert!(draws.iter().any(|s| s.bias[j] > 0.015));
            assert!(draws.iter().any(|s| s.amplitude[j] > 0.045));
            assert!(draws.iter().any(|s| s.phase[j] > 6.0));
        }
        // distinct scenarios and distinct noise seeds within a set, none shared between sets
        for (i, a) in draws.iter().enumerate() {
            for b in &draws[i + 1..] {
                assert_ne!(a.tip_mass_factor, b.tip_mass_factor);
                assert_ne!(a.sensors.seed, b.sensors.seed);
            }
        }
        let other: Vec<f64> = (0..400)
            .map(|i| Scenario::draw(2022 + 1_000_003, i, 1.0).tip_mass_factor)
            .collect();
        assert!(f.iter().all(|x| !other.contains(x)));
    }

    #[test]
    fn the_disturbance_and_the_plant_follow_their_definitions() {
        let mut s = Scenario::draw(1, 0, 1.0);
        s.bias = [0.1, -0.2];
        s.amplitude = [0.3, 0.4];
        s.frequency = [1.0, 0.5];
        s.phase = [0.0, std::f64::consts::FRAC_PI_2];
        let d = s.disturbance(0.25);
        // 0.1 + 0.3 sin(pi / 2); -0.2 + 0.4 sin(pi / 4 + pi / 2)
        assert!((d[0] - 0.4).abs() < 1e-15, "{d:?}");
        assert!(
            (d[1] - (-0.2 + 0.4 * std::f64::consts::FRAC_1_SQRT_2)).abs() < 1e-15,
            "{d:?}"
        );
        s.tip_mass_factor = 1.15;
        let base = ArmParams::set_a();
        let plant = s.plant(&base).unwrap();
        assert_eq!(plant.params.m_tip, base.m_tip * 1.15);
        assert_eq!(plant.params.rho, base.rho);
    }

    fn trace(final_error: f64) -> Vec<Sample> {
        (0..=100)
            .map(|k| {
                let t = k as f64 * 0.01;
                let joint = |settles: f64| if t < settles { 0.0 } else { 0.5 };
                Sample {
                    t,
                    theta: [
                        joint(0.3),
                        joint(0.6) - if k == 100 { final_error } else { 0.0 },
                    ],
                    u: [
                        if t < 0.5 { 1.0 } else { 0.0 },
                        if t < 0.7 { 2.0 } else { 1.5 },
                    ],
                    w_tip: 0.01,
                    ..Default::default()
                }
            })
            .collect()
    }

    #[test]
    fn an_outcome_is_the_later_settling_the_rms_deflection_and_both_joints_torque_variation() {
        let tr = trace(0.0);
        let o = outcome(&tr, 0.5);
        // joint 2 leaves the band last at t = 0.59 (reported one sample later, as step_metrics does)
        assert!((o.settling - 0.6).abs() < 1e-12, "{o:?}");
        assert!((o.rms_w - 0.01).abs() < 1e-15);
        assert!((o.tv - 1.5).abs() < 1e-12, "{o:?}"); // 1 N m/s + 0.5 N m/s
        assert_eq!(o.cost, crate::tuning::trace_cost(&tr, 0.5));
        assert!(o.settled);
        // the 2 % band of the 0.5 rad step is 0.01 rad: just outside at the end is not settled
        assert!(outcome(&trace(0.0099), 0.5).settled);
        assert!(!outcome(&trace(0.0101), 0.5).settled);
    }

    #[test]
    fn a_scenario_run_is_the_whole_step_on_the_sensor_path() {
        let mut p = ControllerParams::paper_two_mode();
        p.torque_limit = [5.0; 2];
        let nominal = ArmModel::new(&p.nominal).unwrap();
        let c = Controller::new(p, nominal.clone());
        let s = Scenario::draw(3, 0, 5.0);
        let tr = run(&c, &s.plant(&nominal.params).unwrap(), &s).unwrap();
        assert_eq!(tr.len(), (DURATION / H).round() as usize + 1);
        let last = tr.last().unwrap();
        assert!(
            (last.theta[0] - TARGET[0]).abs() < 0.02 && (last.theta[1] - TARGET[1]).abs() < 0.02
        );
        assert!(
            tr.iter()
                .all(|x| x.u[0].abs() <= 5.0 && x.u[1].abs() <= 5.0)
        );
    }

    #[test]
    fn a_scenario_is_a_function_of_its_seed_and_index_and_stays_in_its_ranges() {
        let a = Scenario::draw(7, 3, 5.0);
        assert_eq!(a, Scenario::draw(7, 3, 5.0));
        assert_ne!(a, Scenario::draw(7, 4, 5.0));
        assert_ne!(a, Scenario::draw(8, 3, 5.0));
        for i in 0..500 {
            let s = Scenario::draw(1, i, 0.48);
            assert!((s.tip_mass_factor - 1.0).abs() <= TIP_MASS_MISMATCH);
            for j in 0..2 {
                assert!(s.bias[j].abs() <= DISTURBANCE_BIAS * 0.48);
                assert!((0.0..=DISTURBANCE_AMPLITUDE * 0.48).contains(&s.amplitude[j]));
                assert!((DISTURBANCE_HZ.0..=DISTURBANCE_HZ.1).contains(&s.frequency[j]));
            }
            assert!((0.0..=STRAIN_NOISE_MAX).contains(&s.sensors.strain_noise));
            let d = s.disturbance(0.37);
            assert!(d[0].abs() <= (DISTURBANCE_BIAS + DISTURBANCE_AMPLITUDE) * 0.48);
        }
    }
}
