//! The FMU through a minimal host of our own (libloading): the exported symbols, the FMI 2 and
//! FMI 3 life cycles, agreement with `tiltpad simulate`, state get/set/serialise, independent
//! instances on threads, early termination, wrong calls, and directional derivatives.

mod common;

use common::fmi::{DISCARD, ERROR, Fmu2, Fmu3, OK, unpack};
use libloading::Symbol;
use std::ffi::{CString, c_char, c_int, c_void};
use std::path::Path;

const FMI2: [&str; 44] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
    "fmi2EnterEventMode",
    "fmi2NewDiscreteStates",
    "fmi2EnterContinuousTimeMode",
    "fmi2CompletedIntegratorStep",
    "fmi2SetTime",
    "fmi2SetContinuousStates",
    "fmi2GetDerivatives",
    "fmi2GetEventIndicators",
    "fmi2GetContinuousStates",
    "fmi2GetNominalsOfContinuousStates",
];

const FMI3: [&str; 75] = [
    "fmi3GetVersion",
    "fmi3SetDebugLogging",
    "fmi3InstantiateModelExchange",
    "fmi3InstantiateCoSimulation",
    "fmi3InstantiateScheduledExecution",
    "fmi3FreeInstance",
    "fmi3EnterInitializationMode",
    "fmi3ExitInitializationMode",
    "fmi3EnterEventMode",
    "fmi3Terminate",
    "fmi3Reset",
    "fmi3GetFloat32",
    "fmi3GetFloat64",
    "fmi3GetInt8",
    "fmi3GetUInt8",
    "fmi3GetInt16",
    "fmi3GetUInt16",
    "fmi3GetInt32",
    "fmi3GetUInt32",
    "fmi3GetInt64",
    "fmi3GetUInt64",
    "fmi3GetBoolean",
    "fmi3GetString",
    "fmi3GetBinary",
    "fmi3GetClock",
    "fmi3SetFloat32",
    "fmi3SetFloat64",
    "fmi3SetInt8",
    "fmi3SetUInt8",
    "fmi3SetInt16",
    "fmi3SetUInt16",
    "fmi3SetInt32",
    "fmi3SetUInt32",
    "fmi3SetInt64",
    "fmi3SetUInt64",
    "fmi3SetBoolean",
    "fmi3SetString",
    "fmi3SetBinary",
    "fmi3SetClock",
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetVariableDependencies",
    "fmi3GetFMUState",
    "fmi3SetFMUState",
    "fmi3FreeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState",
    "fmi3GetDirectionalDerivative",
    "fmi3GetAdjointDerivative",
    "fmi3EnterConfigurationMode",
    "fmi3ExitConfigurationMode",
    "fmi3GetIntervalDecimal",
    "fmi3GetIntervalFraction",
    "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction",
    "fmi3SetIntervalDecimal",
    "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction",
    "fmi3EvaluateDiscreteStates",
    "fmi3UpdateDiscreteStates",
    "fmi3EnterContinuousTimeMode",
    "fmi3CompletedIntegratorStep",
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfContinuousStates",
    "fmi3EnterStepMode",
    "fmi3GetOutputDerivatives",
    "fmi3DoStep",
    "fmi3ActivateModelPartition",
];

#[test]
fn the_library_exports_exactly_the_standard_fmi_symbols() {
    let out =
        std::process::Command::new("nm").args(["-D", "--defined-only"]).arg(common::fmu_library()).output().unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let names: Vec<&str> = text.lines().filter_map(|l| l.split_whitespace().nth(2)).collect();
    let with = |p: &str| {
        let mut v: Vec<&str> = names.iter().copied().filter(|n| n.starts_with(p)).collect();
        v.sort();
        v
    };
    let sorted = |a: &[&'static str]| {
        let mut v = a.to_vec();
        v.sort();
        v
    };
    assert_eq!(with("fmi2"), sorted(&FMI2));
    assert_eq!(with("fmi3"), sorted(&FMI3));
    // Nothing else with an fmi prefix (fmi3* is reserved), and the one tiltpad function.
    let others: Vec<&str> =
        names.iter().copied().filter(|n| !n.starts_with("fmi2") && !n.starts_with("fmi3")).collect();
    assert!(others.iter().all(|n| !n.to_lowercase().starts_with("fmi")), "{others:?}");
    assert_eq!(others, ["tiltpad_fmu_package"]);
    println!("{} fmi2 and {} fmi3 symbols, plus {others:?}", with("fmi2").len(), with("fmi3").len());
}

