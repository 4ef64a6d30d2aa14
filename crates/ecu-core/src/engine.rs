//! One ECU tick without I/O: link supervision, the controller, the safe-current override and the
//! command frame.
//!
//! Link supervision (PX4-style explicit flags, debounced recovery):
//!
//! - A datagram that does not decode (garbage, truncated, bad magic, version, type, CRC or tag)
//!   is a *bad frame*: discarded, flagged ([`LinkStatus::BAD_FRAME`]), **no fault**. An
//!   authentic frame that the sequence window ([`crate::link`]) discards — a duplicate or older
//!   frame, one too far ahead, one of another session while the link is live — is flagged
//!   ([`LinkStatus::DUPLICATE`], [`LinkStatus::REJECTED`]), **no fault** either. So no rate of
//!   invalid datagrams can hold a good link in safe mode while good frames keep arriving; a
//!   corrupted frame of the real sender still faults the link, as the gap it leaves.
//! - Before the first accepted frame the link is *waiting*: every damper gets the safe current
//!   and no timeout is raised. The first frame is used at once (so a lock-step run matches the
//!   in-process closed loop from its first tick).
//! - An accepted frame more than `gap_tolerance + 1` ahead of the last is a *sequence gap*.
//! - No accepted frame for longer than `timeout_ns` is a *timeout*; the next authentic frame is
//!   then accepted whatever its session and sequence (the restart rule of [`crate::link`]).
//!
//! A gap or timeout *faults* the link: every damper goes to the safe current in the same tick
//! (mode [`OutputMode::LinkSafe`]) until `recovery_frames` consecutive accepted frames have
//! arrived. Accepted frames keep feeding the controller meanwhile, so its filters are warm when
//! control resumes; after a timeout the controller is reset first (its history is stale).
//! Signal-level faults (NaN, out of range, stuck, rate) are the controller's: they send just the
//! affected damper to the safe current ([`OutputMode::SafeCurrent`]). The command's fault bits
//! also flag every present signal that is non-finite or outside its fail-safe limits, whether the
//! law uses it or not.
//!
//! Events go to a caller-supplied sink, at most one per tick for discarded datagrams (the count
//! is in [`TickOutput::discarded`]), so a flood cannot flood the log. Nothing here allocates,
//! blocks or panics on input.

use controller::{
    Controller, ControllerConfig, DamperCommand, DamperFaults, DamperSignals, FailSafeConfig,
    Frame, SignalLimits,
};
use mr_model::{Real, real};

use crate::auth::Authenticator;
use crate::link::{Admission, SequenceWindow, WindowParams};
use crate::protocol::{
    CommandFrame, DAMPERS, DamperOutput, DecodeError, Field, LinkStatus, OutputMode, SensorFrame,
};

/// Why the link faulted.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FaultCause {
    /// No accepted frame within the timeout.
    Timeout,
    /// Frames were lost.
    SequenceGap,
}

