//! The shared FMI layer: one [`Instance`] per instantiation, the call-order state machine,
//! value-reference lookup, the experiment and the FMU state. `fmi2` and `fmi3` only translate C
//! types to these calls, inside the guard of [`crate::guard`].
//!
//! The layer is generic over its model ([`FmuModel`]): it knows variables, values, steps, time
//! and FMU states, and nothing of what the model simulates (the bearing is
//! [`crate::model::Model`], bound to the exports once, as [`crate::Exported`]).

use std::collections::HashMap;
use std::ffi::{CString, c_char};
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::logger::{DISCARD, ERROR, EVENTS, LOG_CATEGORIES, Logger, Status, WARNING};
use crate::model_interface::{
    Accessor, Causality, FmuModel, ModelSnapshot, Notice, Resources, StepStop, Type, Variable, Version,
};

/// Where an instance is in its life (the union of the FMI 2 and FMI 3 co-simulation states we use).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Phase {
    Instantiated,
    Initialization,
    Stepping,
    /// Model Exchange: discrete changes (the start, a terminal event).
    EventMode,
    /// Model Exchange: the host integrates the continuous states.
    ContinuousTime,
    /// A step stopped early (the model left its valid range, or reached its work bound): state
    /// and outputs of the last good time.
    Discarded,
    Terminated,
    Error,
}

/// An FMU state handed to the host: the model's snapshot `S` and the instance's own bookkeeping
/// (phase, experiment), everything that shapes the future.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FmuState<S> {
    pub guid: String,
    pub phase: Phase,
    /// The experiment a host set up (FMI 2 SetupExperiment), applied at
    /// EnterInitializationMode: part of a state saved before it.
    pub experiment: Experiment,
    pub start_time: f64,
    /// The FMU's time ([`Instance::time`]) when saved.
    pub time: f64,
    pub stop_time: Option<f64>,
    pub terminated: bool,
    pub snapshot: S,
}

pub struct Instance<M: FmuModel> {
    pub version: Version,
    pub guid: String,
    pub log: Logger,
    pub phase: Phase,
    /// The phase the instance was in when a call failed (set with [`Phase::Error`]): a state
    /// saved in the error state (FMI 2 allows it) is the state of that phase, which the failed
    /// call did not change.
    pub before_error: Phase,
    pub model: M,
    /// Instantiated for Model Exchange (otherwise co-simulation).
    pub exchange: bool,
    pub vars: Vec<Variable<M::Field>>,
    by_vr: HashMap<u32, usize>,
    /// All values of the table (arrays counted per element): no request can need more.
    total_values: usize,
    pub start_time: f64,
    /// The time the last step reached as the host counts it (currentCommunicationPoint +
    /// communicationStepSize), with the model time it was reached at: see [`Instance::time`].
    pub(crate) clock: Option<(f64, f64)>,
    pub stop_time: Option<f64>,
    /// The simulation requested termination (FMI 2 fmi2Terminated, FMI 3 terminateSimulation).
    pub terminated: bool,
    /// FMI 2 fmi2SetupExperiment arguments (checked when given), used at fmi2EnterInitializationMode.
    pub experiment: Experiment,
    /// Strings handed to the host by the last GetString (valid until the next call).
    strings: Vec<std::ffi::CString>,
}

/// The experiment a host sets up: tolerance, start and stop time.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Experiment {
    pub tolerance: Option<f64>,
    pub start: f64,
    pub stop: Option<f64>,
}

impl Experiment {
    /// Checked: finite start, stop after it, a tolerance within the model's bounds
    /// ([`FmuModel::TOLERANCE_RANGE`]: the host's replaces the model's own).
    pub fn new<M: FmuModel>(tolerance: Option<f64>, start: f64, stop: Option<f64>) -> Result<Self, String> {
        if !start.is_finite() {
            return Err(format!("startTime {start} is not finite"));
        }
        if let Some(s) = stop
            && !(s.is_finite() && s >= start)
        {
            return Err(format!("stopTime {s}: allowed a finite time >= startTime {start}"));
        }
        let (lo, hi) = M::TOLERANCE_RANGE;
        if let Some(t) = tolerance
            && !(t >= lo && t <= hi)
        {
            let name = M::TOLERANCE_NAME;
            return Err(format!("tolerance {t}: allowed {lo:e} to {hi} (the bounds of {name})"));
        }
        Ok(Experiment { tolerance, start, stop })
    }
}

