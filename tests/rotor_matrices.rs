//! Rotors given by matrices (issue 23) against the built-in rotors they are made to equal, and
//! a rotor on two bearings against the statics and the modes it must have.
//!
//! - A two-node matrix rotor written to be the Jeffcott rotor of `five-pad-jeffcott.json`
//!   (journal node on the bearing, disk node on a spring k_s, half of k_s on the journal as the
//!   symmetric half-model has it) gives the Jeffcott rotor's time response, modes and unbalance
//!   response.
//! - A symmetric three-node rotor (journal, disk, journal; springs k either side) on two copies of
//!   the bearing under gravity: each bearing carries half the weight, and its modes contain the
//!   Jeffcott rotor's (the symmetric ones: k_s = 2k), found by the whole-rotor equilibrium and
//!   modes of `dynamics::machine`.

mod common;

use std::f64::consts::PI;
use tiltpad::dynamics::linear::modes;
use tiltpad::dynamics::machine::{machine_equilibrium, machine_modes};
use tiltpad::dynamics::rotor::matrices::{MatrixRotor, NodeLoad, NodeUnbalance, RotorMatrices};
use tiltpad::dynamics::*;
use tiltpad::equilibrium::equilibrium;
use tiltpad::*;

const RPM: f64 = 7000.0;
const LOAD: f64 = 10670.0;
// The Jeffcott rotor of examples/five-pad-jeffcott.json.
const DISK: f64 = 100.0;
const SHAFT: f64 = 2e7;
const JOURNAL: f64 = 20.0;

fn omega() -> f64 {
    RPM * PI / 30.0
}

fn jeffcott(unbalance: f64) -> Rotor {
    Rotor {
        kind: RotorKind::Jeffcott { disk_mass: DISK, shaft_stiffness: SHAFT, journal_mass: JOURNAL },
        unbalance,
        cross_coupling: 0.0,
    }
}

/// The Jeffcott rotor as matrices: DOFs (x0, y0, x1, y1), node 0 the journal, node 1 the disk.
/// Journal row: m_j q̈₀ = ½ k_s (q₁ − q₀) + F; disk row: M_d q̈₁ = −k_s (q₁ − q₀).
fn jeffcott_matrices(unbalance: f64, load: [f64; 2]) -> MatrixRotor {
    let (h, k) = (0.5 * SHAFT, SHAFT);
    let m = RotorMatrices {
        dofs: vec!["x".into(), "y".into()],
        mass: vec![
            vec![JOURNAL, 0.0, 0.0, 0.0],
            vec![0.0, JOURNAL, 0.0, 0.0],
            vec![0.0, 0.0, DISK, 0.0],
            vec![0.0, 0.0, 0.0, DISK],
        ],
        stiffness: vec![vec![h, 0.0, -h, 0.0], vec![0.0, h, 0.0, -h], vec![-k, 0.0, k, 0.0], vec![0.0, -k, 0.0, k]],
        damping: None,
        gyroscopic: None,
    };
    let unbalance = vec![NodeUnbalance { node: 1, magnitude: unbalance, phase_deg: 0.0 }];
    let loads = [NodeLoad { node: 0, force: load }];
    MatrixRotor::new(&m, vec![0], unbalance, [0.0; 2], &loads, 0.0, None).unwrap()
}

fn inputs(load: [f64; 2]) -> Inputs {
    Inputs { speed: SpeedProfile::Constant(omega()), static_load: load, external: [0.0; 2], harmonics: vec![] }
}