/// Something worth a log line (all `Copy`, formatted by the logging thread).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Event {
    /// A datagram failed to decode (the first of the tick).
    BadFrame(DecodeError),
    /// An authentic frame with sequence `sequence` arrived after `last` (duplicate or out of
    /// order).
    Duplicate {
        /// Its sequence number.
        sequence: u32,
        /// The last accepted sequence number.
        last: u32,
    },
    /// An authentic frame more than the window ahead of `last` was discarded.
    FarAhead {
        /// Its sequence number.
        sequence: u32,
        /// The last accepted sequence number.
        last: u32,
    },
    /// An authentic frame of session `session` was discarded: the link is live in `current`.
    ForeignSession {
        /// Its session.
        session: u32,
        /// The session of the link.
        current: u32,
    },
    /// An authentic frame of a session that was the link's before (`session`) arrived after a
    /// silence and was discarded as a replay; the link's session is `current`.
    RetiredSession {
        /// Its session.
        session: u32,
        /// The session of the link.
        current: u32,
    },
    /// The reference moved after a silence longer than the timeout (a sender restart or a long
    /// outage): `from` the old `(session, sequence)` `to` the new one.
    Resynchronised {
        /// The old reference.
        from: (u32, u32),
        /// The new reference.
        to: (u32, u32),
    },
    /// `lost` frames are missing before sequence `sequence`.
    SequenceGap {
        /// The frame after the gap.
        sequence: u32,
        /// Frames lost.
        lost: u32,
    },
    /// No accepted frame for `silent_ns`.
    Timeout {
        /// Time since the last accepted frame, ns.
        silent_ns: u64,
    },
    /// The link faulted: every damper on the safe current.
    LinkFault(FaultCause),
    /// The link recovered after `frames` accepted frames.
    LinkRecovered {
        /// Accepted frames counted.
        frames: u32,
    },
    /// The first frame was accepted.
    LinkUp {
        /// Its session.
        session: u32,
        /// Its sequence number.
        sequence: u32,
    },
    /// A sensor value is NaN or infinite (edge: reported when a frame first has one).
    NonFinite(Field),
    /// A damper changed mode.
    ModeChange {
        /// Damper index.
        damper: u8,
        /// Previous mode.
        from: OutputMode,
        /// New mode.
        to: OutputMode,
        /// Fault bits of the tick (as the command frame).
        faults: u16,
    },
}

/// Link-supervision parameters (the `[link]` table of the ECU configuration, less the transport).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LinkParams {
    /// Time without an accepted sensor frame that faults the link (and after which any authentic
    /// frame is accepted again), ns (> 0).
    pub timeout_ns: u64,
    /// Consecutive accepted frames that clear a link fault (≥ 1).
    pub recovery_frames: u32,
    /// Frames that may be lost in one gap without a link fault (< `window`).
    pub gap_tolerance: u32,
    /// Largest accepted `sequence − last` within a session (≥ 1); frames further ahead are
    /// discarded.
    pub window: u32,
}

impl LinkParams {
    /// The first invalid field, by name.
    pub fn check(&self) -> Result<(), &'static str> {
        if self.timeout_ns == 0 {
            Err("timeout")
        } else if self.recovery_frames == 0 {
            Err("recovery_frames")
        } else if self.window == 0 {
            Err("window")
        } else if self.gap_tolerance >= self.window {
            Err("gap_tolerance")
        } else {
            Ok(())
        }
    }

    /// The window's parameters, for frames that carry a MAC (`authenticated`) or not.
    fn window_params(&self, authenticated: bool) -> WindowParams {
        WindowParams { timeout_ns: self.timeout_ns, window: self.window, authenticated }
    }
}

/// Why an engine cannot be built.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum EngineError {
    /// The controller configuration is invalid.
    Controller(controller::ConfigError),
    /// A link parameter is invalid (its field name, see [`LinkParams::check`]).
    Link(&'static str),
}

impl core::fmt::Display for EngineError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::Controller(e) => write!(f, "{e}"),
            Self::Link(field) => write!(f, "invalid link.{field}"),
        }
    }
}

impl core::error::Error for EngineError {}

/// Whether the host should treat the datagram's sender as the link's peer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// An authentic frame accepted by the sequence window: its sender is the peer.
    Accepted,
    /// Anything else: the sender is nobody.
    Discarded,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum LinkState {
    Waiting,
    Healthy,
    Faulted { cause: FaultCause, good: u32 },
}

/// What the tick gives back besides the command.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TickOutput {
    /// The command frame to send.
    pub command: CommandFrame,
    /// The sensor frame the controller ran on this tick, if it ran.
    pub frame: Option<SensorFrame>,
    /// The model's achieved force per damper at the commanded current, N (NaN when unknown).
    pub achieved_force: [f64; DAMPERS],
    /// Datagrams discarded since the previous tick (bad, duplicate, rejected).
    pub discarded: u32,
}

