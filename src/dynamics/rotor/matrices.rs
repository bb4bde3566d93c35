//! A linear rotor given by its matrices over its degrees of freedom (DOFs): mass M, damping C
//! (optional), stiffness K and gyroscopic G (scaled by the speed), as a finite-element code
//! such as ROSS assembles them, with `dofs` naming the DOFs of every node in order (`["x", "y",
//! "alpha", "beta"]`: DOF `node · dofs.len() + k`). `M q̈ + (C + Ω G) q̇ + K q = F_s + F_u + F_Q +
//! F_bearings`, where F_s are the static loads (gravity `M r_g`, with r_g the rigid translation
//! along g, and forces given per node), F_u the unbalances (magnitude and phase at any node) and
//! F_Q the cross-coupled stiffness Q at one node.
//!
//! In the time domain on one bearing ([`MatrixModel::new`]) a tiltpad bearing carries the rotor at
//! its first bearing node (the other supports, if any, are in K and C): its x, y and their rates
//! are the journal's states, every other DOF's displacement and rate are the model's own (`rotor`
//! in the saved state). The static load on the bearing is the rotor's: with the journal at q_j the
//! other DOFs rest at `q_o = K_oo⁻¹ (F_o − K_oj q_j)`, and the bearing carries `F_j − K_jj q_j −
//! K_jo q_o`. On several bearings ([`MatrixModel::on_bearings`]) every bearing node after the
//! first keeps its x, y, ẋ, ẏ as four consecutive own states (its bearing's journal); the
//! statics and modes are [`crate::dynamics::machine`]'s, the time domain
//! `Simulation::machine`.

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use super::{BearingBlock, ForceGain, RotorModel, RotorSpec, RotorState, SavedAs, StateSize, Station, StationName};
use super::{unbalance_force, unbalance_slope};
use crate::error::InputError;

/// The matrix file: `{"dofs": ["x", "y", ...], "mass": [[..], ..], "stiffness": .., "damping":
/// .. (optional), "gyroscopic": .. (optional, per rad/s)}`, rows of N numbers, N a multiple of
/// the DOFs per node.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RotorMatrices {
    pub dofs: Vec<String>,
    pub mass: Vec<Vec<f64>>,
    pub stiffness: Vec<Vec<f64>>,
    #[serde(default)]
    pub damping: Option<Vec<Vec<f64>>>,
    #[serde(default)]
    pub gyroscopic: Option<Vec<Vec<f64>>>,
}

/// An unbalance m·e [kg m] at a node, at `phase_deg` ahead of the rotor angle.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NodeUnbalance {
    pub node: usize,
    pub magnitude: f64,
    #[serde(default)]
    pub phase_deg: f64,
}

/// A static force [N] (bearing frame) at a node.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NodeLoad {
    pub node: usize,
    pub force: [f64; 2],
}

/// A validated rotor of matrices with its bearing nodes, unbalances, static loads and Q.
#[derive(Debug, Clone, PartialEq)]
pub struct MatrixRotor {
    pub dofs: Vec<String>,
    pub mass: DMatrix<f64>,
    pub damping: DMatrix<f64>,
    pub stiffness: DMatrix<f64>,
    pub gyroscopic: DMatrix<f64>,
    /// The nodes where bearings sit (the first carries the rotor in the time domain).
    pub bearing_nodes: Vec<usize>,
    pub unbalance: Vec<NodeUnbalance>,
    /// The static forces on every DOF [N]: gravity and the given loads.
    pub static_force: DVector<f64>,
    /// Cross-coupled stiffness Q [N/m] and the node it acts at (default: the forcing node).
    pub cross_coupling: f64,
    pub cross_coupling_node: Option<usize>,
}

fn matrix(field: &str, rows: &[Vec<f64>], n: usize) -> Result<DMatrix<f64>, InputError> {
    if rows.len() != n {
        return Err(InputError::new(field, format!("{} rows", rows.len()), format!("{n} rows (the size of mass)")));
    }
    for (i, r) in rows.iter().enumerate() {
        if r.len() != n {
            return Err(InputError::new(
                format!("{field}[{i}]"),
                format!("{} numbers", r.len()),
                format!("{n} numbers"),
            ));
        }
        if let Some(k) = r.iter().position(|v| !v.is_finite()) {
            return Err(InputError::new(format!("{field}[{i}][{k}]"), r[k], "a finite number"));
        }
    }
    Ok(DMatrix::from_fn(n, n, |i, j| rows[i][j]))
}

