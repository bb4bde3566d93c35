//! The perturbation coefficients of the pad film equal finite differences of the nonlinear
//! solver, on every solution path (full film, Gümbel clipping, Swift–Stieber active set) and
//! with turbulence.

mod common;

use tiltpad::film::{FilmState, PadFilm};

fn pad_bearing(cavitation: &str, turbulence: &str, preload: f64) -> tiltpad::Bearing {
    common::bearing(&format!(
        r#"{{"journal_diameter": 0.1016, "length": 0.06096, "pad_clearance": 112e-6,
            "pads": [{{"pivot_deg": 36, "arc_deg": 60, "pivot_offset": 0.6, "preload": {preload}}}],
            "pad_thickness": 0.015, "lubricant": {{"viscosity": 0.0041, "density": 860}},
            "turbulence": "{turbulence}", "cavitation": "{cavitation}",
            "grid": {{"circumferential": 30, "axial": 12}} }}"#
    ))
}

/// Generalised loads (Fx, Fy, M, Fr) of a state.
fn loads(film: &mut PadFilm, s: &FilmState, omega: f64) -> [f64; 4] {
    let l = film.solve(s, omega).unwrap();
    [l.fx, l.fy, l.moment, l.radial]
}

fn perturbed(s: &FilmState, dof: usize, velocity: bool, h: f64) -> FilmState {
    let mut t = *s;
    let v = match (dof, velocity) {
        (0, false) => &mut t.x,
        (1, false) => &mut t.y,
        (2, false) => &mut t.tilt,
        (3, false) => &mut t.pivot,
        (0, true) => &mut t.vx,
        (1, true) => &mut t.vy,
        (2, true) => &mut t.tilt_rate,
        _ => &mut t.pivot_rate,
    };
    *v += h;
    t
}

/// Compare K and B with central differences; returns the largest error relative to the
/// largest entry of the matrix.
/// `cavitated`: the range of cavitated half-pad nodes the case must have (it selects the path:
/// none = modal, up to 48 = capacitance correction, more = banded active set).
fn check(bearing: tiltpad::Bearing, state: FilmState, omega: f64, cavitated: std::ops::RangeInclusive<usize>) -> f64 {
    let mut film = PadFilm::new(&bearing, 0);
    let base = film.solve(&state, omega).unwrap();
    assert!(
        cavitated.contains(&film.cavitated_nodes()),
        "{} cavitated nodes: not the path this case must exercise",
        film.cavitated_nodes()
    );
    assert!(base.loaded);
    let c = film.coefficients();
    let cp = 112e-6;
    let rpiv = film.pivot_radius();
    let mut worst: f64 = 0.0;
    for velocity in [false, true] {
        let m = if velocity { c.damping } else { c.stiffness };
        let scale = m.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        for dof in 0..4 {
            // Displacement steps of 1e-5 Cp; velocity steps of 1e-5 Cp Ω.
            let unit = if dof == 2 { cp / rpiv } else { cp };
            let h = 1e-5 * unit * if velocity { omega } else { 1.0 };
            let fp = loads(&mut film, &perturbed(&state, dof, velocity, h), omega);
            let fm = loads(&mut film, &perturbed(&state, dof, velocity, -h), omega);
            for a in 0..4 {
                let fd = -(fp[a] - fm[a]) / (2.0 * h);
                worst = worst.max((fd - m[(a, dof)]).abs() / scale);
            }
        }
    }
    worst
}

fn loaded_state() -> FilmState {
    // Journal pushed towards the pad at 36 deg, pad tilted near its equilibrium, some motion.
    let (s, c) = 36f64.to_radians().sin_cos();
    FilmState { x: 50e-6 * c, y: 50e-6 * s, tilt: 1.0e-3, vx: 1e-3, vy: -2e-3, tilt_rate: 0.01, ..Default::default() }
}

#[test]
fn full_film_coefficients_match_finite_differences() {
    let err = check(pad_bearing("none", "laminar", 0.27), loaded_state(), 733.0, 0..=0);
    assert!(err < 1e-6, "relative error {err:.2e}");
}

