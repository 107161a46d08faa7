//! The FMI 3.0 Co-Simulation conformance suite and its harness (tests only): the entry points as
//! function pointers (`fmi3_api!(crate_name)` for an FMU crate linked into the test), a logging
//! callback that records into a [`LogSink`] (FMI 3.0's callback is not variadic, so no C shim), a
//! checked wrapper over one instance ([`Instance`]), and the checks, one `#[test]` each through
//! `conformance3_tests!(target())`.
//!
//! The suite takes the expected legality of every call in every state from the standard's
//! text (sections 2.3 and 4.2), written out in the checks, not from the layer's table; and it
//! runs the FMI 2.0 interface of the same binary beside the FMI 3.0 one to show both give the
//! same numbers.

use crate::{Fmi2Api, LogEntry, LogSink, Peer};
use fmi_slave::description::ModelDescription;
use fmi_slave::fmi3::sys::*;
use std::ffi::{CStr, CString, c_char, c_void};

mod checks;
pub use checks::*;

/// The FMI 3.0 functions the suite calls, from one FMU (the bindgen typedefs of the official
/// header, so a signature that differs does not compile).
#[derive(Clone, Copy)]
#[allow(missing_docs)]
pub struct Api {
    pub get_version: fmi3GetVersionTYPE,
    pub set_debug_logging: fmi3SetDebugLoggingTYPE,
    pub instantiate_model_exchange: fmi3InstantiateModelExchangeTYPE,
    pub instantiate_co_simulation: fmi3InstantiateCoSimulationTYPE,
    pub instantiate_scheduled_execution: fmi3InstantiateScheduledExecutionTYPE,
    pub free_instance: fmi3FreeInstanceTYPE,
    pub enter_initialization_mode: fmi3EnterInitializationModeTYPE,
    pub exit_initialization_mode: fmi3ExitInitializationModeTYPE,
    pub enter_event_mode: fmi3EnterEventModeTYPE,
    pub enter_step_mode: fmi3EnterStepModeTYPE,
    pub terminate: fmi3TerminateTYPE,
    pub reset: fmi3ResetTYPE,
    pub get_float32: fmi3GetFloat32TYPE,
    pub get_float64: fmi3GetFloat64TYPE,
    pub get_int32: fmi3GetInt32TYPE,
    pub get_uint64: fmi3GetUInt64TYPE,
    pub get_boolean: fmi3GetBooleanTYPE,
    pub get_string: fmi3GetStringTYPE,
    pub set_float64: fmi3SetFloat64TYPE,
    pub set_int32: fmi3SetInt32TYPE,
    pub set_boolean: fmi3SetBooleanTYPE,
    pub set_string: fmi3SetStringTYPE,
    pub set_binary: fmi3SetBinaryTYPE,
    pub get_fmu_state: fmi3GetFMUStateTYPE,
    pub set_fmu_state: fmi3SetFMUStateTYPE,
    pub free_fmu_state: fmi3FreeFMUStateTYPE,
    pub serialized_fmu_state_size: fmi3SerializedFMUStateSizeTYPE,
    pub serialize_fmu_state: fmi3SerializeFMUStateTYPE,
    pub deserialize_fmu_state: fmi3DeserializeFMUStateTYPE,
    pub get_directional_derivative: fmi3GetDirectionalDerivativeTYPE,
    pub get_output_derivatives: fmi3GetOutputDerivativesTYPE,
    pub get_continuous_states: fmi3GetContinuousStatesTYPE,
    pub update_discrete_states: fmi3UpdateDiscreteStatesTYPE,
    pub get_interval_decimal: fmi3GetIntervalDecimalTYPE,
    pub do_step: fmi3DoStepTYPE,
}

