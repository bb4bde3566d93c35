//! The bearing element (the caller owns the journal) and the force Jacobian a co-simulation master
//! couples with: the Jacobian against central differences of the forces, on every model; a
//! bearing element driven along a journal run's trajectory reproduces that run's bearing forces,
//! converging as the hold interval shrinks.

mod common;

use std::f64::consts::PI;
use tiltpad::dynamics::*;

const LOAD: f64 = 10670.0;

fn inputs(harmonics: Vec<HarmonicForce>) -> Inputs {
    Inputs {
        speed: SpeedProfile::Constant(7000.0 * PI / 30.0),
        static_load: [LOAD, 0.0],
        external: [0.0, 0.0],
        harmonics,
    }
}

/// Jacobian of a bearing element at a displaced, moving journal against central differences.
fn check_jacobian(name: &str, kind: ModelKind) {
    let b = common::example(name);
    let cp = b.clearance;
    let mut sim = Simulation::bearing_element(b, kind, inputs(vec![]), Settings::default()).unwrap();
    let omega = 7000.0 * PI / 30.0;
    let eq = sim.equilibrium().clone();
    let j0 = [eq.x + 0.05 * cp, eq.y - 0.02 * cp, 0.01 * cp * omega, 0.02 * cp * omega];
    sim.set_journal(j0).unwrap();
    // 1 ms on: the pads are off their equilibrium too.
    sim.step(1e-3).unwrap();
    let j0 = sim.state().journal;
    sim.set_journal(j0).unwrap();
    let jac = sim.force_jacobian().unwrap();
    let steps = [1e-5 * cp, 1e-5 * cp, 1e-5 * cp * omega, 1e-5 * cp * omega];
    let mut worst: f64 = 0.0;
    for u in 0..4 {
        let mut f = [[0.0; 2]; 2];
        for (side, sign) in [1.0, -1.0].iter().enumerate() {
            let mut j = j0;
            j[u] += sign * steps[u];
            sim.set_journal(j).unwrap();
            f[side] = sim.outputs().force;
        }
        for r in 0..2 {
            let fd = (f[0][r] - f[1][r]) / (2.0 * steps[u]);
            // Scale: the largest entry of the same block (stiffness or damping).
            let block = if u < 2 { 0 } else { 2 };
            let scale = (0..2)
                .flat_map(|rr| (block..block + 2).map(move |c| (rr, c)))
                .map(|(rr, c)| jac[rr][c].abs())
                .fold(0.0, f64::max);
            worst = worst.max((jac[r][u] - fd).abs() / scale);
        }
    }
    println!("{name} {kind:?}: Jacobian vs central differences, worst {worst:.2e} of the block's largest entry");
    assert!(worst < 1e-6, "{name} {kind:?}: {worst:e}");
}

#[test]
fn force_jacobian_equals_central_differences() {
    for kind in [ModelKind::Kc, ModelKind::Synchronous, ModelKind::Nonlinear] {
        check_jacobian("five-pad-lbp.json", kind);
    }
    check_jacobian("five-pad-lbp-flexible.json", ModelKind::Nonlinear);
    check_jacobian("five-pad-lbp-flexible.json", ModelKind::Kc);
}

#[test]
fn bearing_element_at_the_equilibrium_carries_the_static_load() {
    let b = common::example("five-pad-lbp.json");
    let mut sim = Simulation::bearing_element(b, ModelKind::Nonlinear, inputs(vec![]), Settings::default()).unwrap();
    for _ in 0..10 {
        sim.step(1e-3).unwrap();
    }
    let f = sim.outputs().force;
    println!("force after 10 ms at the equilibrium: {f:?}");
    assert!((f[0] + LOAD).abs() < 1e-6 * LOAD && f[1].abs() < 1e-6 * LOAD, "{f:?}");
}

/// Largest bearing-force difference (relative to the load) between a journal run and a bearing
/// element that is given the run's journal state every `hold` seconds; with `smooth`, also the
/// acceleration that takes its velocity to the run's next one (a host that knows its rotor's
/// acceleration), else it moves on at the held velocity.
fn replay_error(hold: f64) -> f64 {
    replay(hold, false)
}

fn replay(hold: f64, smooth: bool) -> f64 {
    let b = common::example("five-pad-lbp.json");
    let h = HarmonicForce { axis: 1, amplitude: 1500.0, frequency: 90.0, phase: 0.0 };
    let mut journal_run =
        Simulation::new(b.clone(), Rotor::rigid(50.0), ModelKind::Nonlinear, inputs(vec![h]), Settings::default())
            .unwrap();
    let mut element =
        Simulation::bearing_element(b, ModelKind::Nonlinear, inputs(vec![]), Settings::default()).unwrap();
    let n = (0.01 / hold).round() as usize;
    let mut worst: f64 = 0.0;
    for _ in 0..n {
        let start = journal_run.state().journal;
        element.set_journal(start).unwrap();
        journal_run.step(hold).unwrap();
        if smooth {
            let end = journal_run.state().journal;
            let acceleration = [(end[2] - start[2]) / hold, (end[3] - start[3]) / hold];
            element.place_journal_path(start, acceleration).unwrap();
        }
        element.step(hold).unwrap();
        element.set_journal(journal_run.state().journal).unwrap();
        let (a, e) = (journal_run.outputs().force, element.outputs().force);
        worst = worst.max((a[0] - e[0]).hypot(a[1] - e[1]) / LOAD);
    }
    worst
}

