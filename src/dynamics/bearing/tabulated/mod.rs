//! The tabulated bearing: every pad's film loads from a table built once per bearing
//! ([`table`]), interpolated, for hard real time.
//!
//! A pad's loads depend on three numbers (its film shape (a, b) and the direction of its drive,
//! see [`table`]); the table is built from exact film solves at its nodes, and its Catmull–Rom
//! interpolant and that interpolant's exact derivatives replace the film solve and the film
//! matrices. Pads of the same arc and pivot offset share one table. A laminar film's table holds
//! at every speed; a turbulent film's operator depends on the speed, so its tables are built at
//! the speeds Ω₀ · 1.01^k the run reaches and interpolated linearly between them.
//!
//! Two things keep it honest:
//! - **Anchored at the equilibrium.** Each pad's load is the table's plus the constant difference
//!   between the exact and the tabulated load at the static equilibrium of the current speed, so
//!   the model's equilibrium is the exact one and the table's error enters only with the motion.
//! - **Checked while it runs.** Every [`CHECK_INTERVAL`]-th evaluation solves every pad exactly
//!   at the same state and records the largest difference, relative to the exact force (floor
//!   1e-3 of the film's natural force); [`TabulationReport`] states it beside the bound the build
//!   measured between the nodes. A state outside the table (a film below the table's limit, or a
//!   pad far from the journal) is solved exactly, and counted.
//!
//! Flows and power are the equilibrium's at the current speed, as for the linear models (the
//! table holds loads only); the minimum film is the exact film thickness of the state.

pub(crate) mod table;

use std::collections::BTreeMap;
use std::sync::Arc;

use nalgebra::Matrix4;

use super::speed_table::SpeedTable;
use super::{
    BearingDynamics, BearingOutput, PadParams, PadRates, Row, add_pad_jacobian, film_state, pad_values, write_pad_rows,
};
use crate::dynamics::layout::{PadSlots, StateLayout};
use crate::error::SolveError;
use crate::film::{PadKinematics, PadLoads};
use crate::model::{BearingModel, Journal};
pub use table::ForceError;
pub use table::TableGrid;
use table::{PadTable, TableLoads};

/// Every this many evaluations the tabulated loads are checked against exact film solves.
pub const CHECK_INTERVAL: u64 = 512;

/// Newton iterations for a massless pad's rates on the interpolant.
const MAX_RATE_ITERATIONS: usize = 30;

/// A tabulated pad carrying less than this fraction of its film's natural force carries nothing.
const UNLOADED: f64 = 1e-6;

/// Ratio of neighbouring table speeds for a turbulent film.
const SPEED_SPACING: f64 = 1.01;

/// FNV-1a, 64 bit: a stable hash for cache keys (std's hasher may change between releases).
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| (h ^ b as u64).wrapping_mul(0x0100_0000_01b3))
}

/// What the tabulated model built and how well it held, for the run's report.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct TabulationReport {
    /// Distinct pad tables and the speeds they were built at.
    pub tables: usize,
    pub speeds: usize,
    /// Film solves spent on building (nodes) and validating, and the wall time [s].
    pub build_solves: usize,
    pub build_seconds: f64,
    /// Tables read from the store instead of built.
    pub cached: usize,
    /// Memory of all tables [bytes].
    pub memory: usize,
    /// The largest force errors the build measured between the nodes (the stated bound): on
    /// pads carrying at least 1 % of the film's natural force μ Ω R³ L / Cp², relative to their
    /// force; on the others relative to the natural force.
    pub stated_error: ForceError,
    /// Checks made during the run against exact solves, and the largest errors they found (the
    /// same two measures).
    pub checks: u64,
    pub checked_error: ForceError,
    /// Cells whose check failed (solved exactly when a state falls in them).
    pub poor_cells: usize,
    /// Pad evaluations outside the table or in such a cell, solved exactly instead.
    pub exact_fallbacks: u64,
}

