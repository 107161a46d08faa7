//! The engine's FMI 3.0 import, on the project's packed FMI 3.0 archives (`target/fmu3/`) and
//! the systems over them (`target/ssp3/`): every system runs as over the FMI 2.0 archives, bit
//! for bit; a system mixes FMI 2.0 and 3.0 components; an FMI 3.0 component's messages are its
//! own; an FMI 3.0 archive the engine cannot run is refused by name.

use cosim_engine::{Error, Execution, Output, Recorder, System, Table, Value};
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use test_support::{packed_fmu, packed_fmu3, packed_ssp, packed_ssp3, workspace_root};

/// `seconds` of `system` at 2 ms, every output of every component recorded.
fn run(system: &Path, seconds: f64) -> Table {
    let system =
        Arc::new(System::open(system).unwrap_or_else(|e| panic!("{}: {e}", system.display())));
    let mut exec = Execution::new(Arc::clone(&system), 0.002).unwrap();
    let rec = exec.add_observer(Recorder::new(&system, &Output::Memory, None).unwrap());
    exec.simulate_until(seconds, 1_000_000).unwrap();
    exec.terminate().unwrap();
    exec.remove_observer::<Recorder>(rec)
        .and_then(Recorder::into_table)
        .unwrap()
}

fn assert_bitwise_equal(a: &Table, b: &Table, what: &str) {
    assert_eq!(a.header, b.header, "{what}");
    assert!(a.columns[0].len() > 100, "{what}: a run of some length");
    for (name, (x, y)) in a.header.iter().zip(a.columns.iter().zip(&b.columns)) {
        let xb: Vec<u64> = x.iter().map(|v| v.to_bits()).collect();
        let yb: Vec<u64> = y.iter().map(|v| v.to_bits()).collect();
        assert!(xb == yb, "{what}: {name} differs");
    }
}

#[test]
fn systems_over_the_fmi3_archives_run_as_over_the_fmi2_ones_bit_for_bit() {
    for name in ["ifntsmc2", "smc2", "fntsmc2-limited", "ifntsmc2-truth"] {
        let two = run(&packed_ssp(name), 1.0);
        let three = run(&packed_ssp3(name), 1.0);
        assert_bitwise_equal(&two, &three, name);
        let theta = two.column("plant.theta1").unwrap();
        assert!(
            theta.last().unwrap() - theta[0] > 0.1,
            "{name}: the arm moves"
        );
    }
}

/// A system directory: the ifntsmc2 system with the plant and the controller archives given.
fn system_with(name: &str, plant: &Path, controller: &Path) -> PathBuf {
    let d = test_support::scratch_dir("fmi3-import", name);
    std::fs::copy(plant, d.join("resources/RigidFlexibleArm.fmu")).unwrap();
    std::fs::copy(controller, d.join("resources/IFNTSMC.fmu")).unwrap();
    let root = workspace_root();
    for e in std::fs::read_dir(root.join("systems/params")).unwrap() {
        let p = e.unwrap().path();
        std::fs::copy(&p, d.join("resources").join(p.file_name().unwrap())).unwrap();
    }
    std::fs::copy(
        root.join("systems/ifntsmc2/SystemStructure.ssd"),
        d.join("SystemStructure.ssd"),
    )
    .unwrap();
    d
}

#[test]
fn a_system_may_mix_fmi2_and_fmi3_components() {
    let reference = run(&packed_ssp("ifntsmc2"), 1.0);
    let (arm2, arm3) = (
        packed_fmu("RigidFlexibleArm"),
        packed_fmu3("RigidFlexibleArm"),
    );
    let (ctl2, ctl3) = (packed_fmu("IFNTSMC"), packed_fmu3("IFNTSMC"));
    for (name, plant, controller) in [("plant3", &arm3, &ctl2), ("controller3", &arm2, &ctl3)] {
        let d = system_with(name, plant, controller);
        assert_bitwise_equal(&reference, &run(&d, 1.0), name);
    }
}

#[test]
fn an_fmi3_components_messages_are_its_own() {
    let system = Arc::new(System::open(&packed_ssp3("ifntsmc2")).unwrap());
    let mut exec = Execution::new(Arc::clone(&system), 0.002).unwrap();
    exec.set_parameter("plant.EI", Value::Real(-1.0)).unwrap();
    let e = exec.simulate_until(0.01, 100).unwrap_err();
    match &e {
        Error::Fmu {
            component,
            function,
            ..
        } => {
            assert_eq!(component, "plant", "{e}");
            assert!(function.starts_with("fmi3"), "{e}");
        }
        other => panic!("{other}"),
    }
    let m = exec.take_messages();
    assert!(!m.messages.is_empty(), "the plant said why");
    assert!(
        m.messages
            .iter()
            .all(|m| m.component == "plant" && m.text.contains("EI")),
        "{:?}",
        m.messages
    );
    // a clean run: no message at all (the call trace stays off)
    let mut exec = Execution::new(Arc::clone(&system), 0.002).unwrap();
    exec.simulate_until(0.01, 100).unwrap();
    exec.terminate().unwrap();
    assert!(exec.take_messages().messages.is_empty());
}

