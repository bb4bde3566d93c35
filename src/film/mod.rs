//! The finite-length Reynolds equation on one pad ([`PadFilm`]).
//!
//! In the variables θ (arc angle), z̄ = z/R, h̄ = h/Cp and p̄ = p Cp²/(μ R²) the isoviscous
//! Reynolds equation reads
//!
//! `∂θ(g_s h̄³ ∂θ p̄) + ∂z̄(g_z h̄³ ∂z̄ p̄) = 6 Ω ∂θ h̄ + 12 ∂t h̄`
//!
//! (flow factors g = 1 when laminar, see [`crate::flow`]). p̄ has units of 1/s, so the scaling
//! stays valid at zero speed (pure squeeze). Boundary conditions: p = 0 on the leading and
//! trailing edges and both axial ends. Central differences on a uniform grid, conductances
//! evaluated at cell faces from the exact film thickness.
//!
//! Speed comes from the structure of the problem: h does not vary axially, so the discrete
//! operator on the half-pad (mirror symmetry at the mid-plane) is diagonalised exactly by the
//! odd discrete sine modes in z. A pad whose pressure stays non-negative is solved by `nz/2`
//! symmetric tridiagonal solves. When any node would go negative, the Swift–Stieber condition is
//! imposed as a complementarity problem ([`lcp`]); Gümbel clips the full-film solution.
//! Perturbation (dynamic-coefficient) solves reuse whichever factorisation the static solve used.
//! Nothing in [`PadFilm::solve`] or [`PadFilm::coefficients`] allocates.

mod capacitance;
mod flows;
mod free_set;
mod grid;
mod lcp;
mod modal;
mod perturbation;
mod shape;

pub(crate) use flows::CellFlows;
pub use flows::PadFlow;
use perturbation::Squeeze;
pub(crate) use shape::PadKinematics;

use nalgebra::Matrix4;

use crate::error::SolveError;
use crate::geometry::{Bearing, Cavitation, PadGeometry};
use grid::PadGrid;
use lcp::{BandedCholesky, Stencil};

/// Kinematics of the film boundaries of one pad (dimensional, bearing frame).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct FilmState {
    /// Journal centre [m].
    pub x: f64,
    pub y: f64,
    /// Journal centre velocity [m/s].
    pub vx: f64,
    pub vy: f64,
    /// Pad tilt δ [rad] and its rate [rad/s].
    pub tilt: f64,
    pub tilt_rate: f64,
    /// Radial pivot displacement ξ (outward) [m] and its rate [m/s].
    pub pivot: f64,
    pub pivot_rate: f64,
}

/// Loads and film extremes of one pad.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PadLoads {
    /// Film force on the journal [N], bearing frame.
    pub fx: f64,
    pub fy: f64,
    /// Film moment on the pad about its pivot [N m] (positive increases the tilt).
    pub moment: f64,
    /// Film force on the pad along the pivot line, outward [N].
    pub radial: f64,
    /// Minimum film thickness over the pad [m].
    pub min_film: f64,
    /// Maximum film pressure [Pa].
    pub max_pressure: f64,
    /// False when the whole film is cavitated (the pad carries nothing).
    pub loaded: bool,
    /// The film is uniform (parallel to the journal) and unpressurised but flooded: it carries
    /// nothing, and its perturbations are those of a full film (see [`PadFilm::solve`]).
    pub flooded: bool,
}

/// Film stiffness and damping matrices of one pad in q = (x, y, δ, ξ):
/// `K_ab = −∂F_a/∂q_b`, `B_ab = −∂F_a/∂q̇_b`, F = (Fx, Fy, M, Fr). Units N/m, N, N m/rad, ...
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PadCoefficients {
    pub stiffness: Matrix4<f64>,
    pub damping: Matrix4<f64>,
}

/// How the last solve obtained its pressure field.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Path {
    /// Axial modes, full film valid (no node negative, or no cavitation model).
    Modal,
    /// Axial modes, negative pressures clipped (Gümbel).
    Clipped,
    /// Swift–Stieber complementarity, few cavitated nodes: capacitance correction of the modes.
    Capacitance,
    /// Swift–Stieber complementarity on the banded factorisation.
    ActiveSet,
}

