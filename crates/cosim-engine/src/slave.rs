//! The seam between the engine and whatever takes part in a run: a [`Slave`] is one running
//! instance of a component, driven through the calls of a Co-Simulation step (FMI's, named
//! generically). The algorithms, observers and the execution know only this trait; an FMU
//! (FMI 2.0 or 3.0, `FmiSlave` here) is one implementation, a model written in Rust (a closure,
//! a test double, a remote slave) is another (`crate::model`).
//!
//! A variable is addressed by its value reference and its type as the engine sees it
//! ([`VarType`]): FMI 2.0's Real, Integer, Boolean and String through typed calls of their own
//! (an FMI 3.0 Float64 is a Real, an Int32 an Integer), the types FMI 3.0 adds through
//! [`Slave::get_values`] / [`Slave::set_values`]. What FMI 3.0 does differently is absorbed in
//! `FmiSlave`:
//!
//! - an element of an array variable has a value reference of its own, given by the engine
//!   (`ArrayElement`); the FMU is asked for the whole array and the element picked out, and an
//!   element is set by reading the array, changing the element and setting the array back;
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

use crate::description::{ArrayElement, FmiVersion, VarType};
use crate::value::Values;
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
    /// Read values of a type FMI 3.0 adds.
    GetValues(VarType),
    /// Write values of a type FMI 3.0 adds.
    SetValues(VarType),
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
            F::GetValues(_) => "get_values",
            F::SetValues(_) => "set_values",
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
                // FMI 2.0 has none of these types: no FMI 2.0 slave is asked for them
                F::GetValues(_) => "fmi2Get?",
                F::SetValues(_) => "fmi2Set?",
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
                F::GetValues(t) => fmi3_name(t, "fmi3Get"),
                F::SetValues(t) => fmi3_name(t, "fmi3Set"),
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

