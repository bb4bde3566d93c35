//! Fuzzing the FMU binaries: seeded random FMI 2 and FMI 3 call sequences through the C ABI,
//! with valid pointers and with values and value references drawn from the variable table, its
//! start values, and values no model can use (NaN, ±inf, ±1e300, unknown references, wrong
//! counts, mutated serialised states). Each batch of sequences runs in a child process of this
//! binary, so a crash is caught and its seed reported; a watchdog fails a sequence that runs
//! past the work bound.
//!
//! Asserted for every call: a status code FMI knows (never Fatal), an Error wherever the call
//! order of the standard (as the FMU documents it) or the arguments require one, and no Error
//! where the standard allows the call and the arguments are valid (getters of a running
//! instance, setters with values on or within the declared bounds, FMU states saved and
//! serialised by the instance, Terminate); values from every getter that returns Ok finite and
//! within their declared bounds; and the time a step reaches. Values are probed exactly on and
//! just past every declared bound, value references repeated in a call, and serialised states
//! mutated byte by byte and field by field (every number of the state, the integrator's
//! memory included).
//!
//! `cargo test --release --test fmu_fuzz` runs 240 sequences (about a minute); with
//! `-- --ignored` it runs 4000. `TILTPAD_FUZZ_SEQUENCES=N` and `TILTPAD_FUZZ_SEED=S` choose
//! others; a failure names the seed to rerun it alone.

mod common;

use common::fmi::{Callbacks2, DISCARD, ERROR, OK};
use libloading::Library;
use std::ffi::{CString, c_char, c_int, c_void};
use std::io::{BufRead, BufReader, Write};
use std::process::{Command, Stdio};
use std::time::Duration;

/// A sequence that makes no progress for this long has run past the work bound.
const WATCHDOG: Duration = Duration::from_secs(60);
/// Sequences per child process.
const BATCH: u64 = 20;
/// The largest work bound a sequence sets (`max_step_evaluations`).
const MAX_WORK: i32 = 1000;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if let Some(i) = args.iter().position(|a| a == "--child") {
        let a = &args[i + 1..];
        child(&a[0], a[1].parse().unwrap(), a[2].parse().unwrap(), a[3].parse().unwrap());
        return;
    }
    // `cargo test -- --list` and filters: this binary is one test.
    if args.iter().any(|a| a == "--list") {
        println!("fmu_fuzz: test");
        return;
    }
    let long = args.iter().any(|a| a == "--ignored" || a == "--include-ignored");
    let n: u64 = std::env::var("TILTPAD_FUZZ_SEQUENCES").ok().and_then(|s| s.parse().ok()).unwrap_or(if long {
        4000
    } else {
        240
    });
    let first: u64 = std::env::var("TILTPAD_FUZZ_SEED").ok().and_then(|s| s.parse().ok()).unwrap_or(1);
    parent(first, n);
}

/// The FMUs fuzzed: (label, unpacked directory, FMI version).
fn fmus() -> Vec<(String, std::path::PathBuf, u8)> {
    let mut out = Vec::new();
    for (coupling, version) in [("journal", 2), ("bearing", 2), ("journal", 3), ("bearing", 3)] {
        let dir = common::scratch(&format!("fuzz-{coupling}{version}"));
        let fmu = common::package_fmu("five-pad-lbp.json", coupling, version, &dir);
        let root = dir.join("unpacked");
        common::unzip_stored(&fmu, &root);
        out.push((format!("{coupling}{version}"), root, version));
    }
    // The journal FMUs once more as Model Exchange instances (the child's version argument is
    // 10 + the FMI version for them).
    for version in [2, 3] {
        let root = out.iter().find(|f| f.0 == format!("journal{version}")).unwrap().1.clone();
        out.push((format!("journal{version} Model Exchange"), root, 10 + version));
    }
    out
}

fn parent(first: u64, n: u64) {
    let fmus = fmus();
    let exe = std::env::current_exe().unwrap();
    let mut batches: Vec<(usize, u64, u64)> = Vec::new();
    let mut seed = first;
    let mut k = 0;
    while seed < first + n {
        let to = (seed + BATCH).min(first + n);
        batches.push((k % fmus.len(), seed, to));
        seed = to;
        k += 1;
    }
    let started = std::time::Instant::now();
    let calls = std::sync::atomic::AtomicUsize::new(0);
    let steps = std::sync::atomic::AtomicUsize::new(0);
    let failures = std::sync::Mutex::new(Vec::<String>::new());
    let next = std::sync::atomic::AtomicUsize::new(0);
    // Two children at a time (two cores).
    std::thread::scope(|s| {
        for _ in 0..2 {
            s.spawn(|| {
                loop {
                    let b = next.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
                    let Some(&(f, from, to)) = batches.get(b) else { break };
                    let (label, dir, version) = &fmus[f];
                    match run_batch(&exe, label, dir, *version, from, to) {
                        Ok((c, k)) => {
                            calls.fetch_add(c, std::sync::atomic::Ordering::SeqCst);
                            steps.fetch_add(k, std::sync::atomic::Ordering::SeqCst);
                        }
                        Err(e) => failures.lock().unwrap().push(e),
                    }
                }
            });
        }
    });
    let failures = failures.into_inner().unwrap();
    println!(
        "fmu_fuzz: {n} sequences (seeds {first}..{}), {} calls ({} successful steps) on 4 FMUs (6 interfaces) in {:.1} s; {} failed",
        first + n,
        calls.into_inner(),
        steps.into_inner(),
        started.elapsed().as_secs_f64(),
        failures.len()
    );
    // The line the test harness prints, which CI counts.
    if !failures.is_empty() {
        for f in &failures {
            eprintln!("{f}\n");
        }
        println!("test result: FAILED. 0 passed; 1 failed; 0 ignored; 0 measured; 0 filtered out");
        std::process::exit(1);
    }
    println!("test result: ok. 1 passed; 0 failed; 0 ignored; 0 measured; 0 filtered out");
}

