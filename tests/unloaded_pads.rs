//! Pads that carry nothing. A pad whose film is uniform (zero preload, beside the load) is
//! flooded and perturbed as a full film: on Someya's load-on-pad bearing its horizontal damping is
//! that of an independent full-film solver and close to the databook, and the coefficients are
//! continuous as the preload goes to zero. A pad whose film diverges carries nothing and is left
//! out of the condensation. In the time domain a flooded pad's film may fall below the groove
//! pressure by the supply pressure before it cavitates, so the nonlinear model follows the KC one
//! at m = 0 as well.

mod common;

use nalgebra::Complex;
use std::f64::consts::PI;
use tiltpad::dynamics::linear::frequency_response;
use tiltpad::dynamics::*;
use tiltpad::*;

/// Someya (1989) Calculation No. 32, p. 107: four pads of 80°, load on pad, centred pivots,
/// L/D 1, zero preload (the L/D that reproduces the table's eccentricities: 0.302, 0.496 and
/// 0.697 for its 0.3, 0.5 and 0.7).
fn lop(preload: f64) -> Bearing {
    common::bearing(&format!(
        r#"{{ "journal_diameter": 0.1, "length": 0.1, "pad_clearance": 100e-6,
            "pads": {{"count": 4, "arc_deg": 80, "pivot_offset": 0.5, "preload": {preload}, "first_pivot_deg": 0}},
            "lubricant": {{"viscosity": 0.02, "density": 860}}, "turbulence": "laminar",
            "grid": {{"circumferential": 60, "axial": 30}} }}"#
    ))
}

const OMEGA: f64 = 3000.0 * PI / 30.0;

/// Synchronous dimensionless (Kxx, Bxx, Byy) and ε at Sommerfeld number `s`.
fn synchronous(b: &Bearing, s: f64) -> ([f64; 3], f64, Vec<bool>) {
    let w = b.load_for_sommerfeld(OMEGA, s);
    let mut model = BearingModel::new(b.clone());
    let eq = equilibrium::equilibrium(&mut model, &OperatingPoint { omega: OMEGA, load: [w, 0.0] }).unwrap();
    let c = eq.coefficients(&model, &[1.0])[0];
    let k = c.stiffness_dimensionless(b.clearance, w);
    let d = c.damping_dimensionless(b.clearance, w, OMEGA);
    let flooded = eq.pads.iter().map(|p| p.loads.flooded).collect();
    ([k[(0, 0)], d[(0, 0)], d[(1, 1)]], eq.eccentricity_ratio(b.clearance), flooded)
}

#[test]
fn flooded_pads_damp_as_full_films_on_someyas_load_on_pad_bearing() {
    // (S, ε, Kxx, Bxx, Byy) from the databook, and the converged Byy of an independent solver that
    // keeps the side pads' full-film perturbation: tests/python/someya_full_film.py (numpy/scipy
    // finite differences on three grids, Richardson extrapolation; `python
    // tests/python/someya_full_film.py` prints them, its `--check` in python/ci.sh holds them).
    let rows = [
        (0.795, 0.3, 2.25, 5.39, 4.99, 5.255),
        (0.316, 0.5, 3.45, 4.67, 1.98, 2.089),
        (0.0987, 0.7, 5.83, 4.55, 0.619, 0.6524),
    ];
    let b = lop(0.0);
    for (s, eps_tab, kxx, bxx, byy, byy_full) in rows {
        let ([k, bx, by], eps, flooded) = synchronous(&b, s);
        println!(
            "S {s}: ε {eps:.3} ({eps_tab}), Kxx {k:.3} ({kxx}), Bxx {bx:.3} ({bxx}), Byy {by:.3} (databook {byy}, full-film solver {byy_full})"
        );
        assert_eq!(flooded, [false, true, false, true], "the side pads are flooded");
        assert!((eps - eps_tab).abs() < 0.005);
        assert!((by / byy_full - 1.0).abs() < 0.01, "Byy {by} vs {byy_full}");
        // The databook's own grid: within 6 % on every coefficient.
        for (ours, tab) in [(k, kxx), (bx, bxx), (by, byy)] {
            assert!((ours / tab - 1.0).abs() < 0.06, "{ours} vs {tab}");
        }
    }
}

#[test]
fn the_coefficients_are_continuous_as_the_preload_goes_to_zero() {
    let s = 0.316;
    let at_zero = synchronous(&lop(0.0), s).0;
    let mut previous = f64::INFINITY;
    for m in [0.01, 0.003, 0.001, 0.0003] {
        let c = synchronous(&lop(m), s).0;
        let gap = c.iter().zip(&at_zero).map(|(a, b)| (a / b - 1.0).abs()).fold(0.0, f64::max);
        println!("preload {m}: largest change from m = 0 {:.2e}", gap);
        assert!(gap < previous, "not converging to m = 0");
        previous = gap;
    }
    assert!(previous < 2e-3, "{previous}");
}

