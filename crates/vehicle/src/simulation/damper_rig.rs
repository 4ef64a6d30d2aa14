//! A damper test rig as a [`Plant`] of the closed loop: one MR damper whose displacement is
//! prescribed sample by sample (a recorded or generated stroke), with optional recorded absolute
//! signals for the law. The controller's current of tick `k` is held over the step to sample
//! `k + 1`, as on the vehicle.

use std::path::Path;

use controller::DamperSignals;
use telemetry::TelemetryError;

use super::closed_loop::{Actuation, ClosedLoop, Observer, StepView};
use super::output::{McapRows, csv_header, csv_line};
use super::plant::{DamperForces, DamperMotion, Plant};
use super::record::Column;
use super::{DamperController, SensorBias, SensorNoise, SimulationError, TimeGrid};
use mr_model::{DamperModel, VepParams};

/// The recorded signals that drive a rig run, one sample per step of `dt`.
#[derive(Clone, Copy, Debug)]
pub struct RigSignals<'a> {
    /// Displacement across the damper `x`, m (the stroke the rig imposes).
    pub displacement: &'a [f64],
    /// Velocity amplitude `vm` the damper model sees at each sample, m/s (`docs/physics.md` §1).
    pub velocity_amplitude: &'a [f64],
    /// Absolute body velocity at the damper, m/s (for skyhook-type laws), if recorded.
    pub body_velocity: Option<&'a [f64]>,
    /// Absolute body acceleration at the damper, m/s², if recorded.
    pub body_acceleration: Option<&'a [f64]>,
    /// Absolute bogie velocity at the damper, m/s, if recorded.
    pub bogie_velocity: Option<&'a [f64]>,
}

impl<'a> RigSignals<'a> {
    /// A stroke alone: the displacement (m) and the velocity amplitude the damper model sees
    /// (m/s), no absolute signal recorded.
    pub fn stroke(displacement: &'a [f64], velocity_amplitude: &'a [f64]) -> Self {
        Self {
            displacement,
            velocity_amplitude,
            body_velocity: None,
            body_acceleration: None,
            bogie_velocity: None,
        }
    }

    /// Checks that the record is non-empty, every present signal has the displacement's length
    /// and every value is finite (`vm` also ≥ 0); errors name the signal.
    pub fn validate(&self) -> Result<(), SimulationError> {
        let n = self.displacement.len();
        if n == 0 {
            return Err(SimulationError::invalid("displacement", 0.0, "at least one sample"));
        }
        let signals = [
            ("displacement", Some(self.displacement)),
            ("velocity_amplitude", Some(self.velocity_amplitude)),
            ("body_velocity", self.body_velocity),
            ("body_acceleration", self.body_acceleration),
            ("bogie_velocity", self.bogie_velocity),
        ];
        for (field, signal) in signals {
            let Some(values) = signal else { continue };
            if values.len() != n {
                return Err(SimulationError::invalid(
                    field,
                    values.len() as f64,
                    "as many samples as displacement",
                ));
            }
            if let Some(&bad) = values.iter().find(|v| !v.is_finite()) {
                return Err(SimulationError::invalid(field, bad, "finite"));
            }
        }
        if let Some(&bad) = self.velocity_amplitude.iter().find(|&&v| v < 0.0) {
            return Err(SimulationError::invalid("velocity_amplitude", bad, ">= 0"));
        }
        Ok(())
    }
}

/// The rig: its signals and the current sample.
pub struct DamperRig<'a> {
    signals: RigSignals<'a>,
    sample: usize,
}

