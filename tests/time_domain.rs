//! The time domain against the linear models it must reproduce, and its contracts: the bridge
//! (small harmonic motion of the nonlinear model = the KC impedance), free decay = the KC
//! eigenvalue, determinism and state round-trip, a clean stop when the film collapses.

mod common;

use nalgebra::Complex;
use std::f64::consts::PI;
use tiltpad::dynamics::linear::{frequency_response, modes};
use tiltpad::dynamics::*;
use tiltpad::equilibrium::equilibrium;
use tiltpad::*;

const RPM: f64 = 7000.0;
const LOAD: f64 = 10670.0;

fn omega() -> f64 {
    RPM * PI / 30.0
}

fn inputs(harmonics: Vec<HarmonicForce>) -> Inputs {
    Inputs { speed: SpeedProfile::Constant(omega()), static_load: [LOAD, 0.0], external: [0.0, 0.0], harmonics }
}

fn patched(name: &str, patch: &[(&str, serde_json::Value)]) -> Bearing {
    let text = std::fs::read_to_string(format!("{}/examples/{name}", env!("CARGO_MANIFEST_DIR"))).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    for (k, val) in patch {
        v[*k] = val.clone();
    }
    common::bearing(&v.to_string())
}

/// Steady complex amplitude of the journal's x motion at the forcing frequency, from a
/// simulation forced along x: settle, then project 4 periods onto cos/sin.
fn steady_amplitude(b: &Bearing, rotor: Rotor, kind: ModelKind, ratio: f64, amplitude: f64) -> Complex<f64> {
    let f = ratio * omega() / (2.0 * PI);
    let h = HarmonicForce { axis: 0, amplitude, frequency: f, phase: 0.0 };
    let mut sim = Simulation::new(b.clone(), rotor, kind, inputs(vec![h]), Settings::default()).unwrap();
    let x0 = sim.equilibrium().x;
    let period = 1.0 / f;
    for _ in 0..8 {
        sim.step(period).unwrap();
    }
    let samples = 4 * 64;
    let (mut c, mut s) = (0.0, 0.0);
    for _ in 0..samples {
        sim.step(period / 64.0).unwrap();
        let ph = 2.0 * PI * f * sim.state().time;
        let x = sim.state().journal[0] - x0;
        c += x * ph.cos();
        s += x * ph.sin();
    }
    Complex::new(2.0 * c / samples as f64, -2.0 * s / samples as f64)
}

fn bridge(b: Bearing, rotor: Rotor, label: &str) {
    let mut m = BearingModel::new(b.clone());
    let eq = equilibrium(&mut m, &OperatingPoint { omega: omega(), load: [LOAD, 0.0] }).unwrap();
    let amplitude = 0.01 * LOAD;
    for ratio in [0.5, 1.0, 2.0] {
        let force = [Complex::new(amplitude, 0.0), Complex::new(0.0, 0.0)];
        let kc = frequency_response(&m, &eq, &rotor, ModelKind::Kc, ratio * omega(), force).unwrap()[0];
        let sync = frequency_response(&m, &eq, &rotor, ModelKind::Synchronous, ratio * omega(), force).unwrap()[0];
        let nonlinear = steady_amplitude(&b, rotor, ModelKind::Nonlinear, ratio, amplitude);
        let kc_time = steady_amplitude(&b, rotor, ModelKind::Kc, ratio, amplitude);
        let e_nl = (nonlinear - kc).norm() / kc.norm();
        let e_kc = (kc_time - kc).norm() / kc.norm();
        let e_sync = (sync - kc).norm() / kc.norm();
        // Both time runs share the integrator and the projection onto the forcing: their
        // difference is what the film's nonlinearity leaves at this amplitude.
        let e_same = (nonlinear - kc_time).norm() / kc.norm();
        println!(
            "{label} Λ {ratio}: |x| nonlinear {:.4e}, KC {:.4e}, synchronous {:.4e} m; nonlinear vs KC {:.2e}, KC in time vs its impedance {:.2e}, nonlinear vs KC in time {:.2e}, synchronous vs KC {:.3}",
            nonlinear.norm(),
            kc.norm(),
            sync.norm(),
            e_nl,
            e_kc,
            e_same,
            e_sync
        );
        // Observed 1.2e-4–3.9e-4 (nonlinear vs KC) and 1.2e-5–1.4e-4 (nonlinear vs the KC time
        // model, the same integrator and projection) over the four bearings and three ratios:
        // bounds a factor 3 above the largest.
        assert!(e_nl < 1.2e-3, "{label} Λ {ratio}: nonlinear differs from KC by {e_nl:.2e}");
        assert!(e_same < 4e-4, "{label} Λ {ratio}: nonlinear differs from the KC time model by {e_same:.2e}");
        // Observed 1.3e-4–4.4e-4: the integrator's and the projection's error (a factor 2.3).
        assert!(e_kc < 1e-3, "{label} Λ {ratio}: the KC time model differs from its impedance by {e_kc:.2e}");
        if ratio == 1.0 {
            assert!(e_sync < 1e-9, "synchronous = KC at Λ = 1");
        } else {
            // Rigid pivots: 13 % and 27 %; a flexible pivot flattens the dependency (the seed's
            // conclusion), to ~4 % below synchronous here.
            assert!(e_sync > 0.02, "{label} Λ {ratio}: synchronous only {e_sync:.4} from KC");
        }
    }
}

