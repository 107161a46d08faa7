//! One FMU instance behind the calls the engine makes, FMI 2.0 or FMI 3.0 Co-Simulation (the
//! fmi crate's two importers), so that algorithms, observers and the execution never ask which.
//! A variable is addressed by its type as the engine sees it (Real, Integer, Boolean, String)
//! and its value reference as the FMU declares it; an FMI 3.0 Real is a Float64, an Integer an
//! Int32. What FMI 3.0 does differently is absorbed here:
//!
//! - there is no fmi3SetupExperiment: the start time is kept and given to
//!   fmi3EnterInitializationMode;
//! - Booleans are C `bool`s, read and written as the engine's 0/1 ints;
//! - fmi3DoStep reports through four flags: an early return, an event or a request to terminate
//!   is an error here (the engine instantiates without event mode and without early return, so
//!   an FMU that signals one breaks the contract, and a run that cannot continue is stopped
//!   with its results kept);
//! - FMI 3.0 switches every log category off with `loggingOn = false` (section 2.3.1), and
//!   every one on, the call trace too, with `true`: the instance is made with `false` and then
//!   fmi3SetDebugLogging switches on every declared category but the call trace `logCalls`
//!   (all of them when none is declared): the messages an FMI 2.0 instance of the project's
//!   FMUs gives;
//! - the fmi crate's FMI 3.0 callback names the log category, not the instance: each call runs
//!   in a scope naming the component (`messages::component`), so that its messages are
//!   attributed.

use crate::description::FmiVersion;
use crate::messages;
use fmi::fmi2::instance::{CoSimulation as _, Common as _};
use fmi::fmi3::{CoSimulation as _, Common as _, GetSet as _};
use std::ffi::CString;
use std::sync::Arc;

/// The FMI functions the engine calls, for naming one in an error.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Function {
    GetReal,
    GetInteger,
    GetBoolean,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    DoStep,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
}

impl Function {
    /// The function's name in `version`.
    pub(crate) fn name(self, version: FmiVersion) -> &'static str {
        use Function as F;
        match version {
            FmiVersion::Fmi2 => match self {
                F::GetReal => "fmi2GetReal",
                F::GetInteger => "fmi2GetInteger",
                F::GetBoolean => "fmi2GetBoolean",
                F::SetReal => "fmi2SetReal",
                F::SetInteger => "fmi2SetInteger",
                F::SetBoolean => "fmi2SetBoolean",
                F::SetString => "fmi2SetString",
                F::DoStep => "fmi2DoStep",
                F::SetupExperiment => "fmi2SetupExperiment",
                F::EnterInitializationMode => "fmi2EnterInitializationMode",
                F::ExitInitializationMode => "fmi2ExitInitializationMode",
                F::Terminate => "fmi2Terminate",
                F::Reset => "fmi2Reset",
            },
            FmiVersion::Fmi3 => match self {
                F::GetReal => "fmi3GetFloat64",
                F::GetInteger => "fmi3GetInt32",
                F::GetBoolean => "fmi3GetBoolean",
                F::SetReal => "fmi3SetFloat64",
                F::SetInteger => "fmi3SetInt32",
                F::SetBoolean => "fmi3SetBoolean",
                F::SetString => "fmi3SetString",
                F::DoStep => "fmi3DoStep",
                // kept by the engine, given to fmi3EnterInitializationMode
                F::SetupExperiment => "fmi3EnterInitializationMode",
                F::EnterInitializationMode => "fmi3EnterInitializationMode",
                F::ExitInitializationMode => "fmi3ExitInitializationMode",
                F::Terminate => "fmi3Terminate",
                F::Reset => "fmi3Reset",
            },
        }
    }
}

/// An FMI 3.0 instance and what the engine keeps beside it.
pub(crate) struct Fmi3Slave {
    instance: fmi::fmi3::instance::InstanceCS,
    /// The start time of the next fmi3EnterInitializationMode (FMI 2.0's fmi2SetupExperiment).
    start: f64,
    /// The component's name, for attributing the instance's messages.
    component: Arc<str>,
    /// Reused for Booleans (the engine's ints, FMI 3.0's bools).
    bools: Vec<bool>,
}

/// One FMU instance (module documentation).
pub(crate) enum Slave {
    Fmi2(Box<fmi::fmi2::instance::InstanceCS>),
    Fmi3(Box<Fmi3Slave>),
}

type CallResult = std::result::Result<(), String>;

/// The categories fmi3SetDebugLogging switches on after instantiation: every declared one but
/// the call trace `logCalls`; an empty list (FMI 3.0: all of them) when none is declared; None
/// (leave logging off) when the call trace is all there is.
fn categories_to_switch_on(declared: &[String]) -> Option<Vec<&str>> {
    let on: Vec<&str> = declared
        .iter()
        .map(String::as_str)
        .filter(|&c| c != "logCalls")
        .collect();
    (declared.is_empty() || !on.is_empty()).then_some(on)
}