impl<M: FmuModel> Instance<M> {
    /// An experiment checked against this model's tolerance bounds (see [`Experiment::new`]).
    pub fn experiment(tolerance: Option<f64>, start: f64, stop: Option<f64>) -> Result<Experiment, String> {
        Experiment::new::<M>(tolerance, start, stop)
    }

    /// Create an instance, or log why not and return None.
    pub fn create(
        version: Version,
        name: Option<&str>,
        token: Option<&str>,
        resources: Result<std::path::PathBuf, String>,
        log: Logger,
        model_exchange: bool,
    ) -> Option<Box<Self>> {
        let fail = |msg: String| {
            log.log(Status::Error, ERROR, &format!("instantiate: {msg}"));
            None
        };
        match name {
            Some(n) if !n.is_empty() => {}
            _ => return fail("the instance name is empty or NULL".into()),
        }
        let dir = match resources {
            Ok(d) => d,
            Err(e) => return fail(e),
        };
        let Resources { mut model, version: packaged, guid, exchange_refusal } = match M::load(Path::new(&dir)) {
            Ok(r) => r,
            Err(e) => return fail(e),
        };
        if packaged != version {
            return fail(format!("the resources are those of an FMI {packaged:?} FMU"));
        }
        let word = if version == Version::Fmi2 { "GUID" } else { "instantiationToken" };
        match token {
            Some(t) if t == guid => {}
            Some(t) => {
                return fail(format!(
                    "wrong {word} {t:?}: this FMU's is {guid:?} (modelDescription.xml and binary/resources do not belong together)"
                ));
            }
            None => return fail(format!("{word} is NULL")),
        }
        if model_exchange && let Some(why) = exchange_refusal {
            return fail(format!("this FMU supports co-simulation only: {why}"));
        }
        let vars = model.variables();
        let by_vr = vars.iter().enumerate().map(|(i, v)| (v.vr, i)).collect();
        let total_values = vars.iter().map(|v| v.count).sum();
        model.set_exchange(model_exchange);
        let inst = Box::new(Instance {
            version,
            guid,
            log,
            phase: Phase::Instantiated,
            before_error: Phase::Instantiated,
            model,
            exchange: model_exchange,
            vars,
            by_vr,
            total_values,
            start_time: 0.0,
            clock: None,
            stop_time: None,
            terminated: false,
            experiment: Experiment { tolerance: None, start: 0.0, stop: None },
            strings: Vec::new(),
        });
        inst.event(&format!(
            "instantiated for {}: {}",
            if model_exchange { "Model Exchange" } else { "co-simulation" },
            inst.model.summary()
        ));
        Some(inst)
    }

    /// FreeInstance: the model flushes what it writes outside, then everything is dropped.
    pub fn free(self) {
        self.model.flush();
    }

    /// Log a model's notices.
    fn notify(&self, notices: &[Notice]) {
        for n in notices {
            match n {
                Notice::Event(m) => self.event(m),
                Notice::Warning(m) => self.warning(m),
            }
        }
    }

    pub fn error(&mut self, msg: &str) -> Status {
        self.log.log(Status::Error, ERROR, msg);
        Status::Error
    }

    pub fn warning(&self, msg: &str) {
        self.log.log(Status::Warning, WARNING, msg);
    }

    pub fn event(&self, msg: &str) {
        self.log.log(Status::Ok, EVENTS, msg);
    }

    /// Check the call order; logs and returns false when `func` is not allowed now.
    pub fn allowed(&mut self, func: &str, phases: &[Phase]) -> bool {
        if phases.contains(&self.phase) {
            return true;
        }
        let msg = format!("{func} is not allowed in the {:?} state (allowed in: {phases:?})", self.phase);
        self.error(&msg);
        false
    }

