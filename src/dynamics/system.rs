//! One assembly of the system: rotor, bearing model and pad DOFs on the named [`StateLayout`].
//! From it come the right-hand side, its full Jacobian ∂f/∂y (from the pad film matrices), the
//! linear modes matrix (the Jacobian of a linear model at its equilibrium) and the film force's
//! linearisation that an FMU hands to its host.
//!
//! The outputs `o = (Fx, Fy, Fr₁ … Frₙ)` (film force on the journal, each pad's radial film load)
//! have their Jacobian rows too, so that an integrator can interpolate them between steps with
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
}

/// Everything one evaluation produces besides the state derivative.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Evaluation {
    pub bearing: BearingOutput,
    /// Each pad's radial film load [N].
    pub radial: Vec<f64>,
    /// Condensed massless rates solved at this state.
    pub rates: Vec<PadRates>,
    /// Flows and power (filled where they are read: at step ends and for the outputs).
    pub flow: crate::equilibrium::BearingFlow,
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
        System { layout, rotor, bearing, prescribed, journal_acceleration: [0.0; 2], min_film, algebraic, force_gains }
    }

    pub fn len(&self) -> usize {
        self.layout.len()
    }

    /// Rows whose mass-matrix entry is 0.
    pub fn algebraic(&self) -> &[bool] {
        &self.algebraic
    }

    /// Number of outputs with Jacobian rows: Fx, Fy and one radial load per pad.
    pub fn outputs_len(&self) -> usize {
        2 + self.layout.pads.len()
    }

    fn journal(&self, y: &[f64]) -> Journal {
        let j = self.layout.journal;
        Journal { x: y[j], y: y[j + 1], vx: y[j + 2], vy: y[j + 3] }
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
        out.rates.resize(self.layout.pads.len(), PadRates::default());
        let b = self.bearing.evaluate(&self.layout, omega, &journal, y, dy, warm, &mut out.rates)?;
        if !(b.min_film > 0.0) {
            return Err(SolveError::FilmCollapse {
                detail: format!("the film closed (minimum film thickness {:.3e} m)", b.min_film),
            });
        }
        out.bearing = b;
        out.radial.clear();
        out.radial.extend_from_slice(self.bearing.radial_loads());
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
        let map = move |i: usize| {
            if i == 0 {
                ANGLE
            } else if i < 5 {
                j + i - 1
            } else {
                rotor + i - 5
            }
        };
        let gains = &self.force_gains;
        let pads = self.layout.pads.len();
        self.bearing.jacobian(&self.layout, omega, &journal, y, rates, &mut |row, col, v| match row {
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
        self.bearing.make_consistent(&self.layout, omega, &journal, y)
    }

    /// The minimum film thickness over all pads at the state `y` [m], from the geometry alone.
    pub fn min_film_of(&mut self, omega: f64, y: &[f64]) -> f64 {
        let journal = self.journal(y);
        self.bearing.min_film(&self.layout, omega, &journal, y)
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
