//! Summary statistics of a run: RMS and peak accelerations (thesis Tables 5.5/5.6), damper
//! effort, and ride comfort at the floor points over the truck centres.

use ride_comfort::{
    ComfortError, ComfortRating, Direction, bogie_frame_stability, lateral_comfort, sperling,
};
use serde::Serialize;

use super::Record;
use super::record::{RowSink, WIDTH, offset};
use crate::lateral::dof;
use crate::signal::{OnlineSums, max_abs};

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
    /// The running sums, in the order of [`moment`]: squares of the car-body lateral, yaw and
    /// roll accelerations, the truck lateral and yaw accelerations, the floor accelerations and
    /// the damper forces, then the damper currents themselves.
    moments: OnlineSums<{ moment::COUNT }>,
    /// Largest |ÿ_c|.
    body_lateral_max: f64,
    /// The floor accelerations and the truck lateral and yaw accelerations, whole.
    floor: [Vec<f64>; 2],
    truck_lateral_series: [Vec<f64>; 2],
    truck_yaw_series: [Vec<f64>; 2],
}

/// The summarised signals (samples or whole columns) in the order of the running sums of
/// [`SummaryRows`] ([`moment`]).
#[inline(always)]
fn in_moment_order<T: Copy>(
    body: [T; 3],
    truck_lateral: [T; 2],
    truck_yaw: [T; 2],
    floor: [T; 2],
    force: [T; 4],
    current: [T; 4],
) -> [T; moment::COUNT] {
    let [b0, b1, b2] = body;
    let ([tl0, tl1], [ty0, ty1], [f0, f1]) = (truck_lateral, truck_yaw, floor);
    let ([d0, d1, d2, d3], [c0, c1, c2, c3]) = (force, current);
    [b0, b1, b2, tl0, tl1, ty0, ty1, f0, f1, d0, d1, d2, d3, c0, c1, c2, c3]
}

/// What running sum `m` adds of a sample `x`: its square (for an RMS), the currents themselves
/// (for their mean).
#[inline(always)]
fn moment_term(m: usize, x: f64) -> f64 {
    if m < moment::DAMPER_CURRENT { x * x } else { x }
}

/// Where each running sum of [`SummaryRows`] is: each group follows the one before it.
mod moment {
    /// Σ ÿ_c², Σ φ̈_c², Σ θ̈_c².
    pub const BODY: usize = 0;
    /// Σ ÿ_t² of the two trucks.
    pub const TRUCK_LATERAL: usize = BODY + 3;
    /// Σ φ̈_t² of the two trucks.
    pub const TRUCK_YAW: usize = TRUCK_LATERAL + 2;
    /// Σ of the squared floor accelerations.
    pub const FLOOR: usize = TRUCK_YAW + 2;
    /// Σ of the squared damper forces (ll, lr, tl, tr).
    pub const DAMPER_FORCE: usize = FLOOR + 2;
    /// Σ of the damper currents (ll, lr, tl, tr).
    pub const DAMPER_CURRENT: usize = DAMPER_FORCE + 4;
    /// How many sums there are.
    pub const COUNT: usize = DAMPER_CURRENT + 4;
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
        let m = &self.moments;
        let rms = |sum: usize| m.mean(sum).sqrt();
        Summary {
            body_lateral_rms: rms(moment::BODY),
            body_yaw_rms: rms(moment::BODY + 1),
            body_roll_rms: rms(moment::BODY + 2),
            body_lateral_max: self.body_lateral_max,
            truck_lateral_rms: core::array::from_fn(|i| rms(moment::TRUCK_LATERAL + i)),
            truck_yaw_rms: core::array::from_fn(|i| rms(moment::TRUCK_YAW + i)),
            floor_lateral_rms: core::array::from_fn(|i| rms(moment::FLOOR + i)),
            damper_force_rms: core::array::from_fn(|i| rms(moment::DAMPER_FORCE + i)),
            damper_current_mean: core::array::from_fn(|d| m.mean(moment::DAMPER_CURRENT + d)),
            clipped_fraction,
            floor_comfort,
            comfort_note,
            bogie_stability,
            stability_note,
        }
    }
}

