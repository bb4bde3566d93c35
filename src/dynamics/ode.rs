//! The simulation's system as an [`Ode`] for the integrators.

use nalgebra::DMatrix;

use super::integrator::Ode;
use super::layout::Massless;
use super::system::{Evaluation, System};
use super::{Inputs, PadRates};
use crate::error::SolveError;

/// The system, the inputs and the rate warm starts, as an [`Ode`] for the integrators. The
/// outputs are (Fx, Fy, Fr₁…Frₙ) with Jacobian rows (per bearing, the first's first), then the
/// [`STEP_END_OUTPUTS`] (max pressure, power loss, inlet, side, outlet and squeeze flow; per
/// bearing) evaluated at step ends only.
pub(super) struct SystemOde<'a> {
    pub(super) system: &'a mut System,
    pub(super) inputs: &'a Inputs,
    pub(super) warm: &'a [PadRates],
    pub(super) eval: Evaluation,
    /// The spin speed of the last `rhs`.
    pub(super) omega: f64,
    /// The wall-clock deadline of the step under way: an evaluation past it fails with
    /// [`SolveError::Deadline`], so that one integrator step (four stages and a Jacobian) cannot
    /// carry a step far past its budget.
    pub(super) deadline: Option<std::time::Instant>,
}

/// Outputs of the integrators' memory without Jacobian rows: max pressure, power loss, inlet,
/// side, outlet and squeeze flow (after Fx, Fy and the pads' radial loads).
pub(super) const STEP_END_OUTPUTS: usize = 6;

/// The step-end outputs from an evaluation's peak pressure and flows.
pub(super) fn step_end_values(max_pressure: f64, f: &crate::equilibrium::BearingFlow) -> [f64; STEP_END_OUTPUTS] {
    [max_pressure, f.power_loss, f.inlet, f.side, f.outlet, f.squeeze]
}

impl<'a> SystemOde<'a> {
    fn check_deadline(&self) -> Result<(), SolveError> {
        match self.deadline {
            Some(d) if std::time::Instant::now() >= d => Err(SolveError::Deadline),
            _ => Ok(()),
        }
    }

    pub(super) fn new(system: &'a mut System, inputs: &'a Inputs, warm: &'a [PadRates]) -> Self {
        SystemOde { system, inputs, warm, eval: Evaluation::default(), omega: 0.0, deadline: None }
    }
}

impl Ode for SystemOde<'_> {
    fn len(&self) -> usize {
        self.system.len()
    }
    fn outputs_len(&self) -> usize {
        self.system.outputs_len() + STEP_END_OUTPUTS * self.system.layout.bearings()
    }
    fn sloped_outputs(&self) -> usize {
        self.system.outputs_len()
    }
    fn algebraic(&self) -> &[bool] {
        self.system.algebraic()
    }
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64], out: &mut [f64]) -> Result<(), SolveError> {
        self.check_deadline()?;
        self.system.rhs(self.inputs, t, y, dy, self.warm, &mut self.eval)?;
        self.omega = self.inputs.speed.at(t).0;
        out[0] = self.eval.bearing.fx;
        out[1] = self.eval.bearing.fy;
        out[2..2 + self.eval.radial.len()].copy_from_slice(&self.eval.radial);
        for (k, e) in self.eval.others.iter().enumerate() {
            let at = self.system.output_offset(k + 1);
            out[at] = e.bearing.fx;
            out[at + 1] = e.bearing.fy;
            out[at + 2..at + 2 + e.radial.len()].copy_from_slice(&e.radial);
        }
        Ok(())
    }
    fn step_end(&mut self, out: &mut [f64]) {
        // A linear model's table point exists (the rhs just used it); a film read cannot fail.
        let flow = self.system.last_flows(self.omega).unwrap_or_default();
        self.eval.flow = flow;
        let k = self.system.outputs_len();
        out[k..k + STEP_END_OUTPUTS].copy_from_slice(&step_end_values(self.eval.bearing.max_pressure, &flow));
        // The bearings after the first, each its six after the first's.
        let flows = self.system.other_last_flows(self.omega).unwrap_or_default();
        for (b, (e, flow)) in self.eval.others.iter_mut().zip(flows).enumerate() {
            e.flow = flow;
            let at = k + (b + 1) * STEP_END_OUTPUTS;
            out[at..at + STEP_END_OUTPUTS].copy_from_slice(&step_end_values(e.bearing.max_pressure, &flow));
        }
    }
    fn jacobian(
        &mut self,
        t: f64,
        y: &[f64],
        jac: &mut DMatrix<f64>,
        out_jac: &mut DMatrix<f64>,
    ) -> Result<(), SolveError> {
        self.check_deadline()?;
        if self.system.layout.massless == Massless::Condensed {
            // The condensed rates at this state.
            let mut dy = vec![0.0; y.len()];
            self.system.rhs(self.inputs, t, y, &mut dy, self.warm, &mut self.eval)?;
        }
        self.eval.rates.resize(self.system.all_pads(), PadRates::default());
        let rows = self.system.outputs_len();
        let mut o = DMatrix::zeros(rows, y.len());
        self.system.jacobian(self.inputs, t, y, &self.eval.rates, jac, &mut o)?;
        out_jac.fill(0.0);
        out_jac.view_mut((0, 0), (rows, y.len())).copy_from(&o);
        Ok(())
    }
    fn algebraic_slopes(&self, jac: &DMatrix<f64>, dy: &mut [f64]) {
        self.system.algebraic_slopes(jac, dy);
    }
    fn make_consistent(&mut self, t: f64, y: &mut [f64]) -> Result<usize, SolveError> {
        self.system.make_consistent(self.inputs, t, y)
    }
    fn margin(&mut self, t: f64, y: &[f64]) -> f64 {
        let omega = self.inputs.speed.at(t).0;
        self.system.film_margin(omega, y)
    }
}
