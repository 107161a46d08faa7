//! The model's validity domain (../shared/spec/plant-model.md, "Validity domain"): the
//! assumed-modes model has centrifugal softening but no geometric stiffening, so above
//! omega_soft (K - Omega^2 Mb indefinite) it predicts a spurious instability; and it is linear
//! in the deflection, so |w(L2)| beyond `deflection_limit * L2` is outside its assumptions.
//! The monitor keeps the current ratios, latched flags, and reports each entry and exit.

use super::dynamics::{ArmModel, ArmState};
use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum ValidityLimit {
    Softening,
    Deflection,
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ValidityEvent {
    pub limit: ValidityLimit,
    /// true: the run entered the region outside the domain; false: it came back.
    pub entered: bool,
    /// The ratio (value / bound) at the event.
    pub ratio: f64,
    pub time: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ValidityMonitor {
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
    pub deflection_exceeded: bool,
    outside_softening: bool,
    outside_deflection: bool,
}

impl ValidityMonitor {
    pub fn new(model: &ArmModel, deflection_limit: f64) -> Self {
        ValidityMonitor {
            omega_soft: model.softening_rate(),
            deflection_bound: deflection_limit * model.params.l2,
            omega_ratio: 0.0,
            deflection_ratio: 0.0,
            softening_exceeded: false,
            deflection_exceeded: false,
            outside_softening: false,
            outside_deflection: false,
        }
    }

    pub fn any_exceeded(&self) -> bool {
        self.softening_exceeded || self.deflection_exceeded
    }

    /// Updates the ratios for `state`; returns the transitions (at most one per limit).
    pub fn observe(
        &mut self,
        model: &ArmModel,
        state: &ArmState,
    ) -> impl Iterator<Item = ValidityEvent> + use<> {
        self.omega_ratio = (state.vel[0] + state.vel[1]).abs() / self.omega_soft;
        self.deflection_ratio = model.tip_deflection(&state.q()).abs() / self.deflection_bound;
        let mut events = [None, None];
        let checks = [
            (
                ValidityLimit::Softening,
                self.omega_ratio,
                &mut self.outside_softening,
                &mut self.softening_exceeded,
            ),
            (
                ValidityLimit::Deflection,
                self.deflection_ratio,
                &mut self.outside_deflection,
                &mut self.deflection_exceeded,
            ),
        ];
        for (slot, (limit, ratio, outside, latched)) in events.iter_mut().zip(checks) {
            let now_outside = ratio >= 1.0;
            if now_outside != *outside {
                *outside = now_outside;
                *slot = Some(ValidityEvent {
                    limit,
                    entered: now_outside,
                    ratio,
                    time: 0.0,
                });
            }
            *latched |= now_outside;
        }
        events.into_iter().flatten()
    }
}
