//! Robustness: any finite input, however extreme, gives finite outputs and never panics.

use mr_model::{DamperInput, DamperState, VepParams, current_for_force, step, velocity_amplitude};
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig { cases: 3000, ..ProptestConfig::default() })]

    #[test]
    fn forward_step_is_finite_for_extreme_finite_inputs(
        displacements in proptest::collection::vec(-1.0f64..=1.0, 1..40),
        velocity in -10.0f64..=10.0,
        acceleration in -1000.0f64..=1000.0,
        current in -5.0f64..=5.0,
        dt in 1e-6f64..=1e-2,
    ) {
        let params = VepParams::<f64>::default();
        let mut state = DamperState::default();
        for &x in &displacements {
            let vm = velocity_amplitude(x, velocity, acceleration);
            prop_assert!(vm.is_finite() && vm >= 0.0);
            let out = step(&params, &mut state,
                DamperInput { displacement: x, current, velocity_amplitude: vm }, dt).unwrap();
            prop_assert!(out.force.is_finite() && out.internal_velocity.is_finite());
            prop_assert!(out.current >= 0.0 && out.current <= params.current_max);
            prop_assert_eq!(out.current_clamped, !(0.0..=2.0).contains(&current));
            // The force balance holds at the end of every step, whatever the input.
            let spring = state.force_at(&params, x);
            prop_assert!((out.force - spring).abs() <= 1e-6 * spring.abs().max(1.0));
            let command = current_for_force(&params, out.internal_velocity, vm, -out.force);
            prop_assert!(command.current.is_finite() && command.force.is_finite());
        }
    }

    #[test]
    fn f32_forward_step_is_finite_for_extreme_finite_inputs(
        displacements in proptest::collection::vec(-1.0f32..=1.0, 1..40),
        current in -5.0f32..=5.0,
        vm in 0.0f32..=10.0,
        dt in 1e-6f32..=1e-2,
    ) {
        let params = VepParams::<f32>::default();
        let mut state = DamperState::default();
        for &x in &displacements {
            let out = step(&params, &mut state,
                DamperInput { displacement: x, current, velocity_amplitude: vm }, dt).unwrap();
            prop_assert!(out.force.is_finite() && out.internal_velocity.is_finite());
            let command = current_for_force(&params, out.internal_velocity, vm, 0.5 * out.force);
            prop_assert!(command.current.is_finite());
        }
    }

    #[test]
    fn inverse_is_finite_for_extreme_finite_inputs(
        ydot in -10.0f64..=10.0, vm in -1.0f64..=10.0, desired in -1.0e6f64..=1.0e6,
    ) {
        let params = VepParams::<f64>::default();
        let command = current_for_force(&params, ydot, vm, desired);
        prop_assert!(command.current.is_finite());
        prop_assert!(command.current >= 0.0 && command.current <= params.current_max);
        prop_assert!(command.force.is_finite());
    }
}
