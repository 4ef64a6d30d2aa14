//! The tick logic without sockets: bit-identity with the in-process controller, and link
//! supervision (timeout, gap, duplicate, bad frame, NaN, recovery after N good frames), the
//! sequence window and restart rule, authentication, and the attacks of issue 12.

mod common;

use common::{PERIOD_NS, SESSION, keyed, sensor_bytes as bytes, sensor_bytes_with, signals};
use controller::{Controller, ControllerConfig, Frame};
use ecu::auth::Authenticator;
use ecu::config::LinkConfig;
use ecu::engine::{Engine, Event, FaultCause, Verdict};
use ecu::protocol::{
    CommandFrame, DecodeError, Field, LinkStatus, OutputMode, SENSOR_FRAME_LEN, SensorFrame,
};

fn link() -> LinkConfig {
    LinkConfig { timeout_s: 0.005, recovery_frames: 4, ..LinkConfig::default() }
}

fn engine() -> Engine<f64> {
    engine_with(link(), Authenticator::none())
}

fn engine_with(link: LinkConfig, auth: Authenticator) -> Engine<f64> {
    Engine::new(ControllerConfig::default(), 1e-3, link.params(), auth, 0xEC0).unwrap()
}

/// Feeds frame `sequence` (if any) at tick `k` and ticks; returns the command and the events.
fn tick(engine: &mut Engine<f64>, k: u64, datagram: Option<&[u8]>) -> (CommandFrame, Vec<Event>) {
    let mut events = Vec::new();
    let now = k * PERIOD_NS;
    if let Some(d) = datagram {
        engine.receive(d, now, &mut |e| events.push(e));
    }
    let out = engine.tick(now, &mut |e| events.push(e));
    (out.command, events)
}

fn all_link_safe(command: &CommandFrame) -> bool {
    command.dampers.iter().all(|d| d.mode == OutputMode::LinkSafe && d.current == 0.0)
}

fn controlled(command: &CommandFrame) -> bool {
    command.dampers.iter().all(|d| d.mode == OutputMode::ForceFeedback)
}

#[test]
fn commands_equal_the_in_process_controller_bit_for_bit() {
    let mut engine = engine();
    let mut reference = Controller::<f64, 4>::new(ControllerConfig::default()).unwrap();
    let mut nonzero = 0;
    for k in 0..3000u64 {
        let (command, _) = tick(&mut engine, k, Some(&bytes(k as u32)));
        let expected = reference.tick(&Frame { dt: 1e-3, dampers: signals(k) });
        for (got, want) in command.dampers.iter().zip(&expected) {
            assert_eq!(got.current.to_bits(), want.current.to_bits(), "tick {k}");
            assert_eq!(got.desired_force.to_bits(), want.desired_force.to_bits(), "tick {k}");
            nonzero += usize::from(got.current > 0.0);
        }
        assert_eq!(command.echo_sequence, k as u32);
    }
    // The comparison is not vacuous: clipped NSV commands current in a fair share of the ticks
    // (708 of 12 000 damper-ticks with these signals).
    assert!(nonzero > 600, "only {nonzero} non-zero currents");
}

#[test]
fn waiting_for_the_first_frame_is_safe_and_raises_no_timeout() {
    let mut engine = engine();
    for k in 0..20 {
        let (command, events) = tick(&mut engine, k, None);
        assert!(all_link_safe(&command));
        assert!(events.is_empty(), "{events:?}");
    }
    let (command, events) = tick(&mut engine, 20, Some(&bytes(0)));
    assert!(controlled(&command), "the first good frame is used at once");
    assert!(events.contains(&Event::LinkUp { session: SESSION, sequence: 0 }));
    assert_eq!((command.echo_session, command.echo_sequence, command.session), (SESSION, 0, 0xEC0));
}

