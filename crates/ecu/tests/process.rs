//! `mrtrain-ecu` as a real process on 127.0.0.1 (ephemeral port), driven by a test-side UDP peer.
//! Every loop here is bounded in count and time.

mod common;

use std::io::{Read, Write};
use std::net::UdpSocket;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use common::{
    EcuProcess, SESSION, sensor_bytes, signals, start_ecu, start_ecu_answering_sender, temp_path,
};
use controller::{Controller, ControllerConfig, Frame};
use ecu::auth::Authenticator;
use ecu::hil::HilClient;
use ecu::protocol::{
    COMMAND_FRAME_LEN, CommandFrame, LinkStatus, OutputMode, SENSOR_FRAME_LEN, SensorFrame,
};

fn all_link_safe(c: &CommandFrame) -> bool {
    c.dampers.iter().all(|d| d.mode == OutputMode::LinkSafe && d.current == 0.0)
}

fn controlled(c: &CommandFrame) -> bool {
    c.dampers.iter().all(|d| d.mode == OutputMode::ForceFeedback)
}

/// Sends good frames `range` one by one, each answered before the next; the last answer.
fn good_frames(ecu: &EcuProcess, range: std::ops::Range<u32>) -> CommandFrame {
    let mut last = None;
    for s in range {
        ecu.send(&sensor_bytes(s));
        last = ecu.until_echo(s).pop();
    }
    last.unwrap()
}

