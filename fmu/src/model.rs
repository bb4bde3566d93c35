//! The bearing model behind the FMI layer: parameter and input values, the [`Simulation`] they
//! drive, snapshots for rollback, and directional derivatives, offered to the layer as an
//! [`FmuModel`] (the `impl` at the end of this file). Knows nothing of the C ABI or of the FMI
//! state machine.
//!
//! Every value that enters, from a setter, a restored or a deserialised state, passes the same
//! checks (`values`); a refused call changes nothing.

use std::path::Path;

use serde::{Deserialize, Serialize};
use tiltpad::config::BearingConfig;
use tiltpad::dynamics::{
    Inputs, Outputs, Rotor, RotorKind, Settings, SimError, SimState, Simulation, SpeedProfile, Tolerances,
};

use crate::model_interface::{FmuModel, ModelSnapshot, Notice, Resources, StateRole, StepStop, Variable};
use crate::setup;
use crate::values::{InputValues, Params, bad, check_value};
use crate::variables::{
    Continuous, Coupling, Field, INTEGRATOR_TYPE, Input, MODEL_TYPE, Motion, Output, Param, RELATIVE_TOLERANCE_RANGE,
    Setup, dependencies, integrator_kind, model_kind, table,
};

/// Everything that shapes the future of an instance (FMU state).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Snapshot {
    pub params: Params,
    pub inputs: InputValues,
    /// The host's tolerance (SetupExperiment / EnterInitializationMode), which replaces
    /// `relative_tolerance`.
    pub host_tolerance: Option<f64>,
    /// ExitInitializationMode has been called (speed changes no longer re-solve the start).
    pub started: bool,
    /// The speed the simulation started from.
    pub start_speed: f64,
    /// The simulation's state; None before the simulation is built (Instantiated, and
    /// Initialization before anything asked for it): it is built from the parameters then.
    pub state: Option<SimState>,
    /// Inputs set since the simulation last saw them.
    pub pending: bool,
    /// Simulation time the speed ramp starts from (when the inputs were applied).
    pub speed_from: f64,
}

pub struct Model {
    pub setup: Setup,
    config: BearingConfig,
    clearance: f64,
    pub params: Params,
    pub inputs: InputValues,
    /// A tolerance given by the host (SetupExperiment / EnterInitializationMode).
    pub host_tolerance: Option<f64>,
    /// ExitInitializationMode has been called.
    pub started: bool,
    sim: Option<Simulation>,
    /// The speed `sim` was built at.
    start_speed: f64,
    pending: bool,
    /// The force Jacobian at the current state (a host asks for it one column at a time).
    jacobian: Option<[[f64; 4]; 2]>,
    /// Model Exchange: the state derivatives at the current state and inputs (a host reads
    /// them one variable at a time, and after GetDerivatives): None when the state, the time or
    /// the inputs changed since.
    derivatives: Option<Vec<f64>>,
    /// Instantiated for Model Exchange (the host integrates the state).
    pub exchange: bool,
    /// `rerun_target` (empty: off). It shapes what is streamed, not the model's future, so it is
    /// not part of the FMU state.
    pub rerun_target: String,
    #[cfg(feature = "rerun")]
    stream: Option<tiltpad::rerun::Streamer>,
}

impl Model {
    pub fn new(setup: Setup, config: BearingConfig) -> Self {
        let params = Params::start(&setup);
        let inputs = InputValues::start(&setup);
        let clearance = config.pad_clearance;
        Model {
            setup,
            config,
            clearance,
            params,
            inputs,
            host_tolerance: None,
            started: false,
            sim: None,
            start_speed: 0.0,
            pending: false,
            jacobian: None,
            derivatives: None,
            exchange: false,
            rerun_target: String::new(),
            #[cfg(feature = "rerun")]
            stream: None,
        }
    }

    /// Back to the start values (FMI Reset).
    fn reset(&mut self) {
        let exchange = self.exchange;
        *self = Model::new(self.setup.clone(), self.config.clone());
        self.exchange = exchange;
    }

    /// Drop the simulation (parameters changed, or a new experiment).
    pub fn discard_simulation(&mut self) {
        self.sim = None;
    }

    /// A parameter's value (None for the string parameter).
    fn param(&self, p: Param) -> Option<f64> {
        let v = &self.params;
        Some(match p {
            Param::StaticLoad(a) => v.static_load[a.index()],
            Param::JournalMass => v.journal_mass,
            Param::Unbalance => v.unbalance,
            Param::CrossCoupling => v.cross_coupling,
            Param::Viscosity => v.viscosity,
            Param::PivotStiffness => v.pivot_stiffness,
            Param::Model => v.model as f64,
            Param::Integrator => v.integrator as f64,
            Param::RelativeTolerance => v.relative_tolerance,
            Param::MinFilmFraction => v.min_film_fraction,
            Param::MaxStepEvaluations => v.max_step_evaluations as f64,
            Param::MaxStepSeconds => v.max_step_seconds,
            Param::RerunTarget => return None,
        })
    }

    fn input(&self, i: Input) -> f64 {
        match i {
            Input::Speed => self.inputs.speed,
            Input::ExternalForce(a) => self.inputs.external[a.index()],
            Input::Journal(m) => self.inputs.journal[m.index()],
        }
    }

