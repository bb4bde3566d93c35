//! Command-line adapter: parses arguments, reads files, formats results. The only module with I/O
//! besides the ROS 2 node.
//!
//! Errors name what the user wrote: a command-line value by its flag (`--speed-rpm`), a value in
//! the bearing file by its path in the file (`operating.speed_rpm`) and the file itself.

mod coefficients;
mod fmu;
mod inputs;
mod modes;
mod operating;
mod plot;
mod plot_time;
#[cfg(feature = "ros2")]
mod ros2;
mod rotor;
mod simulate;
mod sweep;
mod text;
mod unbalance;

use clap::{Parser, Subcommand, ValueEnum};
use std::ffi::OsString;

use tiltpad::error::{InputError, SolveError};

#[derive(Parser, Debug)]
#[command(
    name = "tiltpad",
    version,
    about = "Tilting-pad journal bearings: equilibrium, frequency-dependent coefficients, time-domain transients"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Static equilibrium and dynamic coefficients (KC-reduced at each frequency, and synchronous).
    Coefficients(coefficients::Args),
    /// Equilibrium and coefficients over a range of speeds (the form rotor codes import).
    Sweep(sweep::Args),
    /// Time-domain simulation (nonlinear, KC or synchronous bearing model) writing CSV.
    Simulate(simulate::Args),
    /// Damped natural frequencies, log decrements and the cross-coupling stability threshold.
    Modes(modes::Args),
    /// Linear steady unbalance response against speed: amplitude and phase at journal and disk.
    Unbalance(unbalance::Args),
    /// Package the time-domain model as an FMI 2.0 or 3.0 co-simulation FMU.
    Fmu(fmu::Args),
    /// Run the time-domain model as a ROS 2 node (cargo feature `ros2`).
    #[cfg(feature = "ros2")]
    Ros2(ros2::Args),
}

/// Output format of a command.
#[derive(Debug, Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum Format {
    Json,
    Csv,
    Table,
}

/// Why a command failed: bad input (exit code 2) or a computation that failed (exit code 1).
#[derive(Debug)]
pub enum Failure {
    Input(InputError),
    Solve(SolveError),
    Io(String),
}

impl From<InputError> for Failure {
    fn from(e: InputError) -> Self {
        Failure::Input(e)
    }
}

impl From<SolveError> for Failure {
    fn from(e: SolveError) -> Self {
        match e {
            SolveError::Invalid(i) => Failure::Input(i),
            other => Failure::Solve(other),
        }
    }
}

/// Run the CLI; returns the process exit code.
pub fn run<I, T>(args: I) -> i32
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let cli = match Cli::try_parse_from(args) {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return code;
        }
    };
    let result = match cli.command {
        Command::Coefficients(a) => coefficients::run(&a),
        Command::Sweep(a) => sweep::run(&a),
        Command::Simulate(a) => simulate::run(&a),
        Command::Modes(a) => modes::run(&a),
        Command::Unbalance(a) => unbalance::run(&a),
        Command::Fmu(a) => fmu::run(&a),
        #[cfg(feature = "ros2")]
        Command::Ros2(a) => ros2::run_node(&a),
    };
    match result {
        Ok(()) => 0,
        Err(Failure::Input(e)) => {
            eprintln!("error: {e}");
            2
        }
        Err(Failure::Solve(e)) => {
            eprintln!("error: {e}");
            1
        }
        Err(Failure::Io(e)) => {
            eprintln!("error: {e}");
            1
        }
    }
}

/// Print plausibility warnings to stderr (the JSON outputs carry them too).
pub(crate) fn print_warnings(warnings: &[String]) {
    for w in warnings {
        eprintln!("warning: {w}");
    }
}

/// Parse a comma-separated list of non-negative numbers.
pub(crate) fn parse_list(field: &str, text: &str) -> Result<Vec<f64>, InputError> {
    text.split(',')
        .map(|s| {
            let v: f64 = s
                .trim()
                .parse()
                .map_err(|_| InputError::new(field, format!("{s:?}"), "comma-separated numbers, e.g. 0.25,0.5,1,2"))?;
            if v.is_finite() && v >= 0.0 { Ok(v) } else { Err(InputError::new(field, v, "finite numbers >= 0")) }
        })
        .collect()
}

/// Check that an SVG plot path ends in `.svg`.
pub(crate) fn svg_path(flag: &str, path: &std::path::Path) -> Result<(), InputError> {
    if path.extension().and_then(|e| e.to_str()).map(|e| e.eq_ignore_ascii_case("svg")) == Some(true) {
        output_path(flag, path)
    } else {
        Err(InputError::new(flag, path.display(), "a file name ending in .svg (plots are written as SVG)"))
    }
}

/// An output file `path` given with `flag` can be written where it is named: its folder exists
/// and it is not itself a folder. Checked before anything is computed, so that a typo costs
/// nothing and is bad input (exit 2), not a failure after the work.
pub(crate) fn output_path(flag: &str, path: &std::path::Path) -> Result<(), InputError> {
    if path.is_dir() {
        return Err(InputError::new(flag, path.display(), "a file name (this is a folder)"));
    }
    match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() && !dir.is_dir() => Err(InputError::new(
            flag,
            path.display(),
            format!("a file in an existing folder ({} does not exist)", dir.display()),
        )),
        _ => Ok(()),
    }
}
