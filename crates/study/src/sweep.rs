//! Sweeps: one description of many 15-DOF runs, expanded into self-contained run descriptions
//! and executed on threads, one row of measures per run — the tidy table of a study.
//!
//! A [`Sweep`] is either a [`Grid`] on a base run — speeds × suspensions × seeds × contact
//! models, the suspensions being named presets, passive-on MR dampers at constant currents
//! and the points of a law's [`GainGrid`] — or a list of whole run configs ([`ListedRun`]).
//! [`Sweep::runs`] expands it into [`SweepRun`]s: the run's config columns and its complete
//! [`SimulationConfig`], serde both ways, so a distributed backend (the Python package's Dask
//! backend) ships batches of them to workers as JSON, where [`execute`] runs them. A run's
//! numbers depend on its description only (a random track is generated from its seed), so a
//! batch gives bit-identical rows wherever and in whatever order it runs; f64s survive the JSON
//! round trip exactly (shortest round-trip formatting).
//!
//! Grid order: contact, then speed, then suspension, then seed (the innermost); the
//! suspensions in the order presets, currents, gain points. The roller-rig grid of thesis
//! chapter 3 is the grid `speeds_kmh × currents_a` on a base with the creep contact.

use std::collections::BTreeMap;
use std::fmt;

use controller::{LawConfig, PassiveOnGains};
use ride_comfort::{Weighting, WeightingFilter, percentile, window_rms};
use serde::{Deserialize, Serialize};
use vehicle::contact::ContactModel;
use vehicle::lateral::dof;
use vehicle::signal::rms;
use vehicle::simulation::{
    RowSink, SimulationConfig, SimulationError, SimulationResult, Summary, Suspension, WIDTH,
    offset,
};
use vehicle::track::{Track, TrackConfig};

use crate::batch::Timed;
use crate::names::NameError;
use crate::shared_tracks::SharedTracks;
use crate::tune::{Actuation, TunedLaw};

/// A sweep: a grid on a base run, or a list of run configs (not both).
///
/// In TOML: `[base]` (a run config, as `mrtrain simulate --config` reads it) with `[grid]`, or
/// `[[runs]]` tables each with a `label` and a `[runs.config]`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Sweep {
    /// The run every grid point starts from (default: [`SimulationConfig::default`]).
    pub base: Option<SimulationConfig>,
    /// The grid on `base`.
    pub grid: Option<Grid>,
    /// Whole run configs, run as they are.
    pub runs: Vec<ListedRun>,
}

/// The axes of a grid; an empty axis keeps the base run's value.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Grid {
    /// Running speeds, km/h (the run's `speed_m_s` is `v / 3.6`).
    pub speeds_kmh: Vec<f64>,
    /// Suspension presets by name ([`crate::names::suspension`]).
    pub suspensions: Vec<String>,
    /// Constant currents of passive-on MR dampers, A (the law replaces the base's MR controller
    /// law, other controller settings kept; [`Actuation::suspension`]).
    pub currents_a: Vec<f64>,
    /// A law's gains: every combination of the listed values.
    pub gains: Option<GainGrid>,
    /// Random-track seeds (the base track must be random).
    pub seeds: Vec<u64>,
    /// Wheel–rail contact models (`thesis-spring`, `creep`).
    pub contacts: Vec<ContactModel>,
}

/// A law's gains on a grid: the Cartesian product of the values of each gain, in the order of
/// [`TunedLaw::bounds`]; a gain not listed keeps its preset value ([`TunedLaw::start`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GainGrid {
    /// The law (`nsv`, `nsf`, `skyhook`, `groundhook`, `hybrid`, `modal-skyhook`).
    pub law: TunedLaw,
    /// MR dampers (default) or the ideal semi-active bound.
    #[serde(default = "mr")]
    pub actuation: Actuation,
    /// Values per gain name (SI units, as in the law's TOML table).
    #[serde(default)]
    pub values: BTreeMap<String, Vec<f64>>,
}

fn mr() -> Actuation {
    Actuation::Mr
}

impl GainGrid {
    /// `points` evenly spaced values of every gain over its tuning bounds, ends included (one
    /// point: the middle).
    pub fn spanning(law: TunedLaw, actuation: Actuation, points: usize) -> Self {
        let values = law
            .bounds()
            .iter()
            .map(|b| {
                let span = |k: usize| match points {
                    1 => 0.5 * (b.lower + b.upper),
                    n => b.lower + (b.upper - b.lower) * k as f64 / (n - 1) as f64,
                };
                (b.name.to_string(), (0..points).map(span).collect())
            })
            .collect();
        Self { law, actuation, values }
    }

    /// Every gain vector of the grid (the last gain varying fastest).
    pub fn points(&self) -> Result<Vec<Vec<f64>>, SweepError> {
        let bounds = self.law.bounds();
        if let Some(name) = self.values.keys().find(|n| !bounds.iter().any(|b| b.name == *n)) {
            return Err(SweepError::Name(NameError {
                kind: "gain",
                name: name.clone(),
                expected: bounds.iter().map(|b| b.name).collect(),
            }));
        }
        let start = self.law.start();
        let axes: Vec<Vec<f64>> = bounds
            .iter()
            .zip(&start)
            .map(|(b, &x)| self.values.get(b.name).cloned().unwrap_or_else(|| vec![x]))
            .collect();
        if let Some(b) = bounds.iter().zip(&axes).find(|(_, a)| a.is_empty()).map(|(b, _)| b) {
            return Err(SweepError::EmptyAxis(b.name));
        }
        Ok(product(&axes))
    }
}

/// Every combination of one value per axis, the last axis varying fastest.
fn product(axes: &[Vec<f64>]) -> Vec<Vec<f64>> {
    axes.iter().fold(vec![Vec::new()], |points, axis| {
        points
            .iter()
            .flat_map(|p| {
                axis.iter().map(move |&x| {
                    let mut q = p.clone();
                    q.push(x);
                    q
                })
            })
            .collect()
    })
}

/// A whole run config of a listed sweep, with its label.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ListedRun {
    /// The run's label (the `suspension` column).
    pub label: String,
    /// The run.
    pub config: SimulationConfig,
}

/// A run's configuration columns in the table.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Columns {
    /// 0-based index of the run in its sweep.
    pub run: usize,
    /// The suspension's label: the preset name, `passive-on` (with `current_a`), the gain
    /// grid's `<actuation>-<law>` (with `gains`), a listed run's label, or for the base
    /// suspension `passive` (hydraulic) or `configured`.
    pub suspension: String,
    /// Speed, km/h (the grid's value; `3.6 · speed_m_s` for a listed run).
    pub speed_kmh: f64,
    /// Speed, m/s (the run's).
    pub speed_m_s: f64,
    /// The random track's seed (`None`: not a random track).
    pub seed: Option<u64>,
    /// The wheel–rail contact model.
    pub contact: ContactModel,
    /// The passive-on current, A (current axis only).
    pub current_a: Option<f64>,
    /// The law's gains by name (gain axis only), in the order of [`TunedLaw::bounds`].
    pub gains: Vec<(String, f64)>,
}

