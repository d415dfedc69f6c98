//! Eight `f64` lanes as one SIMD scalar of nalgebra's: what the batched solve runs on when it is
//! built for AVX-512 (or with the `eight-lanes` feature).
//!
//! simba, nalgebra's SIMD layer, has four-lane `f64` vectors on `wide` (`WideF64x4`), but none of
//! eight: its `AutoF64x8` is an array whose loops the compiler does not vectorise. [`EightLanes`]
//! wraps `wide`'s `f64x8`, which an AVX-512 build holds in one 512-bit register (and any other
//! build in two halves of four), and gives it simba's `SimdRealField` family, so that nalgebra's
//! vectors and matrices, the time jets on lanes and the generated dynamics take it as they take
//! `WideF64x4`.
//!
//! Additions, subtractions, products, quotients, square roots, negation, absolute values,
//! `copysign`, comparisons and (on a build with them) fused multiply-adds are IEEE operations
//! lane by lane, so a lane's result is to the bit the `f64` result for that lane's numbers.
//! Every other function (the transcendental ones, `hypot`, `max`, `min`, `clamp`, the signs,
//! `sinc` ...) applies the same trait's method for `f64` to each lane: the solve takes none of
//! them on its hot path (its sines and cosines are [`sine_cosine`](super::sine_cosine), its arc
//! tangents and arc sines [`arc_tangent`](super::arc_tangent) and
//! [`arc_sine`](super::arc_sine)), so they are there for completeness and exact, not fast. The
//! tests below compare every operation with `f64`'s, lane by lane and bit for bit.
//!
//! On a build for AVX-512 `wide` holds the eight lanes in one register and its masks use
//! AVX512DQ's instructions as well as AVX512F's: every processor with AVX-512 since Skylake-SP
//! has both, and `-C target-cpu=x86-64-v4` asks for both.

use std::fmt;
use std::ops::{
    Add, AddAssign, BitAnd, BitOr, BitXor, Div, DivAssign, Mul, MulAssign, Neg, Not, Rem, RemAssign, Sub, SubAssign,
};

use nalgebra::{SimdBool, SimdComplexField, SimdPartialOrd, SimdRealField, SimdValue};
use num_traits::{Num, One, Zero};
use simba::scalar::{Field, SubsetOf};
use simba::simd::{PrimitiveSimdValue, SimdSigned};
use wide::f64x8;

/// How many lanes an [`EightLanes`] has.
const WIDTH: usize = 8;

/// Eight `f64` numbers side by side, one per lane.
#[derive(Clone, Copy)]
#[repr(transparent)]
pub struct EightLanes(f64x8);

/// A truth value per lane of [`EightLanes`]: each lane all ones (true) or all zeros (false), as
/// the comparisons give them.
#[derive(Clone, Copy)]
#[repr(transparent)]
pub struct EightLaneMask(f64x8);

impl EightLanes {
    /// The lanes as an array, lane k at index k.
    #[inline(always)]
    pub fn to_array(self) -> [f64; WIDTH] {
        self.0.to_array()
    }

    /// `f` of each lane's number.
    #[inline(always)]
    fn by_lane(self, f: impl Fn(f64) -> f64) -> Self {
        Self::from(self.to_array().map(f))
    }

    /// `f` of each lane's pair of numbers, `self`'s first.
    #[inline(always)]
    fn by_lane_pair(self, other: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        let (a, b) = (self.to_array(), other.to_array());
        Self::from(std::array::from_fn::<f64, WIDTH, _>(|k| f(a[k], b[k])))
    }
}

impl EightLaneMask {
    /// The lanes' truth values, lane k at index k.
    #[inline(always)]
    pub fn to_array(self) -> [bool; WIDTH] {
        let bits = self.0.to_bitmask();
        std::array::from_fn(|k| bits & (1 << k) != 0)
    }
}

impl From<[f64; WIDTH]> for EightLanes {
    #[inline(always)]
    fn from(lanes: [f64; WIDTH]) -> Self {
        EightLanes(f64x8::new(lanes))
    }
}

impl From<EightLanes> for [f64; WIDTH] {
    #[inline(always)]
    fn from(lanes: EightLanes) -> Self {
        lanes.to_array()
    }
}

