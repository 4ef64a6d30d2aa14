//! Shared test helpers: synthetic sensor signals and a driver for the `mrtrain-ecu` process.
#![allow(dead_code)] // each test binary uses a different subset

use std::io::Read;
use std::net::{SocketAddr, UdpSocket};
use std::path::PathBuf;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use controller::DamperSignals;
use ecu::auth::Authenticator;
use ecu::protocol::{COMMAND_FRAME_LEN, CommandFrame, SENSOR_FRAME_LEN, SensorFrame};

/// The 1 kHz period, ns.
pub const PERIOD_NS: u64 = 1_000_000;

/// Plausible signals of sample `k` at 1 kHz: a 1.5 Hz relative motion of 5 mm with a force in
/// quadrature plus stiffness, per damper a different phase; all within the controller's limits.
pub fn signals(k: u64) -> [DamperSignals<f64>; 4] {
    let t = k as f64 * 1e-3;
    let w = 2.0 * std::f64::consts::PI * 1.5;
    core::array::from_fn(|d| {
        let p = d as f64 * 0.7;
        DamperSignals {
            displacement: Some(0.005 * (w * t + p).sin()),
            force: Some(2000.0 * (w * t + p).cos() + 300.0 * (w * t + p).sin()),
            body_velocity: Some(0.02 * (w * t + p + 0.4).cos()),
            body_acceleration: Some(-0.02 * w * (w * t + p + 0.4).sin()),
            bogie_velocity: Some(0.03 * (w * t + p - 0.2).cos()),
            bogie_acceleration: Some(-0.03 * w * (w * t + p - 0.2).sin()),
        }
    })
}

/// The test sender's session.
pub const SESSION: u32 = 0x7E57_0001;

/// A 32-byte test key as hex.
pub const KEY_HEX: &str = "6d72747261696e2d6563752d746573742d6b65792d3332206279746573212121";

/// The authenticator for [`KEY_HEX`].
pub fn keyed() -> Authenticator {
    Authenticator::from_hex(KEY_HEX).unwrap()
}

/// Encodes the sensor frame of sample `sequence` (session [`SESSION`], no key).
pub fn sensor_bytes(sequence: u32) -> Vec<u8> {
    sensor_bytes_with(SESSION, sequence, &Authenticator::none())
}

/// Encodes the sensor frame of sample `sequence` in `session`, tagged by `auth`.
pub fn sensor_bytes_with(session: u32, sequence: u32, auth: &Authenticator) -> Vec<u8> {
    let frame = SensorFrame {
        sequence,
        timestamp_ns: u64::from(sequence) * PERIOD_NS,
        dampers: signals(u64::from(sequence)),
    };
    let mut buf = [0u8; SENSOR_FRAME_LEN];
    frame.encode(session, auth, &mut buf).unwrap().to_vec()
}

/// A unique temporary path.
pub fn temp_path(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("mrtrain-ecu-test-{}-{name}", std::process::id()))
}

/// A running `mrtrain-ecu` and the test's UDP peer.
pub struct EcuProcess {
    pub child: Child,
    pub peer: UdpSocket,
    pub ecu: SocketAddr,
    /// The process's stderr lines after the "listening" one.
    pub stderr: std::sync::mpsc::Receiver<String>,
    config: PathBuf,
}

/// Writes `toml` to a file and starts the binary on 127.0.0.1 with an ephemeral port, commands
/// to the test's own socket; waits (≤ 10 s) for its "listening" line to learn the port.
pub fn start_ecu(name: &str, toml: &str, extra: &[&str]) -> EcuProcess {
    spawn(name, toml, extra, true, None)
}

/// As [`start_ecu`] but without `--peer`: the ECU answers the sender of each frame.
pub fn start_ecu_answering_sender(name: &str, toml: &str) -> EcuProcess {
    spawn(name, toml, &[], false, None)
}

/// As [`start_ecu`], run by `sh -c "SCRIPT; exec ECU ARGS"` (e.g. to set a resource limit).
pub fn start_ecu_under(script: &str, name: &str, toml: &str, extra: &[&str]) -> EcuProcess {
    spawn(name, toml, extra, true, Some(script))
}

