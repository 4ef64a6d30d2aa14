//! Sweeps and gain tuning for Python (`study::sweep`, `study::tune`): conversion only.
//!
//! A sweep is expanded in Rust into self-contained run descriptions (JSON text,
//! [`study::sweep::SweepRun`]) by `sweep_runs`; `run_sweep` runs a batch of them with the GIL
//! released and returns one flat row (a dict) per run. The Python package's local backend calls
//! both in one process; its Dask backend ships batches of the descriptions to workers, which
//! call `run_sweep` there — the same Rust code on the same descriptions, hence the same rows;
//! `sweep_batches` deals the descriptions into those batches.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use study::sweep::{Cell, Sweep, SweepRun, batches, execute, table};
use study::tune::{
    Actuation, Objective, SearchOptions, TradeOff, TuneProgress, TuneStudy, TunedLaw,
};
use vehicle::simulation::SimulationConfig;

use crate::convert::{config_from, to_python, unsigned};
use crate::interrupt::{interrupted, interruptible};
use crate::progress::Callback;

fn value_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// Threads to use: `threads` (an integer >= 1) or every core, at most `runs`.
fn thread_count(threads: Option<&Bound<'_, PyAny>>, runs: usize) -> PyResult<usize> {
    let threads = match threads.filter(|t| !t.is_none()) {
        Some(value) => match unsigned(value, "threads")? {
            0 => return Err(PyValueError::new_err("`threads` = 0 must be >= 1")),
            n => usize::try_from(n).unwrap_or(usize::MAX),
        },
        None => study::batch::default_threads(),
    };
    Ok(threads.min(runs.max(1)))
}

/// The runs of a sweep description, in table order, each as JSON text (a `SweepRun`: the row's
/// configuration columns and the complete run config) — what `run_sweep` takes, here or in a
/// worker process. `description` is a dict, TOML text or a TOML file path of the sweep schema:
/// `base` (a run config) with `grid` (`speeds_kmh`, `suspensions`, `currents_a`, `gains` =
/// {`law`, `actuation`, `values`}, `seeds`, `contacts`), or a list `runs` of {`label`, `config`}.
/// Every run config is validated; an invalid one raises `ValueError` naming the run and field.
#[pyfunction]
#[pyo3(signature = (description=None))]
pub fn sweep_runs(description: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<String>> {
    let sweep: Sweep = config_from(description, "description")?;
    let runs = sweep.runs().map_err(value_error)?;
    runs.iter().map(|run| serde_json::to_string(run).map_err(value_error)).collect()
}

/// The run descriptions of `sweep_runs`, parsed (an error names the first one that is not).
fn parse_runs(runs: &[String]) -> PyResult<Vec<SweepRun>> {
    runs.iter()
        .enumerate()
        .map(|(i, text)| {
            serde_json::from_str(text).map_err(|e| {
                PyValueError::new_err(format!("`runs[{i}]` is not a sweep run description: {e}"))
            })
        })
        .collect()
}

/// `sweep_runs` descriptions dealt into batches of about `batch_size` runs for a distributed
/// backend: lists of indices into `runs`, every run in one batch, the runs that share a track
/// (the suspensions or currents of one speed and seed) in the same batch, so that each worker
/// batch generates a track once.
#[pyfunction]
#[pyo3(signature = (runs, batch_size))]
pub fn sweep_batches(runs: Vec<String>, batch_size: usize) -> PyResult<Vec<Vec<usize>>> {
    if batch_size == 0 {
        return Err(PyValueError::new_err("`batch_size` = 0 must be >= 1"));
    }
    Ok(batches(&parse_runs(&runs)?, batch_size))
}

/// Runs a batch of `sweep_runs` descriptions on `threads` threads (default: every core) with
/// the GIL released, calling `progress()` (with the GIL) as each run finishes; Ctrl-C stops the
/// runs and raises `KeyboardInterrupt`. Returns one dict per run in the order given: the
/// configuration columns (`run`, `suspension`, `speed_kmh`, `speed_m_s`, `seed`, `contact`,
/// `current_a`, the law's gains), the measures (SI units in the names; NaN where a run is too
/// short for one; `None` for a missing column) and `wall_time_s`. A failed run raises `ValueError` naming it.
#[pyfunction]
#[pyo3(signature = (runs, *, threads=None, progress=None))]
pub fn run_sweep<'py>(
    py: Python<'py>,
    runs: Vec<String>,
    threads: Option<&Bound<'py, PyAny>>,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyList>> {
    let runs = parse_runs(&runs)?;
    let threads = thread_count(threads, runs.len())?;
    let callback = Callback::new(progress.as_ref());
    let (rows, stopped) =
        interruptible(py, |stop| execute(&runs, threads, stop, |_| callback.call(())));
    let failed = callback.finish();
    if stopped {
        return Err(interrupted("sweep"));
    }
    failed?;
    let rows = rows.map_err(value_error)?;
    let (header, cells) = table(&rows);
    let list = PyList::empty(py);
    for row in cells {
        let dict = PyDict::new(py);
        for (name, cell) in header.iter().zip(row) {
            match cell {
                Cell::Number(x) => dict.set_item(name, x)?,
                Cell::Integer(n) => dict.set_item(name, n)?,
                Cell::Text(s) => dict.set_item(name, s)?,
                Cell::Flag(b) => dict.set_item(name, b)?,
                Cell::Missing => dict.set_item(name, py.None())?,
            }
        }
        list.append(dict)?;
    }
    Ok(list)
}

