//! The project's shared facts, read from the workspace's `facts.toml` at build time.
//!
//! Python reads the same file (`dualarm.facts`), so a fact changed there changes for both.

use std::path::PathBuf;

include!(concat!(env!("OUT_DIR"), "/facts.rs"));

/// One FMI version the FMUs are exported as (`[fmi.2]`, `[fmi.3]` of facts.toml): where its FMUs
/// are written and the platforms they carry a library for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Fmi {
    /// The major version, 2 or 3.
    pub major: u8,
    /// The folder of the FMU root (and of the idle root) that holds this version's FMUs.
    pub dir: &'static str,
    /// The platforms each of its FMUs carries a library for.
    pub platforms: &'static [Platform],
}

impl Fmi {
    /// The platform whose `binaries/` folder is `folder` (FMI 2.0: a platform name, FMI 3.0: a
    /// platform tuple).
    pub fn platform(&self, folder: &str) -> Option<&'static Platform> {
        self.platforms.iter().find(|p| p.folder == folder)
    }
}

/// The versions of facts.toml, FMI 2.0 first.
pub const VERSIONS: [Fmi; 2] = [FMI2, FMI3];

/// A platform the FMUs of one version carry a library for (`platforms` of `[fmi.N]`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Platform {
    /// The folder under `binaries/`, as the FMU's FMI version names it.
    pub folder: &'static str,
    /// The library's file extension.
    pub extension: &'static str,
    /// The Rust targets the library is built for (more than one: a universal library).
    pub targets: &'static [Target],
}

/// A Rust target a platform's library is built for (`[[targets]]` of facts.toml).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Target {
    /// The Rust target triple.
    pub triple: &'static str,
    /// The glibc version whose symbol versions the library is linked against (Linux).
    pub glibc: Option<&'static str>,
    /// The oldest macOS version the library loads on (macOS).
    pub macos: Option<&'static str>,
}

/// The FMI 2.0 `binaries/` folder of the platform this code is built for (where a library of the FMUs
/// loads into this process).
pub const THIS_FMI2_PLATFORM: &str = if cfg!(windows) {
    "win64"
} else if cfg!(target_os = "macos") {
    "darwin64"
} else {
    "linux64"
};

/// The FMI 3.0 `binaries/` folder (platform tuple) of the platform this code is built for.
pub const THIS_FMI3_PLATFORM: &str = if cfg!(target_arch = "aarch64") {
    if cfg!(windows) {
        "aarch64-windows"
    } else if cfg!(target_os = "macos") {
        "aarch64-darwin"
    } else {
        "aarch64-linux"
    }
} else if cfg!(windows) {
    "x86_64-windows"
} else if cfg!(target_os = "macos") {
    "x86_64-darwin"
} else {
    "x86_64-linux"
};

/// The target of `[[targets]]` whose triple is `triple`.
pub fn target(triple: &str) -> Option<&'static Target> {
    TARGETS.iter().find(|t| t.triple == triple)
}

/// The largest difference at which two times near `t` are the same instant, s.
pub fn same_instant_tolerance(t: f64) -> f64 {
    SAME_INSTANT * t.abs().max(1.0)
}

/// Whether `a` is at or after `b`, within [`same_instant_tolerance`] of `b`.
pub fn reached(a: f64, b: f64) -> bool {
    a >= b - same_instant_tolerance(b)
}

/// The FMU root, below which each version's FMUs are: `$DUALARM_FMU_DIR`, else `fmu/` in
/// cargo's target directory (`$CARGO_TARGET_DIR`, else this workspace's `target/`).
pub fn fmu_root() -> PathBuf {
    if let Some(dir) = std::env::var_os(FMU_DIR_ENV) {
        return PathBuf::from(dir);
    }
    target_dir().join(FMU_DIR)
}

/// The folder of the packaged FMUs of the version `fmi` and their SSP: its `dir` in
/// [`fmu_root`] (`target/fmu/fmi2/`, `target/fmu/fmi3/`).
pub fn fmu_dir(fmi: &Fmi) -> PathBuf {
    fmu_root().join(fmi.dir)
}

/// The root of the idle FMUs of the benchmarks: `$DUALARM_IDLE_FMU_DIR`, else `fmu-idle/` in
/// cargo's target directory.
pub fn fmu_idle_root() -> PathBuf {
    std::env::var_os(FMU_IDLE_DIR_ENV)
        .map(PathBuf::from)
        .unwrap_or_else(|| target_dir().join(FMU_IDLE_DIR))
}

/// The folder of the idle FMUs of the version `fmi`: its `dir` in [`fmu_idle_root`].
pub fn fmu_idle_dir(fmi: &Fmi) -> PathBuf {
    fmu_idle_root().join(fmi.dir)
}

/// Cargo's target directory: `$CARGO_TARGET_DIR`, else this workspace's `target/`.
pub fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| workspace_root().join("target"))
}

/// The workspace's root folder.
pub fn workspace_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tolerance_is_relative_above_one_second() {
        assert_eq!(same_instant_tolerance(0.5), SAME_INSTANT);
        assert_eq!(same_instant_tolerance(-4.0), 4.0 * SAME_INSTANT);
        assert!(reached(2.0 - 0.5 * SAME_INSTANT, 1.0 + 1.0));
        assert!(!reached(2.0 - 3.0 * SAME_INSTANT, 2.0));
    }

    #[test]
    fn every_platform_names_targets_of_the_target_table() {
        for platform in VERSIONS.iter().flat_map(|v| v.platforms) {
            for t in platform.targets {
                assert_eq!(target(t.triple), Some(t), "{}", platform.folder);
            }
        }
        // A Linux library is linked against a glibc of facts.toml, also the aarch64 one.
        assert!(FMI3
            .platform("aarch64-linux")
            .is_some_and(|p| p.targets[0].glibc.is_some()));
        assert!(FMI3.platform(THIS_FMI3_PLATFORM).is_some());
        assert!(FMI2.platform(THIS_FMI2_PLATFORM).is_some());
        assert_eq!(VERSIONS.map(|v| v.major), [2, 3]);
    }

    #[test]
    fn the_fmus_are_in_the_target_directory_unless_told_otherwise() {
        if std::env::var_os(FMU_DIR_ENV).is_none() {
            assert_eq!(fmu_dir(&FMI2), target_dir().join(FMU_DIR).join("fmi2"));
            assert_eq!(fmu_dir(&FMI3), target_dir().join(FMU_DIR).join("fmi3"));
        }
    }
}
