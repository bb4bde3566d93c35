//! The film solver against the fixed-geometry references of `shared/reference/plain-bearings.md`:
//! Ocvirk's short bearing, Sommerfeld's long bearing (half- and full-film), and Lund & Thomsen's
//! finite two-axial-groove and elliptical bearings. Fixed-geometry bearings are the same model
//! with every pad fixed.

mod common;

use nalgebra::Matrix4;
use tiltpad::film::{FilmState, PadFilm};
use tiltpad::*;

const OMEGA: f64 = 300.0;

/// A 360° bearing with its axial groove at θ = 180°, the maximum film for a journal displaced
/// along +X (the natural boundary of the full and half films there).
fn full_arc(l_over_d: f64, cavitation: &str, nt: usize, nz: usize) -> Bearing {
    common::bearing(&format!(
        r#"{{"journal_diameter": 0.1, "length": {}, "pad_clearance": 100e-6,
            "pads": [{{"pivot_deg": 0, "arc_deg": 360, "fixed": true}}],
            "lubricant": {{"viscosity": 0.02, "density": 860}}, "turbulence": "laminar",
            "cavitation": "{cavitation}", "grid": {{"circumferential": {nt}, "axial": {nz}}} }}"#,
        0.1 * l_over_d
    ))
}

/// Statics and dimensionless coefficients for an imposed eccentricity along +X, expressed in the
/// load frame (X along the load): (S, Φ [deg], [Kxx, Kxy, Kyx, Kyy, Bxx, Bxy, Byx, Byy]).
fn imposed(b: &Bearing, eps: f64) -> (f64, f64, [f64; 8]) {
    let mut film = PadFilm::new(b, 0);
    let l = film.solve(&FilmState { x: eps * b.clearance, ..Default::default() }, OMEGA).unwrap();
    let c = film.coefficients();
    let (wx, wy) = (-l.fx, -l.fy);
    let w = wx.hypot(wy);
    let load_angle = wy.atan2(wx);
    let ex = (load_angle.cos(), load_angle.sin());
    let ey = (-load_angle.sin(), load_angle.cos());
    let proj = |m: &Matrix4<f64>, a: (f64, f64), v: (f64, f64)| {
        a.0 * (m[(0, 0)] * v.0 + m[(0, 1)] * v.1) + a.1 * (m[(1, 0)] * v.0 + m[(1, 1)] * v.1)
    };
    let k = |a, v| proj(&c.stiffness, a, v) * b.clearance / w;
    let d = |a, v| proj(&c.damping, a, v) * b.clearance * OMEGA / w;
    (
        b.sommerfeld(OMEGA, w),
        -load_angle.to_degrees(),
        [k(ex, ex), k(ex, ey), k(ey, ex), k(ey, ey), d(ex, ex), d(ex, ey), d(ey, ex), d(ey, ey)],
    )
}

