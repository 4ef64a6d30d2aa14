//! Closed-loop force tracking on one MR damper, with the mr-model forward model as the plant.
//!
//! Each tick the controller reads the plant's displacement and force, commands a current, and
//! the plant advances one 1 ms step with it. The truth for "the achievable part of the desired
//! force" is the plant's own reachable set over that step: `[F(0 A), F(i_max)]` from two trial
//! steps of a copy of the plant state. The target is the controller's desired force clamped to
//! that set (passive-off `F(0 A)` when the controller clipped), and the error is the force the
//! plant actually produced minus that target.

use controller::{
    Controller, ControllerConfig, DamperMode, Frame, InternalVelocity, LawConfig, NsvGains,
    SensingConfig, StateSource,
};
use mr_model::{DamperInput, DamperState, VepParams, step, velocity_amplitude};

const DT: f64 = 1e-3;

/// Displacement, velocity and acceleration of the damper at time t.
type Motion = dyn Fn(f64) -> (f64, f64, f64);

fn sinusoid(amplitude: f64, frequency: f64) -> Box<Motion> {
    let omega = core::f64::consts::TAU * frequency;
    Box::new(move |t| {
        let (s, c) = (omega * t).sin_cos();
        (amplitude * s, amplitude * omega * c, -amplitude * omega * omega * s)
    })
}

