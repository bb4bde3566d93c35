//! The FMI 3.0 C ABI: all 75 functions of fmi3Functions.h. Co-simulation and (where the model
//! has it) Model Exchange are implemented; Scheduled Execution, clocks, configuration
//! mode and co-simulation's event mode log why they are not available and return fmi3Error
//! (they are declared absent in modelDescription.xml).
//!
//! # Safety
//!
//! The contract of every export is the FMI 3.0 standard's: `inst` is NULL or an instance
//! returned by [`fmi3InstantiateCoSimulation`] and not yet freed, used by one thread at a time;
//! every array argument is NULL or points to as many elements as its count says; strings are
//! NUL-terminated. What can be checked (NULL, counts against the variable table, call order) is
//! checked before use.

use std::ffi::{c_char, c_int, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};

use crate::exchange::Quantity;
use crate::guard::{self, c_str, get_values, set_values, slice, slice_mut};
use crate::logger::{ERROR, Fmi3Logger, Logger, LoggerFn, Status};
use crate::model_interface::{Accessor, Causality, FmuModel, Version};
use crate::resource_uri::{FMI3_ARGUMENT, resource_path};
use crate::states;

type Inst = *mut c_void;
type Vr = u32;
/// C `bool`: taken as a byte so that a host's non-0/1 value is not undefined behaviour.
type Bool = u8;

/// This binary's instance: the shared layer over the model it exports ([`crate::Exported`]).
type Instance = crate::instance::Instance<crate::Exported>;

/// [`guard::guarded`] on this binary's instances.
///
/// # Safety
/// As [`guard::guarded`].
unsafe fn guarded(inst: Inst, func: &str, body: impl FnOnce(&mut Instance) -> Status) -> c_int {
    unsafe { guard::guarded(inst, func, body) }
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    c"3.0".as_ptr()
}

/// # Safety
/// See the module's contract; `categories` holds `n` strings.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetDebugLogging(
    inst: Inst,
    on: Bool,
    n: usize,
    categories: *const *const c_char,
) -> c_int {
    let f = "fmi3SetDebugLogging";
    unsafe {
        guarded(inst, f, |i| {
            if n > 64 {
                return i.error(&format!("{f}: {n} categories: this FMU has 5"));
            }
            let Some(cats) = slice(categories, n) else {
                return i.error(&format!("{f}: categories is NULL"));
            };
            let names: Option<Vec<&str>> = cats.iter().map(|&p| c_str(p)).collect();
            match names {
                Some(names) => i.set_debug_logging(on != 0, &names),
                None => i.error(&format!("{f}: a category is NULL or not UTF-8")),
            }
        })
    }
}

/// Log why an instantiation is refused (when the host gave a logger).
///
/// # Safety
/// `name` is NULL or a NUL-terminated string; `logger` and `env` are the host's.
unsafe fn refuse_instantiation(logger: Option<Fmi3Logger>, env: *mut c_void, name: *const c_char, what: &str) -> Inst {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        let name = unsafe { c_str(name) }.unwrap_or("?");
        let log = Logger::new(logger.map_or(LoggerFn::None, LoggerFn::Fmi3), env, name, true);
        log.log(Status::Error, ERROR, &format!("{what}: this FMU supports co-simulation only"));
    }));
    std::ptr::null_mut()
}

/// # Safety
/// `name`, `token` and `resources` are NULL or NUL-terminated strings; `logger` and `env` are
/// the host's, valid for the instance's life.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateModelExchange(
    name: *const c_char,
    token: *const c_char,
    resources: *const c_char,
    _visible: Bool,
    logging_on: Bool,
    env: *mut c_void,
    logger: Option<Fmi3Logger>,
) -> Inst {
    let made = catch_unwind(AssertUnwindSafe(|| {
        let name = unsafe { c_str(name) };
        let log = Logger::new(logger.map_or(LoggerFn::None, LoggerFn::Fmi3), env, name.unwrap_or("?"), logging_on != 0);
        let resources = match unsafe { c_str(resources) } {
            Some(p) => resource_path(p, FMI3_ARGUMENT),
            None => Err(format!("{FMI3_ARGUMENT} is NULL: the FMU needs its resources/ folder")),
        };
        Instance::create(Version::Fmi3, name, unsafe { c_str(token) }, resources, log, true)
    }));
    match made {
        Ok(Some(inst)) => Box::into_raw(inst) as Inst,
        _ => std::ptr::null_mut(),
    }
}

