//! Loading an FMI 2.0 Co-Simulation .fmu the way an importer does, with an error for each way
//! it can go wrong: missing file, broken archive, wrong kind (FMI version, no Co-Simulation),
//! missing binary, missing entry point, guid rejected by the binary. Unzip, schema parse,
//! dlopen and the calls go through the `fmi` crate.

use crate::description::ModelDescription;
use anyhow::{Context, Result, anyhow, bail};
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::InstanceCS;
use fmi::traits::FmiImport;
use std::path::{Path, PathBuf};

/// An FMU unpacked, checked and ready to instantiate.
pub struct Fmu {
    /// The .fmu file it came from.
    pub path: PathBuf,
    /// Its model description.
    pub description: ModelDescription,
    import: Fmi2Import,
}

impl std::fmt::Debug for Fmu {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Fmu")
            .field("path", &self.path)
            .field("model_identifier", &self.description.model_identifier)
            .finish_non_exhaustive()
    }
}

impl Fmu {
    /// Loads the .fmu at `path`; an error names the file and what is wrong with it.
    pub fn load(path: &Path) -> crate::Result<Self> {
        Self::load_chain(path).map_err(|e| crate::Error::from_chain(crate::Error::Load, e))
    }

    fn load_chain(path: &Path) -> Result<Self> {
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
        let info = ModelDescription::parse(&xml, &shown.to_string())?;
        let binary = format!("binaries/linux64/{}.so", info.model_identifier);
        if zip.by_name(&binary).is_err() {
            bail!("{shown}: no binary {binary} for this platform");
        }
        let import: Fmi2Import =
            fmi::import::from_path(path).map_err(|e| anyhow!("{shown}: cannot import: {e}"))?;
        let lib = import.archive_path().join(&binary);
        let missing = fmi_slave::exports::missing_entry_points(&lib)
            .map_err(|e| anyhow!("{shown}: {binary}: {e}"))?;
        if !missing.is_empty() {
            bail!(
                "{shown}: {binary} lacks the required symbol(s) {}",
                missing.join(", ")
            );
        }
        Ok(Fmu {
            path: path.to_path_buf(),
            description: info,
            import,
        })
    }

    /// fmi2Instantiate (Co-Simulation). The FMU's messages go to the `log` facade, and from
    /// there to the execution whose scope is active on this thread (messages.rs).
    pub(crate) fn instantiate(&self, name: &str) -> crate::Result<InstanceCS> {
        self.import
            .instantiate_cs(name, false, false)
            .map_err(|e| crate::Error::Fmu {
                component: name.to_string(),
                function: "fmi2Instantiate",
                at: String::new(),
                message: format!(
                    "{}: fmi2Instantiate of {name} failed ({e}); a guid the binary does not accept (modelDescription guid {}) is the usual cause, see the FMU's messages",
                    self.path.display(),
                    self.description.guid
                ),
            })
    }
}
