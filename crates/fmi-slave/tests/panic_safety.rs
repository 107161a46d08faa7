//! The layer with a deliberately faulty model: a panic inside any model method must come back
//! as fmi2Error with a log message naming the function, leave the instance in the error state
//! (from which fmi2Reset recovers), and never unwind into C. Each entry point that reaches
//! model code is probed.

use fmi_conformance::{ERROR, LogSink, OK, callbacks};
use fmi_slave::__private::fmi2 as api;
use fmi_slave::__private::fmi2::Call;
use fmi_slave::__private::value_type::{Boolean, Real};
use fmi_slave::description::*;
use fmi_slave::sys::*;
use fmi_slave::{FmuModel, Logger, ModelResult, StepOutcome};
use serde::{Deserialize, Serialize};

const VARS: &[Variable] = &[
    Variable {
        name: "x",
        vr: 0,
        ty: Fmi2Type::Real,
        causality: Causality::Input,
        variability: Variability::Continuous,
        initial: Initial::Exact,
        start: Start::Real(0.0),
        min: None,
        max: None,
        description: "the model panics in the method named by `where` once x = 13",
    },
    Variable {
        name: "where",
        vr: 1,
        ty: Fmi2Type::Real,
        causality: Causality::Parameter,
        variability: Variability::Tunable,
        initial: Initial::Exact,
        start: Start::Real(0.0),
        min: None,
        max: None,
        description: "1 get_real, 2 set_real, 3 do_step, 4 get_boolean, 5 exit_initialization, 6 enter_initialization, 7 terminate",
    },
    Variable {
        name: "flag",
        vr: 0,
        ty: Fmi2Type::Boolean,
        causality: Causality::Output,
        variability: Variability::Discrete,
        initial: Initial::Calculated,
        start: Start::None,
        min: None,
        max: None,
        description: "",
    },
];

fn lookup(ty: Fmi2Type, vr: u32) -> Option<&'static Variable> {
    VARS.iter().find(|v| v.ty == ty && v.vr == vr)
}

#[derive(Clone, Serialize, Deserialize)]
struct Faulty {
    x: f64,
    at: f64,
}

impl Faulty {
    fn maybe_panic(&self, here: f64) {
        if self.x == 13.0 && self.at == here {
            panic!("model bug triggered by x = 13 in method {here}");
        }
    }
}

impl FmuModel for Faulty {
    const DESCRIPTION: ModelDescription = ModelDescription {
        guid: "{faulty-test-model}",
        model_name: "Faulty",
        model_identifier: "Faulty",
        can_get_and_set_fmu_state: true,
        log_categories: &["logStatusError", "logStatusWarning", "logCalls"],
        variables: VARS,
        outputs: &[],
        initial_unknowns: &[],
        continuous_states: &[],
        model_exchange: false,
        lookup,
    };
    fn new() -> Self {
        Faulty { x: 0.0, at: 0.0 }
    }
    fn get_real(&mut self, _vr: u32) -> ModelResult<f64> {
        self.maybe_panic(1.0);
        Ok(self.x)
    }
    fn set_real(&mut self, vr: u32, value: f64) -> ModelResult<()> {
        self.maybe_panic(2.0);
        match vr {
            0 => self.x = value,
            _ => self.at = value,
        }
        Ok(())
    }
    fn get_boolean(&mut self, _vr: u32) -> ModelResult<bool> {
        self.maybe_panic(4.0);
        Ok(false)
    }
    fn enter_initialization(&mut self, _t: f64, _log: &Logger) -> ModelResult<()> {
        self.maybe_panic(6.0);
        Ok(())
    }
    fn exit_initialization(&mut self, _log: &Logger) -> ModelResult<()> {
        self.maybe_panic(5.0);
        Ok(())
    }
    fn terminate(&mut self, _log: &Logger) -> ModelResult<()> {
        self.maybe_panic(7.0);
        Ok(())
    }
    fn do_step(&mut self, _t: f64, _h: f64, _log: &Logger) -> ModelResult<StepOutcome> {
        self.maybe_panic(3.0);
        Ok(StepOutcome::Ok)
    }
}

