//! The one variable table: modelDescription.xml, the documentation, the getters, the setters and
//! the directional derivatives are all generated from [`table`], so they cannot disagree.
//!
//! Value references are assigned in table order (FMI 3: `time` is 0). FMI 2 has scalars only, so
//! a per-pad quantity is one variable per pad (`pad_1_tilt`, ...); FMI 3 has one array variable
//! (`pad_tilt`, dimension = number of pads).
//!
//! What a variable is ([`Field`]) is typed by its causality: a [`Param`], an [`Input`] or an
//! [`Output`], so that every dispatch on it is a `match` the compiler checks for completeness.

use serde::{Deserialize, Serialize};
use tiltpad::dynamics::{IntegratorKind, ModelKind};

// The vocabulary the FMI layer shares with its models (see `model_interface`).
pub use crate::model_interface::{Accessor, Causality, Enumeration, Type, Version};

/// Which half of the model the FMU owns.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Coupling {
    /// The FMU integrates the journal (a rigid mass on the bearing) and the pads.
    Journal,
    /// The host owns the journal; the FMU integrates the pads and returns the bearing force.
    Bearing,
}

impl Coupling {
    pub fn name(self) -> &'static str {
        match self {
            Coupling::Journal => "journal",
            Coupling::Bearing => "bearing",
        }
    }
}

/// The FMU's item `(value, name, description)` of each core model, by kind: the match is
/// exhaustive, so a model added to the core does not compile here until it has its item (and
/// the enumeration, the parameter's checks and the mapping back all follow from this one place).
pub const fn model_item(kind: ModelKind) -> (i64, &'static str, &'static str) {
    match kind {
        ModelKind::Nonlinear => (1, "nonlinear", "Reynolds equation of every pad solved at every evaluation"),
        ModelKind::Kc => (2, "KC", "pad film matrices at the static equilibrium of the current speed, pad DOFs kept"),
        ModelKind::Synchronous => (3, "synchronous", "eight coefficients at the running speed, pads condensed away"),
        ModelKind::Tabulated => (
            4,
            "tabulated",
            "the nonlinear model with each pad's film loads interpolated in a table built once (kept in ~/.cache/tiltpad/tables)",
        ),
    }
}

/// The FMU's item of each core integrator, by kind (exhaustive, as [`model_item`]).
pub const fn integrator_item(kind: IntegratorKind) -> (i64, &'static str, &'static str) {
    match kind {
        IntegratorKind::Ros34pw2 => (
            1,
            "ROS34PW2",
            "linearly implicit Rosenbrock-W, order 3, steps not capped by the communication step while the inputs hold",
        ),
        IntegratorKind::Dopri5 => {
            (2, "DormandPrince54", "explicit Dormand-Prince 5(4), lands on every communication point")
        }
    }
}

const MODEL_ITEMS: [(i64, &str, &str); ModelKind::ALL.len()] = {
    let mut items = [(0, "", ""); ModelKind::ALL.len()];
    let mut i = 0;
    while i < items.len() {
        items[i] = model_item(ModelKind::ALL[i]);
        i += 1;
    }
    items
};

const INTEGRATOR_ITEMS: [(i64, &str, &str); IntegratorKind::ALL.len()] = {
    let mut items = [(0, "", ""); IntegratorKind::ALL.len()];
    let mut i = 0;
    while i < items.len() {
        items[i] = integrator_item(IntegratorKind::ALL[i]);
        i += 1;
    }
    items
};

/// The bearing model an FMU runs.
pub const MODEL_TYPE: Enumeration = Enumeration { name: "BearingModel", items: &MODEL_ITEMS };

/// The time integrator inside a step.
pub const INTEGRATOR_TYPE: Enumeration = Enumeration { name: "Integrator", items: &INTEGRATOR_ITEMS };

/// The core model of an item of [`MODEL_TYPE`].
pub fn model_kind(value: i64) -> Option<ModelKind> {
    ModelKind::ALL.into_iter().find(|&k| model_item(k).0 == value)
}

/// The core integrator of an item of [`INTEGRATOR_TYPE`].
pub fn integrator_kind(value: i64) -> Option<IntegratorKind> {
    IntegratorKind::ALL.into_iter().find(|&k| integrator_item(k).0 == value)
}

/// x or y in the bearing frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Axis {
    X,
    Y,
}

impl Axis {
    pub fn index(self) -> usize {
        match self {
            Axis::X => 0,
            Axis::Y => 1,
        }
    }
}

