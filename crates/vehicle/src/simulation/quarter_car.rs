//! The quarter car of thesis §5.2 in closed loop: sinusoidal track, passive / MR / ideal damper.

use std::path::Path;

use controller::{Controller, LawConfig};
use mr_model::{FieldError, VepParams, field};
use serde::{Deserialize, Serialize};
use telemetry::TelemetryError;

use super::closed_loop::{Actuation, ClosedLoop, Observer, StepView, damper_velocity_amplitudes};
use super::output::McapRows;
use super::plant::{DamperForces, DamperMotion, Plant};
use super::record::Column;
use super::{DamperController, SensorBias, SensorNoise, SimulationError, Suspension, TimeGrid};
use crate::quarter_car::{QuarterCar, QuarterCarOutputs, QuarterCarParams, QuarterCarState};
use crate::signal::max_abs;

/// A quarter-car run. `Default` is the thesis's: Table 5.1, passive damper, track
/// `x_t = 10 mm · sin(2π · 2 Hz · t)`, 40 s at 1 ms (long enough for the MR damper's slow
/// transients to settle: passive-off reads −33 % at 10 s, +0.1 % at 40 s and at 80 s),
/// statistics over the last 2 s.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct QuarterCarSimulation {
    /// Plant parameters (Table 5.1).
    pub plant: QuarterCarParams,
    /// The MR damper's model in the plant (Table 4.2).
    pub damper: VepParams<f64>,
    /// Passive (`hydraulic`: the plant's `passive_damping`), MR with a controller, or ideal.
    pub suspension: Suspension,
    /// Track displacement amplitude, m.
    pub track_amplitude_m: f64,
    /// Track frequency, Hz.
    pub track_frequency_hz: f64,
    /// Simulated time, s.
    pub duration_s: f64,
    /// RK4 step, s.
    pub dt_s: f64,
    /// Controller period, s (integer multiple of `dt_s`).
    pub control_period_s: f64,
    /// Length of the final window over which the steady-state maxima are taken, s.
    pub steady_window_s: f64,
    /// Sensor noise on the controller's signals (off by default).
    pub sensor_noise: SensorNoise,
    /// Constant sensor bias on the controller's signals (none by default, and then not written
    /// out); a list holds one entry, the one damper's.
    #[serde(skip_serializing_if = "SensorBias::is_zero")]
    pub sensor_bias: SensorBias,
}

impl Default for QuarterCarSimulation {
    fn default() -> Self {
        Self {
            plant: QuarterCarParams::default(),
            damper: VepParams::default(),
            suspension: Suspension::Hydraulic {},
            track_amplitude_m: 0.01,
            track_frequency_hz: 2.0,
            duration_s: 40.0,
            dt_s: 1e-3,
            control_period_s: 1e-3,
            steady_window_s: 2.0,
            sensor_noise: SensorNoise::default(),
            sensor_bias: SensorBias::default(),
        }
    }
}

/// Time series and steady-state maxima of a quarter-car run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct QuarterCarResult {
    /// Time, s.
    pub time: Vec<f64>,
    /// Sprung-mass displacement `x_s`, m.
    pub sprung_displacement: Vec<f64>,
    /// Sprung-mass acceleration `ẍ_s`, m/s².
    pub sprung_acceleration: Vec<f64>,
    /// Suspension relative displacement `x_s − x_u`, m.
    pub relative_displacement: Vec<f64>,
    /// Suspension relative velocity `ẋ_s − ẋ_u`, m/s.
    pub relative_velocity: Vec<f64>,
    /// Suspension force (positive resisting positive relative velocity), N.
    pub force: Vec<f64>,
    /// Desired force of the law (= force for passive and ideal), N.
    pub desired_force: Vec<f64>,
    /// MR coil current, A (0 without MR damper).
    pub current: Vec<f64>,
    /// Steady-state max |x_s| over the final window, m.
    pub max_displacement: f64,
    /// Steady-state max |ẍ_s| over the final window, m/s².
    pub max_acceleration: f64,
}

