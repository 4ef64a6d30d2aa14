//! The controller: per tick, for each damper, validate → estimate → law → track → shape current.
//!
//! ```text
//! x ──validate──► differentiator ──► v, ẍ, vm ─────────────┐
//! f ──validate──► y = x − (f − f0)/k ──► ẏ  (or observer)  ├─► law ─► clip + inverse ─► dynamics ─► i
//! ẋ_s, ẍ_s, ẋ_u, ẍ_u ──validate───────────────────────────┘
//! ```

use mr_model::{QuadraticInCurrent, Real, Saturation, SharedStates, velocity_amplitude};

use crate::current_dynamics::CurrentDynamics;
use crate::differentiator::{Differentiator, DifferentiatorCoefficients};
use crate::integrator::{HighPassIntegrator, IntegratorCoefficients};
use crate::lqg::{LQG_INPUTS, LQG_MEASUREMENTS, LqgEstimator, LqgGains};
use crate::observer::StateEstimator;
use crate::tracking::{TrackingState, track_force};
use crate::validation::{Debounce, SignalValidator, Validated};
use crate::{
    ConfigError, ControllerConfig, DamperCommand, DamperEstimate, DamperFaults, DamperMode,
    DamperSignals, Frame, InternalVelocity, LawConfig, LawInputs, RequiredSignals, StateSource,
    modal_velocities,
};

/// Per-damper memory (`Copy`): validators, filters, observer and command-path state.
#[derive(Clone, Copy, Debug, PartialEq)]
struct DamperMemory<T> {
    displacement_check: SignalValidator<T>,
    force_check: SignalValidator<T>,
    body_velocity_check: SignalValidator<T>,
    body_acceleration_check: SignalValidator<T>,
    bogie_velocity_check: SignalValidator<T>,
    bogie_acceleration_check: SignalValidator<T>,
    displacement_filter: Differentiator<T>,
    estimator: StateEstimator<T>,
    velocity_amplitude: T,
    dynamics: CurrentDynamics<T>,
    applied_current: T,
}

impl<T: Real> DamperMemory<T> {
    /// At rest, 0 A, no history, every signal usable from its first good sample.
    fn power_up() -> Self {
        Self {
            displacement_check: SignalValidator::default(),
            force_check: SignalValidator::default(),
            body_velocity_check: SignalValidator::default(),
            body_acceleration_check: SignalValidator::default(),
            bogie_velocity_check: SignalValidator::default(),
            bogie_acceleration_check: SignalValidator::default(),
            displacement_filter: Differentiator::default(),
            estimator: StateEstimator::default(),
            velocity_amplitude: T::zero(),
            dynamics: CurrentDynamics::default(),
            applied_current: T::zero(),
        }
    }
}

/// A semi-active controller for `N` MR dampers sharing one configuration.
///
/// Holds no references and never allocates; `tick` costs a few hundred nanoseconds for four
/// dampers (see `benches/controller.rs`).
#[derive(Clone, Debug)]
pub struct Controller<T, const N: usize> {
    config: ControllerConfig<T>,
    required: RequiredSignals,
    coefficients: DifferentiatorCoefficients<T>,
    /// Per-damper memory (a shared one is not kept up to date: see [`SharedStates`]).
    dampers: [DamperMemory<T>; N],
    /// Which memories equal their neighbour's (all at power-up), known without comparing them.
    shared: SharedStates<N>,
    /// The modal skyhook's body-velocity estimates, one per damper's accelerometer (updated
    /// every tick for all dampers, outside the shared memories: the modes couple the dampers).
    body_velocity: [HighPassIntegrator<T>; N],
    /// Their coefficients for the current tick length.
    integrator: IntegratorCoefficients<T>,
    /// The LQG law's Kalman filter (updated every tick from all dampers' signals, outside the
    /// shared memories like the modal skyhook's integrators).
    lqg: LqgEstimator<T>,
}

