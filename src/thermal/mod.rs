//! Thermohydrodynamics (THD): the film temperature along each pad, the viscosity it gives, and
//! the bearing's equilibrium at the converged temperature field.
//!
//! The model, stated in docs/theory.md:
//!
//! - **Adiabatic, bulk**: the film carries away all the heat it makes (no conduction into pads or
//!   journal); the temperature is averaged across the film and along the axis, so it varies along
//!   each pad's arc only. Along the arc `ρ c_p Q(θ) dT/dθ = dΦ/dθ`, with Q the circumferential
//!   flow (streamers in a cavitated stretch) and Φ the viscous dissipation ([`crate::film::PadFlow`]).
//!   Side leakage leaves at the local temperature.
//! - **Viscosity** from the temperature by Walther's law ([`crate::lubricant`]), fed back into Reynolds
//!   (conductances and the local Reynolds number of the turbulence model).
//! - **Groove mixing** (Ettles' hot-oil carry-over, as in ROSS): a share λ of the upstream pad's
//!   trailing-edge flow enters the next pad at its trailing-edge temperature, the rest of that
//!   pad's inflow is supply oil: `T_in = (λ Q_out,u T_te,u + (Q_in − λ Q_out,u) T_supply) / Q_in`
//!   (`T_te,u` when λ Q_out,u ≥ Q_in). Mitsui, Hori & Tanaka (1983) measured λ of 0.4 to 0.8;
//!   ROSS's default is 0.8, which is tiltpad's.
//! - **Fixed point**: temperatures → viscosities → mechanical equilibrium (journal, tilts, pivots)
//!   → flows and dissipation → temperatures, until no temperature changes by more than
//!   [`TOLERANCE`]. The equilibrium, coefficients and every later use of the films (time domain,
//!   FMU) are at the converged field, frozen: a transient does not change it.
//! - **Deformation** (`thermal.pad_deformation`, [`deformation`]): each pass also gives every
//!   pad's thermal bow, elastic bending and free expansion and the journal's and shell's growth
//!   from the last equilibrium's pressures and the new temperatures; the sum is the films'
//!   deformation term for the next equilibrium. The fixed point (accelerated as one) is over the
//!   temperatures and the deformation together (µm, to the same [`TOLERANCE`]); the
//!   coefficients are those of the converged, deformed films, the deformation frozen in their
//!   perturbations (as Ettles 1980 and ROSS do: it follows the load slowly, by heat, and the
//!   elastic part is a few percent of it).

mod conduction;
mod coupled;
pub mod deformation;
pub use conduction::{PadConductor, PadSolid, RADIAL_INTERVALS};

use crate::error::SolveError;
use crate::film::CellFlows;
pub use crate::lubricant::{Deformation, Lubricant, PadDeformation, PadTemperatures, ThermalModel, Walther};
use crate::model::BearingModel;
use crate::statics::{Equilibrium, OperatingPoint, mechanical_equilibrium, mechanical_equilibrium_from};

/// Convergence of the temperature field [K].
pub const TOLERANCE: f64 = 1e-3;
/// Fixed-point iterations before giving up.
pub const MAX_ITERATIONS: usize = 60;
/// Film temperatures the viscosity law is used up to [°C].
pub const MAX_TEMPERATURE: f64 = 250.0;
/// Iterates the Anderson acceleration of the fixed point remembers.
const ANDERSON_DEPTH: usize = 4;

/// Anderson acceleration of a fixed point x = G(x) (Walker & Ni 2011, "Anderson acceleration for
/// fixed-point iterations", SIAM J. Numer. Anal. 49: its type-II form with depth m): the next
/// iterate combines the last m residuals f = G(x) − x to cancel them in the least-squares sense.
struct Anderson {
    depth: usize,
    last: Option<(Vec<f64>, Vec<f64>)>,
    dx: Vec<Vec<f64>>,
    df: Vec<Vec<f64>>,
}

