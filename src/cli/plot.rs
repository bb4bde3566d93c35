//! SVG plot of the coefficient ratios K(Λ)/K(1) and B(Λ)/B(1), as in the seed paper's figures.

use plotters::prelude::*;
use std::path::Path;

use crate::reduction::BearingCoefficients;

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
        let names = ["xx", "xy", "yx", "yy"];
        let colors = [RGBColor(31, 119, 180), RGBColor(44, 160, 44), RGBColor(148, 103, 189), RGBColor(214, 39, 40)];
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
            let mut chart = ChartBuilder::on(panel)
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(55)
                .build_cartesian_2d(0.0..xmax, (lo - pad)..(hi + pad))?;
            chart.configure_mesh().x_desc("Λ = ω/Ω").y_desc(label).draw()?;
            chart.draw_series(LineSeries::new(vec![(1.0, lo - pad), (1.0, hi + pad)], BLACK.mix(0.3)))?;
            for (k, pts) in series {
                let c = colors[k];
                chart
                    .draw_series(LineSeries::new(pts, c.stroke_width(2)))?
                    .label(format!("{}{}", if label.starts_with('K') { "k" } else { "b" }, names[k]))
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2)));
            }
            chart.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw()?;
        }
        root.present()?;
        Ok(())
    };
    draw().map_err(|e| format!("--plot {}: {e}", path.display()))
}
