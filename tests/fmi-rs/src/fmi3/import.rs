//! Importing an FMI 3.0 FMU through the `fmi` crate (0.8), around the two gaps of its reader.
//!
//! 1. Its `<Float64>` variable element knows none of the FMI 3.0.2 attributes of
//!    `fmi3RealBaseAttributes` (quantity, unit, displayUnit, relativeQuantity, unbounded) nor
//!    `nominal` (schema/fmi3AttributeGroups.xsd), and refuses unknown attributes, so a
//!    modelDescription with units on its variables does not parse. Those attributes are
//!    removed from `<Float64>` elements before the crate parses the file; they describe values,
//!    none of them changes a call this master makes. The extracted file stays as it was.
//! 2. Its `<ModelVariables>` has no `<Enumeration>` child and skips it unread; those variables
//!    are read by [`super::enumeration`].

use std::borrow::Cow;
use std::path::Path;

use fmi::fmi3::import::Fmi3Import;
use fmi::traits::FmiImport;
use quick_xml::events::{BytesStart, Event};

use crate::fmu::fmu_path;
use crate::Error;

/// The `<Float64>` attributes of FMI 3.0.2 that the `fmi` crate's reader refuses.
pub const UNREAD_FLOAT64_ATTRIBUTES: [&str; 6] = [
    "quantity",
    "unit",
    "displayUnit",
    "relativeQuantity",
    "unbounded",
    "nominal",
];

/// An FMI 3.0 FMU extracted into a temporary folder, its modelDescription parsed by the crate,
/// and the original text of that file (for what the crate skips).
pub struct Import3 {
    pub fmu: Fmi3Import,
    pub xml: String,
}

/// Extracts `<fmu_dir>/<model>.fmu` as `fmi::import::new` does (into a temporary folder that
/// the import owns) and parses its modelDescription without the attributes the crate refuses.
pub fn import(fmu_dir: &Path, model: &str) -> Result<Import3, Error> {
    let path = fmu_path(fmu_dir, model)?;
    let failed = |message: String| Error::Description {
        path: path.clone(),
        message,
    };
    let dir = tempfile::Builder::new()
        .prefix("fmi-rs")
        .tempdir()
        .map_err(|e| failed(e.to_string()))?;
    std::fs::File::open(&path)
        .map_err(|e| e.to_string())
        .and_then(|f| zip::ZipArchive::new(f).map_err(|e| e.to_string()))
        .and_then(|mut a| a.extract(dir.path()).map_err(|e| e.to_string()))
        .map_err(&failed)?;
    let xml = std::fs::read_to_string(dir.path().join("modelDescription.xml"))
        .map_err(|e| failed(format!("modelDescription.xml: {e}")))?;
    let readable = without_unread_attributes(&xml).map_err(&failed)?;
    let fmu = Fmi3Import::new(dir, &readable).map_err(|source| Error::Import {
        path: path.clone(),
        source,
    })?;
    Ok(Import3 { fmu, xml })
}

/// `xml` with [`UNREAD_FLOAT64_ATTRIBUTES`] removed from every `<Float64>` element; everything
/// else is written back as it was read.
pub fn without_unread_attributes(xml: &str) -> Result<String, String> {
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut writer = quick_xml::Writer::new(Vec::with_capacity(xml.len()));
    loop {
        let event = reader.read_event().map_err(|e| e.to_string())?;
        let event = match event {
            Event::Eof => break,
            Event::Start(e) if e.name().0 == "Float64" => Event::Start(readable(&e)?),
            Event::Empty(e) if e.name().0 == "Float64" => Event::Empty(readable(&e)?),
            other => other,
        };
        writer.write_event(event).map_err(|e| e.to_string())?;
    }
    String::from_utf8(writer.into_inner()).map_err(|e| e.to_string())
}

fn readable(element: &BytesStart<'_>) -> Result<BytesStart<'static>, String> {
    let mut out = BytesStart::new(Cow::Borrowed("Float64"));
    for attribute in element.attributes() {
        let attribute = attribute.map_err(|e| e.to_string())?;
        let key: &str = attribute.key.0;
        if !UNREAD_FLOAT64_ATTRIBUTES.contains(&key) {
            out.push_attribute(attribute);
        }
    }
    Ok(out.into_owned())
}
