//! The sine and cosine of an angle, written once for one number and for numbers on lanes.
//!
//! The solve's angles (deck attitude, levelling, slew and luff, the hexapod's joints) pass
//! through [`sine_cosine`], in the scalar solve and in the batched one alike. Being the same
//! sequence of IEEE additions and products on either, a lane's sine is the scalar sine to the
//! bit, by construction; and on lanes it costs one polynomial for four (or eight) angles instead
//! of a call of the C library for each.
//!
//! The method is the classical one:
//! - **reduction**: `x = k·π/2 + r` with the integer `k` nearest to `x·2/π`, and `r` in about
//!   [−π/4, π/4]. The product `k·π/2` is formed with π/2 split into three parts (Cody and Waite):
//!   the first two have 33 significant bits, so `k` times either is exact for `|k| < 2^20`, and
//!   `r` is kept as a head and a tail (`r ≈ head + tail`) so that an angle near a multiple of
//!   π/2 keeps its small remainder accurately;
//! - **polynomials**: Taylor series of sine to r¹⁷ and cosine to r¹⁶ about 0, whose first
//!   omitted terms are below 10⁻¹⁷ for |r| ≤ π/4, a tenth of the last bit of the result,
//!   evaluated by Estrin's scheme so that their operations overlap; the cosine's leading
//!   `1 − r²/2` is formed with its rounding error kept;
//! - **quadrant**: `k mod 4` picks the sine or the cosine of `r` and its sign.
//!
//! Angles beyond [`LARGEST_REDUCED`] (2¹⁸ rad), and angles not finite, are handed to the C
//! library lane by lane (on either path, so the bits still agree): the solve never meets them
//! in practice. The tests below measure the result against the C library's over millions of
//! angles and near multiples of π/2 up to 2¹⁸ rad: within one unit in the last place, and the
//! same number for more than 95 % of sines and of cosines below 4 rad.

use nalgebra::SimdBool;

use super::value::Value;

/// The largest |angle| (rad) reduced here; a larger one, or one not finite, goes to the C
/// library. Then `|k| ≤ 2^18·2/π < 2^18`, well inside the exact range of the reduction.
pub const LARGEST_REDUCED: f64 = 262_144.0;

/// The largest |angle| (rad) taken as its own remainder, k = 0, without the reduction: below
/// π/4 by enough that `angle·2/π` rounds to 0 in the reduction too, so either way gives the
/// same bits, and on lanes the short way is taken when every lane's angle is this small.
const UNREDUCED: f64 = 0.78;

/// 2/π, rounded.
const TWO_OVER_PI: f64 = 0.636_619_772_367_581_4;
/// π/2 to 33 significant bits (its last 20 bits zero).
const HALF_PI_FIRST: f64 = 1.570_796_326_734_125_6;
/// π/2 − [`HALF_PI_FIRST`], to 33 significant bits.
const HALF_PI_SECOND: f64 = 6.077_100_506_303_966e-11;
/// π/2 − [`HALF_PI_FIRST`] − [`HALF_PI_SECOND`], rounded (what remains is about 10⁻³⁷).
const HALF_PI_THIRD: f64 = 2.022_266_248_795_950_6e-21;
/// 1.5·2⁵²: adding and subtracting it rounds a number below 2⁵¹ in magnitude to the nearest
/// integer (ties to even), with two IEEE additions on any path.
const ROUNDING_SHIFT: f64 = 6_755_399_441_055_744.0;

/// Sine's Taylor coefficients after the first: `sin r = r + r·z·Σ SINE[i]·zⁱ`, z = r².
const SINE: [f64; 8] = [
    -1.0 / 6.0,
    1.0 / 120.0,
    -1.0 / 5_040.0,
    1.0 / 362_880.0,
    -1.0 / 39_916_800.0,
    1.0 / 6_227_020_800.0,
    -1.0 / 1_307_674_368_000.0,
    1.0 / 355_687_428_096_000.0,
];

/// Cosine's Taylor coefficients after the first two: `cos r = 1 − z/2 + z²·Σ COSINE[i]·zⁱ`.
const COSINE: [f64; 7] = [
    1.0 / 24.0,
    -1.0 / 720.0,
    1.0 / 40_320.0,
    -1.0 / 3_628_800.0,
    1.0 / 479_001_600.0,
    -1.0 / 87_178_291_200.0,
    1.0 / 20_922_789_888_000.0,
];

/// The nearest integer to `x` (|x| < 2⁵¹), ties to even.
#[inline(always)]
fn nearest_integer<V: Value>(x: V) -> V {
    let shift = V::splat(ROUNDING_SHIFT);
    (x + shift) - shift
}