/// The Python package shares a `Simulation` between threads (its `pyclass` must be `Sync`) and
/// ensembles send them to workers: a part that is not `Send + Sync` (a `Box<dyn Stepper>` once)
/// breaks the Python build, which the Rust tests do not compile. Checked here at compile time.
#[test]
fn a_simulation_can_be_shared_between_threads() {
    fn shared<T: Send + Sync>() {}
    shared::<Simulation>();
    shared::<SimState>();
}

#[test]
fn bridge_nonlinear_equals_kc_for_small_harmonic_motion() {
    bridge(common::example("five-pad-lbp.json"), Rotor::rigid(100.0), "rigid pivots");
}

#[test]
fn bridge_with_flexible_pivots() {
    // Massless pads on flexible pivots: tilt and pivot deflection are a 2×2 constraint.
    let b = patched("five-pad-lbp.json", &[("pivot_stiffness", serde_json::json!(1.17e9))]);
    bridge(b, Rotor::rigid(100.0), "flexible pivots");
}

#[test]
fn bridge_with_hertz_pivots() {
    // Ball-in-socket pivots: the nonlinear model carries F(ξ) ∝ ξ^(3/2), the KC model its tangent
    // at the equilibrium; small motion must not tell them apart.
    let b = patched(
        "five-pad-lbp.json",
        &[
            ("pivot_stiffness", serde_json::Value::Null),
            ("pivot", serde_json::json!({"type": "ball_in_socket", "radius": 12.7e-3, "seat_radius": 13.0e-3})),
        ],
    );
    bridge(b, Rotor::rigid(100.0), "Hertz pivots");
}

#[test]
fn bridge_with_pad_inertia_and_mass() {
    // Steel pads: tilt and pivot are dynamic states with inertia and mass.
    let b = patched(
        "five-pad-lbp.json",
        &[
            ("pivot_stiffness", serde_json::json!(1.17e9)),
            ("pad_density", serde_json::json!(7850.0)),
            ("pad_inertia", serde_json::Value::Null),
        ],
    );
    assert!(b.pad_inertia > 0.0 && b.pad_mass > 0.0);
    bridge(b, Rotor::rigid(100.0), "pad inertia");
}