/// # Safety
/// `name`, `token` and `resources` are NULL or NUL-terminated strings; `logger` and `env` are
/// the host's, valid for the instance's life.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    name: *const c_char,
    token: *const c_char,
    resources: *const c_char,
    _visible: Bool,
    logging_on: Bool,
    event_mode_used: Bool,
    _early_return_allowed: Bool,
    _required_intermediate: *const Vr,
    _n_required_intermediate: usize,
    env: *mut c_void,
    logger: Option<Fmi3Logger>,
    _intermediate_update: *const c_void,
) -> Inst {
    let made = catch_unwind(AssertUnwindSafe(|| {
        let name = unsafe { c_str(name) };
        let log = Logger::new(logger.map_or(LoggerFn::None, LoggerFn::Fmi3), env, name.unwrap_or("?"), logging_on != 0);
        if event_mode_used != 0 {
            log.log(
                Status::Error,
                ERROR,
                "fmi3InstantiateCoSimulation: event mode is not supported (hasEventMode = false)",
            );
            return None;
        }
        let resources = match unsafe { c_str(resources) } {
            Some(p) => resource_path(p, FMI3_ARGUMENT),
            None => Err(format!("{FMI3_ARGUMENT} is NULL: the FMU needs its resources/ folder")),
        };
        Instance::create(Version::Fmi3, name, unsafe { c_str(token) }, resources, log, false)
    }));
    match made {
        Ok(Some(inst)) => Box::into_raw(inst) as Inst,
        _ => std::ptr::null_mut(),
    }
}

/// # Safety
/// `name` is NULL or a NUL-terminated string; `logger` and `env` are the host's.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
    name: *const c_char,
    _token: *const c_char,
    _resources: *const c_char,
    _visible: Bool,
    _logging_on: Bool,
    env: *mut c_void,
    logger: Option<Fmi3Logger>,
    _clock_update: *const c_void,
    _lock: *const c_void,
    _unlock: *const c_void,
) -> Inst {
    unsafe { refuse_instantiation(logger, env, name, "fmi3InstantiateScheduledExecution") }
}

/// # Safety
/// `inst` is NULL or an instance from [`fmi3InstantiateCoSimulation`], freed once.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3FreeInstance(inst: Inst) {
    if inst.is_null() {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: an instance from fmi3InstantiateCoSimulation, freed once (the contract above).
        (*unsafe { Box::from_raw(inst as *mut Instance) }).free();
    }));
}

/// # Safety
/// See the module's contract.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterInitializationMode(
    inst: Inst,
    tolerance_defined: Bool,
    tolerance: f64,
    start: f64,
    stop_defined: Bool,
    stop: f64,
) -> c_int {
    let f = "fmi3EnterInitializationMode";
    unsafe {
        guarded(inst, f, |i| {
            let e = Instance::experiment(
                (tolerance_defined != 0).then_some(tolerance),
                start,
                (stop_defined != 0).then_some(stop),
            );
            i.enter_initialization(f, e)
        })
    }
}

/// # Safety
/// See the module's contract.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3ExitInitializationMode(inst: Inst) -> c_int {
    let f = "fmi3ExitInitializationMode";
    // Without event mode, co-simulation goes straight to step mode.
    unsafe { guarded(inst, f, |i| i.exit_initialization(f)) }
}

/// # Safety
/// See the module's contract.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3Terminate(inst: Inst) -> c_int {
    unsafe { guarded(inst, "fmi3Terminate", |i| i.terminate("fmi3Terminate")) }
}

/// # Safety
/// See the module's contract.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3Reset(inst: Inst) -> c_int {
    unsafe { guarded(inst, "fmi3Reset", |i| i.reset()) }
}

/// A function this FMU does not provide: logs why and returns Error.
///
/// # Safety
/// See the module's contract.
unsafe fn unsupported(inst: Inst, func: &str, why: &str) -> c_int {
    unsafe { guarded(inst, func, |i| i.error(&format!("{func}: {why}"))) }
}

/// # Safety
/// See the module's contract; `vr` holds `nvr` value references and `values` `n` values.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetFloat64(inst: Inst, vr: *const Vr, nvr: usize, values: *mut f64, n: usize) -> c_int {
    let f = "fmi3GetFloat64";
    unsafe { guarded(inst, f, |i| get_values(i, f, Accessor::Float, vr, nvr, values, n, |x| x)) }
}

