//! The arc tangent of a point and the arc sine, written once for one number and for numbers on
//! lanes, as [`sine_cosine`](super::sine_cosine) is.
//!
//! The levelling (`a = atan2(−v_y, v_z)`, `b = asin(v_x)`) and the hexapod's holding pass
//! through [`arc_tangent`] and [`arc_sine`], in the scalar solve and in the batched one alike:
//! the same sequence of IEEE additions, products, quotients and square roots on either (a fused
//! multiply-add only where its result is exact, below), so a lane's angle is the scalar angle
//! to the bit; and on lanes it costs one evaluation for four (or eight) points instead of a call of
//! the C library for each.
//!
//! The method:
//! - **octant**: with `n = min(|x|, |y|)` and `d = max(|x|, |y|)`, `atan2(y, x)` is
//!   `K ± atan(n/d)`, K a multiple of π/4 set by which of |x|, |y| is larger and by the sign of
//!   x, and the sign of y's;
//! - **reduction**: for `n/d > 1/2`, `atan(n/d) = π/4 + atan(u)` with `u = (n − d)/(n + d)`
//!   (the difference exact by Sterbenz's lemma, the sum's rounding error kept), else `u = n/d`;
//!   so |u| ≤ 1/2. The quotient's own rounding error is recovered (from an exact product), so
//!   u is known as a head and a tail;
//! - **polynomial**: `atan u = u + u·z·P(z)`, z = u², P a Chebyshev fit of degree 12 on
//!   [0, 1/4] whose largest error, 3.8·10⁻¹⁸, moves the result by under a hundredth of its last
//!   bit (`scripts/arc_coefficients.py` forms the coefficients of both polynomials here). The
//!   evaluation's own rounding errors are largest where u nears 1/2 (n/d just below 1/2): up
//!   to about 0.6 of a unit in the last place there in all, where the result is the correctly
//!   rounded one for about 90 % of points (96 % just above 1/2, 99 % overall);
//! - **sum**: `K + (±u)` with its rounding error kept (K's multiple of π/4 in two parts), then
//!   the small terms, then one last rounding.
//!
//! The arc sine of |x| ≤ 1/2 (the levelling's) is its own polynomial, `asin x = x + x·z·Q(z)`,
//! z = x², Q a Chebyshev fit of degree 13 on [0, 1/4] (largest error 9.8·10⁻¹⁹). Beyond, it is
//! `atan2(x, √(1 − x²))`, with `1 − x² = (1 − |x|)(1 + |x|)` formed with its rounding errors
//! kept and the square root's own error carried as a tail of the point's x.
//!
//! The exact products of those error terms are one fused multiply-add each on a build that has
//! them, and Dekker's products without: the same exact numbers, so the same bits on every build.
//!
//! Points with a coordinate not finite, beyond [`LARGEST`] or below [`SMALLEST`] in magnitude
//! (but not zero), the origin, and arc sines of numbers not in [−1, 1] or below [`SMALLEST`]
//! (but not zero) are handed to the C library lane by lane (on either path, so the bits still agree): the solve never meets them in
//! practice. The tests below hold the results to the C library's (glibc's is correctly
//! rounded nearly always; another C library's may be less often): within one unit in the last
//! place, and the same number for more than 98 % of arc tangents and arc sines (90 % where n/d
//! is near 1/2). Against results correctly rounded from 40 digits, the same operations in
//! Python were within one unit for every point and number tried, and the correctly rounded one
//! for 99.3 % of uniform points in the square (−1, 1)² and 99.2 % of arc sines of uniform
//! numbers in (−1, 1).

use nalgebra::SimdBool;

use super::value::Value;

/// The largest magnitude (of x, y, or the arc sine's argument) handled here: products of the
/// splitting below stay far from overflow.
pub const LARGEST: f64 = 3.273_390_607_896_142e150;
/// The smallest magnitude other than zero handled here (2⁻⁵⁰⁰): the quotient `n/d` stays a
/// normal number, so its error is recovered exactly.
pub const SMALLEST: f64 = 3.054_936_363_499_605e-151;

