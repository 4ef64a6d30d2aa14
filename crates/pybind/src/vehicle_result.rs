//! A finished 15-DOF run for Python: `VehicleResult` (NumPy copies of the record's columns, the
//! summary, the configuration, spectra, CSV/MCAP files) and the `FloorComfort` it reports.

use std::path::PathBuf;

use crate::convert::to_python;
use numpy::PyArray1;
use pyo3::exceptions::{PyKeyError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use vehicle::simulation::{SimulationResult, write_csv, write_mcap};
use vehicle::track::Track;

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
    pub(crate) fn new(result: SimulationResult, label: String, track: Option<&Track>) -> Self {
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
            let comfort =
                vehicle::simulation::FloorComfort::of(record.floor_acceleration(truck), fs)?;
            Ok(FloorComfort {
                point: ["leading", "trailing"][truck].into(),
                rating: comfort.rating().as_str().to_owned(),
                n_y: comfort.n_y,
                a_yp95: comfort.a_yp95,
                windows: comfort.windows,
                sperling_wz: comfort.sperling_wz,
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
