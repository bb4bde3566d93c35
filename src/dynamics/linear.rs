//! Linear rotor–bearing analysis at the static equilibrium: eigenvalues (damped natural
//! frequencies and logarithmic decrements) with the synchronous 8-coefficient bearing and with the
//! KC model that keeps the pad DOFs, the API 617 level-I threshold of the destabilising
//! cross-coupled stiffness Q, and frequency responses.
//!
//! All of them come from the same assembly as the time domain ([`super::system`]): the state
//! matrix is the Jacobian of the linear model's right-hand side at its equilibrium, with the
//! rotor angle (a forcing phase, not a degree of freedom) left out. Massless pad DOFs are
//! first-order rows there: their rates follow from their constraints.

use nalgebra::{Complex, DMatrix, DVector};

use super::bearing::speed_table::SpeedTable;
use super::bearing::{ModelKind, linearised::LinearBearing};
use super::layout::{ANGLE, Massless, StateLayout};
use super::rotor::{RotorModel, RotorSpec, StationName};
use super::system::System;
use super::{Inputs, SpeedProfile};
use crate::equilibrium::Equilibrium;
use crate::error::SolveError;
use crate::model::BearingModel;

/// One eigenvalue of the linear system and its shape at the rotor stations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mode {
    pub eigenvalue: Complex<f64>,
    /// Damped natural frequency [rad/s] (0 for a real eigenvalue).
    pub frequency: f64,
    /// Logarithmic decrement (negative = unstable; infinite for a real eigenvalue).
    pub log_decrement: f64,
    /// Complex amplitudes (x, y) of the journal in the eigenvector (normalised to the largest
    /// rotor amplitude 1).
    pub journal: [Complex<f64>; 2],
    /// The same for the disk of a Jeffcott rotor.
    pub disk: Option<[Complex<f64>; 2]>,
    /// The rotor station that moves most (the first of equal ones), and its amplitudes.
    pub station: StationName,
    pub shape: [Complex<f64>; 2],
}

/// The orbit of one station in a mode: `x + i y = F e^{iωt} + B e^{−iωt}`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Orbit {
    /// Forward (with the rotation) and backward circle radii |F|, |B|.
    pub forward: f64,
    pub backward: f64,
    /// Angle of the major axis from +X in the direction of rotation [rad], in (−π/2, π/2].
    pub major_axis_angle: f64,
}

impl Orbit {
    /// The orbit of complex amplitudes (X, Y) (Y is 90° ahead of X in the direction of rotation).
    pub fn of(xy: [Complex<f64>; 2]) -> Self {
        let i = Complex::new(0.0, 1.0);
        let f = (xy[0] + i * xy[1]) * 0.5;
        let b = (xy[0].conj() + i * xy[1].conj()) * 0.5;
        let mut angle = 0.5 * (f.arg() + b.arg());
        while angle > std::f64::consts::FRAC_PI_2 {
            angle -= std::f64::consts::PI;
        }
        while angle <= -std::f64::consts::FRAC_PI_2 {
            angle += std::f64::consts::PI;
        }
        Orbit { forward: f.norm(), backward: b.norm(), major_axis_angle: angle }
    }

    /// True when the orbit turns with the rotation.
    pub fn is_forward(&self) -> bool {
        self.forward >= self.backward
    }

    /// Minor over major semi-axis: 0 for a straight line, 1 for a circle.
    pub fn roundness(&self) -> f64 {
        let major = self.forward + self.backward;
        if major > 0.0 { (self.forward - self.backward).abs() / major } else { 0.0 }
    }
}

impl Mode {
    /// The station with the largest amplitude (the disk of a Jeffcott rotor when it moves more
    /// than the journal) and its orbit.
    pub fn dominant_orbit(&self) -> (StationName, Orbit) {
        (self.station, Orbit::of(self.shape))
    }

    /// The labels a rotordynamicist reads a mode by, from its dominant orbit: the station that
    /// moves most, the whirl and the direction of the major axis (what `tiltpad modes` prints).
    pub fn labels(&self) -> ModeLabels {
        let (station, orbit) = self.dominant_orbit();
        let angle = orbit.major_axis_angle.to_degrees();
        // Within 30° of an axis it is that axis; a nearly round orbit has no direction.
        let direction = if orbit.roundness() > 0.6 {
            "xy"
        } else if angle.abs() <= 30.0 {
            "x"
        } else if angle.abs() >= 60.0 {
            "y"
        } else {
            "xy"
        };
        let whirl = if orbit.roundness() < 0.01 {
            "none"
        } else if orbit.is_forward() {
            "forward"
        } else {
            "backward"
        };
        ModeLabels { station, whirl, direction, orbit }
    }
}

