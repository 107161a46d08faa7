//! `cargo run --release -p fmu-pack`: builds every FMU cdylib of the workspace in release mode
//! and writes `target/fmu/<modelIdentifier>.fmu` for each (FMI 2.0.4 section 2.3; docs/fmi.md,
//! "Exports"): modelDescription.xml at the root, the library renamed to
//! binaries/linux64/<modelIdentifier>.so, documentation/index.html made from the XML.
//! Before packing it checks that the XML's modelIdentifier matches and that the library
//! exports every FMI 2.0 common and Co-Simulation function and every FMI 3.0 function. It writes
//! each model's FMI 3.0 description, converted from the same XML, to
//! `target/fmi3-descriptions/<modelIdentifier>.xml`, and the FMI 3.0 archive with it and the same
//! library (in binaries/x86_64-linux/) to `target/fmu3/<modelIdentifier>.fmu` (docs/fmi.md,
//! "FMI 3.0 Co-Simulation"). Then it assembles every system of systems/ into
//! target/ssp/<name>.ssp and, over the FMI 3.0 archives, target/ssp3/<name>.ssp
//! (`cosim_engine::ssp::write`).

mod archive;
mod docs;
mod exports;

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

/// One FMU of the workspace: a cdylib crate with `[package.metadata.fmu] model-description`.
struct FmuCrate {
    package: String,
    lib_name: String,
    xml: PathBuf,
    /// Files copied into the archive's resources/ (`[package.metadata.fmu] resources`,
    /// paths relative to the crate).
    resources: Vec<PathBuf>,
    /// A test FMU (`[package.metadata.test-fmu]`): packed into target/test-fmu/ and
    /// target/test-fmu3/, apart from the project's FMUs and out of every system.
    test: bool,
    /// A test FMU whose description is FMI 3.0 as written (`model-description-3`, an FMU of
    /// FMI 3.0 only, not made through the FMI layer): packed into target/test-fmu3/ alone.
    fmi3_only: bool,
}

/// The FMU crates of the workspace, found from `cargo metadata`: every member whose
/// Cargo.toml has `[package.metadata.fmu] model-description = "<file under modelDescription/>"`
/// and a cdylib target. Adding an FMU needs no change here. A test FMU (one an importer's tests
/// run, such as crates/tiny-fmu) says `[package.metadata.test-fmu] model-description =
/// "<file beside its Cargo.toml>"` instead, or `model-description-3 = "<file>"` for an FMU of
/// FMI 3.0 only (crates/types-fmu).
fn fmu_crates(cargo: &str, root: &Path) -> Result<Vec<FmuCrate>, String> {
    let out = Command::new(cargo)
        .current_dir(root)
        .args(["metadata", "--format-version", "1", "--no-deps", "--locked"])
        .output()
        .map_err(|e| format!("cannot run {cargo} metadata: {e}"))?;
    if !out.status.success() {
        return Err(format!(
            "cargo metadata failed: {}",
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    let meta: serde_json::Value = serde_json::from_slice(&out.stdout)
        .map_err(|e| format!("cargo metadata printed no JSON: {e}"))?;
    let mut fmus = Vec::new();
    for p in meta["packages"].as_array().into_iter().flatten() {
        let (key, test) = if p["metadata"]["test-fmu"].is_object() {
            ("test-fmu", true)
        } else {
            ("fmu", false)
        };
        let fmi3_only = test && p["metadata"][key]["model-description-3"].is_string();
        let description = if fmi3_only {
            "model-description-3"
        } else {
            "model-description"
        };
        let Some(xml) = p["metadata"][key][description].as_str() else {
            continue;
        };
        let name = p["name"].as_str().unwrap_or("?").to_string();
        let lib_name = p["targets"]
            .as_array()
            .into_iter()
            .flatten()
            .find(|t| {
                t["crate_types"]
                    .as_array()
                    .is_some_and(|k| k.iter().any(|k| k == "cdylib"))
            })
            .and_then(|t| t["name"].as_str())
            .ok_or(format!(
                "{name}: [package.metadata.fmu] but no cdylib target"
            ))?
            .replace('-', "_");
        let crate_dir = p["manifest_path"]
            .as_str()
            .map(|m| Path::new(m).parent().unwrap_or(root).to_path_buf())
            .unwrap_or_else(|| root.to_path_buf());
        let resources = p["metadata"][key]["resources"]
            .as_array()
            .into_iter()
            .flatten()
            .map(|r| {
                r.as_str().map(|r| crate_dir.join(r)).ok_or(format!(
                    "{name}: [package.metadata.fmu] resources must be strings"
                ))
            })
            .collect::<Result<Vec<_>, _>>()?;
        let xml = if test {
            crate_dir.join(xml)
        } else {
            root.join("modelDescription").join(xml)
        };
        fmus.push(FmuCrate {
            package: name,
            lib_name,
            xml,
            resources,
            test,
            fmi3_only,
        });
    }
    if fmus.is_empty() {
        return Err("no workspace crate declares [package.metadata.fmu]".into());
    }
    fmus.sort_by(|a, b| a.package.cmp(&b.package));
    Ok(fmus)
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("fmu-pack: error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("fmu-pack lives in the workspace")
        .to_path_buf()
}

fn target_dir(root: &Path) -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target"))
}

/// Where the packer writes (under the target directory).
struct Out {
    fmu: PathBuf,
    fmu3: PathBuf,
    fmi3_descriptions: PathBuf,
    test_fmu: PathBuf,
    test_fmu3: PathBuf,
    ssp: PathBuf,
    ssp3: PathBuf,
}

fn create_dir(dir: &Path) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))
}

