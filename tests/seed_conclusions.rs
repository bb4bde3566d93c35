//! The conclusions of Wagner & Allaire (2022) reproduced on their datum pad (β = 80°, L/D = 1,
//! central pivot, no preload) and on full bearings. Ratios are K(Λ)/K(1) and B(Λ)/B(1) of the
//! direct coefficient along the load.

mod common;

use tiltpad::equilibrium::equilibrium;
use tiltpad::*;

const OMEGA: f64 = 314.159;

fn datum(offset: f64, l_over_d: f64, kpiv: Option<f64>) -> Bearing {
    common::bearing(&format!(
        r#"{{"journal_diameter": 0.127, "length": {}, "pad_clearance": 127e-6,
            "pads": [{{"pivot_deg": 0, "arc_deg": 80, "pivot_offset": {offset}, "preload": 0.0}}],
            "pad_thickness": 0.02, "pivot_stiffness": {},
            "lubricant": {{"viscosity": 0.02, "density": 860}}, "turbulence": "laminar"}}"#,
        0.127 * l_over_d,
        kpiv.map_or("null".into(), |k| format!("{k}"))
    ))
}

fn full(pads: usize, preload: f64, between: bool) -> Bearing {
    let pitch = 360.0 / pads as f64;
    common::bearing(&format!(
        r#"{{"journal_diameter": 0.1, "length": 0.1, "pad_clearance": 100e-6,
            "pads": {{"count": {pads}, "arc_deg": {}, "pivot_offset": 0.5, "preload": {preload},
                      "first_pivot_deg": {}}},
            "lubricant": {{"viscosity": 0.02, "density": 860}}, "turbulence": "laminar"}}"#,
        0.8 * pitch,
        if between { pitch / 2.0 } else { 0.0 }
    ))
}

struct Point {
    eccentricity: f64,
    /// (Λ, Kxx, Bxx) at the requested ratios, dimensional.
    coefficients: Vec<(f64, f64, f64)>,
}

impl Point {
    fn at(&self, ratio: f64) -> (f64, f64) {
        let c = self.coefficients.iter().find(|c| c.0 == ratio).expect("ratio computed");
        (c.1, c.2)
    }
    /// (K(Λ)/K(1), B(Λ)/B(1))
    fn ratio(&self, ratio: f64) -> (f64, f64) {
        let (k, b) = self.at(ratio);
        let (k1, b1) = self.at(1.0);
        (k / k1, b / b1)
    }
}

fn operate(b: Bearing, s: f64, ratios: &[f64]) -> Point {
    let w = b.load_for_sommerfeld(OMEGA, s);
    let cp = b.clearance;
    let mut m = BearingModel::new(b);
    let eq = equilibrium(&mut m, &OperatingPoint { omega: OMEGA, load: [w, 0.0] }).unwrap();
    let mut all = ratios.to_vec();
    all.push(1.0);
    Point {
        eccentricity: eq.eccentricity_ratio(cp),
        coefficients: eq
            .coefficients(&m, &all)
            .iter()
            .map(|c| (c.frequency_ratio, c.stiffness[(0, 0)], c.damping[(0, 0)]))
            .collect(),
    }
}

#[test]
fn stiffness_above_synchronous_below_spin_speed_damping_reversed_deviation_growing_with_s() {
    let mut previous = (0.0, 0.0);
    for s in [0.05, 0.1, 0.2, 0.375, 0.5, 1.0] {
        let p = operate(datum(0.5, 1.0, None), s, &[0.25, 0.5, 2.0]);
        for sub in [0.25, 0.5] {
            let (k, b) = p.ratio(sub);
            assert!(k > 1.0 && b < 1.0, "S {s}, Λ {sub}: K ratio {k:.4}, B ratio {b:.4}");
        }
        let (k2, b2) = p.ratio(2.0);
        assert!(k2 < 1.0 && b2 > 1.0, "S {s}, Λ 2: K ratio {k2:.4}, B ratio {b2:.4}");
        // Deviations from synchronous grow with S (lighter load).
        let dev = (p.ratio(0.5).0 - 1.0, 1.0 - k2);
        assert!(dev.0 > previous.0 && dev.1 > previous.1, "S {s}: deviations {dev:?} after {previous:?}");
        previous = dev;
    }
}

#[test]
fn pivot_offset_flattens_frequency_dependency_and_cancels_it_near_s_0_375() {
    for s in [0.1, 0.2, 0.375] {
        let devs: Vec<f64> = [0.5, 0.55, 0.6]
            .iter()
            .map(|&off| {
                let p = operate(datum(off, 1.0, None), s, &[0.5]);
                (p.ratio(0.5).0 - 1.0).abs()
            })
            .collect();
        assert!(
            devs[0] > devs[1] && devs[1] > devs[2],
            "S {s}: |K(0.5)/K(1) - 1| for offsets 0.5, 0.55, 0.6: {devs:?}"
        );
    }
    // At α/β = 0.6 the dependency vanishes near S = 0.375 (seed, Figure 6 and Table 1).
    let p = operate(datum(0.6, 1.0, None), 0.375, &[0.5, 2.0]);
    for r in [0.5, 2.0] {
        let (k, b) = p.ratio(r);
        assert!((k - 1.0).abs() < 0.01 && (b - 1.0).abs() < 0.01, "Λ {r}: ratios {k:.4} {b:.4}");
    }
    // The crossing itself, by bisection on S.
    let dev = |s: f64| operate(datum(0.6, 1.0, None), s, &[0.5]).ratio(0.5).0 - 1.0;
    let (mut lo, mut hi) = (0.2, 0.6);
    assert!(dev(lo) > 0.0 && dev(hi) < 0.0);
    for _ in 0..30 {
        let mid = 0.5 * (lo + hi);
        if dev(mid) > 0.0 { lo = mid } else { hi = mid }
    }
    println!("frequency dependency at offset 0.6 vanishes at S = {lo:.4}");
    assert!((0.33..0.42).contains(&lo), "frequency dependency vanishes at S = {lo:.4}");
}

