//! `export_fmi2!(Model)` defines every FMI 2.0 common and Co-Simulation entry point of an FMU
//! cdylib as a `#[no_mangle] extern "C"` function forwarding to the FMI 2.0 front end and the
//! shared dispatch (through the hidden `fmi_slave::__private`), and
//! asserts at compile time that each signature equals the bindgen typedef of the official
//! headers (FMI 2.0.4 section 2.1; docs/fmi.md, "Exports"). `export_fmi2_me!(Model)` adds the
//! Model Exchange functions the same way.

/// Defines the FMU's C entry points for the model type `$model` (module documentation).
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        #[allow(unused_imports)]
        use $crate::sys::{
            fmi2Boolean, fmi2Byte, fmi2CallbackFunctions, fmi2Component, fmi2FMUstate, fmi2Integer, fmi2Real,
            fmi2Status, fmi2StatusKind, fmi2String, fmi2Type, fmi2ValueReference,
        };
        use $crate::__private::dispatch as __d;
        use $crate::__private::fmi2 as __api;
        use $crate::__private::value_type as __vt;
        use $crate::__private::fmi2::Call as __Call;

        $crate::export_fmi2!(@fn fmi2GetTypesPlatform [fmi2GetTypesPlatformTYPE] () -> *const ::std::ffi::c_char
            => __api::types_platform());
        $crate::export_fmi2!(@fn fmi2GetVersion [fmi2GetVersionTYPE] () -> *const ::std::ffi::c_char
            => __api::version());
        $crate::export_fmi2!(@unsafe_fn fmi2SetDebugLogging [fmi2SetDebugLoggingTYPE] (c: fmi2Component, on: fmi2Boolean, n: usize, cats: *const fmi2String) -> fmi2Status
            => __d::set_debug_logging::<$model, __api::Rules>(c, "fmi2SetDebugLogging", __Call::SetDebugLogging, on != 0, n, cats));
        $crate::export_fmi2!(@unsafe_fn fmi2Instantiate [fmi2InstantiateTYPE] (name: fmi2String, ty: fmi2Type, guid: fmi2String, res: fmi2String, f: *const fmi2CallbackFunctions, vis: fmi2Boolean, log: fmi2Boolean) -> fmi2Component
            => __api::instantiate::<$model>(name, ty, guid, res, f, vis, log));
        $crate::export_fmi2!(@unsafe_fn fmi2FreeInstance [fmi2FreeInstanceTYPE] (c: fmi2Component) -> ()
            => __d::free_instance::<$model, __api::Rules>(c, "fmi2FreeInstance"));
        $crate::export_fmi2!(@unsafe_fn fmi2SetupExperiment [fmi2SetupExperimentTYPE] (c: fmi2Component, td: fmi2Boolean, tol: fmi2Real, t0: fmi2Real, sd: fmi2Boolean, t1: fmi2Real) -> fmi2Status
            => __api::setup_experiment::<$model>(c, td, tol, t0, sd, t1));
        $crate::export_fmi2!(@unsafe_fn fmi2EnterInitializationMode [fmi2EnterInitializationModeTYPE] (c: fmi2Component) -> fmi2Status
            => __api::enter_initialization_mode::<$model>(c));
        $crate::export_fmi2!(@unsafe_fn fmi2ExitInitializationMode [fmi2ExitInitializationModeTYPE] (c: fmi2Component) -> fmi2Status
            => __api::exit_initialization_mode::<$model>(c));
        $crate::export_fmi2!(@unsafe_fn fmi2Terminate [fmi2TerminateTYPE] (c: fmi2Component) -> fmi2Status
            => __d::terminate::<$model, __api::Rules>(c, "fmi2Terminate", __Call::Terminate));
        $crate::export_fmi2!(@unsafe_fn fmi2Reset [fmi2ResetTYPE] (c: fmi2Component) -> fmi2Status
            => __d::reset::<$model, __api::Rules>(c, "fmi2Reset", __Call::Reset));
        $crate::export_fmi2!(@unsafe_fn fmi2GetReal [fmi2GetRealTYPE] (c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *mut fmi2Real) -> fmi2Status
            => __api::get::<$model, __vt::Real>(c, "fmi2GetReal", vr, n, v));
        $crate::export_fmi2!(@unsafe_fn fmi2GetInteger [fmi2GetIntegerTYPE] (c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *mut fmi2Integer) -> fmi2Status
            => __api::get::<$model, __vt::Integer>(c, "fmi2GetInteger", vr, n, v));
        $crate::export_fmi2!(@unsafe_fn fmi2GetBoolean [fmi2GetBooleanTYPE] (c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *mut fmi2Boolean) -> fmi2Status
            => __api::get::<$model, __vt::Boolean>(c, "fmi2GetBoolean", vr, n, v));
        $crate::export_fmi2!(@unsafe_fn fmi2GetString [fmi2GetStringTYPE] (c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *mut fmi2String) -> fmi2Status
            => __api::get::<$model, __vt::Str>(c, "fmi2GetString", vr, n, v));
        $crate::export_fmi2!(@unsafe_fn fmi2SetReal [fmi2SetRealTYPE] (c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *const fmi2Real) -> fmi2Status
            => __api::set::<$model, __vt::Real>(c, "fmi2SetReal", vr, n, v, __api::decode::real));
        $crate::export_fmi2!(@unsafe_fn fmi2SetInteger [fmi2SetIntegerTYPE] (c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *const fmi2Integer) -> fmi2Status
            => __api::set::<$model, __vt::Integer>(c, "fmi2SetInteger", vr, n, v, __api::decode::integer));
        $crate::export_fmi2!(@unsafe_fn fmi2SetBoolean [fmi2SetBooleanTYPE] (c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *const fmi2Boolean) -> fmi2Status
            => __api::set::<$model, __vt::Boolean>(c, "fmi2SetBoolean", vr, n, v, __api::decode::boolean));
        $crate::export_fmi2!(@unsafe_fn fmi2SetString [fmi2SetStringTYPE] (c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *const fmi2String) -> fmi2Status
            => __api::set::<$model, __vt::Str>(c, "fmi2SetString", vr, n, v, __api::decode::string));
        $crate::export_fmi2!(@unsafe_fn fmi2GetFMUstate [fmi2GetFMUstateTYPE] (c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status
            => __d::get_fmu_state::<$model, __api::Rules>(c, "fmi2GetFMUstate", s));
        $crate::export_fmi2!(@unsafe_fn fmi2SetFMUstate [fmi2SetFMUstateTYPE] (c: fmi2Component, s: fmi2FMUstate) -> fmi2Status
            => __d::set_fmu_state::<$model, __api::Rules>(c, "fmi2SetFMUstate", s));
        $crate::export_fmi2!(@unsafe_fn fmi2FreeFMUstate [fmi2FreeFMUstateTYPE] (c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status
            => __d::free_fmu_state::<$model, __api::Rules>(c, "fmi2FreeFMUstate", s));
        $crate::export_fmi2!(@unsafe_fn fmi2SerializedFMUstateSize [fmi2SerializedFMUstateSizeTYPE] (c: fmi2Component, s: fmi2FMUstate, size: *mut usize) -> fmi2Status
            => __d::serialized_fmu_state_size::<$model, __api::Rules>(c, "fmi2SerializedFMUstateSize", s, size));
        $crate::export_fmi2!(@unsafe_fn fmi2SerializeFMUstate [fmi2SerializeFMUstateTYPE] (c: fmi2Component, s: fmi2FMUstate, b: *mut fmi2Byte, size: usize) -> fmi2Status
            => __d::serialize_fmu_state::<$model, __api::Rules>(c, "fmi2SerializeFMUstate", s, b as *mut u8, size));
        $crate::export_fmi2!(@unsafe_fn fmi2DeSerializeFMUstate [fmi2DeSerializeFMUstateTYPE] (c: fmi2Component, b: *const fmi2Byte, size: usize, s: *mut fmi2FMUstate) -> fmi2Status
            => __d::deserialize_fmu_state::<$model, __api::Rules>(c, "fmi2DeSerializeFMUstate", b as *const u8, size, s));
        $crate::export_fmi2!(@unsafe_fn fmi2DoStep [fmi2DoStepTYPE] (c: fmi2Component, t: fmi2Real, h: fmi2Real, np: fmi2Boolean) -> fmi2Status
            => __api::do_step::<$model>(c, t, h, np));
        $crate::export_fmi2!(@unsafe_fn fmi2GetStatus [fmi2GetStatusTYPE] (c: fmi2Component, k: fmi2StatusKind, v: *mut fmi2Status) -> fmi2Status
            => __api::get_status::<$model, fmi2Status>(c, "fmi2GetStatus", k, v, __api::status::none));
        $crate::export_fmi2!(@unsafe_fn fmi2GetRealStatus [fmi2GetRealStatusTYPE] (c: fmi2Component, k: fmi2StatusKind, v: *mut fmi2Real) -> fmi2Status
            => __api::get_status::<$model, fmi2Real>(c, "fmi2GetRealStatus", k, v, __api::status::real));
        $crate::export_fmi2!(@unsafe_fn fmi2GetIntegerStatus [fmi2GetIntegerStatusTYPE] (c: fmi2Component, k: fmi2StatusKind, v: *mut fmi2Integer) -> fmi2Status
            => __api::get_status::<$model, fmi2Integer>(c, "fmi2GetIntegerStatus", k, v, __api::status::none));
        $crate::export_fmi2!(@unsafe_fn fmi2GetBooleanStatus [fmi2GetBooleanStatusTYPE] (c: fmi2Component, k: fmi2StatusKind, v: *mut fmi2Boolean) -> fmi2Status
            => __api::get_status::<$model, fmi2Boolean>(c, "fmi2GetBooleanStatus", k, v, __api::status::boolean));
        $crate::export_fmi2!(@unsafe_fn fmi2GetStringStatus [fmi2GetStringStatusTYPE] (c: fmi2Component, k: fmi2StatusKind, v: *mut fmi2String) -> fmi2Status
            => __api::get_status::<$model, fmi2String>(c, "fmi2GetStringStatus", k, v, __api::status::none));

        // Capabilities this FMU does not provide: the entry points exist (fmpy binds them all)
        // and answer fmi2Error with a log message.
        $crate::export_fmi2!(@unsafe_fn fmi2GetDirectionalDerivative [fmi2GetDirectionalDerivativeTYPE] (c: fmi2Component, _u: *const fmi2ValueReference, _nu: usize, _k: *const fmi2ValueReference, _nk: usize, _dk: *const fmi2Real, _du: *mut fmi2Real) -> fmi2Status
            => __d::unsupported::<$model, __api::Rules>(c, "fmi2GetDirectionalDerivative", __Call::GetDirectionalDerivative, "providesDirectionalDerivative is false"));
        $crate::export_fmi2!(@unsafe_fn fmi2SetRealInputDerivatives [fmi2SetRealInputDerivativesTYPE] (c: fmi2Component, _vr: *const fmi2ValueReference, _n: usize, _o: *const fmi2Integer, _v: *const fmi2Real) -> fmi2Status
            => __d::unsupported::<$model, __api::Rules>(c, "fmi2SetRealInputDerivatives", __Call::SetRealInputDerivatives, "canInterpolateInputs is false"));
        $crate::export_fmi2!(@unsafe_fn fmi2GetRealOutputDerivatives [fmi2GetRealOutputDerivativesTYPE] (c: fmi2Component, _vr: *const fmi2ValueReference, _n: usize, _o: *const fmi2Integer, _v: *mut fmi2Real) -> fmi2Status
            => __d::unsupported::<$model, __api::Rules>(c, "fmi2GetRealOutputDerivatives", __Call::GetRealOutputDerivatives, "maxOutputDerivativeOrder is 0"));
        $crate::export_fmi2!(@unsafe_fn fmi2CancelStep [fmi2CancelStepTYPE] (c: fmi2Component) -> fmi2Status
            => __d::unsupported::<$model, __api::Rules>(c, "fmi2CancelStep", __Call::CancelStep, "no asynchronous step is in progress (canRunAsynchronuously is false)"));
    };

    (@fn $name:ident [$tyname:ident] () -> $ret:ty => $body:expr) => {
        #[doc = concat!("The FMI 2.0 entry point `", stringify!($name), "`.")]
        #[unsafe(no_mangle)]
        #[allow(non_snake_case)]
        pub extern "C" fn $name() -> $ret {
            $body
        }
        const _: $crate::sys::$tyname = Some($name);
    };

    (@unsafe_fn $name:ident [$tyname:ident] ( $($arg:ident : $ty:ty),* ) -> $ret:ty => $body:expr) => {
        #[doc = concat!("The FMI 2.0 entry point `", stringify!($name), "`.")]
        ///
        /// # Safety
        /// The FMI 2.0 contract of this function (valid or NULL pointers as the standard says).
        #[unsafe(no_mangle)]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn $name($($arg: $ty),*) -> $ret {
            // SAFETY: the importer calls with the FMI 2.0 contract of this function, which is
            // the contract of the layer function it forwards to.
            unsafe { $body }
        }
        const _: $crate::sys::$tyname = Some($name);
    };
}

