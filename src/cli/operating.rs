//! The operating point of a command: the file's `operating` section, overridden by flags.
//!
//! A value from the file is checked (and reported) by its path in the file when the file is
//! loaded; a value from a flag is checked here and reported by the flag.

use tiltpad::config::BearingConfig;
use tiltpad::error::InputError;

/// Speed [rpm]: `--speed-rpm`, else the file's `operating.speed_rpm`.
pub fn speed_rpm(cfg: &BearingConfig, flag: Option<f64>) -> Result<f64, InputError> {
    match (flag, cfg.operating.as_ref()) {
        (Some(rpm), _) => {
            if rpm.is_finite() && rpm > 0.0 {
                Ok(rpm)
            } else {
                Err(InputError::new("--speed-rpm", rpm, "a finite speed > 0 rpm"))
            }
        }
        (None, Some(op)) => Ok(op.speed_rpm),
        (None, None) => Err(InputError::new(
            "--speed-rpm",
            "missing",
            "a speed in rpm (the bearing file has no \"operating\" section to take it from)",
        )),
    }
}

/// Unit vector of the file's load (+X when it has none or a zero load).
pub fn load_direction(cfg: &BearingConfig) -> [f64; 2] {
    let w = cfg.operating.as_ref().map(|op| op.load.components()).unwrap_or([0.0, 0.0]);
    let magnitude = w[0].hypot(w[1]);
    if magnitude > 0.0 { [w[0] / magnitude, w[1] / magnitude] } else { [1.0, 0.0] }
}

/// Static load [N]: `--load` along the file's load direction, else the file's `operating.load`.
pub fn load(cfg: &BearingConfig, flag: Option<f64>) -> Result<[f64; 2], InputError> {
    match flag {
        Some(w) if !(w.is_finite() && w >= 0.0) => {
            Err(InputError::new("--load", w, "a finite load >= 0 N (it acts along the file's load direction)"))
        }
        Some(w) => {
            let d = load_direction(cfg);
            Ok([w * d[0], w * d[1]])
        }
        None => Ok(cfg.operating.as_ref().map(|op| op.load.components()).unwrap_or([0.0, 0.0])),
    }
}