#[test]
fn a_matrix_rotor_made_to_be_the_jeffcott_rotor_moves_as_it_does() {
    let b = common::example("five-pad-jeffcott.json");
    let me = 1e-3;
    let mut reference =
        Simulation::new(b.clone(), jeffcott(me), ModelKind::Nonlinear, inputs([LOAD, 0.0]), Settings::default())
            .unwrap();
    // The load enters as the rotor's own static load on the journal node (none from the inputs).
    let mut matrices = Simulation::new(
        b,
        jeffcott_matrices(me, [LOAD, 0.0]),
        ModelKind::Nonlinear,
        inputs([0.0; 2]),
        Settings::default(),
    )
    .unwrap();
    assert_eq!(matrices.rotor_state_names(), ["node1_x", "node1_y", "node1_vx", "node1_vy"]);
    let (e0, e1) = (reference.equilibrium(), matrices.equilibrium());
    assert!((e0.x - e1.x).abs() < 1e-12 && (e0.y - e1.y).abs() < 1e-12, "{e0:?} {e1:?}");
    let cp = reference.bearing().clearance;
    let mut worst: f64 = 0.0;
    for _ in 0..100 {
        reference.step(2e-4).unwrap();
        matrices.step(2e-4).unwrap();
        let (a, b) = (reference.state(), matrices.state());
        let disk = a.disk.unwrap();
        for k in 0..2 {
            worst = worst.max((a.journal[k] - b.journal[k]).abs()).max((disk[k] - b.rotor[k]).abs());
        }
    }
    // The two differ by the rounding of M⁻¹K against k/m: observed 7.6e-15 Cp over 20 ms of the
    // unbalance orbit (print_observed_differences); 5e-14 Cp allowed.
    assert!(worst < 5e-14 * cp, "largest difference {:.3e} Cp", worst / cp);
    // The saved state keeps the matrix rotor's states under `rotor` and restores.
    let st = matrices.state().clone();
    assert!(st.disk.is_none() && st.rotor.len() == 4);
    let json = serde_json::to_string(&st).unwrap();
    assert!(json.contains("\"rotor\":["), "{json}");
    let back: SimState = serde_json::from_str(&json).unwrap();
    matrices.set_state(back).unwrap();
    let mut wrong = st.clone();
    wrong.rotor.pop();
    assert!(matrices.set_state(wrong).is_err());
}

#[test]
fn a_matrix_rotor_made_to_be_the_jeffcott_rotor_has_its_modes_and_unbalance_response() {
    let b = common::example("five-pad-jeffcott.json");
    let mut m = BearingModel::new(b);
    let eq = equilibrium(&mut m, &OperatingPoint { omega: omega(), load: [LOAD, 0.0] }).unwrap();
    let q = 2e6;
    for kind in [ModelKind::Synchronous, ModelKind::Kc] {
        let j = modes(&m, &eq, &jeffcott(0.0), kind, q);
        let r = modes(&m, &eq, &jeffcott_matrices(0.0, [LOAD, 0.0]), kind, q);
        assert_eq!(j.len(), r.len());
        for (a, b) in j.iter().zip(&r) {
            // The same state matrix (observed: equal to the last bit); rounding allowed.
            assert!((a.eigenvalue - b.eigenvalue).norm() < 1e-13 * a.eigenvalue.norm(), "{kind:?} {a:?} {b:?}");
        }
        // The disk is node 1: the mode that moves the disk most is labelled so.
        for (a, b) in j.iter().zip(&r).filter(|(a, _)| a.frequency > 0.0) {
            let want = if a.labels().station == rotor::StationName::Disk { "node1" } else { "node0" };
            assert_eq!(b.labels().station.to_string(), want);
        }
    }
    let w = omega();
    let f = 1e-3 * w * w;
    let force = [nalgebra::Complex::new(f, 0.0), nalgebra::Complex::new(0.0, -f)];
    let zero = [nalgebra::Complex::new(0.0, 0.0); 2];
    let (ja, jd) = linear::harmonic_response(&m, &eq, &jeffcott(0.0), ModelKind::Kc, w, zero, force).unwrap();
    let (ra, rd) =
        linear::harmonic_response(&m, &eq, &jeffcott_matrices(1e-3, [LOAD, 0.0]), ModelKind::Kc, w, zero, force)
            .unwrap();
    let (jd, rd) = (jd.unwrap(), rd.unwrap());
    for k in 0..2 {
        // The same linear system (a unit force through M⁻¹ against 1/m): rounding only.
        assert!((ja[k] - ra[k]).norm() < 1e-13 * ja[k].norm() && (jd[k] - rd[k]).norm() < 1e-13 * jd[k].norm());
    }
}

