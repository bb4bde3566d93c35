//! `simulate --plot`: the orbit and time series of a transient as SVG, and for a run-up the 1x
//! (once-per-revolution) amplitude and phase against speed, the Bode plot a rotordynamicist
//! reads off a coast-down.
//!
//! The orbit is drawn as seen with the load direction (+X) down and +Y to the right, so that the
//! rotation (from X towards Y) is counter-clockwise on the page and a forward whirl looks like
//! one. The 1x component of a signal over one revolution k of the rotor angle φ is
//! `x ≈ x̄ + A cos(φ − ψ)`, from the Fourier integrals over that revolution; ψ is the phase lag
//! behind the unbalance (whose force points along φ, so along cos φ for x and sin φ for y).

use plotters::element::DashedPathElement;
use plotters::prelude::*;
use std::f64::consts::PI;
use std::path::Path;

use tiltpad::dynamics::Simulation;
use tiltpad::geometry::rad_s_to_rpm;

/// What a plot keeps of one output row.
#[derive(Debug, Clone, Copy)]
pub struct Sample {
    pub time: f64,
    pub rpm: f64,
    pub angle: f64,
    pub journal: [f64; 2],
    pub disk: Option<[f64; 2]>,
    pub force: [f64; 2],
    pub min_film: f64,
}

impl Sample {
    pub fn of(sim: &Simulation) -> Self {
        let o = sim.outputs();
        Sample {
            time: o.time,
            rpm: rad_s_to_rpm(o.speed),
            angle: sim.state().angle,
            journal: [o.journal[0], o.journal[1]],
            disk: o.disk.map(|d| [d[0], d[1]]),
            force: o.force,
            min_film: o.min_film,
        }
    }
}

/// The 1x response of one revolution: speed, and (amplitude [m], phase lag [rad]) of x and y.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OncePerRev {
    pub rpm: f64,
    pub x: (f64, f64),
    pub y: (f64, f64),
}

/// Revolutions in each 1x window: a tracking filter whose band (about Ω / 4) keeps the free
/// whirl at a nearby natural frequency out of the 1x estimate.
pub const WINDOW_REVOLUTIONS: f64 = 4.0;

/// 1x amplitude and phase of a station over windows of [`WINDOW_REVOLUTIONS`] complete
/// revolutions (φ from 2πk to 2π(k + 4), the ends interpolated), one window per revolution, each
/// with at least 8 samples per revolution.
pub fn once_per_rev(samples: &[Sample], station: impl Fn(&Sample) -> [f64; 2]) -> Vec<OncePerRev> {
    let mut out = Vec::new();
    let (Some(first), Some(last)) = (samples.first(), samples.last()) else { return out };
    let mut i = 0;
    let mut k = (first.angle / (2.0 * PI)).ceil();
    while 2.0 * PI * (k + WINDOW_REVOLUTIONS) <= last.angle {
        let (pa, pb) = (2.0 * PI * k, 2.0 * PI * (k + WINDOW_REVOLUTIONS));
        while samples[i + 1].angle <= pa {
            i += 1;
        }
        // Points (φ, x, y, rpm) over exactly one revolution.
        let at = |j: usize, phi: f64| {
            let (s0, s1) = (&samples[j], &samples[j + 1]);
            let w = (phi - s0.angle) / (s1.angle - s0.angle);
            let (v0, v1) = (station(s0), station(s1));
            (phi, v0[0] + w * (v1[0] - v0[0]), v0[1] + w * (v1[1] - v0[1]), s0.rpm + w * (s1.rpm - s0.rpm))
        };
        let mut pts = vec![at(i, pa)];
        let mut j = i + 1;
        while samples[j].angle < pb {
            let v = station(&samples[j]);
            pts.push((samples[j].angle, v[0], v[1], samples[j].rpm));
            j += 1;
        }
        pts.push(at(j - 1, pb));
        if pts.len() as f64 >= 8.0 * WINDOW_REVOLUTIONS + 2.0 {
            // Trapezoid integrals over the revolution: mean, cos and sin moments.
            let mut m = [0.0f64; 7];
            for w in pts.windows(2) {
                let d = 0.5 * (w[1].0 - w[0].0);
                for p in [w[0], w[1]] {
                    let (sn, cs) = p.0.sin_cos();
                    for (acc, v) in m.iter_mut().zip([p.1, p.2, p.1 * cs, p.1 * sn, p.2 * cs, p.2 * sn, p.3]) {
                        *acc += d * v;
                    }
                }
            }
            let span = pb - pa;
            let (mx, my) = (m[0] / span, m[1] / span);
            // Subtract the mean's (vanishing) moments as the trapezoid rule gives them.
            let (mut mc, mut ms) = (0.0, 0.0);
            for w in pts.windows(2) {
                let d = 0.5 * (w[1].0 - w[0].0);
                mc += d * (w[0].0.cos() + w[1].0.cos());
                ms += d * (w[0].0.sin() + w[1].0.sin());
            }
            let half = 0.5 * span;
            let (cx, sx) = ((m[2] - mx * mc) / half, (m[3] - mx * ms) / half);
            let (cy, sy) = ((m[4] - my * mc) / half, (m[5] - my * ms) / half);
            out.push(OncePerRev {
                rpm: m[6] / span,
                x: (cx.hypot(sx), sx.atan2(cx)),
                y: (cy.hypot(sy), (-cy).atan2(sy)),
            });
        }
        k += 1.0;
    }
    out
}