    /// Values of numeric fields `(field, pad)`; the simulation's outputs are gathered once.
    /// `Time` is the instance's and is left for it to fill in.
    pub fn get_many(&mut self, fields: &[(Field, usize)], out: &mut [f64]) -> Result<(), String> {
        let needs_outputs = fields.iter().any(|(f, _)| matches!(f, Field::Output(_)));
        let needs_derivatives = fields.iter().any(|(f, _)| matches!(f, Field::Derivative(_)));
        // After a host set the state (Model Exchange) the outputs are those of the state's
        // evaluation, which the derivatives make.
        let derivatives = if needs_derivatives || (needs_outputs && self.sim.is_some() && self.derivatives.is_none()) {
            self.continuous_derivatives_if_exchanging(needs_derivatives)?
        } else {
            None
        };
        let margin = if fields.iter().any(|(f, _)| *f == Field::FilmLimitMargin) {
            Some(self.film_limit_margin()?)
        } else {
            None
        };
        let outputs = if needs_outputs { Some(self.simulation()?.outputs()) } else { None };
        let clearance = self.clearance;
        let pads = self.setup.pads;
        for (o, &(f, pad)) in out.iter_mut().zip(fields) {
            *o = match (f, &outputs) {
                (Field::Time, _) => 0.0,
                (Field::Derivative(c), _) => derivatives.as_ref().ok_or("no derivatives")?[c.index(pad, pads)],
                (Field::FilmLimitMargin, _) => margin.ok_or("no event indicator")?,
                (Field::Param(p), _) => self.param(p).ok_or("rerun_target is a String")?,
                (Field::Input(i), _) => self.input(i),
                (Field::Output(out), Some(outs)) => output_value(outs, out, pad, clearance),
                (Field::Output(_), None) => unreachable!("outputs gathered above"),
            };
        }
        Ok(())
    }

    /// Set parameters and inputs `(field, name, value)` as a whole: every value is checked, and
    /// the parameters and inputs they make together, before any is applied. Parameters drop the
    /// simulation (it is rebuilt from them); before ExitInitializationMode so does the speed, so
    /// that the journal and pads start from the equilibrium of the speed they will run at.
    pub fn set_values(&mut self, values: &[(Field, &str, f64)]) -> Result<(), String> {
        let mut p = self.params;
        let mut i = self.inputs;
        for &(field, name, v) in values {
            if !v.is_finite() {
                return Err(bad(name, v, "a finite number"));
            }
            let whole = |v: f64| -> Result<i64, String> {
                if v.fract() == 0.0 && v.abs() <= 9.0e15 { Ok(v as i64) } else { Err(bad(name, v, "an integer")) }
            };
            if matches!(field, Field::Param(Param::Model | Param::Integrator | Param::MaxStepEvaluations)) {
                whole(v)?;
            }
            // Each value by itself: a variable given twice in one call (`model` = 4, then 2)
            // must not let the first through because the second overwrites it below.
            check_value(&self.setup, field, name, v)?;
            match field {
                Field::Param(q) => match q {
                    Param::StaticLoad(a) => p.static_load[a.index()] = v,
                    Param::JournalMass => p.journal_mass = v,
                    Param::Unbalance => p.unbalance = v,
                    Param::CrossCoupling => p.cross_coupling = v,
                    Param::Viscosity => p.viscosity = v,
                    Param::PivotStiffness => p.pivot_stiffness = v,
                    Param::Model => p.model = whole(v)?,
                    Param::Integrator => p.integrator = whole(v)?,
                    Param::RelativeTolerance => p.relative_tolerance = v,
                    Param::MinFilmFraction => p.min_film_fraction = v,
                    Param::MaxStepEvaluations => p.max_step_evaluations = whole(v)?,
                    Param::MaxStepSeconds => p.max_step_seconds = v,
                    Param::RerunTarget => return Err(format!("{name} is a String")),
                },
                Field::Input(q) => match q {
                    Input::Speed => {
                        i.speed = v;
                        // A new value without a new derivative is held (FMI 2: derivatives reset).
                        i.speed_rate = 0.0;
                    }
                    Input::ExternalForce(a) => i.external[a.index()] = v,
                    Input::Journal(m) => {
                        i.journal[m.index()] = v;
                        // As the speed's: a velocity set anew without its derivative is held.
                        match m {
                            Motion::Vx => i.journal_acceleration[0] = 0.0,
                            Motion::Vy => i.journal_acceleration[1] = 0.0,
                            Motion::X | Motion::Y => {}
                        }
                    }
                },
                Field::Time | Field::Output(_) | Field::Derivative(_) | Field::FilmLimitMargin => {
                    return Err(format!("{name} cannot be set"));
                }
            }
        }
        p.validate(&self.setup)?;
        i.validate(&self.setup)?;
        let inputs_given = values.iter().any(|(f, _, _)| matches!(f, Field::Input(_)));
        let position_given =
            values.iter().any(|(f, _, _)| matches!(f, Field::Input(Input::Journal(Motion::X | Motion::Y))));
        let kept = (self.params, self.inputs, self.pending, self.jacobian);
        self.commit(p, i, inputs_given);
        // A bearing FMU's journal where the film cannot carry it is refused here, while nothing
        // has changed: found later (by a getter, GetFMUstate or the step) it would leave an
        // instance that cannot even report its state. This evaluates the film once, as the
        // next getter would; a journal the film carries is then applied (nothing is pending).
        // Only a new position is evaluated (a velocity is bounded, and the step evaluates it):
        // a host that sets the journal's four values one call at a time pays two evaluations.
        if position_given
            && self.setup.coupling == Coupling::Bearing
            && let Some(sim) = self.sim.as_mut()
            && sim.state().journal[..2] != i.journal[..2]
        {
            let before = (sim.inputs().clone(), sim.state().clone());
            if let Err(e) = self.apply_inputs(true) {
                let sim = self.sim.as_mut().expect("checked above");
                let _ = sim.set_inputs(before.0);
                let _ = sim.set_state(before.1);
                (self.params, self.inputs, self.pending, self.jacobian) = kept;
                return Err(uncarried(i.journal, &e));
            }
        }
        Ok(())
    }

    /// Take checked parameters and inputs. Inputs the host gives are applied even when equal to
    /// the last ones: a bearing FMU's journal has moved on within the last step (first-order
    /// hold), and setting it again places it.
    fn commit(&mut self, p: Params, i: InputValues, inputs_given: bool) {
        if p != self.params || (!self.started && i.speed != self.inputs.speed) {
            self.sim = None;
        }
        if inputs_given || i != self.inputs {
            self.pending = true;
            self.jacobian = None;
            self.derivatives = None;
        }
        self.params = p;
        self.inputs = i;
    }

