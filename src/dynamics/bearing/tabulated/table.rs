//! One pad's film loads tabulated over the three numbers they depend on.
//!
//! In the pad frame the film is h̄(φ) = 1 − a cos φ − b sin φ, and the right-hand side of the
//! discrete Reynolds equation is −6 (s₁ sin φ − s₂ cos φ) with s = (Ω κ a − 2 ḃ, Ω κ b + 2 ȧ)
//! ([`PadFilm::pad_kinematics`]). For a fixed operator (a, b and the speed, which enters only
//! through the turbulence factors) the complementarity problem of Swift–Stieber, Gümbel's clipping
//! and the full film are all positively homogeneous of degree one in the right-hand side, so the
//! pressure is |s| P(a, b, β), β = arg s, and with it the loads. Because every pressure acts
//! through the journal centre, a pad's loads are two numbers, the radial and tangential film
//! forces on the journal in the pad frame (f_r, f_t): the moment about the pivot is R_piv f_t and
//! the pivot load −f_r. The table holds f_r, f_t and the peak pressure per unit |s| over (a, b, β).
//!
//! Coordinates: (a, b) in polar form (r, ψ); with c(ψ) = max over the arc of cos(ψ − φ) the
//! minimum film is h̄_min = 1 − r c(ψ), so the radial coordinate u = ln(1 − r C) / ln f
//! (C = max(c, c₀), c₀ = (1 − f) / r_cap) runs from the centre (u = 0) to the film limit f
//! (u = 1) in equal steps of ln h̄_min, fine where the loads grow fastest. The tabulated values are
//! multiplied by h̄² (h̄ = 1 − r C), which takes out most of that growth. Catmull–Rom cubics in all
//! three coordinates (periodic in ψ and β) make the loads and their derivatives continuous: the
//! Jacobians the integrator uses are the exact derivatives of the interpolant.

use std::f64::consts::PI;

use crate::film::{FilmState, PadFilm, PadKinematics};

/// Grid of a pad table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TableGrid {
    /// Nodes over the direction ψ of (a, b) (periodic).
    pub direction: usize,
    /// Nodes from the centre to the film limit.
    pub radial: usize,
    /// Nodes over the direction β of the drive s (periodic).
    pub drive: usize,
}

impl Default for TableGrid {
    fn default() -> Self {
        TableGrid { direction: 96, radial: 32, drive: 72 }
    }
}

/// Largest |(a, b)| the table covers on directions pointing away from the pad (a film of up to
/// 1 + r_cap clearances at its far edge carries next to nothing).
const R_CAP: f64 = 2.5;

/// One pad's loads at a point with their derivatives with respect to (a, b, s₁, s₂).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct TableLoads {
    /// Film force on the journal, pad frame: radial (along the pivot line, outward) and
    /// tangential [N].
    pub fr: f64,
    pub ft: f64,
    pub max_pressure: f64,
    /// ∂(f_r, f_t)/∂(a, b, s₁, s₂).
    pub d_fr: [f64; 4],
    pub d_ft: [f64; 4],
}

/// A pad's tabulated loads.
#[derive(Debug, Clone)]
pub(crate) struct PadTable {
    grid: TableGrid,
    phi_lead: f64,
    phi_trail: f64,
    /// The film limit f of the table (fraction of Cp) and ln f.
    limit: f64,
    ln_limit: f64,
    c0: f64,
    /// (f_r, f_t, p_max) h̄² / |s| at node (ψ, u, β), β fastest.
    data: Vec<[f64; 3]>,
    /// The Couette term's discrete factor κ ([`PadFilm::couette_sinc`]).
    sinc: f64,
    /// Cells (ψ, u, β; β fastest) whose centre missed the bounds: solved exactly.
    poor: Vec<bool>,
    stated: ForceError,
    poor_cells: usize,
    /// The viscosity the nodes were solved at [Pa s], and the factor the loads are multiplied by:
    /// a laminar film's loads are proportional to the viscosity (its Reynolds equation is linear in
    /// μ), so one table serves every viscosity (`set_viscosity`).
    viscosity: f64,
    scale: f64,
}