/// Revolutions above which the time series are drawn as their per-revolution maximum and minimum
/// (an envelope pair) instead of every row: a longer raw trace is a solid band. Every row stays in
/// the CSV (`--output`).
pub const ENVELOPE_REVOLUTIONS: f64 = 60.0;

/// The largest and smallest `value` over each complete revolution of the rotor angle, at the
/// revolution's middle time: (maxima, minima).
pub fn per_revolution(
    samples: &[Sample],
    value: impl Fn(&Sample) -> Option<f64>,
) -> (Vec<(f64, f64)>, Vec<(f64, f64)>) {
    let (mut hi, mut lo) = (Vec::new(), Vec::new());
    let mut k = 0;
    while k < samples.len() {
        let rev = (samples[k].angle / (2.0 * PI)).floor();
        let mut j = k;
        let (mut a, mut b) = (f64::NEG_INFINITY, f64::INFINITY);
        while j < samples.len() && (samples[j].angle / (2.0 * PI)).floor() == rev {
            if let Some(v) = value(&samples[j]) {
                a = a.max(v);
                b = b.min(v);
            }
            j += 1;
        }
        // Complete revolutions only (a run's first and last are partial: no spike at the ends).
        let (n, span) = ((j - k) as f64, samples[j - 1].angle - samples[k].angle);
        if a >= b && n >= 3.0 && span * (1.0 + 2.5 / (n - 1.0)) >= 2.0 * PI {
            let t = 0.5 * (samples[k].time + samples[j - 1].time);
            hi.push((t, a));
            lo.push((t, b));
        }
        k = j;
    }
    (hi, lo)
}

/// The rows of a transient and what to draw from them.
pub struct TimePlot {
    equilibrium: [f64; 2],
    run_up: bool,
    samples: Vec<Sample>,
}

/// The stations' colours (`tiltpad::palette`): a colour is a station in every panel, the line
/// (solid x, dashed y) its axis.
const JOURNAL: RGBColor = super::plot::rgb(tiltpad::palette::JOURNAL);
const DISK: RGBColor = super::plot::rgb(tiltpad::palette::DISK);
const INK: RGBColor = super::plot::rgb(tiltpad::palette::INK);

impl TimePlot {
    pub fn new(equilibrium: [f64; 2], run_up: bool) -> Self {
        TimePlot { equilibrium, run_up, samples: Vec::new() }
    }

    pub fn push(&mut self, s: Sample) {
        self.samples.push(s);
    }

    pub fn write_svg(&self, path: &Path, title: &str) -> Result<(), String> {
        self.draw(path, title).map_err(|e| format!("--plot {}: {e}", path.display()))
    }

