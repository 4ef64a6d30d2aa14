//! Creep contact and running stability: a 30 s clipped-NSV closed loop with the creep contact
//! (thesis vehicle, default creep, 300 km/h, default track; single-threaded, track generated
//! outside the timed loop), the same run with the thesis spring for reference, and the linear
//! stability sweep over 56 speeds (50:600:10 km/h, eigen decomposition, root locus and
//! critical-speed bisection to 0.1 km/h).

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use vehicle::contact::ContactModel;
use vehicle::simulation::{
    SimulationConfig, Suspension, simulate_on_track, summarise_on_track, track_for,
};
use vehicle::stability::{LinearDampers, LinearVehicle};

fn creep(c: &mut Criterion) {
    let mut group = c.benchmark_group("creep");
    group.sample_size(10);
    // The creep run, and beside it, timed on the same host in the same session, the thesis-spring
    // run its budget is set against ("≤ 30 ms; the spring contact runs in 27 ms").
    for (contact, name) in
        [(ContactModel::Creep, ""), (ContactModel::ThesisSpring, "_thesis_spring")]
    {
        let config = SimulationConfig {
            suspension: Suspension::preset("clipped-nsv").unwrap(),
            contact,
            ..SimulationConfig::default()
        };
        let track = track_for(&config).unwrap();
        group.bench_function(format!("closed_loop_30s_clipped_nsv{name}"), |b| {
            b.iter(|| black_box(simulate_on_track(&config, &track).unwrap()))
        });
        // What `mrtrain compare` (without --records), `rig` and the sweeps run: the summary
        // computed online, no record kept.
        group.bench_function(format!("closed_loop_30s_clipped_nsv{name}_summary_only"), |b| {
            b.iter(|| black_box(summarise_on_track(&config, &track).unwrap()))
        });
    }
    let model = LinearVehicle::new(&SimulationConfig::default(), LinearDampers::Hydraulic).unwrap();
    let speeds: Vec<f64> = (0..56).map(|i| (50.0 + 10.0 * i as f64) / 3.6).collect();
    group.bench_function("stability_56_speeds", |b| {
        b.iter(|| black_box(model.sweep(&speeds, 3).unwrap()))
    });
    group.finish();
}

criterion_group!(benches, creep);
criterion_main!(benches);
