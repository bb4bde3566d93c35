//! A rotor of matrices ([`MatrixRotor`]) on several tiltpad bearings, one at each of its
//! bearing nodes: the static equilibrium of the whole rotor with all bearings, and the modes with
//! the bearings' synchronous coefficients.
//!
//! Statics: with the bearing nodes' x, y (J) at q_J, the other DOFs (O) rest at
//! `q_O = K_OO⁻¹ (F_O − K_OJ q_J)` and the bearings carry `L = F_J − K_JJ q_J − K_JO q_O`, bearing
//! by bearing: the load shared by the rotor's statics. Each bearing's equilibrium under its share
//! gives its journal's position, and the two are iterated to a fixed point. On two bearings the
//! share does not depend on the positions (a rigid-body motion of the supports loads nothing), so
//! the first pass is exact.
//!
//! Modes: `M q̈ + (C + Ω G + C_b) q̇ + (K + K_b + K_Q) q = 0`, with every bearing's synchronous
//! stiffness K_b and damping C_b (film force `−K_b q − C_b q̇` at its node) and Q at its node;
//! with the KC model (pad DOFs kept) the eigenvalues of the Jacobian of the time domain's linear
//! system on all bearings at the equilibrium ([`machine_kc_modes`]), as on one bearing.

use nalgebra::{DMatrix, DVector};

use super::bearing::speed_table::SpeedTable;
use super::bearing::{BearingDynamics, ModelKind, linearised::LinearBearing};
use super::layout::{Massless, StateLayout};
use super::linear::{Mode, modes_of, reduced_jacobian, system_modes};
use super::rotor::matrices::{MatrixModel, MatrixRotor};
use super::rotor::{RotorModel, StationName};
use super::system::System;
use crate::equilibrium::{Equilibrium, OperatingPoint, equilibrium};
use crate::error::{InputError, SolveError};
use crate::model::BearingModel;

/// The whole rotor at rest: every bearing's equilibrium (in the order of the bearing nodes) and
/// every DOF's displacement [m, rad].
#[derive(Debug, Clone, PartialEq)]
pub struct MachineEquilibrium {
    pub omega: f64,
    pub bearings: Vec<Equilibrium>,
    pub displacement: DVector<f64>,
    /// Fixed-point iterations between the rotor's statics and the bearings.
    pub iterations: usize,
}

/// The bearing DOFs (x, y of every bearing node, in order) and the others.
fn split(rotor: &MatrixRotor) -> (Vec<usize>, Vec<usize>) {
    let j: Vec<usize> = rotor.bearing_nodes.iter().flat_map(|&b| rotor.xy(b)).collect();
    let o = (0..rotor.len()).filter(|d| !j.contains(d)).collect();
    (j, o)
}

/// The static loads on the bearings [N] (x, y per bearing) and the other DOFs' displacements with
/// the journals at `qj`.
fn shares(rotor: &MatrixRotor, koo_inv: &DMatrix<f64>, qj: &DVector<f64>) -> (DVector<f64>, DVector<f64>) {
    let (j, o) = split(rotor);
    let k = &rotor.stiffness;
    let f = &rotor.static_force;
    let koj = DMatrix::from_fn(o.len(), j.len(), |a, b| k[(o[a], j[b])]);
    let kjo = DMatrix::from_fn(j.len(), o.len(), |a, b| k[(j[a], o[b])]);
    let kjj = DMatrix::from_fn(j.len(), j.len(), |a, b| k[(j[a], j[b])]);
    let fo = DVector::from_fn(o.len(), |a, _| f[o[a]]);
    let fj = DVector::from_fn(j.len(), |a, _| f[j[a]]);
    let qo = koo_inv * (fo - koj * qj);
    let load = fj - kjj * qj - kjo * &qo;
    (load, qo)
}