impl MatrixRotor {
    /// Validate the matrices (the field names are the matrix file's) and the rotor's data (named
    /// `rotor.…`, as in the rotor section).
    pub fn new(
        m: &RotorMatrices,
        bearing_nodes: Vec<usize>,
        unbalance: Vec<NodeUnbalance>,
        gravity: [f64; 2],
        loads: &[NodeLoad],
        cross_coupling: f64,
        cross_coupling_node: Option<usize>,
    ) -> Result<Self, InputError> {
        let per = m.dofs.len();
        for axis in ["x", "y"] {
            if !m.dofs.iter().any(|d| d == axis) {
                return Err(InputError::new(
                    "dofs",
                    format!("{:?}", m.dofs),
                    "the DOFs of a node, with \"x\" and \"y\"",
                ));
            }
        }
        let n = m.mass.len();
        if n == 0 || !n.is_multiple_of(per) {
            return Err(InputError::new(
                "mass",
                format!("{n} rows"),
                format!("a multiple of {per} (the DOFs per node)"),
            ));
        }
        let mass = matrix("mass", &m.mass, n)?;
        let stiffness = matrix("stiffness", &m.stiffness, n)?;
        let damping = m.damping.as_ref().map_or(Ok(DMatrix::zeros(n, n)), |d| matrix("damping", d, n))?;
        let gyroscopic = m.gyroscopic.as_ref().map_or(Ok(DMatrix::zeros(n, n)), |g| matrix("gyroscopic", g, n))?;
        if mass.clone().lu().try_inverse().is_none() {
            return Err(InputError::new("mass", "a singular matrix", "an invertible mass matrix"));
        }
        let nodes = n / per;
        let node_ok = |field: String, node: usize| -> Result<(), InputError> {
            if node < nodes { Ok(()) } else { Err(InputError::new(field, node, format!("a node 0 to {}", nodes - 1))) }
        };
        if bearing_nodes.is_empty() {
            return Err(InputError::new("bearings", "none", "at least one bearing node"));
        }
        for (k, &b) in bearing_nodes.iter().enumerate() {
            node_ok(format!("bearings[{k}]"), b)?;
            if bearing_nodes[..k].contains(&b) {
                return Err(InputError::new("bearings", format!("node {b} twice"), "one bearing per node"));
            }
        }
        for (k, u) in unbalance.iter().enumerate() {
            node_ok(format!("rotor.unbalance[{k}].node"), u.node)?;
            if !(u.magnitude.is_finite() && u.magnitude >= 0.0) {
                return Err(InputError::new(format!("rotor.unbalance[{k}].magnitude"), u.magnitude, "≥ 0 kg m"));
            }
            if !u.phase_deg.is_finite() {
                return Err(InputError::new(format!("rotor.unbalance[{k}].phase_deg"), u.phase_deg, "a finite angle"));
            }
        }
        for (a, g) in gravity.iter().enumerate() {
            if !g.is_finite() {
                return Err(InputError::new(format!("rotor.gravity[{a}]"), g, "a finite acceleration in m/s²"));
            }
        }
        if !cross_coupling.is_finite() {
            return Err(InputError::new("rotor.cross_coupling", cross_coupling, "a finite stiffness in N/m"));
        }
        if let Some(c) = cross_coupling_node {
            node_ok("rotor.cross_coupling_node".into(), c)?;
        }
        let ix = m.dofs.iter().position(|d| d == "x").expect("checked");
        let iy = m.dofs.iter().position(|d| d == "y").expect("checked");
        let translation = |k: usize| DVector::from_fn(n, |i, _| if i % per == k { 1.0 } else { 0.0 });
        let mut static_force = &mass * (translation(ix) * gravity[0] + translation(iy) * gravity[1]);
        for (k, l) in loads.iter().enumerate() {
            node_ok(format!("rotor.loads[{k}].node"), l.node)?;
            if let Some(a) = l.force.iter().position(|v| !v.is_finite()) {
                return Err(InputError::new(format!("rotor.loads[{k}].force[{a}]"), l.force[a], "a finite force in N"));
            }
            static_force[l.node * per + ix] += l.force[0];
            static_force[l.node * per + iy] += l.force[1];
        }
        Ok(MatrixRotor {
            dofs: m.dofs.clone(),
            mass,
            damping,
            stiffness,
            gyroscopic,
            bearing_nodes,
            unbalance,
            static_force,
            cross_coupling,
            cross_coupling_node,
        })
    }