/// `Σ SINE[i]·zⁱ` and `Σ COSINE[i]·zⁱ` by Estrin's scheme: neighbouring terms paired as
/// `cᵢ + cᵢ₊₁·z`, then the pairs with z², then with z⁴. The chain of dependent operations is
/// half as long as Horner's rule's, so the processor overlaps the rest.
#[inline(always)]
fn series<V: Value>(z: V) -> (V, V) {
    let pair = |c: &[f64], i: usize| V::splat(c[i]) + V::splat(c[i + 1]) * z;
    let z2 = z * z;
    let z4 = z2 * z2;
    let sine = (pair(&SINE, 0) + pair(&SINE, 2) * z2) + (pair(&SINE, 4) + pair(&SINE, 6) * z2) * z4;
    let cosine = (pair(&COSINE, 0) + pair(&COSINE, 2) * z2) + (pair(&COSINE, 4) + V::splat(COSINE[6]) * z2) * z4;
    (sine, cosine)
}

/// The sine and cosine of a remainder `head + tail` (rad, |head| ≲ π/4, the tail below a unit in
/// the head's last place).
#[inline(always)]
fn of_remainder<V: Value>(head: V, tail: V) -> (V, V) {
    let z = head * head;
    let half = V::splat(0.5);
    // sin(head + tail) ≈ head + head·z·S(z) + tail·(1 − z/2).
    let (sine_series, cosine_series) = series(z);
    let sine = head + (head * z * sine_series + tail * (V::one() - half * z));
    // cos(head + tail) ≈ (1 − z/2) + z²·C(z) − tail·head, with the rounding error of 1 − z/2 kept.
    let half_z = half * z;
    let leading = V::one() - half_z;
    let leading_rounding = (V::one() - leading) - half_z;
    let cosine = leading + (leading_rounding + (z * z * cosine_series - tail * head));
    (sine, cosine)
}

/// `sine`, with sin(±0) = ±0 (the sums give +0 for −0).
#[inline(always)]
fn with_signed_zero<V: Value>(angle: V, sine: V) -> V {
    angle.select(angle.simd_eq(V::zero()), sine)
}

/// The sine and cosine of `angle` (rad), each lane's to the bit what a plain `f64` call gives
/// for that lane's angle, and within one unit in the last place of the C library's.
#[inline(always)]
pub fn sine_cosine<V: Value>(angle: V) -> (V, V) {
    if angle.simd_abs().simd_le(V::splat(UNREDUCED)).all() {
        // k = 0 in every lane, where the reduction below gives head = angle and tail = +0 and
        // the quadrant changes nothing: the same bits without their operations.
        let (sine, cosine) = of_remainder(angle, V::zero());
        return (with_signed_zero(angle, sine), cosine);
    }
    let k = nearest_integer(angle * V::splat(TWO_OVER_PI));
    // r = angle − k·π/2 as head + tail: the first two products and the first difference are
    // exact, the second difference's rounding error is recovered exactly (two-sum).
    let exact = angle - k * V::splat(HALF_PI_FIRST);
    let second = k * V::splat(HALF_PI_SECOND);
    let difference = exact - second;
    let back = difference - exact;
    let rounding = (exact - (difference - back)) + (-second - back);
    // The remainder is difference + rest; renormalised by a second two-sum (the rest can
    // exceed the difference near a multiple of π/2 at large k) into head + tail, the tail below
    // half a unit in the head's last place.
    let rest = rounding - k * V::splat(HALF_PI_THIRD);
    let head = difference + rest;
    let back = head - difference;
    let tail = (difference - (head - back)) + (rest - back);

    let (sine_of_reduced, cosine_of_reduced) = of_remainder(head, tail);

    // The quadrant k mod 4, as an exact small integer in {−2, −1, 0, 1, 2}.
    let quadrant = k - nearest_integer(k * V::splat(0.25)) * V::splat(4.0);
    let (one, two) = (V::one(), V::splat(2.0));
    let odd = quadrant.simd_eq(one) | quadrant.simd_eq(-one);
    let sine = sine_of_reduced.select(!odd, cosine_of_reduced);
    let cosine = cosine_of_reduced.select(!odd, sine_of_reduced);
    // sin is negative in quadrants 2 and 3 (≡ −2 and −1), cos in 1 and 2.
    let sine_negative = quadrant.simd_lt(V::zero()) | quadrant.simd_eq(two);
    let cosine_negative = quadrant.simd_eq(one) | quadrant.simd_eq(two) | quadrant.simd_eq(-two);
    let sine = (-sine).select(sine_negative, sine);
    let mut cosine = (-cosine).select(cosine_negative, cosine);
    let mut sine = with_signed_zero(angle, sine);

    // Beyond the reduced range, or not finite: the C library's, whose NaN is the same on
    // either path (the polynomial's NaN sign could depend on the order of operands).
    let beyond = !angle.simd_abs().simd_le(V::splat(LARGEST_REDUCED));
    if beyond.any() {
        for lane in 0..V::LANES {
            let x = angle.extract(lane);
            if !(x.abs() <= LARGEST_REDUCED) {
                let (s, c) = x.sin_cos();
                sine.replace(lane, s);
                cosine.replace(lane, c);
            }
        }
    }
    (sine, cosine)
}

