//! The controller as an FMI model: maps modelDescription/IFNTSMC.xml onto `ControllerParams`,
//! `Controller` and its memory, and runs the initialisation checks of
//! docs/controller.md (alpha < alpha*, 1 < p/v < 2 with p, v odd, Z invertible at the
//! target, linearised sampled closed loop stable; Pi_B reported).
//!
//! Sampling semantics: u (and every other output) is evaluated from the inputs currently set and
//! the memory of the previous sample, so a master that sets the inputs and then reads u in the
//! same communication point adds no sample of delay. fmi2DoStep(t, h) stores s(t) and h as the
//! memory: s_dot at the next point is (s(t + h) - s(t)) / h; at the first point it is 0.

// `!(x < bound)` is deliberate throughout: a NaN must fail the check.
#![allow(clippy::neg_cmp_op_on_partial_ord)]
#![forbid(unsafe_code)]

use crate::description as md;
use flexarm::arm::{ArmModel, ArmState};
use flexarm::control::fuzzy;
use flexarm::control::law::{ControlInputs, ControlOutput, Controller, Memory};
use flexarm::control::params::{CONTROL_MODES, ControllerParams, Method, Switching};
use flexarm::control::stability::z_norm_max;
use flexarm::control::stability::{check_z, eigenvalues, linearised_closed_loop, pi_b};
use flexarm::estimator::{EstimatorMemory, EstimatorParams, StateEstimator};
use fmi_slave::{FmuModel, Logger, ModelResult, StepOutcome};
use md::vr::{boolean as b, integer as i, real as r};
use serde::{Deserialize, Serialize};

/// Figures computed at initialisation (calculated parameters).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Diagnostics {
    /// The stability bound of alpha for the nominal model.
    pub alpha_star: f64,
    /// Largest real part of the eigenvalues of Pi_B at the target.
    pub pib_max_real: f64,
    /// Spectral radius of the linearised sampled closed loop at the target.
    pub cl_spectral_radius: f64,
    /// Continuous-time equivalent of its slowest mode (1/s).
    pub cl_slowest_rate: f64,
    /// The gain of the one-sample loop through the fuzzy compensator per unit ds/de_dot.
    pub fuzzy_slope_gain: f64,
}

/// The controller as an FMI model: the law, its memory and the estimator, served by value
/// reference.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ControllerFmu {
    params: ControllerParams,
    phi: f64,
    switching_index: i32,
    lin_amplitude: f64,
    check_step: f64,
    max_internal_step: f64,
    state: ArmState,
    yd: [f64; 2],
    dyd: [f64; 2],
    ddyd: [f64; 2],
    memory: Memory,
    diagnostics: Option<Diagnostics>,
    /// 0: the state inputs; 1: the sensors through the state estimator.
    state_source: i32,
    strain: [f64; 2],
    sensing: EstimatorParams,
    estimator_memory: EstimatorMemory,
    /// The last communication step (the estimator's differentiator needs it).
    last_h: f64,
    #[serde(skip)]
    estimator: Option<StateEstimator>,
    #[serde(skip)]
    controller: Option<Controller>,
    #[serde(skip)]
    cache: Option<ControlOutput>,
}

fn odd_positive(name: &str, x: i32) -> ModelResult<()> {
    if x > 0 && x % 2 == 1 {
        Ok(())
    } else {
        Err(format!("{name} = {x} must be a positive odd integer"))
    }
}

impl ControllerFmu {
    fn build(&self) -> ModelResult<Controller> {
        let p = &self.params;
        let nominal =
            ArmModel::new(&p.nominal).map_err(|e| format!("nominal model parameter {e}"))?;
        for j in 0..2 {
            odd_positive(&format!("p{}", j + 1), p.p[j])?;
            odd_positive(&format!("v{}", j + 1), p.v[j])?;
            let ratio = p.p[j] as f64 / p.v[j] as f64;
            if p.method.uses_ntsm() && !(ratio > 1.0 && ratio < 2.0) {
                return Err(format!(
                    "p{0}/v{0} = {1}/{2} = {ratio:.4} must lie in (1, 2)",
                    j + 1,
                    p.p[j],
                    p.v[j]
                ));
            }
        }
        if nominal.n_modes() > CONTROL_MODES {
            return Err(format!(
                "n_modes = {} is more than the controller's {CONTROL_MODES} modes",
                nominal.n_modes()
            ));
        }
        let alpha_star = nominal.alpha_star();
        if !(p.alpha < alpha_star) {
            return Err(format!(
                "alpha = {} is at or beyond alpha* = {alpha_star:.6} of the nominal model ({} modes): the zero dynamics of y2 are unstable",
                p.alpha,
                nominal.n_modes()
            ));
        }
        Ok(Controller::new(p.clone(), nominal))
    }

