//! The FMI 2.0 co-simulation C ABI: all 34 functions (the 25 common ones and the 9 of
//! co-simulation). Each one converts C types and calls the shared layer in `instance`.

// The safety contract of every export is the FMI 2.0 standard's (valid instance, arrays of the
// stated length); each one checks what can be checked (NULL, call order) before use.
#![allow(clippy::missing_safety_doc)]

use std::ffi::{c_char, c_int, c_uint, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};

use crate::instance::{
    Fmi2Logger, Instance, Logger, LoggerFn, Phase, Status, c_str, guarded, slice, slice_mut, states,
};
use crate::variables::{Type, Version};

type Component = *mut c_void;
type Vr = c_uint;

#[repr(C)]
pub struct CallbackFunctions {
    pub logger: Option<Fmi2Logger>,
    pub allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    pub free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    pub step_finished: Option<unsafe extern "C" fn(*mut c_void, c_int)>,
    pub component_environment: *mut c_void,
}

const CO_SIMULATION: c_int = 1;
const DO_STEP_STATUS: c_int = 0;
const LAST_SUCCESSFUL_TIME: c_int = 2;
const TERMINATED: c_int = 3;

fn st(s: Status) -> c_int {
    s as c_int
}

/// `file:///abs/dir/`, `file:/abs/dir` or `file://localhost/abs` to a path, percent-decoded.
pub fn uri_to_path(uri: &str) -> Result<std::path::PathBuf, String> {
    let rest = uri
        .strip_prefix("file://localhost/")
        .map(|r| format!("/{r}"))
        .or_else(|| uri.strip_prefix("file:///").map(|r| format!("/{r}")))
        .or_else(|| uri.strip_prefix("file:/").map(|r| format!("/{r}")))
        .ok_or_else(|| format!("fmuResourceLocation {uri:?} is not a file: URI"))?;
    let bytes = rest.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' && i + 2 < bytes.len() {
            let hex = std::str::from_utf8(&bytes[i + 1..i + 3]).ok().and_then(|h| u8::from_str_radix(h, 16).ok());
            match hex {
                Some(b) => {
                    out.push(b);
                    i += 3;
                    continue;
                }
                None => return Err(format!("fmuResourceLocation {uri:?} has a bad percent escape")),
            }
        }
        out.push(bytes[i]);
        i += 1;
    }
    String::from_utf8(out).map(Into::into).map_err(|_| format!("fmuResourceLocation {uri:?} is not UTF-8"))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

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
        // SAFETY: non-null, points to the host's callback struct (FMI contract).
        let f = unsafe { &*functions };
        let name = unsafe { c_str(name) };
        let callback = f.logger.map_or(LoggerFn::None, LoggerFn::Fmi2);
        let log = Logger::new(callback, f.component_environment, name.unwrap_or("?"), logging_on != 0);
        if fmu_type != CO_SIMULATION {
            log.log(
                Status::Error,
                3,
                "fmi2Instantiate: this FMU supports co-simulation only (fmuType must be fmi2CoSimulation)",
            );
            return None;
        }
        let resources = match unsafe { c_str(resources) } {
            Some(uri) => uri_to_path(uri),
            None => Err("fmuResourceLocation is NULL".into()),
        };
        Instance::create(Version::Fmi2, name, unsafe { c_str(guid) }, resources, log)
    }));
    match made {
        Ok(Some(inst)) => Box::into_raw(inst) as Component,
        _ => std::ptr::null_mut(),
    }
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeInstance(c: Component) {
    if c.is_null() {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: an instance pointer from fmi2Instantiate, freed once (FMI contract).
        drop(unsafe { Box::from_raw(c as *mut Instance) });
    }));
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: Component,
    on: c_int,
    n: usize,
    categories: *const *const c_char,
) -> c_int {
    guarded(c, "fmi2SetDebugLogging", st(Status::Error), |inst| {
        let Some(cats) = (unsafe { slice(categories, n) }) else {
            return st(inst.error("fmi2SetDebugLogging: categories is NULL"));
        };
        let names: Option<Vec<&str>> = cats.iter().map(|&p| unsafe { c_str(p) }).collect();
        match names {
            Some(names) => st(inst.set_debug_logging(on != 0, &names)),
            None => st(inst.error("fmi2SetDebugLogging: a category is NULL or not UTF-8")),
        }
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetupExperiment(
    c: Component,
    tolerance_defined: c_int,
    tolerance: f64,
    start: f64,
    stop_defined: c_int,
    stop: f64,
) -> c_int {
    guarded(c, "fmi2SetupExperiment", st(Status::Error), |inst| {
        if !inst.allowed("fmi2SetupExperiment", &[Phase::Instantiated]) {
            return st(Status::Error);
        }
        inst.experiment = ((tolerance_defined != 0).then_some(tolerance), start, (stop_defined != 0).then_some(stop));
        st(Status::Ok)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2EnterInitializationMode(c: Component) -> c_int {
    guarded(c, "fmi2EnterInitializationMode", st(Status::Error), |inst| {
        if !inst.allowed("fmi2EnterInitializationMode", &[Phase::Instantiated]) {
            return st(Status::Error);
        }
        let (tol, start, stop) = inst.experiment;
        st(inst.enter_initialization(tol, start, stop))
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2ExitInitializationMode(c: Component) -> c_int {
    guarded(c, "fmi2ExitInitializationMode", st(Status::Error), |inst| {
        if !inst.allowed("fmi2ExitInitializationMode", &[Phase::Initialization]) {
            return st(Status::Error);
        }
        st(inst.exit_initialization())
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2Terminate(c: Component) -> c_int {
    guarded(c, "fmi2Terminate", st(Status::Error), |inst| {
        if !inst.allowed("fmi2Terminate", &[Phase::Stepping, Phase::Discarded]) {
            return st(Status::Error);
        }
        inst.phase = Phase::Terminated;
        st(Status::Ok)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2Reset(c: Component) -> c_int {
    guarded(c, "fmi2Reset", st(Status::Error), |inst| st(inst.reset()))
}

unsafe fn get_values(
    c: Component,
    func: &str,
    ty: Type,
    vr: *const Vr,
    n: usize,
    write: impl FnOnce(&[f64]) -> bool,
) -> c_int {
    guarded(c, func, st(Status::Error), |inst| {
        let Some(vrs) = (unsafe { slice(vr, n) }) else {
            return st(inst.error(&format!("{func}: vr is NULL")));
        };
        let mut buf = vec![0.0; n];
        let s = inst.get(func, ty, vrs, &mut buf);
        if s == Status::Ok && !write(&buf) {
            return st(inst.error(&format!("{func}: value is NULL")));
        }
        st(s)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetReal(c: Component, vr: *const Vr, n: usize, value: *mut f64) -> c_int {
    unsafe {
        get_values(c, "fmi2GetReal", Type::Float, vr, n, |b| match slice_mut(value, n) {
            Some(out) => {
                out.copy_from_slice(b);
                true
            }
            None => false,
        })
    }
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetInteger(c: Component, vr: *const Vr, n: usize, value: *mut c_int) -> c_int {
    unsafe {
        get_values(c, "fmi2GetInteger", Type::Int, vr, n, |b| match slice_mut(value, n) {
            Some(out) => {
                for (o, v) in out.iter_mut().zip(b) {
                    *o = *v as c_int;
                }
                true
            }
            None => false,
        })
    }
}

fn no_variables(c: Component, func: &str, n: usize, what: &str) -> c_int {
    guarded(c, func, st(Status::Error), |inst| {
        if n == 0 { st(Status::Ok) } else { st(inst.error(&format!("{func}: this FMU has no {what} variables"))) }
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetBoolean(c: Component, _vr: *const Vr, n: usize, _value: *mut c_int) -> c_int {
    no_variables(c, "fmi2GetBoolean", n, "Boolean")
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetString(c: Component, vr: *const Vr, n: usize, value: *mut *const c_char) -> c_int {
    guarded(c, "fmi2GetString", st(Status::Error), |inst| {
        let (Some(vrs), Some(out)) = (unsafe { (slice(vr, n), slice_mut(value, n)) }) else {
            return st(inst.error("fmi2GetString: vr or value is NULL"));
        };
        match inst.get_strings("fmi2GetString", vrs) {
            Ok(ptrs) => {
                out.copy_from_slice(&ptrs);
                st(Status::Ok)
            }
            Err(s) => st(s),
        }
    })
}

unsafe fn set_values(c: Component, func: &str, ty: Type, vr: *const Vr, n: usize, values: Option<Vec<f64>>) -> c_int {
    guarded(c, func, st(Status::Error), |inst| {
        let (Some(vrs), Some(v)) = (unsafe { slice(vr, n) }, values) else {
            return st(inst.error(&format!("{func}: vr or value is NULL")));
        };
        st(inst.set(func, ty, vrs, &v))
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetReal(c: Component, vr: *const Vr, n: usize, value: *const f64) -> c_int {
    unsafe { set_values(c, "fmi2SetReal", Type::Float, vr, n, slice(value, n).map(|s| s.to_vec())) }
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetInteger(c: Component, vr: *const Vr, n: usize, value: *const c_int) -> c_int {
    let v = unsafe { slice(value, n) }.map(|s| s.iter().map(|&x| x as f64).collect());
    unsafe { set_values(c, "fmi2SetInteger", Type::Int, vr, n, v) }
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetBoolean(c: Component, _vr: *const Vr, n: usize, _value: *const c_int) -> c_int {
    no_variables(c, "fmi2SetBoolean", n, "Boolean")
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetString(c: Component, vr: *const Vr, n: usize, value: *const *const c_char) -> c_int {
    guarded(c, "fmi2SetString", st(Status::Error), |inst| {
        let (Some(vrs), Some(ptrs)) = (unsafe { (slice(vr, n), slice(value, n)) }) else {
            return st(inst.error("fmi2SetString: vr or value is NULL"));
        };
        let values: Option<Vec<&str>> = ptrs.iter().map(|&p| unsafe { c_str(p) }).collect();
        match values {
            Some(v) => st(inst.set_strings("fmi2SetString", vrs, &v)),
            None => st(inst.error("fmi2SetString: a value is NULL or not UTF-8")),
        }
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetFMUstate(c: Component, state: *mut *mut c_void) -> c_int {
    let f = "fmi2GetFMUstate";
    guarded(c, f, st(Status::Error), |inst| st(unsafe { states::get(inst, f, state) }))
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetFMUstate(c: Component, state: *mut c_void) -> c_int {
    let f = "fmi2SetFMUstate";
    guarded(c, f, st(Status::Error), |inst| st(unsafe { states::set(inst, f, state) }))
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeFMUstate(c: Component, state: *mut *mut c_void) -> c_int {
    guarded(c, "fmi2FreeFMUstate", st(Status::Error), |_| st(unsafe { states::free(state) }))
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(c: Component, state: *mut c_void, size: *mut usize) -> c_int {
    let f = "fmi2SerializedFMUstateSize";
    guarded(c, f, st(Status::Error), |inst| st(unsafe { states::size(inst, f, state, size) }))
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: Component,
    state: *mut c_void,
    bytes: *mut c_char,
    size: usize,
) -> c_int {
    let f = "fmi2SerializeFMUstate";
    guarded(c, f, st(Status::Error), |inst| st(unsafe { states::serialize(inst, f, state, bytes as *mut u8, size) }))
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: Component,
    bytes: *const c_char,
    size: usize,
    state: *mut *mut c_void,
) -> c_int {
    let f = "fmi2DeSerializeFMUstate";
    guarded(c, f, st(Status::Error), |inst| {
        st(unsafe { states::deserialize(inst, f, bytes as *const u8, size, state) })
    })
}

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
    let func = "fmi2GetDirectionalDerivative";
    guarded(c, func, st(Status::Error), |inst| {
        let parts = unsafe {
            (
                slice(unknown, n_unknown),
                slice(known, n_known),
                slice(dv_known, n_known),
                slice_mut(dv_unknown, n_unknown),
            )
        };
        let (Some(u), Some(k), Some(seed), Some(out)) = parts else {
            return st(inst.error(&format!("{func}: an array argument is NULL")));
        };
        st(inst.directional_derivative(func, u, k, seed, out))
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: Component,
    vr: *const Vr,
    n: usize,
    order: *const c_int,
    value: *const f64,
) -> c_int {
    let func = "fmi2SetRealInputDerivatives";
    guarded(c, func, st(Status::Error), |inst| {
        let (Some(v), Some(o), Some(x)) = (unsafe { (slice(vr, n), slice(order, n), slice(value, n)) }) else {
            return st(inst.error(&format!("{func}: an array argument is NULL")));
        };
        st(inst.set_input_derivatives(func, v, o, x))
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetRealOutputDerivatives(
    c: Component,
    _vr: *const Vr,
    _n: usize,
    _order: *const c_int,
    _value: *mut f64,
) -> c_int {
    guarded(c, "fmi2GetRealOutputDerivatives", st(Status::Error), |inst| {
        st(inst.error("fmi2GetRealOutputDerivatives: not provided (maxOutputDerivativeOrder = 0)"))
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2DoStep(c: Component, point: f64, h: f64, _no_set_prior: c_int) -> c_int {
    guarded(c, "fmi2DoStep", st(Status::Error), |inst| st(inst.do_step("fmi2DoStep", point, h)))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2CancelStep(c: Component) -> c_int {
    guarded(c, "fmi2CancelStep", st(Status::Error), |inst| {
        st(inst.error("fmi2CancelStep: steps are synchronous, there is nothing to cancel"))
    })
}

fn status_query<T>(
    c: Component,
    func: &str,
    out: *mut T,
    answer: impl FnOnce(&mut Instance) -> Result<T, String>,
) -> c_int {
    guarded(c, func, st(Status::Error), |inst| {
        if out.is_null() {
            return st(inst.error(&format!("{func}: value is NULL")));
        }
        if !inst.allowed(func, &[Phase::Stepping, Phase::Discarded, Phase::Terminated, Phase::Error]) {
            return st(Status::Error);
        }
        match answer(inst) {
            Ok(v) => {
                unsafe { *out = v };
                st(Status::Ok)
            }
            Err(e) => st(inst.error(&format!("{func}: {e}"))),
        }
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetStatus(c: Component, kind: c_int, value: *mut c_int) -> c_int {
    status_query(c, "fmi2GetStatus", value, |inst| match kind {
        DO_STEP_STATUS => {
            Ok(if inst.phase == Phase::Discarded { Status::Discard as c_int } else { Status::Ok as c_int })
        }
        _ => Err(format!("status kind {kind} is not available (steps are synchronous)")),
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetRealStatus(c: Component, kind: c_int, value: *mut f64) -> c_int {
    status_query(c, "fmi2GetRealStatus", value, |inst| match kind {
        LAST_SUCCESSFUL_TIME => Ok(inst.time()),
        _ => Err(format!("status kind {kind}: only fmi2LastSuccessfulTime is a Real status")),
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetIntegerStatus(c: Component, kind: c_int, value: *mut c_int) -> c_int {
    status_query(c, "fmi2GetIntegerStatus", value, |_| {
        Err::<c_int, _>(format!("status kind {kind}: there are no Integer statuses"))
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetBooleanStatus(c: Component, kind: c_int, value: *mut c_int) -> c_int {
    status_query(c, "fmi2GetBooleanStatus", value, |inst| match kind {
        TERMINATED => Ok(inst.terminated as c_int),
        _ => Err(format!("status kind {kind}: only fmi2Terminated is a Boolean status")),
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetStringStatus(c: Component, kind: c_int, value: *mut *const c_char) -> c_int {
    status_query(c, "fmi2GetStringStatus", value, |_| {
        Err::<*const c_char, _>(format!("status kind {kind}: nothing is pending"))
    })
}
