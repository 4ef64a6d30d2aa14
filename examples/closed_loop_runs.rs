//! Runs `mrtrain compare`'s 30 s closed loop (CRH3, 300 km/h, German low-interference track,
//! seed 1) `RUNS` times for one suspension and wheel–rail contact:
//! `closed_loop_runs [SUSPENSION] [RUNS] [CONTACT] [OUTPUT]` (defaults `clipped-nsv`, 1,
//! `thesis-spring`, `record`; `creep` is the default creep contact of `benches/creep.rs`; OUTPUT
//! `summary-only` computes the summary online and keeps no record, as `mrtrain compare` without
//! `--records` does). The track is generated once, outside the runs, as in
//! `benches/closed_loop.rs`. Used by `scripts/callgrind-closed-loop.sh` to count instructions per
//! run (the difference between 2 runs and 1, so start-up and track generation cancel); prints the
//! wall time per run, which on a shared VM is only indicative (criterion has the figures).

use std::hint::black_box;
use std::process::ExitCode;
use vehicle::contact::ContactModel;
use vehicle::simulation::{
    SimulationConfig, Suspension, simulate_on_track, summarise_on_track, track_for,
};

fn main() -> ExitCode {
    let mut args = std::env::args().skip(1);
    let name = args.next().unwrap_or_else(|| "clipped-nsv".into());
    let runs: usize = match args.next().map(|a| a.parse()) {
        None => 1,
        Some(Ok(runs)) => runs,
        Some(Err(_)) => {
            eprintln!("closed_loop_runs: RUNS must be a whole number");
            return ExitCode::from(2);
        }
    };
    let Some(suspension) = Suspension::preset(&name) else {
        eprintln!("closed_loop_runs: unknown suspension `{name}`");
        return ExitCode::from(2);
    };
    let contact = match args.next().as_deref() {
        None | Some("thesis-spring") => ContactModel::ThesisSpring,
        Some("creep") => ContactModel::Creep,
        Some(other) => {
            eprintln!("closed_loop_runs: CONTACT `{other}` is neither `thesis-spring` nor `creep`");
            return ExitCode::from(2);
        }
    };
    let keep_record = match args.next().as_deref() {
        None | Some("record") => true,
        Some("summary-only") => false,
        Some(other) => {
            eprintln!("closed_loop_runs: OUTPUT `{other}` is neither `record` nor `summary-only`");
            return ExitCode::from(2);
        }
    };
    let config = SimulationConfig { suspension, contact, ..SimulationConfig::default() };
    let track = match track_for(&config) {
        Ok(track) => track,
        Err(e) => {
            eprintln!("closed_loop_runs: {e}");
            return ExitCode::from(2);
        }
    };
    let start = std::time::Instant::now();
    for _ in 0..runs {
        let run = if keep_record {
            simulate_on_track(black_box(&config), &track).map(|_| ())
        } else {
            summarise_on_track(black_box(&config), &track).map(|_| ())
        };
        if let Err(e) = run {
            eprintln!("closed_loop_runs: {e}");
            return ExitCode::FAILURE;
        }
    }
    let per_run = start.elapsed().as_secs_f64() / runs.max(1) as f64;
    println!("{name}: {runs} run(s), {:.2} ms per run (wall time)", per_run * 1e3);
    ExitCode::SUCCESS
}
