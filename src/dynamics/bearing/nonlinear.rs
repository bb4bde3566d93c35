//! The nonlinear bearing: every evaluation solves the Reynolds equation of every pad.
//!
//! Massless DOFs in the condensed layout are solved from their constraints (M = 0, Fr = F_pivot(ξ))
//! by Newton on the rates with the film's own damping columns (∂M/∂δ̇ = −B_δδ). While the
//! cavitated set holds the film is linear in the rates, so one Newton step is exact and the
//! second solve only confirms it; the iteration fails with an error, not a silent value, if it
//! does not converge. In the algebraic layout each evaluation is one solve per pad: the rates are
//! states and the constraints are residual rows. A pad whose film is entirely cavitated exerts
//! nothing and constrains nothing: its massless rates are zero (it keeps its tilt until the film
//! picks it up again).

use nalgebra::Vector4;

use super::{
    BearingDynamics, BearingOutput, PadParams, PadRates, Row, add_pad_jacobian, film_state, pad_values, write_pad_rows,
};
use crate::dynamics::layout::StateLayout;
use crate::error::SolveError;
use crate::film::{PadFilm, PadLoads};
use crate::model::{BearingModel, Journal};

/// Newton iterations a condensed constraint may take before the evaluation fails.
const MAX_RATE_ITERATIONS: usize = 12;

/// The smallest pad force, as a fraction of the film's natural force, that the constraint's
/// residual is measured against (see `solve_condensed`).
const CONVERGENCE_FLOOR: f64 = 1e-6;

pub(crate) struct NonlinearBearing {
    pub model: BearingModel,
    pub params: PadParams,
    /// Each pad's radial film load at the last evaluation [N] (outward, onto the pivot).
    pub radial: Vec<f64>,
}

impl NonlinearBearing {
    pub fn new(model: BearingModel) -> Self {
        let params = PadParams::of(&model.bearing);
        let radial = vec![0.0; model.films.len()];
        NonlinearBearing { model, params, radial }
    }
}

impl BearingDynamics for NonlinearBearing {
    fn reset_warm_starts(&mut self) {
        for f in &mut self.model.films {
            f.reset_warm_start();
        }
    }

    fn evaluate(
        &mut self,
        layout: &StateLayout,
        omega: f64,
        j: &Journal,
        y: &[f64],
        dy: &mut [f64],
        warm: &[PadRates],
        rates: &mut [PadRates],
    ) -> Result<BearingOutput, SolveError> {
        let mut out = BearingOutput { min_film: f64::INFINITY, ..Default::default() };
        let params = &self.params;
        for (k, film) in self.model.films.iter_mut().enumerate() {
            let s = &layout.pads[k];
            let (rate, loads) = solve_condensed(film, s, params, k, j, y, warm[k], omega, MAX_RATE_ITERATIONS)?;
            rates[k] = rate;
            self.radial[k] = loads.radial;
            let v = pad_values(s, y, &rate);
            let fp = params.pivot_force(k, v[2]).0;
            write_pad_rows(s, params, &v, loads.moment, loads.radial, fp, loads.loaded, dy);
            out.fx += loads.fx;
            out.fy += loads.fy;
            out.min_film = out.min_film.min(loads.min_film);
            out.max_pressure = out.max_pressure.max(loads.max_pressure);
        }
        Ok(out)
    }

    /// Solve the algebraic rates of `y` from their constraints (as the condensed layout does at
    /// every evaluation), warm started from their values.
    fn make_consistent(
        &mut self,
        layout: &StateLayout,
        omega: f64,
        j: &Journal,
        y: &mut [f64],
    ) -> Result<usize, SolveError> {
        let mut solves = 0;
        for (k, film) in self.model.films.iter_mut().enumerate() {
            let s = layout.pads[k];
            let Some((condensed, warm)) = super::algebraic_as_condensed(&s, y) else { continue };
            let (rate, _) = solve_condensed(film, &condensed, &self.params, k, j, y, warm, omega, MAX_RATE_ITERATIONS)?;
            solves += 1;
            super::write_algebraic_rates(&s, &rate, y);
        }
        Ok(solves)
    }

