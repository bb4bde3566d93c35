//! The bearing definition file (JSON, SI units) and its validation.
//!
//! The file format is a contract shared by the CLI, scripts, tests and the FMU; every field is
//! listed in docs/guide.md and docs/reference.md, generated from [`fields::FIELDS`].
//! Unknown keys are rejected, and every value outside the model's range is reported with the
//! field's path, the value and the allowed range.

pub mod fields;
pub mod machine;

use serde::Deserialize;
use std::f64::consts::PI;

pub use crate::equilibrium::OperatingPoint;
use crate::error::{InputError, finite, non_negative, positive};
use crate::geometry::{Bearing, Cavitation, Grid, PadGeometry};

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BearingConfig {
    #[serde(default)]
    pub name: Option<String>,
    /// m
    pub journal_diameter: f64,
    /// m, pad axial length
    pub length: f64,
    /// m, machined radial clearance Cp
    pub pad_clearance: f64,
    pub pads: PadsConfig,
    /// kg m² about the pivot; 0 = massless pad
    #[serde(default)]
    pub pad_inertia: Option<f64>,
    /// m, pad thickness at the pivot
    #[serde(default)]
    pub pad_thickness: Option<f64>,
    /// kg/m³; with `pad_thickness`, gives pad inertia and mass when they are not given
    #[serde(default)]
    pub pad_density: Option<f64>,
    /// kg, pad mass for the radial pivot DOF
    #[serde(default)]
    pub pad_mass: Option<f64>,
    /// N/m per pad; null = rigid pivot
    #[serde(default)]
    pub pivot_stiffness: Option<f64>,
    /// A Hertz contact pivot for every pad (instead of `pivot_stiffness`)
    #[serde(default)]
    pub pivot: Option<PivotConfig>,
    pub lubricant: LubricantConfig,
    #[serde(default)]
    pub turbulence: TurbulenceConfig,
    /// transition Reynolds number (onset) for `"turbulence": "auto"`; default 41.2 √(R/Cp)
    #[serde(default)]
    pub transition_reynolds: Option<f64>,
    /// fully turbulent nominal Reynolds number for `"turbulence": "auto"`; default 1.6 × the onset
    #[serde(default)]
    pub turbulent_reynolds: Option<f64>,
    #[serde(default)]
    pub cavitation: CavitationConfig,
    #[serde(default)]
    pub grid: Option<GridConfig>,
    #[serde(default)]
    pub operating: Option<OperatingConfig>,
    /// Rotor carried by the bearing, for the time domain and `modes`.
    #[serde(default)]
    pub rotor: Option<crate::dynamics::RotorConfig>,
    /// Thermohydrodynamics (see [`crate::thermal`]); absent: isoviscous at `lubricant.viscosity`.
    #[serde(default)]
    pub thermal: Option<ThermalConfig>,
}

/// The `thermal` section: the lubricant's viscosity against temperature, its specific heat, the
/// supply temperature and the groove mixing.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ThermalConfig {
    /// An ISO VG grade, `"ISO VG 32"` (32, 46 or 68, viscosity index 100).
    #[serde(default)]
    pub lubricant: Option<String>,
    /// Or two points [[°C, mm²/s], [°C, mm²/s]] of the kinematic viscosity (Walther, ASTM D341).
    #[serde(default)]
    pub kinematic_viscosity: Option<[[f64; 2]; 2]>,
    /// J/(kg K); default 2000 (mineral oil at 60 to 80 °C, Cragoe 1929).
    #[serde(default)]
    pub specific_heat: Option<f64>,
    /// °C
    pub supply_temperature: f64,
    /// Hot-oil carry-over coefficient λ in [0, 1]; default 0.8.
    #[serde(default)]
    pub mixing: Option<f64>,
    /// m³/s; given: groove mixing from the flow balance instead of `mixing`.
    #[serde(default)]
    pub supply_flow: Option<f64>,
    /// W/(m K); given: heat conducts across the film into the pads and the journal.
    #[serde(default)]
    pub pad_conductivity: Option<f64>,
    /// W/(m K); default 0.13.
    #[serde(default)]
    pub oil_conductivity: Option<f64>,
    /// W/(m² K), pad back and sides to the oil; required with `pad_conductivity`.
    #[serde(default)]
    pub pad_convection: Option<f64>,
    /// W/(m² K), pad leading/trailing faces and axial ends; default `pad_convection`.
    #[serde(default)]
    pub pad_side_convection: Option<f64>,
    #[serde(default)]
    pub pad_end_convection: Option<f64>,
    /// °C; default the supply temperature.
    #[serde(default)]
    pub housing_oil_temperature: Option<f64>,
    /// °C; default: from the journal's heat balance.
    #[serde(default)]
    pub journal_temperature: Option<f64>,
    /// true: the pads' thermal bow, elastic bending and free expansion and the journal's and
    /// shell's thermal growth are fed back into the film; default false (rigid, cold geometry).
    #[serde(default)]
    pub pad_deformation: Option<bool>,
    /// Pa; default 2.07e11 (steel).
    #[serde(default)]
    pub pad_elastic_modulus: Option<f64>,
    /// Default 0.3.
    #[serde(default)]
    pub pad_poisson_ratio: Option<f64>,
    /// 1/K; default 1.17e-5 (carbon steel), for the pads, journal and shell alike.
    #[serde(default)]
    pub pad_expansion: Option<f64>,
    #[serde(default)]
    pub journal_expansion: Option<f64>,
    #[serde(default)]
    pub shell_expansion: Option<f64>,
    /// °C; the temperature of the given (cold) clearances; default 20.
    #[serde(default)]
    pub reference_temperature: Option<f64>,
    /// °C; default the oil around the pads (the housing oil temperature, else the supply).
    #[serde(default)]
    pub shell_temperature: Option<f64>,
}