impl Plant<1> for DamperRig<'_> {
    /// The sample index.
    type State = usize;
    /// The damper force held over the step, N.
    type Outputs = f64;

    fn state(&self) -> &usize {
        &self.sample
    }

    /// The rig imposes the displacement only: the relative velocity is not a rig signal (the
    /// damper model needs none), the absolute ones come from the record when given.
    fn damper_motion(&self) -> [DamperMotion; 1] {
        let at = |s: Option<&[f64]>| s.map_or(0.0, |s| s[self.sample]);
        [DamperMotion {
            displacement: self.signals.displacement[self.sample],
            velocity: 0.0,
            body_velocity: at(self.signals.body_velocity),
            bogie_velocity: at(self.signals.bogie_velocity),
        }]
    }

    /// Moves on to the next sample (the last sample is held after the record ends).
    fn step(&mut self, _t: f64, _dt: f64, forces: DamperForces<'_, 1>) -> f64 {
        self.sample = (self.sample + 1).min(self.signals.displacement.len() - 1);
        match forces {
            DamperForces::Held(&[force]) => force,
            DamperForces::Ideal(_) => f64::NAN,
        }
    }

    fn is_finite(&self) -> bool {
        true
    }

    fn body_acceleration(&self, _: &f64) -> [f64; 1] {
        [self.signals.body_acceleration.map_or(0.0, |s| s[self.sample])]
    }

    /// None is recorded: 0 m/s² (and [`Plant::sensors`] reports no bogie acceleration).
    fn bogie_acceleration(&self, _: &f64) -> [f64; 1] {
        [0.0]
    }

    /// The recorded `vm` at the step's end sample.
    fn velocity_amplitude(&self, _: &[DamperMotion; 1], _: &f64) -> [f64; 1] {
        [self.signals.velocity_amplitude[self.sample]]
    }

    fn damper_forces(&self, _: &[DamperMotion; 1], force: &f64) -> [f64; 1] {
        [*force]
    }

    /// The displacement, and the absolute signals that were recorded (others are missing).
    fn sensors(
        &self,
        _: &[DamperMotion; 1],
        _: &[f64; 1],
        _: &[f64; 1],
    ) -> [DamperSignals<f64>; 1] {
        let at = |s: Option<&[f64]>| s.map(|s| s[self.sample]);
        [DamperSignals {
            displacement: Some(self.signals.displacement[self.sample]),
            force: None,
            body_velocity: at(self.signals.body_velocity),
            body_acceleration: at(self.signals.body_acceleration),
            bogie_velocity: at(self.signals.bogie_velocity),
            bogie_acceleration: None,
        }]
    }
}

/// The record of a rig run, one entry per sample of the stroke (sample `k` at `k·dt`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RigRecord {
    /// Time, s.
    pub time: Vec<f64>,
    /// Displacement across the damper, m (the stroke).
    pub displacement: Vec<f64>,
    /// The coil current held over the step from the sample, A.
    pub current: Vec<f64>,
    /// The law's desired force, N (NaN on the safe current).
    pub desired_force: Vec<f64>,
    /// The damper force, N.
    pub force: Vec<f64>,
}

impl RigRecord {
    /// The record's columns: time, the stroke (group `rig`) and the damper's signals (group
    /// `damper`), in the order of the fields.
    pub fn columns() -> Vec<Column> {
        let column = |name: &str, unit, group| Column { name: name.into(), unit, group };
        vec![
            column("t", "s", "time"),
            column("displacement", "m", "rig"),
            column("current", "A", "damper"),
            column("desired_force", "N", "damper"),
            column("force", "N", "damper"),
        ]
    }

    /// Sample `k` as a row of [`RigRecord::columns`].
    pub fn row(&self, k: usize) -> [f64; 5] {
        [self.time[k], self.displacement[k], self.current[k], self.desired_force[k], self.force[k]]
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.time.len()
    }

