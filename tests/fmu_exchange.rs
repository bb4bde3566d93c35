//! Model Exchange of the journal FMU through our own host (libloading): the derivatives at the
//! start against the equations of motion, directional derivatives against central differences
//! of GetDerivatives, the film-limit event indicator ending the simulation, and the state
//! machine's refusals. fmpy's CVode against co-simulation is in `tests/fmu_fmpy.rs`.

mod common;

use common::fmi::{ERROR, Fmu2, Fmu3, OK, Unpacked, unpack};
use std::ffi::c_int;
use std::ffi::c_void;

/// Five pads, rigid pivots: φ, journal (4), 5 tilts, 5 pivots (held).
const STATES: usize = 15;
const CP: f64 = 112e-6;
const DERIVATIVES: [&str; 5] =
    ["der(rotor_angle)", "der(journal_x)", "der(journal_y)", "der(journal_vx)", "der(journal_vy)"];

fn derivative_names() -> Vec<String> {
    let mut v: Vec<String> = DERIVATIVES.iter().map(|s| s.to_string()).collect();
    v.extend((1..=5).map(|k| format!("der(pad_{k}_tilt)")));
    v.extend((1..=5).map(|k| format!("der(pad_{k}_pivot)")));
    v
}

fn state_names() -> Vec<String> {
    let mut v: Vec<String> =
        ["rotor_angle", "journal_x", "journal_y", "journal_vx", "journal_vy"].iter().map(|s| s.to_string()).collect();
    v.extend((1..=5).map(|k| format!("pad_{k}_tilt")));
    v.extend((1..=5).map(|k| format!("pad_{k}_pivot")));
    v
}

/// The FMI 2 Model Exchange calls of an instance.
struct Me2<'a>(Fmu2<'a>);

impl<'a> Me2<'a> {
    fn new(u: &'a Unpacked) -> Self {
        let (f, messages) = Fmu2::try_model_exchange(u);
        Me2(f.unwrap_or_else(|| panic!("instantiate: {messages:?}")))
    }

    /// Initialised, through the start's event mode into continuous time.
    fn started(u: &'a Unpacked, params: &[(&str, f64)]) -> Self {
        let me = Self::new(u);
        for (name, v) in params {
            assert_eq!(me.0.set(name, *v), OK, "{}", me.0.messages());
        }
        me.0.init();
        assert_eq!(me.new_discrete_states(), (OK, false));
        assert_eq!(me.0.call0("fmi2EnterContinuousTimeMode"), OK, "{}", me.0.messages());
        me
    }

    fn vector(&self, func: &str, n: usize) -> (c_int, Vec<f64>) {
        let f: libloading::Symbol<unsafe extern "C" fn(*mut c_void, *mut f64, usize) -> c_int> = self.0.sym(func);
        let mut out = vec![f64::NAN; n];
        let s = unsafe { f(self.0.c, out.as_mut_ptr(), n) };
        (s, out)
    }

    fn states(&self) -> Vec<f64> {
        let (s, x) = self.vector("fmi2GetContinuousStates", STATES);
        assert_eq!(s, OK, "{}", self.0.messages());
        x
    }

    fn derivatives(&self) -> Vec<f64> {
        let (s, d) = self.vector("fmi2GetDerivatives", STATES);
        assert_eq!(s, OK, "{}", self.0.messages());
        d
    }

    fn indicator(&self) -> f64 {
        let (s, z) = self.vector("fmi2GetEventIndicators", 1);
        assert_eq!(s, OK, "{}", self.0.messages());
        z[0]
    }

    fn set_states(&self, x: &[f64]) -> c_int {
        let f: libloading::Symbol<unsafe extern "C" fn(*mut c_void, *const f64, usize) -> c_int> =
            self.0.sym("fmi2SetContinuousStates");
        unsafe { f(self.0.c, x.as_ptr(), x.len()) }
    }

    fn set_time(&self, t: f64) -> c_int {
        let f: libloading::Symbol<unsafe extern "C" fn(*mut c_void, f64) -> c_int> = self.0.sym("fmi2SetTime");
        unsafe { f(self.0.c, t) }
    }

    /// (status, terminateSimulation)
    fn new_discrete_states(&self) -> (c_int, bool) {
        #[repr(C)]
        struct EventInfo {
            new_discrete_states_needed: c_int,
            terminate_simulation: c_int,
            nominals_changed: c_int,
            values_changed: c_int,
            next_event_time_defined: c_int,
            next_event_time: f64,
        }
        let f: libloading::Symbol<unsafe extern "C" fn(*mut c_void, *mut EventInfo) -> c_int> =
            self.0.sym("fmi2NewDiscreteStates");
        let mut info = EventInfo {
            new_discrete_states_needed: 7,
            terminate_simulation: 7,
            nominals_changed: 7,
            values_changed: 7,
            next_event_time_defined: 7,
            next_event_time: 0.0,
        };
        let s = unsafe { f(self.0.c, &mut info) };
        if s == OK {
            assert_eq!(
                [
                    info.new_discrete_states_needed,
                    info.nominals_changed,
                    info.values_changed,
                    info.next_event_time_defined
                ],
                [0; 4]
            );
        }
        (s, info.terminate_simulation == 1)
    }

