//! Loading an FMI 2.0 or FMI 3.0 Co-Simulation .fmu the way an importer does, with an error
//! for each way it can go wrong: missing file, broken archive, wrong kind (FMI version, no
//! Co-Simulation), missing binary, missing entry point, guid (instantiation token) rejected by
//! the binary. Unzip, schema parse, dlopen and the calls go through the `fmi` crate's importer
//! of the FMU's version; `slave::Slave` hides which from the rest of the engine.

use crate::description::{FmiVersion, ModelDescription};
use crate::slave::Slave;
use anyhow::{Context, Result, anyhow, bail};
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi3::Fmi3Model as _;
use fmi::fmi3::import::Fmi3Import;
use fmi::traits::FmiImport;
use std::path::{Path, PathBuf};

/// The fmi crate's importer of the FMU's version.
enum Import {
    Fmi2(Fmi2Import),
    Fmi3(Fmi3Import),
}

/// An FMU unpacked, checked and ready to instantiate.
pub struct Fmu {
    /// The .fmu file it came from.
    pub path: PathBuf,
    /// Its model description.
    pub description: ModelDescription,
    import: Import,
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
        // FMI 2.0 section 2.3 and FMI 3.0 section 2.5.1.1: the platform's directory
        let platform = match info.fmi_version {
            FmiVersion::Fmi2 => "linux64",
            FmiVersion::Fmi3 => "x86_64-linux",
        };
        let binary = format!("binaries/{platform}/{}.so", info.model_identifier);
        if zip.by_name(&binary).is_err() {
            bail!("{shown}: no binary {binary} for this platform");
        }
        let cannot = |e: fmi::Error| anyhow!("{shown}: cannot import: {e}");
        let (import, archive) = match info.fmi_version {
            FmiVersion::Fmi2 => {
                let i: Fmi2Import = fmi::import::from_path(path).map_err(cannot)?;
                let dir = i.archive_path().to_path_buf();
                (Import::Fmi2(i), dir)
            }
            FmiVersion::Fmi3 => {
                // The fmi crate's own unpacking reads its copy of the description with
                // fmi-schema, which refuses attributes FMI 3.0 allows (`fmi_crate_view`): unpack
                // here and hand it the view it can read. The engine reads the full description
                // itself (units included), so nothing is lost.
                let dir = tempfile::Builder::new()
                    .prefix("flexarm-fmu3-")
                    .tempdir()
                    .with_context(|| format!("{shown}: cannot create a directory to unpack it"))?;
                zip.extract(dir.path())
                    .map_err(|e| anyhow!("{shown}: cannot unpack: {e}"))?;
                let view = fmi_crate_view(&xml)
                    .map_err(|e| anyhow!("{shown}: modelDescription.xml: {e}"))?;
                let i = <Fmi3Import as FmiImport>::new(dir, &view).map_err(cannot)?;
                let dir = i.archive_path().to_path_buf();
                (Import::Fmi3(i), dir)
            }
        };
        let lib = archive.join(&binary);
        let missing = match info.fmi_version {
            FmiVersion::Fmi2 => fmi_slave::exports::missing_entry_points(&lib),
            FmiVersion::Fmi3 => fmi_slave::exports::missing_fmi3_entry_points(&lib),
        }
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

    /// fmi2Instantiate or fmi3InstantiateCoSimulation (without event mode and early return;
    /// `loggingOn` as `slave.rs` says). The FMU's messages go to the `log` facade, and from
    /// there to the execution whose scope is active on this thread (messages.rs).
    pub(crate) fn instantiate(&self, name: &str) -> crate::Result<Slave> {
        let failed = |function: &'static str, e: String| crate::Error::Fmu {
            component: name.to_string(),
            function,
            at: String::new(),
            message: format!(
                "{}: {function} of {name} failed ({e}); a guid the binary does not accept (modelDescription guid {}) is the usual cause, see the FMU's messages",
                self.path.display(),
                self.description.guid
            ),
        };
        match &self.import {
            Import::Fmi2(i) => i
                .instantiate_cs(name, false, false)
                .map(|i| Slave::Fmi2(Box::new(i)))
                .map_err(|e| failed("fmi2Instantiate", e.to_string())),
            Import::Fmi3(i) => {
                let function = "fmi3InstantiateCoSimulation";
                let instance = {
                    let component: std::sync::Arc<str> = std::sync::Arc::from(name);
                    let _named = crate::messages::component(&component);
                    i.instantiate_cs(name, false, false, false, false, &[])
                        .map_err(|e| failed(function, e.to_string()))?
                };
                Slave::fmi3(instance, name, &self.description.log_categories)
                    .map_err(|e| failed(function, e))
            }
        }
    }
}