/// The [`Api`] of an FMU crate linked into the test (`$c` is its crate name).
#[macro_export]
macro_rules! fmi3_api {
    ($c:ident) => {
        $crate::fmi3::Api {
            get_version: Some($c::fmi3GetVersion),
            set_debug_logging: Some($c::fmi3SetDebugLogging),
            instantiate_model_exchange: Some($c::fmi3InstantiateModelExchange),
            instantiate_co_simulation: Some($c::fmi3InstantiateCoSimulation),
            instantiate_scheduled_execution: Some($c::fmi3InstantiateScheduledExecution),
            free_instance: Some($c::fmi3FreeInstance),
            enter_initialization_mode: Some($c::fmi3EnterInitializationMode),
            exit_initialization_mode: Some($c::fmi3ExitInitializationMode),
            enter_event_mode: Some($c::fmi3EnterEventMode),
            enter_step_mode: Some($c::fmi3EnterStepMode),
            terminate: Some($c::fmi3Terminate),
            reset: Some($c::fmi3Reset),
            get_float32: Some($c::fmi3GetFloat32),
            get_float64: Some($c::fmi3GetFloat64),
            get_int32: Some($c::fmi3GetInt32),
            get_uint64: Some($c::fmi3GetUInt64),
            get_boolean: Some($c::fmi3GetBoolean),
            get_string: Some($c::fmi3GetString),
            set_float64: Some($c::fmi3SetFloat64),
            set_int32: Some($c::fmi3SetInt32),
            set_boolean: Some($c::fmi3SetBoolean),
            set_string: Some($c::fmi3SetString),
            set_binary: Some($c::fmi3SetBinary),
            get_fmu_state: Some($c::fmi3GetFMUState),
            set_fmu_state: Some($c::fmi3SetFMUState),
            free_fmu_state: Some($c::fmi3FreeFMUState),
            serialized_fmu_state_size: Some($c::fmi3SerializedFMUStateSize),
            serialize_fmu_state: Some($c::fmi3SerializeFMUState),
            deserialize_fmu_state: Some($c::fmi3DeserializeFMUState),
            get_directional_derivative: Some($c::fmi3GetDirectionalDerivative),
            get_output_derivatives: Some($c::fmi3GetOutputDerivatives),
            get_continuous_states: Some($c::fmi3GetContinuousStates),
            update_discrete_states: Some($c::fmi3UpdateDiscreteStates),
            get_interval_decimal: Some($c::fmi3GetIntervalDecimal),
            do_step: Some($c::fmi3DoStep),
        }
    };
}

/// fmi3OK.
pub const OK: fmi3Status = fmi3Status_fmi3OK;
/// fmi3Warning.
pub const WARNING: fmi3Status = fmi3Status_fmi3Warning;
/// fmi3Error.
pub const ERROR: fmi3Status = fmi3Status_fmi3Error;

fn lossy(p: *const c_char) -> String {
    if p.is_null() {
        "<NULL>".into()
    } else {
        // SAFETY: the FMU passes NUL-terminated strings (FMI 3.0 fmi3LogMessageCallback).
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    }
}

/// The harness's fmi3LogMessageCallback: records into the [`LogSink`] that `env` points to.
///
/// # Safety
/// `env` is NULL or the `LogSink` given as instanceEnvironment, alive while the instance is.
pub unsafe extern "C" fn log_message(
    env: fmi3InstanceEnvironment,
    status: fmi3Status,
    category: fmi3String,
    message: fmi3String,
) {
    if env.is_null() {
        return;
    }
    // SAFETY: env is the LogSink handed to fmi3InstantiateCoSimulation, alive meanwhile.
    let sink = unsafe { &*(env as *const LogSink) };
    sink.push(LogEntry {
        instance: String::new(),
        status,
        category: lossy(category),
        format: String::new(),
        text: lossy(message),
    });
}

/// What an fmi3DoStep returned through its pointers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepReport {
    /// The status.
    pub status: fmi3Status,
    /// eventHandlingNeeded.
    pub event_handling_needed: bool,
    /// terminateSimulation.
    pub terminate_simulation: bool,
    /// earlyReturn.
    pub early_return: bool,
    /// lastSuccessfulTime.
    pub last_successful_time: f64,
}

/// How an instance is made (the arguments of fmi3InstantiateCoSimulation the suite varies).
#[derive(Clone, Copy, Debug)]
pub struct Instantiation<'a> {
    /// instanceName.
    pub name: &'a str,
    /// instantiationToken (None: NULL).
    pub token: Option<&'a str>,
    /// loggingOn.
    pub logging_on: bool,
    /// eventModeUsed.
    pub event_mode_used: bool,
    /// earlyReturnAllowed.
    pub early_return_allowed: bool,
    /// The requiredIntermediateVariables.
    pub required: &'a [u32],
    /// Whether the logging callback is given (false: NULL).
    pub with_logger: bool,
}

