//! Assembles each system under systems/ into target/ssp/<name>.ssp (SSP 1.0 archive): the
//! SystemStructure.ssd at the root and every file it references under resources/: the FMUs
//! from target/fmu/, the parameter files from systems/params/.

use std::io::Write;
use std::path::Path;
use zip::write::SimpleFileOptions;

/// The `resources/...` files an SSD references (component sources and parameter bindings).
pub fn referenced_resources(ssd: &str) -> Result<Vec<String>, String> {
    let doc = roxmltree::Document::parse(ssd).map_err(|e| format!("XML parse error: {e}"))?;
    let mut out: Vec<String> = doc
        .descendants()
        .filter(|n| n.has_tag_name("Component") || n.has_tag_name("ParameterBinding"))
        .filter_map(|n| n.attribute("source"))
        .map(str::to_string)
        .collect();
    out.sort();
    out.dedup();
    for r in &out {
        if !r.starts_with("resources/") || r.contains("..") || r.contains('\\') {
            return Err(format!("source {r} must be a plain path under resources/"));
        }
    }
    Ok(out)
}

pub fn assemble(
    system_dir: &Path,
    params_dir: &Path,
    fmu_dir: &Path,
    out: &Path,
) -> Result<(), String> {
    let ssd_path = system_dir.join("SystemStructure.ssd");
    let ssd =
        std::fs::read_to_string(&ssd_path).map_err(|e| format!("{}: {e}", ssd_path.display()))?;
    let resources =
        referenced_resources(&ssd).map_err(|e| format!("{}: {e}", ssd_path.display()))?;
    let file = std::fs::File::create(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let opts = SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    let err = |e: &dyn std::fmt::Display| format!("{}: {e}", out.display());
    zip.start_file("SystemStructure.ssd", opts)
        .map_err(|e| err(&e))?;
    zip.write_all(ssd.as_bytes()).map_err(|e| err(&e))?;
    for r in resources {
        let name = r.trim_start_matches("resources/");
        let src = if name.ends_with(".fmu") {
            fmu_dir.join(name)
        } else {
            params_dir.join(name)
        };
        let bytes = std::fs::read(&src).map_err(|e| {
            format!(
                "{}: resource {r} ({}): {e}",
                ssd_path.display(),
                src.display()
            )
        })?;
        // FMUs are zip archives already: store them.
        let o = if name.ends_with(".fmu") {
            opts.compression_method(zip::CompressionMethod::Stored)
        } else {
            opts
        };
        zip.start_file(r.as_str(), o).map_err(|e| err(&e))?;
        zip.write_all(&bytes).map_err(|e| err(&e))?;
    }
    zip.finish().map_err(|e| err(&e))?;
    Ok(())
}
