//! The mechanical static equilibrium of the journal, every pad tilt and every pivot deflection,
//! at the viscosity the films hold ([`crate::equilibrium`] adds the thermal model's fixed point
//! around it and re-exports all of this).
//!
//! Unknowns x, y, δᵢ (and ξᵢ for flexible pivots); equations ΣF + W = 0, Mᵢ = 0,
//! Frᵢ = Fpivot,ᵢ(ξᵢ) (a linear spring or a Hertz contact, [`crate::pivot`]). Pads are independent of each other for a given journal position, so the
//! solver is nested: for each trial journal position every pad's own equations are solved
//! exactly (bracketed Newton on the tilt, and on the pivot deflection around it), and an outer
//! Newton iteration moves the journal with the ω → 0 KC-reduced stiffness as its Jacobian
//! (the static stiffness with the pads re-tilted), backtracking until the load residual falls.
//! The outer Jacobian of a single tilting pad is singular in the tangential direction (a
//! tangential shift is undone exactly by the tilt); the step then uses the pseudo-inverse.
//!
//! # Pads that carry no load
//! Write the film of a pad as h = Cp − e′ cos φ − d sin φ with e′ = Cp m + e_r − ξ and
//! d = e_t + Rpiv δ (e_r, e_t: journal displacement along and across the pivot line). For every
//! d ≤ d* = min over the arc of e′ tan φ the film diverges everywhere, the pad carries exactly
//! nothing, and any such tilt satisfies M = 0: the tilt of an unloaded pad is **not unique**.
//!
//! - e′ > 0 (preload exceeds the journal's retreat): the moment is positive just above d*
//!   (converging leading part) and negative near trailing-edge contact; the pad always carries
//!   load and its tilt is the root in between.
//! - e′ ≤ 0: the moment is negative just above d* (converging trailing part). An offset pivot can
//!   still balance a positive-moment film further up (the plane-slider case e′ = 0); the stable
//!   tilt is then the highest crossing of M from + to −, found by scanning down from trailing
//!   contact. If M is nowhere positive the pad is unloaded.
//!
//! Such a pad (e′ ≤ 0 with a loaded state further up) is **bistable**: at d* it carries nothing
//! and a small disturbance decays (M < 0 just above d*); on the upper root it carries load. The
//! loaded state keeps the load continuous through e′ = 0 (the offset-pivot plane slider) and
//! ends where the positive moment hump vanishes (a saddle-node), where the load jumps.
//! [`crate::equilibrium::equilibrium`] takes the loaded state; when the requested load falls inside such a jump, no
//! equilibrium exists that way and it takes the unloaded state of bistable pads instead
//! ([`Bistable`]).
//!
//! tiltpad's documented choice for an unloaded pad: it sits at d = d*, the boundary of the
//! zero-load set, where its film is parallel to the journal at one edge — the limit of the loaded
//! solution as the pad's load goes to zero and the position from which it picks up load first.
//! Such a pad carries nothing and is reported with `unloaded: true`. Its film coefficients are
//! zero and it is left out of the condensation ([`crate::reduction`]) — unless its film is
//! uniform (e′ = 0, d = d* = 0: a zero-preload pad beside the load, as in a load-on-pad bearing):
//! then it is flooded and perturbed as a full film ([`PadFilm::solve`]), and takes part in the
//! dynamics with those matrices (`PadEquilibrium::dynamic`). This keeps the coefficients
//! continuous as the preload goes to zero: a pad of tiny preload has a whole film of tiny
//! pressure, and its perturbations are a full film's.

use nalgebra::{Matrix2, Vector4};

use crate::error::{InputError, SolveError, finite, positive};
use crate::film::{FilmState, PadCoefficients, PadFilm, PadFlow, PadLoads};
use crate::geometry::rpm_to_rad_s;
use crate::model::{BearingModel, Journal, PadMotion};
use crate::pivot::Pivot;
use crate::reduction::{BearingCoefficients, PadDynamics, reduce_at};

/// A validated operating point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OperatingPoint {
    /// Spin speed Ω [rad/s].
    pub omega: f64,
    /// Static load on the journal [Wx, Wy] [N] (the film carries −W).
    pub load: [f64; 2],
}

