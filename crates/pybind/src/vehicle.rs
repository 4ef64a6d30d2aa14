//! The 15-DOF CRH3 lateral vehicle for Python: one run in closed loop (`simulate_vehicle`), a
//! batch of suspensions × seeds ([`study::comparison::Comparison`], `compare`), the track a run
//! uses (`track`) and the preset names.
//!
//! A run is configured by the crate's serde schema (`SimulationConfig`), given as a dict, TOML
//! text or TOML file, with keyword overrides on top ([`crate::arguments`]). Every run executes
//! with the GIL released; batches run on several threads inside one released call.

use crate::arguments::{Presets, RunOptions, simulation_error, suspension_from};
use crate::convert::{to_python, type_name};
use crate::vehicle_result::VehicleResult;
use numpy::PyArray1;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use study::comparison::{Comparison, ComparisonError, DEFAULT_SUSPENSIONS};
use study::overrides::OverrideError;
use vehicle::simulation::{SimulationError, Suspension};

/// One closed-loop run of the CRH3 15-DOF lateral vehicle (thesis §5.3) on a track.
///
/// The run is `config` (a dict, TOML text or TOML file of the `SimulationConfig` schema:
/// `vehicle`, `damper`, `suspension`, `track`, `speed_m_s`, `duration_s`, `dt_s`,
/// `control_period_s`, `sensor_noise`, `sensor_bias`; omitted fields keep the thesis values) with
/// the keywords on top; every keyword left `None` keeps the config's value (defaults in
/// parentheses):
/// `suspension` a preset name ("passive" (default), "passive-off", "passive-on", "clipped-nsv",
/// "nsf", "skyhook", …, "active-nsv"), a dict of the `Suspension` schema, or a `Controller`
/// (driving four MR dampers); `speed_kmh` (300) or `speed_m_s` (83.3); `duration_s` (30); `dt_s`
/// (1e-3; the controller period follows unless the config sets its own); `seed` (1) and
/// `spectrum` ("german-low" (default), "german-high", "chinese") of the random track; `track` a
/// dict of the `TrackConfig` schema or `(distance, left, right)` 1-d arrays in m of measured rail
/// irregularity (linearly interpolated, zero outside). Runs with the GIL released; bad input
/// raises `ValueError`/`TypeError` naming the field. Returns a `VehicleResult`.
#[pyfunction]
#[pyo3(signature = (
    suspension=None, *, speed_kmh=None, speed_m_s=None, duration_s=None, dt_s=None, seed=None,
    spectrum=None, track=None, config=None
))]
#[allow(clippy::too_many_arguments)]
pub fn simulate_vehicle(
    py: Python<'_>,
    suspension: Option<&Bound<'_, PyAny>>,
    speed_kmh: Option<f64>,
    speed_m_s: Option<f64>,
    duration_s: Option<f64>,
    dt_s: Option<f64>,
    seed: Option<&Bound<'_, PyAny>>,
    spectrum: Option<&str>,
    track: Option<&Bound<'_, PyAny>>,
    config: Option<&Bound<'_, PyAny>>,
) -> PyResult<VehicleResult> {
    let options = RunOptions { speed_kmh, speed_m_s, duration_s, dt_s, spectrum, track, config };
    let mut run = options.build_seeded(seed)?;
    let mut label = "configured".to_string();
    if let Some(value) = suspension.filter(|s| !s.is_none()) {
        let (parsed, name) = suspension_from(value, "suspension", Presets::Vehicle)?;
        run.config.suspension = parsed;
        label = name;
    } else if matches!(run.config.suspension, Suspension::Hydraulic {}) {
        label = "passive".into();
    }
    run.validate().map_err(simulation_error)?;
    let (result, _) = crate::interrupt::interruptible(py, |stop| run.simulate_until(stop));
    let result = result.map_err(|e| match e {
        SimulationError::Interrupted { .. } => {
            pyo3::exceptions::PyKeyboardInterrupt::new_err(e.to_string())
        }
        other => simulation_error(other),
    })?;
    Ok(VehicleResult::new(result, label, run.rails.as_deref()))
}

