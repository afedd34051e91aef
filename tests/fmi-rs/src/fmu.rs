//! Finding an FMU: its packaged file (each version's import is its `import.rs`).

use std::path::{Path, PathBuf};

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
