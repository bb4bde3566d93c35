//! Restoring a saved state ([`Simulation::set_state`]): every value checked before anything
//! changes, the integrator memory against the model at its step ends, and a refusal that puts
//! back what was there.

use super::*;
use crate::error::{InputError, SolveError};

impl Simulation {
    /// Restore a state (from [`state`](Self::state) of a simulation of the same bearing, rotor,
    /// model and integrator). A state from outside is checked against this simulation before it
    /// is taken, every refusal naming the field: its values finite, its time >= 0; the fields
    /// that are no state of this model (a rigid pivot's deflection, a fixed pad's tilt) its own;
    /// a pivot force within what any film carries; a film open at the state; the integrator
    /// memory's stored outputs and slopes what the model gives at its step ends. Condensed
    /// massless rates are warm starts: solved from their constraints at the state, and replaced
    /// where they are not close. On refusal nothing changes.
    pub fn set_state(&mut self, state: SimState) -> Result<(), InputError> {
        let own = self.system.layout.rotor_len;
        let shape = match self.system.rotor.saved_as() {
            SavedAs::Disk => state.disk.map_or(0, |d| d.len()) == own && state.rotor.is_empty(),
            SavedAs::Rotor => state.disk.is_none() && state.rotor.len() == own,
        };
        let other_pads = state.other_pads.len() == self.state.other_pads.len()
            && state.other_pads.iter().zip(&self.state.other_pads).all(|(a, b)| a.len() == b.len());
        if state.pads.len() != self.state.pads.len() || !shape || !other_pads {
            return Err(InputError::new("state", "shape", "a state of a simulation of the same bearing and rotor"));
        }
        check_state_values(&state)?;
        self.check_constant_fields(&state)?;
        if let Some(m) = &state.lookahead {
            if m.end.y.len() != self.y.len() || !self.stepper.keeps_memory() {
                return Err(InputError::new("state", "integrator memory", "a state of the same model and integrator"));
            }
            m.check(self.y.len(), self.system.outputs_len() + STEP_END_OUTPUTS * self.system.layout.bearings())
                .map_err(|e| InputError::new("state.lookahead", e, "the memory of an accepted step"))?;
            if !(m.start.t <= state.time && state.time <= m.end.t) {
                return Err(InputError::new(
                    "state.lookahead",
                    format!("step [{}, {}] s for a state at {} s", m.start.t, m.end.t, state.time),
                    "the step containing the state's time",
                ));
            }
        }
        if let Some(c) = &state.carried {
            c.check(self.y.len(), self.system.outputs_len() + STEP_END_OUTPUTS * self.system.layout.bearings())
                .map_err(|e| {
                    InputError::new("state.carried", e, "what a restart carries over from an accepted step")
                })?;
        }
        // What a refusal puts back exactly (outputs included: no re-evaluation).
        let kept = (self.rates.clone(), self.last.clone(), self.y.clone());
        let kept_state = std::mem::replace(&mut self.state, state);
        let refuse = |sim: &mut Self, e: InputError| {
            sim.state = kept_state.clone();
            (sim.rates, sim.last, sim.y) = kept.clone();
            Err(e)
        };
        if let Err(e) = self.check_film_open() {
            return refuse(self, e);
        }
        if let Some(memory) = self.state.lookahead.clone() {
            // The state must be the memory's dense output at its time (as `step` leaves it):
            // a state edited apart from its memory would continue from the memory, not from it.
            let mut y = vec![0.0; self.y.len()];
            let mut out = vec![0.0; self.system.outputs_len() + STEP_END_OUTPUTS * self.system.layout.bearings()];
            integrator::rosenbrock::interpolate(&memory, self.state.time, &mut y, &mut out);
            self.pack();
            let algebraic = self.system.algebraic();
            let off = (0..y.len()).find(|&i| {
                !algebraic[i] && (y[i] - self.y[i]).abs() > 1e-12 * y[i].abs().max(self.y[i].abs()) + 1e-300
            });
            if let Some(i) = off {
                let (memory_value, state_value) = (y[i], self.y[i]);
                let e = InputError::new(
                    self.component_name(i),
                    format!("{state_value} in the state, {memory_value} in its integrator memory"),
                    "a state whose values are its integrator memory's at its time",
                );
                return refuse(self, e);
            }
        }
        if let Some(memory) = self.state.lookahead.clone()
            && let Err(e) = self.check_memory(&memory)
        {
            return refuse(self, e);
        }
        self.rates =
            self.state.all_pads().map(|p| PadRates { tilt_rate: p.tilt_rate, pivot_rate: p.pivot_rate }).collect();
        let restored = match self.state.lookahead.clone() {
            // The condensed rates are the memory's (the slope of its dense output).
            Some(memory) => self.load_memory(&memory),
            None => self.solve_stored_rates().and_then(|()| self.refresh_outputs(false)),
        };
        if let Err(e) = restored {
            return refuse(self, InputError::new("state", e, "a state the film can carry"));
        }
        Ok(())
    }

