//! Closed-loop simulation: the 15-DOF CRH3 vehicle (or the quarter car) on a track, with passive
//! hydraulic dampers, MR dampers driven by the controller crate, or ideal actuators.
//!
//! One plant step (`dt`, RK4) per loop iteration; the controller runs every
//! `control_period / dt` steps and its currents are held in between (zero-order hold). Each MR
//! damper is the mr-model forward model with its own state, advanced after the plant step with the
//! damper displacement at the step end and the held current; its force is held over the next
//! plant step (explicit coupling, first order in `dt`; the convergence test bounds its error).
//! Sensors are sampled from the plant at the control instants, with optional seeded noise and
//! constant bias.

mod batch;
mod closed_loop;
mod config;
mod controller_port;
mod damper_rig;
mod mr_dampers;
mod output;
mod plant;
mod quarter_car;
mod record;
mod run;
mod sensor_bias;
mod summary;
pub(crate) mod vehicle_plant;

pub use batch::run_batch;
pub use closed_loop::{Actuation, ClosedLoop, INTERRUPT_STEPS, LoopStats, Observer, StepView};
pub use config::{SensorNoise, SimulationConfig, SimulationError, Suspension, TimeGrid};
pub use controller_port::{DamperController, DamperCurrent};
pub use damper_rig::{
    DamperRig, RigRecord, RigSignals, run_damper_rig, velocity_amplitude_of_record,
};
pub use output::{CsvRows, McapRows, write_csv, write_mcap};
pub use plant::{DamperForces, DamperMotion, IdealLaw, Plant};
pub use quarter_car::{QuarterCarResult, QuarterCarSimulation, simulate_quarter_car};
pub use record::{Column, Record, RowSink, WIDTH, offset};
pub use run::{
    SimulationResult, ValidRun, VehicleLoop, simulate, simulate_on_track, simulate_on_track_until,
    simulate_until, simulate_with_controller, summarise_on_track, summarise_on_track_until,
    track_for,
};
pub use sensor_bias::{PerDamper, SensorBias};
pub use summary::{BogieCriterion, FloorComfort, Summary, SummaryRows};
pub use vehicle_plant::{VehiclePlant, VehicleRows};
