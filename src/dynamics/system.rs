//! One assembly of the system: rotor, bearing model and pad DOFs on the named [`StateLayout`];
//! under a rotor of matrices on several bearings, one bearing model (of its own kind) per bearing
//! node, the first at the journal and every other one at its station's x, y (the layout's
//! [`others`](StateLayout::others)), its film force entering through the rotor's force gains at
//! that station.
//! From it come the right-hand side, its full Jacobian ∂f/∂y (from the pad film matrices), the
//! linear modes matrix (the Jacobian of a linear model at its equilibrium) and the film force's
//! linearisation that an FMU hands to its host.
//!
//! The outputs `o = (Fx, Fy, Fr₁ … Frₙ)` (film force on the journal, each pad's radial film load;
//! the same for every further bearing after the first's) have their Jacobian rows too, so that an integrator can interpolate them between steps with
//! their exact slopes `do/dt = (∂o/∂y) ẏ`.

use nalgebra::DMatrix;

use super::Inputs;
use super::bearing::{BearingDynamics, BearingOutput, PadRates, Row};
use super::layout::{ANGLE, StateLayout};
use super::rotor::RotorModel;
use crate::error::SolveError;
use crate::model::Journal;

/// Rotor, bearing and layout.
pub(crate) struct System {
    pub layout: StateLayout,
    pub rotor: Box<dyn RotorModel>,
    pub bearing: Box<dyn BearingDynamics>,
    /// A bearing element: the journal is the caller's and moves at constant velocity in a step.
    pub prescribed: bool,
    /// A prescribed journal's acceleration over the step under way [m/s²].
    pub journal_acceleration: [f64; 2],
    /// The film thickness below which the solution has left the model's valid range [m].
    pub min_film: f64,
    algebraic: Vec<bool>,
    /// The rotor's response to the journal force along x and y: (row in its index space, gain).
    force_gains: [Vec<(usize, f64)>; 2],
    /// The bearings after the first (in the order of `layout.others`).
    pub others: Vec<OtherBearing>,
}

/// A bearing after the first under a rotor on several bearings.
pub(crate) struct OtherBearing {
    pub bearing: Box<dyn BearingDynamics>,
    /// The film thickness below which the solution has left the model's valid range [m].
    pub min_film: f64,
    /// The rotor's response to this bearing's film force along x and y (at its station).
    force_gains: [Vec<(usize, f64)>; 2],
    /// How errors name it: "the bearing at node 2".
    pub name: String,
}

/// One further bearing's part of an evaluation.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct OtherEvaluation {
    pub bearing: BearingOutput,
    pub radial: Vec<f64>,
    pub flow: crate::equilibrium::BearingFlow,
}

/// Everything one evaluation produces besides the state derivative.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Evaluation {
    pub bearing: BearingOutput,
    /// Each pad's radial film load [N].
    pub radial: Vec<f64>,
    /// Condensed massless rates solved at this state (every bearing's pads, the first's first).
    pub rates: Vec<PadRates>,
    /// Flows and power (filled where they are read: at step ends and for the outputs).
    pub flow: crate::equilibrium::BearingFlow,
    /// The bearings after the first.
    pub others: Vec<OtherEvaluation>,
}

impl System {
    pub fn new(
        layout: StateLayout,
        rotor: Box<dyn RotorModel>,
        bearing: Box<dyn BearingDynamics>,
        prescribed: bool,
        min_film: f64,
    ) -> Self {
        let algebraic = layout.algebraic();
        let gains = |axis| rotor.force_gains(axis).into_iter().map(|g| (g.row, 1.0 / g.inertia)).collect();
        let force_gains = [gains(0), gains(1)];
        System {
            layout,
            rotor,
            bearing,
            prescribed,
            journal_acceleration: [0.0; 2],
            min_film,
            algebraic,
            force_gains,
            others: Vec::new(),
        }
    }

    /// Add the bearing after the first that carries the rotor's `k`-th other bearing station
    /// ([`RotorModel::other_bearings`]), its layout view already in `layout.others[k]`.
    pub fn add_bearing(&mut self, bearing: Box<dyn BearingDynamics>, min_film: f64, name: String) {
        let k = self.others.len();
        let block = self.rotor.other_bearings()[k];
        debug_assert_eq!(self.layout.others[k].journal, self.layout.rotor + block.block - 5);
        let gains = |axis| {
            self.rotor.station_force_gains(block.station, axis).into_iter().map(|g| (g.row, 1.0 / g.inertia)).collect()
        };
        let force_gains = [gains(0), gains(1)];
        self.others.push(OtherBearing { bearing, min_film, force_gains, name });
        self.algebraic = self.layout.algebraic();
    }