    /// Set a string parameter (only `rerun_target`); checked when the simulation is built.
    fn set_string(&mut self, field: Field, name: &str, value: &str) -> Result<(), String> {
        match field {
            Field::Param(Param::RerunTarget) => {
                #[cfg(feature = "rerun")]
                if !value.is_empty() {
                    tiltpad::rerun::Target::parse_named(name, value).map_err(|e| e.to_string())?;
                }
                self.rerun_target = value.to_string();
                self.sim = None;
                Ok(())
            }
            _ => Err(format!("{name} is not a String")),
        }
    }

    /// Set dΩ/dt for the coming step (the speed ramps linearly from the value set).
    pub fn set_speed_rate(&mut self, rate: f64) -> Result<(), String> {
        let mut i = self.inputs;
        i.speed_rate = rate;
        i.validate(&self.setup)?;
        self.commit(self.params, i, true);
        Ok(())
    }

    /// The simulation, built from the parameters if it does not exist yet, with the inputs applied.
    pub fn simulation(&mut self) -> Result<&mut Simulation, String> {
        if self.sim.is_none() {
            self.sim = Some(self.build(&self.params, self.host_tolerance, self.inputs.speed)?);
            self.start_speed = self.inputs.speed;
            self.pending = true;
            #[cfg(feature = "rerun")]
            self.open_stream()?;
        }
        if self.pending {
            self.jacobian = None;
            self.derivatives = None;
            if let Err(e) = self.apply_inputs(true) {
                // The core kept the journal the film carries (a bearing element refuses to
                // move it elsewhere): the inputs say so too, so that the instance stays readable.
                let sim = self.sim.as_ref().expect("built above");
                if sim.is_bearing_element() {
                    let given = std::mem::replace(&mut self.inputs.journal, sim.state().journal);
                    if given != self.inputs.journal {
                        return Err(uncarried(given, &e));
                    }
                }
                return Err(e);
            }
        }
        Ok(self.sim.as_mut().expect("built above"))
    }

    /// The tabulated model's report of the simulation built so far (None: another model, or none
    /// built).
    pub fn tabulation_report(&self) -> Option<tiltpad::dynamics::TabulationReport> {
        self.sim.as_ref().and_then(|s| s.tabulation_report())
    }

    /// A simulation of these parameters starting from the static equilibrium at `start_speed`
    /// (the KC and synchronous models tabulate their equilibria from it, so a restored state is
    /// integrated by a simulation built at the same speed).
    fn build(&self, params: &Params, host_tolerance: Option<f64>, start_speed: f64) -> Result<Simulation, String> {
        let p = params;
        p.validate(&self.setup)?;
        let mut cfg = self.config.clone();
        // A thermal bearing's viscosity comes from its law (the FMU has no viscosity parameter).
        if !self.setup.thermal {
            cfg.lubricant.viscosity = Some(p.viscosity);
        }
        // Hertz or per-pad pivots are the file's (there is no pivot_stiffness parameter then).
        if self.setup.pivot_parameter {
            cfg.pivot_stiffness = (p.pivot_stiffness > 0.0).then_some(p.pivot_stiffness);
        }
        let bearing = cfg.validate().map_err(|e| format!("the bearing with these parameters is invalid: {e}"))?;
        // By kind, from the one table of items (`variables::model_item`): no catch-all.
        let kind = model_kind(p.model).ok_or_else(|| bad("model", p.model as f64, MODEL_TYPE.allowed()))?;
        if !(start_speed > 0.0) {
            return Err(bad("speed", start_speed, "a speed > 0 rad/s at the start (the film carries no load at rest)"));
        }
        let inputs = Inputs {
            speed: SpeedProfile::Constant(start_speed),
            static_load: p.static_load,
            external: [0.0; 2],
            harmonics: vec![],
        };
        let integrator = integrator_kind(p.integrator)
            .ok_or_else(|| bad("integrator", p.integrator as f64, INTEGRATOR_TYPE.allowed()))?;
        let defaults = Settings::default();
        let tolerances = Tolerances {
            rtol: host_tolerance.unwrap_or(p.relative_tolerance),
            max_evaluations: p.max_step_evaluations as usize,
            ..defaults.tolerances
        };
        let settings = Settings { integrator, tolerances, min_film_fraction: p.min_film_fraction, ..defaults };
        let sim = match self.setup.coupling {
            Coupling::Journal => {
                let rotor = Rotor {
                    kind: RotorKind::Rigid { mass: p.journal_mass },
                    unbalance: p.unbalance,
                    cross_coupling: p.cross_coupling,
                };
                Simulation::new_with_store(bearing, rotor, kind, inputs, settings, table_store())
            }
            Coupling::Bearing => Simulation::bearing_element_with_store(bearing, kind, inputs, settings, table_store()),
        };
        let mut sim = sim.map_err(|e| e.to_string())?;
        // The wall-clock budget next to the evaluation count: its bounds are within the core's
        // (0, 1e6] s, so a validated parameter is always taken.
        sim.set_step_time_budget(Some(p.max_step_seconds))
            .map_err(|e| bad("max_step_seconds", p.max_step_seconds, e.to_string()))?;
        Ok(sim)
    }

