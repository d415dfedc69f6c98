//! The random numbers of a sea state: SplitMix64 (Steele, Lea and Flood, "Fast splittable
//! pseudorandom number generators", OOPSLA 2014), the same sequence on every machine for a seed.

/// SplitMix64: a 64-bit state advanced by a constant and mixed into each output.
#[derive(Clone, Debug)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// The generator whose first output follows `seed`.
    pub fn new(seed: u64) -> SplitMix64 {
        SplitMix64 { state: seed }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A uniform number in (0, 1]: 53 random bits, never 0 (so that its logarithm is finite).
    pub fn next_unit(&mut self) -> f64 {
        ((self.next_u64() >> 11) + 1) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// A uniform angle in [0, 2π) (rad).
    pub fn next_angle(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (std::f64::consts::TAU / (1u64 << 53) as f64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sequence_is_the_published_one() {
        // The reference outputs for seed 1234567 (as in the algorithm's reference implementations).
        let mut random = SplitMix64::new(1234567);
        let expected = [6457827717110365317, 3203168211198807973, 9817491932198370423, 4593380528125082431, 16408922859458223821];
        for value in expected {
            assert_eq!(random.next_u64(), value);
        }
    }

    #[test]
    fn units_lie_in_the_half_open_interval_and_angles_in_a_turn() {
        let mut random = SplitMix64::new(7);
        for _ in 0..10_000 {
            let (unit, angle) = (random.next_unit(), random.next_angle());
            assert!(unit > 0.0 && unit <= 1.0);
            assert!((0.0..std::f64::consts::TAU).contains(&angle));
        }
    }
}
