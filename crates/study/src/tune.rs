//! Gain tuning (`docs/physics.md` §12.4): a law's gains minimising a ride-comfort objective
//! of the floor accelerations over speeds × track seeds, with the damper force and the EN 14363
//! bogie criterion as penalised constraints.
//!
//! The optimiser is `argmin`'s Nelder–Mead simplex: derivative-free (the objective is a
//! percentile of a simulated record, not differentiable and slightly noisy in the gains),
//! deterministic (the same inputs give the same history, bit for bit), a handful of gains
//! (1–3), and a maintained crate with a plain `CostFunction` interface. Bounds are imposed by the
//! transform `x = lo + (hi − lo) sin²(u)`: the simplex moves freely in `u`, every `x` it tries is
//! inside `[lo, hi]`, and a bound itself stays reachable (unlike a logistic transform).

use std::str::FromStr;
use std::sync::Mutex;

use argmin::core::{CostFunction, Executor, State};
use argmin::solver::neldermead::NelderMead;
use mr_model::{FieldError, field};
use serde::{Deserialize, Serialize};
use vehicle::lqg::{LqgError, LqgWeights, design};
use vehicle::simulation::{SimulationConfig, SimulationError, Suspension};
use vehicle::track::TrackConfig;

use controller::{
    ControllerConfig, GroundhookGains, HybridGains, LawConfig, ModalSkyhookGains, NsfGains,
    NsvGains, SkyhookGains,
};

use crate::batch::Timed;
use crate::comparison::mean_sd;
use crate::names::NameError;
use crate::sweep::{GainGrid, Measures, RunOutput, outcomes};

/// A bounded parameter of the search.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Bound {
    /// The gain's name (as in the law's TOML table).
    pub name: &'static str,
    /// Smallest value.
    pub lower: f64,
    /// Largest value.
    pub upper: f64,
}

impl Bound {
    /// `x = lo + (hi − lo) sin²(u)`.
    fn to_bounded(self, u: f64) -> f64 {
        self.lower + (self.upper - self.lower) * u.sin().powi(2)
    }

    /// The `u` of `x` in `[0, π/2]` (clamped into the bounds first).
    fn to_free(self, x: f64) -> f64 {
        let s = ((x - self.lower) / (self.upper - self.lower)).clamp(0.0, 1.0);
        s.sqrt().asin()
    }
}

/// How long the simplex search runs.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SearchOptions {
    /// Most Nelder–Mead iterations.
    pub max_iterations: u64,
    /// Stop when the standard deviation of the simplex's values falls below this.
    pub tolerance: f64,
    /// Size of the initial simplex in the free coordinates `u`, rad (0.25 moves a gain in the
    /// middle of its range by about a quarter of the range).
    pub initial_step: f64,
}

impl Default for SearchOptions {
    fn default() -> Self {
        Self { max_iterations: 60, tolerance: 1e-5, initial_step: 0.25 }
    }
}

/// One evaluation of the objective.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Evaluation {
    /// 0-based evaluation count.
    pub index: usize,
    /// The parameters tried.
    pub x: Vec<f64>,
    /// The objective there.
    pub value: f64,
    /// The best value so far.
    pub best: f64,
}

/// What [`minimise`] found.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Minimum {
    /// The best parameters.
    pub x: Vec<f64>,
    /// The objective there.
    pub value: f64,
    /// Nelder–Mead iterations run.
    pub iterations: u64,
    /// Every evaluation in order (the convergence history).
    pub history: Vec<Evaluation>,
}

/// Why a tuning could not run.
#[derive(Debug)]
pub enum TuneError {
    /// A search or tuning setting is out of range.
    Invalid(FieldError),
    /// The passive reference run failed.
    Reference(SimulationError),
    /// The optimiser failed.
    Optimiser(String),
    /// A run was told to stop (the user's Ctrl-C): the tuning has no result.
    Interrupted,
}

impl std::fmt::Display for TuneError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Invalid(e) => write!(f, "tune: {e}"),
            Self::Reference(e) => write!(f, "passive reference run: {e}"),
            Self::Optimiser(e) => write!(f, "optimiser: {e}"),
            Self::Interrupted => write!(f, "tune: interrupted (the runs were told to stop)"),
        }
    }
}

impl std::error::Error for TuneError {}

impl From<FieldError> for TuneError {
    fn from(error: FieldError) -> Self {
        Self::Invalid(error)
    }
}

fn invalid(field: &'static str, value: f64, requirement: &'static str) -> TuneError {
    TuneError::Invalid(FieldError::new(field, value, requirement))
}

/// A value the simplex can order: NaN and ±∞ become a large finite penalty.
fn finite(value: f64) -> f64 {
    if value.is_finite() { value } else { 1e12 }
}

struct Problem<'a, F> {
    objective: F,
    bounds: &'a [Bound],
    history: Mutex<Vec<Evaluation>>,
    /// The objective's error, once it returned one.
    failed: Mutex<Option<TuneError>>,
}

impl<F: Fn(&[f64]) -> Result<f64, TuneError>> CostFunction for Problem<'_, F> {
    type Param = Vec<f64>;
    type Output = f64;

    /// After the objective failed, the search runs out without evaluating it again (argmin's
    /// Nelder–Mead cannot end on an error while it builds its first simplex: it unwraps).
    fn cost(&self, u: &Vec<f64>) -> Result<f64, argmin::core::Error> {
        if self.failed.lock().unwrap_or_else(|e| e.into_inner()).is_some() {
            return Ok(finite(f64::NAN));
        }
        let x: Vec<f64> = self.bounds.iter().zip(u).map(|(b, u)| b.to_bounded(*u)).collect();
        let value = match (self.objective)(&x) {
            Ok(value) => finite(value),
            Err(error) => {
                *self.failed.lock().unwrap_or_else(|e| e.into_inner()) = Some(error);
                return Ok(finite(f64::NAN));
            }
        };
        let mut history = self.history.lock().unwrap_or_else(|e| e.into_inner());
        let best = history.last().map_or(value, |e: &Evaluation| e.best.min(value));
        let index = history.len();
        history.push(Evaluation { index, x, value, best });
        Ok(value)
    }
}

