//! What the closed loop needs of a plant with `N` lateral dampers: the damper motion it shows
//! the sensors and the damper models, and one step with the damper forces held or with an ideal
//! force law evaluated at every integration stage.

use controller::{DamperSignals, LawConfig, LawInputs, modal_velocities};

/// The motion across one damper and of the two bodies it joins, at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DamperMotion {
    /// Relative displacement across the damper `x_rel` (body minus bogie), m.
    pub displacement: f64,
    /// Relative velocity `v = ẋ_s − ẋ_u`, m/s.
    pub velocity: f64,
    /// Absolute body velocity `ẋ_s` at the damper, m/s.
    pub body_velocity: f64,
    /// Absolute bogie (unsprung) velocity `ẋ_u` at the damper, m/s.
    pub bogie_velocity: f64,
}

impl DamperMotion {
    /// The inputs of a force law for this motion and a body acceleration (m/s²); the modal
    /// velocities are those of one damper alone (`[ẋ_s, 0]`: [`IdealLaw::forces`] forms them
    /// over all dampers).
    #[inline(always)]
    pub fn law_inputs(&self, body_acceleration: f64) -> LawInputs<f64> {
        LawInputs {
            relative_displacement: self.displacement,
            relative_velocity: self.velocity,
            body_velocity: self.body_velocity,
            body_acceleration,
            bogie_velocity: self.bogie_velocity,
            modal_velocity: [self.body_velocity, 0.0],
            state_feedback_force: 0.0,
        }
    }
}

/// The damper forces of one plant step.
#[derive(Clone, Copy, Debug)]
pub enum DamperForces<'a, const N: usize> {
    /// Held over the step (zero-order hold of a sampled controller or of the MR dampers' own
    /// output), N, positive resisting positive relative velocity (`docs/physics.md` §3).
    Held(&'a [f64; N]),
    /// An ideal actuator realising a force law at every integration stage (fully active, or
    /// clipped to the dissipative quadrants: [`IdealLaw`]).
    Ideal(&'a IdealLaw),
}

/// A force law realised by an ideal actuator (no damper dynamics, no sampling, no latency: the
/// law sees the true state at every integration stage and a zero body acceleration).
///
/// - fully active (`semi_active = false`): `f = f_law`, the law's unclipped force;
/// - ideal semi-active (`semi_active = true`): `f = f_law` where `f_law · v > 0` (dissipative),
///   else `f = 0` (`docs/physics.md` §12.1). The non-dissipative branch is 0, not an MR
///   damper's passive-off force: the bound belongs to an ideal semi-active device (Karnopp's
///   clipped law), so the gap between it and the MR result is everything the damper adds —
///   yield/pre-yield behaviour, passive-off force, hysteresis and current dynamics.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IdealLaw {
    /// The force law (a law whose demand is a current gives 0 N).
    pub law: LawConfig<f64>,
    /// Whether the force is clipped to the dissipative quadrants.
    pub semi_active: bool,
}

impl IdealLaw {
    /// The actuator forces for the damper motions `motion`, N (positive resisting `v > 0`); a
    /// modal law sees the true modal velocities of the body velocities at the dampers
    /// ([`controller::modal_velocities`]), a state-feedback law (LQG) the force the plant's true
    /// state asks of each damper, `state_feedback` (N; the LQR on the true state).
    #[inline(always)]
    pub fn forces<const N: usize>(
        &self,
        motion: &[DamperMotion; N],
        state_feedback: &[f64; N],
    ) -> [f64; N] {
        let modal = match self.law {
            LawConfig::ModalSkyhook(_) => Some(modal_velocities(&motion.map(|m| m.body_velocity))),
            _ => None,
        };
        core::array::from_fn(|d| {
            let mut inputs = motion[d].law_inputs(0.0);
            if let Some(modal) = &modal {
                inputs.modal_velocity = modal[d];
            }
            inputs.state_feedback_force = state_feedback[d];
            let force = self.law.ideal_force(&inputs).unwrap_or(0.0);
            if self.semi_active && force * motion[d].velocity <= 0.0 { 0.0 } else { force }
        })
    }
}

/// A plant of the closed loop with `N` lateral dampers (4 on the 15-DOF vehicle, 1 on the
/// quarter car and the damper rig). It owns its state and its inputs (track, prescribed motion);
/// [`crate::simulation::ClosedLoop`] owns the sampled-data contract around it.
pub trait Plant<const N: usize> {
    /// The integrated state (positions and velocities).
    type State: Copy;
    /// What one step reports, evaluated at the step start (accelerations, applied forces).
    type Outputs: Copy;

    /// The state now.
    fn state(&self) -> &Self::State;

    /// The motion across each damper at the current state.
    fn damper_motion(&self) -> [DamperMotion; N];

    /// Advances the state over `[t, t + dt]` (s) with the damper forces `forces` and returns the
    /// outputs at the step start.
    fn step(&mut self, t: f64, dt: f64, forces: DamperForces<'_, N>) -> Self::Outputs;

    /// Whether every state variable is finite (a diverged run stops with an error).
    fn is_finite(&self) -> bool;

    /// The absolute body acceleration at each damper at the start of a step, m/s²: what the
    /// body accelerometers of the next control tick read (one plant step of latency).
    fn body_acceleration(&self, outputs: &Self::Outputs) -> [f64; N];

    /// The absolute bogie (unsprung, truck-frame) acceleration at each damper at the start of a
    /// step, m/s²: what the bogie accelerometers of the next control tick read (the same one
    /// plant step of latency as the body's).
    fn bogie_acceleration(&self, outputs: &Self::Outputs) -> [f64; N];

    /// The velocity amplitude `vm` (m/s, `docs/physics.md` §1) each damper model sees over the
    /// step just taken, from the motion at its start and its outputs.
    fn velocity_amplitude(&self, start: &[DamperMotion; N], outputs: &Self::Outputs) -> [f64; N];

    /// The force each damper exerted at the step start, N (the plant's own hydraulic dampers,
    /// the held forces, or the ideal law's).
    fn damper_forces(&self, start: &[DamperMotion; N], outputs: &Self::Outputs) -> [f64; N];

    /// The true sensor signals of each damper at the control instant, before noise: every signal
    /// the plant can measure (`None` where it cannot). The loop fills in the measured force.
    #[inline(always)]
    fn sensors(
        &self,
        motion: &[DamperMotion; N],
        body_acceleration: &[f64; N],
        bogie_acceleration: &[f64; N],
    ) -> [DamperSignals<f64>; N] {
        core::array::from_fn(|d| DamperSignals {
            displacement: Some(motion[d].displacement),
            force: None,
            body_velocity: Some(motion[d].body_velocity),
            body_acceleration: Some(body_acceleration[d]),
            bogie_velocity: Some(motion[d].bogie_velocity),
            bogie_acceleration: Some(bogie_acceleration[d]),
        })
    }
}
