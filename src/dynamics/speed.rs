//! Shaft speed as a function of time: constant, or piecewise linear through (time, rpm) points.

use serde::{Deserialize, Serialize};

use crate::error::InputError;
use crate::geometry::rpm_to_rad_s;

/// Ω(t): constant, or linear between points and constant outside them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum SpeedProfile {
    /// Constant speed [rad/s].
    Constant(f64),
    /// (time [s], speed [rad/s]) points with strictly increasing times.
    Piecewise(Vec<(f64, f64)>),
    /// A ramp from `speed` [rad/s] at `time` [s] at `rate` [rad/s²], not below 0 (a
    /// co-simulation input given with its derivative).
    Ramp { time: f64, speed: f64, rate: f64 },
}

impl SpeedProfile {
    /// Constant speed in rpm.
    pub fn constant_rpm(rpm: f64) -> Result<Self, InputError> {
        if !(rpm.is_finite() && rpm >= 0.0) {
            return Err(InputError::new("speed_rpm", rpm, "a finite speed >= 0 rpm"));
        }
        Ok(SpeedProfile::Constant(rpm_to_rad_s(rpm)))
    }

    /// Parse `"t0:rpm0,t1:rpm1,..."`.
    pub fn parse(text: &str) -> Result<Self, InputError> {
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
        Self::piecewise_rpm(&points)
    }

    /// Piecewise-linear profile from (time [s], rpm) points.
    pub fn piecewise_rpm(points: &[(f64, f64)]) -> Result<Self, InputError> {
        let field = "speed profile";
        if points.is_empty() {
            return Err(InputError::new(field, "no points", "at least one time:rpm point"));
        }
        for (k, &(t, r)) in points.iter().enumerate() {
            if !t.is_finite() || !r.is_finite() || r < 0.0 {
                return Err(InputError::new(
                    format!("{field} point {k}"),
                    format!("{t}:{r}"),
                    "finite times and speeds >= 0 rpm",
                ));
            }
            if k > 0 && t <= points[k - 1].0 {
                return Err(InputError::new(
                    format!("{field} point {k}"),
                    format!("time {t} after {}", points[k - 1].0),
                    "strictly increasing times",
                ));
            }
        }
        Ok(SpeedProfile::Piecewise(points.iter().map(|&(t, r)| (t, rpm_to_rad_s(r))).collect()))
    }

    /// (Ω, dΩ/dt) at time t.
    pub fn at(&self, t: f64) -> (f64, f64) {
        match self {
            SpeedProfile::Constant(w) => (*w, 0.0),
            SpeedProfile::Piecewise(p) => {
                if t <= p[0].0 {
                    return (p[0].1, 0.0);
                }
                for w in p.windows(2) {
                    let ((t0, w0), (t1, w1)) = (w[0], w[1]);
                    if t < t1 {
                        let slope = (w1 - w0) / (t1 - t0);
                        return (w0 + slope * (t - t0), slope);
                    }
                }
                (p[p.len() - 1].1, 0.0)
            }
            SpeedProfile::Ramp { time, speed, rate } => {
                let w = speed + rate * (t - time);
                if w > 0.0 { (w, *rate) } else { (0.0, 0.0) }
            }
        }
    }

    /// The largest speed up to time `until` [s] (for error scales).
    pub fn max_until(&self, until: f64) -> f64 {
        match self {
            SpeedProfile::Constant(w) => *w,
            SpeedProfile::Piecewise(p) => p.iter().map(|q| q.1).fold(0.0, f64::max),
            SpeedProfile::Ramp { time, speed, rate } => speed.max(speed + rate * (until - time)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parse_and_interpolate() {
        let p = SpeedProfile::parse("0:1000,2:7000").unwrap();
        let (w, dw) = p.at(1.0);
        assert!((w - rpm_to_rad_s(4000.0)).abs() < 1e-9 && (dw - rpm_to_rad_s(3000.0)).abs() < 1e-9);
        assert_eq!(p.at(5.0).1, 0.0);
        assert!(SpeedProfile::parse("0:1000,0:2000").unwrap_err().allowed.contains("increasing"));
        assert!(SpeedProfile::parse("0:1000,1:-5").is_err());
        assert!(SpeedProfile::parse("0-1000").is_err());
    }
}
