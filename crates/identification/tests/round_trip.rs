//! Round trips: records generated from known parameters with 2 % force noise are fitted back.
//! The records are made with the model's own 1 kHz step (the residual's), so the only error is the
//! noise: the parameters must come back within a few standard errors and the NRMSE must equal
//! the noise level.

use identification::synthetic::SinusoidRecord;
use identification::{Fit, FitOptions, Record, check, fit};
use mr_model::{BoucWenParams, DamperModel, SpencerParams, VepParams};

const NOISE: f64 = 0.02;

/// 12 tests: 4 currents × 3 excitations (1 Hz 6 mm, 3 Hz 4 mm, 5 Hz 2 mm), 3 s at 1 kHz.
fn records(model: &DamperModel<f64>, currents: &[f64]) -> Vec<Record> {
    let mut out = Vec::new();
    for (k, &current) in currents.iter().enumerate() {
        for (j, &(frequency, amplitude)) in
            [(1.0, 0.006), (3.0, 0.004), (5.0, 0.002)].iter().enumerate()
        {
            let test = SinusoidRecord {
                frequency,
                amplitude,
                current,
                duration: 3.0,
                rate: 1000.0,
                noise: NOISE,
                seed: (10 * k + j) as u64,
            };
            out.push(test.generate(model, 1e-3).unwrap());
        }
    }
    out
}

/// Largest |fitted − true| / σ over the free parameters; panics if a free one has no σ.
fn worst_sigma(fit: &Fit, truth: &DamperModel<f64>) -> f64 {
    let truth = identification::parameter_values(truth);
    let mut worst: f64 = 0.0;
    for p in fit.report.parameters.iter().filter(|p| !p.fixed) {
        let true_value = truth.iter().find(|(n, _)| *n == p.name).unwrap().1;
        let sigma = p.standard_error.unwrap_or_else(|| panic!("{}: no standard error", p.name));
        let z = (p.value - true_value) / sigma;
        eprintln!(
            "  {:<32} true {:>12.5e} fitted {:>12.5e} ± {:>9.2e} ({z:+.2} σ)",
            p.name, true_value, p.value, sigma
        );
        worst = worst.max(z.abs());
    }
    worst
}

fn round_trip(truth: DamperModel<f64>, options: &FitOptions) -> Fit {
    let data = records(&truth, &[0.0, 0.7, 1.4, 2.0]);
    let fitted = fit(&truth, &data, options).unwrap();
    eprintln!(
        "{}: NRMSE {:.4}, {} evaluations, {}",
        fitted.report.model,
        fitted.report.nrmse,
        fitted.report.evaluations,
        fitted.report.termination
    );
    let worst = worst_sigma(&fitted, &truth);
    eprintln!("{}: worst parameter error {worst:.2} σ", fitted.report.model);
    assert!(worst < 3.5, "{}: a parameter is {worst:.2} σ off", fitted.report.model);
    assert!((fitted.report.nrmse - NOISE).abs() < 0.002, "NRMSE {}", fitted.report.nrmse);
    for test in &fitted.report.tests {
        assert!((test.nrmse - NOISE).abs() < 0.004, "{}: {}", test.name, test.nrmse);
        assert!(test.energy_error.abs() < 0.01, "{}: energy {}", test.name, test.energy_error);
    }
    fitted
}

#[test]
fn vep_table_4_2_comes_back() {
    round_trip(DamperModel::Vep(VepParams::default()), &FitOptions::default());
}

/// Linear current laws are fitted as such: the zero quadratic terms are fixed (a parameter whose
/// true value is on its bound has no standard error to compare with).
fn linear_laws(names: &[&str]) -> FitOptions {
    let fixed = names.iter().map(|n| (format!("{n}.quadratic"), 0.0)).collect();
    FitOptions { fixed, ..FitOptions::default() }
}

#[test]
fn bouc_wen_comes_back() {
    let p = BoucWenParams::<f64>::default();
    let truth = DamperModel::BoucWen(BoucWenParams { beta: 0.5 * p.gamma, stiffness: 2.0e3, ..p });
    round_trip(truth, &linear_laws(&["alpha"]));
}