impl Anderson {
    fn new(depth: usize) -> Self {
        Anderson { depth, last: None, dx: Vec::new(), df: Vec::new() }
    }

    /// The next iterate from the current one `x` and its image `g` = G(x).
    fn next(&mut self, x: &[f64], g: &[f64]) -> Vec<f64> {
        let f: Vec<f64> = g.iter().zip(x).map(|(a, b)| a - b).collect();
        if let Some((x0, f0)) = self.last.take() {
            self.dx.push(x.iter().zip(&x0).map(|(a, b)| a - b).collect());
            self.df.push(f.iter().zip(&f0).map(|(a, b)| a - b).collect());
            if self.dx.len() > self.depth {
                self.dx.remove(0);
                self.df.remove(0);
            }
        }
        self.last = Some((x.to_vec(), f.clone()));
        let m = self.df.len();
        if m == 0 {
            return g.to_vec();
        }
        let n = x.len();
        let dfm = nalgebra::DMatrix::from_fn(n, m, |i, j| self.df[j][i]);
        let gamma = dfm.svd(true, true).solve(&nalgebra::DVector::from_column_slice(&f), 1e-12);
        let Ok(gamma) = gamma else { return g.to_vec() };
        (0..n)
            .map(|i| {
                let corr: f64 = (0..m).map(|j| gamma[j] * (self.dx[j][i] + self.df[j][i])).sum();
                g[i] - corr
            })
            .collect()
    }
}

/// The temperature along one pad: at its θ-faces and nodes (as the film's viscosity profile).
#[derive(Debug, Clone, PartialEq)]
struct Profile {
    faces: Vec<f64>,
    nodes: Vec<f64>,
    trailing: f64,
    /// ρ c_p (Q_out T_te + Σ Q_side T − Q_in T_in) of the march that made it [W].
    heat: f64,
}

impl Profile {
    fn uniform(n: usize, t: f64) -> Self {
        Profile { faces: vec![t; n + 1], nodes: vec![t; n], trailing: t, heat: 0.0 }
    }
}

/// The temperature along a pad from its inlet temperature `t_in` and its cells' flows and
/// dissipation (`rho_c` = ρ c_p). Flows below a twentieth of the Couette flow of a face (a pad
/// starved at its leading edge) are taken at that floor.
fn march(cells: &CellFlows, couette: &[f64], t_in: f64, rho_c: f64, out: &mut Profile) {
    let q = |f: usize| cells.face_flow[f].max(0.05 * couette[f]);
    let n = cells.power.len();
    out.faces[0] = t_in + cells.edge_power[0] / (rho_c * q(0));
    for i in 0..n {
        out.faces[i + 1] = out.faces[i] + cells.power[i] / (rho_c * q(i));
        out.nodes[i] = 0.5 * (out.faces[i] + out.faces[i + 1]);
    }
    out.trailing = out.faces[n] + cells.edge_power[1] / (rho_c * q(n));
    let side: f64 = (0..n).map(|i| cells.side[i] * out.faces[i + 1]).sum();
    out.heat = rho_c * (q(n) * out.trailing + side - q(0) * t_in);
}

/// The pads in the order the oil meets them (by leading edge in the direction of rotation),
/// each with the pad upstream of it.
fn upstream(model: &BearingModel) -> Vec<usize> {
    let n = model.films.len();
    let mut order: Vec<usize> = (0..n).collect();
    let lead = |k: usize| model.bearing.pads[k].leading_edge().rem_euclid(2.0 * std::f64::consts::PI);
    order.sort_by(|&a, &b| lead(a).total_cmp(&lead(b)));
    let mut up = vec![0; n];
    for (pos, &k) in order.iter().enumerate() {
        up[k] = order[(pos + n - 1) % n];
    }
    up
}

