//! The FMI 2.0 C ABI: all 44 functions (the 25 common ones, the 9 of co-simulation and the 10 of
//! Model Exchange). Each one converts C types and calls the shared layer in `instance`, inside
//! the guard of `guard`.
//!
//! # Safety
//!
//! The contract of every export is the FMI 2.0 standard's: `c` is NULL or a component returned
//! by [`fmi2Instantiate`] and not yet freed, used by one thread at a time; every array argument
//! is NULL or points to as many elements as its count says; strings are NUL-terminated. What can
//! be checked (NULL, counts against the variable table, call order) is checked before use.

use std::ffi::{c_char, c_int, c_uint, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};

use crate::exchange::Quantity;
use crate::guard::{self, c_str, get_values, set_values, slice, slice_mut};
use crate::instance::Phase;
use crate::logger::{ERROR, Fmi2Logger, Logger, LoggerFn, Status};
use crate::model_interface::{Accessor, Version};
use crate::resource_uri::{FMI2_ARGUMENT, resource_path};
use crate::states;

type Component = *mut c_void;
type Vr = c_uint;

/// This binary's instance: the shared layer over the model it exports ([`crate::Exported`]).
type Instance = crate::instance::Instance<crate::Exported>;

/// [`guard::guarded`] on this binary's instances.
///
/// # Safety
/// As [`guard::guarded`].
unsafe fn guarded(c: Component, func: &str, body: impl FnOnce(&mut Instance) -> Status) -> c_int {
    unsafe { guard::guarded(c, func, body) }
}

#[repr(C)]
pub struct CallbackFunctions {
    pub logger: Option<Fmi2Logger>,
    pub allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    pub free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    pub step_finished: Option<unsafe extern "C" fn(*mut c_void, c_int)>,
    pub component_environment: *mut c_void,
}

const MODEL_EXCHANGE: c_int = 0;
const CO_SIMULATION: c_int = 1;
const DO_STEP_STATUS: c_int = 0;
const LAST_SUCCESSFUL_TIME: c_int = 2;
const TERMINATED: c_int = 3;

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

/// # Safety
/// `name`, `guid` and `resources` are NULL or NUL-terminated strings; `functions` is NULL or the
/// host's callback structure, valid for the instance's life.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Instantiate(
    name: *const c_char,
    fmu_type: c_int,
    guid: *const c_char,
    resources: *const c_char,
    functions: *const CallbackFunctions,
    _visible: c_int,
    logging_on: c_int,
) -> Component {
    let made = catch_unwind(AssertUnwindSafe(|| {
        if functions.is_null() {
            return None;
        }
        // SAFETY: non-null, points to the host's callback struct (the contract above).
        let f = unsafe { &*functions };
        let name = unsafe { c_str(name) };
        let callback = f.logger.map_or(LoggerFn::None, LoggerFn::Fmi2);
        let log = Logger::new(callback, f.component_environment, name.unwrap_or("?"), logging_on != 0);
        if fmu_type != CO_SIMULATION && fmu_type != MODEL_EXCHANGE {
            log.log(
                Status::Error,
                ERROR,
                &format!(
                    "fmi2Instantiate: fmuType = {fmu_type}; allowed: {MODEL_EXCHANGE} (fmi2ModelExchange) or {CO_SIMULATION} (fmi2CoSimulation)"
                ),
            );
            return None;
        }
        let resources = match unsafe { c_str(resources) } {
            Some(uri) => resource_path(uri, FMI2_ARGUMENT),
            None => Err(format!("{FMI2_ARGUMENT} is NULL")),
        };
        Instance::create(Version::Fmi2, name, unsafe { c_str(guid) }, resources, log, fmu_type == MODEL_EXCHANGE)
    }));
    match made {
        Ok(Some(inst)) => Box::into_raw(inst) as Component,
        _ => std::ptr::null_mut(),
    }
}