    fn draw(&self, path: &Path, title: &str) -> Result<(), Box<dyn std::error::Error>> {
        let s = &self.samples;
        let eq = self.equilibrium;
        let um = |v: f64, k: usize| (v - eq[k]) * 1e6;
        let disk = s.first().and_then(|p| p.disk).is_some();
        let root = SVGBackend::new(path, (1200, 900)).into_drawing_area();
        root.fill(&WHITE)?;
        let root = root.titled(title, ("sans-serif", 20))?;
        let (top, bottom) = root.split_vertically(460);
        let (orbit_area, series_area) = top.split_horizontally(460);

        // Orbit about the equilibrium, load (+x) down, equal scales.
        let mut extent: f64 = 1e-3;
        for p in s {
            extent = extent.max(um(p.journal[0], 0).abs()).max(um(p.journal[1], 1).abs());
            if let Some(d) = p.disk {
                extent = extent.max(um(d[0], 0).abs()).max(um(d[1], 1).abs());
            }
        }
        let e = 1.1 * extent;
        let mut chart = ChartBuilder::on(&orbit_area)
            .caption("orbit about the static equilibrium", ("sans-serif", 16))
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(55)
            .build_cartesian_2d(-e..e, -e..e)?;
        chart
            .configure_mesh()
            .x_desc("y [µm] (90° ahead of x in the direction of rotation)")
            .y_desc("x [µm] (load direction, down)")
            .x_label_formatter(&|v| axis_label(*v, e))
            .y_label_formatter(&|v| axis_label(-*v, e))
            .draw()?;
        let journal_pts: Vec<(f64, f64)> = s.iter().map(|p| (um(p.journal[1], 1), -um(p.journal[0], 0))).collect();
        let disk_pts: Vec<(f64, f64)> = s.iter().filter_map(|p| p.disk.map(|d| (um(d[1], 1), -um(d[0], 0)))).collect();
        chart
            .draw_series(LineSeries::new(journal_pts.clone(), JOURNAL.stroke_width(1)))?
            .label("journal")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], JOURNAL.stroke_width(2)));
        if disk {
            chart
                .draw_series(LineSeries::new(disk_pts.clone(), DISK.stroke_width(1)))?
                .label("disk")
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], DISK.stroke_width(2)));
        }
        chart.draw_series(std::iter::once(Circle::new((0.0, 0.0), 3, INK.filled())))?;
        let corner = super::plot::legend_corner(
            chart.plotting_area().dim_in_pixel(),
            &if disk { vec!["journal".to_string(), "disk".into()] } else { vec!["journal".to_string()] },
            [journal_pts.as_slice(), disk_pts.as_slice()],
            (-e, e),
            (-e, e),
        )
        .0;
        chart.configure_series_labels().position(corner).background_style(WHITE.mix(0.8)).border_style(INK).draw()?;

        // Displacements against time: every row, or per-revolution envelopes of a long run.
        let t0 = s.first().map_or(0.0, |p| p.time);
        let t1 = s.last().map_or(1.0, |p| p.time).max(t0 + 1e-9);
        let revolutions = match (s.first(), s.last()) {
            (Some(a), Some(b)) => (b.angle - a.angle) / (2.0 * PI),
            _ => 0.0,
        };
        let envelopes = revolutions > ENVELOPE_REVOLUTIONS;
        let trace = |name: &str, colour: RGBColor, solid: bool, value: &dyn Fn(&Sample) -> Option<f64>| {
            if envelopes {
                let (hi, lo) = per_revolution(s, value);
                Line { lower: Some(lo), ..line(name, colour, solid, hi) }
            } else {
                line(name, colour, solid, s.iter().filter_map(|p| value(p).map(|v| (p.time, v))).collect())
            }
        };
        let suffix = if envelopes { " (per-revolution max and min)" } else { "" };
        let mut lines = vec![
            trace("journal x", JOURNAL, true, &|p| Some(um(p.journal[0], 0))),
            trace("journal y", JOURNAL, false, &|p| Some(um(p.journal[1], 1))),
        ];
        if disk {
            lines.push(trace("disk x", DISK, true, &|p| p.disk.map(|d| um(d[0], 0))));
            lines.push(trace("disk y", DISK, false, &|p| p.disk.map(|d| um(d[1], 1))));
        }
        let caption = format!("displacement about the equilibrium{suffix}");
        draw_lines(&series_area, &caption, "time [s]", "[µm]", (t0, t1), lines)?;

        let (left, right) = bottom.split_horizontally(600);
        draw_lines(
            &left,
            &format!("minimum film thickness{suffix}"),
            "time [s]",
            "[µm]",
            (t0, t1),
            vec![trace("min film", INK, true, &|p| Some(p.min_film * 1e6))],
        )?;
        if self.run_up {
            let (amp_area, phase_area) = right.split_vertically(220);
            let station = |p: &Sample| if disk { p.disk.unwrap_or(p.journal) } else { p.journal };
            let revs = once_per_rev(s, station);
            let (name, colour) = if disk { ("disk", DISK) } else { ("journal", JOURNAL) };
            let (r0, r1) =
                revs.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), r| (a.min(r.rpm), b.max(r.rpm)));
            let (r0, r1) = if r0 < r1 { (r0, r1) } else { (0.0, 1.0) };
            let amp = |axis: usize| revs.iter().map(|r| (r.rpm, if axis == 0 { r.x.0 } else { r.y.0 } * 1e6)).collect();
            draw_lines(
                &amp_area,
                &format!("1x amplitude (0-peak) of the {name} against speed"),
                "speed [rpm]",
                "[µm]",
                (r0, r1),
                vec![
                    line(&format!("{name} x"), colour, true, amp(0)),
                    line(&format!("{name} y"), colour, false, amp(1)),
                ],
            )?;
            // Lag in [0, 360) deg, as vibration analysers show it (not unwrapped: a drifting
            // phase then shows the free whirl a fast run-up leaves behind, not a fictitious lag).
            let px: Vec<f64> = revs.iter().map(|r| r.x.1.rem_euclid(2.0 * PI)).collect();
            let py: Vec<f64> = revs.iter().map(|r| r.y.1.rem_euclid(2.0 * PI)).collect();
            let phase = |p: &[f64]| revs.iter().zip(p).map(|(r, v)| (r.rpm, v.to_degrees())).collect();
            draw_lines(
                &phase_area,
                "1x phase lag behind the unbalance",
                "speed [rpm]",
                "[deg]",
                (r0, r1),
                vec![
                    line(&format!("{name} x"), colour, true, phase(&px)),
                    line(&format!("{name} y"), colour, false, phase(&py)),
                ],
            )?;
        } else {
            let force = vec![
                trace("fx", JOURNAL, true, &|p| Some(p.force[0] * 1e-3)),
                trace("fy", JOURNAL, false, &|p| Some(p.force[1] * 1e-3)),
            ];
            let caption = format!("film force on the journal{suffix}");
            draw_lines(&right, &caption, "time [s]", "[kN]", (t0, t1), force)?;
        }
        root.present()?;
        Ok(())
    }
}

