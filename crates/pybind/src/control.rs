//! The semi-active controller (`controller`) for Python: every control law with its gains, one
//! damper's controller ticked sample by sample or run over NumPy arrays, open loop (measured
//! signals given) or closed around the VEP damper model (`run_damper`).
//!
//! Sign convention (docs/physics.md §3): the damper force is positive when it resists a positive relative
//! velocity `v = ẋ_s − ẋ_u` (body minus bogie). SI units: m, m/s, m/s², N, A, s.

use std::sync::{Mutex, MutexGuard};

use crate::convert::{Samples, common_length, require_positive};
use crate::damper::{DamperParams, params_or_default, saturation_code};
use controller::{
    ControllerConfig, DamperCommand, DamperMode, DamperSignals, Frame, GroundhookGains, LawConfig,
    NsfGains, NsvGains, OnOffGains, PassiveOnGains, SkyhookGains, ViscousGains,
};
use mr_model::VepParams;
use numpy::PyArray1;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use vehicle::simulation::{
    DamperController, DamperCurrent, RigSignals, SensorBias, SensorNoise, SimulationError,
    run_damper_rig, velocity_amplitude_of_record,
};

/// `mode` code: normal control, internal state from the force sensor.
pub const MODE_FORCE_FEEDBACK: u8 = 0;
/// `mode` code: normal control, internal state from the observer (no force sensor configured).
pub const MODE_OBSERVER: u8 = 1;
/// `mode` code: the force signal is faulted; the observer took over.
pub const MODE_OBSERVER_TAKEOVER: u8 = 2;
/// `mode` code: a needed signal (or `dt`) is faulted; the safe current is applied.
pub const MODE_SAFE_CURRENT: u8 = 3;

fn mode_code(mode: DamperMode) -> u8 {
    match mode {
        DamperMode::ForceFeedback => MODE_FORCE_FEEDBACK,
        DamperMode::Observer => MODE_OBSERVER,
        DamperMode::ObserverTakeover => MODE_OBSERVER_TAKEOVER,
        DamperMode::SafeCurrent => MODE_SAFE_CURRENT,
    }
}

/// The law's name as in TOML configs (`law = "…"` / `[law.…]`).
fn law_name(law: &LawConfig<f64>) -> &'static str {
    match law {
        LawConfig::PassiveOff => "passive_off",
        LawConfig::PassiveOn(_) => "passive_on",
        LawConfig::Viscous(_) => "viscous",
        LawConfig::Skyhook(_) => "skyhook",
        LawConfig::OnOffSkyhook(_) => "on_off_skyhook",
        LawConfig::Groundhook(_) => "groundhook",
        LawConfig::Hybrid(_) => "hybrid",
        LawConfig::ModalSkyhook(_) => "modal_skyhook",
        LawConfig::Nsv(_) => "nsv",
        LawConfig::Nsf(_) => "nsf",
        LawConfig::Add(_) => "add",
        LawConfig::Lqg(_) => "lqg",
    }
}

/// The law's gains as (name, value) pairs, SI units.
fn law_gains(law: &LawConfig<f64>) -> Vec<(&'static str, f64)> {
    match *law {
        LawConfig::PassiveOff => vec![],
        LawConfig::PassiveOn(g) => vec![("current", g.current)],
        LawConfig::Viscous(g) => vec![("damping", g.damping)],
        LawConfig::Skyhook(g) => vec![("damping", g.damping)],
        LawConfig::Groundhook(g) => vec![("damping", g.damping)],
        LawConfig::Hybrid(g) => vec![
            ("skyhook_damping", g.skyhook_damping),
            ("groundhook_damping", g.groundhook_damping),
            ("alpha", g.alpha),
        ],
        LawConfig::ModalSkyhook(g) => vec![
            ("lateral_damping", g.lateral_damping),
            ("yaw_damping", g.yaw_damping),
            ("corner_hz", g.corner_hz),
        ],
        LawConfig::OnOffSkyhook(g) | LawConfig::Add(g) => vec![("on_current", g.on_current)],
        LawConfig::Nsv(g) => vec![("stiffness", g.stiffness), ("damping", g.damping)],
        LawConfig::Nsf(g) => vec![("stiffness", g.stiffness), ("friction", g.friction)],
        // The design's matrices are not gains to list (a one-damper controller cannot run it).
        LawConfig::Lqg(g) => vec![("dt", g.dt)],
    }
}

