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
//!
//! The grid is a sweep ([`rig_sweep`]: speeds × currents on that base) run by the sweep engine
//! ([`crate::sweep::execute`], the cells of a speed on one shared track), its cells read from the
//! sweep's rows ([`RigCell::of`]); the Python package runs the same sweep on Dask. The grid's files (CSV, SVG heat map) are [`crate::writers::write_rig_csv`] and
//! [`crate::writers::write_rig_heatmap`].

use controller::{ControllerConfig, LawConfig, PassiveOnGains};
use mr_model::FieldError;
use serde::Serialize;
use vehicle::contact::ContactModel;
use vehicle::simulation::{SimulationConfig, SimulationError, Suspension};

use crate::sweep::{Grid, Row, Sweep, SweepError, execute};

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
    /// 95th percentile of the 1 s RMS of the truck lateral acceleration, worse truck, m/s²
    /// (0 for a run shorter than 1 s).
    pub bogie_p95_1s_rms: f64,
    /// EN 14363 bogie criterion holds (`None`: run shorter than 100 m).
    pub stable: Option<bool>,
}

impl RigCell {
    /// The cell of a sweep run at `speed_m_s` (m/s) and `current_a` (A) from the run's measures
    /// ([`crate::sweep::Measures`]): `N_y` at the two floor points, the car-body Wd RMS (m/s²),
    /// the trucks' 95th-percentile 1 s RMS (m/s², NaN when unmeasured) and the EN 14363 flag.
    pub fn new(
        speed_m_s: f64,
        current_a: f64,
        floor_n_y: [f64; 2],
        body_wd_rms: f64,
        truck_p95_1s_rms: [f64; 2],
        stable: Option<bool>,
    ) -> Self {
        let n_y = floor_n_y[0].max(floor_n_y[1]);
        Self {
            speed_m_s,
            current_a,
            n_y: (!n_y.is_nan()).then_some(n_y),
            body_wd_rms,
            bogie_p95_1s_rms: truck_p95_1s_rms.into_iter().fold(0.0, f64::max),
            stable,
        }
    }

    /// The cell of a row of the rig's sweep ([`rig_sweep`]; a row without a current is at 0 A).
    pub fn of(row: &Row) -> Self {
        let m = &row.measures;
        Self::new(
            row.columns.speed_m_s,
            row.columns.current_a.unwrap_or(0.0),
            m.floor_n_y,
            m.body_lateral_wd_rms,
            m.truck_lateral_p95_1s_rms,
            m.stable,
        )
    }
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

impl RigGrid {
    /// The grid of `cells`, speed-major over `speeds_m_s` (m/s) × `currents_a` (A) as
    /// [`rig_sweep`] lists its runs, with the best current of each speed; an error when there
    /// are no currents, or the cells are not the grid's points in that order.
    pub fn of_cells(
        speeds_m_s: Vec<f64>,
        currents_a: Vec<f64>,
        cells: Vec<RigCell>,
    ) -> Result<Self, GridCellsError> {
        let columns = currents_a.len();
        let expected = speeds_m_s.len() * columns;
        if columns == 0 || cells.len() != expected {
            return Err(GridCellsError::Count { expected, found: cells.len() });
        }
        let point = |k: usize| (speeds_m_s[k / columns], currents_a[k % columns]);
        let misplaced =
            cells.iter().enumerate().find(|(k, c)| (c.speed_m_s, c.current_a) != point(*k));
        if let Some((index, cell)) = misplaced {
            return Err(GridCellsError::Misplaced {
                index,
                at: (cell.speed_m_s, cell.current_a),
                expected: point(index),
            });
        }
        let best_current = cells
            .chunks(columns)
            .map(|row| {
                row.iter()
                    .enumerate()
                    .filter_map(|(c, cell)| cell.n_y.map(|n| (c, n)))
                    .min_by(|a, b| a.1.total_cmp(&b.1))
                    .map(|(c, _)| c)
            })
            .collect();
        Ok(Self { speeds_m_s, currents_a, cells, best_current })
    }
}

/// Why cells do not make a grid ([`RigGrid::of_cells`]).
#[derive(Clone, Debug, PartialEq)]
pub enum GridCellsError {
    /// Not one cell per speed and current (or no currents).
    Count {
        /// Speeds × currents.
        expected: usize,
        /// Cells given.
        found: usize,
    },
    /// A cell at another grid point than its place's (rows of another grid, or reordered).
    Misplaced {
        /// The cell's index.
        index: usize,
        /// Its speed (m/s) and current (A).
        at: (f64, f64),
        /// The speed (m/s) and current (A) of its place.
        expected: (f64, f64),
    },
}

impl std::fmt::Display for GridCellsError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Count { expected, found } => {
                write!(
                    f,
                    "rig grid: {found} cells for {expected} (speeds × currents, at least one current)"
                )
            }
            Self::Misplaced { index, at, expected } => write!(
                f,
                "rig cell {index} is at {} m/s and {} A, not at the grid's {} m/s and {} A",
                at.0, at.1, expected.0, expected.1
            ),
        }
    }
}