fn run() -> Result<(), String> {
    if std::env::args().any(|a| a == "--help" || a == "-h") {
        println!(
            "usage: cargo run --release -p fmu-pack [-- --quiet]\n\nBuilds the FMU cdylibs (release), writes target/fmu/<modelIdentifier>.fmu (FMI 2.0), target/fmu3/<modelIdentifier>.fmu (FMI 3.0), target/fmi3-descriptions/<modelIdentifier>.xml, target/ssp/<system>.ssp and target/ssp3/<system>.ssp (the systems over the FMI 3.0 archives), and the test FMUs (importers' tests run them) into target/test-fmu/ and target/test-fmu3/.\n--quiet: no cargo progress output."
        );
        return Ok(());
    }
    let root = workspace_root();
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let fmus = fmu_crates(&cargo, &root)?;
    build_cdylibs(&cargo, &root, &fmus)?;
    let target = target_dir(&root);
    let out = Out {
        fmu: target.join("fmu"),
        fmu3: target.join("fmu3"),
        fmi3_descriptions: target.join("fmi3-descriptions"),
        test_fmu: target.join("test-fmu"),
        test_fmu3: target.join("test-fmu3"),
        ssp: target.join("ssp"),
        ssp3: target.join("ssp3"),
    };
    // The FMI 3.0 descriptions, written from the same XML (model_description::fmi3), and the
    // FMI 3.0 archives with them and the same binary (it exports both sets of entry points).
    for dir in [&out.fmu, &out.fmi3_descriptions, &out.fmu3] {
        create_dir(dir)?;
    }
    let mut packed = Vec::new();
    let mut tests = Vec::new();
    for f in &fmus {
        let lib = target.join("release").join(format!("lib{}.so", f.lib_name));
        if f.fmi3_only {
            tests.push(pack_fmi3_only(f, &lib, &out)?);
            continue;
        }
        let line = pack(f, &lib, &out)?;
        if f.test {
            tests.push(line)
        } else {
            packed.push(line)
        }
    }
    let assembled = assemble_systems(&root, &out)?;
    println!("{}: {}", out.fmu.display(), packed.join(", "));
    println!(
        "{}: the same {} FMUs as FMI 3.0 Co-Simulation",
        out.fmu3.display(),
        packed.len()
    );
    println!(
        "{}: {} systems ({})",
        out.ssp.display(),
        assembled.len(),
        assembled.join(", ")
    );
    println!(
        "{}: the same systems over the FMI 3.0 archives",
        out.ssp3.display()
    );
    if !tests.is_empty() {
        println!(
            "{} and {}: the test FMUs {}",
            out.test_fmu.display(),
            out.test_fmu3.display(),
            tests.join(", ")
        );
    }
    Ok(())
}

/// `cargo build --release` of every FMU crate.
fn build_cdylibs(cargo: &str, root: &Path, fmus: &[FmuCrate]) -> Result<(), String> {
    let mut cmd = Command::new(cargo);
    cmd.current_dir(root)
        .args(["build", "--release", "--locked"]);
    if std::env::args().any(|a| a == "--quiet" || a == "-q") {
        cmd.arg("--quiet");
    }
    for f in fmus {
        cmd.args(["-p", &f.package]);
    }
    let status = cmd
        .status()
        .map_err(|e| format!("cannot run {cargo}: {e}"))?;
    if !status.success() {
        return Err(format!("cargo build of the FMU crates failed ({status})"));
    }
    Ok(())
}

