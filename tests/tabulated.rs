//! The tabulated model (`"model": "tabulated"`) against the exact nonlinear model it stands in
//! for: the same orbit within 1 % of its size and the same minimum film within 1 %, on the
//! five-pad example at 7000 rpm with an unbalance, and the run's own checks of its tabulated
//! loads against exact solves within the bound the build stated.

use std::f64::consts::PI;
use std::sync::Arc;
use tiltpad::dynamics::*;

const LOAD: f64 = 10670.0;

fn five_pad() -> tiltpad::Bearing {
    let path = format!("{}/examples/five-pad-lbp.json", env!("CARGO_MANIFEST_DIR"));
    tiltpad::config::load_file(std::path::Path::new(&path)).unwrap().1
}

fn run(kind: ModelKind, store: Arc<dyn TableStore>) -> (Vec<[f64; 2]>, Vec<f64>, Simulation) {
    let rotor = Rotor { unbalance: 1e-4, ..Rotor::rigid(50.0) };
    let inputs = Inputs {
        speed: SpeedProfile::Constant(7000.0 * PI / 30.0),
        static_load: [LOAD, 0.0],
        external: [0.0, 0.0],
        harmonics: vec![],
    };
    let mut sim = Simulation::new_with_store(five_pad(), rotor, kind, inputs, Settings::default(), store).unwrap();
    let (mut orbit, mut film) = (Vec::new(), Vec::new());
    for _ in 0..500 {
        sim.step(1e-4).unwrap();
        let o = sim.outputs();
        orbit.push([o.journal[0], o.journal[1]]);
        film.push(o.min_film);
    }
    (orbit, film, sim)
}

/// A store in memory, so that the second run reads what the first built.
struct MemoryStore(std::sync::Mutex<std::collections::HashMap<String, Vec<u8>>>);

impl TableStore for MemoryStore {
    fn load(&self, key: &str) -> Option<Vec<u8>> {
        self.0.lock().unwrap().get(key).cloned()
    }
    fn save(&self, key: &str, bytes: &[u8]) {
        self.0.lock().unwrap().insert(key.to_string(), bytes.to_vec());
    }
}

#[test]
fn the_tabulated_model_follows_the_exact_orbit_within_one_percent() {
    let (exact, exact_film, _) = run(ModelKind::Nonlinear, Arc::new(NoStore));
    let store = Arc::new(MemoryStore(Default::default()));
    let (table, table_film, sim) = run(ModelKind::Tabulated, store.clone());
    let span = |c: usize| {
        let v = exact.iter().map(|p| p[c]);
        v.clone().fold(f64::MIN, f64::max) - v.fold(f64::MAX, f64::min)
    };
    let size = 0.5 * span(0).max(span(1));
    let off = exact.iter().zip(&table).map(|(a, b)| (a[0] - b[0]).hypot(a[1] - b[1])).fold(0.0, f64::max);
    let film = exact_film.iter().zip(&table_film).map(|(a, b)| ((a - b) / a).abs()).fold(0.0, f64::max);
    let r = sim.tabulation_report().unwrap();
    eprintln!("orbit half-size {size:.3e} m, off by {off:.3e} m ({:.3e}); min film off by {film:.3e}; {r}", off / size);
    assert!(off < 0.01 * size, "the tabulated orbit is off by {:.3e} of its size", off / size);
    assert!(film < 0.01, "the tabulated minimum film is off by {film:.3e}");
    // The run checked itself against exact solves, and stayed within the build's bound.
    assert!(r.checks >= 5, "{r}");
    assert!(r.checked_error.loaded <= r.stated_error.loaded && r.checked_error.light <= r.stated_error.light, "{r}");
    assert!(r.stated_error.loaded <= 1e-2 && r.stated_error.light <= 1e-3, "{r}");
    // The second run reads the stored tables and repeats the first exactly.
    let (again, _, sim2) = run(ModelKind::Tabulated, store);
    assert_eq!(sim2.tabulation_report().unwrap().cached, 1);
    assert_eq!(again, table);
}