#[test]
fn short_bearing_limit_is_ocvirk() {
    // ε, S(L/D)², Φ, Kxx, Kxy, Kyx, Kyy, Bxx, Bxy=Byx, Byy (reference table 1)
    let table = [
        [0.1, 0.98998, 82.708, 1.328, 10.381, -9.758, 2.531, 20.487, 2.532, 19.790],
        [0.3, 0.27218, 68.178, 1.795, 4.482, -2.625, 2.413, 8.153, 2.427, 6.061],
        [0.5, 0.10605, 53.680, 2.923, 3.977, -0.858, 2.210, 6.615, 2.245, 3.054],
        [0.7, 0.03296, 38.704, 5.659, 4.535, 0.173, 1.970, 7.099, 2.027, 1.624],
        [0.9, 0.00331, 20.826, 19.095, 7.264, 1.421, 1.730, 10.998, 1.806, 0.687],
    ];
    // The load error must fall as L/D → 0 (Ocvirk is the limit), and at the shortest bearing
    // statics and coefficients must agree. Coefficient errors are relative to the largest
    // coefficient of the row: Gümbel clipping makes p′ jump at the film boundary, which costs a
    // first-order grid error of a few 0.1 % that does not shrink with L/D, so only the smooth
    // static load is required to converge monotonically.
    let mut previous = [f64::INFINITY; 5];
    for &ld in &[0.1, 0.05, 0.025] {
        let b = full_arc(ld, "gumbel", 720, 32);
        for (row, r) in table.iter().enumerate() {
            let (s, phi, k) = imposed(&b, r[0]);
            let s_err = common::rel(s * ld * ld, r[1]);
            assert!(s_err < previous[row], "eps {}: load error {s_err:.4} at L/D {ld} did not fall", r[0]);
            previous[row] = s_err;
            if ld == 0.025 {
                let refk = [r[3], r[4], r[5], r[6], r[7], r[8], r[8], r[9]];
                let scale = refk.iter().fold(0.0f64, |a, v| a.max(v.abs()));
                let coef_err = k.iter().zip(&refk).map(|(a, b)| (a - b).abs() / scale).fold(0.0, f64::max);
                assert!(s_err < 0.01, "eps {}: S(L/D)^2 = {:.5} vs {}", r[0], s * ld * ld, r[1]);
                assert!((phi - r[2]).abs() < 0.5, "eps {}: attitude {phi:.3} vs {}", r[0], r[2]);
                assert!(coef_err < 0.02, "eps {}: coefficients {k:?} vs {refk:?}", r[0]);
            }
        }
    }
}

/// Two-step Richardson extrapolation in D/L from L/D = 4, 8, 16 (error a·D/L + b·(D/L)²).
fn extrapolate(v4: f64, v8: f64, v16: f64) -> f64 {
    (8.0 * v16 - 6.0 * v8 + v4) / 3.0
}

fn long(cavitation: &str, eps: f64) -> (f64, f64, [f64; 8]) {
    let runs: Vec<_> = [(4.0, 64), (8.0, 128), (16.0, 256)]
        .iter()
        .map(|&(ld, nz)| imposed(&full_arc(ld, cavitation, 360, nz), eps))
        .collect();
    let k = std::array::from_fn(|i| extrapolate(runs[0].2[i], runs[1].2[i], runs[2].2[i]));
    (extrapolate(runs[0].0, runs[1].0, runs[2].0), extrapolate(runs[0].1, runs[1].1, runs[2].1), k)
}

#[test]
fn long_bearing_limit_is_half_sommerfeld() {
    let table = [
        (0.1, 0.33704, 86.340),
        (0.3, 0.11004, 78.680),
        (0.5, 0.06177, 69.820),
        (0.7, 0.03639, 58.036),
        (0.9, 0.01392, 37.264),
    ];
    for &(eps, s_ref, phi_ref) in &table {
        let (s, phi, _) = long("gumbel", eps);
        assert!(common::rel(s, s_ref) < 0.005, "eps {eps}: S {s:.5} vs {s_ref}");
        assert!((phi - phi_ref).abs() < 0.1, "eps {eps}: attitude {phi:.3} vs {phi_ref}");
    }
}

#[test]
fn long_bearing_limit_is_full_sommerfeld() {
    // Φ = 90°, K̄yx = −1/ε, and at ε = 0.5: S = 0.03291, B̄yy = 6.000. (K̄xy and B̄xx need a
    // groove-free periodic film: a perturbation across the line of centres moves the maximum
    // film away from the groove, so only the x-displacement and y-velocity columns are
    // comparable with the periodic solution.)
    let (s, phi, k) = long("none", 0.5);
    assert!(common::rel(s, 0.03291) < 0.005, "S {s}");
    assert!((phi - 90.0).abs() < 1e-6, "attitude {phi}");
    assert!(common::rel(k[2], -2.0) < 0.002, "Kyx {}", k[2]);
    assert!(common::rel(k[7], 6.0) < 0.002, "Byy {}", k[7]);
    assert!(k[0].abs() < 1e-6, "Kxx {}", k[0]);
}

