//! The vehicle simulators (`vehicle`) for Python: the 15-DOF CRH3 lateral vehicle in closed loop
//! (`simulate_vehicle`, `compare`) and the quarter car of thesis §5.2 (`simulate_quarter_car`).
//!
//! A run is configured by the crate's serde schemas (`SimulationConfig`,
//! `QuarterCarSimulation`), given as a dict, TOML text or TOML file, with keyword overrides on
//! top; suspensions by preset name, schema dict or a `Controller`. Every run executes with the
//! GIL released; batches run on several threads inside one released call. Results keep the
//! Rust record and hand out NumPy copies of its columns on request.

use std::path::PathBuf;

use crate::control::Controller;
use crate::convert::{Samples, config_from, to_python, type_name};
use numpy::PyArray1;
use pyo3::exceptions::{PyKeyError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use study::overrides::{OverrideError, RunOverrides, random_track};
use study::run::Run;
use vehicle::simulation::{
    QuarterCarSimulation, SimulationConfig, SimulationError, SimulationResult, Suspension,
    write_csv, write_mcap,
};
use vehicle::track::{SampledRails, Track, TrackConfig, TrackSpectrum};

fn simulation_error(error: SimulationError) -> PyErr {
    PyValueError::new_err(error.to_string())
}

/// Which preset table a suspension name is looked up in.
#[derive(Clone, Copy)]
enum Presets {
    /// [`study::names::suspension`]: the 15-DOF vehicle's gains.
    Vehicle,
    /// [`study::names::quarter_car_law`]: the quarter car's gains (thesis §5.2).
    QuarterCar,
}

/// A suspension argument: a preset name, a dict/TOML of the `Suspension` schema (`kind =
/// "hydraulic" | "mr" | "active"`) or a `Controller` (its configuration drives four MR dampers).
/// Returns the suspension and a label (the preset name, the controller's law, or "configured").
fn suspension_from(
    value: &Bound<'_, PyAny>,
    name: &str,
    presets: Presets,
) -> PyResult<(Suspension, String)> {
    if let Ok(controller) = value.cast::<Controller>() {
        let config = controller.get().config();
        let label = format!("mr-{}", controller.getattr("law")?.extract::<String>()?);
        return Ok((Suspension::Mr { controller: config, plant_model: None }, label));
    }
    if let Ok(preset) = value.extract::<String>()
        && !preset.contains('=')
        && !preset.contains('\n')
    {
        let found = match presets {
            Presets::Vehicle => study::names::suspension(&preset),
            Presets::QuarterCar => study::names::quarter_car_law(&preset),
        };
        return found.map(|s| (s, preset.clone())).map_err(|e| {
            PyValueError::new_err(format!(
                "`{name}`: {e}; or a dict like {{\"kind\": \"mr\", \"controller\": {{...}}}}"
            ))
        });
    }
    let suspension: Suspension =
        crate::convert::parse_toml(&crate::convert::toml_text(value, name)?, name)?;
    Ok((suspension, "configured".into()))
}

/// A track argument: a dict of the `TrackConfig` schema (`kind = "random" | "ideal" | "sinusoid"
/// | "bump" | "measured"`), or a `(distance, left, right)` triple of 1-d arrays (m) of measured
/// rail irregularity (distances strictly increasing).
enum TrackArgument {
    /// A track configuration (built by the run).
    Config(TrackConfig),
    /// Measured rails, linearly interpolated between samples, zero outside.
    Arrays(SampledRails),
}

fn track_from(value: &Bound<'_, PyAny>) -> PyResult<TrackArgument> {
    if value.cast::<PyDict>().is_ok() {
        return Ok(TrackArgument::Config(config_from(Some(value), "track")?));
    }
    let is_sequence =
        value.is_instance_of::<pyo3::types::PyTuple>() || value.is_instance_of::<PyList>();
    if !is_sequence {
        return Err(PyTypeError::new_err(format!(
            "`track` must be a dict (a track configuration) or a (distance, left, right) tuple \
             of 1-d arrays, got {}",
            type_name(value)
        )));
    }
    if value.len()? != 3 {
        return Err(PyValueError::new_err(format!(
            "`track` must hold 3 arrays (distance, left, right), got {}",
            value.len()?
        )));
    }
    let names = ["track[0] (distance)", "track[1] (left)", "track[2] (right)"];
    let mut arrays: [Vec<f64>; 3] = Default::default();
    for (k, slot) in arrays.iter_mut().enumerate() {
        let samples = Samples::Array(Samples::extract_array(&value.get_item(k)?, names[k], 2)?);
        samples.require_finite(names[k])?;
        if let Samples::Array(values) = samples {
            *slot = values;
        }
    }
    let [distance, left, right] = arrays;
    let rails = SampledRails::from_table(distance, left, right)
        .map_err(|e| PyValueError::new_err(format!("`track`: {e}")))?;
    Ok(TrackArgument::Arrays(rails))
}

/// Parses a spectrum name ([`study::names::spectrum`]).
fn spectrum_from(name: &str) -> PyResult<TrackSpectrum> {
    study::names::spectrum(name).map_err(|e| PyValueError::new_err(format!("`spectrum`: {e}")))
}

/// The options every 15-DOF entry point shares, applied over a base configuration.
struct RunOptions<'a, 'py> {
    speed_kmh: Option<f64>,
    speed_m_s: Option<f64>,
    duration_s: Option<f64>,
    dt_s: Option<f64>,
    spectrum: Option<&'a str>,
    track: Option<&'a Bound<'py, PyAny>>,
    config: Option<&'a Bound<'py, PyAny>>,
}

impl RunOptions<'_, '_> {
    /// [`RunOptions::build`] with the random track's `seed` too (`None`: the config's).
    fn build_seeded(&self, seed: Option<&Bound<'_, PyAny>>) -> PyResult<Run> {
        let seed = seed.filter(|s| !s.is_none()).map(|s| crate::convert::unsigned(s, "seed"));
        self.build_with(seed.transpose()?)
    }

    /// The base configuration: `config`, then the keyword overrides (not the suspension/seed).
    fn build(&self) -> PyResult<Run> {
        self.build_with(None)
    }

    /// `config`, then the keywords as [`study::overrides::RunOverrides`] (measured arrays as
    /// `track` are the run's rails, apart from the configuration).
    fn build_with(&self, seed: Option<u64>) -> PyResult<Run> {
        let mut config: SimulationConfig = config_from(self.config, "config")?;
        let given = self.track.filter(|t| !t.is_none()).map(track_from).transpose()?;
        let (track, rails) = match given {
            Some(TrackArgument::Config(track)) => (Some(track), None),
            Some(TrackArgument::Arrays(measured)) => {
                (None, Some(std::sync::Arc::new(Track::Sampled(measured))))
            }
            None => (None, None),
        };
        let overrides = RunOverrides {
            speed_kmh: self.speed_kmh,
            speed_m_s: self.speed_m_s,
            duration_s: self.duration_s,
            dt_s: self.dt_s,
            track,
            seed,
            spectrum: self.spectrum.map(spectrum_from).transpose()?,
            ..RunOverrides::default()
        };
        overrides.apply(&mut config, rails.is_some()).map_err(override_error)?;
        Ok(Run { config, rails })
    }
}

fn override_error(error: OverrideError) -> PyErr {
    PyValueError::new_err(error.to_string())
}

/// Ride comfort at one floor point of the car body (lateral): UIC 513 / EN 12299 and Sperling.
#[pyclass(frozen, module = "mrtrain._native", name = "FloorComfort")]
pub struct FloorComfort {
    /// "leading" or "trailing": the floor point over that truck's centre.
    #[pyo3(get)]
    point: String,
    /// `N_y = 6 a_YP95` (thesis eq 3.2), dimensionless.
    #[pyo3(get)]
    n_y: f64,
    /// 95th percentile of the 5 s Wd-weighted RMS lateral acceleration, m/s².
    #[pyo3(get)]
    a_yp95: f64,
    /// Number of 5 s windows.
    #[pyo3(get)]
    windows: usize,
    /// UIC rating of `n_y` ("very good" … "very poor").
    #[pyo3(get)]
    rating: String,
    /// Sperling ride index `Wz` (lateral weighting), dimensionless.
    #[pyo3(get)]
    sperling_wz: f64,
}

#[pymethods]
impl FloorComfort {
    fn __repr__(&self) -> String {
        format!(
            "FloorComfort(point={:?}, n_y={:.3}, sperling_wz={:.3}, rating={:?})",
            self.point, self.n_y, self.sperling_wz, self.rating
        )
    }
}

/// A finished 15-DOF run: its time series (NumPy copies on request), summary and configuration.
///
/// `result["a_y_c"]` is a column as a float64 array (`columns` maps every name to its SI unit:
/// `t`; the 15 DOF positions `y_c`, `phi_c`, `theta_c`, `y_t1`, … in m or rad; their
/// accelerations `a_y_c`, … in m/s² or rad/s²; `floor_leading_ay`, `floor_trailing_ay` in m/s²;
/// per damper `ll`/`lr`/`tl`/`tr`: `_displacement` m, `_velocity` m/s, `_force` N, `_current`
/// A, `_desired_force` N).
#[pyclass(frozen, module = "mrtrain._native", name = "VehicleResult")]
pub struct VehicleResult {
    result: SimulationResult,
    label: String,
    /// Measured rails the run used instead of `config.track`: (samples, start m, end m).
    measured: Option<(usize, f64, f64)>,
}

impl VehicleResult {
    fn new(result: SimulationResult, label: String, track: Option<&Track>) -> Self {
        let measured = match track {
            Some(Track::Sampled(r)) => Some((r.left().len(), r.start_m(), r.end_m())),
            _ => None,
        };
        Self { result, label, measured }
    }

    fn column(&self, name: &str) -> PyResult<&[f64]> {
        self.result.record.column(name).ok_or_else(|| {
            PyKeyError::new_err(format!(
                "no column `{name}`; `VehicleResult.columns` lists them (e.g. a_y_c, \
                 floor_leading_ay, ll_force)"
            ))
        })
    }
}

#[pymethods]
impl VehicleResult {
    /// Column `name` as a float64 array (a copy), in its SI unit (`columns`).
    fn __getitem__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyArray1<f64>>> {
        Ok(PyArray1::from_slice(py, self.column(name)?))
    }

    fn __contains__(&self, name: &str) -> bool {
        self.result.record.column(name).is_some()
    }

    /// Column names → SI units, in record order.
    #[getter]
    fn columns<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let dict = PyDict::new(py);
        for column in self.result.record.columns() {
            dict.set_item(&column.name, column.unit)?;
        }
        Ok(dict)
    }

    /// The column names, in record order.
    fn keys(&self) -> Vec<String> {
        self.result.record.columns().iter().map(|c| c.name.clone()).collect()
    }

    /// Sample times, s (every `dt_s` from 0).
    #[getter]
    fn time<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.result.record.time())
    }

    /// Plant step (sample interval), s.
    #[getter]
    fn dt_s(&self) -> f64 {
        self.result.config.dt_s
    }

    /// Sample rate `1/dt_s`, Hz.
    #[getter]
    fn fs(&self) -> f64 {
        1.0 / self.result.config.dt_s
    }

    /// Number of samples.
    #[getter]
    fn samples(&self) -> usize {
        self.result.record.len()
    }

    /// The suspension's label: its preset name, `mr-<law>` for a `Controller`, or "configured".
    #[getter]
    fn suspension(&self) -> &str {
        &self.label
    }

    /// The run's statistics as a dict (the Rust `Summary`, as `mrtrain simulate --json` prints
    /// it): RMS car-body accelerations `body_lateral_rms` (m/s²), `body_yaw_rms`,
    /// `body_roll_rms` (rad/s²), `body_lateral_max`, `truck_lateral_rms`/`truck_yaw_rms` (per
    /// truck), `floor_lateral_rms`, `damper_force_rms` (N), `damper_current_mean` (A),
    /// `clipped_fraction`, `floor_comfort` (two dicts: `n_y`, `a_yp95`, `windows`, `sperling_wz`;
    /// `None` for runs shorter than 5 s, with the reason in `comfort_note`).
    #[getter]
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_python(py, &self.result.summary)
    }

    /// The configuration that produced the run (the `SimulationConfig` schema, SI units), as a
    /// dict accepted back by `simulate_vehicle(config=…)`. A run on measured arrays has
    /// `track = {"kind": "arrays", "samples": n, "start_m": …, "end_m": …}` instead.
    #[getter]
    fn config<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let config = to_python(py, &self.result.config)?;
        if let Some((samples, start, end)) = self.measured {
            let track = PyDict::new(py);
            track.set_item("kind", "arrays")?;
            track.set_item("samples", samples)?;
            track.set_item("start_m", start)?;
            track.set_item("end_m", end)?;
            config.set_item("track", track)?;
        }
        Ok(config)
    }

    /// RMS `sqrt(Σ x²/n)` of column `name`, in its unit.
    fn rms(&self, name: &str) -> PyResult<f64> {
        Ok(vehicle::signal::rms(self.column(name)?))
    }

    /// One-sided amplitude spectrum of column `name` (mean removed, rectangular window):
    /// `(frequency, amplitude)` with frequencies `k·fs/n` (Hz) and amplitudes `2|X_k|/n` in the
    /// column's unit (a sine of amplitude A at a bin frequency shows as A). GIL released.
    fn amplitude_spectrum<'py>(
        &self,
        py: Python<'py>,
        name: &str,
    ) -> PyResult<crate::convert::ArrayPair<'py, f64, f64>> {
        let x = self.column(name)?;
        let fs = 1.0 / self.result.config.dt_s;
        let (f, a) = py.detach(|| vehicle::signal::amplitude_spectrum(x, fs));
        Ok((PyArray1::from_vec(py, f), PyArray1::from_vec(py, a)))
    }

    /// Ride comfort at the floor points over the leading and trailing truck centres:
    /// `(leading, trailing)` `FloorComfort`s (`N_y = 6 a_YP95` Wd-weighted over 5 s windows, its
    /// UIC rating, Sperling `Wz`). Needs a run of at least 5 s (`ValueError` otherwise).
    fn comfort(&self, py: Python<'_>) -> PyResult<(FloorComfort, FloorComfort)> {
        let fs = 1.0 / self.result.config.dt_s;
        let record = &self.result.record;
        let point = |truck: usize| -> Result<FloorComfort, ride_comfort::ComfortError> {
            let a = record.floor_acceleration(truck);
            let uic = ride_comfort::lateral_comfort(a, fs)?;
            let wz = ride_comfort::sperling(a, fs, ride_comfort::Direction::Lateral)?;
            Ok(FloorComfort {
                point: ["leading", "trailing"][truck].into(),
                n_y: uic.n_y,
                a_yp95: uic.a_yp95,
                windows: uic.windows,
                rating: uic.rating.as_str().to_owned(),
                sperling_wz: wz.wz,
            })
        };
        py.detach(|| Ok((point(0)?, point(1)?)))
            .map_err(|e: ride_comfort::ComfortError| PyValueError::new_err(format!("comfort: {e}")))
    }

    /// Every column as a `dict` of name → float64 array (copies).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let dict = PyDict::new(py);
        for (i, column) in self.result.record.columns().iter().enumerate() {
            dict.set_item(&column.name, PyArray1::from_slice(py, self.result.record.column_at(i)))?;
        }
        Ok(dict)
    }

    /// Writes the time series as CSV (header `name [unit]`, one row per sample), as `mrtrain
    /// simulate --csv` does. GIL released.
    fn write_csv(&self, py: Python<'_>, path: PathBuf) -> PyResult<()> {
        py.detach(|| write_csv(&self.result.record, &path)).map_err(|e| {
            pyo3::exceptions::PyOSError::new_err(format!("writing {}: {e}", path.display()))
        })
    }

    /// Writes the time series as MCAP (channels `/<prefix>/carbody`, `/trucks`, `/wheelsets`,
    /// `/floor`, `/dampers`; JSON schema with units; log time = simulated time), as `mrtrain
    /// simulate --mcap` does; `prefix` defaults to the suspension label. Returns the number of
    /// messages written. GIL released.
    #[pyo3(signature = (path, prefix=None))]
    fn write_mcap(&self, py: Python<'_>, path: PathBuf, prefix: Option<String>) -> PyResult<u64> {
        let prefix = prefix.unwrap_or_else(|| self.label.clone());
        py.detach(|| write_mcap(&self.result.record, &prefix, &path)).map_err(|e| {
            pyo3::exceptions::PyOSError::new_err(format!("writing {}: {e}", path.display()))
        })
    }

    fn __repr__(&self) -> String {
        let s = &self.result.summary;
        format!(
            "VehicleResult(suspension={:?}, samples={}, body_lateral_rms={:.4} m/s², \
             body_yaw_rms={:.4} rad/s²)",
            self.label,
            self.result.record.len(),
            s.body_lateral_rms,
            s.body_yaw_rms
        )
    }
}

