//! Where an FMU's files are: the packaged FMUs' folder, and the root of one FMU (an extracted
//! directory as it is, a `.fmu` unpacked into a temporary one).

use std::path::{Path, PathBuf};

use crate::archive::{self, TempDir};
use crate::{Error, Result, Version};

/// The folder of the packaged FMUs of the FMI version `version`: its folder (facts.toml) below
/// the FMU root, `$DUALARM_FMU_DIR`, else `target/fmu` (`target/fmu/fmi2`, `target/fmu/fmi3`).
pub fn fmu_dir(version: Version) -> PathBuf {
    facts::fmu_dir(version.facts())
}

/// The packaged `<identifier>.fmu` of the FMI version `version`, in [`fmu_dir`]; a missing
/// file is an error that says how to build it.
pub fn packaged(version: Version, identifier: &str) -> Result<PathBuf> {
    packaged_in(&fmu_dir(version), identifier)
}

fn packaged_in(dir: &Path, identifier: &str) -> Result<PathBuf> {
    let path = dir.join(format!("{identifier}.fmu"));
    if path.is_file() {
        Ok(path)
    } else {
        Err(Error::Load(format!(
            "{} does not exist: build the FMUs first with `cargo run --release -p packaging` \
             (DUALARM_FMU_DIR selects another FMU root)",
            path.display()
        )))
    }
}

/// The root directory of the FMU at `path`, and the temporary directory to remove with it when
/// `path` is a `.fmu` that had to be unpacked.
pub(crate) fn root(path: &Path) -> Result<(PathBuf, Option<TempDir>), String> {
    if path.is_dir() {
        Ok((path.to_path_buf(), None))
    } else if path.is_file() {
        let dir = TempDir::new("fmu-host")?;
        archive::extract(path, dir.path())?;
        Ok((dir.path().to_path_buf(), Some(dir)))
    } else {
        Err("no such file or directory".into())
    }
}
