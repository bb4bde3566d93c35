//! # tiltpad
//!
//! Tilting-pad journal bearings from the physics up: a finite-length Reynolds solver per pad
//! ([`film`]), static equilibrium of journal, pad tilts and pivot deflections
//! ([`equilibrium`]), pad film coefficient matrices and their exact frequency-dependent
//! condensation onto the journal, the "KC" reduction ([`reduction`]), next to the synchronous
//! one, and the single-pad two-DOF view of Wagner & Allaire (2022) ([`single_pad`]).
//!
//! Conventions (see `docs/theory.md`): X along the static load, Y 90° ahead in the
//! direction of rotation, angles from +X in the direction of rotation. Stiffness
//! `K_ab = −∂F_a/∂q_b`, damping `B_ab = −∂F_a/∂q̇_b` of the film force F on the journal.
//! Dimensionless values use the machined pad clearance Cp: K̄ = K Cp / W, B̄ = B Cp Ω / W,
//! S = μ N L D (R/Cp)² / W.
//!
//! The core does no I/O; the command-line adapter lives in `cli` (cargo feature `cli`, on by
//! default; the FMU builds the library without it).
//!
//! ```
//! use tiltpad::{BearingConfig, BearingModel, OperatingPoint, equilibrium::equilibrium};
//!
//! let bearing = BearingConfig::from_json(r#"{
//!     "journal_diameter": 0.1016, "length": 0.06096, "pad_clearance": 112e-6,
//!     "pads": { "count": 5, "arc_deg": 60, "pivot_offset": 0.5, "preload": 0.27, "first_pivot_deg": 36 },
//!     "lubricant": { "viscosity": 0.0067, "density": 860 }
//! }"#)?.validate()?;
//! let mut model = BearingModel::new(bearing);
//! let eq = equilibrium(&mut model, &OperatingPoint::new(7000.0, [10670.0, 0.0])?)?;
//! // KC-reduced coefficients at half, one and twice the running speed.
//! let c = eq.coefficients(&model, &[0.5, 1.0, 2.0]);
//! assert!(c[0].stiffness[(0, 0)] > c[1].stiffness[(0, 0)]); // stiffer below synchronous
//! assert!(c[0].damping[(0, 0)] < c[1].damping[(0, 0)]);     // less damped below synchronous
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod config;
pub mod dynamics;
pub mod equilibrium;
pub mod error;
pub mod film;
pub mod flow;
pub mod geometry;
pub mod lubricant;
pub mod model;
pub mod palette;
pub mod pivot;
pub mod plausibility;
pub mod reduction;
#[cfg(feature = "rerun")]
pub mod rerun;
#[cfg(feature = "ros2")]
pub mod ros2;
pub mod single_pad;
pub mod statics;
pub mod table_cache;
pub mod thermal;

pub use config::{BearingConfig, OperatingPoint};
pub use equilibrium::{Equilibrium, PadEquilibrium};
pub use error::{InputError, SolveError};
pub use film::{FilmState, PadCoefficients, PadFilm, PadLoads};
pub use geometry::{Bearing, Cavitation, Grid, PadGeometry};
pub use model::BearingModel;
pub use reduction::{BearingCoefficients, PadDynamics, reduce_at};
