//! Which FMI version an FMU is: the `fmiVersion` of its modelDescription.xml, read straight out
//! of the `.fmu` (or the extracted directory), so that one program takes FMUs of either version.

use std::path::Path;

use crate::{archive, xml, Error, Result};

/// The FMI version of an FMU.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Version {
    /// FMI 2.0: load it with [`crate::fmi2::Library`].
    Fmi2,
    /// FMI 3.0: load it with [`crate::fmi3::Library`].
    Fmi3,
}

impl Version {
    /// The version of the `fmiVersion` attribute `text` ("2.0"; "3.0" or a later 3.x).
    pub fn of_attribute(text: &str) -> Option<Version> {
        match text.split('.').next() {
            Some("2") => Some(Version::Fmi2),
            Some("3") => Some(Version::Fmi3),
            _ => None,
        }
    }

    /// "FMI 2.0" or "FMI 3.0".
    pub fn name(self) -> &'static str {
        match self {
            Version::Fmi2 => "FMI 2.0",
            Version::Fmi3 => "FMI 3.0",
        }
    }

    /// The version's table in facts.toml: its FMUs' folder and platforms.
    pub fn facts(self) -> &'static facts::Fmi {
        match self {
            Version::Fmi2 => &facts::FMI2,
            Version::Fmi3 => &facts::FMI3,
        }
    }

    /// The library type an FMU of this version loads with, as a path a user writes.
    pub fn library(self) -> &'static str {
        match self {
            Version::Fmi2 => "fmu_host::fmi2::Library",
            Version::Fmi3 => "fmu_host::fmi3::Library",
        }
    }
}

/// The modelDescription.xml of the FMU at `path` (a `.fmu` or an extracted directory).
pub(crate) fn description_xml(path: &Path) -> std::result::Result<String, String> {
    const NAME: &str = "modelDescription.xml";
    if path.is_dir() {
        std::fs::read_to_string(path.join(NAME)).map_err(|e| format!("cannot read {NAME}: {e}"))
    } else {
        archive::read_text(path, NAME)
    }
}

/// The FMI version of the FMU at `path`.
pub fn fmi_version(path: impl AsRef<Path>) -> Result<Version> {
    let path = path.as_ref();
    let load = |e: String| Error::Load(format!("{}: {e}", path.display()));
    let text = xml::fmi_version(&description_xml(path).map_err(load)?).map_err(load)?;
    Version::of_attribute(&text).ok_or_else(|| load(format!("fmiVersion {text:?} is neither 2.0 nor 3.0")))
}