impl<T: Real, const N: usize> Controller<T, N> {
    /// A controller with a validated `config`, every damper at rest at 0 A.
    /// An LQG law needs the vehicle's four dampers (`N = 4`, in the order ll, lr, tl, tr).
    pub fn new(config: ControllerConfig<T>) -> Result<Self, ConfigError> {
        config.validate()?;
        if matches!(config.law, LawConfig::Lqg(_)) && N != 4 {
            return Err(ConfigError::Invalid(mr_model::FieldError::new(
                "law",
                N as f64,
                "lqg: a controller of the vehicle's 4 dampers (ll, lr, tl, tr)",
            )));
        }
        Ok(Self {
            lqg: LqgEstimator::default(),
            body_velocity: [HighPassIntegrator::default(); N],
            integrator: IntegratorCoefficients::new(
                corner_hz(&config.law),
                config.fail_safe.dt_max_s,
            ),
            required: config.law.required_signals(),
            coefficients: DifferentiatorCoefficients::new(
                &config.sensing.differentiator,
                config.fail_safe.dt_max_s,
            ),
            config,
            dampers: [DamperMemory::power_up(); N],
            shared: SharedStates::all(),
        })
    }

    /// The configuration.
    pub fn config(&self) -> &ControllerConfig<T> {
        &self.config
    }

    /// Forgets all history (filters, observers, fault latches, current dynamics), as at power-up.
    pub fn reset(&mut self) {
        self.dampers = [DamperMemory::power_up(); N];
        self.shared = SharedStates::all();
        self.body_velocity = [HighPassIntegrator::default(); N];
        self.lqg = LqgEstimator::default();
    }

    /// The LQG law's state estimate `x̂` ([`crate::LQG_STATES`] order, `docs/physics.md` §13);
    /// `None` for the other laws.
    pub fn lqg_estimate(&self) -> Option<&[T; crate::LQG_STATES]> {
        matches!(self.config.law, LawConfig::Lqg(_)).then(|| self.lqg.estimate())
    }

    /// One control tick: the commands for all dampers from this tick's measurements.
    ///
    /// A damper's command is a pure function of its memory and its signals, so a damper whose
    /// memory equals the previous damper's and whose signals equal that damper's gets its
    /// command without being computed again. In the 15-DOF vehicle the two dampers of a truck see
    /// the same relative motion, and without sensor noise (and with equal biases) they are computed once; the shared
    /// memory is not even copied until their signals part.
    #[inline(always)]
    pub fn tick(&mut self, frame: &Frame<T, N>) -> [DamperCommand<T>; N] {
        let dt = frame.dt;
        let fail_safe = &self.config.fail_safe;
        let mut step_ok = dt.is_finite() && dt >= fail_safe.dt_min_s && dt <= fail_safe.dt_max_s;
        // What the law forms across the dampers, per damper: the modal skyhook's modal
        // velocities (every accelerometer integrated, then the modes formed) and the LQG's
        // demand (half its truck's). A damper's command depends on them too: the modal
        // velocities are equal where the signals are, the LQG demands of the two trucks differ,
        // so its reuse also asks for equal demands.
        let mut across = [([T::zero(); 2], T::zero()); N];
        let mut lqg = false;
        match &self.config.law {
            LawConfig::ModalSkyhook(g) if step_ok => {
                if dt != self.integrator.dt() {
                    self.integrator = IntegratorCoefficients::new(g.corner_hz, dt);
                }
                let coefficients = &self.integrator;
                let velocity: [T; N] = core::array::from_fn(|d| {
                    self.body_velocity[d].update(coefficients, frame.dampers[d].body_acceleration)
                });
                for (across, modal) in across.iter_mut().zip(modal_velocities(&velocity)) {
                    across.0 = modal;
                }
            }
            LawConfig::Lqg(g) => {
                // The design is discretised for its own tick: within 10 %, or a step fault.
                step_ok &= (dt - g.dt).abs() <= mr_model::real::<T>(0.1) * g.dt;
                if step_ok {
                    lqg = true;
                    for (across, demand) in
                        across.iter_mut().zip(lqg_demand(&mut self.lqg, g, frame))
                    {
                        across.1 = demand;
                    }
                }
            }
            _ => {}
        }
        if step_ok && dt != self.coefficients.dt() {
            self.coefficients =
                DifferentiatorCoefficients::new(&self.config.sensing.differentiator, dt);
        }
        let context = TickContext {
            config: &self.config,
            required: self.required,
            coefficients: &self.coefficients,
            dt,
        };
        let reuse = if lqg {
            let inputs: [(DamperSignals<T>, T); N] =
                core::array::from_fn(|d| (frame.dampers[d], across[d].1));
            self.shared.plan(&mut self.dampers, &inputs)
        } else {
            self.shared.plan(&mut self.dampers, &frame.dampers)
        };
        let dampers = &mut self.dampers;
        // Filled in damper order below (reuse[0] is false: the first damper is always computed).
        let mut commands = [context.safe_command(DamperFaults::default(), None); N];
        // The LQG's truck forces held over the coming tick (summed as the commands come).
        let mut held = [T::zero(); LQG_INPUTS];
        for d in 0..N {
            commands[d] = if reuse[d] {
                commands[d - 1]
            } else if step_ok {
                let (modal, feedback) = across[d];
                context.damper(&mut dampers[d], &frame.dampers[d], modal, feedback)
            } else {
                context.bad_step(&mut dampers[d])
            };
            if lqg {
                held[d / 2] = held[d / 2] + held_force(&frame.dampers[d], &commands[d]);
            }
        }
        if lqg {
            self.lqg.hold(held);
        }
        commands
    }
}

