//! The host's resource location (a `file:` URI, RFC 8089) as a path of the platform the FMU runs
//! on.
//!
//! FMI 2 passes `fmuResourceLocation` as a URI; FMI 3 passes `resourcePath` as a native path,
//! but some hosts hand FMI 3 a URI too, and a native absolute path never begins with `file:`, so
//! both versions send anything with that scheme through [`resource_path`]. The hosts' forms:
//!
//! | URI | Windows | POSIX |
//! |---|---|---|
//! | `file:///C:/Temp/fmu/resources/` (fmpy: `Path.as_uri()`) | `C:\Temp\fmu\resources\` | `/C:/Temp/fmu/resources/` |
//! | `file:/C:/Temp/x`, `file://localhost/C:/Temp/x`, `file:///C|/Temp/x` | `C:\Temp\x` | |
//! | `file://server/share/x/` (UNC), `file:////server/share/x/` | `\\server\share\x\` | refused: names a host |
//! | `file:///tmp/a%20b/`, `file:/tmp/x`, `file://localhost/tmp/x` | `\tmp\a b\` | `/tmp/a b/` |
//!
//! The conversion is one pure function of the URI and the target's path flavour, so that the
//! Windows form is unit-tested on Linux; [`resource_path`] fixes the flavour with `cfg`.

use std::path::PathBuf;

/// Which kind of path a URI becomes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PathFlavour {
    /// `\`-separated, drive letters (`C:\`) and UNC shares (`\\server\share\`).
    Windows,
    /// `/`-separated, one root, no hosts.
    Posix,
}

impl PathFlavour {
    /// The flavour of the platform this library is compiled for.
    pub const NATIVE: PathFlavour = if cfg!(windows) { PathFlavour::Windows } else { PathFlavour::Posix };
}

/// A `file:` URI as a path string of `flavour`, percent-escapes decoded. The error says what is
/// wrong with the URI (the caller names the argument it came in).
pub fn file_uri_to_path(uri: &str, flavour: PathFlavour) -> Result<String, String> {
    let rest = match uri.get(..5) {
        Some(scheme) if scheme.eq_ignore_ascii_case("file:") => &uri[5..],
        _ => {
            return Err(format!(
                "{uri:?} is not a file: URI (expected e.g. file:///C:/dir/resources/ or file:///dir/resources/)"
            ));
        }
    };
    if let Some(c) = rest.chars().find(|c| matches!(c, '?' | '#')) {
        return Err(format!("{uri:?} has a {c:?} (a query or fragment): a resource folder URI has neither"));
    }
    // Authority: `//host/path`; `////host/path` is the UNC form some Windows tools write.
    let (host, path) = if let Some(after) = rest.strip_prefix("////") {
        split_host(after)
    } else if let Some(after) = rest.strip_prefix("//") {
        split_host(after)
    } else {
        ("", rest)
    };
    let host = decode(host).map_err(|e| format!("{uri:?} {e}"))?;
    let host = if host.eq_ignore_ascii_case("localhost") { String::new() } else { host };
    let path = decode(path).map_err(|e| format!("{uri:?} {e}"))?;
    if path.is_empty() && host.is_empty() {
        return Err(format!("{uri:?} names no folder"));
    }
    match flavour {
        PathFlavour::Posix => {
            if !host.is_empty() {
                return Err(format!(
                    "{uri:?} names the host {host:?}: on this platform only local files (file:///dir/ or file://localhost/dir/) can be read"
                ));
            }
            if !path.starts_with('/') {
                return Err(format!("{uri:?} is a relative path: the resource location must be absolute"));
            }
            Ok(path)
        }
        PathFlavour::Windows => {
            let windows = path.replace('/', "\\");
            if !host.is_empty() {
                // UNC: \\server\share\...
                return Ok(format!("\\\\{host}{windows}"));
            }
            // `\C:\dir`, `\C|\dir` (the legacy form), or `C:\dir` (`file:C:/dir`): a drive.
            let drive = windows.strip_prefix('\\').unwrap_or(&windows);
            let b = drive.as_bytes();
            if b.len() >= 2 && b[0].is_ascii_alphabetic() && (b[1] == b':' || b[1] == b'|') {
                if b.len() > 2 && b[2] != b'\\' {
                    return Err(format!("{uri:?}: a drive letter is followed by a folder separator (C:/dir)"));
                }
                let root = if b.len() == 2 { "\\" } else { "" };
                return Ok(format!("{}:{}{root}", &drive[..1], &drive[2..]));
            }
            if !windows.starts_with('\\') {
                return Err(format!("{uri:?} is a relative path: the resource location must be absolute"));
            }
            // No drive: the root of the current drive, as Windows reads `\dir`.
            Ok(windows)
        }
    }
}

