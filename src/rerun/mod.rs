//! Rerun adapter (cargo feature `rerun`): streams simulations to the Rerun viewer or an .rrd file.
//!
//! Entities, on the simulated-time timeline `sim_time`, one `RUN` per model streamed
//! (`nonlinear`, `kc`, `synchronous`):
//!
//! - `bearing/RUN/pads`, `bearing/RUN/journal`, `bearing/RUN/orbit`: the 2-D bearing view, in mm,
//!   to scale except that every clearance-sized length (film, journal displacement) is magnified
//!   by [`Streamer::magnification`]; load direction (+x) down. `bearing/equilibrium`: the static
//!   equilibrium point.
//! - `orbit/RUN/journal`, `orbit/RUN/disk` (Jeffcott rotor): the orbits about the static
//!   equilibrium in µm, unmagnified.
//! - `timeseries/QUANTITY/RUN`: journal x, y [µm], disk x [µm] (Jeffcott rotor), speed [rpm], bearing force x, y [kN], every
//!   pad's tilt [mdeg] (`timeseries/tilt/RUN/pad_k`), minimum film [µm], maximum pressure [MPa].
//! - `pressure/RUN/pad_k`: the pad's pressure field [MPa] as a tensor (θ × z), at a tenth of the
//!   state rate (nonlinear model only: the linear models solve no pressures).
//! - `events`: speed changes (every 1 %), film warnings (below 3× the stop limit), stops.
//!
//! A blueprint lays these out: the bearing view and the event log on the left, the time series in
//! a grid, the pressure fields in tabs.

pub mod comparison;

use std::collections::VecDeque;
use std::path::PathBuf;

use ::rerun::blueprint::{
    Blueprint, BlueprintActivation, Grid, Horizontal, Spatial2DView, Tabs, TensorView, TextLogView, TimeSeriesView,
    Vertical,
};
use ::rerun::{Color, LineStrips2D, Points2D, RecordingStream, RecordingStreamBuilder, Scalars, SeriesLines, TextLog};

use crate::dynamics::{Outputs, Simulation};
use crate::error::InputError;
use crate::geometry::Bearing;

/// Where a recording goes.
#[derive(Debug, Clone, PartialEq)]
pub enum Target {
    /// Start a viewer (the `rerun` executable on PATH) and stream to it.
    Spawn,
    /// Stream to a running viewer (default `rerun+http://127.0.0.1:9876/proxy`).
    Connect(Option<String>),
    /// Write an .rrd file.
    Save(PathBuf),
}

impl Target {
    /// `spawn`, `connect`, `connect=URL` or `save=FILE.rrd` (errors name `--rerun`).
    pub fn parse(text: &str) -> Result<Target, InputError> {
        Self::parse_named("--rerun", text)
    }

    /// A recording stream of application `app` to this target.
    fn open(&self, app: &'static str) -> Result<RecordingStream, String> {
        let builder = RecordingStreamBuilder::new(app);
        match self {
            Target::Spawn => builder.spawn(),
            Target::Connect(None) => builder.connect_grpc(),
            Target::Connect(Some(url)) => builder.connect_grpc_opts(url.clone()),
            Target::Save(path) => builder.save(path),
        }
        .map_err(|e| format!("rerun: {e}"))
    }

    /// As [`parse`](Self::parse), with errors naming `field`.
    pub fn parse_named(field: &str, text: &str) -> Result<Target, InputError> {
        let allowed = "spawn, connect, connect=URL or save=FILE.rrd";
        match text.split_once('=') {
            None if text == "spawn" => Ok(Target::Spawn),
            None if text == "connect" => Ok(Target::Connect(None)),
            Some(("connect", url)) if !url.is_empty() => Ok(Target::Connect(Some(url.to_string()))),
            Some(("save", file)) if file.ends_with(".rrd") => Ok(Target::Save(PathBuf::from(file))),
            _ => Err(InputError::new(field, text, allowed)),
        }
    }
}

/// Colours of runs that are not one of the three models.
const COLORS: [[u8; 3]; 3] = [[200, 200, 200], [150, 70, 200], [240, 228, 66]];

/// A run's colour: a model's own (see [`crate::palette`]), else by its place.
fn run_colour(name: &str, k: usize) -> [u8; 3] {
    match crate::dynamics::ModelKind::from_name(name) {
        Some(kind) => crate::palette::model_colour(kind),
        None => COLORS[k % COLORS.len()],
    }
}

