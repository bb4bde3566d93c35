//! Flows and viscous power of the last solve of a pad: what a bearing datasheet lists (power
//! loss, supply flow) and what the thermal model marches along the pad.
//!
//! In the film's variables the circumferential flux of a row is `G = 6 Ω h̄ − a ∂θ p̄` (a = g h̄³/μ̄
//! the face conductance), and the dimensional flow through a θ-face is `Cp R²/12 ∫ G dz̄`. The
//! discrete Reynolds equation at a free node is exactly the balance of these fluxes with the axial
//! ones and the squeeze term, so the flows below close the pad's mass balance to round-off where
//! the film is whole; what the Swift–Stieber condition does not conserve shows as the
//! [`PadFlow::imbalance`].
//!
//! Rows: the half pad's interior rows (weights 2 Δz̄, the mid-plane row Δz̄) and the two edge
//! strips of half a cell each, where p = 0 and the flow is the Couette flow (their decrease along
//! the arc leaves at the sides). In a cavitated stretch the film is in streamers: a row carries
//! on the flow that entered the stretch, and the Couette dissipation is that of the streamers'
//! share of the gap (fill = flow / Couette capacity).
//!
//! Power: the viscous dissipation μ U²/h c_f + (g h³/12 μ) |∇p|² integrated over the film (c_f
//! the turbulent Couette factor, [`crate::flow`]); in steady state it equals the journal's shear
//! power ∫ (c_f μ U/h + h/2 ∂p/∂x) U dA, which is reported beside it as a check.

use super::PadFilm;

/// Flows [m³/s] and power [W] of one pad.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PadFlow {
    /// Entering the film at the leading edge.
    pub inlet: f64,
    /// Leaving at the trailing edge (cavitated rows: the streamers' flow), towards the next groove.
    pub outlet: f64,
    /// Leaking out of both axial ends.
    pub side: f64,
    /// Pressed out by the film closing (squeeze: minus the film volume's rate of change); 0 in
    /// steady state.
    pub squeeze: f64,
    /// `inlet + squeeze − outlet − side`: the mass the Swift–Stieber condition does not conserve
    /// at the film's rupture and reformation (zero for a whole film); it falls with the grid.
    pub imbalance: f64,
    /// Viscous dissipation in the film [W].
    pub power_loss: f64,
    /// The same with the cavitated stretches sheared as if the gap were full: the convention of
    /// the published tables (Raimondi & Boyd 1958, Someya 1989), an upper bound [W].
    pub power_loss_full_film: f64,
    /// Shear power of the journal [W]; equals `power_loss` in steady state.
    pub shear_power: f64,
}

impl PadFlow {
    /// `(1 − w) a + w b`, field by field (the linear models' flows between two table speeds).
    pub fn blend(a: &PadFlow, b: &PadFlow, w: f64) -> PadFlow {
        let mix = |u: f64, v: f64| u + w * (v - u);
        PadFlow {
            inlet: mix(a.inlet, b.inlet),
            outlet: mix(a.outlet, b.outlet),
            side: mix(a.side, b.side),
            squeeze: mix(a.squeeze, b.squeeze),
            imbalance: mix(a.imbalance, b.imbalance),
            power_loss: mix(a.power_loss, b.power_loss),
            power_loss_full_film: mix(a.power_loss_full_film, b.power_loss_full_film),
            shear_power: mix(a.shear_power, b.shear_power),
        }
    }
}

/// The same, cell by cell along the arc, for the thermal march: node cell `i` lies between
/// θ-faces `i` and `i + 1`; the two half cells at the edges are in `edge_power`.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct CellFlows {
    /// Flow through each θ-face (streamers in cavitated rows) [m³/s], `n + 1` values.
    pub face_flow: Vec<f64>,
    /// Side leakage of each node cell [m³/s].
    pub side: Vec<f64>,
    /// Dissipation in each node cell [W].
    pub power: Vec<f64>,
    /// Dissipation in the leading and trailing half cells [W].
    pub edge_power: [f64; 2],
}

impl PadFilm {
    /// Flows and power of the last successful solve.
    pub fn flow(&self) -> PadFlow {
        self.flows_of_solve(None)
    }

