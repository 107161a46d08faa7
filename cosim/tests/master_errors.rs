//! `flexarm-cosim simulate` on broken systems: every fault gives its named error (file, element,
//! connector) and a non-zero exit; an FMU failing mid-run stops the run with the results so far
//! written. Fixtures are made from the packed FMUs and systems/ifntsmc2 (run
//! `cargo run --release -p fmu-pack` first; the README's test command does).

use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("flexarm-master-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(d.join("resources")).unwrap();
    d
}

/// A copy of systems/ifntsmc2 with its resources, the SSD passed through `edit`.
fn fixture(name: &str, edit: impl Fn(String) -> String) -> PathBuf {
    let d = scratch(name);
    let fmu_dir = root().join("target/fmu");
    for f in ["RigidFlexibleArm.fmu", "IFNTSMC.fmu"] {
        let src = fmu_dir.join(f);
        assert!(
            src.exists(),
            "{} is missing: run `cargo run --release -p fmu-pack` first",
            src.display()
        );
        std::fs::copy(src, d.join("resources").join(f)).unwrap();
    }
    for e in std::fs::read_dir(root().join("systems/params")).unwrap() {
        let p = e.unwrap().path();
        std::fs::copy(&p, d.join("resources").join(p.file_name().unwrap())).unwrap();
    }
    let ssd = std::fs::read_to_string(root().join("systems/ifntsmc2/SystemStructure.ssd")).unwrap();
    let edited = edit(ssd.clone());
    std::fs::write(d.join("SystemStructure.ssd"), edited).unwrap();
    d
}

fn simulate(system: &Path) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_flexarm-cosim"))
        .args([
            "simulate",
            system.to_str().unwrap(),
            "--stop",
            "0.02",
            "--out",
        ])
        .arg(system.join("out.csv"))
        .output()
        .unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

#[track_caller]
fn fails_with(system: &Path, needles: &[&str]) {
    let (ok, _, err) = simulate(system);
    assert!(!ok, "expected a non-zero exit for {}", system.display());
    for n in needles {
        assert!(err.contains(n), "stderr lacks {n:?}:\n{err}");
    }
}

/// Rewrites an FMU archive with its modelDescription.xml passed through `edit` and, optionally,
/// a replacement binary.
fn rewrite_fmu(path: &Path, edit: impl Fn(String) -> String, binary: Option<&[u8]>) {
    let bytes = std::fs::read(path).unwrap();
    let mut zin = zip::ZipArchive::new(std::io::Cursor::new(bytes)).unwrap();
    let mut zout = zip::ZipWriter::new(std::fs::File::create(path).unwrap());
    for i in 0..zin.len() {
        let mut f = zin.by_index(i).unwrap();
        let name = f.name().unwrap().to_string();
        let mut data = Vec::new();
        f.read_to_end(&mut data).unwrap();
        if name == "modelDescription.xml" {
            data = edit(String::from_utf8(data).unwrap()).into_bytes();
        } else if let (true, Some(b)) = (name.starts_with("binaries/"), binary) {
            data = b.to_vec();
        }
        zout.start_file(name, zip::write::SimpleFileOptions::default())
            .unwrap();
        zout.write_all(&data).unwrap();
    }
    zout.finish().unwrap();
}

#[test]
fn the_unmodified_fixture_runs() {
    let d = fixture("good", |s| s);
    let (ok, out, err) = simulate(&d);
    assert!(ok, "{err}");
    assert!(out.contains("10 steps"), "{out}");
}

#[test]
fn a_missing_system_and_a_broken_archive_are_named() {
    fails_with(
        Path::new("/nonexistent/system.ssp"),
        &["system not found", "/nonexistent/system.ssp"],
    );
    let d = scratch("broken-ssp");
    let f = d.join("broken.ssp");
    std::fs::write(&f, b"this is not a zip file").unwrap();
    fails_with(&f, &["broken.ssp", "broken archive"]);
}