/// P's coefficients: `atan u = u + u·z·Σ ARC_TANGENT[i]·zⁱ`, z = u² in [0, 1/4].
const ARC_TANGENT: [f64; 13] = [
    -0.333_333_333_333_333_3,
    0.199_999_999_999_994_88,
    -0.142_857_142_855_991_88,
    0.111_111_111_009_173_76,
    -0.090_909_086_203_225_23,
    0.076_922_947_125_402_85,
    -0.066_664_356_772_359_48,
    0.058_795_784_295_824_25,
    -0.052_400_995_079_947_13,
    0.046_280_248_685_701_53,
    -0.038_066_536_720_573_66,
    0.025_006_503_566_489_507,
    -0.009_215_792_047_089_858,
];

/// Q's coefficients: `asin x = x + x·z·Σ ARC_SINE[i]·zⁱ`, z = x² in [0, 1/4].
const ARC_SINE: [f64; 14] = [
    0.166_666_666_666_666_66,
    0.075_000_000_000_001_18,
    0.044_642_857_142_551_895,
    0.030_381_944_475_532_34,
    0.022_372_157_443_507_22,
    0.017_352_816_540_325_496,
    0.013_963_780_012_203_57,
    0.011_566_459_612_121_669,
    0.009_621_842_970_100_282,
    0.009_319_560_794_767_446,
    0.003_044_879_909_455_677_3,
    0.019_554_513_336_123_378,
    -0.019_241_671_746_743_04,
    0.029_612_011_264_955_12,
];

/// The largest |x| whose arc sine is Q's polynomial; beyond it, the arc tangent's.
const ARC_SINE_SERIES_UP_TO: f64 = 0.5;

/// π/4 rounded; its last three bits are zero, so its products by 2, 3 and 4 are exact.
const QUARTER_PI_HEAD: f64 = 0.785_398_163_397_448_3;
/// π/4 − [`QUARTER_PI_HEAD`], rounded.
const QUARTER_PI_TAIL: f64 = 3.061_616_997_868_383e-17;
/// 2²⁷ + 1: multiplying by it splits a number into two halves of 26 bits (Dekker).
const SPLITTER: f64 = 134_217_729.0;

/// `a` as `head + tail`, each with at most 26 significant bits (|a| below 2⁹⁹⁶).
#[inline(always)]
fn halves<V: Value>(a: V) -> (V, V) {
    let scaled = V::splat(SPLITTER) * a;
    let head = scaled - (scaled - a);
    (head, a - head)
}

/// The rounding error of `product`, the rounded `a·b`: `a·b = product + error` exactly, for
/// |a|, |b| below 2⁹⁹⁶ and a product far from the subnormal numbers. On a build with fused
/// multiply-adds one of them, else Dekker's product of halves whose products are exact: the
/// same exact number either way, so the same bits on every build.
#[inline(always)]
fn product_error<V: Value>(a: V, b: V, product: V) -> V {
    if cfg!(target_feature = "fma") {
        a.simd_mul_add(b, -product)
    } else {
        dekker_product_error(a, b, product)
    }
}

/// [`product_error`] by Dekker's product: from halves ([`halves`]) whose products are exact.
#[inline(always)]
fn dekker_product_error<V: Value>(a: V, b: V, product: V) -> V {
    let ((a_head, a_tail), (b_head, b_tail)) = (halves(a), halves(b));
    (((a_head * b_head - product) + a_head * b_tail) + a_tail * b_head) + a_tail * b_tail
}

/// `Σ coefficients[i]·zⁱ` (13 or 14 coefficients) by Estrin's scheme: neighbouring
/// coefficients paired as `cᵢ + cᵢ₊₁·z`, then the pairs with z², z⁴ and z⁸, so that the
/// processor overlaps most of the operations.
#[inline(always)]
fn series<V: Value, const N: usize>(coefficients: &[f64; N], z: V) -> V {
    const { assert!(N == 13 || N == 14) };
    let c = |i: usize| V::splat(coefficients[i]);
    let pair = |i: usize| c(i) + c(i + 1) * z;
    let z2 = z * z;
    let z4 = z2 * z2;
    let z8 = z4 * z4;
    let last = if N == 14 { pair(12) } else { c(12) };
    let low = (pair(0) + pair(2) * z2) + (pair(4) + pair(6) * z2) * z4;
    let high = (pair(8) + pair(10) * z2) + last * z4;
    low + high * z8
}