/// A test FMU of FMI 3.0 only, into target/test-fmu3/; the line the summary prints.
fn pack_fmi3_only(f: &FmuCrate, lib: &Path, out: &Out) -> Result<String, String> {
    let xml_path = &f.xml;
    let xml =
        std::fs::read_to_string(xml_path).map_err(|e| format!("{}: {e}", xml_path.display()))?;
    create_dir(&out.test_fmu3)?;
    let md =
        model_description::parse_fmi3(&xml).map_err(|e| format!("{}: {e}", xml_path.display()))?;
    archive::check_fmi3_exports(lib)?;
    let docs = docs::index_html(&xml).map_err(|e| format!("{}: {e}", xml_path.display()))?;
    let fmu3 = out.test_fmu3.join(format!("{}.fmu", md.model_identifier));
    archive::write_fmu(
        &fmu3,
        archive::Version::Fmi3,
        &md.model_identifier,
        &xml,
        lib,
        &docs,
        &f.resources,
    )?;
    let size = std::fs::metadata(&fmu3).map(|m| m.len()).unwrap_or(0);
    Ok(format!(
        "{}.fmu ({:.0} kB, FMI 3.0 only)",
        md.model_identifier,
        size as f64 / 1e3
    ))
}

/// An FMU of an FMI 2.0 description: its FMI 2.0 and FMI 3.0 archives (a test FMU's into
/// the test directories), its exports checked; the line the summary prints.
fn pack(f: &FmuCrate, lib: &Path, out: &Out) -> Result<String, String> {
    let xml_path = &f.xml;
    let xml =
        std::fs::read_to_string(xml_path).map_err(|e| format!("{}: {e}", xml_path.display()))?;
    let (id, model_exchange) =
        archive::model_identifier(&xml).map_err(|e| format!("{}: {e}", xml_path.display()))?;
    let fmi3 = model_description::fmi3::from_fmi2(&xml)
        .map_err(|e| format!("{}: its FMI 3.0 description: {e}", xml_path.display()))?;
    let (dir2, dir3) = if f.test {
        for dir in [&out.test_fmu, &out.test_fmu3] {
            create_dir(dir)?;
        }
        (&out.test_fmu, &out.test_fmu3)
    } else {
        let fmi3_path = out.fmi3_descriptions.join(format!("{id}.xml"));
        std::fs::write(&fmi3_path, &fmi3)
            .map_err(|e| format!("cannot write {}: {e}", fmi3_path.display()))?;
        (&out.fmu, &out.fmu3)
    };
    archive::check_exports(lib, model_exchange)?;
    let docs = docs::index_html(&xml).map_err(|e| format!("{}: {e}", xml_path.display()))?;
    let fmu = dir2.join(format!("{id}.fmu"));
    archive::write_fmu(
        &fmu,
        archive::Version::Fmi2,
        &id,
        &xml,
        lib,
        &docs,
        &f.resources,
    )?;
    let fmu3 = dir3.join(format!("{id}.fmu"));
    archive::write_fmu(
        &fmu3,
        archive::Version::Fmi3,
        &id,
        &fmi3,
        lib,
        &docs,
        &f.resources,
    )?;
    let size = std::fs::metadata(&fmu).map(|m| m.len()).unwrap_or(0);
    Ok(format!("{id}.fmu ({:.0} kB)", size as f64 / 1e3))
}

/// Systems: every systems/<name>/SystemStructure.ssd becomes target/ssp/<name>.ssp over the
/// FMI 2.0 archives and target/ssp3/<name>.ssp over the FMI 3.0 ones (the same names); the
/// names, sorted.
fn assemble_systems(root: &Path, out: &Out) -> Result<Vec<String>, String> {
    for dir in [&out.ssp, &out.ssp3] {
        create_dir(dir)?;
    }
    let systems = root.join("systems");
    let mut names: Vec<_> = std::fs::read_dir(&systems)
        .map_err(|e| format!("{}: {e}", systems.display()))?
        .filter_map(|e| e.ok())
        .filter(|e| e.path().join("SystemStructure.ssd").is_file())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    for name in &names {
        for (fmus, ssps) in [(&out.fmu, &out.ssp), (&out.fmu3, &out.ssp3)] {
            cosim_engine::ssp::write::assemble(
                &systems.join(name),
                &systems.join("params"),
                fmus,
                &ssps.join(format!("{name}.ssp")),
            )
            .map_err(|e| e.to_string())?;
        }
    }
    Ok(names)
}