/// One line of a panel: its legend name, colour, solid or dashed, and points; an envelope pair
/// has its maxima as `points` and its minima as `lower`, drawn alike under one legend entry.
struct Line {
    name: String,
    colour: RGBColor,
    solid: bool,
    points: Vec<(f64, f64)>,
    lower: Option<Vec<(f64, f64)>>,
}

fn line(name: &str, colour: RGBColor, solid: bool, points: Vec<(f64, f64)>) -> Line {
    Line { name: name.to_string(), colour, solid, points, lower: None }
}

/// A tick label with as many decimals as an axis of half-width `extent` needs.
fn axis_label(v: f64, extent: f64) -> String {
    let decimals = if extent >= 10.0 {
        0
    } else if extent >= 1.0 {
        1
    } else {
        (2.0 - extent.log10().floor()) as usize
    };
    super::text::fixed(v, decimals.min(6))
}

/// A panel of lines over a shared x range; `solid` false draws dashed.
fn draw_lines(
    area: &DrawingArea<SVGBackend, plotters::coord::Shift>,
    caption: &str,
    x_desc: &str,
    y_desc: &str,
    (x0, x1): (f64, f64),
    lines: Vec<Line>,
) -> Result<(), Box<dyn std::error::Error>> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for l in &lines {
        for &(_, v) in l.points.iter().chain(l.lower.iter().flatten()) {
            if v.is_finite() {
                lo = lo.min(v);
                hi = hi.max(v);
            }
        }
    }
    if !(lo.is_finite() && hi.is_finite()) {
        (lo, hi) = (-1.0, 1.0);
    }
    // A flat signal gets a visible band around it instead of an axis of round-off.
    let span = (hi - lo).max(0.02 * hi.abs().max(lo.abs())).max(1e-9);
    let pad = 0.05 * span;
    let labels: Vec<String> = lines.iter().map(|l| l.name.clone()).collect();
    let (corner, top) = super::plot::place_legend(
        super::plot::plot_area(area.dim_in_pixel(), 35, 60, 10, true),
        &labels,
        lines.iter().flat_map(|l| std::iter::once(l.points.as_slice()).chain(l.lower.as_deref())),
        (x0, x1),
        (lo - pad, hi + pad),
    );
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 16))
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(60)
        .build_cartesian_2d(x0..x1, (lo - pad)..top)?;
    let (xe, ye) = ((x1 - x0).abs(), span);
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .x_label_formatter(&|v| axis_label(*v, xe / 2.0))
        .y_label_formatter(&|v| axis_label(*v, ye / 2.0))
        .draw()?;
    for Line { name, colour: c, solid, points: pts, lower } in lines {
        if let Some(lower) = lower {
            if solid {
                chart.draw_series(LineSeries::new(lower, c.stroke_width(1)))?;
            } else {
                chart.draw_series(DashedLineSeries::new(lower, 5, 3, c.stroke_width(1)))?;
            }
        }
        if solid {
            chart
                .draw_series(LineSeries::new(pts, c.stroke_width(1)))?
                .label(name)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2)));
        } else {
            chart
                .draw_series(DashedLineSeries::new(pts, 5, 3, c.stroke_width(1)))?
                .label(name)
                // Dashed in the legend as on the plot.
                .legend(move |(x, y)| DashedPathElement::new(vec![(x, y), (x + 18, y)], 5, 3, c.stroke_width(2)));
        }
    }
    chart.configure_series_labels().position(corner).background_style(WHITE.mix(0.8)).border_style(INK).draw()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Envelopes: one (max, min) pair per revolution of the rotor angle, at its middle time.
    #[test]
    fn per_revolution_takes_each_revolutions_extremes() {
        let samples: Vec<Sample> = (0..400)
            .map(|k| {
                let phi = 2.0 * PI * k as f64 / 40.0;
                Sample {
                    time: k as f64 * 1e-3,
                    rpm: 1000.0,
                    angle: phi,
                    journal: [(1.0 + (k / 40) as f64) * (3.0 * phi).sin(), 0.0],
                    disk: None,
                    force: [0.0; 2],
                    min_film: 1e-5,
                }
            })
            .collect();
        let (hi, lo) = per_revolution(&samples, |p| Some(p.journal[0]));
        assert_eq!((hi.len(), lo.len()), (10, 10));
        for (k, (h, l)) in hi.iter().zip(&lo).enumerate() {
            let a = 1.0 + k as f64;
            assert!((h.1 - a).abs() < 0.02 * a && (l.1 + a).abs() < 0.02 * a, "{k}: {h:?} {l:?}");
            assert!((h.0 - (40 * k) as f64 * 1e-3 - 0.0195).abs() < 1e-9, "{h:?}");
        }
    }

    /// A synthetic response with a known 1x amplitude and lag is recovered.
    #[test]
    fn once_per_rev_recovers_amplitude_and_lag() {
        let (a, lag_x, b, lag_y) = (3e-6, 0.7, 2e-6, -1.1);
        let omega = 700.0;
        let samples: Vec<Sample> = (0..2000)
            .map(|k| {
                let t = k as f64 * 1e-4;
                let phi = omega * t;
                Sample {
                    time: t,
                    rpm: rad_s_to_rpm(omega),
                    angle: phi,
                    journal: [5e-6 + a * (phi - lag_x).cos(), -1e-6 + b * (phi - lag_y).sin()],
                    disk: None,
                    force: [0.0; 2],
                    min_film: 1e-5,
                }
            })
            .collect();
        let revs = once_per_rev(&samples, |p| p.journal);
        assert!(revs.len() >= 15, "{}", revs.len());
        for r in &revs {
            assert!((r.x.0 - a).abs() < 0.01 * a && (r.y.0 - b).abs() < 0.01 * b, "{r:?}");
            assert!((r.x.1 - lag_x).abs() < 0.02 && (r.y.1 - lag_y).abs() < 0.02, "{r:?}");
        }
    }
}
