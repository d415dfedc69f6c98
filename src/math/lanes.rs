//! Several states at once: plain numbers and time jets on the lanes of a SIMD vector, one state
//! per lane.
//!
//! [`Lanes`] is simba's portable four-lane `f64` vector (nalgebra's own SIMD scalar) or, on a
//! build for AVX-512 (`target_feature = "avx512f"`, for example `-C target-cpu=native` on such a
//! processor) or with the `eight-lanes` feature, the project's eight-lane
//! [`EightLanes`](super::eight_lanes::EightLanes), one 512-bit register there. Either way its additions,
//! products, quotients and square roots are IEEE operations lane by lane. [`LaneJet`]
//! is a time jet on such lanes, whose arithmetic is num-dual's `Dual2` chain rule written out
//! operation for operation in the same order. Its sine and cosine are the project's own
//! ([`sine_cosine`], one polynomial for all lanes, as for one number); its other transcendental
//! functions take each lane's value from `f64`'s own call. Every lane of a result is, to the
//! bit, what [`Jet`] gives for that lane's numbers (the tests below check each operation).

use std::ops::{Add, AddAssign, Mul, MulAssign, Neg, Sub, SubAssign};

use nalgebra::{SimdComplexField, SimdValue};
use num_traits::{One, Zero};
#[cfg(not(any(target_feature = "avx512f", feature = "eight-lanes")))]
use simba::simd::WideF64x4;

use super::arc_tangent::{arc_sine, arc_tangent};
use super::jet::{jet, Jet, TimeJet};
use super::number::Number;
use super::sine_cosine::sine_cosine;

/// How many states a batch evaluates at once: four, or eight on a build for AVX-512.
#[cfg(not(any(target_feature = "avx512f", feature = "eight-lanes")))]
pub const LANES: usize = 4;
/// How many states a batch evaluates at once: eight on this build for AVX-512 (or with the
/// `eight-lanes` feature), four otherwise.
#[cfg(any(target_feature = "avx512f", feature = "eight-lanes"))]
pub const LANES: usize = 8;

/// Four `f64` lanes (eight on a build for AVX-512).
#[cfg(not(any(target_feature = "avx512f", feature = "eight-lanes")))]
pub type Lanes = WideF64x4;
/// Eight `f64` lanes: one AVX-512 register, or two halves of four on a build without AVX-512
/// that asks for the `eight-lanes` feature.
#[cfg(any(target_feature = "avx512f", feature = "eight-lanes"))]
pub type Lanes = super::eight_lanes::EightLanes;

/// The lanes whose lane k is `lane(k)`, each number formed on its own and put in its place in a
/// register. Gathering them into an array in memory first and loading that as one vector (as
/// `Lanes::from(array.map(...))` compiles) makes the wide load wait until the narrow stores
/// before it have left the store buffer: measured on the AVX-512 build, that wait was the hot
/// spot of gathering each state's numbers into lanes.
#[inline(always)]
pub fn gathered(lane: impl Fn(usize) -> f64) -> Lanes {
    #[cfg(not(any(target_feature = "avx512f", feature = "eight-lanes")))]
    let lanes = [lane(0), lane(1), lane(2), lane(3)];
    #[cfg(any(target_feature = "avx512f", feature = "eight-lanes"))]
    let lanes = [lane(0), lane(1), lane(2), lane(3), lane(4), lane(5), lane(6), lane(7)];
    Lanes::from(lanes)
}

/// The lanes of `x` as an array, lane k at index k, stored once to be indexed lane by lane. Extracting lane k on its
/// own stores the whole vector again for each lane it gives (and an array of vectors mapped to
/// one lane copies the whole array first): measured on the AVX-512 build, those copies of the
/// legs' lengths were the hot spot of assembling each state's forces.
#[inline(always)]
pub fn lane_values(x: Lanes) -> [f64; LANES] {
    x.into()
}

/// Lane `k` of each of `parts` (each part's numbers lane by lane, as [`lane_values`] or
/// [`LaneJet::jets`] give them), read in place: `parts.map(|part| part[k])` would copy all of
/// `parts` first, for every lane.
#[inline(always)]
pub fn on_lane<T: Copy, const N: usize>(parts: &[[T; LANES]; N], k: usize) -> [T; N] {
    std::array::from_fn(|i| parts[i][k])
}

/// A time jet on every lane: each lane's value with its first and second time derivatives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LaneJet {
    /// The values.
    pub value: Lanes,
    /// Their first time derivatives.
    pub rate: Lanes,
    /// Their second time derivatives.
    pub acceleration: Lanes,
}

