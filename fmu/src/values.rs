//! The values a host sets: parameters and inputs, each checked where it enters (a setter, a
//! restored or a deserialised FMU state) with the same rules, named as the FMU names them.

use serde::{Deserialize, Serialize};
use tiltpad::dynamics::speed::REVERSE_ROTATION;
use tiltpad::error::InputError;

use crate::variables::{
    Axis, DEFAULT_MAX_STEP_EVALUATIONS, DEFAULT_MAX_STEP_SECONDS, Field, INTEGRATOR_TYPE, Input, MODEL_TYPE, Motion,
    Param, Setup, bounds, declares,
};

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
    /// The wall-clock budget of one doStep [s]. A state saved before it existed has the default.
    #[serde(default = "default_max_step_seconds")]
    pub max_step_seconds: f64,
}

fn default_max_step_seconds() -> f64 {
    DEFAULT_MAX_STEP_SECONDS
}

pub fn bad(field: &str, value: impl std::fmt::Display, allowed: impl Into<String>) -> String {
    InputError::new(field, value, allowed).to_string()
}

/// A bound as a user reads it and can type it back: exact (the shortest decimal that is the
/// same double), in exponent form when long.
fn number(x: f64) -> String {
    if x != 0.0 && !(1e-3..1e6).contains(&x.abs()) { format!("{x:e}") } else { format!("{x}") }
}

/// The unit and the reason of a parameter's or input's bounds, for the message that refuses a
/// value past them.
fn why(field: Field) -> (&'static str, &'static str) {
    const FILM: &str = "the largest load any oil film carries is 50 MPa on L·D";
    match field {
        Field::Param(Param::StaticLoad(_)) | Field::Input(Input::ExternalForce(_)) => ("N", FILM),
        Field::Param(Param::JournalMass) => (
            "kg",
            "from 1 % of the steel journal's own mass to the mass whose weight is the largest load any oil film carries (50 MPa on L·D)",
        ),
        Field::Param(Param::Unbalance) => (
            "kg.m",
            "at most the unbalance whose force at the start speed is the largest load any oil film carries (50 MPa on L·D)",
        ),
        Field::Param(Param::CrossCoupling) => {
            ("N/m", "|Q| Cp at most the largest load any oil film carries (50 MPa on L·D)")
        }
        Field::Param(Param::Viscosity) => {
            ("Pa.s", "liquid lubricants, from hot water to the heaviest gear oils cold; 0 is no lubricant")
        }
        Field::Param(Param::PivotStiffness) => ("N/m", "0 = rigid pivots"),
        Field::Param(Param::RelativeTolerance) => ("", "the internal integrator's relative tolerance"),
        Field::Param(Param::MinFilmFraction) => ("", "a fraction of the pad clearance"),
        Field::Param(Param::MaxStepEvaluations) => ("", "evaluations of the bearing per doStep"),
        Field::Param(Param::MaxStepSeconds) => ("s", "the wall-clock time one doStep may spend"),
        Field::Input(Input::Journal(Motion::Vx | Motion::Vy)) => (
            "m/s",
            "the journal centre orbiting the pad clearance at the speed limit, a journal surface speed of 200 m/s",
        ),
        _ => ("", "as modelDescription.xml declares"),
    }
}

/// One value of a parameter or input (`name` as the FMU names it) against its declared bounds
/// ([`bounds`], inclusive, the ones in modelDescription.xml): every value a host sets is checked
/// by itself, so that a later value of the same variable in one call cannot hide it.
pub fn check_value(setup: &Setup, field: Field, name: &str, v: f64) -> Result<(), String> {
    if !v.is_finite() {
        return Err(bad(name, v, "a finite number"));
    }
    match field {
        Field::Input(Input::Speed) if v < 0.0 => return Err(bad(name, v, REVERSE_ROTATION)),
        Field::Input(Input::Speed) if v > setup.max_speed => {
            return Err(bad(
                name,
                format!("{v} rad/s"),
                format!("0 to {} rad/s (a journal surface speed of 200 m/s)", number(setup.max_speed)),
            ));
        }
        Field::Param(Param::Model) if MODEL_TYPE.item(v as i64).is_none() || v.fract() != 0.0 => {
            return Err(bad(name, v, MODEL_TYPE.allowed()));
        }
        Field::Param(Param::Integrator) if INTEGRATOR_TYPE.item(v as i64).is_none() || v.fract() != 0.0 => {
            return Err(bad(name, v, INTEGRATOR_TYPE.allowed()));
        }
        _ => {}
    }
    let (lo, hi) = bounds(setup, field);
    if lo.is_some_and(|lo| v < lo) || hi.is_some_and(|hi| v > hi) {
        let (unit, reason) = why(field);
        let range = match (lo, hi) {
            (Some(lo), Some(hi)) => format!("{} to {}", number(lo), number(hi)),
            (Some(lo), None) => format!(">= {}", number(lo)),
            (None, Some(hi)) => format!("<= {}", number(hi)),
            (None, None) => unreachable!("a value past no bound"),
        };
        let unit = if unit.is_empty() { String::new() } else { format!(" {unit}") };
        return Err(bad(name, v, format!("{range}{unit} ({reason})")));
    }
    Ok(())
}

