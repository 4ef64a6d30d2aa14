//! # mrtrain-py — the extension module `mrtrain._native`
//!
//! pyo3 + rust-numpy bindings of the mrtrain crates, re-exported by the Python package
//! `mrtrain` (`python/mrtrain/__init__.py`, typed by `python/mrtrain/_native.pyi`). NumPy arrays
//! in and out, SI units, the GIL released around every loop over samples, and every bad input a
//! `ValueError`/`TypeError` naming the argument (never a Rust panic).
//!
//! One module per bound crate: [`damper`] (mr-model), [`comfort`] (ride-comfort),
//! [`control`] (controller), [`vehicle`] (the 15-DOF vehicle: runs and batches) with its
//! [`vehicle_result`] and the run [`arguments`] it shares with [`quarter_car`], [`stability`]
//! (running stability and the roller-rig grid), [`sweep`] (study: sweeps and gain tuning).
//! The conversions shared by all of them live in [`convert`]; Ctrl-C during a long call in
//! [`interrupt`], progress from a batch's worker threads in [`progress`].

pub mod arguments;
pub mod comfort;
pub mod control;
pub mod convert;
pub mod damper;
pub mod interrupt;
pub mod progress;
pub mod quarter_car;
pub mod stability;
pub mod sweep;
pub mod vehicle;
pub mod vehicle_result;

use pyo3::prelude::*;

/// The extension's Rust allocations go to mimalloc, not to the host process's glibc malloc.
/// Dask's nanny starts its workers with `MALLOC_TRIM_THRESHOLD_` set, which turns glibc's
/// adaptive mmap threshold off: every buffer over 128 KiB (a run's record, its track) is then
/// mapped anew and unmapped again, and a sweep's runs spent twice the CPU time, most of it
/// faulting fresh pages in (32 runs of 30 s: 249 000 page faults instead of 20 000). mimalloc
/// keeps and reuses its own pages whatever glibc is told.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// Rust core of the `mrtrain` package (MR-damper train suspensions). Import `mrtrain` instead.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<damper::DamperParams>()?;
    m.add_class::<damper::Damper>()?;
    m.add_class::<damper::HysteresisLoop>()?;
    m.add_class::<damper::DamperModelPy>()?;
    m.add_class::<damper::DamperFit>()?;
    m.add_function(wrap_pyfunction!(damper::fit_damper, m)?)?;
    m.add_function(wrap_pyfunction!(damper::simulate_damper, m)?)?;
    m.add_function(wrap_pyfunction!(damper::estimate_velocity_amplitude, m)?)?;
    m.add_function(wrap_pyfunction!(damper::hysteresis_loop, m)?)?;
    m.add_function(wrap_pyfunction!(damper::inverse_current, m)?)?;
    m.add_function(wrap_pyfunction!(damper::passive_off_force, m)?)?;
    m.add_function(wrap_pyfunction!(damper::is_dissipative, m)?)?;
    m.add_function(wrap_pyfunction!(damper::velocity_amplitude, m)?)?;
    m.add_function(wrap_pyfunction!(damper::internal_state_from_force, m)?)?;
    m.add_class::<comfort::ComfortIndex>()?;
    m.add_class::<comfort::LateralComfort>()?;
    m.add_class::<comfort::ContinuousComfort>()?;
    m.add_class::<comfort::SperlingIndex>()?;
    m.add_function(wrap_pyfunction!(comfort::weight, m)?)?;
    m.add_function(wrap_pyfunction!(comfort::weighting_magnitude, m)?)?;
    m.add_function(wrap_pyfunction!(comfort::window_rms, m)?)?;
    m.add_function(wrap_pyfunction!(comfort::n_mv, m)?)?;
    m.add_function(wrap_pyfunction!(comfort::lateral_comfort, m)?)?;
    m.add_function(wrap_pyfunction!(comfort::continuous_comfort, m)?)?;
    m.add_function(wrap_pyfunction!(comfort::sperling, m)?)?;
    m.add_function(wrap_pyfunction!(comfort::welch_psd, m)?)?;
    m.add_function(wrap_pyfunction!(comfort::sample_rate_from_time, m)?)?;
    m.add_class::<control::Controller>()?;
    m.add_class::<control::Command>()?;
    m.add_class::<control::ControllerRun>()?;
    m.add("MODE_FORCE_FEEDBACK", control::MODE_FORCE_FEEDBACK)?;
    m.add("MODE_OBSERVER", control::MODE_OBSERVER)?;
    m.add("MODE_OBSERVER_TAKEOVER", control::MODE_OBSERVER_TAKEOVER)?;
    m.add("MODE_SAFE_CURRENT", control::MODE_SAFE_CURRENT)?;
    m.add_class::<vehicle_result::VehicleResult>()?;
    m.add_class::<vehicle_result::FloorComfort>()?;
    m.add_class::<quarter_car::QuarterCarResult>()?;
    m.add_function(wrap_pyfunction!(vehicle::simulate_vehicle, m)?)?;
    m.add_function(wrap_pyfunction!(vehicle::compare, m)?)?;
    m.add_function(wrap_pyfunction!(quarter_car::simulate_quarter_car, m)?)?;
    m.add_function(wrap_pyfunction!(vehicle::suspension_presets, m)?)?;
    m.add_function(wrap_pyfunction!(vehicle::track, m)?)?;
    m.add_function(wrap_pyfunction!(stability::stability, m)?)?;
    m.add_function(wrap_pyfunction!(stability::rig_runs, m)?)?;
    m.add_function(wrap_pyfunction!(stability::rig_grid, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_runs, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::run_sweep, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_batches, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::tune, m)?)?;
    m.add("SATURATION_NONE", damper::SATURATION_NONE)?;
    m.add("SATURATION_AT_ZERO_CURRENT", damper::SATURATION_AT_ZERO_CURRENT)?;
    m.add("SATURATION_AT_MAX_CURRENT", damper::SATURATION_AT_MAX_CURRENT)?;
    m.add("SATURATION_NO_AUTHORITY", damper::SATURATION_NO_AUTHORITY)?;
    Ok(())
}
