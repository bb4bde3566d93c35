//! Criterion benchmarks of the bearing core. Cases and grids are printed in the benchmark names.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use tiltpad::equilibrium::equilibrium;
use tiltpad::film::{FilmState, PadFilm};
use tiltpad::model::BearingModel;
use tiltpad::{Bearing, OperatingPoint};

fn example(name: &str) -> Bearing {
    let path = format!("{}/examples/{name}", env!("CARGO_MANIFEST_DIR"));
    tiltpad::config::load_file(std::path::Path::new(&path)).unwrap().1
}

fn five_pad() -> (Bearing, OperatingPoint) {
    (example("five-pad-lbp.json"), OperatingPoint::new(7000.0, [10670.0, 0.0]).unwrap())
}

fn benches(c: &mut Criterion) {
    let (bearing, op) = five_pad();
    let mut model = BearingModel::new(bearing.clone());
    let eq = equilibrium(&mut model, &op).unwrap();
    let (journal, pads) = eq.motion();

    // One pad solve at the equilibrium of the most loaded pad (4 cavitated nodes at the leading
    // edge: capacitance correction of the modal solve, warm start) and of a lightly loaded pad
    // (full film: modal path only), with squeeze velocities.
    let loaded = 0;
    let light = 1;
    for (label, k) in [("loaded pad, few cavitated nodes", loaded), ("light pad, full film", light)] {
        let mut film = PadFilm::new(&bearing, k);
        let st = BearingModel::film_state(&journal, &pads[k]);
        let moving = FilmState { vx: 1e-3, vy: -1e-3, ..st };
        film.solve(&st, op.omega).unwrap();
        c.bench_function(&format!("pad solve, 5-pad LBP 7000 rpm, 40x20, {label}"), |b| {
            b.iter(|| film.solve(black_box(&moving), op.omega).unwrap())
        });
        c.bench_function(&format!("pad coefficients 4x4 K+B, 5-pad LBP, 40x20, {label}"), |b| {
            b.iter(|| black_box(film.coefficients()))
        });
    }
    let mut loads = Default::default();
    model.evaluate_into(&journal, &pads, op.omega, &mut loads).unwrap();
    let moving = tiltpad::model::Journal { vx: 1e-3, vy: 2e-3, ..journal };
    c.bench_function("bearing force evaluation, 5-pad LBP 7000 rpm, 40x20", |b| {
        b.iter(|| model.evaluate_into(black_box(&moving), &pads, op.omega, &mut loads).unwrap())
    });
    c.bench_function("equilibrium from cold start, 5-pad LBP 7000 rpm, 40x20", |b| {
        b.iter(|| equilibrium(&mut model, black_box(&op)).unwrap())
    });
    let ratios: Vec<f64> = (1..=30).map(|i| i as f64 * 0.1).collect();
    c.bench_function("30-frequency KC sweep at equilibrium, 5-pad LBP", |b| {
        b.iter(|| black_box(eq.coefficients(&model, black_box(&ratios))))
    });
    c.bench_function("equilibrium + 30-frequency sweep, 5-pad LBP 7000 rpm, 40x20", |b| {
        b.iter(|| {
            let e = equilibrium(&mut model, black_box(&op)).unwrap();
            black_box(e.coefficients(&model, &ratios))
        })
    });
    // The same with the adiabatic THD field converged at equilibrium (ISO VG 32 at 45 °C, λ 0.8):
    // the bound is 5 × the isothermal case above.
    let mut thd = BearingModel::new(example("five-pad-lbp-thd.json"));
    c.bench_function("THD equilibrium + 30-frequency sweep, 5-pad LBP 7000 rpm, 40x20", |b| {
        b.iter(|| {
            let e = equilibrium(&mut thd, black_box(&op)).unwrap();
            black_box(e.coefficients(&thd, &ratios))
        })
    });
    // And with heat conducted into the pads and the journal (steel pads, 75 W/(m² K) on their
    // backs and sides): the bound is 10 × the isothermal case.
    let mut tehd_bearing = example("five-pad-lbp-thd.json");
    tehd_bearing.thermal.as_mut().unwrap().conduction = Some(tiltpad::lubricant::Conduction {
        oil_conductivity: 0.13,
        pad_conductivity: 50.0,
        convection: 75.0,
        side_convection: 75.0,
        end_convection: 75.0,
        housing_oil_temperature: 45.0,
        journal_temperature: None,
    });
    // With the pads' deformation and the journal's and shell's growth too (steel, clearances at
    // 20 °C): the bound is 10 × the isothermal case.
    let mut deformed_bearing = tehd_bearing.clone();
    deformed_bearing.thermal.as_mut().unwrap().deformation = Some(tiltpad::lubricant::Deformation::steel(45.0));
    let mut deformed = BearingModel::new(deformed_bearing);
    c.bench_function(
        "TEHD (conduction + deformation) equilibrium + 30-frequency sweep, 5-pad LBP 7000 rpm, 40x20",
        |b| {
            b.iter(|| {
                let e = equilibrium(&mut deformed, black_box(&op)).unwrap();
                black_box(e.coefficients(&deformed, &ratios))
            })
        },
    );
    let mut tehd = BearingModel::new(tehd_bearing);
    c.bench_function("TEHD (conduction) equilibrium + 30-frequency sweep, 5-pad LBP 7000 rpm, 40x20", |b| {
        b.iter(|| {
            let e = equilibrium(&mut tehd, black_box(&op)).unwrap();
            black_box(e.coefficients(&tehd, &ratios))
        })
    });
}

criterion_group! {
    name = core;
    config = Criterion::default().sample_size(30).measurement_time(std::time::Duration::from_secs(2)).warm_up_time(std::time::Duration::from_millis(500));
    targets = benches
}
criterion_main!(core);