/// Streams states of one or more runs of the same bearing.
pub struct Streamer {
    rec: RecordingStream,
    bearing: Bearing,
    runs: Vec<String>,
    magnification: f64,
    /// Log every `every`-th state given to [`log`](Self::log) (per run).
    every: usize,
    counters: Vec<usize>,
    trails: Vec<VecDeque<[f32; 2]>>,
    /// Orbits about the equilibrium [µm]: journal, and disk (Jeffcott rotor).
    orbits: Vec<[VecDeque<[f32; 2]>; 2]>,
    eq: [f64; 2],
    last_speed: Vec<f64>,
    warned: Vec<bool>,
    warn_film: f64,
}

const TRAIL: usize = 200;

impl Streamer {
    /// Open a recording for the given runs of `bearing`, with its static equilibrium at `eq`
    /// (journal x, y [m]); `every` decimates the states given to [`log`](Self::log).
    pub fn new(
        target: &Target,
        bearing: &Bearing,
        eq: [f64; 2],
        runs: &[&str],
        every: usize,
        warn_film: f64,
    ) -> Result<Self, String> {
        let rec = target.open("tiltpad")?;
        let magnification = film_magnification(bearing);
        let s = Streamer {
            rec,
            bearing: bearing.clone(),
            runs: runs.iter().map(|r| r.to_string()).collect(),
            magnification,
            every: every.max(1),
            counters: vec![0; runs.len()],
            trails: vec![VecDeque::new(); runs.len()],
            orbits: vec![[VecDeque::new(), VecDeque::new()]; runs.len()],
            eq,
            last_speed: vec![f64::NAN; runs.len()],
            warned: vec![false; runs.len()],
            warn_film,
        };
        s.statics(eq)?;
        s.blueprint()?;
        Ok(s)
    }

    /// A recording of `sim` (its bearing and static equilibrium; film warnings below three times
    /// its stop limit) for runs `runs`, keeping every `every`-th state given to
    /// [`record`](Self::record). The one way `simulate`, the ROS 2 node, the FMU and the
    /// demonstration open a stream.
    pub fn for_simulation(target: &Target, sim: &Simulation, runs: &[&str], every: usize) -> Result<Self, String> {
        let eq = sim.equilibrium();
        Self::new(target, sim.bearing(), [eq.x, eq.y], runs, every, 3.0 * sim.min_film_limit())
    }

    /// Log the current state of `sim` as run `run`; its pressure fields are computed only for
    /// the states that record them.
    pub fn record(&mut self, run: usize, sim: &Simulation) {
        let p = self.wants_pressures(run).then(|| sim.pressure_fields());
        self.log(run, &sim.outputs(), p.as_deref());
    }

    /// Log why `sim` stopped, at its time.
    pub fn stopped(&self, sim: &Simulation, why: &dyn std::fmt::Display) {
        self.event(sim.state().time, "ERROR", &why.to_string());
    }

    /// The factor by which film-sized lengths are drawn larger in the bearing view.
    pub fn magnification(&self) -> f64 {
        self.magnification
    }

    /// Screen coordinates [mm] of a bearing-frame point: load direction (+x) down.
    fn screen(&self, x: f64, y: f64) -> [f32; 2] {
        [(y * 1e3) as f32, (x * 1e3) as f32]
    }

    fn statics(&self, eq: [f64; 2]) -> Result<(), String> {
        let e = |r: Result<(), ::rerun::RecordingStreamError>| r.map_err(|e| format!("rerun: {e}"));
        let m = self.magnification;
        e(self.rec.log_static(
            "bearing/equilibrium",
            &Points2D::new([self.screen(m * eq[0], m * eq[1])])
                .with_radii([0.4])
                .with_colors([Color::from_rgb(0, 0, 0)])
                .with_labels(["static equilibrium"]),
        ))?;
        for (k, run) in self.runs.iter().enumerate() {
            let c = run_colour(run, k);
            let color = Color::from_rgb(c[0], c[1], c[2]);
            for q in ["journal_x", "journal_y", "speed", "force_x", "force_y", "min_film", "max_pressure", "disk_x"] {
                e(self.rec.log_static(
                    format!("timeseries/{q}/{run}"),
                    &SeriesLines::new().with_colors([color]).with_names([run.as_str()]),
                ))?;
            }
            for p in 1..=self.bearing.pads.len() {
                e(self.rec.log_static(
                    format!("timeseries/tilt/{run}/pad_{p}"),
                    &SeriesLines::new().with_colors([color]).with_names([format!("{run} pad {p}")]),
                ))?;
            }
        }
        Ok(())
    }