    /// Every bearing's pads.
    pub fn all_pads(&self) -> usize {
        self.layout.all_pads().count()
    }

    /// Make the next evaluation independent of earlier ones (every bearing's film warm starts).
    pub fn reset_warm_starts(&mut self) {
        self.bearing.reset_warm_starts();
        for o in &mut self.others {
            o.bearing.reset_warm_starts();
        }
    }

    /// Where bearing `k`'s outputs (Fx, Fy, radial loads) start among the sloped outputs, and
    /// its step-end outputs among those after them.
    pub fn output_offset(&self, k: usize) -> usize {
        if k == 0 {
            0
        } else {
            2 + self.layout.pads.len() + self.layout.others[..k - 1].iter().map(|o| 2 + o.pads.len()).sum::<usize>()
        }
    }

    pub fn len(&self) -> usize {
        self.layout.len()
    }

    /// Rows whose mass-matrix entry is 0.
    pub fn algebraic(&self) -> &[bool] {
        &self.algebraic
    }

    /// Number of outputs with Jacobian rows: Fx, Fy and one radial load per pad, per bearing.
    pub fn outputs_len(&self) -> usize {
        self.output_offset(self.others.len() + 1)
    }

    fn journal(&self, y: &[f64]) -> Journal {
        journal_at(self.layout.journal, y)
    }

    /// The equations of motion: `dy` for the state `y` at time `t`. Condensed massless rates
    /// start from `warm` (the accepted state's) and are returned in the evaluation.
    pub fn rhs(
        &mut self,
        inputs: &Inputs,
        t: f64,
        y: &[f64],
        dy: &mut [f64],
        warm: &[PadRates],
        out: &mut Evaluation,
    ) -> Result<(), SolveError> {
        if y.iter().any(|v| !v.is_finite()) {
            return Err(SolveError::FilmCollapse { detail: "the state is no longer finite (divergence)".into() });
        }
        let (omega, omega_dot) = inputs.speed.at(t);
        let journal = self.journal(y);
        let pads = self.layout.pads.len();
        out.rates.resize(self.all_pads(), PadRates::default());
        let b = self.bearing.evaluate(&self.layout, omega, &journal, y, dy, &warm[..pads], &mut out.rates[..pads])?;
        if !(b.min_film > 0.0) {
            return Err(SolveError::FilmCollapse {
                detail: format!("the film closed (minimum film thickness {:.3e} m)", b.min_film),
            });
        }
        out.bearing = b;
        out.radial.clear();
        out.radial.extend_from_slice(self.bearing.radial_loads());
        out.others.resize(self.others.len(), OtherEvaluation::default());
        for (k, (o, view)) in self.others.iter_mut().zip(&self.layout.others).enumerate() {
            let start = self.layout.pads.len() + self.layout.others[..k].iter().map(|v| v.pads.len()).sum::<usize>();
            let range = start..start + view.pads.len();
            let j = journal_at(view.journal, y);
            let b = o.bearing.evaluate(view, omega, &j, y, dy, &warm[range.clone()], &mut out.rates[range])?;
            if !(b.min_film > 0.0) {
                return Err(SolveError::FilmCollapse {
                    detail: format!("the film of {} closed (minimum film thickness {:.3e} m)", o.name, b.min_film),
                });
            }
            let e = &mut out.others[k];
            e.bearing = b;
            e.radial.clear();
            e.radial.extend_from_slice(o.bearing.radial_loads());
        }
        dy[ANGLE] = omega;
        let (j, r) = (self.layout.journal, self.layout.rotor);
        if self.prescribed {
            dy[j] = y[j + 2];
            dy[j + 1] = y[j + 3];
            dy[j + 2] = self.journal_acceleration[0];
            dy[j + 3] = self.journal_acceleration[1];
            return Ok(());
        }
        let mut force =
            [b.fx + inputs.static_load[0] + inputs.external[0], b.fy + inputs.static_load[1] + inputs.external[1]];
        for h in &inputs.harmonics {
            force[h.axis] += h.at(t);
        }
        let (head, tail) = dy.split_at_mut(r);
        let rotor_len = self.layout.rotor_len;
        self.rotor.equations(
            &y[j..j + 4],
            &y[r..r + rotor_len],
            y[ANGLE],
            (omega, omega_dot),
            force,
            &mut head[j..j + 4],
            &mut tail[..rotor_len],
        );
        // The further bearings' film forces at their stations, through the rotor's gains
        // (its equations are linear in a station force).
        for (o, e) in self.others.iter().zip(&out.others) {
            for (a, f) in [e.bearing.fx, e.bearing.fy].into_iter().enumerate() {
                for &(row, gain) in &o.force_gains[a] {
                    dy[index_of(row, j, r)] += gain * f;
                }
            }
        }
        Ok(())
    }

