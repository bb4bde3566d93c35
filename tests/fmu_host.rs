//! The FMU through a minimal host of our own (libloading): the exported symbols, the FMI 2 and
//! FMI 3 life cycles, agreement with `tiltpad simulate`, state get/set/serialise, independent
//! instances on threads, early termination, wrong calls, and directional derivatives.

mod common;

use libloading::{Library, Symbol};
use std::ffi::{CStr, CString, c_char, c_int, c_void};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

const OK: c_int = 0;
const DISCARD: c_int = 2;
const ERROR: c_int = 3;

/// An unpacked FMU: its directory, model description and loaded binary.
struct Unpacked {
    dir: PathBuf,
    xml: String,
    lib: Library,
}

fn unpack(config: &str, coupling: &str, version: u8) -> Unpacked {
    let dir = common::scratch(&format!("{coupling}{version}-{}", config.replace('.', "_")));
    let fmu = common::package_fmu(config, coupling, version, &dir);
    let root = dir.join("unpacked");
    common::unzip_stored(&fmu, &root);
    let xml = std::fs::read_to_string(root.join("modelDescription.xml")).unwrap();
    let platform = if version == 2 { "linux64" } else { "x86_64-linux" };
    // SAFETY: our own FMU library; its initialisers do nothing.
    let lib = unsafe { Library::new(root.join(format!("binaries/{platform}/tiltpad.so"))).unwrap() };
    Unpacked { dir: root, xml, lib }
}

/// Messages the FMU logged, per instance (the environment pointer is a `Mutex<Vec<String>>`).
type Log = Mutex<Vec<String>>;

// The FMI 2 logger is variadic; the FMU always calls it with the format "%s" and one string
// argument, which on x86-64 and AArch64 Linux arrives exactly like a sixth named argument.
extern "C" fn logger2(
    env: *mut c_void,
    _name: *const c_char,
    status: c_int,
    cat: *const c_char,
    _fmt: *const c_char,
    msg: *const c_char,
) {
    let log = unsafe { &*(env as *const Log) };
    let (cat, msg) = unsafe { (CStr::from_ptr(cat).to_string_lossy(), CStr::from_ptr(msg).to_string_lossy()) };
    log.lock().unwrap().push(format!("[{status}] {cat}: {msg}"));
}

extern "C" fn logger3(env: *mut c_void, status: c_int, cat: *const c_char, msg: *const c_char) {
    let log = unsafe { &*(env as *const Log) };
    let (cat, msg) = unsafe { (CStr::from_ptr(cat).to_string_lossy(), CStr::from_ptr(msg).to_string_lossy()) };
    log.lock().unwrap().push(format!("[{status}] {cat}: {msg}"));
}

#[repr(C)]
struct Callbacks2 {
    logger: extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char, *const c_char),
    allocate: *const c_void,
    free: *const c_void,
    step_finished: *const c_void,
    env: *mut c_void,
}

/// An FMI 2 instance driven through the C ABI.
struct Fmu2<'a> {
    u: &'a Unpacked,
    c: *mut c_void,
    log: Box<Log>,
    _callbacks: Box<Callbacks2>,
}

unsafe impl Send for Fmu2<'_> {}

