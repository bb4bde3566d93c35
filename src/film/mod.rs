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
use crate::flow::FlowModel;
use crate::geometry::{Bearing, Cavitation, PadGeometry};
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

/// Trigonometric basis of the film thickness at a set of grid points.
#[derive(Clone)]
struct Basis {
    cos_t: Vec<f64>,
    sin_t: Vec<f64>,
    cos_p: Vec<f64>,
    sin_p: Vec<f64>,
}

impl Basis {
    fn new(pad: &PadGeometry, thetas: impl Iterator<Item = f64>) -> Self {
        let mut b = Basis { cos_t: vec![], sin_t: vec![], cos_p: vec![], sin_p: vec![] };
        for t in thetas {
            b.cos_t.push(t.cos());
            b.sin_t.push(t.sin());
            b.cos_p.push((t - pad.pivot_angle).cos());
            b.sin_p.push((t - pad.pivot_angle).sin());
        }
        b
    }

    /// ∂h̄/∂q for q = x, y, δ, ξ at point k (per metre / per radian).
    #[inline]
    fn dh(&self, k: usize, dof: usize, cp: f64, rpiv: f64) -> f64 {
        match dof {
            0 => -self.cos_t[k] / cp,
            1 => -self.sin_t[k] / cp,
            2 => -rpiv / cp * self.sin_p[k],
            _ => self.cos_p[k] / cp,
        }
    }
}

/// The Reynolds solver of one pad, with all its work storage.
#[derive(Clone)]
pub struct PadFilm {
    pad: PadGeometry,
    /// sin θp, cos θp of the pivot angle (the film shape of every state needs them).
    pivot_sin_cos: (f64, f64),
    cavitation: Cavitation,
    flow: FlowModel,
    /// Interior nodes along the arc.
    n: usize,
    /// Axial unknowns on the half pad (= axial intervals / 2).
    m: usize,
    dtheta: f64,
    inv_dt2: f64,
    inv_dz2: f64,
    /// Axial trapezoid weight of a half-pad row (mid-plane row has half of it).
    dz: f64,
    /// L / R.
    l_over_r: f64,
    /// Journal radius R [m].
    radius: f64,
    cp: f64,
    rpiv: f64,
    /// μ R⁴ / Cp²: force per unit of ∫∫ p̄ dθ dz̄.
    force_scale: f64,
    /// μ R² / Cp²: pressure per unit p̄.
    pressure_scale: f64,
    node: Basis,
    face: Basis,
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
    /// Eigenvalue of −∂²/∂z̄² for each odd sine mode, its weight in a z-uniform load, and its
    /// axial integral; `sines[k·m + j − 1]` = sin(k' π j / nz), k' = 2k + 1.
    eig: Vec<f64>,
    beta: Vec<f64>,
    zeta: Vec<f64>,
    sines: Vec<f64>,
    // state of the last solve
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
    // perturbation work storage
    work_col: Vec<f64>,
    work_modes: Vec<f64>,
    work_pert: Vec<f64>,
    work_field: Vec<f64>,
    a_pert: Vec<f64>,
    c_pert: Vec<f64>,
    da_face: Vec<f64>,
    dc_node: Vec<f64>,
    /// The pad's turbulence intermittency γ of the last solve.
    gamma: f64,
    /// How far below the groove pressure a full film may fall before it cavitates, in units of
    /// the field (0: the Reynolds condition p ≥ 0; see [`set_flooded_margin`](Self::set_flooded_margin)).
    flooded_margin: f64,
    /// Active-set steps of the last Swift–Stieber solve (0 on the modal path).
    pub last_lcp_steps: usize,
    /// The loads of the last solve (or rate shift).
    last_loads: PadLoads,
    /// Squeeze responses of the last solve per unit tilt rate and pivot rate.
    squeeze: [Squeeze; 2],
}

