//! `NativeBearing`: a validated bearing, its equilibrium and coefficients at any whirl ratios,
//! the modes and thresholds of a rotor on it, and its linear unbalance response: the core's
//! results as `tiltpad coefficients` and `tiltpad modes` compute them.

use nalgebra::Complex;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use tiltpad::config::{BearingConfig, OperatingPoint, load_file};
use tiltpad::dynamics::ModelKind;
use tiltpad::dynamics::linear::{Mode, frequency_response, modes, threshold};
use tiltpad::equilibrium::{Equilibrium, equilibrium};
use tiltpad::geometry::{Bearing, rad_s_to_rpm, rpm_to_rad_s};
use tiltpad::model::BearingModel;
use tiltpad::reduction::BearingCoefficients;

use crate::convert::{self, rows2};
use crate::{compute, guard, input_error, solve_error};

/// The same text as the CLI's JSON `conventions` field.
pub const CONVENTIONS: &str = "SI units; X along the load, Y 90 deg ahead in the direction of rotation; \
K = -dF/dq, B = -dF/dq' of the film force on the journal; dimensionless with the machined pad \
clearance Cp: K Cp/W, B Cp Omega/W, S = mu N L D (R/Cp)^2 / W; frequency_ratio = whirl / spin \
(omega/Omega, 1 = synchronous); pad tilt in rad, absolute (about the pivot, from the pad's \
concentric position), positive closes the trailing-edge film";

#[pyclass(module = "tiltpad._native", frozen)]
pub struct NativeBearing {
    pub cfg: BearingConfig,
    pub bearing: Bearing,
}

/// Equilibrium and coefficients of one operating point, computed without the GIL.
struct Point {
    op: OperatingPoint,
    speed_rpm: f64,
    eq: Equilibrium,
    coefs: Vec<BearingCoefficients>,
}

impl NativeBearing {
    fn operating_point(
        &self,
        speed_rpm: Option<f64>,
        load: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<(f64, OperatingPoint)> {
        let rpm = convert::speed_rpm(&self.cfg, speed_rpm)?;
        let w = convert::load(&self.cfg, load)?;
        Ok((rpm, OperatingPoint::new(rpm, w).map_err(input_error)?))
    }

    fn solve(&self, py: Python<'_>, rpm: f64, op: OperatingPoint, ratios: &[f64]) -> PyResult<Point> {
        for (i, r) in ratios.iter().enumerate() {
            if !(r.is_finite() && *r >= 0.0) {
                return Err(input_error(tiltpad::InputError::new(
                    format!("frequency_ratios[{i}]"),
                    r,
                    "a finite whirl ratio >= 0",
                )));
            }
        }
        let bearing = self.bearing.clone();
        compute(py, move || {
            let mut model = BearingModel::new(bearing);
            let eq = equilibrium(&mut model, &op).map_err(solve_error)?;
            let coefs = eq.coefficients(&model, ratios);
            Ok(Point { op, speed_rpm: rpm, eq, coefs })
        })
    }
}

#[pymethods]
impl NativeBearing {
    /// A bearing from the JSON text of a bearing definition (the file schema).
    #[new]
    fn new(text: &str) -> PyResult<Self> {
        guard(|| {
            let cfg = BearingConfig::from_json(text).map_err(input_error)?;
            let bearing = cfg.validate().map_err(input_error)?;
            Ok(NativeBearing { cfg, bearing })
        })
    }

    /// A bearing from a file; errors name the file (and line and column for JSON syntax).
    #[staticmethod]
    fn from_file(path: std::path::PathBuf) -> PyResult<Self> {
        guard(|| {
            let (cfg, bearing) = load_file(&path).map_err(|e| {
                // Keep the file's line and column: they point into a file the user has.
                let text = e.to_string();
                let err = input_error(e);
                Python::attach(|py| {
                    let _ = err.value(py).setattr("args", (text,));
                });
                err
            })?;
            Ok(NativeBearing { cfg, bearing })
        })
    }

    /// The plausibility warnings of the geometry and lubricant (the CLI's: millimetres taken for
    /// metres, a viscosity in cP, an arc in radians, ...), as messages.
    fn warnings(&self) -> Vec<String> {
        tiltpad::plausibility::check(&self.bearing, None)
    }

    #[getter]
    fn name(&self) -> String {
        self.bearing.name.clone()
    }
    /// Machined pad clearance Cp [m].
    #[getter]
    fn clearance(&self) -> f64 {
        self.bearing.clearance
    }
    #[getter]
    fn radius(&self) -> f64 {
        self.bearing.radius
    }
    #[getter]
    fn length(&self) -> f64 {
        self.bearing.length
    }
    #[getter]
    fn pad_count(&self) -> usize {
        self.bearing.pads.len()
    }
    /// The file's operating point (speed_rpm, [Wx, Wy]) or None.
    #[getter]
    fn operating(&self) -> Option<(f64, [f64; 2])> {
        self.cfg.operating.as_ref().map(|op| (op.speed_rpm, op.load.components()))
    }
    #[getter]
    fn has_rotor(&self) -> bool {
        self.cfg.rotor.is_some()
    }

