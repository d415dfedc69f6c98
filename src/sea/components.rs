//! A sea state drawn into wave components and their responses: frequencies on a grid that does
//! not repeat within the run, amplitudes from the spectrum, phases from the seed, and each
//! component's response at the vessel's reference point O by the vessel's RAOs.
//!
//! Every component has a frequency of its own, also in a spread sea: its directions are dealt
//! out over consecutive frequencies (each block of as many frequencies as directions holds each
//! direction once, in a seeded order). Components sharing a frequency would add up with random
//! relative phases into a single one of random amplitude; distinct frequencies keep a record's
//! variance that of the spectrum for every seed, with deterministic amplitudes.

use std::f64::consts::TAU;

use rustfft::num_complex::Complex64;
use thiserror::Error;

use super::random::SplitMix64;
use super::spectrum::{CumulativeEnergy, Spectrum};
use super::spreading::Spreading;
use crate::vessel::Vessel;

/// How the components' amplitudes follow from the spectrum.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Amplitudes {
    /// a = √(2·S(ω)·D(β)·Δω·Δβ): the record's variance is the spectrum's for every seed.
    Deterministic,
    /// The same times a Rayleigh factor √(−ln U) (U uniform in (0, 1]): Gaussian sea surfaces
    /// whose variance itself varies from seed to seed, as a real sea's does.
    Random,
}

impl Amplitudes {
    pub fn name(self) -> &'static str {
        match self {
            Amplitudes::Deterministic => "deterministic",
            Amplitudes::Random => "random",
        }
    }
}

/// A sea state: its spectrum and how it spreads about its mean direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SeaState {
    pub spectrum: Spectrum,
    /// Mean direction the waves travel towards (rad, from x towards y of the vessel).
    pub direction: f64,
    pub spreading: Spreading,
}

/// How a sea state is drawn into components.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SynthesisSettings {
    /// The random sequence's seed (SplitMix64).
    pub seed: u64,
    /// How many frequencies per direction: every component has a frequency of its own, so a
    /// spread sea of d directions has d times as many.
    pub frequencies: usize,
    pub amplitudes: Amplitudes,
    /// The largest fraction of the spectrum's energy its two tails may leave out (half each side).
    pub max_tail_energy: f64,
}

impl Default for SynthesisSettings {
    fn default() -> SynthesisSettings {
        SynthesisSettings { seed: 1, frequencies: 512, amplitudes: Amplitudes::Deterministic, max_tail_energy: 0.01 }
    }
}

/// A sea state the vessel's table cannot answer.
#[derive(Debug, Error, PartialEq)]
pub enum ComponentsError {
    #[error(
        "vessel `{vessel}`: the sea state needs frequencies {side} {omega:.4} rad/s (beyond it lies {share:.2} % of the spectrum's energy, half the allowed `max_tail_energy`), outside its RAO table's range [{low}, {high}] rad/s: allow a larger `max_tail_energy` or use a table that reaches further"
    )]
    OutsideTable { vessel: String, side: &'static str, omega: f64, share: f64, low: f64, high: f64 },
    /// A component's frequency rounded to the record's grid fell outside the RAO table.
    #[error("vessel `{vessel}`: a wave component at {omega:.4} rad/s, rounded to the record's frequency grid, lies outside its RAO table's range [{low}, {high}] rad/s: use a table that reaches a little further")]
    ComponentOutsideTable { vessel: String, omega: f64, low: f64, high: f64 },
    /// The spectrum's energy is not a positive finite number (Hs so small that Hs² underflows).
    #[error("the spectrum's energy m₀ = {} m² is not a positive finite number: no sea to draw", crate::machine::readable_number(*m0))]
    NoEnergy { m0: f64 },
}

/// One wave component of a drawn sea and the vessel's response to it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrequencyComponent {
    /// Angular frequency (rad/s), an integer multiple `grid_index` of the record's grid step.
    pub omega: f64,
    pub grid_index: u64,
    /// Direction the component travels towards (rad, from x towards y of the vessel).
    pub direction: f64,
    /// Complex amplitudes at O: surge, sway, heave (m), roll, pitch, yaw (rad), then the wave
    /// elevation (m); the motion is Re(c·e^{iωt}).
    pub response: [Complex64; 7],
}

/// A sea state drawn for one run.
#[derive(Clone, Debug, PartialEq)]
pub struct Components {
    pub frequencies: Vec<FrequencyComponent>,
    /// The frequencies' spacing Δω (rad/s) and their band [low, high] (rad/s).
    pub spacing: f64,
    pub band: (f64, f64),
    /// How many wave components (frequencies per direction times directions), each at a
    /// frequency of its own.
    pub wave_components: usize,
    /// The fraction of the spectrum's m₀ outside the band.
    pub tail_energy: f64,
    /// The spectrum's m₀ (m²).
    pub spectrum_m0: f64,
    /// The grid: frequencies are multiples of 2π/(`grid_size`·`time_step`); the record repeats
    /// after `grid_size` steps, no fewer than the run's.
    pub grid_size: usize,
    pub time_step: f64,
}

/// The smallest 2ᵃ·3ᵇ·5ᶜ at least `n`: a length the FFT transforms fast.
pub fn smooth_length(n: usize) -> usize {
    let mut best = usize::MAX;
    let mut p2 = 1usize;
    while p2 < 2 * n.max(1) {
        let mut p3 = p2;
        while p3 < 2 * n.max(1) {
            let mut p5 = p3;
            while p5 < n {
                p5 *= 5;
            }
            best = best.min(p5);
            p3 *= 3;
        }
        p2 *= 2;
    }
    best
}