impl std::fmt::Display for TabulationReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "film tables: {} pad table(s) at {} speed(s) ({} from the cache), {} film solves in {:.2} s, {:.1} MB; force error between \
             the nodes (every cell's centre checked; {} cells above 1e-2 / 1e-3 solved exactly) up to {:.2e} of a \
             loaded pad's force and {:.2e} of the natural force on lightly loaded pads; in {} checks of this run against exact solves {:.2e} and {:.2e}; {} pad evaluation(s) \
             outside the table solved exactly",
            self.tables,
            self.speeds,
            self.cached,
            self.build_solves,
            self.build_seconds,
            self.memory as f64 / 1e6,
            self.poor_cells,
            self.stated_error.loaded,
            self.stated_error.light,
            self.checks,
            self.checked_error.loaded,
            self.checked_error.light,
            self.exact_fallbacks
        )?;
        if self.checked_error.loaded > self.stated_error.loaded || self.checked_error.light > self.stated_error.light {
            write!(f, " (warning: a check exceeded the build's bound)")?;
        }
        Ok(())
    }
}

/// Where built tables are kept between runs (an adapter's: the core does no I/O). A table is
/// found by a key that names everything it depends on.
pub trait TableStore: Send + Sync {
    /// The bytes stored under `key`, if any.
    fn load(&self, key: &str) -> Option<Vec<u8>>;
    /// Keep `bytes` under `key` (failures are the store's to report; a run goes on without).
    fn save(&self, key: &str, bytes: &[u8]);
}

/// Keeps nothing.
pub struct NoStore;

impl TableStore for NoStore {
    fn load(&self, _key: &str) -> Option<Vec<u8>> {
        None
    }
    fn save(&self, _key: &str, _bytes: &[u8]) {}
}

/// Which tables a speed uses: the laminar ones (valid at every laminar speed) or those built at
/// the turbulent speed Ω₀ · 1.01^k.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum TableKey {
    Laminar,
    Speed(i64),
}

pub(crate) struct TabulatedBearing {
    /// The bearing's films: exact fallbacks, checks, the minimum film and table builds.
    pub model: BearingModel,
    pub params: PadParams,
    /// The equilibrium over speed (anchors, flows).
    pub speeds: SpeedTable,
    pub radial: Vec<f64>,
    /// The pad whose film stands for each distinct table, and each pad's index into them.
    shapes: Vec<usize>,
    shape_of: Vec<usize>,
    tables: BTreeMap<TableKey, Arc<Vec<PadTable>>>,
    omega0: f64,
    limit: f64,
    grid: TableGrid,
    /// The anchors (f_r, f_t) of each pad, for the speed they were computed at.
    anchors: Option<(f64, Vec<[f64; 2]>)>,
    evaluations: u64,
    report: TabulationReport,
    store: Arc<dyn TableStore>,
}

/// The film matrices of the film's last solve (zero when not `wanted`, e.g. an unloaded pad).
fn exact_matrices(film: &mut crate::film::PadFilm, wanted: bool) -> (Matrix4<f64>, Matrix4<f64>) {
    if wanted {
        let c = film.coefficients();
        (c.stiffness, c.damping)
    } else {
        (Matrix4::zeros(), Matrix4::zeros())
    }
}

/// The tables at a speed, and the second ones with their blend weight (a turbulent film between
/// two table speeds).
type TablesAt = (Arc<Vec<PadTable>>, Option<(Arc<Vec<PadTable>>, f64)>);

/// One pad evaluated: its loads and film matrices (zero when unloaded).
struct PadEval {
    loads: PadLoads,
    stiffness: Matrix4<f64>,
    damping: Matrix4<f64>,
    /// From the table (else an exact solve).
    tabulated: bool,
}

