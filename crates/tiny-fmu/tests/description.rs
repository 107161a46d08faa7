//! The model description packed into Tiny.fmu (`crates/tiny-fmu/Tiny.xml`) and the model's own
//! variable table (`crates/tiny-fmu/src/model.rs`, the one the slave layer checks calls
//! against) describe the same FMU: identity, every variable's name, value reference, type,
//! causality, variability, initial, start and range, the outputs and their dependencies.

use fmi_slave::FmuModel;
use fmi_slave::description::Start;
use tiny::Tiny;

fn start(s: Start) -> Option<String> {
    match s {
        Start::None => None,
        Start::Real(x) => Some(format!("{x:?}")),
        Start::Integer(i) => Some(i.to_string()),
        Start::Boolean(b) => Some(b.to_string()),
        Start::String(s) => Some(s.to_string()),
    }
}

#[test]
fn the_packed_description_is_the_models_own_table() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/Tiny.xml");
    let xml = std::fs::read_to_string(path).unwrap();
    let md = model_description::parse(&xml).unwrap();
    let own = Tiny::DESCRIPTION;
    assert_eq!(md.guid, own.guid);
    assert_eq!(md.model_name, own.model_name);
    assert_eq!(md.model_identifier, own.model_identifier);
    assert_eq!(md.can_get_and_set_fmu_state, own.can_get_and_set_fmu_state);
    assert_eq!(
        md.model_exchange_identifier.is_some(),
        own.model_exchange,
        "Model Exchange declared in both or neither"
    );
    assert_eq!(md.log_categories, own.log_categories);
    assert_eq!(md.variables.len(), own.variables.len());
    for (x, r) in md.variables.iter().zip(own.variables) {
        let n = r.name;
        assert_eq!(x.name, n);
        assert_eq!(x.vr, r.vr, "{n}");
        assert_eq!(x.ty.name(), r.ty.name(), "{n}");
        // one schema: the reader's words and the table's are the same types
        assert_eq!(x.causality, r.causality, "{n}");
        assert_eq!(x.variability, r.variability, "{n}");
        assert_eq!(x.initial, r.initial, "{n}");
        let parse = |s: &Option<String>| s.as_ref().map(|s| s.parse::<f64>().unwrap());
        assert_eq!(parse(&x.min), r.min, "{n} min");
        assert_eq!(parse(&x.max), r.max, "{n} max");
        match (r.start, &x.start) {
            (Start::Real(a), Some(b)) => assert_eq!(b.parse::<f64>().unwrap(), a, "{n}"),
            (s, b) => assert_eq!(b, &start(s), "{n}"),
        }
    }
    let outputs: Vec<(usize, Vec<usize>)> = md
        .outputs
        .iter()
        .map(|u| match &u.dependencies {
            model_description::Dependency::On(d) => (u.index, d.clone()),
            model_description::Dependency::All => panic!("output {} depends on all", u.index),
        })
        .collect();
    let own_outputs: Vec<(usize, Vec<usize>)> = own
        .outputs
        .iter()
        .map(|u| (u.index, u.dependencies.unwrap().to_vec()))
        .collect();
    assert_eq!(outputs, own_outputs);
    // the Model Exchange state: x, whose derivative is der(x)
    let state = own.continuous_states[0];
    let der = md.derivatives[0].index;
    let der_var = md.at_index(der).unwrap();
    assert_eq!(der_var.vr, state.derivative);
    assert_eq!(
        md.at_index(der_var.derivative.unwrap()).unwrap().vr,
        state.state
    );
}