#[test]
fn free_decay_matches_the_kc_eigenvalue() {
    let b = common::example("five-pad-jeffcott.json");
    let cfg = tiltpad::config::load_file(std::path::Path::new(&format!(
        "{}/examples/five-pad-jeffcott.json",
        env!("CARGO_MANIFEST_DIR")
    )))
    .unwrap()
    .0;
    let rotor = cfg.rotor.unwrap().validate().unwrap();
    let mut m = BearingModel::new(b.clone());
    let eq = equilibrium(&mut m, &OperatingPoint { omega: omega(), load: [LOAD, 0.0] }).unwrap();
    let kc_modes = modes(&m, &eq, &rotor, ModelKind::Kc, 0.0);
    let sync_modes = modes(&m, &eq, &rotor, ModelKind::Synchronous, 0.0);
    let mut sim = Simulation::new(b, rotor, ModelKind::Nonlinear, inputs(vec![]), Settings::default()).unwrap();
    // Kick the disk along x and record its x motion.
    let mut st = sim.state().clone();
    let x0 = st.disk.unwrap()[0];
    st.disk.as_mut().unwrap()[0] += 2e-6;
    sim.set_state(st).unwrap();
    let dt = 1.0 / (70.0 * 80.0);
    let mut xs = vec![];
    for _ in 0..(80 * 24) {
        sim.step(dt).unwrap();
        xs.push(sim.state().disk.unwrap()[0] - x0);
    }
    let (frequency, log_dec, _) = common::free_oscillation(&xs, dt);
    // The x mode is the one nearest in frequency.
    let nearest = |ms: &[tiltpad::dynamics::linear::Mode]| {
        *ms.iter()
            .filter(|m| m.frequency > 0.0)
            .min_by(|a, b| (a.frequency - frequency).abs().total_cmp(&(b.frequency - frequency).abs()))
            .unwrap()
    };
    let kc = nearest(&kc_modes);
    let sync = nearest(&sync_modes);
    println!(
        "free decay: {:.3} Hz, log dec {:.4}; KC {:.3} Hz {:.4}; synchronous {:.3} Hz {:.4}",
        frequency / (2.0 * PI),
        log_dec,
        kc.frequency / (2.0 * PI),
        kc.log_decrement,
        sync.frequency / (2.0 * PI),
        sync.log_decrement
    );
    assert!(common::rel(frequency, kc.frequency) < 0.002, "frequency {frequency} vs {}", kc.frequency);
    assert!(common::rel(log_dec, kc.log_decrement) < 0.05, "log dec {log_dec} vs {}", kc.log_decrement);
    assert!(
        common::rel(sync.log_decrement, kc.log_decrement) > 0.15,
        "the synchronous model's damping must differ clearly here"
    );
}

#[test]
fn state_round_trip_is_bit_identical_and_runs_are_deterministic() {
    let b = common::example("five-pad-lbp.json");
    let h = HarmonicForce { axis: 1, amplitude: 300.0, frequency: 45.0, phase: 0.3 };
    let mut rotor = Rotor::rigid(80.0);
    rotor.unbalance = 2e-4;
    let run = |sim: &mut Simulation, n: usize| -> Vec<[f64; 4]> {
        (0..n)
            .map(|_| {
                sim.step(2.5e-4).unwrap();
                sim.state().journal
            })
            .collect()
    };
    for integrator in IntegratorKind::ALL {
        let settings = Settings { integrator, ..Settings::default() };
        let make = || Simulation::new(b.clone(), rotor, ModelKind::Nonlinear, inputs(vec![h]), settings).unwrap();
        let mut a = make();
        let whole = run(&mut a, 40);
        let mut b1 = make();
        let first = run(&mut b1, 20);
        let saved = serde_json::to_string(b1.state()).unwrap();
        let mut b2 = make();
        b2.set_state(serde_json::from_str(&saved).unwrap()).unwrap();
        let second = run(&mut b2, 20);
        let joined: Vec<[f64; 4]> = first.into_iter().chain(second).collect();
        assert_eq!(whole, joined, "{integrator:?}: restored run differs");
        assert_eq!(a.state(), b2.state(), "{integrator:?}");
        let mut c = make();
        assert_eq!(run(&mut c, 40), whole, "{integrator:?}: two runs differ");
    }
}

