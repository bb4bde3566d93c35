//! Adaptive Dormand–Prince 5(4) (`--integrator dopri5`): explicit, landing exactly on the
//! requested time.
//!
//! With massless pads condensed (their rates solved at every evaluation) the stiff pad-tilt
//! modes are gone and what remains (journal on the film, disk on the shaft) is resolved at the
//! explicit stability limit, h ≈ 3 / |λ| of the journal-film mode. Pads with inertia add tilt
//! modes whose speed is set by B_δδ / Ip and shrink the step further. A step whose right-hand
//! side fails (film collapse) is rejected and retried smaller; nothing is committed until a step
//! is accepted, so the last valid state survives a failure. Deterministic: the same inputs give
//! bit-identical results.

use super::{AdvanceError, IntegratorKind, Ode, Point, Stats, StepMemory, Stepper, Tolerances};
use crate::error::SolveError;

// Dormand–Prince coefficients.
const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0, 0.0, 0.0],
    [9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0, 0.0],
    [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0],
];
const B5: [f64; 7] = [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0, 0.0];
const B4: [f64; 7] =
    [5179.0 / 57600.0, 0.0, 7571.0 / 16695.0, 393.0 / 640.0, -92097.0 / 339200.0, 187.0 / 2100.0, 1.0 / 40.0];

/// Work storage of the integrator.
pub struct DormandPrince {
    k: [Vec<f64>; 7],
    stage: Vec<f64>,
    next: Vec<f64>,
}

impl DormandPrince {
    pub fn new(n: usize) -> Self {
        DormandPrince { k: std::array::from_fn(|_| vec![0.0; n]), stage: vec![0.0; n], next: vec![0.0; n] }
    }

    /// Advance `y` from `*t` to exactly `t_end`. `h` is the step to try first and receives the
    /// step to try next; `scale[i]` is the absolute error scale of component i. `f(t, y, dy)`
    /// may fail; the step is then rejected and shortened. On error, `*t`, `y` and `h` hold the
    /// last accepted state.
    pub fn advance<E>(
        &mut self,
        t: &mut f64,
        y: &mut [f64],
        t_end: f64,
        h: &mut f64,
        scale: &[f64],
        tol: &Tolerances,
        deadline: Option<std::time::Instant>,
        mut f: impl FnMut(f64, &[f64], &mut [f64]) -> Result<(), E>,
    ) -> Result<Stats, AdvanceError<E>> {
        let n = y.len();
        let mut stats = Stats::default();
        if !(t_end > *t) {
            return Ok(stats);
        }
        let mut have_k0 = false;
        while *t < t_end {
            if stats.evaluations > tol.max_evaluations {
                return Err(AdvanceError::Budget { time: *t });
            }
            if deadline.is_some_and(|d| std::time::Instant::now() >= d) {
                return Err(AdvanceError::Deadline { time: *t });
            }
            let mut step = h.clamp(tol.min_step, tol.max_step);
            let last = *t + step >= t_end - 1e-12 * step.max(t_end.abs() * 1e-4);
            if last {
                step = t_end - *t;
            }
            if !have_k0 {
                f(*t, y, &mut self.k[0]).map_err(|error| AdvanceError::Rhs { error, time: *t })?;
                stats.evaluations += 1;
                have_k0 = true;
            }
            let mut err_stage: Option<E> = None;
            for s in 1..7 {
                for i in 0..n {
                    let mut acc = y[i];
                    for (j, a) in A[s].iter().enumerate().take(s) {
                        acc += step * a * self.k[j][i];
                    }
                    self.stage[i] = acc;
                }
                let (_, tail) = self.k.split_at_mut(s);
                stats.evaluations += 1;
                if let Err(e) = f(*t + C[s] * step, &self.stage, &mut tail[0]) {
                    err_stage = Some(e);
                    break;
                }
            }
            if let Some(error) = err_stage {
                stats.rejected += 1;
                *h = 0.25 * step;
                if *h < tol.min_step {
                    return Err(AdvanceError::Rhs { error, time: *t });
                }
                continue;
            }
            // The 7th stage is at the 5th-order solution (FSAL): it is `stage` now.
            let mut err = 0.0;
            for i in 0..n {
                let mut e = 0.0;
                for s in 0..7 {
                    e += (B5[s] - B4[s]) * self.k[s][i];
                }
                self.next[i] = self.stage[i];
                let sc = scale[i] + tol.rtol * y[i].abs().max(self.next[i].abs());
                let r = step * e / sc;
                err += r * r;
            }
            let err = (err / n as f64).sqrt();
            let factor = if err == 0.0 { 5.0 } else { (0.9 * err.powf(-0.2)).clamp(0.2, 5.0) };
            if err <= 1.0 {
                stats.accepted += 1;
                y.copy_from_slice(&self.next);
                let (first, rest) = self.k.split_at_mut(1);
                first[0].copy_from_slice(&rest[5]);
                *t = if last { t_end } else { *t + step };
                // Do not let a short landing step shrink the next trial step.
                if !last || factor < 1.0 {
                    *h = step * factor;
                }
            } else {
                stats.rejected += 1;
                *h = step * factor.min(0.9);
                if *h < tol.min_step {
                    return Err(AdvanceError::StepUnderflow { time: *t });
                }
            }
        }
        Ok(stats)
    }
}

impl Stepper for DormandPrince {
    fn kind(&self) -> IntegratorKind {
        IntegratorKind::Dopri5
    }

    /// It lands on the time asked for and starts every advance afresh (its first stage again).
    fn keeps_memory(&self) -> bool {
        false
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
        *memory = None;
        let mut out = vec![0.0; ode.outputs_len()];
        let Point { t, y, h, .. } = at;
        // An explicit method has no dense output to locate the film limit on: a stage beyond it
        // fails, and the step is shortened until it ends before the limit.
        let s = self.advance(t, y, t_end, h, scale, tol, deadline, |tt, yy, dy| {
            ode.rhs(tt, yy, dy, &mut out)?;
            let margin = ode.margin(tt, yy);
            if margin < 0.0 {
                return Err(SolveError::FilmCollapse {
                    detail: format!("the minimum film fell below its limit (by {:.4e} m)", -margin),
                });
            }
            Ok(())
        })?;
        stats.evaluations += s.evaluations;
        stats.jacobians += s.jacobians;
        stats.accepted += s.accepted;
        stats.rejected += s.rejected;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn harmonic_oscillator_to_tolerance_and_exact_landing() {
        let mut dp = DormandPrince::new(2);
        let mut y = [1.0, 0.0];
        let mut t = 0.0;
        let mut h = 1e-3;
        let tol = Tolerances { rtol: 1e-10, min_step: 1e-14, max_step: 0.1, max_evaluations: 1_000_000 };
        let w = 7.0;
        let rhs = |_: f64, y: &[f64], dy: &mut [f64]| -> Result<(), ()> {
            dy[0] = y[1];
            dy[1] = -w * w * y[0];
            Ok(())
        };
        for k in 1..=10 {
            let end = 0.137 * k as f64;
            dp.advance(&mut t, &mut y, end, &mut h, &[1e-12, 1e-12], &tol, None, rhs).unwrap();
            assert_eq!(t, end);
            assert!((y[0] - (w * end).cos()).abs() < 1e-8, "{} vs {}", y[0], (w * end).cos());
        }
    }
}
