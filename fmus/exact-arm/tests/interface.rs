//! ExactArm.xml carries the plant's interface: every ScalarVariable of RigidFlexibleArm.xml
//! appears with the same name, value reference, causality, variability, type, unit and range,
//! in the same order (so every index stays valid). Only descriptions, the start values of
//! n_modes and geometric_stiffening, the dependencies of the projections q_i, dq_i, and the Model
//! Exchange states differ: the plant's der(q_k), der(dq_k) are der(a_k), der(da_k) here, the
//! derivatives of the coefficients a_k, da_k that follow the plant's variables, then n_nodes and
//! damping_law. When this fails, rerun scripts/gen-exactarm-xml.py.

const PLANT: &str = include_str!("../../../modelDescription/RigidFlexibleArm.xml");
const EXACT: &str = include_str!("../../../modelDescription/ExactArm.xml");

fn blocks(xml: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let mut rest = xml;
    while let Some(a) = rest.find("<ScalarVariable ") {
        let b =
            a + rest[a..].find("</ScalarVariable>").expect("closed") + "</ScalarVariable>".len();
        out.push(&rest[a..b]);
        rest = &rest[b..];
    }
    out
}

/// A variable block without its description, start value and derivative index.
fn interface(block: &str) -> String {
    let mut s = block.to_string();
    for attr in [" description=\"", " start=\"", " derivative=\""] {
        if let Some(a) = s.find(attr) {
            let b = a + attr.len() + s[a + attr.len()..].find('"').expect("closed") + 1;
            s.replace_range(a..b, "");
        }
    }
    s
}

fn name(block: &str) -> &str {
    block.split('"').nth(1).unwrap()
}

#[test]
fn the_exact_plant_has_the_plants_interface_and_its_own_states_and_parameters_besides() {
    let plant = blocks(PLANT);
    let exact = blocks(EXACT);
    assert!(plant.len() > 100);
    assert_eq!(exact.len(), plant.len() + 12 + 2);
    let mut started_differently = Vec::new();
    for (p, e) in plant.iter().zip(&exact) {
        let renamed = name(p)
            .replace("der(q", "der(a")
            .replace("der(dq", "der(da");
        let expected = interface(p).replacen(name(p), &renamed, 1);
        assert_eq!(expected, interface(e), "{}", name(p));
        if p.replace(' ', "").split("start=").nth(1) != e.replace(' ', "").split("start=").nth(1) {
            started_differently.push(name(p));
        }
    }
    assert_eq!(started_differently, ["n_modes", "geometric_stiffening"]);
    let own: Vec<&str> = exact[plant.len()..].iter().map(|b| name(b)).collect();
    let states: Vec<String> = (1..=6)
        .map(|k| format!("a{k}"))
        .chain((1..=6).map(|k| format!("da{k}")))
        .collect();
    assert_eq!(own[..12], states[..]);
    assert_eq!(own[12..], ["n_nodes", "damping_law"]);
    // each der(a_k) is the derivative of a_k, each der(da_k) of da_k
    for (k, state) in states.iter().enumerate() {
        let der = exact
            .iter()
            .find(|b| name(b) == format!("der({state})"))
            .unwrap();
        assert!(
            der.contains(&format!("derivative=\"{}\"", plant.len() + k + 1)),
            "{der}"
        );
    }
    // the outputs the controller, the estimator and the studies read are the plant's
    let section = |xml: &str, tag: &str| {
        let a = xml.find(&format!("<{tag}>")).unwrap();
        xml[a..xml.find(&format!("</{tag}>")).unwrap()].to_string()
    };
    assert_eq!(section(PLANT, "Outputs"), section(EXACT, "Outputs"));
}
