//! The inverse against the forward model: identity inside the achievable range, nearest bound
//! outside it, never NaN.

use mr_model::{
    DamperInput, DamperState, Saturation, VepParams, current_for_force, internal_state_from_force,
    step,
};
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    /// Drive the forward model to a random state with a random current, then ask the inverse
    /// which current produces the force it produced: it must be the same current.
    #[test]
    fn inverse_recovers_the_current_of_a_forward_step(
        amplitude in 1e-4f64..0.02,
        frequency in 0.2f64..15.0,
        phase in 0.0f64..std::f64::consts::TAU,
        current in 0.0f64..=2.0,
        steps in 1usize..400,
    ) {
        let params = VepParams::<f64>::default();
        let omega = std::f64::consts::TAU * frequency;
        let vm = amplitude * omega;
        let mut state = DamperState::default();
        let mut output = None;
        for n in 1..=steps {
            let x = amplitude * (omega * n as f64 * 1e-3 + phase).sin();
            let input = DamperInput { displacement: x, current, velocity_amplitude: vm };
            output = Some(step(&params, &mut state, input, 1e-3).unwrap());
        }
        let output = output.unwrap();
        let command = current_for_force(&params, output.internal_velocity, vm, output.force);
        // Current has authority only where ∂f/∂i = 2 u2 i + u1 is not negligible.
        let authority = command.range.max() - command.range.min();
        prop_assume!(authority > 1e-3);
        prop_assert!(command.current.is_finite());
        prop_assert!((command.current - current).abs() < 1e-9,
            "current {} recovered as {} ({:?}), ydot {}", current, command.current,
            command.saturation, output.internal_velocity);
    }

    /// Outside `[F(0), F(i_max)]` the inverse returns the nearest bound; inside, the exact force.
    #[test]
    fn outside_the_range_the_nearest_bound(
        ydot in -0.5f64..0.5,
        vm in 0.0f64..0.6,
        desired in -2.0e4f64..2.0e4,
    ) {
        let params = VepParams::<f64>::default();
        let command = current_for_force(&params, ydot, vm, desired);
        prop_assert!(command.current >= 0.0 && command.current <= params.current_max);
        prop_assert!(command.force.is_finite());
        let range = command.range;
        if ydot == 0.0 {
            prop_assert_eq!(command.saturation, Saturation::NoAuthority);
        } else if desired > range.max() || desired < range.min() {
            let nearest = if (desired - range.at_zero_current).abs()
                < (desired - range.at_max_current).abs() {
                range.at_zero_current
            } else {
                range.at_max_current
            };
            prop_assert!((command.force - nearest).abs() <= 1e-9 * nearest.abs().max(1.0));
            prop_assert!(matches!(command.saturation,
                Saturation::AtZeroCurrent | Saturation::AtMaxCurrent));
        } else {
            prop_assert!(range.contains(command.force));
            let achieved = command.force;
            prop_assert!((achieved - desired).abs() <= 1e-9 * desired.abs().max(1.0));
        }
    }

    /// The self-sensing reconstruction `y = x − (f − f0)/k` recovers the model's internal state.
    #[test]
    fn internal_state_from_measured_force_matches_the_model(
        amplitude in 1e-4f64..0.02, current in 0.0f64..=2.0, steps in 2usize..300,
    ) {
        let params = VepParams::<f64>::default();
        let mut state = DamperState::default();
        let mut last = (0.0, 0.0);
        for n in 1..=steps {
            let x = amplitude * (std::f64::consts::TAU * 2.0 * n as f64 * 1e-3).sin();
            let input = DamperInput { displacement: x, current, velocity_amplitude: 0.05 };
            let out = step(&params, &mut state, input, 1e-3).unwrap();
            last = (x, out.force);
        }
        let reconstructed = internal_state_from_force(&params, last.0, 0.0, last.1, 0.0);
        prop_assert!((reconstructed.internal_displacement - state.internal_displacement).abs() < 1e-12);
    }
}
