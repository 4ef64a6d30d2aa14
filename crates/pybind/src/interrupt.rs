//! Ctrl-C for long calls: the work runs without the GIL on a worker thread while the calling
//! thread — the one Python delivers signals to — checks for a pending signal every
//! [`POLL_INTERVAL`] and, on one, tells the work to stop.

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use pyo3::exceptions::PyKeyboardInterrupt;
use pyo3::prelude::*;

/// How often the calling thread looks for a pending signal: the most a Ctrl-C waits before the
/// work is told to stop (the loop then stops within its next `INTERRUPT_STEPS` steps, well
/// under a millisecond).
pub const POLL_INTERVAL: Duration = Duration::from_millis(20);

/// Runs `work(stop)` with the GIL released; `stop()` turns true once the user pressed Ctrl-C
/// (or another signal handler raised). Returns the work's value and whether it was interrupted:
/// the caller raises `KeyboardInterrupt` (the signal handler's own exception is not kept, as it
/// is raised after the work ends).
pub fn interruptible<R: Send>(
    py: Python<'_>,
    work: impl FnOnce(&(dyn Fn() -> bool + Sync)) -> R + Send,
) -> (R, bool) {
    let stop = AtomicBool::new(false);
    let value = py.detach(|| {
        std::thread::scope(|scope| {
            let (caller, stop) = (std::thread::current(), &stop);
            let worker = scope.spawn(move || {
                let value = work(&|| stop.load(Ordering::Relaxed));
                caller.unpark();
                value
            });
            while !worker.is_finished() {
                std::thread::park_timeout(POLL_INTERVAL);
                if !stop.load(Ordering::Relaxed) && Python::attach(|py| py.check_signals().is_err())
                {
                    stop.store(true, Ordering::Relaxed);
                }
            }
            worker.join()
        })
    });
    let interrupted = stop.load(Ordering::Relaxed);
    match value {
        Ok(value) => (value, interrupted),
        // The work's panic is the work's: carry it on (pyo3 turns it into PanicException).
        Err(panic) => std::panic::resume_unwind(panic),
    }
}

/// The `KeyboardInterrupt` a call raises when [`interruptible`] says its work was interrupted:
/// `what` (the call) was stopped, its runs with it, and has no result.
pub fn interrupted(what: &str) -> PyErr {
    PyKeyboardInterrupt::new_err(format!("{what}: interrupted (Ctrl-C); its runs were stopped"))
}
