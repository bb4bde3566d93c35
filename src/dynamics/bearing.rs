//! The bearing as seen by the time integrator, in three models driven by the same states:
//!
//! - [`ModelKind::Nonlinear`]: every evaluation solves the Reynolds equation of every pad with
//!   the current geometry, speed and squeeze velocities;
//! - [`ModelKind::Kc`]: the pad film matrices at the static equilibrium, pad DOFs kept (the KC
//!   model), linear;
//! - [`ModelKind::Synchronous`]: eight coefficients at ω = Ω, pad DOFs condensed away.
//!
//! Pad DOFs with inertia (δ with Ip > 0, ξ with a pad mass) are states with their rates. A
//! massless DOF is an algebraic constraint, M = 0 or Fr = kpiv ξ: its position is a state and
//! its rate is solved from the constraint at every evaluation (Newton on the rate with the
//! film's own damping, ∂M/∂δ̇ = −B_δδ; exact in one step for the linear KC model). A pad whose
//! film is entirely cavitated exerts nothing and constrains nothing: its massless rates are set
//! to zero (it keeps its tilt until the film picks it up again).

use nalgebra::{Matrix2, Vector4};

use crate::film::PadCoefficients;
use serde::{Deserialize, Serialize};

use crate::equilibrium::Equilibrium;
use crate::error::SolveError;
use crate::film::FilmState;
use crate::geometry::Bearing;
use crate::model::{BearingModel, Journal};

/// Which bearing model a simulation uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ModelKind {
    Nonlinear,
    Kc,
    Synchronous,
}

/// Where a pad's states sit in the pad block of the state vector.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct PadSlots {
    pub tilt: Option<usize>,
    pub tilt_rate: Option<usize>,
    pub pivot: Option<usize>,
    pub pivot_rate: Option<usize>,
}

/// State layout of the pads: positions of every pad DOF, rates only for DOFs with inertia.
pub(crate) fn pad_layout(b: &Bearing, kind: ModelKind) -> (Vec<PadSlots>, usize) {
    let mut n = 0;
    let mut next = || {
        n += 1;
        Some(n - 1)
    };
    let slots = b
        .pads
        .iter()
        .map(|p| {
            let mut s = PadSlots::default();
            if kind == ModelKind::Synchronous || p.fixed {
                return s;
            }
            s.tilt = next();
            if b.pad_inertia > 0.0 {
                s.tilt_rate = next();
            }
            if b.pivot_stiffness.is_some() {
                s.pivot = next();
                if b.pad_mass > 0.0 {
                    s.pivot_rate = next();
                }
            }
            s
        })
        .collect();
    (slots, n)
}

/// Bearing output of one evaluation.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct BearingOutput {
    /// Film force on the journal [N].
    pub fx: f64,
    pub fy: f64,
    /// Minimum film thickness [m] (the equilibrium value for the linear models).
    pub min_film: f64,
    /// Maximum pressure [Pa] (the equilibrium value for the linear models).
    pub max_pressure: f64,
}

/// Pad rates of massless DOFs (warm starts of the constraint solve, and outputs).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct PadRates {
    pub tilt_rate: f64,
    pub pivot_rate: f64,
}

/// Pad parameters shared by the nonlinear and KC models.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PadParams {
    inertia: f64,
    mass: f64,
    kpiv: Option<f64>,
}

/// The bearing in one of its three models.
/// `radial` holds each pad's radial film load of the last evaluation [N] (outward, onto the pivot).
pub(crate) enum BearingDynamics {
    Nonlinear {
        model: BearingModel,
        slots: Vec<PadSlots>,
        params: PadParams,
        radial: Vec<f64>,
    },
    Kc {
        eq: Equilibrium,
        slots: Vec<PadSlots>,
        params: PadParams,
        radial: Vec<f64>,
    },
    Synchronous {
        x0: f64,
        y0: f64,
        f0: [f64; 2],
        k: Matrix2<f64>,
        b: Matrix2<f64>,
        min_film: f64,
        max_pressure: f64,
        radial: Vec<f64>,
    },
}

/// The film state of a pad: journal kinematics and the pad's DOF values (δ, δ̇, ξ, ξ̇).
fn film_state(j: &Journal, v: &[f64; 4]) -> FilmState {
    FilmState { x: j.x, y: j.y, vx: j.vx, vy: j.vy, tilt: v[0], tilt_rate: v[1], pivot: v[2], pivot_rate: v[3] }
}

