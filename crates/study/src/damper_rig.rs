//! One MR damper on the test rig in closed loop: a law's controller (a 15-DOF preset's, one
//! damper's worth) commands the damper while the rig drives it along a sinusoidal stroke
//! `x = A sin 2πft` from rest; the plant is the controller's own VEP model (`docs/physics.md`
//! §1) with the velocity amplitude estimated from the stroke, as for a recorded one. The
//! controller sees the rig's sensors — the stroke (LVDT) and the damper force (strain gauge) —
//! with the seeded Gaussian noise and the constant bias a 15-DOF run's `sensor_noise` and
//! `sensor_bias` describe ([`SensorNoise`], [`SensorBias`] of one damper).

use controller::Controller;
use mr_model::field;
use vehicle::simulation::{
    RigRecord, RigSignals, SensorBias, SensorNoise, SimulationError, Suspension, run_damper_rig,
    velocity_amplitude_of_record,
};

use crate::names::NameError;

/// The most samples a stroke may have (40 MB of record).
pub const MAX_SAMPLES: usize = 1_000_000;

/// A sinusoidal stroke sampled every `dt_s`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SinusoidStroke {
    /// Frequency `f`, Hz.
    pub frequency_hz: f64,
    /// Amplitude `A`, m.
    pub amplitude_m: f64,
    /// Whole cycles from rest.
    pub cycles: u32,
    /// Sample interval (the rig's and the controller's step), s.
    pub dt_s: f64,
}

impl SinusoidStroke {
    /// The displacement at `k·dt` for `k = 0 … round(cycles / (f dt))`, m. Errors name the
    /// field: `frequency_hz`, `amplitude_m`, `dt_s` finite and > 0, at least one cycle of at
    /// least 4 samples, at most [`MAX_SAMPLES`] samples.
    pub fn samples(&self) -> Result<Vec<f64>, SimulationError> {
        let invalid = SimulationError::Invalid;
        field::positive("frequency_hz", self.frequency_hz).map_err(invalid)?;
        field::positive("amplitude_m", self.amplitude_m).map_err(invalid)?;
        field::positive("dt_s", self.dt_s).map_err(invalid)?;
        field::require(self.cycles > 0, "cycles", self.cycles, ">= 1").map_err(invalid)?;
        let per_cycle = 1.0 / (self.frequency_hz * self.dt_s);
        field::require(per_cycle >= 4.0, "dt_s", self.dt_s, "at least 4 samples per cycle")
            .map_err(invalid)?;
        let steps = (f64::from(self.cycles) * per_cycle).round();
        let requirement = "at most 1e6 samples in all (raise dt_s or lower the cycles)";
        field::require(steps < MAX_SAMPLES as f64, "cycles", self.cycles, requirement)
            .map_err(invalid)?;
        let omega = 2.0 * std::f64::consts::PI * self.frequency_hz;
        let samples = steps as usize + 1;
        Ok((0..samples).map(|k| self.amplitude_m * (omega * k as f64 * self.dt_s).sin()).collect())
    }
}

/// Why a rig run could not be made.
#[derive(Debug)]
pub enum RigError {
    /// The law is not an MR preset.
    Law(NameError),
    /// The stroke, the controller or the run failed.
    Run(SimulationError),
}

impl std::fmt::Display for RigError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Law(e) => write!(f, "{e}"),
            Self::Run(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for RigError {}

/// The MR presets (the laws a single damper runs).
pub fn mr_laws() -> Vec<&'static str> {
    let mr = |name: &&'static str| matches!(Suspension::preset(name), Some(Suspension::Mr { .. }));
    Suspension::PRESETS.iter().copied().filter(mr).collect()
}

