//! The roller-rig study of thesis chapter 3 as a simulation grid: the passive-on MR suspension
//! at each constant current and each speed, with the creep contact, on a random track.
//!
//! Per cell: the lateral comfort `N_y = 6 a_YP95` at the worse floor point (UIC 513 / EN 12299,
//! thesis eq. 3.2), the Wd-weighted RMS of the car-body lateral acceleration, the 95th percentile
//! of the 1 s RMS of the truck-frame lateral acceleration (the worse truck), and the EN 14363
//! stability flag. Per speed the best current is the one with the lowest `N_y`.
//!
//! A damper force scale `s` stands in for stiffer or softer dampers of the same law (the thesis's
//! type-A ≈ 20 kN and type-B dampers against the type-C parameters of docs/physics.md §1):
//! [`mr_model::VepParams::force_scaled`], exactly `s` times the type-C force for the same motion.
//! The grid's files (CSV, SVG heat map) are [`crate::writers::write_rig_csv`] and
//! [`crate::writers::write_rig_heatmap`].

use controller::{ControllerConfig, LawConfig, PassiveOnGains};
use mr_model::FieldError;
use ride_comfort::{Weighting, WeightingFilter, percentile};
use serde::Serialize;
use vehicle::contact::ContactModel;
use vehicle::lateral::dof;
use vehicle::signal::rms;
use vehicle::simulation::{
    SimulationConfig, SimulationError, Suspension, simulate_on_track_until, track_for,
};

use crate::batch::run_all;

/// One cell of the grid.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RigCell {
    /// Speed, m/s.
    pub speed_m_s: f64,
    /// Coil current, A.
    pub current_a: f64,
    /// `6 a_YP95` at the worse floor point (`None`: run shorter than one 5 s window).
    pub n_y: Option<f64>,
    /// Wd-weighted RMS of the car-body centre lateral acceleration, m/s².
    pub body_wd_rms: f64,
    /// 95th percentile of the 1 s RMS of the truck lateral acceleration, worse truck, m/s².
    pub bogie_p95_1s_rms: f64,
    /// EN 14363 bogie criterion holds (`None`: run shorter than 100 m).
    pub stable: Option<bool>,
}

/// The grid, cells speed-major (`cells[s * currents.len() + c]`), and per speed the index of
/// the best current.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RigGrid {
    /// Speeds, m/s.
    pub speeds_m_s: Vec<f64>,
    /// Currents, A.
    pub currents_a: Vec<f64>,
    /// Cells, speed-major.
    pub cells: Vec<RigCell>,
    /// Per speed, the index into `currents_a` with the lowest `N_y` (`None` without comfort).
    pub best_current: Vec<Option<usize>>,
}

