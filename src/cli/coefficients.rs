//! `tiltpad coefficients CONFIG ...`: one operating point. The JSON, CSV and table layouts here
//! are shared with `tiltpad sweep`, one block per speed.

use serde::Serialize;
use std::path::PathBuf;

use super::text::{cell, fixed};
use super::{Failure, Format, operating, parse_list, print_warnings, svg_path};
use tiltpad::config::{OperatingPoint, load_file};
use tiltpad::equilibrium::{Equilibrium, equilibrium};
use tiltpad::error::InputError;
use tiltpad::model::BearingModel;
use tiltpad::plausibility;
use tiltpad::reduction::BearingCoefficients;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Bearing definition (JSON).
    pub config: PathBuf,
    /// Spin speed [rpm] (overrides the file's operating.speed_rpm).
    #[arg(long, allow_negative_numbers = true)]
    pub speed_rpm: Option<f64>,
    /// Static load [N] along the file's load direction (+X if the file has none).
    #[arg(long, conflicts_with = "sommerfeld", allow_negative_numbers = true)]
    pub load: Option<f64>,
    /// Sommerfeld number S = μ N L D (R/Cp)² / W instead of a load.
    #[arg(long, allow_negative_numbers = true)]
    pub sommerfeld: Option<f64>,
    #[command(flatten)]
    pub output: OutputArgs,
    /// Draw K(Λ)/K(1) and B(Λ)/B(1) to this SVG file.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Each pad's 4 × 4 film stiffness and damping in (x, y, δ, ξ) at the equilibrium, in the
    /// JSON output (`equilibrium.pads[].stiffness`, `.damping`).
    #[arg(long)]
    pub pad_matrices: bool,
}

/// Whirl ratios and output format, shared with `sweep`.
#[derive(clap::Args, Debug)]
pub struct OutputArgs {
    /// Whirl-to-spin frequency ratios Λ = ω/Ω; the synchronous ratio 1 is always added.
    #[arg(long, default_value = "0.25,0.5,1,2", allow_hyphen_values = true)]
    pub frequency_ratios: String,
    #[arg(long, value_enum, default_value_t = Format::Json)]
    pub format: Format,
    /// With --format table: the dimensionless coefficients K Cp/W and B Cp Ω/W as well.
    #[arg(long)]
    pub dimensionless: bool,
}

impl OutputArgs {
    /// The whirl ratios, sorted, with the synchronous 1 included.
    pub fn ratios(&self) -> Result<Vec<f64>, InputError> {
        let mut ratios = parse_list("--frequency-ratios", &self.frequency_ratios)?;
        if !ratios.contains(&1.0) {
            ratios.push(1.0);
        }
        ratios.sort_by(f64::total_cmp);
        ratios.dedup();
        Ok(ratios)
    }
}

/// One operating point: what `coefficients` prints and each entry of a `sweep`.
#[derive(Serialize, Clone, PartialEq)]
pub struct Point {
    pub operating: OperatingOut,
    pub equilibrium: EquilibriumOut,
    pub coefficients: Vec<CoefficientsOut>,
}

#[derive(Serialize)]
struct Output<'a> {
    bearing: &'a str,
    #[serde(flatten)]
    point: &'a Point,
    warnings: &'a [String],
    conventions: &'static str,
}

#[derive(Serialize, Clone, PartialEq)]
pub struct OperatingOut {
    pub speed_rpm: f64,
    pub load: [f64; 2],
    pub sommerfeld: Option<f64>,
    pub reynolds_number: f64,
}