impl OperatingPoint {
    /// Validate a speed [rpm] and load [N] for the static problem (speed must be > 0).
    pub fn new(speed_rpm: f64, load: [f64; 2]) -> Result<Self, InputError> {
        positive("operating.speed_rpm", speed_rpm)?;
        finite("operating.load[0]", load[0])?;
        finite("operating.load[1]", load[1])?;
        Ok(OperatingPoint { omega: rpm_to_rad_s(speed_rpm), load })
    }

    /// Magnitude of the load [N].
    pub fn load_magnitude(&self) -> f64 {
        self.load[0].hypot(self.load[1])
    }
}

/// One pad at equilibrium.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PadEquilibrium {
    pub tilt: f64,
    pub pivot: f64,
    pub loads: PadLoads,
    pub coefficients: PadCoefficients,
    /// The film is entirely cavitated (the pad carries nothing; its tilt is the documented choice).
    pub unloaded: bool,
    /// Flows and power loss of the pad's film.
    pub flow: PadFlow,
    /// Temperatures of the thermal model (None when isoviscous).
    pub thermal: Option<crate::lubricant::PadTemperatures>,
}

impl PadEquilibrium {
    /// Takes part in the dynamics: it carries load, or its film is a flooded uniform one whose
    /// perturbations are those of a full film (it carries nothing, but damps and stiffens).
    pub fn dynamic(&self) -> bool {
        !self.unloaded || self.loads.flooded
    }

    /// Magnitude of the load this pad carries [N].
    pub fn load(&self) -> f64 {
        self.loads.fx.hypot(self.loads.fy)
    }
}

/// Flows of the whole bearing [m³/s]: the sums over the pads.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct BearingFlow {
    /// Entering the pads at their leading edges.
    pub inlet: f64,
    /// Leaking out at the sides.
    pub side: f64,
    /// Leaving the pads at their trailing edges.
    pub outlet: f64,
    /// Pressed out of the films by their closing (0 in steady state): with it the pads' balance
    /// `inlet + squeeze − side − outlet` is what Swift–Stieber does not conserve.
    pub squeeze: f64,
    /// Viscous power of all films [W].
    pub power_loss: f64,
}

impl BearingFlow {
    /// The sums of the pads' flows.
    pub fn of(pads: &[crate::film::PadFlow]) -> Self {
        pads.iter().fold(BearingFlow::default(), |a, p| a.plus(p))
    }

    /// These flows with one pad's added.
    pub fn plus(&self, p: &crate::film::PadFlow) -> Self {
        BearingFlow {
            inlet: self.inlet + p.inlet,
            side: self.side + p.side,
            outlet: self.outlet + p.outlet,
            squeeze: self.squeeze + p.squeeze,
            power_loss: self.power_loss + p.power_loss,
        }
    }
}

/// The bearing at static equilibrium.
#[derive(Debug, Clone, PartialEq)]
pub struct Equilibrium {
    /// Spin speed Ω [rad/s].
    pub omega: f64,
    /// Applied load [N].
    pub load: [f64; 2],
    /// Journal centre [m].
    pub x: f64,
    pub y: f64,
    pub pads: Vec<PadEquilibrium>,
    /// Outer Newton iterations used (of the last mechanical solve).
    pub iterations: usize,
    /// Fixed-point iterations of the thermal model (0 when isoviscous).
    pub thermal_iterations: usize,
}

impl Equilibrium {
    /// Viscous power dissipated in all films [W].
    pub fn power_loss(&self) -> f64 {
        self.pads.iter().map(|p| p.flow.power_loss).sum()
    }

    /// Inlet, side and outlet flow of all pads.
    pub fn flow(&self) -> BearingFlow {
        BearingFlow::of(&self.pads.iter().map(|p| p.flow).collect::<Vec<_>>())
    }

    /// e / Cp.
    pub fn eccentricity_ratio(&self, clearance: f64) -> f64 {
        self.x.hypot(self.y) / clearance
    }

    /// Angle from the load direction to the journal displacement, in the direction of rotation [rad].
    pub fn attitude_angle(&self) -> f64 {
        if self.x == 0.0 && self.y == 0.0 {
            return 0.0;
        }
        let load_dir = if self.load[0] == 0.0 && self.load[1] == 0.0 { 0.0 } else { self.load[1].atan2(self.load[0]) };
        let a = self.y.atan2(self.x) - load_dir;
        (a + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI) - std::f64::consts::PI
    }