/// Minimises `objective` over the box `bounds` from `start` with Nelder–Mead in the transformed
/// coordinates (module docs). Deterministic. The first error the objective returns (e.g.
/// [`TuneError::Interrupted`]) ends the search: it is the result, and the objective is not
/// called again.
pub fn minimise(
    objective: impl Fn(&[f64]) -> Result<f64, TuneError>,
    start: &[f64],
    bounds: &[Bound],
    options: &SearchOptions,
) -> Result<Minimum, TuneError> {
    if start.len() != bounds.len() || bounds.is_empty() {
        return Err(invalid("start", start.len() as f64, "one value per bound (at least one)"));
    }
    for b in bounds {
        if !(b.lower.is_finite() && b.upper.is_finite() && b.upper > b.lower) {
            return Err(invalid("bounds.upper", b.upper, "finite and > lower"));
        }
    }
    field::positive("tolerance", options.tolerance)?;
    field::positive("initial_step", options.initial_step)?;
    let u0: Vec<f64> = bounds.iter().zip(start).map(|(b, x)| b.to_free(*x)).collect();
    // The first vertex at the start; one more per coordinate, stepped towards the range's
    // middle (u = π/4) so a start on a bound does not step out and back onto it.
    let mut simplex = vec![u0.clone()];
    for i in 0..u0.len() {
        let mut vertex = u0.clone();
        let toward_middle = if u0[i] < core::f64::consts::FRAC_PI_4 { 1.0 } else { -1.0 };
        vertex[i] += toward_middle * options.initial_step;
        simplex.push(vertex);
    }
    let solver = NelderMead::new(simplex)
        .with_sd_tolerance(options.tolerance)
        .map_err(|e| TuneError::Optimiser(e.to_string()))?;
    let problem =
        Problem { objective, bounds, history: Mutex::new(Vec::new()), failed: Mutex::new(None) };
    let result = Executor::new(problem, solver)
        .configure(|state| state.max_iters(options.max_iterations))
        .run()
        .map_err(|e| TuneError::Optimiser(e.to_string()))?;
    let iterations = result.state().get_iter();
    let Some(problem) = result.problem.problem else {
        return Err(TuneError::Optimiser("the problem was not handed back".into()));
    };
    if let Some(error) = problem.failed.into_inner().unwrap_or_else(|e| e.into_inner()) {
        return Err(error);
    }
    let history = problem.history.into_inner().unwrap_or_else(|e| e.into_inner());
    let best = history
        .iter()
        .min_by(|a, b| a.value.total_cmp(&b.value))
        .ok_or_else(|| TuneError::Optimiser("no evaluation".into()))?;
    Ok(Minimum { x: best.x.clone(), value: best.value, iterations, history })
}

/// The laws `mrtrain tune` tunes, with their gains' bounds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TunedLaw {
    /// NSV: stiffness [−120, 0] kN/m, damping [0, 60] kN·s/m.
    Nsv,
    /// NSF: stiffness [−120, 0] kN/m, friction [0, 3] kN.
    Nsf,
    /// Skyhook: damping [0, 300] kN·s/m.
    Skyhook,
    /// Groundhook: damping [0, 300] kN·s/m.
    Groundhook,
    /// Hybrid: skyhook and groundhook dampings [0, 300] kN·s/m, α [0, 1].
    Hybrid,
    /// Modal skyhook: lateral and yaw dampings [0, 300] kN·s/m (corner 0.2 Hz, not tuned).
    ModalSkyhook,
    /// Clipped-optimal LQG (`docs/physics.md` §13): the control-effort scale `truck_force_n`
    /// [0.5, 40] kN and the stroke scale `stroke_m` [2, 100] mm of the LQR weights (the
    /// acceleration scale and the filter's noise model at their defaults), each evaluation a new
    /// design for the base run's vehicle and control period.
    Lqg,
}

impl TunedLaw {
    /// The names `FromStr` accepts.
    pub const NAMES: [&'static str; 7] =
        ["nsv", "nsf", "skyhook", "groundhook", "hybrid", "modal-skyhook", "lqg"];

    /// Its name (as `FromStr` reads it).
    pub fn name(&self) -> &'static str {
        match self {
            Self::Nsv => "nsv",
            Self::Nsf => "nsf",
            Self::Skyhook => "skyhook",
            Self::Groundhook => "groundhook",
            Self::Hybrid => "hybrid",
            Self::ModalSkyhook => "modal-skyhook",
            Self::Lqg => "lqg",
        }
    }

    /// The bounds of its gains (SI units). The negative stiffness stays above −120 kN/m per
    /// damper, 0.75 of the CRH3 air spring's `k_sy` = 158.76 kN/m at the same place, so the net
    /// secondary lateral stiffness stays positive.
    pub fn bounds(&self) -> Vec<Bound> {
        let b = |name, lower, upper| Bound { name, lower, upper };
        match self {
            Self::Nsv => vec![b("stiffness", -120e3, 0.0), b("damping", 0.0, 60e3)],
            Self::Nsf => vec![b("stiffness", -120e3, 0.0), b("friction", 0.0, 3e3)],
            Self::Skyhook | Self::Groundhook => vec![b("damping", 0.0, 300e3)],
            Self::Hybrid => vec![
                b("skyhook_damping", 0.0, 300e3),
                b("groundhook_damping", 0.0, 300e3),
                b("alpha", 0.0, 1.0),
            ],
            Self::ModalSkyhook => {
                vec![b("lateral_damping", 0.0, 300e3), b("yaw_damping", 0.0, 300e3)]
            }
            Self::Lqg => vec![b("truck_force_n", 0.5e3, 40e3), b("stroke_m", 2e-3, 0.1)],
        }
    }

