//! Time integrators, chosen per simulation ([`IntegratorKind`]):
//!
//! - [`rosenbrock`]: ROS34PW2, a linearly implicit Rosenbrock-W method on the system Jacobian
//!   (the default);
//! - [`dopri5`]: adaptive Dormand–Prince 5(4), explicit.
//!
//! Two traits split the problem from the method (as diffsol does): an [`Ode`] is the system (a
//! right-hand side, its Jacobian, which rows are algebraic, outputs and a margin to the valid
//! range); a [`Stepper`] is a method that advances any `Ode` and keeps, between advances, what it
//! needs to continue (its [`StepMemory`], saved with a simulation's state). A new method is one
//! file with an `impl Stepper`, a variant of [`IntegratorKind`] and its arm in [`stepper`].

pub mod dopri5;
pub mod rosenbrock;

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use crate::error::SolveError;
use std::time::Instant;

pub use dopri5::DormandPrince;
pub use rosenbrock::{Rosenbrock, StepEnd, StepMemory};

/// Which integrator a simulation uses.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum IntegratorKind {
    /// ROS34PW2 (Rang & Angermann 2005): 4 stages, order 3, L-stable, stiffly accurate, valid
    /// with an approximate Jacobian (a W-method), so the Jacobian is reused over steps.
    #[default]
    Ros34pw2,
    /// Dormand–Prince 5(4), explicit.
    Dopri5,
}

impl IntegratorKind {
    /// Every integrator, the default first.
    pub const ALL: [IntegratorKind; 2] = [IntegratorKind::Ros34pw2, IntegratorKind::Dopri5];

    pub fn name(&self) -> &'static str {
        match self {
            IntegratorKind::Ros34pw2 => "ros34pw2",
            IntegratorKind::Dopri5 => "dopri5",
        }
    }
}

/// Error-control settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Tolerances {
    /// Relative tolerance.
    pub rtol: f64,
    /// Smallest step before giving up [s].
    pub min_step: f64,
    /// Largest step [s].
    pub max_step: f64,
    /// Most right-hand-side evaluations one advance may spend (a stiffening collapse cannot hang).
    pub max_evaluations: usize,
}

/// The default relative tolerance of every path (CLI, FMU, ROS 2, Python): the accuracy tests of
/// `tests/time_domain.rs` hold at it.
pub const DEFAULT_RTOL: f64 = 1e-6;

impl Default for Tolerances {
    fn default() -> Self {
        Tolerances { rtol: DEFAULT_RTOL, min_step: 1e-12, max_step: 1e-3, max_evaluations: 2_000_000 }
    }
}

/// Why an advance stopped early; the state is that of the last accepted step.
#[derive(Debug, Clone, PartialEq)]
pub enum AdvanceError<E> {
    /// The right-hand side failed even for the smallest step.
    Rhs { error: E, time: f64 },
    /// Error control asked for a step below the minimum.
    StepUnderflow { time: f64 },
    /// The evaluation budget of one advance ran out.
    Budget { time: f64 },
    /// The wall-clock deadline of one advance passed (checked before every step).
    Deadline { time: f64 },
    /// The solution reached a limit of its valid range (the film thickness limit) at `time`,
    /// located on the dense output.
    Limit { time: f64, reason: String },
}

/// Counts of one advance.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Stats {
    pub accepted: usize,
    pub rejected: usize,
    pub evaluations: usize,
    pub jacobians: usize,
}