    /// The field of a state that component `i` of the state vector holds, as it is written
    /// (`state.pads[2].tilt`).
    fn component_name(&self, i: usize) -> String {
        let l = &self.system.layout;
        if i == ANGLE {
            return "state.angle".into();
        }
        if (l.journal..l.journal + 4).contains(&i) {
            return format!("state.journal[{}]", i - l.journal);
        }
        if (l.rotor..l.rotor + l.rotor_len).contains(&i) {
            let field = match self.system.rotor.saved_as() {
                SavedAs::Disk => "disk",
                SavedAs::Rotor => "rotor",
            };
            return format!("state.{field}[{}]", i - l.rotor);
        }
        let views = std::iter::once(l).chain(&l.others);
        for (b, view) in views.enumerate() {
            for (k, s) in view.pads.iter().enumerate() {
                for (slot, name) in
                    [(s.tilt, "tilt"), (s.tilt_rate, "tilt_rate"), (s.pivot, "pivot"), (s.pivot_rate, "pivot_rate")]
                {
                    if slot == Some(i) {
                        return match b {
                            0 => format!("state.pads[{k}].{name}"),
                            b => format!("state.other_pads[{}][{k}].{name}", b - 1),
                        };
                    }
                }
            }
        }
        format!("state component {i}")
    }

    /// The fields of a restored state that are no state of this simulation's layout (a fixed
    /// pad's tilt, a rigid pivot's deflection, their rates; every pad field of the synchronous
    /// model) never change in a run: they must be this simulation's (a rigid pivot's deflection
    /// and rate are 0). Otherwise they would be returned as outputs (a rigid pad's `pivot` of
    /// −1 m was). A flexible pivot's deflection must not need a pivot force beyond what any film
    /// carries (the force limit of the inputs).
    fn check_constant_fields(&self, s: &SimState) -> Result<(), InputError> {
        let l = &self.system.layout;
        let geometries = std::iter::once(self.system.bearing.geometry())
            .chain(self.system.others.iter().map(|o| o.bearing.geometry()));
        let given = std::iter::once(&s.pads).chain(&s.other_pads);
        let own = std::iter::once(&self.state.pads).chain(&self.state.other_pads);
        let views = std::iter::once(l).chain(&l.others);
        for (b, (((view, geometry), given), own)) in views.zip(geometries).zip(given).zip(own).enumerate() {
            let field = if b == 0 { "state.pads".to_string() } else { format!("state.other_pads[{}]", b - 1) };
            self.check_bearing_constants(&field, &view.pads, geometry, given, own)?;
        }
        Ok(())
    }

