//! A second model behind the same FMI layer: a damped oscillator x'' = (F - c x' - k x) / m,
//! about a hundred lines, driven through [`Instance`] (and the guard of [`crate::guard`], and
//! the FMU-state calls of [`crate::states`]) exactly as the exports drive the bearing. It is
//! compiled for the tests only: the FMU binary carries the bearing alone.
//!
//! What it shows: the state machine, value references, type and causality checks, the step and
//! its Discard, FMU states (get, set, serialise, and refusal of a foreign one), directional
//! derivatives and Model Exchange run without the layer naming anything of the model.

use std::ffi::{CStr, c_char, c_void};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use serde::{Deserialize, Serialize};

use super::*;
use crate::instance::{FmuState, Instance, Phase};
use crate::logger::{Logger, LoggerFn, Status};

/// What a variable of the oscillator is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Osc {
    Time,
    Stiffness,
    Damping,
    /// A String parameter: the oscillator's label.
    Label,
    Force,
    Position,
    Velocity,
    DerPosition,
    DerVelocity,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct OscSnapshot {
    k: f64,
    c: f64,
    force: f64,
    x: [f64; 2],
    /// None before initialisation.
    time: Option<f64>,
    started: bool,
}

impl ModelSnapshot for OscSnapshot {
    fn time(&self) -> Option<f64> {
        self.time
    }
    fn started(&self) -> bool {
        self.started
    }
}

/// Unit mass; stops (Discard, terminate) when |x| passes `LIMIT`.
struct Oscillator {
    version: Version,
    k: f64,
    c: f64,
    force: f64,
    label: String,
    x: [f64; 2],
    t: f64,
    started: bool,
}

const LIMIT: f64 = 10.0;

impl Oscillator {
    fn rate(&self, x: [f64; 2]) -> [f64; 2] {
        [x[1], self.force - self.c * x[1] - self.k * x[0]]
    }
}

impl FmuModel for Oscillator {
    type Field = Osc;
    type Snapshot = OscSnapshot;
    const TOLERANCE_RANGE: (f64, f64) = (1e-10, 1e-2);
    const TOLERANCE_NAME: &'static str = "the oscillator's tolerance";
    const TERMINAL_EVENT: &'static str = "the position limit";

