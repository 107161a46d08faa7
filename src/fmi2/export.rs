//! `export_fmi2!(Model)` defines every FMI 2.0 common and Co-Simulation entry point of an FMU
//! cdylib as a `#[no_mangle] extern "C"` function forwarding to `crate::fmi2::api`, and
//! asserts at compile time that each signature equals the bindgen typedef of the official
//! headers (../shared/spec/fmi2-cs.md, "Exports and packaging").

#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        #[allow(unused_imports)]
        use $crate::fmi2::sys::{
            fmi2Boolean, fmi2Byte, fmi2CallbackFunctions, fmi2Component, fmi2FMUstate, fmi2Integer, fmi2Real,
            fmi2Status, fmi2StatusKind, fmi2String, fmi2Type, fmi2ValueReference,
        };

        $crate::export_fmi2!(@fns $model;
            fmi2GetTypesPlatform [fmi2GetTypesPlatformTYPE] () -> *const ::std::ffi::c_char => types_platform();
            fmi2GetVersion [fmi2GetVersionTYPE] () -> *const ::std::ffi::c_char => version();
        );

        $crate::export_fmi2!(@generic $model;
            fmi2SetDebugLogging [fmi2SetDebugLoggingTYPE] (c: fmi2Component, on: fmi2Boolean, n: usize, cats: *const fmi2String) -> fmi2Status => set_debug_logging;
            fmi2Instantiate [fmi2InstantiateTYPE] (name: fmi2String, ty: fmi2Type, guid: fmi2String, res: fmi2String, f: *const fmi2CallbackFunctions, vis: fmi2Boolean, log: fmi2Boolean) -> fmi2Component => instantiate;
            fmi2FreeInstance [fmi2FreeInstanceTYPE] (c: fmi2Component) -> () => free_instance;
            fmi2SetupExperiment [fmi2SetupExperimentTYPE] (c: fmi2Component, td: fmi2Boolean, tol: fmi2Real, t0: fmi2Real, sd: fmi2Boolean, t1: fmi2Real) -> fmi2Status => setup_experiment;
            fmi2EnterInitializationMode [fmi2EnterInitializationModeTYPE] (c: fmi2Component) -> fmi2Status => enter_initialization_mode;
            fmi2ExitInitializationMode [fmi2ExitInitializationModeTYPE] (c: fmi2Component) -> fmi2Status => exit_initialization_mode;
            fmi2Terminate [fmi2TerminateTYPE] (c: fmi2Component) -> fmi2Status => terminate;
            fmi2Reset [fmi2ResetTYPE] (c: fmi2Component) -> fmi2Status => reset;
            fmi2GetReal [fmi2GetRealTYPE] (c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *mut fmi2Real) -> fmi2Status => get_real;
            fmi2GetInteger [fmi2GetIntegerTYPE] (c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *mut fmi2Integer) -> fmi2Status => get_integer;
            fmi2GetBoolean [fmi2GetBooleanTYPE] (c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *mut fmi2Boolean) -> fmi2Status => get_boolean;
            fmi2GetString [fmi2GetStringTYPE] (c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *mut fmi2String) -> fmi2Status => get_string;
            fmi2SetReal [fmi2SetRealTYPE] (c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *const fmi2Real) -> fmi2Status => set_real;
            fmi2SetInteger [fmi2SetIntegerTYPE] (c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *const fmi2Integer) -> fmi2Status => set_integer;
            fmi2SetBoolean [fmi2SetBooleanTYPE] (c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *const fmi2Boolean) -> fmi2Status => set_boolean;
            fmi2SetString [fmi2SetStringTYPE] (c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *const fmi2String) -> fmi2Status => set_string;
            fmi2GetFMUstate [fmi2GetFMUstateTYPE] (c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status => get_fmu_state;
            fmi2SetFMUstate [fmi2SetFMUstateTYPE] (c: fmi2Component, s: fmi2FMUstate) -> fmi2Status => set_fmu_state;
            fmi2FreeFMUstate [fmi2FreeFMUstateTYPE] (c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status => free_fmu_state;
            fmi2SerializedFMUstateSize [fmi2SerializedFMUstateSizeTYPE] (c: fmi2Component, s: fmi2FMUstate, size: *mut usize) -> fmi2Status => serialized_fmu_state_size;
            fmi2SerializeFMUstate [fmi2SerializeFMUstateTYPE] (c: fmi2Component, s: fmi2FMUstate, b: *mut fmi2Byte, size: usize) -> fmi2Status => serialize_fmu_state;
            fmi2DeSerializeFMUstate [fmi2DeSerializeFMUstateTYPE] (c: fmi2Component, b: *const fmi2Byte, size: usize, s: *mut fmi2FMUstate) -> fmi2Status => deserialize_fmu_state;
            fmi2DoStep [fmi2DoStepTYPE] (c: fmi2Component, t: fmi2Real, h: fmi2Real, np: fmi2Boolean) -> fmi2Status => do_step;
            fmi2CancelStep [fmi2CancelStepTYPE] (c: fmi2Component) -> fmi2Status => cancel_step;
            fmi2GetStatus [fmi2GetStatusTYPE] (c: fmi2Component, k: fmi2StatusKind, v: *mut fmi2Status) -> fmi2Status => get_status;
            fmi2GetRealStatus [fmi2GetRealStatusTYPE] (c: fmi2Component, k: fmi2StatusKind, v: *mut fmi2Real) -> fmi2Status => get_real_status;
            fmi2GetIntegerStatus [fmi2GetIntegerStatusTYPE] (c: fmi2Component, k: fmi2StatusKind, v: *mut fmi2Integer) -> fmi2Status => get_integer_status;
            fmi2GetBooleanStatus [fmi2GetBooleanStatusTYPE] (c: fmi2Component, k: fmi2StatusKind, v: *mut fmi2Boolean) -> fmi2Status => get_boolean_status;
            fmi2GetStringStatus [fmi2GetStringStatusTYPE] (c: fmi2Component, k: fmi2StatusKind, v: *mut fmi2String) -> fmi2Status => get_string_status;
        );

        // Capabilities this FMU does not provide: the entry points exist (fmpy binds them all)
        // and answer fmi2Error with a log message.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
            c: fmi2Component, _u: *const fmi2ValueReference, _nu: usize, _k: *const fmi2ValueReference,
            _nk: usize, _dk: *const fmi2Real, _du: *mut fmi2Real,
        ) -> fmi2Status {
            unsafe { $crate::fmi2::api::get_directional_derivative::<$model>(c) }
        }
        const _: $crate::fmi2::sys::fmi2GetDirectionalDerivativeTYPE = Some(fmi2GetDirectionalDerivative);

        #[unsafe(no_mangle)]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
            c: fmi2Component, _vr: *const fmi2ValueReference, _n: usize, _o: *const fmi2Integer, _v: *const fmi2Real,
        ) -> fmi2Status {
            unsafe { $crate::fmi2::api::set_real_input_derivatives::<$model>(c) }
        }
        const _: $crate::fmi2::sys::fmi2SetRealInputDerivativesTYPE = Some(fmi2SetRealInputDerivatives);

        #[unsafe(no_mangle)]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
            c: fmi2Component, _vr: *const fmi2ValueReference, _n: usize, _o: *const fmi2Integer, _v: *mut fmi2Real,
        ) -> fmi2Status {
            unsafe { $crate::fmi2::api::get_real_output_derivatives::<$model>(c) }
        }
        const _: $crate::fmi2::sys::fmi2GetRealOutputDerivativesTYPE = Some(fmi2GetRealOutputDerivatives);
    };

    (@fns $model:ty; $( $name:ident [$tyname:ident] () -> $ret:ty => $target:ident (); )*) => {
        $(
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub extern "C" fn $name() -> $ret {
                $crate::fmi2::api::$target()
            }
            const _: $crate::fmi2::sys::$tyname = Some($name);
        )*
    };

    (@generic $model:ty; $( $name:ident [$tyname:ident] ( $($arg:ident : $ty:ty),* ) -> $ret:ty => $target:ident; )*) => {
        $(
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn $name($($arg: $ty),*) -> $ret {
                unsafe { $crate::fmi2::api::$target::<$model>($($arg),*) }
            }
            const _: $crate::fmi2::sys::$tyname = Some($name);
        )*
    };
}
