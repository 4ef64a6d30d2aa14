//! The 15-DOF CRH3 vehicle on a track as a [`Plant`] of the closed loop: four lateral dampers
//! `f_ll, f_lr, f_tl, f_tr` (`docs/physics.md` §5).

use super::plant::{DamperForces, DamperMotion, Plant};
use super::record::{RowSink, WIDTH, offset};
use super::{Observer, StepView};
use controller::{LawConfig, LawInputs, LqgGains};

use crate::lateral::{
    DOFS, LateralOutputs, LateralState, LateralVehicle, SecondaryKinematics,
    SecondaryLateralDampers, StageRails, ThesisSpring, WheelRailContact, WheelsetRails, dof,
};
use crate::track::{Track, WheelsetSpacing};

/// Truck (0 leading, 1 trailing) of damper `d` (ll, lr, tl, tr).
pub(crate) const fn truck_of(damper: usize) -> usize {
    damper / 2
}

/// The motion across the dampers of `truck` (0 leading, 1 trailing) from the secondary
/// kinematics.
#[inline(always)]
pub(crate) fn truck_motion(k: &SecondaryKinematics, truck: usize) -> DamperMotion {
    DamperMotion {
        displacement: k.displacement[truck],
        velocity: k.velocity[truck],
        body_velocity: k.body_velocity[truck],
        bogie_velocity: k.body_velocity[truck] - k.velocity[truck],
    }
}

/// The inputs of a force law at the dampers of `truck` with a body acceleration (m/s²).
#[inline(always)]
pub(crate) fn law_inputs(
    k: &SecondaryKinematics,
    truck: usize,
    body_acceleration: f64,
) -> LawInputs<f64> {
    truck_motion(k, truck).law_inputs(body_acceleration)
}

/// The LQR forces of an LQG design on the true state: each damper's half of its truck's
/// `−K x` of the design state (`docs/physics.md` §13), N.
#[inline(always)]
fn lqr_forces(gains: &LqgGains<f64>, state: &LateralState) -> [f64; 4] {
    let truck = gains.demand(&crate::lqg::design_state(state));
    core::array::from_fn(|d| 0.5 * truck[truck_of(d)])
}

/// The 15-DOF vehicle running at a constant speed over a track, with its state; `W` is its
/// wheel–rail contact (`docs/physics.md` §8).
pub struct VehiclePlant<'t, W = ThesisSpring> {
    vehicle: LateralVehicle<W>,
    state: LateralState,
    track: &'t Track,
    spacing: WheelsetSpacing,
    /// Distance of the leading wheelset along the track at `t = 0`, m.
    lead_start_m: f64,
    speed_m_s: f64,
    /// The rails under the wheelsets at the current step's three stage times.
    rails: StageRails,
    /// Whether `rails` holds a previous step's samples (else the first step samples afresh).
    rails_sampled: bool,
}

impl<'t, W: WheelRailContact> VehiclePlant<'t, W> {
    /// The vehicle at `speed_m_s` (m/s) on `track`, the leading wheelset one vehicle length
    /// into it (so that every wheelset is on the track at `t = 0`), at rest in the static
    /// equilibrium of a lateral damper `preload_n` (N) acting alike in all four dampers (the MR
    /// dampers' offset force `f0`): the air springs deflect by `Δ = −f0 / k_sy`.
    pub fn new(
        vehicle: LateralVehicle<W>,
        track: &'t Track,
        speed_m_s: f64,
        preload_n: f64,
    ) -> Self {
        let params = vehicle.params();
        let spacing = WheelsetSpacing {
            half_truck_spacing_m: params.half_truck_spacing,
            half_wheelbase_m: params.half_wheelbase,
        };
        let mut state = LateralState::default();
        state.set_position(dof::BODY_LATERAL, -preload_n / params.secondary_lateral_stiffness);
        Self {
            vehicle,
            state,
            track,
            spacing,
            lead_start_m: spacing.vehicle_length_m(),
            speed_m_s,
            rails: StageRails::default(),
            rails_sampled: false,
        }
    }

    /// The 15-DOF model.
    pub fn vehicle(&self) -> &LateralVehicle<W> {
        &self.vehicle
    }

    fn kinematics(&self) -> SecondaryKinematics {
        self.vehicle.secondary_kinematics(&self.state)
    }
}

/// The rails under the wheelsets at time `t` (s): the track at the leading wheelset's distance
/// `lead_start + V t` and at the delayed positions of the others.
#[inline(always)]
fn rails_at(
    track: &Track,
    spacing: &WheelsetSpacing,
    lead_start_m: f64,
    speed_m_s: f64,
    t: f64,
) -> WheelsetRails {
    track.lateral_at_wheelsets(lead_start_m + speed_m_s * t, spacing).map(<[f64; 2]>::from)
}