impl From<[bool; WIDTH]> for EightLaneMask {
    #[inline(always)]
    fn from(lanes: [bool; WIDTH]) -> Self {
        EightLaneMask(f64x8::new(lanes.map(|lane| if lane { f64::from_bits(u64::MAX) } else { 0.0 })))
    }
}

impl fmt::Debug for EightLanes {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_tuple("EightLanes").field(&self.to_array()).finish()
    }
}

impl fmt::Debug for EightLaneMask {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_tuple("EightLaneMask").field(&self.to_array()).finish()
    }
}

/// Equal when every lane is (IEEE equality: a NaN lane is never equal).
impl PartialEq for EightLanes {
    #[inline(always)]
    fn eq(&self, other: &Self) -> bool {
        self.simd_eq(*other).all()
    }
}

impl PartialEq for EightLaneMask {
    #[inline(always)]
    fn eq(&self, other: &Self) -> bool {
        self.0.to_bitmask() == other.0.to_bitmask()
    }
}

impl SimdValue for EightLanes {
    const LANES: usize = WIDTH;
    type Element = f64;
    type SimdBool = EightLaneMask;

    #[inline(always)]
    fn splat(value: f64) -> Self {
        EightLanes(f64x8::splat(value))
    }

    #[inline(always)]
    fn extract(&self, i: usize) -> f64 {
        self.to_array()[i]
    }

    #[inline(always)]
    unsafe fn extract_unchecked(&self, i: usize) -> f64 {
        // SAFETY: the caller promises i < 8.
        unsafe { *self.to_array().get_unchecked(i) }
    }

    #[inline(always)]
    fn replace(&mut self, i: usize, value: f64) {
        let mut lanes = self.to_array();
        lanes[i] = value;
        *self = Self::from(lanes);
    }

    #[inline(always)]
    unsafe fn replace_unchecked(&mut self, i: usize, value: f64) {
        let mut lanes = self.to_array();
        // SAFETY: the caller promises i < 8.
        unsafe { *lanes.get_unchecked_mut(i) = value };
        *self = Self::from(lanes);
    }

    /// `self` in the lanes where `condition` holds, `other` in the rest.
    #[inline(always)]
    fn select(self, condition: EightLaneMask, other: Self) -> Self {
        EightLanes(condition.0.bitselect(self.0, other.0))
    }
}

impl SimdValue for EightLaneMask {
    const LANES: usize = WIDTH;
    type Element = bool;
    type SimdBool = Self;

    #[inline(always)]
    fn splat(value: bool) -> Self {
        Self::from([value; WIDTH])
    }

    #[inline(always)]
    fn extract(&self, i: usize) -> bool {
        self.to_array()[i]
    }

    #[inline(always)]
    unsafe fn extract_unchecked(&self, i: usize) -> bool {
        self.extract(i)
    }

    #[inline(always)]
    fn replace(&mut self, i: usize, value: bool) {
        let mut lanes = self.to_array();
        lanes[i] = value;
        *self = Self::from(lanes);
    }

    #[inline(always)]
    unsafe fn replace_unchecked(&mut self, i: usize, value: bool) {
        self.replace(i, value)
    }

    #[inline(always)]
    fn select(self, condition: Self, other: Self) -> Self {
        EightLaneMask(condition.0.bitselect(self.0, other.0))
    }
}

impl PrimitiveSimdValue for EightLanes {}
impl PrimitiveSimdValue for EightLaneMask {}

impl Not for EightLaneMask {
    type Output = Self;
    #[inline(always)]
    fn not(self) -> Self {
        EightLaneMask(!self.0)
    }
}

impl BitAnd for EightLaneMask {
    type Output = Self;
    #[inline(always)]
    fn bitand(self, other: Self) -> Self {
        EightLaneMask(self.0 & other.0)
    }
}

impl BitOr for EightLaneMask {
    type Output = Self;
    #[inline(always)]
    fn bitor(self, other: Self) -> Self {
        EightLaneMask(self.0 | other.0)
    }
}

impl BitXor for EightLaneMask {
    type Output = Self;
    #[inline(always)]
    fn bitxor(self, other: Self) -> Self {
        EightLaneMask(self.0 ^ other.0)
    }
}

impl SimdBool for EightLaneMask {
    #[inline(always)]
    fn bitmask(self) -> u64 {
        u64::from(self.0.to_bitmask())
    }