/// The ECU's control core: controller (in `T`, `f32` or `f64`), link supervisor, last outputs.
///
/// Wire values are `f64`; they are converted to `T` for the controller and back (exact for
/// `f64`, so a lock-step run in `f64` is bit-identical to the in-process controller).
#[derive(Clone, Debug)]
pub struct Engine<T: Real> {
    controller: Controller<T, DAMPERS>,
    link: LinkParams,
    auth: Authenticator,
    session: u32,
    period: f64,
    safe_current: f64,
    state: LinkState,
    window: SequenceWindow,
    ticks_since_control: u32,
    controlled: bool,
    reset_pending: bool,
    pending: LinkStatus,
    discarded: u32,
    newest: Option<SensorFrame>,
    last_output: [DamperOutput; DAMPERS],
    last_achieved: [f64; DAMPERS],
    nan_reported: bool,
    modes: [OutputMode; DAMPERS],
    command_sequence: u32,
    echo: (u32, u32),
}

fn fault_bits(faults: &DamperFaults) -> u16 {
    let signals = [
        faults.displacement,
        faults.force,
        faults.body_velocity,
        faults.body_acceleration,
        faults.bogie_velocity,
        faults.bogie_acceleration,
    ];
    let mut bits = u16::from(faults.step) << signals.len();
    for (s, flags) in signals.iter().enumerate() {
        bits |= u16::from(!flags.is_empty()) << s;
    }
    bits
}

/// Bit `s` set when signal `s` is present and non-finite or outside `[min, max]` of its
/// fail-safe limits — the signals the law does not use included.
fn invalid_signal_bits<T: Real>(signals: &DamperSignals<T>, limits: &FailSafeConfig<T>) -> u16 {
    let checks: [(Option<T>, &SignalLimits<T>); 6] = [
        (signals.displacement, &limits.displacement),
        (signals.force, &limits.force),
        (signals.body_velocity, &limits.body_velocity),
        (signals.body_acceleration, &limits.body_acceleration),
        (signals.bogie_velocity, &limits.bogie_velocity),
        (signals.bogie_acceleration, &limits.bogie_acceleration),
    ];
    let mut bits = 0;
    for (s, (value, limits)) in checks.iter().enumerate() {
        // `!(a <= v && v <= b)` is true for NaN too.
        let invalid = value.is_some_and(|v| !(v.is_finite() && limits.min <= v && v <= limits.max));
        bits |= u16::from(invalid) << s;
    }
    bits
}

fn wide<T: Real>(value: T) -> f64 {
    value.to_f64().unwrap_or(f64::NAN)
}

fn narrow<T: Real>(signals: &DamperSignals<f64>) -> DamperSignals<T> {
    DamperSignals {
        displacement: signals.displacement.map(real),
        force: signals.force.map(real),
        body_velocity: signals.body_velocity.map(real),
        body_acceleration: signals.body_acceleration.map(real),
        bogie_velocity: signals.bogie_velocity.map(real),
        bogie_acceleration: signals.bogie_acceleration.map(real),
    }
}

fn output<T: Real>(command: &DamperCommand<T>, invalid: u16) -> DamperOutput {
    DamperOutput {
        current: wide(command.current),
        desired_force: wide(command.desired_force),
        mode: command.mode.into(),
        clipped: command.clipped,
        faults: fault_bits(&command.faults) | invalid,
    }
}

impl<T: Real> Engine<T> {
    /// An engine with a controller for `controller` (validated), control period `period` (s),
    /// link supervision `link`, frames authenticated by `auth` (both directions) and the ECU's
    /// own `session` for its command frames (new at each start).
    pub fn new(
        controller: ControllerConfig<T>,
        period: f64,
        link: LinkParams,
        auth: Authenticator,
        session: u32,
    ) -> Result<Self, EngineError> {
        link.check().map_err(EngineError::Link)?;
        let safe_current = wide(controller.fail_safe.safe_current);
        let safe = DamperOutput::safe(safe_current, OutputMode::LinkSafe);
        Ok(Self {
            controller: Controller::new(controller).map_err(EngineError::Controller)?,
            link,
            auth,
            session,
            period,
            safe_current,
            state: LinkState::Waiting,
            window: SequenceWindow::new(),
            ticks_since_control: 0,
            controlled: false,
            reset_pending: false,
            pending: LinkStatus::default(),
            discarded: 0,
            newest: None,
            last_output: [safe; DAMPERS],
            last_achieved: [f64::NAN; DAMPERS],
            nan_reported: false,
            modes: [OutputMode::LinkSafe; DAMPERS],
            command_sequence: 0,
            echo: (0, 0),
        })
    }

