//! # tiltpad
//!
//! Tilting-pad journal bearings from the physics up: a finite-length Reynolds solver per pad
//! ([`film`]), static equilibrium of journal, pad tilts and pivot deflections
//! ([`equilibrium`]), pad film coefficient matrices and their exact frequency-dependent
//! condensation onto the journal, the "KC" reduction ([`reduction`]), next to the synchronous
//! one, and the single-pad two-DOF view of Wagner & Allaire (2022) ([`single_pad`]).
//!
//! Conventions (see `PHYSICS.md` of the project): X along the static load, Y 90° ahead in the
//! direction of rotation, angles from +X in the direction of rotation. Stiffness
//! `K_ab = −∂F_a/∂q_b`, damping `B_ab = −∂F_a/∂q̇_b` of the film force F on the journal.
//! Dimensionless values use the machined pad clearance Cp: K̄ = K Cp / W, B̄ = B Cp Ω / W,
//! S = μ N L D (R/Cp)² / W.
//!
//! The core does no I/O; the command-line adapter lives in [`cli`].

pub mod cli;
pub mod config;
pub mod equilibrium;
pub mod error;
pub mod film;
pub mod flow;
pub mod geometry;
pub mod model;
pub mod reduction;
pub mod single_pad;

pub use config::{BearingConfig, OperatingPoint};
pub use equilibrium::{Equilibrium, PadEquilibrium};
pub use error::{InputError, SolveError};
pub use film::{FilmState, PadCoefficients, PadFilm, PadLoads};
pub use geometry::{Bearing, Cavitation, Grid, PadGeometry};
pub use model::BearingModel;
pub use reduction::{BearingCoefficients, PadDynamics, reduce_at};
