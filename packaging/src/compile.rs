//! The build of the export crates for the chosen platforms, each target linked by
//! [`crate::link`], and each platform's library read back.
//!
//! As few `cargo build --release` runs as the targets allow: one for every target that all the
//! chosen export crates are built for (both FMI versions), and one more for the targets of one
//! version only (aarch64 Linux, FMI 3.0's alone), so that no crate is built for a target it
//! ships no library for. Within a run cargo shares the model crates and their dependencies
//! between the FMI 2.0 and FMI 3.0 export crates of a target, and keeps both cores busy.

use std::path::{Path, PathBuf};
use std::process::Command;

use facts::Platform;

use crate::select::Selection;
use crate::{darwin, link, zig, Target};

/// How the Linux library is linked.
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum Link {
    /// Through zig, against the glibc version of facts.toml.
    Zig,
    /// With the build machine's linker and glibc (its own target only).
    Host,
}

/// What is built: the platforms, the idle variant or not, and how Linux links.
pub struct Build<'a> {
    pub selection: &'a Selection,
    pub idle: bool,
    pub link: Link,
}

impl Build<'_> {
    /// The target directory: the workspace's for the normal build, `<target>/idle` for the idle
    /// one, so that the two never mix.
    pub fn dir(&self) -> PathBuf {
        let target = facts::target_dir();
        if self.idle {
            target.join("idle")
        } else {
            target
        }
    }

    /// The export crates of `fmus` that are built for `triple`: those with a chosen platform
    /// of that target.
    fn packages<'f>(&self, fmus: &'f [Target], triple: &str) -> Vec<&'f Target> {
        fmus.iter()
            .filter(|t| {
                self.selection
                    .platforms(t.version)
                    .iter()
                    .any(|p| p.targets.iter().any(|pt| pt.triple == triple))
            })
            .collect()
    }

    /// The cargo runs: (export crates, targets), the targets of the same crates together.
    fn runs<'f>(&self, fmus: &'f [Target]) -> Vec<(Vec<&'f Target>, Vec<&'static str>)> {
        let mut runs: Vec<(Vec<&Target>, Vec<&'static str>)> = Vec::new();
        for triple in self.selection.triples() {
            let packages = self.packages(fmus, triple);
            let same = |r: &(Vec<&Target>, _)| {
                r.0.len() == packages.len() && r.0.iter().zip(&packages).all(|(a, b)| a.package == b.package)
            };
            match runs.iter_mut().find(|r| same(r)) {
                Some(run) => run.1.push(triple),
                None if !packages.is_empty() => runs.push((packages, vec![triple])),
                None => {}
            }
        }
        runs
    }

    /// Builds the export crates of `fmus` for every target of their chosen platforms.
    pub fn run(&self, root: &Path, fmus: &[Target]) -> Result<(), String> {
        let triples = self.selection.triples();
        for triple in &triples {
            check_installed(triple)?;
        }
        let linkers = self.dir().join("packaging-link");
        // zig links Windows and Linux (unless the host's linker does), and its libSystem stub is
        // the macOS SDK: every target but a host-linked Linux one needs it.
        let zigbuild = if triples.iter().any(|t| !self.host_linked(t)) {
            Some(zig::find_zigbuild(root)?)
        } else {
            None
        };
        let darwin = triples.iter().any(|t| t.ends_with("-apple-darwin"));
        let mut env: Vec<(String, PathBuf)> = Vec::new();
        if let Some(zigbuild) = &zigbuild {
            env.push((link::ZIGBUILD_ENV.into(), zigbuild.clone()));
            if darwin {
                let sdk = linkers.join("MacOSX.sdk");
                darwin::write_stub_sdk(zigbuild, &sdk)?;
                env.push(("SDKROOT".into(), sdk));
                env.push((darwin::RUST_LLD_ENV.into(), darwin::find_rust_lld()?));
            }
        }
        for (packages, triples) in self.runs(fmus) {
            let mut cmd = self.cargo(root, &packages, &triples, &linkers)?;
            cmd.envs(env.iter().map(|(k, v)| (k, v)));
            let status = cmd
                .status()
                .map_err(|e| format!("cannot run {:?}: {e}", cmd.get_program()))?;
            if !status.success() {
                return Err(format!("the build for {} failed ({status})", triples.join(", ")));
            }
        }
        Ok(())
    }

    /// Whether `triple` is linked by the build machine's linker: with `--host-glibc`, the
    /// machine's own Linux target (another, such as aarch64 on x86-64, goes through zig still).
    fn host_linked(&self, triple: &str) -> bool {
        self.link == Link::Host && triple == format!("{}-unknown-linux-gnu", std::env::consts::ARCH)
    }

    /// `cargo build --release` of `packages` for `triples`, each target with its linker.
    fn cargo(
        &self,
        root: &Path,
        packages: &[&Target],
        triples: &[&str],
        linkers: &Path,
    ) -> Result<Command, String> {
        let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
        let mut cmd = Command::new(cargo);
        cmd.current_dir(root).args(["build", "--release"]);
        // What ships is built as described here, whatever flags the caller's environment sets
        // (RUSTFLAGS would also replace the per-target flags below, which in turn replace any
        // `build.rustflags` of a cargo configuration); the macOS minimum comes from facts.toml
        // (see `link`), not from $MACOSX_DEPLOYMENT_TARGET.
        for var in [
            "RUSTFLAGS",
            "CARGO_ENCODED_RUSTFLAGS",
            "CARGO_BUILD_RUSTFLAGS",
            "MACOSX_DEPLOYMENT_TARGET",
        ] {
            cmd.env_remove(var);
        }
        for t in packages {
            cmd.args(["-p", t.package]);
        }
        if self.idle {
            let features: Vec<String> = packages.iter().map(|t| format!("{}/idle", t.package)).collect();
            cmd.arg("--features").arg(features.join(","));
        }
        cmd.arg("--target-dir").arg(self.dir());
        for triple in triples {
            cmd.args(["--target", triple]);
            let mut flags = remapped_paths(root, &self.dir());
            if triple.ends_with("-apple-darwin") {
                flags.extend(["-C".into(), "linker-flavor=ld64.lld".into()]);
            }
            cmd.arg("--config")
                .arg(format!("target.{triple}.rustflags = {}", toml_strings(&flags)));
            if self.host_linked(triple) {
                continue;
            }
            let variable =
                |what: &str| format!("CARGO_TARGET_{}_{what}", triple.to_uppercase().replace('-', "_"));
            cmd.env(variable("LINKER"), link::linker_for(triple, linkers)?);
        }
        Ok(cmd)
    }

    /// The library of `fmu` for `platform`, as built: one file, or for FMI 2.0's macOS the
    /// universal library of its targets' files.
    pub fn library(&self, fmu: &Target, platform: &Platform) -> Result<Vec<u8>, String> {
        let mut slices = Vec::new();
        for target in platform.targets {
            let path = self
                .dir()
                .join(target.triple)
                .join("release")
                .join(file_name(fmu.library, platform));
            slices.push(std::fs::read(&path).map_err(|e| format!("cannot read {}: {e}", path.display()))?);
        }
        match slices.len() {
            1 => Ok(slices.remove(0)),
            _ => darwin::universal(&slices),
        }
    }
}

