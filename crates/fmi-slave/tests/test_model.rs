//! The layer's own conformance run on its test model (the integrator `Tiny` of
//! `crates/tiny-fmu/src/model.rs`, included here and exported from this test binary): the FMI
//! 2.0 Co-Simulation, FMI 2.0 Model Exchange and FMI 3.0 suites run against it. Knowing
//! nothing of the arm, it shows the layer alone is conformant. The same model, packed, is the
//! test FMU the engine's tests import (`target/test-fmu/Tiny.fmu`).

#[path = "../../tiny-fmu/src/model.rs"]
mod model;

use fmi_slave::FmuModel;
use model::Tiny;

fmi_slave::export_fmi2!(Tiny);
fmi_slave::export_fmi2_me!(Tiny);
fmi_slave::export_fmi3!(Tiny);

fn target() -> fmi_conformance::suite::Target {
    fmi_conformance::suite::Target::new(fmi_conformance::fmi2_api!(self), Tiny::DESCRIPTION, 0.01)
}

fmi_conformance::conformance_tests!(target());

/// The FMI 3.0 suite against the same model (module documentation).
mod fmi3 {
    use super::*;

    fn target() -> fmi_conformance::fmi3::Target {
        fmi_conformance::fmi3::Target::new(
            fmi_conformance::fmi3_api!(crate),
            fmi_conformance::fmi2_api!(crate),
            Tiny::DESCRIPTION,
            0.01,
        )
    }

    fmi_conformance::conformance3_tests!(target());
}

/// The Model Exchange suite against the same model.
mod model_exchange {
    use super::*;

    fn target() -> fmi_conformance::model_exchange::Target {
        fmi_conformance::model_exchange::Target {
            api: fmi_conformance::fmi2_api!(crate),
            me: fmi_conformance::fmi2_me_api!(crate),
            description: Tiny::DESCRIPTION,
        }
    }

    fmi_conformance::model_exchange_tests!(target());

    /// A nominal the model gives that is not finite and > 0 is an error naming the state's
    /// index; the least positive double is a nominal.
    #[test]
    fn a_nominal_that_is_not_positive_is_an_error() {
        for (k, ok) in [(0.0, false), (5e-324, true), (2.0, true)] {
            let m = target().instance("nominals");
            assert_eq!(m.s.set_real(1, k), 0);
            match m.nominals() {
                Ok(n) => assert!(ok && n == [k], "k = {k}: {n:?}"),
                Err(st) => {
                    assert!(!ok, "k = {k}");
                    fmi_conformance::assert_error_logged(
                        &m.s,
                        st,
                        &[
                            "fmi2GetNominalsOfContinuousStates",
                            "nominal of state 0 is 0",
                        ],
                    );
                }
            }
        }
    }
}

#[test]
fn strings_round_trip_through_the_c_abi() {
    let s = target().instance("strings");
    let v = [0u32];
    let value = [c"a # label".as_ptr()];
    // SAFETY: s.c is live; one vr and one string.
    let st = unsafe { (s.api.set_string)(s.c, v.as_ptr(), 1, value.as_ptr()) };
    assert_eq!(st, 0);
    s.initialize();
    let mut out = [std::ptr::null()];
    // SAFETY: as above; the FMU keeps the string alive until the next call.
    let st = unsafe { (s.api.get_string)(s.c, v.as_ptr(), 1, out.as_mut_ptr()) };
    assert_eq!(st, 0);
    // SAFETY: a NUL-terminated string from the FMU, read before the next call.
    let got = unsafe { std::ffi::CStr::from_ptr(out[0]) };
    assert_eq!(got.to_str().unwrap(), "a # label");
}

#[test]
fn a_non_finite_output_is_an_error_naming_the_variable_not_ok_with_nan() {
    let s = target().instance("overflow");
    s.initialize();
    assert_eq!(s.set_real(0, 100.0), 0); // u
    assert_eq!(s.set_real(2, 1e308), 0); // gain (tunable, unbounded)
    assert_eq!(s.do_step(0.0, 1.0), 0);
    let st = s.get_real(4).unwrap_err(); // y = gain * x = inf
    fmi_conformance::assert_error_logged(&s, st, &["fmi2GetReal", "(y)", "non-finite"]);
}

