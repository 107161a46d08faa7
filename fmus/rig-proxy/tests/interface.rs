//! RigProxy.xml carries the plant's interface unchanged: every ScalarVariable of
//! RigidFlexibleArm.xml (name, value reference, causality, variability, type, unit, start,
//! range, description) and its whole ModelStructure appear verbatim, in the same order (so
//! every index stays valid), tunable parameters tunable (a change goes to the rig as DCP's
//! DAT_parameter); the only additions are the proxy's rig_* parameters,
//! and the only omission the plant's Model Exchange part (the der(...) variables, the
//! Derivatives, their InitialUnknowns: a rig cannot hand its states to an importer's solver).
//! When this fails, rerun scripts/gen-rigproxy-xml.py.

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

fn section<'a>(xml: &'a str, tag: &str) -> &'a str {
    let a = xml.find(&format!("<{tag}>")).expect("opened");
    let b = xml.find(&format!("</{tag}>")).expect("closed");
    &xml[a..b]
}

const PLANT: &str = include_str!("../../../modelDescription/RigidFlexibleArm.xml");
const PROXY: &str = include_str!("../../../modelDescription/RigProxy.xml");

#[test]
fn the_proxy_has_the_plants_variables_verbatim_and_only_rig_parameters_besides() {
    let all = blocks(PLANT);
    // the plant's Model Exchange state derivatives, its last variables, are not the proxy's
    let plant: Vec<&str> = all
        .iter()
        .copied()
        .filter(|b| !b.contains(" derivative=\""))
        .collect();
    assert_eq!(all.len() - plant.len(), 18);
    assert_eq!(all[..plant.len()], plant[..], "the derivatives come last");
    let proxy = blocks(PROXY);
    assert!(plant.len() > 50);
    assert!(!PROXY.contains("derivative=") && !PROXY.contains("<ModelExchange"));
    assert_eq!(
        plant,
        proxy[..plant.len()],
        "the plant's variables, verbatim, in order"
    );
    let tunable: Vec<&str> = proxy
        .iter()
        .filter(|b| b.contains("variability=\"tunable\""))
        .map(|b| b.split('"').nth(1).unwrap())
        .collect();
    assert_eq!(
        tunable,
        ["alpha"],
        "the plant's tunable parameter, tunable on the proxy"
    );
    for extra in &proxy[plant.len()..] {
        assert!(extra.starts_with("<ScalarVariable name=\"rig_"), "{extra}");
        assert!(extra.contains("causality=\"parameter\""), "{extra}");
    }
    assert_eq!(proxy.len() - plant.len(), 10);
    // the plant's structure without Derivatives and without the derivatives' InitialUnknowns
    let mut structure = section(PLANT, "ModelStructure").to_string();
    let derivatives = section(PLANT, "Derivatives").to_string() + "</Derivatives>\n";
    assert!(structure.contains(&derivatives));
    structure = structure.replacen(&format!("  {derivatives}"), "", 1);
    for index in plant.len() + 1..=all.len() {
        let line = format!("    <Unknown index=\"{index}\"/>\n");
        assert!(structure.contains(&line), "{line}");
        structure = structure.replacen(&line, "", 1);
    }
    assert_eq!(structure, section(PROXY, "ModelStructure"));
    assert_eq!(
        section(PLANT, "UnitDefinitions"),
        section(PROXY, "UnitDefinitions")
    );
}

#[test]
fn the_proxy_declares_what_a_rig_cannot_do() {
    assert!(PROXY.contains("canGetAndSetFMUstate=\"false\" canSerializeFMUstate=\"false\""));
    assert!(PROXY.contains("modelIdentifier=\"RigProxy\""));
    let guid = |x: &str| {
        x.split("guid=\"")
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap()
            .to_string()
    };
    assert_ne!(guid(PLANT), guid(PROXY));
}

#[test]
fn the_built_in_description_matches_every_proxy_port_and_offers_no_unfed_input() {
    use rig_proxy::description::DESCRIPTION;
    let desc = dcp::SlaveDescription::parse(rig_proxy::BUILT_IN_DCPX).unwrap();
    let ports = rig_proxy::ports::match_ports(&DESCRIPTION, &desc).unwrap();
    assert!(ports.missing.is_empty(), "{:?}", ports.missing);
    assert_eq!(ports.inputs.len(), 4);
    // 31 outputs + 8 calculated parameters (f1..f6, omega_soft, alpha_star)
    assert_eq!(ports.outputs.len(), 39);
    // 41 Real, 2 Integer, 2 Boolean parameters (geometric_stiffening, validity_returns_warning)
    assert_eq!(ports.parameters.len(), 45);
}

#[test]
fn a_third_party_slave_with_fewer_variables_is_matched_and_the_rest_listed() {
    use rig_proxy::description::DESCRIPTION;
    let mut desc = dcp::SlaveDescription::parse(rig_proxy::BUILT_IN_DCPX).unwrap();
    // a real rig: torques in, encoders and strain gauges out, no parameters
    desc.variables.retain(|v| {
        ["u1", "u2", "theta1", "theta2", "strain1", "strain2"].contains(&v.name.as_str())
    });
    let ports = rig_proxy::ports::match_ports(&DESCRIPTION, &desc).unwrap();
    assert_eq!(
        (
            ports.inputs.len(),
            ports.outputs.len(),
            ports.parameters.len()
        ),
        (2, 4, 0)
    );
    assert!(ports.missing.contains(&"d1") && ports.missing.contains(&"q1"));
    assert!(ports.missing.contains(&"L1"));
    // a slave input the proxy cannot feed is an error
    let mut extra = desc.clone();
    let mut v = extra.variables[0].clone();
    v.name = "brake".into();
    v.vr = 9999;
    extra.variables.push(v);
    let e = rig_proxy::ports::match_ports(&DESCRIPTION, &extra).unwrap_err();
    assert!(e.contains("input brake has no proxy input"), "{e}");
    // a name with the wrong causality is an error
    let mut wrong = desc.clone();
    wrong
        .variables
        .iter_mut()
        .find(|v| v.name == "theta1")
        .unwrap()
        .causality = dcp::dcpx::Causality::Input;
    let e = rig_proxy::ports::match_ports(&DESCRIPTION, &wrong).unwrap_err();
    assert!(e.contains("theta1"), "{e}");
    // a type that cannot carry the FMI type is an error naming both; one that can is taken
    for (t, ok) in [
        (dcp::DataType::Float32, true),
        (dcp::DataType::Int32, false),
        (dcp::DataType::Uint8, false),
    ] {
        let mut typed = desc.clone();
        let v = typed
            .variables
            .iter_mut()
            .find(|v| v.name == "theta1")
            .unwrap();
        v.data_type = t;
        match rig_proxy::ports::match_ports(&DESCRIPTION, &typed) {
            Ok(_) => assert!(ok, "{t:?} taken for a Real"),
            Err(e) => {
                assert!(!ok, "{t:?} refused for a Real: {e}");
                assert!(
                    e.contains("theta1") && e.contains(&format!("{t:?}")) && e.contains("Real"),
                    "{e}"
                );
            }
        }
    }
}