/// # Safety
/// `c` is NULL or a component from [`fmi2Instantiate`], freed once.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeInstance(c: Component) {
    if c.is_null() {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: an instance pointer from fmi2Instantiate, freed once (the contract above).
        (*unsafe { Box::from_raw(c as *mut Instance) }).free();
    }));
}

/// # Safety
/// See the module's contract; `categories` holds `n` strings.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: Component,
    on: c_int,
    n: usize,
    categories: *const *const c_char,
) -> c_int {
    unsafe {
        guarded(c, "fmi2SetDebugLogging", |inst| {
            if n > 64 {
                return inst.error(&format!("fmi2SetDebugLogging: {n} categories: this FMU has 5"));
            }
            let Some(cats) = slice(categories, n) else {
                return inst.error("fmi2SetDebugLogging: categories is NULL");
            };
            let names: Option<Vec<&str>> = cats.iter().map(|&p| c_str(p)).collect();
            match names {
                Some(names) => inst.set_debug_logging(on != 0, &names),
                None => inst.error("fmi2SetDebugLogging: a category is NULL or not UTF-8"),
            }
        })
    }
}

/// # Safety
/// See the module's contract.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: Component,
    tolerance_defined: c_int,
    tolerance: f64,
    start: f64,
    stop_defined: c_int,
    stop: f64,
) -> c_int {
    let f = "fmi2SetupExperiment";
    unsafe {
        guarded(c, f, |inst| {
            inst.setup_experiment(
                f,
                (tolerance_defined != 0).then_some(tolerance),
                start,
                (stop_defined != 0).then_some(stop),
            )
        })
    }
}

/// # Safety
/// See the module's contract.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: Component) -> c_int {
    let f = "fmi2EnterInitializationMode";
    unsafe {
        guarded(c, f, |inst| {
            let e = inst.experiment;
            inst.enter_initialization(f, Instance::experiment(e.tolerance, e.start, e.stop))
        })
    }
}

/// # Safety
/// See the module's contract.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: Component) -> c_int {
    let f = "fmi2ExitInitializationMode";
    unsafe { guarded(c, f, |inst| inst.exit_initialization(f)) }
}

/// # Safety
/// See the module's contract.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Terminate(c: Component) -> c_int {
    unsafe { guarded(c, "fmi2Terminate", |inst| inst.terminate("fmi2Terminate")) }
}

/// # Safety
/// See the module's contract.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Reset(c: Component) -> c_int {
    unsafe { guarded(c, "fmi2Reset", |inst| inst.reset()) }
}

/// # Safety
/// See the module's contract; `vr` and `value` hold `n` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetReal(c: Component, vr: *const Vr, n: usize, value: *mut f64) -> c_int {
    let f = "fmi2GetReal";
    unsafe { guarded(c, f, |inst| get_values(inst, f, Accessor::Float, vr, n, value, n, |x| x)) }
}

/// # Safety
/// See the module's contract; `vr` and `value` hold `n` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetInteger(c: Component, vr: *const Vr, n: usize, value: *mut c_int) -> c_int {
    let f = "fmi2GetInteger";
    unsafe { guarded(c, f, |inst| get_values(inst, f, Accessor::Integer, vr, n, value, n, |x| x as c_int)) }
}

/// A getter or setter of a type this FMU has no variables of: only an empty request is valid,
/// and only where the call is allowed.
///
/// # Safety
/// See the module's contract.
unsafe fn no_variables(c: Component, func: &str, set: bool, n: usize, what: &str) -> c_int {
    unsafe { guarded(c, func, |inst| inst.no_variables(func, set, n, what)) }
}

/// # Safety
/// See the module's contract.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBoolean(c: Component, _vr: *const Vr, n: usize, _value: *mut c_int) -> c_int {
    unsafe { no_variables(c, "fmi2GetBoolean", false, n, "Boolean") }
}

