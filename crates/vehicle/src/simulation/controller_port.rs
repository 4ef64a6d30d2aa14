//! Where the currents come from: the in-process controller, or an external one (HIL).

use controller::{Controller, DamperCommand, Frame};

use super::SimulationError;

/// A source of damper commands for one control tick of a four-damper vehicle: the controller
/// crate in process, or a remote ECU in lock-step (hardware in the loop).
pub trait DamperController {
    /// The commands for the measurements of this tick.
    fn tick(&mut self, frame: &Frame<f64, 4>) -> Result<[DamperCommand<f64>; 4], SimulationError>;
}

impl DamperController for Controller<f64, 4> {
    #[inline]
    fn tick(&mut self, frame: &Frame<f64, 4>) -> Result<[DamperCommand<f64>; 4], SimulationError> {
        Ok(Controller::tick(self, frame))
    }
}
