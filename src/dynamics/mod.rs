//! The time domain: journal, rotor and pad DOFs integrated with the bearing forces of one of three
//! models ([`ModelKind`]), stepped by adapters (CLI, FMU, ROS 2, Rerun) through
//! [`Simulation::step`].
//!
//! The system (rotor, bearing model, pad DOFs) is assembled once ([`system`]) on a named state
//! layout ([`layout`]); the integrator ([`integrator`]) is chosen per simulation. Journal:
//! `m ẍ = Fx + Wx + F_ext,x + …`, rotor equations in [`rotor`]. A simulation starts from the
//! static equilibrium at the initial speed and load.
//!
//! A *bearing element* ([`Simulation::bearing_element`]) has no rotor: the caller owns the
//! journal and sets its position and velocity before each step ([`Simulation::set_journal`]);
//! within the step the journal moves on at that velocity (the first-order hold a co-simulation
//! master gives) or, given its acceleration too ([`Simulation::place_journal_path`]), along the
//! parabola that keeps its velocity continuous; only the pad DOFs are integrated.
//!
//! The module's parts: the inputs, settings, errors and limits ([`inputs`]), the system as an
//! integrator's `Ode` (`ode`), stepping (`stepping`) and restoring a saved state (`restore`).
//!
//! With the Rosenbrock integrator the simulation may have integrated beyond its current time
//! (the step is not capped by the output interval): the state at the current time is the dense
//! output of the step containing it, and the integrator's memory is part of [`SimState`]. A
//! change of the inputs restarts the integration from the current time.

pub mod bearing;
pub mod exchange;
pub mod inputs;
pub mod integrator;
pub mod layout;
pub mod linear;
pub mod machine;
mod ode;
pub mod record;
mod restore;
pub mod rotor;
mod several;
pub mod speed;
mod stepping;
pub(crate) mod system;

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use std::sync::Arc;

pub use bearing::tabulated::{NoStore, TableGrid, TableStore, TabulationReport};
pub use bearing::{BearingOutput, ModelKind, PadRates};
pub use inputs::{HarmonicForce, InputLimits, Inputs, MAX_SPECIFIC_LOAD, MAX_SURFACE_SPEED, Settings, SimError};
pub use integrator::{DEFAULT_RTOL, IntegratorKind, Tolerances};
use ode::{STEP_END_OUTPUTS, SystemOde, step_end_values};
pub use rotor::{Rotor, RotorConfig, RotorKind, RotorModel, RotorSpec};
pub use speed::SpeedProfile;

use crate::equilibrium::{Equilibrium, OperatingPoint, equilibrium};
use crate::error::{InputError, SolveError};
use crate::geometry::Bearing;
use crate::model::BearingModel;
use bearing::BearingDynamics;
use integrator::{AdvanceError, Ode, Point, Stats, StepMemory, Stepper};
pub use layout::Massless;
use layout::{ANGLE, StateLayout};
use rotor::{SavedAs, StateSize};
use system::{Evaluation, System};

/// One pad's DOFs: tilt δ [rad], tilt rate [rad/s], pivot deflection ξ [m], its rate [m/s].
/// For massless DOFs the rates are the solution of the constraint.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct PadState {
    pub tilt: f64,
    pub tilt_rate: f64,
    pub pivot: f64,
    pub pivot_rate: f64,
}

/// Everything that shapes the future of a simulation: restoring it continues bit-identically.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimState {
    /// Time [s].
    pub time: f64,
    /// Rotor angle φ = ∫Ω dt [rad].
    pub angle: f64,
    /// Journal x, y [m], ẋ, ẏ [m/s] in the bearing frame.
    pub journal: [f64; 4],
    /// Disk x, y, ẋ, ẏ (Jeffcott rotor).
    pub disk: Option<[f64; 4]>,
    /// The own states of any other rotor model ([`RotorModel::states`]; empty for the rigid and
    /// the Jeffcott rotor, which keep theirs in `disk`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub rotor: Vec<f64>,
    pub pads: Vec<PadState>,
    /// Integrator memory: the step to try next [s].
    pub next_step: f64,
    /// The Rosenbrock integrator's memory (its last step, Jacobian and step control), when it
    /// has integrated beyond `time`.
    #[serde(default)]
    pub lookahead: Option<Box<StepMemory>>,
    /// What a change of the inputs (a host moving a bearing element's journal), which drops
    /// `lookahead` and restarts the integration, carries over from it: the step control's error
    /// norm and the Jacobian ([`integrator::Carried`]). Saved with the state so that a restored
    /// state continues bit for bit. None while `lookahead` holds them, and before the first step.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub carried: Option<Box<integrator::Carried>>,
    /// A bearing element's journal acceleration [m/s²] over the coming step (None: 0, the
    /// journal moves on at its velocity): with it the path a host gives is smooth through the
    /// communication points (position and velocity continuous), not a chord with a kink at each.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub journal_acceleration: Option<[f64; 2]>,
    /// The pads of every bearing after the first, per bearing in the order of the rotor's bearing
    /// nodes (a rotor of matrices on several bearings; their journals are among `rotor`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub other_pads: Vec<Vec<PadState>>,
}