/// Whether fmi3DoStep's flags say the step completed: the engine uses neither event mode nor
/// early return, so an event, a request to terminate or an early return means it did not.
fn completed(event: bool, terminate: bool, early: bool, last: f64) -> CallResult {
    if event || terminate || early {
        return Err(format!(
            "returned OK with eventHandlingNeeded = {event}, terminateSimulation = {terminate}, \
             earlyReturn = {early} (lastSuccessfulTime {last}); the engine uses neither event \
             mode nor early return, so the step did not complete"
        ));
    }
    Ok(())
}

fn text(e: impl std::fmt::Display) -> String {
    e.to_string()
}

impl Slave {
    /// An FMI 3.0 instance made by the fmi crate (with `loggingOn = false`) for the component
    /// `component`; switches on every declared log category but the call trace (module
    /// documentation).
    pub(crate) fn fmi3(
        mut instance: fmi::fmi3::instance::InstanceCS,
        component: &str,
        log_categories: &[String],
    ) -> std::result::Result<Self, String> {
        let component: Arc<str> = Arc::from(component);
        if let Some(on) = categories_to_switch_on(log_categories) {
            let _named = messages::component(&component);
            instance
                .set_debug_logging(true, &on)
                .map_err(|e| format!("fmi3SetDebugLogging(true, {on:?}) returned {e}"))?;
        }
        Ok(Slave::Fmi3(Box::new(Fmi3Slave {
            instance,
            start: 0.0,
            component,
            bools: Vec::new(),
        })))
    }

    /// The FMI version of the instance.
    pub(crate) fn version(&self) -> FmiVersion {
        match self {
            Slave::Fmi2(_) => FmiVersion::Fmi2,
            Slave::Fmi3(_) => FmiVersion::Fmi3,
        }
    }

    /// The Reals (FMI 3.0: Float64s) of `vrs` into `out` (as long).
    pub(crate) fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> CallResult {
        match self {
            Slave::Fmi2(i) => i.get_real(vrs, out).map(|_| ()).map_err(text),
            Slave::Fmi3(s) => {
                let _named = messages::component(&s.component);
                s.instance.get_float64(vrs, out).map(|_| ()).map_err(text)
            }
        }
    }

    /// The Integers (FMI 3.0: Int32s) of `vrs` into `out`.
    pub(crate) fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> CallResult {
        match self {
            Slave::Fmi2(i) => i.get_integer(vrs, out).map(|_| ()).map_err(text),
            Slave::Fmi3(s) => {
                let _named = messages::component(&s.component);
                s.instance.get_int32(vrs, out).map(|_| ()).map_err(text)
            }
        }
    }

    /// The Booleans of `vrs` into `out` as the FMU's ints (FMI 2.0) or 1/0 (FMI 3.0).
    pub(crate) fn get_boolean(&mut self, vrs: &[u32], out: &mut [i32]) -> CallResult {
        match self {
            Slave::Fmi2(i) => i.get_boolean(vrs, out).map(|_| ()).map_err(text),
            Slave::Fmi3(s) => {
                let _named = messages::component(&s.component);
                s.bools.clear();
                s.bools.resize(vrs.len(), false);
                s.instance.get_boolean(vrs, &mut s.bools).map_err(text)?;
                for (o, &b) in out.iter_mut().zip(&s.bools) {
                    *o = i32::from(b);
                }
                Ok(())
            }
        }
    }

    /// Sets the Reals (Float64s) of `vrs`.
    pub(crate) fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> CallResult {
        match self {
            Slave::Fmi2(i) => i.set_real(vrs, values).map(|_| ()).map_err(text),
            Slave::Fmi3(s) => {
                let _named = messages::component(&s.component);
                s.instance
                    .set_float64(vrs, values)
                    .map(|_| ())
                    .map_err(text)
            }
        }
    }

    /// Sets the Integers (Int32s) of `vrs`.
    pub(crate) fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> CallResult {
        match self {
            Slave::Fmi2(i) => i.set_integer(vrs, values).map(|_| ()).map_err(text),
            Slave::Fmi3(s) => {
                let _named = messages::component(&s.component);
                s.instance.set_int32(vrs, values).map(|_| ()).map_err(text)
            }
        }
    }