#[test]
fn spencer_comes_back() {
    let p = SpencerParams::<f64>::default();
    let truth = DamperModel::Spencer(SpencerParams { beta: 0.5 * p.gamma, ..p });
    round_trip(truth, &linear_laws(&["alpha", "damping_high_velocity", "damping_roll_off"]));
}

/// Poor starts (every fitted parameter scaled by the same factor) reach the optimum of the
/// feature-based start, within 0.1 σ of every parameter: the basin reported is the range of
/// factors tried.
fn same_optimum_from(truth: DamperModel<f64>, options: &FitOptions, factors: &[f64]) {
    let data = records(&truth, &[0.0, 0.7, 1.4, 2.0]);
    let reference = fit(&truth, &data, options).unwrap();
    for &factor in factors {
        let start = identification::scaled(&truth, factor);
        let other =
            fit(&truth, &data, &FitOptions { start: Some(start), ..options.clone() }).unwrap();
        for (a, b) in other
            .report
            .parameters
            .iter()
            .zip(&reference.report.parameters)
            .filter(|(_, b)| !b.fixed)
        {
            let sigma = b.standard_error.unwrap_or(0.0).max(1e-9 * b.value.abs());
            let name = truth.name();
            assert!(
                (a.value - b.value).abs() < 0.1 * sigma,
                "{name} ×{factor}: {} {} vs {}",
                a.name,
                a.value,
                b.value
            );
        }
        eprintln!(
            "{} start ×{factor}: same optimum, NRMSE {:.5} ({} evaluations)",
            truth.name(),
            other.report.nrmse,
            other.report.evaluations
        );
    }
}

#[test]
fn poor_starting_values_reach_the_same_optimum() {
    let factors = [0.3, 0.5, 2.0, 3.0];
    same_optimum_from(DamperModel::Vep(VepParams::default()), &FitOptions::default(), &factors);
    let p = BoucWenParams::<f64>::default();
    let bouc_wen =
        DamperModel::BoucWen(BoucWenParams { beta: 0.5 * p.gamma, stiffness: 2.0e3, ..p });
    same_optimum_from(bouc_wen, &linear_laws(&["alpha"]), &factors);
    let p = SpencerParams::<f64>::default();
    let spencer = DamperModel::Spencer(SpencerParams { beta: 0.5 * p.gamma, ..p });
    let laws = linear_laws(&["alpha", "damping_high_velocity", "damping_roll_off"]);
    same_optimum_from(spencer, &laws, &factors);
}

/// Fit on the 0, 1.4 and 2.0 A tests, check on 0.7 A (held-out current); and the 1 and 5 Hz tests
/// against the 3 Hz ones (held-out frequency).
#[test]
fn held_out_tests_are_predicted_at_the_noise_level() {
    let truth = DamperModel::Vep(VepParams::default());
    let data = records(&truth, &[0.0, 0.7, 1.4, 2.0]);
    let (train, test): (Vec<Record>, Vec<Record>) =
        data.iter().cloned().partition(|r| !r.name.ends_with(" 0.7 A"));
    let fitted = fit(&truth, &train, &FitOptions::default()).unwrap();
    for e in check(&fitted.model, &test, 1e-3).unwrap() {
        eprintln!("held-out current {}: NRMSE {:.4}", e.name, e.nrmse);
        assert!((e.nrmse - NOISE).abs() < 0.004, "{}: {}", e.name, e.nrmse);
    }
    let (train, test): (Vec<Record>, Vec<Record>) =
        data.into_iter().partition(|r| !r.name.starts_with("3 Hz"));
    let fitted = fit(&truth, &train, &FitOptions::default()).unwrap();
    for e in check(&fitted.model, &test, 1e-3).unwrap() {
        eprintln!("held-out frequency {}: NRMSE {:.4}", e.name, e.nrmse);
        assert!((e.nrmse - NOISE).abs() < 0.004, "{}: {}", e.name, e.nrmse);
    }
}

