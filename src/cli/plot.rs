//! SVG plots of coefficients: the ratios K(Λ)/K(1) and B(Λ)/B(1) against the whirl ratio, as in
//! the figures of Wagner & Allaire (2022), and K and B against speed for a sweep.

use plotters::element::DashedPathElement;
use plotters::prelude::*;
use std::path::Path;

use super::coefficients::Point;
use tiltpad::reduction::BearingCoefficients;

/// One colour per coefficient term xx, xy, yx, yy (`tiltpad::palette::TERMS`).
const TERM_COLOURS: [RGBColor; 4] = {
    let t = tiltpad::palette::TERMS;
    [rgb(t[0]), rgb(t[1]), rgb(t[2]), rgb(t[3])]
};
/// Axes, frames and reference lines.
const INK: RGBColor = rgb(tiltpad::palette::INK);

/// A palette colour for plotters.
pub(crate) const fn rgb(c: [u8; 3]) -> RGBColor {
    RGBColor(c[0], c[1], c[2])
}
const TERMS: [&str; 4] = ["xx", "xy", "yx", "yy"];

/// Where a legend goes: the corner of a plotting area of `area` pixels (an estimate is enough)
/// where a legend of `labels` covers none of `lines` (polylines in data coordinates over the
/// ranges `x` and `y`, y up; segments sampled between their points), and the top of the y range:
/// `y.1`, or higher, with room above the data for the legend, when every corner is taken.
pub(crate) fn place_legend<'a>(
    area: (u32, u32),
    labels: &[String],
    lines: impl IntoIterator<Item = &'a [(f64, f64)]> + Clone,
    x: (f64, f64),
    y: (f64, f64),
) -> (SeriesLabelPosition, f64) {
    let (corner, hits, h) = legend_corner(area, labels, lines.clone(), x, y);
    if hits == 0 {
        return (corner, y.1);
    }
    let top = y.1 + h / (1.0 - h).max(0.2) * (y.1 - y.0);
    let (corner, _, _) = legend_corner(area, labels, lines, x, (y.0, top));
    (corner, top)
}

/// The corner where a legend covers the fewest points (see [`place_legend`]), how many, and the
/// legend's height as a fraction of the area's.
pub(crate) fn legend_corner<'a>(
    area: (u32, u32),
    labels: &[String],
    lines: impl IntoIterator<Item = &'a [(f64, f64)]>,
    x: (f64, f64),
    y: (f64, f64),
) -> (SeriesLabelPosition, usize, f64) {
    // plotters' legend: about 6.5 px a character at 12 px type, an 18 px line sample, 18 px rows.
    let chars = labels.iter().map(|l| l.chars().count()).max().unwrap_or(0) as f64;
    let (w, h) =
        ((40.0 + 6.5 * chars) / area.0.max(1) as f64, (12.0 + 18.0 * labels.len() as f64) / area.1.max(1) as f64);
    let (w, h) = (w.min(1.0) + 0.03, h.min(1.0) + 0.03);
    let mut count = [0usize; 4];
    for pts in lines {
        for seg in pts.windows(2) {
            for k in 0..=8 {
                let t = k as f64 / 8.0;
                let px = seg[0].0 + t * (seg[1].0 - seg[0].0);
                let py = seg[0].1 + t * (seg[1].1 - seg[0].1);
                let (fx, fy) = ((px - x.0) / (x.1 - x.0), (py - y.0) / (y.1 - y.0));
                if !(fx.is_finite() && fy.is_finite()) {
                    continue;
                }
                let (left, right, top, bottom) = (fx < w, fx > 1.0 - w, fy > 1.0 - h, fy < h);
                for (c, hit) in count.iter_mut().zip([top && left, top && right, bottom && left, bottom && right]) {
                    *c += hit as usize;
                }
            }
        }
    }
    let corners = [
        SeriesLabelPosition::UpperLeft,
        SeriesLabelPosition::UpperRight,
        SeriesLabelPosition::LowerLeft,
        SeriesLabelPosition::LowerRight,
    ];
    // Ties go to the upper corners (the first of the fewest).
    let best = (0..4).min_by_key(|&k| count[k]).unwrap_or(1);
    (corners.into_iter().nth(best).unwrap_or(SeriesLabelPosition::UpperRight), count[best], h)
}

/// The plotting area [px] of a chart on `panel` with the given label areas and margin, before it
/// is built (for [`place_legend`]; a caption takes about 24 px more).
pub(crate) fn plot_area(panel: (u32, u32), x_labels: u32, y_labels: u32, margin: u32, caption: bool) -> (u32, u32) {
    let c = if caption { 24 } else { 0 };
    (panel.0.saturating_sub(y_labels + 2 * margin), panel.1.saturating_sub(x_labels + 2 * margin + c))
}

