//! The linear models' equilibria and matrices over speed.
//!
//! A run-up moves the static equilibrium and changes every film matrix; a linear model that keeps
//! those of its start speed is unfair to compare with the nonlinear one. The table holds the
//! equilibrium (journal, pad tilts and pivot deflections, pad loads), the pad film matrices and
//! the synchronous coefficients at the speeds `Ω₀ · 1.01^k` (k any integer; Ω₀ the start speed,
//! so the start is exact), computed when a simulation first reaches them, and interpolates them
//! linearly in Ω. A point k is always solved by continuation from the point next to it towards
//! k = 0, so its value depends on k only, not on the order points were reached: a restored
//! simulation sees the same table. The spacing of 1 % keeps the interpolation error of smooth
//! coefficients near (1 %)² / 8 ≈ 1e-5 of their curvature.

use std::collections::BTreeMap;

use nalgebra::{Matrix2, Matrix4, Vector4};

use crate::equilibrium::{Equilibrium, OperatingPoint, Settings, equilibrium_from};
use crate::error::SolveError;
use crate::model::BearingModel;

/// Ratio of neighbouring speeds in the table.
pub const SPACING: f64 = 1.01;

/// One pad at a table speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PadPoint {
    pub tilt: f64,
    pub pivot: f64,
    /// (Fx, Fy, M, Fr) at the equilibrium.
    pub loads: Vector4<f64>,
    pub stiffness: Matrix4<f64>,
    pub damping: Matrix4<f64>,
    /// The pad carries load (its film is not cavitated everywhere).
    pub loaded: bool,
    pub max_pressure: f64,
    /// Flows and power at the equilibrium.
    pub flow: crate::film::PadFlow,
}

/// The equilibrium and matrices at one speed.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct SpeedPoint {
    pub omega: f64,
    pub x: f64,
    pub y: f64,
    pub pads: Vec<PadPoint>,
    /// Synchronous coefficients (pads condensed at ω = Ω).
    pub sync_stiffness: Matrix2<f64>,
    pub sync_damping: Matrix2<f64>,
}

impl SpeedPoint {
    fn of(model: &BearingModel, eq: &Equilibrium) -> Self {
        let c = eq.coefficients(model, &[1.0])[0];
        SpeedPoint {
            omega: eq.omega,
            x: eq.x,
            y: eq.y,
            pads: eq
                .pads
                .iter()
                .map(|p| PadPoint {
                    tilt: p.tilt,
                    pivot: p.pivot,
                    loads: Vector4::new(p.loads.fx, p.loads.fy, p.loads.moment, p.loads.radial),
                    stiffness: p.coefficients.stiffness,
                    damping: p.coefficients.damping,
                    loaded: p.dynamic(),
                    max_pressure: p.loads.max_pressure,
                    flow: p.flow,
                })
                .collect(),
            sync_stiffness: c.stiffness,
            sync_damping: c.damping,
        }
    }

    /// `(1 − w) a + w b`, pad by pad (a pad counts as loaded if either end is).
    fn blend(a: &SpeedPoint, b: &SpeedPoint, w: f64) -> SpeedPoint {
        let mix = |u: f64, v: f64| u + w * (v - u);
        SpeedPoint {
            omega: mix(a.omega, b.omega),
            x: mix(a.x, b.x),
            y: mix(a.y, b.y),
            pads: a
                .pads
                .iter()
                .zip(&b.pads)
                .map(|(p, q)| PadPoint {
                    tilt: mix(p.tilt, q.tilt),
                    pivot: mix(p.pivot, q.pivot),
                    loads: p.loads + (q.loads - p.loads) * w,
                    stiffness: p.stiffness + (q.stiffness - p.stiffness) * w,
                    damping: p.damping + (q.damping - p.damping) * w,
                    loaded: p.loaded || q.loaded,
                    max_pressure: mix(p.max_pressure, q.max_pressure),
                    flow: crate::film::PadFlow::blend(&p.flow, &q.flow, w),
                })
                .collect(),
            sync_stiffness: a.sync_stiffness + (b.sync_stiffness - a.sync_stiffness) * w,
            sync_damping: a.sync_damping + (b.sync_damping - a.sync_damping) * w,
        }
    }
}

