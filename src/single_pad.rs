//! The single-pad, two-DOF view of Wagner & Allaire (2022): journal motion X along the pivot
//! line and pad tilt θ, the tangential journal DOF ignored. With Z = K + iωB,
//!
//! `K_eff(ω) = K_XX − (N_r D_r + ω² N_i B_θθ)/(D_r² + ω² B_θθ²)`,
//! `B_eff(ω) = B_XX − (N_i D_r − N_r B_θθ)/(D_r² + ω² B_θθ²)`,
//! `N_r = K_Xθ K_θX − ω² B_Xθ B_θX`, `N_i = K_Xθ B_θX + B_Xθ K_θX`, `D_r = K_θθ − ω² Iθ`.
//!
//! The frequency dependency lives entirely in the coupling terms K_Xθ, K_θX, B_Xθ, B_θX:
//! without them K_eff = K_XX and B_eff = B_XX at every ω.

use crate::film::PadCoefficients;
use crate::reduction::{C64, series};

/// The 2×2 pad film coefficients in (X along the pivot line, θ = pad tilt).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwoDofPad {
    pub kxx: f64,
    pub kxt: f64,
    pub ktx: f64,
    pub ktt: f64,
    pub bxx: f64,
    pub bxt: f64,
    pub btx: f64,
    pub btt: f64,
    /// Pad inertia Iθ about the pivot [kg m²].
    pub inertia: f64,
}

impl TwoDofPad {
    /// Project a pad's (x, y, δ, ξ) film matrices onto its pivot line.
    pub fn from_pad(c: &PadCoefficients, pivot_angle: f64, inertia: f64) -> Self {
        let (s, co) = pivot_angle.sin_cos();
        let proj = |m: &nalgebra::Matrix4<f64>| {
            let xx = co * co * m[(0, 0)] + co * s * (m[(0, 1)] + m[(1, 0)]) + s * s * m[(1, 1)];
            let xt = co * m[(0, 2)] + s * m[(1, 2)];
            let tx = co * m[(2, 0)] + s * m[(2, 1)];
            (xx, xt, tx, m[(2, 2)])
        };
        let (kxx, kxt, ktx, ktt) = proj(&c.stiffness);
        let (bxx, bxt, btx, btt) = proj(&c.damping);
        TwoDofPad { kxx, kxt, ktx, ktt, bxx, bxt, btx, btt, inertia }
    }

    /// The same pad with the journal–tilt coupling removed.
    pub fn uncoupled(&self) -> Self {
        TwoDofPad { kxt: 0.0, ktx: 0.0, bxt: 0.0, btx: 0.0, ..*self }
    }

    /// Effective stiffness and damping (K_eff, B_eff) at whirl frequency ω [rad/s].
    pub fn effective(&self, omega: f64) -> (f64, f64) {
        let w2 = omega * omega;
        let nr = self.kxt * self.ktx - w2 * self.bxt * self.btx;
        let ni = self.kxt * self.btx + self.bxt * self.ktx;
        let dr = self.ktt - w2 * self.inertia;
        let den = dr * dr + w2 * self.btt * self.btt;
        (self.kxx - (nr * dr + w2 * ni * self.btt) / den, self.bxx - (ni * dr - nr * self.btt) / den)
    }

    /// Effective coefficients of the film in series with a pivot of stiffness `kpiv` (impedances
    /// combine, not springs): (Re Z, Im Z / ω).
    pub fn with_pivot(&self, omega: f64, kpiv: f64) -> (f64, f64) {
        let (k, b) = self.effective(omega);
        let z = series(C64::new(k, omega * b), C64::new(kpiv, 0.0));
        (z.re, z.im / omega)
    }
}