/// # Safety
/// See the module's contract; `vr` and `value` hold `n` elements. The strings returned stay
/// valid until the next call on this instance.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetString(c: Component, vr: *const Vr, n: usize, value: *mut *const c_char) -> c_int {
    let f = "fmi2GetString";
    unsafe {
        guarded(c, f, |inst| {
            if n > inst.max_request() {
                return inst.error(&format!("{f}: {n} value references: at most {} at once", inst.max_request()));
            }
            let (Some(vrs), Some(out)) = (slice(vr, n), slice_mut(value, n)) else {
                return inst.error("fmi2GetString: vr or value is NULL");
            };
            match inst.get_strings(f, vrs) {
                Ok(ptrs) => {
                    out.copy_from_slice(&ptrs);
                    Status::Ok
                }
                Err(s) => s,
            }
        })
    }
}

/// # Safety
/// See the module's contract; `vr` and `value` hold `n` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetReal(c: Component, vr: *const Vr, n: usize, value: *const f64) -> c_int {
    let f = "fmi2SetReal";
    unsafe { guarded(c, f, |inst| set_values(inst, f, Accessor::Float, vr, n, value, n, |x| x)) }
}

/// # Safety
/// See the module's contract; `vr` and `value` hold `n` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetInteger(c: Component, vr: *const Vr, n: usize, value: *const c_int) -> c_int {
    let f = "fmi2SetInteger";
    unsafe { guarded(c, f, |inst| set_values(inst, f, Accessor::Integer, vr, n, value, n, |x| x as f64)) }
}

/// # Safety
/// See the module's contract.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetBoolean(c: Component, _vr: *const Vr, n: usize, _value: *const c_int) -> c_int {
    unsafe { no_variables(c, "fmi2SetBoolean", true, n, "Boolean") }
}

/// # Safety
/// See the module's contract; `vr` and `value` hold `n` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetString(c: Component, vr: *const Vr, n: usize, value: *const *const c_char) -> c_int {
    let f = "fmi2SetString";
    unsafe {
        guarded(c, f, |inst| {
            if n > inst.max_request() {
                return inst.error(&format!("{f}: {n} value references: at most {} at once", inst.max_request()));
            }
            let (Some(vrs), Some(ptrs)) = (slice(vr, n), slice(value, n)) else {
                return inst.error("fmi2SetString: vr or value is NULL");
            };
            let values: Option<Vec<&str>> = ptrs.iter().map(|&p| c_str(p)).collect();
            match values {
                Some(v) => inst.set_strings(f, vrs, &v),
                None => inst.error("fmi2SetString: a value is NULL or not UTF-8"),
            }
        })
    }
}

/// # Safety
/// See the module's contract; `state` is NULL or writable, `*state` NULL or a state made here.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetFMUstate(c: Component, state: *mut *mut c_void) -> c_int {
    let f = "fmi2GetFMUstate";
    unsafe { guarded(c, f, |inst| states::get(inst, f, state)) }
}

/// # Safety
/// See the module's contract; `state` is NULL or a state made here.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetFMUstate(c: Component, state: *mut c_void) -> c_int {
    let f = "fmi2SetFMUstate";
    unsafe { guarded(c, f, |inst| states::set(inst, f, state)) }
}

/// # Safety
/// See the module's contract; `state` is NULL or points to NULL or a state made here.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeFMUstate(c: Component, state: *mut *mut c_void) -> c_int {
    unsafe { guarded(c, "fmi2FreeFMUstate", |_| states::free::<crate::Exported>(state)) }
}

/// # Safety
/// See the module's contract; `state` is NULL or a state made here, `size` NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(c: Component, state: *mut c_void, size: *mut usize) -> c_int {
    let f = "fmi2SerializedFMUstateSize";
    unsafe { guarded(c, f, |inst| states::size(inst, f, state, size)) }
}