    /// Journal and pad motion at this equilibrium (for starting a transient).
    pub fn motion(&self) -> (Journal, Vec<PadMotion>) {
        let j = Journal { x: self.x, y: self.y, vx: 0.0, vy: 0.0 };
        let pads = self.pads.iter().map(|p| PadMotion { tilt: p.tilt, pivot: p.pivot, ..Default::default() }).collect();
        (j, pads)
    }

    /// Pad data for the frequency-dependent reduction.
    pub fn dynamics(&self, model: &BearingModel) -> Vec<PadDynamics> {
        let b = &model.bearing;
        self.pads
            .iter()
            .zip(&b.pads)
            .map(|(p, g)| PadDynamics {
                coefficients: p.coefficients,
                tilting: !g.fixed,
                // A nonlinear pivot acts with its tangent stiffness at the equilibrium deflection.
                pivot_stiffness: g.pivot.map(|law| law.stiffness(p.pivot)),
                inertia: b.pad_inertia,
                mass: b.pad_mass,
                loaded: p.dynamic(),
            })
            .collect()
    }

    /// Bearing coefficients at the given frequency ratios Λ = ω/Ω.
    pub fn coefficients(&self, model: &BearingModel, ratios: &[f64]) -> Vec<BearingCoefficients> {
        let dynamics = self.dynamics(model);
        ratios.iter().map(|&r| BearingCoefficients::at_ratio(&dynamics, r, self.omega)).collect()
    }
}

/// Which stable state a bistable pad takes (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Bistable {
    /// The loaded state, wherever it exists.
    Loaded,
    /// The unloaded state, whenever the journal has retreated past the preload (e′ ≤ 0).
    Unloaded,
}

/// Settings of the equilibrium iteration.
#[derive(Debug, Clone, Copy)]
pub struct Settings {
    /// Load residual tolerance relative to max(|W|, μΩR³L/Cp²).
    pub tolerance: f64,
    pub max_iterations: usize,
    pub bistable: Bistable,
}

impl Default for Settings {
    fn default() -> Self {
        Settings { tolerance: 1e-10, max_iterations: 100, bistable: Bistable::Loaded }
    }
}

/// The mechanical equilibrium at the viscosity the films hold now (the thermal model's frozen
/// field, or the isoviscous one), from a cold start.
pub fn mechanical_equilibrium(model: &mut BearingModel, op: &OperatingPoint) -> Result<Equilibrium, SolveError> {
    // Flexible pivots: the rigid-pivot equilibrium, with every pivot deflected by its pad's load,
    // is a start from which the joint tilt–deflection Newton of each pad converges at once (a
    // cold start needs the slow bracketed search for most pads and outer iterations).
    if model.bearing.has_flexible_pivots()
        && let Ok(mut start) = solve_equilibrium(model, op, None, Settings::default(), true)
    {
        for (p, g) in start.pads.iter_mut().zip(&model.bearing.pads) {
            p.pivot = g.pivot.map_or(0.0, |law| law.deflection(p.loads.radial));
        }
        if let Ok(eq) = equilibrium_from(model, op, Some(&start), Settings::default()) {
            return Ok(eq);
        }
    }
    match equilibrium_from(model, op, None, Settings::default()) {
        Err(SolveError::NoConvergence { .. }) => {
            equilibrium_from(model, op, None, Settings { bistable: Bistable::Unloaded, ..Settings::default() })
        }
        other => other,
    }
}

/// [`mechanical_equilibrium`] starting from a previous solution, falling back to a cold start.
pub fn mechanical_equilibrium_from(
    model: &mut BearingModel,
    op: &OperatingPoint,
    start: Option<&Equilibrium>,
) -> Result<Equilibrium, SolveError> {
    match equilibrium_from(model, op, start, Settings::default()) {
        Ok(eq) => Ok(eq),
        Err(_) if start.is_some() => mechanical_equilibrium(model, op),
        Err(e) => Err(e),
    }
}

/// Static (mechanical) equilibrium starting from a previous solution (continuation in load or
/// speed), at the viscosity the films hold.
pub fn equilibrium_from(
    model: &mut BearingModel,
    op: &OperatingPoint,
    start: Option<&Equilibrium>,
    settings: Settings,
) -> Result<Equilibrium, SolveError> {
    solve_equilibrium(model, op, start, settings, false)
}

