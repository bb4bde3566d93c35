//! The thermal model (THD) against its limits and identities: the exact isothermal limit, the
//! adiabatic energy balance of every pad, the bulk temperature of a concentric film against the
//! energy equation integrated as an ODE, the direction of the thermal effects, and the named
//! errors of bad lubricant or temperature input.

mod common;

use serde_json::json;
use tiltpad::*;

/// The five-pad example with a thermal section instead of its viscosity.
fn five_pad_thd(thermal: serde_json::Value) -> (BearingConfig, Bearing) {
    let text = std::fs::read_to_string(format!("{}/examples/five-pad-lbp.json", env!("CARGO_MANIFEST_DIR"))).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["lubricant"].as_object_mut().unwrap().remove("viscosity");
    v["thermal"] = thermal;
    let cfg = BearingConfig::from_json(&v.to_string()).unwrap();
    let b = cfg.validate().unwrap();
    (cfg, b)
}

#[test]
fn a_constant_viscosity_law_gives_the_isothermal_solution() {
    let (cfg, b) = five_pad_thd(json!({"kinematic_viscosity": [[40, 8.0], [100, 8.0]], "supply_temperature": 50}));
    let op = cfg.operating_point().unwrap().unwrap();
    let mut thd = BearingModel::new(b.clone());
    let eq = equilibrium::equilibrium(&mut thd, &op).unwrap();
    let mut iso_bearing = b.clone();
    iso_bearing.thermal = None;
    let mut iso = BearingModel::new(iso_bearing);
    let eq_iso = equilibrium::equilibrium(&mut iso, &op).unwrap();
    // The same equations: equal to round-off (the thermal path re-enters the pad Newton from the
    // converged state once more).
    let close = |a: f64, b: f64, scale: f64| (a - b).abs() <= 1e-12 * scale;
    let cp = b.clearance;
    assert!(close(eq.x, eq_iso.x, cp) && close(eq.y, eq_iso.y, cp), "{} {}", eq.x, eq_iso.x);
    let k = |e: &Equilibrium, m: &BearingModel| e.coefficients(m, &[0.5, 1.0, 2.0]);
    for (a, c) in k(&eq, &thd).iter().zip(k(&eq_iso, &iso)) {
        let (ks, bs) = (c.stiffness.norm(), c.damping.norm());
        assert!((a.stiffness - c.stiffness).norm() <= 1e-10 * ks && (a.damping - c.damping).norm() <= 1e-10 * bs);
    }
    assert!(close(eq.power_loss(), eq_iso.power_loss(), eq_iso.power_loss()));
    // The temperatures still rise: a constant viscosity does not stop dissipation.
    assert!(eq.pads.iter().all(|p| p.thermal.unwrap().max > 50.0));
}

#[test]
fn every_pad_carries_away_its_power_loss() {
    let (cfg, b) = five_pad_thd(json!({"lubricant": "ISO VG 32", "supply_temperature": 50}));
    let op = cfg.operating_point().unwrap().unwrap();
    let mut model = BearingModel::new(b);
    let eq = equilibrium::equilibrium(&mut model, &op).unwrap();
    for p in &eq.pads {
        let t = p.thermal.unwrap();
        let err = t.heat_to_oil / p.flow.power_loss - 1.0;
        println!(
            "pad: P {:.1} W, heat to oil {:.1} W ({err:+.1e}), T in {:.2} max {:.2} te {:.2} °C, μ_eff {:.2} mPa s",
            p.flow.power_loss,
            t.heat_to_oil,
            t.inlet,
            t.max,
            t.trailing_edge,
            t.effective_viscosity * 1e3
        );
        // Exact where the film is whole; the loaded pads' rupture leaves a few parts in 10⁵.
        assert!(err.abs() < 1e-3, "{err:e}");
        assert!(t.inlet >= 50.0 && t.max >= t.inlet && t.trailing_edge >= t.inlet);
    }
    // Hot films are thinner: the journal sits lower than at the supply viscosity.
    let mut iso_b = model.bearing.clone();
    iso_b.thermal = None;
    let eq_cold = equilibrium::equilibrium(&mut BearingModel::new(iso_b), &op).unwrap();
    let c = model.bearing.clearance;
    assert!(eq.eccentricity_ratio(c) > eq_cold.eccentricity_ratio(c));
    assert!(eq.thermal_iterations > 0 && eq.thermal_iterations < 30, "{}", eq.thermal_iterations);
}

