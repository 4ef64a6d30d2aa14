//! Telemetry apart from the hot path: the loop hands `Copy` records to a bounded queue
//! (`try_send`, never blocking, never allocating); a logging thread turns them into MCAP messages
//! through [`telemetry`].
//!
//! Durability: the thread closes the current chunk and writes it to the file every
//! `log.flush_interval_s` (default 100 ms) and whenever it reaches `log.chunk_size` bytes, so a
//! SIGKILL or power loss loses at most the last flush interval of records (plus records still in
//! the queue, normally none: the thread keeps up). The cut file lacks its summary section;
//! `mrtrain-ecu recover CUT OUT` ([`telemetry::recover`]) turns it into a finished file. A failed
//! write (full disk, I/O error) is reported on stderr at once, with the file and the cause; the
//! thread then stops logging (records are dropped and counted) while control goes on, and the
//! process exits with status 1 at the end.
//!
//! Channels (JSON schema, JSON messages; times in ns since the ECU started):
//!
//! | topic | one message per | content |
//! |---|---|---|
//! | `/ecu/sensors` | sensor frame the controller ran on | sequence, sender timestamp, per damper `x, f, ẋ_s, ẍ_s, ẋ_u` (null = absent) |
//! | `/ecu/commands` | command sent | sequence, echo, status bits, per damper current, mode, fault bits |
//! | `/ecu/desired_force` | controller tick | per damper desired, achieved force (N), clipped |
//! | `/ecu/timing` | tick | compute time and lateness (ns), overrun flag |
//! | `/ecu/events` | event | `foxglove.Log`: link faults, recoveries, bad frames, mode changes … |

use std::io::Write as _;
use std::path::Path;
use std::sync::mpsc::{Receiver, RecvTimeoutError, SyncSender, TrySendError};
use std::sync::{Arc, atomic::AtomicU64, atomic::Ordering};
use std::time::{Duration, Instant};

use serde::Serialize;
use serde_json::json;
use telemetry::{ChannelId, LogLevel, McapLogger, TelemetryError};

use crate::config::LogConfig;
use crate::engine::{Event, FaultCause};
use crate::protocol::{CommandFrame, DAMPERS, SensorFrame};

/// Per-tick timing.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize)]
pub struct Timing {
    /// Tick index.
    pub tick: u64,
    /// Time from tick start to command sent (receive, decode, control, encode, send), ns.
    pub compute_ns: u64,
    /// Tick start minus its deadline, ns (0 in lock-step: the frame's arrival is the deadline).
    pub lateness_ns: u64,
    /// Datagrams discarded since the previous tick (bad, duplicate, outside the window).
    pub discarded: u32,
}

/// A record for the logging thread (a plain value: boxing the large variant would allocate in
/// the tick).
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Record {
    /// The tick's frame (if the controller ran), command, achieved forces and timing.
    Tick {
        /// Time of the tick, ns since start.
        time_ns: u64,
        /// The frame the controller ran on.
        frame: Option<SensorFrame>,
        /// The command sent.
        command: CommandFrame,
        /// Achieved force per damper, N.
        achieved_force: [f64; DAMPERS],
        /// Timing of the tick.
        timing: Timing,
    },
    /// An engine event at `time_ns`.
    Event {
        /// Time, ns since start.
        time_ns: u64,
        /// The event.
        event: Event,
    },
    /// The loop overran its period.
    Overrun {
        /// Time, ns since start.
        time_ns: u64,
        /// The tick's compute time, ns.
        compute_ns: u64,
    },
    /// The software watchdog saw no tick for `stalled_ns`.
    WatchdogStall {
        /// Time, ns since start.
        time_ns: u64,
        /// Time since the last tick, ns.
        stalled_ns: u64,
    },
    /// A socket/pipe error (the first of a run of identical ones).
    IoError {
        /// Time, ns since start.
        time_ns: u64,
        /// `"receive"` or `"send"`.
        op: &'static str,
        /// The error's kind.
        kind: std::io::ErrorKind,
    },
    /// Start or stop of the loop, with a fixed text.
    Lifecycle {
        /// Time, ns since start.
        time_ns: u64,
        /// What happened.
        message: &'static str,
    },
}