    /// Hand the inputs to the simulation; with `evaluate`, re-evaluate its outputs too (a step
    /// that follows does not need them).
    fn apply_inputs(&mut self, evaluate: bool) -> Result<(), String> {
        let i = self.inputs;
        let sim = self.sim.as_mut().ok_or("no simulation")?;
        let mut inputs = sim.inputs().clone();
        inputs.speed = speed_profile(&i, sim.state().time);
        inputs.external = i.external;
        sim.set_inputs(inputs).map_err(|e| e.to_string())?;
        let result = match (sim.is_bearing_element(), evaluate) {
            (true, true) => sim.set_journal(i.journal).map_err(|e| e.to_string()),
            (true, false) => sim.place_journal_path(i.journal, i.journal_acceleration).map_err(|e| e.to_string()),
            (false, true) => sim.reevaluate().map_err(|e| e.to_string()),
            (false, false) => Ok(()),
        };
        // Even a failed re-evaluation has consumed the inputs (the step reports the failure).
        self.pending = false;
        result
    }

    /// Advance `h` seconds of simulation time.
    fn step(&mut self, h: f64) -> Result<(), StepStop> {
        self.jacobian = None;
        self.derivatives = None;
        if self.sim.is_none() {
            self.simulation().map_err(StepStop::Input)?;
        }
        if self.pending {
            self.apply_inputs(false).map_err(StepStop::Input)?;
        }
        let sim = self.sim.as_mut().expect("built above");
        let result = sim.step(h);
        #[cfg(feature = "rerun")]
        if let Some(s) = self.stream.as_mut() {
            let sim = self.sim.as_ref().expect("built above");
            if let Err(e) = &result {
                s.stopped(sim, e);
            }
            s.record(0, sim);
        }
        match result {
            Ok(()) => Ok(()),
            Err(SimError::Input(e)) => Err(StepStop::Input(e.to_string())),
            Err(SimError::Stopped { time, reason }) => Err(StepStop::Stopped { time, reason }),
            Err(e @ (SimError::WorkLimit { time, .. } | SimError::TimeLimit { time, .. })) => {
                Err(StepStop::WorkLimit { time, reason: e.to_string() })
            }
        }
    }

    /// Open the Rerun stream named by `rerun_target` (nothing when it is empty).
    #[cfg(feature = "rerun")]
    fn open_stream(&mut self) -> Result<(), String> {
        self.stream = None;
        if self.rerun_target.is_empty() {
            return Ok(());
        }
        let target =
            tiltpad::rerun::Target::parse_named("rerun_target", &self.rerun_target).map_err(|e| e.to_string())?;
        let sim = self.sim.as_ref().ok_or("no simulation")?;
        let s = tiltpad::rerun::Streamer::for_simulation(&target, sim, &["fmu"], 1)?;
        s.finish();
        self.stream = Some(s);
        Ok(())
    }

    /// Flush the Rerun stream (at Terminate and FreeInstance).
    pub fn flush_stream(&self) {
        #[cfg(feature = "rerun")]
        if let Some(s) = self.stream.as_ref() {
            s.finish();
        }
    }

    /// Simulation time [s] (0 at initialisation).
    fn time(&self) -> f64 {
        self.sim.as_ref().map_or(0.0, |s| s.state().time)
    }

    /// What shapes the future: with `with_simulation`, the simulation's state too (when it
    /// exists); without, the values it is built from (an instance before initialisation).
    fn snapshot(&self, with_simulation: bool) -> Snapshot {
        let sim = self.sim.as_ref().filter(|_| with_simulation);
        let speed_from = match sim.map(|s| &s.inputs().speed) {
            Some(SpeedProfile::Ramp { time, .. }) => *time,
            _ => 0.0,
        };
        Snapshot {
            params: self.params,
            inputs: self.inputs,
            host_tolerance: self.host_tolerance,
            started: self.started,
            start_speed: if sim.is_some() { self.start_speed } else { 0.0 },
            state: sim.map(|s| s.state().clone()),
            pending: self.pending || sim.is_none(),
            speed_from,
        }
    }

    /// Every value of a snapshot that came from outside valid for this FMU.
    fn check_snapshot(&self, snap: &Snapshot) -> Result<(), String> {
        snap.params.validate(&self.setup)?;
        snap.inputs.validate(&self.setup)?;
        let (lo, hi) = RELATIVE_TOLERANCE_RANGE;
        if let Some(t) = snap.host_tolerance
            && !(t >= lo && t <= hi)
        {
            return Err(bad("tolerance", t, format!("{lo:e} to {hi} (the bounds of relative_tolerance)")));
        }
        if !(snap.speed_from.is_finite() && snap.speed_from >= 0.0) {
            return Err(bad("speed_from", snap.speed_from, "a time >= 0 s"));
        }
        let Some(state) = &snap.state else {
            // Nothing was built: the simulation is built from the parameters when needed.
            return Ok(());
        };
        if !(state.time.is_finite() && state.time >= 0.0) {
            return Err(bad("state.time", state.time, "a time >= 0 s"));
        }
        if !(snap.start_speed > 0.0 && snap.start_speed <= self.setup.max_speed) {
            return Err(bad("start_speed", snap.start_speed, format!("(0, {}] rad/s", self.setup.max_speed)));
        }
        if state.pads.len() != self.setup.pads {
            return Err(bad("state.pads", state.pads.len(), format!("{} pads", self.setup.pads)));
        }
        // A bearing FMU's journal is its input, placed: its velocity has the inputs' bounds
        // (the core checks the rest of the state against the model: see Simulation::set_state).
        if self.setup.coupling == Coupling::Bearing {
            for (m, name) in [(Motion::Vx, "state.journal[2]"), (Motion::Vy, "state.journal[3]")] {
                check_value(&self.setup, Field::Input(Input::Journal(m)), name, state.journal[m.index()])?;
            }
        }
        Ok(())
    }