/// Replaces `slot` by `value` when given (a keyword left at `None` keeps the law's default).
fn set(slot: &mut f64, value: Option<f64>) {
    if let Some(value) = value {
        *slot = value;
    }
}

/// The command for one damper in one tick (see `Controller.tick`).
#[pyclass(frozen, module = "mrtrain._native", name = "Command")]
pub struct Command {
    /// Coil current to apply, A, within `[0, i_max]`.
    #[pyo3(get)]
    current: f64,
    /// Current the force tracking asked for, before the current dynamics, A.
    #[pyo3(get)]
    requested_current: f64,
    /// The law's desired force, N (unclipped for force laws; NaN in the safe state).
    #[pyo3(get)]
    desired_force: f64,
    /// The model's estimate of the force at `current`, N (NaN when the state is unknown).
    #[pyo3(get)]
    achieved_force: f64,
    /// Whether a non-dissipative request was clipped to passive-off (0 A).
    #[pyo3(get)]
    clipped: bool,
    /// `Saturation` code of the inverse model.
    #[pyo3(get)]
    saturation: u8,
    /// `DamperMode` code: how the damper was controlled.
    #[pyo3(get)]
    mode: u8,
    /// Whether any sensor or step fault was flagged this tick.
    #[pyo3(get)]
    faulted: bool,
    /// Relative velocity estimated from the displacement, m/s.
    #[pyo3(get)]
    relative_velocity: f64,
    /// Velocity amplitude used by the model, m/s.
    #[pyo3(get)]
    velocity_amplitude: f64,
    /// Internal velocity used by the inverse, m/s.
    #[pyo3(get)]
    internal_velocity: f64,
}

impl From<&DamperCommand<f64>> for Command {
    fn from(c: &DamperCommand<f64>) -> Self {
        Self {
            current: c.current,
            requested_current: c.requested_current,
            desired_force: c.desired_force,
            achieved_force: c.achieved_force,
            clipped: c.clipped,
            saturation: saturation_code(c.saturation),
            mode: mode_code(c.mode),
            faulted: c.faults.any(),
            relative_velocity: c.estimate.relative_velocity,
            velocity_amplitude: c.estimate.velocity_amplitude,
            internal_velocity: c.estimate.internal_velocity,
        }
    }
}

/// Per-tick columns of a run, filled in Rust and handed to Python as arrays.
#[derive(Default)]
struct Columns {
    current: Vec<f64>,
    requested_current: Vec<f64>,
    desired_force: Vec<f64>,
    achieved_force: Vec<f64>,
    clipped: Vec<bool>,
    saturation: Vec<u8>,
    mode: Vec<u8>,
    faulted: Vec<bool>,
    relative_velocity: Vec<f64>,
    velocity_amplitude: Vec<f64>,
    internal_velocity: Vec<f64>,
    force: Vec<f64>,
}

impl Columns {
    fn push(&mut self, c: &DamperCommand<f64>, force: f64) {
        self.current.push(c.current);
        self.requested_current.push(c.requested_current);
        self.desired_force.push(c.desired_force);
        self.achieved_force.push(c.achieved_force);
        self.clipped.push(c.clipped);
        self.saturation.push(saturation_code(c.saturation));
        self.mode.push(mode_code(c.mode));
        self.faulted.push(c.faults.any());
        self.relative_velocity.push(c.estimate.relative_velocity);
        self.velocity_amplitude.push(c.estimate.velocity_amplitude);
        self.internal_velocity.push(c.estimate.internal_velocity);
        self.force.push(force);
    }