    /// The bearing's Jacobian rows at `y`, from every pad's film matrices at its state.
    fn jacobian(
        &mut self,
        layout: &StateLayout,
        omega: f64,
        j: &Journal,
        y: &[f64],
        rates: &[PadRates],
        add: &mut dyn FnMut(Row, usize, f64),
    ) -> Result<(), SolveError> {
        for (k, film) in self.model.films.iter_mut().enumerate() {
            let s = &layout.pads[k];
            let v = pad_values(s, y, &rates[k]);
            let loads = film.solve(&film_state(j, &v), omega)?;
            let c = if loads.loaded { Some(film.coefficients()) } else { None };
            let zero = nalgebra::Matrix4::zeros();
            let (kk, bb) = c.as_ref().map_or((&zero, &zero), |c| (&c.stiffness, &c.damping));
            let kp = self.params.pivot_force(k, v[2]).1;
            add_pad_jacobian(layout, k, s, &self.params, kk, bb, kp, loads.loaded, &mut *add);
        }
        Ok(())
    }

    fn pressure_fields(&self) -> Vec<(usize, usize, Vec<f64>)> {
        self.model
            .films
            .iter()
            .map(|f| {
                let (rows, cols) = f.grid_shape();
                let mut v = Vec::new();
                f.pressure_field(&mut v);
                (rows, cols, v)
            })
            .collect()
    }

    fn min_film(&mut self, layout: &StateLayout, _omega: f64, j: &Journal, y: &[f64]) -> f64 {
        let none = PadRates::default();
        super::min_film_of(&self.model.films, j, &mut |k| pad_values(&layout.pads[k], y, &none))
    }

    fn pad_flows(
        &mut self,
        layout: &StateLayout,
        omega: f64,
        j: &Journal,
        y: &[f64],
        rates: &[PadRates],
    ) -> Result<Vec<crate::film::PadFlow>, SolveError> {
        self.model
            .films
            .iter_mut()
            .zip(&layout.pads)
            .zip(rates)
            .map(|((film, s), r)| {
                // On the film itself: what it keeps (the cavitated set as a warm start) is
                // forgotten at the start of every step (`Simulation::step`), so reading
                // flows never changes the run that follows (the FMU = simulate tests).
                film.solve(&film_state(j, &pad_values(s, y, r)), omega)?;
                Ok(film.flow())
            })
            .collect()
    }

    /// The films hold the last evaluation's solution: no solve.
    fn last_flows(&mut self, _omega: f64) -> Result<crate::equilibrium::BearingFlow, SolveError> {
        use crate::equilibrium::BearingFlow;
        Ok(self.model.films.iter().map(|f| f.flow()).fold(BearingFlow::default(), |a, p| a.plus(&p)))
    }

    fn geometry(&self) -> &crate::geometry::Bearing {
        &self.model.bearing
    }

    fn radial_loads(&self) -> &[f64] {
        &self.radial
    }
}