impl<'a> Fmu2<'a> {
    fn sym<T>(&self, name: &str) -> Symbol<'a, T> {
        unsafe { self.u.lib.get(name.as_bytes()).unwrap() }
    }

    fn try_new(u: &'a Unpacked, guid: &str, resources: &str) -> (Option<Self>, Vec<String>) {
        let log: Box<Log> = Box::new(Mutex::new(Vec::new()));
        let cb = Box::new(Callbacks2 {
            logger: logger2,
            allocate: std::ptr::null(),
            free: std::ptr::null(),
            step_finished: std::ptr::null(),
            env: &*log as *const Log as *mut c_void,
        });
        type Inst = unsafe extern "C" fn(
            *const c_char,
            c_int,
            *const c_char,
            *const c_char,
            *const Callbacks2,
            c_int,
            c_int,
        ) -> *mut c_void;
        let f: Symbol<Inst> = unsafe { u.lib.get(b"fmi2Instantiate").unwrap() };
        let (name, guid, res) =
            (CString::new("test").unwrap(), CString::new(guid).unwrap(), CString::new(resources).unwrap());
        let c = unsafe { f(name.as_ptr(), 1, guid.as_ptr(), res.as_ptr(), &*cb, 0, 0) };
        let messages = log.lock().unwrap().clone();
        if c.is_null() { (None, messages) } else { (Some(Fmu2 { u, c, log, _callbacks: cb }), messages) }
    }

    fn new(u: &'a Unpacked) -> Self {
        let uri = format!("file://{}/resources", u.dir.display());
        Self::try_new(u, &common::guid_of(&u.xml), &uri).0.expect("instantiate")
    }

    fn call0(&self, name: &str) -> c_int {
        let f: Symbol<unsafe extern "C" fn(*mut c_void) -> c_int> = self.sym(name);
        unsafe { f(self.c) }
    }

    fn init(&self) {
        let f: Symbol<unsafe extern "C" fn(*mut c_void, c_int, f64, f64, c_int, f64) -> c_int> =
            self.sym("fmi2SetupExperiment");
        assert_eq!(unsafe { f(self.c, 0, 0.0, 0.0, 0, 0.0) }, OK);
        assert_eq!(self.call0("fmi2EnterInitializationMode"), OK);
        assert_eq!(self.call0("fmi2ExitInitializationMode"), OK, "{:?}", self.log.lock().unwrap());
    }

    fn set(&self, name: &str, v: f64) -> c_int {
        let f: Symbol<unsafe extern "C" fn(*mut c_void, *const u32, usize, *const f64) -> c_int> =
            self.sym("fmi2SetReal");
        let vr = common::vr_of(&self.u.xml, name);
        unsafe { f(self.c, &vr, 1, &v) }
    }

    fn get_status(&self, names: &[&str]) -> (c_int, Vec<f64>) {
        let f: Symbol<unsafe extern "C" fn(*mut c_void, *const u32, usize, *mut f64) -> c_int> =
            self.sym("fmi2GetReal");
        let vrs: Vec<u32> = names.iter().map(|n| common::vr_of(&self.u.xml, n)).collect();
        let mut out = vec![f64::NAN; vrs.len()];
        let s = unsafe { f(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        (s, out)
    }

    fn get(&self, names: &[&str]) -> Vec<f64> {
        let (s, v) = self.get_status(names);
        assert_eq!(s, OK, "{:?}", self.log.lock().unwrap());
        v
    }

    fn step(&self, t: f64, h: f64) -> c_int {
        let f: Symbol<unsafe extern "C" fn(*mut c_void, f64, f64, c_int) -> c_int> = self.sym("fmi2DoStep");
        unsafe { f(self.c, t, h, 0) }
    }

    fn get_state(&self) -> *mut c_void {
        let f: Symbol<unsafe extern "C" fn(*mut c_void, *mut *mut c_void) -> c_int> = self.sym("fmi2GetFMUstate");
        let mut s = std::ptr::null_mut();
        assert_eq!(unsafe { f(self.c, &mut s) }, OK);
        s
    }

    fn set_state(&self, s: *mut c_void) {
        let f: Symbol<unsafe extern "C" fn(*mut c_void, *mut c_void) -> c_int> = self.sym("fmi2SetFMUstate");
        assert_eq!(unsafe { f(self.c, s) }, OK, "{:?}", self.log.lock().unwrap());
    }

    fn messages(&self) -> String {
        self.log.lock().unwrap().join("\n")
    }
}

impl Drop for Fmu2<'_> {
    fn drop(&mut self) {
        let f: Symbol<unsafe extern "C" fn(*mut c_void)> = self.sym("fmi2FreeInstance");
        unsafe { f(self.c) };
    }
}

/// An FMI 3 instance.
struct Fmu3<'a> {
    u: &'a Unpacked,
    c: *mut c_void,
    log: Box<Log>,
}

