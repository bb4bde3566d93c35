//! What synchronous coefficients miss, in numbers and plots.
//!
//! The five-pad load-between-pads bearing of the seed's comparison to experiment (7000 rpm,
//! 10.67 kN) under a Jeffcott rotor whose first mode (≈ 70 Hz, 0.6 Ω) sits well below running
//! speed. Each case is computed with the nonlinear model (Reynolds solved at every step), the KC
//! model (pad DOFs kept) and the synchronous 8-coefficient model:
//!
//! (a) forced response to a small force on the journal rotating with the whirl at the first mode
//!     (subsynchronous; the orbits are two-dimensional), to an x force at 2 Ω
//!     (supersynchronous), and to a large rotating force at the first mode (KC's journal orbit at
//!     15 % of the assembled clearance, where the nonlinear model departs from KC): steady disk
//!     orbit;
//! (b) stability near threshold: the cross-coupling Q between the KC and synchronous thresholds,
//!     a small kick, and the growth or decay of the whirl.
//!
//! Run: `cargo run --release --example demonstration [OUTPUT_DIR]` (default `demonstration/`).
//! With the `rerun` feature, `-- --rerun spawn|connect[=URL]|save=FILE.rrd` also records the
//! subsynchronous, the large-amplitude and the near-threshold cases, the three models side by
//! side with the journal's spectrum, the Campbell diagram, the log decrement against
//! cross-coupling, kxx and bxx against the whirl frequency and a summary
//! ([`tiltpad::rerun::comparison`]; one recording per case: `save=demo.rrd` writes
//! `demo-subsynchronous.rrd`, `demo-large.rrd` and `demo-threshold.rrd`):
//! `cargo run --release --features rerun --example demonstration -- --rerun save=demo.rrd`.

use nalgebra::Complex;
use plotters::prelude::*;
use std::f64::consts::PI;
use tiltpad::BearingModel;
use tiltpad::dynamics::linear::{Mode, frequency_response, modes, threshold};
use tiltpad::dynamics::{HarmonicForce, Inputs, ModelKind, Rotor, Settings, Simulation, SpeedProfile};
use tiltpad::equilibrium::equilibrium;
use tiltpad::palette::{model_colour, model_name};
use tiltpad::{Bearing, OperatingPoint};

const MODELS: [ModelKind; 3] = [ModelKind::Nonlinear, ModelKind::Kc, ModelKind::Synchronous];
/// The large-amplitude case: KC's journal orbit as a fraction of the assembled clearance (at 0.3
/// the nonlinear model's film falls below its limit).
const FRACTION: f64 = 0.15;

fn rgb(kind: ModelKind) -> RGBColor {
    let c = model_colour(kind);
    RGBColor(c[0], c[1], c[2])
}

/// The states of each model's run of one case, kept when they are to be recorded.
struct Recorder {
    runs: Option<Vec<Vec<tiltpad::dynamics::Outputs>>>,
}

impl Recorder {
    fn new(keep: bool) -> Self {
        Recorder { runs: keep.then(|| vec![Vec::new(); MODELS.len()]) }
    }
    fn record(&mut self, run: usize, sim: &Simulation) {
        if let Some(r) = self.runs.as_mut() {
            r[run].push(sim.outputs());
        }
    }
}

/// The linear analyses both recordings show: the Campbell diagram (the two lowest damped
/// frequencies against speed) and the least stable mode's log decrement against cross-coupling.
/// (Without the `rerun` feature only the printed summary reads it.)
#[cfg_attr(not(feature = "rerun"), allow(dead_code))]
struct Linear {
    campbell: Vec<(ModelKind, [Vec<[f64; 2]>; 2])>,
    log_decrement: Vec<(ModelKind, Vec<[f64; 2]>)>,
    speeds: Vec<f64>,
    /// At the running speed: the KC bearing's kxx [MN/m] and bxx [kN s/m] against the whirl
    /// frequency [Hz], and the synchronous constants (the KC values at ω = Ω).
    kxx: Vec<[f64; 2]>,
    bxx: Vec<[f64; 2]>,
    sync: (f64, f64),
    /// Spin frequency [Hz].
    spin_hz: f64,
}