/// [`equilibrium_from`], with every pivot taken rigid when `rigid`.
fn solve_equilibrium(
    model: &mut BearingModel,
    op: &OperatingPoint,
    start: Option<&Equilibrium>,
    settings: Settings,
    rigid: bool,
) -> Result<Equilibrium, SolveError> {
    let omega = op.omega;
    let b = &model.bearing;
    let cp = b.clearance;
    let force_unit = b.viscosity * omega * b.radius.powi(3) * b.length / (cp * cp);
    let tol = settings.tolerance * op.load_magnitude().max(force_unit);

    let (mut x, mut y, mut pads) = match start {
        Some(e) => (e.x, e.y, e.motion().1),
        None => (0.0, 0.0, vec![PadMotion::default(); b.pads.len()]),
    };
    let mut loads = vec![PadLoads::default(); pads.len()];
    let mut unloaded = vec![false; pads.len()];
    let branch = settings.bistable;
    let (mut fx, mut fy) =
        solve_pads(&mut model.films, x, y, omega, rigid, branch, &mut pads, &mut loads, &mut unloaded)?;
    let mut iterations = 0;
    loop {
        let (rx, ry) = (fx + op.load[0], fy + op.load[1]);
        let rnorm = rx.hypot(ry);
        if rnorm <= tol {
            break;
        }
        if iterations >= settings.max_iterations {
            return Err(SolveError::NoConvergence { what: "static equilibrium".into(), iterations, residual: rnorm });
        }
        iterations += 1;
        let ks = static_stiffness(model, &unloaded, &pads, rigid);
        let (dx, dy) = newton_step(&ks, rx, ry, cp);
        // Backtrack until the trial is feasible and the residual falls.
        let mut t = 1.0;
        loop {
            let (tx, ty) = (x + t * dx, y + t * dy);
            let mut trial = pads.clone();
            let mut tl = loads.clone();
            let mut tu = unloaded.clone();
            match solve_pads(&mut model.films, tx, ty, omega, rigid, branch, &mut trial, &mut tl, &mut tu) {
                Ok((nfx, nfy)) => {
                    let r_new = (nfx + op.load[0]).hypot(nfy + op.load[1]);
                    if r_new < (1.0 - 1e-4 * t) * rnorm || r_new <= tol {
                        x = tx;
                        y = ty;
                        pads = trial;
                        loads = tl;
                        unloaded = tu;
                        fx = nfx;
                        fy = nfy;
                        break;
                    }
                }
                Err(SolveError::FilmCollapse { .. }) => {}
                Err(e) => return Err(e),
            }
            t *= 0.5;
            if t < 1e-6 {
                return Err(SolveError::NoConvergence {
                    what: "static equilibrium (line search)".into(),
                    iterations,
                    residual: rnorm,
                });
            }
        }
    }
    // Coefficients at the converged state: each film's last solve is at this state.
    let mut out = Vec::with_capacity(pads.len());
    for (k, film) in model.films.iter_mut().enumerate() {
        let coefficients = film.coefficients();
        out.push(PadEquilibrium {
            tilt: pads[k].tilt,
            pivot: pads[k].pivot,
            loads: loads[k],
            coefficients,
            unloaded: unloaded[k],
            flow: film.flow(),
            thermal: None,
        });
    }
    Ok(Equilibrium { omega, load: op.load, x, y, pads: out, iterations, thermal_iterations: 0 })
}

/// The film force on the journal held at (x, y), with every pad re-solved into its own
/// equilibrium (tilt, pivot deflection) starting from `pads`, which receives the new pad state.
/// Its slope is the static stiffness that the ω → 0 reduction must reproduce.
pub fn force_with_pads_in_equilibrium(
    model: &mut BearingModel,
    x: f64,
    y: f64,
    omega: f64,
    pads: &mut [PadMotion],
) -> Result<(f64, f64), SolveError> {
    let n = pads.len();
    let (mut l, mut u) = (vec![PadLoads::default(); n], vec![false; n]);
    solve_pads(&mut model.films, x, y, omega, false, Bistable::Loaded, pads, &mut l, &mut u)
}