impl PadFilm {
    /// Build the solver of pad `index` of `bearing`.
    pub fn new(bearing: &Bearing, index: usize) -> Self {
        let pad = bearing.pads[index];
        let nt = bearing.grid.circumferential;
        let nz = bearing.grid.axial;
        let n = nt - 1;
        let m = nz / 2;
        let dtheta = pad.arc / nt as f64;
        let dz = bearing.length / bearing.radius / nz as f64;
        let lead = pad.leading_edge();
        let node = Basis::new(&pad, (1..nt).map(|i| lead + i as f64 * dtheta));
        let face = Basis::new(&pad, (0..nt).map(|f| lead + (f as f64 + 0.5) * dtheta));
        let mut eig = vec![0.0; m];
        let mut beta = vec![0.0; m];
        let mut zeta = vec![0.0; m];
        let mut sines = vec![0.0; m * m];
        for k in 0..m {
            let kk = (2 * k + 1) as f64;
            let half = kk * std::f64::consts::PI / (2.0 * nz as f64);
            eig[k] = 4.0 * half.sin().powi(2) / (dz * dz);
            let cot = half.cos() / half.sin();
            beta[k] = 2.0 / nz as f64 * cot;
            zeta[k] = dz * cot;
            for j in 1..=m {
                sines[k * m + j - 1] = (kk * std::f64::consts::PI * j as f64 / nz as f64).sin();
            }
        }
        let mu = bearing.viscosity;
        let r = bearing.radius;
        let cp = bearing.clearance;
        PadFilm {
            pad,
            pivot_sin_cos: pad.pivot_angle.sin_cos(),
            cavitation: bearing.cavitation,
            flow: bearing.flow_model(),
            n,
            m,
            dtheta,
            inv_dt2: 1.0 / (dtheta * dtheta),
            inv_dz2: 1.0 / (dz * dz),
            dz,
            l_over_r: bearing.length / bearing.radius,
            radius: r,
            cp,
            rpiv: bearing.pivot_radius(),
            force_scale: mu * r.powi(4) / (cp * cp),
            pressure_scale: mu * r * r / (cp * cp),
            node,
            face,
            visc_face: vec![1.0; n + 1],
            visc_mean: 1.0,
            visc_node: vec![1.0; n],
            deform_face: Vec::new(),
            deform_node: Vec::new(),
            deform_fit: [0.0; 3],
            eig,
            beta,
            zeta,
            sines,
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
            free: free_set::FreeSet::new(),
            dense_free_set: false,
            cap: capacitance::Capacitance::new(n, m),
            path: Path::Modal,
            solved: false,
            work_col: vec![0.0; n],
            work_modes: vec![0.0; m * n],
            work_pert: vec![0.0; m * n],
            work_field: vec![0.0; n * m],
            a_pert: vec![0.0; n + 1],
            c_pert: vec![0.0; n],
            da_face: vec![0.0; n + 1],
            dc_node: vec![0.0; n],
            gamma: 0.0,
            flooded_margin: 0.0,
            last_lcp_steps: 0,
            last_loads: PadLoads::default(),
            squeeze: [Squeeze::new(n, m), Squeeze::new(n, m)],
        }
    }

    /// sin θp, cos θp of the pad's pivot angle.
    pub(crate) fn pivot_sin_cos(&self) -> (f64, f64) {
        self.pivot_sin_cos
    }

    /// The pad this film belongs to.
    pub fn pad(&self) -> &PadGeometry {
        &self.pad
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
        self.force_scale * omega.abs().max(1.0) * self.l_over_r
    }

    /// Set the viscosity along the arc, as ratios to the bearing's reference viscosity: `faces`
    /// at the `n + 1` θ-faces and `nodes` at the `n` interior nodes (see [`arc_positions`]). It
    /// holds for the following solves (the thermal model's frozen temperature field).
    ///
    /// [`arc_positions`]: Self::arc_positions
    pub fn set_viscosity_ratios(&mut self, faces: &[f64], nodes: &[f64]) {
        self.visc_face.copy_from_slice(faces);
        self.visc_mean = faces.iter().sum::<f64>() / faces.len() as f64;
        self.visc_node.copy_from_slice(nodes);
    }