/// Journal x of `tiltpad simulate` with an unbalance, at every output interval.
fn cli_journal_x(duration: f64, interval: f64, unbalance: f64) -> Vec<f64> {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_tiltpad"))
        .args(["simulate", &format!("{}/examples/five-pad-lbp.json", env!("CARGO_MANIFEST_DIR"))])
        .args(["--duration", &duration.to_string(), "--output-interval", &interval.to_string()])
        .args(["--unbalance", &unbalance.to_string()])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(2).unwrap().parse().unwrap())
        .collect()
}

#[test]
fn journal_fmu_agrees_with_tiltpad_simulate() {
    let u = unpack("five-pad-lbp.json", "journal", 2);
    let f = Fmu2::new(&u);
    assert_eq!(f.set("unbalance", 2e-4), OK);
    f.init();
    let h = 1e-4;
    let cli = cli_journal_x(0.01, h, 2e-4);
    let mut worst: f64 = 0.0;
    let mut t = 0.0;
    for (k, x_cli) in cli.iter().enumerate() {
        if k > 0 {
            assert_eq!(f.step(t, h), OK, "{}", f.messages());
            t += h;
        }
        let x = f.get(&["journal_x"])[0];
        worst = worst.max((x - x_cli).abs());
    }
    let cp = 112e-6;
    println!(
        "journal FMU vs tiltpad simulate over 100 steps: largest |dx| = {:.2e} Cp (CSV has 10 digits)",
        worst / cp
    );
    assert!(worst < 1e-8 * cp, "{worst:e}");
}

