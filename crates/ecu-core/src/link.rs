//! Which authentic sensor frames the ECU accepts: the sequence window and the restart rule.
//!
//! The reference is the `(session, sequence)` of the last accepted frame and the ECU time of its
//! arrival; the window also remembers the last [`RETIRED_SESSIONS`] sessions that were the
//! reference before it. A frame that decoded (CRC and, with a key, tag good) is judged against
//! them:
//!
//! 1. **No reference**: the first frame is accepted whatever its session and sequence.
//! 2. **Resynchronisation**: no frame has been accepted for longer than `timeout_ns`. A frame of a
//!    *new* session (neither the reference's nor a retired one) is accepted and becomes the
//!    reference. This is the restart rule: a sender that reboots (and, as the protocol requires,
//!    starts a new session) is accepted with its first frame once the link has been silent for
//!    `timeout_ns`, i.e. at most `timeout_ns` after its first frame (its frames before that are
//!    discarded); a reboot that takes longer than the timeout is accepted at once.
//!    - **Authenticated frames** (a key): a frame of the reference's session is accepted if it is
//!      newer than the reference (`0 < ahead < 2³¹`; the window does not apply after a silence:
//!      a long outage of a live sender). A frame of a retired session
//!      ([`Admission::RetiredSession`]), or an old or duplicate frame of the reference's session,
//!      is a replay: discarded.
//!    - **Without a key** any frame is accepted: a replay cannot be told from a forgery there,
//!      and accepting keeps what a forgery inside the window costs to the timeout (the real
//!      frames, which it made look old, are accepted again after it).
//! 3. **Another session** while the reference is fresh: discarded ([`Admission::ForeignSession`]).
//!    Replays of an old session cannot move the reference while the real sender is alive.
//! 4. Same session, `ahead = sequence − last` (wrapping, mod 2³²):
//!    - `ahead = 0` or `ahead > 2³¹`: a duplicate or an older frame ([`Admission::Duplicate`]);
//!    - `ahead > window`: too far ahead ([`Admission::FarAhead`]), discarded: one forged or
//!      corrupted-but-valid frame numbered far ahead cannot move the reference, and so cannot make
//!      the real sender's frames look old;
//!    - else accepted, with `ahead − 1` frames lost.
//!
//! Every discard leaves the reference and its time alone, so discarded frames can never hold
//! off a timeout or a resynchronisation: whatever an attacker sends, a (re)started sender's frames
//! are accepted again at most `timeout_ns` after the last accepted one. Nothing here faults the
//! link: that is the engine's decision (a gap, a timeout).
//!
//! What a replay can still do with a key: frames recorded in a session older than the last
//! [`RETIRED_SESSIONS`] restarts, or before the ECU itself started, are accepted after a silence
//! like a restarted sender. Closing that needs the sender to prove freshness against the ECU's
//! own session (a challenge–response), which protocol version 3 does not have.

/// How many earlier reference sessions the window remembers to refuse their replays.
pub const RETIRED_SESSIONS: usize = 8;

/// Sequence window and timeout (part of [`crate::engine::LinkParams`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct WindowParams {
    /// Silence after which any authentic frame is accepted (resynchronisation), ns.
    pub timeout_ns: u64,
    /// Largest accepted `sequence − last` within a session (≥ 1).
    pub window: u32,
    /// Whether frames carry a MAC (a key is set): then, after a silence, old frames of the
    /// reference's session and frames of retired sessions are replays (the module's rule 2).
    pub authenticated: bool,
}