    /// Add `faces` (`n + 1` values) and `nodes` (`n`) [m] to the film thickness (the pad's
    /// deformation and the hot clearances, see [`crate::thermal`]); it holds for the following
    /// solves, frozen in their perturbations.
    pub fn set_deformation(&mut self, faces: &[f64], nodes: &[f64]) {
        assert!(faces.len() == self.n + 1 && nodes.len() == self.n, "deformation at the film's faces and nodes");
        self.deform_face = faces.iter().map(|d| d / self.cp).collect();
        self.deform_node = nodes.iter().map(|d| d / self.cp).collect();
        // Normal equations of the fit over the faces and nodes (pad-frame cos φ, sin φ).
        let mut ata = nalgebra::Matrix3::<f64>::zeros();
        let mut atb = nalgebra::Vector3::<f64>::zeros();
        let points = (self.face.cos_p.iter().zip(&self.face.sin_p).zip(faces))
            .chain(self.node.cos_p.iter().zip(&self.node.sin_p).zip(nodes));
        for ((c, s), d) in points {
            let row = nalgebra::Vector3::new(1.0, *c, *s);
            ata += row * row.transpose();
            atb += row * *d;
        }
        let fit = ata.lu().solve(&atb).unwrap_or_else(nalgebra::Vector3::zeros);
        self.deform_fit = [fit[0], fit[1], fit[2]];
    }

    /// The least-squares fit [d0, dc, ds] [m] of the deformation term by d0 + dc cos φ + ds sin φ
    /// (φ from the pivot; zeros when rigid): the rigid film nearest the deformed one.
    pub(crate) fn deformation_fit(&self) -> [f64; 3] {
        self.deform_fit
    }

    /// Back to the rigid, cold film.
    pub fn clear_deformation(&mut self) {
        self.deform_face.clear();
        self.deform_node.clear();
        self.deform_fit = [0.0; 3];
    }

    /// The film thickness's deformation term [m] at the faces and nodes (`None`: rigid).
    pub fn deformation(&self) -> Option<(Vec<f64>, Vec<f64>)> {
        if self.deform_face.is_empty() {
            return None;
        }
        let d = |v: &[f64]| v.iter().map(|x| x * self.cp).collect();
        Some((d(&self.deform_face), d(&self.deform_node)))
    }

    /// The film's outward force on the pad per radian of arc [N/rad] at the interior nodes, from the
    /// last solve: R ∫ p dz.
    pub(crate) fn line_load(&self) -> Vec<f64> {
        let mut col = vec![0.0; self.n];
        axial_integral_field(self.n, self.m, self.dz, &self.field, &mut col);
        col.iter().map(|v| v * self.force_scale).collect()
    }

    /// Let a full film fall down to `margin` [Pa] below the groove pressure before it cavitates
    /// (0: the Reynolds condition p ≥ 0). For a pad that is flooded at equilibrium (a uniform film
    /// of zero pressure in a flooded bearing, whose oil is at the supply pressure): its small
    /// motions then have the full film's two-sided response, the one its film matrices describe.
    /// It is the cavitation pressure of every path: a film that falls below it cavitates there
    /// (p ≥ −margin, Swift–Stieber or Gümbel), so that the film, its loads and its flows stay
    /// continuous when the first node reaches it (no second branch at p ≥ 0).
    pub fn set_flooded_margin(&mut self, margin: f64) {
        self.flooded_margin = margin.max(0.0) / self.pressure_scale;
    }

    /// The reference viscosity μ [Pa s] (the viscosity ratios multiply it).
    pub(crate) fn reference_viscosity(&self) -> f64 {
        self.pressure_scale * self.cp * self.cp / (self.radius * self.radius)
    }

    /// The viscosity ratios at the θ-faces (1 when isoviscous).
    pub(crate) fn viscosity_profile(&self) -> &[f64] {
        &self.visc_face
    }

