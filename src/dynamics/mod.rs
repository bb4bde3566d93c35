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
//! within the step the journal moves on at that constant velocity (the first-order hold a
//! co-simulation master gives), and only the pad DOFs are integrated.
//!
//! With the Rosenbrock integrator the simulation may have integrated beyond its current time
//! (the step is not capped by the output interval): the state at the current time is the dense
//! output of the step containing it, and the integrator's memory is part of [`SimState`]. A
//! change of the inputs restarts the integration from the current time.

pub mod bearing;
pub mod exchange;
pub mod integrator;
pub mod layout;
pub mod linear;
pub mod machine;
pub mod record;
pub mod rotor;
pub mod speed;
pub(crate) mod system;

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use std::sync::Arc;

pub use bearing::tabulated::{NoStore, TableGrid, TableStore, TabulationReport};
pub use bearing::{BearingOutput, ModelKind, PadRates};
pub use integrator::{DEFAULT_RTOL, IntegratorKind, Tolerances};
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
}

impl SimState {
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

/// A harmonic force on the journal: `amplitude · cos(2π f t + phase)` along x or y.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct HarmonicForce {
    /// 0 = x, 1 = y.
    pub axis: usize,
    /// [N]
    pub amplitude: f64,
    /// [Hz]
    pub frequency: f64,
    /// [rad]
    pub phase: f64,
}

impl HarmonicForce {
    /// The force at time t.
    pub fn at(&self, t: f64) -> f64 {
        self.amplitude * (2.0 * std::f64::consts::PI * self.frequency * t + self.phase).cos()
    }

    fn check(&self, k: usize) -> Result<(), InputError> {
        let f = format!("harmonics[{k}]");
        if self.axis > 1 {
            return Err(InputError::new(format!("{f}.axis"), self.axis, "0 (x) or 1 (y)"));
        }
        for (name, v) in [("amplitude", self.amplitude), ("frequency", self.frequency), ("phase", self.phase)] {
            if !v.is_finite() {
                return Err(InputError::new(format!("{f}.{name}"), v, "a finite number"));
            }
        }
        if self.frequency < 0.0 {
            return Err(InputError::new(format!("{f}.frequency"), self.frequency, "a frequency >= 0 Hz"));
        }
        Ok(())
    }
}

/// Inputs that may change between steps.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Inputs {
    pub speed: SpeedProfile,
    /// Static load on the journal [N] (gravity or its share of the rotor weight).
    pub static_load: [f64; 2],
    /// Constant external force on the journal [N].
    pub external: [f64; 2],
    pub harmonics: Vec<HarmonicForce>,
}

impl Inputs {
    /// Every value finite (and the speed profile valid).
    pub fn check(&self) -> Result<(), InputError> {
        self.speed.check()?;
        for (name, v) in [
            ("static_load[0]", self.static_load[0]),
            ("static_load[1]", self.static_load[1]),
            ("external[0]", self.external[0]),
            ("external[1]", self.external[1]),
        ] {
            if !v.is_finite() {
                return Err(InputError::new(name, v, "a finite force in N"));
            }
        }
        self.harmonics.iter().enumerate().try_for_each(|(k, h)| h.check(k))
    }
}

/// Settings of a simulation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Settings {
    pub tolerances: Tolerances,
    /// The simulation stops when the minimum film falls below this fraction of Cp.
    pub min_film_fraction: f64,
    #[serde(default)]
    pub integrator: IntegratorKind,
    /// How massless pad DOFs enter the state (see [`layout`]).
    #[serde(default)]
    pub massless: Massless,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            tolerances: Tolerances::default(),
            min_film_fraction: 0.02,
            integrator: IntegratorKind::default(),
            massless: Massless::default(),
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
}

/// Why a step stopped early; the simulation keeps its last valid state.
#[derive(Debug, Clone, PartialEq)]
pub enum SimError {
    Input(InputError),
    /// The film could not carry the load, or the solution left the model's valid range.
    Stopped {
        time: f64,
        reason: String,
    },
    /// The step spent its evaluation budget (`Tolerances::max_evaluations`) and ended at `time`,
    /// the end of its last accepted integrator step. The state there is valid: the simulation
    /// may continue (with shorter steps, or a larger budget).
    WorkLimit {
        time: f64,
        evaluations: usize,
    },
    /// The step spent its wall-clock budget ([`Simulation::set_step_time_budget`]) and ended at
    /// `time`, the end of its last accepted integrator step: a valid state, as for `WorkLimit`.
    TimeLimit {
        time: f64,
        seconds: f64,
    },
}