/// Newton step Δ = Ks⁻¹ R, pseudo-inverse where Ks is singular, a small step along the residual
/// when nothing carries load yet.
fn newton_step(ks: &Matrix2<f64>, rx: f64, ry: f64, cp: f64) -> (f64, f64) {
    let svd = ks.svd(true, true);
    let smax = svd.singular_values.max();
    if !(smax > 0.0) {
        let r = rx.hypot(ry);
        return (0.1 * cp * rx / r, 0.1 * cp * ry / r);
    }
    let step = svd.solve(&nalgebra::Vector2::new(rx, ry), 1e-9 * smax).expect("SVD with both factors computed");
    (step[0], step[1])
}

/// The ω → 0 KC-reduced stiffness at the films' last solved states.
fn static_stiffness(model: &mut BearingModel, unloaded: &[bool], pads: &[PadMotion], rigid: bool) -> Matrix2<f64> {
    let b = &model.bearing;
    let mut dynamics = Vec::with_capacity(model.films.len());
    let mut cols = [Vector4::zeros(); 4];
    for (k, film) in model.films.iter_mut().enumerate() {
        let g = b.pads[k];
        if unloaded[k] {
            continue;
        }
        film.stiffness_columns(&[0, 1, 2, 3], &mut cols);
        let stiffness = nalgebra::Matrix4::from_columns(&cols);
        dynamics.push(PadDynamics {
            coefficients: PadCoefficients { stiffness, damping: nalgebra::Matrix4::zeros() },
            tilting: !g.fixed,
            pivot_stiffness: if rigid { None } else { g.pivot.map(|law| law.stiffness(pads[k].pivot)) },
            inertia: 0.0,
            mass: 0.0,
            loaded: true,
        });
    }
    reduce_at(&dynamics, 0.0).map(|c| c.re)
}

/// Solve every pad's own equilibrium at journal position (x, y); returns the film force sum.
/// On success each film's last solve is at the returned pad state.
fn solve_pads(
    films: &mut [PadFilm],
    x: f64,
    y: f64,
    omega: f64,
    rigid: bool,
    branch: Bistable,
    pads: &mut [PadMotion],
    loads: &mut [PadLoads],
    unloaded: &mut [bool],
) -> Result<(f64, f64), SolveError> {
    let (mut fx, mut fy) = (0.0, 0.0);
    for (k, film) in films.iter_mut().enumerate() {
        let pivot = if rigid { None } else { film.pad().pivot };
        let (motion, l, u) = solve_pad(film, x, y, omega, pivot, branch, pads[k])?;
        pads[k] = motion;
        loads[k] = l;
        unloaded[k] = u;
        fx += l.fx;
        fy += l.fy;
    }
    Ok((fx, fy))
}

/// One pad's equilibrium (tilt, and pivot deflection if flexible) for a fixed journal position.
/// Returns the pad motion, its loads, and whether it counts as unloaded: a vanishing load (a pad
/// at the edge of the zero-load set) has round-off film matrices, so it counts as unloaded too.
pub fn solve_pad(
    film: &mut PadFilm,
    x: f64,
    y: f64,
    omega: f64,
    pivot: Option<Pivot>,
    branch: Bistable,
    guess: PadMotion,
) -> Result<(PadMotion, PadLoads, bool), SolveError> {
    let pad = *film.pad();
    let (motion, loads, unloaded) = if pad.fixed {
        let l = film.solve(&FilmState { x, y, ..Default::default() }, omega)?;
        (PadMotion::default(), l, !l.loaded)
    } else {
        match pivot {
            None => {
                let (tilt, l, u) = solve_tilt(film, x, y, 0.0, omega, branch, guess.tilt)?;
                (PadMotion { tilt, ..Default::default() }, l, u)
            }
            Some(law) => match flexible_newton(film, x, y, omega, &law, guess) {
                Some(done) => done,
                None => solve_flexible(film, x, y, omega, &law, branch, guess)?,
            },
        }
    };
    let negligible = loads.fx.hypot(loads.fy) < film.negligible_load(omega);
    Ok((motion, loads, unloaded || negligible))
}

/// Journal displacement along (e_r) and across (e_t) the pad's pivot line.
fn pivot_frame(film: &PadFilm, x: f64, y: f64) -> (f64, f64) {
    let (s, c) = film.pad().pivot_angle.sin_cos();
    (x * c + y * s, -x * s + y * c)
}