    /// Sets the Booleans of `vrs` (0 false, anything else true).
    pub(crate) fn set_boolean(&mut self, vrs: &[u32], values: &[i32]) -> CallResult {
        match self {
            Slave::Fmi2(i) => i.set_boolean(vrs, values).map(|_| ()).map_err(text),
            Slave::Fmi3(s) => {
                let _named = messages::component(&s.component);
                s.bools.clear();
                s.bools.extend(values.iter().map(|&x| x != 0));
                s.instance
                    .set_boolean(vrs, &s.bools)
                    .map(|_| ())
                    .map_err(text)
            }
        }
    }

    /// Sets the Strings of `vrs`.
    pub(crate) fn set_string(&mut self, vrs: &[u32], values: &[CString]) -> CallResult {
        match self {
            Slave::Fmi2(i) => i.set_string(vrs, values).map_err(text),
            Slave::Fmi3(s) => {
                let _named = messages::component(&s.component);
                s.instance.set_string(vrs, values).map_err(text)
            }
        }
    }

    /// One communication step from `t` by `h` (noSetFMUStatePriorToCurrentPoint true).
    pub(crate) fn do_step(&mut self, t: f64, h: f64) -> CallResult {
        match self {
            Slave::Fmi2(i) => i.do_step(t, h, true).map(|_| ()).map_err(text),
            Slave::Fmi3(s) => {
                let _named = messages::component(&s.component);
                let (mut event, mut terminate, mut early, mut last) = (false, false, false, t);
                s.instance
                    .do_step(
                        t,
                        h,
                        true,
                        &mut event,
                        &mut terminate,
                        &mut early,
                        &mut last,
                    )
                    .map_err(text)?;
                completed(event, terminate, early, last)
            }
        }
    }

    /// fmi2SetupExperiment(start); FMI 3.0: the start kept for the initialisation.
    pub(crate) fn setup_experiment(&mut self, start: f64) -> CallResult {
        match self {
            Slave::Fmi2(i) => i
                .setup_experiment(None, start, None)
                .map(|_| ())
                .map_err(text),
            Slave::Fmi3(s) => {
                s.start = start;
                Ok(())
            }
        }
    }

    /// Enter initialisation mode (FMI 3.0: at the start kept by `setup_experiment`).
    pub(crate) fn enter_initialization_mode(&mut self) -> CallResult {
        match self {
            Slave::Fmi2(i) => i.enter_initialization_mode().map(|_| ()).map_err(text),
            Slave::Fmi3(s) => {
                let _named = messages::component(&s.component);
                s.instance
                    .enter_initialization_mode(None, s.start, None)
                    .map(|_| ())
                    .map_err(text)
            }
        }
    }

    /// Exit initialisation mode (FMI 3.0: to StepMode).
    pub(crate) fn exit_initialization_mode(&mut self) -> CallResult {
        match self {
            Slave::Fmi2(i) => i.exit_initialization_mode().map(|_| ()).map_err(text),
            Slave::Fmi3(s) => {
                let _named = messages::component(&s.component);
                s.instance
                    .exit_initialization_mode()
                    .map(|_| ())
                    .map_err(text)
            }
        }
    }

    /// Terminate.
    pub(crate) fn terminate(&mut self) -> CallResult {
        match self {
            Slave::Fmi2(i) => i.terminate().map(|_| ()).map_err(text),
            Slave::Fmi3(s) => {
                let _named = messages::component(&s.component);
                s.instance.terminate().map(|_| ()).map_err(text)
            }
        }
    }

    /// Reset (the start time of FMI 3.0 back to 0, as after instantiation).
    pub(crate) fn reset(&mut self) -> CallResult {
        match self {
            Slave::Fmi2(i) => i.reset().map(|_| ()).map_err(text),
            Slave::Fmi3(s) => {
                let _named = messages::component(&s.component);
                s.start = 0.0;
                s.instance.reset().map(|_| ()).map_err(text)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_declared_category_but_the_call_trace_is_switched_on() {
        let names = |l: &[&str]| l.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        assert_eq!(categories_to_switch_on(&[]), Some(vec![]));
        assert_eq!(categories_to_switch_on(&names(&["logCalls"])), None);
        let declared = names(&["logStatusError", "logCalls", "logValidity"]);
        assert_eq!(
            categories_to_switch_on(&declared),
            Some(vec!["logStatusError", "logValidity"])
        );
    }

    #[test]
    fn a_step_with_any_flag_raised_did_not_complete() {
        assert_eq!(completed(false, false, false, 0.002), Ok(()));
        for (flags, name) in [
            ((true, false, false), "eventHandlingNeeded = true"),
            ((false, true, false), "terminateSimulation = true"),
            ((false, false, true), "earlyReturn = true"),
        ] {
            let e = completed(flags.0, flags.1, flags.2, 0.001).unwrap_err();
            assert!(
                e.contains(name) && e.contains("lastSuccessfulTime 0.001"),
                "{e}"
            );
        }
    }
}
