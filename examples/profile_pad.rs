//! Profiling harness: repeated solves of the most loaded pad of the five-pad example.
use tiltpad::OperatingPoint;
use tiltpad::film::{FilmState, PadFilm};
use tiltpad::model::BearingModel;
fn main() {
    let path = format!("{}/examples/five-pad-lbp.json", env!("CARGO_MANIFEST_DIR"));
    let b = tiltpad::config::load_file(std::path::Path::new(&path)).unwrap().1;
    let mut m = BearingModel::new(b.clone());
    let op = OperatingPoint::new(7000.0, [10670.0, 0.0]).unwrap();
    let eq = tiltpad::equilibrium::equilibrium(&mut m, &op).unwrap();
    let (j, pads) = eq.motion();
    let mut film = PadFilm::new(&b, 0);
    let st = BearingModel::film_state(&j, &pads[0]);
    let moving = FilmState { vx: 1e-3, vy: -1e-3, ..st };
    let n: usize = std::env::args().nth(1).map_or(2000, |s| s.parse().unwrap());
    let t = std::time::Instant::now();
    let mut acc = 0.0;
    for _ in 0..n {
        acc += film.solve(&moving, op.omega).unwrap().fx;
    }
    println!(
        "{:.2} us per solve, lcp steps {} ({acc:.3})",
        t.elapsed().as_secs_f64() * 1e6 / n as f64,
        film.last_lcp_steps()
    );
}