/// Run seeds `from..to` on one FMU in a child: (calls, successful steps), or what went wrong.
fn run_batch(
    exe: &std::path::Path,
    label: &str,
    dir: &std::path::Path,
    version: u8,
    from: u64,
    to: u64,
) -> Result<(usize, usize), String> {
    let mut child = Command::new(exe)
        .args(["--child", &dir.display().to_string(), &version.to_string(), &from.to_string(), &to.to_string()])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let stdout = child.stdout.take().unwrap();
    let (tx, rx) = std::sync::mpsc::channel::<String>();
    std::thread::spawn(move || {
        for line in BufReader::new(stdout).lines().map_while(Result::ok) {
            if tx.send(line).is_err() {
                break;
            }
        }
    });
    let mut current = None;
    let mut calls = (0, 0);
    loop {
        match rx.recv_timeout(WATCHDOG) {
            Ok(line) => {
                if let Some(s) = line.strip_prefix("start ") {
                    current = Some(s.to_string());
                } else if let Some(rest) = line.strip_prefix("done ") {
                    let mut w = rest.split_whitespace().skip(1).map(|c| c.parse::<usize>().unwrap_or(0));
                    calls.0 += w.next().unwrap_or(0);
                    calls.1 += w.next().unwrap_or(0);
                    current = None;
                }
            }
            Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {
                let _ = child.kill();
                let _ = child.wait();
                return Err(format!(
                    "{label}: seed {} made no progress for {} s (past the work bound of {MAX_WORK} evaluations per step)",
                    current.unwrap_or_else(|| "?".into()),
                    WATCHDOG.as_secs()
                ));
            }
            Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => break,
        }
    }
    let out = child.wait_with_output().unwrap();
    if !out.status.success() {
        return Err(format!(
            "{label}: seed {} failed ({}):\n{}",
            current.unwrap_or_else(|| "?".into()),
            out.status,
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    Ok(calls)
}

/// splitmix64: a small, seedable generator.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
    fn chance(&mut self, p: f64) -> bool {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64 <= p
    }
    fn pick<T: Copy>(&mut self, items: &[T]) -> T {
        items[self.below(items.len())]
    }
}

/// Where the host believes the instance is: the FMU's documented state machine.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Phase {
    Instantiated,
    Initialization,
    Stepping,
    Discarded,
    Terminated,
    Error,
    /// After restoring a mutated state: not known until the next Reset.
    Unknown,
}
use Phase::*;

/// A variable of the table: value reference, type name, values it holds, causality.
#[derive(Debug, Clone)]
struct Var {
    vr: u32,
    name: String,
    ty: String,
    count: usize,
    causality: String,
    start: Option<f64>,
    /// Declared bounds (inclusive).
    min: Option<f64>,
    max: Option<f64>,
}

fn variables(xml: &str) -> Vec<Var> {
    let mut out = Vec::new();
    for part in xml.split('<').skip(1) {
        let attr = |name: &str| {
            let key = format!(" {name}=\"");
            part.find(&key).map(|i| {
                let s = &part[i + key.len()..];
                s[..s.find('"').unwrap()].to_string()
            })
        };
        let Some(vr) = attr("valueReference") else { continue };
        if !part.contains(" causality=") {
            continue;
        }
        let ty = part.split_whitespace().next().unwrap().to_string();
        out.push(Var {
            vr: vr.parse().unwrap(),
            name: attr("name").unwrap_or_default(),
            ty: if ty == "ScalarVariable" { String::new() } else { ty },
            count: 1,
            causality: attr("causality").unwrap(),
            start: attr("start").and_then(|s| s.parse().ok()),
            min: attr("min").and_then(|s| s.parse().ok()),
            max: attr("max").and_then(|s| s.parse().ok()),
        });
    }
    // FMI 2 names the type in the child element; FMI 3 arrays give a Dimension.
    let mut k = 0;
    let mut last: Option<usize> = None;
    for part in xml.split('<').skip(1) {
        if part.contains(" valueReference=") && part.contains(" causality=") {
            last = Some(k);
            k += 1;
        } else if let Some(i) = last {
            let tag = part.split_whitespace().next().unwrap_or("").trim_end_matches("/>");
            if out[i].ty.is_empty() && ["Real", "Integer", "Enumeration", "String", "Boolean"].contains(&tag) {
                out[i].ty = tag.to_string();
                let number = |name: &str| {
                    let key = format!(" {name}=\"");
                    part.find(&key).and_then(|j| {
                        let s = &part[j + key.len()..];
                        s[..s.find('"').unwrap()].parse().ok()
                    })
                };
                out[i].start = number("start");
                out[i].min = number("min");
                out[i].max = number("max");
            }
            if tag == "Dimension" {
                let key = " start=\"";
                let j = part.find(key).unwrap();
                let s = &part[j + key.len()..];
                out[i].count = s[..s.find('"').unwrap()].parse().unwrap();
            }
        }
    }
    out
}

/// The log of the calls of one sequence (reported when an assertion fails).
struct Trace {
    seed: u64,
    calls: Vec<String>,
}

impl Trace {
    fn fail(&self, what: &str) -> ! {
        let tail: Vec<&String> = self.calls.iter().rev().take(30).collect::<Vec<_>>().into_iter().rev().collect();
        panic!(
            "seed {}: {what}\nlast calls:\n  {}",
            self.seed,
            tail.iter().map(|s| s.as_str()).collect::<Vec<_>>().join("\n  ")
        );
    }
}

extern "C" fn quiet2(_: *mut c_void, _: *const c_char, _: c_int, _: *const c_char, _: *const c_char, _: *const c_char) {
}
extern "C" fn quiet3(_: *mut c_void, _: c_int, _: *const c_char, _: *const c_char) {}

fn child(dir: &str, version: u8, from: u64, to: u64) {
    let dir = std::path::PathBuf::from(dir);
    let xml = std::fs::read_to_string(dir.join("modelDescription.xml")).unwrap();
    let guid = common::guid_of(&xml);
    let platform = if version % 10 == 2 { "linux64" } else { "x86_64-linux" };
    // SAFETY: our own FMU library.
    let lib = unsafe { Library::new(dir.join(format!("binaries/{platform}/tiltpad.so"))).unwrap() };
    let vars = variables(&xml);
    let out = std::io::stdout();
    for seed in from..to {
        writeln!(out.lock(), "start {seed}").unwrap();
        out.lock().flush().unwrap();
        let calls = match version {
            2 => sequence2(&lib, &dir, &guid, &vars, seed),
            3 => sequence3(&lib, &dir, &guid, &vars, seed),
            v => sequence_exchange(&lib, &dir, &guid, &vars, seed, v - 10),
        };
        writeln!(out.lock(), "done {seed} {} {}", calls.0, calls.1).unwrap();
        if std::env::var_os("TILTPAD_FUZZ_TRACE").is_some() {
            eprintln!("seed {seed}:\n  {}", calls.2.join("\n  "));
        }
        out.lock().flush().unwrap();
    }
}

/// Values drawn for setters: near the variable's start (careful), or anything: start values,
/// scaled, and values no model can use.
fn value(r: &mut Rng, vars: &[Var], vr: u32, careful: bool) -> f64 {
    // Exactly on a declared bound (accepted) or just past it (refused).
    if let Some(v) = known(vars, vr)
        && r.chance(0.15)
    {
        let bounds = [v.min, v.max, v.min.map(f64::next_down), v.max.map(f64::next_up)];
        if let Some(b) = bounds[r.below(if careful { 2 } else { 4 })] {
            return b;
        }
    }
    if careful && let Some(start) = known(vars, vr).and_then(|v| v.start) {
        return start * r.pick(&[1.0, 0.9, 1.1, 1.02]) + r.pick(&[0.0, 0.0, 10.0]);
    }
    let starts: Vec<f64> = vars.iter().filter_map(|v| v.start).collect();
    match r.below(4) {
        0 | 1 => r.pick(&starts) * r.pick(&[1.0, 1.0, 0.5, 2.0, -1.0, 10.0]),
        2 => r.pick(&[0.0, -0.0, 1.0, -1.0, 2.0, 3.0, 733.0, 1500.0, 1e5, 1e7, 1e-6]),
        _ => r.pick(&[f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1e300, -1e300, 1e-300, f64::MAX]),
    }
}

fn int_value(r: &mut Rng) -> i64 {
    r.pick(&[-1, 0, 1, 2, 3, 4, 10, 300, MAX_WORK as i64, i32::MAX as i64, i32::MIN as i64, i64::MAX])
}

/// Value references: of the table (mostly), or unknown.
fn vrs(r: &mut Rng, vars: &[Var], filter: &dyn Fn(&Var) -> bool) -> Vec<u32> {
    let pool: Vec<u32> = vars.iter().filter(|v| filter(v)).map(|v| v.vr).collect();
    let n = r.pick(&[0, 1, 1, 1, 2, 3, 5]);
    let mut out: Vec<u32> = (0..n)
        .map(|_| if pool.is_empty() || r.chance(0.06) { r.pick(&[9999, u32::MAX, 77]) } else { r.pick(&pool) })
        .collect();
    // A reference repeated in one call (its every value is checked, the last one holds).
    if !out.is_empty() && r.chance(0.15) {
        let again = out[r.below(out.len())];
        out.push(again);
    }
    out
}

/// A set call the FMU must accept: every reference known, of the type, a scalar, each value
/// finite and within its declared bounds (inclusive), no parameter after initialisation, and
/// none of the values whose validity depends on others or on the film: the static load's and
/// the external force's magnitudes (each component may be within its bounds and their sum
/// past it), the bearing FMU's journal position (refused where the film cannot carry it), and
/// the speed (a speed of 0 leaves nothing to start from; a change re-evaluates the film).
fn must_accept(vars: &[Var], vrs: &[u32], values: &[f64], ty: &[&str], stepping: bool) -> bool {
    vrs.iter().zip(values).all(|(&vr, &x)| {
        known(vars, vr).is_some_and(|v| {
            ty.contains(&v.ty.as_str())
                && v.count == 1
                && matches!(v.causality.as_str(), "parameter" | "input")
                && !(stepping && v.causality == "parameter")
                && x.is_finite()
                && v.min.is_none_or(|lo| x >= lo)
                && v.max.is_none_or(|hi| x <= hi)
                && !v.name.starts_with("static_load")
                && !v.name.starts_with("external_force")
                && !v.name.starts_with("journal_")
                && v.name != "speed"
        })
    })
}

/// Values a getter returned with OK: finite, parameters and inputs within their declared bounds,
/// film thicknesses and eccentricities positive, forces within 100 times what any film carries
/// (None: all in range).
fn out_of_range(vars: &[Var], vrs: &[u32], out: &[f64]) -> Option<String> {
    // The largest force any oil film carries (50 MPa on L·D) is static_load_x's declared bound:
    // a film force or pad load 100 times that is no bearing's, whatever the speed and
    // unbalance (an integrator memory's 1e307 came back as bearing_force_y).
    let max_force = vars.iter().find(|v| v.name == "static_load_x").and_then(|v| v.max).unwrap_or(f64::INFINITY);
    let mut k = 0;
    for &vr in vrs {
        let v = known(vars, vr)?;
        for &x in &out[k..(k + v.count).min(out.len())] {
            let bad = !x.is_finite()
                || v.min.is_some_and(|lo| x < lo)
                || v.max.is_some_and(|hi| x > hi)
                || (matches!(v.name.as_str(), "min_film_thickness" | "eccentricity") && !(x >= 0.0))
                || ((v.name.starts_with("bearing_force") || v.name.ends_with("load"))
                    && !(x.abs() <= 100.0 * max_force));
            if bad {
                return Some(format!("{} = {x} (declared {:?} to {:?})", v.name, v.min, v.max));
            }
        }
        k += v.count;
    }
    None
}

fn known(vars: &[Var], vr: u32) -> Option<&Var> {
    vars.iter().find(|v| v.vr == vr)
}

/// The checks every call shares: a known status, and Error where one is required.
fn check(t: &Trace, status: c_int, must_error: bool, what: &str) {
    if !(0..=3).contains(&status) {
        t.fail(&format!("{what} returned status {status}"));
    }
    if must_error && status != ERROR {
        t.fail(&format!("{what} returned {status} where the standard requires Error"));
    }
}

/// A call the standard allows here, with arguments the FMU must accept: Error is a failure.
fn check_allowed(t: &Trace, status: c_int, allowed: bool, what: &str) {
    if allowed && status == ERROR {
        t.fail(&format!("{what} is allowed here with these arguments and returned Error"));
    }
}

/// Serialised bytes with a few random changes (bytes, or a number swapped for a bad one).
fn mutate(r: &mut Rng, bytes: &[u8]) -> Vec<u8> {
    // Field by field: one number of the state (any of its leaves, the integrator memory's
    // included) replaced by one no model has.
    if r.chance(0.5)
        && let Ok(mut json) = serde_json::from_slice::<serde_json::Value>(bytes)
    {
        let mut leaves = Vec::new();
        numbers(&json, String::new(), &mut leaves);
        if !leaves.is_empty() {
            let at = leaves[r.below(leaves.len())].clone();
            let bad = r.pick(&[-9.2e18, -1e308, 1e300, 1e307, 0.0, -1.0, 7.0, 1e-300, 2.24e-4]);
            let old = json.pointer(&at).and_then(|v| v.as_f64()).unwrap_or(0.0);
            let new = if r.chance(0.3) { old * r.pick(&[-1.0, 1.5, 1.0 + 1e-4]) } else { bad };
            *json.pointer_mut(&at).unwrap() = serde_json::json!(new);
            return serde_json::to_vec(&json).unwrap();
        }
    }
    let mut b = bytes.to_vec();
    if r.chance(0.5) {
        let text = String::from_utf8_lossy(&b).into_owned();
        let numbers: Vec<usize> = text.match_indices(':').map(|(i, _)| i + 1).collect();
        if let Some(&at) = numbers.get(r.below(numbers.len())) {
            let end = text[at..].find([',', '}', ']']).map_or(text.len(), |e| at + e);
            let bad = r.pick(&["-9.2e18", "-1e308", "1e300", "0", "-1", "7", "null", "\"x\"", "[]"]);
            return format!("{}{bad}{}", &text[..at], &text[end..]).into_bytes();
        }
    }
    for _ in 0..r.pick(&[1, 2, 5]) {
        let i = r.below(b.len());
        b[i] = r.next() as u8;
    }
    b
}

/// The JSON pointers of every number in `v`.
fn numbers(v: &serde_json::Value, at: String, out: &mut Vec<String>) {
    match v {
        serde_json::Value::Number(_) => out.push(at),
        serde_json::Value::Array(a) => a.iter().enumerate().for_each(|(i, x)| numbers(x, format!("{at}/{i}"), out)),
        serde_json::Value::Object(o) => o.iter().for_each(|(k, x)| numbers(x, format!("{at}/{k}"), out)),
        _ => {}
    }
}

/// One FMI 2 sequence; returns the calls made, the steps that succeeded, and the calls.
fn sequence2(lib: &Library, dir: &std::path::Path, guid: &str, vars: &[Var], seed: u64) -> (usize, usize, Vec<String>) {
    type Inst = common::fmi::Fmi2Instantiate;
    type Fn0 = unsafe extern "C" fn(*mut c_void) -> c_int;
    type GetR = unsafe extern "C" fn(*mut c_void, *const u32, usize, *mut f64) -> c_int;
    type SetR = unsafe extern "C" fn(*mut c_void, *const u32, usize, *const f64) -> c_int;
    type GetI = unsafe extern "C" fn(*mut c_void, *const u32, usize, *mut c_int) -> c_int;
    type SetI = unsafe extern "C" fn(*mut c_void, *const u32, usize, *const c_int) -> c_int;
    let sym = |n: &str| -> *const c_void { unsafe { *lib.get::<*const c_void>(n.as_bytes()).unwrap() } };
    macro_rules! f {
        ($name:literal as $t:ty) => {{
            // SAFETY: the symbol has this FMI signature.
            #[allow(unused_unsafe)]
            let p = unsafe { std::mem::transmute::<*const c_void, $t>(sym($name)) };
            p
        }};
    }
    let mut r = Rng(seed.wrapping_mul(0x2545_f491_4f6c_dd1d) ^ 2);
    let mut t = Trace { seed, calls: Vec::new() };
    let cb = Callbacks2 {
        logger: quiet2,
        allocate: std::ptr::null(),
        free: std::ptr::null(),
        step_finished: std::ptr::null(),
        env: std::ptr::null_mut(),
    };
    let (name, g) = (CString::new("fuzz").unwrap(), CString::new(guid).unwrap());
    let res = CString::new(format!("file://{}/resources", dir.display())).unwrap();
    let inst: Inst = f!("fmi2Instantiate" as Inst);
    let c = unsafe { inst(name.as_ptr(), 1, g.as_ptr(), res.as_ptr(), &cb, 0, 0) };
    if c.is_null() {
        t.fail("instantiate failed");
    }
    let (get_r, set_r): (GetR, SetR) = (f!("fmi2GetReal" as GetR), f!("fmi2SetReal" as SetR));
    let (get_i, set_i): (GetI, SetI) = (f!("fmi2GetInteger" as GetI), f!("fmi2SetInteger" as SetI));
    let work = vars.iter().find(|v| v.ty == "Integer" && v.start == Some(50_000.0)).map(|v| v.vr).unwrap();
    // Prologue: a small work bound, so that no step runs for long.
    let bound = r.pick(&[300, 600, MAX_WORK]);
    let s = unsafe { set_i(c, &work, 1, &bound) };
    check(&t, s, false, "SetInteger(max_step_evaluations)");
    let mut phase = Instantiated;
    let mut time: Option<f64> = Some(0.0);
    let mut states: Vec<(*mut c_void, Phase, Option<f64>)> = Vec::new();
    let len = 8 + r.below(30);
    // Mostly a proper start (SetupExperiment, Enter, Exit), so that sequences reach stepping.
    let mut forced: Vec<usize> = if r.chance(0.85) { vec![2, 1, 0] } else { vec![] };
    for _ in 0..len {
        let careful = !forced.is_empty() || r.chance(0.5);
        let op = if let Some(o) = forced.pop() {
            o
        } else if phase == Error && r.chance(0.5) {
            if !states.is_empty() && r.chance(0.5) { 10 } else { 13 }
        } else if phase == Stepping && r.chance(0.5) {
            3
        } else {
            r.below(16)
        };
        match op {
            0 => {
                let (tol, start, stop) = if careful {
                    (
                        r.chance(0.5).then(|| r.pick(&[1e-6, 1e-5, 1e-4])),
                        r.pick(&[0.0, 1.0]),
                        r.chance(0.3).then_some(5.0),
                    )
                } else {
                    (
                        r.chance(0.5).then(|| r.pick(&[1e-6, 1e-4, 0.5, -1.0, f64::NAN, 1e-9])),
                        r.pick(&[0.0, 0.0, 1.0, -5.0, f64::NAN]),
                        r.chance(0.4).then(|| r.pick(&[0.01, 1.0, -1.0, f64::INFINITY, f64::NAN])),
                    )
                };
                let g: unsafe extern "C" fn(*mut c_void, c_int, f64, f64, c_int, f64) -> c_int =
                    f!("fmi2SetupExperiment"
                        as unsafe extern "C" fn(*mut c_void, c_int, f64, f64, c_int, f64) -> c_int);
                let s = unsafe {
                    g(
                        c,
                        tol.is_some() as c_int,
                        tol.unwrap_or(0.0),
                        start,
                        stop.is_some() as c_int,
                        stop.unwrap_or(0.0),
                    )
                };
                t.calls.push(format!("SetupExperiment({tol:?}, {start}, {stop:?}) = {s}"));
                let bad = !start.is_finite()
                    || tol.is_some_and(|x| !(x > 0.0 && x < 0.1))
                    || stop.is_some_and(|x| !(x.is_finite() && x >= start));
                check(&t, s, phase != Instantiated && phase != Unknown || bad, "SetupExperiment");
                if s == OK && start.is_finite() {
                    time = Some(start);
                }
                phase = if s == ERROR { Error } else { phase };
            }
            1 => {
                let s = unsafe { f!("fmi2EnterInitializationMode" as Fn0)(c) };
                t.calls.push(format!("EnterInitializationMode = {s}"));
                check(&t, s, !matches!(phase, Instantiated | Unknown), "EnterInitializationMode");
                phase = if s == OK { Initialization } else { Error };
            }
            2 => {
                let s = unsafe { f!("fmi2ExitInitializationMode" as Fn0)(c) };
                t.calls.push(format!("ExitInitializationMode = {s}"));
                check(&t, s, !matches!(phase, Initialization | Unknown), "ExitInitializationMode");
                phase = if s == OK { Stepping } else { Error };
            }
            3 => {
                let now = time.unwrap_or(0.0);
                let point = if careful || r.chance(0.9) { now } else { r.pick(&[now + 1.0, -1.0, f64::NAN]) };
                let h = if careful {
                    r.pick(&[1e-5, 1e-4, 1e-4, 5e-4, 1e-3])
                } else {
                    r.pick(&[1e-5, 1e-4, 1e-2, 1.0, 1e300, 0.0, -1e-4, f64::NAN])
                };
                let g = f!("fmi2DoStep" as unsafe extern "C" fn(*mut c_void, f64, f64, c_int) -> c_int);
                let s = unsafe { g(c, point, h, 0) };
                t.calls.push(format!("DoStep({point}, {h}) = {s}"));
                let wrong_point = time.is_some() && (point.is_nan() || (point - now).abs() > 1e-9 * now.abs().max(1.0));
                let bad = !(h.is_finite() && h > 0.0) || wrong_point;
                check(&t, s, !matches!(phase, Stepping | Unknown) || bad, "DoStep");
                match s {
                    OK => {
                        time = time.map(|x| x + h);
                        phase = Stepping;
                    }
                    DISCARD => {
                        let q = f!("fmi2GetRealStatus" as unsafe extern "C" fn(*mut c_void, c_int, *mut f64) -> c_int);
                        let mut last = f64::NAN;
                        let s = unsafe { q(c, 2, &mut last) };
                        check(&t, s, false, "GetRealStatus after a discard");
                        if !(last.is_finite() && last >= point && last <= point + h) {
                            t.fail(&format!("lastSuccessfulTime {last} outside the step [{point}, {}]", point + h));
                        }
                        time = Some(last);
                        phase = Discarded;
                    }
                    _ => phase = Error,
                }
            }
            4 | 5 => {
                let ask = vrs(&mut r, vars, &|v| v.ty == "Real");
                let mut out = vec![f64::NAN; ask.len()];
                let s = unsafe { get_r(c, ask.as_ptr(), ask.len(), out.as_mut_ptr()) };
                t.calls.push(format!("GetReal({ask:?}) = {s}"));
                let bad = ask.iter().any(|&vr| known(vars, vr).is_none_or(|v| v.ty != "Real"));
                let allowed = matches!(phase, Initialization | Stepping | Discarded | Terminated | Error | Unknown);
                check(&t, s, !allowed || bad, "GetReal");
                // A running instance always answers (issue 21: a journal the film could not carry
                // left it unreadable).
                check_allowed(&t, s, !bad && matches!(phase, Stepping | Discarded | Terminated), "GetReal");
                if s == OK
                    && let Some(what) = out_of_range(vars, &ask, &out)
                {
                    t.fail(&format!("GetReal returned Ok with {what}"));
                }
                if s == ERROR {
                    phase = Error;
                }
            }
            6 | 7 => {
                let to = vrs(&mut r, vars, &|v| v.ty == "Real" && v.causality != "output");
                let values: Vec<f64> = to.iter().map(|&vr| value(&mut r, vars, vr, careful)).collect();
                let s = unsafe { set_r(c, to.as_ptr(), to.len(), values.as_ptr()) };
                t.calls.push(format!("SetReal({to:?}, {values:?}) = {s}"));
                let bad = to.iter().any(|&vr| known(vars, vr).is_none_or(|v| v.ty != "Real"));
                let nan = values.iter().any(|v| !v.is_finite());
                let allowed = matches!(phase, Instantiated | Initialization | Stepping | Unknown);
                check(&t, s, !allowed || bad || nan, "SetReal");
                let valid = must_accept(vars, &to, &values, &["Real"], phase == Stepping);
                check_allowed(&t, s, valid && matches!(phase, Instantiated | Initialization | Stepping), "SetReal");
                if s == ERROR {
                    phase = Error;
                }
            }
            8 => {
                let to = vrs(&mut r, vars, &|v| matches!(v.ty.as_str(), "Integer" | "Enumeration"));
                let values: Vec<c_int> =
                    (0..to.len()).map(|_| int_value(&mut r).clamp(i32::MIN as i64, i32::MAX as i64) as c_int).collect();
                let values: Vec<c_int> =
                    values.into_iter().map(|v| if v > MAX_WORK && v < i32::MAX { MAX_WORK } else { v }).collect();
                let s = unsafe { set_i(c, to.as_ptr(), to.len(), values.as_ptr()) };
                t.calls.push(format!("SetInteger({to:?}, {values:?}) = {s}"));
                let bad = to
                    .iter()
                    .any(|&vr| known(vars, vr).is_none_or(|v| !matches!(v.ty.as_str(), "Integer" | "Enumeration")));
                let allowed = matches!(phase, Instantiated | Initialization | Stepping | Unknown);
                check(&t, s, !allowed || bad, "SetInteger");
                let as_f64: Vec<f64> = values.iter().map(|&v| v as f64).collect();
                // Enumerations declare their items, not bounds: only the Integer is probed.
                let valid = must_accept(vars, &to, &as_f64, &["Integer"], phase == Stepping);
                check_allowed(&t, s, valid && matches!(phase, Instantiated | Initialization | Stepping), "SetInteger");
                if s == ERROR {
                    phase = Error;
                }
                let mut out = vec![0; to.len()];
                let s = unsafe { get_i(c, to.as_ptr(), to.len(), out.as_mut_ptr()) };
                t.calls.push(format!("GetInteger({to:?}) = {s}"));
                check(&t, s, false, "GetInteger status");
                if s == ERROR {
                    phase = Error;
                }
            }
            9 => {
                let g = f!("fmi2GetFMUstate" as unsafe extern "C" fn(*mut c_void, *mut *mut c_void) -> c_int);
                let mut st = std::ptr::null_mut();
                let s = unsafe { g(c, &mut st) };
                t.calls.push(format!("GetFMUstate = {s}"));
                // FMI 2.0.4 section 4.2.4: in every state of an instance, the error state
                // included (where it saves the phase the failed call left: unknown here).
                check(&t, s, false, "GetFMUstate");
                check_allowed(&t, s, phase != Unknown, "GetFMUstate");
                if s == OK {
                    states.push((st, if phase == Error { Unknown } else { phase }, time));
                } else {
                    phase = Error;
                }
            }
            10 if !states.is_empty() => {
                let k = r.below(states.len());
                let (st, saved, at) = states[k];
                let g = f!("fmi2SetFMUstate" as unsafe extern "C" fn(*mut c_void, *mut c_void) -> c_int);
                let s = unsafe { g(c, st) };
                t.calls.push(format!("SetFMUstate(#{k}) = {s}"));
                check(&t, s, false, "SetFMUstate status");
                check_allowed(&t, s, saved != Unknown, "SetFMUstate of a state saved by this instance");
                if s == OK {
                    phase = saved;
                    time = at;
                } else {
                    phase = Error;
                }
            }
            11 if !states.is_empty() => {
                // Serialise a state, perhaps mutate it, deserialise and maybe set it.
                let k = r.below(states.len());
                let (st, saved, at) = states[k];
                let size =
                    f!("fmi2SerializedFMUstateSize"
                        as unsafe extern "C" fn(*mut c_void, *mut c_void, *mut usize) -> c_int);
                let ser = f!("fmi2SerializeFMUstate"
                    as unsafe extern "C" fn(*mut c_void, *mut c_void, *mut c_char, usize) -> c_int);
                let de = f!("fmi2DeSerializeFMUstate"
                    as unsafe extern "C" fn(*mut c_void, *const c_char, usize, *mut *mut c_void) -> c_int);
                let mut n = 0;
                let s = unsafe { size(c, st, &mut n) };
                check(&t, s, false, "SerializedFMUstateSize");
                let mut bytes = vec![0u8; n];
                let s = unsafe { ser(c, st, bytes.as_mut_ptr() as *mut c_char, n) };
                check(&t, s, false, "SerializeFMUstate");
                let mutated = r.chance(0.5);
                let bytes = if mutated { mutate(&mut r, &bytes) } else { bytes };
                let mut new = std::ptr::null_mut();
                let s = unsafe { de(c, bytes.as_ptr() as *const c_char, bytes.len(), &mut new) };
                t.calls.push(format!("DeSerializeFMUstate(#{k}, mutated {mutated}) = {s}"));
                check(&t, s, false, "DeSerializeFMUstate status");
                check_allowed(&t, s, !mutated, "DeSerializeFMUstate of a state as serialised");
                if s == OK {
                    states.push((new, if mutated { Unknown } else { saved }, if mutated { None } else { at }));
                } else {
                    phase = Error;
                }
            }
            12 => {
                let g = f!("fmi2Terminate" as Fn0);
                let s = unsafe { g(c) };
                t.calls.push(format!("Terminate = {s}"));
                check(&t, s, !matches!(phase, Stepping | Discarded | Unknown), "Terminate");
                check_allowed(&t, s, matches!(phase, Stepping | Discarded), "Terminate");
                phase = if s == OK { Terminated } else { Error };
            }
            13 => {
                let s = unsafe { f!("fmi2Reset" as Fn0)(c) };
                t.calls.push(format!("Reset = {s}"));
                check(&t, s, false, "Reset");
                if s != OK {
                    t.fail("Reset failed");
                }
                let s = unsafe { set_i(c, &work, 1, &bound) };
                check(&t, s, false, "SetInteger(max_step_evaluations) after Reset");
                phase = Instantiated;
                time = Some(0.0);
                if r.chance(0.7) {
                    forced = vec![2, 1, 0];
                }
            }
            14 => {
                let g = f!("fmi2GetDirectionalDerivative"
                    as unsafe extern "C" fn(
                        *mut c_void,
                        *const u32,
                        usize,
                        *const u32,
                        usize,
                        *const f64,
                        *mut f64,
                    ) -> c_int);
                let u = vrs(&mut r, vars, &|v| v.causality == "output");
                let k = vrs(&mut r, vars, &|v| v.causality == "input");
                let seed_v: Vec<f64> = k.iter().map(|_| r.pick(&[1.0, 0.0, -2.0, 1e300])).collect();
                let mut out = vec![f64::NAN; u.len()];
                let s = unsafe { g(c, u.as_ptr(), u.len(), k.as_ptr(), k.len(), seed_v.as_ptr(), out.as_mut_ptr()) };
                t.calls.push(format!("GetDirectionalDerivative({u:?}, {k:?}, {seed_v:?}) = {s}"));
                let bad = u.iter().any(|&vr| known(vars, vr).is_none_or(|v| v.causality != "output"))
                    || k.iter().any(|&vr| known(vars, vr).is_none_or(|v| v.causality != "input"));
                let allowed = matches!(phase, Initialization | Stepping | Discarded | Terminated | Unknown);
                check(&t, s, !allowed || bad, "GetDirectionalDerivative");
                if s == OK && out.iter().any(|v| !v.is_finite()) {
                    t.fail(&format!("GetDirectionalDerivative returned Ok with {out:?}"));
                }
                if s == ERROR {
                    phase = Error;
                }
            }
            15 => {
                let g = f!("fmi2SetRealInputDerivatives"
                    as unsafe extern "C" fn(*mut c_void, *const u32, usize, *const c_int, *const f64) -> c_int);
                let to = vrs(&mut r, vars, &|v| v.causality == "input");
                let orders: Vec<c_int> = to.iter().map(|_| r.pick(&[1, 1, 2, 0])).collect();
                let values: Vec<f64> = to.iter().map(|_| r.pick(&[100.0, -100.0, 1e6, 0.0, f64::NAN])).collect();
                let s = unsafe { g(c, to.as_ptr(), to.len(), orders.as_ptr(), values.as_ptr()) };
                t.calls.push(format!("SetRealInputDerivatives({to:?}, {orders:?}, {values:?}) = {s}"));
                let allowed = matches!(phase, Instantiated | Initialization | Stepping | Unknown);
                check(&t, s, !allowed, "SetRealInputDerivatives");
                if s == ERROR {
                    phase = Error;
                }
            }
            _ => {
                let g = f!("fmi2GetBooleanStatus" as unsafe extern "C" fn(*mut c_void, c_int, *mut c_int) -> c_int);
                let mut v = 0;
                let s = unsafe { g(c, 3, &mut v) };
                t.calls.push(format!("GetBooleanStatus(fmi2Terminated) = {s}"));
                let allowed = matches!(phase, Stepping | Discarded | Terminated | Error | Unknown);
                check(&t, s, !allowed, "GetBooleanStatus");
                if s == ERROR {
                    phase = Error;
                }
            }
        }
    }
    let free = f!("fmi2FreeFMUstate" as unsafe extern "C" fn(*mut c_void, *mut *mut c_void) -> c_int);
    for (mut st, _, _) in states {
        unsafe { free(c, &mut st) };
    }
    unsafe { f!("fmi2FreeInstance" as unsafe extern "C" fn(*mut c_void))(c) };
    let steps = t.calls.iter().filter(|c| c.starts_with("DoStep(") && c.contains(") = 0")).count();
    (t.calls.len(), steps, t.calls)
}

/// One FMI 3 sequence; returns the calls made, the steps that succeeded, and the calls.
fn sequence3(
    lib: &Library,
    dir: &std::path::Path,
    token: &str,
    vars: &[Var],
    seed: u64,
) -> (usize, usize, Vec<String>) {
    type Inst = common::fmi::Fmi3Instantiate;
    type Fn0 = unsafe extern "C" fn(*mut c_void) -> c_int;
    type GetF = unsafe extern "C" fn(*mut c_void, *const u32, usize, *mut f64, usize) -> c_int;
    type SetF = unsafe extern "C" fn(*mut c_void, *const u32, usize, *const f64, usize) -> c_int;
    type GetL = unsafe extern "C" fn(*mut c_void, *const u32, usize, *mut i64, usize) -> c_int;
    type SetL = unsafe extern "C" fn(*mut c_void, *const u32, usize, *const i64, usize) -> c_int;
    type SetW = unsafe extern "C" fn(*mut c_void, *const u32, usize, *const i32, usize) -> c_int;
    type Step = unsafe extern "C" fn(*mut c_void, f64, f64, bool, *mut bool, *mut bool, *mut bool, *mut f64) -> c_int;
    let sym = |n: &str| -> *const c_void { unsafe { *lib.get::<*const c_void>(n.as_bytes()).unwrap() } };
    macro_rules! f {
        ($name:literal as $t:ty) => {{
            // SAFETY: the symbol has this FMI signature.
            #[allow(unused_unsafe)]
            let p = unsafe { std::mem::transmute::<*const c_void, $t>(sym($name)) };
            p
        }};
    }
    let mut r = Rng(seed.wrapping_mul(0x2545_f491_4f6c_dd1d) ^ 3);
    let mut t = Trace { seed, calls: Vec::new() };
    let (name, tok) = (CString::new("fuzz3").unwrap(), CString::new(token).unwrap());
    let res = CString::new(format!("{}/resources/", dir.display())).unwrap();
    let inst = f!("fmi3InstantiateCoSimulation" as Inst);
    let c = unsafe {
        inst(
            name.as_ptr(),
            tok.as_ptr(),
            res.as_ptr(),
            false,
            false,
            false,
            false,
            std::ptr::null(),
            0,
            std::ptr::null_mut(),
            quiet3,
            std::ptr::null(),
        )
    };
    if c.is_null() {
        t.fail("instantiate failed");
    }
    let (get_f, set_f) = (f!("fmi3GetFloat64" as GetF), f!("fmi3SetFloat64" as SetF));
    let (get_l, set_l) = (f!("fmi3GetInt64" as GetL), f!("fmi3SetInt64" as SetL));
    let set_w = f!("fmi3SetInt32" as SetW);
    let step = f!("fmi3DoStep" as Step);
    let work = vars.iter().find(|v| v.ty == "Int32").map(|v| v.vr).unwrap();
    let bound = r.pick(&[300, 600, MAX_WORK]);
    check(&t, unsafe { set_w(c, &work, 1, &bound, 1) }, false, "SetInt32(max_step_evaluations)");
    let mut phase = Instantiated;
    let mut time: Option<f64> = Some(0.0);
    let mut states: Vec<(*mut c_void, Phase, Option<f64>)> = Vec::new();
    let count_of = |vrs: &[u32]| -> usize { vrs.iter().map(|&vr| known(vars, vr).map_or(1, |v| v.count)).sum() };
    let len = 8 + r.below(30);
    let mut forced: Vec<usize> = if r.chance(0.85) { vec![1, 0] } else { vec![] };
    for _ in 0..len {
        let careful = !forced.is_empty() || r.chance(0.5);
        let op = if let Some(o) = forced.pop() {
            o
        } else if phase == Error && r.chance(0.5) {
            if !states.is_empty() && r.chance(0.5) { 9 } else { 11 }
        } else if phase == Stepping && r.chance(0.5) {
            2
        } else {
            r.below(12)
        };
        match op {
            0 => {
                let (tol, stop, start) = if careful {
                    (r.chance(0.5).then(|| r.pick(&[1e-6, 1e-4])), r.chance(0.3).then_some(5.0), r.pick(&[0.0, 2.0]))
                } else {
                    (
                        r.chance(0.5).then(|| r.pick(&[1e-6, 1e-4, 0.5, -1.0, f64::NAN])),
                        r.chance(0.4).then(|| r.pick(&[0.01, 1.0, -1.0, f64::NAN])),
                        r.pick(&[0.0, 0.0, 2.0, f64::NAN]),
                    )
                };
                let g = f!("fmi3EnterInitializationMode"
                    as unsafe extern "C" fn(*mut c_void, bool, f64, f64, bool, f64) -> c_int);
                let s = unsafe { g(c, tol.is_some(), tol.unwrap_or(0.0), start, stop.is_some(), stop.unwrap_or(0.0)) };
                t.calls.push(format!("EnterInitializationMode({tol:?}, {start}, {stop:?}) = {s}"));
                let bad = !start.is_finite()
                    || tol.is_some_and(|x| !(x > 0.0 && x < 0.1))
                    || stop.is_some_and(|x| !(x.is_finite() && x >= start));
                check(&t, s, !matches!(phase, Instantiated | Unknown) || bad, "EnterInitializationMode");
                if s == OK {
                    phase = Initialization;
                    time = Some(start);
                } else {
                    phase = Error;
                }
            }
            1 => {
                let s = unsafe { f!("fmi3ExitInitializationMode" as Fn0)(c) };
                t.calls.push(format!("ExitInitializationMode = {s}"));
                check(&t, s, !matches!(phase, Initialization | Unknown), "ExitInitializationMode");
                phase = if s == OK { Stepping } else { Error };
            }
            2 => {
                let now = time.unwrap_or(0.0);
                let point = if careful || r.chance(0.9) { now } else { r.pick(&[now + 1.0, f64::NAN]) };
                let h = if careful {
                    r.pick(&[1e-5, 1e-4, 1e-4, 5e-4, 1e-3])
                } else {
                    r.pick(&[1e-5, 1e-2, 1.0, 1e300, 0.0, f64::NAN])
                };
                let (mut ev, mut term, mut early, mut last) = (true, true, true, f64::NAN);
                let s = unsafe { step(c, point, h, false, &mut ev, &mut term, &mut early, &mut last) };
                t.calls.push(format!("DoStep({point}, {h}) = {s}, terminate {term}, last {last}"));
                let wrong_point = time.is_some() && (point.is_nan() || (point - now).abs() > 1e-9 * now.abs().max(1.0));
                check(
                    &t,
                    s,
                    !matches!(phase, Stepping | Unknown) || !h.is_finite() || h <= 0.0 || wrong_point,
                    "DoStep",
                );
                match s {
                    OK => {
                        if let Some(x) = time
                            && last != x + h
                        {
                            t.fail(&format!("lastSuccessfulTime {last} after a step from {x} of {h}"));
                        }
                        time = Some(last);
                        phase = Stepping;
                    }
                    DISCARD => {
                        if !(last.is_finite() && last >= point && last <= point + h) {
                            t.fail(&format!("lastSuccessfulTime {last} outside the step [{point}, {}]", point + h));
                        }
                        time = Some(last);
                        phase = Discarded;
                    }
                    _ => phase = Error,
                }
            }
            3 | 4 => {
                let ask = vrs(&mut r, vars, &|v| v.ty == "Float64");
                let n = if r.chance(0.85) { count_of(&ask) } else { r.pick(&[0, 1, 7, 64]) };
                let mut out = vec![f64::NAN; n];
                let s = unsafe { get_f(c, ask.as_ptr(), ask.len(), out.as_mut_ptr(), n) };
                t.calls.push(format!("GetFloat64({ask:?}, n {n}) = {s}"));
                let bad =
                    ask.iter().any(|&vr| known(vars, vr).is_none_or(|v| v.ty != "Float64")) || n != count_of(&ask);
                // FMI 3 getters are allowed in Instantiated too (they return the start values).
                let allowed = matches!(
                    phase,
                    Instantiated | Initialization | Stepping | Discarded | Terminated | Error | Unknown
                );
                check(&t, s, !allowed || bad, "GetFloat64");
                check_allowed(&t, s, !bad && matches!(phase, Stepping | Discarded | Terminated), "GetFloat64");
                if s == OK
                    && let Some(what) = out_of_range(vars, &ask, &out)
                {
                    t.fail(&format!("GetFloat64 returned Ok with {what}"));
                }
                if s == ERROR {
                    phase = Error;
                }
            }
            5 | 6 => {
                let to = vrs(&mut r, vars, &|v| v.ty == "Float64" && v.causality != "output");
                let values: Vec<f64> = to.iter().map(|&vr| value(&mut r, vars, vr, careful)).collect();
                let s = unsafe { set_f(c, to.as_ptr(), to.len(), values.as_ptr(), values.len()) };
                t.calls.push(format!("SetFloat64({to:?}, {values:?}) = {s}"));
                let bad = to.iter().any(|&vr| known(vars, vr).is_none_or(|v| v.ty != "Float64" || v.count != 1))
                    || values.iter().any(|v| !v.is_finite());
                check(&t, s, !matches!(phase, Instantiated | Initialization | Stepping | Unknown) || bad, "SetFloat64");
                let valid = must_accept(vars, &to, &values, &["Float64"], phase == Stepping);
                check_allowed(&t, s, valid && matches!(phase, Instantiated | Initialization | Stepping), "SetFloat64");
                if s == ERROR {
                    phase = Error;
                }
            }
            7 => {
                let to = vrs(&mut r, vars, &|v| v.ty == "Enumeration");
                let values: Vec<i64> = to.iter().map(|_| int_value(&mut r)).collect();
                let s = unsafe { set_l(c, to.as_ptr(), to.len(), values.as_ptr(), values.len()) };
                t.calls.push(format!("SetInt64({to:?}, {values:?}) = {s}"));
                let bad = to.iter().any(|&vr| known(vars, vr).is_none_or(|v| v.ty != "Enumeration"));
                check(&t, s, !matches!(phase, Instantiated | Initialization | Stepping | Unknown) || bad, "SetInt64");
                if s == ERROR {
                    phase = Error;
                }
                let mut out = vec![0i64; to.len()];
                let s = unsafe { get_l(c, to.as_ptr(), to.len(), out.as_mut_ptr(), out.len()) };
                t.calls.push(format!("GetInt64({to:?}) = {s}"));
                check(&t, s, false, "GetInt64 status");
                if s == ERROR {
                    phase = Error;
                }
            }
            8 => {
                let g = f!("fmi3GetFMUState" as unsafe extern "C" fn(*mut c_void, *mut *mut c_void) -> c_int);
                let mut st = std::ptr::null_mut();
                let s = unsafe { g(c, &mut st) };
                t.calls.push(format!("GetFMUState = {s}"));
                check(
                    &t,
                    s,
                    !matches!(phase, Instantiated | Initialization | Stepping | Discarded | Terminated | Unknown),
                    "GetFMUState",
                );
                check_allowed(
                    &t,
                    s,
                    matches!(phase, Instantiated | Initialization | Stepping | Discarded | Terminated),
                    "GetFMUState",
                );
                if s == OK {
                    states.push((st, phase, time));
                } else {
                    phase = Error;
                }
            }
            9 if !states.is_empty() => {
                let k = r.below(states.len());
                let (st, saved, at) = states[k];
                if r.chance(0.5) {
                    let g = f!("fmi3SetFMUState" as unsafe extern "C" fn(*mut c_void, *mut c_void) -> c_int);
                    let s = unsafe { g(c, st) };
                    t.calls.push(format!("SetFMUState(#{k}) = {s}"));
                    check(&t, s, false, "SetFMUState status");
                    check_allowed(&t, s, saved != Unknown, "SetFMUState of a state saved by this instance");
                    if s == OK {
                        phase = saved;
                        time = at;
                    } else {
                        phase = Error;
                    }
                } else {
                    let size = f!("fmi3SerializedFMUStateSize"
                        as unsafe extern "C" fn(*mut c_void, *mut c_void, *mut usize) -> c_int);
                    let ser = f!("fmi3SerializeFMUState"
                        as unsafe extern "C" fn(*mut c_void, *mut c_void, *mut u8, usize) -> c_int);
                    let de = f!("fmi3DeserializeFMUState"
                        as unsafe extern "C" fn(*mut c_void, *const u8, usize, *mut *mut c_void) -> c_int);
                    let mut n = 0;
                    check(&t, unsafe { size(c, st, &mut n) }, false, "SerializedFMUStateSize");
                    let mut bytes = vec![0u8; n];
                    check(&t, unsafe { ser(c, st, bytes.as_mut_ptr(), n) }, false, "SerializeFMUState");
                    let mutated = r.chance(0.6);
                    let bytes = if mutated { mutate(&mut r, &bytes) } else { bytes };
                    let mut new = std::ptr::null_mut();
                    let s = unsafe { de(c, bytes.as_ptr(), bytes.len(), &mut new) };
                    t.calls.push(format!("DeserializeFMUState(#{k}, mutated {mutated}) = {s}"));
                    check(&t, s, false, "DeserializeFMUState status");
                    check_allowed(&t, s, !mutated, "DeserializeFMUState of a state as serialised");
                    if s == OK {
                        states.push((new, if mutated { Unknown } else { saved }, if mutated { None } else { at }));
                    } else {
                        phase = Error;
                    }
                }
            }
            10 => {
                let s = unsafe { f!("fmi3Terminate" as Fn0)(c) };
                t.calls.push(format!("Terminate = {s}"));
                check(&t, s, !matches!(phase, Stepping | Discarded | Unknown), "Terminate");
                check_allowed(&t, s, matches!(phase, Stepping | Discarded), "Terminate");
                phase = if s == OK { Terminated } else { Error };
            }
            _ => {
                let s = unsafe { f!("fmi3Reset" as Fn0)(c) };
                t.calls.push(format!("Reset = {s}"));
                if s != OK {
                    t.fail("Reset failed");
                }
                check(&t, unsafe { set_w(c, &work, 1, &bound, 1) }, false, "SetInt32 after Reset");
                phase = Instantiated;
                time = Some(0.0);
                if r.chance(0.7) {
                    forced = vec![1, 0];
                }
            }
        }
    }
    let free = f!("fmi3FreeFMUState" as unsafe extern "C" fn(*mut c_void, *mut *mut c_void) -> c_int);
    for (mut st, _, _) in states {
        unsafe { free(c, &mut st) };
    }
    unsafe { f!("fmi3FreeInstance" as unsafe extern "C" fn(*mut c_void))(c) };
    let steps = t.calls.iter().filter(|c| c.starts_with("DoStep(") && c.contains(") = 0")).count();
    (t.calls.len(), steps, t.calls)
}

/// Where a Model Exchange host believes the instance is (FMI 2.0.4 section 3.2.3, FMI 3.0
/// section 3.2).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Me {
    Instantiated,
    Initialization,
    Event,
    Continuous,
    Terminated,
    Error,
}

