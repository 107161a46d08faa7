//! The FMI layer's test model: an integrator x' = k (u - x), y = gain x, with one variable of
//! each kind an importer or a conformance suite probes (input, fixed and tunable parameters,
//! outputs, a calculated parameter, an Integer, a Boolean and a String), and its state x with
//! its derivative der(x) for Model Exchange. It knows nothing of the arm.
//!
//! This file is included twice: as this crate's model (packed by fmu-pack as the test FMU
//! `target/test-fmu/Tiny.fmu`, the engine's own tests run it) and by the slave layer's suite,
//! `crates/fmi-slave/tests/test_model.rs`, which exports it from its test binary. Its variable
//! table is written here in Rust; `crates/tiny-fmu/Tiny.xml` is the same table as a model
//! description, and `crates/tiny-fmu/tests/description.rs` checks that the two agree.

use fmi_slave::description::*;
use fmi_slave::{ContinuousModel, FmuModel, Logger, ModelResult, StepOutcome};
use serde::{Deserialize, Serialize};

#[allow(clippy::too_many_arguments)]
const fn var(
    name: &'static str,
    vr: u32,
    ty: Fmi2Type,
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
use Fmi2Type as T;
use Initial as In;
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

fn lookup(ty: Fmi2Type, vr: u32) -> Option<&'static Variable> {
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
