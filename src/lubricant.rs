//! The thermal model's data: the lubricant (viscosity against temperature by Walther, ASTM D341,
//! density and specific heat), the validated `thermal` section ([`ThermalModel`]) and the pad
//! temperatures an equilibrium reports ([`PadTemperatures`]). Data only, below the film and the
//! solvers (the THD fixed point is [`crate::thermal`]), so that the geometry can hold it.
//!
//! Walther's equation `log10 log10(ν + 0.7) = A − B log10 T` (ν in mm²/s, T in K) is the law of
//! ASTM D341 for petroleum oils and the one oil datasheets are drawn with: two kinematic
//! viscosities (usually at 40 and 100 °C) fix it, and it holds across and beyond that range
//! (the simple form is exact within the standard for ν ≥ 2 mm²/s; turbine oils stay above it at
//! bearing temperatures). Vogel's law needs three points. An exponential law fitted near 40 °C
//! overstates the drop at bearing temperatures (ROSS's exponential VG 32 of its Fillon case,
//! μ = 0.0277 exp(−0.0341 (T − 40)), gives 4.2 instead of 5.4 mm²/s at 100 °C), and one through
//! 40 and 100 °C overstates the viscosity between them (ln ν is convex in T). So Walther it is.
//!
//! ISO VG grades are the midpoint viscosity at 40 °C (ISO 3448) with the 100 °C viscosity of a
//! viscosity index of 100 (ASTM D2270 Table 1, L and H columns, interpolated): VG 32 5.36,
//! VG 46 6.76, VG 68 8.73 mm²/s.

use crate::error::InputError;

/// ASTM D341's constant [mm²/s].
const SHIFT: f64 = 0.7;
/// Kelvin at 0 °C.
const KELVIN: f64 = 273.15;

/// ISO VG grades: (grade, ν at 40 °C, ν at 100 °C) for a viscosity index of 100.
pub const ISO_VG: [(u32, f64, f64); 3] = [(32, 32.0, 5.36), (46, 46.0, 6.76), (68, 68.0, 8.73)];

/// Walther's viscosity–temperature law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Walther {
    a: f64,
    b: f64,
}

impl Walther {
    /// Through two points (temperature [°C], kinematic viscosity [mm²/s]); `field` names them in
    /// errors.
    pub fn through(field: &str, p1: (f64, f64), p2: (f64, f64)) -> Result<Self, InputError> {
        for (k, (t, nu)) in [p1, p2].into_iter().enumerate() {
            if !(t.is_finite() && (-50.0..=300.0).contains(&t)) {
                return Err(InputError::new(format!("{field}[{k}][0]"), t, "a temperature in [-50, 300] °C"));
            }
            if !(nu.is_finite() && (2.0..=1e5).contains(&nu)) {
                return Err(InputError::new(
                    format!("{field}[{k}][1]"),
                    nu,
                    "a kinematic viscosity in [2, 1e5] mm²/s (Walther's simple form, ASTM D341)",
                ));
            }
        }
        let ((t1, nu1), (t2, nu2)) = if p1.0 < p2.0 { (p1, p2) } else { (p2, p1) };
        if t2 - t1 < 10.0 {
            return Err(InputError::new(
                field,
                format!("{t1} and {t2} °C"),
                "two temperatures at least 10 °C apart (usually 40 and 100 °C)",
            ));
        }
        if nu2 > nu1 {
            return Err(InputError::new(
                field,
                format!("{nu1} mm²/s at {t1} °C, {nu2} at {t2} °C"),
                "a viscosity that falls with temperature",
            ));
        }
        let z = |nu: f64| (nu + SHIFT).log10().log10();
        let (l1, l2) = ((t1 + KELVIN).log10(), (t2 + KELVIN).log10());
        let b = (z(nu1) - z(nu2)) / (l2 - l1);
        let a = z(nu1) + b * l1;
        Ok(Walther { a, b })
    }

    /// An ISO VG grade (viscosity index 100).
    pub fn iso_vg(field: &str, grade: u32) -> Result<Self, InputError> {
        match ISO_VG.iter().find(|g| g.0 == grade) {
            Some(&(_, nu40, nu100)) => Self::through(field, (40.0, nu40), (100.0, nu100)),
            None => Err(InputError::new(field, format!("ISO VG {grade}"), "ISO VG 32, 46 or 68")),
        }
    }

