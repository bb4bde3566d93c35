//! A rotor of matrices on several nonlinear tiltpad bearings in the time domain (issue 23, item 3):
//!
//! - identity: the symmetric rotor of `examples/machine/symmetric-two-bearings.json` (journal,
//!   disk, journal) on two identical bearings, unbalanced at its disk, moves in the nonlinear,
//!   the KC and the synchronous model exactly as the Jeffcott rotor of
//!   `examples/five-pad-jeffcott.json` does on one bearing (which models one of the two), and
//!   both of its bearings alike;
//! - linear identity: the synchronous model's steady unbalance response on two bearings equals
//!   the whole-rotor frequency response assembled here from the matrices and each bearing's
//!   synchronous coefficients, and the time-domain Jacobian's eigenvalues are the whole-rotor
//!   modes of `dynamics::machine`; the KC model's free decay along its least damped mode has
//!   that mode's frequency and damping, the eigenvalue of `machine_kc_modes`; the KC modes on two
//!   identical bearings contain the Jeffcott rotor's on one (and its threshold Q);
//! - an asymmetric rotor (disk off-centre) on two different bearings rests, in the time domain,
//!   at `dynamics::machine`'s statics, each bearing carrying its share;
//! - the saved state of a run on two bearings restores bit for bit.

mod common;

use std::f64::consts::PI;
use std::sync::Arc;

use tiltpad::config::machine::load_machine;
use tiltpad::dynamics::machine::{machine_equilibrium, machine_modes};
use tiltpad::dynamics::rotor::matrices::{MatrixRotor, NodeUnbalance};
use tiltpad::dynamics::*;
use tiltpad::*;

const RPM: f64 = 7000.0;
const LOAD: f64 = 10670.0;
const ME: f64 = 1e-3;

fn omega() -> f64 {
    RPM * PI / 30.0
}

fn inputs(load: [f64; 2]) -> Inputs {
    Inputs { speed: SpeedProfile::Constant(omega()), static_load: load, external: [0.0; 2], harmonics: vec![] }
}

