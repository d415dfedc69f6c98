//! Distances between numbers in units in the last place: what the tests of the project's own
//! functions (sine and cosine, arc tangent and arc sine) measure against the C library's.

/// How many representable numbers lie between `a` and `b` (0 when equal, and between the two
/// zeros).
pub fn units_apart(a: f64, b: f64) -> u64 {
    let ordered = |x: f64| {
        let bits = x.to_bits() as i64;
        if bits < 0 { i64::MIN - bits } else { bits }
    };
    ordered(a).abs_diff(ordered(b))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn neighbours_are_one_unit_apart_across_zero_too() {
        assert_eq!(units_apart(1.0, 1.0), 0);
        assert_eq!(units_apart(1.0, f64::from_bits(1.0f64.to_bits() + 1)), 1);
        assert_eq!(units_apart(0.0, -0.0), 0);
        assert_eq!(units_apart(f64::from_bits(1), -f64::from_bits(1)), 2);
        assert_eq!(units_apart(-1.0, f64::from_bits((-1.0f64).to_bits() + 3)), 3);
    }
}
