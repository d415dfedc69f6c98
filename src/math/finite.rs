//! Whether many numbers are all finite, in one branch-free pass: the fast path of the checks
//! that every input and output of a solve is a number (the slow path names the first that is not).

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

#[cfg(test)]
mod tests {
    use super::*;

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