/// Values of one pad's DOFs: (δ, δ̇, ξ, ξ̇).
fn pad_values(s: &PadSlots, y: &[f64], r: &PadRates) -> [f64; 4] {
    let g = |o: Option<usize>, fallback: f64| o.map_or(fallback, |i| y[i]);
    [g(s.tilt, 0.0), g(s.tilt_rate, r.tilt_rate), g(s.pivot, 0.0), g(s.pivot_rate, r.pivot_rate)]
}

impl BearingDynamics {
    pub fn new(kind: ModelKind, model: BearingModel, eq: &Equilibrium) -> Self {
        let b = &model.bearing;
        let params = PadParams { inertia: b.pad_inertia, mass: b.pad_mass, kpiv: b.pivot_stiffness };
        let (slots, _) = pad_layout(b, kind);
        match kind {
            ModelKind::Nonlinear => {
                let radial = vec![0.0; slots.len()];
                BearingDynamics::Nonlinear { model, slots, params, radial }
            }
            ModelKind::Kc => BearingDynamics::Kc { eq: eq.clone(), radial: vec![0.0; slots.len()], slots, params },
            ModelKind::Synchronous => {
                let c = eq.coefficients(&model, &[1.0])[0];
                let f0 = eq.pads.iter().fold([0.0, 0.0], |a, p| [a[0] + p.loads.fx, a[1] + p.loads.fy]);
                BearingDynamics::Synchronous {
                    x0: eq.x,
                    y0: eq.y,
                    f0,
                    k: c.stiffness,
                    b: c.damping,
                    min_film: eq.pads.iter().map(|p| p.loads.min_film).fold(f64::INFINITY, f64::min),
                    max_pressure: eq.pads.iter().map(|p| p.loads.max_pressure).fold(0.0, f64::max),
                    radial: eq.pads.iter().map(|p| p.loads.radial).collect(),
                }
            }
        }
    }

    /// Make the next evaluation independent of earlier ones (film warm starts).
    pub fn reset_warm_starts(&mut self) {
        if let BearingDynamics::Nonlinear { model, .. } = self {
            for f in &mut model.films {
                f.reset_warm_start();
            }
        }
    }

