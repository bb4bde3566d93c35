//! Pad deformation and hot clearances (the `thermal.pad_deformation` model, stated in
//! docs/theory.md, "Pad deformation and hot clearances").
//!
//! Each pad is a **curved beam** (thin-beam theory, bending only: no shear, no hoop stretching,
//! no through-thickness compression) whose axis is the circle of radius ρ = Rp + t/2, **clamped at
//! its pivot** (the pivot line holds it in position and in rotation; the pad's tilt is the
//! equilibrium's unknown, not the beam's). Both halves are cantilevers from the pivot. A decrease
//! κ(φ) of the axis' curvature at the angle φ' from the pivot moves the surface at φ away from the
//! journal by (small rotations of rigid cross-sections)
//!
//! `w(φ) = ρ² ∫₀^φ κ(φ') sin(φ − φ') dφ'`  (mirrored for φ < 0).
//!
//! - **Elastic bending** (Timoshenko, Strength of Materials I, §§ 81–84; Roark's Formulas, 8th ed.,
//!   Table 9.3, without its shear and hoop-stretch factors): κ = M / (E' I), E' = E / (1 − ν²)
//!   (a pad much wider than thick bends as a plate in cylindrical bending), I = L t³ / 12, and M the
//!   moment of the film pressure on the part of the pad beyond φ': the film's line load f [N/rad]
//!   acts along radii, so its moment arm about the axis point at φ' is ρ sin |φ'' − φ'|.
//! - **Thermal bow** (Timoshenko & Goodier, Theory of Elasticity, § 153; Boley & Weiner § 9):
//!   a temperature difference ΔT between the pad's surface and its back (the linear profile with
//!   the same first moment as the conduction field) decreases the curvature freely by α ΔT / t.
//! - **Free expansion** at the pad's mean temperature T_m: the pad grows homothetically about its
//!   pivot, the surface at φ moving outward by α (T_m − T_ref) (Rp − Rpiv cos φ), Rpiv = Rp + t
//!   (inward by α ΔT t at the pivot; the arc opens towards its edges).
//! - **Journal and shell**: the journal grows radially by α_j (T_j − T_ref) R, the shell (pad
//!   carrier) by α_s (T_shell − T_ref) Rpiv, which moves the pivot outward: the film gains
//!   u_s cos φ. A journal, pads and shell of one material at one temperature then scale the whole
//!   film by 1 + α ΔT (the homothety a free thermal expansion must be).
//!
//! The sum is the film's deformation term ([`crate::film::PadFilm::set_deformation`]).

use crate::lubricant::Deformation;

/// A pad as a beam: its surface radius Rp = R + Cp, radial thickness and axial length [m].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PadBeam {
    pub surface_radius: f64,
    pub thickness: f64,
    pub length: f64,
}

impl PadBeam {
    /// Radius of the beam's axis ρ = Rp + t/2 [m].
    pub fn axis_radius(&self) -> f64 {
        self.surface_radius + 0.5 * self.thickness
    }

    /// The pivot's radius Rp + t [m].
    pub fn pivot_radius(&self) -> f64 {
        self.surface_radius + self.thickness
    }

    /// Bending stiffness E' I of the whole pad [N m²].
    pub fn bending_stiffness(&self, d: &Deformation) -> f64 {
        d.elastic_modulus / (1.0 - d.poisson_ratio * d.poisson_ratio) * self.length * self.thickness.powi(3) / 12.0
    }
}

/// The linear interpolant of the samples (xs ascending) at x (constant beyond the ends).
fn interp(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    let n = xs.len();
    if x <= xs[0] {
        return ys[0];
    }
    if x >= xs[n - 1] {
        return ys[n - 1];
    }
    let i = xs.partition_point(|&v| v <= x).max(1);
    let w = (x - xs[i - 1]) / (xs[i] - xs[i - 1]);
    ys[i - 1] + w * (ys[i] - ys[i - 1])
}

/// ∫_a^b g(x) k(x) dx for the linear interpolant g of the samples, by the trapezoid rule on the
/// samples inside (a, b) and both ends (a ≤ b).
fn integrate(xs: &[f64], ys: &[f64], a: f64, b: f64, kernel: impl Fn(f64) -> f64) -> f64 {
    let mut prev = (a, interp(xs, ys, a) * kernel(a));
    let mut sum = 0.0;
    for (&x, &y) in xs.iter().zip(ys) {
        if x > a && x < b {
            let cur = (x, y * kernel(x));
            sum += 0.5 * (cur.0 - prev.0) * (cur.1 + prev.1);
            prev = cur;
        }
    }
    let end = (b, interp(xs, ys, b) * kernel(b));
    sum + 0.5 * (end.0 - prev.0) * (end.1 + prev.1)
}

/// Outward displacement w [m] of the surface at the angles `at` (from the pivot, signed [rad]) of a
/// beam with axis radius `rho` clamped at φ = 0, whose curvature decreases by the linear
/// interpolant of `kappa` [1/m] at the ascending angles `phi` (see the module docs). Each half is
/// integrated on its own samples (one at the pivot itself is left out), its value at the pivot
/// extrapolated from its two nearest (the two halves' bending moments differ there: κ jumps).
pub fn bending(rho: f64, phi: &[f64], kappa: &[f64], at: &[f64]) -> Vec<f64> {
    let side = |positive: bool| -> (Vec<f64>, Vec<f64>) {
        let mut pts: Vec<(f64, f64)> = phi
            .iter()
            .zip(kappa)
            .filter(|(x, _)| if positive { **x > 0.0 } else { **x < 0.0 })
            .map(|(x, k)| (x.abs(), *k))
            .collect();
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        let at_pivot = match pts.len() {
            0 => 0.0,
            1 => pts[0].1,
            _ => {
                let ((x0, k0), (x1, k1)) = (pts[0], pts[1]);
                k0 - x0 * (k1 - k0) / (x1 - x0)
            }
        };
        std::iter::once((0.0, at_pivot)).chain(pts).unzip()
    };
    let (pos, neg) = (side(true), side(false));
    at.iter()
        .map(|&x| {
            let (xs, ks) = if x >= 0.0 { &pos } else { &neg };
            let a = x.abs();
            rho * rho * integrate(xs, ks, 0.0, a, |t| (a - t).sin())
        })
        .collect()
}