/// Runs the grid on `threads` threads: `base` with contact forced to creep, its damper scaled by
/// `force_scale` (> 0; 1 = type C) and the suspension replaced by passive-on MR dampers at each
/// current (A) of `currents`, at each speed (m/s) of `speeds`. `done(k)` is called as cell `k`
/// finishes (progress). The first failing run's error is returned; once `stop()` says so, the
/// cells are stopped and the error is [`SimulationError::Interrupted`] ([`run_all`]).
pub fn rig_grid(
    base: &SimulationConfig,
    speeds: &[f64],
    currents: &[f64],
    force_scale: f64,
    threads: usize,
    stop: &(dyn Fn() -> bool + Sync),
    done: impl Fn(usize) + Sync,
) -> Result<RigGrid, SimulationError> {
    if !(force_scale.is_finite() && force_scale > 0.0) {
        return Err(SimulationError::Invalid(FieldError::new(
            "force_scale",
            force_scale,
            "finite and > 0",
        )));
    }
    let damper = base.damper.force_scaled(force_scale);
    let cell_config = |speed: f64, current: f64| SimulationConfig {
        contact: ContactModel::Creep,
        speed_m_s: speed,
        damper,
        suspension: Suspension::Mr {
            controller: ControllerConfig {
                law: LawConfig::PassiveOn(PassiveOnGains { current }),
                damper,
                ..Default::default()
            },
            plant_model: None,
        },
        ..base.clone()
    };
    // The track of a speed is the same for every current (it depends on the track config and
    // the distance run): generated once per speed, not once per cell.
    let tracks = run_all(speeds.len(), threads, stop, |s| track_for(&cell_config(speeds[s], 0.0)))
        .into_iter()
        .map(|track| track.map(|timed| timed.value))
        .collect::<Result<Vec<_>, _>>()?;
    let count = speeds.len() * currents.len();
    let results = run_all(count, threads, stop, |k| {
        let (s, current) = (k / currents.len(), currents[k % currents.len()]);
        let (speed, track) = (speeds[s], &tracks[s]);
        let config = cell_config(speed, current);
        let result = simulate_on_track_until(&config, track, stop);
        done(k);
        let result = result?;
        let fs = 1.0 / config.dt_s;
        let record = &result.record;
        let body = WeightingFilter::new(Weighting::Wd, fs)
            .map_err(|e| SimulationError::External(e.to_string()))?
            .apply(record.acceleration(dof::BODY_LATERAL));
        let window = (fs.round() as usize).max(1);
        let bogie = dof::TRUCK_LATERAL
            .map(|i| {
                let rms_1s: Vec<f64> =
                    record.acceleration(i).chunks_exact(window).map(rms).collect();
                percentile(&rms_1s, 0.95).unwrap_or(0.0)
            })
            .into_iter()
            .fold(0.0, f64::max);
        let summary = &result.summary;
        Ok(RigCell {
            speed_m_s: speed,
            current_a: current,
            n_y: summary.floor_comfort.as_ref().map(|c| c[0].n_y.max(c[1].n_y)),
            body_wd_rms: rms(&body),
            bogie_p95_1s_rms: bogie,
            stable: summary.bogie_stability.as_ref().map(|b| b.stable),
        })
    });
    let cells: Vec<RigCell> =
        results.into_iter().map(|r| r.map(|timed| timed.value)).collect::<Result<_, _>>()?;
    let best_current = (0..speeds.len())
        .map(|s| {
            let row = &cells[s * currents.len()..(s + 1) * currents.len()];
            row.iter()
                .enumerate()
                .filter_map(|(c, cell)| cell.n_y.map(|n| (c, n)))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .map(|(c, _)| c)
        })
        .collect();
    Ok(RigGrid { speeds_m_s: speeds.to_vec(), currents_a: currents.to_vec(), cells, best_current })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small grid: cells in speed-major order with their inputs, the best current the one of
    /// lowest N_y, and more current giving more damper force at the same speed (the Wd RMS
    /// differs between 0 A and 2 A).
    #[test]
    fn grid_cells_are_ordered_and_the_best_current_has_the_lowest_comfort_index() {
        let base = SimulationConfig { duration_s: 6.0, ..Default::default() };
        let speeds = [120.0 / 3.6, 160.0 / 3.6];
        let currents = [0.0, 2.0];
        let grid = rig_grid(&base, &speeds, &currents, 1.0, 2, &|| false, |_| {}).unwrap();
        assert_eq!(grid.cells.len(), 4);
        for (k, cell) in grid.cells.iter().enumerate() {
            assert_eq!(cell.speed_m_s, speeds[k / 2]);
            assert_eq!(cell.current_a, currents[k % 2]);
            assert!(cell.body_wd_rms > 0.0 && cell.bogie_p95_1s_rms > 0.0);
            assert!(cell.stable.is_some() && cell.n_y.is_some());
        }
        for (s, best) in grid.best_current.iter().enumerate() {
            let best = best.unwrap();
            let row = &grid.cells[2 * s..2 * s + 2];
            assert!(row.iter().all(|c| c.n_y.unwrap() >= row[best].n_y.unwrap()));
        }
        assert_ne!(grid.cells[0].body_wd_rms, grid.cells[1].body_wd_rms);
        assert!(rig_grid(&base, &speeds, &currents, 0.0, 1, &|| false, |_| {}).is_err());
    }

    /// Told to stop after a few asks, a grid of 60 s cells (each asked about 235 times when it
    /// runs to its end) ends interrupted within a few asks per cell: the two cells under way
    /// stop, the others never start. A stop from the start runs no cell.
    #[test]
    fn a_stop_ends_the_grid_interrupted() {
        use crate::batch::testing::StopAfter;
        use std::sync::atomic::{AtomicUsize, Ordering};
        let base = SimulationConfig { duration_s: 60.0, ..Default::default() };
        let (speeds, currents) = ([120.0 / 3.6, 160.0 / 3.6], [0.0, 1.0, 2.0]);
        let stop = StopAfter::new(10);
        let done = AtomicUsize::new(0);
        let error = rig_grid(&base, &speeds, &currents, 1.0, 2, &|| stop.stop(), |_| {
            done.fetch_add(1, Ordering::Relaxed);
        })
        .unwrap_err();
        assert!(matches!(error, SimulationError::Interrupted { .. }), "{error}");
        assert!(stop.asks() <= 10 + 2 * (speeds.len() + 6), "{} asks", stop.asks());
        assert!(done.into_inner() <= 2, "only the cells under way end");
        let done = AtomicUsize::new(0);
        let error = rig_grid(&base, &speeds, &currents, 1.0, 2, &|| true, |_| {
            done.fetch_add(1, Ordering::Relaxed);
        })
        .unwrap_err();
        assert!(matches!(error, SimulationError::Interrupted { time_s } if time_s == 0.0));
        assert_eq!(done.into_inner(), 0);
    }
}
