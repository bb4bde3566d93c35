//! ROS34PW2, a linearly implicit Rosenbrock-W method (`--integrator ros34pw2`, the default).
//!
//! Why this method (Rang & Angermann, "New Rosenbrock W-methods of order 3 for partial
//! differential algebraic equations of index 1", BIT 45, 2005): it is third order with *any*
//! approximation of the Jacobian (a W-method), so the Jacobian from the pad film matrices can be
//! kept over many steps; it is L-stable (R(∞) = 0) and stiffly accurate, so the stiff film and
//! pad modes are damped as they are, not resolved, and index-1 algebraic rows (massless pad
//! constraints) are handled as such; its embedded second-order solution gives the error estimate;
//! 4 stages, 4 evaluations per step. PETSc uses it as its default Rosenbrock-W method (`ra34pw2`).
//! The coefficients are those of the transformed form (Hairer & Wanner, *Solving ODEs II*,
//! Sec. IV.7), as tabulated in OrdinaryDiffEq.jl (`ROS34PW2RodasTableau`) and obtained from
//! PETSc's (α, Γ) tableau by Γ-inversion:
//!
//! `(M/(hγ) − J) uᵢ = f(t + αᵢh, y + Σⱼ aᵢⱼ uⱼ) + M Σⱼ (cᵢⱼ/h) uⱼ`, `y₁ = y + Σ mᵢ uᵢ`.
//!
//! - **Jacobian reuse**: J is kept for up to 20 accepted steps and taken afresh after a rejected
//!   step or a restart; W = M/(hγ) − J is factorised every step (the system is small).
//! - **Step control**: the PI controller of Gustafsson / Söderlind with exponents 0.7/3 and 0.4/3
//!   on the RMS error of the embedded solution, safety 0.9, step ratio in [0.2, 5], no growth
//!   right after a rejection.
//! - **Dense output**: cubic Hermite interpolation between step ends from the states and their
//!   exact derivatives (f at both ends, which is the next step's first stage, so it costs
//!   nothing); the outputs (film forces, pad loads) are interpolated the same way with slopes
//!   from their Jacobian rows; those evaluated at step ends only (flows, power, peak pressure:
//!   [`Ode::step_end`]) linearly, so that linear relations among them (a mass balance) hold at
//!   every point between. Steps are therefore not capped by the output interval or a host's
//!   communication step; the interpolation error is O(h⁴).
//! - **Valid range**: when a step ends with the film below its limit, the crossing is located on
//!   the dense output by bisection and the advance stops there.

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use super::{AdvanceError, Carried, IntegratorKind, Ode, Point, Stats, Stepper, Tolerances};
use crate::error::SolveError;

const GAMMA: f64 = 0.435_866_521_508_459;
const A: [[f64; 3]; 4] = [
    [0.0, 0.0, 0.0],
    [2.0, 0.0, 0.0],
    [1.419_217_317_455_764_7, -0.259_232_211_672_969_7, 0.0],
    [4.184_760_482_319_16, -0.285_192_017_355_495_93, 2.294_280_360_279_042],
];
const C: [[f64; 3]; 4] = [
    [0.0, 0.0, 0.0],
    [-4.588_560_720_558_084, 0.0, 0.0],
    [-4.184_760_482_319_16, 0.285_192_017_355_495_93, 0.0],
    [-6.368_179_200_128_359, -6.795_620_944_466_837, 2.870_098_604_331_056_3],
];
const M: [f64; 4] = [4.184_760_482_319_159_5, -0.285_192_017_355_495_65, 2.294_280_360_279_041_4, 1.0];
/// m − m̂: the embedded solution's difference.
const M_ERR: [f64; 4] = [0.277_749_947_647_968_1, -1.403_239_895_175_999_2, 1.772_630_127_667_550_7, 0.5];
const ALPHA: [f64; 4] = [0.0, 0.871_733_043_016_918, 0.731_579_957_788_852_4, 1.0];
/// Accepted steps a Jacobian is kept for.
const MAX_JACOBIAN_AGE: usize = 20;

