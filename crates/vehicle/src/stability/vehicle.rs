//! The 15-DOF vehicle with linear creep, linearised at a speed (`docs/physics.md` §9).

use controller::LawConfig;
use mr_model::Coefficients;
use nalgebra::DMatrix;
use serde::Serialize;

use super::{
    Mode, Probe, critical_speed, critical_speed_probing, eigenvalues_least_damped_first, jacobian,
    largest_real_part, modes, named_modes, spectral_abscissa,
};
use crate::contact::WheelsetContact;
use crate::lateral::{DOFS, LateralState, LateralVehicle, STATE_LEN, SecondaryLateralDampers, dof};
use crate::simulation::vehicle_plant::{law_inputs, truck_of};
use crate::simulation::{SimulationConfig, SimulationError};

/// The lateral secondary dampers of the linear model.
#[derive(Clone, Copy, Debug, PartialEq)]
#[allow(clippy::large_enum_variant)] // a choice made once per analysis (the LQG law is large)
pub enum LinearDampers {
    /// The passive hydraulic dampers `c_sy`.
    Hydraulic,
    /// MR dampers at a constant current, linearised as the pre-yield stiffness `k` in series
    /// with the equivalent viscous damping at a velocity amplitude `v_m` (harmonic balance of
    /// the yield force): `c_eq = c(i, v_m) + 4 f_c(i) / (π v_m)`. A Maxwell element: one internal
    /// state `y_d` per damper, `f = k (Δ − y_d)`, `ẏ_d = f / c_eq` (the offset `f0` is a constant
    /// force and drops out of the linear model).
    MrConstantCurrent {
        /// Coil current, A.
        current: f64,
        /// Velocity amplitude `v_m` of the linearisation, m/s (> 0).
        velocity_amplitude: f64,
    },
    /// Ideal actuators realising a linear force law (viscous, skyhook, groundhook, NSV; not the
    /// friction of NSF).
    Active(LawConfig<f64>),
}

/// The linearised vehicle: the configuration's vehicle, creep contact (saturation and flange
/// off: the linear theory) and dampers.
#[derive(Clone, Debug)]
pub struct LinearVehicle {
    config: SimulationConfig,
    dampers: LinearDampers,
    /// `(k, c_eq)` of the Maxwell element with MR dampers.
    maxwell: Option<(f64, f64)>,
}

/// Names of the state components the modes are named by (the 15 positions).
pub const MODE_NAMES: [&str; DOFS] = dof::NAMES;

impl LinearVehicle {
    /// Validates the configuration (vehicle, creep, damper model) and the damper choice.
    pub fn new(config: &SimulationConfig, dampers: LinearDampers) -> Result<Self, SimulationError> {
        config.vehicle.validate().map_err(SimulationError::Plant)?;
        config.creep.validate().map_err(SimulationError::Plant)?;
        let maxwell = match dampers {
            LinearDampers::MrConstantCurrent { current, velocity_amplitude } => {
                config.damper.validate().map_err(SimulationError::Damper)?;
                if !(current.is_finite() && (0.0..=config.damper.current_max).contains(&current)) {
                    return Err(SimulationError::invalid("current", current, "in [0, i_max] A"));
                }
                if !(velocity_amplitude.is_finite() && velocity_amplitude > 0.0) {
                    return Err(SimulationError::invalid(
                        "velocity_amplitude",
                        velocity_amplitude,
                        "finite and > 0 m/s",
                    ));
                }
                let c = Coefficients::at(&config.damper, current, velocity_amplitude);
                let equivalent =
                    c.damping + 4.0 * c.yield_force / (core::f64::consts::PI * velocity_amplitude);
                Some((config.damper.stiffness, equivalent))
            }
            LinearDampers::Active(law) => {
                if !matches!(
                    law,
                    LawConfig::Viscous(_)
                        | LawConfig::Skyhook(_)
                        | LawConfig::Groundhook(_)
                        | LawConfig::Nsv(_)
                ) {
                    return Err(SimulationError::NotAForceLaw);
                }
                None
            }
            LinearDampers::Hydraulic => None,
        };
        Ok(Self { config: config.clone(), dampers, maxwell })
    }

    /// Length of the first-order state: 30, plus 4 damper states with MR dampers.
    pub fn state_len(&self) -> usize {
        STATE_LEN + if self.maxwell.is_some() { 4 } else { 0 }
    }

    pub(super) fn plant(
        &self,
        speed: f64,
    ) -> Result<LateralVehicle<WheelsetContact>, SimulationError> {
        let fitted = match self.dampers {
            LinearDampers::Hydraulic => SecondaryLateralDampers::Hydraulic,
            _ => SecondaryLateralDampers::External,
        };
        let contact = self
            .config
            .creep
            .linear()
            .contact(&self.config.vehicle, speed)
            .map_err(SimulationError::Plant)?;
        Ok(LateralVehicle::new(self.config.vehicle, fitted)
            .map_err(SimulationError::Plant)?
            .with_wheel_rail(contact))
    }

