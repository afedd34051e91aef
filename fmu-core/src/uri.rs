//! `resourceLocation` is a URI; hosts send `file:///abs/path`, `file:/abs/path` or
//! `file://localhost/abs/path`, percent-encoded. Anything else is reported, never a crash.

use std::path::PathBuf;

/// The local path of a `file:` URI.
pub fn file_uri_to_path(uri: &str) -> Result<PathBuf, String> {
    let rest = uri
        .strip_prefix("file:")
        .or_else(|| uri.strip_prefix("FILE:"))
        .ok_or_else(|| format!("\"{uri}\" is not a file: URI"))?;
    let path = if let Some(after) = rest.strip_prefix("//") {
        // An authority follows: empty or localhost, then the absolute path.
        let slash = after.find('/').unwrap_or(after.len());
        let host = &after[..slash];
        if !(host.is_empty() || host.eq_ignore_ascii_case("localhost")) {
            return Err(format!("\"{uri}\" names the remote host \"{host}\""));
        }
        &after[slash..]
    } else {
        rest
    };
    if !path.starts_with('/') {
        return Err(format!("\"{uri}\" has no absolute path"));
    }
    let decoded = percent_decode(path).ok_or_else(|| format!("\"{uri}\" has a bad percent-encoding"))?;
    Ok(PathBuf::from(decoded))
}

fn percent_decode(s: &str) -> Option<String> {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = s.get(i + 1..i + 3)?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn accepts_the_forms_hosts_send() {
        for uri in [
            "file:///tmp/a%20b/resources",
            "file:/tmp/a%20b/resources",
            "file://localhost/tmp/a%20b/resources",
        ] {
            assert_eq!(
                file_uri_to_path(uri),
                Ok(PathBuf::from("/tmp/a b/resources")),
                "{uri}"
            );
        }
    }

    #[test]
    fn refuses_odd_values_with_a_reason() {
        for uri in [
            "",
            "http://x/y",
            "file://server/share",
            "file:relative",
            "file:///bad%zz",
            "file:///%ff%fe",
            "file:///x%4",
        ] {
            assert!(file_uri_to_path(uri).is_err(), "{uri}");
        }
    }
}