#[test]
fn fault_injection_through_the_socket_and_a_finished_log_on_sigterm() {
    let log = temp_path("faults.mcap");
    // The link timeout: long enough that a loaded test machine's scheduling delays between the
    // frames below never reach it, short enough for the silent-sender step to see it.
    const TIMEOUT_NS: u64 = 250_000_000;
    let toml = format!(
        "[timing]\nperiod_s = 0.001\nwatchdog_s = 1.0\n[link]\ntimeout_s = {}\nrecovery_frames = 5\n[log]\npath = {:?}\n",
        TIMEOUT_NS as f64 * 1e-9,
        log.display().to_string()
    );
    let ecu = start_ecu("faults", &toml, &[]);
    // Before any frame: the ECU sends the safe current to its configured peer every tick.
    let waiting = ecu.commands_for(Duration::from_millis(30), 100);
    assert!(!waiting.is_empty() && waiting.iter().all(all_link_safe));

    assert!(controlled(&good_frames(&ecu, 0..100)));

    // Garbage and truncated frames are discarded without a fault.
    let mut next = 100;
    for bad in [b"garbage datagram".to_vec(), sensor_bytes(5)[..120].to_vec()] {
        ecu.send(&bad);
        ecu.send(&sensor_bytes(next));
        let seen = ecu.until_echo(next);
        assert!(seen.iter().any(|c| c.status.contains(LinkStatus::BAD_FRAME)));
        assert!(controlled(seen.last().unwrap()), "a bad datagram alone does not fault");
        next += 1;
    }
    // A corrupted frame of the sender is lost: the next one is a gap, which faults the link;
    // 5 good frames (the one after the gap the first) recover it.
    let mut corrupted = sensor_bytes(next);
    corrupted[77] ^= 0x01;
    ecu.send(&corrupted);
    ecu.send(&sensor_bytes(next + 1));
    let seen = ecu.until_echo(next + 1);
    assert!(seen.iter().any(|c| c.status.contains(LinkStatus::BAD_FRAME)));
    assert!(all_link_safe(seen.last().unwrap()), "the link is faulted");
    assert!(all_link_safe(&good_frames(&ecu, next + 2..next + 5)), "4 good frames are not enough");
    assert!(controlled(&good_frames(&ecu, next + 5..next + 6)), "the 5th recovers");
    next += 6;

    // A duplicated frame is discarded without a fault.
    ecu.send(&sensor_bytes(next - 1));
    ecu.send(&sensor_bytes(next));
    let seen = ecu.until_echo(next);
    assert!(seen.iter().any(|c| c.status.contains(LinkStatus::DUPLICATE)));
    assert!(controlled(seen.last().unwrap()));
    next += 1;

    // Dropped frames: a gap of 3 faults the link until 5 good frames.
    ecu.send(&sensor_bytes(next + 3));
    let seen = ecu.until_echo(next + 3);
    assert!(seen.last().unwrap().status.contains(LinkStatus::SEQUENCE_GAP));
    assert!(all_link_safe(seen.last().unwrap()));
    assert!(controlled(&good_frames(&ecu, next + 4..next + 8)));
    next += 8;

    // NaN displacement on damper 2: that damper alone goes to the safe current.
    let mut frame =
        SensorFrame { sequence: next, timestamp_ns: 0, dampers: signals(u64::from(next)) };
    frame.dampers[2].displacement = Some(f64::NAN);
    let mut buf = [0u8; SENSOR_FRAME_LEN];
    ecu.send(frame.encode(SESSION, &Authenticator::none(), &mut buf).unwrap());
    let answer = *ecu.until_echo(next).last().unwrap();
    assert_eq!(answer.dampers[2].mode, OutputMode::SafeCurrent);
    assert_eq!(answer.dampers[2].current, 0.0);
    assert_eq!(answer.dampers[0].mode, OutputMode::ForceFeedback);
    next += 1;
    let silent_after = next - 1;

    // A silent sender: after the timeout every command is the safe current with TIMEOUT set.
    let during = ecu.commands_for(Duration::from_millis(4 * TIMEOUT_NS / 1_000_000), 4000);
    let first_timeout = during.iter().position(|c| c.status.contains(LinkStatus::TIMEOUT)).unwrap();
    assert!(during[first_timeout..].iter().all(all_link_safe));
    assert!(during[..first_timeout].iter().all(|c| !c.status.contains(LinkStatus::LINK_FAULT)));
    // Recovery after 5 good frames.
    assert!(all_link_safe(&good_frames(&ecu, next..next + 4)));
    assert!(controlled(&good_frames(&ecu, next + 4..next + 5)));
    let frames_sent_good = next + 5;

    let status = ecu.terminate();
    assert!(status.success(), "{status:?}");

    let log_path = log;
    let log = telemetry::read_log(&log_path).unwrap();
    let counts = log.message_counts();
    for topic in
        ["/ecu/sensors", "/ecu/commands", "/ecu/desired_force", "/ecu/timing", "/ecu/events"]
    {
        assert!(counts.contains_key(topic), "{topic} missing: {counts:?}");
    }
    assert_eq!(log.channels["/ecu/events"].schema_name, "foxglove.Log");
    assert_eq!(log.channels["/ecu/timing"].schema_encoding, "jsonschema");
    // One command and one timing record per tick; one sensor and desired-force record per frame
    // the controller ran on (every good, non-duplicate frame here, as each was answered first).
    assert_eq!(counts["/ecu/commands"], counts["/ecu/timing"]);
    assert_eq!(counts["/ecu/sensors"], counts["/ecu/desired_force"]);
    // Sequence numbers 0..frames_sent_good were all sent except the three of the gap and the
    // corrupted one.
    let controlled_frames = frames_sent_good as usize - 4;
    assert_eq!(counts["/ecu/sensors"], controlled_frames, "{counts:?}");
    assert_eq!(log.summary_message_count as usize, counts.values().sum::<usize>());

    let events: Vec<String> = log
        .topic("/ecu/events")
        .iter()
        .map(|m| m.value["message"].as_str().unwrap().to_owned())
        .collect();
    for needle in [
        "bad frame discarded: frame too short",
        "bad frame discarded: bad CRC",
        "duplicate/out-of-order frame",
        "sequence gap: 3 frame(s) lost",
        "non-finite sensor value in displacement[2]",
        "timeout: no good frame",
        "link recovered after 5 good frames",
        "mrtrain-ecu stopped",
    ] {
        assert!(events.iter().any(|e| e.contains(needle)), "no event {needle:?} in {events:#?}");
    }

    // "Within one tick after the timeout", from the ECU's own clock: the tick that raised the
    // timeout is the first whose distance from the last good frame exceeds the timeout, so it is
    // at most the timeout + (its distance from the previous tick) after that frame.
    let sensors = log.topic("/ecu/sensors");
    let last_good = sensors.iter().rfind(|m| m.value["sequence"] == silent_after).unwrap().log_time;
    let commands = log.topic("/ecu/commands");
    let k = commands
        .iter()
        .position(|m| {
            m.log_time > last_good
                && m.value["status"].as_u64().unwrap() & u64::from(LinkStatus::TIMEOUT.0) != 0
        })
        .unwrap();
    let (t_fault, t_before) = (commands[k].log_time, commands[k - 1].log_time);
    assert!(t_fault - last_good > TIMEOUT_NS);
    assert!(t_before - last_good <= TIMEOUT_NS);
    assert!(t_fault - last_good <= TIMEOUT_NS + (t_fault - t_before));
    std::fs::remove_file(&log_path).unwrap();
}