/// A cell whose centre is off the exact force by more than this fraction of a loaded pad's
/// force is solved exactly instead.
///
/// Why 1 % and not less: the exact discrete film is itself rough at the 1e-3 level wherever
/// nodes cavitate (each node that changes state puts a small kink into the loads), so refining
/// the table does not shrink the set of cells above 1e-3: on the five-pad example, 20 % of the
/// cells of a 96 × 32 × 72 table were above it, 21 % of a 192 × 32 × 48 one and 24 % of a
/// 96 × 32 × 36 one. Above 1e-2 are 4.5 %.
pub const POOR_LOADED: f64 = 1e-2;
/// ... or by more than this fraction of the natural force on a lightly loaded pad.
pub const POOR_LIGHT: f64 = 1e-3;

/// `f(film, row)` for `rows` rows on `threads` threads (each with its own copy of the film), the
/// rows' values concatenated in order.
fn parallel_rows<T: Send>(
    rows: usize,
    threads: usize,
    film: &PadFilm,
    f: impl Fn(&mut PadFilm, usize) -> Result<Vec<T>, String> + Sync,
) -> Result<Vec<T>, String> {
    let threads = threads.clamp(1, 16);
    let chunk = rows.div_ceil(threads);
    let f = &f;
    let parts: Vec<Result<Vec<T>, String>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..threads)
            .map(|t| {
                let mut film = film.clone();
                scope.spawn(move || {
                    let mut out = Vec::new();
                    for row in (t * chunk)..((t + 1) * chunk).min(rows) {
                        out.extend(f(&mut film, row)?);
                    }
                    Ok(out)
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap_or_else(|_| Err("a table thread panicked".into()))).collect()
    });
    let mut out = Vec::new();
    for p in parts {
        out.extend(p?);
    }
    Ok(out)
}

/// Catmull–Rom weights and their derivatives at t ∈ [0, 1).
#[inline]
fn weights(t: f64) -> ([f64; 4], [f64; 4]) {
    let (t2, t3) = (t * t, t * t * t);
    (
        [
            0.5 * (-t3 + 2.0 * t2 - t),
            0.5 * (3.0 * t3 - 5.0 * t2 + 2.0),
            0.5 * (-3.0 * t3 + 4.0 * t2 + t),
            0.5 * (t3 - t2),
        ],
        [
            0.5 * (-3.0 * t2 + 4.0 * t - 1.0),
            0.5 * (9.0 * t2 - 10.0 * t),
            0.5 * (-9.0 * t2 + 8.0 * t + 1.0),
            0.5 * (3.0 * t2 - 2.0 * t),
        ],
    )
}

/// Angle wrapped into (−π, π].
fn wrap(x: f64) -> f64 {
    let y = (x + PI).rem_euclid(2.0 * PI) - PI;
    if y <= -PI { y + 2.0 * PI } else { y }
}

impl PadTable {
    /// The table coordinates of (a, b): (ψ, u, h̄) and the derivatives of u and h̄ with respect
    /// to (a, b); None outside the table (beyond the film limit or r_cap).
    #[allow(clippy::type_complexity)]
    fn coordinates(&self, a: f64, b: f64) -> Option<(f64, f64, f64, [f64; 2], [f64; 2])> {
        // (sqrt, not hypot: the values are of order one, and hypot costs four times as much.)
        let r = (a * a + b * b).sqrt();
        let psi = b.atan2(a);
        // c(ψ) = max over the arc of cos(ψ − φ), and dc/dψ.
        let (c, dc) = if psi > self.phi_lead && psi < self.phi_trail {
            (1.0, 0.0)
        } else {
            let (dl, dt) = (wrap(psi - self.phi_lead), wrap(psi - self.phi_trail));
            if dl.cos() >= dt.cos() { (dl.cos(), -dl.sin()) } else { (dt.cos(), -dt.sin()) }
        };
        let (cc, dcc) = if c > self.c0 { (c, dc) } else { (self.c0, 0.0) };
        let h = 1.0 - r * cc;
        if !(h >= self.limit) {
            return None;
        }
        let u = h.ln() / self.ln_limit;
        // ∂r/∂(a, b) and ∂ψ/∂(a, b) (ψ is undefined at r = 0, where every ψ row holds the same
        // value: its derivative there is zero).
        let (dr, dpsi) = if r > 1e-12 { ([a / r, b / r], [-b / (r * r), a / (r * r)]) } else { ([0.0; 2], [0.0; 2]) };
        // (dψ is needed by dh only here; the interpolant's ψ derivative is chained in `loads`.)
        let dh = [-(cc * dr[0] + r * dcc * dpsi[0]), -(cc * dr[1] + r * dcc * dpsi[1])];
        let du = [dh[0] / (h * self.ln_limit), dh[1] / (h * self.ln_limit)];
        Some((psi, u, h, du, dh))
    }