    /// The resources "folder" names the FMI version; anything else is refused.
    fn load(resources: &Path) -> Result<Resources<Self>, String> {
        let version = match resources.to_str() {
            Some("fmi2") => Version::Fmi2,
            Some("fmi3") => Version::Fmi3,
            _ => return Err(format!("no oscillator in {}", resources.display())),
        };
        let model = Oscillator {
            version,
            k: 4.0,
            c: 0.5,
            force: 0.0,
            label: String::new(),
            x: [1.0, 0.0],
            t: 0.0,
            started: false,
        };
        Ok(Resources { model, version, guid: "oscillator".into(), exchange_refusal: None })
    }
    fn set_exchange(&mut self, _exchange: bool) {}
    fn summary(&self) -> String {
        "a damped oscillator".into()
    }
    fn variables(&self) -> Vec<Variable<Osc>> {
        let fmi3 = self.version == Version::Fmi3;
        let rows = [
            (Osc::Time, "time", Causality::Independent, Type::Float),
            (Osc::Stiffness, "k", Causality::Parameter, Type::Float),
            (Osc::Damping, "c", Causality::Parameter, Type::Float),
            (Osc::Label, "label", Causality::Parameter, Type::Str),
            (Osc::Force, "F", Causality::Input, Type::Float),
            (Osc::Position, "x", Causality::Output, Type::Float),
            (Osc::Velocity, "v", Causality::Output, Type::Float),
            (Osc::DerPosition, "der(x)", Causality::Local, Type::Float),
            (Osc::DerVelocity, "der(v)", Causality::Local, Type::Float),
        ];
        rows.into_iter()
            .filter(|r| fmi3 || r.0 != Osc::Time)
            .enumerate()
            .map(|(i, (field, name, causality, ty))| Variable {
                name: name.into(),
                vr: i as u32 + if fmi3 { 0 } else { 1 },
                field,
                element: None,
                count: 1,
                array: false,
                ty,
                causality,
                start: None,
                min: None,
                max: None,
                unit: None,
                display_unit: None,
                description: String::new(),
            })
            .collect()
    }
    fn reset(&mut self) {
        *self = Oscillator::load(Path::new(if self.version == Version::Fmi2 { "fmi2" } else { "fmi3" }))
            .expect("loaded before")
            .model;
    }
    fn enter_initialization(&mut self, _tolerance: Option<f64>) {}
    fn exit_initialization(&mut self, _func: &str) -> Result<Vec<Notice>, String> {
        if self.k <= 0.0 {
            return Err(format!("k = {}: a spring needs k > 0", self.k));
        }
        self.started = true;
        Ok(vec![Notice::Event(format!("released from x = {}", self.x[0]))])
    }
    fn terminate(&mut self, _func: &str) -> Vec<Notice> {
        vec![]
    }
    fn get(&mut self, fields: &[(Osc, usize)], out: &mut [f64]) -> Result<(), String> {
        for (o, (f, _)) in out.iter_mut().zip(fields) {
            let d = self.rate(self.x);
            *o = match f {
                Osc::Time => 0.0,
                Osc::Stiffness => self.k,
                Osc::Damping => self.c,
                Osc::Force => self.force,
                Osc::Position => self.x[0],
                Osc::Velocity => self.x[1],
                Osc::DerPosition => d[0],
                Osc::DerVelocity => d[1],
                Osc::Label => return Err("label is a String".into()),
            };
        }
        Ok(())
    }
    fn set(&mut self, values: &[(Osc, &str, f64)]) -> Result<(), String> {
        let (mut k, mut c, mut force) = (self.k, self.c, self.force);
        for &(f, name, v) in values {
            if !v.is_finite() {
                return Err(format!("{name} = {v}: not finite"));
            }
            match f {
                Osc::Stiffness => k = v,
                Osc::Damping => c = v,
                Osc::Force => force = v,
                _ => return Err(format!("{name} cannot be set")),
            }
        }
        (self.k, self.c, self.force) = (k, c, force);
        Ok(())
    }
    fn get_string(&self, _field: Osc) -> String {
        self.label.clone()
    }
    fn set_string(&mut self, _field: Osc, _name: &str, value: &str) -> Result<(), String> {
        self.label = value.into();
        Ok(())
    }
    fn check_input_derivative(&self, _field: Osc, name: &str, _order: i32) -> Result<(), String> {
        Err(format!("{name}: the oscillator holds its inputs"))
    }
    fn set_input_derivatives(&mut self, _derivatives: &[(Osc, f64)]) -> Result<(), String> {
        Ok(())
    }
    fn dependencies(&self, _output: Osc) -> Vec<Osc> {
        vec![]
    }
    /// The outputs are states: no direct dependency on the force.
    fn derivative(&mut self, _unknown: Osc, _element: usize, _known: Osc) -> Result<f64, String> {
        Ok(0.0)
    }
    fn time(&self) -> f64 {
        self.t
    }
    /// Classical Runge-Kutta in steps of at most 1 ms.
    fn step(&mut self, h: f64) -> Result<(), StepStop> {
        let n = (h / 1e-3).ceil().max(1.0) as usize;
        let dt = h / n as f64;
        for _ in 0..n {
            let add = |a: [f64; 2], b: [f64; 2], s: f64| [a[0] + s * b[0], a[1] + s * b[1]];
            let k1 = self.rate(self.x);
            let k2 = self.rate(add(self.x, k1, dt / 2.0));
            let k3 = self.rate(add(self.x, k2, dt / 2.0));
            let k4 = self.rate(add(self.x, k3, dt));
            let next = [0, 1].map(|j| self.x[j] + dt / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]));
            if next[0].abs() > LIMIT {
                return Err(StepStop::Stopped { time: self.t, reason: format!("|x| passed {LIMIT}") });
            }
            self.x = next;
            self.t += dt;
        }
        Ok(())
    }
    fn update(&mut self) -> Result<(), String> {
        Ok(())
    }
    fn snapshot(&self, built: bool) -> OscSnapshot {
        OscSnapshot {
            k: self.k,
            c: self.c,
            force: self.force,
            x: self.x,
            time: built.then_some(self.t),
            started: self.started,
        }
    }
    fn check_snapshot(&self, s: &OscSnapshot) -> Result<(), String> {
        if !(s.k > 0.0 && s.c >= 0.0) {
            return Err(format!("k = {}, c = {}: allowed k > 0, c >= 0", s.k, s.c));
        }
        Ok(())
    }
    fn restore(&mut self, s: &OscSnapshot, _rebuild: bool) -> Result<(), String> {
        self.check_snapshot(s)?;
        (self.k, self.c, self.force, self.x) = (s.k, s.c, s.force, s.x);
        self.t = s.time.unwrap_or(0.0);
        self.started = s.started;
        Ok(())
    }
    fn continuous_len(&self) -> usize {
        2
    }
    fn state_entries(&self, v: &Variable<Osc>) -> Option<(StateRole, Vec<usize>)> {
        match v.field {
            Osc::Position => Some((StateRole::State, vec![0])),
            Osc::Velocity => Some((StateRole::State, vec![1])),
            Osc::DerPosition => Some((StateRole::Derivative, vec![0])),
            Osc::DerVelocity => Some((StateRole::Derivative, vec![1])),
            _ => None,
        }
    }
    fn continuous_names(&self) -> Vec<String> {
        vec!["x".into(), "v".into()]
    }
    fn continuous_states(&mut self) -> Result<Vec<f64>, String> {
        Ok(self.x.to_vec())
    }
    fn continuous_derivatives(&mut self) -> Result<Vec<f64>, String> {
        Ok(self.rate(self.x).to_vec())
    }
    fn continuous_nominals(&mut self) -> Result<Vec<f64>, String> {
        Ok(vec![1.0, 1.0])
    }
    fn event_indicators(&mut self) -> Result<Vec<f64>, String> {
        Ok(vec![])
    }
    fn set_continuous_states(&mut self, time: f64, x: &[f64]) -> Result<(), String> {
        self.t = time;
        self.x = [x[0], x[1]];
        Ok(())
    }
    fn set_time(&mut self, time: f64) -> Result<(), String> {
        self.t = time;
        Ok(())
    }
    fn continuous_jacobian(&mut self) -> Result<Vec<f64>, String> {
        Ok(vec![0.0, 1.0, -self.k, -self.c])
    }
}

