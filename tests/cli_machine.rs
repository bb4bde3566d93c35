//! `tiltpad modes` and `simulate` on machine files (a rotor of matrices on its bearings,
//! examples/machine/): the two-bearing form of the Jeffcott example shares its weight equally and
//! has the Jeffcott rotor's modes; the one-bearing Jeffcott rotor written as matrices runs as the
//! Jeffcott example does, and so does the two-bearing form at both its bearings; bad machine
//! files are refused by field and file.

use std::process::Command;

fn tiltpad(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_tiltpad"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// (model, frequency_hz, log_decrement) of every mode of `modes --format csv`.
fn modes_csv(file: &str) -> Vec<(String, f64, f64)> {
    let (code, out, err) = tiltpad(&["modes", file, "--format", "csv"]);
    assert_eq!(code, 0, "{err}");
    out.lines()
        .skip(1)
        .map(|l| {
            let c: Vec<&str> = l.split(',').collect();
            (c[0].to_string(), c[2].parse().unwrap(), c[4].parse().unwrap())
        })
        .collect()
}

#[test]
fn the_symmetric_rotor_on_two_bearings_has_the_jeffcott_modes_and_shares_its_weight() {
    let (code, out, err) = tiltpad(&["modes", "examples/machine/symmetric-two-bearings.json"]);
    assert_eq!(code, 0, "{err}");
    // Gravity (m_j + M_d / 2) g = 10670 N on each bearing, as the Jeffcott example's load.
    assert!(out.contains("node 0: [10670.0, 0.0] N, node 2: [10670.0, 0.0] N"), "{out}");
    let two = modes_csv("examples/machine/symmetric-two-bearings.json");
    let jeffcott: Vec<_> =
        modes_csv("examples/five-pad-jeffcott.json").into_iter().filter(|m| m.0 == "synchronous").collect();
    assert!(!jeffcott.is_empty());
    for (_, f, d) in &jeffcott {
        // The symmetric modes are the Jeffcott rotor's (printed to 6 decimals).
        assert!(
            two.iter().any(|(m, g, e)| m == "synchronous" && (g - f).abs() <= 2e-6 && (e - d).abs() <= 2e-6),
            "{f} Hz {d} not in {two:?}"
        );
    }
    // The KC model on both bearings (pad DOFs kept) has the Jeffcott rotor's KC modes too: the
    // eigenvalues agree to 5e-10 (tests/several_bearings.rs); printed to 6 decimals, 2e-6.
    let kc: Vec<_> = modes_csv("examples/five-pad-jeffcott.json").into_iter().filter(|m| m.0 == "kc").collect();
    assert!(!kc.is_empty());
    for (_, f, d) in &kc {
        assert!(
            two.iter().any(|(m, g, e)| m == "kc" && (g - f).abs() <= 2e-6 && (e - d).abs() <= 2e-6),
            "KC {f} Hz {d} not in {two:?}"
        );
    }
}

#[test]
fn the_jeffcott_rotor_as_matrices_runs_as_the_jeffcott_example() {
    let common = ["--duration", "0.01", "--output-interval", "0.001"];
    let (c1, m, e1) = tiltpad(&[&["simulate", "examples/machine/jeffcott-one-bearing.json"][..], &common].concat());
    let (c2, j, e2) =
        tiltpad(&[&["simulate", "examples/five-pad-jeffcott.json", "--unbalance", "1e-3"][..], &common].concat());
    assert!(c1 == 0 && c2 == 0, "{e1} {e2}");
    let header: Vec<&str> = m.lines().next().unwrap().split(',').collect();
    let jheader: Vec<&str> = j.lines().next().unwrap().split(',').collect();
    assert!(header.contains(&"node1_x") && header.contains(&"node1_vy"), "{header:?}");
    let pairs = [("x", "x"), ("y", "y"), ("node1_x", "disk_x"), ("node1_y", "disk_y"), ("fx", "fx")];
    for (a, b) in m.lines().zip(j.lines()).skip(1) {
        let (a, b): (Vec<f64>, Vec<f64>) =
            (a.split(',').map(|v| v.parse().unwrap()).collect(), b.split(',').map(|v| v.parse().unwrap()).collect());
        for (p, q) in pairs {
            let (i, k) = (header.iter().position(|h| *h == p).unwrap(), jheader.iter().position(|h| *h == q).unwrap());
            // Written to 10 (forces 7) significant digits; the runs differ by rounding only.
            assert!((a[i] - b[k]).abs() <= 1e-8 * b[k].abs().max(1e-6), "{p}: {} against {}", a[i], b[k]);
        }
    }
}

#[test]
fn the_symmetric_rotor_on_two_bearings_runs_as_the_jeffcott_example_at_both() {
    let common = ["--duration", "0.01", "--output-interval", "0.001"];
    let (c1, two, e1) = tiltpad(&[&["simulate", "examples/machine/symmetric-two-bearings.json"][..], &common].concat());
    let (c2, j, e2) =
        tiltpad(&[&["simulate", "examples/five-pad-jeffcott.json", "--unbalance", "1e-3"][..], &common].concat());
    assert!(c1 == 0 && c2 == 0, "{e1} {e2}");
    let header: Vec<&str> = two.lines().next().unwrap().split(',').collect();
    let jheader: Vec<&str> = j.lines().next().unwrap().split(',').collect();
    for c in ["node0_x", "node2_x", "node1_x", "b0_fx", "b2_fx", "b0_min_film", "b2_pad5_tilt", "b2_squeeze_flow"] {
        assert!(header.contains(&c), "{c} not in {header:?}");
    }
    // Both bearings' journals and films as the Jeffcott example's one (the orbit is 1e-2 Cp):
    // the runs differ by the integrator's error at rtol 1e-6 in two assemblies, observed 3.8e-12
    // m (3.4e-8 Cp) on positions, 0.12 N (1.1e-5) on forces, 3.7e-11 rad on tilts; allowed
    // about four times that.
    let pairs = [
        ("node0_x", "x", 1.5e-11),
        ("node0_y", "y", 1.5e-11),
        ("node2_x", "x", 1.5e-11),
        ("node2_y", "y", 1.5e-11),
        ("b0_fx", "fx", 0.5),
        ("b2_fx", "fx", 0.5),
        ("b2_fy", "fy", 0.5),
        ("b2_pad1_tilt", "pad1_tilt", 1.5e-10),
    ];
    let rows = two.lines().zip(j.lines()).skip(1);
    let mut n = 0;
    for (a, b) in rows {
        let (a, b): (Vec<f64>, Vec<f64>) =
            (a.split(',').map(|v| v.parse().unwrap()).collect(), b.split(',').map(|v| v.parse().unwrap()).collect());
        for (p, q, tol) in pairs {
            let (i, k) = (header.iter().position(|h| *h == p).unwrap(), jheader.iter().position(|h| *h == q).unwrap());
            assert!((a[i] - b[k]).abs() <= tol, "{p}: {} against {}", a[i], b[k]);
        }
        n += 1;
    }
    assert_eq!(n, 11);
}

#[test]
fn bad_machine_files_name_the_field_and_the_file() {
    let dir = std::env::temp_dir().join(format!("tiltpad-machine-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let examples = format!("{}/examples", env!("CARGO_MANIFEST_DIR"));
    let write = |name: &str, v: serde_json::Value| {
        let p = dir.join(name);
        std::fs::write(&p, v.to_string()).unwrap();
        p.display().to_string()
    };
    let matrices = format!("{examples}/machine/symmetric-rotor-matrices.json");
    let bearing = format!("{examples}/five-pad-jeffcott.json");
    let machine = |rotor: serde_json::Value, bearings: serde_json::Value| serde_json::json!({"rotor": rotor, "bearings": bearings, "operating": {"speed_rpm": 7000}});
    let cases = [
        (
            machine(serde_json::json!({"kind": "matrices", "file": matrices}), serde_json::json!({"7": bearing})),
            "bearings.\"7\"",
            "0 to 2",
        ),
        (
            machine(
                serde_json::json!({"kind": "matrices", "file": matrices, "unbalance": [{"node": 1, "magnitude": -1}]}),
                serde_json::json!({"0": bearing, "2": bearing}),
            ),
            "rotor.unbalance[0].magnitude",
            "≥ 0",
        ),
        (
            machine(
                serde_json::json!({"kind": "matrices", "file": matrices, "mass": 3}),
                serde_json::json!({"0": bearing}),
            ),
            "rotor",
            "mass",
        ),
        (
            machine(serde_json::json!({"kind": "matrices", "file": matrices}), serde_json::json!({"one": bearing})),
            "bearings.one",
            "node number",
        ),
    ];
    for (k, (v, field, allowed)) in cases.into_iter().enumerate() {
        let p = write(&format!("m{k}.json"), v);
        let (code, _, err) = tiltpad(&["modes", &p]);
        assert!(code != 0 && err.contains(&p) && err.contains(field) && err.contains(allowed), "case {k}: {err}");
    }
    // A matrix file's error names the matrix file and its field.
    let bad = write(
        "bad-matrices.json",
        serde_json::json!({"dofs": ["x", "y"], "mass": [[1, 0], [0, 1]], "stiffness": [[1, 0], [0]]}),
    );
    let p = write(
        "m-bad.json",
        machine(serde_json::json!({"kind": "matrices", "file": bad}), serde_json::json!({"0": bearing})),
    );
    let (code, _, err) = tiltpad(&["modes", &p]);
    assert!(code != 0 && err.contains(&bad) && err.contains("stiffness[1]"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}
