//! Stability against closed forms: Klingel's kinematic wavelength, Routh–Hurwitz for a
//! spring-restrained wheelset, and time runs of the linear 15-DOF model around its critical speed.

use super::*;
use crate::contact::{ContactTerms, CreepCoefficients, WheelsetContact};
use crate::lateral::{LateralState, SecondaryLateralDampers, StageRails, dof};
use crate::simulation::SimulationConfig;

const R0: f64 = 0.46;
const B0: f64 = 0.7465;
const LAMBDA: f64 = 0.15;
const MASS: f64 = 2100.0;
const YAW_INERTIA: f64 = 1029.0;
const COEFFICIENTS: CreepCoefficients =
    CreepCoefficients { f11: 9.0e6, f22: 8.2e6, f23: 0.0, f33: 0.0 };

/// Linear creep without gravitational stiffness, spin, saturation or flange.
fn bare_contact(speed: f64) -> WheelsetContact {
    WheelsetContact::new(
        &ContactTerms {
            conicity: LAMBDA,
            rolling_radius: R0,
            half_contact_distance: B0,
            coefficients: COEFFICIENTS,
            wheel_load: 5e4,
            friction: None,
            gravitational_stiffness: false,
            spin: false,
            flange: None,
        },
        speed,
    )
}

/// `[y, ψ, ẏ, ψ̇]` of one wheelset on straight track with lateral and yaw springs `k_y` (N/m),
/// `k_ψ` (N·m/rad) to a fixed frame (0 = free), the contact forces from the contact module.
fn wheelset_derivative(
    contact: &WheelsetContact,
    springs: (f64, f64),
) -> impl Fn(&[f64], &mut [f64]) + '_ {
    move |x, dx| {
        let (sides, moment) = contact.wheelset_forces(x[0], x[1], x[2], x[3], [0.0, 0.0]);
        dx[0] = x[2];
        dx[1] = x[3];
        dx[2] = (sides[0] + sides[1] - springs.0 * x[0]) / MASS;
        dx[3] = (moment - springs.1 * x[1]) / YAW_INERTIA;
    }
}

fn wheelset_matrix(speed: f64, springs: (f64, f64)) -> nalgebra::DMatrix<f64> {
    let contact = bare_contact(speed);
    jacobian(4, &[0.0; 4], 1e-6, wheelset_derivative(&contact, springs))
}

/// Klingel: a free wheelset's kinematic oscillation has the wavelength `2π √(r0 b0 / λ)`; at low
/// speed (creep forces ≫ inertia) the eigen frequency is `V / L` within 1 %, and ∝ V. A time run
/// (RK4) shows the same wavelength between zero crossings.
#[test]
fn free_wheelset_has_klingels_wavelength() {
    let wavelength = core::f64::consts::TAU * (R0 * B0 / LAMBDA).sqrt();
    let frequency = |speed: f64| {
        let modes = modes(&wheelset_matrix(speed, (0.0, 0.0)), &["y", "psi"]);
        modes.iter().filter(|m| m.imaginary > 0.0).map(|m| m.frequency_hz).fold(0.0, f64::max)
    };
    for speed in [2.0, 5.0, 10.0] {
        let f = frequency(speed);
        let error = f * wavelength / speed - 1.0;
        println!(
            "V = {speed} m/s: f = {f:.5} Hz, V/L = {:.5} Hz, error {error:+.2e}",
            speed / wavelength
        );
        assert!(error.abs() < 0.01, "V = {speed}: {error}");
    }
    let ratio = frequency(10.0) / frequency(5.0);
    assert!((ratio / 2.0 - 1.0).abs() < 0.01, "f(10)/f(5) = {ratio}");

    // time run at 5 m/s from a 1 mm offset: mean distance between successive upward crossings
    let (speed, dt) = (5.0, 1e-3);
    let contact = bare_contact(speed);
    let f = wheelset_derivative(&contact, (0.0, 0.0));
    let mut x = [1e-3, 0.0, 0.0, 0.0];
    let mut crossings = Vec::new();
    for n in 0..40_000 {
        let next = crate::rk4::step(n as f64 * dt, &x, dt, |_, s| {
            let mut d = [0.0; 4];
            f(s, &mut d);
            d
        });
        if x[0] < 0.0 && next[0] >= 0.0 {
            crossings.push(n as f64 * dt + dt * x[0] / (x[0] - next[0]));
        }
        x = next;
    }
    let periods = crossings.len() - 1;
    let measured = speed * (crossings[periods] - crossings[0]) / periods as f64;
    println!(
        "time run: wavelength {measured:.4} m over {periods} periods, Klingel {wavelength:.4} m"
    );
    assert!((measured / wavelength - 1.0).abs() < 0.01, "{measured} vs {wavelength}");
}

