//! `NativeSimulation`: the core's `Simulation` (rotor on the bearing, or a bearing element whose
//! journal the caller moves), stepped from Python, with its state saved and restored as JSON
//! text (serde with round-trip floats: a restored state continues bit-identically), and the
//! whole `tiltpad simulate` loop run without the GIL.

use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};

use tiltpad::InputError;
use tiltpad::dynamics::{HarmonicForce, Inputs, Settings, SimError, SimState, Simulation, SpeedProfile};
use tiltpad::geometry::rad_s_to_rpm;

use crate::bearing::NativeBearing;
use crate::convert;
use crate::{SimulationStopped, compute, guard, input_error};

#[pyclass(module = "tiltpad._native")]
pub struct NativeSimulation {
    sim: Simulation,
    /// Plausibility warnings of the rotor it was made with (an unbalance in kg, ...).
    warnings: Vec<String>,
}

fn sim_error(e: SimError) -> PyErr {
    match e {
        SimError::Input(i) => input_error(i),
        SimError::Stopped { time, .. } | SimError::WorkLimit { time, .. } | SimError::TimeLimit { time, .. } => {
            let err = SimulationStopped::new_err(e.to_string());
            Python::attach(|py| {
                let _ = err.value(py).setattr("time", time);
            });
            err
        }
    }
}

fn speed(speed_rpm: Option<f64>, profile: Option<Vec<(f64, f64)>>, file: Option<f64>) -> PyResult<SpeedProfile> {
    let rename = |field: &'static str| move |e: InputError| input_error(InputError { field: field.into(), ..e });
    match (speed_rpm, profile) {
        (Some(_), Some(_)) => Err(input_error(InputError::new(
            "speed_profile",
            "given with speed_rpm",
            "either a constant speed_rpm or a speed_profile",
        ))),
        (None, Some(p)) => SpeedProfile::piecewise_rpm(&p).map_err(rename("speed_profile")),
        (Some(r), None) if r.is_finite() && r > 0.0 => SpeedProfile::constant_rpm(r).map_err(rename("speed_rpm")),
        (Some(r), None) => Err(input_error(InputError::new("speed_rpm", r, "a finite speed > 0 rpm"))),
        (None, None) => match file {
            Some(r) => SpeedProfile::constant_rpm(r).map_err(rename("operating.speed_rpm")),
            None => Err(input_error(InputError::new(
                "speed_rpm",
                "missing",
                "a speed in rpm or a speed_profile (the bearing has no \"operating\" section to take it from)",
            ))),
        },
    }
}

fn harmonics(forces: Vec<(usize, f64, f64, f64)>) -> PyResult<Vec<HarmonicForce>> {
    forces
        .into_iter()
        .enumerate()
        .map(|(k, (axis, amplitude, frequency, phase))| {
            if axis > 1 {
                return Err(input_error(InputError::new(format!("forces[{k}].axis"), axis, "\"x\" or \"y\"")));
            }
            Ok(HarmonicForce { axis, amplitude, frequency, phase })
        })
        .collect()
}

fn pair(field: &str, v: Option<Vec<f64>>) -> PyResult<Option<[f64; 2]>> {
    match v {
        None => Ok(None),
        Some(v) if v.len() == 2 => Ok(Some([v[0], v[1]])),
        Some(v) => Err(input_error(InputError::new(field, format!("{v:?}"), "[x, y], two forces in N"))),
    }
}

/// The columns of `tiltpad simulate`'s CSV, in its order (the core's record).
fn columns(sim: &Simulation) -> Vec<String> {
    tiltpad::dynamics::record::columns_of(sim)
}

/// One row of those columns at the current state.
fn row(sim: &mut Simulation, out: &mut Vec<f64>) -> Result<(), SimError> {
    tiltpad::dynamics::record::row(sim, out);
    Ok(())
}

