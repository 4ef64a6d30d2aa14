//! A configured 15-DOF run as a front end holds it: the configuration and, when the user gave
//! measured rails apart from it (Python's `track=(distance, left, right)`), that track, shared
//! by the runs of a batch; run whole or until the user interrupts.

use std::sync::Arc;

use vehicle::simulation::{
    SimulationConfig, SimulationError, SimulationResult, simulate_on_track_until, simulate_until,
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
        match &self.rails {
            Some(track) => simulate_on_track_until(&self.config, track, stop),
            None => simulate_until(&self.config, stop),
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