/// The mean of the finite samples of the two dampers of `truck` (`None` if neither is).
fn truck_mean<T: Real>(samples: [Option<T>; 2]) -> Option<T> {
    match samples.map(|s| s.filter(|v| v.is_finite())) {
        [Some(a), Some(b)] => Some((a + b) * mr_model::real(0.5)),
        [Some(a), None] | [None, Some(a)] => Some(a),
        [None, None] => None,
    }
}

/// One LQG estimator tick on the frame's displacements, body accelerations and bogie
/// accelerations (per truck, the mean of its two dampers): each damper's share of its truck's
/// LQR force, N.
fn lqg_demand<T: Real, const N: usize>(
    estimator: &mut LqgEstimator<T>,
    gains: &LqgGains<T>,
    frame: &Frame<T, N>,
) -> [T; N] {
    let pair = |truck: usize, signal: fn(&DamperSignals<T>) -> Option<T>| {
        truck_mean([signal(&frame.dampers[2 * truck]), signal(&frame.dampers[2 * truck + 1])])
    };
    let y: [Option<T>; LQG_MEASUREMENTS] = [
        pair(0, |s| s.displacement),
        pair(1, |s| s.displacement),
        pair(0, |s| s.body_acceleration),
        pair(1, |s| s.body_acceleration),
        pair(0, |s| s.bogie_acceleration),
        pair(1, |s| s.bogie_acceleration),
    ];
    let truck = estimator.update(gains, &y);
    let half = mr_model::real::<T>(0.5);
    core::array::from_fn(|d| truck[d / 2] * half)
}

/// The force a damper holds over the coming tick, N: the measured force, or without a finite
/// one the force its command is estimated to achieve (0 N if neither is known).
fn held_force<T: Real>(signals: &DamperSignals<T>, command: &DamperCommand<T>) -> T {
    signals
        .force
        .filter(|f| f.is_finite())
        .or(Some(command.achieved_force).filter(|f| f.is_finite()))
        .unwrap_or(T::zero())
}

/// What every damper of one tick shares.
struct TickContext<'a, T> {
    config: &'a ControllerConfig<T>,
    required: RequiredSignals,
    coefficients: &'a DifferentiatorCoefficients<T>,
    dt: T,
}

