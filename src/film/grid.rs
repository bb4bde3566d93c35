//! A pad's grid and the constants of its discrete Reynolds operator: built once per pad, never
//! changed by a solve.

use crate::flow::FlowModel;
use crate::geometry::{Bearing, Cavitation, PadGeometry};

/// The pad, its grid and the operator's constants.
#[derive(Clone)]
pub(super) struct PadGrid {
    pub pad: PadGeometry,
    /// sin θp, cos θp of the pivot angle (the film shape of every state needs them).
    pub pivot_sin_cos: (f64, f64),
    pub cavitation: Cavitation,
    pub flow: FlowModel,
    /// Interior nodes along the arc.
    pub n: usize,
    /// Axial unknowns on the half pad (= axial intervals / 2).
    pub m: usize,
    pub dtheta: f64,
    pub inv_dt2: f64,
    pub inv_dz2: f64,
    /// Axial trapezoid weight of a half-pad row (mid-plane row has half of it).
    pub dz: f64,
    /// L / R.
    pub l_over_r: f64,
    /// Journal radius R [m].
    pub radius: f64,
    pub cp: f64,
    pub rpiv: f64,
    /// μ R⁴ / Cp²: force per unit of ∫∫ p̄ dθ dz̄.
    pub force_scale: f64,
    /// μ R² / Cp²: pressure per unit p̄.
    pub pressure_scale: f64,
    pub node: Basis,
    pub face: Basis,
    /// Eigenvalue of −∂²/∂z̄² for each odd sine mode, its weight in a z-uniform load, and its
    /// axial integral; `sines[k·m + j − 1]` = sin(k' π j / nz), k' = 2k + 1.
    pub eig: Vec<f64>,
    pub beta: Vec<f64>,
    pub zeta: Vec<f64>,
    pub sines: Vec<f64>,
}

impl PadGrid {
    /// The grid of pad `index` of `bearing`.
    pub fn new(bearing: &Bearing, index: usize) -> Self {
        let pad = bearing.pads[index];
        let nt = bearing.grid.circumferential;
        let nz = bearing.grid.axial;
        let n = nt - 1;
        let m = nz / 2;
        let dtheta = pad.arc / nt as f64;
        let dz = bearing.length / bearing.radius / nz as f64;
        let lead = pad.leading_edge();
        let node = Basis::new(&pad, (1..nt).map(|i| lead + i as f64 * dtheta));
        let face = Basis::new(&pad, (0..nt).map(|f| lead + (f as f64 + 0.5) * dtheta));
        let mut eig = vec![0.0; m];
        let mut beta = vec![0.0; m];
        let mut zeta = vec![0.0; m];
        let mut sines = vec![0.0; m * m];
        for k in 0..m {
            let kk = (2 * k + 1) as f64;
            let half = kk * std::f64::consts::PI / (2.0 * nz as f64);
            eig[k] = 4.0 * half.sin().powi(2) / (dz * dz);
            let cot = half.cos() / half.sin();
            beta[k] = 2.0 / nz as f64 * cot;
            zeta[k] = dz * cot;
            for j in 1..=m {
                sines[k * m + j - 1] = (kk * std::f64::consts::PI * j as f64 / nz as f64).sin();
            }
        }
        let mu = bearing.viscosity;
        let r = bearing.radius;
        let cp = bearing.clearance;
        PadGrid {
            pad,
            pivot_sin_cos: pad.pivot_angle.sin_cos(),
            cavitation: bearing.cavitation,
            flow: bearing.flow_model(),
            n,
            m,
            dtheta,
            inv_dt2: 1.0 / (dtheta * dtheta),
            inv_dz2: 1.0 / (dz * dz),
            dz,
            l_over_r: bearing.length / bearing.radius,
            radius: r,
            cp,
            rpiv: bearing.pivot_radius(),
            force_scale: mu * r.powi(4) / (cp * cp),
            pressure_scale: mu * r * r / (cp * cp),
            node,
            face,
            eig,
            beta,
            zeta,
            sines,
        }
    }
}

/// Trigonometric basis of the film thickness at a set of grid points.
#[derive(Clone)]
pub(super) struct Basis {
    pub cos_t: Vec<f64>,
    pub sin_t: Vec<f64>,
    pub cos_p: Vec<f64>,
    pub sin_p: Vec<f64>,
}

impl Basis {
    pub fn new(pad: &PadGeometry, thetas: impl Iterator<Item = f64>) -> Self {
        let mut b = Basis { cos_t: vec![], sin_t: vec![], cos_p: vec![], sin_p: vec![] };
        for t in thetas {
            b.cos_t.push(t.cos());
            b.sin_t.push(t.sin());
            b.cos_p.push((t - pad.pivot_angle).cos());
            b.sin_p.push((t - pad.pivot_angle).sin());
        }
        b
    }

    /// ∂h̄/∂q for q = x, y, δ, ξ at point k (per metre / per radian).
    #[inline]
    pub fn dh(&self, k: usize, dof: usize, cp: f64, rpiv: f64) -> f64 {
        match dof {
            0 => -self.cos_t[k] / cp,
            1 => -self.sin_t[k] / cp,
            2 => -rpiv / cp * self.sin_p[k],
            _ => self.cos_p[k] / cp,
        }
    }
}
