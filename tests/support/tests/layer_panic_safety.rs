//! The generic FMI layer with a deliberately faulty model: a panic inside the model must come
//! back as fmi2Error with a log message, leave the instance in the error state (from which
//! fmi2Reset recovers), and never unwind into C.

use flexarm::fmi2::api;
use flexarm::fmi2::description::*;
use flexarm::fmi2::{Fmi2Model, Logger, ModelResult, StepOutcome};
use fmi_test_support::sys::*;
use fmi_test_support::{ERROR, LogSink, OK, callbacks};
use serde::{Deserialize, Serialize};

const VARS: &[Variable] = &[Variable {
    name: "x",
    vr: 0,
    ty: VarType::Real,
    causality: Causality::Input,
    variability: Variability::Continuous,
    initial: Initial::Exact,
    start: Start::Real(0.0),
    min: None,
    max: None,
    description: "input that makes the model panic when set to 13",
}];

fn lookup(ty: VarType, vr: u32) -> Option<&'static Variable> {
    (ty == VarType::Real && vr == 0).then_some(&VARS[0])
}

#[derive(Clone, Serialize, Deserialize)]
struct Faulty {
    x: f64,
}

impl Fmi2Model for Faulty {
    const DESCRIPTION: ModelDescription = ModelDescription {
        guid: "{faulty-test-model}",
        model_name: "Faulty",
        model_identifier: "Faulty",
        log_categories: &["logStatusError", "logStatusWarning", "logCalls"],
        variables: VARS,
        lookup,
    };
    fn new() -> Self {
        Faulty { x: 0.0 }
    }
    fn get_real(&mut self, _vr: u32) -> ModelResult<f64> {
        Ok(self.x)
    }
    fn set_real(&mut self, _vr: u32, value: f64) -> ModelResult<()> {
        self.x = value;
        Ok(())
    }
    fn enter_initialization(&mut self, _t: f64, _log: &Logger) -> ModelResult<()> {
        Ok(())
    }
    fn exit_initialization(&mut self, _log: &Logger) -> ModelResult<()> {
        Ok(())
    }
    fn do_step(&mut self, _t: f64, _h: f64, _log: &Logger) -> ModelResult<StepOutcome> {
        if self.x == 13.0 {
            panic!("model bug triggered by x = 13");
        }
        Ok(StepOutcome::Ok)
    }
}

#[test]
fn a_panic_in_the_model_becomes_fmi2error_and_reset_recovers() {
    let sink = LogSink::new();
    let cb = callbacks(&sink);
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
        assert_eq!(api::enter_initialization_mode::<Faulty>(c), OK);
        assert_eq!(api::exit_initialization_mode::<Faulty>(c), OK);
        let vr = 0u32;
        assert_eq!(api::set_real::<Faulty>(c, &vr, 1, &13.0), OK);
        assert_eq!(api::do_step::<Faulty>(c, 0.0, 0.1, 1), ERROR);
        let e = sink
            .find(&["fmi2DoStep", "panic", "x = 13"])
            .unwrap_or_else(|| panic!("{}", sink.dump()));
        assert_eq!(e.status, fmi2Status_fmi2Error);
        // error state: stepping is refused, reset recovers
        assert_eq!(api::do_step::<Faulty>(c, 0.0, 0.1, 1), ERROR);
        assert!(
            sink.find(&["fmi2DoStep", "illegal call sequence", "state error"])
                .is_some(),
            "{}",
            sink.dump()
        );
        assert_eq!(api::reset::<Faulty>(c), OK);
        assert_eq!(api::setup_experiment::<Faulty>(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(api::enter_initialization_mode::<Faulty>(c), OK);
        assert_eq!(api::exit_initialization_mode::<Faulty>(c), OK);
        assert_eq!(api::do_step::<Faulty>(c, 0.0, 0.1, 1), OK);
        api::free_instance::<Faulty>(c);
    }
}

#[test]
fn a_component_of_another_fmu_type_is_refused() {
    // A pointer that is not one of this FMU's instances (here: a plain buffer) is an error.
    let mut junk = [0u64; 16];
    let c = junk.as_mut_ptr() as fmi2Component;
    assert_eq!(unsafe { api::do_step::<Faulty>(c, 0.0, 0.1, 1) }, ERROR);
}