/// One run of a sweep: what a worker needs to run it and label its row.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepRun {
    /// The row's configuration columns.
    pub columns: Columns,
    /// The complete run.
    pub config: SimulationConfig,
}

/// Why a sweep could not be expanded or run.
#[derive(Debug)]
pub enum SweepError {
    /// Both a grid (or base) and a list of runs, or neither.
    Shape(&'static str),
    /// A name (suspension preset, gain) is not one of the accepted ones.
    Name(NameError),
    /// An axis given empty where a value is needed (a gain's value list).
    EmptyAxis(&'static str),
    /// Seeds were given but the base track is not random.
    SeedsNeedARandomTrack,
    /// A law of the gain grid cannot be built (an LQG design that failed).
    Law(vehicle::lqg::LqgError),
    /// A run is invalid or failed: its columns and the error.
    Run {
        /// The run's columns.
        columns: Box<Columns>,
        /// What went wrong.
        error: SimulationError,
    },
}

impl fmt::Display for SweepError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Shape(what) => write!(f, "sweep: {what}"),
            Self::Name(e) => write!(f, "sweep: {e}"),
            Self::EmptyAxis(name) => write!(f, "sweep: `grid.gains.values.{name}` is empty"),
            Self::SeedsNeedARandomTrack => {
                write!(f, "sweep: `grid.seeds` apply to a random track; the base track is not")
            }
            Self::Law(e) => write!(f, "sweep: `grid.gains`: {e}"),
            Self::Run { columns: c, error } => {
                write!(f, "sweep run {} ({} at {} km/h", c.run, c.suspension, c.speed_kmh)?;
                if let Some(seed) = c.seed {
                    write!(f, ", seed {seed}")?;
                }
                if let Some(current) = c.current_a {
                    write!(f, ", {current} A")?;
                }
                for (name, value) in &c.gains {
                    write!(f, ", {name} = {value}")?;
                }
                write!(f, "): {error}")
            }
        }
    }
}

impl std::error::Error for SweepError {}

/// One suspension of the grid's suspension axis.
struct Choice {
    label: String,
    suspension: Suspension,
    current_a: Option<f64>,
    gains: Vec<(String, f64)>,
}

impl Grid {
    fn choices(&self, base: &SimulationConfig) -> Result<Vec<Choice>, SweepError> {
        let mut choices = Vec::new();
        for name in &self.suspensions {
            let suspension = crate::names::suspension(name).map_err(SweepError::Name)?;
            choices.push(Choice {
                label: name.clone(),
                suspension,
                current_a: None,
                gains: vec![],
            });
        }
        for &current in &self.currents_a {
            let law = LawConfig::PassiveOn(PassiveOnGains { current });
            choices.push(Choice {
                label: "passive-on".into(),
                suspension: Actuation::Mr.suspension(&base.suspension, law),
                current_a: Some(current),
                gains: vec![],
            });
        }
        if let Some(grid) = &self.gains {
            let names: Vec<&str> = grid.law.bounds().iter().map(|b| b.name).collect();
            let label = format!("{}-{}", grid.actuation.name(), grid.law.name());
            for x in grid.points()? {
                choices.push(Choice {
                    label: label.clone(),
                    suspension: grid.actuation.suspension(
                        &base.suspension,
                        grid.law.law(&x, base).map_err(SweepError::Law)?,
                    ),
                    current_a: None,
                    gains: names.iter().map(|n| n.to_string()).zip(x).collect(),
                });
            }
        }
        if choices.is_empty() {
            let label = match base.suspension {
                Suspension::Hydraulic {} => "passive",
                _ => "configured",
            };
            choices.push(Choice {
                label: label.into(),
                suspension: base.suspension.clone(),
                current_a: None,
                gains: vec![],
            });
        }
        Ok(choices)
    }
}

/// The random track's seed of `config`, if its track is random.
fn seed_of(config: &SimulationConfig) -> Option<u64> {
    match &config.track {
        TrackConfig::Random(random) => Some(random.seed),
        _ => None,
    }
}

impl Sweep {
    /// Every run of the sweep in table order, each config validated (the first invalid run's
    /// error names the run and the field).
    pub fn runs(&self) -> Result<Vec<SweepRun>, SweepError> {
        let runs = if self.runs.is_empty() {
            self.grid_runs(self.grid.clone().unwrap_or_default())?
        } else if self.base.is_some() || self.grid.is_some() {
            return Err(SweepError::Shape(
                "give a `grid` (on a `base`) or a list of `runs`, not both",
            ));
        } else {
            self.listed()
        };
        for run in &runs {
            run.config.validate().map_err(|error| SweepError::Run {
                columns: Box::new(run.columns.clone()),
                error,
            })?;
        }
        Ok(runs)
    }

    fn listed(&self) -> Vec<SweepRun> {
        self.runs
            .iter()
            .enumerate()
            .map(|(run, listed)| SweepRun {
                columns: Columns {
                    run,
                    suspension: listed.label.clone(),
                    speed_kmh: 3.6 * listed.config.speed_m_s,
                    speed_m_s: listed.config.speed_m_s,
                    seed: seed_of(&listed.config),
                    contact: listed.config.contact,
                    current_a: None,
                    gains: vec![],
                },
                config: listed.config.clone(),
            })
            .collect()
    }

    fn grid_runs(&self, grid: Grid) -> Result<Vec<SweepRun>, SweepError> {
        let base = self.base.clone().unwrap_or_default();
        if !grid.seeds.is_empty() && seed_of(&base).is_none() {
            return Err(SweepError::SeedsNeedARandomTrack);
        }
        let choices = grid.choices(&base)?;
        let contacts = if grid.contacts.is_empty() { vec![base.contact] } else { grid.contacts };
        let speeds: Vec<(f64, f64)> = if grid.speeds_kmh.is_empty() {
            vec![(3.6 * base.speed_m_s, base.speed_m_s)]
        } else {
            grid.speeds_kmh.iter().map(|&v| (v, v / 3.6)).collect()
        };
        let seeds: Vec<Option<u64>> = if grid.seeds.is_empty() {
            vec![seed_of(&base)]
        } else {
            grid.seeds.iter().copied().map(Some).collect()
        };
        let mut runs = Vec::new();
        for &contact in &contacts {
            for &(speed_kmh, speed_m_s) in &speeds {
                for choice in &choices {
                    for &seed in &seeds {
                        let mut config = SimulationConfig {
                            suspension: choice.suspension.clone(),
                            speed_m_s,
                            contact,
                            ..base.clone()
                        };
                        if let (Some(seed), TrackConfig::Random(random)) = (seed, &mut config.track)
                        {
                            random.seed = seed;
                        }
                        let columns = Columns {
                            run: runs.len(),
                            suspension: choice.label.clone(),
                            speed_kmh,
                            speed_m_s,
                            seed,
                            contact,
                            current_a: choice.current_a,
                            gains: choice.gains.clone(),
                        };
                        runs.push(SweepRun { columns, config });
                    }
                }
            }
        }
        Ok(runs)
    }
}