/// The MR damper under the law of preset `law` ([`mr_laws`]) on the rig along `stroke`, its
/// controller seeing the stroke and the force with `noise` (displacement and force deviations;
/// errors name `sensor_noise.<field>`) and `bias` (errors name `sensor_bias.<field>`): the
/// record of every sample (the true signals).
pub fn run_law(
    law: &str,
    stroke: &SinusoidStroke,
    noise: SensorNoise,
    bias: SensorBias,
) -> Result<RigRecord, RigError> {
    let not_mr = || NameError { kind: "MR law", name: law.into(), expected: mr_laws() };
    let Some(Suspension::Mr { controller, .. }) = Suspension::preset(law) else {
        return Err(RigError::Law(not_mr()));
    };
    let displacement = stroke.samples().map_err(RigError::Run)?;
    let velocity_amplitude = velocity_amplitude_of_record(&displacement, stroke.dt_s);
    let signals = RigSignals::stroke(&displacement, &velocity_amplitude);
    let law_controller = Controller::<f64, 1>::new(controller)
        .map_err(|e| RigError::Run(SimulationError::Controller(e)))?;
    run_damper_rig(signals, stroke.dt_s, controller.damper, noise, bias, law_controller)
        .map_err(RigError::Run)
}

#[cfg(test)]
mod tests {
    use super::*;
    use mr_model::{DamperInput, DamperState, VepParams, step};

    const STROKE: SinusoidStroke =
        SinusoidStroke { frequency_hz: 2.0, amplitude_m: 0.01, cycles: 2, dt_s: 1e-3 };

    /// Passive-on holds its current, so the rig's forces are the forward model's on the same
    /// stroke at that current, with `vm = Aω` (the exact amplitude of the sinusoid) to the
    /// estimate's `O((ω dt)²)`.
    #[test]
    fn passive_on_on_the_rig_is_the_forward_model_on_the_stroke() {
        let record =
            run_law("passive-on", &STROKE, SensorNoise::default(), SensorBias::default()).unwrap();
        assert_eq!(record.len(), 1001, "2 cycles of 500 samples, and the last");
        let current = controller::PassiveOnGains::default().current;
        assert!(record.current.iter().all(|&i| i == current), "{:?}", &record.current[..3]);
        let params = VepParams::default();
        let vm = 0.01 * 2.0 * std::f64::consts::PI * 2.0;
        let mut state = DamperState::at_rest(0.0);
        let mut worst = 0.0f64;
        for k in 1..record.len() {
            let x = 0.01 * (4.0 * std::f64::consts::PI * k as f64 * 1e-3).sin();
            assert!((record.displacement[k] - x).abs() < 1e-15);
            let input = DamperInput { displacement: x, current, velocity_amplitude: vm };
            let force = step(&params, &mut state, input, 1e-3).unwrap().force;
            worst = worst.max((record.force[k] - force).abs());
        }
        let peak = record.force.iter().fold(0.0f64, |m, f| m.max(f.abs()));
        assert!(worst < 1e-3 * peak, "worst {worst} N of a {peak} N peak");
    }

    #[test]
    fn bad_strokes_and_laws_are_refused_naming_them() {
        let cases = [
            (SinusoidStroke { frequency_hz: 0.0, ..STROKE }, "frequency_hz"),
            (SinusoidStroke { amplitude_m: f64::NAN, ..STROKE }, "amplitude_m"),
            (SinusoidStroke { dt_s: 0.2, ..STROKE }, "dt_s"),
            (SinusoidStroke { cycles: 0, ..STROKE }, "cycles"),
            (SinusoidStroke { cycles: 4000, ..STROKE }, "cycles"),
        ];
        for (stroke, field) in cases {
            let error = run_law("nsf", &stroke, SensorNoise::default(), SensorBias::default())
                .unwrap_err()
                .to_string();
            assert!(error.contains(field), "{field}: {error}");
        }
        let error = run_law("active-nsv", &STROKE, SensorNoise::default(), SensorBias::default())
            .unwrap_err()
            .to_string();
        assert!(error.contains("active-nsv") && error.contains("clipped-nsv"), "{error}");
        assert!(!mr_laws().contains(&"passive"));
        let noise = SensorNoise { force_n: -1.0, ..SensorNoise::default() };
        let error = run_law("nsf", &STROKE, noise, SensorBias::default()).unwrap_err().to_string();
        assert!(error.contains("sensor_noise.force_n") && error.contains("-1"), "{error}");
    }