/// Groove mixing: the pad's inlet temperature, the fresh oil entering its groove and what the
/// groove holds for it [m³/s].
///
/// - Carry-over (no `supply_flow`): a share λ of the upstream pad's outflow enters the pad at its
///   trailing-edge temperature and the supply makes up the rest of the pad's inflow.
/// - Flow balance (`supply_flow` Q_s, shared equally by the `grooves`): each groove mixes its fresh
///   oil Q_s/N at the supply temperature with all of the upstream pad's outflow, perfectly; the pad
///   draws its inflow at the mixed temperature and the rest drains. A pad drawing more than the
///   groove holds is starved (warned about by [`crate::plausibility`]; its film is still taken as
///   flooded at the mixed temperature).
fn mixed_inlet(thermal: &ThermalModel, grooves: usize, q_in: f64, q_out_up: f64, t_te_up: f64) -> (f64, f64, f64) {
    let q_out_up = q_out_up.max(0.0);
    let ts = thermal.supply_temperature;
    match thermal.supply_flow {
        Some(q_s) => {
            let fresh = q_s / grooves as f64;
            let held = fresh + q_out_up;
            ((fresh * ts + q_out_up * t_te_up) / held, fresh, held)
        }
        None => {
            let carried = thermal.mixing * q_out_up;
            if q_in <= 0.0 || carried >= q_in {
                (t_te_up, 0.0, f64::INFINITY)
            } else {
                ((carried * t_te_up + (q_in - carried) * ts) / q_in, q_in - carried, f64::INFINITY)
            }
        }
    }
}

/// The oil supply's balance at a thermal equilibrium.
#[derive(Debug, Clone, PartialEq)]
pub struct OilBalance {
    /// Fresh oil the bearing takes from the supply [m³/s].
    pub fresh_flow: f64,
    /// The drained oil's mixed temperature [°C]: all the heat the films make leaves with it (the
    /// pads give theirs to the oil around them), except what a journal held at a given
    /// temperature takes: ρ c_p Q_fresh (T_drain − T_supply) = Σ P − Σ Q_journal.
    pub drain_temperature: f64,
    /// Pads (0-based) that draw more than their groove holds.
    pub starved: Vec<usize>,
}

/// The oil supply's balance of a thermal equilibrium (`None` when isoviscous).
pub fn oil_balance(eq: &Equilibrium, thermal: &ThermalModel) -> Option<OilBalance> {
    let temps: Vec<PadTemperatures> = eq.pads.iter().map(|p| p.thermal).collect::<Option<_>>()?;
    let fresh: f64 = temps.iter().map(|t| t.fresh_flow).sum();
    let heat: f64 = eq.pads.iter().zip(&temps).map(|(p, t)| p.flow.power_loss - t.heat_to_journal).sum();
    let rho_c = thermal.lubricant.density * thermal.lubricant.specific_heat;
    let starved = eq
        .pads
        .iter()
        .zip(&temps)
        .enumerate()
        .filter(|(_, (p, t))| p.flow.inlet > t.groove_flow)
        .map(|(k, _)| k)
        .collect();
    Some(OilBalance {
        fresh_flow: fresh,
        drain_temperature: thermal.supply_temperature + heat / (rho_c * fresh),
        starved,
    })
}

/// The adiabatic model's journal temperature for the deformation: the mean film temperature.
fn mean_film_temperature(profiles: &[Profile]) -> f64 {
    profiles.iter().map(|p| p.nodes.iter().sum::<f64>() / p.nodes.len() as f64).sum::<f64>() / profiles.len() as f64
}

