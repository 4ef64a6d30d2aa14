//! Suspensions side by side on the same tracks: every suspension × seed run, the ratios of each
//! run's car-body RMS accelerations to the reference suspension's on the same seed, and their mean
//! ± sample standard deviation over the seeds.

use serde::Serialize;
use vehicle::simulation::{
    SimulationConfig, SimulationError, SimulationResult, Summary, Suspension,
};
use vehicle::track::{Track, TrackConfig};

use crate::batch::run_all;
use crate::run::Run;
use crate::shared_tracks::SharedTracks;

/// The suspensions a comparison runs when none are named: the passive reference of thesis
/// Table 5.5, the MR dampers at zero current, and its two MR laws (clipped NSV, NSF).
pub const DEFAULT_SUSPENSIONS: [&str; 4] = ["passive", "passive-off", "clipped-nsv", "nsf"];

/// One run of a comparison.
#[derive(Clone, Debug)]
pub struct ComparedRun {
    /// The suspension's label (its preset name).
    pub suspension: String,
    /// The random track's seed, when the comparison is over seeds.
    pub seed: Option<u64>,
    /// Summary statistics.
    pub summary: Summary,
    /// The whole run (time series), when asked for ([`Comparison::run`]'s `keep_records`).
    pub result: Option<SimulationResult>,
    /// Wall time, s.
    pub wall_time_s: f64,
}

/// Ratios of one run to the reference run on the same track.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Ratios {
    /// Car-body lateral RMS acceleration ratio.
    pub body_lateral: f64,
    /// Car-body yaw RMS acceleration ratio.
    pub body_yaw: f64,
    /// Car-body roll RMS acceleration ratio.
    pub body_roll: f64,
    /// Truck lateral RMS acceleration ratios (leading, trailing).
    pub truck_lateral: [f64; 2],
    /// Truck yaw RMS acceleration ratios (leading, trailing).
    pub truck_yaw: [f64; 2],
}

impl Ratios {
    /// `run / reference`, NaN where the reference is 0.
    pub fn of(run: &Summary, reference: &Summary) -> Self {
        let ratio = |a: f64, b: f64| if b > 0.0 { a / b } else { f64::NAN };
        Self {
            body_lateral: ratio(run.body_lateral_rms, reference.body_lateral_rms),
            body_yaw: ratio(run.body_yaw_rms, reference.body_yaw_rms),
            body_roll: ratio(run.body_roll_rms, reference.body_roll_rms),
            truck_lateral: [0, 1]
                .map(|i| ratio(run.truck_lateral_rms[i], reference.truck_lateral_rms[i])),
            truck_yaw: [0, 1].map(|i| ratio(run.truck_yaw_rms[i], reference.truck_yaw_rms[i])),
        }
    }
}

/// Mean and sample standard deviation (n − 1; 0 for a single value) of `values`.
pub fn mean_sd(values: &[f64]) -> (f64, f64) {
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    let sd = if values.len() > 1 {
        (values.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
    } else {
        0.0
    };
    (mean, sd)
}

/// The ratios of one suspension over the seeds, with their statistics.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SeedStatistics {
    /// The suspension's label.
    pub suspension: String,
    /// Car-body lateral ratio per seed.
    pub lateral_ratios: Vec<f64>,
    /// Car-body yaw ratio per seed.
    pub yaw_ratios: Vec<f64>,
    /// Mean and standard deviation of the lateral ratios.
    pub lateral_ratio_mean: f64,
    /// Standard deviation of the lateral ratios.
    pub lateral_ratio_sd: f64,
    /// Mean of the yaw ratios.
    pub yaw_ratio_mean: f64,
    /// Standard deviation of the yaw ratios.
    pub yaw_ratio_sd: f64,
}

/// Every suspension on every track, the first suspension the reference.
#[derive(Clone, Debug)]
pub struct Comparison {
    /// Suspension labels, reference first.
    pub suspensions: Vec<String>,
    /// The seeds (one `None` when the base config's track is used as it is).
    pub seeds: Vec<Option<u64>>,
    /// The runs, seed by seed, each seed's in the order of `suspensions`.
    pub runs: Vec<ComparedRun>,
}

/// Why a comparison could not be run.
#[derive(Debug)]
pub enum ComparisonError {
    /// No suspension was given.
    NoSuspension,
    /// Seeds were given but the base config's track is not random.
    SeedsNeedARandomTrack,
    /// A run failed: its label, seed and error.
    Run {
        /// The suspension's label.
        suspension: String,
        /// The seed, if any.
        seed: Option<u64>,
        /// What went wrong.
        error: SimulationError,
    },
}