impl std::error::Error for GridCellsError {}

/// The grid as a sweep: `base` with contact forced to creep, its damper scaled by
/// `force_scale` (> 0; 1 = type C) in the plant and in the controller (the controller's other
/// settings the defaults), and the passive-on law at each current (A) of `currents` — the
/// sweep's current axis — at each speed (km/h) of `speeds_kmh`. Its runs
/// ([`Sweep::runs`]) are the grid's cells, speed-major. Both axes must be non-empty.
pub fn rig_sweep(
    base: &SimulationConfig,
    speeds_kmh: &[f64],
    currents: &[f64],
    force_scale: f64,
) -> Result<Sweep, SimulationError> {
    if !(force_scale.is_finite() && force_scale > 0.0) {
        return Err(SimulationError::Invalid(FieldError::new(
            "force_scale",
            force_scale,
            "finite and > 0",
        )));
    }
    if speeds_kmh.is_empty() || currents.is_empty() {
        return Err(SimulationError::External(format!(
            "the rig grid needs at least one speed and one current, not {} and {}",
            speeds_kmh.len(),
            currents.len()
        )));
    }
    let damper = base.damper.force_scaled(force_scale);
    // The law is the current axis's; the one here only makes the base an MR suspension.
    let law = LawConfig::PassiveOn(PassiveOnGains::default());
    let base = SimulationConfig {
        contact: ContactModel::Creep,
        damper,
        suspension: Suspension::Mr {
            controller: ControllerConfig { law, damper, ..Default::default() },
            plant_model: None,
        },
        ..base.clone()
    };
    let grid =
        Grid { speeds_kmh: speeds_kmh.to_vec(), currents_a: currents.to_vec(), ..Grid::default() };
    Ok(Sweep { base: Some(base), grid: Some(grid), runs: vec![] })
}

