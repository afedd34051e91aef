//! Unpacking a `.fmu` into a private temporary directory, reading one of its files, and the
//! `file:` URI of a path.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// A directory removed with everything in it when dropped.
#[derive(Debug)]
pub(crate) struct TempDir(PathBuf);

impl TempDir {
    /// A new empty directory under the system's temporary directory.
    pub(crate) fn new(prefix: &str) -> Result<TempDir, String> {
        static COUNTER: AtomicU64 = AtomicU64::new(0);
        let base = std::env::temp_dir();
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.subsec_nanos());
        for _ in 0..100 {
            let n = COUNTER.fetch_add(1, Ordering::Relaxed);
            let dir = base.join(format!("{prefix}-{}-{nanos:x}-{n}", std::process::id()));
            match std::fs::create_dir(&dir) {
                Ok(()) => return Ok(TempDir(dir)),
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
                Err(e) => return Err(format!("cannot create {}: {e}", dir.display())),
            }
        }
        Err(format!(
            "cannot create a temporary directory in {}",
            base.display()
        ))
    }

    pub(crate) fn path(&self) -> &Path {
        &self.0
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Extracts the archive `fmu` into `dir`. The zip crate refuses entries that would land outside
/// `dir` (absolute paths, `..`).
pub(crate) fn extract(fmu: &Path, dir: &Path) -> Result<(), String> {
    let file = std::fs::File::open(fmu).map_err(|e| format!("cannot open {}: {e}", fmu.display()))?;
    let mut zip = zip::ZipArchive::new(std::io::BufReader::new(file))
        .map_err(|e| format!("{} is not a zip archive: {e}", fmu.display()))?;
    zip.extract(dir)
        .map_err(|e| format!("cannot extract {}: {e}", fmu.display()))
}

/// The text of the file `name` of the archive `fmu`, without unpacking the rest.
pub(crate) fn read_text(fmu: &Path, name: &str) -> Result<String, String> {
    let file = std::fs::File::open(fmu).map_err(|e| format!("cannot open {}: {e}", fmu.display()))?;
    let mut zip = zip::ZipArchive::new(std::io::BufReader::new(file))
        .map_err(|e| format!("{} is not a zip archive: {e}", fmu.display()))?;
    let mut entry = zip
        .by_name(name)
        .map_err(|e| format!("{} has no {name}: {e}", fmu.display()))?;
    let mut text = String::new();
    std::io::Read::read_to_string(&mut entry, &mut text)
        .map_err(|e| format!("cannot read {name} of {}: {e}", fmu.display()))?;
    Ok(text)
}

/// `file:///...` for an absolute path, percent-encoding everything but unreserved characters and
/// `/`, with a trailing `/` as fmpy passes resourceLocation. A Windows path `C:\a\b` becomes
/// `file:///C:/a/b/` (RFC 8089, appendix E.2).
pub(crate) fn file_uri(path: &Path) -> String {
    let mut uri = String::from("file://");
    let mut text = path.to_string_lossy().into_owned();
    if cfg!(windows) {
        text = text.strip_prefix(r"\\?\").unwrap_or(&text).replace('\\', "/");
        if !text.starts_with('/') {
            text.insert(0, '/');
        }
    }
    for b in text.bytes() {
        if b.is_ascii_alphanumeric() || b"/-._~".contains(&b) || (cfg!(windows) && b == b':') {
            uri.push(b as char);
        } else {
            uri.push_str(&format!("%{b:02X}"));
        }
    }
    if !uri.ends_with('/') {
        uri.push('/');
    }
    uri
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uris_are_percent_encoded() {
        assert_eq!(file_uri(Path::new("/a b/c%d")), "file:///a%20b/c%25d/");
    }

    #[test]
    fn temporary_directories_are_removed() {
        let t = TempDir::new("fmu-host-test").unwrap();
        let p = t.path().to_path_buf();
        std::fs::write(p.join("f"), "x").unwrap();
        drop(t);
        assert!(!p.exists());
    }
}