/// The journal's (x, y) about the equilibrium every `interval` for `duration`, from rest at the
/// static equilibrium of a rigid 50 kg rotor with unbalance `me` on the bearing `file`.
fn orbit(file: &str, integrator: IntegratorKind, rtol: f64, me: f64, duration: f64, interval: f64) -> Vec<[f64; 2]> {
    let b = common::example(file);
    let mut rotor = Rotor::rigid(50.0);
    rotor.unbalance = me;
    let mut settings = Settings { integrator, ..Settings::default() };
    settings.tolerances.rtol = rtol;
    let rpm = if file.contains("16000") { 16000.0 } else { RPM };
    let speed = SpeedProfile::constant_rpm(rpm).unwrap();
    let inputs = Inputs { speed, ..inputs(vec![]) };
    let mut sim = Simulation::new(b, rotor, ModelKind::Nonlinear, inputs, settings).unwrap();
    let (x0, y0) = (sim.equilibrium().x, sim.equilibrium().y);
    (0..(duration / interval).round() as usize)
        .map(|_| {
            sim.step(interval).unwrap();
            let j = sim.state().journal;
            [j[0] - x0, j[1] - y0]
        })
        .collect()
}

/// Largest distance between two orbits, relative to the reference's largest radius, after the
/// first `skip` samples.
fn orbit_difference(a: &[[f64; 2]], reference: &[[f64; 2]], skip: usize) -> f64 {
    let size = reference[skip..].iter().map(|p| p[0].hypot(p[1])).fold(0.0, f64::max);
    let worst =
        a[skip..].iter().zip(&reference[skip..]).map(|(p, q)| (p[0] - q[0]).hypot(p[1] - q[1])).fold(0.0, f64::max);
    worst / size
}

/// The default integrator and tolerance against Dormand–Prince at 1e-10, outputs every 0.1 ms:
/// the largest distance between the orbits relative to the reference orbit's radius.
fn default_against_tight_reference(file: &str, me: f64, duration: f64, skip: usize, label: &str) -> f64 {
    let reference = orbit(file, IntegratorKind::Dopri5, 1e-10, me, duration, 1e-4);
    let rosenbrock = orbit(file, IntegratorKind::default(), Settings::default().tolerances.rtol, me, duration, 1e-4);
    let e = orbit_difference(&rosenbrock, &reference, skip);
    println!("{label}: ROS34PW2 at the default tolerance vs Dormand–Prince at 1e-10: {e:.2e} of the orbit");
    e
}

#[test]
fn the_rosenbrock_orbit_is_within_a_thousandth_of_a_tight_dormand_prince_run() {
    // Small unbalance on the five-pad bearing at 7000 rpm (orbit radius 0.15 µm). Observed
    // 4.5e-4; the bound is the accuracy the default promises (0.1 % of the orbit).
    let e = default_against_tight_reference("five-pad-lbp.json", 1e-4, 0.02, 20, "7000 rpm");
    assert!(e < 1e-3, "{e:e}");
}

#[test]
fn the_16000_rpm_orbit_is_within_a_thousandth_of_a_tight_dormand_prince_run() {
    // The turbulent 16 000 rpm case (orbit radius 1.1 µm, 267 Hz forcing). Observed 1.2e-4;
    // bound 4e-4 (a factor of 3; the promise is 1e-3).
    let e = default_against_tight_reference("five-pad-lbp-16000.json", 1e-4, 0.02, 20, "16 000 rpm");
    assert!(e < 4e-4, "{e:e}");
}

#[test]
fn the_large_orbit_is_within_a_thousandth_of_a_tight_dormand_prince_run() {
    // Unbalance force half the static load: an orbit of 24 µm radius with pads loading and
    // unloading. Observed 3.9e-6 (the absolute tolerance, 1e-6 Cp, is 5e-6 of this orbit);
    // bound 1.5e-5.
    let me = 0.5 * LOAD / (omega() * omega());
    let e = default_against_tight_reference("five-pad-lbp.json", me, 0.01, 10, "large orbit");
    assert!(e < 1.5e-5, "{e:e}");
}

