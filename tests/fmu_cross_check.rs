//! The FMI Cross-Check submission (`fmu/cross_check.py`) against the fmi-cross-check repository's
//! rules, for linux64; `tests/fmu_platforms.rs` checks it with the win64 binaries too. The checks
//! are in `tests/python/cross_check_rules.py`.

mod common;

#[test]
fn the_cross_check_submission_follows_the_rules() {
    common::python_host("cross_check_rules.py", "cross-check", "all cross-check rule checks passed");
}
