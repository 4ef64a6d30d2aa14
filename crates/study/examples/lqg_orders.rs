//! What a reduced-order LQG estimator costs in ride comfort (`docs/physics.md` §13.6): the LQG
//! designed on a plain truncation of the seven design DOFs (`vehicle::lqg::design_on`, the
//! dropped states decoupled in the controller's 14-state arrays), run in the real closed loop of
//! `mrtrain compare` (15-DOF CRH3, 300 km/h, 30 s, German low-interference track, seeds 1–5,
//! default weights) through the MR dampers, and its LQR on the true state through the ideal
//! semi-active and active actuators. Prints, per order and actuation, the ratios to passive of
//! `N_y` (mean of the two floor points), the car-body lateral and yaw and the truck lateral RMS
//! acceleration (mean of both trucks), mean ± sample sd over the seeds, and the MR runs' clipped
//! fraction and peak force; then the multiply–adds per estimator tick at each order.
//!
//! `cargo run --release -p study --example lqg_orders` (`[THREADS]`, default all cores).

use std::process::ExitCode;

use controller::{LQG_INPUTS, LQG_MEASUREMENTS, LawConfig};
use study::batch::default_threads;
use study::comparison::mean_sd;
use study::sweep::{Measures, outcomes};
use vehicle::lateral::{LateralParams, dof};
use vehicle::lqg::{DesignDofs, design_on};
use vehicle::simulation::{SimulationConfig, Suspension};
use vehicle::track::TrackConfig;

const SEEDS: [u64; 5] = [1, 2, 3, 4, 5];

/// The truncations measured: all seven DOFs (the default), without the truck yaws, without the
/// body roll too, and the lateral DOFs alone (the smallest set `DesignDofs` accepts).
fn truncations() -> Vec<(&'static str, Vec<usize>)> {
    use dof::{BODY_LATERAL, BODY_ROLL, BODY_YAW, TRUCK_LATERAL, TRUCK_YAW};
    let [t1, t2] = TRUCK_LATERAL;
    let all = vec![BODY_LATERAL, BODY_YAW, BODY_ROLL, t1, TRUCK_YAW[0], t2, TRUCK_YAW[1]];
    vec![
        ("body, trucks (default)", all),
        ("no truck yaws", vec![BODY_LATERAL, BODY_YAW, BODY_ROLL, t1, t2]),
        ("no truck yaws, no body roll", vec![BODY_LATERAL, BODY_YAW, t1, t2]),
        ("lateral DOFs only", vec![BODY_LATERAL, t1, t2]),
    ]
}

/// The multiply–adds of one estimator tick of order `n` (module docs of `controller::lqg`):
/// time update `n² + n p`, innovation `m n + m p`, measurement update `n m`, demand `p n`.
fn multiply_adds(n: usize) -> usize {
    let (m, p) = (LQG_MEASUREMENTS, LQG_INPUTS);
    n * n + n * p + m * n + m * p + n * m + p * n
}

/// One run's `[N_y, body lateral, body yaw, truck lateral]`, clipped fraction and peak force.
fn measures(m: &Measures) -> ([f64; 4], f64, f64) {
    let mean = |x: [f64; 2]| 0.5 * (x[0] + x[1]);
    (
        [mean(m.floor_n_y), m.body_lateral_rms, m.body_yaw_rms, mean(m.truck_lateral_rms)],
        m.clipped_fraction,
        m.peak_force_n,
    )
}

fn main() -> ExitCode {
    let threads =
        std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or_else(default_threads);
    let base = SimulationConfig::default();
    let mut suspensions: Vec<(String, usize, Suspension)> =
        vec![("passive".into(), 0, Suspension::Hydraulic {})];
    for (name, dofs) in truncations() {
        let dofs = match DesignDofs::new(&dofs) {
            Ok(dofs) => dofs,
            Err(e) => {
                eprintln!("lqg_orders: {name}: {e}");
                return ExitCode::FAILURE;
            }
        };
        let design = match design_on(
            &LateralParams::default(),
            base.control_period_s,
            &Default::default(),
            &dofs,
        ) {
            Ok(design) => design,
            Err(e) => {
                eprintln!("lqg_orders: {name}: {e}");
                return ExitCode::FAILURE;
            }
        };
        let law = LawConfig::Lqg(design.gains);
        let order = dofs.order();
        let mr = Suspension::Mr {
            controller: controller::ControllerConfig { law, ..Default::default() },
            plant_model: None,
        };
        suspensions.push((format!("{name}: MR"), order, mr));
        suspensions.push((
            format!("{name}: ideal semi-active"),
            order,
            Suspension::SemiActive { law },
        ));
        suspensions.push((format!("{name}: ideal active"), order, Suspension::Active { law }));
    }
    let mut configs = Vec::new();
    for (_, _, suspension) in &suspensions {
        for &seed in &SEEDS {
            let mut config = SimulationConfig { suspension: suspension.clone(), ..base.clone() };
            let TrackConfig::Random(random) = &mut config.track else {
                eprintln!("lqg_orders: the default track is not random");
                return ExitCode::FAILURE;
            };
            random.seed = seed;
            configs.push(config);
        }
    }
    let refs: Vec<&SimulationConfig> = configs.iter().collect();
    eprintln!("lqg_orders: {} runs on {threads} threads", refs.len());
    let runs = outcomes(&refs, threads, &|| false, |r| Ok(Measures::of(r)), |_| {});
    let mut rows = Vec::new();
    for run in runs {
        match run {
            Ok(timed) => rows.push(measures(&timed.value)),
            Err(e) => {
                eprintln!("lqg_orders: {e}");
                return ExitCode::FAILURE;
            }
        }
    }
    let reference = &rows[..SEEDS.len()];
    println!(
        "| design DOFs | order | actuation | N_y | body lateral RMS | body yaw RMS | \
         truck lateral RMS | clipped ticks | peak force |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    for ((label, order, suspension), runs) in
        suspensions.iter().zip(rows.chunks(SEEDS.len())).skip(1)
    {
        let ratio = |k: usize| {
            let ratios: Vec<f64> =
                runs.iter().zip(reference).map(|(r, p)| r.0[k] / p.0[k]).collect();
            let (mean, sd) = mean_sd(&ratios);
            format!("{mean:.4} ± {sd:.4}")
        };
        // The controller's clipping: MR runs only (the ideal actuators have no controller).
        let clipped = match suspension {
            Suspension::Mr { .. } => {
                let mean = runs.iter().map(|r| r.1).sum::<f64>() / runs.len() as f64;
                format!("{:.1} %", 100.0 * mean)
            }
            _ => "–".into(),
        };
        let peak = runs.iter().map(|r| r.2).fold(0.0, f64::max);
        let (name, actuation) = label.split_once(": ").unwrap_or((label, ""));
        println!(
            "| {name} | {order} | {actuation} | {} | {} | {} | {} | {clipped} | {:.2} kN |",
            ratio(0),
            ratio(1),
            ratio(2),
            ratio(3),
            peak / 1e3
        );
    }
    println!();
    println!("| order | multiply–adds per estimator tick |");
    println!("|---|---|");
    for (_, dofs) in truncations() {
        let n = 2 * dofs.len();
        println!("| {n} | {} |", multiply_adds(n));
    }
    ExitCode::SUCCESS
}