fn machine_file(name: &str) -> tiltpad::config::machine::Machine {
    load_machine(&std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/machine").join(name)).unwrap()
}

/// The two-bearing example with `kind` at both bearings (its unbalance: 1e-3 kg m at the disk).
fn two_bearings(kind: ModelKind) -> Simulation {
    let m = machine_file("symmetric-two-bearings.json");
    let bearings = m.bearings.iter().map(|(_, b)| (b.clone(), kind)).collect();
    Simulation::machine(&m.rotor, bearings, inputs([0.0; 2]), Settings::default(), Arc::new(NoStore)).unwrap()
}

/// The Jeffcott example on one bearing with the same unbalance.
fn jeffcott(kind: ModelKind) -> Simulation {
    let b = common::example("five-pad-jeffcott.json");
    let rotor = Rotor {
        kind: RotorKind::Jeffcott { disk_mass: 100.0, shaft_stiffness: 2e7, journal_mass: 20.0 },
        unbalance: ME,
        cross_coupling: 0.0,
    };
    Simulation::new(b, rotor, kind, inputs([LOAD, 0.0]), Settings::default()).unwrap()
}

/// Index of a rotor state by name.
fn state(sim: &Simulation, name: &str) -> usize {
    sim.rotor_state_names().iter().position(|n| n == name).unwrap_or_else(|| panic!("no state {name}"))
}

/// The largest differences [m] over `steps` steps of `dt` between the two-bearing rotor and the
/// Jeffcott rotor: (journal against journal, bearing 0 against bearing 2, disk against disk,
/// pad tilts [rad] of both bearings against the Jeffcott's).
fn identity(kind: ModelKind, steps: usize, dt: f64) -> (f64, f64, f64, f64) {
    let (mut two, mut one) = (two_bearings(kind), jeffcott(kind));
    assert_eq!(two.other_bearing_nodes(), [2]);
    let (x2, y2, xd, yd) =
        (state(&two, "node2_x"), state(&two, "node2_y"), state(&two, "node1_x"), state(&two, "node1_y"));
    // The disk's sag under its weight (W_d / 2k) is the two-bearing rotor's own: the Jeffcott
    // rotor's disk rests at its journal (its load acts there). Compared from rest.
    let sag =
        [two.state().rotor[xd] - one.state().disk.unwrap()[0], two.state().rotor[yd] - one.state().disk.unwrap()[1]];
    let mut worst = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for _ in 0..steps {
        two.step(dt).unwrap();
        one.step(dt).unwrap();
        let (a, b) = (two.state(), one.state());
        let disk = b.disk.unwrap();
        for k in 0..2 {
            let other = a.rotor[[x2, y2][k]];
            worst.0 = worst.0.max((a.journal[k] - b.journal[k]).abs());
            worst.1 = worst.1.max((a.journal[k] - other).abs());
            worst.2 = worst.2.max((a.rotor[[xd, yd][k]] - sag[k] - disk[k]).abs());
        }
        for (p, q) in a.pads.iter().chain(&a.other_pads[0]).zip(b.pads.iter().cycle()) {
            worst.3 = worst.3.max((p.tilt - q.tilt).abs());
        }
    }
    worst
}

#[test]
fn two_identical_bearings_under_the_symmetric_rotor_move_as_the_jeffcott_rotor_on_one() {
    let cp = common::example("five-pad-jeffcott.json").clearance;
    // Pad tilts are measured against the tilt a clearance makes at the pivot radius.
    let tilt = cp / common::example("five-pad-jeffcott.json").pivot_radius();
    // 10 ms of the unbalance orbit (1.2 revolutions) from rest at the statics.
    for kind in [ModelKind::Nonlinear, ModelKind::Kc, ModelKind::Synchronous] {
        let (journal, bearings, disk, tilts) = identity(kind, 50, 2e-4);
        println!(
            "{kind:?}: journal {:.2e} Cp, bearing 0 against 2 {:.2e} Cp, disk {:.2e} Cp, tilts {:.2e} Cp/Rpiv",
            journal / cp,
            bearings / cp,
            disk / cp,
            tilts / tilt
        );
        // The same equations integrated in two assemblies (other state vectors, so other step
        // sequences of the error control at rtol 1e-6, whose absolute scale is 1e-6 Cp): observed
        // (nonlinear, KC, synchronous) journal 3.5e-8, 3.4e-8, 2.2e-8 Cp; disk 1.2e-6, 1.2e-6, 7.4e-7 Cp
        // (the disk is held by the shaft alone, the journal by the film too); tilts 2.5e-8,
        // 2.2e-8 Cp/Rpiv (none in the synchronous model); the two bearings of one run agree to rounding (6e-15 Cp). Allowed: a few
        // times the largest observed, and far below the orbit (1e-1 Cp at the disk).
        assert!(journal < 2e-7 * cp, "{kind:?}: journal {:.3e} Cp", journal / cp);
        assert!(disk < 5e-6 * cp, "{kind:?}: disk {:.3e} Cp", disk / cp);
        assert!(bearings < 1e-12 * cp, "{kind:?}: the two bearings {:.3e} Cp apart", bearings / cp);
        assert!(tilts < 2e-7 * tilt, "{kind:?}: tilts {:.3e} Cp/Rpiv", tilts / tilt);
    }
}

/// Journal, disk, journal on springs `ka` (node 0 to the disk) and `kb` (disk to node 2), under
/// gravity `g` along x, unbalance `me` at the disk.
fn chain(ka: f64, kb: f64, g: f64, me: f64) -> MatrixRotor {
    let m = common::spring_chain(&[20.0, 100.0, 20.0], &[ka, kb]);
    let unbalance = vec![NodeUnbalance { node: 1, magnitude: me, phase_deg: 0.0 }];
    MatrixRotor::new(&m, vec![0, 2], unbalance, [g, 0.0], &[], 0.0, None).unwrap()
}

#[test]
fn an_off_centre_disk_on_two_different_bearings_rests_at_the_whole_rotors_statics() {
    // The disk three times stiffer tied to node 0: node 0 carries most of its weight. Node 0 on
    // the five-pad LBP bearing, node 2 on the four-pad LOP one (another clearance and pad count).
    let (ka, kb, g) = (3e7, 1e7, 107.0);
    let rotor = chain(ka, kb, g, 0.0);
    let (b0, b2) = (common::example("five-pad-jeffcott.json"), common::example("four-pad-lop.json"));
    let mut models = vec![BearingModel::new(b0.clone()), BearingModel::new(b2.clone())];
    let eq = machine_equilibrium(&rotor, &mut models, omega()).unwrap();
    // The shares by hand: the disk hangs on the two springs between the journals' positions.
    let (q0, q1, q2) = (eq.displacement[0], eq.displacement[2], eq.displacement[4]);
    let share0 = 20.0 * g + ka * (q1 - q0);
    let share2 = 20.0 * g + kb * (q1 - q2);
    assert!((share0 + share2 - 140.0 * g).abs() < 1e-6 * 140.0 * g);
    println!(
        "shares {share0:.3} N, {share2:.3} N; machine {:?}",
        eq.bearings.iter().map(|e| e.load).collect::<Vec<_>>()
    );
    for kind in [ModelKind::Nonlinear, ModelKind::Kc] {
        let bearings = vec![(b0.clone(), kind), (b2.clone(), kind)];
        let mut sim =
            Simulation::machine(&rotor, bearings, inputs([0.0; 2]), Settings::default(), Arc::new(NoStore)).unwrap();
        let o = sim.outputs();
        // Each film carries its share (to the equilibrium's tolerance, 1e-9 of the load: observed
        // 9.7e-11 and 8.6e-11 of it; 5e-10 allowed).
        for (force, share) in [(o.force, share0), (o.others[0].force, share2)] {
            let off = (force[0] + share).hypot(force[1]) / share;
            println!("{kind:?}: film force against the share {off:.2e}");
            assert!(off < 5e-10, "{force:?} against {share}");
        }
        // At rest there for 5 ms: nothing moves beyond the equilibrium's own tolerance (the
        // time domain's forces balance where the statics put the rotor). Observed 1.4e-11 Cp
        // (nonlinear and KC); 1e-10 Cp allowed.
        sim.step(5e-3).unwrap();
        let s = sim.state();
        let names = sim.rotor_state_names();
        let at = |n: &str| s.rotor[names.iter().position(|x| x == n).unwrap()];
        let moved = [
            (s.journal[0] - q0).abs() / b0.clearance,
            s.journal[1].abs() / b0.clearance,
            (at("node2_x") - q2).abs() / b2.clearance,
            at("node2_y").abs() / b2.clearance,
            (at("node1_x") - q1).abs() / b0.clearance,
        ];
        let worst = moved.iter().copied().fold(0.0, f64::max);
        println!("{kind:?}: moved at rest {worst:.2e} Cp");
        assert!(worst < 1e-10, "{kind:?}: moved {moved:?} (in Cp) from the statics");
        for (p, e) in s.pads.iter().zip(&eq.bearings[0].pads).chain(s.other_pads[0].iter().zip(&eq.bearings[1].pads)) {
            assert!((p.tilt - e.tilt).abs() < 1e-6 * e.tilt.abs().max(1e-4), "{} against {}", p.tilt, e.tilt);
        }
    }
}

#[test]
fn a_saved_state_on_two_bearings_restores_bit_for_bit() {
    let rotor = chain(3e7, 1e7, 107.0, ME);
    let bearings = vec![
        (common::example("five-pad-jeffcott.json"), ModelKind::Nonlinear),
        (common::example("four-pad-lop.json"), ModelKind::Nonlinear),
    ];
    let mut a = Simulation::machine(&rotor, bearings.clone(), inputs([0.0; 2]), Settings::default(), Arc::new(NoStore))
        .unwrap();
    a.step(2e-3).unwrap();
    let saved = a.state().clone();
    assert_eq!(saved.other_pads.len(), 1);
    assert_eq!(saved.other_pads[0].len(), 4);
    let json = serde_json::to_string(&saved).unwrap();
    assert!(json.contains("\"other_pads\":[["), "{json}");
    let mut b =
        Simulation::machine(&rotor, bearings, inputs([0.0; 2]), Settings::default(), Arc::new(NoStore)).unwrap();
    b.set_state(serde_json::from_str(&json).unwrap()).unwrap();
    for _ in 0..5 {
        a.step(5e-4).unwrap();
        b.step(5e-4).unwrap();
    }
    assert_eq!(a.state(), b.state());
    assert_eq!(a.outputs(), b.outputs());
    // A state of another shape (a pad less at the second bearing) is refused by field.
    let mut wrong = saved.clone();
    wrong.other_pads[0].pop();
    assert!(b.set_state(wrong).is_err());
    let mut bad = saved;
    bad.other_pads[0][1].tilt = f64::NAN;
    let e = b.set_state(bad).unwrap_err();
    assert_eq!(e.field, "state.other_pads[0][1].tilt", "{e}");
}

/// The whole-rotor steady unbalance response [m] of `rotor` on bearings with synchronous
/// stiffness and damping `kb`, `cb` per bearing node, assembled here from the matrices:
/// `(K + K_b − Ω² M + iΩ (C + Ω G + C_b)) X = F`, `F` = m e Ω² (1, −i) at each unbalance's node
/// (x = Re(X e^{iΩt})).
fn unbalance_response(
    rotor: &MatrixRotor,
    kb: &[nalgebra::Matrix2<f64>],
    cb: &[nalgebra::Matrix2<f64>],
    w: f64,
) -> nalgebra::DVector<nalgebra::Complex<f64>> {
    use nalgebra::{Complex, DMatrix, DVector};
    let n = rotor.len();
    let mut k = rotor.stiffness.clone();
    let mut c = &rotor.damping + &rotor.gyroscopic * w;
    for ((node, kb), cb) in rotor.bearing_nodes.iter().zip(kb).zip(cb) {
        let xy = rotor.xy(*node);
        for a in 0..2 {
            for b in 0..2 {
                k[(xy[a], xy[b])] += kb[(a, b)];
                c[(xy[a], xy[b])] += cb[(a, b)];
            }
        }
    }
    let z = DMatrix::from_fn(n, n, |i, j| Complex::new(k[(i, j)] - w * w * rotor.mass[(i, j)], w * c[(i, j)]));
    let mut f = DVector::from_element(n, Complex::new(0.0, 0.0));
    for u in &rotor.unbalance {
        let xy = rotor.xy(u.node);
        let p = Complex::from_polar(u.magnitude * w * w, u.phase_deg.to_radians());
        f[xy[0]] += p;
        f[xy[1]] += p * Complex::new(0.0, -1.0);
    }
    z.lu().solve(&f).unwrap()
}

#[test]
fn the_synchronous_model_on_two_bearings_is_the_whole_rotors_linear_system() {
    // The off-centre disk on two different bearings: nothing symmetric to hide a wrong coupling.
    let rotor = chain(3e7, 1e7, 107.0, ME);
    let (b0, b2) = (common::example("five-pad-jeffcott.json"), common::example("four-pad-lop.json"));
    let mut models = vec![BearingModel::new(b0.clone()), BearingModel::new(b2.clone())];
    let w = omega();
    let eq = machine_equilibrium(&rotor, &mut models, w).unwrap();
    let coefficients: Vec<_> = models.iter().zip(&eq.bearings).map(|(m, e)| e.coefficients(m, &[1.0])[0]).collect();
    let kb: Vec<_> = coefficients.iter().map(|c| c.stiffness).collect();
    let cb: Vec<_> = coefficients.iter().map(|c| c.damping).collect();
    let bearings = vec![(b0.clone(), ModelKind::Synchronous), (b2.clone(), ModelKind::Synchronous)];
    let mut settings = Settings::default();
    // A tight tolerance, so that the integrator's error is far below any modelling difference:
    // at the default 1e-6 the orbit is left by 2.0e-5 of its amplitude, at 1e-8 by 2.0e-7 (it
    // scales with the tolerance: the integrator's, not the model's).
    settings.tolerances.rtol = 1e-8;
    let mut sim = Simulation::machine(&rotor, bearings, inputs([0.0; 2]), settings, Arc::new(NoStore)).unwrap();

    // The time domain's Jacobian at rest has the eigenvalues of `machine_modes` (and the rotor
    // angle's 0).
    let jac = sim.jacobian().unwrap();
    let eigen = jac.complex_eigenvalues();
    let mut worst: f64 = 0.0;
    for m in machine_modes(&rotor, &models, &eq, 0.0) {
        let d = eigen.iter().map(|l| (l - m.eigenvalue).norm()).fold(f64::INFINITY, f64::min);
        worst = worst.max(d / m.eigenvalue.norm());
    }
    println!("Jacobian against machine_modes: {worst:.2e}");
    // Two assemblies of one state matrix and two eigenproblems (13 states against 12): observed
    // 9.5e-11 relative; 1e-9 allowed.
    assert!(worst < 1e-9, "{worst:.3e}");

    // Started on the steady unbalance orbit of the whole rotor's linear system, it stays on it
    // (a wrong force gain, station or coefficient would start a transient of its size).
    let x = unbalance_response(&rotor, &kb, &cb, w);
    let names = sim.rotor_state_names();
    let mut s = sim.state().clone();
    let size = x.iter().map(|v| v.norm()).fold(0.0, f64::max);
    let i = nalgebra::Complex::new(0.0, 1.0);
    for (node, dofs) in [(0usize, [0usize, 1]), (1, [2, 3]), (2, [4, 5])] {
        for (a, &d) in dofs.iter().enumerate() {
            let (q, v) = (x[d].re, (i * w * x[d]).re);
            if node == 0 {
                s.journal[a] += q;
                s.journal[2 + a] += v;
            } else {
                let axis = ["x", "y"][a];
                let at = |n: String| names.iter().position(|m| *m == n).unwrap();
                s.rotor[at(format!("node{node}_{axis}"))] += q;
                s.rotor[at(format!("node{node}_v{axis}"))] += v;
            }
        }
    }
    let rest = eq.displacement.clone();
    sim.set_state(s).unwrap();
    let period = 2.0 * PI / w;
    let mut err: f64 = 0.0;
    for k in 1..=40 {
        sim.step(period / 20.0).unwrap();
        let t = sim.state().time;
        let e = (i * w * t).exp();
        let st = sim.state();
        let at = |n: &str| st.rotor[names.iter().position(|m| m == n).unwrap()];
        let got = [st.journal[0], st.journal[1], at("node1_x"), at("node1_y"), at("node2_x"), at("node2_y")];
        for (d, g) in got.iter().enumerate() {
            err = err.max((g - rest[d] - (x[d] * e).re).abs());
        }
        assert!(k < 40 || t > 1.9 * period);
    }
    println!("steady orbit: amplitude {size:.3e} m, largest departure {:.2e} of it", err / size);
    // Two revolutions at rtol 1e-8: observed 2.0e-7 of the amplitude (3.5e-5 m); 1e-6 allowed.
    assert!(err < 1e-6 * size, "left the steady orbit by {:.3e} of its amplitude", err / size);
}

#[test]
fn the_kc_modes_on_two_identical_bearings_contain_the_jeffcott_rotors() {
    use tiltpad::dynamics::machine::{machine_kc_modes, machine_kc_threshold};
    let m = machine_file("symmetric-two-bearings.json");
    let w = omega();
    let mut models: Vec<_> = m.bearings.iter().map(|(_, b)| BearingModel::new(b.clone())).collect();
    let eq = machine_equilibrium(&m.rotor, &mut models, w).unwrap();
    let b = common::example("five-pad-jeffcott.json");
    let mut one = BearingModel::new(b);
    let e1 = tiltpad::equilibrium::equilibrium(&mut one, &OperatingPoint { omega: w, load: [LOAD, 0.0] }).unwrap();
    let jeffcott = Rotor {
        kind: RotorKind::Jeffcott { disk_mass: 100.0, shaft_stiffness: 2e7, journal_mass: 20.0 },
        unbalance: 0.0,
        cross_coupling: 0.0,
    };
    for q in [0.0, 3e6] {
        let two = machine_kc_modes(&m.rotor, &models, &eq, q);
        let single = tiltpad::dynamics::linear::modes(&one, &e1, &jeffcott, ModelKind::Kc, q);
        let mut worst: f64 = 0.0;
        for s in single.iter().filter(|s| s.frequency > 0.0) {
            let d = two.iter().map(|t| (t.eigenvalue - s.eigenvalue).norm()).fold(f64::INFINITY, f64::min);
            worst = worst.max(d / s.eigenvalue.norm());
        }
        println!("KC, Q = {q:e}: {} modes on two bearings, Jeffcott's within {worst:.2e}", two.len());
        // The same pad film matrices in two assemblies (10 pads' DOFs against 5) and two
        // eigenproblems (42 states against 24, QR on a non-normal matrix): observed 5.2e-10
        // relative (Q = 0), 4.6e-10 with Q; 2e-9 allowed.
        assert!(worst < 2e-9, "Q = {q}: {worst:.3e}");
    }
    // The threshold Q at the disk: the Jeffcott rotor's (Q on its whole disk), to the bisection's
    // 1e-6 (observed: equal to its 7 digits printed).
    let t2 = machine_kc_threshold(&m.rotor, &models, &eq).unwrap();
    let t1 = tiltpad::dynamics::linear::threshold(&one, &e1, &jeffcott, ModelKind::Kc).unwrap();
    println!("KC threshold: two bearings {t2:.6e}, Jeffcott {t1:.6e}");
    assert!((t2 - t1).abs() < 5e-6 * t1, "{t2} against {t1}");
}

/// The state vector of `s` in the layout of `sim` (angle, journal, rotor, every bearing's pads).
fn pack(sim: &Simulation, s: &SimState) -> Vec<f64> {
    let l = sim.layout();
    let mut y = vec![0.0; l.len()];
    y[0] = s.angle;
    y[l.journal..l.journal + 4].copy_from_slice(&s.journal);
    y[l.rotor..l.rotor + l.rotor_len].copy_from_slice(&s.rotor);
    for (slot, p) in l.all_pads().zip(s.all_pads()) {
        for (o, v) in
            [(slot.tilt, p.tilt), (slot.tilt_rate, p.tilt_rate), (slot.pivot, p.pivot), (slot.pivot_rate, p.pivot_rate)]
        {
            if let Some(i) = o {
                y[i] = v;
            }
        }
    }
    y
}

/// `s` with the values of the state vector `y` (the inverse of [`pack`]).
fn unpack(sim: &Simulation, s: &SimState, y: &[f64]) -> SimState {
    let l = sim.layout();
    let mut s = s.clone();
    s.angle = y[0];
    s.journal.copy_from_slice(&y[l.journal..l.journal + 4]);
    s.rotor.copy_from_slice(&y[l.rotor..l.rotor + l.rotor_len]);
    let slots: Vec<_> = l.all_pads().copied().collect();
    let pads = s.pads.iter_mut().chain(s.other_pads.iter_mut().flatten());
    for (slot, p) in slots.iter().zip(pads) {
        for (o, v) in [
            (slot.tilt, &mut p.tilt),
            (slot.tilt_rate, &mut p.tilt_rate),
            (slot.pivot, &mut p.pivot),
            (slot.pivot_rate, &mut p.pivot_rate),
        ] {
            if let Some(i) = o {
                *v = y[i];
            }
        }
    }
    s
}

/// An eigenvector of `a` for its eigenvalue nearest `l`, by inverse iteration.
fn eigenvector(a: &nalgebra::DMatrix<f64>, l: nalgebra::Complex<f64>) -> nalgebra::DVector<nalgebra::Complex<f64>> {
    use nalgebra::{Complex, DMatrix, DVector};
    let n = a.nrows();
    let shift = l * Complex::new(1.0 + 1e-9, 1e-9);
    let m = DMatrix::from_fn(n, n, |i, j| {
        Complex::new(a[(i, j)], 0.0) - if i == j { shift } else { Complex::new(0.0, 0.0) }
    });
    let lu = m.lu();
    let mut v = DVector::from_fn(n, |i, _| Complex::new(1.0 + 0.01 * i as f64, 0.5));
    for _ in 0..4 {
        v = lu.solve(&v).unwrap();
        let norm = v.norm();
        v /= Complex::new(norm, 0.0);
    }
    v
}

#[test]
fn a_kc_free_decay_on_two_bearings_has_the_frequency_and_damping_of_its_whole_rotor_mode() {
    use nalgebra::Complex;
    use tiltpad::dynamics::machine::machine_kc_modes;
    // The off-centre disk on two different bearings, no unbalance: a free decay.
    let rotor = chain(3e7, 1e7, 107.0, 0.0);
    let (b0, b2) = (common::example("five-pad-jeffcott.json"), common::example("four-pad-lop.json"));
    let mut models = vec![BearingModel::new(b0.clone()), BearingModel::new(b2.clone())];
    let w = omega();
    let eq = machine_equilibrium(&rotor, &mut models, w).unwrap();
    let modes = machine_kc_modes(&rotor, &models, &eq, 0.0);
    let mut settings = Settings::default();
    // Tight, so that the integrator's error (it scales with rtol) is far below the check.
    settings.tolerances.rtol = 1e-8;
    let bearings = vec![(b0.clone(), ModelKind::Kc), (b2, ModelKind::Kc)];
    let mut sim = Simulation::machine(&rotor, bearings, inputs([0.0; 2]), settings, Arc::new(NoStore)).unwrap();
    // The time domain's Jacobian at rest has the whole-rotor KC eigenvalues.
    let jac = sim.jacobian().unwrap();
    let eigen = jac.complex_eigenvalues();
    let worst = modes
        .iter()
        .map(|m| eigen.iter().map(|l| (l - m.eigenvalue).norm()).fold(f64::INFINITY, f64::min) / m.eigenvalue.norm())
        .fold(0.0, f64::max);
    println!("KC Jacobian against machine_kc_modes: {worst:.2e} over {} modes", modes.len());
    // Two assemblies (dynamics::machine's linear system and Simulation::machine's, the latter with
    // the rotor angle and the unloaded pads' decoupled DOFs) of one state matrix, in two
    // eigenproblems (18 against 23 states): observed 2.9e-7 at worst, in the heavily damped modes
    // (Re λ ≈ −Im λ, whose eigenvalues are the most sensitive to the QR's rounding on this
    // non-normal matrix with entries from 1 to 1e6), 1e-9 to 2e-9 for the two least damped;
    // 1e-6 allowed.
    assert!(worst < 1e-6, "{worst:.3e}");
    // Started along the least damped mode's eigenvector, the rotor decays along it:
    // y(t) = y₀ + Re(v e^{λt}), v scaled to 1e-2 Cp at the rotor's stations.
    let first =
        modes.iter().filter(|m| m.frequency > 0.0).min_by(|a, b| a.log_decrement.total_cmp(&b.log_decrement)).unwrap();
    let l = first.eigenvalue;
    let mut v = eigenvector(&jac, l);
    let (lay, cp) = (sim.layout().clone(), b0.clearance);
    // Every station's displacements (the rotor's own position states: not its rates `node1_vx`).
    let names = sim.rotor_state_names();
    let positions = (0..lay.rotor_len).filter(|&k| !names[k].contains("_v")).map(|k| lay.rotor + k);
    let stations: Vec<usize> = [lay.journal, lay.journal + 1].into_iter().chain(positions).collect();
    let size = stations.iter().map(|&i| v[i].norm()).fold(0.0, f64::max);
    v *= Complex::new(1e-2 * cp / size, 0.0);
    let s0 = sim.state().clone();
    let y0 = pack(&sim, &s0);
    let start: Vec<f64> =
        y0.iter().zip(v.iter()).enumerate().map(|(i, (y, v))| if i == 0 { *y } else { y + v.re }).collect();
    sim.set_state(unpack(&sim, &s0, &start)).unwrap();
    let period = 2.0 * PI / l.im;
    let mut err: f64 = 0.0;
    for _ in 0..40 {
        sim.step(period / 20.0).unwrap();
        let t = sim.state().time;
        let y = pack(&sim, sim.state());
        let e = (l * t).exp();
        for &i in &stations {
            err = err.max((y[i] - y0[i] - (v[i] * e).re).abs());
        }
    }
    println!(
        "KC free decay along {:.2} Hz, log dec {:.4}: largest departure {:.2e} of 1e-2 Cp",
        l.im / (2.0 * PI),
        first.log_decrement,
        err / (1e-2 * cp)
    );
    // Two periods at rtol 1e-8: observed 2.3e-5 of the amplitude (the integrator's: its absolute
    // scale is 1e-8 Cp per step; with steps capped at 1e-5 s the same check on one bearing fell
    // from 5e-3 to 2e-8, so it is the integration, not the model); 1e-4 allowed. A frequency or
    // a damping (Re λ against |λ|) off by 1e-5 would leave the decay by about 2π · 2 · 1e-5.
    assert!(err < 1e-4 * 1e-2 * cp, "left the mode by {:.3e} of its amplitude", err / (1e-2 * cp));
}

#[test]
fn the_film_limit_stops_a_run_at_whichever_bearing_reaches_it() {
    // A heavy unbalance (0.3 kg m: 161 kN at 7000 rpm) at node 2, over the four-pad bearing:
    // its film closes, the five-pad bearing's at node 0 does not.
    let mut rotor = chain(3e7, 1e7, 107.0, 0.0);
    rotor.unbalance = vec![NodeUnbalance { node: 2, magnitude: 0.3, phase_deg: 0.0 }];
    let (b0, b2) = (common::example("five-pad-jeffcott.json"), common::example("four-pad-lop.json"));
    let bearings = vec![(b0.clone(), ModelKind::Nonlinear), (b2.clone(), ModelKind::Nonlinear)];
    let mut sim =
        Simulation::machine(&rotor, bearings, inputs([0.0; 2]), Settings::default(), Arc::new(NoStore)).unwrap();
    let e = sim.step(0.02).unwrap_err();
    let SimError::Stopped { time, reason } = &e else { panic!("{e}") };
    println!("{e}");
    assert!(*time > 0.0 && *time < 0.02);
    assert!(reason.contains("the bearing at node 2"), "{reason}");
    let o = sim.outputs();
    // Stopped where bearing 2's film meets its limit (2 % of its own clearance, located on the
    // dense output: observed equal to the 7 digits printed; 1e-3 of it allowed); bearing 0's film
    // is well open (observed 2.5e-5 m, 11 times its limit).
    let limit = 0.02 * b2.clearance;
    println!(
        "films at the stop: node 2 {:.6e} m (limit {limit:.6e}), node 0 {:.4e} m",
        o.others[0].min_film, o.min_film
    );
    assert!((o.others[0].min_film - limit).abs() < 1e-3 * limit, "{} against {limit}", o.others[0].min_film);
    assert!(o.min_film > 5.0 * 0.02 * b0.clearance, "{}", o.min_film);
    // A wrong number of bearings is refused by field.
    let one = vec![(b0, ModelKind::Nonlinear)];
    let Err(SimError::Input(e)) =
        Simulation::machine(&rotor, one, inputs([0.0; 2]), Settings::default(), Arc::new(NoStore))
    else {
        panic!("one bearing for two nodes was taken")
    };
    assert!(e.field == "bearings" && e.allowed.contains("[0, 2]"), "{e}");
}

#[test]
fn a_run_up_through_the_critical_speed_on_two_bearings_is_the_jeffcott_rotors_on_one() {
    // docs/plots/run-up-two-bearings.svg: 3000 to 6000 rpm in 0.6 s through the first mode
    // (about 4200 rpm), nonlinear films, every 2 ms compared.
    let speed = SpeedProfile::Piecewise(vec![(0.0, 3000.0 * PI / 30.0), (0.6, 6000.0 * PI / 30.0)]);
    let m = machine_file("symmetric-two-bearings.json");
    let bearings = m.bearings.iter().map(|(_, b)| (b.clone(), ModelKind::Nonlinear)).collect();
    let run = Inputs { speed: speed.clone(), ..inputs([0.0; 2]) };
    let mut two = Simulation::machine(&m.rotor, bearings, run, Settings::default(), Arc::new(NoStore)).unwrap();
    let b = common::example("five-pad-jeffcott.json");
    let rotor = Rotor {
        kind: RotorKind::Jeffcott { disk_mass: 100.0, shaft_stiffness: 2e7, journal_mass: 20.0 },
        unbalance: ME,
        cross_coupling: 0.0,
    };
    let run = Inputs { speed, ..inputs([LOAD, 0.0]) };
    let mut one = Simulation::new(b.clone(), rotor, ModelKind::Nonlinear, run, Settings::default()).unwrap();
    let (xd, yd) = (state(&two, "node1_x"), state(&two, "node1_y"));
    let sag =
        [two.state().rotor[xd] - one.state().disk.unwrap()[0], two.state().rotor[yd] - one.state().disk.unwrap()[1]];
    let (mut journal, mut disk, mut peak): (f64, f64, f64) = (0.0, 0.0, 0.0);
    for _ in 0..300 {
        two.step(2e-3).unwrap();
        one.step(2e-3).unwrap();
        let (a, c) = (two.state(), one.state());
        let d = c.disk.unwrap();
        for k in 0..2 {
            journal = journal.max((a.journal[k] - c.journal[k]).abs());
            disk = disk.max((a.rotor[[xd, yd][k]] - sag[k] - d[k]).abs());
            peak = peak.max((d[k] - c.journal[k]).abs());
        }
    }
    let cp = b.clearance;
    println!(
        "run-up: journal {:.2e} Cp, disk {:.2e} Cp (the disk's orbit about the journal up to {:.2} Cp)",
        journal / cp,
        disk / cp,
        peak / cp
    );
    // As the steady identity above (the integrator's error in two assemblies), over 60 times as
    // long and through the resonance: observed 6.2e-7 Cp (journal) and 3.0e-5 Cp (disk, whose
    // orbit about the journal reaches 2.3 Cp); allowed 3e-6 and 1.5e-4 Cp.
    assert!(journal < 3e-6 * cp && disk < 1.5e-4 * cp, "journal {:.3e} Cp, disk {:.3e} Cp", journal / cp, disk / cp);
}
