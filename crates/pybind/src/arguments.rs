//! The arguments of a run as Python gives them: a suspension (preset name, schema dict/TOML or
//! `Controller`), a track (schema dict or measured arrays), the spectrum name, and the keyword
//! options of the 15-DOF entry points applied over a configuration
//! ([`study::overrides::RunOverrides`]). Conversion only: the rules are `study`'s.

use crate::control::Controller;
use crate::convert::{Samples, config_from, type_name};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use study::overrides::{OverrideError, RunOverrides};
use study::run::Run;
use vehicle::simulation::{SimulationConfig, SimulationError, Suspension};
use vehicle::track::{SampledRails, Track, TrackConfig, TrackSpectrum};

/// A run's error as `ValueError`.
pub(crate) fn simulation_error(error: SimulationError) -> PyErr {
    PyValueError::new_err(error.to_string())
}

/// Which preset table a suspension name is looked up in.
#[derive(Clone, Copy)]
pub(crate) enum Presets {
    /// [`study::names::suspension`]: the 15-DOF vehicle's gains.
    Vehicle,
    /// [`study::names::quarter_car_law`]: the quarter car's gains (thesis §5.2).
    QuarterCar,
}

/// A suspension argument: a preset name, a dict/TOML of the `Suspension` schema (`kind =
/// "hydraulic" | "mr" | "active"`) or a `Controller` (its configuration drives four MR dampers).
/// Returns the suspension and a label (the preset name, the controller's law, or "configured").
pub(crate) fn suspension_from(
    value: &Bound<'_, PyAny>,
    name: &str,
    presets: Presets,
) -> PyResult<(Suspension, String)> {
    if let Ok(controller) = value.cast::<Controller>() {
        let config = controller.get().config();
        let label = format!("mr-{}", controller.getattr("law")?.extract::<String>()?);
        return Ok((Suspension::Mr { controller: config, plant_model: None }, label));
    }
    if let Ok(preset) = value.extract::<String>()
        && !preset.contains('=')
        && !preset.contains('\n')
    {
        let found = match presets {
            Presets::Vehicle => study::names::suspension(&preset),
            Presets::QuarterCar => study::names::quarter_car_law(&preset),
        };
        return found.map(|s| (s, preset.clone())).map_err(|e| {
            PyValueError::new_err(format!(
                "`{name}`: {e}; or a dict like {{\"kind\": \"mr\", \"controller\": {{...}}}}"
            ))
        });
    }
    let suspension: Suspension =
        crate::convert::parse_toml(&crate::convert::toml_text(value, name)?, name)?;
    Ok((suspension, "configured".into()))
}

/// A track argument: a dict of the `TrackConfig` schema (`kind = "random" | "ideal" | "sinusoid"
/// | "bump" | "measured"`), or a `(distance, left, right)` triple of 1-d arrays (m) of measured
/// rail irregularity (distances strictly increasing).
enum TrackArgument {
    /// A track configuration (built by the run).
    Config(TrackConfig),
    /// Measured rails, linearly interpolated between samples, zero outside.
    Arrays(SampledRails),
}

fn track_from(value: &Bound<'_, PyAny>) -> PyResult<TrackArgument> {
    if value.cast::<PyDict>().is_ok() {
        return Ok(TrackArgument::Config(config_from(Some(value), "track")?));
    }
    let is_sequence =
        value.is_instance_of::<pyo3::types::PyTuple>() || value.is_instance_of::<PyList>();
    if !is_sequence {
        return Err(PyTypeError::new_err(format!(
            "`track` must be a dict (a track configuration) or a (distance, left, right) tuple \
             of 1-d arrays, got {}",
            type_name(value)
        )));
    }
    if value.len()? != 3 {
        return Err(PyValueError::new_err(format!(
            "`track` must hold 3 arrays (distance, left, right), got {}",
            value.len()?
        )));
    }
    let names = ["track[0] (distance)", "track[1] (left)", "track[2] (right)"];
    let mut arrays: [Vec<f64>; 3] = Default::default();
    for (k, slot) in arrays.iter_mut().enumerate() {
        let samples = Samples::Array(Samples::extract_array(&value.get_item(k)?, names[k], 2)?);
        samples.require_finite(names[k])?;
        if let Samples::Array(values) = samples {
            *slot = values;
        }
    }
    let [distance, left, right] = arrays;
    let rails = SampledRails::from_table(distance, left, right)
        .map_err(|e| PyValueError::new_err(format!("`track`: {e}")))?;
    Ok(TrackArgument::Arrays(rails))
}

/// Parses a spectrum name ([`study::names::spectrum`]).
fn spectrum_from(name: &str) -> PyResult<TrackSpectrum> {
    study::names::spectrum(name).map_err(|e| PyValueError::new_err(format!("`spectrum`: {e}")))
}

/// The options every 15-DOF entry point shares, applied over a base configuration.
pub(crate) struct RunOptions<'a, 'py> {
    pub(crate) speed_kmh: Option<f64>,
    pub(crate) speed_m_s: Option<f64>,
    pub(crate) duration_s: Option<f64>,
    pub(crate) dt_s: Option<f64>,
    pub(crate) spectrum: Option<&'a str>,
    pub(crate) track: Option<&'a Bound<'py, PyAny>>,
    pub(crate) config: Option<&'a Bound<'py, PyAny>>,
}

impl RunOptions<'_, '_> {
    /// [`RunOptions::build`] with the random track's `seed` too (`None`: the config's).
    pub(crate) fn build_seeded(&self, seed: Option<&Bound<'_, PyAny>>) -> PyResult<Run> {
        let seed = seed.filter(|s| !s.is_none()).map(|s| crate::convert::unsigned(s, "seed"));
        self.build_with(seed.transpose()?)
    }

    /// The base configuration: `config`, then the keyword overrides (not the suspension/seed).
    pub(crate) fn build(&self) -> PyResult<Run> {
        self.build_with(None)
    }

    /// `config`, then the keywords as [`study::overrides::RunOverrides`] (measured arrays as
    /// `track` are the run's rails, apart from the configuration).
    fn build_with(&self, seed: Option<u64>) -> PyResult<Run> {
        let mut config: SimulationConfig = config_from(self.config, "config")?;
        let given = self.track.filter(|t| !t.is_none()).map(track_from).transpose()?;
        let (track, rails) = match given {
            Some(TrackArgument::Config(track)) => (Some(track), None),
            Some(TrackArgument::Arrays(measured)) => {
                (None, Some(std::sync::Arc::new(Track::Sampled(measured))))
            }
            None => (None, None),
        };
        let overrides = RunOverrides {
            speed_kmh: self.speed_kmh,
            speed_m_s: self.speed_m_s,
            duration_s: self.duration_s,
            dt_s: self.dt_s,
            track,
            seed,
            spectrum: self.spectrum.map(spectrum_from).transpose()?,
            ..RunOverrides::default()
        };
        overrides.apply(&mut config, rails.is_some()).map_err(override_error)?;
        Ok(Run { config, rails })
    }
}

/// An override's error as `ValueError`.
pub(crate) fn override_error(error: OverrideError) -> PyErr {
    PyValueError::new_err(error.to_string())
}