impl SimState {
    /// Every bearing's pads, the first bearing's first.
    pub fn all_pads(&self) -> impl Iterator<Item = &PadState> {
        self.pads.iter().chain(self.other_pads.iter().flatten())
    }

    fn all_pads_mut(&mut self) -> impl Iterator<Item = &mut PadState> {
        self.pads.iter_mut().chain(self.other_pads.iter_mut().flatten())
    }

    /// Drop the integrator's memory (the inputs changed: the next step starts afresh from this
    /// state), keeping its step control's error norm.
    fn restart(&mut self) {
        if let Some(m) = self.lookahead.take() {
            self.carried = Some(Box::new(integrator::Carried::from_memory(&m)));
        }
    }

    /// The rotor model's own states: the disk's (Jeffcott rotor) or `rotor`.
    pub fn rotor_states(&self) -> &[f64] {
        match &self.disk {
            Some(d) => d,
            None => &self.rotor,
        }
    }

    fn rotor_states_mut(&mut self) -> &mut [f64] {
        match &mut self.disk {
            Some(d) => d,
            None => &mut self.rotor,
        }
    }
}

/// What a simulation reports after a step.
#[derive(Debug, Clone, PartialEq)]
pub struct Outputs {
    pub time: f64,
    /// Ω [rad/s].
    pub speed: f64,
    /// Rotor angle φ [rad].
    pub angle: f64,
    pub journal: [f64; 4],
    pub disk: Option<[f64; 4]>,
    /// The rotor model's own states, named by [`Simulation::rotor_states`] (the disk's of a
    /// Jeffcott rotor too).
    pub rotor: Vec<f64>,
    /// Film force on the journal [N].
    pub force: [f64; 2],
    pub pads: Vec<PadState>,
    /// Each pad's radial film load [N], outward onto its pivot (what the pivot carries).
    pub pad_loads: Vec<f64>,
    pub min_film: f64,
    pub max_pressure: f64,
    /// The bearing's flows [m³/s] and viscous power [W], from the film solves the integrator
    /// made: evaluated at its step ends and interpolated linearly between them, so that reading
    /// them costs nothing and the pads' balance holds at every output time (nonlinear model;
    /// linear models: those of the equilibrium at the current speed).
    pub flow: crate::equilibrium::BearingFlow,
    /// The same for every bearing after the first (a rotor of matrices on several bearings), in
    /// the order of its bearing nodes; their journals' x, y, ẋ, ẏ are among `rotor`.
    pub others: Vec<BearingOutputs>,
}

/// What one bearing after the first reports (see [`Outputs`]).
#[derive(Debug, Clone, PartialEq)]
pub struct BearingOutputs {
    /// Its node.
    pub node: usize,
    pub force: [f64; 2],
    pub pads: Vec<PadState>,
    pub pad_loads: Vec<f64>,
    pub min_film: f64,
    pub max_pressure: f64,
    pub flow: crate::equilibrium::BearingFlow,
}

/// How far below the groove pressure the film of a pad flooded at equilibrium may fall in the
/// time domain before it cavitates [Pa]: the oil supply's gauge pressure, 1 bar (tilting-pad
/// bearings are fed at about 0.7–2 bar). Cavitation at the groove pressure would make such a
/// pad push back on the closing side only, half the response of the full film its matrices
/// describe (`tests/unloaded_pads.rs` checks the small-signal bridge at m = 0).
pub const FLOODED_MARGIN: f64 = 1e5;

// Hosts move a simulation to another thread or release their lock around it (the FMU's
// instances on threads, the Python package's released GIL, Dask workers): it stays Send.
const _: fn() = || {
    fn send<T: Send>() {}
    send::<Simulation>();
    send::<crate::Bearing>();
    send::<crate::BearingModel>();
};

/// A rotor on this bearing, integrated in time.
pub struct Simulation {
    kind: ModelKind,
    /// The models of the bearings after the first (several bearings).
    other_kinds: Vec<ModelKind>,
    system: System,
    inputs: Inputs,
    settings: Settings,
    equilibrium: Equilibrium,
    state: SimState,
    /// Condensed massless rates at the current state (warm starts of the next evaluation).
    rates: Vec<PadRates>,
    y: Vec<f64>,
    scale: Vec<f64>,
    /// The integration method and its work storage.
    stepper: Box<dyn Stepper>,
    /// Outputs at the current state.
    last: Evaluation,
    /// Right-hand-side evaluations so far (for benchmarks and reports).
    pub evaluations: usize,
    /// Jacobians taken so far (Rosenbrock).
    pub jacobians: usize,
    limits: InputLimits,
    /// The wall-clock budget of one [`step`](Simulation::step) (None: unbounded), and the
    /// deadline of the step under way.
    time_budget: Option<std::time::Duration>,
    deadline: Option<std::time::Instant>,
}