    /// Whether every lane is true (as `all`).
    #[inline(always)]
    fn and(self) -> bool {
        self.all()
    }

    /// Whether any lane is true (as `any`).
    #[inline(always)]
    fn or(self) -> bool {
        self.any()
    }

    /// Whether an odd number of lanes are true.
    #[inline(always)]
    fn xor(self) -> bool {
        self.0.to_bitmask().count_ones() % 2 == 1
    }

    #[inline(always)]
    fn all(self) -> bool {
        self.0.all()
    }

    #[inline(always)]
    fn any(self) -> bool {
        self.0.any()
    }

    #[inline(always)]
    fn none(self) -> bool {
        !self.0.any()
    }

    #[inline(always)]
    fn if_else<Result: SimdValue<SimdBool = Self>>(self, if_value: impl FnOnce() -> Result, else_value: impl FnOnce() -> Result) -> Result {
        if_value().select(self, else_value())
    }

    #[inline(always)]
    fn if_else2<Result: SimdValue<SimdBool = Self>>(
        self,
        if_value: impl FnOnce() -> Result,
        else_if: (impl FnOnce() -> Self, impl FnOnce() -> Result),
        else_value: impl FnOnce() -> Result,
    ) -> Result {
        let (first, second) = (if_value(), else_if.1());
        first.select(self, second.select(else_if.0(), else_value()))
    }

    #[inline(always)]
    fn if_else3<Result: SimdValue<SimdBool = Self>>(
        self,
        if_value: impl FnOnce() -> Result,
        else_if: (impl FnOnce() -> Self, impl FnOnce() -> Result),
        else_else_if: (impl FnOnce() -> Self, impl FnOnce() -> Result),
        else_value: impl FnOnce() -> Result,
    ) -> Result {
        let (first, second, third) = (if_value(), else_if.1(), else_else_if.1());
        first.select(self, second.select(else_if.0(), third.select(else_else_if.0(), else_value())))
    }
}

/// The IEEE operations, lane by lane.
macro_rules! lane_arithmetic {
    ($($operator:ident $method:ident $assign:ident $assign_method:ident),*) => {$(
        impl $operator for EightLanes {
            type Output = Self;
            #[inline(always)]
            fn $method(self, other: Self) -> Self {
                EightLanes(self.0.$method(other.0))
            }
        }

        impl $assign for EightLanes {
            #[inline(always)]
            fn $assign_method(&mut self, other: Self) {
                *self = self.$method(other);
            }
        }
    )*};
}

lane_arithmetic!(Add add AddAssign add_assign, Sub sub SubAssign sub_assign, Mul mul MulAssign mul_assign, Div div DivAssign div_assign);

/// `f64`'s remainder, lane by lane.
impl Rem for EightLanes {
    type Output = Self;
    #[inline(always)]
    fn rem(self, other: Self) -> Self {
        self.by_lane_pair(other, |a, b| a % b)
    }
}

impl RemAssign for EightLanes {
    #[inline(always)]
    fn rem_assign(&mut self, other: Self) {
        *self = *self % other;
    }
}

impl Neg for EightLanes {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        EightLanes(-self.0)
    }
}

impl Zero for EightLanes {
    #[inline(always)]
    fn zero() -> Self {
        Self::splat(0.0)
    }

    #[inline(always)]
    fn is_zero(&self) -> bool {
        *self == Self::zero()
    }
}

impl One for EightLanes {
    #[inline(always)]
    fn one() -> Self {
        Self::splat(1.0)
    }
}

/// A number's text read as `f64` does, in every lane.
impl Num for EightLanes {
    type FromStrRadixErr = <f64 as Num>::FromStrRadixErr;

    fn from_str_radix(text: &str, radix: u32) -> Result<Self, Self::FromStrRadixErr> {
        f64::from_str_radix(text, radix).map(Self::splat)
    }
}

impl Field for EightLanes {}

impl SubsetOf<EightLanes> for EightLanes {
    #[inline(always)]
    fn to_superset(&self) -> Self {
        *self
    }

    #[inline(always)]
    fn from_superset_unchecked(element: &Self) -> Self {
        *element
    }

    #[inline(always)]
    fn is_in_subset(_: &Self) -> bool {
        true
    }
}