    /// The Jacobian `jac = ∂f/∂y` and the outputs' rows `out = ∂o/∂y` at `y` (condensed rates
    /// `rates` as [`rhs`](Self::rhs) solved them there).
    pub fn jacobian(
        &mut self,
        inputs: &Inputs,
        t: f64,
        y: &[f64],
        rates: &[PadRates],
        jac: &mut DMatrix<f64>,
        out: &mut DMatrix<f64>,
    ) -> Result<(), SolveError> {
        let (omega, omega_dot) = inputs.speed.at(t);
        jac.fill(0.0);
        out.fill(0.0);
        let journal = self.journal(y);
        let j = self.layout.journal;
        let (rotor, prescribed) = (self.layout.rotor, self.prescribed);
        // Index space of the rotor's partials: 0 = φ, 1..5 = journal, 5.. = rotor states.
        let map = move |i: usize| index_of(i, j, rotor);
        let gains = &self.force_gains;
        let pads = self.layout.pads.len();
        self.bearing.jacobian(&self.layout, omega, &journal, y, &rates[..pads], &mut |row, col, v| match row {
            Row::Force(a) => {
                out[(a, col)] += v;
                if !prescribed {
                    for &(r, gain) in &gains[a] {
                        jac[(map(r), col)] += gain * v;
                    }
                }
            }
            Row::Radial(k) => out[(2 + k.min(pads - 1), col)] += v,
            Row::State(r) => jac[(r, col)] += v,
        })?;
        let mut start = pads;
        for (k, (o, view)) in self.others.iter_mut().zip(&self.layout.others).enumerate() {
            let n_pads = view.pads.len();
            let first = 2 + pads + self.layout.others[..k].iter().map(|v| 2 + v.pads.len()).sum::<usize>();
            let gains = &o.force_gains;
            let j = journal_at(view.journal, y);
            o.bearing.jacobian(view, omega, &j, y, &rates[start..start + n_pads], &mut |row, col, v| match row {
                Row::Force(a) => {
                    out[(first + a, col)] += v;
                    for &(r, gain) in &gains[a] {
                        jac[(map(r), col)] += gain * v;
                    }
                }
                Row::Radial(p) => out[(first + 2 + p.min(n_pads - 1), col)] += v,
                Row::State(r) => jac[(r, col)] += v,
            })?;
            start += n_pads;
        }
        if self.prescribed {
            jac[(j, j + 2)] += 1.0;
            jac[(j + 1, j + 3)] += 1.0;
        } else {
            self.rotor.jacobian(y[ANGLE], (omega, omega_dot), &mut |r, c, v| jac[(map(r), map(c))] += v);
        }
        Ok(())
    }

    /// Complete `ydot` at the algebraic rows (where `f` holds a residual) with the rates' time
    /// derivatives from the differentiated constraints: `ż = −J_zz⁻¹ J_zw ẇ`.
    pub fn algebraic_slopes(&self, jac: &DMatrix<f64>, ydot: &mut [f64]) {
        if !self.layout.has_algebraic() {
            return;
        }
        let z: Vec<usize> = (0..ydot.len()).filter(|&i| self.algebraic[i]).collect();
        let w: Vec<usize> = (0..ydot.len()).filter(|&i| !self.algebraic[i]).collect();
        let jzz = DMatrix::from_fn(z.len(), z.len(), |a, b| jac[(z[a], z[b])]);
        let rhs = nalgebra::DVector::from_fn(z.len(), |a, _| -w.iter().map(|&c| jac[(z[a], c)] * ydot[c]).sum::<f64>());
        match jzz.lu().solve(&rhs) {
            Some(s) => {
                for (a, &i) in z.iter().enumerate() {
                    ydot[i] = s[a];
                }
            }
            None => {
                for &i in &z {
                    ydot[i] = 0.0;
                }
            }
        }
    }

    /// Solve the algebraic rates of `y` from their constraints (the condensed solve, warm
    /// started from their values); returns the film solves spent.
    pub fn make_consistent(&mut self, inputs: &Inputs, t: f64, y: &mut [f64]) -> Result<usize, SolveError> {
        if !self.layout.has_algebraic() {
            return Ok(0);
        }
        let omega = inputs.speed.at(t).0;
        let journal = self.journal(y);
        let mut solves = self.bearing.make_consistent(&self.layout, omega, &journal, y)?;
        for (o, view) in self.others.iter_mut().zip(&self.layout.others) {
            let j = journal_at(view.journal, y);
            solves += o.bearing.make_consistent(view, omega, &j, y)?;
        }
        Ok(solves)
    }