    /// [`check_constant_fields`](Self::check_constant_fields) for one bearing's pads, named
    /// `field[k]`.
    fn check_bearing_constants(
        &self,
        field: &str,
        slots: &[layout::PadSlots],
        geometry: &Bearing,
        given_pads: &[PadState],
        own_pads: &[PadState],
    ) -> Result<(), InputError> {
        let max_force = self.limits.max_force;
        let pads = slots.iter().zip(given_pads).zip(own_pads).zip(&geometry.pads);
        for (k, (((slot, given), own), pad)) in pads.enumerate() {
            // A condensed massless rate has no slot of its own but follows its position's.
            let fields = [
                ("tilt", slot.tilt.is_some(), given.tilt, own.tilt),
                ("tilt_rate", slot.tilt.is_some(), given.tilt_rate, own.tilt_rate),
                ("pivot", slot.pivot.is_some(), given.pivot, own.pivot),
                ("pivot_rate", slot.pivot.is_some(), given.pivot_rate, own.pivot_rate),
            ];
            for (name, free, value, fixed) in fields {
                if free || value == fixed {
                    continue;
                }
                let why = match name {
                    "pivot" | "pivot_rate" if pad.pivot.is_none() => "the pad's pivot is rigid",
                    "tilt" | "tilt_rate" if pad.fixed => "the pad is fixed",
                    _ => "this model has no such state: the value it keeps",
                };
                return Err(InputError::new(format!("{field}[{k}].{name}"), value, format!("{fixed} ({why})")));
            }
            if let (Some(law), Some(_)) = (pad.pivot, slot.pivot) {
                let force = law.force(given.pivot).0;
                if !(force.abs() <= max_force) {
                    return Err(InputError::new(
                        format!("{field}[{k}].pivot"),
                        format!("{} m (a pivot force of {force:.4e} N)", given.pivot),
                        format!(
                            "a deflection whose pivot force is at most {max_force:.4e} N (50 MPa on L·D: no film carries more)"
                        ),
                    ));
                }
            }
        }
        Ok(())
    }

    /// The film open at the current state, from its geometry alone: a journal outside the
    /// clearance the pads leave it (or a tilt or deflection that closes a pad on it) is no state
    /// any film carries.
    fn check_film_open(&mut self) -> Result<(), InputError> {
        self.pack();
        let omega = self.inputs.speed.at(self.state.time).0;
        let y = self.y.clone();
        let min_film = self.system.min_film_of(omega, &y);
        let others = self.system.other_min_films(omega, &y);
        if let Some(k) = others.iter().position(|f| !(*f > 0.0)) {
            let name = &self.system.others[k].name;
            return Err(InputError::new(
                "state.rotor, state.other_pads",
                format!("a state at which the film of {name} is closed (minimum thickness {:.4e} m)", others[k]),
                "a journal inside the clearance the pads leave it at every bearing",
            ));
        }
        if min_film > 0.0 {
            return Ok(());
        }
        let s = &self.state;
        let cp = self.system.bearing.geometry().clearance;
        let e = s.journal[0].hypot(s.journal[1]);
        let tilts: Vec<String> = s.pads.iter().map(|p| format!("{:e}", p.tilt)).collect();
        let pivots: Vec<String> = s.pads.iter().map(|p| format!("{:e}", p.pivot)).collect();
        Err(InputError::new(
            "state.journal, state.pads",
            format!(
                "journal at ({:e}, {:e}) m (e = {:.4} Cp), pad tilts [{}] rad, pivots [{}] m",
                s.journal[0],
                s.journal[1],
                e / cp,
                tilts.join(", "),
                pivots.join(", ")
            ),
            format!(
                "a journal inside the clearance the pads leave it (the film there is closed: its minimum thickness is {min_film:.4e} m)"
            ),
        ))
    }