/// A plain number as eight lanes (each lane the number), and back when every lane is the same.
macro_rules! subset_of_lanes {
    ($($plain:ty),*) => {$(
        impl SubsetOf<EightLanes> for $plain {
            #[inline(always)]
            fn to_superset(&self) -> EightLanes {
                EightLanes::splat(SubsetOf::<f64>::to_superset(self))
            }

            #[inline(always)]
            fn from_superset_unchecked(element: &EightLanes) -> $plain {
                <$plain as SubsetOf<f64>>::from_superset_unchecked(&element.extract(0))
            }

            #[inline(always)]
            fn is_in_subset(element: &EightLanes) -> bool {
                let first = element.extract(0);
                <$plain as SubsetOf<f64>>::is_in_subset(&first) && element.to_array().iter().all(|&lane| lane == first)
            }
        }
    )*};
}

subset_of_lanes!(f32, f64, u8, u16, u32, u64, usize, i8, i16, i32, i64, isize);

/// IEEE comparisons lane by lane, `wide`'s own of the same name.
macro_rules! lane_comparisons {
    ($($name:ident),*) => {$(
        #[inline(always)]
        fn $name(self, other: Self) -> EightLaneMask {
            EightLaneMask(f64x8::$name(self.0, other.0))
        }
    )*};
}

impl SimdPartialOrd for EightLanes {
    lane_comparisons!(simd_gt, simd_lt, simd_ge, simd_le, simd_eq, simd_ne);

    /// `f64`'s `simd_max` lane by lane (`self` where `self >= other`, else `other`).
    #[inline(always)]
    fn simd_max(self, other: Self) -> Self {
        self.by_lane_pair(other, <f64 as SimdPartialOrd>::simd_max)
    }

    /// `f64`'s `simd_min` lane by lane (`self` where `self <= other`, else `other`).
    #[inline(always)]
    fn simd_min(self, other: Self) -> Self {
        self.by_lane_pair(other, <f64 as SimdPartialOrd>::simd_min)
    }

    /// `f64`'s `simd_clamp` lane by lane.
    #[inline(always)]
    fn simd_clamp(self, min: Self, max: Self) -> Self {
        let (x, low, high) = (self.to_array(), min.to_array(), max.to_array());
        Self::from(std::array::from_fn::<f64, WIDTH, _>(|k| x[k].simd_clamp(low[k], high[k])))
    }

    /// The lanes' `simd_min`, from lane 0 on.
    #[inline(always)]
    fn simd_horizontal_min(self) -> f64 {
        self.to_array().into_iter().reduce(<f64 as SimdPartialOrd>::simd_min).expect("eight lanes")
    }

    /// The lanes' `simd_max`, from lane 0 on.
    #[inline(always)]
    fn simd_horizontal_max(self) -> f64 {
        self.to_array().into_iter().reduce(<f64 as SimdPartialOrd>::simd_max).expect("eight lanes")
    }
}

impl SimdSigned for EightLanes {
    #[inline(always)]
    fn simd_abs(&self) -> Self {
        EightLanes(self.0.abs())
    }

    #[inline(always)]
    fn simd_abs_sub(&self, other: &Self) -> Self {
        self.by_lane_pair(*other, |a, b| SimdSigned::simd_abs_sub(&a, &b))
    }

    #[inline(always)]
    fn simd_signum(&self) -> Self {
        self.by_lane(|x| SimdSigned::simd_signum(&x))
    }

    /// `f64`'s `is_simd_positive` lane by lane: true for +0 and +∞ too.
    #[inline(always)]
    fn is_simd_positive(&self) -> EightLaneMask {
        EightLaneMask::from(self.to_array().map(|x| x.is_simd_positive()))
    }

    /// `f64`'s `is_simd_negative` lane by lane: true for −0 and −∞ too.
    #[inline(always)]
    fn is_simd_negative(&self) -> EightLaneMask {
        EightLaneMask::from(self.to_array().map(|x| x.is_simd_negative()))
    }
}

/// Methods of one number that apply `f64`'s own to each lane.
macro_rules! by_lane_functions {
    ($($name:ident),* $(,)?) => {$(
        #[inline(always)]
        fn $name(self) -> Self {
            self.by_lane(<f64 as SimdComplexField>::$name)
        }
    )*};
}