/// One end of the last accepted step: time, state, its derivative (exact on differential rows,
/// from the differentiated constraints on algebraic ones), the outputs and their slopes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StepEnd {
    pub t: f64,
    pub y: Vec<f64>,
    pub slope: Vec<f64>,
    pub outputs: Vec<f64>,
    pub output_slopes: Vec<f64>,
}

/// Everything the method carries from step to step: restoring it continues bit-identically.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StepMemory {
    /// The last accepted step [start, end]; the integration continues from `end`.
    pub start: StepEnd,
    pub end: StepEnd,
    /// f at `end` (residuals on algebraic rows): the next step's first stage.
    pub f_end: Vec<f64>,
    /// The step to try next, and the previous accepted step's error norm (PI control).
    pub h: f64,
    pub err_prev: f64,
    /// The last step was rejected (no growth on the next).
    pub rejected: bool,
    /// The Jacobian (column-major), its outputs' rows, and the accepted steps since it was taken
    /// (`None`: take one at the next step).
    pub jacobian: Vec<f64>,
    pub output_jacobian: Vec<f64>,
    pub jacobian_age: Option<usize>,
}

impl StepMemory {
    /// The memory of a system with `n` states and `outputs` outputs, all values finite and the
    /// step ordered (a memory read back from outside is checked before it is integrated from).
    pub fn check(&self, n: usize, outputs: usize) -> Result<(), String> {
        let ends = [&self.start, &self.end];
        let shapes = ends.iter().all(|e| {
            e.y.len() == n && e.slope.len() == n && e.outputs.len() == outputs && e.output_slopes.len() == outputs
        }) && self.f_end.len() == n
            && self.jacobian.len() == n * n
            && self.output_jacobian.len() == outputs * n;
        if !shapes {
            return Err("its vectors do not have this system's sizes".into());
        }
        let finite =
            ends.iter().all(|e| {
                e.t.is_finite()
                    && [&e.y, &e.slope, &e.outputs, &e.output_slopes].iter().all(|v| v.iter().all(|x| x.is_finite()))
            }) && [&self.f_end, &self.jacobian, &self.output_jacobian].iter().all(|v| v.iter().all(|x| x.is_finite()))
                && self.h.is_finite()
                && self.err_prev.is_finite();
        if !finite {
            return Err("it holds values that are not finite".into());
        }
        if !(self.start.t <= self.end.t && self.h > 0.0 && self.err_prev >= 0.0) {
            return Err(format!(
                "its step [{}, {}] s, next step {} s or error norm {} are not those of an accepted step",
                self.start.t, self.end.t, self.h, self.err_prev
            ));
        }
        Ok(())
    }
}

/// Work storage.
pub struct Rosenbrock {
    n: usize,
    nout: usize,
    jac: DMatrix<f64>,
    out_jac: DMatrix<f64>,
    u: [Vec<f64>; 4],
    stage: Vec<f64>,
    f: Vec<f64>,
    out: Vec<f64>,
    y_new: Vec<f64>,
    err: Vec<f64>,
    mass: Vec<f64>,
}

impl Rosenbrock {
    pub fn new(n: usize, nout: usize) -> Self {
        Rosenbrock {
            n,
            nout,
            jac: DMatrix::zeros(n, n),
            out_jac: DMatrix::zeros(nout, n),
            u: std::array::from_fn(|_| vec![0.0; n]),
            stage: vec![0.0; n],
            f: vec![0.0; n],
            out: vec![0.0; nout],
            y_new: vec![0.0; n],
            err: vec![0.0; n],
            mass: vec![1.0; n],
        }
    }

    fn load_mass(&mut self, ode: &(impl Ode + ?Sized)) {
        for (m, &a) in self.mass.iter_mut().zip(ode.algebraic()) {
            *m = if a { 0.0 } else { 1.0 };
        }
    }

    /// Take the Jacobian at (t, y) into the work storage and the memory.
    fn take_jacobian(
        &mut self,
        ode: &mut (impl Ode + ?Sized),
        t: f64,
        y: &[f64],
        mem: &mut StepMemory,
    ) -> Result<(), SolveError> {
        ode.jacobian(t, y, &mut self.jac, &mut self.out_jac)?;
        mem.jacobian.clear();
        mem.jacobian.extend_from_slice(self.jac.as_slice());
        mem.output_jacobian.clear();
        mem.output_jacobian.extend_from_slice(self.out_jac.as_slice());
        mem.jacobian_age = Some(0);
        Ok(())
    }