#[derive(Serialize, Clone, PartialEq)]
pub struct EquilibriumOut {
    pub x: f64,
    pub y: f64,
    pub eccentricity_ratio: f64,
    pub attitude_angle_deg: f64,
    pub iterations: usize,
    /// Fixed-point iterations of the thermal model (absent when isoviscous).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub thermal_iterations: Option<usize>,
    /// The journal's surface temperature [°C] (heat conduction into pads and journal only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub journal_temperature: Option<f64>,
    /// Thermal model only: fresh oil taken from the supply [m³/s] and the drained oil's mixed
    /// temperature [°C] (see [`tiltpad::thermal::OilBalance`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fresh_oil_flow: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub drain_temperature: Option<f64>,
    /// `thermal.pad_deformation` only: the journal's and the shell's radial thermal growth [m].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub journal_growth: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shell_growth: Option<f64>,
    /// Viscous power of all films [W].
    pub power_loss: f64,
    /// Flows of all pads [m³/s].
    pub flow: FlowOut,
    pub pads: Vec<PadOut>,
}

#[derive(Serialize, Clone, Copy, PartialEq)]
pub struct FlowOut {
    /// Entering the pads at their leading edges (with carry-over the supply provides less: `fresh_oil_flow`).
    pub inlet: f64,
    /// Leaking out at the pads' sides.
    pub side: f64,
    /// Leaving the pads at their trailing edges.
    pub outlet: f64,
}

#[derive(Serialize, Clone, PartialEq)]
pub struct PadOut {
    pub pivot_angle_deg: f64,
    pub tilt: f64,
    pub pivot_displacement: f64,
    /// The pivot's tangent stiffness at this load [N/m] (a Hertz pivot's depends on it); absent
    /// for a rigid pivot or a fixed pad.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pivot_stiffness: Option<f64>,
    pub min_film: f64,
    pub max_pressure: f64,
    pub load: f64,
    pub unloaded: bool,
    /// [W]
    pub power_loss: f64,
    /// [m³/s]
    pub inlet_flow: f64,
    pub side_flow: f64,
    pub outlet_flow: f64,
    /// Thermal model only [°C]: after groove mixing, the highest bulk film temperature, and at
    /// the trailing edge; the viscosity at the pad's mean temperature [Pa s].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub inlet_temperature: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_temperature: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub trailing_edge_temperature: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub effective_viscosity: Option<f64>,
    /// Heat conduction only: the pad surface's hottest point and its temperature at 75 % of the
    /// arc [°C]; the heat into the pad (which its back and sides give to the oil) and into the
    /// journal [W].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pad_max_temperature: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pad_75_temperature: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub heat_to_pad: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub heat_to_journal: Option<f64>,
    /// `thermal.pad_deformation` only [m]: the pad's crown (its surface's largest recession from
    /// the journal relative to its pivot: thermal bow, elastic bending and the free expansion's
    /// opening), the thermal bow's and the elastic bending's parts of it, and the hot assembled
    /// clearance at the pivot.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub crown: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub crown_thermal_bow: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub crown_elastic: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub hot_clearance: Option<f64>,
    /// With `--pad-matrices`: the film's K and B in (x, y, δ, ξ) [N/m, N, N m/rad, ...].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stiffness: Option<[[f64; 4]; 4]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub damping: Option<[[f64; 4]; 4]>,
}

#[derive(Serialize, Clone, PartialEq)]
pub struct CoefficientsOut {
    pub frequency_ratio: f64,
    pub stiffness: [[f64; 2]; 2],
    pub damping: [[f64; 2]; 2],
    pub stiffness_dimensionless: Option<[[f64; 2]; 2]>,
    pub damping_dimensionless: Option<[[f64; 2]; 2]>,
}

pub const CONVENTIONS: &str = "SI units; X along the load, Y 90 deg ahead in the direction of rotation; \
K = -dF/dq, B = -dF/dq' of the film force on the journal; dimensionless with the machined pad \
clearance Cp: K Cp/W, B Cp Omega/W, S = mu N L D (R/Cp)^2 / W; frequency_ratio = whirl / spin \
(omega/Omega, 1 = synchronous); pad tilt in rad, absolute (about the pivot, from the pad's \
concentric position), positive closes the trailing-edge film";

