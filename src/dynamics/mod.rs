//! The time domain: journal, rotor and pad DOFs integrated with the bearing forces of one of three
//! models ([`ModelKind`]), stepped by adapters (CLI, FMU, ROS 2, Rerun) through
//! [`Simulation::step`].
//!
//! State vector: rotor angle φ, journal (x, y, ẋ, ẏ), disk (x, y, ẋ, ẏ) for the Jeffcott rotor,
//! then the pad block ([`bearing`]). Journal: `m ẍ = Fx + Wx + F_ext,x (+ ½ k_s (x_d − x))`,
//! plus unbalance and cross-coupling on the rigid journal; disk: see [`rotor`]. A simulation
//! starts from the static equilibrium at the initial speed and load.
//!
//! A *bearing element* ([`Simulation::bearing_element`]) has no rotor: the caller owns the
//! journal and sets its position and velocity before each step ([`Simulation::set_journal`]);
//! within the step the journal moves on at that constant velocity (the first-order hold a
//! co-simulation master gives), and only the pad DOFs are integrated.

pub mod bearing;
pub mod integrator;
pub mod linear;
pub mod rotor;
pub mod speed;

use serde::{Deserialize, Serialize};

pub use bearing::{BearingOutput, ModelKind, PadRates};
pub use integrator::Tolerances;
pub use rotor::{Rotor, RotorConfig, RotorKind};
pub use speed::SpeedProfile;

use crate::config::OperatingPoint;
use crate::equilibrium::{Equilibrium, equilibrium};
use crate::error::{InputError, SolveError};
use crate::geometry::Bearing;
use crate::model::{BearingModel, Journal};
use bearing::{BearingDynamics, PadSlots, pad_layout};
use integrator::{AdvanceError, DormandPrince};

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
    pub pads: Vec<PadState>,
    /// Integrator memory: the step to try next [s].
    pub next_step: f64,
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
    /// Parse `x:AMP:FREQ_HZ[:PHASE_DEG]`.
    pub fn parse(text: &str) -> Result<Self, InputError> {
        let field = "--force";
        let parts: Vec<&str> = text.split(':').collect();
        let form = "x|y:AMPLITUDE_N:FREQUENCY_HZ[:PHASE_DEG], e.g. x:100:58.3";
        if !(3..=4).contains(&parts.len()) {
            return Err(InputError::new(field, format!("{text:?}"), form));
        }
        let axis = match parts[0] {
            "x" => 0,
            "y" => 1,
            other => return Err(InputError::new(field, format!("axis {other:?}"), form)),
        };
        let num = |s: &str, what: &str| -> Result<f64, InputError> {
            s.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| InputError::new(field, format!("{what} {s:?}"), form))
        };
        let amplitude = num(parts[1], "amplitude")?;
        let frequency = num(parts[2], "frequency")?;
        if frequency < 0.0 {
            return Err(InputError::new(field, frequency, "a frequency >= 0 Hz"));
        }
        let phase = if parts.len() == 4 { num(parts[3], "phase")?.to_radians() } else { 0.0 };
        Ok(HarmonicForce { axis, amplitude, frequency, phase })
    }

    fn at(&self, t: f64) -> f64 {
        self.amplitude * (2.0 * std::f64::consts::PI * self.frequency * t + self.phase).cos()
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

/// Settings of a simulation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Settings {
    pub tolerances: Tolerances,
    /// The simulation stops when the minimum film falls below this fraction of Cp.
    pub min_film_fraction: f64,
}

impl Default for Settings {
    fn default() -> Self {
        Settings { tolerances: Tolerances::default(), min_film_fraction: 0.02 }
    }
}

/// What a simulation reports after a step.
#[derive(Debug, Clone, PartialEq)]
pub struct Outputs {
    pub time: f64,
    /// Ω [rad/s].
    pub speed: f64,
    pub journal: [f64; 4],
    pub disk: Option<[f64; 4]>,
    /// Film force on the journal [N].
    pub force: [f64; 2],
    pub pads: Vec<PadState>,
    /// Each pad's radial film load [N], outward onto its pivot (what the pivot carries).
    pub pad_loads: Vec<f64>,
    pub min_film: f64,
    pub max_pressure: f64,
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
}