/// Runs the grid of [`rig_sweep`] on `threads` threads by the sweep engine
/// ([`crate::sweep::execute`]: the cells of a speed share one track). `done(k)` is called as
/// cell `k` finishes (progress). The first failing cell's error is returned; once `stop()` says
/// so, the cells are stopped and the error is [`SimulationError::Interrupted`].
pub fn rig_grid(
    base: &SimulationConfig,
    speeds_kmh: &[f64],
    currents: &[f64],
    force_scale: f64,
    threads: usize,
    stop: &(dyn Fn() -> bool + Sync),
    done: impl Fn(usize) + Sync,
) -> Result<RigGrid, SimulationError> {
    let unwrap = |error: SweepError| match error {
        SweepError::Run { error, .. } => error,
        other => SimulationError::External(other.to_string()),
    };
    let runs = rig_sweep(base, speeds_kmh, currents, force_scale)?.runs().map_err(unwrap)?;
    let rows = execute(&runs, threads, stop, done).map_err(unwrap)?;
    let speeds_m_s = runs.iter().step_by(currents.len()).map(|r| r.columns.speed_m_s);
    let cells = rows.iter().map(RigCell::of).collect();
    // The rows are the sweep's own runs, in its order: the cells are the grid's points.
    RigGrid::of_cells(speeds_m_s.collect(), currents.to_vec(), cells)
        .map_err(|e| SimulationError::External(e.to_string()))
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
        let speeds = [120.0, 160.0];
        let currents = [0.0, 2.0];
        let grid = rig_grid(&base, &speeds, &currents, 1.0, 2, &|| false, |_| {}).unwrap();
        assert_eq!(grid.cells.len(), 4);
        for (k, cell) in grid.cells.iter().enumerate() {
            assert_eq!(cell.speed_m_s, speeds[k / 2] / 3.6);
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
        for (speeds, currents, scale, field) in [
            (&speeds[..], &currents[..], 0.0, "force_scale"),
            (&[][..], &currents[..], 1.0, "one speed"),
            (&speeds[..], &[][..], 1.0, "one current"),
            (&[-50.0][..], &currents[..], 1.0, "speed_m_s"),
        ] {
            let error = rig_grid(&base, speeds, currents, scale, 1, &|| false, |_| {});
            let error = error.unwrap_err().to_string();
            assert!(error.contains(field), "{field}: {error}");
        }
    }

    /// The numbers of a small grid (force scale 2) as the rig grid gave them before it became a
    /// sweep (its own cell configs on `batch::run_all`, commit 9c749a5), to the bit.
    #[test]
    fn the_grid_keeps_the_numbers_it_had_before_it_was_a_sweep() {
        let base = SimulationConfig { duration_s: 6.0, ..Default::default() };
        let grid = rig_grid(&base, &[120.0, 160.0], &[0.0, 2.0], 2.0, 2, &|| false, |_| {});
        let pinned = [
            (0.7141397095586608, 0.06028422406269742, 0.9797112540246753, true),
            (4.460828737184558, 0.26722196456885333, 1.0656878500786082, true),
            (1.7800770749291615, 0.07545798345905787, 6.949050838760721, false),
            (2.3436343906450356, 0.26678043031381027, 0.6111943653821504, true),
        ];
        let grid = grid.unwrap();
        for (cell, (n_y, body, bogie, stable)) in grid.cells.iter().zip(pinned) {
            let n_y_bits = cell.n_y.map(f64::to_bits);
            assert_eq!(n_y_bits, Some(f64::to_bits(n_y)), "{cell:?}");
            assert_eq!(cell.body_wd_rms.to_bits(), f64::to_bits(body), "{cell:?}");
            assert_eq!(cell.bogie_p95_1s_rms.to_bits(), f64::to_bits(bogie), "{cell:?}");
            assert_eq!(cell.stable, Some(stable), "{cell:?}");
        }
        assert_eq!(grid.best_current, [Some(0), Some(0)]);
    }

    /// A cell takes the worse floor point's `N_y` (none when neither was measured) and the worse
    /// truck's percentile (0 when neither was); the grid takes exactly its own points in
    /// speed-major order, its best current per speed the one of lowest `N_y`.
    #[test]
    fn cells_come_from_the_measures_and_the_grid_takes_only_its_own_points() {
        let cell = |v, i, n_y| RigCell::new(v, i, n_y, 0.1, [0.5, f64::NAN], Some(true));
        let first = cell(10.0, 0.0, [1.0, 2.0]);
        assert_eq!((first.n_y, first.bogie_p95_1s_rms), (Some(2.0), 0.5));
        let unmeasured = RigCell::new(10.0, 1.0, [f64::NAN; 2], 0.1, [f64::NAN; 2], None);
        assert_eq!((unmeasured.n_y, unmeasured.bogie_p95_1s_rms), (None, 0.0));
        let cells =
            vec![first, unmeasured, cell(20.0, 0.0, [3.0, 1.0]), cell(20.0, 1.0, [2.5, 0.0])];
        let (speeds, currents) = (vec![10.0, 20.0], vec![0.0, 1.0]);
        let grid = RigGrid::of_cells(speeds.clone(), currents.clone(), cells.clone()).unwrap();
        assert_eq!(grid.best_current, [Some(0), Some(1)]);
        let mut swapped = cells.clone();
        swapped.swap(0, 1);
        let error = RigGrid::of_cells(speeds.clone(), currents.clone(), swapped).unwrap_err();
        assert!(error.to_string().starts_with("rig cell 0 is at 10 m/s and 1 A"), "{error}");
        assert!(RigGrid::of_cells(speeds, currents, cells[..3].to_vec()).is_err());
    }

    /// Told to stop after a few asks, a grid of 60 s cells (each asked about 235 times when it
    /// runs to its end) ends interrupted within a few asks per cell: the two cells under way
    /// stop, the others never start. A stop from the start runs no cell.
    #[test]
    fn a_stop_ends_the_grid_interrupted() {
        use crate::batch::testing::StopAfter;
        use std::sync::atomic::{AtomicUsize, Ordering};
        let base = SimulationConfig { duration_s: 60.0, ..Default::default() };
        let (speeds, currents) = ([120.0, 160.0], [0.0, 1.0, 2.0]);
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
