//! Importing an FMI 2.0 FMU through the `fmi` crate: extracted, its modelDescription parsed by
//! the crate's strict `hard-xml` reader as it is (FMI 2.0 needs none of FMI 3.0's workarounds).

use std::path::Path;

use fmi::fmi2::import::Fmi2Import;

use crate::{fmu_path, Error};

/// Extracts the FMI 2.0 FMU `model` of `fmu_dir` and parses its model description.
pub fn import(fmu_dir: &Path, model: &str) -> Result<Fmi2Import, Error> {
    let path = fmu_path(fmu_dir, model)?;
    fmi::import::from_path(&path).map_err(|source| Error::Import { path, source })
}
