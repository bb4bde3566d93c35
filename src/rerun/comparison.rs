//! A recording that compares bearing models on one case (the demonstration's): the same
//! excitation run with the nonlinear, KC and synchronous models, laid out so that what the models
//! disagree on is what the eye meets first.
//!
//! Entities (timeline `sim_time`; `RUN` is a model's short name):
//!
//! - `orbit_disk/RUN`, `orbit_journal/RUN`: the orbits about the static equilibrium [µm], each
//!   station in its own view and scale, load direction (+x) down, with an arrow at the newest
//!   point in the direction of the whirl; `…/axes` and `…/legend` (static, drawn when the runs
//!   are done: the views frame them).
//! - `bearing/RUN/...`: the pads, journal and journal trail, the film magnified by one factor and
//!   the motion about the equilibrium by another, both in the view's title; the first run's pads
//!   drawn solid, the others as thin outlines.
//! - `envelope/QUANTITY/RANK_RUN` (`1_nonlinear`, `2_synchronous`, `3_KC`: drawn in that order, KC
//!   on top): the series' envelopes, the largest and the smallest value per window (the longer of
//!   a whirl period and a revolution), two lines per model; the tab the series grid opens on.
//!   `series/QUANTITY/RANK_RUN`: the raw series, every state, in the grid's second tab. Both:
//!   displacements about the equilibrium [µm], the whirl amplitude (log10
//!   of the largest radius per whirl period, so exponential growth and decay are straight lines),
//!   and, for the models that compute them, pad tilts about their static values [µrad] (one
//!   series per pad, `series/tilt_RUN/RANK_pad_k`, ranked by the band it draws, widest first), the minimum film about its static value [nm] and
//!   the maximum pressure [MPa]. `…/QUANTITY/0_scale`: an invisible series at the view's frame
//!   (the data's range widened to the view's tick step, so that at least two ticks are labelled).
//! - `whirl_note`: a Markdown note under the whirl panel (the measured log decrement), if given.
//! - `plots/NAME`: static x–y plots with axes and grid lines (the demonstration's: the Campbell
//!   diagram, log decrement against cross-coupling, kxx and bxx against the whirl frequency),
//!   in a grid at the bottom right.
//! - `summary`: a Markdown text document with the case and its numbers.
//!
//! The blueprint opens following the end of the recording (the state when the runs are done),
//! side panels collapsed.

use std::collections::{BTreeMap, VecDeque};

use ::rerun::blueprint::components::{PanelState, PlayState};
use ::rerun::blueprint::{
    Blueprint, BlueprintActivation, BlueprintPanel, ContainerLike, Grid, Horizontal, SelectionPanel, Spatial2DView,
    Tabs, TextDocumentView, TimePanel, TimeSeriesView, Vertical,
};
use ::rerun::components::Radius;
use ::rerun::{Arrows2D, Color, LineStrips2D, Points2D, RecordingStream, Scalars, SeriesLines, TextDocument};

use super::Target;
use crate::dynamics::{ModelKind, Outputs};
use crate::equilibrium::Equilibrium;
use crate::geometry::Bearing;
use crate::palette;

/// One model's run in the comparison.
#[derive(Debug, Clone)]
pub struct Run {
    pub kind: ModelKind,
    /// Its pads are states (nonlinear, KC): tilts and the film follow the motion.
    pub has_pad_states: bool,
    /// It solves pressures (nonlinear only).
    pub has_pressures: bool,
}

impl Run {
    pub fn of(kind: ModelKind) -> Run {
        Run { kind, has_pad_states: kind != ModelKind::Synchronous, has_pressures: kind == ModelKind::Nonlinear }
    }
    fn name(&self) -> &'static str {
        palette::model_name(self.kind)
    }
    fn colour(&self) -> Color {
        let c = palette::model_colour(self.kind);
        Color::from_rgb(c[0], c[1], c[2])
    }
    /// Line widths [UI points]: the nonlinear model's traces wider and drawn first, so that
    /// where a linear model agrees with it, it shows as a halo around that model's line.
    fn width(&self) -> f32 {
        if self.kind == ModelKind::Nonlinear { 3.5 } else { 1.5 }
    }
    /// Its place in the drawing order: nonlinear at the bottom, then synchronous, KC on top (KC
    /// agrees with the nonlinear model, and must show as a line inside its halo).
    fn rank(&self) -> u8 {
        match self.kind {
            ModelKind::Nonlinear => 1,
            ModelKind::Synchronous => 2,
            ModelKind::Kc => 3,
            ModelKind::Tabulated => 4,
        }
    }
    /// Its series' entity name: the time series views draw their series in the order of their
    /// paths, the last on top, so the rank comes first (`1_nonlinear`, `2_synchronous`, `3_KC`).
    fn path(&self) -> String {
        format!("{}_{}", self.rank(), self.name())
    }
    /// The draw order of its lines in the 2-D views (the higher on top).
    fn draw_order(&self) -> f32 {
        10.0 + self.rank() as f32
    }
}

/// A static x–y plot: named series of points in data units.
pub struct Plot {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    /// (name, RGB, points); a name starting with `_` gets no legend entry.
    pub series: Vec<(String, [u8; 3], Vec<[f64; 2]>)>,
    /// The frame's width, its height 60 (100: a plot in a grid cell; wider for a plot across a
    /// column).
    pub width: f64,
    /// One scale on both axes, symmetric about 0 (a polar plot: the frame is square whatever
    /// `width` says).
    pub equal_axes: bool,
}

