//! Model Exchange in the shared FMI layer: the call-order state machine of FMI 2.0.4 section 3.2
//! and FMI 3.0 section 3.2 (Instantiated, InitializationMode, EventMode, ContinuousTimeMode,
//! Terminated) and the functions a host's integrator calls. `fmi2` and `fmi3` translate C types
//! to these; the model ([`crate::model`]) evaluates.
//!
//! The only event is the film limit: the event indicator (`film_limit_margin`) falls through 0
//! where a co-simulation step would stop; the host then enters event mode, and
//! NewDiscreteStates / UpdateDiscreteStates ends the simulation (terminateSimulation) with a
//! message. The instance then refuses to continue in continuous time.

use crate::instance::{Instance, Phase};
use crate::logger::{DISCARD, Status};
use crate::variables::{Continuous, Field};

/// What NewDiscreteStates / UpdateDiscreteStates tells the host.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiscreteUpdate {
    /// The film limit has been reached: the host must terminate.
    pub terminate: bool,
}

impl Instance {
    /// Refuse Model Exchange calls on a co-simulation instance.
    fn exchange_allowed(&mut self, func: &str, phases: &[Phase]) -> bool {
        if !self.model.exchange {
            self.error(&format!(
                "{func}: this instance was instantiated for co-simulation, which has no event mode or continuous-time mode (hasEventMode = false); Model Exchange needs fmi2ModelExchange / fmi3InstantiateModelExchange"
            ));
            return false;
        }
        self.allowed(func, phases)
    }

    /// Where the host reads states, derivatives, indicators and nominals (FMI 2.0.4 table of
    /// section 3.2.3; FMI 3.0 section 3.2.1: also in Terminated and after an error, for
    /// diagnosis).
    const EXCHANGE_GET_PHASES: &'static [Phase] =
        &[Phase::Initialization, Phase::EventMode, Phase::ContinuousTime, Phase::Terminated, Phase::Error];

    /// EnterEventMode: from continuous time.
    pub fn enter_event_mode(&mut self, func: &str) -> Status {
        if !self.exchange_allowed(func, &[Phase::ContinuousTime]) {
            return Status::Error;
        }
        self.phase = Phase::EventMode;
        Status::Ok
    }

    /// NewDiscreteStates (FMI 2) / UpdateDiscreteStates (FMI 3): the model has no discrete
    /// states; at the film limit it asks to terminate, with the reason logged.
    pub fn new_discrete_states(&mut self, func: &str) -> Result<DiscreteUpdate, Status> {
        if !self.exchange_allowed(func, &[Phase::EventMode]) {
            return Err(Status::Error);
        }
        let margin = self.model.film_limit_margin().map_err(|e| self.error(&format!("{func}: {e}")))?;
        if margin <= 0.0 {
            self.reach_film_limit(func, margin);
        }
        Ok(DiscreteUpdate { terminate: self.terminated })
    }

    /// Log the end of the simulation at the film limit and ask to terminate.
    fn reach_film_limit(&mut self, func: &str, margin: f64) {
        if self.terminated {
            return;
        }
        self.terminated = true;
        let limit = self.model.params.min_film_fraction;
        self.log.log(
            Status::Discard,
            DISCARD,
            &format!(
                "{func}: the minimum film fell below its limit of {limit} of the pad clearance at t = {} s (film_limit_margin = {margin:e} m): the simulation ends (terminateSimulation); the state is that of the event",
                self.time()
            ),
        );
    }

    /// EnterContinuousTimeMode: from event mode, unless the film limit ended the simulation.
    pub fn enter_continuous_time_mode(&mut self, func: &str) -> Status {
        if !self.exchange_allowed(func, &[Phase::EventMode]) {
            return Status::Error;
        }
        if self.terminated {
            return self.error(&format!(
                "{func}: the simulation has ended at the film limit (t = {} s): call Terminate",
                self.time()
            ));
        }
        self.phase = Phase::ContinuousTime;
        Status::Ok
    }