    /// Whether the record has no sample.
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }

    /// Writes the record as CSV to `out`: the header `name [unit]` of [`RigRecord::columns`],
    /// then a line per sample in the format of the 15-DOF record's CSV ([`super::CsvRows`]).
    pub fn write_csv(&self, mut out: impl std::io::Write) -> std::io::Result<()> {
        writeln!(out, "{}", csv_header(&Self::columns()))?;
        let mut line = String::new();
        for k in 0..self.len() {
            csv_line(&mut line, &self.row(k));
            writeln!(out, "{line}")?;
        }
        out.flush()
    }

    /// Writes the record to an MCAP file at `path` ([`McapRows`], channels `/<prefix>/rig` and
    /// `/<prefix>/damper`); the number of messages written.
    pub fn write_mcap(&self, prefix: &str, path: &Path) -> Result<u64, TelemetryError> {
        let mut mcap = McapRows::with_columns(path, prefix, Self::columns())?;
        for k in 0..self.len() {
            mcap.push_row(&self.row(k));
        }
        mcap.finish()
    }
}

impl Observer<DamperRig<'_>, 1> for RigRecord {
    fn begin_step(&mut self, t: f64, _: &usize) {
        self.time.push(t);
    }

    fn end_step(&mut self, step: &StepView<'_, DamperRig<'_>, 1>) {
        self.displacement.push(step.motion[0].displacement);
        self.current.push(step.current[0]);
        self.desired_force.push(step.desired_force[0]);
        self.force.push(step.force[0]);
    }
}

/// Velocity amplitude `vm[n]` (m/s) of a displacement record `x` (m) sampled every `dt` (s):
/// the plant's `vm` for a stroke that was not recorded with one.
///
/// `ẋ` and `ẍ` come from second-order finite differences and feed `mr_model::velocity_amplitude`
/// (`docs/physics.md` §1, `vm = sqrt(max(ẋ² − ẍ x, 0))`):
///
/// ```text
/// interior:  ẋ[n] = (x[n+1] − x[n−1]) / 2dt,   ẍ[n] = (x[n+1] − 2x[n] + x[n−1]) / dt²
/// ends:      ẋ[0] = (−3x[0] + 4x[1] − x[2]) / 2dt (mirrored at the last sample),
///            ẍ[0] = ẍ[1], ẍ[N−1] = ẍ[N−2]
/// ```
///
/// The central differences look one sample ahead, so the estimate is for offline records (a
/// controller estimates `vm` causally). For `x = A sin ωt` the interior estimate is `Aω` to a
/// relative `O((ω dt)²)`. Needs `x.len() ≥ 3` (returns an empty vector otherwise).
pub fn velocity_amplitude_of_record(x: &[f64], dt: f64) -> Vec<f64> {
    let n = x.len();
    if n < 3 {
        return Vec::new();
    }
    let velocity = |k: usize| -> f64 {
        if k == 0 {
            (-3.0 * x[0] + 4.0 * x[1] - x[2]) / (2.0 * dt)
        } else if k == n - 1 {
            (3.0 * x[n - 1] - 4.0 * x[n - 2] + x[n - 3]) / (2.0 * dt)
        } else {
            (x[k + 1] - x[k - 1]) / (2.0 * dt)
        }
    };
    let acceleration = |k: usize| -> f64 {
        let centre = k.clamp(1, n - 2);
        (x[centre + 1] - 2.0 * x[centre] + x[centre - 1]) / (dt * dt)
    };
    (0..n).map(|k| mr_model::velocity_amplitude(x[k], velocity(k), acceleration(k))).collect()
}

/// Runs the MR damper `damper` on the rig through `signals` sampled every `dt` (s), commanded by
/// `controller` at every sample; returns the record of every sample. The damper starts relaxed
/// (force `f0`). `noise` and `bias` corrupt what the controller sees — the displacement, the
/// force and each absolute signal present — as in a 15-DOF run ([`SensorNoise`],
/// [`SensorBias`] of one damper; the defaults are none); the record holds the true signals.
pub fn run_damper_rig<C: DamperController<1>>(
    signals: RigSignals<'_>,
    dt: f64,
    damper: VepParams<f64>,
    noise: SensorNoise,
    bias: SensorBias,
    controller: C,
) -> Result<RigRecord, SimulationError> {
    signals.validate()?;
    damper.validate().map_err(SimulationError::Damper)?;
    if !(dt.is_finite() && dt > 0.0) {
        return Err(SimulationError::invalid("dt", dt, "finite and > 0 s"));
    }
    let samples = signals.displacement.len();
    let grid = TimeGrid { steps: samples, steps_per_tick: 1, dt };
    let actuation = Actuation::Mr { controller, damper: DamperModel::Vep(damper), noise, bias };
    let mut closed_loop = ClosedLoop::new(DamperRig { signals, sample: 0 }, actuation, grid);
    let mut record = RigRecord::default();
    closed_loop.run(&mut record)?;
    Ok(record)
}

