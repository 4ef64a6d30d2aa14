//! Sensor validation in the style of PX4's `DataValidator`: per-signal checks that raise explicit
//! flags, with debounced transitions between usable and faulted.
//!
//! Checks per sample: missing (`None`), non-finite, out of `[min, max]`, rate of change
//! `|s − s_good| / t_since_good > max_rate` (against the last good sample, so one spike faults one
//! tick, not two), stale (the same value `stale_ticks` ticks in a row, i.e. a stuck sensor).
//!
//! Debounce: a missing or non-finite sample trips the signal at once (there is no value to use);
//! range, rate and stale faults trip it after `fault_ticks` consecutive bad ticks (default 1, i.e.
//! the same tick), the last good value standing in meanwhile. A tripped signal is unusable until
//! `recovery_ticks` consecutive good samples have arrived.

use mr_model::{Real, real};

/// Limits of one signal.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(bound(deserialize = "T: Real + serde::Deserialize<'de>")))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct SignalLimits<T> {
    /// Smallest plausible value (signal units).
    pub min: T,
    /// Largest plausible value (signal units).
    pub max: T,
    /// Largest plausible rate of change (signal units per s); `None` disables the check.
    pub max_rate: Option<T>,
    /// Ticks with an unchanged value after which the sensor counts as stuck; 0 disables the check.
    pub stale_ticks: u16,
}

impl<T: Real> SignalLimits<T> {
    /// Limits `[min, max]` with rate limit `max_rate` and stale detection after `stale_ticks` ticks.
    pub fn new(min: f64, max: f64, max_rate: f64, stale_ticks: u16) -> Self {
        Self { min: real(min), max: real(max), max_rate: Some(real(max_rate)), stale_ticks }
    }
}

/// Fault flags of one signal in one tick (a small bit set).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct FaultFlags(u8);

impl FaultFlags {
    /// No sample (`None`): sensor not fitted, dropped frame or dropped signal.
    pub const MISSING: Self = Self(1);
    /// NaN or infinite sample.
    pub const NON_FINITE: Self = Self(1 << 1);
    /// Sample outside `[min, max]`.
    pub const OUT_OF_RANGE: Self = Self(1 << 2);
    /// Rate of change above `max_rate`.
    pub const RATE: Self = Self(1 << 3);
    /// Value unchanged for `stale_ticks` ticks (stuck sensor).
    pub const STALE: Self = Self(1 << 4);
    /// The signal is tripped: unusable this tick (faulted now or still recovering).
    pub const LATCHED: Self = Self(1 << 5);

    /// No flag set.
    pub const fn empty() -> Self {
        Self(0)
    }
    /// Whether no flag is set.
    pub const fn is_empty(self) -> bool {
        self.0 == 0
    }
    /// Whether every flag of `other` is set.
    pub const fn contains(self, other: Self) -> bool {
        self.0 & other.0 == other.0
    }
    /// The union of both sets.
    pub const fn union(self, other: Self) -> Self {
        Self(self.0 | other.0)
    }
    /// The raw bits (for logs): bit 0 missing … bit 5 latched, as the constants.
    pub const fn bits(self) -> u8 {
        self.0
    }
}

impl core::ops::BitOr for FaultFlags {
    type Output = Self;
    fn bitor(self, other: Self) -> Self {
        self.union(other)
    }
}

impl core::ops::BitOrAssign for FaultFlags {
    fn bitor_assign(&mut self, other: Self) {
        *self = self.union(other);
    }
}

/// Debounce counts shared by all signals.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Debounce {
    /// Consecutive range/rate/stale-faulted ticks that trip a signal (≥ 1).
    pub fault_ticks: u16,
    /// Consecutive good ticks that clear a tripped signal (≥ 1).
    pub recovery_ticks: u16,
}

