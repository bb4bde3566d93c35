//! The model interface: everything the shared FMI layer ([`crate::instance`], [`crate::exchange`],
//! [`crate::states`], [`crate::guard`] and the exports in `fmi2`, `fmi3`) knows of a model. The
//! layer knows variables (the table a model exposes), values, steps, time, FMU states and the
//! Model Exchange quantities; it knows no bearing. As in the FMI Reference FMUs, where each
//! model is a small file behind a handful of functions and one FMI layer does every state check
//! and log, the layer checks call order, value references, types, causalities, counts and
//! times, and a model sees only requests that passed those checks.
//!
//! The vocabulary both sides share is here too: [`Version`], [`Causality`], [`Type`],
//! [`Accessor`], [`Enumeration`] and [`Variable`], whose `field` is the model's own description
//! of what a variable is ([`FmuModel::Field`]: for the bearing, [`crate::variables::Field`]).
//!
//! The bearing model ([`crate::model::Model`]) is the one this binary exports ([`crate::Exported`]);
//! the tests of this module drive a damped oscillator through the same layer.

use std::fmt::Debug;
use std::path::Path;

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Version {
    #[serde(rename = "2")]
    Fmi2,
    #[serde(rename = "3")]
    Fmi3,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Independent,
    Parameter,
    Input,
    Output,
    /// Model Exchange only: state derivatives and the event indicator's variable.
    Local,
}

/// An enumeration type: its name in TypeDefinitions and its items `(value, name, description)`.
#[derive(Debug, PartialEq, Eq)]
pub struct Enumeration {
    pub name: &'static str,
    pub items: &'static [(i64, &'static str, &'static str)],
}

impl Enumeration {
    /// The item of `value`, if any.
    pub fn item(&self, value: i64) -> Option<&'static str> {
        self.items.iter().find(|i| i.0 == value).map(|i| i.1)
    }

    /// "1 (nonlinear), 2 (KC), 3 (synchronous) or 4 (tabulated)".
    pub fn allowed(&self) -> String {
        let parts: Vec<String> = self.items.iter().map(|(v, n, _)| format!("{v} ({n})")).collect();
        match parts.split_last() {
            Some((last, rest)) if !rest.is_empty() => format!("{} or {last}", rest.join(", ")),
            _ => parts.join(""),
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Type {
    /// Real (FMI 2) / Float64 (FMI 3).
    Float,
    /// Integer (FMI 2) / Int32 (FMI 3).
    Int,
    /// Enumeration: Integer accessors in FMI 2, Int64 accessors in FMI 3.
    Enum(&'static Enumeration),
    /// String (both).
    Str,
}

/// The get/set functions a host reads and writes a variable with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Accessor {
    /// fmi2GetReal / fmi3GetFloat64.
    Float,
    /// fmi2GetInteger / fmi3GetInt32.
    Integer,
    /// fmi3GetInt64 (FMI 3 Enumerations).
    Int64,
    /// fmi2GetString / fmi3GetString.
    Str,
}

impl Type {
    /// The accessor of this type in FMI `version` (FMI 2 reads Enumerations as Integer, FMI 3
    /// as Int64).
    pub fn accessor(self, version: Version) -> Accessor {
        match (self, version) {
            (Type::Float, _) => Accessor::Float,
            (Type::Int, _) | (Type::Enum(_), Version::Fmi2) => Accessor::Integer,
            (Type::Enum(_), Version::Fmi3) => Accessor::Int64,
            (Type::Str, _) => Accessor::Str,
        }
    }
}

/// One model variable: a scalar, or (FMI 3) an array. `F` is what the model says the variable
/// is; the layer only compares and hands it back.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable<F> {
    pub name: String,
    pub vr: u32,
    pub field: F,
    /// The element of an array quantity that an FMI 2 scalar is (0-based; the bearing's pad).
    pub element: Option<usize>,
    /// Number of values: 1, or the length of an FMI 3 array.
    pub count: usize,
    /// An FMI 3 array (of `count` values, which may be 1).
    pub array: bool,
    pub ty: Type,
    pub causality: Causality,
    pub start: Option<f64>,
    /// Declared bounds (inclusive), written to the XML and checked by the setters.
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub unit: Option<&'static str>,
    pub display_unit: Option<&'static str>,
    pub description: String,
}

/// Why a step did not complete.
#[derive(Debug, Clone, PartialEq)]
pub enum StepStop {
    /// Bad input: nothing was integrated (the call is an Error).
    Input(String),
    /// The model left its valid range; it keeps the state at `time` (model time) and asks to
    /// terminate (Discard, terminate = true).
    Stopped { time: f64, reason: String },
    /// The step's work bound was reached at `time`, where the (valid) state is kept (Discard,
    /// terminate = false).
    WorkLimit { time: f64, reason: String },
}

/// A message a model hands the layer to log (the layer owns the logger and its categories).
#[derive(Debug, Clone, PartialEq)]
pub enum Notice {
    /// Category logEvents, status OK.
    Event(String),
    /// Category logStatusWarning, status Warning.
    Warning(String),
}

/// What a variable is in the Model Exchange state vector.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StateRole {
    /// A continuous state.
    State,
    /// The time derivative of a continuous state, der(...).
    Derivative,
}