/// Moment equilibrium of a pad on a rigid pivot at pivot deflection `xi`.
fn solve_tilt(
    film: &mut PadFilm,
    x: f64,
    y: f64,
    xi: f64,
    omega: f64,
    branch: Bistable,
    guess: f64,
) -> Result<(f64, PadLoads, bool), SolveError> {
    let pad = *film.pad();
    // A deformed film (thermal model) is bracketed as the rigid film nearest it: its deformation's
    // least-squares part d0 + dc cos φ + ds sin φ shifts the clearance, the preload term and the
    // tilt term; the rest (the crown's higher harmonics, a few per cent of Cp) the bracket ignores.
    let [d0, dc, ds] = film.deformation_fit();
    let cp = film.clearance() + d0;
    let rpiv = film.pivot_radius();
    let (e_r, e_t) = pivot_frame(film, x, y);
    let e_t = e_t - ds;
    let mut e = film.clearance() * pad.preload + e_r - xi - dc;
    if e.abs() < 1e-12 * cp {
        // Round-off of the pivot-frame projection: a pad exactly at zero effective preload.
        e = 0.0;
    }
    let (pl, pt) = (pad.phi_leading(), pad.phi_trailing());
    let floor = 1e-4 * cp;
    if e >= cp - floor {
        return Err(SolveError::FilmCollapse {
            detail: format!("pad at {:.1} deg: the journal reaches the pad at its pivot", pad.pivot_angle.to_degrees()),
        });
    }
    let state = |d: f64| FilmState { x, y, tilt: (d - e_t) / rpiv, pivot: xi, ..Default::default() };
    // Feasible range: leading and trailing edges and the interior minimum stay open.
    let inner = ((cp - floor).powi(2) - e * e).sqrt();
    // Film at angle φ: h ≥ floor ⇔ d ≤ g(φ) for φ > 0 and d ≥ g(φ) for φ < 0, with
    // g(φ) = (Cp − floor − e′ cos φ)/sin φ. g is monotone except for its extremum ±inner at
    // cos φ = e′/(Cp − floor), which exists only for e′ > 0 (an interior film minimum).
    let g = |phi: f64| (cp - floor - e * phi.cos()) / phi.sin();
    let phi_s = if e > 0.0 { (e / (cp - floor)).acos() } else { f64::INFINITY };
    let mut hi = if phi_s < pt { inner } else { g(pt) };
    let feasible_lo = if phi_s < -pl { -inner } else { g(pl) };
    let mut d = rpiv * guess + e_t;
    let mut lo;
    if e > 0.0 {
        // Moment positive just above the zero-load boundary, negative near trailing contact.
        lo = (e * pl.tan()).max(feasible_lo);
        if !(d > lo && d < hi) {
            d = if 0.0 > lo && 0.0 < hi { 0.0 } else { 0.5 * (lo + hi) };
        }
    } else {
        // Moment negative just above the zero-load boundary d*: the pad carries load only if a
        // positive-moment tilt exists further up; the stable tilt is the highest + to − crossing.
        let d_star = e * pt.tan();
        let bottom = d_star.max(feasible_lo);
        let mut positive = None;
        if branch == Bistable::Unloaded {
            // the unloaded state, without looking for a loaded one
        } else if d > bottom && d < hi && film.solve(&state(d), omega)?.moment > 0.0 {
            positive = Some(d);
        } else {
            const SCAN: usize = 16;
            let top = hi;
            for k in 1..SCAN {
                let dk = top - (top - bottom) * k as f64 / SCAN as f64;
                if film.solve(&state(dk), omega)?.moment > 0.0 {
                    positive = Some(dk);
                    break;
                }
                hi = dk;
            }
        }
        match positive {
            Some(dp) => {
                lo = dp;
                if !(d > lo && d < hi) {
                    d = 0.5 * (lo + hi);
                }
            }
            None => {
                let l = film.solve(&state(d_star), omega)?;
                return Ok(((d_star - e_t) / rpiv, l, !l.loaded));
            }
        }
    }
    if !(lo < hi) {
        return Err(SolveError::FilmCollapse {
            detail: format!("pad at {:.1} deg: no tilt keeps the film open", pad.pivot_angle.to_degrees()),
        });
    }
    let mut col = [Vector4::zeros()];
    for _ in 0..200 {
        let l = film.solve(&state(d), omega)?;
        let m = l.moment;
        if m > 0.0 || (m == 0.0 && !l.loaded) {
            lo = d;
        } else if m < 0.0 {
            hi = d;
        } else {
            return Ok(((d - e_t) / rpiv, l, false));
        }
        film.stiffness_columns(&[2], &mut col);
        let dm_dd = -col[0][2] / rpiv;
        let mut next = if l.loaded && dm_dd < 0.0 { d - m / dm_dd } else { f64::NAN };
        if !(next > lo && next < hi) {
            next = 0.5 * (lo + hi);
        }
        if (next - d).abs() <= 1e-12 * cp || hi - lo <= 1e-13 * cp {
            let l = film.solve(&state(next), omega)?;
            // A collapsed bracket must hold a root: the remaining moment may not move the tilt by
            // more than 1e-6 Cp at the local moment slope.
            if l.loaded && dm_dd.is_finite() && l.moment.abs() > 1e-6 * cp * dm_dd.abs() {
                return Err(SolveError::NoConvergence {
                    what: format!(
                        "pad tilt at {:.1} deg (moment changes sign without a root)",
                        pad.pivot_angle.to_degrees()
                    ),
                    iterations: 0,
                    residual: l.moment,
                });
            }
            return Ok(((next - e_t) / rpiv, l, !l.loaded));
        }
        d = next;
    }
    Err(SolveError::NoConvergence { what: "pad tilt".into(), iterations: 200, residual: f64::NAN })
}