/// # Safety
/// See the module's contract; `vr` holds `nvr` value references and `values` `n` values.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetInt32(inst: Inst, vr: *const Vr, nvr: usize, values: *mut i32, n: usize) -> c_int {
    let f = "fmi3GetInt32";
    unsafe { guarded(inst, f, |i| get_values(i, f, Accessor::Integer, vr, nvr, values, n, |x| x as i32)) }
}

/// Enumerations (`model`, `integrator`).
///
/// # Safety
/// See the module's contract; `vr` holds `nvr` value references and `values` `n` values.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetInt64(inst: Inst, vr: *const Vr, nvr: usize, values: *mut i64, n: usize) -> c_int {
    let f = "fmi3GetInt64";
    unsafe { guarded(inst, f, |i| get_values(i, f, Accessor::Int64, vr, nvr, values, n, |x| x as i64)) }
}

/// # Safety
/// See the module's contract; `vr` holds `nvr` value references and `values` `n` values.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetFloat64(inst: Inst, vr: *const Vr, nvr: usize, values: *const f64, n: usize) -> c_int {
    let f = "fmi3SetFloat64";
    unsafe { guarded(inst, f, |i| set_values(i, f, Accessor::Float, vr, nvr, values, n, |x| x)) }
}

/// # Safety
/// See the module's contract; `vr` holds `nvr` value references and `values` `n` values.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetInt32(inst: Inst, vr: *const Vr, nvr: usize, values: *const i32, n: usize) -> c_int {
    let f = "fmi3SetInt32";
    unsafe { guarded(inst, f, |i| set_values(i, f, Accessor::Integer, vr, nvr, values, n, |x| x as f64)) }
}

/// Enumerations (`model`, `integrator`). Values beyond ±2^53 cannot be items and are refused as
/// such (they reach the check as the nearest double).
///
/// # Safety
/// See the module's contract; `vr` holds `nvr` value references and `values` `n` values.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetInt64(inst: Inst, vr: *const Vr, nvr: usize, values: *const i64, n: usize) -> c_int {
    let f = "fmi3SetInt64";
    unsafe { guarded(inst, f, |i| set_values(i, f, Accessor::Int64, vr, nvr, values, n, |x| x as f64)) }
}

/// Getters and setters of types this FMU has no variables of: only an empty request is valid.
macro_rules! no_variables {
    ($($name:ident($($arg:ident: $ty:ty),*) $what:literal;)*) => {$(
        /// No variable of this type exists: an empty request is Ok where the call is allowed,
        /// any other an Error.
        ///
        /// # Safety
        /// See the module's contract (no pointer is dereferenced).
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(inst: Inst, _vr: *const Vr, nvr: usize, $($arg: $ty),*) -> c_int {
            $(let _ = $arg;)*
            let func = stringify!($name);
            let set = func.starts_with("fmi3Set");
            unsafe { guarded(inst, func, |i| i.no_variables(func, set, nvr, $what)) }
        }
    )*};
}

no_variables! {
    fmi3GetFloat32(values: *mut f32, n: usize) "Float32";
    fmi3GetInt8(values: *mut i8, n: usize) "Int8";
    fmi3GetUInt8(values: *mut u8, n: usize) "UInt8";
    fmi3GetInt16(values: *mut i16, n: usize) "Int16";
    fmi3GetUInt16(values: *mut u16, n: usize) "UInt16";
    fmi3GetUInt32(values: *mut u32, n: usize) "UInt32";
    fmi3GetUInt64(values: *mut u64, n: usize) "UInt64";
    fmi3GetBoolean(values: *mut Bool, n: usize) "Boolean";
    fmi3GetBinary(sizes: *mut usize, values: *mut *const u8, n: usize) "Binary";
    fmi3GetClock(values: *mut Bool) "Clock";
    fmi3SetFloat32(values: *const f32, n: usize) "Float32";
    fmi3SetInt8(values: *const i8, n: usize) "Int8";
    fmi3SetUInt8(values: *const u8, n: usize) "UInt8";
    fmi3SetInt16(values: *const i16, n: usize) "Int16";
    fmi3SetUInt16(values: *const u16, n: usize) "UInt16";
    fmi3SetUInt32(values: *const u32, n: usize) "UInt32";
    fmi3SetUInt64(values: *const u64, n: usize) "UInt64";
    fmi3SetBoolean(values: *const Bool, n: usize) "Boolean";
    fmi3SetBinary(sizes: *const usize, values: *const *const u8, n: usize) "Binary";
    fmi3SetClock(values: *const Bool) "Clock";
}