    /// True when the film is laminar at spin speed `omega` (its intermittency is 0): its operator
    /// then does not depend on the speed.
    pub(crate) fn is_laminar_at(&self, omega: f64) -> bool {
        self.flow.intermittency(self.flow.reynolds(self.cp, omega / self.visc_mean)).0 == 0.0
    }

    /// The pad's turbulence intermittency γ of the last solve (0 laminar, 1 fully turbulent).
    pub fn intermittency(&self) -> f64 {
        self.gamma
    }

    /// Film thickness at the θ-faces of the last solve [m].
    pub(crate) fn face_thickness(&self) -> Vec<f64> {
        self.h_face.iter().map(|h| h * self.cp).collect()
    }

    /// Film thickness at the nodes of the last solve [m].
    pub(crate) fn node_thickness(&self) -> Vec<f64> {
        self.h_node.iter().map(|h| h * self.cp).collect()
    }

    /// Back to the reference viscosity everywhere (isoviscous).
    pub fn clear_viscosity_ratios(&mut self) {
        self.visc_face.fill(1.0);
        self.visc_mean = 1.0;
        self.visc_node.fill(1.0);
    }

    /// Arc angles from the leading edge [rad] of the θ-faces (`n + 1`) and the interior nodes (`n`).
    pub fn arc_positions(&self) -> (Vec<f64>, Vec<f64>) {
        let faces = (0..=self.n).map(|f| (f as f64 + 0.5) * self.dtheta).collect();
        let nodes = (0..self.n).map(|i| (i as f64 + 1.0) * self.dtheta).collect();
        (faces, nodes)
    }

    /// Forget the cavitated set kept as the warm start of the next solve (results do not depend
    /// on it; the number of active-set steps does, and so can round-off at borderline nodes).
    pub fn reset_warm_start(&mut self) {
        self.cavitated.fill(false);
    }

    /// Number of half-pad nodes the last solve found cavitated (Swift–Stieber) or clipped (Gümbel).
    pub fn cavitated_nodes(&self) -> usize {
        self.cavitated.iter().filter(|&&c| c).count()
    }

    /// Machined pad clearance Cp [m].
    pub fn clearance(&self) -> f64 {
        self.cp
    }

    /// Pivot radius used for the tilt DOF [m].
    pub fn pivot_radius(&self) -> f64 {
        self.rpiv
    }

