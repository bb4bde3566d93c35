//! The FMU's foreign binaries (issue 20): `fmu/cross.sh` builds tiltpad-fmu for win64
//! (x86_64-pc-windows-gnu) and aarch64-linux; `tiltpad fmu --platforms` packs them beside the
//! linux64 library in one archive, which fmpy's validate_fmu accepts; and one small C host
//! (`tests/cross/fmi2_host.c`), built for each platform, runs the same FMI 2 call sequence on
//! each binary, natively, under Wine and under qemu-user: the outputs agree with linux64's.
//!
//! Built only with the cargo feature `fmu-platforms` (`cargo test --release --features
//! fmu-platforms --test fmu_platforms`; `.ci/run` section 2b), because it installs packages with
//! apt-get: a plain `cargo test` installs nothing. The tests skip (printing why) only when `fmu/cross.sh --test-tools` cannot install its
//! packages (exit status 3: no root, no sudo, no Debian archive); any other failure fails them.
//! The first run builds the standard library for both targets (about 10 minutes on one core);
//! later runs reuse ~/.cache/tiltpad/cross-target.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// The outputs the C host prints at every step.
const OUTPUTS: [&str; 9] = [
    "journal_x",
    "journal_y",
    "journal_vx",
    "journal_vy",
    "bearing_force_x",
    "bearing_force_y",
    "pad_1_tilt",
    "min_film_thickness",
    "power_loss",
];

/// The cross-built libraries (win64, aarch64-linux), or None when the toolchain cannot be
/// installed (then the reason has been printed).
fn cross_libraries() -> Option<&'static (PathBuf, PathBuf)> {
    static BUILT: OnceLock<Option<(PathBuf, PathBuf)>> = OnceLock::new();
    BUILT
        .get_or_init(|| {
            let start = std::time::Instant::now();
            let out = Command::new("bash")
                .arg(format!("{ROOT}/fmu/cross.sh"))
                .args(["--test-tools", "win64", "aarch64-linux"])
                .output()
                .expect("bash");
            let stderr = String::from_utf8_lossy(&out.stderr);
            if out.status.code() == Some(3) {
                println!("SKIPPED: the cross toolchain cannot be installed (fmu/cross.sh exit 3):\n{stderr}");
                return None;
            }
            assert!(out.status.success(), "fmu/cross.sh failed ({}):\n{stderr}", out.status);
            println!("fmu/cross.sh: {:.0} s\n{stderr}", start.elapsed().as_secs_f64());
            let paths: Vec<PathBuf> = String::from_utf8(out.stdout).unwrap().lines().map(PathBuf::from).collect();
            assert_eq!(paths.len(), 2, "fmu/cross.sh printed {paths:?}");
            Some((paths[0].clone(), paths[1].clone()))
        })
        .as_ref()
}

/// `tiltpad fmu five-pad-lbp.json --coupling journal --fmi-version V --platforms P` into `dir`.
fn package(version: u8, platforms: &str, dir: &Path) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_tiltpad"))
        .arg("fmu")
        .arg(format!("{ROOT}/examples/five-pad-lbp.json"))
        .args(["--coupling", "journal", "--fmi-version", &version.to_string(), "--out"])
        .arg(dir.join(format!("journal{version}.fmu")))
        .arg("--library")
        .arg(common::fmu_library())
        .args(["--platforms", platforms])
        .output()
        .unwrap()
}

fn zip_names(archive: &Path) -> Vec<String> {
    let python = common::python("TILTPAD_PYTHON", "requirements.txt", "venv");
    let out = Command::new(python)
        .args(["-c", "import sys, zipfile; print('\\n'.join(zipfile.ZipFile(sys.argv[1]).namelist()))"])
        .arg(archive)
        .output()
        .unwrap();
    assert!(out.status.success());
    String::from_utf8(out.stdout).unwrap().lines().map(String::from).collect()
}

/// fmpy's validate_fmu on an archive: its problems (empty when it is valid).
fn validate(archive: &Path) -> String {
    let python = common::python("TILTPAD_PYTHON", "requirements.txt", "venv");
    let out = Command::new(python)
        .args(["-c", "import sys; from fmpy.validation import validate_fmu; print(validate_fmu(sys.argv[1]))"])
        .arg(archive)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap().trim().to_string()
}

