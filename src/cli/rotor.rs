//! The bearing file, rotor and static load shared by `simulate`, `modes` and `ros2`.

use std::path::PathBuf;

use super::{Failure, operating};
use tiltpad::config::{BearingConfig, load_file};
use tiltpad::dynamics::rotor::RotorKindName;
use tiltpad::dynamics::{Rotor, RotorConfig};
use tiltpad::error::InputError;
use tiltpad::geometry::Bearing;

#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum RotorChoice {
    Rigid,
    Jeffcott,
}

/// Bearing file, rotor and static load.
#[derive(clap::Args, Debug)]
pub struct RotorArgs {
    /// Bearing definition (JSON) with a "rotor" section (or pass --rotor rigid --mass M).
    pub config: PathBuf,
    /// Static load [N] along the file's load direction (+X if the file has none).
    #[arg(long, allow_negative_numbers = true)]
    pub load: Option<f64>,
    /// Rotor model (default: the file's "rotor" section).
    #[arg(long, value_enum)]
    pub rotor: Option<RotorChoice>,
    /// Rigid rotor mass carried by this bearing [kg].
    #[arg(long, allow_negative_numbers = true)]
    pub mass: Option<f64>,
    /// Destabilising cross-coupled stiffness Q [N/m] at the disk (journal for a rigid rotor).
    #[arg(long, allow_negative_numbers = true)]
    pub cross_coupling: Option<f64>,
}

/// What a rotor command works on.
pub struct RotorSetup {
    pub config: BearingConfig,
    pub bearing: Bearing,
    pub rotor: Rotor,
    pub load: [f64; 2],
}

/// Bearing, rotor and static load from the file and the flags; `unbalance` is the `--unbalance`
/// of the commands that use one.
pub fn setup(a: &RotorArgs, unbalance: Option<f64>) -> Result<RotorSetup, Failure> {
    let (cfg, bearing) = load_file(&a.config)?;
    let file = a.config.display().to_string();
    if cfg.rotor.is_none() && a.rotor.is_none() {
        return Err(InputError::new(
            "rotor",
            "missing",
            "a \"rotor\" section in the bearing file, e.g. {\"kind\": \"rigid\", \"mass\": 50}, \
             or the flags --rotor rigid --mass M",
        )
        .in_file(file)
        .into());
    }
    // Flags first, by their own names; what is left comes from the file, named by its path.
    if let Some(m) = a.mass
        && !(m.is_finite() && m > 0.0)
    {
        return Err(InputError::new("--mass", m, "a finite mass > 0 kg").into());
    }
    if let Some(u) = unbalance
        && !(u.is_finite() && u >= 0.0)
    {
        return Err(InputError::new("--unbalance", u, "a finite unbalance >= 0 kg m").into());
    }
    if let Some(q) = a.cross_coupling
        && !q.is_finite()
    {
        return Err(InputError::new("--cross-coupling", q, "a finite stiffness in N/m").into());
    }
    let mut rc: RotorConfig = cfg.rotor.unwrap_or_default();
    if let Some(kind) = a.rotor {
        let kind = match kind {
            RotorChoice::Rigid => RotorKindName::Rigid,
            RotorChoice::Jeffcott => RotorKindName::Jeffcott,
        };
        if rc.kind != Some(kind) && kind == RotorKindName::Rigid && a.mass.is_none() {
            return Err(InputError::new(
                "--mass",
                "missing",
                "the rigid rotor's mass in kg (the file has no rigid \"rotor\" section to take it from)",
            )
            .into());
        }
        rc.kind = Some(kind);
    }
    if a.mass.is_some() {
        rc.mass = a.mass;
    }
    if let Some(u) = unbalance {
        rc.unbalance = u;
    }
    if let Some(q) = a.cross_coupling {
        rc.cross_coupling = q;
    }
    let rotor = rc.validate().map_err(|e| e.in_file(&file))?;
    let load = operating::load(&cfg, a.load)?;
    Ok(RotorSetup { config: cfg, bearing, rotor, load })
}

/// The machine file `a.config` names, if it is one (a rotor of matrices on its bearings, see
/// `config::machine`), with the flags that apply to it (`--cross-coupling`; the others describe a
/// bearing file's rotor and are refused).
pub fn machine(a: &RotorArgs) -> Result<Option<tiltpad::config::machine::Machine>, Failure> {
    let Ok(text) = std::fs::read_to_string(&a.config) else { return Ok(None) };
    if !tiltpad::config::machine::is_machine(&text) {
        return Ok(None);
    }
    for (flag, given) in [("--rotor", a.rotor.is_some()), ("--mass", a.mass.is_some()), ("--load", a.load.is_some())] {
        if given {
            return Err(InputError::new(
                flag,
                "given with a machine file",
                "no such flag: the machine file's rotor and its statics load the bearings",
            )
            .into());
        }
    }
    let mut m = tiltpad::config::machine::load_machine(&a.config)?;
    if let Some(q) = a.cross_coupling {
        if !q.is_finite() {
            return Err(InputError::new("--cross-coupling", q, "a finite stiffness in N/m").into());
        }
        m.rotor.cross_coupling = q;
    }
    Ok(Some(m))
}

/// The speed of a machine [rpm]: `--speed-rpm`, else the file's `operating.speed_rpm`.
pub fn machine_speed_rpm(m: &tiltpad::config::machine::Machine, flag: Option<f64>) -> Result<f64, InputError> {
    match (flag, m.speed_rpm) {
        (Some(rpm), _) if !(rpm.is_finite() && rpm > 0.0) => {
            Err(InputError::new("--speed-rpm", rpm, "a finite speed > 0 rpm"))
        }
        (Some(rpm), _) | (None, Some(rpm)) => Ok(rpm),
        (None, None) => Err(InputError::new(
            "--speed-rpm",
            "missing",
            "a speed in rpm (the machine file has no \"operating\" section to take it from)",
        )),
    }
}