/// Either a uniform set of pads or an explicit list.
#[derive(Debug, Clone)]
pub enum PadsConfig {
    Uniform(UniformPads),
    List(Vec<PadConfig>),
}

/// Deserialise one of the shapes a value may take, by its JSON kind, so that an error names the
/// field inside it (`count`, `[2].arc_deg`) instead of serde's "did not match any variant of
/// untagged enum".
fn shaped<'de, D, T>(value: serde_json::Value) -> Result<T, D::Error>
where
    D: serde::Deserializer<'de>,
    T: serde::de::DeserializeOwned,
{
    use serde::de::Error;
    serde_path_to_error::deserialize(value).map_err(|e| {
        let path = e.path().to_string();
        let inner = e.into_inner();
        if path == "." { D::Error::custom(inner) } else { D::Error::custom(format!("{path}: {inner}")) }
    })
}

impl<'de> Deserialize<'de> for PadsConfig {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        let value = serde_json::Value::deserialize(d)?;
        match value {
            serde_json::Value::Object(_) => shaped::<D, _>(value).map(PadsConfig::Uniform),
            serde_json::Value::Array(_) => shaped::<D, _>(value).map(PadsConfig::List),
            other => Err(D::Error::custom(format!(
                "{other}: expected an object {{count, arc_deg, first_pivot_deg, ...}} or a list of pads"
            ))),
        }
    }
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UniformPads {
    pub count: i64,
    pub arc_deg: f64,
    #[serde(default = "half")]
    pub pivot_offset: f64,
    #[serde(default)]
    pub preload: f64,
    /// first pivot angle from +X in the direction of rotation, degrees
    pub first_pivot_deg: f64,
    #[serde(default)]
    pub fixed: bool,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PadConfig {
    pub pivot_deg: f64,
    pub arc_deg: f64,
    #[serde(default = "half")]
    pub pivot_offset: f64,
    #[serde(default)]
    pub preload: f64,
    #[serde(default)]
    pub fixed: bool,
    /// This pad's pivot stiffness [N/m] (overrides the bearing's)
    #[serde(default)]
    pub pivot_stiffness: Option<f64>,
    /// This pad's Hertz contact pivot (overrides the bearing's)
    #[serde(default)]
    pub pivot: Option<PivotConfig>,
}

/// A Hertz contact pivot (see [`crate::pivot`]); lengths in m, moduli in Pa.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PivotConfig {
    /// `ball_in_socket`, `sphere_in_cylinder` or `rocker_back`
    #[serde(rename = "type")]
    pub kind: PivotKind,
    /// Ball or rocker radius
    pub radius: f64,
    /// Socket, cylinder or rocker seat radius (concave); absent: a flat seat (not for a cylinder)
    #[serde(default)]
    pub seat_radius: Option<f64>,
    /// Rocker contact length (rocker_back)
    #[serde(default)]
    pub length: Option<f64>,
    /// Young's modulus and Poisson's ratio of both bodies (default steel: 206 GPa, 0.3)
    #[serde(default)]
    pub modulus: Option<f64>,
    #[serde(default)]
    pub poisson: Option<f64>,
    /// Depths below the contact to which the pad and the seat are compressed (rocker_back)
    #[serde(default)]
    pub pad_depth: Option<f64>,
    #[serde(default)]
    pub seat_depth: Option<f64>,
    /// Stiffness of the pad body and housing in series with the contact [N/m]
    #[serde(default)]
    pub structural_stiffness: Option<f64>,
    /// The rocker's law: `line_contact` (Hertz with depths, default) or `roark` (Roark's
    /// empirical fit for steel)
    #[serde(default)]
    pub law: Option<RockerLaw>,
}

#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum RockerLaw {
    LineContact,
    Roark,
}

#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum PivotKind {
    BallInSocket,
    SphereInCylinder,
    RockerBack,
}