fn tiltpad_fmu(args: &[&str]) -> std::process::Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_tiltpad"));
    c.arg("fmu").args(args);
    c.output().unwrap()
}

#[test]
fn one_archive_holds_every_platform_and_passes_validate_fmu() {
    let Some((dll, arm)) = cross_libraries() else { return };
    assert!(dll.is_file() && arm.is_file());
    let dir = common::scratch("platform-archives");
    let cfg = format!("{ROOT}/examples/five-pad-lbp.json");
    let lib = common::fmu_library();
    let lib = lib.to_str().unwrap();
    for (version, platforms, folders) in [
        (
            3,
            "linux64,win64,aarch64-linux",
            vec!["x86_64-linux/tiltpad.so", "x86_64-windows/tiltpad.dll", "aarch64-linux/tiltpad.so"],
        ),
        (2, "linux64,win64", vec!["linux64/tiltpad.so", "win64/tiltpad.dll"]),
    ] {
        let out = dir.join(format!("journal{version}.fmu"));
        let o = out.to_str().unwrap();
        let v = version.to_string();
        let r = tiltpad_fmu(&[
            &cfg,
            "--coupling",
            "journal",
            "--fmi-version",
            &v,
            "--out",
            o,
            "--library",
            lib,
            "--platforms",
            platforms,
        ]);
        assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
        let names = zip_names(&out);
        let binaries: Vec<&str> = names.iter().filter_map(|n| n.strip_prefix("binaries/")).collect();
        assert_eq!(binaries, folders, "FMI {version}");
        assert_eq!(names.iter().filter(|n| *n == "modelDescription.xml").count(), 1);
        // The bytes packed are the cross builds' own.
        let root = dir.join(format!("unpacked{version}"));
        common::unzip_stored(&out, &root);
        let packed_dll = std::fs::read(root.join(format!("binaries/{}", folders[1]))).unwrap();
        assert!(packed_dll == std::fs::read(dll).unwrap(), "FMI {version}: the win64 binary is not fmu/cross.sh's");
        let problems = validate(&out);
        println!("FMI {version} --platforms {platforms}: {binaries:?}; validate_fmu: {problems}");
        assert_eq!(problems, "[]", "FMI {version}");
    }
}

#[test]
fn fmi2_refuses_arm_and_stale_or_wrong_binaries_are_refused() {
    let Some((dll, _)) = cross_libraries() else { return };
    let dir = common::scratch("platform-refusals");
    let cfg = format!("{ROOT}/examples/five-pad-lbp.json");
    let lib = common::fmu_library();
    let lib = lib.to_str().unwrap();
    let out = dir.join("x.fmu");
    let o = out.to_str().unwrap();
    let run = |version: &str, platforms: &str, env: Option<&Path>| {
        let mut c = Command::new(env!("CARGO_BIN_EXE_tiltpad"));
        c.args(["fmu", &cfg, "--coupling", "journal", "--fmi-version", version, "--out", o, "--library", lib])
            .args(["--platforms", platforms]);
        if let Some(e) = env {
            c.env("TILTPAD_CROSS_TARGET", e);
        }
        let r = c.output().unwrap();
        assert!(!r.status.success(), "{platforms} was accepted");
        assert!(!out.exists(), "an archive was written for {platforms}");
        String::from_utf8_lossy(&r.stderr).into_owned()
    };
    let e = run("2", "linux64,aarch64-linux", None);
    println!("{e}");
    assert!(
        e.contains("--platforms")
            && e.contains("aarch64-linux")
            && e.contains("FMI 2.0 defines no binary folder for ARM"),
        "{e}"
    );
    let e = run("3", "linux64,win32", None);
    assert!(e.contains("win32") && e.contains("linux64, win64, aarch64-linux"), "{e}");
    let e = run("3", "win64,win64", None);
    assert!(e.contains("each platform once"), "{e}");

    // A cross target directory whose win64 "library" is the linux64 one, then one whose DLL's
    // stamp is of another variable table (one hex digit changed).
    let fake = dir.join("cross-target");
    let slot = fake.join("x86_64-pc-windows-gnu/release");
    std::fs::create_dir_all(&slot).unwrap();
    std::fs::copy(common::fmu_library(), slot.join("tiltpad_fmu.dll")).unwrap();
    let e = run("3", "linux64,win64", Some(&fake));
    println!("{e}");
    assert!(e.contains("is not a win64 library"), "{e}");
    let mut bytes = std::fs::read(dll).unwrap();
    let marker = b"TILTPAD-VARIABLE-TABLE-FNV1A64=";
    let at = bytes.windows(marker.len()).position(|w| w == marker).unwrap() + marker.len();
    bytes[at] = if bytes[at] == b'0' { b'1' } else { b'0' };
    std::fs::write(slot.join("tiltpad_fmu.dll"), bytes).unwrap();
    let e = run("3", "linux64,win64", Some(&fake));
    println!("{e}");
    assert!(e.contains("different variable table") && e.contains("fmu/cross.sh win64"), "{e}");
    // And none built at all.
    let e = run("3", "aarch64-linux", Some(&dir.join("nothing")));
    assert!(e.contains("fmu/cross.sh aarch64-linux"), "{e}");
}