/// Journal, disk, journal on springs k: the symmetric motion is the Jeffcott rotor's with
/// k_s = 2k, the antisymmetric one leaves the disk still.
fn two_bearing_rotor(gravity: f64) -> MatrixRotor {
    let k = 0.5 * SHAFT;
    let m = common::spring_chain(&[JOURNAL, DISK, JOURNAL], &[k, k]);
    MatrixRotor::new(&m, vec![0, 2], vec![], [gravity, 0.0], &[], 0.0, None).unwrap()
}

#[test]
fn a_symmetric_rotor_on_two_bearings_shares_its_weight_equally_and_has_the_jeffcott_modes() {
    let b = common::example("five-pad-jeffcott.json");
    // Gravity such that each bearing carries the example's load: (m_j + M_d / 2) g = W.
    let g = LOAD / (JOURNAL + 0.5 * DISK);
    let rotor = two_bearing_rotor(g);
    let mut models = vec![BearingModel::new(b.clone()), BearingModel::new(b.clone())];
    let eq = machine_equilibrium(&rotor, &mut models, omega()).unwrap();
    // Two bearings: the share does not depend on the journals' positions (one pass, checked).
    assert_eq!(eq.iterations, 1);
    for e in &eq.bearings {
        assert!((e.load[0] - LOAD).abs() < 1e-9 * LOAD && e.load[1].abs() < 1e-9 * LOAD, "{:?}", e.load);
    }
    // The disk sags by W_disk / (2k) below the journals' mean.
    let sag = eq.displacement[2] - 0.5 * (eq.displacement[0] + eq.displacement[4]);
    let expected = DISK * g / SHAFT;
    assert!((sag - expected).abs() < 1e-9 * expected, "{sag} against {expected}");
    let machine = machine_modes(&rotor, &models, &eq, 0.0);
    let mut m = BearingModel::new(b);
    let one = equilibrium(&mut m, &OperatingPoint { omega: omega(), load: [LOAD, 0.0] }).unwrap();
    let single = modes(&m, &one, &jeffcott(0.0), ModelKind::Synchronous, 0.0);
    for s in single.iter().filter(|s| s.frequency > 0.0) {
        let nearest = machine
            .iter()
            .map(|t| (t.eigenvalue - s.eigenvalue).norm() / s.eigenvalue.norm())
            .fold(f64::INFINITY, f64::min);
        // Same equations, another assembly and a 12-state eigenproblem (QR iterations on a
        // non-normal matrix): observed 7.0e-12 relative, 8.3e-11 with Q; 5e-10 allowed.
        assert!(nearest < 5e-10, "the Jeffcott mode {s:?} is {nearest:.3e} from every two-bearing mode");
    }
    // Q at the disk (node 1) against the Jeffcott rotor's Q at its (whole) disk: the same
    // eigenvalues.
    let rotor_q = MatrixRotor { cross_coupling_node: Some(1), ..rotor.clone() };
    let q = 3e6;
    let machine_q = machine_modes(&rotor_q, &models, &eq, q);
    for s in modes(&m, &one, &jeffcott(0.0), ModelKind::Synchronous, q).iter().filter(|s| s.frequency > 0.0) {
        let nearest = machine_q
            .iter()
            .map(|t| (t.eigenvalue - s.eigenvalue).norm() / s.eigenvalue.norm())
            .fold(f64::INFINITY, f64::min);
        assert!(nearest < 5e-10, "with Q: {s:?} is {nearest:.3e} away");
    }
}

