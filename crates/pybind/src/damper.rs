//! The MR damper model (`mr-model`) for Python: parameters, the forward model over arrays, the
//! sinusoid (hysteresis loop) test, the inverse model and the semi-active helpers; any model of
//! the family (`DamperModel`: VEP, Bouc–Wen, Spencer) and its identification from rig records
//! (`fit_damper`, the `identification` crate).
//!
//! Every array function copies its inputs into Rust vectors, validates them (errors name the
//! argument), then runs with the GIL released (`Python::detach`): other Python threads run while a
//! long record is simulated, and no NumPy buffer is read while Python code could write to it.

use crate::convert::{ArrayPair, Samples, common_length, require_positive};
use identification::{FitOptions, Record};
use mr_model::{
    BoucWenParams, DamperInput, DamperModel, DamperState, ModelInput, Saturation, SinusoidTest,
    SinusoidTestError, SpencerParams, StepError, VepParams,
};
use numpy::PyArray1;
use pyo3::exceptions::{PyTypeError, PyUserWarning, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use pyo3::types::PyList;
use std::ffi::CString;
use vehicle::simulation::velocity_amplitude_of_record;

/// Parameters of the current-frequency-amplitude dependent VEP damper model (thesis Table 4.2, SI).
///
/// Every keyword is optional; an omitted one keeps the CRH3 type-C default. Immutable: derive a
/// changed set with `DamperParams(**{**p.to_dict(), "stiffness": 2e6})`. Invalid values raise
/// `ValueError` naming the field (all finite; `stiffness`, `damping_passive`,
/// `yield_force_passive`, `slope`, `current_max` > 0; the other coefficients ≥ 0).
#[pyclass(frozen, eq, module = "mrtrain._native", name = "DamperParams")]
#[derive(Clone, Debug, PartialEq)]
pub struct DamperParams {
    /// The validated parameter set.
    pub inner: VepParams<f64>,
}

impl DamperParams {
    fn validated(inner: VepParams<f64>) -> PyResult<Self> {
        inner.validate().map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok(Self { inner })
    }
}

/// The parameter set of an optional `params` argument (the defaults when `None`).
pub fn params_or_default(params: Option<&Bound<'_, DamperParams>>) -> VepParams<f64> {
    params.map_or_else(VepParams::default, |p| p.get().inner)
}

/// Generates the Python face of `DamperParams` from one list of fields (name: doc with unit), so
/// the constructor, the getters, `to_dict` and `from_dict` cannot drift apart.
macro_rules! damper_params_methods {
    ($($field:ident: $doc:tt),* $(,)?) => {
        /// The Python field names, in declaration order.
        const FIELD_NAMES: &[&str] = &[$(stringify!($field)),*];

        /// Sets field `name` of `params`; `false` for an unknown name.
        fn set_field(params: &mut VepParams<f64>, name: &str, value: f64) -> bool {
            match name {
                $(stringify!($field) => params.$field = value,)*
                _ => return false,
            }
            true
        }

        #[pymethods]
        impl DamperParams {
            /// Builds a parameter set; omitted keywords keep the thesis defaults (SI units).
            #[new]
            #[pyo3(signature = (*, $($field = None),*))]
            #[allow(clippy::too_many_arguments)]
            fn new($($field: Option<f64>),*) -> PyResult<Self> {
                let mut inner = VepParams::default();
                $(if let Some(value) = $field { inner.$field = value; })*
                Self::validated(inner)
            }

            $(
                #[doc = $doc]
                #[getter]
                fn $field(&self) -> f64 {
                    self.inner.$field
                }
            )*

            /// The fields as a `dict[str, float]` (SI units), accepted back by `from_dict`.
            fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
                let dict = PyDict::new(py);
                $(dict.set_item(stringify!($field), self.inner.$field)?;)*
                Ok(dict)
            }

            /// Builds a parameter set from a `dict` of field → number (missing fields keep the
            /// defaults). Unknown keys and invalid values raise `ValueError`, non-numbers
            /// `TypeError`, each naming the field.
            #[staticmethod]
            fn from_dict(values: &Bound<'_, PyDict>) -> PyResult<Self> {
                let mut inner = VepParams::default();
                for (key, value) in values.iter() {
                    let name: String = key.extract().map_err(|_| {
                        PyTypeError::new_err(format!("DamperParams keys must be str, got {key:?}"))
                    })?;
                    let number: f64 = value.extract().map_err(|_| {
                        PyTypeError::new_err(format!(
                            "DamperParams field `{name}` must be a number, got {}",
                            value.get_type().name().map_or_else(|_| "?".into(), |n| n.to_string())
                        ))
                    })?;
                    if !set_field(&mut inner, &name, number) {
                        return Err(PyValueError::new_err(format!(
                            "unknown DamperParams field `{name}`; expected one of {}",
                            FIELD_NAMES.join(", ")
                        )));
                    }
                }
                Self::validated(inner)
            }

            /// Parses a TOML document whose top-level keys are the fields (missing keys keep the
            /// defaults; unknown keys and invalid values raise `ValueError` naming the field).
            #[staticmethod]
            fn from_toml(text: &str) -> PyResult<Self> {
                let inner: VepParams<f64> = toml::from_str(text)
                    .map_err(|e| PyValueError::new_err(format!("invalid damper TOML: {e}")))?;
                Self::validated(inner)
            }

            /// The fields as a TOML document, accepted back by `from_toml`.
            fn to_toml(&self) -> PyResult<String> {
                toml::to_string(&self.inner)
                    .map_err(|e| PyValueError::new_err(format!("cannot write TOML: {e}")))
            }

            fn __repr__(&self) -> String {
                let fields: Vec<String> =
                    vec![$(format!("{}={:?}", stringify!($field), self.inner.$field)),*];
                format!("DamperParams({})", fields.join(", "))
            }
        }
    };
}