impl Simulation {
    /// Start at the static equilibrium for the initial speed and the static load.
    pub fn new(
        bearing: Bearing,
        rotor: impl RotorSpec,
        kind: ModelKind,
        inputs: Inputs,
        settings: Settings,
    ) -> Result<Self, SimError> {
        Self::build(bearing, rotor.model(), kind, inputs, settings, false, Arc::new(NoStore))
    }

    /// [`new`](Self::new), with the tabulated model's tables kept in (and read from) `store`.
    pub fn new_with_store(
        bearing: Bearing,
        rotor: impl RotorSpec,
        kind: ModelKind,
        inputs: Inputs,
        settings: Settings,
        store: Arc<dyn TableStore>,
    ) -> Result<Self, SimError> {
        Self::build(bearing, rotor.model(), kind, inputs, settings, false, store)
    }

    /// A bearing element for a caller's rotor: the pads start from the static equilibrium under
    /// `inputs.static_load`, as does the journal until [`set_journal`](Self::set_journal) moves it.
    pub fn bearing_element(
        bearing: Bearing,
        kind: ModelKind,
        inputs: Inputs,
        settings: Settings,
    ) -> Result<Self, SimError> {
        // The rotor is never used: the journal's acceleration is zero within a step.
        Self::build(bearing, Rotor::rigid(1.0).model(), kind, inputs, settings, true, Arc::new(NoStore))
    }

    /// [`bearing_element`](Self::bearing_element), with the tabulated model's tables kept in
    /// `store`.
    pub fn bearing_element_with_store(
        bearing: Bearing,
        kind: ModelKind,
        inputs: Inputs,
        settings: Settings,
        store: Arc<dyn TableStore>,
    ) -> Result<Self, SimError> {
        Self::build(bearing, Rotor::rigid(1.0).model(), kind, inputs, settings, true, store)
    }

    fn build(
        bearing: Bearing,
        rotor: Box<dyn RotorModel>,
        kind: ModelKind,
        inputs: Inputs,
        settings: Settings,
        prescribed: bool,
        store: Arc<dyn TableStore>,
    ) -> Result<Self, SimError> {
        inputs.check()?;
        let limits = InputLimits::of(&bearing);
        let omega0 = check_start(&inputs, &limits, &settings)?;
        let op = OperatingPoint { omega: omega0, load: inputs.static_load };
        let clearance = bearing.clearance;
        let rpiv = bearing.pivot_radius();
        let mut model = BearingModel::new(bearing);
        let mut eq = equilibrium(&mut model, &op)
            .map_err(|e| SimError::Stopped { time: 0.0, reason: format!("no static equilibrium: {e}") })?;
        // A rotor that loads the bearing itself (its weight shared by its statics): the load
        // and the journal's position by fixed-point iteration (one step when the load does not
        // depend on the position, as on two bearings).
        if let Some(mut own) = rotor.journal_load([eq.x, eq.y]) {
            for iteration in 0.. {
                let load = [inputs.static_load[0] + own[0], inputs.static_load[1] + own[1]];
                eq = equilibrium(&mut model, &OperatingPoint { omega: omega0, load })
                    .map_err(|e| SimError::Stopped { time: 0.0, reason: format!("no static equilibrium: {e}") })?;
                let next = rotor.journal_load([eq.x, eq.y]).expect("the same rotor");
                let change = (next[0] - own[0]).hypot(next[1] - own[1]);
                own = next;
                if change <= 1e-9 * load[0].hypot(load[1]) {
                    break;
                }
                if iteration == 50 {
                    return Err(SimError::Stopped {
                        time: 0.0,
                        reason: "no static equilibrium: the rotor's load on the bearing and the journal's position \
                                 did not settle in 50 iterations (the rotor's other supports are much stiffer than \
                                 the bearing)"
                            .into(),
                    });
                }
            }
        }
        let massless = settings.massless;
        let rotor_states = rotor.states();
        let layout = StateLayout::new(&model.bearing, rotor_states.len(), kind != ModelKind::Synchronous, massless);
        // Absolute error scales: positions Cp, velocities Cp Ω_max, tilts Cp / Rpiv.
        let omega_max = inputs.speed.max_until(0.0).max(1.0);
        let rtol = settings.tolerances.rtol;
        let mut scale = rotor_scales(&layout, &rotor_states, clearance, omega_max, rtol);
        pad_scales(&layout.pads, clearance, rpiv, omega_max, rtol, &mut scale);
        let pads: Vec<PadState> =
            eq.pads.iter().map(|p| PadState { tilt: p.tilt, pivot: p.pivot, ..Default::default() }).collect();
        let state = SimState {
            time: 0.0,
            angle: 0.0,
            journal: [eq.x, eq.y, 0.0, 0.0],
            disk: None,
            rotor: Vec::new(),
            pads,
            next_step: 1e-5,
            lookahead: None,
            carried: None,
            journal_acceleration: None,
            other_pads: Vec::new(),
        };
        let dynamics = bearing_dynamics(kind, model, &eq, omega0, &settings, store)?;
        let min_film = settings.min_film_fraction * clearance;
        let system = System::new(layout, rotor, dynamics, prescribed, min_film);
        let mut state = state;
        let rest = system.rotor.rest_states([eq.x, eq.y]);
        match system.rotor.saved_as() {
            SavedAs::Disk if rest.len() == 4 => state.disk = Some([rest[0], rest[1], rest[2], rest[3]]),
            SavedAs::Disk => assert!(rest.is_empty(), "a rotor saved as `disk` has four states or none"),
            SavedAs::Rotor => state.rotor = rest,
        }
        Self::finish(kind, system, inputs, settings, eq, state, scale, limits)
    }

