//! The slave layer's way of ending a simulation, through the C ABI of Counter.fmu: FMI 2.0
//! fmi2DoStep returns fmi2Discard at end_time with fmi2Terminated true and
//! fmi2LastSuccessfulTime the step's end, the outputs stay readable in stepFailed, another
//! step is refused and fmi2Terminate ends the instance; FMI 3.0 fmi3DoStep returns OK with
//! terminateSimulation at the same step and not before. The description file is the model's
//! table.

// Calls into the FMU's C entry points: each block says why it is sound.
#![allow(unsafe_code)]

use counter::Counter;
use fmi_conformance::suite::Target;
use fmi_slave::FmuModel;
use fmi_slave::sys::*;

fn target() -> Target {
    Target::new(
        fmi_conformance::fmi2_api!(counter),
        Counter::DESCRIPTION,
        0.2,
    )
}

#[test]
fn fmi2_ends_the_simulation_with_discard_and_terminated_at_the_end_time() {
    let s = target().instance("ending");
    assert_eq!(s.set_real(1, 1.0), 0); // end_time
    s.initialize();
    let h = 0.25;
    for k in 0..3 {
        assert_eq!(s.do_step(k as f64 * h, h), fmi2Status_fmi2OK, "step {k}");
    }
    let st = s.do_step(0.75, h);
    assert_eq!(st, fmi2Status_fmi2Discard, "{}", s.log.dump());
    let mut done: fmi2Boolean = 0;
    // SAFETY: a live instance; one writable fmi2Boolean
    let q = unsafe { (s.api.get_boolean_status)(s.c, fmi2StatusKind_fmi2Terminated, &mut done) };
    assert_eq!((q, done), (fmi2Status_fmi2OK, 1));
    let mut last = f64::NAN;
    // SAFETY: as above, one writable fmi2Real
    let q =
        unsafe { (s.api.get_real_status)(s.c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut last) };
    assert_eq!((q, last), (fmi2Status_fmi2OK, 1.0));
    // the outputs at the last successful time stay readable
    assert_eq!(s.get_integer(0), Ok(1));
    assert_eq!(s.get_real(2), Ok(1.0));
    // terminate ends the instance (stepFailed allows it, FMI 2.0.4 section 4.2.4)
    assert_eq!(s.terminate(), fmi2Status_fmi2OK, "{}", s.log.dump());
    // and on another instance, a step after the end is refused naming the state
    let s = target().instance("after-the-end");
    assert_eq!(s.set_real(1, 0.25), 0);
    s.initialize();
    assert_eq!(s.do_step(0.0, h), fmi2Status_fmi2Discard);
    let st = s.do_step(h, h);
    fmi_conformance::assert_error_logged(&s, st, &["fmi2DoStep", "stepFailed"]);
}

#[test]
fn fmi3_ends_the_simulation_with_terminate_simulation_at_the_end_time() {
    let t = fmi_conformance::fmi3::Target::new(
        fmi_conformance::fmi3_api!(counter),
        fmi_conformance::fmi2_api!(counter),
        Counter::DESCRIPTION,
        0.2,
    );
    let s = t.instance("ending3");
    s.initialize(0.0);
    let mut ends = Vec::new();
    for k in 0..50 {
        let r = s.do_step(k as f64 * 0.2, 0.2);
        assert_eq!(r.status, 0, "step {k}");
        assert!(!r.event_handling_needed && !r.early_return);
        if r.terminate_simulation {
            ends.push((k, r.last_successful_time));
            break;
        }
    }
    // end_time 9 s at 0.2 s: the 45th step, ending at 9
    assert_eq!(ends.len(), 1, "{ends:?}");
    let (k, last) = ends[0];
    assert_eq!(k, 44);
    assert!((last - 9.0).abs() < 1e-12, "{last}");
    assert_eq!(s.get_f64(&[2]).unwrap(), vec![9.0]);
}

#[test]
fn the_packed_description_is_the_models_own_table() {
    let xml = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/Counter.xml")).unwrap();
    let md = model_description::parse(&xml).unwrap();
    let own = Counter::DESCRIPTION;
    assert_eq!(
        (
            md.guid.as_str(),
            md.model_name.as_str(),
            md.model_identifier.as_str()
        ),
        (own.guid, own.model_name, own.model_identifier)
    );
    assert_eq!(md.model_exchange_identifier.is_some(), own.model_exchange);
    assert_eq!(md.variables.len(), own.variables.len());
    for (x, r) in md.variables.iter().zip(own.variables) {
        assert_eq!(
            (x.name.as_str(), x.vr, x.ty.name()),
            (r.name, r.vr, r.ty.name())
        );
        let start = x.start.as_ref().map(|s| s.parse::<f64>().unwrap());
        let want = match r.start {
            fmi_slave::description::Start::Real(v) => Some(v),
            _ => None,
        };
        assert_eq!(start, want, "{}", r.name);
        assert_eq!(
            x.min.as_ref().map(|m| m.parse::<f64>().unwrap()),
            r.min,
            "{}",
            r.name
        );
    }
    let outputs: Vec<usize> = md.outputs.iter().map(|u| u.index).collect();
    assert_eq!(
        outputs,
        own.outputs.iter().map(|u| u.index).collect::<Vec<_>>()
    );
}