/// `atan2(y, x + x_tail)` (rad) where y and x are ordinary ([`ordinary`]); `x_tail` is below a
/// unit in x's last place (zero for a plain point).
#[inline(always)]
fn of_point<V: Value>(y: V, x: V, x_tail: V) -> V {
    let (zero, one) = (V::zero(), V::one());
    let (y_size, x_size) = (y.simd_abs(), x.simd_abs());
    let negative = x.simd_lt(zero);
    let x_size_tail = (-x_tail).select(negative, x_tail);

    // atan2 = K ± atan(n/d) with n ≤ d: n, d and their tails.
    let swapped = y_size.simd_gt(x_size);
    let (n, n_tail) = (x_size.select(swapped, y_size), x_size_tail.select(swapped, zero));
    let (d, d_tail) = (y_size.select(swapped, x_size), zero.select(swapped, x_size_tail));

    // u = top/bottom: (n − d)/(n + d) beyond n/d = 1/2 (atan(n/d) = π/4 + atan u), else n/d;
    // the sum's rounding error kept (two-sum), the difference exact.
    let reduced = n.simd_gt(V::splat(0.5) * d);
    let sum = n + d;
    let back = sum - n;
    let sum_error = (n - (sum - back)) + (d - back);
    let top = (n - d).select(reduced, n);
    let top_tail = (n_tail - d_tail).select(reduced, n_tail);
    let bottom = sum.select(reduced, d);
    let bottom_tail = (sum_error + (n_tail + d_tail)).select(reduced, d_tail);
    // u's tail: (top + top_tail − u·(bottom + bottom_tail))/bottom, of which top − u·bottom is
    // exact (the remainder of a rounded quotient is a number); divided through the reciprocal,
    // formed beside u rather than after it.
    let (u, reciprocal) = (top / bottom, one / bottom);
    let product = u * bottom;
    let residual = ((top - product) - product_error(u, bottom, product)) + (top_tail - u * bottom_tail);
    let u_tail = residual * reciprocal;
    let z = u * u;
    let odd_terms = u * z * series(&ARC_TANGENT, z);

    // K in quarter turns of π/4 (0 to 4), and the sign of atan u in the sum.
    let (two, four) = (V::splat(2.0), V::splat(4.0));
    let quarters = one.select(reduced, zero);
    let quarters = (two - quarters).select(swapped, quarters);
    let quarters = (four - quarters).select(negative, quarters);
    let sign = (-one).select(swapped, one);
    let sign = (-sign).select(negative, sign);

    // K + sign·u with its rounding error (K's head is 0 or larger than |u|), then the rest.
    let (head, tail) = (quarters * V::splat(QUARTER_PI_HEAD), quarters * V::splat(QUARTER_PI_TAIL));
    let signed = sign * u;
    let leading = head + signed;
    let rest = ((head - leading) + signed) + (sign * (odd_terms + u_tail) + tail);
    (leading + rest).simd_copysign(y)
}

/// Whether a magnitude is handled here: zero, or within [`SMALLEST`, `LARGEST`] (false for
/// NaN and the infinities).
#[inline(always)]
fn ordinary<V: Value>(size: V) -> V::SimdBool {
    size.simd_le(V::splat(LARGEST)) & (size.simd_ge(V::splat(SMALLEST)) | size.simd_eq(V::zero()))
}

/// The lanes where `handled` is false replaced by `fallback` of that lane's `x` (and `y`):
/// the C library's answer, the same on either path.
#[inline(always)]
fn with_fallback<V: Value>(result: V, handled: V::SimdBool, y: V, x: V, fallback: impl Fn(f64, f64) -> f64) -> V {
    if handled.all() {
        return result;
    }
    let (mut result, handled) = (result, handled.bitmask());
    for lane in 0..V::LANES {
        if handled & (1 << lane) == 0 {
            result.replace(lane, fallback(y.extract(lane), x.extract(lane)));
        }
    }
    result
}

