//! A recording saved by `tiltpad simulate --rerun save=...` read back with rerun-sdk of the same
//! version: the entities exist, the row counts follow the decimation, the logged journal positions
//! equal the CSV of the same run, and `rerun rrd verify` passes. Feature `rerun`; the reader comes
//! from `tests/python/requirements-rerun.txt` (installed by `.ci/run`).
#![cfg(feature = "rerun")]

mod common;

use std::process::Command;

fn python() -> String {
    common::python("TILTPAD_RERUN_PYTHON", "requirements-rerun.txt", "venv-rerun")
}

#[test]
fn a_saved_recording_reads_back_with_the_csv_values_and_verifies() {
    let dir = common::scratch("rerun");
    let (csv, rrd) = (dir.join("run.csv"), dir.join("run.rrd"));
    let out = Command::new(env!("CARGO_BIN_EXE_tiltpad"))
        .args(["simulate", &format!("{}/examples/five-pad-lbp.json", env!("CARGO_MANIFEST_DIR"))])
        .args(["--duration", "0.02", "--output-interval", "1e-4", "--unbalance", "2e-3"])
        .args(["--speed-profile", "0:7000,0.02:7500", "--rerun-rate", "2000", "--output"])
        .arg(&csv)
        .arg("--rerun")
        .arg(format!("save={}", rrd.display()))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(err.contains("every 5 output row(s)"), "{err}");
    let py = python();
    let read = Command::new(&py)
        .arg(format!("{}/tests/python/rerun_read.py", env!("CARGO_MANIFEST_DIR")))
        .args([rrd.to_str().unwrap(), csv.to_str().unwrap(), "5", "5", "nonlinear"])
        .output()
        .unwrap();
    let text = format!("{}{}", String::from_utf8_lossy(&read.stdout), String::from_utf8_lossy(&read.stderr));
    assert!(read.status.success(), "{text}");
    println!("{}", text.trim());
    let rerun = std::path::Path::new(&py).with_file_name("rerun");
    let verify = Command::new(rerun).args(["rrd", "verify"]).arg(&rrd).env("RERUN_ANALYTICS", "0").output().unwrap();
    let vtext = format!("{}{}", String::from_utf8_lossy(&verify.stdout), String::from_utf8_lossy(&verify.stderr));
    assert!(verify.status.success() && vtext.contains("verified without error"), "{vtext}");
}

/// A run-up of the Jeffcott rotor through 4000 and 5000 rpm: the disk's orbit and series are
/// recorded, and the event log has a handful of events (the start, the change starting, the
/// 1000 rpm marks), not one per percent of speed.
#[test]
fn a_run_up_recording_tells_the_speed_in_a_few_events() {
    let dir = common::scratch("rerun-run-up");
    let (csv, rrd) = (dir.join("run.csv"), dir.join("run.rrd"));
    let out = Command::new(env!("CARGO_BIN_EXE_tiltpad"))
        .args(["simulate", &format!("{}/examples/five-pad-jeffcott.json", env!("CARGO_MANIFEST_DIR"))])
        .args(["--duration", "0.3", "--output-interval", "2e-4", "--unbalance", "1e-4"])
        .args(["--speed-profile", "0:3000,0.3:5500", "--output"])
        .arg(&csv)
        .arg("--rerun")
        .arg(format!("save={}", rrd.display()))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    let text = read_back(&rrd, csv.to_str().unwrap(), 5, "nonlinear");
    println!("{text}");
    let events: usize = text.split("\"events\": ").nth(1).and_then(|t| t.split(',').next()?.parse().ok()).unwrap();
    // The start, "changing from 3000 rpm", "passes 4000 rpm", "passes 5000 rpm".
    assert_eq!(events, 4, "{text}");
}

