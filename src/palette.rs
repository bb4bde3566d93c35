//! The colours a model and a pad are drawn in, the same in every plot tiltpad makes (SVG and
//! Rerun), so that a reader who learnt them in one sees the same in the other. Chosen to read
//! on both a white page and Rerun's dark background, and to stay apart for red–green colour
//! blindness (orange, blue and a bluish green, after Okabe & Ito's palette).

use crate::dynamics::ModelKind;

/// RGB of a bearing model's traces.
pub fn model_colour(kind: ModelKind) -> [u8; 3] {
    match kind {
        ModelKind::Nonlinear => [230, 120, 0],
        ModelKind::Kc => [70, 150, 230],
        ModelKind::Synchronous => [0, 170, 120],
        // Okabe & Ito's vermillion: near the nonlinear model it approximates, still apart.
        ModelKind::Tabulated => [213, 94, 0],
    }
}

/// The short name a model carries in legends.
pub fn model_name(kind: ModelKind) -> &'static str {
    match kind {
        ModelKind::Nonlinear => "nonlinear",
        ModelKind::Kc => "KC",
        ModelKind::Synchronous => "synchronous",
        ModelKind::Tabulated => "tabulated",
    }
}

/// RGB of pad `k` (0-based) where pads are told apart by colour (one model's pad tilts).
pub fn pad_colour(k: usize) -> [u8; 3] {
    // Apart from the three model colours: yellow, pink, grey, purple, brown, ...
    const PADS: [[u8; 3]; 8] = [
        [240, 228, 66],
        [204, 121, 167],
        [175, 175, 175],
        [150, 110, 220],
        [170, 110, 60],
        [255, 170, 200],
        [120, 200, 235],
        [210, 210, 130],
    ];
    PADS[k % PADS.len()]
}

/// RGB of the rotor stations in the time plots: the journal and the disk of a Jeffcott rotor
/// (Okabe & Ito's blue and vermillion). Axes are told apart by the line (x solid, y dashed), so
/// that a colour means the same station in every panel.
pub const JOURNAL: [u8; 3] = [0, 114, 178];
pub const DISK: [u8; 3] = [213, 94, 0];

/// RGB of the coefficient terms xx, xy, yx, yy in the coefficient plots (Okabe & Ito's blue,
/// reddish purple, sky blue and vermillion: the direct terms the two strongest).
pub const TERMS: [[u8; 3]; 4] = [[0, 114, 178], [204, 121, 167], [86, 180, 233], [213, 94, 0]];

/// Neutral ink: axes, frames, the minimum film and reference lines.
pub const INK: [u8; 3] = [0, 0, 0];

/// Every colour an SVG plot of the command line may use (the tests hold the plots to it),
/// besides the white page.
pub fn svg_colours() -> Vec<[u8; 3]> {
    let mut c = vec![JOURNAL, DISK, INK];
    c.extend(TERMS);
    c.extend([ModelKind::Nonlinear, ModelKind::Kc, ModelKind::Synchronous].map(model_colour));
    c
}