/// # Safety
/// See the module's contract; `vr` holds `nvr` value references and `values` `n` pointers. The
/// strings returned stay valid until the next call on this instance.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetString(
    inst: Inst,
    vr: *const Vr,
    nvr: usize,
    values: *mut *const c_char,
    n: usize,
) -> c_int {
    let f = "fmi3GetString";
    unsafe {
        guarded(inst, f, |i| {
            if n != nvr || n > i.max_request() {
                return i.error(&format!("{f}: nValues {n} for {nvr} scalar strings (at most {})", i.max_request()));
            }
            let (Some(vrs), Some(out)) = (slice(vr, nvr), slice_mut(values, n)) else {
                return i.error(&format!("{f}: valueReferences or values is NULL"));
            };
            match i.get_strings(f, vrs) {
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
/// See the module's contract; `vr` holds `nvr` value references and `values` `n` strings.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetString(
    inst: Inst,
    vr: *const Vr,
    nvr: usize,
    values: *const *const c_char,
    n: usize,
) -> c_int {
    let f = "fmi3SetString";
    unsafe {
        guarded(inst, f, |i| {
            if n != nvr || n > i.max_request() {
                return i.error(&format!("{f}: nValues {n} for {nvr} scalar strings (at most {})", i.max_request()));
            }
            let (Some(vrs), Some(ptrs)) = (slice(vr, nvr), slice(values, n)) else {
                return i.error(&format!("{f}: valueReferences or values is NULL"));
            };
            let v: Option<Vec<&str>> = ptrs.iter().map(|&p| c_str(p)).collect();
            match v {
                Some(v) => i.set_strings(f, vrs, &v),
                None => i.error(&format!("{f}: a value is NULL or not UTF-8")),
            }
        })
    }
}

/// The inputs an output depends on directly, as value references.
fn output_dependencies(i: &mut Instance, func: &str, vr: Vr) -> Result<Vec<Vr>, Status> {
    let Some(v) = i.vars.iter().find(|v| v.vr == vr).cloned() else {
        return Err(i.error(&format!("{func}: no variable with value reference {vr}")));
    };
    if v.causality != Causality::Output {
        return Err(i.error(&format!("{func}: {} is not an output", v.name)));
    }
    let deps = i.model.dependencies(v.field);
    Ok(i.vars.iter().filter(|w| w.causality == Causality::Input && deps.contains(&w.field)).map(|w| w.vr).collect())
}

/// # Safety
/// See the module's contract; `n` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(inst: Inst, vr: Vr, n: *mut usize) -> c_int {
    let func = "fmi3GetNumberOfVariableDependencies";
    unsafe {
        guarded(inst, func, |i| {
            if n.is_null() {
                return i.error(&format!("{func}: nDependencies is NULL"));
            }
            match output_dependencies(i, func, vr) {
                Ok(d) => {
                    *n = d.len();
                    Status::Ok
                }
                Err(s) => s,
            }
        })
    }
}

/// # Safety
/// See the module's contract; the four arrays hold `n` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetVariableDependencies(
    inst: Inst,
    dependent: Vr,
    element_of_dependent: *mut usize,
    independents: *mut Vr,
    element_of_independents: *mut usize,
    kinds: *mut c_int,
    n: usize,
) -> c_int {
    let func = "fmi3GetVariableDependencies";
    unsafe {
        guarded(inst, func, |i| {
            let deps = match output_dependencies(i, func, dependent) {
                Ok(d) => d,
                Err(s) => return s,
            };
            if n != deps.len() {
                return i.error(&format!("{func}: nDependencies {n} is not {}", deps.len()));
            }
            let arrays = (
                slice_mut(element_of_dependent, n),
                slice_mut(independents, n),
                slice_mut(element_of_independents, n),
                slice_mut(kinds, n),
            );
            let (Some(ed), Some(ind), Some(ei), Some(k)) = arrays else {
                return i.error(&format!("{func}: an array argument is NULL"));
            };
            const DEPENDENT: c_int = 5;
            for (j, vr) in deps.iter().enumerate() {
                ed[j] = 0;
                ind[j] = *vr;
                ei[j] = 0;
                k[j] = DEPENDENT;
            }
            Status::Ok
        })
    }
}

/// # Safety
/// See the module's contract; `state` is NULL or writable, `*state` NULL or a state made here.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetFMUState(inst: Inst, state: *mut *mut c_void) -> c_int {
    let f = "fmi3GetFMUState";
    unsafe { guarded(inst, f, |i| states::get(i, f, state)) }
}

/// # Safety
/// See the module's contract; `state` is NULL or a state made here.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetFMUState(inst: Inst, state: *mut c_void) -> c_int {
    let f = "fmi3SetFMUState";
    unsafe { guarded(inst, f, |i| states::set(i, f, state)) }
}

