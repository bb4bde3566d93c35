//! The FMI 3.0 C ABI: all 75 functions of fmi3Functions.h. Co-simulation is implemented; Model
//! Exchange, Scheduled Execution, clocks, configuration mode and event mode log why they are not
//! available and return fmi3Error (they are declared absent in modelDescription.xml).

// The safety contract of every export is the FMI 3.0 standard's; each one checks what can be
// checked (NULL, call order) before use.
#![allow(clippy::missing_safety_doc)]

use std::ffi::{c_char, c_int, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};

use crate::instance::{
    Fmi3Logger, Instance, Logger, LoggerFn, Phase, Status, c_str, guarded, slice, slice_mut, states,
};
use crate::variables::{Causality, Type, Version, dependencies};

type Inst = *mut c_void;
type Vr = u32;
/// C `bool`: taken as a byte so that a host's non-0/1 value is not undefined behaviour.
type Bool = u8;

fn st(s: Status) -> c_int {
    s as c_int
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    c"3.0".as_ptr()
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetDebugLogging(
    inst: Inst,
    on: Bool,
    n: usize,
    categories: *const *const c_char,
) -> c_int {
    guarded(inst, "fmi3SetDebugLogging", st(Status::Error), |i| {
        let Some(cats) = (unsafe { slice(categories, n) }) else {
            return st(i.error("fmi3SetDebugLogging: categories is NULL"));
        };
        let names: Option<Vec<&str>> = cats.iter().map(|&p| unsafe { c_str(p) }).collect();
        match names {
            Some(names) => st(i.set_debug_logging(on != 0, &names)),
            None => st(i.error("fmi3SetDebugLogging: a category is NULL or not UTF-8")),
        }
    })
}

fn refuse_instantiation(logger: Option<Fmi3Logger>, env: *mut c_void, name: *const c_char, what: &str) -> Inst {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        let name = unsafe { c_str(name) }.unwrap_or("?");
        let log = Logger::new(logger.map_or(LoggerFn::None, LoggerFn::Fmi3), env, name, true);
        log.log(Status::Error, 3, &format!("{what}: this FMU supports co-simulation only"));
    }));
    std::ptr::null_mut()
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3InstantiateModelExchange(
    name: *const c_char,
    _token: *const c_char,
    _resources: *const c_char,
    _visible: Bool,
    _logging_on: Bool,
    env: *mut c_void,
    logger: Option<Fmi3Logger>,
) -> Inst {
    refuse_instantiation(logger, env, name, "fmi3InstantiateModelExchange")
}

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
                3,
                "fmi3InstantiateCoSimulation: event mode is not supported (hasEventMode = false)",
            );
            return None;
        }
        let resources = match unsafe { c_str(resources) } {
            Some(p) if !p.is_empty() => Ok(std::path::PathBuf::from(p)),
            _ => Err("resourcePath is NULL or empty: the FMU needs its resources/ folder".to_string()),
        };
        Instance::create(Version::Fmi3, name, unsafe { c_str(token) }, resources, log)
    }));
    match made {
        Ok(Some(inst)) => Box::into_raw(inst) as Inst,
        _ => std::ptr::null_mut(),
    }
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3InstantiateScheduledExecution(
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
    refuse_instantiation(logger, env, name, "fmi3InstantiateScheduledExecution")
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3FreeInstance(inst: Inst) {
    if inst.is_null() {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: an instance from fmi3InstantiateCoSimulation, freed once (FMI contract).
        drop(unsafe { Box::from_raw(inst as *mut Instance) });
    }));
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3EnterInitializationMode(
    inst: Inst,
    tolerance_defined: Bool,
    tolerance: f64,
    start: f64,
    stop_defined: Bool,
    stop: f64,
) -> c_int {
    guarded(inst, "fmi3EnterInitializationMode", st(Status::Error), |i| {
        if !i.allowed("fmi3EnterInitializationMode", &[Phase::Instantiated]) {
            return st(Status::Error);
        }
        st(i.enter_initialization(
            (tolerance_defined != 0).then_some(tolerance),
            start,
            (stop_defined != 0).then_some(stop),
        ))
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3ExitInitializationMode(inst: Inst) -> c_int {
    guarded(inst, "fmi3ExitInitializationMode", st(Status::Error), |i| {
        if !i.allowed("fmi3ExitInitializationMode", &[Phase::Initialization]) {
            return st(Status::Error);
        }
        // Without event mode, co-simulation goes straight to step mode.
        st(i.exit_initialization())
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3Terminate(inst: Inst) -> c_int {
    guarded(inst, "fmi3Terminate", st(Status::Error), |i| {
        if !i.allowed("fmi3Terminate", &[Phase::Stepping, Phase::Discarded]) {
            return st(Status::Error);
        }
        i.phase = Phase::Terminated;
        st(Status::Ok)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3Reset(inst: Inst) -> c_int {
    guarded(inst, "fmi3Reset", st(Status::Error), |i| st(i.reset()))
}

fn unsupported(inst: Inst, func: &str, why: &str) -> c_int {
    guarded(inst, func, st(Status::Error), |i| st(i.error(&format!("{func}: {why}"))))
}

unsafe fn get_f(
    inst: Inst,
    func: &str,
    ty: Type,
    vr: *const Vr,
    nvr: usize,
    n_values: usize,
    write: impl FnOnce(&[f64]) -> bool,
) -> c_int {
    guarded(inst, func, st(Status::Error), |i| {
        let Some(vrs) = (unsafe { slice(vr, nvr) }) else {
            return st(i.error(&format!("{func}: valueReferences is NULL")));
        };
        let mut buf = vec![0.0; n_values];
        let s = i.get(func, ty, vrs, &mut buf);
        if s == Status::Ok && !write(&buf) {
            return st(i.error(&format!("{func}: values is NULL")));
        }
        st(s)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetFloat64(inst: Inst, vr: *const Vr, nvr: usize, values: *mut f64, n: usize) -> c_int {
    unsafe {
        get_f(inst, "fmi3GetFloat64", Type::Float, vr, nvr, n, |b| match slice_mut(values, n) {
            Some(out) => {
                out.copy_from_slice(b);
                true
            }
            None => false,
        })
    }
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetInt32(inst: Inst, vr: *const Vr, nvr: usize, values: *mut i32, n: usize) -> c_int {
    unsafe {
        get_f(inst, "fmi3GetInt32", Type::Int, vr, nvr, n, |b| match slice_mut(values, n) {
            Some(out) => {
                for (o, v) in out.iter_mut().zip(b) {
                    *o = *v as i32;
                }
                true
            }
            None => false,
        })
    }
}

unsafe fn set_f(inst: Inst, func: &str, ty: Type, vr: *const Vr, nvr: usize, values: Option<Vec<f64>>) -> c_int {
    guarded(inst, func, st(Status::Error), |i| {
        let (Some(vrs), Some(v)) = (unsafe { slice(vr, nvr) }, values) else {
            return st(i.error(&format!("{func}: valueReferences or values is NULL")));
        };
        st(i.set(func, ty, vrs, &v))
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetFloat64(inst: Inst, vr: *const Vr, nvr: usize, values: *const f64, n: usize) -> c_int {
    unsafe { set_f(inst, "fmi3SetFloat64", Type::Float, vr, nvr, slice(values, n).map(|s| s.to_vec())) }
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetInt32(inst: Inst, vr: *const Vr, nvr: usize, values: *const i32, n: usize) -> c_int {
    let v = unsafe { slice(values, n) }.map(|s| s.iter().map(|&x| x as f64).collect());
    unsafe { set_f(inst, "fmi3SetInt32", Type::Int, vr, nvr, v) }
}

/// Getters and setters of types this FMU has no variables of.
macro_rules! no_variables {
    ($($name:ident($($arg:ident: $ty:ty),*) $what:literal;)*) => {$(
        #[unsafe(no_mangle)]
        pub extern "C" fn $name(inst: Inst, _vr: *const Vr, nvr: usize, $($arg: $ty),*) -> c_int {
            $(let _ = $arg;)*
            let func = stringify!($name);
            guarded(inst, func, st(Status::Error), |i| {
                if nvr == 0 { st(Status::Ok) } else { st(i.error(&format!("{func}: this FMU has no {} variables", $what))) }
            })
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
    fmi3GetInt64(values: *mut i64, n: usize) "Int64";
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
    fmi3SetInt64(values: *const i64, n: usize) "Int64";
    fmi3SetUInt64(values: *const u64, n: usize) "UInt64";
    fmi3SetBoolean(values: *const Bool, n: usize) "Boolean";
    fmi3SetBinary(sizes: *const usize, values: *const *const u8, n: usize) "Binary";
    fmi3SetClock(values: *const Bool) "Clock";
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetString(
    inst: Inst,
    vr: *const Vr,
    nvr: usize,
    values: *mut *const c_char,
    n: usize,
) -> c_int {
    guarded(inst, "fmi3GetString", st(Status::Error), |i| {
        let (Some(vrs), Some(out)) = (unsafe { (slice(vr, nvr), slice_mut(values, n)) }) else {
            return st(i.error("fmi3GetString: valueReferences or values is NULL"));
        };
        if n != nvr {
            return st(i.error(&format!("fmi3GetString: nValues {n} for {nvr} scalar strings")));
        }
        match i.get_strings("fmi3GetString", vrs) {
            Ok(ptrs) => {
                out.copy_from_slice(&ptrs);
                st(Status::Ok)
            }
            Err(s) => st(s),
        }
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetString(
    inst: Inst,
    vr: *const Vr,
    nvr: usize,
    values: *const *const c_char,
    n: usize,
) -> c_int {
    guarded(inst, "fmi3SetString", st(Status::Error), |i| {
        let (Some(vrs), Some(ptrs)) = (unsafe { (slice(vr, nvr), slice(values, n)) }) else {
            return st(i.error("fmi3SetString: valueReferences or values is NULL"));
        };
        if n != nvr {
            return st(i.error(&format!("fmi3SetString: nValues {n} for {nvr} scalar strings")));
        }
        let v: Option<Vec<&str>> = ptrs.iter().map(|&p| unsafe { c_str(p) }).collect();
        match v {
            Some(v) => st(i.set_strings("fmi3SetString", vrs, &v)),
            None => st(i.error("fmi3SetString: a value is NULL or not UTF-8")),
        }
    })
}

/// The inputs an output depends on directly, as value references.
fn output_dependencies(i: &mut Instance, func: &str, vr: Vr) -> Result<Vec<Vr>, c_int> {
    let Some(v) = i.vars.iter().find(|v| v.vr == vr).cloned() else {
        return Err(st(i.error(&format!("{func}: no variable with value reference {vr}"))));
    };
    if v.causality != Causality::Output {
        return Err(st(i.error(&format!("{func}: {} is not an output", v.name))));
    }
    let deps = dependencies(&i.model.setup, v.field);
    Ok(i.vars.iter().filter(|w| w.causality == Causality::Input && deps.contains(&w.field)).map(|w| w.vr).collect())
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(inst: Inst, vr: Vr, n: *mut usize) -> c_int {
    let func = "fmi3GetNumberOfVariableDependencies";
    guarded(inst, func, st(Status::Error), |i| {
        if n.is_null() {
            return st(i.error(&format!("{func}: nDependencies is NULL")));
        }
        match output_dependencies(i, func, vr) {
            Ok(d) => {
                unsafe { *n = d.len() };
                st(Status::Ok)
            }
            Err(s) => s,
        }
    })
}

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
    guarded(inst, func, st(Status::Error), |i| {
        let deps = match output_dependencies(i, func, dependent) {
            Ok(d) => d,
            Err(s) => return s,
        };
        if n != deps.len() {
            return st(i.error(&format!("{func}: nDependencies {n} is not {}", deps.len())));
        }
        let arrays = unsafe {
            (
                slice_mut(element_of_dependent, n),
                slice_mut(independents, n),
                slice_mut(element_of_independents, n),
                slice_mut(kinds, n),
            )
        };
        let (Some(ed), Some(ind), Some(ei), Some(k)) = arrays else {
            return st(i.error(&format!("{func}: an array argument is NULL")));
        };
        const DEPENDENT: c_int = 5;
        for (j, vr) in deps.iter().enumerate() {
            ed[j] = 0;
            ind[j] = *vr;
            ei[j] = 0;
            k[j] = DEPENDENT;
        }
        st(Status::Ok)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetFMUState(inst_ptr: Inst, state: *mut *mut c_void) -> c_int {
    let f = "fmi3GetFMUState";
    guarded(inst_ptr, f, st(Status::Error), |inst| st(unsafe { states::get(inst, f, state) }))
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetFMUState(inst_ptr: Inst, state: *mut c_void) -> c_int {
    let f = "fmi3SetFMUState";
    guarded(inst_ptr, f, st(Status::Error), |inst| st(unsafe { states::set(inst, f, state) }))
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3FreeFMUState(inst_ptr: Inst, state: *mut *mut c_void) -> c_int {
    guarded(inst_ptr, "fmi3FreeFMUState", st(Status::Error), |_| st(unsafe { states::free(state) }))
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SerializedFMUStateSize(inst_ptr: Inst, state: *mut c_void, size: *mut usize) -> c_int {
    let f = "fmi3SerializedFMUStateSize";
    guarded(inst_ptr, f, st(Status::Error), |inst| st(unsafe { states::size(inst, f, state, size) }))
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SerializeFMUState(
    inst_ptr: Inst,
    state: *mut c_void,
    bytes: *mut u8,
    size: usize,
) -> c_int {
    let f = "fmi3SerializeFMUState";
    guarded(inst_ptr, f, st(Status::Error), |inst| st(unsafe { states::serialize(inst, f, state, bytes, size) }))
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3DeserializeFMUState(
    inst_ptr: Inst,
    bytes: *const u8,
    size: usize,
    state: *mut *mut c_void,
) -> c_int {
    let f = "fmi3DeserializeFMUState";
    guarded(inst_ptr, f, st(Status::Error), |inst| st(unsafe { states::deserialize(inst, f, bytes, size, state) }))
}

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
    guarded(inst, func, st(Status::Error), |i| {
        let parts = unsafe {
            (
                slice(unknowns, n_unknowns),
                slice(knowns, n_knowns),
                slice(seed, n_seed),
                slice_mut(sensitivity, n_sensitivity),
            )
        };
        let (Some(u), Some(k), Some(s), Some(out)) = parts else {
            return st(i.error(&format!("{func}: an array argument is NULL")));
        };
        st(i.directional_derivative(func, u, k, s, out))
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetAdjointDerivative(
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
    unsupported(
        inst,
        "fmi3GetAdjointDerivative",
        "not provided (providesAdjointDerivatives = false); use fmi3GetDirectionalDerivative",
    )
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3EnterConfigurationMode(inst: Inst) -> c_int {
    unsupported(inst, "fmi3EnterConfigurationMode", "this FMU has no structural parameters")
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3ExitConfigurationMode(inst: Inst) -> c_int {
    unsupported(inst, "fmi3ExitConfigurationMode", "this FMU has no structural parameters")
}

macro_rules! no_clocks {
    ($($name:ident($($arg:ident: $ty:ty),*);)*) => {$(
        #[unsafe(no_mangle)]
        pub extern "C" fn $name(inst: Inst, $($arg: $ty),*) -> c_int {
            $(let _ = $arg;)*
            unsupported(inst, stringify!($name), "this FMU has no clocks")
        }
    )*};
}

no_clocks! {
    fmi3GetIntervalDecimal(vr: *const Vr, n: usize, intervals: *mut f64, qualifiers: *mut c_int);
    fmi3GetIntervalFraction(vr: *const Vr, n: usize, counters: *mut u64, resolutions: *mut u64, qualifiers: *mut c_int);
    fmi3GetShiftDecimal(vr: *const Vr, n: usize, shifts: *mut f64);
    fmi3GetShiftFraction(vr: *const Vr, n: usize, counters: *mut u64, resolutions: *mut u64);
    fmi3SetIntervalDecimal(vr: *const Vr, n: usize, intervals: *const f64);
    fmi3SetIntervalFraction(vr: *const Vr, n: usize, counters: *const u64, resolutions: *const u64);
    fmi3SetShiftDecimal(vr: *const Vr, n: usize, shifts: *const f64);
    fmi3SetShiftFraction(vr: *const Vr, n: usize, counters: *const u64, resolutions: *const u64);
    fmi3ActivateModelPartition(clock: Vr, time: f64);
}

macro_rules! no_event_mode {
    ($($name:ident($($arg:ident: $ty:ty),*) $why:literal;)*) => {$(
        #[unsafe(no_mangle)]
        pub extern "C" fn $name(inst: Inst, $($arg: $ty),*) -> c_int {
            $(let _ = $arg;)*
            unsupported(inst, stringify!($name), $why)
        }
    )*};
}

no_event_mode! {
    fmi3EnterEventMode() "event mode is not supported (hasEventMode = false)";
    fmi3EvaluateDiscreteStates() "this FMU has no discrete states";
    fmi3UpdateDiscreteStates(a: *mut Bool, b: *mut Bool, c: *mut Bool, d: *mut Bool, e: *mut Bool, f: *mut f64) "event mode is not supported (hasEventMode = false)";
    fmi3EnterContinuousTimeMode() "model exchange is not supported";
    fmi3CompletedIntegratorStep(a: Bool, b: *mut Bool, c: *mut Bool) "model exchange is not supported";
    fmi3SetTime(t: f64) "model exchange is not supported";
    fmi3SetContinuousStates(x: *const f64, n: usize) "model exchange is not supported";
    fmi3GetContinuousStateDerivatives(x: *mut f64, n: usize) "model exchange is not supported";
    fmi3GetEventIndicators(x: *mut f64, n: usize) "model exchange is not supported";
    fmi3GetContinuousStates(x: *mut f64, n: usize) "model exchange is not supported";
    fmi3GetNominalsOfContinuousStates(x: *mut f64, n: usize) "model exchange is not supported";
    fmi3GetNumberOfEventIndicators(n: *mut usize) "model exchange is not supported";
    fmi3GetNumberOfContinuousStates(n: *mut usize) "model exchange is not supported";
    fmi3EnterStepMode() "without event mode the FMU is in step mode after fmi3ExitInitializationMode";
    fmi3GetOutputDerivatives(vr: *const Vr, n: usize, orders: *const i32, values: *mut f64, nv: usize) "not provided (maxOutputDerivativeOrder = 0)";
}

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
    guarded(inst, "fmi3DoStep", st(Status::Error), |i| {
        if event_handling_needed.is_null()
            || terminate.is_null()
            || early_return.is_null()
            || last_successful_time.is_null()
        {
            return st(i.error("fmi3DoStep: an output argument is NULL"));
        }
        let s = i.do_step("fmi3DoStep", point, h);
        // SAFETY: checked non-null above; the host owns these.
        unsafe {
            *event_handling_needed = 0;
            *early_return = 0;
            *terminate = i.terminated as Bool;
            *last_successful_time = i.time();
        }
        st(s)
    })
}