/// One pass of the deformation model ([`deformation`]): every pad's film deformation term at its
/// faces and nodes [m] and what it reports, from the films' last solve (their pressures) and the
/// temperatures `profiles` (with conduction: the pads' fields and the journal's temperature in
/// `walls`).
fn deformation_pass(
    model: &BearingModel,
    thermal: &ThermalModel,
    d: &Deformation,
    profiles: &[Profile],
    walls: Option<&(Vec<coupled::PadHeat>, f64)>,
) -> (Vec<(Vec<f64>, Vec<f64>)>, Vec<PadDeformation>) {
    use deformation::{PadBeam, PadState, film_deformation, journal_growth, shell_growth, through_thickness};
    let b = &model.bearing;
    let beam = PadBeam { surface_radius: b.radius + b.clearance, thickness: b.pad_thickness, length: b.length };
    let tj = match walls {
        Some((_, tj)) => *tj,
        None => mean_film_temperature(profiles),
    };
    let uj = journal_growth(d, b.radius, tj);
    let us = shell_growth(d, beam.pivot_radius());
    let t_oil = thermal.conduction.map(|c| c.housing_oil_temperature).unwrap_or(thermal.supply_temperature);
    let mut terms = Vec::with_capacity(model.films.len());
    let mut report = Vec::with_capacity(model.films.len());
    for (k, film) in model.films.iter().enumerate() {
        let pad = film.pad();
        let (faces, nodes) = film.arc_positions();
        let (pl, pt) = (pad.phi_leading(), pad.phi_trailing());
        let n = nodes.len();
        let edges = |inner: Vec<f64>, first: f64, last: f64| -> Vec<f64> {
            std::iter::once(first).chain(inner).chain(std::iter::once(last)).collect()
        };
        let phi = edges(nodes.iter().map(|x| x + pl).collect(), pl, pt);
        let load = edges(film.line_load(), 0.0, 0.0);
        let (gradient, mean) = match walls {
            Some((heat, _)) => {
                let h = &heat[k];
                let cols: Vec<(f64, f64)> = h.field.chunks(h.rows).map(through_thickness).collect();
                let w = |c: usize| if c == 0 || c == n - 1 { 1.5 } else { 1.0 };
                let mean = (0..n).map(|c| w(c) * cols[c].1).sum::<f64>() / (0..n).map(w).sum::<f64>();
                let g: Vec<f64> = cols.iter().map(|c| c.0).collect();
                (edges(g, cols[0].0, cols[n - 1].0), t_oil + mean)
            }
            None => (vec![0.0; n + 2], profiles[k].nodes.iter().sum::<f64>() / n as f64),
        };
        let state = PadState { phi: &phi, load: &load, gradient: &gradient, mean_temperature: mean };
        let at: Vec<f64> = faces.iter().chain(&nodes).map(|x| x + pl).chain([pl, pt, 0.0]).collect();
        let (dh, disp) = film_deformation(&beam, d, &state, b.radius, tj, &at);
        terms.push((dh[..=n].to_vec(), dh[n + 1..2 * n + 1].to_vec()));
        let pivot = at.len() - 1;
        let at_pivot = disp.total(pivot);
        let (worst, crown) = (0..at.len())
            .map(|i| (i, disp.total(i) - at_pivot))
            .fold((pivot, 0.0), |a, c| if c.1 > a.1 { c } else { a });
        report.push(PadDeformation {
            crown,
            thermal_bow: disp.bow[worst],
            elastic: disp.elastic[worst],
            hot_clearance: b.clearance * (1.0 - pad.preload) + us - uj + at_pivot,
            journal_growth: uj,
            shell_growth: us,
        });
    }
    (terms, report)
}