/// The Reynolds solver of one pad. Its parts live as long as they stay valid: the pad's grid
/// and operator constants (built once), the film properties set between solves (viscosity along
/// the arc, the flooded margin), what the last solve leaves for the perturbation and flow passes
/// that follow it (film, operator, factors, field, loads), and the perturbation's scratch.
#[derive(Clone)]
pub struct PadFilm {
    grid: PadGrid,
    properties: FilmProperties,
    last: LastSolve,
    scratch: Scratch,
}

/// Set between solves: by the thermal model (viscosity) and the time-domain model (how far a
/// flooded film may fall below the groove pressure).
#[derive(Clone)]
struct FilmProperties {
    /// Viscosity over the reference viscosity at the θ-faces and nodes (1 when isoviscous; the
    /// thermal model sets a profile along the arc, uniform across the film and axially).
    visc_face: Vec<f64>,
    /// Their mean along the arc (the pad's nominal Reynolds number uses it).
    visc_mean: f64,
    visc_node: Vec<f64>,
    /// The pad's deformation (thermal and elastic) and the hot clearances' change of the film
    /// thickness, over Cp, at the θ-faces and nodes (empty: the rigid, cold film). Frozen in the
    /// perturbations: the coefficients are those of the deformed film.
    deform_face: Vec<f64>,
    deform_node: Vec<f64>,
    /// Its least-squares fit d0 + dc cos φ + ds sin φ over the faces and nodes [m].
    deform_fit: [f64; 3],
    /// How far below the groove pressure a full film may fall before it cavitates, in units of
    /// the field (0: the Reynolds condition p ≥ 0; see [`set_flooded_margin`](PadFilm::set_flooded_margin)).
    flooded_margin: f64,
}

/// What the last solve leaves: the state's film and operator, the factors it solved with, the
/// pressure field and its loads. The perturbation, the rate shift and the flows reuse it.
#[derive(Clone)]
struct LastSolve {
    omega: f64,
    h_node: Vec<f64>,
    h_face: Vec<f64>,
    a_face: Vec<f64>,
    c_node: Vec<f64>,
    rhs: Vec<f64>,
    /// Modal amplitudes `[i·m + k]` and reciprocal LDLᵀ pivots of each mode's tridiagonal
    /// (node-major: see [`modal`]).
    modes: Vec<f64>,
    inv_d: Vec<f64>,
    /// Half-pad pressure field `[i·m + j − 1]` (p̄).
    field: Vec<f64>,
    cavitated: Vec<bool>,
    chol: BandedCholesky,
    cap: capacitance::Capacitance,
    free: free_set::FreeSet,
    /// On the active-set path: the factors of the last solve are the free set's (else the
    /// banded ones).
    dense_free_set: bool,
    path: Path,
    solved: bool,
    /// The pad's turbulence intermittency γ of the last solve.
    gamma: f64,
    /// Active-set steps of the last Swift–Stieber solve (0 on the modal path).
    last_lcp_steps: usize,
    /// The loads of the last solve (or rate shift).
    last_loads: PadLoads,
    /// Squeeze responses of the last solve per unit tilt rate and pivot rate.
    squeeze: [Squeeze; 2],
}

/// Work storage of the perturbation passes (no value survives a call).
#[derive(Clone)]
struct Scratch {
    work_col: Vec<f64>,
    work_modes: Vec<f64>,
    work_pert: Vec<f64>,
    work_field: Vec<f64>,
    a_pert: Vec<f64>,
    c_pert: Vec<f64>,
    da_face: Vec<f64>,
    dc_node: Vec<f64>,
}

