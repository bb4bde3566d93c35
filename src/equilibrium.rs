//! The static equilibrium of a bearing: [`equilibrium`] is the mechanical solution
//! ([`crate::statics`]) for an isoviscous bearing, and the THD fixed point around it
//! ([`crate::thermal`]) for one with a thermal model. Everything of the statics is re-exported
//! here, so that `tiltpad::equilibrium::…` names it all. The split keeps the modules one-way:
//! `statics` ← `thermal` ← `equilibrium` (the thermal model calls the mechanical solver; only
//! this module chooses between them).

pub use crate::statics::*;

use crate::error::SolveError;
use crate::model::BearingModel;

/// Static equilibrium from a cold start (journal centred, pads aligned), at the converged
/// temperature field when the bearing has a thermal model ([`crate::thermal`]). Bistable pads
/// take their loaded state; if no equilibrium exists that way (the load falls where a pad's
/// loaded state ends), they take their unloaded state.
pub fn equilibrium(model: &mut BearingModel, op: &OperatingPoint) -> Result<Equilibrium, SolveError> {
    let result = match model.bearing.thermal {
        Some(t) => crate::thermal::thermal_equilibrium(model, op, &t, None),
        None => mechanical_equilibrium(model, op),
    };
    result.map_err(|e| beyond_capacity(&model.bearing, op, e))
}

/// A search that did not converge at a Sommerfeld number below that of any working bearing
/// ([`crate::geometry::SOMMERFELD_RANGE`]: 1e-3) failed because the load is more than the film carries at
/// this speed: as the journal nears the pads the film force rises so steeply that no pad tilt
/// balances (the "moment changes sign without a root" of a pad) or no step reduces the force
/// residual. Say that, with the load, the speed and the Sommerfeld number, instead of the
/// solver's iteration count. Other failures are returned as they are.
fn beyond_capacity(b: &crate::geometry::Bearing, op: &OperatingPoint, e: SolveError) -> SolveError {
    let SolveError::NoConvergence { what, .. } = &e else { return e };
    let load = op.load[0].hypot(op.load[1]);
    if !(load > 0.0) || b.thermal.is_some() {
        return e;
    }
    let s = b.sommerfeld(op.omega, load);
    if s >= MIN_SOMMERFELD {
        return e;
    }
    SolveError::FilmCollapse {
        detail: format!(
            "the load of {load:.4e} N exceeds what the film can carry at {:.0} rpm: Sommerfeld number {s:.3e}, below the \
             {MIN_SOMMERFELD:.0e} of working bearings (the equilibrium search found no balance: {what}); lower the load, \
             or raise the speed, viscosity or bearing size",
            crate::geometry::rad_s_to_rpm(op.omega)
        ),
    }
}

/// The smallest Sommerfeld number of working bearings (the plausibility check's lower limit).
const MIN_SOMMERFELD: f64 = crate::geometry::SOMMERFELD_RANGE.0;
