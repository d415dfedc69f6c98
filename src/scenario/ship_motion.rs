//! What moves the deck in a scenario: sums of sinusoids written in the file (`[ship]`), or an
//! irregular sea on a vessel (`[sea]`), whose record is synthesised once per run and shared by
//! every scheme and sweep case.

use std::sync::{Arc, OnceLock};

use nalgebra::{Matrix3, Vector3};
use rustfft::num_complex::Complex64;
use rustfft::FftPlanner;
use serde_json::{json, Value};

use super::sinusoids::Motion;
use crate::machine::DeckMotion;
use crate::math::{acceleration, rate, Jet};
use crate::sea::{deck_motion, deck_motion_and_rotation, Components, Method, SeaRecord, SeaState, SynthesisSettings};
use crate::vessel::Vessel;

/// The deck's motion in a scenario.
#[derive(Clone, Debug, PartialEq)]
pub enum ShipMotion {
    /// Surge, sway, heave (m) and roll, pitch, yaw (rad) of the deck, each a constant plus
    /// sinusoids.
    Sinusoids([Motion; 6]),
    /// An irregular sea on a vessel.
    Sea(Arc<SeaMotion>),
}

impl Default for ShipMotion {
    fn default() -> ShipMotion {
        ShipMotion::Sinusoids(Default::default())
    }
}

/// An irregular sea acting on a vessel that carries the gangway at `p_base`.
#[derive(Debug)]
pub struct SeaMotion {
    pub vessel: Vessel,
    /// The vessel file as the scenario names it.
    pub vessel_file: String,
    /// The gangway's base position on the vessel (m, in V).
    pub p_base: Vector3<f64>,
    pub sea: SeaState,
    pub settings: SynthesisSettings,
    /// Whether γ was given or follows DNV's rule.
    pub gamma_given: bool,
    pub components: Components,
    /// Steps of the run the record covers (after t = 0).
    pub steps: u64,
    record: OnceLock<SeaRecord>,
}

impl PartialEq for SeaMotion {
    fn eq(&self, other: &SeaMotion) -> bool {
        (&self.vessel, &self.vessel_file, &self.p_base, &self.sea, &self.settings, &self.components, self.steps)
            == (&other.vessel, &other.vessel_file, &other.p_base, &other.sea, &other.settings, &other.components, other.steps)
    }
}