    /// Equilibrium and coefficients at `ratios` (exactly those, in that order) as a dict of
    /// plain values; `tiltpad.Bearing.coefficients` makes the numpy arrays.
    #[pyo3(signature = (ratios, speed_rpm=None, load=None))]
    fn point<'py>(
        &self,
        py: Python<'py>,
        ratios: Vec<f64>,
        speed_rpm: Option<f64>,
        load: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let (rpm, op) = self.operating_point(speed_rpm, load)?;
        let p = self.solve(py, rpm, op, &ratios)?;
        self.point_dict(py, &p)
    }

    /// The core alone, for the overhead benchmark: seconds per equilibrium + coefficients at
    /// `ratios`, the median of `repeats` calls made inside Rust (no Python in the loop).
    #[pyo3(signature = (ratios, repeats, speed_rpm=None, load=None))]
    fn time_core(
        &self,
        py: Python<'_>,
        ratios: Vec<f64>,
        repeats: usize,
        speed_rpm: Option<f64>,
        load: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<f64> {
        let (_, op) = self.operating_point(speed_rpm, load)?;
        let bearing = self.bearing.clone();
        compute(py, move || {
            let mut times = Vec::with_capacity(repeats.max(1));
            for _ in 0..repeats.max(1) {
                let t = std::time::Instant::now();
                let mut model = BearingModel::new(bearing.clone());
                let eq = equilibrium(&mut model, &op).map_err(solve_error)?;
                std::hint::black_box(eq.coefficients(&model, &ratios));
                times.push(t.elapsed().as_secs_f64());
            }
            times.sort_by(f64::total_cmp);
            Ok(times[times.len() / 2])
        })
    }

    /// Damped modes, log decrements and the threshold cross-coupling of the rotor on this
    /// bearing, for the synchronous and the KC models (as `tiltpad modes --format json`).
    #[pyo3(signature = (speed_rpm=None, load=None, rotor=None, mass=None, cross_coupling=None))]
    fn modes<'py>(
        &self,
        py: Python<'py>,
        speed_rpm: Option<f64>,
        load: Option<&Bound<'py, PyAny>>,
        rotor: Option<&str>,
        mass: Option<f64>,
        cross_coupling: Option<f64>,
    ) -> PyResult<Bound<'py, PyList>> {
        let (_, op) = self.operating_point(speed_rpm, load)?;
        let rotor = convert::rotor(&self.cfg, rotor, mass, None, cross_coupling)?;
        let bearing = self.bearing.clone();
        let results = compute(py, move || {
            let mut model = BearingModel::new(bearing);
            let eq = equilibrium(&mut model, &op).map_err(solve_error)?;
            Ok([ModelKind::Synchronous, ModelKind::Kc]
                .iter()
                .map(|&kind| {
                    let name = kind.name();
                    let all = modes(&model, &eq, &rotor, kind, rotor.cross_coupling);
                    (name, all, threshold(&model, &eq, &rotor, kind))
                })
                .collect::<Vec<_>>())
        })?;
        let out = PyList::empty(py);
        for (name, all, q) in results {
            let d = PyDict::new(py);
            d.set_item("model", name)?;
            let list = PyList::empty(py);
            for m in all.iter().filter(|m| m.frequency > 0.0) {
                list.append(mode_dict(py, m)?)?;
            }
            d.set_item("modes", list)?;
            d.set_item("overdamped", all.iter().filter(|m| m.frequency == 0.0).count())?;
            d.set_item("threshold_cross_coupling", q)?;
            out.append(d)?;
        }
        Ok(out)
    }

    /// The plausibility warning of an unbalance of `unbalance` kg m on the rotor
    /// `unbalance_response` takes (the file's, or `rotor` / `mass`) up to the fastest of
    /// `speeds_rpm`: a mass in kg given for kg m (`tiltpad::plausibility::unbalance`).
    #[pyo3(signature = (speeds_rpm, unbalance, rotor=None, mass=None))]
    fn unbalance_warnings(
        &self,
        speeds_rpm: Vec<f64>,
        unbalance: f64,
        rotor: Option<&str>,
        mass: Option<f64>,
    ) -> PyResult<Vec<String>> {
        let rotor = convert::rotor(&self.cfg, rotor, mass, Some(unbalance), None)?;
        let top = speeds_rpm.iter().copied().filter(|s| s.is_finite()).fold(0.0, f64::max);
        Ok(tiltpad::plausibility::rotor("unbalance", &rotor, rpm_to_rad_s(top)).into_iter().collect())
    }

    /// Steady synchronous unbalance response of the journal of a rigid rotor at each speed:
    /// complex amplitudes (x, y) [m] for the unbalance force m e Ω² along +X at φ = 0, with the
    /// linear model `model` at each speed's own equilibrium. Returns (re_x, im_x, re_y, im_y) per
    /// speed.
    #[pyo3(signature = (speeds_rpm, unbalance, model="kc", load=None, rotor=None, mass=None))]
    fn unbalance_response<'py>(
        &self,
        py: Python<'py>,
        speeds_rpm: Vec<f64>,
        unbalance: f64,
        model: &str,
        load: Option<&Bound<'py, PyAny>>,
        rotor: Option<&str>,
        mass: Option<f64>,
    ) -> PyResult<Vec<[f64; 4]>> {
        let kind = convert::model_kind(model)?;
        if kind == ModelKind::Nonlinear {
            return Err(input_error(tiltpad::InputError::new("model", "\"nonlinear\"", "\"kc\" or \"synchronous\"")));
        }
        if !(unbalance.is_finite() && unbalance >= 0.0) {
            return Err(input_error(tiltpad::InputError::new("unbalance", unbalance, "a finite unbalance >= 0 kg m")));
        }
        let w = convert::load(&self.cfg, load)?;
        let rotor = convert::rotor(&self.cfg, rotor, mass, None, None)?;
        if rotor.has_disk() {
            return Err(input_error(tiltpad::InputError::new(
                "rotor",
                "jeffcott",
                "a rigid rotor (the response is the journal's to a journal force)",
            )));
        }
        let ops = speeds_rpm
            .iter()
            .map(|&r| {
                OperatingPoint::new(r, w)
                    .map_err(|_| input_error(tiltpad::InputError::new("speeds_rpm", r, "finite speeds > 0 rpm")))
            })
            .collect::<PyResult<Vec<_>>>()?;
        let bearing = self.bearing.clone();
        compute(py, move || {
            let mut model = BearingModel::new(bearing);
            ops.iter()
                .map(|op| {
                    let eq = equilibrium(&mut model, op).map_err(solve_error)?;
                    let f = unbalance * op.omega * op.omega;
                    let x = frequency_response(
                        &model,
                        &eq,
                        &rotor,
                        kind,
                        op.omega,
                        // F = m e Ω² (cos Ωt, sin Ωt) = Re[(1, −i) m e Ω² e^{iΩt}].
                        [Complex::new(f, 0.0), Complex::new(0.0, -f)],
                    )
                    .map_err(solve_error)?;
                    Ok([x[0].re, x[0].im, x[1].re, x[1].im])
                })
                .collect()
        })
    }
}