/// The loop's end of the queue: never blocks; counts records dropped on a full queue.
#[derive(Clone, Debug)]
pub struct LogSink {
    sender: Option<SyncSender<Record>>,
    dropped: Arc<AtomicU64>,
}

impl LogSink {
    /// A sink that discards everything (no log configured).
    pub fn disabled() -> Self {
        Self { sender: None, dropped: Arc::new(AtomicU64::new(0)) }
    }

    /// Queues `record`; a full queue drops it and counts it.
    pub fn push(&self, record: Record) {
        if let Some(sender) = &self.sender {
            match sender.try_send(record) {
                Ok(()) => {}
                Err(TrySendError::Full(_)) | Err(TrySendError::Disconnected(_)) => {
                    self.dropped.fetch_add(1, Ordering::Relaxed);
                }
            }
        }
    }

    /// Records dropped so far.
    pub fn dropped(&self) -> u64 {
        self.dropped.load(Ordering::Relaxed)
    }
}

/// The logging thread's handle.
#[derive(Debug)]
pub struct Logger {
    thread: std::thread::JoinHandle<Result<u64, TelemetryError>>,
}

impl Logger {
    /// Creates the MCAP file, registers the channels and starts the thread with the queue, flush
    /// interval and chunk size of `config`; returns the sink for the loop. The thread ends when
    /// every sink is dropped.
    pub fn start(path: &Path, config: &LogConfig) -> Result<(Self, LogSink), TelemetryError> {
        let mut writer = Writer::new(path, config.chunk_size)?;
        writer.flush_interval = Duration::from_secs_f64(config.flush_interval_s);
        // The header and the channels on disk at once: even a log killed right away recovers.
        writer.mcap.flush()?;
        let (sender, receiver) = std::sync::mpsc::sync_channel(config.queue);
        let dropped = Arc::new(AtomicU64::new(0));
        let sink = LogSink { sender: Some(sender), dropped: dropped.clone() };
        let thread = std::thread::Builder::new()
            .name("ecu-log".into())
            .spawn(move || writer.run(receiver, dropped))
            .map_err(|source| TelemetryError::Io { path: path.to_path_buf(), source })?;
        Ok((Self { thread }, sink))
    }

    /// Waits for the thread to drain the queue and finish the file (drop every sink first);
    /// returns the number of messages written.
    pub fn finish(self) -> Result<u64, TelemetryError> {
        self.thread.join().unwrap_or_else(|_| {
            Err(TelemetryError::Io {
                path: "ecu log".into(),
                source: std::io::Error::other("logging thread panicked"),
            })
        })
    }
}

/// Event channel topic.
pub const EVENTS: &str = "/ecu/events";
/// Sensor channel topic.
pub const SENSORS: &str = "/ecu/sensors";
/// Command channel topic.
pub const COMMANDS: &str = "/ecu/commands";
/// Desired-force channel topic.
pub const DESIRED_FORCE: &str = "/ecu/desired_force";
/// Timing channel topic.
pub const TIMING: &str = "/ecu/timing";

struct Writer {
    mcap: McapLogger,
    flush_interval: Duration,
    sensors: ChannelId,
    commands: ChannelId,
    desired: ChannelId,
    timing: ChannelId,
    events: ChannelId,
    text: String,
}

#[derive(Serialize)]
struct SensorDamper {
    displacement: Option<f64>,
    force: Option<f64>,
    body_velocity: Option<f64>,
    body_acceleration: Option<f64>,
    bogie_velocity: Option<f64>,
    bogie_acceleration: Option<f64>,
}

#[derive(Serialize)]
struct SensorMessage {
    sequence: u32,
    timestamp_ns: u64,
    dampers: [SensorDamper; DAMPERS],
}

#[derive(Serialize)]
struct CommandDamper {
    current: f64,
    mode: u8,
    faults: u16,
}

#[derive(Serialize)]
struct CommandMessage {
    session: u32,
    sequence: u32,
    echo_session: u32,
    echo_sequence: u32,
    status: u32,
    dampers: [CommandDamper; DAMPERS],
}