impl std::fmt::Display for SimError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SimError::Input(e) => e.fmt(f),
            SimError::Stopped { time, reason } => write!(f, "simulation stopped at t = {time:.6} s: {reason}"),
            SimError::TimeLimit { time, seconds } => write!(
                f,
                "the step spent its wall-clock budget of {seconds} s and ended at t = {time:.6} s (the dynamics are \
                 very stiff here, film nearly closed?)"
            ),
            SimError::WorkLimit { time, evaluations } => write!(
                f,
                "the step spent its budget of {evaluations} evaluations and ended at t = {time:.6} s (the dynamics \
                 are very stiff here, film nearly closed?)"
            ),
        }
    }
}

/// The largest inputs the model is used for, from the bearing's size.
///
/// - Speed: a journal surface speed of 200 m/s. Beyond it the isoviscous, laminar-to-turbulent
///   film model is outside the range its correlations were fitted for (large high-speed
///   bearings run up to about 120–150 m/s; API 617 machines rarely pass 100 m/s).
/// - Force: a specific load of 50 MPa on the projected area L·D, 2.4 times the 20.7 MPa static
///   limit of babbitted pads (ASTM B23 grade 2, see `plausibility`): no oil film carries it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InputLimits {
    /// [rad/s]
    pub max_speed: f64,
    /// Magnitude of a force on the journal [N].
    pub max_force: f64,
}

/// Journal surface speed above which inputs are refused [m/s].
pub const MAX_SURFACE_SPEED: f64 = 200.0;
/// Specific load above which forces are refused [Pa].
pub const MAX_SPECIFIC_LOAD: f64 = 50e6;

impl InputLimits {
    pub fn of(bearing: &Bearing) -> Self {
        InputLimits {
            max_speed: MAX_SURFACE_SPEED / bearing.radius,
            max_force: MAX_SPECIFIC_LOAD * bearing.length * 2.0 * bearing.radius,
        }
    }

    /// `inputs` within the limits (values already finite).
    pub fn check(&self, inputs: &Inputs) -> Result<(), InputError> {
        let speeds: Vec<f64> = match &inputs.speed {
            SpeedProfile::Constant(w) => vec![*w],
            SpeedProfile::Piecewise(p) => p.iter().map(|q| q.1).collect(),
            SpeedProfile::Ramp { speed, .. } => vec![*speed],
        };
        for w in speeds {
            self.check_speed(w)?;
        }
        for (name, f) in [("static_load", inputs.static_load), ("external force", inputs.external)] {
            self.check_force(name, f[0].hypot(f[1]))?;
        }
        for (k, h) in inputs.harmonics.iter().enumerate() {
            self.check_force(&format!("harmonics[{k}].amplitude"), h.amplitude.abs())?;
        }
        Ok(())
    }

    pub fn check_speed(&self, w: f64) -> Result<(), InputError> {
        if w > self.max_speed {
            return Err(InputError::new(
                "speed",
                format!("{w} rad/s"),
                format!(
                    "0 to {:.1} rad/s ({:.0} rpm, a journal surface speed of {MAX_SURFACE_SPEED} m/s)",
                    self.max_speed,
                    self.max_speed * 30.0 / std::f64::consts::PI
                ),
            ));
        }
        Ok(())
    }

    fn check_force(&self, name: &str, magnitude: f64) -> Result<(), InputError> {
        if magnitude > self.max_force {
            return Err(InputError::new(
                name,
                format!("{magnitude} N"),
                format!(
                    "a magnitude up to {:.4e} N (a specific load of {} MPa on L·D; no oil film carries more)",
                    self.max_force,
                    MAX_SPECIFIC_LOAD * 1e-6
                ),
            ));
        }
        Ok(())
    }
}

impl std::error::Error for SimError {}

impl From<InputError> for SimError {
    fn from(e: InputError) -> Self {
        SimError::Input(e)
    }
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

/// The system, the inputs and the rate warm starts, as an [`Ode`] for the integrators. The
/// outputs are (Fx, Fy, Fr₁…Frₙ) with Jacobian rows, then the [`STEP_END_OUTPUTS`] (max
/// pressure, power loss, inlet, side, outlet and squeeze flow) evaluated at step ends only.
struct SystemOde<'a> {
    system: &'a mut System,
    inputs: &'a Inputs,
    warm: &'a [PadRates],
    eval: Evaluation,
    /// The spin speed of the last `rhs`.
    omega: f64,
    /// The wall-clock deadline of the step under way: an evaluation past it fails with
    /// [`SolveError::Deadline`], so that one integrator step (four stages and a Jacobian) cannot
    /// carry a step far past its budget.
    deadline: Option<std::time::Instant>,
}