    /// Solve the film for a state at spin speed `omega` [rad/s].
    pub fn solve(&mut self, s: &FilmState, omega: f64) -> Result<PadLoads, SolveError> {
        self.squeeze[0].valid = false;
        self.squeeze[1].valid = false;
        let min_film = self.min_film(s);
        if !(min_film > 0.0) {
            self.solved = false;
            return Err(SolveError::FilmCollapse {
                detail: format!(
                    "pad at {:.1} deg: minimum film thickness {:.3e} m is not positive",
                    self.pad.pivot_angle.to_degrees(),
                    min_film
                ),
            });
        }
        let (n, m) = (self.n, self.m);
        let rpiv_cp = self.rpiv / self.cp;
        let pm = self.pad.preload;
        // The film shape in terms of the raw basis (kept explicit so that h is exact at every point).
        let hx = s.x / self.cp;
        let hy = s.y / self.cp;
        let hxi = s.pivot / self.cp;
        let hd = rpiv_cp * s.tilt;
        // The one place h is formed: the rigid pad's film plus the deformation term.
        let film = |bs: &Basis, deform: &[f64], k: usize| {
            1.0 - pm * bs.cos_p[k] - hx * bs.cos_t[k] - hy * bs.sin_t[k] + hxi * bs.cos_p[k] - hd * bs.sin_p[k]
                + deform.get(k).copied().unwrap_or(0.0)
        };
        // The pad's intermittency from its nominal Reynolds number ρ Ω R Cp / μ at its mean
        // viscosity (see [`crate::flow`]): independent of the film's shape.
        let (gamma, _) = self.flow.intermittency(self.flow.reynolds(self.cp, omega / self.visc_mean));
        self.gamma = gamma;
        for f in 0..=n {
            self.h_face[f] = film(&self.face, &self.deform_face, f);
        }
        // Conductances and, for the perturbations, their derivatives d(g h̄³)/dh̄ (computed once
        // here: the turbulent flow factors cost two powers each). A viscosity ratio μ̄ divides the
        // conductances and the local Reynolds number (Re ∝ Ω h / μ).
        for f in 0..=n {
            let h = self.h_face[f];
            let mu = self.visc_face[f];
            let g = self.flow.factors(h * self.cp, omega / mu, gamma);
            self.a_face[f] = g.gs * h * h * h / mu;
            self.da_face[f] = (3.0 * g.gs * h * h + g.dgs_dh * self.cp * h * h * h) / mu;
        }
        let (vx, vy) = (s.vx / self.cp, s.vy / self.cp);
        let (vxi, vd) = (s.pivot_rate / self.cp, rpiv_cp * s.tilt_rate);
        for i in 0..n {
            let h = film(&self.node, &self.deform_node, i);
            self.h_node[i] = h;
            let mu = self.visc_node[i];
            let g = self.flow.factors(h * self.cp, omega / mu, gamma);
            self.c_node[i] = g.gz * h * h * h / mu;
            self.dc_node[i] = (3.0 * g.gz * h * h + g.dgz_dh * self.cp * h * h * h) / mu;
            let bs = &self.node;
            let hdot = -vx * bs.cos_t[i] - vy * bs.sin_t[i] + vxi * bs.cos_p[i] - vd * bs.sin_p[i];
            self.rhs[i] = -(6.0 * omega * (self.h_face[i + 1] - self.h_face[i]) / self.dtheta + 12.0 * hdot);
        }
        self.omega = omega;

        // A uniform film at rest (parallel to the journal, nothing squeezing): p = 0, and the
        // film is flooded (every gap between pads is full of supply oil). A small perturbation
        // raises the pressure on one side and lowers it on the other; the oil is at the supply
        // pressure and cavitates only well below it, so both signs persist and the film responds
        // as a full film: its perturbations are solved without cavitation (the limit of a pad
        // whose preload goes to 0, whose film is then whole).
        let h_spread =
            self.h_face.iter().fold(f64::MIN, |a, &h| a.max(h)) - self.h_face.iter().fold(f64::MAX, |a, &h| a.min(h));
        let rhs_scale = 1e-9 * 6.0 * omega.abs().max(1.0);
        if self.cavitation != Cavitation::None && h_spread <= 1e-9 && self.rhs.iter().all(|&b| b.abs() <= rhs_scale) {
            modal::factor(m, &self.a_face, &self.c_node, self.inv_dt2, &self.eig, &mut self.inv_d);
            self.field.fill(0.0);
            self.modes.fill(0.0);
            self.cavitated.fill(false);
            self.path = Path::Modal;
            self.last_lcp_steps = 0;
            self.solved = true;
            self.last_loads = PadLoads { min_film, loaded: false, flooded: true, ..Default::default() };
            return Ok(self.last_loads);
        }
        // Nothing drives pressure (the film diverges everywhere and nothing squeezes in): with an
        // M-matrix operator the complementarity solution is exactly p = 0.
        if self.cavitation != Cavitation::None && self.flooded_margin == 0.0 && self.rhs.iter().all(|&b| b <= 0.0) {
            self.field.fill(0.0);
            self.modes.fill(0.0);
            self.cavitated.fill(true);
            // Perturbation solves on this path zero every right-hand side entry of a cavitated
            // node, so they give p′ = 0 without a factorisation.
            self.path = Path::ActiveSet;
            self.last_lcp_steps = 0;
            self.solved = true;
            self.last_loads = PadLoads { min_film, loaded: false, ..Default::default() };
            return Ok(self.last_loads);
        }
        // Axial modes: factor each mode's tridiagonal and solve with the z-uniform load.
        modal::factor(m, &self.a_face, &self.c_node, self.inv_dt2, &self.eig, &mut self.inv_d);
        modal::solve_uniform(m, &self.a_face, self.inv_dt2, &self.inv_d, &self.beta, &self.rhs, &mut self.modes);
        modal::to_field(m, &self.modes, &self.sines, &mut self.field);
        let negative = self.field.iter().any(|&p| p < -self.flooded_margin);
        self.last_lcp_steps = 0;
        self.path = match (self.cavitation, negative) {
            (Cavitation::None, _) | (_, false) => {
                self.cavitated.fill(false);
                Path::Modal
            }
            (Cavitation::Gumbel, true) => {
                let bound = -self.flooded_margin;
                for (p, c) in self.field.iter_mut().zip(self.cavitated.iter_mut()) {
                    *c = *p <= bound;
                    *p = p.max(bound);
                }
                Path::Clipped
            }
            (Cavitation::Reynolds, true) => {
                if !self.cavitated.iter().any(|&c| c) {
                    // Cold start of the active set: where the full film falls below the
                    // cavitation pressure.
                    for (c, &p) in self.cavitated.iter_mut().zip(&self.field) {
                        *c = p < -self.flooded_margin;
                    }
                }
                match self.solve_capacitance() {
                    capacitance::Outcome::Converged { steps } => {
                        self.last_lcp_steps = steps;
                        Path::Capacitance
                    }
                    capacitance::Outcome::TooLarge => self.solve_mostly_cavitated()?,
                }
            }
        };
        self.solved = true;
        let mut loads = match self.path {
            Path::Modal | Path::Capacitance => {
                modal::axial_integral(m, &self.modes, &self.zeta, &mut self.work_col);
                self.functionals(&self.work_col)
            }
            _ => {
                axial_integral_field(n, m, self.dz, &self.field, &mut self.work_col);
                self.functionals(&self.work_col)
            }
        };
        let pmax = self.field.iter().fold(0.0f64, |a, &p| a.max(p));
        loads.min_film = min_film;
        loads.max_pressure = pmax * self.pressure_scale;
        loads.loaded = match self.path {
            Path::Modal => self.field.iter().any(|&p| p != 0.0),
            // Anything above the cavitation pressure carries (or, on a flooded pad, pulls).
            _ => self.field.iter().any(|&p| p > -self.flooded_margin),
        };
        self.last_loads = loads;
        Ok(loads)
    }