/// The host's log: every message, with its status.
type Log = Mutex<Vec<(i32, String)>>;

unsafe extern "C" fn collect(env: *mut c_void, status: i32, _category: *const c_char, msg: *const c_char) {
    // SAFETY: `env` is the test's `Log`, `msg` a NUL-terminated string from the logger.
    let (log, msg) = unsafe { (&*(env as *const Log), CStr::from_ptr(msg)) };
    log.lock().unwrap().push((status, msg.to_string_lossy().into_owned()));
}

fn instantiate(log: &Log, resources: &str, exchange: bool) -> Option<Box<Instance<Oscillator>>> {
    let logger = Logger::new(LoggerFn::Fmi3(collect), log as *const Log as *mut c_void, "osc", true);
    let version = if resources == "fmi2" { Version::Fmi2 } else { Version::Fmi3 };
    Instance::create(version, Some("osc"), Some("oscillator"), Ok(PathBuf::from(resources)), logger, exchange)
}

fn last(log: &Log) -> String {
    log.lock().unwrap().last().map(|m| m.1.clone()).unwrap_or_default()
}

/// The free, underdamped oscillation from x = 1 at rest (unit mass, stiffness k, damping c).
fn analytic(k: f64, c: f64, t: f64) -> f64 {
    let wd = (k - c * c / 4.0).sqrt();
    (-c / 2.0 * t).exp() * ((wd * t).cos() + c / (2.0 * wd) * (wd * t).sin())
}

