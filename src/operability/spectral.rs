//! Spectral screening of a study (`--method spectral`, docs/operability.md): each criterion from
//! the machine linearised about its mean working state ([`Linearisation`]), its transfer
//! function from the vessel's RAOs, its response spectrum in the cell's sea state, and its most
//! probable maximum over the cell's realisations (Rayleigh-distributed peaks of a narrow-band
//! Gaussian response).

use std::collections::BTreeMap;
use std::f64::consts::TAU;

use rustfft::num_complex::Complex64;

use super::cells::{stroke_share, Cell, Outcome};
use super::criteria::{Criterion, Maxima};
use super::linearisation::{Channel, Linearisation, DEGREES_OF_FREEDOM};
use super::study::Study;
use crate::sea::{Components, Spectrum};

/// Frequencies of the integration grid over the vessel's RAO table.
const GRID_POINTS: usize = 2001;

/// A channel's response to a sea state: its spectral moments m₀ (unit²) and m₂ (unit²/s²).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Moments {
    pub m0: f64,
    pub m2: f64,
}

impl Moments {
    /// The significant value (the mean of the highest third of the response's amplitudes): 2·√m₀.
    pub fn significant(&self) -> f64 {
        2.0 * self.m0.sqrt()
    }

    /// The mean zero-up-crossing period 2π·√(m₀/m₂) (s).
    pub fn zero_crossing_period(&self) -> f64 {
        TAU * (self.m0 / self.m2).sqrt()
    }

    /// The most probable largest amplitude over `duration` (s): √(2·m₀·ln N) for N = duration / Tz
    /// zero-up-crossings; 0 for a response without energy. `None` when the duration holds at most
    /// one crossing, where the formula does not apply.
    pub fn most_probable_maximum(&self, duration: f64) -> Option<f64> {
        if self.m0 == 0.0 {
            return Some(0.0);
        }
        let crossings = duration / self.zero_crossing_period();
        (crossings > 1.0).then(|| (2.0 * self.m0 * crossings.ln()).sqrt())
    }
}

/// What the screening of a study needs from its linearisation, formed once: each channel's
/// |transfer function|² on a frequency grid for every wave direction a cell draws.
pub struct SpectralModel {
    linearisation: Linearisation,
    /// The integration grid (rad/s), uniform over the vessel's RAO table.
    grid: Vec<f64>,
    /// Keyed by the direction's bits (rad): `[grid point][channel]` of |T|², flattened.
    transfers: BTreeMap<u64, Vec<f64>>,
}

impl SpectralModel {
    /// The channels' transfer functions for every direction of every heading of `study`:
    /// T(ω, β) = Σₖ (gₖ + iω·ġₖ − ω²·g̈ₖ)·Hₖ(ω, β), g the gradients with respect to the vessel's
    /// motion k, its rate and its acceleration.
    pub fn new(study: &Study, linearisation: Linearisation) -> SpectralModel {
        let (low, high) = study.vessel.table.frequency_range();
        let spacing = (high - low) / (GRID_POINTS - 1) as f64;
        // The last point exactly at the table's end, so that the grid stays inside it.
        let grid: Vec<f64> = (0..GRID_POINTS).map(|i| if i + 1 == GRID_POINTS { high } else { low + i as f64 * spacing }).collect();
        let channels = linearisation.mean.len();
        let mut transfers = BTreeMap::new();
        for &heading in &study.headings_deg {
            for (direction, _) in study.spreading.weights(heading.to_radians()) {
                transfers.entry(direction.to_bits()).or_insert_with(|| {
                    let mut powers = Vec::with_capacity(grid.len() * channels);
                    for &omega in &grid {
                        let rao = study.vessel.table.at(omega, direction).expect("the grid lies within the RAO table");
                        for gradient in &linearisation.gradients {
                            let transfer: Complex64 = (0..DEGREES_OF_FREEDOM)
                                .map(|k| Complex64::new(gradient[k][0] - omega * omega * gradient[k][2], omega * gradient[k][1]) * rao[k])
                                .sum();
                            powers.push(transfer.norm_sqr());
                        }
                    }
                    powers
                });
            }
        }
        SpectralModel { linearisation, grid, transfers }
    }

    pub fn linearisation(&self) -> &Linearisation {
        &self.linearisation
    }

