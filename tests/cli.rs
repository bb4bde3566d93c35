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
    assert_eq!(lines[1].split(',').count(), 21);
    assert!(lines[0].ends_with(",power_loss,inlet_flow,side_flow,outlet_flow"), "{}", lines[0]);
    let (code, out, _) = tiltpad(&["coefficients", FIVE, "--format", "table"]);
    assert_eq!(code, 0);
    assert!(out.contains("e/Cp") && out.contains("kxx") && out.contains("power loss"));
}

#[test]
fn the_table_reads_without_decoding() {
    let (code, out, err) = tiltpad(&["coefficients", FIVE, "--format", "table", "--dimensionless"]);
    assert_eq!(code, 0, "{err}");
    // The whirl ratio is named, the synchronous row marked, tilt explained, no negative zeros.
    assert!(out.contains("ω/Ω") && out.contains("1 (sync)"), "{out}");
    assert!(out.contains("absolute, about the pivot"), "{out}");
    assert!(out.contains("dimensionless K Cp/W"), "{out}");
    assert!(!out.contains("-0.000") && !out.contains("-0.0 "), "{out}");
    assert!(!out.contains("seed") && !err.contains("seed"), "{out}");
    // Without --dimensionless only the SI block.
    let (_, out, _) = tiltpad(&["coefficients", FIVE, "--format", "table"]);
    assert!(!out.contains("dimensionless K Cp/W"));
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
fn every_example_runs_and_the_guide_names_it() {
    let root = env!("CARGO_MANIFEST_DIR");
    let guide = std::fs::read_to_string(format!("{root}/docs/guide.md")).unwrap();
    let mut names: Vec<String> = std::fs::read_dir(format!("{root}/examples"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".json"))
        .collect();
    names.sort();
    assert!(names.len() >= 8, "{names:?}");
    for name in &names {
        let (code, _, err) = tiltpad(&["coefficients", &format!("examples/{name}")]);
        assert_eq!(code, 0, "{name}: {err}");
        assert!(!err.contains("warning"), "{name}: {err}");
        assert!(guide.contains(&format!("`{name}`")), "docs/guide.md's example list does not name {name}");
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
    let pads = (1..=5).map(|k| format!("pad{k}_tilt")).collect::<Vec<_>>().join(",");
    let rates = (1..=5).map(|k| format!("pad{k}_tilt_rate")).collect::<Vec<_>>().join(",");
    let pivots = (1..=5).map(|k| format!("pad{k}_pivot")).collect::<Vec<_>>().join(",");
    assert_eq!(
        lines[0],
        format!(
            "time,speed_rpm,x,y,vx,vy,fx,fy,{pads},min_film,angle,{rates},{pivots},max_pressure,power_loss,inlet_flow,side_flow,outlet_flow,squeeze_flow"
        )
    );
    assert_eq!(lines.len(), 1 + 6);
    let header: Vec<&str> = lines[0].split(',').collect();
    let last: Vec<f64> = lines[6].split(',').map(|v| v.parse().unwrap()).collect();
    assert_eq!(last.len(), header.len());
    let col = |name: &str| last[header.iter().position(|h| *h == name).unwrap()];
    assert!((col("time") - 0.005).abs() < 1e-12 && (col("speed_rpm") - 7000.0).abs() < 1e-6);
    assert!(col("fx") < -10000.0, "film force carries the load: {}", col("fx"));
    // The rotor angle is the keyphasor: Ω t.
    assert!((col("angle") - 7000.0 * std::f64::consts::PI / 30.0 * 0.005).abs() < 1e-9, "{}", col("angle"));
    assert!(col("max_pressure") > 1e6 && col("pad1_pivot") == 0.0);
    // The films' mass balance inlet + squeeze = side + outlet, but for what Swift–Stieber does
    // not conserve (a few parts in 10⁴ here; `tests/time_domain_outputs.rs` follows an orbit).
    assert!(col("power_loss") > 100.0, "{}", col("power_loss"));
    let closure = (col("inlet_flow") + col("squeeze_flow") - col("side_flow") - col("outlet_flow")) / col("inlet_flow");
    assert!(closure.abs() < 5e-3, "{closure}");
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
        (&["simulate", FIVE, "--duration", "0.01", "--unbalance", "-1"], "--unbalance"),
        (&["simulate", FIVE, "--duration", "0.01", "--cross-coupling", "inf"], "--cross-coupling"),
        (&["simulate", FIVE, "--duration", "0.01", "--plot", "x.png"], "--plot"),
        (&["simulate", FIVE, "--duration", "0.01", "--speed-profile", "0:1000,1:2000,0.5:3000"], "increasing"),
        (&["simulate", FIVE, "--duration", "0.01", "--speed-profile", "0:0,1:2000"], "speed > 0"),
        (&["simulate", FIVE, "--duration", "0.01", "--model", "magic"], "invalid value"),
        (&["simulate", FIVE, "--duration", "0.01", "--force", "z:1:2"], "--force"),
        (&["simulate", FIVE, "--duration", "0.01", "--rotor", "jeffcott"], "rotor.disk_mass"),
        (&["simulate", FIVE, "--duration", "0.01", "--mass", "-3"], "--mass"),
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
    // Each mode is labelled: the disk moves most in the first two, one along x and one along y.
    assert!(out.contains("station") && out.contains("whirl") && out.contains("direction"), "{out}");
    let kc: Vec<&str> = out.split("kc bearing model").nth(1).unwrap().lines().collect();
    assert!(kc.iter().any(|l| l.trim_start().starts_with("1 ") && l.contains("disk")), "{out}");
    // Every listed format works: CSV has one row per mode and model.
    let (code, out, err) = tiltpad(&["modes", "examples/five-pad-jeffcott.json", "--format", "csv"]);
    assert_eq!(code, 0, "{err}");
    let lines: Vec<&str> = out.lines().collect();
    assert!(lines[0].starts_with("model,mode,frequency_hz,frequency_rpm,log_decrement"), "{out}");
    assert!(lines[1..].iter().all(|l| l.starts_with("synchronous,") || l.starts_with("kc,")), "{out}");
    assert!(lines.len() >= 5);
    // A rotor whose synchronous modes are all real says so instead of printing an empty table.
    let (code, out, _) = tiltpad(&["modes", FIVE]);
    assert_eq!(code, 0);
    assert!(out.contains("overdamped: no mode oscillates"), "{out}");
}

#[test]
fn options_a_command_does_not_use_are_refused() {
    for args in [
        &["modes", FIVE, "--unbalance", "1e-4"][..],
        &["modes", FIVE, "--duration", "1"][..],
        &["coefficients", FIVE, "--mass", "3"][..],
        &["sweep", FIVE, "--speed-rpm", "1000:2000:3", "--model", "kc"][..],
    ] {
        let (code, out, err) = tiltpad(args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains("unexpected argument"), "{args:?}: {err}");
        assert!(out.is_empty());
    }
}

/// Writes `text` as a bearing file in a scratch directory.
fn bearing_file(dir: &std::path::Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

fn five_pad_json() -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(format!("{}/{FIVE}", env!("CARGO_MANIFEST_DIR"))).unwrap()).unwrap()
}

#[test]
fn the_errors_a_newcomer_meets_name_what_they_wrote() {
    let dir = common::scratch("newcomer");
    // A JSON syntax error names the file, line and column.
    let text = std::fs::read_to_string(format!("{}/{FIVE}", env!("CARGO_MANIFEST_DIR"))).unwrap();
    let broken = text.replacen("\"length\": 0.06096,", "\"length\": 0.06096", 1);
    let path = bearing_file(&dir, "broken.json", &broken);
    let (code, _, err) = tiltpad(&["coefficients", &path]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains(&format!("{path}:5:3:")) && err.contains("not valid JSON"), "{err}");
    // An unknown key is located too.
    let mut v = five_pad_json();
    v["lubricant"]["colour"] = serde_json::json!("amber");
    let path = bearing_file(&dir, "colour.json", &serde_json::to_string_pretty(&v).unwrap());
    let (code, _, err) = tiltpad(&["coefficients", &path]);
    assert_eq!(code, 2);
    assert!(err.contains(&path) && err.contains("unknown field `colour`"), "{err}");

    // A value in the file is reported by its path in the file, with the file.
    let mut v = five_pad_json();
    v["operating"]["speed_rpm"] = serde_json::json!(-7000);
    let path = bearing_file(&dir, "speed.json", &v.to_string());
    for cmd in [&["coefficients", &path][..], &["modes", &path][..], &["simulate", &path, "--duration", "0.001"][..]] {
        let (code, _, err) = tiltpad(cmd);
        assert_eq!(code, 2, "{cmd:?}: {err}");
        assert!(err.contains("operating.speed_rpm") && err.contains(&path) && !err.contains("--speed-rpm"), "{err}");
    }
    // ... and a flag by its flag.
    let (code, _, err) = tiltpad(&["coefficients", FIVE, "--speed-rpm", "-5"]);
    assert_eq!(code, 2);
    assert!(err.contains("--speed-rpm") && !err.contains("operating.speed_rpm"), "{err}");

    // A negative load in the file is refused as the flag is.
    let mut v = five_pad_json();
    v["operating"]["load"] = serde_json::json!(-10670);
    let path = bearing_file(&dir, "load.json", &v.to_string());
    let (code, _, err) = tiltpad(&["coefficients", &path]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("operating.load") && err.contains("-10670") && err.contains("[Wx, Wy]"), "{err}");
    let (code, _, err) = tiltpad(&["coefficients", FIVE, "--load", "-10670"]);
    assert_eq!(code, 2);
    assert!(err.contains("--load"), "{err}");

    // simulate without a rotor says how to give one; --rotor rigid without a mass names --mass.
    let mut v = five_pad_json();
    v.as_object_mut().unwrap().remove("rotor");
    let path = bearing_file(&dir, "no-rotor.json", &v.to_string());
    let (code, _, err) = tiltpad(&["simulate", &path, "--duration", "0.001"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("\"rotor\" section") && err.contains("--rotor rigid --mass M"), "{err}");
    let (code, _, err) = tiltpad(&["simulate", &path, "--duration", "0.001", "--rotor", "rigid"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("`--mass`"), "{err}");
    let (code, _, err) = tiltpad(&["simulate", &path, "--duration", "0.001", "--rotor", "rigid", "--mass", "50"]);
    assert_eq!(code, 0, "{err}");

    // An archive that cannot be written blames --out, before anything is built.
    let (code, _, err) =
        tiltpad(&["fmu", FIVE, "--coupling", "journal", "--fmi-version", "2", "--out", "/nonexistent/x.fmu"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("`--out`") && !err.contains("CONFIG"), "{err}");
}

#[test]
fn implausible_values_are_computed_with_a_warning() {
    let dir = common::scratch("warnings");
    // A journal diameter given in millimetres.
    let mut v = five_pad_json();
    v["journal_diameter"] = serde_json::json!(101.6);
    let path = bearing_file(&dir, "mm.json", &v.to_string());
    let (code, out, err) = tiltpad(&["coefficients", &path]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("warning: journal_diameter = 101.6 m"), "{err}");
    let j: serde_json::Value = serde_json::from_str(&out).unwrap();
    let warnings: Vec<&str> = j["warnings"].as_array().unwrap().iter().map(|w| w.as_str().unwrap()).collect();
    assert!(warnings.iter().any(|w| w.contains("journal_diameter")), "{warnings:?}");
    assert!(warnings.iter().any(|w| w.contains("Sommerfeld number")), "{warnings:?}");
    // The shipped example is clean.
    let (_, out, err) = tiltpad(&["coefficients", FIVE]);
    assert!(!err.contains("warning"), "{err}");
    let j: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(j["warnings"].as_array().unwrap().len(), 0);
    // A heavy load: the film falls below Trumpler's limit and the pressure above babbitt's.
    let (code, _, err) = tiltpad(&["coefficients", FIVE, "--load", "60000"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("below Trumpler's design limit of 9.14 µm"), "{err}");
    assert!(err.contains("ASTM B23"), "{err}");
    // A laminar film far above the transition.
    let mut v = five_pad_json();
    v["turbulence"] = serde_json::json!("laminar");
    v["lubricant"]["viscosity"] = serde_json::json!(0.002);
    let path = bearing_file(&dir, "laminar.json", &v.to_string());
    let (code, _, err) = tiltpad(&["coefficients", &path, "--speed-rpm", "16000"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("asks for a laminar film"), "{err}");
}

#[test]
fn a_sweep_equals_coefficients_runs_at_each_speed() {
    let ratios = "0.5,2";
    let (code, out, err) = tiltpad(&["sweep", FIVE, "--speed-rpm", "3000:9000:4", "--frequency-ratios", ratios]);
    assert_eq!(code, 0, "{err}");
    let sweep: serde_json::Value = serde_json::from_str(&out).unwrap();
    let points = sweep["points"].as_array().unwrap();
    assert_eq!(points.len(), 4);
    for (p, rpm) in points.iter().zip(["3000", "5000", "7000", "9000"]) {
        let (code, out, _) = tiltpad(&["coefficients", FIVE, "--speed-rpm", rpm, "--frequency-ratios", ratios]);
        assert_eq!(code, 0);
        let single: serde_json::Value = serde_json::from_str(&out).unwrap();
        for key in ["operating", "equilibrium", "coefficients"] {
            assert_eq!(p[key], single[key], "{key} at {rpm} rpm");
        }
    }
    // Speeds as a list; CSV: one row per speed and whirl ratio.
    let (code, out, err) =
        tiltpad(&["sweep", FIVE, "--speed-rpm", "4000,8000", "--format", "csv", "--frequency-ratios", ratios]);
    assert_eq!(code, 0, "{err}");
    let lines: Vec<&str> = out.lines().collect();
    assert!(
        lines[0].starts_with("speed_rpm,load,sommerfeld,eccentricity_ratio,attitude_angle_deg,frequency_ratio,kxx")
    );
    assert_eq!(lines.len(), 1 + 2 * 3);
    assert!(lines[1].starts_with("4000,10670,") && lines[6].starts_with("8000,10670,"), "{out}");
    // The plot and the table.
    let svg = std::env::temp_dir().join(format!("tiltpad-sweep-{}.svg", std::process::id()));
    let (code, out, err) =
        tiltpad(&["sweep", FIVE, "--speed-rpm", "4000:8000:3", "--format", "table", "--plot", svg.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(out.matches("1 (sync)").count(), 3);
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("speed [rpm]") && text.contains("kxx synchronous") && text.contains("<polyline"));
    std::fs::remove_file(svg).ok();
    for (args, needle) in [
        (&["sweep", FIVE, "--speed-rpm", "2000:1000"][..], "--speed-rpm"),
        (&["sweep", FIVE, "--speed-rpm", "0:1000:3"][..], "--speed-rpm"),
        (&["sweep", FIVE, "--speed-rpm", "1000:2000:1"][..], "--speed-rpm"),
        (&["sweep", FIVE, "--speed-rpm", "1000,abc"][..], "--speed-rpm"),
    ] {
        let (code, _, err) = tiltpad(args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}

#[test]
fn simulate_plots_the_orbit_and_a_run_up_bode_plot() {
    let dir = common::scratch("simulate-plot");
    let (csv, svg) = (dir.join("run.csv"), dir.join("run.svg"));
    let (code, _, err) = tiltpad(&[
        "simulate",
        "examples/five-pad-jeffcott.json",
        "--model",
        "kc",
        "--duration",
        "0.3",
        "--speed-profile",
        "0:3000,0.3:5000",
        "--unbalance",
        "1e-4",
        "--output",
        csv.to_str().unwrap(),
        "--plot",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&svg).unwrap();
    for needle in ["orbit about the static equilibrium", "1x amplitude (0-peak) of the disk", "1x phase lag", "disk"] {
        assert!(text.contains(needle), "{needle}");
    }
    // The Jeffcott rotor's CSV carries the disk.
    let head = std::fs::read_to_string(&csv).unwrap();
    let header = head.lines().next().unwrap();
    assert!(header.contains(",angle,disk_x,disk_y,disk_vx,disk_vy,pad1_tilt_rate"), "{header}");
}

/// A run of more than 60 revolutions is drawn as per-revolution envelopes (a raw trace that long
/// is a solid band); every row stays in the CSV. A short run is drawn row by row.
#[test]
fn a_long_run_is_plotted_as_per_revolution_envelopes() {
    let dir = common::scratch("simulate-envelopes");
    let (csv, svg) = (dir.join("run.csv"), dir.join("run.svg"));
    let (code, _, err) = tiltpad(&[
        "simulate",
        FIVE,
        "--model",
        "kc",
        "--duration",
        "0.6",
        "--unbalance",
        "1e-4",
        "--output",
        csv.to_str().unwrap(),
        "--plot",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&svg).unwrap();
    for caption in
        ["displacement about the equilibrium (per-revolution max and min)", "film force on the journal (per-revolution"]
    {
        assert!(text.contains(caption), "{caption}");
    }
    // 0.6 s in 0.1 ms rows: every row in the CSV.
    assert_eq!(std::fs::read_to_string(&csv).unwrap().lines().count(), 6002);
    let (code, _, err) = tiltpad(&[
        "simulate",
        FIVE,
        "--model",
        "kc",
        "--duration",
        "0.05",
        "--output",
        csv.to_str().unwrap(),
        "--plot",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(!std::fs::read_to_string(&svg).unwrap().contains("per-revolution"));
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

#[test]
fn fmu_archives_are_byte_identical_for_the_same_inputs() {
    let dir = common::scratch("cli-fmu-identical");
    let lib = common::fmu_library();
    let lib = lib.to_str().unwrap();
    let paths: Vec<std::path::PathBuf> = (0..2).map(|k| dir.join(format!("j{k}.fmu"))).collect();
    for p in &paths {
        let args = [
            "fmu",
            FIVE,
            "--coupling",
            "journal",
            "--fmi-version",
            "2",
            "--out",
            p.to_str().unwrap(),
            "--library",
            lib,
        ];
        let (code, _, err) = tiltpad(&args);
        assert_eq!(code, 0, "{err}");
        // Written at different times: the archive carries fixed timestamps, not the clock's.
        std::thread::sleep(std::time::Duration::from_millis(1100));
    }
    let (a, b) = (std::fs::read(&paths[0]).unwrap(), std::fs::read(&paths[1]).unwrap());
    assert_eq!(a, b, "the same bearing file and library give different archives");
    // Stored entries, 1980-01-01 00:00 (DOS date 0x0021, time 0) in every local header.
    assert_eq!(&a[..4], b"PK\x03\x04");
    assert_eq!(u16::from_le_bytes([a[8], a[9]]), 0, "stored");
    assert_eq!((u16::from_le_bytes([a[10], a[11]]), u16::from_le_bytes([a[12], a[13]])), (0, 0x21));
    let root = dir.join("unpacked");
    common::unzip_stored(&paths[0], &root);
    for f in
        ["modelDescription.xml", "binaries/linux64/tiltpad.so", "resources/bearing.json", "documentation/index.html"]
    {
        assert!(root.join(f).is_file(), "{f} missing");
    }
}

/// An output into a folder that does not exist is bad input, found before anything is computed
/// (exit 2 at once; issue 24: it failed with exit 1 after the computation).
#[test]
fn outputs_into_a_missing_folder_are_refused_before_computing() {
    let missing = std::env::temp_dir().join(format!("tiltpad-no-such-folder-{}", std::process::id()));
    let plot = missing.join("plot.svg");
    let csv = missing.join("run.csv");
    let runs: [Vec<&str>; 4] = [
        vec!["simulate", FIVE, "--duration", "10", "--plot", plot.to_str().unwrap()],
        vec!["simulate", FIVE, "--duration", "10", "--output", csv.to_str().unwrap()],
        vec!["sweep", FIVE, "--speed-rpm", "3000:9000:50", "--plot", plot.to_str().unwrap()],
        vec!["coefficients", FIVE, "--plot", plot.to_str().unwrap()],
    ];
    for args in runs {
        let (code, out, err) = tiltpad(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains("does not exist"), "{err}");
        // Refused before the run: no CSV header, no progress, no summary line.
        assert!(out.is_empty() && !err.contains("real-time factor"), "{out}{err}");
    }
}

/// `tiltpad unbalance` equals the steady 1x response of the KC model in the time domain (the
/// same linear model, integrated): the rigid 50 kg rotor of the five-pad example at 7000 rpm with
/// 1e-4 kg m, settled for 40 ms, then x and y projected on cos/sin of the rotor angle over 10
/// revolutions. Observed agreement 3.6e-4 of the amplitude and 0.024 deg (the integrator's
/// tolerance and the settling left over); bounds 1e-3 and 0.075 deg.
#[test]
fn the_unbalance_response_equals_the_kc_time_domain() {
    use tiltpad::dynamics::*;
    let (code, out, err) =
        tiltpad(&["unbalance", FIVE, "--speed-rpm", "7000", "--unbalance", "1e-4", "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let j = &v["rows"][0]["journal"];
    let amp = |k: &str| j[k].as_f64().unwrap();
    let b = common::example("five-pad-lbp.json");
    let rotor = Rotor { unbalance: 1e-4, ..Rotor::rigid(50.0) };
    let w = 7000.0 * std::f64::consts::PI / 30.0;
    let inputs =
        Inputs { speed: SpeedProfile::Constant(w), static_load: [10670.0, 0.0], external: [0.0; 2], harmonics: vec![] };
    let mut sim = Simulation::new(b, rotor, ModelKind::Kc, inputs, Settings::default()).unwrap();
    let (x0, y0) = (sim.equilibrium().x, sim.equilibrium().y);
    let period = 2.0 * std::f64::consts::PI / w;
    sim.step(0.04).unwrap();
    let n = 10 * 64;
    let (mut m, t0) = ([0.0f64; 4], sim.state().time);
    for _ in 0..n {
        sim.step(period / 64.0).unwrap();
        let phi = w * sim.state().time;
        let (s, c) = phi.sin_cos();
        let (x, y) = (sim.state().journal[0] - x0, sim.state().journal[1] - y0);
        for (acc, v) in m.iter_mut().zip([x * c, x * s, y * c, y * s]) {
            *acc += 2.0 * v / n as f64;
        }
    }
    assert!(sim.state().time - t0 > 9.9 * period);
    // x = A cos(φ − lag_x), y = B cos(φ − 90° − lag_y).
    let (ax, lag_x) = (m[0].hypot(m[1]), m[1].atan2(m[0]).to_degrees().rem_euclid(360.0));
    let (ay, lag_y) = (m[2].hypot(m[3]), ((-m[2]).atan2(m[3])).to_degrees().rem_euclid(360.0));
    println!(
        "unbalance: x {:.6e} m at {:.3} deg, y {:.6e} m at {:.3} deg; KC time domain: x {ax:.6e} at {lag_x:.3}, y {ay:.6e} at {lag_y:.3}",
        amp("x_amplitude"),
        amp("x_lag_deg"),
        amp("y_amplitude"),
        amp("y_lag_deg")
    );
    assert!(common::rel(ax, amp("x_amplitude")) < 1e-3 && common::rel(ay, amp("y_amplitude")) < 1e-3);
    let dphase = |a: f64, b: f64| ((a - b + 180.0).rem_euclid(360.0) - 180.0).abs();
    assert!(dphase(lag_x, amp("x_lag_deg")) < 0.075 && dphase(lag_y, amp("y_lag_deg")) < 0.075);
}

#[test]
fn a_load_the_film_cannot_carry_says_so_with_the_value() {
    // 1e8 N on the five-pad bearing at 7000 rpm: Sommerfeld number 1e-5, a hundredth of the
    // smallest of working bearings; the pads find no moment balance.
    let (code, _, err) = tiltpad(&["coefficients", FIVE, "--load", "1e8"]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("the load of 1.0000e8 N exceeds what the film can carry at 7000 rpm"), "{err}");
    assert!(!err.contains("0 iterations"), "{err}");
}

#[test]
fn an_unbalance_of_kilograms_is_warned_about_where_it_enters() {
    let csv = std::env::temp_dir().join(format!("tiltpad-unbalance-kg-{}.csv", std::process::id()));
    let (code, _, err) =
        tiltpad(&["simulate", FIVE, "--duration", "1e-4", "--unbalance", "0.5", "--output", csv.to_str().unwrap()]);
    std::fs::remove_file(&csv).ok();
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("warning: --unbalance = 0.5") && err.contains("kg m"), "{err}");
    let (code, _, err) = tiltpad(&["unbalance", FIVE, "--speed-rpm", "3000:7000:3", "--unbalance", "0.5"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("warning: --unbalance = 0.5"), "{err}");
    let (_, _, err) = tiltpad(&["unbalance", FIVE, "--speed-rpm", "3000:7000:3", "--unbalance", "1e-4"]);
    assert!(!err.contains("--unbalance ="), "{err}");
}

#[test]
fn every_plot_draws_in_the_one_palette_and_says_what_it_shows() {
    let allowed: Vec<String> = tiltpad::palette::svg_colours()
        .iter()
        .chain(std::iter::once(&[255, 255, 255]))
        .map(|c| format!("{:02X}{:02X}{:02X}", c[0], c[1], c[2]))
        .collect();
    let dir = std::env::temp_dir().join(format!("tiltpad-palette-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let svg = |name: &str| dir.join(name).to_str().unwrap().to_string();
    let runs: Vec<Vec<String>> = vec![
        vec!["coefficients".into(), FIVE.into(), "--plot".into(), svg("ratios.svg")],
        vec![
            "sweep".into(),
            FIVE.into(),
            "--speed-rpm".into(),
            "5000:7000:3".into(),
            "--plot".into(),
            svg("sweep.svg"),
        ],
        vec![
            "simulate".into(),
            FIVE.into(),
            "--duration".into(),
            "0.01".into(),
            "--unbalance".into(),
            "1e-4".into(),
            "--output".into(),
            svg("run.csv"),
            "--plot".into(),
            svg("time.svg"),
        ],
        vec![
            "simulate".into(),
            "examples/five-pad-jeffcott.json".into(),
            "--duration".into(),
            "0.05".into(),
            "--speed-profile".into(),
            "0:6000,0.05:7000".into(),
            "--unbalance".into(),
            "1e-4".into(),
            "--output".into(),
            svg("runup.csv"),
            "--plot".into(),
            svg("runup.svg"),
        ],
        vec![
            "unbalance".into(),
            "examples/five-pad-jeffcott.json".into(),
            "--speed-rpm".into(),
            "3000:9000:5".into(),
            "--unbalance".into(),
            "1e-4".into(),
            "--plot".into(),
            svg("bode.svg"),
        ],
    ];
    for args in &runs {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let (code, _, err) = tiltpad(&args);
        assert_eq!(code, 0, "{args:?}: {err}");
    }
    for name in ["ratios.svg", "sweep.svg", "time.svg", "runup.svg", "bode.svg"] {
        let text = std::fs::read_to_string(dir.join(name)).unwrap();
        for (i, _) in text.match_indices("=\"#") {
            let hex = text[i + 3..i + 9].to_ascii_uppercase();
            assert!(allowed.contains(&hex), "{name}: colour #{hex} is not in tiltpad::palette");
        }
    }
    let read = |name: &str| std::fs::read_to_string(dir.join(name)).unwrap();
    // The coefficient ratios say what they are ratios of; the amplitudes which amplitude.
    assert!(read("ratios.svg").contains("at Λ = 1:") && read("ratios.svg").contains("MN/m"));
    assert!(read("runup.svg").contains("0-peak") && read("bode.svg").contains("0-peak"));
    // The run-up's 1x panels: one station's colour, x and y by the line (both named).
    let runup = read("runup.svg");
    assert!(runup.contains("disk x") && runup.contains("disk y"), "run-up legends name station and axis");
    std::fs::remove_dir_all(&dir).ok();
}

/// In `simulate --plot`, every legend entry is drawn in its trace's line style: for each colour,
/// the legend's samples (the plot's only 2-px lines, 18 px long, dashed ones in pieces) have the
/// same styles, solid or dashed, as the traces of that colour (1-px lines: a solid trace one
/// polyline of many points, a dashed one many short pieces).
#[test]
fn simulate_plot_legends_use_their_traces_line_styles() {
    let dir = common::scratch("legend-styles");
    let (csv, svg) = (dir.join("run.csv"), dir.join("time.svg"));
    let (code, _, err) = tiltpad(&[
        "simulate",
        "examples/five-pad-jeffcott.json",
        "--duration",
        "0.02",
        "--unbalance",
        "1e-4",
        "--output",
        csv.to_str().unwrap(),
        "--plot",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&svg).unwrap();
    use std::collections::{BTreeMap, BTreeSet};
    // colour -> (legend rows: y -> pieces, trace styles)
    let mut legend: BTreeMap<String, BTreeMap<i64, usize>> = BTreeMap::new();
    let mut traces: BTreeMap<String, BTreeSet<&str>> = BTreeMap::new();
    for line in text.lines().filter(|l| l.starts_with("<polyline")) {
        let attr = |name: &str| line.split(&format!("{name}=\"")).nth(1).and_then(|t| t.split('"').next());
        let (Some(colour), Some(width), Some(points)) = (attr("stroke"), attr("stroke-width"), attr("points")) else {
            continue;
        };
        let pts: Vec<(f64, f64)> = points
            .split_whitespace()
            .filter_map(|p| p.split_once(',').and_then(|(x, y)| Some((x.parse().ok()?, y.parse().ok()?))))
            .collect();
        if colour == "#000000" || pts.len() < 2 {
            continue;
        }
        match width {
            "2" => *legend.entry(colour.into()).or_default().entry(pts[0].1 as i64).or_default() += 1,
            "1" => {
                let style = if pts.len() > 2 { "solid" } else { "dashed" };
                traces.entry(colour.into()).or_default().insert(style);
            }
            _ => {}
        }
    }
    assert!(!legend.is_empty(), "no legend samples in {}", svg.display());
    let mut dashed = 0;
    for (colour, rows) in &legend {
        let styles: BTreeSet<&str> = rows.values().map(|&n| if n > 1 { "dashed" } else { "solid" }).collect();
        dashed += styles.contains("dashed") as usize;
        let drawn = traces.get(colour).cloned().unwrap_or_default();
        assert_eq!(styles, drawn, "colour {colour}: legend styles {styles:?}, traces {drawn:?}");
    }
    assert!(dashed > 0, "the plot has dashed traces (y, fy) and their legend entries are dashed: {legend:?}");
    std::fs::remove_dir_all(&dir).ok();
}