impl LaneJet {
    /// The jets whose values, rates and accelerations are the lanes of `value`, `rate` and
    /// `acceleration`.
    pub fn new(value: Lanes, rate: Lanes, acceleration: Lanes) -> LaneJet {
        LaneJet { value, rate, acceleration }
    }

    /// The jets of `jets` side by side, `jets[k]` on lane k.
    pub fn from_jets(jets: [Jet; LANES]) -> LaneJet {
        LaneJet {
            value: gathered(|k| jets[k].re),
            rate: gathered(|k| jets[k].v1),
            acceleration: gathered(|k| jets[k].v2),
        }
    }

    /// The jet of every lane, lane k at k ([`lane_values`] of each part).
    pub fn jets(&self) -> [Jet; LANES] {
        let (value, rate, acceleration) = (lane_values(self.value), lane_values(self.rate), lane_values(self.acceleration));
        std::array::from_fn(|k| jet(value[k], rate[k], acceleration[k]))
    }

    /// The chain rule of a function whose value and first two derivatives at `self.value` are
    /// `f0`, `f1` and `f2`.
    fn chain_rule(&self, f0: Lanes, f1: Lanes, f2: Lanes) -> LaneJet {
        LaneJet::new(f0, self.rate * f1, self.acceleration * f1 + self.rate * self.rate * f2)
    }

    /// The arc tangent of `self` with its value given (rad): its rate and acceleration by
    /// num-dual's formula for `atan`, operation for operation.
    fn arc_tangent_with_value(&self, value: Lanes) -> LaneJet {
        let x = self.value;
        let reciprocal = Lanes::one() / (Lanes::one() + x * x);
        let f1 = reciprocal;
        let two = Lanes::one() + Lanes::one();
        let f2 = -x * f1 * reciprocal * two;
        self.chain_rule(value, f1, f2)
    }
}

impl From<f64> for LaneJet {
    fn from(x: f64) -> LaneJet {
        LaneJet::new(Lanes::splat(x), Lanes::zero(), Lanes::zero())
    }
}

impl Add for LaneJet {
    type Output = LaneJet;
    fn add(self, other: LaneJet) -> LaneJet {
        LaneJet::new(self.value + other.value, self.rate + other.rate, self.acceleration + other.acceleration)
    }
}

impl Sub for LaneJet {
    type Output = LaneJet;
    fn sub(self, other: LaneJet) -> LaneJet {
        LaneJet::new(self.value - other.value, self.rate - other.rate, self.acceleration - other.acceleration)
    }
}

impl Mul for LaneJet {
    type Output = LaneJet;
    /// The product rule, with num-dual's order of the second derivative's four terms.
    fn mul(self, other: LaneJet) -> LaneJet {
        LaneJet::new(
            self.value * other.value,
            other.rate * self.value + self.rate * other.value,
            other.acceleration * self.value + self.rate * other.rate + other.rate * self.rate + self.acceleration * other.value,
        )
    }
}

impl std::ops::Div for LaneJet {
    type Output = LaneJet;
    /// The quotient rule, with num-dual's grouping.
    fn div(self, other: LaneJet) -> LaneJet {
        let inverse = Lanes::one() / other.value;
        let inverse_squared = inverse * inverse;
        let two = Lanes::one() + Lanes::one();
        LaneJet::new(
            self.value * inverse,
            (self.rate * other.value - other.rate * self.value) * inverse_squared,
            self.acceleration * inverse
                - (other.acceleration * self.value + self.rate * other.rate + other.rate * self.rate) * inverse_squared
                + other.rate * other.rate * (two * self.value * inverse_squared * inverse),
        )
    }
}

impl Neg for LaneJet {
    type Output = LaneJet;
    fn neg(self) -> LaneJet {
        LaneJet::new(-self.value, -self.rate, -self.acceleration)
    }
}

impl Add<f64> for LaneJet {
    type Output = LaneJet;
    fn add(mut self, other: f64) -> LaneJet {
        self.value += Lanes::splat(other);
        self
    }
}

impl Sub<f64> for LaneJet {
    type Output = LaneJet;
    fn sub(mut self, other: f64) -> LaneJet {
        self.value -= Lanes::splat(other);
        self
    }
}

impl Mul<f64> for LaneJet {
    type Output = LaneJet;
    fn mul(self, other: f64) -> LaneJet {
        let other = Lanes::splat(other);
        LaneJet::new(self.value * other, self.rate * other, self.acceleration * other)
    }
}

impl AddAssign for LaneJet {
    fn add_assign(&mut self, other: LaneJet) {
        *self = *self + other;
    }
}

impl SubAssign for LaneJet {
    fn sub_assign(&mut self, other: LaneJet) {
        *self = *self - other;
    }
}

impl MulAssign for LaneJet {
    fn mul_assign(&mut self, other: LaneJet) {
        *self = *self * other;
    }
}

