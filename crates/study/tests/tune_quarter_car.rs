//! The tuner's optimiser on a real closed loop: the quarter car (thesis §5.2, 10 mm at 2 Hz) with
//! an MR skyhook damper. The skyhook gain minimising the sprung-mass RMS acceleration over the
//! steady-state window, found by Nelder–Mead, matches a dense 1-D scan within the scan's step.

use controller::{ControllerConfig, LawConfig, SkyhookGains};
use study::tune::{Bound, SearchOptions, minimise};
use vehicle::signal::rms;
use vehicle::simulation::{QuarterCarSimulation, Suspension, simulate_quarter_car};

fn sprung_rms(damping: f64) -> f64 {
    let config = QuarterCarSimulation {
        suspension: Suspension::Mr {
            controller: ControllerConfig {
                law: LawConfig::Skyhook(SkyhookGains { damping }),
                ..Default::default()
            },
            plant_model: None,
        },
        ..QuarterCarSimulation::default()
    };
    let result = simulate_quarter_car(&config).unwrap();
    let window = (config.steady_window_s / config.dt_s).round() as usize;
    let a = &result.sprung_acceleration;
    rms(&a[a.len() - window..])
}

#[test]
fn tuned_skyhook_gain_matches_a_dense_scan() {
    let (lower, upper, step) = (0.0, 150e3, 2e3);
    let scan: Vec<(f64, f64)> = (0..=((upper - lower) / step) as usize)
        .map(|k| {
            let c = lower + k as f64 * step;
            (c, sprung_rms(c))
        })
        .collect();
    let (best_c, best_rms) = scan.iter().copied().min_by(|a, b| a.1.total_cmp(&b.1)).expect("scan");
    let bounds = [Bound { name: "damping", lower, upper }];
    let options = SearchOptions { max_iterations: 100, tolerance: 1e-9, initial_step: 0.25 };
    let tuned = minimise(|x| Ok(sprung_rms(x[0])), &[50e3], &bounds, &options).unwrap();
    eprintln!(
        "scan: c = {best_c} N·s/m, rms {best_rms}; tuned: c = {}, rms {} after {} evaluations",
        tuned.x[0],
        tuned.value,
        tuned.history.len()
    );
    assert!((tuned.x[0] - best_c).abs() <= step, "tuned {} vs scan {best_c}", tuned.x[0]);
    assert!(tuned.value <= best_rms * (1.0 + 1e-3));
}
