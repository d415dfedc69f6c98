//! Directional spreading: cos^n about the mean direction with DNV-RP-C205's normalisation,
//! D(θ) = Γ(1 + n/2) / (√π·Γ(1/2 + n/2)) · cosⁿ(θ − θ_mean) for |θ − θ_mean| ≤ π/2.

use std::f64::consts::PI;

use thiserror::Error;

/// The most directions a spread sea may be built from.
pub const MAX_DIRECTIONS: i64 = 360;

/// The directions a spread sea is built from when a file does not say.
pub const DEFAULT_DIRECTIONS: usize = 9;

/// The largest cosⁿ exponent taken: at n = 100 the sea's energy lies within about ±10° of its
/// mean direction, already a long-crested sea to any vessel (DNV-RP-C205 gives 2 to 4 for wind
/// seas, 6 and more for swell).
pub const MAX_EXPONENT: f64 = 100.0;

/// A spreading a file gives that no sea has; the key it names is `spreading` or `directions`.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum SpreadingError {
    #[error("`spreading` (the cos^n exponent) must be finite and from 0 to {MAX_EXPONENT}, found {}", crate::machine::readable_number(*.0))]
    Exponent(f64),
    #[error("`directions` must be from 1 to {MAX_DIRECTIONS}, found {0}")]
    Directions(i64),
    #[error("`directions` needs a `spreading` exponent above 0: a long-crested sea has one direction")]
    DirectionsWithoutSpreading,
}

impl SpreadingError {
    /// The key the error is about: `spreading` or `directions`.
    pub fn key(&self) -> &'static str {
        match self {
            SpreadingError::Exponent(_) => "spreading",
            SpreadingError::Directions(_) | SpreadingError::DirectionsWithoutSpreading => "directions",
        }
    }
}

/// How the sea's energy spreads over directions.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spreading {
    /// The exponent n of cosⁿ; 0 is a long-crested sea (one direction).
    pub exponent: f64,
    /// How many directions the spread sea is built from (1 when long-crested).
    pub directions: usize,
}

impl Spreading {
    /// A long-crested sea: every wave travels in the mean direction.
    pub const LONG_CRESTED: Spreading = Spreading { exponent: 0.0, directions: 1 };

    /// The spreading a scenario's `[sea]` or a study gives by its `spreading` exponent and
    /// `directions` count, checked by the same rules for both: the exponent from 0 to
    /// [`MAX_EXPONENT`] (0 when absent, a long-crested sea), the count from 1 to
    /// [`MAX_DIRECTIONS`] and only with an exponent above 0 ([`DEFAULT_DIRECTIONS`] when absent).
    pub fn checked(exponent: Option<f64>, directions: Option<i64>) -> Result<Spreading, SpreadingError> {
        let exponent = exponent.unwrap_or(0.0);
        if !(exponent.is_finite() && (0.0..=MAX_EXPONENT).contains(&exponent)) {
            return Err(SpreadingError::Exponent(exponent));
        }
        let directions = match directions {
            Some(d) if !(1..=MAX_DIRECTIONS).contains(&d) => return Err(SpreadingError::Directions(d)),
            Some(_) if exponent == 0.0 => return Err(SpreadingError::DirectionsWithoutSpreading),
            Some(d) => d as usize,
            None if exponent == 0.0 => 1,
            None => DEFAULT_DIRECTIONS,
        };
        Ok(Spreading { exponent, directions })
    }

    /// The directions (rad) and their weights (summing to 1) about `mean` (rad): `directions`
    /// equal sectors of the half circle about the mean, each weighted by D at its centre times
    /// its width, normalised so that the sea keeps its energy.
    pub fn weights(&self, mean: f64) -> Vec<(f64, f64)> {
        if self.exponent == 0.0 || self.directions <= 1 {
            return vec![(mean, 1.0)];
        }
        let width = PI / self.directions as f64;
        let raw: Vec<(f64, f64)> = (0..self.directions)
            .map(|d| {
                let offset = -0.5 * PI + (d as f64 + 0.5) * width;
                (mean + offset, density(self.exponent, offset) * width)
            })
            .collect();
        let total: f64 = raw.iter().map(|(_, w)| w).sum();
        raw.into_iter().map(|(direction, w)| (direction, w / total)).collect()
    }
}