    /// Sensor noise reaches the law and only the law: with displacement and force noise the
    /// clipped NSV law commands other currents on the same stroke (the record's stroke is the
    /// true one), the same seed gives the same record and another seed another one; a seed
    /// with zero deviations is the noiseless run.
    #[test]
    fn sensor_noise_changes_what_the_law_commands_and_zero_noise_changes_nothing() {
        let run = |noise| run_law("clipped-nsv", &STROKE, noise, SensorBias::default()).unwrap();
        let quiet = run(SensorNoise::default());
        let noise =
            SensorNoise { seed: 3, displacement_m: 1e-4, force_n: 200.0, ..SensorNoise::default() };
        let noisy = run(noise);
        assert_eq!(noisy.displacement, quiet.displacement, "the true stroke is recorded");
        let changed = noisy.current.iter().zip(&quiet.current).filter(|(a, b)| a != b).count();
        assert!(changed > quiet.len() / 2, "{changed} of {} currents changed", quiet.len());
        assert_ne!(noisy.force, quiet.force);
        assert_eq!(run(noise), noisy, "seeded: the same draws");
        assert_ne!(run(SensorNoise { seed: 4, ..noise }), noisy);
        assert_eq!(run(SensorNoise { seed: 9, ..SensorNoise::default() }), quiet);
    }

    /// An LVDT bias `b` reaches the law and only the law: negative stiffness `f = k x + …` reads
    /// `x + b`, so on the rig's prescribed stroke every desired force of clipped NSV and of NSF
    /// is the unbiased run's plus `k b` (the differentiator starts at the first sample, so the
    /// rate it gives is the same; `vm` and the observer see the offset, hence other currents),
    /// while the recorded stroke is the true one. A zero bias, for all or as a list of the one
    /// damper, is the unbiased run bit for bit; a NaN bias is refused naming its field.
    #[test]
    fn a_displacement_bias_shifts_the_negative_stiffness_demand_by_k_b() {
        use vehicle::simulation::PerDamper;
        let bias = 2e-3;
        for law in ["clipped-nsv", "nsf"] {
            let stiffness = match Suspension::preset(law) {
                Some(Suspension::Mr { controller, .. }) => match controller.law {
                    controller::LawConfig::Nsv(g) => g.stiffness,
                    controller::LawConfig::Nsf(g) => g.stiffness,
                    other => panic!("{other:?}"),
                },
                other => panic!("{other:?}"),
            };
            let run = |displacement_m| {
                let bias = SensorBias { displacement_m, ..SensorBias::default() };
                run_law(law, &STROKE, SensorNoise::default(), bias).unwrap()
            };
            let quiet = run(PerDamper::Every(0.0));
            assert_eq!(run(PerDamper::Each(vec![0.0])), quiet, "{law}: zero bias changes nothing");
            let biased = run(PerDamper::Every(bias));
            assert_eq!(biased.displacement, quiet.displacement, "{law}: the true stroke");
            let finite = |r: &RigRecord| r.desired_force.iter().all(|f| f.is_finite());
            assert!(finite(&quiet) && finite(&biased), "{law}: no tick on the safe current");
            let peak = quiet.desired_force.iter().fold(0.0f64, |m, f| m.max(f.abs()));
            let worst = biased
                .desired_force
                .iter()
                .zip(&quiet.desired_force)
                .map(|(b, q)| (b - q - stiffness * bias).abs())
                .fold(0.0f64, f64::max);
            assert!(worst < 1e-9 * peak, "{law}: {worst} N off k b = {} N", stiffness * bias);
            let changed = biased.current.iter().zip(&quiet.current).filter(|(a, b)| a != b).count();
            assert!(changed > quiet.len() / 10, "{law}: {changed} currents changed");
        }
        let nan =
            SensorBias { displacement_m: PerDamper::Every(f64::NAN), ..SensorBias::default() };
        let error = run_law("nsf", &STROKE, SensorNoise::default(), nan).unwrap_err().to_string();
        assert!(error.contains("`sensor_bias.displacement_m` = NaN"), "{error}");
    }
}