impl<'a> Fmu3<'a> {
    fn sym<T>(&self, name: &str) -> Symbol<'a, T> {
        unsafe { self.u.lib.get(name.as_bytes()).unwrap() }
    }

    fn try_new(u: &'a Unpacked, token: &str, resources: Option<&str>) -> (Option<Self>, Vec<String>) {
        let log: Box<Log> = Box::new(Mutex::new(Vec::new()));
        type Inst = unsafe extern "C" fn(
            *const c_char,
            *const c_char,
            *const c_char,
            bool,
            bool,
            bool,
            bool,
            *const u32,
            usize,
            *mut c_void,
            extern "C" fn(*mut c_void, c_int, *const c_char, *const c_char),
            *const c_void,
        ) -> *mut c_void;
        let f: Symbol<Inst> = unsafe { u.lib.get(b"fmi3InstantiateCoSimulation").unwrap() };
        let (name, token) = (CString::new("test3").unwrap(), CString::new(token).unwrap());
        let res = resources.map(|r| CString::new(r).unwrap());
        let env = &*log as *const Log as *mut c_void;
        let c = unsafe {
            f(
                name.as_ptr(),
                token.as_ptr(),
                res.as_ref().map_or(std::ptr::null(), |r| r.as_ptr()),
                false,
                false,
                false,
                false,
                std::ptr::null(),
                0,
                env,
                logger3,
                std::ptr::null(),
            )
        };
        let messages = log.lock().unwrap().clone();
        if c.is_null() { (None, messages) } else { (Some(Fmu3 { u, c, log }), messages) }
    }

    fn new(u: &'a Unpacked) -> Self {
        let res = format!("{}/resources/", u.dir.display());
        Self::try_new(u, &common::guid_of(&u.xml), Some(&res)).0.expect("instantiate")
    }

    fn init(&self) {
        let f: Symbol<unsafe extern "C" fn(*mut c_void, bool, f64, f64, bool, f64) -> c_int> =
            self.sym("fmi3EnterInitializationMode");
        assert_eq!(unsafe { f(self.c, false, 0.0, 0.0, false, 0.0) }, OK);
        let f: Symbol<unsafe extern "C" fn(*mut c_void) -> c_int> = self.sym("fmi3ExitInitializationMode");
        assert_eq!(unsafe { f(self.c) }, OK);
    }

    fn set(&self, name: &str, v: f64) -> c_int {
        let f: Symbol<unsafe extern "C" fn(*mut c_void, *const u32, usize, *const f64, usize) -> c_int> =
            self.sym("fmi3SetFloat64");
        let vr = common::vr_of(&self.u.xml, name);
        unsafe { f(self.c, &vr, 1, &v, 1) }
    }

    fn get(&self, name: &str, n: usize) -> Vec<f64> {
        let f: Symbol<unsafe extern "C" fn(*mut c_void, *const u32, usize, *mut f64, usize) -> c_int> =
            self.sym("fmi3GetFloat64");
        let vr = common::vr_of(&self.u.xml, name);
        let mut out = vec![f64::NAN; n];
        assert_eq!(unsafe { f(self.c, &vr, 1, out.as_mut_ptr(), n) }, OK, "{:?}", self.log.lock().unwrap());
        out
    }

    /// (status, terminate, lastSuccessfulTime)
    fn step(&self, t: f64, h: f64) -> (c_int, bool, f64) {
        type Step =
            unsafe extern "C" fn(*mut c_void, f64, f64, bool, *mut bool, *mut bool, *mut bool, *mut f64) -> c_int;
        let f: Symbol<Step> = self.sym("fmi3DoStep");
        let (mut ev, mut term, mut early, mut last) = (true, false, true, f64::NAN);
        let s = unsafe { f(self.c, t, h, false, &mut ev, &mut term, &mut early, &mut last) };
        assert!(!ev && !early);
        (s, term, last)
    }

    fn serialize_state(&self) -> Vec<u8> {
        let get: Symbol<unsafe extern "C" fn(*mut c_void, *mut *mut c_void) -> c_int> = self.sym("fmi3GetFMUState");
        let size: Symbol<unsafe extern "C" fn(*mut c_void, *mut c_void, *mut usize) -> c_int> =
            self.sym("fmi3SerializedFMUStateSize");
        let ser: Symbol<unsafe extern "C" fn(*mut c_void, *mut c_void, *mut u8, usize) -> c_int> =
            self.sym("fmi3SerializeFMUState");
        let free: Symbol<unsafe extern "C" fn(*mut c_void, *mut *mut c_void) -> c_int> = self.sym("fmi3FreeFMUState");
        let mut s = std::ptr::null_mut();
        let mut n = 0;
        unsafe {
            assert_eq!(get(self.c, &mut s), OK);
            assert_eq!(size(self.c, s, &mut n), OK);
            let mut bytes = vec![0u8; n];
            assert_eq!(ser(self.c, s, bytes.as_mut_ptr(), n), OK);
            assert_eq!(free(self.c, &mut s), OK);
            assert!(s.is_null());
            bytes
        }
    }

    fn deserialize_state(&self, bytes: &[u8]) {
        let de: Symbol<unsafe extern "C" fn(*mut c_void, *const u8, usize, *mut *mut c_void) -> c_int> =
            self.sym("fmi3DeserializeFMUState");
        let set: Symbol<unsafe extern "C" fn(*mut c_void, *mut c_void) -> c_int> = self.sym("fmi3SetFMUState");
        let free: Symbol<unsafe extern "C" fn(*mut c_void, *mut *mut c_void) -> c_int> = self.sym("fmi3FreeFMUState");
        let mut s = std::ptr::null_mut();
        unsafe {
            assert_eq!(de(self.c, bytes.as_ptr(), bytes.len(), &mut s), OK);
            assert_eq!(set(self.c, s), OK, "{:?}", self.log.lock().unwrap());
            assert_eq!(free(self.c, &mut s), OK);
        }
    }
}

