//! `tiltpad unbalance CONFIG --speed-rpm FROM:TO:N --unbalance ME [--model kc|synchronous]`: the
//! linear steady unbalance response against speed, amplitude and phase at the journal and the
//! disk, the form a rotordynamicist reads first. At each speed the static equilibrium is solved
//! (as `tiltpad coefficients` solves it), the bearing linearised with the chosen model, and the
//! response to the rotating unbalance force `m e Ω² (cos Ωt, sin Ωt)` at the disk (the journal of
//! a rigid rotor) computed exactly (`dynamics::linear::harmonic_response`).

use serde::Serialize;
use std::path::PathBuf;

use super::rotor::{RotorArgs, setup};
use super::text::fixed;
use super::{Failure, Format, print_warnings, svg_path};
use nalgebra::Complex;
use tiltpad::config::OperatingPoint;
use tiltpad::dynamics::ModelKind;
use tiltpad::dynamics::linear::harmonic_response;
use tiltpad::equilibrium::equilibrium;
use tiltpad::error::InputError;
use tiltpad::geometry::rpm_to_rad_s;
use tiltpad::model::BearingModel;
use tiltpad::plausibility;

#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum LinearModel {
    /// The pad assembly kept, condensed at the forcing frequency Ω (exact for the linear film).
    Kc,
    /// The eight coefficients at ω = Ω.
    Synchronous,
}

#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub rotor: RotorArgs,
    /// Speeds [rpm]: FROM:TO:N (N equally spaced speeds, ends included) or a list 2000,4000,8000.
    #[arg(long)]
    pub speed_rpm: String,
    /// Unbalance m·e [kg m] at the disk (at the journal for a rigid rotor); default: the file's.
    #[arg(long, allow_negative_numbers = true)]
    pub unbalance: Option<f64>,
    #[arg(long, value_enum, default_value_t = LinearModel::Kc)]
    pub model: LinearModel,
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// Draw the amplitude and phase lag against speed (the Bode plot) to this SVG file.
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

/// One station's response along x and y: 0-peak amplitude [m] and phase lag behind the
/// unbalance [deg, 0–360) (the unbalance points along +X at t = 0 and turns with the rotor).
#[derive(Serialize, Clone, Copy, Debug)]
pub struct Response {
    pub x_amplitude: f64,
    pub x_lag_deg: f64,
    pub y_amplitude: f64,
    pub y_lag_deg: f64,
}

impl Response {
    fn of(z: [Complex<f64>; 2]) -> Self {
        // x(t) = |X| cos(Ωt + arg X) against the unbalance along cos(Ωt) (x) and sin(Ωt) =
        // cos(Ωt − 90°) (y): the lags are −arg X and −arg Y − 90°.
        let lag = |a: f64| (-a.to_degrees()).rem_euclid(360.0);
        Response {
            x_amplitude: z[0].norm(),
            x_lag_deg: lag(z[0].arg()),
            y_amplitude: z[1].norm(),
            y_lag_deg: lag(z[1].arg() + std::f64::consts::FRAC_PI_2),
        }
    }
}

#[derive(Serialize)]
struct Row {
    speed_rpm: f64,
    journal: Response,
    #[serde(skip_serializing_if = "Option::is_none")]
    disk: Option<Response>,
}

#[derive(Serialize)]
struct Output<'a> {
    bearing: &'a str,
    model: &'static str,
    unbalance: f64,
    amplitudes: &'static str,
    rows: &'a [Row],
    warnings: &'a [String],
}

