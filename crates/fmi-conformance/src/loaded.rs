//! The one table of an FMU library loaded with dlopen, shared by the suites and the leak
//! check: the library is loaded once, and each interface's entry points are bound from it on
//! demand (a library that lacks one gets an error naming the first missing function).

use crate::Fmi2Api;
use crate::fmi3;
use crate::model_exchange;

/// A shared library loaded with dlopen. It stays loaded as long as this value lives, and the
/// tables bound from it must not outlive it.
pub struct LoadedFmu {
    lib: libloading::Library,
}

/// Binds the symbol `$name` of `$lib` as the function pointer type the target expects.
macro_rules! bind {
    ($lib:ident, $name:literal) => {
        // SAFETY: the symbol has the standard FMI signature of its name (the FMU's export
        // macro asserts it against the official headers).
        *unsafe { $lib.get(concat!($name, "\0").as_bytes()) }
            .map_err(|e| format!("{}: {e}", $name))?
    };
}

impl LoadedFmu {
    /// # Safety
    /// `path` must be a shared library of this project (its functions have the signatures of
    /// the official headers, which its export macros assert).
    pub unsafe fn load(path: &std::path::Path) -> Result<Self, String> {
        // SAFETY: per the function contract.
        let lib = unsafe { libloading::Library::new(path) }
            .map_err(|e| format!("{}: {e}", path.display()))?;
        Ok(LoadedFmu { lib })
    }

    /// The FMI 2.0 common and Co-Simulation entry points.
    pub fn fmi2(&self) -> Result<Fmi2Api, String> {
        let lib = &self.lib;
        Ok(Fmi2Api {
            get_types_platform: bind!(lib, "fmi2GetTypesPlatform"),
            get_version: bind!(lib, "fmi2GetVersion"),
            set_debug_logging: bind!(lib, "fmi2SetDebugLogging"),
            instantiate: bind!(lib, "fmi2Instantiate"),
            free_instance: bind!(lib, "fmi2FreeInstance"),
            setup_experiment: bind!(lib, "fmi2SetupExperiment"),
            enter_initialization_mode: bind!(lib, "fmi2EnterInitializationMode"),
            exit_initialization_mode: bind!(lib, "fmi2ExitInitializationMode"),
            terminate: bind!(lib, "fmi2Terminate"),
            reset: bind!(lib, "fmi2Reset"),
            get_real: bind!(lib, "fmi2GetReal"),
            get_integer: bind!(lib, "fmi2GetInteger"),
            get_boolean: bind!(lib, "fmi2GetBoolean"),
            get_string: bind!(lib, "fmi2GetString"),
            set_real: bind!(lib, "fmi2SetReal"),
            set_integer: bind!(lib, "fmi2SetInteger"),
            set_boolean: bind!(lib, "fmi2SetBoolean"),
            set_string: bind!(lib, "fmi2SetString"),
            get_fmu_state: bind!(lib, "fmi2GetFMUstate"),
            set_fmu_state: bind!(lib, "fmi2SetFMUstate"),
            free_fmu_state: bind!(lib, "fmi2FreeFMUstate"),
            serialized_fmu_state_size: bind!(lib, "fmi2SerializedFMUstateSize"),
            serialize_fmu_state: bind!(lib, "fmi2SerializeFMUstate"),
            deserialize_fmu_state: bind!(lib, "fmi2DeSerializeFMUstate"),
            get_directional_derivative: bind!(lib, "fmi2GetDirectionalDerivative"),
            set_real_input_derivatives: bind!(lib, "fmi2SetRealInputDerivatives"),
            get_real_output_derivatives: bind!(lib, "fmi2GetRealOutputDerivatives"),
            do_step: bind!(lib, "fmi2DoStep"),
            cancel_step: bind!(lib, "fmi2CancelStep"),
            get_status: bind!(lib, "fmi2GetStatus"),
            get_real_status: bind!(lib, "fmi2GetRealStatus"),
            get_integer_status: bind!(lib, "fmi2GetIntegerStatus"),
            get_boolean_status: bind!(lib, "fmi2GetBooleanStatus"),
            get_string_status: bind!(lib, "fmi2GetStringStatus"),
        })
    }