/// Bouc–Wen models with saturating `α(i)` and `c(i)` and with the polynomial defaults.
fn bouc_wen_current_laws() -> (DamperModel<f64>, DamperModel<f64>) {
    use mr_model::CurrentLaw;
    let p = BoucWenParams::<f64>::default();
    let saturating = DamperModel::BoucWen(BoucWenParams {
        beta: 0.5 * p.gamma,
        alpha: CurrentLaw::Saturating { at_zero: 6.4e5, increase: 3.0e6, saturation_current: 0.6 },
        damping: CurrentLaw::Saturating {
            at_zero: 1100.0,
            increase: 2.0e4,
            saturation_current: 0.8,
        },
        ..p
    });
    let polynomial = DamperModel::BoucWen(BoucWenParams { beta: 0.5 * p.gamma, ..p });
    (saturating, polynomial)
}

/// The current-law comparison on records of `truth` (current law `law`), fitted from `template`
/// (the other law): it must still end on the generating one, at the noise level.
fn comparison_picks(truth: DamperModel<f64>, law: &str, template: DamperModel<f64>) {
    let options = FitOptions { compare_laws: true, ..FitOptions::default() };
    let data = records(&truth, &[0.0, 0.5, 1.0, 1.5, 2.0]);
    let fitted = fit(&template, &data, &options).unwrap();
    let c = &fitted.report.law_comparison;
    eprintln!(
        "data {law}: {:?}",
        c.iter().map(|c| (c.law.as_str(), c.nrmse, c.aic)).collect::<Vec<_>>()
    );
    assert_eq!(fitted.report.current_law, law);
    assert_eq!(c[0].law, law);
    assert!((c[0].nrmse - NOISE).abs() < 0.002, "{}", c[0].nrmse);
}

/// The current-law comparison picks saturating laws from data made with them (two tests, not
/// one loop, so that the two long fits run side by side).
#[test]
fn the_comparison_picks_a_generating_saturating_law() {
    let (saturating, polynomial) = bouc_wen_current_laws();
    comparison_picks(saturating, "saturating", polynomial);
}

/// The current-law comparison picks the polynomial laws from data made with them.
#[test]
fn the_comparison_picks_a_generating_polynomial_law() {
    let (saturating, polynomial) = bouc_wen_current_laws();
    comparison_picks(polynomial, "polynomial", saturating);
}

/// Records at 200 Hz and 5 kHz (made with 0.1 ms substeps, i.e. a nearly exact truth) fit with
/// 0.25 ms substeps: NRMSE at the noise level, the main parameters within 1 %.
#[test]
fn coarse_and_fine_sample_rates_fit_with_substeps() {
    let truth = DamperModel::Vep(VepParams::default());
    let VepParams { stiffness, yield_force_per_current, force_offset, .. } =
        VepParams::<f64>::default();
    for rate in [200.0, 5000.0] {
        let mut data = Vec::new();
        for (k, current) in [0.0, 1.0, 2.0].into_iter().enumerate() {
            for (j, (frequency, amplitude)) in [(1.0, 0.006), (3.0, 0.004)].into_iter().enumerate()
            {
                let duration = if rate > 1000.0 { 1.0 } else { 4.0 };
                let seed = (10 * k + j) as u64;
                let test = SinusoidRecord {
                    frequency,
                    amplitude,
                    current,
                    duration,
                    rate,
                    noise: NOISE,
                    seed,
                };
                data.push(test.generate(&truth, 1e-4).unwrap());
            }
        }
        let options = FitOptions { max_step: 2.5e-4, ..FitOptions::default() };
        let fitted = fit(&truth, &data, &options).unwrap();
        let value =
            |name: &str| fitted.report.parameters.iter().find(|p| p.name == name).unwrap().value;
        eprintln!(
            "{rate} Hz: NRMSE {:.4}, k {:.4e}, d1 {:.1}, f0 {:.2}",
            fitted.report.nrmse,
            value("stiffness"),
            value("yield_force_per_current"),
            value("force_offset")
        );
        assert!((fitted.report.nrmse - NOISE).abs() < 0.002, "{rate} Hz: {}", fitted.report.nrmse);
        assert!((value("stiffness") / stiffness - 1.0).abs() < 0.01);
        assert!((value("yield_force_per_current") / yield_force_per_current - 1.0).abs() < 0.01);
        assert!((value("force_offset") / force_offset - 1.0).abs() < 0.01);
    }
}
