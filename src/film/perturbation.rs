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
        if !self.solved || self.path == Path::Clipped {
            return None;
        }
        for (d, sq) in delta.iter().zip(&self.squeeze) {
            if *d != 0.0 && !sq.valid {
                return None;
            }
        }
        let (n, m) = (self.n, self.m);
        let [d0, d1] = delta;
        let (q0, q1) = (&self.squeeze[0], &self.squeeze[1]);
        // Candidate field (one pass), its extremes for the tolerances, and the lowest pressure of
        // a free node (the passes are branch-free so that they vectorise: this runs once per
        // massless pad and evaluation).
        let nm = n * m;
        let (field, cavitated) = (&self.field[..nm], &self.cavitated[..nm]);
        let (f0, f1) = (&q0.field[..nm], &q1.field[..nm]);
        let out = &mut self.work_field[..nm];
        let (mut p_hi, mut p_lo, mut free_lo) = (0.0f64, 0.0f64, f64::INFINITY);
        if d1 == 0.0 {
            for r in 0..nm {
                let p = field[r] + d0 * f0[r];
                out[r] = p;
                p_hi = if p > p_hi { p } else { p_hi };
                p_lo = if p < p_lo { p } else { p_lo };
                let free = if cavitated[r] { f64::INFINITY } else { p };
                free_lo = if free < free_lo { free } else { free_lo };
            }
        } else {
            for r in 0..nm {
                let p = field[r] + d0 * f0[r] + d1 * f1[r];
                out[r] = p;
                p_hi = if p > p_hi { p } else { p_hi };
                p_lo = if p < p_lo { p } else { p_lo };
                let free = if cavitated[r] { f64::INFINITY } else { p };
                free_lo = if free < free_lo { free } else { free_lo };
            }
        }
        let p_scale = p_hi.max(-p_lo);
        for (i, b) in self.work_col.iter_mut().enumerate() {
            *b = self.rhs[i] + d0 * q0.rhs[i] + d1 * q1.rhs[i];
        }
        if self.cavitation == Cavitation::Reynolds {
            let b_scale = self.work_col.iter().fold(0.0f64, |a, &v| a.max(v.abs())).max(f64::MIN_POSITIVE);
            let (tol_p, tol_w) = (1e-11 * p_scale.max(f64::MIN_POSITIVE), 1e-11 * b_scale);
            if free_lo < -self.flooded_margin - tol_p {
                return None;
            }
            let st =
                Stencil { a_face: &self.a_face, c_node: &self.c_node, inv_dt2: self.inv_dt2, inv_dz2: self.inv_dz2 };
            for r in 0..nm {
                if self.cavitated[r] && st.at(n, m, &self.work_field, r) - self.work_col[r / m] < -tol_w {
                    return None;
                }
            }
        }
        // Accept: the film is that of the shifted rates.
        std::mem::swap(&mut self.field, &mut self.work_field);
        std::mem::swap(&mut self.rhs, &mut self.work_col);
        let mut loads = self.last_loads;
        for (d, sq) in delta.iter().zip(&self.squeeze) {
            if *d == 0.0 {
                continue;
            }
            if self.path != Path::ActiveSet {
                for (a, q) in self.modes.iter_mut().zip(&sq.modes) {
                    *a += d * q;
                }
            }
            loads.fx += d * sq.loads[0];
            loads.fy += d * sq.loads[1];
            loads.moment += d * sq.loads[2];
            loads.radial += d * sq.loads[3];
        }
        // Round-off below the cavitation pressure (as `solve` leaves the field).
        let clip = self.cavitation != Cavitation::None;
        let bound = -self.flooded_margin;
        let (mut p_max, mut nonzero, mut above) = (0.0f64, false, false);
        for p in self.field[..nm].iter_mut() {
            let v = if clip && *p < bound { bound } else { *p };
            *p = v;
            above |= v > bound;
            p_max = if v > p_max { v } else { p_max };
            nonzero |= v != 0.0;
        }
        loads.max_pressure = p_max * self.pressure_scale;
        loads.loaded = match self.path {
            Path::Modal => nonzero,
            _ => above,
        };
        self.last_loads = loads;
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
        assert!(self.solved, "PadFilm perturbation requested without a successful solve");
        for (o, &d) in out.iter_mut().zip(dofs) {
            *o = self.column(false, d);
            if d >= 2 {
                self.keep_squeeze(d - 2, o);
            }
        }
    }

    /// Keep the perturbation just solved (a unit rate of pad DOF `2 + slot`) as a squeeze response.
    fn keep_squeeze(&mut self, slot: usize, column: &Vector4<f64>) {
        let m = self.m;
        let dof = slot + 2;
        let sq = &mut self.squeeze[slot];
        match self.path {
            Path::Modal | Path::Capacitance => {
                sq.modes.copy_from_slice(&self.work_modes);
                modal::to_field(m, &self.work_modes, &self.sines, &mut sq.field);
            }
            Path::ActiveSet => sq.field.copy_from_slice(&self.work_field),
            Path::Clipped => {
                sq.valid = false;
                return;
            }
        }
        for (i, b) in sq.rhs.iter_mut().enumerate() {
            *b = -12.0 * self.node.dh(i, dof, self.cp, self.rpiv);
        }
        sq.loads = -column;
        sq.valid = true;
    }

    /// The perturbations need a solved state (the conductance derivatives come with it).
    fn prepare_perturbation(&mut self) {
        assert!(self.solved, "PadFilm perturbation requested without a successful solve");
    }

    /// One column of K (displacement) or B (velocity): −(δFx, δFy, δM, δFr) per unit δq_b.
    fn column(&mut self, displacement: bool, dof: usize) -> Vector4<f64> {
        let n = self.n;
        for i in 0..n {
            self.work_col[i] = if displacement {
                // Change of the Couette term 6Ω ∂h̄/∂θ.
                let d1 = self.face.dh(i + 1, dof, self.cp, self.rpiv);
                let d0 = self.face.dh(i, dof, self.cp, self.rpiv);
                -6.0 * self.omega * (d1 - d0) / self.dtheta
            } else {
                // Squeeze term 12 ∂h̄/∂t.
                -12.0 * self.node.dh(i, dof, self.cp, self.rpiv)
            };
        }
        let l = self.perturbation(displacement, dof);
        Vector4::new(-l.fx, -l.fy, -l.moment, -l.radial)
    }

    /// Load perturbation for the uniform right-hand side in `work_col`, plus (for a displacement)
    /// the operator change for DOF `dof` applied to the static field.
    fn perturbation(&mut self, displacement: bool, dof: usize) -> PadLoads {
        let (n, m) = (self.n, self.m);
        let (cp, rpiv) = (self.cp, self.rpiv);
        match self.path {
            Path::Modal | Path::Clipped | Path::Capacitance => {
                // Right-hand side of every mode at every node: the uniform load, minus (for a
                // displacement) the operator change applied to the static modal amplitudes.
                let rhs = &mut self.work_pert;
                for i in 0..n {
                    let w = self.work_col[i];
                    let row = &mut rhs[i * m..(i + 1) * m];
                    for (r, b) in row.iter_mut().zip(&self.beta) {
                        *r = b * w;
                    }
                    if displacement {
                        let al = self.da_face[i] * self.face.dh(i, dof, cp, rpiv) * self.inv_dt2;
                        let ar = self.da_face[i + 1] * self.face.dh(i + 1, dof, cp, rpiv) * self.inv_dt2;
                        let cz = self.dc_node[i] * self.node.dh(i, dof, cp, rpiv);
                        let p = &self.modes[i * m..(i + 1) * m];
                        for k in 0..m {
                            let pw = if i > 0 { self.modes[(i - 1) * m + k] } else { 0.0 };
                            let pe = if i + 1 < n { self.modes[(i + 1) * m + k] } else { 0.0 };
                            row[k] -= (al + ar + cz * self.eig[k]) * p[k] - al * pw - ar * pe;
                        }
                    }
                }
                modal::solve(m, &self.a_face, self.inv_dt2, &self.inv_d, &self.work_pert, &mut self.work_modes);
                if self.path == Path::Capacitance {
                    let mut wm = std::mem::take(&mut self.work_modes);
                    self.constrain_perturbation(&mut wm);
                    self.work_modes = wm;
                }
                if self.path != Path::Clipped {
                    let mut col = std::mem::take(&mut self.work_col);
                    modal::axial_integral(m, &self.work_modes, &self.zeta, &mut col);
                    let l = self.functionals(&col);
                    self.work_col = col;
                    l
                } else {
                    modal::to_field(m, &self.work_modes, &self.sines, &mut self.work_field);
                    for (p, &c) in self.work_field.iter_mut().zip(&self.cavitated) {
                        if c {
                            *p = 0.0;
                        }
                    }
                    let mut col = std::mem::take(&mut self.work_col);
                    axial_integral_field(n, m, self.dz, &self.work_field, &mut col);
                    let l = self.functionals(&col);
                    self.work_col = col;
                    l
                }
            }
            Path::ActiveSet => {
                let rhs = &mut self.work_field;
                if displacement {
                    for f in 0..=n {
                        self.a_pert[f] = self.da_face[f] * self.face.dh(f, dof, cp, rpiv);
                    }
                    for i in 0..n {
                        self.c_pert[i] = self.dc_node[i] * self.node.dh(i, dof, cp, rpiv);
                    }
                    let st = Stencil {
                        a_face: &self.a_pert,
                        c_node: &self.c_pert,
                        inv_dt2: self.inv_dt2,
                        inv_dz2: self.inv_dz2,
                    };
                    st.apply(n, m, &self.field, rhs);
                } else {
                    rhs.fill(0.0);
                }
                if self.dense_free_set {
                    for r in 0..n * m {
                        rhs[r] = if self.cavitated[r] { 0.0 } else { self.work_col[r / m] - rhs[r] };
                    }
                    self.free.solve_perturbation(&self.cavitated, rhs);
                } else {
                    // Right-hand side on the free nodes, scaled like the factorised rows.
                    for r in 0..n * m {
                        let j = r % m + 1;
                        rhs[r] = if self.cavitated[r] {
                            0.0
                        } else {
                            lcp::row_weight(j, m) * (self.work_col[r / m] - rhs[r])
                        };
                    }
                    self.chol.solve(rhs);
                }
                let mut col = std::mem::take(&mut self.work_col);
                axial_integral_field(n, m, self.dz, &self.work_field, &mut col);
                let l = self.functionals(&col);
                self.work_col = col;
                l
            }
        }
    }
}