damper_params_methods! {
    stiffness: "Pre-yield (Maxwell spring) stiffness `k`, N/m.",
    damping_passive: "Passive-off post-yield viscous damping `c0`, N·s/m.",
    damping_current_linear: "Linear current coefficient of the viscous damping `ci1`, N·s/(m·A).",
    damping_current_quadratic: "Quadratic current coefficient of the viscous damping `ci2`, N·s/(m·A²).",
    damping_amplitude_gain: "Velocity-amplitude factor numerator `cv0`, dimensionless.",
    damping_amplitude_decay: "Velocity-amplitude factor decay `cv1`, s/m.",
    yield_force_passive: "Yield force at 0 A `d0`, N.",
    yield_force_per_current: "Yield force per ampere `d1`, N/A.",
    slope: "Pre-yield hysteresis slope at zero velocity amplitude `α0`, s/m.",
    slope_decay: "Pre-yield slope decay with velocity amplitude `α1`, s/m.",
    force_offset: "Force offset `f0` (accumulator pre-load), N.",
    current_max: "Largest coil current `i_max`, A (the smallest is 0 A).",
}

fn step_error(error: StepError) -> PyErr {
    PyValueError::new_err(error.to_string())
}

/// One MR damper with its own state, stepped sample by sample (the array functions are faster).
///
/// Starts relaxed at `initial_displacement` (m): internal displacement `y` equal to it, force
/// `f0`. Each `step` integrates the model (BDF2) over `dt` and returns the force at its end.
#[pyclass(module = "mrtrain._native", name = "Damper")]
#[derive(Clone, Debug)]
pub struct Damper {
    params: VepParams<f64>,
    state: DamperState<f64>,
}

#[pymethods]
impl Damper {
    #[new]
    #[pyo3(signature = (params=None, initial_displacement=0.0))]
    fn new(params: Option<&Bound<'_, DamperParams>>, initial_displacement: f64) -> PyResult<Self> {
        Samples::Scalar(initial_displacement).require_finite("initial_displacement")?;
        Ok(Self {
            params: params_or_default(params),
            state: DamperState::at_rest(initial_displacement),
        })
    }

    /// Advances the damper over `dt` (s) to displacement `displacement` (m) with coil current
    /// `current` (A, held over the step, clamped to `[0, i_max]`) at velocity amplitude
    /// `velocity_amplitude` (m/s, ≥ 0); returns the force at the end of the step, N.
    fn step(
        &mut self,
        displacement: f64,
        current: f64,
        velocity_amplitude: f64,
        dt: f64,
    ) -> PyResult<f64> {
        require_positive("dt", dt, "s")?;
        Samples::Scalar(displacement).require_finite("displacement")?;
        Samples::Scalar(current).require_finite("current")?;
        Samples::Scalar(velocity_amplitude).require("velocity_amplitude", ">= 0", |v| v >= 0.0)?;
        let input = DamperInput { displacement, current, velocity_amplitude };
        let output =
            mr_model::step(&self.params, &mut self.state, input, dt).map_err(step_error)?;
        Ok(output.force)
    }

    /// Force at displacement `displacement` (m) in the present state, `k (x − y) + f0`, N.
    fn force_at(&self, displacement: f64) -> f64 {
        self.state.force_at(&self.params, displacement)
    }

    /// Internal (evolutionary) displacement `y`, m.
    #[getter]
    fn internal_displacement(&self) -> f64 {
        self.state.internal_displacement
    }

    /// Internal velocity `ẏ` at the end of the last step, m/s.
    #[getter]
    fn internal_velocity(&self) -> f64 {
        self.state.internal_velocity
    }

    /// The parameter set this damper runs on.
    #[getter]
    fn params(&self) -> DamperParams {
        DamperParams { inner: self.params }
    }
}

/// Emits a `UserWarning` if `clamped` (the currents outside `[0, i_max]` were clamped).
fn warn_if_clamped(py: Python<'_>, clamped: bool, name: &str, current_max: f64) -> PyResult<()> {
    if !clamped {
        return Ok(());
    }
    let message = format!("`{name}` outside [0, {current_max}] A was clamped to that range");
    let message = CString::new(message).unwrap_or_default();
    PyErr::warn(py, &py.get_type::<PyUserWarning>(), &message, 1)
}