#[test]
fn silence_faults_the_link_on_the_first_tick_past_the_timeout_and_recovers_after_n_frames() {
    let mut engine = engine();
    for k in 0..50 {
        assert!(controlled(&tick(&mut engine, k, Some(&bytes(k as u32))).0));
    }
    // Last frame at tick 49; timeout 5 ms = 5 ticks: ticks 50..=54 hold, tick 55 is past it.
    for k in 50..=54 {
        let (command, events) = tick(&mut engine, k, None);
        assert!(controlled(&command), "tick {k} is within the timeout");
        assert!(command.status.contains(LinkStatus::NO_NEW_FRAME));
        assert!(events.is_empty());
    }
    let (command, events) = tick(&mut engine, 55, None);
    assert!(all_link_safe(&command), "safe current the first tick after the timeout");
    assert!(command.status.contains(LinkStatus::TIMEOUT));
    assert!(command.status.contains(LinkStatus::LINK_FAULT));
    assert!(matches!(events[0], Event::Timeout { silent_ns: 6_000_000 }), "{events:?}");
    assert!(events.contains(&Event::LinkFault(FaultCause::Timeout)));
    // Silence goes on: still safe, no repeated events.
    for k in 56..100 {
        let (command, events) = tick(&mut engine, k, None);
        assert!(all_link_safe(&command));
        assert!(events.is_empty());
    }
    // Frames resume at sequence 50 (no gap): 3 frames still safe, the 4th recovers.
    for (i, k) in (100..103).enumerate() {
        let (command, _) = tick(&mut engine, k, Some(&bytes(50 + i as u32)));
        assert!(all_link_safe(&command), "frame {} of 4", i + 1);
    }
    let (command, events) = tick(&mut engine, 103, Some(&bytes(53)));
    assert!(events.contains(&Event::LinkRecovered { frames: 4 }), "{events:?}");
    assert!(!command.status.contains(LinkStatus::LINK_FAULT));
    // The controller was reset, so its first output after recovery is that of a fresh one fed
    // the same four frames.
    let mut fresh = Controller::<f64, 4>::new(ControllerConfig::default()).unwrap();
    let mut expected = None;
    for s in 50..54 {
        expected = Some(fresh.tick(&Frame { dt: 1e-3, dampers: signals(s) }));
    }
    let expected = expected.unwrap();
    for (got, want) in command.dampers.iter().zip(&expected) {
        assert_eq!(got.current.to_bits(), want.current.to_bits());
    }
}

#[test]
fn a_sequence_gap_faults_and_recovers() {
    let mut engine = engine();
    for k in 0..10 {
        tick(&mut engine, k, Some(&bytes(k as u32)));
    }
    let (command, events) = tick(&mut engine, 10, Some(&bytes(12)));
    assert!(all_link_safe(&command));
    assert!(command.status.contains(LinkStatus::SEQUENCE_GAP));
    assert!(events.contains(&Event::SequenceGap { sequence: 12, lost: 2 }));
    assert!(events.contains(&Event::LinkFault(FaultCause::SequenceGap)));
    // The frame after the gap counts as the first good one.
    for k in 11..13 {
        assert!(all_link_safe(&tick(&mut engine, k, Some(&bytes(k as u32 + 2))).0), "tick {k}");
    }
    let (command, events) = tick(&mut engine, 13, Some(&bytes(15)));
    assert!(controlled(&command));
    assert!(events.contains(&Event::LinkRecovered { frames: 4 }));
}

#[test]
fn gap_tolerance_admits_small_losses() {
    let mut engine = engine_with(LinkConfig { gap_tolerance: 2, ..link() }, Authenticator::none());
    tick(&mut engine, 0, Some(&bytes(0)));
    let (command, events) = tick(&mut engine, 1, Some(&bytes(3)));
    assert!(controlled(&command), "{events:?}");
    let (command, _) = tick(&mut engine, 2, Some(&bytes(7)));
    assert!(all_link_safe(&command), "3 lost > tolerance 2");
}

#[test]
fn duplicates_and_old_frames_are_discarded_without_a_fault() {
    let mut engine = engine();
    for k in 0..10 {
        tick(&mut engine, k, Some(&bytes(k as u32)));
    }
    let (command, events) = tick(&mut engine, 10, Some(&bytes(9)));
    assert!(controlled(&command));
    assert!(command.status.contains(LinkStatus::DUPLICATE));
    assert!(command.status.contains(LinkStatus::NO_NEW_FRAME), "the duplicate is not used");
    assert_eq!(events, vec![Event::Duplicate { sequence: 9, last: 9 }]);
    let (_, events) = tick(&mut engine, 11, Some(&bytes(3)));
    assert_eq!(events, vec![Event::Duplicate { sequence: 3, last: 9 }]);
    let (command, events) = tick(&mut engine, 12, Some(&bytes(10)));
    assert!(controlled(&command) && events.is_empty(), "{events:?}");
    assert_eq!(command.echo_sequence, 10);
}