#[test]
fn bearing_element_replays_a_journal_run_and_converges_with_the_hold_interval() {
    let coarse = replay_error(2e-4);
    let fine = replay_error(1e-4);
    println!(
        "bearing element vs journal run: force difference {coarse:.3e} (hold 0.2 ms), {fine:.3e} (0.1 ms) of the load"
    );
    // The pad tilts lag by O(hold) under the held velocity: at least first order.
    assert!(fine < 0.6 * coarse, "no convergence: {coarse:e} -> {fine:e}");
    assert!(fine < 1e-2, "{fine:e}");
}

#[test]
fn a_journal_path_with_its_acceleration_replays_a_journal_run_closer() {
    // Given the acceleration too, the element's journal velocity is continuous through the hold
    // points and ends where the run's does.
    let (chord, coarse, fine) = (replay(1e-4, false), replay(2e-4, true), replay(1e-4, true));
    println!(
        "bearing element with the journal's acceleration vs journal run: {coarse:.3e} (hold 0.2 ms), {fine:.3e} (0.1 ms) of the load; at the held velocity {chord:.3e} (0.1 ms)"
    );
    // Observed 6.6e-4 against 4.6e-3 at the held velocity (0.14), and 2.6e-3 -> 6.6e-4 as the
    // hold halves (0.25: second order, where the held velocity is first order).
    assert!(fine < 0.5 * chord, "{fine:e} against {chord:e} at the held velocity");
    assert!(fine < 0.4 * coarse, "not second order: {coarse:e} -> {fine:e}");
}

#[test]
fn a_journal_path_ends_where_its_acceleration_takes_it() {
    let b = common::example("five-pad-lbp.json");
    let cp = b.clearance;
    let mut sim = Simulation::bearing_element(b, ModelKind::Nonlinear, inputs(vec![]), Settings::default()).unwrap();
    let eq = sim.equilibrium().clone();
    let (v, a, h) = ([0.02 * cp * 733.0, -0.01 * cp * 733.0], [3.0, -1.5], 2e-4);
    sim.place_journal_path([eq.x, eq.y, v[0], v[1]], a).unwrap();
    sim.step(h).unwrap();
    let j = sim.state().journal;
    let exact =
        [eq.x + v[0] * h + 0.5 * a[0] * h * h, eq.y + v[1] * h + 0.5 * a[1] * h * h, v[0] + a[0] * h, v[1] + a[1] * h];
    for k in 0..4 {
        let scale = if k < 2 { cp } else { cp * 733.0 };
        assert!((j[k] - exact[k]).abs() < 1e-9 * scale, "component {k}: {} vs {}", j[k], exact[k]);
    }
    // A state holding a non-finite acceleration is refused, naming it.
    let mut bad = sim.state().clone();
    bad.journal_acceleration = Some([f64::NAN, 0.0]);
    let e = sim.set_state(bad).unwrap_err().to_string();
    assert!(e.contains("state.journal_acceleration[0]"), "{e}");
    assert!(sim.place_journal_path(j, [f64::INFINITY, 0.0]).unwrap_err().to_string().contains("journal ax"));
}

#[test]
fn pad_loads_start_at_the_equilibrium_pivot_loads_and_follow_the_state() {
    let b = common::example("five-pad-lbp.json");
    for kind in [ModelKind::Nonlinear, ModelKind::Kc, ModelKind::Synchronous] {
        let mut sim =
            Simulation::new(b.clone(), Rotor::rigid(50.0), kind, inputs(vec![]), Settings::default()).unwrap();
        let eq: Vec<f64> = sim.equilibrium().pads.iter().map(|p| p.loads.radial).collect();
        let start = sim.outputs().pad_loads;
        for (a, e) in start.iter().zip(&eq) {
            assert!((a - e).abs() <= 1e-6 * LOAD, "{kind:?}: {start:?} vs {eq:?}");
        }
        // A push against the load unloads the bottom pads and loads the top ones, except in the
        // synchronous model, whose pads are condensed away (their loads stay at equilibrium).
        let mut pushed = sim.inputs().clone();
        pushed.external = [-0.2 * LOAD, 0.0];
        sim.set_inputs(pushed).unwrap();
        sim.step(5e-3).unwrap();
        let moved = sim.outputs().pad_loads;
        let changed = moved.iter().zip(&eq).any(|(a, e)| (a - e).abs() > 1e-3 * LOAD);
        assert_eq!(changed, kind != ModelKind::Synchronous, "{kind:?}: {moved:?} vs {eq:?}");
        assert!(moved.iter().all(|v| v.is_finite() && *v >= -1e-9 * LOAD), "{kind:?}: {moved:?}");
    }
}