/// Joint Newton iteration on (δ, ξ) from a warm start, for a loaded pad on a flexible pivot:
/// M = 0 and Fr = kpiv ξ with the 2×2 Jacobian of the pad film matrices. Returns `None` when
/// it does not converge quickly or the pad is (or becomes) unloaded; the bracketed nested solve
/// then takes over.
fn flexible_newton(
    film: &mut PadFilm,
    x: f64,
    y: f64,
    omega: f64,
    law: &Pivot,
    guess: PadMotion,
) -> Option<(PadMotion, PadLoads, bool)> {
    let cp = film.clearance();
    let rpiv = film.pivot_radius();
    if !(guess.pivot >= 0.0) {
        return None;
    }
    let (mut tilt, mut xi) = (guess.tilt, guess.pivot);
    let mut cols = [Vector4::zeros(); 2];
    let mut l = film.solve(&FilmState { x, y, tilt, pivot: xi, ..Default::default() }, omega).ok()?;
    for _ in 0..30 {
        if !l.loaded {
            return None;
        }
        film.stiffness_columns(&[2, 3], &mut cols);
        // Residual (M, Fr − F_pivot(ξ)); Jacobian from K = −∂F/∂q and the pivot's tangent.
        let (fp, kp) = law.force(xi);
        let (r1, r2) = (l.moment, l.radial - fp);
        let (j11, j12, j21, j22) = (-cols[0][2], -cols[1][2], -cols[0][3], -cols[1][3] - kp);
        let det = j11 * j22 - j12 * j21;
        if !(det.is_finite() && det != 0.0) {
            return None;
        }
        let mut dt = -(r1 * j22 - j12 * r2) / det;
        let mut dxi = -(j11 * r2 - j21 * r1) / det;
        let converged = rpiv * dt.abs() <= 1e-12 * cp && dxi.abs() <= 1e-11 * cp.max(xi.abs());
        // Trust region of a tenth of the clearance; halve the step while the film would close.
        let size = (rpiv * dt.abs()).max(dxi.abs()) / (0.1 * cp);
        if size > 1.0 {
            dt /= size;
            dxi /= size;
        }
        let mut accepted = None;
        for _ in 0..10 {
            let st = FilmState { x, y, tilt: tilt + dt, pivot: xi + dxi, ..Default::default() };
            if let Ok(next) = film.solve(&st, omega) {
                accepted = Some(next);
                break;
            }
            dt *= 0.5;
            dxi *= 0.5;
        }
        l = accepted?;
        tilt += dt;
        xi += dxi;
        if converged {
            return l.loaded.then_some((PadMotion { tilt, pivot: xi, ..Default::default() }, l, false));
        }
    }
    None
}