    fn into_run(self, py: Python<'_>) -> ControllerRun {
        let f = |v: Vec<f64>| PyArray1::from_vec(py, v).unbind();
        let b = |v: Vec<bool>| PyArray1::from_vec(py, v).unbind();
        let u = |v: Vec<u8>| PyArray1::from_vec(py, v).unbind();
        ControllerRun {
            current: f(self.current),
            requested_current: f(self.requested_current),
            desired_force: f(self.desired_force),
            achieved_force: f(self.achieved_force),
            clipped: b(self.clipped),
            saturation: u(self.saturation),
            mode: u(self.mode),
            faulted: b(self.faulted),
            relative_velocity: f(self.relative_velocity),
            velocity_amplitude: f(self.velocity_amplitude),
            internal_velocity: f(self.internal_velocity),
            force: f(self.force),
        }
    }
}

/// The commands of a run, one array element per tick (the fields of `Command`), plus `force`:
/// the damper force fed back to the controller each tick, N (NaN where none was given).
#[pyclass(frozen, module = "mrtrain._native", name = "ControllerRun")]
pub struct ControllerRun {
    /// Coil current applied, A.
    #[pyo3(get)]
    current: Py<PyArray1<f64>>,
    /// Current the force tracking asked for, A.
    #[pyo3(get)]
    requested_current: Py<PyArray1<f64>>,
    /// The law's desired force, N.
    #[pyo3(get)]
    desired_force: Py<PyArray1<f64>>,
    /// The model's estimate of the force at `current`, N.
    #[pyo3(get)]
    achieved_force: Py<PyArray1<f64>>,
    /// Whether the request was clipped to passive-off.
    #[pyo3(get)]
    clipped: Py<PyArray1<bool>>,
    /// `Saturation` codes.
    #[pyo3(get)]
    saturation: Py<PyArray1<u8>>,
    /// `DamperMode` codes.
    #[pyo3(get)]
    mode: Py<PyArray1<u8>>,
    /// Whether any fault was flagged.
    #[pyo3(get)]
    faulted: Py<PyArray1<bool>>,
    /// Estimated relative velocity, m/s.
    #[pyo3(get)]
    relative_velocity: Py<PyArray1<f64>>,
    /// Velocity amplitude used by the model, m/s.
    #[pyo3(get)]
    velocity_amplitude: Py<PyArray1<f64>>,
    /// Internal velocity used by the inverse, m/s.
    #[pyo3(get)]
    internal_velocity: Py<PyArray1<f64>>,
    /// Damper force fed back each tick, N.
    #[pyo3(get)]
    force: Py<PyArray1<f64>>,
}

/// An optional per-tick signal: absent (`None`) every tick, one number, or one value per tick.
/// NaN or ±inf samples are passed to the controller as faulty samples.
fn optional_signal(value: Option<&Bound<'_, PyAny>>, name: &str) -> PyResult<Option<Samples>> {
    value.map(|v| Samples::extract(v, name)).transpose()
}

/// The in-process controller of a rig run, keeping every tick's whole command (estimates, mode,
/// saturation) for the result table.
struct TabledController<'a> {
    inner: &'a mut controller::Controller<f64, 1>,
    commands: Vec<DamperCommand<f64>>,
}

impl DamperController<1> for TabledController<'_> {
    fn tick(&mut self, frame: &Frame<f64, 1>) -> Result<[DamperCurrent; 1], SimulationError> {
        let [command] = self.inner.tick(frame);
        self.commands.push(command);
        Ok([DamperCurrent {
            current: command.current,
            desired_force: command.desired_force,
            clipped: command.clipped,
        }])
    }
}

/// The signals of tick `k` (`force` overrides the `force` column when given).
fn signals_at(
    k: usize,
    displacement: &Samples,
    columns: &[Option<Samples>; 4],
    force: Option<f64>,
) -> DamperSignals<f64> {
    let at = |s: &Option<Samples>| s.as_ref().map(|s| s.at(k));
    let [measured_force, body_velocity, body_acceleration, bogie_velocity] = columns;
    DamperSignals {
        displacement: Some(displacement.at(k)),
        force: force.or_else(|| at(measured_force)),
        body_velocity: at(body_velocity),
        body_acceleration: at(body_acceleration),
        bogie_velocity: at(bogie_velocity),
        // Only the LQG reads it, and it needs the vehicle's four dampers, not this one.
        bogie_acceleration: None,
    }
}

