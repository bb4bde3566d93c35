//! The time domain's record: the named columns of one row per output time, the same for every
//! adapter (`tiltpad simulate`'s CSV, the Python package's arrays). SI, bearing frame.
//!
//! On several bearings (a rotor of matrices, [`Simulation::machine`]) the columns are the
//! stations' and then every bearing's, prefixed by its node ([`several_columns`]).

use super::Simulation;
use crate::geometry::rad_s_to_rpm;

/// The output columns of a rotor model's own states (`disk_x` … `disk_vy` of a Jeffcott rotor).
pub fn rotor_columns(rotor: &dyn super::RotorSpec) -> Vec<String> {
    rotor.model().states().into_iter().map(|s| s.name).collect()
}

/// The columns of `sim`'s record.
pub fn columns_of(sim: &Simulation) -> Vec<String> {
    match several(sim) {
        Some(bearings) => several_columns(&bearings, &sim.rotor_state_names()),
        None => columns(sim.state().pads.len(), &sim.rotor_state_names()),
    }
}

/// (node, pads) of every bearing of a simulation on several bearings (None on one).
fn several(sim: &Simulation) -> Option<Vec<(usize, usize)>> {
    let others = sim.other_bearing_nodes();
    if others.is_empty() {
        return None;
    }
    let first = sim.first_bearing_node().expect("a rotor on several bearings has nodes");
    let pads = std::iter::once(sim.state().pads.len()).chain(sim.state().other_pads.iter().map(Vec::len));
    Some(std::iter::once(first).chain(others).zip(pads).collect())
}

/// The columns on several bearings, `bearings` = (node, pads) in order: `time, speed_rpm,
/// angle`, the first bearing's node `node{n}_x, node{n}_y, node{n}_vx, node{n}_vy`, the rotor's
/// own states (every other node's `node{k}_x` …, the other bearings' nodes first), then per
/// bearing `b{n}_fx, b{n}_fy, b{n}_min_film`, its pads' `b{n}_pad{k}_tilt`, `_tilt_rate` and
/// `_pivot`, and `b{n}_max_pressure, b{n}_power_loss, b{n}_inlet_flow, b{n}_side_flow,
/// b{n}_outlet_flow, b{n}_squeeze_flow`.
pub fn several_columns(bearings: &[(usize, usize)], rotor: &[String]) -> Vec<String> {
    let mut c: Vec<String> = ["time", "speed_rpm", "angle"].map(String::from).to_vec();
    let first = bearings[0].0;
    c.extend(["x", "y", "vx", "vy"].map(|a| format!("node{first}_{a}")));
    c.extend(rotor.iter().cloned());
    for &(n, pads) in bearings {
        c.extend(["fx", "fy", "min_film"].map(|q| format!("b{n}_{q}")));
        for what in ["tilt", "tilt_rate", "pivot"] {
            c.extend((1..=pads).map(|k| format!("b{n}_pad{k}_{what}")));
        }
        c.extend(
            ["max_pressure", "power_loss", "inlet_flow", "side_flow", "outlet_flow", "squeeze_flow"]
                .map(|q| format!("b{n}_{q}")),
        );
    }
    c
}

/// The quantity a column holds without its bearing's prefix (`b6_fx` → `fx`).
pub fn quantity(column: &str) -> &str {
    match column.strip_prefix('b').and_then(|r| r.split_once('_')) {
        Some((digits, rest)) if !digits.is_empty() && digits.bytes().all(|d| d.is_ascii_digit()) => rest,
        _ => column,
    }
}

/// The column names for `pads` pads, with the rotor model's own states named `rotor` (the disk's
/// `disk_x` … `disk_vy` of a Jeffcott rotor, none for a rigid one). The first ones, up to
/// `min_film`, are those of the earliest versions, in the same order.
pub fn columns(pads: usize, rotor: &[String]) -> Vec<String> {
    let mut c: Vec<String> = ["time", "speed_rpm", "x", "y", "vx", "vy", "fx", "fy"].map(String::from).to_vec();
    c.extend((1..=pads).map(|k| format!("pad{k}_tilt")));
    c.extend(["min_film", "angle"].map(String::from));
    c.extend(rotor.iter().cloned());
    c.extend((1..=pads).map(|k| format!("pad{k}_tilt_rate")));
    c.extend((1..=pads).map(|k| format!("pad{k}_pivot")));
    c.extend(
        ["max_pressure", "power_loss", "inlet_flow", "side_flow", "outlet_flow", "squeeze_flow"].map(String::from),
    );
    c
}

/// The row of [`columns`] at the current state of `sim`, appended to `out`. Nothing is solved:
/// the flows and power are those the integrator kept with its step ends ([`super::Outputs::flow`]).
pub fn row(sim: &Simulation, out: &mut Vec<f64>) {
    let o = sim.outputs();
    if !o.others.is_empty() {
        out.extend([o.time, rad_s_to_rpm(o.speed), o.angle]);
        out.extend(o.journal);
        out.extend(&o.rotor);
        let first = (o.force, &o.pads, o.min_film, o.max_pressure, o.flow);
        let others = o.others.iter().map(|b| (b.force, &b.pads, b.min_film, b.max_pressure, b.flow));
        for (force, pads, min_film, max_pressure, f) in std::iter::once(first).chain(others) {
            out.extend(force);
            out.push(min_film);
            out.extend(pads.iter().map(|p| p.tilt));
            out.extend(pads.iter().map(|p| p.tilt_rate));
            out.extend(pads.iter().map(|p| p.pivot));
            out.extend([max_pressure, f.power_loss, f.inlet, f.side, f.outlet, f.squeeze]);
        }
        return;
    }
    out.extend([o.time, rad_s_to_rpm(o.speed)]);
    out.extend(o.journal);
    out.extend(o.force);
    out.extend(o.pads.iter().map(|p| p.tilt));
    out.extend([o.min_film, o.angle]);
    out.extend(&o.rotor);
    out.extend(o.pads.iter().map(|p| p.tilt_rate));
    out.extend(o.pads.iter().map(|p| p.pivot));
    let f = o.flow;
    out.extend([o.max_pressure, f.power_loss, f.inlet, f.side, f.outlet, f.squeeze]);
}