/// Draw the direct (and significant cross) coefficient ratios against Λ.
pub fn ratios_svg(
    path: &Path,
    title: &str,
    curves: &[BearingCoefficients],
    sync: &BearingCoefficients,
) -> Result<(), String> {
    if path.extension().and_then(|e| e.to_str()).map(|e| e.eq_ignore_ascii_case("svg")) != Some(true) {
        return Err(format!("--plot {}: the plot is written as SVG; give a file name ending in .svg", path.display()));
    }
    let draw = || -> Result<(), Box<dyn std::error::Error>> {
        let root = SVGBackend::new(path, (1100, 460)).into_drawing_area();
        root.fill(&WHITE)?;
        let root = root.titled(title, ("sans-serif", 20))?;
        let panels = root.split_evenly((1, 2));
        let (names, colors) = (TERMS, TERM_COLOURS);
        for (panel, (label, pick)) in panels.iter().zip([
            (
                "K(Λ)/K(1)",
                (|c: &BearingCoefficients| c.stiffness) as fn(&BearingCoefficients) -> nalgebra::Matrix2<f64>,
            ),
            ("B(Λ)/B(1)", |c: &BearingCoefficients| c.damping),
        ]) {
            let s = pick(sync);
            let scale = s.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            // Direct terms always; cross terms only where they matter (> 5 % of the largest).
            let shown: Vec<usize> = (0..4)
                .filter(|&k| {
                    let v = s[(k / 2, k % 2)].abs();
                    v > 1e-9 * scale && (k == 0 || k == 3 || v > 0.05 * scale)
                })
                .collect();
            let series: Vec<(usize, Vec<(f64, f64)>)> = shown
                .iter()
                .map(|&k| {
                    (
                        k,
                        curves
                            .iter()
                            .map(|c| (c.frequency_ratio, pick(c)[(k / 2, k % 2)] / s[(k / 2, k % 2)]))
                            .collect(),
                    )
                })
                .collect();
            let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
            for (_, pts) in &series {
                for &(_, v) in pts {
                    lo = lo.min(v);
                    hi = hi.max(v);
                }
            }
            if !lo.is_finite() {
                lo = 0.9;
                hi = 1.1;
            }
            let pad = 0.05 * (hi - lo).max(0.02);
            let xmax = curves.last().map_or(3.0, |c| c.frequency_ratio);
            // The legend's entries as they will read (the value's digits vary; four significant).
            let labels: Vec<String> =
                series.iter().map(|(k, _)| format!("k{} (at Λ = 1: 0000.0 kN s/m)", names[*k])).collect();
            let (corner, top) = place_legend(
                plot_area(panel.dim_in_pixel(), 40, 55, 12, false),
                &labels,
                series.iter().map(|(_, p)| p.as_slice()),
                (0.0, xmax),
                (lo - pad, hi + pad),
            );
            let mut chart = ChartBuilder::on(panel)
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(55)
                .build_cartesian_2d(0.0..xmax, (lo - pad)..top)?;
            chart.configure_mesh().x_desc("Λ = ω/Ω").y_desc(label).draw()?;
            chart.draw_series(LineSeries::new(vec![(1.0, lo - pad), (1.0, top)], INK.mix(0.3)))?;
            for (k, pts) in series {
                let c = colors[k];
                // The absolute value at Λ = 1 beside the ratio: what the curve is a ratio to.
                let at_sync = s[(k / 2, k % 2)];
                let (value, unit) =
                    if label.starts_with('K') { (at_sync * 1e-6, "MN/m") } else { (at_sync * 1e-3, "kN s/m") };
                // Four significant digits.
                let decimals = (3 - value.abs().max(1e-12).log10().floor() as i32).clamp(0, 12) as usize;
                let absolute = format!("{value:.decimals$} {unit}");
                let letter = if label.starts_with('K') { "k" } else { "b" };
                chart
                    .draw_series(LineSeries::new(pts, c.stroke_width(2)))?
                    .label(format!("{letter}{} (at Λ = 1: {absolute})", names[k]))
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2)));
            }
            chart
                .configure_series_labels()
                .position(corner)
                .background_style(WHITE.mix(0.8))
                .border_style(INK)
                .draw()?;
        }
        root.present()?;
        Ok(())
    };
    draw().map_err(|e| format!("--plot {}: {e}", path.display()))
}

