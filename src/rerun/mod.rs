//! Rerun adapter (cargo feature `rerun`): streams simulations to the Rerun viewer or an .rrd file.
//!
//! [`Streamer`] records one run as it is computed (`tiltpad simulate --rerun`, the ROS 2 node, the
//! FMU); [`comparison`] writes the demonstration's recording of several models side by side.
//! Entities of a [`Streamer`], on the simulated-time timeline `sim_time`, `RUN` the run's name
//! (`nonlinear`, `kc`, `synchronous`, `fmu`, ...):
//!
//! - `orbit_journal/RUN/path`, `orbit_disk/RUN/path` (Jeffcott rotor): the orbits about the static
//!   equilibrium [µm], load direction (+x) down, the last states streamed, with an arrow at the
//!   newest point in the direction of the whirl (`…/whirl`); `orbit_*/axes/...`: frame, ticks,
//!   labels and the direction of rotation, re-logged when the orbit outgrows (or shrinks well
//!   inside) its frame.
//! - `bearing/RUN/pads`, `bearing/RUN/journal`, `bearing/RUN/orbit`: the 2-D bearing view, in mm,
//!   to scale except that every clearance-sized length (film, journal displacement) is magnified
//!   by [`Streamer::magnification`]. `bearing/equilibrium`: the static equilibrium point.
//! - `timeseries/QUANTITY/RUN`, about the static values ([`Statics`]): journal and disk x, y
//!   [µm], the film force x, y [N]; every pad's tilt [µrad] (`timeseries/tilt/RUN/pad_k`, one
//!   colour per pad); as they are: minimum film [µm], maximum pressure [MPa], speed [rpm].
//!   `envelope/QUANTITY/RUN` (and `envelope/tilt/RUN/pad_k`): the same series' envelopes, their
//!   largest and smallest value over each revolution (every state counted, whatever the
//!   decimation), the tab the series grid opens on; the raw series are in its second tab.
//! - `pressure/RUN/pad_k`: the pad's pressure field [MPa] as a tensor (z × θ) with a stated colour
//!   range from 0 ([`Streamer::pressure_range`]), at a tenth of the state rate (nonlinear model
//!   only: the linear models solve no pressures).
//! - `bode/amplitude/STATION/RUN`, `bode/phase/STATION/RUN` (STATION `journal`, `disk`): each
//!   revolution's 1× component of x, as a tracking filter gives it (the window's mean removed):
//!   amplitude [µm, 0-peak] and phase [°] with x = A cos(φ + phase), φ the shaft angle; a run-up's
//!   Bode plot against time, the speed panel beside it.
//! - `plots/bode_amplitude`, `plots/bode_phase`, `plots/polar`: the same revolutions against
//!   speed (amplitude [µm, 0-peak] and phase lag [°], −phase in (−90°, 270°]: a run-up's Bode plot) and
//!   as a polar plot (the phasor A e^{−i lag} [µm], real part right), journal and disk; drawn
//!   again every [`ONE_X_REDRAW`] revolutions and at [`Streamer::finish`]. A stream whose speed
//!   changes when it opens shows them first, beside the plots against time and the polar plot.
//! - `events`: the start, a speed change's start and end and each 1000 rpm it passes, film
//!   warnings (below 3× the stop limit), a raised pressure range, stops.
//! - `summary` (Markdown: the case and its static values) and `static_values` (the same in SI
//!   units as named scalars, for programs reading the recording).
//!
//! A blueprint lays these out: the orbits, the bearing view, the summary and the events on top,
//! the series in a grid, the pressure maps of all pads in a row; side panels collapsed, the time
//! cursor following the newest state (a saved recording opens at its end).

pub mod comparison;

use std::collections::VecDeque;
use std::path::PathBuf;

use ::rerun::blueprint::components::{PanelState, PlayState};
use ::rerun::blueprint::{
    Blueprint, BlueprintActivation, BlueprintPanel, Grid, Horizontal, SelectionPanel, Spatial2DView, Tabs, TensorView,
    TextDocumentView, TextLogView, TimePanel, TimeSeriesView, Vertical,
};
use ::rerun::components::{Radius, Scalar};
use ::rerun::{
    AnyValues, Color, LineStrips2D, Points2D, RecordingStream, RecordingStreamBuilder, Scalars, SeriesLines,
    TextDocument, TextLog,
};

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

fn colour(c: [u8; 3]) -> Color {
    Color::from_rgb(c[0], c[1], c[2])
}