impl PadFilm {
    /// Build the solver of pad `index` of `bearing`.
    pub fn new(bearing: &Bearing, index: usize) -> Self {
        let grid = PadGrid::new(bearing, index);
        let (n, m) = (grid.n, grid.m);
        PadFilm {
            properties: FilmProperties {
                visc_face: vec![1.0; n + 1],
                visc_mean: 1.0,
                visc_node: vec![1.0; n],
                deform_face: Vec::new(),
                deform_node: Vec::new(),
                deform_fit: [0.0; 3],
                flooded_margin: 0.0,
            },
            last: LastSolve {
                omega: 0.0,
                h_node: vec![0.0; n],
                h_face: vec![0.0; n + 1],
                a_face: vec![0.0; n + 1],
                c_node: vec![0.0; n],
                rhs: vec![0.0; n],
                modes: vec![0.0; m * n],
                inv_d: vec![0.0; m * n],
                field: vec![0.0; n * m],
                cavitated: vec![false; n * m],
                chol: BandedCholesky::new(n, m),
                cap: capacitance::Capacitance::new(n, m),
                free: free_set::FreeSet::new(),
                dense_free_set: false,
                path: Path::Modal,
                solved: false,
                gamma: 0.0,
                last_lcp_steps: 0,
                last_loads: PadLoads::default(),
                squeeze: [Squeeze::new(n, m), Squeeze::new(n, m)],
            },
            scratch: Scratch {
                work_col: vec![0.0; n],
                work_modes: vec![0.0; m * n],
                work_pert: vec![0.0; m * n],
                work_field: vec![0.0; n * m],
                a_pert: vec![0.0; n + 1],
                c_pert: vec![0.0; n],
                da_face: vec![0.0; n + 1],
                dc_node: vec![0.0; n],
            },
            grid,
        }
    }

    /// Active-set steps of the last Swift–Stieber solve (0 on the modal path).
    pub fn last_lcp_steps(&self) -> usize {
        self.last.last_lcp_steps
    }

    /// sin θp, cos θp of the pad's pivot angle.
    pub(crate) fn pivot_sin_cos(&self) -> (f64, f64) {
        self.grid.pivot_sin_cos
    }

    /// The pad this film belongs to.
    pub fn pad(&self) -> &PadGeometry {
        &self.grid.pad
    }

    /// A load [N] below which this pad counts as carrying nothing at spin speed `omega`:
    /// 1e-9 of the film's natural force scale μ Ω R³ L / Cp², with Ω not below 1 rad/s, so that a
    /// stopped shaft (whose films carry squeeze pressures only) still has a scale.
    pub fn negligible_load(&self, omega: f64) -> f64 {
        1e-9 * self.natural_force(omega)
    }

    /// The film's natural force scale μ Ω R³ L / Cp² [N] (Ω not below 1 rad/s): the load a
    /// film of this size carries at an eccentricity of the order of its clearance.
    pub fn natural_force(&self, omega: f64) -> f64 {
        self.grid.force_scale * omega.abs().max(1.0) * self.grid.l_over_r
    }

    /// Set the viscosity along the arc, as ratios to the bearing's reference viscosity: `faces`
    /// at the `n + 1` θ-faces and `nodes` at the `n` interior nodes (see [`arc_positions`]). It
    /// holds for the following solves (the thermal model's frozen temperature field).
    ///
    /// [`arc_positions`]: Self::arc_positions
    pub fn set_viscosity_ratios(&mut self, faces: &[f64], nodes: &[f64]) {
        self.properties.visc_face.copy_from_slice(faces);
        self.properties.visc_mean = faces.iter().sum::<f64>() / faces.len() as f64;
        self.properties.visc_node.copy_from_slice(nodes);
    }

    /// Add `faces` (`n + 1` values) and `nodes` (`n`) [m] to the film thickness (the pad's
    /// deformation and the hot clearances, see [`crate::thermal`]); it holds for the following
    /// solves, frozen in their perturbations.
    pub fn set_deformation(&mut self, faces: &[f64], nodes: &[f64]) {
        assert!(
            faces.len() == self.grid.n + 1 && nodes.len() == self.grid.n,
            "deformation at the film's faces and nodes"
        );
        self.properties.deform_face = faces.iter().map(|d| d / self.grid.cp).collect();
        self.properties.deform_node = nodes.iter().map(|d| d / self.grid.cp).collect();
        // Normal equations of the fit over the faces and nodes (pad-frame cos φ, sin φ).
        let mut ata = nalgebra::Matrix3::<f64>::zeros();
        let mut atb = nalgebra::Vector3::<f64>::zeros();
        let points = (self.grid.face.cos_p.iter().zip(&self.grid.face.sin_p).zip(faces))
            .chain(self.grid.node.cos_p.iter().zip(&self.grid.node.sin_p).zip(nodes));
        for ((c, s), d) in points {
            let row = nalgebra::Vector3::new(1.0, *c, *s);
            ata += row * row.transpose();
            atb += row * *d;
        }
        let fit = ata.lu().solve(&atb).unwrap_or_else(nalgebra::Vector3::zeros);
        self.properties.deform_fit = [fit[0], fit[1], fit[2]];
    }

