//! `tiltpad modes CONFIG ...`: damped natural frequencies, log decrements and the API 617 level-I
//! threshold cross-coupling for the synchronous and the KC bearing models.

use serde::Serialize;

use super::rotor::{RotorArgs, setup};
use super::text::{cell, fixed};
use super::{Failure, Format, operating, print_warnings};
use tiltpad::config::OperatingPoint;
use tiltpad::dynamics::ModelKind;
use tiltpad::dynamics::linear::{Mode, modes, threshold};
use tiltpad::equilibrium::equilibrium;
use tiltpad::geometry::{rad_s_to_rpm, rpm_to_rad_s};
use tiltpad::model::BearingModel;
use tiltpad::plausibility;

#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub rotor: RotorArgs,
    /// Speed [rpm] (default: the file's).
    #[arg(long, allow_negative_numbers = true)]
    pub speed_rpm: Option<f64>,
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
}

#[derive(Serialize)]
struct ModeOut {
    frequency_hz: f64,
    frequency_rpm: f64,
    log_decrement: f64,
    eigenvalue: [f64; 2],
    /// The station that moves most: "journal", "disk" or a node ("node3").
    station: String,
    /// "forward" (with the rotation), "backward", or "none" for a straight-line orbit.
    whirl: &'static str,
    /// Major axis of the station's orbit from +X in the direction of rotation [deg].
    major_axis_deg: f64,
    /// Minor over major axis of that orbit (0: a line, 1: a circle).
    roundness: f64,
    /// "x", "y", or "xy" for an orbit whose major axis lies between them or that is nearly round.
    direction: &'static str,
}

#[derive(Serialize)]
struct ModelModes {
    model: &'static str,
    modes: Vec<ModeOut>,
    /// Real eigenvalues: modes that do not oscillate.
    overdamped: usize,
    threshold_cross_coupling: Option<f64>,
}

fn describe(m: &Mode) -> ModeOut {
    let l = m.labels();
    ModeOut {
        frequency_hz: m.frequency / (2.0 * std::f64::consts::PI),
        frequency_rpm: rad_s_to_rpm(m.frequency),
        log_decrement: m.log_decrement,
        eigenvalue: [m.eigenvalue.re, m.eigenvalue.im],
        station: l.station.to_string(),
        whirl: l.whirl,
        major_axis_deg: l.orbit.major_axis_angle.to_degrees(),
        roundness: l.orbit.roundness(),
        direction: l.direction,
    }
}

pub fn run(a: &Args) -> Result<(), Failure> {
    if let Some(m) = super::rotor::machine(&a.rotor)? {
        return run_machine(a, m);
    }
    let s = setup(&a.rotor, None)?;
    let rpm = operating::speed_rpm(&s.config, a.speed_rpm)?;
    let op = OperatingPoint::new(rpm, s.load)?;
    let rotor = s.rotor;
    let mut model = BearingModel::new(s.bearing);
    let eq = equilibrium(&mut model, &op)?;
    print_warnings(&plausibility::check(&model.bearing, Some(&eq)));
    let results: Vec<ModelModes> = [ModelKind::Synchronous, ModelKind::Kc]
        .iter()
        .map(|&kind| {
            let name = kind.name();
            let all = modes(&model, &eq, &rotor, kind, rotor.cross_coupling);
            ModelModes {
                model: name,
                modes: all.iter().filter(|m| m.frequency > 0.0).map(describe).collect(),
                overdamped: all.iter().filter(|m| m.frequency == 0.0).count(),
                threshold_cross_coupling: threshold(&model, &eq, &rotor, kind),
            }
        })
        .collect();
    let header = format!(
        "{} at {} rpm ({} rad/s), load [{}, {}] N, Q = {:.4e} N/m",
        model.bearing.name,
        fixed(rpm, 0),
        fixed(rpm_to_rad_s(rpm), 1),
        fixed(s.load[0], 1),
        fixed(s.load[1], 1),
        rotor.cross_coupling
    );
    print(a.format, &results, &header);
    Ok(())
}