/// `rerun_read.py` on a recording of run `run`, against the CSV `csv` of every state streamed
/// (`count` = 1), or without one (`csv` = "-": every series has `count` rows), and `rerun rrd
/// verify`.
fn read_back(rrd: &std::path::Path, csv: &str, count: usize, run: &str) -> String {
    let py = python();
    let read = Command::new(&py)
        .arg(format!("{}/tests/python/rerun_read.py", env!("CARGO_MANIFEST_DIR")))
        .args([rrd.to_str().unwrap(), csv, &count.to_string(), "5", run])
        .output()
        .unwrap();
    let text = format!("{}{}", String::from_utf8_lossy(&read.stdout), String::from_utf8_lossy(&read.stderr));
    assert!(read.status.success(), "{text}");
    let rerun = std::path::Path::new(&py).with_file_name("rerun");
    let verify = Command::new(rerun).args(["rrd", "verify"]).arg(rrd).env("RERUN_ANALYTICS", "0").output().unwrap();
    let vtext = format!("{}{}", String::from_utf8_lossy(&verify.stdout), String::from_utf8_lossy(&verify.stderr));
    assert!(verify.status.success() && vtext.contains("verified without error"), "{vtext}");
    text.trim().to_string()
}

/// The FMU built with its `rerun` feature streams a run when `rerun_target` names a file: one
/// row per step in every series, the journal positions those the host reads, the speed change as
/// an event. The library is built here (`cargo build -p tiltpad-fmu --features rerun`) and copied
/// aside, so that the other tests' default FMU library is untouched.
#[test]
fn the_fmu_streams_a_run_to_rerun() {
    use common::fmi::{Fmu2, OK, unpack_with};
    let dir = common::scratch("rerun-fmu");
    let target = std::env::var("CARGO_TARGET_DIR").unwrap_or_else(|_| format!("{}/target", env!("CARGO_MANIFEST_DIR")));
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = Command::new(cargo)
        .args(["build", "--quiet", "--release", "-p", "tiltpad-fmu", "--features", "rerun"])
        .env("CARGO_TARGET_DIR", &target)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let lib = dir.join("libtiltpad_fmu_rerun.so");
    std::fs::copy(format!("{target}/release/libtiltpad_fmu.so"), &lib).unwrap();
    let u = unpack_with("five-pad-lbp.json", "journal", 2, &lib);
    assert!(u.xml.contains("name=\"rerun_target\""), "the rerun build declares rerun_target");
    let f = Fmu2::new(&u);
    let rrd = dir.join("fmu.rrd");
    assert_eq!(f.set_string("rerun_target", &format!("save={}", rrd.display())), OK, "{}", f.messages());
    assert_eq!(f.set("unbalance", 2e-3), OK);
    f.init();
    let csv_path = dir.join("fmu.csv");
    let mut csv = String::from("time,x,y\n");
    let (n, h) = (60, 1e-4);
    for k in 0..n {
        if k == 30 {
            let w = f.get(&["speed"])[0];
            assert_eq!(f.set("speed", 1.05 * w), OK);
        }
        assert_eq!(f.step(k as f64 * h, h), OK, "{}", f.messages());
        let v = f.get(&["journal_x", "journal_y"]);
        csv.push_str(&format!("{},{:.9e},{:.9e}\n", (k + 1) as f64 * h, v[0], v[1]));
    }
    assert_eq!(f.call0("fmi2Terminate"), OK);
    drop(f);
    std::fs::write(&csv_path, csv).unwrap();
    println!("{}", read_back(&rrd, csv_path.to_str().unwrap(), 1, "fmu"));
}