    /// Number of DOFs.
    pub fn len(&self) -> usize {
        self.mass.nrows()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Number of nodes.
    pub fn nodes(&self) -> usize {
        self.len() / self.dofs.len()
    }

    /// The x and y DOFs of a node.
    pub fn xy(&self, node: usize) -> [usize; 2] {
        let per = self.dofs.len();
        let ix = self.dofs.iter().position(|d| d == "x").expect("validated");
        let iy = self.dofs.iter().position(|d| d == "y").expect("validated");
        [node * per + ix, node * per + iy]
    }

    /// The forcing node: the first unbalance's, else Q's, else the first bearing's.
    pub fn forcing_node(&self) -> usize {
        self.unbalance.first().map(|u| u.node).or(self.cross_coupling_node).unwrap_or(self.bearing_nodes[0])
    }

    /// The node the cross-coupled stiffness Q acts at: the given one, else the forcing node.
    pub fn q_node(&self) -> usize {
        self.cross_coupling_node.unwrap_or_else(|| self.forcing_node())
    }
}

impl RotorSpec for MatrixRotor {
    fn model(&self) -> Box<dyn RotorModel> {
        Box::new(MatrixModel::new(self.clone()))
    }
}

/// The time-domain model of a [`MatrixRotor`] on the bearing at its first bearing node
/// ([`new`](Self::new)), or on the bearings at all of them ([`on_bearings`](Self::on_bearings)).
/// Its own states are, in order: the x, y, ẋ, ẏ of every bearing node after the first (on
/// several bearings), then every other DOF's displacement, then their rates.
#[derive(Debug, Clone)]
pub struct MatrixModel {
    rotor: MatrixRotor,
    /// The index space of every DOF's displacement and of its rate.
    position: Vec<usize>,
    rate: Vec<usize>,
    /// The DOFs other than the journal's x, y (those the one-bearing statics solve for).
    others: Vec<usize>,
    /// The model's own states in order: (DOF, true for its rate).
    own: Vec<(usize, bool)>,
    /// How many of the bearing nodes carry the rotor (1, or all on several bearings).
    supports: usize,
    inv_mass: DMatrix<f64>,
    /// M⁻¹ K, M⁻¹ C, M⁻¹ G and M⁻¹ F_s.
    mk: DMatrix<f64>,
    mc: DMatrix<f64>,
    mg: DMatrix<f64>,
    mf: DVector<f64>,
    journal: [usize; 2],
    q: f64,
}

impl MatrixModel {
    /// The rotor on the bearing at its first bearing node (any other support is in K and C).
    pub fn new(rotor: MatrixRotor) -> Self {
        Self::with_supports(rotor, 1)
    }

    /// The rotor on a bearing at every one of its bearing nodes.
    pub fn on_bearings(rotor: MatrixRotor) -> Self {
        let supports = rotor.bearing_nodes.len();
        Self::with_supports(rotor, supports)
    }

    fn with_supports(rotor: MatrixRotor, supports: usize) -> Self {
        let n = rotor.len();
        let journal = rotor.xy(rotor.bearing_nodes[0]);
        let others: Vec<usize> = (0..n).filter(|d| !journal.contains(d)).collect();
        // The other bearing nodes' x, y, ẋ, ẏ first (a bearing's journal block), then the
        // remaining DOFs' displacements and rates (on one bearing: `others`, as always).
        let mut own = Vec::with_capacity(2 * others.len());
        let mut held = journal.to_vec();
        for &node in &rotor.bearing_nodes[1..supports] {
            let xy = rotor.xy(node);
            own.extend([(xy[0], false), (xy[1], false), (xy[0], true), (xy[1], true)]);
            held.extend(xy);
        }
        let free: Vec<usize> = (0..n).filter(|d| !held.contains(d)).collect();
        own.extend(free.iter().map(|&d| (d, false)));
        own.extend(free.iter().map(|&d| (d, true)));
        let (mut position, mut rate) = (vec![0; n], vec![0; n]);
        position[journal[0]] = 1;
        position[journal[1]] = 2;
        rate[journal[0]] = 3;
        rate[journal[1]] = 4;
        for (k, &(d, is_rate)) in own.iter().enumerate() {
            if is_rate {
                rate[d] = 5 + k;
            } else {
                position[d] = 5 + k;
            }
        }
        let inv_mass = rotor.mass.clone().lu().try_inverse().expect("validated: an invertible mass matrix");
        let mk = &inv_mass * &rotor.stiffness;
        let mc = &inv_mass * &rotor.damping;
        let mg = &inv_mass * &rotor.gyroscopic;
        let mf = &inv_mass * &rotor.static_force;
        let q = rotor.cross_coupling;
        MatrixModel { rotor, position, rate, others, own, supports, inv_mass, mk, mc, mg, mf, journal, q }
    }