    /// The law with gains `x` (in the order of [`TunedLaw::bounds`]); the LQG is designed for
    /// the vehicle and control period of `base`.
    pub fn law(&self, x: &[f64], base: &SimulationConfig) -> Result<LawConfig<f64>, LqgError> {
        Ok(match self {
            Self::Nsv => LawConfig::Nsv(NsvGains { stiffness: x[0], damping: x[1] }),
            Self::Nsf => LawConfig::Nsf(NsfGains { stiffness: x[0], friction: x[1] }),
            Self::Skyhook => LawConfig::Skyhook(SkyhookGains { damping: x[0] }),
            Self::Groundhook => LawConfig::Groundhook(GroundhookGains { damping: x[0] }),
            Self::Hybrid => LawConfig::Hybrid(HybridGains {
                skyhook_damping: x[0],
                groundhook_damping: x[1],
                alpha: x[2],
            }),
            Self::ModalSkyhook => LawConfig::ModalSkyhook(ModalSkyhookGains {
                lateral_damping: x[0],
                yaw_damping: x[1],
                ..Default::default()
            }),
            Self::Lqg => {
                let weights = Self::lqg_weights(x);
                LawConfig::Lqg(design(&base.vehicle, base.control_period_s, &weights)?.gains)
            }
        })
    }

    /// The LQG weights of the tuned scales `x = [truck_force_n, stroke_m]`.
    fn lqg_weights(x: &[f64]) -> LqgWeights {
        LqgWeights { truck_force_n: x[0], stroke_m: x[1], ..Default::default() }
    }

    /// The starting gains: the controller crate's defaults (the presets' gains).
    pub fn start(&self) -> Vec<f64> {
        match self {
            Self::Nsv => {
                let g = NsvGains::<f64>::default();
                vec![g.stiffness, g.damping]
            }
            Self::Nsf => {
                let g = NsfGains::<f64>::default();
                vec![g.stiffness, g.friction]
            }
            Self::Skyhook => vec![SkyhookGains::<f64>::default().damping],
            Self::Groundhook => vec![GroundhookGains::<f64>::default().damping],
            Self::Hybrid => {
                let g = HybridGains::<f64>::default();
                vec![g.skyhook_damping, g.groundhook_damping, g.alpha]
            }
            Self::ModalSkyhook => {
                let g = ModalSkyhookGains::<f64>::default();
                vec![g.lateral_damping, g.yaw_damping]
            }
            Self::Lqg => {
                let w = LqgWeights::default();
                vec![w.truck_force_n, w.stroke_m]
            }
        }
    }
}

impl FromStr for TunedLaw {
    type Err = NameError;

    fn from_str(name: &str) -> Result<Self, NameError> {
        Ok(match name {
            "nsv" => Self::Nsv,
            "nsf" => Self::Nsf,
            "skyhook" => Self::Skyhook,
            "groundhook" => Self::Groundhook,
            "hybrid" => Self::Hybrid,
            "modal-skyhook" => Self::ModalSkyhook,
            "lqg" => Self::Lqg,
            _ => {
                return Err(NameError {
                    kind: "tuned law",
                    name: name.into(),
                    expected: Self::NAMES.to_vec(),
                });
            }
        })
    }
}

/// What the tuner minimises: a ride-comfort measure of the two floor points (over the leading
/// and trailing truck, lateral), as the ratio to the passive vehicle on the same speed and seed,
/// averaged over the floor points, speeds and seeds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Objective {
    /// `N_y = 6 a_YP95`, the lateral part of EN 12299 / UIC 513 `N_MV`.
    Nmv,
    /// The Wd-weighted RMS over the 5 s windows.
    WdRms,
    /// Sperling's `Wz` (lateral weighting).
    Sperling,
    /// The mean of the three ratios.
    Weighted,
}

impl Objective {
    /// The names `FromStr` accepts.
    pub const NAMES: [&'static str; 4] = ["nmv", "wd-rms", "sperling", "weighted"];
}

impl FromStr for Objective {
    type Err = NameError;

    fn from_str(name: &str) -> Result<Self, NameError> {
        Ok(match name {
            "nmv" => Self::Nmv,
            "wd-rms" => Self::WdRms,
            "sperling" => Self::Sperling,
            "weighted" => Self::Weighted,
            _ => {
                return Err(NameError {
                    kind: "objective",
                    name: name.into(),
                    expected: Self::NAMES.to_vec(),
                });
            }
        })
    }
}

/// How the tuned law drives the dampers.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Actuation {
    /// MR dampers commanded by the controller (the controller's other settings from the base
    /// config when it is MR, else the defaults).
    Mr,
    /// Ideal semi-active dampers (the bound).
    SemiActive,
}