    /// The integrator memory of a restored state against the model at its two step ends: the
    /// outputs stored there (film force, pad loads, peak pressure, power, flows: what the dense
    /// output returns) and f (its slopes, and the next step's first stage) must be what the model
    /// gives at those states, to 1e-6 (the film solves' and the massless rates' convergence from
    /// another warm start); the output slopes it interpolates with must be those its own output
    /// Jacobian and slopes make (the end's exactly, as the step computed them; the start's, from
    /// an earlier Jacobian, within their size). An injected 1e307 came back as bearing_force_y.
    /// The state Jacobian is not checked: it only shapes the steps (a W-method keeps its order
    /// with any Jacobian), never a value returned.
    fn check_memory(&mut self, m: &StepMemory) -> Result<(), InputError> {
        let n = self.y.len();
        let sloped = self.system.outputs_len();
        let bearings = self.system.layout.bearings();
        let nout = sloped + STEP_END_OUTPUTS * bearings;
        let pads = self.system.all_pads();
        let b = self.system.bearing.geometry();
        let (radius, length, cp) = (b.radius, b.length, b.clearance);
        let (max_force, w) = (self.limits.max_force, self.limits.max_speed);
        let rtol = self.settings.tolerances.rtol;
        // Absolute floors of the comparisons: 1e-9 of each quantity's largest size in this
        // bearing (forces 50 MPa on L·D, pressure 50 MPa, power that force at the journal's
        // surface speed limit, flows the clearance swept at that speed).
        let floor = |i: usize| -> f64 {
            1e-9 * match i.checked_sub(sloped).map(|e| e % STEP_END_OUTPUTS) {
                None => max_force,
                Some(0) => MAX_SPECIFIC_LOAD,
                Some(1) => max_force * radius * w,
                Some(_) => radius * w * cp * length,
            }
        };
        // Each bearing's outputs in turn (one bearing: its own, unnamed).
        let offsets: Vec<usize> = (0..bearings).map(|b| self.system.output_offset(b)).collect();
        let names: Vec<String> = self.system.others.iter().map(|o| format!(" of {}", o.name)).collect();
        let what = |i: usize| -> String {
            let (b, local) = match i.checked_sub(sloped) {
                None => {
                    let b = offsets.iter().rposition(|&o| o <= i).expect("offset 0");
                    (b, i - offsets[b])
                }
                Some(e) => (e / STEP_END_OUTPUTS, e % STEP_END_OUTPUTS),
            };
            let of = if b == 0 { "" } else { names[b - 1].as_str() };
            let name = match (i < sloped, local) {
                (true, 0) => "film force x".into(),
                (true, 1) => "film force y".into(),
                (true, l) => format!("radial load of pad {}", l - 1),
                (false, l) => {
                    ["peak pressure", "power loss", "inlet flow", "side flow", "outlet flow", "squeeze flow"][l].into()
                }
            };
            format!("{name}{of}")
        };
        let algebraic = self.system.algebraic().to_vec();
        let warm = vec![PadRates::default(); pads];
        for (end, e) in [("start", &m.start), ("end", &m.end)] {
            self.system.reset_warm_starts();
            let mut dy = vec![0.0; n];
            let mut eval = Evaluation::default();
            let evaluated = self.system.rhs(&self.inputs, e.t, &e.y, &mut dy, &warm, &mut eval).and_then(|()| {
                let omega = self.inputs.speed.at(e.t).0;
                let flow = self.system.last_flows(omega)?;
                let mut values = step_end_values(eval.bearing.max_pressure, &flow).to_vec();
                for (o, flow) in eval.others.iter().zip(self.system.other_last_flows(omega)?) {
                    values.extend(step_end_values(o.bearing.max_pressure, &flow));
                }
                Ok(values)
            });
            let step_end = evaluated.map_err(|err| {
                InputError::new(format!("state.lookahead.{end}.y"), "a state", format!("one the film carries ({err})"))
            })?;
            let others = eval
                .others
                .iter()
                .flat_map(|o| [o.bearing.fx, o.bearing.fy].into_iter().chain(o.radial.iter().copied()));
            let fresh: Vec<f64> = [eval.bearing.fx, eval.bearing.fy]
                .into_iter()
                .chain(eval.radial.iter().copied())
                .chain(others)
                .chain(step_end)
                .collect();
            for (i, (&stored, &model)) in e.outputs.iter().zip(&fresh).enumerate() {
                if !((stored - model).abs() <= 1e-6 * model.abs() + floor(i)) {
                    return Err(InputError::new(
                        format!("state.lookahead.{end}.outputs[{i}]"),
                        format!("{stored} ({})", what(i)),
                        format!("{model}, what the model gives at that state (to 1e-6)"),
                    ));
                }
            }
            for i in (0..n).filter(|&i| !algebraic[i]) {
                // The row's natural rate: its size (the error scale over rtol) per radian at
                // the speed limit.
                let tol = 1e-6 * dy[i].abs() + 1e-6 * self.scale[i] / rtol * w;
                let mut stored = vec![(format!("state.lookahead.{end}.slope[{i}]"), e.slope[i])];
                if end == "end" {
                    stored.push((format!("state.lookahead.f_end[{i}]"), m.f_end[i]));
                }
                if let Some((name, v)) = stored.into_iter().find(|(_, v)| !((v - dy[i]).abs() <= tol)) {
                    return Err(InputError::new(
                        name,
                        v,
                        format!("{}, the state's rate of change the model gives (to 1e-6)", dy[i]),
                    ));
                }
            }
        }
        let h = m.end.t - m.start.t;
        // The output Jacobian is column-major, `nout` rows.
        let along = |r: usize, slope: &[f64]| -> (f64, f64) {
            let terms = (0..n).map(|c| m.output_jacobian[c * nout + r] * slope[c]);
            (terms.clone().sum::<f64>(), terms.map(f64::abs).sum::<f64>())
        };
        for r in 0..nout {
            let slope_floor = floor(r) * w;
            let (expected_end, expected_start, tol_end, tol_start) = if r < sloped {
                let (end, size) = along(r, &m.end.slope);
                let (start, _) = along(r, &m.start.slope);
                (end, start, 1e-9 * size + slope_floor, start.abs() + end.abs() + slope_floor)
            } else {
                if let Some(c) = (0..n).find(|&c| m.output_jacobian[c * nout + r] != 0.0) {
                    return Err(InputError::new(
                        format!("state.lookahead.output_jacobian[{}]", c * nout + r),
                        m.output_jacobian[c * nout + r],
                        format!("0 (the {} has no Jacobian row)", what(r)),
                    ));
                }
                // Linear between the step ends: the secant at both (none in a step of length 0).
                let secant = if h > 0.0 { (m.end.outputs[r] - m.start.outputs[r]) / h } else { 0.0 };
                let tol = 1e-9 * secant.abs() + slope_floor;
                (secant, secant, tol, tol)
            };
            for (end, stored, expected, tol) in [
                ("end", m.end.output_slopes[r], expected_end, tol_end),
                ("start", m.start.output_slopes[r], expected_start, tol_start),
            ] {
                if !((stored - expected).abs() <= tol) {
                    return Err(InputError::new(
                        format!("state.lookahead.{end}.output_slopes[{r}]"),
                        format!("{stored} ({} per second)", what(r)),
                        format!("{expected}, the slope the memory's own Jacobian and f make"),
                    ));
                }
            }
        }
        Ok(())
    }