/// How the comparison's views are scaled and how long the trails are.
#[derive(Debug, Clone, Copy)]
pub struct Scales {
    /// The journal's expected largest excursion from the equilibrium [m]: sets the bearing view's
    /// motion magnification.
    pub journal_excursion: f64,
    /// One whirl period [s]: the amplitude series takes the largest radius over each.
    pub period: f64,
    /// Points kept in each orbit and trail.
    pub trail: usize,
}

/// A comparison recording (see the module documentation).
pub struct Comparison {
    rec: RecordingStream,
    bearing: Bearing,
    runs: Vec<Run>,
    eq_journal: [f64; 2],
    eq_disk: Option<[f64; 2]>,
    static_tilts: Vec<f64>,
    static_pivots: Vec<f64>,
    static_min_film: f64,
    film_factor: f64,
    motion_factor: f64,
    scales: Scales,
    /// Per run: the orbits [µm] of the journal and the disk, the bearing view's trail.
    orbits: Vec<[VecDeque<[f64; 2]>; 2]>,
    trails: Vec<VecDeque<[f32; 2]>>,
    /// Largest |displacement| [µm] of journal and disk over all runs (for the axes).
    extent: [f64; 2],
    /// Per run: the window start and the largest radius in it.
    envelope: Vec<(f64, f64)>,
    counters: Vec<usize>,
    /// Per run and pad: the pad's tilt series, below `series/` and `envelope/` (see
    /// [`Comparison::write`]).
    tilt_paths: Vec<Vec<String>>,
    /// Per series (its path below `envelope/`): the open window's start and its extremes.
    bands: BTreeMap<String, Band>,
    /// Per view (its quantity): the range of the values it draws; the runs' first and last time.
    ranges: BTreeMap<String, (f64, f64)>,
    times: (f64, f64),
}

/// An envelope's open window: its start [s] and the smallest and largest value in it.
#[derive(Debug, Clone, Copy)]
struct Band {
    start: f64,
    lo: f64,
    hi: f64,
}

impl Band {
    /// Add `v` at `t`; the window's (largest, smallest) when it is `window` long.
    fn add(&mut self, t: f64, v: f64, window: f64) -> Option<[f64; 2]> {
        if self.start.is_nan() {
            self.start = t;
        }
        self.lo = self.lo.min(v);
        self.hi = self.hi.max(v);
        if t < self.start + window * (1.0 - 1e-9) {
            return None;
        }
        let done = [self.hi, self.lo];
        *self = Band { start: t, lo: f64::INFINITY, hi: f64::NEG_INFINITY };
        Some(done)
    }
}

impl Default for Band {
    fn default() -> Self {
        Band { start: f64::NAN, lo: f64::INFINITY, hi: f64::NEG_INFINITY }
    }
}

/// A view's frame for data in [lo, hi]: widened to multiples of the power of ten below the
/// range (of the next one when that would make more than five ticks), so that a view ticking at
/// powers of ten labels at least two ticks (±7 µm is framed at ±10 µm, not left with one tick
/// "0"; 5.17–5.24 MPa at 5.1–5.3).
pub(super) fn frame(lo: f64, hi: f64) -> (f64, f64) {
    let span = (hi - lo).max(1e-9 * hi.abs().max(lo.abs())).max(1e-30);
    let mut p = 10f64.powf(span.log10().floor());
    // More than five ticks at p: the view labels the next power of ten.
    if span / p > 5.0 {
        p *= 10.0;
    }
    ((lo / p).floor() * p, (hi / p).ceil() * p)
}

fn err(e: ::rerun::RecordingStreamError) -> String {
    format!("rerun: {e}")
}

impl Comparison {
    /// Write a whole comparison: `runs` (each model's states in time order) of `bearing` about
    /// the static equilibrium `eq` (journal) and `eq_disk` (a Jeffcott rotor's disk), the static
    /// `plots` and the `summary` (Markdown). The summary, plots and axes go first and the runs'
    /// states interleaved in time, so that a viewer still loading the file shows every model
    /// up to the same time.
    pub fn write(
        target: &Target,
        title: &str,
        bearing: &Bearing,
        eq: &Equilibrium,
        eq_disk: Option<[f64; 2]>,
        scales: Scales,
        runs: &[(Run, Vec<Outputs>)],
        plots: &[(&str, Plot)],
        summary: &str,
        whirl_note: &str,
    ) -> Result<(), String> {
        let kinds: Vec<Run> = runs.iter().map(|r| r.0.clone()).collect();
        // Each model's pad tilt series named so that the views draw the widest band first and the
        // narrowest on top (they draw in the order of the paths): every pad shows.
        let tilt_paths = runs
            .iter()
            .map(|(run, states)| {
                let n = bearing.pads.len();
                let range = |k: usize| {
                    let t = states.iter().filter_map(|o| o.pads.get(k).map(|p| p.tilt));
                    t.clone().fold(f64::NEG_INFINITY, f64::max) - t.fold(f64::INFINITY, f64::min)
                };
                let mut order: Vec<usize> = (0..n).collect();
                order.sort_by(|&a, &b| range(b).total_cmp(&range(a)));
                let mut paths = vec![String::new(); n];
                for (place, k) in order.into_iter().enumerate() {
                    paths[k] = format!("tilt_{}/{}_pad_{}", run.name(), place + 1, k + 1);
                }
                paths
            })
            .collect();
        let views: Vec<(String, String)> = plots.iter().map(|(n, p)| (n.to_string(), p.title.clone())).collect();
        let mut c =
            Self::new(target, title, bearing, eq, eq_disk, &kinds, scales, tilt_paths, &views, !whirl_note.is_empty())?;
        if !whirl_note.is_empty() {
            c.rec.log_static("whirl_note", &TextDocument::from_markdown(whirl_note)).map_err(err)?;
        }
        for (_, states) in runs {
            for o in states {
                let j = [(o.journal[0] - eq.x) * 1e6, (o.journal[1] - eq.y) * 1e6];
                c.extent[0] = c.extent[0].max(j[0].abs()).max(j[1].abs());
                if let (Some(d), Some(e)) = (o.disk, eq_disk) {
                    c.extent[1] = c.extent[1].max(((d[0] - e[0]) * 1e6).abs()).max(((d[1] - e[1]) * 1e6).abs());
                }
            }
        }
        // The views' frames before the states, so that a viewer still loading the file has them.
        for (k, (_, states)) in runs.iter().enumerate() {
            for o in states {
                c.times = (c.times.0.min(o.time), c.times.1.max(o.time));
                for (q, _, v) in c.values(k, o).0 {
                    let range = c.ranges.entry(q).or_insert((f64::INFINITY, f64::NEG_INFINITY));
                    *range = (range.0.min(v), range.1.max(v));
                }
            }
        }
        c.frames()?;
        c.summary(summary)?;
        for (name, plot) in plots {
            c.plot(name, plot)?;
        }
        c.axes()?;
        let mut next = vec![0usize; runs.len()];
        loop {
            let pick = (0..runs.len())
                .filter(|&k| next[k] < runs[k].1.len())
                .min_by(|&a, &b| runs[a].1[next[a]].time.total_cmp(&runs[b].1[next[b]].time));
            let Some(k) = pick else { break };
            c.record(k, &runs[k].1[next[k]]);
            next[k] += 1;
        }
        let _ = c.rec.flush_blocking();
        Ok(())
    }