/// Pad on a flexible pivot: Fr(ξ) = kpiv ξ with the tilt re-solved at every ξ.
///
/// g(ξ) = Fr(ξ) − kpiv ξ falls with ξ (the pivot gives way, the film opens). A trial ξ at which
/// the pad cannot balance its moment with an open film counts as g > 0: the pivot must deflect
/// further.
fn solve_flexible(
    film: &mut PadFilm,
    x: f64,
    y: f64,
    omega: f64,
    law: &Pivot,
    branch: Bistable,
    guess: PadMotion,
) -> Result<(PadMotion, PadLoads, bool), SolveError> {
    let pad = *film.pad();
    let cp = film.clearance();
    let (e_r, _) = pivot_frame(film, x, y);
    // The film at the pivot must stay open: e′ = Cp m + e_r − ξ < Cp.
    let xi_open = (cp * pad.preload + e_r - cp * (1.0 - 2e-4)).max(0.0);
    let (mut lo, mut hi) = (xi_open, f64::INFINITY);
    let mut xi = if guess.pivot > xi_open {
        guess.pivot
    } else if xi_open > 0.0 {
        xi_open + 0.05 * cp
    } else {
        0.0
    };
    let mut tilt = guess.tilt;
    let mut cols = [Vector4::zeros(); 2];
    // Step of the upward search while no upper bracket is known; doubles at each failure.
    let mut march = 0.05 * cp;
    for _ in 0..200 {
        let mut next;
        match solve_tilt(film, x, y, xi, omega, branch, tilt) {
            Ok((t, l, unloaded)) => {
                tilt = t;
                let (fp, kp) = law.force(xi);
                let g = l.radial - fp;
                if unloaded && xi == 0.0 {
                    return Ok((PadMotion { tilt, ..Default::default() }, l, true));
                }
                if g > 0.0 {
                    lo = xi;
                    // Fr only falls with ξ and the pivot force is convex in ξ (linear, or a Hertz
                    // contact stiffening with load), so ξ + g/k_t over-deflects: an upper bracket.
                    if kp > 0.0 {
                        hi = hi.min(xi + g / kp);
                    }
                } else if g < 0.0 {
                    hi = xi;
                } else {
                    return Ok((PadMotion { tilt, pivot: xi, ..Default::default() }, l, unloaded));
                }
                film.stiffness_columns(&[2, 3], &mut cols);
                // dFr/dξ with the tilt re-solved: −K_ξξ + K_ξδ K_δξ / K_δδ.
                let (k22, k23, k32, k33) = (cols[0][2], cols[1][2], cols[0][3], cols[1][3]);
                let dfr = if k22 != 0.0 { -k33 + k32 * k23 / k22 } else { -k33 };
                next = if dfr - kp != 0.0 { xi - g / (dfr - kp) } else { xi + march };
            }
            Err(err @ (SolveError::FilmCollapse { .. } | SolveError::NoConvergence { .. })) => {
                // Only a pinched pad (journal pressing in, e′ > 0) is helped by a larger deflection;
                // a pad the journal has left cannot be, and the caller must step back instead.
                if cp * pad.preload + e_r - xi <= 0.0 {
                    return Err(err);
                }
                lo = xi;
                next = if hi.is_finite() { 0.5 * (lo + hi) } else { xi + march };
                march *= 2.0;
            }
            Err(e) => return Err(e),
        }
        if !(next > lo && next < hi) {
            next = if hi.is_finite() { 0.5 * (lo + hi) } else { lo + march };
        }
        let tol = 1e-11 * cp.max(xi.abs());
        if hi.is_finite() && ((next - xi).abs() <= tol || hi - lo <= 0.1 * tol) {
            let (t, l, u) = solve_tilt(film, x, y, next, omega, branch, tilt)?;
            // A collapsed bracket must hold a root (Fr jumps where a bistable pad changes state).
            let (fp, kp) = law.force(next);
            let g = l.radial - fp;
            if g.abs() > 1e-6 * (kp * cp).max(l.radial.abs()) {
                return Err(SolveError::NoConvergence {
                    what: format!("pivot deflection at {:.1} deg (pivot force jumps)", pad.pivot_angle.to_degrees()),
                    iterations: 0,
                    residual: g,
                });
            }
            return Ok((PadMotion { tilt: t, pivot: next, ..Default::default() }, l, u));
        }
        xi = next;
    }
    Err(SolveError::NoConvergence { what: "pivot deflection".into(), iterations: 200, residual: f64::NAN })
}