impl PivotConfig {
    fn validate(&self, field: &str) -> Result<crate::pivot::Pivot, InputError> {
        use crate::pivot::{Contact, Pivot};
        let r = positive(&format!("{field}.radius"), self.radius)?;
        let seat = match self.seat_radius {
            Some(s) => {
                let s = positive(&format!("{field}.seat_radius"), s)?;
                if !(s > r) {
                    return Err(InputError::new(
                        format!("{field}.seat_radius"),
                        s,
                        format!("a concave seat larger than the radius {r} m"),
                    ));
                }
                s
            }
            None if self.kind == PivotKind::SphereInCylinder => {
                return Err(InputError::new(
                    format!("{field}.seat_radius"),
                    "missing",
                    "the cylinder's radius, > radius",
                ));
            }
            None => f64::INFINITY,
        };
        let e = positive(&format!("{field}.modulus"), self.modulus.unwrap_or(206e9))?;
        let nu = self.poisson.unwrap_or(0.3);
        if !(nu.is_finite() && (0.0..0.5).contains(&nu)) {
            return Err(InputError::new(format!("{field}.poisson"), nu, "[0, 0.5)"));
        }
        let e_star = e / (2.0 * (1.0 - nu * nu));
        let contact = match self.kind {
            PivotKind::BallInSocket => Contact::ball_in_socket(r, seat, e_star),
            PivotKind::SphereInCylinder => Contact::sphere_in_cylinder(r, seat, e_star),
            PivotKind::RockerBack => {
                let need = |name: &str, v: Option<f64>| match v {
                    Some(v) => positive(&format!("{field}.{name}"), v),
                    None => Err(InputError::new(
                        format!("{field}.{name}"),
                        "missing",
                        "a length > 0 m for a rocker_back pivot",
                    )),
                };
                let length = need("length", self.length)?;
                if self.law == Some(RockerLaw::Roark) {
                    for (name, given) in [
                        ("pad_depth", self.pad_depth.is_some()),
                        ("seat_depth", self.seat_depth.is_some()),
                        ("modulus", self.modulus.is_some()),
                        ("poisson", self.poisson.is_some()),
                    ] {
                        if given {
                            return Err(InputError::new(
                                format!("{field}.{name}"),
                                "given",
                                "absent with law \"roark\" (Roark's empirical fit is for steel and needs no depths)",
                            ));
                        }
                    }
                    Contact::Roark { length }
                } else {
                    let (dp, ds) = (need("pad_depth", self.pad_depth)?, need("seat_depth", self.seat_depth)?);
                    Contact::rocker_back(r, seat, length, [(e, nu, dp), (e, nu, ds)])
                }
            }
        };
        if self.law.is_some() && self.kind != PivotKind::RockerBack {
            return Err(InputError::new(format!("{field}.law"), "given", "only for a rocker_back pivot"));
        }
        for (name, v) in [("length", self.length), ("pad_depth", self.pad_depth), ("seat_depth", self.seat_depth)] {
            if v.is_some() && self.kind != PivotKind::RockerBack {
                return Err(InputError::new(format!("{field}.{name}"), "given", "only for a rocker_back pivot"));
            }
        }
        let structural =
            self.structural_stiffness.map(|k| positive(&format!("{field}.structural_stiffness"), k)).transpose()?;
        Ok(Pivot::Hertz { contact, structural })
    }
}

fn half() -> f64 {
    0.5
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LubricantConfig {
    /// Pa s (isoviscous film; absent when the `thermal` section gives the viscosity law)
    #[serde(default)]
    pub viscosity: Option<f64>,
    /// kg/m³
    pub density: f64,
}

#[derive(Debug, Clone, Copy, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum TurbulenceConfig {
    Laminar,
    #[default]
    Auto,
}

#[derive(Debug, Clone, Copy, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum CavitationConfig {
    #[default]
    Reynolds,
    Gumbel,
    /// full film, negative pressures kept (validation against full-Sommerfeld only)
    None,
}

#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridConfig {
    pub circumferential: i64,
    pub axial: i64,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OperatingConfig {
    pub speed_rpm: f64,
    #[serde(default)]
    pub load: LoadConfig,
}

