//! `tiltpad fmu CONFIG --coupling journal|bearing --fmi-version 2|3 --out NAME.fmu
//! [--platforms linux64,win64,aarch64-linux]`
//!
//! The FMU's binary is the `tiltpad-fmu` cdylib. This command finds (or builds) it, loads it and
//! asks it to write the archive (`tiltpad_fmu_package`), so that modelDescription.xml always comes
//! from the same variable table as the getters and setters of the binary packed with it. The other
//! platforms' libraries (built by `fmu/cross.sh`) cannot be loaded here: the host library checks
//! each one's embedded variable-table stamp against its own before packing it.

use std::ffi::{CString, c_char, c_int};
use std::path::{Path, PathBuf};
use std::process::Command;

use super::Failure;
use tiltpad::error::InputError;

#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum CouplingChoice {
    /// The FMU integrates the journal and the pads (inputs: speed, external force).
    Journal,
    /// A bearing element: the host gives the journal motion, the FMU returns the bearing force.
    Bearing,
}

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Bearing definition (JSON) with an operating point (the FMU's start values).
    pub config: PathBuf,
    #[arg(long, value_enum)]
    pub coupling: CouplingChoice,
    /// FMI version: 2 or 3.
    #[arg(long, value_parser = clap::value_parser!(u8).range(2..=3))]
    pub fmi_version: u8,
    /// The archive to write.
    #[arg(long)]
    pub out: PathBuf,
    /// The FMU library (libtiltpad_fmu.so); default: built from this source tree, or found
    /// next to this executable.
    #[arg(long)]
    pub library: Option<PathBuf>,
    /// The platforms whose binaries the archive holds, comma-separated: linux64, win64,
    /// aarch64-linux (FMI 3 only: FMI 2 has no ARM folder). Default: this computer's own. The
    /// others are fmu/cross.sh's builds in $TILTPAD_CROSS_TARGET (default
    /// ~/.cache/tiltpad/cross-target).
    #[arg(long, value_delimiter = ',', value_name = "PLATFORM,...")]
    pub platforms: Vec<String>,
}

/// What `--platforms` knows: the name, the Rust target `fmu/cross.sh` builds for it, the
/// library's file name there, and whether FMI 2.0 has a binary folder for it. (The FMU library
/// has the same table with the folders, and checks every binary again.)
const PLATFORMS: [(&str, &str, &str, bool); 3] = [
    ("linux64", "x86_64-unknown-linux-gnu", "libtiltpad_fmu.so", true),
    ("win64", "x86_64-pc-windows-gnu", "tiltpad_fmu.dll", true),
    ("aarch64-linux", "aarch64-unknown-linux-gnu", "libtiltpad_fmu.so", false),
];

/// This computer's platform name, if `--platforms` knows it.
fn host_platform() -> Option<&'static str> {
    match (std::env::consts::OS, std::env::consts::ARCH) {
        ("linux", "x86_64") => Some("linux64"),
        ("windows", "x86_64") => Some("win64"),
        ("linux", "aarch64") => Some("aarch64-linux"),
        _ => None,
    }
}

/// Where fmu/cross.sh puts its builds.
fn cross_target_dir() -> PathBuf {
    match std::env::var_os("TILTPAD_CROSS_TARGET") {
        Some(d) => PathBuf::from(d),
        None => PathBuf::from(std::env::var_os("HOME").unwrap_or_default()).join(".cache/tiltpad/cross-target"),
    }
}

/// `--platforms` as (name, library) pairs; the host's library is `host_library`, the others
/// fmu/cross.sh's builds. Empty without `--platforms`: the library then packs itself alone.
fn platform_libraries(
    names: &[String],
    fmi_version: u8,
    host_library: &Path,
) -> Result<Vec<(&'static str, PathBuf)>, Failure> {
    let host = host_platform();
    let known = || PLATFORMS.map(|p| p.0).join(", ");
    let mut out: Vec<(&'static str, PathBuf)> = Vec::new();
    if names.is_empty() {
        // The library packs itself under its own platform's folder (macOS included).
        return Ok(Vec::new());
    }
    for given in names {
        let Some(&(name, target, file, fmi2)) = PLATFORMS.iter().find(|p| p.0 == given.trim()) else {
            return Err(InputError::new("--platforms", given, format!("a comma-separated list of {}", known())).into());
        };
        if fmi_version == 2 && !fmi2 {
            return Err(InputError::new(
                "--platforms",
                given,
                "linux64 or win64 with --fmi-version 2 (FMI 2.0 defines no binary folder for ARM; \
                 package aarch64-linux as --fmi-version 3)",
            )
            .into());
        }
        if out.iter().any(|(n, _)| *n == name) {
            return Err(InputError::new("--platforms", given, "each platform once").into());
        }
        let library = if Some(name) == host {
            host_library.to_path_buf()
        } else {
            let built = cross_target_dir().join(target).join("release").join(file);
            if !built.is_file() {
                return Err(InputError::new(
                    "--platforms",
                    given,
                    format!(
                        "a platform whose FMU library is built: run `fmu/cross.sh {name}` in the tiltpad \
                         source tree ({} does not exist)",
                        built.display()
                    ),
                )
                .into());
            }
            built
        };
        out.push((name, library));
    }
    Ok(out)
}

const LIBRARY: &str = if cfg!(target_os = "macos") {
    "libtiltpad_fmu.dylib"
} else if cfg!(target_os = "windows") {
    "tiltpad_fmu.dll"
} else {
    "libtiltpad_fmu.so"
};

/// The FMU library: given, built from the source tree this executable came from, or beside it.
fn find_library(given: Option<&Path>) -> Result<PathBuf, Failure> {
    if let Some(p) = given {
        return if p.is_file() {
            Ok(p.to_path_buf())
        } else {
            Err(InputError::new("--library", p.display(), "an existing libtiltpad_fmu shared library").into())
        };
    }
    let exe_dir = std::env::current_exe().ok().and_then(|e| e.parent().map(Path::to_path_buf));
    let source = Path::new(env!("CARGO_MANIFEST_DIR"));
    if source.join("fmu/Cargo.toml").is_file() {
        // In the source tree: build (a no-op when up to date) into this executable's target dir.
        let mut cmd = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()));
        cmd.args(["build", "--release", "--quiet", "-p", "tiltpad-fmu"]).current_dir(source);
        let target = exe_dir.as_ref().and_then(|d| d.parent()).filter(|t| t.join("release").is_dir());
        if let Some(t) = target {
            cmd.env("CARGO_TARGET_DIR", t);
        }
        eprintln!("building the FMU library (cargo build --release -p tiltpad-fmu) ...");
        match cmd.status() {
            Ok(s) if s.success() => {
                let dir = match target {
                    Some(t) => t.join("release"),
                    None => source.join("target/release"),
                };
                let lib = dir.join(LIBRARY);
                if lib.is_file() {
                    return Ok(lib);
                }
            }
            Ok(s) => return Err(Failure::Io(format!("building the FMU library failed ({s}); see the messages above"))),
            Err(e) => eprintln!("cannot run cargo ({e}); looking for a prebuilt library"),
        }
    }
    if let Some(lib) = exe_dir.map(|d| d.join(LIBRARY)).filter(|p| p.is_file()) {
        return Ok(lib);
    }
    Err(Failure::Io(format!(
        "cannot find the FMU library {LIBRARY}: build it with `cargo build --release -p tiltpad-fmu` \
         in the tiltpad source tree and pass --library target/release/{LIBRARY}"
    )))
}