fn mode_dict<'py>(py: Python<'py>, m: &Mode) -> PyResult<Bound<'py, PyDict>> {
    // The labels `tiltpad modes` prints, from the core.
    let l = m.labels();
    let d = PyDict::new(py);
    d.set_item("frequency_hz", m.frequency / (2.0 * std::f64::consts::PI))?;
    d.set_item("frequency_rpm", rad_s_to_rpm(m.frequency))?;
    d.set_item("log_decrement", m.log_decrement)?;
    d.set_item("eigenvalue", [m.eigenvalue.re, m.eigenvalue.im])?;
    d.set_item("station", l.station.to_string())?;
    d.set_item("whirl", l.whirl)?;
    d.set_item("major_axis_deg", l.orbit.major_axis_angle.to_degrees())?;
    d.set_item("roundness", l.orbit.roundness())?;
    d.set_item("direction", l.direction)?;
    Ok(d)
}

impl NativeBearing {
    fn point_dict<'py>(&self, py: Python<'py>, p: &Point) -> PyResult<Bound<'py, PyDict>> {
        let b = &self.bearing;
        let (op, eq) = (&p.op, &p.eq);
        let w = op.load_magnitude();
        let out_warnings = tiltpad::plausibility::check(b, Some(eq));
        let operating = PyDict::new(py);
        operating.set_item("speed_rpm", p.speed_rpm)?;
        operating.set_item("load", op.load)?;
        operating.set_item("sommerfeld", (w > 0.0).then(|| b.sommerfeld(op.omega, w)))?;
        operating.set_item("reynolds_number", b.reynolds_number(op.omega))?;

        let e = PyDict::new(py);
        e.set_item("x", eq.x)?;
        e.set_item("y", eq.y)?;
        e.set_item("eccentricity_ratio", eq.eccentricity_ratio(b.clearance))?;
        e.set_item("attitude_angle_deg", eq.attitude_angle().to_degrees())?;
        e.set_item("iterations", eq.iterations)?;
        e.set_item("thermal_iterations", (eq.thermal_iterations > 0).then_some(eq.thermal_iterations))?;
        // As the CLI JSON: the journal's temperature (heat conduction only), the fresh-oil flow and
        // the drain temperature (thermal only).
        if let Some(tj) = eq.pads.first().and_then(|p| p.thermal).and_then(|t| t.journal) {
            e.set_item("journal_temperature", tj)?;
        }
        if let Some(oil) = b.thermal.as_ref().and_then(|t| tiltpad::thermal::oil_balance(eq, t)) {
            e.set_item("fresh_oil_flow", oil.fresh_flow)?;
            e.set_item("drain_temperature", oil.drain_temperature)?;
        }
        // As the CLI JSON: the journal's and shell's thermal growth (`thermal.pad_deformation`).
        if let Some(df) = eq.pads.first().and_then(|p| p.thermal).and_then(|t| t.deformation) {
            e.set_item("journal_growth", df.journal_growth)?;
            e.set_item("shell_growth", df.shell_growth)?;
        }
        e.set_item("power_loss", eq.power_loss())?;
        let f = eq.flow();
        let flow = PyDict::new(py);
        flow.set_item("inlet", f.inlet)?;
        flow.set_item("side", f.side)?;
        flow.set_item("outlet", f.outlet)?;
        e.set_item("flow", flow)?;
        let pads = PyList::empty(py);
        for (pe, g) in eq.pads.iter().zip(&b.pads) {
            let d = PyDict::new(py);
            d.set_item("pivot_angle_deg", g.pivot_angle.to_degrees())?;
            d.set_item("tilt", pe.tilt)?;
            d.set_item("pivot_displacement", pe.pivot)?;
            d.set_item("pivot_stiffness", g.pivot.map(|law| law.stiffness(pe.pivot)))?;
            d.set_item("min_film", pe.loads.min_film)?;
            d.set_item("max_pressure", pe.loads.max_pressure)?;
            d.set_item("load", pe.load())?;
            d.set_item("unloaded", pe.unloaded)?;
            d.set_item("power_loss", pe.flow.power_loss)?;
            d.set_item("inlet_flow", pe.flow.inlet)?;
            d.set_item("side_flow", pe.flow.side)?;
            d.set_item("outlet_flow", pe.flow.outlet)?;
            if let Some(t) = pe.thermal {
                d.set_item("inlet_temperature", t.inlet)?;
                d.set_item("max_temperature", t.max)?;
                d.set_item("trailing_edge_temperature", t.trailing_edge)?;
                d.set_item("effective_viscosity", t.effective_viscosity)?;
                if t.journal.is_some() {
                    d.set_item("pad_max_temperature", t.pad_max)?;
                    d.set_item("pad_75_temperature", t.pad_75)?;
                    d.set_item("heat_to_pad", t.heat_to_pad)?;
                    d.set_item("heat_to_journal", t.heat_to_journal)?;
                }
                if let Some(df) = t.deformation {
                    d.set_item("crown", df.crown)?;
                    d.set_item("crown_thermal_bow", df.thermal_bow)?;
                    d.set_item("crown_elastic", df.elastic)?;
                    d.set_item("hot_clearance", df.hot_clearance)?;
                }
            }
            let m4 = |m: &nalgebra::Matrix4<f64>| -> [[f64; 4]; 4] {
                std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)]))
            };
            d.set_item("stiffness", m4(&pe.coefficients.stiffness))?;
            d.set_item("damping", m4(&pe.coefficients.damping))?;
            pads.append(d)?;
        }
        e.set_item("pads", pads)?;

        let c = PyDict::new(py);
        c.set_item("frequency_ratio", p.coefs.iter().map(|c| c.frequency_ratio).collect::<Vec<_>>())?;
        c.set_item("stiffness", p.coefs.iter().map(|c| rows2(&c.stiffness)).collect::<Vec<_>>())?;
        c.set_item("damping", p.coefs.iter().map(|c| rows2(&c.damping)).collect::<Vec<_>>())?;
        if w > 0.0 {
            c.set_item(
                "stiffness_dimensionless",
                p.coefs.iter().map(|c| rows2(&c.stiffness_dimensionless(b.clearance, w))).collect::<Vec<_>>(),
            )?;
            c.set_item(
                "damping_dimensionless",
                p.coefs.iter().map(|c| rows2(&c.damping_dimensionless(b.clearance, w, op.omega))).collect::<Vec<_>>(),
            )?;
        }
        let out = PyDict::new(py);
        out.set_item("bearing", &b.name)?;
        out.set_item("operating", operating)?;
        out.set_item("equilibrium", e)?;
        out.set_item("coefficients", c)?;
        out.set_item("omega", rpm_to_rad_s(p.speed_rpm))?;
        // The CLI's plausibility warnings at this operating point (its JSON `warnings`).
        out.set_item("warnings", out_warnings)?;
        Ok(out)
    }
}