/// The spreading function D (1/rad) of exponent `n` at `offset` (rad) from the mean direction.
pub fn density(n: f64, offset: f64) -> f64 {
    if offset.abs() > 0.5 * PI {
        return 0.0;
    }
    normalisation(n) * offset.cos().powf(n)
}

/// Γ(1 + n/2) / (√π·Γ(1/2 + n/2)): what makes ∫ D dθ over the half circle 1.
pub fn normalisation(n: f64) -> f64 {
    (ln_gamma(1.0 + 0.5 * n) - ln_gamma(0.5 + 0.5 * n)).exp() / PI.sqrt()
}

/// ln Γ(x) for x > 0: the argument raised above 30 by Γ(x + 1) = x·Γ(x), then Stirling's series
/// to the x⁻⁷ term (its next term is below 1e-16 there).
fn ln_gamma(mut x: f64) -> f64 {
    let mut shift = 0.0;
    while x < 30.0 {
        shift -= x.ln();
        x += 1.0;
    }
    let inverse = 1.0 / x;
    let inverse2 = inverse * inverse;
    let series = inverse * (1.0 / 12.0 - inverse2 * (1.0 / 360.0 - inverse2 * (1.0 / 1260.0 - inverse2 / 1680.0)));
    shift + (x - 0.5) * x.ln() - x + 0.5 * (2.0 * PI).ln() + series
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_normalisation_has_its_closed_forms() {
        // ∫ cos² over the half circle is π/2, ∫ cos⁴ is 3π/8, ∫ cos⁰ is π.
        assert!((normalisation(2.0) - 2.0 / PI).abs() < 1e-13);
        assert!((normalisation(4.0) - 8.0 / (3.0 * PI)).abs() < 1e-13);
        assert!((normalisation(0.0) - 1.0 / PI).abs() < 1e-13);
        // Γ(1/2) = √π and Γ(5) = 24.
        assert!((ln_gamma(0.5) - PI.sqrt().ln()).abs() < 1e-13);
        assert!((ln_gamma(5.0) - 24f64.ln()).abs() < 1e-13);
    }

    #[test]
    fn the_spreading_function_integrates_to_one() {
        for n in [0.5, 1.0, 2.0, 3.7, 10.0, 30.0] {
            // Midpoint rule on 20,000 sectors of the half circle.
            let sectors = 20_000;
            let width = PI / sectors as f64;
            let integral: f64 = (0..sectors).map(|d| density(n, -0.5 * PI + (d as f64 + 0.5) * width) * width).sum();
            // cos^n with n < 1 has an infinite slope at ±π/2, where the midpoint rule converges slowly.
            let tolerance = if n < 1.0 { 2e-7 } else { 5e-9 };
            assert!((integral - 1.0).abs() < tolerance, "n = {n}: {integral}");
        }
    }

    #[test]
    fn weights_sum_to_one_and_centre_on_the_mean() {
        let spreading = Spreading { exponent: 4.0, directions: 9 };
        let weights = spreading.weights(1.0);
        assert_eq!(weights.len(), 9);
        assert!((weights.iter().map(|(_, w)| w).sum::<f64>() - 1.0).abs() < 1e-15);
        assert!((weights[4].0 - 1.0).abs() < 1e-15);
        assert!(weights[4].1 > weights[3].1 && (weights[3].1 - weights[5].1).abs() < 1e-15);
        assert_eq!(Spreading::LONG_CRESTED.weights(0.3), vec![(0.3, 1.0)]);
    }
}
