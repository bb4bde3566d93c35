//! Power loss and flows of the film against closed forms, the model's own identities and a
//! published table: Petroff's concentric film, the light-load limit of a plain bearing, the
//! exact identity of dissipation and journal shear power, the 360° bearing's friction identity
//! (Raimondi & Boyd's form), each pad's mass balance, Ocvirk's short-bearing side flow, and
//! Someya's two-axial-groove tables (friction and side flow).

mod common;

use tiltpad::film::{FilmState, PadFilm, PadFlow};
use tiltpad::*;

const OMEGA: f64 = 300.0;

/// Fixed pads `(pivot°, arc°)` on a 0.1 m journal, Cp = 100 µm, μ = 0.02 Pa s.
fn plain(arcs: &[(f64, f64)], l_over_d: f64, cav: &str, nt: usize, nz: usize) -> Bearing {
    let pads: Vec<String> =
        arcs.iter().map(|(p, a)| format!(r#"{{"pivot_deg": {p}, "arc_deg": {a}, "fixed": true}}"#)).collect();
    common::bearing(&format!(
        r#"{{"journal_diameter": 0.1, "length": {}, "pad_clearance": 100e-6, "pads": [{}],
            "lubricant": {{"viscosity": 0.02, "density": 860}}, "turbulence": "laminar",
            "cavitation": "{cav}", "grid": {{"circumferential": {nt}, "axial": {nz}}} }}"#,
        0.1 * l_over_d,
        pads.join(",")
    ))
}

/// Film force, flows and the journal position for an imposed eccentricity ε whose load points
/// at +x (the middle of the pad at 0°): the attitude angle φ is found by secant iteration.
struct Imposed {
    load: f64,
    attitude: f64,
    flows: Vec<PadFlow>,
}

fn imposed(b: &Bearing, eps: f64) -> Imposed {
    let mut model = BearingModel::new(b.clone());
    let mut solve = |psi: f64| {
        let st = FilmState { x: eps * b.clearance * psi.cos(), y: eps * b.clearance * psi.sin(), ..Default::default() };
        let (mut fx, mut fy) = (0.0, 0.0);
        for f in model.films.iter_mut() {
            let l = f.solve(&st, OMEGA).unwrap();
            fx += l.fx;
            fy += l.fy;
        }
        (fx, fy, model.films.iter().map(|f| f.flow()).collect::<Vec<_>>())
    };
    let mut angle = |psi: f64| {
        let (fx, fy, _) = solve(psi);
        (-fy).atan2(-fx)
    };
    let (mut a, mut c) = (0.5f64, 1.0f64);
    let (mut fa, mut fc) = (angle(a), angle(c));
    for _ in 0..60 {
        if fc.abs() < 1e-13 {
            break;
        }
        let next = c - fc * (c - a) / (fc - fa);
        (a, fa) = (c, fc);
        c = next;
        fc = angle(c);
    }
    let (fx, fy, flows) = solve(c);
    Imposed { load: fx.hypot(fy), attitude: c, flows }
}

fn sum(flows: &[PadFlow], f: impl Fn(&PadFlow) -> f64) -> f64 {
    flows.iter().map(f).sum()
}

#[test]
fn a_concentric_film_dissipates_petroffs_power_and_carries_the_couette_flow() {
    let b = plain(&[(0.0, 120.0)], 0.8, "reynolds", 60, 20);
    let mut film = PadFilm::new(&b, 0);
    film.solve(&FilmState::default(), OMEGA).unwrap();
    let f = film.flow();
    let u = OMEGA * b.radius;
    let arc = 120f64.to_radians();
    let petroff = b.viscosity * u * u * b.radius * arc * b.length / b.clearance;
    let couette = 0.5 * u * b.clearance * b.length;
    println!(
        "concentric pad: P = {:.6} W (Petroff {petroff:.6}), Q = {:.6e} m3/s (U C L / 2 = {couette:.6e})",
        f.power_loss, f.inlet
    );
    assert!((f.power_loss / petroff - 1.0).abs() < 1e-12, "{f:?}");
    assert!((f.shear_power / petroff - 1.0).abs() < 1e-12);
    assert!((f.inlet / couette - 1.0).abs() < 1e-12 && (f.outlet / couette - 1.0).abs() < 1e-12);
    assert!(f.side.abs() < 1e-15 * couette && f.imbalance.abs() < 1e-12 * couette);
}