/// `host/path...` to (host, `/path...`).
fn split_host(after: &str) -> (&str, &str) {
    match after.find('/') {
        Some(i) => (&after[..i], &after[i..]),
        None => (after, ""),
    }
}

/// Percent-decode (RFC 3986 §2.1) to UTF-8.
fn decode(s: &str) -> Result<String, String> {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = bytes.get(i + 1..i + 3).and_then(|h| std::str::from_utf8(h).ok());
            let value =
                hex.filter(|h| h.bytes().all(|c| c.is_ascii_hexdigit())).and_then(|h| u8::from_str_radix(h, 16).ok());
            match value {
                Some(0) => return Err("has %00 (a NUL byte), which no path may contain".into()),
                Some(b) => out.push(b),
                None => {
                    let bad = String::from_utf8_lossy(&bytes[i..(i + 3).min(bytes.len())]).into_owned();
                    return Err(format!("has a bad percent escape {bad:?} (expected % and two hex digits)"));
                }
            }
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).map_err(|_| "decodes to bytes that are not UTF-8".into())
}

/// The resource folder of a host's location: a `file:` URI converted for this platform, or (FMI 3)
/// a native path as given. `argument` is the FMI argument's name, for the message.
pub fn resource_path(location: &str, argument: &str) -> Result<PathBuf, String> {
    let is_uri = location.get(..5).is_some_and(|s| s.eq_ignore_ascii_case("file:"));
    if argument == FMI2_ARGUMENT || is_uri {
        file_uri_to_path(location, PathFlavour::NATIVE).map(PathBuf::from).map_err(|e| format!("{argument} {e}"))
    } else if location.is_empty() {
        Err(format!("{argument} is empty: the FMU needs its resources/ folder"))
    } else {
        Ok(PathBuf::from(location))
    }
}

/// FMI 2's argument (always a URI); FMI 3's `resourcePath` is a native path.
pub const FMI2_ARGUMENT: &str = "fmuResourceLocation";
pub const FMI3_ARGUMENT: &str = "resourcePath";

#[cfg(test)]
mod tests {
    use super::PathFlavour::{Posix, Windows};
    use super::*;