pub fn run(a: &Args) -> Result<(), Failure> {
    let speeds = super::sweep::parse_speeds(&a.speed_rpm)?;
    if let Some(p) = &a.plot {
        svg_path("--plot", p)?;
    }
    let s = setup(&a.rotor, a.unbalance)?;
    let me = s.rotor.unbalance;
    if !(me > 0.0) {
        return Err(InputError::new(
            "--unbalance",
            me,
            "an unbalance > 0 kg m (the flag, or \"unbalance\" in the file's rotor section)",
        )
        .into());
    }
    let kind = match a.model {
        LinearModel::Kc => ModelKind::Kc,
        LinearModel::Synchronous => ModelKind::Synchronous,
    };
    let name = kind.name();
    let mut rows = Vec::with_capacity(speeds.len());
    let mut warnings = Vec::new();
    let unbalance_field = if a.unbalance.is_some() { "--unbalance" } else { "rotor.unbalance" };
    let top_speed = speeds.iter().copied().fold(0.0, f64::max);
    warnings.extend(plausibility::rotor(unbalance_field, &s.rotor, rpm_to_rad_s(top_speed)));
    for &rpm in &speeds {
        let op = OperatingPoint::new(rpm, s.load)?;
        let mut model = BearingModel::new(s.bearing.clone());
        let eq = equilibrium(&mut model, &op).map_err(|e| Failure::Io(format!("at {rpm} rpm: {e}")))?;
        warnings
            .extend(plausibility::check(&model.bearing, Some(&eq)).into_iter().map(|w| format!("at {rpm} rpm: {w}")));
        let w = rpm_to_rad_s(rpm);
        let f = me * w * w;
        let force = [Complex::new(f, 0.0), Complex::new(0.0, -f)];
        let zero = [Complex::new(0.0, 0.0); 2];
        let (journal, disk) = harmonic_response(&model, &eq, &s.rotor, kind, w, zero, force)
            .map_err(|e| Failure::Io(format!("at {rpm} rpm: {e}")))?;
        rows.push(Row { speed_rpm: rpm, journal: Response::of(journal), disk: disk.map(Response::of) });
    }
    print_warnings(&warnings);
    let bearing = s.bearing.name.as_str();
    match a.format {
        Format::Json => {
            let out = Output {
                bearing,
                model: name,
                unbalance: me,
                amplitudes: "0-peak [m]; lags behind the unbalance [deg], which lies along +X at t = 0 and turns with the rotor",
                rows: &rows,
                warnings: &warnings,
            };
            println!("{}", serde_json::to_string_pretty(&out).expect("serialisable output"));
        }
        Format::Csv => {
            let disk = rows.first().is_some_and(|r| r.disk.is_some());
            let mut head =
                "speed_rpm,journal_x_amplitude,journal_x_lag_deg,journal_y_amplitude,journal_y_lag_deg".to_string();
            if disk {
                head.push_str(",disk_x_amplitude,disk_x_lag_deg,disk_y_amplitude,disk_y_lag_deg");
            }
            println!("{head}");
            for r in &rows {
                let cells = |p: &Response| {
                    format!(
                        "{:.6e},{},{:.6e},{}",
                        p.x_amplitude,
                        fixed(p.x_lag_deg, 3),
                        p.y_amplitude,
                        fixed(p.y_lag_deg, 3)
                    )
                };
                let mut line = format!("{},{}", r.speed_rpm, cells(&r.journal));
                if let Some(d) = &r.disk {
                    line.push(',');
                    line.push_str(&cells(d));
                }
                println!("{line}");
            }
        }
        Format::Table => {
            println!(
                "{bearing}: unbalance response, {name} model, m e = {me:e} kg m (amplitudes 0-peak, lags behind the unbalance)"
            );
            let disk = rows.first().is_some_and(|r| r.disk.is_some());
            let mut head = format!(
                "{:>10} | {:>12} {:>8} {:>12} {:>8}",
                "rpm", "journal x um", "lag deg", "journal y um", "lag deg"
            );
            if disk {
                head.push_str(&format!(" | {:>10} {:>8} {:>10} {:>8}", "disk x um", "lag deg", "disk y um", "lag deg"));
            }
            println!("{head}");
            for r in &rows {
                let cells = |p: &Response, w: usize| {
                    format!(
                        "{:>w$} {:>8} {:>w$} {:>8}",
                        fixed(p.x_amplitude * 1e6, 4),
                        fixed(p.x_lag_deg, 1),
                        fixed(p.y_amplitude * 1e6, 4),
                        fixed(p.y_lag_deg, 1)
                    )
                };
                let mut line = format!("{:>10} | {}", fixed(r.speed_rpm, 1), cells(&r.journal, 12));
                if let Some(d) = &r.disk {
                    line.push_str(&format!(" | {}", cells(d, 10)));
                }
                println!("{line}");
            }
        }
    }
    if let Some(path) = &a.plot {
        let series = |f: &dyn Fn(&Row) -> Option<Response>| -> Option<Vec<(f64, Response)>> {
            rows.iter().map(|r| f(r).map(|p| (r.speed_rpm, p))).collect()
        };
        let journal = series(&|r| Some(r.journal)).unwrap_or_default();
        let disk = series(&|r| r.disk);
        let file = a.rotor.config.file_name().map_or_else(String::new, |f| f.to_string_lossy().into_owned());
        let title = format!("{file}: unbalance response, {name} model, m e = {me:e} kg m");
        super::plot::bode_svg(path, &title, &journal, disk.as_deref()).map_err(Failure::Io)?;
    }
    Ok(())
}
