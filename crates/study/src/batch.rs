//! Independent runs on all cores: [`vehicle::simulation::run_batch`] with each run's wall time,
//! a clear error for a run that did not finish, and a stop (e.g. the user's Ctrl-C) that the
//! runs not yet started obey by not starting.

use std::time::Instant;

use vehicle::simulation::{SimulationError, run_batch};

/// A run's value and how long it took.
#[derive(Clone, Debug)]
pub struct Timed<R> {
    /// What the run produced (e.g. its summary).
    pub value: R,
    /// Wall time of the run, s.
    pub wall_time_s: f64,
}

/// Runs `run(0) … run(count − 1)` on up to `threads` threads (at least one) and returns their
/// outcomes in index order. A run whose thread panicked is reported as an error, not lost.
/// `stop()` is asked before each run: once it says so, the runs not yet started are not run
/// and end with [`SimulationError::Interrupted`] at 0 s (`run` passes `stop` on to stop the
/// runs under way, e.g. [`vehicle::simulation::simulate_until`]).
pub fn run_all<R: Send>(
    count: usize,
    threads: usize,
    stop: &(dyn Fn() -> bool + Sync),
    run: impl Fn(usize) -> Result<R, SimulationError> + Sync,
) -> Vec<Result<Timed<R>, SimulationError>> {
    run_batch(count, threads.max(1), |i| {
        if stop() {
            return Err(SimulationError::Interrupted { time_s: 0.0 });
        }
        let started = Instant::now();
        run(i).map(|value| Timed { value, wall_time_s: started.elapsed().as_secs_f64() })
    })
    .into_iter()
    .map(|outcome| {
        outcome.unwrap_or_else(|| Err(SimulationError::External("the run did not finish".into())))
    })
    .collect()
}

/// The number of threads to use by default: every core.
pub fn default_threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicUsize, Ordering};

    #[test]
    fn outcomes_come_back_in_order_with_errors_in_place() {
        let outcomes = run_all(9, 3, &|| false, |i| {
            if i == 4 { Err(SimulationError::External("four".into())) } else { Ok(i * i) }
        });
        for (i, outcome) in outcomes.iter().enumerate() {
            match outcome {
                Ok(timed) => assert_eq!(timed.value, i * i),
                Err(e) => assert_eq!((i, e.to_string().contains("four")), (4, true)),
            }
        }
    }

    /// A stop that says so before the batch starts: no run is run, each ends interrupted.
    #[test]
    fn a_stopped_batch_runs_nothing() {
        let ran = AtomicUsize::new(0);
        let outcomes = run_all(5, 2, &|| true, |i| {
            ran.fetch_add(1, Ordering::Relaxed);
            Ok(i)
        });
        assert_eq!(ran.into_inner(), 0);
        assert_eq!(outcomes.len(), 5);
        assert!(outcomes.iter().all(|o| matches!(o, Err(SimulationError::Interrupted { .. }))));
    }
}

/// Test helpers shared by the studies' tests.
#[cfg(test)]
pub(crate) mod testing {
    use std::sync::atomic::{AtomicUsize, Ordering};

    /// A stop that says "go on" to its first `after` asks and "stop" from then on, counting
    /// the asks: how far a batch went after it was told to stop, without timing it.
    pub(crate) struct StopAfter {
        after: usize,
        asks: AtomicUsize,
    }

    impl StopAfter {
        pub(crate) fn new(after: usize) -> Self {
            Self { after, asks: AtomicUsize::new(0) }
        }

        /// The stop itself (pass `&|| stop.stop()`).
        pub(crate) fn stop(&self) -> bool {
            self.asks.fetch_add(1, Ordering::Relaxed) >= self.after
        }

        /// How often it was asked.
        pub(crate) fn asks(&self) -> usize {
            self.asks.load(Ordering::Relaxed)
        }
    }
}