    /// The minimum film thickness over all pads of the first bearing at the state `y` [m], from
    /// the geometry alone.
    pub fn min_film_of(&mut self, omega: f64, y: &[f64]) -> f64 {
        let journal = self.journal(y);
        self.bearing.min_film(&self.layout, omega, &journal, y)
    }

    /// The same for every bearing after the first.
    pub fn other_min_films(&mut self, omega: f64, y: &[f64]) -> Vec<f64> {
        let views = &self.layout.others;
        self.others
            .iter_mut()
            .zip(views)
            .map(|(o, v)| o.bearing.min_film(v, omega, &journal_at(v.journal, y), y))
            .collect()
    }

    /// How far every bearing's film is from the limit at which a run stops [m]: the smallest of
    /// each bearing's minimum film less its limit (the film-collapse event watches all of them).
    pub fn film_margin(&mut self, omega: f64, y: &[f64]) -> f64 {
        let mut margin = self.min_film_of(omega, y) - self.min_film;
        for (o, v) in self.others.iter_mut().zip(&self.layout.others) {
            margin = margin.min(o.bearing.min_film(v, omega, &journal_at(v.journal, y), y) - o.min_film);
        }
        margin
    }

    /// Each pad's flows and power at the state `y` with the condensed rates `rates`.
    pub fn pad_flows(
        &mut self,
        omega: f64,
        y: &[f64],
        rates: &[PadRates],
    ) -> Result<Vec<crate::film::PadFlow>, SolveError> {
        let journal = self.journal(y);
        self.bearing.pad_flows(&self.layout, omega, &journal, y, rates)
    }

    /// The flows and power of the last [`rhs`](Self::rhs) at spin speed `omega`, from what it
    /// solved (no film solve).
    pub fn last_flows(&mut self, omega: f64) -> Result<crate::equilibrium::BearingFlow, SolveError> {
        self.bearing.last_flows(omega)
    }

    /// The same for every bearing after the first.
    pub fn other_last_flows(&mut self, omega: f64) -> Result<Vec<crate::equilibrium::BearingFlow>, SolveError> {
        self.others.iter_mut().map(|o| o.bearing.last_flows(omega)).collect()
    }

    /// `∂(Fx, Fy)/∂(x, y, ẋ, ẏ)` from the outputs' rows with the pad states held and algebraic
    /// rates following their constraints (the linearisation a co-simulation master couples with).
    pub fn force_jacobian(&self, jac: &DMatrix<f64>, out: &DMatrix<f64>) -> [[f64; 4]; 2] {
        let j = self.layout.journal;
        let n = jac.nrows();
        let z: Vec<usize> = (0..n).filter(|&i| self.algebraic[i]).collect();
        let mut result = [[0.0; 4]; 2];
        for (a, row) in result.iter_mut().enumerate() {
            for (c, v) in row.iter_mut().enumerate() {
                *v = out[(a, j + c)];
            }
        }
        if z.is_empty() {
            return result;
        }
        // dF/dw − dF/dz J_zz⁻¹ J_zw for w the journal columns.
        let jzz = DMatrix::from_fn(z.len(), z.len(), |a, b| jac[(z[a], z[b])]);
        let Some(inv) = jzz.try_inverse() else { return result };
        for (a, row) in result.iter_mut().enumerate() {
            for (c, v) in row.iter_mut().enumerate() {
                let mut corr = 0.0;
                for (p, &zp) in z.iter().enumerate() {
                    for (q, &zq) in z.iter().enumerate() {
                        corr += out[(a, zp)] * inv[(p, q)] * jac[(zq, j + c)];
                    }
                }
                *v -= corr;
            }
        }
        result
    }
}

/// A journal's x, y, ẋ, ẏ from the four states from `j` on.
fn journal_at(j: usize, y: &[f64]) -> Journal {
    Journal { x: y[j], y: y[j + 1], vx: y[j + 2], vy: y[j + 3] }
}

/// The state index of entry `i` of a rotor's index space (0 = φ, 1..5 = the journal from
/// `journal` on, 5.. = the rotor's own states from `rotor` on).
fn index_of(i: usize, journal: usize, rotor: usize) -> usize {
    if i == 0 {
        ANGLE
    } else if i < 5 {
        journal + i - 1
    } else {
        rotor + i - 5
    }
}
