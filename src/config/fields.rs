//! Every field of the bearing file with its unit, default, whether it is required and its
//! allowed range: the table docs/guide.md and docs/reference.md are generated from (the
//! `docs_current` test writes and checks them). The unit tests below hold the table to the
//! schema serde reads: every section lists exactly the keys the reader accepts, and a field
//! marked required is refused when missing while an optional one is not.

/// Whether a field must be given.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Requirement {
    /// The reader refuses the file without it.
    Required,
    /// May be left out; the default applies.
    Optional,
    /// May be left out of the JSON, but the stated case needs it (checked after reading).
    When(&'static str),
}

/// One field of the bearing file.
#[derive(Debug, Clone, Copy)]
pub struct Field {
    /// Dotted path as the error messages name it; `pads[]` is an entry of a list of pads,
    /// `pivot` a Hertz pivot (also `pads[].pivot`).
    pub path: &'static str,
    /// SI unit, empty for a number without one or a word.
    pub unit: &'static str,
    pub requirement: Requirement,
    /// What applies when the field is left out ("" for required fields).
    pub default: &'static str,
    /// The range the validation allows.
    pub allowed: &'static str,
    pub meaning: &'static str,
}

use Requirement::{Optional, Required, When};

const fn f(
    path: &'static str,
    unit: &'static str,
    requirement: Requirement,
    default: &'static str,
    allowed: &'static str,
    meaning: &'static str,
) -> Field {
    Field { path, unit, requirement, default, allowed, meaning }
}