impl QuarterCarResult {
    /// The record's columns: time, then the plant's signals (group `quarter_car`) and the
    /// damper's (group `damper`), in the order of the fields.
    pub fn columns() -> Vec<Column> {
        let column = |name: &str, unit, group| Column { name: name.into(), unit, group };
        vec![
            column("t", "s", "time"),
            column("sprung_displacement", "m", "quarter_car"),
            column("sprung_acceleration", "m/s^2", "quarter_car"),
            column("relative_displacement", "m", "quarter_car"),
            column("relative_velocity", "m/s", "quarter_car"),
            column("force", "N", "damper"),
            column("desired_force", "N", "damper"),
            column("current", "A", "damper"),
        ]
    }

    /// Writes the record to an MCAP file at `path` ([`McapRows`], channels
    /// `/<prefix>/quarter_car` and `/<prefix>/damper`); the number of messages written.
    pub fn write_mcap(&self, prefix: &str, path: &Path) -> Result<u64, TelemetryError> {
        let mut mcap = McapRows::with_columns(path, prefix, Self::columns())?;
        for n in 0..self.time.len() {
            mcap.push_row(&[
                self.time[n],
                self.sprung_displacement[n],
                self.sprung_acceleration[n],
                self.relative_displacement[n],
                self.relative_velocity[n],
                self.force[n],
                self.desired_force[n],
                self.current[n],
            ]);
        }
        mcap.finish()
    }
}

/// The quarter car under its sinusoidal track as a [`Plant`] of the closed loop (one damper).
pub struct QuarterCarPlant {
    car: QuarterCar,
    state: QuarterCarState,
    /// Track amplitude, m.
    amplitude_m: f64,
    /// Track angular frequency, rad/s.
    omega: f64,
    /// Whether the passive hydraulic damper `c_s` is fitted (then the damper forces are its own).
    hydraulic: bool,
}

impl QuarterCarPlant {
    /// The quarter car on the track `x_t = A sin ωt` (A in m, ω in rad/s), at rest in the static
    /// equilibrium of a damper preload `preload_n` (N, the MR damper's offset `f0`):
    /// `x_s − x_u = −f0 / k_s`.
    pub fn new(
        car: QuarterCar,
        amplitude_m: f64,
        omega: f64,
        hydraulic: bool,
        preload_n: f64,
    ) -> Self {
        let state = QuarterCarState {
            sprung_displacement: -preload_n / car.params().suspension_stiffness,
            ..Default::default()
        };
        Self { car, state, amplitude_m, omega, hydraulic }
    }
}

fn motion_of(state: &QuarterCarState) -> DamperMotion {
    DamperMotion {
        displacement: state.relative_displacement(),
        velocity: state.relative_velocity(),
        body_velocity: state.sprung_velocity,
        bogie_velocity: state.unsprung_velocity,
    }
}

impl Plant<1> for QuarterCarPlant {
    type State = QuarterCarState;
    type Outputs = QuarterCarOutputs;

    fn state(&self) -> &QuarterCarState {
        &self.state
    }

    fn damper_motion(&self) -> [DamperMotion; 1] {
        [motion_of(&self.state)]
    }

    fn step(&mut self, t: f64, dt: f64, forces: DamperForces<'_, 1>) -> QuarterCarOutputs {
        let (amplitude, omega) = (self.amplitude_m, self.omega);
        let track =
            move |t: f64| (amplitude * (omega * t).sin(), amplitude * omega * (omega * t).cos());
        let car = &self.car;
        match forces {
            DamperForces::Held(_) if self.hydraulic => {
                car.step(t, &mut self.state, dt, track, |_, s| car.passive_force(s))
            }
            DamperForces::Held(&[force]) => car.step_held(t, &mut self.state, dt, track, force),
            DamperForces::Ideal(law) => car
                .step(t, &mut self.state, dt, track, |_, s| law.forces(&[motion_of(s)], &[0.0])[0]),
        }
    }