    /// The least-squares fit [d0, dc, ds] [m] of the deformation term by d0 + dc cos φ + ds sin φ
    /// (φ from the pivot; zeros when rigid): the rigid film nearest the deformed one.
    pub(crate) fn deformation_fit(&self) -> [f64; 3] {
        self.properties.deform_fit
    }

    /// Back to the rigid, cold film.
    pub fn clear_deformation(&mut self) {
        self.properties.deform_face.clear();
        self.properties.deform_node.clear();
        self.properties.deform_fit = [0.0; 3];
    }

    /// The film thickness's deformation term [m] at the faces and nodes (`None`: rigid).
    pub fn deformation(&self) -> Option<(Vec<f64>, Vec<f64>)> {
        if self.properties.deform_face.is_empty() {
            return None;
        }
        let d = |v: &[f64]| v.iter().map(|x| x * self.grid.cp).collect();
        Some((d(&self.properties.deform_face), d(&self.properties.deform_node)))
    }

    /// The film's outward force on the pad per radian of arc [N/rad] at the interior nodes, from the
    /// last solve: R ∫ p dz.
    pub(crate) fn line_load(&self) -> Vec<f64> {
        let mut col = vec![0.0; self.grid.n];
        axial_integral_field(self.grid.n, self.grid.m, self.grid.dz, &self.last.field, &mut col);
        col.iter().map(|v| v * self.grid.force_scale).collect()
    }

    /// Let a full film fall down to `margin` [Pa] below the groove pressure before it cavitates
    /// (0: the Reynolds condition p ≥ 0). For a pad that is flooded at equilibrium (a uniform film
    /// of zero pressure in a flooded bearing, whose oil is at the supply pressure): its small
    /// motions then have the full film's two-sided response, the one its film matrices describe.
    /// It is the cavitation pressure of every path: a film that falls below it cavitates there
    /// (p ≥ −margin, Swift–Stieber or Gümbel), so that the film, its loads and its flows stay
    /// continuous when the first node reaches it (no second branch at p ≥ 0).
    pub fn set_flooded_margin(&mut self, margin: f64) {
        self.properties.flooded_margin = margin.max(0.0) / self.grid.pressure_scale;
    }

    /// The reference viscosity μ [Pa s] (the viscosity ratios multiply it).
    pub(crate) fn reference_viscosity(&self) -> f64 {
        self.grid.pressure_scale * self.grid.cp * self.grid.cp / (self.grid.radius * self.grid.radius)
    }

    /// The viscosity ratios at the θ-faces (1 when isoviscous).
    pub(crate) fn viscosity_profile(&self) -> &[f64] {
        &self.properties.visc_face
    }

    /// True when the film is laminar at spin speed `omega` (its intermittency is 0): its operator
    /// then does not depend on the speed.
    pub(crate) fn is_laminar_at(&self, omega: f64) -> bool {
        self.grid.flow.intermittency(self.grid.flow.reynolds(self.grid.cp, omega / self.properties.visc_mean)).0 == 0.0
    }

    /// The pad's turbulence intermittency γ of the last solve (0 laminar, 1 fully turbulent).
    pub fn intermittency(&self) -> f64 {
        self.last.gamma
    }

    /// Film thickness at the θ-faces of the last solve [m].
    pub(crate) fn face_thickness(&self) -> Vec<f64> {
        self.last.h_face.iter().map(|h| h * self.grid.cp).collect()
    }