    /// Build the table of `film` at spin speed `omega` (the film's viscosity profile and flow
    /// model as they are), down to a minimum film of `limit` Cp, on `threads` threads.
    ///
    /// Then every cell is checked at its centre against an exact solve: a cell whose error there
    /// exceeds [`POOR_LOADED`] of the force (or [`POOR_LIGHT`] of the natural force on a lightly
    /// loaded pad) is marked, and states in it are solved exactly; the largest error of the other
    /// cells is the table's stated bound ([`PadTable::stated_error`]). The cells that fail are
    /// where a nearly closed film switches between carrying and cavitating within one step of
    /// the drive's direction.
    pub fn build(film: &PadFilm, omega: f64, limit: f64, grid: TableGrid, threads: usize) -> Result<Self, String> {
        if grid.direction < 8 || grid.radial < 4 || grid.drive < 8 {
            return Err(format!("the table grid {grid:?} is too coarse (at least 8 x 4 x 8)"));
        }
        let pad = *film.pad();
        let cells = grid.direction * (grid.radial - 1) * grid.drive;
        let mut table = PadTable {
            grid,
            phi_lead: pad.phi_leading(),
            phi_trail: pad.phi_trailing(),
            limit,
            ln_limit: limit.ln(),
            c0: (1.0 - limit) / R_CAP,
            data: vec![[0.0; 3]; grid.direction * grid.radial * grid.drive],
            sinc: film.couette_sinc(),
            poor: vec![false; cells],
            stated: ForceError::default(),
            poor_cells: 0,
            viscosity: film.reference_viscosity(),
            scale: 1.0,
        };
        // The drive's magnitude: the speed's own (any value gives the same table up to round-off;
        // this one keeps the solves at the scale they are used at).
        let scale = omega.abs().max(1.0);
        let nodes = parallel_rows(grid.direction * grid.radial, threads, film, |film, row| {
            let (i_psi, i_u) = (row / grid.radial, row % grid.radial);
            let (psi, u) = table.node_coordinates(i_psi as f64, i_u as f64);
            let (a, b, h) = table.shape_at(psi, u);
            (0..grid.drive)
                .map(|i_beta| {
                    let beta = -PI + 2.0 * PI * i_beta as f64 / grid.drive as f64;
                    let l = table.solve_exact(film, omega, a, b, beta, scale)?;
                    Ok([l[0] * h * h, l[1] * h * h, l[2] * h * h])
                })
                .collect()
        })?;
        table.data = nodes;
        // Every cell's centre against the exact film.
        let natural = film.natural_force(1.0);
        let checks = parallel_rows(grid.direction * (grid.radial - 1), threads, film, |film, row| {
            let (i_psi, i_u) = (row / (grid.radial - 1), row % (grid.radial - 1));
            let (psi, u) = table.node_coordinates(i_psi as f64 + 0.5, i_u as f64 + 0.5);
            let (a, b, _) = table.shape_at(psi, u);
            (0..grid.drive)
                .map(|i_beta| {
                    let beta = -PI + 2.0 * PI * (i_beta as f64 + 0.5) / grid.drive as f64;
                    let exact = table.solve_exact(film, omega, a, b, beta, scale)?;
                    let w = omega * table.sinc;
                    let (s1, s2) = (beta.cos(), beta.sin());
                    let k = PadKinematics { a, b, a_dot: 0.5 * (s2 - w * b), b_dot: 0.5 * (w * a - s1) };
                    let t = table.interpolate(&k, omega).ok_or("a cell centre outside the table")?;
                    Ok([(t.fr - exact[0]).hypot(t.ft - exact[1]), exact[0].hypot(exact[1])])
                })
                .collect()
        })?;
        for (cell, [err, force]) in checks.into_iter().enumerate() {
            let mut e = ForceError::default();
            e.add(err, force, natural);
            if e.loaded > POOR_LOADED || e.light > POOR_LIGHT {
                table.poor[cell] = true;
                table.poor_cells += 1;
            } else {
                table.stated = table.stated.max(e);
            }
        }
        Ok(table)
    }

