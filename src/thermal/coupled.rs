//! One pass of the conducting thermal model over all pads: each pad's film and surface
//! temperatures as an affine function of the journal temperature ([`super::conduction`]), the
//! journal temperature from its heat balance (no net heat into it in steady running: what it takes
//! from the hot films it gives back to the cool ones) or as given, and each pad's heat flows.

use super::conduction::{Affine, FilmCell, PadConductor, PadSolid, heat_to_oil, solve_film, wall_heat};
use crate::error::SolveError;
use crate::film::CellFlows;
use crate::lubricant::{Conduction, ThermalModel};
use crate::model::BearingModel;

/// A pad's temperatures and heat flows after a pass.
#[derive(Debug, Clone, Default)]
pub(crate) struct PadHeat {
    /// Bulk film temperature at the faces (the leading face at the inlet temperature).
    pub faces: Vec<f64>,
    /// The pad's surface temperature at its columns.
    pub surface: Vec<f64>,
    /// Arc position of the columns' nodes, as fractions of the arc from the leading edge.
    pub positions: Vec<f64>,
    pub heat_to_oil: f64,
    /// Into the pad, as its back and sides give it to the oil (from its temperature field) [W].
    pub heat_to_pad: f64,
    pub heat_to_journal: f64,
    /// The pad's temperature rise above the oil around it at every node of its conduction grid
    /// (column by column, surface first) [K].
    pub field: Vec<f64>,
    /// Nodes per column of `field`.
    pub rows: usize,
}

/// Each pad's conductor, built once per equilibrium (the geometry does not change).
pub(crate) fn conductors(model: &BearingModel, c: &Conduction) -> Result<Vec<PadConductor>, SolveError> {
    let b = &model.bearing;
    model
        .films
        .iter()
        .map(|f| {
            let solid = PadSolid {
                inner_radius: b.radius + b.clearance,
                thickness: b.pad_thickness,
                length: b.length,
                arc: f.pad().arc,
                conductivity: c.pad_conductivity,
                back: c.convection,
                sides: c.side_convection,
                ends: c.end_convection,
            };
            PadConductor::new(&solid, f.arc_positions().1.len())
        })
        .collect()
}

/// The pass: every pad's temperatures for its inlet temperature `inlets[k]` and the flows and
/// dissipation `cells[k]` of the last mechanical equilibrium; and the journal temperature.
pub(crate) fn pass(
    model: &BearingModel,
    thermal: &ThermalModel,
    conduction: &Conduction,
    conductors: &[PadConductor],
    cells: &[CellFlows],
    inlets: &[f64],
) -> (Vec<PadHeat>, f64) {
    let lub = thermal.lubricant;
    let b = &model.bearing;
    let films: Vec<(Vec<f64>, f64)> = model.films.iter().map(|f| (f.node_thickness(), f.pad().arc)).collect();
    let cell = |k: usize| FilmCell {
        cells: &cells[k],
        h_nodes: &films[k].0,
        t_in: inlets[k],
        rho_c: lub.density * lub.specific_heat,
        k_oil: conduction.oil_conductivity,
        radius: b.radius,
        length: b.length,
        t_oil: conduction.housing_oil_temperature,
    };
    let solved: Vec<Affine> = (0..conductors.len()).map(|k| solve_film(&conductors[k], &cell(k))).collect();
    let tj = conduction.journal_temperature.unwrap_or_else(|| {
        let (h0, h1): (f64, f64) =
            solved.iter().fold((0.0, 0.0), |(a, b), s| (a + s.journal_heat.0, b + s.journal_heat.1));
        -h0 / h1
    });
    let out = solved
        .iter()
        .enumerate()
        .map(|(k, s)| {
            let t: Vec<f64> = s.base.iter().zip(&s.slope).map(|(a, b)| a + tj * b).collect();
            let film = cell(k);
            let cond = &conductors[k];
            let n = t.len() / 2;
            let (into_pad, into_journal) = wall_heat(cond, &film, &t, tj);
            let field = cond.field(&into_pad);
            let arc = films[k].1;
            let dth = arc / (n + 1) as f64;
            PadHeat {
                faces: std::iter::once(inlets[k]).chain(t[..n].iter().copied()).collect(),
                surface: t[n..].to_vec(),
                positions: (0..n).map(|i| (i + 1) as f64 * dth / arc).collect(),
                heat_to_oil: heat_to_oil(&film, &t),
                heat_to_pad: cond.heat_to_oil(&field),
                heat_to_journal: into_journal,
                rows: cond.rows(),
                field,
            }
        })
        .collect();
    (out, tj)
}

/// Linear interpolation of `values` at arc fraction `x` (clamped to the end columns).
pub(crate) fn at_fraction(positions: &[f64], values: &[f64], x: f64) -> f64 {
    let n = positions.len();
    if x <= positions[0] {
        return values[0];
    }
    for i in 1..n {
        if x <= positions[i] {
            let w = (x - positions[i - 1]) / (positions[i] - positions[i - 1]);
            return values[i - 1] + w * (values[i] - values[i - 1]);
        }
    }
    values[n - 1]
}