    /// The model's own states with every DOF at rest at `displacement` (the whole rotor's
    /// statics on its bearings, [`crate::dynamics::machine`]).
    pub fn states_at(&self, displacement: &DVector<f64>) -> Vec<f64> {
        self.own.iter().map(|&(d, is_rate)| if is_rate { 0.0 } else { displacement[d] }).collect()
    }

    /// The full displacement and velocity vectors from the journal's and the model's states.
    fn full(&self, j: &[f64], r: &[f64]) -> (DVector<f64>, DVector<f64>) {
        let n = self.rotor.len();
        let (mut q, mut v) = (DVector::zeros(n), DVector::zeros(n));
        for a in 0..2 {
            q[self.journal[a]] = j[a];
            v[self.journal[a]] = j[2 + a];
        }
        for (k, &(d, is_rate)) in self.own.iter().enumerate() {
            if is_rate {
                v[d] = r[k];
            } else {
                q[d] = r[k];
            }
        }
        (q, v)
    }

    /// The nodal forces [N] of unbalance and Q (those that move with the state and the angle).
    fn forcing(&self, q: &DVector<f64>, angle: f64, (omega, omega_dot): (f64, f64), f: &mut DVector<f64>) {
        for u in &self.rotor.unbalance {
            let fu = unbalance_force(u.magnitude, angle + u.phase_deg.to_radians(), omega, omega_dot);
            let xy = self.rotor.xy(u.node);
            f[xy[0]] += fu[0];
            f[xy[1]] += fu[1];
        }
        if self.q != 0.0 {
            let xy = self.rotor.xy(self.rotor.q_node());
            let (x, y) = (q[xy[0]], q[xy[1]]);
            f[xy[0]] -= self.q * y;
            f[xy[1]] += self.q * x;
        }
    }

    /// The split of K into the journal's DOFs (j) and the others (o): (K_oo⁻¹, K_oj, K_jo, K_jj).
    fn statics(&self) -> Option<(DMatrix<f64>, DMatrix<f64>, DMatrix<f64>, DMatrix<f64>)> {
        let k = &self.rotor.stiffness;
        let (o, j) = (&self.others, &self.journal);
        let koo = DMatrix::from_fn(o.len(), o.len(), |a, b| k[(o[a], o[b])]);
        let koj = DMatrix::from_fn(o.len(), 2, |a, b| k[(o[a], j[b])]);
        let kjo = DMatrix::from_fn(2, o.len(), |a, b| k[(j[a], o[b])]);
        let kjj = DMatrix::from_fn(2, 2, |a, b| k[(j[a], j[b])]);
        let inv = if o.is_empty() { Some(koo) } else { koo.lu().try_inverse() };
        inv.map(|i| (i, koj, kjo, kjj))
    }

    /// The other DOFs at rest with the journal at `journal`: K_oo⁻¹ (F_o − K_oj q_j) (zero where
    /// K_oo is singular: a rotor on this bearing alone with no other support).
    fn rest(&self, journal: [f64; 2]) -> DVector<f64> {
        let o = &self.others;
        let fo = DVector::from_fn(o.len(), |a, _| self.rotor.static_force[o[a]]);
        match self.statics() {
            Some((inv, koj, _, _)) => inv * (fo - koj * DVector::from_column_slice(&journal)),
            None => DVector::zeros(o.len()),
        }
    }
}

impl RotorModel for MatrixModel {
    fn states(&self) -> Vec<RotorState> {
        let per = self.rotor.dofs.len();
        let name = |d: usize, rate: bool| {
            let dof = &self.rotor.dofs[d % per];
            format!("node{}_{}{dof}", d / per, if rate { "v" } else { "" })
        };
        let size = |is_rate| if is_rate { StateSize::Velocity } else { StateSize::Position };
        self.own.iter().map(|&(d, is_rate)| RotorState { name: name(d, is_rate), size: size(is_rate) }).collect()
    }

    fn saved_as(&self) -> SavedAs {
        SavedAs::Rotor
    }

    fn stations(&self) -> Vec<Station> {
        let b = self.rotor.bearing_nodes[0];
        let journal = Station { name: StationName::Node(b), xy: [1, 2] };
        let others = (0..self.rotor.nodes())
            .filter(|&k| k != b)
            .map(|k| Station { name: StationName::Node(k), xy: self.rotor.xy(k).map(|d| self.position[d]) });
        std::iter::once(journal).chain(others).collect()
    }

