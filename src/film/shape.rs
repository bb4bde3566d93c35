//! The film's shape: h̄(φ) = 1 − a cos φ − b sin φ in the pad frame from a state, its minimum,
//! and the pad-frame kinematics (a, b, ȧ, ḃ) the tabulated model is built on.

use super::{FilmState, PadFilm};

/// A pad's film shape and its rates in the pad frame (see [`PadFilm::pad_kinematics`]).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct PadKinematics {
    pub a: f64,
    pub b: f64,
    pub a_dot: f64,
    pub b_dot: f64,
}

/// The film thickness h̄ = h / Cp = 1 − a cos φ − b sin φ at a point at angle φ from the pivot
/// (given as cos φ, sin φ) for the pad-frame shape (a, b) of [`PadFilm::pad_kinematics`]: the one
/// place the film's shape is written.
#[inline]
pub(crate) fn thickness(a: f64, b: f64, cos_phi: f64, sin_phi: f64) -> f64 {
    1.0 - a * cos_phi - b * sin_phi
}

/// Its rate ∂h̄/∂t = −ȧ cos φ − ḃ sin φ.
#[inline]
pub(crate) fn thickness_rate(a_dot: f64, b_dot: f64, cos_phi: f64, sin_phi: f64) -> f64 {
    -a_dot * cos_phi - b_dot * sin_phi
}

impl PadFilm {
    /// Film-thickness coefficients h̄(φ) = c0 − a cos φ − b sin φ of a state.
    fn film_shape(&self, s: &FilmState) -> (f64, f64, f64) {
        let (sp, cpv) = self.grid.pivot_sin_cos;
        let e_r = s.x * cpv + s.y * sp;
        let e_t = -s.x * sp + s.y * cpv;
        let a = self.grid.pad.preload + (e_r - s.pivot) / self.grid.cp;
        let b = (e_t + self.grid.rpiv * s.tilt) / self.grid.cp;
        (1.0, a, b)
    }

    /// The pad-frame shape and rates of a state: h̄(φ) = 1 − a cos φ − b sin φ and its rates ȧ, ḃ
    /// [1/s]. With the Couette term's discrete factor κ ([`couette_sinc`](Self::couette_sinc)) the
    /// right-hand side of the discrete Reynolds equation is
    /// `−6 (s₁ sin φ − s₂ cos φ)`, `s₁ = Ω κ a − 2 ḃ`, `s₂ = Ω κ b + 2 ȧ`: the pressure depends on
    /// (a, b) through the operator and on (s₁, s₂) through the load alone, linearly up to the
    /// cavitated set (the tabulated model rests on this).
    pub(crate) fn pad_kinematics(&self, s: &FilmState) -> PadKinematics {
        let (sp, cpv) = self.grid.pivot_sin_cos;
        let (_, a, b) = self.film_shape(s);
        let v_r = s.vx * cpv + s.vy * sp;
        let v_t = -s.vx * sp + s.vy * cpv;
        PadKinematics {
            a,
            b,
            a_dot: (v_r - s.pivot_rate) / self.grid.cp,
            b_dot: (v_t + self.grid.rpiv * s.tilt_rate) / self.grid.cp,
        }
    }

    /// A state (journal only, pad at zero tilt and deflection) with the given pad-frame kinematics.
    pub(crate) fn state_of_kinematics(&self, k: &PadKinematics) -> FilmState {
        let (sp, cpv) = self.grid.pivot_sin_cos;
        let (e_r, e_t) = ((k.a - self.grid.pad.preload) * self.grid.cp, k.b * self.grid.cp);
        let (v_r, v_t) = (k.a_dot * self.grid.cp, k.b_dot * self.grid.cp);
        FilmState {
            x: e_r * cpv - e_t * sp,
            y: e_r * sp + e_t * cpv,
            vx: v_r * cpv - v_t * sp,
            vy: v_r * sp + v_t * cpv,
            ..Default::default()
        }
    }

    /// κ = sin(Δθ/2) / (Δθ/2): the Couette term's face difference of cos φ and sin φ over the node
    /// value of their derivative.
    pub(crate) fn couette_sinc(&self) -> f64 {
        let h = 0.5 * self.grid.dtheta;
        h.sin() / h
    }

    /// Minimum film thickness [m] over the pad for a state, without solving anything.
    pub fn min_film(&self, s: &FilmState) -> f64 {
        let (c0, a, b) = self.film_shape(s);
        let (pl, pt) = (self.grid.pad.phi_leading(), self.grid.pad.phi_trailing());
        let h = |phi: f64| c0 - a * phi.cos() - b * phi.sin();
        if !self.properties.deform_face.is_empty() {
            // A deformed film: its thickness at the faces and nodes (the edges take the end faces'
            // deformation), where the solver sees it.
            let (pp, cpv) = (self.grid.pad.pivot_angle, self.grid.cp);
            let nf = self.properties.deform_face.len();
            let mut hmin = h(pl) + self.properties.deform_face[0];
            hmin = hmin.min(h(pt) + self.properties.deform_face[nf - 1]);
            let lead = self.grid.pad.leading_edge();
            for (f, d) in self.properties.deform_face.iter().enumerate() {
                hmin = hmin.min(h(lead + (f as f64 + 0.5) * self.grid.dtheta - pp) + d);
            }
            for (i, d) in self.properties.deform_node.iter().enumerate() {
                hmin = hmin.min(h(lead + (i as f64 + 1.0) * self.grid.dtheta - pp) + d);
            }
            return hmin * cpv;
        }
        let mut hmin = h(pl).min(h(pt));
        let star = b.atan2(a);
        for cand in [star - 2.0 * std::f64::consts::PI, star, star + 2.0 * std::f64::consts::PI] {
            if cand > pl && cand < pt {
                hmin = hmin.min(c0 - a.hypot(b));
            }
        }
        hmin * self.grid.cp
    }
}
