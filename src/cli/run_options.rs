//! What `compare` and `simulate` share: the run options (TOML config plus flags) and the
//! presets they name.

use std::path::{Path, PathBuf};

use clap::Args;
use mr_model::DamperModel;
use study::overrides::RunOverrides;
use vehicle::simulation::{SimulationConfig, Suspension};
use vehicle::track::{TrackConfig, TrackSpectrum};

use super::CliError;

/// Options shared by `compare` and `simulate`.
#[derive(Args, Debug, Clone)]
pub struct RunOptions {
    /// TOML run configuration (see `examples/`); flags below override it.
    #[arg(long)]
    config: Option<PathBuf>,
    /// Running speed, km/h (converted to m/s).
    #[arg(long)]
    speed: Option<f64>,
    /// Simulated time, s.
    #[arg(long)]
    duration: Option<f64>,
    /// Seed of the random track.
    #[arg(long)]
    seed: Option<u64>,
    /// Track spectrum of the random track: german-low, german-high or chinese.
    #[arg(long)]
    spectrum: Option<String>,
    /// Wheel–rail contact: thesis-spring (the thesis's lateral spring) or creep (Kalker creep
    /// with the config's `[creep]` parameters).
    #[arg(long)]
    contact: Option<String>,
    /// The MR dampers' parameter file (from `mrtrain damper fit`): the plant's dampers, and for
    /// a VEP file the controller's model too; a Bouc–Wen or Spencer file is the plant only.
    #[arg(long)]
    damper: Option<PathBuf>,
    /// Print JSON (the summary) instead of the table.
    #[arg(long)]
    pub(super) json: bool,
}

impl RunOptions {
    /// The damper file's model, if `--damper` names one.
    pub(super) fn damper(&self) -> Result<Option<DamperModel<f64>>, CliError> {
        self.damper
            .as_deref()
            .map(|path| study::damper_file::read(path).map_err(CliError::input))
            .transpose()
    }

    /// The presets `names`, each MR controller's damper model that of `--damper` when given
    /// ([`study::damper_file::for_controller`]).
    pub(super) fn suspensions(&self, names: &[String]) -> Result<Vec<Suspension>, CliError> {
        let damper = self.damper()?;
        let fitted = |suspension| match &damper {
            Some(model) => study::damper_file::for_controller(suspension, model),
            None => suspension,
        };
        names.iter().map(|name| preset(name).map(fitted)).collect()
    }

    /// The run configuration: defaults, then the TOML file, then the flags
    /// ([`study::overrides::RunOverrides`]).
    pub(super) fn config(&self) -> Result<SimulationConfig, CliError> {
        let mut config = match &self.config {
            Some(path) => read_toml(path)?,
            None => SimulationConfig::default(),
        };
        let overrides = RunOverrides {
            speed_kmh: self.speed,
            duration_s: self.duration,
            seed: self.seed,
            spectrum: self.spectrum.as_deref().map(spectrum).transpose()?,
            contact: self
                .contact
                .as_deref()
                .map(|name| {
                    study::names::contact(name)
                        .map_err(|e| CliError::input(format!("--contact: {e}")))
                })
                .transpose()?,
            damper: self.damper()?,
            ..RunOverrides::default()
        };
        overrides.apply(&mut config, false).map_err(|e| {
            let flag = match e.field() {
                "speed_kmh" => "--speed",
                "duration_s" => "--duration",
                "seed" => "--seed",
                "spectrum" => "--spectrum",
                other => other,
            };
            CliError::input(format!("{flag}: {e}"))
        })?;
        config.validate().map_err(|e| CliError::input(e.to_string()))?;
        Ok(config)
    }
}

pub(super) fn read_toml<T: serde::de::DeserializeOwned>(path: &Path) -> Result<T, CliError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| CliError::input(format!("cannot read config {}: {e}", path.display())))?;
    toml::from_str(&text).map_err(|e| {
        let message = e.message().trim().replace('\n', " ");
        let line = error_line(&text, &e);
        let source = text.lines().nth(line - 1).unwrap_or("").trim();
        CliError::input(format!("config {} line {line} (`{source}`): {message}", path.display()))
    })
}

/// The line (1-based) a TOML error is about: the offending key's own line for an unknown field
/// (the parser reports the table header it sits under), else the line of the error's span.
fn error_line(text: &str, error: &toml::de::Error) -> usize {
    let start = error.span().map_or(0, |span| span.start);
    let line_of = |offset: usize| text[..offset.min(text.len())].matches('\n').count() + 1;
    let unknown = error
        .message()
        .strip_prefix("unknown field `")
        .and_then(|rest| rest.split_once('`'))
        .map(|(key, _)| key);
    if let Some(key) = unknown {
        let mut offset = start;
        for line in text[start.min(text.len())..].split_inclusive('\n') {
            let trimmed = line.trim_start();
            if trimmed.strip_prefix(key).is_some_and(|rest| rest.trim_start().starts_with('=')) {
                return line_of(offset);
            }
            offset += line.len();
        }
    }
    line_of(start)
}

pub(super) fn preset(name: &str) -> Result<Suspension, CliError> {
    study::names::suspension(name).map_err(|e| CliError::input(e.to_string()))
}

pub(super) fn spectrum(name: &str) -> Result<TrackSpectrum, CliError> {
    study::names::spectrum(name).map_err(|e| CliError::input(format!("--spectrum: {e}")))
}

pub(super) fn describe_track(config: &SimulationConfig) -> String {
    match &config.track {
        TrackConfig::Random(r) => format!(
            "{:?} random track (seed {}, wavelengths {}–{} m)",
            r.spectrum, r.seed, r.min_wavelength_m, r.max_wavelength_m
        ),
        other => format!("{other:?}"),
    }
}

/// One item of `--seeds`: a seed `7` or an inclusive range `1..32`.
pub(super) fn parse_seeds(item: &str) -> Result<Vec<u64>, String> {
    let number = |s: &str| {
        s.trim().parse::<u64>().map_err(|_| format!("`{s}` is not a seed (a non-negative integer)"))
    };
    match item.split_once("..") {
        None => Ok(vec![number(item)?]),
        Some((first, last)) => {
            let (first, last) = (number(first)?, number(last)?);
            if last < first || last - first >= 100_000 {
                return Err(format!(
                    "`{item}`: a range runs from a first to a last seed (at most 100000 seeds)"
                ));
            }
            Ok((first..=last).collect())
        }
    }
}
