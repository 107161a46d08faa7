//! `cargo run --release -p fmu-pack`: builds every FMU cdylib of the workspace in release mode
//! and writes `target/fmu/<modelIdentifier>.fmu` for each (../shared/spec/fmi2-cs.md,
//! "Exports and packaging"): modelDescription.xml at the root, the library renamed to
//! binaries/linux64/<modelIdentifier>.so, documentation/index.html made from the XML.
//! Before packing it checks that the XML's modelIdentifier matches and that the library
//! exports every FMI 2.0 common and Co-Simulation function. Then it assembles every system of
//! systems/ into target/ssp/<name>.ssp (ssp.rs).

mod archive;
mod docs;
mod ssp;

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

/// One FMU of the workspace: its cdylib crate and its model description.
struct FmuCrate {
    package: &'static str,
    lib_name: &'static str,
    xml: &'static str,
}

const FMUS: &[FmuCrate] = &[
    FmuCrate {
        package: "rigid-flexible-arm-fmu",
        lib_name: "rigid_flexible_arm",
        xml: "modelDescription/RigidFlexibleArm.xml",
    },
    FmuCrate {
        package: "ifntsmc-fmu",
        lib_name: "ifntsmc",
        xml: "modelDescription/IFNTSMC.xml",
    },
];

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
            "usage: cargo run --release -p fmu-pack\n\nBuilds the FMU cdylibs (release) and writes target/fmu/<modelIdentifier>.fmu."
        );
        return Ok(());
    }
    let root = workspace_root();
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let mut cmd = Command::new(&cargo);
    cmd.current_dir(&root)
        .args(["build", "--release", "--locked"]);
    for f in FMUS {
        cmd.args(["-p", f.package]);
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
    for f in FMUS {
        let xml_path = root.join(f.xml);
        let xml = std::fs::read_to_string(&xml_path)
            .map_err(|e| format!("{}: {e}", xml_path.display()))?;
        let id =
            archive::model_identifier(&xml).map_err(|e| format!("{}: {e}", xml_path.display()))?;
        let lib = target.join("release").join(format!("lib{}.so", f.lib_name));
        archive::check_exports(&lib, flexarm::fmi2::ENTRY_POINTS)?;
        let docs = docs::index_html(&xml).map_err(|e| format!("{}: {e}", xml_path.display()))?;
        let fmu = out_dir.join(format!("{id}.fmu"));
        archive::write_fmu(&fmu, &id, &xml, &lib, &docs)?;
        println!("{}", fmu.display());
    }
    // Systems: every systems/<name>/SystemStructure.ssd becomes target/ssp/<name>.ssp.
    let ssp_dir = target.join("ssp");
    std::fs::create_dir_all(&ssp_dir)
        .map_err(|e| format!("cannot create {}: {e}", ssp_dir.display()))?;
    let systems = root.join("systems");
    let mut names: Vec<_> = std::fs::read_dir(&systems)
        .map_err(|e| format!("{}: {e}", systems.display()))?
        .filter_map(|e| e.ok())
        .filter(|e| e.path().join("SystemStructure.ssd").is_file())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    for name in names {
        let out = ssp_dir.join(format!("{name}.ssp"));
        ssp::assemble(
            &systems.join(&name),
            &systems.join("params"),
            &out_dir,
            &out,
        )?;
        println!("{}", out.display());
    }
    Ok(())
}
