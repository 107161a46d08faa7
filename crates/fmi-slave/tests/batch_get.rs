//! fmi2GetReal hands the whole request to the model in one call (`FmuModel::get_reals`):
//! every value reference checked before the model is asked, the model's error naming the
//! variable at the index it reports, and the finiteness check applied to every value after.
//! The model here answers a request in one pass and counts how it is asked.

use fmi_conformance::{Instance, OK, assert_error_logged};
use fmi_slave::description::*;
use fmi_slave::{FmuModel, Logger, ModelResult, StepOutcome, ValueError};
use serde::{Deserialize, Serialize};
use std::sync::Mutex;

const fn real(name: &'static str, vr: u32, causality: Causality, start: Start) -> Variable {
    Variable {
        name,
        vr,
        ty: Fmi2Type::Real,
        causality,
        variability: if matches!(causality, Causality::Parameter) {
            Variability::Tunable
        } else {
            Variability::Continuous
        },
        initial: if matches!(start, Start::None) {
            Initial::Calculated
        } else {
            Initial::Exact
        },
        start,
        min: None,
        max: None,
        description: "",
    }
}

const VARS: &[Variable] = &[
    real("y0", 0, Causality::Output, Start::None),
    real("y1", 1, Causality::Output, Start::None),
    real("y2", 2, Causality::Output, Start::None),
    real("y3", 3, Causality::Output, Start::None),
    real("fail_at", 4, Causality::Parameter, Start::Real(-1.0)),
    real("nan_at", 5, Causality::Parameter, Start::Real(-1.0)),
];

fn lookup(ty: Fmi2Type, vr: u32) -> Option<&'static Variable> {
    VARS.iter().find(|v| v.ty == ty && v.vr == vr)
}

/// How one instance's model was asked: its name, the requests to `get_reals`, the calls of
/// `get_real`.
type Asked = (String, Vec<Vec<u32>>, usize);

/// How each instance's model was asked.
static ASKED: Mutex<Vec<Asked>> = Mutex::new(Vec::new());

fn asked(name: &str) -> (Vec<Vec<u32>>, usize) {
    let a = ASKED.lock().unwrap();
    a.iter()
        .find(|(n, ..)| n == name)
        .map(|(_, r, g)| (r.clone(), *g))
        .unwrap_or_default()
}

fn record(name: &str, f: impl FnOnce(&mut Vec<Vec<u32>>, &mut usize)) {
    let mut a = ASKED.lock().unwrap();
    if !a.iter().any(|(n, ..)| n == name) {
        a.push((name.to_string(), Vec::new(), 0));
    }
    let (_, r, g) = a.iter_mut().find(|(n, ..)| n == name).unwrap();
    f(r, g);
}

/// y_k = 10 + k; `fail_at` = k makes a request fail at y_k, `nan_at` = k makes y_k NaN.
/// `name` is the instance's, under which it records how it is asked.
#[derive(Clone, Serialize, Deserialize)]
struct Batch {
    fail_at: f64,
    nan_at: f64,
    name: String,
}