/// A mode's labels (see [`Mode::labels`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModeLabels {
    /// `journal`, `disk` or a node (its `Display` is what `tiltpad modes` prints).
    pub station: StationName,
    /// `forward` (with the rotation), `backward`, or `none` (a straight-line orbit).
    pub whirl: &'static str,
    /// `x`, `y`, or `xy` (the major axis between them, or a nearly round orbit).
    pub direction: &'static str,
    /// The dominant station's orbit.
    pub orbit: Orbit,
}

/// The linear model (KC, or synchronous for any other kind) at the equilibrium, as a system.
fn linear_system(model: &BearingModel, eq: &Equilibrium, rotor: Box<dyn RotorModel>, kind: ModelKind) -> System {
    let kind = if kind == ModelKind::Kc { ModelKind::Kc } else { ModelKind::Synchronous };
    let table = SpeedTable::new(BearingModel::new(model.bearing.clone()), eq);
    let layout = StateLayout::new(&model.bearing, rotor.states().len(), kind == ModelKind::Kc, Massless::Condensed);
    System::new(layout, rotor, Box::new(LinearBearing::new(kind, table)), false, 0.0)
}

/// The rotor model of `rotor` with the cross-coupled stiffness `q`.
fn with_q(rotor: &dyn RotorSpec, q: f64) -> Box<dyn RotorModel> {
    let mut m = rotor.model();
    m.set_cross_coupling(q);
    m
}

/// The state matrix at the equilibrium without the rotor angle, and the layout it follows.
fn state_matrix(sys: &mut System, eq: &Equilibrium) -> DMatrix<f64> {
    let n = sys.len();
    let mut y = vec![0.0; n];
    let l = &sys.layout;
    y[l.journal] = eq.x;
    y[l.journal + 1] = eq.y;
    let rest = sys.rotor.rest_states([eq.x, eq.y]);
    y[l.rotor..l.rotor + l.rotor_len].copy_from_slice(&rest);
    for (s, p) in l.pads.iter().zip(&eq.pads) {
        if let Some(i) = s.tilt {
            y[i] = p.tilt;
        }
        if let Some(i) = s.pivot {
            y[i] = p.pivot;
        }
    }
    reduced_jacobian(sys, eq.omega, &y)
}

/// The Jacobian of a linear system at the state `y` (its equilibrium) at speed `omega`, without
/// the rotor angle and the pad DOFs that nothing couples to.
pub(crate) fn reduced_jacobian(sys: &mut System, omega: f64, y: &[f64]) -> DMatrix<f64> {
    let inputs =
        Inputs { speed: SpeedProfile::Constant(omega), static_load: [0.0; 2], external: [0.0; 2], harmonics: vec![] };
    let n = sys.len();
    let rates = vec![Default::default(); sys.all_pads()];
    let mut jac = DMatrix::zeros(n, n);
    let mut out = DMatrix::zeros(sys.outputs_len(), n);
    sys.jacobian(&inputs, 0.0, y, &rates, &mut jac, &mut out).expect("the linear models evaluate at any state");
    // The rotor angle is a forcing phase, and an unloaded pad's tilt (pivot) is decoupled from
    // everything (its film carries nothing): neither is a mode.
    let keep: Vec<usize> = (0..n)
        .filter(|&i| {
            i != ANGLE && (i < sys.layout.pad_block() || (0..n).any(|k| jac[(i, k)] != 0.0 || jac[(k, i)] != 0.0))
        })
        .collect();
    DMatrix::from_fn(keep.len(), keep.len(), |a, b| jac[(keep[a], keep[b])])
}

