//! Perturbations of a solved film: its stiffness and damping columns (the linearised Reynolds
//! equation on the last solve's factorisation and cavitated set), the squeeze responses of the
//! pad's own rates, and the rate shifts that reuse them without a new solve.

use nalgebra::{Matrix4, Vector4};

use super::{PadCoefficients, PadFilm, PadLoads, Path, Stencil, axial_integral_field, lcp, modal};
use crate::geometry::Cavitation;

/// The response of the last solve's film to a unit rate of one pad DOF (tilt or pivot): the
/// pressure (nodal and modal), the right-hand side and the loads. While the cavitated set holds
/// the film is linear in the rates, so a shift of the rates is the sum of these.
#[derive(Clone)]
pub(super) struct Squeeze {
    pub(super) valid: bool,
    field: Vec<f64>,
    modes: Vec<f64>,
    rhs: Vec<f64>,
    loads: Vector4<f64>,
}

impl Squeeze {
    pub(super) fn new(n: usize, m: usize) -> Self {
        Squeeze {
            valid: false,
            field: vec![0.0; n * m],
            modes: vec![0.0; n * m],
            rhs: vec![0.0; n],
            loads: Vector4::zeros(),
        }
    }
}

impl PadFilm {
    /// Shift the last solve's pad rates by `delta` = (δ̇, ξ̇) without solving again: exact while
    /// the cavitated set holds, which is checked (every free node's pressure stays at or above the
    /// cavitation pressure and every
    /// cavitated node's complementarity multiplier too). Needs the squeeze responses of
    /// [`damping_columns`](Self::damping_columns) for the shifted rates; returns the new loads,
    /// or `None` (nothing changed) when the set would change and a solve is needed.
    pub fn shift_rates(&mut self, delta: [f64; 2]) -> Option<PadLoads> {
        if !self.last.solved || self.last.path == Path::Clipped {
            return None;
        }
        for (d, sq) in delta.iter().zip(&self.last.squeeze) {
            if *d != 0.0 && !sq.valid {
                return None;
            }
        }
        let (n, m) = (self.grid.n, self.grid.m);
        let [d0, d1] = delta;
        let (q0, q1) = (&self.last.squeeze[0], &self.last.squeeze[1]);
        // Candidate field (one pass), its extremes for the tolerances, and the lowest pressure of
        // a free node: this runs once per massless pad and evaluation.
        let nm = n * m;
        let (field, cavitated) = (&self.last.field[..nm], &self.last.cavitated[..nm]);
        let out = &mut self.scratch.work_field[..nm];
        let second = (d1 != 0.0).then(|| (&q1.field[..nm], d1));
        let (p_hi, p_lo, free_lo) = shifted_field(field, (&q0.field[..nm], d0), second, cavitated, out);
        let p_scale = p_hi.max(-p_lo);
        for (i, b) in self.scratch.work_col.iter_mut().enumerate() {
            *b = self.last.rhs[i] + d0 * q0.rhs[i] + d1 * q1.rhs[i];
        }
        if self.grid.cavitation == Cavitation::Reynolds {
            let b_scale = self.scratch.work_col.iter().fold(0.0f64, |a, &v| a.max(v.abs())).max(f64::MIN_POSITIVE);
            let (tol_p, tol_w) = (1e-11 * p_scale.max(f64::MIN_POSITIVE), 1e-11 * b_scale);
            if free_lo < -self.properties.flooded_margin - tol_p {
                return None;
            }
            let st = Stencil {
                a_face: &self.last.a_face,
                c_node: &self.last.c_node,
                inv_dt2: self.grid.inv_dt2,
                inv_dz2: self.grid.inv_dz2,
            };
            for r in 0..nm {
                if self.last.cavitated[r]
                    && st.at(n, m, &self.scratch.work_field, r) - self.scratch.work_col[r / m] < -tol_w
                {
                    return None;
                }
            }
        }
        // Accept: the film is that of the shifted rates.
        std::mem::swap(&mut self.last.field, &mut self.scratch.work_field);
        std::mem::swap(&mut self.last.rhs, &mut self.scratch.work_col);
        let mut loads = self.last.last_loads;
        for (d, sq) in delta.iter().zip(&self.last.squeeze) {
            if *d == 0.0 {
                continue;
            }
            if self.last.path != Path::ActiveSet {
                for (a, q) in self.last.modes.iter_mut().zip(&sq.modes) {
                    *a += d * q;
                }
            }
            loads.fx += d * sq.loads[0];
            loads.fy += d * sq.loads[1];
            loads.moment += d * sq.loads[2];
            loads.radial += d * sq.loads[3];
        }
        // Round-off below the cavitation pressure (as `solve` leaves the field).
        let clip = self.grid.cavitation != Cavitation::None;
        let bound = -self.properties.flooded_margin;
        let (v_max, v_min) = clip_field(&mut self.last.field[..nm], clip, bound);
        let (p_max, above, nonzero) = (v_max.max(0.0), v_max > bound, v_max > 0.0 || v_min < 0.0);
        loads.max_pressure = p_max * self.grid.pressure_scale;
        loads.loaded = match self.last.path {
            Path::Modal => nonzero,
            _ => above,
        };
        self.last.last_loads = loads;
        Some(loads)
    }

