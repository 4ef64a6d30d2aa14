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

/// A source of damper commands for one control tick of a plant with `N` dampers: the controller
/// crate in process, or a remote ECU in lock-step (hardware in the loop).
pub trait DamperController<const N: usize> {
    /// The commands for the measurements of this tick.
    fn tick(&mut self, frame: &Frame<f64, N>) -> Result<[DamperCurrent; N], SimulationError>;
}

impl<const N: usize> DamperController<N> for Controller<f64, N> {
    // One out-of-line tick for every closed loop: inlined, each loop (record kept or summary
    // only, each contact) got its own copy of the ~2000-instruction tick, and the copy inside the
    // summary-only loop came out 5 M instructions per 30 s run dearer (callgrind,
    // scripts/callgrind-closed-loop.sh); the call costs 30 000 calls of a few instructions.
    #[inline(never)]
    fn tick(&mut self, frame: &Frame<f64, N>) -> Result<[DamperCurrent; N], SimulationError> {
        Ok(Controller::tick(self, frame).map(|c| DamperCurrent {
            current: c.current,
            desired_force: c.desired_force,
            clipped: c.clipped,
        }))
    }
}

impl<C: DamperController<N>, const N: usize> DamperController<N> for &mut C {
    #[inline]
    fn tick(&mut self, frame: &Frame<f64, N>) -> Result<[DamperCurrent; N], SimulationError> {
        (**self).tick(frame)
    }
}