    fn directional(&self, unknowns: &[u32], knowns: &[u32], seed: &[f64]) -> Vec<f64> {
        type F = unsafe extern "C" fn(*mut c_void, *const u32, usize, *const u32, usize, *const f64, *mut f64) -> c_int;
        let f: libloading::Symbol<F> = self.0.sym("fmi2GetDirectionalDerivative");
        let mut out = vec![f64::NAN; unknowns.len()];
        let s = unsafe {
            f(
                self.0.c,
                unknowns.as_ptr(),
                unknowns.len(),
                knowns.as_ptr(),
                knowns.len(),
                seed.as_ptr(),
                out.as_mut_ptr(),
            )
        };
        assert_eq!(s, OK, "{}", self.0.messages());
        out
    }

    fn vr(&self, name: &str) -> u32 {
        common::vr_of(&self.0.u.xml, name)
    }
}

#[test]
fn derivatives_at_the_start_are_the_equations_of_motion() {
    let u = unpack("five-pad-lbp.json", "journal", 2);
    let unbalance = 2e-3;
    let me = Me2::started(&u, &[("unbalance", unbalance)]);
    let x = me.states();
    let d = me.derivatives();
    let p =
        me.0.get(&["speed", "journal_mass", "static_load_x", "static_load_y", "bearing_force_x", "bearing_force_y"]);
    let (omega, mass, load, force) = (p[0], p[1], [p[2], p[3]], [p[4], p[5]]);
    // At the static equilibrium, at rest, with the unbalance at the rotor angle 0 (along x).
    assert_eq!(x[0], 0.0);
    assert_eq!((x[3], x[4]), (0.0, 0.0));
    assert_eq!(d[0], omega, "dφ/dt is the speed");
    assert_eq!((d[1], d[2]), (x[3], x[4]), "dx/dt is the velocity");
    // m a = film force + static load + unbalance force u Ω² (cos φ, sin φ).
    let push = unbalance * omega * omega;
    let expected = [(force[0] + load[0] + push) / mass, (force[1] + load[1]) / mass];
    for a in 0..2 {
        assert!(
            (d[3 + a] - expected[a]).abs() <= 1e-12 * push / mass,
            "acceleration {a}: {} vs (F + W + u Ω²)/m = {}",
            d[3 + a],
            expected[a]
        );
    }
    // The film carries the static load at the equilibrium: the acceleration is the unbalance's.
    assert!((d[3] - push / mass).abs() < 1e-6 * push / mass, "{} vs {}", d[3], push / mass);
    // The pads are at their equilibrium tilts: at rest (a rate of 1e-6 of the natural rate
    // Ω Cp / R_piv, about 0.7 rad/s, is the equilibrium solve's tolerance) . Rigid pivots: held.
    let natural = omega * CP / 0.1016;
    for k in 0..5 {
        assert!(d[5 + k].abs() < 1e-6 * natural, "pad {} tilt rate {}", k + 1, d[5 + k]);
        assert_eq!(d[10 + k], 0.0, "a rigid pivot is held");
    }
    // The same values as variables (one evaluation per state).
    let names = derivative_names();
    let named: Vec<&str> = names.iter().map(|s| s.as_str()).collect();
    assert_eq!(me.0.get(&named), d);
    // FMI 3 gives the same derivatives at its start.
    let u3 = unpack("five-pad-lbp.json", "journal", 3);
    let f3 = Fmu3::new_model_exchange(&u3);
    assert_eq!(f3.set("unbalance", unbalance), OK);
    f3.init();
    let count: libloading::Symbol<unsafe extern "C" fn(*mut c_void, *mut usize) -> c_int> =
        f3.sym("fmi3GetNumberOfContinuousStates");
    let mut n = 0;
    assert_eq!(unsafe { count(f3.c, &mut n) }, OK);
    assert_eq!(n, STATES);
    let get: libloading::Symbol<unsafe extern "C" fn(*mut c_void, *mut f64, usize) -> c_int> =
        f3.sym("fmi3GetContinuousStateDerivatives");
    let mut d3 = vec![f64::NAN; n];
    assert_eq!(unsafe { get(f3.c, d3.as_mut_ptr(), n) }, OK, "{}", f3.messages());
    assert_eq!(d3, d);
    println!("start: d(vx)/dt = {:.6e} m/s² vs u Ω²/m = {:.6e}; tilt rates {:?}", d[3], push / mass, &d[5..10]);
}