/// The end of a step, t + h, must be finite, and only that is checked: on a clock at 1e200 a
/// step of 1e200 ends at 2e200 and is taken (this model integrates any step length exactly),
/// while on a clock at 1e308 a step of 1e308 would end past the largest double and is refused
/// with a message naming both numbers, before the model or the clock sees it.
#[test]
fn a_step_is_refused_exactly_when_its_end_overflows() {
    let s = target().instance("huge-finite");
    assert_eq!(s.setup(1e200), 0);
    assert_eq!(s.enter_init(), 0);
    assert_eq!(s.exit_init(), 0);
    assert_eq!(s.do_step(1e200, 1e200), 0, "{}", s.log.dump());
    assert_eq!(
        s.do_step(2e200, 0.01),
        0,
        "the clock is at 2e200: {}",
        s.log.dump()
    );

    let s = target().instance("overflowing");
    assert_eq!(s.setup(1e308), 0);
    assert_eq!(s.enter_init(), 0);
    assert_eq!(s.exit_init(), 0);
    let st = s.do_step(1e308, 1e308);
    fmi_conformance::assert_error_logged(
        &s,
        st,
        &[
            "fmi2DoStep",
            "currentCommunicationPoint 100000000",
            "is not finite",
        ],
    );
}

/// A handle this layer did not make (here: eight zero bytes where a component would start, so
/// the magic does not match) is refused with fmi2Error before anything behind it is read; the
/// check removed whole would read a guid out of the zeros.
#[test]
fn a_handle_the_layer_did_not_make_is_refused_before_it_is_read() {
    let forged = Box::into_raw(Box::new([0u64; 64])) as fmi_slave::sys::fmi2Component;
    // SAFETY: fmi2DoStep of this test binary's Tiny export; `forged` is readable memory, which
    // the layer must only inspect for its magic
    let st = unsafe { fmi2DoStep(forged, 0.0, 0.01, 1) };
    assert_eq!(st, fmi_slave::sys::fmi2Status_fmi2Error);
    // SAFETY: the same for fmi2FreeInstance, which must leave a foreign pointer alone
    unsafe { fmi2FreeInstance(forged) };
    // SAFETY: made by Box::into_raw above and freed once, here
    drop(unsafe { Box::from_raw(forged as *mut [u64; 64]) });
}

/// An FMI 3.0 instance handed to an FMI 2.0 function: the magic says which interface made a
/// handle, so fmi2DoStep answers fmi2Error and fmi2FreeInstance leaves it alone (the check
/// removed whole would step it as an FMI 2.0 instance and free it twice).
#[test]
fn a_handle_of_the_other_interface_is_refused_by_its_magic() {
    use fmi_slave::fmi3::sys as s3;
    unsafe extern "C" fn quiet(
        _: *mut std::ffi::c_void,
        _: s3::fmi3Status,
        _: s3::fmi3String,
        _: s3::fmi3String,
    ) {
    }
    let name = std::ffi::CString::new("other").unwrap();
    let token = std::ffi::CString::new(Tiny::DESCRIPTION.guid).unwrap();
    let resources = std::ffi::CString::new("/tmp/").unwrap();
    // SAFETY: this binary's Tiny exports, with valid strings and callback
    let c3 = unsafe {
        fmi3InstantiateCoSimulation(
            name.as_ptr(),
            token.as_ptr(),
            resources.as_ptr(),
            false,
            false,
            false,
            false,
            std::ptr::null(),
            0,
            std::ptr::null_mut(),
            Some(quiet),
            None,
        )
    };
    assert!(!c3.is_null());
    // SAFETY: a live FMI 3.0 instance given to FMI 2.0 entry points, which must refuse it
    unsafe {
        assert_eq!(
            fmi2DoStep(c3, 0.0, 0.01, 1),
            fmi_slave::sys::fmi2Status_fmi2Error
        );
        fmi2FreeInstance(c3);
        fmi3FreeInstance(c3);
    }
}