/// Each field's value `(field, name, value)`, for a check of them all: those of the table, and
/// the others (the FMU does not have them: a bearing FMU has no journal mass) held at their
/// start values.
fn check_all(setup: &Setup, values: &[(Field, &str, f64)], starts: &[(Field, &str, f64)]) -> Result<(), String> {
    for (&(field, name, v), &(_, _, start)) in values.iter().zip(starts) {
        if declares(setup, field) {
            check_value(setup, field, name, v)?;
        } else if v != start {
            return Err(bad(name, v, format!("{start}: this FMU has no {name} variable, it keeps its start value")));
        }
    }
    Ok(())
}

impl Params {
    /// The start values (those of modelDescription.xml).
    pub fn start(setup: &Setup) -> Self {
        let s = setup.starts;
        Params {
            static_load: s.static_load,
            journal_mass: s.journal_mass,
            unbalance: s.unbalance,
            cross_coupling: s.cross_coupling,
            viscosity: s.viscosity,
            pivot_stiffness: s.pivot_stiffness,
            model: 1,
            integrator: 1,
            relative_tolerance: tiltpad::dynamics::DEFAULT_RTOL,
            min_film_fraction: 0.02,
            max_step_evaluations: DEFAULT_MAX_STEP_EVALUATIONS as i64,
            max_step_seconds: DEFAULT_MAX_STEP_SECONDS,
        }
    }