#[test]
fn lock_step_currents_equal_the_in_process_controller() {
    let log = temp_path("lockstep.mcap");
    let toml = format!(
        "[timing]\nlock_step = true\nwatchdog_s = 5.0\n[link]\ntimeout_s = 1.0\n[log]\npath = {:?}\n",
        log.display().to_string()
    );
    // No `--peer`: the ECU answers whoever sent the frame, here the HIL client.
    let ecu = start_ecu_answering_sender("lockstep", &toml);
    let mut client =
        HilClient::connect("127.0.0.1:0".parse().unwrap(), ecu.ecu, Duration::from_secs(2))
            .unwrap();
    let mut reference = Controller::<f64, 4>::new(ControllerConfig::default()).unwrap();
    let n = 2000;
    for s in 0..n {
        let frame = SensorFrame {
            sequence: s,
            timestamp_ns: u64::from(s) * 1_000_000,
            dampers: signals(u64::from(s)),
        };
        let answer = client.exchange(&frame).unwrap();
        let expected = reference.tick(&Frame { dt: 1e-3, dampers: signals(u64::from(s)) });
        for (got, want) in answer.dampers.iter().zip(&expected) {
            assert_eq!(got.current.to_bits(), want.current.to_bits(), "frame {s}");
        }
    }
    assert!(ecu.terminate().success());
    let contents = telemetry::read_log(&log).unwrap();
    assert_eq!(contents.message_counts()["/ecu/sensors"], n as usize);
    // Lock-step has no wall-clock deadline: lateness is 0 by definition.
    assert!(contents.topic("/ecu/timing").iter().all(|m| m.value["lateness_ns"] == 0));
    std::fs::remove_file(&log).unwrap();
}

#[test]
fn stdio_pipe_in_lock_step_ends_cleanly_at_end_of_input() {
    // A generous timeout: a stalled writer must not fault the link in this test.
    let config = temp_path("stdio.toml");
    std::fs::write(&config, "[link]\ntimeout_s = 2.0\n[timing]\nwatchdog_s = 5.0\n").unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_mrtrain-ecu"))
        .args(["--stdio", "--lock-step", "--config"])
        .arg(&config)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let mut input = Vec::new();
    input.extend_from_slice(b"\x00junk before the first frame");
    for s in 0..200 {
        input.extend_from_slice(&sensor_bytes(s));
    }
    let mut stdin = child.stdin.take().unwrap();
    let writer = std::thread::spawn(move || {
        // Paced in small bursts so that lock-step sees the frames one by one.
        for chunk in input.chunks(SENSOR_FRAME_LEN) {
            stdin.write_all(chunk).unwrap();
            std::thread::sleep(Duration::from_micros(200));
        }
    });
    let mut out = Vec::new();
    child.stdout.take().unwrap().read_to_end(&mut out).unwrap();
    writer.join().unwrap();
    assert!(child.wait().unwrap().success());
    std::fs::remove_file(&config).unwrap();
    let commands: Vec<CommandFrame> = out
        .chunks(COMMAND_FRAME_LEN)
        .map(|c| CommandFrame::decode(c, &Authenticator::none()).unwrap())
        .collect();
    let mut reference = Controller::<f64, 4>::new(ControllerConfig::default()).unwrap();
    let answers: Vec<&CommandFrame> =
        commands.iter().filter(|c| !c.status.contains(LinkStatus::NO_NEW_FRAME)).collect();
    assert_eq!(answers.len(), 200);
    for (s, answer) in answers.iter().enumerate() {
        assert_eq!(answer.echo_sequence, s as u32);
        let expected = reference.tick(&Frame { dt: 1e-3, dampers: signals(s as u64) });
        for (got, want) in answer.dampers.iter().zip(&expected) {
            assert_eq!(got.current.to_bits(), want.current.to_bits(), "frame {s}");
        }
    }
}

