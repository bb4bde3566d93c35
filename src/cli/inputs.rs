//! Command-line syntax of time-domain inputs: `--speed-profile "t0:rpm0,t1:rpm1,..."` and
//! `--force x|y:AMPLITUDE_N:FREQUENCY_HZ[:PHASE_DEG]`.

use tiltpad::dynamics::{HarmonicForce, SpeedProfile};
use tiltpad::error::InputError;

/// Parse `"t0:rpm0,t1:rpm1,..."`.
pub fn speed_profile(text: &str) -> Result<SpeedProfile, InputError> {
    let field = "--speed-profile";
    let mut points = Vec::new();
    for item in text.split(',') {
        let (t, r) = item
            .split_once(':')
            .ok_or_else(|| InputError::new(field, format!("{item:?}"), "time:rpm pairs, e.g. 0:1000,2:7000"))?;
        let t: f64 = t.trim().parse().map_err(|_| InputError::new(field, format!("{t:?}"), "a time in s"))?;
        let r: f64 = r.trim().parse().map_err(|_| InputError::new(field, format!("{r:?}"), "a speed in rpm"))?;
        points.push((t, r));
    }
    SpeedProfile::piecewise_rpm(&points).map_err(|e| InputError::new(field, e.value, e.allowed))
}

/// Parse `x:AMP:FREQ_HZ[:PHASE_DEG]`.
pub fn harmonic_force(text: &str) -> Result<HarmonicForce, InputError> {
    let field = "--force";
    let parts: Vec<&str> = text.split(':').collect();
    let form = "x|y:AMPLITUDE_N:FREQUENCY_HZ[:PHASE_DEG], e.g. x:100:58.3";
    if !(3..=4).contains(&parts.len()) {
        return Err(InputError::new(field, format!("{text:?}"), form));
    }
    let axis = match parts[0] {
        "x" => 0,
        "y" => 1,
        other => return Err(InputError::new(field, format!("axis {other:?}"), form)),
    };
    let num = |s: &str, what: &str| -> Result<f64, InputError> {
        s.parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| InputError::new(field, format!("{what} {s:?}"), form))
    };
    let amplitude = num(parts[1], "amplitude")?;
    let frequency = num(parts[2], "frequency")?;
    if frequency < 0.0 {
        return Err(InputError::new(field, frequency, "a frequency >= 0 Hz"));
    }
    let phase = if parts.len() == 4 { num(parts[3], "phase")?.to_radians() } else { 0.0 };
    Ok(HarmonicForce { axis, amplitude, frequency, phase })
}

#[cfg(test)]
mod tests {
    use super::*;
    use tiltpad::geometry::rpm_to_rad_s;

    #[test]
    fn parse_profiles_and_forces() {
        let p = speed_profile("0:1000,2:7000").unwrap();
        assert!((p.at(1.0).0 - rpm_to_rad_s(4000.0)).abs() < 1e-9);
        let e = speed_profile("0:1000,0:2000").unwrap_err();
        assert!(e.field == "--speed-profile" && e.allowed.contains("increasing"), "{e}");
        assert!(speed_profile("0:1000,1:-5").is_err());
        assert!(speed_profile("0-1000").is_err());
        let f = harmonic_force("y:200:58.3:30").unwrap();
        assert_eq!((f.axis, f.amplitude, f.frequency), (1, 200.0, 58.3));
        assert!(harmonic_force("z:1:2").unwrap_err().field == "--force");
    }
}