/// `fmi3Get<Type>` or `fmi3Set<Type>` (`prefix`) of a type FMI 3.0 adds.
fn fmi3_name(t: VarType, prefix: &str) -> &'static str {
    let get = prefix == "fmi3Get";
    match t {
        VarType::Float32 => {
            if get {
                "fmi3GetFloat32"
            } else {
                "fmi3SetFloat32"
            }
        }
        VarType::Int8 => {
            if get {
                "fmi3GetInt8"
            } else {
                "fmi3SetInt8"
            }
        }
        VarType::UInt8 => {
            if get {
                "fmi3GetUInt8"
            } else {
                "fmi3SetUInt8"
            }
        }
        VarType::Int16 => {
            if get {
                "fmi3GetInt16"
            } else {
                "fmi3SetInt16"
            }
        }
        VarType::UInt16 => {
            if get {
                "fmi3GetUInt16"
            } else {
                "fmi3SetUInt16"
            }
        }
        VarType::UInt32 => {
            if get {
                "fmi3GetUInt32"
            } else {
                "fmi3SetUInt32"
            }
        }
        VarType::Int64 => {
            if get {
                "fmi3GetInt64"
            } else {
                "fmi3SetInt64"
            }
        }
        VarType::UInt64 => {
            if get {
                "fmi3GetUInt64"
            } else {
                "fmi3SetUInt64"
            }
        }
        VarType::Binary => {
            if get {
                "fmi3GetBinary"
            } else {
                "fmi3SetBinary"
            }
        }
        VarType::Real => {
            if get {
                "fmi3GetFloat64"
            } else {
                "fmi3SetFloat64"
            }
        }
        VarType::Integer => {
            if get {
                "fmi3GetInt32"
            } else {
                "fmi3SetInt32"
            }
        }
        VarType::Boolean => {
            if get {
                "fmi3GetBoolean"
            } else {
                "fmi3SetBoolean"
            }
        }
        VarType::String => {
            if get {
                "fmi3GetString"
            } else {
                "fmi3SetString"
            }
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
    /// The values of `vrs`, of a type FMI 3.0 adds, into `out`: its variant is the type asked,
    /// its length that of `vrs` (default: the slave has none).
    fn get_values(&mut self, vrs: &[u32], out: &mut Values) -> SlaveResult {
        none(out.ty().name(), vrs)
    }
    /// Sets the values of `vrs`, of a type FMI 3.0 adds (default: the slave has none).
    fn set_values(&mut self, vrs: &[u32], values: &Values) -> SlaveResult {
        none(values.ty().name(), vrs)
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
        /// The elements of its array variables.
        arrays: Arrays,
        /// As for FMI 2.0.
        ended: Option<f64>,
    },
}

/// The array elements of an FMI 3.0 instance, by the value reference the engine gives each:
/// all of them after every reference the FMU declares, so a reference below the first is a
/// scalar's.
pub(crate) struct Arrays {
    elements: Vec<ArrayElement>,
}

impl Arrays {
    pub(crate) fn new(mut elements: Vec<ArrayElement>) -> Self {
        elements.sort_by_key(|e| e.vr);
        Arrays { elements }
    }

    fn element(&self, vr: u32) -> Option<&ArrayElement> {
        self.elements
            .binary_search_by_key(&vr, |e| e.vr)
            .ok()
            .map(|k| &self.elements[k])
    }

    fn any(&self, vrs: &[u32]) -> bool {
        self.elements
            .first()
            .is_some_and(|e| vrs.iter().any(|&vr| vr >= e.vr))
    }
}

type Get<T> = fn(&mut Fmi3Instance, &[u32], &mut [T]) -> fmi_import::CallResult;
type Set<T> = fn(&mut Fmi3Instance, &[u32], &[T]) -> fmi_import::CallResult;

/// `vrs` into `out` through `get` (an fmi3Get<Type>): the scalars in one call when no array
/// element is asked; otherwise one by one, each array read whole once per run of its elements.
fn read<T: Copy + Default>(
    instance: &mut Fmi3Instance,
    arrays: &Arrays,
    vrs: &[u32],
    out: &mut [T],
    get: Get<T>,
) -> SlaveResult {
    if !arrays.any(vrs) {
        return get(instance, vrs, out).map_err(text);
    }
    let mut whole: Vec<T> = Vec::new();
    let mut held = None;
    for (o, &vr) in out.iter_mut().zip(vrs) {
        match arrays.element(vr) {
            None => {
                let mut x = [T::default()];
                get(instance, &[vr], &mut x).map_err(text)?;
                *o = x[0];
            }
            Some(e) => {
                if held != Some(e.array) {
                    whole.clear();
                    whole.resize(e.len, T::default());
                    get(instance, &[e.array], &mut whole).map_err(text)?;
                    held = Some(e.array);
                }
                *o = whole[e.index];
            }
        }
    }
    Ok(())
}

/// Sets `vrs` to `values` through `set`: the scalars in one call; an array element by reading
/// its array (`get`), changing the element and setting the array, once per run of its
/// elements.
fn write<T: Copy + Default>(
    instance: &mut Fmi3Instance,
    arrays: &Arrays,
    vrs: &[u32],
    values: &[T],
    get: Get<T>,
    set: Set<T>,
) -> SlaveResult {
    if !arrays.any(vrs) {
        return set(instance, vrs, values).map_err(text);
    }
    let mut k = 0;
    while k < vrs.len() {
        let Some(e) = arrays.element(vrs[k]).copied() else {
            set(instance, &vrs[k..=k], &values[k..=k]).map_err(text)?;
            k += 1;
            continue;
        };
        let mut whole = vec![T::default(); e.len];
        get(instance, &[e.array], &mut whole).map_err(text)?;
        while let Some(f) = vrs.get(k).and_then(|&vr| arrays.element(vr)) {
            if f.array != e.array {
                break;
            }
            whole[f.index] = values[k];
            k += 1;
        }
        set(instance, &[e.array], &whole).map_err(text)?;
    }
    Ok(())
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
        array_elements: Vec<ArrayElement>,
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
            arrays: Arrays::new(array_elements),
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
            FmiSlave::Fmi2 { instance, .. } => instance.get_real(vrs, out).map_err(text),
            FmiSlave::Fmi3 {
                instance, arrays, ..
            } => read(instance, arrays, vrs, out, Fmi3Instance::get_float64),
        }
    }

    fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> SlaveResult {
        match self {
            FmiSlave::Fmi2 { instance, .. } => instance.get_integer(vrs, out).map_err(text),
            FmiSlave::Fmi3 {
                instance, arrays, ..
            } => read(instance, arrays, vrs, out, Fmi3Instance::get_int32),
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
            FmiSlave::Fmi2 { instance, .. } => instance.get_boolean(vrs, &mut buffer).map_err(text),
            FmiSlave::Fmi3 {
                instance, arrays, ..
            } => read(
                instance,
                arrays,
                vrs,
                &mut buffer,
                Fmi3Instance::get_boolean,
            ),
        };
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
            FmiSlave::Fmi2 { instance, .. } => instance.set_real(vrs, values).map_err(text),
            FmiSlave::Fmi3 {
                instance, arrays, ..
            } => write(
                instance,
                arrays,
                vrs,
                values,
                Fmi3Instance::get_float64,
                Fmi3Instance::set_float64,
            ),
        }
    }

    fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> SlaveResult {
        match self {
            FmiSlave::Fmi2 { instance, .. } => instance.set_integer(vrs, values).map_err(text),
            FmiSlave::Fmi3 {
                instance, arrays, ..
            } => write(
                instance,
                arrays,
                vrs,
                values,
                Fmi3Instance::get_int32,
                Fmi3Instance::set_int32,
            ),
        }
    }

    fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> SlaveResult {
        let (FmiSlave::Fmi2 { ints, .. } | FmiSlave::Fmi3 { ints, .. }) = self;
        let mut buffer = std::mem::take(ints);
        buffer.clear();
        buffer.extend(values.iter().map(|&b| i32::from(b)));
        let r = match self {
            FmiSlave::Fmi2 { instance, .. } => instance.set_boolean(vrs, &buffer).map_err(text),
            FmiSlave::Fmi3 {
                instance, arrays, ..
            } => write(
                instance,
                arrays,
                vrs,
                &buffer,
                Fmi3Instance::get_boolean,
                Fmi3Instance::set_boolean,
            ),
        };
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

    fn get_values(&mut self, vrs: &[u32], out: &mut Values) -> SlaveResult {
        let FmiSlave::Fmi3 {
            instance, arrays, ..
        } = self
        else {
            return Err(format!("FMI 2.0 has no {} variables", out.ty().name()));
        };
        match out {
            Values::Float32(v) => read(instance, arrays, vrs, v, Fmi3Instance::get_float32),
            Values::Int8(v) => read(instance, arrays, vrs, v, Fmi3Instance::get_int8),
            Values::UInt8(v) => read(instance, arrays, vrs, v, Fmi3Instance::get_uint8),
            Values::Int16(v) => read(instance, arrays, vrs, v, Fmi3Instance::get_int16),
            Values::UInt16(v) => read(instance, arrays, vrs, v, Fmi3Instance::get_uint16),
            Values::UInt32(v) => read(instance, arrays, vrs, v, Fmi3Instance::get_uint32),
            Values::Int64(v) => read(instance, arrays, vrs, v, Fmi3Instance::get_int64),
            Values::UInt64(v) => read(instance, arrays, vrs, v, Fmi3Instance::get_uint64),
            Values::Binary(v) => {
                *v = instance
                    .get_binary(vrs, crate::limits::MAX_BINARY_BYTES)
                    .map_err(text)?;
                Ok(())
            }
        }
    }

    fn set_values(&mut self, vrs: &[u32], values: &Values) -> SlaveResult {
        let FmiSlave::Fmi3 {
            instance, arrays, ..
        } = self
        else {
            return Err(format!("FMI 2.0 has no {} variables", values.ty().name()));
        };
        use Fmi3Instance as I;
        match values {
            Values::Float32(v) => write(instance, arrays, vrs, v, I::get_float32, I::set_float32),
            Values::Int8(v) => write(instance, arrays, vrs, v, I::get_int8, I::set_int8),
            Values::UInt8(v) => write(instance, arrays, vrs, v, I::get_uint8, I::set_uint8),
            Values::Int16(v) => write(instance, arrays, vrs, v, I::get_int16, I::set_int16),
            Values::UInt16(v) => write(instance, arrays, vrs, v, I::get_uint16, I::set_uint16),
            Values::UInt32(v) => write(instance, arrays, vrs, v, I::get_uint32, I::set_uint32),
            Values::Int64(v) => write(instance, arrays, vrs, v, I::get_int64, I::set_int64),
            Values::UInt64(v) => write(instance, arrays, vrs, v, I::get_uint64, I::set_uint64),
            Values::Binary(v) => {
                let bytes: Vec<&[u8]> = v.iter().map(Vec::as_slice).collect();
                instance.set_binary(vrs, &bytes).map_err(text)
            }
        }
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