/// rustc's flags that write the folders of the build machine under fixed names in the libraries
/// (in the file names of panic locations and any debug information): the workspace as
/// `/dual-arm`, the target directory (build scripts' output) as `/target` and cargo's crate
/// sources as `/cargo`, so that no path of the build machine goes into an FMU and a clone at
/// another path builds the same bytes. rustc uses the last prefix that matches: the target
/// directory, often inside the workspace, comes after it.
fn remapped_paths(root: &Path, target: &Path) -> Vec<String> {
    let home = std::env::var_os("CARGO_HOME")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cargo")));
    let mut pairs = vec![(root.to_path_buf(), "/dual-arm")];
    pairs.extend(home.map(|h| (h, "/cargo")));
    pairs.push((target.to_path_buf(), "/target"));
    let mut flags = Vec::new();
    for (from, to) in pairs {
        // As given and, when a symbolic link makes it another, as the canonical path.
        let canonical = std::fs::canonicalize(&from).unwrap_or_else(|_| from.clone());
        flags.push(format!("--remap-path-prefix={}={to}", from.display()));
        if canonical != from {
            flags.push(format!("--remap-path-prefix={}={to}", canonical.display()));
        }
    }
    flags
}

/// `items` as a TOML array of strings.
fn toml_strings(items: &[String]) -> String {
    let quoted: Vec<String> = items
        .iter()
        .map(|i| format!("\"{}\"", i.replace('\\', "\\\\").replace('"', "\\\"")))
        .collect();
    format!("[{}]", quoted.join(", "))
}

/// The file cargo builds for the library `name` on `platform`.
fn file_name(name: &str, platform: &Platform) -> String {
    match platform.extension {
        "dll" => format!("{name}.dll"),
        ext => format!("lib{name}.{ext}"),
    }
}

/// Fails, naming the command that helps, when the standard library for `triple` is missing.
fn check_installed(triple: &str) -> Result<(), String> {
    let rustc = std::env::var_os("RUSTC").unwrap_or_else(|| "rustc".into());
    let out = Command::new(&rustc)
        .args(["--print", "target-libdir", "--target", triple])
        .output()
        .map_err(|e| format!("cannot run {}: {e}", rustc.to_string_lossy()))?;
    let dir = PathBuf::from(String::from_utf8_lossy(&out.stdout).trim());
    if out.status.success() && dir.is_dir() {
        Ok(())
    } else {
        Err(format!(
            "the Rust standard library for {triple} is not installed: run `rustup target add \
             {triple}` (scripts/env.sh does), or leave its platform out (--platforms)"
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::toml_strings;

    #[test]
    fn flags_are_quoted_as_toml_strings() {
        let flags = [
            r#"--remap-path-prefix=C:\a "b"=/cargo"#.to_owned(),
            "-C".to_owned(),
        ];
        assert_eq!(
            toml_strings(&flags),
            r#"["--remap-path-prefix=C:\\a \"b\"=/cargo", "-C"]"#
        );
    }
}
