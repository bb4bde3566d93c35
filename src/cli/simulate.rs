//! `tiltpad simulate CONFIG --duration T ...`: a transient written as CSV, optionally plotted.

use std::io::Write;
use std::path::PathBuf;

use super::plot_time::{Sample, TimePlot};
use super::rotor::{RotorArgs, setup};
use super::{Failure, operating, print_warnings, svg_path};
use tiltpad::dynamics::{Inputs, ModelKind, Settings, SimError, Simulation, SpeedProfile, record};
use tiltpad::error::InputError;
use tiltpad::plausibility;

#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModelChoice {
    Nonlinear,
    Kc,
    Synchronous,
    /// The nonlinear model with every pad's film loads interpolated in a table built once.
    Tabulated,
}

impl From<ModelChoice> for ModelKind {
    fn from(m: ModelChoice) -> Self {
        match m {
            ModelChoice::Nonlinear => ModelKind::Nonlinear,
            ModelChoice::Kc => ModelKind::Kc,
            ModelChoice::Synchronous => ModelKind::Synchronous,
            ModelChoice::Tabulated => ModelKind::Tabulated,
        }
    }
}

/// `--integrator`: the time integrator.
#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum IntegratorChoice {
    /// ROS34PW2: linearly implicit Rosenbrock-W, order 3, L-stable (the default).
    #[value(alias = "rosenbrock")]
    Ros34pw2,
    /// Dormand–Prince 5(4): explicit.
    Dopri5,
}

impl From<IntegratorChoice> for tiltpad::dynamics::IntegratorKind {
    fn from(c: IntegratorChoice) -> Self {
        match c {
            IntegratorChoice::Ros34pw2 => tiltpad::dynamics::IntegratorKind::Ros34pw2,
            IntegratorChoice::Dopri5 => tiltpad::dynamics::IntegratorKind::Dopri5,
        }
    }
}

#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub rotor: RotorArgs,
    /// Unbalance m·e [kg m] (at the disk; at the journal for a rigid rotor).
    #[arg(long, allow_negative_numbers = true)]
    pub unbalance: Option<f64>,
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
    #[arg(long, default_value_t = tiltpad::dynamics::DEFAULT_RTOL)]
    pub rtol: f64,
    /// The time integrator.
    #[arg(long, value_enum, default_value_t = IntegratorChoice::Ros34pw2)]
    pub integrator: IntegratorChoice,
    /// Draw the orbit and the time series (and for a speed profile the 1x amplitude and phase
    /// against speed) to this SVG file.
    #[arg(long)]
    pub plot: Option<PathBuf>,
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

/// One row of the record ([`tiltpad::dynamics::record`]) as CSV.
fn csv_row(
    sim: &mut Simulation,
    out: &mut dyn Write,
    values: &mut Vec<f64>,
    columns: &[String],
) -> Result<(), Failure> {
    values.clear();
    record::row(sim, values);
    let io = |e: std::io::Error| Failure::Io(format!("writing CSV: {e}"));
    write_row(columns, values, out).map_err(io)
}

/// One CSV row: the speed in rpm to 6 decimals; forces, the film, pressure, power and flows to 7
/// significant digits; positions, angles and rates to 10 (what the tests compare to).
fn write_row(columns: &[String], values: &[f64], out: &mut dyn Write) -> std::io::Result<()> {
    use std::fmt::Write as _;
    let mut line = String::with_capacity(16 * values.len());
    for (k, (name, v)) in columns.iter().zip(values).enumerate() {
        if k > 0 {
            line.push(',');
        }
        match record::quantity(name) {
            "speed_rpm" => {
                let _ = write!(line, "{v:.6}");
            }
            "fx" | "fy" | "min_film" | "max_pressure" | "power_loss" | "inlet_flow" | "side_flow" | "outlet_flow"
            | "squeeze_flow" => super::text::push_scientific(&mut line, *v, 6),
            _ => super::text::push_scientific(&mut line, *v, 9),
        }
    }
    line.push('\n');
    out.write_all(line.as_bytes())
}