#[test]
fn unknown_components_and_connectors_are_named() {
    let d = fixture("unknown-component", |s| {
        s.replacen(
            r#"startElement="plant" startConnector="theta1""#,
            r#"startElement="plnt" startConnector="theta1""#,
            1,
        )
    });
    fails_with(
        &d,
        &[
            "SystemStructure.ssd:",
            "unknown component plnt",
            "plnt.theta1",
        ],
    );
    let d = fixture("unknown-connector", |s| {
        s.replacen(
            r#"endElement="controller" endConnector="theta2""#,
            r#"endElement="controller" endConnector="thetaX""#,
            1,
        )
    });
    fails_with(&d, &["unknown connector controller.thetaX"]);
}

#[test]
fn type_and_unit_mismatches_are_named() {
    let d = fixture("type", |s| {
        s.replacen(
            r#"<ssd:Connector name="u1" kind="input"><ssc:Real/>"#,
            r#"<ssd:Connector name="u1" kind="input"><ssc:Integer/>"#,
            1,
        )
    });
    fails_with(
        &d,
        &[
            "component plant",
            "type mismatch at connector u1",
            "Integer",
            "Real",
        ],
    );
    let d = fixture("unit", |s| {
        s.replacen(
            r#"<ssd:Connector name="u1" kind="input"><ssc:Real/>"#,
            r#"<ssd:Connector name="u1" kind="input"><ssc:Real unit="rad"/>"#,
            1,
        )
    });
    fails_with(&d, &["unit mismatch at connector u1", "rad", "N.m"]);
}

#[test]
fn an_input_fed_twice_is_named_with_both_connections() {
    let d = fixture("twice", |s| {
        s.replacen(
            "    </ssd:Connections>",
            "      <ssd:Connection startElement=\"plant\" startConnector=\"theta2\" endElement=\"controller\" endConnector=\"theta1\"/>\n    </ssd:Connections>",
            1,
        )
    });
    fails_with(&d, &["input controller.theta1 is fed twice", "line"]);
}

#[test]
fn a_dangling_or_broken_fmu_is_named() {
    let d = fixture("dangling", |s| {
        s.replace("resources/IFNTSMC.fmu", "resources/Missing.fmu")
    });
    fails_with(
        &d,
        &[
            "component controller",
            "resources/Missing.fmu not found (dangling path",
        ],
    );
    let d = fixture("broken-fmu", |s| s);
    std::fs::write(d.join("resources/IFNTSMC.fmu"), b"garbage").unwrap();
    fails_with(&d, &["IFNTSMC.fmu: broken archive"]);
}

#[test]
fn a_guid_mismatch_a_missing_symbol_and_a_wrong_kind_are_named() {
    let d = fixture("guid", |s| s);
    rewrite_fmu(
        &d.join("resources/RigidFlexibleArm.fmu"),
        |x| x.replace("{8c5a1f3e-", "{0c5a1f3e-"),
        None,
    );
    fails_with(&d, &["fmi2Instantiate of plant failed", "wrong guid"]);

    // A library that exports one entry point only.
    let d = fixture("symbol", |s| s);
    let c = d.join("tiny.c");
    std::fs::write(&c, "const char *fmi2GetVersion(void) { return \"2.0\"; }\n").unwrap();
    let so = d.join("tiny.so");
    let st = Command::new("cc")
        .args(["-shared", "-fPIC", "-o"])
        .arg(&so)
        .arg(&c)
        .status()
        .expect("a C compiler (cc)");
    assert!(st.success());
    let lib = std::fs::read(&so).unwrap();
    rewrite_fmu(&d.join("resources/RigidFlexibleArm.fmu"), |x| x, Some(&lib));
    fails_with(&d, &["lacks the required symbol(s)", "fmi2DoStep"]);

    let d = fixture("fmi3", |s| s);
    rewrite_fmu(
        &d.join("resources/IFNTSMC.fmu"),
        |x| x.replacen("fmiVersion=\"2.0\"", "fmiVersion=\"3.0\"", 1),
        None,
    );
    fails_with(&d, &["wrong kind", "fmiVersion 3.0"]);
    let d = fixture("me", |s| s);
    rewrite_fmu(
        &d.join("resources/IFNTSMC.fmu"),
        |x| x.replacen("<CoSimulation ", "<ModelExchange ", 1),
        None,
    );
    fails_with(&d, &["wrong kind", "no CoSimulation"]);
}