impl ThermalConfig {
    /// The conduction options (`None` without `pad_conductivity`: the adiabatic film).
    fn conduction(&self, supply: f64, pad_thickness: f64) -> Result<Option<crate::lubricant::Conduction>, InputError> {
        let Some(k_pad) = self.pad_conductivity else {
            for (name, v) in [
                ("thermal.oil_conductivity", self.oil_conductivity),
                ("thermal.pad_convection", self.pad_convection),
                ("thermal.pad_side_convection", self.pad_side_convection),
                ("thermal.pad_end_convection", self.pad_end_convection),
                ("thermal.housing_oil_temperature", self.housing_oil_temperature),
                ("thermal.journal_temperature", self.journal_temperature),
            ] {
                if v.is_some() {
                    return Err(InputError::new(
                        name,
                        "given",
                        "only with thermal.pad_conductivity (heat into the pads)",
                    ));
                }
            }
            return Ok(None);
        };
        let in_range = |name: &str, v: f64, lo: f64, hi: f64, allowed: &str| {
            if v.is_finite() && (lo..=hi).contains(&v) { Ok(v) } else { Err(InputError::new(name, v, allowed)) }
        };
        let pad_conductivity =
            in_range("thermal.pad_conductivity", k_pad, 0.1, 500.0, "[0.1, 500] W/(m K) (steel ≈ 50, babbitt ≈ 24)")?;
        let oil_conductivity = match self.oil_conductivity {
            Some(k) => in_range("thermal.oil_conductivity", k, 0.05, 0.5, "[0.05, 0.5] W/(m K) (mineral oils ≈ 0.13)")?,
            None => 0.13,
        };
        let convection = match self.pad_convection {
            Some(h) => in_range("thermal.pad_convection", h, 0.0, 1e5, "[0, 1e5] W/(m² K)")?,
            None => {
                return Err(InputError::new(
                    "thermal.pad_convection",
                    "missing",
                    "a heat transfer coefficient in [0, 1e5] W/(m² K) from the pads' backs and sides to the oil (with thermal.pad_conductivity)",
                ));
            }
        };
        let side_convection = match self.pad_side_convection {
            Some(h) => in_range("thermal.pad_side_convection", h, 0.0, 1e5, "[0, 1e5] W/(m² K)")?,
            None => convection,
        };
        let end_convection = match self.pad_end_convection {
            Some(h) => in_range("thermal.pad_end_convection", h, 0.0, 1e5, "[0, 1e5] W/(m² K)")?,
            None => convection,
        };
        let housing_oil_temperature = match self.housing_oil_temperature {
            Some(t) => in_range("thermal.housing_oil_temperature", t, -20.0, 200.0, "[-20, 200] °C")?,
            None => supply,
        };
        let journal_temperature = self
            .journal_temperature
            .map(|t| in_range("thermal.journal_temperature", t, -20.0, 250.0, "[-20, 250] °C"))
            .transpose()?;
        if !(pad_thickness > 0.0) {
            return Err(InputError::new(
                "pad_thickness",
                pad_thickness,
                "a thickness > 0 m (the pads conduct heat: thermal.pad_conductivity is given)",
            ));
        }
        Ok(Some(crate::lubricant::Conduction {
            oil_conductivity,
            pad_conductivity,
            convection,
            side_convection,
            end_convection,
            housing_oil_temperature,
            journal_temperature,
        }))
    }

    /// The deformation options (`None` unless `pad_deformation` is true).
    fn deformation(
        &self,
        surroundings: f64,
        pad_thickness: f64,
    ) -> Result<Option<crate::lubricant::Deformation>, InputError> {
        let given = [
            ("thermal.pad_elastic_modulus", self.pad_elastic_modulus),
            ("thermal.pad_poisson_ratio", self.pad_poisson_ratio),
            ("thermal.pad_expansion", self.pad_expansion),
            ("thermal.journal_expansion", self.journal_expansion),
            ("thermal.shell_expansion", self.shell_expansion),
            ("thermal.reference_temperature", self.reference_temperature),
            ("thermal.shell_temperature", self.shell_temperature),
        ];
        if self.pad_deformation != Some(true) {
            for (name, v) in given {
                if v.is_some() {
                    return Err(InputError::new(name, "given", "only with thermal.pad_deformation: true"));
                }
            }
            return Ok(None);
        }
        let in_range = |name: &str, v: Option<f64>, default: f64, lo: f64, hi: f64, allowed: &str| match v {
            None => Ok(default),
            Some(v) if v.is_finite() && (lo..=hi).contains(&v) => Ok(v),
            Some(v) => Err(InputError::new(name, v, allowed)),
        };
        let steel = crate::lubricant::Deformation::steel(surroundings);
        let expansion = |name: &str, v: Option<f64>, default: f64| {
            in_range(name, v, default, 0.0, 1e-4, "[0, 1e-4] 1/K (steel ≈ 1.17e-5, babbitt ≈ 2.3e-5)")
        };
        let elastic_modulus = in_range(
            "thermal.pad_elastic_modulus",
            self.pad_elastic_modulus,
            steel.elastic_modulus,
            1e9,
            1e12,
            "[1e9, 1e12] Pa (steel ≈ 2.07e11)",
        )?;
        let poisson_ratio =
            in_range("thermal.pad_poisson_ratio", self.pad_poisson_ratio, steel.poisson_ratio, 0.0, 0.49, "[0, 0.49]")?;
        let pad_expansion = expansion("thermal.pad_expansion", self.pad_expansion, steel.pad_expansion)?;
        let journal_expansion =
            expansion("thermal.journal_expansion", self.journal_expansion, steel.journal_expansion)?;
        let shell_expansion = expansion("thermal.shell_expansion", self.shell_expansion, steel.shell_expansion)?;
        let reference_temperature = in_range(
            "thermal.reference_temperature",
            self.reference_temperature,
            steel.reference_temperature,
            -50.0,
            100.0,
            "[-50, 100] °C",
        )?;
        let shell_temperature = in_range(
            "thermal.shell_temperature",
            self.shell_temperature,
            steel.shell_temperature,
            -20.0,
            200.0,
            "[-20, 200] °C",
        )?;
        if !(pad_thickness > 0.0) {
            return Err(InputError::new(
                "pad_thickness",
                pad_thickness,
                "a thickness > 0 m (the pads deform: thermal.pad_deformation is true)",
            ));
        }
        Ok(Some(crate::lubricant::Deformation {
            elastic_modulus,
            poisson_ratio,
            pad_expansion,
            journal_expansion,
            shell_expansion,
            reference_temperature,
            shell_temperature,
        }))
    }

