//! The trigonometry of one joint configuration ([`Pose`]), and its cheap update for a small move.

use nalgebra::Vector2;

use crate::Real;

/// The trigonometry of one joint configuration, computed once and shared by every quantity of
/// that configuration, in the scalar `T` of the evaluation (`f64`, or dual numbers for derivatives).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose<T = f64> {
    pub(crate) s1: T,
    pub(crate) c1: T,
    pub(crate) s2: T,
    pub(crate) c2: T,
    pub(crate) s12: T,
    pub(crate) c12: T,
    /// The angles, kept in debug builds to check [`Pose::moved`] against a fresh computation.
    #[cfg(debug_assertions)]
    q: [f64; 2],
}

impl<T: Real> Pose<T> {
    /// The sines and cosines of q1, q2 and q1 + q2 (those of q1 + q2 by the angle-addition
    /// formulas, to rounding the same as computing them anew).
    pub fn new(q: &Vector2<T>) -> Self {
        let (s1, c1) = q[0].sin_cos();
        let (s2, c2) = q[1].sin_cos();
        Self::from_trig(s1, c1, s2, c2, [q[0].value(), q[1].value()])
    }

    /// The pose whose angles have these sines and cosines (`q` only for the debug check).
    #[cfg_attr(not(debug_assertions), allow(unused_variables))]
    pub(crate) fn from_trig(s1: T, c1: T, s2: T, c2: T, q: [f64; 2]) -> Self {
        Pose {
            s1,
            c1,
            s2,
            c2,
            s12: s1 * c2 + c1 * s2,
            c12: c1 * c2 - s1 * s2,
            #[cfg(debug_assertions)]
            q,
        }
    }
}

impl Pose {
    /// The pose at q + dq, from this pose at q, by the angle-addition formulas: no trigonometric
    /// call for a move of at most [`SMALL_ANGLE`] per joint (see [`sin_cos_small`]), `sincos` of
    /// dq above it. The result agrees with `Pose::new` at the rounded angles q + dq to a few units
    /// in the last place (checked in debug builds).
    ///
    /// For the pose of angles `q_new` that a caller evaluates, pass `dq = q_new - q` computed
    /// from the rounded angles: then q + dq rounds back to exactly `q_new` whenever |dq| <= |q|
    /// (the subtraction is exact by Sterbenz's lemma and the sum by Fast2Sum), so the pose is
    /// that of the very angles evaluated, not of a neighbour a rounding away.
    pub fn moved(&self, dq: &Vector2<f64>) -> Self {
        let (sd1, cd1) = sin_cos_small(dq[0]);
        let (sd2, cd2) = sin_cos_small(dq[1]);
        let moved = Self::from_trig(
            self.s1 * cd1 + self.c1 * sd1,
            self.c1 * cd1 - self.s1 * sd1,
            self.s2 * cd2 + self.c2 * sd2,
            self.c2 * cd2 - self.s2 * sd2,
            self.angles_moved(dq),
        );
        #[cfg(debug_assertions)]
        moved.check_against_fresh(self.q, dq);
        moved
    }

    #[cfg(debug_assertions)]
    fn angles_moved(&self, dq: &Vector2<f64>) -> [f64; 2] {
        [self.q[0] + dq[0], self.q[1] + dq[1]]
    }

    #[cfg(not(debug_assertions))]
    fn angles_moved(&self, _: &Vector2<f64>) -> [f64; 2] {
        [0.0; 2]
    }

    /// Debug check of [`Pose::moved`]: its sines and cosines are those of the angles q + dq to a
    /// few units in the last place of the angles (the trigonometric functions reduce a large
    /// argument only that well: at q = 1.3e5 rad, a state a fuzzed FMU state can hold, moved and
    /// fresh poses differ by 1e-11), plus what rounding q + dq itself loses (zero under the
    /// calling rule of `moved`).
    #[cfg(debug_assertions)]
    fn check_against_fresh(&self, q: [f64; 2], dq: &Vector2<f64>) {
        let fresh = Pose::new(&Vector2::new(self.q[0], self.q[1]));
        // The exact rounding error of each sum q + dq (TwoSum).
        let lost = |a: f64, b: f64| {
            let s = a + b;
            let bb = s - a;
            ((a - (s - bb)) + (b - bb)).abs()
        };
        let size = 1.0 + q[0].abs() + dq[0].abs() + q[1].abs() + dq[1].abs();
        let tolerance = 16.0 * f64::EPSILON * size + lost(q[0], dq[0]) + lost(q[1], dq[1]);
        let pairs = [
            (self.s1, fresh.s1),
            (self.c1, fresh.c1),
            (self.s2, fresh.s2),
            (self.c2, fresh.c2),
            (self.s12, fresh.s12),
            (self.c12, fresh.c12),
        ];
        // Non-finite or huge angles (a diverging state the plant is about to refuse) say nothing.
        if self
            .q
            .iter()
            .chain(q.iter())
            .all(|a| a.is_finite() && a.abs() < 1e6)
        {
            for (moved, fresh) in pairs {
                debug_assert!(
                    (moved - fresh).abs() <= tolerance,
                    "Pose::moved from {q:?} by {dq:?}: {moved} against {fresh}"
                );
            }
        }
    }
}

/// Largest |d| for which [`sin_cos_small`] uses its series: there the first omitted terms,
/// d^7/7! and d^6/6!, are below 1e-17 relative to sin d and cos d, under rounding. An RK4 stage
/// of 1e-4 s moves a joint by this much only at 39 rad/s.
pub const SMALL_ANGLE: f64 = 1.0 / 256.0;

/// sin d and cos d: by their Taylor series to d^5 and d^4 when |d| <= [`SMALL_ANGLE`] (exact to
/// rounding there and several times cheaper than a library call), else by `libm::sincos`.
#[inline]
pub fn sin_cos_small(d: f64) -> (f64, f64) {
    if d.abs() > SMALL_ANGLE {
        return libm::sincos(d);
    }
    let d2 = d * d;
    let sin = d + d * d2 * (-1.0 / 6.0 + d2 * (1.0 / 120.0));
    let cos = 1.0 + d2 * (-0.5 + d2 * (1.0 / 24.0));
    (sin, cos)
}