#[test]
fn bad_datagrams_are_discarded_without_a_fault_and_a_lost_frame_faults_as_a_gap() {
    for (name, datagram, expected) in [
        ("garbage", b"hello, ECU".to_vec(), DecodeError::TooShort { len: 10, needed: 24 }),
        ("truncated", bytes(10)[..150].to_vec(), DecodeError::TooShort { len: 150, needed: 240 }),
        (
            "bad crc",
            {
                let mut b = bytes(10);
                b[50] ^= 4;
                b
            },
            DecodeError::BadCrc { stored: 0, computed: 0 },
        ),
    ] {
        let mut engine = engine();
        for k in 0..10 {
            tick(&mut engine, k, Some(&bytes(k as u32)));
        }
        let mut events = Vec::new();
        let verdict = engine.receive(&datagram, 10 * PERIOD_NS, &mut |e| events.push(e));
        assert_eq!(verdict, Verdict::Discarded, "{name}");
        let command = engine.tick(10 * PERIOD_NS, &mut |e| events.push(e)).command;
        assert!(controlled(&command), "{name}: a bad datagram alone does not fault the link");
        assert!(command.status.contains(LinkStatus::BAD_FRAME), "{name}");
        assert!(!command.status.contains(LinkStatus::LINK_FAULT), "{name}");
        match (&events[0], expected) {
            (Event::BadFrame(DecodeError::BadCrc { .. }), DecodeError::BadCrc { .. }) => {}
            (Event::BadFrame(got), want) => assert_eq!(*got, want, "{name}"),
            (other, _) => panic!("{name}: {other:?}"),
        }
        // Frame 10 was the one corrupted, so it is lost: 11 is a gap of 1, which faults; four
        // good frames (11 the first) recover.
        let (command, events) = tick(&mut engine, 11, Some(&bytes(11)));
        assert!(all_link_safe(&command), "{name}");
        assert!(events.contains(&Event::SequenceGap { sequence: 11, lost: 1 }), "{name}");
        for k in 12..14 {
            assert!(all_link_safe(&tick(&mut engine, k, Some(&bytes(k as u32))).0), "{name}");
        }
        assert!(controlled(&tick(&mut engine, 14, Some(&bytes(14))).0), "{name}");
    }
}

/// Issue 12: "Sender restart locks the link out" (0 of 1010 commands controlled before).
#[test]
fn a_restarted_sender_is_accepted_once_the_link_has_been_silent_for_the_timeout() {
    let mut engine = engine();
    for k in 0..100 {
        tick(&mut engine, k, Some(&bytes(k as u32 + 5000)));
    }
    // The sender reboots at once (no silence) and counts from 0 again in a new session: its
    // frames are discarded while the old reference is fresh, i.e. for the 5 ms timeout …
    let restarted = 0xB007_0002;
    let mut first_accepted = None;
    for (n, k) in (100..130).enumerate() {
        let mut events = Vec::new();
        let frame = sensor_bytes_with(restarted, n as u32, &Authenticator::none());
        let verdict = engine.receive(&frame, k * PERIOD_NS, &mut |e| events.push(e));
        engine.tick(k * PERIOD_NS, &mut |e| events.push(e));
        if verdict == Verdict::Accepted && first_accepted.is_none() {
            first_accepted = Some(k);
            assert!(
                events.contains(&Event::Resynchronised {
                    from: (SESSION, 5099),
                    to: (restarted, n as u32)
                }),
                "{events:?}"
            );
        }
    }
    // … last frame of the old session at tick 99: silent for more than 5 ms from tick 105 on.
    assert_eq!(first_accepted, Some(105));
    // Then controlled after recovery_frames = 4 accepted frames, and for good.
    let (command, _) =
        tick(&mut engine, 130, Some(&sensor_bytes_with(restarted, 30, &Authenticator::none())));
    assert!(controlled(&command));
    assert_eq!((command.echo_session, command.echo_sequence), (restarted, 30));
}