fn rows(m: &nalgebra::Matrix2<f64>) -> [[f64; 2]; 2] {
    [[m[(0, 0)], m[(0, 1)]], [m[(1, 0)], m[(1, 1)]]]
}

pub fn run(a: &Args) -> Result<(), Failure> {
    let (cfg, bearing) = load_file(&a.config)?;
    let speed_rpm = operating::speed_rpm(&cfg, a.speed_rpm)?;
    let omega = tiltpad::geometry::rpm_to_rad_s(speed_rpm);
    let load = match a.sommerfeld {
        Some(s) if !(s.is_finite() && s > 0.0) => {
            return Err(InputError::new("--sommerfeld", s, "a finite number > 0").into());
        }
        Some(s) => {
            let w = bearing.load_for_sommerfeld(omega, s);
            let d = operating::load_direction(&cfg);
            [w * d[0], w * d[1]]
        }
        None => operating::load(&cfg, a.load)?,
    };
    if let Some(p) = &a.plot {
        svg_path("--plot", p)?;
    }
    let ratios = a.output.ratios()?;
    let op = OperatingPoint::new(speed_rpm, load)?;
    let mut model = BearingModel::new(bearing);
    let eq = equilibrium(&mut model, &op)?;
    let coefficients = eq.coefficients(&model, &ratios);
    let mut point = point(&model, speed_rpm, &op, &eq, &coefficients);
    if a.pad_matrices {
        add_pad_matrices(&mut point, &eq);
    }
    let warnings = plausibility::check(&model.bearing, Some(&eq));
    print_warnings(&warnings);
    let name = &model.bearing.name;
    match a.output.format {
        Format::Json => {
            let out = Output { bearing: name, point: &point, warnings: &warnings, conventions: CONVENTIONS };
            println!("{}", serde_json::to_string_pretty(&out).expect("serialisable output"));
        }
        Format::Csv => {
            println!("{}", csv_header(false));
            print_csv_rows(&point, None);
        }
        Format::Table => print_table(name, &point, a.output.dimensionless),
    }
    if let Some(path) = &a.plot {
        let sweep: Vec<f64> = (0..=60).map(|i| 0.05 + i as f64 * (3.0 - 0.05) / 60.0).collect();
        let curves = eq.coefficients(&model, &sweep);
        let sync = eq.coefficients(&model, &[1.0])[0];
        let title = format!(
            "{} at {:.0} rpm, S = {:.3}",
            model.bearing.name,
            speed_rpm,
            point.operating.sommerfeld.unwrap_or(f64::NAN)
        );
        super::plot::ratios_svg(path, &title, &curves, &sync).map_err(Failure::Io)?;
    }
    Ok(())
}

/// Each pad's film matrices in the JSON output (`--pad-matrices`).
pub fn add_pad_matrices(point: &mut Point, eq: &Equilibrium) {
    let m4 = |m: &nalgebra::Matrix4<f64>| std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)]));
    for (out, p) in point.equilibrium.pads.iter_mut().zip(&eq.pads) {
        out.stiffness = Some(m4(&p.coefficients.stiffness));
        out.damping = Some(m4(&p.coefficients.damping));
    }
}

