//! `mrtrain rig`'s default grid: 8 speeds (80 … 350 km/h) × 6 passive-on currents (0 … 2 A),
//! 30 s each with the creep contact, on 2 threads (the budget is ≤ 1.5 s on 2 cores). Each
//! iteration runs the grid's sweep: its 48 cells on 8 tracks (one per speed, shared by the
//! speed's currents).

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Duration;
use study::rig::rig_grid;
use vehicle::simulation::SimulationConfig;

fn rig(c: &mut Criterion) {
    let base = SimulationConfig::default();
    let speeds = [80.0, 120.0, 160.0, 200.0, 250.0, 280.0, 320.0, 350.0];
    let currents = [0.0, 0.4, 0.8, 1.2, 1.6, 2.0];
    let mut group = c.benchmark_group("rig");
    group.sample_size(10).measurement_time(Duration::from_secs(20));
    group.bench_function("grid_48_cells_30s_2_threads", |b| {
        b.iter(|| {
            black_box(rig_grid(&base, &speeds, &currents, 1.0, 2, &|| false, |_| {}).unwrap())
        })
    });
    group.finish();
}

criterion_group!(benches, rig);
criterion_main!(benches);
