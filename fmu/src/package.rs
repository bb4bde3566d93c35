//! Writing an .fmu archive: modelDescription.xml, a binary under each platform's folder, the
//! bearing file and setup under resources/, documentation/index.html. A store-only zip (FMI allows
//! store or deflate) written with the `zip` crate, with fixed timestamps so the same inputs give
//! the same archive.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::description::{MODEL_IDENTIFIER, documentation, model_description};
use crate::model::Model;
use crate::setup::{BEARING_FILE, SETUP_FILE, guid, setup_for};
use crate::table_stamp;
use crate::variables::{Coupling, Version};

/// A platform an archive can hold a binary for. The names are those of `--platforms`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Platform {
    #[serde(rename = "linux64")]
    Linux64,
    #[serde(rename = "win64")]
    Win64,
    #[serde(rename = "aarch64-linux")]
    Aarch64Linux,
    #[serde(rename = "darwin64")]
    Darwin64,
    #[serde(rename = "aarch64-darwin")]
    Aarch64Darwin,
}

/// How a shared library file says which processor and system it is for.
#[derive(Debug, PartialEq, Eq)]
enum Format {
    Elf(u16),
    Pe(u16),
    MachO(u32),
}

const ELF_X86_64: u16 = 62;
const ELF_AARCH64: u16 = 183;
const PE_AMD64: u16 = 0x8664;
const MACHO_X86_64: u32 = 0x0100_0007;
const MACHO_ARM64: u32 = 0x0100_000c;

impl Platform {
    pub const ALL: [Platform; 5] =
        [Platform::Linux64, Platform::Win64, Platform::Aarch64Linux, Platform::Darwin64, Platform::Aarch64Darwin];

    /// Its name in `--platforms`.
    pub fn name(self) -> &'static str {
        match self {
            Platform::Linux64 => "linux64",
            Platform::Win64 => "win64",
            Platform::Aarch64Linux => "aarch64-linux",
            Platform::Darwin64 => "darwin64",
            Platform::Aarch64Darwin => "aarch64-darwin",
        }
    }

    /// A `--platforms` name, or an FMI 3 folder name (`x86_64-linux`, `x86_64-windows`, ...).
    pub fn parse(name: &str) -> Option<Platform> {
        Platform::ALL.into_iter().find(|p| p.name() == name || p.fmi3_folder() == name)
    }

    /// The platform this library is compiled for.
    pub fn host() -> Option<Platform> {
        match (std::env::consts::OS, std::env::consts::ARCH) {
            ("linux", "x86_64") => Some(Platform::Linux64),
            ("windows", "x86_64") => Some(Platform::Win64),
            ("linux", "aarch64") => Some(Platform::Aarch64Linux),
            ("macos", "x86_64") => Some(Platform::Darwin64),
            ("macos", "aarch64") => Some(Platform::Aarch64Darwin),
            _ => None,
        }
    }

    fn fmi3_folder(self) -> &'static str {
        match self {
            Platform::Linux64 => "x86_64-linux",
            Platform::Win64 => "x86_64-windows",
            Platform::Aarch64Linux => "aarch64-linux",
            Platform::Darwin64 => "x86_64-darwin",
            Platform::Aarch64Darwin => "aarch64-darwin",
        }
    }

    /// The folder under `binaries/` (FMI 2.0 §2.3, FMI 3.0 §2.5.1.1). FMI 2.0 knows
    /// win32/win64, linux32/linux64 and darwin32/darwin64 only: no ARM.
    pub fn folder(self, version: Version) -> Result<&'static str, String> {
        match (version, self) {
            (Version::Fmi2, Platform::Linux64) => Ok("linux64"),
            (Version::Fmi2, Platform::Win64) => Ok("win64"),
            (Version::Fmi2, Platform::Darwin64) => Ok("darwin64"),
            (Version::Fmi2, p) => Err(format!(
                "FMI 2.0 defines no binary folder for {} (its platforms are win32, win64, linux32, linux64, \
                 darwin32 and darwin64, none of them ARM): package it as FMI 3 (--fmi-version 3)",
                p.name()
            )),
            (Version::Fmi3, p) => Ok(p.fmi3_folder()),
        }
    }

    /// The file extension of its shared libraries.
    pub fn extension(self) -> &'static str {
        match self {
            Platform::Linux64 | Platform::Aarch64Linux => "so",
            Platform::Win64 => "dll",
            Platform::Darwin64 | Platform::Aarch64Darwin => "dylib",
        }
    }

    /// The Rust target `fmu/cross.sh` builds it with.
    pub fn rust_target(self) -> &'static str {
        match self {
            Platform::Linux64 => "x86_64-unknown-linux-gnu",
            Platform::Win64 => "x86_64-pc-windows-gnu",
            Platform::Aarch64Linux => "aarch64-unknown-linux-gnu",
            Platform::Darwin64 => "x86_64-apple-darwin",
            Platform::Aarch64Darwin => "aarch64-apple-darwin",
        }
    }

    /// The name cargo gives the tiltpad-fmu library on it.
    pub fn built_library_name(self) -> &'static str {
        match self {
            Platform::Win64 => "tiltpad_fmu.dll",
            p => match p.extension() {
                "so" => "libtiltpad_fmu.so",
                _ => "libtiltpad_fmu.dylib",
            },
        }
    }

    fn expected_format(self) -> Format {
        match self {
            Platform::Linux64 => Format::Elf(ELF_X86_64),
            Platform::Aarch64Linux => Format::Elf(ELF_AARCH64),
            Platform::Win64 => Format::Pe(PE_AMD64),
            Platform::Darwin64 => Format::MachO(MACHO_X86_64),
            Platform::Aarch64Darwin => Format::MachO(MACHO_ARM64),
        }
    }
}