/// One closed-loop run of the CRH3 15-DOF lateral vehicle (thesis §5.3) on a track.
///
/// The run is `config` (a dict, TOML text or TOML file of the `SimulationConfig` schema:
/// `vehicle`, `damper`, `suspension`, `track`, `speed_m_s`, `duration_s`, `dt_s`,
/// `control_period_s`, `sensor_noise`; omitted fields keep the thesis values) with the keywords
/// on top; every keyword left `None` keeps the config's value (defaults in parentheses):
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
    let mut chosen: Vec<(Suspension, String)> = Vec::new();
    match suspensions.filter(|s| !s.is_none()) {
        None => {
            for name in ["passive", "passive-off", "clipped-nsv", "nsf"] {
                chosen.push((Suspension::preset(name).unwrap_or_default(), name.into()));
            }
        }
        Some(list) => {
            if list.is_instance_of::<pyo3::types::PyString>() || list.cast::<PyDict>().is_ok() {
                return Err(PyTypeError::new_err(
                    "`suspensions` must be a list of presets, dicts or Controllers",
                ));
            }
            for (i, item) in list.try_iter()?.enumerate() {
                chosen.push(suspension_from(
                    &item?,
                    &format!("suspensions[{i}]"),
                    Presets::Vehicle,
                )?);
            }
        }
    }
    if chosen.is_empty() {
        return Err(PyValueError::new_err("`suspensions` must name at least one suspension"));
    }
    let seed_list: Vec<Option<u64>> = match seeds.filter(|s| !s.is_none()) {
        None => vec![None],
        Some(seeds) => {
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
                .map(|(i, seed)| {
                    Ok(Some(crate::convert::unsigned(&seed?, &format!("seeds[{i}]"))?))
                })
                .collect::<PyResult<Vec<_>>>()?;
            if list.is_empty() {
                return Err(PyValueError::new_err(
                    "`seeds` must hold at least one seed (or be None)",
                ));
            }
            list
        }
    };
    let mut runs: Vec<(Run, String, Option<u64>)> = Vec::new();
    for &seed in &seed_list {
        for (suspension, label) in &chosen {
            let mut run = base.clone();
            if let Some(seed) = seed {
                random_track(&mut run.config, run.rails.is_some(), "seeds")
                    .map_err(override_error)?
                    .seed = seed;
            }
            run.config.suspension = suspension.clone();
            run.validate().map_err(simulation_error)?;
            runs.push((run, label.clone(), seed));
        }
    }
    let threads = match threads.filter(|t| !t.is_none()) {
        Some(value) => match crate::convert::unsigned(value, "threads")? {
            0 => return Err(PyValueError::new_err("`threads` = 0 must be >= 1")),
            n => usize::try_from(n).unwrap_or(usize::MAX),
        },
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    }
    .min(runs.len());
    let bar = crate::progress::Bar::new(py, progress, runs.len(), "compare", "run")?;
    let step = bar.step();
    let (outcomes, stopped) = crate::interrupt::interruptible(py, |stop| {
        study::batch::run_all(runs.len(), threads, stop, |i| {
            let outcome = runs[i].0.simulate_until(stop).map(|r| r.summary);
            step.call(());
            outcome
        })
    });
    let failed = step.finish();
    bar.close(py)?;
    if stopped {
        return Err(crate::interrupt::interrupted("compare"));
    }
    failed?;
    let list = PyList::empty(py);
    for ((_, label, seed), outcome) in runs.iter().zip(outcomes) {
        let study::batch::Timed { value: summary, wall_time_s: wall } = outcome.map_err(|e| {
            let at = seed.map_or_else(String::new, |s| format!(" (seed {s})"));
            PyValueError::new_err(format!("{label}{at}: {e}"))
        })?;
        let row = PyDict::new(py);
        row.set_item("suspension", label)?;
        row.set_item("seed", *seed)?;
        row.set_item("summary", to_python(py, &summary)?)?;
        row.set_item("wall_time_s", wall)?;
        list.append(row)?;
    }
    Ok(list)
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