#[pymethods]
impl NativeSimulation {
    #[new]
    #[pyo3(signature = (bearing, model="nonlinear", speed_rpm=None, speed_profile=None, load=None, rotor=None,
                        mass=None, unbalance=None, cross_coupling=None, forces=Vec::new(), external=None,
                        rtol=tiltpad::dynamics::DEFAULT_RTOL, integrator="ros34pw2", element=false, matrices=None,
                        others=Vec::new()))]
    fn new(
        py: Python<'_>,
        bearing: &NativeBearing,
        model: &str,
        speed_rpm: Option<f64>,
        speed_profile: Option<Vec<(f64, f64)>>,
        load: Option<&Bound<'_, PyAny>>,
        rotor: Option<&str>,
        mass: Option<f64>,
        unbalance: Option<f64>,
        cross_coupling: Option<f64>,
        forces: Vec<(usize, f64, f64, f64)>,
        external: Option<Vec<f64>>,
        rtol: f64,
        integrator: &str,
        element: bool,
        matrices: Option<&str>,
        others: Vec<PyRef<'_, NativeBearing>>,
    ) -> PyResult<Self> {
        let kind = convert::model_kind(model)?;
        let cfg = &bearing.cfg;
        let speed = speed(speed_rpm, speed_profile, cfg.operating.as_ref().map(|o| o.speed_rpm))?;
        let static_load = convert::load(cfg, load)?;
        if !(rtol.is_finite() && rtol > 0.0 && rtol < 0.1) {
            return Err(input_error(InputError::new("rtol", rtol, "(0, 0.1)")));
        }
        let mut settings = Settings::default();
        settings.tolerances.rtol = rtol;
        settings.integrator = convert::integrator(integrator)?;
        let inputs = Inputs {
            speed,
            static_load,
            external: pair("external", external)?.unwrap_or([0.0, 0.0]),
            harmonics: harmonics(forces)?,
        };
        let b = bearing.bearing.clone();
        let mut warnings = Vec::new();
        let sim = if let Some(text) = matrices {
            // A rotor of matrices on this bearing (at its first bearing node) and `others` (at the
            // next ones, in order); its statics load them.
            let rotor = convert::matrix_rotor(text)?;
            let inputs = Inputs { static_load: [0.0; 2], ..inputs };
            let bearings: Vec<_> =
                std::iter::once(b).chain(others.iter().map(|o| o.bearing.clone())).map(|b| (b, kind)).collect();
            compute(py, move || {
                Simulation::machine(&rotor, bearings, inputs, settings, table_store()).map_err(sim_error)
            })?
        } else if element {
            compute(py, move || {
                Simulation::bearing_element_with_store(b, kind, inputs, settings, table_store()).map_err(sim_error)
            })?
        } else {
            let rotor = convert::rotor(cfg, rotor, mass, unbalance, cross_coupling)?;
            let field = if unbalance.is_some() { "unbalance" } else { "rotor.unbalance" };
            // The fastest speed of the profile's points (a constant speed: that one).
            let top = inputs.speed.max_until(0.0);
            warnings.extend(tiltpad::plausibility::rotor(field, &rotor, top));
            compute(py, move || {
                Simulation::new_with_store(b, rotor, kind, inputs, settings, table_store()).map_err(sim_error)
            })?
        };
        Ok(NativeSimulation { sim, warnings })
    }

    /// The plausibility warnings of the rotor (the CLI's, as messages).
    fn warnings(&self) -> Vec<String> {
        self.warnings.clone()
    }

    /// Advance exactly `dt` seconds (GIL released).
    fn step(&mut self, py: Python<'_>, dt: f64) -> PyResult<()> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(input_error(InputError::new("dt", dt, "a finite time step > 0 s")));
        }
        let sim = &mut self.sim;
        compute(py, move || sim.step(dt).map_err(sim_error))
    }

    /// A bearing element's step: place the journal [x, y, vx, vy] (bearing frame), advance `dt`,
    /// return the film force (Fx, Fy) on the journal at the end of the step. One call per host
    /// step (the hold: within the step the journal moves on at the velocity given).
    ///
    /// With `end_velocity` the force is evaluated at the end of the step with the journal at
    /// the position the hold reached and that velocity (the pads as the step left them): a host
    /// that knows its acceleration passes the mid-step velocity in `journal` and the end-of-step
    /// one here, which takes the hold's first-order velocity error out of the damping force.
    #[pyo3(signature = (journal, dt, end_velocity=None))]
    fn advance_element(
        &mut self,
        py: Python<'_>,
        journal: [f64; 4],
        dt: f64,
        end_velocity: Option<[f64; 2]>,
    ) -> PyResult<(f64, f64)> {
        if !self.sim.is_bearing_element() {
            return Err(input_error(InputError::new("advance_element", "a rotor simulation", "a bearing element")));
        }
        if !(dt.is_finite() && dt > 0.0) {
            return Err(input_error(InputError::new("dt", dt, "a finite time step > 0 s")));
        }
        let sim = &mut self.sim;
        compute(py, move || {
            sim.place_journal(journal).map_err(input_error)?;
            sim.step(dt).map_err(sim_error)?;
            if let Some([vx, vy]) = end_velocity {
                let j = sim.outputs().journal;
                sim.set_journal([j[0], j[1], vx, vy]).map_err(input_error)?;
            }
            let f = sim.outputs().force;
            Ok((f[0], f[1]))
        })
    }

    /// Set the journal [x, y, vx, vy] of a bearing element (outputs re-evaluated).
    fn set_journal(&mut self, py: Python<'_>, journal: [f64; 4]) -> PyResult<()> {
        let sim = &mut self.sim;
        compute(py, move || sim.set_journal(journal).map_err(input_error))
    }

    /// Replace some inputs (the others kept); checked as a whole, nothing changes when refused.
    #[pyo3(signature = (speed_rpm=None, speed_profile=None, static_load=None, external=None, forces=None))]
    fn set_inputs(
        &mut self,
        speed_rpm: Option<f64>,
        speed_profile: Option<Vec<(f64, f64)>>,
        static_load: Option<Vec<f64>>,
        external: Option<Vec<f64>>,
        forces: Option<Vec<(usize, f64, f64, f64)>>,
    ) -> PyResult<()> {
        let mut inputs = self.sim.inputs().clone();
        if speed_rpm.is_some() || speed_profile.is_some() {
            inputs.speed = speed(speed_rpm, speed_profile, None)?;
        }
        if let Some(w) = pair("static_load", static_load)? {
            inputs.static_load = w;
        }
        if let Some(f) = pair("external", external)? {
            inputs.external = f;
        }
        if let Some(f) = forces {
            inputs.harmonics = harmonics(f)?;
        }
        guard(|| self.sim.set_inputs(inputs).map_err(input_error))
    }

    /// The outputs at the current state as a dict.
    fn outputs<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let o = self.sim.outputs();
        let d = PyDict::new(py);
        d.set_item("time", o.time)?;
        d.set_item("speed_rpm", rad_s_to_rpm(o.speed))?;
        d.set_item("angle", o.angle)?;
        d.set_item("journal", o.journal)?;
        d.set_item("disk", o.disk)?;
        d.set_item("force", o.force)?;
        d.set_item("tilt", o.pads.iter().map(|p| p.tilt).collect::<Vec<_>>())?;
        d.set_item("tilt_rate", o.pads.iter().map(|p| p.tilt_rate).collect::<Vec<_>>())?;
        d.set_item("pivot", o.pads.iter().map(|p| p.pivot).collect::<Vec<_>>())?;
        d.set_item("pivot_rate", o.pads.iter().map(|p| p.pivot_rate).collect::<Vec<_>>())?;
        d.set_item("pad_loads", o.pad_loads)?;
        d.set_item("min_film", o.min_film)?;
        d.set_item("max_pressure", o.max_pressure)?;
        Ok(d)
    }

    /// Everything that shapes the future, as JSON text (round-trip floats).
    fn state(&self) -> PyResult<String> {
        serde_json::to_string(self.sim.state()).map_err(|e| {
            pyo3::exceptions::PyRuntimeError::new_err(format!("internal error: state not serialisable: {e}"))
        })
    }

    /// Restore a state from [`state`] of a simulation of the same bearing, rotor, model and
    /// integrator.
    fn set_state(&mut self, py: Python<'_>, text: &str) -> PyResult<()> {
        let state: SimState = serde_json::from_str(text)
            .map_err(|e| input_error(InputError::new("state", e.to_string(), "a state saved by Simulation.state()")))?;
        let sim = &mut self.sim;
        compute(py, move || sim.set_state(state).map_err(input_error))
    }

    /// ∂(Fx, Fy)/∂(x, y, ẋ, ẏ) of the film force at the current state (2 × 4, row-major).
    fn force_jacobian(&mut self, py: Python<'_>) -> PyResult<[[f64; 4]; 2]> {
        let sim = &mut self.sim;
        compute(py, move || sim.force_jacobian().map_err(crate::solve_error))
    }

    #[getter]
    fn time(&self) -> f64 {
        self.sim.state().time
    }
    #[getter]
    fn evaluations(&self) -> usize {
        self.sim.evaluations
    }
    #[getter]
    fn jacobians(&self) -> usize {
        self.sim.jacobians
    }
    /// The static equilibrium the simulation started from: (x, y, tilts).
    #[getter]
    fn equilibrium(&self) -> (f64, f64, Vec<f64>) {
        let e = self.sim.equilibrium();
        (e.x, e.y, e.pads.iter().map(|p| p.tilt).collect())
    }
    #[getter]
    fn pad_count(&self) -> usize {
        self.sim.state().pads.len()
    }
    #[getter]
    fn is_element(&self) -> bool {
        self.sim.is_bearing_element()
    }
    #[getter]
    fn columns(&self) -> Vec<String> {
        columns(&self.sim)
    }

    /// `tiltpad simulate`'s loop: a row at the start and after every `output_interval` up to
    /// `duration`, GIL released. Returns (rows as float64 bytes, row count, stop message or None):
    /// a stop keeps the rows reached, as the CLI keeps the CSV written so far.
    fn run<'py>(
        &mut self,
        py: Python<'py>,
        duration: f64,
        output_interval: f64,
    ) -> PyResult<(Bound<'py, PyBytes>, usize, Option<(String, f64)>)> {
        if !(duration.is_finite() && duration > 0.0) {
            return Err(input_error(InputError::new("duration", duration, "a finite time > 0 s")));
        }
        if !(output_interval.is_finite() && output_interval > 0.0) {
            return Err(input_error(InputError::new("output_interval", output_interval, "a finite interval > 0 s")));
        }
        let sim = &mut self.sim;
        let (data, stop) = compute(py, move || {
            let mut data = Vec::new();
            let end = sim.state().time + duration;
            let mut stop = None;
            if let Err(e) = row(sim, &mut data) {
                return Ok((data, Some((e.to_string(), sim.state().time))));
            }
            let steps = (duration / output_interval).ceil() as usize;
            for _ in 0..steps {
                let dt = (end - sim.state().time).min(output_interval);
                if dt <= 0.0 {
                    break;
                }
                if let Err(e) = sim.step(dt).and_then(|_| row(sim, &mut data)) {
                    stop = Some((e.to_string(), sim.state().time));
                    break;
                }
            }
            Ok((data, stop))
        })?;
        let width = columns(&self.sim).len();
        let n = data.len() / width;
        let bytes: Vec<u8> = data.iter().flat_map(|v| v.to_ne_bytes()).collect();
        Ok((PyBytes::new(py, &bytes), n, stop))
    }
}

/// The tabulated model's tables, kept where the CLI keeps them.
fn table_store() -> std::sync::Arc<dyn tiltpad::dynamics::TableStore> {
    std::sync::Arc::new(tiltpad::table_cache::DiskStore::default_place())
}