/// Band-limited random motion: 24 seeded random-phase components, 0.5–8 Hz, equal velocity
/// amplitudes, scaled to an RMS velocity of `rms_velocity` (m/s).
fn random_motion(seed: u64, rms_velocity: f64) -> Box<Motion> {
    let mut state = seed;
    let mut uniform = move || {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let components: Vec<(f64, f64)> = (0..24)
        .map(|n| {
            let frequency = 0.5 + 7.5 * (n as f64 + uniform()) / 24.0;
            (core::f64::consts::TAU * frequency, core::f64::consts::TAU * uniform())
        })
        .collect();
    // Each component has velocity amplitude a: RMS velocity a √(24/2).
    let a = rms_velocity / (components.len() as f64 / 2.0).sqrt();
    Box::new(move |t| {
        let (mut x, mut v, mut acc) = (0.0, 0.0, 0.0);
        for &(omega, phase) in &components {
            let (s, c) = (omega * t + phase).sin_cos();
            x += a / omega * s;
            v += a * c;
            acc -= a * omega * s;
        }
        (x, v, acc)
    })
}

struct Tracking {
    relative_rms_error: f64,
    clipped_fraction: f64,
    target_rms: f64,
}

/// Runs the loop for `seconds`; the plant has `params`, the controller the nominal damper model.
fn track(
    sensing: SensingConfig<f64>,
    law: LawConfig<f64>,
    motion: &Motion,
    params: VepParams<f64>,
    seconds: f64,
) -> Tracking {
    let config = ControllerConfig { law, sensing, ..Default::default() };
    let expected_mode = match sensing.state_source {
        StateSource::ForceSensor => DamperMode::ForceFeedback,
        StateSource::Observer => DamperMode::Observer,
    };
    let mut controller = Controller::<f64, 1>::new(config).unwrap();
    let (x0, _, _) = motion(0.0);
    let mut plant = DamperState::at_rest(x0);
    let mut measured_force = plant.force_at(&params, x0);
    let mut frame = Frame::new(DT);
    let (mut error2, mut target2, mut clipped, mut counted) = (0.0, 0.0, 0usize, 0usize);
    let ticks = (seconds / DT) as usize;
    for k in 0..ticks {
        let t = k as f64 * DT;
        let (x, _, _) = motion(t);
        frame.dampers[0].displacement = Some(x);
        frame.dampers[0].force = Some(measured_force);
        let [command] = controller.tick(&frame);
        assert_eq!(command.mode, expected_mode, "t={t}");

        let (x1, v1, a1) = motion(t + DT);
        let input = |current| DamperInput {
            displacement: x1,
            current,
            velocity_amplitude: velocity_amplitude(x1, v1, a1),
        };
        let reach = |current| step(&params, &mut plant.clone(), input(current), DT).unwrap().force;
        let (at_zero, at_max) = (reach(0.0), reach(params.current_max));
        let target = if command.clipped {
            at_zero
        } else {
            command.desired_force.clamp(at_zero.min(at_max), at_zero.max(at_max))
        };
        measured_force = step(&params, &mut plant, input(command.current), DT).unwrap().force;
        if t > 1.0 {
            error2 += (measured_force - target).powi(2);
            target2 += target * target;
            clipped += usize::from(command.clipped);
            counted += 1;
        }
    }
    Tracking {
        relative_rms_error: (error2 / target2).sqrt(),
        clipped_fraction: clipped as f64 / counted as f64,
        target_rms: (target2 / counted as f64).sqrt(),
    }
}

fn sensing(state_source: StateSource, internal_velocity: InternalVelocity) -> SensingConfig<f64> {
    SensingConfig { state_source, internal_velocity, ..Default::default() }
}

/// A plant that differs from the controller's model: +20 % passive damping, +15 % quadratic
/// current damping, −15 % yield force (a worn or warm damper).
fn mismatched_plant() -> VepParams<f64> {
    let nominal = VepParams::<f64>::default();
    VepParams {
        damping_passive: 1.2 * nominal.damping_passive,
        damping_current_quadratic: 1.15 * nominal.damping_current_quadratic,
        yield_force_passive: 0.85 * nominal.yield_force_passive,
        yield_force_per_current: 0.85 * nominal.yield_force_per_current,
        ..nominal
    }
}

fn quarter_car_nsv() -> LawConfig<f64> {
    LawConfig::Nsv(NsvGains { stiffness: -140e3, damping: 18e3 })
}

fn report(name: &str, result: &Tracking) {
    eprintln!(
        "{name}: RMS error {:.2} % of the achievable target (RMS {:.0} N), clipped {:.0} % of ticks",
        100.0 * result.relative_rms_error,
        result.target_rms,
        100.0 * result.clipped_fraction
    );
}

fn cases() -> [(&'static str, LawConfig<f64>, Box<Motion>); 4] {
    [
        ("sine 3 Hz 4 mm, NSV -140 kN/m 18 kN s/m", quarter_car_nsv(), sinusoid(0.004, 3.0)),
        ("sine 1 Hz 10 mm, NSV -15 kN/m 10 kN s/m", LawConfig::default(), sinusoid(0.010, 1.0)),
        ("random 0.05 m/s RMS, NSV -140 kN/m 18 kN s/m", quarter_car_nsv(), random_motion(7, 0.05)),
        (
            "random 0.05 m/s RMS, NSV -15 kN/m 10 kN s/m",
            LawConfig::default(),
            random_motion(11, 0.05),
        ),
    ]
}

#[test]
fn force_feedback_tracks_within_ten_percent() {
    let sensing = sensing(StateSource::ForceSensor, InternalVelocity::Predicted);
    for (name, law, motion) in cases() {
        let result = track(sensing, law, &*motion, VepParams::default(), 5.0);
        report(&format!("force feedback, {name}"), &result);
        assert!(result.relative_rms_error <= 0.10, "{name}");
        assert!(result.clipped_fraction > 0.05 && result.clipped_fraction < 0.95, "{name}");
    }
}

#[test]
fn model_observer_tracks_an_exact_plant_and_is_reported_on_a_mismatched_one() {
    // With the plant's own parameters the observer, driven by the LVDT alone, tracks as well as
    // force feedback; on a mismatched plant force feedback keeps the state anchored to the
    // measurement and the observer drifts: both reported, force feedback still within 10 %.
    let observer = sensing(StateSource::Observer, InternalVelocity::Predicted);
    let feedback = sensing(StateSource::ForceSensor, InternalVelocity::Predicted);
    for (name, law, motion) in cases() {
        let exact = track(observer, law, &*motion, VepParams::default(), 5.0);
        report(&format!("observer, exact plant, {name}"), &exact);
        assert!(exact.relative_rms_error <= 0.10, "{name}");
        let drifting = track(observer, law, &*motion, mismatched_plant(), 5.0);
        report(&format!("observer, mismatched plant, {name}"), &drifting);
        let anchored = track(feedback, law, &*motion, mismatched_plant(), 5.0);
        report(&format!("force feedback, mismatched plant, {name}"), &anchored);
        assert!(anchored.relative_rms_error <= 0.10, "{name}");
        assert!(anchored.relative_rms_error < drifting.relative_rms_error, "{name}");
    }
}

#[test]
fn present_internal_velocity_lags_and_is_reported() {
    // The thesis's ẏ = ẋ − ḟ/k at the present tick (no prediction): the differentiator delay and
    // the one-tick lag of the current show up as tracking error. Reported; the prediction must
    // beat it.
    for source in [StateSource::ForceSensor, StateSource::Observer] {
        for (name, law, motion) in cases() {
            let present = track(
                sensing(source, InternalVelocity::Present),
                law,
                &*motion,
                VepParams::default(),
                5.0,
            );
            report(&format!("{source:?}, present ẏ, {name}"), &present);
            let predicted = track(
                sensing(source, InternalVelocity::Predicted),
                law,
                &*motion,
                VepParams::default(),
                5.0,
            );
            assert!(predicted.relative_rms_error < present.relative_rms_error, "{name}");
            assert!(present.relative_rms_error < 0.3, "{name}");
        }
    }
}
