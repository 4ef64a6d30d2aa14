//! Synthetic records shared by the unit tests.

use std::f64::consts::TAU;

/// `amp · sin(2π f t)` sampled at `fs` Hz for `seconds` s (amplitude in the caller's unit).
pub(crate) fn sine(amp: f64, f: f64, fs: f64, seconds: f64) -> Vec<f64> {
    (0..(seconds * fs).round() as usize).map(|i| amp * (TAU * f * i as f64 / fs).sin()).collect()
}