/// The static equilibrium of the rotor on its bearings (`models[k]` at `rotor.bearing_nodes[k]`)
/// at speed `omega` [rad/s].
pub fn machine_equilibrium(
    rotor: &MatrixRotor,
    models: &mut [BearingModel],
    omega: f64,
) -> Result<MachineEquilibrium, SolveError> {
    assert_eq!(models.len(), rotor.bearing_nodes.len(), "one bearing model per bearing node");
    let (j, o) = split(rotor);
    let k = &rotor.stiffness;
    let koo = DMatrix::from_fn(o.len(), o.len(), |a, b| k[(o[a], o[b])]);
    let koo_inv = if o.is_empty() { Some(koo) } else { koo.lu().try_inverse() };
    let Some(koo_inv) = koo_inv else {
        return Err(SolveError::Invalid(InputError::new(
            "stiffness",
            "singular with the bearing nodes held",
            "a rotor that its bearings support (K of the other DOFs invertible)",
        )));
    };
    let mut qj = DVector::zeros(j.len());
    let (mut load, _) = shares(rotor, &koo_inv, &qj);
    for iteration in 1..=50 {
        let mut bearings = Vec::with_capacity(models.len());
        for (b, model) in models.iter_mut().enumerate() {
            // The bearing's load is what the rotor puts on its node; its film balances it.
            let eq = equilibrium(model, &OperatingPoint { omega, load: [load[2 * b], load[2 * b + 1]] })?;
            qj[2 * b] = eq.x;
            qj[2 * b + 1] = eq.y;
            bearings.push(eq);
        }
        let (next, qo) = shares(rotor, &koo_inv, &qj);
        let change = (&next - &load).norm();
        if change <= 1e-9 * load.norm() {
            let mut displacement = DVector::zeros(rotor.len());
            for (a, &d) in j.iter().enumerate() {
                displacement[d] = qj[a];
            }
            for (a, &d) in o.iter().enumerate() {
                displacement[d] = qo[a];
            }
            return Ok(MachineEquilibrium { omega, bearings, displacement, iterations: iteration });
        }
        load = next;
        if iteration == 50 {
            return Err(SolveError::NoConvergence {
                what: "the bearings' share of the rotor's static load (the rotor's statics against the bearings)"
                    .into(),
                iterations: iteration,
                residual: change,
            });
        }
    }
    unreachable!("the loop returns at its last iteration")
}

/// The modes of the rotor on its bearings with their synchronous coefficients at `eq`, and the
/// cross-coupled stiffness `q` [N/m] at the rotor's Q node. The shapes are the nodes' x, y
/// (`Mode::journal`: the first bearing node's).
pub fn machine_modes(rotor: &MatrixRotor, models: &[BearingModel], eq: &MachineEquilibrium, q: f64) -> Vec<Mode> {
    let a = state_matrix(rotor, &coefficients(rotor, models, eq), eq.omega, q);
    let stations: Vec<(StationName, [usize; 2])> =
        (0..rotor.nodes()).map(|node| (StationName::Node(node), rotor.xy(node))).collect();
    modes_of(&a, &stations, rotor.xy(rotor.bearing_nodes[0]), None)
}

/// Every bearing's synchronous stiffness and damping at its equilibrium.
fn coefficients(
    rotor: &MatrixRotor,
    models: &[BearingModel],
    eq: &MachineEquilibrium,
) -> Vec<(nalgebra::Matrix2<f64>, nalgebra::Matrix2<f64>)> {
    assert_eq!(models.len(), rotor.bearing_nodes.len(), "one bearing model per bearing node");
    models
        .iter()
        .zip(&eq.bearings)
        .map(|(model, e)| {
            let c = e.coefficients(model, &[1.0])[0];
            (c.stiffness, c.damping)
        })
        .collect()
}

/// The first-order state matrix of (q, q̇) with the bearings' coefficients and Q.
fn state_matrix(
    rotor: &MatrixRotor,
    coefficients: &[(nalgebra::Matrix2<f64>, nalgebra::Matrix2<f64>)],
    omega: f64,
    q: f64,
) -> DMatrix<f64> {
    let n = rotor.len();
    let mut k = rotor.stiffness.clone();
    let mut c = &rotor.damping + &rotor.gyroscopic * omega;
    for (&node, (kb, cb)) in rotor.bearing_nodes.iter().zip(coefficients) {
        let xy = rotor.xy(node);
        for a in 0..2 {
            for b in 0..2 {
                k[(xy[a], xy[b])] += kb[(a, b)];
                c[(xy[a], xy[b])] += cb[(a, b)];
            }
        }
    }
    let xy = rotor.xy(rotor.q_node());
    // F_Q = Q (−y, x) = −K_Q q.
    k[(xy[0], xy[1])] += q;
    k[(xy[1], xy[0])] -= q;
    let inv = rotor.mass.clone().lu().try_inverse().expect("validated: an invertible mass matrix");
    let (mk, mc) = (&inv * k, &inv * c);
    DMatrix::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => 0.0,
        (true, false) => f64::from(u8::from(j - n == i)),
        (false, true) => -mk[(i - n, j)],
        (false, false) => -mc[(i - n, j - n)],
    })
}

