//! Shared helpers of the integration tests.
#![allow(dead_code)]

use tiltpad::config::BearingConfig;
use tiltpad::geometry::Bearing;

/// Validate a bearing given as JSON text.
pub fn bearing(json: &str) -> Bearing {
    BearingConfig::from_json(json).unwrap().validate().unwrap()
}

/// Read one of the shipped examples.
pub fn example(name: &str) -> Bearing {
    let path = format!("{}/examples/{name}", env!("CARGO_MANIFEST_DIR"));
    tiltpad::config::load_file(std::path::Path::new(&path)).unwrap().1
}

pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}