impl SummaryRows {
    /// Adds one sample of each signal summarised by its moments, in [`in_moment_order`]: the
    /// car-body lateral, yaw, roll accelerations, truck lateral and yaw accelerations, floor
    /// accelerations, damper forces and currents.
    #[inline(always)]
    fn push_moments(&mut self, values: [f64; moment::COUNT]) {
        self.moments.push(core::array::from_fn(|m| moment_term(m, values[m])));
        self.body_lateral_max = self.body_lateral_max.max(values[moment::BODY].abs());
    }

    /// Appends one sample of the series kept whole: the truck lateral and yaw accelerations and
    /// the floor accelerations.
    #[inline(always)]
    fn push_series(&mut self, truck_lateral: [f64; 2], truck_yaw: [f64; 2], floor: [f64; 2]) {
        for t in 0..2 {
            self.floor[t].push(floor[t]);
            self.truck_lateral_series[t].push(truck_lateral[t]);
            self.truck_yaw_series[t].push(truck_yaw[t]);
        }
    }
}

impl RowSink for SummaryRows {
    #[inline(always)]
    fn push(&mut self, row: &[f64; WIDTH]) {
        let a = |i: usize| row[offset::ACCELERATION + i];
        let (truck_lateral, truck_yaw) = (dof::TRUCK_LATERAL.map(a), dof::TRUCK_YAW.map(a));
        let floor = [row[offset::FLOOR], row[offset::FLOOR + 1]];
        let body = [a(dof::BODY_LATERAL), a(dof::BODY_YAW), a(dof::BODY_ROLL)];
        let force = core::array::from_fn(|d| row[offset::DAMPER + 5 * d + 2]);
        let current = core::array::from_fn(|d| row[offset::DAMPER + 5 * d + 3]);
        self.push_moments(in_moment_order(body, truck_lateral, truck_yaw, floor, force, current));
        self.push_series(truck_lateral, truck_yaw, floor);
    }
}

impl Summary {
    /// Statistics of `record` sampled every `dt` seconds, of a vehicle running at `speed_m_s`
    /// (m/s) whose bogies weigh `bogie_mass_kg` (kg) each and have the half wheelbase
    /// `half_wheelbase_m` (m): the same as [`SummaryRows`] fed the record's rows as the run made
    /// them.
    pub fn of(
        record: &Record,
        dt: f64,
        clipped_fraction: f64,
        speed_m_s: f64,
        bogie_mass_kg: f64,
        half_wheelbase_m: f64,
    ) -> Self {
        let a = |i| record.acceleration(i);
        let truck_lateral = dof::TRUCK_LATERAL.map(a);
        let truck_yaw = dof::TRUCK_YAW.map(a);
        let floor = [0, 1].map(|t| record.floor_acceleration(t));
        let force = core::array::from_fn(|d| record.damper(d, 2));
        let current = core::array::from_fn(|d| record.damper(d, 3));
        let body = [dof::BODY_LATERAL, dof::BODY_YAW, dof::BODY_ROLL].map(a);
        let columns = in_moment_order(body, truck_lateral, truck_yaw, floor, force, current);
        let mut moments = OnlineSums::default();
        let one_length = moments.extend(columns, moment_term);
        debug_assert!(one_length.is_ok(), "a record's columns have one length");
        let rows = SummaryRows {
            moments,
            body_lateral_max: max_abs(a(dof::BODY_LATERAL)),
            floor: floor.map(<[f64]>::to_vec),
            truck_lateral_series: truck_lateral.map(<[f64]>::to_vec),
            truck_yaw_series: truck_yaw.map(<[f64]>::to_vec),
        };
        rows.finish(dt, clipped_fraction, speed_m_s, bogie_mass_kg, half_wheelbase_m)
    }
}