/// What the FMUs log (warnings and information too, not only errors) is the same through
/// either version: the paper's case leaves the small-deflection domain, and both plants say so.
#[test]
fn an_fmi3_system_logs_what_its_fmi2_twin_logs() {
    let messages = |path: &Path| {
        let system = Arc::new(System::open(path).unwrap());
        let mut exec = Execution::new(Arc::clone(&system), 0.002).unwrap();
        exec.simulate_until(1.0, 1_000).unwrap();
        exec.terminate().unwrap();
        exec.take_messages()
            .messages
            .into_iter()
            .map(|m| (m.component, m.level, m.text))
            .collect::<Vec<_>>()
    };
    let two = messages(&packed_ssp("ifntsmc2"));
    assert!(
        two.iter()
            .any(|(c, l, _)| c == "plant" && *l == log::Level::Warn),
        "{two:?}"
    );
    assert_eq!(messages(&packed_ssp3("ifntsmc2")), two);
}

/// An FMI 3.0 call that fails is named with the function and the status the FMU returned.
#[test]
fn a_failing_fmi3_call_names_the_function_and_the_status() {
    let system = Arc::new(System::open(&packed_ssp3("ifntsmc2")).unwrap());
    let mut exec = Execution::new(Arc::clone(&system), 0.002).unwrap();
    exec.simulate_until(0.01, 100).unwrap();
    let e = exec
        .set_value("plant.theta1_0", Value::Real(0.1))
        .unwrap_err();
    let text = e.to_string();
    assert!(
        text.contains("fmi3SetFloat64") && text.contains("returned Error"),
        "{text}"
    );
}

/// A copy of the FMI 3.0 plant archive with its description edited and members renamed.
fn edited_plant(
    name: &str,
    edit: impl Fn(String) -> String,
    rename: impl Fn(&str) -> String,
) -> PathBuf {
    let d = test_support::scratch_dir("fmi3-import-edit", name);
    let out = d.join("resources/RigidFlexibleArm.fmu");
    let bytes = std::fs::read(packed_fmu3("RigidFlexibleArm")).unwrap();
    let mut zin = zip::ZipArchive::new(std::io::Cursor::new(bytes)).unwrap();
    let mut zout = zip::ZipWriter::new(std::fs::File::create(&out).unwrap());
    for i in 0..zin.len() {
        let mut f = zin.by_index(i).unwrap();
        let member = f.name().unwrap().to_string();
        let mut data = Vec::new();
        f.read_to_end(&mut data).unwrap();
        if member == "modelDescription.xml" {
            data = edit(String::from_utf8(data).unwrap()).into_bytes();
        }
        zout.start_file(rename(&member), zip::write::SimpleFileOptions::default())
            .unwrap();
        zout.write_all(&data).unwrap();
    }
    zout.finish().unwrap();
    out
}

fn load_error(fmu: &Path) -> String {
    let d = system_with(
        &format!(
            "err-{}",
            fmu.parent()
                .unwrap()
                .parent()
                .unwrap()
                .file_name()
                .unwrap()
                .to_string_lossy()
        ),
        fmu,
        &packed_fmu("IFNTSMC"),
    );
    match System::open(&d) {
        Ok(_) => panic!("{} loaded", fmu.display()),
        Err(e) => {
            assert!(matches!(e, Error::Load(_)), "{e}");
            e.to_string()
        }
    }
}

#[test]
fn an_fmi3_archive_the_engine_cannot_run_is_refused_by_name() {
    let no_binary = edited_plant("no-binary", |x| x, |m| m.replace("x86_64-linux", "linux64"));
    let e = load_error(&no_binary);
    assert!(
        e.contains("no binary binaries/x86_64-linux/RigidFlexibleArm.so"),
        "{e}"
    );

    let float32 = edited_plant(
        "float32",
        |x| {
            x.replacen(
                "<ModelVariables>",
                r#"<ModelVariables><Float32 name="f" valueReference="9000"/>"#,
                1,
            )
        },
        str::to_string,
    );
    let e = load_error(&float32);
    assert!(e.contains("f: type Float32 is not supported"), "{e}");

    let version = edited_plant(
        "version",
        |x| x.replacen(r#"fmiVersion="3.0""#, r#"fmiVersion="4.0""#, 1),
        str::to_string,
    );
    let e = load_error(&version);
    assert!(
        e.contains("wrong kind") && e.contains("fmiVersion 4.0"),
        "{e}"
    );

    let token = edited_plant(
        "token",
        |x| {
            let at = x.find("instantiationToken=\"").unwrap() + "instantiationToken=\"".len();
            format!(
                "{}{{00000000-0000-0000-0000-000000000000}}{}",
                &x[..at],
                &x[x[at..].find('"').unwrap() + at..]
            )
        },
        str::to_string,
    );
    let d = system_with("token-system", &token, &packed_fmu("IFNTSMC"));
    let system = Arc::new(System::open(&d).unwrap());
    let e = Execution::new(Arc::clone(&system), 0.002)
        .and_then(|mut x| x.simulate_until(0.01, 100))
        .unwrap_err();
    assert!(e.to_string().contains("fmi3InstantiateCoSimulation"), "{e}");
}
