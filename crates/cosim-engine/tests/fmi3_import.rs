//! The engine's FMI 3.0 import, on the FMI 3.0 archive of its test FMU (`common`): the chain
//! over it runs as over the FMI 2.0 archive, bit for bit; a system mixes FMI 2.0 and 3.0
//! components; an FMI 3.0 component's messages are its own; a failing FMI 3.0 call is named; an
//! FMI 3.0 archive the engine cannot run is refused by name, and one with a variable of a type
//! the engine does not exchange runs without it, refusing only what uses it. (The project's own FMUs through
//! both versions: cosim/tests/packed_systems.rs.)

mod common;

use common::*;
use cosim_engine::{Error, Execution, System, Value};
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::sync::Arc;

fn open(d: &Path) -> Arc<System> {
    Arc::new(System::open(d).unwrap_or_else(|e| panic!("{}: {e}", d.display())))
}

#[test]
fn the_chain_over_the_fmi3_archive_runs_as_over_the_fmi2_one_bit_for_bit() {
    let two = run_all(&chain("fmi2"), 1.0);
    let three = run_all(&open(&chain_dir("fmi3", &tiny3(), &tiny3())), 1.0);
    assert_bitwise_equal(&two, &three, "chain");
    assert_close(two.column("a.x").unwrap(), &lead(100), "a.x");
}

#[test]
fn a_system_may_mix_fmi2_and_fmi3_components() {
    let reference = run_all(&chain("mixed-reference"), 1.0);
    for (name, a, b) in [("a3", tiny3(), tiny()), ("b3", tiny(), tiny3())] {
        let d = chain_dir(name, &a, &b);
        assert_bitwise_equal(&reference, &run_all(&open(&d), 1.0), name);
    }
}

#[test]
fn an_fmi3_components_messages_are_its_own() {
    let system = open(&chain_dir("fmi3-messages", &tiny3(), &tiny3()));
    let mut exec = Execution::new(Arc::clone(&system), H).unwrap();
    exec.set_parameter("b.k", Value::Real(-1.0)).unwrap();
    let e = exec.simulate_until(0.05, 100).unwrap_err();
    match &e {
        Error::Fmu {
            component,
            function,
            ..
        } => {
            assert_eq!(component, "b", "{e}");
            assert!(function.starts_with("fmi3"), "{e}");
        }
        other => panic!("{other}"),
    }
    let m = exec.take_messages();
    assert!(!m.messages.is_empty(), "b said why");
    assert!(
        m.messages
            .iter()
            .all(|m| m.component == "b" && m.text.contains("(k)")),
        "{:?}",
        m.messages
    );
    // a clean run: no message at all (the call trace stays off)
    let mut exec = Execution::new(Arc::clone(&system), H).unwrap();
    exec.simulate_until(0.05, 100).unwrap();
    exec.terminate().unwrap();
    assert!(exec.take_messages().messages.is_empty());
}

/// An FMI 3.0 call that fails is named with the function and the status the FMU returned: a
/// fixed parameter set while running.
#[test]
fn a_failing_fmi3_call_names_the_function_and_the_status() {
    let system = open(&chain_dir("fmi3-failing", &tiny3(), &tiny3()));
    let mut exec = Execution::new(Arc::clone(&system), H).unwrap();
    exec.simulate_until(0.05, 100).unwrap();
    let e = exec.set_value("a.k", Value::Real(0.1)).unwrap_err();
    let text = e.to_string();
    assert!(
        text.contains("fmi3SetFloat64") && text.contains("returned Error"),
        "{text}"
    );
}

/// A copy of the FMI 3.0 archive of the test FMU with its description edited and members renamed.
fn edited(name: &str, edit: impl Fn(String) -> String, rename: impl Fn(&str) -> String) -> PathBuf {
    let d = test_support::scratch_dir("fmi3-import-edit", name);
    let out = d.join("resources/Tiny.fmu");
    let bytes = std::fs::read(tiny3()).unwrap();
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
    let name = fmu.parent().unwrap().parent().unwrap().file_name().unwrap();
    let d = chain_dir(&format!("err-{}", name.to_string_lossy()), fmu, &tiny());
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
    let no_binary = edited("no-binary", |x| x, |m| m.replace("x86_64-linux", "linux64"));
    let e = load_error(&no_binary);
    assert!(e.contains("no binary binaries/x86_64-linux/Tiny.so"), "{e}");

    let clock = edited(
        "clock",
        |x| {
            x.replacen(
                "<ModelVariables>",
                r#"<ModelVariables><Clock name="f" valueReference="9000" intervalVariability="triggered"/>"#,
                1,
            )
        },
        str::to_string,
    );
    // a variable of a type the engine does not exchange is left out: the FMU loads and runs
    // with the rest, and what uses the variable is refused naming it
    let d = chain_dir("clock-system", &clock, &tiny());
    let system = open(&d);
    assert_bitwise_equal(
        &run_all(&system, 0.5),
        &run_all(&chain("clock-reference"), 0.5),
        "f left out",
    );
    let e = cosim_engine::Recorder::new(
        &system,
        &cosim_engine::Output::Memory,
        Some(&names(&["a.f"])),
    )
    .err()
    .unwrap()
    .to_string();
    assert!(
        e.contains("a.f: type Clock is not supported") && e.contains("the engine leaves it out"),
        "{e}"
    );
    let mut b = cosim_engine::SystemBuilder::new("uses-f");
    b.add_fmu("a", &clock).unwrap();
    b.add_fmu("b", &tiny()).unwrap();
    let e = b.connect("a.f", "b.u").err().unwrap().to_string();
    assert!(
        e.contains("connector a.f: type Clock is not supported"),
        "{e}"
    );
    let e = b
        .set_parameter("a.f", cosim_engine::Value::Real(1.0))
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("a.f: type Clock"), "{e}");

    let version = edited(
        "version",
        |x| x.replacen(r#"fmiVersion="3.0""#, r#"fmiVersion="4.0""#, 1),
        str::to_string,
    );
    let e = load_error(&version);
    assert!(
        e.contains("wrong kind") && e.contains("fmiVersion 4.0"),
        "{e}"
    );

    let token = edited(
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
    let d = chain_dir("token-system", &token, &tiny());
    let system = Arc::new(System::open(&d).unwrap());
    let e = Execution::new(Arc::clone(&system), H)
        .and_then(|mut x| x.simulate_until(0.01, 100))
        .unwrap_err();
    assert!(e.to_string().contains("fmi3InstantiateCoSimulation"), "{e}");
}