    fn rest_states(&self, journal: [f64; 2]) -> Vec<f64> {
        let rest = self.rest(journal);
        let at = |d: usize| rest[self.others.iter().position(|&o| o == d).expect("not the journal's")];
        self.own.iter().map(|&(d, is_rate)| if is_rate { 0.0 } else { at(d) }).collect()
    }

    fn journal_load(&self, journal: [f64; 2]) -> Option<[f64; 2]> {
        let (_, _, kjo, kjj) = self.statics()?;
        let qo = self.rest(journal);
        let j = self.journal;
        let f = kjj * DVector::from_column_slice(&journal) + kjo * qo;
        Some([self.rotor.static_force[j[0]] - f[0], self.rotor.static_force[j[1]] - f[1]])
    }

    fn equations(
        &self,
        j: &[f64],
        r: &[f64],
        angle: f64,
        speed: (f64, f64),
        force: [f64; 2],
        dj: &mut [f64],
        dr: &mut [f64],
    ) {
        let (q, v) = self.full(j, r);
        let mut f = DVector::zeros(self.rotor.len());
        f[self.journal[0]] += force[0];
        f[self.journal[1]] += force[1];
        self.forcing(&q, angle, speed, &mut f);
        let a = &self.mf + &self.inv_mass * f - &self.mk * &q - &self.mc * &v - (&self.mg * &v) * speed.0;
        dj[0] = j[2];
        dj[1] = j[3];
        dj[2] = a[self.journal[0]];
        dj[3] = a[self.journal[1]];
        for (k, &(d, is_rate)) in self.own.iter().enumerate() {
            dr[k] = if is_rate { a[d] } else { v[d] };
        }
    }

    fn jacobian(&self, angle: f64, (omega, omega_dot): (f64, f64), add: &mut dyn FnMut(usize, usize, f64)) {
        let n = self.rotor.len();
        for d in 0..n {
            add(self.position[d], self.rate[d], 1.0);
        }
        for i in 0..n {
            for m in 0..n {
                let (k, c) = (self.mk[(i, m)], self.mc[(i, m)] + omega * self.mg[(i, m)]);
                if k != 0.0 {
                    add(self.rate[i], self.position[m], -k);
                }
                if c != 0.0 {
                    add(self.rate[i], self.rate[m], -c);
                }
            }
        }
        for u in &self.rotor.unbalance {
            let du = unbalance_slope(u.magnitude, angle + u.phase_deg.to_radians(), omega, omega_dot);
            let xy = self.rotor.xy(u.node);
            for i in 0..n {
                add(self.rate[i], 0, self.inv_mass[(i, xy[0])] * du[0] + self.inv_mass[(i, xy[1])] * du[1]);
            }
        }
        if self.q != 0.0 {
            let xy = self.rotor.xy(self.rotor.q_node());
            for i in 0..n {
                add(self.rate[i], self.position[xy[1]], -self.q * self.inv_mass[(i, xy[0])]);
                add(self.rate[i], self.position[xy[0]], self.q * self.inv_mass[(i, xy[1])]);
            }
        }
    }

    fn force_gains(&self, axis: usize) -> Vec<ForceGain> {
        self.node_gains(self.journal[axis])
    }

    fn station_force_gains(&self, station: usize, axis: usize) -> Vec<ForceGain> {
        let node = match self.stations()[station].name {
            StationName::Node(k) => k,
            _ => unreachable!("a matrix rotor's stations are nodes"),
        };
        self.node_gains(self.rotor.xy(node)[axis])
    }

    fn forcing_station(&self) -> usize {
        let node = self.rotor.forcing_node();
        self.stations().iter().position(|s| s.name == StationName::Node(node)).unwrap_or(0)
    }

    fn set_cross_coupling(&mut self, q: f64) {
        self.q = q;
    }

    fn other_bearings(&self) -> Vec<BearingBlock> {
        let stations = self.stations();
        (1..self.supports)
            .map(|k| {
                let name = StationName::Node(self.rotor.bearing_nodes[k]);
                let station = stations.iter().position(|s| s.name == name).expect("a bearing node is a station");
                BearingBlock { station, block: 5 + 4 * (k - 1) }
            })
            .collect()
    }
}

impl MatrixModel {
    /// The accelerations' response to a force on DOF `dof`: column `dof` of M⁻¹.
    fn node_gains(&self, dof: usize) -> Vec<ForceGain> {
        (0..self.rotor.len())
            .filter(|&i| self.inv_mass[(i, dof)] != 0.0)
            .map(|i| ForceGain { row: self.rate[i], inertia: 1.0 / self.inv_mass[(i, dof)] })
            .collect()
    }
}