/// A component of the journal's motion: position x, y and velocity ẋ, ẏ.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Motion {
    X,
    Y,
    Vx,
    Vy,
}

impl Motion {
    pub const ALL: [Motion; 4] = [Motion::X, Motion::Y, Motion::Vx, Motion::Vy];

    pub fn index(self) -> usize {
        match self {
            Motion::X => 0,
            Motion::Y => 1,
            Motion::Vx => 2,
            Motion::Vy => 3,
        }
    }
}

/// A parameter: fixed after initialisation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Param {
    StaticLoad(Axis),
    JournalMass,
    Unbalance,
    CrossCoupling,
    Viscosity,
    PivotStiffness,
    Model,
    Integrator,
    RelativeTolerance,
    MinFilmFraction,
    MaxStepEvaluations,
    MaxStepSeconds,
    RerunTarget,
}

/// An input: held (or, the speed, ramped) over a communication step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Input {
    Speed,
    ExternalForce(Axis),
    /// The journal of a bearing FMU (the host's rotor owns it).
    Journal(Motion),
}

/// An output of the simulation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Output {
    /// The journal of a journal FMU (a state of the FMU).
    Journal(Motion),
    BearingForce(Axis),
    RotorAngle,
    Eccentricity,
    EccentricityRatio,
    AttitudeAngle,
    PadTilt,
    PadPivot,
    PadLoad,
    MinFilm,
    MaxPressure,
    PowerLoss,
    InletFlow,
    SideFlow,
    OutletFlow,
}

impl Output {
    /// Computed from the pads' flows (one more film solve per pad, nonlinear model).
    pub fn is_flow(self) -> bool {
        matches!(self, Output::PowerLoss | Output::InletFlow | Output::SideFlow | Output::OutletFlow)
    }

    /// A value per pad (an array in FMI 3).
    pub fn per_pad(self) -> bool {
        matches!(self, Output::PadTilt | Output::PadPivot | Output::PadLoad)
    }
}

/// A continuous state of a Model Exchange FMU: one of the outputs, integrated by the host.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Continuous {
    RotorAngle,
    Journal(Motion),
    PadTilt,
    PadPivot,
}

impl Continuous {
    /// Every state, in the order of the host's state vector (the core's
    /// `Simulation::continuous_states`: φ, journal, then all tilts, then all pivots).
    pub const ALL: [Continuous; 7] = [
        Continuous::RotorAngle,
        Continuous::Journal(Motion::X),
        Continuous::Journal(Motion::Y),
        Continuous::Journal(Motion::Vx),
        Continuous::Journal(Motion::Vy),
        Continuous::PadTilt,
        Continuous::PadPivot,
    ];

    /// The output variable that is this state.
    pub fn output(self) -> Output {
        match self {
            Continuous::RotorAngle => Output::RotorAngle,
            Continuous::Journal(m) => Output::Journal(m),
            Continuous::PadTilt => Output::PadTilt,
            Continuous::PadPivot => Output::PadPivot,
        }
    }

    /// The state an output is (None: the output is no state).
    pub fn of_output(o: Output) -> Option<Continuous> {
        Continuous::ALL.into_iter().find(|c| c.output() == o)
    }

    pub fn per_pad(self) -> bool {
        matches!(self, Continuous::PadTilt | Continuous::PadPivot)
    }

    /// Index in the host's state vector of pad `pad` (ignored for the others) of `pads`.
    pub fn index(self, pad: usize, pads: usize) -> usize {
        match self {
            Continuous::RotorAngle => 0,
            Continuous::Journal(m) => 1 + m.index(),
            Continuous::PadTilt => 5 + pad,
            Continuous::PadPivot => 5 + pads + pad,
        }
    }
}

/// Length of the host's state vector of a Model Exchange FMU with `pads` pads.
pub fn continuous_len(pads: usize) -> usize {
    5 + 2 * pads
}

/// What a variable is, independent of its FMI spelling.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Field {
    Time,
    Param(Param),
    Input(Input),
    Output(Output),
    /// Model Exchange: the time derivative of a state.
    Derivative(Continuous),
    /// Model Exchange: the event indicator, the minimum film less the limit where a run ends.
    FilmLimitMargin,
}

impl Field {
    /// A value per pad (an array in FMI 3).
    pub fn per_pad(self) -> bool {
        match self {
            Field::Output(o) => o.per_pad(),
            Field::Derivative(c) => c.per_pad(),
            _ => false,
        }
    }

