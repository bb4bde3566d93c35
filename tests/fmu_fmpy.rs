//! The FMUs in a real host: fmpy (PyPI, in the virtual environment `tests/python/setup-venv.sh`
//! makes; `.ci/run` makes it first). The checks themselves are in `tests/python/fmpy_host.py`:
//! validate_fmu for both versions and couplings, simulate_fmu with a speed ramp against
//! `tiltpad simulate`, rollback and serialisation through FMU2Slave / FMU3Slave, two instances,
//! directional derivatives.

mod common;

use std::process::Command;

fn python() -> String {
    common::python("TILTPAD_PYTHON", "requirements.txt", "venv")
}

#[test]
fn fmpy_validates_simulates_rolls_back_and_linearises_the_fmus() {
    let dir = common::scratch("fmpy");
    let root = env!("CARGO_MANIFEST_DIR");
    let out = Command::new(python())
        .arg(format!("{root}/tests/python/fmpy_host.py"))
        .arg(env!("CARGO_BIN_EXE_tiltpad"))
        .arg(common::fmu_library())
        .arg(format!("{root}/examples"))
        .arg(&dir)
        .output()
        .expect("python");
    let stdout = String::from_utf8_lossy(&out.stdout);
    println!("{stdout}");
    assert!(out.status.success(), "fmpy checks failed:\n{stdout}\n{}", String::from_utf8_lossy(&out.stderr));
    assert!(stdout.contains("all fmpy checks passed"));
}