/// fmi3InstantiateCoSimulation with `how`, logging into `sink`; NULL when the FMU refused.
pub fn instantiate(api: &Api, how: Instantiation, sink: &LogSink) -> fmi3Instance {
    let name = CString::new(how.name).unwrap();
    let token = how.token.map(|t| CString::new(t).unwrap());
    // SAFETY: every pointer is valid for the call; the sink outlives the instance (the caller
    // keeps it beside the handle).
    unsafe {
        (api.instantiate_co_simulation.unwrap())(
            name.as_ptr(),
            token.as_ref().map_or(std::ptr::null(), |t| t.as_ptr()),
            std::ptr::null(),
            false,
            how.logging_on,
            how.event_mode_used,
            how.early_return_allowed,
            how.required.as_ptr(),
            how.required.len(),
            sink as *const LogSink as *mut c_void,
            if how.with_logger {
                Some(log_message)
            } else {
                None
            },
            None,
        )
    }
}

/// What an FMU that needs a peer (RigProxy: a DCP slave) does to a fresh FMI 3.0 instance:
/// point it at a new peer, kept in the slot until the instance is freed.
pub type Prepare = fn(&Instance, &mut Option<Peer>);

/// One FMI 3.0 Co-Simulation instance, freed on drop (before its peer); every method is one C
/// call.
pub struct Instance {
    /// The FMU's entry points.
    pub api: Api,
    /// The instance.
    pub c: fmi3Instance,
    /// Its messages.
    pub log: Box<LogSink>,
    prepare: Option<Prepare>,
    peer: std::sync::Mutex<Option<Peer>>,
}

impl Instance {
    /// A new instance (loggingOn false), panicking with the log when the FMU refuses.
    pub fn new(api: Api, name: &str, token: &str) -> Instance {
        Instance::with(
            api,
            Instantiation {
                name,
                token: Some(token),
                logging_on: false,
                event_mode_used: false,
                early_return_allowed: false,
                required: &[],
                with_logger: true,
            },
        )
        .unwrap_or_else(|log| panic!("fmi3InstantiateCoSimulation failed:\n{}", log.dump()))
    }

    /// A new instance made as `how` says, or the log of the refusal.
    pub fn with(api: Api, how: Instantiation) -> Result<Instance, Box<LogSink>> {
        let log = LogSink::new();
        let c = instantiate(&api, how, &log);
        if c.is_null() {
            Err(log)
        } else {
            Ok(Instance {
                api,
                c,
                log,
                prepare: None,
                peer: std::sync::Mutex::new(None),
            })
        }
    }

    /// The instance with `prepare` run on it now and after every fmi3Reset that succeeds.
    pub fn prepared_with(mut self, prepare: Option<Prepare>) -> Self {
        self.prepare = prepare;
        self.run_prepare();
        self
    }

    fn run_prepare(&self) {
        if let Some(p) = self.prepare {
            let mut peer = self.peer.lock().unwrap_or_else(|e| e.into_inner());
            p(self, &mut peer);
        }
    }

    /// fmi3EnterInitializationMode(no tolerance, `start`, stop time if given).
    pub fn enter_init(&self, start: f64, stop: Option<f64>) -> fmi3Status {
        // SAFETY: a live instance.
        unsafe {
            (self.api.enter_initialization_mode.unwrap())(
                self.c,
                false,
                0.0,
                start,
                stop.is_some(),
                stop.unwrap_or(0.0),
            )
        }
    }

    /// fmi3ExitInitializationMode.
    pub fn exit_init(&self) -> fmi3Status {
        // SAFETY: a live instance.
        unsafe { (self.api.exit_initialization_mode.unwrap())(self.c) }
    }

    /// Enter and exit initialisation at `start`, asserting both succeed.
    pub fn initialize(&self, start: f64) {
        assert_eq!(self.enter_init(start, None), OK, "{}", self.log.dump());
        assert_eq!(self.exit_init(), OK, "{}", self.log.dump());
    }