#[test]
fn bad_matrices_are_refused_by_field() {
    let good = || RotorMatrices {
        dofs: vec!["x".into(), "y".into()],
        mass: vec![vec![1.0, 0.0], vec![0.0, 1.0]],
        stiffness: vec![vec![1.0, 0.0], vec![0.0, 1.0]],
        damping: None,
        gyroscopic: None,
    };
    let mut m = good();
    m.stiffness[1] = vec![1.0];
    let e = MatrixRotor::new(&m, vec![0], vec![], [0.0; 2], &[], 0.0, None).unwrap_err();
    assert_eq!(e.field, "stiffness[1]");
    let mut m = good();
    m.mass[0][1] = f64::NAN;
    assert_eq!(MatrixRotor::new(&m, vec![0], vec![], [0.0; 2], &[], 0.0, None).unwrap_err().field, "mass[0][1]");
    let e = MatrixRotor::new(&good(), vec![3], vec![], [0.0; 2], &[], 0.0, None).unwrap_err();
    assert!(e.field == "bearings[0]" && e.allowed.contains("0 to 0"), "{e}");
    let u = vec![NodeUnbalance { node: 0, magnitude: -1.0, phase_deg: 0.0 }];
    assert_eq!(
        MatrixRotor::new(&good(), vec![0], u, [0.0; 2], &[], 0.0, None).unwrap_err().field,
        "rotor.unbalance[0].magnitude"
    );
    let mut m = good();
    m.mass = vec![vec![0.0, 0.0], vec![0.0, 1.0]];
    assert_eq!(MatrixRotor::new(&m, vec![0], vec![], [0.0; 2], &[], 0.0, None).unwrap_err().field, "mass");
}

/// Observed figures of the checks above (run with `--nocapture --ignored`), for the tolerances.
#[test]
#[ignore]
fn print_observed_differences() {
    let b = common::example("five-pad-jeffcott.json");
    let mut reference =
        Simulation::new(b.clone(), jeffcott(1e-3), ModelKind::Nonlinear, inputs([LOAD, 0.0]), Settings::default())
            .unwrap();
    let mut matrices = Simulation::new(
        b.clone(),
        jeffcott_matrices(1e-3, [LOAD, 0.0]),
        ModelKind::Nonlinear,
        inputs([0.0; 2]),
        Settings::default(),
    )
    .unwrap();
    let cp = b.clearance;
    let mut worst: f64 = 0.0;
    for _ in 0..100 {
        reference.step(2e-4).unwrap();
        matrices.step(2e-4).unwrap();
        let (a, b) = (reference.state(), matrices.state());
        for k in 0..2 {
            worst = worst.max((a.journal[k] - b.journal[k]).abs()).max((a.disk.unwrap()[k] - b.rotor[k]).abs());
        }
    }
    println!("time domain: {:.3e} Cp", worst / cp);
    let mut m = BearingModel::new(b.clone());
    let eq = equilibrium(&mut m, &OperatingPoint { omega: omega(), load: [LOAD, 0.0] }).unwrap();
    for kind in [ModelKind::Synchronous, ModelKind::Kc] {
        let j = modes(&m, &eq, &jeffcott(0.0), kind, 2e6);
        let r = modes(&m, &eq, &jeffcott_matrices(0.0, [LOAD, 0.0]), kind, 2e6);
        let d = j
            .iter()
            .zip(&r)
            .map(|(a, b)| (a.eigenvalue - b.eigenvalue).norm() / a.eigenvalue.norm())
            .fold(0.0, f64::max);
        println!("{kind:?} modes: {d:.3e}");
    }
    let rotor = two_bearing_rotor(LOAD / (JOURNAL + 0.5 * DISK));
    let mut models = vec![BearingModel::new(b.clone()), BearingModel::new(b)];
    let me = machine_equilibrium(&rotor, &mut models, omega()).unwrap();
    let machine = machine_modes(&rotor, &models, &me, 0.0);
    let single = modes(&m, &eq, &jeffcott(0.0), ModelKind::Synchronous, 0.0);
    let d = single
        .iter()
        .filter(|s| s.frequency > 0.0)
        .map(|s| {
            machine
                .iter()
                .map(|t| (t.eigenvalue - s.eigenvalue).norm() / s.eigenvalue.norm())
                .fold(f64::INFINITY, f64::min)
        })
        .fold(0.0, f64::max);
    println!(
        "two bearings against Jeffcott: {d:.3e}; loads {:?}",
        me.bearings.iter().map(|e| e.load).collect::<Vec<_>>()
    );
}