#[test]
fn the_layer_steps_gets_and_sets_a_model_that_is_no_bearing() {
    let log = Log::default();
    let mut inst = instantiate(&log, "fmi3", false).expect("instantiated");
    assert_eq!(last(&log), "instantiated for co-simulation: a damped oscillator");
    // FMI 3 getters in Instantiated: the start values; vr 1 = k, 2 = c, 4 = F, 5 = x.
    assert_eq!(inst.get("fmi3GetFloat64", Accessor::Float, &[1, 2, 5], 3).unwrap(), [4.0, 0.5, 1.0]);
    assert_eq!(inst.set("fmi3SetFloat64", Accessor::Float, &[2], &[0.25]), Status::Ok);
    assert_eq!(inst.set_strings("fmi3SetString", &[3], &["spring 1"]), Status::Ok);
    assert_eq!(inst.enter_initialization("fmi3EnterInitializationMode", Ok(inst.experiment)), Status::Ok);
    assert_eq!(inst.exit_initialization("fmi3ExitInitializationMode"), Status::Ok);
    assert_eq!(last(&log), "released from x = 1");
    assert_eq!(inst.phase, Phase::Stepping);
    // A parameter is fixed now; the layer refuses it by its causality.
    assert_eq!(inst.set("fmi3SetFloat64", Accessor::Float, &[1], &[9.0]), Status::Error);
    assert_eq!(last(&log), "fmi3SetFloat64: k is a fixed parameter: set it before ExitInitializationMode");
    let mut t = 0.0;
    for _ in 0..10 {
        assert_eq!(inst.do_step("fmi3DoStep", t, 0.1), Status::Ok);
        t += 0.1;
    }
    let got = inst.get("fmi3GetFloat64", Accessor::Float, &[0, 5], 2).unwrap();
    assert!((got[0] - 1.0).abs() < 1e-12, "time {}", got[0]);
    assert!((got[1] - analytic(4.0, 0.25, got[0])).abs() < 1e-9, "x {} against {}", got[1], analytic(4.0, 0.25, 1.0));
    // Strings and the derivative variables through the same table.
    let s = inst.get_strings("fmi3GetString", &[3]).unwrap();
    assert_eq!(unsafe { CStr::from_ptr(s[0]) }.to_str().unwrap(), "spring 1");
    let d = inst.get("fmi3GetFloat64", Accessor::Float, &[6, 7], 2).unwrap();
    assert_eq!(d[0], d[1], "der(x) is v");
    // The wrong accessor, an unknown reference: refused by the layer before the model sees them.
    assert!(inst.get("fmi3GetInt32", Accessor::Integer, &[5], 1).is_err());
    assert_eq!(last(&log), "fmi3GetInt32: x (value reference 5) is not of this type");
    assert!(inst.get("fmi3GetFloat64", Accessor::Float, &[99], 1).is_err());
    assert_eq!(last(&log), "fmi3GetFloat64: no variable with value reference 99");
    // A model's refusal is logged after the function's name.
    assert_eq!(inst.set_input_derivatives("fmi2SetRealInputDerivatives", &[4], &[1], &[2.0]), Status::Error);
    assert_eq!(last(&log), "fmi2SetRealInputDerivatives: F: the oscillator holds its inputs");
    // Directional derivatives: causalities checked by the layer, the value from the model.
    assert_eq!(inst.directional_derivative("fmi3GetDirectionalDerivative", &[5], &[4], &[1.0], 1).unwrap(), [0.0]);
    assert!(inst.directional_derivative("fmi3GetDirectionalDerivative", &[4], &[5], &[1.0], 1).is_err());
    assert_eq!(last(&log), "fmi3GetDirectionalDerivative: known x is not an input");
    assert_eq!(inst.terminate("fmi3Terminate"), Status::Ok);
    assert_eq!(inst.phase, Phase::Terminated);
}