fn config_error(toml: &str) -> (Option<i32>, String) {
    let path = temp_path(&format!("bad-{}.toml", toml.len()));
    std::fs::write(&path, toml).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_mrtrain-ecu"))
        .arg("--config")
        .arg(&path)
        .output()
        .unwrap();
    std::fs::remove_file(&path).unwrap();
    (out.status.code(), String::from_utf8_lossy(&out.stderr).into_owned())
}

#[test]
fn invalid_configuration_exits_2_with_one_line_naming_the_field() {
    for (toml, needle) in [
        ("[timing]\nperiod_s = -1.0\n", "timing.period_s"),
        ("[link]\ntimeout_s = 0.0\n", "link.timeout_s"),
        ("[link]\nrecovery_frames = 0\n", "link.recovery_frames"),
        ("[timing]\nperiod_s = 0.001\nspeed = 3\n", "unknown field `speed`"),
        ("[link]\nbind = \"not an address\"\n", "line 2"),
        ("[controller.fail_safe]\nrecovery_ticks = 0\n", "fail_safe.recovery_ticks"),
        // Issue 12: sizes that would abort the process (a 1e11-slot queue) are refused.
        ("[log]\nqueue = 100000000000\n", "log.queue"),
        ("[link]\nwindow = 0\n", "link.window"),
        ("[link]\nrecovery_frames = 4000000000\n", "link.recovery_frames"),
        ("[link]\nkey = \"0011\"\n", "link.key"),
        ("[link]\nkey = \"xyz\"\n", "link.key"),
    ] {
        let (code, stderr) = config_error(toml);
        assert_eq!(code, Some(2), "{toml}: {stderr}");
        assert_eq!(stderr.lines().count(), 1, "{stderr}");
        assert!(stderr.contains(needle), "{toml}: {stderr}");
    }
}

fn start_up_error(args: &[&str]) -> (Option<i32>, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_mrtrain-ecu")).args(args).output().unwrap();
    (out.status.code(), String::from_utf8_lossy(&out.stderr).into_owned())
}

/// Issue 12: `--peer 127.0.0.1:0` was accepted (and commands went nowhere).
#[test]
fn unusable_peer_and_bind_addresses_are_rejected_at_start_up_with_one_error_line() {
    for (args, needle) in [
        (&["--peer", "127.0.0.1:0"][..], "link.peer"),
        (&["--peer", "0.0.0.0:9001"][..], "link.peer"),
        (&["--peer", "255.255.255.255:9001"][..], "link.peer"),
        (&["--peer", "[::1]:9001"][..], "address family"),
        (&["--peer", "localhost"][..], "--peer"),
        (&["--bind", "not-an-address"][..], "--bind"),
        (&["--duration", "abc"][..], "--duration"),
        (&["--no-such-flag"][..], "--no-such-flag"),
    ] {
        let (code, stderr) = start_up_error(args);
        assert_eq!(code, Some(2), "{args:?}: {stderr}");
        assert_eq!(stderr.lines().count(), 1, "{args:?}: {stderr}");
        assert!(stderr.contains("error:"), "{args:?}: {stderr}");
        assert!(stderr.contains(needle), "{args:?}: {stderr}");
    }
}