    /// Restore a snapshot (of an instance of the same FMU). With `rebuild` the simulation is made
    /// anew from the snapshot's parameters first, so that nothing of the current one (after an
    /// error, say) survives; otherwise only when the parameters or tolerance differ. On failure
    /// the model is left as it was.
    fn restore(&mut self, snap: &Snapshot, rebuild: bool) -> Result<(), String> {
        self.check_snapshot(snap)?;
        let Some(state) = &snap.state else {
            // A state saved before anything was built: the values the simulation is built from.
            self.sim = None;
            self.params = snap.params;
            self.host_tolerance = snap.host_tolerance;
            self.start_speed = 0.0;
            self.inputs = snap.inputs;
            self.started = snap.started;
            self.pending = true;
            self.jacobian = None;
            self.derivatives = None;
            return Ok(());
        };
        let same_build = snap.params == self.params
            && snap.host_tolerance == self.host_tolerance
            && snap.start_speed == self.start_speed;
        let mut fresh = None;
        if rebuild || !same_build || self.sim.is_none() {
            fresh = Some(self.build(&snap.params, snap.host_tolerance, snap.start_speed)?);
        }
        let is_fresh = fresh.is_some();
        let sim = match fresh.as_mut() {
            Some(s) => s,
            None => self.sim.as_mut().expect("checked above"),
        };
        let kept = (sim.inputs().clone(), sim.state().clone());
        // The simulation's inputs are the ones it last saw; the pending ones follow at the next use.
        let mut inputs = sim.inputs().clone();
        inputs.speed = speed_profile(&snap.inputs, snap.speed_from);
        inputs.external = snap.inputs.external;
        let restored = sim
            .set_inputs(inputs)
            .map_err(|e| e.to_string())
            .and_then(|()| sim.set_state(state.clone()).map_err(|e| e.to_string()));
        if let Err(e) = restored {
            if !is_fresh {
                // Put the current simulation back as it was.
                let _ = sim.set_inputs(kept.0);
                let _ = sim.set_state(kept.1);
            }
            return Err(e);
        }
        if let Some(s) = fresh {
            self.sim = Some(s);
        }
        self.params = snap.params;
        self.host_tolerance = snap.host_tolerance;
        self.start_speed = snap.start_speed;
        self.inputs = snap.inputs;
        self.started = snap.started;
        self.pending = snap.pending;
        self.jacobian = None;
        self.derivatives = None;
        Ok(())
    }

    /// `∂unknown/∂known` for output/input pairs: the film force of a bearing FMU with respect to
    /// the journal from the core's linearisation; other direct dependencies by central
    /// differences; pairs without a direct dependency are 0. The simulation is restored exactly
    /// afterwards on every path (a derivative query must not change the future).
    fn derivative(&mut self, unknown: Output, pad: usize, known: Input) -> Result<f64, String> {
        if !dependencies(&self.setup, unknown).contains(&known) {
            return Ok(0.0);
        }
        let coupling = self.setup.coupling;
        let clearance = self.clearance;
        let cached = if self.pending { None } else { self.jacobian };
        let sim = self.simulation()?;
        if let (Coupling::Bearing, Output::BearingForce(axis), Input::Journal(m)) = (coupling, unknown, known) {
            let jac = match cached {
                Some(j) => j,
                None => sim.force_jacobian().map_err(|e| e.to_string())?,
            };
            self.jacobian = Some(jac);
            return Ok(jac[axis.index()][m.index()]);
        }
        let omega = sim.inputs().speed.at(sim.state().time).0;
        let journal = sim.state().journal;
        let state = sim.state().clone();
        let saved = sim.inputs().clone();
        let h = match known {
            Input::Speed => 1e-6 * omega.max(1.0),
            Input::Journal(Motion::X | Motion::Y) => 1e-6 * clearance,
            Input::Journal(Motion::Vx | Motion::Vy) | Input::ExternalForce(_) => 1e-6 * clearance * omega.max(1.0),
        };
        let perturbed = |sim: &mut Simulation, d: f64| -> Result<f64, String> {
            match known {
                Input::Speed => {
                    let mut i = saved.clone();
                    i.speed = SpeedProfile::Constant(omega + d);
                    sim.set_inputs(i).map_err(|e| e.to_string())?;
                    sim.reevaluate().map_err(|e| e.to_string())?;
                }
                Input::Journal(m) => {
                    let mut j = journal;
                    j[m.index()] += d;
                    sim.set_journal(j).map_err(|e| e.to_string())?;
                }
                // The external force moves no output directly (it accelerates the journal).
                Input::ExternalForce(_) => {}
            }
            Ok(output_value(&sim.outputs(), unknown, pad, clearance))
        };
        let plus = perturbed(sim, h);
        let minus = plus.as_ref().ok().map(|_| perturbed(sim, -h));
        // Restore the inputs, then the whole state, whatever happened above.
        let restored = sim
            .set_inputs(saved.clone())
            .map_err(|e| e.to_string())
            .and_then(|()| sim.set_state(state.clone()).map_err(|e| e.to_string()));
        let (plus, minus) = (plus?, minus.expect("evaluated when plus was")?);
        restored?;
        Ok((plus - minus) / (2.0 * h))
    }
}

/// Model Exchange: the host integrates the state vector of `Simulation::continuous_states`
/// (the order of [`Continuous::index`]); the simulation only evaluates it.
impl Model {
    /// The simulation, checked to be one a host can integrate (its inputs applied).
    fn exchanging(&mut self) -> Result<&mut Simulation, String> {
        if !self.exchange {
            return Err("this instance was instantiated for co-simulation (Model Exchange functions need fmi2ModelExchange / fmi3InstantiateModelExchange)".into());
        }
        self.evaluable()
    }

    /// The simulation, checked to have the state vector of Model Exchange (a co-simulation
    /// instance of the same FMU reads the derivative variables and the event indicator too).
    fn evaluable(&mut self) -> Result<&mut Simulation, String> {
        let sim = self.simulation()?;
        sim.check_model_exchange().map_err(|e| format!("Model Exchange: {e}"))?;
        Ok(sim)
    }

