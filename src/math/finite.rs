//! Whether many numbers are all finite, in one branch-free pass: the fast path of the checks
//! that every input and output of a solve is a number (the slow path names the first that is not).

use nalgebra::{SimdBool, SimdPartialOrd, SimdValue};
use num_traits::Zero;

use super::lanes::{Lanes, LANES};

/// Whether every one of `values` is finite. `x·0` is ±0 for a finite x and NaN for an infinite
/// or NaN one, so the sum of the products is zero exactly when all are finite, in whatever order
/// they are added; no comparison per value.
///
/// The products are summed in four partial sums (the compiler vectorises them), not one chain:
/// the compiler does not reassociate a floating-point sum, so one chain of a result's 36 numbers
/// is 36 dependent additions, over 100 cycles of their latency, where four chains are a quarter.
pub fn all_finite(values: &[f64]) -> bool {
    let mut sums = [0.0; 4];
    let mut quads = values.chunks_exact(4);
    for quad in &mut quads {
        for (sum, x) in sums.iter_mut().zip(quad) {
            *sum += x * 0.0;
        }
    }
    let rest = quads.remainder().iter().fold(0.0, |sum, x| sum + x * 0.0);
    (sums[0] + sums[1]) + (sums[2] + sums[3]) + rest == 0.0
}

/// Each lane's [`all_finite`] of `values`: lane k is `true` when lane k of every one of them is
/// finite. The same sum of `x·0` per lane, in four partial sums, so a group of states is checked
/// in a few vector operations; a lane found not finite is then checked number by number by the
/// scalar code that names the first.
pub fn finite_on_lanes(values: &[Lanes]) -> [bool; LANES] {
    let zero = Lanes::zero();
    let mut sums = [zero; 4];
    for (k, x) in values.iter().enumerate() {
        sums[k % 4] += *x * zero;
    }
    lanes_of_mask(((sums[0] + sums[1]) + (sums[2] + sums[3])).simd_eq(zero))
}

/// Each lane's truth value in `mask` as a `bool`, lane k at index k (bit k of its bitmask).
pub fn lanes_of_mask(mask: <Lanes as SimdValue>::SimdBool) -> [bool; LANES] {
    let bits = mask.bitmask();
    std::array::from_fn(|k| (bits >> k) & 1 == 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_lane_is_finite_when_every_value_on_it_is() {
        let finite = [0.0, -0.0, 1.0, -f64::MAX, f64::MAX, f64::MIN_POSITIVE, 5e-324];
        let lanes = |x: &[f64]| -> Vec<Lanes> { x.iter().map(|&x| Lanes::splat(x)).collect() };
        assert_eq!(finite_on_lanes(&lanes(&finite)), [true; LANES]);
        assert_eq!(finite_on_lanes(&[]), [true; LANES]);
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            for position in 0..=finite.len() {
                for lane in 0..LANES {
                    let mut values = lanes(&finite);
                    let mut spoilt = Lanes::splat(1.0);
                    spoilt.replace(lane, bad);
                    values.insert(position, spoilt);
                    let expected: [bool; LANES] = std::array::from_fn(|k| k != lane);
                    assert_eq!(finite_on_lanes(&values), expected, "{bad} on lane {lane} at {position}");
                }
            }
        }
    }

    #[test]
    fn one_number_that_is_not_finite_anywhere_makes_the_whole_not_finite() {
        let finite = [0.0, -0.0, 1.0, -f64::MAX, f64::MAX, f64::MIN_POSITIVE, 5e-324];
        assert!(all_finite(&finite) && all_finite(&[]));
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            for k in 0..=finite.len() {
                let mut values = finite.to_vec();
                values.insert(k, bad);
                assert!(!all_finite(&values), "{bad} at {k}");
            }
        }
    }
}