    /// The FMI 2.0 Model Exchange entry points.
    pub fn model_exchange(&self) -> Result<model_exchange::Api, String> {
        let lib = &self.lib;
        Ok(model_exchange::Api {
            enter_event_mode: bind!(lib, "fmi2EnterEventMode"),
            new_discrete_states: bind!(lib, "fmi2NewDiscreteStates"),
            enter_continuous_time_mode: bind!(lib, "fmi2EnterContinuousTimeMode"),
            completed_integrator_step: bind!(lib, "fmi2CompletedIntegratorStep"),
            set_time: bind!(lib, "fmi2SetTime"),
            set_continuous_states: bind!(lib, "fmi2SetContinuousStates"),
            get_event_indicators: bind!(lib, "fmi2GetEventIndicators"),
            get_continuous_states: bind!(lib, "fmi2GetContinuousStates"),
            get_derivatives: bind!(lib, "fmi2GetDerivatives"),
            get_nominals: bind!(lib, "fmi2GetNominalsOfContinuousStates"),
        })
    }

    /// The FMI 3.0 entry points.
    pub fn fmi3(&self) -> Result<fmi3::Api, String> {
        let lib = &self.lib;
        Ok(fmi3::Api {
            get_version: Some(bind!(lib, "fmi3GetVersion")),
            set_debug_logging: Some(bind!(lib, "fmi3SetDebugLogging")),
            instantiate_model_exchange: Some(bind!(lib, "fmi3InstantiateModelExchange")),
            instantiate_co_simulation: Some(bind!(lib, "fmi3InstantiateCoSimulation")),
            instantiate_scheduled_execution: Some(bind!(lib, "fmi3InstantiateScheduledExecution")),
            free_instance: Some(bind!(lib, "fmi3FreeInstance")),
            enter_initialization_mode: Some(bind!(lib, "fmi3EnterInitializationMode")),
            exit_initialization_mode: Some(bind!(lib, "fmi3ExitInitializationMode")),
            enter_event_mode: Some(bind!(lib, "fmi3EnterEventMode")),
            enter_step_mode: Some(bind!(lib, "fmi3EnterStepMode")),
            terminate: Some(bind!(lib, "fmi3Terminate")),
            reset: Some(bind!(lib, "fmi3Reset")),
            get_float32: Some(bind!(lib, "fmi3GetFloat32")),
            get_float64: Some(bind!(lib, "fmi3GetFloat64")),
            get_int32: Some(bind!(lib, "fmi3GetInt32")),
            get_uint64: Some(bind!(lib, "fmi3GetUInt64")),
            get_boolean: Some(bind!(lib, "fmi3GetBoolean")),
            get_string: Some(bind!(lib, "fmi3GetString")),
            set_float64: Some(bind!(lib, "fmi3SetFloat64")),
            set_int32: Some(bind!(lib, "fmi3SetInt32")),
            set_boolean: Some(bind!(lib, "fmi3SetBoolean")),
            set_string: Some(bind!(lib, "fmi3SetString")),
            set_binary: Some(bind!(lib, "fmi3SetBinary")),
            get_fmu_state: Some(bind!(lib, "fmi3GetFMUState")),
            set_fmu_state: Some(bind!(lib, "fmi3SetFMUState")),
            free_fmu_state: Some(bind!(lib, "fmi3FreeFMUState")),
            serialized_fmu_state_size: Some(bind!(lib, "fmi3SerializedFMUStateSize")),
            serialize_fmu_state: Some(bind!(lib, "fmi3SerializeFMUState")),
            deserialize_fmu_state: Some(bind!(lib, "fmi3DeserializeFMUState")),
            get_directional_derivative: Some(bind!(lib, "fmi3GetDirectionalDerivative")),
            get_output_derivatives: Some(bind!(lib, "fmi3GetOutputDerivatives")),
            get_continuous_states: Some(bind!(lib, "fmi3GetContinuousStates")),
            update_discrete_states: Some(bind!(lib, "fmi3UpdateDiscreteStates")),
            get_interval_decimal: Some(bind!(lib, "fmi3GetIntervalDecimal")),
            do_step: Some(bind!(lib, "fmi3DoStep")),
        })
    }

    /// A Model Exchange instance (logging off) with `nx` states; panics with the FMU's
    /// messages if a table cannot be bound or fmi2Instantiate returns NULL.
    pub fn model_exchange_instance(
        &self,
        name: &str,
        guid: &str,
        nx: usize,
    ) -> model_exchange::Instance {
        let api = self.fmi2().unwrap_or_else(|e| panic!("{e}"));
        let me = self.model_exchange().unwrap_or_else(|e| panic!("{e}"));
        model_exchange::Instance::instantiate(api, me, name, guid, nx)
    }
}