/// K and B against speed: the synchronous coefficients (solid, all four terms) and the direct
/// terms at the other whirl ratios (dashed).
pub fn speed_svg(path: &Path, title: &str, points: &[Point]) -> Result<(), String> {
    let draw = || -> Result<(), Box<dyn std::error::Error>> {
        let root = SVGBackend::new(path, (1200, 500)).into_drawing_area();
        root.fill(&WHITE)?;
        let root = root.titled(title, ("sans-serif", 20))?;
        let panels = root.split_evenly((1, 2));
        let rpm: Vec<f64> = points.iter().map(|p| p.operating.speed_rpm).collect();
        let (lo_rpm, hi_rpm) =
            (rpm.iter().cloned().fold(f64::INFINITY, f64::min), rpm.iter().cloned().fold(0.0, f64::max));
        let span = (hi_rpm - lo_rpm).max(1.0);
        let ratios: Vec<f64> =
            points.first().map(|p| p.coefficients.iter().map(|c| c.frequency_ratio).collect()).unwrap_or_default();
        for (panel, (label, scale, stiffness)) in
            panels.iter().zip([("K [MN/m]", 1e-6, true), ("B [kN s/m]", 1e-3, false)])
        {
            let value = |p: &Point, r: usize, term: usize| {
                let c = &p.coefficients[r];
                let m = if stiffness { c.stiffness } else { c.damping };
                m[term / 2][term % 2] * scale
            };
            // Cross terms only where they matter (> 5 % of the largest synchronous term).
            let sync_index = ratios.iter().position(|&r| r == 1.0).unwrap_or(0);
            let largest = points
                .iter()
                .flat_map(|p| (0..4).map(move |t| (p, t)))
                .map(|(p, t)| value(p, sync_index, t).abs())
                .fold(0.0, f64::max);
            let significant = |term: usize| {
                term == 0 || term == 3 || points.iter().any(|p| value(p, sync_index, term).abs() > 0.05 * largest)
            };
            // (name, colour, dash length (0 = solid), points)
            let mut series: Vec<(String, RGBColor, u32, Vec<(f64, f64)>)> = Vec::new();
            let mut dash = 2;
            for (r, &ratio) in ratios.iter().enumerate() {
                let sync = ratio == 1.0;
                for term in (0..4).filter(|&t| significant(t) && (sync || t == 0 || t == 3)) {
                    let pts: Vec<(f64, f64)> =
                        points.iter().map(|p| (p.operating.speed_rpm, value(p, r, term))).collect();
                    let letter = if stiffness { "k" } else { "b" };
                    let name = if sync {
                        format!("{letter}{} synchronous", TERMS[term])
                    } else {
                        format!("{letter}{} at ω/Ω = {ratio}", TERMS[term])
                    };
                    series.push((name, TERM_COLOURS[term], if sync { 0 } else { dash }, pts));
                }
                if !sync {
                    dash += 3;
                }
            }
            let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
            for (_, _, _, pts) in &series {
                for &(_, v) in pts {
                    lo = lo.min(v);
                    hi = hi.max(v);
                }
            }
            if !(lo < hi) {
                lo -= 1.0;
                hi += 1.0;
            }
            let pad = 0.05 * (hi - lo);
            let labels: Vec<String> = series.iter().map(|s| s.0.clone()).collect();
            let (corner, top) = place_legend(
                plot_area(panel.dim_in_pixel(), 40, 60, 12, false),
                &labels,
                series.iter().map(|s| s.3.as_slice()),
                (lo_rpm - 0.02 * span, hi_rpm + 0.02 * span),
                (lo - pad, hi + pad),
            );
            let mut chart = ChartBuilder::on(panel)
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(60)
                .build_cartesian_2d((lo_rpm - 0.02 * span)..(hi_rpm + 0.02 * span), (lo - pad)..top)?;
            chart
                .configure_mesh()
                .x_desc("speed [rpm]")
                .y_desc(label)
                .x_label_formatter(&|v| format!("{v:.0}"))
                .y_label_formatter(&|v| format!("{v:.0}"))
                .draw()?;
            for (name, c, dash, pts) in series {
                if dash == 0 {
                    chart
                        .draw_series(LineSeries::new(pts, c.stroke_width(2)))?
                        .label(name)
                        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2)));
                } else {
                    chart.draw_series(DashedLineSeries::new(pts, dash, 3, c.stroke_width(1)))?.label(name).legend(
                        move |(x, y)| DashedPathElement::new(vec![(x, y), (x + 18, y)], dash, 3, c.stroke_width(1)),
                    );
                }
            }
            chart
                .configure_series_labels()
                .position(corner)
                .background_style(WHITE.mix(0.8))
                .border_style(INK)
                .draw()?;
        }
        root.present()?;
        Ok(())
    };
    draw().map_err(|e| format!("--plot {}: {e}", path.display()))
}