/// The angle (rad, in [−π, π]) of the point `(x, y)`: `atan2(y, x)`, each lane's to the bit what
/// `arc_tangent::<f64>` gives for that lane's point, and within one unit in the last place of the
/// correctly rounded angle.
#[inline(always)]
pub fn arc_tangent<V: Value>(y: V, x: V) -> V {
    let (y_size, x_size) = (y.simd_abs(), x.simd_abs());
    let handled = ordinary(y_size) & ordinary(x_size) & (y_size + x_size).simd_gt(V::zero());
    with_fallback(of_point(y, x, V::zero()), handled, y, x, f64::atan2)
}

/// The arc sine (rad, in [−π/2, π/2]) of `x`, each lane's to the bit what `arc_sine::<f64>`
/// gives, and within one unit in the last place of the correctly rounded one.
#[inline(always)]
pub fn arc_sine<V: Value>(x: V) -> V {
    let (zero, one) = (V::zero(), V::one());
    let size = x.simd_abs();
    // Up to |x| = 1/2 (the levelling's angles): asin x = x + x·z·Q(z), z = x².
    let z = x * x;
    let by_series = x + x * z * series(&ARC_SINE, z);
    let in_series = size.simd_le(V::splat(ARC_SINE_SERIES_UP_TO));
    let handled = ordinary(size);
    if (in_series & handled).all() {
        return by_series;
    }
    // Beyond: asin x = atan2(x, √(1 − x²)), 1 − x² = (1 − |x|)(1 + |x|) with both factors'
    // rounding errors (each sum's larger term first) and the product's own kept, and the
    // root's error carried as a tail, (square + square_tail − root²)/(2·root).
    let below = one - size;
    let below_error = (one - below) - size;
    let above = one + size;
    let above_error = size - (above - one);
    let square = below * above;
    let square_tail = product_error(below, above, square) + (below * above_error + above * below_error);
    let root = square.simd_sqrt();
    let root_squared = root * root;
    let root_tail = (((square - root_squared) - product_error(root, root, root_squared)) + square_tail) / (root + root);
    let root_tail = root_tail.select(root.simd_gt(zero), zero);
    let result = by_series.select(in_series, of_point(x, root, root_tail));
    with_fallback(result, handled & size.simd_le(one), x, x, |x, _| x.asin())
}

#[cfg(test)]
mod tests {
    use super::super::last_place::units_apart;
    use super::*;