    /// Use the table at the reference viscosity `mu` [Pa s] (laminar films only: the loads scale
    /// with μ; a turbulent film's operator depends on μ through its Reynolds number).
    pub fn set_viscosity(&mut self, mu: f64) {
        self.scale = mu / self.viscosity;
    }

    /// The largest error of the cells in use (at their centres; see [`build`](Self::build)).
    pub fn stated_error(&self) -> ForceError {
        self.stated
    }

    /// Cells solved exactly instead (their interpolation error exceeded the bounds).
    pub fn poor_cells(&self) -> usize {
        self.poor_cells
    }

    /// (ψ, u) at fractional node indices.
    fn node_coordinates(&self, i_psi: f64, i_u: f64) -> (f64, f64) {
        (-PI + 2.0 * PI * i_psi / self.grid.direction as f64, i_u / (self.grid.radial - 1) as f64)
    }

    /// (a, b) and h̄ = 1 − r C at table coordinates (ψ, u).
    fn shape_at(&self, psi: f64, u: f64) -> (f64, f64, f64) {
        let h = (u * self.ln_limit).exp();
        let c = {
            let (dl, dt) = (wrap(psi - self.phi_lead), wrap(psi - self.phi_trail));
            if psi > self.phi_lead && psi < self.phi_trail { 1.0 } else { dl.cos().max(dt.cos()) }
        };
        let r = (1.0 - h) / c.max(self.c0);
        (r * psi.cos(), r * psi.sin(), h)
    }

    /// The exact loads (f_r, f_t, p_max) per unit |s| at (a, b) with the drive s = scale (cos β,
    /// sin β): the film solved at the table's speed with the pad-frame rates that give that drive.
    fn solve_exact(
        &self,
        film: &mut PadFilm,
        omega: f64,
        a: f64,
        b: f64,
        beta: f64,
        scale: f64,
    ) -> Result<[f64; 3], String> {
        let (s1, s2) = (scale * beta.cos(), scale * beta.sin());
        let w = omega * self.sinc;
        let k = PadKinematics { a, b, a_dot: 0.5 * (s2 - w * b), b_dot: 0.5 * (w * a - s1) };
        let state = film.state_of_kinematics(&k);
        let (fr, ft, p) = exact_pad_frame(film, &state, omega).map_err(|e| e.to_string())?;
        Ok([fr / scale, ft / scale, p / scale])
    }

    /// The pad-frame drive (s₁, s₂) of pad-frame kinematics at spin speed `omega`.
    pub fn drive(&self, k: &PadKinematics, omega: f64) -> (f64, f64) {
        let w = omega * self.sinc;
        (w * k.a - 2.0 * k.b_dot, w * k.b + 2.0 * k.a_dot)
    }

    /// Ω κ at spin speed `omega`: ∂s₁/∂a = ∂s₂/∂b.
    pub fn couette(&self, omega: f64) -> f64 {
        omega * self.sinc
    }

    /// The interpolated loads and their derivatives at pad-frame kinematics `k` and spin speed
    /// `omega`; None outside the table or in a cell that failed its check.
    pub fn loads(&self, k: &PadKinematics, omega: f64) -> Option<TableLoads> {
        self.interpolate_checked(k, omega, true)
    }

    /// The interpolant wherever the table reaches (cells that failed their check included).
    fn interpolate(&self, k: &PadKinematics, omega: f64) -> Option<TableLoads> {
        self.interpolate_checked(k, omega, false)
    }