/// The format and machine a library file's header declares (ELF e_machine, PE COFF Machine,
/// Mach-O cputype), or None when the bytes are none of these.
fn format_of(bytes: &[u8]) -> Option<Format> {
    let u16_at = |i: usize| bytes.get(i..i + 2).map(|b| u16::from_le_bytes([b[0], b[1]]));
    let u32_at = |i: usize| bytes.get(i..i + 4).map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]));
    if bytes.starts_with(b"\x7fELF") {
        // Little-endian (EI_DATA = 1) is all these platforms use.
        return (bytes.get(5) == Some(&1)).then(|| u16_at(18)).flatten().map(Format::Elf);
    }
    if bytes.starts_with(b"MZ") {
        let pe = u32_at(0x3c)? as usize;
        return (bytes.get(pe..pe + 4) == Some(b"PE\0\0")).then(|| u16_at(pe + 4)).flatten().map(Format::Pe);
    }
    if u32_at(0) == Some(0xfeed_facf) {
        return u32_at(4).map(Format::MachO);
    }
    None
}

/// Check that `bytes` are a shared library for `platform` built from this library's variable
/// table (its [`table_stamp`]); `what` names the file in the message.
pub fn check_library(platform: Platform, bytes: &[u8], what: &str) -> Result<(), String> {
    let name = platform.name();
    match format_of(bytes) {
        Some(f) if f == platform.expected_format() => {}
        Some(f) => return Err(format!("{what} is not a {name} library (its header says {f:?})")),
        None => return Err(format!("{what} is not a shared library (no ELF, PE or Mach-O header)")),
    }
    let own = table_stamp::own();
    match table_stamp::find_in(bytes).as_slice() {
        [h] if *h == own => Ok(()),
        [] => Err(format!(
            "{what} has no variable-table stamp: it is not a tiltpad FMU library, or one built before \
             the stamp existed (rebuild it: fmu/cross.sh {name})"
        )),
        found => Err(format!(
            "{what} was built from a different variable table (stamp {}; the packaging library's is {own}): \
             rebuild it from this source tree (fmu/cross.sh {name})",
            found.join(", ")
        )),
    }
}

