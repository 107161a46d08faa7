//! Writing a .fmu (zip) archive and the checks made before it.

use std::io::Write;
use std::path::{Path, PathBuf};
use zip::write::SimpleFileOptions;

/// The CoSimulation modelIdentifier of a model description, and whether it declares Model
/// Exchange too.
pub fn model_identifier(xml: &str) -> Result<(String, bool), String> {
    model_description::parse(xml)
        .map(|md| (md.model_identifier, md.model_exchange_identifier.is_some()))
        .map_err(|e| e.message)
}

/// Checks that the library exports every FMI 2.0 and every FMI 3.0 entry point, and the Model
/// Exchange ones when its description declares Model Exchange (its symbol table, read without
/// loading it).
pub fn check_exports(lib: &Path, model_exchange: bool) -> Result<(), String> {
    let mut missing = crate::exports::missing_entry_points(lib)?;
    if model_exchange {
        missing.extend(crate::exports::missing_model_exchange_entry_points(lib)?);
    }
    missing_fmi3_or(lib, missing)
}

/// Checks that the library of an FMU of FMI 3.0 only exports every FMI 3.0 entry point.
pub fn check_fmi3_exports(lib: &Path) -> Result<(), String> {
    missing_fmi3_or(lib, Vec::new())
}

/// The FMI 3.0 entry points `lib` lacks added to `missing`: an error naming them all, if any.
fn missing_fmi3_or(lib: &Path, mut missing: Vec<&'static str>) -> Result<(), String> {
    missing.extend(crate::exports::missing_fmi3_entry_points(lib)?);
    if missing.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "{} does not export {}",
            lib.display(),
            missing.join(", ")
        ))
    }
}

/// The FMI version an archive is written for: where its binary goes.
#[derive(Clone, Copy)]
pub enum Version {
    /// FMI 2.0: binaries/linux64/.
    Fmi2,
    /// FMI 3.0: binaries/x86_64-linux/ (FMI 3.0 section 2.5.1, the platform tuple).
    Fmi3,
}

impl Version {
    fn binaries(self) -> &'static str {
        match self {
            Version::Fmi2 => "linux64",
            Version::Fmi3 => "x86_64-linux",
        }
    }
}

/// Writes the archive with forward-slash relative paths only.
#[allow(clippy::too_many_arguments)]
pub fn write_fmu(
    path: &Path,
    version: Version,
    id: &str,
    xml: &str,
    lib: &Path,
    docs: &str,
    resources: &[PathBuf],
) -> Result<(), String> {
    let err = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    let binary = std::fs::read(lib).map_err(|e| format!("{}: {e}", lib.display()))?;
    let file = std::fs::File::create(path).map_err(|e| err(&e))?;
    let mut zip = zip::ZipWriter::new(file);
    let opts = SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    let so_opts = opts.unix_permissions(0o755);
    let mut entries: Vec<(String, Vec<u8>, SimpleFileOptions)> = vec![
        ("modelDescription.xml".into(), xml.as_bytes().to_vec(), opts),
        (
            format!("binaries/{}/{id}.so", version.binaries()),
            binary,
            so_opts,
        ),
        (
            "documentation/index.html".into(),
            docs.as_bytes().to_vec(),
            opts,
        ),
    ];
    for r in resources {
        let name = r
            .file_name()
            .and_then(|n| n.to_str())
            .ok_or_else(|| format!("resource {} has no file name", r.display()))?;
        let bytes = std::fs::read(r).map_err(|e| format!("resource {}: {e}", r.display()))?;
        entries.push((format!("resources/{name}"), bytes, opts));
    }
    for (name, bytes, o) in entries {
        zip.start_file(name, o).map_err(|e| err(&e))?;
        zip.write_all(&bytes).map_err(|e| err(&e))?;
    }
    zip.finish().map_err(|e| err(&e))?;
    Ok(())
}