/// A seeded Model Exchange call sequence on a journal FMU (FMI `version`): the mode changes in
/// and out of order, SetTime, SetContinuousStates (good, wild, NaN, wrong counts), the four
/// state-vector getters, CompletedIntegratorStep, directional derivatives of the derivatives,
/// FMU states, DoStep (always refused), Terminate, Reset. Steps count the derivative
/// evaluations that returned Ok.
fn sequence_exchange(
    lib: &Library,
    dir: &std::path::Path,
    guid: &str,
    vars: &[Var],
    seed: u64,
    version: u8,
) -> (usize, usize, Vec<String>) {
    type Fn0 = unsafe extern "C" fn(*mut c_void) -> c_int;
    type Vec_ = unsafe extern "C" fn(*mut c_void, *mut f64, usize) -> c_int;
    type SetVec = unsafe extern "C" fn(*mut c_void, *const f64, usize) -> c_int;
    type SetTime = unsafe extern "C" fn(*mut c_void, f64) -> c_int;
    type Dd = unsafe extern "C" fn(*mut c_void, *const u32, usize, *const u32, usize, *const f64, *mut f64) -> c_int;
    type Dd3 = unsafe extern "C" fn(
        *mut c_void,
        *const u32,
        usize,
        *const u32,
        usize,
        *const f64,
        usize,
        *mut f64,
        usize,
    ) -> c_int;
    let fmi3 = version == 3;
    let p = if fmi3 { "fmi3" } else { "fmi2" };
    let sym = |n: &str| -> *const c_void { unsafe { *lib.get::<*const c_void>(n.as_bytes()).unwrap() } };
    // SAFETY: each symbol has the FMI signature it is taken as.
    let f0 = |n: &str| unsafe { std::mem::transmute::<*const c_void, Fn0>(sym(&format!("{p}{n}"))) };
    let fv = |n: &str| unsafe { std::mem::transmute::<*const c_void, Vec_>(sym(&format!("{p}{n}"))) };
    let mut r = Rng(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ 0x4d45);
    let mut t = Trace { seed, calls: Vec::new() };
    let name = CString::new("fuzzme").unwrap();
    let token = CString::new(guid).unwrap();
    let callbacks = Callbacks2 {
        logger: quiet2,
        allocate: std::ptr::null(),
        free: std::ptr::null(),
        step_finished: std::ptr::null(),
        env: std::ptr::null_mut(),
    };
    let c = if fmi3 {
        type I3 = unsafe extern "C" fn(
            *const c_char,
            *const c_char,
            *const c_char,
            bool,
            bool,
            *mut c_void,
            extern "C" fn(*mut c_void, c_int, *const c_char, *const c_char),
        ) -> *mut c_void;
        let res = CString::new(format!("{}/resources/", dir.display())).unwrap();
        let f = unsafe { std::mem::transmute::<*const c_void, I3>(sym("fmi3InstantiateModelExchange")) };
        unsafe { f(name.as_ptr(), token.as_ptr(), res.as_ptr(), false, false, std::ptr::null_mut(), quiet3) }
    } else {
        let res = CString::new(format!("file://{}/resources", dir.display())).unwrap();
        let f = unsafe { std::mem::transmute::<*const c_void, common::fmi::Fmi2Instantiate>(sym("fmi2Instantiate")) };
        unsafe { f(name.as_ptr(), 0, token.as_ptr(), res.as_ptr(), &callbacks, 0, 0) }
    };
    if c.is_null() {
        t.fail("Model Exchange instantiate failed");
    }
    let n = 15;
    let derivative_vrs: Vec<u32> = vars.iter().filter(|v| v.name.starts_with("der(")).map(|v| v.vr).collect();
    let state_vrs: Vec<u32> = ["rotor_angle", "journal_x", "journal_y", "journal_vx", "journal_vy"]
        .iter()
        .map(|s| vars.iter().find(|v| v.name == *s).unwrap().vr)
        .collect();
    let derivative_values: usize = derivative_vrs.iter().map(|vr| known(vars, *vr).unwrap().count).sum();
    let mut phase = Me::Instantiated;
    let mut time = 0.0;
    let mut terminated = false;
    // A wild state was set: the film may not carry it, and an evaluation may fail.
    let mut wild = false;
    let mut calls = 0;
    let mut evaluations = 0;
    let running = |ph: Me| matches!(ph, Me::Event | Me::Continuous);
    for _ in 0..40 {
        calls += 1;
        // Mostly the path a host takes (so that continuous time is reached and exercised),
        // else any call; after an error mostly Reset.
        let action = match phase {
            _ if !r.chance(0.65) => r.below(14),
            Me::Instantiated => 0,
            Me::Initialization => r.pick(&[1, 5, 7]),
            Me::Event => r.pick(&[3, 4, 4, 6, 7]),
            Me::Continuous => r.pick(&[5, 6, 6, 7, 7, 7, 8, 12, 13, 2]),
            Me::Terminated | Me::Error => 11,
        };
        let (status, what, allowed, must_error);
        match action {
            0 => {
                status = if fmi3 {
                    type E3 = unsafe extern "C" fn(*mut c_void, bool, f64, f64, bool, f64) -> c_int;
                    let f = unsafe { std::mem::transmute::<*const c_void, E3>(sym("fmi3EnterInitializationMode")) };
                    unsafe { f(c, false, 0.0, 0.0, false, 0.0) }
                } else {
                    type Setup = unsafe extern "C" fn(*mut c_void, c_int, f64, f64, c_int, f64) -> c_int;
                    let f = unsafe { std::mem::transmute::<*const c_void, Setup>(sym("fmi2SetupExperiment")) };
                    let s = unsafe { f(c, 0, 0.0, 0.0, 0, 0.0) };
                    if s == OK { unsafe { f0("EnterInitializationMode")(c) } } else { s }
                };
                what = "EnterInitializationMode";
                (allowed, must_error) = (phase == Me::Instantiated, phase != Me::Instantiated);
                if status == OK {
                    phase = Me::Initialization;
                }
            }
            1 => {
                status = unsafe { f0("ExitInitializationMode")(c) };
                what = "ExitInitializationMode";
                (allowed, must_error) = (phase == Me::Initialization, phase != Me::Initialization);
                if status == OK {
                    phase = Me::Event;
                }
            }
            2 => {
                status = unsafe { f0("EnterEventMode")(c) };
                what = "EnterEventMode";
                (allowed, must_error) = (phase == Me::Continuous, phase != Me::Continuous);
                if status == OK {
                    phase = Me::Event;
                }
            }
            3 => {
                let mut flags = [7u8; 8];
                let mut next = 0.0;
                status = if fmi3 {
                    type U3 = unsafe extern "C" fn(
                        *mut c_void,
                        *mut u8,
                        *mut u8,
                        *mut u8,
                        *mut u8,
                        *mut u8,
                        *mut f64,
                    ) -> c_int;
                    let f = unsafe { std::mem::transmute::<*const c_void, U3>(sym("fmi3UpdateDiscreteStates")) };
                    let [a, b, cc, d, e, ..] = &mut flags;
                    unsafe { f(c, a, b, cc, d, e, &mut next) }
                } else {
                    let mut info = [0 as c_int; 8];
                    type N2 = unsafe extern "C" fn(*mut c_void, *mut c_int) -> c_int;
                    let f = unsafe { std::mem::transmute::<*const c_void, N2>(sym("fmi2NewDiscreteStates")) };
                    let s = unsafe { f(c, info.as_mut_ptr()) };
                    flags[1] = info[1] as u8;
                    s
                };
                what = "NewDiscreteStates";
                (allowed, must_error) = (phase == Me::Event && !wild, phase != Me::Event);
                if status == OK && flags[1] == 1 {
                    terminated = true;
                }
            }
            4 => {
                status = unsafe { f0("EnterContinuousTimeMode")(c) };
                what = "EnterContinuousTimeMode";
                (allowed, must_error) = (phase == Me::Event && !terminated, phase != Me::Event || terminated);
                if status == OK {
                    phase = Me::Continuous;
                }
            }
            5 => {
                let bad = r.chance(0.3);
                let v = if bad {
                    r.pick(&[f64::NAN, -1.0, f64::INFINITY, -1e-9])
                } else {
                    time + r.below(100) as f64 * 1e-5
                };
                let f = unsafe { std::mem::transmute::<*const c_void, SetTime>(sym(&format!("{p}SetTime"))) };
                status = unsafe { f(c, v) };
                what = "SetTime";
                let ok_phase = running(phase) || (phase == Me::Initialization && v == 0.0);
                (allowed, must_error) = (ok_phase && !bad, !ok_phase || bad);
                if status == OK {
                    time = v;
                }
            }
            6 => {
                // The current states, moved a little (careful) or wildly, or bad.
                let mut x = vec![0.0; n];
                let got = unsafe { fv("GetContinuousStates")(c, x.as_mut_ptr(), n) };
                let kind = r.below(5);
                let mut count = n;
                match kind {
                    0 => {
                        for v in x.iter_mut().skip(1).take(4) {
                            *v *= 1.0 + 1e-3 * (r.below(21) as f64 - 10.0) / 10.0;
                        }
                    }
                    1 => {
                        let i = r.below(n);
                        x[i] = r.pick(&[1e300, -1e300, 1e-3, -1e-3, 0.0]);
                    }
                    2 => {
                        let i = r.below(n);
                        x[i] = r.pick(&[f64::NAN, f64::INFINITY, f64::NEG_INFINITY]);
                    }
                    3 => count = r.pick(&[0, 1, 14, 16]),
                    _ => {}
                }
                x.resize(count.max(1), 0.0);
                let f =
                    unsafe { std::mem::transmute::<*const c_void, SetVec>(sym(&format!("{p}SetContinuousStates"))) };
                status = unsafe { f(c, x.as_ptr(), count) };
                what = "SetContinuousStates";
                let bad = kind == 2 || kind == 3;
                let ok_phase = running(phase) && !terminated && got == OK;
                (allowed, must_error) = (ok_phase && !bad, !running(phase) || bad || terminated);
                if status == OK && kind == 1 {
                    wild = true;
                }
            }
            7 => {
                let (func, quantity_n) = r.pick(&[
                    ("GetContinuousStates", n),
                    (if fmi3 { "GetContinuousStateDerivatives" } else { "GetDerivatives" }, n),
                    ("GetNominalsOfContinuousStates", n),
                    ("GetEventIndicators", 1),
                ]);
                let count = if r.chance(0.2) { r.pick(&[0, 2, 14, 16, 1000]) } else { quantity_n };
                let mut out = vec![f64::NAN; count.max(1)];
                status = unsafe { fv(func)(c, out.as_mut_ptr(), count) };
                what = func;
                let ok_phase = matches!(phase, Me::Initialization | Me::Event | Me::Continuous | Me::Terminated);
                let evaluates = func.contains("Derivatives");
                (allowed, must_error) = (
                    ok_phase && count == quantity_n && !(wild && evaluates),
                    count != quantity_n || phase == Me::Instantiated,
                );
                if status == OK {
                    if let Some(v) = out[..count].iter().find(|v| !v.is_finite()) {
                        t.fail(&format!("{func} returned Ok with {v}"));
                    }
                    if evaluates {
                        evaluations += 1;
                    }
                }
            }
            8 => {
                let (mut enter, mut term) = (7u8, 7u8);
                status = if fmi3 {
                    type C3 = unsafe extern "C" fn(*mut c_void, u8, *mut u8, *mut u8) -> c_int;
                    let f = unsafe { std::mem::transmute::<*const c_void, C3>(sym("fmi3CompletedIntegratorStep")) };
                    unsafe { f(c, 1, &mut enter, &mut term) }
                } else {
                    type C2 = unsafe extern "C" fn(*mut c_void, c_int, *mut c_int, *mut c_int) -> c_int;
                    let f = unsafe { std::mem::transmute::<*const c_void, C2>(sym("fmi2CompletedIntegratorStep")) };
                    let (mut e, mut tt) = (7, 7);
                    let s = unsafe { f(c, 1, &mut e, &mut tt) };
                    (enter, term) = (e as u8, tt as u8);
                    s
                };
                what = "CompletedIntegratorStep";
                (allowed, must_error) = (phase == Me::Continuous && !wild, phase != Me::Continuous);
                if status == OK && term == 1 {
                    terminated = true;
                }
                if status == OK && enter != 0 {
                    t.fail("CompletedIntegratorStep asked for an event (the FMU has none but the film limit)");
                }
            }
            9 => {
                status = if fmi3 {
                    type S3 = unsafe extern "C" fn(
                        *mut c_void,
                        f64,
                        f64,
                        bool,
                        *mut bool,
                        *mut bool,
                        *mut bool,
                        *mut f64,
                    ) -> c_int;
                    let f = unsafe { std::mem::transmute::<*const c_void, S3>(sym("fmi3DoStep")) };
                    let (mut a, mut b, mut d, mut e) = (false, false, false, 0.0);
                    unsafe { f(c, time, 1e-4, false, &mut a, &mut b, &mut d, &mut e) }
                } else {
                    type S2 = unsafe extern "C" fn(*mut c_void, f64, f64, c_int) -> c_int;
                    let f = unsafe { std::mem::transmute::<*const c_void, S2>(sym("fmi2DoStep")) };
                    unsafe { f(c, time, 1e-4, 0) }
                };
                what = "DoStep on a Model Exchange instance";
                (allowed, must_error) = (false, true);
            }
            10 => {
                status = unsafe { f0("Terminate")(c) };
                what = "Terminate";
                (allowed, must_error) = (running(phase), !running(phase));
                if status == OK {
                    phase = Me::Terminated;
                }
            }
            11 => {
                status = unsafe { f0("Reset")(c) };
                what = "Reset";
                (allowed, must_error) = (true, false);
                if status == OK {
                    (phase, time, terminated, wild) = (Me::Instantiated, 0.0, false, false);
                }
            }
            12 => {
                // Derivatives with respect to a few journal states, seeds of any size.
                let k = 1 + r.below(state_vrs.len());
                let knowns = &state_vrs[..k];
                let seed_values: Vec<f64> = (0..k).map(|_| r.pick(&[1.0, -2.0, 0.0, 1e300, f64::NAN])).collect();
                let mut out = vec![f64::NAN; derivative_values];
                status = if fmi3 {
                    let f = unsafe { std::mem::transmute::<*const c_void, Dd3>(sym("fmi3GetDirectionalDerivative")) };
                    unsafe {
                        f(
                            c,
                            derivative_vrs.as_ptr(),
                            derivative_vrs.len(),
                            knowns.as_ptr(),
                            k,
                            seed_values.as_ptr(),
                            k,
                            out.as_mut_ptr(),
                            out.len(),
                        )
                    }
                } else {
                    let f = unsafe { std::mem::transmute::<*const c_void, Dd>(sym("fmi2GetDirectionalDerivative")) };
                    unsafe {
                        f(
                            c,
                            derivative_vrs.as_ptr(),
                            derivative_vrs.len(),
                            knowns.as_ptr(),
                            k,
                            seed_values.as_ptr(),
                            out.as_mut_ptr(),
                        )
                    }
                };
                what = "GetDirectionalDerivative of the derivatives";
                let finite = seed_values.iter().all(|v| v.is_finite() && v.abs() < 1e10);
                let ok_phase = matches!(phase, Me::Initialization | Me::Event | Me::Continuous | Me::Terminated);
                (allowed, must_error) = (ok_phase && finite && !wild, phase == Me::Instantiated);
                if status == OK && out.iter().any(|v| !v.is_finite()) {
                    t.fail("GetDirectionalDerivative returned Ok with a value that is not finite");
                }
            }
            _ => {
                // An FMU state saved and restored at once: allowed wherever the instance runs.
                type G = unsafe extern "C" fn(*mut c_void, *mut *mut c_void) -> c_int;
                type S = unsafe extern "C" fn(*mut c_void, *mut c_void) -> c_int;
                type Fr = unsafe extern "C" fn(*mut c_void, *mut *mut c_void) -> c_int;
                let (g, sfn, fr) = if fmi3 {
                    ("fmi3GetFMUState", "fmi3SetFMUState", "fmi3FreeFMUState")
                } else {
                    ("fmi2GetFMUstate", "fmi2SetFMUstate", "fmi2FreeFMUstate")
                };
                let (g, sfn, fr) = unsafe {
                    (
                        std::mem::transmute::<*const c_void, G>(sym(g)),
                        std::mem::transmute::<*const c_void, S>(sym(sfn)),
                        std::mem::transmute::<*const c_void, Fr>(sym(fr)),
                    )
                };
                let mut state = std::ptr::null_mut();
                let got = unsafe { g(c, &mut state) };
                status = if got == OK { unsafe { sfn(c, state) } } else { got };
                if !state.is_null() {
                    unsafe { fr(c, &mut state) };
                }
                what = "GetFMUstate + SetFMUstate";
                (allowed, must_error) = (running(phase) && !wild, false);
            }
        }
        t.calls.push(format!("{what} in {phase:?} -> {status}"));
        if phase == Me::Error {
            // After an error only getters (for diagnosis), Reset and FreeInstance: the rest fail.
            check(&t, status, !matches!(action, 7 | 11 | 12 | 13), what);
        } else {
            check(&t, status, must_error, what);
            check_allowed(&t, status, allowed, what);
        }
        // A state restored in the error state puts back the phase it was saved in (the one
        // before the error), which this host does not track: it resets.
        if phase == Me::Error && action == 13 && status == OK {
            let reset = unsafe { f0("Reset")(c) };
            t.calls.push(format!("Reset after a restore in the error state -> {reset}"));
            check(&t, reset, false, "Reset");
            (phase, time, terminated, wild) = (Me::Instantiated, 0.0, false, false);
            continue;
        }
        if status == ERROR && action != 11 {
            phase = Me::Error;
        }
    }
    let free = unsafe {
        std::mem::transmute::<*const c_void, unsafe extern "C" fn(*mut c_void)>(sym(&format!("{p}FreeInstance")))
    };
    unsafe { free(c) };
    (calls, evaluations, t.calls)
}
