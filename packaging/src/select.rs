//! What one run packages: the FMI versions (2.0 and 3.0, each with its own table in facts.toml:
//! its platforms and its output folder) and, of each, the platforms chosen.
//!
//! A platform named with `--platforms` brings along every platform of the other version that is
//! built from the same Rust targets (`linux64` is also `x86_64-linux`; `darwin64` also
//! `x86_64-darwin` and `aarch64-darwin`), since its targets are built anyway; a version of which
//! no platform is chosen is not packaged in that run (`--platforms aarch64-linux` writes the
//! FMI 3.0 FMUs only).

use std::path::{Path, PathBuf};

use facts::Platform;

/// An FMI version the FMUs are packaged as.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Version {
    Fmi2,
    Fmi3,
}

impl Version {
    pub const ALL: [Version; 2] = [Version::Fmi2, Version::Fmi3];

    /// Its table in facts.toml (`[fmi.2]`, `[fmi.3]`).
    pub fn facts(self) -> &'static facts::Fmi {
        match self {
            Version::Fmi2 => &facts::FMI2,
            Version::Fmi3 => &facts::FMI3,
        }
    }

    /// Its platforms in facts.toml.
    pub fn platforms(self) -> &'static [Platform] {
        self.facts().platforms
    }

    /// Its `binaries/` folder of the machine this runs on.
    fn this_platform(self) -> &'static str {
        match self {
            Version::Fmi2 => facts::THIS_FMI2_PLATFORM,
            Version::Fmi3 => facts::THIS_FMI3_PLATFORM,
        }
    }

    /// Where its FMUs and SSP go in the output root `out`: the version's `dir` of facts.toml
    /// below it (`out/fmi2`, `out/fmi3`).
    pub fn folder(self, out: &Path) -> PathBuf {
        out.join(self.facts().dir)
    }

    pub fn name(self) -> &'static str {
        match self {
            Version::Fmi2 => "FMI 2.0",
            Version::Fmi3 => "FMI 3.0",
        }
    }
}

/// The chosen platforms of each version, in facts.toml's order.
pub struct Selection {
    chosen: Vec<(Version, &'static Platform)>,
}

impl Selection {
    /// Every platform of both versions.
    pub fn all() -> Self {
        let chosen = Version::ALL
            .iter()
            .flat_map(|&v| v.platforms().iter().map(move |p| (v, p)))
            .collect();
        Selection { chosen }
    }

    /// The platforms of a `--platforms` list (folder names of either version, comma-separated)
    /// and those built from the same targets.
    pub fn named(list: &str) -> Result<Self, String> {
        let names: Vec<&str> = list.split(',').map(str::trim).filter(|n| !n.is_empty()).collect();
        if names.is_empty() {
            return Err(format!("--platforms needs at least one of {}", known()));
        }
        Self::of(&names)
            .map_err(|name| format!("--platforms: unknown platform {name:?} (known: {})", known()))
    }

    /// The platforms of the machine this runs on, of both versions (what `--idle` builds).
    pub fn this_machine() -> Result<Self, String> {
        let names: Vec<&str> = Version::ALL.iter().map(|v| v.this_platform()).collect();
        let selection = Self::of(&names).unwrap_or(Selection { chosen: Vec::new() });
        if selection.chosen.is_empty() {
            return Err(format!(
                "--idle: no platform {} in facts.toml: name one with --platforms",
                names.join(" or ")
            ));
        }
        Ok(selection)
    }

    /// `names` and every platform whose targets are all among theirs; `Err` the first unknown
    /// name.
    fn of<'n>(names: &[&'n str]) -> Result<Self, &'n str> {
        let mut triples: Vec<&str> = Vec::new();
        for name in names {
            let platform = Version::ALL
                .iter()
                .find_map(|v| v.platforms().iter().find(|p| p.folder == *name))
                .ok_or(*name)?;
            triples.extend(platform.targets.iter().map(|t| t.triple));
        }
        let mut all = Self::all();
        all.chosen
            .retain(|(_, p)| p.targets.iter().all(|t| triples.contains(&t.triple)));
        Ok(all)
    }

    /// The chosen platforms of `version`.
    pub fn platforms(&self, version: Version) -> Vec<&'static Platform> {
        self.chosen
            .iter()
            .filter(|(v, _)| *v == version)
            .map(|(_, p)| *p)
            .collect()
    }

    /// Every Rust target of the chosen platforms, once each, in facts.toml's `[[targets]]` order.
    pub fn triples(&self) -> Vec<&'static str> {
        facts::TARGETS
            .iter()
            .map(|t| t.triple)
            .filter(|t| {
                self.chosen
                    .iter()
                    .any(|(_, p)| p.targets.iter().any(|pt| pt.triple == *t))
            })
            .collect()
    }
}

/// Every platform's folder name, for the messages.
pub fn known() -> String {
    Version::ALL
        .iter()
        .map(|v| {
            let folders: Vec<&str> = v.platforms().iter().map(|p| p.folder).collect();
            format!("{}: {}", v.name(), folders.join(", "))
        })
        .collect::<Vec<_>>()
        .join("; ")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn folders(s: &Selection, v: Version) -> Vec<&'static str> {
        s.platforms(v).iter().map(|p| p.folder).collect()
    }

    #[test]
    fn a_platform_brings_those_of_the_same_targets() {
        let s = Selection::named("linux64").unwrap();
        assert_eq!(folders(&s, Version::Fmi2), ["linux64"]);
        assert_eq!(folders(&s, Version::Fmi3), ["x86_64-linux"]);
        let s = Selection::named("darwin64").unwrap();
        assert_eq!(folders(&s, Version::Fmi3), ["x86_64-darwin", "aarch64-darwin"]);
        assert_eq!(s.triples(), ["x86_64-apple-darwin", "aarch64-apple-darwin"]);
        // One of darwin64's two targets does not make a darwin64 library.
        let s = Selection::named("x86_64-darwin, aarch64-linux").unwrap();
        assert!(folders(&s, Version::Fmi2).is_empty());
        assert_eq!(folders(&s, Version::Fmi3), ["aarch64-linux", "x86_64-darwin"]);
    }

    #[test]
    fn unknown_or_no_platforms_are_refused() {
        let e = Selection::named("linux64,amiga").err().unwrap();
        assert!(e.contains("\"amiga\"") && e.contains("aarch64-linux"), "{e}");
        assert!(Selection::named(" , ").is_err());
    }

    #[test]
    fn all_builds_every_target_once() {
        let s = Selection::all();
        assert_eq!(s.triples().len(), facts::TARGETS.len());
        assert_eq!(s.platforms(Version::Fmi3).len(), facts::FMI3.platforms.len());
    }

    #[test]
    fn each_version_has_its_folder_below_the_root() {
        let out = Path::new("out");
        assert_eq!(Version::Fmi2.folder(out), out.join("fmi2"));
        assert_eq!(Version::Fmi3.folder(out), out.join("fmi3"));
    }
}
