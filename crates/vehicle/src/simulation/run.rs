//! The 15-DOF runs: a validated [`SimulationConfig`] built into a [`ClosedLoop`] of the
//! [`VehiclePlant`] and run with a recorder.

use controller::Controller;
use mr_model::FieldError;

use super::closed_loop::{Actuation, ClosedLoop, LoopStats, Observer};
use super::record::{Recorder, RowSink};
use super::vehicle_plant::{VehiclePlant, VehicleRows};
use super::{
    DamperController, Record, SimulationConfig, SimulationError, Summary, SummaryRows, Suspension,
    TimeGrid,
};
use crate::contact::WheelsetContact;
use crate::lateral::{LateralVehicle, SecondaryLateralDampers, ThesisSpring};
use crate::track::{Track, WheelsetSpacing};

/// A finished run: its configuration, time series and summary statistics.
#[derive(Clone, Debug)]
pub struct SimulationResult {
    /// The configuration that produced it.
    pub config: SimulationConfig,
    /// Time series at the plant rate (see [`Record::columns`]).
    pub record: Record,
    /// RMS/max statistics and ride comfort.
    pub summary: Summary,
}

/// A [`SimulationConfig`] that passed validation, with its time grid: what can be built and run
/// without checking again. Made by [`SimulationConfig::validated`].
#[derive(Clone, Copy, Debug)]
pub struct ValidRun<'c> {
    config: &'c SimulationConfig,
    grid: TimeGrid,
}

/// The closed loop of a 15-DOF run (by default with the in-process controller), compiled once per
/// wheel–rail contact.
pub enum VehicleLoop<'t, C = Controller<f64, 4>> {
    /// The thesis's lateral wheel–rail spring.
    ThesisSpring(ClosedLoop<VehiclePlant<'t, ThesisSpring>, C, 4>),
    /// Creep contact.
    Creep(ClosedLoop<VehiclePlant<'t, WheelsetContact>, C, 4>),
}

impl<'t, C: DamperController<4>> VehicleLoop<'t, C> {
    /// Runs the whole grid, handing every step to `observer`.
    pub fn run<O>(&mut self, observer: &mut O) -> Result<LoopStats, SimulationError>
    where
        O: Observer<VehiclePlant<'t, ThesisSpring>, 4>
            + Observer<VehiclePlant<'t, WheelsetContact>, 4>,
    {
        match self {
            Self::ThesisSpring(closed_loop) => closed_loop.run(observer),
            Self::Creep(closed_loop) => closed_loop.run(observer),
        }
    }
}

impl SimulationConfig {
    /// Validates every field once (errors name the field) and returns the run to build.
    pub fn validated(&self) -> Result<ValidRun<'_>, SimulationError> {
        Ok(ValidRun { config: self, grid: self.validate()? })
    }
}

