//! Each FMU's `documentation/licenses/`: the project's `LICENSE-MIT` and `LICENSE-APACHE`, and
//! `license.txt` (the entry point FMI 3.0 names for this folder), which cargo-about writes from
//! the export crate's dependency tree with the workspace's `about.toml` and the template
//! `packaging/license.txt.hbs`: every crate compiled into the FMU's library, each third-party
//! one with its licence text and copyright lines.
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
                 the crates in each FMU's library into documentation/licenses/license.txt. Install it \
                 with `{}` (scripts/run.sh and scripts/test.sh do)",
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

/// The files of `documentation/licenses/` in the FMU built from the export crate in
/// `crate_dir`: (path in the archive, contents).
pub fn files(about: &Path, root: &Path, crate_dir: &str) -> Result<Vec<(String, Vec<u8>)>, String> {
    let mut files = vec![(format!("{FOLDER}/license.txt"), notice(about, root, crate_dir)?)];
    for name in OWN {
        let path = root.join(name);
        let text = std::fs::read(&path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        files.push((format!("{FOLDER}/{name}"), text));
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