/// What one run contributes to the table: the car-body and truck RMS accelerations (thesis
/// Tables 5.5/5.6), ride comfort at the two floor points, damper effort and the EN 14363 bogie
/// criterion. A measure the run is too short for (a 5 s comfort window, 100 m of track) is NaN.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Measures {
    /// RMS car-body lateral acceleration, m/s².
    pub body_lateral_rms: f64,
    /// RMS car-body yaw acceleration, rad/s².
    pub body_yaw_rms: f64,
    /// RMS car-body roll acceleration, rad/s².
    pub body_roll_rms: f64,
    /// Wd-weighted RMS of the car-body centre lateral acceleration over the whole run, m/s²
    /// (EN 12299's Wd filter; the roller-rig grid's comfort measure, thesis ch. 3).
    pub body_lateral_wd_rms: f64,
    /// RMS truck lateral accelerations (leading, trailing), m/s².
    pub truck_lateral_rms: [f64; 2],
    /// RMS truck yaw accelerations (leading, trailing), rad/s².
    pub truck_yaw_rms: [f64; 2],
    /// 95th percentile of the 1 s RMS of the truck lateral accelerations (leading, trailing),
    /// m/s² (consecutive whole seconds; NaN for a run shorter than 1 s).
    pub truck_lateral_p95_1s_rms: [f64; 2],
    /// `N_y = 6 a_YP95` at the leading / trailing floor point (EN 12299, UIC 513).
    pub floor_n_y: [f64; 2],
    /// Wd-weighted RMS over the 5 s windows (root of their mean square) at the floor points,
    /// m/s².
    pub floor_wd_rms: [f64; 2],
    /// Sperling `Wz` (lateral) at the floor points.
    pub floor_sperling_wz: [f64; 2],
    /// Largest |damper force| over the four dampers, N.
    pub peak_force_n: f64,
    /// Largest damper stroke |x_rel − x_rel(0)| over the four dampers, m.
    pub peak_stroke_m: f64,
    /// RMS damper force of the leading-left damper, N.
    pub damper_force_rms_n: f64,
    /// Fraction of control ticks with a clipped (non-dissipative) demand.
    pub clipped_fraction: f64,
    /// Largest EN 14363 sliding RMS over its limit (the worse truck).
    pub bogie_worst_ratio: f64,
    /// The EN 14363 criterion holds (`None`: the run is shorter than 100 m).
    pub stable: Option<bool>,
}

impl Measures {
    /// The measures of a run from its summary and the series its sweep kept.
    pub fn of(run: &RunOutput) -> Self {
        let (s, series, fs) = (&run.summary, &run.series, run.fs);
        let comfort = |f: fn(&vehicle::simulation::FloorComfort) -> f64| {
            s.floor_comfort.as_ref().map_or([f64::NAN; 2], |c| [f(&c[0]), f(&c[1])])
        };
        let floor_wd_rms =
            series.floor.each_ref().map(|floor| match window_rms(floor, fs, Weighting::Wd) {
                Ok(windows) if !windows.is_empty() => {
                    (windows.iter().map(|r| r * r).sum::<f64>() / windows.len() as f64).sqrt()
                }
                _ => f64::NAN,
            });
        let body_lateral_wd_rms = WeightingFilter::new(Weighting::Wd, fs)
            .map_or(f64::NAN, |filter| rms(&filter.apply(&series.body_lateral)));
        let second = (fs.round() as usize).max(1);
        let truck_lateral_p95_1s_rms = series.truck_lateral.each_ref().map(|truck| {
            let rms_1s: Vec<f64> = truck.chunks_exact(second).map(rms).collect();
            percentile(&rms_1s, 0.95).unwrap_or(f64::NAN)
        });
        Self {
            body_lateral_rms: s.body_lateral_rms,
            body_yaw_rms: s.body_yaw_rms,
            body_roll_rms: s.body_roll_rms,
            body_lateral_wd_rms,
            truck_lateral_rms: s.truck_lateral_rms,
            truck_yaw_rms: s.truck_yaw_rms,
            truck_lateral_p95_1s_rms,
            floor_n_y: comfort(|c| c.n_y),
            floor_wd_rms,
            floor_sperling_wz: comfort(|c| c.sperling_wz),
            peak_force_n: series.peak_force_n,
            peak_stroke_m: series.peak_stroke_m,
            damper_force_rms_n: s.damper_force_rms[0],
            clipped_fraction: s.clipped_fraction,
            bogie_worst_ratio: s.bogie_stability.as_ref().map_or(f64::NAN, |b| b.worst_ratio),
            stable: s.bogie_stability.as_ref().map(|b| b.stable),
        }
    }
}

/// What a sweep keeps of a run as it runs (a [`RowSink`]): the series its [`Measures`] filter
/// whole — the car-body lateral acceleration, the two floor points' and the two trucks' lateral
/// accelerations, 40 bytes per step against a full record row's 424 — and the running damper
/// peaks.
#[derive(Clone, Debug, Default)]
pub struct MeasureRows {
    /// Car-body lateral acceleration `ÿ_c`, m/s².
    body_lateral: Vec<f64>,
    /// Lateral acceleration at the floor points over the leading / trailing truck, m/s².
    floor: [Vec<f64>; 2],
    /// Truck lateral accelerations `ÿ_t1, ÿ_t2`, m/s².
    truck_lateral: [Vec<f64>; 2],
    /// Largest |damper force| so far, N.
    peak_force_n: f64,
    /// Each damper's displacement in the first row, m (the stroke's zero).
    rest_displacement_m: Option<[f64; 4]>,
    /// Largest |x_rel − x_rel(0)| so far, m.
    peak_stroke_m: f64,
}

impl MeasureRows {
    /// Empty, with room for `steps` rows.
    pub fn with_capacity(steps: usize) -> Self {
        let series = || [Vec::with_capacity(steps), Vec::with_capacity(steps)];
        Self {
            body_lateral: Vec::with_capacity(steps),
            floor: series(),
            truck_lateral: series(),
            ..Self::default()
        }
    }

