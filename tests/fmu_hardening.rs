//! What a fuzzing campaign and a reading against the FMI standard found (issue 12), each as a
//! regression test through the C ABI: the start re-solved for a speed set in initialization
//! mode, refused calls changing nothing, values no model can use refused where they enter, the
//! bounded work of one step, the error state and the recovery from it bit for bit, an FMU state
//! that holds the host's tolerance and stop time, restores after Reset and Terminate, the linear
//! models' outputs, the Enumerations and the new outputs.

mod common;

use common::fmi::{DISCARD, ERROR, Fmu2, Fmu3, OK, unpack};
use std::ffi::c_int;

const CP: f64 = 112e-6;
const LOAD: f64 = 10670.0;

/// `n` steps of `h` from `t0`, recording the outputs `names` after each.
fn run(f: &Fmu2, t0: f64, h: f64, n: usize, names: &[&str]) -> Vec<Vec<f64>> {
    (0..n)
        .map(|k| {
            assert_eq!(f.step(t0 + k as f64 * h, h), OK, "{}", f.messages());
            f.get(names)
        })
        .collect()
}

const WATCH: [&str; 6] =
    ["journal_x", "journal_y", "journal_vx", "bearing_force_y", "pad_1_tilt", "min_film_thickness"];

#[test]
fn a_speed_set_in_initialization_mode_re_solves_the_start() {
    let u = unpack("five-pad-lbp.json", "journal", 2);
    // The fuzzed sequence: Enter, Get (builds the start at the file's speed), Set speed, Exit.
    let f = Fmu2::new(&u);
    assert_eq!(f.setup(None, 0.0, None), OK);
    assert_eq!(f.call0("fmi2EnterInitializationMode"), OK);
    let at_file_speed = f.get(&["journal_x"])[0];
    assert_eq!(f.set("speed", 1500.0), OK);
    assert_eq!(f.call0("fmi2ExitInitializationMode"), OK);
    let started = f.get(&["journal_x", "journal_y", "bearing_force_x", "bearing_force_y"]);
    // The same speed given before initialisation: the start must be the same, bit for bit.
    let g = Fmu2::new(&u);
    assert_eq!(g.set("speed", 1500.0), OK);
    g.init();
    assert_eq!(started, g.get(&["journal_x", "journal_y", "bearing_force_x", "bearing_force_y"]));
    // And it is an equilibrium: the film carries the static load (no kick at the start).
    assert!((started[2] + LOAD).abs() < 1e-6 * LOAD && started[3].abs() < 1e-6 * LOAD, "{started:?}");
    assert!((started[0] - at_file_speed).abs() > 0.01 * CP, "a lower speed sits lower: {started:?}");
    println!(
        "start at 1500 rad/s: x = {:.3} um (at the file's 733 rad/s: {:.3} um), film force {:.3} N",
        started[0] * 1e6,
        at_file_speed * 1e6,
        started[2]
    );
}

#[test]
fn a_refused_call_changes_nothing() {
    let u = unpack("five-pad-lbp.json", "journal", 2);
    let f = Fmu2::new(&u);
    f.init();
    let before = f.get(&["speed", "external_force_x"]);
    let speed = common::vr_of(&u.xml, "speed");
    // An unknown value reference after a valid one: the call is refused as a whole.
    assert_eq!(f.set_vrs(&[speed, 100], &[3000.0, 1.0]), ERROR);
    assert_eq!(f.get(&["speed", "external_force_x"]), before, "the speed was applied by a refused call");
    // A valid input next to an invalid one.
    let g = Fmu2::new(&u);
    g.init();
    assert_eq!(g.set_many(&["external_force_x", "speed"], &[500.0, -1.0]), ERROR);
    assert_eq!(g.get(&["speed", "external_force_x"]), before);
}

#[test]
fn values_no_model_can_use_are_refused_where_they_enter() {
    let u = unpack("five-pad-lbp.json", "journal", 2);
    let limit = 200.0 / (0.1016 / 2.0);
    for (v, says) in [(1e300, "200 m/s"), (1.01 * limit, "200 m/s"), (-100.0, "mirrored bearing")] {
        let f = Fmu2::new(&u);
        f.init();
        assert_eq!(f.set("speed", v), ERROR, "speed {v}");
        assert!(f.messages().contains(says), "{}", f.messages());
    }
    let f = Fmu2::new(&u);
    f.init();
    assert_eq!(f.set("speed", 0.99 * limit), OK, "{}", f.messages());
    assert_eq!(f.set("external_force_x", 1e7), ERROR, "1e7 N on a 62 cm² projected area");
    assert!(f.messages().contains("50 MPa"), "{}", f.messages());
    // SetupExperiment is checked when it is called.
    for (tol, start, stop, says) in
        [(Some(-1.0), 0.0, None, "tolerance"), (None, f64::NAN, None, "startTime"), (None, 1.0, Some(0.5), "stopTime")]
    {
        let f = Fmu2::new(&u);
        assert_eq!(f.setup(tol, start, stop), ERROR);
        assert!(f.messages().contains(says), "{}", f.messages());
    }
    // A deserialised state is checked value by value.
    let f = Fmu2::new(&u);
    f.init();
    let s = f.get_state();
    let bytes = f.serialize(s);
    f.free_state(s);
    let json: serde_json::Value = serde_json::from_slice(&bytes).unwrap();
    for (path, value, says) in [
        ("/snapshot/params/relative_tolerance", serde_json::json!(-9.2e18), "relative_tolerance"),
        ("/snapshot/params/viscosity", serde_json::json!(-1e308), "viscosity"),
        ("/snapshot/params/model", serde_json::json!(7), "model"),
        ("/snapshot/params/max_step_evaluations", serde_json::json!(0), "max_step_evaluations"),
        ("/snapshot/inputs/speed", serde_json::json!(1e300), "speed"),
        ("/snapshot/host_tolerance", serde_json::json!(5.0), "tolerance"),
        ("/snapshot/state/time", serde_json::json!(-1.0), "state.time"),
        ("/snapshot/state/next_step", serde_json::json!(0.0), "state.next_step"),
        ("/stop_time", serde_json::json!(-3.0), "stopTime"),
    ] {
        let mut bad = json.clone();
        *bad.pointer_mut(path).unwrap_or_else(|| panic!("{path}")) = value;
        let g = Fmu2::new(&u);
        g.init();
        let (status, state) = g.deserialize(&serde_json::to_vec(&bad).unwrap());
        if status == OK {
            // Shapes are checked at deserialisation; the state's values when it is set.
            assert_eq!(g.try_set_state(state), ERROR, "{path}: {}", g.messages());
            g.free_state(state);
        }
        assert!(g.messages().contains(says), "{path}: {}", g.messages());
    }
}

#[test]
fn one_step_s_work_is_bounded_and_ends_with_discard_at_the_last_good_state() {
    let u = unpack("five-pad-lbp.json", "journal", 2);
    let f = Fmu2::new(&u);
    assert_eq!(f.set_int("max_step_evaluations", 2000), OK);
    f.init();
    run(&f, 0.0, 1e-3, 2, &WATCH);
    let saved = f.get_state();
    // The fuzzed step: 1e300 s at once.
    assert_eq!(f.step(2e-3, 1e300), DISCARD, "{}", f.messages());
    assert!(f.messages().contains("budget of 2000 evaluations"), "{}", f.messages());
    let last = f.last_successful_time();
    assert!(last > 2e-3 && last.is_finite(), "lastSuccessfulTime {last}");
    assert!(!f.terminated(), "a work limit does not end the simulation");
    let out = f.get(&WATCH);
    assert!(out.iter().all(|v| v.is_finite()), "{out:?}");
    // The host rolls back and goes on with ordinary steps.
    f.set_state(saved);
    assert_eq!(run(&f, 2e-3, 1e-3, 3, &WATCH).len(), 3);
    f.free_state(saved);

    // FMI 3: Discard with terminateSimulation false and lastSuccessfulTime.
    let u3 = unpack("five-pad-lbp.json", "journal", 3);
    let g = Fmu3::new(&u3);
    let vr = common::vr_of(&u3.xml, "max_step_evaluations");
    let set32: libloading::Symbol<
        unsafe extern "C" fn(*mut std::ffi::c_void, *const u32, usize, *const i32, usize) -> c_int,
    > = g.sym("fmi3SetInt32");
    assert_eq!(unsafe { set32(g.c, &vr, 1, &500, 1) }, OK);
    g.init();
    let (s, term, last) = g.step(0.0, 1e300);
    assert_eq!(s, DISCARD, "{}", g.messages());
    assert!(!term && last > 0.0 && last.is_finite(), "terminate {term}, last {last}");

    // A large external force ends within the bound too (here the film collapses first).
    let h = Fmu2::new(&u);
    assert_eq!(h.set_int("max_step_evaluations", 3000), OK);
    h.init();
    assert_eq!(h.set("external_force_x", 1e5), OK);
    let s = h.step(0.0, 1e-4);
    assert!(s == DISCARD || s == OK, "{s}: {}", h.messages());
}