impl TabulatedBearing {
    /// Build the tables of `model` at spin speed `omega0` (the run's start) down to a minimum
    /// film of `limit` Cp, with the equilibrium table `speeds` (which starts at `omega0`).
    pub fn new(
        model: BearingModel,
        speeds: SpeedTable,
        omega0: f64,
        limit: f64,
        grid: TableGrid,
        store: Arc<dyn TableStore>,
    ) -> Result<Self, SolveError> {
        if model.films.iter().any(|f| f.deformation().is_some()) {
            return Err(SolveError::Invalid(crate::error::InputError::new(
                "thermal.pad_deformation",
                true,
                "false with the tabulated film model (its tables are of a rigid pad's film shape): use the exact one",
            )));
        }
        let params = PadParams::of(&model.bearing);
        // Pads whose films are the same up to their pivot angle share a table (the table is in
        // the pad frame and independent of the preload, which only shifts a).
        let mut shapes: Vec<usize> = Vec::new();
        let mut shape_of = Vec::new();
        for (k, f) in model.films.iter().enumerate() {
            let p = f.pad();
            let same = shapes.iter().position(|&j| {
                let q = model.films[j].pad();
                q.arc == p.arc && q.offset == p.offset && model.films[j].viscosity_profile() == f.viscosity_profile()
            });
            shape_of.push(same.unwrap_or_else(|| {
                shapes.push(k);
                shapes.len() - 1
            }));
        }
        let n = model.films.len();
        let mut b = TabulatedBearing {
            params,
            speeds,
            radial: vec![0.0; n],
            shapes,
            shape_of,
            tables: BTreeMap::new(),
            omega0,
            limit,
            grid,
            anchors: None,
            evaluations: 0,
            report: TabulationReport::default(),
            store,
            model,
        };
        b.tables_for(omega0)?;
        Ok(b)
    }

    /// The key of the tables at speed `omega`.
    fn key(&self, omega: f64) -> TableKey {
        if self.shapes.iter().all(|&j| self.model.films[j].is_laminar_at(omega)) {
            TableKey::Laminar
        } else {
            TableKey::Speed(((omega / self.omega0).ln() / SPEED_SPACING.ln()).round() as i64)
        }
    }

    fn key_speed(&self, key: TableKey, omega: f64) -> f64 {
        match key {
            TableKey::Laminar => omega,
            TableKey::Speed(k) => self.omega0 * SPEED_SPACING.powi(k as i32),
        }
    }

    /// Build (once) the tables of `key`, built at `omega`.
    fn build(&mut self, key: TableKey, omega: f64) -> Result<Arc<Vec<PadTable>>, SolveError> {
        if let Some(t) = self.tables.get(&key) {
            return Ok(t.clone());
        }
        let start = std::time::Instant::now();
        let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
        let mut built = Vec::new();
        for &j in &self.shapes {
            let film = &self.model.films[j];
            let fail = |e: String| SolveError::NoConvergence {
                what: format!("the film table of the pad at {:.1} deg: {e}", film.pad().pivot_angle.to_degrees()),
                iterations: 0,
                residual: f64::NAN,
            };
            // Everything the table depends on: the bearing (its films' grid, geometry, lubricant,
            // flow model), the film's viscosity profile, the table's grid and limit, and the speed
            // for a turbulent film (a laminar table holds at every speed).
            let speed = match key {
                TableKey::Laminar => String::from("laminar"),
                TableKey::Speed(_) => format!("{:016x}", omega.to_bits()),
            };
            // A laminar table serves every viscosity (its loads scale with it): the key leaves the
            // viscosity out, and the table is scaled to the bearing's (`set_viscosity`).
            let mut keyed = self.model.bearing.clone();
            if key == TableKey::Laminar {
                keyed.viscosity = 1.0;
            }
            let description = format!(
                "{:?}|pad {j}|{:?}|{:?}|{:016x}|{speed}|{}|{}|v2",
                keyed,
                film.viscosity_profile(),
                self.grid,
                self.limit.to_bits(),
                table::POOR_LOADED,
                table::POOR_LIGHT
            );
            let store_key = format!("{:016x}", fnv1a(description.as_bytes()));
            let cached =
                self.store.load(&store_key).and_then(|b| PadTable::from_bytes(film, self.limit, self.grid, &b));
            let mut t = match cached {
                Some(t) => {
                    self.report.cached += 1;
                    t
                }
                None => {
                    let t = PadTable::build(film, omega, self.limit, self.grid, threads).map_err(fail)?;
                    // Nodes and cell centres.
                    self.report.build_solves += 2 * t.nodes();
                    self.store.save(&store_key, &t.to_bytes());
                    t
                }
            };
            if key == TableKey::Laminar {
                t.set_viscosity(self.model.bearing.viscosity);
            }
            self.report.memory += t.memory();
            self.report.stated_error = self.report.stated_error.max(t.stated_error());
            self.report.poor_cells += t.poor_cells();
            self.report.tables += 1;
            built.push(t);
        }
        self.report.speeds += 1;
        self.report.build_seconds += start.elapsed().as_secs_f64();
        let t = Arc::new(built);
        self.tables.insert(key, t.clone());
        Ok(t)
    }