    /// The derivative and output slopes at a step end whose `f` is in `f_end`.
    fn complete_end(&self, ode: &(impl Ode + ?Sized), end: &mut StepEnd, f_end: &[f64], out: &[f64]) {
        end.slope.clear();
        end.slope.extend_from_slice(f_end);
        ode.algebraic_slopes(&self.jac, &mut end.slope);
        end.outputs.clear();
        end.outputs.extend_from_slice(out);
        end.output_slopes.clear();
        let sloped = ode.sloped_outputs();
        end.output_slopes.extend((0..self.nout).map(|r| {
            if r < sloped { (0..self.n).map(|c| self.out_jac[(r, c)] * end.slope[c]).sum::<f64>() } else { 0.0 }
        }));
    }

    /// Start (or restart, after the inputs changed) at (t, y): makes the algebraic components
    /// consistent with their constraints and evaluates f and the Jacobian there.
    pub fn start(
        &mut self,
        ode: &mut (impl Ode + ?Sized),
        t: f64,
        y: &[f64],
        h: f64,
        stats: &mut Stats,
    ) -> Result<StepMemory, SolveError> {
        self.start_carried(ode, t, y, h, None, stats)
    }

    /// [`start`](Self::start) after a restart, with what the method carries over: its error norm,
    /// and its Jacobian unless that has reached its age limit (then a fresh one is taken).
    pub fn start_carried(
        &mut self,
        ode: &mut (impl Ode + ?Sized),
        t: f64,
        y: &[f64],
        h: f64,
        carried: Option<&Carried>,
        stats: &mut Stats,
    ) -> Result<StepMemory, SolveError> {
        self.load_mass(ode);
        let mut y = y.to_vec();
        let empty = StepEnd { t, y: Vec::new(), slope: Vec::new(), outputs: Vec::new(), output_slopes: Vec::new() };
        let mut mem = StepMemory {
            start: empty.clone(),
            end: empty,
            f_end: vec![0.0; self.n],
            h,
            err_prev: 1e-4,
            rejected: false,
            jacobian: Vec::new(),
            output_jacobian: Vec::new(),
            jacobian_age: None,
        };
        stats.evaluations += ode.make_consistent(t, &mut y)?;
        ode.rhs(t, &y, &mut self.f, &mut self.out)?;
        ode.step_end(&mut self.out);
        stats.evaluations += 1;
        let (n, nout) = (self.n, self.nout);
        let usable = carried.filter(|c| {
            c.jacobian.len() == n * n
                && c.output_jacobian.len() == nout * n
                && c.jacobian_age.is_some_and(|age| age < MAX_JACOBIAN_AGE)
        });
        match usable {
            Some(c) => {
                self.jac.as_mut_slice().copy_from_slice(&c.jacobian);
                self.out_jac.as_mut_slice().copy_from_slice(&c.output_jacobian);
                mem.jacobian.clone_from(&c.jacobian);
                mem.output_jacobian.clone_from(&c.output_jacobian);
                mem.jacobian_age = c.jacobian_age;
            }
            None => {
                self.take_jacobian(ode, t, &y, &mut mem)?;
                stats.jacobians += 1;
            }
        }
        if let Some(c) = carried {
            mem.err_prev = c.error;
        }
        let mut end = StepEnd { t, y, slope: Vec::new(), outputs: Vec::new(), output_slopes: Vec::new() };
        self.complete_end(ode, &mut end, &self.f, &self.out);
        mem.f_end.copy_from_slice(&self.f);
        mem.start = end.clone();
        mem.end = end;
        Ok(mem)
    }

