//! Loading an FMI 2.0 or FMI 3.0 Co-Simulation .fmu the way an importer does, with an error
//! for each way it can go wrong: missing file, broken archive, wrong kind (FMI version, no
//! Co-Simulation), missing binary, missing entry point, guid (instantiation token) rejected by
//! the binary. The engine unpacks the archive itself (into a temporary directory removed when
//! the FMU is dropped) and reads the description with the project's reader; `fmi-import` opens
//! the binary and makes the instances, each with its own message sink.

use crate::Result;
use crate::description::{FmiIdentity, FmiVersion, ModelDescription};
use crate::error::{Context as _, err, fail};
use crate::messages::MessageLog;
use crate::slave::FmiSlave;
use fmi_import::fmi2::Fmi2Library;
use fmi_import::fmi3::Fmi3Library;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The binary, opened, of the FMU's version.
enum Library {
    Fmi2(Arc<Fmi2Library>),
    Fmi3(Arc<Fmi3Library>),
}

/// An FMU unpacked, checked and ready to instantiate.
pub struct Fmu {
    /// The .fmu file it came from.
    pub path: PathBuf,
    /// Its model description.
    pub description: ModelDescription,
    /// Its version, guid, model identifier and log categories.
    pub identity: FmiIdentity,
    // dropped before the directory it was loaded from
    library: Library,
    /// fmuResourceLocation (FMI 2.0: a file URI) or resourcePath (FMI 3.0: a path).
    resources: String,
    _unpacked: tempfile::TempDir,
}

impl std::fmt::Debug for Fmu {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Fmu")
            .field("path", &self.path)
            .field("model_identifier", &self.identity.model_identifier)
            .finish_non_exhaustive()
    }
}

impl Fmu {
    /// Loads the .fmu at `path`; an error names the file and what is wrong with it.
    pub fn load(path: &Path) -> crate::Result<Self> {
        Self::load_chain(path)
    }

    fn load_chain(path: &Path) -> Result<Self> {
        let shown = path.display();
        if !path.is_file() {
            fail!(Load, "FMU file not found: {shown}");
        }
        let file = std::fs::File::open(path)
            .with_kind(crate::Error::Load, || format!("cannot open {shown}"))?;
        let mut zip =
            zip::ZipArchive::new(file).map_err(|e| err!(Load, "{shown}: broken archive ({e})"))?;
        // The importer unpacks the whole archive: refuse one whose members declare more than
        // the limit before it does (docs/limits.md).
        let declared: u64 = (0..zip.len())
            .filter_map(|i| zip.by_index_raw(i).ok().map(|f| f.size()))
            .sum();
        if declared > crate::limits::MAX_SSP_MEMBER_BYTES {
            fail!(
                Load,
                "{shown}: the archive unpacks to {declared} bytes, more than the limit of {}",
                crate::limits::MAX_SSP_MEMBER_BYTES
            );
        }
        let member = zip.by_name("modelDescription.xml").map_err(|_| {
            err!(
                Load,
                "{shown}: broken archive: no modelDescription.xml at its root"
            )
        })?;
        let xml = crate::limits::read_capped_from(
            member,
            crate::limits::MAX_MODEL_DESCRIPTION_BYTES,
            &format!("{shown}: modelDescription.xml"),
        )?;
        let (description, info) = ModelDescription::parse_fmu(&xml, &shown.to_string())?;
        // FMI 2.0 section 2.3 and FMI 3.0 section 2.5.1.1: the platform's directory
        let platform = match info.fmi_version {
            FmiVersion::Fmi2 => "linux64",
            FmiVersion::Fmi3 => "x86_64-linux",
        };
        let binary = format!("binaries/{platform}/{}.so", info.model_identifier);
        if zip.by_name(&binary).is_err() {
            fail!(Load, "{shown}: no binary {binary} for this platform");
        }
        let dir = tempfile::Builder::new()
            .prefix("cosim-engine-fmu-")
            .tempdir()
            .with_kind(crate::Error::Load, || {
                format!("{shown}: cannot create a directory to unpack it")
            })?;
        zip.extract(dir.path())
            .map_err(|e| err!(Load, "{shown}: cannot unpack: {e}"))?;
        let lib = dir.path().join(&binary);
        let (library, resources, missing) = match info.fmi_version {
            FmiVersion::Fmi2 => {
                let l = Fmi2Library::open(&lib).map_err(|e| err!(Load, "{shown}: {e}"))?;
                let missing = l.missing_entry_points();
                let r = fmi_import::fmi2::resource_uri(dir.path())
                    .map_err(|e| err!(Load, "{shown}: {e}"))?;
                (Library::Fmi2(Arc::new(l)), r, missing)
            }
            FmiVersion::Fmi3 => {
                let l = Fmi3Library::open(&lib).map_err(|e| err!(Load, "{shown}: {e}"))?;
                let missing = l.missing_entry_points();
                let r = fmi_import::fmi3::resource_path(dir.path())
                    .map_err(|e| err!(Load, "{shown}: {e}"))?;
                (Library::Fmi3(Arc::new(l)), r, missing)
            }
        };
        if !missing.is_empty() {
            fail!(
                Load,
                "{shown}: {binary} lacks the required symbol(s) {}",
                missing.join(", ")
            );
        }
        Ok(Fmu {
            path: path.to_path_buf(),
            description,
            identity: info,
            library,
            resources,
            _unpacked: dir,
        })
    }

    /// fmi2Instantiate or fmi3InstantiateCoSimulation (not visible, without event mode and
    /// early return; `loggingOn` as `slave.rs` says), the instance's messages to `log`.
    pub(crate) fn instantiate(&self, name: &str, log: &MessageLog) -> crate::Result<FmiSlave> {
        let failed = |function: &'static str, e: String| crate::Error::Fmu {
            component: name.to_string(),
            function,
            at: String::new(),
            message: format!(
                "{}: {function} of {name} failed ({e}); a guid the binary does not accept (modelDescription guid {}) is the usual cause, see the FMU's messages",
                self.path.display(),
                self.identity.guid
            ),
        };
        let sink: Arc<dyn fmi_import::Sink> = Arc::new(log.clone());
        let guid = &self.identity.guid;
        match &self.library {
            Library::Fmi2(l) => l
                .instantiate(name, guid, &self.resources, false, false, sink)
                .map(FmiSlave::fmi2)
                .map_err(|e| failed("fmi2Instantiate", e)),
            Library::Fmi3(l) => {
                let function = "fmi3InstantiateCoSimulation";
                let instance = l
                    .instantiate_co_simulation(name, guid, &self.resources, false, false, sink)
                    .map_err(|e| failed(function, e))?;
                FmiSlave::fmi3(
                    instance,
                    &self.identity.log_categories,
                    self.identity.array_elements.clone(),
                )
                .map_err(|e| failed(function, e))
            }
        }
    }
}