fn spawn(
    name: &str,
    toml: &str,
    extra: &[&str],
    fixed_peer: bool,
    script: Option<&str>,
) -> EcuProcess {
    let peer = UdpSocket::bind("127.0.0.1:0").unwrap();
    peer.set_read_timeout(Some(Duration::from_millis(200))).unwrap();
    let config = temp_path(&format!("{name}.toml"));
    std::fs::write(&config, toml).unwrap();
    let peer_addr = peer.local_addr().unwrap().to_string();
    let peer_args: &[&str] = if fixed_peer { &["--peer", &peer_addr] } else { &[] };
    let binary = env!("CARGO_BIN_EXE_mrtrain-ecu");
    let mut command = match script {
        None => Command::new(binary),
        Some(script) => {
            let mut sh = Command::new("sh");
            sh.args(["-c", &format!("{script}; exec \"$0\" \"$@\""), binary]);
            sh
        }
    };
    let mut child = command
        .arg("--config")
        .arg(&config)
        .args(["--bind", "127.0.0.1:0"])
        .args(peer_args)
        .args(extra)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stderr = child.stderr.take().unwrap();
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let mut text = Vec::new();
        let mut byte = [0u8; 1];
        while stderr.read(&mut byte).map(|n| n == 1).unwrap_or(false) {
            text.push(byte[0]);
            if byte[0] == b'\n' {
                let line = String::from_utf8_lossy(&text).into_owned();
                text.clear();
                // Keep draining after the test stops listening: a closed pipe would make the
                // ECU's later stderr lines fail.
                let _ = tx.send(line);
            }
        }
    });
    let deadline = Instant::now() + Duration::from_secs(10);
    let mut said = Vec::new();
    let ecu = loop {
        let line = rx
            .recv_timeout(deadline.saturating_duration_since(Instant::now()))
            .unwrap_or_else(|e| panic!("ecu did not start ({e}); it said {said:?}"));
        if let Some(addr) = line.trim().strip_prefix("mrtrain-ecu: listening on udp://") {
            break addr.parse().unwrap();
        }
        said.push(line);
    };
    EcuProcess { child, peer, ecu, stderr: rx, config }
}

impl EcuProcess {
    /// Sends raw bytes to the ECU.
    pub fn send(&self, bytes: &[u8]) {
        self.peer.send_to(bytes, self.ecu).unwrap();
    }

    /// Receives command frames for `duration`, at most `max` (bounded).
    pub fn commands_for(&self, duration: Duration, max: usize) -> Vec<CommandFrame> {
        self.commands_for_with(duration, max, &Authenticator::none())
    }

    /// As [`Self::commands_for`], decoding under `auth`.
    pub fn commands_for_with(
        &self,
        duration: Duration,
        max: usize,
        auth: &Authenticator,
    ) -> Vec<CommandFrame> {
        let end = Instant::now() + duration;
        let mut out = Vec::new();
        let mut buf = [0u8; 512];
        while Instant::now() < end && out.len() < max {
            if let Ok(n) = self.peer.recv(&mut buf)
                && let Ok(c) = CommandFrame::decode(&buf[..n], auth)
            {
                out.push(c);
            }
        }
        out
    }

    /// Receives until a command answers sensor frame `sequence` of [`SESSION`] (≤ 2 s); every
    /// command seen.
    pub fn until_echo(&self, sequence: u32) -> Vec<CommandFrame> {
        self.until_answer(SESSION, sequence, &Authenticator::none())
            .unwrap_or_else(|| panic!("no command answered frame {sequence}"))
    }

    /// Receives until a command (decoded under `auth`) answers frame `sequence` of `session`
    /// (≤ 2 s); every command seen, or `None` on the time limit.
    pub fn until_answer(
        &self,
        session: u32,
        sequence: u32,
        auth: &Authenticator,
    ) -> Option<Vec<CommandFrame>> {
        let end = Instant::now() + Duration::from_secs(2);
        let mut out = Vec::new();
        let mut buf = [0u8; 512];
        while Instant::now() < end {
            if let Ok(n) = self.peer.recv(&mut buf)
                && n == COMMAND_FRAME_LEN
                && let Ok(c) = CommandFrame::decode(&buf[..n], auth)
            {
                out.push(c);
                if c.answers(session, sequence) {
                    return Some(out);
                }
            }
        }
        None
    }

    /// Sends SIGTERM and waits (≤ 10 s) for the exit status.
    pub fn terminate(self) -> std::process::ExitStatus {
        self.signal("TERM")
    }

    /// Sends SIGKILL and waits (≤ 10 s) for the exit status.
    pub fn kill(self) -> std::process::ExitStatus {
        self.signal("KILL")
    }

    fn signal(mut self, signal: &str) -> std::process::ExitStatus {
        let pid = self.child.id().to_string();
        Command::new("kill").args([&format!("-{signal}"), &pid]).status().unwrap();
        let end = Instant::now() + Duration::from_secs(10);
        loop {
            if let Some(status) = self.child.try_wait().unwrap() {
                return status;
            }
            assert!(Instant::now() < end, "ecu did not stop on SIG{signal}");
            std::thread::sleep(Duration::from_millis(10));
        }
    }
}

impl Drop for EcuProcess {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
        let _ = std::fs::remove_file(&self.config);
    }
}