/// What the layer reads of a model's snapshot (the model's part of an FMU state).
pub trait ModelSnapshot: Clone + Debug + PartialEq + Serialize + DeserializeOwned {
    /// The model time [s from the start time] of the state the snapshot holds; None when it
    /// holds none (nothing was built: a state saved before initialisation, or in initialisation
    /// before anything asked for it).
    fn time(&self) -> Option<f64>;
    /// ExitInitializationMode had been called.
    fn started(&self) -> bool;
}

/// What [`FmuModel::load`] finds in an FMU's resources.
pub struct Resources<M> {
    /// The model, at its start values.
    pub model: M,
    /// The FMI version the resources were packaged for.
    pub version: Version,
    /// The GUID / instantiationToken of modelDescription.xml.
    pub guid: String,
    /// Why this FMU cannot be instantiated for Model Exchange (None: it can).
    pub exchange_refusal: Option<String>,
}

/// A model behind the shared FMI layer. Every request has passed the layer's checks (call
/// order, value references, types, causalities, counts); a method's `Err` is a message the layer
/// logs after the function's name, and the call then returns Error.
///
/// `element` arguments are the index into an array quantity ([`Variable::element`], or the
/// position in an FMI 3 array); `name` arguments are the variable's name, for the model's
/// messages.
pub trait FmuModel: Sized {
    /// What a variable is, as the model dispatches on it.
    type Field: Copy + PartialEq + Debug;
    /// The model's part of an FMU state: everything of the model that shapes the future.
    type Snapshot: ModelSnapshot;
    /// The bounds of a host's relative tolerance (FMI 2 fmi2SetupExperiment, FMI 3
    /// fmi3EnterInitializationMode) and the variable they are named after in a refusal.
    const TOLERANCE_RANGE: (f64, f64);
    const TOLERANCE_NAME: &'static str;
    /// What ends a Model Exchange run ([`FmuModel::terminal_event`]), as the refusal to continue
    /// names it ("the simulation has ended at {TERMINAL_EVENT}").
    const TERMINAL_EVENT: &'static str;

    // Setup.

    /// Read the resources folder: the model at its start values, and what the layer checks
    /// before instantiating (version, GUID, Model Exchange support). `Err` is the whole reason.
    fn load(resources: &Path) -> Result<Resources<Self>, String>;
    /// Instantiated for Model Exchange (the host integrates the states) or co-simulation.
    fn set_exchange(&mut self, exchange: bool);
    /// What the instantiation message says of the model ("journal coupling, 5 pads").
    fn summary(&self) -> String;
    /// The variable table (value references unique): the getters, setters and
    /// modelDescription.xml all come from it.
    fn variables(&self) -> Vec<Variable<Self::Field>>;
    /// Back to the start values (FMI Reset).
    fn reset(&mut self);
    /// EnterInitializationMode with the host's tolerance (None: the model's own).
    fn enter_initialization(&mut self, tolerance: Option<f64>);
    /// ExitInitializationMode: make the model ready to step (`func` for messages).
    fn exit_initialization(&mut self, func: &str) -> Result<Vec<Notice>, String>;
    /// Terminate: what to log.
    fn terminate(&mut self, func: &str) -> Vec<Notice>;
    /// Flush what the model writes outside (Terminate, Reset, FreeInstance).
    fn flush(&self) {}

    // Values.