/// Constants of `std::f64::consts`, in every lane.
macro_rules! lane_constants {
    ($($name:ident => $value:expr),* $(,)?) => {$(
        #[inline(always)]
        fn $name() -> Self {
            Self::splat($value)
        }
    )*};
}

impl SimdRealField for EightLanes {
    #[inline(always)]
    fn simd_copysign(self, sign: Self) -> Self {
        // `sign`'s sign bit with `self`'s other bits, as `f64::copysign` does.
        let sign_bit = f64x8::splat(-0.0);
        EightLanes((sign.0 & sign_bit) | (self.0 & !sign_bit))
    }

    #[inline(always)]
    fn simd_atan2(self, other: Self) -> Self {
        self.by_lane_pair(other, <f64 as SimdRealField>::simd_atan2)
    }

    lane_constants!(
        simd_default_epsilon => f64::EPSILON,
        simd_pi => std::f64::consts::PI,
        simd_two_pi => std::f64::consts::TAU,
        simd_frac_pi_2 => std::f64::consts::FRAC_PI_2,
        simd_frac_pi_3 => std::f64::consts::FRAC_PI_3,
        simd_frac_pi_4 => std::f64::consts::FRAC_PI_4,
        simd_frac_pi_6 => std::f64::consts::FRAC_PI_6,
        simd_frac_pi_8 => std::f64::consts::FRAC_PI_8,
        simd_frac_1_pi => std::f64::consts::FRAC_1_PI,
        simd_frac_2_pi => std::f64::consts::FRAC_2_PI,
        simd_frac_2_sqrt_pi => std::f64::consts::FRAC_2_SQRT_PI,
        simd_e => std::f64::consts::E,
        simd_log2_e => std::f64::consts::LOG2_E,
        simd_log10_e => std::f64::consts::LOG10_E,
        simd_ln_2 => std::f64::consts::LN_2,
        simd_ln_10 => std::f64::consts::LN_10,
    );
}

/// A real number's complex-field operations: its real part is itself, its imaginary part zero.
impl SimdComplexField for EightLanes {
    type SimdRealField = Self;

    #[inline(always)]
    fn from_simd_real(real: Self) -> Self {
        real
    }

    #[inline(always)]
    fn simd_real(self) -> Self {
        self
    }

    #[inline(always)]
    fn simd_imaginary(self) -> Self {
        Self::zero()
    }

    #[inline(always)]
    fn simd_modulus(self) -> Self {
        SimdSigned::simd_abs(&self)
    }

    #[inline(always)]
    fn simd_modulus_squared(self) -> Self {
        self * self
    }

    #[inline(always)]
    fn simd_argument(self) -> Self {
        self.by_lane(<f64 as SimdComplexField>::simd_argument)
    }

    #[inline(always)]
    fn simd_norm1(self) -> Self {
        SimdSigned::simd_abs(&self)
    }

    #[inline(always)]
    fn simd_scale(self, factor: Self) -> Self {
        self * factor
    }

    #[inline(always)]
    fn simd_unscale(self, factor: Self) -> Self {
        self / factor
    }

    /// `self·a + b` with one rounding, as `f64`'s `simd_mul_add`: `wide`'s fused multiply-add
    /// on a build that has them (on others `wide` rounds twice), else `f64`'s lane by lane.
    #[inline(always)]
    fn simd_mul_add(self, a: Self, b: Self) -> Self {
        if cfg!(target_feature = "fma") {
            return EightLanes(self.0.mul_add(a.0, b.0));
        }
        let (x, a, b) = (self.to_array(), a.to_array(), b.to_array());
        Self::from(std::array::from_fn::<f64, WIDTH, _>(|k| x[k].simd_mul_add(a[k], b[k])))
    }

    #[inline(always)]
    fn simd_abs(self) -> Self {
        SimdSigned::simd_abs(&self)
    }

    #[inline(always)]
    fn simd_hypot(self, other: Self) -> Self {
        self.by_lane_pair(other, <f64 as SimdComplexField>::simd_hypot)
    }

    #[inline(always)]
    fn simd_recip(self) -> Self {
        Self::one() / self
    }

    #[inline(always)]
    fn simd_conjugate(self) -> Self {
        self
    }

    #[inline(always)]
    fn simd_sin_cos(self) -> (Self, Self) {
        let pairs = self.to_array().map(<f64 as SimdComplexField>::simd_sin_cos);
        (Self::from(pairs.map(|pair| pair.0)), Self::from(pairs.map(|pair| pair.1)))
    }