#[test]
fn after_an_error_only_what_the_standard_allows_proceeds_and_a_saved_state_restores_bit_for_bit() {
    let u = unpack("five-pad-lbp.json", "journal", 2);
    let h = 2e-4;
    // The film starts at 0.21 Cp: a limit at 0.15 Cp is reached under twice the load.
    let undisturbed = {
        let f = Fmu2::new(&u);
        assert_eq!(f.set_many(&["unbalance", "min_film_fraction"], &[3e-4, 0.15]), OK);
        f.init();
        run(&f, 0.0, h, 10, &WATCH);
        run(&f, 10.0 * h, h, 15, &WATCH)
    };
    let f = Fmu2::new(&u);
    assert_eq!(f.set_many(&["unbalance", "min_film_fraction"], &[3e-4, 0.15]), OK);
    f.init();
    run(&f, 0.0, h, 10, &WATCH);
    let saved = f.get_state();
    // (a) A discard that leaves the model elsewhere: a collapsing film.
    assert_eq!(f.set("external_force_x", 2.0 * LOAD), OK);
    let mut t = 10.0 * h;
    while f.step(t, h) == OK {
        t += h;
        assert!(t < 0.1, "no collapse");
    }
    assert!(f.terminated(), "{}", f.messages());
    f.set_state(saved);
    assert_eq!(run(&f, 10.0 * h, h, 15, &WATCH), undisturbed, "after a discard");
    // (b) An error (a call out of order): the error state.
    f.set_state(saved);
    assert_eq!(f.step(0.123, h), ERROR);
    assert_eq!(f.step(10.0 * h, h), ERROR, "no step in the error state");
    assert!(f.messages().contains("not allowed in the Error state"), "{}", f.messages());
    assert_eq!(f.call0("fmi2Terminate"), ERROR, "no Terminate in the error state");
    assert!(f.get(&["journal_x"])[0].is_finite(), "getters answer for diagnosis");
    // FMI 2.0.4 section 4.2.4 allows GetFMUstate in the error state: the state of the phase the
    // refused call left unchanged, which continues as the undisturbed run.
    let (status, in_error) = f.try_get_state();
    assert_eq!(status, OK, "GetFMUstate in the error state: {}", f.messages());
    f.set_state(in_error);
    f.free_state(in_error);
    assert_eq!(run(&f, 10.0 * h, h, 15, &WATCH), undisturbed, "from a state saved in the error state");
    assert_eq!(f.step(0.123, h), ERROR);
    f.set_state(saved);
    assert_eq!(run(&f, 10.0 * h, h, 15, &WATCH), undisturbed, "after an error");
    f.free_state(saved);
}

#[test]
fn the_fmu_state_holds_the_host_s_tolerance_and_stop_time() {
    let u = unpack("five-pad-lbp.json", "journal", 2);
    let h = 2e-4;
    let a = Fmu2::new(&u);
    assert_eq!(a.set("unbalance", 3e-4), OK);
    a.init_with(Some(1e-7), Some(0.05));
    run(&a, 0.0, h, 5, &WATCH);
    let s = a.get_state();
    let bytes = a.serialize(s);
    a.free_state(s);
    let reference = run(&a, 5.0 * h, h, 30, &WATCH);
    // Another instance with another tolerance and a stop time before the run's end.
    let b = Fmu2::new(&u);
    assert_eq!(b.set("unbalance", 3e-4), OK);
    b.init_with(Some(1e-3), Some(0.004));
    let (status, state) = b.deserialize(&bytes);
    assert_eq!(status, OK, "{}", b.messages());
    b.set_state(state);
    b.free_state(state);
    assert_eq!(run(&b, 5.0 * h, h, 30, &WATCH), reference, "tolerance or stop time not restored");
}

#[test]
fn set_fmu_state_is_allowed_after_reset_and_after_terminate() {
    let u = unpack("five-pad-lbp.json", "journal", 2);
    let h = 2e-4;
    let f = Fmu2::new(&u);
    assert_eq!(f.set("unbalance", 3e-4), OK);
    f.init();
    run(&f, 0.0, h, 5, &WATCH);
    let s = f.get_state();
    let reference = run(&f, 5.0 * h, h, 10, &WATCH);
    // Terminate, then restore a state saved before: it continues as saved (the Reference FMUs'
    // behaviour; the state includes the position in the state machine).
    assert_eq!(f.call0("fmi2Terminate"), OK);
    f.set_state(s);
    assert_eq!(run(&f, 5.0 * h, h, 10, &WATCH), reference);
    // Reset, then restore.
    assert_eq!(f.call0("fmi2Reset"), OK);
    f.set_state(s);
    assert_eq!(run(&f, 5.0 * h, h, 10, &WATCH), reference);
    f.free_state(s);
}

#[test]
fn linear_models_compute_the_minimum_film_from_their_own_displacements() {
    let u = unpack("five-pad-lbp.json", "journal", 2);
    for model in [2, 3] {
        let f = Fmu2::new(&u);
        assert_eq!(f.set_int("model", model), OK);
        assert_eq!(f.set("unbalance", 2e-3), OK);
        f.init();
        let rows = run(&f, 0.0, 2e-4, 40, &["min_film_thickness", "max_pressure"]);
        let (lo, hi) = rows.iter().fold((f64::INFINITY, 0.0f64), |(a, b), r| (a.min(r[0]), b.max(r[0])));
        assert!(hi - lo > 1e-3 * CP, "model {model}: the minimum film does not follow the orbit ({lo:e}..{hi:e})");
        // No pressure field: the equilibrium's, as the description says.
        assert!(rows.iter().all(|r| r[1] == rows[0][1]));
    }
    assert!(u.xml.contains("The KC and synchronous models have no pressure field"));
}

/// Item 4, the tabulated model, runs through the FMU like the others and follows the nonlinear
/// model's orbit within 1 % of its size (its tables built on first use, or read from the cache).
#[test]
fn the_tabulated_model_runs_in_the_fmu_and_follows_the_nonlinear_orbit() {
    let u = unpack("five-pad-lbp.json", "journal", 2);
    let orbit = |model: i32| {
        let f = Fmu2::new(&u);
        // Events logged (fmi2SetDebugLogging on, all categories): the tables' report is one.
        type Logging = unsafe extern "C" fn(
            *mut std::ffi::c_void,
            std::ffi::c_int,
            usize,
            *const *const std::ffi::c_char,
        ) -> std::ffi::c_int;
        let set_logging: libloading::Symbol<Logging> = f.sym("fmi2SetDebugLogging");
        assert_eq!(unsafe { set_logging(f.c, 1, 0, std::ptr::null()) }, OK);
        assert_eq!(f.set_int("model", model), OK);
        assert_eq!(f.set("unbalance", 1e-4), OK);
        f.init();
        let rows = run(&f, 0.0, 1e-4, 200, &["journal_x", "journal_y", "min_film_thickness"]);
        if model == 4 {
            // The tables' report reaches the host's log at initialisation.
            assert!(f.messages().contains("film tables:") && f.messages().contains("checks"), "{}", f.messages());
        }
        rows
    };
    let (exact, table) = (orbit(1), orbit(4));
    let span = |c: usize| {
        exact.iter().map(|r| r[c]).fold(f64::MIN, f64::max) - exact.iter().map(|r| r[c]).fold(f64::MAX, f64::min)
    };
    let size = 0.5 * span(0).max(span(1));
    let off = exact.iter().zip(&table).map(|(a, b)| (a[0] - b[0]).hypot(a[1] - b[1])).fold(0.0, f64::max);
    assert!(off < 0.01 * size, "the tabulated orbit is off by {:.3e} of its size", off / size);
    let film = exact.iter().zip(&table).map(|(a, b)| ((a[2] - b[2]) / a[2]).abs()).fold(0.0, f64::max);
    assert!(film < 0.01, "min film off by {film:.3e}");
}