impl std::fmt::Display for SimError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SimError::Input(e) => e.fmt(f),
            SimError::Stopped { time, reason } => write!(f, "simulation stopped at t = {time:.6} s: {reason}"),
        }
    }
}

impl std::error::Error for SimError {}

impl From<InputError> for SimError {
    fn from(e: InputError) -> Self {
        SimError::Input(e)
    }
}

/// A rotor on this bearing, integrated in time.
pub struct Simulation {
    kind: ModelKind,
    bearing: BearingDynamics,
    rotor: Rotor,
    pub inputs: Inputs,
    settings: Settings,
    equilibrium: Equilibrium,
    clearance: f64,
    slots: Vec<PadSlots>,
    pad_states: usize,
    state: SimState,
    rates: Vec<PadRates>,
    y: Vec<f64>,
    scale: Vec<f64>,
    integrator: DormandPrince,
    last: BearingOutput,
    /// The journal is the caller's (a bearing element), not integrated under a rotor.
    prescribed: bool,
    /// Right-hand-side evaluations so far (for benchmarks and reports).
    pub evaluations: usize,
}

const PAD_BASE_RIGID: usize = 5;
const PAD_BASE_JEFFCOTT: usize = 9;

impl Simulation {
    /// Start at the static equilibrium for the initial speed and the static load.
    pub fn new(
        bearing: Bearing,
        rotor: Rotor,
        kind: ModelKind,
        inputs: Inputs,
        settings: Settings,
    ) -> Result<Self, SimError> {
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
        let eq = equilibrium(&mut model, &op)
            .map_err(|e| SimError::Stopped { time: 0.0, reason: format!("no static equilibrium: {e}") })?;
        let (slots, pad_states) = pad_layout(&model.bearing, kind);
        let base = if rotor.has_disk() { PAD_BASE_JEFFCOTT } else { PAD_BASE_RIGID };
        let n = base + pad_states;
        // Absolute error scales: positions Cp, velocities Cp Ω_max, tilts Cp / Rpiv.
        let omega_max = inputs.speed.max_until(0.0).max(1.0);
        let rtol = settings.tolerances.rtol;
        let mut scale = vec![0.0; n];
        scale[0] = rtol * 1.0;
        for (i, s) in scale.iter_mut().enumerate().take(base).skip(1) {
            let velocity = matches!(i, 3 | 4 | 7 | 8);
            *s = rtol * clearance * if velocity { omega_max } else { 1.0 };
        }
        for s in &slots {
            let tilt = clearance / rpiv;
            for (slot, sc) in [
                (s.tilt, tilt),
                (s.tilt_rate, tilt * omega_max),
                (s.pivot, clearance),
                (s.pivot_rate, clearance * omega_max),
            ] {
                if let Some(i) = slot {
                    scale[base + i] = rtol * sc;
                }
            }
        }
        let pads: Vec<PadState> =
            eq.pads.iter().map(|p| PadState { tilt: p.tilt, pivot: p.pivot, ..Default::default() }).collect();
        let state = SimState {
            time: 0.0,
            angle: 0.0,
            journal: [eq.x, eq.y, 0.0, 0.0],
            disk: rotor.has_disk().then_some([eq.x, eq.y, 0.0, 0.0]),
            pads,
            next_step: 1e-5,
        };
        let bearing = BearingDynamics::new(kind, model, &eq);
        let mut sim = Simulation {
            kind,
            bearing,
            rotor,
            inputs,
            settings,
            equilibrium: eq,
            clearance,
            slots,
            pad_states,
            rates: vec![PadRates::default(); state.pads.len()],
            state,
            y: vec![0.0; n],
            scale,
            integrator: DormandPrince::new(n),
            last: BearingOutput::default(),
            prescribed: false,
            evaluations: 0,
        };
        sim.refresh_outputs(true).map_err(|e| SimError::Stopped { time: 0.0, reason: e.to_string() })?;
        Ok(sim)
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
        let mut sim = Simulation::new(bearing, Rotor::rigid(1.0), kind, inputs, settings)?;
        sim.prescribed = true;
        Ok(sim)
    }