    pub fn causality(self) -> Causality {
        match self {
            Field::Time => Causality::Independent,
            Field::Param(_) => Causality::Parameter,
            Field::Input(_) => Causality::Input,
            Field::Output(_) => Causality::Output,
            Field::Derivative(_) | Field::FilmLimitMargin => Causality::Local,
        }
    }
}

/// One variable of the bearing FMU: a scalar, or (FMI 3) an array over the pads (`element`: the
/// pad of an FMI 2 per-pad scalar).
pub type Variable = crate::model_interface::Variable<Field>;

/// What the table depends on: fixed when the FMU is packaged.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Setup {
    pub coupling: Coupling,
    pub version: Version,
    pub pads: usize,
    /// Start values of the parameters and inputs, from the bearing file.
    pub starts: Starts,
    /// The binary streams to Rerun (built with the `rerun` feature): a `rerun_target` parameter.
    #[serde(default)]
    pub rerun: bool,
    /// The bearing file has a thermal section: the viscosity follows its law at the converged
    /// temperature field (no `viscosity` parameter).
    #[serde(default)]
    pub thermal: bool,
    /// The bearing file's pivots are one linear stiffness (or rigid): a `pivot_stiffness`
    /// parameter. Hertz contact or per-pad pivots are taken from the file as they are.
    #[serde(default)]
    pub pivot_parameter: bool,
    /// Model Exchange beside co-simulation: a journal FMU whose pads are massless (their rates
    /// condensed, no rate states), so that the state vector is fixed (see `Continuous`).
    #[serde(default)]
    pub model_exchange: bool,
    /// Largest speed [rad/s] and force magnitude [N] the model accepts (from the bearing's
    /// size, see `tiltpad::dynamics::InputLimits`).
    pub max_speed: f64,
    pub max_force: f64,
    /// Journal radius R, pad axial length L and machined pad clearance Cp [m]: what the
    /// bearing-sized bounds of [`bounds`] are made of.
    pub radius: f64,
    pub length: f64,
    pub pad_clearance: f64,
}

/// Start values taken from the bearing file (and, for a bearing FMU, its static equilibrium).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Starts {
    pub speed: f64,
    pub static_load: [f64; 2],
    pub journal_mass: f64,
    pub unbalance: f64,
    pub cross_coupling: f64,
    pub viscosity: f64,
    pub pivot_stiffness: f64,
    /// Journal at the static equilibrium [x, y] (the bearing FMU's input starts).
    pub journal: [f64; 2],
}

/// Default of `max_step_evaluations`: about 5 to 10 s of one core for the nonlinear five-pad
/// bearing (0.1 to 0.2 ms per evaluation), several simulated seconds of ordinary running with
/// the Rosenbrock integrator.
pub const DEFAULT_MAX_STEP_EVALUATIONS: f64 = 50_000.0;

/// Standard gravity [m/s²]: a journal mass's weight.
pub const GRAVITY: f64 = 9.80665;
/// Density of steel [kg/m³]: the journal's own mass.
const STEEL_DENSITY: f64 = 7850.0;

/// `viscosity` [Pa s]: liquid lubricants of an isoviscous film, from hot water and liquid
/// refrigerants (0.2–0.3 mPa s) to the heaviest gear oils cold (a few Pa s). Below it the
/// lubricant is a gas, which the incompressible Reynolds equation does not describe; above it
/// no bearing runs (at 1e9 Pa s the equilibrium solve no longer converges to the load). 0 is
/// no lubricant at all: FMI has no exclusive bounds, so the smallest liquid viscosity is the
/// declared minimum, and the check applies it inclusively.
pub const VISCOSITY_RANGE: (f64, f64) = (1e-4, 10.0);
/// `relative_tolerance` (and a host's tolerance): the core integrates with a tolerance in
/// (0, 0.1). 1e-12 is a few thousand round-offs of a double, about the precision of the film
/// solves; 5 % is the loosest that still controls the error.
pub const RELATIVE_TOLERANCE_RANGE: (f64, f64) = (1e-12, 0.05);
/// `min_film_fraction`: the core stops a run when the film falls below this fraction of Cp, a
/// fraction in (0, 1). 0.1 % of Cp (about 0.1 µm) is below the roughness of any pad; at 90 %
/// every preloaded or loaded bearing stops at its start already.
pub const MIN_FILM_FRACTION_RANGE: (f64, f64) = (1e-3, 0.9);
/// `max_step_evaluations`.
pub const MAX_STEP_EVALUATIONS_RANGE: (f64, f64) = (10.0, 1e8);
/// Default of `max_step_seconds`: a host waits at most this long for one doStep (the evaluation
/// budget's default is 5 to 10 s of one core too; issue 21 saw a legal 10 ms step run 45.9 s).
pub const DEFAULT_MAX_STEP_SECONDS: f64 = 10.0;
/// `max_step_seconds`: from 1 ms (a few integrator steps of the nonlinear model: 0.1 to 0.2 ms
/// per evaluation, 4 per step) to 1e6 s (11.6 days: no budget in practice; the core's largest).
pub const MAX_STEP_SECONDS_RANGE: (f64, f64) = (1e-3, 1e6);

