//! tiltpad as an FMI co-simulation FMU (FMI 2.0 and 3.0 from one binary).
//!
//! The FMI layer and the model meet at one trait, [`model_interface::FmuModel`]:
//!
//! - [`model_interface`]: the trait, and the vocabulary both sides share (variables, types,
//!   causalities, step stops);
//! - [`instance`], [`exchange`]: the FMI layer, generic over the model (state machine,
//!   experiment, FMU state, Model Exchange; it knows variables, values, steps and states, no
//!   bearing);
//! - [`variables`]: the bearing's one table everything is generated from;
//! - [`values`]: its parameters and inputs, and their checks;
//! - [`model`]: the bearing model (the core's `Simulation` they drive, snapshots, derivatives),
//!   the `FmuModel` this binary exports ([`Exported`]);
//! - [`guard`]: the boundary: the guard of every export, checked host pointers and counts;
//! - [`logger`], [`states`]: status codes and the host's logger; FMU-state calls;
//! - [`resource_uri`]: the host's resource location (`file:` URI, Windows or POSIX) as a path;
//! - `fmi2`, `fmi3`: the exported C functions, thin translations to [`instance`];
//! - [`description`], [`package`], [`setup`]: modelDescription.xml, documentation, the archive;
//! - [`table_stamp`]: the hash of the variable table's source, embedded for the packager to find.
//!
//! Besides the `fmi2*` and `fmi3*` functions the library exports one function of its own,
//! [`tiltpad_fmu_package`], which `tiltpad fmu` calls, so that the XML in an archive always comes
//! from the very binary packed beside it.

pub mod description;
pub mod exchange;
pub mod fmi2;
pub mod fmi3;
pub mod guard;
pub mod instance;
pub mod logger;
pub mod model;
pub mod model_interface;
pub mod package;
pub mod resource_uri;
pub mod setup;
pub mod states;
pub mod table_stamp;
pub mod values;
pub mod variables;

use std::ffi::{c_char, c_int};

use serde::Deserialize;
use variables::{Coupling, Version};

/// The model this library exports: the one place the FMI layer (`fmi2`, `fmi3`) is bound to a
/// model. Another model would be another `FmuModel` named here (one model per binary, as in the
/// FMI Reference FMUs).
pub type Exported = model::Model;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PackageRequest {
    config: std::path::PathBuf,
    coupling: Coupling,
    fmi_version: Version,
    out: std::path::PathBuf,
    /// The library to pack for this platform (the caller loaded it).
    library: std::path::PathBuf,
    /// The libraries to pack, one per platform (this one's need not be among them); empty: this
    /// platform's `library` alone.
    #[serde(default)]
    platforms: Vec<PlatformLibrary>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PlatformLibrary {
    platform: package::Platform,
    library: std::path::PathBuf,
}

/// Package an FMU. `request` is JSON `{"config", "coupling", "fmi_version", "out", "library",
/// "platforms": [{"platform": "win64", "library": PATH}, ...]}` (`platforms` optional: this
/// platform's `library` alone); a message (the GUID, or the error) is written to `message`
/// (NUL-terminated, at most `capacity` bytes). Returns 0 on success, 2 for a bad bearing file, 3
/// when the archive cannot be written, 4 for a bad library (wrong machine, no or another
/// variable-table stamp, a folder the FMI version lacks), 1 for other failures.
///
/// # Safety
/// `request` is a NUL-terminated string; `message` has room for `capacity` bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn tiltpad_fmu_package(request: *const c_char, message: *mut c_char, capacity: usize) -> c_int {
    let result = std::panic::catch_unwind(|| -> Result<String, (c_int, String)> {
        let text = unsafe { guard::c_str(request) }.ok_or((2, "request is NULL or not UTF-8".to_string()))?;
        let r: PackageRequest = serde_json::from_str(text).map_err(|e| (2, format!("bad request: {e}")))?;
        let libraries: Vec<(package::Platform, std::path::PathBuf)> = if r.platforms.is_empty() {
            let host = package::Platform::host().ok_or((4, "this platform has no FMI binary folder".to_string()))?;
            vec![(host, r.library)]
        } else {
            r.platforms.into_iter().map(|p| (p.platform, p.library)).collect()
        };
        package::write_fmu(&r.config, r.coupling, r.fmi_version, &r.out, &libraries)
    });
    let (code, msg) = match result {
        Ok(Ok(guid)) => (0, guid),
        Ok(Err((c, m))) => (c, m),
        Err(_) => (1, "internal error while packaging".to_string()),
    };
    if !message.is_null() && capacity > 0 {
        let bytes = msg.as_bytes();
        let n = bytes.len().min(capacity - 1);
        // SAFETY: the caller gave `capacity` writable bytes.
        unsafe {
            std::ptr::copy_nonoverlapping(bytes.as_ptr(), message as *mut u8, n);
            *message.add(n) = 0;
        }
    }
    code
}