    /// `f64`'s `simd_to_exp` lane by lane: each lane's modulus and its sign (1 for ±0).
    #[inline(always)]
    fn simd_to_exp(self) -> (Self, Self) {
        let pairs = self.to_array().map(<f64 as SimdComplexField>::simd_to_exp);
        (Self::from(pairs.map(|pair| pair.0)), Self::from(pairs.map(|pair| pair.1)))
    }

    #[inline(always)]
    fn simd_to_polar(self) -> (Self, Self) {
        (self.simd_modulus(), self.simd_argument())
    }

    /// The IEEE square root, lane by lane.
    #[inline(always)]
    fn simd_sqrt(self) -> Self {
        EightLanes(self.0.sqrt())
    }

    #[inline(always)]
    fn simd_log(self, base: Self) -> Self {
        self.by_lane_pair(base, <f64 as SimdComplexField>::simd_log)
    }

    #[inline(always)]
    fn simd_powi(self, n: i32) -> Self {
        self.by_lane(|x| x.simd_powi(n))
    }

    #[inline(always)]
    fn simd_powf(self, n: Self) -> Self {
        self.by_lane_pair(n, <f64 as SimdComplexField>::simd_powf)
    }

    #[inline(always)]
    fn simd_powc(self, n: Self) -> Self {
        self.by_lane_pair(n, <f64 as SimdComplexField>::simd_powc)
    }

    #[inline(always)]
    fn simd_horizontal_sum(self) -> f64 {
        self.to_array().into_iter().sum()
    }

    #[inline(always)]
    fn simd_horizontal_product(self) -> f64 {
        self.to_array().into_iter().product()
    }

    by_lane_functions!(
        simd_signum, simd_floor, simd_ceil, simd_round, simd_trunc, simd_fract, simd_sin, simd_cos, simd_tan, simd_asin, simd_acos,
        simd_atan, simd_sinh, simd_cosh, simd_tanh, simd_asinh, simd_acosh, simd_atanh, simd_sinc, simd_sinhc, simd_cosc, simd_coshc,
        simd_log2, simd_log10, simd_ln, simd_ln_1p, simd_exp, simd_exp2, simd_exp_m1, simd_cbrt,
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Numbers of every kind an operation meets: signed zeros, small and large magnitudes,
    /// infinities and NaN beside ordinary values.
    fn samples() -> Vec<f64> {
        let mut numbers = vec![0.0, -0.0, 1.0, -1.0, 0.5, 3.0, 1e-300, -1e300, f64::INFINITY, f64::NEG_INFINITY, f64::NAN, 2.5e-320];
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        for _ in 0..500 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let exponent = (state >> 52) as i32 % 40 - 20;
            let mantissa = (state & ((1 << 52) - 1)) as f64 / (1u64 << 52) as f64;
            numbers.push((1.0 + mantissa) * 2f64.powi(exponent) * if state & 1 == 0 { 1.0 } else { -1.0 });
        }
        numbers
    }

    /// The samples in groups of eight, a group's lanes taken from consecutive samples.
    fn groups(offset: usize) -> Vec<[f64; WIDTH]> {
        let numbers = samples();
        (0..numbers.len()).map(|start| std::array::from_fn(|k| numbers[(start + k * 7 + offset) % numbers.len()])).collect()
    }

    fn same(a: f64, b: f64) -> bool {
        a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
    }

    fn lanes_agree(result: EightLanes, expected: impl Fn(usize) -> f64) {
        for (k, lane) in result.to_array().into_iter().enumerate() {
            assert!(same(lane, expected(k)), "lane {k}: {lane:e} against {:e}", expected(k));
        }
    }

    #[test]
    fn arithmetic_is_f64_lane_by_lane_to_the_bit() {
        for (a, b) in groups(0).into_iter().zip(groups(3)) {
            let (x, y) = (EightLanes::from(a), EightLanes::from(b));
            lanes_agree(x + y, |k| a[k] + b[k]);
            lanes_agree(x - y, |k| a[k] - b[k]);
            lanes_agree(x * y, |k| a[k] * b[k]);
            lanes_agree(x / y, |k| a[k] / b[k]);
            lanes_agree(x % y, |k| a[k] % b[k]);
            lanes_agree(-x, |k| -a[k]);
            lanes_agree(x.simd_sqrt(), |k| a[k].sqrt());
            lanes_agree(SimdComplexField::simd_abs(x), |k| a[k].abs());
            lanes_agree(x.simd_recip(), |k| 1.0 / a[k]);
            let mut z = x;
            z += y;
            z *= y;
            z -= x;
            z /= y;
            lanes_agree(z, |k| ((a[k] + b[k]) * b[k] - a[k]) / b[k]);
        }
    }