/// The modes of a reduced Jacobian `a` of `sys` ([`reduced_jacobian`]), shapes at the rotor's
/// stations.
pub(crate) fn system_modes(sys: &System, a: &DMatrix<f64>) -> Vec<Mode> {
    // Indices of the rotor displacements after dropping the angle.
    let (jx, rx) = (sys.layout.journal - 1, sys.layout.rotor - 1);
    let stations = sys.rotor.stations();
    // A station's x, y in the state matrix (index space: 1, 2 the journal's, 5.. the rotor's).
    let index = |i: usize| if i < 5 { jx + i - 1 } else { rx + i - 5 };
    let disk = stations.iter().find(|s| s.name == StationName::Disk).map(|s| [index(s.xy[0]), index(s.xy[1])]);
    let at: Vec<(StationName, [usize; 2])> = stations.iter().map(|s| (s.name, s.xy.map(index))).collect();
    modes_of(a, &at, [jx, jx + 1], disk)
}

/// Eigenvalues of rotor + bearing (synchronous or KC model) with cross-coupling `q` [N/m],
/// oscillatory modes first in order of frequency, then real ones.
pub fn modes(model: &BearingModel, eq: &Equilibrium, rotor: &dyn RotorSpec, kind: ModelKind, q: f64) -> Vec<Mode> {
    let mut sys = linear_system(model, eq, with_q(rotor, q), kind);
    let a = state_matrix(&mut sys, eq);
    system_modes(&sys, &a)
}

/// The modes of the state matrix `a`, with the shapes at `stations` (their x, y rows in `a`),
/// `journal` and `disk` among them: oscillatory modes first in order of frequency, then real
/// ones.
pub(crate) fn modes_of(
    a: &DMatrix<f64>,
    stations: &[(StationName, [usize; 2])],
    journal: [usize; 2],
    disk: Option<[usize; 2]>,
) -> Vec<Mode> {
    let mut out: Vec<Mode> = a
        .complex_eigenvalues()
        .iter()
        .filter(|l| l.im >= 0.0)
        .map(|&l| {
            let frequency = l.im;
            let log_decrement = if frequency > 1e-9 * l.norm() {
                -2.0 * std::f64::consts::PI * l.re / frequency
            } else {
                f64::INFINITY
            };
            let v = eigenvector(a, l);
            let pivot = stations
                .iter()
                .flat_map(|s| s.1.map(|i| v[i]))
                .max_by(|a, b| a.norm().total_cmp(&b.norm()))
                .filter(|p| p.norm() > 0.0)
                .unwrap_or(Complex::new(1.0, 0.0));
            let at = |i: usize| v[i] / pivot;
            let shapes: Vec<[Complex<f64>; 2]> = stations.iter().map(|s| s.1.map(at)).collect();
            let size = |v: &[Complex<f64>; 2]| v[0].norm().hypot(v[1].norm());
            let mut dominant = 0;
            for (k, shape) in shapes.iter().enumerate() {
                if size(shape) > size(&shapes[dominant]) {
                    dominant = k;
                }
            }
            Mode {
                eigenvalue: l,
                frequency: if log_decrement.is_finite() { frequency } else { 0.0 },
                log_decrement,
                journal: journal.map(at),
                disk: disk.map(|d| d.map(at)),
                station: stations[dominant].0,
                shape: shapes[dominant],
            }
        })
        .collect();
    out.sort_by(|a, b| {
        let key = |m: &Mode| if m.frequency > 0.0 { m.frequency } else { f64::INFINITY };
        key(a).total_cmp(&key(b)).then(a.eigenvalue.re.total_cmp(&b.eigenvalue.re))
    });
    out
}

/// An eigenvector of `a` for the eigenvalue `l`, by inverse iteration with a shift just off `l`.
fn eigenvector(a: &DMatrix<f64>, l: Complex<f64>) -> DVector<Complex<f64>> {
    let n = a.nrows();
    let shift = l + Complex::new(1e-10, 1e-10) * l.norm().max(1.0);
    let m = DMatrix::from_fn(n, n, |i, j| {
        Complex::new(a[(i, j)], 0.0) - if i == j { shift } else { Complex::new(0.0, 0.0) }
    });
    let lu = m.lu();
    let mut v = DVector::from_fn(n, |i, _| Complex::new(1.0 + 0.1 * i as f64, 0.3));
    for _ in 0..3 {
        match lu.solve(&v) {
            Some(w) => {
                let norm = w.norm();
                if !(norm > 0.0 && norm.is_finite()) {
                    break;
                }
                v = w / Complex::new(norm, 0.0);
            }
            None => break,
        }
    }
    v
}