/// Damper force (N) along a displacement record, as the model's forward response.
///
/// `displacement[n]` (m) is the displacement at `t = n·dt` (`dt` in s); the damper starts relaxed
/// at `displacement[0]` (force `f0` at n = 0) and each later sample is one model step.
/// `current` (A): one number or one value per sample, `current[n]` held over the step ending at
/// sample `n` (clamped to `[0, i_max]` with a `UserWarning`). `velocity_amplitude` (m/s): one
/// number, one value per sample, or `None` to estimate it from the displacement with
/// `estimate_velocity_amplitude` (central differences and thesis eq 4.15). Returns a float64
/// array like `displacement`. Runs with the GIL released.
///
/// `params` may also be a `DamperModel` (e.g. a fitted Bouc–Wen or Spencer model): its velocity
/// input is the central-difference derivative of `displacement`, and sample 0 is its force at
/// rest there (`c ẋ + k0 x + f0` for Bouc–Wen).
#[pyfunction]
#[pyo3(signature = (displacement, dt, current, velocity_amplitude=None, params=None))]
pub fn simulate_damper<'py>(
    py: Python<'py>,
    displacement: &Bound<'py, PyAny>,
    dt: f64,
    current: &Bound<'py, PyAny>,
    velocity_amplitude: Option<&Bound<'py, PyAny>>,
    params: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let model = model_of(params)?;
    let record = Samples::extract_array(displacement, "displacement", 1)?;
    let x = Samples::Array(record);
    x.require_finite("displacement")?;
    require_positive("dt", dt, "s")?;
    let current = Samples::extract(current, "current")?;
    current.require_finite("current")?;
    let vm = match velocity_amplitude {
        Some(value) => {
            let vm = Samples::extract(value, "velocity_amplitude")?;
            vm.require("velocity_amplitude", "finite and >= 0", |v| v.is_finite() && v >= 0.0)?;
            vm
        }
        None => {
            let record = match &x {
                Samples::Array(record) => record.as_slice(),
                Samples::Scalar(value) => core::slice::from_ref(value),
            };
            if record.len() < 3 {
                return Err(PyValueError::new_err(
                    "`displacement` needs at least 3 samples to estimate `velocity_amplitude`; \
                     pass velocity_amplitude explicitly",
                ));
            }
            Samples::Array(velocity_amplitude_of_record(record, dt))
        }
    };
    let n =
        common_length(&[("displacement", &x), ("current", &current), ("velocity_amplitude", &vm)])?;
    let clamped = (0..n).any(|k| !(0.0..=model.current_max()).contains(&current.at(k)));
    let params = match model {
        DamperModel::Vep(params) => params,
        other => {
            if n < 2 {
                return Err(PyValueError::new_err("`displacement` needs at least 2 samples"));
            }
            let force = py
                .detach(|| {
                    let time: Vec<f64> = (0..n).map(|k| k as f64 * dt).collect();
                    let xs: Vec<f64> = (0..n).map(|k| x.at(k)).collect();
                    let velocity = identification::derivative(&time, &xs);
                    let inputs: Vec<ModelInput<f64>> = (0..n)
                        .map(|k| ModelInput {
                            displacement: xs[k],
                            velocity: velocity[k],
                            velocity_amplitude: vm.at(k),
                            current: current.at(k),
                        })
                        .collect();
                    let mut force = Vec::with_capacity(n);
                    identification::simulate_into(&other, &time, &inputs, dt, &mut force)?;
                    Ok(force)
                })
                .map_err(step_error)?;
            warn_if_clamped(py, clamped, "current", other.current_max())?;
            return Ok(PyArray1::from_vec(py, force));
        }
    };
    let force = py
        .detach(|| {
            let mut state = DamperState::at_rest(x.at(0));
            let mut force = Vec::with_capacity(n);
            force.push(state.force_at(&params, x.at(0)));
            for k in 1..n {
                let input = DamperInput {
                    displacement: x.at(k),
                    current: current.at(k),
                    velocity_amplitude: vm.at(k),
                };
                force.push(mr_model::step(&params, &mut state, input, dt)?.force);
            }
            Ok(force)
        })
        .map_err(step_error)?;
    warn_if_clamped(py, clamped, "current", params.current_max)?;
    Ok(PyArray1::from_vec(py, force))
}

