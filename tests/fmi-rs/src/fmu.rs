//! Finding an FMU: its packaged file, and its FMI 2.0 import through the `fmi` crate.

use std::path::{Path, PathBuf};

use fmi::fmi2::import::Fmi2Import;

use crate::Error;

/// The path of a packaged FMU, or an error telling how to build it.
pub fn fmu_path(fmu_dir: &Path, model: &str) -> Result<PathBuf, Error> {
    let path = fmu_dir.join(format!("{model}.fmu"));
    if path.is_file() {
        Ok(path)
    } else {
        Err(Error::MissingFmu(path))
    }
}

/// Extracts an FMI 2.0 FMU and parses its model description (fmi-rs's strict `hard-xml` reader).
pub fn import(fmu_dir: &Path, model: &str) -> Result<Fmi2Import, Error> {
    let path = fmu_path(fmu_dir, model)?;
    fmi::import::from_path(&path).map_err(|source| Error::Import { path, source })
}