    /// The tables at `omega` and the blend weight of the second (turbulent films between two
    /// table speeds).
    #[allow(clippy::type_complexity)]
    fn tables_for(&mut self, omega: f64) -> Result<TablesAt, SolveError> {
        match self.key(omega) {
            TableKey::Laminar => Ok((self.build(TableKey::Laminar, omega)?, None)),
            TableKey::Speed(_) => {
                let position = (omega / self.omega0).ln() / SPEED_SPACING.ln();
                let k = position.floor() as i64;
                let (lo, hi) = (TableKey::Speed(k), TableKey::Speed(k + 1));
                let (w_lo, w_hi) = (self.key_speed(lo, omega), self.key_speed(hi, omega));
                let w = (omega - w_lo) / (w_hi - w_lo);
                // A table speed that is itself laminar uses the laminar tables.
                let at = |b: &mut Self, key: TableKey, speed: f64| {
                    let key = if b.key(speed) == TableKey::Laminar { TableKey::Laminar } else { key };
                    b.build(key, speed)
                };
                let a = at(self, lo, w_lo)?;
                if w == 0.0 {
                    return Ok((a, None));
                }
                let b = at(self, hi, w_hi)?;
                Ok((a, Some((b, w))))
            }
        }
    }

    /// Pad `k`'s tabulated loads at kinematics `kin` (None outside the table).
    fn table_loads(tables: &TablesAt, shape: usize, kin: &PadKinematics, omega: f64) -> Option<TableLoads> {
        let a = tables.0[shape].loads(kin, omega)?;
        let Some((second, w)) = &tables.1 else { return Some(a) };
        let b = second[shape].loads(kin, omega)?;
        let mix = |x: f64, y: f64| x + w * (y - x);
        let mut out = a;
        out.fr = mix(a.fr, b.fr);
        out.ft = mix(a.ft, b.ft);
        out.max_pressure = mix(a.max_pressure, b.max_pressure);
        for i in 0..4 {
            out.d_fr[i] = mix(a.d_fr[i], b.d_fr[i]);
            out.d_ft[i] = mix(a.d_ft[i], b.d_ft[i]);
        }
        Some(out)
    }