/// The output of one operating point.
pub fn point(
    model: &BearingModel,
    speed_rpm: f64,
    op: &OperatingPoint,
    eq: &Equilibrium,
    coefs: &[BearingCoefficients],
) -> Point {
    let b = &model.bearing;
    let w = op.load_magnitude();
    let oil = b.thermal.as_ref().and_then(|t| tiltpad::thermal::oil_balance(eq, t));
    let deformed = |k: usize| eq.pads.get(k).and_then(|p| p.thermal).and_then(|t| t.deformation);
    Point {
        operating: OperatingOut {
            speed_rpm,
            load: op.load,
            sommerfeld: (w > 0.0).then(|| b.sommerfeld(op.omega, w)),
            reynolds_number: b.reynolds_number(op.omega),
        },
        equilibrium: EquilibriumOut {
            x: eq.x,
            y: eq.y,
            eccentricity_ratio: eq.eccentricity_ratio(b.clearance),
            attitude_angle_deg: eq.attitude_angle().to_degrees(),
            iterations: eq.iterations,
            thermal_iterations: (eq.thermal_iterations > 0).then_some(eq.thermal_iterations),
            journal_temperature: eq.pads.first().and_then(|p| p.thermal).and_then(|t| t.journal),
            fresh_oil_flow: oil.as_ref().map(|o| o.fresh_flow),
            drain_temperature: oil.as_ref().map(|o| o.drain_temperature),
            journal_growth: deformed(0).map(|d| d.journal_growth),
            shell_growth: deformed(0).map(|d| d.shell_growth),
            power_loss: eq.power_loss(),
            flow: {
                let f = eq.flow();
                FlowOut { inlet: f.inlet, side: f.side, outlet: f.outlet }
            },
            pads: eq
                .pads
                .iter()
                .zip(&b.pads)
                .map(|(p, g)| PadOut {
                    pivot_angle_deg: g.pivot_angle.to_degrees(),
                    tilt: p.tilt,
                    pivot_displacement: p.pivot,
                    pivot_stiffness: g.pivot.map(|law| law.stiffness(p.pivot)),
                    min_film: p.loads.min_film,
                    max_pressure: p.loads.max_pressure,
                    load: p.load(),
                    unloaded: p.unloaded,
                    power_loss: p.flow.power_loss,
                    inlet_flow: p.flow.inlet,
                    side_flow: p.flow.side,
                    outlet_flow: p.flow.outlet,
                    inlet_temperature: p.thermal.map(|t| t.inlet),
                    max_temperature: p.thermal.map(|t| t.max),
                    trailing_edge_temperature: p.thermal.map(|t| t.trailing_edge),
                    effective_viscosity: p.thermal.map(|t| t.effective_viscosity),
                    pad_max_temperature: p.thermal.filter(|t| t.journal.is_some()).map(|t| t.pad_max),
                    pad_75_temperature: p.thermal.filter(|t| t.journal.is_some()).map(|t| t.pad_75),
                    heat_to_pad: p.thermal.filter(|t| t.journal.is_some()).map(|t| t.heat_to_pad),
                    heat_to_journal: p.thermal.filter(|t| t.journal.is_some()).map(|t| t.heat_to_journal),
                    crown: p.thermal.and_then(|t| t.deformation).map(|d| d.crown),
                    crown_thermal_bow: p.thermal.and_then(|t| t.deformation).map(|d| d.thermal_bow),
                    crown_elastic: p.thermal.and_then(|t| t.deformation).map(|d| d.elastic),
                    hot_clearance: p.thermal.and_then(|t| t.deformation).map(|d| d.hot_clearance),
                    stiffness: None,
                    damping: None,
                })
                .collect(),
        },
        coefficients: coefs
            .iter()
            .map(|c| CoefficientsOut {
                frequency_ratio: c.frequency_ratio,
                stiffness: rows(&c.stiffness),
                damping: rows(&c.damping),
                stiffness_dimensionless: (w > 0.0).then(|| rows(&c.stiffness_dimensionless(b.clearance, w))),
                damping_dimensionless: (w > 0.0).then(|| rows(&c.damping_dimensionless(b.clearance, w, op.omega))),
            })
            .collect(),
    }
}

/// CSV header; a sweep leads each row with its operating point.
pub fn csv_header(sweep: bool) -> String {
    let lead = if sweep { "speed_rpm,load,sommerfeld,eccentricity_ratio,attitude_angle_deg," } else { "" };
    format!(
        "{lead}frequency_ratio,kxx,kxy,kyx,kyy,bxx,bxy,byx,byy,\
         kxx_bar,kxy_bar,kyx_bar,kyy_bar,bxx_bar,bxy_bar,byx_bar,byy_bar,\
         power_loss,inlet_flow,side_flow,outlet_flow"
    )
}