    /// The condensed massless rates of a restored state without integrator memory, solved from
    /// their constraints at the state. The stored ones are the warm start of the next
    /// evaluation, and may be those of an earlier journal (a bearing element keeps them when the
    /// journal is placed): within ten times the rate's natural size (its position's size per
    /// radian at the speed limit) of the solved ones they are kept, so that a restore continues
    /// bit for bit; beyond, the solved rates replace them. Such a warm start is no rate any pad
    /// has, and on an unloaded pad it steers the constraint's search (which stops where the pad
    /// unloads) to a rate near it: a massless tilt rate of 9.2e18 rad/s came back as 604 kW of
    /// power loss and a film force of 28 kN against 10.7 kN.
    fn solve_stored_rates(&mut self) -> Result<(), SolveError> {
        let layout = &self.system.layout;
        if !layout.all_pads().any(|s| s.massless_tilt(true) || (s.pivot.is_some() && s.pivot_rate.is_none())) {
            return Ok(());
        }
        self.system.reset_warm_starts();
        self.pack();
        let t = self.state.time;
        let mut y = self.y.clone();
        self.system.make_consistent(&self.inputs, t, &mut y)?;
        let mut dy = vec![0.0; y.len()];
        let mut eval = Evaluation::default();
        let zero = vec![PadRates::default(); self.rates.len()];
        self.system.rhs(&self.inputs, t, &y, &mut dy, &zero, &mut eval)?;
        let (rtol, w) = (self.settings.tolerances.rtol, self.limits.max_speed);
        for (k, s) in self.system.layout.all_pads().enumerate() {
            let (stored, solved) = (&mut self.rates[k], eval.rates[k]);
            for (position, rate, given, value) in [
                (s.tilt, s.tilt_rate, &mut stored.tilt_rate, solved.tilt_rate),
                (s.pivot, s.pivot_rate, &mut stored.pivot_rate, solved.pivot_rate),
            ] {
                let (Some(i), None) = (position, rate) else { continue };
                let size = self.scale[i] / rtol * w;
                if !((*given - value).abs() <= 10.0 * (value.abs() + size)) {
                    *given = value;
                }
            }
        }
        Ok(())
    }
}