    fn validate(&self, density: f64, pad_thickness: f64) -> Result<crate::lubricant::ThermalModel, InputError> {
        use crate::lubricant::{Lubricant, ThermalModel, Walther};
        let law = match (&self.lubricant, &self.kinematic_viscosity) {
            (Some(_), Some(_)) => {
                return Err(InputError::new(
                    "thermal.kinematic_viscosity",
                    "given with thermal.lubricant",
                    "one of the two: an ISO VG grade or two viscosity points",
                ));
            }
            (Some(name), None) => {
                let digits: String = name.chars().filter(|c| c.is_ascii_digit()).collect();
                let upper = name.to_uppercase().replace(' ', "");
                match (upper.starts_with("ISOVG"), digits.parse::<u32>()) {
                    (true, Ok(g)) => Walther::iso_vg("thermal.lubricant", g)?,
                    _ => {
                        return Err(InputError::new(
                            "thermal.lubricant",
                            name,
                            "\"ISO VG 32\", \"ISO VG 46\" or \"ISO VG 68\"",
                        ));
                    }
                }
            }
            (None, Some([p1, p2])) => Walther::through("thermal.kinematic_viscosity", (p1[0], p1[1]), (p2[0], p2[1]))?,
            (None, None) => {
                return Err(InputError::new(
                    "thermal.lubricant",
                    "missing",
                    "an ISO VG grade (\"ISO VG 32\") or thermal.kinematic_viscosity [[40, ν40], [100, ν100]] in mm²/s",
                ));
            }
        };
        let specific_heat = match self.specific_heat {
            Some(c) if c.is_finite() && (500.0..=5000.0).contains(&c) => c,
            Some(c) => return Err(InputError::new("thermal.specific_heat", c, "[500, 5000] J/(kg K)")),
            None => 2000.0,
        };
        let t = self.supply_temperature;
        if !(t.is_finite() && (-20.0..=150.0).contains(&t)) {
            return Err(InputError::new("thermal.supply_temperature", t, "[-20, 150] °C"));
        }
        let supply_flow = match (self.supply_flow, self.mixing) {
            (Some(_), Some(_)) => {
                return Err(InputError::new(
                    "thermal.mixing",
                    "given with thermal.supply_flow",
                    "one of the two: a carry-over coefficient or the supply's flow rate (mixing from the flow balance)",
                ));
            }
            (Some(q), None) if q.is_finite() && q > 0.0 && q <= 0.1 => Some(q),
            (Some(q), None) => {
                return Err(InputError::new("thermal.supply_flow", q, "(0, 0.1] m³/s (1 L/min is 1.667e-5 m³/s)"));
            }
            (None, _) => None,
        };
        let mixing = match self.mixing {
            Some(m) if (0.0..=1.0).contains(&m) => m,
            Some(m) => return Err(InputError::new("thermal.mixing", m, "[0, 1] (hot-oil carry-over coefficient)")),
            None => 0.8,
        };
        let lubricant = Lubricant { law, density, specific_heat };
        let nu = law.kinematic(t);
        if !(nu.is_finite() && nu > 2.0) {
            return Err(InputError::new(
                "thermal.supply_temperature",
                t,
                format!("a temperature where the oil's viscosity is above 2 mm²/s (it is {nu:.3} mm²/s there)"),
            ));
        }
        let conduction = self.conduction(t, pad_thickness)?;
        let surroundings = conduction.map(|c| c.housing_oil_temperature).unwrap_or(t);
        let deformation = self.deformation(surroundings, pad_thickness)?;
        Ok(ThermalModel { lubricant, supply_temperature: t, mixing, supply_flow, conduction, deformation })
    }
}

/// A load along +X, or its two components [Wx, Wy].
#[derive(Debug, Clone, Copy)]
pub enum LoadConfig {
    AlongX(f64),
    Components([f64; 2]),
}

impl<'de> Deserialize<'de> for LoadConfig {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        let value = serde_json::Value::deserialize(d)?;
        match &value {
            serde_json::Value::Number(n) => {
                n.as_f64().map(LoadConfig::AlongX).ok_or_else(|| D::Error::custom(format!("{n}: not a finite number")))
            }
            serde_json::Value::Array(a) if a.len() == 2 => shaped::<D, _>(value).map(LoadConfig::Components),
            serde_json::Value::Array(a) => {
                Err(D::Error::custom(format!("{value}: {} components, expected two, [Wx, Wy] in N", a.len())))
            }
            other => Err(D::Error::custom(format!("{other}: expected a number (N along +X) or [Wx, Wy]"))),
        }
    }
}

impl Default for LoadConfig {
    fn default() -> Self {
        LoadConfig::AlongX(0.0)
    }
}

impl LoadConfig {
    pub fn components(&self) -> [f64; 2] {
        match *self {
            LoadConfig::AlongX(w) => [w, 0.0],
            LoadConfig::Components(w) => w,
        }
    }
}

