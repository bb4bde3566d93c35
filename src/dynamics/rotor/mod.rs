//! Rotor models carried by the bearing. A rotor model ([`RotorModel`]) supplies its own states
//! (their names, stations and physical sizes), its equations of motion and their Jacobian; the
//! layout, the error scales, the saved state, the CSV columns and the mode labels are made from
//! it. Two models are built in, each in its own file: a rigid journal mass ([`rigid`]) and a
//! symmetric Jeffcott rotor ([`jeffcott`]); [`Rotor`] is their validated description (the
//! `"rotor"` section of a bearing file).
//!
//! Jeffcott rotor: a disk of mass M_d at mid-span of a massless shaft of mid-span stiffness k_s
//! between two identical bearings, each with a journal mass m_j. The two bearings move alike, so
//! one bearing is modelled: disk `M_d q̈_d = −k_s (q_d − q) + F_u + F_Q`, journal
//! `m_j q̈ = ½ k_s (q_d − q) + F_bearing + W + F_ext`. The static load W of the operating point
//! acts on the journal (it is this bearing's share of the weight; the shaft sag it would cause is
//! a constant offset of the disk and does not change the dynamics of the linear shaft).
//! Unbalance m·e sits on the disk (Jeffcott) or the journal (rigid) at the rotor angle φ:
//! `F_u = m e (Ω² cos φ + Ω̇ sin φ, Ω² sin φ − Ω̇ cos φ)`. The destabilising cross-coupled
//! stiffness Q (API 617 level I) acts at the same place: `F_Q = Q (−y, x)`, which pushes a
//! forward whirl forward.

use serde::{Deserialize, Serialize};

use crate::error::{InputError, non_negative, positive};

pub mod jeffcott;
pub mod matrices;
pub mod rigid;

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum RotorKind {
    /// A rigid journal carrying `mass` [kg] (this bearing's share).
    Rigid { mass: f64 },
    /// Symmetric Jeffcott rotor: disk mass [kg], mid-span shaft stiffness [N/m], journal mass [kg].
    Jeffcott { disk_mass: f64, shaft_stiffness: f64, journal_mass: f64 },
}

/// The `"rotor"` section of a bearing file: `{"kind": "rigid", "mass": 50}` or
/// `{"kind": "jeffcott", "disk_mass": .., "shaft_stiffness": .., "journal_mass": ..}`, with
/// optional `"unbalance"` [kg m] and `"cross_coupling"` [N/m].
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RotorConfig {
    pub kind: Option<RotorKindName>,
    pub mass: Option<f64>,
    pub disk_mass: Option<f64>,
    pub shaft_stiffness: Option<f64>,
    pub journal_mass: Option<f64>,
    #[serde(default)]
    pub unbalance: f64,
    #[serde(default)]
    pub cross_coupling: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RotorKindName {
    Rigid,
    Jeffcott,
}

impl RotorConfig {
    pub fn validate(&self) -> Result<Rotor, InputError> {
        let need = |name: &str, v: Option<f64>| -> Result<f64, InputError> {
            let field = format!("rotor.{name}");
            match v {
                Some(v) => positive(&field, v),
                None => Err(InputError::new(field, "missing", "a value > 0")),
            }
        };
        let kind = match self.kind {
            Some(RotorKindName::Rigid) => RotorKind::Rigid { mass: need("mass", self.mass)? },
            Some(RotorKindName::Jeffcott) => RotorKind::Jeffcott {
                disk_mass: need("disk_mass", self.disk_mass)?,
                shaft_stiffness: need("shaft_stiffness", self.shaft_stiffness)?,
                journal_mass: need("journal_mass", self.journal_mass)?,
            },
            None => return Err(InputError::new("rotor.kind", "missing", "\"rigid\" or \"jeffcott\"")),
        };
        non_negative("rotor.unbalance", self.unbalance)?;
        if !self.cross_coupling.is_finite() {
            return Err(InputError::new("rotor.cross_coupling", self.cross_coupling, "a finite stiffness in N/m"));
        }
        Ok(Rotor { kind, unbalance: self.unbalance, cross_coupling: self.cross_coupling })
    }
}

/// A validated rotor.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Rotor {
    pub kind: RotorKind,
    pub unbalance: f64,
    pub cross_coupling: f64,
}