    /// Swift–Stieber for a cavitated set too large for the capacitance correction: on the free
    /// nodes directly when they are few ([`free_set`]), else by the banded active-set method.
    /// The path depends on the final cavitated set only (not on the warm start), so that results
    /// are bit-identical whatever came before: few cavitated nodes → capacitance, few free nodes
    /// → the free set, else the banded factors.
    fn solve_mostly_cavitated(&mut self) -> Result<Path, SolveError> {
        let (n, m) = (self.n, self.m);
        let free_count = |c: &[bool]| c.iter().filter(|&&v| !v).count();
        let (mut dense, mut banded) = (false, false);
        if free_count(&self.cavitated) <= free_set::MAX_FREE
            && let Some(steps) = self.solve_free_set()
        {
            dense = true;
            self.last_lcp_steps = steps;
        }
        if !dense {
            self.last_lcp_steps = self.solve_banded()?;
            banded = true;
            let nc = n * m - free_count(&self.cavitated);
            if nc > capacitance::MAX_NODES && free_count(&self.cavitated) <= free_set::MAX_FREE {
                dense = self.solve_free_set().is_some();
            }
        }
        if n * m - free_count(&self.cavitated) <= capacitance::MAX_NODES {
            self.refresh_free_solution();
            if let capacitance::Outcome::Converged { .. } = self.solve_capacitance() {
                self.dense_free_set = false;
                return Ok(Path::Capacitance);
            }
            dense = false;
            banded = false;
        }
        if !dense && !banded {
            // The banded factors of this set, for the perturbations.
            self.solve_banded()?;
        }
        self.dense_free_set = dense;
        Ok(Path::ActiveSet)
    }

