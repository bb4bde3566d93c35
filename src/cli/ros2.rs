//! `tiltpad ros2 CONFIG [--namespace /tiltpad] [--rate HZ] [--real-time-factor F | --as-fast-as-possible]`

use super::Failure;
use super::operating;
use super::rotor::{RotorArgs, setup};
use super::simulate::{IntegratorChoice, ModelChoice};
use tiltpad::dynamics::{Inputs, ModelKind, Settings, Simulation, SpeedProfile};
use tiltpad::error::InputError;
use tiltpad::ros2::{Options, Pace, run};

#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub rotor: RotorArgs,
    /// Unbalance m·e [kg m] (at the disk; at the journal for a rigid rotor).
    #[arg(long, allow_negative_numbers = true)]
    pub unbalance: Option<f64>,
    /// Namespace of the node and its topics.
    #[arg(long, default_value = "/tiltpad")]
    pub namespace: String,
    /// Publications per simulated second (the simulation steps 1/rate between them).
    #[arg(long, default_value_t = 100.0)]
    pub rate: f64,
    /// Simulated seconds per wall second.
    #[arg(long, default_value_t = 1.0, conflicts_with = "as_fast_as_possible")]
    pub real_time_factor: f64,
    /// Step as fast as the model runs (stamps and /clock start at 0).
    #[arg(long)]
    pub as_fast_as_possible: bool,
    /// Stop after this much simulated time [s] (default: run until SIGINT/SIGTERM).
    #[arg(long)]
    pub duration: Option<f64>,
    /// Start speed [rpm] (default: the file's).
    #[arg(long, allow_negative_numbers = true)]
    pub speed_rpm: Option<f64>,
    #[arg(long, value_enum, default_value_t = ModelChoice::Nonlinear)]
    pub model: ModelChoice,
    /// The time integrator.
    #[arg(long, value_enum, default_value_t = IntegratorChoice::Ros34pw2)]
    pub integrator: IntegratorChoice,
    /// DDS discovery on 127.0.0.1 only (the domain is ROS_DOMAIN_ID, default 0).
    #[arg(long)]
    pub loopback: bool,
    /// Stream the run to Rerun: spawn, connect[=URL] or save=FILE.rrd (cargo feature `rerun`),
    /// every published state.
    #[cfg(feature = "rerun")]
    #[arg(long)]
    pub rerun: Option<String>,
}

pub fn run_node(a: &Args) -> Result<(), Failure> {
    let positive = |field: &str, v: f64| {
        if v.is_finite() && v > 0.0 { Ok(v) } else { Err(InputError::new(field, v, "a finite value > 0")) }
    };
    positive("--rate", a.rate)?;
    if !a.as_fast_as_possible {
        positive("--real-time-factor", a.real_time_factor)?;
    }
    if let Some(d) = a.duration {
        positive("--duration", d)?;
    }
    if !a.namespace.starts_with('/') {
        return Err(InputError::new("--namespace", &a.namespace, "an absolute ROS namespace such as /tiltpad").into());
    }
    let domain_id = match std::env::var("ROS_DOMAIN_ID") {
        Ok(s) if !s.is_empty() => s
            .parse::<u16>()
            .ok()
            .filter(|d| *d <= 232)
            .ok_or_else(|| InputError::new("ROS_DOMAIN_ID", s, "an integer in 0..=232"))?,
        _ => 0,
    };
    let s = setup(&a.rotor, a.unbalance)?;
    let (bearing, rotor, load) = (s.bearing, s.rotor, s.load);
    let rpm = operating::speed_rpm(&s.config, a.speed_rpm)?;
    let kind = ModelKind::from(a.model);
    let name = bearing.name.clone();
    let speed = SpeedProfile::constant_rpm(rpm)?;
    let inputs = Inputs { speed, static_load: load, external: [0.0, 0.0], harmonics: vec![] };
    let settings = Settings { integrator: a.integrator.into(), ..Settings::default() };
    let store = std::sync::Arc::new(tiltpad::table_cache::DiskStore::default_place());
    let sim = Simulation::new_with_store(bearing, rotor, kind, inputs, settings, store)
        .map_err(|e| Failure::Io(e.to_string()))?;
    let options = Options {
        namespace: a.namespace.clone(),
        rate: a.rate,
        pace: if a.as_fast_as_possible { Pace::AsFastAsPossible } else { Pace::RealTime(a.real_time_factor) },
        duration: a.duration,
        loopback: a.loopback,
        domain_id,
        bearing_name: name,
    };
    #[cfg(feature = "rerun")]
    let mut stream = match &a.rerun {
        Some(t) => {
            let target = tiltpad::rerun::Target::parse(t)?;
            let name = format!("{kind:?}").to_lowercase();
            Some(tiltpad::rerun::Streamer::for_simulation(&target, &sim, &[name.as_str()], 1).map_err(Failure::Io)?)
        }
        None => None,
    };
    let mut on_state = |_sim: &Simulation| {
        #[cfg(feature = "rerun")]
        if let Some(s) = stream.as_mut() {
            s.record(0, _sim);
        }
    };
    let summary = run(sim, &options, &mut on_state).map_err(Failure::Io)?;
    #[cfg(feature = "rerun")]
    if let Some(s) = stream.as_ref() {
        s.finish();
    }
    eprintln!(
        "tiltpad ros2: {:.4} s simulated in {:.3} s wall time, {} publications{}",
        summary.sim_time,
        summary.wall_time,
        summary.published,
        summary.stopped.map_or(String::new(), |s| format!("; stopped: {s}"))
    );
    Ok(())
}
