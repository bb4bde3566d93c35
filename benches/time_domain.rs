//! Real-time factors of the time-domain models, one benchmark per row of the README's table:
//! release build, default grid (40 × 20) and tolerance, one thread, outputs read every 0.1 ms
//! (one `step(1e-4)` and `outputs()` per output interval, as the CLI, an FMU host or the ROS 2
//! node do). Each iteration starts from the simulation's static equilibrium (set-up excluded);
//! real-time factor = simulated time / criterion's time per iteration, also printed with the
//! evaluation counts.
//!
//! `cargo bench --bench time_domain` (add `-- 7000` etc. to run one row).

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use tiltpad::dynamics::{Inputs, IntegratorKind, ModelKind, Rotor, RotorConfig, Settings, Simulation, SpeedProfile};
use tiltpad::geometry::Bearing;

const LOAD: f64 = 10670.0;

fn example(name: &str) -> (Bearing, Option<RotorConfig>) {
    let path = format!("{}/examples/{name}", env!("CARGO_MANIFEST_DIR"));
    let (cfg, b) = tiltpad::config::load_file(std::path::Path::new(&path)).unwrap();
    (b, cfg.rotor)
}

struct Case {
    name: &'static str,
    bearing: Bearing,
    rotor: Rotor,
    rpm: f64,
    duration: f64,
    /// The same case as `tiltpad simulate` arguments: the bearing file (None: `steel.json`, the
    /// flexible-pivot variant the benchmark writes) and the unbalance.
    file: Option<&'static str>,
}

fn cases() -> Vec<Case> {
    let rigid = |me: f64| Rotor { unbalance: me, ..Rotor::rigid(50.0) };
    let (five, _) = example("five-pad-lbp.json");
    let (fast, _) = example("five-pad-lbp-16000.json");
    let (jb, jr) = example("five-pad-jeffcott.json");
    let jeffcott = Rotor { unbalance: 1e-4, ..jr.unwrap().validate().unwrap() };
    let path = format!("{}/examples/five-pad-lbp.json", env!("CARGO_MANIFEST_DIR"));
    let mut v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    v["pivot_stiffness"] = serde_json::json!(1.17e9);
    v["pad_density"] = serde_json::json!(7850.0);
    v["pad_thickness"] = serde_json::json!(0.015);
    v["pad_inertia"] = serde_json::Value::Null;
    let steel = tiltpad::BearingConfig::from_json(&v.to_string()).unwrap().validate().unwrap();
    std::fs::write(steel_file(), v.to_string()).unwrap();
    let w = 7000.0 * std::f64::consts::PI / 30.0;
    vec![
        Case {
            name: "7000 rpm, rigid 50 kg, unbalance 1e-4 kg m",
            bearing: five.clone(),
            rotor: rigid(1e-4),
            rpm: 7000.0,
            duration: 0.05,
            file: Some("five-pad-lbp.json"),
        },
        Case {
            name: "16000 rpm (4.1 cP, turbulent), unbalance 1e-4 kg m",
            bearing: fast,
            rotor: rigid(1e-4),
            rpm: 16000.0,
            duration: 0.05,
            file: Some("five-pad-lbp-16000.json"),
        },
        Case {
            name: "Jeffcott example, unbalance 1e-4 kg m",
            bearing: jb,
            rotor: jeffcott,
            rpm: 7000.0,
            duration: 0.05,
            file: Some("five-pad-jeffcott.json"),
        },
        Case {
            name: "flexible pivots 1.17e9 N/m, steel pad inertia and mass, unbalance 1e-4",
            bearing: steel,
            rotor: rigid(1e-4),
            rpm: 7000.0,
            duration: 0.02,
            file: None,
        },
        Case {
            name: "7000 rpm, unbalance force 0.5 x static load",
            bearing: five,
            rotor: rigid(0.5 * LOAD / (w * w)),
            rpm: 7000.0,
            duration: 0.005,
            file: Some("five-pad-lbp.json"),
        },
    ]
}

/// Where the flexible-pivot case's bearing file is written for the CLI.
fn steel_file() -> std::path::PathBuf {
    std::env::temp_dir().join("tiltpad-bench-steel.json")
}

/// The user's path: `tiltpad simulate` as a whole process, writing its CSV with a row every
/// 0.1 ms (flows and power included), on the case's bearing file and unbalance.
fn cli_run(c: &Case, csv: &std::path::Path, model: &str) {
    let file = match c.file {
        Some(f) => format!("{}/examples/{f}", env!("CARGO_MANIFEST_DIR")),
        None => steel_file().display().to_string(),
    };
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_tiltpad"))
        .args(["simulate", &file, "--duration", &c.duration.to_string(), "--output-interval", "1e-4"])
        .args(["--unbalance", &c.rotor.unbalance.to_string(), "--output", &csv.display().to_string()])
        .args(["--model", model])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
}

