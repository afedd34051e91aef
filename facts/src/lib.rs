//! The project's shared facts, read from the workspace's `facts.toml` at build time.
//!
//! Python reads the same file (`dualarm.facts`), so a fact changed there changes for both.

use std::path::PathBuf;

include!(concat!(env!("OUT_DIR"), "/facts.rs"));

/// A platform the FMUs carry a library for (`[[platforms]]`, `[[fmi3_platforms]]` of facts.toml).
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

/// The `binaries/` folder of the platform this code is built for (where a library of the FMUs
/// loads into this process).
pub const THIS_PLATFORM: &str = if cfg!(windows) {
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

/// The FMI 2.0 platform whose `binaries/` folder is `folder`.
pub fn platform(folder: &str) -> Option<&'static Platform> {
    PLATFORMS.iter().find(|p| p.folder == folder)
}

/// The FMI 3.0 platform whose `binaries/` folder (platform tuple) is `folder`.
pub fn fmi3_platform(folder: &str) -> Option<&'static Platform> {
    FMI3_PLATFORMS.iter().find(|p| p.folder == folder)
}

/// The largest difference at which two times near `t` are the same instant, s.
pub fn same_instant_tolerance(t: f64) -> f64 {
    SAME_INSTANT * t.abs().max(1.0)
}

/// Whether `a` is at or after `b`, within [`same_instant_tolerance`] of `b`.
pub fn reached(a: f64, b: f64) -> bool {
    a >= b - same_instant_tolerance(b)
}

/// The folder of the packaged FMUs: `$DUALARM_FMU_DIR`, else `fmu/` in cargo's target directory
/// (`$CARGO_TARGET_DIR`, else this workspace's `target/`).
pub fn fmu_dir() -> PathBuf {
    if let Some(dir) = std::env::var_os(FMU_DIR_ENV) {
        return PathBuf::from(dir);
    }
    target_dir().join(FMU_DIR)
}

/// The folder of the packaged FMI 3.0 FMUs and their SSP: `fmi3/` in [`fmu_dir`].
pub fn fmi3_fmu_dir() -> PathBuf {
    fmu_dir().join(FMI3_DIR)
}

/// The folder of the idle FMUs of the benchmarks: `$DUALARM_IDLE_FMU_DIR`, else `fmu-idle/` in
/// cargo's target directory.
pub fn fmu_idle_dir() -> PathBuf {
    std::env::var_os(FMU_IDLE_DIR_ENV)
        .map(PathBuf::from)
        .unwrap_or_else(|| target_dir().join(FMU_IDLE_DIR))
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
        for platform in PLATFORMS.iter().chain(FMI3_PLATFORMS) {
            for t in platform.targets {
                assert_eq!(target(t.triple), Some(t), "{}", platform.folder);
            }
        }
        // A Linux library is linked against a glibc of facts.toml, also the aarch64 one.
        assert!(fmi3_platform("aarch64-linux").is_some_and(|p| p.targets[0].glibc.is_some()));
        assert!(fmi3_platform(THIS_FMI3_PLATFORM).is_some());
    }

    #[test]
    fn the_fmus_are_in_the_target_directory_unless_told_otherwise() {
        if std::env::var_os(FMU_DIR_ENV).is_none() {
            assert_eq!(fmu_dir(), target_dir().join(FMU_DIR));
        }
    }
}