/// A wheelset held by lateral and yaw springs: the Routh–Hurwitz critical speed of its quartic
/// characteristic polynomial equals the eigen solver's.
///
/// With `c1 = 2 f22 / V`, `c2 = 2 f11 b0² / V` the equations of motion are
/// `m ÿ + c1 ẏ + k_y y − 2 f22 ψ = 0`, `I ψ̈ + c2 ψ̇ + k_ψ ψ + 2 f11 b0 λ y / r0 = 0`, so
/// `det = (m s² + c1 s + k_y)(I s² + c2 s + k_ψ) + 4 f11 f22 b0 λ / r0` with coefficients
/// `a4 = m I`, `a3 = m c2 + I c1`, `a2 = m k_ψ + c1 c2 + I k_y`, `a1 = c1 k_ψ + c2 k_y`,
/// `a0 = k_y k_ψ + 4 f11 f22 b0 λ / r0`, all > 0; the remaining Hurwitz condition is
/// `Δ3 = a3 a2 a1 − a1² a4 − a3² a0 > 0`.
#[test]
fn spring_restrained_wheelset_matches_routh_hurwitz() {
    let (ky, kpsi) = (1.0e6, 2.0e6);
    let CreepCoefficients { f11, f22, .. } = COEFFICIENTS;
    let hurwitz = |speed: f64| {
        let (c1, c2) = (2.0 * f22 / speed, 2.0 * f11 * B0 * B0 / speed);
        let a4 = MASS * YAW_INERTIA;
        let a3 = MASS * c2 + YAW_INERTIA * c1;
        let a2 = MASS * kpsi + c1 * c2 + YAW_INERTIA * ky;
        let a1 = c1 * kpsi + c2 * ky;
        let a0 = ky * kpsi + 4.0 * f11 * f22 * B0 * LAMBDA / R0;
        a3 * a2 * a1 - a1 * a1 * a4 - a3 * a3 * a0
    };
    let (mut stable, mut unstable) = (1.0, 1000.0);
    assert!(hurwitz(stable) > 0.0 && hurwitz(unstable) < 0.0);
    while unstable - stable > 1e-6 {
        let mid = 0.5 * (stable + unstable);
        if hurwitz(mid) > 0.0 { stable = mid } else { unstable = mid }
    }
    let routh = 0.5 * (stable + unstable);
    let speeds: Vec<f64> = (1..=100).map(|i| 10.0 * i as f64).collect();
    let eigen = critical_speed(&speeds, 1e-6, |v| {
        Ok::<_, ()>(spectral_abscissa(&wheelset_matrix(v, (ky, kpsi))))
    })
    .unwrap()
    .unwrap();
    println!("critical speed: Routh–Hurwitz {routh:.6} m/s, eigen solver {eigen:.6} m/s");
    assert!((eigen / routh - 1.0).abs() < 1e-6, "{eigen} vs {routh}");
}

/// The central-difference Jacobian does not depend on its step (the model is linear).
#[test]
fn jacobian_is_step_independent() {
    let config = SimulationConfig::default();
    let model = LinearVehicle::new(&config, LinearDampers::Hydraulic).unwrap();
    let plant = model.plant(50.0).unwrap();
    let n = model.state_len();
    let a = jacobian(n, &vec![0.0; n], 1e-6, |x, dx| model.derivative(&plant, x, dx));
    let b = jacobian(n, &vec![0.0; n], 1e-8, |x, dx| model.derivative(&plant, x, dx));
    let scale = a.abs().max();
    let difference = (&a - &b).abs().max();
    println!("Jacobian h = 1e-6 vs 1e-8: max difference {difference:.2e} of max entry {scale:.2e}");
    assert!(difference <= 1e-7 * scale);
}

