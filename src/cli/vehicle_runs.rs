//! `mrtrain compare`, `mrtrain simulate` and `mrtrain quarter-car`: the vehicle simulator's CLI.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::Args;
use serde::Serialize;
use vehicle::signal::amplitude_spectrum;
use vehicle::simulation::{
    QuarterCarSimulation, SimulationConfig, SimulationResult, Summary, Suspension, simulate,
    simulate_quarter_car, simulate_with_controller, track_for, write_csv, write_mcap,
};
use vehicle::track::{TrackConfig, TrackSpectrum};

use super::CliError;

/// Thesis Table 5.5 (RMS car-body accelerations) for passive / clipped NSV / NSF: lateral m/s²,
/// yaw rad/s². Its measured track is unpublished, so only ratios to passive are comparable.
const THESIS_TABLE_5_5: [(&str, f64, f64); 3] =
    [("passive", 0.1450, 0.0344), ("clipped-nsv", 0.0740, 0.0177), ("nsf", 0.0751, 0.0180)];

/// Options shared by `compare` and `simulate`.
#[derive(Args, Debug, Clone)]
pub struct RunOptions {
    /// TOML run configuration (see `examples/`); flags below override it.
    #[arg(long)]
    config: Option<PathBuf>,
    /// Running speed, km/h (converted to m/s).
    #[arg(long, allow_negative_numbers = true)]
    speed: Option<f64>,
    /// Simulated time, s.
    #[arg(long, allow_negative_numbers = true)]
    duration: Option<f64>,
    /// Seed of the random track.
    #[arg(long)]
    seed: Option<u64>,
    /// Track spectrum of the random track: german-low, german-high or chinese.
    #[arg(long)]
    spectrum: Option<String>,
    /// Print JSON (the summary) instead of the table.
    #[arg(long)]
    json: bool,
}

/// `mrtrain compare`.
#[derive(Args, Debug)]
pub struct CompareArgs {
    #[command(flatten)]
    options: RunOptions,
    /// Suspensions to compare (comma-separated presets; the first is the reference).
    #[arg(long, value_delimiter = ',', default_value = "passive,passive-off,clipped-nsv,nsf")]
    suspensions: Vec<String>,
    /// Output directory for CSV time series, MCAP logs and the summary.
    #[arg(long, default_value = "mrtrain-out")]
    out: PathBuf,
    /// Do not write time series (CSV/MCAP), only the summary.
    #[arg(long)]
    summary_only: bool,
    /// Repeat the comparison on several random-track seeds (comma-separated) and report each
    /// seed's ratios to the reference with their mean and standard deviation (summary only).
    #[arg(long, value_delimiter = ',', conflicts_with = "seed")]
    seeds: Vec<u64>,
}

/// `mrtrain simulate`.
#[derive(Args, Debug)]
pub struct SimulateArgs {
    #[command(flatten)]
    options: RunOptions,
    /// Suspension preset (overrides the config's `[suspension]`).
    #[arg(long)]
    suspension: Option<String>,
    /// Write the time series as CSV to this file.
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Write the time series as MCAP to this file.
    #[arg(long)]
    mcap: Option<PathBuf>,
    /// Hardware in the loop: take the MR dampers' currents from a running
    /// `mrtrain-ecu --lock-step` at udp://HOST:PORT (one exchange per control tick).
    #[arg(long)]
    hil: Option<String>,
}

/// `mrtrain quarter-car`.
#[derive(Args, Debug)]
pub struct QuarterCarArgs {
    /// Law preset: passive, passive-off, clipped-nsv, nsf, skyhook, …, or an ideal (unclipped)
    /// reference: active-skyhook, active-nsv, active-nsf. The quarter-car gains of the thesis
    /// apply (skyhook 50 kN·s/m, NSV −140 kN/m & 18 kN·s/m, NSF −140 kN/m & 1.8 kN) unless a
    /// config says otherwise.
    #[arg(long, default_value = "passive")]
    law: String,
    /// TOML quarter-car configuration; `--law` overrides its suspension.
    #[arg(long)]
    config: Option<PathBuf>,
    /// Print JSON instead of the text summary.
    #[arg(long)]
    json: bool,
}