    /// `(name, the method on eight lanes, the same method on f64)` for methods of one number.
    macro_rules! unary {
        ($trait:ident: $($method:ident),*) => {
            vec![$((stringify!($method), <EightLanes as $trait>::$method as fn(EightLanes) -> EightLanes, <f64 as $trait>::$method as fn(f64) -> f64)),*]
        };
    }

    /// The same for methods of two numbers.
    macro_rules! binary {
        ($trait:ident: $($method:ident),*) => {
            vec![$((stringify!($method), <EightLanes as $trait>::$method as fn(EightLanes, EightLanes) -> EightLanes, <f64 as $trait>::$method as fn(f64, f64) -> f64)),*]
        };
    }

    #[test]
    fn every_other_function_is_the_f64_method_lane_by_lane_to_the_bit() {
        let mut one = unary!(SimdComplexField: simd_signum, simd_floor, simd_ceil, simd_round, simd_trunc, simd_fract, simd_sin, simd_cos,
            simd_tan, simd_asin, simd_acos, simd_atan, simd_sinh, simd_cosh, simd_tanh, simd_asinh, simd_acosh, simd_atanh, simd_sinc,
            simd_sinhc, simd_cosc, simd_coshc, simd_log2, simd_log10, simd_ln, simd_ln_1p, simd_exp, simd_exp2, simd_exp_m1, simd_cbrt,
            simd_sqrt, simd_recip, simd_abs, simd_modulus, simd_modulus_squared, simd_argument, simd_norm1, simd_conjugate, simd_real,
            simd_imaginary);
        one.push(("SimdSigned::simd_signum", |x| SimdSigned::simd_signum(&x), |x| SimdSigned::simd_signum(&x)));
        one.push(("SimdSigned::simd_abs", |x| SimdSigned::simd_abs(&x), |x| SimdSigned::simd_abs(&x)));
        one.push(("simd_powi", |x| x.simd_powi(3), |x| x.simd_powi(3)));
        one.push(("simd_to_exp's modulus", |x| x.simd_to_exp().0, |x| x.simd_to_exp().0));
        one.push(("simd_to_exp's sign", |x| x.simd_to_exp().1, |x| x.simd_to_exp().1));
        one.push(("simd_sin_cos's sine", |x| x.simd_sin_cos().0, |x| x.simd_sin_cos().0));
        one.push(("simd_sin_cos's cosine", |x| x.simd_sin_cos().1, |x| x.simd_sin_cos().1));
        let mut two = binary!(SimdPartialOrd: simd_max, simd_min);
        two.extend(binary!(SimdRealField: simd_atan2, simd_copysign));
        two.extend(binary!(SimdComplexField: simd_hypot, simd_log, simd_powf, simd_powc, simd_scale, simd_unscale));
        two.push(("simd_abs_sub", |x, y| x.simd_abs_sub(&y), |x, y| x.simd_abs_sub(&y)));
        two.push(("simd_mul_add", |x, y| x.simd_mul_add(y, x), |x, y| x.simd_mul_add(y, x)));
        two.push(("simd_clamp", |x, y| x.simd_clamp(y, y + EightLanes::one()), |x, y| x.simd_clamp(y, y + 1.0)));
        for (a, b) in groups(0).into_iter().zip(groups(3)) {
            let (x, y) = (EightLanes::from(a), EightLanes::from(b));
            for (name, on_lanes, on_f64) in &one {
                for (k, lane) in on_lanes(x).to_array().into_iter().enumerate() {
                    assert!(same(lane, on_f64(a[k])), "{name} of {:e}: {lane:e} against {:e}", a[k], on_f64(a[k]));
                }
            }
            for (name, on_lanes, on_f64) in &two {
                for (k, lane) in on_lanes(x, y).to_array().into_iter().enumerate() {
                    assert!(same(lane, on_f64(a[k], b[k])), "{name} of {:e}, {:e}: {lane:e} against {:e}", a[k], b[k], on_f64(a[k], b[k]));
                }
            }
            let (positive, negative) = (x.is_simd_positive().to_array(), x.is_simd_negative().to_array());
            for k in 0..WIDTH {
                assert_eq!((positive[k], negative[k]), (a[k].is_simd_positive(), a[k].is_simd_negative()), "the signs of {:e}", a[k]);
            }
        }
    }

