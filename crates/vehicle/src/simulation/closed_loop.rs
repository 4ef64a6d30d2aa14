//! The one closed loop: a [`Plant`], its lateral dampers and what drives them, stepped on a fixed
//! time grid under the sampled-data contract of `docs/physics.md` §5:
//!
//! - at every control instant (`n % steps_per_tick == 0`) the sensors are sampled from the plant
//!   (with optional seeded noise and constant bias) and the controller answers with one current
//!   per damper;
//! - the currents are held until the next tick (zero-order hold);
//! - the plant takes one step with the damper forces held (or with an ideal law evaluated at
//!   every stage), then each MR damper model is advanced over the same step with the damper
//!   displacement at the step end and the held current; its force is held over the next step
//!   (explicit coupling, first order in `dt`);
//! - a non-finite plant state stops the run with [`SimulationError::Diverged`].

use controller::{DamperSignals, Frame, LawConfig};
use mr_model::{DamperInput, DamperModel, velocity_amplitude};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::mr_dampers::PlantDampers;
use super::plant::{DamperForces, DamperMotion, IdealLaw, Plant};
use super::{DamperController, SensorBias, SensorNoise, SimulationError, TimeGrid};

/// What drives the lateral dampers of a [`ClosedLoop`].
pub enum Actuation<C> {
    /// The plant's own passive dampers (hydraulic): no external force, no controller.
    Passive,
    /// Ideal force actuators realising a force law exactly (the fully active reference).
    Ideal(LawConfig<f64>),
    /// Ideal semi-active dampers: the law's force where it is dissipative (`f · v > 0`), else
    /// 0 N, with no damper dynamics (the semi-active bound; [`IdealLaw`]).
    IdealSemiActive(LawConfig<f64>),
    /// MR dampers (the plant's damper model) and the controller that commands them.
    Mr {
        /// The source of the currents: the controller crate, or an ECU over HIL.
        controller: C,
        /// The damper model in the plant (may differ from the controller's own VEP copy: a
        /// Bouc–Wen plant measures the controller's robustness to model error).
        damper: DamperModel<f64>,
        /// Sensor noise added at the control instants (validated when the loop runs).
        noise: SensorNoise,
        /// Constant sensor bias added at the control instants (validated for the plant's `N`
        /// dampers when the loop runs).
        bias: SensorBias,
    },
}

/// One plant step as the loop saw it, handed to an [`Observer`] (e.g. a recorder) after the
/// step: everything at the step start.
pub struct StepView<'a, P: Plant<N>, const N: usize> {
    /// The plant's outputs at the step start.
    pub outputs: &'a P::Outputs,
    /// The damper motion at the step start.
    pub motion: &'a [DamperMotion; N],
    /// The force each damper exerted, N.
    pub force: &'a [f64; N],
    /// The held coil currents, A (0 without MR dampers).
    pub current: &'a [f64; N],
    /// The law's desired forces, N (= `force` without MR dampers; NaN on the safe current).
    pub desired_force: &'a [f64; N],
}

/// Receives every step of a run (records, online statistics, streams to disk).
pub trait Observer<P: Plant<N>, const N: usize> {
    /// Called before each plant step with its start time (s) and the state then.
    fn begin_step(&mut self, time: f64, state: &P::State);
    /// Called after each plant step (the one [`Observer::begin_step`] announced).
    fn end_step(&mut self, step: &StepView<'_, P, N>);

    /// Whether the run goes on, asked every [`INTERRUPT_STEPS`] steps (e.g. false after a user's
    /// Ctrl-C); a run told to stop ends with [`SimulationError::Interrupted`].
    fn keep_going(&mut self) -> bool {
        true
    }
}

/// How often (plant steps) a run asks its observer whether to go on: 256 steps of 1 ms are well
/// under a millisecond of wall time.
pub const INTERRUPT_STEPS: usize = 256;

/// What a finished loop counted.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LoopStats {
    /// Control ticks run.
    pub ticks: usize,
    /// Fraction of damper ticks whose non-dissipative demand was clipped to passive-off.
    pub clipped_fraction: f64,
}

/// A built, validated closed loop: run it once with [`ClosedLoop::run`].
pub struct ClosedLoop<P, C, const N: usize> {
    plant: P,
    actuation: Actuation<C>,
    grid: TimeGrid,
}

