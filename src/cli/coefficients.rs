//! `tiltpad coefficients CONFIG ...`

use serde::Serialize;
use std::path::PathBuf;

use super::{Failure, Format, parse_list};
use crate::config::{OperatingPoint, load_file};
use crate::equilibrium::{Equilibrium, equilibrium};
use crate::error::InputError;
use crate::geometry::rad_s_to_rpm;
use crate::model::BearingModel;
use crate::reduction::BearingCoefficients;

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
    /// Whirl-to-spin frequency ratios Λ; the synchronous ratio 1 is always added.
    #[arg(long, default_value = "0.25,0.5,1,2", allow_hyphen_values = true)]
    pub frequency_ratios: String,
    #[arg(long, value_enum, default_value_t = Format::Json)]
    pub format: Format,
    /// Draw K(Λ)/K(1) and B(Λ)/B(1) to this SVG file.
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

#[derive(Serialize)]
struct Output {
    bearing: String,
    operating: OperatingOut,
    equilibrium: EquilibriumOut,
    coefficients: Vec<CoefficientsOut>,
    conventions: &'static str,
}

#[derive(Serialize)]
struct OperatingOut {
    speed_rpm: f64,
    load: [f64; 2],
    sommerfeld: Option<f64>,
    reynolds_number: f64,
}

#[derive(Serialize)]
struct EquilibriumOut {
    x: f64,
    y: f64,
    eccentricity_ratio: f64,
    attitude_angle_deg: f64,
    iterations: usize,
    pads: Vec<PadOut>,
}

#[derive(Serialize)]
struct PadOut {
    pivot_angle_deg: f64,
    tilt: f64,
    pivot_displacement: f64,
    min_film: f64,
    max_pressure: f64,
    load: f64,
    unloaded: bool,
}

#[derive(Serialize)]
struct CoefficientsOut {
    frequency_ratio: f64,
    stiffness: [[f64; 2]; 2],
    damping: [[f64; 2]; 2],
    stiffness_dimensionless: Option<[[f64; 2]; 2]>,
    damping_dimensionless: Option<[[f64; 2]; 2]>,
}

const CONVENTIONS: &str = "SI units; X along the load, Y 90 deg ahead in the direction of rotation; \
K = -dF/dq, B = -dF/dq' of the film force on the journal; dimensionless with the machined pad \
clearance Cp: K Cp/W, B Cp Omega/W, S = mu N L D (R/Cp)^2 / W; tilt in rad, positive closes the trailing edge";

fn rows(m: &nalgebra::Matrix2<f64>) -> [[f64; 2]; 2] {
    [[m[(0, 0)], m[(0, 1)]], [m[(1, 0)], m[(1, 1)]]]
}

pub fn run(a: &Args) -> Result<(), Failure> {
    let (cfg, bearing) = load_file(&a.config)?;
    let file_op = cfg.operating.as_ref();
    let speed_rpm = match (a.speed_rpm, file_op) {
        (Some(r), _) => r,
        (None, Some(op)) => op.speed_rpm,
        (None, None) => {
            return Err(
                InputError::new("--speed-rpm", "missing", "a speed in rpm (the file has no operating point)").into()
            );
        }
    };
    if !(speed_rpm.is_finite() && speed_rpm > 0.0) {
        return Err(InputError::new("--speed-rpm", speed_rpm, "a finite speed > 0 rpm").into());
    }
    let file_load = file_op.map(|op| op.load.components()).unwrap_or([0.0, 0.0]);
    let magnitude = file_load[0].hypot(file_load[1]);
    let dir = if magnitude > 0.0 { [file_load[0] / magnitude, file_load[1] / magnitude] } else { [1.0, 0.0] };
    let omega = crate::geometry::rpm_to_rad_s(speed_rpm);
    let load = match (a.load, a.sommerfeld) {
        (Some(w), _) => {
            if !w.is_finite() || w < 0.0 {
                return Err(InputError::new("--load", w, "a finite load >= 0 N").into());
            }
            [w * dir[0], w * dir[1]]
        }
        (None, Some(s)) => {
            if !(s.is_finite() && s > 0.0) {
                return Err(InputError::new("--sommerfeld", s, "a finite number > 0").into());
            }
            let w = bearing.load_for_sommerfeld(omega, s);
            [w * dir[0], w * dir[1]]
        }
        (None, None) => file_load,
    };
    let op = OperatingPoint::new(speed_rpm, load)?;
    if let Some(p) = &a.plot {
        if p.extension().and_then(|e| e.to_str()).map(|e| e.eq_ignore_ascii_case("svg")) != Some(true) {
            return Err(InputError::new("--plot", p.display(), "a file name ending in .svg").into());
        }
    }
    let mut ratios = parse_list("--frequency-ratios", &a.frequency_ratios)?;
    if !ratios.iter().any(|&r| r == 1.0) {
        ratios.push(1.0);
    }
    ratios.sort_by(f64::total_cmp);
    ratios.dedup();

    let mut model = BearingModel::new(bearing);
    let eq = equilibrium(&mut model, &op)?;
    let coefficients = eq.coefficients(&model, &ratios);
    let out = build_output(&model, &op, &eq, &coefficients);
    match a.format {
        Format::Json => println!("{}", serde_json::to_string_pretty(&out).expect("serialisable output")),
        Format::Csv => print_csv(&out),
        Format::Table => print_table(&out),
    }
    if let Some(path) = &a.plot {
        let sweep: Vec<f64> = (0..=60).map(|i| 0.05 + i as f64 * (3.0 - 0.05) / 60.0).collect();
        let curves = eq.coefficients(&model, &sweep);
        let sync = eq.coefficients(&model, &[1.0])[0];
        let title = format!(
            "{} at {:.0} rpm, S = {:.3}",
            model.bearing.name,
            speed_rpm,
            out.operating.sommerfeld.unwrap_or(f64::NAN)
        );
        super::plot::ratios_svg(path, &title, &curves, &sync).map_err(Failure::Io)?;
    }
    Ok(())
}

