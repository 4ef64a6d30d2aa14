//! Summary statistics of a run: RMS and peak accelerations (thesis Tables 5.5/5.6), damper
//! effort, and ride comfort at the floor points over the truck centres.

use ride_comfort::{
    ComfortError, ComfortRating, Direction, bogie_frame_stability, lateral_comfort, sperling,
};
use serde::Serialize;

use super::Record;
use super::record::{RowSink, WIDTH, offset};
use crate::lateral::dof;
use crate::signal::{OnlineSum, max_abs};

/// Ride comfort at one floor point (lateral): UIC 513 / EN 12299 lateral part and Sperling.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FloorComfort {
    /// `6 · a_YP95` (thesis eq 3.2), dimensionless.
    pub n_y: f64,
    /// 95th percentile of the 5 s Wd-weighted RMS, m/s².
    pub a_yp95: f64,
    /// Number of 5 s windows the percentile was taken over.
    pub windows: usize,
    /// Sperling ride index `Wz` (lateral weighting).
    pub sperling_wz: f64,
}

impl FloorComfort {
    /// Ride comfort of a floor point's lateral acceleration `acceleration` (m/s²) sampled at
    /// `fs` (Hz): UIC 513 `N_y` over 5 s windows and Sperling `Wz` (`docs/physics.md` §7). Fails
    /// for a record shorter than one window or a sample rate the weighting filters cannot run at.
    pub fn of(acceleration: &[f64], fs: f64) -> Result<Self, ComfortError> {
        let uic = lateral_comfort(acceleration, fs)?;
        let wz = sperling(acceleration, fs, Direction::Lateral)?;
        Ok(Self { n_y: uic.n_y, a_yp95: uic.a_yp95, windows: uic.windows, sperling_wz: wz.wz })
    }

    /// The UIC 513 rating of `n_y` ("very good" … "very poor").
    pub fn rating(&self) -> ComfortRating {
        ComfortRating::from_index(self.n_y)
    }
}

/// The EN 14363 bogie-frame stability criterion of a run (`docs/physics.md` §9), the worst of
/// the four measuring points: the truck-frame lateral acceleration above each wheelset,
/// `ÿ_t ± b φ̈_t`, band-passed at f0 ± 2 Hz, 100 m sliding RMS against `(12 − m_b/5)/2` m/s² with
/// `m_b = m_t + 2 m_w`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BogieCriterion {
    /// Every measuring point of both trucks below the limit everywhere.
    pub stable: bool,
    /// Largest sliding RMS over the limit (the worst point).
    pub worst_ratio: f64,
    /// Largest sliding RMS, m/s².
    pub worst_rms: f64,
    /// The limit, m/s².
    pub limit: f64,
    /// Band centre f0 of the worse truck, Hz.
    pub frequency_hz: f64,
}

/// What a run did, in the layout of the thesis's Tables 5.5 (car body) and 5.6 (trucks).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    /// RMS car-body lateral acceleration `ÿ_c`, m/s².
    pub body_lateral_rms: f64,
    /// RMS car-body yaw acceleration `φ̈_c`, rad/s².
    pub body_yaw_rms: f64,
    /// RMS car-body roll acceleration `θ̈_c`, rad/s².
    pub body_roll_rms: f64,
    /// Largest |ÿ_c|, m/s².
    pub body_lateral_max: f64,
    /// RMS truck lateral accelerations `ÿ_t1, ÿ_t2`, m/s².
    pub truck_lateral_rms: [f64; 2],
    /// RMS truck yaw accelerations `φ̈_t1, φ̈_t2`, rad/s².
    pub truck_yaw_rms: [f64; 2],
    /// RMS lateral acceleration at the floor points over the leading / trailing truck, m/s².
    pub floor_lateral_rms: [f64; 2],
    /// RMS damper force (ll, lr, tl, tr), N.
    pub damper_force_rms: [f64; 4],
    /// Mean coil current (ll, lr, tl, tr), A.
    pub damper_current_mean: [f64; 4],
    /// Fraction of control ticks in which a damper's demand was clipped (non-dissipative).
    pub clipped_fraction: f64,
    /// Ride comfort at the leading / trailing floor points; `None` when the record is too short
    /// for a 5 s window (the reason is in `comfort_note`).
    pub floor_comfort: Option<[FloorComfort; 2]>,
    /// Why comfort indices are missing, if they are.
    pub comfort_note: Option<String>,
    /// EN 14363 bogie criterion; `None` when the record is shorter than 100 m of track (the
    /// reason is in `stability_note`).
    pub bogie_stability: Option<BogieCriterion>,
    /// Why the bogie criterion is missing, if it is.
    pub stability_note: Option<String>,
}

