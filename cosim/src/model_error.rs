//! How far an assumed-modes plant is from the geometrically exact arm on one run: the torques
//! the run applied, replayed open loop (each held over its communication step, as the master
//! holds it) into the run's own plant model and into the exact model (`flexarm::arm::exact`)
//! from rest; the largest tip-deflection difference in % of the exact model's peak, the largest
//! tip-position difference, the largest joint-angle drift, and when the deflection first
//! differs by more than 1 % of its peak. Replaying the same torques isolates the model: a
//! closed-loop run on the exact plant would also change the torques.
//!
//! The exact model has the plant's parameters, its modal damping (`StructuralDamping::Modal`,
//! the same damping ratios) and the resolution of `systems/params/exact.ssv`
//! (`EXACT_MODES` shape functions on `EXACT_NODES` nodes, within 0.01 % of peak w_tip of a
//! converged solution, docs/exact-model.md).

use anyhow::{Result, bail};
use cosim_engine::{System, Value};
use flexarm::arm::exact::{ExactModel, ExactRun, StructuralDamping};
use flexarm::arm::{ArmModel, ArmParams, ArmRun, ArmState, StepLimits};

/// Shape functions of the exact model's angle field (exact.ssv's `n_modes`).
pub const EXACT_MODES: usize = 3;
/// Its grid nodes (exact.ssv's `n_nodes`).
pub const EXACT_NODES: usize = 8;
/// The deflection difference whose first crossing is reported, as a share of the peak.
pub const FIRST_CROSSING: f64 = 0.01;

/// The model's error on one run, against the exact arm.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ModelError {
    /// Peak |w_tip| of the exact model (m).
    pub peak_w_exact: f64,
    /// Largest |w_model - w_exact| over the run, as a share of `peak_w_exact`.
    pub w_error: f64,
    /// Largest distance between the two tips in the plane (m).
    pub tip_error: f64,
    /// Largest |theta_model - theta_exact| over both joints (rad).
    pub angle_drift: f64,
    /// The first time |w_model - w_exact| exceeds `FIRST_CROSSING` of the peak (s).
    pub first_crossing: Option<f64>,
}

/// The plant parameters of `component` in `system`: set A with every value its parameter files
/// give (by the plant's variable names). A value of the wrong type is an error naming it.
pub fn plant_params(system: &System, component: &str) -> Result<ArmParams> {
    let Some(c) = system.components.iter().find(|c| c.name == component) else {
        bail!("{}: no component {component}", system.origin());
    };
    let mut p = ArmParams::set_a();
    for par in &c.parameters {
        let name = par.variable.name.as_str();
        let real = || match par.value {
            Value::Real(x) => Ok(x),
            ref v => Err(anyhow::anyhow!("{component}.{name}: a Real, not {v:?}")),
        };
        match name {
            "L1" => p.l1 = real()?,
            "L2" => p.l2 = real()?,
            "J1" => p.j1 = real()?,
            "m_hub" => p.m_hub = real()?,
            "J_hub" => p.j_hub = real()?,
            "rho" => p.rho = real()?,
            "EI" => p.ei = real()?,
            "m_tip" => p.m_tip = real()?,
            "J_tip" => p.j_tip = real()?,
            "mu1" => p.mu[0] = real()?,
            "mu2" => p.mu[1] = real()?,
            "n_modes" => match par.value {
                Value::Integer(n) if n >= 1 => p.n_modes = n as usize,
                ref v => bail!("{component}.n_modes: an Integer >= 1, not {v:?}"),
            },
            "geometric_stiffening" => match par.value {
                Value::Boolean(b) => p.geometric_stiffening = b,
                ref v => bail!("{component}.geometric_stiffening: a Boolean, not {v:?}"),
            },
            _ => {
                if let Some(k) = name
                    .strip_prefix("zeta")
                    .and_then(|k| k.parse::<usize>().ok())
                    && (1..=p.zeta.len()).contains(&k)
                {
                    p.zeta[k - 1] = real()?;
                }
            }
        }
    }
    Ok(p)
}

