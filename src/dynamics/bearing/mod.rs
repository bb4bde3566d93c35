//! The bearing as seen by the time integrator ([`BearingDynamics`], one file per model), in four
//! models driven by the same states:
//!
//! - [`ModelKind::Nonlinear`] ([`nonlinear`]): every evaluation solves the Reynolds equation of
//!   every pad with the current geometry, speed and squeeze velocities;
//! - [`ModelKind::Kc`] ([`linearised`]): the pad film matrices at the static equilibrium, pad DOFs
//!   kept (the KC model), linear about the equilibrium of the current speed;
//! - [`ModelKind::Synchronous`]: eight coefficients at ω = Ω, pad DOFs condensed away;
//! - [`ModelKind::Tabulated`] ([`tabulated`]): the nonlinear model with every pad's film loads
//!   interpolated in a table built once from exact solves (hard real time).
//!
//! The linear models follow the speed: their equilibria and matrices come from a table over
//! speed ([`speed_table`]), interpolated, so that a run-up sees the coefficients of the speed it
//! has reached.
//!
//! Every model gives the film force, each pad's state derivatives (or constraint residuals, see
//! [`crate::dynamics::layout`]) and the partial derivatives of both with respect to the state,
//! from the pad film matrices: one routine, [`add_pad_jacobian`], turns a pad's K and B into
//! rows of the system Jacobian for every layout.

pub(crate) mod linearised;
pub(crate) mod nonlinear;
pub(crate) mod speed_table;
pub(crate) mod tabulated;

use nalgebra::Matrix4;
use serde::{Deserialize, Serialize};

use super::layout::{PadSlots, StateLayout};
use crate::error::SolveError;
use crate::model::Journal;

/// Which bearing model a simulation uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ModelKind {
    Nonlinear,
    Kc,
    Synchronous,
    Tabulated,
}

impl ModelKind {
    /// Every model, in the order users meet them.
    pub const ALL: [ModelKind; 4] = [ModelKind::Nonlinear, ModelKind::Kc, ModelKind::Synchronous, ModelKind::Tabulated];

    /// The name a model goes by in files, flags and keyword arguments (serde's too).
    pub fn name(self) -> &'static str {
        match self {
            ModelKind::Nonlinear => "nonlinear",
            ModelKind::Kc => "kc",
            ModelKind::Synchronous => "synchronous",
            ModelKind::Tabulated => "tabulated",
        }
    }

    /// The model of a [`name`](Self::name).
    pub fn from_name(name: &str) -> Option<ModelKind> {
        ModelKind::ALL.into_iter().find(|k| k.name() == name)
    }

    /// "\"nonlinear\", \"kc\", \"synchronous\" or \"tabulated\"": the allowed names, for errors.
    pub fn allowed_names() -> String {
        let quoted: Vec<String> = ModelKind::ALL.iter().map(|k| format!("\"{}\"", k.name())).collect();
        let (last, rest) = quoted.split_last().expect("models");
        format!("{} or {last}", rest.join(", "))
    }
}

/// Bearing output of one evaluation.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct BearingOutput {
    /// Film force on the journal [N].
    pub fx: f64,
    pub fy: f64,
    /// Minimum film thickness [m] (the KC model's from its own displacements).
    pub min_film: f64,
    /// Maximum pressure [Pa] (the equilibrium value of the current speed for the linear models).
    pub max_pressure: f64,
}

/// Rates of massless DOFs solved from their constraints (condensed layout): warm starts of the
/// constraint solve, and outputs.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct PadRates {
    pub tilt_rate: f64,
    pub pivot_rate: f64,
}

/// A massless pad's algebraic constraint is regularised by a pivot damping of this fraction of
/// the bearing's nominal squeeze damping: `M − ε B_nom δ̇ = 0` instead of `M = 0`. It keeps the
/// residual continuous (and its Jacobian regular) when a pad's film cavitates entirely, where
/// `M ≡ 0` leaves the rate undetermined: the rate then decays to zero, as the condensed form
/// sets it. Its effect on a loaded pad is of the order of ε B_nom / B_δδ, below 1e-4.
pub(crate) const PIVOT_REGULARISATION: f64 = 1e-6;

/// Pad parameters shared by the nonlinear and KC models.
#[derive(Debug, Clone)]
pub(crate) struct PadParams {
    pub inertia: f64,
    pub mass: f64,
    /// Each pad's pivot law (None: rigid).
    pub pivots: Vec<Option<crate::pivot::Pivot>>,
    /// Damping scales [N m s, N s/m] that make the algebraic rows (moment, pivot force) rates.
    pub tilt_scale: f64,
    pub pivot_scale: f64,
}

