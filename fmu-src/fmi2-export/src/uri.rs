//! `fmuResourceLocation` to a path.

use std::path::PathBuf;

/// Decodes a resource location: `file:/p`, `file:///p`, `file://localhost/p`,
/// with `%XX` escapes; a plain absolute path is taken as it is. Other schemes
/// and remote hosts are refused.
pub fn resource_path(location: &str) -> Result<PathBuf, String> {
    let rest = if let Some(r) = strip_prefix_ignore_case(location, "file:") {
        if let Some(r) = r.strip_prefix("//") {
            // authority: empty or localhost
            let slash = r.find('/').unwrap_or(r.len());
            let host = &r[..slash];
            if !(host.is_empty() || host.eq_ignore_ascii_case("localhost")) {
                return Err(format!(
                    "resource location `{location}` names a remote host `{host}`"
                ));
            }
            &r[slash..]
        } else {
            r
        }
    } else if location.starts_with('/') {
        return Ok(PathBuf::from(location));
    } else {
        return Err(format!("resource location `{location}` is not a file URI"));
    };
    let decoded = percent_decode(rest)
        .ok_or_else(|| format!("resource location `{location}` has a bad %-escape"))?;
    if !decoded.starts_with('/') {
        return Err(format!(
            "resource location `{location}` is not an absolute path"
        ));
    }
    Ok(PathBuf::from(decoded))
}

fn strip_prefix_ignore_case<'a>(s: &'a str, prefix: &str) -> Option<&'a str> {
    (s.len() >= prefix.len() && s[..prefix.len()].eq_ignore_ascii_case(prefix))
        .then(|| &s[prefix.len()..])
}

fn percent_decode(s: &str) -> Option<String> {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' {
            let hex = std::str::from_utf8(b.get(i + 1..i + 3)?).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn forms_of_file_uris() {
        for (uri, path) in [
            ("file:///tmp/a%20b/resources", "/tmp/a b/resources"),
            ("file:/tmp/x/resources/", "/tmp/x/resources/"),
            ("file://localhost/tmp/y", "/tmp/y"),
            ("FILE:///tmp/%C3%A4", "/tmp/ä"),
            ("/plain/path", "/plain/path"),
        ] {
            assert_eq!(resource_path(uri).unwrap(), PathBuf::from(path), "{uri}");
        }
        assert!(resource_path("http://x/y").is_err());
        assert!(resource_path("file://server/share")
            .unwrap_err()
            .contains("remote host"));
        assert!(resource_path("file:///a%zz")
            .unwrap_err()
            .contains("%-escape"));
        assert!(resource_path("file:relative").is_err());
    }
}