/// A system of equations `M y' = f(t, y)` with `M` diagonal, 1 on differential rows and 0 on
/// algebraic ones; `outputs` further quantities with their own Jacobian rows, interpolated with
/// the state.
pub trait Ode {
    fn len(&self) -> usize;
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    fn outputs_len(&self) -> usize;
    /// Outputs `0..sloped_outputs()` have Jacobian rows (Hermite interpolation with their exact
    /// slopes); the rest are evaluated at step ends only ([`step_end`](Self::step_end)) and
    /// interpolated linearly between them.
    fn sloped_outputs(&self) -> usize {
        self.outputs_len()
    }
    /// Fill the step-end outputs (`sloped_outputs()..`) of `out` for the state of the last
    /// [`rhs`](Self::rhs) call, which the integrator makes only at step ends: what is costly to
    /// evaluate at every stage (flows, power) and is read from what that evaluation solved.
    fn step_end(&mut self, _out: &mut [f64]) {}
    /// Rows whose mass-matrix entry is 0.
    fn algebraic(&self) -> &[bool];
    /// `f(t, y)` into `dy` and the outputs into `out`.
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64], out: &mut [f64]) -> Result<(), SolveError>;
    /// `∂f/∂y` into `jac` and `∂outputs/∂y` into `out_jac` at (t, y).
    fn jacobian(
        &mut self,
        t: f64,
        y: &[f64],
        jac: &mut DMatrix<f64>,
        out_jac: &mut DMatrix<f64>,
    ) -> Result<(), SolveError>;
    /// The time derivatives of the algebraic components, from the differentiated constraints
    /// (`dy` holds f on entry: derivatives on differential rows).
    fn algebraic_slopes(&self, jac: &DMatrix<f64>, dy: &mut [f64]);
    /// Make the algebraic components of `y` satisfy their constraints (a restart from a state
    /// whose rates are not those of its constraints); returns the evaluations it spent.
    fn make_consistent(&mut self, t: f64, y: &mut [f64]) -> Result<usize, SolveError>;
    /// A margin to the valid range at `y` (`> 0` inside), cheap to evaluate: the integrator
    /// locates its zero on the dense output when a step ends below it.
    fn margin(&mut self, t: f64, y: &[f64]) -> f64;
}

/// Where an advance starts and where it ends: the time, the state, the step to try next and,
/// on a restart, what the method carries over from before it.
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    pub t: f64,
    pub y: Vec<f64>,
    pub h: f64,
    pub carried: Option<Box<Carried>>,
}

/// What a restart (the inputs changed: a host moved a bearing element's journal) carries over
/// from a method's memory: the step control's error norm of the last accepted step, and the
/// Jacobian with its outputs' rows and age. The system changed, so the memory's step no longer
/// describes it, but its Jacobian is still a good approximation, which a W-method may use as it
/// is: without them every restart would halve the step (the PI controller starting over at a
/// small error) and take a fresh Jacobian.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Carried {
    pub error: f64,
    /// Column-major, as in [`StepMemory`]; empty: none.
    pub jacobian: Vec<f64>,
    pub output_jacobian: Vec<f64>,
    pub jacobian_age: Option<usize>,
}

impl Carried {
    /// What a restart keeps of `memory`.
    pub fn from_memory(memory: &StepMemory) -> Self {
        Carried {
            error: memory.err_prev,
            jacobian: memory.jacobian.clone(),
            output_jacobian: memory.output_jacobian.clone(),
            jacobian_age: memory.jacobian_age,
        }
    }

    /// Finite values of the sizes of a system with `n` states and `outputs` outputs (or no
    /// Jacobian), a non-negative error norm.
    pub fn check(&self, n: usize, outputs: usize) -> Result<(), String> {
        let sizes = (self.jacobian.is_empty() && self.output_jacobian.is_empty())
            || (self.jacobian.len() == n * n && self.output_jacobian.len() == outputs * n);
        if !sizes {
            return Err("its Jacobian does not have this system's size".into());
        }
        let finite = self.error.is_finite() && self.jacobian.iter().chain(&self.output_jacobian).all(|v| v.is_finite());
        if !finite || self.error < 0.0 {
            return Err("it holds values that are not finite, or a negative error norm".into());
        }
        Ok(())
    }
}

/// An integration method. It advances an [`Ode`] to a given time under error control, and keeps
/// between advances what it needs to continue as if it had not stopped.
///
/// A method that looks ahead (its last accepted step may end after the time it was asked for,
/// and the state there is interpolated on the step's dense output) keeps a [`StepMemory`]: the
/// simulation saves it with its state, so that a restored state continues bit for bit, and
/// reads the state and the outputs at the time reached from it. A method that lands exactly on
/// the time asked for keeps none: the state is `Point::y`, the outputs are the `Ode`'s last
/// evaluation (at that time).
///
/// `Send + Sync` because a `Simulation` holds one and is shared across threads (the Python
/// package's `Simulation` is a `pyclass`, which must be `Sync`; an ensemble sends them to workers).
pub trait Stepper: Send + Sync {
    fn kind(&self) -> IntegratorKind;