/// The verdict on one authentic frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Admission {
    /// Accepted in sequence, `lost` frames missing before it.
    InSequence {
        /// Frames lost before this one.
        lost: u32,
    },
    /// Accepted as the new reference: the first frame, or the first after a silence longer than
    /// the timeout; `previous` is the old reference `(session, sequence)`, if there was one.
    Resynchronised {
        /// The reference before, if any.
        previous: Option<(u32, u32)>,
    },
    /// Discarded: a duplicate or older than the reference.
    Duplicate {
        /// The reference sequence number.
        last: u32,
    },
    /// Discarded: more than the window ahead of the reference.
    FarAhead {
        /// The reference sequence number.
        last: u32,
    },
    /// Discarded: another session than the reference's, which is fresh.
    ForeignSession {
        /// The reference session.
        current: u32,
    },
    /// Discarded after a silence: a session that was the reference before (a replay).
    RetiredSession {
        /// The reference session.
        current: u32,
    },
}

impl Admission {
    /// Whether the frame was accepted.
    pub const fn accepted(self) -> bool {
        matches!(self, Self::InSequence { .. } | Self::Resynchronised { .. })
    }
}

/// The reference of the window and the sessions it replaced.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SequenceWindow {
    reference: Option<(u32, u32)>,
    accepted_ns: u64,
    /// Earlier reference sessions, the most recent at `retired[(next − 1) mod N]`; `None` unused.
    retired: [Option<u32>; RETIRED_SESSIONS],
    /// Where the next retired session goes.
    next: usize,
}

impl SequenceWindow {
    /// A window without a reference: the first authentic frame is accepted.
    pub const fn new() -> Self {
        Self { reference: None, accepted_ns: 0, retired: [None; RETIRED_SESSIONS], next: 0 }
    }

    /// Whether `session` was the reference before the current one (among the last
    /// [`RETIRED_SESSIONS`]).
    pub fn retired(&self, session: u32) -> bool {
        self.retired.contains(&Some(session))
    }

    /// The reference `(session, sequence)`, if a frame was accepted.
    pub const fn reference(&self) -> Option<(u32, u32)> {
        self.reference
    }

    /// ECU time of the last accepted frame, ns (0 before the first).
    pub const fn accepted_ns(&self) -> u64 {
        self.accepted_ns
    }

    /// Whether the last accepted frame is older than the timeout at `now_ns` (false before the
    /// first frame).
    pub fn stale(&self, now_ns: u64, params: &WindowParams) -> bool {
        self.reference.is_some() && now_ns.saturating_sub(self.accepted_ns) > params.timeout_ns
    }

    /// Judges the authentic frame `(session, sequence)` arriving at `now_ns` (ns, monotonic) and
    /// moves the reference when it is accepted.
    pub fn admit(
        &mut self,
        session: u32,
        sequence: u32,
        now_ns: u64,
        params: &WindowParams,
    ) -> Admission {
        let admission = match self.reference {
            None => Admission::Resynchronised { previous: None },
            Some(_) if self.stale(now_ns, params) && !params.authenticated => {
                Admission::Resynchronised { previous: self.reference }
            }
            Some((current, last)) if self.stale(now_ns, params) => {
                if current == session {
                    let ahead = sequence.wrapping_sub(last);
                    if ahead == 0 || ahead > u32::MAX / 2 {
                        Admission::Duplicate { last }
                    } else {
                        Admission::Resynchronised { previous: self.reference }
                    }
                } else if self.retired(session) {
                    Admission::RetiredSession { current }
                } else {
                    Admission::Resynchronised { previous: self.reference }
                }
            }
            Some((current, _)) if current != session => Admission::ForeignSession { current },
            Some((_, last)) => {
                let ahead = sequence.wrapping_sub(last);
                if ahead == 0 || ahead > u32::MAX / 2 {
                    Admission::Duplicate { last }
                } else if ahead > params.window {
                    Admission::FarAhead { last }
                } else {
                    Admission::InSequence { lost: ahead - 1 }
                }
            }
        };
        if admission.accepted() {
            if let Some((current, _)) = self.reference.filter(|&(current, _)| current != session) {
                self.retired[self.next] = Some(current);
                self.next = (self.next + 1) % RETIRED_SESSIONS;
            }
            self.reference = Some((session, sequence));
            self.accepted_ns = now_ns;
        }
        admission
    }
}