    /// The simulation of an assembled system from its initial state, its outputs evaluated.
    #[allow(clippy::too_many_arguments)]
    fn finish(
        kind: ModelKind,
        system: System,
        inputs: Inputs,
        settings: Settings,
        equilibrium: Equilibrium,
        state: SimState,
        scale: Vec<f64>,
        limits: InputLimits,
    ) -> Result<Self, SimError> {
        let n = system.len();
        let stepper = integrator::stepper(
            settings.integrator,
            n,
            system.outputs_len() + STEP_END_OUTPUTS * system.layout.bearings(),
        );
        let n_pads = system.all_pads();
        let mut sim = Simulation {
            kind,
            other_kinds: Vec::new(),
            system,
            inputs,
            settings,
            equilibrium,
            rates: vec![PadRates::default(); n_pads],
            state,
            y: vec![0.0; n],
            scale,
            stepper,
            last: Evaluation::default(),
            evaluations: 0,
            jacobians: 0,
            limits,
            time_budget: None,
            deadline: None,
        };
        sim.refresh_outputs(true).map_err(|e| SimError::Stopped { time: 0.0, reason: e.to_string() })?;
        Ok(sim)
    }

    /// The tabulated model's tables (build cost, stated error bound) and how well they held in
    /// this run so far (None for the other models).
    pub fn tabulation_report(&self) -> Option<TabulationReport> {
        self.system.bearing.tabulation_report()
    }

    /// True for a [`bearing_element`](Self::bearing_element).
    pub fn is_bearing_element(&self) -> bool {
        self.system.prescribed
    }

    /// The integrator in use.
    pub fn integrator(&self) -> IntegratorKind {
        self.settings.integrator
    }

    /// Bound the wall-clock time of every [`step`](Self::step) to `seconds` (None: unbounded):
    /// a step past it ends with [`SimError::TimeLimit`] at the end of its last accepted
    /// integrator step, a valid state to continue from. Not part of the state (it shapes how
    /// long a host waits, not the solution).
    pub fn set_step_time_budget(&mut self, seconds: Option<f64>) -> Result<(), InputError> {
        match seconds {
            None => self.time_budget = None,
            Some(s) if s.is_finite() && s > 0.0 && s <= 1e6 => {
                self.time_budget = Some(std::time::Duration::from_secs_f64(s))
            }
            Some(s) => return Err(InputError::new("step time budget", s, "(0, 1e6] s, or none")),
        }
        Ok(())
    }

    /// The inputs the simulation runs with.
    pub fn inputs(&self) -> &Inputs {
        &self.inputs
    }

    /// Set new inputs for the coming steps, checked as a whole (nothing changes when they are
    /// refused). Outputs stay those of the current state until the next step or
    /// [`reevaluate`](Self::reevaluate). A change restarts the integration at the current time.
    pub fn set_inputs(&mut self, inputs: Inputs) -> Result<(), InputError> {
        inputs.check()?;
        self.limits.check(&inputs)?;
        if inputs != self.inputs {
            self.inputs = inputs;
            self.state.restart();
        }
        Ok(())
    }

    /// Set the journal of a bearing element for the next step without re-evaluating the outputs
    /// (they stay those of the previous journal until the step; see [`set_journal`]). The
    /// journal moves on at its velocity ([`place_journal_path`] gives it an acceleration too).
    ///
    /// [`set_journal`]: Self::set_journal
    /// [`place_journal_path`]: Self::place_journal_path
    pub fn place_journal(&mut self, journal: [f64; 4]) -> Result<(), InputError> {
        self.place_journal_path(journal, [0.0; 2])
    }