/// The outcome of validating one sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Validated<T> {
    /// The value for filters and estimators: the sample when good, the last good sample while a
    /// fault is being debounced, `None` for a missing, non-finite or tripping sample.
    pub value: Option<T>,
    /// Whether the signal may be used for control (not tripped). A tripped signal that delivers
    /// good samples again has `value` but not `usable` until `recovery_ticks` have passed, so its
    /// filters can warm up meanwhile.
    pub usable: bool,
    /// This tick's flags (with [`FaultFlags::LATCHED`] when not `usable`).
    pub flags: FaultFlags,
}

impl<T> Validated<T> {
    /// The outcome for a signal that is not checked (not needed by the configuration).
    pub const fn unchecked() -> Self {
        Self { value: None, usable: false, flags: FaultFlags::empty() }
    }
}

/// Per-signal validator state (`Copy`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SignalValidator<T> {
    last_good: T,
    since_good: T,
    last_sample: T,
    unchanged_ticks: u16,
    bad_ticks: u16,
    good_ticks: u16,
    has_good: bool,
    has_sample: bool,
    tripped: bool,
}

impl<T: Real> Default for SignalValidator<T> {
    /// The power-up state: not tripped, so the signal is usable from its first good sample.
    fn default() -> Self {
        Self {
            last_good: T::zero(),
            since_good: T::zero(),
            last_sample: T::zero(),
            unchanged_ticks: 0,
            bad_ticks: 0,
            good_ticks: 0,
            has_good: false,
            has_sample: false,
            tripped: false,
        }
    }
}