/// # Safety
/// See the module's contract; `state` is NULL or a state made here, `bytes` has `size` bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: Component,
    state: *mut c_void,
    bytes: *mut c_char,
    size: usize,
) -> c_int {
    let f = "fmi2SerializeFMUstate";
    unsafe { guarded(c, f, |inst| states::serialize(inst, f, state, bytes as *mut u8, size)) }
}

/// # Safety
/// See the module's contract; `bytes` holds `size` bytes; `state` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: Component,
    bytes: *const c_char,
    size: usize,
    state: *mut *mut c_void,
) -> c_int {
    let f = "fmi2DeSerializeFMUstate";
    unsafe { guarded(c, f, |inst| states::deserialize(inst, f, bytes as *const u8, size, state)) }
}

/// # Safety
/// See the module's contract; `unknown` and `dv_unknown` hold `n_unknown` elements, `known`
/// and `dv_known` `n_known`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: Component,
    unknown: *const Vr,
    n_unknown: usize,
    known: *const Vr,
    n_known: usize,
    dv_known: *const f64,
    dv_unknown: *mut f64,
) -> c_int {
    let f = "fmi2GetDirectionalDerivative";
    unsafe {
        guarded(c, f, |inst| {
            let max = inst.max_request();
            if n_unknown > max || n_known > max {
                return inst.error(&format!("{f}: {n_unknown} unknowns, {n_known} knowns: at most {max} at once"));
            }
            let (Some(u), Some(k), Some(seed)) =
                (slice(unknown, n_unknown), slice(known, n_known), slice(dv_known, n_known))
            else {
                return inst.error(&format!("{f}: an array argument is NULL"));
            };
            if dv_unknown.is_null() && n_unknown > 0 {
                return inst.error(&format!("{f}: dvUnknown is NULL"));
            }
            match inst.directional_derivative(f, u, k, seed, n_unknown) {
                Ok(values) => {
                    slice_mut(dv_unknown, n_unknown).expect("checked above").copy_from_slice(&values);
                    Status::Ok
                }
                Err(s) => s,
            }
        })
    }
}

/// # Safety
/// See the module's contract; `vr`, `order` and `value` hold `n` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: Component,
    vr: *const Vr,
    n: usize,
    order: *const c_int,
    value: *const f64,
) -> c_int {
    let f = "fmi2SetRealInputDerivatives";
    unsafe {
        guarded(c, f, |inst| {
            if n > inst.max_request() {
                return inst.error(&format!("{f}: {n} value references: at most {} at once", inst.max_request()));
            }
            let (Some(v), Some(o), Some(x)) = (slice(vr, n), slice(order, n), slice(value, n)) else {
                return inst.error(&format!("{f}: an array argument is NULL"));
            };
            inst.set_input_derivatives(f, v, o, x)
        })
    }
}

/// # Safety
/// See the module's contract.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: Component,
    _vr: *const Vr,
    _n: usize,
    _order: *const c_int,
    _value: *mut f64,
) -> c_int {
    let f = "fmi2GetRealOutputDerivatives";
    unsafe { guarded(c, f, |inst| inst.error(&format!("{f}: not provided (maxOutputDerivativeOrder = 0)"))) }
}

/// # Safety
/// See the module's contract.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DoStep(c: Component, point: f64, h: f64, _no_set_prior: c_int) -> c_int {
    unsafe { guarded(c, "fmi2DoStep", |inst| inst.do_step("fmi2DoStep", point, h)) }
}

/// # Safety
/// See the module's contract.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2CancelStep(c: Component) -> c_int {
    let f = "fmi2CancelStep";
    unsafe { guarded(c, f, |inst| inst.error(&format!("{f}: steps are synchronous, there is nothing to cancel"))) }
}