impl<T: Real> TickContext<'_, T> {
    fn debounce(&self) -> Debounce {
        let fs = &self.config.fail_safe;
        Debounce { fault_ticks: fs.fault_ticks, recovery_ticks: fs.recovery_ticks }
    }

    /// `dt` unusable: no signal can be checked or filtered; every damper goes safe.
    fn bad_step(&self, memory: &mut DamperMemory<T>) -> DamperCommand<T> {
        let faults = DamperFaults { step: true, ..DamperFaults::default() };
        self.safe(memory, faults, None)
    }

    /// The safe current, bypassing the current dynamics; the achieved force is estimated when
    /// the state is known.
    fn safe(
        &self,
        memory: &mut DamperMemory<T>,
        faults: DamperFaults,
        state: Option<TrackingState<T>>,
    ) -> DamperCommand<T> {
        let current = self.config.fail_safe.safe_current;
        memory.dynamics.force(current);
        memory.applied_current = current;
        self.safe_command(faults, state)
    }

    /// The command of [`TickContext::safe`], without touching any memory.
    fn safe_command(
        &self,
        faults: DamperFaults,
        state: Option<TrackingState<T>>,
    ) -> DamperCommand<T> {
        let nan = T::nan();
        let current = self.config.fail_safe.safe_current;
        let (achieved_force, estimate) = match state {
            Some(s) => (
                QuadraticInCurrent::at(
                    &self.config.damper,
                    s.internal_velocity,
                    s.velocity_amplitude,
                )
                .force(current),
                estimate(&s),
            ),
            None => (
                nan,
                DamperEstimate {
                    relative_velocity: nan,
                    velocity_amplitude: nan,
                    internal_velocity: nan,
                },
            ),
        };
        DamperCommand {
            current,
            requested_current: current,
            desired_force: nan,
            achieved_force,
            clipped: false,
            saturation: Saturation::None,
            mode: DamperMode::SafeCurrent,
            faults,
            estimate,
        }
    }

    fn check(
        &self,
        validator: &mut SignalValidator<T>,
        limits: &crate::SignalLimits<T>,
        needed: bool,
        sample: Option<T>,
    ) -> Validated<T> {
        if needed {
            validator.check(limits, self.debounce(), self.dt, sample)
        } else {
            Validated::unchecked()
        }
    }

    #[inline(always)]
    fn damper(
        &self,
        memory: &mut DamperMemory<T>,
        signals: &DamperSignals<T>,
        modal_velocity: [T; 2],
        state_feedback_force: T,
    ) -> DamperCommand<T> {
        let config = self.config;
        let params = &config.damper;
        let limits = &config.fail_safe;
        let sensing = &config.sensing;
        let dt = self.dt;
        let uses_force_sensor = sensing.state_source == StateSource::ForceSensor;

        let x = self.check(
            &mut memory.displacement_check,
            &limits.displacement,
            true,
            signals.displacement,
        );
        let f =
            self.check(&mut memory.force_check, &limits.force, uses_force_sensor, signals.force);
        let body_velocity = self.check(
            &mut memory.body_velocity_check,
            &limits.body_velocity,
            self.required.body_velocity,
            signals.body_velocity,
        );
        let body_acceleration = self.check(
            &mut memory.body_acceleration_check,
            &limits.body_acceleration,
            self.required.body_acceleration,
            signals.body_acceleration,
        );
        let bogie_velocity = self.check(
            &mut memory.bogie_velocity_check,
            &limits.bogie_velocity,
            self.required.bogie_velocity,
            signals.bogie_velocity,
        );
        let bogie_acceleration = self.check(
            &mut memory.bogie_acceleration_check,
            &limits.bogie_acceleration,
            self.required.bogie_acceleration,
            signals.bogie_acceleration,
        );
        let faults = DamperFaults {
            displacement: x.flags,
            force: f.flags,
            body_velocity: body_velocity.flags,
            body_acceleration: body_acceleration.flags,
            bogie_velocity: bogie_velocity.flags,
            bogie_acceleration: bogie_acceleration.flags,
            step: false,
        };

        // Displacement: without it there is neither v nor an observer.
        let Some(displacement) = x.value else {
            memory.displacement_filter.reset();
            memory.estimator.invalidate_model();
            memory.estimator.restart_force_filter();
            return self.safe(memory, faults, None);
        };
        let d = memory.displacement_filter.update(self.coefficients, displacement);
        let raw_amplitude = velocity_amplitude(d.value, d.rate, d.second);
        let vm = match sensing.amplitude_hold_s {
            Some(tau) => {
                raw_amplitude.max(memory.velocity_amplitude * (T::one() - dt / tau).max(T::zero()))
            }
            None => raw_amplitude,
        };
        memory.velocity_amplitude = vm;

        // Internal state: force sensor, observer takeover, or observer by configuration.
        let mut mode = DamperMode::ForceFeedback;
        let internal_velocity = if uses_force_sensor && f.usable {
            f.value.map(|force| {
                memory.estimator.update_from_force(params, self.coefficients, displacement, force)
            })
        } else {
            if uses_force_sensor {
                match f.value {
                    Some(force) => {
                        memory.estimator.warm_up(params, self.coefficients, displacement, force)
                    }
                    None => memory.estimator.restart_force_filter(),
                }
                mode = DamperMode::ObserverTakeover;
            } else {
                mode = DamperMode::Observer;
            }
            if uses_force_sensor && !sensing.observer_fallback {
                None
            } else {
                memory
                    .estimator
                    .update_from_model(params, displacement, memory.applied_current, vm, dt)
                    .ok()
            }
        };
        let internal_velocity = match (internal_velocity, sensing.internal_velocity) {
            (Some(present), InternalVelocity::Present) => Some(present),
            (Some(_), InternalVelocity::Predicted) => memory
                .estimator
                .predict(params, displacement + d.rate * dt, memory.applied_current, vm, dt)
                .ok(),
            (None, _) => None,
        };
        let Some(internal_velocity) = internal_velocity else {
            return self.safe(memory, faults, None);
        };
        let state =
            TrackingState { relative_velocity: d.rate, internal_velocity, velocity_amplitude: vm };

        // The law's own signals (usable implies a value; unneeded ones are unchecked and read 0).
        let required = self.required;
        let law_signals_usable = (!required.body_velocity || body_velocity.usable)
            && (!required.body_acceleration || body_acceleration.usable)
            && (!required.bogie_velocity || bogie_velocity.usable)
            && (!required.bogie_acceleration || bogie_acceleration.usable);
        if !(x.usable && law_signals_usable) {
            return self.safe(memory, faults, Some(state));
        }

        let inputs = LawInputs {
            relative_displacement: displacement,
            relative_velocity: d.rate,
            body_velocity: body_velocity.value.unwrap_or(T::zero()),
            body_acceleration: body_acceleration.value.unwrap_or(T::zero()),
            bogie_velocity: bogie_velocity.value.unwrap_or(T::zero()),
            modal_velocity,
            state_feedback_force,
        };
        let tracked = track_force(params, config.law.demand(&inputs), &state);
        let current = memory.dynamics.apply(&config.current_dynamics, tracked.current, dt);
        memory.applied_current = current;
        let achieved_force = if current == tracked.current {
            tracked.force
        } else {
            QuadraticInCurrent::at(params, internal_velocity, vm).force(current)
        };
        DamperCommand {
            current,
            requested_current: tracked.current,
            desired_force: tracked.desired_force,
            achieved_force,
            clipped: tracked.clipped,
            saturation: tracked.saturation,
            mode,
            faults,
            estimate: estimate(&state),
        }
    }
}

/// The integrator corner of a law, Hz (the modal skyhook's; any positive value for the others).
fn corner_hz<T: Real>(law: &LawConfig<T>) -> T {
    match law {
        LawConfig::ModalSkyhook(g) => g.corner_hz,
        _ => T::one(),
    }
}

fn estimate<T: Copy>(state: &TrackingState<T>) -> DamperEstimate<T> {
    DamperEstimate {
        relative_velocity: state.relative_velocity,
        velocity_amplitude: state.velocity_amplitude,
        internal_velocity: state.internal_velocity,
    }
}