    /// Where getters are allowed: FMI 2.0.4 section 4.2.4 (not in Instantiated); FMI 3.0 also
    /// in Instantiated, where they return the start values (section 2.3.2).
    pub fn get_phases(&self) -> &'static [Phase] {
        use Phase::*;
        match self.version {
            Version::Fmi2 => &[Initialization, Stepping, EventMode, ContinuousTime, Discarded, Terminated, Error],
            Version::Fmi3 => {
                &[Instantiated, Initialization, Stepping, EventMode, ContinuousTime, Discarded, Terminated, Error]
            }
        }
    }

    /// Where setters of parameters and inputs are allowed.
    pub const SET_PHASES: &'static [Phase] =
        &[Phase::Instantiated, Phase::Initialization, Phase::Stepping, Phase::EventMode, Phase::ContinuousTime];

    /// After ExitInitializationMode: parameters are fixed.
    fn running(&self) -> bool {
        matches!(self.phase, Phase::Stepping | Phase::EventMode | Phase::ContinuousTime)
    }

    /// A getter or setter of a type this FMU has no variables of: an empty request follows the
    /// state machine like any other (Error where the call is not allowed), any other is an error.
    pub fn no_variables(&mut self, func: &str, set: bool, n: usize, what: &str) -> Status {
        let phases = if set { Self::SET_PHASES } else { self.get_phases() };
        if !self.allowed(func, phases) {
            return Status::Error;
        }
        if n == 0 { Status::Ok } else { self.error(&format!("{func}: this FMU has no {what} variables")) }
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Status {
        // Check every name before changing anything.
        if let Some(c) = categories.iter().find(|c| !LOG_CATEGORIES.iter().any(|(n, _)| n == *c)) {
            let names: Vec<&str> = LOG_CATEGORIES.iter().map(|c| c.0).collect();
            return self.error(&format!("unknown log category {c:?}; allowed: {names:?}"));
        }
        self.log.on = on;
        if categories.is_empty() {
            self.log.categories = [on; 5];
            // Errors stay visible unless asked for by name.
            self.log.categories[ERROR] = true;
            self.log.categories[DISCARD] = true;
            return Status::Ok;
        }
        for c in categories {
            if let Some(i) = LOG_CATEGORIES.iter().position(|(n, _)| n == c) {
                self.log.categories[i] = on;
            }
        }
        Status::Ok
    }

    /// FMI 2 fmi2SetupExperiment: checked now, applied at fmi2EnterInitializationMode.
    pub fn setup_experiment(&mut self, func: &str, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> Status {
        if !self.allowed(func, &[Phase::Instantiated]) {
            return Status::Error;
        }
        match Self::experiment(tolerance, start, stop) {
            Ok(e) => {
                self.experiment = e;
                Status::Ok
            }
            Err(e) => self.error(&format!("{func}: {e}")),
        }
    }

    pub fn enter_initialization(&mut self, func: &str, e: Result<Experiment, String>) -> Status {
        if !self.allowed(func, &[Phase::Instantiated]) {
            return Status::Error;
        }
        let e = match e {
            Ok(e) => e,
            Err(msg) => return self.error(&format!("{func}: {msg}")),
        };
        self.model.enter_initialization(e.tolerance);
        self.start_time = e.start;
        self.clock = None;
        self.stop_time = e.stop;
        self.phase = Phase::Initialization;
        Status::Ok
    }

    pub fn exit_initialization(&mut self, func: &str) -> Status {
        if !self.allowed(func, &[Phase::Initialization]) {
            return Status::Error;
        }
        match self.model.exit_initialization(func) {
            Ok(notices) => {
                self.notify(&notices);
                // Model Exchange starts in event mode (FMI 2.0.4 section 3.2.3, FMI 3.0 section 3.2).
                self.phase = if self.exchange { Phase::EventMode } else { Phase::Stepping };
                Status::Ok
            }
            Err(e) => self.error(&format!("{func}: initialisation failed: {e}")),
        }
    }

    pub fn terminate(&mut self, func: &str) -> Status {
        if !self.allowed(func, &[Phase::Stepping, Phase::EventMode, Phase::ContinuousTime, Phase::Discarded]) {
            return Status::Error;
        }
        self.model.flush();
        let notices = self.model.terminate(func);
        self.notify(&notices);
        self.phase = Phase::Terminated;
        Status::Ok
    }

    pub fn reset(&mut self) -> Status {
        self.model.flush();
        self.model.reset();
        self.phase = Phase::Instantiated;
        self.terminated = false;
        self.start_time = 0.0;
        self.clock = None;
        self.stop_time = None;
        self.experiment = Experiment { tolerance: None, start: 0.0, stop: None };
        self.event("reset to the instantiated state with the start values");
        Status::Ok
    }

    /// Current time of the FMU: after a step, the end of the communication step as the host
    /// counts it (point + h, which the next step must start from); otherwise (initialised,
    /// discarded within a step) the start time plus the model's time. The model counts from the
    /// start and integrates exactly h per step, so a late start time loses none of the step.
    pub fn time(&self) -> f64 {
        let model = self.model.time();
        match self.clock {
            Some((t, m)) if m == model => t,
            _ => self.start_time + model,
        }
    }

    /// The most value references (or values) one call may pass: four times the values of the
    /// table (a host may repeat a reference, but no request needs more).
    pub fn max_request(&self) -> usize {
        4 * self.total_values.max(1)
    }

    pub(crate) fn variable(&self, vr: u32) -> Option<&Variable<M::Field>> {
        self.by_vr.get(&vr).map(|&i| &self.vars[i])
    }

    /// Look up value references of type `ty`: the number of values they hold, checked against
    /// `n_values` (FMI 3 arrays hold one per element) and the table before anything is allocated.
    fn count_values(&mut self, func: &str, acc: Accessor, vrs: &[u32], n_values: usize) -> Result<usize, Status> {
        let max = self.max_request();
        if vrs.len() > max || n_values > max {
            return Err(self
                .error(&format!("{func}: {} value references, {n_values} values: at most {max} at once", vrs.len())));
        }
        let mut total = 0usize;
        for &vr in vrs {
            let Some(v) = self.variable(vr) else {
                return Err(self.error(&format!("{func}: no variable with value reference {vr}")));
            };
            if v.ty.accessor(self.version) != acc {
                let msg = format!("{func}: {} (value reference {vr}) is not of this type", v.name);
                return Err(self.error(&msg));
            }
            total += v.count;
            if total > n_values {
                break;
            }
        }
        if total != n_values {
            return Err(self.error(&format!(
                "{func}: nValues {n_values} does not match the values of the {} variables requested",
                vrs.len()
            )));
        }
        Ok(total)
    }

    /// Get values of the given type; FMI 3 arrays give `count` values each. Outputs that are not
    /// finite are an error (the model left its valid range), never a value.
    pub fn get(&mut self, func: &str, acc: Accessor, vrs: &[u32], n_values: usize) -> Result<Vec<f64>, Status> {
        if !self.allowed(func, self.get_phases()) {
            return Err(Status::Error);
        }
        let total = self.count_values(func, acc, vrs, n_values)?;
        let mut fields = Vec::with_capacity(total);
        let mut independent = Vec::with_capacity(total);
        for &vr in vrs {
            let v = self.variable(vr).expect("counted above");
            for e in 0..v.count {
                fields.push((v.field, v.element.unwrap_or(e)));
                independent.push(v.causality == Causality::Independent);
            }
        }
        let mut out = vec![0.0; total];
        if let Err(e) = self.model.get(&fields, &mut out) {
            return Err(self.error(&format!("{func}: {e}")));
        }
        let time = self.time();
        for (o, _) in out.iter_mut().zip(&independent).filter(|(_, t)| **t) {
            *o = time;
        }
        if let Some(k) = out.iter().position(|v| !v.is_finite()) {
            let name = self.vars.iter().find(|v| v.field == fields[k].0).map_or("?", |v| v.name.as_str()).to_string();
            return Err(
                self.error(&format!("{func}: {name} is {} (not finite): the model left its valid range", out[k]))
            );
        }
        Ok(out)
    }

    /// Set values of the given type, checked as a whole: a refused call changes nothing.
    pub fn set(&mut self, func: &str, acc: Accessor, vrs: &[u32], values: &[f64]) -> Status {
        if !self.allowed(func, Self::SET_PHASES) {
            return Status::Error;
        }
        if values.len() != vrs.len() {
            return self.error(&format!(
                "{func}: nValues {} for {} scalar variables (only scalars can be set)",
                values.len(),
                vrs.len()
            ));
        }
        let mut batch = Vec::with_capacity(vrs.len());
        for (&vr, &x) in vrs.iter().zip(values) {
            let Some(v) = self.variable(vr) else {
                return self.error(&format!("{func}: no variable with value reference {vr}"));
            };
            if v.ty.accessor(self.version) != acc {
                let msg = format!("{func}: {} (value reference {vr}) is not of this type", v.name);
                return self.error(&msg);
            }
            let refusal = match v.causality {
                Causality::Parameter if self.running() => {
                    Some(format!("{func}: {} is a fixed parameter: set it before ExitInitializationMode", v.name))
                }
                Causality::Parameter | Causality::Input => None,
                c => Some(format!("{func}: {} is an {c:?} and cannot be set", v.name)),
            };
            if let Some(msg) = refusal {
                return self.error(&msg);
            }
            batch.push((v.field, v.name.clone(), x));
        }
        let named: Vec<(M::Field, &str, f64)> = batch.iter().map(|(f, n, x)| (*f, n.as_str(), *x)).collect();
        match self.model.set(&named) {
            Ok(()) => Status::Ok,
            Err(e) => self.error(&format!("{func}: {e}")),
        }
    }

    /// String values (the pointers stay valid until the next call on this instance).
    pub fn get_strings(&mut self, func: &str, vrs: &[u32]) -> Result<Vec<*const c_char>, Status> {
        if !self.allowed(func, self.get_phases()) {
            return Err(Status::Error);
        }
        let mut out = Vec::with_capacity(vrs.len().min(self.vars.len()));
        for &vr in vrs {
            match self.variable(vr) {
                Some(v) if v.ty == Type::Str => {
                    out.push(CString::new(self.model.get_string(v.field).replace('\0', "")).unwrap_or_default())
                }
                Some(v) => {
                    let msg = format!("{func}: {} (value reference {vr}) is not a String", v.name);
                    return Err(self.error(&msg));
                }
                None => return Err(self.error(&format!("{func}: no variable with value reference {vr}"))),
            }
        }
        self.strings = out;
        Ok(self.strings.iter().map(|c| c.as_ptr()).collect())
    }

    pub fn set_strings(&mut self, func: &str, vrs: &[u32], values: &[&str]) -> Status {
        // Allowed where the numeric setters are (an empty request in step mode is Ok); the one
        // String is a fixed parameter, refused by name after initialisation.
        if !self.allowed(func, Self::SET_PHASES) {
            return Status::Error;
        }
        // Check all, then apply all.
        let mut fields = Vec::with_capacity(vrs.len().min(self.vars.len()));
        for &vr in vrs {
            let Some(v) = self.variable(vr) else {
                return self.error(&format!("{func}: no variable with value reference {vr}"));
            };
            if v.ty != Type::Str {
                let msg = format!("{func}: {} is not a String", v.name);
                return self.error(&msg);
            }
            if self.running() {
                let msg = format!("{func}: {} is a fixed parameter: set it before ExitInitializationMode", v.name);
                return self.error(&msg);
            }
            fields.push((v.field, v.name.clone()));
        }
        for ((field, name), value) in fields.iter().zip(values) {
            if let Err(e) = self.model.check_string(*field, name, value) {
                return self.error(&format!("{func}: {e}"));
            }
        }
        for ((field, name), value) in fields.iter().zip(values) {
            if let Err(e) = self.model.set_string(*field, name, value) {
                return self.error(&format!("{func}: {e}"));
            }
        }
        Status::Ok
    }

    /// FMI 2 input derivatives, of the inputs and orders the model takes
    /// ([`FmuModel::check_input_derivative`]). Allowed where inputs are set (FMI 2.0.4 section
    /// 4.2.4: Instantiated too).
    pub fn set_input_derivatives(&mut self, func: &str, vrs: &[u32], orders: &[i32], values: &[f64]) -> Status {
        if !self.allowed(func, Self::SET_PHASES) {
            return Status::Error;
        }
        let mut batch = Vec::with_capacity(vrs.len().min(self.vars.len()));
        for ((&vr, &order), &v) in vrs.iter().zip(orders).zip(values) {
            let Some(var) = self.variable(vr) else {
                return self.error(&format!("{func}: no variable with value reference {vr}"));
            };
            if let Err(e) = self.model.check_input_derivative(var.field, &var.name, order) {
                return self.error(&format!("{func}: {e}"));
            }
            batch.push((var.field, v));
        }
        match self.model.set_input_derivatives(&batch) {
            Err(e) => self.error(&format!("{func}: {e}")),
            Ok(()) => Status::Ok,
        }
    }

    /// One communication step.
    pub fn do_step(&mut self, func: &str, point: f64, h: f64) -> Status {
        if !self.allowed(func, &[Phase::Stepping]) {
            return Status::Error;
        }
        let now = self.time();
        if !(h.is_finite() && h > 0.0) {
            return self.error(&format!("{func}: communicationStepSize {h} must be finite and > 0"));
        }
        if !(point.is_finite() && (point - now).abs() <= 1e-9 * now.abs().max(1.0)) {
            return self.error(&format!("{func}: currentCommunicationPoint {point} is not the current time {now}"));
        }
        let end = point + h;
        if let Some(stop) = self.stop_time
            && end > stop + 1e-9 * stop.abs().max(1.0)
        {
            return self.error(&format!("{func}: the step to {end} passes the stop time {stop}"));
        }
        let discard = |inst: &mut Self, time: f64, reason: &str, terminate: bool| {
            inst.phase = Phase::Discarded;
            inst.terminated = terminate;
            let t = inst.start_time + time;
            let next = if terminate {
                "the FMU asks to terminate"
            } else {
                "restore a state saved before (GetFMUstate) to retry with a shorter step, or terminate"
            };
            inst.log.log(
                Status::Discard,
                DISCARD,
                &format!(
                    "{func}: {reason}; stopped at t = {t} s (lastSuccessfulTime), the last good state is kept; {next}"
                ),
            );
            Status::Discard
        };
        // Exactly the communication step: `end - now` would lose what the start time's last
        // digit cannot hold (at a start time of 1e12 s every 1e-4 s step advanced 1.22e-4 s).
        // The model's time counts from the start, so it keeps the step's digits.
        match self.model.step(h) {
            Ok(()) => {
                self.clock = Some((end, self.model.time()));
                Status::Ok
            }
            Err(StepStop::Input(e)) => self.error(&format!("{func}: {e}")),
            Err(StepStop::Stopped { time, reason }) => discard(self, time, &reason, true),
            Err(StepStop::WorkLimit { time, reason }) => discard(self, time, &reason, false),
        }
    }

    /// The FMU state. Allowed wherever FMI allows it: from Instantiated on (FMI 2.0.4 section
    /// 4.2.4, FMI 3.0 section 2.3), and in FMI 2 in the error state too, where it is the state
    /// of the phase the failed call left unchanged. Before initialisation nothing is built: the
    /// state holds the values the simulation is built from.
    pub fn get_state(&mut self, func: &str) -> Result<FmuState<M::Snapshot>, Status> {
        use Phase::*;
        let phases: &[Phase] = match self.version {
            Version::Fmi2 => {
                &[Instantiated, Initialization, Stepping, EventMode, ContinuousTime, Discarded, Terminated, Error]
            }
            Version::Fmi3 => {
                &[Instantiated, Initialization, Stepping, EventMode, ContinuousTime, Discarded, Terminated]
            }
        };
        if !self.allowed(func, phases) {
            return Err(Status::Error);
        }
        let phase = if self.phase == Error { self.before_error } else { self.phase };
        let snapshot = match phase {
            Instantiated => self.model.snapshot(false),
            // What exists (a getter may have built it), without building or evaluating
            // anything: the pending inputs are part of the state.
            Initialization => self.model.snapshot(true),
            // Inputs set before the failed call are applied first, as a getter here applies
            // them: the integrator memory is that of the inputs the simulation saw, and a state
            // holding it with other inputs is refused when restored (its outputs are not what
            // the model gives with them). If they cannot be applied, the state as it is.
            _ if self.phase == Error => {
                let _ = self.model.update();
                self.model.snapshot(true)
            }
            _ => {
                if let Err(e) = self.model.update() {
                    return Err(self.error(&format!("{func}: {e}")));
                }
                self.model.snapshot(true)
            }
        };
        if snapshot.time().is_none() && !matches!(phase, Instantiated | Initialization) {
            return Err(self.error(&format!("{func}: the {phase:?} instance has no simulation to save")));
        }
        Ok(FmuState {
            guid: self.guid.clone(),
            phase,
            experiment: self.experiment,
            start_time: self.start_time,
            time: self.time(),
            stop_time: self.stop_time,
            terminated: self.terminated,
            snapshot,
        })
    }

    /// Restore a state, with the phase it was saved in (a terminated instance continues from
    /// a state saved before it terminated, as the FMI Reference FMUs allow: the state includes
    /// the position in the state machine). After an error the simulation is rebuilt from the
    /// state's parameters, so nothing of the failed one survives.
    pub fn set_state(&mut self, func: &str, s: &FmuState<M::Snapshot>) -> Status {
        use Phase::*;
        let phases = [Instantiated, Initialization, Stepping, EventMode, ContinuousTime, Discarded, Terminated, Error];
        if !self.allowed(func, &phases) {
            return Status::Error;
        }
        if let Err(e) = self.check_state(s) {
            return self.error(&format!("{func}: {e}"));
        }
        if let Err(e) = self.model.restore(&s.snapshot, self.phase == Error) {
            return self.error(&format!("{func}: {e}"));
        }
        self.phase = s.phase;
        self.experiment = s.experiment;
        self.start_time = s.start_time;
        self.clock = Some((s.time, self.model.time()));
        self.stop_time = s.stop_time;
        self.terminated = s.terminated;
        self.event(&format!("state restored at t = {}", self.time()));
        Status::Ok
    }

    /// A state from outside (deserialised, or handed back) that this instance can take.
    fn check_state(&self, s: &FmuState<M::Snapshot>) -> Result<(), String> {
        if s.guid != self.guid {
            return Err(format!("the state belongs to another FMU (GUID {})", s.guid));
        }
        if s.phase == Phase::Error {
            return Err("a state in the Error phase is never saved (the phase before the error is)".into());
        }
        let exchange_phase = matches!(s.phase, Phase::EventMode | Phase::ContinuousTime);
        let cosim_phase = matches!(s.phase, Phase::Stepping | Phase::Discarded);
        if (exchange_phase && !self.exchange) || (cosim_phase && self.exchange) {
            let this = if self.exchange { "Model Exchange" } else { "co-simulation" };
            return Err(format!(
                "a state in the {:?} phase belongs to another interface than this {this} instance",
                s.phase
            ));
        }
        if s.snapshot.time().is_none() && !matches!(s.phase, Phase::Instantiated | Phase::Initialization) {
            return Err(format!("a state in the {:?} phase holds its simulation's state", s.phase));
        }
        if s.phase == Phase::Instantiated && (s.snapshot.time().is_some() || s.snapshot.started()) {
            return Err("a state saved before initialisation holds no simulation".into());
        }
        let e = s.experiment;
        Self::experiment(e.tolerance, e.start, e.stop).map_err(|m| format!("experiment: {m}"))?;
        if !s.start_time.is_finite() {
            return Err(format!("startTime {} is not finite", s.start_time));
        }
        if let Some(stop) = s.stop_time
            && !(stop.is_finite() && stop >= s.start_time)
        {
            return Err(format!("stopTime {stop} is not after startTime {}", s.start_time));
        }
        self.model.check_snapshot(&s.snapshot)?;
        // The host's count of the time, within the round-off of the model's.
        let model = s.start_time + s.snapshot.time().unwrap_or(0.0);
        if !(s.time.is_finite() && (s.time - model).abs() <= 1e-9 * model.abs().max(1.0)) {
            return Err(format!("time {} is not the state's time {model}", s.time));
        }
        Ok(())
    }

    pub fn serialize(&mut self, s: &FmuState<M::Snapshot>) -> Vec<u8> {
        serde_json::to_vec(s).expect("serialisable")
    }

    pub fn deserialize(&mut self, func: &str, bytes: &[u8]) -> Result<FmuState<M::Snapshot>, Status> {
        let s: FmuState<M::Snapshot> =
            serde_json::from_slice(bytes).map_err(|e| self.error(&format!("{func}: not a tiltpad FMU state ({e})")))?;
        self.check_state(&s).map_err(|e| self.error(&format!("{func}: {e}")))?;
        Ok(s)
    }

    /// `sensitivity = J · seed` for outputs `unknowns` and inputs `knowns`.
    pub fn directional_derivative(
        &mut self,
        func: &str,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        n_out: usize,
    ) -> Result<Vec<f64>, Status> {
        use Phase::*;
        if !self.allowed(func, &[Initialization, Stepping, EventMode, ContinuousTime, Discarded, Terminated]) {
            return Err(Status::Error);
        }
        if self.exchange && self.is_state_jacobian_request(knowns, unknowns) {
            return self.state_directional_derivative(func, unknowns, knowns, seed, n_out);
        }
        let mut known = Vec::with_capacity(knowns.len().min(self.vars.len()));
        for &vr in knowns {
            match self.variable(vr).map(|v| (v.field, v.causality, v.name.clone())) {
                Some((i, Causality::Input, _)) => known.push(i),
                Some((_, _, name)) => return Err(self.error(&format!("{func}: known {name} is not an input"))),
                None => return Err(self.error(&format!("{func}: no variable with value reference {vr}"))),
            }
        }
        if seed.len() != known.len() {
            return Err(self.error(&format!("{func}: {} seed values for {} knowns", seed.len(), known.len())));
        }
        let mut unknown = Vec::with_capacity(unknowns.len().min(self.vars.len()));
        let mut total = 0usize;
        for &vr in unknowns {
            match self.variable(vr).map(|v| (v.field, v.causality, v.element, v.count, v.name.clone())) {
                Some((o, Causality::Output, element, count, _)) => {
                    total += count;
                    unknown.push((o, element, count));
                }
                Some((_, _, _, _, name)) => {
                    return Err(self.error(&format!("{func}: unknown {name} is not an output")));
                }
                None => return Err(self.error(&format!("{func}: no variable with value reference {vr}"))),
            }
        }
        if total != n_out {
            return Err(self.error(&format!("{func}: {n_out} sensitivity values for {total} unknown values")));
        }
        let mut out = Vec::with_capacity(total);
        for (o, element, count) in unknown {
            for e in 0..count {
                let mut acc = 0.0;
                for (k, s) in known.iter().zip(seed) {
                    if *s == 0.0 {
                        continue;
                    }
                    match self.model.derivative(o, element.unwrap_or(e), *k) {
                        Ok(d) => acc += d * s,
                        Err(err) => return Err(self.error(&format!("{func}: {err}"))),
                    }
                }
                out.push(acc);
            }
        }
        if let Some(v) = out.iter().find(|v| !v.is_finite()) {
            return Err(self.error(&format!("{func}: a sensitivity is {v} (not finite)")));
        }
        Ok(out)
    }
}
