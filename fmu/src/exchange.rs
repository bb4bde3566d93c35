//! Model Exchange in the shared FMI layer: the call-order state machine of FMI 2.0.4 section 3.2
//! and FMI 3.0 section 3.2 (Instantiated, InitializationMode, EventMode, ContinuousTimeMode,
//! Terminated) and the functions a host's integrator calls. `fmi2` and `fmi3` translate C types
//! to these; the model evaluates ([`FmuModel`]'s Model Exchange hooks).
//!
//! The only events are terminal ([`FmuModel::terminal_event`]; the bearing's is the film limit:
//! its event indicator `film_limit_margin` falls through 0 where a co-simulation step would
//! stop): the host then enters event mode, and NewDiscreteStates / UpdateDiscreteStates ends the
//! simulation (terminateSimulation) with the model's message. The instance then refuses to
//! continue in continuous time.

use crate::instance::{Instance, Phase};
use crate::logger::{DISCARD, Status};
use crate::model_interface::{FmuModel, StateRole};

/// What NewDiscreteStates / UpdateDiscreteStates tells the host.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiscreteUpdate {
    /// A terminal event has been reached: the host must terminate.
    pub terminate: bool,
}

impl<M: FmuModel> Instance<M> {
    /// Refuse Model Exchange calls on a co-simulation instance.
    fn exchange_allowed(&mut self, func: &str, phases: &[Phase]) -> bool {
        if !self.exchange {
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

    /// NewDiscreteStates (FMI 2) / UpdateDiscreteStates (FMI 3): no discrete states; at a
    /// terminal event the host is asked to terminate, with the reason logged.
    pub fn new_discrete_states(&mut self, func: &str) -> Result<DiscreteUpdate, Status> {
        if !self.exchange_allowed(func, &[Phase::EventMode]) {
            return Err(Status::Error);
        }
        self.check_terminal_event(func)?;
        Ok(DiscreteUpdate { terminate: self.terminated })
    }

    /// Ask the model whether its run has ended; the first time it has, log why and ask to
    /// terminate.
    fn check_terminal_event(&mut self, func: &str) -> Result<(), Status> {
        let time = self.time();
        let ended = self.model.terminal_event(time).map_err(|e| self.error(&format!("{func}: {e}")))?;
        if let Some(why) = ended
            && !self.terminated
        {
            self.terminated = true;
            self.log.log(Status::Discard, DISCARD, &format!("{func}: {why}"));
        }
        Ok(())
    }

    /// EnterContinuousTimeMode: from event mode, unless a terminal event ended the simulation.
    pub fn enter_continuous_time_mode(&mut self, func: &str) -> Status {
        if !self.exchange_allowed(func, &[Phase::EventMode]) {
            return Status::Error;
        }
        if self.terminated {
            return self.error(&format!(
                "{func}: the simulation has ended at {} (t = {} s): call Terminate",
                M::TERMINAL_EVENT,
                self.time()
            ));
        }
        self.phase = Phase::ContinuousTime;
        Status::Ok
    }

    /// CompletedIntegratorStep: past a terminal event the host is asked to terminate (the model
    /// should answer it cheaply: completedIntegratorStepNotNeeded).
    pub fn completed_integrator_step(&mut self, func: &str) -> Result<DiscreteUpdate, Status> {
        if !self.exchange_allowed(func, &[Phase::ContinuousTime]) {
            return Err(Status::Error);
        }
        self.check_terminal_event(func)?;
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
        if !self.exchange {
            return Err(self.error(&format!("{func}: this instance was instantiated for co-simulation")));
        }
        Ok((self.model.continuous_len(), self.model.event_indicator_count()))
    }

    /// Check the host's count of states `n` against the FMU's.
    fn check_count(&mut self, func: &str, what: &str, n: usize, expected: usize) -> Result<(), Status> {
        if n != expected {
            return Err(self.error(&format!("{func}: {n} {what}; this FMU has {expected}")));
        }
        Ok(())
    }

    fn states_len(&self) -> usize {
        self.model.continuous_len()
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
                "{func}: the simulation has ended at {} (t = {} s): call Terminate",
                M::TERMINAL_EVENT,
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
        let expected =
            if what == Quantity::EventIndicators { self.model.event_indicator_count() } else { self.states_len() };
        self.check_count(func, what.name(), n, expected)?;
        let values = match what {
            Quantity::States => self.model.continuous_states(),
            Quantity::Derivatives => self.model.continuous_derivatives(),
            Quantity::Nominals => self.model.continuous_nominals(),
            Quantity::EventIndicators => self.model.event_indicators(),
        };
        let values = values.map_err(|e| self.error(&format!("{func}: {e}")))?;
        if values.len() != expected {
            return Err(self.error(&format!(
                "{func}: the model gave {} {}, not {expected}",
                values.len(),
                what.name()
            )));
        }
        if let Some(k) = values.iter().position(|v| !v.is_finite()) {
            let names = if what == Quantity::EventIndicators {
                self.model.event_indicator_names()
            } else {
                self.model.continuous_names()
            };
            let name = names.get(k).map_or("?", String::as_str);
            return Err(self.error(&format!("{func}: {} of {name} is {} (not finite)", what.name(), values[k])));
        }
        Ok(values)
    }

    /// A directional-derivative request of state derivatives with respect to states (the
    /// Jacobian): any known that is a state or unknown that is a derivative makes it one.
    pub(crate) fn is_state_jacobian_request(&self, knowns: &[u32], unknowns: &[u32]) -> bool {
        let role = |vr: &u32| self.variable(*vr).and_then(|v| self.model.state_entries(v)).map(|(r, _)| r);
        knowns.iter().any(|vr| role(vr) == Some(StateRole::State))
            || unknowns.iter().any(|vr| role(vr) == Some(StateRole::Derivative))
    }

    /// `sensitivity = (∂ẋ/∂x) seed` for derivative unknowns and state knowns, from the model's
    /// Jacobian ([`FmuModel::continuous_jacobian`]).
    pub(crate) fn state_directional_derivative(
        &mut self,
        func: &str,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        n_out: usize,
    ) -> Result<Vec<f64>, Status> {
        // Each variable's entries in the state vector (an FMI 3 array: one per element).
        let indices = |inst: &mut Self, vrs: &[u32], derivative: bool| -> Result<Vec<usize>, Status> {
            let mut out = Vec::new();
            for &vr in vrs {
                let Some(v) = inst.variable(vr).cloned() else {
                    return Err(inst.error(&format!("{func}: no variable with value reference {vr}")));
                };
                let want = if derivative { StateRole::Derivative } else { StateRole::State };
                match inst.model.state_entries(&v) {
                    Some((role, entries)) if role == want => out.extend(entries),
                    _ => {
                        let want = if derivative { "a state derivative der(...)" } else { "a continuous state" };
                        return Err(inst.error(&format!(
                            "{func}: {} is not {want}: Model Exchange directional derivatives are those of the state derivatives with respect to the states",
                            v.name
                        )));
                    }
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