/// The declared bounds (inclusive) of a parameter or input: written to modelDescription.xml
/// (every row of [`table`] takes them from here) and applied by the checks in `values`, so the
/// two cannot drift apart. FMI bounds are inclusive: a value exactly on one is accepted, a
/// value past it refused. Outputs and `time` have none.
pub fn bounds(setup: &Setup, field: Field) -> (Option<f64>, Option<f64>) {
    let f = setup.max_force;
    let cp = setup.pad_clearance;
    let range = |(lo, hi): (f64, f64)| (Some(lo), Some(hi));
    let items = |e: &Enumeration| {
        let values = e.items.iter().map(|i| i.0 as f64);
        (values.clone().reduce(f64::min), values.reduce(f64::max))
    };
    match field {
        Field::Param(p) => match p {
            // Per component; the magnitude is checked too (50 MPa on L·D, `InputLimits`).
            Param::StaticLoad(_) => (Some(-f), Some(f)),
            // From 1 % of the steel journal's own mass π R² L ρ (a thin-walled hollow journal
            // still weighs several times more) to the mass whose weight is the largest load any
            // film carries (50 MPa on L·D): no bearing carries a heavier rotor.
            Param::JournalMass => {
                let journal = STEEL_DENSITY * std::f64::consts::PI * setup.radius.powi(2) * setup.length;
                (Some(0.01 * journal), Some(f / GRAVITY))
            }
            // Up to the unbalance whose force u Ω² at the FMU's start speed (the bearing file's)
            // is the largest load any film carries: beyond it the unbalance, not the bearing,
            // is the model (2 to 3 orders of magnitude above the worst balance grades).
            Param::Unbalance => {
                let w = setup.starts.speed;
                (Some(0.0), (w > 0.0).then(|| f / (w * w)))
            }
            // |Q| Cp up to the largest film force: a cross-coupled force that reaches it within
            // one pad clearance of motion is beyond any bearing (API 617 level I values are
            // 4 to 5 orders of magnitude smaller).
            Param::CrossCoupling => (Some(-f / cp), Some(f / cp)),
            Param::Viscosity => range(VISCOSITY_RANGE),
            // 0 = rigid pivots.
            Param::PivotStiffness => (Some(0.0), None),
            Param::Model => items(&MODEL_TYPE),
            Param::Integrator => items(&INTEGRATOR_TYPE),
            Param::RelativeTolerance => range(RELATIVE_TOLERANCE_RANGE),
            Param::MinFilmFraction => range(MIN_FILM_FRACTION_RANGE),
            Param::MaxStepEvaluations => range(MAX_STEP_EVALUATIONS_RANGE),
            Param::MaxStepSeconds => range(MAX_STEP_SECONDS_RANGE),
            Param::RerunTarget => (None, None),
        },
        Field::Input(i) => match i {
            Input::Speed => (Some(0.0), Some(setup.max_speed)),
            Input::ExternalForce(_) => (Some(-f), Some(f)),
            // Where the film carries the journal depends on the pads' tilts and pivots: no
            // declared bound; a position the film cannot carry is refused where it is set.
            Input::Journal(Motion::X | Motion::Y) => (None, None),
            // The journal centre orbiting a circle of one pad clearance at the speed limit
            // (Ω_max Cp, a journal surface speed of 200 m/s): the squeeze film of a journal
            // crossing the clearance faster than that carries more than any bearing (−1e5 m/s
            // gave 2.8e13 Pa).
            Input::Journal(Motion::Vx | Motion::Vy) => {
                let v = setup.max_speed * cp;
                (Some(-v), Some(v))
            }
        },
        Field::Time | Field::Output(_) | Field::Derivative(_) | Field::FilmLimitMargin => (None, None),
    }
}

