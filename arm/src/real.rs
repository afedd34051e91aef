//! The scalar the dynamics are written over ([`Real`]): `f64` to simulate, forward-mode [`Dual`] numbers for exact derivatives.
//!
//! The model code is written once, generic over [`Real`]. Its `f64` instantiation performs the
//! same operations in the same order as the plain `f64` code it replaced, so it computes the same
//! bits. A [`Dual`] carries, beside the value, its derivatives along `N` directions, propagated
//! by the chain rule through every operation: evaluating the model on duals seeded with the
//! directions gives the exact directional derivatives, to rounding, with no step size to choose.
//! The sines and cosines are the `libm` crate's in both, so derivatives too are the same bits on
//! every platform.

use nalgebra::{ClosedAddAssign, ClosedMulAssign, ClosedSubAssign};
use num_traits::{One, Zero};
use std::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};

/// A real scalar of the model code: arithmetic with itself and with `f64` constants (the model's
/// parameters), the square root and the sine and cosine.
pub trait Real:
    nalgebra::Scalar
    + Copy
    + Zero
    + One
    + ClosedAddAssign
    + ClosedSubAssign
    + ClosedMulAssign
    + Neg<Output = Self>
    + Div<Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
{
    /// A constant: no derivative.
    fn constant(v: f64) -> Self;
    /// The value (a dual's real part), for the model's branches.
    fn value(&self) -> f64;
    /// (sin x, cos x).
    fn sin_cos(self) -> (Self, Self);
    /// The square root.
    fn sqrt(self) -> Self;
}

impl Real for f64 {
    #[inline]
    fn constant(v: f64) -> Self {
        v
    }
    #[inline]
    fn value(&self) -> f64 {
        *self
    }
    #[inline]
    fn sin_cos(self) -> (Self, Self) {
        libm::sincos(self)
    }
    #[inline]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
}

/// A value `re` with its derivatives `eps` along `N` directions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dual<const N: usize> {
    /// The value.
    pub re: f64,
    /// The derivatives along each direction.
    pub eps: [f64; N],
}

impl<const N: usize> Dual<N> {
    /// The value `re` with the derivatives `eps`.
    pub fn new(re: f64, eps: [f64; N]) -> Self {
        Dual { re, eps }
    }

    /// Each derivative mapped by `f`, the value `re`.
    #[inline]
    fn with(re: f64, f: impl Fn(usize) -> f64) -> Self {
        Dual {
            re,
            eps: std::array::from_fn(f),
        }
    }
}

impl<const N: usize> Real for Dual<N> {
    fn constant(v: f64) -> Self {
        Dual { re: v, eps: [0.0; N] }
    }
    fn value(&self) -> f64 {
        self.re
    }
    fn sin_cos(self) -> (Self, Self) {
        let (s, c) = libm::sincos(self.re);
        (
            Dual::with(s, |i| c * self.eps[i]),
            Dual::with(c, |i| -s * self.eps[i]),
        )
    }
    fn sqrt(self) -> Self {
        let r = self.re.sqrt();
        let d = 0.5 / r;
        Dual::with(r, |i| d * self.eps[i])
    }
}

impl<const N: usize> Add for Dual<N> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Dual::with(self.re + o.re, |i| self.eps[i] + o.eps[i])
    }
}

impl<const N: usize> Sub for Dual<N> {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        Dual::with(self.re - o.re, |i| self.eps[i] - o.eps[i])
    }
}

// The product and quotient rules use the other operations by design.
#[allow(clippy::suspicious_arithmetic_impl)]
impl<const N: usize> Mul for Dual<N> {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        Dual::with(self.re * o.re, |i| self.eps[i] * o.re + self.re * o.eps[i])
    }
}

#[allow(clippy::suspicious_arithmetic_impl)]
impl<const N: usize> Div for Dual<N> {
    type Output = Self;
    fn div(self, o: Self) -> Self {
        let re = self.re / o.re;
        Dual::with(re, |i| (self.eps[i] - re * o.eps[i]) / o.re)
    }
}

impl<const N: usize> Neg for Dual<N> {
    type Output = Self;
    fn neg(self) -> Self {
        Dual::with(-self.re, |i| -self.eps[i])
    }
}

impl<const N: usize> Add<f64> for Dual<N> {
    type Output = Self;
    fn add(self, o: f64) -> Self {
        Dual {
            re: self.re + o,
            ..self
        }
    }
}

impl<const N: usize> Sub<f64> for Dual<N> {
    type Output = Self;
    fn sub(self, o: f64) -> Self {
        Dual {
            re: self.re - o,
            ..self
        }
    }
}

impl<const N: usize> Mul<f64> for Dual<N> {
    type Output = Self;
    fn mul(self, o: f64) -> Self {
        Dual::with(self.re * o, |i| self.eps[i] * o)
    }
}

impl<const N: usize> Div<f64> for Dual<N> {
    type Output = Self;
    fn div(self, o: f64) -> Self {
        Dual::with(self.re / o, |i| self.eps[i] / o)
    }
}

impl<const N: usize> AddAssign for Dual<N> {
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}

impl<const N: usize> SubAssign for Dual<N> {
    fn sub_assign(&mut self, o: Self) {
        *self = *self - o;
    }
}

impl<const N: usize> MulAssign for Dual<N> {
    fn mul_assign(&mut self, o: Self) {
        *self = *self * o;
    }
}

impl<const N: usize> Zero for Dual<N> {
    fn zero() -> Self {
        Self::constant(0.0)
    }
    fn is_zero(&self) -> bool {
        self.re == 0.0 && self.eps.iter().all(|e| *e == 0.0)
    }
}

impl<const N: usize> One for Dual<N> {
    fn one() -> Self {
        Self::constant(1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// f(x) = sqrt(x) sin(x) / (1 + x cos(x)) - x, and f' by hand.
    fn f<T: Real>(x: T) -> T {
        let (s, c) = x.sin_cos();
        x.sqrt() * s / (x * c + 1.0) - x
    }

    fn df(x: f64) -> f64 {
        let (s, c) = x.sin_cos();
        let (num, den) = (x.sqrt() * s, 1.0 + x * c);
        let dnum = s / (2.0 * x.sqrt()) + x.sqrt() * c;
        let dden = c - x * s;
        (dnum * den - num * dden) / (den * den) - 1.0
    }

    #[test]
    fn dual_derivatives_are_the_chain_rule() {
        for k in 1..200 {
            let x = 0.037 * k as f64;
            let d = f(Dual::new(x, [1.0, 2.0]));
            assert_eq!(d.re, f(x), "the value is the f64 evaluation's bits");
            let exact = df(x);
            assert!((d.eps[0] - exact).abs() <= 1e-13 * (1.0 + exact.abs()), "x = {x}");
            assert!((d.eps[1] - 2.0 * exact).abs() <= 2e-13 * (1.0 + exact.abs()));
        }
    }

    #[test]
    fn zero_and_one_are_the_constants() {
        let x = Dual::new(1.5, [0.25]);
        assert_eq!(x + Dual::zero(), x);
        assert_eq!(x * Dual::one(), x);
        assert!(Dual::<3>::zero().is_zero() && !x.is_zero());
    }
}
