//! The seam between the engine and whatever takes part in a run: a [`Slave`] is one running
//! instance of a component, driven through the calls of a Co-Simulation step (FMI's, named
//! generically). The algorithms, observers and the execution know only this trait; an FMU
//! (FMI 2.0 or 3.0, `FmiSlave` here) is one implementation, a model written in Rust (a closure,
//! a test double, a remote slave) is another (`crate::model`).
//!
//! A variable is addressed by its value reference and its type as the engine sees it: Real,
//! Integer, Boolean, String (an FMI 3.0 Float64 is a Real, an Int32 an Integer). What FMI 3.0
//! does differently is absorbed in `FmiSlave`:
//!
//! - there is no fmi3SetupExperiment: the start time is kept and given to
//!   fmi3EnterInitializationMode;
//! - fmi3DoStep reports through four flags: a request to terminate is the FMU ending the
//!   simulation at its last successful time (`Slave::take_end`), as fmi2Discard with
//!   fmi2Terminated is in FMI 2.0; an early return or an event is an error here (the engine
//!   instantiates without event mode and without early return, so an FMU that signals one
//!   breaks the contract, and a run that cannot continue is stopped with its results kept);
//! - FMI 3.0 switches every log category off with `loggingOn = false` (section 2.3.1), and
//!   every one on, the call trace too, with `true`: the instance is made with `false` and then
//!   fmi3SetDebugLogging switches on every declared category but the call trace `logCalls`
//!   (all of them when none is declared): the messages an FMI 2.0 instance of the same FMU
//!   gives with `loggingOn = false`.

use crate::description::FmiVersion;
use fmi_import::fmi2::Fmi2Instance;
use fmi_import::fmi3::Fmi3Instance;

/// What a slave's call returns: an error is the text of what went wrong (for an FMU, the status
/// it returned), which the engine puts after the component's and the function's names.
pub type SlaveResult<T = ()> = std::result::Result<T, String>;

/// The calls the engine makes on a slave, for naming one in an error.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Function {
    /// Read Reals.
    GetReal,
    /// Read Integers.
    GetInteger,
    /// Read Booleans.
    GetBoolean,
    /// Read Strings.
    GetString,
    /// Write Reals.
    SetReal,
    /// Write Integers.
    SetInteger,
    /// Write Booleans.
    SetBoolean,
    /// Write Strings.
    SetString,
    /// One communication step.
    DoStep,
    /// The start time, before initialisation.
    SetupExperiment,
    /// Into initialisation mode.
    EnterInitializationMode,
    /// Out of initialisation mode, ready to step.
    ExitInitializationMode,
    /// The end of a run.
    Terminate,
    /// Back to the state after instantiation.
    Reset,
}

