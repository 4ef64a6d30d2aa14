//! Clipped-optimal LQG (`docs/physics.md` §13): a steady-state Kalman filter on a reduced-order
//! design model of the vehicle and an LQR gain on its estimate, run in the tick; the design (the
//! Riccati solutions) is computed offline on the std side (`vehicle::lqg`).
//!
//! Design model (discrete, one tick `Δt`, zero-order hold): the car body (`y_c, φ_c, θ_c`) and
//! the two trucks (`y_t1, φ_t1, y_t2, φ_t2`), positions then velocities — [`LQG_STATES`] states;
//! the inputs are the lateral secondary forces per truck `u = [f_ll + f_lr, f_tl + f_tr]` (N,
//! [`LQG_INPUTS`]). Per tick `k`, with `u_{k−1}` the truck forces measured one tick earlier:
//!
//! ```text
//! x̂⁻_k = x̂_{k−1} + (Φ − I) x̂_{k−1} + Γ u_{k−1}            time update
//! x̂_k  = x̂⁻_k + L (y_k − C x̂⁻_k − D u_{k−1})              measurement update
//! u*_k = −K x̂_k                                             LQR demand per truck
//! ```
//!
//! The measurements `y = [Δ_l, Δ_t, a_l, a_t, a_b1, a_b2]` ([`LQG_MEASUREMENTS`]) are the
//! damper displacements per truck, the body accelerations at the secondary suspension per truck
//! and the truck-frame (bogie) lateral accelerations per truck (each the mean over the truck's
//! left and right damper). The accelerometers of tick `k` read the accelerations of the previous
//! tick (the closed loop's one step of latency), so their rows of `C` are the design's `C_a Φ⁻¹`
//! and of `D` are `D_a − C_a Φ⁻¹ Γ`: a measurement of `x_k`, exact but for the wheelset
//! displacements of the last tick, which the design's noise model correlates with the process
//! noise that moved `x_k` (`docs/physics.md` §13.2). The transition is stored as `Φ − I` so that an `f32` tick keeps the small part of `Φ`
//! to full relative precision (`Φ` itself is `I + O(Δt)`).
//!
//! Each damper is asked for half its truck's force (`f_d = u*_truck / 2`); the force tracking
//! then clips and realises it like any force law.

use mr_model::Real;

/// States of the design model: 7 positions (m, rad) then their 7 velocities (m/s, rad/s):
/// `y_c, φ_c, θ_c, y_t1, φ_t1, y_t2, φ_t2`.
pub const LQG_STATES: usize = 14;
/// Measurements: `[Δ_l, Δ_t]` (m), the body accelerations `[a_l, a_t]` (m/s²) and the truck
/// accelerations `[a_b1, a_b2]` (m/s²), per truck.
pub const LQG_MEASUREMENTS: usize = 6;
/// Inputs: the lateral secondary force per truck, N (positive resisting positive `Δ̇`).
pub const LQG_INPUTS: usize = 2;

/// The LQG law's matrices (row-major: `m[i][j]` is row `i`, column `j`), computed offline by
/// `vehicle::lqg::design` for one tick length. Every field is required in a config.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(bound(deserialize = "T: Real + serde::Deserialize<'de>")))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct LqgGains<T> {
    /// The tick the design is discretised for `Δt`, s.
    pub dt: T,
    /// `Φ − I`, the transition over one tick less the identity (1).
    pub transition_increment: [[T; LQG_STATES]; LQG_STATES],
    /// `Γ`, the state change over one tick per held truck force (state units per N).
    pub input: [[T; LQG_INPUTS]; LQG_STATES],
    /// `C`, the measurements of the state (see the module docs).
    pub measurement: [[T; LQG_STATES]; LQG_MEASUREMENTS],
    /// `D`, the measurements' direct dependence on the previous tick's truck forces.
    pub feedthrough: [[T; LQG_INPUTS]; LQG_MEASUREMENTS],
    /// `L`, the steady-state Kalman gain (state units per measurement unit).
    pub kalman_gain: [[T; LQG_MEASUREMENTS]; LQG_STATES],
    /// `K`, the LQR gain: `u* = −K x̂` (N per state unit).
    pub feedback: [[T; LQG_STATES]; LQG_INPUTS],
}