    /// fmi3Terminate.
    pub fn terminate(&self) -> fmi3Status {
        // SAFETY: a live instance.
        unsafe { (self.api.terminate.unwrap())(self.c) }
    }

    /// fmi3Reset; the `prepare` hook runs again when it returns crate::OK.
    pub fn reset(&self) -> fmi3Status {
        // SAFETY: a live instance.
        let st = unsafe { (self.api.reset.unwrap())(self.c) };
        if st == OK {
            self.run_prepare();
        }
        st
    }

    /// fmi3DoStep(t, h).
    pub fn do_step(&self, t: f64, h: f64) -> StepReport {
        let (mut event, mut term, mut early, mut last) = (true, true, true, f64::NAN);
        // SAFETY: a live instance and four writable outputs.
        let status = unsafe {
            (self.api.do_step.unwrap())(
                self.c, t, h, false, &mut event, &mut term, &mut early, &mut last,
            )
        };
        StepReport {
            status,
            event_handling_needed: event,
            terminate_simulation: term,
            early_return: early,
            last_successful_time: last,
        }
    }

    /// fmi3GetFloat64 of `vrs`.
    pub fn get_f64(&self, vrs: &[u32]) -> Result<Vec<f64>, fmi3Status> {
        let mut out = vec![f64::NAN; vrs.len()];
        // SAFETY: a live instance; both arrays as long as the counts say.
        let st = unsafe {
            (self.api.get_float64.unwrap())(
                self.c,
                vrs.as_ptr(),
                vrs.len(),
                out.as_mut_ptr(),
                out.len(),
            )
        };
        if st == OK || st == WARNING {
            Ok(out)
        } else {
            Err(st)
        }
    }

    /// fmi3SetFloat64 of `vrs` to `values`.
    pub fn set_f64(&self, vrs: &[u32], values: &[f64]) -> fmi3Status {
        // SAFETY: a live instance; both arrays as long as the counts say.
        unsafe {
            (self.api.set_float64.unwrap())(
                self.c,
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
                values.len(),
            )
        }
    }

    /// fmi3GetInt32 of `vrs`.
    pub fn get_i32(&self, vrs: &[u32]) -> Result<Vec<i32>, fmi3Status> {
        let mut out = vec![0; vrs.len()];
        // SAFETY: as for get_f64.
        let st = unsafe {
            (self.api.get_int32.unwrap())(
                self.c,
                vrs.as_ptr(),
                vrs.len(),
                out.as_mut_ptr(),
                out.len(),
            )
        };
        if st == OK { Ok(out) } else { Err(st) }
    }

    /// fmi3SetInt32.
    pub fn set_i32(&self, vrs: &[u32], values: &[i32]) -> fmi3Status {
        // SAFETY: as for set_f64.
        unsafe {
            (self.api.set_int32.unwrap())(
                self.c,
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
                values.len(),
            )
        }
    }

    /// fmi3GetBoolean of `vrs`.
    pub fn get_bool(&self, vrs: &[u32]) -> Result<Vec<bool>, fmi3Status> {
        let mut out = vec![false; vrs.len()];
        // SAFETY: as for get_f64.
        let st = unsafe {
            (self.api.get_boolean.unwrap())(
                self.c,
                vrs.as_ptr(),
                vrs.len(),
                out.as_mut_ptr(),
                out.len(),
            )
        };
        if st == OK { Ok(out) } else { Err(st) }
    }

    /// fmi3SetBoolean.
    pub fn set_bool(&self, vrs: &[u32], values: &[bool]) -> fmi3Status {
        // SAFETY: as for set_f64.
        unsafe {
            (self.api.set_boolean.unwrap())(
                self.c,
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
                values.len(),
            )
        }
    }

    /// fmi3GetString of `vrs`, copied out.
    pub fn get_str(&self, vrs: &[u32]) -> Result<Vec<String>, fmi3Status> {
        let mut out: Vec<fmi3String> = vec![std::ptr::null(); vrs.len()];
        // SAFETY: as for get_f64; the strings are copied before the next call.
        let st = unsafe {
            (self.api.get_string.unwrap())(
                self.c,
                vrs.as_ptr(),
                vrs.len(),
                out.as_mut_ptr(),
                out.len(),
            )
        };
        if st != OK {
            return Err(st);
        }
        Ok(out.into_iter().map(lossy).collect())
    }