/// The static values a recording's series are drawn about: the static equilibrium of the
/// simulation the stream is opened for.
#[derive(Debug, Clone, PartialEq)]
pub struct Statics {
    /// Journal centre [m].
    pub journal: [f64; 2],
    /// Disk centre [m] of a Jeffcott rotor: where it is when the stream opens (its static
    /// position when the run starts at the equilibrium).
    pub disk: Option<[f64; 2]>,
    /// Film force on the journal [N].
    pub force: [f64; 2],
    /// Pad tilts [rad].
    pub tilts: Vec<f64>,
    /// Minimum film [m] and maximum pressure [Pa] of the bearing.
    pub min_film: f64,
    pub max_pressure: f64,
    /// Spin speed [rad/s] of the equilibrium.
    pub speed: f64,
}

impl Statics {
    /// The static values of `sim` (its static equilibrium and its disk as it stands).
    pub fn of(sim: &Simulation) -> Statics {
        let eq = sim.equilibrium();
        let loads = eq.pads.iter().map(|p| &p.loads);
        Statics {
            journal: [eq.x, eq.y],
            disk: sim.state().disk.map(|d| [d[0], d[1]]),
            force: [loads.clone().map(|l| l.fx).sum(), loads.clone().map(|l| l.fy).sum()],
            tilts: eq.pads.iter().map(|p| p.tilt).collect(),
            min_film: loads.clone().map(|l| l.min_film).fold(f64::INFINITY, f64::min),
            max_pressure: loads.map(|l| l.max_pressure).fold(0.0, f64::max),
            speed: eq.omega,
        }
    }
}

/// The speed as the event log tells it: when it starts changing, each 1000 rpm it passes, and
/// when it is steady again (a run-up is a handful of events, not one per percent).
#[derive(Debug, Clone, Copy)]
struct SpeedWatch {
    /// The last state's speed [rpm] (NaN before the first).
    last: f64,
    /// The speed [rpm] the current change started from.
    from: Option<f64>,
}

/// The speeds [rpm] whose crossing the event log reports.
const SPEED_MARKS: f64 = 1000.0;

impl SpeedWatch {
    /// The event (if any) that a state at `rpm` makes.
    fn next(&mut self, rpm: f64) -> Option<String> {
        let last = std::mem::replace(&mut self.last, rpm);
        if !last.is_finite() {
            return None;
        }
        let changing = (rpm - last).abs() > 1e-9 * last.abs().max(1.0);
        match (changing, self.from) {
            (true, None) => {
                self.from = Some(last);
                Some(format!("speed changing from {last:.1} rpm"))
            }
            (true, Some(_)) => {
                let (a, b) = ((last / SPEED_MARKS).floor(), (rpm / SPEED_MARKS).floor());
                (a != b).then(|| format!("speed passes {:.0} rpm", a.max(b) * SPEED_MARKS))
            }
            (false, Some(from)) => {
                self.from = None;
                Some(format!("speed steady at {rpm:.1} rpm (from {from:.1} rpm)"))
            }
            (false, None) => None,
        }
    }
}

/// Streams states of one or more runs of the same bearing (see the module documentation).
pub struct Streamer {
    rec: RecordingStream,
    bearing: Bearing,
    runs: Vec<String>,
    magnification: f64,
    /// Log every `every`-th state given to [`log`](Self::log) (per run).
    every: usize,
    counters: Vec<usize>,
    trails: Vec<VecDeque<[f32; 2]>>,
    /// Per run: the orbits about the equilibrium [µm] of the journal and the disk (bearing frame).
    orbits: Vec<[VecDeque<[f64; 2]>; 2]>,
    statics: Statics,
    /// Half-widths [µm] of the journal's and the disk's orbit frames (0: not drawn yet).
    frames: [f64; 2],
    /// The upper end [MPa] of the pressure maps' colour range (from 0).
    pressure_range: f64,
    speeds: Vec<SpeedWatch>,
    warned: Vec<bool>,
    warn_film: f64,
    /// Per run: the envelopes' open window.
    windows: Vec<Window>,
    /// Per run and station (journal, disk): each revolution's speed [rpm], 1× amplitude [µm]
    /// and phase lag [°] (see [`phase_lag`]), for the plots against speed and the polar plot.
    one_x_history: Vec<[Vec<[f64; 3]>; 2]>,
    /// The speed changes when the stream opens (a run-up): the plots against speed lead.
    run_up: bool,
}