    fn new(
        target: &Target,
        title: &str,
        bearing: &Bearing,
        eq: &Equilibrium,
        eq_disk: Option<[f64; 2]>,
        runs: &[Run],
        scales: Scales,
        tilt_paths: Vec<Vec<String>>,
        plots: &[(String, String)],
        whirl_note: bool,
    ) -> Result<Self, String> {
        let rec = target.open("tiltpad-demonstration")?;
        let (_, pads) = eq.motion();
        let film_factor = super::film_magnification(bearing);
        // The journal's excursion drawn at about the (magnified) clearance.
        let motion_factor = super::nice((0.9 * bearing.clearance / scales.journal_excursion.max(1e-12)).max(1.0));
        let c = Comparison {
            rec,
            bearing: bearing.clone(),
            runs: runs.to_vec(),
            eq_journal: [eq.x, eq.y],
            eq_disk,
            static_tilts: pads.iter().map(|p| p.tilt).collect(),
            static_pivots: pads.iter().map(|p| p.pivot).collect(),
            static_min_film: eq.pads.iter().map(|p| p.loads.min_film).fold(f64::INFINITY, f64::min),
            film_factor,
            motion_factor,
            scales,
            orbits: vec![[VecDeque::new(), VecDeque::new()]; runs.len()],
            trails: vec![VecDeque::new(); runs.len()],
            extent: [0.0, 0.0],
            envelope: vec![(f64::NAN, 0.0); runs.len()],
            counters: vec![0; runs.len()],
            tilt_paths,
            bands: BTreeMap::new(),
            ranges: BTreeMap::new(),
            times: (f64::INFINITY, f64::NEG_INFINITY),
        };
        c.styles()?;
        c.blueprint(title, plots, whirl_note)?;
        Ok(c)
    }

    /// The factors by which the bearing view magnifies the film and the motion about the
    /// equilibrium.
    fn magnifications(&self) -> (f64, f64) {
        (self.film_factor, self.motion_factor)
    }

    /// Series styles: one colour per model, one per pad in the tilt panels; only the series a
    /// model computes. A raw series one line; its envelope two (largest and smallest per window)
    /// of the same colour and name.
    fn styles(&self) -> Result<(), String> {
        let style = |key: &str, colour: Color, name: &str, width: f32| {
            self.rec
                .log_static(
                    format!("series/{key}"),
                    &SeriesLines::new().with_colors([colour]).with_names([name]).with_widths([width]),
                )
                .and_then(|_| {
                    self.rec.log_static(
                        format!("envelope/{key}"),
                        &SeriesLines::new()
                            .with_colors([colour, colour])
                            .with_names([name, name])
                            .with_widths([width, width]),
                    )
                })
        };
        for (r, run) in self.runs.iter().enumerate() {
            let (name, colour, width) = (run.name(), run.colour(), run.width());
            let mut quantities = vec!["journal_x", "journal_y", "amplitude"];
            if self.eq_disk.is_some() {
                quantities.extend(["disk_x", "disk_y"]);
            }
            if run.has_pad_states {
                quantities.push("min_film");
            }
            if run.has_pressures {
                quantities.push("max_pressure");
            }
            for q in quantities {
                style(&format!("{q}/{}", run.path()), colour, name, width).map_err(err)?;
            }
            if run.has_pad_states {
                for k in 0..self.bearing.pads.len() {
                    let c = palette::pad_colour(k);
                    let label = format!("pad {}", k + 1);
                    style(&self.tilt_paths[r][k], Color::from_rgb(c[0], c[1], c[2]), &label, 1.5).map_err(err)?;
                }
            }
        }
        Ok(())
    }