    /// The derivatives when this is a Model Exchange simulation (`required`: an error
    /// otherwise), evaluated once per state (the outputs become the state's).
    fn continuous_derivatives_if_exchanging(&mut self, required: bool) -> Result<Option<Vec<f64>>, String> {
        if !required && !self.exchange {
            return Ok(None);
        }
        self.continuous_derivatives().map(Some)
    }

    /// `dx/dt` at the current time, state and inputs.
    fn continuous_derivatives(&mut self) -> Result<Vec<f64>, String> {
        let exchange = self.exchange;
        self.evaluable()?;
        if let Some(d) = &self.derivatives {
            return Ok(d.clone());
        }
        let sim = self.sim.as_mut().expect("built by evaluable");
        let time = sim.state().time;
        // A co-simulation instance's getter leaves the simulation exactly as it was.
        let d = if exchange { sim.continuous_derivatives() } else { sim.peek_continuous_derivatives() };
        let d = d.map_err(|e| format!("the film cannot carry the state at t = {time} s ({e})"))?;
        self.derivatives = Some(d.clone());
        Ok(d)
    }

    fn continuous_states(&mut self) -> Result<Vec<f64>, String> {
        Ok(self.exchanging()?.continuous_states())
    }

    fn continuous_nominals(&mut self) -> Result<Vec<f64>, String> {
        Ok(self.exchanging()?.continuous_nominals())
    }

    /// The names of the state vector's entries as the FMU names its variables.
    fn continuous_names(&self) -> Vec<String> {
        let pads = self.setup.pads;
        let mut names = vec![String::new(); crate::variables::continuous_len(pads)];
        let journal = ["journal_x", "journal_y", "journal_vx", "journal_vy"];
        for c in Continuous::ALL {
            for pad in 0..if c.per_pad() { pads } else { 1 } {
                names[c.index(pad, pads)] = match c {
                    Continuous::RotorAngle => "rotor_angle".into(),
                    Continuous::Journal(m) => journal[m.index()].into(),
                    Continuous::PadTilt => format!("pad_{}_tilt", pad + 1),
                    Continuous::PadPivot => format!("pad_{}_pivot", pad + 1),
                };
            }
        }
        names
    }

    /// Take the host's state vector at model time `time` (nothing evaluated yet).
    fn set_continuous_states(&mut self, time: f64, x: &[f64]) -> Result<(), String> {
        let names = self.continuous_names();
        let sim = self.exchanging()?;
        let core_names = sim.continuous_names();
        sim.set_continuous(time, x).map_err(|e| {
            // The core names entries as state fields (pads[2].tilt): say the variable too.
            let text = e.to_string();
            let named = core_names.iter().zip(&names).find(|(core, _)| text.contains(&format!("`{core}`")));
            match named {
                Some((_, var)) => format!("{var}: {text}"),
                None => text,
            }
        })?;
        self.derivatives = None;
        self.jacobian = None;
        Ok(())
    }

    /// Set the model time alone.
    fn set_time(&mut self, time: f64) -> Result<(), String> {
        let sim = self.exchanging()?;
        if sim.state().time != time {
            sim.set_continuous_time(time).map_err(|e| e.to_string())?;
            self.derivatives = None;
            self.jacobian = None;
        }
        Ok(())
    }

    /// The event indicator: the film-limit margin [m] at the current state.
    pub fn film_limit_margin(&mut self) -> Result<f64, String> {
        Ok(self.evaluable()?.film_limit_margin())
    }

    /// `∂(dx/dt)/∂x` at the current state, row-major.
    fn continuous_jacobian(&mut self) -> Result<Vec<f64>, String> {
        let j = self.exchanging()?.continuous_jacobian().map_err(|e| e.to_string())?;
        let n = j.nrows();
        Ok((0..n).flat_map(|a| (0..n).map(move |b| (a, b))).map(|ab| j[ab]).collect())
    }
}

/// The bearing model as the FMI layer sees it: mostly the methods above, plus what the layer
/// must not know (the resources' bearing file, the initialisation's equilibrium and
/// plausibility warnings, the film-limit event, the one interpolated input).
impl FmuModel for Model {
    type Field = Field;
    type Snapshot = Snapshot;
    const TOLERANCE_RANGE: (f64, f64) = RELATIVE_TOLERANCE_RANGE;
    const TOLERANCE_NAME: &'static str = "relative_tolerance";
    const TERMINAL_EVENT: &'static str = "the film limit";

    fn load(resources: &Path) -> Result<Resources<Self>, String> {
        let (setup, cfg, text) = setup::load(resources).map_err(|e| format!("bad resources: {e}"))?;
        if setup.rerun && !cfg!(feature = "rerun") {
            return Err("the resources declare rerun_target but this binary was built without the rerun feature".into());
        }
        let guid = setup::guid(&setup, &text);
        let exchange_refusal = (!setup.model_exchange).then(|| {
            match setup.coupling {
                Coupling::Bearing => "a bearing FMU's journal is the host's input, not a state",
                Coupling::Journal => "its pads have inertia or mass (rate states)",
            }
            .to_string()
        });
        Ok(Resources { version: setup.version, guid, exchange_refusal, model: Model::new(setup, cfg) })
    }

    fn set_exchange(&mut self, exchange: bool) {
        self.exchange = exchange;
    }

    fn summary(&self) -> String {
        format!("{} coupling, {} pads", self.setup.coupling.name(), self.setup.pads)
    }

    fn variables(&self) -> Vec<Variable<Field>> {
        table(&self.setup)
    }

    fn reset(&mut self) {
        Model::reset(self)
    }

    fn enter_initialization(&mut self, tolerance: Option<f64>) {
        self.host_tolerance = tolerance;
        self.discard_simulation();
    }

