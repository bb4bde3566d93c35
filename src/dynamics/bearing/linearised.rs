//! The linear bearing models about the static equilibrium of the current speed: the KC model
//! (pad film matrices, pad DOFs kept; massless rates from their linear constraints, exactly) and
//! the synchronous model (eight coefficients at ω = Ω). Both take their equilibrium and matrices
//! from the [`SpeedTable`].
//!
//! The KC model's minimum film is that of its own displacements (journal, pad tilts and pivot
//! deflections in the exact film-thickness formula). Its maximum pressure, and both for the
//! synchronous model (whose pads are condensed away), are the static equilibrium's at the current
//! speed: a linear model has no pressure field.

use nalgebra::{Matrix4, Vector2, Vector4};

use super::speed_table::SpeedTable;
use super::{
    BearingDynamics, BearingOutput, ModelKind, PadParams, PadRates, Row, add_pad_jacobian, film_state, pad_values,
    write_pad_rows,
};
use crate::dynamics::layout::StateLayout;
use crate::error::SolveError;
use crate::model::Journal;

pub(crate) struct LinearBearing {
    pub kind: ModelKind,
    pub table: SpeedTable,
    pub params: PadParams,
    pub radial: Vec<f64>,
}

impl LinearBearing {
    pub fn new(kind: ModelKind, table: SpeedTable) -> Self {
        let params = PadParams::of(&table.model().bearing);
        let radial = vec![0.0; table.model().films.len()];
        LinearBearing { kind, table, params, radial }
    }

    fn evaluate_linear(
        &mut self,
        layout: &StateLayout,
        omega: f64,
        j: &Journal,
        y: &[f64],
        dy: &mut [f64],
        rates: &mut [PadRates],
    ) -> Result<BearingOutput, SolveError> {
        let LinearBearing { kind, table, params, radial } = self;
        let kind = *kind;
        let (point, model) = table.at(omega)?;
        let films = &model.films;
        let max_pressure = point.pads.iter().map(|p| p.max_pressure).fold(0.0, f64::max);
        if kind == ModelKind::Synchronous {
            let d = Vector2::new(j.x - point.x, j.y - point.y);
            let v = Vector2::new(j.vx, j.vy);
            let f0 = point.pads.iter().fold(Vector2::zeros(), |a, p| a + Vector2::new(p.loads[0], p.loads[1]));
            let f = f0 - point.sync_stiffness * d - point.sync_damping * v;
            for (r, p) in radial.iter_mut().zip(&point.pads) {
                *r = p.loads[3];
            }
            // The pads stay at the equilibrium tilts of this speed (the model has no pad states).
            let min_film = films
                .iter()
                .zip(&point.pads)
                .map(|(film, p)| film.min_film(&film_state(j, &[p.tilt, 0.0, p.pivot, 0.0])))
                .fold(f64::INFINITY, f64::min);
            return Ok(BearingOutput { fx: f[0], fy: f[1], min_film, max_pressure });
        }
        let mut out = BearingOutput { min_film: f64::INFINITY, max_pressure, ..Default::default() };
        for (k, pad) in point.pads.iter().enumerate() {
            let s = &layout.pads[k];
            let mut rate = PadRates::default();
            let v0 = pad_values(s, y, &rate);
            out.min_film = out.min_film.min(films[k].min_film(&film_state(j, &v0)));
            // The pivot's law linearised at the equilibrium deflection, like the film.
            let (f0, k0) = params.pivot_force(k, pad.pivot);
            let pivot_force = |xi: f64| f0 + k0 * (xi - pad.pivot);
            if !pad.loaded {
                radial[k] = 0.0;
                rates[k] = rate;
                write_pad_rows(s, params, &v0, 0.0, 0.0, pivot_force(v0[2]), false, dy);
                continue;
            }
            let q = Vector4::new(j.x - point.x, j.y - point.y, v0[0] - pad.tilt, v0[2] - pad.pivot);
            let force = |r: &PadRates| -> Vector4<f64> {
                let v = pad_values(s, y, r);
                pad.loads - pad.stiffness * q - pad.damping * Vector4::new(j.vx, j.vy, v[1], v[3])
            };
            // Massless rates from the linear constraints, exactly (one Newton step is exact).
            let massless_tilt = s.tilt.is_some() && s.tilt_rate.is_none();
            let massless_pivot = s.pivot.is_some() && s.pivot_rate.is_none();
            if massless_tilt || massless_pivot {
                let f = force(&rate);
                let r_tilt = if massless_tilt { f[2] } else { 0.0 };
                let r_piv = if massless_pivot { f[3] - pivot_force(v0[2]) } else { 0.0 };
                let bm = &pad.damping;
                match (massless_tilt, massless_pivot) {
                    (true, false) => rate.tilt_rate += r_tilt / bm[(2, 2)],
                    (false, true) => rate.pivot_rate += r_piv / bm[(3, 3)],
                    _ => {
                        let (a, b, c, d) = (bm[(2, 2)], bm[(2, 3)], bm[(3, 2)], bm[(3, 3)]);
                        let det = a * d - b * c;
                        rate.tilt_rate += (d * r_tilt - b * r_piv) / det;
                        rate.pivot_rate += (a * r_piv - c * r_tilt) / det;
                    }
                }
            }
            rates[k] = rate;
            let f = force(&rate);
            radial[k] = f[3];
            let v = pad_values(s, y, &rate);
            write_pad_rows(s, params, &v, f[2], f[3], pivot_force(v[2]), true, dy);
            out.fx += f[0];
            out.fy += f[1];
        }
        Ok(out)
    }

