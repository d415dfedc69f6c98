//! The random numbers of a sea state and of a motion reference unit's noise: SplitMix64 (Steele,
//! Lea and Flood, "Fast splittable pseudorandom number generators", OOPSLA 2014), the same
//! sequence on every machine for a seed, and standard normal numbers drawn from it by the
//! Box–Muller transform.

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

    /// Two independent standard normal numbers (mean 0, variance 1) by the Box–Muller
    /// transform: a radius √(−2·ln U) (U uniform in (0, 1], so the radius is finite) at a
    /// uniform angle θ, as (r·cos θ, r·sin θ). Two outputs of the generator per pair.
    pub fn next_normal_pair(&mut self) -> (f64, f64) {
        let radius = (-2.0 * self.next_unit().ln()).sqrt();
        let (sin, cos) = self.next_angle().sin_cos();
        (radius * cos, radius * sin)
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

    #[test]
    fn box_muller_normals_have_the_moments_of_a_standard_normal_and_are_uncorrelated() {
        // A standard normal's moments: E[z] = 0, E[z²] = 1, E[z³] = 0, E[z⁴] = 3; the pair's
        // members independent (E[z₁·z₂] = 0). Over n draws the sample moments' standard errors
        // are √(Var/n): 1, √2, √15 and √96 over √n for the first four; the tolerances are five of them.
        let n = 400_000;
        let mut random = SplitMix64::new(2024);
        let (mut m1, mut m2, mut m3, mut m4, mut cross) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for _ in 0..n / 2 {
            let (a, b) = random.next_normal_pair();
            assert!(a.is_finite() && b.is_finite());
            for z in [a, b] {
                m1 += z;
                m2 += z * z;
                m3 += z * z * z;
                m4 += z * z * z * z;
            }
            cross += a * b;
        }
        let count = n as f64;
        let (m1, m2, m3, m4, cross) = (m1 / count, m2 / count, m3 / count, m4 / count, cross / (count / 2.0));
        let standard_error = |variance: f64, samples: f64| 5.0 * (variance / samples).sqrt();
        assert!(m1.abs() < standard_error(1.0, count), "mean {m1}");
        assert!((m2 - 1.0).abs() < standard_error(2.0, count), "variance {m2}");
        assert!(m3.abs() < standard_error(15.0, count), "third moment {m3}");
        assert!((m4 - 3.0).abs() < standard_error(96.0, count), "fourth moment {m4}");
        assert!(cross.abs() < standard_error(1.0, count / 2.0), "pair correlation {cross}");
    }
}
