//! The offline design of the clipped-optimal LQG law (`docs/physics.md` §13): a reduced-order
//! model of the 15-DOF vehicle (car body and trucks, the wheelsets held on the track), the LQR
//! and Kalman-filter Riccati solutions at the controller tick, and the controller crate's
//! [`controller::LqgGains`] that the no_std tick runs.

mod design;
mod riccati;

pub use design::{
    DESIGN_DOFS, DesignDofs, DesignModel, Discrete, LqgDesign, LqgError, LqgWeights, design,
    design_on, design_state,
};
pub use riccati::{RiccatiError, dare, kalman, lyapunov};
