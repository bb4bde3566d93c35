//! `tiltpad sweep CONFIG --speed-rpm FROM:TO:N ...`: equilibrium and coefficients at each speed
//! of a range, the table rotor codes import. Each point is solved from a cold start exactly as
//! `tiltpad coefficients` solves it, so every entry equals that command's output at its speed.
//! The points are independent and are solved on the machine's cores (the result does not depend
//! on how many).

use serde::Serialize;
use std::path::PathBuf;

use super::coefficients::{CONVENTIONS, OutputArgs, Point, csv_header, point, print_csv_rows, print_table};
use super::text::fixed;
use super::{Failure, Format, operating, print_warnings, svg_path};
use tiltpad::config::{OperatingPoint, load_file};
use tiltpad::equilibrium::equilibrium;
use tiltpad::error::InputError;
use tiltpad::model::BearingModel;
use tiltpad::plausibility;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Bearing definition (JSON).
    pub config: PathBuf,
    /// Speeds [rpm]: FROM:TO:N (N equally spaced speeds, ends included) or a list 2000,4000,8000.
    #[arg(long)]
    pub speed_rpm: String,
    /// Static load [N] along the file's load direction (+X if the file has none).
    #[arg(long, allow_negative_numbers = true)]
    pub load: Option<f64>,
    #[command(flatten)]
    pub output: OutputArgs,
    /// Draw the synchronous K and B (and the direct terms at the other whirl ratios) against
    /// speed to this SVG file.
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

#[derive(Serialize)]
struct Output<'a> {
    bearing: &'a str,
    points: &'a [Point],
    warnings: &'a [String],
    conventions: &'static str,
}

/// Parse `FROM:TO:N` or a comma-separated list of speeds [rpm].
pub fn parse_speeds(text: &str) -> Result<Vec<f64>, InputError> {
    let flag = "--speed-rpm";
    let form = "FROM:TO:N (e.g. 2000:12000:11) or a list of speeds (e.g. 2000,4000,8000), in rpm > 0";
    let number = |s: &str| s.trim().parse::<f64>().map_err(|_| InputError::new(flag, format!("{s:?}"), form));
    let speeds = if let Some((from, rest)) = text.split_once(':') {
        let (to, n) = rest.split_once(':').ok_or_else(|| InputError::new(flag, format!("{text:?}"), form))?;
        let (from, to) = (number(from)?, number(to)?);
        let n: usize = n.trim().parse().map_err(|_| InputError::new(flag, format!("N = {n:?}"), "an integer >= 2"))?;
        if !(2..=10_000).contains(&n) {
            return Err(InputError::new(flag, format!("N = {n}"), "an integer in [2, 10000]"));
        }
        (0..n).map(|i| from + (to - from) * i as f64 / (n - 1) as f64).collect()
    } else {
        text.split(',').map(number).collect::<Result<Vec<_>, _>>()?
    };
    if let Some(bad) = speeds.iter().find(|s| !(s.is_finite() && **s > 0.0)) {
        return Err(InputError::new(flag, bad, form));
    }
    Ok(speeds)
}

pub fn run(a: &Args) -> Result<(), Failure> {
    let (cfg, bearing) = load_file(&a.config)?;
    let speeds = parse_speeds(&a.speed_rpm)?;
    let load = operating::load(&cfg, a.load)?;
    let ratios = a.output.ratios()?;
    if let Some(p) = &a.plot {
        svg_path("--plot", p)?;
    }
    let ops =
        speeds.iter().map(|&rpm| OperatingPoint::new(rpm, load).map(|op| (rpm, op))).collect::<Result<Vec<_>, _>>()?;
    // Independent cold starts, one bearing model per thread.
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get()).min(ops.len());
    let chunk = ops.len().div_ceil(threads);
    type Solved = Result<(Point, Vec<String>), Failure>;
    let solved: Vec<Solved> = std::thread::scope(|scope| {
        let handles: Vec<_> = ops
            .chunks(chunk)
            .map(|part| {
                let bearing = bearing.clone();
                let ratios = &ratios;
                scope.spawn(move || {
                    part.iter()
                        .map(|&(rpm, op)| {
                            // A fresh model per point: nothing carries over from the previous speed.
                            let mut model = BearingModel::new(bearing.clone());
                            let eq =
                                equilibrium(&mut model, &op).map_err(|e| Failure::Io(format!("at {rpm} rpm: {e}")))?;
                            let c = eq.coefficients(&model, ratios);
                            Ok((point(&model, rpm, &op, &eq, &c), plausibility::check(&model.bearing, Some(&eq))))
                        })
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        handles.into_iter().flat_map(|h| h.join().expect("a sweep thread panicked")).collect()
    });
    let mut points = Vec::with_capacity(solved.len());
    let mut warnings: Vec<String> = Vec::new();
    for s in solved {
        let (p, w) = s?;
        for w in w {
            let tagged = format!("at {} rpm: {w}", p.operating.speed_rpm);
            warnings.push(tagged);
        }
        points.push(p);
    }
    print_warnings(&warnings);
    let name = &bearing.name;
    match a.output.format {
        Format::Json => {
            let out = Output { bearing: name, points: &points, warnings: &warnings, conventions: CONVENTIONS };
            println!("{}", serde_json::to_string_pretty(&out).expect("serialisable output"));
        }
        Format::Csv => {
            println!("{}", csv_header(true));
            for p in &points {
                let e = &p.equilibrium;
                let o = &p.operating;
                let lead = format!(
                    "{},{},{},{},{}",
                    o.speed_rpm,
                    o.load[0].hypot(o.load[1]),
                    o.sommerfeld.map_or(String::new(), |s| format!("{s:.6e}")),
                    fixed(e.eccentricity_ratio, 6),
                    fixed(e.attitude_angle_deg, 4)
                );
                print_csv_rows(p, Some(&lead));
            }
        }
        Format::Table => {
            for (k, p) in points.iter().enumerate() {
                if k > 0 {
                    println!("\n{}", "-".repeat(100));
                }
                print_table(name, p, a.output.dimensionless);
            }
        }
    }
    if let Some(path) = &a.plot {
        super::plot::speed_svg(path, &format!("{name}: coefficients against speed"), &points).map_err(Failure::Io)?;
    }
    Ok(())
}