    /// Film thickness at the nodes of the last solve [m].
    pub(crate) fn node_thickness(&self) -> Vec<f64> {
        self.last.h_node.iter().map(|h| h * self.grid.cp).collect()
    }

    /// Back to the reference viscosity everywhere (isoviscous).
    pub fn clear_viscosity_ratios(&mut self) {
        self.properties.visc_face.fill(1.0);
        self.properties.visc_mean = 1.0;
        self.properties.visc_node.fill(1.0);
    }

    /// Arc angles from the leading edge [rad] of the θ-faces (`n + 1`) and the interior nodes (`n`).
    pub fn arc_positions(&self) -> (Vec<f64>, Vec<f64>) {
        let faces = (0..=self.grid.n).map(|f| (f as f64 + 0.5) * self.grid.dtheta).collect();
        let nodes = (0..self.grid.n).map(|i| (i as f64 + 1.0) * self.grid.dtheta).collect();
        (faces, nodes)
    }

    /// Forget the cavitated set kept as the warm start of the next solve (results do not depend
    /// on it; the number of active-set steps does, and so can round-off at borderline nodes).
    pub fn reset_warm_start(&mut self) {
        self.last.cavitated.fill(false);
    }

    /// Number of half-pad nodes the last solve found cavitated (Swift–Stieber) or clipped (Gümbel).
    pub fn cavitated_nodes(&self) -> usize {
        self.last.cavitated.iter().filter(|&&c| c).count()
    }

    /// Machined pad clearance Cp [m].
    pub fn clearance(&self) -> f64 {
        self.grid.cp
    }

    /// Pivot radius used for the tilt DOF [m].
    pub fn pivot_radius(&self) -> f64 {
        self.grid.rpiv
    }

    /// Solve the film for a state at spin speed `omega` [rad/s].
    pub fn solve(&mut self, s: &FilmState, omega: f64) -> Result<PadLoads, SolveError> {
        self.last.squeeze[0].valid = false;
        self.last.squeeze[1].valid = false;
        let min_film = self.min_film(s);
        if !(min_film > 0.0) {
            self.last.solved = false;
            return Err(SolveError::FilmCollapse {
                detail: format!(
                    "pad at {:.1} deg: minimum film thickness {:.3e} m is not positive",
                    self.grid.pad.pivot_angle.to_degrees(),
                    min_film
                ),
            });
        }
        self.assemble(s, omega);
        let m = self.grid.m;

        // A uniform film at rest (parallel to the journal, nothing squeezing): p = 0, and the
        // film is flooded (every gap between pads is full of supply oil). A small perturbation
        // raises the pressure on one side and lowers it on the other; the oil is at the supply
        // pressure and cavitates only well below it, so both signs persist and the film responds
        // as a full film: its perturbations are solved without cavitation (the limit of a pad
        // whose preload goes to 0, whose film is then whole).
        let h_spread = self.last.h_face.iter().fold(f64::MIN, |a, &h| a.max(h))
            - self.last.h_face.iter().fold(f64::MAX, |a, &h| a.min(h));
        let rhs_scale = 1e-9 * 6.0 * omega.abs().max(1.0);
        if self.grid.cavitation != Cavitation::None
            && h_spread <= 1e-9
            && self.last.rhs.iter().all(|&b| b.abs() <= rhs_scale)
        {
            modal::factor(
                m,
                &self.last.a_face,
                &self.last.c_node,
                self.grid.inv_dt2,
                &self.grid.eig,
                &mut self.last.inv_d,
            );
            self.last.field.fill(0.0);
            self.last.modes.fill(0.0);
            self.last.cavitated.fill(false);
            self.last.path = Path::Modal;
            self.last.last_lcp_steps = 0;
            self.last.solved = true;
            self.last.last_loads = PadLoads { min_film, loaded: false, flooded: true, ..Default::default() };
            return Ok(self.last.last_loads);
        }
        // Nothing drives pressure (the film diverges everywhere and nothing squeezes in): with an
        // M-matrix operator the complementarity solution is exactly p = 0.
        if self.grid.cavitation != Cavitation::None
            && self.properties.flooded_margin == 0.0
            && self.last.rhs.iter().all(|&b| b <= 0.0)
        {
            self.last.field.fill(0.0);
            self.last.modes.fill(0.0);
            self.last.cavitated.fill(true);
            // Perturbation solves on this path zero every right-hand side entry of a cavitated
            // node, so they give p′ = 0 without a factorisation.
            self.last.path = Path::ActiveSet;
            self.last.last_lcp_steps = 0;
            self.last.solved = true;
            self.last.last_loads = PadLoads { min_film, loaded: false, ..Default::default() };
            return Ok(self.last.last_loads);
        }
        // Axial modes: factor each mode's tridiagonal and solve with the z-uniform load.
        modal::factor(m, &self.last.a_face, &self.last.c_node, self.grid.inv_dt2, &self.grid.eig, &mut self.last.inv_d);
        self.refresh_free_solution();
        let negative = self.last.field.iter().any(|&p| p < -self.properties.flooded_margin);
        self.last.last_lcp_steps = 0;
        self.last.path = match (self.grid.cavitation, negative) {
            (Cavitation::None, _) | (_, false) => {
                self.last.cavitated.fill(false);
                Path::Modal
            }
            (Cavitation::Gumbel, true) => {
                let bound = -self.properties.flooded_margin;
                for (p, c) in self.last.field.iter_mut().zip(self.last.cavitated.iter_mut()) {
                    *c = *p <= bound;
                    *p = p.max(bound);
                }
                Path::Clipped
            }
            (Cavitation::Reynolds, true) => {
                if !self.last.cavitated.iter().any(|&c| c) {
                    // Cold start of the active set: where the full film falls below the
                    // cavitation pressure.
                    for (c, &p) in self.last.cavitated.iter_mut().zip(&self.last.field) {
                        *c = p < -self.properties.flooded_margin;
                    }
                }
                match self.solve_capacitance() {
                    capacitance::Outcome::Converged { steps } => {
                        self.last.last_lcp_steps = steps;
                        Path::Capacitance
                    }
                    capacitance::Outcome::TooLarge => self.solve_mostly_cavitated()?,
                }
            }
        };
        self.last.solved = true;
        let loads = self.loads_of_field(min_film);
        self.last.last_loads = loads;
        Ok(loads)
    }