#[test]
fn a_sender_silent_longer_than_the_timeout_is_accepted_with_its_first_frame() {
    let mut engine = engine();
    for k in 0..100 {
        tick(&mut engine, k, Some(&bytes(k as u32 + 5000)));
    }
    for k in 100..120 {
        tick(&mut engine, k, None);
    }
    let mut events = Vec::new();
    let frame = sensor_bytes_with(SESSION, 0, &Authenticator::none());
    assert_eq!(engine.receive(&frame, 120 * PERIOD_NS, &mut |e| events.push(e)), Verdict::Accepted);
}

/// With a key, after a silence: a rebooted sender (a new session, from 0) and a live one after an
/// outage (its own session, numbered on) are accepted with their first frame; the sender's own
/// old frames are replays.
#[test]
fn with_a_key_a_silence_admits_a_new_session_or_newer_frames_not_replays() {
    let auth = keyed();
    let mut engine = engine_with(link(), auth.clone());
    for k in 0..100 {
        tick(&mut engine, k, Some(&sensor_bytes_with(SESSION, k as u32 + 5000, &auth)));
    }
    for k in 100..120 {
        tick(&mut engine, k, None);
    }
    for (session, sequence, verdict) in [
        (SESSION, 0, Verdict::Discarded),
        (SESSION, 5099, Verdict::Discarded),
        (SESSION, 5120, Verdict::Accepted),
        (0xB007_0003, 0, Verdict::Accepted),
    ] {
        let mut engine = engine.clone();
        let frame = sensor_bytes_with(session, sequence, &auth);
        let got = engine.receive(&frame, 120 * PERIOD_NS, &mut |_| {});
        assert_eq!(got, verdict, "session {session:#x} frame {sequence}");
    }
}

/// With a key, a replay of an earlier session after a silence longer than the timeout is
/// discarded (before, the silence let it in like a restarted sender) and the restarted sender
/// keeps the link.
#[test]
fn with_a_key_a_replayed_earlier_session_after_a_silence_is_discarded() {
    let auth = keyed();
    let mut engine = engine_with(link(), auth.clone());
    let recorded: Vec<Vec<u8>> =
        (0..100u32).map(|k| sensor_bytes_with(SESSION, k + 5000, &auth)).collect();
    for (k, frame) in recorded.iter().enumerate() {
        tick(&mut engine, k as u64, Some(frame));
    }
    // The sender restarts in a new session after a silence …
    let restarted = 0xB007_0002;
    for k in 100..120 {
        tick(&mut engine, k, None);
    }
    for (n, k) in (120..140u64).enumerate() {
        tick(&mut engine, k, Some(&sensor_bytes_with(restarted, n as u32, &auth)));
    }
    // … falls silent again, and an attacker replays the recorded session.
    for k in 140..160 {
        tick(&mut engine, k, None);
    }
    let mut events = Vec::new();
    for frame in &recorded {
        let verdict = engine.receive(frame, 160 * PERIOD_NS, &mut |e| events.push(e));
        assert_eq!(verdict, Verdict::Discarded);
    }
    // One event per tick for its discards (the log is not flooded).
    assert_eq!(events, vec![Event::RetiredSession { session: SESSION, current: restarted }]);
    let (command, _) = tick(&mut engine, 161, Some(&sensor_bytes_with(restarted, 20, &auth)));
    assert_eq!((command.echo_session, command.echo_sequence), (restarted, 20));
}

/// Issue 12: "One forged frame locks it out for good" (a valid-CRC frame numbered
/// last + 2³¹ − 1: 0 of 1124 later commands controlled before).
#[test]
fn a_forged_far_ahead_frame_cannot_lock_the_link() {
    for forged_ahead in [u32::MAX / 2, 65, 1 << 20] {
        let mut engine = engine();
        for k in 0..50 {
            tick(&mut engine, k, Some(&bytes(k as u32)));
        }
        let forged = bytes(49u32.wrapping_add(forged_ahead));
        let mut events = Vec::new();
        assert_eq!(
            engine.receive(&forged, 50 * PERIOD_NS, &mut |e| events.push(e)),
            Verdict::Discarded
        );
        assert_eq!(
            events,
            vec![Event::FarAhead { sequence: 49u32.wrapping_add(forged_ahead), last: 49 }]
        );
        let mut controlled_count = 0;
        for k in 50..1050u64 {
            let (command, _) = tick(&mut engine, k, Some(&bytes(k as u32)));
            controlled_count += usize::from(controlled(&command));
        }
        assert_eq!(controlled_count, 1000, "ahead {forged_ahead}");
    }
}

