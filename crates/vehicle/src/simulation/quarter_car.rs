//! The quarter car of thesis §5.2 in closed loop: sinusoidal track, passive / MR / ideal damper.

use controller::{Controller, DamperSignals, Frame, LawInputs};
use mr_model::{DamperInput, DamperState, VepParams, step as damper_step, velocity_amplitude};
use serde::{Deserialize, Serialize};

use super::config::time_grid;
use super::{SimulationError, Suspension};
use crate::quarter_car::{QuarterCar, QuarterCarParams, QuarterCarState};
use crate::signal::max_abs;

/// A quarter-car run. `Default` is the thesis's: Table 5.1, passive damper, track
/// `x_t = 10 mm · sin(2π · 2 Hz · t)`, 10 s at 1 ms, statistics over the last 2 s.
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
}

impl Default for QuarterCarSimulation {
    fn default() -> Self {
        Self {
            plant: QuarterCarParams::default(),
            damper: VepParams::default(),
            suspension: Suspension::Hydraulic {},
            track_amplitude_m: 0.01,
            track_frequency_hz: 2.0,
            duration_s: 10.0,
            dt_s: 1e-3,
            control_period_s: 1e-3,
            steady_window_s: 2.0,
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

fn law_inputs(state: &QuarterCarState, body_acceleration: f64) -> LawInputs<f64> {
    LawInputs {
        relative_displacement: state.relative_displacement(),
        relative_velocity: state.relative_velocity(),
        body_velocity: state.sprung_velocity,
        body_acceleration,
        bogie_velocity: state.unsprung_velocity,
    }
}

/// Runs the quarter car.
pub fn simulate_quarter_car(
    config: &QuarterCarSimulation,
) -> Result<QuarterCarResult, SimulationError> {
    let (steps, steps_per_tick) =
        time_grid(config.duration_s, config.dt_s, config.control_period_s)?;
    for (field, value) in [
        ("track_amplitude_m", config.track_amplitude_m),
        ("track_frequency_hz", config.track_frequency_hz),
        ("steady_window_s", config.steady_window_s),
    ] {
        if !(value.is_finite() && value > 0.0) {
            return Err(SimulationError::invalid(field, value, "finite and > 0"));
        }
    }
    let plant = QuarterCar::new(config.plant).map_err(SimulationError::Plant)?;
    config.damper.validate().map_err(SimulationError::Damper)?;
    let mut controller = match &config.suspension {
        Suspension::Mr { controller } => {
            Some(Controller::<f64, 1>::new(*controller).map_err(SimulationError::Controller)?)
        }
        Suspension::Active { law } if law.ideal_force(&Default::default()).is_none() => {
            return Err(SimulationError::NotAForceLaw);
        }
        _ => None,
    };
    let omega = core::f64::consts::TAU * config.track_frequency_hz;
    let amplitude = config.track_amplitude_m;
    let track =
        move |t: f64| (amplitude * (omega * t).sin(), amplitude * omega * (omega * t).cos());
    let dt = config.dt_s;

    // Start at the static equilibrium of the MR damper's offset force f0: x_s − x_u = −f0 / k_s.
    let mr = controller.is_some();
    let offset_force = if mr { config.damper.force_offset } else { 0.0 };
    let mut state = QuarterCarState {
        sprung_displacement: -offset_force / config.plant.suspension_stiffness,
        ..Default::default()
    };
    let mut damper = DamperState::at_rest(state.relative_displacement());
    let mut force = offset_force;
    let (mut current, mut desired) = (0.0, 0.0);
    let mut body_acceleration = 0.0;
    let mut result = QuarterCarResult {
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
    };
    for n in 0..steps {
        let t = n as f64 * dt;
        let before = state;
        if let Some(controller) = controller.as_mut()
            && n % steps_per_tick == 0
        {
            let mut frame = Frame::<f64, 1>::new(dt * steps_per_tick as f64);
            frame.dampers[0] = DamperSignals {
                displacement: Some(state.relative_displacement()),
                force: Some(force),
                body_velocity: Some(state.sprung_velocity),
                body_acceleration: Some(body_acceleration),
                bogie_velocity: Some(state.unsprung_velocity),
            };
            let [command] = controller.tick(&frame);
            current = command.current;
            desired = command.desired_force;
        }
        let outputs = match &config.suspension {
            Suspension::Hydraulic {} => {
                plant.step(t, &mut state, dt, track, |_, s| plant.passive_force(s))
            }
            Suspension::Active { law } => plant.step(t, &mut state, dt, track, |_, s| {
                law.ideal_force(&law_inputs(s, 0.0)).unwrap_or(0.0)
            }),
            Suspension::Mr { .. } => plant.step_held(t, &mut state, dt, track, force),
        };
        if !(state.sprung_displacement + state.unsprung_displacement).is_finite() {
            return Err(SimulationError::Diverged { time_s: t + dt });
        }
        body_acceleration = outputs.sprung_acceleration;
        if mr {
            let relative_acceleration = outputs.sprung_acceleration - outputs.unsprung_acceleration;
            let vm = velocity_amplitude(
                before.relative_displacement(),
                before.relative_velocity(),
                relative_acceleration,
            );
            let input = DamperInput {
                displacement: state.relative_displacement(),
                current,
                velocity_amplitude: vm,
            };
            force = damper_step(&config.damper, &mut damper, input, dt)
                .map_err(|_| SimulationError::Diverged { time_s: t + dt })?
                .force;
        } else {
            desired = outputs.force;
        }
        result.time.push(t);
        result.sprung_displacement.push(before.sprung_displacement);
        result.sprung_acceleration.push(outputs.sprung_acceleration);
        result.relative_displacement.push(before.relative_displacement());
        result.relative_velocity.push(before.relative_velocity());
        result.force.push(outputs.force);
        result.desired_force.push(desired);
        result.current.push(current);
    }
    let window = ((config.steady_window_s / dt).round() as usize).clamp(1, steps);
    let start = steps - window;
    // Displacement about the static equilibrium, so the f0 offset does not count as motion.
    let rest = -offset_force / config.plant.suspension_stiffness;
    let displacement: Vec<f64> =
        result.sprung_displacement[start..].iter().map(|x| x - rest).collect();
    result.max_displacement = max_abs(&displacement);
    result.max_acceleration = max_abs(&result.sprung_acceleration[start..]);
    Ok(result)
}