#[test]
fn fmu_states_of_the_oscillator_roll_back_bit_for_bit_and_a_foreign_one_is_refused() {
    let log = Log::default();
    let mut inst = instantiate(&log, "fmi2", false).expect("instantiated");
    // FMI 2 has no time variable; the others keep their value references (F = 4, x = 5, v = 6).
    assert_eq!(inst.enter_initialization("fmi2EnterInitializationMode", Ok(inst.experiment)), Status::Ok);
    assert_eq!(inst.exit_initialization("fmi2ExitInitializationMode"), Status::Ok);
    assert_eq!(inst.set("fmi2SetReal", Accessor::Float, &[4], &[1.5]), Status::Ok);
    assert_eq!(inst.do_step("fmi2DoStep", 0.0, 0.3), Status::Ok);
    let saved = inst.get_state("fmi2GetFMUstate").unwrap();
    let bytes = inst.serialize(&saved);
    assert_eq!(inst.do_step("fmi2DoStep", 0.3, 0.2), Status::Ok);
    let first = inst.get("fmi2GetReal", Accessor::Float, &[5, 6], 2).unwrap();
    // Back to 0.3 s from the serialised state, and the same step again.
    let restored: FmuState<OscSnapshot> = inst.deserialize("fmi2DeSerializeFMUstate", &bytes).unwrap();
    assert_eq!(restored, saved);
    assert_eq!(inst.set_state("fmi2SetFMUstate", &restored), Status::Ok);
    assert_eq!(last(&log), "state restored at t = 0.3");
    assert_eq!(inst.time(), 0.3);
    assert_eq!(inst.do_step("fmi2DoStep", 0.3, 0.2), Status::Ok);
    assert_eq!(inst.get("fmi2GetReal", Accessor::Float, &[5, 6], 2).unwrap(), first);
    // A state of another FMU, and one whose model values the model refuses.
    let mut other = saved.clone();
    other.guid = "another".into();
    assert_eq!(inst.set_state("fmi2SetFMUstate", &other), Status::Error);
    assert_eq!(last(&log), "fmi2SetFMUstate: the state belongs to another FMU (GUID another)");
    let mut bad = saved.clone();
    bad.snapshot.k = -1.0;
    let text = String::from_utf8(inst.serialize(&bad)).unwrap();
    assert!(inst.deserialize("fmi2DeSerializeFMUstate", text.as_bytes()).is_err());
    assert_eq!(last(&log), "fmi2DeSerializeFMUstate: k = -1, c = 0.5: allowed k > 0, c >= 0");
}

#[test]
fn errors_put_the_oscillator_in_the_error_state_through_the_guard() {
    let log = Log::default();
    // Resources the model cannot load: no instance, the model's reason logged.
    assert!(instantiate(&log, "elsewhere", false).is_none());
    assert_eq!(last(&log), "instantiate: no oscillator in elsewhere");
    // A step out of order, through the guard every export runs in: Error and the error state.
    let inst = instantiate(&log, "fmi3", false).expect("instantiated");
    let ptr = Box::into_raw(inst) as *mut c_void;
    let step = |p| unsafe {
        crate::guard::guarded(p, "fmi3DoStep", |i: &mut Instance<Oscillator>| i.do_step("fmi3DoStep", 0.0, 0.1))
    };
    assert_eq!(step(ptr), Status::Error as i32);
    let mut inst = unsafe { Box::from_raw(ptr as *mut Instance<Oscillator>) };
    assert_eq!((inst.phase, inst.before_error), (Phase::Error, Phase::Instantiated));
    assert_eq!(inst.reset(), Status::Ok);
    // A spring without stiffness fails to initialise (the model's message), and a step that
    // passes the position limit is Discard with terminate, the last good state kept.
    assert_eq!(inst.set("fmi3SetFloat64", Accessor::Float, &[1], &[0.0]), Status::Ok);
    assert_eq!(inst.enter_initialization("fmi3EnterInitializationMode", Ok(inst.experiment)), Status::Ok);
    assert_eq!(inst.exit_initialization("fmi3ExitInitializationMode"), Status::Error);
    assert_eq!(last(&log), "fmi3ExitInitializationMode: initialisation failed: k = 0: a spring needs k > 0");
    inst.reset();
    assert_eq!(inst.set("fmi3SetFloat64", Accessor::Float, &[1, 2, 4], &[1.0, 0.0, 400.0]), Status::Ok);
    assert_eq!(inst.enter_initialization("fmi3EnterInitializationMode", Ok(inst.experiment)), Status::Ok);
    assert_eq!(inst.exit_initialization("fmi3ExitInitializationMode"), Status::Ok);
    assert_eq!(inst.do_step("fmi3DoStep", 0.0, 1.0), Status::Discard);
    assert!(inst.terminated && inst.phase == Phase::Discarded);
    let x = inst.get("fmi3GetFloat64", Accessor::Float, &[5], 1).unwrap()[0];
    assert!(x.abs() <= LIMIT, "{x}");
    assert!(last(&log).starts_with("fmi3DoStep: |x| passed 10; stopped at t = "), "{}", last(&log));
    // The host's tolerance is checked against the model's bounds, named as the model names them.
    let e = Instance::<Oscillator>::experiment(Some(0.5), 0.0, None).unwrap_err();
    assert_eq!(e, "tolerance 0.5: allowed 1e-10 to 0.01 (the bounds of the oscillator's tolerance)");
}