/// Static equilibrium at the converged temperature field (see the module docs), starting from
/// `start` (or cold). The films keep the converged viscosity profile.
pub fn thermal_equilibrium(
    model: &mut BearingModel,
    op: &OperatingPoint,
    thermal: &ThermalModel,
    start: Option<&Equilibrium>,
) -> Result<Equilibrium, SolveError> {
    let lub = thermal.lubricant;
    let mu_ref = model.bearing.viscosity;
    let rho_c = lub.density * lub.specific_heat;
    let pads = model.films.len();
    let up = upstream(model);
    let mut profiles: Vec<Profile> =
        model.films.iter().map(|f| Profile::uniform(f.arc_positions().1.len(), thermal.supply_temperature)).collect();
    let mut next = profiles.clone();
    let mut cells: Vec<CellFlows> = vec![CellFlows::default(); pads];
    let mut eq = match start {
        Some(s) => s.clone(),
        None => {
            for f in &mut model.films {
                f.clear_viscosity_ratios();
                f.clear_deformation();
            }
            mechanical_equilibrium(model, op)?
        }
    };
    let omega = op.omega;
    let r = model.bearing.radius;
    let l = model.bearing.length;
    // The unknowns: every pad's face temperatures and trailing-edge temperature, stacked.
    let stack = |ps: &[Profile]| -> Vec<f64> {
        ps.iter().flat_map(|p| p.faces.iter().copied().chain(std::iter::once(p.trailing))).collect()
    };
    let unstack = |x: &[f64], ps: &mut [Profile]| {
        let mut k = 0;
        for p in ps.iter_mut() {
            let n = p.nodes.len();
            p.faces.copy_from_slice(&x[k..k + n + 1]);
            for i in 0..n {
                p.nodes[i] = 0.5 * (p.faces[i] + p.faces[i + 1]);
            }
            p.trailing = x[k + n + 1];
            k += n + 2;
        }
    };
    // Heat into pads and journal: each pad's conductor, factored once.
    let conductors = match &thermal.conduction {
        Some(c) => coupled::conductors(model, c)?,
        None => Vec::new(),
    };
    let mut walls: Option<(Vec<coupled::PadHeat>, f64)> = None;
    let mut x = stack(&profiles);
    // With deformation the unknowns go on with every pad's deformation term at its faces and
    // nodes [µm], from the films' (a warm start's, or zero).
    let temperatures = x.len();
    let deform = thermal.deformation;
    if deform.is_some() {
        for f in &model.films {
            let n = f.arc_positions().1.len();
            match f.deformation() {
                Some((a, b)) => x.extend(a.iter().chain(&b).map(|v| v * 1e6)),
                None => x.extend(std::iter::repeat_n(0.0, 2 * n + 1)),
            }
        }
    }
    let mut deformed: Vec<PadDeformation> = Vec::new();
    let mut accel = Anderson::new(ANDERSON_DEPTH);
    let mut last_change = f64::INFINITY;
    for iteration in 0..MAX_ITERATIONS {
        unstack(&x, &mut profiles);
        if deform.is_some() {
            let mut k = temperatures;
            for f in &mut model.films {
                let n = f.arc_positions().1.len();
                let um = |v: &[f64]| -> Vec<f64> { v.iter().map(|u| u * 1e-6).collect() };
                f.set_deformation(&um(&x[k..k + n + 1]), &um(&x[k + n + 1..k + 2 * n + 1]));
                k += 2 * n + 1;
            }
        }
        // Viscosity along each pad from its profile, then the mechanical equilibrium.
        for (film, p) in model.films.iter_mut().zip(&profiles) {
            let ratio = |t: &f64| lub.viscosity(*t) / mu_ref;
            let faces: Vec<f64> = p.faces.iter().map(ratio).collect();
            let nodes: Vec<f64> = p.nodes.iter().map(ratio).collect();
            film.set_viscosity_ratios(&faces, &nodes);
        }
        eq = mechanical_equilibrium_from(model, op, Some(&eq))?;
        // Flows and dissipation at that equilibrium, then the temperatures they give.
        let mut flows = Vec::with_capacity(pads);
        for (film, c) in model.films.iter().zip(cells.iter_mut()) {
            flows.push(film.cell_flows(c));
        }
        let mixed: Vec<(f64, f64, f64)> = (0..pads)
            .map(|k| mixed_inlet(thermal, pads, flows[k].inlet, flows[up[k]].outlet, profiles[up[k]].trailing))
            .collect();
        let inlets: Vec<f64> = mixed.iter().map(|m| m.0).collect();
        if let Some(c) = &thermal.conduction {
            let (heat, tj) = coupled::pass(model, thermal, c, &conductors, &cells, &inlets);
            for (p, h) in next.iter_mut().zip(&heat) {
                let n = p.nodes.len();
                p.faces.copy_from_slice(&h.faces);
                for i in 0..n {
                    p.nodes[i] = 0.5 * (p.faces[i] + p.faces[i + 1]);
                }
                p.trailing = p.faces[n];
                p.heat = h.heat_to_oil;
            }
            walls = Some((heat, tj));
        } else {
            for k in 0..pads {
                let couette: Vec<f64> =
                    model.films[k].face_thickness().iter().map(|h| 0.5 * omega * r * h * l).collect();
                march(&cells[k], &couette, inlets[k], rho_c, &mut next[k]);
            }
        }
        let mut g = stack(&next);
        if let Some(d) = &deform {
            let (terms, report) = deformation_pass(model, thermal, d, &next, walls.as_ref());
            for (a, b) in &terms {
                g.extend(a.iter().chain(b).map(|v| v * 1e6));
            }
            deformed = report;
        }
        let change = g.iter().zip(&x).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        last_change = change;
        let hottest = g[..temperatures].iter().cloned().fold(f64::MIN, f64::max);
        if !(hottest <= MAX_TEMPERATURE) {
            return Err(SolveError::NoConvergence {
                what: format!(
                    "the thermal model (the film reaches {hottest:.0} °C, beyond the {MAX_TEMPERATURE} °C the viscosity law is used to)"
                ),
                iterations: iteration,
                residual: change,
            });
        }
        if change <= TOLERANCE {
            // The films hold the field `x` the equilibrium was solved with: report that one.
            for (k, p) in eq.pads.iter_mut().enumerate() {
                let pr = &profiles[k];
                let mean = pr.nodes.iter().sum::<f64>() / pr.nodes.len() as f64;
                let max = pr.faces.iter().cloned().fold(pr.trailing, f64::max);
                let mut t = PadTemperatures {
                    inlet: inlets[k],
                    max,
                    trailing_edge: pr.trailing,
                    mean,
                    effective_viscosity: lub.viscosity(mean),
                    heat_to_oil: next[k].heat,
                    pad_max: max,
                    pad_75: 0.0,
                    heat_to_pad: 0.0,
                    heat_to_journal: 0.0,
                    journal: None,
                    fresh_flow: mixed[k].1,
                    groove_flow: mixed[k].2,
                    deformation: deformed.get(k).copied(),
                };
                match &walls {
                    Some((heat, tj)) => {
                        let h = &heat[k];
                        t.pad_max = h.surface.iter().cloned().fold(f64::MIN, f64::max);
                        t.pad_75 = coupled::at_fraction(&h.positions, &h.surface, 0.75);
                        t.heat_to_pad = h.heat_to_pad;
                        t.heat_to_journal = h.heat_to_journal;
                        t.journal = Some(*tj);
                    }
                    None => {
                        // Adiabatic: the film is uniform across its thickness, the pad's
                        // surface at the bulk temperature of the faces.
                        let nf = pr.faces.len();
                        let pos: Vec<f64> = (0..nf).map(|f| (f as f64 + 0.5) / nf as f64).collect();
                        t.pad_75 = coupled::at_fraction(&pos, &pr.faces, 0.75);
                    }
                }
                p.thermal = Some(t);
            }
            eq.thermal_iterations = iteration + 1;
            return Ok(eq);
        }
        x = accel.next(&x, &g);
        // Keep the iterate where the viscosity law holds (an extrapolation may overshoot).
        for v in &mut x[..temperatures] {
            *v = v.clamp(thermal.supply_temperature - 50.0, MAX_TEMPERATURE);
        }
    }
    Err(SolveError::NoConvergence {
        what: "the thermal model's temperature field (largest change of the last pass, in K)".into(),
        iterations: MAX_ITERATIONS,
        residual: last_change,
    })
}
