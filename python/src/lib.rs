//! `tiltpad._native`: the PyO3 boundary over the tiltpad core.
//!
//! This module converts and checks values and nothing else: the physics is the core's. The
//! Python-facing API (numpy arrays, keyword arguments, docstrings) is the pure-Python package
//! `tiltpad` beside it, which calls these classes.
//!
//! The boundary's rules: every computation runs with the GIL released (`Python::detach`), so
//! threads of the host run on; a bad value is a `tiltpad.InputError` (a `ValueError`) carrying the
//! field path, the value and the allowed range; a computation that fails is a
//! `tiltpad.SolveError` (a `RuntimeError`); and a panic, which would be a bug, is caught at the
//! boundary and raised as `RuntimeError("internal error ...")` instead of unwinding into the
//! interpreter.

use std::panic::{AssertUnwindSafe, catch_unwind};

use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

mod bearing;
mod convert;
mod simulation;

create_exception!(
    _native,
    InputError,
    PyValueError,
    "An input outside the model's range: `.field`, `.value`, `.allowed`."
);
create_exception!(_native, SolveError, PyRuntimeError, "A computation that found no physically valid answer.");
create_exception!(
    _native,
    SimulationStopped,
    PyRuntimeError,
    "A simulation stopped early (film collapse, divergence, work limit); it keeps its last valid state (`.time`)."
);

/// The core's input error as `InputError(ValueError)` with its parts as attributes.
pub(crate) fn input_error(e: tiltpad::InputError) -> PyErr {
    // A dict handed over as JSON text has no line and column the user could look up.
    let text = tiltpad::InputError { position: None, ..e.clone() }.to_string();
    Python::attach(|py| {
        let err = InputError::new_err(text);
        let v = err.value(py);
        // Setting attributes on a fresh exception instance cannot fail short of memory exhaustion;
        // the message alone still names everything if it did.
        let _ = v.setattr("field", e.field.clone());
        let _ = v.setattr("value", e.value.clone());
        let _ = v.setattr("allowed", e.allowed.clone());
        err
    })
}

pub(crate) fn solve_error(e: tiltpad::SolveError) -> PyErr {
    match e {
        tiltpad::SolveError::Invalid(i) => input_error(i),
        other => SolveError::new_err(other.to_string()),
    }
}

/// Run `f` without the GIL, with panics turned into a Python exception.
pub(crate) fn compute<T: Send>(py: Python<'_>, f: impl FnOnce() -> PyResult<T> + Send) -> PyResult<T> {
    py.detach(|| guard(f))
}

/// `f` with panics turned into a Python exception.
pub(crate) fn guard<T>(f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(r) => r,
        Err(payload) => {
            let msg = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".into());
            Err(PyRuntimeError::new_err(format!("internal error in tiltpad (please report): {msg}")))
        }
    }
}

/// Panics inside the boundary's guard, for the test that a panic in the core surfaces as a
/// `RuntimeError` and leaves the interpreter running.
#[pyfunction]
fn _panic_for_test(py: Python<'_>) -> PyResult<()> {
    compute(py, || -> PyResult<()> { panic!("deliberate test panic") })
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("InputError", py.get_type::<InputError>())?;
    m.add("SolveError", py.get_type::<SolveError>())?;
    m.add("SimulationStopped", py.get_type::<SimulationStopped>())?;
    m.add_class::<bearing::NativeBearing>()?;
    m.add_class::<simulation::NativeSimulation>()?;
    m.add("CONVENTIONS", bearing::CONVENTIONS)?;
    m.add_function(wrap_pyfunction!(_panic_for_test, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