    fn exit_initialization(&mut self, func: &str) -> Result<Vec<Notice>, String> {
        let journal_fmu = self.setup.coupling == Coupling::Journal;
        let (unbalance, journal_mass, speed) = (self.params.unbalance, self.params.journal_mass, self.inputs.speed);
        let sim = self.simulation()?;
        let eq = sim.equilibrium();
        let msg = format!(
            "initialised at the static equilibrium: journal at ({:.4e}, {:.4e}) m, attitude {:.2} deg, {} iterations",
            eq.x,
            eq.y,
            eq.attitude_angle().to_degrees(),
            eq.iterations
        );
        // The CLI's plausibility warnings, with the parameters the host set (viscosity,
        // unbalance on the journal mass): values the model runs with but no bearing has.
        let mut implausible = tiltpad::plausibility::check(sim.bearing(), Some(eq));
        // The tabulated model's tables: their cost and the error bound they state.
        let tables = sim.tabulation_report();
        if journal_fmu {
            implausible.extend(tiltpad::plausibility::unbalance("unbalance", unbalance, journal_mass, speed));
        }
        self.started = true;
        let mut notices = vec![Notice::Event(msg)];
        if let Some(r) = tables {
            notices.push(Notice::Event(format!("{func}: {r}")));
        }
        notices.extend(implausible.iter().map(|w| Notice::Warning(format!("{func}: implausible input: {w}"))));
        Ok(notices)
    }

    fn terminate(&mut self, func: &str) -> Vec<Notice> {
        // How the tabulated model's tables held in this run (its checks against exact solves).
        self.tabulation_report().map(|r| Notice::Event(format!("{func}: {r}"))).into_iter().collect()
    }

    fn flush(&self) {
        self.flush_stream();
    }

    fn get(&mut self, fields: &[(Field, usize)], out: &mut [f64]) -> Result<(), String> {
        self.get_many(fields, out)
    }

    fn set(&mut self, values: &[(Field, &str, f64)]) -> Result<(), String> {
        self.set_values(values)
    }

    fn get_string(&self, _field: Field) -> String {
        // The one String variable.
        self.rerun_target.clone()
    }

    fn check_string(&self, _field: Field, name: &str, value: &str) -> Result<(), String> {
        #[cfg(feature = "rerun")]
        if !value.is_empty() {
            tiltpad::rerun::Target::parse_named(name, value).map_err(|e| e.to_string())?;
        }
        #[cfg(not(feature = "rerun"))]
        let _ = (name, value);
        Ok(())
    }

    fn set_string(&mut self, field: Field, name: &str, value: &str) -> Result<(), String> {
        Model::set_string(self, field, name, value)
    }

    /// The speed (it ramps over the step) and, for the bearing coupling, the journal velocity
    /// (its derivative is the journal's acceleration over the step: the path is then smooth
    /// through the communication points), order 1.
    fn check_input_derivative(&self, field: Field, name: &str, order: i32) -> Result<(), String> {
        let journal_velocity = matches!(field, Field::Input(Input::Journal(Motion::Vx | Motion::Vy)));
        if field != Field::Input(Input::Speed) && !(journal_velocity && self.setup.coupling == Coupling::Bearing) {
            return Err(format!(
                "{name}: only the speed input (and, for the bearing coupling, journal_vx and journal_vy) can be interpolated"
            ));
        }
        if order != 1 {
            return Err(format!("order {order}: only first derivatives are used"));
        }
        Ok(())
    }

    fn set_input_derivatives(&mut self, derivatives: &[(Field, f64)]) -> Result<(), String> {
        // Checked above: the speed's and the journal velocity's; the last one given of each holds.
        let mut i = self.inputs;
        for &(field, rate) in derivatives {
            match field {
                Field::Input(Input::Speed) => i.speed_rate = rate,
                Field::Input(Input::Journal(Motion::Vx)) => i.journal_acceleration[0] = rate,
                Field::Input(Input::Journal(Motion::Vy)) => i.journal_acceleration[1] = rate,
                _ => return Err(format!("{field:?} has no derivative")),
            }
        }
        i.validate(&self.setup)?;
        self.commit(self.params, i, true);
        Ok(())
    }

    fn dependencies(&self, output: Field) -> Vec<Field> {
        match output {
            Field::Output(o) => dependencies(&self.setup, o).into_iter().map(Field::Input).collect(),
            _ => vec![],
        }
    }

    fn derivative(&mut self, unknown: Field, element: usize, known: Field) -> Result<f64, String> {
        match (unknown, known) {
            (Field::Output(o), Field::Input(i)) => Model::derivative(self, o, element, i),
            _ => Err(format!("{unknown:?} with respect to {known:?} is not a derivative of an output by an input")),
        }
    }

    fn time(&self) -> f64 {
        Model::time(self)
    }

    fn step(&mut self, h: f64) -> Result<(), StepStop> {
        Model::step(self, h)
    }

    fn update(&mut self) -> Result<(), String> {
        self.simulation().map(|_| ())
    }

    fn snapshot(&self, built: bool) -> Snapshot {
        Model::snapshot(self, built)
    }

    fn check_snapshot(&self, snapshot: &Snapshot) -> Result<(), String> {
        Model::check_snapshot(self, snapshot)
    }

    fn restore(&mut self, snapshot: &Snapshot, rebuild: bool) -> Result<(), String> {
        Model::restore(self, snapshot, rebuild)
    }

    fn continuous_len(&self) -> usize {
        crate::variables::continuous_len(self.setup.pads)
    }

    /// The film-limit margin.
    fn event_indicator_count(&self) -> usize {
        1
    }

    fn state_entries(&self, v: &Variable<Field>) -> Option<(StateRole, Vec<usize>)> {
        let pads = self.setup.pads;
        let (role, c) = match v.field {
            Field::Derivative(c) => (StateRole::Derivative, c),
            Field::Output(o) => (StateRole::State, Continuous::of_output(o)?),
            _ => return None,
        };
        let entries = match v.element {
            Some(p) => vec![c.index(p, pads)],
            None if c.per_pad() => (0..pads).map(|p| c.index(p, pads)).collect(),
            None => vec![c.index(0, pads)],
        };
        Some((role, entries))
    }

