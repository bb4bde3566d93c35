//! The values a host sets: parameters and inputs, each checked where it enters (a setter, a
//! restored or a deserialised FMU state) with the same rules, named as the FMU names them.

use serde::{Deserialize, Serialize};
use tiltpad::dynamics::speed::REVERSE_ROTATION;
use tiltpad::error::InputError;

use crate::variables::{Coupling, INTEGRATOR_TYPE, MODEL_TYPE, Setup};

/// Parameter values (fixed after initialisation).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Params {
    pub static_load: [f64; 2],
    pub journal_mass: f64,
    pub unbalance: f64,
    pub cross_coupling: f64,
    pub viscosity: f64,
    pub pivot_stiffness: f64,
    /// An item of [`MODEL_TYPE`].
    pub model: i64,
    /// An item of [`INTEGRATOR_TYPE`].
    pub integrator: i64,
    pub relative_tolerance: f64,
    pub min_film_fraction: f64,
    pub max_step_evaluations: i64,
}

pub fn bad(field: &str, value: impl std::fmt::Display, allowed: impl Into<String>) -> String {
    InputError::new(field, value, allowed).to_string()
}

impl Params {
    /// Every value in its range, named as the FMU names it.
    pub fn validate(&self, setup: &Setup) -> Result<(), String> {
        let finite = [
            ("static_load_x", self.static_load[0]),
            ("static_load_y", self.static_load[1]),
            ("journal_mass", self.journal_mass),
            ("unbalance", self.unbalance),
            ("cross_coupling", self.cross_coupling),
            ("viscosity", self.viscosity),
            ("pivot_stiffness", self.pivot_stiffness),
            ("relative_tolerance", self.relative_tolerance),
            ("min_film_fraction", self.min_film_fraction),
        ];
        if let Some((name, v)) = finite.iter().find(|(_, v)| !v.is_finite()) {
            return Err(bad(name, v, "a finite number"));
        }
        let load = self.static_load[0].hypot(self.static_load[1]);
        if load > setup.max_force {
            return Err(bad(
                "static_load_x, static_load_y",
                format!("a load of {load} N"),
                format!("a magnitude up to {:.4e} N (50 MPa on L·D)", setup.max_force),
            ));
        }
        if setup.coupling == Coupling::Journal && !(self.journal_mass > 0.0) {
            return Err(bad("journal_mass", self.journal_mass, "a mass > 0 kg"));
        }
        for (name, v) in [("unbalance", self.unbalance), ("pivot_stiffness", self.pivot_stiffness)] {
            if v < 0.0 {
                return Err(bad(name, v, "a value >= 0"));
            }
        }
        if !(self.viscosity > 0.0) {
            return Err(bad("viscosity", self.viscosity, "a viscosity > 0 Pa.s"));
        }
        if MODEL_TYPE.item(self.model).is_none() {
            return Err(bad("model", self.model, MODEL_TYPE.allowed()));
        }
        if INTEGRATOR_TYPE.item(self.integrator).is_none() {
            return Err(bad("integrator", self.integrator, INTEGRATOR_TYPE.allowed()));
        }
        if !(self.relative_tolerance > 0.0 && self.relative_tolerance < 0.1) {
            return Err(bad("relative_tolerance", self.relative_tolerance, "(0, 0.1)"));
        }
        if !(self.min_film_fraction > 0.0 && self.min_film_fraction < 1.0) {
            return Err(bad("min_film_fraction", self.min_film_fraction, "(0, 1): a fraction of the pad clearance"));
        }
        if !(10..=100_000_000).contains(&self.max_step_evaluations) {
            return Err(bad("max_step_evaluations", self.max_step_evaluations, "10 to 100000000"));
        }
        Ok(())
    }
}

/// Input values as last set by the host.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct InputValues {
    pub speed: f64,
    /// dΩ/dt given with the speed (FMI 2 input derivative), 0 = held.
    pub speed_rate: f64,
    pub external: [f64; 2],
    pub journal: [f64; 4],
}