fn simulation(c: &Case, kind: ModelKind, integrator: IntegratorKind) -> Simulation {
    let inputs = Inputs {
        speed: SpeedProfile::constant_rpm(c.rpm).unwrap(),
        static_load: [LOAD, 0.0],
        external: [0.0, 0.0],
        harmonics: vec![],
    };
    Simulation::new(c.bearing.clone(), c.rotor, kind, inputs, Settings { integrator, ..Settings::default() }).unwrap()
}

/// Run `duration` in output intervals of 0.1 ms, reading the outputs each time.
fn run(sim: &mut Simulation, duration: f64) -> f64 {
    let mut acc = 0.0;
    for _ in 0..(duration / 1e-4).round() as usize {
        sim.step(1e-4).unwrap();
        acc += sim.outputs().force[0];
    }
    acc
}

fn bench(c: &mut Criterion) {
    for case in cases() {
        for integrator in [IntegratorKind::Ros34pw2, IntegratorKind::Dopri5] {
            // A first run for the counts and a rough real-time factor.
            let mut sim = simulation(&case, ModelKind::Nonlinear, integrator);
            let t = std::time::Instant::now();
            run(&mut sim, case.duration);
            eprintln!(
                "{} [{}]: {} evaluations, {} Jacobians for {} s simulated (real-time factor about {:.3})",
                case.name,
                integrator.name(),
                sim.evaluations,
                sim.jacobians,
                case.duration,
                case.duration / t.elapsed().as_secs_f64()
            );
            if integrator == IntegratorKind::Ros34pw2 {
                let csv = std::env::temp_dir().join("tiltpad-bench.csv");
                c.bench_function(
                    &format!("tiltpad simulate {} s, {}, CSV every 0.1 ms, whole process", case.duration, case.name),
                    |b| b.iter(|| cli_run(&case, &csv, "nonlinear")),
                );
                // The tabulated model on the same path, its tables read from the cache (the
                // first run, outside the measurement, builds them: about 25 s on 2 cores).
                cli_run(&case, &csv, "tabulated");
                c.bench_function(
                    &format!(
                        "tiltpad simulate {} s, {}, --model tabulated (tables cached), CSV every 0.1 ms, whole process",
                        case.duration, case.name
                    ),
                    |b| b.iter(|| cli_run(&case, &csv, "tabulated")),
                );
            }
            if integrator == IntegratorKind::Dopri5 && case.duration < 0.01 {
                continue; // the explicit method on the large orbit takes minutes
            }
            c.bench_function(
                &format!("simulate {} s, {}, 5-pad LBP, 40x20, {}", case.duration, case.name, integrator.name()),
                |b| {
                    b.iter_batched(
                        || simulation(&case, ModelKind::Nonlinear, integrator),
                        |mut sim| run(&mut sim, case.duration),
                        BatchSize::PerIteration,
                    )
                },
            );
        }
    }
    // A 20 % load step held for 5 ms: the nonlinear model's evaluations against the KC model's.
    let (five, _) = example("five-pad-lbp.json");
    let case =
        Case { name: "load step", bearing: five, rotor: Rotor::rigid(50.0), rpm: 7000.0, duration: 0.005, file: None };
    let mut counts = Vec::new();
    for kind in [ModelKind::Nonlinear, ModelKind::Kc] {
        let mut sim = simulation(&case, kind, IntegratorKind::default());
        let mut inputs = sim.inputs().clone();
        inputs.external = [0.2 * LOAD, 0.0];
        sim.set_inputs(inputs).unwrap();
        let before = sim.evaluations;
        run(&mut sim, case.duration);
        counts.push(sim.evaluations - before);
    }
    eprintln!(
        "20 % load step, 5 ms: nonlinear {} evaluations, KC {} (ratio {:.2})",
        counts[0],
        counts[1],
        counts[0] as f64 / counts[1] as f64
    );
    // `tiltpad coefficients` on the flexible-pivot example, the whole process.
    let exe = env!("CARGO_BIN_EXE_tiltpad");
    let file = format!("{}/examples/five-pad-lbp-flexible.json", env!("CARGO_MANIFEST_DIR"));
    c.bench_function("tiltpad coefficients five-pad-lbp-flexible.json, whole process", |b| {
        b.iter(|| {
            let out = std::process::Command::new(exe).args(["coefficients", &file]).output().unwrap();
            assert!(out.status.success());
        })
    });
}

criterion_group! {
    name = time_domain;
    config = Criterion::default().sample_size(10).measurement_time(std::time::Duration::from_secs(3)).warm_up_time(std::time::Duration::from_millis(200));
    targets = bench
}
criterion_main!(time_domain);