fn read_toml<T: serde::de::DeserializeOwned>(path: &Path) -> Result<T, CliError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| CliError::input(format!("cannot read config {}: {e}", path.display())))?;
    toml::from_str(&text).map_err(|e| {
        CliError::input(format!(
            "config {}: {}",
            path.display(),
            e.to_string().trim().replace('\n', " ")
        ))
    })
}

fn preset(name: &str) -> Result<Suspension, CliError> {
    Suspension::preset(name).ok_or_else(|| {
        CliError::input(format!(
            "unknown suspension `{name}`; expected one of: {}",
            Suspension::PRESETS.join(", ")
        ))
    })
}

fn spectrum(name: &str) -> Result<TrackSpectrum, CliError> {
    match name {
        "german-low" => Ok(TrackSpectrum::GermanLow),
        "german-high" => Ok(TrackSpectrum::GermanHigh),
        "chinese" => Ok(TrackSpectrum::Chinese),
        other => Err(CliError::input(format!(
            "--spectrum {other}: expected german-low, german-high or chinese"
        ))),
    }
}

impl RunOptions {
    /// The run configuration: defaults, then the TOML file, then the flags.
    fn config(&self) -> Result<SimulationConfig, CliError> {
        let mut config = match &self.config {
            Some(path) => read_toml(path)?,
            None => SimulationConfig::default(),
        };
        if let Some(speed) = self.speed {
            if !(speed.is_finite() && speed > 0.0) {
                return Err(CliError::input(format!("--speed {speed}: must be > 0 km/h")));
            }
            config.speed_m_s = speed / 3.6;
        }
        if let Some(duration) = self.duration {
            config.duration_s = duration;
        }
        if self.seed.is_some() || self.spectrum.is_some() {
            let TrackConfig::Random(random) = &mut config.track else {
                return Err(CliError::input(
                    "--seed/--spectrum apply to a random track; the config's track is not random",
                ));
            };
            if let Some(seed) = self.seed {
                random.seed = seed;
            }
            if let Some(name) = &self.spectrum {
                random.spectrum = spectrum(name)?;
            }
        }
        config.validate().map_err(|e| CliError::input(e.to_string()))?;
        Ok(config)
    }
}

fn describe_track(config: &SimulationConfig) -> String {
    match &config.track {
        TrackConfig::Random(r) => format!(
            "{:?} random track (seed {}, wavelengths {}–{} m)",
            r.spectrum, r.seed, r.min_wavelength_m, r.max_wavelength_m
        ),
        other => format!("{other:?}"),
    }
}

/// One row of the comparison table and summary files.
#[derive(Serialize)]
struct ComparisonRow<'a> {
    suspension: &'a str,
    summary: &'a Summary,
    body_lateral_ratio: f64,
    body_yaw_ratio: f64,
    body_roll_ratio: f64,
    truck_lateral_ratio: [f64; 2],
    truck_yaw_ratio: [f64; 2],
    wall_time_s: f64,
}