/// Build the archive's entries (name, bytes) for a bearing file, one binary per platform.
pub fn entries(
    config_text: &str,
    coupling: Coupling,
    version: Version,
    libraries: &[(Platform, Vec<u8>)],
) -> Result<Vec<(String, Vec<u8>)>, String> {
    let setup = setup_for(config_text, coupling, version)?;
    let id = guid(&setup, config_text);
    let cfg = tiltpad::config::BearingConfig::from_json(config_text).map_err(|e| e.to_string())?;
    let name = cfg.name.clone().unwrap_or_else(|| "bearing".into());
    // The description is made from the model as the binary's instances expose it.
    let model = Model::new(setup.clone(), cfg);
    let mut files = vec![("modelDescription.xml".to_string(), model_description(&model, &id, &name).into_bytes())];
    for (platform, library) in libraries {
        let folder = platform.folder(version)?;
        files.push((format!("binaries/{folder}/{MODEL_IDENTIFIER}.{}", platform.extension()), library.clone()));
    }
    files.extend([
        (format!("resources/{BEARING_FILE}"), config_text.as_bytes().to_vec()),
        (format!("resources/{SETUP_FILE}"), serde_json::to_vec_pretty(&setup).expect("serialisable")),
        ("documentation/index.html".into(), documentation(&model, &id, &name).into_bytes()),
    ]);
    Ok(files)
}

/// Why an archive was not written: the bearing file (code 2), the output (3), a platform's
/// library (4).
pub const BAD_CONFIG: i32 = 2;
pub const BAD_OUTPUT: i32 = 3;
pub const BAD_LIBRARY: i32 = 4;

/// Write the FMU for `config` to `out` with one library per platform. Every library is checked
/// ([`check_library`]) before anything is written. Returns the GUID, or the failure's code
/// ([`BAD_CONFIG`], [`BAD_OUTPUT`], [`BAD_LIBRARY`]) and message.
pub fn write_fmu(
    config: &Path,
    coupling: Coupling,
    version: Version,
    out: &Path,
    libraries: &[(Platform, PathBuf)],
) -> Result<String, (i32, String)> {
    let bad = |e: String| (BAD_CONFIG, e);
    let bad_library = |e: String| (BAD_LIBRARY, e);
    let text = std::fs::read_to_string(config).map_err(|e| bad(format!("cannot read {}: {e}", config.display())))?;
    if libraries.is_empty() {
        return Err(bad_library("no platform's library was given".into()));
    }
    let mut binaries = Vec::with_capacity(libraries.len());
    for (i, (platform, path)) in libraries.iter().enumerate() {
        if libraries[..i].iter().any(|(p, _)| p == platform) {
            return Err(bad_library(format!("the platform {} is given twice", platform.name())));
        }
        platform.folder(version).map_err(bad_library)?;
        let what = format!("the {} library {}", platform.name(), path.display());
        let bytes = std::fs::read(path).map_err(|e| bad_library(format!("cannot read {what}: {e}")))?;
        check_library(*platform, &bytes, &what).map_err(bad_library)?;
        binaries.push((*platform, bytes));
    }
    let files = entries(&text, coupling, version, &binaries).map_err(bad)?;
    let setup = setup_for(&text, coupling, version).map_err(bad)?;
    let id = guid(&setup, &text);
    let archive = zip_store(&files).map_err(|e| (BAD_OUTPUT, e))?;
    std::fs::write(out, archive).map_err(|e| (BAD_OUTPUT, format!("cannot write {}: {e}", out.display())))?;
    Ok(id)
}