impl Rotor {
    /// A rigid rotor of the given mass without unbalance.
    pub fn rigid(mass: f64) -> Self {
        Rotor { kind: RotorKind::Rigid { mass }, unbalance: 0.0, cross_coupling: 0.0 }
    }

    /// True for the Jeffcott rotor (which has disk DOFs).
    pub fn has_disk(&self) -> bool {
        matches!(self.kind, RotorKind::Jeffcott { .. })
    }

    /// Mass at the journal [kg].
    pub fn journal_mass(&self) -> f64 {
        match self.kind {
            RotorKind::Rigid { mass } => mass,
            RotorKind::Jeffcott { journal_mass, .. } => journal_mass,
        }
    }
}

impl RotorSpec for Rotor {
    fn model(&self) -> Box<dyn RotorModel> {
        match self.kind {
            RotorKind::Rigid { mass } => Box::new(rigid::RigidRotor::new(mass, self.unbalance, self.cross_coupling)),
            RotorKind::Jeffcott { disk_mass, shaft_stiffness, journal_mass } => Box::new(jeffcott::JeffcottRotor::new(
                disk_mass,
                shaft_stiffness,
                journal_mass,
                self.unbalance,
                self.cross_coupling,
            )),
        }
    }
}

/// Something that makes a rotor model: [`Rotor`] (rigid or Jeffcott) or a rotor of its own kind.
/// [`Simulation::new`](super::Simulation::new) and the linear analysis take one.
pub trait RotorSpec {
    fn model(&self) -> Box<dyn RotorModel>;
}

/// The physical size of a state: what its integrator error scale is relative to (see
/// [`error_scale`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StateSize {
    /// A displacement: the size of the bearing clearance Cp.
    Position,
    /// A velocity: Cp Ω_max.
    Velocity,
}

/// The integrator's absolute error scale of a state of size `size`: the relative tolerance times
/// the state's physical size (Cp for displacements, Cp Ω_max for velocities). The one place that
/// turns a size into a scale (the journal's and the rotor's states; the pads' are the
/// simulation's).
pub fn error_scale(rtol: f64, size: StateSize, clearance: f64, omega_max: f64) -> f64 {
    match size {
        StateSize::Position => rtol * clearance,
        StateSize::Velocity => rtol * clearance * omega_max,
    }
}

/// One of a rotor model's own states (after the journal's x, y, ẋ, ẏ).
#[derive(Debug, Clone, PartialEq)]
pub struct RotorState {
    /// Its output column (`disk_x`, `node3_vy`).
    pub name: String,
    pub size: StateSize,
}

/// A named rotor station, whose orbit the outputs and modes show.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StationName {
    /// The journal in the bearing.
    Journal,
    /// The Jeffcott rotor's disk.
    Disk,
    /// A node of a rotor given by matrices.
    Node(usize),
}

impl std::fmt::Display for StationName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            StationName::Journal => write!(f, "journal"),
            StationName::Disk => write!(f, "disk"),
            StationName::Node(n) => write!(f, "node{n}"),
        }
    }
}

/// A station and where its x, y displacements sit in the rotor's index space (1, 2: the journal).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Station {
    pub name: StationName,
    pub xy: [usize; 2],
}

/// The field of the saved state ([`SimState`](super::SimState)) that holds a model's own states.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SavedAs {
    /// `disk` (the Jeffcott rotor: four values, or none).
    Disk,
    /// `rotor` (any other model's own states).
    Rotor,
}

/// How one row of a rotor's equations responds to a force: `∂row/∂F = 1 / inertia` (a mass
/// for the rigid and the Jeffcott rotor, whose rows are `F / m`; the inverse of an entry of
/// M⁻¹ for a rotor given by matrices).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceGain {
    /// The row in the rotor's index space.
    pub row: usize,
    pub inertia: f64,
}