    /// True for a [`bearing_element`](Self::bearing_element).
    pub fn is_bearing_element(&self) -> bool {
        self.prescribed
    }

    /// Set the journal of a bearing element for the next step without re-evaluating the outputs
    /// (they stay those of the previous journal until the step; see [`set_journal`]).
    ///
    /// [`set_journal`]: Self::set_journal
    pub fn place_journal(&mut self, journal: [f64; 4]) -> Result<(), InputError> {
        if !self.prescribed {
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
        self.state.journal = journal;
        Ok(())
    }

    /// Set the journal position [m] and velocity [m/s] of a bearing element; the outputs are
    /// re-evaluated (the massless pad rates that the next step starts from are left untouched).
    pub fn set_journal(&mut self, journal: [f64; 4]) -> Result<(), InputError> {
        let kept = self.state.journal;
        self.place_journal(journal)?;
        if let Err(e) = self.refresh_outputs(false) {
            self.state.journal = kept;
            let _ = self.refresh_outputs(false);
            return Err(InputError::new(
                "journal",
                format!("{journal:?}"),
                format!("a position the film can carry ({e})"),
            ));
        }
        Ok(())
    }

    /// Re-evaluate the outputs after [`inputs`](Self::inputs) changed (the massless pad rates
    /// that the next step starts from are left untouched).
    pub fn reevaluate(&mut self) -> Result<(), SolveError> {
        self.refresh_outputs(false)
    }

    /// `∂(Fx, Fy)/∂(x, y, ẋ, ẏ)` of the film force on the journal at the current state, pad
    /// positions held and massless pad rates following their constraints: the instantaneous
    /// linearisation a co-simulation master couples with (for the linear models it is their
    /// constant matrix).
    pub fn force_jacobian(&mut self) -> Result<[[f64; 4]; 2], SolveError> {
        self.bearing.reset_warm_starts();
        self.pack();
        let omega = self.inputs.speed.at(self.state.time).0;
        let j = self.state.journal;
        let journal = Journal { x: j[0], y: j[1], vx: j[2], vy: j[3] };
        let base = if self.rotor.has_disk() { PAD_BASE_JEFFCOTT } else { PAD_BASE_RIGID };
        let y = &self.y[base..base + self.pad_states];
        // The massless rates at this state (the kept ones are only the next step's warm start).
        let mut rates = self.rates.clone();
        let mut dy = vec![0.0; y.len()];
        self.bearing.evaluate(omega, &journal, y, &mut dy, &mut rates)?;
        self.bearing.force_jacobian(omega, &journal, y, &rates)
    }

    /// Each pad's pressure field [Pa] at the last evaluation, `(rows θ, columns z, values)` (see
    /// `PadFilm::pressure_field`); only the nonlinear model solves pressures (else empty).
    pub fn pressure_fields(&self) -> Vec<(usize, usize, Vec<f64>)> {
        self.bearing.pressure_fields()
    }

    /// The film thickness below which a step stops [m].
    pub fn min_film_limit(&self) -> f64 {
        self.settings.min_film_fraction * self.clearance
    }

    pub fn kind(&self) -> ModelKind {
        self.kind
    }

    /// The static equilibrium the simulation started from.
    pub fn equilibrium(&self) -> &Equilibrium {
        &self.equilibrium
    }

    pub fn state(&self) -> &SimState {
        &self.state
    }

    /// Restore a state (from [`state`](Self::state) of a simulation of the same bearing, rotor
    /// and model).
    pub fn set_state(&mut self, state: SimState) -> Result<(), InputError> {
        if state.pads.len() != self.state.pads.len() || state.disk.is_some() != self.rotor.has_disk() {
            return Err(InputError::new("state", "shape", "a state of a simulation of the same bearing and rotor"));
        }
        self.rates = state.pads.iter().map(|p| PadRates { tilt_rate: p.tilt_rate, pivot_rate: p.pivot_rate }).collect();
        self.state = state;
        self.refresh_outputs(false).map_err(|e| InputError::new("state", e, "a state the film can carry"))
    }

    /// Outputs at the current state.
    pub fn outputs(&self) -> Outputs {
        Outputs {
            time: self.state.time,
            speed: self.inputs.speed.at(self.state.time).0,
            journal: self.state.journal,
            disk: self.state.disk,
            force: [self.last.fx, self.last.fy],
            pads: self.state.pads.clone(),
            pad_loads: self.bearing.radial_loads().to_vec(),
            min_film: self.last.min_film,
            max_pressure: self.last.max_pressure,
        }
    }

    fn pack(&mut self) {
        let s = &self.state;
        self.y[0] = s.angle;
        self.y[1..5].copy_from_slice(&s.journal);
        let base = if let Some(d) = s.disk {
            self.y[5..9].copy_from_slice(&d);
            PAD_BASE_JEFFCOTT
        } else {
            PAD_BASE_RIGID
        };
        for (slot, p) in self.slots.iter().zip(&s.pads) {
            for (o, v) in [
                (slot.tilt, p.tilt),
                (slot.tilt_rate, p.tilt_rate),
                (slot.pivot, p.pivot),
                (slot.pivot_rate, p.pivot_rate),
            ] {
                if let Some(i) = o {
                    self.y[base + i] = v;
                }
            }
        }
    }

    fn unpack(&mut self) {
        let y = &self.y;
        let s = &mut self.state;
        s.angle = y[0];
        s.journal.copy_from_slice(&y[1..5]);
        let base = if let Some(d) = s.disk.as_mut() {
            d.copy_from_slice(&y[5..9]);
            PAD_BASE_JEFFCOTT
        } else {
            PAD_BASE_RIGID
        };
        for ((slot, p), r) in self.slots.iter().zip(s.pads.iter_mut()).zip(&self.rates) {
            let get = |o: Option<usize>, fallback: f64| o.map_or(fallback, |i| y[base + i]);
            p.tilt = get(slot.tilt, p.tilt);
            p.tilt_rate = get(slot.tilt_rate, r.tilt_rate);
            p.pivot = get(slot.pivot, p.pivot);
            p.pivot_rate = get(slot.pivot_rate, r.pivot_rate);
        }
    }

    /// Evaluate the bearing at the current state for its outputs. With `update_rates` the
    /// massless rates are solved too (at the start); otherwise they are left exactly as they are,
    /// since they are the warm start that the next step must see (bit-identical restore).
    fn refresh_outputs(&mut self, update_rates: bool) -> Result<(), SolveError> {
        self.bearing.reset_warm_starts();
        self.pack();
        let mut dy = vec![0.0; self.y.len()];
        let t = self.state.time;
        let y = self.y.clone();
        let kept = self.rates.clone();
        let last = rhs(&mut RhsContext::of(self), t, &y, &mut dy)?;
        self.last = last;
        if update_rates {
            self.unpack();
        } else {
            self.rates = kept;
        }
        Ok(())
    }

    /// Advance exactly `dt` seconds. On error the simulation keeps its last valid state (the
    /// time reached is in the error).
    pub fn step(&mut self, dt: f64) -> Result<(), SimError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(InputError::new("dt", dt, "a finite step > 0 s").into());
        }
        // A step depends on the state only, never on what the film solvers saw before (so that a
        // restored state continues bit-identically).
        self.bearing.reset_warm_starts();
        self.pack();
        let mut t = self.state.time;
        let t_end = t + dt;
        let mut h = self.state.next_step;
        let tol = self.settings.tolerances;
        let scale = std::mem::take(&mut self.scale);
        let mut y = std::mem::take(&mut self.y);
        let mut integrator = std::mem::replace(&mut self.integrator, DormandPrince::new(0));
        let mut last = self.last;
        let result = {
            let mut ctx = RhsContext::of(self);
            integrator.advance(&mut t, &mut y, t_end, &mut h, &scale, &tol, |tt, yy, dy| {
                rhs(&mut ctx, tt, yy, dy).map(|o| last = o)
            })
        };
        self.integrator = integrator;
        self.scale = scale;
        self.y = y;
        self.state.time = t;
        self.state.next_step = h;
        match result {
            Ok(stats) => {
                self.evaluations += stats.evaluations;
                self.last = last;
                self.unpack();
                Ok(())
            }
            Err(e) => {
                // y holds the last accepted state; recompute its outputs and rates.
                self.unpack();
                let _ = self.refresh_outputs(false);
                let reason = match e {
                    AdvanceError::Rhs { error, .. } => error.to_string(),
                    AdvanceError::StepUnderflow { .. } => "the integrator's step size fell below its minimum".into(),
                    AdvanceError::Budget { .. } => format!(
                        "more than {} evaluations in one step: the dynamics became too stiff (film nearly closed?)",
                        tol.max_evaluations
                    ),
                };
                Err(SimError::Stopped { time: self.state.time, reason })
            }
        }
    }
}