/// The unbalance response against speed (Bode plot): 0-peak amplitude [µm] of each station in
/// its own panel (the journal's is often a small fraction of the disk's), then the phase lags
/// behind the unbalance [deg]; x solid, y dashed, journal and disk in their own colours.
pub fn bode_svg(
    path: &Path,
    title: &str,
    journal: &[(f64, super::unbalance::Response)],
    disk: Option<&[(f64, super::unbalance::Response)]>,
) -> Result<(), String> {
    type Series<'a> = (&'a str, RGBColor, &'a [(f64, super::unbalance::Response)]);
    let draw = || -> Result<(), Box<dyn std::error::Error>> {
        let stations: Vec<Series> = std::iter::once(("journal", rgb(tiltpad::palette::JOURNAL), journal))
            .chain(disk.map(|d| ("disk", rgb(tiltpad::palette::DISK), d)))
            .collect();
        let height = 300 * (stations.len() as u32 + 1) + 40;
        let root = SVGBackend::new(path, (900, height)).into_drawing_area();
        root.fill(&WHITE)?;
        let root = root.titled(title, ("sans-serif", 18))?;
        let panels = root.split_evenly((stations.len() + 1, 1));
        let rpm: Vec<f64> = journal.iter().map(|p| p.0).collect();
        let (lo_rpm, hi_rpm) =
            (rpm.iter().cloned().fold(f64::INFINITY, f64::min), rpm.iter().cloned().fold(0.0, f64::max));
        let span = (hi_rpm - lo_rpm).max(1.0);
        for (k, panel) in panels.iter().enumerate() {
            let phase = k == stations.len();
            let shown: Vec<&Series> = if phase { stations.iter().collect() } else { vec![&stations[k]] };
            let value = |r: &super::unbalance::Response, y: bool| match (phase, y) {
                (false, false) => r.x_amplitude * 1e6,
                (false, true) => r.y_amplitude * 1e6,
                (true, false) => r.x_lag_deg,
                (true, true) => r.y_lag_deg,
            };
            let (lo, mut hi) = if phase { (0.0f64, 360.0f64) } else { (0.0, f64::NEG_INFINITY) };
            if !phase {
                for (_, _, pts) in &shown {
                    for (_, r) in pts.iter() {
                        hi = hi.max(value(r, false)).max(value(r, true));
                    }
                }
                hi *= 1.08;
            }
            if !(hi > lo) {
                hi = lo + 1.0;
            }
            let label = if phase {
                "phase lag of the 1x response behind the unbalance [deg]".to_string()
            } else {
                format!("{} amplitude, 0-peak [µm]", shown[0].0)
            };
            let mut labels = Vec::new();
            let mut lines: Vec<Vec<(f64, f64)>> = Vec::new();
            for (name, _, pts) in &shown {
                for axis in [false, true] {
                    labels.push(format!("{name} x"));
                    lines.push(pts.iter().map(|(w, r)| (*w, value(r, axis))).collect());
                }
            }
            let (corner, top) = place_legend(
                plot_area(panel.dim_in_pixel(), 40, 70, 12, false),
                &labels,
                lines.iter().map(Vec::as_slice),
                (lo_rpm - 0.02 * span, hi_rpm + 0.02 * span),
                (lo, hi),
            );
            // The phase keeps its 0–360° axis.
            let hi = if phase { hi } else { top };
            let mut chart = ChartBuilder::on(panel)
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(70)
                .build_cartesian_2d((lo_rpm - 0.02 * span)..(hi_rpm + 0.02 * span), lo..hi)?;
            let y_extent = hi - lo;
            chart
                .configure_mesh()
                .x_desc("speed [rpm]")
                .y_desc(label)
                .x_label_formatter(&|v| format!("{v:.0}"))
                .y_label_formatter(&|v| {
                    super::text::fixed(
                        *v,
                        if y_extent >= 10.0 {
                            0
                        } else if y_extent >= 1.0 {
                            1
                        } else {
                            3
                        },
                    )
                })
                .draw()?;
            for (name, c, pts) in shown {
                let c = *c;
                let xs: Vec<(f64, f64)> = pts.iter().map(|(w, r)| (*w, value(r, false))).collect();
                let ys: Vec<(f64, f64)> = pts.iter().map(|(w, r)| (*w, value(r, true))).collect();
                chart
                    .draw_series(LineSeries::new(xs, c.stroke_width(2)))?
                    .label(format!("{name} x"))
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2)));
                chart
                    .draw_series(DashedLineSeries::new(ys, 6, 3, c.stroke_width(2)))?
                    .label(format!("{name} y"))
                    .legend(move |(x, y)| DashedPathElement::new(vec![(x, y), (x + 18, y)], 6, 3, c.stroke_width(2)));
            }
            chart
                .configure_series_labels()
                .position(corner)
                .background_style(WHITE.mix(0.8))
                .border_style(INK)
                .draw()?;
        }
        root.present()?;
        Ok(())
    };
    draw().map_err(|e| format!("--plot {}: {e}", path.display()))
}