    /// The rows of a recorded run (the same as the rows pushed while it ran).
    pub fn of_record(result: &SimulationResult) -> Self {
        let record = &result.record;
        let mut rows = Self::with_capacity(record.len());
        for n in 0..record.len() {
            rows.push(&record.row(n));
        }
        rows
    }
}

impl RowSink for MeasureRows {
    #[inline]
    fn push(&mut self, row: &[f64; WIDTH]) {
        self.body_lateral.push(row[offset::ACCELERATION + dof::BODY_LATERAL]);
        for truck in 0..2 {
            self.floor[truck].push(row[offset::FLOOR + truck]);
            self.truck_lateral[truck].push(row[offset::ACCELERATION + dof::TRUCK_LATERAL[truck]]);
        }
        let signal = |damper: usize, s: usize| row[offset::DAMPER + 5 * damper + s];
        let displacement: [f64; 4] = core::array::from_fn(|d| signal(d, 0));
        let rest = *self.rest_displacement_m.get_or_insert(displacement);
        for d in 0..4 {
            self.peak_force_n = self.peak_force_n.max(signal(d, 2).abs());
            self.peak_stroke_m = self.peak_stroke_m.max((displacement[d] - rest[d]).abs());
        }
    }
}

/// A run as a sweep keeps it: its summary (computed online), the series its measures need and
/// the sample rate.
#[derive(Clone, Debug)]
pub struct RunOutput {
    /// The run's summary (the record's, bit for bit).
    pub summary: Summary,
    /// The series and peaks [`Measures::of`] reads.
    pub series: MeasureRows,
    /// Sample rate of the series, Hz (`1 / dt_s`).
    pub fs: f64,
}

impl RunOutput {
    /// `config` run on `track`, summarised and measured as it runs (no record is kept), stopped
    /// with [`SimulationError::Interrupted`] as soon as `stop()` says so.
    pub fn of_run(
        config: &SimulationConfig,
        track: &Track,
        stop: &dyn Fn() -> bool,
    ) -> Result<Self, SimulationError> {
        let run = config.validated()?;
        let rows = MeasureRows::with_capacity(run.grid().steps);
        let (summary, series) = run.simulate_streaming_until(run.build(track)?, rows, stop)?;
        Ok(Self { summary, series, fs: 1.0 / config.dt_s })
    }

    /// The same from a recorded run.
    pub fn of_record(result: &SimulationResult) -> Self {
        Self {
            summary: result.summary.clone(),
            series: MeasureRows::of_record(result),
            fs: 1.0 / result.config.dt_s,
        }
    }
}

/// Every run of `configs` on up to `threads` threads, measured by `measure`, in the order of
/// `configs`; `done(index)` is called as each run finishes (progress). Runs with the same track
/// inputs share one generated track (`shared_tracks`; the first run of a track counts
/// its generation in its wall time), with the numbers each run gives alone; the runs are
/// started track by track, the threads on different tracks. A failed run is an
/// error in its slot (the other runs still run). Once `stop()` says so, the runs under way stop
/// and the others do not start: their slots hold [`SimulationError::Interrupted`] ([`crate::batch::run_all`]).
pub fn outcomes<M: Send>(
    configs: &[&SimulationConfig],
    threads: usize,
    stop: &(dyn Fn() -> bool + Sync),
    measure: impl Fn(&RunOutput) -> Result<M, SimulationError> + Sync,
    done: impl Fn(usize) + Sync,
) -> Vec<Result<Timed<M>, SimulationError>> {
    outcomes_on(&SharedTracks::new(configs), configs, threads, stop, measure, done)
}

/// [`outcomes`] on the given shared tracks of `configs`.
fn outcomes_on<M: Send>(
    tracks: &SharedTracks,
    configs: &[&SimulationConfig],
    threads: usize,
    stop: &(dyn Fn() -> bool + Sync),
    measure: impl Fn(&RunOutput) -> Result<M, SimulationError> + Sync,
    done: impl Fn(usize) + Sync,
) -> Vec<Result<Timed<M>, SimulationError>> {
    tracks.run_all(configs, threads, stop, |i, track| {
        let outcome = RunOutput::of_run(configs[i], track, stop).and_then(|r| measure(&r));
        done(i);
        outcome
    })
}

/// The runs of a sweep dealt into batches of about `batch_size` runs (indices into `runs`) for a
/// distributed backend, the runs that share a track kept in one batch (each batch builds the
/// tracks of its runs, so a track split over batches would be generated once per batch).
pub fn batches(runs: &[SweepRun], batch_size: usize) -> Vec<Vec<usize>> {
    let configs: Vec<&SimulationConfig> = runs.iter().map(|r| &r.config).collect();
    SharedTracks::new(&configs).batches(batch_size)
}

/// One row of the table: the run's columns, its measures and its wall time.
#[derive(Clone, Debug, PartialEq)]
pub struct Row<M = Measures> {
    /// The configuration columns.
    pub columns: Columns,
    /// What the run measured.
    pub measures: M,
    /// Wall time of the run, s (the only column that differs between two executions).
    pub wall_time_s: f64,
}

/// [`outcomes`] with [`Measures`]: the table's rows, or the first failed run's error naming it
/// (once `stop()` says so, a [`SweepError::Run`] with [`SimulationError::Interrupted`]).
pub fn execute(
    runs: &[SweepRun],
    threads: usize,
    stop: &(dyn Fn() -> bool + Sync),
    done: impl Fn(usize) + Sync,
) -> Result<Vec<Row>, SweepError> {
    let configs: Vec<&SimulationConfig> = runs.iter().map(|r| &r.config).collect();
    outcomes(&configs, threads, stop, |r| Ok(Measures::of(r)), done)
        .into_iter()
        .zip(runs)
        .map(|(outcome, run)| match outcome {
            Ok(Timed { value, wall_time_s }) => {
                Ok(Row { columns: run.columns.clone(), measures: value, wall_time_s })
            }
            Err(error) => Err(SweepError::Run { columns: Box::new(run.columns.clone()), error }),
        })
        .collect()
}

/// A value in the table.
#[derive(Clone, Debug, PartialEq)]
pub enum Cell {
    /// A real number (NaN: not measured).
    Number(f64),
    /// An index or a seed.
    Integer(u64),
    /// A name.
    Text(String),
    /// A flag.
    Flag(bool),
    /// No value (a column this row does not have).
    Missing,
}

impl fmt::Display for Cell {
    /// As a CSV field: numbers in Rust's shortest round-trip form, `NaN`, `true`/`false`, empty
    /// for a missing value.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Number(x) => write!(f, "{x}"),
            Self::Integer(n) => write!(f, "{n}"),
            Self::Text(s) => write!(f, "{s}"),
            Self::Flag(b) => write!(f, "{b}"),
            Self::Missing => Ok(()),
        }
    }
}

