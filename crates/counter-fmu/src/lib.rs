//! Counter.fmu: a test FMU that ends the simulation at a set time, for importers' tests of
//! that path (the co-simulation engine's, fmpy's). It counts whole periods, `counter =
//! floor(t / period)` and `level = counter` as a Real, and at the first step that reaches
//! `end_time` it says the simulation is over (`StepOutcome::Terminate`): FMI 2.0 fmi2DoStep
//! returns fmi2Discard with the status fmi2Terminated true and fmi2LastSuccessfulTime the step's
//! end, FMI 3.0 fmi3DoStep sets terminateSimulation. Like Reference-FMUs' Stair, which ends at
//! t = 9 with counter 10.
//!
//! `cargo run --release -p fmu-pack` writes `target/test-fmu/Counter.fmu` (FMI 2.0
//! Co-Simulation) and `target/test-fmu3/Counter.fmu` (FMI 3.0) from
//! `crates/counter-fmu/Counter.xml`; `tests/description.rs` checks the file against the table
//! below.

#![deny(missing_docs)]

use fmi_slave::description::*;
use fmi_slave::{FmuModel, Logger, ModelResult, StepOutcome};
use serde::{Deserialize, Serialize};

/// Value references (Reals: period, end_time, level; Integers: counter).
mod vr {
    pub const PERIOD: u32 = 0;
    pub const END_TIME: u32 = 1;
    pub const LEVEL: u32 = 2;
    pub const COUNTER: u32 = 0;
}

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
    description: &'static str,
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
        max: None,
        description,
    }
}

const VARS: &[Variable] = &[
    var(
        "period",
        vr::PERIOD,
        Fmi2Type::Real,
        Causality::Parameter,
        Variability::Fixed,
        Initial::Exact,
        Start::Real(1.0),
        Some(1e-6),
        "the counted period",
    ),
    var(
        "end_time",
        vr::END_TIME,
        Fmi2Type::Real,
        Causality::Parameter,
        Variability::Fixed,
        Initial::Exact,
        Start::Real(9.0),
        None,
        "the time at which the FMU ends the simulation",
    ),
    var(
        "counter",
        vr::COUNTER,
        Fmi2Type::Integer,
        Causality::Output,
        Variability::Discrete,
        Initial::Calculated,
        Start::None,
        None,
        "whole periods since t = 0",
    ),
    var(
        "level",
        vr::LEVEL,
        Fmi2Type::Real,
        Causality::Output,
        Variability::Discrete,
        Initial::Calculated,
        Start::None,
        None,
        "the counter as a Real",
    ),
];

fn lookup(ty: Fmi2Type, vr: u32) -> Option<&'static Variable> {
    VARS.iter().find(|v| v.ty == ty && v.vr == vr)
}

/// The model: its parameters and the time it has reached.
#[derive(Clone, Serialize, Deserialize)]
pub struct Counter {
    period: f64,
    end_time: f64,
    time: f64,
}

impl Counter {
    /// Whole periods at the time reached (a part in 10^9 of a period short counts as whole).
    fn count(&self) -> i32 {
        (self.time / self.period + 1e-9).floor() as i32
    }
}

impl FmuModel for Counter {
    const DESCRIPTION: ModelDescription = ModelDescription {
        guid: "{counter-test-model}",
        model_name: "Counter",
        model_identifier: "Counter",
        can_get_and_set_fmu_state: true,
        log_categories: &["logStatusError", "logStatusWarning", "logCalls"],
        variables: VARS,
        outputs: &[
            Unknown {
                index: 3,
                dependencies: Some(&[]),
            },
            Unknown {
                index: 4,
                dependencies: Some(&[]),
            },
        ],
        initial_unknowns: &[],
        continuous_states: &[],
        model_exchange: false,
        lookup,
    };
    fn new() -> Self {
        Counter {
            period: 1.0,
            end_time: 9.0,
            time: 0.0,
        }
    }
    fn get_real(&mut self, vr: u32) -> ModelResult<f64> {
        Ok(match vr {
            vr::PERIOD => self.period,
            vr::END_TIME => self.end_time,
            vr::LEVEL => f64::from(self.count()),
            _ => return Err(format!("no Real {vr}")),
        })
    }
    fn set_real(&mut self, vr: u32, value: f64) -> ModelResult<()> {
        match vr {
            vr::PERIOD => self.period = value,
            vr::END_TIME => self.end_time = value,
            _ => return Err(format!("Real {vr} is not settable")),
        }
        Ok(())
    }
    fn get_integer(&mut self, vr: u32) -> ModelResult<i32> {
        match vr {
            vr::COUNTER => Ok(self.count()),
            _ => Err(format!("no Integer {vr}")),
        }
    }
    fn enter_initialization(&mut self, start_time: f64, _log: &Logger) -> ModelResult<()> {
        self.time = start_time;
        Ok(())
    }
    fn exit_initialization(&mut self, _log: &Logger) -> ModelResult<()> {
        Ok(())
    }
    /// The end is reached when the step's end is within a part in 10^9 of `end_time` or past it.
    fn do_step(&mut self, t: f64, h: f64, _log: &Logger) -> ModelResult<StepOutcome> {
        self.time = t + h;
        let tol = 1e-9 * self.end_time.abs().max(1.0);
        Ok(if self.time >= self.end_time - tol {
            StepOutcome::Terminate
        } else {
            StepOutcome::Ok
        })
    }
}

fmi_slave::export_fmi2!(Counter);
fmi_slave::export_fmi3!(Counter);