/// The moment [N m] that opens the pad at each of the angles `phi` (ascending, from the pivot,
/// the pad's edges first and last): the line load `load` [N/rad] (outward, at `phi`) on the part
/// beyond, about the axis point there.
pub fn opening_moment(rho: f64, phi: &[f64], load: &[f64]) -> Vec<f64> {
    let (lo, hi) = (phi[0], phi[phi.len() - 1]);
    phi.iter()
        .map(|&x| {
            if x >= 0.0 {
                rho * integrate(phi, load, x, hi, |t| (t - x).sin())
            } else {
                rho * integrate(phi, load, lo, x, |t| (x - t).sin())
            }
        })
        .collect()
}

/// A pad's thermal and mechanical state: at the ascending angles `phi` from the pivot (its edges
/// first and last), the film's outward line load [N/rad] and the surface-minus-back temperature
/// difference [K]; and its mean temperature [°C].
pub struct PadState<'a> {
    pub phi: &'a [f64],
    pub load: &'a [f64],
    pub gradient: &'a [f64],
    pub mean_temperature: f64,
}

/// The parts of a pad's surface displacement (outward, away from the journal) [m] at some angles.
#[derive(Debug, Clone, Default)]
pub struct Displacement {
    /// Thermal bow.
    pub bow: Vec<f64>,
    /// Elastic bending.
    pub elastic: Vec<f64>,
    /// Free expansion about the pivot.
    pub expansion: Vec<f64>,
}

impl Displacement {
    /// The pad's own total at point i.
    pub fn total(&self, i: usize) -> f64 {
        self.bow[i] + self.elastic[i] + self.expansion[i]
    }
}

/// The pad's surface displacement at the angles `at` from its pivot.
pub fn pad_displacement(beam: &PadBeam, d: &Deformation, s: &PadState, at: &[f64]) -> Displacement {
    let rho = beam.axis_radius();
    let thermal: Vec<f64> = s.gradient.iter().map(|g| d.pad_expansion * g / beam.thickness).collect();
    let ei = beam.bending_stiffness(d);
    let elastic: Vec<f64> = opening_moment(rho, s.phi, s.load).iter().map(|m| m / ei).collect();
    let grow = d.pad_expansion * (s.mean_temperature - d.reference_temperature);
    Displacement {
        bow: bending(rho, s.phi, &thermal, at),
        elastic: bending(rho, s.phi, &elastic, at),
        expansion: at.iter().map(|x| grow * (beam.surface_radius - beam.pivot_radius() * x.cos())).collect(),
    }
}

/// A pad's film deformation term Δh [m] at the angles `at` from its pivot, with the journal at
/// `tj` [°C] (radius `r`): the shell's growth u_s cos φ, less the journal's u_j, plus the pad's own
/// displacement; and that displacement's parts.
pub fn film_deformation(
    beam: &PadBeam,
    d: &Deformation,
    s: &PadState,
    r: f64,
    tj: f64,
    at: &[f64],
) -> (Vec<f64>, Displacement) {
    let disp = pad_displacement(beam, d, s, at);
    let (us, uj) = (shell_growth(d, beam.pivot_radius()), journal_growth(d, r, tj));
    let dh = at.iter().enumerate().map(|(i, x)| us * x.cos() - uj + disp.total(i)).collect();
    (dh, disp)
}

/// The journal's radial growth [m] at temperature `tj` [°C], radius `r`.
pub fn journal_growth(d: &Deformation, r: f64, tj: f64) -> f64 {
    d.journal_expansion * (tj - d.reference_temperature) * r
}

/// The shell's radial growth at the pivots [m], pivot radius `rpiv`.
pub fn shell_growth(d: &Deformation, rpiv: f64) -> f64 {
    d.shell_expansion * (d.shell_temperature - d.reference_temperature) * rpiv
}

/// The surface-minus-back temperature difference of the linear profile with the same first
/// moment as `t` (surface first, back last, equally spaced, an even number of intervals):
/// ΔT = (12 / t²) ∫ T (y − t/2) dy with y from the back (Simpson's rule, exact for a cubic); and
/// the mean.
pub fn through_thickness(t: &[f64]) -> (f64, f64) {
    let nr = t.len() - 1;
    let w = |j: usize| {
        if j == 0 || j == nr {
            1.0
        } else if j % 2 == 1 {
            4.0
        } else {
            2.0
        }
    };
    let (mut m0, mut m1) = (0.0, 0.0);
    for (j, v) in t.iter().enumerate() {
        // y / t from the back.
        let y = 1.0 - j as f64 / nr as f64;
        m0 += w(j) * v;
        m1 += w(j) * v * (y - 0.5);
    }
    let scale = 1.0 / (3.0 * nr as f64);
    (12.0 * m1 * scale, m0 * scale)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_linear_profile_is_its_own_difference() {
        let t: Vec<f64> = (0..=8).map(|j| 60.0 - 10.0 * j as f64 / 8.0).collect();
        let (dt, mean) = through_thickness(&t);
        assert!((dt - 10.0).abs() < 1e-12 && (mean - 55.0).abs() < 1e-12, "{dt} {mean}");
    }
}