/// The bearing file, section by section, in the order the guide explains it.
pub const FIELDS: &[Field] = &[
    f("name", "", Optional, "none", "any text", "shown in the outputs"),
    f("journal_diameter", "m", Required, "", "> 0", "journal diameter D = 2R (a 101.6 mm journal is 0.1016)"),
    f("length", "m", Required, "", "> 0", "pad axial length L"),
    f("pad_clearance", "m", Required, "", "(0, 2 % of R]", "machined radial clearance Cp of the pads"),
    f(
        "pads",
        "",
        Required,
        "",
        "an object (uniform set) or a list of pads",
        "the pads: a uniform set `{count, arc_deg, ...}` or a list `[{pivot_deg, arc_deg, ...}, ...]`; arcs do not overlap",
    ),
    f("pads.count", "", Required, "", "integer 1–16", "number of equally spaced pads (uniform set)"),
    f("pads.arc_deg", "°", Required, "", "(0, 170] tilting, (0, 360] fixed", "arc of each pad"),
    f("pads.pivot_offset", "", Optional, "0.5", "(0, 1)", "pivot offset α/β from the leading edge"),
    f("pads.preload", "", Optional, "0", "[0, 1)", "preload m = 1 − Cb/Cp"),
    f(
        "pads.first_pivot_deg",
        "°",
        Required,
        "",
        "finite",
        "first pivot from +X in the direction of rotation; the others follow at 360°/count: 0 = load on pad, 180/count = load between pads",
    ),
    f("pads.fixed", "", Optional, "false", "true or false", "fixed-geometry pads (partial arcs, grooved, lobed)"),
    f("pads[].pivot_deg", "°", Required, "", "finite", "this pad's pivot from +X in the direction of rotation"),
    f("pads[].arc_deg", "°", Required, "", "(0, 170] tilting, (0, 360] fixed", "this pad's arc"),
    f("pads[].pivot_offset", "", Optional, "0.5", "(0, 1)", "this pad's pivot offset from the leading edge"),
    f("pads[].preload", "", Optional, "0", "[0, 1)", "this pad's preload"),
    f("pads[].fixed", "", Optional, "false", "true or false", "this pad is fixed"),
    f(
        "pads[].pivot_stiffness",
        "N/m",
        Optional,
        "the bearing's",
        "> 0",
        "this pad's linear pivot (overrides the bearing's)",
    ),
    f(
        "pads[].pivot",
        "",
        Optional,
        "the bearing's",
        "a Hertz pivot (`pivot.*`)",
        "this pad's Hertz pivot (overrides the bearing's)",
    ),
    f(
        "pad_thickness",
        "m",
        Optional,
        "0",
        "≥ 0 (> 0 with `pad_density`)",
        "pad thickness t at the pivot; pivot radius R + Cp + t",
    ),
    f(
        "pad_inertia",
        "kg m²",
        Optional,
        "from `pad_density`, else 0 (massless)",
        "≥ 0",
        "pad moment of inertia about the pivot",
    ),
    f(
        "pad_density",
        "kg/m³",
        Optional,
        "none",
        "> 0",
        "with `pad_thickness`: the inertia and mass of an annular-sector pad",
    ),
    f("pad_mass", "kg", Optional, "from `pad_density`, else 0", "≥ 0", "pad mass on the radial pivot DOF"),
    f("pivot_stiffness", "N/m", Optional, "null (rigid)", "> 0 or null", "linear pivot of every pad"),
    f("pivot", "", Optional, "none", "", "a Hertz contact pivot for every pad, instead of `pivot_stiffness`"),
    f("pivot.type", "", Required, "", "`ball_in_socket`, `sphere_in_cylinder`, `rocker_back`", "contact kind"),
    f("pivot.radius", "m", Required, "", "> 0", "the ball's or rocker's radius"),
    f(
        "pivot.seat_radius",
        "m",
        When("a `sphere_in_cylinder` pivot"),
        "flat seat",
        "> `radius`",
        "the concave seat's radius (socket, cylinder or housing)",
    ),
    f("pivot.length", "m", When("a `rocker_back` pivot (only there)"), "", "> 0", "the rocker's contact length"),
    f(
        "pivot.pad_depth",
        "m",
        When("a `rocker_back` pivot with the line-contact law (only there)"),
        "",
        "> 0",
        "depth to which the line contact compresses the pad",
    ),
    f(
        "pivot.seat_depth",
        "m",
        When("a `rocker_back` pivot with the line-contact law (only there)"),
        "",
        "> 0",
        "depth to which the line contact compresses the housing",
    ),
    f(
        "pivot.law",
        "",
        Optional,
        "\"line_contact\"",
        "\"line_contact\", \"roark\" (rocker_back only)",
        "rocker law: Hertz line contact with depths, or Roark's empirical steel fit (no depths)",
    ),
    f("pivot.modulus", "Pa", Optional, "206e9 (steel)", "> 0", "Young's modulus of both bodies"),
    f("pivot.poisson", "", Optional, "0.3", "[0, 0.5)", "Poisson's ratio of both bodies"),
    f(
        "pivot.structural_stiffness",
        "N/m",
        Optional,
        "none (rigid)",
        "> 0",
        "pad body and housing in series with the contact",
    ),
    f("lubricant", "", Required, "", "", "the oil"),
    f(
        "lubricant.viscosity",
        "Pa s",
        When("no `thermal` section (refused with one)"),
        "",
        "> 0",
        "dynamic viscosity of an isoviscous film (30 cP = 0.03 Pa s)",
    ),
    f("lubricant.density", "kg/m³", Required, "", "> 0", "oil density"),
    f(
        "turbulence",
        "",
        Optional,
        "\"auto\"",
        "\"laminar\" or \"auto\"",
        "laminar film, or Ng–Pan–Elrod blended in over Taylor's transition",
    ),
    f(
        "transition_reynolds",
        "",
        Optional,
        "41.2 √(R/Cp) (Taylor)",
        "> 0",
        "for \"auto\": the onset, in the nominal Reynolds number ρΩRCp/μ",
    ),
    f(
        "turbulent_reynolds",
        "",
        Optional,
        "1.6 × the onset (Harnoy)",
        "> the onset",
        "for \"auto\": where the film is fully turbulent",
    ),
    f(
        "cavitation",
        "",
        Optional,
        "\"reynolds\"",
        "\"reynolds\", \"gumbel\", \"none\"",
        "Swift–Stieber, Gümbel clipping, or none (full Sommerfeld)",
    ),
    f("grid", "", Optional, "40 × 20", "", "the finite-difference grid of each pad"),
    f("grid.circumferential", "", Required, "", "integer 4–2000", "intervals along each pad"),
    f("grid.axial", "", Required, "", "even integer 2–400", "intervals across the pad length"),
    f("operating", "", When("the commands that compute (not `fmu` without one)"), "none", "", "the operating point"),
    f("operating.speed_rpm", "rpm", Required, "", "> 0", "spin speed Ω"),
    f("operating.load", "N", Optional, "0", "a number (along +X) or [Wx, Wy]", "static load on the bearing"),
    f("rotor", "", When("`simulate`, `modes`, `unbalance`"), "none", "", "the rotor carried by this bearing"),
    f(
        "rotor.kind",
        "",
        When("every `rotor` section"),
        "",
        "\"rigid\" or \"jeffcott\"",
        "a rigid journal or a symmetric Jeffcott rotor",
    ),
    f("rotor.mass", "kg", When("\"rigid\""), "", "> 0", "the mass this bearing carries"),
    f(
        "rotor.disk_mass",
        "kg",
        When("\"jeffcott\""),
        "",
        "> 0",
        "mid-span disk (the half of it on this bearing's side, by symmetry)",
    ),
    f("rotor.shaft_stiffness", "N/m", When("\"jeffcott\""), "", "> 0", "mid-span shaft stiffness"),
    f("rotor.journal_mass", "kg", When("\"jeffcott\""), "", "> 0", "the journal in this bearing"),
    f("rotor.unbalance", "kg m", Optional, "0", "≥ 0", "unbalance m e at the disk (the journal of a rigid rotor)"),
    f(
        "rotor.cross_coupling",
        "N/m",
        Optional,
        "0",
        "finite",
        "destabilising cross-coupled stiffness Q at the disk (the journal of a rigid rotor)",
    ),
    f(
        "thermal",
        "",
        Optional,
        "none (isoviscous)",
        "",
        "thermohydrodynamics: adiabatic bulk energy equation, Walther's law",
    ),
    f(
        "thermal.lubricant",
        "",
        When("no `thermal.kinematic_viscosity` (one of the two)"),
        "",
        "\"ISO VG 32\", \"ISO VG 46\", \"ISO VG 68\"",
        "an ISO VG grade (viscosity index 100)",
    ),
    f(
        "thermal.kinematic_viscosity",
        "[°C, mm²/s]",
        When("no `thermal.lubricant`"),
        "",
        "two points, above 2 mm²/s at the supply",
        "two points of the kinematic viscosity, e.g. [[40, 32.2], [100, 5.36]]",
    ),
    f("thermal.specific_heat", "J/(kg K)", Optional, "2000", "[500, 5000]", "oil specific heat"),
    f("thermal.supply_temperature", "°C", Required, "", "[−20, 150]", "oil supply temperature"),
    f("thermal.mixing", "", Optional, "0.8", "[0, 1]", "hot-oil carry-over λ in the grooves (not with `supply_flow`)"),
    f(
        "thermal.supply_flow",
        "m³/s",
        Optional,
        "none (carry-over λ)",
        "(0, 0.1]",
        "oil supply flow, shared equally by the grooves: each mixes its share with the upstream pad's outflow",
    ),
    f(
        "thermal.pad_conductivity",
        "W/(m K)",
        Optional,
        "none (adiabatic film)",
        "[0.1, 500]",
        "given: heat conducts across the film into the pads (2-D field) and the journal; needs `pad_thickness`",
    ),
    f(
        "thermal.oil_conductivity",
        "W/(m K)",
        When("`thermal.pad_conductivity` is given"),
        "0.13",
        "[0.05, 0.5]",
        "oil thermal conductivity (across the film)",
    ),
    f(
        "thermal.pad_convection",
        "W/(m² K)",
        When("`thermal.pad_conductivity` is given"),
        "",
        "[0, 1e5]",
        "heat transfer coefficient from the pads' backs (and, by default, leading/trailing faces and axial ends) to the oil",
    ),
    f(
        "thermal.pad_side_convection",
        "W/(m² K)",
        When("`thermal.pad_conductivity` is given"),
        "`pad_convection`",
        "[0, 1e5]",
        "the same on the pads' leading and trailing faces only",
    ),
    f(
        "thermal.pad_end_convection",
        "W/(m² K)",
        When("`thermal.pad_conductivity` is given"),
        "`pad_convection`",
        "[0, 1e5]",
        "the same on the pads' two axial ends only (0: insulated, as a 2-D pad model)",
    ),
    f(
        "thermal.housing_oil_temperature",
        "°C",
        When("`thermal.pad_conductivity` is given"),
        "the supply temperature",
        "[−20, 200]",
        "the oil around the pads (their convection's ambient)",
    ),
    f(
        "thermal.journal_temperature",
        "°C",
        When("`thermal.pad_conductivity` is given"),
        "from the journal's heat balance",
        "[−20, 250]",
        "the journal's surface temperature, if known (else no net heat into the journal)",
    ),
    f(
        "thermal.pad_deformation",
        "",
        Optional,
        "false",
        "true, false",
        "true: the pads' thermal bow, elastic bending (curved beam on its pivot) and free expansion, and the journal's and shell's thermal growth, fed back into the film; needs `pad_thickness`",
    ),
    f(
        "thermal.pad_elastic_modulus",
        "Pa",
        When("`thermal.pad_deformation` is true"),
        "2.07e11",
        "[1e9, 1e12]",
        "pads' Young's modulus (steel)",
    ),
    f(
        "thermal.pad_poisson_ratio",
        "",
        When("`thermal.pad_deformation` is true"),
        "0.3",
        "[0, 0.49]",
        "pads' Poisson's ratio (plane strain)",
    ),
    f(
        "thermal.pad_expansion",
        "1/K",
        When("`thermal.pad_deformation` is true"),
        "1.17e-5",
        "[0, 1e-4]",
        "pads' linear thermal expansion coefficient (carbon steel)",
    ),
    f(
        "thermal.journal_expansion",
        "1/K",
        When("`thermal.pad_deformation` is true"),
        "1.17e-5",
        "[0, 1e-4]",
        "journal's linear thermal expansion coefficient",
    ),
    f(
        "thermal.shell_expansion",
        "1/K",
        When("`thermal.pad_deformation` is true"),
        "1.17e-5",
        "[0, 1e-4]",
        "shell's (pad carrier's) linear thermal expansion coefficient",
    ),
    f(
        "thermal.reference_temperature",
        "°C",
        When("`thermal.pad_deformation` is true"),
        "20",
        "[−50, 100]",
        "the temperature at which the clearances are the given (cold) ones",
    ),
    f(
        "thermal.shell_temperature",
        "°C",
        When("`thermal.pad_deformation` is true"),
        "`housing_oil_temperature`, else the supply temperature",
        "[−20, 200]",
        "the shell's temperature (its growth moves the pivots outward)",
    ),
];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::BearingConfig;
    use serde_json::{Value, json};

    /// A file that uses every section, each object filled with the keys a test may remove.
    fn full() -> Value {
        json!({
            "name": "all sections",
            "journal_diameter": 0.1, "length": 0.06, "pad_clearance": 1e-4,
            "pads": { "count": 5, "arc_deg": 60, "pivot_offset": 0.5, "preload": 0.2, "first_pivot_deg": 36, "fixed": false },
            "pad_thickness": 0.015, "pad_inertia": 0.0, "pad_density": 7850, "pad_mass": 1.0,
            "pivot_stiffness": 1e9,
            "pivot": { "type": "rocker_back", "radius": 0.02, "seat_radius": 0.1, "length": 0.05, "pad_depth": 0.015,
                       "seat_depth": 0.02, "modulus": 206e9, "poisson": 0.3, "structural_stiffness": 5e9, "law": "line_contact" },
            "lubricant": { "viscosity": 0.03, "density": 860 },
            "turbulence": "auto", "transition_reynolds": 1000, "turbulent_reynolds": 1600, "cavitation": "reynolds",
            "grid": { "circumferential": 40, "axial": 20 },
            "operating": { "speed_rpm": 7000, "load": 10000 },
            "rotor": { "kind": "jeffcott", "mass": 50, "disk_mass": 100, "shaft_stiffness": 2e7, "journal_mass": 20,
                       "unbalance": 0, "cross_coupling": 0 },
            "thermal": { "lubricant": "ISO VG 32", "kinematic_viscosity": [[40, 32], [100, 5.4]], "specific_heat": 2000,
                         "supply_temperature": 45, "mixing": 0.8, "supply_flow": 1e-4, "pad_conductivity": 50, "oil_conductivity": 0.13,
                         "pad_convection": 75, "pad_side_convection": 75, "pad_end_convection": 75, "housing_oil_temperature": 45, "journal_temperature": 60,
                         "pad_deformation": true, "pad_elastic_modulus": 2.07e11, "pad_poisson_ratio": 0.3, "pad_expansion": 1.17e-5,
                         "journal_expansion": 1.17e-5, "shell_expansion": 1.17e-5, "reference_temperature": 20, "shell_temperature": 45 }
        })
    }

    /// The same with a list of pads.
    fn with_pad_list() -> Value {
        let mut v = full();
        v["pads"] = json!([{ "pivot_deg": 0, "arc_deg": 60, "pivot_offset": 0.5, "preload": 0.2, "fixed": false,
                             "pivot_stiffness": 1e9, "pivot": v["pivot"].clone() }]);
        v
    }

    /// The JSON object a documented section lives in (`pads[]` is the first pad of a list,
    /// `pivot` the bearing's).
    fn section<'a>(v: &'a mut Value, section: &str) -> &'a mut Value {
        match section {
            "" => v,
            "pads[]" => &mut v["pads"][0],
            s => &mut v[s],
        }
    }

    fn parse(v: &Value) -> Result<BearingConfig, String> {
        BearingConfig::from_json(&v.to_string()).map_err(|e| e.to_string())
    }

    fn split(path: &str) -> (&str, &str) {
        path.rsplit_once('.').unwrap_or(("", path))
    }

    #[test]
    fn the_table_lists_exactly_the_keys_the_reader_accepts() {
        for sec in ["", "pads", "pads[]", "pivot", "lubricant", "grid", "operating", "rotor", "thermal"] {
            let mut v = if sec == "pads[]" { with_pad_list() } else { full() };
            section(&mut v, sec).as_object_mut().unwrap().insert("zz_not_a_field".into(), json!(1));
            let err = parse(&v).unwrap_err();
            // serde: "unknown field `zz_not_a_field`, expected one of `a`, `b`, ..."
            let expected = err.split("expected").nth(1).unwrap_or_else(|| panic!("{sec}: {err}"));
            let mut accepted: Vec<&str> = expected.split('`').skip(1).step_by(2).collect();
            accepted.sort();
            let mut documented: Vec<&str> =
                FIELDS.iter().map(|f| split(f.path)).filter(|(s, _)| *s == sec).map(|(_, k)| k).collect();
            documented.sort();
            assert_eq!(documented, accepted, "section `{sec}`: the table against the reader");
        }
    }

    #[test]
    fn required_fields_are_refused_when_missing_and_optional_ones_are_not() {
        assert!(parse(&full()).is_ok(), "{:?}", parse(&full()).err());
        assert!(parse(&with_pad_list()).is_ok(), "{:?}", parse(&with_pad_list()).err());
        for field in FIELDS {
            let (sec, key) = split(field.path);
            let mut v = if sec == "pads[]" { with_pad_list() } else { full() };
            let removed = section(&mut v, sec).as_object_mut().unwrap().remove(key);
            assert!(removed.is_some(), "{}: not in the test file", field.path);
            let result = parse(&v);
            match field.requirement {
                Requirement::Required => {
                    let err = result.expect_err(field.path);
                    assert!(err.contains("missing") && err.contains(key), "{}: {err}", field.path);
                }
                Requirement::Optional | Requirement::When(_) => {
                    assert!(result.is_ok(), "{} is documented as optional: {:?}", field.path, result.err())
                }
            }
        }
    }
}