impl Zero for LaneJet {
    fn zero() -> LaneJet {
        LaneJet::from(0.0)
    }

    /// Whether every lane's value is zero. A code that branched on it would take one branch for
    /// all lanes, where num-dual's jets would each take their own: the generic formulas do not
    /// branch on it; nalgebra asks it only of the constants it makes itself (which agree on every
    /// lane).
    fn is_zero(&self) -> bool {
        (0..LANES).all(|k| self.value.extract(k) == 0.0)
    }
}

impl One for LaneJet {
    fn one() -> LaneJet {
        LaneJet::from(1.0)
    }
}

impl TimeJet for LaneJet {
    type Value = Lanes;

    fn value(self) -> Lanes {
        self.value
    }

    fn rate(self) -> Lanes {
        self.rate
    }

    fn acceleration(self) -> Lanes {
        self.acceleration
    }
}

impl Number for LaneJet {
    fn sin_cos(self) -> (LaneJet, LaneJet) {
        let (s, c) = sine_cosine(self.value);
        (self.chain_rule(s, c, -s), self.chain_rule(c, -s, -c))
    }

    fn sqrt(self) -> LaneJet {
        let reciprocal = Lanes::one() / self.value;
        let half = Lanes::splat(0.5);
        let f0 = self.value.simd_sqrt();
        let f1 = f0 * reciprocal * half;
        let f2 = -f1 * reciprocal * half;
        self.chain_rule(f0, f1, f2)
    }

    fn recip(self) -> LaneJet {
        let reciprocal = Lanes::one() / self.value;
        let f0 = reciprocal;
        let f1 = -f0 * reciprocal;
        let f2 = -f1 * reciprocal * Lanes::splat(2.0);
        self.chain_rule(f0, f1, f2)
    }

    fn atan2(self, other: LaneJet) -> LaneJet {
        // num-dual's: the quotient's arc tangent with its value `atan2` of the values (whose
        // arc tangent, replaced, is not formed).
        (self / other).arc_tangent_with_value(arc_tangent(self.value, other.value))
    }

    fn asin(self) -> LaneJet {
        let x = self.value;
        let reciprocal = Lanes::one() / (Lanes::one() - x * x);
        let f1 = reciprocal.simd_sqrt();
        let f2 = x * f1 * reciprocal;
        self.chain_rule(arc_sine(x), f1, f2)
    }
}


#[cfg(test)]
mod tests {
    use super::*;

