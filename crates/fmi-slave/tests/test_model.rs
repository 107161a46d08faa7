//! A tiny model for the layer's own tests: an integrator x' = k (u - x), y = gain x, with one
//! variable of each kind the suite probes (input, fixed and tunable parameters, outputs, a
//! calculated parameter, an Integer, a Boolean and a String), and its state x with its
//! derivative der(x) for Model Exchange; the FMI 2.0 Co-Simulation, FMI 2.0 Model Exchange and
//! FMI 3.0 suites run against it. Knowing nothing of the arm, it shows the layer alone is
//! conformant.

use fmi_slave::description::*;
use fmi_slave::{ContinuousModel, FmuModel, Logger, ModelResult, StepOutcome};
use serde::{Deserialize, Serialize};

#[allow(clippy::too_many_arguments)]
const fn var(
    name: &'static str,
    vr: u32,
    ty: VarType,
    causality: Causality,
    variability: Variability,
    initial: Initial,
    start: Start,
    min: Option<f64>,
    max: Option<f64>,
) -> Variable {
    Variable {
        name,
        vr,
        ty,
        causality,
        variability,
        initial,
        start,
        min,
        max,
        description: "",
    }
}

use Causality as C;
use Initial as In;
use VarType as T;
use Variability as V;

const VARS: &[Variable] = &[
    var(
        "u",
        0,
        T::Real,
        C::Input,
        V::Continuous,
        In::Exact,
        Start::Real(0.0),
        Some(-100.0),
        Some(100.0),
    ),
    var(
        "k",
        1,
        T::Real,
        C::Parameter,
        V::Fixed,
        In::Exact,
        Start::Real(2.0),
        Some(0.0),
        None,
    ),
    var(
        "gain",
        2,
        T::Real,
        C::Parameter,
        V::Tunable,
        In::Exact,
        Start::Real(1.0),
        None,
        None,
    ),
    var(
        "x",
        3,
        T::Real,
        C::Output,
        V::Continuous,
        In::Calculated,
        Start::None,
        None,
        None,
    ),
    var(
        "y",
        4,
        T::Real,
        C::Output,
        V::Continuous,
        In::Calculated,
        Start::None,
        None,
        None,
    ),
    var(
        "tau",
        5,
        T::Real,
        C::CalculatedParameter,
        V::Fixed,
        In::Calculated,
        Start::None,
        None,
        None,
    ),
    var(
        "order",
        0,
        T::Integer,
        C::Parameter,
        V::Fixed,
        In::Exact,
        Start::Integer(1),
        Some(1.0),
        Some(3.0),
    ),
    var(
        "positive",
        0,
        T::Boolean,
        C::Output,
        V::Discrete,
        In::Calculated,
        Start::None,
        None,
        None,
    ),
    var(
        "label",
        0,
        T::String,
        C::Parameter,
        V::Fixed,
        In::Exact,
        Start::String("tiny"),
        None,
        None,
    ),
    var(
        "der(x)",
        6,
        T::Real,
        C::Local,
        V::Continuous,
        In::Calculated,
        Start::None,
        None,
        None,
    ),
];

fn lookup(ty: VarType, vr: u32) -> Option<&'static Variable> {
    VARS.iter().find(|v| v.ty == ty && v.vr == vr)
}

#[derive(Clone, Serialize, Deserialize)]
pub struct Tiny {
    u: f64,
    k: f64,
    gain: f64,
    x: f64,
    order: i32,
    label: String,
}