    /// Set the journal of a bearing element and its acceleration [m/s²] over the next step: it
    /// moves on x + v τ + a τ²/2 (a host that knows its rotor's acceleration gives a path whose
    /// velocity is continuous through the communication points; a chord at constant velocity
    /// kinks there, and the pads' response to each kink costs the integrator steps).
    pub fn place_journal_path(&mut self, journal: [f64; 4], acceleration: [f64; 2]) -> Result<(), InputError> {
        if !self.system.prescribed {
            return Err(InputError::new(
                "journal",
                "set",
                "a bearing element (this simulation integrates its journal)",
            ));
        }
        if let Some(i) = journal.iter().position(|v| !v.is_finite()) {
            let name = ["journal x", "journal y", "journal vx", "journal vy"][i];
            return Err(InputError::new(name, journal[i], "a finite value"));
        }
        if let Some(i) = acceleration.iter().position(|v| !v.is_finite()) {
            let name = ["journal ax", "journal ay"][i];
            return Err(InputError::new(name, acceleration[i], "a finite value"));
        }
        let acceleration = (acceleration != [0.0; 2]).then_some(acceleration);
        if journal != self.state.journal || acceleration != self.state.journal_acceleration {
            self.state.journal = journal;
            self.state.journal_acceleration = acceleration;
            self.state.restart();
        }
        Ok(())
    }

    /// Set the journal position [m] and velocity [m/s] of a bearing element; the outputs are
    /// re-evaluated (the massless pad rates that the next step starts from are left untouched).
    pub fn set_journal(&mut self, journal: [f64; 4]) -> Result<(), InputError> {
        let kept = (self.state.journal, self.state.journal_acceleration, self.state.carried.clone());
        let lookahead = self.state.lookahead.clone();
        self.place_journal(journal)?;
        if let Err(e) = self.refresh_outputs(false) {
            (self.state.journal, self.state.journal_acceleration, self.state.carried) = kept;
            self.state.lookahead = lookahead;
            let _ = self.refresh_outputs(false);
            return Err(InputError::new(
                "journal",
                format!("{journal:?}"),
                format!("a position the film can carry ({e})"),
            ));
        }
        Ok(())
    }

    /// Re-evaluate the outputs after the inputs changed (the massless pad rates that the next
    /// step starts from are left untouched).
    pub fn reevaluate(&mut self) -> Result<(), SolveError> {
        self.refresh_outputs(false)
    }

    /// `∂(Fx, Fy)/∂(x, y, ẋ, ẏ)` of the film force on the journal at the current state, pad
    /// positions held and massless pad rates following their constraints: the instantaneous
    /// linearisation a co-simulation master couples with (for the linear models it is their
    /// constant matrix).
    pub fn force_jacobian(&mut self) -> Result<[[f64; 4]; 2], SolveError> {
        self.system.reset_warm_starts();
        self.pack();
        let n = self.y.len();
        let y = self.y.clone();
        let t = self.state.time;
        let rows = self.system.outputs_len();
        let mut ode = SystemOde::new(&mut self.system, &self.inputs, &self.rates);
        let mut dy = vec![0.0; n];
        let mut out = vec![0.0; ode.outputs_len()];
        ode.rhs(t, &y, &mut dy, &mut out)?;
        let rates = ode.eval.rates.clone();
        let mut jac = DMatrix::zeros(n, n);
        let mut o = DMatrix::zeros(rows, n);
        self.system.jacobian(&self.inputs, t, &y, &rates, &mut jac, &mut o)?;
        Ok(self.system.force_jacobian(&jac, &o))
    }

    /// The system Jacobian ∂f/∂y at the current state, in the order of [`layout`](Self::layout).
    pub fn jacobian(&mut self) -> Result<DMatrix<f64>, SolveError> {
        self.system.reset_warm_starts();
        self.pack();
        let n = self.y.len();
        let y = self.y.clone();
        let t = self.state.time;
        let mut ode = SystemOde::new(&mut self.system, &self.inputs, &self.rates);
        let mut jac = DMatrix::zeros(n, n);
        let mut o = DMatrix::zeros(ode.outputs_len(), n);
        ode.jacobian(t, &y, &mut jac, &mut o)?;
        Ok(jac)
    }

    /// The bearing simulated.
    pub fn bearing(&self) -> &Bearing {
        self.system.bearing.geometry()
    }

    /// The largest speed and forces this simulation accepts.
    pub fn limits(&self) -> InputLimits {
        self.limits
    }

    /// The named layout of the state vector.
    pub fn layout(&self) -> &StateLayout {
        &self.system.layout
    }

    /// Each pad's pressure field [Pa] at the last evaluation, `(rows θ, columns z, values)` (see
    /// `PadFilm::pressure_field`); only the nonlinear model solves pressures (else empty).
    pub fn pressure_fields(&self) -> Vec<(usize, usize, Vec<f64>)> {
        self.system.bearing.pressure_fields()
    }

