//! Laminar and turbulent film flow factors.
//!
//! The Reynolds equation is written with flow factors normalised so that laminar flow gives
//! `g_s = g_z = 1` (the 1/12 of the laminar Poiseuille flow is absorbed into the equation).
//! Turbulence uses the Ng–Pan–Elrod bulk-flow fit (as linearised by Elrod and Ng), at the local
//! film Reynolds number `Re_h = ρ Ω R h / μ`:
//! `k_s = 12 + 0.0136 Re_h^0.90`, `k_z = 12 + 0.0043 Re_h^0.96`, `g = 12 / k`, and the Couette
//! shear factor `c_f = 1 + 0.0012 Re_h^0.94` of the wall shear `τ = c_f μ U / h + h/2 ∂p/∂x`
//! (for friction and dissipation; the Couette flow keeps its laminar form `U h / 2`). The three
//! fits are implemented together in public bearing codes (the Couette factor's original source,
//! usually given as Ng & Pan 1965 or Constantinescu, could not be read here).
//!
//! **Transition: an intermittency from the nominal Reynolds number.** Turbulence sets in through
//! an instability of the whole film, Taylor's vortices between the rotating journal and its
//! bearing, whose onset is a property of the gap, `Re = ρ Ω R C / μ > 41.2 √(R/C)` (Taylor 1923,
//! the criterion DIN 31652 and ISO 7902 use), not of each point of the film. So the laminar and
//! Ng–Pan–Elrod parts are blended with one intermittency γ per pad, from the pad's nominal
//! Reynolds number `ρ Ω R Cp / μ` (μ the mean of the pad's viscosity along its arc with the
//! thermal model):
//! `k = 12 + γ · 0.0136 Re_h^0.90`, and likewise k_z and c_f, at the local Re_h. γ rises from 0
//! at the onset `Re_t` to 1 at `Re_u` as a C¹ smoothstep in ln Re. Defaults: the onset is
//! Taylor's `Re_t = 41.2 √(R/Cp)` and full turbulence is reached at `Re_u = 1.6 Re_t`, the ratio
//! of Harnoy's observation (Bearing Design in Machinery, 2003, §5.5: "turbulence starts to develop
//! at about Re = 1000; near Re = 1600 full turbulent behavior is maintained").
//!
//! An intermittency of the local Reynolds number instead (each node by its own Re_h, or a pad by
//! its largest, as ROSS does) makes the thick part of a loaded pad turbulent and its thin part
//! laminar, and puts the blend's steep slope dγ/dh into the film stiffness: on the five-pad
//! example at 16 000 rpm the synchronous Kxx then swings from 254 to 505 MN/m as Re_t moves by
//! ±30 %. With γ independent of the film shape the factors vary with h only through Re_h's own
//! powers, the limits stay exact (γ = 0: laminar; γ = 1: Ng–Pan–Elrod), and the coefficients
//! move continuously with Re_t.

/// Which flow model the film uses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FlowModel {
    /// Laminar everywhere, `g = 1`.
    Laminar,
    /// Ng–Pan–Elrod turbulence, blended in between the onset and the fully turbulent nominal
    /// Reynolds numbers by a per-pad intermittency.
    Turbulent {
        /// ρ R / μ [s/m²]: multiplied by Ω h it gives the local Reynolds number.
        re_per_omega_h: f64,
        /// Onset of turbulence: laminar below.
        transition: f64,
        /// Fully turbulent (Ng–Pan–Elrod) above.
        turbulent: f64,
    },
}

/// Ratio of the fully turbulent to the onset Reynolds number (Harnoy's 1600 / 1000).
pub const TURBULENT_OVER_ONSET: f64 = 1.6;

/// Flow factors at a point, their derivatives with respect to the dimensional film thickness
/// (γ held) and with respect to the pad's intermittency γ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlowFactors {
    pub gs: f64,
    pub gz: f64,
    pub dgs_dh: f64,
    pub dgz_dh: f64,
    pub dgs_dgamma: f64,
    pub dgz_dgamma: f64,
}

const LAMINAR: FlowFactors =
    FlowFactors { gs: 1.0, gz: 1.0, dgs_dh: 0.0, dgz_dh: 0.0, dgs_dgamma: 0.0, dgz_dgamma: 0.0 };

/// Turbulent Couette shear factor `c_f = 1 + COUETTE_A Re^COUETTE_B` of the wall shear.
const COUETTE_A: f64 = 0.0012;
const COUETTE_B: f64 = 0.94;

/// A C¹ smoothstep in ln Re from `lo` (0) to `hi` (1), and its derivative with respect to Re.
#[inline]
fn blend(re: f64, lo: f64, hi: f64) -> (f64, f64) {
    if re <= lo {
        return (0.0, 0.0);
    }
    if re >= hi {
        return (1.0, 0.0);
    }
    let span = (hi / lo).ln();
    let t = (re / lo).ln() / span;
    (t * t * (3.0 - 2.0 * t), 6.0 * t * (1.0 - t) / (span * re))
}

impl FlowModel {
    /// The local Reynolds number at film thickness `h` [m] and spin speed `omega` (divided by
    /// the viscosity ratio, where the viscosity varies).
    #[inline]
    pub fn reynolds(&self, h: f64, omega: f64) -> f64 {
        match *self {
            FlowModel::Laminar => 0.0,
            FlowModel::Turbulent { re_per_omega_h, .. } => re_per_omega_h * omega.abs() * h,
        }
    }

