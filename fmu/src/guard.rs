//! The boundary with the host: the guard every exported function runs its body in, and the
//! checked conversions of host pointers (strings, arrays) to Rust values. Counts the host passes
//! are checked against the variable table before anything is allocated or copied, and every
//! copy happens inside the guard.

use std::ffi::{CStr, c_char, c_int, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};

use crate::instance::{Instance, Phase};
use crate::logger::{CALLS, ERROR, Status};
use crate::model_interface::{Accessor, FmuModel};

// A build with panic = "abort" would turn every guard below into a crash of the host.
#[cfg(panic = "abort")]
compile_error!("tiltpad-fmu must be built with panic = \"unwind\": its guards catch panics at the FMI boundary");

/// Run an exported function's body on its instance: null check, panic guard, error logging, and
/// the one rule for errors: a call that returns Error (or panics) leaves the instance in the
/// [`Phase::Error`] state, from which FMI allows only getters (for diagnosis), restoring an FMU
/// state saved before, Reset and FreeInstance (FMI 2.0.4 section 2.1.3; FMI 3.0 section 2.2.3),
/// and in FMI 2 GetFMUstate (section 4.2.4); the phase it left is kept in `before_error`.
///
/// # Safety
/// `ptr` is NULL or an instance returned by this library's instantiate functions and not yet
/// freed; one instance is used by one thread at a time (the FMI contract). Whatever pointers the
/// body dereferences are the caller's to vouch for.
pub unsafe fn guarded<M: FmuModel>(
    ptr: *mut c_void,
    func: &str,
    body: impl FnOnce(&mut Instance<M>) -> Status,
) -> c_int {
    if ptr.is_null() {
        return Status::Error as c_int;
    }
    // SAFETY: see the function's contract.
    let inst = unsafe { &mut *(ptr as *mut Instance<M>) };
    if inst.log.on && inst.log.categories[CALLS] {
        inst.log.log(Status::Ok, CALLS, func);
    }
    let status = match catch_unwind(AssertUnwindSafe(|| body(&mut *inst))) {
        Ok(s) => s,
        Err(p) => {
            let what = p
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| p.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".into());
            inst.log.log(Status::Error, ERROR, &format!("{func}: internal error ({what})"));
            Status::Error
        }
    };
    if status == Status::Error && inst.phase != Phase::Error {
        inst.before_error = inst.phase;
        inst.phase = Phase::Error;
        inst.log.log(
            Status::Error,
            ERROR,
            &format!(
                "{func} failed: the instance is in the error state (allowed: getters, SetFMUstate to a state saved before, Reset, FreeInstance; FMI 2 also GetFMUstate)"
            ),
        );
    }
    status as c_int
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

/// Read values into the host's array `out` (`n` values) for `nvr` value references at `vr`,
/// each converted by `conv`.
///
/// # Safety
/// `vr` points to `nvr` value references and `out` to `n` writable values (or each is NULL /
/// the count 0), as the FMI get functions require.
pub unsafe fn get_values<M: FmuModel, T>(
    inst: &mut Instance<M>,
    func: &str,
    acc: Accessor,
    vr: *const u32,
    nvr: usize,
    out: *mut T,
    n: usize,
    conv: impl Fn(f64) -> T,
) -> Status {
    let Some(vrs) = (unsafe { slice(vr, nvr) }) else {
        return inst.error(&format!("{func}: valueReferences is NULL"));
    };
    if out.is_null() && n > 0 {
        return inst.error(&format!("{func}: values is NULL"));
    }
    let values = match inst.get(func, acc, vrs, n) {
        Ok(v) => v,
        Err(s) => return s,
    };
    // SAFETY: `out` holds `n` values (the caller's contract), and `values` has exactly `n`.
    let out = unsafe { slice_mut(out, n) }.expect("checked non-NULL above");
    for (o, v) in out.iter_mut().zip(values) {
        *o = conv(v);
    }
    Status::Ok
}

/// Set `n` values from the host's array `values` for `nvr` value references at `vr`.
///
/// # Safety
/// `vr` points to `nvr` value references and `values` to `n` values (or each is NULL / the
/// count 0), as the FMI set functions require.
pub unsafe fn set_values<M: FmuModel, T: Copy>(
    inst: &mut Instance<M>,
    func: &str,
    acc: Accessor,
    vr: *const u32,
    nvr: usize,
    values: *const T,
    n: usize,
    conv: impl Fn(T) -> f64,
) -> Status {
    if n != nvr || nvr > inst.max_request() {
        return inst.error(&format!(
            "{func}: {n} values for {nvr} value references (only scalars are set, at most {} at once)",
            inst.max_request()
        ));
    }
    let (Some(vrs), Some(v)) = (unsafe { slice(vr, nvr) }, unsafe { slice(values, n) }) else {
        return inst.error(&format!("{func}: valueReferences or values is NULL"));
    };
    let v: Vec<f64> = v.iter().map(|&x| conv(x)).collect();
    inst.set(func, acc, vrs, &v)
}
