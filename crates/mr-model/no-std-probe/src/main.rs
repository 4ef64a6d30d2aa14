//! No-std, no-allocator probe: calls every public function of the embedded crates in f32 (the
//! Cortex-M4F's float) so that any hidden use of `alloc`/`std` fails the build.
#![no_std]
#![no_main]

use core::hint::black_box;
use mr_model::{
    DamperInput, DamperState, QuadraticInCurrent, SinusoidTest, VepParams, current_for_force,
    internal_state_from_force, is_dissipative, passive_off_force, step, velocity_amplitude,
};

/// Exercises the damper model: validation, forward step, vm, inverse, clipping, rig test.
fn damper_model() -> f32 {
    let params: VepParams<f32> = black_box(VepParams::default());
    let valid = params.validate().is_ok();
    let widened: VepParams<f64> = params.cast();
    let (current, _) = params.clamp_current(black_box(1.5));
    let vm = velocity_amplitude(black_box(0.002_f32), black_box(0.05), black_box(-0.7));
    let mut state = DamperState::at_rest(0.0);
    let input = DamperInput { displacement: black_box(0.001), current, velocity_amplitude: vm };
    let force = match step(&params, &mut state, input, black_box(1e-3)) {
        Ok(output) => output.force + state.force_at(&params, 0.001),
        Err(_) => 0.0,
    };
    let internal = internal_state_from_force(&params, 0.001, 0.05, force, 10.0);
    let command = current_for_force(&params, internal.internal_velocity, vm, black_box(800.0));
    let quadratic = QuadraticInCurrent::at(&params, internal.internal_velocity, vm);
    let passive = passive_off_force(&params, internal.internal_velocity, vm);
    let dissipative = is_dissipative(force, 0.05);
    let test = SinusoidTest { frequency: 3.0, amplitude: 0.004, current: 1.0, cycles: 1, dt: 1e-3 };
    let energy = test.run(&params, |s| {
        black_box(s);
    });
    let energy = energy.map(|s| s.dissipated_energy + s.force_max - s.force_min).unwrap_or(0.0);
    command.current
        + command.range.max()
        + quadratic.force(command.current)
        + passive
        + energy
        + widened.stiffness as f32
        + if valid && dissipative { 1.0 } else { 0.0 }
}

/// Entry point for the bare-metal link (no runtime crate: the probe is linked, never run).
#[unsafe(no_mangle)]
pub extern "C" fn _start() -> ! {
    black_box(damper_model());
    loop {
        core::hint::spin_loop();
    }
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {
        core::hint::spin_loop();
    }
}