#[test]
fn model_exchange_of_the_oscillator_through_the_shared_state_machine() {
    let log = Log::default();
    let mut inst = instantiate(&log, "fmi3", true).expect("instantiated");
    assert_eq!(inst.exchange_sizes("fmi3GetNumberOfContinuousStates").unwrap(), (2, 0));
    assert_eq!(inst.enter_initialization("fmi3EnterInitializationMode", Ok(inst.experiment)), Status::Ok);
    assert_eq!(inst.exit_initialization("fmi3ExitInitializationMode"), Status::Ok);
    assert_eq!(inst.phase, Phase::EventMode);
    assert!(!inst.new_discrete_states("fmi3UpdateDiscreteStates").unwrap().terminate);
    assert_eq!(inst.enter_continuous_time_mode("fmi3EnterContinuousTimeMode"), Status::Ok);
    // Explicit Euler by the host: the layer hands states and derivatives through.
    let dt = 1e-4;
    for n in 1..=100 {
        let x = inst.get_continuous("fmi3GetContinuousStates", crate::exchange::Quantity::States, 2).unwrap();
        let d = inst
            .get_continuous("fmi3GetContinuousStateDerivatives", crate::exchange::Quantity::Derivatives, 2)
            .unwrap();
        assert_eq!(inst.set_time("fmi3SetTime", n as f64 * dt), Status::Ok);
        let next = [x[0] + dt * d[0], x[1] + dt * d[1]];
        assert_eq!(inst.set_continuous_states("fmi3SetContinuousStates", &next), Status::Ok);
    }
    let x = inst.get("fmi3GetFloat64", Accessor::Float, &[5], 1).unwrap()[0];
    assert!((x - analytic(4.0, 0.5, 0.01)).abs() < 1e-5, "{x}");
    // The state Jacobian, by value references of derivatives and states.
    let j = inst.directional_derivative("fmi3GetDirectionalDerivative", &[8], &[5, 6], &[1.0, 0.0], 1).unwrap();
    assert_eq!(j, [-4.0]);
    // A count that is not the model's is refused by the layer.
    assert!(inst.get_continuous("fmi3GetContinuousStates", crate::exchange::Quantity::States, 3).is_err());
    assert_eq!(last(&log), "fmi3GetContinuousStates: 3 continuous states; this FMU has 2");
}

#[test]
fn the_oscillators_model_variables_and_structure_come_from_the_same_generator() {
    let model = Oscillator::load(Path::new("fmi3")).unwrap().model;
    let mut xml = String::new();
    crate::description::variables_xml(&model, Version::Fmi3, &mut xml);
    // der(x) (vr 7) is the derivative of x (vr 5); the outputs x and v, then the derivatives.
    assert!(xml.contains("<Float64 name=\"der(x)\" valueReference=\"7\" causality=\"local\""), "{xml}");
    assert!(xml.contains(" derivative=\"5\"/>"), "{xml}");
    let structure = &xml[xml.find("<ModelStructure>").unwrap()..];
    assert_eq!(
        structure,
        "<ModelStructure>\n    <Output valueReference=\"5\" dependencies=\"\" dependenciesKind=\"\"/>\n    <Output valueReference=\"6\" dependencies=\"\" dependenciesKind=\"\"/>\n    <ContinuousStateDerivative valueReference=\"7\"/>\n    <ContinuousStateDerivative valueReference=\"8\"/>\n    <InitialUnknown valueReference=\"5\"/>\n    <InitialUnknown valueReference=\"6\"/>\n    <InitialUnknown valueReference=\"7\"/>\n    <InitialUnknown valueReference=\"8\"/>\n"
    );
}