    fn is_finite(&self) -> bool {
        (self.state.sprung_displacement + self.state.unsprung_displacement).is_finite()
    }

    fn body_acceleration(&self, outputs: &QuarterCarOutputs) -> [f64; 1] {
        [outputs.sprung_acceleration]
    }

    fn bogie_acceleration(&self, outputs: &QuarterCarOutputs) -> [f64; 1] {
        [outputs.unsprung_acceleration]
    }

    fn velocity_amplitude(
        &self,
        start: &[DamperMotion; 1],
        outputs: &QuarterCarOutputs,
    ) -> [f64; 1] {
        damper_velocity_amplitudes(
            start,
            &[outputs.sprung_acceleration - outputs.unsprung_acceleration],
        )
    }

    fn damper_forces(&self, _: &[DamperMotion; 1], outputs: &QuarterCarOutputs) -> [f64; 1] {
        [outputs.force]
    }
}

impl Observer<QuarterCarPlant, 1> for QuarterCarResult {
    fn begin_step(&mut self, time: f64, state: &QuarterCarState) {
        self.time.push(time);
        self.sprung_displacement.push(state.sprung_displacement);
    }

    fn end_step(&mut self, step: &StepView<'_, QuarterCarPlant, 1>) {
        self.sprung_acceleration.push(step.outputs.sprung_acceleration);
        self.relative_displacement.push(step.motion[0].displacement);
        self.relative_velocity.push(step.motion[0].velocity);
        self.force.push(step.force[0]);
        self.desired_force.push(step.desired_force[0]);
        self.current.push(step.current[0]);
    }
}

impl QuarterCarResult {
    fn with_capacity(steps: usize) -> Self {
        Self {
            time: Vec::with_capacity(steps),
            sprung_displacement: Vec::with_capacity(steps),
            sprung_acceleration: Vec::with_capacity(steps),
            relative_displacement: Vec::with_capacity(steps),
            relative_velocity: Vec::with_capacity(steps),
            force: Vec::with_capacity(steps),
            desired_force: Vec::with_capacity(steps),
            current: Vec::with_capacity(steps),
            max_displacement: 0.0,
            max_acceleration: 0.0,
        }
    }
}

/// The closed loop of a quarter-car run.
pub type QuarterCarLoop<C = Controller<f64, 1>> = ClosedLoop<QuarterCarPlant, C, 1>;

impl QuarterCarSimulation {
    /// Validates every field (errors name it) and returns the time grid.
    pub fn validate(&self) -> Result<TimeGrid, SimulationError> {
        let grid = TimeGrid::new(self.duration_s, self.dt_s, self.control_period_s)?;
        for (name, value) in [
            ("track_amplitude_m", self.track_amplitude_m),
            ("track_frequency_hz", self.track_frequency_hz),
            ("steady_window_s", self.steady_window_s),
        ] {
            field::positive(name, value)?;
        }
        if self.steady_window_s > self.duration_s {
            return Err(SimulationError::invalid(
                "steady_window_s",
                self.steady_window_s,
                "<= duration_s (the window is the end of the run)",
            ));
        }
        self.plant.validate().map_err(SimulationError::Plant)?;
        self.damper.validate().map_err(SimulationError::Damper)?;
        match &self.suspension {
            Suspension::Mr { controller, plant_model } => {
                controller.validate().map_err(SimulationError::Controller)?;
                super::config::check_tick(controller, self.control_period_s)?;
                if let Some(model) = plant_model {
                    model.validate().map_err(SimulationError::Damper)?;
                }
            }
            Suspension::Active { law } | Suspension::SemiActive { law }
                if law.ideal_force(&Default::default()).is_none() =>
            {
                return Err(SimulationError::NotAForceLaw);
            }
            Suspension::Active { law: LawConfig::Lqg(_) }
            | Suspension::SemiActive { law: LawConfig::Lqg(_) } => {
                return Err(SimulationError::invalid(
                    "suspension.law",
                    1.0,
                    "a law of one damper: lqg needs the 15-DOF vehicle's four dampers",
                ));
            }
            _ => {}
        }
        self.sensor_noise.validate()?;
        self.sensor_bias.validate(1)?;
        Ok(grid)
    }