/// Units used by the table: name, SI base-unit exponents (kg, m, s, rad), display units
/// `(name, factor)` with display value = factor · value.
pub const UNITS: &[(&str, [i32; 4], &[(&str, f64)])] = &[
    ("s", [0, 0, 1, 0], &[("ms", 1e3)]),
    ("m", [0, 1, 0, 0], &[("um", 1e6)]),
    ("m/s", [0, 1, -1, 0], &[("mm/s", 1e3)]),
    ("kg", [1, 0, 0, 0], &[]),
    ("N", [1, 1, -2, 0], &[("kN", 1e-3)]),
    ("N/m", [1, 0, -2, 0], &[("MN/m", 1e-6)]),
    ("kg.m", [1, 1, 0, 0], &[("g.mm", 1e6)]),
    ("Pa", [1, -1, -2, 0], &[("MPa", 1e-6)]),
    ("m/s2", [0, 1, -2, 0], &[]),
    ("Pa.s", [1, -1, -1, 0], &[("mPa.s", 1e3)]),
    ("W", [1, 2, -3, 0], &[("kW", 1e-3)]),
    ("m3/s", [0, 3, -1, 0], &[("l/min", 6e4)]),
    ("rad", [0, 0, 0, 1], &[("deg", 57.29577951308232)]),
    ("rad/s", [0, 0, -1, 1], &[("rpm", 9.549296585513721)]),
];

/// A row of the table before value references are assigned.
struct Row {
    name: &'static str,
    field: Field,
    ty: Type,
    start: Option<f64>,
    min: Option<f64>,
    max: Option<f64>,
    unit: Option<&'static str>,
    display: Option<&'static str>,
    description: String,
}

fn row(name: &'static str, field: Field, unit: Option<&'static str>, description: impl Into<String>) -> Row {
    Row {
        name,
        field,
        ty: Type::Float,
        start: None,
        min: None,
        max: None,
        unit,
        display: None,
        description: description.into(),
    }
}

impl Row {
    fn start(mut self, v: f64) -> Self {
        self.start = Some(v);
        self
    }
    fn display(mut self, d: &'static str) -> Self {
        self.display = Some(d);
        self
    }
    fn ty(mut self, t: Type) -> Self {
        self.ty = t;
        self
    }
}

