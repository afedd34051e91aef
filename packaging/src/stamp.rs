//! What an FMU says about the build that made it: the project version and the git commit, in
//! the modelDescription's `version` and `generationTool` (a tree with uncommitted changes says
//! so), so that a user can tell which sources a downloaded FMU came from.
//!
//! The stamp changes the two attributes of the typed description only, after its GUID or
//! instantiation token was computed: the token stays the one the library checks.

use std::path::Path;
use std::process::Command;

/// The project version and the commit of the sources an FMU is built from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Stamp {
    /// The workspace version (Cargo.toml).
    pub version: &'static str,
    /// `git rev-parse HEAD`, or `None` outside a git checkout.
    pub commit: Option<String>,
    /// Whether `git status --porcelain` shows changes (tracked or untracked files).
    pub dirty: bool,
    /// The commit's committer time in seconds since 1970 (`git log -1 --format=%ct`): the date of
    /// the sources, the same in every clone, which dates what the release writes (the SBOMs).
    pub time: Option<u64>,
}

impl Stamp {
    /// The stamp of the checkout at `root`.
    pub fn of(root: &Path) -> Stamp {
        let git = |args: &[&str]| {
            Command::new("git")
                .current_dir(root)
                .args(args)
                .output()
                .ok()
                .filter(|o| o.status.success())
                .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_owned())
        };
        let commit = git(&["rev-parse", "HEAD"]);
        let dirty = commit.is_some() && git(&["status", "--porcelain"]).is_some_and(|s| !s.is_empty());
        let time = git(&["log", "-1", "--format=%ct"]).and_then(|t| t.parse().ok());
        Stamp {
            version: env!("CARGO_PKG_VERSION"),
            commit,
            dirty,
            time,
        }
    }

    /// The modelDescription's `version`: the project version with the short commit as semver
    /// build metadata, say `0.1.0+g1234abcd5678` or `0.1.0+g1234abcd5678.dirty`.
    pub fn model_version(&self) -> String {
        match &self.commit {
            Some(c) => {
                let short: String = c.chars().take(12).collect();
                let dirty = if self.dirty { ".dirty" } else { "" };
                format!("{}+g{short}{dirty}", self.version)
            }
            None => format!("{}+unknown-commit", self.version),
        }
    }

    /// `generationTool`: the layer that wrote the description and the full commit.
    pub fn generation_tool(&self, layer: &str) -> String {
        match &self.commit {
            Some(c) if self.dirty => format!("{layer}, commit {c} with uncommitted changes"),
            Some(c) => format!("{layer}, commit {c}"),
            None => format!("{layer}, not built from a git checkout"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Stamp;

    #[test]
    fn a_changed_tree_says_so() {
        let commit = "0123456789abcdef0123456789abcdef01234567".to_owned();
        let clean = Stamp {
            version: "1.2.3",
            commit: Some(commit.clone()),
            dirty: false,
            time: Some(0),
        };
        let dirty = Stamp {
            dirty: true,
            ..clean.clone()
        };
        assert_eq!(clean.model_version(), "1.2.3+g0123456789ab");
        assert_eq!(dirty.model_version(), "1.2.3+g0123456789ab.dirty");
        assert_eq!(clean.generation_tool("t"), format!("t, commit {commit}"));
        assert!(dirty.generation_tool("t").ends_with("with uncommitted changes"));
    }
}