impl BearingConfig {
    /// Parse a configuration from JSON text. Syntax errors, unknown keys and wrong types carry
    /// the line and column serde found them at (and the file, once [`load_file`] adds it).
    pub fn from_json(text: &str) -> Result<Self, InputError> {
        let de = &mut serde_json::Deserializer::from_str(text);
        let parsed: Result<Self, _> = serde_path_to_error::deserialize(de);
        parsed.map_err(|e| {
            // The path serde_path_to_error tracked: `lubricant.viscosity`, `pads[2].preload`.
            let path = e.path().to_string();
            let e = e.into_inner();
            let position = (e.line() > 0).then(|| (e.line(), e.column()));
            let full = e.to_string();
            // serde appends " at line L column C"; the position is reported on its own.
            let msg = match full.rfind(" at line ") {
                Some(i) => full[..i].to_string(),
                None => full.clone(),
            };
            let mut err = match e.classify() {
                serde_json::error::Category::Syntax | serde_json::error::Category::Eof => InputError::new(
                    "",
                    format!("not valid JSON ({msg})"),
                    "a bearing definition in JSON (see docs/guide.md)",
                ),
                _ => {
                    let hint = if path == "pads" {
                        "an object {count, arc_deg, pivot_offset, preload, first_pivot_deg, fixed} or a list of \
                         {pivot_deg, arc_deg, pivot_offset, preload, fixed} with no other keys"
                    } else if path.ends_with("load") {
                        "a number (N along +X) or [Wx, Wy]"
                    } else {
                        "a valid bearing definition (see docs/guide.md)"
                    };
                    let field = if path == "." { "(file)".to_string() } else { path };
                    InputError::new(field, msg, hint)
                }
            };
            err.position = position;
            err
        })
    }

    /// Validate every field and build the bearing model.
    pub fn validate(&self) -> Result<Bearing, InputError> {
        let d = positive("journal_diameter", self.journal_diameter)?;
        let radius = d / 2.0;
        let length = positive("length", self.length)?;
        let cp = positive("pad_clearance", self.pad_clearance)?;
        if cp > 0.02 * radius {
            return Err(InputError::new(
                "pad_clearance",
                cp,
                format!("(0, {:.3e}] m (2 % of the journal radius: the film must be thin)", 0.02 * radius),
            ));
        }
        let pads = self.pad_list()?;
        check_overlap(&pads)?;

        let thickness = match self.pad_thickness {
            Some(t) => non_negative("pad_thickness", t)?,
            None => 0.0,
        };
        let density_pad = self.pad_density.map(|r| positive("pad_density", r)).transpose()?;
        if density_pad.is_some() && self.pad_thickness.is_none() {
            return Err(InputError::new("pad_thickness", "missing", "a thickness > 0 m when pad_density is given"));
        }
        let (derived_inertia, derived_mass) = match density_pad {
            Some(rho) if thickness > 0.0 => sector_inertia(&pads, radius, cp, thickness, length, rho),
            Some(_) => {
                return Err(InputError::new("pad_thickness", thickness, "> 0 m when pad_density is given"));
            }
            None => (0.0, 0.0),
        };
        let pad_inertia = match self.pad_inertia {
            Some(i) => non_negative("pad_inertia", i)?,
            None => derived_inertia,
        };
        let pad_mass = match self.pad_mass {
            Some(m) => non_negative("pad_mass", m)?,
            None => derived_mass,
        };
        let mut pads = pads;
        self.assign_pivots(&mut pads)?;

        let density = positive("lubricant.density", self.lubricant.density)?;
        let thermal = self.thermal.as_ref().map(|t| t.validate(density, thickness)).transpose()?;
        let viscosity = match (self.lubricant.viscosity, &thermal) {
            (Some(_), Some(_)) => {
                return Err(InputError::new(
                    "lubricant.viscosity",
                    "given with a thermal section",
                    "absent: the thermal section's viscosity law gives it (at the supply temperature, and along each pad)",
                ));
            }
            (Some(mu), None) => positive("lubricant.viscosity", mu)?,
            (None, Some(t)) => t.reference_viscosity(),
            (None, None) => {
                return Err(InputError::new(
                    "lubricant.viscosity",
                    "missing",
                    "a viscosity > 0 Pa s (or a thermal section with a viscosity law)",
                ));
            }
        };
        let transition_reynolds = match self.turbulence {
            TurbulenceConfig::Laminar => {
                for (name, v) in
                    [("transition_reynolds", self.transition_reynolds), ("turbulent_reynolds", self.turbulent_reynolds)]
                {
                    if v.is_some() {
                        return Err(InputError::new(name, "given", "only with \"turbulence\": \"auto\""));
                    }
                }
                None
            }
            TurbulenceConfig::Auto => Some(match self.transition_reynolds {
                Some(re) => positive("transition_reynolds", re)?,
                None => 41.2 * (radius / cp).sqrt(),
            }),
        };
        let turbulent_reynolds = match (self.turbulent_reynolds, transition_reynolds) {
            (Some(re), Some(onset)) if !(re.is_finite() && re > onset) => {
                return Err(InputError::new(
                    "turbulent_reynolds",
                    re,
                    format!("a Reynolds number above the onset transition_reynolds = {onset:.1}"),
                ));
            }
            (re, _) => re,
        };
        let cavitation = match self.cavitation {
            CavitationConfig::Reynolds => Cavitation::Reynolds,
            CavitationConfig::Gumbel => Cavitation::Gumbel,
            CavitationConfig::None => Cavitation::None,
        };
        let grid = match self.grid {
            None => Grid::default(),
            Some(g) => {
                if !(4..=2000).contains(&g.circumferential) {
                    return Err(InputError::new("grid.circumferential", g.circumferential, "an integer in [4, 2000]"));
                }
                if !(2..=400).contains(&g.axial) || g.axial % 2 != 0 {
                    return Err(InputError::new(
                        "grid.axial",
                        g.axial,
                        "an even integer in [2, 400] (the mid-plane is a grid node)",
                    ));
                }
                Grid { circumferential: g.circumferential as usize, axial: g.axial as usize }
            }
        };
        self.check_operating()?;
        Ok(Bearing {
            name: self.name.clone().unwrap_or_else(|| "bearing".into()),
            radius,
            length,
            clearance: cp,
            pads,
            pad_thickness: thickness,
            pad_inertia,
            pad_mass,
            viscosity,
            density,
            transition_reynolds,
            turbulent_reynolds,
            cavitation,
            grid,
            thermal,
        })
    }