/// Prints the critical speeds of the configurations the docs quote.
#[test]
fn critical_speeds_of_the_documented_vehicles() {
    let speeds: Vec<f64> = (1..=120).map(|i| 5.0 * i as f64 / 3.6).collect();
    for (name, vehicle) in [
        ("thesis Table 5.4", crate::lateral::LateralParams::default()),
        ("creep default", crate::lateral::LateralParams::creep_default()),
    ] {
        let config = SimulationConfig { vehicle, ..Default::default() };
        let model = LinearVehicle::new(&config, LinearDampers::Hydraulic).unwrap();
        let vc = model.critical_speed(&speeds, 0.1 / 3.6).unwrap();
        let at = vc.unwrap_or(300.0 / 3.6);
        let modes = model.modes(at).unwrap();
        println!(
            "{name}: linear critical speed {:?} km/h; least damped there {:.3} Hz ζ {:.4} {:?}",
            vc.map(|v| v * 3.6),
            modes[0].frequency_hz,
            modes[0].damping_ratio,
            modes[0].dominant
        );
    }
}

/// A time run (RK4, 1 ms) of the linear 15-DOF model from a 1 mm offset of the leading wheelset,
/// 3 % below and above the computed critical speed of the thesis vehicle: the motion decays /
/// grows, at the least-damped eigenvalue's frequency within 1 %.
#[test]
fn time_runs_decay_below_and_grow_above_the_critical_speed() {
    let config = SimulationConfig::default();
    let model = LinearVehicle::new(&config, LinearDampers::Hydraulic).unwrap();
    let speeds: Vec<f64> = (1..=60).map(|i| 10.0 * i as f64 / 3.6).collect();
    let critical = model.critical_speed(&speeds, 1e-3).unwrap().unwrap();
    for (factor, grows) in [(0.97, false), (1.03, true)] {
        let speed = factor * critical;
        let mode = model.modes(speed).unwrap().remove(0);
        let plant = model.plant(speed).unwrap();
        assert_eq!(plant.dampers(), SecondaryLateralDampers::Hydraulic);
        let mut state = LateralState::default();
        state.set_position(dof::WHEELSET_LATERAL[0], 1e-3);
        let rails = StageRails::constant([[0.0; 2]; 4]);
        let dt = 1e-3;
        let (mut crossings, mut early, mut late) = (Vec::new(), 0.0_f64, 0.0_f64);
        let signal = |s: &LateralState| s.position(dof::TRUCK_LATERAL[0]);
        for n in 0..30_000 {
            let t = n as f64 * dt;
            let before = signal(&state);
            plant.step_held(t, &mut state, dt, &rails, [0.0; 4]);
            let after = signal(&state);
            if t >= 10.0 && before < 0.0 && after >= 0.0 {
                crossings.push(t + dt * before / (before - after));
            }
            if (10.0..15.0).contains(&t) {
                early = early.max(after.abs());
            }
            if t >= 25.0 {
                late = late.max(after.abs());
            }
        }
        let periods = crossings.len() - 1;
        let frequency = periods as f64 / (crossings[periods] - crossings[0]);
        println!(
            "V = {:.2} km/h ({factor} V_c): eigen {:.4} Hz, Re λ {:+.4} 1/s; time run {frequency:.4} Hz, \
             amplitude {early:.3e} → {late:.3e} m",
            speed * 3.6,
            mode.frequency_hz,
            mode.real
        );
        assert_eq!(mode.real > 0.0, grows);
        assert_eq!(late > early, grows, "{early} → {late}");
        assert!((frequency / mode.frequency_hz - 1.0).abs() < 0.01);
    }
}