impl FmuModel for Tiny {
    const DESCRIPTION: ModelDescription = ModelDescription {
        guid: "{tiny-test-model}",
        model_name: "Tiny",
        model_identifier: "Tiny",
        can_get_and_set_fmu_state: true,
        log_categories: &["logStatusError", "logStatusWarning", "logCalls"],
        variables: VARS,
        outputs: &[
            Unknown {
                index: 4,
                dependencies: Some(&[]),
            },
            Unknown {
                index: 5,
                dependencies: Some(&[]),
            },
            Unknown {
                index: 8,
                dependencies: Some(&[]),
            },
        ],
        initial_unknowns: &[],
        continuous_states: &[ContinuousState {
            state: 3,
            derivative: 6,
        }],
        model_exchange: true,
        lookup,
    };
    fn new() -> Self {
        Tiny {
            u: 0.0,
            k: 0.0,
            gain: 0.0,
            x: 0.0,
            order: 0,
            label: String::new(),
        }
    }
    fn get_real(&mut self, vr: u32) -> ModelResult<f64> {
        Ok(match vr {
            0 => self.u,
            1 => self.k,
            2 => self.gain,
            3 => self.x,
            4 => self.gain * self.x,
            5 => 1.0 / self.k,
            6 => self.k * (self.u - self.x),
            _ => return Err(format!("no Real {vr}")),
        })
    }
    fn set_real(&mut self, vr: u32, value: f64) -> ModelResult<()> {
        match vr {
            0 => self.u = value,
            1 => self.k = value,
            2 => self.gain = value,
            _ => return Err(format!("Real {vr} is not settable")),
        }
        Ok(())
    }
    fn get_integer(&mut self, _vr: u32) -> ModelResult<i32> {
        Ok(self.order)
    }
    fn set_integer(&mut self, _vr: u32, value: i32) -> ModelResult<()> {
        self.order = value;
        Ok(())
    }
    fn get_boolean(&mut self, _vr: u32) -> ModelResult<bool> {
        Ok(self.x > 0.0)
    }
    fn get_string(&mut self, _vr: u32) -> ModelResult<String> {
        Ok(self.label.clone())
    }
    fn set_string(&mut self, _vr: u32, value: &str) -> ModelResult<()> {
        self.label = value.to_string();
        Ok(())
    }
    fn enter_initialization(&mut self, _t: f64, _log: &Logger) -> ModelResult<()> {
        Ok(())
    }
    fn exit_initialization(&mut self, _log: &Logger) -> ModelResult<()> {
        Ok(())
    }
    fn do_step(&mut self, _t: f64, h: f64, _log: &Logger) -> ModelResult<StepOutcome> {
        // exact solution over the step with u held
        self.x = self.u + (self.x - self.u) * (-self.k * h).exp();
        Ok(StepOutcome::Ok)
    }
}

/// Model Exchange: the state x, its derivative k (u - x); the nominal of x is k, so that a k of
/// 0 (its minimum) shows the layer refusing a nominal that is not > 0.
impl ContinuousModel for Tiny {
    fn continuous_states(&mut self, x: &mut [f64]) -> ModelResult<()> {
        x[0] = self.x;
        Ok(())
    }
    fn set_continuous_states(&mut self, x: &[f64]) -> ModelResult<()> {
        self.x = x[0];
        Ok(())
    }
    fn derivatives(&mut self, dx: &mut [f64]) -> ModelResult<()> {
        dx[0] = self.k * (self.u - self.x);
        Ok(())
    }
    fn nominals(&mut self, nominals: &mut [f64]) -> ModelResult<()> {
        nominals[0] = self.k;
        Ok(())
    }
    fn completed_integrator_step(&mut self, _t: f64, _log: &Logger) -> ModelResult<StepOutcome> {
        Ok(StepOutcome::Ok)
    }
}

fmi_slave::export_fmi2!(Tiny);
fmi_slave::export_fmi2_me!(Tiny);
fmi_slave::export_fmi3!(Tiny);

fn target() -> fmi_slave::conformance::suite::Target {
    fmi_slave::conformance::suite::Target::new(fmi_slave::fmi2_api!(self), Tiny::DESCRIPTION, 0.01)
}

fmi_slave::conformance_tests!(target());

/// The FMI 3.0 suite against the same model (module documentation).
mod fmi3 {
    use super::*;

    fn target() -> fmi_slave::conformance::fmi3::Target3 {
        fmi_slave::conformance::fmi3::Target3::new(
            fmi_slave::fmi3_api!(crate),
            fmi_slave::fmi2_api!(crate),
            Tiny::DESCRIPTION,
            0.01,
        )
    }

    fmi_slave::conformance3_tests!(target());
}

