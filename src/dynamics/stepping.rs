//! Stepping: [`Simulation::step`] advances exactly the time asked for with the simulation's
//! [`Stepper`], which only the [`Stepper`] trait is known of here.

use super::*;
use crate::error::{InputError, SolveError};

impl Simulation {
    /// Advance exactly `dt` seconds. On error the simulation keeps its last valid state (the
    /// time reached is in the error).
    pub fn step(&mut self, dt: f64) -> Result<(), SimError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(InputError::new("dt", dt, "a finite step > 0 s").into());
        }
        // A ramp may not pass the speed limit within the step (nothing is integrated if it would).
        let t_end = self.state.time + dt;
        self.limits.check_speed(self.inputs.speed.max_until(t_end))?;
        // A step depends on the state only, never on what the film solvers saw before (so that a
        // restored state continues bit-identically).
        self.system.reset_warm_starts();
        self.deadline = self.time_budget.map(|b| std::time::Instant::now() + b);
        let result = self.advance(t_end);
        match result {
            Ok(stats) => {
                self.evaluations += stats.evaluations;
                self.jacobians += stats.jacobians;
                Ok(())
            }
            Err((stats, e)) => {
                self.evaluations += stats.evaluations;
                self.jacobians += stats.jacobians;
                let _ = self.refresh_outputs(false);
                let reason = match e {
                    AdvanceError::Rhs { error, .. } => error.to_string(),
                    AdvanceError::StepUnderflow { .. } => "the integrator's step size fell below its minimum".into(),
                    AdvanceError::Budget { .. } => {
                        let evaluations = self.settings.tolerances.max_evaluations;
                        return Err(SimError::WorkLimit { time: self.state.time, evaluations });
                    }
                    AdvanceError::Deadline { .. } => {
                        let seconds = self.time_budget.map_or(0.0, |b| b.as_secs_f64());
                        return Err(SimError::TimeLimit { time: self.state.time, seconds });
                    }
                    AdvanceError::Limit { reason, .. } if self.system.others.is_empty() => {
                        format!("{reason} of {:.4e} m", self.system.min_film)
                    }
                    AdvanceError::Limit { reason, .. } => {
                        let (name, limit) = self.limiting_bearing();
                        format!("{reason} of {limit:.4e} m at {name}")
                    }
                };
                Err(SimError::Stopped { time: self.state.time, reason })
            }
        }
    }

    /// Advance the state to `t_end` with the simulation's method; the state and outputs are
    /// then those at the time reached (the last good state on error).
    fn advance(&mut self, t_end: f64) -> Result<Stats, (Stats, AdvanceError<SolveError>)> {
        self.pack();
        let tol = self.settings.tolerances;
        let mut stats = Stats::default();
        let warm = self.rates.clone();
        let mut at = Point {
            t: self.state.time,
            y: std::mem::take(&mut self.y),
            h: self.state.next_step,
            carried: self.state.carried.clone(),
        };
        let mut memory = self.state.lookahead.take();
        self.system.journal_acceleration = self.state.journal_acceleration.unwrap_or([0.0; 2]);
        let mut ode = SystemOde::new(&mut self.system, &self.inputs, &warm);
        ode.deadline = self.deadline;
        let result =
            self.stepper.integrate(&mut ode, &mut at, &mut memory, t_end, &self.scale, &tol, self.deadline, &mut stats);
        // A method without memory made its last evaluation at the state it reached.
        let last = match (&memory, &result) {
            (None, Ok(())) if stats.evaluations > 0 => {
                let mut out = vec![0.0; ode.outputs_len()];
                ode.step_end(&mut out);
                Some(ode.eval.clone())
            }
            _ => None,
        };
        let Point { t: time, y, h, carried } = at;
        self.state.time = time;
        self.state.next_step = h;
        self.state.carried = carried;
        self.y = y;
        match memory {
            Some(memory) => {
                if let Err(error) = self.load_memory(&memory) {
                    return Err((stats, AdvanceError::Rhs { error, time }));
                }
                result
                    .map(|()| {
                        self.state.carried = None;
                        self.state.lookahead = Some(memory);
                        stats
                    })
                    .map_err(|e| (stats, e))
            }
            None => {
                let y = std::mem::take(&mut self.y);
                let rates = last.as_ref().map_or_else(|| self.rates.clone(), |l| l.rates.clone());
                self.unpack(&y, &rates);
                self.y = y;
                if let Some(last) = last {
                    self.rates = rates;
                    self.last = last;
                }
                result.map(|()| stats).map_err(|e| (stats, e))
            }
        }
    }
}

impl Simulation {
    /// On several bearings: the bearing whose film is nearest its limit at the current state (the
    /// one a film-limit stop was for), named as errors name it, and its limit [m].
    fn limiting_bearing(&mut self) -> (String, f64) {
        self.pack();
        let omega = self.inputs.speed.at(self.state.time).0;
        let y = self.y.clone();
        let first = self.system.min_film_of(omega, &y) - self.system.min_film;
        let first_name = match self.first_bearing_node() {
            Some(n) => format!("the bearing at node {n}"),
            None => "the bearing".into(),
        };
        let mut nearest = (first, first_name, self.system.min_film);
        let films = self.system.other_min_films(omega, &y);
        for (o, f) in self.system.others.iter().zip(films) {
            if f - o.min_film < nearest.0 {
                nearest = (f - o.min_film, o.name.clone(), o.min_film);
            }
        }
        (nearest.1, nearest.2)
    }
}
