//! Rotor models carried by the bearing: a rigid journal mass, or a symmetric Jeffcott rotor.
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

    /// Unbalance force at rotor angle φ, speed Ω and acceleration Ω̇.
    pub fn unbalance_force(&self, angle: f64, omega: f64, omega_dot: f64) -> [f64; 2] {
        let (s, c) = angle.sin_cos();
        let me = self.unbalance;
        [me * (omega * omega * c + omega_dot * s), me * (omega * omega * s - omega_dot * c)]
    }
}
