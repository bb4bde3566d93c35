//! Model Exchange: the simulation's continuous state handed to a host's integrator (an FMU's
//! `fmi2GetDerivatives`, CVode) instead of being integrated here.
//!
//! The host sees a state vector of fixed length and order, whatever the model kind and the
//! parameters (a rigid pivot, the synchronous model without pad states):
//! `x = [φ | journal x, y, ẋ, ẏ | rotor states | tilt of every pad | pivot of every pad]`.
//! Entries that are no state of this simulation's layout (a fixed pad's tilt, a rigid pivot's
//! deflection, every pad entry of the synchronous model) are held: their derivative is 0 and
//! the value a host hands back for them is not taken (its difference-quotient Jacobian perturbs
//! every entry). Massless pad rates are condensed, as in [`step`]: solved inside every
//! evaluation from the pad constraints, always from a zero warm start, so that the derivatives
//! are a function of the time and state alone. Warm started from the last evaluation's (a
//! difference-quotient trial, a rejected step) they were not: an unloaded pad's constraint
//! search stops where the pad unloads, near its start, and CVode at rtol 1e-8 missed the
//! co-simulation orbit by 5 % of its size (at 1e-10 it met it).
//!
//! The derivatives come from the same system assembly as [`step`] ([`System::rhs`]), the
//! Jacobian from [`System::jacobian`], and the event indicator is the film-limit margin that
//! ends a run in [`step`].
//!
//! [`step`]: Simulation::step
//! [`System::rhs`]: super::system::System::rhs
//! [`System::jacobian`]: super::system::System::jacobian

use nalgebra::DMatrix;

use super::system::Evaluation;
use super::{Massless, PadRates, Simulation};
use crate::error::{InputError, SolveError};

/// Where one entry of the host's state vector lives.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Entry {
    /// Index in the layout's state vector.
    Layout(usize),
    /// Held: the pad's tilt (`false`) or pivot (`true`) of pad `k`, no state of this layout.
    Held { pad: usize, pivot: bool },
}

impl Simulation {
    /// True when the host can integrate this simulation's state ([`continuous_states`]): a
    /// rotor with its journal (not a bearing element, whose journal is the caller's input),
    /// massless pads condensed (no pad inertia, mass or algebraic rates: their rates have no
    /// entry in the fixed state vector). Otherwise the reason.
    ///
    /// [`continuous_states`]: Self::continuous_states
    pub fn check_model_exchange(&self) -> Result<(), String> {
        if self.system.prescribed {
            return Err("a bearing element's journal is its caller's input, not a state".into());
        }
        if !self.system.others.is_empty() {
            return Err(
                "a rotor on several bearings is integrated in the core only (not by a host) in this version".into()
            );
        }
        if self.system.layout.massless != Massless::Condensed {
            return Err("massless pad rates must be condensed (massless = condensed)".into());
        }
        if self.system.layout.pads.iter().any(|s| s.tilt_rate.is_some() || s.pivot_rate.is_some()) {
            return Err("pads with inertia or mass have rate states; only massless pads are supported".into());
        }
        Ok(())
    }

    fn entries(&self) -> Vec<Entry> {
        let l = &self.system.layout;
        let mut e: Vec<Entry> = (0..l.pad_block()).map(Entry::Layout).collect();
        for pivot in [false, true] {
            for (k, s) in l.pads.iter().enumerate() {
                let slot = if pivot { s.pivot } else { s.tilt };
                e.push(slot.map_or(Entry::Held { pad: k, pivot }, Entry::Layout));
            }
        }
        e
    }

    /// Length of the host's state vector: 5 + rotor states + 2 per pad.
    pub fn continuous_len(&self) -> usize {
        self.system.layout.pad_block() + 2 * self.state.pads.len()
    }

    /// The names of the state vector's entries, as the state fields are written
    /// (`angle`, `journal[0]`, `disk[1]`, `pads[2].tilt`, `pads[0].pivot`).
    pub fn continuous_names(&self) -> Vec<String> {
        let l = &self.system.layout;
        let mut names = vec!["angle".to_string()];
        names.extend((0..4).map(|i| format!("journal[{i}]")));
        let field = match self.system.rotor.saved_as() {
            super::rotor::SavedAs::Disk => "disk",
            super::rotor::SavedAs::Rotor => "rotor",
        };
        names.extend((0..l.rotor_len).map(|i| format!("{field}[{i}]")));
        for what in ["tilt", "pivot"] {
            names.extend((0..l.pads.len()).map(|k| format!("pads[{k}].{what}")));
        }
        names
    }

    /// Nominal sizes of the entries: the integrator's error scales over its tolerance
    /// (positions Cp, velocities Cp Ω_max, tilts Cp / R_piv, the angle 1 rad).
    pub fn continuous_nominals(&self) -> Vec<f64> {
        let rtol = self.settings.tolerances.rtol;
        let b = self.system.bearing.geometry();
        let tilt = b.clearance / b.pivot_radius();
        self.entries()
            .iter()
            .map(|e| match *e {
                Entry::Layout(i) => self.scale[i] / rtol,
                Entry::Held { pivot: false, .. } => tilt,
                Entry::Held { pivot: true, .. } => b.clearance,
            })
            .collect()
    }

