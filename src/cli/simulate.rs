//! `tiltpad simulate CONFIG --duration T ...` and `tiltpad modes CONFIG ...`

use serde::Serialize;
use std::io::{IsTerminal, Write};
use std::path::PathBuf;

use super::{Failure, Format};
use crate::config::{BearingConfig, load_file};
use crate::dynamics::linear::{modes, threshold};
use crate::dynamics::{
    HarmonicForce, Inputs, ModelKind, Rotor, RotorConfig, Settings, SimError, Simulation, SpeedProfile,
};
use crate::equilibrium::equilibrium;
use crate::error::InputError;
use crate::geometry::{Bearing, rad_s_to_rpm, rpm_to_rad_s};
use crate::model::BearingModel;

#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum RotorChoice {
    Rigid,
    Jeffcott,
}

#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModelChoice {
    Nonlinear,
    Kc,
    Synchronous,
}

impl From<ModelChoice> for ModelKind {
    fn from(m: ModelChoice) -> Self {
        match m {
            ModelChoice::Nonlinear => ModelKind::Nonlinear,
            ModelChoice::Kc => ModelKind::Kc,
            ModelChoice::Synchronous => ModelKind::Synchronous,
        }
    }
}

/// Rotor and operating point shared by `simulate` and `modes`.
#[derive(clap::Args, Debug)]
pub struct RotorArgs {
    /// Bearing definition (JSON) with a "rotor" section (or pass --rotor rigid --mass M).
    pub config: PathBuf,
    /// Static load [N] along the file's load direction (+X if the file has none).
    #[arg(long, allow_negative_numbers = true)]
    pub load: Option<f64>,
    /// Rotor model (default: the file's).
    #[arg(long, value_enum)]
    pub rotor: Option<RotorChoice>,
    /// Rigid rotor mass carried by this bearing [kg].
    #[arg(long, allow_negative_numbers = true)]
    pub mass: Option<f64>,
    /// Unbalance m·e [kg m].
    #[arg(long, allow_negative_numbers = true)]
    pub unbalance: Option<f64>,
    /// Destabilising cross-coupled stiffness Q [N/m] at the disk (journal for a rigid rotor).
    #[arg(long, allow_negative_numbers = true)]
    pub cross_coupling: Option<f64>,
}

#[derive(clap::Args, Debug)]
pub struct SimulateArgs {
    #[command(flatten)]
    pub rotor: RotorArgs,
    /// Simulated time [s].
    #[arg(long, allow_negative_numbers = true)]
    pub duration: f64,
    /// Constant speed [rpm] (default: the file's).
    #[arg(long, conflicts_with = "speed_profile", allow_negative_numbers = true)]
    pub speed_rpm: Option<f64>,
    /// Piecewise-linear speed, "t0:rpm0,t1:rpm1,...".
    #[arg(long, allow_hyphen_values = true)]
    pub speed_profile: Option<String>,
    #[arg(long, value_enum, default_value_t = ModelChoice::Nonlinear)]
    pub model: ModelChoice,
    /// Harmonic force on the journal, x|y:AMPLITUDE_N:FREQUENCY_HZ[:PHASE_DEG]; repeatable.
    #[arg(long, allow_hyphen_values = true)]
    pub force: Vec<String>,
    /// CSV output file (default: standard output).
    #[arg(long)]
    pub output: Option<PathBuf>,
    /// Interval between CSV rows [s].
    #[arg(long, default_value_t = 1e-4)]
    pub output_interval: f64,
    /// Relative tolerance of the integrator.
    #[arg(long, default_value_t = 1e-6)]
    pub rtol: f64,
    /// Stream the run to Rerun: spawn, connect[=URL] or save=FILE.rrd (cargo feature `rerun`).
    #[cfg(feature = "rerun")]
    #[arg(long)]
    pub rerun: Option<String>,
    /// States streamed to Rerun per simulated second (decimates the output rows; pressure fields
    /// at a tenth of it).
    #[cfg(feature = "rerun")]
    #[arg(long, default_value_t = 1000.0)]
    pub rerun_rate: f64,
}

#[derive(clap::Args, Debug)]
pub struct ModesArgs {
    #[command(flatten)]
    pub rotor: RotorArgs,
    /// Speed [rpm] (default: the file's).
    #[arg(long, allow_negative_numbers = true)]
    pub speed_rpm: Option<f64>,
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
}

/// Bearing, rotor and static load from the file and the options.
pub(super) fn setup(a: &RotorArgs) -> Result<(BearingConfig, Bearing, Rotor, [f64; 2]), Failure> {
    let (cfg, bearing) = load_file(&a.config)?;
    let mut rc: RotorConfig = cfg.rotor.unwrap_or_default();
    if let Some(kind) = a.rotor {
        rc.kind = Some(match kind {
            RotorChoice::Rigid => crate::dynamics::rotor::RotorKindName::Rigid,
            RotorChoice::Jeffcott => crate::dynamics::rotor::RotorKindName::Jeffcott,
        });
    }
    if a.mass.is_some() {
        rc.mass = a.mass;
    }
    if let Some(u) = a.unbalance {
        rc.unbalance = u;
    }
    if let Some(q) = a.cross_coupling {
        rc.cross_coupling = q;
    }
    let rotor = rc.validate()?;
    let file_load = cfg.operating.as_ref().map(|op| op.load.components()).unwrap_or([0.0, 0.0]);
    let load = match a.load {
        Some(w) if !(w.is_finite() && w >= 0.0) => {
            return Err(InputError::new("--load", w, "a finite load >= 0 N").into());
        }
        Some(w) => {
            let mag = file_load[0].hypot(file_load[1]);
            if mag > 0.0 { [w * file_load[0] / mag, w * file_load[1] / mag] } else { [w, 0.0] }
        }
        None => file_load,
    };
    Ok((cfg, bearing, rotor, load))
}