#[test]
fn aspect_ratio_changes_the_ratios_by_only_a_few_percent() {
    // At S ≈ 0.2 for L/D 0.5 .. 1.5. Damping ratios: within 1 % at the same S. Stiffness ratio
    // below synchronous: within 5 % at the same eccentricity (the same S puts a shorter pad at a
    // higher eccentricity, which alone moves K(0.5)/K(1) by ~6 %), and the trends never change.
    let datum_point = operate(datum(0.5, 1.0, None), 0.2, &[0.25, 0.5, 2.0]);
    for ld in [0.5, 1.5] {
        let p = operate(datum(0.5, ld, None), 0.2, &[0.25, 0.5, 2.0]);
        for r in [0.25, 0.5, 2.0] {
            let (k, b) = p.ratio(r);
            let (k0, b0) = datum_point.ratio(r);
            assert!(common::rel(b, b0) < 0.01, "L/D {ld} Λ {r}: B ratio {b:.4} vs {b0:.4}");
            assert_eq!(k > 1.0, k0 > 1.0, "trend changed");
        }
        // Same eccentricity as the datum pad: secant iteration on S.
        let target = datum_point.eccentricity;
        let ecc = |s: f64| operate(datum(0.5, ld, None), s, &[0.5]).eccentricity - target;
        let (mut s0, mut s1) = (0.1f64, 0.4f64);
        let (mut f0, mut f1) = (ecc(s0), ecc(s1));
        for _ in 0..40 {
            let s2 = (s1 - f1 * (s1 - s0) / (f1 - f0)).max(0.01);
            (s0, f0, s1) = (s1, f1, s2);
            f1 = ecc(s1);
            if f1.abs() < 1e-7 {
                break;
            }
        }
        let p = operate(datum(0.5, ld, None), s1, &[0.25, 0.5]);
        for r in [0.25, 0.5] {
            let (k, k0) = (p.ratio(r).0, datum_point.ratio(r).0);
            assert!(common::rel(k, k0) < 0.05, "L/D {ld} Λ {r} at e/Cp {target:.3}: K ratio {k:.4} vs {k0:.4}");
        }
    }
}

#[test]
fn pivot_flexibility_lowers_stiffness_below_synchronous_and_damping_everywhere_and_flattens() {
    let ratios = [0.25, 0.5, 0.75, 2.0];
    let rigid = operate(datum(0.5, 1.0, None), 0.2, &ratios);
    let k_film = rigid.at(1.0).0;
    let mut previous = rigid;
    let spread = |p: &Point, pick: fn((f64, f64)) -> f64| {
        let v: Vec<f64> = [0.25, 0.5, 0.75, 1.0].iter().map(|&r| pick(p.at(r))).collect();
        v.iter().cloned().fold(f64::MIN, f64::max) - v.iter().cloned().fold(f64::MAX, f64::min)
    };
    let rigid_k_spread = spread(&previous, |c| c.0);
    // Pivot stiffness as multiples of the synchronous film stiffness, as in the seed's Figure 8.
    for mult in [10.0, 5.0, 2.0, 1.0, 0.5] {
        let p = operate(datum(0.5, 1.0, Some(mult * k_film)), 0.2, &ratios);
        for r in [0.25, 0.5, 0.75] {
            assert!(p.at(r).0 < previous.at(r).0, "x{mult} Λ {r}: stiffness did not fall");
        }
        for r in [0.25, 0.5, 0.75, 1.0, 2.0] {
            assert!(p.at(r).1 < previous.at(r).1, "x{mult} Λ {r}: damping did not fall");
        }
        assert!(spread(&p, |c| c.1) < spread(&previous, |c| c.1), "x{mult}: damping curve not flatter");
        assert!(spread(&p, |c| c.0) < rigid_k_spread, "x{mult}: stiffness curve not flatter than rigid");
        previous = p;
    }
}

#[test]
fn more_pads_and_preload_reduce_the_sensitivity_to_frequency() {
    for between in [true, false] {
        for s in [0.1, 0.4, 1.0] {
            for preload in [0.0, 0.25, 0.5] {
                let devs: Vec<f64> = [4, 5, 6]
                    .iter()
                    .map(|&n| operate(full(n, preload, between), s, &[0.5]).ratio(0.5).0 - 1.0)
                    .collect();
                assert!(devs[0] > devs[1] && devs[1] > devs[2], "LBP {between} S {s} m {preload}: {devs:?}");
            }
        }
        // At light load preload keeps the coefficients near synchronous.
        for n in [4, 5, 6] {
            let d0 = operate(full(n, 0.0, between), 1.0, &[0.5]).ratio(0.5).0 - 1.0;
            let d5 = operate(full(n, 0.5, between), 1.0, &[0.5]).ratio(0.5).0 - 1.0;
            assert!(d5 < d0, "{n} pads, LBP {between}: preload 0.5 deviation {d5:.4} vs {d0:.4}");
        }
    }
}