impl PadParams {
    /// Pad `pad`'s pivot force at deflection ξ and its tangent stiffness (0, 0 when rigid).
    pub fn pivot_force(&self, pad: usize, xi: f64) -> (f64, f64) {
        self.pivots[pad].map_or((0.0, 0.0), |law| law.force(xi))
    }

    pub fn of(b: &crate::geometry::Bearing) -> Self {
        // The squeeze damping of a film of the bearing's size: μ L R³ / Cp³ (per metre of radial
        // motion), times Rpiv² for a tilt.
        let scale = b.viscosity * b.length * b.radius.powi(3) / b.clearance.powi(3);
        let rpiv = b.pivot_radius();
        PadParams {
            inertia: b.pad_inertia,
            mass: b.pad_mass,
            pivots: b.pads.iter().map(|g| g.pivot).collect(),
            tilt_scale: scale * rpiv * rpiv,
            pivot_scale: scale,
        }
    }
}

/// One pad's DOF values (δ, δ̇, ξ, ξ̇) from the state, with the condensed rates `r` where the rate
/// is not a state.
pub(crate) fn pad_values(s: &PadSlots, y: &[f64], r: &PadRates) -> [f64; 4] {
    let g = |o: Option<usize>, fallback: f64| o.map_or(fallback, |i| y[i]);
    [g(s.tilt, 0.0), g(s.tilt_rate, r.tilt_rate), g(s.pivot, 0.0), g(s.pivot_rate, r.pivot_rate)]
}

/// The film state of a pad from the journal and its DOF values.
pub(crate) fn film_state(j: &Journal, v: &[f64; 4]) -> crate::film::FilmState {
    crate::film::FilmState {
        x: j.x,
        y: j.y,
        vx: j.vx,
        vy: j.vy,
        tilt: v[0],
        tilt_rate: v[1],
        pivot: v[2],
        pivot_rate: v[3],
    }
}

/// A pad whose massless rates are states with algebraic rows (the algebraic layout), seen with
/// those rates condensed, and their values in `y` as the warm start: what `make_consistent`
/// solves. None for a pad without algebraic rates.
pub(crate) fn algebraic_as_condensed(s: &PadSlots, y: &[f64]) -> Option<(PadSlots, PadRates)> {
    if !(s.tilt_algebraic || s.pivot_algebraic) {
        return None;
    }
    let condensed = PadSlots {
        tilt_rate: if s.tilt_algebraic { None } else { s.tilt_rate },
        pivot_rate: if s.pivot_algebraic { None } else { s.pivot_rate },
        ..*s
    };
    let warm =
        PadRates { tilt_rate: s.tilt_rate.map_or(0.0, |i| y[i]), pivot_rate: s.pivot_rate.map_or(0.0, |i| y[i]) };
    Some((condensed, warm))
}

/// Write the solved algebraic rates `rate` of pad slots `s` into `y`.
pub(crate) fn write_algebraic_rates(s: &PadSlots, rate: &PadRates, y: &mut [f64]) {
    if let (true, Some(i)) = (s.tilt_algebraic, s.tilt_rate) {
        y[i] = rate.tilt_rate;
    }
    if let (true, Some(i)) = (s.pivot_algebraic, s.pivot_rate) {
        y[i] = rate.pivot_rate;
    }
}

/// Massless DOFs whose rates are condensed (2 = tilt, 3 = pivot, in q = (x, y, δ, ξ)).
fn condensed_dofs(s: &PadSlots) -> ([usize; 2], usize) {
    let mut z = [0; 2];
    let mut n = 0;
    if s.tilt.is_some() && s.tilt_rate.is_none() {
        z[n] = 2;
        n += 1;
    }
    if s.pivot.is_some() && s.pivot_rate.is_none() {
        z[n] = 3;
        n += 1;
    }
    (z, n)
}