/// Largest real part over all eigenvalues.
fn growth(model: &BearingModel, eq: &Equilibrium, rotor: &dyn RotorSpec, kind: ModelKind, q: f64) -> f64 {
    let mut sys = linear_system(model, eq, with_q(rotor, q), kind);
    let a = state_matrix(&mut sys, eq);
    a.complex_eigenvalues().iter().map(|l| l.re).fold(f64::NEG_INFINITY, f64::max)
}

/// The cross-coupled stiffness Q [N/m] at which the system first becomes unstable (API 617
/// level I), by bracketing and bisection to 1e-6 relative; `None` if stable up to 1e12 N/m.
pub fn threshold(model: &BearingModel, eq: &Equilibrium, rotor: &dyn RotorSpec, kind: ModelKind) -> Option<f64> {
    if growth(model, eq, rotor, kind, 0.0) >= 0.0 {
        return Some(0.0);
    }
    let mut hi = 1e5;
    while growth(model, eq, rotor, kind, hi) < 0.0 {
        hi *= 2.0;
        if hi > 1e12 {
            return None;
        }
    }
    let mut lo = 0.0;
    while hi - lo > 1e-6 * hi {
        let mid = 0.5 * (lo + hi);
        if growth(model, eq, rotor, kind, mid) < 0.0 { lo = mid } else { hi = mid }
    }
    Some(0.5 * (lo + hi))
}

/// Steady harmonic response of the journal [m] (complex amplitudes of x, y) to a journal force
/// `force` [N] (complex amplitudes) at frequency ω, with the linear model `kind`.
pub fn frequency_response(
    model: &BearingModel,
    eq: &Equilibrium,
    rotor: &dyn RotorSpec,
    kind: ModelKind,
    omega: f64,
    force: [Complex<f64>; 2],
) -> Result<[Complex<f64>; 2], SolveError> {
    let zero = Complex::new(0.0, 0.0);
    Ok(harmonic_response(model, eq, rotor, kind, omega, force, [zero; 2])?.0)
}

/// Steady harmonic response at frequency ω of the journal and, for a rotor with a station of its
/// own (the Jeffcott disk), of that station [m] (complex amplitudes of x, y: `x(t) = Re(X e^{iωt})`)
/// to the forces `journal_force` on the journal and `station_force` on the rotor's station [N],
/// with the linear model `kind` at the equilibrium `eq`. A rigid rotor has no station: its
/// `station_force` acts on the journal.
pub fn harmonic_response(
    model: &BearingModel,
    eq: &Equilibrium,
    rotor: &dyn RotorSpec,
    kind: ModelKind,
    omega: f64,
    journal_force: [Complex<f64>; 2],
    station_force: [Complex<f64>; 2],
) -> Result<([Complex<f64>; 2], Option<[Complex<f64>; 2]>), SolveError> {
    let mut sys = linear_system(model, eq, rotor.model(), kind);
    let a = state_matrix(&mut sys, eq);
    let n = a.nrows();
    let z = DMatrix::from_fn(n, n, |i, j| {
        Complex::new(-a[(i, j)], 0.0) + if i == j { Complex::new(0.0, omega) } else { Complex::new(0.0, 0.0) }
    });
    let (jx, rx) = (sys.layout.journal - 1, sys.layout.rotor - 1);
    let index = |i: usize| {
        if i == 0 {
            unreachable!("no force on the angle")
        } else if i < 5 {
            jx + i - 1
        } else {
            rx + i - 5
        }
    };
    let mut f = DVector::zeros(n);
    let r = &sys.rotor;
    let forcing = r.forcing_station();
    for axis in 0..2 {
        for g in r.station_force_gains(forcing, axis) {
            f[index(g.row)] += station_force[axis] / g.inertia;
        }
        for g in r.force_gains(axis) {
            f[index(g.row)] += journal_force[axis] / g.inertia;
        }
    }
    let station = (forcing != 0).then(|| r.stations()[forcing].xy.map(index));
    // Singular only where iω is an eigenvalue: an undamped mode exactly at the forcing.
    let x = z.lu().solve(&f).ok_or_else(|| SolveError::NoConvergence {
        what: format!("the frequency response at {omega} rad/s (the forcing meets an undamped mode)"),
        iterations: 0,
        residual: f64::NAN,
    })?;
    Ok(([x[jx], x[jx + 1]], station.map(|r| r.map(|i| x[i]))))
}