#[test]
fn an_algebraic_loop_is_reported() {
    let d = fixture("loop", |s| {
        s.replacen(
            r#"<ssd:Connection startElement="plant" startConnector="theta1" endElement="controller" endConnector="theta1"/>"#,
            r#"<ssd:Connection startElement="controller" startConnector="y1" endElement="controller" endConnector="theta1"/>"#,
            1,
        )
        .replacen(
            r#"<ssd:Connector name="u1" kind="output">"#,
            "<ssd:Connector name=\"y1\" kind=\"output\"><ssc:Real/></ssd:Connector>\n          <ssd:Connector name=\"u1\" kind=\"output\">",
            1,
        )
    });
    fails_with(
        &d,
        &["algebraic loop", "controller.y1 -> controller.theta1"],
    );
}

#[test]
fn a_parameter_that_matches_nothing_and_a_bad_value_are_named() {
    let d = fixture("param", |s| s);
    let ssv = d.join("resources/setA-2modes.ssv");
    let text = std::fs::read_to_string(&ssv).unwrap();
    std::fs::write(&ssv, text.replacen(r#"name="rho""#, r#"name="rhoo""#, 1)).unwrap();
    fails_with(
        &d,
        &[
            "match no variable",
            "rhoo in resources/setA-2modes.ssv",
            "plant, controller",
        ],
    );
    let d = fixture("value", |s| s);
    let ssv = d.join("resources/ifntsmc2.ssv");
    let text = std::fs::read_to_string(&ssv).unwrap();
    std::fs::write(
        &ssv,
        text.replacen(
            r#"<ssv:Integer value="4"/>"#,
            r#"<ssv:Integer value="four"/>"#,
            1,
        ),
    )
    .unwrap();
    fails_with(
        &d,
        &[
            "resources/ifntsmc2.ssv:",
            "method",
            "\"four\" is not a valid Integer",
        ],
    );
}

#[test]
fn an_fmu_error_mid_run_stops_cleanly_with_the_results_so_far() {
    // The plant alone, pushed by a huge disturbance torque until its state overflows.
    let d = scratch("midrun");
    std::fs::copy(
        root().join("target/fmu/RigidFlexibleArm.fmu"),
        d.join("resources/RigidFlexibleArm.fmu"),
    )
    .unwrap();
    std::fs::write(
        d.join("resources/push.ssv"),
        r#"<?xml version="1.0" encoding="UTF-8"?>
<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="push">
  <ssv:Parameters><ssv:Parameter name="d2"><ssv:Real value="1000000.0"/></ssv:Parameter></ssv:Parameters>
</ssv:ParameterSet>
"#,
    )
    .unwrap();
    std::fs::write(
        d.join("SystemStructure.ssd"),
        r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" version="1.0" name="midrun">
  <ssd:System name="midrun">
    <ssd:Elements>
      <ssd:Component name="plant" source="resources/RigidFlexibleArm.fmu">
        <ssd:ParameterBindings><ssd:ParameterBinding source="resources/push.ssv"/></ssd:ParameterBindings>
      </ssd:Component>
    </ssd:Elements>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0.0" stopTime="5.0"/>
</ssd:SystemStructureDescription>
"#,
    )
    .unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_flexarm-cosim"))
        .args(["simulate", d.to_str().unwrap(), "--out"])
        .arg(d.join("out.csv"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(
        err.contains("plant: fmi2DoStep at t = ") && err.contains("results up to"),
        "{err}"
    );
    let csv = std::fs::read_to_string(d.join("out.csv")).unwrap();
    let rows = csv.lines().count() - 1;
    assert!(rows > 10 && rows < 2501, "{rows} rows written");
}
