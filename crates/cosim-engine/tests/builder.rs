//! Systems built in code, on the engine's test FMU (`common`): the chain put together in code
//! runs bit for bit like the same chain read from its SSD; every connection and parameter
//! error names the variable at fault; a model in Rust (a gain with direct feedthrough, the
//! engine's `Signal`) takes part like an FMU, in the feedthrough order and in the
//! algebraic-loop check.

mod common;

use common::*;
use cosim_engine::{Error, Execution, Signal, System, SystemBuilder, Value};
use std::sync::Arc;

#[test]
fn a_system_built_in_code_runs_bit_for_bit_like_its_ssd() {
    let from_ssd = chain("builder-ssd");
    let in_code = Arc::new(chain_in_code().build().unwrap());
    assert_eq!(in_code.links.len(), from_ssd.links.len());
    for (a, b) in in_code.links.iter().zip(&from_ssd.links) {
        assert_eq!((a.from, a.to, &a.label), (b.from, b.to, &b.label));
    }
    assert_eq!(in_code.origin(), "system chain (built in code)");
    assert_bitwise_equal(&run_all(&in_code, 1.0), &run_all(&from_ssd, 1.0), "chain");
}

fn fails(r: cosim_engine::Result<&mut SystemBuilder>, want: &[&str]) {
    let e = match r {
        Ok(_) => panic!("accepted; wanted {want:?}"),
        Err(e) => e.to_string(),
    };
    for w in want {
        assert!(e.contains(w), "{e:?} lacks {w:?}");
    }
}

#[test]
fn every_bad_connection_or_parameter_is_refused_by_name() {
    let mut b = SystemBuilder::new("bad");
    b.add_fmu("a", &tiny())
        .unwrap()
        .add_fmu("b", &tiny())
        .unwrap()
        .add_model("angle", Gain::with_unit(1.0, Some("rad")))
        .unwrap()
        .add_model("rate", Gain::with_unit(1.0, Some("rad/s")))
        .unwrap();
    fails(b.add_fmu("a", &tiny()), &["component a is added twice"]);
    fails(b.add_fmu("a.b", &tiny()), &["without a dot"]);
    fails(
        b.add_fmu("missing", "no/such.fmu".as_ref()),
        &["component missing", "FMU file not found: no/such.fmu"],
    );
    fails(
        b.connect("a.z", "b.u"),
        &["unknown connector a.z", "Tiny.fmu"],
    );
    fails(b.connect("c.y", "b.u"), &["unknown component c"]);
    fails(b.connect("y", "b.u"), &["not component.variable"]);
    fails(
        b.connect("a.y", "b.x"),
        &["a.y -> b.x", "causality output, not input"],
    );
    fails(
        b.connect("a.u", "b.u"),
        &["the start connector has causality input, not output"],
    );
    fails(
        b.connect("a.positive", "b.u"),
        &["type mismatch (Boolean to Real)"],
    );
    fails(
        b.connect("angle.y", "rate.u"),
        &["unit mismatch (rad to rad/s)"],
    );
    b.connect("a.y", "b.u").unwrap();
    fails(
        b.connect("a.x", "b.u"),
        &["input b.u is fed twice", "connect(a.y, b.u)"],
    );
    fails(
        b.set_parameter("a.y", Value::Real(1.0)),
        &["parameter y targets a.y, which has causality output"],
    );
    fails(
        b.set_parameter("a.order", Value::Real(1.0)),
        &["type mismatch with a.order (Integer)"],
    );
    fails(
        b.set_parameter("a.nothing", Value::Real(1.0)),
        &["a has no variable nothing"],
    );
    let e = b.step_size(-1.0).build().unwrap_err();
    assert!(
        matches!(&e, Error::System(m) if m.contains("step size must be finite and > 0")),
        "{e}"
    );
}

#[test]
fn models_in_rust_run_in_feedthrough_order_and_loops_are_refused() {
    // a chain added in the wrong order: the signal feeds g2 through g1
    let mut b = SystemBuilder::new("chain");
    b.add_model("g2", Gain::new(3.0))
        .unwrap()
        .add_model("g1", Gain::new(2.0))
        .unwrap()
        .add_model(
            "src",
            Arc::new(Signal::new("src", &["y"], |t, y| y[0] = t).unwrap()),
        )
        .unwrap();
    b.connect("g1.y", "g2.u")
        .unwrap()
        .connect("src.y", "g1.u")
        .unwrap();
    let system = b.build().unwrap();
    // src.y -> g1.u is taken before g1.y -> g2.u, so g2 sees this point's value
    assert_eq!(system.links[0].label, "src.y -> g1.u");
    let y = system.var::<f64>("g2.y").unwrap();
    let mut exec = Execution::new(system, 0.25).unwrap();
    exec.simulate_until(1.0, 10).unwrap();
    assert_eq!(exec.get(&y).unwrap(), 6.0, "3 * 2 * t at t = 1");
    let m = exec.take_messages().messages;
    assert_eq!(m.len(), 2, "{m:?}");
    assert!(m.iter().all(|m| m.text == "gain instantiated"));

    let mut b = SystemBuilder::new("loop");
    b.add_model("a", Gain::new(1.0))
        .unwrap()
        .add_model("b", Gain::new(1.0))
        .unwrap();
    b.connect("a.y", "b.u")
        .unwrap()
        .connect("b.y", "a.u")
        .unwrap();
    let e = b.build().unwrap_err();
    assert!(
        e.to_string()
            .contains("algebraic loop through direct feedthrough"),
        "{e}"
    );
}

#[test]
fn a_signal_feeding_an_input_is_its_start_value_and_its_value_at_every_point() {
    let mut b = chain_in_code();
    b.add_model(
        "source",
        Arc::new(Signal::new("source", &["u"], |_, y| y[0] = 0.3).unwrap()),
    )
    .unwrap()
    .connect("source.u", "a.u")
    .unwrap();
    let fed = by_hand(
        &Arc::new(b.build().unwrap()),
        Default::default(),
        50,
        &["b.x"],
    );
    let mut b = chain_in_code();
    b.set_parameter("a.u", Value::Real(0.3)).unwrap();
    let set = by_hand(
        &Arc::new(b.build().unwrap()),
        Default::default(),
        50,
        &["b.x"],
    );
    assert_eq!(bits(&fed, "b.x"), bits(&set, "b.x"));
    let unset: System = chain_in_code().build().unwrap();
    let unset = by_hand(&Arc::new(unset), Default::default(), 50, &["b.x"]);
    assert_ne!(bits(&fed, "b.x"), bits(&unset, "b.x"), "0.3, not 1");
}