#[test]
fn a_concentric_films_temperature_follows_the_adiabatic_energy_equation() {
    // A 360° fixed pad at zero load: the journal stays centred, the film is uniform, its
    // dissipation per radian is μ U² R L / C and its flow U C L / 2, so the bulk temperature obeys
    // dT/dθ = 2 μ(T) U R / (ρ c C²). Without carry-over (mixing 0) it enters at the supply.
    let cfg_for = |nt: usize| {
        common::bearing(&format!(
            r#"{{"journal_diameter": 0.1, "length": 0.05, "pad_clearance": 100e-6,
                "pads": [{{"pivot_deg": 0, "arc_deg": 360, "fixed": true}}], "lubricant": {{"density": 860}},
                "thermal": {{"lubricant": "ISO VG 46", "supply_temperature": 40, "specific_heat": 1950, "mixing": 0}},
                "turbulence": "laminar", "grid": {{"circumferential": {nt}, "axial": 10}} }}"#
        ))
    };
    let omega = 300.0;
    let reference = {
        let b = cfg_for(40);
        let lub = b.thermal.unwrap().lubricant;
        let (u, r, c) = (omega * b.radius, b.radius, b.clearance);
        let rate = |t: f64| 2.0 * lub.viscosity(t) * u * r / (lub.density * lub.specific_heat * c * c);
        // RK4 over the arc in 20 000 steps.
        let (steps, mut t) = (20_000, 40.0);
        let h = 2.0 * std::f64::consts::PI / steps as f64;
        for _ in 0..steps {
            let k1 = rate(t);
            let k2 = rate(t + 0.5 * h * k1);
            let k3 = rate(t + 0.5 * h * k2);
            let k4 = rate(t + h * k3);
            t += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        }
        t
    };
    let mut errors = Vec::new();
    for nt in [40, 80, 160] {
        let b = cfg_for(nt);
        let mut model = BearingModel::new(b);
        let eq = equilibrium::equilibrium(&mut model, &OperatingPoint { omega, load: [0.0, 0.0] }).unwrap();
        let t = eq.pads[0].thermal.unwrap();
        errors.push((t.trailing_edge - 40.0) / (reference - 40.0) - 1.0);
    }
    println!("concentric film: rise to {reference:.3} °C; relative error of the rise at 40, 80, 160 nodes: {errors:?}");
    // On every grid within 1e-4 of the rise: the fixed point's 1e-3 K tolerance dominates the
    // march's discretisation (its temperatures at the nodes are the faces' means).
    assert!(errors.iter().all(|e| e.abs() < 1e-4), "{errors:?}");
}

#[test]
fn bad_thermal_input_is_named() {
    let text = std::fs::read_to_string(format!("{}/examples/five-pad-lbp.json", env!("CARGO_MANIFEST_DIR"))).unwrap();
    let base: serde_json::Value = serde_json::from_str(&text).unwrap();
    let cases: Vec<(serde_json::Value, bool, &str, &str)> = vec![
        (json!({"lubricant": "ISO VG 33", "supply_temperature": 50}), true, "thermal.lubricant", "ISO VG 32, 46 or 68"),
        (json!({"lubricant": "SAE 30", "supply_temperature": 50}), true, "thermal.lubricant", "ISO VG"),
        (json!({"supply_temperature": 50}), true, "thermal.lubricant", "missing"),
        (
            json!({"lubricant": "ISO VG 32", "kinematic_viscosity": [[40, 32], [100, 5.4]], "supply_temperature": 50}),
            true,
            "thermal.kinematic_viscosity",
            "one of the two",
        ),
        (
            json!({"kinematic_viscosity": [[40, 5], [100, 32]], "supply_temperature": 50}),
            true,
            "thermal.kinematic_viscosity",
            "falls with temperature",
        ),
        (
            json!({"kinematic_viscosity": [[40, 32], [45, 30]], "supply_temperature": 50}),
            true,
            "thermal.kinematic_viscosity",
            "10 °C apart",
        ),
        (
            json!({"lubricant": "ISO VG 32", "supply_temperature": 400}),
            true,
            "thermal.supply_temperature",
            "[-20, 150]",
        ),
        (json!({"lubricant": "ISO VG 32", "supply_temperature": 50, "mixing": 1.5}), true, "thermal.mixing", "[0, 1]"),
        (
            json!({"lubricant": "ISO VG 32", "supply_temperature": 50, "specific_heat": 20}),
            true,
            "thermal.specific_heat",
            "[500, 5000]",
        ),
        (json!({"lubricant": "ISO VG 32", "supply_temperature": 50}), false, "lubricant.viscosity", "absent"),
    ];
    for (thermal, drop_viscosity, field, says) in cases {
        let mut v = base.clone();
        if drop_viscosity {
            v["lubricant"].as_object_mut().unwrap().remove("viscosity");
        }
        v["thermal"] = thermal.clone();
        let e = BearingConfig::from_json(&v.to_string()).unwrap().validate().unwrap_err();
        assert_eq!(e.field, field, "{thermal}: {e}");
        assert!(e.to_string().contains(says), "{thermal}: {e}");
    }
    // Neither a viscosity nor a thermal section.
    let mut v = base.clone();
    v["lubricant"].as_object_mut().unwrap().remove("viscosity");
    let e = BearingConfig::from_json(&v.to_string()).unwrap().validate().unwrap_err();
    assert_eq!(e.field, "lubricant.viscosity");
}