    /// Validates and builds the closed loop with the in-process controller.
    pub fn build(&self) -> Result<QuarterCarLoop, SimulationError> {
        let controller = match &self.suspension {
            Suspension::Mr { controller, .. } => {
                Some(Controller::new(*controller).map_err(SimulationError::Controller)?)
            }
            _ => None,
        };
        self.assemble(controller)
    }

    /// Validates and builds the closed loop with MR dampers commanded by `controller` (e.g. an
    /// ECU over HIL); `suspension` must be [`Suspension::Mr`].
    pub fn build_with<C: DamperController<1>>(
        &self,
        controller: C,
    ) -> Result<QuarterCarLoop<C>, SimulationError> {
        if !matches!(self.suspension, Suspension::Mr { .. }) {
            return Err(SimulationError::Invalid(FieldError::new(
                "suspension.kind",
                f64::NAN,
                "\"mr\" when an external controller drives the damper",
            )));
        }
        self.assemble(Some(controller))
    }

    fn assemble<C: DamperController<1>>(
        &self,
        controller: Option<C>,
    ) -> Result<QuarterCarLoop<C>, SimulationError> {
        let grid = self.validate()?;
        let car = QuarterCar::new(self.plant).map_err(SimulationError::Plant)?;
        let actuation = match (&self.suspension, controller) {
            (Suspension::Hydraulic {}, _) => Actuation::Passive,
            (Suspension::Active { law }, _) => Actuation::Ideal(*law),
            (Suspension::SemiActive { law }, _) => Actuation::IdealSemiActive(*law),
            (Suspension::Mr { .. }, Some(controller)) => Actuation::Mr {
                controller,
                damper: self.suspension.plant_model(&self.damper),
                noise: self.sensor_noise,
                bias: self.sensor_bias.clone(),
            },
            (Suspension::Mr { .. }, None) => unreachable!("build passes the MR controller"),
        };
        let preload = match actuation {
            Actuation::Mr { damper, .. } => damper.force_at_rest(0.0),
            _ => 0.0,
        };
        let omega = core::f64::consts::TAU * self.track_frequency_hz;
        let hydraulic = matches!(self.suspension, Suspension::Hydraulic {});
        let plant = QuarterCarPlant::new(car, self.track_amplitude_m, omega, hydraulic, preload);
        Ok(ClosedLoop::new(plant, actuation, grid))
    }

    /// Runs a loop built from this config (by [`QuarterCarSimulation::build`] or
    /// [`QuarterCarSimulation::build_with`]) and takes the steady-state maxima over the final
    /// window.
    pub fn simulate<C: DamperController<1>>(
        &self,
        mut closed_loop: QuarterCarLoop<C>,
    ) -> Result<QuarterCarResult, SimulationError> {
        let grid = closed_loop.grid();
        let steps = grid.steps;
        let mut result = QuarterCarResult::with_capacity(steps);
        closed_loop.run(&mut result)?;
        let window = ((self.steady_window_s / grid.dt).round() as usize).clamp(1, steps);
        let start = steps - window;
        // Displacement about the static equilibrium, so the f0 offset does not count as motion.
        let offset_force = if matches!(self.suspension, Suspension::Mr { .. }) {
            self.suspension.plant_model(&self.damper).force_at_rest(0.0)
        } else {
            0.0
        };
        let rest = -offset_force / self.plant.suspension_stiffness;
        let displacement: Vec<f64> =
            result.sprung_displacement[start..].iter().map(|x| x - rest).collect();
        result.max_displacement = max_abs(&displacement);
        result.max_acceleration = max_abs(&result.sprung_acceleration[start..]);
        Ok(result)
    }
}

/// Runs the quarter car.
pub fn simulate_quarter_car(
    config: &QuarterCarSimulation,
) -> Result<QuarterCarResult, SimulationError> {
    config.simulate(config.build()?)
}
