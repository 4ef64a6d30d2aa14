//! The quarter car of thesis §5.2 for Python: `simulate_quarter_car` and its
//! `QuarterCarResult` (the time series as NumPy arrays, steady-state maxima).

use crate::arguments::{Presets, simulation_error, suspension_from};
use crate::convert::{config_from, to_python};
use numpy::PyArray1;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use vehicle::simulation::{QuarterCarSimulation, Suspension};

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
/// `duration_s` (10), `dt_s` (1e-3), `control_period_s` (1e-3), `steady_window_s` (2),
/// `sensor_noise`, `sensor_bias` (none));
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