pub fn run(a: &Args) -> Result<(), Failure> {
    if !a.config.is_file() {
        return Err(InputError::new("CONFIG", a.config.display(), "an existing bearing file").into());
    }
    // The archive's folder must exist before anything is built.
    let folder = match a.out.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    if !folder.is_dir() {
        return Err(InputError::new(
            "--out",
            a.out.display(),
            format!("a file in an existing folder ({} does not exist)", folder.display()),
        )
        .into());
    }
    if a.out.is_dir() {
        return Err(
            InputError::new("--out", a.out.display(), "a file name such as bearing.fmu (this is a folder)").into()
        );
    }
    let library = find_library(a.library.as_deref())?;
    let platforms = platform_libraries(&a.platforms, a.fmi_version, &library)?;
    let abs = |p: &Path| std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf());
    let platform_list: Vec<serde_json::Value> =
        platforms.iter().map(|(n, l)| serde_json::json!({"platform": n, "library": abs(l)})).collect();
    let request = serde_json::json!({
        "config": abs(&a.config),
        "coupling": match a.coupling { CouplingChoice::Journal => "journal", CouplingChoice::Bearing => "bearing" },
        "fmi_version": a.fmi_version.to_string(),
        "out": abs(&a.out),
        "library": abs(&library),
        "platforms": platform_list,
    });
    let request = CString::new(request.to_string()).map_err(|_| Failure::Io("a path contains NUL".into()))?;
    type Package = unsafe extern "C" fn(*const c_char, *mut c_char, usize) -> c_int;
    let mut message = vec![0u8; 4096];
    // SAFETY: the library is tiltpad-fmu's cdylib, whose tiltpad_fmu_package has this signature;
    // it only reads the request and writes at most `message.len()` bytes.
    let code = unsafe {
        let lib = libloading::Library::new(&library)
            .map_err(|e| Failure::Io(format!("cannot load {}: {e}", library.display())))?;
        let package: libloading::Symbol<Package> = lib
            .get(b"tiltpad_fmu_package\0")
            .map_err(|e| Failure::Io(format!("{} is not a tiltpad FMU library: {e}", library.display())))?;
        package(request.as_ptr(), message.as_mut_ptr() as *mut c_char, message.len())
    };
    let end = message.iter().position(|&b| b == 0).unwrap_or(message.len());
    let text = String::from_utf8_lossy(&message[..end]).into_owned();
    match code {
        0 => {
            eprintln!(
                "wrote {} (FMI {}, {} coupling, GUID {text}, platforms {}, library {})",
                a.out.display(),
                a.fmi_version,
                request_coupling(a.coupling),
                names_of(&platforms),
                library.display()
            );
            Ok(())
        }
        2 => Err(InputError::new("CONFIG", a.config.display(), text).into()),
        3 => Err(InputError::new("--out", a.out.display(), format!("a writable file ({text})")).into()),
        4 => Err(InputError::new(
            "--platforms",
            if a.platforms.is_empty() { format!("(default: {})", names_of(&platforms)) } else { a.platforms.join(",") },
            format!("platforms whose libraries are built from this source ({text})"),
        )
        .into()),
        _ => Err(Failure::Io(text)),
    }
}

fn names_of(platforms: &[(&str, PathBuf)]) -> String {
    if platforms.is_empty() {
        return host_platform().unwrap_or("this computer's").to_string();
    }
    platforms.iter().map(|p| p.0).collect::<Vec<_>>().join(", ")
}

fn request_coupling(c: CouplingChoice) -> &'static str {
    match c {
        CouplingChoice::Journal => "journal",
        CouplingChoice::Bearing => "bearing",
    }
}