/// # Safety
/// See the module's contract; `state` is NULL or points to NULL or a state made here.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3FreeFMUState(inst: Inst, state: *mut *mut c_void) -> c_int {
    unsafe { guarded(inst, "fmi3FreeFMUState", |_| states::free::<crate::Exported>(state)) }
}

/// # Safety
/// See the module's contract; `state` is NULL or a state made here, `size` NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SerializedFMUStateSize(inst: Inst, state: *mut c_void, size: *mut usize) -> c_int {
    let f = "fmi3SerializedFMUStateSize";
    unsafe { guarded(inst, f, |i| states::size(i, f, state, size)) }
}

/// # Safety
/// See the module's contract; `state` is NULL or a state made here, `bytes` has `size` bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SerializeFMUState(inst: Inst, state: *mut c_void, bytes: *mut u8, size: usize) -> c_int {
    let f = "fmi3SerializeFMUState";
    unsafe { guarded(inst, f, |i| states::serialize(i, f, state, bytes, size)) }
}

/// # Safety
/// See the module's contract; `bytes` holds `size` bytes; `state` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3DeserializeFMUState(
    inst: Inst,
    bytes: *const u8,
    size: usize,
    state: *mut *mut c_void,
) -> c_int {
    let f = "fmi3DeserializeFMUState";
    unsafe { guarded(inst, f, |i| states::deserialize(i, f, bytes, size, state)) }
}

/// # Safety
/// See the module's contract; each array holds as many elements as its count.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetDirectionalDerivative(
    inst: Inst,
    unknowns: *const Vr,
    n_unknowns: usize,
    knowns: *const Vr,
    n_knowns: usize,
    seed: *const f64,
    n_seed: usize,
    sensitivity: *mut f64,
    n_sensitivity: usize,
) -> c_int {
    let func = "fmi3GetDirectionalDerivative";
    unsafe {
        guarded(inst, func, |i| {
            let max = i.max_request();
            if [n_unknowns, n_knowns, n_seed, n_sensitivity].iter().any(|&n| n > max) {
                return i.error(&format!("{func}: more than {max} unknowns, knowns or values at once"));
            }
            let (Some(u), Some(k), Some(s)) =
                (slice(unknowns, n_unknowns), slice(knowns, n_knowns), slice(seed, n_seed))
            else {
                return i.error(&format!("{func}: an array argument is NULL"));
            };
            if sensitivity.is_null() && n_sensitivity > 0 {
                return i.error(&format!("{func}: sensitivity is NULL"));
            }
            match i.directional_derivative(func, u, k, s, n_sensitivity) {
                Ok(values) => {
                    slice_mut(sensitivity, n_sensitivity).expect("checked above").copy_from_slice(&values);
                    Status::Ok
                }
                Err(s) => s,
            }
        })
    }
}

/// # Safety
/// See the module's contract (no pointer is dereferenced).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetAdjointDerivative(
    inst: Inst,
    _unknowns: *const Vr,
    _n_unknowns: usize,
    _knowns: *const Vr,
    _n_knowns: usize,
    _seed: *const f64,
    _n_seed: usize,
    _sensitivity: *mut f64,
    _n_sensitivity: usize,
) -> c_int {
    unsafe {
        unsupported(
            inst,
            "fmi3GetAdjointDerivative",
            "not provided (providesAdjointDerivatives = false); use fmi3GetDirectionalDerivative",
        )
    }
}

/// # Safety
/// See the module's contract.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterConfigurationMode(inst: Inst) -> c_int {
    unsafe { unsupported(inst, "fmi3EnterConfigurationMode", "this FMU has no structural parameters") }
}

/// # Safety
/// See the module's contract.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3ExitConfigurationMode(inst: Inst) -> c_int {
    unsafe { unsupported(inst, "fmi3ExitConfigurationMode", "this FMU has no structural parameters") }
}