    fn fields(&self) -> [(Field, &'static str, f64); 12] {
        use Param::*;
        let p = Field::Param;
        [
            (p(StaticLoad(Axis::X)), "static_load_x", self.static_load[0]),
            (p(StaticLoad(Axis::Y)), "static_load_y", self.static_load[1]),
            (p(JournalMass), "journal_mass", self.journal_mass),
            (p(Unbalance), "unbalance", self.unbalance),
            (p(CrossCoupling), "cross_coupling", self.cross_coupling),
            (p(Viscosity), "viscosity", self.viscosity),
            (p(PivotStiffness), "pivot_stiffness", self.pivot_stiffness),
            (p(Model), "model", self.model as f64),
            (p(Integrator), "integrator", self.integrator as f64),
            (p(RelativeTolerance), "relative_tolerance", self.relative_tolerance),
            (p(MinFilmFraction), "min_film_fraction", self.min_film_fraction),
            (p(MaxStepSeconds), "max_step_seconds", self.max_step_seconds),
        ]
    }

    /// Every value in its declared range, named as the FMU names it, and the static load's
    /// magnitude.
    pub fn validate(&self, setup: &Setup) -> Result<(), String> {
        check_all(setup, &self.fields(), &Params::start(setup).fields())?;
        // The integer is checked as the double a host could have set (beyond 2^53 it is not one).
        let evaluations = Field::Param(Param::MaxStepEvaluations);
        check_value(setup, evaluations, "max_step_evaluations", self.max_step_evaluations as f64)?;
        let load = self.static_load[0].hypot(self.static_load[1]);
        if load > setup.max_force {
            return Err(bad(
                "static_load_x, static_load_y",
                format!("a load of {load} N"),
                format!("a magnitude up to {:.4e} N (50 MPa on L·D)", setup.max_force),
            ));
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
    /// d(journal_vx, journal_vy)/dt given with the journal velocity (FMI 2 input derivatives,
    /// bearing coupling): the journal's acceleration over the step, 0 = moving on at its velocity.
    #[serde(default)]
    pub journal_acceleration: [f64; 2],
}

impl InputValues {
    /// The start values (those of modelDescription.xml).
    pub fn start(setup: &Setup) -> Self {
        let s = setup.starts;
        InputValues {
            speed: s.speed,
            speed_rate: 0.0,
            external: [0.0; 2],
            journal: [s.journal[0], s.journal[1], 0.0, 0.0],
            journal_acceleration: [0.0; 2],
        }
    }

    fn fields(&self) -> [(Field, &'static str, f64); 7] {
        use Input::*;
        let j = |m: Motion, name| (Field::Input(Journal(m)), name, self.journal[m.index()]);
        [
            (Field::Input(Speed), "speed", self.speed),
            (Field::Input(ExternalForce(Axis::X)), "external_force_x", self.external[0]),
            (Field::Input(ExternalForce(Axis::Y)), "external_force_y", self.external[1]),
            j(Motion::X, "journal_x"),
            j(Motion::Y, "journal_y"),
            j(Motion::Vx, "journal_vx"),
            j(Motion::Vy, "journal_vy"),
        ]
    }

    /// Every value finite and within its declared range, and the external force's magnitude.
    pub fn validate(&self, setup: &Setup) -> Result<(), String> {
        if !self.speed_rate.is_finite() {
            return Err(bad("speed derivative", self.speed_rate, "a finite number"));
        }
        for (name, a) in ["journal_vx derivative", "journal_vy derivative"].iter().zip(self.journal_acceleration) {
            if !a.is_finite() {
                return Err(bad(name, a, "a finite number"));
            }
        }
        check_all(setup, &self.fields(), &InputValues::start(setup).fields())?;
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
    use crate::variables::{Coupling, Starts, Version};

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
            model_exchange: true,
            max_speed: 3937.0,
            max_force: 3.1e5,
            radius: 0.0508,
            length: 0.06096,
            pad_clearance: 112e-6,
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
            relative_tolerance: tiltpad::dynamics::DEFAULT_RTOL,
            min_film_fraction: 0.02,
            max_step_evaluations: 50_000,
            max_step_seconds: 10.0,
        }
    }

    #[test]
    fn every_parameter_is_checked_with_its_name() {
        let s = setup();
        assert!(params().validate(&s).is_ok());
        let cases: [(&str, fn(&mut Params)); 11] = [
            ("viscosity", |p| p.viscosity = -1e308),
            ("relative_tolerance", |p| p.relative_tolerance = -9.2e18),
            ("model", |p| p.model = 5),
            ("integrator", |p| p.integrator = 0),
            ("journal_mass", |p| p.journal_mass = 0.0),
            ("unbalance", |p| p.unbalance = -1.0),
            ("min_film_fraction", |p| p.min_film_fraction = 1.0),
            ("max_step_evaluations", |p| p.max_step_evaluations = 0),
            ("max_step_seconds", |p| p.max_step_seconds = 0.0),
            ("max_step_seconds", |p| p.max_step_seconds = 1e7),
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
    fn every_declared_bound_is_the_check_on_it_and_just_past_it() {
        for coupling in [Coupling::Journal, Coupling::Bearing] {
            for version in [Version::Fmi2, Version::Fmi3] {
                let s = Setup { coupling, version, ..setup() };
                let mut probed = 0;
                for v in crate::variables::table(&s) {
                    for (bound, past) in [(v.min, v.min.map(f64::next_down)), (v.max, v.max.map(f64::next_up))] {
                        let (Some(bound), Some(past)) = (bound, past) else { continue };
                        assert_eq!(check_value(&s, v.field, &v.name, bound), Ok(()), "{} on {bound:e}", v.name);
                        let e = check_value(&s, v.field, &v.name, past).expect_err(&v.name);
                        assert!(e.contains(&format!("`{}`", v.name)), "{e}");
                        probed += 1;
                    }
                }
                assert!(probed >= 20, "{coupling:?} {version:?}: {probed} bounds");
            }
        }
    }

    #[test]
    fn inputs_within_limits_and_reverse_rotation_refused_with_the_reason() {
        let s = setup();
        let ok = InputValues {
            speed: 733.0,
            speed_rate: 0.0,
            external: [0.0; 2],
            journal: [0.0; 4],
            journal_acceleration: [0.0; 2],
        };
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
