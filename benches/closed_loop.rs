//! `mrtrain compare`'s run: 30 s of the CRH3 15-DOF vehicle at 300 km/h on the default German
//! low-interference track (seed 1), 1 ms RK4, controller at 1 kHz, single-threaded. The track is
//! generated once outside the timed loop (it is the same for every suspension).

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use vehicle::simulation::{SimulationConfig, Suspension, simulate_on_track};
use vehicle::track::WheelsetSpacing;

fn closed_loop(c: &mut Criterion) {
    let base = SimulationConfig::default();
    let spacing = WheelsetSpacing::default();
    let length = spacing.track_length_m(base.speed_m_s, base.duration_s).unwrap();
    let track = base.track.build(length).unwrap();
    let mut group = c.benchmark_group("closed_loop_30s");
    group.sample_size(10);
    for name in ["passive", "passive-off", "clipped-nsv", "nsf"] {
        let config =
            SimulationConfig { suspension: Suspension::preset(name).unwrap(), ..base.clone() };
        group.bench_function(name, |b| {
            b.iter(|| black_box(simulate_on_track(&config, &track).unwrap()))
        });
    }
    group.finish();
    c.bench_function("track_generation_30s_300kmh", |b| {
        b.iter(|| black_box(base.track.build(length).unwrap()))
    });
}

criterion_group!(benches, closed_loop);
criterion_main!(benches);
