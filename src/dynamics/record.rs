//! The time domain's record: the named columns of one row per output time, the same for every
//! adapter (`tiltpad simulate`'s CSV, the Python package's arrays). SI, bearing frame.

use super::{SimError, Simulation};
use crate::equilibrium::BearingFlow;
use crate::geometry::rad_s_to_rpm;

/// The column names for `pads` pads, with the disk columns of a Jeffcott rotor (`disk`). The
/// first ones, up to `min_film`, are those of the earliest versions, in the same order.
pub fn columns(pads: usize, disk: bool) -> Vec<String> {
    let mut c: Vec<String> = ["time", "speed_rpm", "x", "y", "vx", "vy", "fx", "fy"].map(String::from).to_vec();
    c.extend((1..=pads).map(|k| format!("pad{k}_tilt")));
    c.extend(["min_film", "angle"].map(String::from));
    if disk {
        c.extend(["disk_x", "disk_y", "disk_vx", "disk_vy"].map(String::from));
    }
    c.extend((1..=pads).map(|k| format!("pad{k}_tilt_rate")));
    c.extend((1..=pads).map(|k| format!("pad{k}_pivot")));
    c.extend(["max_pressure", "power_loss", "inlet_flow", "side_flow", "outlet_flow"].map(String::from));
    c
}

/// The row of [`columns`] at the current state of `sim`, appended to `out`. The flows cost one
/// film solve per pad with the nonlinear model (on copies of the films: the run is unchanged).
pub fn row(sim: &mut Simulation, out: &mut Vec<f64>) -> Result<(), SimError> {
    let flows = sim.pad_flows()?;
    let o = sim.outputs();
    out.extend([o.time, rad_s_to_rpm(o.speed)]);
    out.extend(o.journal);
    out.extend(o.force);
    out.extend(o.pads.iter().map(|p| p.tilt));
    out.extend([o.min_film, o.angle]);
    if let Some(d) = o.disk {
        out.extend(d);
    }
    out.extend(o.pads.iter().map(|p| p.tilt_rate));
    out.extend(o.pads.iter().map(|p| p.pivot));
    let total = BearingFlow::of(&flows);
    out.extend([o.max_pressure, flows.iter().map(|f| f.power_loss).sum(), total.inlet, total.side, total.outlet]);
    Ok(())
}