    fn ensure_controller(&mut self) -> ModelResult<&Controller> {
        if self.controller.is_none() {
            let mut p = self.params.clone();
            p.switching = match self.switching_index {
                2 => Switching::BoundaryLayer { phi: self.phi },
                _ => Switching::Sign,
            };
            self.params = p;
            self.controller = Some(self.build()?);
        }
        Ok(self.controller.as_ref().expect("built above"))
    }

    fn invalidate(&mut self) {
        self.controller = None;
        self.estimator = None;
        self.cache = None;
        self.diagnostics = None;
    }

    fn ensure_estimator(&mut self) -> ModelResult<&StateEstimator> {
        if self.estimator.is_none() {
            let nominal = ArmModel::new(&self.params.nominal)
                .map_err(|e| format!("nominal model parameter {e}"))?;
            let e = StateEstimator::new(&nominal, &self.sensing)
                .map_err(|e| format!("state estimator (state_source = 1): {e}"))?;
            self.estimator = Some(e);
        }
        Ok(self.estimator.as_ref().expect("built above"))
    }

    /// The state the law sees, and the estimator's memory after this sample.
    fn sensed_state(&mut self) -> ModelResult<(ArmState, EstimatorMemory)> {
        if self.state_source == 0 {
            return Ok((self.state, self.estimator_memory));
        }
        let theta = [self.state.pos[0], self.state.pos[1]];
        let (strain, h, memory) = (self.strain, self.last_h, self.estimator_memory);
        Ok(self.ensure_estimator()?.estimate(theta, strain, h, &memory))
    }

    fn inputs(&mut self) -> ModelResult<ControlInputs> {
        Ok(ControlInputs {
            state: self.sensed_state()?.0,
            yd: self.yd,
            dyd: self.dyd,
            ddyd: self.ddyd,
        })
    }

    fn output(&mut self) -> ModelResult<ControlOutput> {
        if let Some(out) = self.cache {
            return Ok(out);
        }
        let inputs = self.inputs()?;
        let memory = self.memory;
        let out = self.ensure_controller()?.evaluate(&inputs, &memory);
        self.cache = Some(out);
        Ok(out)
    }

    /// The initialisation checks; errors carry the computed value.
    fn diagnose(&mut self) -> ModelResult<Diagnostics> {
        if let Some(d) = self.diagnostics {
            return Ok(d);
        }
        let (target, h, amp, hi) = (
            self.yd,
            self.check_step,
            self.lin_amplitude,
            self.max_internal_step,
        );
        let c = self.ensure_controller()?.clone();
        check_z(&c, target)?;
        let pib_max_real = eigenvalues(&pi_b(&c, target[1]))
            .iter()
            .map(|l| l.re)
            .fold(f64::NEG_INFINITY, f64::max);
        let lin = linearised_closed_loop(&c, target, h, hi, amp)?;
        if !(lin.spectral_radius < 1.0) {
            return Err(format!(
                "the linearised sampled closed loop (nominal plant + {} law, h = {h} s) is unstable at the target y_d = ({}, {}): spectral radius {:.6} (slowest rate {:.4} 1/s); Pi_B max real part {pib_max_real:.4} 1/s",
                c.params.method.name(),
                target[0],
                target[1],
                lin.spectral_radius,
                lin.slowest_rate
            ));
        }
        let fuzzy_slope_gain = if c.params.method.uses_fuzzy() {
            2.0 * z_norm_max(&c)
                * fuzzy::max_slope_in_s_dot(&c.params.fuzzy, c.params.method == Method::Ifntsmc)
        } else {
            0.0
        };
        let d = Diagnostics {
            alpha_star: c.nominal.alpha_star(),
            pib_max_real,
            cl_spectral_radius: lin.spectral_radius,
            cl_slowest_rate: lin.slowest_rate,
            fuzzy_slope_gain,
        };
        self.diagnostics = Some(d);
        Ok(d)
    }
}

impl FmuModel for ControllerFmu {
    const DESCRIPTION: fmi_slave::ModelDescription = md::DESCRIPTION;

