//! Each FMU's `documentation/licenses/`: the project's `LICENSE-MIT` and `LICENSE-APACHE`, and
//! `license.txt` (the entry point FMI 3.0 names for this folder): every crate compiled into the
//! FMU's library, each third-party one with its licence text and copyright lines.
//!
//! cargo-about writes `license.txt` from the export crate's dependency tree with the workspace's
//! `about.toml` and the template `packaging/license.txt.hbs`, into
//! `packaging/licenses/<export crate>.txt` (one per export crate: the FMI 2.0 and FMI 3.0 libraries
//! of a model are built from different crates) (`packaging --write-licenses`, which
//! `scripts/licenses.sh` runs). The notices are committed: building an FMU then needs no
//! cargo-about, whose installation compiles 155 crates, and `tests/test_licenses.py` fails when
//! a notice no longer lists exactly the crates of its library's dependency tree.
//!
//! Plain text rather than HTML: the licence texts are plain text, it reads the same in any
//! viewer, and nothing in it needs escaping.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// The cargo-about release the scripts install; `scripts/env.sh` names the same one.
pub const CARGO_ABOUT_VERSION: &str = "0.9.3";

/// Where the licence files go in an FMU.
const FOLDER: &str = "documentation/licenses";

/// The project's own licence texts, at the workspace root and in every FMU.
const OWN: [&str; 2] = ["LICENSE-MIT", "LICENSE-APACHE"];

/// How to install cargo-about (its binary needs the `cli` feature).
fn install_command() -> String {
    format!("cargo install --locked --features cli cargo-about@{CARGO_ABOUT_VERSION}")
}

/// `cargo-about`: on `PATH`, else in cargo's bin folder (`$CARGO_HOME/bin`, by default
/// `~/.cargo/bin`), where `cargo install` puts it. Looked for before the build, so that a
/// missing tool does not show only after minutes of compiling.
pub fn find_cargo_about() -> Result<PathBuf, String> {
    let path = std::env::var_os("PATH").unwrap_or_default();
    let cargo_home = std::env::var_os("CARGO_HOME")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|home| PathBuf::from(home).join(".cargo")));
    std::env::split_paths(&path)
        .chain(cargo_home.map(|home| home.join("bin")))
        .map(|dir| dir.join("cargo-about"))
        .find(|candidate| candidate.is_file())
        .ok_or_else(|| {
            format!(
                "cargo-about not found (on PATH or in ~/.cargo/bin): it writes the licence texts of \
                 the crates in each FMU's library. Install it with `{}` (scripts/licenses.sh does)",
                install_command()
            )
        })
}

/// `license.txt` for the export crate in `crate_dir` (relative to the workspace root `root`),
/// written by the cargo-about at `about`.
fn notice(about: &Path, root: &Path, crate_dir: &str) -> Result<Vec<u8>, String> {
    let mut cmd = Command::new(about);
    cmd.current_dir(root)
        .arg("generate")
        .arg("--manifest-path")
        .arg(root.join(crate_dir).join("Cargo.toml"))
        .arg("--config")
        .arg(root.join("about.toml"))
        // The versions in Cargo.lock, which are the ones built; a licence cargo-about cannot
        // determine, or one about.toml does not accept, is an error.
        .args(["--locked", "--fail"])
        .arg(root.join("packaging").join("license.txt.hbs"))
        .stderr(Stdio::inherit());
    let output = cmd
        .output()
        .map_err(|e| format!("cannot run {}: {e}", about.display()))?;
    if !output.status.success() {
        return Err(format!(
            "cargo-about failed on {crate_dir} ({}), see its messages above: a crate under a \
             licence about.toml does not accept yet needs that licence checked and added there",
            output.status
        ));
    }
    Ok(output.stdout)
}

/// The committed notice of the export crate `package`.
fn notice_path(root: &Path, package: &str) -> PathBuf {
    root.join("packaging")
        .join("licenses")
        .join(format!("{package}.txt"))
}

/// Writes the notice of each (export crate folder, export crate) with cargo-about.
pub fn write_notices(root: &Path, crates: &[(&str, &str)]) -> Result<(), String> {
    let about = find_cargo_about()?;
    for (crate_dir, package) in crates {
        let path = notice_path(root, package);
        let text = notice(&about, root, crate_dir)?;
        std::fs::write(&path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        println!("wrote {}", path.display());
    }
    Ok(())
}

/// The files of `documentation/licenses/` in the FMU of the export crate `package`: (path in
/// the archive, contents).
pub fn files(root: &Path, package: &str) -> Result<Vec<(String, Vec<u8>)>, String> {
    let read = |path: PathBuf| {
        std::fs::read(&path).map_err(|e| {
            format!(
                "cannot read {}: {e} (packaging --write-licenses writes the notices)",
                path.display()
            )
        })
    };
    let mut files = vec![(format!("{FOLDER}/license.txt"), read(notice_path(root, package))?)];
    for name in OWN {
        files.push((format!("{FOLDER}/{name}"), read(root.join(name))?));
    }
    Ok(files)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_scripts_install_the_version_named_here() {
        let env = crate::workspace_root().join("scripts").join("env.sh");
        let script = std::fs::read_to_string(&env).unwrap();
        assert!(
            script.contains(&format!("CARGO_ABOUT_VERSION={CARGO_ABOUT_VERSION}\n")),
            "{} does not pin cargo-about {CARGO_ABOUT_VERSION}",
            env.display()
        );
    }
}