#[test]
fn the_linear_models_follow_the_speed_in_a_run_up() {
    // A run-up from 5000 to 8000 rpm: at the end the KC and synchronous journals sit at the static
    // equilibrium of 8000 rpm (their coefficients and equilibria follow the speed), not of 5000.
    let b = common::example("five-pad-lbp.json");
    let speed = SpeedProfile::piecewise_rpm(&[(0.0, 5000.0), (0.05, 8000.0)]).unwrap();
    let op = |rpm: f64| OperatingPoint { omega: rpm * PI / 30.0, load: [LOAD, 0.0] };
    let mut m = BearingModel::new(b.clone());
    let (start, end) = (equilibrium(&mut m, &op(5000.0)).unwrap(), equilibrium(&mut m, &op(8000.0)).unwrap());
    let cp = b.clearance;
    for kind in [ModelKind::Kc, ModelKind::Synchronous] {
        let inp = Inputs { speed: speed.clone(), static_load: [LOAD, 0.0], external: [0.0, 0.0], harmonics: vec![] };
        let mut sim = Simulation::new(b.clone(), Rotor::rigid(50.0), kind, inp, Settings::default()).unwrap();
        assert_eq!(sim.state().journal[0], start.x);
        sim.step(0.08).unwrap();
        let j = sim.state().journal;
        println!(
            "{kind:?}: journal x {:.4} um at 8000 rpm, equilibrium {:.4} um (from {:.4})",
            j[0] * 1e6,
            end.x * 1e6,
            start.x * 1e6
        );
        assert!((j[0] - end.x).abs() < 1e-4 * cp && (j[1] - end.y).abs() < 1e-4 * cp, "{kind:?}: {j:?}");
    }
}

#[test]
fn massless_rates_are_a_function_of_the_state_not_of_their_warm_start() {
    // The same state restored with garbage in its stored (warm-start) rates continues as the
    // original: what a rejected trial step or a previous evaluation left cannot leak into the
    // next evaluation.
    let b = common::example("five-pad-lbp.json");
    let mut rotor = Rotor::rigid(50.0);
    rotor.unbalance = 2e-3;
    for integrator in IntegratorKind::ALL {
        let settings = Settings { integrator, ..Settings::default() };
        let mut a = Simulation::new(b.clone(), rotor, ModelKind::Nonlinear, inputs(vec![]), settings).unwrap();
        a.step(2e-3).unwrap();
        let mut state = a.state().clone();
        state.lookahead = None;
        a.set_state(state.clone()).unwrap();
        let mut garbage = state.clone();
        for (k, p) in garbage.pads.iter_mut().enumerate() {
            p.tilt_rate = 1e-2 * (k as f64 - 2.0);
        }
        let mut g = Simulation::new(b.clone(), rotor, ModelKind::Nonlinear, inputs(vec![]), settings).unwrap();
        g.set_state(garbage).unwrap();
        a.step(1e-3).unwrap();
        g.step(1e-3).unwrap();
        let (ja, jg) = (a.state().journal, g.state().journal);
        let d = (ja[0] - jg[0]).hypot(ja[1] - jg[1]);
        assert!(d < 1e-6 * b.clearance, "{integrator:?}: {d:e} m");
        for (p, q) in a.state().pads.iter().zip(&g.state().pads) {
            assert!(
                (p.tilt_rate - q.tilt_rate).abs() <= 1e-6 * p.tilt_rate.abs().max(1e-6),
                "{integrator:?}: {p:?} vs {q:?}"
            );
        }
    }
}

#[test]
fn film_collapse_stops_cleanly_and_keeps_the_last_valid_state() {
    // A sudden load four times the static one on a light rotor: the journal sinks into the film
    // until the minimum film passes the stated limit (here 15 % of Cp, so that it happens early).
    let b = common::example("five-pad-lbp.json");
    let mut inp = inputs(vec![]);
    inp.external = [4.0 * LOAD, 0.0];
    let settings = Settings { min_film_fraction: 0.15, ..Settings::default() };
    let mut sim = Simulation::new(b, Rotor::rigid(50.0), ModelKind::Nonlinear, inp, settings).unwrap();
    let mut stopped = None;
    for _ in 0..200 {
        if let Err(e) = sim.step(1e-4) {
            stopped = Some(e);
            break;
        }
    }
    let e = stopped.expect("a fivefold load must close the film past 15 % of Cp");
    assert!(matches!(e, SimError::Stopped { .. }) && e.to_string().contains("minimum film"), "{e}");
    let o = sim.outputs();
    assert!(o.journal.iter().all(|v| v.is_finite()) && o.min_film >= 0.15 * 112e-6, "{o:?}");
    // Stepping on fails the same way and never leaves the valid range.
    let before = sim.state().time;
    assert!(sim.step(1e-4).is_err());
    let o = sim.outputs();
    assert!(o.time >= before && o.journal.iter().all(|v| v.is_finite()) && o.min_film >= 0.15 * 112e-6);
}

