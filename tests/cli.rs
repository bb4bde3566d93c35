//! The `tiltpad coefficients` command through the real binary: output contracts and exit codes.

mod common;

use std::process::Command;

fn tiltpad(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_tiltpad"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

const FIVE: &str = "examples/five-pad-lbp.json";

#[test]
fn json_output_follows_the_contract() {
    let (code, out, err) = tiltpad(&["coefficients", FIVE, "--frequency-ratios", "0.5,2"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let op = &v["operating"];
    assert_eq!(op["speed_rpm"].as_f64().unwrap().round(), 7000.0);
    assert_eq!(op["load"][0].as_f64().unwrap(), 10670.0);
    let w = 10670.0;
    let s = op["sommerfeld"].as_f64().unwrap();
    assert!(s > 0.05 && s < 0.2);
    let eq = &v["equilibrium"];
    for key in ["x", "y", "eccentricity_ratio", "attitude_angle_deg"] {
        assert!(eq[key].is_number(), "{key}");
    }
    let pads = eq["pads"].as_array().unwrap();
    assert_eq!(pads.len(), 5);
    for p in pads {
        for key in ["pivot_angle_deg", "tilt", "min_film", "max_pressure", "load"] {
            assert!(p[key].is_number(), "{key}");
        }
    }
    let coefs = v["coefficients"].as_array().unwrap();
    let ratios: Vec<f64> = coefs.iter().map(|c| c["frequency_ratio"].as_f64().unwrap()).collect();
    assert_eq!(ratios, vec![0.5, 1.0, 2.0], "the synchronous entry is always present");
    let omega = 7000.0 * std::f64::consts::PI / 30.0;
    for c in coefs {
        for (dim, bar, factor) in [
            ("stiffness", "stiffness_dimensionless", 112e-6 / w),
            ("damping", "damping_dimensionless", 112e-6 * omega / w),
        ] {
            for r in 0..2 {
                for k in 0..2 {
                    let a = c[dim][r][k].as_f64().unwrap();
                    let b = c[bar][r][k].as_f64().unwrap();
                    assert!((a * factor - b).abs() <= 1e-9 * b.abs().max(1e-6), "{dim}[{r}][{k}]");
                }
            }
        }
    }
}

#[test]
fn sommerfeld_option_sets_the_load() {
    let (code, out, err) = tiltpad(&["coefficients", FIVE, "--sommerfeld", "0.5", "--speed-rpm", "5000"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(common::rel(v["operating"]["sommerfeld"].as_f64().unwrap(), 0.5) < 1e-12);
    assert_eq!(v["operating"]["speed_rpm"].as_f64().unwrap().round(), 5000.0);
}

#[test]
fn csv_and_table_formats() {
    let (code, out, _) = tiltpad(&["coefficients", FIVE, "--format", "csv", "--frequency-ratios", "0.25,0.5"]);
    assert_eq!(code, 0);
    let lines: Vec<&str> = out.lines().collect();
    assert!(lines[0].starts_with("frequency_ratio,kxx,kxy,kyx,kyy,bxx"));
    assert_eq!(lines.len(), 4);
    assert_eq!(lines[1].split(',').count(), 17);
    let (code, out, _) = tiltpad(&["coefficients", FIVE, "--format", "table"]);
    assert_eq!(code, 0);
    assert!(out.contains("e/Cp") && out.contains("kxx"));
}

#[test]
fn plot_writes_an_svg() {
    let path = std::env::temp_dir().join(format!("tiltpad-plot-{}.svg", std::process::id()));
    let (code, _, err) = tiltpad(&["coefficients", "examples/datum-pad.json", "--plot", path.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let svg = std::fs::read_to_string(&path).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("K(Λ)/K(1)") && svg.contains("kxx") && svg.contains("<polyline"));
    std::fs::remove_file(path).ok();
}

#[test]
fn every_example_runs() {
    for name in [
        "datum-pad.json",
        "five-pad-lbp.json",
        "four-pad-lop.json",
        "two-axial-groove.json",
        "elliptical.json",
        "five-pad-lbp-flexible.json",
    ] {
        let (code, _, err) = tiltpad(&["coefficients", &format!("examples/{name}")]);
        assert_eq!(code, 0, "{name}: {err}");
    }
}

#[test]
fn bad_input_exits_with_code_2_and_a_clear_message() {
    let cases: &[(&[&str], &str)] = &[
        (&["coefficients", "examples/missing.json"], "CONFIG"),
        (&["coefficients", FIVE, "--frequency-ratios", "0.5,abc"], "--frequency-ratios"),
        (&["coefficients", FIVE, "--frequency-ratios", "-1"], "--frequency-ratios"),
        (&["coefficients", FIVE, "--load", "-5"], "--load"),
        (&["coefficients", FIVE, "--speed-rpm", "NaN"], "--speed-rpm"),
        (&["coefficients", FIVE, "--speed-rpm", "0"], "--speed-rpm"),
        (&["coefficients", FIVE, "--sommerfeld", "0"], "--sommerfeld"),
        (&["coefficients", FIVE, "--load", "1", "--sommerfeld", "1"], "cannot be used with"),
        (&["coefficients", FIVE, "--format", "xml"], "invalid value"),
        (&["coefficients", FIVE, "--plot", "out.png"], "--plot"),
        (&["coefficients"], "CONFIG"),
    ];
    for (args, needle) in cases {
        let (code, out, err) = tiltpad(args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
        assert!(out.is_empty(), "{args:?} wrote to stdout");
    }
    // A malformed file names the field.
    let path = std::env::temp_dir().join(format!("tiltpad-bad-{}.json", std::process::id()));
    let text = std::fs::read_to_string(format!("{}/{FIVE}", env!("CARGO_MANIFEST_DIR")))
        .unwrap()
        .replace("\"preload\": 0.27", "\"preload\": 1.5");
    std::fs::write(&path, text).unwrap();
    let (code, _, err) = tiltpad(&["coefficients", path.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("pads.preload") && err.contains("1.5") && err.contains("[0, 1)"), "{err}");
    std::fs::remove_file(path).ok();
}

#[test]
fn a_load_the_film_cannot_carry_exits_with_code_1() {
    let (code, _, err) = tiltpad(&["coefficients", FIVE, "--load", "1e9"]);
    assert_eq!(code, 1, "{err}");
    assert!(err.starts_with("error:"), "{err}");
}

#[test]
fn simulate_writes_the_csv_contract_and_a_summary() {
    let path = std::env::temp_dir().join(format!("tiltpad-sim-{}.csv", std::process::id()));
    let (code, _, err) = tiltpad(&[
        "simulate",
        FIVE,
        "--duration",
        "0.005",
        "--output-interval",
        "0.001",
        "--unbalance",
        "1e-4",
        "--force",
        "y:200:58.3:30",
        "--output",
        path.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("real-time factor"), "{err}");
    let csv = std::fs::read_to_string(&path).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], "time,speed_rpm,x,y,vx,vy,fx,fy,pad1_tilt,pad2_tilt,pad3_tilt,pad4_tilt,pad5_tilt,min_film");
    assert_eq!(lines.len(), 1 + 6);
    let last: Vec<f64> = lines[6].split(',').map(|v| v.parse().unwrap()).collect();
    assert!((last[0] - 0.005).abs() < 1e-12 && (last[1] - 7000.0).abs() < 1e-6);
    assert!(last[6] < -10000.0, "film force carries the load: {}", last[6]);
    std::fs::remove_file(path).ok();
    // The linear models run through the same command.
    for model in ["kc", "synchronous"] {
        let (code, out, err) =
            tiltpad(&["simulate", FIVE, "--duration", "0.002", "--output-interval", "0.001", "--model", model]);
        assert_eq!(code, 0, "{model}: {err}");
        assert_eq!(out.lines().count(), 4);
    }
}

#[test]
fn simulate_rejects_bad_input_with_code_2() {
    let cases: &[(&[&str], &str)] = &[
        (&["simulate", FIVE, "--duration", "-1"], "--duration"),
        (&["simulate", FIVE, "--duration", "0.01", "--speed-profile", "0:1000,1:2000,0.5:3000"], "increasing"),
        (&["simulate", FIVE, "--duration", "0.01", "--speed-profile", "0:0,1:2000"], "speed > 0"),
        (&["simulate", FIVE, "--duration", "0.01", "--model", "magic"], "invalid value"),
        (&["simulate", FIVE, "--duration", "0.01", "--force", "z:1:2"], "--force"),
        (&["simulate", FIVE, "--duration", "0.01", "--rotor", "jeffcott"], "rotor.disk_mass"),
        (&["simulate", FIVE, "--duration", "0.01", "--mass", "-3"], "rotor.mass"),
        (&["simulate", FIVE, "--duration", "0.01", "--output-interval", "0"], "--output-interval"),
    ];
    for (args, needle) in cases {
        let (code, _, err) = tiltpad(args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}

#[test]
fn modes_reports_both_linear_models_and_thresholds() {
    let (code, out, err) = tiltpad(&["modes", "examples/five-pad-jeffcott.json", "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let models: Vec<&str> = v.as_array().unwrap().iter().map(|m| m["model"].as_str().unwrap()).collect();
    assert_eq!(models, ["synchronous", "kc"]);
    for m in v.as_array().unwrap() {
        let first = &m["modes"][0];
        // The Jeffcott rotor's first mode sits well below 7000 rpm (116.7 Hz).
        assert!(first["frequency_hz"].as_f64().unwrap() < 0.8 * 116.7);
        assert!(m["threshold_cross_coupling"].as_f64().unwrap() > 0.0);
    }
    let (code, out, _) = tiltpad(&["modes", "examples/five-pad-jeffcott.json"]);
    assert_eq!(code, 0);
    assert!(out.contains("threshold Q") && out.contains("log dec"));
}

#[test]
fn fmu_packaging_rejects_bad_input_with_code_2() {
    let dir = common::scratch("cli-fmu");
    let lib = common::fmu_library();
    let lib = lib.to_str().unwrap();
    let text = std::fs::read_to_string(format!("{}/{FIVE}", env!("CARGO_MANIFEST_DIR"))).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v.as_object_mut().unwrap().remove("operating");
    let no_op = dir.join("no-operating.json");
    std::fs::write(&no_op, v.to_string()).unwrap();
    let out = dir.join("x.fmu");
    let out = out.to_str().unwrap();
    let cases: &[(&[&str], &str)] = &[
        (
            &[
                "fmu",
                no_op.to_str().unwrap(),
                "--coupling",
                "journal",
                "--fmi-version",
                "2",
                "--out",
                out,
                "--library",
                lib,
            ],
            "operating",
        ),
        (
            &["fmu", FIVE, "--coupling", "journal", "--fmi-version", "2", "--out", out, "--library", "/nonexistent.so"],
            "--library",
        ),
        (&["fmu", FIVE, "--coupling", "journal", "--fmi-version", "4", "--out", out, "--library", lib], "fmi-version"),
        (&["fmu", FIVE, "--coupling", "shaft", "--fmi-version", "2", "--out", out, "--library", lib], "coupling"),
        (
            &["fmu", "missing.json", "--coupling", "bearing", "--fmi-version", "3", "--out", out, "--library", lib],
            "CONFIG",
        ),
    ];
    for (args, needle) in cases {
        let (code, _, err) = tiltpad(args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
    assert!(!std::path::Path::new(out).exists(), "no archive is written on bad input");
    // And a good one: the message names the GUID.
    let (code, _, err) =
        tiltpad(&["fmu", FIVE, "--coupling", "bearing", "--fmi-version", "3", "--out", out, "--library", lib]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("GUID {") && std::path::Path::new(out).is_file(), "{err}");
}