#[test]
fn model_and_integrator_are_enumerations() {
    let u = unpack("five-pad-lbp.json", "journal", 2);
    for needle in [
        "<SimpleType name=\"BearingModel\">",
        "<Item name=\"nonlinear\" value=\"1\"",
        "<Item name=\"synchronous\" value=\"3\"",
        "<Enumeration declaredType=\"BearingModel\" start=\"1\"/>",
        "<Enumeration declaredType=\"Integrator\" start=\"1\"/>",
    ] {
        assert!(u.xml.contains(needle), "{needle} not in the FMI 2 description");
    }
    let f = Fmu2::new(&u);
    assert_eq!(f.set_int("model", 2), OK);
    assert_eq!(f.get_int("model"), (ERROR, 0), "no getter before initialisation");
    let f = Fmu2::new(&u);
    assert_eq!(f.set_int("model", 5), ERROR);
    assert!(f.messages().contains("1 (nonlinear), 2 (KC), 3 (synchronous) or 4 (tabulated)"), "{}", f.messages());

    let u3 = unpack("five-pad-lbp.json", "journal", 3);
    assert!(u3.xml.contains("<EnumerationType name=\"BearingModel\">"));
    assert!(u3.xml.contains("<Enumeration name=\"model\""));
    let g = Fmu3::new(&u3);
    assert_eq!(g.set_i64("model", 3), OK, "{}", g.messages());
    g.init();
    assert_eq!(g.get_i64("model"), (OK, 3));
    let g = Fmu3::new(&u3);
    let vr = common::vr_of(&u3.xml, "model");
    let set32: libloading::Symbol<
        unsafe extern "C" fn(*mut std::ffi::c_void, *const u32, usize, *const i32, usize) -> c_int,
    > = g.sym("fmi3SetInt32");
    assert_eq!(unsafe { set32(g.c, &vr, 1, &2, 1) }, ERROR, "an FMI 3 Enumeration is set with fmi3SetInt64");
}

#[test]
fn rotor_angle_eccentricity_and_pad_loads_are_outputs_that_obey_their_identities() {
    let u = unpack("five-pad-lbp.json", "journal", 2);
    let f = Fmu2::new(&u);
    f.init();
    let omega = 7000.0 * std::f64::consts::PI / 30.0;
    let pads: Vec<String> = (1..=5).map(|k| format!("pad_{k}_load")).collect();
    let mut names = vec!["journal_x", "journal_y", "bearing_force_x", "bearing_force_y", "eccentricity"];
    names.extend(["eccentricity_ratio", "attitude_angle", "rotor_angle"]);
    names.extend(pads.iter().map(|s| s.as_str()));
    let at_rest = f.get(&names);
    let (x, y) = (at_rest[0], at_rest[1]);
    assert_eq!(at_rest[4], x.hypot(y));
    assert_eq!(at_rest[5], x.hypot(y) / CP);
    assert_eq!(at_rest[6], y.atan2(x));
    assert_eq!(at_rest[7], 0.0);
    // Massless pads on rigid pivots carry their film force through the pivot, radially: the
    // pad loads add up to the film force on the journal (with the opposite sign).
    let bearing = common::example("five-pad-lbp.json");
    let (mut sx, mut sy) = (0.0, 0.0);
    for (k, pad) in bearing.pads.iter().enumerate() {
        sx += at_rest[8 + k] * pad.pivot_angle.cos();
        sy += at_rest[8 + k] * pad.pivot_angle.sin();
    }
    let residual = (sx + at_rest[2]).hypot(sy + at_rest[3]);
    println!("pad loads vs film force at the equilibrium: |sum L e + F| = {residual:.3e} N of {LOAD} N");
    assert!(residual < 1e-6 * LOAD, "{residual:e}");
    let t = 0.01;
    run(&f, 0.0, t / 10.0, 10, &["rotor_angle"]);
    let angle = f.get(&["rotor_angle"])[0];
    assert!((angle - omega * t).abs() < 1e-9 * omega * t, "rotor angle {angle} after {t} s at {omega} rad/s");

    let u3 = unpack("five-pad-lbp.json", "journal", 3);
    let g = Fmu3::new(&u3);
    g.init();
    let loads = g.get("pad_load", 5);
    assert_eq!(loads, at_rest[8..13].to_vec(), "FMI 3 array equals the FMI 2 scalars");
}

#[test]
fn a_failed_directional_derivative_leaves_the_inputs_as_they_were() {
    let u = unpack("five-pad-lbp.json", "bearing", 2);
    let f = Fmu2::new(&u);
    f.init();
    // At the speed limit a central difference in the speed steps past it and fails.
    let limit = 200.0 / (0.1016 / 2.0);
    assert_eq!(f.set("speed", limit), OK, "{}", f.messages());
    let before = f.get(&["speed", "bearing_force_x", "bearing_force_y"]);
    let dd: libloading::Symbol<
        unsafe extern "C" fn(
            *mut std::ffi::c_void,
            *const u32,
            usize,
            *const u32,
            usize,
            *const f64,
            *mut f64,
        ) -> c_int,
    > = f.sym("fmi2GetDirectionalDerivative");
    let (fx, w) = (common::vr_of(&u.xml, "bearing_force_x"), common::vr_of(&u.xml, "speed"));
    let mut d = f64::NAN;
    assert_eq!(unsafe { dd(f.c, &fx, 1, &w, 1, &1.0, &mut d) }, ERROR, "{}", f.messages());
    assert_eq!(f.get(&["speed", "bearing_force_x", "bearing_force_y"]), before);
}

// Issue 21: what the standard allows must work, what no bearing can be must be refused.

type Ptr = *mut std::ffi::c_void;
type SetReal2 = unsafe extern "C" fn(Ptr, *const u32, usize, *const f64) -> c_int;
type SetInt2 = unsafe extern "C" fn(Ptr, *const u32, usize, *const c_int) -> c_int;
type Bools2 = unsafe extern "C" fn(Ptr, *const u32, usize, *mut c_int) -> c_int;
type Derivatives2 = unsafe extern "C" fn(Ptr, *const u32, usize, *const c_int, *const f64) -> c_int;
type SetF3 = unsafe extern "C" fn(Ptr, *const u32, usize, *const f64, usize) -> c_int;
type SetI64 = unsafe extern "C" fn(Ptr, *const u32, usize, *const i64, usize) -> c_int;
type Empty3 = unsafe extern "C" fn(Ptr, *const u32, usize, *mut u8, usize) -> c_int;
type State3 = unsafe extern "C" fn(Ptr, *mut Ptr) -> c_int;
type Enter3 = unsafe extern "C" fn(Ptr, bool, f64, f64, bool, f64) -> c_int;

/// The min and max modelDescription.xml declares for variable `name` (FMI 2 or 3).
fn declared(xml: &str, name: &str) -> (Option<f64>, Option<f64>) {
    let at = xml.find(&format!(" name=\"{name}\"")).unwrap_or_else(|| panic!("{name} not in the description"));
    let rest = &xml[at + 1..];
    let end = rest.find(" name=\"").unwrap_or(rest.len());
    let element = &rest[..end];
    let attr = |key: &str| {
        element.find(&format!(" {key}=\"")).map(|i| {
            let v = &element[i + key.len() + 3..];
            v[..v.find('"').unwrap()].parse::<f64>().unwrap()
        })
    };
    (attr("min"), attr("max"))
}