    /// Values of numeric variables `(field, element)` into `out`. The layer overwrites the
    /// independent variable's (time) with its own count of the time.
    fn get(&mut self, fields: &[(Self::Field, usize)], out: &mut [f64]) -> Result<(), String>;
    /// Set parameters and inputs `(field, name, value)` as a whole: a refused call changes
    /// nothing. Parameters reach this only before ExitInitializationMode.
    fn set(&mut self, values: &[(Self::Field, &str, f64)]) -> Result<(), String>;
    /// A String variable's value.
    fn get_string(&self, field: Self::Field) -> String;
    /// Check a String value before any of a call's values is set (default: any value).
    fn check_string(&self, _field: Self::Field, _name: &str, _value: &str) -> Result<(), String> {
        Ok(())
    }
    fn set_string(&mut self, field: Self::Field, name: &str, value: &str) -> Result<(), String>;
    /// Whether an input can be given a time derivative of this order (FMI 2
    /// fmi2SetRealInputDerivatives); `Err` says why not.
    fn check_input_derivative(&self, field: Self::Field, name: &str, order: i32) -> Result<(), String>;
    /// Set checked input derivatives `(field, value)` for the coming step.
    fn set_input_derivatives(&mut self, derivatives: &[(Self::Field, f64)]) -> Result<(), String>;
    /// The inputs an output depends on directly.
    fn dependencies(&self, output: Self::Field) -> Vec<Self::Field>;
    /// `∂unknown[element]/∂known` (an output and an input); the model's future is unchanged.
    fn derivative(&mut self, unknown: Self::Field, element: usize, known: Self::Field) -> Result<f64, String>;

    // Steps and time.

    /// Model time [s] counted from the start time (0 at initialisation).
    fn time(&self) -> f64;
    /// Advance exactly `h` seconds of model time.
    fn step(&mut self, h: f64) -> Result<(), StepStop>;
    /// Bring the model up to date as a getter would (build what is needed, apply the inputs set
    /// since), before a state is saved.
    fn update(&mut self) -> Result<(), String>;

    // FMU state.

    /// What shapes the future: with `built`, the model's running state too (when it exists);
    /// without, the values it is built from (an instance before initialisation).
    fn snapshot(&self, built: bool) -> Self::Snapshot;
    /// Every value of a snapshot from outside (deserialised) valid for this model.
    fn check_snapshot(&self, snapshot: &Self::Snapshot) -> Result<(), String>;
    /// Restore a snapshot; with `rebuild`, nothing of the current model state survives (after
    /// an error). On failure the model is left as it was.
    fn restore(&mut self, snapshot: &Self::Snapshot, rebuild: bool) -> Result<(), String>;

    // Model Exchange (reached only on an instance of an FMU whose `exchange_refusal` is None,
    // instantiated for Model Exchange; a co-simulation model keeps the defaults).

    /// Number of continuous states.
    fn continuous_len(&self) -> usize {
        0
    }
    /// Number of event indicators.
    fn event_indicator_count(&self) -> usize {
        0
    }
    /// Where a variable is in the state vector: a state or a state derivative, and its
    /// entries (None: neither).
    fn state_entries(&self, _variable: &Variable<Self::Field>) -> Option<(StateRole, Vec<usize>)> {
        None
    }
    /// The names of the state vector's entries, as the variables are named.
    fn continuous_names(&self) -> Vec<String> {
        vec![]
    }
    /// The names of the event indicators, as the variables are named.
    fn event_indicator_names(&self) -> Vec<String> {
        vec![]
    }
    fn continuous_states(&mut self) -> Result<Vec<f64>, String> {
        Err(NO_EXCHANGE.into())
    }
    /// `dx/dt` at the current time, state and inputs.
    fn continuous_derivatives(&mut self) -> Result<Vec<f64>, String> {
        Err(NO_EXCHANGE.into())
    }
    fn continuous_nominals(&mut self) -> Result<Vec<f64>, String> {
        Err(NO_EXCHANGE.into())
    }
    fn event_indicators(&mut self) -> Result<Vec<f64>, String> {
        Err(NO_EXCHANGE.into())
    }
    /// Take the host's state vector at model time `time`.
    fn set_continuous_states(&mut self, _time: f64, _x: &[f64]) -> Result<(), String> {
        Err(NO_EXCHANGE.into())
    }
    /// Set the model time alone.
    fn set_time(&mut self, _time: f64) -> Result<(), String> {
        Err(NO_EXCHANGE.into())
    }
    /// `∂(dx/dt)/∂x` at the current state, row-major.
    fn continuous_jacobian(&mut self) -> Result<Vec<f64>, String> {
        Err(NO_EXCHANGE.into())
    }
    /// At an event or after an integrator step: Some(why) when the run has ended
    /// ([`FmuModel::TERMINAL_EVENT`]) at host time `time`; the layer logs it once and asks
    /// the host to terminate.
    fn terminal_event(&mut self, _time: f64) -> Result<Option<String>, String> {
        Ok(None)
    }
}

const NO_EXCHANGE: &str = "this model has no Model Exchange interface";

#[cfg(test)]
mod tests;