/// A zip archive of stored (uncompressed) entries, in the given order, with every timestamp at
/// 1980-01-01 00:00 (the zip epoch) and mode 0644: the same entries give the same bytes.
pub fn zip_store(files: &[(String, Vec<u8>)]) -> Result<Vec<u8>, String> {
    use std::io::Write;
    use zip::write::SimpleFileOptions;
    let options = SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Stored)
        .last_modified_time(zip::DateTime::default())
        .unix_permissions(0o644);
    let mut zip = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    for (name, data) in files {
        zip.start_file(name.as_str(), options).map_err(|e| format!("zip entry {name}: {e}"))?;
        zip.write_all(data).map_err(|e| format!("zip entry {name}: {e}"))?;
    }
    Ok(zip.finish().map_err(|e| format!("zip: {e}"))?.into_inner())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn archives_are_byte_identical_and_readable() {
        let files = vec![("a/b.txt".to_string(), b"hello".to_vec()), ("c.bin".to_string(), vec![0u8, 1, 2, 255])];
        let a = zip_store(&files).unwrap();
        assert_eq!(a, zip_store(&files).unwrap());
        let mut z = zip::ZipArchive::new(std::io::Cursor::new(a)).unwrap();
        assert_eq!(z.len(), 2);
        let mut text = String::new();
        std::io::Read::read_to_string(&mut z.by_name("a/b.txt").unwrap(), &mut text).unwrap();
        assert_eq!(text, "hello");
        let e = z.by_name("c.bin").unwrap();
        assert_eq!(e.compression(), zip::CompressionMethod::Stored);
        assert_eq!(e.last_modified(), Some(zip::DateTime::default()));
    }

    #[test]
    fn platform_folders_and_the_fmi2_arm_refusal() {
        let folders = |v| Platform::ALL.map(|p| p.folder(v).unwrap_or("-"));
        assert_eq!(folders(Version::Fmi2), ["linux64", "win64", "-", "darwin64", "-"]);
        assert_eq!(
            folders(Version::Fmi3),
            ["x86_64-linux", "x86_64-windows", "aarch64-linux", "x86_64-darwin", "aarch64-darwin"]
        );
        let e = Platform::Aarch64Linux.folder(Version::Fmi2).unwrap_err();
        assert!(
            e.contains("FMI 2.0 defines no binary folder for aarch64-linux") && e.contains("--fmi-version 3"),
            "{e}"
        );
        assert_eq!(Platform::parse("x86_64-windows"), Some(Platform::Win64));
        assert_eq!(Platform::parse("win64"), Some(Platform::Win64));
        assert_eq!(Platform::parse("win32"), None);
        assert_eq!(Platform::host(), Some(Platform::Linux64), "these tests run on linux64");
    }

    /// A minimal header of each format, with a stamp after it.
    fn fake(header: &[u8], stamp: &str) -> Vec<u8> {
        let mut b = header.to_vec();
        b.resize(0x100, 0);
        b.extend_from_slice(table_stamp::MARKER);
        b.extend_from_slice(stamp.as_bytes());
        b.push(b';');
        b
    }

    fn elf(machine: u16) -> Vec<u8> {
        let mut h = b"\x7fELF\x02\x01\x01".to_vec();
        h.resize(18, 0);
        h.extend_from_slice(&machine.to_le_bytes());
        h
    }

    fn pe(machine: u16) -> Vec<u8> {
        let mut h = b"MZ".to_vec();
        h.resize(0x3c, 0);
        h.extend_from_slice(&0x80u32.to_le_bytes());
        h.resize(0x80, 0);
        h.extend_from_slice(b"PE\0\0");
        h.extend_from_slice(&machine.to_le_bytes());
        h
    }

    #[test]
    fn libraries_are_checked_for_their_machine_and_their_table_stamp() {
        let own = table_stamp::own();
        assert_eq!(check_library(Platform::Linux64, &fake(&elf(ELF_X86_64), &own), "lib"), Ok(()));
        assert_eq!(check_library(Platform::Aarch64Linux, &fake(&elf(ELF_AARCH64), &own), "lib"), Ok(()));
        assert_eq!(check_library(Platform::Win64, &fake(&pe(PE_AMD64), &own), "lib"), Ok(()));
        let e = check_library(Platform::Win64, &fake(&elf(ELF_X86_64), &own), "the win64 library x.so").unwrap_err();
        assert_eq!(e, "the win64 library x.so is not a win64 library (its header says Elf(62))");
        let e = check_library(Platform::Aarch64Linux, &fake(&elf(ELF_X86_64), &own), "lib").unwrap_err();
        assert!(e.contains("not a aarch64-linux library"), "{e}");
        assert!(check_library(Platform::Linux64, b"hello", "lib").unwrap_err().contains("not a shared library"));
        let stale = "0123456789abcdef";
        let e = check_library(Platform::Win64, &fake(&pe(PE_AMD64), stale), "lib").unwrap_err();
        assert!(e.contains("different variable table (stamp 0123456789abcdef") && e.contains(&own), "{e}");
        let mut none = pe(PE_AMD64);
        none.resize(4096, 0);
        assert!(check_library(Platform::Win64, &none, "lib").unwrap_err().contains("has no variable-table stamp"));
    }

    #[test]
    fn the_built_library_carries_this_sources_stamp() {
        // The test binary links this crate, so its own file holds the stamp too.
        let exe = std::fs::read(std::env::current_exe().unwrap()).unwrap();
        assert_eq!(table_stamp::find_in(&exe), vec![table_stamp::own()]);
    }
}