/// Velocity amplitude `vm` (m/s) of a displacement record (m) sampled every `dt` (s).
///
/// Second-order finite differences for `ẋ` and `ẍ` (central inside, one-sided `ẋ` and the
/// neighbouring `ẍ` at the two ends) into thesis eq 4.15, `vm = sqrt(max(ẋ² − ẍ x, 0))`. Looks
/// one sample ahead (offline use). For `x = A sin ωt` the result is `Aω` to `O((ω dt)²)`.
/// Needs at least 3 samples.
#[pyfunction]
#[pyo3(signature = (displacement, dt))]
pub fn estimate_velocity_amplitude<'py>(
    py: Python<'py>,
    displacement: &Bound<'py, PyAny>,
    dt: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let x = Samples::extract_array(displacement, "displacement", 3)?;
    Samples::Array(x.clone()).require_finite("displacement")?;
    require_positive("dt", dt, "s")?;
    let vm = py.detach(|| velocity_amplitude_of_record(&x, dt));
    Ok(PyArray1::from_vec(py, vm))
}

/// The last cycle of a sinusoidal displacement test and its summary.
///
/// Arrays (float64, one value per sample of the last cycle, its start included so the loop
/// closes): `t` time since the start of the test (s), `x` displacement (m), `v` velocity (m/s),
/// `force` damper force (N). Summary: `force_max`, `force_min` (N) and `dissipated_energy`
/// `∮ f dx` over the cycle (J, trapezoidal rule).
#[pyclass(frozen, module = "mrtrain._native", name = "HysteresisLoop")]
pub struct HysteresisLoop {
    /// Time since the start of the test, s.
    #[pyo3(get)]
    t: Py<PyArray1<f64>>,
    /// Displacement `x = A sin 2πft`, m.
    #[pyo3(get)]
    x: Py<PyArray1<f64>>,
    /// Velocity `ẋ = 2πfA cos 2πft`, m/s.
    #[pyo3(get)]
    v: Py<PyArray1<f64>>,
    /// Damper force, N.
    #[pyo3(get)]
    force: Py<PyArray1<f64>>,
    /// Largest force in the cycle, N.
    #[pyo3(get)]
    force_max: f64,
    /// Smallest force in the cycle, N.
    #[pyo3(get)]
    force_min: f64,
    /// Energy dissipated in the cycle, J (positive for a damper).
    #[pyo3(get)]
    dissipated_energy: f64,
}

#[pymethods]
impl HysteresisLoop {
    fn __repr__(&self) -> String {
        format!(
            "HysteresisLoop(force_max={:.3} N, force_min={:.3} N, dissipated_energy={:.6} J)",
            self.force_max, self.force_min, self.dissipated_energy
        )
    }
}

/// Most samples a hysteresis test may step through (keeps memory and run time bounded).
const MAX_TEST_SAMPLES: f64 = 1.0e9;

/// Sinusoidal displacement test `x = A sin 2πft` from rest at constant current, as on the damper
/// rig (and `mrtrain damper loop`): `frequency` (Hz), `amplitude` (m), `current` (A, clamped to
/// `[0, i_max]` with a `UserWarning`), `cycles` simulated (the last is returned), step `dt` (s,
/// at least 4 samples per cycle); `vm = A·2πf`. `params`: `DamperParams` or any `DamperModel`
/// (velocity input `2πfA cos 2πft`). Returns a `HysteresisLoop`. GIL released.
#[pyfunction]
#[pyo3(signature = (frequency, amplitude, current, cycles=5, dt=1e-4, params=None))]
pub fn hysteresis_loop<'py>(
    py: Python<'py>,
    frequency: f64,
    amplitude: f64,
    current: f64,
    cycles: i64,
    dt: f64,
    params: Option<&Bound<'py, PyAny>>,
) -> PyResult<HysteresisLoop> {
    let model = model_of(params)?;
    require_positive("frequency", frequency, "Hz")?;
    require_positive("amplitude", amplitude, "m")?;
    Samples::Scalar(current).require_finite("current")?;
    require_positive("dt", dt, "s")?;
    if cycles < 1 {
        return Err(PyValueError::new_err(format!("`cycles` = {cycles} must be >= 1")));
    }
    let samples = cycles as f64 / (frequency * dt);
    if samples > MAX_TEST_SAMPLES {
        return Err(PyValueError::new_err(format!(
            "`cycles`/(`frequency`·`dt`) = {samples:.3e} samples exceeds {MAX_TEST_SAMPLES:.0e}; \
             use a larger dt or fewer cycles"
        )));
    }
    let test = SinusoidTest {
        frequency,
        amplitude,
        current,
        cycles: u32::try_from(cycles).unwrap_or(u32::MAX),
        dt,
    };
    test.validate().map_err(|error| match error {
        SinusoidTestError::Invalid("dt") => PyValueError::new_err(format!(
            "`dt` = {dt} s gives fewer than 4 samples per cycle at {frequency} Hz"
        )),
        other => PyValueError::new_err(other.to_string()),
    })?;
    let (columns, summary) = py
        .detach(|| {
            let mut columns: [Vec<f64>; 4] = Default::default();
            let summary = test.run_model(&model, |s| {
                for (column, value) in
                    columns.iter_mut().zip([s.time, s.displacement, s.velocity, s.force])
                {
                    column.push(value);
                }
            })?;
            Ok((columns, summary))
        })
        .map_err(|e: SinusoidTestError| PyValueError::new_err(e.to_string()))?;
    let current_max = model.current_max();
    warn_if_clamped(py, !(0.0..=current_max).contains(&current), "current", current_max)?;
    let [t, x, v, force] = columns.map(|c| PyArray1::from_vec(py, c).unbind());
    Ok(HysteresisLoop {
        t,
        x,
        v,
        force,
        force_max: summary.force_max,
        force_min: summary.force_min,
        dissipated_energy: summary.dissipated_energy,
    })
}

