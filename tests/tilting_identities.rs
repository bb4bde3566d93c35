//! Identities of the tilting-pad model that hold exactly (to round-off or finite-difference
//! error), independent of any published table.

mod common;

use tiltpad::equilibrium::{equilibrium, force_with_pads_in_equilibrium};
use tiltpad::reduction::{C64, reduce_at, series};
use tiltpad::single_pad::TwoDofPad;
use tiltpad::*;

fn solve(b: Bearing, speed_rpm: f64, load: f64) -> (BearingModel, Equilibrium) {
    let mut m = BearingModel::new(b);
    let op = OperatingPoint::new(speed_rpm, [load, 0.0]).unwrap();
    let eq = equilibrium(&mut m, &op).unwrap();
    (m, eq)
}

fn with(json_base: &str, patch: &[(&str, &str)]) -> Bearing {
    let mut v: serde_json::Value = serde_json::from_str(json_base).unwrap();
    for (k, val) in patch {
        v[*k] = serde_json::from_str(val).unwrap();
    }
    common::bearing(&v.to_string())
}

fn example_text(name: &str) -> String {
    std::fs::read_to_string(format!("{}/examples/{name}", env!("CARGO_MANIFEST_DIR"))).unwrap()
}

#[test]
fn without_journal_tilt_coupling_there_is_no_frequency_dependency() {
    let (m, eq) = solve(common::example("datum-pad.json"), 3000.0, 8000.0);
    let pad = TwoDofPad::from_pad(&eq.pads[0].coefficients, 0.0, 0.0);
    let omega = eq.omega;
    // With the coupling the datum pad is clearly frequency dependent ...
    let (k_half, _) = pad.effective(0.5 * omega);
    let (k_sync, _) = pad.effective(omega);
    assert!(k_half / k_sync - 1.0 > 0.1);
    // ... without it K_eff = K_XX and B_eff = B_XX at every frequency,
    let free = pad.uncoupled();
    for r in [0.0, 0.25, 0.5, 1.0, 2.0, 4.0] {
        let (k, b) = free.effective(r * omega);
        assert_eq!((k, b), (free.kxx, free.bxx));
    }
    // and the same holds for the full-bearing condensation.
    let mut dynamics = eq.dynamics(&m);
    for d in &mut dynamics {
        for mat in [&mut d.coefficients.stiffness, &mut d.coefficients.damping] {
            for j in 0..2 {
                for p in 2..4 {
                    mat[(j, p)] = 0.0;
                    mat[(p, j)] = 0.0;
                }
            }
        }
    }
    let z0 = reduce_at(&dynamics, 0.3 * omega);
    for r in [0.5, 1.0, 2.0, 3.0] {
        let z = reduce_at(&dynamics, r * omega);
        for k in 0..4 {
            let (a, b) = (z[k], z0[k]);
            assert!((a.re - b.re).abs() <= 1e-12 * b.re.abs().max(1.0));
            assert!((a.im / r - b.im / 0.3).abs() <= 1e-9 * (b.im / 0.3).abs().max(1.0));
        }
    }
}

#[test]
fn single_pad_two_dof_formula_equals_the_general_condensation() {
    let (m, eq) = solve(common::example("datum-pad.json"), 3000.0, 8000.0);
    let pad = TwoDofPad::from_pad(&eq.pads[0].coefficients, 0.0, m.bearing.pad_inertia);
    let dynamics = eq.dynamics(&m);
    for r in [0.1, 0.5, 1.0, 2.0] {
        let w = r * eq.omega;
        let (k, b) = pad.effective(w);
        let z = reduce_at(&dynamics, w)[(0, 0)];
        assert!(common::rel(z.re, k) < 1e-12 && common::rel(z.im / w, b) < 1e-12);
    }
}

/// Static stiffness with the pads re-tilted, by central differences of the static load curve.
fn static_stiffness_fd(m: &mut BearingModel, eq: &Equilibrium) -> [[f64; 2]; 2] {
    let h = 1e-4 * m.bearing.clearance;
    let (_, pads) = eq.motion();
    let mut out = [[0.0; 2]; 2];
    for (col, (dx, dy)) in [(h, 0.0), (0.0, h)].into_iter().enumerate() {
        let mut p1 = pads.clone();
        let mut p2 = pads.clone();
        let f1 = force_with_pads_in_equilibrium(m, eq.x + dx, eq.y + dy, eq.omega, &mut p1).unwrap();
        let f2 = force_with_pads_in_equilibrium(m, eq.x - dx, eq.y - dy, eq.omega, &mut p2).unwrap();
        out[0][col] = -(f1.0 - f2.0) / (2.0 * h);
        out[1][col] = -(f1.1 - f2.1) / (2.0 * h);
    }
    out
}

