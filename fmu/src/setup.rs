//! What an FMU is made of besides its binary: the bearing file and the [`Setup`] under
//! `resources/`, and the GUID / instantiation token that ties them to one modelDescription.xml.

use std::path::Path;

use tiltpad::config::{BearingConfig, OperatingPoint};
use tiltpad::dynamics::InputLimits;
use tiltpad::dynamics::rotor::RotorKindName;
use tiltpad::equilibrium::equilibrium;
use tiltpad::model::BearingModel;

use crate::variables::{Coupling, Field, GRAVITY, Setup, Starts, Version, table};

/// The bearing file inside the FMU.
pub const BEARING_FILE: &str = "bearing.json";
/// The [`Setup`] inside the FMU.
pub const SETUP_FILE: &str = "tiltpad-fmu.json";

/// The setup of an FMU for a bearing file: start values from the file; for a bearing FMU the
/// journal starts at the static equilibrium (one equilibrium solve, done here once).
pub fn setup_for(config_text: &str, coupling: Coupling, version: Version) -> Result<Setup, String> {
    let cfg = BearingConfig::from_json(config_text).map_err(|e| e.to_string())?;
    let bearing = cfg.validate().map_err(|e| e.to_string())?;
    let op = cfg
        .operating_point()
        .map_err(|e| e.to_string())?
        .ok_or("operating: missing; allowed: an operating point {\"speed_rpm\", \"load\"} (the FMU's start values)")?;
    let rotor = cfg.rotor.unwrap_or_default();
    let load = op.load;
    let journal_mass = match rotor.kind {
        Some(RotorKindName::Rigid) => rotor.mass.unwrap_or(0.0),
        // A rigid-rotor share of a Jeffcott rotor: its journal plus half the disk.
        Some(RotorKindName::Jeffcott) => rotor.journal_mass.unwrap_or(0.0) + 0.5 * rotor.disk_mass.unwrap_or(0.0),
        None => load[0].hypot(load[1]) / GRAVITY,
    };
    if coupling == Coupling::Journal && !(journal_mass > 0.0) {
        return Err(
            "rotor: missing; allowed: a rotor section (or a static load, whose weight is then the journal mass)".into(),
        );
    }
    let journal = match coupling {
        Coupling::Journal => [0.0, 0.0],
        Coupling::Bearing => {
            let mut model = BearingModel::new(bearing.clone());
            let eq = equilibrium(&mut model, &OperatingPoint { omega: op.omega, load })
                .map_err(|e| format!("no static equilibrium at the file's operating point: {e}"))?;
            [eq.x, eq.y]
        }
    };
    let limits = InputLimits::of(&bearing);
    limits.check_speed(op.omega).map_err(|e| format!("operating.speed_rpm: {e}"))?;
    if load[0].hypot(load[1]) > limits.max_force {
        return Err(format!(
            "operating.load: {} N; allowed: up to {:.4e} N (50 MPa on L·D)",
            load[0].hypot(load[1]),
            limits.max_force
        ));
    }
    let setup = Setup {
        coupling,
        version,
        rerun: cfg!(feature = "rerun"),
        pads: bearing.pads.len(),
        thermal: bearing.thermal.is_some(),
        pivot_parameter: cfg.has_uniform_linear_pivots(),
        // Massless pads only: a pad with inertia or mass has rate states of its own, which the
        // fixed state vector of Model Exchange does not hold.
        model_exchange: coupling == Coupling::Journal && bearing.pad_inertia == 0.0 && bearing.pad_mass == 0.0,
        max_speed: limits.max_speed,
        max_force: limits.max_force,
        radius: bearing.radius,
        length: bearing.length,
        pad_clearance: bearing.clearance,
        starts: Starts {
            speed: op.omega,
            static_load: load,
            journal_mass: journal_mass.max(0.0),
            unbalance: rotor.unbalance,
            cross_coupling: rotor.cross_coupling,
            viscosity: bearing.viscosity,
            pivot_stiffness: cfg.pivot_stiffness.unwrap_or(0.0),
            journal,
        },
    };
    // A start value outside its declared bounds would make a modelDescription.xml that
    // contradicts itself, and an FMU whose defaults its own setters refuse.
    for v in table(&setup) {
        if let (Some(x), Field::Param(_) | Field::Input(_)) = (v.start, v.field) {
            let (lo, hi) = (v.min.unwrap_or(f64::NEG_INFINITY), v.max.unwrap_or(f64::INFINITY));
            if !(lo..=hi).contains(&x) {
                return Err(format!(
                    "the bearing file's {} = {x} is outside what the FMU accepts for it: {lo:e} to {hi:e}",
                    v.name
                ));
            }
        }
    }
    Ok(setup)
}

/// The GUID (FMI 2) / instantiation token (FMI 3): a hash of everything the modelDescription is
/// generated from, so that a binary, its resources and its XML are checked to belong together.
pub fn guid(setup: &Setup, config_text: &str) -> String {
    let setup_text = serde_json::to_string(setup).expect("serialisable");
    let mut h = [0xcbf2_9ce4_8422_2325u64, 0x6c62_272e_07bb_0142u64];
    for part in [env!("CARGO_PKG_VERSION"), setup_text.as_str(), config_text] {
        for &b in part.as_bytes().iter().chain(&[0u8]) {
            for (k, v) in h.iter_mut().enumerate() {
                *v ^= b as u64 + k as u64;
                *v = v.wrapping_mul(0x0000_0100_0000_01b3);
            }
        }
    }
    let x = ((h[0] as u128) << 64) | h[1] as u128;
    let s = format!("{x:032x}");
    format!("{{{}-{}-{}-{}-{}}}", &s[0..8], &s[8..12], &s[12..16], &s[16..20], &s[20..32])
}

/// Read the resources of an unpacked FMU.
pub fn load(resources: &Path) -> Result<(Setup, BearingConfig, String), String> {
    let read = |name: &str| {
        let p = resources.join(name);
        std::fs::read_to_string(&p).map_err(|e| format!("cannot read {}: {e}", p.display()))
    };
    let setup_text = read(SETUP_FILE)?;
    let setup: Setup =
        serde_json::from_str(&setup_text).map_err(|e| format!("{SETUP_FILE} in the resources is not valid: {e}"))?;
    let config_text = read(BEARING_FILE)?;
    let cfg = BearingConfig::from_json(&config_text).map_err(|e| format!("{BEARING_FILE}: {e}"))?;
    cfg.validate().map_err(|e| format!("{BEARING_FILE}: {e}"))?;
    Ok((setup, cfg, config_text))
}