    /// The current state as the host's vector.
    pub fn continuous_states(&mut self) -> Vec<f64> {
        self.pack();
        self.entries()
            .iter()
            .map(|e| match *e {
                Entry::Layout(i) => self.y[i],
                Entry::Held { pad, pivot: false } => self.state.pads[pad].tilt,
                Entry::Held { pad, pivot: true } => self.state.pads[pad].pivot,
            })
            .collect()
    }

    /// Take the host's time and state vector `x` (nothing is evaluated: [`derivatives`] does).
    /// Refused, changing nothing, for a time that is not finite and >= 0, a vector of another
    /// length or a value that is not finite. Held entries keep the value held.
    ///
    /// [`derivatives`]: Self::continuous_derivatives
    pub fn set_continuous(&mut self, time: f64, x: &[f64]) -> Result<(), InputError> {
        if !(time.is_finite() && time >= 0.0) {
            return Err(InputError::new("time", time, "a finite time >= 0 s"));
        }
        let names = self.continuous_names();
        if x.len() != names.len() {
            return Err(InputError::new(
                "continuous states",
                format!("{} values", x.len()),
                format!("{} values", names.len()),
            ));
        }
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            return Err(InputError::new(names[i].clone(), x[i], "a finite number"));
        }
        // A held entry keeps its value whatever the host hands back: its integrator perturbs
        // every entry for its difference-quotient Jacobian, and a held entry's derivative is 0
        // whatever its value, so the perturbation changes nothing.
        let entries = self.entries();
        self.pack();
        for (i, e) in entries.iter().enumerate() {
            if let Entry::Layout(j) = *e {
                self.y[j] = x[i];
            }
        }
        let (y, rates) = (self.y.clone(), self.rates.clone());
        self.unpack(&y, &rates);
        self.state.time = time;
        // The integrator memory belongs to another trajectory now.
        self.state.lookahead = None;
        Ok(())
    }

    /// Set the time alone (the state vector kept).
    pub fn set_continuous_time(&mut self, time: f64) -> Result<(), InputError> {
        let x = self.continuous_states();
        self.set_continuous(time, &x)
    }

    /// `dx/dt` at the current time and state, from the system assembly of [`step`]
    /// (condensed massless rates solved from a zero warm start, see the module docs, and kept as
    /// the state's pad rates). The outputs become this state's.
    ///
    /// [`step`]: Self::step
    pub fn continuous_derivatives(&mut self) -> Result<Vec<f64>, SolveError> {
        self.pack();
        let t = self.state.time;
        let y = self.y.clone();
        let mut dy = vec![0.0; y.len()];
        let mut eval = Evaluation::default();
        let warm = vec![PadRates::default(); self.rates.len()];
        self.system.rhs(&self.inputs, t, &y, &mut dy, &warm, &mut eval)?;
        self.evaluations += 1;
        eval.flow = self.system.last_flows(self.inputs.speed.at(t).0)?;
        self.rates = eval.rates.clone();
        let rates = self.rates.clone();
        self.unpack(&y, &rates);
        self.last = eval;
        Ok(self.entries().iter().map(|e| if let Entry::Layout(i) = *e { dy[i] } else { 0.0 }).collect())
    }

    /// [`continuous_derivatives`](Self::continuous_derivatives) without changing anything: the
    /// massless rates, outputs and state stay as they were (a co-simulation instance's getter
    /// must not change the steps that follow).
    pub fn peek_continuous_derivatives(&mut self) -> Result<Vec<f64>, SolveError> {
        let kept = (self.rates.clone(), self.last.clone(), self.state.clone(), self.evaluations);
        let d = self.continuous_derivatives();
        (self.rates, self.last, self.state, self.evaluations) = kept;
        d
    }

    /// `∂(dx/dt)/∂x` at the current state, in the order of the host's vector (held entries:
    /// zero rows and columns), from the pad film matrices with the massless rates condensed.
    pub fn continuous_jacobian(&mut self) -> Result<DMatrix<f64>, SolveError> {
        let jac = self.jacobian()?;
        self.jacobians += 1;
        let entries = self.entries();
        let n = entries.len();
        Ok(DMatrix::from_fn(n, n, |a, b| match (entries[a], entries[b]) {
            (Entry::Layout(i), Entry::Layout(j)) => jac[(i, j)],
            _ => 0.0,
        }))
    }

    /// The event indicator of the film limit [m]: the minimum film thickness at the current
    /// state (from the geometry alone, no film solve) less the limit at which [`step`] stops.
    /// It falls through zero where a run must end.
    ///
    /// [`step`]: Self::step
    pub fn film_limit_margin(&mut self) -> f64 {
        self.pack();
        let omega = self.inputs.speed.at(self.state.time).0;
        let y = self.y.clone();
        self.system.film_margin(omega, &y)
    }
}
