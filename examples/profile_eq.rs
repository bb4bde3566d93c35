//! Profiling harness: a cold-start equilibrium given as JSON on the command line.
fn main() {
    let json = std::env::args().nth(1).unwrap();
    let s: f64 = std::env::args().nth(2).unwrap().parse().unwrap();
    let b = tiltpad::BearingConfig::from_json(&json).unwrap().validate().unwrap();
    let w = b.load_for_sommerfeld(900.0, s);
    let mut m = tiltpad::BearingModel::new(b);
    let t = std::time::Instant::now();
    let eq =
        tiltpad::equilibrium::equilibrium(&mut m, &tiltpad::OperatingPoint { omega: 900.0, load: [w, 0.0] }).unwrap();
    println!("{} iterations in {:?}", eq.iterations, t.elapsed());
}