/// Without a key, a forged frame inside the window is accepted (nothing tells it from the
/// sender's), but it holds the real frames off for at most the timeout.
#[test]
fn without_a_key_a_forged_frame_inside_the_window_costs_at_most_the_timeout() {
    let mut engine = engine();
    for k in 0..50 {
        tick(&mut engine, k, Some(&bytes(k as u32)));
    }
    tick(&mut engine, 50, Some(&bytes(49 + 64)));
    let first_controlled_again = (51..200u64)
        .find(|&k| {
            let (command, _) = tick(&mut engine, k, Some(&bytes(k as u32)));
            controlled(&command) && command.echo_sequence == k as u32
        })
        .unwrap();
    // Discarded as old until the timeout (5 ms after tick 50), then 4 frames to recover.
    assert_eq!(first_controlled_again, 50 + 6 + 3);
}

/// Issue 12: with `link.peer` set, one garbage byte per millisecond kept the link in safe mode.
#[test]
fn a_flood_of_invalid_datagrams_cannot_hold_a_good_link_in_safe_mode() {
    let mut engine = engine();
    let mut corrupted = bytes(0);
    corrupted[100] ^= 1;
    let forged_key = sensor_bytes_with(SESSION, 0, &keyed());
    let mut controlled_count = 0;
    for k in 0..2000u64 {
        for junk in [&b"\x00"[..], &corrupted, &forged_key[..100], &bytes(0)] {
            engine.receive(junk, k * PERIOD_NS, &mut |_| {});
        }
        let (command, events) = tick(&mut engine, k, Some(&bytes(k as u32 + 1)));
        controlled_count += usize::from(controlled(&command));
        assert!(
            events
                .iter()
                .filter(|e| matches!(e, Event::BadFrame(_) | Event::Duplicate { .. }))
                .count()
                <= 1
        );
    }
    assert_eq!(controlled_count, 2000);
}

#[test]
fn with_a_key_no_forged_frame_is_acted_on() {
    let auth = keyed();
    let mut engine = engine_with(link(), auth.clone());
    let good = |s: u32| sensor_bytes_with(SESSION, s, &keyed());
    for k in 0..20 {
        assert!(controlled(&tick(&mut engine, k, Some(&good(k as u32))).0));
    }
    // Forgeries: no key, another key, a good frame with its values changed and CRC fixed, a
    // good frame with a flipped tag bit (CRC fixed): all discarded with BadTag, no effect.
    let other = Authenticator::from_hex(&"ab".repeat(32)).unwrap();
    let mut tampered = good(20);
    tampered[40] ^= 0x40;
    let mut flipped = good(20);
    flipped[SENSOR_FRAME_LEN - 10] ^= 1;
    for f in [&mut tampered, &mut flipped] {
        let n = f.len();
        let crc = ecu::protocol::crc32(&f[..n - 4]);
        f[n - 4..].copy_from_slice(&crc.to_le_bytes());
    }
    let before = tick(&mut engine, 20, Some(&good(20))).0;
    for forged in [bytes(21), sensor_bytes_with(SESSION, 21, &other), tampered, flipped] {
        let mut events = Vec::new();
        assert_eq!(
            engine.receive(&forged, 21 * PERIOD_NS, &mut |e| events.push(e)),
            Verdict::Discarded
        );
        assert_eq!(events, vec![Event::BadFrame(DecodeError::BadTag)]);
        let after = engine.tick(21 * PERIOD_NS, &mut |_| {}).command;
        assert!(after.status.contains(LinkStatus::NO_NEW_FRAME));
        assert_eq!(after.echo_sequence, 20);
        assert_eq!(after.currents(), before.currents());
    }
    // The command frames are tagged: they decode under the key only.
    let mut buf = [0u8; 256];
    let bytes_out = before.encode(&auth, &mut buf).unwrap().to_vec();
    assert!(CommandFrame::decode(&bytes_out, &auth).is_ok());
    assert_eq!(CommandFrame::decode(&bytes_out, &other), Err(DecodeError::BadTag));
}