    /// CompletedIntegratorStep: nothing is evaluated (the margin is the geometry's minimum
    /// film, no film solve); past the film limit the host is asked to terminate.
    pub fn completed_integrator_step(&mut self, func: &str) -> Result<DiscreteUpdate, Status> {
        if !self.exchange_allowed(func, &[Phase::ContinuousTime]) {
            return Err(Status::Error);
        }
        let margin = self.model.film_limit_margin().map_err(|e| self.error(&format!("{func}: {e}")))?;
        if margin <= 0.0 {
            self.reach_film_limit(func, margin);
        }
        Ok(DiscreteUpdate { terminate: self.terminated })
    }

    /// SetTime: the host's time, from the start time on.
    pub fn set_time(&mut self, func: &str, time: f64) -> Status {
        if !self.exchange_allowed(func, &[Phase::Initialization, Phase::EventMode, Phase::ContinuousTime]) {
            return Status::Error;
        }
        if !(time.is_finite() && time >= self.start_time) {
            return self.error(&format!(
                "{func}: time = {time} s; allowed: a finite time >= the start time {} s",
                self.start_time
            ));
        }
        if self.phase == Phase::Initialization && time != self.start_time {
            return self.error(&format!(
                "{func}: time = {time} s in initialization mode; allowed: the start time {} s",
                self.start_time
            ));
        }
        self.clock = None;
        match self.model.set_time(time - self.start_time) {
            Ok(()) => Status::Ok,
            Err(e) => self.error(&format!("{func}: {e}")),
        }
    }

    /// The number of continuous states and event indicators (FMI 3 asks for them).
    pub fn exchange_sizes(&mut self, func: &str) -> Result<(usize, usize), Status> {
        if !self.model.exchange {
            return Err(self.error(&format!("{func}: this instance was instantiated for co-simulation")));
        }
        Ok((crate::variables::continuous_len(self.model.setup.pads), 1))
    }

    /// Check the host's count of states `n` against the FMU's.
    fn check_count(&mut self, func: &str, what: &str, n: usize, expected: usize) -> Result<(), Status> {
        if n != expected {
            return Err(self.error(&format!("{func}: {n} {what}; this FMU has {expected}")));
        }
        Ok(())
    }

    fn states_len(&self) -> usize {
        crate::variables::continuous_len(self.model.setup.pads)
    }

    pub fn set_continuous_states(&mut self, func: &str, x: &[f64]) -> Status {
        if !self.exchange_allowed(func, &[Phase::EventMode, Phase::ContinuousTime]) {
            return Status::Error;
        }
        if let Err(s) = self.check_count(func, "continuous states", x.len(), self.states_len()) {
            return s;
        }
        if self.terminated {
            return self.error(&format!(
                "{func}: the simulation has ended at the film limit (t = {} s): call Terminate",
                self.time()
            ));
        }
        let t = self.model.time();
        match self.model.set_continuous_states(t, x) {
            Ok(()) => Status::Ok,
            Err(e) => self.error(&format!("{func}: {e}")),
        }
    }

    /// Read one of the state-vector quantities (`what` names it in errors), `n` values.
    pub fn get_continuous(&mut self, func: &str, what: Quantity, n: usize) -> Result<Vec<f64>, Status> {
        if !self.exchange_allowed(func, Self::EXCHANGE_GET_PHASES) {
            return Err(Status::Error);
        }
        let expected = if what == Quantity::EventIndicators { 1 } else { self.states_len() };
        self.check_count(func, what.name(), n, expected)?;
        let values = match what {
            Quantity::States => self.model.continuous_states(),
            Quantity::Derivatives => self.model.continuous_derivatives(),
            Quantity::Nominals => self.model.continuous_nominals(),
            Quantity::EventIndicators => self.model.film_limit_margin().map(|m| vec![m]),
        };
        let values = values.map_err(|e| self.error(&format!("{func}: {e}")))?;
        if let Some(k) = values.iter().position(|v| !v.is_finite()) {
            let names = self.model.continuous_names();
            let name = if what == Quantity::EventIndicators { "film_limit_margin" } else { names[k].as_str() };
            return Err(self.error(&format!("{func}: {} of {name} is {} (not finite)", what.name(), values[k])));
        }
        Ok(values)
    }

