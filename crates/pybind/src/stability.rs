//! Running stability for Python (`vehicle::stability`, `study::rig`; `docs/physics.md` §9):
//! the linearised 15-DOF with creep contact over speeds, and the roller-rig grid of thesis
//! chapter 3. Conversion only: the names and the studies are the `study` and `vehicle` crates'.

use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use study::rig::{RigCell, RigGrid, rig_sweep};
use vehicle::simulation::SimulationConfig;
use vehicle::stability::LinearVehicle;
use vehicle::track::TrackConfig;

fn value_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// Speeds in km/h: finite, > 0 and increasing (`name` in the error).
fn speeds_m_s(speeds_kmh: &[f64], name: &str) -> PyResult<Vec<f64>> {
    if speeds_kmh.is_empty()
        || speeds_kmh.iter().any(|v| !(v.is_finite() && *v > 0.0))
        || speeds_kmh.windows(2).any(|w| w[1] <= w[0])
    {
        return Err(PyValueError::new_err(format!(
            "`{name}` must be a non-empty increasing list of speeds > 0 km/h"
        )));
    }
    Ok(speeds_kmh.iter().map(|v| v / 3.6).collect())
}

/// Linear running stability with creep contact: per speed (km/h) the `modes` least-damped modes
/// of the 15-DOF linearised there. `suspension` is `"passive"` (hydraulic dampers),
/// `"passive-on"` (MR dampers at `current` A, linearised at `velocity_amplitude` m/s) or an ideal
/// linear law (`"active-skyhook"`, …); `vehicle` is `"thesis"` or `"creep-default"`.
///
/// Returns a dict of NumPy arrays: `speed_kmh` (n), `frequency_hz` and `damping_ratio` (n × modes,
/// least damped first), `dominant` (per speed and mode, the DOF names that dominate the mode),
/// `root_locus` (per speed an m × 2 array of every eigenvalue `[Re, Im ≥ 0]`, 1/s and rad/s) and
/// `critical_speed_kmh` (the linear critical speed to 0.1 km/h, `None` if stable throughout).
#[pyfunction]
#[pyo3(signature = (speeds_kmh, suspension="passive", current=1.0, velocity_amplitude=0.02, vehicle="thesis", modes=3))]
pub fn stability<'py>(
    py: Python<'py>,
    speeds_kmh: Vec<f64>,
    suspension: &str,
    current: f64,
    velocity_amplitude: f64,
    vehicle: &str,
    modes: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let speeds = speeds_m_s(&speeds_kmh, "speeds_kmh")?;
    if modes == 0 {
        return Err(PyValueError::new_err("`modes` must be >= 1"));
    }
    let config = SimulationConfig {
        vehicle: study::stability::vehicle(vehicle).map_err(value_error)?,
        ..SimulationConfig::default()
    };
    let dampers = study::stability::linear_dampers(suspension, current, velocity_amplitude)
        .map_err(value_error)?;
    let model = LinearVehicle::new(&config, dampers).map_err(value_error)?;
    let sweep = py.detach(|| model.sweep(&speeds, modes)).map_err(value_error)?;
    let n = sweep.points.len();
    let mut frequency = vec![vec![f64::NAN; modes]; n];
    let mut damping = vec![vec![f64::NAN; modes]; n];
    let dominant = pyo3::types::PyList::empty(py);
    let root_locus = pyo3::types::PyList::empty(py);
    for (k, point) in sweep.points.iter().enumerate() {
        let names = pyo3::types::PyList::empty(py);
        for (m, mode) in point.least_damped.iter().enumerate() {
            frequency[k][m] = mode.frequency_hz;
            damping[k][m] = mode.damping_ratio;
            names.append(mode.dominant.clone())?;
        }
        dominant.append(names)?;
        let roots: Vec<Vec<f64>> = point.root_locus.iter().map(|r| r.to_vec()).collect();
        root_locus.append(PyArray2::from_vec2(py, &roots).map_err(value_error)?)?;
    }
    let result = PyDict::new(py);
    result.set_item("speed_kmh", PyArray1::from_vec(py, speeds_kmh))?;
    result.set_item("frequency_hz", PyArray2::from_vec2(py, &frequency).map_err(value_error)?)?;
    result.set_item("damping_ratio", PyArray2::from_vec2(py, &damping).map_err(value_error)?)?;
    result.set_item("dominant", dominant)?;
    result.set_item("root_locus", root_locus)?;
    result.set_item("critical_speed_kmh", sweep.critical_speed_m_s.map(|v| v * 3.6))?;
    Ok(result)
}