impl Row {
    /// The row as named cells, in table order: the configuration columns (`run`, `suspension`,
    /// `speed_kmh`, `speed_m_s`, `seed`, `contact`, `current_a`, the gains by name), the
    /// measures (`…_m_s2`, `…_rad_s2`, `…_n`, `…_m`; per floor point and truck `…_1`, `…_2`) and
    /// `wall_time_s`.
    pub fn cells(&self) -> Vec<(String, Cell)> {
        let c = &self.columns;
        let m = &self.measures;
        let contact = match c.contact {
            ContactModel::ThesisSpring => "thesis-spring",
            ContactModel::Creep => "creep",
        };
        let mut cells = vec![
            ("run".to_string(), Cell::Integer(c.run as u64)),
            ("suspension".into(), Cell::Text(c.suspension.clone())),
            ("speed_kmh".into(), Cell::Number(c.speed_kmh)),
            ("speed_m_s".into(), Cell::Number(c.speed_m_s)),
            ("seed".into(), c.seed.map_or(Cell::Missing, Cell::Integer)),
            ("contact".into(), Cell::Text(contact.into())),
            ("current_a".into(), c.current_a.map_or(Cell::Missing, Cell::Number)),
        ];
        cells.extend(c.gains.iter().map(|(name, x)| (name.clone(), Cell::Number(*x))));
        let pair = |name: &str, unit: &str, v: [f64; 2]| {
            [1, 2].map(|k| (format!("{name}_{k}{unit}"), Cell::Number(v[k - 1])))
        };
        cells.push(("body_lateral_rms_m_s2".into(), Cell::Number(m.body_lateral_rms)));
        cells.push(("body_yaw_rms_rad_s2".into(), Cell::Number(m.body_yaw_rms)));
        cells.push(("body_roll_rms_rad_s2".into(), Cell::Number(m.body_roll_rms)));
        cells.push(("body_lateral_wd_rms_m_s2".into(), Cell::Number(m.body_lateral_wd_rms)));
        cells.extend(pair("truck_lateral_rms", "_m_s2", m.truck_lateral_rms));
        cells.extend(pair("truck_yaw_rms", "_rad_s2", m.truck_yaw_rms));
        cells.extend(pair("truck_lateral_p95_1s_rms", "_m_s2", m.truck_lateral_p95_1s_rms));
        cells.extend(pair("floor_n_y", "", m.floor_n_y));
        cells.extend(pair("floor_wd_rms", "_m_s2", m.floor_wd_rms));
        cells.extend(pair("floor_sperling_wz", "", m.floor_sperling_wz));
        cells.push(("peak_force_n".into(), Cell::Number(m.peak_force_n)));
        cells.push(("peak_stroke_m".into(), Cell::Number(m.peak_stroke_m)));
        cells.push(("damper_force_rms_n".into(), Cell::Number(m.damper_force_rms_n)));
        cells.push(("clipped_fraction".into(), Cell::Number(m.clipped_fraction)));
        cells.push(("bogie_worst_ratio".into(), Cell::Number(m.bogie_worst_ratio)));
        cells.push(("stable".into(), m.stable.map_or(Cell::Missing, Cell::Flag)));
        cells.push(("wall_time_s".into(), Cell::Number(self.wall_time_s)));
        cells
    }
}

/// The rows as a table: the union of their columns (a column that only some rows have, such as
/// a gain, beside the columns it follows in those rows), and each row's cells in that order ([`Cell::Missing`] where a row lacks a column).
pub fn table(rows: &[Row]) -> (Vec<String>, Vec<Vec<Cell>>) {
    let named: Vec<Vec<(String, Cell)>> = rows.iter().map(Row::cells).collect();
    let mut header: Vec<String> = Vec::new();
    for row in &named {
        // A column new to the header goes right after the row's previous column.
        let mut at = 0;
        for (name, _) in row {
            match header.iter().position(|h| h == name) {
                Some(k) => at = k + 1,
                None => {
                    header.insert(at, name.clone());
                    at += 1;
                }
            }
        }
    }
    let cells = named
        .into_iter()
        .map(|row| {
            let mut by_name: BTreeMap<String, Cell> = row.into_iter().collect();
            header.iter().map(|h| by_name.remove(h).unwrap_or(Cell::Missing)).collect()
        })
        .collect();
    (header, cells)
}

/// The table as CSV (a header line, then one line per row).
pub fn table_csv(rows: &[Row]) -> String {
    let (header, cells) = table(rows);
    let mut csv = header.join(",");
    csv.push('\n');
    for row in cells {
        let fields: Vec<String> = row.iter().map(Cell::to_string).collect();
        csv.push_str(&fields.join(","));
        csv.push('\n');
    }
    csv
}

/// The table as JSON: an array of objects, one per row (NaN and missing values `null`).
pub fn table_json(rows: &[Row]) -> serde_json::Value {
    let (header, cells) = table(rows);
    let objects = cells
        .into_iter()
        .map(|row| {
            let object: serde_json::Map<String, serde_json::Value> = header
                .iter()
                .zip(row)
                .map(|(name, cell)| {
                    let value = match cell {
                        Cell::Number(x) => serde_json::json!(x),
                        Cell::Integer(n) => serde_json::json!(n),
                        Cell::Text(s) => serde_json::json!(s),
                        Cell::Flag(b) => serde_json::json!(b),
                        Cell::Missing => serde_json::Value::Null,
                    };
                    (name.clone(), value)
                })
                .collect();
            serde_json::Value::Object(object)
        })
        .collect();
    serde_json::Value::Array(objects)
}

#[cfg(test)]
mod tests {
    use super::*;
    use controller::ControllerConfig;
    use vehicle::simulation::simulate;

    fn short_base() -> SimulationConfig {
        SimulationConfig { duration_s: 6.0, ..SimulationConfig::default() }
    }

    /// A sweep in its JSON form (the serde schema the TOML files share).
    fn json_sweep(text: &str) -> Sweep {
        serde_json::from_str(text).unwrap()
    }

