//! The laminar-to-turbulent transition (see `tiltpad::flow`): the coefficients change smoothly
//! with its parameters, its limits are laminar and Ng–Pan–Elrod, and at 16 000 rpm a ±30 % change
//! of the onset Reynolds number moves them by a few per cent at most.

mod common;

use tiltpad::*;

/// The five-pad example at `rpm` with the onset at `factor` × Taylor's (None: laminar), on a
/// finer grid: synchronous (Kxx, Kyy, Bxx, Byy) and the power loss.
fn synchronous(rpm: f64, factor: Option<f64>) -> [f64; 5] {
    let mut cfg = common::example_config("five-pad-lbp-16000.json");
    cfg.grid = Some(tiltpad::config::GridConfig { circumferential: 60, axial: 20 });
    match factor {
        Some(f) => cfg.transition_reynolds = Some(f * 41.2 * (0.0508f64 / 112e-6).sqrt()),
        None => cfg.turbulence = tiltpad::config::TurbulenceConfig::Laminar,
    }
    let bearing = cfg.validate().unwrap();
    let mut model = BearingModel::new(bearing);
    let op = OperatingPoint::new(rpm, [10670.0, 0.0]).unwrap();
    let eq = equilibrium::equilibrium(&mut model, &op).unwrap();
    let c = eq.coefficients(&model, &[1.0])[0];
    [c.stiffness[(0, 0)], c.stiffness[(1, 1)], c.damping[(0, 0)], c.damping[(1, 1)], eq.power_loss()]
}

/// The five-pad example's nominal Reynolds number ρ Ω R Cp / μ at `rpm` (4.1 cP, 860 kg/m³).
fn nominal_reynolds(rpm: f64) -> f64 {
    860.0 * rpm * std::f64::consts::PI / 30.0 * 0.0508 * 112e-6 / 0.0041
}

#[test]
fn at_16000_rpm_thirty_per_cent_on_the_onset_moves_the_coefficients_by_a_few_per_cent() {
    let taylor = 41.2 * (0.0508f64 / 112e-6).sqrt();
    // At 16 000 rpm the whole film is past the band for any onset within ±30 %: Re ≈ 2000 is
    // above 1.6 × 1.3 × Taylor's 877. The pad intermittency is 1 and the coefficients do not
    // depend on the onset at all (Ng–Pan–Elrod exactly).
    let re = nominal_reynolds(16000.0);
    assert!(re > tiltpad::flow::TURBULENT_OVER_ONSET * 1.3 * taylor, "{re}");
    let base = synchronous(16000.0, Some(1.0));
    for f in [0.7, 1.3] {
        assert_eq!(synchronous(16000.0, Some(f)), base, "onset × {f}");
    }
    let lam = synchronous(16000.0, None);
    assert!((base[0] / lam[0] - 1.0).abs() > 0.1, "turbulence is there: {} vs laminar {}", base[0], lam[0]);
    // Inside the band (9000 rpm: Re ≈ 1125, between the onset and 1.6 × it) ±30 % on the onset
    // moves the pads' intermittency, and the coefficients move with it, but by less than the
    // whole laminar-to-turbulent step and with no jump (continuity is the next test's).
    let re = nominal_reynolds(9000.0);
    assert!(re > taylor && re < tiltpad::flow::TURBULENT_OVER_ONSET * taylor, "{re}");
    let (mid, lam, turb) = (synchronous(9000.0, Some(1.0)), synchronous(9000.0, None), synchronous(9000.0, Some(0.1)));
    let mut worst: f64 = 0.0;
    for f in [0.7, 1.3] {
        let c = synchronous(9000.0, Some(f));
        for k in 0..5 {
            let change = (c[k] / mid[k] - 1.0).abs();
            let span = (turb[k] / lam[k] - 1.0).abs();
            assert!(change < span, "onset × {f}, entry {k}: {change} not below the laminar-turbulent span {span}");
            worst = worst.max(change);
        }
    }
    println!(
        "16 000 rpm: Kxx {:.1} MN/m (laminar {:.1}), independent of the onset ±30 %; 9000 rpm (Re {re:.0}, in the band): largest change {:.2} %",
        base[0] * 1e-6,
        synchronous(16000.0, None)[0] * 1e-6,
        100.0 * worst
    );
}

#[test]
fn the_coefficients_are_continuous_in_the_onset_and_its_limits_are_exact() {
    // 12 000 rpm: the nominal Reynolds number (1500) crosses the band as the onset moves from
    // 0.6 to 2 times Taylor's.
    let sweep = |ratio: f64, n: i32| -> (f64, [f64; 5], [f64; 5]) {
        let factors: Vec<f64> = (0..=n).map(|k| 0.6 * ratio.powi(k)).collect();
        let values: Vec<[f64; 5]> = factors.iter().map(|&f| synchronous(12000.0, Some(f))).collect();
        let mut largest: f64 = 0.0;
        for w in values.windows(2) {
            for (a, b) in w[0].iter().zip(&w[1]) {
                largest = largest.max((b / a - 1.0).abs());
            }
        }
        (largest, values[0], values[values.len() - 1])
    };
    // The same range in 3.5 % and 1.75 % steps: a continuous response halves its largest step.
    let (coarse, first, last) = sweep(1.035, 35);
    let (fine, _, _) = sweep(1.0175, 70);
    println!(
        "12 000 rpm, onset 0.6 to 2 × Taylor: Kxx {:.1} to {:.1} MN/m; largest change per step {:.2} % (3.5 % steps), {:.2} % (1.75 %)",
        first[0] * 1e-6,
        last[0] * 1e-6,
        100.0 * coarse,
        100.0 * fine
    );
    assert!(fine < 0.6 * coarse && coarse < 0.06, "{coarse} {fine}");
    // An onset above the nominal Reynolds number is the laminar film, exactly.
    assert_eq!(last, synchronous(12000.0, None));
}