pub fn compare(args: CompareArgs) -> Result<(), CliError> {
    let base = args.options.config()?;
    if args.suspensions.is_empty() {
        return Err(CliError::input("--suspensions: name at least one suspension"));
    }
    if !args.seeds.is_empty() {
        return compare_seeds(&args, &base);
    }
    let configs: Vec<(String, SimulationConfig)> = args
        .suspensions
        .iter()
        .map(|name| {
            Ok((name.clone(), SimulationConfig { suspension: preset(name)?, ..base.clone() }))
        })
        .collect::<Result<_, CliError>>()?;
    eprintln!(
        "mrtrain compare: CRH3 15-DOF at {:.0} km/h for {} s (RK4 {} ms, control {} ms), {}",
        base.speed_m_s * 3.6,
        base.duration_s,
        base.dt_s * 1e3,
        base.control_period_s * 1e3,
        describe_track(&base)
    );
    let started = Instant::now();
    let results = run_parallel(&configs)?;
    eprintln!("{} runs in {:.2} s wall time", results.len(), started.elapsed().as_secs_f64());

    let reference = &results[0].1.summary;
    let ratio = |a: f64, b: f64| if b > 0.0 { a / b } else { f64::NAN };
    let rows: Vec<ComparisonRow> = results
        .iter()
        .map(|(name, result, wall)| {
            let s = &result.summary;
            ComparisonRow {
                suspension: name,
                summary: s,
                body_lateral_ratio: ratio(s.body_lateral_rms, reference.body_lateral_rms),
                body_yaw_ratio: ratio(s.body_yaw_rms, reference.body_yaw_rms),
                body_roll_ratio: ratio(s.body_roll_rms, reference.body_roll_rms),
                truck_lateral_ratio: [0, 1]
                    .map(|i| ratio(s.truck_lateral_rms[i], reference.truck_lateral_rms[i])),
                truck_yaw_ratio: [0, 1]
                    .map(|i| ratio(s.truck_yaw_rms[i], reference.truck_yaw_rms[i])),
                wall_time_s: *wall,
            }
        })
        .collect();

    std::fs::create_dir_all(&args.out)
        .map_err(|e| CliError::run(format!("cannot create {}: {e}", args.out.display())))?;
    write_summary_files(&args.out, &base, &rows)?;
    if !args.summary_only {
        for (name, result, _) in &results {
            write_series(
                result,
                name,
                &args.out.join(format!("{name}.csv")),
                &args.out.join(format!("{name}.mcap")),
            )?;
        }
    }

    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    if args.options.json {
        let json = serde_json::json!({ "config": base, "runs": rows });
        writeln!(
            out,
            "{}",
            serde_json::to_string_pretty(&json).map_err(|e| CliError::run(e.to_string()))?
        )
        .map_err(CliError::output)?;
        return Ok(());
    }
    print_table(&mut out, &rows).map_err(CliError::output)?;
    writeln!(
        out,
        "\nwritten: {}/summary.csv, summary.json{}",
        args.out.display(),
        if args.summary_only {
            String::new()
        } else {
            ", <suspension>.csv, <suspension>_spectrum.csv and <suspension>.mcap".to_string()
        }
    )
    .map_err(CliError::output)
}

fn run_parallel(
    configs: &[(String, SimulationConfig)],
) -> Result<Vec<(String, SimulationResult, f64)>, CliError> {
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get()).min(configs.len());
    let next = std::sync::atomic::AtomicUsize::new(0);
    let mut slots: Vec<Option<Result<(SimulationResult, f64), String>>> =
        (0..configs.len()).map(|_| None).collect();
    let slots_lock = std::sync::Mutex::new(&mut slots);
    std::thread::scope(|scope| {
        for _ in 0..threads {
            scope.spawn(|| {
                loop {
                    let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    let Some((name, config)) = configs.get(i) else { break };
                    let started = Instant::now();
                    let outcome = simulate(config)
                        .map(|r| (r, started.elapsed().as_secs_f64()))
                        .map_err(|e| format!("{name}: {e}"));
                    if let Ok((_, wall)) = &outcome {
                        eprintln!("  {name:<16} done in {wall:.3} s");
                    }
                    if let Ok(mut slots) = slots_lock.lock() {
                        slots[i] = Some(outcome);
                    }
                }
            });
        }
    });
    configs
        .iter()
        .zip(slots)
        .map(|((name, _), slot)| match slot {
            Some(Ok((result, wall))) => Ok((name.clone(), result, wall)),
            Some(Err(e)) => Err(CliError::input(e)),
            None => Err(CliError::run(format!("{name}: the run did not finish"))),
        })
        .collect()
}

