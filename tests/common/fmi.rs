//! A minimal FMI 2 / FMI 3 co-simulation host over libloading, for the tests: unpack an FMU
//! packaged by `tiltpad fmu`, instantiate it with a logger that records every message, and call
//! its functions by name.

use libloading::{Library, Symbol};
use std::ffi::{CStr, CString, c_char, c_int, c_void};
use std::path::PathBuf;
use std::sync::Mutex;

pub const OK: c_int = 0;
pub const DISCARD: c_int = 2;
pub const ERROR: c_int = 3;

/// An unpacked FMU: its directory, model description and loaded binary.
pub struct Unpacked {
    pub dir: PathBuf,
    pub xml: String,
    pub lib: Library,
}

pub fn unpack(config: &str, coupling: &str, version: u8) -> Unpacked {
    unpack_with(config, coupling, version, &super::fmu_library())
}

/// As [`unpack`], with the given FMU library.
pub fn unpack_with(config: &str, coupling: &str, version: u8, library: &std::path::Path) -> Unpacked {
    // A directory of its own per call: tests run in parallel, and a library mapped by one must
    // not be overwritten by another's unpacking.
    static COUNT: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let n = COUNT.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
    let dir = super::scratch(&format!("{coupling}{version}-{}-{n}", config.replace('.', "_")));
    let fmu = super::package_fmu_with(config, coupling, version, &dir, library);
    let root = dir.join("unpacked");
    super::unzip_stored(&fmu, &root);
    let xml = std::fs::read_to_string(root.join("modelDescription.xml")).unwrap();
    let platform = if version == 2 { "linux64" } else { "x86_64-linux" };
    // SAFETY: our own FMU library; its initialisers do nothing.
    let lib = unsafe { Library::new(root.join(format!("binaries/{platform}/tiltpad.so"))).unwrap() };
    Unpacked { dir: root, xml, lib }
}

/// Messages the FMU logged, per instance (the environment pointer is a `Mutex<Vec<String>>`).
pub type Log = Mutex<Vec<String>>;

/// `fmi2Instantiate` (FMI 2.0.4 §2.1.5).
pub type Fmi2Instantiate = unsafe extern "C" fn(
    *const c_char,
    c_int,
    *const c_char,
    *const c_char,
    *const Callbacks2,
    c_int,
    c_int,
) -> *mut c_void;

/// `fmi3InstantiateCoSimulation` (FMI 3.0 §4.1.1), with its log-message callback.
pub type Fmi3Instantiate = unsafe extern "C" fn(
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

/// `fmi2CallbackFunctions` (FMI 2.0.4 §2.1.5).
#[repr(C)]
pub struct Callbacks2 {
    pub logger: extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char, *const c_char),
    pub allocate: *const c_void,
    pub free: *const c_void,
    pub step_finished: *const c_void,
    pub env: *mut c_void,
}

/// An FMI 2 instance driven through the C ABI.
pub struct Fmu2<'a> {
    pub u: &'a Unpacked,
    pub c: *mut c_void,
    pub log: Box<Log>,
    _callbacks: Box<Callbacks2>,
}

unsafe impl Send for Fmu2<'_> {}

