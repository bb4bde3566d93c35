//! The FMUs in a real host: fmpy (PyPI, in the virtual environment `tests/python/setup-venv.sh`
//! makes; `.ci/run` makes it first). The checks themselves are in `tests/python/fmpy_host.py`:
//! validate_fmu for both versions and couplings, simulate_fmu with a speed ramp against
//! `tiltpad simulate`, rollback and serialisation through FMU2Slave / FMU3Slave, two instances,
//! directional derivatives.

mod common;

#[test]
fn fmpy_validates_simulates_rolls_back_and_linearises_the_fmus() {
    common::python_host("fmpy_host.py", "fmpy", "all fmpy checks passed");
}

/// Model Exchange in fmpy: CVode (rtol 1e-8) against co-simulation, FMI 2 and FMI 3, and the
/// film-limit event ending a run (`tests/python/fmpy_model_exchange.py`).
#[test]
fn fmpy_cvode_model_exchange_follows_the_co_simulation_orbit() {
    common::python_host("fmpy_model_exchange.py", "fmpy-me", "all fmpy Model Exchange checks passed");
}