/// FMI 2 GetFMUstate in Instantiated, the state it holds (the parameters and the experiment,
/// nothing built yet), and fmi2SetRealInputDerivatives in Instantiated.
#[test]
fn fmi2_allows_get_fmu_state_and_input_derivatives_before_initialisation() {
    let u = unpack("five-pad-lbp.json", "journal", 2);
    let h = 2e-4;
    let speed = common::vr_of(&u.xml, "speed");
    let reference = {
        // The derivative given in initialization mode, where it was allowed before.
        let f = Fmu2::new(&u);
        assert_eq!(f.set("unbalance", 3e-4), OK);
        assert_eq!(f.setup(None, 0.0, None), OK);
        assert_eq!(f.call0("fmi2EnterInitializationMode"), OK);
        let der: libloading::Symbol<Derivatives2> = f.sym("fmi2SetRealInputDerivatives");
        assert_eq!(unsafe { der(f.c, &speed, 1, &1, &2000.0) }, OK, "{}", f.messages());
        assert_eq!(f.call0("fmi2ExitInitializationMode"), OK);
        run(&f, 0.0, h, 6, &WATCH)
    };
    let f = Fmu2::new(&u);
    assert_eq!(f.set("unbalance", 3e-4), OK);
    assert_eq!(f.setup(None, 0.0, Some(4.0 * h)), OK);
    let (status, before) = f.try_get_state();
    assert_eq!(status, OK, "GetFMUstate in Instantiated: {}", f.messages());
    // Changed after the save: the restore takes it back, with the stop time set up before.
    assert_eq!(f.set_many(&["unbalance", "viscosity"], &[1e-3, 0.01]), OK);
    assert_eq!(f.setup(None, 0.0, None), OK);
    f.set_state(before);
    let der: libloading::Symbol<Derivatives2> = f.sym("fmi2SetRealInputDerivatives");
    assert_eq!(unsafe { der(f.c, &speed, 1, &1, &2000.0) }, OK, "in Instantiated: {}", f.messages());
    assert_eq!(f.call0("fmi2EnterInitializationMode"), OK, "{}", f.messages());
    assert_eq!(f.call0("fmi2ExitInitializationMode"), OK, "{}", f.messages());
    assert_eq!(f.get(&["unbalance", "viscosity"]), vec![3e-4, 0.0067]);
    // The speed ramps from the start, as when the derivative is given after initialisation.
    assert_eq!(run(&f, 0.0, h, 4, &WATCH), reference[..4].to_vec());
    assert_eq!(f.step(4.0 * h, h), ERROR, "the stop time of the restored experiment");
    assert!(f.messages().contains("passes the stop time"), "{}", f.messages());
    // The saved state also restores the instance to Instantiated after stepping.
    f.set_state(before);
    f.free_state(before);
    assert_eq!(f.call0("fmi2EnterInitializationMode"), OK, "{}", f.messages());
    assert_eq!(f.call0("fmi2ExitInitializationMode"), OK, "{}", f.messages());
    assert_eq!(f.get(&["unbalance"]), vec![3e-4]);
}

/// FMI 2 input derivatives of the journal velocity: the bearing coupling takes them (the
/// journal's acceleration over the step: it then ends at x + v h + a h²/2, where the forces
/// differ from the journal moving on at v), the journal coupling refuses them by name.
#[test]
fn fmi2_journal_velocity_derivatives_accelerate_the_bearing_fmus_journal() {
    let u = unpack("five-pad-lbp.json", "bearing", 2);
    let vx = common::vr_of(&u.xml, "journal_vx");
    let h = 1e-4;
    let forces = |acceleration: Option<f64>| {
        let f = Fmu2::new(&u);
        assert_eq!(f.setup(None, 0.0, None), OK);
        assert_eq!(f.call0("fmi2EnterInitializationMode"), OK);
        assert_eq!(f.call0("fmi2ExitInitializationMode"), OK);
        if let Some(a) = acceleration {
            let der: libloading::Symbol<Derivatives2> = f.sym("fmi2SetRealInputDerivatives");
            assert_eq!(unsafe { der(f.c, &vx, 1, &1, &a) }, OK, "{}", f.messages());
        }
        assert_eq!(f.step(0.0, h), OK, "{}", f.messages());
        f.get(&["bearing_force_x", "bearing_force_y"])
    };
    let (held, accelerated) = (forces(None), forces(Some(50.0)));
    assert_ne!(held, accelerated, "the acceleration changed nothing");
    assert_eq!(forces(Some(0.0)), held, "a zero derivative is the held velocity");
    let u = unpack("five-pad-lbp.json", "journal", 2);
    let f = Fmu2::new(&u);
    let speed = common::vr_of(&u.xml, "speed");
    let der: libloading::Symbol<Derivatives2> = f.sym("fmi2SetRealInputDerivatives");
    assert_eq!(unsafe { der(f.c, &speed, 1, &1, &10.0) }, OK, "{}", f.messages());
    let ext = common::vr_of(&u.xml, "external_force_x");
    assert_eq!(unsafe { der(f.c, &ext, 1, &1, &10.0) }, ERROR);
    assert!(f.messages().contains("only the speed input"), "{}", f.messages());
}

/// FMI 3: getters in Instantiated return the start values (and what the start makes of them),
/// GetFMUState in Instantiated; GetFMUState stays refused in the error state (FMI 3 allows only
/// getters, SetFMUState, Reset and FreeInstance there).
#[test]
fn fmi3_getters_and_get_fmu_state_work_in_instantiated() {
    let u = unpack("five-pad-lbp.json", "journal", 3);
    let f = Fmu3::new(&u);
    let start = |name: &str| {
        let at = u.xml.find(&format!(" name=\"{name}\"")).unwrap();
        let rest = &u.xml[at..];
        let i = rest.find(" start=\"").unwrap() + 8;
        rest[i..i + rest[i..].find('"').unwrap()].parse::<f64>().unwrap()
    };
    assert_eq!(f.get("speed", 1), vec![start("speed")], "{}", f.messages());
    assert_eq!(f.get("viscosity", 1), vec![start("viscosity")]);
    assert_eq!(f.get_i64("model"), (OK, 1));
    assert_eq!(f.set("unbalance", 2e-4), OK);
    assert_eq!(f.get("unbalance", 1), vec![2e-4], "the current value, once set");
    assert_eq!(f.get("time", 1), vec![0.0]);
    // An output: what the start values make (the static equilibrium), as after initialisation.
    let early = f.get("bearing_force_x", 1)[0];
    let get_state: libloading::Symbol<State3> = f.sym("fmi3GetFMUState");
    let set_state: libloading::Symbol<unsafe extern "C" fn(Ptr, Ptr) -> c_int> = f.sym("fmi3SetFMUState");
    let free_state: libloading::Symbol<State3> = f.sym("fmi3FreeFMUState");
    let mut s: Ptr = std::ptr::null_mut();
    assert_eq!(unsafe { get_state(f.c, &mut s) }, OK, "GetFMUState in Instantiated: {}", f.messages());
    assert_eq!(f.set("unbalance", 5e-4), OK);
    assert_eq!(unsafe { set_state(f.c, s) }, OK, "{}", f.messages());
    assert_eq!(f.get("unbalance", 1), vec![2e-4]);
    f.init();
    assert_eq!(f.get("bearing_force_x", 1)[0], early);
    assert!((early + LOAD).abs() < 1e-6 * LOAD, "{early}");
    // The error state: GetFMUState is refused, a getter and restoring the saved state are not.
    let (status, _, _) = f.step(0.5, 1e-4);
    assert_eq!(status, ERROR);
    let mut t: Ptr = std::ptr::null_mut();
    assert_eq!(unsafe { get_state(f.c, &mut t) }, ERROR, "FMI 3 has no GetFMUState in the error state");
    assert_eq!(f.get("unbalance", 1), vec![2e-4]);
    assert_eq!(unsafe { set_state(f.c, s) }, OK, "{}", f.messages());
    assert_eq!(unsafe { free_state(f.c, &mut s) }, OK);
    f.init();
    assert_eq!(f.step(0.0, 1e-4).0, OK, "{}", f.messages());
}

