//! The shared FMI layer: one [`Instance`] per instantiation, the call-order state machine, the
//! logger, value-reference lookup, and the guard every exported function runs in (null check,
//! `catch_unwind`, logged error). `fmi2` and `fmi3` only translate C types to these calls.

use std::collections::HashMap;
use std::ffi::{CStr, CString, c_char, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::model::{Model, Snapshot, StepStop};
use crate::setup;
use crate::variables::{Causality, Field, Type, Variable, Version, table};

/// Status codes: the same numbers in FMI 2 and FMI 3.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
#[repr(i32)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
}

/// Where an instance is in its life (the union of the FMI 2 and FMI 3 co-simulation states we use).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Phase {
    Instantiated,
    Initialization,
    Stepping,
    /// A step stopped early (film collapse): state and outputs of the last good time.
    Discarded,
    Terminated,
    Error,
}

/// Log categories, declared in modelDescription.xml.
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    ("logEvents", "Initialisation, parameters taking effect, resets, state restores"),
    ("logStatusWarning", "Warnings"),
    ("logStatusDiscard", "Steps stopped early: film collapse or divergence (the simulation keeps its last good state)"),
    ("logStatusError", "Errors: invalid arguments, values out of range, calls out of order"),
    ("logCalls", "Every FMI call with its arguments (verbose)"),
];
const EVENTS: usize = 0;
const WARNING: usize = 1;
const DISCARD: usize = 2;
const ERROR: usize = 3;
pub const CALLS: usize = 4;

pub type Fmi2Logger = unsafe extern "C" fn(
    env: *mut c_void,
    name: *const c_char,
    status: i32,
    category: *const c_char,
    msg: *const c_char,
    ...
);
pub type Fmi3Logger = unsafe extern "C" fn(env: *mut c_void, status: i32, category: *const c_char, msg: *const c_char);

#[derive(Clone, Copy)]
pub enum LoggerFn {
    Fmi2(Fmi2Logger),
    Fmi3(Fmi3Logger),
    None,
}

/// The host's logger and what it wants to see.
pub struct Logger {
    pub callback: LoggerFn,
    pub env: *mut c_void,
    pub name: CString,
    pub on: bool,
    pub categories: [bool; 5],
}

impl Logger {
    pub fn new(callback: LoggerFn, env: *mut c_void, name: &str, on: bool) -> Self {
        let name = CString::new(name.replace('\0', "")).unwrap_or_default();
        // Every category but the verbose logCalls, until SetDebugLogging says otherwise.
        Logger { callback, env, name, on, categories: [true, true, true, true, false] }
    }

    /// Log a message; errors and discards go out even with logging off (hosts need the reason).
    pub fn log(&self, status: Status, category: usize, message: &str) {
        let always = category == ERROR || category == DISCARD;
        if !(self.categories[category] && (self.on || always)) {
            return;
        }
        let cat = CString::new(LOG_CATEGORIES[category].0).unwrap_or_default();
        let msg = CString::new(message.replace('\0', " ")).unwrap_or_default();
        // SAFETY: the host gave these callbacks for this instance; strings are NUL-terminated.
        unsafe {
            match self.callback {
                // FMI 2's logger is printf-like: never pass our text as the format.
                LoggerFn::Fmi2(f) => {
                    f(self.env, self.name.as_ptr(), status as i32, cat.as_ptr(), c"%s".as_ptr(), msg.as_ptr())
                }
                LoggerFn::Fmi3(f) => f(self.env, status as i32, cat.as_ptr(), msg.as_ptr()),
                LoggerFn::None => {}
            }
        }
    }
}

/// An FMU state handed to the host: the model's snapshot and the instance's own bookkeeping.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FmuState {
    pub guid: String,
    pub phase: Phase,
    pub start_time: f64,
    pub terminated: bool,
    pub snapshot: Snapshot,
}

