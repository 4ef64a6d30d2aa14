//! Linear running stability (`docs/physics.md` §9): the 15-DOF vehicle with linear Kalker creep
//! linearised at a speed, its modes (frequency, damping ratio, dominant DOFs), the linear
//! critical speed by bisection and root-locus data.
//!
//! The system matrix is the central-difference Jacobian of the plant's own state derivative
//! ([`crate::lateral::LateralVehicle::state_derivative`]) — no second copy of the equations.
//! With saturation and flange switched off the creep model is linear, so the difference quotient
//! is exact up to rounding.

mod critical;
mod jacobian;
mod modes;
mod nonlinear;
#[cfg(test)]
mod tests;
mod vehicle;

pub use critical::{Probe, critical_speed, critical_speed_probing};
pub use jacobian::jacobian;
pub use modes::{Mode, modes, spectral_abscissa};
use modes::{eigenvalues_least_damped_first, largest_real_part, named_modes};
pub use nonlinear::{KinkRun, nonlinear_critical_speed};
pub use vehicle::{LinearDampers, LinearVehicle, MODE_NAMES, SpeedPoint, Sweep};