/// The modes of every model, in `format` (the table under `header`).
fn print(format: Format, results: &[ModelModes], header: &str) {
    match format {
        Format::Json => println!("{}", serde_json::to_string_pretty(&results).expect("serialisable")),
        Format::Csv => {
            println!(
                "model,mode,frequency_hz,frequency_rpm,log_decrement,eigenvalue_re,eigenvalue_im,station,whirl,\
                 direction,major_axis_deg,roundness,threshold_cross_coupling"
            );
            for r in results {
                let q = r.threshold_cross_coupling.map_or(String::new(), |q| format!("{q:.6e}"));
                for (i, m) in r.modes.iter().enumerate() {
                    println!(
                        "{},{},{:.6},{:.3},{:.6},{:.6e},{:.6e},{},{},{},{:.2},{:.4},{q}",
                        r.model,
                        i + 1,
                        m.frequency_hz,
                        m.frequency_rpm,
                        m.log_decrement,
                        m.eigenvalue[0],
                        m.eigenvalue[1],
                        m.station,
                        m.whirl,
                        m.direction,
                        m.major_axis_deg,
                        m.roundness
                    );
                }
            }
        }
        Format::Table => {
            println!("{header}");
            for r in results {
                println!(
                    "\n{} bearing model: threshold Q = {}",
                    r.model,
                    r.threshold_cross_coupling.map_or("none below 1e12 N/m".into(), |q| format!("{q:.4e} N/m"))
                );
                if r.modes.is_empty() {
                    println!("overdamped: no mode oscillates ({} real eigenvalues)", r.overdamped);
                    continue;
                }
                println!(
                    "{:>4} {:>12} {:>12} {:>12}  {:<8} {:<9} {:<10}",
                    "mode", "f [Hz]", "f [rpm]", "log dec", "station", "whirl", "direction"
                );
                for (i, m) in r.modes.iter().enumerate() {
                    let dir = match m.direction {
                        "xy" if m.roundness > 0.6 => "round".to_string(),
                        "xy" => format!("{:.0} deg", m.major_axis_deg),
                        d => d.to_string(),
                    };
                    println!(
                        "{:>4} {} {} {}  {:<8} {:<9} {:<10}",
                        i + 1,
                        cell(m.frequency_hz, 12, 3),
                        cell(m.frequency_rpm, 12, 1),
                        cell(m.log_decrement, 12, 4),
                        m.station,
                        m.whirl,
                        dir
                    );
                }
                if r.overdamped > 0 {
                    println!("     and {} overdamped (real) eigenvalues", r.overdamped);
                }
            }
            println!(
                "\nstation: the rotor station that moves most; whirl: forward turns with the rotation, none is a \
                 straight-line orbit; direction: the orbit's major axis (x = the load direction)"
            );
        }
    }
}

/// `tiltpad modes MACHINE.json`: the whole rotor on its bearings at their shared static
/// equilibrium, with the synchronous model (the bearings' eight coefficients at their equilibria)
/// and the KC model (pad DOFs kept: the Jacobian of the time domain's linear system).
fn run_machine(a: &Args, m: tiltpad::config::machine::Machine) -> Result<(), Failure> {
    use tiltpad::dynamics::machine::{
        machine_equilibrium, machine_kc_modes, machine_kc_threshold, machine_modes, machine_threshold,
    };
    let rpm = super::rotor::machine_speed_rpm(&m, a.speed_rpm)?;
    let omega = rpm_to_rad_s(rpm);
    let mut models: Vec<BearingModel> = m.bearings.iter().map(|(_, b)| BearingModel::new(b.clone())).collect();
    let eq = machine_equilibrium(&m.rotor, &mut models, omega)?;
    for (model, e) in models.iter().zip(&eq.bearings) {
        print_warnings(&plausibility::check(&model.bearing, Some(e)));
    }
    let rotor = &m.rotor;
    let q = rotor.cross_coupling;
    let results: Vec<ModelModes> = if models.len() == 1 {
        [ModelKind::Synchronous, ModelKind::Kc]
            .iter()
            .map(|&kind| {
                let name = kind.name();
                let all = modes(&models[0], &eq.bearings[0], rotor, kind, q);
                ModelModes {
                    model: name,
                    modes: all.iter().filter(|m| m.frequency > 0.0).map(describe).collect(),
                    overdamped: all.iter().filter(|m| m.frequency == 0.0).count(),
                    threshold_cross_coupling: threshold(&models[0], &eq.bearings[0], rotor, kind),
                }
            })
            .collect()
    } else {
        let sync = machine_modes(rotor, &models, &eq, q);
        let kc = machine_kc_modes(rotor, &models, &eq, q);
        vec![
            ModelModes {
                model: ModelKind::Synchronous.name(),
                modes: sync.iter().filter(|m| m.frequency > 0.0).map(describe).collect(),
                overdamped: sync.iter().filter(|m| m.frequency == 0.0).count(),
                threshold_cross_coupling: machine_threshold(rotor, &models, &eq),
            },
            ModelModes {
                model: ModelKind::Kc.name(),
                modes: kc.iter().filter(|m| m.frequency > 0.0).map(describe).collect(),
                overdamped: kc.iter().filter(|m| m.frequency == 0.0).count(),
                threshold_cross_coupling: machine_kc_threshold(rotor, &models, &eq),
            },
        ]
    };
    let loads: Vec<String> = rotor
        .bearing_nodes
        .iter()
        .zip(&eq.bearings)
        .map(|(n, e)| format!("node {n}: [{}, {}] N", fixed(e.load[0], 1), fixed(e.load[1], 1)))
        .collect();
    let header = format!(
        "{} at {} rpm ({} rad/s), bearing loads {}, Q = {:.4e} N/m at node {}",
        m.name,
        fixed(rpm, 0),
        fixed(omega, 1),
        loads.join(", "),
        q,
        rotor.q_node()
    );
    print(a.format, &results, &header);
    Ok(())
}
