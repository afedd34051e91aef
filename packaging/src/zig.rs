//! zig, through cargo-zigbuild: where the program is, how to run it, and zig's name of a target.
//!
//! cargo-zigbuild and the zig toolchain both come from PyPI (requirements.txt), and
//! `scripts/env.sh` installs them into the project's virtual environment.

use std::path::{Path, PathBuf};
use std::process::Command;

/// `cargo-zigbuild`: `$CARGO_ZIGBUILD`, else on `PATH`, else in the project's virtual
/// environment (`$DUALARM_VENV`, default `.venv`), as the scripts create it.
pub fn find_zigbuild(root: &Path) -> Result<PathBuf, String> {
    if let Some(path) = std::env::var_os("CARGO_ZIGBUILD") {
        return Ok(PathBuf::from(path));
    }
    let venv = std::env::var_os("DUALARM_VENV")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join(".venv"));
    let path = std::env::var_os("PATH").unwrap_or_default();
    std::env::split_paths(&path)
        .chain([venv.join("bin")])
        .map(|dir| dir.join("cargo-zigbuild"))
        .find(|candidate| candidate.is_file())
        .ok_or_else(|| {
            format!(
                "cargo-zigbuild not found (on PATH, in $CARGO_ZIGBUILD or in {}): with zig it links \
                 the FMU libraries for Linux (against glibc's oldest symbol versions) and Windows. \
                 Install it with `{}/bin/pip install -r requirements.txt` (scripts/run.sh and \
                 scripts/test.sh do), or leave those platforms out (--platforms)",
                venv.display(),
                venv.display()
            )
        })
}

/// A command running `zigbuild`. cargo-zigbuild runs zig as `python3 -m ziglang` when zig itself
/// is not on PATH: the directory it is installed in (a virtual environment's bin) comes first.
pub fn command(zigbuild: &Path) -> Result<Command, String> {
    let mut cmd = Command::new(zigbuild);
    if let Some(dir) = zigbuild.parent() {
        let path = std::env::var_os("PATH").unwrap_or_default();
        let dirs = std::iter::once(dir.to_path_buf()).chain(std::env::split_paths(&path));
        let joined = std::env::join_paths(dirs).map_err(|e| format!("cannot set PATH: {e}"))?;
        cmd.env("PATH", joined);
    }
    Ok(cmd)
}

/// zig's name of the Rust target `triple` (with the glibc version of facts.toml for Linux).
pub fn target(triple: &str) -> Result<String, String> {
    let target = facts::target(triple)
        .ok_or_else(|| format!("{triple} is not a target of facts.toml's [[targets]]"))?;
    let (arch, system) = triple.split_once('-').unwrap_or((triple, ""));
    match (system, target.glibc) {
        ("unknown-linux-gnu", Some(glibc)) => Ok(format!("{arch}-linux-gnu.{glibc}")),
        ("pc-windows-gnu", _) => Ok(format!("{arch}-windows-gnu")),
        _ => Err(format!("no zig target is known for {triple}")),
    }
}

#[cfg(test)]
mod tests {
    use super::target;

    #[test]
    fn linux_targets_name_their_glibc() {
        for arch in ["x86_64", "aarch64"] {
            let triple = format!("{arch}-unknown-linux-gnu");
            let glibc = facts::target(&triple).and_then(|t| t.glibc).unwrap();
            assert_eq!(target(&triple).unwrap(), format!("{arch}-linux-gnu.{glibc}"));
        }
        assert_eq!(target("x86_64-pc-windows-gnu").unwrap(), "x86_64-windows-gnu");
        assert!(target("x86_64-apple-darwin").is_err());
    }
}