/// A compiler's output for `tests/cross/SOURCE`, or a panic with its messages.
fn compile(compiler: &str, source: &str, out: &Path, extra: &[&str]) {
    let r = Command::new(compiler)
        .args(["-O1", "-o"])
        .arg(out)
        .arg(format!("{ROOT}/tests/cross/{source}"))
        .args(extra)
        .output()
        .unwrap_or_else(|e| panic!("{compiler}: {e}"));
    assert!(r.status.success(), "{compiler} {source}: {}", String::from_utf8_lossy(&r.stderr));
}

/// The steps' outputs a host printed, after checking it ended well.
fn host_rows(what: &str, out: std::process::Output) -> Vec<Vec<f64>> {
    // The Windows C runtime ends lines with CR LF.
    let stdout = String::from_utf8_lossy(&out.stdout).replace("\r\n", "\n");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{what}: {}\n{stdout}\n{stderr}", out.status);
    assert!(stdout.contains("restored identical\ndone"), "{what}: {stdout}");
    let rows: Vec<Vec<f64>> = stdout
        .lines()
        .filter_map(|l| l.strip_prefix("step "))
        .map(|l| l.split(' ').skip(1).map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 100, "{what}");
    rows
}

/// The largest difference between two runs, per output, relative to that output's largest
/// magnitude over the run (a value crossing zero has no relative error of its own).
fn worst_relative(a: &[Vec<f64>], b: &[Vec<f64>]) -> Vec<f64> {
    (0..OUTPUTS.len())
        .map(|i| {
            let scale = a.iter().map(|r| r[i].abs()).fold(0.0, f64::max);
            a.iter().zip(b).map(|(x, y)| (x[i] - y[i]).abs() / scale).fold(0.0, f64::max)
        })
        .collect()
}

/// wine64: Debian puts the loader under /usr/lib/wine.
fn wine() -> &'static str {
    ["/usr/bin/wine64", "/usr/lib/wine/wine64", "/usr/bin/wine"]
        .into_iter()
        .find(|p| Path::new(p).is_file())
        .expect("wine64 (fmu/cross.sh --test-tools installs it)")
}

