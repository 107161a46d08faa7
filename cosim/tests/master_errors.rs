//! `flexarm-cosim simulate` on broken systems: every fault gives its named error (file, element,
//! connector) and a non-zero exit; an FMU failing mid-run stops the run with the results so far
//! written. Fixtures are made from the packed FMUs and systems/ifntsmc2 (run
//! `cargo run --release -p fmu-pack` first; the README's test command does).

mod common;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn scratch(name: &str) -> PathBuf {
    test_support::scratch_dir("flexarm-master-test", name)
}

/// A copy of systems/ifntsmc2 with its resources, the SSD passed through `edit`.
fn fixture(name: &str, edit: impl Fn(String) -> String) -> PathBuf {
    let d = scratch(name);
    for f in ["RigidFlexibleArm", "IFNTSMC"] {
        let src = test_support::packed_fmu(f);
        std::fs::copy(src, d.join("resources").join(format!("{f}.fmu"))).unwrap();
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

/// The stepping annotation's `ordering` attribute once meant what `algorithm` says now, with
/// other names: it is refused by name, not read with a guess.
#[test]
fn the_old_ordering_attribute_is_refused_by_name() {
    let d = fixture("ordering", |s| {
        s.replacen(
            r#"algorithm="propagating""#,
            r#"ordering="gauss-seidel""#,
            1,
        )
    });
    fails_with(
        &d,
        &[
            "SystemStructure.ssd:",
            r#"Stepping ordering="gauss-seidel" is not read"#,
            r#"algorithm="propagating""#,
        ],
    );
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
        |x| x.replacen("guid=\"{", "guid=\"{0", 1),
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

    let d = fixture("fmi4", |s| s);
    rewrite_fmu(
        &d.join("resources/IFNTSMC.fmu"),
        |x| x.replacen("fmiVersion=\"2.0\"", "fmiVersion=\"4.0\"", 1),
        None,
    );
    fails_with(&d, &["wrong kind", "fmiVersion 4.0"]);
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
    let d = scratch("midrun");
    common::write_midrun_system(&d);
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

/// `simulate` with extra arguments, on a watchdog: a hang fails the test after `secs`.
fn simulate_args(system: &Path, args: &[&str], secs: u64) -> (Option<i32>, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_flexarm-cosim"))
        .arg("simulate")
        .arg(system)
        .args(args)
        .arg("--out")
        .arg(if system.is_dir() {
            system.join("out.csv")
        } else {
            system.with_extension("csv")
        })
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let started = std::time::Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            let mut err = String::new();
            child
                .stderr
                .take()
                .unwrap()
                .read_to_string(&mut err)
                .unwrap();
            return (status.code(), err);
        }
        if started.elapsed().as_secs() >= secs {
            let _ = child.kill();
            panic!("flexarm-cosim simulate {args:?} did not finish within {secs} s");
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
}

#[track_caller]
fn refused(system: &Path, args: &[&str], needles: &[&str]) {
    let (code, err) = simulate_args(system, args, 30);
    assert_eq!(
        code,
        Some(1),
        "a named error, not a panic (101) or a crash: {err}"
    );
    for n in needles {
        assert!(err.contains(n), "{args:?}: stderr lacks {n:?}:\n{err}");
    }
}

#[test]
fn absurd_stop_times_steps_and_pacing_are_refused_before_the_run() {
    let d = fixture("absurd-run", |s| s);
    refused(&d, &["--stop", "inf"], &["must be finite"]);
    refused(&d, &["--stop", "1e308"], &["more than --max-steps"]);
    refused(&d, &["--stop", "1e12"], &["more than --max-steps"]);
    refused(
        &d,
        &["--stop", "1", "--step", "1e-300"],
        &["more than --max-steps"],
    );
    refused(
        &d,
        &["--stop", "1", "--step", "1e-12"],
        &["more than --max-steps"],
    );
    refused(
        &d,
        &["--stop", "1", "--max-steps", "10"],
        &["is 5e2 steps, more than --max-steps = 10"],
    );
    for f in ["0", "nan", "1e-300", "-1"] {
        let arg = format!("--realtime={f}");
        refused(&d, &["--stop", "0.01", &arg], &["--realtime", "outside"]);
    }
}

#[test]
fn references_outside_the_system_are_refused_unless_allowed() {
    let d = fixture("outside-fmu", |s| {
        s.replacen(
            "resources/RigidFlexibleArm.fmu",
            "../elsewhere/RigidFlexibleArm.fmu",
            1,
        )
    });
    refused(
        &d,
        &[],
        &[
            "component plant",
            "points outside the system",
            "--allow-outside-references",
        ],
    );
    let d = fixture("outside-ssv", |s| {
        s.replacen(
            r#"source="resources/setA-2modes.ssv""#,
            r#"source="/dev/zero""#,
            1,
        )
    });
    refused(
        &d,
        &[],
        &["parameter file /dev/zero", "points outside the system"],
    );
    // allowed, an endless device is still no parameter file: refused without reading it
    refused(
        &d,
        &["--allow-outside-references"],
        &["parameter file /dev/zero not found or unreadable"],
    );
    // allowed, a real file outside is read
    let other = scratch("outside-target");
    std::fs::copy(
        d.join("resources/RigidFlexibleArm.fmu"),
        other.join("Plant.fmu"),
    )
    .unwrap();
    let at = other.join("Plant.fmu");
    let d = fixture("outside-allowed", |s| {
        s.replacen("resources/RigidFlexibleArm.fmu", at.to_str().unwrap(), 1)
    });
    refused(&d, &[], &["points outside the system"]);
    let (code, err) = simulate_args(&d, &["--stop", "0.01", "--allow-outside-references"], 60);
    assert_eq!(code, Some(0), "{err}");
}

#[test]
fn an_oversized_ssd_in_an_archive_is_refused_without_reading_it_all() {
    // 70 MB of whitespace inside the SSD compresses to a small archive; the cap is 64 MiB.
    let d = scratch("ssd-bomb");
    let ssp = d.join("bomb.ssp");
    let mut z = zip::ZipWriter::new(std::fs::File::create(&ssp).unwrap());
    let opts = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .large_file(true);
    z.start_file("SystemStructure.ssd", opts).unwrap();
    let chunk = vec![b' '; 1 << 20];
    for _ in 0..70 {
        z.write_all(&chunk).unwrap();
    }
    z.finish().unwrap();
    refused(
        &ssp,
        &[],
        &["SystemStructure.ssd is larger than the limit of 67108864 bytes"],
    );
}

#[test]
fn naming_lines_stays_linear_in_the_size_of_the_ssd() {
    // 200 000 connections, the last one to an unknown component: locating lines by a scan from
    // the start (as before) is quadratic and took minutes at this size; now it is one pass.
    let d = fixture("many-connections", |s| {
        let mut extra = String::with_capacity(200_000 * 140);
        for _ in 0..200_000 {
            extra.push_str(r#"      <ssd:Connection startElement="plant" startConnector="theta1" endElement="controller" endConnector="theta1"/>
"#);
        }
        extra.push_str(r#"      <ssd:Connection startElement="nobody" startConnector="x" endElement="controller" endConnector="theta1"/>
"#);
        s.replacen(
            "    </ssd:Connections>",
            &format!("{extra}    </ssd:Connections>"),
            1,
        )
    });
    let (code, err) = simulate_args(&d, &[], 60);
    assert_eq!(code, Some(1), "{err}");
    assert!(err.contains("nobody") || err.contains("fed twice"), "{err}");
}

/// A small deterministic generator (xorshift64*), so the mutation harness needs no crate and
/// every run mutates the same way.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// One random edit of an SSD: cut a span, duplicate a line, or replace an attribute value with
/// something hostile (huge numbers, NaN, paths outside, empty, markup).
fn mutate(ssd: &str, rng: &mut Rng) -> String {
    const HOSTILE: &[&str] = &[
        "",
        "nan",
        "inf",
        "-1",
        "1e308",
        "1e-300",
        "../x.fmu",
        "/dev/zero",
        "resources/none.fmu",
        "&amp;",
        "plant",
        "controller",
        "u1",
        "0",
        "9999999999999999999999",
    ];
    let mut s = ssd.to_string();
    match rng.below(3) {
        0 => {
            let a = rng.below(s.len());
            let b = (a + rng.below(200)).min(s.len());
            if s.is_char_boundary(a) && s.is_char_boundary(b) {
                s.replace_range(a..b, "");
            }
        }
        1 => {
            let lines: Vec<&str> = s.lines().collect();
            let k = rng.below(lines.len());
            let mut out = lines.clone();
            out.insert(k, lines[k]);
            s = out.join("\n");
        }
        _ => {
            let quotes: Vec<usize> = s.match_indices("=\"").map(|(i, _)| i + 2).collect();
            if !quotes.is_empty() {
                let at = quotes[rng.below(quotes.len())];
                if let Some(end) = s[at..].find('"') {
                    let v = HOSTILE[rng.below(HOSTILE.len())];
                    s.replace_range(at..at + end, v);
                }
            }
        }
    }
    s
}

#[test]
fn mutated_system_files_give_a_named_error_or_a_run_never_a_panic_or_a_hang() {
    // 40 mutants of the ifntsmc2 system, one to three edits each, each run under a 30 s
    // watchdog: exit 0 (the mutation was harmless) or 1 (a named error); a panic (101), a
    // signal or a hang fails the test.
    let base =
        std::fs::read_to_string(root().join("systems/ifntsmc2/SystemStructure.ssd")).unwrap();
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let (mut ran, mut refused_count) = (0, 0);
    for case in 0..40 {
        let mut ssd = base.clone();
        for _ in 0..1 + rng.below(3) {
            ssd = mutate(&ssd, &mut rng);
        }
        let d = fixture(&format!("mutant-{case}"), |_| ssd.clone());
        let (code, err) = simulate_args(&d, &["--stop", "0.01"], 30);
        match code {
            Some(0) => ran += 1,
            Some(1) => {
                refused_count += 1;
                assert!(err.contains("flexarm-cosim: error:"), "case {case}: {err}");
            }
            other => {
                panic!("case {case}: exit {other:?} (panic or signal)\n{err}\n--- SSD ---\n{ssd}")
            }
        }
    }
    println!("SSD mutants: {ran} ran, {refused_count} refused with a named error");
    assert!(refused_count > 0, "the mutations should break something");
}

#[test]
fn an_archive_member_the_system_does_not_reference_is_never_extracted() {
    // The fixture packed as an .ssp plus a member nobody references whose bytes are corrupt
    // (CRC mismatch): extracting the whole archive (as before) fails on it or writes it out;
    // extracting only what the SSD references runs.
    let d = fixture("unused-member", |s| s);
    let ssp = d.join("packed.ssp");
    let mut z = zip::ZipWriter::new(std::fs::File::create(&ssp).unwrap());
    let stored =
        zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Stored);
    z.start_file("SystemStructure.ssd", stored).unwrap();
    z.write_all(&std::fs::read(d.join("SystemStructure.ssd")).unwrap())
        .unwrap();
    for e in std::fs::read_dir(d.join("resources")).unwrap() {
        let p = e.unwrap().path();
        z.start_file(
            format!("resources/{}", p.file_name().unwrap().to_string_lossy()),
            stored,
        )
        .unwrap();
        z.write_all(&std::fs::read(&p).unwrap()).unwrap();
    }
    z.start_file("unused/junk.bin", stored).unwrap();
    let marker = b"UNREFERENCED-MEMBER-PAYLOAD";
    for _ in 0..1000 {
        z.write_all(marker).unwrap();
    }
    z.finish().unwrap();
    let mut bytes = std::fs::read(&ssp).unwrap();
    let at = bytes
        .windows(marker.len())
        .position(|w| w == marker)
        .unwrap();
    bytes[at] ^= 0xff; // the CRC no longer matches
    std::fs::write(&ssp, &bytes).unwrap();
    let (code, err) = simulate_args(&ssp, &["--stop", "0.01"], 60);
    assert_eq!(code, Some(0), "{err}");
}