    /// The grid's runs come in table order (contact, speed, suspension, seed), each with the
    /// config its columns name: the speed `v / 3.6`, the seed on the random track, the contact,
    /// the passive-on current in the controller, the gains in the law.
    #[test]
    fn a_grid_expands_in_table_order_into_the_runs_its_columns_name() {
        let sweep = json_sweep(
            r#"{"grid": {"speeds_kmh": [200, 300], "suspensions": ["passive"],
                "currents_a": [0.5], "seeds": [7, 8], "contacts": ["creep", "thesis-spring"],
                "gains": {"law": "nsv", "values": {"stiffness": [-20000, -10000]}}}}"#,
        );
        let runs = sweep.runs().unwrap();
        assert_eq!(runs.len(), 2 * 2 * (1 + 1 + 2) * 2);
        let c = |k: usize| &runs[k].columns;
        assert_eq!(
            (c(0).contact, c(0).speed_kmh, c(0).suspension.as_str(), c(0).seed),
            (ContactModel::Creep, 200.0, "passive", Some(7))
        );
        assert_eq!(c(1).seed, Some(8));
        assert_eq!((c(2).suspension.as_str(), c(2).current_a), ("passive-on", Some(0.5)));
        assert_eq!(c(4).suspension, "mr-nsv");
        assert_eq!(c(4).gains, vec![("stiffness".into(), -20000.0), ("damping".into(), 10e3)]);
        assert_eq!(c(6).gains[0].1, -10000.0);
        assert_eq!(c(8).speed_kmh, 300.0);
        assert_eq!(c(16).contact, ContactModel::ThesisSpring);
        for (k, run) in runs.iter().enumerate() {
            let (columns, config) = (&run.columns, &run.config);
            assert_eq!(columns.run, k);
            assert_eq!(config.speed_m_s, columns.speed_kmh / 3.6);
            assert_eq!(config.contact, columns.contact);
            let TrackConfig::Random(track) = &config.track else { panic!("random track") };
            assert_eq!(Some(track.seed), columns.seed);
            let law = match &config.suspension {
                Suspension::Mr { controller, .. } => Some(controller.law),
                _ => None,
            };
            match (columns.current_a, columns.gains.as_slice()) {
                (Some(current), _) => {
                    assert_eq!(law, Some(LawConfig::PassiveOn(PassiveOnGains { current })))
                }
                (None, [(_, stiffness), (_, damping)]) => assert_eq!(
                    law,
                    Some(LawConfig::Nsv(controller::NsvGains {
                        stiffness: *stiffness,
                        damping: *damping
                    }))
                ),
                _ => assert_eq!(config.suspension, Suspension::Hydraulic {}),
            }
        }
        // an empty sweep is the base run
        let single = Sweep::default().runs().unwrap();
        assert_eq!(single.len(), 1);
        assert_eq!(single[0].config, SimulationConfig::default());
        assert_eq!(single[0].columns.suspension, "passive");
    }

    /// What a distributed backend ships: the run descriptions survive JSON exactly (speeds such
    /// as 250 / 3.6 included), so a worker runs the very configs of the local expansion.
    #[test]
    fn run_descriptions_survive_json_bit_for_bit() {
        let sweep = Sweep {
            grid: Some(Grid {
                speeds_kmh: vec![250.0, 333.3],
                gains: Some(GainGrid::spanning(TunedLaw::Hybrid, Actuation::SemiActive, 3)),
                ..Grid::default()
            }),
            ..Sweep::default()
        };
        let runs = sweep.runs().unwrap();
        assert_eq!(runs.len(), 2 * 27);
        let text = serde_json::to_string(&runs).unwrap();
        let back: Vec<SweepRun> = serde_json::from_str(&text).unwrap();
        assert_eq!(back, runs);
        assert!(
            back.iter()
                .zip(&runs)
                .all(|(a, b)| a.config.speed_m_s.to_bits() == b.config.speed_m_s.to_bits())
        );
        // and the description itself
        let again: Sweep = serde_json::from_str(&serde_json::to_string(&sweep).unwrap()).unwrap();
        assert_eq!(again, sweep);
    }

    /// A sweep's rows are the runs' own numbers: each equals an independent `simulate` of the
    /// config built by hand, and running the runs in two batches on different thread counts
    /// (as a distributed backend splits them) gives the same rows bit for bit.
    #[test]
    fn rows_equal_independent_runs_however_the_batch_is_split() {
        let sweep = Sweep {
            base: Some(short_base()),
            grid: Some(Grid {
                suspensions: vec!["passive".into(), "skyhook".into()],
                seeds: vec![3, 4],
                ..Grid::default()
            }),
            runs: vec![],
        };
        let runs = sweep.runs().unwrap();
        let whole = execute(&runs, 2, &|| false, |_| {}).unwrap();
        let (first, second) = runs.split_at(1);
        let mut split = execute(first, 1, &|| false, |_| {}).unwrap();
        split.extend(execute(second, 3, &|| false, |_| {}).unwrap());
        for (a, b) in whole.iter().zip(&split) {
            assert_eq!((&a.columns, &a.measures), (&b.columns, &b.measures));
        }
        for (row, (suspension, seed)) in
            whole.iter().zip([("passive", 3), ("passive", 4), ("skyhook", 3), ("skyhook", 4)])
        {
            let mut config = SimulationConfig {
                suspension: Suspension::preset(suspension).unwrap(),
                ..short_base()
            };
            if let TrackConfig::Random(r) = &mut config.track {
                r.seed = seed;
            }
            let result = simulate(&config).unwrap();
            assert_eq!(
                row.measures,
                Measures::of(&RunOutput::of_record(&result)),
                "{suspension} {seed}"
            );
            assert_eq!(row.measures.body_lateral_rms, result.summary.body_lateral_rms);
            let c = result.summary.floor_comfort.as_ref().unwrap();
            assert_eq!(row.measures.floor_n_y, [c[0].n_y, c[1].n_y]);
            // the peak force bounds the RMS force; a hydraulic run has no MR force record
            assert!(row.measures.peak_force_n >= row.measures.damper_force_rms_n);
        }
        let counted = std::sync::atomic::AtomicUsize::new(0);
        execute(&runs[..1], 1, &|| false, |_| {
            counted.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        })
        .unwrap();
        assert_eq!(counted.into_inner(), 1);
    }

    /// Batches for a distributed backend keep the runs of a track together: 3 suspensions × 5
    /// seeds (one track per seed, its runs 5 apart in grid order) in batches of 4 are 4 batches
    /// holding whole seeds, every run once, sizes within one group (3 runs) of each other; a
    /// batch size below a group's cuts the group, and a batch as large as the sweep is one.
    /// Dealing runs in turn into 4 batches would have split every seed over three of them.
    #[test]
    fn batches_keep_the_runs_of_a_track_together() {
        let sweep = Sweep {
            base: Some(short_base()),
            grid: Some(Grid {
                suspensions: vec!["passive".into(), "clipped-nsv".into(), "skyhook".into()],
                seeds: vec![1, 2, 3, 4, 5],
                ..Grid::default()
            }),
            runs: vec![],
        };
        let runs = sweep.runs().unwrap();
        let seed = |i: usize| runs[i].columns.seed;
        let dealt = batches(&runs, 4);
        assert_eq!(dealt.len(), 4);
        let mut all: Vec<usize> = dealt.concat();
        all.sort_unstable();
        assert_eq!(all, (0..15).collect::<Vec<_>>(), "every run once");
        for batch in &dealt {
            for s in batch.iter().map(|&i| seed(i)) {
                let of_seed = (0..15).filter(|&i| seed(i) == s).count();
                assert_eq!(batch.iter().filter(|&&i| seed(i) == s).count(), of_seed, "{dealt:?}");
            }
        }
        let sizes: Vec<usize> = dealt.iter().map(Vec::len).collect();
        assert!(sizes.iter().max().unwrap() - sizes.iter().min().unwrap() <= 3, "{sizes:?}");
        let cut = batches(&runs, 2);
        assert_eq!(cut.len(), 8);
        assert!(cut.iter().all(|batch| batch.len() <= 3), "{cut:?}");
        assert_eq!(
            batches(&runs, 15),
            vec![(0..15).map(|k| (k % 3) * 5 + k / 3).collect::<Vec<_>>()]
        );
    }

    /// Runs with equal track inputs share one track within a batch, and a shared-track row is
    /// the row of the run alone: speeds × currents × seeds needs one track per speed and seed,
    /// each built once, and every row equals an independent `simulate` of its config (which
    /// builds its own track); a different duration (a longer track) is a track of its own.
    #[test]
    fn runs_sharing_a_track_give_the_numbers_they_give_alone() {
        let sweep = Sweep {
            base: Some(short_base()),
            grid: Some(Grid {
                speeds_kmh: vec![120.0, 160.0],
                currents_a: vec![0.0, 1.5],
                seeds: vec![3, 4],
                ..Grid::default()
            }),
            runs: vec![],
        };
        let runs = sweep.runs().unwrap();
        let configs: Vec<&SimulationConfig> = runs.iter().map(|r| &r.config).collect();
        let tracks = SharedTracks::new(&configs);
        assert_eq!((configs.len(), tracks.distinct(), tracks.built()), (8, 4, 0));
        let rows = outcomes_on(&tracks, &configs, 2, &|| false, |r| Ok(Measures::of(r)), |_| {});
        assert_eq!(tracks.built(), 4, "one track per speed and seed, built once");
        for (row, config) in rows.iter().zip(&configs) {
            let alone = Measures::of(&RunOutput::of_record(&simulate(config).unwrap()));
            assert_eq!(row.as_ref().unwrap().value, alone, "{config:?}");
        }
        let longer = SimulationConfig { duration_s: 7.0, ..short_base() };
        let other_seed = SimulationConfig { track: configs[1].track.clone(), ..short_base() };
        let distinct = |c: &[&SimulationConfig]| SharedTracks::new(c).distinct();
        assert_eq!(distinct(&[&short_base(), &short_base()]), 1);
        assert_eq!(distinct(&[&short_base(), &longer]), 2);
        assert_eq!(distinct(&[&short_base(), &other_seed]), 2);
    }

    /// Two threads start on two different tracks: the runs of tracks 1 and 2 dealt in turn,
    /// then those of track 3; every run once.
    #[test]
    fn runs_start_track_by_track_two_tracks_at_a_time() {
        let at = |kmh: f64| SimulationConfig { speed_m_s: kmh / 3.6, ..short_base() };
        let (a, b, c) = (at(120.0), at(160.0), at(200.0));
        let configs = [&a, &a, &a, &b, &b, &c, &c];
        assert_eq!(SharedTracks::new(&configs).start_order(2), [0, 3, 1, 4, 2, 5, 6]);
        assert_eq!(SharedTracks::new(&configs).start_order(1), [0, 1, 2, 3, 4, 5, 6]);
    }

    /// `mrtrain rig`'s default grid, 8 speeds × 6 currents: 48 runs on 8 tracks.
    #[test]
    fn the_default_rig_grid_needs_one_track_per_speed() {
        let speeds = [80.0, 120.0, 160.0, 200.0, 250.0, 280.0, 320.0, 350.0];
        let currents = [0.0, 0.4, 0.8, 1.2, 1.6, 2.0];
        let sweep = crate::rig::rig_sweep(&SimulationConfig::default(), &speeds, &currents, 1.0);
        let runs = sweep.unwrap().runs().unwrap();
        let configs: Vec<&SimulationConfig> = runs.iter().map(|r| &r.config).collect();
        assert_eq!((configs.len(), SharedTracks::new(&configs).distinct()), (48, 8));
    }

    /// The roller-rig grid (thesis ch. 3) is one sweep: speeds × passive-on currents on a creep
    /// base gives the rig's cells (`N_y` at the worse floor point, the EN 14363 flag) bit for bit.
    #[test]
    fn the_rig_grid_is_a_sweep_of_speeds_and_currents() {
        let base = short_base();
        let (speeds, currents) = ([120.0, 160.0], [0.0, 2.0]);
        let sweep = Sweep {
            base: Some(SimulationConfig { contact: ContactModel::Creep, ..base.clone() }),
            grid: Some(Grid {
                speeds_kmh: speeds.to_vec(),
                currents_a: currents.to_vec(),
                ..Grid::default()
            }),
            runs: vec![],
        };
        let rows = execute(&sweep.runs().unwrap(), 2, &|| false, |_| {}).unwrap();
        let grid =
            crate::rig::rig_grid(&base, &speeds, &currents, 1.0, 2, &|| false, |_| {}).unwrap();
        for (row, cell) in rows.iter().zip(&grid.cells) {
            assert_eq!(
                (row.columns.speed_m_s, row.columns.current_a),
                (cell.speed_m_s, Some(cell.current_a))
            );
            let [a, b] = row.measures.floor_n_y;
            assert_eq!(Some(a.max(b)), cell.n_y);
            assert_eq!(row.measures.stable, cell.stable);
        }
    }

    /// Told to stop after a few asks, a sweep of four 60 s runs (each asked about 235 times when
    /// it runs to its end) ends with an interrupted run's error within a few asks per run; a
    /// stop from the start runs nothing (no run reports done).
    #[test]
    fn a_stop_ends_the_sweep_interrupted() {
        use crate::batch::testing::StopAfter;
        use std::sync::atomic::{AtomicUsize, Ordering};
        let sweep = Sweep {
            base: Some(SimulationConfig { duration_s: 60.0, ..SimulationConfig::default() }),
            grid: Some(Grid { seeds: vec![1, 2, 3, 4], ..Grid::default() }),
            runs: vec![],
        };
        let runs = sweep.runs().unwrap();
        let interrupted = |error: SweepError| {
            matches!(error, SweepError::Run { error: SimulationError::Interrupted { .. }, .. })
        };
        let stop = StopAfter::new(6);
        let error = execute(&runs, 2, &|| stop.stop(), |_| {}).unwrap_err();
        assert!(stop.asks() <= 6 + 2 * runs.len(), "{} asks", stop.asks());
        assert!(interrupted(error));
        let done = AtomicUsize::new(0);
        let error = execute(&runs, 2, &|| true, |_| {
            done.fetch_add(1, Ordering::Relaxed);
        })
        .unwrap_err();
        assert!(interrupted(error));
        assert_eq!(done.into_inner(), 0);
    }

    #[test]
    fn bad_descriptions_are_named() {
        let error = |text: &str| json_sweep(text).runs().unwrap_err().to_string();
        assert_eq!(
            error(r#"{"grid": {"suspensions": ["skyhok"]}}"#).split(';').next().unwrap(),
            "sweep: unknown suspension `skyhok`"
        );
        assert_eq!(
            error(r#"{"grid": {"gains": {"law": "nsv", "values": {"stifness": [1]}}}}"#),
            "sweep: unknown gain `stifness`; expected one of: stiffness, damping"
        );
        assert_eq!(
            error(r#"{"grid": {"gains": {"law": "skyhook", "values": {"damping": []}}}}"#),
            "sweep: `grid.gains.values.damping` is empty"
        );
        assert!(error(r#"{"grid": {}, "runs": [{"label": "a"}]}"#).contains("not both"));
        assert!(
            error(r#"{"base": {"track": {"kind": "ideal"}}, "grid": {"seeds": [1]}}"#)
                .contains("`grid.seeds` apply to a random track")
        );
        assert_eq!(
            error(r#"{"grid": {"speeds_kmh": [300, -50]}}"#),
            format!(
                "sweep run 1 (passive at -50 km/h, seed 1): {}",
                SimulationError::Invalid(mr_model::FieldError::new(
                    "speed_m_s",
                    -50.0 / 3.6,
                    "finite and > 0"
                ))
            )
        );
        let unknown = serde_json::from_str::<Sweep>(r#"{"grid": {"speed": [1]}}"#).unwrap_err();
        assert!(unknown.to_string().contains("unknown field `speed`"), "{unknown}");
    }

    /// Listed runs are run as they are; their columns come from their configs.
    #[test]
    fn listed_runs_keep_their_configs_and_labels() {
        let mr = Suspension::Mr { controller: ControllerConfig::default(), plant_model: None };
        let sweep = Sweep {
            runs: vec![
                ListedRun { label: "a".into(), config: short_base() },
                ListedRun {
                    label: "b".into(),
                    config: SimulationConfig {
                        suspension: mr,
                        track: TrackConfig::Ideal {},
                        speed_m_s: 50.0,
                        ..short_base()
                    },
                },
            ],
            ..Sweep::default()
        };
        let runs = sweep.runs().unwrap();
        assert_eq!(runs[0].config, sweep.runs[0].config);
        assert_eq!(runs[1].config, sweep.runs[1].config);
        assert_eq!((runs[1].columns.suspension.as_str(), runs[1].columns.seed), ("b", None));
        assert_eq!(runs[1].columns.speed_kmh, 180.0);
    }

    /// Evenly spaced gains with the ends; the product varies the last gain fastest.
    #[test]
    fn gain_grids_span_the_bounds() {
        let grid = GainGrid::spanning(TunedLaw::Nsf, Actuation::Mr, 3);
        let points = grid.points().unwrap();
        assert_eq!(points.len(), 9);
        assert_eq!(points[0], vec![-120e3, 0.0]);
        assert_eq!(points[1], vec![-120e3, 1.5e3]);
        assert_eq!(points[8], vec![0.0, 3e3]);
        let middle = GainGrid::spanning(TunedLaw::Skyhook, Actuation::Mr, 1).points().unwrap();
        assert_eq!(middle, vec![vec![150e3]]);
    }

    /// The table: the union of the columns (gains only on the gain rows, missing elsewhere),
    /// numbers that read back exactly, NaN for what a run did not measure.
    #[test]
    fn the_table_has_every_column_and_exact_numbers() {
        let columns = |suspension: &str, gains: Vec<(String, f64)>| Columns {
            run: 0,
            suspension: suspension.into(),
            speed_kmh: 300.0,
            speed_m_s: 300.0 / 3.6,
            seed: Some(1),
            contact: ContactModel::ThesisSpring,
            current_a: None,
            gains,
        };
        let measures = Measures {
            body_lateral_rms: 0.1 + 0.2,
            body_yaw_rms: 1.0,
            body_roll_rms: 1.0,
            body_lateral_wd_rms: 1.0,
            truck_lateral_rms: [1.0, 2.0],
            truck_yaw_rms: [1.0, 2.0],
            truck_lateral_p95_1s_rms: [1.0, 2.0],
            floor_n_y: [f64::NAN; 2],
            floor_wd_rms: [1.0; 2],
            floor_sperling_wz: [1.0; 2],
            peak_force_n: 1.0,
            peak_stroke_m: 1.0,
            damper_force_rms_n: 1.0,
            clipped_fraction: 0.0,
            bogie_worst_ratio: 0.5,
            stable: Some(true),
        };
        let rows = [
            Row { columns: columns("passive", vec![]), measures, wall_time_s: 1.0 },
            Row {
                columns: columns("mr-skyhook", vec![("damping".into(), 1e5 / 3.0)]),
                measures,
                wall_time_s: 2.0,
            },
        ];
        let csv = table_csv(&rows);
        let lines: Vec<&str> = csv.lines().collect();
        let header: Vec<&str> = lines[0].split(',').collect();
        assert_eq!(
            &header[..8],
            [
                "run",
                "suspension",
                "speed_kmh",
                "speed_m_s",
                "seed",
                "contact",
                "current_a",
                "damping"
            ]
        );
        assert_eq!(*header.last().unwrap(), "wall_time_s");
        let field = |line: usize, name: &str| {
            let k = header.iter().position(|h| *h == name).unwrap();
            lines[line].split(',').nth(k).unwrap().to_string()
        };
        assert_eq!(field(1, "damping"), "");
        assert_eq!(field(2, "damping").parse::<f64>().unwrap(), 1e5 / 3.0);
        assert_eq!(field(1, "speed_m_s").parse::<f64>().unwrap(), 300.0 / 3.6);
        assert_eq!(field(1, "body_lateral_rms_m_s2").parse::<f64>().unwrap(), 0.1 + 0.2);
        assert_eq!(field(1, "floor_n_y_1"), "NaN");
        assert_eq!(field(1, "stable"), "true");
        assert_eq!(field(1, "body_lateral_wd_rms_m_s2"), "1");
        assert_eq!(field(1, "truck_lateral_p95_1s_rms_2_m_s2"), "2");
        let json = table_json(&rows);
        assert_eq!(json[0]["floor_n_y_1"], serde_json::Value::Null);
        assert_eq!(json[1]["damping"], serde_json::json!(1e5 / 3.0));
        assert_eq!(json[0]["damping"], serde_json::Value::Null);
    }
}
