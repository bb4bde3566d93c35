//! Frequency-dependent condensation of the pad DOFs onto the journal (the KC pad-assembly method).
//!
//! Impedance of a pad at whirl frequency ω in q = (x, y, δ, ξ):
//! `Z(ω) = K + iωB − ω² M_p`, with the pad inertia Ip on δδ and the pad mass on ξξ, and the
//! pivot stiffness added to ξξ. The pad DOFs p are condensed exactly:
//! `Z_eff = Z_jj − Z_jp Z_pp⁻¹ Z_pj`, summed over pads. The bearing's dynamic coefficients at ω
//! are `K(ω) = Re Z_eff`, `B(ω) = Im Z_eff / ω`; synchronous coefficients are those at ω = Ω.
//!
//! A pad whose whole film is cavitated carries no load and transmits nothing: its film matrices
//! are zero, its tilt is undetermined (see [`crate::equilibrium`]) and it is left out of the sum.

use nalgebra::{Complex, Matrix2, Matrix4};

use crate::film::PadCoefficients;

pub type C64 = Complex<f64>;

/// What the reduction needs to know about one pad at equilibrium.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PadDynamics {
    pub coefficients: PadCoefficients,
    /// The pad tilts (δ is a DOF).
    pub tilting: bool,
    /// Radial pivot stiffness [N/m] (ξ is a DOF when given and the pad tilts).
    pub pivot_stiffness: Option<f64>,
    /// Pad inertia about the pivot [kg m²].
    pub inertia: f64,
    /// Pad mass on the radial pivot DOF [kg].
    pub mass: f64,
    /// False when the pad's film is entirely cavitated.
    pub loaded: bool,
}

impl PadDynamics {
    /// Indices of the pad's own DOFs in q = (x, y, δ, ξ).
    fn pad_dofs(&self) -> &'static [usize] {
        match (self.tilting, self.pivot_stiffness.is_some()) {
            (false, _) => &[],
            (true, false) => &[2],
            (true, true) => &[2, 3],
        }
    }

    /// Full 4×4 impedance of the pad at whirl frequency `omega` (pivot and inertia included).
    pub fn impedance(&self, omega: f64) -> Matrix4<C64> {
        let k = &self.coefficients.stiffness;
        let b = &self.coefficients.damping;
        let mut z = Matrix4::from_fn(|r, c| C64::new(k[(r, c)], omega * b[(r, c)]));
        z[(2, 2)] -= C64::new(omega * omega * self.inertia, 0.0);
        if let Some(kp) = self.pivot_stiffness {
            z[(3, 3)] += C64::new(kp - omega * omega * self.mass, 0.0);
        }
        z
    }

    /// The pad's impedance condensed onto the journal DOFs (x, y).
    pub fn condensed(&self, omega: f64) -> Matrix2<C64> {
        if !self.loaded {
            return Matrix2::zeros();
        }
        condense(&self.impedance(omega), self.pad_dofs())
    }
}

/// Condense the DOFs `p` (indices ≥ 2) of a 4×4 impedance onto DOFs 0 and 1.
pub fn condense(z: &Matrix4<C64>, p: &[usize]) -> Matrix2<C64> {
    let zjj = Matrix2::new(z[(0, 0)], z[(0, 1)], z[(1, 0)], z[(1, 1)]);
    match *p {
        [] => zjj,
        [a] => Matrix2::from_fn(|r, c| zjj[(r, c)] - z[(r, a)] * z[(a, c)] / z[(a, a)]),
        [a, b] => {
            let det = z[(a, a)] * z[(b, b)] - z[(a, b)] * z[(b, a)];
            // Z_pp⁻¹ = [[z_bb, −z_ab], [−z_ba, z_aa]] / det
            let inv = [[z[(b, b)] / det, -z[(a, b)] / det], [-z[(b, a)] / det, z[(a, a)] / det]];
            let idx = [a, b];
            Matrix2::from_fn(|r, c| {
                let mut s = zjj[(r, c)];
                for (u, &pu) in idx.iter().enumerate() {
                    for (v, &pv) in idx.iter().enumerate() {
                        s -= z[(r, pu)] * inv[u][v] * z[(pv, c)];
                    }
                }
                s
            })
        }
        _ => unreachable!("a pad has at most two DOFs of its own"),
    }
}

/// Bearing impedance (2×2, bearing frame) at whirl frequency `omega` [rad/s].
pub fn reduce_at(pads: &[PadDynamics], omega: f64) -> Matrix2<C64> {
    pads.iter().fold(Matrix2::zeros(), |acc, p| acc + p.condensed(omega))
}

/// Two impedances in series (film and pivot): 1/Z = 1/Z₁ + 1/Z₂.
pub fn series(z1: C64, z2: C64) -> C64 {
    z1 * z2 / (z1 + z2)
}

/// Bearing stiffness and damping at one whirl frequency.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BearingCoefficients {
    /// Whirl frequency ω [rad/s].
    pub whirl: f64,
    /// Λ = ω / Ω.
    pub frequency_ratio: f64,
    /// K(ω) [N/m].
    pub stiffness: Matrix2<f64>,
    /// B(ω) [N s/m].
    pub damping: Matrix2<f64>,
}

impl BearingCoefficients {
    /// Coefficients at frequency ratio Λ for spin speed `spin` [rad/s]. At Λ = 0 the damping is
    /// the limit of Im Z/ω, taken at Λ = 1e-7.
    pub fn at_ratio(pads: &[PadDynamics], ratio: f64, spin: f64) -> Self {
        let omega = ratio * spin;
        let z = reduce_at(pads, omega);
        let (omega_b, zb) = if ratio.abs() < 1e-7 {
            let w = 1e-7 * spin;
            (w, reduce_at(pads, w))
        } else {
            (omega, z)
        };
        BearingCoefficients {
            whirl: omega,
            frequency_ratio: ratio,
            stiffness: z.map(|c| c.re),
            damping: zb.map(|c| c.im / omega_b),
        }
    }

    /// Dimensionless stiffness K̄ = K Cp / W.
    pub fn stiffness_dimensionless(&self, clearance: f64, load: f64) -> Matrix2<f64> {
        self.stiffness * (clearance / load)
    }

    /// Dimensionless damping B̄ = B Cp Ω / W.
    pub fn damping_dimensionless(&self, clearance: f64, load: f64, spin: f64) -> Matrix2<f64> {
        self.damping * (clearance * spin / load)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pad(k: [[f64; 4]; 4], b: [[f64; 4]; 4]) -> PadDynamics {
        PadDynamics {
            coefficients: PadCoefficients {
                stiffness: Matrix4::from_fn(|r, c| k[r][c]),
                damping: Matrix4::from_fn(|r, c| b[r][c]),
            },
            tilting: true,
            pivot_stiffness: None,
            inertia: 0.0,
            mass: 0.0,
            loaded: true,
        }
    }

    #[test]
    fn two_dof_condensation_is_the_schur_complement() {
        let p = pad(
            [[3.0, 0.5, 1.2, 0.0], [0.4, 2.0, 0.3, 0.0], [0.9, 0.2, 4.0, 0.0], [0.0; 4]],
            [[1.0, 0.1, 0.7, 0.0], [0.1, 0.8, 0.2, 0.0], [0.6, 0.3, 1.5, 0.0], [0.0; 4]],
        );
        let w = 0.7;
        let z = p.impedance(w);
        let zeff = p.condensed(w);
        let expect = z[(0, 0)] - z[(0, 2)] * z[(2, 0)] / z[(2, 2)];
        assert!((zeff[(0, 0)] - expect).norm() < 1e-14);
    }
}