/// The six signals of one damper's sample, in the fixed order of the noise draws and of
/// [`SensorBias::of_damper`]: displacement, force, body velocity, body acceleration, bogie
/// velocity, bogie acceleration.
#[inline(always)]
fn signals_mut(signals: &mut DamperSignals<f64>) -> [&mut Option<f64>; 6] {
    [
        &mut signals.displacement,
        &mut signals.force,
        &mut signals.body_velocity,
        &mut signals.body_acceleration,
        &mut signals.bogie_velocity,
        &mut signals.bogie_acceleration,
    ]
}

/// The six signals' values of a damper from the five sensor fields of [`SensorNoise`] and
/// [`SensorBias`], in the [`signals_mut`] order: one velocity value serves both velocity
/// sensors (body and bogie).
#[inline(always)]
pub(super) fn per_signal<T: Copy>(
    displacement: T,
    force: T,
    velocity: T,
    acceleration: T,
    bogie_acceleration: T,
) -> [T; 6] {
    [displacement, force, velocity, acceleration, velocity, bogie_acceleration]
}

/// What the sensors add to the true signals of `N` dampers: seeded Gaussian noise (Box–Muller;
/// nothing drawn where a deviation is 0) and a constant bias per damper and signal.
struct SensorErrors<const N: usize> {
    rng: ChaCha8Rng,
    /// Standard deviation of each signal ([`signals_mut`] order), the same on every damper.
    deviation: [f64; 6],
    /// Bias of each damper's signals ([`signals_mut`] order).
    bias: [[f64; 6]; N],
    /// Every deviation and every bias is 0 (the default): no per-signal work.
    silent: bool,
}

impl<const N: usize> SensorErrors<N> {
    /// The errors of `noise` and `bias`, both checked here (the bias for `N` dampers): every
    /// plant's loop takes them through this one check.
    fn new(noise: SensorNoise, bias: &SensorBias) -> Result<Self, SimulationError> {
        noise.validate()?;
        bias.validate(N)?;
        let deviation = per_signal(
            noise.displacement_m,
            noise.force_n,
            noise.velocity_m_s,
            noise.acceleration_m_s2,
            noise.bogie_acceleration_m_s2,
        );
        let silent = deviation.iter().all(|&d| d == 0.0) && bias.is_zero();
        Ok(Self {
            rng: ChaCha8Rng::seed_from_u64(noise.seed),
            deviation,
            bias: core::array::from_fn(|d| bias.of_damper(d)),
            silent,
        })
    }

    /// One draw of a zero-mean Gaussian with standard deviation `deviation`.
    #[inline(always)]
    fn gaussian(&mut self, deviation: f64) -> f64 {
        let u1: f64 = 1.0 - self.rng.random::<f64>();
        let u2: f64 = self.rng.random::<f64>();
        deviation * (-2.0 * u1.ln()).sqrt() * (core::f64::consts::TAU * u2).cos()
    }

    /// Fills in each damper's measured force (`force`, N) and adds the errors to every signal
    /// present: per damper its noise where the deviation is not 0, then its bias where that is
    /// not 0, in the [`signals_mut`] order, so that a seed gives the same draws on every plant
    /// and with any bias. A signal without noise or bias is left exactly as sampled (not even
    /// `+ 0.0`, which would turn −0.0 into +0.0).
    #[inline(always)]
    fn sample(&mut self, dampers: &mut [DamperSignals<f64>; N], force: &[f64; N]) {
        for (signals, force) in dampers.iter_mut().zip(force) {
            signals.force = Some(*force);
        }
        if self.silent {
            return;
        }
        for (d, signals) in dampers.iter_mut().enumerate() {
            let (deviation, bias) = (self.deviation, self.bias[d]);
            for ((signal, deviation), bias) in
                signals_mut(signals).into_iter().zip(deviation).zip(bias)
            {
                if let Some(value) = signal {
                    if deviation != 0.0 {
                        *value += self.gaussian(deviation);
                    }
                    if bias != 0.0 {
                        *value += bias;
                    }
                }
            }
        }
    }
}

impl<P: Plant<N>, C: DamperController<N>, const N: usize> ClosedLoop<P, C, N> {
    /// A loop over `grid` (already validated) of `plant` driven by `actuation`.
    pub fn new(plant: P, actuation: Actuation<C>, grid: TimeGrid) -> Self {
        Self { plant, actuation, grid }
    }

    /// The time grid.
    pub fn grid(&self) -> TimeGrid {
        self.grid
    }

    /// The plant (e.g. to read its final state after [`ClosedLoop::run`]).
    pub fn plant(&self) -> &P {
        &self.plant
    }