/// The rows of an FMU, in value-reference order.
fn rows(setup: &Setup) -> Vec<Row> {
    use Field::{Input as I, Output as O, Param as P};
    let s = &setup.starts;
    let journal = setup.coupling == Coupling::Journal;
    let (n, kn, um, rad) = (Some("N"), "kN", "um", Some("rad"));
    let mut r = Vec::new();
    if setup.version == Version::Fmi3 {
        r.push(row("time", Field::Time, Some("s"), "Simulation time"));
    }
    r.push(
        row("static_load_x", P(Param::StaticLoad(Axis::X)), n, "Static load on the journal along x (the film carries its opposite); the journal and pads start from the equilibrium under it")
            .start(s.static_load[0])
            .display(kn),
    );
    r.push(
        row("static_load_y", P(Param::StaticLoad(Axis::Y)), n, "Static load on the journal along y")
            .start(s.static_load[1])
            .display(kn),
    );
    if journal {
        r.push(
            row(
                "journal_mass",
                P(Param::JournalMass),
                Some("kg"),
                "Rotor mass carried by this bearing (rigid journal): from 1 % of the steel journal's own mass to the mass whose weight is the largest load any film carries (50 MPa on L·D)",
            )
            .start(s.journal_mass),
        );
        r.push(
            row(
                "unbalance",
                P(Param::Unbalance),
                Some("kg.m"),
                "Unbalance m*e on the journal, at the rotor angle (integral of the speed); at most the unbalance whose force at the start speed is the largest load any film carries (50 MPa on L·D)",
            )
            .start(s.unbalance)
            .display("g.mm"),
        );
        r.push(
            row(
                "cross_coupling",
                P(Param::CrossCoupling),
                Some("N/m"),
                "Destabilising cross-coupled stiffness Q on the journal (API 617 level I), F = Q (-y, x); |Q| Cp at most the largest load any film carries (50 MPa on L·D)",
            )
            .start(s.cross_coupling)
            .display("MN/m"),
        );
    }
    if !setup.thermal {
        r.push(
            row("viscosity", P(Param::Viscosity), Some("Pa.s"), "Lubricant dynamic viscosity (isoviscous film): liquid lubricants, from hot water to the heaviest gear oils cold")
                .start(s.viscosity)
                .display("mPa.s"),
        );
    }
    if setup.pivot_parameter {
        r.push(
            row(
                "pivot_stiffness",
                P(Param::PivotStiffness),
                Some("N/m"),
                "Radial pivot stiffness per pad; 0 = rigid pivots",
            )
            .start(s.pivot_stiffness)
            .display("MN/m"),
        );
    }
    r.push(
        row("model", P(Param::Model), None, format!("Bearing model: {}", enum_text(&MODEL_TYPE)))
            .ty(Type::Enum(&MODEL_TYPE))
            .start(1.0),
    );
    r.push(
        row("integrator", P(Param::Integrator), None, format!("Time integrator: {}", enum_text(&INTEGRATOR_TYPE)))
            .ty(Type::Enum(&INTEGRATOR_TYPE))
            .start(1.0),
    );
    r.push(
        row("relative_tolerance", P(Param::RelativeTolerance), None, "Relative tolerance of the internal integrator (a tolerance given by the host in SetupExperiment/EnterInitializationMode takes precedence; it has the same bounds)")
            .start(1e-6),
    );
    r.push(
        row("min_film_fraction", P(Param::MinFilmFraction), None, "The simulation stops (Discard, terminate) when the minimum film falls below this fraction of the pad clearance")
            .start(0.02),
    );
    r.push(
        row("max_step_evaluations", P(Param::MaxStepEvaluations), None, "The work bound of one doStep: at most this many evaluations of the bearing (each one Reynolds solve per pad for the nonlinear model); past it the step ends with Discard at the last accepted internal step (lastSuccessfulTime), and the host may retry with a shorter step")
            .ty(Type::Int)
            .start(DEFAULT_MAX_STEP_EVALUATIONS),
    );
    r.push(
        row("max_step_seconds", P(Param::MaxStepSeconds), Some("s"), "The wall-clock budget of one doStep, next to max_step_evaluations: past it the step ends with Discard at the last accepted internal step (lastSuccessfulTime, terminate = false), within about one internal step of the budget; the host may retry with a shorter step")
            .start(DEFAULT_MAX_STEP_SECONDS),
    );
    if setup.rerun {
        let mut t = row(
            "rerun_target",
            P(Param::RerunTarget),
            None,
            "Stream the run to Rerun: empty = off; spawn, connect, connect=URL or save=FILE.rrd",
        );
        t.ty = Type::Str;
        r.push(t);
    }
    r.push(
        row("speed", I(Input::Speed), Some("rad/s"), format!(
            "Shaft speed, held over each communication step (FMI 2: or ramped with its derivative); 0 to {:.1} rad/s (a journal surface speed of 200 m/s); reverse rotation is refused: model it as the mirrored bearing",
            setup.max_speed
        ))
        .start(s.speed)
        .display("rpm"),
    );
    if journal {
        for (name, axis) in [("external_force_x", Axis::X), ("external_force_y", Axis::Y)] {
            r.push(
                row(
                    name,
                    I(Input::ExternalForce(axis)),
                    n,
                    format!(
                        "External force on the journal along {}, held over each step",
                        if axis == Axis::X { "x" } else { "y" }
                    ),
                )
                .start(0.0)
                .display(kn),
            );
        }
    }
    let names = ["journal_x", "journal_y", "journal_vx", "journal_vy"];
    let texts = [
        "Journal centre x in the bearing frame",
        "Journal centre y",
        "Journal velocity along x",
        "Journal velocity along y",
    ];
    for m in Motion::ALL {
        let (unit, display) = if m.index() < 2 { (Some("m"), um) } else { (Some("m/s"), "mm/s") };
        let k = m.index();
        if journal {
            r.push(row(names[k], O(Output::Journal(m)), unit, texts[k]).display(display));
        } else {
            let start = if k < 2 { s.journal[k] } else { 0.0 };
            r.push(
                row(
                    names[k],
                    I(Input::Journal(m)),
                    unit,
                    format!(
                        "{}, moving on at the given velocity within a step; {}",
                        texts[k],
                        if k < 2 {
                            "a position the film cannot carry is refused"
                        } else {
                            "at most the speed of the centre orbiting the pad clearance at the speed limit (a journal surface speed of 200 m/s); FMI 2 hosts may give its first derivative (fmi2SetRealInputDerivatives), the journal's acceleration over the step, so that the path stays smooth through the communication points"
                        }
                    ),
                )
                .start(start)
                .display(display),
            );
        }
    }
    r.push(
        row("bearing_force_x", O(Output::BearingForce(Axis::X)), n, "Film force on the journal along x").display(kn),
    );
    r.push(
        row("bearing_force_y", O(Output::BearingForce(Axis::Y)), n, "Film force on the journal along y").display(kn),
    );
    r.push(
        row(
            "rotor_angle",
            O(Output::RotorAngle),
            rad,
            "Rotor angle: the integral of the speed from the start (not wrapped); it places the unbalance",
        )
        .display("deg"),
    );
    r.push(
        row(
            "eccentricity",
            O(Output::Eccentricity),
            Some("m"),
            "Journal eccentricity e = |(x, y)| from the bearing centre",
        )
        .display(um),
    );
    r.push(row(
        "eccentricity_ratio",
        O(Output::EccentricityRatio),
        None,
        "Eccentricity over the machined pad clearance, e / Cp",
    ));
    r.push(
        row(
            "attitude_angle",
            O(Output::AttitudeAngle),
            rad,
            "Attitude angle atan2(y, x) of the journal centre, from +x in the direction of rotation",
        )
        .display("deg"),
    );
    r.push(row("tilt", O(Output::PadTilt), rad, "Pad tilt about its pivot").display("deg"));
    r.push(
        row("pivot", O(Output::PadPivot), Some("m"), "Radial pivot deflection (outward; 0 for rigid pivots)")
            .display(um),
    );
    r.push(
        row("load", O(Output::PadLoad), n, "Radial film load on the pad's pivot, outward (what the pivot carries)")
            .display(kn),
    );
    r.push(
        row("min_film_thickness", O(Output::MinFilm), Some("m"), "Smallest film thickness over all pads, from the current journal, tilts and pivot deflections (synchronous model: pads at the equilibrium tilts of the current speed, since it has no pad states)")
            .display(um),
    );
    r.push(
        row("max_pressure", O(Output::MaxPressure), Some("Pa"), "Largest film pressure over all pads (nonlinear model). The KC and synchronous models have no pressure field: they report the largest pressure of the static equilibrium at the current speed")
            .display("MPa"),
    );
    let flows = "(nonlinear model: the films at the current state; KC and synchronous: the static equilibrium at the current speed; a thermal bearing's temperature field is the start's, frozen)";
    r.push(
        row("power_loss", O(Output::PowerLoss), Some("W"), format!("Viscous power dissipated in all films {flows}"))
            .display("kW"),
    );
    for (name, out, what) in [
        (
            "inlet_flow",
            Output::InletFlow,
            "Oil flow entering the pads at their leading edges (with hot-oil carry-over the supply provides less: the coefficients output gives the fresh-oil flow)",
        ),
        ("side_flow", Output::SideFlow, "Oil flow leaking out at the pads' sides"),
        ("outlet_flow", Output::OutletFlow, "Oil flow leaving the pads at their trailing edges"),
    ] {
        r.push(row(name, O(out), Some("m3/s"), format!("{what} {flows}")).display("l/min"));
    }
    // Every row's bounds from the one place the checks take them from too.
    for row in &mut r {
        (row.min, row.max) = bounds(setup, row.field);
    }
    if setup.model_exchange {
        model_exchange_rows(&mut r);
    }
    r
}