#[derive(Serialize)]
struct DesiredDamper {
    desired_force: Option<f64>,
    achieved_force: Option<f64>,
    clipped: bool,
}

#[derive(Serialize)]
struct DesiredMessage {
    dampers: [DesiredDamper; DAMPERS],
}

fn finite(value: f64) -> Option<f64> {
    value.is_finite().then_some(value)
}

fn damper_array_schema(
    title: &str,
    item: serde_json::Value,
    extra: serde_json::Value,
) -> serde_json::Value {
    let mut properties = extra.as_object().cloned().unwrap_or_default();
    properties.insert(
        "dampers".into(),
        json!({
            "type": "array", "minItems": DAMPERS, "maxItems": DAMPERS,
            "description": "dampers ll, lr, tl, tr",
            "items": item,
        }),
    );
    json!({ "title": title, "type": "object", "properties": properties })
}

impl Writer {
    fn new(path: &Path, chunk_size: u64) -> Result<Self, TelemetryError> {
        let mut mcap = McapLogger::create_with_chunk_size(path, chunk_size)?;
        let number = |d: &str| json!({ "type": ["number", "null"], "description": d });
        let sensors = mcap.add_channel(
            SENSORS,
            "mrtrain.ecu.Sensors",
            &damper_array_schema(
                "mrtrain.ecu.Sensors",
                json!({ "type": "object", "properties": {
                    "displacement": number("LVDT displacement x, m"),
                    "force": number("strain-gauge force f, N"),
                    "body_velocity": number("car-body lateral velocity at the damper, m/s"),
                    "body_acceleration": number("car-body lateral acceleration at the damper, m/s^2"),
                    "bogie_velocity": number("bogie lateral velocity at the damper, m/s"),
                    "bogie_acceleration": number("bogie lateral acceleration at the damper, m/s^2"),
                }}),
                json!({
                    "sequence": { "type": "integer" },
                    "timestamp_ns": { "type": "integer", "description": "sender timestamp, ns" },
                }),
            ),
        )?;
        let commands = mcap.add_channel(
            COMMANDS,
            "mrtrain.ecu.Commands",
            &damper_array_schema(
                "mrtrain.ecu.Commands",
                json!({ "type": "object", "properties": {
                    "current": { "type": "number", "description": "coil current, A" },
                    "mode": { "type": "integer", "description": "0 force feedback, 1 observer, 2 observer takeover, 3 safe current, 4 link safe" },
                    "faults": { "type": "integer", "description": "bit s: signal s flagged (x, f, body v, body a, bogie v, bogie a), bit 6: dt" },
                }}),
                json!({
                    "session": { "type": "integer", "description": "the ECU's session" },
                    "sequence": { "type": "integer" },
                    "echo_session": { "type": "integer" },
                    "echo_sequence": { "type": "integer" },
                    "status": { "type": "integer", "description": "link status bits: 1 timeout, 2 gap, 4 bad frame, 8 duplicate, 16 link fault, 32 overrun, 64 no new frame, 128 rejected (window/session)" },
                }),
            ),
        )?;
        let desired = mcap.add_channel(
            DESIRED_FORCE,
            "mrtrain.ecu.DesiredForce",
            &damper_array_schema(
                "mrtrain.ecu.DesiredForce",
                json!({ "type": "object", "properties": {
                    "desired_force": number("the law's desired force, N"),
                    "achieved_force": number("model force at the commanded current, N"),
                    "clipped": { "type": "boolean" },
                }}),
                json!({}),
            ),
        )?;
        let timing = mcap.add_channel(
            TIMING,
            "mrtrain.ecu.Timing",
            &json!({ "title": "mrtrain.ecu.Timing", "type": "object", "properties": {
                "tick": { "type": "integer" },
                "compute_ns": { "type": "integer", "description": "tick start to command sent, ns" },
                "lateness_ns": { "type": "integer", "description": "tick start minus deadline, ns" },
                "discarded": { "type": "integer", "description": "datagrams discarded since the previous tick" },
            }}),
        )?;
        let events = mcap.add_log_channel(EVENTS)?;
        Ok(Self {
            mcap,
            flush_interval: Duration::from_millis(100),
            sensors,
            commands,
            desired,
            timing,
            events,
            text: String::with_capacity(256),
        })
    }

