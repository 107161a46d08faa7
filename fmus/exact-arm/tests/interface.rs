//! ExactArm.xml carries the plant's interface: every ScalarVariable of RigidFlexibleArm.xml but
//! its Model Exchange derivatives appears with the same name, value reference, causality,
//! variability, type, unit and range, in the same order (so every index stays valid); only
//! descriptions, the start values of n_modes and geometric_stiffening and the dependencies of the
//! projections q_i, dq_i differ, and the only additions are n_nodes and damping_law. When this
//! fails, rerun scripts/gen-exactarm-xml.py.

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

/// A variable block without its description and start value.
fn interface(block: &str) -> String {
    let mut s = block.to_string();
    for attr in [" description=\"", " start=\""] {
        if let Some(a) = s.find(attr) {
            let b = a + attr.len() + s[a + attr.len()..].find('"').expect("closed") + 1;
            s.replace_range(a..b, "");
        }
    }
    s
}

#[test]
fn the_exact_plant_has_the_plants_interface_and_two_parameters_besides() {
    let plant: Vec<&str> = blocks(PLANT)
        .into_iter()
        .filter(|b| !b.contains(" derivative=\""))
        .collect();
    let exact = blocks(EXACT);
    assert!(plant.len() > 50);
    assert_eq!(exact.len(), plant.len() + 2);
    let mut started_differently = Vec::new();
    for (p, e) in plant.iter().zip(&exact) {
        let name = p.split('"').nth(1).unwrap();
        assert_eq!(interface(p), interface(e), "{name}");
        if p.replace(' ', "").split("start=").nth(1) != e.replace(' ', "").split("start=").nth(1) {
            started_differently.push(name);
        }
    }
    assert_eq!(started_differently, ["n_modes", "geometric_stiffening"]);
    let own: Vec<&str> = exact[plant.len()..]
        .iter()
        .map(|b| b.split('"').nth(1).unwrap())
        .collect();
    assert_eq!(own, ["n_nodes", "damping_law"]);
    assert!(!EXACT.contains("derivative=") && !EXACT.contains("<ModelExchange"));
    // the outputs the controller, the estimator and the studies read are the plant's
    let section = |xml: &str, tag: &str| {
        let a = xml.find(&format!("<{tag}>")).unwrap();
        xml[a..xml.find(&format!("</{tag}>")).unwrap()].to_string()
    };
    assert_eq!(section(PLANT, "Outputs"), section(EXACT, "Outputs"));
}