fn linear_analyses(
    bearing: &Bearing,
    rotor: &Rotor,
    op: &OperatingPoint,
    q_max: f64,
) -> Result<Linear, Box<dyn std::error::Error>> {
    let mut model = BearingModel::new(bearing.clone());
    let speeds: Vec<f64> = (2..=24).map(|k| 500.0 * k as f64).collect();
    let mut campbell: Vec<(ModelKind, [Vec<[f64; 2]>; 2])> =
        [ModelKind::Kc, ModelKind::Synchronous].into_iter().map(|k| (k, [Vec::new(), Vec::new()])).collect();
    for &rpm in &speeds {
        let o = OperatingPoint::new(rpm, op.load)?;
        let eq = equilibrium(&mut model, &o)?;
        for (kind, lines) in campbell.iter_mut() {
            let mut f: Vec<f64> = modes(&model, &eq, rotor, *kind, 0.0)
                .into_iter()
                // The rotor's modes: heavily damped journal-on-film modes (log dec ≈ 9 at low
                // speed in the KC model) are left out, as Campbell diagrams do.
                .filter(|m| m.frequency > 0.0 && m.log_decrement < 2.0)
                .map(|m| m.frequency / (2.0 * PI))
                .collect();
            f.sort_by(f64::total_cmp);
            for (line, v) in lines.iter_mut().zip(f) {
                line.push([rpm, v]);
            }
        }
    }
    let eq = equilibrium(&mut model, op)?;
    let log_decrement = [ModelKind::Kc, ModelKind::Synchronous]
        .into_iter()
        .map(|kind| {
            let pts = (0..=32)
                .map(|k| {
                    let q = q_max * k as f64 / 32.0;
                    let least = modes(&model, &eq, rotor, kind, q)
                        .into_iter()
                        .filter(|m| m.frequency > 0.0)
                        .map(|m| m.log_decrement)
                        .fold(f64::INFINITY, f64::min);
                    [q * 1e-3, least]
                })
                .collect();
            (kind, pts)
        })
        .collect();
    // The bearing's x-direction coefficients against the whirl frequency: what the synchronous
    // model freezes at ω = Ω.
    let pads = eq.dynamics(&model);
    let at = |ratio: f64| tiltpad::reduction::BearingCoefficients::at_ratio(&pads, ratio, op.omega);
    let (mut kxx, mut bxx) = (Vec::new(), Vec::new());
    for k in 1..=40 {
        let c = at(0.05 * k as f64);
        let hz = c.whirl / (2.0 * PI);
        kxx.push([hz, c.stiffness[(0, 0)] * 1e-6]);
        bxx.push([hz, c.damping[(0, 0)] * 1e-3]);
    }
    let s = at(1.0);
    let sync = (s.stiffness[(0, 0)] * 1e-6, s.damping[(0, 0)] * 1e-3);
    Ok(Linear { campbell, log_decrement, speeds, kxx, bxx, sync, spin_hz: op.omega / (2.0 * PI) })
}