/// A quarter-car run (thesis §5.2): time series as float64 arrays and steady-state maxima.
#[pyclass(frozen, module = "mrtrain._native", name = "QuarterCarResult")]
pub struct QuarterCarResult {
    result: vehicle::simulation::QuarterCarResult,
    config: QuarterCarSimulation,
    label: String,
}

/// Generates the array getters of `QuarterCarResult` (name: doc with unit) beside its other
/// methods (`$rest`), in the one `#[pymethods]` block pyo3 allows.
macro_rules! quarter_car_arrays {
    ($($field:ident: $doc:tt),* ; $($rest:tt)*) => {
        /// The array names of a quarter-car result, in order.
        const QUARTER_CAR_ARRAYS: &[&str] = &[$(stringify!($field)),*];

        impl QuarterCarResult {
            fn array(&self, name: &str) -> Option<&[f64]> {
                match name {
                    $(stringify!($field) => Some(&self.result.$field),)*
                    _ => None,
                }
            }
        }

        #[pymethods]
        impl QuarterCarResult {
            $(
                #[doc = $doc]
                #[getter]
                fn $field<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
                    PyArray1::from_slice(py, &self.result.$field)
                }
            )*
            $($rest)*
        }
    };
}

quarter_car_arrays! {
    time: "Time, s.",
    sprung_displacement: "Sprung-mass displacement `x_s`, m.",
    sprung_acceleration: "Sprung-mass acceleration `ẍ_s`, m/s².",
    relative_displacement: "Suspension relative displacement `x_s − x_u`, m.",
    relative_velocity: "Suspension relative velocity `ẋ_s − ẋ_u`, m/s.",
    force: "Suspension force (positive resisting positive relative velocity), N.",
    desired_force: "Desired force of the law (= force for passive and ideal suspensions), N.",
    current: "MR coil current, A (0 without an MR damper).";
    /// Steady-state max |x_s| (about the static equilibrium) over the final `steady_window_s`, m.
    #[getter]
    fn max_displacement(&self) -> f64 {
        self.result.max_displacement
    }

    /// Steady-state max |ẍ_s| over the final `steady_window_s`, m/s².
    #[getter]
    fn max_acceleration(&self) -> f64 {
        self.result.max_acceleration
    }

    /// The law's label: its preset name, `mr-<law>` for a `Controller`, or "configured".
    #[getter]
    fn law(&self) -> &str {
        &self.label
    }

    /// The configuration that produced the run (the `QuarterCarSimulation` schema), as a dict.
    #[getter]
    fn config<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_python(py, &self.config)
    }

    /// Every array as a `dict` of name → float64 array (copies).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let dict = PyDict::new(py);
        for name in QUARTER_CAR_ARRAYS {
            if let Some(values) = self.array(name) {
                dict.set_item(*name, PyArray1::from_slice(py, values))?;
            }
        }
        Ok(dict)
    }

    fn __repr__(&self) -> String {
        format!(
            "QuarterCarResult(law={:?}, max_displacement={:.4e} m, max_acceleration={:.4} m/s²)",
            self.label, self.result.max_displacement, self.result.max_acceleration
        )
    }
}

