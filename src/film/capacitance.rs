//! Swift–Stieber cavitation of a few nodes as a low-rank correction of the modal solve.
//!
//! A loaded pad usually cavitates at a handful of nodes. With the cavitated set C, the constrained
//! problem is `A p = b + E λ`, `p_C = 0`, where E holds the (mirror-symmetric) point sources at
//! C and λ = (A p − b)_C are the complementarity multipliers. With G = A⁻¹ applied by the axial
//! modes, `λ = −S⁻¹ (G b)_C` with the capacitance matrix `S = (G E)_C` (|C| × |C|). Each column
//! of G E is one modal solve with a point source, so a step costs |C| fast solves instead of a
//! banded factorisation. The primal–dual active-set update is the same as in [`super::lcp`];
//! above [`MAX_NODES`] cavitated nodes the banded path takes over.

use super::{PadFilm, modal};

/// Largest cavitated set handled by the capacitance method.
pub(super) const MAX_NODES: usize = 48;

/// Work storage of the capacitance method (allocated once per pad).
#[derive(Clone)]
pub(super) struct Capacitance {
    /// Node indices r = i·m + j − 1 of the cavitated set.
    pub nodes: Vec<usize>,
    /// Modal amplitudes of G E, `[c·m·n + i·m + k]`.
    pub green: Vec<f64>,
    /// Point-source weights of one source, per mode.
    weights: Vec<f64>,
    /// LU factors of S (row-major, `MAX_NODES` stride) and row permutation.
    pub lu: Vec<f64>,
    pub perm: Vec<usize>,
    pub rhs: Vec<f64>,
    /// Unconstrained (full-film) modal amplitudes of the static solve.
    pub free_modes: Vec<f64>,
    pub free_field: Vec<f64>,
    /// Unconstrained perturbation amplitudes.
    pub pert_free: Vec<f64>,
}

impl Capacitance {
    pub fn new(n: usize, m: usize) -> Self {
        Capacitance {
            nodes: Vec::with_capacity(MAX_NODES),
            green: vec![0.0; MAX_NODES * m * n],
            weights: vec![0.0; m],
            lu: vec![0.0; MAX_NODES * MAX_NODES],
            perm: vec![0; MAX_NODES],
            rhs: vec![0.0; MAX_NODES],
            free_modes: vec![0.0; m * n],
            free_field: vec![0.0; n * m],
            pert_free: vec![0.0; m * n],
        }
    }
}

/// Outcome of the capacitance iteration.
pub(super) enum Outcome {
    Converged {
        steps: usize,
    },
    /// The cavitated set grew beyond [`MAX_NODES`]: `cavitated` holds the last set.
    TooLarge,
}

impl PadFilm {
    /// Modal amplitude of a unit mirror-symmetric point source at half-pad row j (1..=m) in mode k.
    #[inline]
    fn point_source(&self, k: usize, j: usize) -> f64 {
        let nz = 2 * self.grid.m;
        let pair = if j == self.grid.m { 1.0 } else { 2.0 };
        2.0 / nz as f64 * pair * self.grid.sines[k * self.grid.m + j - 1]
    }

    /// Value at node r of a modal field.
    #[inline]
    fn value_at(&self, modes: &[f64], r: usize) -> f64 {
        let m = self.grid.m;
        modal::value_at(m, modes, &self.grid.sines, r / m, r % m)
    }

    /// Build G E and the LU factors of S for the current cavitated set.
    fn factor_capacitance(&mut self) -> bool {
        let (n, m) = (self.grid.n, self.grid.m);
        let nc = self.last.cap.nodes.len();
        for c in 0..nc {
            let r = self.last.cap.nodes[c];
            let (i, j) = (r / m, r % m + 1);
            for k in 0..m {
                self.last.cap.weights[k] = self.point_source(k, j);
            }
            let out = &mut self.last.cap.green[c * m * n..(c + 1) * m * n];
            modal::solve_point(
                m,
                &self.last.a_face,
                self.grid.inv_dt2,
                &self.last.inv_d,
                i,
                &self.last.cap.weights,
                out,
            );
        }
        // S[a][c] = value of source c's field at node a.
        for a in 0..nc {
            let ra = self.last.cap.nodes[a];
            for c in 0..nc {
                let g = &self.last.cap.green[c * m * n..(c + 1) * m * n];
                let v = self.value_at(g, ra);
                self.last.cap.lu[a * MAX_NODES + c] = v;
            }
        }
        lu_factor(&mut self.last.cap.lu, &mut self.last.cap.perm, nc, MAX_NODES)
    }

    /// Constrained modal amplitudes `out = free + Σ λ_c G e_c` with λ such that `out` equals
    /// `bound` at the cavitated nodes; returns λ in `cap.rhs`.
    fn capacitance_correct(&mut self, free: &[f64], out: &mut [f64], bound: f64) {
        let (n, m) = (self.grid.n, self.grid.m);
        let nc = self.last.cap.nodes.len();
        for a in 0..nc {
            self.last.cap.rhs[a] = bound - self.value_at(free, self.last.cap.nodes[a]);
        }
        lu_solve(&self.last.cap.lu, &self.last.cap.perm, nc, MAX_NODES, &mut self.last.cap.rhs);
        out.copy_from_slice(free);
        for c in 0..nc {
            let l = self.last.cap.rhs[c];
            let g = &self.last.cap.green[c * m * n..(c + 1) * m * n];
            for (o, gv) in out.iter_mut().zip(g) {
                *o += l * gv;
            }
        }
    }