/// The Model Exchange rows, after all others (the co-simulation value references stay as they
/// are): each state's derivative, named `der(state)` (its `name` here is the state's, which
/// [`table`] wraps), in the order of the host's state vector, then the event indicator.
fn model_exchange_rows(r: &mut Vec<Row>) {
    let texts = [
        ("rotor_angle", Some("rad/s"), "Rate of the rotor angle (the speed)"),
        ("journal_x", Some("m/s"), "Rate of journal_x"),
        ("journal_y", Some("m/s"), "Rate of journal_y"),
        ("journal_vx", Some("m/s2"), "Journal acceleration along x"),
        ("journal_vy", Some("m/s2"), "Journal acceleration along y"),
        ("tilt", Some("rad/s"), "Pad tilt rate (massless pad: from its moment balance)"),
        (
            "pivot",
            Some("m/s"),
            "Pivot deflection rate (massless pad: from its radial force balance; 0 for rigid pivots)",
        ),
    ];
    for (c, (name, unit, text)) in Continuous::ALL.into_iter().zip(texts) {
        r.push(row(name, Field::Derivative(c), unit, text));
    }
    r.push(row(
        "film_limit_margin",
        Field::FilmLimitMargin,
        Some("m"),
        "Event indicator: the minimum film thickness less min_film_fraction of the pad clearance; where it falls through 0 the simulation ends (terminateSimulation)",
    ));
}

fn enum_text(e: &Enumeration) -> String {
    let parts: Vec<String> = e.items.iter().map(|(v, n, d)| format!("{v} = {n} ({d})")).collect();
    parts.join("; ")
}