/// A status query: allowed once stepping has begun (and in the error state, for diagnosis).
///
/// # Safety
/// See the module's contract; `out` is NULL or writable.
unsafe fn status_query<T>(
    c: Component,
    func: &str,
    out: *mut T,
    answer: impl FnOnce(&mut Instance) -> Result<T, String>,
) -> c_int {
    unsafe {
        guarded(c, func, |inst| {
            if out.is_null() {
                return inst.error(&format!("{func}: value is NULL"));
            }
            if !inst.allowed(func, &[Phase::Stepping, Phase::Discarded, Phase::Terminated, Phase::Error]) {
                return Status::Error;
            }
            match answer(inst) {
                Ok(v) => {
                    *out = v;
                    Status::Ok
                }
                Err(e) => inst.error(&format!("{func}: {e}")),
            }
        })
    }
}

/// # Safety
/// See the module's contract; `value` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetStatus(c: Component, kind: c_int, value: *mut c_int) -> c_int {
    unsafe {
        status_query(c, "fmi2GetStatus", value, |inst| match kind {
            DO_STEP_STATUS => {
                Ok(if inst.phase == Phase::Discarded { Status::Discard as c_int } else { Status::Ok as c_int })
            }
            _ => Err(format!("status kind {kind} is not available (steps are synchronous)")),
        })
    }
}

/// # Safety
/// See the module's contract; `value` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealStatus(c: Component, kind: c_int, value: *mut f64) -> c_int {
    unsafe {
        status_query(c, "fmi2GetRealStatus", value, |inst| match kind {
            LAST_SUCCESSFUL_TIME => Ok(inst.time()),
            _ => Err(format!("status kind {kind}: only fmi2LastSuccessfulTime is a Real status")),
        })
    }
}

/// # Safety
/// See the module's contract; `value` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetIntegerStatus(c: Component, kind: c_int, value: *mut c_int) -> c_int {
    unsafe {
        status_query(c, "fmi2GetIntegerStatus", value, |_| {
            Err::<c_int, _>(format!("status kind {kind}: there are no Integer statuses"))
        })
    }
}

/// # Safety
/// See the module's contract; `value` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBooleanStatus(c: Component, kind: c_int, value: *mut c_int) -> c_int {
    unsafe {
        status_query(c, "fmi2GetBooleanStatus", value, |inst| match kind {
            TERMINATED => Ok(inst.terminated as c_int),
            _ => Err(format!("status kind {kind}: only fmi2Terminated is a Boolean status")),
        })
    }
}

/// # Safety
/// See the module's contract; `value` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetStringStatus(c: Component, kind: c_int, value: *mut *const c_char) -> c_int {
    unsafe {
        status_query(c, "fmi2GetStringStatus", value, |_| {
            Err::<*const c_char, _>(format!("status kind {kind}: nothing is pending"))
        })
    }
}

// Model Exchange (FMI 2.0.4 section 3.2): the shared layer's `exchange` functions.

/// # Safety
/// See the module's contract.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2EnterEventMode(c: Component) -> c_int {
    let f = "fmi2EnterEventMode";
    unsafe { guarded(c, f, |inst| inst.enter_event_mode(f)) }
}

/// fmi2EventInfo.
#[repr(C)]
pub struct EventInfo {
    pub new_discrete_states_needed: c_int,
    pub terminate_simulation: c_int,
    pub nominals_of_continuous_states_changed: c_int,
    pub values_of_continuous_states_changed: c_int,
    pub next_event_time_defined: c_int,
    pub next_event_time: f64,
}

/// # Safety
/// See the module's contract; `info` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2NewDiscreteStates(c: Component, info: *mut EventInfo) -> c_int {
    let f = "fmi2NewDiscreteStates";
    unsafe {
        guarded(c, f, |inst| {
            if info.is_null() {
                return inst.error(&format!("{f}: fmi2EventInfo is NULL"));
            }
            match inst.new_discrete_states(f) {
                Ok(u) => {
                    // SAFETY: non-null, the host's struct (the contract above).
                    *info = EventInfo {
                        new_discrete_states_needed: 0,
                        terminate_simulation: c_int::from(u.terminate),
                        nominals_of_continuous_states_changed: 0,
                        values_of_continuous_states_changed: 0,
                        next_event_time_defined: 0,
                        next_event_time: 0.0,
                    };
                    Status::Ok
                }
                Err(s) => s,
            }
        })
    }
}