#[test]
fn dissipation_equals_the_journals_shear_power_and_the_full_bearing_obeys_its_friction_identity() {
    // A 360° bearing, groove at 180° (the film starts at its thickest point).
    let b = plain(&[(0.0, 360.0)], 1.0, "reynolds", 180, 40);
    let mut worst_identity: f64 = 0.0;
    for eps in [0.01, 0.2, 0.4, 0.6, 0.8] {
        let r = imposed(&b, eps);
        let f = &r.flows[0];
        // Summation by parts of the discrete Reynolds equation: exact.
        assert!((f.power_loss / f.shear_power - 1.0).abs() < 1e-10, "ε {eps}: {f:?}");
        // (R/C) f = 2π² S / √(1 − ε²) + ε sin φ / 2 with the cavitated zone sheared as a full
        // film (Raimondi & Boyd's tables obey it to 0.3 %).
        let s = b.sommerfeld(OMEGA, r.load);
        let rcf = f.power_loss_full_film / (OMEGA * b.radius) / r.load * b.radius / b.clearance;
        let identity = 2.0 * std::f64::consts::PI.powi(2) * s / (1.0 - eps * eps).sqrt() + eps * r.attitude.sin() / 2.0;
        let err = rcf / identity - 1.0;
        worst_identity = worst_identity.max(err.abs());
        println!(
            "ε {eps}: S {s:.4}, φ {:.2}°, (R/C)f {rcf:.4} (identity {identity:.4}, {:+.2e}); streamers: {:.4}",
            r.attitude.to_degrees(),
            err,
            f.power_loss / (OMEGA * b.radius) / r.load * b.radius / b.clearance
        );
        if eps == 0.01 {
            // The light-load limit is Petroff's: μ U² 2π R L / C.
            let u = OMEGA * b.radius;
            let petroff = b.viscosity * u * u * 2.0 * std::f64::consts::PI * b.radius * b.length / b.clearance;
            assert!((f.power_loss_full_film / petroff - 1.0).abs() < 2e-4, "{} vs {petroff}", f.power_loss_full_film);
        }
    }
    assert!(worst_identity < 1e-3, "{worst_identity:e}");
}

#[test]
fn each_pad_closes_its_mass_balance() {
    // A whole film (no cavitation model): inflow = outflow + side leakage, to round-off.
    let b = plain(&[(0.0, 120.0)], 0.5, "none", 60, 20);
    let mut film = PadFilm::new(&b, 0);
    film.solve(&FilmState { y: 40e-6, ..Default::default() }, OMEGA).unwrap();
    let f = film.flow();
    println!(
        "whole film: in {:.6e}, out {:.6e}, side {:.6e}, imbalance {:.1e}",
        f.inlet, f.outlet, f.side, f.imbalance
    );
    assert!(f.side > 0.0 && f.imbalance.abs() < 1e-12 * f.inlet, "{f:?}");
    // Squeeze: the volume the closing film displaces leaves as flow.
    film.solve(&FilmState { y: 40e-6, vx: 5e-3, ..Default::default() }, OMEGA).unwrap();
    let g = film.flow();
    assert!(g.squeeze > 0.0 && g.imbalance.abs() < 1e-12 * g.inlet, "{g:?}");
    // The loaded pads of the five-pad example: the film ruptures near the trailing edge; what the
    // Swift–Stieber condition does not conserve there is a few parts in 10⁵ on every grid.
    let mut worst = Vec::new();
    for nt in [40, 80, 160] {
        let mut cfg = common::example_config("five-pad-lbp.json");
        cfg.grid = Some(tiltpad::config::GridConfig { circumferential: nt, axial: 20 });
        let bearing = cfg.validate().unwrap();
        let mut model = BearingModel::new(bearing);
        let op = cfg.operating_point().unwrap().unwrap();
        let eq = equilibrium::equilibrium(&mut model, &op).unwrap();
        let w =
            eq.pads.iter().filter(|p| !p.unloaded).map(|p| (p.flow.imbalance / p.flow.inlet).abs()).fold(0.0, f64::max);
        worst.push(w);
    }
    println!("five-pad LBP, loaded pads: largest |imbalance| / inlet at 40, 80, 160 nodes: {worst:?}");
    assert!(worst.iter().all(|w| *w < 1e-4), "{worst:?}");
}

#[test]
fn a_short_bearing_leaks_ocvirks_side_flow() {
    // Half-Sommerfeld short bearing: the pressure zone loses ε U C L at its sides (the Couette
    // flow falls from U C (1 + ε) L / 2 to U C (1 − ε) L / 2 across it).
    let eps = 0.5;
    let mut errors = Vec::new();
    for l_over_d in [0.25, 0.125, 0.0625] {
        let b = plain(&[(0.0, 360.0)], l_over_d, "gumbel", 180, 40);
        let mut film = PadFilm::new(&b, 0);
        film.solve(&FilmState { x: eps * b.clearance, ..Default::default() }, OMEGA).unwrap();
        let f = film.flow();
        let ocvirk = eps * OMEGA * b.radius * b.clearance * b.length;
        errors.push(f.side / ocvirk - 1.0);
    }
    println!("side flow / (ε U C L) − 1 at L/D 1/4, 1/8, 1/16: {errors:?}");
    assert!(errors[2].abs() < 0.02 && errors[2].abs() < errors[0].abs(), "{errors:?}");
}

