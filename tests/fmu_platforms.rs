//! The FMU's foreign binaries (issue 20): `fmu/cross.sh` builds tiltpad-fmu for win64
//! (x86_64-pc-windows-gnu) and aarch64-linux; `tiltpad fmu --platforms` packs them beside the
//! linux64 library in one archive, which fmpy's validate_fmu accepts; and one small C host
//! (`tests/cross/fmi_host.c`), built for each platform, runs the same FMI 2 and FMI 3 call sequence on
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
    (0..a[0].len())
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

/// One FMI version's call sequence on the three platforms' binaries: (linux64, win64 under
/// Wine, aarch64-linux under qemu) rows and the seconds Wine and qemu took.
struct Runs {
    names: Vec<&'static str>,
    linux: Vec<Vec<f64>>,
    windows: Vec<Vec<f64>>,
    arm: Vec<Vec<f64>>,
    seconds: (f64, f64),
}

/// The hosts, built once per test: native, mingw (with the stand-in DLL beside it), aarch64.
fn hosts(dir: &Path) -> (PathBuf, PathBuf, PathBuf) {
    let native = dir.join("fmi_host");
    compile("gcc", "fmi_host.c", &native, &["-ldl"]);
    let exe = dir.join("fmi_host.exe");
    compile("x86_64-w64-mingw32-gcc", "fmi_host.c", &exe, &[]);
    // Found first: the application's folder is searched before the system's.
    compile("x86_64-w64-mingw32-gcc", "process_prng.c", &dir.join("bcryptprimitives.dll"), &["-shared", "-ladvapi32"]);
    let arm = dir.join("fmi_host-aarch64");
    compile("aarch64-linux-gnu-gcc", "fmi_host.c", &arm, &["-ldl"]);
    (native, exe, arm)
}

fn windows_path(p: &Path) -> String {
    format!("Z:{}", p.to_str().unwrap().replace('/', "\\"))
}

fn run_platforms(version: u8, dir: &Path, hosts: &(PathBuf, PathBuf, PathBuf)) -> Runs {
    let r = package(version, if version == 2 { "linux64,win64" } else { "linux64,win64,aarch64-linux" }, dir);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let root = dir.join(format!("unpacked{version}"));
    common::unzip_stored(&dir.join(format!("journal{version}.fmu")), &root);
    let xml = std::fs::read_to_string(root.join("modelDescription.xml")).unwrap();
    let guid = common::guid_of(&xml);
    let unbalance = common::vr_of(&xml, "unbalance").to_string();
    // FMI 3 has the pad tilts as one array variable: the scalars only.
    let names: Vec<&'static str> = OUTPUTS.iter().copied().filter(|n| version == 2 || *n != "pad_1_tilt").collect();
    let outputs: Vec<String> = names.iter().map(|n| common::vr_of(&xml, n).to_string()).collect();
    let outputs = outputs.join(",");
    let v = version.to_string();
    let resources = root.join("resources");
    // FMI 2: a URI with a percent escape (the folder has a space); FMI 3: a native path.
    let escaped = resources.to_str().unwrap().replace(' ', "%20");
    let (here, wine_resources) = if version == 2 {
        (format!("file://{escaped}"), format!("file:///Z:{escaped}"))
    } else {
        (format!("{}/", resources.display()), format!("{}\\", windows_path(&resources)))
    };
    let (linux_folder, win_folder) =
        if version == 2 { ("linux64", "win64") } else { ("x86_64-linux", "x86_64-windows") };
    let args = [&guid, &unbalance, &outputs];

    let linux = host_rows(
        &format!("FMI {version} linux64"),
        Command::new(&hosts.0)
            .arg(&v)
            .arg(root.join(format!("binaries/{linux_folder}/tiltpad.so")))
            .arg(&here)
            .args(args)
            .output()
            .unwrap(),
    );

    let home = std::env::var("HOME").unwrap_or_else(|_| "/tmp".into());
    let start = std::time::Instant::now();
    let wine_out = Command::new(wine())
        .arg(&hosts.1)
        .arg(&v)
        .arg(windows_path(&root.join(format!("binaries/{win_folder}/tiltpad.dll"))))
        .arg(&wine_resources)
        .args(args)
        .env("WINEPREFIX", PathBuf::from(home).join(".cache/tiltpad/wine-prefix"))
        .env("WINEDEBUG", "-all")
        .env("WINEDLLOVERRIDES", "bcryptprimitives=n;mscoree,mshtml=")
        .output()
        .unwrap();
    let wine_seconds = start.elapsed().as_secs_f64();
    let windows = host_rows(&format!("FMI {version} win64 under Wine ({wine_resources})"), wine_out);

    // aarch64 under qemu-user, its libc from the cross sysroot. FMI 2 has no ARM folder: its
    // call sequence runs on the FMI 3 archive's aarch64 binary (one binary serves both versions).
    let arm_lib = if version == 2 {
        let r = package(3, "linux64,win64,aarch64-linux", dir);
        assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
        let arm_root = dir.join("unpacked-arm");
        common::unzip_stored(&dir.join("journal3.fmu"), &arm_root);
        arm_root.join("binaries/aarch64-linux/tiltpad.so")
    } else {
        root.join("binaries/aarch64-linux/tiltpad.so")
    };
    let start = std::time::Instant::now();
    let arm = host_rows(
        &format!("FMI {version} aarch64-linux under qemu"),
        Command::new("qemu-aarch64-static")
            .args(["-L", "/usr/aarch64-linux-gnu"])
            .arg(&hosts.2)
            .arg(&v)
            .arg(&arm_lib)
            .arg(&here)
            .args(args)
            .output()
            .unwrap(),
    );
    Runs { names, linux, windows, arm, seconds: (wine_seconds, start.elapsed().as_secs_f64()) }
}

#[test]
fn wine_and_qemu_runs_agree_with_linux64() {
    let Some(_) = cross_libraries() else { return };
    // A folder with a space, so that the FMI 2 resource URI carries a percent escape.
    let dir = common::scratch("platform-runs").join("fmu dir");
    std::fs::create_dir_all(&dir).unwrap();
    let hosts = hosts(&dir);
    for version in [2, 3] {
        let runs = run_platforms(version, &dir, &hosts);
        let moved = (runs.linux[99][0] - runs.linux[0][0]).abs();
        assert!(moved > 1e-9, "the journal did not move ({moved:e} m): the comparison would be empty");
        let cases =
            [("win64 (Wine)", &runs.windows, runs.seconds.0), ("aarch64-linux (qemu)", &runs.arm, runs.seconds.1)];
        for (name, other, seconds) in cases {
            let worst = worst_relative(&runs.linux, other);
            println!(
                "FMI {version}, {name} vs linux64, 100 steps ({seconds:.1} s): bit-identical {}",
                runs.linux == *other
            );
            for (n, w) in runs.names.iter().zip(&worst) {
                println!("  {n:20} {w:.2e}");
            }
            for (n, w) in runs.names.iter().zip(&worst) {
                assert!(*w <= 1e-9, "FMI {version}, {name}: {n} differs from linux64 by {w:e} of its size");
            }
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