    fn event(&mut self, time_ns: u64, level: LogLevel, line: u32) -> Result<(), TelemetryError> {
        self.mcap.log(self.events, time_ns, level, "mrtrain-ecu", &self.text, file!(), line)
    }

    fn write(&mut self, record: Record) -> Result<(), TelemetryError> {
        use std::fmt::Write;
        self.text.clear();
        match record {
            Record::Tick { time_ns, frame, command, achieved_force, timing } => {
                if let Some(frame) = frame {
                    let message = SensorMessage {
                        sequence: frame.sequence,
                        timestamp_ns: frame.timestamp_ns,
                        dampers: frame.dampers.map(|s| SensorDamper {
                            displacement: s.displacement.and_then(finite),
                            force: s.force.and_then(finite),
                            body_velocity: s.body_velocity.and_then(finite),
                            body_acceleration: s.body_acceleration.and_then(finite),
                            bogie_velocity: s.bogie_velocity.and_then(finite),
                            bogie_acceleration: s.bogie_acceleration.and_then(finite),
                        }),
                    };
                    self.mcap.write(self.sensors, time_ns, frame.timestamp_ns, &message)?;
                    let mut k = 0;
                    let message = DesiredMessage {
                        dampers: command.dampers.map(|d| {
                            let achieved = achieved_force[k];
                            k += 1;
                            DesiredDamper {
                                desired_force: finite(d.desired_force),
                                achieved_force: finite(achieved),
                                clipped: d.clipped,
                            }
                        }),
                    };
                    self.mcap.write(self.desired, time_ns, time_ns, &message)?;
                }
                let message = CommandMessage {
                    session: command.session,
                    sequence: command.sequence,
                    echo_session: command.echo_session,
                    echo_sequence: command.echo_sequence,
                    status: command.status.0,
                    dampers: command.dampers.map(|d| CommandDamper {
                        current: d.current,
                        mode: d.mode as u8,
                        faults: d.faults,
                    }),
                };
                self.mcap.write(self.commands, time_ns, command.timestamp_ns, &message)?;
                self.mcap.write(self.timing, time_ns, time_ns, &timing)?;
                Ok(())
            }
            Record::Event { time_ns, event } => {
                let level = match event {
                    Event::BadFrame(e) => {
                        let _ = write!(self.text, "bad frame discarded: {e}");
                        LogLevel::Warning
                    }
                    Event::FarAhead { sequence, last } => {
                        let _ = write!(
                            self.text,
                            "frame {sequence} discarded: beyond the sequence window after {last}"
                        );
                        LogLevel::Warning
                    }
                    Event::ForeignSession { session, current } => {
                        let _ = write!(
                            self.text,
                            "frame of session {session:#010x} discarded: the link is live in session {current:#010x}"
                        );
                        LogLevel::Warning
                    }
                    Event::RetiredSession { session, current } => {
                        let _ = write!(
                            self.text,
                            "frame of session {session:#010x} discarded after a silence: an earlier session of the link (a replay); the link's session is {current:#010x}"
                        );
                        LogLevel::Warning
                    }
                    Event::Resynchronised { from, to } => {
                        let _ = write!(
                            self.text,
                            "resynchronised after the timeout: session {:#010x} frame {} (was session {:#010x} frame {})",
                            to.0, to.1, from.0, from.1
                        );
                        LogLevel::Warning
                    }
                    Event::Duplicate { sequence, last } => {
                        let _ = write!(
                            self.text,
                            "duplicate/out-of-order frame {sequence} after {last} discarded"
                        );
                        LogLevel::Warning
                    }
                    Event::SequenceGap { sequence, lost } => {
                        let _ = write!(
                            self.text,
                            "sequence gap: {lost} frame(s) lost before {sequence}"
                        );
                        LogLevel::Error
                    }
                    Event::Timeout { silent_ns } => {
                        let _ = write!(
                            self.text,
                            "timeout: no good frame for {:.3} ms",
                            silent_ns as f64 * 1e-6
                        );
                        LogLevel::Error
                    }
                    Event::LinkFault(cause) => {
                        let cause = match cause {
                            FaultCause::Timeout => "timeout",
                            FaultCause::SequenceGap => "sequence gap",
                        };
                        let _ = write!(
                            self.text,
                            "link fault ({cause}): all dampers to the safe current"
                        );
                        LogLevel::Error
                    }
                    Event::LinkRecovered { frames } => {
                        let _ = write!(self.text, "link recovered after {frames} good frames");
                        LogLevel::Info
                    }
                    Event::LinkUp { session, sequence } => {
                        let _ = write!(
                            self.text,
                            "link up: first frame {sequence} of session {session:#010x}"
                        );
                        LogLevel::Info
                    }
                    Event::NonFinite(field) => {
                        let _ = write!(self.text, "non-finite sensor value in {field}");
                        LogLevel::Error
                    }
                    Event::ModeChange { damper, from, to, faults } => {
                        let name = ["ll", "lr", "tl", "tr"]
                            .get(usize::from(damper))
                            .copied()
                            .unwrap_or("?");
                        let _ = write!(
                            self.text,
                            "damper {name}: {from:?} -> {to:?} (fault bits {faults:#04x})"
                        );
                        if matches!(
                            to,
                            crate::protocol::OutputMode::SafeCurrent
                                | crate::protocol::OutputMode::LinkSafe
                        ) {
                            LogLevel::Warning
                        } else {
                            LogLevel::Info
                        }
                    }
                };
                self.event(time_ns, level, line!())
            }
            Record::Overrun { time_ns, compute_ns } => {
                let _ = write!(self.text, "overrun: tick took {:.3} ms", compute_ns as f64 * 1e-6);
                self.event(time_ns, LogLevel::Warning, line!())
            }
            Record::WatchdogStall { time_ns, stalled_ns } => {
                let _ =
                    write!(self.text, "watchdog: no tick for {:.3} ms", stalled_ns as f64 * 1e-6);
                self.event(time_ns, LogLevel::Fatal, line!())
            }
            Record::IoError { time_ns, op, kind } => {
                let _ = write!(self.text, "link I/O error on {op}: {kind} (loop goes on)");
                self.event(time_ns, LogLevel::Error, line!())
            }
            Record::Lifecycle { time_ns, message } => {
                self.text.push_str(message);
                self.event(time_ns, LogLevel::Info, line!())
            }
        }
    }

