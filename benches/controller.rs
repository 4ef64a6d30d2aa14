//! One control tick of the semi-active controller for the four lateral dampers of the vehicle:
//! clipped NSV with force feedback, predicted internal velocity, every sensor check on (range,
//! rate, stale on displacement and force). Budget: ≤ 400 ns per tick (four dampers).
//!
//! The frames replay a realistic 1 kHz record: per damper a 1.3 Hz + 4.1 Hz displacement with
//! its own phase, and the force a 1.2 A mr-model damper produces along it.

use controller::{
    Controller, ControllerConfig, Frame, InternalVelocity, SensingConfig, StateSource,
};
use criterion::{Criterion, criterion_group, criterion_main};
use mr_model::{DamperInput, DamperState, Real, VepParams, real, step};
use std::hint::black_box;

const TICKS: usize = 2000;
const DT: f64 = 1e-3;

fn frames<T: Real>() -> Vec<Frame<T, 4>> {
    let params = VepParams::<f64>::default();
    let mut plants = [DamperState::default(); 4];
    (0..TICKS)
        .map(|k| {
            let t = k as f64 * DT;
            let mut frame = Frame::new(real(DT));
            for (d, plant) in plants.iter_mut().enumerate() {
                let phase = d as f64 * 0.7;
                let w1 = std::f64::consts::TAU * 1.3;
                let w2 = std::f64::consts::TAU * 4.1;
                let x = 0.004 * (w1 * t + phase).sin() + 0.0015 * (w2 * t + 2.0 * phase).sin();
                let v = 0.004 * w1 * (w1 * t + phase).cos()
                    + 0.0015 * w2 * (w2 * t + 2.0 * phase).cos();
                let input =
                    DamperInput { displacement: x, current: 1.2, velocity_amplitude: v.abs() };
                let force = step(&params, plant, input, DT).map(|o| o.force).unwrap_or(0.0);
                frame.dampers[d].displacement = Some(real(x));
                frame.dampers[d].force = Some(real(force));
            }
            frame
        })
        .collect()
}

fn tick<T: Real>(c: &mut Criterion, name: &str, sensing: SensingConfig<T>) {
    let config = ControllerConfig { sensing, ..ControllerConfig::<T>::default() };
    let mut controller = Controller::<T, 4>::new(config).expect("default config is valid");
    let frames = frames::<T>();
    let mut n = 0;
    c.bench_function(name, |b| {
        b.iter(|| {
            n = (n + 1) % TICKS;
            if n == 0 {
                controller.reset();
            }
            black_box(controller.tick(black_box(&frames[n])))
        })
    });
}

fn benches(c: &mut Criterion) {
    tick::<f64>(
        c,
        "controller tick, 4 dampers, clipped NSV, force feedback (f64)",
        SensingConfig::default(),
    );
    tick::<f32>(
        c,
        "controller tick, 4 dampers, clipped NSV, force feedback (f32)",
        SensingConfig::default(),
    );
    let present =
        SensingConfig { internal_velocity: InternalVelocity::Present, ..SensingConfig::default() };
    tick::<f64>(
        c,
        "controller tick, 4 dampers, clipped NSV, force feedback, present ydot (f64)",
        present,
    );
    let observer =
        SensingConfig { state_source: StateSource::Observer, ..SensingConfig::default() };
    tick::<f64>(c, "controller tick, 4 dampers, clipped NSV, observer (f64)", observer);
}

criterion_group!(controller_benches, benches);
criterion_main!(controller_benches);