/// A run's open envelope window: the angle [rad] turned since it opened, the last state's time
/// and the extremes (smallest, largest) of each series in it.
#[derive(Debug, Clone, Default)]
struct Window {
    angle: f64,
    time: f64,
    extremes: std::collections::BTreeMap<String, (f64, f64)>,
    /// The 1× (tracking-filter) sums of the journal's and the disk's x over the window:
    /// Σ x e^{−iφ} (re, im), Σ x, Σ e^{−iφ} (re, im), with φ the shaft angle, and the count.
    one_x: [[f64; 5]; 2],
    count: usize,
}

/// The 1× component of x over a window from its sums (see [`Window`]): the mean removed, x ≈
/// A cos(φ + p); (A, p in degrees).
fn one_x(sums: [f64; 5], n: usize) -> (f64, f64) {
    let n = n as f64;
    let mean = sums[2] / n;
    let (re, im) = (sums[0] - mean * sums[3], sums[1] - mean * sums[4]);
    (2.0 * re.hypot(im) / n, im.atan2(re).to_degrees())
}

/// States kept in each orbit and trail.
const TRAIL: usize = 200;

/// Revolutions between two drawings of the plots against speed.
const ONE_X_REDRAW: usize = 10;

/// The phase lag [°] of x = A cos(φ + p), −p, in (−90°, 270°]: a run-up's lag rises from near
/// 0 through 90° at a critical speed towards 180° without a jump. (Not unwrapped from revolution
/// to revolution: past a lightly damped critical the free whirl beats with 1× and turns the
/// phase through full circles, which unwrapping would pile up into thousands of degrees.)
fn phase_lag(p: f64) -> f64 {
    (90.0 - p).rem_euclid(360.0) - 90.0
}

/// Line widths [UI points], the same whatever the data's size: orbits and trails, the pads and
/// the journal in the bearing view, the axes.
const ORBIT_WIDTH: f32 = 1.5;
const OUTLINE_WIDTH: f32 = 1.5;
const SERIES_WIDTH: f32 = 1.5;

impl Streamer {
    /// Open a recording for the given runs of `bearing` about the static values `statics`;
    /// `every` decimates the states given to [`log`](Self::log); film warnings below
    /// `warn_film` [m]; `time` [s] is when the stream starts.
    pub fn new(
        target: &Target,
        bearing: &Bearing,
        statics: Statics,
        runs: &[&str],
        every: usize,
        warn_film: f64,
        time: f64,
        run_up: bool,
    ) -> Result<Self, String> {
        let rec = target.open("tiltpad")?;
        let magnification = film_magnification(bearing);
        let pressure_range = comparison::nice_ceil((1.2 * statics.max_pressure * 1e-6).max(1e-6));
        let s = Streamer {
            rec,
            bearing: bearing.clone(),
            runs: runs.iter().map(|r| r.to_string()).collect(),
            magnification,
            every: every.max(1),
            counters: vec![0; runs.len()],
            trails: vec![VecDeque::new(); runs.len()],
            orbits: vec![[VecDeque::new(), VecDeque::new()]; runs.len()],
            statics,
            frames: [0.0; 2],
            pressure_range,
            speeds: vec![SpeedWatch { last: f64::NAN, from: None }; runs.len()],
            warned: vec![false; runs.len()],
            warn_film,
            windows: vec![Window { time: f64::NAN, ..Window::default() }; runs.len()],
            one_x_history: vec![[Vec::new(), Vec::new()]; runs.len()],
            run_up,
        };
        s.statics_entities()?;
        s.blueprint()?;
        let st = &s.statics;
        s.event(
            time,
            "INFO",
            &format!(
                "start at {:.1} rpm: static film force ({:.3}, {:.3}) kN, min film {:.2} µm",
                crate::geometry::rad_s_to_rpm(st.speed),
                st.force[0] * 1e-3,
                st.force[1] * 1e-3,
                st.min_film * 1e6
            ),
        );
        Ok(s)
    }