/// One CSV row per whirl ratio; `lead` is the sweep's leading operating-point columns.
pub fn print_csv_rows(p: &Point, lead: Option<&str>) {
    for c in &p.coefficients {
        let mut f: Vec<String> = lead.map(|l| vec![l.to_string()]).unwrap_or_default();
        f.push(format!("{}", c.frequency_ratio));
        for m in [&c.stiffness, &c.damping] {
            f.extend(m.iter().flatten().map(|v| format!("{v:.6e}")));
        }
        for m in [&c.stiffness_dimensionless, &c.damping_dimensionless] {
            match m {
                Some(m) => f.extend(m.iter().flatten().map(|v| fixed(*v, 6))),
                None => f.extend(std::iter::repeat_n(String::new(), 4)),
            }
        }
        let e = &p.equilibrium;
        f.extend([e.power_loss, e.flow.inlet, e.flow.side, e.flow.outlet].map(|v| format!("{v:.6e}")));
        println!("{}", f.join(","));
    }
}

/// The human-readable table of one operating point.
pub fn print_table(name: &str, p: &Point, dimensionless: bool) {
    let e = &p.equilibrium;
    let o = &p.operating;
    println!(
        "{name}: {} rpm, load [{}, {}] N, S = {}, Re = {}",
        fixed(o.speed_rpm, 0),
        fixed(o.load[0], 1),
        fixed(o.load[1], 1),
        o.sommerfeld.map_or("-".into(), |s| format!("{s:.4}")),
        fixed(o.reynolds_number, 0)
    );
    println!(
        "journal x = {} um, y = {} um, e/Cp = {}, attitude {} deg ({} iterations)",
        fixed(e.x * 1e6, 3),
        fixed(e.y * 1e6, 3),
        fixed(e.eccentricity_ratio, 4),
        fixed(e.attitude_angle_deg, 2),
        e.iterations
    );
    // L/min: the unit of oil-supply datasheets.
    let lpm = 6e4;
    println!(
        "power loss {} kW; flow: inlet {} L/min, side {} L/min, outlet {} L/min",
        fixed(e.power_loss * 1e-3, 3),
        fixed(e.flow.inlet * lpm, 2),
        fixed(e.flow.side * lpm, 2),
        fixed(e.flow.outlet * lpm, 2)
    );
    if let (Some(q), Some(t)) = (e.fresh_oil_flow, e.drain_temperature) {
        println!("oil supply: fresh oil {} L/min, drain at {} C", fixed(q * lpm, 2), fixed(t, 2));
    }
    let thermal = e.pads.iter().any(|p| p.max_temperature.is_some());
    let walls = if e.journal_temperature.is_some() { "  Tpad [C]   T75 [C]  Qpad [W]" } else { "" };
    println!(
        "{:>8} {:>12} {:>12} {:>12} {:>12} {:>10} {:>10}{}{walls}",
        "pivot",
        "tilt [mrad]",
        "hmin [um]",
        "pmax [MPa]",
        "load [N]",
        "P [W]",
        "Qin [L/min]",
        if thermal { "  Tin [C]  Tmax [C]   Tte [C] mu_eff [mPa s]" } else { "" },
    );
    for pad in &e.pads {
        let temps = match (
            pad.inlet_temperature,
            pad.max_temperature,
            pad.trailing_edge_temperature,
            pad.effective_viscosity,
        ) {
            (Some(a), Some(b), Some(c), Some(m)) => {
                format!(" {} {} {} {}", cell(a, 9, 2), cell(b, 9, 2), cell(c, 9, 2), cell(m * 1e3, 14, 3))
            }
            _ => String::new(),
        };
        let walls = match (pad.pad_max_temperature, pad.pad_75_temperature, pad.heat_to_pad) {
            (Some(a), Some(b), Some(q)) => format!(" {} {} {}", cell(a, 9, 2), cell(b, 9, 2), cell(q, 10, 2)),
            _ => String::new(),
        };
        println!(
            "{:>8} {} {} {} {} {} {}{temps}{walls}  {}",
            fixed(pad.pivot_angle_deg, 1),
            cell(pad.tilt * 1e3, 12, 5),
            cell(pad.min_film * 1e6, 12, 3),
            cell(pad.max_pressure * 1e-6, 12, 4),
            cell(pad.load, 12, 1),
            cell(pad.power_loss, 10, 1),
            cell(pad.inlet_flow * lpm, 11, 3),
            if pad.unloaded { "unloaded" } else { "" }
        );
    }
    if let (Some(uj), Some(us)) = (e.journal_growth, e.shell_growth) {
        let list = |f: &dyn Fn(&PadOut) -> Option<f64>| -> String {
            e.pads.iter().filter_map(f).map(|v| fixed(v * 1e6, 2)).collect::<Vec<_>>().join(", ")
        };
        println!(
            "deformation: journal grows {} um, shell {} um; per pad: crown {} um (thermal bow {}, elastic {}); hot clearance at the pivot {} um",
            fixed(uj * 1e6, 2),
            fixed(us * 1e6, 2),
            list(&|p| p.crown),
            list(&|p| p.crown_thermal_bow),
            list(&|p| p.crown_elastic),
            list(&|p| p.hot_clearance)
        );
    }
    if let Some(tj) = e.journal_temperature {
        println!(
            "heat into pads and journal: journal at {} C; Tpad: the pad surface's peak, T75: at 75 % of its arc; Qpad: heat into the pad [W]",
            fixed(tj, 2)
        );
    }
    println!("pivot: angle from +X (load) in the direction of rotation [deg]; tilt: absolute, about the pivot,");
    println!("positive closes the trailing-edge film; unloaded: the film is cavitated everywhere");
    println!();
    let block = |title: &str,
                 unit_k: &str,
                 unit_b: &str,
                 k: &dyn Fn(&CoefficientsOut) -> Option<[[f64; 2]; 2]>,
                 b: &dyn Fn(&CoefficientsOut) -> Option<[[f64; 2]; 2]>,
                 dk: usize| {
        println!("{title}");
        println!(
            "{:>10} | {:>10} {:>10} {:>10} {:>10} {:<9}| {:>10} {:>10} {:>10} {:>10} {}",
            "ω/Ω", "kxx", "kxy", "kyx", "kyy", unit_k, "bxx", "bxy", "byx", "byy", unit_b
        );
        for c in &p.coefficients {
            let (Some(km), Some(bm)) = (k(c), b(c)) else { continue };
            let ratio =
                if c.frequency_ratio == 1.0 { "1 (sync)".to_string() } else { format!("{:.3}", c.frequency_ratio) };
            let kk: String = km.iter().flatten().map(|v| format!(" {}", cell(*v, 10, dk))).collect();
            let bb: String = bm.iter().flatten().map(|v| format!(" {}", cell(*v, 10, dk))).collect();
            println!("{ratio:>10} |{kk} {:<9}|{bb}", "");
        }
    };
    let scaled = |m: [[f64; 2]; 2], s: f64| m.map(|r| r.map(|v| v * s));
    block(
        "stiffness K and damping B (synchronous row: whirl at the running speed)",
        "[MN/m]",
        "[kN s/m]",
        &|c| Some(scaled(c.stiffness, 1e-6)),
        &|c| Some(scaled(c.damping, 1e-3)),
        3,
    );
    if dimensionless {
        println!();
        block(
            "dimensionless K Cp/W and B Cp Ω/W",
            "[-]",
            "[-]",
            &|c| c.stiffness_dimensionless,
            &|c| c.damping_dimensionless,
            4,
        );
    }
}