#[test]
fn run_up_from_low_speed_follows_the_profile() {
    let b = common::example("five-pad-lbp.json");
    let speed = SpeedProfile::piecewise_rpm(&[(0.0, 500.0), (0.05, 7000.0)]).unwrap();
    let mut rotor = Rotor::rigid(50.0);
    rotor.unbalance = 1e-4;
    let inp = Inputs { speed, static_load: [LOAD, 0.0], external: [0.0, 0.0], harmonics: vec![] };
    let mut sim = Simulation::new(b, rotor, ModelKind::Nonlinear, inp, Settings::default()).unwrap();
    let e_start = sim.state().journal[0];
    for _ in 0..60 {
        sim.step(1e-3).unwrap();
    }
    let o = sim.outputs();
    assert!((o.speed - omega()).abs() < 1e-9);
    // The journal rises in its film as the speed grows (lower eccentricity at 7000 rpm).
    assert!(o.journal[0] < e_start && o.min_film > 10e-6, "x {} from {e_start}", o.journal[0]);
    // rotor angle = ∫Ω dt = area under the profile
    let expected = (500.0 + 7000.0) / 2.0 * PI / 30.0 * 0.05 + omega() * 0.01;
    assert!((sim.state().angle - expected).abs() < 1e-6 * expected);
}

fn jeffcott() -> (Bearing, Rotor) {
    let path = format!("{}/examples/five-pad-jeffcott.json", env!("CARGO_MANIFEST_DIR"));
    let (cfg, b) = tiltpad::config::load_file(std::path::Path::new(&path)).unwrap();
    (b, cfg.rotor.unwrap().validate().unwrap())
}

/// Largest journal whirl radius about its mean over [a, b) of a sampled run.
fn whirl(samples: &[(f64, [f64; 4])], a: f64, b: f64) -> f64 {
    let seg: Vec<_> = samples.iter().filter(|s| s.0 >= a && s.0 < b).collect();
    let (mx, my) = seg.iter().fold((0.0, 0.0), |acc, s| (acc.0 + s.1[0], acc.1 + s.1[1]));
    let (mx, my) = (mx / seg.len() as f64, my / seg.len() as f64);
    seg.iter().map(|s| (s.1[0] - mx).hypot(s.1[1] - my)).fold(0.0, f64::max)
}

/// Past the KC threshold (3 × Q_KC on the Jeffcott example) the nonlinear model grows from the
/// equilibrium at the KC eigenvalue's rate while the whirl is small, then slower as the film
/// stiffens, until the orbit reaches the film's limit (2 % of Cp) and the run stops cleanly there.
/// There is no limit cycle inside the film's range at this cross-coupling: run on (probe to 6 s),
/// the whirl grew ×2.3 per 0.2 s up to 1.6 s (the KC rate), ×1.24 at 2.0 s, ×1.03 at 2.4–2.6 s
/// (94 → 97 µm) while the minimum film fell from 24 µm to 3.3 µm, and the film limit stopped the
/// run at 2.658 s. (An earlier version of this test asserted saturation by 2.2 s: the whirl was
/// still growing ×1.23 per 0.2 s there.)
#[test]
#[ignore = "long (~7 min): grows from equilibrium until the film limit"]
fn past_the_kc_threshold_the_nonlinear_model_grows_at_the_kc_rate_then_slower_until_the_film_limit() {
    let (b, mut rotor) = jeffcott();
    let mut m = BearingModel::new(b.clone());
    let eq = equilibrium(&mut m, &OperatingPoint { omega: omega(), load: [LOAD, 0.0] }).unwrap();
    let q_kc = tiltpad::dynamics::linear::threshold(&m, &eq, &rotor, ModelKind::Kc).unwrap();
    rotor.cross_coupling = 3.0 * q_kc;
    // The KC model's growth per 0.2 s of its least stable mode at this cross-coupling.
    let sigma = modes(&m, &eq, &rotor, ModelKind::Kc, rotor.cross_coupling)
        .iter()
        .map(|md| md.eigenvalue.re)
        .fold(f64::NEG_INFINITY, f64::max);
    let kc_growth = (0.2 * sigma).exp();
    let mut sim = Simulation::new(b, rotor, ModelKind::Nonlinear, inputs(vec![]), Settings::default()).unwrap();
    let mut samples = vec![];
    let stop = loop {
        if let Err(e) = sim.step(1e-3) {
            break e;
        }
        samples.push((sim.state().time, sim.state().journal));
        assert!(sim.state().time < 6.0, "the whirl never reached the film limit");
    };
    let end = sim.state().time;
    let growth = |t: f64| whirl(&samples, t, t + 0.2) / whirl(&samples, t - 0.2, t);
    let (linear, late) = (growth(0.8), growth(end - 0.25));
    println!(
        "growth per 0.2 s: KC {kc_growth:.3}, nonlinear {linear:.3} at 0.8 s, {late:.3} before the stop at {end:.3} s \
         ({stop})"
    );
    // The small whirl grows at the KC rate (observed 2.269 against KC's 2.272: 1.3e-3; bound 5e-3).
    assert!((linear / kc_growth - 1.0).abs() < 5e-3, "{linear} vs KC {kc_growth}");
    // The large one grows far slower (observed 1.034, 0.04 of the linear phase's logarithmic
    // growth; bound 0.15): the film stiffens with the orbit.
    assert!(late.ln() < 0.15 * linear.ln(), "{late} vs {linear}");
    // It ends at the film limit, cleanly: the state kept is the one on the limit.
    assert!(stop.to_string().contains("minimum film fell below its limit"), "{stop}");
    assert!(sim.outputs().min_film >= 0.99 * sim.min_film_limit(), "{}", sim.outputs().min_film);
}