    fn blueprint(&self) -> Result<(), String> {
        let m = self.magnification;
        let series = |q: &str, title: &str| TimeSeriesView::new(title).with_origin(format!("timeseries/{q}")).into();
        let bp = Blueprint::new(Horizontal::new([
            Vertical::new([
                Spatial2DView::new(format!("bearing (clearance x{m}, load down)")).with_origin("bearing").into(),
                Spatial2DView::new("orbits about the equilibrium [um], load down").with_origin("orbit").into(),
                TextLogView::new("events").with_origin("events").into(),
            ])
            .into(),
            Grid::new([
                series("journal_x", "journal x [um]"),
                series("journal_y", "journal y [um]"),
                series("force_x", "bearing force x [kN]"),
                series("force_y", "bearing force y [kN]"),
                series("tilt", "pad tilts [mdeg]"),
                series("min_film", "minimum film [um]"),
                series("max_pressure", "maximum pressure [MPa]"),
                series("speed", "speed [rpm]"),
                series("disk_x", "disk x [um] (Jeffcott rotor)"),
            ])
            .into(),
            Tabs::new((1..=self.bearing.pads.len()).map(|p| {
                TensorView::new(format!("pressure pad {p}"))
                    .with_origin(format!("pressure/{}/pad_{p}", self.runs[0]))
                    .into()
            }))
            .into(),
        ]));
        bp.send(&self.rec, BlueprintActivation::default()).map_err(|e| format!("rerun blueprint: {e}"))
    }

    /// True when the next [`log`](Self::log) of `run` records pressure fields (compute them only then).
    pub fn wants_pressures(&self, run: usize) -> bool {
        let n = self.counters[run];
        n.is_multiple_of(self.every) && (n / self.every).is_multiple_of(10)
    }

    /// Log an event on the timeline.
    pub fn event(&self, time: f64, level: &str, text: &str) {
        self.rec.set_duration_secs("sim_time", time);
        let _ = self.rec.log("events", &TextLog::new(text).with_level(level));
    }