    fn new() -> Self {
        ControllerFmu {
            params: ControllerParams::paper_two_mode(),
            phi: 0.05,
            switching_index: 1,
            lin_amplitude: 1e-4,
            check_step: 0.002,
            max_internal_step: flexarm::arm::simulator::DEFAULT_MAX_INTERNAL_STEP,
            state: ArmState::at_rest(),
            yd: [0.0; 2],
            dyd: [0.0; 2],
            ddyd: [0.0; 2],
            memory: Memory::default(),
            diagnostics: None,
            state_source: 0,
            strain: [0.0; 2],
            sensing: EstimatorParams {
                thickness: 0.0015,
                gauge_x: [0.02, 0.25],
                cutoff_hz: 50.0,
            },
            estimator_memory: EstimatorMemory::default(),
            last_h: 0.0,
            estimator: None,
            controller: None,
            cache: None,
        }
    }

    fn set_real(&mut self, vr: u32, x: f64) -> ModelResult<()> {
        self.cache = None;
        let inputs = [(r::THETA1, 0), (r::THETA2, 1), (r::Q1, 2), (r::Q2, 3)];
        if let Some(&(_, k)) = inputs.iter().find(|(v, _)| *v == vr) {
            self.state.pos[k] = x;
            return Ok(());
        }
        match vr {
            r::STRAIN1 => self.strain[0] = x,
            r::STRAIN2 => self.strain[1] = x,
            r::THICKNESS => {
                self.sensing.thickness = x;
                self.invalidate();
            }
            r::GAUGE1_X => {
                self.sensing.gauge_x[0] = x;
                self.invalidate();
            }
            r::GAUGE2_X => {
                self.sensing.gauge_x[1] = x;
                self.invalidate();
            }
            r::CUTOFF_HZ => {
                self.sensing.cutoff_hz = x;
                self.invalidate();
            }
            r::DTHETA1 => self.state.vel[0] = x,
            r::DTHETA2 => self.state.vel[1] = x,
            r::DQ1 => self.state.vel[2] = x,
            r::DQ2 => self.state.vel[3] = x,
            r::YD1 => self.yd[0] = x,
            r::YD2 => self.yd[1] = x,
            r::DYD1 => self.dyd[0] = x,
            r::DYD2 => self.dyd[1] = x,
            r::DDYD1 => self.ddyd[0] = x,
            r::DDYD2 => self.ddyd[1] = x,
            _ => {
                let p = &mut self.params;
                if let Some(set) = real_name(vr).and_then(|name| p.nominal.set_real(name, x)) {
                    set?;
                    self.invalidate();
                    return Ok(());
                }
                match vr {
                    r::ALPHA => p.alpha = x,
                    r::BETA1 => p.beta[0] = x,
                    r::BETA2 => p.beta[1] = x,
                    r::KS1 => p.ks[0] = x,
                    r::KS2 => p.ks[1] = x,
                    r::EPS => p.eps = x,
                    r::C1 => p.c[0] = x,
                    r::C2 => p.c[1] = x,
                    r::KQ11 => p.kq[(0, 0)] = x,
                    r::KQ12 => p.kq[(0, 1)] = x,
                    r::KQ21 => p.kq[(1, 0)] = x,
                    r::KQ22 => p.kq[(1, 1)] = x,
                    r::KQD11 => p.kqd[(0, 0)] = x,
                    r::KQD12 => p.kqd[(0, 1)] = x,
                    r::KQD21 => p.kqd[(1, 0)] = x,
                    r::KQD22 => p.kqd[(1, 1)] = x,
                    r::FZ_DS => p.fuzzy.d_s = positive("fz_Ds", x)?,
                    r::FZ_DSD => p.fuzzy.d_sd = positive("fz_Dsd", x)?,
                    r::FZ_Y => p.fuzzy.y = x,
                    r::VU_TAU => {
                        if !(x > 0.0 && x < 1.0) {
                            return Err(format!("vu_tau must lie in (0, 1), got {x}"));
                        }
                        p.fuzzy.tau = x
                    }
                    r::VU_XI => p.fuzzy.xi = positive("vu_xi", x)?,
                    r::PHI => self.phi = positive("phi", x)?,
                    r::TORQUE_LIMIT1 => p.torque_limit[0] = positive("torque_limit1", x)?,
                    r::TORQUE_LIMIT2 => p.torque_limit[1] = positive("torque_limit2", x)?,
                    r::LIN_AMPLITUDE => self.lin_amplitude = positive("lin_amplitude", x)?,
                    r::CHECK_STEP => self.check_step = positive("check_step", x)?,
                    r::MAX_INTERNAL_STEP => {
                        self.max_internal_step = positive("max_internal_step", x)?
                    }
                    _ => return Err(format!("value reference {vr} is not settable")),
                }
                self.invalidate();
            }
        }
        Ok(())
    }