    fn run(
        self,
        receiver: Receiver<Record>,
        dropped: Arc<AtomicU64>,
    ) -> Result<u64, TelemetryError> {
        let path = self.mcap.path().to_path_buf();
        self.drain(receiver, dropped).inspect_err(|error| {
            // The moment it fails, not at the end of the run.
            let _ = writeln!(
                std::io::stderr(),
                "mrtrain-ecu: error: log {}: {error}; logging stopped, control goes on",
                path.display()
            );
        })
    }

    fn drain(
        mut self,
        receiver: Receiver<Record>,
        dropped: Arc<AtomicU64>,
    ) -> Result<u64, TelemetryError> {
        let mut last_time = 0;
        let mut next_flush = Instant::now() + self.flush_interval;
        loop {
            let wait = next_flush.saturating_duration_since(Instant::now());
            match receiver.recv_timeout(wait) {
                Ok(record) => {
                    if let Record::Tick { time_ns, .. } = record {
                        last_time = time_ns;
                    }
                    self.write(record)?;
                }
                Err(RecvTimeoutError::Timeout) => {}
                Err(RecvTimeoutError::Disconnected) => break,
            }
            if Instant::now() >= next_flush {
                self.mcap.flush()?;
                next_flush = Instant::now() + self.flush_interval;
            }
        }
        let dropped = dropped.load(Ordering::Relaxed);
        if dropped > 0 {
            self.text.clear();
            self.text.push_str(&format!("{dropped} log records dropped (queue full)"));
            self.event(last_time, LogLevel::Warning, line!())?;
        }
        self.mcap.finish()
    }
}
