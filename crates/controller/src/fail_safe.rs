//! Fail-safe policy: signal limits, debounce counts, the safe current, and the per-damper fault
//! report and mode.
//!
//! A damper whose displacement, the signals its law needs, or the tick's `dt` are unusable goes
//! to the safe current in the same tick (bypassing the current dynamics). A faulted force signal
//! hands the damper to the model-based observer when `observer_fallback` is set
//! ([`DamperMode::ObserverTakeover`]), else to the safe current. Faults are flags, never panics.
//!
//! Default limits (**\[choice\]**, the thesis has none): they bound physically plausible values for a
//! CRH3 lateral secondary damper with margin, so only sensor faults trip them.

use mr_model::{Real, real};

use crate::{FaultFlags, SignalLimits};

/// The fail-safe configuration.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(bound(deserialize = "T: Real + serde::Deserialize<'de>")))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct FailSafeConfig<T> {
    /// Current of the safe state, A, in `[0, i_max]` (default 0 A: passive-off, the state an MR
    /// damper reaches without power, so it is always reachable).
    pub safe_current: T,
    /// Consecutive range/rate/stale-faulted ticks that trip a signal (default 1: the same tick).
    pub fault_ticks: u16,
    /// Consecutive good ticks before a tripped signal is used again (default 100: 0.1 s at 1 kHz).
    pub recovery_ticks: u16,
    /// Smallest accepted tick length `dt`, s (default 10 µs).
    #[cfg_attr(feature = "serde", serde(alias = "dt_min"))]
    pub dt_min_s: T,
    /// Largest accepted tick length `dt`, s (default 0.1 s).
    #[cfg_attr(feature = "serde", serde(alias = "dt_max"))]
    pub dt_max_s: T,
    /// LVDT displacement, m: ±0.1 m, 2 m/s, stuck after 100 ticks.
    pub displacement: SignalLimits<T>,
    /// Strain-gauge force, N: ±30 kN, 2·10⁶ N/s, stuck after 100 ticks.
    pub force: SignalLimits<T>,
    /// Body velocity, m/s: ±2 m/s, 50 m/s², stuck after 100 ticks.
    pub body_velocity: SignalLimits<T>,
    /// Body acceleration, m/s²: ±50 m/s², 2·10⁴ m/s³, stuck after 100 ticks.
    pub body_acceleration: SignalLimits<T>,
    /// Bogie velocity, m/s: ±5 m/s, 200 m/s², stuck after 100 ticks.
    pub bogie_velocity: SignalLimits<T>,
    /// Bogie (truck-frame) lateral acceleration, m/s²: ±100 m/s², 10⁵ m/s³, stuck after 100
    /// ticks (the 15-DOF trucks reach 8 m/s² and 1.4·10³ m/s³ at 300 km/h on the German
    /// low-interference track).
    pub bogie_acceleration: SignalLimits<T>,
}

impl<T: Real> Default for FailSafeConfig<T> {
    fn default() -> Self {
        Self {
            safe_current: T::zero(),
            fault_ticks: 1,
            recovery_ticks: 100,
            dt_min_s: real(1e-5),
            dt_max_s: real(0.1),
            displacement: SignalLimits::new(-0.1, 0.1, 2.0, 100),
            force: SignalLimits::new(-30e3, 30e3, 2e6, 100),
            body_velocity: SignalLimits::new(-2.0, 2.0, 50.0, 100),
            body_acceleration: SignalLimits::new(-50.0, 50.0, 2e4, 100),
            bogie_velocity: SignalLimits::new(-5.0, 5.0, 200.0, 100),
            bogie_acceleration: SignalLimits::new(-100.0, 100.0, 1e5, 100),
        }
    }
}

/// How a damper was controlled in a tick.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DamperMode {
    /// Normal control, internal state from the force sensor.
    ForceFeedback,
    /// Normal control, internal state from the observer (configured: no force sensor).
    Observer,
    /// The force signal is faulted; the observer took over.
    ObserverTakeover,
    /// A needed signal (or `dt`) is faulted: the safe current is applied.
    SafeCurrent,
}

/// Per-damper fault report of one tick: the flags of each checked signal (empty for signals the
/// configuration does not check).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct DamperFaults {
    /// LVDT displacement.
    pub displacement: FaultFlags,
    /// Strain-gauge force.
    pub force: FaultFlags,
    /// Body velocity.
    pub body_velocity: FaultFlags,
    /// Body acceleration.
    pub body_acceleration: FaultFlags,
    /// Bogie velocity.
    pub bogie_velocity: FaultFlags,
    /// Bogie acceleration.
    pub bogie_acceleration: FaultFlags,
    /// The tick's `dt` was non-finite or outside `[dt_min_s, dt_max_s]` (no signal was checked).
    pub step: bool,
}

impl DamperFaults {
    /// Whether anything is flagged.
    pub fn any(&self) -> bool {
        self.step
            || !(self.displacement.is_empty()
                && self.force.is_empty()
                && self.body_velocity.is_empty()
                && self.body_acceleration.is_empty()
                && self.bogie_velocity.is_empty()
                && self.bogie_acceleration.is_empty())
    }
}
