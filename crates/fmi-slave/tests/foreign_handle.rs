//! A handle of another model of this layer is refused by its guid. Two FMUs built on the layer
//! carry the same magic word in their handles, so an importer that mixes up two FMUs' handles
//! (or two FMUs in one process that share an entry point) reaches the layer with a live
//! handle of the wrong model: it must get fmi2Error, not the other model's memory taken for
//! its own. The two models here have the same layout, so a layer that skipped the guid check
//! would answer fmi2OK on the wrong instance, which this test tells apart. (FMU binaries
//! cannot both be linked into one test: their C entry points would collide; the generic
//! entry points are called directly instead, as the export macros call them.)

use fmi_conformance::{ERROR, LogSink, OK, callbacks};
use fmi_slave::__private::fmi2 as api;
use fmi_slave::__private::value_type::Real;
use fmi_slave::description::*;
use fmi_slave::{FmuModel, Logger, ModelResult, StepOutcome};
use serde::{Deserialize, Serialize};

const VARS: &[Variable] = &[Variable {
    name: "x",
    vr: 0,
    ty: Fmi2Type::Real,
    causality: Causality::Input,
    variability: Variability::Continuous,
    initial: Initial::Exact,
    start: Start::Real(0.0),
    min: None,
    max: None,
    description: "",
}];

fn lookup(ty: Fmi2Type, vr: u32) -> Option<&'static Variable> {
    VARS.iter().find(|v| v.ty == ty && v.vr == vr)
}

/// A model with one input, its guid `G`.
macro_rules! model {
    ($name:ident, $guid:literal) => {
        #[derive(Clone, Serialize, Deserialize)]
        struct $name {
            x: f64,
        }

        impl FmuModel for $name {
            const DESCRIPTION: ModelDescription = ModelDescription {
                guid: $guid,
                model_name: stringify!($name),
                model_identifier: stringify!($name),
                can_get_and_set_fmu_state: true,
                log_categories: &["logStatusError", "logCalls"],
                variables: VARS,
                outputs: &[],
                initial_unknowns: &[],
                continuous_states: &[],
                model_exchange: false,
                lookup,
            };
            fn new() -> Self {
                $name { x: 0.0 }
            }
            fn get_real(&mut self, _vr: u32) -> ModelResult<f64> {
                Ok(self.x)
            }
            fn set_real(&mut self, _vr: u32, value: f64) -> ModelResult<()> {
                self.x = value;
                Ok(())
            }
            fn get_boolean(&mut self, _vr: u32) -> ModelResult<bool> {
                Ok(false)
            }
            fn enter_initialization(&mut self, _t: f64, _log: &Logger) -> ModelResult<()> {
                Ok(())
            }
            fn exit_initialization(&mut self, _log: &Logger) -> ModelResult<()> {
                Ok(())
            }
            fn terminate(&mut self, _log: &Logger) -> ModelResult<()> {
                Ok(())
            }
            fn do_step(&mut self, _t: f64, _h: f64, _log: &Logger) -> ModelResult<StepOutcome> {
                Ok(StepOutcome::Ok)
            }
        }
    };
}

model!(First, "{first-test-model}");
model!(Second, "{second-test-model}");

#[test]
fn a_handle_of_another_model_of_the_layer_is_refused_and_left_intact() {
    let sink = LogSink::new();
    let cb = callbacks(&sink);
    let x = [0u32];
    // SAFETY: the pointers are valid for each call; c is freed once at the end, by its model.
    unsafe {
        let c = api::instantiate::<First>(
            c"first".as_ptr(),
            1,
            c"{first-test-model}".as_ptr(),
            std::ptr::null(),
            &cb,
            0,
            0,
        );
        assert!(!c.is_null());
        assert_eq!(api::setup_experiment::<First>(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(api::enter_initialization_mode::<First>(c), OK);
        assert_eq!(api::exit_initialization_mode::<First>(c), OK);
        // the other model's entry points refuse the handle
        assert_eq!(api::do_step::<Second>(c, 0.0, 0.1, 1), ERROR);
        assert_eq!(
            api::set::<Second, Real>(c, "fmi2SetReal", x.as_ptr(), 1, &7.0, api::decode::real),
            ERROR
        );
        let mut v = -1.0;
        assert_eq!(
            api::get::<Second, Real>(c, "fmi2GetReal", x.as_ptr(), 1, &mut v),
            ERROR
        );
        assert_eq!(v, -1.0, "nothing written");
        // nor free it: the handle stays First's, unchanged and usable
        api::free_instance::<Second, api::Rules>(c, "fmi2FreeInstance");
        assert_eq!(
            api::get::<First, Real>(c, "fmi2GetReal", x.as_ptr(), 1, &mut v),
            OK
        );
        assert_eq!(v, 0.0, "the Second's fmi2SetReal did not reach it");
        assert_eq!(api::do_step::<First>(c, 0.0, 0.1, 1), OK, "{}", sink.dump());
        api::free_instance::<First, api::Rules>(c, "fmi2FreeInstance");
    }
}