    /// Whether the link is faulted (or still waiting for its first frame).
    pub fn link_faulted(&self) -> bool {
        !matches!(self.state, LinkState::Healthy)
    }

    /// The authenticator of this engine's frames (the host's HIL peers use the same key).
    pub fn authenticator(&self) -> &Authenticator {
        &self.auth
    }

    fn fault(&mut self, cause: FaultCause, events: &mut impl FnMut(Event)) {
        if matches!(self.state, LinkState::Healthy) {
            events(Event::LinkFault(cause));
        }
        if !matches!(self.state, LinkState::Waiting) {
            self.state = LinkState::Faulted { cause, good: 0 };
        }
        self.pending.insert(LinkStatus::LINK_FAULT);
    }

    /// Counts a discarded datagram and reports the first of the tick.
    fn discard(&mut self, bit: LinkStatus, event: Event, events: &mut impl FnMut(Event)) {
        if self.discarded == 0 {
            events(event);
        }
        self.discarded = self.discarded.saturating_add(1);
        self.pending.insert(bit);
    }

    /// Hands one received datagram to the supervisor at time `now_ns` (ns); the newest accepted
    /// frame of a tick is the one the controller runs on. The verdict says whether the sender
    /// is the link's peer (the host sends commands only there).
    pub fn receive(
        &mut self,
        bytes: &[u8],
        now_ns: u64,
        events: &mut impl FnMut(Event),
    ) -> Verdict {
        let decoded = match SensorFrame::decode_unchecked(bytes, &self.auth) {
            Ok(decoded) => decoded,
            Err(error) => {
                self.discard(LinkStatus::BAD_FRAME, Event::BadFrame(error), events);
                return Verdict::Discarded;
            }
        };
        let (session, frame) = (decoded.session, decoded.frame);
        let sequence = frame.sequence;
        let window = self.link.window_params(self.auth.is_keyed());
        match self.window.admit(session, sequence, now_ns, &window) {
            Admission::Duplicate { last } => {
                let event = Event::Duplicate { sequence, last };
                self.discard(LinkStatus::DUPLICATE, event, events);
                return Verdict::Discarded;
            }
            Admission::FarAhead { last } => {
                let event = Event::FarAhead { sequence, last };
                self.discard(LinkStatus::REJECTED, event, events);
                return Verdict::Discarded;
            }
            Admission::ForeignSession { current } => {
                let event = Event::ForeignSession { session, current };
                self.discard(LinkStatus::REJECTED, event, events);
                return Verdict::Discarded;
            }
            Admission::RetiredSession { current } => {
                let event = Event::RetiredSession { session, current };
                self.discard(LinkStatus::REJECTED, event, events);
                return Verdict::Discarded;
            }
            Admission::InSequence { lost } => {
                if lost > self.link.gap_tolerance {
                    events(Event::SequenceGap { sequence, lost });
                    self.pending.insert(LinkStatus::SEQUENCE_GAP);
                    self.fault(FaultCause::SequenceGap, events);
                }
            }
            Admission::Resynchronised { previous: Some(from) } => {
                events(Event::Resynchronised { from, to: (session, sequence) });
                // The tick may not have seen the silence yet (the frame came first): the link
                // was down all the same, and the controller's history is stale.
                if !matches!(self.state, LinkState::Faulted { cause: FaultCause::Timeout, .. }) {
                    self.pending.insert(LinkStatus::TIMEOUT);
                    self.fault(FaultCause::Timeout, events);
                }
                self.reset_pending = true;
            }
            Admission::Resynchronised { previous: None } => {}
        }
        self.state = match self.state {
            LinkState::Waiting => {
                events(Event::LinkUp { session, sequence });
                LinkState::Healthy
            }
            LinkState::Healthy => LinkState::Healthy,
            LinkState::Faulted { cause, good } => {
                let good = good + 1;
                if good >= self.link.recovery_frames {
                    events(Event::LinkRecovered { frames: good });
                    LinkState::Healthy
                } else {
                    LinkState::Faulted { cause, good }
                }
            }
        };
        self.echo = (session, sequence);
        self.newest = Some(frame);
        Verdict::Accepted
    }