impl<'c> ValidRun<'c> {
    /// The configuration.
    pub fn config(&self) -> &'c SimulationConfig {
        self.config
    }

    /// The time grid.
    pub fn grid(&self) -> TimeGrid {
        self.grid
    }

    /// The track `config.track` names, over the length the run needs (`V·T` plus the vehicle;
    /// random tracks are generated from their seed).
    pub fn track(&self) -> Result<Track, SimulationError> {
        self.config.track.build(self.track_length_m()?).map_err(SimulationError::Track)
    }

    /// The distance the run covers, m: `V·T` plus the vehicle (the leading wheelset starts one
    /// vehicle length into the track and ends at this distance).
    pub fn track_length_m(&self) -> Result<f64, SimulationError> {
        let config = self.config;
        self.spacing()
            .track_length_m(config.speed_m_s, config.duration_s)
            .map_err(SimulationError::Track)
    }

    /// The mass of one bogie (truck frame and its two wheelsets), kg: the `m_b` of EN 14363.
    fn bogie_mass_kg(&self) -> f64 {
        self.config.vehicle.truck_mass + 2.0 * self.config.vehicle.wheelset_mass
    }

    fn spacing(&self) -> WheelsetSpacing {
        WheelsetSpacing {
            half_truck_spacing_m: self.config.vehicle.half_truck_spacing,
            half_wheelbase_m: self.config.vehicle.half_wheelbase,
        }
    }

    /// The closed loop on `track` with the dampers the config names: hydraulic, ideal
    /// actuators, or MR dampers commanded by the in-process controller.
    pub fn build<'t>(&self, track: &'t Track) -> Result<VehicleLoop<'t>, SimulationError> {
        let controller = match &self.config.suspension {
            Suspension::Mr { controller, .. } => {
                Some(Controller::new(*controller).map_err(SimulationError::Controller)?)
            }
            _ => None,
        };
        self.assemble(track, controller)
    }

    /// The closed loop on `track` with MR dampers commanded by `controller` — the controller
    /// crate or an external ECU in lock-step. `config.suspension` must be [`Suspension::Mr`]
    /// (its controller config is then unused: `controller` decides).
    pub fn build_with<'t, C: DamperController<4>>(
        &self,
        track: &'t Track,
        controller: C,
    ) -> Result<VehicleLoop<'t, C>, SimulationError> {
        if !matches!(self.config.suspension, Suspension::Mr { .. }) {
            return Err(SimulationError::Invalid(FieldError::new(
                "suspension.kind",
                f64::NAN,
                "\"mr\" when an external controller drives the dampers",
            )));
        }
        self.assemble(track, Some(controller))
    }

    fn assemble<'t, C: DamperController<4>>(
        &self,
        track: &'t Track,
        controller: Option<C>,
    ) -> Result<VehicleLoop<'t, C>, SimulationError> {
        let config = self.config;
        if let Track::Sampled(rails) = track {
            // The leading wheelset must be on the sampled track from the start and the track
            // must reach where it ends; off the samples the rails are taken as straight, which
            // is right for the few metres of a trailing wheelset's start and wrong for a run
            // beyond a measured record (then every number would describe a perfect track).
            let needs_m = [self.spacing().vehicle_length_m(), self.track_length_m()?];
            let covers_m = [rails.start_m(), rails.end_m()];
            // A rounding margin of 1 mm: generated tracks end exactly at the length asked for.
            if covers_m[0] > needs_m[0] + 1e-3 || covers_m[1] < needs_m[1] - 1e-3 {
                return Err(SimulationError::TrackTooShort { covers_m, needs_m });
            }
        }
        let (fitted, actuation) = match (&config.suspension, controller) {
            (Suspension::Hydraulic {}, _) => {
                (SecondaryLateralDampers::Hydraulic, Actuation::Passive)
            }
            (Suspension::Active { law }, _) => {
                (SecondaryLateralDampers::External, Actuation::Ideal(*law))
            }
            (Suspension::SemiActive { law }, _) => {
                (SecondaryLateralDampers::External, Actuation::IdealSemiActive(*law))
            }
            (Suspension::Mr { .. }, Some(controller)) => (
                SecondaryLateralDampers::External,
                Actuation::Mr {
                    controller,
                    damper: config.plant_damper(),
                    noise: config.sensor_noise,
                    bias: config.sensor_bias.clone(),
                },
            ),
            (Suspension::Mr { .. }, None) => unreachable!("build passes the MR controller"),
        };
        let vehicle =
            LateralVehicle::new(config.vehicle, fitted).map_err(SimulationError::Plant)?;
        let preload = match actuation {
            Actuation::Mr { damper, .. } => damper.force_at_rest(0.0),
            _ => 0.0,
        };
        let speed = config.speed_m_s;
        Ok(match config.creep_contact()? {
            None => VehicleLoop::ThesisSpring(ClosedLoop::new(
                VehiclePlant::new(vehicle, track, speed, preload),
                actuation,
                self.grid,
            )),
            Some(contact) => VehicleLoop::Creep(ClosedLoop::new(
                VehiclePlant::new(vehicle.with_wheel_rail(contact), track, speed, preload),
                actuation,
                self.grid,
            )),
        })
    }

    /// Runs a loop built from this config, recording every step, and summarises the record.
    pub fn simulate<C: DamperController<4>>(
        &self,
        closed_loop: VehicleLoop<'_, C>,
    ) -> Result<SimulationResult, SimulationError> {
        self.simulate_until(closed_loop, &|| false)
    }

    /// [`ValidRun::simulate`], stopped with [`SimulationError::Interrupted`] as soon as `stop()`
    /// says so (it is asked every few hundred steps).
    pub fn simulate_until<C: DamperController<4>>(
        &self,
        mut closed_loop: VehicleLoop<'_, C>,
        stop: &dyn Fn() -> bool,
    ) -> Result<SimulationResult, SimulationError> {
        let mut rows = VehicleRows::stoppable(Recorder::with_capacity(self.grid.steps), stop);
        let stats = closed_loop.run(&mut rows)?;
        let record = rows.sink.finish();
        let summary = Summary::of(
            &record,
            self.grid.dt,
            stats.clipped_fraction,
            self.config.speed_m_s,
            self.bogie_mass_kg(),
            self.config.vehicle.half_wheelbase,
        );
        Ok(SimulationResult { config: self.config.clone(), record, summary })
    }
}