impl FmuModel for Batch {
    const DESCRIPTION: ModelDescription = ModelDescription {
        guid: "{batch-get-test-model}",
        model_name: "Batch",
        model_identifier: "Batch",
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
        Batch {
            fail_at: -1.0,
            nan_at: -1.0,
            name: String::new(),
        }
    }
    fn get_real(&mut self, vr: u32) -> ModelResult<f64> {
        record(&self.name, |_, g| *g += 1);
        Ok(match vr {
            4 => self.fail_at,
            5 => self.nan_at,
            _ => 10.0 + vr as f64,
        })
    }
    fn get_reals(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), ValueError> {
        record(&self.name, |r, _| r.push(vrs.to_vec()));
        for (index, (&vr, slot)) in vrs.iter().zip(out).enumerate() {
            *slot = match vr {
                4 => self.fail_at,
                5 => self.nan_at,
                _ if vr as f64 == self.fail_at => {
                    return Err(ValueError::at(index, "the model cannot give this one"));
                }
                _ if vr as f64 == self.nan_at => f64::NAN,
                _ => 10.0 + vr as f64,
            };
        }
        Ok(())
    }
    fn set_real(&mut self, vr: u32, value: f64) -> ModelResult<()> {
        match vr {
            4 => self.fail_at = value,
            5 => self.nan_at = value,
            _ => return Err(format!("Real {vr} is not settable")),
        }
        Ok(())
    }
    fn enter_initialization(&mut self, _t: f64, _log: &Logger) -> ModelResult<()> {
        Ok(())
    }
    fn exit_initialization(&mut self, _log: &Logger) -> ModelResult<()> {
        Ok(())
    }
    fn do_step(&mut self, _t: f64, _h: f64, _log: &Logger) -> ModelResult<StepOutcome> {
        Ok(StepOutcome::Ok)
    }
    fn set_string(&mut self, _vr: u32, _value: &str) -> ModelResult<()> {
        Err("no strings".into())
    }
}

fmi_slave::export_fmi2!(Batch);

/// An initialised instance whose model records its requests under `name`.
fn instance(name: &str) -> Instance {
    let s = Instance::new(
        fmi_conformance::fmi2_api!(self),
        name,
        Batch::DESCRIPTION.guid,
    );
    s.initialize();
    // The model cannot see its instance name through the C ABI; it is given here directly.
    // SAFETY: `s.c` is a live Component<Batch> made by this file's export (same guid), used by
    // this thread only, and no other reference to it is alive during this write.
    let comp = unsafe { &mut *(s.c as *mut fmi_slave::__private::dispatch::Component<Batch>) };
    comp.instance.model.name = name.to_string();
    s
}

fn get(s: &Instance, vrs: &[u32]) -> (fmi2Status, Vec<f64>) {
    let mut out = vec![f64::NAN; vrs.len()];
    // SAFETY: `s.c` is live; `vrs` and `out` have the same length.
    let st = unsafe { (s.api.get_real)(s.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
    (st, out)
}

#[test]
fn a_whole_request_reaches_the_model_in_one_call_in_the_importers_order() {
    let s = instance("whole");
    let vrs = [3, 0, 5, 2, 2, 1];
    let (st, out) = get(&s, &vrs);
    assert_eq!(st, OK, "{}", s.log.dump());
    assert_eq!(out, [13.0, 10.0, -1.0, 12.0, 12.0, 11.0]);
    let (requests, per_value) = asked("whole");
    assert_eq!(
        requests,
        vec![vrs.to_vec()],
        "one request, as the importer made it"
    );
    assert_eq!(per_value, 0, "the per-value getter is not asked");
}

#[test]
fn an_unknown_reference_is_refused_before_the_model_is_asked() {
    let s = instance("unknown");
    let (st, _) = get(&s, &[0, 1, 77, 2]);
    assert_error_logged(&s, st, &["fmi2GetReal", "unknown value reference 77"]);
    assert_eq!(asked("unknown"), (vec![], 0));
}

#[test]
fn the_models_error_names_the_variable_at_the_index_it_reports() {
    let s = instance("fails");
    assert_eq!(s.set_real(4, 2.0), OK); // fail_at = 2: y2 fails
    let (st, _) = get(&s, &[0, 1, 3, 2, 1]);
    assert_error_logged(
        &s,
        st,
        &[
            "fmi2GetReal",
            "value reference 2 (y2)",
            "cannot give this one",
        ],
    );
}

#[test]
fn a_non_finite_value_anywhere_in_the_request_is_an_error_naming_it() {
    let s = instance("nan");
    assert_eq!(s.set_real(5, 3.0), OK); // nan_at = 3: y3 is NaN
    let (st, _) = get(&s, &[0, 1, 2, 3]);
    assert_error_logged(&s, st, &["fmi2GetReal", "(y3)", "non-finite"]);
}
