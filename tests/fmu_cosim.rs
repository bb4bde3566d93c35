//! The FMUs in a second real host: libcosim, the Open Simulation Platform's co-simulation engine,
//! through libcosimpy (PyPI, in the virtual environment `tests/python/setup-venv.sh` makes;
//! `.ci/run` makes it first). The checks themselves are in `tests/python/cosim_host.py`: the
//! journal FMU alone against `tiltpad simulate`, three instances in one execution against lone
//! runs, and the bearing FMU driven through libcosim's connections by the journal FMU. FMI 2
//! only: libcosimpy 0.0.6 does not load FMI 3 FMUs.

mod common;

#[test]
fn libcosim_runs_connects_and_instantiates_the_fmi2_fmus() {
    common::python_host("cosim_host.py", "cosim", "all libcosimpy checks passed");
}