impl std::fmt::Display for ComparisonError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::NoSuspension => write!(f, "name at least one suspension"),
            Self::SeedsNeedARandomTrack => {
                write!(f, "seeds apply to a random track; the config's track is not random")
            }
            Self::Run { suspension, seed: Some(seed), error } => {
                write!(f, "{suspension} (seed {seed}): {error}")
            }
            Self::Run { suspension, seed: None, error } => write!(f, "{suspension}: {error}"),
        }
    }
}

impl std::error::Error for ComparisonError {}

impl Comparison {
    /// Runs every `suspensions` entry (label, suspension) on the base run's track (its rails if
    /// it has them), or on the random track of each of `seeds`, on `threads` threads.
    /// `keep_records` keeps each run's time series (for writing them); otherwise each run is
    /// summarised as it runs, so memory grows with neither the duration nor the number of runs.
    /// Every run's configuration is validated before any starts. `stop` is asked now and then
    /// by every run (e.g. whether the user pressed Ctrl-C; a stopped run fails with
    /// [`SimulationError::Interrupted`]); `done` is called as each run finishes (progress).
    pub fn run(
        base: &Run,
        suspensions: &[(String, Suspension)],
        seeds: &[u64],
        threads: usize,
        keep_records: bool,
        stop: &(dyn Fn() -> bool + Sync),
        done: impl Fn(&str, Option<u64>) + Sync,
    ) -> Result<Self, ComparisonError> {
        if suspensions.is_empty() {
            return Err(ComparisonError::NoSuspension);
        }
        let seed_list: Vec<Option<u64>> = if seeds.is_empty() {
            vec![None]
        } else {
            if base.rails.is_some() || !matches!(base.config.track, TrackConfig::Random(_)) {
                return Err(ComparisonError::SeedsNeedARandomTrack);
            }
            seeds.iter().map(|&s| Some(s)).collect()
        };
        let mut runs = Vec::new();
        for &seed in &seed_list {
            for (label, suspension) in suspensions {
                let mut run = base.clone();
                run.config.suspension = suspension.clone();
                if let (Some(seed), TrackConfig::Random(random)) = (seed, &mut run.config.track) {
                    random.seed = seed;
                }
                run.validate().map_err(|error| ComparisonError::Run {
                    suspension: label.clone(),
                    seed,
                    error,
                })?;
                runs.push((label.clone(), seed, run));
            }
        }
        let simulate = |i: usize, track: &Track| {
            let (label, seed, run) = &runs[i];
            let outcome = if keep_records {
                run.simulate_on(track, stop).map(|r| (r.summary.clone(), Some(r)))?
            } else {
                (run.summarise_on(track, stop)?, None)
            };
            done(label, *seed);
            Ok(outcome)
        };
        // Every suspension of a seed runs on the same track: given rails, or the seed's random
        // track generated once for all of them.
        let outcomes = match &base.rails {
            Some(rails) => run_all(runs.len(), threads, stop, |i| simulate(i, rails)),
            None => {
                let configs: Vec<&SimulationConfig> =
                    runs.iter().map(|(_, _, run)| &run.config).collect();
                SharedTracks::new(&configs).run_all(&configs, threads, stop, simulate)
            }
        };
        let mut compared = Vec::with_capacity(runs.len());
        for ((label, seed, _), outcome) in runs.into_iter().zip(outcomes) {
            let timed = outcome.map_err(|error| ComparisonError::Run {
                suspension: label.clone(),
                seed,
                error,
            })?;
            let (summary, result) = timed.value;
            compared.push(ComparedRun {
                suspension: label,
                seed,
                summary,
                result,
                wall_time_s: timed.wall_time_s,
            });
        }
        Ok(Self {
            suspensions: suspensions.iter().map(|(l, _)| l.clone()).collect(),
            seeds: seed_list,
            runs: compared,
        })
    }

    /// The runs of one seed (index into `seeds`), reference first.
    pub fn runs_of_seed(&self, seed: usize) -> &[ComparedRun] {
        let n = self.suspensions.len();
        &self.runs[seed * n..(seed + 1) * n]
    }

    /// Each run's ratios to the reference run on its seed, in the order of `runs`.
    pub fn ratios(&self) -> Vec<Ratios> {
        let n = self.suspensions.len();
        self.runs
            .chunks(n)
            .flat_map(|chunk| chunk.iter().map(|r| Ratios::of(&r.summary, &chunk[0].summary)))
            .collect()
    }