    /// Each pad's anchor at `omega`: the exact load at the equilibrium of that speed minus the
    /// table's there (pad frame).
    fn anchors_at(&mut self, omega: f64) -> Result<(), SolveError> {
        if self.anchors.as_ref().is_some_and(|(w, _)| *w == omega) {
            return Ok(());
        }
        let tables = self.tables_for(omega)?;
        let (point, _) = self.speeds.at(omega)?;
        let point = point.clone();
        let j = Journal { x: point.x, y: point.y, vx: 0.0, vy: 0.0 };
        let mut out = Vec::with_capacity(point.pads.len());
        for (k, (film, p)) in self.model.films.iter().zip(&point.pads).enumerate() {
            let kin = film.pad_kinematics(&film_state(&j, &[p.tilt, 0.0, p.pivot, 0.0]));
            let (sp, cpv) = film.pivot_sin_cos();
            let exact = [p.loads[0] * cpv + p.loads[1] * sp, -p.loads[0] * sp + p.loads[1] * cpv];
            let anchor = match Self::table_loads(&tables, self.shape_of[k], &kin, omega) {
                Some(t) if p.loaded => [exact[0] - t.fr, exact[1] - t.ft],
                _ => [0.0, 0.0],
            };
            out.push(anchor);
        }
        self.anchors = Some((omega, out));
        Ok(())
    }

    /// Pad `k`'s anchor at the speed of the last [`anchors_at`](Self::anchors_at).
    fn anchor(&self, k: usize) -> [f64; 2] {
        self.anchors.as_ref().map_or([0.0; 2], |(_, a)| a[k])
    }

    /// Pad `k` at DOF values `v`: from the table if the state is inside it, else solved exactly.
    #[allow(clippy::too_many_arguments)]
    fn pad_eval(
        &mut self,
        tables: &TablesAt,
        k: usize,
        j: &Journal,
        v: &[f64; 4],
        omega: f64,
    ) -> Result<PadEval, SolveError> {
        let anchor = self.anchor(k);
        let film = &mut self.model.films[k];
        let fs = film_state(j, v);
        let kin = film.pad_kinematics(&fs);
        let Some(t) = Self::table_loads(tables, self.shape_of[k], &kin, omega) else {
            self.report.exact_fallbacks += 1;
            let loads = film.solve(&fs, omega)?;
            let (stiffness, damping) = exact_matrices(film, loads.loaded);
            return Ok(PadEval { loads, stiffness, damping, tabulated: false });
        };
        // The interpolant ripples about zero where the exact film is cavitated whole (up to about
        // 1e-8 of the natural force, measured on the five-pad example's top pad): below 1e-6 of
        // the natural force a pad counts as carrying nothing (the exact model's own threshold
        // is 1e-9, where its loads are exact).
        let floor = UNLOADED * film.natural_force(omega);
        let loaded = t.fr * t.fr + t.ft * t.ft > floor * floor;
        let (fr, ft) = if loaded { (t.fr + anchor[0], t.ft + anchor[1]) } else { (0.0, 0.0) };
        let (sp, cpv) = film.pivot_sin_cos();
        let (cp, rpiv) = (film.clearance(), film.pivot_radius());
        let loads = PadLoads {
            fx: fr * cpv - ft * sp,
            fy: fr * sp + ft * cpv,
            moment: rpiv * ft,
            radial: -fr,
            // (set by `evaluate`, which needs it once per pad, not per constraint iteration)
            min_film: f64::INFINITY,
            max_pressure: if loaded { t.max_pressure } else { 0.0 },
            loaded,
            flooded: false,
        };
        let (mut stiffness, mut damping) = (Matrix4::zeros(), Matrix4::zeros());
        if loaded {
            // ∂(a, b)/∂q for q = (x, y, δ, ξ); the rates' are the same for q̇.
            let da = [cpv / cp, sp / cp, 0.0, -1.0 / cp];
            let db = [-sp / cp, cpv / cp, rpiv / cp, 0.0];
            let w = tables.0[self.shape_of[k]].couette(omega);
            for q in 0..4 {
                // s₁ = Ω κ a − 2 ḃ, s₂ = Ω κ b + 2 ȧ.
                let pos = |d: &[f64; 4]| d[0] * da[q] + d[1] * db[q] + d[2] * w * da[q] + d[3] * w * db[q];
                let vel = |d: &[f64; 4]| -2.0 * d[2] * db[q] + 2.0 * d[3] * da[q];
                let (dfr_q, dft_q) = (pos(&t.d_fr), pos(&t.d_ft));
                let (dfr_v, dft_v) = (vel(&t.d_fr), vel(&t.d_ft));
                // L = (fx, fy, M, Fr) from (f_r, f_t); K = −∂L/∂q, B = −∂L/∂q̇.
                let rows = |dr: f64, dt: f64| [dr * cpv - dt * sp, dr * sp + dt * cpv, rpiv * dt, -dr];
                let (kq, bq) = (rows(dfr_q, dft_q), rows(dfr_v, dft_v));
                for a in 0..4 {
                    stiffness[(a, q)] = -kq[a];
                    damping[(a, q)] = -bq[a];
                }
            }
        }
        Ok(PadEval { loads, stiffness, damping, tabulated: true })
    }