/// Write one pad's derivatives (or residuals) into `dy` from its DOF values `v`, its film
/// moment and radial force, and its pivot's force at v's deflection; `loaded` false: the film
/// exerts nothing and constrains nothing.
#[allow(clippy::too_many_arguments)]
pub(crate) fn write_pad_rows(
    s: &PadSlots,
    p: &PadParams,
    v: &[f64; 4],
    moment: f64,
    radial: f64,
    pivot_force: f64,
    loaded: bool,
    dy: &mut [f64],
) {
    if let Some(i) = s.tilt {
        dy[i] = v[1];
    }
    let eps = PIVOT_REGULARISATION;
    let (moment, radial) = if loaded { (moment, radial) } else { (0.0, 0.0) };
    if let Some(i) = s.tilt_rate {
        dy[i] = if s.tilt_algebraic { moment / p.tilt_scale - eps * v[1] } else { moment / p.inertia };
    }
    if let Some(i) = s.pivot {
        dy[i] = v[3];
    }
    if let Some(i) = s.pivot_rate {
        dy[i] = if s.pivot_algebraic {
            (radial - pivot_force) / p.pivot_scale - eps * v[3]
        } else {
            (radial - pivot_force) / p.mass
        };
    }
}

/// Where a Jacobian entry goes: a row of the film force on the journal (0 = x, 1 = y), of a
/// pad's radial film load, or of the state vector.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Row {
    Force(usize),
    Radial(usize),
    State(usize),
}

/// Add one pad's contribution to the system Jacobian from its film matrices K, B (at the state
/// of the evaluation; zero for an unloaded pad): the film force rows, and the pad's own rows,
/// with condensed massless rates eliminated through their constraints:
/// `dz/dw = −(∂C/∂z)⁻¹ ∂C/∂w`, `C = (M, Fr − F_pivot(ξ))`, with the pivot's tangent stiffness
/// `kp` at the evaluation.
#[allow(clippy::too_many_arguments)]
pub(crate) fn add_pad_jacobian(
    layout: &StateLayout,
    pad: usize,
    s: &PadSlots,
    p: &PadParams,
    k: &Matrix4<f64>,
    b: &Matrix4<f64>,
    kp: f64,
    loaded: bool,
    mut add: impl FnMut(Row, usize, f64),
) {
    let j = layout.journal;
    // Local DOFs l = x, y, δ, ξ, ẋ, ẏ, δ̇, ξ̇ and their columns in y (None: not a state).
    let cols: [Option<usize>; 8] =
        [Some(j), Some(j + 1), s.tilt, s.pivot, Some(j + 2), Some(j + 3), s.tilt_rate, s.pivot_rate];
    // ∂F_a/∂l for the loads F = (Fx, Fy, M, Fr − F_pivot(ξ)).
    let partial = |a: usize, l: usize| {
        let v = if l < 4 { -k[(a, l)] } else { -b[(a, l - 4)] };
        if a == 3 && l == 3 { v - kp } else { v }
    };
    // Condensed rates: their sensitivities dz/dl.
    let (z, nz) = condensed_dofs(s);
    let mut dz = [[0.0; 8]; 2];
    if loaded && nz > 0 {
        let cz = |a: usize, c: usize| partial(z[a], 4 + z[c]);
        let inv = if nz == 1 {
            let d = cz(0, 0);
            if d == 0.0 { None } else { Some([[1.0 / d, 0.0], [0.0, 0.0]]) }
        } else {
            let (a11, a12, a21, a22) = (cz(0, 0), cz(0, 1), cz(1, 0), cz(1, 1));
            let det = a11 * a22 - a12 * a21;
            (det != 0.0).then(|| [[a22 / det, -a12 / det], [-a21 / det, a11 / det]])
        };
        if let Some(inv) = inv {
            for l in 0..8 {
                if cols[l].is_none() {
                    continue;
                }
                for (r, row) in dz.iter_mut().enumerate().take(nz) {
                    row[l] = -(0..nz).map(|c| inv[r][c] * partial(z[c], l)).sum::<f64>();
                }
            }
        }
    }
    // The effective partial of load a with the condensed rates following their constraints.
    let effective = |a: usize, l: usize| {
        let mut v = partial(a, l);
        for c in 0..nz {
            v += partial(a, 4 + z[c]) * dz[c][l];
        }
        v
    };
    let condensed_row = |dof: usize| (0..nz).find(|&c| z[c] == dof);
    for (l, col) in cols.iter().enumerate() {
        let Some(c) = *col else { continue };
        if loaded {
            for a in 0..2 {
                add(Row::Force(a), c, effective(a, l));
            }
            add(Row::Radial(pad), c, effective(3, l) + if l == 3 { kp } else { 0.0 });
        }
        // δ' = δ̇ and ξ' = ξ̇: a state rate, or the condensed rate's sensitivity.
        for (pos, dof) in [(s.tilt, 2), (s.pivot, 3)] {
            let Some(row) = pos else { continue };
            match condensed_row(dof) {
                Some(cz) => add(Row::State(row), c, dz[cz][l]),
                None if Some(c) == cols[4 + dof] => add(Row::State(row), c, 1.0),
                None => {}
            }
        }
        // Rate rows: inertia (M / I, (Fr − kξ) / m) or algebraic residuals.
        for (rate, dof, algebraic, scale, mass) in [
            (s.tilt_rate, 2, s.tilt_algebraic, p.tilt_scale, p.inertia),
            (s.pivot_rate, 3, s.pivot_algebraic, p.pivot_scale, p.mass),
        ] {
            let Some(row) = rate else { continue };
            if algebraic {
                if loaded {
                    add(Row::State(row), c, partial(dof, l) / scale);
                } else if dof == 3 && l == 3 {
                    add(Row::State(row), c, -kp / scale);
                }
                if c == row {
                    add(Row::State(row), c, -PIVOT_REGULARISATION);
                }
            } else if loaded {
                add(Row::State(row), c, effective(dof, l) / mass);
            } else if dof == 3 && l == 3 {
                // An unloaded pad's pivot still has its spring.
                add(Row::State(row), c, -kp / mass);
            }
        }
    }
}