    /// A directional-derivative request of state derivatives with respect to states (the
    /// Jacobian): any known that is a state or unknown that is a derivative makes it one.
    pub(crate) fn is_state_jacobian_request(&self, knowns: &[u32], unknowns: &[u32]) -> bool {
        let state = |vr: &u32| matches!(self.variable(*vr).map(|v| v.field), Some(Field::Output(o)) if Continuous::of_output(o).is_some());
        let derivative = |vr: &u32| matches!(self.variable(*vr).map(|v| v.field), Some(Field::Derivative(_)));
        knowns.iter().any(state) || unknowns.iter().any(derivative)
    }

    /// `sensitivity = (∂ẋ/∂x) seed` for derivative unknowns and state knowns, from the system
    /// Jacobian (pad film matrices, massless rates condensed).
    pub(crate) fn state_directional_derivative(
        &mut self,
        func: &str,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        n_out: usize,
    ) -> Result<Vec<f64>, Status> {
        let pads = self.model.setup.pads;
        // Each variable's entries in the state vector (an FMI 3 array: one per pad).
        let indices = |inst: &mut Instance, vrs: &[u32], derivative: bool| -> Result<Vec<usize>, Status> {
            let mut out = Vec::new();
            for &vr in vrs {
                let Some(v) = inst.variable(vr).cloned() else {
                    return Err(inst.error(&format!("{func}: no variable with value reference {vr}")));
                };
                let c = match v.field {
                    Field::Derivative(c) if derivative => c,
                    Field::Output(o) if !derivative && Continuous::of_output(o).is_some() => {
                        Continuous::of_output(o).expect("checked")
                    }
                    _ => {
                        let want = if derivative { "a state derivative der(...)" } else { "a continuous state" };
                        return Err(inst.error(&format!(
                            "{func}: {} is not {want}: Model Exchange directional derivatives are those of the state derivatives with respect to the states",
                            v.name
                        )));
                    }
                };
                match v.pad {
                    Some(p) => out.push(c.index(p, pads)),
                    None if c.per_pad() => out.extend((0..pads).map(|p| c.index(p, pads))),
                    None => out.push(c.index(0, pads)),
                }
            }
            Ok(out)
        };
        let rows = indices(self, unknowns, true)?;
        let cols = indices(self, knowns, false)?;
        if seed.len() != cols.len() {
            return Err(self.error(&format!("{func}: {} seed values for {} known values", seed.len(), cols.len())));
        }
        if rows.len() != n_out {
            return Err(self.error(&format!("{func}: {n_out} sensitivity values for {} unknown values", rows.len())));
        }
        let n = self.states_len();
        let jac = self.model.continuous_jacobian().map_err(|e| self.error(&format!("{func}: {e}")))?;
        let out: Vec<f64> =
            rows.iter().map(|&r| cols.iter().zip(seed).map(|(&c, s)| jac[r * n + c] * s).sum()).collect();
        if let Some(v) = out.iter().find(|v| !v.is_finite()) {
            return Err(self.error(&format!("{func}: a sensitivity is {v} (not finite)")));
        }
        Ok(out)
    }
}

/// What [`Instance::get_continuous`] reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    States,
    Derivatives,
    Nominals,
    EventIndicators,
}

impl Quantity {
    fn name(self) -> &'static str {
        match self {
            Quantity::States => "continuous states",
            Quantity::Derivatives => "state derivatives",
            Quantity::Nominals => "nominal values of the states",
            Quantity::EventIndicators => "event indicators",
        }
    }
}