impl<'a> Fmu2<'a> {
    pub fn sym<T>(&self, name: &str) -> Symbol<'a, T> {
        unsafe { self.u.lib.get(name.as_bytes()).unwrap() }
    }

    pub fn try_new(u: &'a Unpacked, guid: &str, resources: &str) -> (Option<Self>, Vec<String>) {
        Self::try_new_as(u, guid, resources, 1)
    }

    /// An instance for Model Exchange (`fmuType` 0), as [`new`](Self::new) makes one for
    /// co-simulation.
    pub fn try_model_exchange(u: &'a Unpacked) -> (Option<Self>, Vec<String>) {
        let uri = format!("file://{}/resources", u.dir.display());
        Self::try_new_as(u, &super::guid_of(&u.xml), &uri, 0)
    }

    /// `fmi2Instantiate` with `fmu_type` 0 (Model Exchange) or 1 (co-simulation).
    pub fn try_new_as(u: &'a Unpacked, guid: &str, resources: &str, fmu_type: c_int) -> (Option<Self>, Vec<String>) {
        let log: Box<Log> = Box::new(Mutex::new(Vec::new()));
        let cb = Box::new(Callbacks2 {
            logger: logger2,
            allocate: std::ptr::null(),
            free: std::ptr::null(),
            step_finished: std::ptr::null(),
            env: &*log as *const Log as *mut c_void,
        });
        let f: Symbol<Fmi2Instantiate> = unsafe { u.lib.get(b"fmi2Instantiate").unwrap() };
        let (name, guid, res) =
            (CString::new("test").unwrap(), CString::new(guid).unwrap(), CString::new(resources).unwrap());
        let c = unsafe { f(name.as_ptr(), fmu_type, guid.as_ptr(), res.as_ptr(), &*cb, 0, 0) };
        let messages = log.lock().unwrap().clone();
        if c.is_null() { (None, messages) } else { (Some(Fmu2 { u, c, log, _callbacks: cb }), messages) }
    }

    pub fn new(u: &'a Unpacked) -> Self {
        let uri = format!("file://{}/resources", u.dir.display());
        Self::try_new(u, &super::guid_of(&u.xml), &uri).0.expect("instantiate")
    }

    pub fn call0(&self, name: &str) -> c_int {
        let f: Symbol<unsafe extern "C" fn(*mut c_void) -> c_int> = self.sym(name);
        unsafe { f(self.c) }
    }

    pub fn init(&self) {
        let f: Symbol<unsafe extern "C" fn(*mut c_void, c_int, f64, f64, c_int, f64) -> c_int> =
            self.sym("fmi2SetupExperiment");
        assert_eq!(unsafe { f(self.c, 0, 0.0, 0.0, 0, 0.0) }, OK);
        assert_eq!(self.call0("fmi2EnterInitializationMode"), OK);
        assert_eq!(self.call0("fmi2ExitInitializationMode"), OK, "{:?}", self.log.lock().unwrap());
    }

    pub fn set(&self, name: &str, v: f64) -> c_int {
        let f: Symbol<unsafe extern "C" fn(*mut c_void, *const u32, usize, *const f64) -> c_int> =
            self.sym("fmi2SetReal");
        let vr = super::vr_of(&self.u.xml, name);
        unsafe { f(self.c, &vr, 1, &v) }
    }

    pub fn get_status(&self, names: &[&str]) -> (c_int, Vec<f64>) {
        let f: Symbol<unsafe extern "C" fn(*mut c_void, *const u32, usize, *mut f64) -> c_int> =
            self.sym("fmi2GetReal");
        let vrs: Vec<u32> = names.iter().map(|n| super::vr_of(&self.u.xml, n)).collect();
        let mut out = vec![f64::NAN; vrs.len()];
        let s = unsafe { f(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        (s, out)
    }

    pub fn get(&self, names: &[&str]) -> Vec<f64> {
        let (s, v) = self.get_status(names);
        assert_eq!(s, OK, "{:?}", self.log.lock().unwrap());
        v
    }

    pub fn step(&self, t: f64, h: f64) -> c_int {
        let f: Symbol<unsafe extern "C" fn(*mut c_void, f64, f64, c_int) -> c_int> = self.sym("fmi2DoStep");
        unsafe { f(self.c, t, h, 0) }
    }

    pub fn get_state(&self) -> *mut c_void {
        let f: Symbol<unsafe extern "C" fn(*mut c_void, *mut *mut c_void) -> c_int> = self.sym("fmi2GetFMUstate");
        let mut s = std::ptr::null_mut();
        assert_eq!(unsafe { f(self.c, &mut s) }, OK);
        s
    }

    pub fn set_state(&self, s: *mut c_void) {
        let f: Symbol<unsafe extern "C" fn(*mut c_void, *mut c_void) -> c_int> = self.sym("fmi2SetFMUstate");
        assert_eq!(unsafe { f(self.c, s) }, OK, "{:?}", self.log.lock().unwrap());
    }

    pub fn messages(&self) -> String {
        self.log.lock().unwrap().join("\n")
    }

    pub fn set_string(&self, name: &str, v: &str) -> c_int {
        let f: Symbol<unsafe extern "C" fn(*mut c_void, *const u32, usize, *const *const c_char) -> c_int> =
            self.sym("fmi2SetString");
        let vr = super::vr_of(&self.u.xml, name);
        let s = CString::new(v).unwrap();
        unsafe { f(self.c, &vr, 1, &s.as_ptr()) }
    }

    /// fmi2SetupExperiment.
    pub fn setup(&self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> c_int {
        let f: Symbol<unsafe extern "C" fn(*mut c_void, c_int, f64, f64, c_int, f64) -> c_int> =
            self.sym("fmi2SetupExperiment");
        unsafe {
            f(
                self.c,
                tolerance.is_some() as c_int,
                tolerance.unwrap_or(0.0),
                start,
                stop.is_some() as c_int,
                stop.unwrap_or(0.0),
            )
        }
    }

    /// SetupExperiment, Enter- and ExitInitializationMode, each asserted Ok.
    pub fn init_with(&self, tolerance: Option<f64>, stop: Option<f64>) {
        assert_eq!(self.setup(tolerance, 0.0, stop), OK, "{}", self.messages());
        assert_eq!(self.call0("fmi2EnterInitializationMode"), OK, "{}", self.messages());
        assert_eq!(self.call0("fmi2ExitInitializationMode"), OK, "{}", self.messages());
    }

    pub fn set_many(&self, names: &[&str], values: &[f64]) -> c_int {
        let f: Symbol<unsafe extern "C" fn(*mut c_void, *const u32, usize, *const f64) -> c_int> =
            self.sym("fmi2SetReal");
        let vrs: Vec<u32> = names.iter().map(|n| super::vr_of(&self.u.xml, n)).collect();
        unsafe { f(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    /// fmi2SetReal with raw value references.
    pub fn set_vrs(&self, vrs: &[u32], values: &[f64]) -> c_int {
        let f: Symbol<unsafe extern "C" fn(*mut c_void, *const u32, usize, *const f64) -> c_int> =
            self.sym("fmi2SetReal");
        unsafe { f(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    pub fn set_int(&self, name: &str, v: c_int) -> c_int {
        let f: Symbol<unsafe extern "C" fn(*mut c_void, *const u32, usize, *const c_int) -> c_int> =
            self.sym("fmi2SetInteger");
        let vr = super::vr_of(&self.u.xml, name);
        unsafe { f(self.c, &vr, 1, &v) }
    }

    pub fn get_int(&self, name: &str) -> (c_int, c_int) {
        let f: Symbol<unsafe extern "C" fn(*mut c_void, *const u32, usize, *mut c_int) -> c_int> =
            self.sym("fmi2GetInteger");
        let vr = super::vr_of(&self.u.xml, name);
        let mut v = 0;
        (unsafe { f(self.c, &vr, 1, &mut v) }, v)
    }

    /// fmi2GetFMUstate without asserting: (status, state).
    pub fn try_get_state(&self) -> (c_int, *mut c_void) {
        let f: Symbol<unsafe extern "C" fn(*mut c_void, *mut *mut c_void) -> c_int> = self.sym("fmi2GetFMUstate");
        let mut s = std::ptr::null_mut();
        (unsafe { f(self.c, &mut s) }, s)
    }

    pub fn try_set_state(&self, s: *mut c_void) -> c_int {
        let f: Symbol<unsafe extern "C" fn(*mut c_void, *mut c_void) -> c_int> = self.sym("fmi2SetFMUstate");
        unsafe { f(self.c, s) }
    }

    pub fn free_state(&self, mut s: *mut c_void) {
        let f: Symbol<unsafe extern "C" fn(*mut c_void, *mut *mut c_void) -> c_int> = self.sym("fmi2FreeFMUstate");
        assert_eq!(unsafe { f(self.c, &mut s) }, OK);
    }

    pub fn serialize(&self, s: *mut c_void) -> Vec<u8> {
        let size: Symbol<unsafe extern "C" fn(*mut c_void, *mut c_void, *mut usize) -> c_int> =
            self.sym("fmi2SerializedFMUstateSize");
        let ser: Symbol<unsafe extern "C" fn(*mut c_void, *mut c_void, *mut c_char, usize) -> c_int> =
            self.sym("fmi2SerializeFMUstate");
        let mut n = 0;
        unsafe {
            assert_eq!(size(self.c, s, &mut n), OK);
            let mut bytes = vec![0u8; n];
            assert_eq!(ser(self.c, s, bytes.as_mut_ptr() as *mut c_char, n), OK);
            bytes
        }
    }

    /// fmi2DeSerializeFMUstate: (status, state).
    pub fn deserialize(&self, bytes: &[u8]) -> (c_int, *mut c_void) {
        let de: Symbol<unsafe extern "C" fn(*mut c_void, *const c_char, usize, *mut *mut c_void) -> c_int> =
            self.sym("fmi2DeSerializeFMUstate");
        let mut s = std::ptr::null_mut();
        (unsafe { de(self.c, bytes.as_ptr() as *const c_char, bytes.len(), &mut s) }, s)
    }

    /// fmi2GetRealStatus(fmi2LastSuccessfulTime).
    pub fn last_successful_time(&self) -> f64 {
        let f: Symbol<unsafe extern "C" fn(*mut c_void, c_int, *mut f64) -> c_int> = self.sym("fmi2GetRealStatus");
        let mut t = f64::NAN;
        assert_eq!(unsafe { f(self.c, 2, &mut t) }, OK, "{}", self.messages());
        t
    }

    /// fmi2GetBooleanStatus(fmi2Terminated).
    pub fn terminated(&self) -> bool {
        let f: Symbol<unsafe extern "C" fn(*mut c_void, c_int, *mut c_int) -> c_int> = self.sym("fmi2GetBooleanStatus");
        let mut v = 0;
        assert_eq!(unsafe { f(self.c, 3, &mut v) }, OK, "{}", self.messages());
        v != 0
    }
}

impl Drop for Fmu2<'_> {
    fn drop(&mut self) {
        let f: Symbol<unsafe extern "C" fn(*mut c_void)> = self.sym("fmi2FreeInstance");
        unsafe { f(self.c) };
    }
}

/// An FMI 3 instance.
pub struct Fmu3<'a> {
    pub u: &'a Unpacked,
    pub c: *mut c_void,
    pub log: Box<Log>,
}

impl<'a> Fmu3<'a> {
    pub fn sym<T>(&self, name: &str) -> Symbol<'a, T> {
        unsafe { self.u.lib.get(name.as_bytes()).unwrap() }
    }

    pub fn try_new(u: &'a Unpacked, token: &str, resources: Option<&str>) -> (Option<Self>, Vec<String>) {
        let log: Box<Log> = Box::new(Mutex::new(Vec::new()));
        let f: Symbol<Fmi3Instantiate> = unsafe { u.lib.get(b"fmi3InstantiateCoSimulation").unwrap() };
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

    /// An instance for Model Exchange (`fmi3InstantiateModelExchange`).
    pub fn new_model_exchange(u: &'a Unpacked) -> Self {
        type Instantiate = unsafe extern "C" fn(
            *const c_char,
            *const c_char,
            *const c_char,
            bool,
            bool,
            *mut c_void,
            extern "C" fn(*mut c_void, c_int, *const c_char, *const c_char),
        ) -> *mut c_void;
        let log: Box<Log> = Box::new(Mutex::new(Vec::new()));
        let f: Symbol<Instantiate> = unsafe { u.lib.get(b"fmi3InstantiateModelExchange").unwrap() };
        let (name, token) = (CString::new("test3me").unwrap(), CString::new(super::guid_of(&u.xml)).unwrap());
        let res = CString::new(format!("{}/resources/", u.dir.display())).unwrap();
        let env = &*log as *const Log as *mut c_void;
        let c = unsafe { f(name.as_ptr(), token.as_ptr(), res.as_ptr(), false, false, env, logger3) };
        assert!(!c.is_null(), "{:?}", log.lock().unwrap());
        Fmu3 { u, c, log }
    }

    pub fn new(u: &'a Unpacked) -> Self {
        let res = format!("{}/resources/", u.dir.display());
        Self::try_new(u, &super::guid_of(&u.xml), Some(&res)).0.expect("instantiate")
    }

    pub fn init(&self) {
        let f: Symbol<unsafe extern "C" fn(*mut c_void, bool, f64, f64, bool, f64) -> c_int> =
            self.sym("fmi3EnterInitializationMode");
        assert_eq!(unsafe { f(self.c, false, 0.0, 0.0, false, 0.0) }, OK);
        let f: Symbol<unsafe extern "C" fn(*mut c_void) -> c_int> = self.sym("fmi3ExitInitializationMode");
        assert_eq!(unsafe { f(self.c) }, OK);
    }

    pub fn set(&self, name: &str, v: f64) -> c_int {
        let f: Symbol<unsafe extern "C" fn(*mut c_void, *const u32, usize, *const f64, usize) -> c_int> =
            self.sym("fmi3SetFloat64");
        let vr = super::vr_of(&self.u.xml, name);
        unsafe { f(self.c, &vr, 1, &v, 1) }
    }

    pub fn get(&self, name: &str, n: usize) -> Vec<f64> {
        let f: Symbol<unsafe extern "C" fn(*mut c_void, *const u32, usize, *mut f64, usize) -> c_int> =
            self.sym("fmi3GetFloat64");
        let vr = super::vr_of(&self.u.xml, name);
        let mut out = vec![f64::NAN; n];
        assert_eq!(unsafe { f(self.c, &vr, 1, out.as_mut_ptr(), n) }, OK, "{:?}", self.log.lock().unwrap());
        out
    }

    /// (status, terminate, lastSuccessfulTime)
    pub fn step(&self, t: f64, h: f64) -> (c_int, bool, f64) {
        type Step =
            unsafe extern "C" fn(*mut c_void, f64, f64, bool, *mut bool, *mut bool, *mut bool, *mut f64) -> c_int;
        let f: Symbol<Step> = self.sym("fmi3DoStep");
        let (mut ev, mut term, mut early, mut last) = (true, false, true, f64::NAN);
        let s = unsafe { f(self.c, t, h, false, &mut ev, &mut term, &mut early, &mut last) };
        assert!(!ev && !early);
        (s, term, last)
    }

    pub fn serialize_state(&self) -> Vec<u8> {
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

    /// fmi3EnterInitializationMode and fmi3ExitInitializationMode: (status, status).
    pub fn enter_exit(&self, tolerance: Option<f64>, stop: Option<f64>) -> (c_int, c_int) {
        let f: Symbol<unsafe extern "C" fn(*mut c_void, bool, f64, f64, bool, f64) -> c_int> =
            self.sym("fmi3EnterInitializationMode");
        let a = unsafe {
            f(self.c, tolerance.is_some(), tolerance.unwrap_or(0.0), 0.0, stop.is_some(), stop.unwrap_or(0.0))
        };
        let g: Symbol<unsafe extern "C" fn(*mut c_void) -> c_int> = self.sym("fmi3ExitInitializationMode");
        (a, unsafe { g(self.c) })
    }

    pub fn call0(&self, name: &str) -> c_int {
        let f: Symbol<unsafe extern "C" fn(*mut c_void) -> c_int> = self.sym(name);
        unsafe { f(self.c) }
    }

    pub fn set_i64(&self, name: &str, v: i64) -> c_int {
        let f: Symbol<unsafe extern "C" fn(*mut c_void, *const u32, usize, *const i64, usize) -> c_int> =
            self.sym("fmi3SetInt64");
        let vr = super::vr_of(&self.u.xml, name);
        unsafe { f(self.c, &vr, 1, &v, 1) }
    }

    pub fn get_i64(&self, name: &str) -> (c_int, i64) {
        let f: Symbol<unsafe extern "C" fn(*mut c_void, *const u32, usize, *mut i64, usize) -> c_int> =
            self.sym("fmi3GetInt64");
        let vr = super::vr_of(&self.u.xml, name);
        let mut v = 0;
        (unsafe { f(self.c, &vr, 1, &mut v, 1) }, v)
    }

    pub fn messages(&self) -> String {
        self.log.lock().unwrap().join("\n")
    }

    pub fn deserialize_state(&self, bytes: &[u8]) {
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