    /// Kinematic viscosity [mm²/s] at `t` [°C].
    pub fn kinematic(&self, t: f64) -> f64 {
        10f64.powf(10f64.powf(self.a - self.b * (t + KELVIN).log10())) - SHIFT
    }
}

/// The lubricant of the thermal model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lubricant {
    pub law: Walther,
    /// Density [kg/m³] (taken constant).
    pub density: f64,
    /// Specific heat [J/(kg K)].
    pub specific_heat: f64,
}

impl Lubricant {
    /// Dynamic viscosity [Pa s] at `t` [°C].
    pub fn viscosity(&self, t: f64) -> f64 {
        self.density * self.law.kinematic(t) * 1e-6
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn walther_passes_through_its_points_and_matches_the_astm_chart_of_vg32() {
        let w = Walther::through("v", (40.0, 32.0), (100.0, 5.36)).unwrap();
        assert!((w.kinematic(40.0) - 32.0).abs() < 1e-9 && (w.kinematic(100.0) - 5.36).abs() < 1e-9);
        // The same law's values at 50 to 90 °C, as read independently from the fit constants
        // A = 9.5803, B = 3.7664 (research notes; ν = 10^10^(A − B log T) − 0.7).
        let chart = |t: f64| 10f64.powf(10f64.powf(9.5803 - 3.7664 * (t + 273.15f64).log10())) - 0.7;
        for t in [50.0, 60.0, 70.0, 80.0, 90.0] {
            assert!((w.kinematic(t) / chart(t) - 1.0).abs() < 2e-3, "{t}: {} vs {}", w.kinematic(t), chart(t));
        }
        assert!(Walther::iso_vg("g", 32).unwrap() == w);
        assert!(Walther::iso_vg("g", 33).unwrap_err().allowed.contains("32, 46 or 68"));
        assert!(Walther::through("v", (40.0, 5.0), (100.0, 30.0)).is_err());
        assert!(Walther::through("v", (40.0, 30.0), (45.0, 25.0)).is_err());
        assert!(Walther::through("v", (40.0, f64::NAN), (100.0, 5.0)).is_err());
    }
}

/// The thermal model of a bearing (the validated `thermal` section).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThermalModel {
    pub lubricant: Lubricant,
    /// Supply oil temperature [°C].
    pub supply_temperature: f64,
    /// Hot-oil carry-over coefficient λ in [0, 1] (unused with `supply_flow`).
    pub mixing: f64,
    /// The oil supply's flow rate [m³/s], shared equally by the grooves (`None`: the carry-over
    /// coefficient `mixing` sets the inlet temperatures and the supply makes up what the pads draw).
    pub supply_flow: Option<f64>,
    /// Heat conduction into the pads and the journal (`None`: the adiabatic film of today).
    pub conduction: Option<Conduction>,
    /// Pad deformation and hot clearances fed back into the film (`None`: rigid, cold geometry).
    pub deformation: Option<Deformation>,
}

/// Thermoelastic deformation of the pads and the thermal growth of journal and shell (the model is
/// [`crate::thermal`]'s deformation module, stated in docs/theory.md).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Deformation {
    /// Young's modulus of the pads [Pa].
    pub elastic_modulus: f64,
    /// Poisson's ratio of the pads (plane strain: a pad bends as a wide plate).
    pub poisson_ratio: f64,
    /// Linear thermal expansion coefficients of the pads, the journal and the shell [1/K].
    pub pad_expansion: f64,
    pub journal_expansion: f64,
    pub shell_expansion: f64,
    /// The temperature at which the clearances are the given (cold) ones [°C].
    pub reference_temperature: f64,
    /// The shell's (pad carrier's) temperature [°C].
    pub shell_temperature: f64,
}

