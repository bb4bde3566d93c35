//! A rotor of matrices on several tiltpad bearings in the time domain
//! ([`Simulation::machine`]): one bearing model, of its own kind and with its own pad DOFs, at
//! every bearing node; the first bearing's node is the journal (so that everything about one
//! bearing stays as it is), every other one's x, y, ẋ, ẏ are four of the rotor's own states
//! ([`MatrixModel::on_bearings`]) and its film force enters through the rotor's force gains at
//! its station ([`super::system`]). The run starts at rest at the whole rotor's static
//! equilibrium on its bearings ([`super::machine`]), every bearing at its share of the load.

use super::machine::machine_equilibrium;
use super::rotor::matrices::{MatrixModel, MatrixRotor};
use super::*;

impl Simulation {
    /// A rotor of matrices on a bearing at each of its bearing nodes: `bearings[k]`, with its
    /// model, at `rotor.bearing_nodes[k]`. It starts at rest at the static equilibrium of the
    /// whole rotor on its bearings at the initial speed (the rotor's static loads shared by its
    /// statics, `inputs.static_load` added at the first bearing's node, where the inputs' forces
    /// act). On one bearing this is [`new_with_store`](Self::new_with_store).
    pub fn machine(
        rotor: &MatrixRotor,
        bearings: Vec<(Bearing, ModelKind)>,
        inputs: Inputs,
        settings: Settings,
        store: Arc<dyn TableStore>,
    ) -> Result<Self, SimError> {
        let nodes = &rotor.bearing_nodes;
        if bearings.len() != nodes.len() {
            return Err(InputError::new(
                "bearings",
                format!("{} bearings", bearings.len()),
                format!("one per bearing node of the rotor ({} nodes: {nodes:?})", nodes.len()),
            )
            .into());
        }
        if bearings.len() == 1 {
            let (b, kind) = bearings.into_iter().next().expect("one bearing");
            return Self::build(b, Box::new(MatrixModel::new(rotor.clone())), kind, inputs, settings, false, store);
        }
        inputs.check()?;
        // The inputs within what every bearing accepts: the slowest bearing's speed limit, the
        // first bearing's force limit (the inputs' forces act at its node).
        let first = InputLimits::of(&bearings[0].0);
        let max_speed = bearings.iter().map(|(b, _)| InputLimits::of(b).max_speed).fold(first.max_speed, f64::min);
        let limits = InputLimits { max_speed, max_force: first.max_force };
        let omega0 = check_start(&inputs, &limits, &settings)?;
        // The statics with the inputs' static load at the first bearing's node.
        let mut loaded = rotor.clone();
        let xy = rotor.xy(nodes[0]);
        loaded.static_force[xy[0]] += inputs.static_load[0];
        loaded.static_force[xy[1]] += inputs.static_load[1];
        let mut models: Vec<BearingModel> = bearings.iter().map(|(b, _)| BearingModel::new(b.clone())).collect();
        let eq = machine_equilibrium(&loaded, &mut models, omega0).map_err(|e| SimError::Stopped {
            time: 0.0,
            reason: format!("no static equilibrium of the rotor on its bearings: {e}"),
        })?;
        let model = MatrixModel::on_bearings(rotor.clone());
        let rotor_states = model.states();
        let pad_dofs = |k: ModelKind| k != ModelKind::Synchronous;
        let kind = bearings[0].1;
        let mut layout = StateLayout::new(&bearings[0].0, rotor_states.len(), pad_dofs(kind), settings.massless);
        for (b, (bearing, k)) in model.other_bearings().iter().zip(&bearings[1..]) {
            let journal = layout.rotor + b.block - 5;
            layout.add_bearing(bearing, journal, pad_dofs(*k));
        }
        // Error scales as on one bearing, every station's clearance-scaled as the journal's;
        // each bearing's pads by its own clearance and pivot radius.
        let omega_max = inputs.speed.max_until(0.0).max(1.0);
        let rtol = settings.tolerances.rtol;
        let clearance = bearings[0].0.clearance;
        let mut scale = rotor_scales(&layout, &rotor_states, clearance, omega_max, rtol);
        for (view, (b, _)) in std::iter::once(&layout).chain(&layout.others).zip(&bearings) {
            pad_scales(&view.pads, b.clearance, b.pivot_radius(), omega_max, rtol, &mut scale);
        }
        let pads_of = |e: &Equilibrium| -> Vec<PadState> {
            e.pads.iter().map(|p| PadState { tilt: p.tilt, pivot: p.pivot, ..Default::default() }).collect()
        };
        let e0 = &eq.bearings[0];
        let state = SimState {
            time: 0.0,
            angle: 0.0,
            journal: [e0.x, e0.y, 0.0, 0.0],
            disk: None,
            rotor: model.states_at(&eq.displacement),
            pads: pads_of(e0),
            next_step: 1e-5,
            lookahead: None,
            carried: None,
            journal_acceleration: None,
            other_pads: eq.bearings[1..].iter().map(pads_of).collect(),
        };
        let fraction = settings.min_film_fraction;
        let mut models = models.into_iter().zip(&eq.bearings);
        let (m0, e0) = models.next().expect("several bearings");
        let dynamics = bearing_dynamics(kind, m0, e0, omega0, &settings, store.clone())?;
        let mut system = System::new(layout, Box::new(model), dynamics, false, fraction * clearance);
        for ((m, e), ((b, k), node)) in models.zip(bearings[1..].iter().zip(&nodes[1..])) {
            let dynamics = bearing_dynamics(*k, m, e, omega0, &settings, store.clone())?;
            system.add_bearing(dynamics, fraction * b.clearance, format!("the bearing at node {node}"));
        }
        let first_eq = eq.bearings[0].clone();
        let mut sim = Self::finish(kind, system, inputs, settings, first_eq, state, scale, limits)?;
        sim.other_kinds = bearings[1..].iter().map(|b| b.1).collect();
        Ok(sim)
    }

    /// The bearings after the first (several bearings): their geometry.
    pub fn other_bearings(&self) -> Vec<&Bearing> {
        self.system.others.iter().map(|o| o.bearing.geometry()).collect()
    }

    /// The models of the bearings after the first.
    pub fn other_kinds(&self) -> &[ModelKind] {
        &self.other_kinds
    }
}