impl InputValues {
    /// Every value finite and within the model's limits.
    pub fn validate(&self, setup: &Setup) -> Result<(), String> {
        let named = [
            ("speed", self.speed),
            ("speed derivative", self.speed_rate),
            ("external_force_x", self.external[0]),
            ("external_force_y", self.external[1]),
            ("journal_x", self.journal[0]),
            ("journal_y", self.journal[1]),
            ("journal_vx", self.journal[2]),
            ("journal_vy", self.journal[3]),
        ];
        if let Some((name, v)) = named.iter().find(|(_, v)| !v.is_finite()) {
            return Err(bad(name, v, "a finite number"));
        }
        if self.speed < 0.0 {
            return Err(bad("speed", self.speed, REVERSE_ROTATION));
        }
        if self.speed > setup.max_speed {
            return Err(bad(
                "speed",
                format!("{} rad/s", self.speed),
                format!("0 to {:.1} rad/s (a journal surface speed of 200 m/s)", setup.max_speed),
            ));
        }
        let force = self.external[0].hypot(self.external[1]);
        if force > setup.max_force {
            return Err(bad(
                "external_force_x, external_force_y",
                format!("a force of {force} N"),
                format!("a magnitude up to {:.4e} N (50 MPa on L·D: no oil film carries more)", setup.max_force),
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::variables::{Starts, Version};

    fn setup() -> Setup {
        Setup {
            coupling: Coupling::Journal,
            version: Version::Fmi2,
            pads: 5,
            starts: Starts {
                speed: 733.0,
                static_load: [10670.0, 0.0],
                journal_mass: 1088.0,
                unbalance: 0.0,
                cross_coupling: 0.0,
                viscosity: 0.0067,
                pivot_stiffness: 0.0,
                journal: [0.0, 0.0],
            },
            rerun: false,
            thermal: false,
            pivot_parameter: true,
            max_speed: 3937.0,
            max_force: 3.1e5,
        }
    }

    fn params() -> Params {
        let s = setup().starts;
        Params {
            static_load: s.static_load,
            journal_mass: s.journal_mass,
            unbalance: 0.0,
            cross_coupling: 0.0,
            viscosity: s.viscosity,
            pivot_stiffness: 0.0,
            model: 1,
            integrator: 1,
            relative_tolerance: 1e-6,
            min_film_fraction: 0.02,
            max_step_evaluations: 50_000,
        }
    }

    #[test]
    fn every_parameter_is_checked_with_its_name() {
        let s = setup();
        assert!(params().validate(&s).is_ok());
        let cases: [(&str, fn(&mut Params)); 9] = [
            ("viscosity", |p| p.viscosity = -1e308),
            ("relative_tolerance", |p| p.relative_tolerance = -9.2e18),
            ("model", |p| p.model = 4),
            ("integrator", |p| p.integrator = 0),
            ("journal_mass", |p| p.journal_mass = 0.0),
            ("unbalance", |p| p.unbalance = -1.0),
            ("min_film_fraction", |p| p.min_film_fraction = 1.0),
            ("max_step_evaluations", |p| p.max_step_evaluations = 0),
            ("static_load_x", |p| p.static_load[0] = 1e9),
        ];
        for (name, spoil) in cases {
            let mut p = params();
            spoil(&mut p);
            let e = p.validate(&s).unwrap_err();
            assert!(e.contains(name), "{name}: {e}");
        }
    }

    #[test]
    fn inputs_within_limits_and_reverse_rotation_refused_with_the_reason() {
        let s = setup();
        let ok = InputValues { speed: 733.0, speed_rate: 0.0, external: [0.0; 2], journal: [0.0; 4] };
        assert!(ok.validate(&s).is_ok());
        let e = InputValues { speed: 1e300, ..ok }.validate(&s).unwrap_err();
        assert!(e.contains("200 m/s"), "{e}");
        let e = InputValues { speed: -10.0, ..ok }.validate(&s).unwrap_err();
        assert!(e.contains("mirrored bearing"), "{e}");
        let e = InputValues { external: [1e7, 0.0], ..ok }.validate(&s).unwrap_err();
        assert!(e.contains("50 MPa"), "{e}");
        assert!(InputValues { speed_rate: f64::NAN, ..ok }.validate(&s).is_err());
    }
}