    /// Runs the whole grid, handing every step to `observer`.
    pub fn run(
        &mut self,
        observer: &mut impl Observer<P, N>,
    ) -> Result<LoopStats, SimulationError> {
        let TimeGrid { steps, steps_per_tick, dt } = self.grid;
        let tick_dt = dt * steps_per_tick as f64;
        let plant = &mut self.plant;
        let (mut controller, damper, mut sensor_errors, ideal) = match &mut self.actuation {
            Actuation::Mr { controller, damper, noise, bias } => {
                (Some(controller), Some(*damper), Some(SensorErrors::<N>::new(*noise, bias)?), None)
            }
            Actuation::Ideal(law) => {
                (None, None, None, Some(IdealLaw { law: *law, semi_active: false }))
            }
            Actuation::IdealSemiActive(law) => {
                (None, None, None, Some(IdealLaw { law: *law, semi_active: true }))
            }
            Actuation::Passive => (None, None, None, None),
        };
        // The damper motion at the start of each step (the end of the previous one).
        let mut motion = plant.damper_motion();
        let displacement = motion.map(|m| m.displacement);
        let mut dampers = damper.map(|model| PlantDampers::at_rest(&model, displacement));
        let mut damper_force = match &damper {
            Some(model) => displacement.map(|x| model.force_at_rest(x)),
            None => [0.0; N],
        };
        let mut current = [0.0; N];
        let mut desired_force = [0.0; N];
        let mut clipped_ticks = 0usize;
        let mut ticks = 0usize;
        let mut body_acceleration = [0.0; N];
        let mut bogie_acceleration = [0.0; N];

        for n in 0..steps {
            let t = n as f64 * dt;
            if n % INTERRUPT_STEPS == 0 && !observer.keep_going() {
                return Err(SimulationError::Interrupted { time_s: t });
            }
            if let (Some(controller), Some(errors)) = (&mut controller, &mut sensor_errors)
                && n % steps_per_tick == 0
            {
                // Built in place, not as `Frame::new` overwritten (a copy of every signal per tick).
                let mut frame = Frame {
                    dt: tick_dt,
                    dampers: plant.sensors(&motion, &body_acceleration, &bogie_acceleration),
                };
                errors.sample(&mut frame.dampers, &damper_force);
                let commands = controller.tick(&frame)?;
                ticks += 1;
                for (d, command) in commands.iter().enumerate() {
                    current[d] = command.current;
                    desired_force[d] = command.desired_force;
                    clipped_ticks += usize::from(command.clipped);
                }
            }

            observer.begin_step(t, plant.state());
            let forces = match &ideal {
                Some(law) => DamperForces::Ideal(law),
                None => DamperForces::Held(&damper_force),
            };
            let outputs = plant.step(t, dt, forces);
            if !plant.is_finite() {
                return Err(SimulationError::Diverged { time_s: t + dt });
            }
            body_acceleration = plant.body_acceleration(&outputs);
            bogie_acceleration = plant.bogie_acceleration(&outputs);
            let end = plant.damper_motion();
            let force = plant.damper_forces(&motion, &outputs);

            if let Some(dampers) = &mut dampers {
                // Advance the MR dampers over [t, t + dt] with the held currents.
                let amplitude = plant.velocity_amplitude(&motion, &outputs);
                let inputs: [DamperInput<f64>; N] = core::array::from_fn(|d| DamperInput {
                    displacement: end[d].displacement,
                    current: current[d],
                    velocity_amplitude: amplitude[d],
                });
                damper_force = dampers
                    .step(&inputs, &end.map(|m| m.velocity), dt)
                    .map_err(|_| SimulationError::Diverged { time_s: t + dt })?;
            } else {
                desired_force = force;
            }
            observer.end_step(&StepView {
                outputs: &outputs,
                motion: &motion,
                force: &force,
                current: &current,
                desired_force: &desired_force,
            });
            motion = end;
        }

        let clipped_fraction =
            if ticks > 0 { clipped_ticks as f64 / (N * ticks) as f64 } else { 0.0 };
        Ok(LoopStats { ticks, clipped_fraction })
    }
}

/// `vm` of each damper from the motion at a step start and the relative acceleration there:
/// `sqrt(max(ẋ² − ẍ x, 0))` (`docs/physics.md` §1).
#[inline(always)]
pub(crate) fn damper_velocity_amplitudes<const N: usize>(
    start: &[DamperMotion; N],
    relative_acceleration: &[f64; N],
) -> [f64; N] {
    core::array::from_fn(|d| {
        velocity_amplitude(start[d].displacement, start[d].velocity, relative_acceleration[d])
    })
}