    /// `ẋ` of the linear model on straight ideal track, written into `dx`.
    pub(super) fn derivative(
        &self,
        plant: &LateralVehicle<WheelsetContact>,
        x: &[f64],
        dx: &mut [f64],
    ) {
        let mut state = LateralState::default();
        state.0.copy_from_slice(&x[..STATE_LEN]);
        let kinematics = plant.secondary_kinematics(&state);
        let forces: [f64; 4] = match (self.dampers, self.maxwell) {
            (LinearDampers::Active(law), _) => core::array::from_fn(|d| {
                law.ideal_force(&law_inputs(&kinematics, truck_of(d), 0.0)).unwrap_or(0.0)
            }),
            (_, Some((k, _))) => core::array::from_fn(|d| {
                k * (kinematics.displacement[truck_of(d)] - x[STATE_LEN + d])
            }),
            _ => [0.0; 4],
        };
        dx[..STATE_LEN].copy_from_slice(&plant.state_derivative(&state, &[[0.0; 2]; 4], &forces));
        if let Some((_, c)) = self.maxwell {
            for d in 0..4 {
                dx[STATE_LEN + d] = forces[d] / c;
            }
        }
    }

    /// The system matrix `A` at `speed` (m/s): central-difference Jacobian of the plant's own
    /// derivative at the centred state (exact for the linear model up to rounding).
    pub fn matrix(&self, speed: f64) -> Result<DMatrix<f64>, SimulationError> {
        let plant = self.plant(speed)?;
        let n = self.state_len();
        Ok(jacobian(n, &vec![0.0; n], 1e-6, |x, dx| self.derivative(&plant, x, dx)))
    }

    /// The modes at `speed` (m/s), least damped first.
    pub fn modes(&self, speed: f64) -> Result<Vec<Mode>, SimulationError> {
        Ok(modes(&self.matrix(speed)?, &MODE_NAMES))
    }

    /// The linear critical speed (m/s) over `speeds` (ascending), bisected to `tolerance` (m/s).
    pub fn critical_speed(
        &self,
        speeds: &[f64],
        tolerance: f64,
    ) -> Result<Option<f64>, SimulationError> {
        critical_speed(speeds, tolerance, |v| Ok(spectral_abscissa(&self.matrix(v)?)))
    }

    /// Modes, root locus and critical speed over `speeds` (m/s, ascending; critical speed to
    /// 0.1 km/h). Each speed's eigenvalues are computed once: they give its root locus, its
    /// least-damped modes (eigenvectors only for those) and the sign the critical-speed search
    /// tests at the grid speeds; only the bisection's speeds between two grid points are solved
    /// again.
    pub fn sweep(&self, speeds: &[f64], least_damped: usize) -> Result<Sweep, SimulationError> {
        let mut points = Vec::with_capacity(speeds.len());
        let mut abscissae = Vec::with_capacity(speeds.len());
        for &speed in speeds {
            let a = self.matrix(speed)?;
            let eigenvalues = eigenvalues_least_damped_first(&a);
            abscissae.push(largest_real_part(&eigenvalues));
            let shown = &eigenvalues[..least_damped.min(eigenvalues.len())];
            points.push(SpeedPoint {
                speed_m_s: speed,
                least_damped: named_modes(&a, shown, &MODE_NAMES),
                root_locus: eigenvalues.iter().map(|l| [l.re, l.im]).collect(),
            });
        }
        let critical_speed_m_s = critical_speed_probing(speeds, 0.1 / 3.6, |probe| match probe {
            Probe::Grid(k, _) => Ok::<_, SimulationError>(abscissae[k]),
            Probe::Between(v) => Ok(spectral_abscissa(&self.matrix(v)?)),
        })?;
        Ok(Sweep { points, critical_speed_m_s })
    }
}

/// The linear stability of a vehicle over speeds.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Sweep {
    /// Per speed.
    pub points: Vec<SpeedPoint>,
    /// The linear critical speed, m/s (`None`: stable over the whole range).
    pub critical_speed_m_s: Option<f64>,
}

/// The modes at one speed.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SpeedPoint {
    /// Speed, m/s.
    pub speed_m_s: f64,
    /// The least-damped modes.
    pub least_damped: Vec<Mode>,
    /// Every eigenvalue `[Re, Im ≥ 0]` (1/s, rad/s): the root locus over the speeds.
    pub root_locus: Vec<[f64; 2]>,
}