/// An empty request (nvr = 0) is refused where the call is not allowed, like any other.
#[test]
fn zero_length_requests_follow_the_state_machine() {
    let u = unpack("five-pad-lbp.json", "journal", 2);
    let f = Fmu2::new(&u);
    let get_b: libloading::Symbol<Bools2> = f.sym("fmi2GetBoolean");
    let set_b: libloading::Symbol<Bools2> = f.sym("fmi2SetBoolean");
    let get_r: libloading::Symbol<unsafe extern "C" fn(Ptr, *const u32, usize, *mut f64) -> c_int> =
        f.sym("fmi2GetReal");
    let none = std::ptr::null_mut();
    assert_eq!(unsafe { set_b(f.c, std::ptr::null(), 0, none) }, OK, "SetBoolean in Instantiated");
    assert_eq!(unsafe { get_b(f.c, std::ptr::null(), 0, none) }, ERROR, "FMI 2: no getter in Instantiated");
    assert!(f.messages().contains("fmi2GetBoolean is not allowed in the Instantiated state"), "{}", f.messages());
    let f = Fmu2::new(&u);
    f.init();
    assert_eq!(unsafe { get_b(f.c, std::ptr::null(), 0, none) }, OK);
    assert_eq!(unsafe { get_r(f.c, std::ptr::null(), 0, std::ptr::null_mut()) }, OK);
    assert_eq!(f.call0("fmi2Terminate"), OK);
    assert_eq!(unsafe { get_b(f.c, std::ptr::null(), 0, none) }, OK, "getters after Terminate");
    assert_eq!(unsafe { set_b(f.c, std::ptr::null(), 0, none) }, ERROR, "no setter after Terminate");
    let set_r: libloading::Symbol<SetReal2> = f.sym("fmi2SetReal");
    type Strings2 = unsafe extern "C" fn(Ptr, *const u32, usize, *const *const std::ffi::c_char) -> c_int;
    let set_s: libloading::Symbol<Strings2> = f.sym("fmi2SetString");
    let f = Fmu2::new(&u);
    f.init();
    assert_eq!(unsafe { set_s(f.c, std::ptr::null(), 0, std::ptr::null()) }, OK, "SetString while stepping");
    assert_eq!(f.call0("fmi2Terminate"), OK);
    assert_eq!(unsafe { set_s(f.c, std::ptr::null(), 0, std::ptr::null()) }, ERROR, "no SetString after Terminate");
    let f = Fmu2::new(&u);
    f.init();
    assert_eq!(f.call0("fmi2Terminate"), OK);
    assert_eq!(unsafe { set_r(f.c, std::ptr::null(), 0, std::ptr::null()) }, ERROR);

    let u3 = unpack("five-pad-lbp.json", "journal", 3);
    let g = Fmu3::new(&u3);
    let get_b3: libloading::Symbol<Empty3> = g.sym("fmi3GetBoolean");
    let set_b3: libloading::Symbol<Empty3> = g.sym("fmi3SetBoolean");
    let set_f32: libloading::Symbol<Empty3> = g.sym("fmi3SetFloat32");
    let p = std::ptr::null_mut();
    assert_eq!(unsafe { get_b3(g.c, std::ptr::null(), 0, p, 0) }, OK, "FMI 3 getters in Instantiated");
    g.init();
    assert_eq!(unsafe { set_f32(g.c, std::ptr::null(), 0, p, 0) }, OK);
    assert_eq!(g.call0("fmi3Terminate"), OK);
    assert_eq!(unsafe { get_b3(g.c, std::ptr::null(), 0, p, 0) }, OK);
    assert_eq!(unsafe { set_b3(g.c, std::ptr::null(), 0, p, 0) }, ERROR, "no setter after Terminate");
    assert!(g.messages().contains("fmi3SetBoolean is not allowed in the Terminated state"), "{}", g.messages());
    let g = Fmu3::new(&u3);
    g.init();
    assert_eq!(g.call0("fmi3Terminate"), OK);
    assert_eq!(unsafe { set_f32(g.c, std::ptr::null(), 0, p, 0) }, ERROR);
}

/// The parameters with bounds, probed exactly on and just past each declared one.
const BOUNDED: [&str; 9] = [
    "static_load_x",
    "journal_mass",
    "unbalance",
    "cross_coupling",
    "viscosity",
    "pivot_stiffness",
    "relative_tolerance",
    "min_film_fraction",
    "speed",
];

#[test]
fn values_on_the_declared_bounds_are_accepted_and_values_past_them_refused() {
    for version in [2, 3] {
        let u = unpack("five-pad-lbp.json", "journal", version);
        let set = |name: &str, v: f64| -> (c_int, String) {
            if version == 2 {
                let f = Fmu2::new(&u);
                (f.set(name, v), f.messages())
            } else {
                let f = Fmu3::new(&u);
                (f.set(name, v), f.messages())
            }
        };
        for name in BOUNDED {
            let (min, max) = declared(&u.xml, name);
            let min = min.unwrap_or_else(|| panic!("{name}: no min"));
            for (v, past) in [(min, min.next_down())].into_iter().chain(max.map(|m| (m, m.next_up()))) {
                let (s, m) = set(name, v);
                assert_eq!(s, OK, "FMI {version}: {name} = {v:e} is on its declared bound: {m}");
                let (s, m) = set(name, past);
                assert_eq!(s, ERROR, "FMI {version}: {name} = {past:e} is past its declared bound");
                assert!(m.contains(&format!("`{name}`")) && m.contains(" to "), "{m}");
            }
        }
        // The values an earlier check refused on their bound, and the new upper bounds.
        for (name, says) in [
            ("viscosity", "1e-4 to 10 Pa.s"),
            ("relative_tolerance", "1e-12 to 0.05"),
            ("min_film_fraction", "0.001 to 0.9"),
        ] {
            let (lo, hi) = declared(&u.xml, name);
            assert!(lo.is_some() && hi.is_some(), "{name}");
            let (_, m) = set(name, hi.unwrap() * 2.0);
            assert!(m.contains(says), "{m}");
        }
        let (lo, hi) = declared(&u.xml, "journal_mass");
        println!(
            "FMI {version}: journal_mass {:e} to {:e} kg, unbalance to {:e} kg m, cross_coupling to {:e} N/m",
            lo.unwrap(),
            hi.unwrap(),
            declared(&u.xml, "unbalance").1.unwrap(),
            declared(&u.xml, "cross_coupling").1.unwrap()
        );
        // The integer work bound.
        let (min, max) = declared(&u.xml, "max_step_evaluations");
        let (min, max) = (min.unwrap() as c_int, max.unwrap() as c_int);
        for (v, ok) in [(min, OK), (min - 1, ERROR), (max, OK), (max + 1, ERROR)] {
            let s = if version == 2 {
                Fmu2::new(&u).set_int("max_step_evaluations", v)
            } else {
                let g = Fmu3::new(&u);
                let vr = common::vr_of(&u.xml, "max_step_evaluations");
                let set32: libloading::Symbol<
                    unsafe extern "C" fn(Ptr, *const u32, usize, *const i32, usize) -> c_int,
                > = g.sym("fmi3SetInt32");
                unsafe { set32(g.c, &vr, 1, &v, 1) }
            };
            assert_eq!(s, ok, "FMI {version}: max_step_evaluations = {v}");
        }
    }
    // On the bounds the bearing still runs: the heaviest lubricant carries the load.
    let u = unpack("five-pad-lbp.json", "journal", 2);
    let f = Fmu2::new(&u);
    let (_, max) = declared(&u.xml, "viscosity");
    assert_eq!(f.set("viscosity", max.unwrap()), OK);
    f.init();
    let force = f.get(&["bearing_force_x", "bearing_force_y", "eccentricity_ratio"]);
    println!("at viscosity {:?} Pa s: film force ({:.3}, {:.3}) N, e/Cp {:.4}", max, force[0], force[1], force[2]);
    assert!((force[0] + LOAD).abs() < 1e-6 * LOAD && force[1].abs() < 1e-6 * LOAD, "{force:?}");
    assert_eq!(f.step(0.0, 1e-4), OK, "{}", f.messages());
}

#[test]
fn a_repeated_value_reference_cannot_hide_an_invalid_value() {
    let u = unpack("five-pad-lbp.json", "journal", 2);
    let f = Fmu2::new(&u);
    let model = common::vr_of(&u.xml, "model");
    let set_i: libloading::Symbol<SetInt2> = f.sym("fmi2SetInteger");
    assert_eq!(unsafe { set_i(f.c, [model, model].as_ptr(), 2, [5, 2].as_ptr()) }, ERROR);
    assert!(f.messages().contains("`model` = 5"), "{}", f.messages());
    let f = Fmu2::new(&u);
    let viscosity = common::vr_of(&u.xml, "viscosity");
    assert_eq!(f.set_vrs(&[viscosity, viscosity], &[-1.0, 0.01]), ERROR);
    assert!(f.messages().contains("`viscosity` = -1"), "{}", f.messages());
    // Valid values, repeated: the last one holds.
    let f = Fmu2::new(&u);
    assert_eq!(unsafe { set_i(f.c, [model, model].as_ptr(), 2, [3, 2].as_ptr()) }, OK);
    f.init();
    assert_eq!(f.get_int("model"), (OK, 2));

    let u3 = unpack("five-pad-lbp.json", "journal", 3);
    let g = Fmu3::new(&u3);
    let model = common::vr_of(&u3.xml, "model");
    let set_l: libloading::Symbol<SetI64> = g.sym("fmi3SetInt64");
    assert_eq!(unsafe { set_l(g.c, [model, model].as_ptr(), 2, [5, 2].as_ptr(), 2) }, ERROR);
    assert!(g.messages().contains("`model` = 5"), "{}", g.messages());
    let g = Fmu3::new(&u3);
    let unbalance = common::vr_of(&u3.xml, "unbalance");
    let set_f: libloading::Symbol<SetF3> = g.sym("fmi3SetFloat64");
    assert_eq!(unsafe { set_f(g.c, [unbalance, unbalance].as_ptr(), 2, [1e300, 1e-4].as_ptr(), 2) }, ERROR);
    assert_eq!(g.get("unbalance", 1), vec![0.0], "a refused call changes nothing");
}