    /// Jets with values in (−1.5, 1.5) and mixed signs, from a fixed linear congruential sequence.
    fn jets(seed: u64) -> impl Iterator<Item = Jet> {
        let mut state = seed;
        std::iter::repeat_with(move || {
            let mut next = || {
                state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                ((state >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 3.0
            };
            jet(next(), next(), next())
        })
    }

    fn same(a: Jet, b: Jet) -> bool {
        a.re.to_bits() == b.re.to_bits() && a.v1.to_bits() == b.v1.to_bits() && a.v2.to_bits() == b.v2.to_bits()
    }

    #[test]
    fn every_operation_on_lanes_gives_each_lane_the_bits_of_num_duals_jet() {
        // The chain rule on lanes is num-dual's Dual2 written out: each lane must equal the
        // library's own jet of that lane's numbers, bit for bit, for every operation.
        let mut x = jets(1);
        let mut y = jets(2);
        for _ in 0..500 {
            let a: [Jet; LANES] = std::array::from_fn(|_| x.next().unwrap());
            let b: [Jet; LANES] = std::array::from_fn(|_| y.next().unwrap());
            let (la, lb) = (LaneJet::from_jets(a), LaneJet::from_jets(b));
            let unary: [(fn(LaneJet) -> LaneJet, fn(Jet) -> Jet); 7] = [
                (|j| j.sin_cos().0, |j| Number::sin_cos(j).0),
                (|j| j.sin_cos().1, |j| Number::sin_cos(j).1),
                (|j| Number::sqrt(j * j + 0.25), |j| Number::sqrt(j * j + 0.25)),
                (|j| Number::recip(j), |j| Number::recip(j)),
                (|j| Number::asin(j * 0.6), |j| Number::asin(j * 0.6)),
                (|j| -j - 0.5, |j| -j - 0.5),
                (|j| j * 1.7 + 0.3, |j| j * 1.7 + 0.3),
            ];
            for (on_lanes, scalar) in unary {
                let result = on_lanes(la);
                assert!((0..LANES).all(|k| same(result.jets()[k], scalar(a[k]))));
            }
            let binary: [(fn(LaneJet, LaneJet) -> LaneJet, fn(Jet, Jet) -> Jet); 5] = [
                (|p, q| p * q, |p, q| p * q),
                (|p, q| p / q, |p, q| p / q),
                (|p, q| p + q - p * q, |p, q| p + q - p * q),
                (|p, q| Number::atan2(p, q), |p, q| Number::atan2(p, q)),
                (|mut p, q| { p *= q; p += q; p -= q * q; p }, |mut p, q| { p *= q; p += q; p -= q * q; p }),
            ];
            for (on_lanes, scalar) in binary {
                let result = on_lanes(la, lb);
                assert!((0..LANES).all(|k| same(result.jets()[k], scalar(a[k], b[k]))));
            }
        }
    }

    #[test]
    fn a_matrix_of_jets_on_lanes_multiplies_as_each_lanes_own_matrix() {
        // nalgebra's products and dot products run the same generic code on both scalars.
        let mut x = jets(3);
        let entries: [[Jet; LANES]; 12] = std::array::from_fn(|_| std::array::from_fn(|_| x.next().unwrap()));
        let matrix = nalgebra::Matrix3::from_fn(|i, j| LaneJet::from_jets(entries[3 * i + j]));
        let vector = nalgebra::Vector3::from_fn(|i, _| LaneJet::from_jets(entries[9 + i]));
        let (product, dot) = (matrix.transpose() * vector, vector.dot(&vector));
        for k in 0..LANES {
            let m = nalgebra::Matrix3::from_fn(|i, j| entries[3 * i + j][k]);
            let v = nalgebra::Vector3::from_fn(|i, _| entries[9 + i][k]);
            let (p, d) = (m.transpose() * v, v.dot(&v));
            assert!((0..3).all(|i| same(product[i].jets()[k], p[i])));
            assert!(same(dot.jets()[k], d));
        }
    }

    #[test]
    fn the_sine_and_cosine_of_each_lane_are_the_scalar_ones_to_the_bit() {
        // Random angles in (−40, 40) rad, with special ones at changing places: zeros, not
        // finite, beyond the reduced range (which goes to the C library), tiny.
        // Then angles within (−0.9, 0.9) rad, so that some groups are all small enough for
        // the short way without reduction, and others mix the two ways.
        let specials = [0.0, -0.0, f64::NAN, f64::INFINITY, -1e22, super::super::sine_cosine::LARGEST_REDUCED, 1e-300, std::f64::consts::FRAC_PI_4, 0.78, -0.780_000_000_000_000_1];
        let mut random = jets(5).take(40_000).map(|j| j.re * 27.0).chain(jets(6).map(|j| j.re * 0.6));
        let mut special = specials.iter().cycle();
        for group in 0..40_000 {
            let angles: [f64; LANES] = std::array::from_fn(|k| {
                if (group + k) % 7 == 0 { *special.next().unwrap() } else { random.next().unwrap() }
            });
            let (sine, cosine) = sine_cosine(Lanes::from(angles));
            for (k, &x) in angles.iter().enumerate() {
                let (s, c) = sine_cosine(x);
                assert_eq!((sine.extract(k).to_bits(), cosine.extract(k).to_bits()), (s.to_bits(), c.to_bits()), "{x:e}");
            }
        }
    }

    #[test]
    fn the_arc_tangent_and_arc_sine_of_each_lane_are_the_scalar_ones_to_the_bit() {
        // Random points and numbers in (−3, 3), with special ones at changing places: zeros,
        // not finite, beyond and below the range handled (which go to the C library), the arc
        // sine's ends and beyond. Then numbers within (−0.5, 0.5), so that some groups take the
        // arc sine's series alone and others mix it with the arc tangent's way.
        let specials = [0.0, -0.0, f64::NAN, f64::INFINITY, -1e200, 1e-200, 1.0, -1.0, 0.5, -0.500_000_000_000_000_1, 1.5];
        let mut random = jets(7).take(40_000).map(|j| j.re * 2.0).chain(jets(8).map(|j| j.re * 0.33));
        let mut special = specials.iter().cycle();
        for group in 0..40_000 {
            let mut number = |k: usize| if (group + k) % 7 == 0 { *special.next().unwrap() } else { random.next().unwrap() };
            let y: [f64; LANES] = std::array::from_fn(&mut number);
            let x: [f64; LANES] = std::array::from_fn(|k| number(k + 3));
            let (angle, sine) = (arc_tangent(Lanes::from(y), Lanes::from(x)), arc_sine(Lanes::from(y)));
            for k in 0..LANES {
                assert_eq!(angle.extract(k).to_bits(), arc_tangent(y[k], x[k]).to_bits(), "({:e}, {:e})", y[k], x[k]);
                assert_eq!(sine.extract(k).to_bits(), arc_sine(y[k]).to_bits(), "asin {:e}", y[k]);
            }
        }
    }
}