/// The quarter car of thesis §5.2 (docs/physics.md §4, Table 5.1) on the sinusoidal track `x_t = A sin
/// 2πft`, in closed loop.
///
/// `config` is a dict, TOML text or TOML file of the `QuarterCarSimulation` schema (`plant`,
/// `damper`, `suspension`, `track_amplitude_m` (default 0.01), `track_frequency_hz` (2),
/// `duration_s` (10), `dt_s` (1e-3), `control_period_s` (1e-3), `steady_window_s` (2));
/// `overrides` set top-level fields of it by keyword (`duration_s=4`, `plant={...}`, …;
/// unknown names raise `ValueError`). `law` (`None`: the config's suspension, passive by
/// default) is a preset with the quarter-car gains of the thesis — "passive", "passive-off",
/// "clipped-nsv" (NSV −140 kN/m, 18 kN·s/m on the MR damper), "nsf" (−140 kN/m, 1.8 kN),
/// "skyhook" (50 kN·s/m), the ideal actuators "active-skyhook", "active-nsv",
/// "active-nsv-300", "active-nsf" — as `mrtrain quarter-car --law`, a dict of the `Suspension`
/// schema, or a `Controller`. Runs with the GIL released; returns a `QuarterCarResult`.
#[pyfunction]
#[pyo3(signature = (law=None, config=None, **overrides))]
pub fn simulate_quarter_car(
    py: Python<'_>,
    law: Option<&Bound<'_, PyAny>>,
    config: Option<&Bound<'_, PyAny>>,
    overrides: Option<&Bound<'_, PyDict>>,
) -> PyResult<QuarterCarResult> {
    let mut config: QuarterCarSimulation = config_from(config, "config")?;
    if let Some(overrides) = overrides.filter(|o| !o.is_empty()) {
        let base = toml::Value::try_from(&config)
            .map_err(|e| PyValueError::new_err(format!("cannot convert config: {e}")))?;
        let toml::Value::Table(mut table) = base else {
            return Err(PyValueError::new_err("quarter-car config is not a table"));
        };
        let text = crate::convert::toml_text(overrides.as_any(), "overrides")?;
        let patch: toml::Table =
            toml::from_str(&text).map_err(|e| PyValueError::new_err(format!("overrides: {e}")))?;
        for (key, value) in patch {
            table.insert(key, value);
        }
        let text = toml::to_string(&table)
            .map_err(|e| PyValueError::new_err(format!("overrides: {e}")))?;
        config = crate::convert::parse_toml(&text, "overrides")?;
    }
    let mut label = match config.suspension {
        Suspension::Hydraulic {} => "passive".to_string(),
        _ => "configured".to_string(),
    };
    if let Some(value) = law.filter(|l| !l.is_none()) {
        let (suspension, name) = suspension_from(value, "law", Presets::QuarterCar)?;
        config.suspension = suspension;
        label = name;
    }
    let result = py
        .detach(|| vehicle::simulation::simulate_quarter_car(&config))
        .map_err(simulation_error)?;
    Ok(QuarterCarResult { result, config, label })
}

/// The 15-DOF suspension preset names (`simulate_vehicle(suspension=…)`).
#[pyfunction]
pub fn suspension_presets() -> Vec<&'static str> {
    Suspension::PRESETS.to_vec()
}