    /// The intermittency γ of a pad whose nominal Reynolds number is `re`, and dγ/dRe.
    pub fn intermittency(&self, re: f64) -> (f64, f64) {
        match *self {
            FlowModel::Laminar => (0.0, 0.0),
            FlowModel::Turbulent { transition, turbulent, .. } => blend(re, transition, turbulent),
        }
    }

    /// Flow factors at film thickness `h` [m] and spin speed `omega` [rad/s] in a pad of
    /// intermittency `gamma`.
    #[inline]
    pub fn factors(&self, h: f64, omega: f64, gamma: f64) -> FlowFactors {
        if gamma == 0.0 {
            return LAMINAR;
        }
        let re = self.reynolds(h, omega);
        if !(re > 0.0) {
            return LAMINAR;
        }
        // Re^0.90 and Re^0.96 from one logarithm.
        let ln_re = re.ln();
        let ts = 0.0136 * (0.90 * ln_re).exp();
        let tz = 0.0043 * (0.96 * ln_re).exp();
        let ks = 12.0 + gamma * ts;
        let kz = 12.0 + gamma * tz;
        // d/dh at fixed γ: dRe/dh = Re/h.
        let dks = gamma * 0.90 * ts / h;
        let dkz = gamma * 0.96 * tz / h;
        FlowFactors {
            gs: 12.0 / ks,
            gz: 12.0 / kz,
            dgs_dh: -12.0 / (ks * ks) * dks,
            dgz_dh: -12.0 / (kz * kz) * dkz,
            dgs_dgamma: -12.0 / (ks * ks) * ts,
            dgz_dgamma: -12.0 / (kz * kz) * tz,
        }
    }

    /// The Couette shear factor c_f (1 when laminar) at film thickness `h` [m] and spin speed
    /// `omega` in a pad of intermittency `gamma`.
    pub fn couette_factor(&self, h: f64, omega: f64, gamma: f64) -> f64 {
        if gamma == 0.0 {
            return 1.0;
        }
        let re = self.reynolds(h, omega);
        1.0 + gamma * COUETTE_A * re.max(0.0).powf(COUETTE_B)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model() -> FlowModel {
        FlowModel::Turbulent { re_per_omega_h: 860.0 * 0.0508 / 0.0041, transition: 900.0, turbulent: 1440.0 }
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let (m, omega) = (model(), 1675.0);
        for &gamma in &[0.3, 1.0] {
            for &h in &[80e-6, 112e-6, 140e-6, 200e-6] {
                let f = m.factors(h, omega, gamma);
                let dh = h * 1e-6;
                let (fp, fm) = (m.factors(h + dh, omega, gamma), m.factors(h - dh, omega, gamma));
                let ds = (fp.gs - fm.gs) / (2.0 * dh);
                let dz = (fp.gz - fm.gz) / (2.0 * dh);
                assert!((ds - f.dgs_dh).abs() <= 1e-5 * ds.abs().max(1.0), "h={h}: {ds} vs {}", f.dgs_dh);
                assert!((dz - f.dgz_dh).abs() <= 1e-5 * dz.abs().max(1.0), "h={h}: {dz} vs {}", f.dgz_dh);
                let dg = 1e-6;
                let (gp, gm) = (m.factors(h, omega, gamma + dg), m.factors(h, omega, gamma - dg));
                assert!(((gp.gs - gm.gs) / (2.0 * dg) - f.dgs_dgamma).abs() < 1e-6);
                assert!(((gp.gz - gm.gz) / (2.0 * dg) - f.dgz_dgamma).abs() < 1e-6);
                assert!(f.gs < 1.0 && f.gz < 1.0 && f.gz > f.gs);
            }
        }
        // dγ/dRe of the smoothstep.
        for re in [950.0, 1100.0, 1400.0] {
            let (_, d) = m.intermittency(re);
            let fd = (m.intermittency(re + 1e-3).0 - m.intermittency(re - 1e-3).0) / 2e-3;
            assert!((d - fd).abs() < 1e-7, "{re}: {d} vs {fd}");
        }
    }

    #[test]
    fn laminar_below_the_onset_and_ng_pan_elrod_above_full_turbulence() {
        let m = model();
        assert_eq!(m.intermittency(899.0), (0.0, 0.0));
        assert_eq!(m.factors(1e-4, 1675.0, 0.0), LAMINAR);
        assert_eq!(m.couette_factor(1e-4, 1675.0, 0.0), 1.0);
        assert_eq!(m.intermittency(1500.0), (1.0, 0.0));
        let re = m.reynolds(1e-4, 1675.0);
        let f = m.factors(1e-4, 1675.0, 1.0);
        assert!((f.gs - 12.0 / (12.0 + 0.0136 * re.powf(0.90))).abs() < 1e-14);
        assert!((f.gz - 12.0 / (12.0 + 0.0043 * re.powf(0.96))).abs() < 1e-14);
        assert!((m.couette_factor(1e-4, 1675.0, 1.0) - (1.0 + 0.0012 * re.powf(0.94))).abs() < 1e-12);
        // Continuous at both ends of the band.
        let (a, b) = (m.intermittency(900.0 + 1e-9).0, m.intermittency(1440.0 - 1e-9).0);
        assert!(a < 1e-12 && (1.0 - b) < 1e-12);
    }
}
