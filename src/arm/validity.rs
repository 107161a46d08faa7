//! The model's validity domain (docs/model.md, "Validity domain"): the
//! assumed-modes model has centrifugal softening but no geometric stiffening, so above
//! omega_soft (K - Omega^2 Mb indefinite) it predicts a spurious instability; and it is linear
//! in the deflection, so |w(L2)| beyond `deflection_limit * L2` is outside its assumptions.
//! The monitor keeps the current ratios, latched flags and per-limit statistics (time spent
//! outside, peak ratio, number of episodes). An episode starts when a limit is crossed and
//! ends only after the run has stayed inside for `hold_time` seconds, so an oscillation that
//! grazes a bound twice per period is one episode, reported once, not a flood.

use super::dynamics::{ArmModel, ArmState};
use serde::{Deserialize, Serialize};

/// The two limits of the model's validity domain.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum ValidityLimit {
    /// Centrifugal softening: the link-2 rate at which K - Omega^2 Mb stops being positive
    /// definite.
    Softening,
    /// Deflection beyond the small-deflection bound.
    Deflection,
}

/// A crossing of a limit.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ValidityEvent {
    /// Which limit.
    pub limit: ValidityLimit,
    /// true: the run entered the region outside the domain; false: it came back.
    pub entered: bool,
    /// The ratio (value / bound) at the event.
    pub ratio: f64,
    /// When (s).
    pub time: f64,
}

/// Default of `hold_time` (s): long against the arm's slowest vibration period (0.46 s for set A).
pub const DEFAULT_HOLD_TIME: f64 = 0.5;

/// What the monitor has seen of one limit over a run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct LimitStats {
    /// Reported episodes (entries separated by at least `hold_time` inside).
    pub episodes: u32,
    /// Total time outside the domain (s).
    pub time_outside: f64,
    /// Largest ratio value / bound seen.
    pub peak_ratio: f64,
    /// Inside an episode (crossed and not yet `hold_time` back inside).
    in_episode: bool,
    /// Time back inside since the last crossing, while in an episode (s).
    inside_for: f64,
}

/// Watches a run against the validity domain: the ratios now, latched flags, episodes per limit.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ValidityMonitor {
    /// How long a run must stay inside before a new crossing counts as a new episode (s).
    pub hold_time: f64,
    /// Statistics of the softening and the deflection limit.
    pub stats: [LimitStats; 2],
    /// omega_soft (rad/s).
    pub omega_soft: f64,
    /// Absolute deflection bound (m).
    pub deflection_bound: f64,
    /// |Omega| / omega_soft now.
    pub omega_ratio: f64,
    /// |w(L2)| / deflection_bound now.
    pub deflection_ratio: f64,
    /// Latched: the run has been outside the domain at some sub-step.
    pub softening_exceeded: bool,
    /// Latched: the deflection bound has been exceeded at some sub-step.
    pub deflection_exceeded: bool,
}

impl ValidityMonitor {
    /// A monitor for `model` with the deflection bound `deflection_limit` times L2.
    pub fn new(model: &ArmModel, deflection_limit: f64) -> Self {
        ValidityMonitor {
            hold_time: DEFAULT_HOLD_TIME,
            stats: [LimitStats::default(); 2],
            omega_soft: model.softening_rate(),
            deflection_bound: deflection_limit * model.params.l2,
            omega_ratio: 0.0,
            deflection_ratio: 0.0,
            softening_exceeded: false,
            deflection_exceeded: false,
        }
    }

    /// Whether either limit has been exceeded.
    pub fn any_exceeded(&self) -> bool {
        self.softening_exceeded || self.deflection_exceeded
    }

    /// Updates the ratios for `state`, reached after `dt` seconds (0 for the initial state);
    /// returns the episode starts and ends (at most one event per limit).
    pub fn observe(
        &mut self,
        model: &ArmModel,
        state: &ArmState,
        dt: f64,
    ) -> impl Iterator<Item = ValidityEvent> + use<> {
        let omega = state.vel[0] + state.vel[1];
        self.observe_values(omega, model.tip_deflection(&state.q()), dt)
    }

    /// [`observe`](Self::observe) with the link-2 rate `omega` and the tip deflection `w_tip`
    /// given: for a plant whose tip deflection is not the assumed-modes one (the exact arm).
    pub fn observe_values(
        &mut self,
        omega: f64,
        w_tip: f64,
        dt: f64,
    ) -> impl Iterator<Item = ValidityEvent> + use<> {
        self.omega_ratio = omega.abs() / self.omega_soft;
        self.deflection_ratio = w_tip.abs() / self.deflection_bound;
        let mut events = [None, None];
        let hold = self.hold_time;
        let [soft, defl] = &mut self.stats;
        let checks = [
            (
                ValidityLimit::Softening,
                self.omega_ratio,
                soft,
                &mut self.softening_exceeded,
            ),
            (
                ValidityLimit::Deflection,
                self.deflection_ratio,
                defl,
                &mut self.deflection_exceeded,
            ),
        ];
        for (slot, (limit, ratio, stats, latched)) in events.iter_mut().zip(checks) {
            let outside = ratio >= 1.0;
            stats.peak_ratio = stats.peak_ratio.max(ratio);
            let event = |entered| {
                Some(ValidityEvent {
                    limit,
                    entered,
                    ratio,
                    time: 0.0,
                })
            };
            if outside {
                stats.time_outside += dt;
                stats.inside_for = 0.0;
                if !stats.in_episode {
                    stats.in_episode = true;
                    stats.episodes += 1;
                    *slot = event(true);
                }
            } else if stats.in_episode {
                stats.inside_for += dt;
                if stats.inside_for >= hold {
                    stats.in_episode = false;
                    *slot = event(false);
                }
            }
            *latched |= outside;
        }
        events.into_iter().flatten()
    }
}