    /// Whether the method keeps a [`StepMemory`] between advances.
    fn keeps_memory(&self) -> bool;

    /// Advance from `at` (or, for a method that keeps one and is given it, from `memory`) to
    /// `t_end`, adding the work to `stats`. It measures its error against `scale[i] + rtol·|y_i|`,
    /// stops on `tol.max_evaluations`, on the `deadline` (checked before every step) and where
    /// [`Ode::margin`] turns negative (located in the step).
    ///
    /// On return `at.t` is the time reached (`t_end`; on error the last good state's time, for
    /// [`AdvanceError::Limit`] the crossing) and `at.h` the step to try next. A method without
    /// memory leaves the state there in `at.y`, and its last right-hand-side evaluation was at
    /// that state (on success); one with memory leaves `memory` to interpolate it from (also
    /// on error: the last accepted step).
    fn integrate(
        &mut self,
        ode: &mut dyn Ode,
        at: &mut Point,
        memory: &mut Option<Box<StepMemory>>,
        t_end: f64,
        scale: &[f64],
        tol: &Tolerances,
        deadline: Option<Instant>,
        stats: &mut Stats,
    ) -> Result<(), AdvanceError<SolveError>>;
}

/// The method of a kind, for a system of `n` states and `outputs` outputs.
pub fn stepper(kind: IntegratorKind, n: usize, outputs: usize) -> Box<dyn Stepper> {
    match kind {
        IntegratorKind::Ros34pw2 => Box::new(Rosenbrock::new(n, outputs)),
        IntegratorKind::Dopri5 => Box::new(DormandPrince::new(n)),
    }
}

/// One set of test problems run through the [`Stepper`] trait against every method of
/// [`IntegratorKind::ALL`]: a method added there is held to them without a test of its own.
#[cfg(test)]
mod every_method {
    use super::*;

    /// Prothero–Robinson, `y' = λ (y − sin t) + cos t`, exact solution `sin t` from `y(0) = 0`:
    /// with λ = −50 mildly stiff (an explicit method must resolve it, an implicit one must keep
    /// its accuracy on the smooth solution); and a harmonic oscillator of ω = 7 (phase accuracy
    /// over many periods). Output: 2 y₀.
    struct Problem {
        lambda: f64,
        omega: f64,
        algebraic: Vec<bool>,
    }