#[test]
fn flow_outputs_agree_with_tiltpad_simulate() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_tiltpad"))
        .args(["simulate", &format!("{}/examples/five-pad-lbp.json", env!("CARGO_MANIFEST_DIR"))])
        .args(["--duration", "0.002", "--output-interval", "5e-4", "--unbalance", "2e-4"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let names = ["power_loss", "inlet_flow", "side_flow", "outlet_flow"];
    let cols: Vec<usize> = names.iter().map(|n| header.iter().position(|h| h == n).unwrap()).collect();
    let u = unpack("five-pad-lbp.json", "journal", 2);
    let f = Fmu2::new(&u);
    assert_eq!(f.set("unbalance", 2e-4), OK);
    f.init();
    let mut t = 0.0;
    for (k, line) in text.lines().skip(1).enumerate() {
        if k > 0 {
            assert_eq!(f.step(t, 5e-4), OK, "{}", f.messages());
            t += 5e-4;
        }
        let row: Vec<f64> = line.split(',').map(|v| v.parse().unwrap()).collect();
        let fmu = f.get(&names);
        // One at a time (a host's habit): the same values.
        let single: Vec<f64> = names.iter().map(|n| f.get(&[n])[0]).collect();
        assert_eq!(fmu, single);
        for (i, c) in cols.iter().enumerate() {
            // The CSV has 7 significant digits.
            assert!(common::rel(fmu[i], row[*c]) < 2e-6, "t {t}: {} {} vs CSV {}", names[i], fmu[i], row[*c]);
        }
    }
}

#[test]
fn fmi2_state_rollback_is_bit_identical_and_instances_are_independent_on_threads() {
    let u = unpack("five-pad-lbp.json", "journal", 2);
    let run = |f: &Fmu2, t0: f64, n: usize| -> Vec<Vec<f64>> {
        (0..n)
            .map(|k| {
                assert_eq!(f.step(t0 + k as f64 * 2e-4, 2e-4), OK);
                f.get(&["journal_x", "journal_y", "journal_vx", "bearing_force_y", "pad_1_tilt"])
            })
            .collect()
    };
    let f = Fmu2::new(&u);
    f.set("unbalance", 3e-4);
    f.init();
    f.set("external_force_y", 500.0);
    run(&f, 0.0, 10);
    let s = f.get_state();
    let first = run(&f, 10.0 * 2e-4, 15);
    f.set_state(s);
    let again = run(&f, 10.0 * 2e-4, 15);
    assert_eq!(first, again, "rollback does not reproduce the run");

    // Two instances on two threads, each as a lone instance would run.
    let lone = |unbalance: f64| {
        let g = Fmu2::new(&u);
        g.set("unbalance", unbalance);
        g.init();
        run(&g, 0.0, 20)
    };
    let (a, b) = (lone(1e-4), lone(4e-4));
    let (ta, tb) = std::thread::scope(|s| {
        let ha = s.spawn(|| lone(1e-4));
        let hb = s.spawn(|| lone(4e-4));
        (ha.join().unwrap(), hb.join().unwrap())
    });
    assert_eq!(ta, a);
    assert_eq!(tb, b);
    assert_ne!(a, b);
}

#[test]
fn fmi3_serialised_state_restores_bit_identically_with_array_outputs() {
    let u = unpack("five-pad-lbp.json", "journal", 3);
    let f = Fmu3::new(&u);
    assert_eq!(f.set("unbalance", 2e-4), OK);
    f.init();
    let mut t = 0.0;
    for _ in 0..10 {
        assert_eq!(f.step(t, 2e-4).0, OK);
        t += 2e-4;
    }
    let bytes = f.serialize_state();
    let t_saved = t;
    let mut first = Vec::new();
    for _ in 0..10 {
        f.step(t, 2e-4);
        t += 2e-4;
        first.push([f.get("journal_x", 1), f.get("pad_tilt", 5)].concat());
    }
    f.deserialize_state(&bytes);
    t = t_saved;
    assert_eq!(f.get("time", 1)[0], t_saved);
    let mut second = Vec::new();
    for _ in 0..10 {
        f.step(t, 2e-4);
        t += 2e-4;
        second.push([f.get("journal_x", 1), f.get("pad_tilt", 5)].concat());
    }
    assert_eq!(first, second);
    assert_eq!(first[0].len(), 6);
}

#[test]
fn film_collapse_discards_and_reports_termination_in_both_versions() {
    let u2 = unpack("five-pad-lbp.json", "journal", 2);
    let f = Fmu2::new(&u2);
    // The film starts at 0.21 Cp; stop below 0.15 Cp, and push the journal with twice the load.
    assert_eq!(f.set("min_film_fraction", 0.15), OK);
    f.init();
    assert_eq!(f.set("external_force_x", 2.0 * 10670.0), OK);
    let (mut t, h) = (0.0, 1e-3);
    let mut status = OK;
    for _ in 0..50 {
        status = f.step(t, h);
        if status != OK {
            break;
        }
        t += h;
    }
    assert_eq!(status, DISCARD, "{}", f.messages());
    let mut terminated: c_int = 0;
    let mut last = f64::NAN;
    let bstat: Symbol<unsafe extern "C" fn(*mut c_void, c_int, *mut c_int) -> c_int> = f.sym("fmi2GetBooleanStatus");
    let rstat: Symbol<unsafe extern "C" fn(*mut c_void, c_int, *mut f64) -> c_int> = f.sym("fmi2GetRealStatus");
    unsafe {
        assert_eq!(bstat(f.c, 3, &mut terminated), OK);
        assert_eq!(rstat(f.c, 2, &mut last), OK);
    }
    assert_eq!(terminated, 1);
    assert!(last >= t && last < t + h, "last successful time {last} not in [{t}, {})", t + h);
    let out = f.get(&["journal_x", "min_film_thickness"]);
    assert!(out.iter().all(|v| v.is_finite()) && out[1] > 0.0, "{out:?}");
    assert!(f.messages().contains("minimum film"), "{}", f.messages());
    assert_eq!(f.call0("fmi2Terminate"), OK);
    assert_eq!(f.step(t, h), ERROR, "stepping on after a discard must be refused");

    let u3 = unpack("five-pad-lbp.json", "journal", 3);
    let g = Fmu3::new(&u3);
    assert_eq!(g.set("min_film_fraction", 0.15), OK);
    g.init();
    g.set("external_force_x", 2.0 * 10670.0);
    let mut t = 0.0;
    loop {
        let (s, term, last) = g.step(t, h);
        if s == OK {
            assert!(!term);
            assert_eq!(last, t + h);
            t += h;
            assert!(t < 0.05, "no collapse");
            continue;
        }
        assert_eq!(s, DISCARD);
        assert!(term, "terminateSimulation must be set");
        assert!(last >= t && last < t + h);
        break;
    }
}

#[test]
fn wrong_calls_and_bad_values_are_logged_errors_not_crashes() {
    let u = unpack("five-pad-lbp.json", "journal", 2);
    let guid = common::guid_of(&u.xml);
    let uri = format!("file://{}/resources", u.dir.display());
    let (i, m) = Fmu2::try_new(&u, "{00000000-0000-0000-0000-000000000000}", &uri);
    assert!(i.is_none() && m.iter().any(|s| s.contains("wrong GUID")), "{m:?}");
    let (i, m) = Fmu2::try_new(&u, &guid, "file:///nonexistent/resources");
    assert!(i.is_none() && m.iter().any(|s| s.contains("bad resources")), "{m:?}");
    let (i, m) = Fmu2::try_new(&u, &guid, "http://example.com/");
    assert!(i.is_none() && m.iter().any(|s| s.contains("not a file: URI")), "{m:?}");
    // A percent-encoded URI is accepted (the path after file:/// encoded: `file://%2F...`
    // would make the encoded path a host name, RFC 3986 §3.2.2).
    let encoded = uri.replace('/', "%2F").replacen("file:%2F%2F%2F", "file:///", 1);
    assert!(Fmu2::try_new(&u, &guid, &encoded).0.is_some());

    // Every refused call is an Error that leaves the instance in the error state (FMI 2.0.4
    // section 2.1.3): each case gets a fresh instance, and a message naming what was wrong.
    let refused = |prepare: &dyn Fn(&Fmu2), call: &dyn Fn(&Fmu2) -> c_int, says: &str| {
        let f = Fmu2::new(&u);
        prepare(&f);
        assert_eq!(call(&f), ERROR, "expected an error mentioning {says:?}: {}", f.messages());
        assert!(f.messages().contains(says), "{says:?} not in: {}", f.messages());
        // In the error state stepping is refused, getters still answer, Reset recovers.
        assert_eq!(f.step(0.0, 1e-4), ERROR);
        assert!(f.messages().contains("not allowed in the Error state"), "{}", f.messages());
        assert_eq!(f.call0("fmi2Reset"), OK);
        f.init();
        assert_eq!(f.step(0.0, 1e-4), OK, "{}", f.messages());
    };
    let none = |_: &Fmu2| {};
    let init = |f: &Fmu2| f.init();
    refused(&none, &|f| f.step(0.0, 1e-4), "not allowed in the Instantiated state");
    refused(&none, &|f| f.set("journal_mass", -1.0), "journal_mass");
    refused(&none, &|f| f.set("viscosity", f64::NAN), "viscosity");
    refused(&none, &|f| f.set("journal_x", 1e-6), "cannot be set");
    refused(&init, &|f| f.set("viscosity", 0.01), "fixed parameter");
    refused(&init, &|f| f.set("speed", f64::NAN), "speed");
    refused(&init, &|f| f.set("speed", -5.0), "mirrored bearing");
    refused(&init, &|f| f.step(0.5, 1e-4), "is not the current time");
    refused(&init, &|f| f.step(0.0, -1e-4), "communicationStepSize");
    refused(
        &init,
        &|f| {
            let g: Symbol<unsafe extern "C" fn(*mut c_void, *const u32, usize, *mut f64) -> c_int> =
                f.sym("fmi2GetReal");
            let mut v = 0.0;
            unsafe { g(f.c, &999, 1, &mut v) }
        },
        "no variable with value reference 999",
    );
    let f = Fmu2::new(&u);
    let null: Symbol<unsafe extern "C" fn(*mut c_void, *const u32, usize, *mut f64) -> c_int> = f.sym("fmi2GetReal");
    assert_eq!(unsafe { null(std::ptr::null_mut(), &1, 1, std::ptr::null_mut()) }, ERROR, "NULL instance");

    // A config that fails validation in the resources: instantiate refuses it.
    let bad = u.dir.join("resources/bearing.json");
    let text = std::fs::read_to_string(&bad).unwrap();
    std::fs::write(&bad, text.replace("\"length\": 0.06096", "\"length\": -1")).unwrap();
    let (i, m) = Fmu2::try_new(&u, &guid, &uri);
    assert!(i.is_none() && m.iter().any(|s| s.contains("length")), "{m:?}");
    std::fs::write(&bad, text).unwrap();

    // FMI 3: NULL resources, model exchange.
    let u3 = unpack("five-pad-lbp.json", "bearing", 3);
    let (i, m) = Fmu3::try_new(&u3, &common::guid_of(&u3.xml), None);
    assert!(i.is_none() && m.iter().any(|s| s.contains("resourcePath")), "{m:?}");
    let g = Fmu3::new(&u3);
    let ev: Symbol<unsafe extern "C" fn(*mut c_void) -> c_int> = g.sym("fmi3EnterEventMode");
    assert_eq!(unsafe { ev(g.c) }, ERROR);
    assert!(g.log.lock().unwrap().iter().any(|s| s.contains("event mode")));
}

#[test]
fn bearing_fmu_directional_derivatives_equal_differences_through_the_abi() {
    let u = unpack("five-pad-lbp.json", "bearing", 2);
    let f = Fmu2::new(&u);
    f.init();
    let cp = 112e-6;
    let omega = 7000.0 * std::f64::consts::PI / 30.0;
    let x0 = f.get(&["journal_x", "journal_y"]);
    f.set("journal_x", x0[0] + 0.05 * cp);
    f.set("journal_vy", 0.02 * cp * omega);
    assert_eq!(f.step(0.0, 1e-3), OK);
    // A host sets the journal for the next step (here: the same values), then linearises.
    let now = f.get(&["journal_x", "journal_y", "journal_vx", "journal_vy"]);
    for (n, v) in ["journal_x", "journal_y", "journal_vx", "journal_vy"].iter().zip(&now) {
        f.set(n, *v);
    }
    let dd: Symbol<
        unsafe extern "C" fn(*mut c_void, *const u32, usize, *const u32, usize, *const f64, *mut f64) -> c_int,
    > = f.sym("fmi2GetDirectionalDerivative");
    let outs = ["bearing_force_x", "bearing_force_y", "max_pressure"];
    let ins = ["journal_x", "journal_y", "journal_vx", "journal_vy", "speed"];
    let ovr: Vec<u32> = outs.iter().map(|n| common::vr_of(&u.xml, n)).collect();
    let base = f.get(&ins);
    let mut worst: f64 = 0.0;
    for (k, name) in ins.iter().enumerate() {
        let ivr = common::vr_of(&u.xml, name);
        let mut d = [0.0; 3];
        assert_eq!(unsafe { dd(f.c, ovr.as_ptr(), 3, &ivr, 1, &1.0, d.as_mut_ptr()) }, OK, "{}", f.messages());
        let h = match k {
            0 | 1 => 1e-5 * cp,
            4 => 1e-5 * omega,
            _ => 1e-5 * cp * omega,
        };
        f.set(name, base[k] + h);
        let p = f.get(&outs);
        f.set(name, base[k] - h);
        let m = f.get(&outs);
        f.set(name, base[k]);
        for r in 0..2 {
            let fd = (p[r] - m[r]) / (2.0 * h);
            let scale = 1e-3 * 10670.0
                / if k < 2 {
                    cp
                } else if k < 4 {
                    cp * omega
                } else {
                    omega
                };
            worst = worst.max((d[r] - fd).abs() / (fd.abs() + scale));
        }
    }
    println!("bearing FMU directional derivatives vs differences through fmi2SetReal/GetReal: worst {worst:.2e}");
    assert!(worst < 1e-5, "{worst:e}");
    // Pad tilts are states: no direct dependency on the journal.
    let tilt = common::vr_of(&u.xml, "pad_1_tilt");
    let jx = common::vr_of(&u.xml, "journal_x");
    let mut d = f64::NAN;
    assert_eq!(unsafe { dd(f.c, &tilt, 1, &jx, 1, &1.0, &mut d) }, OK);
    assert_eq!(d, 0.0);
    let _ = Path::new("");
}

#[test]
fn logging_follows_logging_on_and_the_categories() {
    let u = unpack("five-pad-lbp.json", "journal", 2);
    let f = Fmu2::new(&u); // loggingOn = false
    assert!(!f.messages().contains("logEvents"), "{}", f.messages());
    assert_eq!(f.set("viscosity", -1.0), ERROR);
    assert!(
        f.messages().contains("logStatusError: fmi2SetReal: invalid `viscosity` = -1"),
        "errors are always logged: {}",
        f.messages()
    );
    let f = Fmu2::new(&u);
    type Logging = unsafe extern "C" fn(*mut c_void, c_int, usize, *const *const c_char) -> c_int;
    let set_logging: Symbol<Logging> = f.sym("fmi2SetDebugLogging");
    let events = CString::new("logEvents").unwrap();
    let bogus = CString::new("logEverything").unwrap();
    assert_eq!(unsafe { set_logging(f.c, 1, 1, &bogus.as_ptr()) }, ERROR);
    assert!(f.messages().contains("unknown log category"), "{}", f.messages());
    let f = Fmu2::new(&u);
    assert_eq!(unsafe { set_logging(f.c, 1, 1, &events.as_ptr()) }, OK);
    f.init();
    assert!(f.messages().contains("logEvents: initialised at the static equilibrium"), "{}", f.messages());
    assert!(!f.messages().contains("] logCalls:"), "logCalls stays off unless asked for: {}", f.messages());
    assert_eq!(unsafe { set_logging(f.c, 1, 0, std::ptr::null()) }, OK);
    assert_eq!(f.step(0.0, 1e-4), OK);
    assert!(f.messages().contains("logCalls: fmi2DoStep"), "{}", f.messages());
}

#[test]
fn implausible_parameters_are_logged_as_warnings_at_initialisation() {
    // A viscosity of cP read as Pa s (within the FMU's bounds: 5 Pa s) and an unbalance of
    // kilograms taken for kg m: the model runs with them, the log says they are implausible.
    let u2 = unpack("five-pad-lbp.json", "journal", 2);
    let f = Fmu2::new(&u2);
    let debug: Symbol<unsafe extern "C" fn(*mut c_void, c_int, usize, *const *const c_char) -> c_int> =
        f.sym("fmi2SetDebugLogging");
    assert_eq!(unsafe { debug(f.c, 1, 0, std::ptr::null()) }, OK);
    assert_eq!(f.set("viscosity", 5.0), OK);
    assert_eq!(f.set("unbalance", 0.5), OK);
    f.init();
    let log = f.messages();
    let warnings: Vec<&str> = log.lines().filter(|l| l.contains("implausible input")).collect();
    assert!(warnings.iter().any(|w| w.contains("viscosity") && w.contains("cP")), "{log}");
    assert!(warnings.iter().any(|w| w.contains("unbalance") && w.contains("kg m")), "{log}");

    // The file's own values are plausible: no such warning.
    let g = Fmu2::new(&u2);
    assert_eq!(unsafe { debug(g.c, 1, 0, std::ptr::null()) }, OK);
    g.init();
    assert!(!g.messages().contains("implausible"), "{}", g.messages());
}
