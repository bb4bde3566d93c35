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