    fn continuous_names(&self) -> Vec<String> {
        Model::continuous_names(self)
    }

    fn event_indicator_names(&self) -> Vec<String> {
        vec!["film_limit_margin".into()]
    }

    fn continuous_states(&mut self) -> Result<Vec<f64>, String> {
        Model::continuous_states(self)
    }

    fn continuous_derivatives(&mut self) -> Result<Vec<f64>, String> {
        Model::continuous_derivatives(self)
    }

    fn continuous_nominals(&mut self) -> Result<Vec<f64>, String> {
        Model::continuous_nominals(self)
    }

    fn event_indicators(&mut self) -> Result<Vec<f64>, String> {
        self.film_limit_margin().map(|m| vec![m])
    }

    fn set_continuous_states(&mut self, time: f64, x: &[f64]) -> Result<(), String> {
        Model::set_continuous_states(self, time, x)
    }

    fn set_time(&mut self, time: f64) -> Result<(), String> {
        Model::set_time(self, time)
    }

    fn continuous_jacobian(&mut self) -> Result<Vec<f64>, String> {
        Model::continuous_jacobian(self)
    }

    /// The film limit: the margin at or below 0.
    fn terminal_event(&mut self, time: f64) -> Result<Option<String>, String> {
        let margin = self.film_limit_margin()?;
        if !(margin <= 0.0) {
            return Ok(None);
        }
        let limit = self.params.min_film_fraction;
        Ok(Some(format!(
            "the minimum film fell below its limit of {limit} of the pad clearance at t = {time} s (film_limit_margin = {margin:e} m): the simulation ends (terminateSimulation); the state is that of the event"
        )))
    }
}

impl ModelSnapshot for Snapshot {
    fn time(&self) -> Option<f64> {
        self.state.as_ref().map(|s| s.time)
    }

    fn started(&self) -> bool {
        self.started
    }
}

/// Why a bearing FMU's journal is refused, named as the FMU names it.
fn uncarried(j: [f64; 4], why: &str) -> String {
    format!(
        "journal_x = {} m, journal_y = {} m (journal_vx = {} m/s, journal_vy = {} m/s): the film cannot carry the journal there ({why})",
        j[0], j[1], j[2], j[3]
    )
}

/// The speed the simulation sees: held, or ramping from the time the inputs were applied.
fn speed_profile(i: &InputValues, from: f64) -> SpeedProfile {
    if i.speed_rate == 0.0 {
        SpeedProfile::Constant(i.speed)
    } else {
        SpeedProfile::Ramp { time: from, speed: i.speed, rate: i.speed_rate }
    }
}

/// An output of the simulation (pad outputs of pad `pad`). The flows and power are those the
/// integrator kept with its steps: reading them solves nothing.
fn output_value(o: &Outputs, out: Output, pad: usize, clearance: f64) -> f64 {
    let e = o.journal[0].hypot(o.journal[1]);
    match out {
        Output::Journal(m) => o.journal[m.index()],
        Output::BearingForce(a) => o.force[a.index()],
        Output::RotorAngle => o.angle,
        Output::Eccentricity => e,
        Output::EccentricityRatio => e / clearance,
        Output::AttitudeAngle => o.journal[1].atan2(o.journal[0]),
        Output::PadTilt => o.pads[pad].tilt,
        Output::PadPivot => o.pads[pad].pivot,
        Output::PadLoad => o.pad_loads[pad],
        Output::MinFilm => o.min_film,
        Output::MaxPressure => o.max_pressure,
        Output::PowerLoss => o.flow.power_loss,
        Output::InletFlow => o.flow.inlet,
        Output::SideFlow => o.flow.side,
        Output::OutletFlow => o.flow.outlet,
    }
}

/// Where the tabulated model keeps its tables: the same directory as the CLI's.
fn table_store() -> std::sync::Arc<dyn tiltpad::dynamics::TableStore> {
    std::sync::Arc::new(tiltpad::table_cache::DiskStore::default_place())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::variables::Axis;

    #[test]
    fn output_dispatch_names_every_output() {
        let o = Outputs {
            time: 0.0,
            speed: 1.0,
            angle: 2.0,
            journal: [3e-6, 4e-6, 5.0, 6.0],
            disk: None,
            rotor: vec![],
            force: [7.0, 8.0],
            pads: vec![tiltpad::dynamics::PadState { tilt: 9.0, tilt_rate: 0.0, pivot: 10.0, pivot_rate: 0.0 }],
            pad_loads: vec![11.0],
            min_film: 12.0,
            max_pressure: 13.0,
            flow: tiltpad::equilibrium::BearingFlow {
                power_loss: 14.0,
                inlet: 15.0,
                side: 16.0,
                outlet: 17.0,
                squeeze: 18.0,
            },
            others: vec![],
        };
        let v = |out| output_value(&o, out, 0, 1e-5);
        assert_eq!(v(Output::Journal(Motion::Vy)), 6.0);
        assert_eq!(v(Output::BearingForce(Axis::Y)), 8.0);
        assert_eq!(v(Output::RotorAngle), 2.0);
        assert!((v(Output::Eccentricity) - 5e-6).abs() < 1e-18);
        assert!((v(Output::EccentricityRatio) - 0.5).abs() < 1e-12);
        assert!((v(Output::AttitudeAngle) - (4.0f64).atan2(3.0)).abs() < 1e-12);
        assert_eq!((v(Output::PadTilt), v(Output::PadPivot), v(Output::PadLoad)), (9.0, 10.0, 11.0));
        assert_eq!((v(Output::MinFilm), v(Output::MaxPressure)), (12.0, 13.0));
        assert_eq!(
            [v(Output::PowerLoss), v(Output::InletFlow), v(Output::SideFlow), v(Output::OutletFlow)],
            [14.0, 15.0, 16.0, 17.0]
        );
    }
}