#[cfg(test)]
mod tests {
    use super::*;
    use controller::{Controller, ControllerConfig, LawConfig, PassiveOnGains};
    use mr_model::{DamperInput, DamperState, step};

    /// A passive-on law commands its constant current every tick, so the rig's forces are the
    /// forward model's own on the same stroke at that current: the loop holds the current and
    /// steps the damper to each next sample.
    #[test]
    fn passive_on_rig_forces_are_the_forward_models() {
        let dt = 1e-3;
        let x: Vec<f64> = (0..1500).map(|k| 0.004 * (18.85 * k as f64 * dt).sin()).collect();
        let vm = vec![0.0754; x.len()];
        let config = ControllerConfig {
            law: LawConfig::PassiveOn(PassiveOnGains { current: 1.2 }),
            ..Default::default()
        };
        let signals = RigSignals::stroke(&x, &vm);
        let params = VepParams::default();
        let law = Controller::<f64, 1>::new(config).unwrap();
        let forces =
            run_damper_rig(signals, dt, params, SensorNoise::default(), SensorBias::default(), law)
                .unwrap();
        let mut state = DamperState::at_rest(x[0]);
        let mut expected = vec![state.force_at(&params, x[0])];
        for k in 1..x.len() {
            let input = DamperInput { displacement: x[k], current: 1.2, velocity_amplitude: vm[k] };
            expected.push(step(&params, &mut state, input, dt).unwrap().force);
        }
        assert_eq!(forces.force, expected);
        assert_eq!(forces.current, vec![1.2; x.len()]);
        assert_eq!((forces.displacement, forces.time[2]), (x, 2.0 * dt));
    }

    /// For `x = A sin ωt` the estimate is `Aω` (the sinusoid's velocity amplitude) to a relative
    /// `(ω dt)²` inside the record and at both ends; a record too short to difference is empty.
    #[test]
    fn velocity_amplitude_of_a_sinusoid_is_its_amplitude_times_omega() {
        let (amplitude, omega, dt) = (0.004, 2.0 * std::f64::consts::PI * 3.0, 1e-3);
        let x: Vec<f64> = (0..1000).map(|k| amplitude * (omega * k as f64 * dt).sin()).collect();
        let vm = velocity_amplitude_of_record(&x, dt);
        assert_eq!(vm.len(), x.len());
        let bound = (omega * dt).powi(2);
        for (k, v) in vm.iter().enumerate() {
            let error = (v - amplitude * omega).abs() / (amplitude * omega);
            assert!(error < bound, "sample {k}: {v} m/s, relative error {error:.2e}");
        }
        assert!(velocity_amplitude_of_record(&x[..2], dt).is_empty());
    }

    #[test]
    fn bad_records_are_refused_naming_the_signal() {
        let x = [0.0, 1e-3, f64::NAN];
        let short = [0.1, 0.1];
        let signals = RigSignals::stroke(&x, &short);
        let error = signals.validate().unwrap_err().to_string();
        assert!(error.contains("displacement"), "{error}");
        let vm = [0.1, -1.0, 0.1];
        let error = RigSignals { velocity_amplitude: &vm, displacement: &[0.0; 3], ..signals }
            .validate()
            .unwrap_err()
            .to_string();
        assert!(error.contains("velocity_amplitude"), "{error}");
    }
}