pub fn run(a: &Args) -> Result<(), Failure> {
    if !(a.duration.is_finite() && a.duration > 0.0) {
        return Err(InputError::new("--duration", a.duration, "a finite time > 0 s").into());
    }
    if !(a.output_interval.is_finite() && a.output_interval > 0.0) {
        return Err(InputError::new("--output-interval", a.output_interval, "a finite interval > 0 s").into());
    }
    if !(a.rtol.is_finite() && a.rtol > 0.0 && a.rtol < 0.1) {
        return Err(InputError::new("--rtol", a.rtol, "(0, 0.1)").into());
    }
    if let Some(p) = &a.plot {
        svg_path("--plot", p)?;
    }
    if let Some(p) = &a.output {
        super::output_path("--output", p)?;
    }
    let harmonics = a.force.iter().map(|f| super::inputs::harmonic_force(f)).collect::<Result<Vec<_>, _>>()?;
    let kind = ModelKind::from(a.model);
    let mut settings = Settings::default();
    settings.tolerances.rtol = a.rtol;
    settings.integrator = a.integrator.into();
    let store = std::sync::Arc::new(tiltpad::table_cache::DiskStore::default_place());
    let mut sim = if let Some(m) = super::rotor::machine(&a.rotor)? {
        // A rotor of matrices on its bearings; its statics load them.
        if a.unbalance.is_some() {
            return Err(InputError::new(
                "--unbalance",
                "given with a machine file",
                "no such flag: the machine file's rotor.unbalance (magnitude and phase per node)",
            )
            .into());
        }
        let speed = match &a.speed_profile {
            Some(p) => super::inputs::speed_profile(p)?,
            None => SpeedProfile::constant_rpm(super::rotor::machine_speed_rpm(&m, a.speed_rpm)?)?,
        };
        for (_, b) in &m.bearings {
            print_warnings(&plausibility::check(b, None));
        }
        let inputs = Inputs { speed, static_load: [0.0; 2], external: [0.0, 0.0], harmonics };
        if m.bearings.len() == 1 {
            let bearing = m.bearings[0].1.clone();
            Simulation::new_with_store(bearing, m.rotor, kind, inputs, settings, store).map_err(sim_failure)?
        } else {
            // Every bearing with the model of `--model`; the first bearing's node is the journal.
            let bearings = m.bearings.iter().map(|(_, b)| (b.clone(), kind)).collect();
            Simulation::machine(&m.rotor, bearings, inputs, settings, store).map_err(sim_failure)?
        }
    } else {
        let s = setup(&a.rotor, a.unbalance)?;
        let speed = match &a.speed_profile {
            Some(p) => super::inputs::speed_profile(p)?,
            None => SpeedProfile::constant_rpm(operating::speed_rpm(&s.config, a.speed_rpm)?)?,
        };
        let mut warnings = plausibility::check(&s.bearing, None);
        let unbalance_field = if a.unbalance.is_some() { "--unbalance" } else { "rotor.unbalance" };
        warnings.extend(plausibility::rotor(unbalance_field, &s.rotor, speed.max_until(a.duration)));
        print_warnings(&warnings);
        let inputs = Inputs { speed, static_load: s.load, external: [0.0, 0.0], harmonics };
        Simulation::new_with_store(s.bearing, s.rotor, kind, inputs, settings, store).map_err(sim_failure)?
    };

    let mut out: Box<dyn Write> = match &a.output {
        Some(p) => Box::new(std::io::BufWriter::new(
            std::fs::File::create(p)
                .map_err(|e| InputError::new("--output", p.display(), format!("a writable file ({e})")))?,
        )),
        None => Box::new(std::io::BufWriter::new(std::io::stdout().lock())),
    };
    let io = |e: std::io::Error| Failure::Io(format!("writing CSV: {e}"));
    let columns = record::columns_of(&sim);
    writeln!(out, "{}", columns.join(",")).map_err(io)?;
    let mut values = Vec::with_capacity(columns.len());
    csv_row(&mut sim, &mut *out, &mut values, &columns)?;
    let mut plot = a.plot.as_ref().map(|_| {
        let eq = sim.equilibrium();
        TimePlot::new([eq.x, eq.y], a.speed_profile.is_some())
    });
    if let Some(p) = plot.as_mut() {
        p.push(Sample::of(&sim));
    }
    #[cfg(feature = "rerun")]
    let mut stream = match &a.rerun {
        Some(t) => {
            let target = tiltpad::rerun::Target::parse(t)?;
            if !(a.rerun_rate.is_finite() && a.rerun_rate > 0.0) {
                return Err(InputError::new("--rerun-rate", a.rerun_rate, "a rate > 0 per simulated second").into());
            }
            let every = (1.0 / (a.rerun_rate * a.output_interval)).round().max(1.0) as usize;
            let name = format!("{kind:?}").to_lowercase();
            let s = tiltpad::rerun::Streamer::for_simulation(&target, &sim, &[name.as_str()], every)
                .map_err(Failure::Io)?;
            eprintln!("streaming to Rerun every {every} output row(s), clearance drawn x{}", s.magnification());
            Some(s)
        }
        None => None,
    };
    #[cfg(feature = "rerun")]
    log_state(&mut stream, &sim);
    let steps = (a.duration / a.output_interval).ceil() as usize;
    // A progress bar only on a terminal (indicatif draws nothing when stderr is not one).
    let progress = indicatif::ProgressBar::new(steps as u64).with_style(
        indicatif::ProgressStyle::with_template("[{bar:40}] {percent:>3} % {msg}")
            .expect("a valid template")
            .progress_chars("#>-"),
    );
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
                s.stopped(&sim, &e);
            }
            stopped = Some(e);
            break;
        }
        csv_row(&mut sim, &mut *out, &mut values, &columns)?;
        if let Some(p) = plot.as_mut() {
            p.push(Sample::of(&sim));
        }
        #[cfg(feature = "rerun")]
        log_state(&mut stream, &sim);
        progress.set_position((k + 1) as u64);
    }
    out.flush().map_err(io)?;
    #[cfg(feature = "rerun")]
    if let Some(s) = stream.as_ref() {
        s.finish();
    }
    progress.finish_and_clear();
    let elapsed = wall.elapsed().as_secs_f64();
    let t = sim.state().time;
    eprintln!(
        "simulated {t:.4} s in {elapsed:.3} s wall time: real-time factor {:.3} ({} model, {}, {} evaluations, {} Jacobians)",
        t / elapsed.max(1e-12),
        format!("{kind:?}").to_lowercase(),
        sim.integrator().name(),
        sim.evaluations,
        sim.jacobians
    );
    if let Some(r) = sim.tabulation_report() {
        eprintln!("{r}");
    }
    if let (Some(p), Some(path)) = (plot, &a.plot) {
        let title = format!("{}: {} model", sim_title(&a.rotor.config), format!("{kind:?}").to_lowercase());
        p.write_svg(path, &title).map_err(Failure::Io)?;
    }
    match stopped {
        Some(e) => Err(sim_failure(e)),
        None => Ok(()),
    }
}

fn sim_title(config: &std::path::Path) -> String {
    config.file_name().map_or_else(|| config.display().to_string(), |n| n.to_string_lossy().into_owned())
}

#[cfg(feature = "rerun")]
fn log_state(stream: &mut Option<tiltpad::rerun::Streamer>, sim: &Simulation) {
    if let Some(s) = stream.as_mut() {
        s.record(0, sim);
    }
}

pub(super) fn sim_failure(e: SimError) -> Failure {
    match e {
        SimError::Input(i) => Failure::Input(i),
        SimError::Stopped { .. } | SimError::WorkLimit { .. } | SimError::TimeLimit { .. } => {
            Failure::Io(e.to_string())
        }
    }
}