/// The statistics of [`Summary`] computed online from the rows of a run as it runs: running
/// moments of the summarised signals, and only the two floor accelerations and the two trucks'
/// lateral and yaw accelerations kept (ride comfort and the EN 14363 criterion filter their
/// whole series) — 48 bytes per step instead of the record's 424.
#[derive(Clone, Debug, Default)]
pub struct SummaryRows {
    /// Σ x² of the car-body lateral, yaw and roll accelerations.
    body_squares: [OnlineSum; 3],
    /// Largest |ÿ_c|.
    body_lateral_max: f64,
    truck_lateral_squares: [OnlineSum; 2],
    truck_yaw_squares: [OnlineSum; 2],
    floor_squares: [OnlineSum; 2],
    damper_force_squares: [OnlineSum; 4],
    damper_current: [OnlineSum; 4],
    /// The floor accelerations and the truck lateral and yaw accelerations, whole.
    floor: [Vec<f64>; 2],
    truck_lateral_series: [Vec<f64>; 2],
    truck_yaw_series: [Vec<f64>; 2],
}

impl SummaryRows {
    /// Empty statistics with room for `steps` floor samples.
    pub fn with_capacity(steps: usize) -> Self {
        let series = || [Vec::with_capacity(steps), Vec::with_capacity(steps)];
        Self {
            floor: series(),
            truck_lateral_series: series(),
            truck_yaw_series: series(),
            ..Self::default()
        }
    }

    /// The summary of the rows so far, sampled every `dt` (s), with the controller's fraction
    /// of clipped ticks, of a vehicle running at `speed_m_s` (m/s) whose bogies weigh
    /// `bogie_mass_kg` (kg) each and have the half wheelbase `half_wheelbase_m` (m).
    pub fn finish(
        self,
        dt: f64,
        clipped_fraction: f64,
        speed_m_s: f64,
        bogie_mass_kg: f64,
        half_wheelbase_m: f64,
    ) -> Summary {
        let fs = 1.0 / dt;
        let comfort = self
            .floor
            .iter()
            .map(|a| FloorComfort::of(a, fs))
            .collect::<Result<Vec<_>, ComfortError>>();
        let (floor_comfort, comfort_note) = match comfort {
            Ok(c) => (Some([c[0].clone(), c[1].clone()]), None),
            Err(e) => (None, Some(e.to_string())),
        };
        let criteria = [0, 1].map(|t| {
            bogie_frame_stability(
                &self.truck_lateral_series[t],
                &self.truck_yaw_series[t],
                half_wheelbase_m,
                fs,
                speed_m_s,
                bogie_mass_kg,
                None,
            )
        });
        let (bogie_stability, stability_note) = match criteria {
            [Ok(a), Ok(b)] => {
                let worse = if a.worst_ratio >= b.worst_ratio { a } else { b };
                (
                    Some(BogieCriterion {
                        stable: a.stable && b.stable,
                        worst_ratio: worse.worst_ratio,
                        worst_rms: worse.worst_rms,
                        limit: worse.limit,
                        frequency_hz: worse.frequency_hz,
                    }),
                    None,
                )
            }
            [Err(e), _] | [_, Err(e)] => (None, Some(e.to_string())),
        };
        let rms = |squares: &OnlineSum| squares.mean().sqrt();
        Summary {
            body_lateral_rms: rms(&self.body_squares[0]),
            body_yaw_rms: rms(&self.body_squares[1]),
            body_roll_rms: rms(&self.body_squares[2]),
            body_lateral_max: self.body_lateral_max,
            truck_lateral_rms: self.truck_lateral_squares.each_ref().map(rms),
            truck_yaw_rms: self.truck_yaw_squares.each_ref().map(rms),
            floor_lateral_rms: self.floor_squares.each_ref().map(rms),
            damper_force_rms: self.damper_force_squares.each_ref().map(rms),
            damper_current_mean: self.damper_current.map(|m| m.mean()),
            clipped_fraction,
            floor_comfort,
            comfort_note,
            bogie_stability,
            stability_note,
        }
    }
}