/// Equilibria and matrices over speed, filled on demand.
pub(crate) struct SpeedTable {
    model: BearingModel,
    load: [f64; 2],
    omega0: f64,
    points: BTreeMap<i64, SpeedPoint>,
    /// The last interpolated point (most calls ask for the same speed again).
    last: Option<SpeedPoint>,
}

impl SpeedTable {
    /// A table whose point 0 is the simulation's starting equilibrium.
    pub fn new(model: BearingModel, eq: &Equilibrium) -> Self {
        let mut points = BTreeMap::new();
        points.insert(0, SpeedPoint::of(&model, eq));
        SpeedTable { model, load: eq.load, omega0: eq.omega, points, last: None }
    }

    /// The bearing model the table solves with (geometry for film thickness).
    pub fn model(&self) -> &BearingModel {
        &self.model
    }

    fn grid_speed(&self, k: i64) -> f64 {
        self.omega0 * SPACING.powi(k as i32)
    }

    /// Point k, solving it (and the points between it and 0) if needed.
    fn point(&mut self, k: i64) -> Result<&SpeedPoint, SolveError> {
        if !self.points.contains_key(&k) {
            let toward = if k > 0 { k - 1 } else { k + 1 };
            self.point(toward)?;
            let start = self.equilibrium_at(toward)?;
            let op = OperatingPoint { omega: self.grid_speed(k), load: self.load };
            let eq = match equilibrium_from(&mut self.model, &op, Some(&start), Settings::default()) {
                Ok(eq) => eq,
                // A cold start at the films' (frozen) viscosity field.
                Err(_) => crate::equilibrium::mechanical_equilibrium(&mut self.model, &op)?,
            };
            let p = SpeedPoint::of(&self.model, &eq);
            self.points.insert(k, p);
        }
        Ok(&self.points[&k])
    }

    /// The stored point k as a starting equilibrium for continuation.
    fn equilibrium_at(&self, k: i64) -> Result<Equilibrium, SolveError> {
        let p = &self.points[&k];
        let mut pads = Vec::with_capacity(p.pads.len());
        for q in &p.pads {
            pads.push(crate::equilibrium::PadEquilibrium {
                tilt: q.tilt,
                pivot: q.pivot,
                loads: Default::default(),
                coefficients: crate::film::PadCoefficients { stiffness: q.stiffness, damping: q.damping },
                unloaded: !q.loaded,
                flow: Default::default(),
                thermal: None,
            });
        }
        Ok(Equilibrium { omega: p.omega, load: self.load, x: p.x, y: p.y, pads, iterations: 0, thermal_iterations: 0 })
    }

    /// The equilibrium and matrices at spin speed `omega`, interpolated, with the bearing
    /// model (for its film geometry).
    pub fn at(&mut self, omega: f64) -> Result<(&SpeedPoint, &BearingModel), SolveError> {
        if self.last.as_ref().is_some_and(|p| p.omega == omega) {
            return Ok((self.last.as_ref().expect("checked"), &self.model));
        }
        if !(omega > 0.0 && omega.is_finite()) {
            return Err(SolveError::FilmCollapse {
                detail: format!("the linear model has no equilibrium at a speed of {omega} rad/s"),
            });
        }
        let position = (omega / self.omega0).ln() / SPACING.ln();
        let k = position.floor() as i64;
        let point = if omega == self.grid_speed(k) {
            self.point(k)?.clone()
        } else {
            let (lo, hi) = (self.grid_speed(k), self.grid_speed(k + 1));
            let w = (omega - lo) / (hi - lo);
            self.point(k)?;
            self.point(k + 1)?;
            let mut p = SpeedPoint::blend(&self.points[&k], &self.points[&(k + 1)], w);
            p.omega = omega;
            p
        };
        self.last = Some(point);
        Ok((self.last.as_ref().expect("just set"), &self.model))
    }
}