/// Someya (1989), Journal-Bearing Databook, two-axial-groove bearing: rows (S, ε, φ°, Q̄, T̄)
/// with Q̄ = Qs / (R ω Cp L) the side leakage and T̄ = (R/Cp) f, pp. 14 (L/D 0.5) and 17 (L/D 1),
/// as transcribed in VictorLier/Tribology `Assignment2/Someya.py`.
const SOMEYA_05: [[f64; 5]; 6] = [
    [5.96, 0.075, 82.6, 0.0663, 111.5],
    [1.24, 0.3, 64.1, 0.243, 24.4],
    [0.517, 0.5, 51.1, 0.366, 11.3],
    [0.187, 0.7, 38.2, 0.459, 5.13],
    [0.0926, 0.8, 31.2, 0.496, 3.13],
    [0.0315, 0.9, 22.7, 0.524, 1.56],
];
const SOMEYA_10: [[f64; 5]; 5] = [
    [1.45, 0.1, 78.7, 0.0692, 27.3],
    [0.424, 0.3, 61.0, 0.181, 8.41],
    [0.194, 0.5, 49.1, 0.251, 4.37],
    [0.0828, 0.7, 38.4, 0.295, 2.39],
    [0.0195, 0.9, 25.0, 0.300, 1.04],
];

#[test]
fn someyas_two_axial_groove_tables_friction_and_side_flow() {
    // Two 170° lands (10° grooves): the geometry that reproduces the table's S and φ (within
    // 0.6 % and 0.5°); friction and side flow are then separate checks.
    for (l_over_d, table) in [(0.5, &SOMEYA_05[..]), (1.0, &SOMEYA_10[..])] {
        let b = plain(&[(0.0, 170.0), (180.0, 170.0)], l_over_d, "reynolds", 170, 40);
        for row in table {
            let [s_tab, eps, phi_tab, q_tab, t_tab] = *row;
            let r = imposed(&b, eps);
            let s = b.sommerfeld(OMEGA, r.load);
            let rcf = sum(&r.flows, |f| f.power_loss_full_film) / (OMEGA * b.radius) / r.load * b.radius / b.clearance;
            let q = sum(&r.flows, |f| f.side) / (OMEGA * b.radius * b.clearance * b.length);
            let phi = r.attitude.to_degrees();
            println!(
                "L/D {l_over_d} ε {eps}: S {s:.4} ({s_tab}), φ {phi:.2} ({phi_tab}), (R/C)f {rcf:.4} ({t_tab}, {:+.2} %), Qs {q:.4} ({q_tab}, {:+.1} %)",
                100.0 * (rcf / t_tab - 1.0),
                100.0 * (q / q_tab - 1.0)
            );
            // The table's three digits and its own grid: S within 1 %, φ within 2 % (at light load φ
            // moves fast with S); at ε 0.9, L/D 1, φ is 1° low, where the upper land's film reforms
            // (see the side flow below).
            let phi_tol = if eps < 0.9 { 0.02 } else { 0.05 };
            assert!((s / s_tab - 1.0).abs() < 0.01 && (phi / phi_tab - 1.0).abs() < phi_tol, "S {s} φ {phi}");
            assert!((rcf / t_tab - 1.0).abs() < 0.01, "friction {rcf} vs {t_tab}");
            // Side flow: within 4 % up to ε 0.5; beyond, the film reforms in the upper land,
            // where the Swift–Stieber condition (not mass-conserving) adds leakage that grows
            // with ε (L/D 0.5: +3 % at 0.7, +6 % at 0.9; L/D 1: +5 % at 0.7, +13 % at 0.9).
            let (lo, hi) = if eps <= 0.5 {
                (-0.04, 0.04)
            } else if eps < 0.9 {
                (0.0, 0.08)
            } else {
                (0.0, 0.15)
            };
            let dev = q / q_tab - 1.0;
            assert!(dev > lo && dev < hi, "side flow {q} vs {q_tab}");
        }
    }
}

#[test]
fn transient_flows_at_rest_in_equilibrium_are_the_equilibrium_flows() {
    use tiltpad::dynamics::{Inputs, ModelKind, Rotor, Settings, Simulation, SpeedProfile};
    use tiltpad::equilibrium::BearingFlow;
    // The nonlinear model re-solves each film at its state; the linear models carry the
    // equilibrium's flows. Started in equilibrium and left alone, all three agree with it.
    let b = common::example("five-pad-lbp.json");
    let omega = 7000.0 * std::f64::consts::PI / 30.0;
    let inputs = Inputs {
        speed: SpeedProfile::Constant(omega),
        static_load: [10670.0, 0.0],
        external: [0.0; 2],
        harmonics: vec![],
    };
    for kind in [ModelKind::Nonlinear, ModelKind::Kc, ModelKind::Synchronous] {
        let mut sim =
            Simulation::new(b.clone(), Rotor::rigid(50.0), kind, inputs.clone(), Settings::default()).unwrap();
        sim.step(2e-3).unwrap();
        let flows = sim.pad_flows().unwrap();
        let eq = sim.equilibrium();
        let power: f64 = flows.iter().map(|f| f.power_loss).sum();
        assert!(common::rel(power, eq.power_loss()) < 1e-5, "{kind:?}: {power} vs {}", eq.power_loss());
        let (now, then) = (BearingFlow::of(&flows), eq.flow());
        for (a, e) in [(now.inlet, then.inlet), (now.side, then.side), (now.outlet, then.outlet)] {
            assert!(common::rel(a, e) < 1e-5, "{kind:?}: {a} vs {e}");
        }
    }
}