impl SummaryRows {
    /// Adds one sample of each summarised signal: the car-body lateral, yaw, roll accelerations,
    /// truck lateral and yaw accelerations, floor accelerations, damper forces and currents.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn push_sample(
        &mut self,
        body: [f64; 3],
        truck_lateral: [f64; 2],
        truck_yaw: [f64; 2],
        floor: [f64; 2],
        force: [f64; 4],
        current: [f64; 4],
    ) {
        for (sum, a) in self.body_squares.iter_mut().zip(body) {
            sum.push(a * a);
        }
        self.body_lateral_max = self.body_lateral_max.max(body[0].abs());
        for t in 0..2 {
            self.truck_lateral_squares[t].push(truck_lateral[t] * truck_lateral[t]);
            self.truck_yaw_squares[t].push(truck_yaw[t] * truck_yaw[t]);
            self.floor_squares[t].push(floor[t] * floor[t]);
            self.floor[t].push(floor[t]);
            self.truck_lateral_series[t].push(truck_lateral[t]);
            self.truck_yaw_series[t].push(truck_yaw[t]);
        }
        for d in 0..4 {
            self.damper_force_squares[d].push(force[d] * force[d]);
            self.damper_current[d].push(current[d]);
        }
    }
}

impl RowSink for SummaryRows {
    #[inline]
    fn push(&mut self, row: &[f64; WIDTH]) {
        let a = |i: usize| row[offset::ACCELERATION + i];
        self.push_sample(
            [a(dof::BODY_LATERAL), a(dof::BODY_YAW), a(dof::BODY_ROLL)],
            dof::TRUCK_LATERAL.map(a),
            dof::TRUCK_YAW.map(a),
            [row[offset::FLOOR], row[offset::FLOOR + 1]],
            core::array::from_fn(|d| row[offset::DAMPER + 5 * d + 2]),
            core::array::from_fn(|d| row[offset::DAMPER + 5 * d + 3]),
        );
    }
}

impl Summary {
    /// Statistics of `record` sampled every `dt` seconds, of a vehicle running at `speed_m_s`
    /// (m/s) whose bogies weigh `bogie_mass_kg` (kg) each and have the half wheelbase
    /// `half_wheelbase_m` (m) (the same as [`SummaryRows`] fed the record's rows as the run made
    /// them).
    pub fn of(
        record: &Record,
        dt: f64,
        clipped_fraction: f64,
        speed_m_s: f64,
        bogie_mass_kg: f64,
        half_wheelbase_m: f64,
    ) -> Self {
        let a = |i| record.acceleration(i);
        let squares = |x: &[f64]| {
            let mut sum = OnlineSum::default();
            sum.extend(x, |v| v * v);
            sum
        };
        let mean = |x: &[f64]| {
            let mut sum = OnlineSum::default();
            sum.extend(x, |v| v);
            sum
        };
        let floor = [record.floor_acceleration(0), record.floor_acceleration(1)];
        let rows = SummaryRows {
            body_squares: [dof::BODY_LATERAL, dof::BODY_YAW, dof::BODY_ROLL].map(|i| squares(a(i))),
            body_lateral_max: max_abs(a(dof::BODY_LATERAL)),
            truck_lateral_squares: dof::TRUCK_LATERAL.map(|i| squares(a(i))),
            truck_yaw_squares: dof::TRUCK_YAW.map(|i| squares(a(i))),
            floor_squares: floor.map(squares),
            damper_force_squares: core::array::from_fn(|d| squares(record.damper(d, 2))),
            damper_current: core::array::from_fn(|d| mean(record.damper(d, 3))),
            floor: floor.map(<[f64]>::to_vec),
            truck_lateral_series: dof::TRUCK_LATERAL.map(|i| a(i).to_vec()),
            truck_yaw_series: dof::TRUCK_YAW.map(|i| a(i).to_vec()),
        };
        rows.finish(dt, clipped_fraction, speed_m_s, bogie_mass_kg, half_wheelbase_m)
    }
}