/// Puts `items` in a random order (Fisher–Yates).
fn shuffle(items: &mut [usize], random: &mut SplitMix64) {
    for i in (1..items.len()).rev() {
        let j = (random.next_u64() % (i as u64 + 1)) as usize;
        items.swap(i, j);
    }
}

impl Components {
    /// Draws `sea` for a run of `steps` steps of `time_step` (s) on `vessel`.
    pub fn draw(sea: &SeaState, vessel: &Vessel, settings: &SynthesisSettings, steps: u64, time_step: f64) -> Result<Components, ComponentsError> {
        let energy = sea.spectrum.cumulative_energy();
        let (low, high) = Components::band(&energy, vessel, settings.max_tail_energy)?;
        let directions = sea.spreading.weights(sea.direction);
        // Every component has a frequency of its own: `frequencies` per direction, the
        // directions dealt out over each block of consecutive frequencies in a seeded order.
        let count = settings.frequencies * directions.len();
        let spacing = (high - low) / count as f64;
        // The grid step at most the spacing, so that the nominal frequencies, half a spacing
        // inside the band and a spacing apart, snap to distinct multiples within the band; and
        // the record at least the run.
        let needed = (TAU / (spacing * time_step)).ceil() as usize;
        let grid_size = smooth_length(needed.max(steps as usize + 1));
        let grid_step = TAU / (grid_size as f64 * time_step);
        let mut random = SplitMix64::new(settings.seed);
        let mut order: Vec<usize> = (0..directions.len()).collect();
        let mut frequencies = Vec::with_capacity(count);
        for i in 0..count {
            let slot = i % directions.len();
            if slot == 0 {
                shuffle(&mut order, &mut random);
            }
            let (direction, weight) = directions[order[slot]];
            let nominal = low + (i as f64 + 0.5) * spacing;
            // Distinct even where rounding meets a tie between two neighbours.
            let grid_index = ((nominal / grid_step).round() as u64).max(frequencies.last().map_or(0, |f: &FrequencyComponent| f.grid_index + 1));
            let omega = grid_index as f64 * grid_step;
            let rayleigh = match settings.amplitudes {
                Amplitudes::Deterministic => 1.0,
                Amplitudes::Random => (-random.next_unit().ln()).sqrt(),
            };
            // The block of `directions` frequencies carries S·D over its width for each direction.
            let amplitude = (2.0 * sea.spectrum.density(omega) * weight * directions.len() as f64 * spacing).sqrt() * rayleigh;
            let wave = Complex64::from_polar(amplitude, random.next_angle());
            // Inside the band, which lies inside the table ([`Components::band`]); a frequency
            // rounded out of it is refused, never extrapolated.
            let Some(rao) = vessel.table.at(omega, direction) else {
                let (low, high) = vessel.table.frequency_range();
                return Err(ComponentsError::ComponentOutsideTable { vessel: vessel.name.clone(), omega, low, high });
            };
            let response = [wave * rao[0], wave * rao[1], wave * rao[2], wave * rao[3], wave * rao[4], wave * rao[5], wave];
            frequencies.push(FrequencyComponent { omega, grid_index, direction, response });
        }
        Ok(Components {
            frequencies,
            spacing,
            band: (low, high),
            wave_components: count,
            tail_energy: 1.0 - (energy.below(high) - energy.below(low)) / energy.total,
            spectrum_m0: energy.total,
            grid_size,
            time_step,
        })
    }

    /// The band [low, high] (rad/s) of a spectrum of cumulative energy `energy` that leaves
    /// out half of `max_tail_energy` at either end; refused when it reaches beyond the vessel's
    /// RAO table.
    pub fn band(energy: &CumulativeEnergy, vessel: &Vessel, max_tail_energy: f64) -> Result<(f64, f64), ComponentsError> {
        if !(energy.total.is_finite() && energy.total > 0.0) {
            return Err(ComponentsError::NoEnergy { m0: energy.total });
        }
        let half_tail = 0.5 * max_tail_energy;
        let (low, high) = (energy.quantile(half_tail), energy.quantile(1.0 - half_tail));
        let (table_low, table_high) = vessel.table.frequency_range();
        let outside = |side: &'static str, omega: f64| ComponentsError::OutsideTable {
            vessel: vessel.name.clone(),
            side,
            omega,
            share: 100.0 * half_tail,
            low: table_low,
            high: table_high,
        };
        if !(low >= table_low) {
            return Err(outside("down to", low));
        }
        if !(high <= table_high) {
            return Err(outside("up to", high));
        }
        Ok((low, high))
    }

    /// The record's period (s): it does not repeat within it.
    pub fn record_period(&self) -> f64 {
        self.grid_size as f64 * self.time_step
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn smooth_lengths_are_the_smallest_products_of_two_three_and_five() {
        assert_eq!(smooth_length(1), 1);
        assert_eq!(smooth_length(7), 8);
        assert_eq!(smooth_length(1_080_001), 1_093_500);
        for n in [11, 97, 1000, 6001, 1_080_001] {
            let m = smooth_length(n);
            let mut rest = m;
            for p in [2, 3, 5] {
                while rest % p == 0 {
                    rest /= p;
                }
            }
            assert_eq!(rest, 1, "{m}");
            assert!(m >= n && (n..m).all(|k| {
                let mut r = k;
                for p in [2, 3, 5] {
                    while r % p == 0 {
                        r /= p;
                    }
                }
                r != 1
            }));
        }
    }
}
