//! Runs `N` control ticks (first argument, default 1000) of the 4-damper controller (second
//! argument the law: `nsv` — clipped NSV, the default —, `hybrid`, `modal-skyhook` or `lqg` (the
//! default design, docs/physics.md §13), with the absolute signals they read; force feedback, all checks on), cycling through a fixed, precomputed 1 kHz record of 2000
//! frames (a 3 Hz, 4 mm sinusoid and the force a 1.2 A mr-model damper produces along it, six
//! whole cycles in steady state, so the record repeats seamlessly); used by `scripts/callgrind-controller.sh` to count instructions per tick (the
//! difference between two runs of different length, so start-up and the record cancel).

use controller::{Controller, ControllerConfig, Frame, LawConfig};
use mr_model::{DamperInput, DamperState, VepParams, step};
use std::hint::black_box;

const RECORD: usize = 2000;

fn main() {
    let ticks: usize = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(1000);
    let law = match std::env::args().nth(2).as_deref() {
        Some("hybrid") => LawConfig::Hybrid(Default::default()),
        Some("modal-skyhook") => LawConfig::ModalSkyhook(Default::default()),
        Some("lqg") => LawConfig::Lqg(
            vehicle::lqg::design(&Default::default(), 1e-3, &Default::default())
                .expect("the default LQG design")
                .gains,
        ),
        _ => LawConfig::default(),
    };
    let required = law.required_signals();
    let mut controller = Controller::<f64, 4>::new(ControllerConfig { law, ..Default::default() })
        .expect("default config is valid");
    let params = VepParams::<f64>::default();
    let mut plants = [DamperState::default(); 4];
    let omega = std::f64::consts::TAU * 3.0;
    let record: Vec<Frame<f64, 4>> = (0..RECORD + 1000)
        .map(|k| {
            let t = k as f64 * 1e-3;
            let mut frame = Frame::new(1e-3);
            for (d, damper) in frame.dampers.iter_mut().enumerate() {
                let x = 0.004 * (omega * t + d as f64 * 0.7).sin();
                let input = DamperInput {
                    displacement: x,
                    current: 1.2,
                    velocity_amplitude: 0.004 * omega,
                };
                let force =
                    step(&params, &mut plants[d], input, 1e-3).map(|o| o.force).unwrap_or(0.0);
                damper.displacement = Some(x);
                damper.force = Some(force);
                // body 3 Hz at 1 mm, bogie in between, for the laws that read them
                let body = 0.001 * (omega * t + d as f64 * 0.3).sin();
                damper.body_velocity = required.body_velocity.then_some(body * omega);
                damper.body_acceleration =
                    required.body_acceleration.then_some(-body * omega * omega);
                damper.bogie_velocity = required.bogie_velocity.then_some(0.5 * body * omega);
                damper.bogie_acceleration =
                    required.bogie_acceleration.then_some(-0.5 * body * omega * omega);
            }
            frame
        })
        .skip(1000)
        .collect();
    let mut total_current = 0.0;
    for k in 0..ticks {
        for command in controller.tick(black_box(&record[k % RECORD])) {
            total_current += command.current;
        }
    }
    println!("{ticks} ticks, mean current {:.4} A", total_current / (4 * ticks) as f64);
}