/// Whether the table of `setup` has a variable for `field`. The setters check every value a
/// host sets against this, so it is answered from the fields of the table (the same source),
/// kept per thread for the last setup asked about: building the table, names and descriptions,
/// on every fmi2SetReal cost a tenth of a nonlinear step.
pub fn declares(setup: &Setup, field: Field) -> bool {
    use std::cell::RefCell;
    thread_local! {
        static FIELDS: RefCell<Option<(Setup, Vec<Field>)>> = const { RefCell::new(None) };
    }
    FIELDS.with(|cache| {
        let mut cache = cache.borrow_mut();
        if cache.as_ref().is_none_or(|(s, _)| s != setup) {
            *cache = Some((setup.clone(), table(setup).iter().map(|v| v.field).collect()));
        }
        cache.as_ref().is_some_and(|(_, fields)| fields.contains(&field))
    })
}

/// The variables of an FMU.
pub fn table(setup: &Setup) -> Vec<Variable> {
    let fmi3 = setup.version == Version::Fmi3;
    let mut out: Vec<Variable> = Vec::new();
    for r in rows(setup) {
        let mut push = |name: String, element: Option<usize>, count: usize, description: String| {
            let array = fmi3 && r.field.per_pad();
            let vr = out.len() as u32 + if fmi3 { 0 } else { 1 };
            out.push(Variable {
                name,
                vr,
                field: r.field,
                element,
                count,
                array,
                ty: r.ty,
                causality: r.field.causality(),
                start: r.start,
                min: r.min,
                max: r.max,
                unit: r.unit,
                display_unit: r.display,
                description,
            });
        };
        // A derivative is named after its state: der(journal_x), der(pad_2_tilt), der(pad_tilt).
        let named = |n: String| if matches!(r.field, Field::Derivative(_)) { format!("der({n})") } else { n };
        if r.field.per_pad() {
            if fmi3 {
                push(named(format!("pad_{}", r.name)), None, setup.pads, format!("{}, per pad", r.description));
            } else {
                for k in 0..setup.pads {
                    let name = named(format!("pad_{}_{}", k + 1, r.name));
                    push(name, Some(k), 1, format!("{}, pad {}", r.description, k + 1));
                }
            }
        } else {
            push(named(r.name.to_string()), None, 1, r.description.clone());
        }
    }
    out
}

/// The inputs an output depends on directly (within the same communication point). Pad
/// positions, the rotor angle and the journal of a journal FMU are states, so they depend on no
/// input; the film force, the pad loads and the pressure depend on the speed, and (bearing FMU)
/// on the journal's position and velocity; the minimum film and the eccentricity of a bearing
/// FMU on the journal's position (and the minimum film of the synchronous model on the speed,
/// through its equilibrium tilts).
pub fn dependencies(setup: &Setup, output: Output) -> Vec<Input> {
    let bearing = setup.coupling == Coupling::Bearing;
    let position = [Input::Journal(Motion::X), Input::Journal(Motion::Y)];
    match output {
        Output::BearingForce(_)
        | Output::MaxPressure
        | Output::PadLoad
        | Output::PowerLoss
        | Output::InletFlow
        | Output::SideFlow
        | Output::OutletFlow => {
            let mut d = vec![Input::Speed];
            if bearing {
                d.extend(Motion::ALL.map(Input::Journal));
            }
            d
        }
        Output::MinFilm if bearing => [Input::Speed].into_iter().chain(position).collect(),
        Output::MinFilm => vec![Input::Speed],
        Output::Eccentricity | Output::EccentricityRatio | Output::AttitudeAngle if bearing => position.to_vec(),
        Output::Eccentricity
        | Output::EccentricityRatio
        | Output::AttitudeAngle
        | Output::Journal(_)
        | Output::RotorAngle
        | Output::PadTilt
        | Output::PadPivot => vec![],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every core model and integrator has one item, its value maps back to it, and no two
    /// items share a value or a name.
    #[test]
    fn enumeration_items_map_to_their_kinds_and_back() {
        for k in ModelKind::ALL {
            assert_eq!(model_kind(model_item(k).0), Some(k));
        }
        for k in IntegratorKind::ALL {
            assert_eq!(integrator_kind(integrator_item(k).0), Some(k));
        }
        for e in [&MODEL_TYPE, &INTEGRATOR_TYPE] {
            for (a, x) in e.items.iter().enumerate() {
                for y in &e.items[a + 1..] {
                    assert!(x.0 != y.0 && x.1 != y.1, "{}: {x:?} and {y:?}", e.name);
                }
            }
        }
        assert_eq!(model_kind(0), None);
        assert_eq!(integrator_kind(3), None);
    }
}