/// Outputs of the integrators' memory without Jacobian rows: max pressure, power loss, inlet,
/// side, outlet and squeeze flow (after Fx, Fy and the pads' radial loads).
const STEP_END_OUTPUTS: usize = 6;

/// The step-end outputs from an evaluation's peak pressure and flows.
fn step_end_values(max_pressure: f64, f: &crate::equilibrium::BearingFlow) -> [f64; STEP_END_OUTPUTS] {
    [max_pressure, f.power_loss, f.inlet, f.side, f.outlet, f.squeeze]
}

impl<'a> SystemOde<'a> {
    fn check_deadline(&self) -> Result<(), SolveError> {
        match self.deadline {
            Some(d) if std::time::Instant::now() >= d => Err(SolveError::Deadline),
            _ => Ok(()),
        }
    }

    fn new(system: &'a mut System, inputs: &'a Inputs, warm: &'a [PadRates]) -> Self {
        SystemOde { system, inputs, warm, eval: Evaluation::default(), omega: 0.0, deadline: None }
    }
}

impl Ode for SystemOde<'_> {
    fn len(&self) -> usize {
        self.system.len()
    }
    fn outputs_len(&self) -> usize {
        self.system.outputs_len() + STEP_END_OUTPUTS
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
        Ok(())
    }
    fn step_end(&mut self, out: &mut [f64]) {
        // A linear model's table point exists (the rhs just used it); a film read cannot fail.
        let flow = self.system.last_flows(self.omega).unwrap_or_default();
        self.eval.flow = flow;
        let k = self.system.outputs_len();
        out[k..k + STEP_END_OUTPUTS].copy_from_slice(&step_end_values(self.eval.bearing.max_pressure, &flow));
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
        self.eval.rates.resize(self.system.layout.pads.len(), PadRates::default());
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
        self.system.min_film_of(omega, y) - self.system.min_film
    }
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
        limits.check(&inputs)?;
        check_settings(&settings)?;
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
        let n = layout.len();
        // Absolute error scales: positions Cp, velocities Cp Ω_max, tilts Cp / Rpiv.
        let omega_max = inputs.speed.max_until(0.0).max(1.0);
        let rtol = settings.tolerances.rtol;
        let mut scale = vec![rtol * clearance; n];
        scale[ANGLE] = rtol;
        let journal_sizes = [StateSize::Position, StateSize::Position, StateSize::Velocity, StateSize::Velocity];
        let sizes = journal_sizes.into_iter().chain(rotor_states.iter().map(|s| s.size));
        for (i, size) in (layout.journal..).zip(sizes) {
            scale[i] = rotor::error_scale(rtol, size, clearance, omega_max);
        }
        let tilt = clearance / rpiv;
        for s in &layout.pads {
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
        };
        let dynamics = match kind {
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
                let speeds = bearing::speed_table::SpeedTable::new(copy, &eq);
                // The table reaches a little below the film limit at which the run stops.
                let limit = 0.9 * settings.min_film_fraction;
                let b =
                    bearing::tabulated::TabulatedBearing::new(model, speeds, omega0, limit, Default::default(), store)
                        .map_err(|e| SimError::Stopped { time: 0.0, reason: format!("the film tables: {e}") })?;
                Box::new(b)
            }
            _ => Box::new(bearing::linearised::LinearBearing::new(
                kind,
                bearing::speed_table::SpeedTable::new(model, &eq),
            )),
        };
        let min_film = settings.min_film_fraction * clearance;
        let system = System::new(layout, rotor, dynamics, prescribed, min_film);
        let stepper = integrator::stepper(settings.integrator, n, system.outputs_len() + STEP_END_OUTPUTS);
        let mut state = state;
        let rest = system.rotor.rest_states([eq.x, eq.y]);
        match system.rotor.saved_as() {
            SavedAs::Disk if rest.len() == 4 => state.disk = Some([rest[0], rest[1], rest[2], rest[3]]),
            SavedAs::Disk => assert!(rest.is_empty(), "a rotor saved as `disk` has four states or none"),
            SavedAs::Rotor => state.rotor = rest,
        }
        let n_pads = state.pads.len();
        let mut sim = Simulation {
            kind,
            system,
            inputs,
            settings,
            equilibrium: eq,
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
        self.system.bearing.reset_warm_starts();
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
        self.system.bearing.reset_warm_starts();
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

    /// Restore a state (from [`state`](Self::state) of a simulation of the same bearing, rotor,
    /// model and integrator). A state from outside is checked against this simulation before it
    /// is taken, every refusal naming the field: its values finite, its time >= 0; the fields
    /// that are no state of this model (a rigid pivot's deflection, a fixed pad's tilt) its own;
    /// a pivot force within what any film carries; a film open at the state; the integrator
    /// memory's stored outputs and slopes what the model gives at its step ends. Condensed
    /// massless rates are warm starts: solved from their constraints at the state, and replaced
    /// where they are not close. On refusal nothing changes.
    pub fn set_state(&mut self, state: SimState) -> Result<(), InputError> {
        let own = self.system.layout.rotor_len;
        let shape = match self.system.rotor.saved_as() {
            SavedAs::Disk => state.disk.map_or(0, |d| d.len()) == own && state.rotor.is_empty(),
            SavedAs::Rotor => state.disk.is_none() && state.rotor.len() == own,
        };
        if state.pads.len() != self.state.pads.len() || !shape {
            return Err(InputError::new("state", "shape", "a state of a simulation of the same bearing and rotor"));
        }
        check_state_values(&state)?;
        self.check_constant_fields(&state)?;
        if let Some(m) = &state.lookahead {
            if m.end.y.len() != self.y.len() || !self.stepper.keeps_memory() {
                return Err(InputError::new("state", "integrator memory", "a state of the same model and integrator"));
            }
            m.check(self.y.len(), self.system.outputs_len() + STEP_END_OUTPUTS)
                .map_err(|e| InputError::new("state.lookahead", e, "the memory of an accepted step"))?;
            if !(m.start.t <= state.time && state.time <= m.end.t) {
                return Err(InputError::new(
                    "state.lookahead",
                    format!("step [{}, {}] s for a state at {} s", m.start.t, m.end.t, state.time),
                    "the step containing the state's time",
                ));
            }
        }
        if let Some(c) = &state.carried {
            c.check(self.y.len(), self.system.outputs_len() + STEP_END_OUTPUTS).map_err(|e| {
                InputError::new("state.carried", e, "what a restart carries over from an accepted step")
            })?;
        }
        // What a refusal puts back exactly (outputs included: no re-evaluation).
        let kept = (self.rates.clone(), self.last.clone(), self.y.clone());
        let kept_state = std::mem::replace(&mut self.state, state);
        let refuse = |sim: &mut Self, e: InputError| {
            sim.state = kept_state.clone();
            (sim.rates, sim.last, sim.y) = kept.clone();
            Err(e)
        };
        if let Err(e) = self.check_film_open() {
            return refuse(self, e);
        }
        if let Some(memory) = self.state.lookahead.clone() {
            // The state must be the memory's dense output at its time (as `step` leaves it):
            // a state edited apart from its memory would continue from the memory, not from it.
            let mut y = vec![0.0; self.y.len()];
            let mut out = vec![0.0; self.system.outputs_len() + STEP_END_OUTPUTS];
            integrator::rosenbrock::interpolate(&memory, self.state.time, &mut y, &mut out);
            self.pack();
            let algebraic = self.system.algebraic();
            let off = (0..y.len()).find(|&i| {
                !algebraic[i] && (y[i] - self.y[i]).abs() > 1e-12 * y[i].abs().max(self.y[i].abs()) + 1e-300
            });
            if let Some(i) = off {
                let (memory_value, state_value) = (y[i], self.y[i]);
                let e = InputError::new(
                    self.component_name(i),
                    format!("{state_value} in the state, {memory_value} in its integrator memory"),
                    "a state whose values are its integrator memory's at its time",
                );
                return refuse(self, e);
            }
        }
        if let Some(memory) = self.state.lookahead.clone()
            && let Err(e) = self.check_memory(&memory)
        {
            return refuse(self, e);
        }
        self.rates =
            self.state.pads.iter().map(|p| PadRates { tilt_rate: p.tilt_rate, pivot_rate: p.pivot_rate }).collect();
        let restored = match self.state.lookahead.clone() {
            // The condensed rates are the memory's (the slope of its dense output).
            Some(memory) => self.load_memory(&memory),
            None => self.solve_stored_rates().and_then(|()| self.refresh_outputs(false)),
        };
        if let Err(e) = restored {
            return refuse(self, InputError::new("state", e, "a state the film can carry"));
        }
        Ok(())
    }

    /// The field of a state that component `i` of the state vector holds, as it is written
    /// (`state.pads[2].tilt`).
    fn component_name(&self, i: usize) -> String {
        let l = &self.system.layout;
        if i == ANGLE {
            return "state.angle".into();
        }
        if (l.journal..l.journal + 4).contains(&i) {
            return format!("state.journal[{}]", i - l.journal);
        }
        if (l.rotor..l.rotor + l.rotor_len).contains(&i) {
            let field = match self.system.rotor.saved_as() {
                SavedAs::Disk => "disk",
                SavedAs::Rotor => "rotor",
            };
            return format!("state.{field}[{}]", i - l.rotor);
        }
        for (k, s) in l.pads.iter().enumerate() {
            for (slot, name) in
                [(s.tilt, "tilt"), (s.tilt_rate, "tilt_rate"), (s.pivot, "pivot"), (s.pivot_rate, "pivot_rate")]
            {
                if slot == Some(i) {
                    return format!("state.pads[{k}].{name}");
                }
            }
        }
        format!("state component {i}")
    }

    /// The fields of a restored state that are no state of this simulation's layout (a fixed
    /// pad's tilt, a rigid pivot's deflection, their rates; every pad field of the synchronous
    /// model) never change in a run: they must be this simulation's (a rigid pivot's deflection
    /// and rate are 0). Otherwise they would be returned as outputs (a rigid pad's `pivot` of
    /// −1 m was). A flexible pivot's deflection must not need a pivot force beyond what any film
    /// carries (the force limit of the inputs).
    fn check_constant_fields(&self, s: &SimState) -> Result<(), InputError> {
        let geometry = self.system.bearing.geometry();
        let max_force = self.limits.max_force;
        let pads = self.system.layout.pads.iter().zip(&s.pads).zip(&self.state.pads).zip(&geometry.pads);
        for (k, (((slot, given), own), pad)) in pads.enumerate() {
            // A condensed massless rate has no slot of its own but follows its position's.
            let fields = [
                ("tilt", slot.tilt.is_some(), given.tilt, own.tilt),
                ("tilt_rate", slot.tilt.is_some(), given.tilt_rate, own.tilt_rate),
                ("pivot", slot.pivot.is_some(), given.pivot, own.pivot),
                ("pivot_rate", slot.pivot.is_some(), given.pivot_rate, own.pivot_rate),
            ];
            for (name, free, value, fixed) in fields {
                if free || value == fixed {
                    continue;
                }
                let why = match name {
                    "pivot" | "pivot_rate" if pad.pivot.is_none() => "the pad's pivot is rigid",
                    "tilt" | "tilt_rate" if pad.fixed => "the pad is fixed",
                    _ => "this model has no such state: the value it keeps",
                };
                return Err(InputError::new(format!("state.pads[{k}].{name}"), value, format!("{fixed} ({why})")));
            }
            if let (Some(law), Some(_)) = (pad.pivot, slot.pivot) {
                let force = law.force(given.pivot).0;
                if !(force.abs() <= max_force) {
                    return Err(InputError::new(
                        format!("state.pads[{k}].pivot"),
                        format!("{} m (a pivot force of {force:.4e} N)", given.pivot),
                        format!(
                            "a deflection whose pivot force is at most {max_force:.4e} N (50 MPa on L·D: no film carries more)"
                        ),
                    ));
                }
            }
        }
        Ok(())
    }

    /// The film open at the current state, from its geometry alone: a journal outside the
    /// clearance the pads leave it (or a tilt or deflection that closes a pad on it) is no state
    /// any film carries.
    fn check_film_open(&mut self) -> Result<(), InputError> {
        self.pack();
        let omega = self.inputs.speed.at(self.state.time).0;
        let y = self.y.clone();
        let min_film = self.system.min_film_of(omega, &y);
        if min_film > 0.0 {
            return Ok(());
        }
        let s = &self.state;
        let cp = self.system.bearing.geometry().clearance;
        let e = s.journal[0].hypot(s.journal[1]);
        let tilts: Vec<String> = s.pads.iter().map(|p| format!("{:e}", p.tilt)).collect();
        let pivots: Vec<String> = s.pads.iter().map(|p| format!("{:e}", p.pivot)).collect();
        Err(InputError::new(
            "state.journal, state.pads",
            format!(
                "journal at ({:e}, {:e}) m (e = {:.4} Cp), pad tilts [{}] rad, pivots [{}] m",
                s.journal[0],
                s.journal[1],
                e / cp,
                tilts.join(", "),
                pivots.join(", ")
            ),
            format!(
                "a journal inside the clearance the pads leave it (the film there is closed: its minimum thickness is {min_film:.4e} m)"
            ),
        ))
    }

    /// The integrator memory of a restored state against the model at its two step ends: the
    /// outputs stored there (film force, pad loads, peak pressure, power, flows: what the dense
    /// output returns) and f (its slopes, and the next step's first stage) must be what the model
    /// gives at those states, to 1e-6 (the film solves' and the massless rates' convergence from
    /// another warm start); the output slopes it interpolates with must be those its own output
    /// Jacobian and slopes make (the end's exactly, as the step computed them; the start's, from
    /// an earlier Jacobian, within their size). An injected 1e307 came back as bearing_force_y.
    /// The state Jacobian is not checked: it only shapes the steps (a W-method keeps its order
    /// with any Jacobian), never a value returned.
    fn check_memory(&mut self, m: &StepMemory) -> Result<(), InputError> {
        let n = self.y.len();
        let sloped = self.system.outputs_len();
        let nout = sloped + STEP_END_OUTPUTS;
        let pads = self.state.pads.len();
        let b = self.system.bearing.geometry();
        let (radius, length, cp) = (b.radius, b.length, b.clearance);
        let (max_force, w) = (self.limits.max_force, self.limits.max_speed);
        let rtol = self.settings.tolerances.rtol;
        // Absolute floors of the comparisons: 1e-9 of each quantity's largest size in this
        // bearing (forces 50 MPa on L·D, pressure 50 MPa, power that force at the journal's
        // surface speed limit, flows the clearance swept at that speed).
        let floor = |i: usize| -> f64 {
            1e-9 * match i.checked_sub(sloped) {
                None => max_force,
                Some(0) => MAX_SPECIFIC_LOAD,
                Some(1) => max_force * radius * w,
                Some(_) => radius * w * cp * length,
            }
        };
        let what = |i: usize| -> String {
            match i {
                0 => "film force x".into(),
                1 => "film force y".into(),
                i if i < sloped => format!("radial load of pad {}", i - 1),
                i => ["peak pressure", "power loss", "inlet flow", "side flow", "outlet flow", "squeeze flow"]
                    [i - sloped]
                    .into(),
            }
        };
        let algebraic = self.system.algebraic().to_vec();
        let warm = vec![PadRates::default(); pads];
        for (end, e) in [("start", &m.start), ("end", &m.end)] {
            self.system.bearing.reset_warm_starts();
            let mut dy = vec![0.0; n];
            let mut eval = Evaluation::default();
            let evaluated = self.system.rhs(&self.inputs, e.t, &e.y, &mut dy, &warm, &mut eval).and_then(|()| {
                let flow = self.system.last_flows(self.inputs.speed.at(e.t).0)?;
                Ok(step_end_values(eval.bearing.max_pressure, &flow))
            });
            let step_end = evaluated.map_err(|err| {
                InputError::new(format!("state.lookahead.{end}.y"), "a state", format!("one the film carries ({err})"))
            })?;
            let fresh: Vec<f64> = [eval.bearing.fx, eval.bearing.fy]
                .into_iter()
                .chain(eval.radial.iter().copied())
                .chain(step_end)
                .collect();
            for (i, (&stored, &model)) in e.outputs.iter().zip(&fresh).enumerate() {
                if !((stored - model).abs() <= 1e-6 * model.abs() + floor(i)) {
                    return Err(InputError::new(
                        format!("state.lookahead.{end}.outputs[{i}]"),
                        format!("{stored} ({})", what(i)),
                        format!("{model}, what the model gives at that state (to 1e-6)"),
                    ));
                }
            }
            for i in (0..n).filter(|&i| !algebraic[i]) {
                // The row's natural rate: its size (the error scale over rtol) per radian at
                // the speed limit.
                let tol = 1e-6 * dy[i].abs() + 1e-6 * self.scale[i] / rtol * w;
                let mut stored = vec![(format!("state.lookahead.{end}.slope[{i}]"), e.slope[i])];
                if end == "end" {
                    stored.push((format!("state.lookahead.f_end[{i}]"), m.f_end[i]));
                }
                if let Some((name, v)) = stored.into_iter().find(|(_, v)| !((v - dy[i]).abs() <= tol)) {
                    return Err(InputError::new(
                        name,
                        v,
                        format!("{}, the state's rate of change the model gives (to 1e-6)", dy[i]),
                    ));
                }
            }
        }
        let h = m.end.t - m.start.t;
        // The output Jacobian is column-major, `nout` rows.
        let along = |r: usize, slope: &[f64]| -> (f64, f64) {
            let terms = (0..n).map(|c| m.output_jacobian[c * nout + r] * slope[c]);
            (terms.clone().sum::<f64>(), terms.map(f64::abs).sum::<f64>())
        };
        for r in 0..nout {
            let slope_floor = floor(r) * w;
            let (expected_end, expected_start, tol_end, tol_start) = if r < sloped {
                let (end, size) = along(r, &m.end.slope);
                let (start, _) = along(r, &m.start.slope);
                (end, start, 1e-9 * size + slope_floor, start.abs() + end.abs() + slope_floor)
            } else {
                if let Some(c) = (0..n).find(|&c| m.output_jacobian[c * nout + r] != 0.0) {
                    return Err(InputError::new(
                        format!("state.lookahead.output_jacobian[{}]", c * nout + r),
                        m.output_jacobian[c * nout + r],
                        format!("0 (the {} has no Jacobian row)", what(r)),
                    ));
                }
                // Linear between the step ends: the secant at both (none in a step of length 0).
                let secant = if h > 0.0 { (m.end.outputs[r] - m.start.outputs[r]) / h } else { 0.0 };
                let tol = 1e-9 * secant.abs() + slope_floor;
                (secant, secant, tol, tol)
            };
            for (end, stored, expected, tol) in [
                ("end", m.end.output_slopes[r], expected_end, tol_end),
                ("start", m.start.output_slopes[r], expected_start, tol_start),
            ] {
                if !((stored - expected).abs() <= tol) {
                    return Err(InputError::new(
                        format!("state.lookahead.{end}.output_slopes[{r}]"),
                        format!("{stored} ({} per second)", what(r)),
                        format!("{expected}, the slope the memory's own Jacobian and f make"),
                    ));
                }
            }
        }
        Ok(())
    }

    /// The condensed massless rates of a restored state without integrator memory, solved from
    /// their constraints at the state. The stored ones are the warm start of the next
    /// evaluation, and may be those of an earlier journal (a bearing element keeps them when the
    /// journal is placed): within ten times the rate's natural size (its position's size per
    /// radian at the speed limit) of the solved ones they are kept, so that a restore continues
    /// bit for bit; beyond, the solved rates replace them. Such a warm start is no rate any pad
    /// has, and on an unloaded pad it steers the constraint's search (which stops where the pad
    /// unloads) to a rate near it: a massless tilt rate of 9.2e18 rad/s came back as 604 kW of
    /// power loss and a film force of 28 kN against 10.7 kN.
    fn solve_stored_rates(&mut self) -> Result<(), SolveError> {
        let layout = &self.system.layout;
        if !layout.pads.iter().any(|s| s.massless_tilt(true) || (s.pivot.is_some() && s.pivot_rate.is_none())) {
            return Ok(());
        }
        self.system.bearing.reset_warm_starts();
        self.pack();
        let t = self.state.time;
        let mut y = self.y.clone();
        self.system.make_consistent(&self.inputs, t, &mut y)?;
        let mut dy = vec![0.0; y.len()];
        let mut eval = Evaluation::default();
        let zero = vec![PadRates::default(); self.rates.len()];
        self.system.rhs(&self.inputs, t, &y, &mut dy, &zero, &mut eval)?;
        let (rtol, w) = (self.settings.tolerances.rtol, self.limits.max_speed);
        for (k, s) in self.system.layout.pads.iter().enumerate() {
            let (stored, solved) = (&mut self.rates[k], eval.rates[k]);
            for (position, rate, given, value) in [
                (s.tilt, s.tilt_rate, &mut stored.tilt_rate, solved.tilt_rate),
                (s.pivot, s.pivot_rate, &mut stored.pivot_rate, solved.pivot_rate),
            ] {
                let (Some(i), None) = (position, rate) else { continue };
                let size = self.scale[i] / rtol * w;
                if !((*given - value).abs() <= 10.0 * (value.abs() + size)) {
                    *given = value;
                }
            }
        }
        Ok(())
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
        }
    }

    /// The state vector of the current state.
    fn pack(&mut self) {
        let l = &self.system.layout;
        let s = &self.state;
        self.y[ANGLE] = s.angle;
        self.y[l.journal..l.journal + 4].copy_from_slice(&s.journal);
        self.y[l.rotor..l.rotor + l.rotor_len].copy_from_slice(s.rotor_states());
        for (slot, p) in l.pads.iter().zip(&s.pads) {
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
        for ((slot, p), r) in l.pads.iter().zip(s.pads.iter_mut()).zip(rates) {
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
        self.system.bearing.reset_warm_starts();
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

    /// The state and outputs at the current time from the Rosenbrock memory (the dense output of
    /// the step containing it); a linear model's outputs evaluated exactly there.
    fn load_memory(&mut self, memory: &StepMemory) -> Result<(), SolveError> {
        let time = self.state.time;
        let pads = self.state.pads.len();
        let mut y = vec![0.0; self.y.len()];
        let mut out = vec![0.0; self.system.outputs_len() + STEP_END_OUTPUTS];
        integrator::rosenbrock::interpolate(memory, time, &mut y, &mut out);
        let omega = self.inputs.speed.at(time).0;
        let min_film = self.system.min_film_of(omega, &y);
        // Condensed massless rates: the derivative of their positions' dense output.
        let mut slope = vec![0.0; self.y.len()];
        integrator::rosenbrock::interpolate_slope(memory, time, &mut slope);
        for (r, s) in self.rates.iter_mut().zip(&self.system.layout.pads) {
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
        if matches!(self.kind, ModelKind::Nonlinear | ModelKind::Tabulated) {
            let e = &out[2 + pads..];
            self.last.bearing = BearingOutput { fx: out[0], fy: out[1], min_film, max_pressure: e[0] };
            self.last.radial.clear();
            self.last.radial.extend_from_slice(&out[2..2 + pads]);
            self.last.flow = crate::equilibrium::BearingFlow {
                power_loss: e[1],
                inlet: e[2],
                side: e[3],
                outlet: e[4],
                squeeze: e[5],
            };
            Ok(())
        } else {
            // A linear model evaluates in microseconds: its outputs and condensed rates exactly.
            // (The tabulated model is as cheap, but its outputs come from the step ends like the
            // nonlinear model's, so that the two agree row by row.)
            self.refresh_outputs(true)
        }
    }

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
        self.system.bearing.reset_warm_starts();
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
                    AdvanceError::Limit { reason, .. } => {
                        format!("{reason} of {:.4e} m", self.system.min_film)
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

/// Every value of a state finite (the first that is not named as it is written: `state.pads[2].tilt`),
/// its time >= 0 and its next step > 0.
fn check_state_values(s: &SimState) -> Result<(), InputError> {
    let named = [("time", s.time), ("angle", s.angle)].into_iter().map(|(n, v)| (n.to_string(), v));
    let journal = s.journal.iter().enumerate().map(|(i, &v)| (format!("journal[{i}]"), v));
    let disk = s.disk.iter().flatten().enumerate().map(|(i, &v)| (format!("disk[{i}]"), v));
    let own = s.rotor.iter().enumerate().map(|(i, &v)| (format!("rotor[{i}]"), v));
    let pads = s.pads.iter().enumerate().flat_map(|(k, p)| {
        [("tilt", p.tilt), ("tilt_rate", p.tilt_rate), ("pivot", p.pivot), ("pivot_rate", p.pivot_rate)]
            .map(|(n, v)| (format!("pads[{k}].{n}"), v))
    });
    let next = std::iter::once(("next_step".to_string(), s.next_step));
    if let Some((name, v)) =
        named.chain(journal).chain(disk).chain(own).chain(pads).chain(next).find(|(_, v)| !v.is_finite())
    {
        return Err(InputError::new(format!("state.{name}"), v, "a finite number"));
    }
    if !(s.time >= 0.0) {
        return Err(InputError::new("state.time", s.time, "a time >= 0 s"));
    }
    if !(s.next_step.is_finite() && s.next_step > 0.0) {
        return Err(InputError::new("state.next_step", s.next_step, "a finite step > 0 s"));
    }

    if let Some(i) = s.journal_acceleration.iter().flatten().position(|v| !v.is_finite()) {
        return Err(InputError::new(
            format!("state.journal_acceleration[{i}]"),
            s.journal_acceleration.unwrap()[i],
            "a finite number",
        ));
    }
    Ok(())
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
