//! The release's `sbom/`: a CycloneDX SBOM (JSON) of every library,
//! `<fmi2|fmi3>/<modelIdentifier>/<platform folder>/<Rust target>.cdx.json` (FMI 2.0's darwin64
//! library has two targets),
//! written by cargo-cyclonedx from Cargo.lock and the export crate's dependency tree for that
//! target: every crate linked into the library, with version, licence and package URL. Then
//! `packaging/release/sbom.py` trims it to the crates `cargo tree` shows for the export crate and
//! target (cargo-cyclonedx reads features unified over the whole workspace, and so lists optional
//! dependencies that other members turn on) and names the workspace `/dual-arm` in its
//! `bom-ref`s. Its timestamp is the commit's time (SOURCE_DATE_EPOCH for cargo-cyclonedx), so
//! that the SBOM is the same bytes from every clone on every day; tests/test_release.py checks it.
//!
//! cargo-cyclonedx is the CycloneDX project's own generator for Cargo, kept up with cargo's
//! metadata; `scripts/env.sh` installs the version named here. It writes a file next to the
//! Cargo.toml of every workspace member; the export crate's is moved into the release and the
//! others are removed at once, so that the tree is left as it was.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::compile::Build;
use crate::stamp::Stamp;
use crate::Target;

/// The cargo-cyclonedx release the scripts install; `scripts/env.sh` names the same one.
pub const CARGO_CYCLONEDX_VERSION: &str = "0.5.10";

/// `cargo-cyclonedx`, on PATH or in cargo's bin folder, as `cargo install` puts it.
fn find() -> Result<PathBuf, String> {
    let path = std::env::var_os("PATH").unwrap_or_default();
    let home = std::env::var_os("CARGO_HOME")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cargo")));
    std::env::split_paths(&path)
        .chain(home.map(|h| h.join("bin")))
        .map(|dir| dir.join("cargo-cyclonedx"))
        .find(|c| c.is_file())
        .ok_or_else(|| {
            format!(
                "cargo-cyclonedx not found (on PATH or in ~/.cargo/bin): it writes the SBOMs of the \
                 release. Install it with `cargo install --locked cargo-cyclonedx@{CARGO_CYCLONEDX_VERSION}` \
                 (scripts/env.sh's ensure_cargo_cyclonedx does)"
            )
        })
}

/// Writes the SBOM of every export crate of `targets` for every target `build` built it for,
/// finished by sbom.py run with `python`.
pub fn write(
    root: &Path,
    build: &Build,
    targets: &[Target],
    stamp: &Stamp,
    python: &Path,
    dir: &Path,
) -> Result<(), String> {
    let tool = find()?;
    for t in targets {
        for platform in build.selection.platforms(t.version) {
            for target in platform.targets {
                let stem = format!("sbom-{}", target.triple);
                let name = format!("{stem}.json");
                let mut cmd = Command::new(&tool);
                cmd.current_dir(root)
                    .arg("cyclonedx")
                    .arg("--manifest-path")
                    .arg(root.join(t.dir).join("Cargo.toml"))
                    .args([
                        "--format",
                        "json",
                        "--spec-version",
                        "1.5",
                        "--target",
                        target.triple,
                    ])
                    // Build scripts and their dependencies run at build time; none is linked.
                    .arg("--no-build-deps")
                    .args(["--override-filename", &stem]);
                // Dated by the sources, not by the build (outside git: the caller's epoch, if any).
                if let Some(time) = stamp.time {
                    cmd.env("SOURCE_DATE_EPOCH", time.to_string());
                }
                let status = cmd
                    .status()
                    .map_err(|e| format!("cannot run {}: {e}", tool.display()))?;
                let written = root.join(t.dir).join(&name);
                let moved = |to: &Path| {
                    std::fs::rename(&written, to)
                        .or_else(|_| std::fs::copy(&written, to).and_then(|_| std::fs::remove_file(&written)))
                };
                let result = if status.success() {
                    let folder = t.version.folder(dir).join(t.identifier).join(platform.folder);
                    std::fs::create_dir_all(&folder)
                        .map_err(|e| format!("cannot create {}: {e}", folder.display()))
                        .and_then(|()| {
                            let to = folder.join(format!("{}.cdx.json", target.triple));
                            moved(&to).map_err(|e| {
                                format!("cannot move {} to {}: {e}", written.display(), to.display())
                            })?;
                            let args = [to.as_path(), Path::new(t.package), Path::new(target.triple), root];
                            super::python_step(python, root, "sbom.py", &args)
                        })
                } else {
                    Err(format!(
                        "cargo-cyclonedx failed on {} for {} ({status})",
                        t.package, target.triple
                    ))
                };
                remove_left(root, &name);
                result?;
            }
        }
    }
    Ok(())
}

/// Removes the files `name` cargo-cyclonedx wrote next to the other members' Cargo.toml (every
/// folder of the workspace with a Cargo.toml, but target directories and hidden folders).
fn remove_left(folder: &Path, name: &str) {
    let _ = std::fs::remove_file(folder.join(name));
    let Ok(entries) = std::fs::read_dir(folder) else {
        return;
    };
    for entry in entries.filter_map(Result::ok) {
        let path = entry.path();
        let file_name = entry.file_name();
        let skip = file_name.to_string_lossy().starts_with('.') || file_name == "target";
        if path.is_dir() && !skip {
            remove_left(&path, name);
        }
    }
}
