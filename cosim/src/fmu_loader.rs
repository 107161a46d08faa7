//! Loading an FMI 2.0 Co-Simulation .fmu the way an importer does, with an error for each way
//! it can go wrong: missing file, broken archive, wrong kind (FMI version, no Co-Simulation),
//! missing binary, missing entry point, guid rejected by the binary. Unzip, schema parse,
//! dlopen and the calls go through the `fmi` crate.

use crate::model_info::ModelInfo;
use anyhow::{Context, Result, anyhow, bail};
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::InstanceCS;
use fmi::traits::FmiImport;
use std::path::{Path, PathBuf};

pub struct LoadedFmu {
    pub path: PathBuf,
    pub info: ModelInfo,
    import: Fmi2Import,
}

impl LoadedFmu {
    pub fn load(path: &Path) -> Result<Self> {
        let shown = path.display();
        if !path.is_file() {
            bail!("FMU file not found: {shown}");
        }
        let file = std::fs::File::open(path).with_context(|| format!("cannot open {shown}"))?;
        let mut zip =
            zip::ZipArchive::new(file).map_err(|e| anyhow!("{shown}: broken archive ({e})"))?;
        // The importer unpacks the whole archive: refuse one whose members declare more than
        // the limit before it does (docs/limits.md).
        let declared: u64 = (0..zip.len())
            .filter_map(|i| zip.by_index_raw(i).ok().map(|f| f.size()))
            .sum();
        if declared > crate::limits::MAX_SSP_MEMBER_BYTES {
            bail!(
                "{shown}: the archive unpacks to {declared} bytes, more than the limit of {}",
                crate::limits::MAX_SSP_MEMBER_BYTES
            );
        }
        let member = zip
            .by_name("modelDescription.xml")
            .map_err(|_| anyhow!("{shown}: broken archive: no modelDescription.xml at its root"))?;
        let xml = crate::limits::read_capped_from(
            member,
            crate::limits::MAX_MODEL_DESCRIPTION_BYTES,
            &format!("{shown}: modelDescription.xml"),
        )?;
        let info = ModelInfo::parse(&xml, &shown.to_string())?;
        let binary = format!("binaries/linux64/{}.so", info.model_identifier);
        if zip.by_name(&binary).is_err() {
            bail!("{shown}: no binary {binary} for this platform");
        }
        let import: Fmi2Import =
            fmi::import::from_path(path).map_err(|e| anyhow!("{shown}: cannot import: {e}"))?;
        let lib = import.archive_path().join(&binary);
        // SAFETY: loading the FMU's own library to look up symbols, as any importer does.
        let library = unsafe { libloading::Library::new(&lib) }
            .map_err(|e| anyhow!("{shown}: cannot load {binary}: {e}"))?;
        let missing: Vec<&str> = fmi2_slave::ENTRY_POINTS
            .iter()
            .copied()
            // SAFETY: only the address is looked up.
            .filter(|s| unsafe { library.get::<*const ()>(s.as_bytes()) }.is_err())
            .collect();
        if !missing.is_empty() {
            bail!(
                "{shown}: {binary} lacks the required symbol(s) {}",
                missing.join(", ")
            );
        }
        Ok(LoadedFmu {
            path: path.to_path_buf(),
            info,
            import,
        })
    }

    /// fmi2Instantiate (Co-Simulation). The FMU's log goes to the `log` facade (see main.rs).
    pub fn instantiate(&self, name: &str) -> Result<InstanceCS> {
        self.import.instantiate_cs(name, false, false).map_err(|e| {
            anyhow!(
                "{}: fmi2Instantiate of {name} failed ({e}); a guid the binary does not accept (modelDescription guid {}) is the usual cause, see the FMU's log above",
                self.path.display(),
                self.info.guid
            )
        })
    }
}