pub(super) fn file_speed(cfg: &BearingConfig, given: Option<f64>) -> Result<f64, Failure> {
    let rpm = given
        .or(cfg.operating.as_ref().map(|o| o.speed_rpm))
        .ok_or_else(|| InputError::new("--speed-rpm", "missing", "a speed in rpm (the file has no operating point)"))?;
    if !(rpm.is_finite() && rpm > 0.0) {
        return Err(InputError::new("--speed-rpm", rpm, "a finite speed > 0 rpm").into());
    }
    Ok(rpm)
}

pub fn simulate(a: &SimulateArgs) -> Result<(), Failure> {
    if !(a.duration.is_finite() && a.duration > 0.0) {
        return Err(InputError::new("--duration", a.duration, "a finite time > 0 s").into());
    }
    if !(a.output_interval.is_finite() && a.output_interval > 0.0) {
        return Err(InputError::new("--output-interval", a.output_interval, "a finite interval > 0 s").into());
    }
    if !(a.rtol.is_finite() && a.rtol > 0.0 && a.rtol < 0.1) {
        return Err(InputError::new("--rtol", a.rtol, "(0, 0.1)").into());
    }
    let (cfg, bearing, rotor, load) = setup(&a.rotor)?;
    let speed = match &a.speed_profile {
        Some(p) => SpeedProfile::parse(p)?,
        None => SpeedProfile::constant_rpm(file_speed(&cfg, a.speed_rpm)?)?,
    };
    let harmonics = a.force.iter().map(|f| HarmonicForce::parse(f)).collect::<Result<Vec<_>, _>>()?;
    let kind = ModelKind::from(a.model);
    let n_pads = bearing.pads.len();
    #[cfg(feature = "rerun")]
    let sim_bearing = bearing.clone();
    let mut settings = Settings::default();
    settings.tolerances.rtol = a.rtol;
    let inputs = Inputs { speed, static_load: load, external: [0.0, 0.0], harmonics };
    let mut sim = Simulation::new(bearing, rotor, kind, inputs, settings).map_err(sim_failure)?;

    let mut out: Box<dyn Write> = match &a.output {
        Some(p) => Box::new(std::io::BufWriter::new(
            std::fs::File::create(p)
                .map_err(|e| InputError::new("--output", p.display(), format!("a writable file ({e})")))?,
        )),
        None => Box::new(std::io::BufWriter::new(std::io::stdout().lock())),
    };
    let io = |e: std::io::Error| Failure::Io(format!("writing CSV: {e}"));
    let mut header = String::from("time,speed_rpm,x,y,vx,vy,fx,fy");
    for k in 1..=n_pads {
        header.push_str(&format!(",pad{k}_tilt"));
    }
    header.push_str(",min_film");
    writeln!(out, "{header}").map_err(io)?;
    let row = |sim: &Simulation, out: &mut dyn Write| -> std::io::Result<()> {
        let o = sim.outputs();
        write!(
            out,
            "{:.9e},{:.6},{:.9e},{:.9e},{:.9e},{:.9e},{:.6e},{:.6e}",
            o.time,
            rad_s_to_rpm(o.speed),
            o.journal[0],
            o.journal[1],
            o.journal[2],
            o.journal[3],
            o.force[0],
            o.force[1]
        )?;
        for p in &o.pads {
            write!(out, ",{:.9e}", p.tilt)?;
        }
        writeln!(out, ",{:.6e}", o.min_film)
    };
    row(&sim, &mut *out).map_err(io)?;
    #[cfg(feature = "rerun")]
    let mut stream = match &a.rerun {
        Some(t) => {
            let target = crate::rerun::Target::parse(t)?;
            if !(a.rerun_rate.is_finite() && a.rerun_rate > 0.0) {
                return Err(InputError::new("--rerun-rate", a.rerun_rate, "a rate > 0 per simulated second").into());
            }
            let every = (1.0 / (a.rerun_rate * a.output_interval)).round().max(1.0) as usize;
            let eq = sim.equilibrium();
            let warn = 3.0 * sim.min_film_limit();
            let name = format!("{kind:?}").to_lowercase();
            let s = crate::rerun::Streamer::new(&target, &sim_bearing, [eq.x, eq.y], &[name.as_str()], every, warn)
                .map_err(Failure::Io)?;
            eprintln!("streaming to Rerun every {every} output row(s), clearance drawn x{}", s.magnification());
            Some(s)
        }
        None => None,
    };
    #[cfg(feature = "rerun")]
    log_state(&mut stream, &sim);
    let steps = (a.duration / a.output_interval).ceil() as usize;
    let progress = std::io::stderr().is_terminal();
    let wall = std::time::Instant::now();
    let mut stopped = None;
    for k in 0..steps {
        let dt = (a.duration - sim.state().time).min(a.output_interval);
        if dt <= 0.0 {
            break;
        }
        if let Err(e) = sim.step(dt) {
            #[cfg(feature = "rerun")]
            if let Some(s) = stream.as_ref() {
                s.event(sim.state().time, "ERROR", &e.to_string());
            }
            stopped = Some(e);
            break;
        }
        row(&sim, &mut *out).map_err(io)?;
        #[cfg(feature = "rerun")]
        log_state(&mut stream, &sim);
        if progress && k % (steps / 100).max(1) == 0 {
            let done = (k + 1) as f64 / steps as f64;
            let bar = (done * 40.0) as usize;
            eprint!("\r[{}{}] {:5.1} %", "#".repeat(bar), " ".repeat(40 - bar), 100.0 * done);
        }
    }
    out.flush().map_err(io)?;
    #[cfg(feature = "rerun")]
    if let Some(s) = stream.as_ref() {
        s.finish();
    }
    if progress {
        eprintln!();
    }
    let elapsed = wall.elapsed().as_secs_f64();
    let t = sim.state().time;
    eprintln!(
        "simulated {t:.4} s in {elapsed:.3} s wall time: real-time factor {:.3} ({} model, {} evaluations)",
        t / elapsed.max(1e-12),
        format!("{kind:?}").to_lowercase(),
        sim.evaluations
    );
    match stopped {
        Some(e) => Err(sim_failure(e)),
        None => Ok(()),
    }
}