impl Drop for Fmu3<'_> {
    fn drop(&mut self) {
        let f: Symbol<unsafe extern "C" fn(*mut c_void)> = self.sym("fmi3FreeInstance");
        unsafe { f(self.c) };
    }
}

const FMI2: [&str; 34] = [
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
    assert_eq!(f.step(t, h), ERROR, "stepping on after a discard must be refused");
    assert_eq!(f.call0("fmi2Terminate"), OK);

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
    // A percent-encoded URI is accepted.
    let encoded = uri.replace('/', "%2F").replacen("file:%2F%2F", "file://", 1);
    assert!(Fmu2::try_new(&u, &guid, &encoded).0.is_some());

    let f = Fmu2::new(&u);
    assert_eq!(f.step(0.0, 1e-4), ERROR, "DoStep before initialisation");
    assert!(f.messages().contains("not allowed in the Instantiated state"), "{}", f.messages());
    assert_eq!(f.set("journal_mass", -1.0), ERROR);
    assert!(f.messages().contains("journal_mass"), "{}", f.messages());
    assert_eq!(f.set("viscosity", f64::NAN), ERROR);
    assert_eq!(f.set("journal_x", 1e-6), ERROR, "an output cannot be set");
    f.init();
    assert_eq!(f.set("viscosity", 0.01), ERROR, "fixed parameter after initialisation");
    assert_eq!(f.set("speed", f64::NAN), ERROR);
    assert_eq!(f.set("speed", -5.0), ERROR);
    assert_eq!(f.step(0.5, 1e-4), ERROR, "wrong communication point");
    assert_eq!(f.step(0.0, -1e-4), ERROR, "negative step");
    let (s, _) = {
        let g: Symbol<unsafe extern "C" fn(*mut c_void, *const u32, usize, *mut f64) -> c_int> = f.sym("fmi2GetReal");
        let mut v = 0.0;
        (unsafe { g(f.c, &999, 1, &mut v) }, v)
    };
    assert_eq!(s, ERROR);
    let null: Symbol<unsafe extern "C" fn(*mut c_void, *const u32, usize, *mut f64) -> c_int> = f.sym("fmi2GetReal");
    assert_eq!(unsafe { null(std::ptr::null_mut(), &1, 1, std::ptr::null_mut()) }, ERROR, "NULL instance");
    // After all that, the instance still steps normally.
    assert_eq!(f.step(0.0, 1e-4), OK, "{}", f.messages());
    let speed = f.get(&["speed"])[0];
    assert!(speed > 700.0, "the refused speeds must not have been applied: {speed}");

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
    type Logging = unsafe extern "C" fn(*mut c_void, c_int, usize, *const *const c_char) -> c_int;
    let set_logging: Symbol<Logging> = f.sym("fmi2SetDebugLogging");
    let events = CString::new("logEvents").unwrap();
    let bogus = CString::new("logEverything").unwrap();
    assert_eq!(unsafe { set_logging(f.c, 1, 1, &bogus.as_ptr()) }, ERROR);
    assert!(f.messages().contains("unknown log category"), "{}", f.messages());
    assert_eq!(unsafe { set_logging(f.c, 1, 1, &events.as_ptr()) }, OK);
    f.init();
    assert!(f.messages().contains("logEvents: initialised at the static equilibrium"), "{}", f.messages());
    assert!(!f.messages().contains("] logCalls:"), "logCalls stays off unless asked for: {}", f.messages());
    assert_eq!(unsafe { set_logging(f.c, 1, 0, std::ptr::null()) }, OK);
    assert_eq!(f.step(0.0, 1e-4), OK);
    assert!(f.messages().contains("logCalls: fmi2DoStep"), "{}", f.messages());
}