impl<T: Real> SignalValidator<T> {
    /// Checks one sample taken `dt` s after the previous one.
    #[inline]
    pub fn check(
        &mut self,
        limits: &SignalLimits<T>,
        debounce: Debounce,
        dt: T,
        sample: Option<T>,
    ) -> Validated<T> {
        let mut flags = FaultFlags::empty();
        let mut immediate = false;
        self.since_good = self.since_good + dt;
        match sample {
            None => {
                flags |= FaultFlags::MISSING;
                immediate = true;
                self.has_sample = false;
            }
            Some(s) if !s.is_finite() => {
                flags |= FaultFlags::NON_FINITE;
                immediate = true;
                self.has_sample = false;
            }
            Some(s) => {
                if !(s >= limits.min && s <= limits.max) {
                    flags |= FaultFlags::OUT_OF_RANGE;
                }
                if let Some(max_rate) = limits.max_rate
                    && self.has_good
                    && (s - self.last_good).abs() > max_rate * self.since_good
                {
                    flags |= FaultFlags::RATE;
                }
                if self.has_sample && s == self.last_sample {
                    self.unchanged_ticks = self.unchanged_ticks.saturating_add(1);
                } else {
                    self.unchanged_ticks = 0;
                }
                if limits.stale_ticks > 0 && self.unchanged_ticks >= limits.stale_ticks {
                    flags |= FaultFlags::STALE;
                }
                self.last_sample = s;
                self.has_sample = true;
            }
        }

        let good = flags.is_empty();
        if good {
            let s = sample.unwrap_or(self.last_good);
            self.last_good = s;
            self.since_good = T::zero();
            self.has_good = true;
            self.bad_ticks = 0;
            if self.tripped {
                self.good_ticks = self.good_ticks.saturating_add(1);
                if self.good_ticks >= debounce.recovery_ticks {
                    self.tripped = false;
                }
            }
        } else {
            self.good_ticks = 0;
            self.bad_ticks = self.bad_ticks.saturating_add(1);
            if immediate || self.bad_ticks >= debounce.fault_ticks {
                self.tripped = true;
            }
        }

        let value = if good {
            sample
        } else if self.tripped {
            None
        } else {
            Some(self.last_good)
        };
        let usable = !self.tripped;
        if !usable {
            flags |= FaultFlags::LATCHED;
        }
        Validated { value, usable, flags }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The value when the signal is usable for control.
    trait ControlValue {
        fn control_value(&self) -> Option<f64>;
    }

    impl ControlValue for Validated<f64> {
        fn control_value(&self) -> Option<f64> {
            if self.usable { self.value } else { None }
        }
    }

    const DEBOUNCE: Debounce = Debounce { fault_ticks: 1, recovery_ticks: 3 };

    fn limits() -> SignalLimits<f64> {
        SignalLimits::new(-1.0, 1.0, 10.0, 4)
    }

    #[test]
    fn each_check_raises_its_own_flag() {
        let l = limits();
        let dt = 1e-3;
        let cases: [(Option<f64>, FaultFlags); 4] = [
            (None, FaultFlags::MISSING),
            (Some(f64::NAN), FaultFlags::NON_FINITE),
            (Some(1.5), FaultFlags::OUT_OF_RANGE),
            // 0.02 in 1 ms is 20 units/s > 10.
            (Some(0.02), FaultFlags::RATE),
        ];
        for (sample, flag) in cases {
            let mut v = SignalValidator::default();
            assert_eq!(v.check(&l, DEBOUNCE, dt, Some(0.0)).control_value(), Some(0.0));
            let out = v.check(&l, DEBOUNCE, dt, sample);
            assert!(out.flags.contains(flag), "{sample:?}: {:?}", out.flags);
            assert!(out.flags.contains(FaultFlags::LATCHED));
            assert_eq!((out.value, out.usable), (None, false));
        }
    }

    #[test]
    fn stuck_value_trips_after_stale_ticks_and_recovers_after_good_ticks() {
        let l = limits();
        let mut v = SignalValidator::default();
        // Same value: unchanged counts 0, 1, 2, 3 → usable; the 5th identical sample is stale.
        for _ in 0..4 {
            assert_eq!(v.check(&l, DEBOUNCE, 1e-3, Some(0.25)).control_value(), Some(0.25));
        }
        let out = v.check(&l, DEBOUNCE, 1e-3, Some(0.25));
        assert!(out.flags.contains(FaultFlags::STALE) && !out.usable && out.value.is_none());
        // Three changing good samples clear it; meanwhile their values feed the filters.
        let a = v.check(&l, DEBOUNCE, 1e-3, Some(0.251));
        let b = v.check(&l, DEBOUNCE, 1e-3, Some(0.252));
        assert!(!a.usable && !b.usable && b.value == Some(0.252));
        assert_eq!(b.flags, FaultFlags::LATCHED);
        let c = v.check(&l, DEBOUNCE, 1e-3, Some(0.253));
        assert_eq!((c.control_value(), c.flags), (Some(0.253), FaultFlags::empty()));
    }

    #[test]
    fn debounced_faults_hold_the_last_good_value_but_non_finite_trips_at_once() {
        let l = limits();
        let debounce = Debounce { fault_ticks: 3, recovery_ticks: 1 };
        let mut v = SignalValidator::default();
        v.check(&l, debounce, 1e-3, Some(0.5));
        let first = v.check(&l, debounce, 1e-3, Some(5.0));
        assert_eq!(first.control_value(), Some(0.5));
        assert!(first.flags.contains(FaultFlags::OUT_OF_RANGE));
        assert_eq!(v.check(&l, debounce, 1e-3, Some(5.0)).control_value(), Some(0.5));
        assert_eq!(v.check(&l, debounce, 1e-3, Some(5.0)).control_value(), None);
        let mut v = SignalValidator::default();
        v.check(&l, debounce, 1e-3, Some(0.5));
        assert_eq!(v.check(&l, debounce, 1e-3, Some(f64::INFINITY)).control_value(), None);
    }

    #[test]
    fn rate_is_measured_against_the_last_good_sample() {
        // A single spike faults one tick; the sample after it (back near the old value) is good.
        let l = limits();
        let mut v = SignalValidator::default();
        v.check(&l, DEBOUNCE, 1e-3, Some(0.0));
        assert!(v.check(&l, DEBOUNCE, 1e-3, Some(0.9)).flags.contains(FaultFlags::RATE));
        // 2 ms after the last good sample, 0.015 is 7.5 units/s: fine, but the signal recovers
        // only after 3 good ticks.
        let out = v.check(&l, DEBOUNCE, 1e-3, Some(0.015));
        assert_eq!((out.flags, out.value), (FaultFlags::LATCHED, Some(0.015)));
    }
}
