//! What drives a simulation and what bounds it: the speed, loads and forces ([`Inputs`]), the
//! integration settings ([`Settings`]), the errors a run stops with ([`SimError`]) and the limits
//! of the inputs any film can carry ([`InputLimits`]).

use serde::{Deserialize, Serialize};

use super::*;
use crate::error::InputError;
use crate::geometry::Bearing;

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