    /// Film stiffness and damping matrices at the state of the last successful [`solve`].
    ///
    /// Derived from the linearised Reynolds equation: for a velocity DOF the right-hand side is
    /// the squeeze term's coefficient; for a displacement DOF it is the change of the Couette
    /// term minus the change of the operator (film conductance, including the turbulence
    /// factors' dependence on h) applied to the static pressure. Cavitated nodes keep p′ = 0
    /// (Swift–Stieber), or p′ is discarded where p was clipped (Gümbel).
    ///
    /// [`solve`]: PadFilm::solve
    pub fn coefficients(&mut self) -> PadCoefficients {
        self.prepare_perturbation();
        let mut stiffness = Matrix4::zeros();
        let mut damping = Matrix4::zeros();
        for dof in 0..4 {
            stiffness.set_column(dof, &self.column(true, dof));
            damping.set_column(dof, &self.column(false, dof));
        }
        PadCoefficients { stiffness, damping }
    }

    /// Stiffness columns `−∂F/∂q_b` for the listed DOFs only (Newton Jacobians need one or two).
    pub fn stiffness_columns(&mut self, dofs: &[usize], out: &mut [Vector4<f64>]) {
        self.prepare_perturbation();
        for (o, &d) in out.iter_mut().zip(dofs) {
            *o = self.column(true, d);
        }
    }

    /// Damping columns `−∂F/∂q̇_b` for the listed DOFs only (the massless-pad constraint needs
    /// them). For the pad's own DOFs (2, 3) the squeeze responses are kept for
    /// [`shift_rates`](Self::shift_rates).
    pub fn damping_columns(&mut self, dofs: &[usize], out: &mut [Vector4<f64>]) {
        assert!(self.last.solved, "PadFilm perturbation requested without a successful solve");
        for (o, &d) in out.iter_mut().zip(dofs) {
            *o = self.column(false, d);
            if d >= 2 {
                self.keep_squeeze(d - 2, o);
            }
        }
    }

    /// Keep the perturbation just solved (a unit rate of pad DOF `2 + slot`) as a squeeze response.
    fn keep_squeeze(&mut self, slot: usize, column: &Vector4<f64>) {
        let m = self.grid.m;
        let dof = slot + 2;
        let sq = &mut self.last.squeeze[slot];
        match self.last.path {
            Path::Modal | Path::Capacitance => {
                sq.modes.copy_from_slice(&self.scratch.work_modes);
                modal::to_field(m, &self.scratch.work_modes, &self.grid.sines, &mut sq.field);
            }
            Path::ActiveSet => sq.field.copy_from_slice(&self.scratch.work_field),
            Path::Clipped => {
                sq.valid = false;
                return;
            }
        }
        for (i, b) in sq.rhs.iter_mut().enumerate() {
            *b = -12.0 * self.grid.node.dh(i, dof, self.grid.cp, self.grid.rpiv);
        }
        sq.loads = -column;
        sq.valid = true;
    }

    /// The perturbations need a solved state (the conductance derivatives come with it).
    fn prepare_perturbation(&mut self) {
        assert!(self.last.solved, "PadFilm perturbation requested without a successful solve");
    }