    /// Per suspension: the car-body lateral and yaw ratios over the seeds with mean ± sd.
    pub fn seed_statistics(&self) -> Vec<SeedStatistics> {
        let n = self.suspensions.len();
        let ratios = self.ratios();
        self.suspensions
            .iter()
            .enumerate()
            .map(|(k, name)| {
                let lateral: Vec<f64> =
                    ratios.iter().skip(k).step_by(n).map(|r| r.body_lateral).collect();
                let yaw: Vec<f64> = ratios.iter().skip(k).step_by(n).map(|r| r.body_yaw).collect();
                let ((lm, ls), (ym, ys)) = (mean_sd(&lateral), mean_sd(&yaw));
                SeedStatistics {
                    suspension: name.clone(),
                    lateral_ratios: lateral,
                    yaw_ratios: yaw,
                    lateral_ratio_mean: lm,
                    lateral_ratio_sd: ls,
                    yaw_ratio_mean: ym,
                    yaw_ratio_sd: ys,
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use vehicle::simulation::{SimulationConfig, simulate};

    #[test]
    fn mean_and_sample_deviation() {
        assert_eq!(mean_sd(&[2.0]), (2.0, 0.0));
        let (mean, sd) = mean_sd(&[1.0, 2.0, 3.0, 4.0]);
        assert_eq!(mean, 2.5);
        assert!((sd - (5.0f64 / 3.0).sqrt()).abs() < 1e-15);
    }

    /// The reference's own ratios are exactly 1 on every seed; a second suspension's ratios are
    /// its RMS over the reference's, seed by seed (independent runs of `simulate`).
    #[test]
    fn ratios_are_to_the_reference_on_the_same_seed() {
        let base = SimulationConfig { duration_s: 6.0, ..SimulationConfig::default() };
        let suspensions: Vec<(String, Suspension)> = ["passive", "active-skyhook"]
            .iter()
            .map(|n| (n.to_string(), Suspension::preset(n).unwrap()))
            .collect();
        let run = Run { config: base.clone(), rails: None };
        let comparison =
            Comparison::run(&run, &suspensions, &[3, 4], 2, false, &|| false, |_, _| {}).unwrap();
        let stats = comparison.seed_statistics();
        assert_eq!(stats[0].lateral_ratios, vec![1.0, 1.0]);
        for (i, seed) in [3u64, 4].into_iter().enumerate() {
            let run = |name: &str| {
                let mut config = SimulationConfig {
                    suspension: Suspension::preset(name).unwrap(),
                    ..base.clone()
                };
                if let TrackConfig::Random(r) = &mut config.track {
                    r.seed = seed;
                }
                simulate(&config).unwrap().summary.body_lateral_rms
            };
            assert_eq!(stats[1].lateral_ratios[i], run("active-skyhook") / run("passive"));
        }
        assert!(comparison.runs.iter().all(|r| r.result.is_none()));
        assert!(matches!(
            Comparison::run(&run, &[], &[], 1, false, &|| false, |_, _| {}),
            Err(ComparisonError::NoSuspension)
        ));
    }

    /// Seeds need the base run's random track; every run is validated before any starts (the
    /// error names the suspension); a stop request ends the runs with `Interrupted`.
    #[test]
    fn bad_comparisons_are_refused_before_running_and_a_stop_ends_them() {
        let short = SimulationConfig { duration_s: 0.5, ..SimulationConfig::default() };
        let passive = [("passive".to_string(), Suspension::default())];
        let ideal = Run {
            config: SimulationConfig { track: TrackConfig::Ideal {}, ..short.clone() },
            rails: None,
        };
        let rails = Run {
            config: short.clone(),
            rails: Some(std::sync::Arc::new(vehicle::track::Track::Ideal)),
        };
        for base in [&ideal, &rails] {
            let refused = Comparison::run(base, &passive, &[1], 1, false, &|| false, |_, _| {});
            assert!(matches!(refused, Err(ComparisonError::SeedsNeedARandomTrack)));
        }
        let mut bad = crate::names::suspension("clipped-nsv").unwrap();
        if let Suspension::Mr { controller, .. } = &mut bad {
            controller.damper.stiffness = -1.0;
        }
        let suspensions = [passive[0].clone(), ("broken".to_string(), bad)];
        let started = std::sync::atomic::AtomicUsize::new(0);
        let base = Run { config: short, rails: None };
        let error = Comparison::run(&base, &suspensions, &[], 1, false, &|| false, |_, _| {
            started.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        })
        .unwrap_err();
        assert!(error.to_string().starts_with("broken: "), "{error}");
        assert_eq!(started.into_inner(), 0, "no run starts before every config is checked");
        let stopped = Comparison::run(&base, &passive, &[], 1, false, &|| true, |_, _| {});
        assert!(matches!(
            stopped,
            Err(ComparisonError::Run { error: SimulationError::Interrupted { .. }, .. })
        ));
    }
}