    /// fmi3SetString.
    pub fn set_str(&self, vrs: &[u32], values: &[&str]) -> fmi3Status {
        let owned: Vec<CString> = values.iter().map(|v| CString::new(*v).unwrap()).collect();
        let ptrs: Vec<fmi3String> = owned.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: as for set_f64; the strings outlive the call.
        unsafe {
            (self.api.set_string.unwrap())(
                self.c,
                vrs.as_ptr(),
                vrs.len(),
                ptrs.as_ptr(),
                ptrs.len(),
            )
        }
    }

    /// fmi3GetFMUState into a new state.
    pub fn get_state(&self) -> Result<fmi3FMUState, fmi3Status> {
        let mut s: fmi3FMUState = std::ptr::null_mut();
        // SAFETY: a live instance and a writable state slot.
        let st = unsafe { (self.api.get_fmu_state.unwrap())(self.c, &mut s) };
        if st == OK { Ok(s) } else { Err(st) }
    }

    // The state pointer is opaque to the caller and checked by the FMU (junk is legitimate
    // test input), so these wrappers stay safe to call.
    /// fmi3SetFMUState.
    #[allow(clippy::not_unsafe_ptr_arg_deref)]
    pub fn set_state(&self, s: fmi3FMUState) -> fmi3Status {
        // SAFETY: a live instance and a state of it.
        unsafe { (self.api.set_fmu_state.unwrap())(self.c, s) }
    }

    // The state pointer is opaque to the caller and checked by the FMU (junk is legitimate
    // test input), so these wrappers stay safe to call.
    /// fmi3FreeFMUState.
    #[allow(clippy::not_unsafe_ptr_arg_deref)]
    pub fn free_state(&self, s: &mut fmi3FMUState) -> fmi3Status {
        // SAFETY: a live instance and a state of it (or NULL).
        unsafe { (self.api.free_fmu_state.unwrap())(self.c, s) }
    }

    // The state pointer is opaque to the caller and checked by the FMU (junk is legitimate
    // test input), so these wrappers stay safe to call.
    /// fmi3SerializedFMUStateSize and fmi3SerializeFMUState.
    #[allow(clippy::not_unsafe_ptr_arg_deref)]
    pub fn serialize(&self, s: fmi3FMUState) -> Result<Vec<u8>, fmi3Status> {
        let mut size = 0usize;
        // SAFETY: a live instance, a state of it, a writable size.
        let st = unsafe { (self.api.serialized_fmu_state_size.unwrap())(self.c, s, &mut size) };
        if st != OK {
            return Err(st);
        }
        let mut bytes = vec![0u8; size];
        // SAFETY: the buffer holds `size` bytes.
        let st =
            unsafe { (self.api.serialize_fmu_state.unwrap())(self.c, s, bytes.as_mut_ptr(), size) };
        if st == OK { Ok(bytes) } else { Err(st) }
    }

    /// fmi3DeserializeFMUState into a new state.
    pub fn deserialize(&self, bytes: &[u8]) -> Result<fmi3FMUState, fmi3Status> {
        let mut s: fmi3FMUState = std::ptr::null_mut();
        // SAFETY: a live instance, `bytes.len()` readable bytes, a writable state slot.
        let st = unsafe {
            (self.api.deserialize_fmu_state.unwrap())(self.c, bytes.as_ptr(), bytes.len(), &mut s)
        };
        if st == OK { Ok(s) } else { Err(st) }
    }

    /// fmi3SetDebugLogging(on, categories).
    pub fn set_debug_logging(&self, on: bool, categories: &[&str]) -> fmi3Status {
        let owned: Vec<CString> = categories
            .iter()
            .map(|c| CString::new(*c).unwrap())
            .collect();
        let ptrs: Vec<fmi3String> = owned.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: a live instance; `ptrs` holds as many strings as it says (NULL when none).
        unsafe {
            (self.api.set_debug_logging.unwrap())(
                self.c,
                on,
                ptrs.len(),
                if ptrs.is_empty() {
                    std::ptr::null()
                } else {
                    ptrs.as_ptr()
                },
            )
        }
    }