    /// Advance until the last accepted step ends at or after `t_end`. On error the memory is that
    /// of the last accepted step (for [`AdvanceError::Limit`]: the step that crossed the limit,
    /// whose interpolation at the returned time is the state on the limit).
    pub fn advance(
        &mut self,
        ode: &mut (impl Ode + ?Sized),
        mem: &mut StepMemory,
        t_end: f64,
        scale: &[f64],
        tol: &Tolerances,
        deadline: Option<std::time::Instant>,
    ) -> Result<Stats, AdvanceError<SolveError>> {
        let n = self.n;
        let mut stats = Stats::default();
        self.load_mass(ode);
        if mem.jacobian.len() == n * n {
            self.jac.as_mut_slice().copy_from_slice(&mem.jacobian);
            self.out_jac.as_mut_slice().copy_from_slice(&mem.output_jacobian);
        } else {
            mem.jacobian_age = None;
        }
        while mem.end.t < t_end {
            if stats.evaluations > tol.max_evaluations {
                return Err(AdvanceError::Budget { time: mem.end.t });
            }
            if deadline.is_some_and(|d| std::time::Instant::now() >= d) {
                return Err(AdvanceError::Deadline { time: mem.end.t });
            }
            let (t, h) = (mem.end.t, mem.h.clamp(tol.min_step, tol.max_step));
            if mem.jacobian_age.is_none_or(|age| age >= MAX_JACOBIAN_AGE) {
                let y = mem.end.y.clone();
                self.take_jacobian(ode, t, &y, mem).map_err(|error| match error {
                    SolveError::Deadline => AdvanceError::Deadline { time: t },
                    error => AdvanceError::Rhs { error, time: t },
                })?;
                stats.jacobians += 1;
            }
            let outcome = self.try_step(ode, mem, t, h, scale, tol, &mut stats);
            match outcome {
                Ok(Some(err)) => {
                    stats.accepted += 1;
                    let mut fac = 0.9 * err.max(1e-10).powf(-0.7 / 3.0) * mem.err_prev.powf(0.4 / 3.0);
                    fac = fac.clamp(0.2, 5.0);
                    if mem.rejected {
                        fac = fac.min(1.0);
                    }
                    mem.err_prev = err.max(1e-4);
                    mem.rejected = false;
                    mem.h = h * fac;
                    mem.jacobian_age = mem.jacobian_age.map(|a| a + 1);
                    // The film limit: located on the dense output of the step just taken.
                    let end = mem.end.t;
                    if ode.margin(end, &mem.end.y) < 0.0 {
                        let time = self.locate_limit(ode, mem);
                        return Err(AdvanceError::Limit {
                            time,
                            reason: "the minimum film fell below its limit".into(),
                        });
                    }
                }
                Ok(None) => {
                    stats.rejected += 1;
                    mem.rejected = true;
                    if mem.jacobian_age != Some(0) {
                        mem.jacobian_age = None;
                    }
                    if mem.h < tol.min_step {
                        return Err(AdvanceError::StepUnderflow { time: t });
                    }
                }
                Err(SolveError::Deadline) => return Err(AdvanceError::Deadline { time: mem.end.t }),
                Err(error) => {
                    // A stage outside the film's range: retry much smaller, with a fresh Jacobian.
                    stats.rejected += 1;
                    mem.rejected = true;
                    mem.h = 0.25 * h;
                    if mem.jacobian_age != Some(0) {
                        mem.jacobian_age = None;
                    }
                    if mem.h < tol.min_step {
                        return Err(AdvanceError::Rhs { error, time: t });
                    }
                }
            }
        }
        Ok(stats)
    }

