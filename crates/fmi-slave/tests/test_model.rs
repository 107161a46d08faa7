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

fn target() -> fmi_slave::conformance::suite::Target {
    fmi_slave::conformance::suite::Target::new(fmi_slave::fmi2_api!(self), Tiny::DESCRIPTION, 0.01)
}

fmi_slave::conformance_tests!(target());

/// The FMI 3.0 suite against the same model (module documentation).
mod fmi3 {
    use super::*;

    fn target() -> fmi_slave::conformance::fmi3::Target3 {
        fmi_slave::conformance::fmi3::Target3::new(
            fmi_slave::fmi3_api!(crate),
            fmi_slave::fmi2_api!(crate),
            Tiny::DESCRIPTION,
            0.01,
        )
    }

    fmi_slave::conformance3_tests!(target());
}

/// The Model Exchange suite against the same model.
mod model_exchange {
    use super::*;

    fn target() -> fmi_slave::conformance::model_exchange::MeTarget {
        fmi_slave::conformance::model_exchange::MeTarget {
            api: fmi_slave::fmi2_api!(crate),
            me: fmi_slave::fmi2_me_api!(crate),
            description: Tiny::DESCRIPTION,
        }
    }

    fmi_slave::model_exchange_tests!(target());

    /// A nominal the model gives that is not finite and > 0 is an error naming the state's
    /// index; the least positive double is a nominal.
    #[test]
    fn a_nominal_that_is_not_positive_is_an_error() {
        for (k, ok) in [(0.0, false), (5e-324, true), (2.0, true)] {
            let m = target().slave("nominals");
            assert_eq!(m.s.set_real(1, k), 0);
            match m.nominals() {
                Ok(n) => assert!(ok && n == [k], "k = {k}: {n:?}"),
                Err(st) => {
                    assert!(!ok, "k = {k}");
                    fmi_slave::conformance::assert_error_logged(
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
    let s = target().slave("strings");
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
    let s = target().slave("overflow");
    s.initialize();
    assert_eq!(s.set_real(0, 100.0), 0); // u
    assert_eq!(s.set_real(2, 1e308), 0); // gain (tunable, unbounded)
    assert_eq!(s.do_step(0.0, 1.0), 0);
    let st = s.get_real(4).unwrap_err(); // y = gain * x = inf
    fmi_slave::conformance::assert_error_logged(&s, st, &["fmi2GetReal", "(y)", "non-finite"]);
}

/// The end of a step, t + h, must be finite, and only that is checked: on a clock at 1e200 a
/// step of 1e200 ends at 2e200 and is taken (this model integrates any step length exactly),
/// while on a clock at 1e308 a step of 1e308 would end past the largest double and is refused
/// with a message naming both numbers, before the model or the clock sees it.
#[test]
fn a_step_is_refused_exactly_when_its_end_overflows() {
    let s = target().slave("huge-finite");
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

    let s = target().slave("overflowing");
    assert_eq!(s.setup(1e308), 0);
    assert_eq!(s.enter_init(), 0);
    assert_eq!(s.exit_init(), 0);
    let st = s.do_step(1e308, 1e308);
    fmi_slave::conformance::assert_error_logged(
        &s,
        st,
        &[
            "fmi2DoStep",
            "currentCommunicationPoint 100000000",
            "is not finite",
        ],
    );
}