/// Functions of features this FMU does not have: each logs why and returns Error.
macro_rules! not_provided {
    ($($name:ident($($arg:ident: $ty:ty),*) $why:literal;)*) => {$(
        /// Not provided: logs why and returns Error.
        ///
        /// # Safety
        /// See the module's contract (no pointer is dereferenced).
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(inst: Inst, $($arg: $ty),*) -> c_int {
            $(let _ = $arg;)*
            unsafe { unsupported(inst, stringify!($name), $why) }
        }
    )*};
}

not_provided! {
    fmi3GetIntervalDecimal(vr: *const Vr, n: usize, intervals: *mut f64, qualifiers: *mut c_int) "this FMU has no clocks";
    fmi3GetIntervalFraction(vr: *const Vr, n: usize, counters: *mut u64, resolutions: *mut u64, qualifiers: *mut c_int) "this FMU has no clocks";
    fmi3GetShiftDecimal(vr: *const Vr, n: usize, shifts: *mut f64) "this FMU has no clocks";
    fmi3GetShiftFraction(vr: *const Vr, n: usize, counters: *mut u64, resolutions: *mut u64) "this FMU has no clocks";
    fmi3SetIntervalDecimal(vr: *const Vr, n: usize, intervals: *const f64) "this FMU has no clocks";
    fmi3SetIntervalFraction(vr: *const Vr, n: usize, counters: *const u64, resolutions: *const u64) "this FMU has no clocks";
    fmi3SetShiftDecimal(vr: *const Vr, n: usize, shifts: *const f64) "this FMU has no clocks";
    fmi3SetShiftFraction(vr: *const Vr, n: usize, counters: *const u64, resolutions: *const u64) "this FMU has no clocks";
    fmi3ActivateModelPartition(clock: Vr, time: f64) "this FMU has no clocks";
    fmi3EvaluateDiscreteStates() "this FMU has no discrete states (providesEvaluateDiscreteStates = false)";
    fmi3EnterStepMode() "without event mode the FMU is in step mode after fmi3ExitInitializationMode";
    fmi3GetOutputDerivatives(vr: *const Vr, n: usize, orders: *const i32, values: *mut f64, nv: usize) "not provided (maxOutputDerivativeOrder = 0)";
}

/// # Safety
/// See the module's contract; the four output arguments are NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3DoStep(
    inst: Inst,
    point: f64,
    h: f64,
    _no_set_prior: Bool,
    event_handling_needed: *mut Bool,
    terminate: *mut Bool,
    early_return: *mut Bool,
    last_successful_time: *mut f64,
) -> c_int {
    let f = "fmi3DoStep";
    unsafe {
        guarded(inst, f, |i| {
            if event_handling_needed.is_null()
                || terminate.is_null()
                || early_return.is_null()
                || last_successful_time.is_null()
            {
                return i.error(&format!("{f}: an output argument is NULL"));
            }
            let s = i.do_step(f, point, h);
            // SAFETY: checked non-null above; the host owns these.
            *event_handling_needed = 0;
            *early_return = 0;
            *terminate = i.terminated as Bool;
            *last_successful_time = i.time();
            s
        })
    }
}

// Model Exchange (FMI 3.0 section 3): the shared layer's `exchange` functions.

/// # Safety
/// See the module's contract.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterEventMode(inst: Inst) -> c_int {
    let f = "fmi3EnterEventMode";
    unsafe { guarded(inst, f, |i| i.enter_event_mode(f)) }
}