#[test]
fn a_replayed_old_session_is_discarded_while_the_link_is_live() {
    let mut engine = engine();
    let old = 0x01D0_5E55;
    for k in 0..10 {
        tick(&mut engine, k, Some(&bytes(k as u32)));
    }
    let mut events = Vec::new();
    let replay = sensor_bytes_with(old, 1000, &Authenticator::none());
    assert_eq!(
        engine.receive(&replay, 10 * PERIOD_NS, &mut |e| events.push(e)),
        Verdict::Discarded
    );
    assert_eq!(events, vec![Event::ForeignSession { session: old, current: SESSION }]);
    let (command, _) = tick(&mut engine, 10, Some(&bytes(10)));
    assert!(controlled(&command) && command.status.contains(LinkStatus::REJECTED));
}

/// Issue 12: "a NaN in an unused signal is logged but the command says no fault".
#[test]
fn fault_bits_flag_every_invalid_signal_used_by_the_law_or_not() {
    let mut engine = engine();
    for k in 0..20 {
        tick(&mut engine, k, Some(&bytes(k as u32)));
    }
    // The default clipped NSV with force feedback uses x and f, not the body/bogie signals.
    let mut frame = SensorFrame { sequence: 20, timestamp_ns: 0, dampers: signals(20) };
    frame.dampers[0].body_acceleration = Some(f64::NAN);
    frame.dampers[1].bogie_velocity = Some(f64::INFINITY);
    frame.dampers[2].body_velocity = Some(1e3); // outside ±2 m/s
    frame.dampers[3].bogie_acceleration = Some(-250.0); // outside ±100 m/s²
    let mut buf = [0u8; SENSOR_FRAME_LEN];
    let datagram = frame.encode(SESSION, &Authenticator::none(), &mut buf).unwrap().to_vec();
    let (command, _) = tick(&mut engine, 20, Some(&datagram));
    assert_eq!(command.dampers[0].faults, 1 << 3);
    assert_eq!(command.dampers[1].faults, 1 << 4);
    assert_eq!(command.dampers[2].faults, 1 << 2);
    assert_eq!(command.dampers[3].faults, 1 << 5);
    // The law does not use them: control goes on.
    assert!(controlled(&command));
}

#[test]
fn nan_sends_only_the_affected_damper_to_the_safe_current() {
    let mut engine = engine();
    for k in 0..20 {
        tick(&mut engine, k, Some(&bytes(k as u32)));
    }
    let mut frame = SensorFrame { sequence: 20, timestamp_ns: 0, dampers: signals(20) };
    frame.dampers[1].displacement = Some(f64::NAN);
    let mut buf = [0u8; SENSOR_FRAME_LEN];
    let (command, events) = tick(
        &mut engine,
        20,
        Some(frame.encode(SESSION, &Authenticator::none(), &mut buf).unwrap()),
    );
    assert_eq!(command.dampers[1].mode, OutputMode::SafeCurrent);
    assert_eq!(command.dampers[1].current, 0.0);
    assert_eq!(command.dampers[1].faults & 1, 1, "displacement flagged");
    for d in [0, 2, 3] {
        assert_eq!(command.dampers[d].mode, OutputMode::ForceFeedback, "damper {d}");
    }
    assert!(events.contains(&Event::NonFinite(Field::Displacement(1))));
    assert!(
        events
            .iter()
            .any(|e| matches!(e, Event::ModeChange { damper: 1, to: OutputMode::SafeCurrent, .. }))
    );
    // An out-of-range force on damper 3 (limit ±30 kN): the observer takes over (default
    // fallback), the others are unaffected.
    let mut frame = SensorFrame { sequence: 21, timestamp_ns: 0, dampers: signals(21) };
    frame.dampers[3].force = Some(1e6);
    let (command, _) = tick(
        &mut engine,
        21,
        Some(frame.encode(SESSION, &Authenticator::none(), &mut buf).unwrap()),
    );
    assert_eq!(command.dampers[3].mode, OutputMode::ObserverTakeover);
    assert_eq!(command.dampers[0].mode, OutputMode::ForceFeedback);
}