/// Defines the ten FMI 2.0 Model Exchange entry points for `$model`, a
/// [`ContinuousModel`](crate::ContinuousModel), beside those of [`export_fmi2!`] (call both),
/// each signature asserted against the bindgen typedef of the official headers.
#[macro_export]
macro_rules! export_fmi2_me {
    ($model:ty) => {
        use $crate::__private::fmi2::model_exchange as __me;

        $crate::export_fmi2!(@unsafe_fn fmi2EnterEventMode [fmi2EnterEventModeTYPE] (c: $crate::sys::fmi2Component) -> $crate::sys::fmi2Status
            => __me::enter_event_mode::<$model>(c));
        $crate::export_fmi2!(@unsafe_fn fmi2NewDiscreteStates [fmi2NewDiscreteStatesTYPE] (c: $crate::sys::fmi2Component, info: *mut $crate::sys::fmi2EventInfo) -> $crate::sys::fmi2Status
            => __me::new_discrete_states::<$model>(c, info));
        $crate::export_fmi2!(@unsafe_fn fmi2EnterContinuousTimeMode [fmi2EnterContinuousTimeModeTYPE] (c: $crate::sys::fmi2Component) -> $crate::sys::fmi2Status
            => __me::enter_continuous_time_mode::<$model>(c));
        $crate::export_fmi2!(@unsafe_fn fmi2CompletedIntegratorStep [fmi2CompletedIntegratorStepTYPE] (c: $crate::sys::fmi2Component, np: $crate::sys::fmi2Boolean, enter: *mut $crate::sys::fmi2Boolean, term: *mut $crate::sys::fmi2Boolean) -> $crate::sys::fmi2Status
            => __me::completed_integrator_step::<$model>(c, np, enter, term));
        $crate::export_fmi2!(@unsafe_fn fmi2SetTime [fmi2SetTimeTYPE] (c: $crate::sys::fmi2Component, t: $crate::sys::fmi2Real) -> $crate::sys::fmi2Status
            => __me::set_time::<$model>(c, t));
        $crate::export_fmi2!(@unsafe_fn fmi2SetContinuousStates [fmi2SetContinuousStatesTYPE] (c: $crate::sys::fmi2Component, x: *const $crate::sys::fmi2Real, nx: usize) -> $crate::sys::fmi2Status
            => __me::set_continuous_states::<$model>(c, x, nx));
        $crate::export_fmi2!(@unsafe_fn fmi2GetEventIndicators [fmi2GetEventIndicatorsTYPE] (c: $crate::sys::fmi2Component, z: *mut $crate::sys::fmi2Real, ni: usize) -> $crate::sys::fmi2Status
            => __me::get_event_indicators::<$model>(c, z, ni));
        $crate::export_fmi2!(@unsafe_fn fmi2GetContinuousStates [fmi2GetContinuousStatesTYPE] (c: $crate::sys::fmi2Component, x: *mut $crate::sys::fmi2Real, nx: usize) -> $crate::sys::fmi2Status
            => __me::get_continuous_states::<$model>(c, x, nx));
        $crate::export_fmi2!(@unsafe_fn fmi2GetDerivatives [fmi2GetDerivativesTYPE] (c: $crate::sys::fmi2Component, dx: *mut $crate::sys::fmi2Real, nx: usize) -> $crate::sys::fmi2Status
            => __me::get_derivatives::<$model>(c, dx, nx));
        $crate::export_fmi2!(@unsafe_fn fmi2GetNominalsOfContinuousStates [fmi2GetNominalsOfContinuousStatesTYPE] (c: $crate::sys::fmi2Component, x: *mut $crate::sys::fmi2Real, nx: usize) -> $crate::sys::fmi2Status
            => __me::get_nominals::<$model>(c, x, nx));
        const _: () = assert!(
            <$model as $crate::FmuModel>::DESCRIPTION.model_exchange,
            "export_fmi2_me!: the model's XML declares no ModelExchange element"
        );
    };
}