/// `saturation` code: the force is achievable and realised exactly.
pub const SATURATION_NONE: u8 = 0;
/// `saturation` code: the force lies beyond the passive-off force; 0 A.
pub const SATURATION_AT_ZERO_CURRENT: u8 = 1;
/// `saturation` code: the force lies beyond `F(i_max)`; `i_max`.
pub const SATURATION_AT_MAX_CURRENT: u8 = 2;
/// `saturation` code: `ẏ = 0`, the current has no influence on the force; 0 A.
pub const SATURATION_NO_AUTHORITY: u8 = 3;

/// The Python `Saturation` code of the model's saturation.
pub fn saturation_code(saturation: Saturation) -> u8 {
    match saturation {
        Saturation::None => SATURATION_NONE,
        Saturation::AtZeroCurrent => SATURATION_AT_ZERO_CURRENT,
        Saturation::AtMaxCurrent => SATURATION_AT_MAX_CURRENT,
        // Inputs are checked finite before the call, so NonFinite cannot occur; it maps to the
        // passive-off code like the model's 0 A answer.
        Saturation::NoAuthority | Saturation::NonFinite(_) => SATURATION_NO_AUTHORITY,
    }
}

/// Reads broadcastable real arguments, checks them finite (and `>= 0` where flagged) and returns
/// them with their common length.
fn broadcast_inputs<const N: usize>(
    arguments: [(&str, &Bound<'_, PyAny>, bool); N],
) -> PyResult<([Samples; N], usize)> {
    let mut samples: [Samples; N] = core::array::from_fn(|_| Samples::Scalar(0.0));
    for (slot, (name, value, non_negative)) in samples.iter_mut().zip(arguments) {
        let s = Samples::extract(value, name)?;
        if non_negative {
            s.require(name, "finite and >= 0", |v| v.is_finite() && v >= 0.0)?;
        } else {
            s.require_finite(name)?;
        }
        *slot = s;
    }
    let names: [&str; N] = arguments.map(|a| a.0);
    let pairs: Vec<(&str, &Samples)> = names.iter().copied().zip(samples.iter()).collect();
    let n = common_length(&pairs)?;
    Ok((samples, n))
}

/// Coil current (A) for desired forces (N), vectorised: the quadratic inverse of the model
/// (thesis eqs 4.16–4.20 as fixed in docs/physics.md §2) at internal velocity `ẏ` (m/s) and velocity
/// amplitude `vm` (m/s, ≥ 0). Each argument is a number or a 1-d array (equal lengths; numbers
/// broadcast; all numbers give length 1). Returns `(current, saturation)`: float64 currents in
/// `[0, i_max]` and uint8 codes (`Saturation` in Python: 0 none, 1 at zero current, 2 at max
/// current, 3 no authority). GIL released.
#[pyfunction]
#[pyo3(signature = (desired_force, internal_velocity, velocity_amplitude, params=None))]
pub fn inverse_current<'py>(
    py: Python<'py>,
    desired_force: &Bound<'py, PyAny>,
    internal_velocity: &Bound<'py, PyAny>,
    velocity_amplitude: &Bound<'py, PyAny>,
    params: Option<&Bound<'py, DamperParams>>,
) -> PyResult<ArrayPair<'py, f64, u8>> {
    let params = params_or_default(params);
    let ([force, ydot, vm], n) = broadcast_inputs([
        ("desired_force", desired_force, false),
        ("internal_velocity", internal_velocity, false),
        ("velocity_amplitude", velocity_amplitude, true),
    ])?;
    let (current, saturation): (Vec<f64>, Vec<u8>) = py.detach(|| {
        (0..n)
            .map(|k| {
                let c = mr_model::current_for_force(&params, ydot.at(k), vm.at(k), force.at(k));
                (c.current, saturation_code(c.saturation))
            })
            .unzip()
    });
    Ok((PyArray1::from_vec(py, current), PyArray1::from_vec(py, saturation)))
}

/// Passive-off (0 A) force `c0 ẏ + d0 tanh(α ẏ) + f0` (N) at internal velocity `ẏ` (m/s) and
/// velocity amplitude `vm` (m/s, ≥ 0); numbers or equal-length 1-d arrays.
#[pyfunction]
#[pyo3(signature = (internal_velocity, velocity_amplitude, params=None))]
pub fn passive_off_force<'py>(
    py: Python<'py>,
    internal_velocity: &Bound<'py, PyAny>,
    velocity_amplitude: &Bound<'py, PyAny>,
    params: Option<&Bound<'py, DamperParams>>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let params = params_or_default(params);
    let ([ydot, vm], n) = broadcast_inputs([
        ("internal_velocity", internal_velocity, false),
        ("velocity_amplitude", velocity_amplitude, true),
    ])?;
    let force: Vec<f64> =
        (0..n).map(|k| mr_model::passive_off_force(&params, ydot.at(k), vm.at(k))).collect();
    Ok(PyArray1::from_vec(py, force))
}

