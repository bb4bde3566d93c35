//! Shared helpers of the integration tests.
#![allow(dead_code)]

pub mod fmi;

use tiltpad::config::BearingConfig;
use tiltpad::geometry::Bearing;

/// The validation error of an example bearing file with keys of its `thermal` section replaced
/// (a `null` removes the key).
pub fn thermal_edit_error(example: &str, edit: &serde_json::Value) -> tiltpad::error::InputError {
    let text = std::fs::read_to_string(format!("{}/examples/{example}", env!("CARGO_MANIFEST_DIR"))).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    for (k, x) in edit.as_object().unwrap() {
        if x.is_null() {
            v["thermal"].as_object_mut().unwrap().remove(k);
        } else {
            v["thermal"][k] = x.clone();
        }
    }
    BearingConfig::from_json(&v.to_string()).unwrap().validate().unwrap_err()
}

/// Validate a bearing given as JSON text.
pub fn bearing(json: &str) -> Bearing {
    BearingConfig::from_json(json).unwrap().validate().unwrap()
}

/// Read one of the shipped examples.
pub fn example(name: &str) -> Bearing {
    let path = format!("{}/examples/{name}", env!("CARGO_MANIFEST_DIR"));
    tiltpad::config::load_file(std::path::Path::new(&path)).unwrap().1
}

/// One of the shipped examples as its configuration (to edit before validating).
pub fn example_config(name: &str) -> BearingConfig {
    let path = format!("{}/examples/{name}", env!("CARGO_MANIFEST_DIR"));
    BearingConfig::from_json(&std::fs::read_to_string(path).unwrap()).unwrap()
}

pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// The tiltpad-fmu shared library, built for this test's profile and target directory on first
/// use as a user builds it: `cargo build` at the workspace root (both crates, features unified;
/// a no-op when it is up to date, and it reuses the library the tests were compiled against).
/// `cargo test` builds the FMU crate's cdylib only under `deps/`, and not at all with
/// `-p tiltpad`, so the tests make sure of it themselves: `cargo test --release` passes on a
/// fresh clone with nothing built before.
pub fn fmu_library() -> std::path::PathBuf {
    static LIBRARY: std::sync::OnceLock<std::path::PathBuf> = std::sync::OnceLock::new();
    LIBRARY
        .get_or_init(|| {
            let exe = std::env::current_exe().unwrap();
            // target/<profile>/deps/<test binary>
            let profile_dir = exe.parent().unwrap().parent().unwrap().to_path_buf();
            let target_dir = profile_dir.parent().unwrap();
            let profile = profile_dir.file_name().unwrap().to_string_lossy().into_owned();
            let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
            let mut cmd = std::process::Command::new(cargo);
            cmd.args(["build", "--quiet"]);
            match profile.as_str() {
                "debug" => {}
                "release" => {
                    cmd.arg("--release");
                }
                other => {
                    cmd.args(["--profile", other]);
                }
            }
            let out = cmd
                .env("CARGO_TARGET_DIR", target_dir)
                .current_dir(env!("CARGO_MANIFEST_DIR"))
                .output()
                .expect("cargo to build the FMU library");
            assert!(
                out.status.success(),
                "building the FMU library (cargo build) failed:\n{}",
                String::from_utf8_lossy(&out.stderr)
            );
            let lib = profile_dir.join("libtiltpad_fmu.so");
            assert!(lib.is_file(), "{} is missing after cargo build", lib.display());
            lib
        })
        .clone()
}