/// Solve one pad's film, with its condensed massless rates (if any) solved from their
/// constraints. Returns the rates used and the loads.
///
/// The rates are a function of the state alone, whatever the warm start `warm` (which only saves
/// work): zero when the pad is unloaded at zero rates (module docs); otherwise the root of the
/// constraints on the loaded branch, found by Newton from the warm start (or from zero) and
/// stopped at the unloading boundary if an iterate leaves the loaded branch (there the pad's
/// pressure vanishes and its moment with it, so the constraint holds and the rate is
/// continuous in the state). More than `max_iterations` Newton steps is an error.
pub(super) fn solve_condensed(
    film: &mut PadFilm,
    s: &crate::dynamics::layout::PadSlots,
    params: &PadParams,
    pad: usize,
    j: &Journal,
    y: &[f64],
    warm: PadRates,
    omega: f64,
    max_iterations: usize,
) -> Result<(PadRates, PadLoads), SolveError> {
    let massless_tilt = s.tilt.is_some() && s.tilt_rate.is_none();
    let massless_pivot = s.pivot.is_some() && s.pivot_rate.is_none();
    let solve_at = |film: &mut PadFilm, rate: &PadRates| {
        let v = pad_values(s, y, rate);
        film.solve(&film_state(j, &v), omega)
    };
    if !(massless_tilt || massless_pivot) {
        return Ok((PadRates::default(), solve_at(film, &PadRates::default())?));
    }
    // The pivot deflection is a state: its force is fixed while the rates are solved.
    let fp = params.pivot_force(pad, pad_values(s, y, &PadRates::default())[2]).0;
    let residual = |film: &PadFilm, l: &PadLoads, _rate: &PadRates| {
        let r_tilt = if massless_tilt { l.moment } else { 0.0 };
        let r_piv = if massless_pivot { l.radial - fp } else { 0.0 };
        // Relative to the pad's force, with a floor for a pad that carries next to nothing: 1e-6
        // of the film's natural force. Below it the residual is round-off of the pressure
        // integral (a pad at 1e-8 of its natural force left −4e-17 N m after 12 steps, 1e-16 of
        // the integrand), and the rate it leaves is at most 1e-16 of the natural force's
        // squeeze velocity: nothing any output shows.
        let scale = l.fx.hypot(l.fy).max(CONVERGENCE_FLOOR * film.natural_force(omega));
        let converged = r_tilt.abs() <= 1e-10 * scale * film.pivot_radius() && r_piv.abs() <= 1e-10 * scale;
        (r_tilt, r_piv, converged)
    };
    // Start from the warm start if the pad is loaded there; else from zero rates.
    let mut rate = warm;
    let mut loads = solve_at(film, &rate)?;
    if !loads.loaded && rate != PadRates::default() {
        rate = PadRates::default();
        loads = solve_at(film, &rate)?;
    }
    if !loads.loaded {
        return Ok((rate, loads));
    }
    // The last iterate on the loaded branch.
    let mut inside = (rate, loads);
    let mut cols = [Vector4::zeros(); 2];
    let mut iterations = 0;
    loop {
        let (r_tilt, r_piv, converged) = residual(film, &loads, &rate);
        if converged {
            return Ok((rate, loads));
        }
        if iterations == max_iterations {
            return Err(SolveError::NoConvergence {
                what: format!(
                    "the massless rate of the pad at {:.1} deg (moment residual {:.3e} N m, pivot residual {:.3e} N)",
                    film.pad().pivot_angle.to_degrees(),
                    r_tilt,
                    r_piv
                ),
                iterations,
                residual: r_tilt.abs().max(r_piv.abs()),
            });
        }
        iterations += 1;
        // ∂M/∂δ̇ = −B_δδ, ∂M/∂ξ̇ = −B_δξ, ∂Fr/∂δ̇ = −B_ξδ, ∂Fr/∂ξ̇ = −B_ξξ.
        let mut next = rate;
        match (massless_tilt, massless_pivot) {
            (true, false) => {
                film.damping_columns(&[2], &mut cols[..1]);
                next.tilt_rate -= r_tilt / (-cols[0][2]);
            }
            (false, true) => {
                film.damping_columns(&[3], &mut cols[..1]);
                next.pivot_rate -= r_piv / (-cols[0][3]);
            }
            _ => {
                film.damping_columns(&[2, 3], &mut cols);
                let (a, b, c, d) = (-cols[0][2], -cols[1][2], -cols[0][3], -cols[1][3]);
                let det = a * d - b * c;
                next.tilt_rate -= (d * r_tilt - b * r_piv) / det;
                next.pivot_rate -= (a * r_piv - c * r_tilt) / det;
            }
        }
        // While the cavitated set holds the film is linear in the rates: the Newton step is exact
        // and needs no second solve.
        let shift = [next.tilt_rate - rate.tilt_rate, next.pivot_rate - rate.pivot_rate];
        if let Some(l) = film.shift_rates(shift) {
            rate = next;
            loads = l;
            inside = (rate, loads);
            continue;
        }
        let next_loads = solve_at(film, &next)?;
        if next_loads.loaded {
            rate = next;
            loads = next_loads;
            inside = (rate, loads);
            continue;
        }
        // Past the unloading boundary: search along the Newton step for the rate where the pad
        // just unloads, on its radial load Fr (> 0 loaded, 0 beyond): a secant from the loaded
        // side, safeguarded by bisection, until Fr is negligible.
        let (start, step) = (
            inside.0,
            PadRates {
                tilt_rate: next.tilt_rate - inside.0.tilt_rate,
                pivot_rate: next.pivot_rate - inside.0.pivot_rate,
            },
        );
        let at = |t: f64| PadRates {
            tilt_rate: start.tilt_rate + t * step.tilt_rate,
            pivot_rate: start.pivot_rate + t * step.pivot_rate,
        };
        let negligible = film.negligible_load(omega);
        let (mut lo, mut hi) = (0.0, 1.0);
        let (mut t_prev, mut fr_prev) = (0.0, inside.1.radial);
        let mut trial = 0.5;
        for _ in 0..40 {
            let l = solve_at(film, &at(trial))?;
            if l.loaded {
                lo = trial;
                inside = (at(trial), l);
                if l.radial <= negligible {
                    break;
                }
                // Secant through the last two loaded points towards Fr = 0.
                let slope = (l.radial - fr_prev) / (trial - t_prev);
                let guess = if slope < 0.0 { trial - l.radial / slope } else { f64::NAN };
                t_prev = trial;
                fr_prev = l.radial;
                trial = if guess > lo && guess < hi { guess } else { 0.5 * (lo + hi) };
            } else {
                hi = trial;
                trial = 0.5 * (lo + hi);
            }
            if hi - lo <= 1e-9 {
                break;
            }
        }
        return Ok(inside);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::layout::PadSlots;

    /// The loaded bottom pad of the five-pad example with the journal moving: its massless tilt
    /// rate is a function of the state, whatever the warm start, and a budget too small for the
    /// constraint is an error, never a silently accepted rate.
    #[test]
    fn condensed_rates_do_not_depend_on_the_warm_start_and_fail_loudly() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/five-pad-lbp.json");
        let b = crate::config::load_file(std::path::Path::new(path)).unwrap().1;
        let params = PadParams::of(&b);
        let omega = 7000.0 * std::f64::consts::PI / 30.0;
        let mut film = PadFilm::new(&b, 0);
        let slots = PadSlots { tilt: Some(0), ..Default::default() };
        let y = [1.03e-3];
        let j = Journal { x: 65e-6, y: 1e-6, vx: 2e-3, vy: -1e-3 };
        let (a, la) = solve_condensed(&mut film, &slots, &params, 0, &j, &y, PadRates::default(), omega, 12).unwrap();
        assert!(la.loaded && la.moment.abs() < 1e-9 * la.fx.hypot(la.fy));
        for warm in [0.05, -0.05, 1e-6] {
            let w = PadRates { tilt_rate: warm, pivot_rate: 0.0 };
            let (r, _) = solve_condensed(&mut film, &slots, &params, 0, &j, &y, w, omega, 12).unwrap();
            assert!((r.tilt_rate - a.tilt_rate).abs() <= 1e-9 * a.tilt_rate.abs(), "{r:?} vs {a:?}");
        }
        let e = solve_condensed(&mut film, &slots, &params, 0, &j, &y, PadRates::default(), omega, 0).unwrap_err();
        assert!(matches!(e, SolveError::NoConvergence { .. }) && e.to_string().contains("massless rate"), "{e}");
    }
}