impl Function {
    /// The call's name for a slave that is not an FMU.
    pub fn generic_name(self) -> &'static str {
        use Function as F;
        match self {
            F::GetReal => "get_real",
            F::GetInteger => "get_integer",
            F::GetBoolean => "get_boolean",
            F::GetString => "get_string",
            F::SetReal => "set_real",
            F::SetInteger => "set_integer",
            F::SetBoolean => "set_boolean",
            F::SetString => "set_string",
            F::DoStep => "do_step",
            F::SetupExperiment => "setup_experiment",
            F::EnterInitializationMode => "enter_initialization_mode",
            F::ExitInitializationMode => "exit_initialization_mode",
            F::Terminate => "terminate",
            F::Reset => "reset",
        }
    }

    /// The function's name in FMI `version`.
    pub fn fmi_name(self, version: FmiVersion) -> &'static str {
        use Function as F;
        match version {
            FmiVersion::Fmi2 => match self {
                F::GetReal => "fmi2GetReal",
                F::GetInteger => "fmi2GetInteger",
                F::GetBoolean => "fmi2GetBoolean",
                F::GetString => "fmi2GetString",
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
                F::GetString => "fmi3GetString",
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

/// One running instance of a component. The engine calls it in the order of a Co-Simulation
/// run (FMI 2.0.4 section 4.2.4's state machine): `setup_experiment`, start values (sets),
/// `enter_initialization_mode`, initial inputs (sets and gets), `exit_initialization_mode`,
/// then gets, sets and `do_step` at each communication point, `terminate`; `reset` takes it
/// back to the start. Slices passed together have equal lengths. A slave is moved between
/// threads (an execution is `Send`) but never called from two at once.
pub trait Slave: Send {
    /// The name of `function` in errors (an FMU: its FMI function's name).
    fn function_name(&self, function: Function) -> &'static str {
        function.generic_name()
    }

    /// The start time of the run, before initialisation (default: nothing to do).
    fn setup_experiment(&mut self, start: f64) -> SlaveResult {
        let _ = start;
        Ok(())
    }
    /// Into initialisation mode: the start values are set (default: nothing to do).
    fn enter_initialization_mode(&mut self) -> SlaveResult {
        Ok(())
    }
    /// Out of initialisation mode: the initial inputs are set; the outputs are valid
    /// (default: nothing to do).
    fn exit_initialization_mode(&mut self) -> SlaveResult {
        Ok(())
    }
    /// From `t` to `t + h`.
    fn do_step(&mut self, t: f64, h: f64) -> SlaveResult;
    /// Whether the last `do_step` ended the simulation, and at what time: the slave is done
    /// (an FMU: FMI 2.0 fmi2Discard with fmi2Terminated, FMI 3.0 terminateSimulation, at its
    /// last successful time). Asked once after every step; answering takes the end (default:
    /// a slave that never ends the simulation).
    fn take_end(&mut self) -> Option<f64> {
        None
    }
    /// The run is over (default: nothing to do).
    fn terminate(&mut self) -> SlaveResult {
        Ok(())
    }
    /// Back to the state right after instantiation, for another run.
    fn reset(&mut self) -> SlaveResult;

    /// The Reals of `vrs` into `out`.
    fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> SlaveResult;
    /// Sets the Reals of `vrs`.
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> SlaveResult;
    /// The Integers of `vrs` into `out` (default: the slave has none).
    fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> SlaveResult {
        let _ = out;
        none("Integer", vrs)
    }
    /// The Booleans of `vrs` into `out` (default: the slave has none).
    fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> SlaveResult {
        let _ = out;
        none("Boolean", vrs)
    }
    /// The Strings of `vrs`, one per reference (default: the slave has none).
    fn get_string(&mut self, vrs: &[u32]) -> SlaveResult<Vec<String>> {
        none("String", vrs).map(|()| Vec::new())
    }
    /// Sets the Integers of `vrs` (default: the slave has none).
    fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> SlaveResult {
        let _ = values;
        none("Integer", vrs)
    }
    /// Sets the Booleans of `vrs` (default: the slave has none).
    fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> SlaveResult {
        let _ = values;
        none("Boolean", vrs)
    }
    /// Sets the Strings of `vrs` (default: the slave has none).
    fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> SlaveResult {
        let _ = values;
        none("String", vrs)
    }
}

/// The error of a slave asked for a type of variable it does not have (none asked: no error).
fn none(ty: &str, vrs: &[u32]) -> SlaveResult {
    match vrs.first() {
        None => Ok(()),
        Some(vr) => Err(format!("no {ty} variable with value reference {vr}")),
    }
}

/// An FMU instance, FMI 2.0 or 3.0 (module documentation).
pub(crate) enum FmiSlave {
    Fmi2 {
        instance: Fmi2Instance,
        /// Reused for Booleans (the engine's bools, FMI 2.0's ints).
        ints: Vec<i32>,
        /// The last successful time of a step that ended the simulation, until asked.
        ended: Option<f64>,
    },
    Fmi3 {
        instance: Fmi3Instance,
        /// The start time of the next fmi3EnterInitializationMode.
        start: f64,
        ints: Vec<i32>,
        /// The Enumerations' value references, sorted: exchanged as Integers, through
        /// fmi3GetInt64 / fmi3SetInt64 (FMI 3.0 gives Enumerations Int64 accessors).
        enumerations: Vec<u32>,
        /// As for FMI 2.0.
        ended: Option<f64>,
    },
}

/// The categories fmi3SetDebugLogging switches on after instantiation: every declared one but
/// the call trace `logCalls`; an empty list (FMI 3.0: all of them) when none is declared; None
/// (leave logging off) when the call trace is all there is.
pub(crate) fn categories_to_switch_on(declared: &[String]) -> Option<Vec<&str>> {
    let on: Vec<&str> = declared
        .iter()
        .map(String::as_str)
        .filter(|&c| c != "logCalls")
        .collect();
    (declared.is_empty() || !on.is_empty()).then_some(on)
}

fn text(e: fmi_import::CallError) -> String {
    match e {
        fmi_import::CallError::Status(s) => format!("returned {s}"),
        fmi_import::CallError::Arguments(m) => m,
    }
}

impl FmiSlave {
    pub(crate) fn fmi2(instance: Fmi2Instance) -> Self {
        FmiSlave::Fmi2 {
            instance,
            ints: Vec::new(),
            ended: None,
        }
    }

    /// An FMI 3.0 instance made with `loggingOn = false`; switches on every declared log
    /// category but the call trace (module documentation).
    pub(crate) fn fmi3(
        mut instance: Fmi3Instance,
        log_categories: &[String],
        enumerations: Vec<u32>,
    ) -> SlaveResult<Self> {
        if let Some(on) = categories_to_switch_on(log_categories) {
            instance
                .set_debug_logging(true, &on)
                .map_err(|e| format!("fmi3SetDebugLogging(true, {on:?}) {}", text(e)))?;
        }
        Ok(FmiSlave::Fmi3 {
            instance,
            start: 0.0,
            ints: Vec::new(),
            enumerations,
            ended: None,
        })
    }

    fn version(&self) -> FmiVersion {
        match self {
            FmiSlave::Fmi2 { .. } => FmiVersion::Fmi2,
            FmiSlave::Fmi3 { .. } => FmiVersion::Fmi3,
        }
    }
}

impl Slave for FmiSlave {
    fn function_name(&self, function: Function) -> &'static str {
        function.fmi_name(self.version())
    }

    fn setup_experiment(&mut self, start: f64) -> SlaveResult {
        match self {
            FmiSlave::Fmi2 { instance, .. } => instance.setup_experiment(start).map_err(text),
            FmiSlave::Fmi3 { start: s, .. } => {
                *s = start;
                Ok(())
            }
        }
    }

    fn enter_initialization_mode(&mut self) -> SlaveResult {
        match self {
            FmiSlave::Fmi2 { instance, .. } => instance.enter_initialization_mode(),
            FmiSlave::Fmi3 {
                instance, start, ..
            } => instance.enter_initialization_mode(*start),
        }
        .map_err(text)
    }

    fn exit_initialization_mode(&mut self) -> SlaveResult {
        match self {
            FmiSlave::Fmi2 { instance, .. } => instance.exit_initialization_mode(),
            FmiSlave::Fmi3 { instance, .. } => instance.exit_initialization_mode(),
        }
        .map_err(text)
    }

    /// noSetFMUStatePriorToCurrentPoint true: the engine never goes back. An FMU that ends the
    /// simulation keeps its last successful time for `take_end`.
    fn do_step(&mut self, t: f64, h: f64) -> SlaveResult {
        let (end, ended) = match self {
            FmiSlave::Fmi2 {
                instance, ended, ..
            } => (instance.do_step(t, h, true), ended),
            FmiSlave::Fmi3 {
                instance, ended, ..
            } => (instance.do_step(t, h, true), ended),
        };
        match end.map_err(text)? {
            fmi_import::StepEnd::Completed => {}
            fmi_import::StepEnd::Terminated { at } => *ended = Some(at),
        }
        Ok(())
    }

    fn take_end(&mut self) -> Option<f64> {
        match self {
            FmiSlave::Fmi2 { ended, .. } | FmiSlave::Fmi3 { ended, .. } => ended.take(),
        }
    }

    fn terminate(&mut self) -> SlaveResult {
        match self {
            FmiSlave::Fmi2 { instance, .. } => instance.terminate(),
            FmiSlave::Fmi3 { instance, .. } => instance.terminate(),
        }
        .map_err(text)
    }

    /// The start time of FMI 3.0 back to 0, as after instantiation.
    fn reset(&mut self) -> SlaveResult {
        match self {
            FmiSlave::Fmi2 { instance, .. } => instance.reset(),
            FmiSlave::Fmi3 {
                instance, start, ..
            } => {
                *start = 0.0;
                instance.reset()
            }
        }
        .map_err(text)
    }

    fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> SlaveResult {
        match self {
            FmiSlave::Fmi2 { instance, .. } => instance.get_real(vrs, out),
            FmiSlave::Fmi3 { instance, .. } => instance.get_float64(vrs, out),
        }
        .map_err(text)
    }

    /// FMI 3.0: Int32s with fmi3GetInt32, Enumerations one by one with fmi3GetInt64 (a value
    /// outside Int32 is an error naming its value reference).
    fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> SlaveResult {
        match self {
            FmiSlave::Fmi2 { instance, .. } => instance.get_integer(vrs, out).map_err(text),
            FmiSlave::Fmi3 {
                instance,
                enumerations,
                ..
            } => {
                if !vrs.iter().any(|vr| enumerations.binary_search(vr).is_ok()) {
                    return instance.get_int32(vrs, out).map_err(text);
                }
                for (o, &vr) in out.iter_mut().zip(vrs) {
                    if enumerations.binary_search(&vr).is_ok() {
                        let mut x = [0i64];
                        instance.get_int64(&[vr], &mut x).map_err(text)?;
                        *o = i32::try_from(x[0]).map_err(|_| {
                            format!("Enumeration {vr} is {}, outside the Integer range", x[0])
                        })?;
                    } else {
                        let mut x = [0i32];
                        instance.get_int32(&[vr], &mut x).map_err(text)?;
                        *o = x[0];
                    }
                }
                Ok(())
            }
        }
    }

    /// fmi2True is 1 and fmi2False 0 (FMI 2.0.4 section 2.1.2); any other non-zero int an FMU
    /// returns is read as true, as C would.
    fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> SlaveResult {
        let (FmiSlave::Fmi2 { ints, .. } | FmiSlave::Fmi3 { ints, .. }) = self;
        let mut buffer = std::mem::take(ints);
        buffer.clear();
        buffer.resize(vrs.len(), 0);
        let r = match self {
            FmiSlave::Fmi2 { instance, .. } => instance.get_boolean(vrs, &mut buffer),
            FmiSlave::Fmi3 { instance, .. } => instance.get_boolean(vrs, &mut buffer),
        }
        .map_err(text);
        if r.is_ok() {
            for (o, &x) in out.iter_mut().zip(&buffer) {
                *o = x != 0;
            }
        }
        let (FmiSlave::Fmi2 { ints, .. } | FmiSlave::Fmi3 { ints, .. }) = self;
        *ints = buffer;
        r
    }

    fn get_string(&mut self, vrs: &[u32]) -> SlaveResult<Vec<String>> {
        match self {
            FmiSlave::Fmi2 { instance, .. } => instance.get_string(vrs),
            FmiSlave::Fmi3 { instance, .. } => instance.get_string(vrs),
        }
        .map_err(text)
    }

    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> SlaveResult {
        match self {
            FmiSlave::Fmi2 { instance, .. } => instance.set_real(vrs, values),
            FmiSlave::Fmi3 { instance, .. } => instance.set_float64(vrs, values),
        }
        .map_err(text)
    }

    /// FMI 3.0: as `get_integer`, Enumerations with fmi3SetInt64.
    fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> SlaveResult {
        match self {
            FmiSlave::Fmi2 { instance, .. } => instance.set_integer(vrs, values).map_err(text),
            FmiSlave::Fmi3 {
                instance,
                enumerations,
                ..
            } => {
                if !vrs.iter().any(|vr| enumerations.binary_search(vr).is_ok()) {
                    return instance.set_int32(vrs, values).map_err(text);
                }
                for (&x, &vr) in values.iter().zip(vrs) {
                    if enumerations.binary_search(&vr).is_ok() {
                        instance.set_int64(&[vr], &[i64::from(x)]).map_err(text)?;
                    } else {
                        instance.set_int32(&[vr], &[x]).map_err(text)?;
                    }
                }
                Ok(())
            }
        }
    }

    fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> SlaveResult {
        let (FmiSlave::Fmi2 { ints, .. } | FmiSlave::Fmi3 { ints, .. }) = self;
        let mut buffer = std::mem::take(ints);
        buffer.clear();
        buffer.extend(values.iter().map(|&b| i32::from(b)));
        let r = match self {
            FmiSlave::Fmi2 { instance, .. } => instance.set_boolean(vrs, &buffer),
            FmiSlave::Fmi3 { instance, .. } => instance.set_boolean(vrs, &buffer),
        }
        .map_err(text);
        let (FmiSlave::Fmi2 { ints, .. } | FmiSlave::Fmi3 { ints, .. }) = self;
        *ints = buffer;
        r
    }

    fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> SlaveResult {
        match self {
            FmiSlave::Fmi2 { instance, .. } => instance.set_string(vrs, values),
            FmiSlave::Fmi3 { instance, .. } => instance.set_string(vrs, values),
        }
        .map_err(text)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A slave with Reals only, written with the trait's defaults.
    struct RealsOnly;

    impl Slave for RealsOnly {
        fn do_step(&mut self, _: f64, _: f64) -> SlaveResult {
            Ok(())
        }
        fn reset(&mut self) -> SlaveResult {
            Ok(())
        }
        fn get_real(&mut self, _: &[u32], _: &mut [f64]) -> SlaveResult {
            Ok(())
        }
        fn set_real(&mut self, _: &[u32], _: &[f64]) -> SlaveResult {
            Ok(())
        }
    }

    #[test]
    fn a_slave_without_a_type_refuses_its_variables_by_value_reference() {
        let mut s = RealsOnly;
        assert_eq!(
            s.get_integer(&[3], &mut [0]),
            Err("no Integer variable with value reference 3".to_string())
        );
        assert!(
            s.set_boolean(&[7], &[true])
                .unwrap_err()
                .contains("no Boolean variable")
        );
        assert!(
            s.get_string(&[1])
                .unwrap_err()
                .contains("no String variable")
        );
        // asking for none is no error, and the life cycle defaults do nothing
        assert_eq!(s.get_integer(&[], &mut []), Ok(()));
        assert_eq!(s.setup_experiment(0.0), Ok(()));
        assert_eq!(s.terminate(), Ok(()));
        assert_eq!(s.function_name(Function::DoStep), "do_step");
    }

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
}