    /// The discrete operator and load of state `s` at speed `omega`: the film at the faces and
    /// nodes, the conductances (and their derivatives in h̄, for the perturbations) and the
    /// right-hand side −(6 Ω ∂θh̄ + 12 ∂t h̄).
    fn assemble(&mut self, s: &FilmState, omega: f64) {
        let n = self.grid.n;
        let k = self.pad_kinematics(s);
        // The pad's intermittency from its nominal Reynolds number ρ Ω R Cp / μ at its mean
        // viscosity (see [`crate::flow`]): independent of the film's shape.
        let (gamma, _) =
            self.grid.flow.intermittency(self.grid.flow.reynolds(self.grid.cp, omega / self.properties.visc_mean));
        self.last.gamma = gamma;
        // The one place h is formed: the rigid pad's film plus its deformation (thermal and
        // elastic) and the hot clearances' change, if any.
        let deformed = |d: &[f64], i: usize| d.get(i).copied().unwrap_or(0.0);
        let face = &self.grid.face;
        for f in 0..=n {
            self.last.h_face[f] =
                shape::thickness(k.a, k.b, face.cos_p[f], face.sin_p[f]) + deformed(&self.properties.deform_face, f);
        }
        // Conductances and, for the perturbations, their derivatives d(g h̄³)/dh̄ (computed once
        // here: the turbulent flow factors cost two powers each). A viscosity ratio μ̄ divides the
        // conductances and the local Reynolds number (Re ∝ Ω h / μ).
        for f in 0..=n {
            let h = self.last.h_face[f];
            let mu = self.properties.visc_face[f];
            let g = self.grid.flow.factors(h * self.grid.cp, omega / mu, gamma);
            self.last.a_face[f] = g.gs * h * h * h / mu;
            self.scratch.da_face[f] = (3.0 * g.gs * h * h + g.dgs_dh * self.grid.cp * h * h * h) / mu;
        }
        let node = &self.grid.node;
        for i in 0..n {
            let h =
                shape::thickness(k.a, k.b, node.cos_p[i], node.sin_p[i]) + deformed(&self.properties.deform_node, i);
            self.last.h_node[i] = h;
            let mu = self.properties.visc_node[i];
            let g = self.grid.flow.factors(h * self.grid.cp, omega / mu, gamma);
            self.last.c_node[i] = g.gz * h * h * h / mu;
            self.scratch.dc_node[i] = (3.0 * g.gz * h * h + g.dgz_dh * self.grid.cp * h * h * h) / mu;
            let hdot = shape::thickness_rate(k.a_dot, k.b_dot, node.cos_p[i], node.sin_p[i]);
            self.last.rhs[i] =
                -(6.0 * omega * (self.last.h_face[i + 1] - self.last.h_face[i]) / self.grid.dtheta + 12.0 * hdot);
        }
        self.last.omega = omega;
    }