fn build_output(model: &BearingModel, op: &OperatingPoint, eq: &Equilibrium, coefs: &[BearingCoefficients]) -> Output {
    let b = &model.bearing;
    let w = op.load_magnitude();
    Output {
        bearing: b.name.clone(),
        operating: OperatingOut {
            speed_rpm: rad_s_to_rpm(op.omega),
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
            pads: eq
                .pads
                .iter()
                .zip(&b.pads)
                .map(|(p, g)| PadOut {
                    pivot_angle_deg: g.pivot_angle.to_degrees(),
                    tilt: p.tilt,
                    pivot_displacement: p.pivot,
                    min_film: p.loads.min_film,
                    max_pressure: p.loads.max_pressure,
                    load: p.load(),
                    unloaded: p.unloaded,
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
        conventions: CONVENTIONS,
    }
}

fn print_csv(out: &Output) {
    println!(
        "frequency_ratio,kxx,kxy,kyx,kyy,bxx,bxy,byx,byy,kxx_bar,kxy_bar,kyx_bar,kyy_bar,bxx_bar,bxy_bar,byx_bar,byy_bar"
    );
    for c in &out.coefficients {
        let mut f: Vec<String> = vec![format!("{}", c.frequency_ratio)];
        for m in [&c.stiffness, &c.damping] {
            f.extend(m.iter().flatten().map(|v| format!("{v:.6e}")));
        }
        for m in [&c.stiffness_dimensionless, &c.damping_dimensionless] {
            match m {
                Some(m) => f.extend(m.iter().flatten().map(|v| format!("{v:.6}"))),
                None => f.extend(std::iter::repeat_n(String::new(), 4)),
            }
        }
        println!("{}", f.join(","));
    }
}

fn print_table(out: &Output) {
    let e = &out.equilibrium;
    let o = &out.operating;
    println!(
        "{}: {:.0} rpm, load [{:.1}, {:.1}] N, S = {}, Re = {:.0}",
        out.bearing,
        o.speed_rpm,
        o.load[0],
        o.load[1],
        o.sommerfeld.map_or("-".into(), |s| format!("{s:.4}")),
        o.reynolds_number
    );
    println!(
        "journal x = {:.3} um, y = {:.3} um, e/Cp = {:.4}, attitude {:.2} deg ({} iterations)",
        e.x * 1e6,
        e.y * 1e6,
        e.eccentricity_ratio,
        e.attitude_angle_deg,
        e.iterations
    );
    println!(
        "{:>8} {:>12} {:>12} {:>14} {:>12} {:>9}",
        "pivot", "tilt [mrad]", "hmin [um]", "pmax [MPa]", "load [N]", "unloaded"
    );
    for p in &e.pads {
        println!(
            "{:>8.1} {:>12.5} {:>12.3} {:>14.4} {:>12.1} {:>9}",
            p.pivot_angle_deg,
            p.tilt * 1e3,
            p.min_film * 1e6,
            p.max_pressure * 1e-6,
            p.load,
            p.unloaded
        );
    }
    println!();
    println!(
        "{:>6} | {:>10} {:>10} {:>10} {:>10} [MN/m] | {:>10} {:>10} {:>10} {:>10} [kN s/m]",
        "ratio", "kxx", "kxy", "kyx", "kyy", "bxx", "bxy", "byx", "byy"
    );
    for c in &out.coefficients {
        let k = c.stiffness;
        let b = c.damping;
        println!(
            "{:>6.3} | {:>10.3} {:>10.3} {:>10.3} {:>10.3}        | {:>10.3} {:>10.3} {:>10.3} {:>10.3}",
            c.frequency_ratio,
            k[0][0] * 1e-6,
            k[0][1] * 1e-6,
            k[1][0] * 1e-6,
            k[1][1] * 1e-6,
            b[0][0] * 1e-3,
            b[0][1] * 1e-3,
            b[1][0] * 1e-3,
            b[1][1] * 1e-3
        );
    }
}