/// Speed stepping after a 5 mm kink: the thesis vehicle with the saturated, flanged creep contact
/// is stable by EN 14363 well below its linear critical speed and not at 300 km/h.
#[test]
fn nonlinear_critical_speed_brackets_the_hunting() {
    let config = SimulationConfig::default();
    let speeds: Vec<f64> = [100.0, 300.0].map(|kmh| kmh / 3.6).to_vec();
    let kink = crate::track::LateralBump { amplitude_m: 5e-3, length_m: 10.0, position_m: 50.0 };
    let (runs, critical) = nonlinear_critical_speed(&config, &speeds, kink, 8.0).unwrap();
    for run in &runs {
        println!(
            "{:.0} km/h: EN 14363 ratio {:.3}, stable {}",
            run.speed_m_s * 3.6,
            run.worst_ratio,
            run.stable
        );
    }
    assert!(runs[0].stable);
    assert_eq!(critical, Some(speeds[1]));
}

/// The suspension alone (thesis spring contact, hydraulic dampers) is a passive mechanical
/// system: `M ∂ẍ/∂q` and `M ∂ẍ/∂q̇` are symmetric (a conservative stiffness and a Rayleigh
/// damping), which checks the signs of every suspension force against its reaction.
#[test]
fn suspension_stiffness_and_damping_matrices_are_symmetric() {
    use crate::lateral::{DOFS, LateralParams, LateralVehicle, STATE_LEN};
    let p = LateralParams::default();
    let plant = LateralVehicle::new(p, SecondaryLateralDampers::Hydraulic).unwrap();
    let a = jacobian(STATE_LEN, &[0.0; STATE_LEN], 1e-6, |x, dx| {
        let mut s = LateralState::default();
        s.0.copy_from_slice(x);
        dx.copy_from_slice(&plant.state_derivative(&s, &[[0.0; 2]; 4], &[0.0; 4]));
    });
    let mass = p.mass_diagonal();
    for (offset, what) in [(0, "stiffness"), (DOFS, "damping")] {
        let m = |i: usize, j: usize| mass[i] * a[(DOFS + i, offset + j)];
        let scale = (0..DOFS).map(|i| m(i, i).abs()).fold(0.0, f64::max);
        for i in 0..DOFS {
            for j in 0..i {
                assert!(
                    (m(i, j) - m(j, i)).abs() <= 1e-9 * scale,
                    "{what} ({}, {}): {} vs {}",
                    dof::NAMES[i],
                    dof::NAMES[j],
                    m(i, j),
                    m(j, i)
                );
            }
        }
    }
}

/// The MR Maxwell linearisation: at 0 A and a very large velocity amplitude its equivalent
/// damping is `c0 + 4 d0/(π v_m)` ≈ c0, and the series pre-yield spring (1.26 MN/m against
/// c0 ≈ 1 kN·s/m: corner at 200 Hz) is stiff at the hunting frequencies — so the modes equal those
/// of a hydraulic damper `c_sy = c_eq`.
#[test]
fn mr_maxwell_element_at_low_damping_acts_as_its_dashpot() {
    let config = SimulationConfig::default();
    let amplitude = 1.0e3;
    let equivalent = config.damper.damping_passive
        + 4.0 * config.damper.yield_force_passive / (core::f64::consts::PI * amplitude);
    let mr = LinearVehicle::new(
        &config,
        LinearDampers::MrConstantCurrent { current: 0.0, velocity_amplitude: amplitude },
    )
    .unwrap();
    let mut hydraulic_config = config.clone();
    hydraulic_config.vehicle.secondary_lateral_damping = equivalent;
    let hydraulic = LinearVehicle::new(&hydraulic_config, LinearDampers::Hydraulic).unwrap();
    assert_eq!(mr.state_len(), 34);
    for speed in [100.0 / 3.6, 250.0 / 3.6] {
        let (a, b) = (mr.modes(speed).unwrap(), hydraulic.modes(speed).unwrap());
        for (x, y) in a.iter().zip(&b).take(6) {
            assert!((x.imaginary - y.imaginary).abs() <= 1e-3 * y.imaginary.abs().max(1.0));
            assert!((x.real - y.real).abs() <= 1e-3 * y.real.abs().max(0.1), "{x:?} vs {y:?}");
        }
    }
}

