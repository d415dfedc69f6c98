//! The numbers the kinematics are written for: a plain number, a dual number or time jet
//! (num-dual's), or a time jet on SIMD lanes ([`LaneJet`](super::LaneJet)). Rotations, poses and
//! levelling are generic over [`Number`], so one formula serves the scalar solve and the batched
//! one, and gives the same bits on either.

use std::ops::{Add, Mul, Neg, Sub};

use nalgebra::{ClosedAddAssign, ClosedMulAssign, ClosedSubAssign, SimdRealField};
use num_dual::DualNum;
use num_traits::{One, Zero};

/// A number the kinematics can compute with: the field operations, products and sums with
/// plain constants, and the functions rotations and levelling take.
pub trait Number:
    Copy
    + nalgebra::Scalar
    + Zero
    + One
    + ClosedAddAssign
    + ClosedSubAssign
    + ClosedMulAssign
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + From<f64>
{
    /// Sine and cosine of an angle (rad).
    fn sin_cos(self) -> (Self, Self);
    /// Square root.
    fn sqrt(self) -> Self;
    /// `1 / self`.
    fn recip(self) -> Self;
    /// The angle (rad) of the point `(other, self)`: `atan2(self, other)`.
    fn atan2(self, other: Self) -> Self;
    /// Arcsine (rad).
    fn asin(self) -> Self;
}

impl<T> Number for T
where
    T: DualNum<Primitive = f64> + Copy + nalgebra::Scalar + ClosedAddAssign + ClosedSubAssign + ClosedMulAssign,
{
    fn sin_cos(self) -> (T, T) {
        DualNum::sin_cos(&self)
    }

    fn sqrt(self) -> T {
        DualNum::sqrt(&self)
    }

    fn recip(self) -> T {
        DualNum::recip(&self)
    }

    fn atan2(self, other: T) -> T {
        DualNum::atan2(&self, other)
    }

    fn asin(self) -> T {
        DualNum::asin(&self)
    }
}

/// Plain numbers the motion formulas compute with: one `f64`, or one per lane of a SIMD vector
/// ([`Lanes`](super::Lanes)). nalgebra's vectors and matrices of either run the same generic
/// code, so a lane's result is the `f64` result of that lane's numbers.
pub trait Value: SimdRealField<Element = f64> + Copy {}

impl<T: SimdRealField<Element = f64> + Copy> Value for T {}

/// The constant `x` in every lane (itself for a plain number).
pub fn constant<V: Value>(x: f64) -> V {
    V::splat(x)
}