    /// Numbers from a fixed linear congruential sequence, uniform in (−1, 1).
    fn uniform(seed: u64) -> impl Iterator<Item = f64> {
        let mut state = seed;
        std::iter::repeat_with(move || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        })
    }

    #[test]
    fn the_constants_are_what_they_say() {
        assert_eq!(QUARTER_PI_HEAD, std::f64::consts::FRAC_PI_4);
        assert_eq!(QUARTER_PI_HEAD.to_bits() & 0b111, 0, "2, 3 and 4 times the head exact");
        assert_eq!(2.0 * QUARTER_PI_HEAD, std::f64::consts::FRAC_PI_2);
        assert_eq!(4.0 * QUARTER_PI_HEAD, std::f64::consts::PI);
        assert_eq!(SMALLEST, 2f64.powi(-500));
        assert_eq!(LARGEST, 2f64.powi(500));
        assert_eq!(SPLITTER, 2f64.powi(27) + 1.0);
        // The fits' first coefficients are near the Taylor series' (−1/3, 1/5; 1/6, 3/40): the
        // first to its last bit, the next within 10⁻¹³ (a fit is not a truncated series).
        assert_eq!(ARC_TANGENT[0], -1.0 / 3.0);
        assert!((ARC_TANGENT[1] - 0.2).abs() < 1e-13);
        assert_eq!(ARC_SINE[0], 1.0 / 6.0);
        assert!((ARC_SINE[1] - 0.075).abs() < 1e-13);
    }

    #[test]
    fn dekker_products_are_the_fused_multiply_adds_to_the_bit() {
        // Both ways of product_error give the same exact number, so the same bits on a build
        // with fused multiply-adds as on one without (f64::mul_add is always fused: in
        // hardware or in the C library): operands over the range the arc tangent and arc sine
        // give them, a quotient u down to 2⁻¹⁰⁰⁰ against a divisor up to 2⁵⁰¹, 1 − |x| down to
        // 2⁻⁵³ against 1 + |x|, and a root against itself.
        // Quotients as the arc tangent forms them: a numerator within [2⁻⁵⁰⁰, 2⁵⁰⁰], a divisor
        // no smaller, up to 2⁵⁰¹.
        let scaled = uniform(21).zip(uniform(22)).zip(uniform(23)).map(|((a, b), s)| {
            let top = (0.5 + 0.5 * a.abs()) * 2f64.powi((s * 500.0) as i32);
            let bottom = top * 2f64.powi((b.abs() * (501.0 - s * 500.0)) as i32);
            (top / bottom, bottom)
        });
        let factors = uniform(24).zip(uniform(26)).map(|(x, s)| {
            let below = (0.5 + 0.5 * x.abs()) * 2f64.powi((s.abs() * -53.0) as i32);
            (below, 1.0 + (1.0 - below))
        });
        let roots = uniform(25).map(|x| (x.abs().sqrt(), x.abs().sqrt()));
        let pairs = scaled.take(200_000).chain(factors.take(100_000)).chain(roots.take(100_000));
        for (a, b) in pairs.chain([(0.5, 2f64.powi(501)), (2f64.powi(-1000), 2f64.powi(500)), (1.0, 1.0)]) {
            let product = a * b;
            assert_eq!(dekker_product_error(a, b, product).to_bits(), a.mul_add(b, -product).to_bits(), "{a:e} · {b:e}");
        }
    }

    #[test]
    fn products_errors_are_exact() {
        // a and b are multiples of 2⁻⁵², so a·b, its rounding and their difference are
        // multiples of 2⁻¹⁰⁴: scaled by 2¹²⁰, integers that 128 bits hold exactly.
        let scale = 2f64.powi(60);
        for (a, b) in uniform(7).zip(uniform(8)).take(10_000) {
            let product = a * b;
            let error = product_error(a, b, product);
            let exact = (a * scale) as i128 * (b * scale) as i128;
            let (rounded, error) = ((product * scale * scale) as i128, (error * scale * scale) as i128);
            assert_eq!(exact - rounded, error, "{a} · {b}");
        }
    }

    /// The largest distance in units in the last place from the C library's answers, and the
    /// share of answers equal to its own.
    fn worst_against_the_c_library(pairs: impl Iterator<Item = (f64, f64)>, ours: impl Fn(f64, f64) -> f64, theirs: impl Fn(f64, f64) -> f64) -> (u64, f64) {
        let (mut worst, mut same, mut count) = (0, 0, 0);
        for (y, x) in pairs {
            let (a, b) = (ours(y, x), theirs(y, x));
            worst = worst.max(units_apart(a, b));
            same += (a == b) as u64;
            count += 1;
        }
        (worst, same as f64 / count as f64)
    }

    #[test]
    fn arc_tangents_within_one_unit_in_the_last_place_of_the_c_library() {
        // glibc's arc tangent is correctly rounded nearly always; ours was within one unit of
        // the correctly rounded angle (formed with 40 digits) for every point tried, and equal
        // to it for 99.3 % of uniform points. Without the quotient's tail the worst was two
        // units and the share 88 %. (The shares are against the platform's C library: another
        // than glibc may agree less often.)
        let points = || uniform(1).zip(uniform(2));
        let scaled = points().zip(uniform(3)).map(|((y, x), s)| (y * 2f64.powi((s * 400.0) as i32), x * 2f64.powi((s * -300.0) as i32)));
        // Where n/d is near 1/2, the reduction's boundary.
        let boundary = points().map(|(y, x)| (x * (0.5 + y * 1e-9), x));
        // The solve's levelling: a small y over x near 1.
        let levelling = points().map(|(y, x)| (0.3 * y, 1.0 - 0.1 * x.abs()));
        for (name, pairs, share) in [
            ("uniform", Box::new(points().take(1_000_000)) as Box<dyn Iterator<Item = (f64, f64)>>, 0.98),
            ("scaled", Box::new(scaled.take(300_000)), 0.98),
            ("n/d near 1/2", Box::new(boundary.take(300_000)), 0.90),
            ("levelling", Box::new(levelling.take(300_000)), 0.98),
        ] {
            let (worst, same) = worst_against_the_c_library(pairs, arc_tangent, f64::atan2);
            assert!(worst <= 1, "{name}: {worst} ulp apart");
            assert!(same >= share, "{name}: {same} the same");
        }
    }

    #[test]
    fn arc_sines_within_one_unit_in_the_last_place_of_the_c_library() {
        // Against correctly rounded ones (40 digits), arc sines of uniform numbers were within
        // one unit, 99.2 % of them equal; with the square root's tail dropped, 92 % of them are
        // the C library's.
        let near_one = uniform(5).map(|x| (1.0 - x.abs() * 1e-8).copysign(x));
        let small = uniform(6).zip(uniform(7)).map(|(x, s)| x * 2f64.powi((s.abs() * -60.0) as i32));
        for (name, numbers, share) in [
            ("uniform", Box::new(uniform(4).take(1_000_000)) as Box<dyn Iterator<Item = f64>>, 0.98),
            ("near ±1", Box::new(near_one.take(300_000)), 0.98),
            ("small", Box::new(small.take(300_000)), 0.98),
        ] {
            let (worst, same) = worst_against_the_c_library(numbers.map(|x| (x, x)), |x, _| arc_sine(x), |x, _| x.asin());
            assert!(worst <= 1, "{name}: {worst} ulp apart");
            assert!(same >= share, "{name}: {same} the same");
        }
    }

    #[test]
    fn special_points() {
        use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};
        let bits = |x: f64| x.to_bits();
        // On the axes and diagonals: the rounded multiples of π/4 (the C library's), with y's
        // sign.
        for (y, x, angle) in [(0.0, 1.0, 0.0), (1.0, 0.0, FRAC_PI_2), (0.0, -1.0, PI), (1.0, -0.0, FRAC_PI_2), (2.0, 2.0, FRAC_PI_4), (3.0, -3.0, 3.0f64.atan2(-3.0))] {
            assert_eq!(bits(arc_tangent(y, x)), bits(angle), "({y}, {x})");
            assert_eq!(bits(arc_tangent(-y, x)), bits(-angle), "({}, {x})", -y);
        }
        // The origin, points not finite or beyond the range handled here, and those below it:
        // the C library's answer, exactly.
        let beyond = [0.0, -0.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY, LARGEST * 2.0, -1e300, SMALLEST / 2.0, 5e-324, 1.0];
        for y in beyond {
            for x in beyond {
                let (ours, theirs) = (arc_tangent(y, x), y.atan2(x));
                assert!(bits(ours) == bits(theirs) || (ours.is_nan() && theirs.is_nan()), "({y}, {x}): {ours} against {theirs}");
            }
        }
        // The largest and smallest magnitudes handled here, within a unit.
        for (y, x) in [(LARGEST, LARGEST * 0.75), (SMALLEST, 1.0), (SMALLEST, SMALLEST * 3.0), (-LARGEST, 1.0)] {
            assert!(units_apart(arc_tangent(y, x), y.atan2(x)) <= 1, "({y}, {x})");
        }
        // Arc sines at the ends, of zeros, of tiny numbers and beyond [−1, 1].
        for x in [1.0, -1.0, 0.0, -0.0, 1e-300, -SMALLEST / 4.0, 1.0 + f64::EPSILON, -2.0, f64::NAN, f64::INFINITY] {
            let (ours, theirs) = (arc_sine(x), x.asin());
            assert!(bits(ours) == bits(theirs) || (ours.is_nan() && theirs.is_nan()), "asin {x}: {ours} against {theirs}");
        }
    }
}