    #[test]
    fn comparisons_and_selection_are_f64_lane_by_lane() {
        for (a, b) in groups(0).into_iter().zip(groups(5)) {
            let (x, y) = (EightLanes::from(a), EightLanes::from(b));
            let checks: [(EightLaneMask, fn(f64, f64) -> bool); 6] = [
                (x.simd_lt(y), |p, q| p < q),
                (x.simd_le(y), |p, q| p <= q),
                (x.simd_gt(y), |p, q| p > q),
                (x.simd_ge(y), |p, q| p >= q),
                (x.simd_eq(y), |p, q| p == q),
                (x.simd_ne(y), |p, q| p != q),
            ];
            for (mask, compare) in checks {
                let expected: [bool; WIDTH] = std::array::from_fn(|k| compare(a[k], b[k]));
                assert_eq!(mask.to_array(), expected);
                assert_eq!(mask.all(), expected.iter().all(|&t| t));
                assert_eq!(mask.any(), expected.iter().any(|&t| t));
                assert_eq!(mask.none(), !expected.iter().any(|&t| t));
                assert_eq!(mask.bitmask(), expected.iter().enumerate().map(|(k, &t)| u64::from(t) << k).sum::<u64>());
                lanes_agree(x.select(mask, y), |k| if expected[k] { a[k] } else { b[k] });
                assert_eq!((!mask).to_array(), expected.map(|t| !t));
            }
        }
    }

    #[test]
    fn lanes_are_read_and_written_where_they_are() {
        let mut x = EightLanes::from([0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0]);
        assert_eq!((0..8).map(|k| x.extract(k)).collect::<Vec<_>>(), [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0]);
        x.replace(5, -1.0);
        assert_eq!(x.to_array(), [0.0, 1.0, 2.0, 3.0, 4.0, -1.0, 6.0, 7.0]);
        assert_eq!(x.simd_horizontal_sum(), 22.0);
        assert_eq!(x.simd_horizontal_product(), 0.0);
        assert_eq!(x.simd_horizontal_max(), 7.0);
        assert_eq!(x.simd_horizontal_min(), -1.0);
        assert!(EightLanes::splat(f64::NAN).simd_horizontal_max().is_nan() && EightLanes::splat(f64::NAN).simd_horizontal_min().is_nan());
        assert!(EightLanes::zero().is_zero() && EightLanes::splat(-0.0).is_zero() && !x.is_zero());
        assert!(x == x && x != EightLanes::splat(f64::NAN) && EightLanes::splat(f64::NAN) != EightLanes::splat(f64::NAN));
        let mut mask = EightLaneMask::splat(false);
        mask.replace(2, true);
        assert_eq!(mask.bitmask(), 0b100);
        assert!(mask.xor() && mask.or() && !mask.and());
        assert!(<f64 as SubsetOf<EightLanes>>::is_in_subset(&EightLanes::splat(2.0)));
        assert!(!<f64 as SubsetOf<EightLanes>>::is_in_subset(&x));
    }

    #[test]
    fn nalgebra_vectors_of_eight_lanes_are_each_lanes_own() {
        let a = groups(1);
        let v = nalgebra::Vector3::from_fn(|i, _| EightLanes::from(a[i]));
        let w = nalgebra::Vector3::from_fn(|i, _| EightLanes::from(a[i + 3]));
        let (norm, cross) = (v.norm(), v.cross(&w));
        for k in 0..WIDTH {
            let vk = nalgebra::Vector3::from_fn(|i, _| a[i][k]);
            let wk = nalgebra::Vector3::from_fn(|i, _| a[i + 3][k]);
            assert!(same(norm.extract(k), vk.norm()));
            for i in 0..3 {
                assert!(same(cross[i].extract(k), vk.cross(&wk)[i]));
            }
        }
    }
}