/// `tiltpad ros2 --rerun save=...` records every state it publishes.
#[cfg(feature = "ros2")]
#[test]
fn the_ros2_node_streams_to_rerun() {
    let dir = common::scratch("rerun-ros2");
    let rrd = dir.join("node.rrd");
    let out = Command::new(env!("CARGO_BIN_EXE_tiltpad"))
        .args(["ros2", &format!("{}/examples/five-pad-lbp.json", env!("CARGO_MANIFEST_DIR"))])
        .args(["--loopback", "--as-fast-as-possible", "--rate", "1000", "--duration", "0.05", "--rerun"])
        .arg(format!("save={}", rrd.display()))
        .env("ROS_DOMAIN_ID", (150 + std::process::id() % 50).to_string())
        .env("RUST_LOG", "off")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    // "... N publications": one state streamed per publication.
    let published: usize = err
        .split(" publications")
        .next()
        .and_then(|s| s.rsplit(' ').next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("no publication count in: {err}"));
    assert!(published >= 50, "{err}");
    println!("{}", read_back(&rrd, "-", published, "nonlinear"));
}

/// The demonstration's three recordings (`cargo run --features rerun --example demonstration --
/// --rerun save=...`), checked as a person would look at them (`rerun_demo_check.py`): every
/// model's orbit spans both axes, the summary is there, no flat series and none for a quantity a
/// model does not compute, the Campbell and log-decrement plots present. The example is built
/// here with this test's features.
#[test]
fn the_demonstration_recordings_show_what_the_models_disagree_on() {
    let dir = common::scratch("rerun-demo");
    let target = std::env::var("CARGO_TARGET_DIR").unwrap_or_else(|_| format!("{}/target", env!("CARGO_MANIFEST_DIR")));
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let features = if cfg!(feature = "ros2") { "ros2,rerun" } else { "rerun" };
    let out = Command::new(cargo)
        .args(["build", "--quiet", "--release", "-p", "tiltpad", "--example", "demonstration", "--features", features])
        .env("CARGO_TARGET_DIR", &target)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let run = Command::new(format!("{target}/release/examples/demonstration"))
        .arg(&dir)
        .arg("--rerun")
        .arg(format!("save={}", dir.join("demo.rrd").display()))
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(run.status.success(), "{stdout}{}", String::from_utf8_lossy(&run.stderr));
    assert!(stdout.contains("decays (stable)") && stdout.contains("grows (unstable)"), "{stdout}");
    // KC's steady orbit against the nonlinear model's: within 2 % in the small forced case, more
    // than 5 % apart in the large one (the film is no longer linear in the motion).
    let kc_change = |case: &str| -> f64 {
        let part = stdout.split(case).nth(1).unwrap_or_else(|| panic!("no case {case}: {stdout}"));
        let line = part.lines().find(|l| l.trim_start().starts_with("KC:")).unwrap();
        line.split('(').nth(1).and_then(|t| t.split(" %").next()).and_then(|v| v.parse().ok()).unwrap()
    };
    let (small, large) = (kc_change("(a) subsynchronous"), kc_change("(a) large amplitude"));
    assert!(small.abs() < 2.0 && large.abs() > 5.0, "KC vs nonlinear: {small} %, {large} %\n{stdout}");
    // The measured log decrements agree with the linear models' in sign and within 20 %.
    for line in stdout.lines().filter(|l| l.contains("measured log decrement")) {
        let number = |t: &str| -> f64 { t.trim().trim_end_matches(')').parse().unwrap_or(f64::NAN) };
        let measured = number(line.split("decrement ").nth(1).and_then(|t| t.split(' ').next()).unwrap_or(""));
        let linear = number(line.rsplit(": ").next().unwrap_or(""));
        assert!(measured * linear > 0.0 && (measured / linear - 1.0).abs() < 0.2, "{line}");
    }
    let files: Vec<String> = ["subsynchronous", "large", "threshold"]
        .iter()
        .map(|c| dir.join(format!("demo-{c}.rrd")).display().to_string())
        .collect();
    let check = Command::new(python())
        .arg(format!("{}/tests/python/rerun_demo_check.py", env!("CARGO_MANIFEST_DIR")))
        .args(&files)
        .output()
        .unwrap();
    let text = format!("{}{}", String::from_utf8_lossy(&check.stdout), String::from_utf8_lossy(&check.stderr));
    assert!(check.status.success(), "{text}");
    println!("{}", text.trim());
}