/// A semi-active controller for one MR damper: a control law with its gains, the damper model
/// for the inverse, sensing, sensor checks with fail-safe and (optionally) current dynamics.
///
/// `Controller()` is the default configuration: clipped NSV (−15 kN/m, 10 kN·s/m) on the
/// type-C damper with force feedback. Build a law with its own constructor (`Controller.nsv(
/// stiffness=…, damping=…)`, …; omitted gains keep the thesis defaults) or a whole configuration
/// with `Controller.from_toml`. Gains outside their range raise `ValueError` naming the field
/// (`law.stiffness` …). The controller keeps its memory between calls; `reset()` forgets it.
/// A controller may be shared between threads: its calls lock it, one at a time (a second
/// thread's call waits; the order of two concurrent calls is the order they get the lock).
#[pyclass(frozen, module = "mrtrain._native", name = "Controller")]
pub struct Controller {
    inner: Mutex<controller::Controller<f64, 1>>,
}

impl Controller {
    fn from_config(config: ControllerConfig<f64>) -> PyResult<Self> {
        let inner = controller::Controller::new(config)
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok(Self { inner: Mutex::new(inner) })
    }

    /// The controller, locked for one call (a lock poisoned by a panic is taken over: the
    /// controller's state is plain data, valid after any tick).
    fn lock(&self) -> MutexGuard<'_, controller::Controller<f64, 1>> {
        self.inner.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
    }

    /// The controller's whole configuration (law, damper model, sensing, fail-safe, dynamics).
    pub fn config(&self) -> ControllerConfig<f64> {
        *self.lock().config()
    }

    fn with_law(law: LawConfig<f64>, params: Option<&Bound<'_, DamperParams>>) -> PyResult<Self> {
        Self::from_config(ControllerConfig {
            damper: params_or_default(params),
            law,
            ..ControllerConfig::default()
        })
    }
}

#[pymethods]
impl Controller {
    #[new]
    fn new() -> PyResult<Self> {
        Self::from_config(ControllerConfig::default())
    }

    /// Passive-off: 0 A always.
    #[staticmethod]
    #[pyo3(signature = (*, params=None))]
    fn passive_off(params: Option<&Bound<'_, DamperParams>>) -> PyResult<Self> {
        Self::with_law(LawConfig::PassiveOff, params)
    }

    /// Passive-on: the constant `current`, A (default 2 A).
    #[staticmethod]
    #[pyo3(signature = (*, current=None, params=None))]
    fn passive_on(
        current: Option<f64>,
        params: Option<&Bound<'_, DamperParams>>,
    ) -> PyResult<Self> {
        let mut g = PassiveOnGains::default();
        set(&mut g.current, current);
        Self::with_law(LawConfig::PassiveOn(g), params)
    }

    /// Viscous damper emulation `f = c v`, clipped: `damping` c, N·s/m (default 10 kN·s/m).
    #[staticmethod]
    #[pyo3(signature = (*, damping=None, params=None))]
    fn viscous(damping: Option<f64>, params: Option<&Bound<'_, DamperParams>>) -> PyResult<Self> {
        let mut g = ViscousGains::default();
        set(&mut g.damping, damping);
        Self::with_law(LawConfig::Viscous(g), params)
    }

    /// Skyhook `f = c_sh ẋ_s` (eq 5.10), clipped: `damping` c_sh, N·s/m (default 50 kN·s/m).
    /// Needs `body_velocity`.
    #[staticmethod]
    #[pyo3(signature = (*, damping=None, params=None))]
    fn skyhook(damping: Option<f64>, params: Option<&Bound<'_, DamperParams>>) -> PyResult<Self> {
        let mut g = SkyhookGains::default();
        set(&mut g.damping, damping);
        Self::with_law(LawConfig::Skyhook(g), params)
    }

