//! The default grid (40 × 20) is within 1 % of the refined answer for load capacity and
//! synchronous coefficients, and the discretisation error falls with refinement.

mod common;

use tiltpad::equilibrium::{equilibrium, force_with_pads_in_equilibrium};
use tiltpad::*;

fn with_grid(name: &str, nt: usize, nz: usize) -> Bearing {
    let text = std::fs::read_to_string(format!("{}/examples/{name}", env!("CARGO_MANIFEST_DIR"))).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["grid"] = serde_json::json!({"circumferential": nt, "axial": nz});
    common::bearing(&v.to_string())
}

/// (load capacity at a fixed journal position, synchronous [kxx, kyy, bxx, byy]) on a grid.
fn quantities(name: &str, nt: usize, nz: usize, op: &OperatingPoint, at: (f64, f64)) -> (f64, [f64; 4]) {
    let mut m = BearingModel::new(with_grid(name, nt, nz));
    let eq = equilibrium(&mut m, op).unwrap();
    let c = eq.coefficients(&m, &[1.0])[0];
    let (_, mut pads) = eq.motion();
    let f = force_with_pads_in_equilibrium(&mut m, at.0, at.1, op.omega, &mut pads).unwrap();
    (f.0.hypot(f.1), [c.stiffness[(0, 0)], c.stiffness[(1, 1)], c.damping[(0, 0)], c.damping[(1, 1)]])
}

/// A single tilting pad has no Y stiffness or damping (its tilt absorbs tangential motion).
fn check(name: &str, rpm: f64, load: f64, single_pad: bool) {
    let op = OperatingPoint::new(rpm, [load, 0.0]).unwrap();
    let mut m = BearingModel::new(with_grid(name, 40, 20));
    let eq = equilibrium(&mut m, &op).unwrap();
    let at = (eq.x, eq.y);
    let grids = [(40, 20), (80, 40), (160, 80)];
    let q: Vec<_> = grids.iter().map(|&(nt, nz)| quantities(name, nt, nz, &op, at)).collect();
    let fine = &q[2];
    let err = |k: usize| -> Vec<f64> {
        let mut e = vec![common::rel(q[k].0, fine.0)];
        e.extend((0..4).map(|i| common::rel(q[k].1[i], fine.1[i])));
        e
    };
    let (e40, e80) = (err(0), err(1));
    println!("{name}: default-grid errors vs 160x80 (load, kxx, kyy, bxx, byy): {e40:.4?}; 80x40: {e80:.4?}");
    for (i, (a, b)) in e40.iter().zip(&e80).enumerate() {
        if single_pad && (i == 2 || i == 4) {
            continue;
        }
        assert!(*a < 0.01, "{name}: quantity {i} off by {a:.4} on the default grid");
        // Below 0.1 % the 160 × 80 reference's own error is comparable: no ordering to check.
        assert!(b < a || *a < 1e-3, "{name}: quantity {i} error did not fall with refinement ({a:.5} -> {b:.5})");
    }
}

#[test]
fn five_pad_load_between_pads() {
    check("five-pad-lbp.json", 7000.0, 10670.0, false);
}

#[test]
fn four_pad_load_on_pad() {
    check("four-pad-lop.json", 6000.0, 5000.0, false);
}

#[test]
fn datum_pad() {
    check("datum-pad.json", 3000.0, 8000.0, true);
}
