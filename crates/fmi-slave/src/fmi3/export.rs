//! `export_fmi3!(Model)` defines every FMI 3.0 entry point of an FMU cdylib (all of
//! fmi3Functions.h) as a `#[no_mangle] extern "C"` function forwarding to the FMI 3.0 front
//! end or to the functions it shares with FMI 2.0 in the dispatch (through the hidden
//! `fmi_slave::__private`), and asserts at compile time
//! that each signature equals the bindgen typedef of the official FMI 3.0.2 headers. It sits
//! beside `export_fmi2!` in the same module (its imports carry other names).

/// Defines the FMU's FMI 3.0 entry points for the model type `$model` (module documentation).
#[macro_export]
macro_rules! export_fmi3 {
    ($model:ty) => {
        use $crate::__private::dispatch as __d3;
        use $crate::__private::fmi3 as __api3;
        use $crate::__private::fmi3 as __f3;
        use $crate::fmi3::sys as __s3;
        use $crate::__private::value_type as __vt3;

        $crate::export_fmi3!(@fn fmi3GetVersion [fmi3GetVersionTYPE] () -> *const ::std::ffi::c_char
            => __api3::version());
        $crate::export_fmi3!(@unsafe_fn fmi3SetDebugLogging [fmi3SetDebugLoggingTYPE] (c: __s3::fmi3Instance, on: __s3::fmi3Boolean, n: usize, cats: *const __s3::fmi3String) -> __s3::fmi3Status
            => __d3::set_debug_logging::<$model, __f3::Rules>(c, "fmi3SetDebugLogging", __f3::Call::SetDebugLogging, on, n, cats));
        $crate::export_fmi3!(@unsafe_fn fmi3InstantiateModelExchange [fmi3InstantiateModelExchangeTYPE] (name: __s3::fmi3String, token: __s3::fmi3String, res: __s3::fmi3String, vis: __s3::fmi3Boolean, log: __s3::fmi3Boolean, env: __s3::fmi3InstanceEnvironment, msg: __s3::fmi3LogMessageCallback) -> __s3::fmi3Instance
            => __api3::instantiate_other::<$model>("fmi3InstantiateModelExchange", "ModelExchange", env, msg));
        $crate::export_fmi3!(@unsafe_fn fmi3InstantiateCoSimulation [fmi3InstantiateCoSimulationTYPE] (name: __s3::fmi3String, token: __s3::fmi3String, res: __s3::fmi3String, vis: __s3::fmi3Boolean, log: __s3::fmi3Boolean, event: __s3::fmi3Boolean, early: __s3::fmi3Boolean, req: *const __s3::fmi3ValueReference, nreq: usize, env: __s3::fmi3InstanceEnvironment, msg: __s3::fmi3LogMessageCallback, update: __s3::fmi3IntermediateUpdateCallback) -> __s3::fmi3Instance
            => __api3::instantiate_co_simulation::<$model>(name, token, res, vis, log, event, early, req, nreq, env, msg, update));
        $crate::export_fmi3!(@unsafe_fn fmi3InstantiateScheduledExecution [fmi3InstantiateScheduledExecutionTYPE] (name: __s3::fmi3String, token: __s3::fmi3String, res: __s3::fmi3String, vis: __s3::fmi3Boolean, log: __s3::fmi3Boolean, env: __s3::fmi3InstanceEnvironment, msg: __s3::fmi3LogMessageCallback, clock: __s3::fmi3ClockUpdateCallback, lock: __s3::fmi3LockPreemptionCallback, unlock: __s3::fmi3UnlockPreemptionCallback) -> __s3::fmi3Instance
            => __api3::instantiate_other::<$model>("fmi3InstantiateScheduledExecution", "ScheduledExecution", env, msg));
        $crate::export_fmi3!(@unsafe_fn fmi3FreeInstance [fmi3FreeInstanceTYPE] (c: __s3::fmi3Instance) -> ()
            => __d3::free_instance::<$model, __f3::Rules>(c, "fmi3FreeInstance"));
        $crate::export_fmi3!(@unsafe_fn fmi3EnterInitializationMode [fmi3EnterInitializationModeTYPE] (c: __s3::fmi3Instance, td: __s3::fmi3Boolean, tol: __s3::fmi3Float64, t0: __s3::fmi3Float64, sd: __s3::fmi3Boolean, t1: __s3::fmi3Float64) -> __s3::fmi3Status
            => __api3::enter_initialization_mode::<$model>(c, td, tol, t0, sd, t1));
        $crate::export_fmi3!(@unsafe_fn fmi3ExitInitializationMode [fmi3ExitInitializationModeTYPE] (c: __s3::fmi3Instance) -> __s3::fmi3Status
            => __api3::exit_initialization_mode::<$model>(c));
        $crate::export_fmi3!(@unsafe_fn fmi3Terminate [fmi3TerminateTYPE] (c: __s3::fmi3Instance) -> __s3::fmi3Status
            => __d3::terminate::<$model, __f3::Rules>(c, "fmi3Terminate", __f3::Call::Terminate));
        $crate::export_fmi3!(@unsafe_fn fmi3Reset [fmi3ResetTYPE] (c: __s3::fmi3Instance) -> __s3::fmi3Status
            => __d3::reset::<$model, __f3::Rules>(c, "fmi3Reset", __f3::Call::Reset));
        $crate::export_fmi3!(@unsafe_fn fmi3GetFloat32 [fmi3GetFloat32TYPE] (c: __s3::fmi3Instance, vr: *const __s3::fmi3ValueReference, n: usize, _v: *mut __s3::fmi3Float32, _nv: usize) -> __s3::fmi3Status
            => __api3::no_variables::<$model>(c, "fmi3GetFloat32", __f3::Call::Get, "Float32", vr, n));
        $crate::export_fmi3!(@unsafe_fn fmi3GetFloat64 [fmi3GetFloat64TYPE] (c: __s3::fmi3Instance, vr: *const __s3::fmi3ValueReference, n: usize, v: *mut __s3::fmi3Float64, nv: usize) -> __s3::fmi3Status
            => __api3::get::<$model, __vt3::Real>(c, "fmi3GetFloat64", vr, n, v, nv));
        $crate::export_fmi3!(@unsafe_fn fmi3GetInt8 [fmi3GetInt8TYPE] (c: __s3::fmi3Instance, vr: *const __s3::fmi3ValueReference, n: usize, _v: *mut __s3::fmi3Int8, _nv: usize) -> __s3::fmi3Status
            => __api3::no_variables::<$model>(c, "fmi3GetInt8", __f3::Call::Get, "Int8", vr, n));
        $crate::export_fmi3!(@unsafe_fn fmi3GetUInt8 [fmi3GetUInt8TYPE] (c: __s3::fmi3Instance, vr: *const __s3::fmi3ValueReference, n: usize, _v: *mut __s3::fmi3UInt8, _nv: usize) -> __s3::fmi3Status
            => __api3::no_variables::<$model>(c, "fmi3GetUInt8", __f3::Call::Get, "UInt8", vr, n));
        $crate::export_fmi3!(@unsafe_fn fmi3GetInt16 [fmi3GetInt16TYPE] (c: __s3::fmi3Instance, vr: *const __s3::fmi3ValueReference, n: usize, _v: *mut __s3::fmi3Int16, _nv: usize) -> __s3::fmi3Status
            => __api3::no_variables::<$model>(c, "fmi3GetInt16", __f3::Call::Get, "Int16", vr, n));
        $crate::export_fmi3!(@unsafe_fn fmi3GetUInt16 [fmi3GetUInt16TYPE] (c: __s3::fmi3Instance, vr: *const __s3::fmi3ValueReference, n: usize, _v: *mut __s3::fmi3UInt16, _nv: usize) -> __s3::fmi3Status
            => __api3::no_variables::<$model>(c, "fmi3GetUInt16", __f3::Call::Get, "UInt16", vr, n));
        $crate::export_fmi3!(@unsafe_fn fmi3GetInt32 [fmi3GetInt32TYPE] (c: __s3::fmi3Instance, vr: *const __s3::fmi3ValueReference, n: usize, v: *mut __s3::fmi3Int32, nv: usize) -> __s3::fmi3Status
            => __api3::get::<$model, __vt3::Integer>(c, "fmi3GetInt32", vr, n, v, nv));
        $crate::export_fmi3!(@unsafe_fn fmi3GetUInt32 [fmi3GetUInt32TYPE] (c: __s3::fmi3Instance, vr: *const __s3::fmi3ValueReference, n: usize, _v: *mut __s3::fmi3UInt32, _nv: usize) -> __s3::fmi3Status
            => __api3::no_variables::<$model>(c, "fmi3GetUInt32", __f3::Call::Get, "UInt32", vr, n));
        $crate::export_fmi3!(@unsafe_fn fmi3GetInt64 [fmi3GetInt64TYPE] (c: __s3::fmi3Instance, vr: *const __s3::fmi3ValueReference, n: usize, _v: *mut __s3::fmi3Int64, _nv: usize) -> __s3::fmi3Status
            => __api3::no_variables::<$model>(c, "fmi3GetInt64", __f3::Call::Get, "Int64", vr, n));
        $crate::export_fmi3!(@unsafe_fn fmi3GetUInt64 [fmi3GetUInt64TYPE] (c: __s3::fmi3Instance, vr: *const __s3::fmi3ValueReference, n: usize, _v: *mut __s3::fmi3UInt64, _nv: usize) -> __s3::fmi3Status
            => __api3::no_variables::<$model>(c, "fmi3GetUInt64", __f3::Call::Get, "UInt64", vr, n));
        $crate::export_fmi3!(@unsafe_fn fmi3GetBoolean [fmi3GetBooleanTYPE] (c: __s3::fmi3Instance, vr: *const __s3::fmi3ValueReference, n: usize, v: *mut __s3::fmi3Boolean, nv: usize) -> __s3::fmi3Status
            => __api3::get::<$model, __api3::Boolean>(c, "fmi3GetBoolean", vr, n, v, nv));
        $crate::export_fmi3!(@unsafe_fn fmi3GetString [fmi3GetStringTYPE] (c: __s3::fmi3Instance, vr: *const __s3::fmi3ValueReference, n: usize, v: *mut __s3::fmi3String, nv: usize) -> __s3::fmi3Status
            => __api3::get::<$model, __vt3::Str>(c, "fmi3GetString", vr, n, v, nv));
        $crate::export_fmi3!(@unsafe_fn fmi3GetBinary [fmi3GetBinaryTYPE] (c: __s3::fmi3Instance, vr: *const __s3::fmi3ValueReference, n: usize, _s: *mut usize, _v: *mut __s3::fmi3Binary, _nv: usize) -> __s3::fmi3Status
            => __api3::no_variables::<$model>(c, "fmi3GetBinary", __f3::Call::Get, "Binary", vr, n));
        $crate::export_fmi3!(@unsafe_fn fmi3GetClock [fmi3GetClockTYPE] (c: __s3::fmi3Instance, vr: *const __s3::fmi3ValueReference, n: usize, _v: *mut __s3::fmi3Clock) -> __s3::fmi3Status
            => __api3::no_variables::<$model>(c, "fmi3GetClock", __f3::Call::Unsupported, "Clock", vr, n));
        $crate::export_fmi3!(@unsafe_fn fmi3SetFloat32 [fmi3SetFloat32TYPE] (c: __s3::fmi3Instance, vr: *const __s3::fmi3ValueReference, n: usize, _v: *const __s3::fmi3Float32, _nv: usize) -> __s3::fmi3Status
            => __api3::no_variables::<$model>(c, "fmi3SetFloat32", __f3::Call::Set, "Float32", vr, n));
        $crate::export_fmi3!(@unsafe_fn fmi3SetFloat64 [fmi3SetFloat64TYPE] (c: __s3::fmi3Instance, vr: *const __s3::fmi3ValueReference, n: usize, v: *const __s3::fmi3Float64, nv: usize) -> __s3::fmi3Status
            => __api3::set::<$model, __vt3::Real>(c, "fmi3SetFloat64", vr, n, v, nv, __api3::decode::real));
        $crate::export_fmi3!(@unsafe_fn fmi3SetInt8 [fmi3SetInt8TYPE] (c: __s3::fmi3Instance, vr: *const __s3::fmi3ValueReference, n: usize, _v: *const __s3::fmi3Int8, _nv: usize) -> __s3::fmi3Status
            => __api3::no_variables::<$model>(c, "fmi3SetInt8", __f3::Call::Set, "Int8", vr, n));
        $crate::export_fmi3!(@unsafe_fn fmi3SetUInt8 [fmi3SetUInt8TYPE] (c: __s3::fmi3Instance, vr: *const __s3::fmi3ValueReference, n: usize, _v: *const __s3::fmi3UInt8, _nv: usize) -> __s3::fmi3Status
            => __api3::no_variables::<$model>(c, "fmi3SetUInt8", __f3::Call::Set, "UInt8", vr, n));
        $crate::export_fmi3!(@unsafe_fn fmi3SetInt16 [fmi3SetInt16TYPE] (c: __s3::fmi3Instance, vr: *const __s3::fmi3ValueReference, n: usize, _v: *const __s3::fmi3Int16, _nv: usize) -> __s3::fmi3Status
            => __api3::no_variables::<$model>(c, "fmi3SetInt16", __f3::Call::Set, "Int16", vr, n));
        $crate::export_fmi3!(@unsafe_fn fmi3SetUInt16 [fmi3SetUInt16TYPE] (c: __s3::fmi3Instance, vr: *const __s3::fmi3ValueReference, n: usize, _v: *const __s3::fmi3UInt16, _nv: usize) -> __s3::fmi3Status
            => __api3::no_variables::<$model>(c, "fmi3SetUInt16", __f3::Call::Set, "UInt16", vr, n));
        $crate::export_fmi3!(@unsafe_fn fmi3SetInt32 [fmi3SetInt32TYPE] (c: __s3::fmi3Instance, vr: *const __s3::fmi3ValueReference, n: usize, v: *const __s3::fmi3Int32, nv: usize) -> __s3::fmi3Status
            => __api3::set::<$model, __vt3::Integer>(c, "fmi3SetInt32", vr, n, v, nv, __api3::decode::integer));
        $crate::export_fmi3!(@unsafe_fn fmi3SetUInt32 [fmi3SetUInt32TYPE] (c: __s3::fmi3Instance, vr: *const __s3::fmi3ValueReference, n: usize, _v: *const __s3::fmi3UInt32, _nv: usize) -> __s3::fmi3Status
            => __api3::no_variables::<$model>(c, "fmi3SetUInt32", __f3::Call::Set, "UInt32", vr, n));
        $crate::export_fmi3!(@unsafe_fn fmi3SetInt64 [fmi3SetInt64TYPE] (c: __s3::fmi3Instance, vr: *const __s3::fmi3ValueReference, n: usize, _v: *const __s3::fmi3Int64, _nv: usize) -> __s3::fmi3Status
            => __api3::no_variables::<$model>(c, "fmi3SetInt64", __f3::Call::Set, "Int64", vr, n));
        $crate::export_fmi3!(@unsafe_fn fmi3SetUInt64 [fmi3SetUInt64TYPE] (c: __s3::fmi3Instance, vr: *const __s3::fmi3ValueReference, n: usize, _v: *const __s3::fmi3UInt64, _nv: usize) -> __s3::fmi3Status
            => __api3::no_variables::<$model>(c, "fmi3SetUInt64", __f3::Call::Set, "UInt64", vr, n));
        $crate::export_fmi3!(@unsafe_fn fmi3SetBoolean [fmi3SetBooleanTYPE] (c: __s3::fmi3Instance, vr: *const __s3::fmi3ValueReference, n: usize, v: *const __s3::fmi3Boolean, nv: usize) -> __s3::fmi3Status
            => __api3::set::<$model, __api3::Boolean>(c, "fmi3SetBoolean", vr, n, v, nv, __api3::decode::boolean));
        $crate::export_fmi3!(@unsafe_fn fmi3SetString [fmi3SetStringTYPE] (c: __s3::fmi3Instance, vr: *const __s3::fmi3ValueReference, n: usize, v: *const __s3::fmi3String, nv: usize) -> __s3::fmi3Status
            => __api3::set::<$model, __vt3::Str>(c, "fmi3SetString", vr, n, v, nv, __api3::decode::string));
        $crate::export_fmi3!(@unsafe_fn fmi3SetBinary [fmi3SetBinaryTYPE] (c: __s3::fmi3Instance, vr: *const __s3::fmi3ValueReference, n: usize, _s: *const usize, _v: *const __s3::fmi3Binary, _nv: usize) -> __s3::fmi3Status
            => __api3::no_variables::<$model>(c, "fmi3SetBinary", __f3::Call::Set, "Binary", vr, n));
        $crate::export_fmi3!(@unsafe_fn fmi3SetClock [fmi3SetClockTYPE] (c: __s3::fmi3Instance, vr: *const __s3::fmi3ValueReference, n: usize, _v: *const __s3::fmi3Clock) -> __s3::fmi3Status
            => __api3::no_variables::<$model>(c, "fmi3SetClock", __f3::Call::Unsupported, "Clock", vr, n));
        $crate::export_fmi3!(@unsafe_fn fmi3GetNumberOfVariableDependencies [fmi3GetNumberOfVariableDependenciesTYPE] (c: __s3::fmi3Instance, _vr: __s3::fmi3ValueReference, _n: *mut usize) -> __s3::fmi3Status
            => __d3::unsupported::<$model, __f3::Rules>(c, "fmi3GetNumberOfVariableDependencies", __f3::Call::Unsupported, "providesPerElementDependencies is false (the dependencies are those of ModelStructure)"));
        $crate::export_fmi3!(@unsafe_fn fmi3GetVariableDependencies [fmi3GetVariableDependenciesTYPE] (c: __s3::fmi3Instance, _d: __s3::fmi3ValueReference, _ed: *mut usize, _i: *mut __s3::fmi3ValueReference, _ei: *mut usize, _k: *mut __s3::fmi3DependencyKind, _n: usize) -> __s3::fmi3Status
            => __d3::unsupported::<$model, __f3::Rules>(c, "fmi3GetVariableDependencies", __f3::Call::Unsupported, "providesPerElementDependencies is false (the dependencies are those of ModelStructure)"));
        $crate::export_fmi3!(@unsafe_fn fmi3GetFMUState [fmi3GetFMUStateTYPE] (c: __s3::fmi3Instance, s: *mut __s3::fmi3FMUState) -> __s3::fmi3Status
            => __d3::get_fmu_state::<$model, __f3::Rules>(c, "fmi3GetFMUState", s));
        $crate::export_fmi3!(@unsafe_fn fmi3SetFMUState [fmi3SetFMUStateTYPE] (c: __s3::fmi3Instance, s: __s3::fmi3FMUState) -> __s3::fmi3Status
            => __d3::set_fmu_state::<$model, __f3::Rules>(c, "fmi3SetFMUState", s));
        $crate::export_fmi3!(@unsafe_fn fmi3FreeFMUState [fmi3FreeFMUStateTYPE] (c: __s3::fmi3Instance, s: *mut __s3::fmi3FMUState) -> __s3::fmi3Status
            => __d3::free_fmu_state::<$model, __f3::Rules>(c, "fmi3FreeFMUState", s));
        $crate::export_fmi3!(@unsafe_fn fmi3SerializedFMUStateSize [fmi3SerializedFMUStateSizeTYPE] (c: __s3::fmi3Instance, s: __s3::fmi3FMUState, size: *mut usize) -> __s3::fmi3Status
            => __d3::serialized_fmu_state_size::<$model, __f3::Rules>(c, "fmi3SerializedFMUStateSize", s, size));
        $crate::export_fmi3!(@unsafe_fn fmi3SerializeFMUState [fmi3SerializeFMUStateTYPE] (c: __s3::fmi3Instance, s: __s3::fmi3FMUState, b: *mut __s3::fmi3Byte, size: usize) -> __s3::fmi3Status
            => __d3::serialize_fmu_state::<$model, __f3::Rules>(c, "fmi3SerializeFMUState", s, b, size));
        $crate::export_fmi3!(@unsafe_fn fmi3DeserializeFMUState [fmi3DeserializeFMUStateTYPE] (c: __s3::fmi3Instance, b: *const __s3::fmi3Byte, size: usize, s: *mut __s3::fmi3FMUState) -> __s3::fmi3Status
            => __d3::deserialize_fmu_state::<$model, __f3::Rules>(c, "fmi3DeserializeFMUState", b, size, s));
        $crate::export_fmi3!(@unsafe_fn fmi3GetDirectionalDerivative [fmi3GetDirectionalDerivativeTYPE] (c: __s3::fmi3Instance, _u: *const __s3::fmi3ValueReference, _nu: usize, _k: *const __s3::fmi3ValueReference, _nk: usize, _s: *const __s3::fmi3Float64, _ns: usize, _v: *mut __s3::fmi3Float64, _nv: usize) -> __s3::fmi3Status
            => __d3::unsupported::<$model, __f3::Rules>(c, "fmi3GetDirectionalDerivative", __f3::Call::GetDerivatives, "providesDirectionalDerivatives is false"));
        $crate::export_fmi3!(@unsafe_fn fmi3GetAdjointDerivative [fmi3GetAdjointDerivativeTYPE] (c: __s3::fmi3Instance, _u: *const __s3::fmi3ValueReference, _nu: usize, _k: *const __s3::fmi3ValueReference, _nk: usize, _s: *const __s3::fmi3Float64, _ns: usize, _v: *mut __s3::fmi3Float64, _nv: usize) -> __s3::fmi3Status
            => __d3::unsupported::<$model, __f3::Rules>(c, "fmi3GetAdjointDerivative", __f3::Call::GetDerivatives, "providesAdjointDerivatives is false"));
        $crate::export_fmi3!(@unsafe_fn fmi3EnterEventMode [fmi3EnterEventModeTYPE] (c: __s3::fmi3Instance) -> __s3::fmi3Status
            => __d3::unsupported::<$model, __f3::Rules>(c, "fmi3EnterEventMode", __f3::Call::Unsupported, "hasEventMode is false (instantiate with eventModeUsed = false)"));
        $crate::export_fmi3!(@unsafe_fn fmi3EnterConfigurationMode [fmi3EnterConfigurationModeTYPE] (c: __s3::fmi3Instance) -> __s3::fmi3Status
            => __d3::unsupported::<$model, __f3::Rules>(c, "fmi3EnterConfigurationMode", __f3::Call::Unsupported, "no structural parameters"));
        $crate::export_fmi3!(@unsafe_fn fmi3ExitConfigurationMode [fmi3ExitConfigurationModeTYPE] (c: __s3::fmi3Instance) -> __s3::fmi3Status
            => __d3::unsupported::<$model, __f3::Rules>(c, "fmi3ExitConfigurationMode", __f3::Call::Unsupported, "no structural parameters"));
        $crate::export_fmi3!(@unsafe_fn fmi3GetIntervalDecimal [fmi3GetIntervalDecimalTYPE] (c: __s3::fmi3Instance, vr: *const __s3::fmi3ValueReference, n: usize, _i: *mut __s3::fmi3Float64, _q: *mut __s3::fmi3IntervalQualifier) -> __s3::fmi3Status
            => __d3::unsupported::<$model, __f3::Rules>(c, "fmi3GetIntervalDecimal", __f3::Call::Unsupported, "no clocks"));
        $crate::export_fmi3!(@unsafe_fn fmi3GetIntervalFraction [fmi3GetIntervalFractionTYPE] (c: __s3::fmi3Instance, vr: *const __s3::fmi3ValueReference, n: usize, _cn: *mut __s3::fmi3UInt64, _r: *mut __s3::fmi3UInt64, _q: *mut __s3::fmi3IntervalQualifier) -> __s3::fmi3Status
            => __d3::unsupported::<$model, __f3::Rules>(c, "fmi3GetIntervalFraction", __f3::Call::Unsupported, "no clocks"));
        $crate::export_fmi3!(@unsafe_fn fmi3GetShiftDecimal [fmi3GetShiftDecimalTYPE] (c: __s3::fmi3Instance, vr: *const __s3::fmi3ValueReference, n: usize, _s: *mut __s3::fmi3Float64) -> __s3::fmi3Status
            => __d3::unsupported::<$model, __f3::Rules>(c, "fmi3GetShiftDecimal", __f3::Call::Unsupported, "no clocks"));
        $crate::export_fmi3!(@unsafe_fn fmi3GetShiftFraction [fmi3GetShiftFractionTYPE] (c: __s3::fmi3Instance, vr: *const __s3::fmi3ValueReference, n: usize, _cn: *mut __s3::fmi3UInt64, _r: *mut __s3::fmi3UInt64) -> __s3::fmi3Status
            => __d3::unsupported::<$model, __f3::Rules>(c, "fmi3GetShiftFraction", __f3::Call::Unsupported, "no clocks"));
        $crate::export_fmi3!(@unsafe_fn fmi3SetIntervalDecimal [fmi3SetIntervalDecimalTYPE] (c: __s3::fmi3Instance, vr: *const __s3::fmi3ValueReference, n: usize, _i: *const __s3::fmi3Float64) -> __s3::fmi3Status
            => __d3::unsupported::<$model, __f3::Rules>(c, "fmi3SetIntervalDecimal", __f3::Call::Unsupported, "no clocks"));
        $crate::export_fmi3!(@unsafe_fn fmi3SetIntervalFraction [fmi3SetIntervalFractionTYPE] (c: __s3::fmi3Instance, vr: *const __s3::fmi3ValueReference, n: usize, _cn: *const __s3::fmi3UInt64, _r: *const __s3::fmi3UInt64) -> __s3::fmi3Status
            => __d3::unsupported::<$model, __f3::Rules>(c, "fmi3SetIntervalFraction", __f3::Call::Unsupported, "no clocks"));
        $crate::export_fmi3!(@unsafe_fn fmi3SetShiftDecimal [fmi3SetShiftDecimalTYPE] (c: __s3::fmi3Instance, vr: *const __s3::fmi3ValueReference, n: usize, _s: *const __s3::fmi3Float64) -> __s3::fmi3Status
            => __d3::unsupported::<$model, __f3::Rules>(c, "fmi3SetShiftDecimal", __f3::Call::Unsupported, "no clocks"));
        $crate::export_fmi3!(@unsafe_fn fmi3SetShiftFraction [fmi3SetShiftFractionTYPE] (c: __s3::fmi3Instance, vr: *const __s3::fmi3ValueReference, n: usize, _cn: *const __s3::fmi3UInt64, _r: *const __s3::fmi3UInt64) -> __s3::fmi3Status
            => __d3::unsupported::<$model, __f3::Rules>(c, "fmi3SetShiftFraction", __f3::Call::Unsupported, "no clocks"));
        $crate::export_fmi3!(@unsafe_fn fmi3EvaluateDiscreteStates [fmi3EvaluateDiscreteStatesTYPE] (c: __s3::fmi3Instance) -> __s3::fmi3Status
            => __d3::unsupported::<$model, __f3::Rules>(c, "fmi3EvaluateDiscreteStates", __f3::Call::Unsupported, "hasEventMode is false"));
        $crate::export_fmi3!(@unsafe_fn fmi3UpdateDiscreteStates [fmi3UpdateDiscreteStatesTYPE] (c: __s3::fmi3Instance, _a: *mut __s3::fmi3Boolean, _b: *mut __s3::fmi3Boolean, _nc: *mut __s3::fmi3Boolean, _d: *mut __s3::fmi3Boolean, _e: *mut __s3::fmi3Boolean, _t: *mut __s3::fmi3Float64) -> __s3::fmi3Status
            => __d3::unsupported::<$model, __f3::Rules>(c, "fmi3UpdateDiscreteStates", __f3::Call::Unsupported, "hasEventMode is false"));
        $crate::export_fmi3!(@unsafe_fn fmi3EnterContinuousTimeMode [fmi3EnterContinuousTimeModeTYPE] (c: __s3::fmi3Instance) -> __s3::fmi3Status
            => __d3::unsupported::<$model, __f3::Rules>(c, "fmi3EnterContinuousTimeMode", __f3::Call::Unsupported, "a Model Exchange function, and this is a Co-Simulation instance"));
        $crate::export_fmi3!(@unsafe_fn fmi3CompletedIntegratorStep [fmi3CompletedIntegratorStepTYPE] (c: __s3::fmi3Instance, _p: __s3::fmi3Boolean, _e: *mut __s3::fmi3Boolean, _t: *mut __s3::fmi3Boolean) -> __s3::fmi3Status
            => __d3::unsupported::<$model, __f3::Rules>(c, "fmi3CompletedIntegratorStep", __f3::Call::Unsupported, "a Model Exchange function, and this is a Co-Simulation instance"));
        $crate::export_fmi3!(@unsafe_fn fmi3SetTime [fmi3SetTimeTYPE] (c: __s3::fmi3Instance, _t: __s3::fmi3Float64) -> __s3::fmi3Status
            => __d3::unsupported::<$model, __f3::Rules>(c, "fmi3SetTime", __f3::Call::Unsupported, "a Model Exchange function, and this is a Co-Simulation instance"));
        $crate::export_fmi3!(@unsafe_fn fmi3SetContinuousStates [fmi3SetContinuousStatesTYPE] (c: __s3::fmi3Instance, _x: *const __s3::fmi3Float64, _n: usize) -> __s3::fmi3Status
            => __d3::unsupported::<$model, __f3::Rules>(c, "fmi3SetContinuousStates", __f3::Call::Unsupported, "a Model Exchange function, and this is a Co-Simulation instance"));
        $crate::export_fmi3!(@unsafe_fn fmi3GetContinuousStateDerivatives [fmi3GetContinuousStateDerivativesTYPE] (c: __s3::fmi3Instance, _x: *mut __s3::fmi3Float64, _n: usize) -> __s3::fmi3Status
            => __d3::unsupported::<$model, __f3::Rules>(c, "fmi3GetContinuousStateDerivatives", __f3::Call::Unsupported, "a Model Exchange function, and this is a Co-Simulation instance"));
        $crate::export_fmi3!(@unsafe_fn fmi3GetEventIndicators [fmi3GetEventIndicatorsTYPE] (c: __s3::fmi3Instance, _x: *mut __s3::fmi3Float64, _n: usize) -> __s3::fmi3Status
            => __d3::unsupported::<$model, __f3::Rules>(c, "fmi3GetEventIndicators", __f3::Call::Unsupported, "a Model Exchange function, and this is a Co-Simulation instance"));
        $crate::export_fmi3!(@unsafe_fn fmi3GetContinuousStates [fmi3GetContinuousStatesTYPE] (c: __s3::fmi3Instance, _x: *mut __s3::fmi3Float64, _n: usize) -> __s3::fmi3Status
            => __d3::unsupported::<$model, __f3::Rules>(c, "fmi3GetContinuousStates", __f3::Call::Unsupported, "a Model Exchange function, and this is a Co-Simulation instance"));
        $crate::export_fmi3!(@unsafe_fn fmi3GetNominalsOfContinuousStates [fmi3GetNominalsOfContinuousStatesTYPE] (c: __s3::fmi3Instance, _x: *mut __s3::fmi3Float64, _n: usize) -> __s3::fmi3Status
            => __d3::unsupported::<$model, __f3::Rules>(c, "fmi3GetNominalsOfContinuousStates", __f3::Call::Unsupported, "a Model Exchange function, and this is a Co-Simulation instance"));
        $crate::export_fmi3!(@unsafe_fn fmi3GetNumberOfEventIndicators [fmi3GetNumberOfEventIndicatorsTYPE] (c: __s3::fmi3Instance, _n: *mut usize) -> __s3::fmi3Status
            => __d3::unsupported::<$model, __f3::Rules>(c, "fmi3GetNumberOfEventIndicators", __f3::Call::Unsupported, "a Model Exchange function, and this is a Co-Simulation instance"));
        $crate::export_fmi3!(@unsafe_fn fmi3GetNumberOfContinuousStates [fmi3GetNumberOfContinuousStatesTYPE] (c: __s3::fmi3Instance, _n: *mut usize) -> __s3::fmi3Status
            => __d3::unsupported::<$model, __f3::Rules>(c, "fmi3GetNumberOfContinuousStates", __f3::Call::Unsupported, "a Model Exchange function, and this is a Co-Simulation instance"));
        $crate::export_fmi3!(@unsafe_fn fmi3EnterStepMode [fmi3EnterStepModeTYPE] (c: __s3::fmi3Instance) -> __s3::fmi3Status
            => __d3::unsupported::<$model, __f3::Rules>(c, "fmi3EnterStepMode", __f3::Call::Unsupported, "hasEventMode is false: the instance is in StepMode from fmi3ExitInitializationMode on"));
        $crate::export_fmi3!(@unsafe_fn fmi3GetOutputDerivatives [fmi3GetOutputDerivativesTYPE] (c: __s3::fmi3Instance, vr: *const __s3::fmi3ValueReference, n: usize, _o: *const __s3::fmi3Int32, _v: *mut __s3::fmi3Float64, _nv: usize) -> __s3::fmi3Status
            => __d3::unsupported::<$model, __f3::Rules>(c, "fmi3GetOutputDerivatives", __f3::Call::GetOutputDerivatives, "maxOutputDerivativeOrder is 0"));
        $crate::export_fmi3!(@unsafe_fn fmi3DoStep [fmi3DoStepTYPE] (c: __s3::fmi3Instance, t: __s3::fmi3Float64, h: __s3::fmi3Float64, np: __s3::fmi3Boolean, ev: *mut __s3::fmi3Boolean, term: *mut __s3::fmi3Boolean, early: *mut __s3::fmi3Boolean, last: *mut __s3::fmi3Float64) -> __s3::fmi3Status
            => __api3::do_step::<$model>(c, t, h, np, ev, term, early, last));
        $crate::export_fmi3!(@unsafe_fn fmi3ActivateModelPartition [fmi3ActivateModelPartitionTYPE] (c: __s3::fmi3Instance, _k: __s3::fmi3ValueReference, _t: __s3::fmi3Float64) -> __s3::fmi3Status
            => __d3::unsupported::<$model, __f3::Rules>(c, "fmi3ActivateModelPartition", __f3::Call::Unsupported, "no ScheduledExecution element"));
    };

    (@fn $name:ident [$tyname:ident] () -> $ret:ty => $body:expr) => {
        #[doc = concat!("The FMI 3.0 entry point `", stringify!($name), "`.")]
        #[unsafe(no_mangle)]
        #[allow(non_snake_case)]
        pub extern "C" fn $name() -> $ret {
            $body
        }
        const _: $crate::fmi3::sys::$tyname = Some($name);
    };

    (@unsafe_fn $name:ident [$tyname:ident] ( $($arg:ident : $ty:ty),* ) -> $ret:ty => $body:expr) => {
        #[doc = concat!("The FMI 3.0 entry point `", stringify!($name), "`.")]
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function (valid or NULL pointers as the standard says).
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, unused_variables)]
        pub unsafe extern "C" fn $name($($arg: $ty),*) -> $ret {
            // SAFETY: the importer calls with the FMI 3.0 contract of this function, which is
            // the contract of the layer function it forwards to.
            unsafe { $body }
        }
        const _: $crate::fmi3::sys::$tyname = Some($name);
    };
}
