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
    let mut cmd = Command::new(&cargo);
    cmd.current_dir(&root)
        .args(["build", "--release", "--locked"]);
    if std::env::args().any(|a| a == "--quiet" || a == "-q") {
        cmd.arg("--quiet");
    }
    for f in &fmus {
        cmd.args(["-p", &f.package]);
    }
    let status = cmd
        .status()
        .map_err(|e| format!("cannot run {cargo}: {e}"))?;
    if !status.success() {
        return Err(format!("cargo build of the FMU crates failed ({status})"));
    }
    let target = target_dir(&root);
    let out_dir = target.join("fmu");
    std::fs::create_dir_all(&out_dir)
        .map_err(|e| format!("cannot create {}: {e}", out_dir.display()))?;
    // The FMI 3.0 descriptions, written from the same XML (model_description::fmi3), and the
    // FMI 3.0 archives with them and the same binary (it exports both sets of entry points).
    let fmi3_dir = target.join("fmi3-descriptions");
    let fmu3_dir = target.join("fmu3");
    for dir in [&fmi3_dir, &fmu3_dir] {
        std::fs::create_dir_all(dir)
            .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    }
    let (test_dir, test3_dir) = (target.join("test-fmu"), target.join("test-fmu3"));
    let mut packed = Vec::new();
    let mut tests = Vec::new();
    for f in &fmus {
        let xml_path = &f.xml;
        let xml = std::fs::read_to_string(xml_path)
            .map_err(|e| format!("{}: {e}", xml_path.display()))?;
        let lib = target.join("release").join(format!("lib{}.so", f.lib_name));
        if f.fmi3_only {
            std::fs::create_dir_all(&test3_dir)
                .map_err(|e| format!("cannot create {}: {e}", test3_dir.display()))?;
            let md = model_description::parse_fmi3(&xml)
                .map_err(|e| format!("{}: {e}", xml_path.display()))?;
            archive::check_fmi3_exports(&lib)?;
            let docs =
                docs::index_html(&xml).map_err(|e| format!("{}: {e}", xml_path.display()))?;
            let fmu3 = test3_dir.join(format!("{}.fmu", md.model_identifier));
            archive::write_fmu(
                &fmu3,
                archive::Version::Fmi3,
                &md.model_identifier,
                &xml,
                &lib,
                &docs,
                &f.resources,
            )?;
            let size = std::fs::metadata(&fmu3).map(|m| m.len()).unwrap_or(0);
            tests.push(format!(
                "{}.fmu ({:.0} kB, FMI 3.0 only)",
                md.model_identifier,
                size as f64 / 1e3
            ));
            continue;
        }
        let (id, model_exchange) =
            archive::model_identifier(&xml).map_err(|e| format!("{}: {e}", xml_path.display()))?;
        let fmi3 = model_description::fmi3::from_fmi2(&xml)
            .map_err(|e| format!("{}: its FMI 3.0 description: {e}", xml_path.display()))?;
        let (dir2, dir3) = if f.test {
            for dir in [&test_dir, &test3_dir] {
                std::fs::create_dir_all(dir)
                    .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
            }
            (&test_dir, &test3_dir)
        } else {
            let fmi3_path = fmi3_dir.join(format!("{id}.xml"));
            std::fs::write(&fmi3_path, &fmi3)
                .map_err(|e| format!("cannot write {}: {e}", fmi3_path.display()))?;
            (&out_dir, &fmu3_dir)
        };
        archive::check_exports(&lib, model_exchange)?;
        let docs = docs::index_html(&xml).map_err(|e| format!("{}: {e}", xml_path.display()))?;
        let fmu = dir2.join(format!("{id}.fmu"));
        archive::write_fmu(
            &fmu,
            archive::Version::Fmi2,
            &id,
            &xml,
            &lib,
            &docs,
            &f.resources,
        )?;
        let fmu3 = dir3.join(format!("{id}.fmu"));
        archive::write_fmu(
            &fmu3,
            archive::Version::Fmi3,
            &id,
            &fmi3,
            &lib,
            &docs,
            &f.resources,
        )?;
        let size = std::fs::metadata(&fmu).map(|m| m.len()).unwrap_or(0);
        let line = format!("{id}.fmu ({:.0} kB)", size as f64 / 1e3);
        if f.test {
            tests.push(line)
        } else {
            packed.push(line)
        }
    }
    // Systems: every systems/<name>/SystemStructure.ssd becomes target/ssp/<name>.ssp over the
    // FMI 2.0 archives and target/ssp3/<name>.ssp over the FMI 3.0 ones (the same names).
    let ssp_dir = target.join("ssp");
    let ssp3_dir = target.join("ssp3");
    for dir in [&ssp_dir, &ssp3_dir] {
        std::fs::create_dir_all(dir)
            .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    }
    let systems = root.join("systems");
    let mut names: Vec<_> = std::fs::read_dir(&systems)
        .map_err(|e| format!("{}: {e}", systems.display()))?
        .filter_map(|e| e.ok())
        .filter(|e| e.path().join("SystemStructure.ssd").is_file())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    let mut assembled = Vec::new();
    for name in names {
        for (fmus, ssps) in [(&out_dir, &ssp_dir), (&fmu3_dir, &ssp3_dir)] {
            cosim_engine::ssp::write::assemble(
                &systems.join(&name),
                &systems.join("params"),
                fmus,
                &ssps.join(format!("{name}.ssp")),
            )
            .map_err(|e| e.to_string())?;
        }
        assembled.push(name);
    }
    println!("{}: {}", out_dir.display(), packed.join(", "));
    println!(
        "{}: the same {} FMUs as FMI 3.0 Co-Simulation",
        fmu3_dir.display(),
        packed.len()
    );
    println!(
        "{}: {} systems ({})",
        ssp_dir.display(),
        assembled.len(),
        assembled.join(", ")
    );
    println!(
        "{}: the same systems over the FMI 3.0 archives",
        ssp3_dir.display()
    );
    if !tests.is_empty() {
        println!(
            "{} and {}: the test FMUs {}",
            test_dir.display(),
            test3_dir.display(),
            tests.join(", ")
        );
    }
    Ok(())
}