/// Every value of a state finite (the first that is not named as it is written: `state.pads[2].tilt`),
/// its time >= 0 and its next step > 0.
fn check_state_values(s: &SimState) -> Result<(), InputError> {
    let named = [("time", s.time), ("angle", s.angle)].into_iter().map(|(n, v)| (n.to_string(), v));
    let journal = s.journal.iter().enumerate().map(|(i, &v)| (format!("journal[{i}]"), v));
    let disk = s.disk.iter().flatten().enumerate().map(|(i, &v)| (format!("disk[{i}]"), v));
    let own = s.rotor.iter().enumerate().map(|(i, &v)| (format!("rotor[{i}]"), v));
    let pads = s.pads.iter().enumerate().flat_map(|(k, p)| {
        [("tilt", p.tilt), ("tilt_rate", p.tilt_rate), ("pivot", p.pivot), ("pivot_rate", p.pivot_rate)]
            .map(|(n, v)| (format!("pads[{k}].{n}"), v))
    });
    let other_pads = s.other_pads.iter().enumerate().flat_map(|(b, pads)| {
        pads.iter().enumerate().flat_map(move |(k, p)| {
            [("tilt", p.tilt), ("tilt_rate", p.tilt_rate), ("pivot", p.pivot), ("pivot_rate", p.pivot_rate)]
                .map(|(n, v)| (format!("other_pads[{b}][{k}].{n}"), v))
        })
    });
    let next = std::iter::once(("next_step".to_string(), s.next_step));
    if let Some((name, v)) = named
        .chain(journal)
        .chain(disk)
        .chain(own)
        .chain(pads)
        .chain(other_pads)
        .chain(next)
        .find(|(_, v)| !v.is_finite())
    {
        return Err(InputError::new(format!("state.{name}"), v, "a finite number"));
    }
    if !(s.time >= 0.0) {
        return Err(InputError::new("state.time", s.time, "a time >= 0 s"));
    }
    if !(s.next_step.is_finite() && s.next_step > 0.0) {
        return Err(InputError::new("state.next_step", s.next_step, "a finite step > 0 s"));
    }

    if let Some(i) = s.journal_acceleration.iter().flatten().position(|v| !v.is_finite()) {
        return Err(InputError::new(
            format!("state.journal_acceleration[{i}]"),
            s.journal_acceleration.unwrap()[i],
            "a finite number",
        ));
    }
    Ok(())
}