/// Whether forces `force` (N) are dissipative for relative velocities `relative_velocity` (m/s):
/// `f · v > 0` (thesis eqs 5.12, 5.27). Numbers or equal-length 1-d arrays; returns a bool array.
#[pyfunction]
#[pyo3(signature = (force, relative_velocity))]
pub fn is_dissipative<'py>(
    py: Python<'py>,
    force: &Bound<'py, PyAny>,
    relative_velocity: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray1<bool>>> {
    let ([f, v], n) = broadcast_inputs([
        ("force", force, false),
        ("relative_velocity", relative_velocity, false),
    ])?;
    let result: Vec<bool> = (0..n).map(|k| mr_model::is_dissipative(f.at(k), v.at(k))).collect();
    Ok(PyArray1::from_vec(py, result))
}

/// Velocity amplitude `vm = sqrt(max(ẋ² − ẍ x, 0))` (m/s, thesis eq 4.15) from displacement `x`
/// (m), velocity `ẋ` (m/s) and acceleration `ẍ` (m/s²); numbers or equal-length 1-d arrays.
#[pyfunction]
#[pyo3(signature = (displacement, velocity, acceleration))]
pub fn velocity_amplitude<'py>(
    py: Python<'py>,
    displacement: &Bound<'py, PyAny>,
    velocity: &Bound<'py, PyAny>,
    acceleration: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let ([x, v, a], n) = broadcast_inputs([
        ("displacement", displacement, false),
        ("velocity", velocity, false),
        ("acceleration", acceleration, false),
    ])?;
    let vm: Vec<f64> =
        (0..n).map(|k| mr_model::velocity_amplitude(x.at(k), v.at(k), a.at(k))).collect();
    Ok(PyArray1::from_vec(py, vm))
}

/// Internal state from the self-sensing signals: `y = x − (f − f0)/k` (m) and `ẏ = ẋ − ḟ/k`
/// (m/s) from displacement `x` (m), velocity `ẋ` (m/s), force `f` (N) and force rate `ḟ` (N/s);
/// numbers or equal-length 1-d arrays. Returns `(internal_displacement, internal_velocity)`.
#[pyfunction]
#[pyo3(signature = (displacement, velocity, force, force_rate, params=None))]
pub fn internal_state_from_force<'py>(
    py: Python<'py>,
    displacement: &Bound<'py, PyAny>,
    velocity: &Bound<'py, PyAny>,
    force: &Bound<'py, PyAny>,
    force_rate: &Bound<'py, PyAny>,
    params: Option<&Bound<'py, DamperParams>>,
) -> PyResult<ArrayPair<'py, f64, f64>> {
    let params = params_or_default(params);
    let ([x, v, f, fdot], n) = broadcast_inputs([
        ("displacement", displacement, false),
        ("velocity", velocity, false),
        ("force", force, false),
        ("force_rate", force_rate, false),
    ])?;
    let (y, ydot): (Vec<f64>, Vec<f64>) = (0..n)
        .map(|k| {
            let s =
                mr_model::internal_state_from_force(&params, x.at(k), v.at(k), f.at(k), fdot.at(k));
            (s.internal_displacement, s.internal_velocity)
        })
        .unzip();
    Ok((PyArray1::from_vec(py, y), PyArray1::from_vec(py, ydot)))
}

/// A damper model of any kind: the thesis's VEP, the simple Bouc–Wen or Spencer's, with its
/// parameters (SI). Read one with `DamperModel.from_toml(text)` (a `damper fit` TOML, a config's
/// `[damper]` table, `[bouc_wen]`/`[spencer]`), or take a kind's defaults with
/// `DamperModel.default("bouc_wen")`. Accepted as `params` by `simulate_damper` and
/// `hysteresis_loop`. Immutable.
#[pyclass(frozen, eq, module = "mrtrain._native", name = "DamperModel")]
#[derive(Clone, Debug, PartialEq)]
pub struct DamperModelPy {
    /// The validated model.
    pub inner: DamperModel<f64>,
}

#[pymethods]
impl DamperModelPy {
    /// Reads a parameter file's text; `ValueError` naming the field when invalid.
    #[staticmethod]
    fn from_toml(text: &str) -> PyResult<Self> {
        let inner = identification::from_toml(text).map_err(PyValueError::new_err)?;
        inner.validate().map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok(Self { inner })
    }

    /// The defaults of a kind: `"vep"` (Table 4.2), `"bouc_wen"`, `"spencer"` (Spencer et al. 1997).
    #[staticmethod]
    fn default(kind: &str) -> PyResult<Self> {
        Ok(Self { inner: template(kind)? })
    }