    /// One column of K (displacement) or B (velocity): −(δFx, δFy, δM, δFr) per unit δq_b.
    fn column(&mut self, displacement: bool, dof: usize) -> Vector4<f64> {
        let n = self.grid.n;
        for i in 0..n {
            self.scratch.work_col[i] = if displacement {
                // Change of the Couette term 6Ω ∂h̄/∂θ.
                let d1 = self.grid.face.dh(i + 1, dof, self.grid.cp, self.grid.rpiv);
                let d0 = self.grid.face.dh(i, dof, self.grid.cp, self.grid.rpiv);
                -6.0 * self.last.omega * (d1 - d0) / self.grid.dtheta
            } else {
                // Squeeze term 12 ∂h̄/∂t.
                -12.0 * self.grid.node.dh(i, dof, self.grid.cp, self.grid.rpiv)
            };
        }
        let l = self.perturbation(displacement, dof);
        Vector4::new(-l.fx, -l.fy, -l.moment, -l.radial)
    }

    /// Load perturbation for the uniform right-hand side in `work_col`, plus (for a displacement)
    /// the operator change for DOF `dof` applied to the static field.
    fn perturbation(&mut self, displacement: bool, dof: usize) -> PadLoads {
        let (n, m) = (self.grid.n, self.grid.m);
        let (cp, rpiv) = (self.grid.cp, self.grid.rpiv);
        match self.last.path {
            Path::Modal | Path::Clipped | Path::Capacitance => {
                // Right-hand side of every mode at every node: the uniform load, minus (for a
                // displacement) the operator change applied to the static modal amplitudes.
                let rhs = &mut self.scratch.work_pert;
                for i in 0..n {
                    let w = self.scratch.work_col[i];
                    let row = &mut rhs[i * m..(i + 1) * m];
                    for (r, b) in row.iter_mut().zip(&self.grid.beta) {
                        *r = b * w;
                    }
                    if displacement {
                        let al = self.scratch.da_face[i] * self.grid.face.dh(i, dof, cp, rpiv) * self.grid.inv_dt2;
                        let ar =
                            self.scratch.da_face[i + 1] * self.grid.face.dh(i + 1, dof, cp, rpiv) * self.grid.inv_dt2;
                        let cz = self.scratch.dc_node[i] * self.grid.node.dh(i, dof, cp, rpiv);
                        let p = &self.last.modes[i * m..(i + 1) * m];
                        for k in 0..m {
                            let pw = if i > 0 { self.last.modes[(i - 1) * m + k] } else { 0.0 };
                            let pe = if i + 1 < n { self.last.modes[(i + 1) * m + k] } else { 0.0 };
                            row[k] -= (al + ar + cz * self.grid.eig[k]) * p[k] - al * pw - ar * pe;
                        }
                    }
                }
                modal::solve(
                    m,
                    &self.last.a_face,
                    self.grid.inv_dt2,
                    &self.last.inv_d,
                    &self.scratch.work_pert,
                    &mut self.scratch.work_modes,
                );
                if self.last.path == Path::Capacitance {
                    let mut wm = std::mem::take(&mut self.scratch.work_modes);
                    self.constrain_perturbation(&mut wm);
                    self.scratch.work_modes = wm;
                }
                if self.last.path != Path::Clipped {
                    let mut col = std::mem::take(&mut self.scratch.work_col);
                    modal::axial_integral(m, &self.scratch.work_modes, &self.grid.zeta, &mut col);
                    let l = self.functionals(&col);
                    self.scratch.work_col = col;
                    l
                } else {
                    modal::to_field(m, &self.scratch.work_modes, &self.grid.sines, &mut self.scratch.work_field);
                    for (p, &c) in self.scratch.work_field.iter_mut().zip(&self.last.cavitated) {
                        if c {
                            *p = 0.0;
                        }
                    }
                    let mut col = std::mem::take(&mut self.scratch.work_col);
                    axial_integral_field(n, m, self.grid.dz, &self.scratch.work_field, &mut col);
                    let l = self.functionals(&col);
                    self.scratch.work_col = col;
                    l
                }
            }
            Path::ActiveSet => {
                let rhs = &mut self.scratch.work_field;
                if displacement {
                    for f in 0..=n {
                        self.scratch.a_pert[f] = self.scratch.da_face[f] * self.grid.face.dh(f, dof, cp, rpiv);
                    }
                    for i in 0..n {
                        self.scratch.c_pert[i] = self.scratch.dc_node[i] * self.grid.node.dh(i, dof, cp, rpiv);
                    }
                    let st = Stencil {
                        a_face: &self.scratch.a_pert,
                        c_node: &self.scratch.c_pert,
                        inv_dt2: self.grid.inv_dt2,
                        inv_dz2: self.grid.inv_dz2,
                    };
                    st.apply(n, m, &self.last.field, rhs);
                } else {
                    rhs.fill(0.0);
                }
                if self.last.dense_free_set {
                    for r in 0..n * m {
                        rhs[r] = if self.last.cavitated[r] { 0.0 } else { self.scratch.work_col[r / m] - rhs[r] };
                    }
                    self.last.free.solve_perturbation(&self.last.cavitated, rhs);
                } else {
                    // Right-hand side on the free nodes, scaled like the factorised rows.
                    for r in 0..n * m {
                        let j = r % m + 1;
                        rhs[r] = if self.last.cavitated[r] {
                            0.0
                        } else {
                            lcp::row_weight(j, m) * (self.scratch.work_col[r / m] - rhs[r])
                        };
                    }
                    self.last.chol.solve(rhs);
                }
                let mut col = std::mem::take(&mut self.scratch.work_col);
                axial_integral_field(n, m, self.grid.dz, &self.scratch.work_field, &mut col);
                let l = self.functionals(&col);
                self.scratch.work_col = col;
                l
            }
        }
    }
}