    fn get_real(&mut self, vr: u32) -> ModelResult<f64> {
        let p = &self.params;
        let n = &p.nominal;
        let direct = match vr {
            r::STRAIN1 => Some(self.strain[0]),
            r::STRAIN2 => Some(self.strain[1]),
            r::THICKNESS => Some(self.sensing.thickness),
            r::GAUGE1_X => Some(self.sensing.gauge_x[0]),
            r::GAUGE2_X => Some(self.sensing.gauge_x[1]),
            r::CUTOFF_HZ => Some(self.sensing.cutoff_hz),
            r::THETA1 => Some(self.state.pos[0]),
            r::THETA2 => Some(self.state.pos[1]),
            r::Q1 => Some(self.state.pos[2]),
            r::Q2 => Some(self.state.pos[3]),
            r::DTHETA1 => Some(self.state.vel[0]),
            r::DTHETA2 => Some(self.state.vel[1]),
            r::DQ1 => Some(self.state.vel[2]),
            r::DQ2 => Some(self.state.vel[3]),
            r::YD1 => Some(self.yd[0]),
            r::YD2 => Some(self.yd[1]),
            r::DYD1 => Some(self.dyd[0]),
            r::DYD2 => Some(self.dyd[1]),
            r::DDYD1 => Some(self.ddyd[0]),
            r::DDYD2 => Some(self.ddyd[1]),
            r::ALPHA => Some(p.alpha),
            r::BETA1 => Some(p.beta[0]),
            r::BETA2 => Some(p.beta[1]),
            r::KS1 => Some(p.ks[0]),
            r::KS2 => Some(p.ks[1]),
            r::EPS => Some(p.eps),
            r::C1 => Some(p.c[0]),
            r::C2 => Some(p.c[1]),
            r::KQ11 => Some(p.kq[(0, 0)]),
            r::KQ12 => Some(p.kq[(0, 1)]),
            r::KQ21 => Some(p.kq[(1, 0)]),
            r::KQ22 => Some(p.kq[(1, 1)]),
            r::KQD11 => Some(p.kqd[(0, 0)]),
            r::KQD12 => Some(p.kqd[(0, 1)]),
            r::KQD21 => Some(p.kqd[(1, 0)]),
            r::KQD22 => Some(p.kqd[(1, 1)]),
            r::FZ_DS => Some(p.fuzzy.d_s),
            r::FZ_DSD => Some(p.fuzzy.d_sd),
            r::FZ_Y => Some(p.fuzzy.y),
            r::VU_TAU => Some(p.fuzzy.tau),
            r::VU_XI => Some(p.fuzzy.xi),
            r::PHI => Some(self.phi),
            r::TORQUE_LIMIT1 => Some(p.torque_limit[0]),
            r::TORQUE_LIMIT2 => Some(p.torque_limit[1]),
            r::LIN_AMPLITUDE => Some(self.lin_amplitude),
            r::CHECK_STEP => Some(self.check_step),
            r::MAX_INTERNAL_STEP => Some(self.max_internal_step),
            _ => real_name(vr).and_then(|name| n.real(name)),
        };
        if let Some(v) = direct {
            return Ok(v);
        }
        let diag = |s: &mut Self| s.diagnose();
        Ok(match vr {
            r::ALPHA_STAR => diag(self)?.alpha_star,
            r::PIB_MAX_REAL => diag(self)?.pib_max_real,
            r::CL_SPECTRAL_RADIUS => diag(self)?.cl_spectral_radius,
            r::CL_SLOWEST_RATE => diag(self)?.cl_slowest_rate,
            r::FUZZY_SLOPE_GAIN => diag(self)?.fuzzy_slope_gain,
            _ => {
                let o = self.output()?;
                match vr {
                    r::U1 => o.u[0],
                    r::U2 => o.u[1],
                    r::S1 => o.s[0],
                    r::S2 => o.s[1],
                    r::UM1 => o.u_m[0],
                    r::UM2 => o.u_m[1],
                    r::Y1 => o.y[0],
                    r::Y2 => o.y[1],
                    r::SDOT1 => o.s_dot[0],
                    r::SDOT2 => o.s_dot[1],
                    r::UEX1 => o.u_ex[0],
                    r::UEX2 => o.u_ex[1],
                    r::UIN1 => o.u_in[0],
                    r::UIN2 => o.u_in[1],
                    _ => return Err(format!("value reference {vr} has no getter")),
                }
            }
        })
    }