    /// The `operating` section's values, named by their paths in the file.
    fn check_operating(&self) -> Result<(), InputError> {
        let Some(op) = &self.operating else { return Ok(()) };
        positive("operating.speed_rpm", op.speed_rpm)?;
        match op.load {
            LoadConfig::AlongX(w) => {
                if !(w.is_finite() && w >= 0.0) {
                    return Err(InputError::new(
                        "operating.load",
                        w,
                        "a load >= 0 N along +X (give [Wx, Wy] for a load in another direction)",
                    ));
                }
            }
            LoadConfig::Components(w) => {
                finite("operating.load[0]", w[0])?;
                finite("operating.load[1]", w[1])?;
            }
        }
        Ok(())
    }

    /// Every tilting pad has the bearing's linear `pivot_stiffness` (or none): no Hertz contact
    /// and no per-pad pivot. Only then can one number (the FMU's `pivot_stiffness`) stand for the
    /// bearing's pivots.
    pub fn has_uniform_linear_pivots(&self) -> bool {
        let per_pad = match &self.pads {
            PadsConfig::Uniform(_) => false,
            PadsConfig::List(list) => list.iter().any(|p| p.pivot_stiffness.is_some() || p.pivot.is_some()),
        };
        self.pivot.is_none() && !per_pad
    }

    /// Each tilting pad's pivot: its own (`pads[k].pivot_stiffness` or `.pivot`), else the
    /// bearing's (`pivot_stiffness` or `pivot`), else rigid.
    fn assign_pivots(&self, pads: &mut [PadGeometry]) -> Result<(), InputError> {
        use crate::pivot::Pivot;
        let either = |field: &str, k: Option<f64>, h: &Option<PivotConfig>| -> Result<Option<Pivot>, InputError> {
            let dot = if field.is_empty() { String::new() } else { format!("{field}.") };
            match (k, h) {
                (Some(_), Some(_)) => Err(InputError::new(
                    format!("{dot}pivot"),
                    "given with pivot_stiffness",
                    "one of the two: a linear stiffness or a Hertz contact",
                )),
                (Some(k), None) => Ok(Some(Pivot::Linear(positive(&format!("{dot}pivot_stiffness"), k)?))),
                (None, Some(h)) => Ok(Some(h.validate(&format!("{dot}pivot"))?)),
                (None, None) => Ok(None),
            }
        };
        let bearing = either("", self.pivot_stiffness, &self.pivot)?;
        let own: Vec<Option<Pivot>> = match &self.pads {
            PadsConfig::Uniform(_) => vec![None; pads.len()],
            PadsConfig::List(list) => list
                .iter()
                .enumerate()
                .map(|(i, p)| either(&format!("pads[{i}]"), p.pivot_stiffness, &p.pivot))
                .collect::<Result<_, _>>()?,
        };
        for (k, (pad, own)) in pads.iter_mut().zip(own).enumerate() {
            if pad.fixed {
                if own.is_some() {
                    return Err(InputError::new(
                        format!("pads[{k}].pivot"),
                        "given",
                        "a tilting pad (a fixed pad has no pivot)",
                    ));
                }
                continue;
            }
            pad.pivot = own.or(bearing);
        }
        Ok(())
    }

    /// The operating point of the file, if it has one.
    pub fn operating_point(&self) -> Result<Option<OperatingPoint>, InputError> {
        self.operating.as_ref().map(|op| OperatingPoint::new(op.speed_rpm, op.load.components())).transpose()
    }