    /// Film force on the journal and the pad-state derivatives `dy` for pad states `y`; the
    /// massless rates in `rates` are solved (and used as warm starts).
    pub fn evaluate(
        &mut self,
        omega: f64,
        j: &Journal,
        y: &[f64],
        dy: &mut [f64],
        rates: &mut [PadRates],
    ) -> Result<BearingOutput, SolveError> {
        match self {
            BearingDynamics::Nonlinear { model, slots, params, radial } => {
                let mut out = BearingOutput { min_film: f64::INFINITY, ..Default::default() };
                let mut cols = [Vector4::zeros(); 2];
                for (k, film) in model.films.iter_mut().enumerate() {
                    let s = &slots[k];
                    let mut rate = rates[k];
                    let massless_tilt = s.tilt.is_some() && s.tilt_rate.is_none();
                    let massless_pivot = s.pivot.is_some() && s.pivot_rate.is_none();
                    let mut loads;
                    let mut iterations = 0;
                    loop {
                        let v = pad_values(s, y, &rate);
                        let st = film_state(j, &v);
                        loads = film.solve(&st, omega)?;
                        if !(massless_tilt || massless_pivot) {
                            break;
                        }
                        if !loads.loaded {
                            // Nothing to constrain: the massless rates are zero (module docs).
                            rate = PadRates::default();
                            let v = pad_values(s, y, &rate);
                            loads = film.solve(&FilmState { tilt_rate: v[1], pivot_rate: v[3], ..st }, omega)?;
                            break;
                        }
                        let kp = params.kpiv.unwrap_or(0.0);
                        let r_tilt = if massless_tilt { loads.moment } else { 0.0 };
                        let r_piv = if massless_pivot { loads.radial - kp * v[2] } else { 0.0 };
                        let scale = loads.fx.hypot(loads.fy).max(film.negligible_load(omega));
                        let small = r_tilt.abs() <= 1e-10 * scale * film.pivot_radius() && r_piv.abs() <= 1e-10 * scale;
                        if small || iterations == 8 {
                            break;
                        }
                        iterations += 1;
                        // ∂M/∂δ̇ = −B_δδ, ∂M/∂ξ̇ = −B_δξ, ∂Fr/∂δ̇ = −B_ξδ, ∂Fr/∂ξ̇ = −B_ξξ.
                        match (massless_tilt, massless_pivot) {
                            (true, false) => {
                                film.damping_columns(&[2], &mut cols[..1]);
                                rate.tilt_rate -= r_tilt / (-cols[0][2]);
                            }
                            (false, true) => {
                                film.damping_columns(&[3], &mut cols[..1]);
                                rate.pivot_rate -= r_piv / (-cols[0][3]);
                            }
                            _ => {
                                film.damping_columns(&[2, 3], &mut cols);
                                let (a, b, c, d) = (-cols[0][2], -cols[1][2], -cols[0][3], -cols[1][3]);
                                let det = a * d - b * c;
                                rate.tilt_rate -= (d * r_tilt - b * r_piv) / det;
                                rate.pivot_rate -= (a * r_piv - c * r_tilt) / det;
                            }
                        }
                    }
                    rates[k] = rate;
                    radial[k] = loads.radial;
                    let v = pad_values(s, y, &rate);
                    write_pad_derivatives(s, params, &v, loads.moment, loads.radial, dy);
                    out.fx += loads.fx;
                    out.fy += loads.fy;
                    out.min_film = out.min_film.min(loads.min_film);
                    out.max_pressure = out.max_pressure.max(loads.max_pressure);
                }
                Ok(out)
            }
            BearingDynamics::Kc { eq, slots, params, radial } => {
                let mut out = BearingOutput { min_film: f64::INFINITY, ..Default::default() };
                for (k, pad) in eq.pads.iter().enumerate() {
                    let s = &slots[k];
                    out.min_film = out.min_film.min(pad.loads.min_film);
                    out.max_pressure = out.max_pressure.max(pad.loads.max_pressure);
                    let mut rate = rates[k];
                    if pad.unloaded {
                        radial[k] = 0.0;
                        rates[k] = PadRates::default();
                        let v = pad_values(s, y, &PadRates::default());
                        write_pad_derivatives(s, params, &v, 0.0, 0.0, dy);
                        continue;
                    }
                    let c = &pad.coefficients;
                    let v0 = pad_values(s, y, &rate);
                    let q = Vector4::new(j.x - eq.x, j.y - eq.y, v0[0] - pad.tilt, v0[2] - pad.pivot);
                    // Massless rates from the linear constraints, exactly.
                    let massless_tilt = s.tilt.is_some() && s.tilt_rate.is_none();
                    let massless_pivot = s.pivot.is_some() && s.pivot_rate.is_none();
                    let kp = params.kpiv.unwrap_or(0.0);
                    let qdot = |r: &PadRates| Vector4::new(j.vx, j.vy, pad_values(s, y, r)[1], pad_values(s, y, r)[3]);
                    let f_at = |r: &PadRates| -> Vector4<f64> {
                        let f0 = Vector4::new(pad.loads.fx, pad.loads.fy, pad.loads.moment, pad.loads.radial);
                        f0 - c.stiffness * q - c.damping * qdot(r)
                    };
                    if massless_tilt || massless_pivot {
                        let f = f_at(&rate);
                        let r_tilt = if massless_tilt { f[2] } else { 0.0 };
                        let r_piv = if massless_pivot { f[3] - kp * v0[2] } else { 0.0 };
                        let bm = &c.damping;
                        match (massless_tilt, massless_pivot) {
                            (true, false) => rate.tilt_rate += r_tilt / bm[(2, 2)],
                            (false, true) => rate.pivot_rate += r_piv / bm[(3, 3)],
                            _ => {
                                let (a, b, cc, d) = (bm[(2, 2)], bm[(2, 3)], bm[(3, 2)], bm[(3, 3)]);
                                let det = a * d - b * cc;
                                rate.tilt_rate += (d * r_tilt - b * r_piv) / det;
                                rate.pivot_rate += (a * r_piv - cc * r_tilt) / det;
                            }
                        }
                    }
                    rates[k] = rate;
                    let f = f_at(&rate);
                    radial[k] = f[3];
                    let v = pad_values(s, y, &rate);
                    write_pad_derivatives(s, params, &v, f[2], f[3], dy);
                    out.fx += f[0];
                    out.fy += f[1];
                }
                Ok(out)
            }
            BearingDynamics::Synchronous { x0, y0, f0, k, b, min_film, max_pressure, .. } => {
                let d = nalgebra::Vector2::new(j.x - *x0, j.y - *y0);
                let v = nalgebra::Vector2::new(j.vx, j.vy);
                let f = nalgebra::Vector2::new(f0[0], f0[1]) - *k * d - *b * v;
                Ok(BearingOutput { fx: f[0], fy: f[1], min_film: *min_film, max_pressure: *max_pressure })
            }
        }
    }
}

impl BearingDynamics {
    /// Each pad's pressure field at the last evaluation (nonlinear model only).
    pub fn pressure_fields(&self) -> Vec<(usize, usize, Vec<f64>)> {
        match self {
            BearingDynamics::Nonlinear { model, .. } => model
                .films
                .iter()
                .map(|f| {
                    let (rows, cols) = f.grid_shape();
                    let mut v = Vec::new();
                    f.pressure_field(&mut v);
                    (rows, cols, v)
                })
                .collect(),
            _ => Vec::new(),
        }
    }