    /// Pad `k`'s loads with its condensed massless rates solved from their constraints on the
    /// interpolant (Newton with its exact derivatives), warm started from `warm`.
    #[allow(clippy::too_many_arguments)]
    fn solve_pad(
        &mut self,
        tables: &TablesAt,
        k: usize,
        s: &PadSlots,
        j: &Journal,
        y: &[f64],
        warm: PadRates,
        omega: f64,
    ) -> Result<(PadRates, PadEval), SolveError> {
        let massless_tilt = s.tilt.is_some() && s.tilt_rate.is_none();
        let massless_pivot = s.pivot.is_some() && s.pivot_rate.is_none();
        if !(massless_tilt || massless_pivot) {
            let v = pad_values(s, y, &PadRates::default());
            return Ok((PadRates::default(), self.pad_eval(tables, k, j, &v, omega)?));
        }
        let fp = self.params.pivot_force(k, pad_values(s, y, &PadRates::default())[2]).0;
        let natural = self.model.films[k].natural_force(omega);
        let rpiv = self.model.films[k].pivot_radius();
        let mut rate = warm;
        let mut e = self.pad_eval(tables, k, j, &pad_values(s, y, &rate), omega)?;
        if !e.loads.loaded && rate != PadRates::default() {
            rate = PadRates::default();
            e = self.pad_eval(tables, k, j, &pad_values(s, y, &rate), omega)?;
        }
        if !e.tabulated {
            return self.solve_pad_exactly(k, s, j, y, warm, omega);
        }
        if !e.loads.loaded {
            return Ok((rate, e));
        }
        for _ in 0..MAX_RATE_ITERATIONS {
            let r_tilt = if massless_tilt { e.loads.moment } else { 0.0 };
            let r_piv = if massless_pivot { e.loads.radial - fp } else { 0.0 };
            let scale = (e.loads.fx * e.loads.fx + e.loads.fy * e.loads.fy).sqrt().max(1e-6 * natural);
            if r_tilt.abs() <= 1e-10 * scale * rpiv && r_piv.abs() <= 1e-10 * scale {
                return Ok((rate, e));
            }
            // ∂M/∂δ̇ = −B_δδ, ∂M/∂ξ̇ = −B_δξ, ∂Fr/∂δ̇ = −B_ξδ, ∂Fr/∂ξ̇ = −B_ξξ.
            let b = &e.damping;
            let mut next = rate;
            match (massless_tilt, massless_pivot) {
                (true, false) => next.tilt_rate += r_tilt / b[(2, 2)],
                (false, true) => next.pivot_rate += r_piv / b[(3, 3)],
                _ => {
                    let (a11, a12, a21, a22) = (-b[(2, 2)], -b[(2, 3)], -b[(3, 2)], -b[(3, 3)]);
                    let det = a11 * a22 - a12 * a21;
                    next.tilt_rate -= (a22 * r_tilt - a12 * r_piv) / det;
                    next.pivot_rate -= (a11 * r_piv - a21 * r_tilt) / det;
                }
            }
            if !(next.tilt_rate.is_finite() && next.pivot_rate.is_finite()) {
                break;
            }
            // A step this small (1e-4 of the film's natural squeeze velocity Cp Ω; the warm start
            // of an integrator step is usually within it of the root) leaves a residual of the
            // order of its square, 1e-8 of the load: the loads follow it linearly, without another
            // interpolation (∂L/∂rate = −B's columns).
            let step = [next.tilt_rate - rate.tilt_rate, next.pivot_rate - rate.pivot_rate];
            let (cp, w) = (self.model.films[k].clearance(), omega.abs().max(1.0));
            if step[0].abs() * rpiv <= 1e-4 * cp * w && step[1].abs() <= 1e-4 * cp * w {
                let d = e.damping;
                let shift = |row: usize| -(d[(row, 2)] * step[0] + d[(row, 3)] * step[1]);
                e.loads.fx += shift(0);
                e.loads.fy += shift(1);
                e.loads.moment += shift(2);
                e.loads.radial += shift(3);
                return Ok((next, e));
            }
            let n = self.pad_eval(tables, k, j, &pad_values(s, y, &next), omega)?;
            if !n.tabulated {
                return self.solve_pad_exactly(k, s, j, y, warm, omega);
            }
            if n.loads.loaded {
                rate = next;
                e = n;
                continue;
            }
            // Past the unloading boundary: bisect along the step for the last loaded rate (there
            // the pad's load vanishes, and its constraint with it).
            let (start, end) = (rate, next);
            let (mut lo, mut hi) = (0.0, 1.0);
            for _ in 0..40 {
                let mid = 0.5 * (lo + hi);
                let at = PadRates {
                    tilt_rate: start.tilt_rate + mid * (end.tilt_rate - start.tilt_rate),
                    pivot_rate: start.pivot_rate + mid * (end.pivot_rate - start.pivot_rate),
                };
                let m = self.pad_eval(tables, k, j, &pad_values(s, y, &at), omega)?;
                if m.loads.loaded {
                    lo = mid;
                    rate = at;
                    e = m;
                } else {
                    hi = mid;
                }
                if hi - lo <= 1e-12 {
                    break;
                }
            }
            return Ok((rate, e));
        }
        // The interpolant's constraint did not converge (a rate where the table is barely
        // smooth enough): the exact film settles it.
        self.solve_pad_exactly(k, s, j, y, warm, omega)
    }