#[test]
#[ignore = "long (~4 min): a run-up through the first critical speed"]
fn run_up_through_the_critical_speed_peaks_where_modes_puts_it() {
    let (b, mut rotor) = jeffcott();
    rotor.unbalance = 2e-4;
    // Critical speed: where the first natural frequency equals the running speed.
    let critical = {
        let mut m = BearingModel::new(b.clone());
        let w = 4250.0 * PI / 30.0;
        let eq = equilibrium(&mut m, &OperatingPoint { omega: w, load: [LOAD, 0.0] }).unwrap();
        modes(&m, &eq, &rotor, ModelKind::Kc, 0.0).iter().find(|m| m.frequency > 0.0).unwrap().frequency * 30.0 / PI
    };
    let speed = SpeedProfile::piecewise_rpm(&[(0.0, 2500.0), (4.0, 6000.0)]).unwrap();
    let inp = Inputs { speed, static_load: [LOAD, 0.0], external: [0.0, 0.0], harmonics: vec![] };
    let mut sim = Simulation::new(b, rotor, ModelKind::Nonlinear, inp, Settings::default()).unwrap();
    let mut samples = vec![];
    while sim.state().time < 4.0 {
        sim.step(5e-4).unwrap();
        samples.push((sim.state().time, sim.state().journal));
    }
    let rpm = |t: f64| 2500.0 + 3500.0 * t / 4.0;
    let (mut best, mut best_amp) = (0.0, 0.0);
    let mut t = 0.05;
    while t < 3.95 {
        let a = whirl(&samples, t - 0.025, t + 0.025);
        if a > best_amp {
            best_amp = a;
            best = rpm(t);
        }
        t += 0.025;
    }
    // A run-up at a finite rate passes the peak late: for Ω̇/ω² ≈ 5e-4 and ζ ≈ 0.003 the lag is
    // a few per cent.
    println!("run-up peak {best_amp:.3e} m at {best:.0} rpm; modes: critical at {critical:.0} rpm");
    assert!(best >= critical && best < 1.06 * critical, "peak at {best:.0} rpm, critical {critical:.0} rpm");
}