    /// A recording of `sim` (its bearing and static equilibrium; film warnings below three times
    /// its stop limit) for runs `runs`, keeping every `every`-th state given to
    /// [`record`](Self::record). The one way `simulate`, the ROS 2 node, the FMU and the
    /// demonstration open a stream.
    pub fn for_simulation(target: &Target, sim: &Simulation, runs: &[&str], every: usize) -> Result<Self, String> {
        let statics = Statics::of(sim);
        let run_up = !matches!(sim.inputs().speed, crate::dynamics::SpeedProfile::Constant(_));
        Self::new(target, sim.bearing(), statics, runs, every, 3.0 * sim.min_film_limit(), sim.state().time, run_up)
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

    /// The colour range [MPa] of the pressure maps (from 0), as it stands.
    pub fn pressure_range(&self) -> f64 {
        self.pressure_range
    }

    /// Screen coordinates [mm] of a bearing-frame point [m]: load direction (+x) down.
    fn screen(&self, x: f64, y: f64) -> [f32; 2] {
        [(y * 1e3) as f32, (x * 1e3) as f32]
    }

    /// The static entities: the equilibrium point, the static values, the series' styles, the
    /// summary.
    fn statics_entities(&self) -> Result<(), String> {
        let e = |r: Result<(), ::rerun::RecordingStreamError>| r.map_err(|e| format!("rerun: {e}"));
        let (m, st) = (self.magnification, &self.statics);
        e(self.rec.log_static(
            "bearing/equilibrium",
            &Points2D::new([self.screen(m * st.journal[0], m * st.journal[1])])
                .with_radii([Radius::new_ui_points(3.0)])
                .with_colors([Color::from_rgb(150, 150, 150)]),
        ))?;
        // The static values in SI units, for a program reading the recording back.
        let mut values = AnyValues::default()
            .with_component::<Scalar>("journal_x_m", [st.journal[0]])
            .with_component::<Scalar>("journal_y_m", [st.journal[1]])
            .with_component::<Scalar>("force_x_n", [st.force[0]])
            .with_component::<Scalar>("force_y_n", [st.force[1]])
            .with_component::<Scalar>("min_film_m", [st.min_film])
            .with_component::<Scalar>("max_pressure_pa", [st.max_pressure])
            .with_component::<Scalar>("pressure_range_pa", [self.pressure_range * 1e6])
            .with_component::<Scalar>("tilts_rad", st.tilts.clone());
        if let Some(d) = st.disk {
            values = values.with_component::<Scalar>("disk_x_m", [d[0]]).with_component::<Scalar>("disk_y_m", [d[1]]);
        }
        e(self.rec.log_static("static_values", &values))?;
        // A raw series one line; its envelope (below `envelope/`) two, of the same colour and name.
        let style = |path: String, c: Color, name: &str| {
            if let Some(key) = path.strip_prefix("timeseries/")
                && !key.starts_with("speed/")
            {
                let w = SERIES_WIDTH;
                self.rec.log_static(
                    format!("envelope/{key}"),
                    &SeriesLines::new().with_colors([c, c]).with_names([name, name]).with_widths([w, w]),
                )?;
            }
            self.rec
                .log_static(path, &SeriesLines::new().with_colors([c]).with_names([name]).with_widths([SERIES_WIDTH]))
        };
        for (k, run) in self.runs.iter().enumerate() {
            let c = colour(run_colour(run, k));
            let mut quantities =
                vec!["journal_x", "journal_y", "speed", "force_x", "force_y", "min_film", "max_pressure"];
            if st.disk.is_some() {
                quantities.extend(["disk_x", "disk_y"]);
            }
            for q in quantities {
                e(style(format!("timeseries/{q}/{run}"), c, run))?;
            }
            // The pads told apart by colour (one palette for every plot).
            for p in 0..self.bearing.pads.len() {
                let name = if self.runs.len() == 1 { format!("pad {}", p + 1) } else { format!("{run} pad {}", p + 1) };
                e(style(format!("timeseries/tilt/{run}/pad_{}", p + 1), colour(crate::palette::pad_colour(p)), &name))?;
            }
        }
        // The Bode panels: one colour per station (as in the CLI's plots), the run named when there
        // are several.
        for run in &self.runs {
            for (station, c) in [("journal", crate::palette::JOURNAL), ("disk", crate::palette::DISK)] {
                if station == "disk" && st.disk.is_none() {
                    continue;
                }
                let name = if self.runs.len() == 1 { format!("{station} x") } else { format!("{run} {station} x") };
                for q in ["amplitude", "phase"] {
                    e(self.rec.log_static(
                        format!("bode/{q}/{station}/{run}"),
                        &SeriesLines::new()
                            .with_colors([colour(c)])
                            .with_names([name.clone()])
                            .with_widths([SERIES_WIDTH]),
                    ))?;
                }
            }
        }
        e(self.rec.log_static("summary", &TextDocument::from_markdown(self.summary())))
    }

    /// What the recording shows and the static values its series are about (Markdown).
    fn summary(&self) -> String {
        let st = &self.statics;
        let tilts: Vec<String> = st.tilts.iter().map(|t| format!("{:.2}", t.to_degrees() * 1e3)).collect();
        let mut text = format!(
            "**{}**, {} model.\n\n**Static equilibrium** at {:.1} rpm (the series are about it):\n\n\
             | | |\n|---|---|\n\
             | journal x, y | {:.3} µm, {:.3} µm |\n",
            self.bearing.name,
            self.runs.join(", "),
            crate::geometry::rad_s_to_rpm(st.speed),
            st.journal[0] * 1e6,
            st.journal[1] * 1e6,
        );
        if let Some(d) = st.disk {
            text.push_str(&format!("| disk x, y | {:.3} µm, {:.3} µm |\n", d[0] * 1e6, d[1] * 1e6));
        }
        text.push_str(&format!(
            "| film force x, y | {:.4} kN, {:.4} kN |\n\
             | pad tilts | {} mdeg |\n\
             | minimum film | {:.3} µm |\n\
             | maximum pressure | {:.3} MPa |\n\n\
             Displacements [µm], the film force [N] and the pad tilts [µrad] are drawn about these \
             values; the minimum film, the maximum pressure and the speed as they are. Orbits: the \
             last {TRAIL} states streamed, the arrow at the newest point in the direction of the whirl, \
             load (+x) down, the shaft turning from x to y. Bearing view: film ×{}. Pressure maps \
             (θ across from the leading edge on the left, axial z down): colours from 0 to {} MPa (raised, with an event, when a field \
             exceeds it).\n",
            st.force[0] * 1e-3,
            st.force[1] * 1e-3,
            tilts.join(", "),
            st.min_film * 1e6,
            st.max_pressure * 1e-6,
            self.magnification,
            self.pressure_range,
        ));
        text
    }

    fn blueprint(&self) -> Result<(), String> {
        let m = self.magnification;
        let disk = self.statics.disk.is_some();
        let mut top = vec![Spatial2DView::new("journal orbit [µm]").with_origin("orbit_journal").into()];
        if disk {
            top.push(Spatial2DView::new("disk orbit [µm]").with_origin("orbit_disk").into());
        }
        top.push(Spatial2DView::new(format!("bearing: film ×{m}, load down")).with_origin("bearing").into());
        // The 1× response three ways: against time (as it comes), against speed (a run-up's Bode
        // plot) and as a polar plot; a run-up opens on the plots against speed.
        let against_time = Vertical::new([
            TimeSeriesView::new("1× amplitude of x [µm, 0-peak]").with_origin("bode/amplitude").into(),
            TimeSeriesView::new("1× phase of x [°], x = A cos(φ + phase)").with_origin("bode/phase").into(),
        ])
        .with_name("1× against time");
        let against_speed = Vertical::new([
            Spatial2DView::new("1× amplitude of x against speed").with_origin("plots/bode_amplitude").into(),
            Spatial2DView::new("1× phase lag of x against speed").with_origin("plots/bode_phase").into(),
        ])
        .with_name("1× against speed");
        let polar = Spatial2DView::new("1× of x, polar [µm]").with_origin("plots/polar").into();
        let tabs = if self.run_up {
            vec![against_speed.into(), against_time.into(), polar]
        } else {
            vec![against_time.into(), polar, against_speed.into()]
        };
        top.push(Tabs::new(tabs).into());
        top.push(
            Vertical::new([
                TextDocumentView::new("summary").with_origin("summary").into(),
                TextLogView::new("events").with_origin("events").into(),
            ])
            .with_row_shares([1.6, 1.0])
            .into(),
        );
        // The series in two tabs: their envelopes (open) and the raw series; the speed as it is in both.
        let grid = |prefix: &str| {
            let series = |q: &str, title: &str| {
                let origin = if q == "speed" { "timeseries" } else { prefix };
                TimeSeriesView::new(title).with_origin(format!("{origin}/{q}")).into()
            };
            let mut panels = vec![series("journal_x", "journal x [µm]"), series("journal_y", "journal y [µm]")];
            if disk {
                panels.push(series("disk_x", "disk x [µm]"));
                panels.push(series("disk_y", "disk y [µm]"));
            }
            panels.extend([
                series("force_x", "film force x [N]"),
                series("force_y", "film force y [N]"),
                series("tilt", "pad tilts [µrad]"),
                series("min_film", "minimum film [µm]"),
                series("max_pressure", "maximum pressure [MPa]"),
                series("speed", "speed [rpm]"),
            ]);
            Grid::new(panels).with_grid_columns(if disk { 5 } else { 4 })
        };
        let series = Tabs::new([
            grid("envelope").with_name("max/min per revolution").into(),
            grid("timeseries").with_name("raw series").into(),
        ]);
        let pressure = Horizontal::new((1..=self.bearing.pads.len()).map(|p| {
            TensorView::new(format!("pad {p} pressure, colours 0–{} MPa", self.pressure_range))
                .with_origin(format!("pressure/{}/pad_{p}", self.runs[0]))
                .into()
        }));
        let bp = Blueprint::new(
            Vertical::new([Horizontal::new(top).into(), series.into(), pressure.into()])
                .with_row_shares([1.2, 1.2, 0.55]),
        )
        .with_blueprint_panel(BlueprintPanel::from_state(PanelState::Collapsed))
        .with_selection_panel(SelectionPanel::from_state(PanelState::Collapsed))
        .with_time_panel(
            TimePanel::new()
                .with_state(PanelState::Collapsed)
                .with_timeline("sim_time")
                .with_play_state(PlayState::Following),
        );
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
        // Events: every state is watched, whatever the decimation.
        if let Some(text) = self.speeds[run].next(crate::geometry::rad_s_to_rpm(o.speed)) {
            self.event(o.time, "INFO", &format!("{name}: {text}"));
        }
        if o.min_film < self.warn_film && !self.warned[run] {
            self.event(o.time, "WARN", &format!("{name}: minimum film {:.2} µm", o.min_film * 1e6));
            self.warned[run] = true;
        } else if o.min_film >= 1.2 * self.warn_film {
            self.warned[run] = false;
        }
        let st = &self.statics;
        // Every state's values (below `timeseries/` and `envelope/`): the envelopes see them all.
        let journal = [(o.journal[0] - st.journal[0]) * 1e6, (o.journal[1] - st.journal[1]) * 1e6];
        let mut values = vec![
            (format!("journal_x/{name}"), journal[0]),
            (format!("journal_y/{name}"), journal[1]),
            (format!("force_x/{name}"), o.force[0] - st.force[0]),
            (format!("force_y/{name}"), o.force[1] - st.force[1]),
            (format!("min_film/{name}"), o.min_film * 1e6),
            (format!("max_pressure/{name}"), o.max_pressure * 1e-6),
        ];
        for (p, (pad, s)) in o.pads.iter().zip(&st.tilts).enumerate() {
            values.push((format!("tilt/{name}/pad_{}", p + 1), (pad.tilt - s) * 1e6));
        }
        let disk = if let (Some(d), Some(e)) = (o.disk, st.disk) {
            let d = [(d[0] - e[0]) * 1e6, (d[1] - e[1]) * 1e6];
            values.push((format!("disk_x/{name}"), d[0]));
            values.push((format!("disk_y/{name}"), d[1]));
            Some(d)
        } else {
            None
        };
        self.envelopes(run, o, &values);
        if !n.is_multiple_of(self.every) {
            return;
        }
        let rec = &self.rec;
        rec.set_duration_secs("sim_time", o.time);
        for (key, v) in &values {
            let _ = rec.log(format!("timeseries/{key}"), &Scalars::single(*v));
        }
        let _ = rec.log(format!("timeseries/speed/{name}"), &Scalars::single(crate::geometry::rad_s_to_rpm(o.speed)));
        let mut stations = vec![("orbit_journal", journal)];
        if let Some(d) = disk {
            stations.push(("orbit_disk", d));
        }
        self.bearing_view(run, &name, o);
        self.orbit_views(run, &name, &stations);
        if let Some(fields) = pressures
            && (n / self.every).is_multiple_of(10)
        {
            self.pressure_maps(o.time, &name, fields);
        }
    }

    /// The envelopes of run `run`: every state's `values` (paths below `envelope/`) widen the
    /// open window's extremes; a window closes after one revolution (the angle the speed turns
    /// through), when its largest and smallest values are logged at the state's time.
    fn envelopes(&mut self, run: usize, o: &Outputs, values: &[(String, f64)]) {
        let w = &mut self.windows[run];
        if w.time.is_finite() {
            w.angle += o.speed.abs() * (o.time - w.time).max(0.0);
        }
        w.time = o.time;
        for (key, v) in values {
            let e = w.extremes.entry(key.clone()).or_insert((f64::INFINITY, f64::NEG_INFINITY));
            *e = (e.0.min(*v), e.1.max(*v));
        }
        let (c, s) = (o.angle.cos(), -o.angle.sin());
        let stations = [Some(o.journal[0]), o.disk.map(|d| d[0])];
        for (sums, x) in w.one_x.iter_mut().zip(stations) {
            if let Some(x) = x {
                for (a, v) in sums.iter_mut().zip([x * c, x * s, x, c, s]) {
                    *a += v;
                }
            }
        }
        w.count += 1;
        if w.angle < 2.0 * std::f64::consts::PI {
            return;
        }
        w.angle %= 2.0 * std::f64::consts::PI;
        self.rec.set_duration_secs("sim_time", o.time);
        for (key, (lo, hi)) in std::mem::take(&mut w.extremes) {
            let _ = self.rec.log(format!("envelope/{key}"), &Scalars::new([hi, lo]));
        }
        // The run-up's Bode plot, as a tracking filter reads it: each revolution's 1× amplitude
        // [µm, 0-peak] and phase [°] of x, logged with the speed (the speed panel beside them).
        let name = &self.runs[run];
        for (k, station) in ["journal", "disk"].into_iter().enumerate() {
            if k == 1 && o.disk.is_none() {
                continue;
            }
            let (a, p) = one_x(std::mem::take(&mut w.one_x[k]), w.count);
            let _ = self.rec.log(format!("bode/amplitude/{station}/{name}"), &Scalars::single(a * 1e6));
            let _ = self.rec.log(format!("bode/phase/{station}/{name}"), &Scalars::single(p));
            let history = &mut self.one_x_history[run][k];
            history.push([crate::geometry::rad_s_to_rpm(o.speed), a * 1e6, phase_lag(p)]);
        }
        w.count = 0;
        // The plots against speed grow with the run: drawn again every few revolutions (each
        // drawing replaces the last) and at the end (`finish`).
        if self.one_x_history[run][0].len().is_multiple_of(ONE_X_REDRAW) {
            self.one_x_plots();
        }
    }

    /// The 1× plots against speed (amplitude, phase lag) and the polar plot of every run and
    /// station from the revolutions so far.
    fn one_x_plots(&self) {
        let mut amplitude = Vec::new();
        let mut phase = Vec::new();
        let mut polar = Vec::new();
        for (run, stations) in self.one_x_history.iter().enumerate() {
            for (k, history) in stations.iter().enumerate() {
                if history.is_empty() {
                    continue;
                }
                let station = ["journal", "disk"][k];
                let label =
                    if self.runs.len() > 1 { format!("{station}, {}", self.runs[run]) } else { station.to_string() };
                let c = [crate::palette::JOURNAL, crate::palette::DISK][k];
                amplitude.push((label.clone(), c, history.iter().map(|h| [h[0], h[1]]).collect()));
                phase.push((label.clone(), c, history.iter().map(|h| [h[0], h[2]]).collect()));
                // x = A cos(φ − lag) = Re(A e^{−i lag} e^{iφ}): the phasor A e^{−i lag}, real
                // part right, imaginary part up, as a polar (Nyquist) plot is read.
                polar.push((
                    label,
                    c,
                    history.iter().map(|h| [h[1] * h[2].to_radians().cos(), -h[1] * h[2].to_radians().sin()]).collect(),
                ));
            }
        }
        let plot = |title: &str, x: &str, y: &str, series, equal_axes| comparison::Plot {
            title: title.into(),
            x_label: x.into(),
            y_label: y.into(),
            series,
            width: 100.0,
            equal_axes,
        };
        let plots = [
            ("bode_amplitude", plot("1× amplitude", "speed [rpm]", "µm, 0-peak", amplitude, false)),
            ("bode_phase", plot("1× phase lag", "speed [rpm]", "lag [°]", phase, false)),
            ("polar", plot("1× polar", "re [µm]", "im [µm]", polar, true)),
        ];
        for (name, p) in &plots {
            let _ = comparison::draw_plot(&self.rec, &format!("plots/{name}"), p);
        }
    }

    /// The bearing view: pads at their tilts, the journal and its trail, the film magnified.
    fn bearing_view(&mut self, run: usize, name: &str, o: &Outputs) {
        let c = colour(run_colour(name, run));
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
        let width = Radius::new_ui_points(OUTLINE_WIDTH);
        let _ = self
            .rec
            .log(format!("bearing/{name}/pads"), &LineStrips2D::new(strips).with_colors([c]).with_radii([width]));
        let centre = (m * o.journal[0], m * o.journal[1]);
        let circle: Vec<[f32; 2]> = (0..=96)
            .map(|i| {
                let a = 2.0 * std::f64::consts::PI * i as f64 / 96.0;
                self.screen(centre.0 + r * a.cos(), centre.1 + r * a.sin())
            })
            .collect();
        let _ = self
            .rec
            .log(format!("bearing/{name}/journal"), &LineStrips2D::new([circle]).with_colors([c]).with_radii([width]));
        let point = self.screen(centre.0, centre.1);
        let trail = &mut self.trails[run];
        trail.push_back(point);
        if trail.len() > TRAIL {
            trail.pop_front();
        }
        let points: Vec<[f32; 2]> = trail.iter().copied().collect();
        let _ = self.rec.log(
            format!("bearing/{name}/orbit"),
            &LineStrips2D::new([points]).with_colors([c]).with_radii([Radius::new_ui_points(1.0)]),
        );
    }

    /// The orbits about the equilibrium [µm], load down, in frames with axes that grow (by 1-2-5
    /// steps, re-logged at the time they grow) when an orbit outgrows them.
    fn orbit_views(&mut self, run: usize, name: &str, stations: &[(&str, [f64; 2])]) {
        let c = colour(run_colour(name, run));
        for (i, (view, p)) in stations.iter().enumerate() {
            let orbit = &mut self.orbits[run][i];
            orbit.push_back(*p);
            if orbit.len() > TRAIL {
                orbit.pop_front();
            }
            let extent = orbit.iter().fold(0.0f64, |a, q| a.max(q[0].abs()).max(q[1].abs()));
            // Grow the frame when the orbit leaves it, shrink it when the orbit is far inside.
            let r = comparison::nice_ceil(1.1 * extent.max(1e-3));
            if r > self.frames[i] || r < 0.4 * self.frames[i] {
                self.frames[i] = r;
                let t = comparison::ticks(-r, r, 4.0);
                let frame = comparison::OrbitFrame { lo: t[0], hi: t[t.len() - 1] };
                let _ = frame.axes(&self.rec, view, &t, false);
            }
            // Screen = (y, x): load (+x) down.
            let pts: Vec<[f32; 2]> = self.orbits[run][i].iter().map(|q| [q[1] as f32, q[0] as f32]).collect();
            let _ = self.rec.log(
                format!("{view}/{name}/path"),
                &LineStrips2D::new([pts.clone()])
                    .with_colors([c])
                    .with_radii([Radius::new_ui_points(ORBIT_WIDTH / 2.0)]),
            );
            if let Some(arrow) = comparison::whirl_arrow(&pts, 0.2 * self.frames[i] as f32) {
                let _ = self.rec.log(
                    format!("{view}/{name}/whirl"),
                    &arrow.with_colors([c]).with_radii([Radius::new_ui_points(ORBIT_WIDTH)]),
                );
            }
        }
    }

    /// The pads' pressure fields [MPa] as tensors (θ × z) with the stated colour range.
    fn pressure_maps(&mut self, time: f64, name: &str, fields: &[(usize, usize, Vec<f64>)]) {
        let peak = fields.iter().flat_map(|f| f.2.iter()).fold(0.0f64, |a, v| a.max(*v)) * 1e-6;
        if peak > self.pressure_range {
            self.pressure_range = comparison::nice_ceil(1.2 * peak);
            self.event(time, "INFO", &format!("pressure maps: colour range raised to 0–{} MPa", self.pressure_range));
            self.rec.set_duration_secs("sim_time", time);
        }
        for (p, (rows, cols, v)) in fields.iter().enumerate() {
            // Transposed, z × θ: the pad is wide in its map as on the bearing, the leading edge
            // on the left (the journal turns left to right).
            let data: Vec<f32> = (0..rows * cols).map(|k| (v[(k % rows) * cols + k / rows] * 1e-6) as f32).collect();
            let tensor = ::rerun::datatypes::TensorData::new(
                vec![*cols as u64, *rows as u64],
                ::rerun::datatypes::TensorBuffer::F32(data.into()),
            )
            .with_dim_names(["z", "theta"]);
            let _ = self.rec.log(
                format!("pressure/{name}/pad_{}", p + 1),
                &::rerun::Tensor::new(tensor).with_value_range([0.0, self.pressure_range]),
            );
        }
    }

    /// Draw the plots against speed with every revolution so far and flush everything to the
    /// sink (call before exiting).
    pub fn finish(&self) {
        self.one_x_plots();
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

    /// A run-up from 3000 to 5500 rpm and a hold: four events, not one per step.
    #[test]
    fn the_speed_is_told_when_something_happens() {
        let mut w = SpeedWatch { last: f64::NAN, from: None };
        let speeds = (0..=250).map(|k| 3000.0 + 10.0 * k as f64).chain([5500.0; 20]);
        let events: Vec<String> = speeds.filter_map(|rpm| w.next(rpm)).collect();
        assert_eq!(
            events,
            [
                "speed changing from 3000.0 rpm",
                "speed passes 4000 rpm",
                "speed passes 5000 rpm",
                "speed steady at 5500.0 rpm (from 3000.0 rpm)"
            ]
        );
    }
}