    fn interpolate_checked(&self, k: &PadKinematics, omega: f64, refuse_poor: bool) -> Option<TableLoads> {
        let (s1, s2) = self.drive(k, omega);
        let (psi, u, h, du, dh) = self.coordinates(k.a, k.b)?;
        let smag = (s1 * s1 + s2 * s2).sqrt();
        let beta = s2.atan2(s1);
        let g = self.grid;
        // Grid coordinates.
        let xp = (psi + PI) / (2.0 * PI) * g.direction as f64;
        let xu = u * (g.radial - 1) as f64;
        let xb = (beta + PI) / (2.0 * PI) * g.drive as f64;
        let (ip, tp) = (xp.floor(), xp - xp.floor());
        let iu = xu.floor().min((g.radial - 2) as f64);
        let tu = xu - iu;
        let (ib, tb) = (xb.floor(), xb - xb.floor());
        let (wp, dwp) = weights(tp);
        let (wu, dwu) = weights(tu);
        let (wb, dwb) = weights(tb);
        let (ip, iu, ib) = (ip as isize, iu as isize, ib as isize);
        let (np, nu, nb) = (g.direction as isize, g.radial as isize, g.drive as isize);
        if refuse_poor {
            let cell =
                (ip.rem_euclid(np) as usize * (g.radial - 1) + iu as usize) * g.drive + ib.rem_euclid(nb) as usize;
            if self.poor[cell] {
                return None;
            }
        }
        // The four radial rows and their weights, with the rows beyond either end folded in
        // (linear continuation of the last two nodes: ghost = 2 x₀ − x₁).
        let mut rows = [0usize; 4];
        let (mut wu, mut dwu) = (wu, dwu);
        for (c, row) in rows.iter_mut().enumerate() {
            *row = (iu - 1 + c as isize).clamp(0, nu - 1) as usize;
        }
        if iu == 0 {
            // Row −1 → 2 row 0 − row 1.
            rows = [1, 0, 1, 2];
            let (w, dw) = (wu[0], dwu[0]);
            wu[0] = -w;
            dwu[0] = -dw;
            wu[1] += 2.0 * w;
            dwu[1] += 2.0 * dw;
        }
        if iu + 2 >= nu {
            // Row nu → 2 row (nu − 1) − row (nu − 2).
            let last = (nu - 1) as usize;
            rows[3] = last - 1;
            let (w, dw) = (wu[3], dwu[3]);
            wu[3] = -w;
            dwu[3] = -dw;
            wu[2] += 2.0 * w;
            dwu[2] += 2.0 * dw;
            rows[2] = last;
        }
        let betas: [usize; 4] = std::array::from_fn(|e| (ib - 1 + e as isize).rem_euclid(nb) as usize);
        // Sums of the value and its derivatives along ψ, u, β for each channel.
        let mut v = [[0.0f64; 4]; 3];
        for a in 0..4 {
            let p = (ip - 1 + a as isize).rem_euclid(np) as usize;
            for c in 0..4 {
                let base = (p * g.radial + rows[c]) * g.drive;
                let line = &self.data[base..base + g.drive];
                let mut acc = [[0.0f64; 2]; 3];
                for e in 0..4 {
                    let x = line[betas[e]];
                    for ch in 0..3 {
                        acc[ch][0] += wb[e] * x[ch];
                        acc[ch][1] += dwb[e] * x[ch];
                    }
                }
                let (w0, w1, w2) = (wp[a] * wu[c], dwp[a] * wu[c], wp[a] * dwu[c]);
                for ch in 0..3 {
                    v[ch][0] += w0 * acc[ch][0];
                    v[ch][1] += w1 * acc[ch][0];
                    v[ch][2] += w2 * acc[ch][0];
                    v[ch][3] += w0 * acc[ch][1];
                }
            }
        }
        // Chain rule to (a, b, s₁, s₂). dψ/d(a, b):
        let r2 = k.a * k.a + k.b * k.b;
        let dpsi = if r2 > 1e-24 { [-k.b / r2, k.a / r2] } else { [0.0; 2] };
        let (gp, gu, gb) = (g.direction as f64 / (2.0 * PI), (g.radial - 1) as f64, g.drive as f64 / (2.0 * PI));
        let s2m = smag * smag;
        let dbeta = if s2m > 0.0 { [-s2 / s2m, s1 / s2m] } else { [0.0; 2] };
        let inv_h2 = 1.0 / (h * h);
        let channel = |ch: usize| -> (f64, [f64; 4]) {
            let t = v[ch][0];
            let dt_ab = |i: usize| v[ch][1] * gp * dpsi[i] + v[ch][2] * gu * du[i];
            let value = smag * t * inv_h2;
            // F = |s| T / h², h a function of (a, b).
            let d_a = smag * (dt_ab(0) * inv_h2 - 2.0 * t * inv_h2 / h * dh[0]);
            let d_b = smag * (dt_ab(1) * inv_h2 - 2.0 * t * inv_h2 / h * dh[1]);
            let ds = |i: usize| {
                let unit = if smag > 0.0 { [s1 / smag, s2 / smag][i] } else { 0.0 };
                (unit * t + smag * v[ch][3] * gb * dbeta[i]) * inv_h2
            };
            (value, [d_a, d_b, ds(0), ds(1)])
        };
        let (fr, d_fr) = channel(0);
        let (ft, d_ft) = channel(1);
        let (p, _) = channel(2);
        let k = self.scale;
        Some(TableLoads {
            fr: k * fr,
            ft: k * ft,
            max_pressure: k * p.max(0.0),
            d_fr: d_fr.map(|d| k * d),
            d_ft: d_ft.map(|d| k * d),
        })
    }