impl Actuation {
    /// Its name (as `FromStr` reads it).
    pub fn name(&self) -> &'static str {
        match self {
            Self::Mr => "mr",
            Self::SemiActive => "semi-active",
        }
    }

    /// The suspension realising `law` on a run whose suspension is `base`: ideal semi-active
    /// dampers, or MR dampers whose controller is `base`'s with the law replaced (the default
    /// controller when `base` is not MR).
    pub fn suspension(&self, base: &Suspension, law: LawConfig<f64>) -> Suspension {
        match self {
            Self::SemiActive => Suspension::SemiActive { law },
            Self::Mr => {
                let (controller, plant_model) = match base {
                    Suspension::Mr { controller, plant_model } => {
                        (ControllerConfig { law, ..*controller }, *plant_model)
                    }
                    _ => (ControllerConfig { law, ..Default::default() }, None),
                };
                Suspension::Mr { controller, plant_model }
            }
        }
    }
}

impl FromStr for Actuation {
    type Err = NameError;

    fn from_str(name: &str) -> Result<Self, NameError> {
        match name {
            "mr" => Ok(Self::Mr),
            "semi-active" => Ok(Self::SemiActive),
            _ => Err(NameError {
                kind: "actuation",
                name: name.into(),
                expected: vec!["mr", "semi-active"],
            }),
        }
    }
}

/// A tuning study.
#[derive(Clone, Debug)]
pub struct TuneStudy {
    /// The base run (vehicle, track spectrum, duration, contact, …); its suspension is replaced.
    pub base: SimulationConfig,
    /// The law whose gains are tuned.
    pub law: TunedLaw,
    /// What is minimised.
    pub objective: Objective,
    /// MR dampers or the ideal semi-active bound.
    pub actuation: Actuation,
    /// Running speeds, m/s.
    pub speeds_m_s: Vec<f64>,
    /// Random-track seeds (empty: the base config's track as it is).
    pub seeds: Vec<u64>,
    /// Limit on the peak damper force, N: exceeding it is penalised (`None`: no limit).
    pub max_force_n: Option<f64>,
    /// Limit on the peak damper stroke |x_rel| about the static position, m: exceeding it is
    /// penalised (`None`: no limit).
    pub max_stroke_m: Option<f64>,
    /// The simplex search.
    pub search: SearchOptions,
    /// Points per gain of the Pareto sweep over the gains' bounds ([`GainGrid::spanning`]; 0:
    /// no sweep, no front).
    pub pareto_points: usize,
    /// Threads for the runs of one evaluation.
    pub threads: usize,
}

/// Where a tuning is ([`TuneStudy::run_with`]'s progress).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TuneProgress {
    /// The simplex evaluated its `count`-th gains; the best value so far.
    Evaluation {
        /// Evaluations so far.
        count: usize,
        /// The best objective value so far.
        best: f64,
    },
    /// A run of the Pareto sweep finished.
    ParetoRun {
        /// The sweep's runs (gain points × speeds × seeds).
        total: usize,
    },
}

/// The comfort ratios and constraint values of one set of gains.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Assessment {
    /// `N_y` ratio to passive (mean over floor points, speeds, seeds).
    pub nmv_ratio: f64,
    /// Its sample standard deviation over the runs (speeds × seeds).
    pub nmv_ratio_sd: f64,
    /// Wd-weighted RMS ratio to passive.
    pub wd_rms_ratio: f64,
    /// Sperling `Wz` ratio to passive.
    pub sperling_ratio: f64,
    /// Car-body lateral RMS acceleration ratio to passive.
    pub body_lateral_ratio: f64,
    /// Its sample standard deviation over the runs.
    pub body_lateral_ratio_sd: f64,
    /// Truck lateral RMS acceleration ratio to passive (mean of both trucks).
    pub truck_lateral_ratio: f64,
    /// Its sample standard deviation over the runs.
    pub truck_lateral_ratio_sd: f64,
    /// Largest |damper force| over dampers and runs, N.
    pub peak_force_n: f64,
    /// Largest damper stroke |x_rel − x_rel(0)| over dampers and runs, m.
    pub peak_stroke_m: f64,
    /// Largest EN 14363 bogie-criterion ratio (sliding RMS / limit) over the runs; NaN when the
    /// runs are too short for it.
    pub bogie_worst_ratio: f64,
    /// The objective's comfort ratio (before penalties).
    pub comfort: f64,
    /// The penalty added: `10 (F_peak/F_max − 1)²` above the force limit, the same for the
    /// stroke, `10 (r − 1)` above the bogie limit, 1000 for a run that failed.
    pub penalty: f64,
}

impl Assessment {
    /// What the simplex minimises: comfort + penalty (the penalty alone for a failed run).
    pub fn value(&self) -> f64 {
        if self.comfort.is_finite() { self.comfort + self.penalty } else { self.penalty }
    }
}

/// What one run contributes: the floor measures `[N_y, Wd RMS, Wz]` (means over the two floor
/// points), body and truck RMS, peak force and stroke, bogie ratio.
#[derive(Clone, Copy, Debug)]
struct RunMeasures {
    floor: [f64; 3],
    body_lateral: f64,
    truck_lateral: f64,
    peak_force: f64,
    peak_stroke: f64,
    bogie_ratio: f64,
}

/// The run's measures; an error when it is too short for ride comfort.
fn measure(result: &RunOutput) -> Result<RunMeasures, SimulationError> {
    let m = Measures::of(result);
    let mean = |x: [f64; 2]| 0.5 * (x[0] + x[1]);
    let floor = [
        mean(m.floor_n_y),
        0.5 * m.floor_wd_rms[0] + 0.5 * m.floor_wd_rms[1],
        mean(m.floor_sperling_wz),
    ];
    if result.summary.floor_comfort.is_none() || floor.iter().any(|x| x.is_nan()) {
        return Err(SimulationError::External(
            "the run is too short for ride comfort (5 s windows)".into(),
        ));
    }
    Ok(RunMeasures {
        floor,
        body_lateral: m.body_lateral_rms,
        truck_lateral: mean(m.truck_lateral_rms),
        peak_force: m.peak_force_n,
        peak_stroke: m.peak_stroke_m,
        bogie_ratio: m.bogie_worst_ratio,
    })
}

