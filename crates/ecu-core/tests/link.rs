//! The sequence window and the restart rule (`ecu_core::link`), case by case against the rule as
//! documented in docs/physics.md §11.3.

use ecu_core::link::{Admission, SequenceWindow, WindowParams};

/// Authenticated frames (a key): after a silence, replays are refused.
const PARAMS: WindowParams = WindowParams { timeout_ns: 10, window: 8, authenticated: true };

fn window_at(session: u32, last: u32) -> SequenceWindow {
    let mut w = SequenceWindow::new();
    assert_eq!(w.admit(session, last, 0, &PARAMS), Admission::Resynchronised { previous: None });
    w
}

#[test]
fn in_sequence_frames_count_the_lost_ones_across_the_wrap() {
    let mut w = window_at(1, u32::MAX - 1);
    assert_eq!(w.admit(1, u32::MAX, 1, &PARAMS), Admission::InSequence { lost: 0 });
    assert_eq!(w.admit(1, 2, 2, &PARAMS), Admission::InSequence { lost: 2 }, "wraps mod 2^32");
    assert_eq!(w.reference(), Some((1, 2)));
    assert_eq!(w.accepted_ns(), 2);
}

#[test]
fn the_window_bounds_the_jump_and_the_reference_stays() {
    let mut w = window_at(1, 100);
    assert_eq!(w.admit(1, 109, 1, &PARAMS), Admission::FarAhead { last: 100 });
    assert_eq!(w.admit(1, 100 + (1 << 31) - 1, 1, &PARAMS), Admission::FarAhead { last: 100 });
    assert_eq!(w.reference(), Some((1, 100)), "a discard moves nothing");
    assert_eq!(w.accepted_ns(), 0);
    assert_eq!(w.admit(1, 108, 2, &PARAMS), Admission::InSequence { lost: 7 }, "ahead = window");
}

#[test]
fn duplicates_and_older_frames_are_discarded() {
    let mut w = window_at(1, 100);
    assert_eq!(w.admit(1, 100, 1, &PARAMS), Admission::Duplicate { last: 100 });
    assert_eq!(w.admit(1, 99, 1, &PARAMS), Admission::Duplicate { last: 100 });
    assert_eq!(w.admit(1, 100 + (1 << 31) + 1, 1, &PARAMS), Admission::Duplicate { last: 100 });
}

#[test]
fn another_session_is_accepted_only_after_the_timeout() {
    let mut w = window_at(1, 100);
    assert_eq!(w.admit(2, 0, 10, &PARAMS), Admission::ForeignSession { current: 1 });
    assert!(!w.stale(10, &PARAMS), "exactly the timeout is not longer than it");
    assert!(w.stale(11, &PARAMS));
    assert_eq!(w.admit(2, 0, 11, &PARAMS), Admission::Resynchronised { previous: Some((1, 100)) });
    assert_eq!(w.reference(), Some((2, 0)));
    // The old session is now the foreign one.
    assert_eq!(w.admit(1, 101, 12, &PARAMS), Admission::ForeignSession { current: 2 });
    // After a silence the live session resumes from any newer frame, beyond the window too …
    assert_eq!(w.admit(2, 5000, 30, &PARAMS), Admission::Resynchronised { previous: Some((2, 0)) });
    // … but not from an older one or the same one (replays of the live session).
    assert_eq!(w.admit(2, 4999, 50, &PARAMS), Admission::Duplicate { last: 5000 });
    assert_eq!(w.admit(2, 5000, 50, &PARAMS), Admission::Duplicate { last: 5000 });
}

/// A replay of an earlier session after a silence is refused (before, the silence let any
/// authentic frame in as a restart); a new session is a restart and is accepted.
#[test]
fn after_a_silence_a_retired_session_is_a_replay_and_a_new_one_a_restart() {
    let mut w = window_at(1, 100);
    assert_eq!(w.admit(2, 0, 11, &PARAMS), Admission::Resynchronised { previous: Some((1, 100)) });
    assert!(w.retired(1) && !w.retired(2));
    assert_eq!(w.admit(1, 101, 30, &PARAMS), Admission::RetiredSession { current: 2 });
    assert_eq!(w.admit(1, 100, 30, &PARAMS), Admission::RetiredSession { current: 2 });
    assert_eq!((w.reference(), w.accepted_ns()), (Some((2, 0)), 11), "a discard moves nothing");
    assert_eq!(w.admit(3, 7, 30, &PARAMS), Admission::Resynchronised { previous: Some((2, 0)) });
    assert!(w.retired(1) && w.retired(2));
}

/// Without a key a replay cannot be told from a forgery: after a silence any frame is accepted,
/// so a forgery inside the window costs at most the timeout.
#[test]
fn without_a_key_any_frame_after_a_silence_is_accepted() {
    let params = WindowParams { authenticated: false, ..PARAMS };
    let mut w = SequenceWindow::new();
    assert!(w.admit(1, 100, 0, &params).accepted());
    assert!(w.admit(2, 0, 11, &params).accepted());
    for (session, sequence) in [(1, 50), (2, 0), (1, 100)] {
        let now = w.accepted_ns() + 11;
        let previous = w.reference();
        assert_eq!(
            w.admit(session, sequence, now, &params),
            Admission::Resynchronised { previous }
        );
    }
}

/// The window remembers the last `RETIRED_SESSIONS` sessions: older ones are forgotten (the
/// documented limit of protocol version 3, docs/physics.md §11.3).
#[test]
fn the_last_retired_sessions_are_remembered_and_older_ones_forgotten() {
    use ecu_core::link::RETIRED_SESSIONS;
    let mut w = window_at(100, 0);
    let mut now = 0;
    for session in 101..=(101 + RETIRED_SESSIONS as u32) {
        now += 11;
        assert!(w.admit(session, 0, now, &PARAMS).accepted(), "session {session}");
    }
    // 100 … 108 were references before 109: the last eight (101 … 108) are remembered.
    assert!(!w.retired(100));
    assert!((101..=108).all(|s| w.retired(s)));
    now += 11;
    assert_eq!(w.admit(105, 1, now, &PARAMS), Admission::RetiredSession { current: 109 });
    assert!(w.admit(100, 1, now, &PARAMS).accepted(), "forgotten: accepted like a restart");
}
