//! The FMU's overhead over the core: one communication step of 0.1 ms through fmi2SetReal (speed
//! and external force) + fmi2DoStep + fmi2GetReal (every output), against `Simulation::step` +
//! `outputs()` on the same case: five-pad LBP at 7000 rpm, rigid 50 kg journal with unbalance
//! 2e-3 kg m, grid 40 × 20, on its steady unbalance orbit (after 50 ms). The synchronous model makes the core's own step cost almost nothing,
//! so its difference is the FMI layer itself.

#[path = "../tests/common/mod.rs"]
mod common;

use criterion::{Criterion, criterion_group, criterion_main};
use libloading::{Library, Symbol};
use std::ffi::{CString, c_char, c_int, c_void};
use tiltpad::dynamics::{Inputs, ModelKind, Rotor, Settings, Simulation, SpeedProfile};

extern "C" fn quiet(_: *mut c_void, _: *const c_char, _: c_int, _: *const c_char, _: *const c_char, _: *const c_char) {}

#[repr(C)]
struct Callbacks {
    logger: extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char, *const c_char),
    rest: [*const c_void; 4],
}

type Inst = unsafe extern "C" fn(
    *const c_char,
    c_int,
    *const c_char,
    *const c_char,
    *const Callbacks,
    c_int,
    c_int,
) -> *mut c_void;
type Call = unsafe extern "C" fn(*mut c_void) -> c_int;
type Setup = unsafe extern "C" fn(*mut c_void, c_int, f64, f64, c_int, f64) -> c_int;
type Real = unsafe extern "C" fn(*mut c_void, *const u32, usize, *mut f64) -> c_int;
type Step = unsafe extern "C" fn(*mut c_void, f64, f64, c_int) -> c_int;

fn bench(c: &mut Criterion) {
    let dir = common::scratch("bench-fmu");
    let fmu = common::package_fmu("five-pad-lbp.json", "journal", 2, &dir);
    let root = dir.join("unpacked");
    common::unzip_stored(&fmu, &root);
    let xml = std::fs::read_to_string(root.join("modelDescription.xml")).unwrap();
    let lib = unsafe { Library::new(root.join("binaries/linux64/tiltpad.so")).unwrap() };
    let cb = Callbacks { logger: quiet, rest: [std::ptr::null(); 4] };
    let outputs: Vec<u32> = xml
        .split("<ScalarVariable ")
        .filter(|v| v.contains("causality=\"output\""))
        .map(|v| common::vr_of(&xml, v.split('"').nth(1).unwrap()))
        .collect();
    let inputs = [
        common::vr_of(&xml, "speed"),
        common::vr_of(&xml, "external_force_x"),
        common::vr_of(&xml, "external_force_y"),
    ];
    let h = 1e-4;
    for (model, kind) in [(1.0, ModelKind::Nonlinear), (3.0, ModelKind::Synchronous)] {
        let label = format!("{kind:?}").to_lowercase();
        // The core.
        let mut rotor = Rotor::rigid(50.0);
        rotor.unbalance = 2e-3;
        let omega = 7000.0 * std::f64::consts::PI / 30.0;
        let inp = Inputs {
            speed: SpeedProfile::Constant(omega),
            static_load: [10670.0, 0.0],
            external: [0.0; 2],
            harmonics: vec![],
        };
        let bearing = common::example("five-pad-lbp.json");
        let mut sim = Simulation::new(bearing, rotor, kind, inp, Settings::default()).unwrap();
        // Past the start-up transient: every iteration then costs the same (a steady orbit).
        sim.step(0.05).unwrap();
        c.bench_function(&format!("core: Simulation::step 0.1 ms + outputs, {label}"), |b| {
            b.iter(|| {
                sim.step(h).unwrap();
                std::hint::black_box(sim.outputs());
            })
        });
        // The same through the FMU.
        unsafe {
            let instantiate: Symbol<Inst> = lib.get(b"fmi2Instantiate").unwrap();
            let (name, guid) = (CString::new("bench").unwrap(), CString::new(common::guid_of(&xml)).unwrap());
            let uri = CString::new(format!("file://{}/resources", root.display())).unwrap();
            let comp = instantiate(name.as_ptr(), 1, guid.as_ptr(), uri.as_ptr(), &cb, 0, 0);
            let setup: Symbol<Setup> = lib.get(b"fmi2SetupExperiment").unwrap();
            let enter: Symbol<Call> = lib.get(b"fmi2EnterInitializationMode").unwrap();
            let exit: Symbol<Call> = lib.get(b"fmi2ExitInitializationMode").unwrap();
            let set: Symbol<Real> = lib.get(b"fmi2SetReal").unwrap();
            let get: Symbol<Real> = lib.get(b"fmi2GetReal").unwrap();
            let step: Symbol<Step> = lib.get(b"fmi2DoStep").unwrap();
            let (unb, mvr) = (common::vr_of(&xml, "unbalance"), common::vr_of(&xml, "model"));
            set(comp, &unb, 1, &2e-3 as *const f64 as *mut f64);
            let seti: Symbol<unsafe extern "C" fn(*mut c_void, *const u32, usize, *const c_int) -> c_int> =
                lib.get(b"fmi2SetInteger").unwrap();
            seti(comp, &mvr, 1, &(model as c_int));
            setup(comp, 0, 0.0, 0.0, 0, 0.0);
            enter(comp);
            assert_eq!(exit(comp), 0);
            let mut t = 0.0;
            for _ in 0..500 {
                assert_eq!(step(comp, t, h, 0), 0);
                t += h;
            }
            let mut values = vec![0.0; outputs.len()];
            let input_values = [omega, 0.0, 0.0];
            c.bench_function(
                &format!(
                    "FMU: fmi2SetReal(3 inputs) + fmi2DoStep 0.1 ms + fmi2GetReal({} outputs), {label}",
                    outputs.len()
                ),
                |b| {
                    b.iter(|| {
                        set(comp, inputs.as_ptr(), 3, input_values.as_ptr() as *mut f64);
                        assert_eq!(step(comp, t, h, 0), 0);
                        t += h;
                        get(comp, outputs.as_ptr(), outputs.len(), values.as_mut_ptr());
                    })
                },
            );
            c.bench_function(&format!("FMU: fmi2DoStep 0.1 ms + fmi2GetReal, no inputs set, {label}"), |b| {
                b.iter(|| {
                    assert_eq!(step(comp, t, h, 0), 0);
                    t += h;
                    get(comp, outputs.as_ptr(), outputs.len(), values.as_mut_ptr());
                })
            });
            let free: Symbol<unsafe extern "C" fn(*mut c_void)> = lib.get(b"fmi2FreeInstance").unwrap();
            free(comp);
        }
    }
}

criterion_group! {
    name = fmu_overhead;
    config = Criterion::default().sample_size(20).measurement_time(std::time::Duration::from_secs(3)).warm_up_time(std::time::Duration::from_millis(500));
    targets = bench
}
criterion_main!(fmu_overhead);