    /// The complementarity problem on the free set from the current cavitated set; its
    /// active-set steps, or None when the free set grows too large.
    fn solve_free_set(&mut self) -> Option<usize> {
        let st = Stencil { a_face: &self.a_face, c_node: &self.c_node, inv_dt2: self.inv_dt2, inv_dz2: self.inv_dz2 };
        let (n, m, bound) = (self.n, self.m, -self.flooded_margin);
        match self.free.solve(&st, n, m, &self.rhs, bound, &mut self.cavitated, &mut self.field, &mut self.work_field) {
            free_set::Outcome::Converged { steps } => Some(steps),
            free_set::Outcome::TooLarge => None,
        }
    }

    /// The complementarity problem by the banded active-set method from the current set; its
    /// steps.
    fn solve_banded(&mut self) -> Result<usize, SolveError> {
        let st = Stencil { a_face: &self.a_face, c_node: &self.c_node, inv_dt2: self.inv_dt2, inv_dz2: self.inv_dz2 };
        let bound = -self.flooded_margin;
        lcp::solve_swift_stieber(
            &mut self.chol,
            &st,
            &self.rhs,
            bound,
            &mut self.cavitated,
            &mut self.field,
            &mut self.work_field,
        )
        .map(|out| out.iterations)
        .map_err(|e| SolveError::NoConvergence { what: e.into(), iterations: 200, residual: f64::NAN })
    }

    /// Recompute the full-film modal solution and field (after the banded path overwrote the field).
    fn refresh_free_solution(&mut self) {
        let m = self.m;
        modal::solve_uniform(m, &self.a_face, self.inv_dt2, &self.inv_d, &self.beta, &self.rhs, &mut self.modes);
        modal::to_field(m, &self.modes, &self.sines, &mut self.field);
    }

    /// Loads from the axial integrals `col[i]` = ∫ p̄ dz̄ at each interior node.
    fn functionals(&self, col: &[f64]) -> PadLoads {
        let (mut sc, mut ss, mut sp, mut cpp) = (0.0, 0.0, 0.0, 0.0);
        for (i, &v) in col.iter().enumerate() {
            sc += self.node.cos_t[i] * v;
            ss += self.node.sin_t[i] * v;
            sp += self.node.sin_p[i] * v;
            cpp += self.node.cos_p[i] * v;
        }
        let f = self.force_scale * self.dtheta;
        PadLoads { fx: -f * sc, fy: -f * ss, moment: -self.rpiv * f * sp, radial: f * cpp, ..Default::default() }
    }

    /// Dimensional pressure [Pa] of the last solve on the whole pad grid, `(nθ + 1) × (nz + 1)`
    /// values, row-major in θ (leading edge first), including the zero boundary.
    pub fn pressure_field(&self, out: &mut Vec<f64>) {
        let (n, m) = (self.n, self.m);
        let nz = 2 * m;
        out.clear();
        out.resize((n + 2) * (nz + 1), 0.0);
        for i in 0..n {
            for j in 1..nz {
                let jj = if j <= m { j } else { nz - j };
                out[(i + 1) * (nz + 1) + j] = self.field[i * m + jj - 1] * self.pressure_scale;
            }
        }
    }

    /// Grid shape `(nθ + 1, nz + 1)` of [`pressure_field`](PadFilm::pressure_field).
    pub fn grid_shape(&self) -> (usize, usize) {
        (self.n + 2, 2 * self.m + 1)
    }
}

fn axial_integral_field(n: usize, m: usize, dz: f64, field: &[f64], col: &mut [f64]) {
    for i in 0..n {
        let row = &field[i * m..(i + 1) * m];
        col[i] = dz * (2.0 * row[..m - 1].iter().sum::<f64>() + row[m - 1]);
    }
}