/// What the right-hand side borrows from the simulation.
struct RhsContext<'a> {
    bearing: &'a mut BearingDynamics,
    rotor: &'a Rotor,
    inputs: &'a Inputs,
    rates: &'a mut Vec<PadRates>,
    pad_states: usize,
    min_film: f64,
    prescribed: bool,
}

impl<'a> RhsContext<'a> {
    fn of(sim: &'a mut Simulation) -> Self {
        RhsContext {
            bearing: &mut sim.bearing,
            rotor: &sim.rotor,
            inputs: &sim.inputs,
            rates: &mut sim.rates,
            pad_states: sim.pad_states,
            min_film: sim.settings.min_film_fraction * sim.clearance,
            prescribed: sim.prescribed,
        }
    }
}

/// The equations of motion.
fn rhs(ctx: &mut RhsContext, t: f64, y: &[f64], dy: &mut [f64]) -> Result<BearingOutput, SolveError> {
    if y.iter().any(|v| !v.is_finite()) {
        return Err(SolveError::FilmCollapse { detail: "the state is no longer finite (divergence)".into() });
    }
    let (omega, omega_dot) = ctx.inputs.speed.at(t);
    let j = Journal { x: y[1], y: y[2], vx: y[3], vy: y[4] };
    let base = if ctx.rotor.has_disk() { PAD_BASE_JEFFCOTT } else { PAD_BASE_RIGID };
    let (pads_y, pads_dy) = (&y[base..base + ctx.pad_states], &mut dy[base..base + ctx.pad_states]);
    let out = ctx.bearing.evaluate(omega, &j, pads_y, pads_dy, ctx.rates)?;
    if out.min_film < ctx.min_film {
        return Err(SolveError::FilmCollapse {
            detail: format!("the minimum film fell below its limit of {:.4e} m", ctx.min_film),
        });
    }
    let mut f_ext = ctx.inputs.external;
    for h in &ctx.inputs.harmonics {
        f_ext[h.axis] += h.at(t);
    }
    let w = ctx.inputs.static_load;
    let fu = ctx.rotor.unbalance_force(y[0], omega, omega_dot);
    let q = ctx.rotor.cross_coupling;
    dy[0] = omega;
    dy[1] = y[3];
    dy[2] = y[4];
    if ctx.prescribed {
        dy[3] = 0.0;
        dy[4] = 0.0;
        return Ok(out);
    }
    match ctx.rotor.kind {
        RotorKind::Rigid { mass } => {
            dy[3] = (out.fx + w[0] + f_ext[0] + fu[0] - q * y[2]) / mass;
            dy[4] = (out.fy + w[1] + f_ext[1] + fu[1] + q * y[1]) / mass;
        }
        RotorKind::Jeffcott { disk_mass, shaft_stiffness, journal_mass } => {
            let (xd, yd) = (y[5], y[6]);
            let (sx, sy) = (shaft_stiffness * (xd - y[1]), shaft_stiffness * (yd - y[2]));
            dy[3] = (out.fx + w[0] + f_ext[0] + 0.5 * sx) / journal_mass;
            dy[4] = (out.fy + w[1] + f_ext[1] + 0.5 * sy) / journal_mass;
            dy[5] = y[7];
            dy[6] = y[8];
            dy[7] = (-sx + fu[0] - q * yd) / disk_mass;
            dy[8] = (-sy + fu[1] + q * xd) / disk_mass;
        }
    }
    Ok(out)
}