/// Stream the current state to Rerun (pressure fields only when the streamer records them).
#[cfg(feature = "rerun")]
fn log_state(stream: &mut Option<crate::rerun::Streamer>, sim: &Simulation) {
    if let Some(s) = stream.as_mut() {
        let p = s.wants_pressures(0).then(|| sim.pressure_fields());
        s.log(0, &sim.outputs(), p.as_deref());
    }
}

fn sim_failure(e: SimError) -> Failure {
    match e {
        SimError::Input(i) => Failure::Input(i),
        SimError::Stopped { .. } => Failure::Io(e.to_string()),
    }
}

#[derive(Serialize)]
struct ModeOut {
    frequency_hz: f64,
    frequency_rpm: f64,
    log_decrement: f64,
    eigenvalue: [f64; 2],
}

#[derive(Serialize)]
struct ModelModes {
    model: &'static str,
    modes: Vec<ModeOut>,
    threshold_cross_coupling: Option<f64>,
}

pub fn modes_cmd(a: &ModesArgs) -> Result<(), Failure> {
    let (cfg, bearing, rotor, load) = setup(&a.rotor)?;
    let rpm = file_speed(&cfg, a.speed_rpm)?;
    let op = crate::config::OperatingPoint::new(rpm, load)?;
    let mut model = BearingModel::new(bearing);
    let eq = equilibrium(&mut model, &op)?;
    let results: Vec<ModelModes> = [(ModelKind::Synchronous, "synchronous"), (ModelKind::Kc, "kc")]
        .iter()
        .map(|&(kind, name)| ModelModes {
            model: name,
            modes: modes(&model, &eq, &rotor, kind, rotor.cross_coupling)
                .iter()
                .filter(|m| m.frequency > 0.0)
                .map(|m| ModeOut {
                    frequency_hz: m.frequency / (2.0 * std::f64::consts::PI),
                    frequency_rpm: rad_s_to_rpm(m.frequency),
                    log_decrement: m.log_decrement,
                    eigenvalue: [m.eigenvalue.re, m.eigenvalue.im],
                })
                .collect(),
            threshold_cross_coupling: threshold(&model, &eq, &rotor, kind),
        })
        .collect();
    match a.format {
        Format::Json => println!("{}", serde_json::to_string_pretty(&results).expect("serialisable")),
        _ => {
            println!(
                "{} at {rpm:.0} rpm ({:.1} rad/s), load [{:.1}, {:.1}] N, Q = {:.4e} N/m",
                model.bearing.name,
                rpm_to_rad_s(rpm),
                load[0],
                load[1],
                rotor.cross_coupling
            );
            for r in &results {
                println!(
                    "\n{} bearing model: threshold Q = {}",
                    r.model,
                    r.threshold_cross_coupling.map_or("none below 1e12 N/m".into(), |q| format!("{q:.4e} N/m"))
                );
                println!("{:>4} {:>12} {:>12} {:>12}", "mode", "f [Hz]", "f [rpm]", "log dec");
                for (i, m) in r.modes.iter().enumerate() {
                    println!(
                        "{:>4} {:>12.3} {:>12.1} {:>12.4}",
                        i + 1,
                        m.frequency_hz,
                        m.frequency_rpm,
                        m.log_decrement
                    );
                }
            }
        }
    }
    Ok(())
}
