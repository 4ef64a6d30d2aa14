//! One `mrtrain-ecu` tick without the sockets: decode a 240-byte sensor frame, link checks, the
//! controller for four dampers (default clipped NSV with force feedback, all checks on), the
//! command frame encoded — what the ECU computes per millisecond besides `recv`/`send` and the log
//! queue. Each iteration first encodes the next frame (sequence n, as the simulator would);
//! `protocol/sensor encode+decode` shows that part alone. The `keyed` variants authenticate both
//! frames with HMAC-SHA-256 (a sensor frame tagged and verified, a command frame tagged).

use criterion::{Criterion, criterion_group, criterion_main};
use ecu::auth::Authenticator;
use ecu::config::LinkConfig;
use ecu::engine::Engine;
use ecu::protocol::{COMMAND_FRAME_LEN, SENSOR_FRAME_LEN, SensorFrame};
use std::hint::black_box;

const SESSION: u32 = 0xBE7C_0001;

const SAMPLES: usize = 1000;

fn frames() -> Vec<SensorFrame> {
    let w = std::f64::consts::TAU * 1.5;
    (0..SAMPLES)
        .map(|k| {
            let t = k as f64 * 1e-3;
            let mut frame = SensorFrame::new(k as u32, k as u64 * 1_000_000);
            for (d, s) in frame.dampers.iter_mut().enumerate() {
                let p = d as f64 * 0.7;
                s.displacement = Some(0.005 * (w * t + p).sin());
                s.force = Some(2000.0 * (w * t + p).cos() + 300.0 * (w * t + p).sin());
                s.body_velocity = Some(0.02 * (w * t + p).cos());
                s.body_acceleration = Some(-0.02 * w * (w * t + p).sin());
                s.bogie_velocity = Some(0.03 * (w * t + p).cos());
            }
            frame
        })
        .collect()
}

fn tick(c: &mut Criterion) {
    let frames = frames();
    let link = LinkConfig { timeout_s: 1e9, ..LinkConfig::default() };
    let (mut rx, mut tx) = ([0u8; SENSOR_FRAME_LEN], [0u8; COMMAND_FRAME_LEN]);
    let key = Authenticator::new(&[0x5a; 32]).unwrap();
    for (name, auth) in [("", Authenticator::none()), (" keyed", key.clone())] {
        let mut engine =
            Engine::<f64>::new(Default::default(), 1e-3, link.params(), auth.clone(), 1).unwrap();
        let mut n: u32 = 0;
        let id = format!("ecu/engine tick{name} (decode, checks, controller x4, encode)");
        c.bench_function(&id, |b| {
            b.iter(|| {
                let mut frame = frames[n as usize % SAMPLES];
                frame.sequence = n;
                n = n.wrapping_add(1);
                let bytes = frame.encode(SESSION, &auth, &mut rx).unwrap();
                let now = u64::from(n) * 1_000_000;
                engine.receive(black_box(bytes), now, &mut |e| {
                    black_box(e);
                });
                let out = engine.tick(now, &mut |e| {
                    black_box(e);
                });
                black_box(out.command.encode(&auth, &mut tx).map(|b| b[0]))
            })
        });
        c.bench_function(&format!("ecu/protocol/sensor encode+decode{name}"), |b| {
            let mut k = 0;
            b.iter(|| {
                k = (k + 1) % SAMPLES;
                let bytes = frames[k].encode(SESSION, &auth, &mut rx).unwrap();
                black_box(SensorFrame::decode(black_box(bytes), &auth).unwrap().frame.sequence)
            })
        });
    }
    c.bench_function("ecu/auth/HMAC-SHA-256 tag of a sensor frame (188 bytes)", |b| {
        b.iter(|| black_box(key.tag(black_box(&rx[..188]))))
    });
}

criterion_group!(benches, tick);
criterion_main!(benches);