/// The runs' measures, or [`TuneError::Interrupted`] when one of them was told to stop (an
/// evaluation with a stopped run has no assessment).
fn unless_interrupted(
    runs: Vec<Result<Timed<RunMeasures>, SimulationError>>,
) -> Result<Vec<Result<RunMeasures, SimulationError>>, TuneError> {
    if runs.iter().any(|r| matches!(r, Err(SimulationError::Interrupted { .. }))) {
        return Err(TuneError::Interrupted);
    }
    Ok(runs.into_iter().map(|r| r.map(|t| t.value)).collect())
}

/// The result of [`TuneStudy::run`].
#[derive(Clone, Debug, Serialize)]
pub struct TuneReport {
    /// The tuned law.
    pub law: TunedLaw,
    /// The objective.
    pub objective: Objective,
    /// MR or ideal semi-active.
    pub actuation: Actuation,
    /// Speeds, m/s.
    pub speeds_m_s: Vec<f64>,
    /// Seeds.
    pub seeds: Vec<u64>,
    /// The gains' bounds (names and ranges).
    pub bounds: Vec<Bound>,
    /// The starting gains (the preset's) and their assessment.
    pub start_gains: Vec<f64>,
    /// The assessment of the starting gains.
    pub start: Assessment,
    /// The best gains found.
    pub best_gains: Vec<f64>,
    /// Their assessment.
    pub best: Assessment,
    /// Nelder–Mead iterations.
    pub iterations: u64,
    /// Every evaluation: gains, value, best so far.
    pub history: Vec<Evaluation>,
    /// Every evaluation's gains and full assessment.
    pub assessed: Vec<(Vec<f64>, Assessment)>,
    /// The Pareto sweep: every point of the gain grid with its assessment (the fronts are
    /// taken from these).
    pub swept: Vec<(Vec<f64>, Assessment)>,
}

impl TuneStudy {
    fn validate(&self) -> Result<(), TuneError> {
        if self.speeds_m_s.is_empty() {
            return Err(invalid("speeds", 0.0, "at least one speed"));
        }
        for &v in &self.speeds_m_s {
            if !(v.is_finite() && v > 0.0) {
                return Err(invalid("speeds", v * 3.6, "finite and > 0 km/h"));
            }
        }
        if let Some(f) = self.max_force_n
            && !(f.is_finite() && f > 0.0)
        {
            return Err(invalid("max_force", f, "finite and > 0 N"));
        }
        if let Some(x) = self.max_stroke_m
            && !(x.is_finite() && x > 0.0)
        {
            return Err(invalid("max_stroke", x, "finite and > 0 m"));
        }
        if !self.seeds.is_empty() && !matches!(self.base.track, TrackConfig::Random(_)) {
            return Err(invalid("seeds", self.seeds[0] as f64, "used with a random track only"));
        }
        Ok(())
    }

    /// The runs of one evaluation: every speed × seed with `suspension`.
    fn configs(&self, suspension: &Suspension) -> Vec<SimulationConfig> {
        let seeds: Vec<Option<u64>> = if self.seeds.is_empty() {
            vec![None]
        } else {
            self.seeds.iter().copied().map(Some).collect()
        };
        let mut configs = Vec::new();
        for &speed in &self.speeds_m_s {
            for seed in &seeds {
                let mut config = SimulationConfig {
                    suspension: suspension.clone(),
                    speed_m_s: speed,
                    ..self.base.clone()
                };
                if let (Some(seed), TrackConfig::Random(random)) = (seed, &mut config.track) {
                    random.seed = *seed;
                }
                configs.push(config);
            }
        }
        configs
    }

    fn run_measures(
        &self,
        suspension: &Suspension,
        stop: &(dyn Fn() -> bool + Sync),
    ) -> Result<Vec<Result<RunMeasures, SimulationError>>, TuneError> {
        let configs = self.configs(suspension);
        let configs: Vec<&SimulationConfig> = configs.iter().collect();
        unless_interrupted(outcomes(&configs, self.threads, stop, measure, |_| {}))
    }

    /// The suspension of gains `x`; `None` when the law cannot be built (an LQG design that
    /// failed).
    fn suspension(&self, x: &[f64]) -> Option<Suspension> {
        let law = self.law.law(x, &self.base).ok()?;
        Some(self.actuation.suspension(&self.base.suspension, law))
    }

    /// Every point of the gain grid ([`TuneStudy::pareto_points`] per gain) assessed, all their
    /// runs on the study's threads at once.
    fn pareto_sweep(
        &self,
        reference: &[RunMeasures],
        stop: &(dyn Fn() -> bool + Sync),
        progress: &(impl Fn(TuneProgress) + Sync),
    ) -> Result<Vec<(Vec<f64>, Assessment)>, TuneError> {
        if self.pareto_points == 0 {
            return Ok(Vec::new());
        }
        let grid = GainGrid::spanning(self.law, self.actuation, self.pareto_points);
        let points = grid.points().map_err(|e| TuneError::Optimiser(e.to_string()))?;
        let suspensions: Vec<Option<Suspension>> =
            points.iter().map(|x| self.suspension(x)).collect();
        let configs: Vec<SimulationConfig> =
            suspensions.iter().flatten().flat_map(|s| self.configs(s)).collect();
        let refs: Vec<&SimulationConfig> = configs.iter().collect();
        let total = refs.len();
        let runs = unless_interrupted(outcomes(&refs, self.threads, stop, measure, |_| {
            progress(TuneProgress::ParetoRun { total })
        }))?;
        // A point whose law could not be built has no runs (and is assessed as failed).
        let mut chunks = runs.chunks(reference.len());
        Ok(points
            .into_iter()
            .zip(&suspensions)
            .map(|(x, suspension)| {
                let runs = suspension.as_ref().and_then(|_| chunks.next()).unwrap_or(&[]);
                let assessment = self.assess_runs(reference, runs);
                (x, assessment)
            })
            .collect())
    }