#[cfg(feature = "rerun")]
fn write_comparison(
    target: &Option<tiltpad::rerun::Target>,
    case: &str,
    title: &str,
    bearing: &Bearing,
    eq: &tiltpad::equilibrium::Equilibrium,
    disk: [f64; 2],
    scales: tiltpad::rerun::comparison::Scales,
    linear: &Linear,
    recorder: Recorder,
    summary: &str,
    q: Option<f64>,
    mode_hz: f64,
    whirl_note: &str,
) -> Result<(), String> {
    use tiltpad::rerun::Target;
    use tiltpad::rerun::comparison::{Comparison, Plot, Run};
    let (Some(t), Some(states)) = (target, recorder.runs) else { return Ok(()) };
    let t = match t {
        Target::Save(p) => {
            let stem = p.to_string_lossy().trim_end_matches(".rrd").to_string();
            Target::Save(format!("{stem}-{case}.rrd").into())
        }
        other => other.clone(),
    };
    let mut series = Vec::new();
    for (kind, lines) in &linear.campbell {
        for (k, line) in lines.iter().enumerate() {
            let name = if k == 0 { model_name(*kind).to_string() } else { format!("_{}", model_name(*kind)) };
            series.push((name, model_colour(*kind), line.clone()));
        }
    }
    let (lo, hi) = (linear.speeds[0], linear.speeds[linear.speeds.len() - 1]);
    series.push(("1×".into(), [160, 160, 160], vec![[lo, lo / 60.0], [hi, hi / 60.0]]));
    let campbell = Plot {
        title: "Campbell diagram".into(),
        x_label: "speed [rpm]".into(),
        y_label: "damped frequency [Hz]".into(),
        series,
        width: 100.0,
        equal_axes: false,
    };
    let mut series: Vec<(String, [u8; 3], Vec<[f64; 2]>)> = linear
        .log_decrement
        .iter()
        .map(|(kind, pts)| (model_name(*kind).to_string(), model_colour(*kind), pts.clone()))
        .collect();
    // The recording's cross-coupling, where the two models' curves part.
    if let Some(q) = q {
        let ys = || series.iter().flat_map(|s| s.2.iter().map(|p| p[1]));
        let (lo, hi) = (ys().fold(0.0, f64::min), ys().fold(f64::NEG_INFINITY, f64::max));
        series.push((format!("Q = {:.0}", q * 1e-3), [200, 200, 200], vec![[q * 1e-3, lo], [q * 1e-3, hi]]));
    }
    let decrement = Plot {
        title: "log decrement against Q".into(),
        x_label: "cross-coupling Q [kN/m]".into(),
        y_label: "least log decrement".into(),
        series,
        width: 100.0,
        equal_axes: false,
    };
    // kxx and bxx against the whirl frequency: KC's curve, the synchronous constant, the first
    // mode and 1× marked.
    let coefficient = |what: &str, unit: &str, curve: &[[f64; 2]], constant: f64| {
        let (lo, hi) = curve.iter().fold((constant, constant), |(a, b), p| (a.min(p[1]), b.max(p[1])));
        let hz = |f: f64| vec![[f, lo], [f, hi]];
        let (f0, f1) = (curve[0][0], curve[curve.len() - 1][0]);
        Plot {
            title: format!("{what} against whirl frequency"),
            x_label: "whirl frequency [Hz]".into(),
            y_label: format!("{what} [{unit}]"),
            series: vec![
                ("KC".into(), model_colour(ModelKind::Kc), curve.to_vec()),
                ("synchronous".into(), model_colour(ModelKind::Synchronous), vec![[f0, constant], [f1, constant]]),
                ("mode".into(), [200, 200, 200], hz(mode_hz)),
                ("_1×".into(), [120, 120, 120], hz(linear.spin_hz)),
            ],
            width: 100.0,
            equal_axes: false,
        }
    };
    let kxx = coefficient("kxx", "MN/m", &linear.kxx, linear.sync.0);
    let bxx = coefficient("bxx", "kN s/m", &linear.bxx, linear.sync.1);
    // The journal's x spectrum over the last second (or the last half of the run): the nonlinear
    // model's 2× and its mean shift, which no linear model has.
    let end = states.iter().flat_map(|s| s.last()).map(|o| o.time).fold(0.0, f64::max);
    let from = (end - 1.0).max(0.5 * end);
    let f_max = (2.6 * mode_hz).max(1.2 * linear.spin_hz);
    let mut series = Vec::new();
    let mut means = Vec::new();
    let spectra: Vec<_> = MODELS
        .into_iter()
        .zip(&states)
        .map(|(kind, run)| {
            let x: Vec<(f64, f64)> =
                run.iter().filter(|o| o.time >= from).map(|o| (o.time, (o.journal[0] - eq.x) * 1e6)).collect();
            (kind, spectrum(&x, f_max))
        })
        .collect();
    let peak = spectra.iter().flat_map(|s| s.1.1.iter().map(|p| p[1])).fold(0.0, f64::max);
    for (kind, (mean, pts)) in &spectra {
        let pts: Vec<[f64; 2]> = pts.iter().map(|p| [p[0], p[1].max(1e-6 * peak).log10()]).collect();
        series.push((model_name(*kind).to_string(), model_colour(*kind), pts));
        means.push(format!("{} {mean:+.4} µm", model_name(*kind)));
    }
    let summary = format!(
        "{summary}\n**Journal x spectrum** ({from:.1}–{end:.1} s, the plot at the bottom right): the mean shift \
         from the static position, {}; only the nonlinear model has harmonics of the whirl (2×).\n",
        means.join(", ")
    );
    let (lo, hi) = series
        .iter()
        .flat_map(|s| s.2.iter().map(|p| p[1]))
        .fold((0.0f64, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    series.push(("_1× whirl".into(), [200, 200, 200], vec![[mode_hz, lo], [mode_hz, hi]]));
    series.push(("2× whirl".into(), [200, 200, 200], vec![[2.0 * mode_hz, lo], [2.0 * mode_hz, hi]]));
    series.push(("1× spin".into(), [120, 120, 120], vec![[linear.spin_hz, lo], [linear.spin_hz, hi]]));
    let whirl_spectrum = Plot {
        title: format!("journal x spectrum, {from:.1}–{end:.1} s"),
        x_label: "frequency [Hz]".into(),
        y_label: "log10 amplitude [µm], 0-peak".into(),
        series,
        width: 260.0,
        equal_axes: false,
    };
    let runs: Vec<(Run, Vec<tiltpad::dynamics::Outputs>)> = MODELS.into_iter().map(Run::of).zip(states).collect();
    Comparison::write(
        &t,
        title,
        bearing,
        eq,
        Some(disk),
        scales,
        &runs,
        &[
            ("spectrum", whirl_spectrum),
            ("campbell", campbell),
            ("log_decrement", decrement),
            ("kxx", kxx),
            ("bxx", bxx),
        ],
        &summary,
        whirl_note,
    )
}

/// The 0-peak amplitude spectrum of uniformly sampled `x` [(t, value)] from 0 to `f_max` [Hz]
/// (Hann window, at half the resolution 1/T), and the mean: (mean, [(f, amplitude)]).
#[cfg(feature = "rerun")]
fn spectrum(x: &[(f64, f64)], f_max: f64) -> (f64, Vec<[f64; 2]>) {
    let n = x.len();
    if n < 4 {
        return (0.0, Vec::new());
    }
    let mean = x.iter().map(|p| p.1).sum::<f64>() / n as f64;
    let t0 = x[0].0;
    let span = x[n - 1].0 - t0;
    let w: Vec<f64> = (0..n).map(|k| 0.5 - 0.5 * (2.0 * PI * k as f64 / (n - 1) as f64).cos()).collect();
    let sw: f64 = w.iter().sum();
    let df = 0.5 / span;
    let bins = (f_max / df).ceil() as usize;
    let pts = (0..=bins)
        .map(|b| {
            let f = b as f64 * df;
            let c: Complex<f64> =
                x.iter().zip(&w).map(|(p, w)| Complex::from_polar(w * (p.1 - mean), -2.0 * PI * f * (p.0 - t0))).sum();
            [f, 2.0 * c.norm() / sw]
        })
        .collect();
    (mean, pts)
}

/// The log decrement measured on a decaying (or growing) series [(t, x)]: the largest |x| in each
/// `period` from `from` on, ln of it fitted by a straight line against the period's index; minus
/// its slope (negative when the whirl grows).
fn measured_log_decrement(trace: &[(f64, f64)], period: f64, from: f64) -> f64 {
    let end = trace.last().map_or(0.0, |p| p.0);
    let mut peaks = Vec::new();
    let mut k = 0.0;
    while from + (k + 1.0) * period <= end {
        let (a, b) = (from + k * period, from + (k + 1.0) * period);
        let m = trace.iter().filter(|p| p.0 >= a && p.0 < b).map(|p| p.1.abs()).fold(0.0, f64::max);
        if m > 0.0 {
            peaks.push([k, m.ln()]);
        }
        k += 1.0;
    }
    let n = peaks.len() as f64;
    if n < 2.0 {
        return f64::NAN;
    }
    let (sx, sy) = peaks.iter().fold((0.0, 0.0), |(a, b), p| (a + p[0], b + p[1]));
    let (mx, my) = (sx / n, sy / n);
    let (sxy, sxx) =
        peaks.iter().fold((0.0, 0.0), |(a, b), p| (a + (p[0] - mx) * (p[1] - my), b + (p[0] - mx).powi(2)));
    -sxy / sxx
}

/// Constant speed and static load, no other force.
fn steady(omega: f64, load: [f64; 2]) -> Inputs {
    Inputs { speed: SpeedProfile::Constant(omega), static_load: load, external: [0.0, 0.0], harmonics: vec![] }
}

/// Forward and backward whirl radii of an orbit x = Re(X e^{iωt}), y = Re(Y e^{iωt}):
/// x + i y = ((X + iY)/2) e^{iωt} + (conj(X − iY)/2) e^{−iωt}; the major semi-axis is their sum.
fn whirl_radii(x: Complex<f64>, y: Complex<f64>) -> (f64, f64) {
    let i = Complex::new(0.0, 1.0);
    ((x + i * y).norm() / 2.0, (x - i * y).norm() / 2.0)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut positional = Vec::new();
    let mut rerun_arg: Option<String> = None;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        if a == "--rerun" {
            rerun_arg = it.next().cloned();
        } else if let Some(v) = a.strip_prefix("--rerun=") {
            rerun_arg = Some(v.to_string());
        } else {
            positional.push(a.clone());
        }
    }
    #[cfg(feature = "rerun")]
    let target = rerun_arg.as_deref().map(tiltpad::rerun::Target::parse).transpose()?;
    #[cfg(not(feature = "rerun"))]
    if rerun_arg.is_some() {
        return Err("--rerun needs the rerun feature: cargo run --release --features rerun --example demonstration -- --rerun ...".into());
    }
    let out_dir = std::path::PathBuf::from(positional.first().cloned().unwrap_or_else(|| "demonstration".into()));
    std::fs::create_dir_all(&out_dir)?;
    let path = format!("{}/examples/five-pad-jeffcott.json", env!("CARGO_MANIFEST_DIR"));
    let (cfg, bearing) = tiltpad::config::load_file(std::path::Path::new(&path))?;
    let rotor = cfg.rotor.expect("the example has a rotor").validate()?;
    let op = cfg.operating_point()?.expect("the example has an operating point");
    let omega = op.omega;
    let rpm = tiltpad::geometry::rad_s_to_rpm(omega);
    let mut model = BearingModel::new(bearing.clone());
    let eq = equilibrium(&mut model, &op)?;

    println!("{}\n{rpm:.0} rpm, load {:.0} N\n", bearing.name, op.load[0]);
    let q_kc = threshold(&model, &eq, &rotor, ModelKind::Kc).unwrap();
    let q_sync = threshold(&model, &eq, &rotor, ModelKind::Synchronous).unwrap();
    // The x-direction first mode: of the two first (x and y) modes, the one an x force excites most.
    let x_mode = |kind| {
        let ms = modes(&model, &eq, &rotor, kind, 0.0);
        let force = [Complex::new(1.0, 0.0), Complex::new(0.0, 0.0)];
        ms.into_iter()
            .filter(|m| m.frequency > 0.0)
            .take(2)
            .max_by(|a, b| {
                let r = |m: &Mode| {
                    frequency_response(&model, &eq, &rotor, kind, m.frequency, force).map_or(0.0, |x| x[0].norm())
                };
                r(a).total_cmp(&r(b))
            })
            .unwrap()
    };
    let (m_kc, m_sync) = (x_mode(ModelKind::Kc), x_mode(ModelKind::Synchronous));
    let dec_change = 100.0 * (m_sync.log_decrement / m_kc.log_decrement - 1.0);
    let q_change = 100.0 * (q_sync / q_kc - 1.0);
    println!(
        "first x mode: KC {:.2} Hz, log dec {:.4} | synchronous {:.2} Hz, log dec {:.4} ({dec_change:+.0} %)",
        m_kc.frequency / (2.0 * PI),
        m_kc.log_decrement,
        m_sync.frequency / (2.0 * PI),
        m_sync.log_decrement,
    );
    println!(
        "threshold Q:  KC {q_kc:.4e} N/m | synchronous {q_sync:.4e} N/m ({q_change:+.0} %: the synchronous model overstates the margin)"
    );
    let linear = linear_analyses(&bearing, &rotor, &op, 1.6 * q_sync)?;
    let mut campbell = Vec::new();
    for (kind, lines) in &linear.campbell {
        for (k, line) in lines.iter().enumerate() {
            campbell.push((if k == 0 { model_name(*kind) } else { "" }, rgb(*kind), line.clone()));
        }
    }
    let (lo, hi) = (linear.speeds[0], linear.speeds[linear.speeds.len() - 1]);
    campbell.push(("1×", RGBColor(140, 140, 140), vec![[lo, lo / 60.0], [hi, hi / 60.0]]));
    plot_xy(
        &out_dir.join("campbell.svg"),
        "Campbell diagram (Q = 0)",
        "speed [rpm]",
        "damped natural frequency [Hz]",
        &campbell,
    )?;
    let decrements: Vec<_> =
        linear.log_decrement.iter().map(|(kind, pts)| (model_name(*kind), rgb(*kind), pts.clone())).collect();
    plot_xy(
        &out_dir.join("log_decrement.svg"),
        &format!("least log decrement at {rpm:.0} rpm"),
        "cross-coupling Q [kN/m]",
        "log decrement",
        &decrements,
    )?;
    let disk_eq = {
        let sim = Simulation::new(bearing.clone(), rotor, ModelKind::Kc, steady(omega, op.load), Settings::default())?;
        let d = sim.state().disk.expect("a Jeffcott rotor");
        [d[0], d[1]]
    };
    let mut summary = format!(
        "# What synchronous coefficients miss\n\n\
         **Case**: {}; {rpm:.0} rpm, {:.2} kN static load; Jeffcott rotor, disk {:.0} kg, first mode at {:.2} Ω. \
         Three bearing models on the same rotor: **nonlinear** (Reynolds solved at every step), \
         **KC** (pad degrees of freedom kept), **synchronous** (8 coefficients at ω = Ω). Displacements, \
         pad tilts and the film are shown about their static values.\n\n\
         | | KC | synchronous | difference |\n|---|---|---|---|\n\
         | first x mode | {:.2} Hz | {:.2} Hz | |\n\
         | its log decrement | {:.4} | {:.4} | {dec_change:+.0} % |\n\
         | threshold cross-coupling Q | {:.3e} N/m | {:.3e} N/m | {q_change:+.0} % |\n\n",
        bearing.name,
        op.load[0] * 1e-3,
        match rotor.kind {
            tiltpad::dynamics::RotorKind::Jeffcott { disk_mass, .. } => disk_mass,
            tiltpad::dynamics::RotorKind::Rigid { mass } => mass,
        },
        m_kc.frequency / omega,
        m_kc.frequency / (2.0 * PI),
        m_sync.frequency / (2.0 * PI),
        m_kc.log_decrement,
        m_sync.log_decrement,
        q_kc,
        q_sync,
    );

    // (a) forced response: a force rotating with the whirl at the first mode (the orbit is
    // two-dimensional), and an x force at 2 Ω.
    let f_mode = m_kc.frequency / (2.0 * PI);
    let small = 500.0;
    // The large-amplitude case: the force that drives KC's journal orbit to FRACTION of the smallest
    // assembled clearance Cp (1 − m) of the pads, where the film is no longer linear.
    let assembled = bearing.pads.iter().map(|p| bearing.clearance * (1.0 - p.preload)).fold(f64::INFINITY, f64::min);
    let rotating_force = |a: f64| [Complex::new(a, 0.0), Complex::new(0.0, -a)];
    let per_newton = frequency_response(&model, &eq, &rotor, ModelKind::Kc, 2.0 * PI * f_mode, rotating_force(1.0))?;
    let large = (FRACTION * assembled / per_newton[0].norm().max(per_newton[1].norm())).round();
    let mut case_text = String::new();
    let mut large_text = String::new();
    for (label, f, rotating, file, amplitude, case) in [
        (
            "subsynchronous, rotating at the first mode",
            f_mode,
            true,
            "forced_subsynchronous.svg",
            small,
            Some("subsynchronous"),
        ),
        ("supersynchronous, x at 2 Ω", 2.0 * omega / (2.0 * PI), false, "forced_supersynchronous.svg", small, None),
        ("large amplitude, rotating at the first mode", f_mode, true, "forced_large.svg", large, Some("large")),
    ] {
        let mut harmonics = vec![HarmonicForce { axis: 0, amplitude, frequency: f, phase: 0.0 }];
        if rotating {
            // y = cos(2π f t − 90°): the force turns from +X to +Y, with the rotation.
            harmonics.push(HarmonicForce { axis: 1, amplitude, frequency: f, phase: -PI / 2.0 });
        }
        let force = [Complex::new(amplitude, 0.0), Complex::new(0.0, if rotating { -amplitude } else { 0.0 })];
        let journal = frequency_response(&model, &eq, &rotor, ModelKind::Kc, 2.0 * PI * f, force)?;
        let settle = if f < omega / (2.0 * PI) { 4.0 } else { 0.3 };
        let total = settle + 8.0 / f;
        let mut recorder = Recorder::new(case.is_some() && rerun_arg.is_some());
        let mut traces = Vec::new();
        let mut orbits = Vec::new();
        for (run, kind) in MODELS.into_iter().enumerate() {
            let inputs = Inputs { harmonics: harmonics.clone(), ..steady(omega, op.load) };
            let mut sim = Simulation::new(bearing.clone(), rotor, kind, inputs, Settings::default())?;
            let dt = 1.0 / (f * 32.0);
            let mut trace = Vec::new();
            let (mut cx, mut cy, mut n) = (Complex::new(0.0, 0.0), Complex::new(0.0, 0.0), 0);
            while sim.state().time < total {
                sim.step(dt)?;
                recorder.record(run, &sim);
                let t = sim.state().time;
                let d = sim.state().disk.unwrap();
                let (x, y) = (d[0] - disk_eq[0], d[1] - disk_eq[1]);
                trace.push((t, x * 1e6));
                if t > settle {
                    let e = Complex::from_polar(1.0, -2.0 * PI * f * t);
                    cx += x * e;
                    cy += y * e;
                    n += 1;
                }
            }
            let (cx, cy) = (cx * (2.0 / n as f64), cy * (2.0 / n as f64));
            let (fw, bw) = whirl_radii(cx, cy);
            orbits.push((fw + bw, (fw - bw).abs(), fw > bw));
            traces.push((model_name(kind), rgb(kind), trace));
            eprintln!("  ({label}) {}: {} evaluations", model_name(kind), sim.evaluations);
        }
        println!("(a) {label} ({f:.1} Hz, {amplitude} N on the journal): steady disk orbit, semi-axes");
        let mut rows = String::new();
        for (kind, (major, minor, forward)) in MODELS.into_iter().zip(&orbits) {
            let change = 100.0 * (major / orbits[0].0 - 1.0);
            println!(
                "      {:>12}: {:.3} × {:.3} µm ({change:+.1} % vs nonlinear){}",
                model_name(kind),
                major * 1e6,
                minor * 1e6,
                if rotating { if *forward { ", forward whirl" } else { ", backward whirl" } } else { "" }
            );
            rows.push_str(&format!(
                "| {} | {:.1} µm × {:.1} µm | {change:+.1} % |\n",
                model_name(kind),
                major * 1e6,
                minor * 1e6
            ));
        }
        let journal_orbit = journal[0].norm().max(journal[1].norm());
        let text = match case {
            Some("subsynchronous") => format!(
                "## This recording: forced response at the first mode\n\n{amplitude} N on the journal, rotating \
                 forward at {f:.1} Hz ({:.2} Ω). Steady disk orbit (semi-axes):\n\n| model | orbit | vs nonlinear |\n|---|---|---|\n{rows}\n\
                 The synchronous model evaluates the bearing at the running speed, not at the whirl: \
                 its damping at {:.2} Ω is wrong, and so is the resonant orbit.\n",
                f / (omega / (2.0 * PI)),
                f / (omega / (2.0 * PI)),
            ),
            Some(_) => format!(
                "## This recording: a large forced orbit\n\n{amplitude:.0} N on the journal ({:.0} × the \
                 subsynchronous case's), rotating forward at {f:.1} Hz ({:.2} Ω): by KC the journal orbit \
                 reaches {:.1} µm, {:.0} % of the smallest assembled clearance ({:.1} µm). Steady disk orbit \
                 (semi-axes):\n\n| model | orbit | vs nonlinear |\n|---|---|---|\n{rows}\n\
                 The film's forces are no longer linear in the motion: the nonlinear model departs from KC, \
                 which is its linearisation about the static equilibrium.\n",
                amplitude / small,
                f / (omega / (2.0 * PI)),
                journal_orbit * 1e6,
                100.0 * journal_orbit / assembled,
                assembled * 1e6,
            ),
            None => String::new(),
        };
        match case {
            Some("subsynchronous") => case_text = text.clone(),
            Some(_) => large_text = text.clone(),
            None => {}
        }
        plot(&out_dir.join(file), &format!("disk x, force at {f:.1} Hz ({label})"), &traces)?;
        #[cfg(feature = "rerun")]
        {
            let scales = tiltpad::rerun::comparison::Scales {
                journal_excursion: journal[0].norm().max(journal[1].norm()),
                period: 1.0 / f,
                trail: 64,
            };
            let title = if case == Some("large") { "large forced orbit" } else { "subsynchronous forced response" };
            let text = format!("{summary}{text}");
            write_comparison(
                &target,
                case.unwrap_or("supersynchronous"),
                title,
                &bearing,
                &eq,
                disk_eq,
                scales,
                &linear,
                recorder,
                &text,
                None,
                f_mode,
                "",
            )?;
        }
        #[cfg(not(feature = "rerun"))]
        let _ = (recorder, text);
    }

    // (b) stability near threshold.
    let q = 0.5 * (q_kc + q_sync);
    println!("\n(b) cross-coupling Q = {q:.4e} N/m, between the two thresholds; disk kicked by 5 µm");
    let f_whirl = m_kc.frequency / (2.0 * PI);
    let mut recorder = Recorder::new(rerun_arg.is_some());
    let mut traces = Vec::new();
    let mut rows = String::new();
    let mut decrements = String::new();
    for (run, kind) in MODELS.into_iter().enumerate() {
        let mut r = rotor;
        r.cross_coupling = q;
        let mut sim = Simulation::new(bearing.clone(), r, kind, steady(omega, op.load), Settings::default())?;
        let mut st = sim.state().clone();
        st.disk.as_mut().unwrap()[0] += 5e-6;
        sim.set_state(st)?;
        let dt = 1.0 / (f_whirl * 32.0);
        let mut trace = Vec::new();
        while sim.state().time < 3.0 {
            sim.step(dt)?;
            recorder.record(run, &sim);
            let d = sim.state().disk.unwrap();
            trace.push((sim.state().time, (d[0] - disk_eq[0]) * 1e6));
        }
        // Envelope: largest |x| in the first and last 0.3 s.
        let env = |a: f64, b: f64| trace.iter().filter(|p| p.0 >= a && p.0 < b).map(|p| p.1.abs()).fold(0.0, f64::max);
        let (start, end) = (env(0.1, 0.4), env(2.7, 3.0));
        let verdict = if end > start { "grows (unstable)" } else { "decays (stable)" };
        println!("      {:>12}: whirl envelope {start:.3} µm → {end:.3} µm over 2.6 s: {verdict}", model_name(kind));
        rows.push_str(&format!("| {} | {start:.2} µm | {end:.2} µm | {verdict} |\n", model_name(kind)));
        // The log decrement measured on the disk's x series after the kick's transient, against the
        // linear model's least stable mode at this Q (the nonlinear model's linearisation is KC).
        let measured = measured_log_decrement(&trace, 1.0 / f_whirl, 0.5);
        let linear_kind = if kind == ModelKind::Synchronous { ModelKind::Synchronous } else { ModelKind::Kc };
        let predicted = modes(&model, &eq, &rotor, linear_kind, q)
            .into_iter()
            .filter(|m| m.frequency > 0.0)
            .map(|m| m.log_decrement)
            .fold(f64::INFINITY, f64::min);
        println!(
            "      {:>12}: measured log decrement {measured:+.4} (linear {}: {predicted:+.4})",
            model_name(kind),
            model_name(linear_kind)
        );
        decrements.push_str(&format!("| {} | {measured:+.4} | {predicted:+.4} |\n", model_name(kind)));
        traces.push((model_name(kind), rgb(kind), trace));
    }
    let whirl_note = format!(
        "| model | measured | linear |\n|---|---|---|\n{decrements}\n\
         Measured on disk x from 0.5 s: ln of each whirl period's peak, fitted by a line."
    );
    #[cfg(not(feature = "rerun"))]
    let _ = &whirl_note;
    plot(&out_dir.join("stability_near_threshold.svg"), &format!("disk x after a kick, Q = {q:.3e} N/m"), &traces)?;
    summary.push_str(&format!(
        "## This recording: a kick at Q = {q:.3e} N/m\n\nBetween the two thresholds: stable by the synchronous \
         model, unstable by the KC model. The disk is displaced by 5 µm and released.\n\n\
         | model | envelope at 0.1–0.4 s | at 2.7–3.0 s | |\n|---|---|---|---|\n{rows}\n\
         The synchronous model overstates the stability margin: it calls a whirl stable that grows.\n"
    ));
    #[cfg(feature = "rerun")]
    {
        let journal = m_kc.journal[0].norm().max(m_kc.journal[1].norm());
        let scales =
            tiltpad::rerun::comparison::Scales { journal_excursion: 7e-6 * journal, period: 1.0 / f_whirl, trail: 320 };
        let title = "stability near the threshold";
        write_comparison(
            &target,
            "threshold",
            title,
            &bearing,
            &eq,
            disk_eq,
            scales,
            &linear,
            recorder,
            &summary,
            Some(q),
            f_whirl,
            &whirl_note,
        )?;
    }
    std::fs::write(out_dir.join("summary.md"), format!("{summary}\n{case_text}\n{large_text}"))?;
    println!("\nplots and summary.md written to {}/", out_dir.display());
    Ok(())
}

/// An x–y plot of named series (an empty name: no legend entry).
fn plot_xy(
    path: &std::path::Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[(&str, RGBColor, Vec<[f64; 2]>)],
) -> Result<(), Box<dyn std::error::Error>> {
    let root = SVGBackend::new(path, (700, 450)).into_drawing_area();
    root.fill(&WHITE)?;
    let pts = || series.iter().flat_map(|s| s.2.iter());
    let (x0, x1) =
        (pts().map(|p| p[0]).fold(f64::INFINITY, f64::min), pts().map(|p| p[0]).fold(f64::NEG_INFINITY, f64::max));
    let (y0, y1) = (pts().map(|p| p[1]).fold(0.0, f64::min), pts().map(|p| p[1]).fold(f64::NEG_INFINITY, f64::max));
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 16))
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(55)
        .build_cartesian_2d(x0..x1, y0..(y1 + 0.05 * (y1 - y0)))?;
    chart.configure_mesh().x_desc(x_label).y_desc(y_label).draw()?;
    for (name, colour, points) in series {
        let c = *colour;
        let s = chart.draw_series(LineSeries::new(points.iter().map(|p| (p[0], p[1])), c.stroke_width(2)))?;
        if !name.is_empty() {
            s.label(*name).legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2)));
        }
    }
    chart.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw()?;
    root.present()?;
    Ok(())
}