    /// The table as bytes (for a cache kept by an adapter; [`from_bytes`](Self::from_bytes)).
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(16 + self.data.len() * 24 + self.poor.len());
        out.extend_from_slice(b"tiltpad-table-2\n");
        for x in [self.stated.loaded, self.stated.light, self.viscosity] {
            out.extend_from_slice(&x.to_le_bytes());
        }
        for v in &self.data {
            for x in v {
                out.extend_from_slice(&x.to_le_bytes());
            }
        }
        out.extend(self.poor.iter().map(|&p| p as u8));
        out
    }

    /// A table of `film` (grid `grid`, film limit `limit`) from [`to_bytes`](Self::to_bytes);
    /// None if the bytes are not such a table.
    pub fn from_bytes(film: &PadFilm, limit: f64, grid: TableGrid, bytes: &[u8]) -> Option<Self> {
        let nodes = grid.direction * grid.radial * grid.drive;
        let cells = grid.direction * (grid.radial - 1) * grid.drive;
        let head = b"tiltpad-table-2\n";
        if bytes.len() != head.len() + 24 + nodes * 24 + cells || !bytes.starts_with(head) {
            return None;
        }
        let f = |at: usize| f64::from_le_bytes(bytes[at..at + 8].try_into().expect("8 bytes"));
        let body = head.len() + 24;
        let data: Vec<[f64; 3]> = (0..nodes).map(|i| std::array::from_fn(|c| f(body + 24 * i + 8 * c))).collect();
        let poor: Vec<bool> = bytes[body + 24 * nodes..].iter().map(|&b| b != 0).collect();
        let viscosity = f(head.len() + 16);
        if data.iter().flatten().any(|x| !x.is_finite()) || !(viscosity > 0.0 && viscosity.is_finite()) {
            return None;
        }
        let pad = *film.pad();
        Some(PadTable {
            grid,
            phi_lead: pad.phi_leading(),
            phi_trail: pad.phi_trailing(),
            limit,
            ln_limit: limit.ln(),
            c0: (1.0 - limit) / R_CAP,
            data,
            sinc: film.couette_sinc(),
            poor_cells: poor.iter().filter(|&&p| p).count(),
            poor,
            stated: ForceError { loaded: f(head.len()), light: f(head.len() + 8) },
            viscosity,
            scale: 1.0,
        })
    }

    /// Storage of the table [bytes].
    pub fn memory(&self) -> usize {
        self.data.len() * std::mem::size_of::<[f64; 3]>()
    }

    /// Nodes of the table (film solves to build it).
    pub fn nodes(&self) -> usize {
        self.data.len()
    }
}

/// The largest force errors seen: relative to the force on pads carrying at least 1 % of the
/// film's natural force, relative to the natural force on the others.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ForceError {
    pub loaded: f64,
    pub light: f64,
}

impl ForceError {
    /// Record an error `err` against the exact force `exact` and the natural force `natural`.
    pub fn add(&mut self, err: f64, exact: f64, natural: f64) {
        if exact >= 0.01 * natural {
            self.loaded = self.loaded.max(err / exact);
        } else {
            self.light = self.light.max(err / natural);
        }
    }