fn print_table(out: &mut impl Write, rows: &[ComparisonRow]) -> std::io::Result<()> {
    writeln!(
        out,
        "\nCar body, RMS acceleration (thesis Table 5.5 layout); ratio to {}",
        rows[0].suspension
    )?;
    writeln!(
        out,
        "{:<16} {:>12} {:>7} {:>12} {:>7} {:>12} {:>7}",
        "suspension", "lat m/s²", "ratio", "yaw rad/s²", "ratio", "roll rad/s²", "ratio"
    )?;
    for r in rows {
        let s = r.summary;
        writeln!(
            out,
            "{:<16} {:>12.4} {:>7.3} {:>12.4} {:>7.3} {:>12.2e} {:>7.3}",
            r.suspension,
            s.body_lateral_rms,
            r.body_lateral_ratio,
            s.body_yaw_rms,
            r.body_yaw_ratio,
            s.body_roll_rms,
            r.body_roll_ratio
        )?;
    }
    writeln!(
        out,
        "\nTrucks, RMS acceleration (thesis Table 5.6 layout); ratio to {}",
        rows[0].suspension
    )?;
    writeln!(
        out,
        "{:<16} {:>11} {:>7} {:>11} {:>7} {:>11} {:>7} {:>11} {:>7}",
        "suspension",
        "lat1 m/s²",
        "ratio",
        "yaw1 r/s²",
        "ratio",
        "lat2 m/s²",
        "ratio",
        "yaw2 r/s²",
        "ratio"
    )?;
    for r in rows {
        let s = r.summary;
        writeln!(
            out,
            "{:<16} {:>11.4} {:>7.3} {:>11.4} {:>7.3} {:>11.4} {:>7.3} {:>11.4} {:>7.3}",
            r.suspension,
            s.truck_lateral_rms[0],
            r.truck_lateral_ratio[0],
            s.truck_yaw_rms[0],
            r.truck_yaw_ratio[0],
            s.truck_lateral_rms[1],
            r.truck_lateral_ratio[1],
            s.truck_yaw_rms[1],
            r.truck_yaw_ratio[1]
        )?;
    }
    writeln!(
        out,
        "\nRide comfort at the floor over the leading / trailing truck (UIC 513 lateral 6·aYP95, Sperling Wz)"
    )?;
    writeln!(
        out,
        "{:<16} {:>9} {:>9} {:>8} {:>8} {:>8} {:>10} {:>8}",
        "suspension",
        "N_y lead",
        "N_y trail",
        "Wz lead",
        "Wz trail",
        "windows",
        "force rms",
        "clipped"
    )?;
    for r in rows {
        let s = r.summary;
        match &s.floor_comfort {
            Some(c) => writeln!(
                out,
                "{:<16} {:>9.3} {:>9.3} {:>8.3} {:>8.3} {:>8} {:>8.0} N {:>7.1}%",
                r.suspension,
                c[0].n_y,
                c[1].n_y,
                c[0].sperling_wz,
                c[1].sperling_wz,
                c[0].windows,
                s.damper_force_rms[0],
                100.0 * s.clipped_fraction
            )?,
            None => writeln!(
                out,
                "{:<16} {}",
                r.suspension,
                s.comfort_note.as_deref().unwrap_or("n/a")
            )?,
        }
    }
    writeln!(
        out,
        "\nThesis Table 5.5 ratios to passive (its measured track is unpublished: compare ratios only):"
    )?;
    let (_, lat0, yaw0) = THESIS_TABLE_5_5[0];
    for (name, lat, yaw) in THESIS_TABLE_5_5 {
        writeln!(out, "  {name:<14} lateral {:.3}  yaw {:.3}", lat / lat0, yaw / yaw0)?;
    }
    Ok(())
}

fn write_summary_files(
    dir: &Path,
    base: &SimulationConfig,
    rows: &[ComparisonRow],
) -> Result<(), CliError> {
    let io = |e: std::io::Error| CliError::run(format!("writing {}: {e}", dir.display()));
    let mut csv = String::from(
        "suspension,body_lateral_rms_m_s2,body_lateral_ratio,body_yaw_rms_rad_s2,body_yaw_ratio,body_roll_rms_rad_s2,\
         truck1_lateral_rms_m_s2,truck1_yaw_rms_rad_s2,truck2_lateral_rms_m_s2,truck2_yaw_rms_rad_s2,\
         floor_leading_n_y,floor_trailing_n_y,floor_leading_wz,floor_trailing_wz,damper_ll_force_rms_n,clipped_fraction\n",
    );
    for r in rows {
        let s = r.summary;
        let (ny, wz) = match &s.floor_comfort {
            Some(c) => ([c[0].n_y, c[1].n_y], [c[0].sperling_wz, c[1].sperling_wz]),
            None => ([f64::NAN; 2], [f64::NAN; 2]),
        };
        csv.push_str(&format!(
            "{},{:.6e},{:.4},{:.6e},{:.4},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.4},{:.4},{:.4},{:.4},{:.2},{:.4}\n",
            r.suspension, s.body_lateral_rms, r.body_lateral_ratio, s.body_yaw_rms, r.body_yaw_ratio,
            s.body_roll_rms, s.truck_lateral_rms[0], s.truck_yaw_rms[0], s.truck_lateral_rms[1],
            s.truck_yaw_rms[1], ny[0], ny[1], wz[0], wz[1], s.damper_force_rms[0], s.clipped_fraction
        ));
    }
    std::fs::write(dir.join("summary.csv"), csv).map_err(io)?;
    let json = serde_json::json!({ "config": base, "runs": rows });
    let text = serde_json::to_string_pretty(&json).map_err(|e| CliError::run(e.to_string()))?;
    std::fs::write(dir.join("summary.json"), text).map_err(io)
}