/// A scratch directory of this test binary.
pub fn scratch(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("tiltpad-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Package an FMU with the CLI (`tiltpad fmu ... --library`) and return its path.
pub fn package_fmu(config: &str, coupling: &str, version: u8, dir: &std::path::Path) -> std::path::PathBuf {
    package_fmu_with(config, coupling, version, dir, &fmu_library())
}

/// As [`package_fmu`], with the given FMU library.
pub fn package_fmu_with(
    config: &str,
    coupling: &str,
    version: u8,
    dir: &std::path::Path,
    library: &std::path::Path,
) -> std::path::PathBuf {
    let out = dir.join(format!("{coupling}{version}.fmu"));
    let cfg = format!("{}/examples/{config}", env!("CARGO_MANIFEST_DIR"));
    let st = std::process::Command::new(env!("CARGO_BIN_EXE_tiltpad"))
        .args(["fmu", &cfg, "--coupling", coupling, "--fmi-version", &version.to_string(), "--out"])
        .arg(&out)
        .arg("--library")
        .arg(library)
        .output()
        .unwrap();
    assert!(st.status.success(), "tiltpad fmu failed: {}", String::from_utf8_lossy(&st.stderr));
    out
}

/// Unpack a (stored, as `tiltpad fmu` writes them) zip archive into `dir`.
pub fn unzip_stored(archive: &std::path::Path, dir: &std::path::Path) {
    let data = std::fs::read(archive).unwrap();
    let u16_at = |i: usize| u16::from_le_bytes([data[i], data[i + 1]]) as usize;
    let u32_at = |i: usize| u32::from_le_bytes([data[i], data[i + 1], data[i + 2], data[i + 3]]) as usize;
    let mut i = 0;
    while u32_at(i) == 0x0403_4b50 {
        assert_eq!(u16_at(i + 8), 0, "only stored entries are expected");
        let size = u32_at(i + 18);
        let (name_len, extra) = (u16_at(i + 26), u16_at(i + 28));
        let name = std::str::from_utf8(&data[i + 30..i + 30 + name_len]).unwrap();
        let start = i + 30 + name_len + extra;
        let path = dir.join(name);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, &data[start..start + size]).unwrap();
        i = start + size;
    }
}

/// The GUID / instantiation token in a modelDescription.xml.
pub fn guid_of(model_description: &str) -> String {
    let key = if model_description.contains("instantiationToken=") { "instantiationToken=\"" } else { "guid=\"" };
    let s = &model_description[model_description.find(key).unwrap() + key.len()..];
    s[..s.find('"').unwrap()].to_string()
}

/// Value reference of a variable named in a modelDescription.xml.
pub fn vr_of(model_description: &str, name: &str) -> u32 {
    let key = format!("name=\"{name}\" valueReference=\"");
    let s =
        &model_description[model_description.find(&key).unwrap_or_else(|| panic!("no variable {name}")) + key.len()..];
    s[..s.find('"').unwrap()].parse().unwrap()
}

/// The Python of a test host's virtual environment: `$ENV_VAR`, or the one
/// `tests/python/setup-venv.sh REQUIREMENTS VENV` makes (idempotent; `.ci/run` makes it first).
pub fn python(env_var: &str, requirements: &str, venv: &str) -> String {
    if let Ok(p) = std::env::var(env_var) {
        return p;
    }
    let script = format!("{}/tests/python/setup-venv.sh", env!("CARGO_MANIFEST_DIR"));
    let venv = format!("{}/.cache/tiltpad/{venv}", std::env::var("HOME").unwrap_or_else(|_| "/tmp".into()));
    let out = std::process::Command::new("bash").args([&script, requirements, &venv]).output().expect("bash");
    assert!(out.status.success(), "{script} failed:\n{}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap().trim().to_string()
}

/// Angular frequency [rad/s], logarithmic decrement and last peak of a free oscillation sampled
/// every `dt` seconds, from its positive peaks (each located by a parabola through three
/// samples), leaving out the first two (the start's transient).
pub fn free_oscillation(xs: &[f64], dt: f64) -> (f64, f64, f64) {
    let mut peaks = vec![];
    for k in 1..xs.len() - 1 {
        if xs[k] > xs[k - 1] && xs[k] >= xs[k + 1] && xs[k] > 0.0 {
            let (a, b, c) = (xs[k - 1], xs[k], xs[k + 1]);
            let off = 0.5 * (a - c) / (a - 2.0 * b + c);
            peaks.push(((k as f64 + 1.0 + off) * dt, b - 0.25 * (a - c) * off));
        }
    }
    let (first, last) = (peaks[2], peaks[peaks.len() - 1]);
    let cycles = (peaks.len() - 3) as f64;
    (2.0 * std::f64::consts::PI * cycles / (last.0 - first.0), (first.1 / last.1).ln() / cycles, last.1)
}

/// Run a Python host script of `tests/python` with the test hosts' interpreter on the tiltpad
/// binary, the FMU library, the examples and a scratch directory `name`; it must exit 0 and print
/// `expect`. Returns its standard output.
pub fn python_host(script: &str, name: &str, expect: &str) -> String {
    let dir = scratch(name);
    let root = env!("CARGO_MANIFEST_DIR");
    let out = std::process::Command::new(python("TILTPAD_PYTHON", "requirements.txt", "venv"))
        .arg(format!("{root}/tests/python/{script}"))
        .arg(env!("CARGO_BIN_EXE_tiltpad"))
        .arg(fmu_library())
        .arg(format!("{root}/examples"))
        .arg(&dir)
        .output()
        .expect("python");
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    println!("{stdout}");
    assert!(out.status.success(), "{script} failed:\n{stdout}\n{}", String::from_utf8_lossy(&out.stderr));
    assert!(stdout.contains(expect), "{script}: no \"{expect}\" in\n{stdout}");
    stdout
}

/// The lateral (x, y) matrices of masses on a chain of springs: node k has mass `masses[k]`,
/// spring `springs[k]` joins node k and k + 1 (a journal–disk–journal rotor is three masses
/// and two springs). DOFs `["x", "y"]` per node, no damping, no gyroscopics.
#[allow(dead_code)]
pub fn spring_chain(masses: &[f64], springs: &[f64]) -> tiltpad::dynamics::rotor::matrices::RotorMatrices {
    let n = 2 * masses.len();
    let mut mass = vec![vec![0.0; n]; n];
    let mut stiffness = vec![vec![0.0; n]; n];
    for (node, m) in masses.iter().enumerate() {
        for a in 0..2 {
            mass[2 * node + a][2 * node + a] = *m;
        }
    }
    for (p, k) in springs.iter().enumerate() {
        for a in 0..2 {
            let (i, j) = (2 * p + a, 2 * (p + 1) + a);
            stiffness[i][i] += k;
            stiffness[j][j] += k;
            stiffness[i][j] -= k;
            stiffness[j][i] -= k;
        }
    }
    tiltpad::dynamics::rotor::matrices::RotorMatrices {
        dofs: vec!["x".into(), "y".into()],
        mass,
        stiffness,
        damping: None,
        gyroscopic: None,
    }
}