/// The runs of the roller-rig grid of thesis chapter 3 (`study::rig::rig_sweep`), speed-major,
/// each as JSON text (a sweep run, as `sweep_runs` gives them and `run_sweep` runs them, here or
/// in a Dask worker): passive-on MR dampers at each of `currents` (A) and each of `speeds_kmh`,
/// creep contact, `duration_s` per cell on the random track of `spectrum` (`"german-low"`,
/// `"german-high"`, `"chinese"`), the damper forces scaled by `force_scale`.
#[pyfunction]
#[pyo3(signature = (speeds_kmh, currents, *, spectrum=None, duration_s=30.0, vehicle="thesis", force_scale=1.0))]
pub fn rig_runs(
    speeds_kmh: Vec<f64>,
    currents: Vec<f64>,
    spectrum: Option<&str>,
    duration_s: f64,
    vehicle: &str,
    force_scale: f64,
) -> PyResult<Vec<String>> {
    speeds_m_s(&speeds_kmh, "speeds_kmh")?;
    if currents.is_empty() || currents.iter().any(|i| !(i.is_finite() && *i >= 0.0)) {
        return Err(PyValueError::new_err(
            "`currents` must be a non-empty list of currents >= 0 A",
        ));
    }
    let mut config = SimulationConfig {
        vehicle: study::stability::vehicle(vehicle).map_err(value_error)?,
        duration_s,
        ..SimulationConfig::default()
    };
    if let (Some(name), TrackConfig::Random(random)) = (spectrum, &mut config.track) {
        random.spectrum = study::names::spectrum(name).map_err(value_error)?;
    }
    config.validate().map_err(value_error)?;
    let sweep = rig_sweep(&config, &speeds_kmh, &currents, force_scale).map_err(value_error)?;
    let runs = sweep.runs().map_err(value_error)?;
    runs.iter().map(|run| serde_json::to_string(run).map_err(value_error)).collect()
}

/// The roller-rig grid from the rows of its runs (`run_sweep` of `rig_runs(speeds_kmh,
/// currents, …)`, in that order).
///
/// Returns a dict of NumPy arrays, speeds × currents: `n_y` (6·a_YP95 at the worse floor point,
/// NaN without a 5 s window), `body_wd_rms` (m/s²), `bogie_p95_1s_rms` (m/s²), `stable` (EN 14363;
/// False also where the run was too short to tell), and `best_current` (per speed the current of
/// lowest `n_y`, A, NaN without comfort), with `speed_kmh` and `current_a`.
#[pyfunction]
pub fn rig_grid<'py>(
    py: Python<'py>,
    speeds_kmh: Vec<f64>,
    currents: Vec<f64>,
    rows: Vec<Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let speeds = speeds_m_s(&speeds_kmh, "speeds_kmh")?;
    let cells = rows
        .iter()
        .enumerate()
        .map(|(i, row)| {
            let item = |name: &str| -> PyResult<Bound<'py, PyAny>> {
                row.get_item(name)?.ok_or_else(|| {
                    PyValueError::new_err(format!("`rows[{i}]` has no `{name}`: not a rig row"))
                })
            };
            let number = |name: &str| -> PyResult<f64> {
                let value = item(name)?;
                value.extract().map_err(|_| {
                    PyValueError::new_err(format!(
                        "`rows[{i}]['{name}']` = {value} is not a number"
                    ))
                })
            };
            let stable = item("stable")?;
            let stable: Option<bool> = stable.extract().map_err(|_| {
                PyValueError::new_err(format!("`rows[{i}]['stable']` = {stable} is not a flag"))
            })?;
            Ok(RigCell::new(
                number("speed_m_s")?,
                number("current_a")?,
                [number("floor_n_y_1")?, number("floor_n_y_2")?],
                number("body_lateral_wd_rms_m_s2")?,
                [
                    number("truck_lateral_p95_1s_rms_1_m_s2")?,
                    number("truck_lateral_p95_1s_rms_2_m_s2")?,
                ],
                stable,
            ))
        })
        .collect::<PyResult<Vec<RigCell>>>()?;
    let grid = RigGrid::of_cells(speeds, currents.clone(), cells).map_err(value_error)?;
    let (rows, columns) = (grid.speeds_m_s.len(), currents.len());
    let table = |value: &dyn Fn(&RigCell) -> f64| -> Vec<Vec<f64>> {
        (0..rows)
            .map(|s| (0..columns).map(|c| value(&grid.cells[s * columns + c])).collect())
            .collect()
    };
    let stable: Vec<Vec<bool>> = (0..rows)
        .map(|s| (0..columns).map(|c| grid.cells[s * columns + c].stable == Some(true)).collect())
        .collect();
    let result = PyDict::new(py);
    result.set_item("speed_kmh", PyArray1::from_vec(py, speeds_kmh))?;
    result.set_item("current_a", PyArray1::from_vec(py, currents.clone()))?;
    let array = |t: Vec<Vec<f64>>| PyArray2::from_vec2(py, &t).map_err(value_error);
    result.set_item("n_y", array(table(&|c| c.n_y.unwrap_or(f64::NAN)))?)?;
    result.set_item("body_wd_rms", array(table(&|c| c.body_wd_rms))?)?;
    result.set_item("bogie_p95_1s_rms", array(table(&|c| c.bogie_p95_1s_rms))?)?;
    result.set_item("stable", PyArray2::from_vec2(py, &stable).map_err(value_error)?)?;
    let best: Vec<f64> =
        grid.best_current.iter().map(|b| b.map_or(f64::NAN, |k| currents[k])).collect();
    result.set_item("best_current", PyArray1::from_vec(py, best))?;
    Ok(result)
}