/// Signals whose amplitude spectra `compare` writes (thesis Figs 5.19 and 5.23).
const SPECTRUM_SIGNALS: [&str; 6] =
    ["a_y_c", "a_phi_c", "a_theta_c", "a_y_t1", "a_phi_t1", "floor_leading_ay"];

/// Writes the one-sided amplitude spectra of [`SPECTRUM_SIGNALS`] up to 50 Hz as CSV.
fn write_spectra(result: &SimulationResult, path: &Path) -> std::io::Result<()> {
    let fs = 1.0 / result.config.dt_s;
    let spectra: Vec<(Vec<f64>, Vec<f64>)> = SPECTRUM_SIGNALS
        .iter()
        .map(|name| amplitude_spectrum(result.record.column(name).unwrap_or(&[]), fs))
        .collect();
    let mut text = String::from("frequency_hz");
    for name in SPECTRUM_SIGNALS {
        text.push_str(&format!(",{name}"));
    }
    text.push('\n');
    for (k, f) in spectra[0].0.iter().enumerate().take_while(|(_, f)| **f <= 50.0) {
        text.push_str(&format!("{f:.5}"));
        for (_, amplitude) in &spectra {
            text.push_str(&format!(",{:.6e}", amplitude[k]));
        }
        text.push('\n');
    }
    std::fs::write(path, text)
}

fn write_series(
    result: &SimulationResult,
    name: &str,
    csv: &Path,
    mcap: &Path,
) -> Result<(), CliError> {
    write_csv(&result.record, csv)
        .map_err(|e| CliError::run(format!("writing {}: {e}", csv.display())))?;
    let spectrum = csv.with_file_name(format!("{name}_spectrum.csv"));
    write_spectra(result, &spectrum)
        .map_err(|e| CliError::run(format!("writing {}: {e}", spectrum.display())))?;
    write_mcap(&result.record, name, mcap)
        .map_err(|e| CliError::run(format!("writing {}: {e}", mcap.display())))?;
    Ok(())
}

