//! Real-time factor of the nonlinear time-domain model: five-pad LBP bearing (Kulhanek) at
//! 16 000 rpm, 4.1 cP (turbulent film), rigid 50 kg rotor with unbalance, default grid 40 × 20.
//! One iteration = 10 ms of simulated time in one `step`; criterion's time per iteration / 10 ms
//! is the inverse real-time factor.

use criterion::{Criterion, criterion_group, criterion_main};
use tiltpad::dynamics::{Inputs, ModelKind, Rotor, Settings, Simulation, SpeedProfile};

fn bench(c: &mut Criterion) {
    let path = format!("{}/examples/five-pad-lbp-16000.json", env!("CARGO_MANIFEST_DIR"));
    let bearing = tiltpad::config::load_file(std::path::Path::new(&path)).unwrap().1;
    let mut rotor = Rotor::rigid(50.0);
    rotor.unbalance = 2e-5;
    for kind in [ModelKind::Nonlinear, ModelKind::Kc, ModelKind::Synchronous] {
        let inputs = Inputs {
            speed: SpeedProfile::constant_rpm(16000.0).unwrap(),
            static_load: [10670.0, 0.0],
            external: [0.0, 0.0],
            harmonics: vec![],
        };
        let mut sim = Simulation::new(bearing.clone(), rotor, kind, inputs, Settings::default()).unwrap();
        sim.step(0.01).unwrap();
        let before = sim.evaluations;
        let t0 = sim.state().time;
        sim.step(0.01).unwrap();
        eprintln!(
            "{kind:?}: {} evaluations per 10 ms simulated, next step {:.2e} s (t = {t0:.3})",
            sim.evaluations - before,
            sim.state().next_step
        );
        c.bench_function(&format!("simulate 10 ms, {kind:?}, 5-pad LBP 16000 rpm, rigid 50 kg, 40x20"), |b| {
            b.iter(|| sim.step(0.01).unwrap())
        });
    }
}

criterion_group! {
    name = time_domain;
    config = Criterion::default().sample_size(10).measurement_time(std::time::Duration::from_secs(4)).warm_up_time(std::time::Duration::from_millis(500));
    targets = bench
}
criterion_main!(time_domain);