    /// Each pad's flows and viscous power at the current state. The nonlinear model solves each
    /// film once more for them (so ask once per output row, not per step of a host); the linear
    /// models report those of the static equilibrium at the current speed (they have no film of
    /// their own). A thermal bearing's temperature field is the equilibrium's, frozen.
    pub fn pad_flows(&mut self) -> Result<Vec<crate::film::PadFlow>, SimError> {
        self.pack();
        let omega = self.inputs.speed.at(self.state.time).0;
        let time = self.state.time;
        self.system
            .pad_flows(omega, &self.y, &self.rates)
            .map_err(|e| SimError::Stopped { time, reason: e.to_string() })
    }

    /// The film thickness below which a step stops [m].
    pub fn min_film_limit(&self) -> f64 {
        self.system.min_film
    }

    pub fn kind(&self) -> ModelKind {
        self.kind
    }

    /// The names of the rotor model's own states (its output columns: `disk_x` …).
    pub fn rotor_state_names(&self) -> Vec<String> {
        self.system.rotor.states().into_iter().map(|s| s.name).collect()
    }

    /// The rotor model's stations (the journal first).
    pub fn rotor_stations(&self) -> Vec<rotor::Station> {
        self.system.rotor.stations()
    }

    /// The static equilibrium the simulation started from.
    pub fn equilibrium(&self) -> &Equilibrium {
        &self.equilibrium
    }

    pub fn state(&self) -> &SimState {
        &self.state
    }

    /// Outputs at the current state.
    pub fn outputs(&self) -> Outputs {
        Outputs {
            time: self.state.time,
            speed: self.inputs.speed.at(self.state.time).0,
            angle: self.state.angle,
            journal: self.state.journal,
            disk: self.state.disk,
            rotor: self.state.rotor_states().to_vec(),
            force: [self.last.bearing.fx, self.last.bearing.fy],
            pads: self.state.pads.clone(),
            pad_loads: self.last.radial.clone(),
            min_film: self.last.bearing.min_film,
            max_pressure: self.last.bearing.max_pressure,
            flow: self.last.flow,
            others: self
                .last
                .others
                .iter()
                .zip(&self.state.other_pads)
                .zip(self.other_bearing_nodes())
                .map(|((e, pads), node)| BearingOutputs {
                    node,
                    force: [e.bearing.fx, e.bearing.fy],
                    pads: pads.clone(),
                    pad_loads: e.radial.clone(),
                    min_film: e.bearing.min_film,
                    max_pressure: e.bearing.max_pressure,
                    flow: e.flow,
                })
                .collect(),
        }
    }

    /// The nodes of the bearings after the first (a rotor of matrices on several bearings).
    pub fn other_bearing_nodes(&self) -> Vec<usize> {
        let stations = self.system.rotor.stations();
        self.system
            .rotor
            .other_bearings()
            .iter()
            .map(|b| match stations[b.station].name {
                rotor::StationName::Node(n) => n,
                _ => unreachable!("a rotor on several bearings is one of matrices"),
            })
            .collect()
    }

    /// The node of the first bearing, under a rotor of matrices (None for the rigid and the
    /// Jeffcott rotor).
    pub fn first_bearing_node(&self) -> Option<usize> {
        match self.system.rotor.stations().first()?.name {
            rotor::StationName::Node(n) => Some(n),
            _ => None,
        }
    }

    /// The state vector of the current state.
    fn pack(&mut self) {
        let l = &self.system.layout;
        let s = &self.state;
        self.y[ANGLE] = s.angle;
        self.y[l.journal..l.journal + 4].copy_from_slice(&s.journal);
        self.y[l.rotor..l.rotor + l.rotor_len].copy_from_slice(s.rotor_states());
        for (slot, p) in l.all_pads().zip(s.all_pads()) {
            for (o, v) in [
                (slot.tilt, p.tilt),
                (slot.tilt_rate, p.tilt_rate),
                (slot.pivot, p.pivot),
                (slot.pivot_rate, p.pivot_rate),
            ] {
                if let Some(i) = o {
                    self.y[i] = v;
                }
            }
        }
    }

    /// The current state from a state vector `y` and the condensed rates `rates`.
    fn unpack(&mut self, y: &[f64], rates: &[PadRates]) {
        let l = &self.system.layout;
        let s = &mut self.state;
        s.angle = y[ANGLE];
        s.journal.copy_from_slice(&y[l.journal..l.journal + 4]);
        s.rotor_states_mut().copy_from_slice(&y[l.rotor..l.rotor + l.rotor_len]);
        for ((slot, p), r) in l.all_pads().zip(s.all_pads_mut()).zip(rates) {
            let get = |o: Option<usize>, fallback: f64| o.map_or(fallback, |i| y[i]);
            p.tilt = get(slot.tilt, p.tilt);
            p.tilt_rate = get(slot.tilt_rate, r.tilt_rate);
            p.pivot = get(slot.pivot, p.pivot);
            p.pivot_rate = get(slot.pivot_rate, r.pivot_rate);
        }
    }