    pub fn max(self, o: ForceError) -> ForceError {
        ForceError { loaded: self.loaded.max(o.loaded), light: self.light.max(o.light) }
    }
}

/// The exact film loads of a state in the pad frame: (f_r, f_t, p_max).
pub(crate) fn exact_pad_frame(
    film: &mut PadFilm,
    s: &FilmState,
    omega: f64,
) -> Result<(f64, f64, f64), crate::error::SolveError> {
    let l = film.solve(s, omega)?;
    let (sp, cpv) = film.pad().pivot_angle.sin_cos();
    Ok((l.fx * cpv + l.fy * sp, -l.fx * sp + l.fy * cpv, l.max_pressure))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn five_pad_film() -> PadFilm {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/five-pad-lbp.json");
        let b = crate::config::load_file(std::path::Path::new(path)).unwrap().1;
        PadFilm::new(&b, 0)
    }

    const OMEGA: f64 = 7000.0 * PI / 30.0;

    /// The identity the table rests on: at a fixed film shape the loads scale with the drive s
    /// (cavitated set and all), whatever speed and rates make up s.
    #[test]
    fn the_film_loads_are_homogeneous_in_the_drive() {
        let mut film = five_pad_film();
        let w = OMEGA * film.couette_sinc();
        for (a, b, beta) in [(0.7, 0.1, -1.9), (0.9, -0.2, 0.3), (0.4, 0.3, 2.8), (0.96, 0.05, -2.6)] {
            let at = |film: &mut PadFilm, omega: f64, mag: f64| {
                let w = omega * film.couette_sinc();
                let (s1, s2) = (mag * f64::cos(beta), mag * f64::sin(beta));
                let k = PadKinematics { a, b, a_dot: 0.5 * (s2 - w * b), b_dot: 0.5 * (w * a - s1) };
                let s = film.state_of_kinematics(&k);
                exact_pad_frame(film, &s, omega).unwrap()
            };
            let base = at(&mut film, OMEGA, w);
            let scale = base.0.hypot(base.1).max(1e-9);
            for (omega, lambda) in [(OMEGA, 0.3), (OMEGA, 2.5)] {
                let l = at(&mut film, omega, lambda * w);
                let err = (l.0 - lambda * base.0).hypot(l.1 - lambda * base.1);
                assert!(err <= 1e-9 * lambda * scale, "a {a} b {b} beta {beta} lambda {lambda}: {l:?} vs {base:?}");
            }
        }
    }

    /// The table's derivatives are those of its interpolant (central differences), and the
    /// interpolant at a node is the node's exact value.
    #[test]
    fn derivatives_are_the_interpolants_and_nodes_are_exact() {
        let film = five_pad_film();
        let grid = TableGrid { direction: 32, radial: 12, drive: 24 };
        let t = PadTable::build(&film, OMEGA, 0.018, grid, 2).unwrap();
        let k = PadKinematics { a: 0.62, b: 0.11, a_dot: 3.0, b_dot: -40.0 };
        let l = t.interpolate(&k, OMEGA).unwrap();
        let h = 1e-6;
        for i in 0..4 {
            let shifted = |d: f64| {
                let mut q = k;
                let w = t.couette(OMEGA);
                // Move one of (a, b, s₁, s₂) alone: s depends on a, b too, so compensate.
                match i {
                    0 => {
                        q.a += d;
                        q.b_dot += 0.5 * w * d;
                    }
                    1 => {
                        q.b += d;
                        q.a_dot -= 0.5 * w * d;
                    }
                    2 => q.b_dot -= 0.5 * d * w,
                    _ => q.a_dot += 0.5 * d * w,
                }
                t.interpolate(&q, OMEGA).unwrap()
            };
            let step = h;
            let (p, m) = (shifted(step), shifted(-step));
            let unit = if i < 2 { 1.0 } else { t.couette(OMEGA) };
            let fd_r = (p.fr - m.fr) / (2.0 * step * unit);
            let fd_t = (p.ft - m.ft) / (2.0 * step * unit);
            let scale = l.fr.hypot(l.ft);
            assert!((fd_r - l.d_fr[i]).abs() <= 1e-5 * scale, "d fr / d{i}: {fd_r} vs {}", l.d_fr[i]);
            assert!((fd_t - l.d_ft[i]).abs() <= 1e-5 * scale, "d ft / d{i}: {fd_t} vs {}", l.d_ft[i]);
        }
        // A node: exact.
        let mut f = film.clone();
        let (psi, u) = t.node_coordinates(3.0, 7.0);
        let (a, b, _) = t.shape_at(psi, u);
        let beta = -PI + 2.0 * PI * 5.0 / 24.0;
        let exact = t.solve_exact(&mut f, OMEGA, a, b, beta, 1.0).unwrap();
        let w = t.couette(OMEGA);
        let k = PadKinematics { a, b, a_dot: 0.5 * (beta.sin() - w * b), b_dot: 0.5 * (w * a - beta.cos()) };
        let l = t.interpolate(&k, OMEGA).unwrap();
        assert!((l.fr - exact[0]).hypot(l.ft - exact[1]) <= 1e-9 * exact[0].hypot(exact[1]), "{l:?} vs {exact:?}");
    }

    /// A laminar table serves every viscosity: scaled to 2μ it equals the table built at 2μ.
    #[test]
    fn a_laminar_table_scales_with_the_viscosity() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/five-pad-lbp.json");
        let mut b = crate::config::load_file(std::path::Path::new(path)).unwrap().1;
        b.transition_reynolds = None;
        let grid = TableGrid { direction: 16, radial: 6, drive: 12 };
        let mut t1 = PadTable::build(&PadFilm::new(&b, 0), OMEGA, 0.018, grid, 2).unwrap();
        b.viscosity *= 2.0;
        let t2 = PadTable::build(&PadFilm::new(&b, 0), OMEGA, 0.018, grid, 2).unwrap();
        t1.set_viscosity(b.viscosity);
        let k = PadKinematics { a: 0.7, b: 0.1, a_dot: 1.0, b_dot: -20.0 };
        let (l1, l2) = (t1.interpolate(&k, OMEGA).unwrap(), t2.interpolate(&k, OMEGA).unwrap());
        let scale = l2.fr.hypot(l2.ft);
        assert!((l1.fr - l2.fr).hypot(l1.ft - l2.ft) <= 1e-12 * scale, "{l1:?} vs {l2:?}");
        assert!((l1.d_fr[0] - l2.d_fr[0]).abs() <= 1e-12 * l2.d_fr[0].abs(), "{l1:?} vs {l2:?}");
    }

    /// Finer grids are closer to the exact film (third-order interpolation: the error at a
    /// loaded pad's state falls by at least 8 when the grid is doubled), and the bytes read back
    /// as the same table.
    #[test]
    fn the_error_converges_with_the_grid_and_the_table_round_trips() {
        let film = five_pad_film();
        let mut f = film.clone();
        // A loaded pad near the five-pad example's bottom pad at equilibrium, moving.
        let k = PadKinematics { a: 0.78, b: 0.16, a_dot: 2.0, b_dot: -15.0 };
        let s = f.state_of_kinematics(&k);
        let exact = exact_pad_frame(&mut f, &s, OMEGA).unwrap();
        let err = |grid: TableGrid| {
            let t = PadTable::build(&film, OMEGA, 0.018, grid, 2).unwrap();
            let l = t.interpolate(&k, OMEGA).unwrap();
            ((l.fr - exact.0).hypot(l.ft - exact.1) / exact.0.hypot(exact.1), t)
        };
        let (coarse, _) = err(TableGrid { direction: 24, radial: 8, drive: 18 });
        let (fine, t) = err(TableGrid { direction: 48, radial: 16, drive: 36 });
        // Observed 1.16e-1 and 2.8e-3 (a factor 42); third order gives 8.
        assert!(fine < coarse / 8.0, "coarse {coarse:.3e}, fine {fine:.3e}");
        let back = PadTable::from_bytes(&film, 0.018, t.grid, &t.to_bytes()).unwrap();
        assert_eq!(back.data, t.data);
        assert_eq!(back.poor, t.poor);
        assert_eq!(back.stated, t.stated);
        assert_eq!(back.viscosity, t.viscosity);
        assert!(
            PadTable::from_bytes(&film, 0.018, TableGrid { direction: 24, radial: 8, drive: 18 }, &t.to_bytes())
                .is_none()
        );
    }
}
