//! The argument choices both versions' Model Exchange call-sequence targets read from the input
//! alike: the count passed with an array and the time passed to SetTime. Each is read from and
//! written back to the same bytes, so the stored regression inputs of both targets keep their
//! meaning.

use crate::input::{Encoder, Input};
use crate::pools::{REALS, STEPS};

/// A count passed with an array, by its relation to the right one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Len {
    Right,
    Zero,
    OneMore,
    OneLess,
    Many,
}

impl Len {
    /// One byte: mostly the right count, else 0, one more, one less or 1000.
    pub fn decode(input: &mut Input) -> Self {
        match input.byte() % 12 {
            0 => Len::Zero,
            1 => Len::OneMore,
            2 => Len::OneLess,
            3 => Len::Many,
            _ => Len::Right,
        }
    }

    /// The byte [`Len::decode`] reads back as this choice.
    pub fn encode(self, e: &mut Encoder) {
        e.byte(match self {
            Len::Zero => 0,
            Len::OneMore => 1,
            Len::OneLess => 2,
            Len::Many => 3,
            Len::Right => 4,
        });
    }

    /// The count passed where `right` is the right one.
    pub fn of(self, right: usize) -> usize {
        match self {
            Len::Right => right,
            Len::Zero => 0,
            Len::OneMore => right + 1,
            Len::OneLess => right.saturating_sub(1),
            Len::Many => 1000,
        }
    }
}

/// SetTime's time, by its relation to the FMU's.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Time {
    /// 1e-3 s on.
    Ahead,
    /// A step of [`STEPS`] on (back, zero and non-finite among them).
    Step(f64),
    /// A value of [`REALS`], whatever the FMU's time.
    Real(f64),
}

impl Time {
    /// One byte, and a second one for a step or a value of the pools.
    pub fn decode(input: &mut Input) -> Self {
        match input.byte() % 4 {
            0 => Time::Step(input.pick(&STEPS)),
            1 => Time::Real(input.pick(&REALS)),
            _ => Time::Ahead,
        }
    }

    /// The bytes [`Time::decode`] reads back as this choice.
    pub fn encode(self, e: &mut Encoder) {
        match self {
            Time::Step(h) => e.byte(0).pick(&STEPS, h),
            Time::Real(t) => e.byte(1).pick(&REALS, t),
            Time::Ahead => e.byte(2),
        };
    }

    /// The time passed where the FMU's is `t`.
    pub fn at(self, t: f64) -> f64 {
        match self {
            Time::Ahead => t + 1e-3,
            Time::Step(h) => t + h,
            Time::Real(r) => r,
        }
    }
}