    /// Each pad's radial film load at the last evaluation [N].
    pub fn radial_loads(&self) -> &[f64] {
        match self {
            BearingDynamics::Nonlinear { radial, .. }
            | BearingDynamics::Kc { radial, .. }
            | BearingDynamics::Synchronous { radial, .. } => radial,
        }
    }

    /// `∂(Fx, Fy)/∂(x, y, ẋ, ẏ)` at the given state (see `Simulation::force_jacobian`).
    pub fn force_jacobian(
        &mut self,
        omega: f64,
        j: &Journal,
        y: &[f64],
        rates: &[PadRates],
    ) -> Result<[[f64; 4]; 2], SolveError> {
        let mut jac = [[0.0; 4]; 2];
        let mut add = |c: &PadCoefficients, s: &PadSlots| {
            let p = pad_jacobian(c, &massless(s));
            for (r, row) in jac.iter_mut().enumerate() {
                for (col, v) in row.iter_mut().enumerate() {
                    *v += p[r][col];
                }
            }
        };
        match self {
            BearingDynamics::Nonlinear { model, slots, .. } => {
                for (k, film) in model.films.iter_mut().enumerate() {
                    let v = pad_values(&slots[k], y, &rates[k]);
                    if film.solve(&film_state(j, &v), omega)?.loaded {
                        add(&film.coefficients(), &slots[k]);
                    }
                }
            }
            BearingDynamics::Kc { eq, slots, .. } => {
                for (pad, s) in eq.pads.iter().zip(slots.iter()) {
                    if !pad.unloaded {
                        add(&pad.coefficients, s);
                    }
                }
            }
            BearingDynamics::Synchronous { k, b, .. } => {
                for r in 0..2 {
                    for c in 0..2 {
                        jac[r][c] = -k[(r, c)];
                        jac[r][c + 2] = -b[(r, c)];
                    }
                }
            }
        }
        Ok(jac)
    }
}

/// The pad DOFs (2 = tilt, 3 = pivot) whose rates are constrained rather than states.
fn massless(s: &PadSlots) -> Vec<usize> {
    let mut z = Vec::new();
    if s.tilt.is_some() && s.tilt_rate.is_none() {
        z.push(2);
    }
    if s.pivot.is_some() && s.pivot_rate.is_none() {
        z.push(3);
    }
    z
}

/// One pad's `∂(Fx, Fy)/∂(x, y, ẋ, ẏ)` with the rates `z` solved from their constraints
/// (moment, or radial force minus pivot spring, = 0; the pivot spring does not depend on the
/// journal): `−[K|B]_{j,u} + B_{j,z} B_{z,z}⁻¹ [K|B]_{z,u}`.
fn pad_jacobian(c: &PadCoefficients, z: &[usize]) -> [[f64; 4]; 2] {
    let col = |row: usize, u: usize| if u < 2 { c.stiffness[(row, u)] } else { c.damping[(row, u - 2)] };
    let mut out = [[0.0; 4]; 2];
    for (r, o) in out.iter_mut().enumerate() {
        for (u, v) in o.iter_mut().enumerate() {
            *v = -col(r, u);
        }
    }
    let bzz = match z {
        [] => return out,
        [a] => nalgebra::DMatrix::from_element(1, 1, c.damping[(*a, *a)]),
        _ => nalgebra::DMatrix::from_fn(z.len(), z.len(), |i, k| c.damping[(z[i], z[k])]),
    };
    let Some(inv) = bzz.try_inverse() else { return out };
    for (r, o) in out.iter_mut().enumerate() {
        for (u, v) in o.iter_mut().enumerate() {
            for (i, &zi) in z.iter().enumerate() {
                for (k, &zk) in z.iter().enumerate() {
                    *v += c.damping[(r, zi)] * inv[(i, k)] * col(zk, u);
                }
            }
        }
    }
    out
}

/// Pad-state derivatives from the film moment and radial force.
fn write_pad_derivatives(s: &PadSlots, p: &PadParams, v: &[f64; 4], moment: f64, radial: f64, dy: &mut [f64]) {
    if let Some(i) = s.tilt {
        dy[i] = v[1];
    }
    if let Some(i) = s.tilt_rate {
        dy[i] = moment / p.inertia;
    }
    if let Some(i) = s.pivot {
        dy[i] = v[3];
    }
    if let Some(i) = s.pivot_rate {
        dy[i] = (radial - p.kpiv.unwrap_or(0.0) * v[2]) / p.mass;
    }
}