/// A start time of 1e12 s: each step integrates exactly the communication step (the rotor
/// angle, the integral of the speed, measures the time integrated).
#[test]
fn a_late_start_time_integrates_exactly_the_communication_step() {
    let (t0, h, n) = (1e12, 1e-4, 10);
    let u = unpack("five-pad-lbp.json", "journal", 2);
    let f = Fmu2::new(&u);
    assert_eq!(f.setup(None, t0, None), OK);
    assert_eq!(f.call0("fmi2EnterInitializationMode"), OK);
    assert_eq!(f.call0("fmi2ExitInitializationMode"), OK, "{}", f.messages());
    let omega = f.get(&["speed"])[0];
    for k in 0..n {
        assert_eq!(f.step(t0 + k as f64 * h, h), OK, "{}", f.messages());
    }
    let angle = f.get(&["rotor_angle"])[0];
    let expected = omega * n as f64 * h;
    println!("FMI 2 from t = 1e12 s: rotor angle {angle:.9e} rad after {n} steps of {h} s, Ω n h = {expected:.9e}");
    assert!((angle - expected).abs() < 1e-9 * expected, "{angle} vs {expected}");

    let u3 = unpack("five-pad-lbp.json", "journal", 3);
    let g = Fmu3::new(&u3);
    let enter: libloading::Symbol<Enter3> = g.sym("fmi3EnterInitializationMode");
    assert_eq!(unsafe { enter(g.c, false, 0.0, t0, false, 0.0) }, OK);
    assert_eq!(g.call0("fmi3ExitInitializationMode"), OK, "{}", g.messages());
    let mut t = t0;
    for _ in 0..n {
        let (s, _, last) = g.step(t, h);
        assert_eq!(s, OK, "{}", g.messages());
        t = last;
    }
    let angle = g.get("rotor_angle", 1)[0];
    assert!((angle - expected).abs() < 1e-9 * expected, "FMI 3: {angle} vs {expected}");
}

/// The start value of `journal_x` modelDescription.xml declares.
fn before_x(u: &common::fmi::Unpacked) -> f64 {
    let at = u.xml.find(" name=\"journal_x\"").unwrap();
    let rest = &u.xml[at..];
    let i = rest.find(" start=\"").unwrap() + 8;
    rest[i..i + rest[i..].find('"').unwrap()].parse().unwrap()
}

/// The bearing FMU's journal: velocities within the declared bounds, and a position the film
/// cannot carry refused at the setter, after which the instance still answers and restores.
#[test]
fn a_bearing_fmu_refuses_a_journal_no_film_carries_and_stays_readable() {
    let u = unpack("five-pad-lbp.json", "bearing", 2);
    let (lo, hi) = declared(&u.xml, "journal_vx");
    let vmax = hi.expect("journal_vx has a max");
    assert_eq!(lo, Some(-vmax));
    let omega_max = 200.0 / (0.1016 / 2.0);
    assert!((vmax - omega_max * CP).abs() < 1e-12 * vmax, "{vmax}");
    let f = Fmu2::new(&u);
    f.init();
    assert_eq!(f.step(0.0, 1e-4), OK);
    for name in ["journal_vx", "journal_vy"] {
        assert_eq!(f.set(name, vmax), OK, "{name} on its bound: {}", f.messages());
        assert_eq!(f.set(name, -vmax), OK, "{}", f.messages());
        assert_eq!(f.set(name, 0.0), OK);
    }
    let saved = f.get_state();
    let before = f.get(&["journal_x", "journal_y", "bearing_force_x", "bearing_force_y"]);
    assert_eq!(f.set("journal_vx", vmax.next_up()), ERROR);
    assert!(f.messages().contains("`journal_vx`") && f.messages().contains("200 m/s"), "{}", f.messages());
    f.set_state(saved);
    assert_eq!(f.set("journal_vy", -1e5), ERROR, "-1e5 m/s gave 2.8e13 Pa with OK");
    f.set_state(saved);
    // Two pad clearances: no film carries the journal there.
    assert_eq!(f.set("journal_x", 2.0 * CP), ERROR);
    assert!(f.messages().contains("journal_x") && f.messages().contains("cannot carry"), "{}", f.messages());
    assert_eq!(f.get(&["journal_x", "journal_y", "bearing_force_x", "bearing_force_y"]), before, "unchanged");
    let (status, in_error) = f.try_get_state();
    assert_eq!(status, OK, "GetFMUstate after the refusal: {}", f.messages());
    f.set_state(in_error);
    f.free_state(in_error);
    assert_eq!(f.step(1e-4, 1e-4), OK, "{}", f.messages());
    f.free_state(saved);
    // Given before initialisation (nothing to evaluate it on yet), it is refused by
    // ExitInitializationMode, by name, and the instance still answers and restores.
    let f = Fmu2::new(&u);
    let start = f.set("journal_x", 2.0 * CP);
    assert_eq!(start, OK, "{}", f.messages());
    assert_eq!(f.setup(None, 0.0, None), OK);
    assert_eq!(f.call0("fmi2EnterInitializationMode"), OK);
    assert_eq!(f.call0("fmi2ExitInitializationMode"), ERROR);
    assert!(
        f.messages().contains("journal_x = 0.000224 m") && f.messages().contains("cannot carry"),
        "{}",
        f.messages()
    );
    assert_eq!(f.get(&["journal_x"]), vec![before_x(&u)], "back at the start's journal");
    let (status, in_error) = f.try_get_state();
    assert_eq!(status, OK, "{}", f.messages());
    f.set_state(in_error);
    f.free_state(in_error);
    assert_eq!(f.call0("fmi2ExitInitializationMode"), OK, "{}", f.messages());
    assert_eq!(f.step(0.0, 1e-4), OK, "{}", f.messages());

    let u3 = unpack("five-pad-lbp.json", "bearing", 3);
    let g = Fmu3::new(&u3);
    g.init();
    let get_state: libloading::Symbol<State3> = g.sym("fmi3GetFMUState");
    let set_state: libloading::Symbol<unsafe extern "C" fn(Ptr, Ptr) -> c_int> = g.sym("fmi3SetFMUState");
    let mut s: Ptr = std::ptr::null_mut();
    assert_eq!(unsafe { get_state(g.c, &mut s) }, OK);
    assert_eq!(g.set("journal_vy", vmax), OK, "{}", g.messages());
    assert_eq!(g.set("journal_vy", vmax.next_up()), ERROR);
    assert_eq!(unsafe { set_state(g.c, s) }, OK);
    let force = g.get("bearing_force_x", 1);
    assert_eq!(g.set("journal_y", -2.0 * CP), ERROR);
    assert!(g.messages().contains("cannot carry"), "{}", g.messages());
    assert_eq!(g.get("bearing_force_x", 1), force, "getters answer after the refusal");
    assert_eq!(unsafe { set_state(g.c, s) }, OK, "{}", g.messages());
    assert_eq!(g.step(0.0, 1e-4).0, OK, "{}", g.messages());
    let free: libloading::Symbol<State3> = g.sym("fmi3FreeFMUState");
    assert_eq!(unsafe { free(g.c, &mut s) }, OK);
}

// Issue 21, second part: a wall-clock budget per doStep, and deserialised states checked
// against the model they belong to.

/// Set `max_step_evaluations` of an FMI 3 instance (an Int32).
fn set_evaluations3(g: &Fmu3, v: i32) -> c_int {
    let vr = common::vr_of(&g.u.xml, "max_step_evaluations");
    let set32: libloading::Symbol<unsafe extern "C" fn(Ptr, *const u32, usize, *const i32, usize) -> c_int> =
        g.sym("fmi3SetInt32");
    unsafe { set32(g.c, &vr, 1, &v, 1) }
}