    /// Primal–dual active-set iteration on the capacitance system, starting from `cavitated`.
    /// On entry `modes`/`field` hold the full-film solution; on success they hold the constrained
    /// one, `p ≥ −flooded_margin` (the cavitation pressure; 0 but for flooded pads).
    pub(super) fn solve_capacitance(&mut self) -> Outcome {
        let (n, m) = (self.grid.n, self.grid.m);
        let bound = -self.properties.flooded_margin;
        self.last.cap.free_modes.copy_from_slice(&self.last.modes);
        self.last.cap.free_field.copy_from_slice(&self.last.field);
        let b_scale = self.last.rhs.iter().fold(0.0f64, |a, &b| a.max(b.abs())).max(f64::MIN_POSITIVE);
        for step in 0..100 {
            self.last.cap.nodes.clear();
            for (r, &c) in self.last.cavitated.iter().enumerate() {
                if c {
                    if self.last.cap.nodes.len() == MAX_NODES {
                        return Outcome::TooLarge;
                    }
                    self.last.cap.nodes.push(r);
                }
            }
            if !self.factor_capacitance() {
                return Outcome::TooLarge;
            }
            let free = std::mem::take(&mut self.last.cap.free_modes);
            let mut modes = std::mem::take(&mut self.last.modes);
            self.capacitance_correct(&free, &mut modes, bound);
            self.last.cap.free_modes = free;
            modal::to_field(m, &modes, &self.grid.sines, &mut self.last.field);
            self.last.modes = modes;
            // λ_c are the multipliers (A p − b) at the cavitated nodes, in units of the point
            // source: scale them like b for the sign test.
            let p_scale = self.last.field.iter().fold(0.0f64, |a, &v| a.max(v.abs())).max(f64::MIN_POSITIVE);
            let (tol_p, tol_w) = (1e-11 * p_scale, 1e-11 * b_scale);
            let mut changed = false;
            for (c, &r) in self.last.cap.nodes.iter().enumerate() {
                if self.last.cap.rhs[c] < -tol_w {
                    self.last.cavitated[r] = false;
                    changed = true;
                }
            }
            for r in 0..n * m {
                if !self.last.cavitated[r] && self.last.field[r] < bound - tol_p {
                    self.last.cavitated[r] = true;
                    changed = true;
                }
            }
            if !changed {
                for (p, &c) in self.last.field.iter_mut().zip(&self.last.cavitated) {
                    if c || *p < bound {
                        *p = bound;
                    }
                }
                return Outcome::Converged { steps: step + 1 };
            }
        }
        Outcome::TooLarge
    }

    /// Apply the cavitation constraint to a perturbation's modal amplitudes in place (p′_C = 0:
    /// the cavitation pressure does not move).
    pub(super) fn constrain_perturbation(&mut self, modes: &mut [f64]) {
        let mut free = std::mem::take(&mut self.last.cap.pert_free);
        free.copy_from_slice(modes);
        self.capacitance_correct(&free, modes, 0.0);
        self.last.cap.pert_free = free;
    }
}

/// In-place LU factorisation with partial pivoting of the leading `n × n` block of a row-major
/// matrix of row stride `s` (≤ [`MAX_NODES`]). Returns false if singular. Also the free-set
/// solver's ([`super::free_set`]).
pub(super) fn lu_factor(a: &mut [f64], perm: &mut [usize], n: usize, s: usize) -> bool {
    for (i, p) in perm.iter_mut().enumerate().take(n) {
        *p = i;
    }
    for col in 0..n {
        let (mut best, mut piv) = (0.0, col);
        for row in col..n {
            let v = a[row * s + col].abs();
            if v > best {
                best = v;
                piv = row;
            }
        }
        if !(best > 0.0) {
            return false;
        }
        if piv != col {
            for k in 0..n {
                a.swap(col * s + k, piv * s + k);
            }
            perm.swap(col, piv);
        }
        let d = a[col * s + col];
        for row in col + 1..n {
            let f = a[row * s + col] / d;
            a[row * s + col] = f;
            for k in col + 1..n {
                a[row * s + k] -= f * a[col * s + k];
            }
        }
    }
    true
}

/// Solve with the factors of [`lu_factor`] (row stride `s`); `x` holds b on entry.
pub(super) fn lu_solve(a: &[f64], perm: &[usize], n: usize, s: usize, x: &mut [f64]) {
    let mut y = [0.0; MAX_NODES];
    for i in 0..n {
        let mut v = x[perm[i]];
        for k in 0..i {
            v -= a[i * s + k] * y[k];
        }
        y[i] = v;
    }
    for i in (0..n).rev() {
        let mut v = y[i];
        for k in i + 1..n {
            v -= a[i * s + k] * x[k];
        }
        x[i] = v / a[i * s + i];
    }
}