#[test]
fn wine_and_qemu_runs_agree_with_linux64() {
    let Some(_) = cross_libraries() else { return };
    // A folder with a space, so that the resource URI carries a percent escape.
    let dir = common::scratch("platform-runs").join("fmu dir");
    std::fs::create_dir_all(&dir).unwrap();
    let r = package(2, "linux64,win64", &dir);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let root = dir.join("unpacked");
    common::unzip_stored(&dir.join("journal2.fmu"), &root);
    let xml = std::fs::read_to_string(root.join("modelDescription.xml")).unwrap();
    let guid = common::guid_of(&xml);
    let unbalance = common::vr_of(&xml, "unbalance").to_string();
    let outputs: Vec<String> = OUTPUTS.iter().map(|n| common::vr_of(&xml, n).to_string()).collect();
    let outputs = outputs.join(",");
    let escaped = root.to_str().unwrap().replace(' ', "%20");

    // linux64, natively.
    let native = dir.join("fmi2_host");
    compile("gcc", "fmi2_host.c", &native, &["-ldl"]);
    let lib = root.join("binaries/linux64/tiltpad.so");
    let uri = format!("file://{escaped}/resources");
    let linux = host_rows(
        "linux64",
        Command::new(&native).arg(&lib).args([&uri, &guid, &unbalance, &outputs]).output().unwrap(),
    );

    // win64 under Wine, from file:///Z:/... (Wine's Z: is /), with the stand-in
    // bcryptprimitives.dll beside the host (found first: the application's folder).
    let exe = dir.join("fmi2_host.exe");
    compile("x86_64-w64-mingw32-gcc", "fmi2_host.c", &exe, &[]);
    compile("x86_64-w64-mingw32-gcc", "process_prng.c", &dir.join("bcryptprimitives.dll"), &["-shared", "-ladvapi32"]);
    let home = std::env::var("HOME").unwrap_or_else(|_| "/tmp".into());
    let prefix = PathBuf::from(home).join(".cache/tiltpad/wine-prefix");
    let win_lib = format!("Z:{}", root.join("binaries/win64/tiltpad.dll").to_str().unwrap().replace('/', "\\"));
    let win_uri = format!("file:///Z:{escaped}/resources");
    let start = std::time::Instant::now();
    let wine_out = Command::new(wine())
        .arg(&exe)
        .arg(&win_lib)
        .args([&win_uri, &guid, &unbalance, &outputs])
        .env("WINEPREFIX", &prefix)
        .env("WINEDEBUG", "-all")
        .env("WINEDLLOVERRIDES", "bcryptprimitives=n;mscoree,mshtml=")
        .output()
        .unwrap();
    let wine_seconds = start.elapsed().as_secs_f64();
    let windows = host_rows("win64 under Wine", wine_out);

    // aarch64-linux under qemu-user, its libc from the cross sysroot. The FMI 3 archive holds
    // the aarch64 binary; the FMI 2 call sequence runs on it directly (one binary serves both).
    let arm_host = dir.join("fmi2_host-aarch64");
    compile("aarch64-linux-gnu-gcc", "fmi2_host.c", &arm_host, &["-ldl"]);
    let r = package(3, "linux64,win64,aarch64-linux", &dir);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let root3 = dir.join("unpacked3");
    common::unzip_stored(&dir.join("journal3.fmu"), &root3);
    let start = std::time::Instant::now();
    let arm = host_rows(
        "aarch64-linux under qemu",
        Command::new("qemu-aarch64-static")
            .args(["-L", "/usr/aarch64-linux-gnu"])
            .arg(&arm_host)
            .arg(root3.join("binaries/aarch64-linux/tiltpad.so"))
            .args([&uri, &guid, &unbalance, &outputs])
            .output()
            .unwrap(),
    );
    let qemu_seconds = start.elapsed().as_secs_f64();

    let moved = (linux[99][0] - linux[0][0]).abs();
    assert!(moved > 1e-9, "the journal did not move ({moved:e} m): the comparison would be empty");
    for (name, other, seconds) in
        [("win64 (Wine)", &windows, wine_seconds), ("aarch64-linux (qemu)", &arm, qemu_seconds)]
    {
        let worst = worst_relative(&linux, other);
        let identical = linux == *other;
        println!("{name} vs linux64, 100 steps ({seconds:.1} s): bit-identical {identical}");
        for (n, w) in OUTPUTS.iter().zip(&worst) {
            println!("  {n:20} {w:.2e}");
        }
        for (n, w) in OUTPUTS.iter().zip(&worst) {
            assert!(*w <= 1e-9, "{name}: {n} differs from linux64 by {w:e} of its size");
        }
    }
}

#[test]
fn the_cross_check_submission_with_win64_follows_the_rules() {
    let Some(_) = cross_libraries() else { return };
    let dir = common::scratch("platform-cross-check");
    let out = Command::new(common::python("TILTPAD_PYTHON", "requirements.txt", "venv"))
        .arg(format!("{ROOT}/tests/python/cross_check_rules.py"))
        .arg(env!("CARGO_BIN_EXE_tiltpad"))
        .arg(common::fmu_library())
        .arg(format!("{ROOT}/examples"))
        .arg(&dir)
        .env("TILTPAD_CROSS_CHECK_PLATFORMS", "linux64,win64")
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    println!("{stdout}");
    assert!(out.status.success(), "{stdout}\n{}", String::from_utf8_lossy(&out.stderr));
    assert!(stdout.contains("all cross-check rule checks passed") && stdout.contains("6 FMUs"), "{stdout}");
}