    fn assess(
        &self,
        reference: &[RunMeasures],
        x: &[f64],
        stop: &(dyn Fn() -> bool + Sync),
    ) -> Result<Assessment, TuneError> {
        let runs = match self.suspension(x) {
            Some(suspension) => self.run_measures(&suspension, stop)?,
            None => Vec::new(),
        };
        Ok(self.assess_runs(reference, &runs))
    }

    /// The assessment of one set of gains from its runs (in the order of the reference's).
    fn assess_runs(
        &self,
        reference: &[RunMeasures],
        runs: &[Result<RunMeasures, SimulationError>],
    ) -> Assessment {
        let failed = runs.iter().any(|r| r.is_err());
        let runs: Vec<RunMeasures> = runs.iter().flatten().copied().collect();
        if failed || runs.len() != reference.len() {
            let nan = f64::NAN;
            return Assessment {
                nmv_ratio: nan,
                nmv_ratio_sd: nan,
                body_lateral_ratio_sd: nan,
                truck_lateral_ratio_sd: nan,
                wd_rms_ratio: nan,
                sperling_ratio: nan,
                body_lateral_ratio: nan,
                truck_lateral_ratio: nan,
                peak_force_n: nan,
                peak_stroke_m: nan,
                bogie_worst_ratio: nan,
                comfort: nan,
                penalty: 1000.0,
            };
        }
        let per_run = |f: &dyn Fn(&RunMeasures) -> f64| -> Vec<f64> {
            runs.iter().zip(reference).map(|(r, p)| f(r) / f(p)).collect()
        };
        let mean_ratio = |f: &dyn Fn(&RunMeasures) -> f64| mean_sd(&per_run(f)).0;
        let sd_ratio = |f: &dyn Fn(&RunMeasures) -> f64| mean_sd(&per_run(f)).1;
        let ratios = [0, 1, 2].map(|k| mean_ratio(&|m: &RunMeasures| m.floor[k]));
        let comfort = match self.objective {
            Objective::Nmv => ratios[0],
            Objective::WdRms => ratios[1],
            Objective::Sperling => ratios[2],
            Objective::Weighted => ratios.iter().sum::<f64>() / 3.0,
        };
        let peak_force_n = runs.iter().fold(0.0f64, |m, r| m.max(r.peak_force));
        let peak_stroke_m = runs.iter().fold(0.0f64, |m, r| m.max(r.peak_stroke));
        let bogie_worst_ratio = runs.iter().map(|r| r.bogie_ratio).fold(f64::NAN, f64::max);
        let mut penalty = 0.0;
        if let Some(limit) = self.max_force_n {
            penalty += 10.0 * (peak_force_n / limit - 1.0).max(0.0).powi(2);
        }
        if let Some(limit) = self.max_stroke_m {
            penalty += 10.0 * (peak_stroke_m / limit - 1.0).max(0.0).powi(2);
        }
        if bogie_worst_ratio > 1.0 {
            penalty += 10.0 * (bogie_worst_ratio - 1.0);
        }
        Assessment {
            nmv_ratio: ratios[0],
            wd_rms_ratio: ratios[1],
            sperling_ratio: ratios[2],
            nmv_ratio_sd: sd_ratio(&|m: &RunMeasures| m.floor[0]),
            body_lateral_ratio: mean_ratio(&|m: &RunMeasures| m.body_lateral),
            body_lateral_ratio_sd: sd_ratio(&|m: &RunMeasures| m.body_lateral),
            truck_lateral_ratio: mean_ratio(&|m: &RunMeasures| m.truck_lateral),
            truck_lateral_ratio_sd: sd_ratio(&|m: &RunMeasures| m.truck_lateral),
            peak_force_n,
            peak_stroke_m,
            bogie_worst_ratio,
            comfort,
            penalty,
        }
    }

    /// Runs the passive references once, then the simplex search from the preset's gains, then
    /// the Pareto sweep over the gains' bounds.
    pub fn run(&self) -> Result<TuneReport, TuneError> {
        self.run_with(&|| false, |_| {})
    }

    /// [`TuneStudy::run`], calling `progress` after every evaluation and every run of the
    /// Pareto sweep (e.g. for a progress bar; from the sweep's threads). Once `stop()` says so
    /// (asked before and during every run, e.g. whether the user pressed Ctrl-C), the runs stop
    /// and the tuning ends with [`TuneError::Interrupted`].
    pub fn run_with(
        &self,
        stop: &(dyn Fn() -> bool + Sync),
        progress: impl Fn(TuneProgress) + Sync,
    ) -> Result<TuneReport, TuneError> {
        self.validate()?;
        let reference = self
            .run_measures(&Suspension::Hydraulic {}, stop)?
            .into_iter()
            .collect::<Result<Vec<_>, _>>()
            .map_err(TuneError::Reference)?;
        let bounds = self.law.bounds();
        let start_gains = self.law.start();
        let assessed = Mutex::new(Vec::<(Vec<f64>, Assessment)>::new());
        let objective = |x: &[f64]| {
            let assessment = self.assess(&reference, x, stop)?;
            let mut assessed = assessed.lock().unwrap_or_else(|e| e.into_inner());
            assessed.push((x.to_vec(), assessment));
            let best =
                assessed.iter().map(|(_, a)| finite(a.value())).fold(f64::INFINITY, f64::min);
            progress(TuneProgress::Evaluation { count: assessed.len(), best });
            Ok(assessment.value())
        };
        let minimum = minimise(objective, &start_gains, &bounds, &self.search)?;
        let assessed = assessed.into_inner().unwrap_or_else(|e| e.into_inner());
        let swept = self.pareto_sweep(&reference, stop, &progress)?;
        Ok(TuneReport {
            law: self.law,
            objective: self.objective,
            actuation: self.actuation,
            speeds_m_s: self.speeds_m_s.clone(),
            seeds: self.seeds.clone(),
            start: self.assess(&reference, &start_gains, stop)?,
            best: self.assess(&reference, &minimum.x, stop)?,
            bounds,
            start_gains,
            best_gains: minimum.x,
            iterations: minimum.iterations,
            history: minimum.history,
            assessed,
            swept,
        })
    }
}