/// The cross-coupled stiffness Q [N/m] at the rotor's Q node at which the rotor on its bearings
/// (synchronous coefficients) first becomes unstable, by bracketing and bisection to 1e-6
/// relative; `None` if stable up to 1e12 N/m (as [`super::linear::threshold`]).
pub fn machine_threshold(rotor: &MatrixRotor, models: &[BearingModel], eq: &MachineEquilibrium) -> Option<f64> {
    let coefficients = coefficients(rotor, models, eq);
    let growth = |q: f64| {
        let a = state_matrix(rotor, &coefficients, eq.omega, q);
        a.complex_eigenvalues().iter().map(|l| l.re).fold(f64::NEG_INFINITY, f64::max)
    };
    bisect_threshold(growth)
}

/// The time domain's KC system of the rotor on its bearings (pad DOFs kept, every bearing's pad
/// film matrices at its equilibrium in `eq`) with Q = `q` at the rotor's Q node, and its state at
/// that equilibrium.
fn kc_system(rotor: &MatrixRotor, models: &[BearingModel], eq: &MachineEquilibrium, q: f64) -> (System, Vec<f64>) {
    assert_eq!(models.len(), rotor.bearing_nodes.len(), "one bearing model per bearing node");
    let mut model = MatrixModel::on_bearings(rotor.clone());
    model.set_cross_coupling(q);
    let rotor_len = model.states().len();
    let mut layout = StateLayout::new(&models[0].bearing, rotor_len, true, Massless::Condensed);
    for (b, m) in model.other_bearings().iter().zip(&models[1..]) {
        let journal = layout.rotor + b.block - 5;
        layout.add_bearing(&m.bearing, journal, true);
    }
    let kc = |m: &BearingModel, e: &Equilibrium| -> Box<dyn BearingDynamics> {
        let table = SpeedTable::new(BearingModel::new(m.bearing.clone()), e);
        Box::new(LinearBearing::new(ModelKind::Kc, table))
    };
    let mut y = vec![0.0; layout.len()];
    let e0 = &eq.bearings[0];
    y[layout.journal] = e0.x;
    y[layout.journal + 1] = e0.y;
    let rest = model.states_at(&eq.displacement);
    y[layout.rotor..layout.rotor + rotor_len].copy_from_slice(&rest);
    for (view, e) in std::iter::once(&layout).chain(&layout.others).zip(&eq.bearings) {
        for (s, p) in view.pads.iter().zip(&e.pads) {
            if let Some(i) = s.tilt {
                y[i] = p.tilt;
            }
            if let Some(i) = s.pivot {
                y[i] = p.pivot;
            }
        }
    }
    let mut sys = System::new(layout, Box::new(model), kc(&models[0], e0), false, 0.0);
    for (m, e) in models[1..].iter().zip(&eq.bearings[1..]) {
        sys.add_bearing(kc(m, e), 0.0, String::new());
    }
    (sys, y)
}

/// The modes of the rotor on its bearings with the KC model (pad DOFs kept), from the Jacobian
/// of the time domain's linear system at the equilibrium `eq`, as on one bearing
/// ([`super::linear::modes`]); Q = `q` at the rotor's Q node.
pub fn machine_kc_modes(rotor: &MatrixRotor, models: &[BearingModel], eq: &MachineEquilibrium, q: f64) -> Vec<Mode> {
    let (mut sys, y) = kc_system(rotor, models, eq, q);
    let a = reduced_jacobian(&mut sys, eq.omega, &y);
    system_modes(&sys, &a)
}

/// [`machine_threshold`] with the KC model.
pub fn machine_kc_threshold(rotor: &MatrixRotor, models: &[BearingModel], eq: &MachineEquilibrium) -> Option<f64> {
    let growth = |q: f64| {
        let (mut sys, y) = kc_system(rotor, models, eq, q);
        let a = reduced_jacobian(&mut sys, eq.omega, &y);
        a.complex_eigenvalues().iter().map(|l| l.re).fold(f64::NEG_INFINITY, f64::max)
    };
    bisect_threshold(growth)
}

/// The Q at which `growth(Q)` (the largest real part of the eigenvalues) first reaches 0, by
/// bracketing from 1e5 N/m and bisection to 1e-6 relative; `None` if stable up to 1e12 N/m.
fn bisect_threshold(growth: impl Fn(f64) -> f64) -> Option<f64> {
    if growth(0.0) >= 0.0 {
        return Some(0.0);
    }
    let mut hi = 1e5;
    while growth(hi) < 0.0 {
        hi *= 2.0;
        if hi > 1e12 {
            return None;
        }
    }
    let mut lo = 0.0;
    while hi - lo > 1e-6 * hi {
        let mid = 0.5 * (lo + hi);
        if growth(mid) < 0.0 { lo = mid } else { hi = mid }
    }
    Some(0.5 * (lo + hi))
}
