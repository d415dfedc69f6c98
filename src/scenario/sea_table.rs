//! A scenario's `[sea]` table: a vessel file, the gangway's base position on it, a sea state and
//! how it is drawn, checked with errors that name the key and its line.
//!
//! ```toml
//! [sea]
//! vessel = "../vessels/barge-60m.toml"  # relative to the scenario file
//! p_base = [20.0, -6.0, 4.0]   # m, the gangway's base position in V (x bow, y port, z up)
//! spectrum = "jonswap"         # jonswap | pierson-moskowitz
//! hs = 2.5                     # m
//! tp = 8.0                     # s
//! gamma = 3.3                  # optional: DNV-RP-C205's rule from Tp/√Hs when absent
//! direction_deg = 150.0        # mean direction the waves travel towards (180 = head seas)
//! spreading = 4.0              # optional: cos^n exponent; 0 or absent = long-crested
//! directions = 9               # optional: directions of a spread sea (default 9)
//! seed = 1                     # optional (default 1)
//! frequencies = 512            # optional: frequency components (default 512)
//! amplitudes = "deterministic" # optional: deterministic | random
//! max_tail_energy = 0.01       # optional: the spectrum's energy its tails may leave out
//! ```

use std::path::Path;
use std::sync::Arc;

use nalgebra::Vector3;
use serde::Deserialize;
use toml::Spanned;

use super::source::{ScenarioError, Source};
use super::ship_motion::SeaMotion;
use crate::sea::{Amplitudes, Components, SeaState, Spectrum, SpectrumKind, Spreading, SynthesisSettings};
use crate::machine::readable_number;
use crate::vessel::Vessel;

/// The most frequency components a sea is drawn into.
pub const MAX_FREQUENCIES: i64 = 1 << 16;

/// The most directions of a spread sea (the rule of [`crate::sea::Spreading::checked`]).
pub use crate::sea::MAX_DIRECTIONS;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct SeaSpec {
    vessel: Spanned<String>,
    p_base: Spanned<[f64; 3]>,
    spectrum: Spanned<String>,
    hs: Spanned<f64>,
    tp: Spanned<f64>,
    #[serde(default)]
    gamma: Option<Spanned<f64>>,
    direction_deg: Spanned<f64>,
    #[serde(default)]
    spreading: Option<Spanned<f64>>,
    #[serde(default)]
    directions: Option<Spanned<i64>>,
    #[serde(default)]
    seed: Option<Spanned<i64>>,
    #[serde(default)]
    frequencies: Option<Spanned<i64>>,
    #[serde(default)]
    amplitudes: Option<Spanned<String>>,
    #[serde(default)]
    max_tail_energy: Option<Spanned<f64>>,
}

impl Source<'_> {
    /// The `[sea]` table's sea on its vessel, drawn for a run of `steps` steps of `time_step` (s).
    pub(super) fn sea(&self, spec: &SeaSpec, steps: u64, time_step: f64) -> Result<Arc<SeaMotion>, ScenarioError> {
        let directory = Path::new(self.file).parent().unwrap_or(Path::new(""));
        let vessel_path = directory.join(spec.vessel.get_ref());
        let vessel = Vessel::load(&vessel_path).map_err(|e| self.error(spec.vessel.span(), format!("`sea.vessel`: {e}")))?;
        let p_base = *spec.p_base.get_ref();
        if p_base.iter().any(|x| !x.is_finite() || x.abs() > 1000.0) {
            return Err(self.error(spec.p_base.span(), format!("`sea.p_base` must be three finite numbers within 1000 m of the reference point, found {p_base:?}")));
        }
        let kind: SpectrumKind = spec.spectrum.get_ref().parse().map_err(|e: String| self.error(spec.spectrum.span(), format!("`sea.spectrum`: {e}")))?;
        let gamma = spec.gamma.as_ref().map(|g| *g.get_ref());
        let spectrum = Spectrum::new(kind, *spec.hs.get_ref(), *spec.tp.get_ref(), gamma).map_err(|e| {
            use crate::sea::SpectrumError::*;
            let span = match e {
                Height(_) => spec.hs.span(),
                Period(_) | Breaking { .. } => spec.tp.span(),
                PeakEnhancement(_) | GammaForPiersonMoskowitz => spec.gamma.as_ref().map_or(spec.spectrum.span(), |g| g.span()),
            };
            self.error(span, format!("[sea]: {e}"))
        })?;
        let direction = *spec.direction_deg.get_ref();
        if !direction.is_finite() || !(0.0..360.0).contains(&direction) {
            return Err(self.error(spec.direction_deg.span(), format!("`sea.direction_deg` must be in [0, 360), found {}", readable_number(direction))));
        }
        let spreading = Spreading::checked(spec.spreading.as_ref().map(|s| *s.get_ref()), spec.directions.as_ref().map(|d| *d.get_ref())).map_err(|e| {
            let span = match e.key() {
                "spreading" => spec.spreading.as_ref().map(Spanned::span),
                _ => spec.directions.as_ref().map(Spanned::span),
            };
            // The scenario's keys are those of its `[sea]` table.
            self.error(span.unwrap_or(0..0), e.to_string().replacen(&format!("`{}`", e.key()), &format!("`sea.{}`", e.key()), 1))
        })?;
        let seed = match &spec.seed {
            Some(s) if *s.get_ref() < 0 => return Err(self.error(s.span(), format!("`sea.seed` must not be negative, found {}", s.get_ref()))),
            Some(s) => *s.get_ref() as u64,
            None => SynthesisSettings::default().seed,
        };
        let frequencies = match &spec.frequencies {
            Some(f) if !(16..=MAX_FREQUENCIES).contains(f.get_ref()) => {
                return Err(self.error(f.span(), format!("`sea.frequencies` must be from 16 to {MAX_FREQUENCIES}, found {}", f.get_ref())));
            }
            Some(f) => *f.get_ref() as usize,
            None => SynthesisSettings::default().frequencies,
        };
        let amplitudes = match spec.amplitudes.as_ref().map(|a| (a.get_ref().as_str(), a.span())) {
            None | Some(("deterministic", _)) => Amplitudes::Deterministic,
            Some(("random", _)) => Amplitudes::Random,
            Some((other, span)) => return Err(self.error(span, format!("`sea.amplitudes` = \"{other}\": use \"deterministic\" or \"random\""))),
        };
        let max_tail_energy = match &spec.max_tail_energy {
            Some(m) if !(*m.get_ref() > 0.0 && *m.get_ref() < 0.5) => {
                return Err(self.error(m.span(), format!("`sea.max_tail_energy` must be a fraction above 0 and below 0.5, found {}", readable_number(*m.get_ref()))));
            }
            Some(m) => *m.get_ref(),
            None => SynthesisSettings::default().max_tail_energy,
        };
        let settings = SynthesisSettings { seed, frequencies, amplitudes, max_tail_energy };
        let sea = SeaState { spectrum, direction: direction.to_radians(), spreading };
        let components = Components::draw(&sea, &vessel, &settings, steps, time_step).map_err(|e| self.error(spec.vessel.span(), format!("[sea]: {e}")))?;
        let vessel_file = spec.vessel.get_ref().clone();
        Ok(Arc::new(SeaMotion::new(vessel, vessel_file, Vector3::from(p_base), sea, settings, gamma.is_some(), components, steps)))
    }
}