/// # Safety
/// See the module's contract.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(c: Component) -> c_int {
    let f = "fmi2EnterContinuousTimeMode";
    unsafe { guarded(c, f, |inst| inst.enter_continuous_time_mode(f)) }
}

/// # Safety
/// See the module's contract; `enter_event_mode` and `terminate` are NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
    c: Component,
    _no_set_prior: c_int,
    enter_event_mode: *mut c_int,
    terminate: *mut c_int,
) -> c_int {
    let f = "fmi2CompletedIntegratorStep";
    unsafe {
        guarded(c, f, |inst| {
            if enter_event_mode.is_null() || terminate.is_null() {
                return inst.error(&format!("{f}: enterEventMode or terminateSimulation is NULL"));
            }
            match inst.completed_integrator_step(f) {
                Ok(u) => {
                    *enter_event_mode = 0;
                    *terminate = c_int::from(u.terminate);
                    Status::Ok
                }
                Err(s) => s,
            }
        })
    }
}

/// # Safety
/// See the module's contract.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetTime(c: Component, time: f64) -> c_int {
    let f = "fmi2SetTime";
    unsafe { guarded(c, f, |inst| inst.set_time(f, time)) }
}

/// # Safety
/// See the module's contract; `x` holds `n` values.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetContinuousStates(c: Component, x: *const f64, n: usize) -> c_int {
    let f = "fmi2SetContinuousStates";
    unsafe {
        guarded(c, f, |inst| {
            if n > inst.max_request() {
                return inst.error(&format!("{f}: {n} states: this FMU has far fewer"));
            }
            match slice(x, n) {
                Some(x) => inst.set_continuous_states(f, x),
                None => inst.error(&format!("{f}: x is NULL")),
            }
        })
    }
}

/// One of the state-vector reads into the host's array `out` of `n` values.
unsafe fn read_continuous(c: Component, f: &str, what: Quantity, out: *mut f64, n: usize) -> c_int {
    unsafe {
        guarded(c, f, |inst| {
            if n > inst.max_request() {
                return inst.error(&format!("{f}: {n} values: this FMU has far fewer"));
            }
            if out.is_null() && n > 0 {
                return inst.error(&format!("{f}: the array is NULL"));
            }
            match inst.get_continuous(f, what, n) {
                Ok(values) => {
                    if let Some(o) = slice_mut(out, n) {
                        o.copy_from_slice(&values);
                    }
                    Status::Ok
                }
                Err(s) => s,
            }
        })
    }
}

/// # Safety
/// See the module's contract; `derivatives` holds `n` values.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetDerivatives(c: Component, derivatives: *mut f64, n: usize) -> c_int {
    unsafe { read_continuous(c, "fmi2GetDerivatives", Quantity::Derivatives, derivatives, n) }
}

/// # Safety
/// See the module's contract; `indicators` holds `n` values.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetEventIndicators(c: Component, indicators: *mut f64, n: usize) -> c_int {
    unsafe { read_continuous(c, "fmi2GetEventIndicators", Quantity::EventIndicators, indicators, n) }
}

/// # Safety
/// See the module's contract; `x` holds `n` values.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetContinuousStates(c: Component, x: *mut f64, n: usize) -> c_int {
    unsafe { read_continuous(c, "fmi2GetContinuousStates", Quantity::States, x, n) }
}

/// # Safety
/// See the module's contract; `nominals` holds `n` values.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(c: Component, nominals: *mut f64, n: usize) -> c_int {
    unsafe { read_continuous(c, "fmi2GetNominalsOfContinuousStates", Quantity::Nominals, nominals, n) }
}
