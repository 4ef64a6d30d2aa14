//! Ride comfort: Wd/Wb weighting and N_MV of a 5 min, 3-axis record at 1 kHz (budget ≤ 20 ms).

use criterion::{Criterion, criterion_group, criterion_main};
use std::f64::consts::TAU;
use std::hint::black_box;

fn record(fs: f64, seconds: f64, phase: f64) -> Vec<f64> {
    // Broadband-ish car-body acceleration: a few tones with slowly varying amplitude, m/s².
    (0..(fs * seconds) as usize)
        .map(|i| {
            let t = i as f64 / fs;
            let env = 1.0 + 0.5 * (TAU * 0.01 * t + phase).sin();
            env * (0.3 * (TAU * 1.1 * t + phase).sin()
                + 0.1 * (TAU * 4.7 * t).sin()
                + 0.05 * (TAU * 13.0 * t + 2.0 * phase).sin())
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let fs = 1000.0;
    let (ax, ay, az) = (record(fs, 300.0, 0.0), record(fs, 300.0, 1.0), record(fs, 300.0, 2.0));
    c.bench_function("n_mv 5 min 3-axis 1 kHz", |b| {
        b.iter(|| ride_comfort::n_mv(black_box(&ax), black_box(&ay), black_box(&az), fs).unwrap())
    });
    c.bench_function("sperling 5 min 1 kHz", |b| {
        b.iter(|| {
            ride_comfort::sperling(black_box(&ay), fs, ride_comfort::Direction::Lateral).unwrap()
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