/// Replays `torques` (the torque applied from each sample on, `h` apart) into the
/// assumed-modes model of `params` and into the exact model of the same arm, from rest, and
/// measures how far apart they are at every sample; also returns the assumed-modes model's tip
/// deflection at every sample (a caller checks it against the run it replays).
pub fn replay(params: &ArmParams, h: f64, torques: &[[f64; 2]]) -> Result<(ModelError, Vec<f64>)> {
    if torques.is_empty() || !(h > 0.0 && h.is_finite()) {
        bail!(
            "a replay needs torques and a step > 0 (got {} samples, h = {h})",
            torques.len()
        );
    }
    let arm = ArmModel::new(params).map_err(|e| anyhow::anyhow!("{e}"))?;
    let mut exact_params = params.clone();
    exact_params.n_modes = EXACT_MODES;
    let exact = ExactModel::new(&exact_params, StructuralDamping::Modal, EXACT_NODES)
        .map_err(|e| anyhow::anyhow!("the exact model: {e}"))?;
    let limits = StepLimits::DEFAULT;
    let mut a = ArmRun::new(&arm, ArmState::at_rest(), 0.1);
    let mut e = ExactRun::new(ArmState::at_rest());
    let mut dw = Vec::with_capacity(torques.len());
    let mut w_model = Vec::with_capacity(torques.len());
    let (mut peak, mut tip_error, mut angle_drift) = (0.0f64, 0.0f64, 0.0f64);
    for (k, tau) in torques.iter().enumerate() {
        let shape = exact.shape(&e.state.pos);
        let w_exact = ExactModel::tip_in_hub_frame(&shape)[1];
        let w_arm = arm.tip_deflection(&a.state.q());
        peak = peak.max(w_exact.abs());
        dw.push((w_arm - w_exact).abs());
        w_model.push(w_arm);
        let (ta, te) = (
            arm.tip_position(&a.state.pos),
            exact.tip_position(&e.state.pos, &shape),
        );
        tip_error = tip_error.max((ta[0] - te[0]).hypot(ta[1] - te[1]));
        for j in 0..2 {
            angle_drift = angle_drift.max((a.state.pos[j] - e.state.pos[j]).abs());
        }
        if k + 1 == torques.len() {
            break;
        }
        let t = k as f64 * h;
        a.step_within(&arm, *tau, h, &limits, t)
            .map_err(|err| anyhow::anyhow!("the assumed-modes replay: {err}"))?;
        e.step(&exact, *tau, h, &limits, t)
            .map_err(|err| anyhow::anyhow!("the exact replay: {err}"))?;
    }
    let w_error = if peak > 0.0 {
        dw.iter().fold(0.0f64, |m, &d| m.max(d)) / peak
    } else {
        0.0
    };
    let first_crossing = dw
        .iter()
        .position(|&d| d > FIRST_CROSSING * peak)
        .map(|k| k as f64 * h);
    let error = ModelError {
        peak_w_exact: peak,
        w_error,
        tip_error,
        angle_drift,
        first_crossing,
    };
    Ok((error, w_model))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Torques 1000 times smaller than the paper's: both models stay in the small-deflection
    /// domain, where the exact model is the assumed-modes one to the modal truncation (2 modes
    /// against 3 shape functions), so the error is small; at the paper's size it is not.
    #[test]
    fn the_error_vanishes_with_the_deflection_and_grows_with_it() {
        let p = ArmParams::set_a();
        let h = 0.002;
        let pulse = |scale: f64| -> Vec<[f64; 2]> {
            (0..500)
                .map(|k| {
                    if k < 100 {
                        [scale * 8.0, scale * 4.0]
                    } else {
                        [0.0; 2]
                    }
                })
                .collect()
        };
        let small = replay(&p, h, &pulse(1e-3)).unwrap().0;
        let large = replay(&p, h, &pulse(1.0)).unwrap().0;
        assert!(small.peak_w_exact > 0.0);
        assert!(small.w_error < 0.01, "{small:?}");
        assert!(large.w_error > 2.0 * small.w_error, "{small:?} {large:?}");
        assert!(
            large.tip_error > 100.0 * small.tip_error,
            "{small:?} {large:?}"
        );
        // nothing applied, nothing apart
        let (rest, w) = replay(&p, h, &[[0.0; 2]; 10]).unwrap();
        assert_eq!(rest, ModelError::default());
        assert_eq!(w, vec![0.0; 10]);
    }

    #[test]
    fn a_replay_without_torques_or_with_a_bad_step_is_refused() {
        let p = ArmParams::set_a();
        assert!(replay(&p, 0.002, &[]).is_err());
        let e = replay(&p, 0.0, &[[0.0; 2]]).unwrap_err().to_string();
        assert!(e.contains("h = 0"), "{e}");
        let mut bad = p.clone();
        bad.ei = -1.0;
        assert!(replay(&bad, 0.002, &[[0.0; 2]]).is_err());
    }
}