pub struct Instance {
    pub version: Version,
    pub guid: String,
    pub log: Logger,
    pub phase: Phase,
    pub model: Model,
    pub vars: Vec<Variable>,
    by_vr: HashMap<u32, usize>,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    /// The simulation requested termination (FMI 2 fmi2Terminated, FMI 3 terminateSimulation).
    pub terminated: bool,
    /// FMI 2 fmi2SetupExperiment arguments, used at fmi2EnterInitializationMode.
    pub experiment: (Option<f64>, f64, Option<f64>),
    /// Strings handed to the host by the last GetString (valid until the next call).
    strings: Vec<std::ffi::CString>,
}

/// Run an exported function's body on its instance: null check, panic guard, error logging.
/// `fail` is returned when the instance is null or the body panics.
pub fn guarded<R>(ptr: *mut c_void, func: &str, fail: R, body: impl FnOnce(&mut Instance) -> R) -> R {
    if ptr.is_null() {
        return fail;
    }
    // SAFETY: a non-null instance pointer is one we returned from instantiate and the host has not
    // freed (the FMI contract); one instance is used by one thread at a time.
    let inst = unsafe { &mut *(ptr as *mut Instance) };
    if inst.log.on && inst.log.categories[CALLS] {
        inst.log.log(Status::Ok, CALLS, func);
    }
    match catch_unwind(AssertUnwindSafe(|| body(&mut *inst))) {
        Ok(r) => r,
        Err(p) => {
            let what = p
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| p.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".into());
            inst.phase = Phase::Error;
            inst.log.log(
                Status::Error,
                ERROR,
                &format!("{func}: internal error ({what}); the instance is in the error state"),
            );
            fail
        }
    }
}

/// A C string argument, or None for NULL / invalid UTF-8.
///
/// # Safety
/// `p` is NULL or a NUL-terminated string.
pub unsafe fn c_str<'a>(p: *const c_char) -> Option<&'a str> {
    if p.is_null() { None } else { unsafe { CStr::from_ptr(p) }.to_str().ok() }
}

/// A slice from a host array (empty for n = 0, None for NULL with n > 0).
///
/// # Safety
/// `p` points to `n` values or `n` is 0.
pub unsafe fn slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if p.is_null() {
        None
    } else {
        Some(unsafe { std::slice::from_raw_parts(p, n) })
    }
}

/// # Safety
/// `p` points to `n` writable values or `n` is 0.
pub unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if p.is_null() {
        None
    } else {
        Some(unsafe { std::slice::from_raw_parts_mut(p, n) })
    }
}