impl<T: Real> LqgGains<T> {
    /// The same gains in another float type (rounded to nearest for `f32`).
    pub fn cast<U: Real>(&self) -> LqgGains<U> {
        fn rows<T: Real, U: Real, const R: usize, const C: usize>(m: &[[T; C]; R]) -> [[U; C]; R] {
            m.map(|row| row.map(|v| mr_model::real(v.to_f64().unwrap_or(f64::NAN))))
        }
        LqgGains {
            dt: mr_model::real(self.dt.to_f64().unwrap_or(f64::NAN)),
            transition_increment: rows(&self.transition_increment),
            input: rows(&self.input),
            measurement: rows(&self.measurement),
            feedthrough: rows(&self.feedthrough),
            kalman_gain: rows(&self.kalman_gain),
            feedback: rows(&self.feedback),
        }
    }

    /// The LQR demand per truck `u* = −K x` of a design state `x` (N).
    #[inline]
    pub fn demand(&self, x: &[T; LQG_STATES]) -> [T; LQG_INPUTS] {
        core::array::from_fn(|j| -dot(&self.feedback[j], x))
    }

    /// Whether every entry is finite.
    pub(crate) fn is_finite(&self) -> bool {
        fn finite<T: Real, const R: usize, const C: usize>(m: &[[T; C]; R]) -> bool {
            m.iter().flatten().all(|v| v.is_finite())
        }
        self.dt.is_finite()
            && finite(&self.transition_increment)
            && finite(&self.input)
            && finite(&self.measurement)
            && finite(&self.feedthrough)
            && finite(&self.kalman_gain)
            && finite(&self.feedback)
    }
}

#[inline(always)]
fn dot<T: Real, const K: usize>(row: &[T; K], x: &[T; K]) -> T {
    let mut sum = T::zero();
    for k in 0..K {
        sum = sum + row[k] * x[k];
    }
    sum
}

/// The estimator's memory: the estimate after the last measurement update and the truck forces
/// measured then (held over the tick since). `Default` is at rest (all zero).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LqgEstimator<T> {
    state: [T; LQG_STATES],
    previous_input: [T; LQG_INPUTS],
}

impl<T: Real> LqgEstimator<T> {
    /// One tick (module docs): the measurements `y` (a `None` contributes no innovation: the
    /// estimate coasts on the model for that signal) with the truck forces held since the last
    /// tick ([`LqgEstimator::hold`]); returns the LQR demand per truck `−K x̂_k`, N.
    #[inline]
    pub fn update(
        &mut self,
        g: &LqgGains<T>,
        y: &[Option<T>; LQG_MEASUREMENTS],
    ) -> [T; LQG_INPUTS] {
        let u = self.previous_input;
        let x = self.state;
        let predicted: [T; LQG_STATES] = core::array::from_fn(|i| {
            x[i] + dot(&g.transition_increment[i], &x) + dot(&g.input[i], &u)
        });
        let innovation: [T; LQG_MEASUREMENTS] = core::array::from_fn(|i| match y[i] {
            Some(y) => y - dot(&g.measurement[i], &predicted) - dot(&g.feedthrough[i], &u),
            None => T::zero(),
        });
        self.state = core::array::from_fn(|i| predicted[i] + dot(&g.kalman_gain[i], &innovation));
        g.demand(&self.state)
    }

    /// The truck forces (N) held from now until the next [`LqgEstimator::update`].
    #[inline]
    pub fn hold(&mut self, input: [T; LQG_INPUTS]) {
        self.previous_input = input;
    }

    /// The current estimate `x̂_k` (design-model units, [`LQG_STATES`] order).
    pub fn estimate(&self) -> &[T; LQG_STATES] {
        &self.state
    }
}