    /// Log one state of run `run` (decimated); `pressures` as from `Simulation::pressure_fields`
    /// (logged at a tenth of the state rate).
    pub fn log(&mut self, run: usize, o: &Outputs, pressures: Option<&[(usize, usize, Vec<f64>)]>) {
        let n = self.counters[run];
        self.counters[run] += 1;
        let name = self.runs[run].clone();
        // A speed event at every change of 1 % or more since the last one.
        let last = self.last_speed[run];
        if !last.is_finite() {
            self.last_speed[run] = o.speed;
        } else if (o.speed - last).abs() >= 0.01 * last.abs().max(1.0) {
            self.event(o.time, "INFO", &format!("{name}: speed {:.1} rpm", o.speed * 30.0 / std::f64::consts::PI));
            self.last_speed[run] = o.speed;
        }
        if o.min_film < self.warn_film && !self.warned[run] {
            self.event(o.time, "WARN", &format!("{name}: minimum film {:.2} um", o.min_film * 1e6));
            self.warned[run] = true;
        } else if o.min_film >= 1.2 * self.warn_film {
            self.warned[run] = false;
        }
        if !n.is_multiple_of(self.every) {
            return;
        }
        let rec = &self.rec;
        rec.set_duration_secs("sim_time", o.time);
        let scalar = |q: &str, v: f64| {
            let _ = rec.log(format!("timeseries/{q}/{name}"), &Scalars::single(v));
        };
        scalar("journal_x", o.journal[0] * 1e6);
        scalar("journal_y", o.journal[1] * 1e6);
        scalar("speed", o.speed * 30.0 / std::f64::consts::PI);
        scalar("force_x", o.force[0] * 1e-3);
        scalar("force_y", o.force[1] * 1e-3);
        scalar("min_film", o.min_film * 1e6);
        scalar("max_pressure", o.max_pressure * 1e-6);
        for (p, pad) in o.pads.iter().enumerate() {
            let _ =
                rec.log(format!("timeseries/tilt/{name}/pad_{}", p + 1), &Scalars::single(pad.tilt.to_degrees() * 1e3));
        }
        // The bearing view.
        let c = run_colour(&name, run);
        let color = Color::from_rgb(c[0], c[1], c[2]);
        let m = self.magnification;
        let b = &self.bearing;
        let (r, cp, rpiv) = (b.radius, b.clearance, b.pivot_radius());
        let strips: Vec<Vec<[f32; 2]>> = b
            .pads
            .iter()
            .zip(&o.pads)
            .map(|(g, s)| {
                let (pl, pt) = (g.phi_leading(), g.phi_trailing());
                (0..=32)
                    .map(|i| {
                        let phi = pl + (pt - pl) * i as f64 / 32.0;
                        // Film of a centred journal: h = Cp (1 − (m − ξ/Cp) cos φ − Rpiv δ/Cp sin φ).
                        let h0 = cp - (g.preload * cp - s.pivot) * phi.cos() - rpiv * s.tilt * phi.sin();
                        let rr = r + m * h0;
                        let th = g.pivot_angle + phi;
                        self.screen(rr * th.cos(), rr * th.sin())
                    })
                    .collect()
            })
            .collect();
        let _ =
            rec.log(format!("bearing/{name}/pads"), &LineStrips2D::new(strips).with_colors([color]).with_radii([0.15]));
        let centre = (m * o.journal[0], m * o.journal[1]);
        let circle: Vec<[f32; 2]> = (0..=64)
            .map(|i| {
                let a = 2.0 * std::f64::consts::PI * i as f64 / 64.0;
                self.screen(centre.0 + r * a.cos(), centre.1 + r * a.sin())
            })
            .collect();
        let _ = rec.log(
            format!("bearing/{name}/journal"),
            &LineStrips2D::new([circle]).with_colors([color]).with_radii([0.1]).with_labels([name.as_str()]),
        );
        let point = self.screen(centre.0, centre.1);
        let trail = &mut self.trails[run];
        trail.push_back(point);
        if trail.len() > TRAIL {
            trail.pop_front();
        }
        let points: Vec<[f32; 2]> = trail.iter().copied().collect();
        let _ = rec
            .log(format!("bearing/{name}/orbit"), &LineStrips2D::new([points]).with_colors([color]).with_radii([0.08]));
        // Orbits about the equilibrium, in µm (the journal and, for a Jeffcott rotor, the disk).
        let um = |p: [f64; 4]| self.screen((p[0] - self.eq[0]) * 1e3, (p[1] - self.eq[1]) * 1e3);
        let mut parts = vec![("journal", um(o.journal))];
        if let Some(d) = o.disk {
            let _ = rec.log(format!("timeseries/disk_x/{name}"), &Scalars::single(d[0] * 1e6));
            parts.push(("disk", um(d)));
        }
        for (i, (what, point)) in parts.into_iter().enumerate() {
            let orbit = &mut self.orbits[run][i];
            orbit.push_back(point);
            if orbit.len() > TRAIL {
                orbit.pop_front();
            }
            let points: Vec<[f32; 2]> = orbit.iter().copied().collect();
            let width = if i == 0 { 0.02 } else { 0.05 };
            let _ = self.rec.log(
                format!("orbit/{name}/{what}"),
                &LineStrips2D::new([points])
                    .with_colors([color])
                    .with_radii([width])
                    .with_labels([format!("{name} {what}")]),
            );
        }
        if let Some(fields) = pressures
            && (n / self.every).is_multiple_of(10)
        {
            for (p, (rows, cols, v)) in fields.iter().enumerate() {
                let data: Vec<f32> = v.iter().map(|x| (*x * 1e-6) as f32).collect();
                let tensor = ::rerun::datatypes::TensorData::new(
                    vec![*rows as u64, *cols as u64],
                    ::rerun::datatypes::TensorBuffer::F32(data.into()),
                )
                .with_dim_names(["theta", "z"]);
                let _ = rec.log(format!("pressure/{name}/pad_{}", p + 1), &::rerun::Tensor::new(tensor));
            }
        }
    }

    /// Flush everything to the sink (call before exiting).
    pub fn finish(&self) {
        let _ = self.rec.flush_blocking();
    }
}

/// The factor the bearing views magnify clearance-sized lengths by: they are drawn at about 12 %
/// of the journal radius.
fn film_magnification(bearing: &Bearing) -> f64 {
    nice(0.12 * bearing.radius / bearing.clearance)
}

/// 1, 2 or 5 times a power of ten, the largest not above `x`.
fn nice(x: f64) -> f64 {
    let p = 10f64.powf(x.log10().floor());
    [5.0, 2.0, 1.0].into_iter().map(|f| f * p).find(|v| *v <= x).unwrap_or(p)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn targets_and_factors() {
        assert_eq!(Target::parse("spawn").unwrap(), Target::Spawn);
        assert_eq!(Target::parse("connect").unwrap(), Target::Connect(None));
        assert_eq!(Target::parse("save=a.rrd").unwrap(), Target::Save("a.rrd".into()));
        assert!(Target::parse("save=a.txt").is_err());
        assert!(Target::parse("view").unwrap_err().allowed.contains("spawn"));
        assert_eq!(nice(54.4), 50.0);
        assert_eq!(nice(0.3), 0.2);
    }
}