/// Tunes a law's gains for ride comfort (`mrtrain tune`, docs/physics.md §12.4): Nelder–Mead
/// over the gains' bounds minimising the `objective`'s floor comfort ratio to passive over
/// `speeds_kmh` (default 300) × `seeds` (default 1–5), the peak damper force/stroke limits and the EN 14363 bogie criterion
/// penalised; then the Pareto sweep, `pareto_points` values per gain over the bounds. Runs with
/// the GIL released (Ctrl-C stops the runs and raises `KeyboardInterrupt`); `progress(stage, n)`
/// is called with `("evaluation", evaluations so far)` and `("pareto", runs in the sweep)` after
/// each sweep run.
///
/// Returns the report as a dict: `law`, `objective`, `actuation`, `bounds` (name, lower,
/// upper), `start_gains`/`start`, `best_gains`/`best` (gains and their assessment: `comfort`,
/// `penalty`, the ratios, `peak_force_n`, `peak_stroke_m`, `bogie_worst_ratio`), `iterations`,
/// `history` (every evaluation: `index`, `x`, `value`, `best`), `assessed`, `swept` (the
/// sweep's `[gains, assessment]` pairs) and `pareto_front_bogie`/`pareto_front_force` (indices
/// into `swept` of the non-dominated points, comfort against the truck lateral ratio / the peak
/// force, by increasing comfort). NaN values are `None`.
#[pyfunction]
#[pyo3(signature = (
    law, *, objective="nmv", actuation="mr", speeds_kmh=None, seeds=None,
    max_force_n=None, max_stroke_m=None, duration_s=30.0, max_iterations=40, pareto_points=5,
    config=None, threads=None, progress=None
))]
#[allow(clippy::too_many_arguments)]
pub fn tune<'py>(
    py: Python<'py>,
    law: &str,
    objective: &str,
    actuation: &str,
    speeds_kmh: Option<Vec<f64>>,
    seeds: Option<Vec<u64>>,
    max_force_n: Option<f64>,
    max_stroke_m: Option<f64>,
    duration_s: f64,
    max_iterations: u64,
    pareto_points: usize,
    config: Option<&Bound<'py, PyAny>>,
    threads: Option<&Bound<'py, PyAny>>,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let name = |argument: &str, e: study::names::NameError| {
        PyValueError::new_err(format!("`{argument}`: {e}"))
    };
    let mut base: SimulationConfig = config_from(config, "config")?;
    crate::convert::require_positive("duration_s", duration_s, "s")?;
    base.duration_s = duration_s;
    base.validate().map_err(value_error)?;
    let speeds_kmh = speeds_kmh.unwrap_or_else(|| vec![300.0]);
    for (i, v) in speeds_kmh.iter().enumerate() {
        crate::convert::require_positive(&format!("speeds_kmh[{i}]"), *v, "km/h")?;
    }
    let study = TuneStudy {
        base,
        law: law.parse::<TunedLaw>().map_err(|e| name("law", e))?,
        objective: objective.parse::<Objective>().map_err(|e| name("objective", e))?,
        actuation: actuation.parse::<Actuation>().map_err(|e| name("actuation", e))?,
        speeds_m_s: speeds_kmh.iter().map(|v| v / 3.6).collect(),
        seeds: seeds.unwrap_or_else(|| (1..=5).collect()),
        max_force_n,
        max_stroke_m,
        search: SearchOptions { max_iterations, ..SearchOptions::default() },
        pareto_points,
        threads: thread_count(threads, usize::MAX)?,
    };
    let callback = Callback::new(progress.as_ref());
    let (report, stopped) = interruptible(py, |stop| {
        study.run_with(stop, |step| match step {
            TuneProgress::Evaluation { count, .. } => callback.call(("evaluation", count)),
            TuneProgress::ParetoRun { total } => callback.call(("pareto", total)),
        })
    });
    let failed = callback.finish();
    if stopped {
        return Err(interrupted("tune"));
    }
    failed?;
    let report = report.map_err(value_error)?;
    let result = to_python(py, &report)?;
    let dict = result.cast::<PyDict>()?;
    dict.set_item("pareto_front_bogie", report.front(TradeOff::BogieAcceleration))?;
    dict.set_item("pareto_front_force", report.front(TradeOff::DamperForce))?;
    Ok(result)
}