    /// The parameter file text (`[damper]` for the VEP, `[bouc_wen]` / `[spencer]` otherwise).
    fn to_toml(&self) -> String {
        identification::to_toml(&self.inner, "")
    }

    /// `"vep"`, `"bouc_wen"` or `"spencer"`.
    #[getter]
    fn kind(&self) -> &'static str {
        self.inner.name()
    }

    /// The VEP parameters as `DamperParams` (what the controller uses), `None` for other kinds.
    fn vep_params(&self) -> Option<DamperParams> {
        match self.inner {
            DamperModel::Vep(inner) => Some(DamperParams { inner }),
            _ => None,
        }
    }

    /// `{name: value}` of every parameter (dotted names for current laws, as `fix` takes them).
    fn parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let dict = PyDict::new(py);
        for (name, value) in identification::parameter_values(&self.inner) {
            dict.set_item(name, value)?;
        }
        Ok(dict)
    }

    fn __repr__(&self) -> String {
        format!("DamperModel(kind={:?})", self.inner.name())
    }
}

/// The model kind's defaults by name.
fn template(kind: &str) -> PyResult<DamperModel<f64>> {
    match kind {
        "vep" => Ok(DamperModel::Vep(VepParams::default())),
        "bouc_wen" | "bouc-wen" => Ok(DamperModel::BoucWen(BoucWenParams::default())),
        "spencer" => Ok(DamperModel::Spencer(SpencerParams::default())),
        other => Err(PyValueError::new_err(format!(
            "`model` = {other:?} must be \"vep\", \"bouc_wen\" or \"spencer\""
        ))),
    }
}

/// The model of a `params` argument: `None` (Table 4.2), `DamperParams` or `DamperModel`.
fn model_of(params: Option<&Bound<'_, PyAny>>) -> PyResult<DamperModel<f64>> {
    let Some(params) = params else {
        return Ok(DamperModel::Vep(VepParams::default()));
    };
    if let Ok(p) = params.cast::<DamperParams>() {
        return Ok(DamperModel::Vep(p.get().inner));
    }
    if let Ok(m) = params.cast::<DamperModelPy>() {
        return Ok(m.get().inner);
    }
    Err(PyTypeError::new_err(format!(
        "`params` must be DamperParams or DamperModel, got {}",
        params.get_type().name()?
    )))
}

/// The result of `fit_damper`.
///
/// `model`: the fitted `DamperModel`; `params`: its `DamperParams` for a VEP fit (else `None`);
/// `report`: a dict (parameters with standard errors, per-test NRMSE, peak-force and energy
/// errors, the current-law comparison; the `--json` of `mrtrain damper fit`); `toml`: the
/// parameter file; `tests`: one dict per test with arrays `time`, `displacement`, `velocity`,
/// `force` (measured) and `fitted_force`, and its `name` and `current`.
#[pyclass(frozen, module = "mrtrain._native", name = "DamperFit")]
pub struct DamperFit {
    /// The fitted model.
    #[pyo3(get)]
    model: DamperModelPy,
    /// The fitted VEP parameters, `None` for the other kinds.
    #[pyo3(get)]
    params: Option<DamperParams>,
    /// The fit report.
    #[pyo3(get)]
    report: Py<PyAny>,
    /// The parameter TOML.
    #[pyo3(get)]
    toml: String,
    /// Measured and fitted signals per test.
    #[pyo3(get)]
    tests: Py<PyList>,
}

#[pymethods]
impl DamperFit {
    fn __repr__(&self) -> String {
        format!("DamperFit(model={:?})", self.model.inner.name())
    }
}

/// A test dict's array (or, for `current`, number) `key`, as `tests[index]["key"]` in errors.
fn test_field(
    test: &Bound<'_, PyDict>,
    index: usize,
    key: &str,
    length: Option<usize>,
) -> PyResult<Option<Vec<f64>>> {
    let name = format!("tests[{index}][{key:?}]");
    let Some(value) = test.get_item(key)? else {
        return Ok(None);
    };
    let values = match (Samples::extract(&value, &name)?, length) {
        (Samples::Array(values), _) => values,
        (Samples::Scalar(v), Some(n)) if key == "current" => vec![v; n],
        (Samples::Scalar(_), _) => {
            return Err(PyValueError::new_err(format!("`{name}` must be a 1-d array")));
        }
    };
    Ok(Some(values))
}