    /// The loads of the field the last solve left (its path says where to integrate it).
    fn loads_of_field(&mut self, min_film: f64) -> PadLoads {
        let (n, m) = (self.grid.n, self.grid.m);
        let mut loads = match self.last.path {
            Path::Modal | Path::Capacitance => {
                modal::axial_integral(m, &self.last.modes, &self.grid.zeta, &mut self.scratch.work_col);
                self.functionals(&self.scratch.work_col)
            }
            _ => {
                axial_integral_field(n, m, self.grid.dz, &self.last.field, &mut self.scratch.work_col);
                self.functionals(&self.scratch.work_col)
            }
        };
        let pmax = self.last.field.iter().fold(0.0f64, |a, &p| a.max(p));
        loads.min_film = min_film;
        loads.max_pressure = pmax * self.grid.pressure_scale;
        loads.loaded = match self.last.path {
            Path::Modal => self.last.field.iter().any(|&p| p != 0.0),
            // Anything above the cavitation pressure carries (or, on a flooded pad, pulls).
            _ => self.last.field.iter().any(|&p| p > -self.properties.flooded_margin),
        };
        loads
    }

    /// Swift–Stieber for a cavitated set too large for the capacitance correction: on the free
    /// nodes directly when they are few ([`free_set`]), else by the banded active-set method.
    /// The path depends on the final cavitated set only (not on the warm start), so that results
    /// are bit-identical whatever came before: few cavitated nodes → capacitance, few free nodes
    /// → the free set, else the banded factors.
    fn solve_mostly_cavitated(&mut self) -> Result<Path, SolveError> {
        let (n, m) = (self.grid.n, self.grid.m);
        let free_count = |c: &[bool]| c.iter().filter(|&&v| !v).count();
        let (mut dense, mut banded) = (false, false);
        if free_count(&self.last.cavitated) <= free_set::MAX_FREE
            && let Some(steps) = self.solve_free_set()
        {
            dense = true;
            self.last.last_lcp_steps = steps;
        }
        if !dense {
            self.last.last_lcp_steps = self.solve_banded()?;
            banded = true;
            let nc = n * m - free_count(&self.last.cavitated);
            if nc > capacitance::MAX_NODES && free_count(&self.last.cavitated) <= free_set::MAX_FREE {
                dense = self.solve_free_set().is_some();
            }
        }
        if n * m - free_count(&self.last.cavitated) <= capacitance::MAX_NODES {
            self.refresh_free_solution();
            if let capacitance::Outcome::Converged { .. } = self.solve_capacitance() {
                self.last.dense_free_set = false;
                return Ok(Path::Capacitance);
            }
            dense = false;
            banded = false;
        }
        if !dense && !banded {
            // The banded factors of this set, for the perturbations.
            self.solve_banded()?;
        }
        self.last.dense_free_set = dense;
        Ok(Path::ActiveSet)
    }