    /// Evaluate the bearing at the current state for its outputs. With `update_rates` the
    /// condensed massless rates are solved too (at the start); otherwise they are left exactly as
    /// they are, since they are the warm start that the next step must see (bit-identical
    /// restore). Algebraic rates follow their constraints at once (the journal or the inputs may
    /// just have moved): they are solved and kept.
    fn refresh_outputs(&mut self, update_rates: bool) -> Result<(), SolveError> {
        self.system.reset_warm_starts();
        self.pack();
        let mut dy = vec![0.0; self.y.len()];
        let t = self.state.time;
        let mut y = self.y.clone();
        self.system.make_consistent(&self.inputs, t, &mut y)?;
        let mut eval = Evaluation::default();
        self.system.rhs(&self.inputs, t, &y, &mut dy, &self.rates, &mut eval)?;
        eval.flow = self.system.last_flows(self.inputs.speed.at(t).0)?;
        let rates = if update_rates { eval.rates.clone() } else { self.rates.clone() };
        self.unpack(&y, &rates);
        self.rates = rates;
        self.last = eval;
        Ok(())
    }

    /// True when every bearing's outputs come from the integrator's step ends (the nonlinear and
    /// the tabulated models), not from an evaluation at the output time (the linear ones).
    fn interpolates_outputs(&self) -> bool {
        let film = |k: ModelKind| matches!(k, ModelKind::Nonlinear | ModelKind::Tabulated);
        film(self.kind) && self.other_kinds.iter().all(|&k| film(k))
    }

    /// The state and outputs at the current time from the Rosenbrock memory (the dense output of
    /// the step containing it); a linear model's outputs evaluated exactly there.
    fn load_memory(&mut self, memory: &StepMemory) -> Result<(), SolveError> {
        let time = self.state.time;
        let pads = self.state.pads.len();
        let mut y = vec![0.0; self.y.len()];
        let mut out = vec![0.0; self.system.outputs_len() + STEP_END_OUTPUTS * self.system.layout.bearings()];
        integrator::rosenbrock::interpolate(memory, time, &mut y, &mut out);
        let omega = self.inputs.speed.at(time).0;
        let min_film = self.system.min_film_of(omega, &y);
        let other_films = self.system.other_min_films(omega, &y);
        // Condensed massless rates: the derivative of their positions' dense output.
        let mut slope = vec![0.0; self.y.len()];
        integrator::rosenbrock::interpolate_slope(memory, time, &mut slope);
        for (r, s) in self.rates.iter_mut().zip(self.system.layout.all_pads()) {
            if let (Some(i), None) = (s.tilt, s.tilt_rate) {
                r.tilt_rate = slope[i];
            }
            if let (Some(i), None) = (s.pivot, s.pivot_rate) {
                r.pivot_rate = slope[i];
            }
        }
        let rates = self.rates.clone();
        self.unpack(&y, &rates);
        self.y = y;
        if self.interpolates_outputs() {
            let e = &out[2 + pads..];
            self.last.bearing = BearingOutput { fx: out[0], fy: out[1], min_film, max_pressure: e[0] };
            self.last.radial.clear();
            self.last.radial.extend_from_slice(&out[2..2 + pads]);
            self.last.flow = flow_of(e);
            let step_ends = self.system.outputs_len();
            self.last.others.resize(self.system.others.len(), Default::default());
            for (k, (o, min_film)) in self.last.others.iter_mut().zip(other_films).enumerate() {
                let at = self.system.output_offset(k + 1);
                let n = self.system.layout.others[k].pads.len();
                let e = &out[step_ends + (k + 1) * STEP_END_OUTPUTS..];
                o.bearing = BearingOutput { fx: out[at], fy: out[at + 1], min_film, max_pressure: e[0] };
                o.radial.clear();
                o.radial.extend_from_slice(&out[at + 2..at + 2 + n]);
                o.flow = flow_of(e);
            }
            Ok(())
        } else {
            // A linear model evaluates in microseconds: its outputs and condensed rates exactly.
            // (The tabulated model is as cheap, but its outputs come from the step ends like the
            // nonlinear model's, so that the two agree row by row.)
            self.refresh_outputs(true)
        }
    }
}

/// The inputs (already finite) within `limits`, the settings a simulation can run with, and a
/// start at a speed the film carries: the initial speed [rad/s].
fn check_start(inputs: &Inputs, limits: &InputLimits, settings: &Settings) -> Result<f64, SimError> {
    limits.check(inputs)?;
    check_settings(settings)?;
    if settings.massless == Massless::Algebraic && settings.integrator == IntegratorKind::Dopri5 {
        return Err(InputError::new(
            "massless",
            "algebraic",
            "condensed with the explicit integrator (algebraic rows need a linearly implicit one)",
        )
        .into());
    }
    let (omega0, _) = inputs.speed.at(0.0);
    if !(omega0 > 0.0) {
        return Err(InputError::new(
            "speed at t = 0",
            format!("{omega0} rad/s"),
            "a speed > 0 (the film carries no load at rest: start a run-up from a low speed)",
        )
        .into());
    }
    Ok(omega0)
}