/// The attributes of FMI 3.0's Float32 and Float64 variables (FMI 3.0.2 section 2.4.7.4,
/// `fmi3RealVariableAttributes`) that the fmi crate's schema (fmi-schema 0.8, its latest
/// release; unchanged on its main branch at ead2422) does not read: its strict parser refuses a
/// description that has any of them ("unknown field unit in element FmiFloat64").
const ATTRIBUTES_FMI_SCHEMA_LACKS: [&str; 6] = [
    "quantity",
    "unit",
    "displayUnit",
    "relativeQuantity",
    "unbounded",
    "nominal",
];

/// The description as the fmi crate can read it: `xml` with the attributes of
/// [`ATTRIBUTES_FMI_SCHEMA_LACKS`] cut from every Float32 and Float64 element (byte ranges
/// from the parser, so no value is misread), everything else as it is. The fmi crate uses its
/// copy for the instantiation token and the model identifier only.
fn fmi_crate_view(xml: &str) -> std::result::Result<String, String> {
    let doc = roxmltree::Document::parse(xml).map_err(|e| format!("not well-formed XML: {e}"))?;
    let mut cuts: Vec<std::ops::Range<usize>> = doc
        .descendants()
        .filter(|n| n.has_tag_name("Float64") || n.has_tag_name("Float32"))
        .flat_map(|n| n.attributes())
        .filter(|a| ATTRIBUTES_FMI_SCHEMA_LACKS.contains(&a.name()))
        .map(|a| a.range())
        .collect();
    cuts.sort_by_key(|r| r.start);
    let mut out = String::with_capacity(xml.len());
    let mut at = 0;
    for r in cuts {
        // the whitespace before the attribute goes with it
        let start = xml[..r.start].trim_end().len();
        out.push_str(&xml[at..start]);
        at = r.end;
    }
    out.push_str(&xml[at..]);
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    const FMI3: &str = r#"<fmiModelDescription fmiVersion="3.0" modelName="M" instantiationToken="{t}">
  <CoSimulation modelIdentifier="M"/>
  <ModelVariables>
    <Float64 name="time" valueReference="40000" causality="independent" variability="continuous"/>
    <Float64 name="u" valueReference="0" causality="input" unit="N.m" start="0" nominal="2" displayUnit="N.m"/>
    <Float64 name="y" valueReference="1" causality="output" quantity="Angle" unit='rad' description="a &quot;unit=&quot; in a text"/>
    <Int32 name="n" valueReference="10000" causality="parameter" variability="fixed" start="2"/>
  </ModelVariables>
  <ModelStructure><Output valueReference="1"/></ModelStructure>
</fmiModelDescription>"#;

    /// The fmi crate refuses the description as FMI 3.0 allows it and reads the view; when a
    /// release of it reads the original, this test fails and the view can go.
    #[test]
    fn the_fmi_crate_refuses_float_units_and_reads_the_view() {
        use fmi::fmi3::schema::Fmi3ModelDescription;
        use fmi::schema::traits::FmiModelDescription;
        let e = Fmi3ModelDescription::deserialize(FMI3).unwrap_err();
        assert!(
            e.to_string().contains("unit") || e.to_string().contains("nominal"),
            "{e}"
        );
        let view = fmi_crate_view(FMI3).unwrap();
        let md = Fmi3ModelDescription::deserialize(&view).unwrap();
        assert_eq!(md.instantiation_token, "{t}");
        for cut in ATTRIBUTES_FMI_SCHEMA_LACKS {
            assert!(
                !view.contains(&format!(" {cut}=")),
                "{cut} left in:\n{view}"
            );
        }
        // everything else is kept as written, texts that look like attributes included
        assert!(view.contains(r#"description="a &quot;unit=&quot; in a text""#));
        assert!(
            view.contains(r#"<Float64 name="u" valueReference="0" causality="input" start="0"/>"#),
            "{view}"
        );
        assert!(view.contains(r#"<Int32 name="n" valueReference="10000" causality="parameter" variability="fixed" start="2"/>"#));
        assert!(fmi_crate_view("<a").is_err());
    }
}
