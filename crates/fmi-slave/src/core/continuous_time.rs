//! FMI 2.0 Model Exchange on an [`Instance`] (FMI 2.0.4 chapter 3): the mode changes, the time,
//! and the continuous-state vector of a [`ContinuousModel`], each argument checked before the
//! model sees it. Safe Rust only; `fmi2::model_exchange` turns the C arguments into slices, and
//! `dispatch::call` checks the state table (and that the instance was made for Model Exchange)
//! before any method here runs.

use super::instance::{CallResult, Fault, Instance, TIME_TOLERANCE};
use super::machine::MachineState;
use crate::model::{ContinuousModel, StepOutcome};

/// What fmi2NewDiscreteStates reports (fmi2EventInfo, FMI 2.0.4 section 3.2.2). The layer's
/// models have no discrete states, time events or state events: every flag is false.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EventInfo {
    /// Another fmi2NewDiscreteStates is needed.
    pub new_discrete_states_needed: bool,
    /// The model asks to end the simulation.
    pub terminate_simulation: bool,
    /// The nominals of the states changed.
    pub nominals_of_continuous_states_changed: bool,
    /// The values of the states changed.
    pub values_of_continuous_states_changed: bool,
    /// `next_event_time` holds the next time event.
    pub next_event_time_defined: bool,
    /// The next time event, when defined.
    pub next_event_time: f64,
}

/// What fmi2CompletedIntegratorStep reports besides its status.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StepCompleted {
    /// Event Mode must be entered (never: no step events here).
    pub enter_event_mode: bool,
    /// The model asks to end the simulation (`StepOutcome::Terminate`).
    pub terminate_simulation: bool,
    /// OK, Warning for something the model logged, or Terminate.
    pub outcome: StepOutcome,
}

impl<M: ContinuousModel> Instance<M> {
    /// The number of continuous states.
    pub fn number_of_states(&self) -> usize {
        M::DESCRIPTION.continuous_states.len()
    }

    fn check_nx(&self, n: usize, what: &str) -> CallResult {
        let nx = self.number_of_states();
        if n != nx {
            return Err(Fault::error(format!(
                "{what} is {n}, but {} has {nx} continuous states",
                M::DESCRIPTION.model_identifier
            )));
        }
        Ok(())
    }

    /// A non-finite value the model gave is an error naming the state, never an fmi2OK.
    fn check_finite(&self, values: &[f64], what: &str) -> CallResult {
        match values.iter().position(|x| !x.is_finite()) {
            None => Ok(()),
            Some(k) => {
                let name = M::DESCRIPTION.continuous_states.get(k).map_or("?", |s| {
                    M::DESCRIPTION
                        .variable(crate::description::Fmi2Type::Real, s.state)
                        .map_or("?", |v| v.name)
                });
                Err(Fault::error(format!(
                    "{what}[{k}] (state {name}) is not finite: {}",
                    values[k]
                )))
            }
        }
    }

    /// fmi2EnterEventMode: an event (of the importer's; the model declares none) is handled.
    pub fn enter_event_mode(&mut self) -> CallResult {
        self.machine = MachineState::EventMode;
        self.event_time = self.time;
        Ok(())
    }

    /// fmi2NewDiscreteStates: nothing discrete to update.
    pub fn new_discrete_states(&mut self) -> CallResult<EventInfo> {
        Ok(EventInfo::default())
    }

    /// fmi2EnterContinuousTimeMode.
    pub fn enter_continuous_time_mode(&mut self) -> CallResult {
        self.machine = MachineState::ContinuousTimeMode;
        Ok(())
    }

    /// fmi2CompletedIntegratorStep: the model's watch at the accepted states.
    pub fn completed_integrator_step(&mut self) -> CallResult<StepCompleted> {
        let outcome = self
            .model
            .completed_integrator_step(self.time, &self.logger)?;
        Ok(StepCompleted {
            enter_event_mode: false,
            terminate_simulation: outcome == StepOutcome::Terminate,
            outcome,
        })
    }

    /// fmi2SetTime: finite, not before the last event (FMI 2.0 section 3.2.3: backwards only
    /// within a continuous interval). A time past a defined stopTime is accepted: FMI 2.0
    /// section 2.1.6 lets an FMU refuse it ("may"), but a variable-step integrator evaluates
    /// the right-hand side beyond the end while it steps to it (fmpy's CVode does), and a
    /// model here has nothing that stops at stopTime.
    pub fn set_time(&mut self, t: f64) -> CallResult {
        if !t.is_finite() {
            return Err(Fault::error(format!("time must be finite, got {t}")));
        }
        let tol = TIME_TOLERANCE * self.event_time.abs().max(1.0);
        if t < self.event_time - tol {
            return Err(Fault::error(format!(
                "time {t} is before the last event at {} (an integrator may go back only within a continuous interval)",
                self.event_time
            )));
        }
        self.model.set_time(t)?;
        self.time = t;
        Ok(())
    }

    /// fmi2SetContinuousStates.
    pub fn set_continuous_states(&mut self, x: &[f64]) -> CallResult {
        self.check_nx(x.len(), "nx")?;
        self.check_finite(x, "x")?;
        self.model.set_continuous_states(x)?;
        Ok(())
    }

    /// fmi2GetContinuousStates.
    pub fn get_continuous_states(&mut self, x: &mut [f64]) -> CallResult {
        self.check_nx(x.len(), "nx")?;
        self.model.continuous_states(x)?;
        self.check_finite(x, "x")
    }

    /// fmi2GetDerivatives.
    pub fn get_derivatives(&mut self, dx: &mut [f64]) -> CallResult {
        self.check_nx(dx.len(), "nx")?;
        self.model.derivatives(dx)?;
        self.check_finite(dx, "derivatives")
    }

    /// fmi2GetNominalsOfContinuousStates.
    pub fn get_nominals(&mut self, nominals: &mut [f64]) -> CallResult {
        self.check_nx(nominals.len(), "nx")?;
        self.model.nominals(nominals)?;
        match nominals.iter().position(|x| !(x.is_finite() && *x > 0.0)) {
            None => Ok(()),
            Some(k) => Err(Fault::error(format!(
                "the model's nominal of state {k} is {}, not finite and > 0",
                nominals[k]
            ))),
        }
    }

    /// fmi2GetEventIndicators: the models declare none, so `ni` must be 0.
    pub fn get_event_indicators(&mut self, ni: usize) -> CallResult {
        if ni != 0 {
            return Err(Fault::error(format!(
                "ni is {ni}, but {} declares numberOfEventIndicators = 0",
                M::DESCRIPTION.model_identifier
            )));
        }
        Ok(())
    }
}