    /// On–off skyhook: `on_current` (A, default 2 A) when `ẋ_s · v > 0`, else 0 A. Needs
    /// `body_velocity`.
    #[staticmethod]
    #[pyo3(signature = (*, on_current=None, params=None))]
    fn on_off_skyhook(
        on_current: Option<f64>,
        params: Option<&Bound<'_, DamperParams>>,
    ) -> PyResult<Self> {
        let mut g = OnOffGains::default();
        set(&mut g.on_current, on_current);
        Self::with_law(LawConfig::OnOffSkyhook(g), params)
    }

    /// Groundhook `f = −c_gh ẋ_u`, clipped: `damping` c_gh, N·s/m (default 50 kN·s/m). Needs
    /// `bogie_velocity`.
    #[staticmethod]
    #[pyo3(signature = (*, damping=None, params=None))]
    fn groundhook(
        damping: Option<f64>,
        params: Option<&Bound<'_, DamperParams>>,
    ) -> PyResult<Self> {
        let mut g = GroundhookGains::default();
        set(&mut g.damping, damping);
        Self::with_law(LawConfig::Groundhook(g), params)
    }

    /// Negative stiffness + viscous `f = k x + c v` (eqs 5.11, 5.12), clipped: `stiffness` k ≤ 0
    /// (N/m, default −15 kN/m), `damping` c ≥ 0 (N·s/m, default 10 kN·s/m).
    #[staticmethod]
    #[pyo3(signature = (*, stiffness=None, damping=None, params=None))]
    fn nsv(
        stiffness: Option<f64>,
        damping: Option<f64>,
        params: Option<&Bound<'_, DamperParams>>,
    ) -> PyResult<Self> {
        let mut g = NsvGains::default();
        set(&mut g.stiffness, stiffness);
        set(&mut g.damping, damping);
        Self::with_law(LawConfig::Nsv(g), params)
    }

    /// Negative stiffness + friction `f = k x + f_c sign(v)` (eqs 5.26, 5.27), clipped:
    /// `stiffness` k ≤ 0 (N/m, default −15 kN/m), `friction` f_c ≥ 0 (N, default 500 N).
    #[staticmethod]
    #[pyo3(signature = (*, stiffness=None, friction=None, params=None))]
    fn nsf(
        stiffness: Option<f64>,
        friction: Option<f64>,
        params: Option<&Bound<'_, DamperParams>>,
    ) -> PyResult<Self> {
        let mut g = NsfGains::default();
        set(&mut g.stiffness, stiffness);
        set(&mut g.friction, friction);
        Self::with_law(LawConfig::Nsf(g), params)
    }

    /// Acceleration-driven damping (Savaresi 2005): `on_current` (A, default 2 A) when
    /// `ẍ_s · v > 0`, else 0 A. Needs `body_acceleration`.
    #[staticmethod]
    #[pyo3(signature = (*, on_current=None, params=None))]
    fn add(on_current: Option<f64>, params: Option<&Bound<'_, DamperParams>>) -> PyResult<Self> {
        let mut g = OnOffGains::default();
        set(&mut g.on_current, on_current);
        Self::with_law(LawConfig::Add(g), params)
    }

    /// A controller from a TOML configuration (the `ControllerConfig` of the controller crate:
    /// `law = "passive_off"` or `[law.nsv]` …, `[damper]`, `[sensing]`, `[fail_safe]`,
    /// `[current_dynamics]`); missing fields keep the defaults, unknown ones and invalid values
    /// raise `ValueError` naming the field.
    #[staticmethod]
    fn from_toml(text: &str) -> PyResult<Self> {
        let config: ControllerConfig<f64> = toml::from_str(text)
            .map_err(|e| PyValueError::new_err(format!("invalid controller TOML: {e}")))?;
        Self::from_config(config)
    }

    /// The whole configuration as TOML, accepted back by `from_toml`.
    fn to_toml(&self) -> PyResult<String> {
        toml::to_string(self.lock().config())
            .map_err(|e| PyValueError::new_err(format!("cannot write TOML: {e}")))
    }