/// Lund & Thomsen rows: (L/D, S, ε, Φ, Kxx, Kxy, Kyx, Kyy, Bxx, Bxy, Byy) at the given preload.
fn check_lund(preload: f64, rows: &[[f64; 11]]) {
    for r in rows {
        let b = common::bearing(&format!(
            r#"{{"journal_diameter": 0.1, "length": {}, "pad_clearance": 100e-6,
                "pads": [{{"pivot_deg": 0, "arc_deg": 160, "fixed": true, "preload": {preload}}},
                         {{"pivot_deg": 180, "arc_deg": 160, "fixed": true, "preload": {preload}}}],
                "lubricant": {{"viscosity": 0.02, "density": 860}}, "turbulence": "laminar",
                "grid": {{"circumferential": 80, "axial": 20}} }}"#,
            0.1 * r[0]
        ));
        let w = b.load_for_sommerfeld(OMEGA, r[1]);
        let mut model = BearingModel::new(b.clone());
        let eq = equilibrium::equilibrium(&mut model, &OperatingPoint { omega: OMEGA, load: [w, 0.0] }).unwrap();
        let c = eq.coefficients(&model, &[1.0])[0];
        let k = c.stiffness_dimensionless(b.clearance, w);
        let d = c.damping_dimensionless(b.clearance, w, OMEGA);
        let ours = [k[(0, 0)], k[(0, 1)], k[(1, 0)], k[(1, 1)], d[(0, 0)], d[(0, 1)], d[(1, 0)], d[(1, 1)]];
        let reference = [r[4], r[5], r[6], r[7], r[8], r[9], r[9], r[10]];
        let eps = eq.eccentricity_ratio(b.clearance);
        assert!((eps - r[2]).abs() <= 0.01, "L/D {} S {}: eps {eps:.3} vs {}", r[0], r[1], r[2]);
        assert!((eq.attitude_angle().to_degrees() - r[3]).abs() <= 1.0, "attitude");
        for (a, e) in ours.iter().zip(&reference) {
            // A few percent, plus the table's rounding for the small cross terms.
            assert!((a - e).abs() <= 0.04 * e.abs() + 0.02, "L/D {} S {}: {ours:.3?} vs {reference:?}", r[0], r[1]);
        }
    }
}

#[test]
fn two_axial_groove_bearing_matches_lund_and_thomsen() {
    check_lund(
        0.0,
        &[
            [0.5, 1.656, 0.244, 65.85, 1.69, 5.06, -2.20, 1.95, 9.93, 2.15, 4.80],
            [0.5, 0.580, 0.477, 51.01, 2.67, 3.70, -0.78, 1.75, 6.96, 1.94, 2.40],
            [0.5, 0.244, 0.655, 40.25, 4.21, 3.74, -0.13, 1.64, 6.87, 1.82, 1.54],
            [1.0, 0.991, 0.150, 70.58, 1.56, 7.29, -2.16, 1.52, 14.66, 1.58, 4.49],
            [1.0, 0.235, 0.460, 49.27, 2.19, 3.57, -0.80, 1.55, 7.36, 1.89, 2.19],
            [1.0, 0.108, 0.650, 39.72, 3.45, 3.34, -0.23, 1.44, 6.89, 1.72, 1.43],
        ],
    );
}

#[test]
fn elliptical_bearing_matches_lund_and_thomsen() {
    check_lund(
        0.5,
        &[
            [1.0, 0.211, 0.260, 87.79, 6.65, 4.36, -3.21, 0.86, 13.09, -2.23, 3.70],
            [1.0, 0.120, 0.350, 81.80, 4.99, 3.54, -1.52, 1.14, 9.04, -0.01, 2.49],
        ],
    );
}