/// Instantiates Faulty with `at`, x = 13, and calls `probe`; asserts fmi2Error with a panic
/// message naming `function`, the error state, and recovery by reset.
fn panics_become_errors(at: f64, function: &str, probe: impl Fn(fmi2Component) -> fmi2Status) {
    let sink = LogSink::new();
    let cb = callbacks(&sink);
    let (x, w) = ([0u32], [1u32]);
    // SAFETY: the pointers are valid for each call; c is freed once at the end.
    unsafe {
        let c = api::instantiate::<Faulty>(
            c"faulty".as_ptr(),
            1,
            c"{faulty-test-model}".as_ptr(),
            std::ptr::null(),
            &cb,
            0,
            0,
        );
        assert!(!c.is_null());
        assert_eq!(api::setup_experiment::<Faulty>(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(
            api::set::<Faulty, Real>(c, "fmi2SetReal", w.as_ptr(), 1, &at, api::decode::real),
            OK
        );
        assert_eq!(
            api::set::<Faulty, Real>(c, "fmi2SetReal", x.as_ptr(), 1, &13.0, api::decode::real),
            OK
        );
        if at != 6.0 {
            assert_eq!(api::enter_initialization_mode::<Faulty>(c), OK);
        }
        if at != 5.0 && at != 6.0 {
            assert_eq!(api::exit_initialization_mode::<Faulty>(c), OK);
        }
        assert_eq!(probe(c), ERROR, "{function}: {}", sink.dump());
        let e = sink
            .find(&[function, "panic", "x = 13"])
            .unwrap_or_else(|| panic!("{function}: {}", sink.dump()));
        assert_eq!(e.status, fmi2Status_fmi2Error);
        // error state: stepping is refused, reset recovers
        assert_eq!(api::do_step::<Faulty>(c, 0.0, 0.1, 1), ERROR);
        assert!(
            sink.find(&["fmi2DoStep", "illegal call sequence", "state error"])
                .is_some(),
            "{}",
            sink.dump()
        );
        assert_eq!(
            api::reset::<Faulty, api::Rules>(c, "fmi2Reset", Call::Reset),
            OK
        );
        assert_eq!(api::setup_experiment::<Faulty>(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(api::enter_initialization_mode::<Faulty>(c), OK);
        assert_eq!(api::exit_initialization_mode::<Faulty>(c), OK);
        assert_eq!(api::do_step::<Faulty>(c, 0.0, 0.1, 1), OK);
        api::free_instance::<Faulty, api::Rules>(c, "fmi2FreeInstance");
    }
}

#[test]
fn a_panic_in_any_model_method_becomes_fmi2error_and_reset_recovers() {
    let x = [0u32];
    // SAFETY (each probe below): c is a live instance; arrays are locals of length 1.
    panics_become_errors(1.0, "fmi2GetReal", |c| {
        let mut v = 0.0;
        // SAFETY: as above.
        unsafe { api::get::<Faulty, Real>(c, "fmi2GetReal", x.as_ptr(), 1, &mut v) }
    });
    panics_become_errors(2.0, "fmi2SetReal", |c| {
        // SAFETY: as above.
        unsafe {
            api::set::<Faulty, Real>(c, "fmi2SetReal", x.as_ptr(), 1, &1.0, api::decode::real)
        }
    });
    panics_become_errors(3.0, "fmi2DoStep", |c| {
        // SAFETY: as above.
        unsafe { api::do_step::<Faulty>(c, 0.0, 0.1, 1) }
    });
    panics_become_errors(4.0, "fmi2GetBoolean", |c| {
        let mut v = 0;
        // SAFETY: as above.
        unsafe { api::get::<Faulty, Boolean>(c, "fmi2GetBoolean", x.as_ptr(), 1, &mut v) }
    });
    panics_become_errors(6.0, "fmi2EnterInitializationMode", |c| {
        // SAFETY: as above.
        unsafe { api::enter_initialization_mode::<Faulty>(c) }
    });
    panics_become_errors(7.0, "fmi2Terminate", |c| {
        // SAFETY: as above.
        unsafe { api::terminate::<Faulty, api::Rules>(c, "fmi2Terminate", Call::Terminate) }
    });
    panics_become_errors(5.0, "fmi2ExitInitializationMode", |c| {
        // SAFETY: as above.
        unsafe { api::exit_initialization_mode::<Faulty>(c) }
    });
}

#[test]
fn a_component_of_another_fmu_type_is_refused() {
    // A pointer that is not one of this FMU's instances (here: a plain buffer) is an error.
    let mut junk = [0u64; 16];
    let c = junk.as_mut_ptr() as fmi2Component;
    // SAFETY: the buffer is 128 bytes, more than the one word the layer reads before refusing.
    assert_eq!(unsafe { api::do_step::<Faulty>(c, 0.0, 0.1, 1) }, ERROR);
}
