//! The numbers the kinematics are written for: a plain number, a dual number or time jet
//! (num-dual's), or a time jet on SIMD lanes ([`LaneJet`](super::LaneJet)). Rotations, poses and
//! levelling are generic over [`Number`], so one formula serves the scalar solve and the batched
//! one, and gives the same bits on either.

use std::ops::{Add, Mul, Neg, Sub};

use nalgebra::{ClosedAddAssign, ClosedMulAssign, ClosedSubAssign};
use num_dual::{Dual2_64, Dual64, DualNum};
use num_traits::{One, Zero};

use super::arc_tangent::{arc_sine, arc_tangent};
use super::sine_cosine::sine_cosine;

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
    /// Sine and cosine of an angle (rad), by [`sine_cosine`] on every kind of number.
    fn sin_cos(self) -> (Self, Self);
    /// Square root.
    fn sqrt(self) -> Self;
    /// `1 / self`.
    fn recip(self) -> Self;
    /// The angle (rad) of the point `(other, self)`: `atan2(self, other)`, by [`arc_tangent`].
    fn atan2(self, other: Self) -> Self;
    /// Arcsine (rad), by [`arc_sine`].
    fn asin(self) -> Self;
}

/// The numbers num-dual differentiates that the kinematics use: a plain number, a dual number
/// (first derivatives, for Jacobians) and a time jet ([`Jet`](super::Jet)). Each applies a
/// function through its own chain rule, as num-dual does, so that the sine and cosine can be the
/// project's own ([`sine_cosine`]) on every one of them.
pub trait Differentiated: DualNum<Primitive = f64> + Copy + nalgebra::Scalar + ClosedAddAssign + ClosedSubAssign + ClosedMulAssign {
    /// The plain value.
    fn value(&self) -> f64;
    /// A function of the number, from its value `f0` and first two derivatives `f1`, `f2` at
    /// [`Differentiated::value`]: num-dual's chain rule for the type, operation for operation.
    fn chain_rule(&self, f0: f64, f1: f64, f2: f64) -> Self;
}

impl Differentiated for f64 {
    fn value(&self) -> f64 {
        *self
    }

    fn chain_rule(&self, f0: f64, _: f64, _: f64) -> f64 {
        f0
    }
}

impl Differentiated for Dual64 {
    fn value(&self) -> f64 {
        self.re
    }

    fn chain_rule(&self, f0: f64, f1: f64, _: f64) -> Dual64 {
        Dual64::new(f0, self.eps * f1)
    }
}

impl Differentiated for Dual2_64 {
    fn value(&self) -> f64 {
        self.re
    }

    fn chain_rule(&self, f0: f64, f1: f64, f2: f64) -> Dual2_64 {
        Dual2_64::new(f0, self.v1 * f1, self.v2 * f1 + self.v1 * self.v1 * f2)
    }
}

impl<T: Differentiated> Number for T {
    fn sin_cos(self) -> (T, T) {
        let (s, c) = sine_cosine(self.value());
        (self.chain_rule(s, c, -s), self.chain_rule(c, -s, -c))
    }

    fn sqrt(self) -> T {
        DualNum::sqrt(&self)
    }

    fn recip(self) -> T {
        DualNum::recip(&self)
    }

    fn atan2(self, other: T) -> T {
        // num-dual's: the arc tangent of the quotient, its value replaced by `atan2` of the
        // values (here the project's); without the arc tangent whose value is replaced.
        let quotient = self / other;
        let q = quotient.value();
        let reciprocal = (1.0 + q * q).recip();
        let two = 1.0 + 1.0;
        quotient.chain_rule(arc_tangent(self.value(), other.value()), reciprocal, -q * reciprocal * reciprocal * two)
    }