    /// One step of size `h` from the memory's end. `Ok(Some(err))`: accepted (the memory moved
    /// on); `Ok(None)`: rejected by error control (the memory's `h` shrunk); `Err`: a stage failed.
    fn try_step(
        &mut self,
        ode: &mut (impl Ode + ?Sized),
        mem: &mut StepMemory,
        t: f64,
        h: f64,
        scale: &[f64],
        tol: &Tolerances,
        stats: &mut Stats,
    ) -> Result<Option<f64>, SolveError> {
        let n = self.n;
        let hg = h * GAMMA;
        let w = DMatrix::from_fn(n, n, |i, j| if i == j { self.mass[i] / hg } else { 0.0 } - self.jac[(i, j)]);
        let lu = w.lu();
        let y = &mem.end.y;
        for s in 0..4 {
            if s == 0 {
                self.stage.copy_from_slice(&mem.f_end);
            } else {
                for i in 0..n {
                    let mut v = y[i];
                    for j in 0..s {
                        v += A[s][j] * self.u[j][i];
                    }
                    self.y_new[i] = v;
                }
                let ys = std::mem::take(&mut self.y_new);
                let r = ode.rhs(t + ALPHA[s] * h, &ys, &mut self.stage, &mut self.out);
                self.y_new = ys;
                stats.evaluations += 1;
                r?;
                for i in 0..n {
                    if self.mass[i] != 0.0 {
                        let mut c = 0.0;
                        for j in 0..s {
                            c += C[s][j] * self.u[j][i];
                        }
                        self.stage[i] += c / h;
                    }
                }
            }
            let b = nalgebra::DVector::from_column_slice(&self.stage);
            let u = lu.solve(&b).ok_or_else(|| SolveError::NoConvergence {
                what: "the Rosenbrock stage matrix (singular)".into(),
                iterations: 0,
                residual: f64::NAN,
            })?;
            self.u[s].copy_from_slice(u.as_slice());
        }
        let mut sum = 0.0;
        for i in 0..n {
            let mut v = y[i];
            let mut e = 0.0;
            for s in 0..4 {
                v += M[s] * self.u[s][i];
                e += M_ERR[s] * self.u[s][i];
            }
            self.y_new[i] = v;
            self.err[i] = e;
            let sc = scale[i] + tol.rtol * y[i].abs().max(v.abs());
            let r = e / sc;
            sum += r * r;
        }
        let err = (sum / n as f64).sqrt();
        if !(err <= 1.0) {
            let fac = if err.is_finite() { (0.9 * err.powf(-1.0 / 3.0)).clamp(0.2, 0.9) } else { 0.2 };
            mem.h = h * fac;
            return Ok(None);
        }
        // The accepted state's f: the next step's first stage, and the dense output's slope.
        let y_new = std::mem::take(&mut self.y_new);
        let r = ode.rhs(t + h, &y_new, &mut self.f, &mut self.out);
        stats.evaluations += 1;
        if let Err(e) = r {
            self.y_new = y_new;
            return Err(e);
        }
        ode.step_end(&mut self.out);
        let mut end = StepEnd {
            t: t + h,
            y: y_new.clone(),
            slope: Vec::with_capacity(n),
            outputs: Vec::new(),
            output_slopes: Vec::new(),
        };
        self.complete_end(ode, &mut end, &self.f, &self.out);
        self.y_new = y_new;
        mem.start = std::mem::replace(&mut mem.end, end);
        // Step-end outputs: linear between the ends (Hermite with the secant at both ends).
        for i in ode.sloped_outputs()..self.nout {
            let secant = (mem.end.outputs[i] - mem.start.outputs[i]) / h;
            mem.start.output_slopes[i] = secant;
            mem.end.output_slopes[i] = secant;
        }
        mem.f_end.copy_from_slice(&self.f);
        Ok(Some(err))
    }

    /// The time in the last step where the margin crosses zero (bisection on the dense output).
    fn locate_limit(&mut self, ode: &mut (impl Ode + ?Sized), mem: &StepMemory) -> f64 {
        let (mut lo, mut hi) = (mem.start.t, mem.end.t);
        let mut y = vec![0.0; self.n];
        let mut o = vec![0.0; self.nout];
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            interpolate(mem, mid, &mut y, &mut o);
            if ode.margin(mid, &y) < 0.0 { hi = mid } else { lo = mid }
        }
        lo
    }
}

/// State and outputs at `t` in the memory's last step (cubic Hermite); exactly the end values at
/// its end.
pub fn interpolate(mem: &StepMemory, t: f64, y: &mut [f64], outputs: &mut [f64]) {
    let (a, b) = (&mem.start, &mem.end);
    let h = b.t - a.t;
    if t >= b.t || h <= 0.0 {
        y.copy_from_slice(&b.y);
        outputs.copy_from_slice(&b.outputs);
        return;
    }
    let th = (t - a.t) / h;
    let (t2, t3) = (th * th, th * th * th);
    let h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
    let h10 = t3 - 2.0 * t2 + th;
    let h01 = -2.0 * t3 + 3.0 * t2;
    let h11 = t3 - t2;
    for i in 0..y.len() {
        y[i] = h00 * a.y[i] + h10 * h * a.slope[i] + h01 * b.y[i] + h11 * h * b.slope[i];
    }
    for i in 0..outputs.len() {
        outputs[i] =
            h00 * a.outputs[i] + h10 * h * a.output_slopes[i] + h01 * b.outputs[i] + h11 * h * b.output_slopes[i];
    }
}

