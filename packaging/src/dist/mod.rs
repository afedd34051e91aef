//! `packaging --dist`: the release folder `dual-arm-fmus-<version>/` a user downloads and checks.
//!
//! - `fmi2/`, `fmi3/`: the FMUs and SSPs, each FMU with its reference results in
//!   `extra/org.fmi-standard.fmi-ls-ref/` (the layered standard fmi-ls-ref: its manifest, an
//!   experiments file, and per interface the FMU carries the `_ref.csv`, `_in.csv` and `_ref.opt`
//!   of its default experiment);
//! - `sbom/`: a CycloneDX SBOM of every library (export crate and target), by cargo-cyclonedx;
//! - `licenses/`: the project's licence texts and each library's third-party notice;
//! - `compatibility/`: the FMI vendor layout of compatibility information (see
//!   `packaging/release/finish.py`);
//! - `RELEASE-NOTES.md`, generated from the FMUs, and `SHA256SUMS` of every file.
//!
//! The reference results come from simulating the packaged FMUs themselves with fmpy, the
//! master most users of the FMUs have at hand, in the project's Python environment
//! (`packaging/release/reference.py`): first the FMUs are written without them, simulated, and
//! written again with them. The libraries are the same bytes in both, and so are the results.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::compile::Build;
use crate::stamp::Stamp;
use crate::{licenses, write_fmus, Target};

mod sbom;

/// The fmi-ls-ref folder in an FMU.
pub const LS_REF: &str = "extra/org.fmi-standard.fmi-ls-ref";

/// The release folder's name.
pub fn release_name() -> String {
    format!("dual-arm-fmus-{}", env!("CARGO_PKG_VERSION"))
}

/// Writes the release of `targets`, whose libraries `build` made, below `out`.
pub fn run(root: &Path, build: &Build, out: &Path, targets: &[Target]) -> Result<(), String> {
    let python = venv_python(root)?;
    let stamp = Stamp::of(root);
    if stamp.dirty {
        println!("note: the tree has uncommitted changes; the FMUs say so in generationTool");
    }
    let release = out.join(release_name());
    if release.exists() {
        std::fs::remove_dir_all(&release)
            .map_err(|e| format!("cannot remove the old {}: {e}", release.display()))?;
    }
    let work = out.join(format!(".{}-work", release_name()));
    let _ = std::fs::remove_dir_all(&work);
    let (stage, references) = (work.join("fmus"), work.join("reference"));
    write_fmus(root, build, targets, &stage, &stamp, &|_, _| Ok(Vec::new()))?;
    python_step(&python, root, "reference.py", &[&stage, &references])?;
    let extra = |t: &Target, folder: &Path| {
        let version = folder.file_name().unwrap_or_default();
        reference_files(&references.join(version).join(t.identifier))
    };
    write_fmus(root, build, targets, &release, &stamp, &extra)?;
    sbom::write(root, build, targets, &stamp, &python, &release.join("sbom"))?;
    write_licenses(root, targets, &release.join("licenses"))?;
    python_step(&python, root, "finish.py", &[&release])?;
    std::fs::remove_dir_all(&work).map_err(|e| format!("cannot remove {}: {e}", work.display()))?;
    println!("wrote the release {}", release.display());
    Ok(())
}

/// The files of `dir` (written by reference.py) as entries of `extra/org.fmi-standard.fmi-ls-ref/`,
/// sorted by name so that the archive's order does not depend on the file system.
fn reference_files(dir: &Path) -> Result<Vec<(String, Vec<u8>)>, String> {
    let listing =
        std::fs::read_dir(dir).map_err(|e| format!("no reference results in {}: {e}", dir.display()))?;
    let mut names: Vec<String> = listing
        .filter_map(Result::ok)
        .filter(|e| e.path().is_file())
        .filter_map(|e| e.file_name().into_string().ok())
        .collect();
    names.sort();
    names
        .into_iter()
        .map(|name| {
            let path = dir.join(&name);
            let bytes = std::fs::read(&path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
            Ok((format!("{LS_REF}/{name}"), bytes))
        })
        .collect()
}

/// The project's licence texts and each export crate's notice (the FMUs carry the same).
fn write_licenses(root: &Path, targets: &[Target], dir: &Path) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    for t in targets {
        for (name, text) in licenses::files(root, t.package)? {
            let file = Path::new(&name)
                .file_name()
                .and_then(|n| n.to_str())
                .unwrap_or("license.txt");
            let target = match file {
                "license.txt" => dir.join(format!("{}.txt", t.package)),
                own => dir.join(own),
            };
            std::fs::write(&target, text).map_err(|e| format!("cannot write {}: {e}", target.display()))?;
        }
    }
    Ok(())
}

/// The project's Python (`$DUALARM_VENV`, default `.venv`, as scripts/env.sh makes it).
fn venv_python(root: &Path) -> Result<PathBuf, String> {
    let venv = std::env::var_os("DUALARM_VENV")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join(".venv"));
    let python = venv.join("bin").join("python");
    if python.is_file() {
        Ok(python)
    } else {
        Err(format!(
            "no Python environment at {} (with fmpy, for the reference results): \
             `source scripts/env.sh; setup_python` makes it",
            venv.display()
        ))
    }
}

/// Runs `packaging/release/<script>` with `args`.
fn python_step(python: &Path, root: &Path, script: &str, args: &[&Path]) -> Result<(), String> {
    let path = root.join("packaging").join("release").join(script);
    let status = Command::new(python)
        .current_dir(root)
        .arg(&path)
        .args(args)
        .status()
        .map_err(|e| format!("cannot run {}: {e}", python.display()))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("{} failed ({status})", path.display()))
    }
}