    /// The complementarity problem on the free set from the current cavitated set; its
    /// active-set steps, or None when the free set grows too large.
    fn solve_free_set(&mut self) -> Option<usize> {
        let st = Stencil {
            a_face: &self.last.a_face,
            c_node: &self.last.c_node,
            inv_dt2: self.grid.inv_dt2,
            inv_dz2: self.grid.inv_dz2,
        };
        let (n, m, bound) = (self.grid.n, self.grid.m, -self.properties.flooded_margin);
        match self.last.free.solve(
            &st,
            n,
            m,
            &self.last.rhs,
            bound,
            &mut self.last.cavitated,
            &mut self.last.field,
            &mut self.scratch.work_field,
        ) {
            free_set::Outcome::Converged { steps } => Some(steps),
            free_set::Outcome::TooLarge => None,
        }
    }

    /// The complementarity problem by the banded active-set method from the current set; its
    /// steps.
    fn solve_banded(&mut self) -> Result<usize, SolveError> {
        let st = Stencil {
            a_face: &self.last.a_face,
            c_node: &self.last.c_node,
            inv_dt2: self.grid.inv_dt2,
            inv_dz2: self.grid.inv_dz2,
        };
        let bound = -self.properties.flooded_margin;
        lcp::solve_swift_stieber(
            &mut self.last.chol,
            &st,
            &self.last.rhs,
            bound,
            &mut self.last.cavitated,
            &mut self.last.field,
            &mut self.scratch.work_field,
        )
        .map(|out| out.iterations)
        .map_err(|e| SolveError::NoConvergence { what: e.into(), iterations: 200, residual: f64::NAN })
    }

    /// The full-film modal solution and its field from the factored modes (first solve, and again
    /// after the banded path overwrote the field).
    fn refresh_free_solution(&mut self) {
        let m = self.grid.m;
        modal::solve_uniform(
            m,
            &self.last.a_face,
            self.grid.inv_dt2,
            &self.last.inv_d,
            &self.grid.beta,
            &self.last.rhs,
            &mut self.last.modes,
        );
        modal::to_field(m, &self.last.modes, &self.grid.sines, &mut self.last.field);
    }

    /// Loads from the axial integrals `col[i]` = ∫ p̄ dz̄ at each interior node.
    fn functionals(&self, col: &[f64]) -> PadLoads {
        let (mut sc, mut ss, mut sp, mut cpp) = (0.0, 0.0, 0.0, 0.0);
        for (i, &v) in col.iter().enumerate() {
            sc += self.grid.node.cos_t[i] * v;
            ss += self.grid.node.sin_t[i] * v;
            sp += self.grid.node.sin_p[i] * v;
            cpp += self.grid.node.cos_p[i] * v;
        }
        let f = self.grid.force_scale * self.grid.dtheta;
        PadLoads { fx: -f * sc, fy: -f * ss, moment: -self.grid.rpiv * f * sp, radial: f * cpp, ..Default::default() }
    }

    /// Dimensional pressure [Pa] of the last solve on the whole pad grid, `(nθ + 1) × (nz + 1)`
    /// values, row-major in θ (leading edge first), including the zero boundary.
    pub fn pressure_field(&self, out: &mut Vec<f64>) {
        let (n, m) = (self.grid.n, self.grid.m);
        let nz = 2 * m;
        out.clear();
        out.resize((n + 2) * (nz + 1), 0.0);
        for i in 0..n {
            for j in 1..nz {
                let jj = if j <= m { j } else { nz - j };
                out[(i + 1) * (nz + 1) + j] = self.last.field[i * m + jj - 1] * self.grid.pressure_scale;
            }
        }
    }

    /// Grid shape `(nθ + 1, nz + 1)` of [`pressure_field`](PadFilm::pressure_field).
    pub fn grid_shape(&self) -> (usize, usize) {
        (self.grid.n + 2, 2 * self.grid.m + 1)
    }
}

fn axial_integral_field(n: usize, m: usize, dz: f64, field: &[f64], col: &mut [f64]) {
    for i in 0..n {
        let row = &field[i * m..(i + 1) * m];
        col[i] = dz * (2.0 * row[..m - 1].iter().sum::<f64>() + row[m - 1]);
    }
}
