//! Progress from the worker threads of a batch: a Python callable called with the GIL taken
//! for each call ([`Callback`]), and the package's tqdm bar (`mrtrain.sweeps.Progress`) stepped
//! through one ([`Bar`]).
//!
//! A worker thread takes the GIL only for the call: the calling thread, meanwhile in
//! [`crate::interrupt::interruptible`], holds it only for its signal check every
//! [`crate::interrupt::POLL_INTERVAL`], so neither waits on the other for longer than a call.

use std::sync::Mutex;

use pyo3::prelude::*;

/// Calls the Python `progress` callback (if any) from a worker thread, taking the GIL for it;
/// the first exception it raises is kept to be raised when the batch is done.
pub struct Callback<'a> {
    callback: Option<&'a Py<PyAny>>,
    error: Mutex<Option<PyErr>>,
}

impl<'a> Callback<'a> {
    /// Calls `callback` (nothing with `None`).
    pub fn new(callback: Option<&'a Py<PyAny>>) -> Self {
        Self { callback, error: Mutex::new(None) }
    }

    /// Calls it with `args`, keeping its first exception.
    pub fn call(&self, args: impl for<'py> pyo3::call::PyCallArgs<'py>) {
        let Some(callback) = self.callback else { return };
        Python::attach(|py| {
            if let Err(e) = callback.call1(py, args) {
                self.error.lock().unwrap_or_else(|e| e.into_inner()).get_or_insert(e);
            }
        });
    }

    /// The first exception the callback raised, if any.
    pub fn finish(self) -> PyResult<()> {
        match self.error.into_inner().unwrap_or_else(|e| e.into_inner()) {
            Some(error) => Err(error),
            None => Ok(()),
        }
    }
}

/// A tqdm bar on stderr of `total` steps (the Python package's `mrtrain.sweeps.Progress`, the
/// one helper every bar of the package is), or nothing when not `enabled`.
pub struct Bar {
    progress: Py<PyAny>,
    /// `progress.update` when enabled (a disabled bar is not called from the workers at all).
    update: Option<Py<PyAny>>,
}

impl Bar {
    /// Opens the bar (`description` before it, `unit` per step).
    pub fn new(
        py: Python<'_>,
        enabled: bool,
        total: usize,
        description: &str,
        unit: &str,
    ) -> PyResult<Self> {
        let progress = py.import("mrtrain.sweeps")?.getattr("Progress")?.call1((
            enabled,
            total,
            description,
            unit,
        ))?;
        let update = if enabled { Some(progress.getattr("update")?.unbind()) } else { None };
        Ok(Self { progress: progress.unbind(), update })
    }

    /// What steps the bar from a worker thread: `step.call(())` once per finished run.
    pub fn step(&self) -> Callback<'_> {
        Callback::new(self.update.as_ref())
    }

    /// Closes the bar (whether the batch finished or not).
    pub fn close(&self, py: Python<'_>) -> PyResult<()> {
        self.progress.call_method0(py, "close").map(drop)
    }
}