    /// The model's Jacobian rows (constant at a given speed).
    fn jacobian_linear(
        &mut self,
        layout: &StateLayout,
        omega: f64,
        add: &mut dyn FnMut(Row, usize, f64),
    ) -> Result<(), SolveError> {
        let params = &self.params;
        let kind = self.kind;
        let (point, _) = self.table.at(omega)?;
        if kind == ModelKind::Synchronous {
            let j = layout.journal;
            for r in 0..2 {
                for c in 0..2 {
                    add(Row::Force(r), j + c, -point.sync_stiffness[(r, c)]);
                    add(Row::Force(r), j + 2 + c, -point.sync_damping[(r, c)]);
                }
            }
            return Ok(());
        }
        let zero = Matrix4::zeros();
        for (k, pad) in point.pads.iter().enumerate() {
            let (kk, bb) = if pad.loaded { (&pad.stiffness, &pad.damping) } else { (&zero, &zero) };
            let k0 = params.pivot_force(k, pad.pivot).1;
            add_pad_jacobian(layout, k, &layout.pads[k], params, kk, bb, k0, pad.loaded, &mut *add);
        }
        Ok(())
    }
}

impl BearingDynamics for LinearBearing {
    fn evaluate(
        &mut self,
        layout: &StateLayout,
        omega: f64,
        j: &Journal,
        y: &[f64],
        dy: &mut [f64],
        _warm: &[PadRates],
        rates: &mut [PadRates],
    ) -> Result<BearingOutput, SolveError> {
        self.evaluate_linear(layout, omega, j, y, dy, rates)
    }

    fn jacobian(
        &mut self,
        layout: &StateLayout,
        omega: f64,
        _j: &Journal,
        _y: &[f64],
        _rates: &[PadRates],
        add: &mut dyn FnMut(Row, usize, f64),
    ) -> Result<(), SolveError> {
        self.jacobian_linear(layout, omega, add)
    }

    /// The KC model's from its own displacements; the synchronous model's pads at the
    /// equilibrium tilts of the speed.
    fn min_film(&mut self, layout: &StateLayout, omega: f64, j: &Journal, y: &[f64]) -> f64 {
        let none = PadRates::default();
        let kind = self.kind;
        match self.table.at(omega) {
            Ok((point, model)) if kind == ModelKind::Synchronous => {
                super::min_film_of(&model.films, j, &mut |k| [point.pads[k].tilt, 0.0, point.pads[k].pivot, 0.0])
            }
            Ok((_, model)) => super::min_film_of(&model.films, j, &mut |k| pad_values(&layout.pads[k], y, &none)),
            Err(_) => f64::NAN,
        }
    }

    /// A linear model has no film of its own: the flows of the equilibrium at `omega`.
    fn pad_flows(
        &mut self,
        _layout: &StateLayout,
        omega: f64,
        _j: &Journal,
        _y: &[f64],
        _rates: &[PadRates],
    ) -> Result<Vec<crate::film::PadFlow>, SolveError> {
        Ok(self.table.at(omega)?.0.pads.iter().map(|p| p.flow).collect())
    }

    fn last_flows(&mut self, omega: f64) -> Result<crate::equilibrium::BearingFlow, SolveError> {
        use crate::equilibrium::BearingFlow;
        Ok(self.table.at(omega)?.0.pads.iter().fold(BearingFlow::default(), |a, p| a.plus(&p.flow)))
    }

    fn geometry(&self) -> &crate::geometry::Bearing {
        &self.table.model().bearing
    }

    fn radial_loads(&self) -> &[f64] {
        &self.radial
    }
}