    fn asin(self) -> T {
        // num-dual's derivatives, operation for operation, with the project's arc sine.
        let x = self.value();
        let reciprocal = (1.0 - x * x).recip();
        let f1 = reciprocal.sqrt();
        self.chain_rule(arc_sine(x), f1, x * f1 * reciprocal)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sine_and_cosine_of_dual_numbers_and_jets_follow_num_duals_chain_rule() {
        // Wherever the project's sine and cosine equal the C library's, every kind of number
        // must give num-dual's own result to the bit: the chain rule is num-dual's, per type.
        let mut checked = 0;
        for k in 0..4_000 {
            let x = (k as f64 * 0.754_877_666_246_692_7).fract() * 8.0 - 4.0;
            if sine_cosine(x) != x.sin_cos() {
                continue;
            }
            let (rate, acceleration) = (0.3 + x * 0.1, -1.7 + x * x);
            let dual = Dual64::new(x, rate);
            let jet = Dual2_64::new(x, rate, acceleration);
            let bits = |d: Dual64| (d.re.to_bits(), d.eps.to_bits());
            let jet_bits = |j: Dual2_64| (j.re.to_bits(), j.v1.to_bits(), j.v2.to_bits());
            let (ours, theirs) = (Number::sin_cos(dual), DualNum::sin_cos(&dual));
            assert_eq!((bits(ours.0), bits(ours.1)), (bits(theirs.0), bits(theirs.1)), "{x}");
            let (ours, theirs) = (Number::sin_cos(jet), DualNum::sin_cos(&jet));
            assert_eq!((jet_bits(ours.0), jet_bits(ours.1)), (jet_bits(theirs.0), jet_bits(theirs.1)), "{x}");
            assert_eq!(Number::sin_cos(x), x.sin_cos());
            checked += 1;
        }
        assert!(checked > 3_000, "only {checked} angles where the two sines agree");
    }

    #[test]
    fn the_arc_tangent_and_arc_sine_of_dual_numbers_and_jets_are_num_duals_to_the_bit() {
        // Wherever the project's arc tangent (arc sine) equals the C library's, num-dual's own
        // result to the bit: the derivatives are num-dual's, operation for operation.
        let jet_bits = |j: Dual2_64| (j.re.to_bits(), j.v1.to_bits(), j.v2.to_bits());
        let dual_bits = |d: Dual64| (d.re.to_bits(), d.eps.to_bits());
        let (mut tangents, mut sines) = (0, 0);
        for k in 0..2_000 {
            let y = (k as f64 * 0.754_877_666_246_692_7).fract() * 4.0 - 2.0;
            let x = (k as f64 * 0.569_840_290_998_053_3).fract() * 4.0 - 2.0;
            if arc_tangent(y, x) == y.atan2(x) {
                let (y_jet, x_jet) = (Dual2_64::new(y, 0.3 - y, 1.1 * x), Dual2_64::new(x, 0.7 + y * x, -0.4));
                assert_eq!(jet_bits(Number::atan2(y_jet, x_jet)), jet_bits(DualNum::atan2(&y_jet, x_jet)), "({y}, {x})");
                let (y_dual, x_dual) = (Dual64::new(y, 0.3 - y), Dual64::new(x, 0.7 + y * x));
                assert_eq!(dual_bits(Number::atan2(y_dual, x_dual)), dual_bits(DualNum::atan2(&y_dual, x_dual)), "({y}, {x})");
                assert_eq!(Number::atan2(y, x).to_bits(), y.atan2(x).to_bits());
                tangents += 1;
            }
            let s = 0.5 * y;
            if arc_sine(s) == s.asin() {
                let jet = Dual2_64::new(s, 0.3 - x, 1.1 * x);
                assert_eq!(jet_bits(Number::asin(jet)), jet_bits(DualNum::asin(&jet)), "asin {s}");
                let dual = Dual64::new(s, 0.7 + y * x);
                assert_eq!(dual_bits(Number::asin(dual)), dual_bits(DualNum::asin(&dual)), "asin {s}");
                assert_eq!(Number::asin(s).to_bits(), s.asin().to_bits());
                sines += 1;
            }
        }
        assert!(tangents > 1_900 && sines > 1_900, "only {tangents} arc tangents and {sines} arc sines where the C library's agree");
    }
}