/// The indices of the points not dominated in both coordinates (both minimised): no other
/// point is ≤ in both and < in one. Non-finite points are never on the front; equal points
/// are all kept. Sorted by the first coordinate.
pub fn pareto_front(points: &[(f64, f64)]) -> Vec<usize> {
    let finite = |p: &(f64, f64)| p.0.is_finite() && p.1.is_finite();
    let mut front: Vec<usize> = (0..points.len())
        .filter(|&i| {
            finite(&points[i])
                && !points.iter().any(|q| {
                    finite(q)
                        && q.0 <= points[i].0
                        && q.1 <= points[i].1
                        && (q.0 < points[i].0 || q.1 < points[i].1)
                })
        })
        .collect();
    front.sort_by(|&a, &b| points[a].0.total_cmp(&points[b].0));
    front
}

/// The second coordinate of a Pareto front against the comfort ratio.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TradeOff {
    /// Truck (bogie) lateral RMS acceleration ratio to passive.
    BogieAcceleration,
    /// Peak damper force, N.
    DamperForce,
}

impl TradeOff {
    /// Its value in an assessment.
    pub fn of(&self, a: &Assessment) -> f64 {
        match self {
            Self::BogieAcceleration => a.truck_lateral_ratio,
            Self::DamperForce => a.peak_force_n,
        }
    }
}

impl TuneReport {
    /// The points of the Pareto sweep on the front of comfort (the objective's ratio) against
    /// `trade_off`, as CSV: `comfort,<trade-off>,<gain names…>`, by increasing comfort ratio
    /// (the non-dominated set of the grid over the gains' bounds, [`pareto_front`]).
    pub fn pareto_csv(&self, trade_off: TradeOff) -> String {
        let mut csv = String::from(match trade_off {
            TradeOff::BogieAcceleration => "comfort,truck_lateral_ratio",
            TradeOff::DamperForce => "comfort,peak_force_n",
        });
        for b in &self.bounds {
            csv.push(',');
            csv.push_str(b.name);
        }
        csv.push('\n');
        for i in self.front(trade_off) {
            let (x, a) = &self.swept[i];
            csv.push_str(&format!("{},{}", a.comfort, trade_off.of(a)));
            for x in x {
                csv.push_str(&format!(",{x}"));
            }
            csv.push('\n');
        }
        csv
    }

    /// The indices into [`TuneReport::swept`] of the Pareto front of comfort against
    /// `trade_off`, by increasing comfort ratio ([`pareto_front`]).
    pub fn front(&self, trade_off: TradeOff) -> Vec<usize> {
        let points: Vec<(f64, f64)> =
            self.swept.iter().map(|(_, a)| (a.comfort, trade_off.of(a))).collect();
        pareto_front(&points)
    }