/// Sends each of `frames` to the ECU from `from` and listens on the ECU's command socket(s)
/// `listen` for about one period after each, like a sender at ~1 kHz; every command each
/// socket received, decoded under `auth` (others counted as undecodable are dropped).
fn stream(
    ecu: &EcuProcess,
    from: &UdpSocket,
    frames: impl IntoIterator<Item = Vec<u8>>,
    listen: &[&UdpSocket],
    auth: &Authenticator,
    mut between: impl FnMut(),
) -> Vec<Vec<CommandFrame>> {
    let mut got = vec![Vec::new(); listen.len()];
    let mut buf = [0u8; 512];
    for socket in listen {
        socket.set_nonblocking(true).unwrap();
    }
    for frame in frames {
        from.send_to(&frame, ecu.ecu).unwrap();
        between();
        let until = Instant::now() + Duration::from_millis(1);
        while Instant::now() < until {
            for (socket, got) in listen.iter().zip(&mut got) {
                while let Ok(n) = socket.recv(&mut buf) {
                    if let Ok(c) = CommandFrame::decode(&buf[..n], auth) {
                        got.push(c);
                    }
                }
            }
            std::thread::sleep(Duration::from_micros(100));
        }
    }
    for socket in listen {
        socket.set_nonblocking(false).unwrap();
    }
    got
}

/// Commands answering a frame of `session` with every damper under control.
fn controlled_in(commands: &[CommandFrame], session: u32) -> usize {
    commands.iter().filter(|c| c.echo_session == session && controlled(c)).count()
}

fn frames_of(session: u32, range: std::ops::Range<u32>, auth: &Authenticator) -> Vec<Vec<u8>> {
    range.map(|s| common::sensor_bytes_with(session, s, auth)).collect()
}

/// Issue 12, attack 1 against the real binary: the sender restarts at sequence 0 (new session)
/// without a pause. Before the fix no command was controlled again (0 of 1010); now the new
/// session is accepted once the old one has been silent for `link.timeout_s` (20 ms here) and
/// controlled after `recovery_frames` (5) frames.
#[test]
fn hostile_link_a_restarted_sender_regains_control() {
    let ecu = start_ecu("restart", "[link]\ntimeout_s = 0.02\nrecovery_frames = 5\n", &[]);
    let none = Authenticator::none();
    let before =
        stream(&ecu, &ecu.peer, frames_of(SESSION, 5000..5300, &none), &[&ecu.peer], &none, || {});
    assert!(
        controlled_in(&before[0], SESSION) > 200,
        "warm-up: {}",
        controlled_in(&before[0], SESSION)
    );
    let restarted = 0xB007_0002;
    let after =
        stream(&ecu, &ecu.peer, frames_of(restarted, 0..500, &none), &[&ecu.peer], &none, || {});
    let commands = &after[0];
    let n = controlled_in(commands, restarted);
    eprintln!("restart: {n} of {} commands controlled in the new session", commands.len());
    // ~500 ticks: the first ~20 (timeout) + 5 (recovery) are safe; allow for a slow host.
    assert!(n >= 350, "only {n} controlled");
    let first = commands.iter().position(|c| c.echo_session == restarted && controlled(c)).unwrap();
    assert!(commands[first..].iter().all(|c| c.echo_session == restarted), "no relapse");
    assert!(ecu.terminate().success());
}