#[test]
fn directional_derivatives_are_central_differences_of_the_derivatives() {
    let u = unpack("five-pad-lbp.json", "journal", 2);
    let me = Me2::started(&u, &[("unbalance", 2e-3)]);
    // Off the equilibrium, the journal displaced and moving, every pad still loaded. (Where a
    // pad unloads, its condensed tilt rate follows the journal, the rate at which it stays just
    // unloaded, while its film matrices, and so the Jacobian's row, are 0: at 0.05 Cp off the
    // equilibrium d der(pad_3_tilt) / d journal_y was 0 against a central difference of 675.)
    let mut x = me.states();
    x[1] += 0.005 * CP;
    x[2] -= 0.003 * CP;
    x[3] = 0.002 * CP * 733.0;
    x[4] = -0.001 * CP * 733.0;
    assert_eq!(me.set_states(&x), OK, "{}", me.0.messages());
    let (s, nominal) = me.vector("fmi2GetNominalsOfContinuousStates", STATES);
    assert_eq!(s, OK);
    let unknowns: Vec<u32> = derivative_names().iter().map(|n| me.vr(n)).collect();
    let states = state_names();
    let mut worst: f64 = 0.0;
    // The pivots are rigid (held, zero columns): the journal and the tilts.
    for j in 1..10 {
        let column = me.directional(&unknowns, &[me.vr(&states[j])], &[1.0]);
        let h = 1e-6 * nominal[j];
        let at = |dx: f64| {
            let mut y = x.clone();
            y[j] += dx;
            assert_eq!(me.set_states(&y), OK, "{}", me.0.messages());
            me.derivatives()
        };
        let (plus, minus) = (at(h), at(-h));
        // In the states' nominal units (entry × nominal_j / nominal_r, a rate in 1/s) the
        // column's entries compare on one scale: the largest error against the largest entry.
        let scaled = |v: f64, r: usize| v * nominal[j] / nominal[r];
        let fd: Vec<f64> = (0..STATES).map(|r| scaled((plus[r] - minus[r]) / (2.0 * h), r)).collect();
        let jac: Vec<f64> = (0..STATES).map(|r| scaled(column[r], r)).collect();
        let size = fd.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let (r, err) =
            (0..STATES).map(|r| (r, (jac[r] - fd[r]).abs())).fold((0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
        worst = worst.max(err / size);
        assert!(
            err <= 1e-4 * size,
            "d {} / d {}: Jacobian {} vs central difference {} (column size {size:e}, scaled)",
            derivative_names()[r],
            states[j],
            jac[r],
            fd[r]
        );
    }
    // A seed of several states is the sum of their columns.
    let two = me.directional(&unknowns, &[me.vr("journal_x"), me.vr("pad_2_tilt")], &[2.0, -1.0]);
    let cx = me.directional(&unknowns, &[me.vr("journal_x")], &[1.0]);
    let ct = me.directional(&unknowns, &[me.vr("pad_2_tilt")], &[1.0]);
    for r in 0..STATES {
        assert!((two[r] - (2.0 * cx[r] - ct[r])).abs() <= 1e-12 * (cx[r].abs() + ct[r].abs()) + 1e-300);
    }
    println!("Jacobian vs central differences: largest error {worst:.2e} of the entries' size");
}

#[test]
fn the_film_limit_is_an_event_indicator_that_ends_the_simulation() {
    let u = unpack("five-pad-lbp.json", "journal", 2);
    let fraction = 0.15;
    let me = Me2::started(&u, &[("min_film_fraction", fraction)]);
    let x0 = me.states();
    let z0 = me.indicator();
    assert!(z0 > 0.0, "{z0}");
    // The journal pushed along the load towards the pads: the margin falls through 0.
    let mut last = z0;
    let mut crossed = None;
    for k in 1..=40 {
        let mut x = x0.clone();
        x[1] = x0[1] * (1.0 + 0.02 * k as f64);
        assert_eq!(me.set_states(&x), OK, "{}", me.0.messages());
        let z = me.indicator();
        assert!(z < last, "the margin falls as the journal approaches the pads: {z} after {last}");
        // The indicator is the minimum film output less the limit.
        let film = me.0.get(&["min_film_thickness"])[0];
        assert!((z - (film - fraction * CP)).abs() <= 1e-12 * CP, "{z} vs {film} - {}", fraction * CP);
        last = z;
        if z < 0.0 {
            crossed = Some(x[1]);
            break;
        }
    }
    let x_crossed = crossed.expect("the margin crossed 0");
    // The host finds the root, enters event mode: the FMU ends the simulation with a message.
    assert_eq!(me.0.call0("fmi2EnterEventMode"), OK);
    assert_eq!(me.new_discrete_states(), (OK, true));
    let log = me.0.messages();
    assert!(log.contains("the minimum film fell below its limit of 0.15 of the pad clearance"), "{log}");
    assert!(log.contains("terminateSimulation"), "{log}");
    // It refuses to continue in continuous time, and says why.
    assert_eq!(me.0.call0("fmi2EnterContinuousTimeMode"), ERROR);
    assert!(me.0.messages().contains("has ended at the film limit"), "{}", me.0.messages());
    println!("film limit crossed at journal_x = {x_crossed:.4e} m ({:.3} Cp)", x_crossed / CP);
}

#[test]
fn model_exchange_calls_out_of_order_or_with_bad_values_are_refused_with_a_message() {
    let u = unpack("five-pad-lbp.json", "journal", 2);
    // Before initialisation.
    let me = Me2::new(&u);
    assert_eq!(me.set_time(0.0), ERROR);
    assert!(me.0.messages().contains("fmi2SetTime is not allowed in the Instantiated state"), "{}", me.0.messages());
    // A co-simulation step on a Model Exchange instance.
    let me = Me2::new(&u);
    me.0.init();
    assert_eq!(me.0.step(0.0, 1e-4), ERROR);
    assert!(me.0.messages().contains("fmi2DoStep is not allowed in the EventMode state"), "{}", me.0.messages());
    // States before continuous time is entered are set in event mode; wrong counts and values.
    let me = Me2::started(&u, &[]);
    let (s, _) = me.vector("fmi2GetDerivatives", 3);
    assert_eq!(s, ERROR);
    assert!(me.0.messages().contains("3 state derivatives; this FMU has 15"), "{}", me.0.messages());
    let me = Me2::started(&u, &[]);
    let mut x = me.states();
    x[2] = f64::NAN;
    assert_eq!(me.set_states(&x), ERROR);
    assert!(me.0.messages().contains("journal_y"), "{}", me.0.messages());
    let me = Me2::started(&u, &[]);
    assert_eq!(me.set_time(-1.0), ERROR);
    assert!(
        me.0.messages().contains("time = -1 s; allowed: a finite time >= the start time 0 s"),
        "{}",
        me.0.messages()
    );
    // A parameter is fixed after initialisation, in Model Exchange too.
    let me = Me2::started(&u, &[]);
    assert_eq!(me.0.set("unbalance", 1e-3), ERROR);
    assert!(me.0.messages().contains("unbalance is a fixed parameter"), "{}", me.0.messages());
    // Model Exchange functions on a co-simulation instance.
    let cs = Fmu2::new(&u);
    cs.init();
    let f: libloading::Symbol<unsafe extern "C" fn(*mut c_void, *mut f64, usize) -> c_int> =
        cs.sym("fmi2GetDerivatives");
    let mut d = vec![0.0; STATES];
    assert_eq!(unsafe { f(cs.c, d.as_mut_ptr(), STATES) }, ERROR);
    assert!(cs.messages().contains("instantiated for co-simulation"), "{}", cs.messages());
    // The bearing FMU's journal is the host's input: no Model Exchange, neither in its XML.
    let b = unpack("five-pad-lbp.json", "bearing", 2);
    assert!(!b.xml.contains("<ModelExchange"));
    let (none, messages) = Fmu2::try_model_exchange(&b);
    assert!(none.is_none());
    assert!(
        messages.iter().any(|m| m.contains("co-simulation only: a bearing FMU's journal is the host's input")),
        "{messages:?}"
    );
    let b3 = unpack("five-pad-lbp.json", "bearing", 3);
    assert!(!b3.xml.contains("<ModelExchange"));
}

#[test]
fn a_model_exchange_state_saved_and_restored_gives_the_same_derivatives() {
    let u = unpack("five-pad-lbp.json", "journal", 2);
    let me = Me2::started(&u, &[("unbalance", 2e-3)]);
    let mut x = me.states();
    x[1] += 0.04 * CP;
    x[3] = 0.01;
    assert_eq!(me.set_time(1e-3), OK);
    assert_eq!(me.set_states(&x), OK);
    let d = me.derivatives();
    let saved = me.0.get_state();
    let mut y = x.clone();
    y[2] += 0.05 * CP;
    assert_eq!(me.set_time(2e-3), OK);
    assert_eq!(me.set_states(&y), OK);
    assert_ne!(me.derivatives(), d);
    me.0.set_state(saved);
    assert_eq!(me.states(), x);
    assert_eq!(me.derivatives(), d);
}