    /// Pad `k` solved exactly (with its massless rates), counted as a fallback.
    #[allow(clippy::too_many_arguments)]
    fn solve_pad_exactly(
        &mut self,
        k: usize,
        s: &PadSlots,
        j: &Journal,
        y: &[f64],
        warm: PadRates,
        omega: f64,
    ) -> Result<(PadRates, PadEval), SolveError> {
        self.report.exact_fallbacks += 1;
        let film = &mut self.model.films[k];
        let (rate, loads) = super::nonlinear::solve_condensed(film, s, &self.params, k, j, y, warm, omega, 12)?;
        let (stiffness, damping) = exact_matrices(film, loads.loaded);
        Ok((rate, PadEval { loads, stiffness, damping, tabulated: false }))
    }

    /// The flows and power of the equilibrium at `omega` (the table holds loads only).
    pub fn flows(&mut self, omega: f64) -> Result<Vec<crate::film::PadFlow>, SolveError> {
        Ok(self.speeds.at(omega)?.0.pads.iter().map(|p| p.flow).collect())
    }
}

impl BearingDynamics for TabulatedBearing {
    fn evaluate(
        &mut self,
        layout: &StateLayout,
        omega: f64,
        j: &Journal,
        y: &[f64],
        dy: &mut [f64],
        warm: &[PadRates],
        rates: &mut [PadRates],
    ) -> Result<BearingOutput, SolveError> {
        let tables = self.tables_for(omega)?;
        self.anchors_at(omega)?;
        let mut out = BearingOutput { min_film: f64::INFINITY, ..Default::default() };
        self.evaluations += 1;
        let check = self.evaluations % CHECK_INTERVAL == 1;
        for k in 0..layout.pads.len() {
            let s = layout.pads[k];
            let (rate, e) = self.solve_pad(&tables, k, &s, j, y, warm[k], omega)?;
            rates[k] = rate;
            let mut l = e.loads;
            let v = pad_values(&s, y, &rate);
            if e.tabulated {
                l.min_film = self.model.films[k].min_film(&film_state(j, &v));
            }
            self.radial[k] = l.radial;
            let fp = self.params.pivot_force(k, v[2]).0;
            write_pad_rows(&s, &self.params, &v, l.moment, l.radial, fp, l.loaded, dy);
            out.fx += l.fx;
            out.fy += l.fy;
            out.min_film = out.min_film.min(l.min_film);
            out.max_pressure = out.max_pressure.max(l.max_pressure);
            if check && e.tabulated {
                let film = &mut self.model.films[k];
                let exact = film.solve(&film_state(j, &v), omega)?;
                let err = (l.fx - exact.fx).hypot(l.fy - exact.fy);
                self.report.checks += 1;
                self.report.checked_error.add(err, exact.fx.hypot(exact.fy), film.natural_force(omega));
            }
        }
        Ok(out)
    }