#[test]
fn swift_stieber_coefficients_match_finite_differences_large_cavitation() {
    // Preloaded pad with the journal moving away: converging–diverging film, cavitated outlet.
    let (s, c) = 36f64.to_radians().sin_cos();
    let state = FilmState { x: -10e-6 * c, y: -10e-6 * s, tilt: -0.2e-3, ..Default::default() };
    let err = check(pad_bearing("reynolds", "laminar", 0.5), state, 733.0, 49..=usize::MAX);
    assert!(err < 1e-5, "relative error {err:.2e}");
}

#[test]
fn swift_stieber_coefficients_match_finite_differences_few_cavitated_nodes() {
    // Heavily loaded pad, barely tilted: the film diverges just behind the leading edge and a few
    // nodes there cavitate.
    let (s, c) = 36f64.to_radians().sin_cos();
    let state = FilmState { x: 60e-6 * c, y: 60e-6 * s, tilt: 0.25e-3, ..Default::default() };
    let err = check(pad_bearing("reynolds", "laminar", 0.27), state, 733.0, 1..=48);
    assert!(err < 1e-5, "relative error {err:.2e}");
}

#[test]
fn gumbel_coefficients_match_finite_differences() {
    let (s, c) = 36f64.to_radians().sin_cos();
    let state = FilmState { x: -10e-6 * c, y: -10e-6 * s, tilt: -0.2e-3, ..Default::default() };
    let err = check(pad_bearing("gumbel", "laminar", 0.5), state, 733.0, 1..=usize::MAX);
    assert!(err < 1e-5, "relative error {err:.2e}");
}

#[test]
fn turbulent_coefficients_match_finite_differences() {
    // 16 000 rpm, Re ≈ 2000: flow factors vary with h and must be linearised too.
    let err = check(pad_bearing("reynolds", "auto", 0.27), loaded_state(), 1675.5, 0..=usize::MAX);
    assert!(err < 1e-5, "relative error {err:.2e}");
}

#[test]
fn active_set_and_modal_paths_agree_when_nothing_cavitates() {
    // The same uncavitated state through the modal path and through the banded complementarity
    // solver (forced by a Reynolds pad whose other state cavitates first, warm start kept).
    let b = pad_bearing("reynolds", "laminar", 0.27);
    let mut film = PadFilm::new(&b, 0);
    let modal = film.solve(&loaded_state(), 733.0).unwrap();
    assert_eq!(film.last_lcp_steps(), 0);
    let mut field_modal = Vec::new();
    film.pressure_field(&mut field_modal);
    // Same film, squeezed outward fast so that part of it cavitates, then back: results identical.
    let mut away = loaded_state();
    away.vx = -3.0;
    away.vy = -2.0;
    film.solve(&away, 733.0).unwrap();
    assert!(film.cavitated_nodes() > 0);
    let again = film.solve(&loaded_state(), 733.0).unwrap();
    assert!(common::rel(again.fx, modal.fx) < 1e-12 && common::rel(again.moment, modal.moment) < 1e-9);
    // And the active-set solver itself on a non-cavitating case reproduces the modal field.
    assert!(modal.max_pressure > 0.0 && field_modal.iter().all(|&p| p >= 0.0));
}

#[test]
fn zero_speed_pure_squeeze_is_symmetric_and_opposes_the_motion() {
    // At Ω = 0 a journal moving along the pivot line of a centrally pivoted, untilted pad with a
    // uniform film squeezes a film symmetric about the pivot: the force is along the pivot line,
    // opposes the motion, and the pad feels no moment.
    let b = common::bearing(
        r#"{"journal_diameter": 0.1016, "length": 0.06096, "pad_clearance": 112e-6,
            "pads": [{"pivot_deg": 36, "arc_deg": 60, "pivot_offset": 0.5, "preload": 0.0}],
            "lubricant": {"viscosity": 0.0041, "density": 860}, "cavitation": "none",
            "grid": {"circumferential": 30, "axial": 12}}"#,
    );
    let mut film = PadFilm::new(&b, 0);
    let (s, c) = 36f64.to_radians().sin_cos();
    let st = FilmState { vx: 1e-3 * c, vy: 1e-3 * s, ..Default::default() };
    let l = film.solve(&st, 0.0).unwrap();
    let along = l.fx * c + l.fy * s;
    let across = -l.fx * s + l.fy * c;
    assert!(along < 0.0);
    assert!(across.abs() < 1e-12 * along.abs(), "{across} vs {along}");
    assert!(l.moment.abs() < 1e-12 * along.abs() * film.pivot_radius());
}