#[cfg(test)]
mod tests {
    use super::super::last_place::units_apart;
    use super::*;

    /// Angles from a fixed linear congruential sequence, uniform in (−limit, limit).
    fn angles(seed: u64, limit: f64) -> impl Iterator<Item = f64> {
        let mut state = seed;
        std::iter::repeat_with(move || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0) * limit
        })
    }

    /// The largest distance in units in the last place from the C library's sine and cosine,
    /// and the share of sines and of cosines equal to the C library's.
    fn worst_against_the_c_library(angles: impl Iterator<Item = f64>) -> (u64, u64, f64, f64) {
        let (mut worst, mut same, mut count) = ((0, 0), (0, 0), 0);
        for x in angles {
            let ((s, c), (ls, lc)) = (sine_cosine(x), x.sin_cos());
            worst = (worst.0.max(units_apart(s, ls)), worst.1.max(units_apart(c, lc)));
            same = (same.0 + (s == ls) as u64, same.1 + (c == lc) as u64);
            count += 1;
        }
        (worst.0, worst.1, same.0 as f64 / count as f64, same.1 as f64 / count as f64)
    }

    #[test]
    fn the_constants_are_what_they_say() {
        // The first two parts of π/2 have their last 20 bits zero, so k times them is exact.
        for part in [HALF_PI_FIRST, HALF_PI_SECOND] {
            assert_eq!(part.to_bits() & ((1 << 20) - 1), 0, "{part:e}");
        }
        assert_eq!(HALF_PI_FIRST + HALF_PI_SECOND, std::f64::consts::FRAC_PI_2);
        assert_eq!(TWO_OVER_PI, std::f64::consts::FRAC_2_PI);
        assert_eq!(nearest_integer(2.5), 2.0);
        assert_eq!(nearest_integer(-3.5), -4.0);
        assert_eq!(nearest_integer(-0.4), 0.0);
    }

    #[test]
    fn within_one_unit_in_the_last_place_of_the_c_library() {
        // The angles the solve meets, then wider, then up to where the reduction hands over.
        // Nearly every result is the C library's own (which is correctly rounded nearly always):
        // a reduction or a cosine that dropped its rounding errors would be right less often
        // (about 85 %) while staying within 1 ulp.
        for (seed, limit, count, share) in [(1, 4.0, 2_000_000, 0.95), (2, 100.0, 500_000, 0.95), (3, LARGEST_REDUCED, 500_000, 0.9)] {
            let (sine, cosine, same_sine, same_cosine) = worst_against_the_c_library(angles(seed, limit).take(count));
            assert!(sine <= 1 && cosine <= 1, "|x| < {limit}: sine {sine} ulp, cosine {cosine} ulp apart");
            assert!(same_sine >= share && same_cosine >= share, "|x| < {limit}: {same_sine} of sines, {same_cosine} of cosines the same");
        }
        // Near the multiples of π/2, where the remainder is small and a careless reduction
        // loses its digits: the doubles nearest k·π/2 and a few of their neighbours, for every
        // k to 6,400 and every 97th to the largest reduced angle.
        let near = (1..=6_400).chain((6_400..=166_886).step_by(97)).flat_map(|k| {
            let x = k as f64 * std::f64::consts::FRAC_PI_2;
            (-3..=3).map(move |step: i64| f64::from_bits((x.to_bits() as i64 + step) as u64)).flat_map(|x| [x, -x])
        });
        let (sine, cosine, _, _) = worst_against_the_c_library(near);
        assert!(sine <= 1 && cosine <= 1, "near k·π/2: sine {sine} ulp, cosine {cosine} ulp apart");
        // Tiny angles, exact: sin x = x and cos x = 1 below 2⁻²⁷.
        for x in [1e-300, 5e-324, 1e-10, -2e-9] {
            assert_eq!(sine_cosine(x), (x, 1.0));
        }
    }

    #[test]
    fn special_angles() {
        assert_eq!(sine_cosine(0.0), (0.0, 1.0));
        let (s, c) = sine_cosine(-0.0_f64);
        assert!(s == 0.0 && s.is_sign_negative() && c == 1.0);
        for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let (s, c) = sine_cosine(x);
            assert!(s.is_nan() && c.is_nan(), "{x}");
        }
        // Beyond the reduced range the C library answers, exactly.
        for x in [LARGEST_REDUCED * 1.000_001, -1e22, 1.7e308] {
            assert_eq!(sine_cosine(x), x.sin_cos());
        }
        // The largest reduced angle and its neighbour below, reduced here: within 1 ulp.
        for x in [LARGEST_REDUCED, f64::from_bits(LARGEST_REDUCED.to_bits() - 1)] {
            let (s, c) = sine_cosine(x);
            let (ls, lc) = x.sin_cos();
            assert!(units_apart(s, ls) <= 1 && units_apart(c, lc) <= 1);
        }
    }
}