/// A batch of 15-DOF runs: every suspension of `suspensions` (preset names, schema dicts or
/// `Controller`s) on the random track of every seed of `seeds` (`None`: the configured track
/// only), spread over `threads` threads (default: the available cores) inside one call with
/// the GIL released, with a tqdm bar of the runs on stderr unless `progress` is False; Ctrl-C
/// stops the runs and raises `KeyboardInterrupt`. The other keywords are those of
/// `simulate_vehicle`. Returns one dict per
/// run, seed-major (for each seed, every suspension in order): `suspension` (label), `seed`
/// (`None` without seeds), `summary` (as `VehicleResult.summary`) and `wall_time_s` (s). Each
/// run is bit-identical to the same `simulate_vehicle` call.
#[pyfunction]
#[pyo3(signature = (
    suspensions=None, seeds=None, *, speed_kmh=None, speed_m_s=None, duration_s=None,
    dt_s=None, spectrum=None, track=None, config=None, threads=None, progress=true
))]
#[allow(clippy::too_many_arguments)]
pub fn compare<'py>(
    py: Python<'py>,
    suspensions: Option<&Bound<'py, PyAny>>,
    seeds: Option<&Bound<'py, PyAny>>,
    speed_kmh: Option<f64>,
    speed_m_s: Option<f64>,
    duration_s: Option<f64>,
    dt_s: Option<f64>,
    spectrum: Option<&str>,
    track: Option<&Bound<'py, PyAny>>,
    config: Option<&Bound<'py, PyAny>>,
    threads: Option<&Bound<'py, PyAny>>,
    progress: bool,
) -> PyResult<Bound<'py, PyList>> {
    let options = RunOptions { speed_kmh, speed_m_s, duration_s, dt_s, spectrum, track, config };
    let base = options.build()?;
    let mut chosen: Vec<(String, Suspension)> = Vec::new();
    match suspensions.filter(|s| !s.is_none()) {
        None => {
            for name in DEFAULT_SUSPENSIONS {
                let preset = study::names::suspension(name).map_err(value_error)?;
                chosen.push((name.into(), preset));
            }
        }
        Some(list) => {
            if list.is_instance_of::<pyo3::types::PyString>() || list.cast::<PyDict>().is_ok() {
                return Err(PyTypeError::new_err(
                    "`suspensions` must be a list of presets, dicts or Controllers",
                ));
            }
            for (i, item) in list.try_iter()?.enumerate() {
                let name = format!("suspensions[{i}]");
                let (suspension, label) = suspension_from(&item?, &name, Presets::Vehicle)?;
                chosen.push((label, suspension));
            }
        }
    }
    if chosen.is_empty() {
        return Err(PyValueError::new_err("`suspensions` must name at least one suspension"));
    }
    let seeds = match seeds.filter(|s| !s.is_none()) {
        None => Vec::new(),
        Some(seeds) => seed_list(seeds)?,
    };
    let threads = match threads.filter(|t| !t.is_none()) {
        Some(value) => match crate::convert::unsigned(value, "threads")? {
            0 => return Err(PyValueError::new_err("`threads` = 0 must be >= 1")),
            n => usize::try_from(n).unwrap_or(usize::MAX),
        },
        None => study::batch::default_threads(),
    };
    let runs = chosen.len() * seeds.len().max(1);
    let bar = crate::progress::Bar::new(py, progress, runs, "compare", "run")?;
    let step = bar.step();
    let (comparison, stopped) = crate::interrupt::interruptible(py, |stop| {
        Comparison::run(&base, &chosen, &seeds, threads, false, stop, |_, _| step.call(()))
    });
    let failed = step.finish();
    bar.close(py)?;
    if stopped {
        return Err(crate::interrupt::interrupted("compare"));
    }
    failed?;
    let comparison = comparison.map_err(|e| match e {
        ComparisonError::SeedsNeedARandomTrack => value_error(OverrideError::NotRandom("seeds")),
        other => value_error(other),
    })?;
    let list = PyList::empty(py);
    for run in &comparison.runs {
        let row = PyDict::new(py);
        row.set_item("suspension", &run.suspension)?;
        row.set_item("seed", run.seed)?;
        row.set_item("summary", to_python(py, &run.summary)?)?;
        row.set_item("wall_time_s", run.wall_time_s)?;
        list.append(row)?;
    }
    Ok(list)
}

/// `seeds`: an iterable of non-negative integers, at least one.
fn seed_list(seeds: &Bound<'_, PyAny>) -> PyResult<Vec<u64>> {
    let not_a_list = || {
        PyTypeError::new_err(format!(
            "`seeds` must be a list of integers, got {}",
            type_name(seeds)
        ))
    };
    if seeds.is_instance_of::<pyo3::types::PyString>() {
        return Err(not_a_list());
    }
    let list = seeds
        .try_iter()
        .map_err(|_| not_a_list())?
        .enumerate()
        .map(|(i, seed)| crate::convert::unsigned(&seed?, &format!("seeds[{i}]")))
        .collect::<PyResult<Vec<_>>>()?;
    if list.is_empty() {
        return Err(PyValueError::new_err("`seeds` must hold at least one seed (or be None)"));
    }
    Ok(list)
}

fn value_error(error: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(error.to_string())
}

/// The track a run uses (random tracks from their seed), sampled every `step` m from 0 to the
/// run's end as a measured-track file holds it: a dict of float64 arrays `distance_m`, `left_m`
/// and `right_m` (m). The keywords are `simulate_vehicle`'s (`speed_kmh` or `speed_m_s`,
/// `duration_s`, `seed`, `spectrum`, `config`); the arrays can be passed back as its `track`.
#[pyfunction]
#[pyo3(signature = (*, speed_kmh=None, speed_m_s=None, duration_s=None, seed=None, spectrum=None, config=None, step=0.1))]
#[allow(clippy::too_many_arguments)]
pub fn track<'py>(
    py: Python<'py>,
    speed_kmh: Option<f64>,
    speed_m_s: Option<f64>,
    duration_s: Option<f64>,
    seed: Option<&Bound<'py, PyAny>>,
    spectrum: Option<&str>,
    config: Option<&Bound<'py, PyAny>>,
    step: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let options =
        RunOptions { speed_kmh, speed_m_s, duration_s, dt_s: None, spectrum, track: None, config };
    let run = options.build_seeded(seed)?;
    let samples =
        py.detach(|| study::track_samples::sample(&run.config, step)).map_err(simulation_error)?;
    let result = PyDict::new(py);
    result.set_item("distance_m", PyArray1::from_vec(py, samples.distance_m))?;
    result.set_item("left_m", PyArray1::from_vec(py, samples.left_m))?;
    result.set_item("right_m", PyArray1::from_vec(py, samples.right_m))?;
    Ok(result)
}

/// The 15-DOF suspension preset names (`simulate_vehicle(suspension=…)`).
#[pyfunction]
pub fn suspension_presets() -> Vec<&'static str> {
    Suspension::PRESETS.to_vec()
}