    /// The views' frames: an invisible series from the first to the last time at the ends of
    /// [`frame`] of the values each view draws (the time series views fit their data).
    fn frames(&self) -> Result<(), String> {
        let clear = Color::from_unmultiplied_rgba(0, 0, 0, 0);
        let (t0, t1) = self.times;
        if !(t1 > t0) {
            return Ok(());
        }
        for (q, &(lo, hi)) in &self.ranges {
            if !(hi >= lo) {
                continue;
            }
            let (a, b) = frame(lo, hi);
            for prefix in ["series", "envelope"] {
                let path = format!("{prefix}/{q}/0_scale");
                self.rec
                    .log_static(
                        path.clone(),
                        &SeriesLines::new().with_colors([clear]).with_names([""]).with_widths([0.1]),
                    )
                    .map_err(err)?;
                for (t, v) in [(t0, b), (t1, a)] {
                    self.rec.set_duration_secs("sim_time", t);
                    self.rec.log(path.clone(), &Scalars::single(v)).map_err(err)?;
                }
            }
        }
        Ok(())
    }

    /// The layout; `plots`: the static plots' names and titles, in a grid of two columns at the
    /// bottom right; the series in two tabs, their envelopes (open) and the raw series; the
    /// whirl note (if any) under the whirl panel.
    fn blueprint(&self, title: &str, plots: &[(String, String)], whirl_note: bool) -> Result<(), String> {
        let (mf, mm) = self.magnifications();
        // Short titles (a view is a fifth of a screen wide); displacements, tilts and the film
        // are about their static values (the summary says so).
        let grid = |prefix: &str, what: &str| {
            let series = |q: &str, title: &str| {
                let origin = if q == "amplitude" { "series".to_string() } else { prefix.to_string() };
                TimeSeriesView::new(format!("{title}{what}")).with_origin(format!("{origin}/{q}")).into()
            };
            let mut panels = Vec::new();
            if self.eq_disk.is_some() {
                panels.push(series("disk_x", "disk x [µm]"));
                panels.push(series("disk_y", "disk y [µm]"));
            }
            panels.push(series("journal_x", "journal x [µm]"));
            if self.eq_disk.is_none() {
                panels.push(series("journal_y", "journal y [µm]"));
            }
            let whirl = TimeSeriesView::new("whirl [log10 µm]").with_origin("series/amplitude").into();
            panels.push(if whirl_note {
                Vertical::new([whirl, TextDocumentView::new("measured log decrement").with_origin("whirl_note").into()])
                    .with_row_shares([0.9, 1.3])
                    .into()
            } else {
                whirl
            });
            for run in self.runs.iter().filter(|r| r.has_pad_states) {
                panels.push(series(&format!("tilt_{}", run.name()), &format!("tilts {} [µrad]", run.name())));
            }
            if self.runs.iter().any(|r| r.has_pad_states) {
                panels.push(series("min_film", "min film Δ [nm]"));
            }
            if self.runs.iter().any(|r| r.has_pressures) {
                panels.push(series("max_pressure", "max pressure [MPa]"));
            }
            Grid::new(panels).with_grid_columns(4)
        };
        let window = "max/min per whirl period";
        let series = Tabs::new([
            grid("envelope", "").with_name(window).into(),
            grid("series", "").with_name("raw series").into(),
        ]);
        let mut orbit_views = Vec::new();
        if self.eq_disk.is_some() {
            orbit_views.push(Spatial2DView::new("disk orbit [µm], load down").with_origin("orbit_disk").into());
        }
        orbit_views.push(Spatial2DView::new("journal orbit [µm], load down").with_origin("orbit_journal").into());
        let mut shares = vec![1.0; orbit_views.len()];
        shares.extend([1.0, 1.25]);
        let top = Horizontal::new(
            orbit_views
                .into_iter()
                .chain([
                    Spatial2DView::new(format!("bearing: film ×{mf}, motion ×{mm}")).with_origin("bearing").into(),
                    TextDocumentView::new(title.to_string()).with_origin("summary").into(),
                ])
                .collect::<Vec<_>>(),
        )
        .with_column_shares(shares);
        let view = |(name, title): &(String, String)| {
            ContainerLike::from(Spatial2DView::new(title.clone()).with_origin(format!("plots/{name}")))
        };
        // An odd count: the first plot across the column, the others in a grid of two under it.
        let plots: ContainerLike = match plots {
            [first, rest @ ..] if plots.len() % 2 == 1 && !rest.is_empty() => {
                let grid = Grid::new(rest.iter().map(view)).with_grid_columns(2);
                Vertical::new([view(first), grid.into()]).with_row_shares([1.0, 2.0]).into()
            }
            _ => Grid::new(plots.iter().map(view)).with_grid_columns(if plots.len() > 2 { 2 } else { 1 }).into(),
        };
        let bottom = Horizontal::new([series.into(), plots]).with_column_shares([2.4, 1.6]);
        let bp = Blueprint::new(Vertical::new([top.into(), bottom.into()]).with_row_shares([1.15, 1.0]))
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

    /// The series' values of one state of run `run`: (view, series path below `series/` and
    /// `envelope/`, value), and the orbits' points [µm] (journal, then the disk if any).
    fn values(&self, run: usize, o: &Outputs) -> (Vec<(String, String, f64)>, Vec<(&'static str, [f64; 2])>) {
        let r = &self.runs[run];
        let (name, path) = (r.name(), r.path());
        let mut values: Vec<(String, String, f64)> = Vec::new();
        let mut value = |q: &str, key: String, v: f64| values.push((q.to_string(), key, v));
        let j = [(o.journal[0] - self.eq_journal[0]) * 1e6, (o.journal[1] - self.eq_journal[1]) * 1e6];
        value("journal_x", format!("journal_x/{path}"), j[0]);
        value("journal_y", format!("journal_y/{path}"), j[1]);
        let mut stations = vec![("orbit_journal", j)];
        if let (Some(d), Some(e)) = (o.disk, self.eq_disk) {
            let d = [(d[0] - e[0]) * 1e6, (d[1] - e[1]) * 1e6];
            value("disk_x", format!("disk_x/{path}"), d[0]);
            value("disk_y", format!("disk_y/{path}"), d[1]);
            stations.push(("orbit_disk", d));
        }
        if r.has_pad_states {
            for (k, (p, s)) in o.pads.iter().zip(&self.static_tilts).enumerate() {
                value(&format!("tilt_{name}"), self.tilt_paths[run][k].clone(), (p.tilt - s) * 1e6);
            }
            value("min_film", format!("min_film/{path}"), (o.min_film - self.static_min_film) * 1e9);
        }
        if r.has_pressures {
            value("max_pressure", format!("max_pressure/{path}"), o.max_pressure * 1e-6);
        }
        (values, stations)
    }

    /// Log one state of run `run`: the raw series and the envelopes' windows at every state, the
    /// orbits every 16th, the bearing view every 32nd (the trails keep every state); a recording
    /// that loads in seconds.
    fn record(&mut self, run: usize, o: &Outputs) {
        let r = self.runs[run].clone();
        let name = r.name();
        let path = r.path();
        let colour = r.colour();
        let n = self.counters[run];
        self.counters[run] += 1;
        self.rec.set_duration_secs("sim_time", o.time);
        // The series at every state (32 per whirl period: no beats in the bands they draw); the
        // envelopes over the longer of a whirl period and a revolution.
        let window = self.scales.period.max(if o.speed > 0.0 { 2.0 * std::f64::consts::PI / o.speed } else { 0.0 });
        let (values, stations) = self.values(run, o);
        let whirl = stations[stations.len() - 1].1;
        for (_, key, v) in values {
            let _ = self.rec.log(format!("series/{key}"), &Scalars::single(v));
            if let Some(band) = self.bands.entry(key.clone()).or_default().add(o.time, v, window) {
                let _ = self.rec.log(format!("envelope/{key}"), &Scalars::new(band));
            }
        }
        // The whirl amplitude: the largest radius of the rotor's main station per period.
        let radius = whirl[0].hypot(whirl[1]);
        let (start, peak) = &mut self.envelope[run];
        if start.is_nan() {
            *start = o.time;
        }
        *peak = peak.max(radius);
        if o.time >= *start + self.scales.period {
            if *peak > 0.0 {
                let _ = self.rec.log(format!("series/amplitude/{path}"), &Scalars::single(peak.log10()));
            }
            *start = o.time;
            *peak = 0.0;
        }
        let rec = &self.rec;
        // Orbits, in µm, load (+x) down: screen = (y, x).
        for (i, (view, p)) in stations.into_iter().enumerate() {
            self.extent[i] = self.extent[i].max(p[0].abs()).max(p[1].abs());
            let orbit = &mut self.orbits[run][i];
            orbit.push_back(p);
            if orbit.len() > self.scales.trail {
                orbit.pop_front();
            }
            if !n.is_multiple_of(16) {
                continue;
            }
            let pts: Vec<[f32; 2]> = orbit.iter().map(|q| [q[1] as f32, q[0] as f32]).collect();
            let _ = rec.log(
                format!("{view}/{name}/path"),
                &LineStrips2D::new([pts.clone()])
                    .with_colors([colour])
                    .with_radii([Radius::new_ui_points(r.width() / 2.0)])
                    .with_draw_order(r.draw_order()),
            );
            // The whirl direction: an arrow from the newest point along the motion.
            if let Some(arrow) = whirl_arrow(&pts, 0.25 * self.extent[i] as f32) {
                let _ = rec.log(
                    format!("{view}/{name}/whirl"),
                    &arrow
                        .with_colors([colour])
                        .with_radii([Radius::new_ui_points(1.5)])
                        .with_draw_order(r.draw_order()),
                );
            }
        }
        self.bearing_view(run, o, n.is_multiple_of(32));
    }

    /// The bearing view: pads at their (magnified) tilts, the journal and its trail.
    fn bearing_view(&mut self, run: usize, o: &Outputs, draw: bool) {
        let r = self.runs[run].clone();
        let (name, colour) = (r.name(), r.colour());
        let (mf, mm) = (self.film_factor, self.motion_factor);
        let centre = [
            mf * (self.eq_journal[0] + mm * (o.journal[0] - self.eq_journal[0])),
            mf * (self.eq_journal[1] + mm * (o.journal[1] - self.eq_journal[1])),
        ];
        let trail = &mut self.trails[run];
        trail.push_back([(centre[1] * 1e3) as f32, (centre[0] * 1e3) as f32]);
        if trail.len() > self.scales.trail {
            trail.pop_front();
        }
        if !draw {
            return;
        }
        let b = &self.bearing;
        let (radius, cp, rpiv) = (b.radius, b.clearance, b.pivot_radius());
        // Load direction (+x) down: screen = (y, x) [mm].
        let screen = |x: f64, y: f64| [(y * 1e3) as f32, (x * 1e3) as f32];
        let strips: Vec<Vec<[f32; 2]>> = b
            .pads
            .iter()
            .enumerate()
            .map(|(k, g)| {
                let tilt = self.static_tilts[k] + mm * (o.pads[k].tilt - self.static_tilts[k]);
                let pivot = self.static_pivots[k] + mm * (o.pads[k].pivot - self.static_pivots[k]);
                let (pl, pt) = (g.phi_leading(), g.phi_trailing());
                (0..=32)
                    .map(|i| {
                        let phi = pl + (pt - pl) * i as f64 / 32.0;
                        // Film of a centred journal: h = Cp − (m Cp − ξ) cos φ − Rpiv δ sin φ.
                        let h0 = cp - (g.preload * cp - pivot) * phi.cos() - rpiv * tilt * phi.sin();
                        let rr = radius + mf * h0;
                        let th = g.pivot_angle + phi;
                        screen(rr * th.cos(), rr * th.sin())
                    })
                    .collect()
            })
            .collect();
        let width = if run == 0 { 2.5 } else { 0.8 };
        let _ = self.rec.log(
            format!("bearing/{name}/pads"),
            &LineStrips2D::new(strips)
                .with_colors([colour])
                .with_radii([Radius::new_ui_points(width)])
                .with_draw_order(r.draw_order()),
        );
        let circle: Vec<[f32; 2]> = (0..=96)
            .map(|i| {
                let a = 2.0 * std::f64::consts::PI * i as f64 / 96.0;
                screen(centre[0] + radius * a.cos(), centre[1] + radius * a.sin())
            })
            .collect();
        let _ = self.rec.log(
            format!("bearing/{name}/journal"),
            &LineStrips2D::new([circle])
                .with_colors([colour])
                .with_radii([Radius::new_ui_points(width)])
                .with_draw_order(r.draw_order()),
        );
        let pts: Vec<[f32; 2]> = self.trails[run].iter().copied().collect();
        let _ = self.rec.log(
            format!("bearing/{name}/trail"),
            &LineStrips2D::new([pts])
                .with_colors([colour])
                .with_radii([Radius::new_ui_points(1.5)])
                .with_draw_order(r.draw_order()),
        );
    }

    /// A static x–y plot under `plots/{name}`.
    fn plot(&self, name: &str, plot: &Plot) -> Result<(), String> {
        draw_plot(&self.rec, &format!("plots/{name}"), plot)
    }

    /// The summary text (Markdown).
    fn summary(&self, markdown: &str) -> Result<(), String> {
        self.rec.log_static("summary", &TextDocument::from_markdown(markdown)).map_err(err)
    }

    /// The orbit views' axes and legends, sized to the runs' extents.
    fn axes(&self) -> Result<(), String> {
        let legend: Vec<(String, Color)> = self.runs.iter().map(|r| (r.name().to_string(), r.colour())).collect();
        let views: &[&str] = if self.eq_disk.is_some() { &["orbit_journal", "orbit_disk"] } else { &["orbit_journal"] };
        for (i, view) in views.iter().enumerate() {
            let r = nice_ceil(1.1 * self.extent[i].max(1e-6));
            let t = ticks(-r, r, 4.0);
            let (lo, hi) = (t[0], t[t.len() - 1]);
            // Equal scales, load down: the vertical axis is x, increasing downwards.
            let frame = OrbitFrame { lo, hi };
            frame.axes(&self.rec, view, &t, true)?;
            let size = (hi - lo) as f32;
            let pos: Vec<[f32; 2]> = (0..legend.len())
                .map(|k| [lo as f32 + size * (0.35 + 0.25 * k as f32), lo as f32 - 0.14 * size])
                .collect();
            self.rec
                .log_static(
                    format!("{view}/legend"),
                    &Points2D::new(pos)
                        .with_colors(legend.iter().map(|l| l.1))
                        .with_labels(legend.iter().map(|l| l.0.clone()))
                        .with_radii([Radius::new_ui_points(5.0)]),
                )
                .map_err(err)?;
        }
        Ok(())
    }
}

/// The axes of an orbit view, ±r µm in both directions, in screen coordinates (y, x).
pub(super) struct OrbitFrame {
    pub(super) lo: f64,
    pub(super) hi: f64,
}

/// An arrow from the newest point of `pts` along the motion, `size` long (the whirl direction).
pub(super) fn whirl_arrow(pts: &[[f32; 2]], size: f32) -> Option<Arrows2D> {
    let [.., a, b] = pts else { return None };
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len = (dx * dx + dy * dy).sqrt();
    (len > 0.0).then(|| Arrows2D::from_vectors([[dx / len * size, dy / len * size]]).with_origins([*b]))
}

impl OrbitFrame {
    /// Log the frame, ticks, labels and the direction of rotation under `{base}/axes`: static
    /// (`timeless`), or at the stream's current time (a frame that grows with the orbit).
    pub(super) fn axes(&self, rec: &RecordingStream, base: &str, t: &[f64], timeless: bool) -> Result<(), String> {
        let log = |path: String, a: &dyn ::rerun::AsComponents| {
            if timeless { rec.log_static(path, a) } else { rec.log(path, a) }.map_err(err)
        };
        let (lo, hi) = (self.lo as f32, self.hi as f32);
        let grey = Color::from_rgb(150, 150, 150);
        let mut lines = vec![vec![[lo, lo], [hi, lo], [hi, hi], [lo, hi], [lo, lo]]];
        // Cross hairs through the equilibrium.
        lines.push(vec![[lo, 0.0], [hi, 0.0]]);
        lines.push(vec![[0.0, lo], [0.0, hi]]);
        log(
            format!("{base}/axes/frame"),
            &LineStrips2D::new(lines).with_colors([grey]).with_radii([Radius::new_ui_points(0.5)]),
        )?;
        // The direction of rotation, from x (down) to y (right): a quarter arc in the top right
        // corner, counter-clockwise on the screen, with an arrow at its end.
        let (size, c) = (hi - lo, [hi - 0.16 * (hi - lo), lo + 0.16 * (hi - lo)]);
        let rho = 0.08 * size;
        let arc: Vec<[f32; 2]> = (0..=12)
            .map(|k| {
                let a = std::f32::consts::FRAC_PI_2 * k as f32 / 12.0;
                [c[0] + rho * a.sin(), c[1] + rho * a.cos()]
            })
            .collect();
        log(
            format!("{base}/axes/rotation"),
            &LineStrips2D::new([arc]).with_colors([grey]).with_radii([Radius::new_ui_points(0.75)]),
        )?;
        log(
            format!("{base}/axes/rotation_tip"),
            &Arrows2D::from_vectors([[0.0, -0.35 * rho]])
                .with_origins([[c[0] + rho, c[1]]])
                .with_colors([grey])
                .with_radii([Radius::new_ui_points(0.75)])
                .with_labels(["rotation"]),
        )?;
        let tick = 0.02 * (hi - lo);
        let marks: Vec<Vec<[f32; 2]>> = t
            .iter()
            .flat_map(|&v| {
                let v = v as f32;
                [vec![[v, hi], [v, hi + tick]], vec![[lo - tick, v], [lo, v]]]
            })
            .collect();
        log(
            format!("{base}/axes/ticks"),
            &LineStrips2D::new(marks).with_colors([grey]).with_radii([Radius::new_ui_points(0.5)]),
        )?;
        // Tick labels: y along the bottom, x (load, down) along the left.
        let mut pos = Vec::new();
        let mut labels = Vec::new();
        let drop = LABEL_DROP_ORBIT * (hi - lo);
        for &v in t {
            pos.push([v as f32, hi + 1.5 * tick]);
            labels.push(format_tick(v));
            pos.push([lo - 6.0 * tick, v as f32 - drop]);
            labels.push(format_tick(v));
        }
        pos.push([0.5 * (lo + hi), hi + 6.0 * tick]);
        labels.push("y [µm]".into());
        pos.push([lo - 4.0 * tick, lo - 7.0 * tick]);
        labels.push("x [µm], load ↓".into());
        log(
            format!("{base}/axes/labels"),
            &Points2D::new(pos).with_labels(labels).with_colors([grey]).with_radii([Radius::new_ui_points(0.1)]),
        )
    }
}

/// Rerun draws a label a fixed distance (about 13 UI points) below its anchor, whatever the zoom:
/// labels that belong beside a tick are anchored that much higher, as a fraction of the frame's
/// height in the views' default layout at 1920 × 1080 (measured on the viewer's screenshots);
/// labels below an axis hang from it. Grid lines through the ticks carry the values across.
const LABEL_DROP_PLOT: f32 = 0.11;
const LABEL_DROP_ORBIT: f32 = 0.045;

/// A plot frame: data (x, y) onto a box of `size` screen units, y up.
struct Frame {
    x: (f64, f64),
    y: (f64, f64),
    size: (f64, f64),
}

impl Frame {
    fn screen(&self, x: f64, y: f64) -> [f32; 2] {
        [
            ((x - self.x.0) / (self.x.1 - self.x.0) * self.size.0) as f32,
            (-(y - self.y.0) / (self.y.1 - self.y.0) * self.size.1) as f32,
        ]
    }

    fn axes(
        &self,
        rec: &RecordingStream,
        base: &str,
        xs: &[f64],
        ys: &[f64],
        xl: &str,
        yl: &str,
    ) -> Result<(), String> {
        let grey = Color::from_rgb(150, 150, 150);
        let (w, h) = (self.size.0 as f32, -self.size.1 as f32);
        let mut lines = vec![vec![[0.0, 0.0], [w, 0.0], [w, h], [0.0, h], [0.0, 0.0]]];
        if self.y.0 < 0.0 && self.y.1 > 0.0 {
            let z = self.screen(self.x.0, 0.0)[1];
            lines.push(vec![[0.0, z], [w, z]]);
        }
        let mut grid = Vec::new();
        for &x in xs {
            let s = self.screen(x, self.y.0);
            lines.push(vec![s, [s[0], s[1] + 1.5]]);
            grid.push(vec![[s[0], 0.0], [s[0], h]]);
        }
        for &y in ys {
            let s = self.screen(self.x.0, y);
            lines.push(vec![[s[0] - 1.5, s[1]], s]);
            grid.push(vec![[0.0, s[1]], [w, s[1]]]);
        }
        rec.log_static(
            format!("{base}/axes/lines"),
            &LineStrips2D::new(lines).with_colors([grey]).with_radii([Radius::new_ui_points(0.5)]),
        )
        .map_err(err)?;
        rec.log_static(
            format!("{base}/axes/grid"),
            &LineStrips2D::new(grid)
                .with_colors([Color::from_rgb(70, 70, 70)])
                .with_radii([Radius::new_ui_points(0.35)])
                .with_draw_order(1.0),
        )
        .map_err(err)?;
        let mut pos = Vec::new();
        let mut labels = Vec::new();
        let drop = LABEL_DROP_PLOT * self.size.1 as f32;
        for &x in xs {
            let s = self.screen(x, self.y.0);
            pos.push([s[0], s[1] + 1.5]);
            labels.push(format_tick(x));
        }
        for &y in ys {
            let s = self.screen(self.x.0, y);
            pos.push([s[0] - 7.0, s[1] - drop]);
            labels.push(format_tick(y));
        }
        pos.push([0.5 * w, 7.0]);
        labels.push(xl.to_string());
        pos.push([0.5 * w, h - 9.0]);
        labels.push(yl.to_string());
        rec.log_static(
            format!("{base}/axes/labels"),
            &Points2D::new(pos).with_labels(labels).with_colors([grey]).with_radii([Radius::new_ui_points(0.1)]),
        )
        .map_err(err)
    }

    fn legend(&self, rec: &RecordingStream, base: &str, entries: &[(String, Color)]) -> Result<(), String> {
        // A column right of the box, far enough out that the labels, which the viewer centres on
        // their dots, clear the frame (at 8 units they covered the data's right end).
        let (w, h) = (self.size.0 as f32, -self.size.1 as f32);
        let pos: Vec<[f32; 2]> = (0..entries.len()).map(|k| [w + 18.0, h + 6.0 + 9.0 * k as f32]).collect();
        rec.log_static(
            format!("{base}/legend"),
            &Points2D::new(pos)
                .with_colors(entries.iter().map(|e| e.1))
                .with_labels(entries.iter().map(|e| e.0.clone()))
                .with_radii([Radius::new_ui_points(5.0)]),
        )
        .map_err(err)?;
        // A view frames the points, not their labels: an invisible point right of the legend
        // keeps its labels (centred on their dots) inside the view.
        rec.log_static(
            format!("{base}/legend_extent"),
            &Points2D::new([[w + 36.0, h], [w + 36.0, 0.0]])
                .with_colors([Color::from_unmultiplied_rgba(0, 0, 0, 0)])
                .with_radii([Radius::new_ui_points(0.1)]),
        )
        .map_err(err)
    }
}

/// A static x–y plot under `base` (its axes, series and legend; logged again, it replaces the
/// last one): the comparison's plots and a stream's plots against speed.
pub(super) fn draw_plot(rec: &RecordingStream, base: &str, plot: &Plot) -> Result<(), String> {
    let pts = plot.series.iter().flat_map(|s| s.2.iter());
    let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for p in pts {
        x0 = x0.min(p[0]);
        x1 = x1.max(p[0]);
        y0 = y0.min(p[1]);
        y1 = y1.max(p[1]);
    }
    let (xs, ys, size) = if plot.equal_axes {
        let r = x0.abs().max(x1.abs()).max(y0.abs()).max(y1.abs());
        if !(r > 0.0) || !r.is_finite() {
            return Ok(());
        }
        let t = ticks(-r, r, 4.0);
        (t.clone(), t, (60.0, 60.0))
    } else {
        if !(x1 > x0) || !(y1 >= y0) {
            return Ok(());
        }
        let xs = ticks(x0, x1, 4.0 * (plot.width / 100.0).sqrt());
        (xs, ticks(y0.min(0.0), y1, 4.0), (plot.width, 60.0))
    };
    let frame = Frame { x: (xs[0], xs[xs.len() - 1]), y: (ys[0], ys[ys.len() - 1]), size };
    frame.axes(rec, base, &xs, &ys, &plot.x_label, &plot.y_label)?;
    let mut legend = Vec::new();
    for (k, (label, c, points)) in plot.series.iter().enumerate() {
        let colour = Color::from_rgb(c[0], c[1], c[2]);
        let strip: Vec<[f32; 2]> = points.iter().map(|p| frame.screen(p[0], p[1])).collect();
        rec.log_static(
            format!("{base}/series_{k}"),
            &LineStrips2D::new([strip]).with_colors([colour]).with_radii([Radius::new_ui_points(1.5)]),
        )
        .map_err(err)?;
        if !label.starts_with('_') {
            legend.push((label.clone(), colour));
        }
    }
    frame.legend(rec, base, &legend)
}

/// The smallest 1, 2 or 5 times a power of ten not below `x` (> 0).
pub(super) fn nice_ceil(x: f64) -> f64 {
    let p = 10f64.powf(x.log10().floor());
    [1.0, 2.0, 5.0, 10.0].into_iter().map(|f| f * p).find(|v| *v >= x * (1.0 - 1e-12)).unwrap_or(10.0 * p)
}

/// Tick positions covering [lo, hi] at a 1-2-5 step, about `count` intervals.
pub(super) fn ticks(lo: f64, hi: f64, count: f64) -> Vec<f64> {
    let step = nice_ceil((hi - lo).max(1e-12) / count);
    let (a, b) = ((lo / step).floor() as i64, (hi / step).ceil() as i64);
    (a..=b).map(|k| k as f64 * step).collect()
}

fn format_tick(v: f64) -> String {
    let a = v.abs();
    let s = if a == 0.0 {
        "0".to_string()
    } else if !(1e-3..1e5).contains(&a) {
        format!("{v:.0e}")
    } else if a >= 10.0 || (v.fract()).abs() < 1e-9 {
        format!("{v:.0}")
    } else if a >= 1.0 {
        format!("{v:.1}")
    } else {
        format!("{v:.2}")
    };
    s.trim_start_matches('+').to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_cover_the_range_at_a_round_step() {
        assert_eq!(nice_ceil(157.0), 200.0);
        assert_eq!(nice_ceil(0.3), 0.5);
        assert_eq!(nice_ceil(1.0), 1.0);
        let t = ticks(-200.0, 200.0, 4.0);
        assert_eq!(t.first(), Some(&-200.0));
        assert_eq!(t.last(), Some(&200.0));
        assert!(t.len() >= 4 && t.len() <= 7, "{t:?}");
        assert_eq!(format_tick(-0.0), "0");
        assert_eq!(format_tick(0.25), "0.25");
        assert_eq!(format_tick(200000.0), "2e5");
    }
}