    impl Ode for Problem {
        fn len(&self) -> usize {
            3
        }
        fn outputs_len(&self) -> usize {
            1
        }
        fn algebraic(&self) -> &[bool] {
            &self.algebraic
        }
        fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64], out: &mut [f64]) -> Result<(), SolveError> {
            dy[0] = self.lambda * (y[0] - t.sin()) + t.cos();
            dy[1] = y[2];
            dy[2] = -self.omega * self.omega * y[1];
            out[0] = 2.0 * y[0];
            Ok(())
        }
        fn jacobian(
            &mut self,
            _t: f64,
            _y: &[f64],
            jac: &mut DMatrix<f64>,
            out_jac: &mut DMatrix<f64>,
        ) -> Result<(), SolveError> {
            jac.fill(0.0);
            jac[(0, 0)] = self.lambda;
            jac[(1, 2)] = 1.0;
            jac[(2, 1)] = -self.omega * self.omega;
            out_jac.fill(0.0);
            out_jac[(0, 0)] = 2.0;
            Ok(())
        }
        fn algebraic_slopes(&self, _jac: &DMatrix<f64>, _dy: &mut [f64]) {}
        fn make_consistent(&mut self, _t: f64, _y: &mut [f64]) -> Result<usize, SolveError> {
            Ok(0)
        }
        fn margin(&mut self, _t: f64, _y: &[f64]) -> f64 {
            1.0
        }
    }

    fn problem() -> Problem {
        Problem { lambda: -50.0, omega: 7.0, algebraic: vec![false; 3] }
    }

    /// The state at `t_end` after advancing through `stops` (each an advance of its own).
    fn run(kind: IntegratorKind, rtol: f64, stops: &[f64]) -> (Vec<f64>, Stats) {
        let mut ode = problem();
        let mut stepper = stepper(kind, 3, 1);
        assert_eq!(stepper.kind(), kind);
        let tol = Tolerances { rtol, min_step: 1e-12, max_step: 0.1, max_evaluations: 10_000_000 };
        let mut at = Point { t: 0.0, y: vec![0.0, 1.0, 0.0], h: 1e-4, carried: None };
        let mut memory = None;
        let mut stats = Stats::default();
        let scale = [rtol * 1e-3; 3];
        for &t_end in stops {
            stepper.integrate(&mut ode, &mut at, &mut memory, t_end, &scale, &tol, None, &mut stats).unwrap();
            assert_eq!(at.t, t_end, "{}", kind.name());
            assert_eq!(memory.is_some(), stepper.keeps_memory(), "{}", kind.name());
            if let Some(m) = &memory {
                // The state at the time asked for is the memory's dense output there.
                let mut out = [0.0];
                rosenbrock::interpolate(m, t_end, &mut at.y, &mut out);
                assert!((out[0] - 2.0 * at.y[0]).abs() < 1e-9, "{}: output {} for y₀ {}", kind.name(), out[0], at.y[0]);
            }
        }
        (at.y, stats)
    }

    fn error(y: &[f64], t: f64) -> f64 {
        let exact = [t.sin(), (7.0 * t).cos(), -7.0 * (7.0 * t).sin()];
        // The oscillator's velocity measured in units of ω.
        let weights = [1.0, 1.0, 1.0 / 7.0];
        (0..3).map(|i| (y[i] - exact[i]).abs() * weights[i]).fold(0.0, f64::max)
    }

    #[test]
    fn every_method_reaches_its_tolerance_and_converges_as_it_tightens() {
        let t_end = 3.0;
        for kind in IntegratorKind::ALL {
            let errors: Vec<f64> =
                [1e-5, 1e-7, 1e-9].iter().map(|&rtol| error(&run(kind, rtol, &[t_end]).0, t_end)).collect();
            println!(
                "{}: errors at rtol 1e-5, 1e-7, 1e-9: {:.2e} {:.2e} {:.2e}",
                kind.name(),
                errors[0],
                errors[1],
                errors[2]
            );
            // Global error within 10 × the tolerance over ~3.3 periods of the oscillator
            // (observed: ros34pw2 2.6e-5 / 2.7e-7 / 2.7e-9, dopri5 5.4e-6 / 6.9e-8 / 7.5e-10)...
            for (e, rtol) in errors.iter().zip([1e-5, 1e-7, 1e-9]) {
                assert!(*e < 10.0 * rtol, "{}: error {e:e} at rtol {rtol:e}", kind.name());
            }
            // ... and falling by at least 30 per factor 100 of tolerance (observed 78–100).
            assert!(errors[1] < errors[0] / 30.0 && errors[2] < errors[1] / 30.0, "{}: {errors:?}", kind.name());
        }
    }

    #[test]
    fn stopping_does_not_change_the_solution_of_a_method_that_keeps_memory() {
        // Advancing through 37 stops takes the steps of one advance (the method looks ahead and
        // interpolates back; its memory carries on): the same state, bit for bit. A method that
        // lands on every stop shortens a step there: it only stays within its tolerance.
        let stops: Vec<f64> = (1..=37).map(|k| 0.05 * k as f64).collect();
        for kind in IntegratorKind::ALL {
            let (once, _) = run(kind, 1e-7, &[*stops.last().unwrap()]);
            let (stopped, _) = run(kind, 1e-7, &stops);
            if stepper(kind, 3, 1).keeps_memory() {
                assert_eq!(once, stopped, "{}", kind.name());
            } else {
                assert!(error(&stopped, 1.85) < 1e-4, "{}: {stopped:?}", kind.name());
            }
        }
    }
}