    fn pad_list(&self) -> Result<Vec<PadGeometry>, InputError> {
        match &self.pads {
            PadsConfig::Uniform(u) => {
                if !(1..=16).contains(&u.count) {
                    return Err(InputError::new("pads.count", u.count, "an integer in [1, 16]"));
                }
                finite("pads.first_pivot_deg", u.first_pivot_deg)?;
                let pitch = 360.0 / u.count as f64;
                (0..u.count as usize)
                    .map(|i| {
                        pad_geometry(
                            "pads",
                            u.first_pivot_deg + pitch * i as f64,
                            u.arc_deg,
                            u.pivot_offset,
                            u.preload,
                            u.fixed,
                        )
                    })
                    .collect()
            }
            PadsConfig::List(list) => {
                if list.is_empty() || list.len() > 16 {
                    return Err(InputError::new("pads", format!("{} pads", list.len()), "1 to 16 pads"));
                }
                list.iter()
                    .enumerate()
                    .map(|(i, p)| {
                        let f = format!("pads[{i}]");
                        finite(&format!("{f}.pivot_deg"), p.pivot_deg)?;
                        pad_geometry(&f, p.pivot_deg, p.arc_deg, p.pivot_offset, p.preload, p.fixed)
                    })
                    .collect()
            }
        }
    }
}

fn pad_geometry(
    field: &str,
    pivot_deg: f64,
    arc_deg: f64,
    offset: f64,
    preload: f64,
    fixed: bool,
) -> Result<PadGeometry, InputError> {
    let max_arc = if fixed { 360.0 } else { 170.0 };
    if !(arc_deg.is_finite() && arc_deg > 0.0 && arc_deg <= max_arc) {
        return Err(InputError::new(
            format!("{field}.arc_deg"),
            arc_deg,
            if fixed { "(0, 360] degrees" } else { "(0, 170] degrees for a tilting pad" },
        ));
    }
    if !(offset.is_finite() && offset > 0.0 && offset < 1.0) {
        return Err(InputError::new(format!("{field}.pivot_offset"), offset, "(0, 1), measured from the leading edge"));
    }
    if !(preload.is_finite() && (0.0..1.0).contains(&preload)) {
        return Err(InputError::new(format!("{field}.preload"), preload, "[0, 1)"));
    }
    Ok(PadGeometry {
        pivot_angle: pivot_deg.to_radians(),
        arc: arc_deg.to_radians(),
        offset,
        preload,
        fixed,
        pivot: None,
    })
}

fn check_overlap(pads: &[PadGeometry]) -> Result<(), InputError> {
    let total: f64 = pads.iter().map(|p| p.arc).sum();
    if total > 2.0 * PI * (1.0 + 1e-12) {
        return Err(InputError::new(
            "pads",
            format!("arcs adding up to {:.3} degrees", total.to_degrees()),
            "pads that do not overlap (arcs add up to at most 360 degrees)",
        ));
    }
    let mut spans: Vec<(f64, f64, usize)> = pads
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let lead = p.leading_edge().rem_euclid(2.0 * PI);
            (lead, lead + p.arc, i)
        })
        .collect();
    spans.sort_by(|a, b| a.0.total_cmp(&b.0));
    for k in 0..spans.len() {
        let (_, end, i) = spans[k];
        let (next_start, _, j) = spans[(k + 1) % spans.len()];
        let next_start = if k + 1 == spans.len() { next_start + 2.0 * PI } else { next_start };
        if spans.len() > 1 && end > next_start + 1e-9 {
            return Err(InputError::new(
                format!("pads[{j}]"),
                format!("overlaps pads[{i}] by {:.3} degrees", (end - next_start).to_degrees()),
                "pads that do not overlap",
            ));
        }
    }
    Ok(())
}

/// Inertia about the pivot and mass of the pads, modelled as annular sectors of inner radius
/// R + Cp and outer radius R + Cp + t, with the pivot on the outer surface. All pads share the
/// value of the first (the config carries one value for all pads).
fn sector_inertia(pads: &[PadGeometry], radius: f64, cp: f64, t: f64, length: f64, rho: f64) -> (f64, f64) {
    let p = &pads[0];
    let (ri, ro) = (radius + cp, radius + cp + t);
    let beta = p.arc;
    let sin_span = p.phi_trailing().sin() - p.phi_leading().sin();
    let inertia = rho
        * length
        * (beta * (ro.powi(4) - ri.powi(4)) / 4.0 + ro * ro * beta * (ro * ro - ri * ri) / 2.0
            - 2.0 * ro * (ro.powi(3) - ri.powi(3)) / 3.0 * sin_span);
    let mass = rho * length * beta * (ro * ro - ri * ri) / 2.0;
    (inertia, mass)
}

/// Read and validate a bearing file; every error names the file.
pub fn load_file(path: &std::path::Path) -> Result<(BearingConfig, Bearing), InputError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| InputError::new("CONFIG", path.display(), format!("a readable file ({e})")))?;
    let file = path.display();
    let cfg = BearingConfig::from_json(&text).map_err(|e| e.in_file(&file))?;
    let bearing = cfg.validate().map_err(|e| e.in_file(&file))?;
    Ok((cfg, bearing))
}