/// A bearing after the first under a rotor on several bearings: the station it carries (an
/// index into [`RotorModel::stations`]) and where that station's x, y, ẋ, ẏ sit, four
/// consecutive entries of the rotor's index space from `block` on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BearingBlock {
    pub station: usize,
    pub block: usize,
}

/// A rotor model. Its partial derivatives are written in the rotor's *index space*: 0 = the
/// rotor angle φ, 1..5 = the journal's x, y, ẋ, ẏ, 5.. = the model's own states in the order of
/// [`states`](Self::states).
pub trait RotorModel: Send + Sync + std::fmt::Debug {
    /// The model's own states (after the journal's four).
    fn states(&self) -> Vec<RotorState>;

    /// Where the model keeps its states in the saved state.
    fn saved_as(&self) -> SavedAs;

    /// The stations whose orbits are shown, the journal first.
    fn stations(&self) -> Vec<Station>;

    /// The model's own states at rest with the journal at `journal`.
    fn rest_states(&self, journal: [f64; 2]) -> Vec<f64>;

    /// The static load the rotor itself puts on the bearing with the journal at `journal` [N]
    /// (its weight and static loads, shared by its statics), on top of the inputs' static load;
    /// None when the rotor's loads are all the inputs' (the rigid and the Jeffcott rotor).
    fn journal_load(&self, _journal: [f64; 2]) -> Option<[f64; 2]> {
        None
    }

    /// The equations of motion: from the journal states `j` = (x, y, ẋ, ẏ), the model's own
    /// states `r`, the rotor angle φ and speed (Ω, Ω̇), and `force` = the bearing force plus the
    /// loads on the journal, write the journal's derivatives `dj` and the model's `dr`.
    fn equations(
        &self,
        j: &[f64],
        r: &[f64],
        angle: f64,
        speed: (f64, f64),
        force: [f64; 2],
        dj: &mut [f64],
        dr: &mut [f64],
    );

    /// The model's own partial derivatives of [`equations`](Self::equations) through
    /// `add(row, column, value)` in the index space (the journal force's are
    /// [`force_gains`](Self::force_gains)').
    fn jacobian(&self, angle: f64, speed: (f64, f64), add: &mut dyn FnMut(usize, usize, f64));

    /// How the derivatives respond to the force on the journal along `axis` (0 = x, 1 = y).
    fn force_gains(&self, axis: usize) -> Vec<ForceGain>;

    /// The same for a force on station `station` (an index into [`stations`](Self::stations)).
    fn station_force_gains(&self, station: usize, axis: usize) -> Vec<ForceGain>;

    /// The station where the unbalance and the cross-coupled stiffness Q act (index into
    /// [`stations`](Self::stations)).
    fn forcing_station(&self) -> usize;

    /// Set the destabilising cross-coupled stiffness Q [N/m] at the forcing station.
    fn set_cross_coupling(&mut self, q: f64);

    /// The bearings after the first that carry the rotor, in order (none: the journal's bearing
    /// alone, as for the rigid and the Jeffcott rotor).
    fn other_bearings(&self) -> Vec<BearingBlock> {
        Vec::new()
    }
}

/// Unbalance force of `me` [kg m] at rotor angle φ, speed Ω and acceleration Ω̇:
/// `m e (Ω² cos φ + Ω̇ sin φ, Ω² sin φ − Ω̇ cos φ)`.
pub fn unbalance_force(me: f64, angle: f64, omega: f64, omega_dot: f64) -> [f64; 2] {
    let (s, c) = angle.sin_cos();
    [me * (omega * omega * c + omega_dot * s), me * (omega * omega * s - omega_dot * c)]
}

/// ∂(unbalance force)/∂φ.
pub fn unbalance_slope(me: f64, angle: f64, omega: f64, omega_dot: f64) -> [f64; 2] {
    let (s, c) = angle.sin_cos();
    [me * (-omega * omega * s + omega_dot * c), me * (omega * omega * c + omega_dot * s)]
}