    /// The law's name: "passive_off", "passive_on", "viscous", "skyhook", "on_off_skyhook",
    /// "groundhook", "nsv", "nsf" or "add".
    #[getter]
    fn law(&self) -> &'static str {
        law_name(&self.lock().config().law)
    }

    /// The law's gains, `dict[str, float]` in SI units (empty for passive-off).
    #[getter]
    fn gains<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let dict = PyDict::new(py);
        for (name, value) in law_gains(&self.lock().config().law) {
            dict.set_item(name, value)?;
        }
        Ok(dict)
    }

    /// The damper model the inverse and observer use.
    #[getter]
    fn params(&self) -> DamperParams {
        DamperParams { inner: self.lock().config().damper }
    }

    /// Forgets all memory (filters, observer, fault latches, current dynamics), as at power-up.
    fn reset(&self) {
        self.lock().reset();
    }

    /// One control tick of `dt` s with this tick's measurements: `displacement` across the damper
    /// (m), `force` (N), `body_velocity` ẋ_s (m/s), `body_acceleration` ẍ_s (m/s²),
    /// `bogie_velocity` ẋ_u (m/s); `None` = no sample this tick (a fault where the configuration
    /// needs the signal), NaN = a faulty sample. Returns the `Command`.
    #[pyo3(signature = (dt, displacement=None, force=None, body_velocity=None, body_acceleration=None, bogie_velocity=None))]
    fn tick(
        &self,
        dt: f64,
        displacement: Option<f64>,
        force: Option<f64>,
        body_velocity: Option<f64>,
        body_acceleration: Option<f64>,
        bogie_velocity: Option<f64>,
    ) -> PyResult<Command> {
        require_positive("dt", dt, "s")?;
        let mut frame = Frame::new(dt);
        frame.dampers[0] = DamperSignals {
            displacement,
            force,
            body_velocity,
            body_acceleration,
            bogie_velocity,
            // Only the LQG reads it, and it needs the vehicle's four dampers, not this one.
            bogie_acceleration: None,
        };
        let [command] = self.lock().tick(&frame);
        Ok(Command::from(&command))
    }

    /// Ticks over recorded signals, one tick of `dt` s per sample: `displacement` (m, 1-d array)
    /// and optionally `force` (N), `body_velocity` (m/s), `body_acceleration` (m/s²),
    /// `bogie_velocity` (m/s), each `None` (absent every tick), a number or an array as long as
    /// `displacement`; NaN samples are faulty samples. Equal to calling `tick` per sample.
    /// Continues from the present memory. GIL released. Returns a `ControllerRun`.
    #[pyo3(signature = (dt, displacement, force=None, body_velocity=None, body_acceleration=None, bogie_velocity=None))]
    #[allow(clippy::too_many_arguments)]
    fn run(
        &self,
        py: Python<'_>,
        dt: f64,
        displacement: &Bound<'_, PyAny>,
        force: Option<&Bound<'_, PyAny>>,
        body_velocity: Option<&Bound<'_, PyAny>>,
        body_acceleration: Option<&Bound<'_, PyAny>>,
        bogie_velocity: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<ControllerRun> {
        require_positive("dt", dt, "s")?;
        let x = Samples::Array(Samples::extract_array(displacement, "displacement", 1)?);
        let columns = [
            optional_signal(force, "force")?,
            optional_signal(body_velocity, "body_velocity")?,
            optional_signal(body_acceleration, "body_acceleration")?,
            optional_signal(bogie_velocity, "bogie_velocity")?,
        ];
        let n = checked_length(&x, &columns)?;
        let table = py.detach(|| {
            let mut inner = self.lock();
            let mut table = Columns::default();
            let mut frame = Frame::new(dt);
            for k in 0..n {
                frame.dampers[0] = signals_at(k, &x, &columns, None);
                let [command] = inner.tick(&frame);
                table.push(&command, frame.dampers[0].force.unwrap_or(f64::NAN));
            }
            table
        });
        Ok(table.into_run(py))
    }

    /// Closed loop around the VEP damper model: the damper follows `displacement` (m, 1-d, one
    /// sample per `dt` s, starting relaxed), its model force is the controller's force signal,
    /// and the controller's current of tick `k` is held over the step to sample `k + 1`. The
    /// law's absolute signals (`body_velocity` …) as in `run`. The plant's velocity amplitude is
    /// `velocity_amplitude` (m/s; number or array) or, if `None`, estimated from the
    /// displacement like `simulate_damper`; the plant's parameters are `params` (default: the
    /// controller's damper model). `ControllerRun.force` is the plant force, N. GIL released.
    #[pyo3(signature = (dt, displacement, body_velocity=None, body_acceleration=None, bogie_velocity=None, velocity_amplitude=None, params=None))]
    #[allow(clippy::too_many_arguments)]
    fn run_damper(
        &self,
        py: Python<'_>,
        dt: f64,
        displacement: &Bound<'_, PyAny>,
        body_velocity: Option<&Bound<'_, PyAny>>,
        body_acceleration: Option<&Bound<'_, PyAny>>,
        bogie_velocity: Option<&Bound<'_, PyAny>>,
        velocity_amplitude: Option<&Bound<'_, PyAny>>,
        params: Option<&Bound<'_, DamperParams>>,
    ) -> PyResult<ControllerRun> {
        require_positive("dt", dt, "s")?;
        let record = Samples::extract_array(displacement, "displacement", 3)?;
        let vm = match velocity_amplitude {
            Some(value) => {
                let vm = Samples::extract(value, "velocity_amplitude")?;
                vm.require("velocity_amplitude", "finite and >= 0", |v| v.is_finite() && v >= 0.0)?;
                vm
            }
            None => Samples::Array(velocity_amplitude_of_record(&record, dt)),
        };
        let x = Samples::Array(record);
        x.require_finite("displacement")?;
        let columns = [
            None,
            optional_signal(body_velocity, "body_velocity")?,
            optional_signal(body_acceleration, "body_acceleration")?,
            optional_signal(bogie_velocity, "bogie_velocity")?,
        ];
        let n = checked_length(&x, &columns)?;
        common_length(&[("displacement", &x), ("velocity_amplitude", &vm)])?;
        let plant: VepParams<f64> = match params {
            Some(p) => p.get().inner,
            None => self.lock().config().damper,
        };
        let expand = |s: &Samples| (0..n).map(|k| s.at(k)).collect::<Vec<f64>>();
        let (x, vm) = (expand(&x), expand(&vm));
        let [_, body_velocity, body_acceleration, bogie_velocity] =
            columns.map(|c| c.as_ref().map(expand));
        let signals = RigSignals {
            displacement: &x,
            velocity_amplitude: &vm,
            body_velocity: body_velocity.as_deref(),
            body_acceleration: body_acceleration.as_deref(),
            bogie_velocity: bogie_velocity.as_deref(),
        };
        let (forces, tabled) = py.detach(|| {
            let mut inner = self.lock();
            let mut tabled =
                TabledController { inner: &mut inner, commands: Vec::with_capacity(n) };
            let forces = run_damper_rig(
                signals,
                dt,
                plant,
                SensorNoise::default(),
                SensorBias::default(),
                &mut tabled,
            );
            (forces, tabled.commands)
        });
        let forces = forces.map_err(|e| PyValueError::new_err(e.to_string()))?;
        let mut table = Columns::default();
        for (command, force) in tabled.iter().zip(forces.force) {
            table.push(command, force);
        }
        Ok(table.into_run(py))
    }

    fn __repr__(&self) -> String {
        let gains: Vec<String> = law_gains(&self.lock().config().law)
            .into_iter()
            .map(|(name, value)| format!("{name}={value:?}"))
            .collect();
        format!("Controller.{}({})", self.law(), gains.join(", "))
    }
}

/// The run length: the displacement's, which every signal array must match.
fn checked_length(displacement: &Samples, columns: &[Option<Samples>; 4]) -> PyResult<usize> {
    let names = ["force", "body_velocity", "body_acceleration", "bogie_velocity"];
    let mut arguments = vec![("displacement", displacement)];
    arguments.extend(names.iter().zip(columns).filter_map(|(n, c)| c.as_ref().map(|c| (*n, c))));
    common_length(&arguments)
}
