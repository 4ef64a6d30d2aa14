//! A configured 15-DOF run as a front end holds it: the configuration and, when the user gave
//! measured rails apart from it (Python's `track=(distance, left, right)`), that track, shared
//! by the runs of a batch; run whole or until the user interrupts.

use std::sync::Arc;

use vehicle::simulation::{
    SimulationConfig, SimulationError, SimulationResult, Summary, simulate_on_track_until,
    summarise_on_track_until,
};
use vehicle::track::Track;

/// A run: its configuration and the rails given apart from it, if any.
#[derive(Clone, Debug)]
pub struct Run {
    /// The configuration (its track is used unless `rails` are given).
    pub config: SimulationConfig,
    /// Measured rails given apart from the configuration (shared, not copied, by a batch).
    pub rails: Option<Arc<Track>>,
}

impl Run {
    /// Validates the configuration (the time grid bounds the record's size: at most 5·10⁶ steps).
    pub fn validate(&self) -> Result<(), SimulationError> {
        self.config.validate().map(|_| ())
    }

    /// Runs it (on the given rails if any, else on the configured track), stopped with
    /// [`SimulationError::Interrupted`] as soon as `stop()` says so (it is asked every few
    /// hundred steps, e.g. whether the user pressed Ctrl-C).
    pub fn simulate_until(
        &self,
        stop: &dyn Fn() -> bool,
    ) -> Result<SimulationResult, SimulationError> {
        self.on_track(|track| self.simulate_on(track, stop))
    }

    /// [`Run::simulate_until`] summarised as it runs, keeping no record (memory does not grow
    /// with the duration beyond what ride comfort needs); the summary is the record's, bit for
    /// bit.
    pub fn summarise_until(&self, stop: &dyn Fn() -> bool) -> Result<Summary, SimulationError> {
        self.on_track(|track| self.summarise_on(track, stop))
    }

    /// [`Run::simulate_until`] on `track` (the run's rails, or its configured track built once
    /// for a batch).
    pub(crate) fn simulate_on(
        &self,
        track: &Track,
        stop: &dyn Fn() -> bool,
    ) -> Result<SimulationResult, SimulationError> {
        simulate_on_track_until(&self.config, track, stop)
    }

    /// [`Run::summarise_until`] on `track`.
    pub(crate) fn summarise_on(
        &self,
        track: &Track,
        stop: &dyn Fn() -> bool,
    ) -> Result<Summary, SimulationError> {
        summarise_on_track_until(&self.config, track, stop)
    }

    /// `simulate(track)` on the given rails, else on the configured track.
    fn on_track<R>(
        &self,
        simulate: impl FnOnce(&Track) -> Result<R, SimulationError>,
    ) -> Result<R, SimulationError> {
        match &self.rails {
            Some(track) => simulate(track),
            None => simulate(&self.config.validated()?.track()?),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use vehicle::simulation::simulate;
    use vehicle::track::{Sinusoid, TrackConfig};

    fn short() -> SimulationConfig {
        SimulationConfig {
            duration_s: 0.5,
            suspension: crate::names::suspension("clipped-nsv").unwrap(),
            ..SimulationConfig::default()
        }
    }

    #[test]
    fn a_run_not_stopped_is_the_whole_run_bit_for_bit() {
        let run = Run { config: short(), rails: None };
        let unstopped = run.simulate_until(&|| false).unwrap();
        assert_eq!(unstopped.record, simulate(&run.config).unwrap().record);
    }

    #[test]
    fn given_rails_replace_the_configured_track() {
        let sinusoid = Sinusoid { amplitude_m: 2e-3, ..Sinusoid::default() };
        let rails = Arc::new(Track::Sinusoid(sinusoid));
        // The configured track is random; the given rails are what the run uses.
        let run = Run { config: short(), rails: Some(rails.clone()) };
        let on_rails = SimulationConfig { track: TrackConfig::Sinusoid(sinusoid), ..short() };
        let expected = simulate(&on_rails).unwrap();
        assert_eq!(run.simulate_until(&|| false).unwrap().record, expected.record);
        assert_ne!(expected.record, simulate(&short()).unwrap().record);
    }

    /// The streamed summary is the recorded run's, on the configured track and on given rails.
    #[test]
    fn a_summarised_run_has_the_whole_runs_summary() {
        let rails =
            Arc::new(Track::Sinusoid(Sinusoid { amplitude_m: 2e-3, ..Sinusoid::default() }));
        for run in
            [Run { config: short(), rails: None }, Run { config: short(), rails: Some(rails) }]
        {
            let whole = run.simulate_until(&|| false).unwrap();
            assert_eq!(run.summarise_until(&|| false).unwrap(), whole.summary);
        }
        let error = Run { config: short(), rails: None }.summarise_until(&|| true).unwrap_err();
        assert!(matches!(error, SimulationError::Interrupted { .. }), "{error}");
    }

    #[test]
    fn a_stop_request_ends_the_run_early_and_a_bad_config_is_refused() {
        let run = Run { config: short(), rails: None };
        let error = run.simulate_until(&|| true).unwrap_err();
        let SimulationError::Interrupted { time_s } = error else { panic!("{error}") };
        assert!(time_s < 0.5, "{time_s}");
        let bad = Run { config: SimulationConfig { dt_s: 0.0, ..short() }, rails: None };
        assert!(matches!(bad.validate(), Err(SimulationError::Invalid(e)) if e.field == "dt_s"));
    }
}