    /// Solve the algebraic rates of `y` from their constraints (as the condensed layout does at
    /// every evaluation), warm started from their values.
    fn make_consistent(
        &mut self,
        layout: &StateLayout,
        omega: f64,
        j: &Journal,
        y: &mut [f64],
    ) -> Result<usize, SolveError> {
        let tables = self.tables_for(omega)?;
        self.anchors_at(omega)?;
        for k in 0..layout.pads.len() {
            let s = layout.pads[k];
            let Some((condensed, warm)) = super::algebraic_as_condensed(&s, y) else { continue };
            let (rate, _) = self.solve_pad(&tables, k, &condensed, j, y, warm, omega)?;
            super::write_algebraic_rates(&s, &rate, y);
        }
        Ok(0)
    }

    /// The bearing's Jacobian rows at `y`, from every pad's interpolated film matrices.
    fn jacobian(
        &mut self,
        layout: &StateLayout,
        omega: f64,
        j: &Journal,
        y: &[f64],
        rates: &[PadRates],
        add: &mut dyn FnMut(Row, usize, f64),
    ) -> Result<(), SolveError> {
        let tables = self.tables_for(omega)?;
        self.anchors_at(omega)?;
        for k in 0..layout.pads.len() {
            let s = &layout.pads[k];
            let v = pad_values(s, y, &rates[k]);
            let e = self.pad_eval(&tables, k, j, &v, omega)?;
            let kp = self.params.pivot_force(k, v[2]).1;
            add_pad_jacobian(layout, k, s, &self.params, &e.stiffness, &e.damping, kp, e.loads.loaded, &mut *add);
        }
        Ok(())
    }

    fn min_film(&mut self, layout: &StateLayout, _omega: f64, j: &Journal, y: &[f64]) -> f64 {
        let none = PadRates::default();
        super::min_film_of(&self.model.films, j, &mut |k| pad_values(&layout.pads[k], y, &none))
    }

    fn pad_flows(
        &mut self,
        _layout: &StateLayout,
        omega: f64,
        _j: &Journal,
        _y: &[f64],
        _rates: &[PadRates],
    ) -> Result<Vec<crate::film::PadFlow>, SolveError> {
        self.flows(omega)
    }

    fn last_flows(&mut self, omega: f64) -> Result<crate::equilibrium::BearingFlow, SolveError> {
        use crate::equilibrium::BearingFlow;
        Ok(self.flows(omega)?.iter().fold(BearingFlow::default(), |a, p| a.plus(p)))
    }

    fn geometry(&self) -> &crate::geometry::Bearing {
        &self.model.bearing
    }

    fn radial_loads(&self) -> &[f64] {
        &self.radial
    }

    fn tabulation_report(&self) -> Option<TabulationReport> {
        Some(self.report)
    }
}
