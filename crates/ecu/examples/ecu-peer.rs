//! A UDP peer for `mrtrain-ecu` timing runs: sends synthetic sensor frames at a fixed rate (its
//! own clock, like a free-running vehicle bus), reads the commands, and prints the round trip
//! (frame sent → command echoing it received) as p50/p99/max.
//!
//! `cargo run --release -p ecu --example ecu-peer -- ADDR [RATE_HZ] [SECONDS]`

use std::net::{SocketAddr, UdpSocket};
use std::time::{Duration, Instant};

use controller::DamperSignals;
use ecu::auth::Authenticator;
use ecu::protocol::{CommandFrame, LinkStatus, SENSOR_FRAME_LEN, SensorFrame};

/// This peer's session (any constant: one run per ECU start in the timing script).
const SESSION: u32 = 0x7157_0001;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let ecu: SocketAddr = args.next().ok_or("usage: ecu-peer ADDR [RATE_HZ] [SECONDS]")?.parse()?;
    let rate: f64 = args.next().map_or(Ok(1000.0), |a| a.parse())?;
    let seconds: f64 = args.next().map_or(Ok(10.0), |a| a.parse())?;
    let socket = UdpSocket::bind("127.0.0.1:0")?;
    socket.set_nonblocking(true)?;
    let period = Duration::from_secs_f64(1.0 / rate);
    let frames = (seconds * rate) as u32;
    let start = Instant::now();
    let mut sent_at = vec![start; frames as usize];
    let mut round_trip = Vec::with_capacity(frames as usize);
    let mut buf = [0u8; SENSOR_FRAME_LEN];
    let mut rx = [0u8; 512];
    let w = 2.0 * std::f64::consts::PI * 1.5;
    for k in 0..frames {
        let due = start + period * k;
        loop {
            drain(&socket, &mut rx, &sent_at, &mut round_trip);
            let now = Instant::now();
            if now >= due {
                break;
            }
            std::thread::sleep((due - now).min(Duration::from_micros(200)));
        }
        let t = f64::from(k) / rate;
        let mut frame = SensorFrame::new(k, (t * 1e9) as u64);
        frame.dampers = core::array::from_fn(|d| {
            let p = d as f64 * 0.7;
            DamperSignals {
                displacement: Some(0.005 * (w * t + p).sin()),
                force: Some(2000.0 * (w * t + p).cos()),
                body_velocity: Some(0.02 * (w * t + p).cos()),
                body_acceleration: Some(-0.02 * w * (w * t + p).sin()),
                bogie_velocity: Some(0.03 * (w * t + p).cos()),
                bogie_acceleration: Some(-0.03 * w * (w * t + p).sin()),
            }
        });
        sent_at[k as usize] = Instant::now();
        socket.send_to(
            frame.encode(SESSION, &Authenticator::none(), &mut buf).ok_or("buffer")?,
            ecu,
        )?;
    }
    let end = Instant::now() + Duration::from_millis(50);
    while Instant::now() < end {
        drain(&socket, &mut rx, &sent_at, &mut round_trip);
    }
    round_trip.sort_unstable();
    let pct = |p: f64| {
        round_trip.get(((round_trip.len() as f64 - 1.0) * p) as usize).copied().unwrap_or(0)
    };
    println!(
        "peer: {frames} frames sent at {rate} Hz, {} answered; round trip p50 {} us, p99 {} us, max {} us",
        round_trip.len(),
        pct(0.5) / 1000,
        pct(0.99) / 1000,
        round_trip.last().copied().unwrap_or(0) / 1000
    );
    Ok(())
}

/// Reads every waiting command; records the round trip of each first answer to a frame.
fn drain(socket: &UdpSocket, rx: &mut [u8; 512], sent_at: &[Instant], round_trip: &mut Vec<u64>) {
    while let Ok(n) = socket.recv(rx) {
        if let Ok(c) = CommandFrame::decode(&rx[..n], &Authenticator::none())
            && !c.status.contains(LinkStatus::NO_NEW_FRAME)
            && let Some(t) = sent_at.get(c.echo_sequence as usize)
        {
            round_trip.push(t.elapsed().as_nanos() as u64);
        }
    }
}