    #[test]
    fn windows_drive_letters_in_every_host_spelling() {
        for uri in [
            "file:///C:/Temp/fmu/resources/",
            "file:/C:/Temp/fmu/resources/",
            "file://localhost/C:/Temp/fmu/resources/",
            "FILE://LocalHost/C:/Temp/fmu/resources/",
            "file:///C|/Temp/fmu/resources/",
            "file:///C%3A/Temp/fmu/resources/",
            "file:C:/Temp/fmu/resources/",
        ] {
            assert_eq!(file_uri_to_path(uri, Windows).unwrap(), r"C:\Temp\fmu\resources\", "{uri}");
        }
        assert_eq!(file_uri_to_path("file:///Z:/tmp/x/resources", Windows).unwrap(), r"Z:\tmp\x\resources");
        // A bare drive is its root.
        assert_eq!(file_uri_to_path("file:///D:", Windows).unwrap(), r"D:\");
        assert_eq!(file_uri_to_path("file:///D:/", Windows).unwrap(), r"D:\");
    }

    #[test]
    fn windows_percent_escapes_decode_to_utf8() {
        assert_eq!(
            file_uri_to_path("file:///C:/Program%20Files/L%C3%A4ger%23%25/resources/", Windows).unwrap(),
            r"C:\Program Files\Läger#%\resources\"
        );
        // Lower-case hex too.
        assert_eq!(file_uri_to_path("file:///C:/a%2fb", Windows).unwrap(), r"C:\a\b");
    }

    #[test]
    fn windows_unc_shares() {
        for uri in ["file://server/share/fmu/resources/", "file:////server/share/fmu/resources/"] {
            assert_eq!(file_uri_to_path(uri, Windows).unwrap(), r"\\server\share\fmu\resources\", "{uri}");
        }
        assert_eq!(file_uri_to_path("file://srv%2Dx/my%20share/", Windows).unwrap(), r"\\srv-x\my share\");
    }

    #[test]
    fn windows_without_a_drive_is_the_current_drive_root() {
        assert_eq!(file_uri_to_path("file:///tmp/fmu/resources/", Windows).unwrap(), r"\tmp\fmu\resources\");
    }

    #[test]
    fn posix_forms() {
        for uri in ["file:///tmp/fmu/resources/", "file:/tmp/fmu/resources/", "file://localhost/tmp/fmu/resources/"] {
            assert_eq!(file_uri_to_path(uri, Posix).unwrap(), "/tmp/fmu/resources/", "{uri}");
        }
        assert_eq!(file_uri_to_path("file:///tmp/a%20b/L%C3%A4ger/", Posix).unwrap(), "/tmp/a b/Läger/");
        // A drive letter is an ordinary folder name on POSIX (what the old function did too).
        assert_eq!(file_uri_to_path("file:///C:/x", Posix).unwrap(), "/C:/x");
    }

    #[test]
    fn bad_uris_are_refused_with_the_reason() {
        let err = |uri: &str, f| file_uri_to_path(uri, f).unwrap_err();
        assert!(err("/tmp/fmu/resources", Posix).contains("not a file: URI"));
        assert!(err("http://host/x", Windows).contains("not a file: URI"));
        assert!(err("file://server/share/", Posix).contains("names the host \"server\""));
        assert!(err("file:///tmp/%zz/", Posix).contains("bad percent escape \"%zz\""));
        assert!(err("file:///tmp/%4", Windows).contains("bad percent escape \"%4\""));
        assert!(err("file:///tmp/a%00b", Posix).contains("%00"));
        assert!(err("file:///tmp/%ff", Posix).contains("not UTF-8"));
        assert!(err("file:///tmp/x?y=1", Posix).contains("query or fragment"));
        assert!(err("file:relative/dir", Posix).contains("relative"));
        assert!(err("file:relative/dir", Windows).contains("relative"));
        assert!(err("file:///C:x", Windows).contains("drive letter"));
        assert!(err("file://", Posix).contains("names no folder"));
    }

    #[test]
    fn resource_path_names_the_argument_and_passes_native_fmi3_paths() {
        let e = resource_path("/tmp/x", FMI2_ARGUMENT).unwrap_err();
        assert!(e.starts_with("fmuResourceLocation \"/tmp/x\" is not a file: URI"), "{e}");
        assert_eq!(resource_path("/tmp/x/resources/", FMI3_ARGUMENT).unwrap(), PathBuf::from("/tmp/x/resources/"));
        assert_eq!(resource_path("file:///tmp/x%20y/", FMI3_ARGUMENT).unwrap(), PathBuf::from("/tmp/x y/"));
        assert!(resource_path("", FMI3_ARGUMENT).unwrap_err().starts_with("resourcePath is empty"));
        let e = resource_path("file:///a%zz", FMI3_ARGUMENT).unwrap_err();
        assert!(e.starts_with("resourcePath \"file:///a%zz\" has a bad percent escape"), "{e}");
    }
}