/// A stiff step (a large unbalance, a 10 ms communication step) under a wall-clock budget of
/// 0.05 s ends with Discard at the last accepted internal step, within the budget + 20 % + one
/// internal step (measured: the time of the same step limited to 10 evaluations, a Jacobian and
/// up to three internal steps); the instance stays readable, saves its state, and continues
/// from a state saved before the step with steps short enough for the budget (this start is
/// stiff at once: 0.05 s reach about 8 µs of it).
#[test]
fn a_wall_clock_budget_ends_a_stiff_step_with_discard_at_the_last_good_state() {
    use std::time::Instant;
    let (budget, unbalance, h) = (0.05, 0.35, 1e-2);
    let names = ["journal_x", "journal_y", "bearing_force_x", "bearing_force_y", "min_film_thickness"];
    let u = unpack("five-pad-lbp.json", "journal", 2);
    let mut best = f64::INFINITY;
    let (lo, hi) = declared(&u.xml, "max_step_seconds");
    assert_eq!((lo, hi), (Some(1e-3), Some(1e6)), "declared bounds");
    assert!(u.xml.contains("max_step_seconds") && u.xml.contains("wall-clock"));
    // One internal step (with its Jacobian) of this run, bounded from above. Wall times are the
    // least of three runs: the other tests share the two cores, and a run the scheduler
    // interrupts measures the machine, not the budget.
    let internal = (0..3)
        .map(|_| {
            let f = Fmu2::new(&u);
            assert_eq!(f.set("unbalance", unbalance), OK);
            assert_eq!(f.set_int("max_step_evaluations", 10), OK);
            f.init();
            let t0 = Instant::now();
            assert_eq!(f.step(0.0, h), DISCARD, "{}", f.messages());
            t0.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min);
    for (version, attempt) in [2, 3].into_iter().flat_map(|v| (0..3).map(move |a| (v, a))) {
        let u = unpack("five-pad-lbp.json", "journal", version);
        let (status, elapsed, last, terminated, messages);
        let outputs: Vec<f64>;
        if version == 2 {
            let f = Fmu2::new(&u);
            assert_eq!(f.set("unbalance", unbalance), OK);
            // The clock, not the count, ends the step.
            assert_eq!(f.set_int("max_step_evaluations", 100_000_000), OK);
            assert_eq!(f.set("max_step_seconds", budget), OK, "{}", f.messages());
            f.init();
            assert_eq!(f.get(&["max_step_seconds"]), vec![budget]);
            let saved = f.get_state();
            let t0 = Instant::now();
            status = f.step(0.0, h);
            elapsed = t0.elapsed().as_secs_f64();
            messages = f.messages();
            last = f.last_successful_time();
            terminated = f.terminated();
            outputs = f.get(&names);
            let (s, after) = f.try_get_state();
            assert_eq!(s, OK, "GetFMUstate after the discard: {}", f.messages());
            f.free_state(after);
            // Continue from the state saved before, with short steps.
            f.set_state(saved);
            f.free_state(saved);
            for k in 0..3 {
                assert_eq!(f.step(k as f64 * 1e-6, 1e-6), OK, "FMI 2 short step {k}: {}", f.messages());
            }
        } else {
            let g = Fmu3::new(&u);
            assert_eq!(g.set("unbalance", unbalance), OK);
            assert_eq!(set_evaluations3(&g, 100_000_000), OK);
            assert_eq!(g.set("max_step_seconds", budget), OK, "{}", g.messages());
            g.init();
            let get_state: libloading::Symbol<State3> = g.sym("fmi3GetFMUState");
            let set_state: libloading::Symbol<unsafe extern "C" fn(Ptr, Ptr) -> c_int> = g.sym("fmi3SetFMUState");
            let free: libloading::Symbol<State3> = g.sym("fmi3FreeFMUState");
            let mut saved: Ptr = std::ptr::null_mut();
            assert_eq!(unsafe { get_state(g.c, &mut saved) }, OK);
            let t0 = Instant::now();
            let (s, term, l) = g.step(0.0, h);
            elapsed = t0.elapsed().as_secs_f64();
            (status, terminated, last) = (s, term, l);
            messages = g.messages();
            outputs = names.iter().map(|n| g.get(n, 1)[0]).collect();
            let mut after: Ptr = std::ptr::null_mut();
            assert_eq!(unsafe { get_state(g.c, &mut after) }, OK, "GetFMUState after the discard: {}", g.messages());
            assert_eq!(unsafe { free(g.c, &mut after) }, OK);
            assert_eq!(unsafe { set_state(g.c, saved) }, OK, "{}", g.messages());
            assert_eq!(unsafe { free(g.c, &mut saved) }, OK);
            for k in 0..3 {
                let (s, _, _) = g.step(k as f64 * 1e-6, 1e-6);
                assert_eq!(s, OK, "FMI 3 short step {k}: {}", g.messages());
            }
        }
        if attempt == 0 {
            best = f64::INFINITY;
        }
        best = best.min(elapsed);
        println!(
            "FMI {version}, run {attempt}: a 10 ms step at unbalance {unbalance} kg m under a budget of {budget} s: \
             status {status} after {elapsed:.4} s (bound {:.4} s: budget + 20 %; one internal step takes at most \
             {internal:.4} s), stopped at t = {last:e} s",
            1.2 * budget
        );
        assert_eq!(status, DISCARD, "FMI {version}: {messages}");
        assert!(messages.contains("wall-clock budget of 0.05 s"), "FMI {version}: {messages}");
        assert!(!terminated, "FMI {version}: the budget does not end the simulation");
        assert!(last > 0.0 && last < h, "FMI {version}: lastSuccessfulTime {last}");
        // The acceptance: no step past its budget by more than 20 % (an integrator step past the
        // deadline is abandoned mid-way, so one film evaluation is the most it can overrun).
        if attempt == 2 {
            assert!(best <= 1.2 * budget, "FMI {version}: the step ran {best} s at least (internal step {internal} s)");
        }
        assert!(outputs.iter().all(|v| v.is_finite()) && outputs[4] > 0.0, "{outputs:?}");
    }
}

/// Serialise a journal FMU's state (after a few steps, so that it holds the integrator's
/// memory), as JSON.
fn saved_json(f: &Fmu2, steps: usize) -> serde_json::Value {
    for k in 0..steps {
        assert_eq!(f.step(k as f64 * 2e-4, 2e-4), OK, "{}", f.messages());
    }
    let s = f.get_state();
    let bytes = f.serialize(s);
    f.free_state(s);
    serde_json::from_slice(&bytes).unwrap()
}

/// A deserialised state whose fields disagree with the model is refused by name (FMI 2 and 3):
/// a rigid pivot's deflection and rate, the integrator memory's stored outputs, slopes and
/// first stage, a journal outside the clearance; the instance answers and restores after.
#[test]
fn a_deserialised_state_is_checked_against_the_model_it_belongs_to() {
    let u = unpack("five-pad-lbp.json", "journal", 2);
    let f = Fmu2::new(&u);
    assert_eq!(f.set("unbalance", 3e-4), OK);
    f.init();
    let json = saved_json(&f, 5);
    assert!(json.pointer("/snapshot/state/lookahead/end/outputs/1").is_some(), "the state holds the memory");
    let fy = json.pointer("/snapshot/state/lookahead/end/outputs/1").unwrap().as_f64().unwrap();
    let cases = [
        ("/snapshot/state/pads/2/pivot", serde_json::json!(-1.0), "`state.pads[2].pivot`"),
        ("/snapshot/state/pads/2/pivot_rate", serde_json::json!(7.0), "`state.pads[2].pivot_rate`"),
        ("/snapshot/state/lookahead/end/outputs/1", serde_json::json!(1e307), "`state.lookahead.end.outputs[1]`"),
        ("/snapshot/state/lookahead/start/outputs/1", serde_json::json!(1e307), "`state.lookahead.start.outputs[1]`"),
        (
            "/snapshot/state/lookahead/end/outputs/1",
            serde_json::json!(fy * (1.0 + 1e-4)),
            "`state.lookahead.end.outputs[1]`",
        ),
        ("/snapshot/state/lookahead/end/outputs/9", serde_json::json!(-1.0), "`state.lookahead.end.outputs[9]`"),
        (
            "/snapshot/state/lookahead/end/output_slopes/0",
            serde_json::json!(1e300),
            "`state.lookahead.end.output_slopes[0]`",
        ),
        (
            "/snapshot/state/lookahead/start/output_slopes/1",
            serde_json::json!(-9.2e18),
            "`state.lookahead.start.output_slopes[1]`",
        ),
        ("/snapshot/state/lookahead/f_end/3", serde_json::json!(7.0), "`state.lookahead.f_end[3]`"),
        (
            "/snapshot/state/lookahead/output_jacobian/1",
            serde_json::json!(1e300),
            "`state.lookahead.end.output_slopes[1]`",
        ),
        ("/snapshot/state/journal/0", serde_json::json!(2.0 * CP), "`state.journal, state.pads`"),
        ("/snapshot/state/pads/0/tilt", serde_json::json!(7.0), "`state.journal, state.pads`"),
    ];
    let reference = f.get(&WATCH);
    for version in [2, 3] {
        let u = unpack("five-pad-lbp.json", "journal", version);
        for (path, value, says) in &cases {
            let mut bad = json.clone();
            *bad.pointer_mut(path).unwrap_or_else(|| panic!("{path}")) = value.clone();
            if version == 3 {
                // The same state as an FMI 3 one: its GUID (instantiation token) is the FMU's.
                bad["guid"] = serde_json::json!(common::guid_of(&u.xml));
            }
            let bytes = serde_json::to_vec(&bad).unwrap();
            let (status, messages) = if version == 2 {
                let g = Fmu2::new(&u);
                assert_eq!(g.set("unbalance", 3e-4), OK);
                g.init();
                let (s, state) = g.deserialize(&bytes);
                let s = if s == OK {
                    let s = g.try_set_state(state);
                    g.free_state(state);
                    s
                } else {
                    s
                };
                // Still readable, and a good state restores.
                assert_eq!(g.get_status(&["journal_x"]).0, OK, "{}", g.messages());
                let (s2, good) = g.deserialize(&serde_json::to_vec(&json).unwrap());
                assert_eq!(s2, OK, "{}", g.messages());
                g.set_state(good);
                g.free_state(good);
                assert_eq!(g.get(&WATCH), reference, "the unmutated state restores as saved");
                (s, g.messages())
            } else {
                let g = Fmu3::new(&u);
                assert_eq!(g.set("unbalance", 3e-4), OK);
                g.init();
                type De3 = unsafe extern "C" fn(Ptr, *const u8, usize, *mut Ptr) -> c_int;
                let de: libloading::Symbol<De3> = g.sym("fmi3DeserializeFMUState");
                let set: libloading::Symbol<unsafe extern "C" fn(Ptr, Ptr) -> c_int> = g.sym("fmi3SetFMUState");
                let free: libloading::Symbol<State3> = g.sym("fmi3FreeFMUState");
                let mut st: Ptr = std::ptr::null_mut();
                let mut s = unsafe { de(g.c, bytes.as_ptr(), bytes.len(), &mut st) };
                if s == OK {
                    s = unsafe { set(g.c, st) };
                    assert_eq!(unsafe { free(g.c, &mut st) }, OK);
                }
                assert!(g.get("journal_x", 1)[0].is_finite(), "still readable");
                (s, g.messages())
            };
            assert_eq!(status, ERROR, "FMI {version}: {path} = {value} was accepted");
            assert!(messages.contains(says), "FMI {version}: {path}: {messages}");
        }
    }
}

/// A massless (condensed) rate in a deserialised state is a warm start, never a value: ±9.2e18
/// rad/s on any pad is replaced by the rate its constraint gives, with or without the
/// integrator's memory (Dormand–Prince keeps none), and the outputs are those of the unmutated
/// state. (On an unloaded pad such a warm start is on the loaded branch, and the constraint's
/// search stopped where the pad unloads, near it: the flows came back as 1e14 m³/s.)
#[test]
fn a_deserialised_massless_rate_is_solved_not_trusted() {
    let flows = ["outlet_flow", "inlet_flow", "side_flow", "power_loss", "bearing_force_x", "bearing_force_y"];
    let u2 = unpack("five-pad-lbp.json", "journal", 2);
    for (version, integrator) in [(2, 1), (2, 2), (3, 2)] {
        let u = unpack("five-pad-lbp.json", "journal", version);
        let f = Fmu2::new(&u2);
        assert_eq!(f.set("unbalance", 3e-4), OK);
        assert_eq!(f.set_int("integrator", integrator), OK);
        f.init();
        let json = saved_json(&f, 5);
        let expected = f.get(&flows);
        assert_eq!(json.pointer("/snapshot/state/lookahead").unwrap().is_null(), integrator == 2);
        let g2 = (version == 2).then(|| Fmu2::new(&u));
        let g3 = (version == 3).then(|| Fmu3::new(&u));
        if let Some(g2) = &g2 {
            assert_eq!(g2.set("unbalance", 3e-4), OK);
            assert_eq!(g2.set_int("integrator", integrator), OK);
            g2.init();
        }
        if let Some(g3) = &g3 {
            assert_eq!(g3.set("unbalance", 3e-4), OK);
            assert_eq!(g3.set_i64("integrator", integrator as i64), OK);
            g3.init();
        }
        for pad in 0..5 {
            for rate in [9.2e18, -9.2e18] {
                let mut bad = json.clone();
                *bad.pointer_mut(&format!("/snapshot/state/pads/{pad}/tilt_rate")).unwrap() = serde_json::json!(rate);
                if version == 3 {
                    bad["guid"] = serde_json::json!(common::guid_of(&u.xml));
                }
                let bytes = serde_json::to_vec(&bad).unwrap();
                let got: Vec<f64> = if let Some(g2) = &g2 {
                    let (s, state) = g2.deserialize(&bytes);
                    assert_eq!(s, OK, "{}", g2.messages());
                    g2.set_state(state);
                    g2.free_state(state);
                    g2.get(&flows)
                } else {
                    let g3 = g3.as_ref().expect("FMI 3");
                    g3.deserialize_state(&bytes);
                    flows.iter().map(|n| g3.get(n, 1)[0]).collect()
                };
                for (x, y) in got.iter().zip(&expected) {
                    assert!(
                        (x - y).abs() <= 1e-6 * y.abs(),
                        "FMI {version}, integrator {integrator}, pad {pad} tilt_rate {rate:e}: {got:?} vs {expected:?}"
                    );
                }
            }
        }
        if let Some(g2) = &g2 {
            // The rate it continues from is the solved one: the next step as from the original.
            assert_eq!(g2.step(1e-3, 2e-4), OK, "{}", g2.messages());
            assert_eq!(f.step(1e-3, 2e-4), OK);
            let (a, b) = (g2.get(&WATCH), f.get(&WATCH));
            for (x, y) in a.iter().zip(&b) {
                assert!((x - y).abs() <= 1e-6 * y.abs().max(1e-9), "after a step: {a:?} vs {b:?}");
            }
        }
    }
}

/// A bearing FMU's journal velocity in a deserialised state has the bounds of its inputs.
#[test]
fn a_bearing_fmu_state_s_journal_velocity_is_bounded_like_its_input() {
    for version in [2, 3] {
        let u = unpack("five-pad-lbp.json", "bearing", version);
        let bytes = if version == 2 {
            let f = Fmu2::new(&u);
            f.init();
            assert_eq!(f.step(0.0, 1e-4), OK);
            let s = f.get_state();
            let b = f.serialize(s);
            f.free_state(s);
            b
        } else {
            let g = Fmu3::new(&u);
            g.init();
            assert_eq!(g.step(0.0, 1e-4).0, OK);
            g.serialize_state()
        };
        let mut json: serde_json::Value = serde_json::from_slice(&bytes).unwrap();
        *json.pointer_mut("/snapshot/state/journal/3").unwrap() = serde_json::json!(-1e5);
        let bytes = serde_json::to_vec(&json).unwrap();
        let messages = if version == 2 {
            let f = Fmu2::new(&u);
            f.init();
            assert_eq!(f.deserialize(&bytes).0, ERROR);
            f.messages()
        } else {
            let g = Fmu3::new(&u);
            g.init();
            type De3 = unsafe extern "C" fn(Ptr, *const u8, usize, *mut Ptr) -> c_int;
            let de: libloading::Symbol<De3> = g.sym("fmi3DeserializeFMUState");
            let mut st: Ptr = std::ptr::null_mut();
            assert_eq!(unsafe { de(g.c, bytes.as_ptr(), bytes.len(), &mut st) }, ERROR);
            g.messages()
        };
        assert!(messages.contains("`state.journal[3]` = -100000") && messages.contains("200 m/s"), "{messages}");
    }
}

/// A state saved in the error state (FMI 2) right after an input was set, before anything used
/// it: it restores, and continues as the run that took the input without the error.
#[test]
fn a_state_saved_in_the_error_state_with_a_pending_input_restores() {
    let u = unpack("five-pad-lbp.json", "journal", 2);
    let h = 2e-4;
    let reference = {
        let f = Fmu2::new(&u);
        f.init();
        run(&f, 0.0, h, 3, &WATCH);
        assert_eq!(f.set("speed", 800.0), OK);
        run(&f, 3.0 * h, h, 3, &WATCH)
    };
    let f = Fmu2::new(&u);
    f.init();
    run(&f, 0.0, h, 3, &WATCH);
    assert_eq!(f.set("speed", 800.0), OK);
    assert_eq!(f.step(0.5, h), ERROR, "a step from the wrong time");
    let (status, s) = f.try_get_state();
    assert_eq!(status, OK, "{}", f.messages());
    assert_eq!(f.try_set_state(s), OK, "{}", f.messages());
    f.free_state(s);
    assert_eq!(run(&f, 3.0 * h, h, 3, &WATCH), reference);
}
