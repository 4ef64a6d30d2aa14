//! Where the currents come from: the in-process controller, or an external one (HIL).

use controller::{Controller, Frame};

use super::SimulationError;

/// What the simulator needs back from a controller for one damper and tick.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DamperCurrent {
    /// Coil current to apply until the next tick, A.
    pub current: f64,
    /// The law's desired force, N (NaN when the damper is on its safe current).
    pub desired_force: f64,
    /// Whether a non-dissipative demand was clipped to passive-off.
    pub clipped: bool,
}

/// A source of damper commands for one control tick of a four-damper vehicle: the controller
/// crate in process, or a remote ECU in lock-step (hardware in the loop).
pub trait DamperController {
    /// The commands for the measurements of this tick.
    fn tick(&mut self, frame: &Frame<f64, 4>) -> Result<[DamperCurrent; 4], SimulationError>;
}

impl DamperController for Controller<f64, 4> {
    #[inline]
    fn tick(&mut self, frame: &Frame<f64, 4>) -> Result<[DamperCurrent; 4], SimulationError> {
        Ok(Controller::tick(self, frame).map(|c| DamperCurrent {
            current: c.current,
            desired_force: c.desired_force,
            clipped: c.clipped,
        }))
    }
}