/// The Model Exchange suite against the same model.
mod model_exchange {
    use super::*;

    fn target() -> fmi_slave::conformance::model_exchange::MeTarget {
        fmi_slave::conformance::model_exchange::MeTarget {
            api: fmi_slave::fmi2_api!(crate),
            me: fmi_slave::fmi2_me_api!(crate),
            description: Tiny::DESCRIPTION,
        }
    }

    fmi_slave::model_exchange_tests!(target());

    /// A nominal the model gives that is not finite and > 0 is an error naming the state's
    /// index; the least positive double is a nominal.
    #[test]
    fn a_nominal_that_is_not_positive_is_an_error() {
        for (k, ok) in [(0.0, false), (5e-324, true), (2.0, true)] {
            let m = target().slave("nominals");
            assert_eq!(m.s.set_real(1, k), 0);
            match m.nominals() {
                Ok(n) => assert!(ok && n == [k], "k = {k}: {n:?}"),
                Err(st) => {
                    assert!(!ok, "k = {k}");
                    fmi_slave::conformance::assert_error_logged(
                        &m.s,
                        st,
                        &[
                            "fmi2GetNominalsOfContinuousStates",
                            "nominal of state 0 is 0",
                        ],
                    );
                }
            }
        }
    }
}

#[test]
fn strings_round_trip_through_the_c_abi() {
    let s = target().slave("strings");
    let v = [0u32];
    let value = [c"a # label".as_ptr()];
    // SAFETY: s.c is live; one vr and one string.
    let st = unsafe { (s.api.set_string)(s.c, v.as_ptr(), 1, value.as_ptr()) };
    assert_eq!(st, 0);
    s.initialize();
    let mut out = [std::ptr::null()];
    // SAFETY: as above; the FMU keeps the string alive until the next call.
    let st = unsafe { (s.api.get_string)(s.c, v.as_ptr(), 1, out.as_mut_ptr()) };
    assert_eq!(st, 0);
    // SAFETY: a NUL-terminated string from the FMU, read before the next call.
    let got = unsafe { std::ffi::CStr::from_ptr(out[0]) };
    assert_eq!(got.to_str().unwrap(), "a # label");
}

#[test]
fn a_non_finite_output_is_an_error_naming_the_variable_not_ok_with_nan() {
    let s = target().slave("overflow");
    s.initialize();
    assert_eq!(s.set_real(0, 100.0), 0); // u
    assert_eq!(s.set_real(2, 1e308), 0); // gain (tunable, unbounded)
    assert_eq!(s.do_step(0.0, 1.0), 0);
    let st = s.get_real(4).unwrap_err(); // y = gain * x = inf
    fmi_slave::conformance::assert_error_logged(&s, st, &["fmi2GetReal", "(y)", "non-finite"]);
}

/// The end of a step, t + h, must be finite, and only that is checked: on a clock at 1e200 a
/// step of 1e200 ends at 2e200 and is taken (this model integrates any step length exactly),
/// while on a clock at 1e308 a step of 1e308 would end past the largest double and is refused
/// with a message naming both numbers, before the model or the clock sees it.
#[test]
fn a_step_is_refused_exactly_when_its_end_overflows() {
    let s = target().slave("huge-finite");
    assert_eq!(s.setup(1e200), 0);
    assert_eq!(s.enter_init(), 0);
    assert_eq!(s.exit_init(), 0);
    assert_eq!(s.do_step(1e200, 1e200), 0, "{}", s.log.dump());
    assert_eq!(
        s.do_step(2e200, 0.01),
        0,
        "the clock is at 2e200: {}",
        s.log.dump()
    );

    let s = target().slave("overflowing");
    assert_eq!(s.setup(1e308), 0);
    assert_eq!(s.enter_init(), 0);
    assert_eq!(s.exit_init(), 0);
    let st = s.do_step(1e308, 1e308);
    fmi_slave::conformance::assert_error_logged(
        &s,
        st,
        &[
            "fmi2DoStep",
            "currentCommunicationPoint 100000000",
            "is not finite",
        ],
    );
}
