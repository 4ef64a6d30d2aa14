//! Cost of the mechanical plants: one RK4 step of the 15-DOF lateral vehicle (held damper forces,
//! as in the closed loop), a full 30 s run at 1 ms (30 000 steps) with zero damper forces, and one
//! quarter-car step.
//!
//! The rails are constant so that the figure is the plant's own cost (a track adds its
//! interpolation, two look-ups per step: the middle and the end of the step).

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use vehicle::lateral::{
    LateralParams, LateralState, LateralVehicle, SecondaryLateralDampers, StageRails, dof,
};
use vehicle::quarter_car::{QuarterCar, QuarterCarParams, QuarterCarState};

const DT: f64 = 1e-3;

fn disturbed() -> LateralState {
    let mut s = LateralState::default();
    s.set_position(dof::BODY_LATERAL, 0.01);
    s.set_position(dof::BODY_YAW, 1e-3);
    s.set_velocity(dof::TRUCK_LATERAL[0], 0.02);
    s
}

fn lateral(c: &mut Criterion) {
    let plant =
        LateralVehicle::new(LateralParams::default(), SecondaryLateralDampers::External).unwrap();
    let rails = StageRails::constant([[1e-3, 8e-4], [9e-4, 7e-4], [-5e-4, -6e-4], [-4e-4, -2e-4]]);
    let mut state = disturbed();
    let mut t = 0.0;
    c.bench_function("lateral_step", |b| {
        b.iter(|| {
            let out = plant.step_held(t, &mut state, DT, black_box(&rails), black_box([100.0; 4]));
            t += DT;
            black_box(out.accelerations[dof::BODY_LATERAL])
        })
    });
    c.bench_function("lateral_30s_run_zero_forces", |b| {
        b.iter(|| {
            let mut state = disturbed();
            let mut sum = 0.0;
            for i in 0..30_000 {
                let out =
                    plant.step_held(i as f64 * DT, &mut state, DT, black_box(&rails), [0.0; 4]);
                sum += out.accelerations[dof::BODY_LATERAL];
            }
            black_box(sum)
        })
    });
}

fn quarter_car(c: &mut Criterion) {
    let car = QuarterCar::new(QuarterCarParams::default()).unwrap();
    let mut state = QuarterCarState { sprung_displacement: 0.01, ..Default::default() };
    let mut t = 0.0;
    c.bench_function("quarter_car_step", |b| {
        b.iter(|| {
            let out = car.step_held(t, &mut state, DT, |_| black_box((1e-3, 0.0)), black_box(50.0));
            t += DT;
            black_box(out.sprung_acceleration)
        })
    });
}

criterion_group!(benches, lateral, quarter_car);
criterion_main!(benches);
