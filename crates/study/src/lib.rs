//! The study layer between the simulator (`vehicle`, `ride-comfort`) and the two front ends (the
//! `mrtrain` CLI and the Python package): what both need and neither should write twice.
//!
//! - [`names`]: every preset and spectrum name, one spelling and one error text;
//! - [`batch`]: independent runs on all cores, keeping only what the caller asks for, until told
//!   to stop;
//! - [`comparison`]: suspensions × seeds, ratios to a reference, mean ± standard deviation;
//! - [`damper_rig`]: one MR damper under a law's controller on the test rig (a sinusoidal stroke);
//! - [`damper_file`]: a fitted damper parameter file applied to a run (plant and controller);
//! - [`overrides`]: the flags and keywords a front end applies over a run configuration;
//! - [`report`]: a comparison as the text tables the CLI prints (thesis Tables 5.5/5.6 layout);
//! - [`rig`]: the roller-rig grid of thesis chapter 3 (passive-on currents × speeds);
//! - [`run`]: a configured run (with rails given apart from the config), whole or until stopped;
//! - `shared_tracks`: one generated track for the runs of a batch that drive over the same one;
//! - [`stability`]: the names of the linear stability study (vehicles, linear dampers);
//! - [`sweep`]: a grid or list of runs as serialisable run descriptions, run on threads into a
//!   tidy table (the table the CLI's `sweep` and the Python `mrtrain.sweep` give);
//! - [`thesis`]: the thesis's reference tables;
//! - [`track_samples`]: the track a run uses, sampled as a measured-track CSV holds it;
//! - [`tune`]: a law's gains tuned for ride comfort (Nelder–Mead, bounded, penalised constraints);
//! - [`writers`]: summary CSV/JSON, amplitude spectra, time series and the rig grid on disk.

pub mod batch;
pub mod comparison;
pub mod damper_file;
pub mod damper_rig;
pub mod names;
pub mod overrides;
pub mod report;
pub mod rig;
pub mod run;
mod shared_tracks;
pub mod stability;
pub mod sweep;
pub mod thesis;
pub mod track_samples;
pub mod tune;
pub mod writers;