/// Lanes of the reductions below: independent accumulators, so that the passes vectorise (a
/// single running maximum is a dependency chain the compiler may not reorder).
const LANES: usize = 4;

/// `out = field + d0·f0 (+ d1·f1)`; returns its largest and smallest value (with 0) and the
/// smallest value at a node that is not `cavitated` (∞ if none).
#[inline]
fn shifted_field(
    field: &[f64],
    (f0, d0): (&[f64], f64),
    second: Option<(&[f64], f64)>,
    cavitated: &[bool],
    out: &mut [f64],
) -> (f64, f64, f64) {
    let nm = out.len();
    match second {
        Some((f1, d1)) => {
            for r in 0..nm {
                out[r] = field[r] + d0 * f0[r] + d1 * f1[r];
            }
        }
        None => {
            for r in 0..nm {
                out[r] = field[r] + d0 * f0[r];
            }
        }
    }
    let (mut hi, mut lo, mut free_lo) = ([0.0f64; LANES], [0.0f64; LANES], [f64::INFINITY; LANES]);
    let mut oc = out.chunks_exact(LANES);
    let mut cc = cavitated.chunks_exact(LANES);
    for (o, c) in (&mut oc).zip(&mut cc) {
        for l in 0..LANES {
            let p = o[l];
            hi[l] = if p > hi[l] { p } else { hi[l] };
            lo[l] = if p < lo[l] { p } else { lo[l] };
            let free = if c[l] { f64::INFINITY } else { p };
            free_lo[l] = if free < free_lo[l] { free } else { free_lo[l] };
        }
    }
    for (&p, &c) in oc.remainder().iter().zip(cc.remainder()) {
        hi[0] = hi[0].max(p);
        lo[0] = lo[0].min(p);
        if !c {
            free_lo[0] = free_lo[0].min(p);
        }
    }
    let max = |a: [f64; LANES]| a.iter().fold(f64::NEG_INFINITY, |m, &v| m.max(v));
    let min = |a: [f64; LANES]| a.iter().fold(f64::INFINITY, |m, &v| m.min(v));
    (max(hi), min(lo), min(free_lo))
}

/// Raise every value below `bound` to it (when `clip`); returns the largest and smallest value
/// after that.
#[inline]
fn clip_field(field: &mut [f64], clip: bool, bound: f64) -> (f64, f64) {
    let floor = if clip { bound } else { f64::NEG_INFINITY };
    let (mut hi, mut lo) = ([f64::NEG_INFINITY; LANES], [f64::INFINITY; LANES]);
    let mut chunks = field.chunks_exact_mut(LANES);
    for f in &mut chunks {
        for l in 0..LANES {
            let v = if f[l] < floor { floor } else { f[l] };
            f[l] = v;
            hi[l] = if v > hi[l] { v } else { hi[l] };
            lo[l] = if v < lo[l] { v } else { lo[l] };
        }
    }
    for v in chunks.into_remainder() {
        if *v < floor {
            *v = floor;
        }
        hi[0] = hi[0].max(*v);
        lo[0] = lo[0].min(*v);
    }
    (hi.iter().fold(f64::NEG_INFINITY, |m, &v| m.max(v)), lo.iter().fold(f64::INFINITY, |m, &v| m.min(v)))
}
