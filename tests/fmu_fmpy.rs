//! The FMUs in a real host: fmpy (PyPI, in the virtual environment `tests/python/setup-venv.sh`
//! makes; `.ci/run` makes it first). The checks themselves are in `tests/python/fmpy_host.py`:
//! validate_fmu for both versions and couplings, simulate_fmu with a speed ramp against
//! `tiltpad simulate`, rollback and serialisation through FMU2Slave / FMU3Slave, two instances,
//! directional derivatives.

mod common;

use std::process::Command;

fn python() -> String {
    if let Ok(p) = std::env::var("TILTPAD_PYTHON") {
        return p;
    }
    let script = format!("{}/tests/python/setup-venv.sh", env!("CARGO_MANIFEST_DIR"));
    let out = Command::new("bash").arg(&script).output().expect("bash");
    assert!(out.status.success(), "{script} failed:\n{}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap().trim().to_string()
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