/// The minimum film thickness over `films` [m] with pad `k`'s DOF values `dofs(k)`, from the
/// geometry alone.
pub(crate) fn min_film_of(films: &[crate::film::PadFilm], j: &Journal, dofs: &mut dyn FnMut(usize) -> [f64; 4]) -> f64 {
    films.iter().enumerate().map(|(k, f)| f.min_film(&film_state(j, &dofs(k)))).fold(f64::INFINITY, f64::min)
}

/// A bearing model as the time integrator sees it. Each model is one file implementing it
/// ([`nonlinear`], [`linearised`] for the KC and synchronous models, [`tabulated`]); a new model
/// is another such file and a [`ModelKind`].
pub(crate) trait BearingDynamics: Send + Sync {
    /// Film force on the journal, and the pad rows of `dy` for the state `y` (full state vector)
    /// at spin speed `omega`. Condensed massless rates are solved from the warm start `warm`
    /// into `rates`.
    fn evaluate(
        &mut self,
        layout: &StateLayout,
        omega: f64,
        j: &Journal,
        y: &[f64],
        dy: &mut [f64],
        warm: &[PadRates],
        rates: &mut [PadRates],
    ) -> Result<BearingOutput, SolveError>;

    /// The bearing's rows of the system Jacobian at the state `y` (condensed rates `rates` as
    /// [`evaluate`](Self::evaluate) solved them there).
    fn jacobian(
        &mut self,
        layout: &StateLayout,
        omega: f64,
        j: &Journal,
        y: &[f64],
        rates: &[PadRates],
        add: &mut dyn FnMut(Row, usize, f64),
    ) -> Result<(), SolveError>;

    /// The minimum film thickness over all pads at the state `y` [m], from the geometry alone.
    fn min_film(&mut self, layout: &StateLayout, omega: f64, j: &Journal, y: &[f64]) -> f64;

    /// Each pad's flows and power at the state `y` with the condensed rates `rates`.
    fn pad_flows(
        &mut self,
        layout: &StateLayout,
        omega: f64,
        j: &Journal,
        y: &[f64],
        rates: &[PadRates],
    ) -> Result<Vec<crate::film::PadFlow>, SolveError>;

    /// The bearing's flows and power at the last evaluation (no solve).
    fn last_flows(&mut self, omega: f64) -> Result<crate::equilibrium::BearingFlow, SolveError>;

    /// Solve the algebraic rates in `y` from their constraints; returns the film solves spent.
    fn make_consistent(
        &mut self,
        _layout: &StateLayout,
        _omega: f64,
        _j: &Journal,
        _y: &mut [f64],
    ) -> Result<usize, SolveError> {
        Ok(0)
    }

    /// Make the next evaluation independent of earlier ones (film warm starts).
    fn reset_warm_starts(&mut self) {}

    /// Each pad's pressure field at the last evaluation (a model with films of its own).
    fn pressure_fields(&self) -> Vec<(usize, usize, Vec<f64>)> {
        Vec::new()
    }

    /// The bearing's geometry and lubricant.
    fn geometry(&self) -> &crate::geometry::Bearing;

    /// Each pad's radial film load at the last evaluation [N].
    fn radial_loads(&self) -> &[f64];

    /// The tabulated model's report (None for the other models).
    fn tabulation_report(&self) -> Option<tabulated::TabulationReport> {
        None
    }
}