    /// Every channel's spectral moments in `cell`'s sea state: ∫∫ |T|²·S(ω)·D(β) dω dβ over the
    /// band the time domain synthesises (its tails cut as `max_tail_energy` allows), by the
    /// trapezoidal rule over the grid points inside it and the spreading's directions.
    pub fn moments(&self, study: &Study, cell: &Cell) -> Result<Vec<Moments>, String> {
        let spectrum = Spectrum::new(study.spectrum, cell.hs, cell.tp, study.gamma).map_err(|e| e.to_string())?;
        let (low, high) = Components::band(&spectrum.cumulative_energy(), &study.vessel, study.max_tail_energy).map_err(|e| e.to_string())?;
        let inside: Vec<usize> = (0..self.grid.len()).filter(|&i| (low..=high).contains(&self.grid[i])).collect();
        let channels = self.linearisation.mean.len();
        let mut moments = vec![Moments::default(); channels];
        let (Some(&first), Some(&last)) = (inside.first(), inside.last()) else {
            return Err(format!("the sea state's band [{low}, {high}] rad/s holds no point of the integration grid"));
        };
        for (direction, weight) in study.spreading.weights(cell.heading_deg.to_radians()) {
            let powers = &self.transfers[&direction.to_bits()];
            for i in first..=last {
                let omega = self.grid[i];
                let width = match i {
                    _ if first == last => 0.0,
                    _ if i == first => 0.5 * (self.grid[i + 1] - omega),
                    _ if i == last => 0.5 * (omega - self.grid[i - 1]),
                    _ => 0.5 * (self.grid[i + 1] - self.grid[i - 1]),
                };
                let density = weight * width * spectrum.density(omega);
                for (m, power) in moments.iter_mut().zip(&powers[i * channels..(i + 1) * channels]) {
                    m.m0 += density * power;
                    m.m2 += density * omega * omega * power;
                }
            }
        }
        Ok(moments)
    }

    /// `cell` screened: each criterion's expected largest |value| over the cell's realisations,
    /// |its calm-water value| plus its most probable maximum amplitude over their whole duration
    /// (the seeds' durations together); the utilisations as in the time domain. The tip's error
    /// takes its three components' energies together (exact when the error keeps one direction,
    /// an upper bound of the norm's maximum otherwise). No duty: that needs the time domain.
    pub fn evaluate(&self, study: &Study, cell: &Cell) -> Outcome {
        let moments = match self.moments(study, cell) {
            Ok(m) => m,
            Err(reason) => return Outcome::NotEvaluated { reason },
        };
        let duration = study.duration * study.seeds.len() as f64;
        let l = &self.linearisation;
        let p = &study.parameters;
        // A channel's most probable largest amplitude about its calm-water value.
        let amplitude = |channel: Channel| -> Result<f64, String> {
            let m = moments[l.index(channel)];
            m.most_probable_maximum(duration).ok_or_else(|| {
                format!("{duration} s of sea state hold at most one zero-up-crossing ({:.1} s) of {channel:?}: too short for its most probable maximum", m.zero_crossing_period())
            })
        };
        let largest = |channel: Channel| -> Result<f64, String> { Ok(l.mean[l.index(channel)].abs() + amplitude(channel)?) };
        // How far into the stroke [low, high] a length of calm-water value `mean` reaches.
        let stroke = |mean: f64, amplitude: f64, low: f64, high: f64| {
            let middle = 0.5 * (low + high);
            stroke_share(middle + (mean - middle).abs() + amplitude, low, high)
        };
        let screened = || -> Result<Maxima, String> {
            let mut maxima = Maxima::default();
            for leg in 0..l.legs {
                let length = l.mean[l.index(Channel::LegLength(leg))];
                maxima.add(Criterion::LegStroke, stroke(length, amplitude(Channel::LegLength(leg))?, p.leg_min, p.leg_max));
                maxima.add(Criterion::LegForce, largest(Channel::LegForce(leg))?);
                maxima.add(Criterion::LegSpeed, largest(Channel::LegSpeed(leg))?);
            }
            maxima.add(Criterion::SlewTorque, largest(Channel::SlewTorque)?);
            maxima.add(Criterion::LuffForce, largest(Channel::LuffForce)?);
            maxima.add(Criterion::TelescopeForce, largest(Channel::TelescopeForce)?);
            let l5 = l.mean[l.index(Channel::TelescopeLength)];
            maxima.add(Criterion::TelescopeStroke, stroke(l5, amplitude(Channel::TelescopeLength)?, p.l5_min, p.l5_max));
            let tip: Vec<usize> = (0..3).map(|k| l.index(Channel::TipError(k))).collect();
            let together = tip.iter().fold(Moments::default(), |sum, &q| Moments { m0: sum.m0 + moments[q].m0, m2: sum.m2 + moments[q].m2 });
            let calm = tip.iter().map(|&q| l.mean[q] * l.mean[q]).sum::<f64>().sqrt();
            let amplitude = together.most_probable_maximum(duration).ok_or_else(|| format!("{duration} s of sea state are too short for the tip error's most probable maximum"))?;
            maxima.add(Criterion::TipError, calm + amplitude);
            Ok(maxima)
        };
        match screened() {
            Ok(maxima) => {
                let utilisations = study.limits.iter().map(|(criterion, limit)| maxima.get(*criterion) / limit).collect();
                Outcome::Evaluated { maxima, utilisations, duty: None }
            }
            Err(reason) => Outcome::NotEvaluated { reason },
        }
    }
}