/// Fits a damper model to rig tests jointly (bounded Levenberg–Marquardt, the forward model's own
/// step as the residual; see `mrtrain damper fit`).
///
/// Tests come as `tests`, a list of dicts with arrays `time` (s), `displacement` (m), `force` (N),
/// `current` (A, array or one number) and optionally `velocity` (m/s; else the zero-phase central
/// difference of the displacement) and `name`; and/or `csv`, a list of CSV paths (headers with
/// unit suffixes, see the CLI; `columns`, `voltage_gain` (A/V), `current` (A) and `smoothing`
/// as there). `model`: `"vep"`, `"bouc_wen"` or `"spencer"`; `fix`: `{name: value}` held;
/// `max_step` (s): record intervals above it are substepped; `current_law` (Bouc–Wen, Spencer):
/// `"polynomial"`, `"saturating"`, or `"both"` (fit each, keep the lower AIC; the report's
/// `law_comparison` lists both). Returns a `DamperFit`.
/// GIL released during the fit.
#[pyfunction]
#[pyo3(signature = (tests=None, csv=None, model="vep", fix=None, max_step=1e-3, current_law="both", columns=None, voltage_gain=None, current=None, smoothing=0))]
#[allow(clippy::too_many_arguments)]
pub fn fit_damper(
    py: Python<'_>,
    tests: Option<&Bound<'_, PyList>>,
    csv: Option<Vec<String>>,
    model: &str,
    fix: Option<std::collections::BTreeMap<String, f64>>,
    max_step: f64,
    current_law: &str,
    columns: Option<Vec<String>>,
    voltage_gain: Option<f64>,
    current: Option<f64>,
    smoothing: usize,
) -> PyResult<DamperFit> {
    let template = template(model)?;
    let template = match (current_law, template) {
        ("both" | "polynomial", t) => t,
        ("saturating", DamperModel::Vep(_)) => {
            return Err(PyValueError::new_err(
                "`current_law` = \"saturating\": the VEP keeps the thesis's polynomial (its inverse needs it)",
            ));
        }
        ("saturating", t) => identification::with_current_law(&t, "saturating").unwrap_or(t),
        (other, _) => {
            return Err(PyValueError::new_err(format!(
                "`current_law` = {other:?} must be \"polynomial\", \"saturating\" or \"both\""
            )));
        }
    };
    require_positive("max_step", max_step, "s")?;
    let mut records = Vec::new();
    for (index, item) in tests.into_iter().flatten().enumerate() {
        let test = item
            .cast::<PyDict>()
            .map_err(|_| PyTypeError::new_err(format!("`tests[{index}]` must be a dict")))?;
        let required = |key: &str, length: Option<usize>| {
            test_field(test, index, key, length)?
                .ok_or_else(|| PyValueError::new_err(format!("`tests[{index}]` lacks {key:?}")))
        };
        let time = required("time", None)?;
        let n = time.len();
        let name = match test.get_item("name")? {
            Some(name) => name.extract::<String>()?,
            None => format!("test {index}"),
        };
        let record = Record::new(
            name,
            time,
            required("displacement", None)?,
            required("force", None)?,
            required("current", Some(n))?,
            test_field(test, index, "velocity", None)?,
            smoothing,
        )
        .map_err(|e| PyValueError::new_err(format!("`tests[{index}]`: {e}")))?;
        records.push(record);
    }
    let column_specs = columns
        .unwrap_or_default()
        .iter()
        .map(|c| identification::ColumnSpec::parse(c).map_err(PyValueError::new_err))
        .collect::<PyResult<Vec<_>>>()?;
    let csv_options =
        identification::CsvOptions { columns: column_specs, voltage_gain, current, smoothing };
    for path in csv.unwrap_or_default() {
        let loaded = identification::load_csv(std::path::Path::new(&path), &csv_options)
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        records.extend(loaded);
    }
    let options = FitOptions {
        fixed: fix.unwrap_or_default().into_iter().collect(),
        max_step,
        compare_laws: current_law == "both",
        ..FitOptions::default()
    };
    let fit = py
        .detach(|| identification::fit(&template, &records, &options))
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    let fitted = py
        .detach(|| identification::check_forces(&fit.model, &records, max_step))
        .map_err(step_error)?;
    let json =
        serde_json::to_string(&fit.report).map_err(|e| PyValueError::new_err(e.to_string()))?;
    let report = py.import("json")?.call_method1("loads", (json,))?.unbind();
    let list = PyList::empty(py);
    for (record, force) in records.iter().zip(fitted) {
        let dict = PyDict::new(py);
        dict.set_item("name", &record.name)?;
        dict.set_item("current", record.mean_current())?;
        for (key, values) in [
            ("time", &record.time),
            ("displacement", &record.displacement),
            ("velocity", &record.velocity),
            ("force", &record.force),
        ] {
            dict.set_item(key, PyArray1::from_slice(py, values))?;
        }
        dict.set_item("fitted_force", PyArray1::from_vec(py, force))?;
        list.append(dict)?;
    }
    let params = match fit.model {
        DamperModel::Vep(inner) => Some(DamperParams { inner }),
        _ => None,
    };
    let comment =
        format!("mrtrain.fit_damper: {} model, NRMSE {:.4}", fit.report.model, fit.report.nrmse);
    Ok(DamperFit {
        toml: identification::to_toml(&fit.model, &comment),
        model: DamperModelPy { inner: fit.model },
        params,
        report,
        tests: list.unbind(),
    })
}
