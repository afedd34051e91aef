//! The build of the export crates for the chosen platforms: one `cargo build --release` for all
//! their targets, each target linked by [`crate::link`], and each platform's library read back.

use std::path::{Path, PathBuf};
use std::process::Command;

use facts::Platform;

use crate::{darwin, link, zig, Target};

/// How the Linux library is linked.
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum Link {
    /// Through zig, against the glibc version of facts.toml.
    Zig,
    /// With the build machine's linker and glibc.
    Host,
}

/// What is built: the platforms, the idle variant or not, and how Linux links.
pub struct Build<'a> {
    pub platforms: &'a [&'static Platform],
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

    fn triples(&self) -> impl Iterator<Item = &'static str> + '_ {
        self.platforms.iter().flat_map(|p| p.targets).map(|t| t.triple)
    }

    /// Builds the export crates of `fmus` for every target.
    pub fn run(&self, root: &Path, fmus: &[Target]) -> Result<(), String> {
        for triple in self.triples() {
            check_installed(triple)?;
        }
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
        for t in fmus {
            cmd.args(["-p", t.package]);
        }
        if self.idle {
            let features: Vec<String> = fmus.iter().map(|t| format!("{}/idle", t.package)).collect();
            cmd.arg("--features").arg(features.join(","));
        }
        cmd.arg("--target-dir").arg(self.dir());
        let linkers = self.dir().join("packaging-link");
        // zig links Windows and Linux (unless the host's linker does), and its libSystem stub is
        // the macOS SDK: every target but a host-linked Linux one needs it.
        let host_linked = |triple: &str| triple.contains("-linux-") && self.link == Link::Host;
        let zigbuild = if self.triples().any(|t| !host_linked(t)) {
            Some(zig::find_zigbuild(root)?)
        } else {
            None
        };
        for triple in self.triples() {
            cmd.args(["--target", triple]);
            let darwin = triple.ends_with("-apple-darwin");
            let mut flags = remapped_paths();
            if darwin {
                flags.extend(["-C".into(), "linker-flavor=ld64.lld".into()]);
            }
            cmd.arg("--config")
                .arg(format!("target.{triple}.rustflags = {}", toml_strings(&flags)));
            if host_linked(triple) {
                continue;
            }
            let variable =
                |what: &str| format!("CARGO_TARGET_{}_{what}", triple.to_uppercase().replace('-', "_"));
            cmd.env(variable("LINKER"), link::linker_for(triple, &linkers)?);
        }
        if let Some(zigbuild) = &zigbuild {
            cmd.env(link::ZIGBUILD_ENV, zigbuild);
        }
        let darwin = self.triples().any(|t| t.ends_with("-apple-darwin"));
        if let Some(zigbuild) = zigbuild.as_ref().filter(|_| darwin) {
            let sdk = linkers.join("MacOSX.sdk");
            darwin::write_stub_sdk(zigbuild, &sdk)?;
            cmd.env("SDKROOT", &sdk);
            cmd.env(darwin::RUST_LLD_ENV, darwin::find_rust_lld()?);
        }
        let status = cmd
            .status()
            .map_err(|e| format!("cannot run {:?}: {e}", cmd.get_program()))?;
        if status.success() {
            Ok(())
        } else {
            Err(format!("the build failed ({status})"))
        }
    }

    /// The library of `fmu` for `platform`, as built: one file, or for macOS the universal
    /// library of its targets' files.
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

/// rustc's flags that write the folder of cargo's crate sources as `/cargo` in the libraries (in
/// the file names of panic locations): no path of the build machine goes into an FMU.
fn remapped_paths() -> Vec<String> {
    let home = std::env::var_os("CARGO_HOME")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cargo")));
    home.map(|h| vec![format!("--remap-path-prefix={}=/cargo", h.display())])
        .unwrap_or_default()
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