    fn set_integer(&mut self, vr: u32, x: i32) -> ModelResult<()> {
        let p = &mut self.params;
        match vr {
            i::N_MODES => {
                p.nominal.n_modes =
                    usize::try_from(x).map_err(|_| format!("n_modes must be 1 or 2, got {x}"))?
            }
            i::P1 => p.p[0] = x,
            i::P2 => p.p[1] = x,
            i::V1 => p.v[0] = x,
            i::V2 => p.v[1] = x,
            i::METHOD => {
                p.method = Method::from_index(x).ok_or_else(|| format!("method {x} is not 1..4"))?
            }
            i::SWITCHING => self.switching_index = x,
            i::STATE_SOURCE => self.state_source = x,
            _ => return Err(format!("value reference {vr} is not settable")),
        }
        self.invalidate();
        Ok(())
    }

    fn get_integer(&mut self, vr: u32) -> ModelResult<i32> {
        let p = &self.params;
        Ok(match vr {
            i::N_MODES => p.nominal.n_modes as i32,
            i::P1 => p.p[0],
            i::P2 => p.p[1],
            i::V1 => p.v[0],
            i::V2 => p.v[1],
            i::METHOD => p.method as i32,
            i::SWITCHING => self.switching_index,
            i::STATE_SOURCE => self.state_source,
            _ => return Err(format!("value reference {vr} has no getter")),
        })
    }

    fn get_boolean(&mut self, vr: u32) -> ModelResult<bool> {
        match vr {
            b::LAW_INVALID => Ok(self.output()?.invalid),
            _ => Err(format!("value reference {vr} has no getter")),
        }
    }

    fn enter_initialization(&mut self, _start_time: f64, _log: &Logger) -> ModelResult<()> {
        self.ensure_controller()?;
        if self.state_source == 1 {
            self.ensure_estimator()?;
        }
        Ok(())
    }

    fn exit_initialization(&mut self, log: &Logger) -> ModelResult<()> {
        let d = self.diagnose()?;
        log.log(
            fmi_slave::logger::Level::Ok,
            fmi_slave::logger::CATEGORY_CALLS,
            &format!(
                "initialised {}: alpha* = {:.4}, Pi_B max Re = {:.4} 1/s, closed-loop spectral radius {:.6} (slowest {:.4} 1/s), fuzzy loop gain bound {:.3}",
                self.params.method.name(),
                d.alpha_star,
                d.pib_max_real,
                d.cl_spectral_radius,
                d.cl_slowest_rate,
                d.fuzzy_slope_gain
            ),
        );
        Ok(())
    }

    fn do_step(&mut self, _t: f64, h: f64, log: &Logger) -> ModelResult<StepOutcome> {
        let out = self.output()?;
        self.estimator_memory = self.sensed_state()?.1;
        self.last_h = h;
        self.memory = Controller::commit(&out, h);
        self.cache = None;
        if out.invalid {
            log.warning(
                fmi_slave::logger::CATEGORY_WARNING,
                "the unsaturated torque was not finite; u was set to 0",
            );
            return Ok(StepOutcome::Warning);
        }
        Ok(StepOutcome::Ok)
    }

    fn restored(&mut self) -> ModelResult<()> {
        // Rebuilt on demand (ensure_controller), so a state taken with a pending parameter
        // that initialisation would refuse restores as it does through fmi2SetFMUstate.
        self.controller = None;
        self.estimator = None;
        self.cache = None;
        Ok(())
    }
}

/// The name of Real parameter `vr` (the arm's parameters are set and read by name, through
/// `ArmParams`, the one setter both FMUs share). None for any other variable, found by the
/// generated table's match alone: the getter asks for every output it serves.
fn real_name(vr: u32) -> Option<&'static str> {
    md::DESCRIPTION
        .variable(fmi_slave::description::Fmi2Type::Real, vr)
        .filter(|v| v.causality == fmi_slave::description::Causality::Parameter)
        .map(|v| v.name)
}

fn positive(name: &str, x: f64) -> ModelResult<f64> {
    if x > 0.0 {
        Ok(x)
    } else {
        Err(format!("{name} must be > 0, got {x}"))
    }
}
