//! The validated bearing: pad geometry, lubricant, film model choices and grid.
//!
//! Frame: X along the static load, Y 90° ahead of X in the direction of rotation; angles θ are
//! measured from +X in the direction of rotation. For a pad with pivot angle θp, the local angle
//! is φ = θ − θp; the leading edge (where the journal surface enters the pad) is at
//! φ = −α and the trailing edge at φ = β − α, with α = offset·β.
//!
//! Film thickness of a rigid pad (docs/theory.md):
//! `h = Cp − (Cp − Cb) cos φ − x cos θ − y sin θ + ξ cos φ − Rpiv δ sin φ`,
//! positive tilt δ closes the trailing-edge film, positive ξ moves the pivot outward.

use crate::flow::FlowModel;

/// How the film ruptures where the pressure would fall below the supply pressure.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Cavitation {
    /// Swift–Stieber (Reynolds) condition, solved as a linear complementarity problem.
    Reynolds,
    /// Gümbel (half-Sommerfeld): solve the full film and discard negative pressures.
    Gumbel,
    /// No cavitation: negative pressures kept (full-Sommerfeld; for validation only).
    None,
}

/// Finite-difference grid of one pad.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Grid {
    /// Intervals along the pad arc.
    pub circumferential: usize,
    /// Intervals along the axial length (even: the mid-plane is a node).
    pub axial: usize,
}

impl Default for Grid {
    fn default() -> Self {
        Grid { circumferential: 40, axial: 20 }
    }
}

/// One pad (or one fixed arc of a fixed-geometry bearing).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PadGeometry {
    /// Pivot angle θp [rad] from +X in the direction of rotation.
    pub pivot_angle: f64,
    /// Arc β [rad].
    pub arc: f64,
    /// Pivot offset α/β from the leading edge, in (0, 1).
    pub offset: f64,
    /// Preload m = 1 − Cb/Cp, in [0, 1).
    pub preload: f64,
    /// A fixed pad does not tilt and has no pivot (fixed-geometry bearings).
    pub fixed: bool,
    /// The pivot's radial law (None: rigid; always None for a fixed pad).
    pub pivot: Option<crate::pivot::Pivot>,
}

impl PadGeometry {
    /// Local angle φ of the leading edge (negative).
    pub fn phi_leading(&self) -> f64 {
        -self.offset * self.arc
    }
    /// Local angle φ of the trailing edge (positive).
    pub fn phi_trailing(&self) -> f64 {
        (1.0 - self.offset) * self.arc
    }
    /// Absolute angle of the leading edge [rad].
    pub fn leading_edge(&self) -> f64 {
        self.pivot_angle + self.phi_leading()
    }
}

/// The Sommerfeld numbers of working bearings (the plausibility warning's range; below it the
/// equilibrium's failure is reported as a load beyond the film's capacity).
pub const SOMMERFELD_RANGE: (f64, f64) = (1e-3, 50.0);

/// A complete, validated bearing. Construct it with [`crate::config::BearingConfig::validate`].
#[derive(Debug, Clone, PartialEq)]
pub struct Bearing {
    pub name: String,
    /// Journal radius R [m].
    pub radius: f64,
    /// Pad axial length L [m].
    pub length: f64,
    /// Machined pad clearance Cp [m].
    pub clearance: f64,
    pub pads: Vec<PadGeometry>,
    /// Pad thickness at the pivot t [m]; the pivot radius is R + Cp + t.
    pub pad_thickness: f64,
    /// Pad moment of inertia about the pivot Ip [kg m²]; 0 = massless pad.
    pub pad_inertia: f64,
    /// Pad mass for the radial pivot DOF [kg]; 0 = massless.
    pub pad_mass: f64,
    /// Dynamic viscosity μ [Pa s].
    pub viscosity: f64,
    /// Density ρ [kg/m³].
    pub density: f64,
    /// `None` = laminar; `Some(Re_t)` = turbulence sets in at this nominal Reynolds number.
    pub transition_reynolds: Option<f64>,
    /// Fully turbulent from this nominal Reynolds number (`None`: 1.6 Re_t, see [`crate::flow`]).
    pub turbulent_reynolds: Option<f64>,
    pub cavitation: Cavitation,
    pub grid: Grid,
    /// The thermal model (`None`: isoviscous at `viscosity`). With it, `viscosity` is the
    /// reference: the viscosity at the supply temperature.
    pub thermal: Option<crate::lubricant::ThermalModel>,
}

impl Bearing {
    /// Pivot radius Rpiv = R + Cp + t.
    pub fn pivot_radius(&self) -> f64 {
        self.radius + self.clearance + self.pad_thickness
    }

    /// Flow model of the film at this bearing's Reynolds-number scale.
    pub fn flow_model(&self) -> FlowModel {
        match self.transition_reynolds {
            None => FlowModel::Laminar,
            Some(re_t) => FlowModel::Turbulent {
                re_per_omega_h: self.density * self.radius / self.viscosity,
                transition: re_t,
                turbulent: self.turbulent_reynolds.unwrap_or(crate::flow::TURBULENT_OVER_ONSET * re_t),
            },
        }
    }

    /// Nominal film Reynolds number ρ Ω R Cp / μ at spin speed `omega`.
    pub fn reynolds_number(&self, omega: f64) -> f64 {
        self.density * omega * self.radius * self.clearance / self.viscosity
    }

    /// Sommerfeld number S = μ N L D (R/Cp)² / W, N in rev/s (Cp-based, as every output).
    pub fn sommerfeld(&self, omega: f64, load: f64) -> f64 {
        let n = omega / (2.0 * std::f64::consts::PI);
        self.viscosity * n * self.length * 2.0 * self.radius * (self.radius / self.clearance).powi(2) / load
    }

    /// The load that gives Sommerfeld number `s` at spin speed `omega`.
    pub fn load_for_sommerfeld(&self, omega: f64, s: f64) -> f64 {
        self.sommerfeld(omega, 1.0) / s
    }

    /// True when some pad's pivot gives way (a pivot deflection DOF).
    pub fn has_flexible_pivots(&self) -> bool {
        self.pads.iter().any(|p| p.pivot.is_some())
    }

    /// True when no pad can tilt (fixed-geometry bearing).
    pub fn is_fixed_geometry(&self) -> bool {
        self.pads.iter().all(|p| p.fixed)
    }
}

/// Convert rpm to rad/s.
pub fn rpm_to_rad_s(rpm: f64) -> f64 {
    rpm * std::f64::consts::PI / 30.0
}

/// Convert rad/s to rpm.
pub fn rad_s_to_rpm(omega: f64) -> f64 {
    omega * 30.0 / std::f64::consts::PI
}