impl SeaMotion {
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        vessel: Vessel,
        vessel_file: String,
        p_base: Vector3<f64>,
        sea: SeaState,
        settings: SynthesisSettings,
        gamma_given: bool,
        components: Components,
        steps: u64,
    ) -> SeaMotion {
        SeaMotion { vessel, vessel_file, p_base, sea, settings, gamma_given, components, steps, record: OnceLock::new() }
    }

    /// The vessel's motion at O and the wave elevation at every step, synthesised on first use.
    pub fn record(&self) -> &SeaRecord {
        self.record.get_or_init(|| SeaRecord::synthesize(&self.components, self.steps))
    }

    /// The deck's motion at step `step`.
    pub fn deck(&self, step: u64) -> DeckMotion {
        deck_motion(&self.record().sample(step as usize), &self.p_base)
    }

    /// The deck's motion at step `step` and its orientation R_S on time jets.
    pub fn deck_and_rotation(&self, step: u64) -> (DeckMotion, Matrix3<Jet>) {
        deck_motion_and_rotation(&self.record().sample(step as usize), &self.p_base)
    }

    /// The wave elevation at O (m) at step `step`.
    pub fn elevation(&self, step: u64) -> f64 {
        self.record().sample(step as usize).elevation
    }

    /// The realised significant wave height 4·√m₀ (m) of the record's elevation, m₀ its variance.
    pub fn realised_hs(&self) -> f64 {
        let record = self.record();
        let n = record.len() as f64;
        let mean = record.elevations().sum::<f64>() / n;
        let variance = record.elevations().map(|e| (e - mean) * (e - mean)).sum::<f64>() / n;
        4.0 * variance.sqrt()
    }

    /// The realised peak period (s) and the width (rad/s) of the bands it was found with: where
    /// the record's elevation periodogram, averaged over a sliding band 5 % of the record's mean
    /// frequency m₁/m₀ wide, is largest. A narrower band would find the noise of a flat-topped
    /// spectrum (Pierson–Moskowitz falls 1 % within 3 % of its peak). The periodogram takes the
    /// record's first 2ᵃ·3ᵇ·5ᶜ samples, as many as it has (a run's steps are such a number).
    pub fn realised_tp(&self) -> (f64, f64) {
        let record = self.record();
        // The longest 2ᵃ·3ᵇ·5ᶜ samples of the record, which the FFT transforms fast.
        let n = largest_smooth_length(record.len());
        let mut buffer: Vec<Complex64> = record.elevations().take(n).map(|e| Complex64::new(e, 0.0)).collect();
        FftPlanner::new().plan_fft_forward(n).process(&mut buffer);
        let bin = std::f64::consts::TAU / (n as f64 * self.components.time_step);
        let power: Vec<f64> = buffer[..=n / 2].iter().map(|x| x.norm_sqr()).collect();
        let (m0, m1) = power.iter().enumerate().skip(1).fold((0.0, 0.0), |(m0, m1), (k, p)| (m0 + p, m1 + p * k as f64 * bin));
        let width = 0.05 * m1 / m0;
        let window = ((width / bin).round() as usize).clamp(1, power.len() - 1);
        let (mut best, mut best_sum) = (1, f64::NEG_INFINITY);
        let mut sum: f64 = power[1..1 + window].iter().sum();
        for start in 1..power.len() - window {
            if sum > best_sum {
                (best, best_sum) = (start, sum);
            }
            sum += power[start + window] - power[start];
        }
        let centre = best as f64 + 0.5 * (window as f64 - 1.0);
        (std::f64::consts::TAU / (centre * bin), window as f64 * bin)
    }

    /// What `summary.json` says of the sea state: its definition, how it was drawn, what was
    /// realised.
    pub fn summary(&self) -> Value {
        let spectrum = &self.sea.spectrum;
        let c = &self.components;
        let warnings: Vec<String> = spectrum.range_warning().into_iter().collect();
        let (tp, tp_band) = self.realised_tp();
        json!({
            "vessel": self.vessel.name,
            "vessel_file": self.vessel_file,
            "p_base": [self.p_base.x, self.p_base.y, self.p_base.z],
            "spectrum": spectrum.kind.name(),
            "hs": spectrum.hs,
            "tp": spectrum.tp,
            "gamma": spectrum.gamma,
            "gamma_from": if self.gamma_given { "scenario" } else { "DNV-RP-C205 rule from Tp/sqrt(Hs)" },
            "spectrum_hs": 4.0 * c.spectrum_m0.sqrt(),
            "direction_deg": self.sea.direction.to_degrees(),
            "spreading_exponent": self.sea.spreading.exponent,
            "directions": self.sea.spreading.directions,
            "seed": self.settings.seed,
            "random_generator": "SplitMix64",
            "frequencies_per_direction": self.settings.frequencies,
            "wave_components": c.wave_components,
            "amplitudes": self.settings.amplitudes.name(),
            "band": [c.band.0, c.band.1],
            "frequency_spacing": c.spacing,
            "tail_energy_cut": c.tail_energy,
            "max_tail_energy": self.settings.max_tail_energy,
            "record_period": c.record_period(),
            "synthesis": match SeaRecord::cheaper_method(c, self.steps) { Method::Fft => "inverse FFT", Method::Phasors => "phasors" },
            "realised": { "hs": self.realised_hs(), "tp": tp, "tp_band_width": tp_band },
            "warnings": warnings,
        })
    }
}

/// The largest 2ᵃ·3ᵇ·5ᶜ at most `n` (n ≥ 1).
fn largest_smooth_length(n: usize) -> usize {
    let mut best = 1;
    let mut p2 = 1usize;
    while p2 <= n {
        let mut p3 = p2;
        while p3 <= n {
            let mut p5 = p3;
            while p5 * 5 <= n {
                p5 *= 5;
            }
            best = best.max(p5);
            p3 *= 3;
        }
        p2 *= 2;
    }
    best
}

impl ShipMotion {
    /// The deck's motion at step `step` of `time_step` (s).
    pub fn deck(&self, step: u64, time_step: f64) -> DeckMotion {
        match self {
            ShipMotion::Sinusoids(motion) => {
                let t = step as f64 * time_step;
                let jets: [Jet; 6] = std::array::from_fn(|k| motion[k].at(t));
                DeckMotion { pose: jets.map(|j| j.re), rate: jets.map(rate), acceleration: jets.map(acceleration) }
            }
            ShipMotion::Sea(sea) => sea.deck(step),
        }
    }

    /// The deck's motion at step `step` of `time_step` (s), and its orientation R_S on time jets
    /// when forming the motion formed it too (a sea's transfer does).
    pub fn deck_and_rotation(&self, step: u64, time_step: f64) -> (DeckMotion, Option<Matrix3<Jet>>) {
        match self {
            ShipMotion::Sea(sea) => {
                let (deck, rotation) = sea.deck_and_rotation(step);
                (deck, Some(rotation))
            }
            _ => (self.deck(step, time_step), None),
        }
    }

    /// The sea, when the deck moves in one.
    pub fn sea(&self) -> Option<&SeaMotion> {
        match self {
            ShipMotion::Sinusoids(_) => None,
            ShipMotion::Sea(sea) => Some(sea),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_largest_smooth_length_is_the_largest_product_of_two_three_and_five() {
        assert_eq!(largest_smooth_length(1), 1);
        assert_eq!(largest_smooth_length(216_001), 216_000);
        assert_eq!(largest_smooth_length(1_080_001), 1_080_000);
        assert_eq!(largest_smooth_length(17), 16);
        assert_eq!(largest_smooth_length(7), 6);
    }
}