#[test]
fn zero_frequency_stiffness_is_the_slope_of_the_static_load_curve() {
    let five = example_text("five-pad-lbp.json");
    let cases = [
        (common::example("five-pad-lbp.json"), 7000.0, 10670.0),
        (common::example("four-pad-lop.json"), 6000.0, 5000.0),
        // flexible pivots: the pivot deflection is re-solved along the load curve as well
        (with(&five, &[("pivot_stiffness", "1.2e9")]), 7000.0, 10670.0),
        // a load not along a pivot or between pads, so that all four entries matter
        (
            with(
                &five,
                &[(
                    "pads",
                    r#"{"count": 5, "arc_deg": 60, "pivot_offset": 0.6, "preload": 0.2, "first_pivot_deg": 10}"#,
                )],
            ),
            7000.0,
            10670.0,
        ),
    ];
    for (b, rpm, w) in cases {
        let (mut m, eq) = solve(b, rpm, w);
        let fd = static_stiffness_fd(&mut m, &eq);
        let kc = eq.coefficients(&m, &[0.0])[0].stiffness;
        let scale = kc.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        for r in 0..2 {
            for c in 0..2 {
                assert!(
                    (kc[(r, c)] - fd[r][c]).abs() < 1e-5 * scale,
                    "{}: K({r},{c}) {} vs FD {}",
                    m.bearing.name,
                    kc[(r, c)],
                    fd[r][c]
                );
            }
        }
    }
}

#[test]
fn film_and_pivot_combine_as_impedances_in_series() {
    let datum = example_text("datum-pad.json");
    let kpiv = 2.0e8;
    let (m, eq) = solve(with(&datum, &[("pivot_stiffness", &format!("{kpiv}"))]), 3000.0, 8000.0);
    assert!(eq.pads[0].pivot > 0.0, "the pivot must deflect under load");
    let flexible = eq.dynamics(&m);
    let mut rigid = flexible.clone();
    rigid[0].pivot_stiffness = None;
    for r in [0.25, 0.5, 1.0, 2.0] {
        let w = r * eq.omega;
        let z = reduce_at(&flexible, w)[(0, 0)];
        let zf = reduce_at(&rigid, w)[(0, 0)];
        let zs = series(zf, C64::new(kpiv, 0.0));
        assert!((z - zs).norm() < 1e-9 * z.norm(), "Λ {r}: {z} vs series {zs}");
        // Springs in series (ignoring the film's damping) give a different, wrong answer.
        let springs = zf.re * kpiv / (zf.re + kpiv);
        assert!(common::rel(z.re, springs) > 1e-3);
    }
}

#[test]
fn symmetric_four_pad_bearing_loaded_between_pads() {
    let lop = example_text("four-pad-lop.json");
    for offset in ["0.5", "0.6"] {
        let pads = format!(
            r#"{{"count": 4, "arc_deg": 72, "pivot_offset": {offset}, "preload": 0.3, "first_pivot_deg": 45}}"#
        );
        let b = with(&lop, &[("pads", &pads), ("pad_density", "null"), ("pad_inertia", "0")]);
        let (m, eq) = solve(b, 6000.0, 5000.0);
        assert!(eq.y.abs() < 1e-9 * eq.x.abs(), "journal must stay on the load line: y = {}", eq.y);
        for c in eq.coefficients(&m, &[0.25, 0.5, 1.0, 2.0]) {
            for mat in [c.stiffness, c.damping] {
                let scale = mat[(0, 0)].abs();
                assert!(mat[(0, 1)].abs() < 1e-9 * scale && mat[(1, 0)].abs() < 1e-9 * scale, "{mat}");
                assert!(common::rel(mat[(1, 1)], mat[(0, 0)]) < 1e-9, "{mat}");
            }
        }
    }
}

#[test]
fn synchronous_coefficients_are_the_reduction_at_spin_speed() {
    let (m, eq) = solve(common::example("five-pad-lbp.json"), 7000.0, 10670.0);
    let c = eq.coefficients(&m, &[1.0])[0];
    let z = reduce_at(&eq.dynamics(&m), eq.omega);
    assert_eq!(c.stiffness, z.map(|v| v.re));
    assert_eq!(c.whirl, eq.omega);
}