/// Fillon, Bligoud & Frêne (1992): four-pad LBP, 10 kN, ISO VG 32 supplied at 40 °C; the
/// measured peak pad temperatures (digitised ±1 °C from Kim, Palazzolo & Gadangi 1994, Fig. 20)
/// and Fillon's own thermo-elasto-hydrodynamic (TEHD) prediction, as transcribed in ROSS's
/// literature validation (`ross/tests/test_fluid_film_literature.py`); the input as there
/// (`examples/fillon-1992-thd.json`, carry-over λ = 1 as ROSS takes it).
///
/// tiltpad's film is adiabatic and bulk-averaged across its thickness: it neglects the heat
/// conducted into pad and shaft, which at low speed is a large part of the heat (so it must
/// over-predict there), and the cross-film profile, whose peak at the pad surface is what the
/// thermocouples see (so at high speed, where convection dominates, it lands near Fillon's TEHD,
/// which under-predicts the measurement by 3.6–5.8 K: 0.6 K above it at 3000 rpm, 2.6 K below
/// it at 4000 rpm).
#[test]
fn fillon_1992_peak_pad_temperatures() {
    let cfg = common::example_config("fillon-1992-thd.json");
    let b = cfg.validate().unwrap();
    let lubricant = b.thermal.as_ref().unwrap().lubricant;
    let rho_c = lubricant.density * lubricant.specific_heat;
    let mut model = BearingModel::new(b);
    // The last column: ROSS 2.3.0's thermal `TiltingPad` on the same case, its power loss [W] (a
    // peer, not the truth: its energy equation conducts heat into pad and shaft, its viscosity law is
    // exponential, 30 × 30 grid; `python tests/python/ross/ross_thd.py tests/python/ross/fillon-1992.json`,
    // which also gives its peak temperatures 72.1 / 68.5 / 69.3 / 71.3 °C).
    let cases = [
        (1000.0, 49.5, 43.7, 238.8),
        (2000.0, 59.5, 53.4, 709.0),
        (3000.0, 67.5, 63.2, 1342.6),
        (4000.0, 76.5, 72.9, 2096.5),
    ];
    let mut previous = 0.0;
    for (rpm, measured, tehd, ross_power) in cases {
        let op = OperatingPoint::new(rpm, [10000.0, 0.0]).unwrap();
        let eq = equilibrium::equilibrium(&mut model, &op).unwrap();
        let t_max = eq.pads.iter().map(|p| p.thermal.unwrap().max).fold(f64::MIN, f64::max);
        println!(
            "{rpm} rpm: T_max {t_max:.1} °C (measured {measured}, Fillon TEHD {tehd}); power {:.0} W, e/Cp {:.3}",
            eq.power_loss(),
            eq.eccentricity_ratio(148e-6)
        );
        // The peak rises with speed, as measured.
        assert!(t_max > previous, "{rpm} rpm: {t_max} after {previous}");
        previous = t_max;
        // Power loss within 5 % of the peer's (observed −0.8 to −3.1 %).
        let dp = eq.power_loss() / ross_power - 1.0;
        assert!(dp.abs() < 0.05, "{rpm} rpm: power {} W against ROSS {ross_power} W ({dp:+.3})", eq.power_loss());
        // The adiabatic film's own bound, per pad: the oil heats only (T ≥ T_inlet everywhere,
        // and the bulk temperature rises along the flow, so its peak is at the trailing edge),
        // so the pad's heat ρc (Q_out (T_te − T_in) + Σ Q_side (T − T_in)) is at least
        // ρc Q_out (T_max − T_in): T_max ≤ T_in + P / (ρ c Q_out).
        for (k, pad) in eq.pads.iter().enumerate().filter(|(_, p)| !p.unloaded) {
            let t = pad.thermal.unwrap();
            let bound = t.inlet + pad.flow.power_loss / (rho_c * pad.flow.outlet);
            println!("  pad {k}: T_max {:.2} °C, energy bound {bound:.2} °C", t.max);
            assert!(
                t.max <= bound * (1.0 + 1e-9),
                "{rpm} rpm, pad {k}: T_max {} above the energy bound {bound}",
                t.max
            );
        }
        if rpm <= 2000.0 {
            // Conduction neglected: hotter than the measurement, by 14.6 K at 1000 rpm and 6.4 K
            // at 2000 rpm (observed); more than 20 K over it would be heat the film cannot make.
            assert!(t_max > measured, "{rpm} rpm: adiabatic {t_max} below the measured {measured}");
            assert!(t_max < measured + 20.0, "{rpm} rpm: adiabatic {t_max} more than 20 K above {measured}");
        } else {
            // Convection-dominated: within [TEHD − 3 K, measured + 3 K] (observed 68.1 and 70.3 °C).
            assert!(
                t_max > tehd - 3.0 && t_max < measured + 3.0,
                "{rpm} rpm: {t_max} outside [{}, {}]",
                tehd - 3.0,
                measured + 3.0
            );
        }
    }
}