    /// Flows and power of the last solve, and their distribution along the arc into `cells`.
    pub(crate) fn cell_flows(&self, cells: &mut CellFlows) -> PadFlow {
        self.flows_of_solve(Some(cells))
    }

    /// The flows and power of the last solve; with `cells`, cell by cell too. Per face the
    /// row sums are gathered first (Σ w·flow, Σ w·fill, Σ w·∂θp̄, Σ w·(∂θp̄)²) and the face's
    /// conductance, Couette factor and viscosity applied once: the time domain reads this at
    /// every step end of every pad.
    fn flows_of_solve(&self, mut cells: Option<&mut CellFlows>) -> PadFlow {
        let (n, m) = (self.grid.n, self.grid.m);
        let omega = self.last.omega;
        let dth = self.grid.dtheta;
        let dz = self.grid.dz;
        let flow_scale = self.grid.cp * self.grid.radius * self.grid.radius / 12.0;
        // μ R⁴ / Cp: power per unit of ∫∫ Ω² μ̄ / h̄ dθ dz̄.
        let power_scale = self.grid.force_scale * self.grid.cp;
        if let Some(c) = cells.as_deref_mut() {
            c.face_flow.clear();
            c.face_flow.resize(n + 1, 0.0);
            c.side.clear();
            c.side.resize(n, 0.0);
            c.power.clear();
            c.power.resize(n, 0.0);
        }
        let field = &self.last.field;
        let cavitated = &self.last.cavitated;
        // Row weights: the interior rows 2 Δz̄ (both halves), the mid-plane row Δz̄; the edge
        // strips (row 0) Δz̄ for both half strips.
        let weight = |j: usize| -> f64 { if j < m { 2.0 * dz } else { dz } };
        // Per row j = 1..=m (index j − 1): the streamers' flow and whether the row has passed a
        // cavitated node; the edge strip (row 0) follows row 1's cavitation.
        let mut streamer = [0.0f64; MAX_ROWS];
        let mut broken = [false; MAX_ROWS];
        let mut streamer_vec;
        let mut broken_vec;
        let (streamer, broken): (&mut [f64], &mut [bool]) = if m < MAX_ROWS {
            (&mut streamer[..m + 1], &mut broken[..m + 1])
        } else {
            streamer_vec = vec![0.0; m + 1];
            broken_vec = vec![false; m + 1];
            (&mut streamer_vec, &mut broken_vec)
        };
        let (mut couette_power, mut poiseuille_power, mut shear_power) = (0.0, 0.0, 0.0);
        let mut couette_full = 0.0;
        let (mut inlet, mut outlet, mut prev_face_power) = (0.0, 0.0, 0.0);
        let mut side_total = 0.0;
        let mut squeeze_total = 0.0;
        let total_weight = dz + (m - 1) as f64 * 2.0 * dz + dz;
        for f in 0..=n {
            let h = self.last.h_face[f];
            let a = self.last.a_face[f];
            let mu = self.properties.visc_face[f];
            let cf = self.grid.flow.couette_factor(h * self.grid.cp, omega / mu, self.last.gamma);
            let couette = mu * cf * omega * omega / h;
            let capacity = 6.0 * omega * h;
            let (mut q, mut fill_sum, mut grad_sum, mut grad2_sum) = (0.0, 0.0, 0.0, 0.0);
            for j in 0..=m {
                // Row j's node values either side of the face (the edge strip has p = 0).
                let (up, down, up_cav) = if j == 0 {
                    (0.0, 0.0, f > 0 && cavitated[(f - 1) * m])
                } else {
                    let r = j - 1;
                    (
                        if f == 0 { 0.0 } else { field[(f - 1) * m + r] },
                        if f == n { 0.0 } else { field[f * m + r] },
                        f > 0 && cavitated[(f - 1) * m + r],
                    )
                };
                let grad = (down - up) / dth;
                let g = capacity - a * grad;
                broken[j] |= up_cav;
                // Downstream of a cavitated node the row carries streamers: the flow that entered
                // the cavitated stretch goes on, also into a node where Swift–Stieber reforms a
                // full film, until the gap has closed onto it (g ≤ the streamers' flow). Taking
                // the full film's flux g at a reformed node would create the difference from
                // nothing: a trailing-edge node with a trace of pressure would switch the outlet
                // between the streamers' and the full Couette flow.
                let (row_flow, fill) = if broken[j] && (up_cav || g > streamer[j]) {
                    let s = streamer[j].min(g.max(0.0));
                    (s, if capacity > 0.0 { (s / capacity).clamp(0.0, 1.0) } else { 0.0 })
                } else {
                    (g, 1.0)
                };
                streamer[j] = row_flow;
                let w = if j == 0 { dz } else { weight(j) };
                q += w * row_flow;
                fill_sum += w * fill;
                grad_sum += w * grad;
                grad2_sum += w * grad * grad;
            }
            // Per unit θ: Couette μ̄ c_f Ω² / h̄ (times fill), Poiseuille a (∂θp̄)²/12; the
            // journal's shear power (c_f μ̄ Ω²/h̄) fill + Ω h̄ ∂θp̄ / 2.
            let poiseuille = a * grad2_sum / 12.0;
            shear_power += dth * (couette * fill_sum + 0.5 * omega * h * grad_sum);
            couette_power += dth * couette * fill_sum;
            couette_full += dth * couette * total_weight;
            poiseuille_power += dth * poiseuille;
            let face_flow = flow_scale * q;
            let face_power = power_scale * dth * (couette * fill_sum + poiseuille);
            if f == 0 {
                inlet = face_flow;
            }
            if f == n {
                outlet = face_flow;
            }
            // Node cell f − 1 lies between faces f − 1 and f: its axial Poiseuille dissipation and
            // side leakage.
            if f > 0 {
                let i = f - 1;
                let c = self.last.c_node[i];
                let row = &field[i * m..(i + 1) * m];
                let mut axial = 0.0;
                let mut below = 0.0;
                for &pj in row {
                    // z-face between row j − 1 and row j (row 0: the p = 0 boundary), weight 2
                    // for the mirror.
                    let dp = (pj - below) / dz;
                    axial += dp * dp;
                    below = pj;
                }
                let axial = 2.0 * dz * c * axial / 12.0;
                // End leakage: both ends, c ∂z̄p̄ at the boundary face, over the cell's Δθ.
                let end = 2.0 * c * row[0] / dz * dth;
                // The edge strips' Couette decrease leaves at the sides (where they are not
                // streamers).
                let strip = if cavitated[i * m] {
                    0.0
                } else {
                    dz * 6.0 * omega * (self.last.h_face[i] - self.last.h_face[i + 1])
                };
                let side = flow_scale * (end + strip);
                side_total += side;
                // Squeeze: 12 ∂t h̄ over the interior rows (the rhs holds −6Ω ∂θh̄ − 12 ∂t h̄).
                let hdot12 = -self.last.rhs[i] - 6.0 * omega * (self.last.h_face[i + 1] - self.last.h_face[i]) / dth;
                squeeze_total -= flow_scale * hdot12 * dth * (2 * m - 1) as f64 * dz;
                poiseuille_power += dth * axial;
                if let Some(cl) = cells.as_deref_mut() {
                    cl.side[i] = side;
                    cl.power[i] = 0.5 * (prev_face_power + face_power) + power_scale * dth * axial;
                }
            }
            if let Some(cl) = cells.as_deref_mut() {
                cl.face_flow[f] = face_flow;
                if f == 0 {
                    cl.edge_power[0] = 0.5 * face_power;
                }
                if f == n {
                    cl.edge_power[1] = 0.5 * face_power;
                }
            }
            prev_face_power = face_power;
        }
        PadFlow {
            inlet,
            outlet,
            side: side_total,
            squeeze: squeeze_total,
            imbalance: inlet + squeeze_total - outlet - side_total,
            power_loss: power_scale * (couette_power + poiseuille_power),
            power_loss_full_film: power_scale * (couette_full + poiseuille_power),
            shear_power: power_scale * shear_power,
        }
    }
}

/// Rows (axial nodes of the half pad, plus the edge strip) whose streamer state fits on the
/// stack; finer grids allocate.
const MAX_ROWS: usize = 64;