pub fn simulate_command(args: SimulateArgs) -> Result<(), CliError> {
    let mut config = args.options.config()?;
    let name = args.suspension.clone().unwrap_or_else(|| "configured".into());
    if let Some(name) = &args.suspension {
        config.suspension = preset(name)?;
    }
    eprintln!(
        "mrtrain simulate: {name} at {:.0} km/h for {} s, {}",
        config.speed_m_s * 3.6,
        config.duration_s,
        describe_track(&config)
    );
    let started = Instant::now();
    let result = match &args.hil {
        None => simulate(&config).map_err(|e| CliError::input(e.to_string()))?,
        Some(url) => {
            if !matches!(config.suspension, Suspension::Mr { .. }) {
                return Err(CliError::input(
                    "--hil needs an MR suspension (the ECU commands MR dampers)",
                ));
            }
            let track = track_for(&config).map_err(|e| CliError::input(e.to_string()))?;
            let mut ecu = super::hil::HilController::connect(url, config.control_period_s)?;
            simulate_with_controller(&config, &track, &mut ecu)
                .map_err(|e| CliError::run(e.to_string()))?
        }
    };
    eprintln!("done in {:.3} s", started.elapsed().as_secs_f64());
    if let Some(path) = &args.csv {
        write_csv(&result.record, path)
            .map_err(|e| CliError::run(format!("writing {}: {e}", path.display())))?;
    }
    if let Some(path) = &args.mcap {
        write_mcap(&result.record, &name, path)
            .map_err(|e| CliError::run(format!("writing {}: {e}", path.display())))?;
    }
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    if args.options.json {
        let json =
            serde_json::json!({ "suspension": name, "config": config, "summary": result.summary });
        return writeln!(
            out,
            "{}",
            serde_json::to_string_pretty(&json).map_err(|e| CliError::run(e.to_string()))?
        )
        .map_err(CliError::output);
    }
    let s = &result.summary;
    writeln!(out, "car body RMS: lateral {:.4} m/s², yaw {:.4} rad/s², roll {:.2e} rad/s²; max lateral {:.4} m/s²",
        s.body_lateral_rms, s.body_yaw_rms, s.body_roll_rms, s.body_lateral_max).map_err(CliError::output)?;
    writeln!(
        out,
        "truck RMS: lateral {:.4} / {:.4} m/s², yaw {:.4} / {:.4} rad/s²",
        s.truck_lateral_rms[0], s.truck_lateral_rms[1], s.truck_yaw_rms[0], s.truck_yaw_rms[1]
    )
    .map_err(CliError::output)?;
    if let Some(c) = &s.floor_comfort {
        writeln!(out, "floor comfort N_y (6·aYP95): leading {:.3}, trailing {:.3} over {} windows; Sperling Wz {:.3} / {:.3}",
            c[0].n_y, c[1].n_y, c[0].windows, c[0].sperling_wz, c[1].sperling_wz).map_err(CliError::output)?;
    }
    Ok(())
}

/// The quarter-car law presets with the thesis's §5.2 gains ([`Suspension::quarter_car_preset`]).
fn quarter_car_suspension(name: &str) -> Result<Suspension, CliError> {
    Suspension::quarter_car_preset(name).map_or_else(|| preset(name), Ok)
}

pub fn quarter_car(args: QuarterCarArgs) -> Result<(), CliError> {
    let mut config: QuarterCarSimulation = match &args.config {
        Some(path) => read_toml(path)?,
        None => QuarterCarSimulation::default(),
    };
    config.suspension = quarter_car_suspension(&args.law)?;
    let passive = QuarterCarSimulation { suspension: Suspension::Hydraulic {}, ..config.clone() };
    let run = |c: &QuarterCarSimulation| {
        simulate_quarter_car(c).map_err(|e| CliError::input(e.to_string()))
    };
    let (result, reference) = (run(&config)?, run(&passive)?);
    let reduction = |a: f64, b: f64| 100.0 * (1.0 - a / b);
    let disp = reduction(result.max_displacement, reference.max_displacement);
    let acc = reduction(result.max_acceleration, reference.max_acceleration);
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    if args.json {
        let json = serde_json::json!({
            "law": args.law, "max_displacement_m": result.max_displacement,
            "max_acceleration_m_s2": result.max_acceleration,
            "passive_max_displacement_m": reference.max_displacement,
            "passive_max_acceleration_m_s2": reference.max_acceleration,
            "displacement_reduction_percent": disp, "acceleration_reduction_percent": acc,
        });
        return writeln!(out, "{json}").map_err(CliError::output);
    }
    writeln!(
        out,
        "quarter car, track 10 mm at 2 Hz, steady state over the last {} s",
        config.steady_window_s
    )
    .map_err(CliError::output)?;
    writeln!(
        out,
        "{:<16} max |x_s| {:.3} mm, max |a_s| {:.3} m/s²",
        "passive",
        reference.max_displacement * 1e3,
        reference.max_acceleration
    )
    .map_err(CliError::output)?;
    writeln!(
        out,
        "{:<16} max |x_s| {:.3} mm, max |a_s| {:.3} m/s²  (reduction {disp:.1} % / {acc:.1} %)",
        args.law,
        result.max_displacement * 1e3,
        result.max_acceleration
    )
    .map_err(CliError::output)
}