/// Ideal viscous actuators `f = c Δ̇` with the hydraulic `c_sy` give the hydraulic model's
/// modes; friction (NSF) is not a linear law and is rejected.
#[test]
fn ideal_viscous_law_equals_the_hydraulic_dampers() {
    use controller::{LawConfig, NsfGains, ViscousGains};
    let config = SimulationConfig::default();
    let c = config.vehicle.secondary_lateral_damping;
    let active = LinearVehicle::new(
        &config,
        LinearDampers::Active(LawConfig::Viscous(ViscousGains { damping: c })),
    )
    .unwrap();
    let hydraulic = LinearVehicle::new(&config, LinearDampers::Hydraulic).unwrap();
    let (a, b) = (active.matrix(60.0).unwrap(), hydraulic.matrix(60.0).unwrap());
    assert!((&a - &b).abs().max() <= 1e-9 * b.abs().max());
    assert!(
        LinearVehicle::new(&config, LinearDampers::Active(LawConfig::Nsf(NsfGains::default())))
            .is_err()
    );
}

/// The sweep solves each grid speed once and reuses its eigenvalues: its modes, root locus and
/// critical speed are those of the per-speed calls that solve afresh ([`LinearVehicle::modes`],
/// [`LinearVehicle::critical_speed`]), bit for bit, with an unstable speed on the grid (the
/// thesis vehicle hunts below 200 km/h) so the bisection runs between cached grid points.
#[test]
fn sweep_equals_the_per_speed_modes_and_the_critical_speed_search() {
    let model = LinearVehicle::new(&SimulationConfig::default(), LinearDampers::Hydraulic).unwrap();
    let speeds: Vec<f64> = (5..=25).map(|i| 10.0 * i as f64 / 3.6).collect();
    let sweep = model.sweep(&speeds, 3).unwrap();
    let critical = model.critical_speed(&speeds, 0.1 / 3.6).unwrap();
    assert!(critical.is_some_and(|v| v > speeds[0] && v < speeds[speeds.len() - 1]));
    assert_eq!(sweep.critical_speed_m_s, critical);
    for (point, &speed) in sweep.points.iter().zip(&speeds) {
        let modes = model.modes(speed).unwrap();
        assert_eq!(point.least_damped, modes[..3]);
        let locus: Vec<[f64; 2]> = modes.iter().map(|m| [m.real, m.imaginary]).collect();
        assert_eq!(point.root_locus, locus);
    }
}

/// The probing search asks at the grid speeds by their index, in order up to the first unstable
/// one, then only strictly between that one and the last stable one: on `Re λ = V − 12.3` over
/// 0, 1, …, 20 m/s it probes the grid 0…13 and bisects inside (12, 13) to 12.3 within the
/// tolerance, as the plain search does.
#[test]
fn the_probing_search_names_grid_speeds_and_bisects_only_between_them() {
    let speeds: Vec<f64> = (0..=20).map(f64::from).collect();
    let mut probes = Vec::new();
    let found = critical_speed_probing(&speeds, 1e-3, |probe| {
        probes.push(probe);
        Ok::<_, ()>(probe.speed() - 12.3)
    })
    .unwrap()
    .unwrap();
    let grid: Vec<(usize, f64)> = probes
        .iter()
        .filter_map(|p| match *p {
            Probe::Grid(k, v) => Some((k, v)),
            Probe::Between(_) => None,
        })
        .collect();
    assert_eq!(grid, (0..=13).map(|k| (k, speeds[k])).collect::<Vec<_>>());
    assert!(probes[14..].iter().all(|p| matches!(*p, Probe::Between(v) if v > 12.0 && v < 13.0)));
    assert!((found - 12.3).abs() <= 1e-3, "{found}");
    let plain = critical_speed(&speeds, 1e-3, |v| Ok::<_, ()>(v - 12.3)).unwrap();
    assert_eq!(plain, Some(found));
}