type Trace<'a> = (&'a str, RGBColor, Vec<(f64, f64)>);

fn plot(path: &std::path::Path, title: &str, traces: &[Trace]) -> Result<(), Box<dyn std::error::Error>> {
    let root = SVGBackend::new(path, (1100, 420)).into_drawing_area();
    root.fill(&WHITE)?;
    let t_end = traces.iter().flat_map(|t| t.2.last()).map(|p| p.0).fold(0.0, f64::max);
    let t_start = (t_end - 0.15).max(0.0);
    let window = |t: &Trace| t.2.iter().filter(|p| p.0 >= t_start).copied().collect::<Vec<_>>();
    let ymax = traces.iter().flat_map(window).map(|p| p.1.abs()).fold(0.0, f64::max).max(1e-6) * 1.1;
    let panels = root.split_evenly((1, 2));
    // Left: the whole run; right: the last 150 ms.
    for (panel, (a, b, all)) in panels.iter().zip([(0.0, t_end, true), (t_start, t_end, false)]) {
        let ym = if all {
            traces.iter().flat_map(|t| t.2.iter()).map(|p| p.1.abs()).fold(0.0, f64::max).max(1e-6) * 1.1
        } else {
            ymax
        };
        let mut chart = ChartBuilder::on(panel)
            .caption(if all { title.to_string() } else { "last 150 ms".into() }, ("sans-serif", 16))
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(55)
            .build_cartesian_2d(a..b, -ym..ym)?;
        chart.configure_mesh().x_desc("time [s]").y_desc("disk x [µm]").draw()?;
        // The nonlinear trace last, on top: where it hides the KC trace the two agree.
        for (name, colour, trace) in traces.iter().rev() {
            let pts: Vec<(f64, f64)> = trace.iter().filter(|p| p.0 >= a).copied().collect();
            let c = *colour;
            chart
                .draw_series(LineSeries::new(pts, c.stroke_width(1)))?
                .label(*name)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2)));
        }
        chart.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw()?;
    }
    root.present()?;
    Ok(())
}