/// Ratios to the reference suspension on each seed, with mean and standard deviation.
fn compare_seeds(args: &CompareArgs, base: &SimulationConfig) -> Result<(), CliError> {
    let TrackConfig::Random(random) = &base.track else {
        return Err(CliError::input(
            "--seeds applies to a random track; the config's track is not random",
        ));
    };
    let mut configs = Vec::new();
    for &seed in &args.seeds {
        for name in &args.suspensions {
            let track = TrackConfig::Random(vehicle::track::RandomTrack { seed, ..*random });
            configs.push((
                format!("{name}@{seed}"),
                SimulationConfig { suspension: preset(name)?, track, ..base.clone() },
            ));
        }
    }
    eprintln!(
        "mrtrain compare: {} suspensions × {} seeds, {}",
        args.suspensions.len(),
        args.seeds.len(),
        describe_track(base)
    );
    let results = run_parallel(&configs)?;
    let per_seed = args.suspensions.len();
    // ratios[suspension][seed] = (lateral, yaw)
    let mut ratios = vec![Vec::new(); per_seed];
    for chunk in results.chunks(per_seed) {
        let reference = &chunk[0].1.summary;
        for (k, (_, result, _)) in chunk.iter().enumerate() {
            let s = &result.summary;
            ratios[k].push((
                s.body_lateral_rms / reference.body_lateral_rms,
                s.body_yaw_rms / reference.body_yaw_rms,
                s.body_lateral_rms,
                s.body_yaw_rms,
            ));
        }
    }
    let stats = |v: &[f64]| {
        let n = v.len() as f64;
        let mean = v.iter().sum::<f64>() / n;
        let sd = if v.len() > 1 {
            (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
        } else {
            0.0
        };
        (mean, sd)
    };
    let mut csv = String::from(
        "suspension,seed,body_lateral_rms_m_s2,body_yaw_rms_rad_s2,body_lateral_ratio,body_yaw_ratio\n",
    );
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    let mut json_rows = Vec::new();
    writeln!(
        out,
        "\nCar-body RMS acceleration ratios to {} over seeds {:?}",
        args.suspensions[0], args.seeds
    )
    .map_err(CliError::output)?;
    writeln!(
        out,
        "{:<16} {:>22} {:>22}   per-seed lateral ratios",
        "suspension", "lateral ratio (±sd)", "yaw ratio (±sd)"
    )
    .map_err(CliError::output)?;
    for (k, name) in args.suspensions.iter().enumerate() {
        let lateral: Vec<f64> = ratios[k].iter().map(|r| r.0).collect();
        let yaw: Vec<f64> = ratios[k].iter().map(|r| r.1).collect();
        let ((lm, ls), (ym, ys)) = (stats(&lateral), stats(&yaw));
        let each: Vec<String> = lateral.iter().map(|r| format!("{r:.3}")).collect();
        writeln!(
            out,
            "{name:<16} {lm:>14.3} ± {ls:<5.3} {ym:>14.3} ± {ys:<5.3}   {}",
            each.join(" ")
        )
        .map_err(CliError::output)?;
        for (seed, r) in args.seeds.iter().zip(&ratios[k]) {
            csv.push_str(&format!("{name},{seed},{:.6e},{:.6e},{:.4},{:.4}\n", r.2, r.3, r.0, r.1));
        }
        json_rows.push(serde_json::json!({"suspension": name, "lateral_ratio_mean": lm, "lateral_ratio_sd": ls, "yaw_ratio_mean": ym, "yaw_ratio_sd": ys, "lateral_ratios": lateral, "yaw_ratios": yaw}));
    }
    writeln!(out, "thesis Table 5.5: clipped-nsv 0.510 / 0.515, nsf 0.518 / 0.523 (lateral / yaw)")
        .map_err(CliError::output)?;
    std::fs::create_dir_all(&args.out)
        .map_err(|e| CliError::run(format!("cannot create {}: {e}", args.out.display())))?;
    std::fs::write(args.out.join("seeds.csv"), csv)
        .map_err(|e| CliError::run(format!("writing seeds.csv: {e}")))?;
    if args.options.json {
        writeln!(out, "{}", serde_json::json!({ "seeds": args.seeds, "runs": json_rows }))
            .map_err(CliError::output)?;
    }
    Ok(())
}
