//! FMU-state calls, shared by FMI 2 and FMI 3 (the two differ only in their names). A state is a
//! boxed [`FmuState`] of the instance's model behind the host's opaque pointer.

use crate::guard::{slice, slice_mut};
use crate::instance::{FmuState, Instance};
use crate::logger::Status;
use crate::model_interface::FmuModel;
use std::ffi::c_void;

/// The FMU state of an instance of model `M`.
type State<M> = FmuState<<M as FmuModel>::Snapshot>;

/// Get the state into `*state` (a new box, or the host's existing one overwritten).
///
/// # Safety
/// `state` is NULL or writable; `*state` is NULL or a state made here.
pub unsafe fn get<M: FmuModel>(inst: &mut Instance<M>, func: &str, state: *mut *mut c_void) -> Status {
    if state.is_null() {
        return inst.error(&format!("{func}: the state pointer is NULL"));
    }
    match inst.get_state(func) {
        Ok(s) => {
            unsafe {
                if (*state).is_null() {
                    *state = Box::into_raw(Box::new(s)) as *mut c_void;
                } else {
                    *(*state as *mut State<M>) = s;
                }
            }
            Status::Ok
        }
        Err(e) => e,
    }
}

/// # Safety
/// `state` is NULL or a state made here.
pub unsafe fn set<M: FmuModel>(inst: &mut Instance<M>, func: &str, state: *mut c_void) -> Status {
    if state.is_null() {
        return inst.error(&format!("{func}: the state is NULL"));
    }
    let s = unsafe { &*(state as *const State<M>) };
    inst.set_state(func, s)
}

/// # Safety
/// `state` is NULL or points to NULL or to a state made here, freed once.
pub unsafe fn free<M: FmuModel>(state: *mut *mut c_void) -> Status {
    if !state.is_null() {
        unsafe {
            if !(*state).is_null() {
                drop(Box::from_raw(*state as *mut State<M>));
                *state = std::ptr::null_mut();
            }
        }
    }
    Status::Ok
}

/// # Safety
/// `state` is NULL or a state made here; `size` is NULL or writable.
pub unsafe fn size<M: FmuModel>(inst: &mut Instance<M>, func: &str, state: *mut c_void, size: *mut usize) -> Status {
    if state.is_null() || size.is_null() {
        return inst.error(&format!("{func}: the state or size is NULL"));
    }
    let s = unsafe { &*(state as *const State<M>) };
    unsafe { *size = inst.serialize(s).len() };
    Status::Ok
}

/// # Safety
/// `state` is NULL or a state made here; `bytes` has room for `size` bytes.
pub unsafe fn serialize<M: FmuModel>(
    inst: &mut Instance<M>,
    func: &str,
    state: *mut c_void,
    bytes: *mut u8,
    size: usize,
) -> Status {
    if state.is_null() {
        return inst.error(&format!("{func}: the state is NULL"));
    }
    let s = unsafe { &*(state as *const State<M>) };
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
pub unsafe fn deserialize<M: FmuModel>(
    inst: &mut Instance<M>,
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
                    drop(Box::from_raw(*state as *mut State<M>));
                }
                *state = Box::into_raw(Box::new(s)) as *mut c_void;
            }
            Status::Ok
        }
        Err(e) => e,
    }
}