    /// The tick at time `now_ns` (ns, monotonic): timeout check, the controller on the newest
    /// frame accepted since the last tick, the safe override, and the command to send.
    ///
    /// The controller's `dt` is the period times the ticks since it last ran (1 in lock-step, and
    /// 1 after a reset or at the first frame, when it has no history).
    pub fn tick(&mut self, now_ns: u64, events: &mut impl FnMut(Event)) -> TickOutput {
        self.ticks_since_control = self.ticks_since_control.saturating_add(1);
        let timed_out = self.newest.is_none()
            && self.window.stale(now_ns, &self.link.window_params(self.auth.is_keyed()));
        if timed_out {
            if !matches!(self.state, LinkState::Faulted { cause: FaultCause::Timeout, .. }) {
                let silent_ns = now_ns.saturating_sub(self.window.accepted_ns());
                events(Event::Timeout { silent_ns });
            }
            self.pending.insert(LinkStatus::TIMEOUT);
            self.fault(FaultCause::Timeout, events);
            self.reset_pending = true;
        }

        let frame = self.newest.take();
        if let Some(frame) = &frame {
            match frame.first_non_finite() {
                Some(field) if !self.nan_reported => {
                    events(Event::NonFinite(field));
                    self.nan_reported = true;
                }
                Some(_) => {}
                None => self.nan_reported = false,
            }
            let fresh = self.reset_pending || !self.controlled;
            if self.reset_pending {
                self.controller.reset();
                self.reset_pending = false;
            }
            self.controlled = true;
            let dt =
                if fresh { self.period } else { self.period * f64::from(self.ticks_since_control) };
            let dampers = frame.dampers.each_ref().map(narrow::<T>);
            let commands = self.controller.tick(&Frame { dt: real(dt), dampers });
            self.ticks_since_control = 0;
            let limits = &self.controller.config().fail_safe;
            for (d, command) in commands.iter().enumerate() {
                self.last_output[d] = output(command, invalid_signal_bits(&dampers[d], limits));
                self.last_achieved[d] = wide(command.achieved_force);
            }
        } else {
            self.pending.insert(LinkStatus::NO_NEW_FRAME);
        }

        let mut outputs = self.last_output;
        if self.link_faulted() {
            self.pending.insert(LinkStatus::LINK_FAULT);
            for out in &mut outputs {
                *out = DamperOutput {
                    faults: out.faults,
                    ..DamperOutput::safe(self.safe_current, OutputMode::LinkSafe)
                };
            }
        }
        for (d, out) in outputs.iter().enumerate() {
            if out.mode != self.modes[d] {
                events(Event::ModeChange {
                    damper: d as u8,
                    from: self.modes[d],
                    to: out.mode,
                    faults: out.faults,
                });
                self.modes[d] = out.mode;
            }
        }
        let command = CommandFrame {
            session: self.session,
            sequence: self.command_sequence,
            timestamp_ns: now_ns,
            echo_session: self.echo.0,
            echo_sequence: self.echo.1,
            status: core::mem::take(&mut self.pending),
            dampers: outputs,
        };
        self.command_sequence = self.command_sequence.wrapping_add(1);
        let achieved = if self.link_faulted() { [f64::NAN; DAMPERS] } else { self.last_achieved };
        let discarded = core::mem::take(&mut self.discarded);
        TickOutput { command, frame, achieved_force: achieved, discarded }
    }

    /// Marks the command just returned as sent after an overrun of the previous tick.
    pub fn flag_overrun(&mut self) {
        self.pending.insert(LinkStatus::OVERRUN);
    }
}