impl<W: WheelRailContact> Plant<4> for VehiclePlant<'_, W> {
    type State = LateralState;
    type Outputs = LateralOutputs;

    fn state(&self) -> &LateralState {
        &self.state
    }

    #[inline(always)]
    fn damper_motion(&self) -> [DamperMotion; 4] {
        let k = self.kinematics();
        core::array::from_fn(|d| truck_motion(&k, truck_of(d)))
    }

    #[inline(always)]
    fn step(&mut self, t: f64, dt: f64, forces: DamperForces<'_, 4>) -> LateralOutputs {
        let (track, spacing, lead, speed) =
            (self.track, &self.spacing, self.lead_start_m, self.speed_m_s);
        let rails = |tau: f64| rails_at(track, spacing, lead, speed, tau);
        if self.rails_sampled {
            self.rails.advance(t, dt, rails);
        } else {
            self.rails = StageRails::sample(t, dt, rails);
            self.rails_sampled = true;
        }
        let vehicle = &self.vehicle;
        match forces {
            DamperForces::Held(forces) => {
                vehicle.step_held(t, &mut self.state, dt, &self.rails, *forces)
            }
            DamperForces::Ideal(law) => {
                vehicle.step(t, &mut self.state, dt, &self.rails, |_, s| {
                    let k = vehicle.secondary_kinematics(s);
                    let feedback = match &law.law {
                        LawConfig::Lqg(g) => lqr_forces(g, s),
                        _ => [0.0; 4],
                    };
                    law.forces(&core::array::from_fn(|d| truck_motion(&k, truck_of(d))), &feedback)
                })
            }
        }
    }

    #[inline(always)]
    fn is_finite(&self) -> bool {
        self.state.0.iter().sum::<f64>().is_finite()
    }

    #[inline(always)]
    fn body_acceleration(&self, outputs: &LateralOutputs) -> [f64; 4] {
        core::array::from_fn(|d| outputs.body_acceleration_at_secondary[truck_of(d)])
    }

    /// The truck lateral acceleration `ÿ_t` of each damper's truck (the truck frame has no roll
    /// in the 15-DOF model, so it is the same at the damper as at the truck centre).
    #[inline(always)]
    fn bogie_acceleration(&self, outputs: &LateralOutputs) -> [f64; 4] {
        core::array::from_fn(|d| outputs.truck_acceleration[truck_of(d)])
    }

    #[inline(always)]
    fn velocity_amplitude(&self, start: &[DamperMotion; 4], outputs: &LateralOutputs) -> [f64; 4] {
        let relative: [f64; 4] = core::array::from_fn(|d| {
            let i = truck_of(d);
            outputs.body_acceleration_at_secondary[i] - outputs.truck_acceleration[i]
        });
        super::closed_loop::damper_velocity_amplitudes(start, &relative)
    }

    #[inline(always)]
    fn damper_forces(&self, start: &[DamperMotion; 4], outputs: &LateralOutputs) -> [f64; 4] {
        match self.vehicle.dampers() {
            SecondaryLateralDampers::Hydraulic => {
                let c = self.vehicle.params().secondary_lateral_damping;
                core::array::from_fn(|d| c * start[d].velocity)
            }
            SecondaryLateralDampers::External => outputs.damper_forces,
        }
    }
}

/// The 15-DOF run as rows of [`super::Column`]s handed to a [`RowSink`].
pub struct VehicleRows<'s, S> {
    row: [f64; WIDTH],
    /// Where the rows go.
    pub sink: S,
    /// Asked now and then whether to stop the run (see [`Observer::keep_going`]).
    stop: &'s dyn Fn() -> bool,
}

impl<'s, S: RowSink> VehicleRows<'s, S> {
    /// Rows into `sink`; the run stops when `stop()` says so.
    pub fn stoppable(sink: S, stop: &'s dyn Fn() -> bool) -> Self {
        Self { row: [0.0; WIDTH], sink, stop }
    }
}

impl<S: RowSink, W: WheelRailContact> Observer<VehiclePlant<'_, W>, 4> for VehicleRows<'_, S> {
    fn keep_going(&mut self) -> bool {
        !(self.stop)()
    }

    #[inline(always)]
    fn begin_step(&mut self, time: f64, state: &LateralState) {
        let row = &mut self.row;
        row[offset::TIME] = time;
        row[offset::POSITION..offset::POSITION + DOFS].copy_from_slice(&state.0[..DOFS]);
    }

    #[inline(always)]
    fn end_step(&mut self, step: &StepView<'_, VehiclePlant<'_, W>, 4>) {
        let row = &mut self.row;
        row[offset::ACCELERATION..offset::ACCELERATION + DOFS]
            .copy_from_slice(&step.outputs.accelerations);
        row[offset::FLOOR..offset::FLOOR + 2].copy_from_slice(&step.outputs.floor_acceleration);
        for d in 0..4 {
            let base = offset::DAMPER + 5 * d;
            let m = &step.motion[d];
            row[base..base + 5].copy_from_slice(&[
                m.displacement,
                m.velocity,
                step.force[d],
                step.current[d],
                step.desired_force[d],
            ]);
        }
        for (j, rails) in step.outputs.rails.iter().enumerate() {
            row[offset::RAIL + 2 * j..offset::RAIL + 2 * j + 2].copy_from_slice(rails);
        }
        self.sink.push(&self.row);
    }
}