#[test]
fn with_a_small_preload_the_nonlinear_y_response_is_the_kc_one() {
    // The side pads carry a whole film of small pressure; harmonic y forcing of 0.1 % of the load.
    let b = lop(0.01);
    let w = b.load_for_sommerfeld(OMEGA, 0.316);
    let mut model = BearingModel::new(b.clone());
    let eq = equilibrium::equilibrium(&mut model, &OperatingPoint { omega: OMEGA, load: [w, 0.0] }).unwrap();
    let rotor = Rotor::rigid(w / 9.81);
    for ratio in [0.5, 1.0] {
        let amp = 1e-3 * w;
        let kc = frequency_response(
            &model,
            &eq,
            &rotor,
            ModelKind::Kc,
            ratio * OMEGA,
            [Complex::new(0.0, 0.0), Complex::new(amp, 0.0)],
        )
        .unwrap()[1];
        let f = ratio * OMEGA / (2.0 * PI);
        let h = HarmonicForce { axis: 1, amplitude: amp, frequency: f, phase: 0.0 };
        let inputs = Inputs {
            speed: SpeedProfile::Constant(OMEGA),
            static_load: [w, 0.0],
            external: [0.0, 0.0],
            harmonics: vec![h],
        };
        let mut sim = Simulation::new(b.clone(), rotor, ModelKind::Nonlinear, inputs, Settings::default()).unwrap();
        let y0 = sim.equilibrium().y;
        let period = 1.0 / f;
        for _ in 0..10 {
            sim.step(period).unwrap();
        }
        let (mut c, mut sn, n) = (0.0, 0.0, 256);
        for _ in 0..n {
            sim.step(period / 64.0).unwrap();
            let ph = 2.0 * PI * f * sim.state().time;
            let y = sim.state().journal[1] - y0;
            c += y * ph.cos();
            sn += y * ph.sin();
        }
        let nl = Complex::new(2.0 * c / n as f64, -2.0 * sn / n as f64);
        let e = (nl - kc).norm() / kc.norm();
        println!(
            "preload 0.01, Λ {ratio}: |y| nonlinear {:.4e}, KC {:.4e} m, difference {e:.2e}",
            nl.norm(),
            kc.norm()
        );
        assert!(e < 0.01, "{e}");
    }
}

/// At m = 0 the side pads are flooded: uniform films of zero pressure. The KC model takes their
/// full-film matrices, and with them (as in the limit m → 0, continuously) the y mode of this
/// heavy rigid rotor is unstable, so there is no steady forced response to compare. The
/// small-signal bridge is then the free motion: released from a tiny y displacement, the
/// nonlinear model's oscillation grows at the KC eigenvalue, because its flooded pads' films may
/// fall below the groove pressure by the supply pressure (`FLOODED_MARGIN`) before they cavitate
/// and so respond as the full films the KC matrices describe.
#[test]
fn at_zero_preload_the_nonlinear_y_motion_follows_the_kc_eigenvalue() {
    let b = lop(0.0);
    let w = b.load_for_sommerfeld(OMEGA, 0.316);
    let mut model = BearingModel::new(b.clone());
    let eq = equilibrium::equilibrium(&mut model, &OperatingPoint { omega: OMEGA, load: [w, 0.0] }).unwrap();
    assert!(eq.pads[1].loads.flooded && eq.pads[3].loads.flooded);
    let rotor = Rotor::rigid(w / 9.81);
    let kc = tiltpad::dynamics::linear::modes(&model, &eq, &rotor, ModelKind::Kc, 0.0);
    let y_mode = kc.iter().filter(|m| m.frequency > 0.0 && m.labels().direction == "y").copied().next().unwrap();
    let inputs =
        Inputs { speed: SpeedProfile::Constant(OMEGA), static_load: [w, 0.0], external: [0.0, 0.0], harmonics: vec![] };
    let mut sim = Simulation::new(b, rotor, ModelKind::Nonlinear, inputs, Settings::default()).unwrap();
    let y0 = sim.equilibrium().y;
    let mut st = sim.state().clone();
    st.journal[1] += 1e-10;
    sim.set_state(st).unwrap();
    let f = y_mode.frequency / (2.0 * PI);
    let dt = 1.0 / (f * 80.0);
    let mut ys = vec![];
    for _ in 0..(80 * 8) {
        sim.step(dt).unwrap();
        ys.push(sim.state().journal[1] - y0);
    }
    let (frequency, log_dec, last_peak) = common::free_oscillation(&ys, dt);
    println!(
        "m = 0: nonlinear {:.3} Hz, log dec {log_dec:.4} (largest |y| {:.2e} m); KC {:.3} Hz, log dec {:.4}",
        frequency / (2.0 * PI),
        last_peak,
        f,
        y_mode.log_decrement
    );
    assert!(y_mode.log_decrement < 0.0, "the KC y mode grows at m = 0");
    assert!((frequency / y_mode.frequency - 1.0).abs() < 0.01, "frequency {frequency} vs {}", y_mode.frequency);
    assert!((log_dec / y_mode.log_decrement - 1.0).abs() < 0.03, "log dec {log_dec} vs {}", y_mode.log_decrement);
}