impl ValidRun<'_> {
    /// Runs a loop built from this config with its rows streamed to `sink` as it runs (e.g. a
    /// [`super::CsvRows`] file) and the summary computed online: memory does not grow with the
    /// run's duration beyond the two floor accelerations comfort needs (16 bytes per step).
    pub fn simulate_streaming<C: DamperController<4>, S: RowSink>(
        &self,
        closed_loop: VehicleLoop<'_, C>,
        sink: S,
    ) -> Result<(Summary, S), SimulationError> {
        self.simulate_streaming_until(closed_loop, sink, &|| false)
    }

    /// [`ValidRun::simulate_streaming`], stopped with [`SimulationError::Interrupted`] as soon
    /// as `stop()` says so (it is asked every few hundred steps).
    pub fn simulate_streaming_until<C: DamperController<4>, S: RowSink>(
        &self,
        mut closed_loop: VehicleLoop<'_, C>,
        sink: S,
        stop: &dyn Fn() -> bool,
    ) -> Result<(Summary, S), SimulationError> {
        let mut rows =
            VehicleRows::stoppable((SummaryRows::with_capacity(self.grid.steps), sink), stop);
        let stats = closed_loop.run(&mut rows)?;
        let (summary, sink) = rows.sink;
        let summary = summary.finish(
            self.grid.dt,
            stats.clipped_fraction,
            self.config.speed_m_s,
            self.bogie_mass_kg(),
            self.config.vehicle.half_wheelbase,
        );
        Ok((summary, sink))
    }
}

/// Runs `config`: builds the track it names (random tracks are generated from the seed) and
/// simulates.
pub fn simulate(config: &SimulationConfig) -> Result<SimulationResult, SimulationError> {
    simulate_until(config, &|| false)
}

/// [`simulate`], stopped with [`SimulationError::Interrupted`] as soon as `stop()` says so (it
/// is asked every few hundred steps, e.g. whether the user pressed Ctrl-C).
pub fn simulate_until(
    config: &SimulationConfig,
    stop: &dyn Fn() -> bool,
) -> Result<SimulationResult, SimulationError> {
    let run = config.validated()?;
    let track = run.track()?;
    run.simulate_until(run.build(&track)?, stop)
}

/// The track `config.track` names, over the length the run needs (`V·T` plus the vehicle).
pub fn track_for(config: &SimulationConfig) -> Result<Track, SimulationError> {
    config.validated()?.track()
}

/// Runs `config` on a given track (e.g. measured irregularities); `config.track` is ignored.
pub fn simulate_on_track(
    config: &SimulationConfig,
    track: &Track,
) -> Result<SimulationResult, SimulationError> {
    simulate_on_track_until(config, track, &|| false)
}

/// [`simulate_on_track`], stopped with [`SimulationError::Interrupted`] as soon as `stop()`
/// says so (asked every few hundred steps).
pub fn simulate_on_track_until(
    config: &SimulationConfig,
    track: &Track,
    stop: &dyn Fn() -> bool,
) -> Result<SimulationResult, SimulationError> {
    let run = config.validated()?;
    run.simulate_until(run.build(track)?, stop)
}

/// [`simulate_on_track`] summarised as it runs, keeping no record (what `mrtrain compare` without
/// records, the rig and the sweeps run): the summary is the record's, bit for bit.
// `#[inline]` (here and below) compiles the summary-only loop in the calling crate, as before
// these functions existed: compiled in this crate beside the record-keeping loop, both loops
// came out about 1.8 M instructions per 30 s run dearer (scripts/callgrind-closed-loop.sh).
#[inline]
pub fn summarise_on_track(
    config: &SimulationConfig,
    track: &Track,
) -> Result<Summary, SimulationError> {
    summarise_on_track_until(config, track, &|| false)
}

/// [`summarise_on_track`], stopped with [`SimulationError::Interrupted`] as soon as `stop()`
/// says so (asked every few hundred steps).
#[inline]
pub fn summarise_on_track_until(
    config: &SimulationConfig,
    track: &Track,
    stop: &dyn Fn() -> bool,
) -> Result<Summary, SimulationError> {
    let run = config.validated()?;
    run.simulate_streaming_until(run.build(track)?, (), stop).map(|(summary, ())| summary)
}

/// Runs `config` on `track` with MR dampers commanded by `controller` (see
/// [`ValidRun::build_with`]).
pub fn simulate_with_controller<C: DamperController<4>>(
    config: &SimulationConfig,
    track: &Track,
    controller: &mut C,
) -> Result<SimulationResult, SimulationError> {
    let run = config.validated()?;
    run.simulate(run.build_with(track, controller)?)
}