impl Deformation {
    /// Steel pads, journal and shell (E 2.07e11 Pa, ν 0.3, α 1.17e-5 1/K), clearances given at
    /// 20 °C, the shell at `shell_temperature` [°C]: the `"thermal"` section's defaults.
    pub const fn steel(shell_temperature: f64) -> Deformation {
        Deformation {
            elastic_modulus: 2.07e11,
            poisson_ratio: 0.3,
            pad_expansion: 1.17e-5,
            journal_expansion: 1.17e-5,
            shell_expansion: 1.17e-5,
            reference_temperature: 20.0,
            shell_temperature,
        }
    }
}

/// Heat conduction across the film into the pads and the journal, and out of the pads' backs
/// and sides by convection (see [`crate::thermal`]'s conduction model).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Conduction {
    /// Oil thermal conductivity [W/(m K)].
    pub oil_conductivity: f64,
    /// Pad thermal conductivity [W/(m K)].
    pub pad_conductivity: f64,
    /// Heat transfer coefficient from the pad's back to the oil around it [W/(m² K)].
    pub convection: f64,
    /// On its leading and trailing faces, and on its two axial ends [W/(m² K)].
    pub side_convection: f64,
    pub end_convection: f64,
    /// Temperature of the oil around the pads [°C].
    pub housing_oil_temperature: f64,
    /// The journal's temperature [°C] (`None`: from its heat balance, no net heat into it).
    pub journal_temperature: Option<f64>,
}

impl ThermalModel {
    /// The reference viscosity of the films: at the supply temperature [Pa s].
    pub fn reference_viscosity(&self) -> f64 {
        self.lubricant.viscosity(self.supply_temperature)
    }
}

/// Temperatures of one pad [°C] and its effective viscosity.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PadTemperatures {
    /// Entering at the leading edge (after groove mixing).
    pub inlet: f64,
    /// The highest bulk film temperature.
    pub max: f64,
    /// At the trailing edge.
    pub trailing_edge: f64,
    /// The mean along the arc.
    pub mean: f64,
    /// The viscosity at the mean temperature [Pa s].
    pub effective_viscosity: f64,
    /// Heat the pad's oil carries away, ρ c_p (Q_out T_te + Σ Q_side T − Q_in T_in) [W]: in this
    /// adiabatic model, the pad's power loss (to the film's mass balance).
    pub heat_to_oil: f64,
    /// The hottest point of the pad's surface (the adiabatic film: its bulk temperature, uniform
    /// across the film).
    pub pad_max: f64,
    /// The pad's surface at 75 % of its arc from the leading edge (API 670's sensor position;
    /// the model is averaged axially, so the axial 75 % is not resolved).
    pub pad_75: f64,
    /// Heat conducted into the pad, which its back and sides give to the oil [W] (0 adiabatic).
    pub heat_to_pad: f64,
    /// Heat conducted from this pad's film into the journal [W] (0 adiabatic).
    pub heat_to_journal: f64,
    /// The journal's surface temperature (`None`: the adiabatic film does not need it).
    pub journal: Option<f64>,
    /// Fresh (supply) oil entering this pad's upstream groove [m³/s]: with `supply_flow` its share
    /// of the supply; with carry-over what the pad draws beyond λ Q_out,upstream.
    pub fresh_flow: f64,
    /// What the groove holds for the pad: its fresh oil plus the upstream pad's outflow [m³/s]
    /// (with carry-over the supply is taken to make up any demand: infinite).
    pub groove_flow: f64,
    /// The pad's deformation and hot clearance (`None` without `thermal.pad_deformation`).
    pub deformation: Option<PadDeformation>,
}

/// The deformation of one pad at a thermal equilibrium [m].
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PadDeformation {
    /// The largest recession of the pad's surface from the journal relative to its pivot
    /// (thermal bow, elastic bending and the free expansion's opening of the arc): its crown.
    pub crown: f64,
    /// Of which the thermal bow and the elastic bending at the same point.
    pub thermal_bow: f64,
    pub elastic: f64,
    /// The hot assembled clearance at the pivot: Cb plus the shell's growth, less the pad's
    /// thickness growth and the journal's growth.
    pub hot_clearance: f64,
    /// The journal's and the shell's radial thermal growth (the same for every pad).
    pub journal_growth: f64,
    pub shell_growth: f64,
}