/// # Safety
/// See the module's contract; the six output arguments are NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
    inst: Inst,
    discrete_states_need_update: *mut Bool,
    terminate: *mut Bool,
    nominals_changed: *mut Bool,
    values_changed: *mut Bool,
    next_event_time_defined: *mut Bool,
    next_event_time: *mut f64,
) -> c_int {
    let f = "fmi3UpdateDiscreteStates";
    unsafe {
        guarded(inst, f, |i| {
            let flags =
                [discrete_states_need_update, terminate, nominals_changed, values_changed, next_event_time_defined];
            if flags.iter().any(|p| p.is_null()) || next_event_time.is_null() {
                return i.error(&format!("{f}: an output argument is NULL"));
            }
            match i.new_discrete_states(f) {
                Ok(u) => {
                    // SAFETY: checked non-null above; the host owns these.
                    for p in flags {
                        *p = 0;
                    }
                    *terminate = Bool::from(u.terminate);
                    *next_event_time = 0.0;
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
pub unsafe extern "C" fn fmi3EnterContinuousTimeMode(inst: Inst) -> c_int {
    let f = "fmi3EnterContinuousTimeMode";
    unsafe { guarded(inst, f, |i| i.enter_continuous_time_mode(f)) }
}

/// # Safety
/// See the module's contract; `enter_event_mode` and `terminate` are NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3CompletedIntegratorStep(
    inst: Inst,
    _no_set_prior: Bool,
    enter_event_mode: *mut Bool,
    terminate: *mut Bool,
) -> c_int {
    let f = "fmi3CompletedIntegratorStep";
    unsafe {
        guarded(inst, f, |i| {
            if enter_event_mode.is_null() || terminate.is_null() {
                return i.error(&format!("{f}: enterEventMode or terminateSimulation is NULL"));
            }
            match i.completed_integrator_step(f) {
                Ok(u) => {
                    *enter_event_mode = 0;
                    *terminate = Bool::from(u.terminate);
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
pub unsafe extern "C" fn fmi3SetTime(inst: Inst, time: f64) -> c_int {
    let f = "fmi3SetTime";
    unsafe { guarded(inst, f, |i| i.set_time(f, time)) }
}

/// # Safety
/// See the module's contract; `x` holds `n` values.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetContinuousStates(inst: Inst, x: *const f64, n: usize) -> c_int {
    let f = "fmi3SetContinuousStates";
    unsafe {
        guarded(inst, f, |i| {
            if n > i.max_request() {
                return i.error(&format!("{f}: {n} states: this FMU has far fewer"));
            }
            match slice(x, n) {
                Some(x) => i.set_continuous_states(f, x),
                None => i.error(&format!("{f}: continuousStates is NULL")),
            }
        })
    }
}

/// One of the state-vector reads into the host's array `out` of `n` values.
unsafe fn read_continuous(inst: Inst, f: &str, what: Quantity, out: *mut f64, n: usize) -> c_int {
    unsafe {
        guarded(inst, f, |i| {
            if n > i.max_request() {
                return i.error(&format!("{f}: {n} values: this FMU has far fewer"));
            }
            if out.is_null() && n > 0 {
                return i.error(&format!("{f}: the array is NULL"));
            }
            match i.get_continuous(f, what, n) {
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
pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives(inst: Inst, derivatives: *mut f64, n: usize) -> c_int {
    unsafe { read_continuous(inst, "fmi3GetContinuousStateDerivatives", Quantity::Derivatives, derivatives, n) }
}

/// # Safety
/// See the module's contract; `indicators` holds `n` values.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetEventIndicators(inst: Inst, indicators: *mut f64, n: usize) -> c_int {
    unsafe { read_continuous(inst, "fmi3GetEventIndicators", Quantity::EventIndicators, indicators, n) }
}

/// # Safety
/// See the module's contract; `x` holds `n` values.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetContinuousStates(inst: Inst, x: *mut f64, n: usize) -> c_int {
    unsafe { read_continuous(inst, "fmi3GetContinuousStates", Quantity::States, x, n) }
}

/// # Safety
/// See the module's contract; `nominals` holds `n` values.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates(inst: Inst, nominals: *mut f64, n: usize) -> c_int {
    unsafe { read_continuous(inst, "fmi3GetNominalsOfContinuousStates", Quantity::Nominals, nominals, n) }
}

/// The number of states (`states`) or event indicators into `n`.
unsafe fn exchange_size(inst: Inst, f: &str, states: bool, n: *mut usize) -> c_int {
    unsafe {
        guarded(inst, f, |i| {
            if n.is_null() {
                return i.error(&format!("{f}: the output argument is NULL"));
            }
            match i.exchange_sizes(f) {
                Ok((nx, nz)) => {
                    *n = if states { nx } else { nz };
                    Status::Ok
                }
                Err(s) => s,
            }
        })
    }
}

/// # Safety
/// See the module's contract; `n` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(inst: Inst, n: *mut usize) -> c_int {
    unsafe { exchange_size(inst, "fmi3GetNumberOfContinuousStates", true, n) }
}

/// # Safety
/// See the module's contract; `n` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(inst: Inst, n: *mut usize) -> c_int {
    unsafe { exchange_size(inst, "fmi3GetNumberOfEventIndicators", false, n) }
}