/// Issue 21's reproducer: an unbalance of 0.2913 kg m (27 × the static load at 7000 rpm) in
/// 10 ms steps. The top pad, nearly unloaded, left a moment residual of 6e-16 N m (round-off)
/// that the massless-rate Newton iteration did not accept and the run stopped at 14.5 ms with
/// "did not converge"; with the residual measured against 1e-6 of the film's natural force the
/// run goes on until the orbit reaches the film limit (2 % of Cp) at 15.6 ms, the valid stop.
#[test]
#[ignore = "about 25 s: the nearly collapsing orbit is very stiff"]
fn a_nearly_unloaded_pad_does_not_stop_a_large_unbalance_run() {
    let b = common::example("five-pad-lbp.json");
    let rotor = Rotor { unbalance: 0.2913, ..Rotor::rigid(50.0) };
    let mut sim = Simulation::new(b, rotor, ModelKind::Nonlinear, inputs(vec![]), Settings::default()).unwrap();
    let stop = (0..5).find_map(|_| sim.step(0.01).err()).expect("the film reaches its limit");
    let text = stop.to_string();
    assert!(text.contains("minimum film fell below its limit"), "{text}");
    assert!(sim.state().time > 0.015, "stopped at {}", sim.state().time);
}

/// Issue 21's acceptance: no spurious stop on a sweep of large unbalances (0.05–0.4 kg m, 10 ms
/// steps). Every run either goes on, reaches the film limit (the valid stop, with that message), or
/// ends a step at its wall-clock budget (10 s here, the FMU's default) at its last good state;
/// never a solver failure on a valid state.
#[test]
#[ignore = "up to a few minutes: the largest unbalances are very stiff"]
fn a_sweep_of_large_unbalances_stops_only_at_the_film_limit_or_the_budget() {
    for k in 1..=8 {
        let unbalance = 0.05 * k as f64;
        let b = common::example("five-pad-lbp.json");
        let rotor = Rotor { unbalance, ..Rotor::rigid(50.0) };
        let mut sim = Simulation::new(b, rotor, ModelKind::Nonlinear, inputs(vec![]), Settings::default()).unwrap();
        sim.set_step_time_budget(Some(10.0)).unwrap();
        let mut how = String::from("ran 30 ms");
        for _ in 0..3 {
            match sim.step(0.01) {
                Ok(_) => continue,
                Err(e @ SimError::TimeLimit { .. }) => {
                    how = format!("budget at t = {:.4e} s ({e})", sim.state().time);
                    break;
                }
                Err(e) => {
                    let text = e.to_string();
                    assert!(text.contains("minimum film fell below its limit"), "unbalance {unbalance}: {text}");
                    how = format!("film limit at t = {:.4e} s", sim.state().time);
                    break;
                }
            }
        }
        eprintln!("unbalance {unbalance:.2} kg m: {how}");
    }
}

/// The threshold Q of each linear model is where its least damped mode's log decrement crosses
/// zero: `threshold` (a bisection on the largest real part) and `modes` (log decrements of the
/// eigenvalues) agree on both sides of it, and the two models' thresholds differ, as the seed
/// paper's point is (the synchronous coefficients misplace it).
#[test]
fn the_threshold_q_is_where_the_least_damped_mode_crosses_zero() {
    let (b, rotor) = jeffcott();
    let mut m = BearingModel::new(b);
    let eq = equilibrium(&mut m, &OperatingPoint { omega: omega(), load: [LOAD, 0.0] }).unwrap();
    let mut thresholds = vec![];
    for kind in [ModelKind::Kc, ModelKind::Synchronous] {
        let q = tiltpad::dynamics::linear::threshold(&m, &eq, &rotor, kind).unwrap();
        let least = |q: f64| {
            modes(&m, &eq, &rotor, kind, q)
                .iter()
                .filter(|m| m.frequency > 0.0)
                .map(|m| m.log_decrement)
                .fold(f64::INFINITY, f64::min)
        };
        let (below, above) = (least(0.999 * q), least(1.001 * q));
        println!("{kind:?}: threshold Q {q:.6e} N/m; least log dec {below:.3e} at 0.999 Q, {above:.3e} at 1.001 Q");
        assert!(q > 0.0 && below > 0.0 && above < 0.0, "{kind:?}: Q {q:e}, log dec {below:e} / {above:e}");
        thresholds.push(q);
    }
    assert!(common::rel(thresholds[0], thresholds[1]) > 0.05, "thresholds {thresholds:?}");
}