/// Issue 12, attack 2: one frame with a valid CRC numbered last + 2³¹ − 1. Before the fix,
/// 0 of 1124 later commands were controlled; now it is discarded.
#[test]
fn hostile_link_a_forged_far_ahead_frame_does_not_lock_the_link() {
    let ecu = start_ecu("farahead", "[link]\ntimeout_s = 0.02\nrecovery_frames = 5\n", &[]);
    let none = Authenticator::none();
    stream(&ecu, &ecu.peer, frames_of(SESSION, 0..200, &none), &[&ecu.peer], &none, || {});
    let attacker = UdpSocket::bind("127.0.0.1:0").unwrap();
    attacker.send_to(&sensor_bytes(199u32.wrapping_add(u32::MAX / 2)), ecu.ecu).unwrap();
    let after =
        stream(&ecu, &ecu.peer, frames_of(SESSION, 200..1200, &none), &[&ecu.peer], &none, || {});
    let n = controlled_in(&after[0], SESSION);
    eprintln!("far ahead: {n} of {} commands controlled", after[0].len());
    assert!(n >= 900, "only {n} controlled");
    assert!(after[0].iter().any(|c| c.status.contains(LinkStatus::REJECTED)));
    assert!(ecu.terminate().success());
}

/// Issue 12, attack 3a: without `link.peer`, one 1-byte datagram redirected the command stream
/// to its sender (500 commands to the attacker, none to the real peer). Now commands follow only
/// accepted frames, even with a byte from the attacker every millisecond.
#[test]
fn hostile_link_a_one_byte_datagram_cannot_hijack_the_command_stream() {
    let ecu =
        start_ecu_answering_sender("hijack", "[link]\ntimeout_s = 0.02\nrecovery_frames = 5\n");
    let none = Authenticator::none();
    let attacker = UdpSocket::bind("127.0.0.1:0").unwrap();
    let got = stream(
        &ecu,
        &ecu.peer,
        frames_of(SESSION, 0..1000, &none),
        &[&ecu.peer, &attacker],
        &none,
        || {
            attacker.send_to(b"\x00", ecu.ecu).unwrap();
        },
    );
    let (real, stolen) = (&got[0], &got[1]);
    let n = controlled_in(real, SESSION);
    eprintln!(
        "hijack: {n} of {} commands at the real peer controlled, {} at the attacker",
        real.len(),
        stolen.len()
    );
    assert!(stolen.is_empty(), "{} commands went to the attacker", stolen.len());
    assert!(n >= 900, "only {n} controlled");
    assert!(ecu.terminate().success());
}

/// Issue 12, attack 3b: with `link.peer` set, one garbage byte per millisecond kept the link in
/// safe mode indefinitely. Now invalid datagrams never fault a link that good frames keep alive,
/// and with a key a flood of unkeyed valid-CRC frames (in and out of the window) is not acted on.
#[test]
fn hostile_link_a_garbage_and_forgery_flood_keeps_control_with_a_peer_and_a_key() {
    let toml =
        format!("[link]\ntimeout_s = 0.02\nrecovery_frames = 5\nkey = \"{}\"\n", common::KEY_HEX);
    let ecu = start_ecu("flood", &toml, &[]);
    let key = common::keyed();
    let attacker = UdpSocket::bind("127.0.0.1:0").unwrap();
    let mut k = 0u32;
    let got =
        stream(&ecu, &ecu.peer, frames_of(SESSION, 0..1000, &key), &[&ecu.peer], &key, || {
            k += 1;
            // Garbage, a truncated keyed frame, and unkeyed forgeries one and 2³¹ − 1 ahead.
            attacker.send_to(b"\x00", ecu.ecu).unwrap();
            attacker.send_to(&common::sensor_bytes_with(SESSION, k, &key)[..100], ecu.ecu).unwrap();
            attacker.send_to(&sensor_bytes(k + 1), ecu.ecu).unwrap();
            attacker.send_to(&sensor_bytes(k.wrapping_add(u32::MAX / 2)), ecu.ecu).unwrap();
        });
    let n = controlled_in(&got[0], SESSION);
    eprintln!("flood: {n} of {} commands controlled", got[0].len());
    assert!(n >= 900, "only {n} controlled");
    assert!(got[0].iter().all(|c| c.echo_session == SESSION || c.echo_sequence == 0));
    assert!(got[0].iter().any(|c| c.status.contains(LinkStatus::BAD_FRAME)));
    assert!(ecu.terminate().success());
}