    /// The convergence history as CSV: `evaluation,value,best,<gain names…>`.
    pub fn history_csv(&self) -> String {
        let mut csv = String::from("evaluation,value,best");
        for b in &self.bounds {
            csv.push(',');
            csv.push_str(b.name);
        }
        csv.push('\n');
        for e in &self.history {
            csv.push_str(&format!("{},{},{}", e.index, e.value, e.best));
            for x in &e.x {
                csv.push_str(&format!(",{x}"));
            }
            csv.push('\n');
        }
        csv
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rosenbrock `(1 − x)² + 100 (y − x²)²`, minimum 0 at (1, 1), from (−1.2, 1) in the box
    /// [−2, 2]²: found to 1e-3.
    #[test]
    fn nelder_mead_finds_the_rosenbrock_minimum() {
        let rosenbrock = |x: &[f64]| (1.0 - x[0]).powi(2) + 100.0 * (x[1] - x[0] * x[0]).powi(2);
        let bounds = [
            Bound { name: "x", lower: -2.0, upper: 2.0 },
            Bound { name: "y", lower: -2.0, upper: 2.0 },
        ];
        let options = SearchOptions { max_iterations: 2000, tolerance: 1e-14, initial_step: 0.1 };
        let m = minimise(|x| Ok(rosenbrock(x)), &[-1.2, 1.0], &bounds, &options).unwrap();
        assert!((m.x[0] - 1.0).abs() < 1e-3 && (m.x[1] - 1.0).abs() < 1e-3, "{:?}", m.x);
        assert!(m.value < 1e-6, "{}", m.value);
        // the history's best is monotone and ends at the minimum
        assert!(m.history.windows(2).all(|w| w[1].best <= w[0].best));
        assert_eq!(m.history.last().unwrap().best, m.value);
    }

    /// A minimum on a bound is reached (the sin² transform keeps the bound reachable): the
    /// parabola `(x − 3)²` on [0, 2] has its minimum at 2.
    #[test]
    fn a_bound_is_reachable_and_never_exceeded() {
        let bounds = [Bound { name: "x", lower: 0.0, upper: 2.0 }];
        let options = SearchOptions { max_iterations: 200, tolerance: 1e-12, initial_step: 0.25 };
        let m = minimise(|x| Ok((x[0] - 3.0).powi(2)), &[0.5], &bounds, &options).unwrap();
        assert!((m.x[0] - 2.0).abs() < 1e-4, "{:?}", m.x);
        assert!(m.history.iter().all(|e| (0.0..=2.0).contains(&e.x[0])));
    }

    /// The objective's first error is the search's result, also while the first simplex is
    /// built, and the objective is not called after it.
    #[test]
    fn an_objective_error_ends_the_search() {
        use std::sync::atomic::{AtomicUsize, Ordering};
        let bounds = [
            Bound { name: "x", lower: 0.0, upper: 2.0 },
            Bound { name: "y", lower: 0.0, upper: 2.0 },
        ];
        let calls = AtomicUsize::new(0);
        for fail_at in [1, 6] {
            calls.store(0, Ordering::Relaxed);
            let objective = |x: &[f64]| match calls.fetch_add(1, Ordering::Relaxed) + 1 {
                n if n == fail_at => Err(TuneError::Interrupted),
                _ => Ok(x[0] * x[0] + x[1]),
            };
            let error = minimise(objective, &[1.0, 1.0], &bounds, &SearchOptions::default());
            assert!(matches!(error, Err(TuneError::Interrupted)), "{fail_at}: {error:?}");
            assert_eq!(calls.load(Ordering::Relaxed), fail_at);
        }
    }

    /// The front of a known set: the points of the staircase survive, the dominated ones and
    /// the NaN do not; duplicates on the front are both kept.
    #[test]
    fn pareto_front_of_a_known_set() {
        let points = [
            (1.0, 5.0),
            (2.0, 3.0),
            (3.0, 3.5),
            (4.0, 1.0),
            (2.0, 3.0),
            (f64::NAN, 0.0),
            (5.0, 1.0),
            (0.5, 9.0),
        ];
        assert_eq!(pareto_front(&points), vec![7, 0, 1, 4, 3]);
        // brute force on a grid: the front of points on the line x + y = 1 is all of them
        let line: Vec<(f64, f64)> =
            (0..11).map(|k| (k as f64 / 10.0, 1.0 - k as f64 / 10.0)).collect();
        assert_eq!(pareto_front(&line).len(), 11);
    }

    /// A stop that says so once the first evaluation is reported ends the tuning with
    /// `Interrupted` and no further evaluation or Pareto run; a stop from the start runs not
    /// even the passive references (nothing is reported).
    #[test]
    fn a_stop_ends_the_tuning_interrupted() {
        use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
        let study = TuneStudy {
            base: SimulationConfig { duration_s: 6.0, ..SimulationConfig::default() },
            law: TunedLaw::Skyhook,
            objective: Objective::Nmv,
            actuation: Actuation::Mr,
            speeds_m_s: vec![300.0 / 3.6],
            seeds: vec![1],
            max_force_n: None,
            max_stroke_m: None,
            search: SearchOptions { max_iterations: 5, ..SearchOptions::default() },
            pareto_points: 3,
            threads: 1,
        };
        let (told, evaluations, pareto_runs) =
            (AtomicBool::new(false), AtomicUsize::new(0), AtomicUsize::new(0));
        let count = |step: TuneProgress| {
            let counter = match step {
                TuneProgress::Evaluation { .. } => &evaluations,
                TuneProgress::ParetoRun { .. } => &pareto_runs,
            };
            counter.fetch_add(1, Ordering::Relaxed);
            told.store(true, Ordering::Relaxed);
        };
        let error = study.run_with(&|| told.load(Ordering::Relaxed), count).unwrap_err();
        assert!(matches!(error, TuneError::Interrupted), "{error}");
        assert_eq!(
            (evaluations.load(Ordering::Relaxed), pareto_runs.load(Ordering::Relaxed)),
            (1, 0)
        );
        let error = study.run_with(&|| true, count).unwrap_err();
        assert!(matches!(error, TuneError::Interrupted), "{error}");
        assert_eq!((evaluations.into_inner(), pareto_runs.into_inner()), (1, 0));
    }

    #[test]
    fn names_parse_and_bad_input_is_named() {
        for name in TunedLaw::NAMES {
            let law: TunedLaw = name.parse().unwrap();
            assert_eq!(law.bounds().len(), law.start().len());
            let base = SimulationConfig::default();
            let law = law.law(&law.start(), &base).unwrap();
            let config = ControllerConfig { law, ..Default::default() };
            assert_eq!(config.validate(), Ok(()), "{name}");
        }
        // A scale outside what the design accepts is an error naming it, not a panic.
        let error = TunedLaw::Lqg.law(&[0.0, 0.02], &SimulationConfig::default()).unwrap_err();
        assert!(error.to_string().contains("lqg.truck_force_n"), "{error}");
        for name in Objective::NAMES {
            assert!(name.parse::<Objective>().is_ok());
        }
        assert!(
            "lqr".parse::<TunedLaw>().unwrap_err().to_string().starts_with("unknown tuned law")
        );
        let bounds = [Bound { name: "x", lower: 1.0, upper: 0.0 }];
        let error = minimise(|x| Ok(x[0]), &[0.5], &bounds, &SearchOptions::default()).unwrap_err();
        assert!(error.to_string().contains("bounds.upper"), "{error}");
    }
}