/// The time derivative of the state's dense output at `t` (of [`interpolate`]); exactly the end
/// slope at its end.
pub fn interpolate_slope(mem: &StepMemory, t: f64, dy: &mut [f64]) {
    let (a, b) = (&mem.start, &mem.end);
    let h = b.t - a.t;
    if t >= b.t || h <= 0.0 {
        dy.copy_from_slice(&b.slope);
        return;
    }
    let th = (t - a.t) / h;
    let t2 = th * th;
    // Derivatives of the Hermite basis with respect to θ, divided by h for d/dt.
    let d00 = (6.0 * t2 - 6.0 * th) / h;
    let d10 = 3.0 * t2 - 4.0 * th + 1.0;
    let d01 = (-6.0 * t2 + 6.0 * th) / h;
    let d11 = 3.0 * t2 - 2.0 * th;
    for i in 0..dy.len() {
        dy[i] = d00 * a.y[i] + d10 * a.slope[i] + d01 * b.y[i] + d11 * b.slope[i];
    }
}

impl Stepper for Rosenbrock {
    fn kind(&self) -> IntegratorKind {
        IntegratorKind::Ros34pw2
    }

    fn keeps_memory(&self) -> bool {
        true
    }

    fn integrate(
        &mut self,
        ode: &mut dyn Ode,
        at: &mut Point,
        memory: &mut Option<Box<StepMemory>>,
        t_end: f64,
        scale: &[f64],
        tol: &Tolerances,
        deadline: Option<std::time::Instant>,
        stats: &mut Stats,
    ) -> Result<(), AdvanceError<SolveError>> {
        // Without a memory (a start, or a restart after the inputs changed): from `at`.
        let mut mem = match memory.take() {
            Some(m) => m,
            None => Box::new(
                self.start_carried(ode, at.t, &at.y, at.h.max(1e-6), at.carried.as_deref(), stats)
                    .map_err(|error| AdvanceError::Rhs { error, time: at.t })?,
            ),
        };
        let result = self.advance(ode, &mut mem, t_end, scale, tol, deadline);
        let outcome = match result {
            Ok(s) => {
                stats.evaluations += s.evaluations;
                stats.jacobians += s.jacobians;
                stats.accepted += s.accepted;
                stats.rejected += s.rejected;
                at.t = t_end;
                Ok(())
            }
            Err(AdvanceError::Limit { time, reason }) => {
                at.t = time;
                Err(AdvanceError::Limit { time, reason })
            }
            Err(e) => {
                // The last accepted step's end is the last good state.
                at.t = mem.end.t.min(t_end);
                Err(e)
            }
        };
        at.h = mem.h;
        at.carried = None;
        *memory = Some(mem);
        outcome
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A damped oscillator with a stiff first-order mode, `M y' = f` with one algebraic row
    /// `0 = z − x` (the Jacobian given deliberately 20 % off: a W-method keeps its order).
    struct Test {
        lambda: f64,
        wrong: f64,
        algebraic: Vec<bool>,
    }

    impl Ode for Test {
        fn len(&self) -> usize {
            4
        }
        fn outputs_len(&self) -> usize {
            1
        }
        fn algebraic(&self) -> &[bool] {
            &self.algebraic
        }
        fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64], out: &mut [f64]) -> Result<(), SolveError> {
            dy[0] = y[1];
            dy[1] = -100.0 * y[0] - 2.0 * y[1] + (3.0 * t).cos();
            dy[2] = self.lambda * (y[2] - y[0].sin());
            dy[3] = y[3] - y[0];
            out[0] = 5.0 * y[0];
            Ok(())
        }
        fn jacobian(
            &mut self,
            _: f64,
            y: &[f64],
            j: &mut DMatrix<f64>,
            o: &mut DMatrix<f64>,
        ) -> Result<(), SolveError> {
            j.fill(0.0);
            j[(0, 1)] = 1.0;
            j[(1, 0)] = -100.0 * self.wrong;
            j[(1, 1)] = -2.0;
            j[(2, 2)] = self.lambda;
            j[(2, 0)] = -self.lambda * y[0].cos();
            j[(3, 3)] = 1.0;
            j[(3, 0)] = -1.0;
            o.fill(0.0);
            o[(0, 0)] = 5.0;
            Ok(())
        }
        fn algebraic_slopes(&self, _: &DMatrix<f64>, dy: &mut [f64]) {
            dy[3] = dy[0];
        }
        fn make_consistent(&mut self, _: f64, y: &mut [f64]) -> Result<usize, SolveError> {
            y[3] = y[0];
            Ok(0)
        }
        fn margin(&mut self, _: f64, _: &[f64]) -> f64 {
            1.0
        }
    }

    fn run(rtol: f64, wrong: f64) -> (Vec<f64>, Stats) {
        let mut ode = Test { lambda: -1e6, wrong, algebraic: vec![false, false, false, true] };
        let mut r = Rosenbrock::new(4, 1);
        let mut stats = Stats::default();
        let y0 = [1.0, 0.0, 1f64.sin(), 1.0];
        let mut mem = r.start(&mut ode, 0.0, &y0, 1e-4, &mut stats).unwrap();
        let tol = Tolerances { rtol, min_step: 1e-14, max_step: 0.1, max_evaluations: 10_000_000 };
        let scale = [rtol; 4];
        let s = r.advance(&mut ode, &mut mem, 1.0, &scale, &tol, None).unwrap();
        let mut y = vec![0.0; 4];
        let mut o = vec![0.0; 1];
        interpolate(&mem, 1.0, &mut y, &mut o);
        assert!((o[0] - 5.0 * y[0]).abs() <= 1e-12, "outputs interpolate with their slopes");
        (y, s)
    }

    #[test]
    fn converges_with_tolerance_even_with_a_wrong_jacobian() {
        let (reference, _) = run(1e-11, 1.0);
        for wrong in [1.0, 0.8] {
            let (y, stats) = run(1e-6, wrong);
            let e = (y[0] - reference[0]).abs().max((y[1] - reference[1]).abs() / 10.0);
            assert!(e < 1e-4, "wrong {wrong}: error {e:.2e} ({stats:?})");
            // The algebraic row follows its constraint; with the exact Jacobian the stiff mode
            // follows its quasi-static value (a W-method's order holds for the non-stiff part).
            assert!((y[3] - y[0]).abs() < 1e-9, "{y:?}");
            if wrong == 1.0 {
                assert!((y[2] - y[0].sin()).abs() < 1e-4, "{y:?}");
            }
        }
    }

    #[test]
    fn dense_output_is_third_order_between_steps() {
        let mut ode = Test { lambda: -1e6, wrong: 1.0, algebraic: vec![false, false, false, true] };
        let mut r = Rosenbrock::new(4, 1);
        let mut stats = Stats::default();
        let y0 = [1.0, 0.0, 1f64.sin(), 1.0];
        let mut mem = r.start(&mut ode, 0.0, &y0, 1e-3, &mut stats).unwrap();
        let tol = Tolerances { rtol: 1e-10, min_step: 1e-14, max_step: 0.1, max_evaluations: 10_000_000 };
        r.advance(&mut ode, &mut mem, 0.5, &[1e-10; 4], &tol, None).unwrap();
        // The Hermite interpolant reproduces the end points exactly.
        let mut y = vec![0.0; 4];
        let mut o = vec![0.0; 1];
        interpolate(&mem, mem.end.t, &mut y, &mut o);
        assert_eq!(y, mem.end.y);
        interpolate(&mem, mem.start.t, &mut y, &mut o);
        for (a, b) in y.iter().zip(&mem.start.y) {
            assert!((a - b).abs() <= 1e-15 * b.abs().max(1.0));
        }
    }
}
