//! [`BearingModel`]: a validated bearing together with the film solvers of its pads.

use crate::error::SolveError;
use crate::film::{FilmState, PadFilm, PadLoads};
use crate::geometry::Bearing;

/// Journal kinematics in the bearing frame [m, m/s].
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Journal {
    pub x: f64,
    pub y: f64,
    pub vx: f64,
    pub vy: f64,
}

/// Pad DOF values: tilt δ [rad], radial pivot displacement ξ (outward) [m], and their rates.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PadMotion {
    pub tilt: f64,
    pub tilt_rate: f64,
    pub pivot: f64,
    pub pivot_rate: f64,
}

/// Total film force on the journal and the loads of every pad.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct BearingLoads {
    pub fx: f64,
    pub fy: f64,
    pub pads: Vec<PadLoads>,
}

impl BearingLoads {
    /// Smallest film thickness over all pads [m].
    pub fn min_film(&self) -> f64 {
        self.pads.iter().map(|p| p.min_film).fold(f64::INFINITY, f64::min)
    }
    /// Largest pressure over all pads [Pa].
    pub fn max_pressure(&self) -> f64 {
        self.pads.iter().map(|p| p.max_pressure).fold(0.0, f64::max)
    }
}

/// A bearing and one [`PadFilm`] per pad (the films hold the work storage and warm starts, so a
/// model is used by one thread at a time; clone the [`Bearing`] to build another).
pub struct BearingModel {
    pub bearing: Bearing,
    pub films: Vec<PadFilm>,
}

impl BearingModel {
    pub fn new(bearing: Bearing) -> Self {
        let films = (0..bearing.pads.len()).map(|i| PadFilm::new(&bearing, i)).collect();
        BearingModel { bearing, films }
    }

    /// Film state of one pad.
    pub fn film_state(journal: &Journal, pad: &PadMotion) -> FilmState {
        FilmState {
            x: journal.x,
            y: journal.y,
            vx: journal.vx,
            vy: journal.vy,
            tilt: pad.tilt,
            tilt_rate: pad.tilt_rate,
            pivot: pad.pivot,
            pivot_rate: pad.pivot_rate,
        }
    }

    /// Solve every pad's film for the given journal and pad motion at spin speed `omega`.
    pub fn evaluate(&mut self, journal: &Journal, pads: &[PadMotion], omega: f64) -> Result<BearingLoads, SolveError> {
        let mut out = BearingLoads { fx: 0.0, fy: 0.0, pads: Vec::with_capacity(pads.len()) };
        self.evaluate_into(journal, pads, omega, &mut out)?;
        Ok(out)
    }

    /// As [`evaluate`](Self::evaluate), reusing `out`'s storage (no allocation once sized).
    pub fn evaluate_into(
        &mut self,
        journal: &Journal,
        pads: &[PadMotion],
        omega: f64,
        out: &mut BearingLoads,
    ) -> Result<(), SolveError> {
        out.fx = 0.0;
        out.fy = 0.0;
        out.pads.clear();
        for (film, pad) in self.films.iter_mut().zip(pads) {
            let l = film.solve(&Self::film_state(journal, pad), omega)?;
            out.fx += l.fx;
            out.fy += l.fy;
            out.pads.push(l);
        }
        Ok(())
    }
}