/// Tolerances and limits a simulation can run with.
fn check_settings(s: &Settings) -> Result<(), InputError> {
    let t = &s.tolerances;
    if !(t.rtol.is_finite() && t.rtol > 0.0 && t.rtol < 0.1) {
        return Err(InputError::new("relative tolerance", t.rtol, "(0, 0.1)"));
    }
    if !(t.min_step.is_finite() && t.min_step > 0.0 && t.max_step.is_finite() && t.max_step >= t.min_step) {
        return Err(InputError::new(
            "step limits",
            format!("{} to {} s", t.min_step, t.max_step),
            "0 < min_step <= max_step, finite",
        ));
    }
    if !(s.min_film_fraction.is_finite() && s.min_film_fraction > 0.0 && s.min_film_fraction < 1.0) {
        return Err(InputError::new("min_film_fraction", s.min_film_fraction, "(0, 1): a fraction of Cp"));
    }
    Ok(())
}

/// The integrator's absolute error scales of a bearing's pad states: tilts Cp / Rpiv, deflections
/// Cp, their rates those times Ω_max, times the relative tolerance.
/// The integrator's absolute error scales of a layout of `n` states before the pads': the rotor
/// angle's `rtol`, the journal's and the rotor model's own states by their physical sizes
/// (clearance-scaled, [`rotor::error_scale`]); the pads' slots are left at `rtol · clearance`
/// for [`pad_scales`]. One place for a rotor on one bearing and on several.
fn rotor_scales(
    layout: &StateLayout,
    rotor_states: &[rotor::RotorState],
    clearance: f64,
    omega_max: f64,
    rtol: f64,
) -> Vec<f64> {
    let mut scale = vec![rtol * clearance; layout.len()];
    scale[ANGLE] = rtol;
    let journal_sizes = [StateSize::Position, StateSize::Position, StateSize::Velocity, StateSize::Velocity];
    let sizes = journal_sizes.into_iter().chain(rotor_states.iter().map(|s| s.size));
    for (i, size) in (layout.journal..).zip(sizes) {
        scale[i] = rotor::error_scale(rtol, size, clearance, omega_max);
    }
    scale
}

fn pad_scales(pads: &[layout::PadSlots], clearance: f64, rpiv: f64, omega_max: f64, rtol: f64, scale: &mut [f64]) {
    let tilt = clearance / rpiv;
    for s in pads {
        for (slot, sc) in [
            (s.tilt, tilt),
            (s.tilt_rate, tilt * omega_max),
            (s.pivot, clearance),
            (s.pivot_rate, clearance * omega_max),
        ] {
            if let Some(i) = slot {
                scale[i] = rtol * sc;
            }
        }
    }
}

/// The bearing model `kind` of `model` about its static equilibrium `eq` at the initial speed.
fn bearing_dynamics(
    kind: ModelKind,
    model: BearingModel,
    eq: &Equilibrium,
    omega0: f64,
    settings: &Settings,
    store: Arc<dyn TableStore>,
) -> Result<Box<dyn BearingDynamics>, SimError> {
    Ok(match kind {
        ModelKind::Nonlinear => {
            let mut model = model;
            // Pads flooded at equilibrium keep their full film for small motions, as the
            // linear models' full-film matrices assume (see `FLOODED_MARGIN`).
            for (film, p) in model.films.iter_mut().zip(&eq.pads) {
                if p.loads.flooded {
                    film.set_flooded_margin(FLOODED_MARGIN);
                }
            }
            Box::new(bearing::nonlinear::NonlinearBearing::new(model)) as Box<dyn BearingDynamics>
        }
        ModelKind::Tabulated => {
            // The films as the equilibrium left them (a thermal bearing's frozen viscosity).
            let copy = BearingModel { bearing: model.bearing.clone(), films: model.films.clone() };
            let speeds = bearing::speed_table::SpeedTable::new(copy, eq);
            // The table reaches a little below the film limit at which the run stops.
            let limit = 0.9 * settings.min_film_fraction;
            let b = bearing::tabulated::TabulatedBearing::new(model, speeds, omega0, limit, Default::default(), store)
                .map_err(|e| SimError::Stopped { time: 0.0, reason: format!("the film tables: {e}") })?;
            Box::new(b) as Box<dyn BearingDynamics>
        }
        _ => Box::new(bearing::linearised::LinearBearing::new(kind, bearing::speed_table::SpeedTable::new(model, eq))),
    })
}

/// The flows and power among the step-end outputs `e` (after the peak pressure).
fn flow_of(e: &[f64]) -> crate::equilibrium::BearingFlow {
    crate::equilibrium::BearingFlow { power_loss: e[1], inlet: e[2], side: e[3], outlet: e[4], squeeze: e[5] }
}