    /// Whether the log has a message containing every needle.
    pub fn logged(&self, needles: &[&str]) -> bool {
        self.log.find(needles).is_some()
    }

    /// Asserts `status` is fmi3Error and an error message contains every needle.
    pub fn assert_error(&self, status: fmi3Status, needles: &[&str]) {
        assert_eq!(
            status,
            ERROR,
            "expected fmi3Error; log:\n{}",
            self.log.dump()
        );
        let e = self
            .log
            .find(needles)
            .unwrap_or_else(|| panic!("no message with {needles:?}; log:\n{}", self.log.dump()));
        assert_eq!(e.status, ERROR, "{e:?}");
        assert_eq!(e.category, "logStatusError", "{e:?}");
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        // SAFETY: the instance is live and freed once.
        unsafe { (self.api.free_instance.unwrap())(self.c) }
    }
}

/// The FMU under test: its FMI 3.0 entry points, the FMI 2.0 ones of the same binary (the
/// suite compares them) and the variable table.
#[derive(Clone, Copy)]
pub struct Target {
    /// The FMI 3.0 entry points.
    pub api: Api,
    /// The FMI 2.0 entry points of the same FMU.
    pub fmi2: Fmi2Api,
    /// Its variable table (FMI 2.0 value references; the suite maps them).
    pub description: ModelDescription,
    /// The communication step of the checks (s).
    pub step: f64,
    /// For an FMU that needs a peer: run on every FMI 3.0 instance the suite makes, after
    /// instantiation and after every fmi3Reset.
    pub prepare: Option<Prepare>,
    /// The same for the FMI 2.0 instances the suite compares with.
    pub prepare2: Option<crate::Prepare>,
    /// The variables the hooks give each instance a value of its own (a peer's port): read
    /// through both interfaces, but not compared.
    pub own_per_instance: &'static [&'static str],
}

impl Target {
    /// The target of an FMU that needs nothing but its entry points.
    pub fn new(api: Api, fmi2: Fmi2Api, description: ModelDescription, step: f64) -> Self {
        Target {
            api,
            fmi2,
            description,
            step,
            prepare: None,
            prepare2: None,
            own_per_instance: &[],
        }
    }

    /// A fresh instance named `name`, prepared as the target says.
    pub fn instance(&self, name: &str) -> Instance {
        Instance::new(self.api, name, self.description.guid).prepared_with(self.prepare)
    }

    /// A fresh instance made as `how` says, prepared as the target says.
    pub fn instance_with(&self, how: Instantiation) -> Result<Instance, Box<LogSink>> {
        Instance::with(self.api, how).map(|s| s.prepared_with(self.prepare))
    }

    /// A fresh FMI 2.0 instance of the same FMU, prepared as the target says.
    pub fn fmi2_instance(&self, name: &str) -> crate::Instance {
        let s = crate::Instance::new(self.fmi2, name, self.description.guid);
        match self.prepare2 {
            Some(p) => s.prepared_with(p),
            None => s,
        }
    }
}

/// One `#[test]` per check of the FMI 3.0 suite for `$target` (an expression of type
/// [`Target`]).
#[macro_export]
macro_rules! conformance3_tests {
    ($target:expr) => {
        $crate::conformance3_tests!(@each $target;
            fmi3_version_and_instantiation fmi3_state_table
            fmi3_an_error_leads_to_terminated_and_reset_recovers
            fmi3_value_references_follow_the_offset_rule fmi3_time_is_the_independent_variable
            fmi3_counts_and_null_pointers_are_checked fmi3_do_step_reports_a_completed_step
            fmi3_runs_bit_for_bit_like_fmi2 fmi3_fmu_state_round_trips_bit_for_bit
            fmi3_logging_follows_logging_on_and_set_debug_logging
            fmi3_types_and_capabilities_the_model_lacks_are_refused
            fmi3_random_call_sequences_follow_the_state_table);
    };
    (@each $target:expr; $($check:ident)*) => {
        $(
            #[test]
            fn $check() {
                $crate::fmi3::$check(&$target);
            }
        )*
    };
}
