//! Profiling harness: the bearing element driven as an FMI host drives the bearing FMU — at
//! every communication step of `h` the journal moves on a circular orbit (radius `r` Cp about the
//! equilibrium, at the spin speed), then one step, then the force Jacobian the host couples with.
//! Prints the time per communication step and the evaluations and Jacobians it took.
//!
//! `cargo run --release --example profile_coupling -- [h] [r] [steps]`
use std::time::Instant;
use tiltpad::dynamics::{Inputs, ModelKind, Settings, Simulation, SpeedProfile};

fn main() {
    let mut args = std::env::args().skip(1).map(|a| a.parse::<f64>().unwrap());
    let h = args.next().unwrap_or(1e-4);
    let r = args.next().unwrap_or(0.05);
    let steps = args.next().unwrap_or(3000.0) as usize;
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/five-pad-lbp.json");
    let bearing =
        tiltpad::BearingConfig::from_json(&std::fs::read_to_string(path).unwrap()).unwrap().validate().unwrap();
    let cp = bearing.clearance;
    let omega = 7000.0 * std::f64::consts::PI / 30.0;
    let inputs = Inputs {
        speed: SpeedProfile::Constant(omega),
        static_load: [10670.0, 0.0],
        external: [0.0; 2],
        harmonics: vec![],
    };
    let mut sim = Simulation::bearing_element(bearing, ModelKind::Nonlinear, inputs, Settings::default()).unwrap();
    let [x0, y0, _, _] = sim.state().journal;
    let (mut t_step, mut t_jac) = (0.0, 0.0);
    let (e0, j0) = (sim.evaluations, sim.jacobians);
    for k in 0..steps {
        // The journal over the coming step, as a host's rotor gives it: from where the last step
        // left it, along the chord to the orbit's next point (a continuous, piecewise linear path).
        let at = |t: f64| {
            let (s, c) = (omega * t).sin_cos();
            [x0 + r * cp * c, y0 + r * cp * s]
        };
        let (p, q) = (at(k as f64 * h), at((k + 1) as f64 * h));
        let mut journal = [p[0], p[1], (q[0] - p[0]) / h, (q[1] - p[1]) / h];
        if std::env::var_os("TILTPAD_PROFILE_LINE").is_some() {
            // A straight line at constant velocity instead: restarts without a kink.
            let v = r * cp * omega;
            journal = [x0 + v * k as f64 * h * (1.0 + 1e-15), y0, v, 0.0];
        }
        // With TILTPAD_PROFILE_SMOOTH, as a host that knows its rotor's acceleration gives it:
        // the orbit's velocity at the step's start and the acceleration that ends at the next.
        let mut acceleration = [0.0; 2];
        if std::env::var_os("TILTPAD_PROFILE_SMOOTH").is_some() {
            let v = |t: f64| {
                let (s, c) = (omega * t).sin_cos();
                [-r * cp * omega * s, r * cp * omega * c]
            };
            let (v0, v1) = (v(k as f64 * h), v((k + 1) as f64 * h));
            journal[2..].copy_from_slice(&v0);
            acceleration = [(v1[0] - v0[0]) / h, (v1[1] - v0[1]) / h];
        }
        let a = Instant::now();
        sim.place_journal_path(journal, acceleration).unwrap();
        sim.step(h).unwrap();
        let b = Instant::now();
        let _ = sim.force_jacobian().unwrap();
        t_jac += b.elapsed().as_secs_f64();
        t_step += (b - a).as_secs_f64();
    }
    let n = steps as f64;
    println!(
        "h {h:e} s, orbit {r} Cp, {steps} steps: step {:.1} us ({:.2} evaluations, {:.2} Jacobians), force Jacobian {:.1} us; real-time factor {:.3}",
        t_step / n * 1e6,
        (sim.evaluations - e0) as f64 / n,
        (sim.jacobians - j0) as f64 / n,
        t_jac / n * 1e6,
        h / ((t_step + t_jac) / n)
    );
}