impl Instance {
    /// Create an instance, or log why not and return None.
    pub fn create(
        version: Version,
        name: Option<&str>,
        token: Option<&str>,
        resources: Result<std::path::PathBuf, String>,
        log: Logger,
    ) -> Option<Box<Instance>> {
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
        let (setup, cfg, text) = match setup::load(Path::new(&dir)) {
            Ok(x) => x,
            Err(e) => return fail(format!("bad resources: {e}")),
        };
        if setup.rerun && !cfg!(feature = "rerun") {
            return fail(
                "the resources declare rerun_target but this binary was built without the rerun feature".into(),
            );
        }
        if setup.version != version {
            return fail(format!("the resources are those of an FMI {:?} FMU", setup.version));
        }
        let guid = setup::guid(&setup, &text);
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
        let vars = table(&setup);
        let by_vr = vars.iter().enumerate().map(|(i, v)| (v.vr, i)).collect();
        let model = Model::new(setup, cfg);
        let inst = Box::new(Instance {
            version,
            guid,
            log,
            phase: Phase::Instantiated,
            model,
            vars,
            by_vr,
            start_time: 0.0,
            stop_time: None,
            terminated: false,
            experiment: (None, 0.0, None),
            strings: Vec::new(),
        });
        inst.event(&format!(
            "instantiated: {} coupling, {} pads",
            inst.model.setup.coupling.name(),
            inst.model.setup.pads
        ));
        Some(inst)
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

    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Status {
        self.log.on = on;
        if categories.is_empty() {
            self.log.categories = [on; 5];
            // Errors stay visible unless asked for by name.
            self.log.categories[ERROR] = true;
            self.log.categories[DISCARD] = true;
            return Status::Ok;
        }
        for c in categories {
            match LOG_CATEGORIES.iter().position(|(n, _)| n == c) {
                Some(i) => self.log.categories[i] = on,
                None => {
                    let names: Vec<&str> = LOG_CATEGORIES.iter().map(|c| c.0).collect();
                    return self.error(&format!("unknown log category {c:?}; allowed: {names:?}"));
                }
            }
        }
        Status::Ok
    }

    pub fn enter_initialization(&mut self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> Status {
        if !start.is_finite() {
            return self.error(&format!("startTime {start} is not finite"));
        }
        if let Some(s) = stop
            && !(s.is_finite() && s >= start)
        {
            return self.error(&format!("stopTime {s} is before startTime {start}"));
        }
        if let Some(t) = tolerance
            && !(t > 0.0 && t < 0.1)
        {
            return self.error(&format!("tolerance {t} is outside (0, 0.1)"));
        }
        self.model.host_tolerance = tolerance;
        self.start_time = start;
        self.stop_time = stop;
        self.model.discard_simulation();
        self.phase = Phase::Initialization;
        Status::Ok
    }

    pub fn exit_initialization(&mut self) -> Status {
        match self.model.simulation() {
            Ok(sim) => {
                let eq = sim.equilibrium();
                let msg = format!(
                    "initialised at the static equilibrium: journal at ({:.4e}, {:.4e}) m, attitude {:.2} deg, {} iterations",
                    eq.x,
                    eq.y,
                    eq.attitude_angle().to_degrees(),
                    eq.iterations
                );
                self.event(&msg);
                self.phase = Phase::Stepping;
                Status::Ok
            }
            Err(e) => {
                self.phase = Phase::Error;
                self.error(&format!("initialisation failed: {e}"))
            }
        }
    }

    pub fn reset(&mut self) -> Status {
        self.model.reset();
        self.phase = Phase::Instantiated;
        self.terminated = false;
        self.start_time = 0.0;
        self.stop_time = None;
        self.event("reset to the instantiated state with the start values");
        Status::Ok
    }

    /// Current time of the FMU.
    pub fn time(&self) -> f64 {
        self.start_time + self.model.time()
    }

    fn variable(&self, vr: u32) -> Option<&Variable> {
        self.by_vr.get(&vr).map(|&i| &self.vars[i])
    }

    /// Get values of the given type; FMI 3 arrays give `count` values each.
    pub fn get(&mut self, func: &str, ty: Type, vrs: &[u32], out: &mut [f64]) -> Status {
        use Phase::*;
        if !self.allowed(func, &[Initialization, Stepping, Discarded, Terminated, Error]) {
            return Status::Error;
        }
        let mut fields = Vec::with_capacity(out.len());
        for &vr in vrs {
            let Some(v) = self.variable(vr) else {
                return self.error(&format!("{func}: no variable with value reference {vr}"));
            };
            if v.ty != ty {
                let msg = format!("{func}: {} (value reference {vr}) is not of this type", v.name);
                return self.error(&msg);
            }
            if fields.len() + v.count > out.len() {
                return self.error(&format!("{func}: nValues {} is too small for the requested variables", out.len()));
            }
            for e in 0..v.count {
                fields.push((v.field, v.pad.unwrap_or(e)));
            }
        }
        if fields.len() != out.len() {
            return self.error(&format!(
                "{func}: nValues {} does not match the {} values requested",
                out.len(),
                fields.len()
            ));
        }
        let time = self.time();
        if let Err(e) = self.model.get_many(&fields, out) {
            return self.error(&format!("{func}: {e}"));
        }
        for (o, (f, _)) in out.iter_mut().zip(&fields) {
            if *f == Field::Time {
                *o = time;
            }
        }
        Status::Ok
    }

    pub fn set(&mut self, func: &str, ty: Type, vrs: &[u32], values: &[f64]) -> Status {
        use Phase::*;
        if !self.allowed(func, &[Instantiated, Initialization, Stepping]) {
            return Status::Error;
        }
        let mut k = 0;
        for &vr in vrs {
            let Some(v) = self.variable(vr).cloned() else {
                return self.error(&format!("{func}: no variable with value reference {vr}"));
            };
            if v.ty != ty {
                return self.error(&format!("{func}: {} (value reference {vr}) is not of this type", v.name));
            }
            match v.causality {
                Causality::Parameter if self.phase == Stepping => {
                    return self.error(&format!(
                        "{func}: {} is a fixed parameter: set it before ExitInitializationMode",
                        v.name
                    ));
                }
                Causality::Parameter | Causality::Input => {}
                _ => return self.error(&format!("{func}: {} is an {:?} and cannot be set", v.name, v.causality)),
            }
            let Some(&x) = values.get(k) else {
                return self.error(&format!("{func}: nValues {} is too small", values.len()));
            };
            k += 1;
            if let Err(e) = self.model.set(v.field, &v.name, x) {
                // FMI: an invalid input value is an error of this call; the instance stays usable.
                return self.error(&format!("{func}: {e}"));
            }
        }
        if k != values.len() {
            return self.error(&format!("{func}: nValues {} does not match the {k} values given", values.len()));
        }
        Status::Ok
    }

    /// String values (the pointers stay valid until the next call on this instance).
    pub fn get_strings(&mut self, func: &str, vrs: &[u32]) -> Result<Vec<*const c_char>, Status> {
        use Phase::*;
        if !self.allowed(func, &[Initialization, Stepping, Discarded, Terminated, Error]) {
            return Err(Status::Error);
        }
        let mut out = Vec::with_capacity(vrs.len());
        for &vr in vrs {
            match self.variable(vr) {
                Some(v) if v.ty == Type::Str => {
                    out.push(CString::new(self.model.rerun_target.replace('\0', "")).unwrap_or_default())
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
        use Phase::*;
        if !self.allowed(func, &[Instantiated, Initialization]) {
            return Status::Error;
        }
        for (&vr, value) in vrs.iter().zip(values) {
            let Some(v) = self.variable(vr).cloned() else {
                return self.error(&format!("{func}: no variable with value reference {vr}"));
            };
            if v.ty != Type::Str {
                return self.error(&format!("{func}: {} is not a String", v.name));
            }
            if let Err(e) = self.model.set_string(v.field, &v.name, value) {
                return self.error(&format!("{func}: {e}"));
            }
        }
        Status::Ok
    }

    /// FMI 2 input derivatives: order 1 of the speed (the speed ramps over the step).
    pub fn set_input_derivatives(&mut self, func: &str, vrs: &[u32], orders: &[i32], values: &[f64]) -> Status {
        if !self.allowed(func, &[Phase::Initialization, Phase::Stepping]) {
            return Status::Error;
        }
        for ((&vr, &order), &v) in vrs.iter().zip(orders).zip(values) {
            let Some(var) = self.variable(vr).cloned() else {
                return self.error(&format!("{func}: no variable with value reference {vr}"));
            };
            if var.field != Field::Speed {
                return self.error(&format!("{func}: {}: only the speed input can be interpolated", var.name));
            }
            if order != 1 {
                return self.error(&format!("{func}: order {order}: only first derivatives are used"));
            }
            if let Err(e) = self.model.set_speed_rate(v) {
                return self.error(&format!("{func}: {e}"));
            }
        }
        Status::Ok
    }

    /// One communication step. Returns the status and whether the FMU asks to terminate.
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
        match self.model.step(end - now) {
            Ok(()) => Status::Ok,
            Err(StepStop::Input(e)) => self.error(&format!("{func}: {e}")),
            Err(StepStop::Stopped { time, reason }) => {
                self.phase = Phase::Discarded;
                self.terminated = true;
                let t = self.start_time + time;
                self.log.log(
                    Status::Discard,
                    DISCARD,
                    &format!("{func}: {reason}; stopped at t = {t} s, the last good state is kept"),
                );
                Status::Discard
            }
        }
    }

    pub fn get_state(&mut self, func: &str) -> Result<FmuState, Status> {
        use Phase::*;
        if !self.allowed(func, &[Initialization, Stepping, Discarded, Terminated]) {
            return Err(Status::Error);
        }
        if let Err(e) = self.model.simulation() {
            return Err(self.error(&format!("{func}: {e}")));
        }
        let snapshot = self.model.snapshot().expect("simulation exists");
        Ok(FmuState {
            guid: self.guid.clone(),
            phase: self.phase,
            start_time: self.start_time,
            terminated: self.terminated,
            snapshot,
        })
    }

    pub fn set_state(&mut self, func: &str, s: &FmuState) -> Status {
        use Phase::*;
        if !self.allowed(func, &[Initialization, Stepping, Discarded, Terminated, Error]) {
            return Status::Error;
        }
        if s.guid != self.guid {
            return self.error(&format!("{func}: the state belongs to another FMU (GUID {})", s.guid));
        }
        if let Err(e) = self.model.restore(&s.snapshot) {
            return self.error(&format!("{func}: {e}"));
        }
        self.phase = s.phase;
        self.start_time = s.start_time;
        self.terminated = s.terminated;
        self.event(&format!("state restored at t = {}", self.time()));
        Status::Ok
    }

    pub fn serialize(&mut self, s: &FmuState) -> Vec<u8> {
        serde_json::to_vec(s).expect("serialisable")
    }

    pub fn deserialize(&mut self, func: &str, bytes: &[u8]) -> Result<FmuState, Status> {
        let s: FmuState =
            serde_json::from_slice(bytes).map_err(|e| self.error(&format!("{func}: not a tiltpad FMU state ({e})")))?;
        if s.guid != self.guid {
            return Err(self.error(&format!("{func}: the state belongs to another FMU (GUID {})", s.guid)));
        }
        Ok(s)
    }

    /// `sensitivity = J · seed` for outputs `unknowns` and inputs `knowns`.
    pub fn directional_derivative(
        &mut self,
        func: &str,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> Status {
        use Phase::*;
        if !self.allowed(func, &[Initialization, Stepping, Discarded, Terminated]) {
            return Status::Error;
        }
        let mut known = Vec::new();
        for &vr in knowns {
            match self.variable(vr) {
                Some(v) if v.causality == Causality::Input => known.push(v.field),
                Some(v) => return self.error(&format!("{func}: known {} is not an input", v.name)),
                None => return self.error(&format!("{func}: no variable with value reference {vr}")),
            }
        }
        if seed.len() != known.len() {
            return self.error(&format!("{func}: {} seed values for {} knowns", seed.len(), known.len()));
        }
        let mut k = 0;
        for &vr in unknowns {
            let Some(v) = self.variable(vr).cloned() else {
                return self.error(&format!("{func}: no variable with value reference {vr}"));
            };
            if v.causality != Causality::Output {
                return self.error(&format!("{func}: unknown {} is not an output", v.name));
            }
            for e in 0..v.count {
                let mut acc = 0.0;
                for (kf, s) in known.iter().zip(seed) {
                    if *s == 0.0 {
                        continue;
                    }
                    match self.model.derivative(v.field, v.pad.unwrap_or(e), *kf) {
                        Ok(d) => acc += d * s,
                        Err(err) => return self.error(&format!("{func}: {err}")),
                    }
                }
                let Some(o) = out.get_mut(k) else {
                    return self.error(&format!("{func}: the sensitivity array is too small"));
                };
                *o = acc;
                k += 1;
            }
        }
        if k != out.len() {
            return self.error(&format!("{func}: {} sensitivity values for {k} unknown values", out.len()));
        }
        Status::Ok
    }
}

/// FMU-state calls, shared by FMI 2 and FMI 3 (the two differ only in their names). A state is a
/// boxed [`FmuState`] behind the host's opaque pointer.
pub mod states {
    use super::{FmuState, Instance, Status, slice, slice_mut};
    use std::ffi::c_void;

    /// Get the state into `*state` (a new box, or the host's existing one overwritten).
    ///
    /// # Safety
    /// `state` is NULL or writable; `*state` is NULL or a state made here.
    pub unsafe fn get(inst: &mut Instance, func: &str, state: *mut *mut c_void) -> Status {
        if state.is_null() {
            return inst.error(&format!("{func}: the state pointer is NULL"));
        }
        match inst.get_state(func) {
            Ok(s) => {
                unsafe {
                    if (*state).is_null() {
                        *state = Box::into_raw(Box::new(s)) as *mut c_void;
                    } else {
                        *(*state as *mut FmuState) = s;
                    }
                }
                Status::Ok
            }
            Err(e) => e,
        }
    }

    /// # Safety
    /// `state` is NULL or a state made here.
    pub unsafe fn set(inst: &mut Instance, func: &str, state: *mut c_void) -> Status {
        if state.is_null() {
            return inst.error(&format!("{func}: the state is NULL"));
        }
        let s = unsafe { &*(state as *const FmuState) };
        inst.set_state(func, s)
    }

    /// # Safety
    /// `state` is NULL or points to NULL or to a state made here, freed once.
    pub unsafe fn free(state: *mut *mut c_void) -> Status {
        if !state.is_null() {
            unsafe {
                if !(*state).is_null() {
                    drop(Box::from_raw(*state as *mut FmuState));
                    *state = std::ptr::null_mut();
                }
            }
        }
        Status::Ok
    }

    /// # Safety
    /// `state` is NULL or a state made here; `size` is NULL or writable.
    pub unsafe fn size(inst: &mut Instance, func: &str, state: *mut c_void, size: *mut usize) -> Status {
        if state.is_null() || size.is_null() {
            return inst.error(&format!("{func}: the state or size is NULL"));
        }
        let s = unsafe { &*(state as *const FmuState) };
        unsafe { *size = inst.serialize(s).len() };
        Status::Ok
    }

    /// # Safety
    /// `state` is NULL or a state made here; `bytes` has room for `size` bytes.
    pub unsafe fn serialize(
        inst: &mut Instance,
        func: &str,
        state: *mut c_void,
        bytes: *mut u8,
        size: usize,
    ) -> Status {
        if state.is_null() {
            return inst.error(&format!("{func}: the state is NULL"));
        }
        let s = unsafe { &*(state as *const FmuState) };
        let data = inst.serialize(s);
        match unsafe { slice_mut(bytes, size) } {
            Some(out) if out.len() >= data.len() => {
                out[..data.len()].copy_from_slice(&data);
                Status::Ok
            }
            _ => inst.error(&format!("{func}: size {size} is below the {} bytes needed", data.len())),
        }
    }

    /// # Safety
    /// `bytes` holds `size` bytes; `state` is NULL or writable, `*state` NULL or a state made here.
    pub unsafe fn deserialize(
        inst: &mut Instance,
        func: &str,
        bytes: *const u8,
        size: usize,
        state: *mut *mut c_void,
    ) -> Status {
        let Some(data) = (unsafe { slice(bytes, size) }) else {
            return inst.error(&format!("{func}: the serialized state is NULL"));
        };
        if state.is_null() {
            return inst.error(&format!("{func}: the state pointer is NULL"));
        }
        match inst.deserialize(func, data) {
            Ok(s) => {
                unsafe {
                    if !(*state).is_null() {
                        drop(Box::from_raw(*state as *mut FmuState));
                    }
                    *state = Box::into_raw(Box::new(s)) as *mut c_void;
                }
                Status::Ok
            }
            Err(e) => e,
        }
    }
}
