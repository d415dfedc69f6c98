//! The motion reference unit (MRU) the compensation acts through: the deck's pose, rates and
//! accelerations as it reports them, at its sample rate, after its latency, with its noise, held
//! by the controller from one report to the next (a zero-order hold). A scenario's or a study's
//! `[sensing]` table, checked with errors that name the key and its line.
//!
//! ```toml
//! [sensing]
//! sample_rate = 20.0            # Hz: reports a second (absent: one every time step)
//! latency = 0.05                # s: a report carries the motion this long before it (absent: 0)
//! noise_position = 0.01         # m: σ of surge, sway, heave; or [σ_surge, σ_sway, σ_heave]
//! noise_angle_deg = 0.02        # σ of roll, pitch, yaw (`noise_angle` in rad); or three
//! noise_velocity = 0.0          # m/s: σ of the position's rates
//! noise_angular_rate = 0.0      # rad/s (or `_deg`): σ of the angles' rates
//! noise_acceleration = 0.0      # m/s²: σ of the position's accelerations
//! noise_angular_acceleration = 0.0   # rad/s² (or `_deg`): σ of the angles' accelerations
//! seed = 1                      # the noise's SplitMix64 seed (absent: 1)
//! ```
//!
//! Report k is issued at t_k = k/sample_rate and carries the true motion at t_k − latency (at
//! t = 0 while t_k < latency: the deck as the unit found it when the run began), plus white
//! Gaussian noise, independent per report, per quantity and per degree of freedom. The sample
//! period and the latency must each be a whole number of time steps (to 1e-9 of a step): the
//! true motion is known at the scenario's steps only (a sea's record is), so reports fall on steps
//! and carry a step's motion, without interpolation.

use std::ops::Range;

use nalgebra::Matrix3;
use serde::Deserialize;
use serde_json::{json, Value};
use toml::Spanned;

use super::ship_motion::ShipMotion;
use crate::duty::Place;
use crate::machine::DeckMotion;
use crate::math::Jet;
use crate::sea::SplitMix64;

/// The most time steps a sample period or a latency may span: counted exactly in an f64 (2⁵³).
/// A latency or a period longer than the run is no error: the unit then reports the deck at
/// t = 0 throughout.
const MAX_SPAN_STEPS: f64 = 9_007_199_254_740_992.0;

/// How far (in time steps) a sample period or a latency may lie from a whole number of steps.
const WHOLE_STEPS_TOLERANCE: f64 = 1e-9;

/// The seed of the noise when the table gives none.
const DEFAULT_SEED: u64 = 1;

/// Three standard deviations as written: one for all three axes, or one each.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(untagged)]
enum Deviations {
    All(f64),
    Each([f64; 3]),
}

/// The `[sensing]` table as written.
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SensingSpec {
    sample_rate: Option<Spanned<f64>>,
    latency: Option<Spanned<f64>>,
    noise_position: Option<Spanned<Deviations>>,
    noise_angle: Option<Spanned<Deviations>>,
    noise_angle_deg: Option<Spanned<Deviations>>,
    noise_velocity: Option<Spanned<Deviations>>,
    noise_angular_rate: Option<Spanned<Deviations>>,
    noise_angular_rate_deg: Option<Spanned<Deviations>>,
    noise_acceleration: Option<Spanned<Deviations>>,
    noise_angular_acceleration: Option<Spanned<Deviations>>,
    noise_angular_acceleration_deg: Option<Spanned<Deviations>>,
    seed: Option<Spanned<i64>>,
}

/// The standard deviations of the white noise on each reported quantity, per degree of freedom
/// in [`DeckMotion`]'s order: surge, sway, heave of the deck origin in W (m, m/s, m/s²), roll,
/// pitch, yaw of S (rad, rad/s, rad/s²).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Noise {
    /// σ of the pose (m, rad).
    pub pose: [f64; 6],
    /// σ of the pose's first time derivatives (m/s, rad/s).
    pub rate: [f64; 6],
    /// σ of the pose's second time derivatives (m/s², rad/s²).
    pub acceleration: [f64; 6],
}

impl Noise {
    /// Whether every standard deviation is zero.
    pub fn is_zero(&self) -> bool {
        self.pose.iter().chain(&self.rate).chain(&self.acceleration).all(|s| *s == 0.0)
    }
}

/// A checked `[sensing]` table: what the motion reference unit reports and when, in time steps
/// of the run it was checked for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sensing {
    /// The reports a second as given (Hz); None: one every time step.
    pub sample_rate: Option<f64>,
    /// Time steps from one report to the next (1: every step).
    pub steps_per_sample: u64,
    /// The age of a report's motion when it is issued (s).
    pub latency: f64,
    /// The latency in time steps.
    pub latency_steps: u64,
    pub noise: Noise,
    /// The noise's SplitMix64 seed.
    pub seed: u64,
}

impl Default for Sensing {
    /// A unit that reports the true motion at every time step, at once and exactly.
    fn default() -> Sensing {
        Sensing { sample_rate: None, steps_per_sample: 1, latency: 0.0, latency_steps: 0, noise: Noise::default(), seed: DEFAULT_SEED }
    }
}

/// Checks a `[sensing]` table, placing each error at its key.
struct Checker<'c, E> {
    prefix: &'c str,
    time_step: f64,
    place: Place<'c, E>,
}

impl<E> Checker<'_, E> {
    fn error(&self, span: Range<usize>, message: String) -> E {
        (self.place)(span, message)
    }

    /// `span_s` (s) as a whole number of time steps, at most [`MAX_SPAN_STEPS`]; `what` names it.
    fn whole_steps(&self, span_s: f64, span: Range<usize>, what: &str) -> Result<u64, E> {
        let ratio = span_s / self.time_step;
        let steps = ratio.round();
        if steps > MAX_SPAN_STEPS {
            return Err(self.error(span, format!("{what} = {span_s} s spans {steps} time steps: at most {MAX_SPAN_STEPS} are counted")));
        }
        if (ratio - steps).abs() > WHOLE_STEPS_TOLERANCE * steps.max(1.0) {
            let message = format!(
                "{what} = {span_s} s is not a whole number of time steps of {} s ({ratio} steps): the true motion is known at the steps only",
                self.time_step
            );
            return Err(self.error(span, message));
        }
        Ok(steps as u64)
    }

    /// The sample rate (Hz) and the steps per sample; every step when absent.
    fn sample_rate(&self, rate: &Option<Spanned<f64>>) -> Result<(Option<f64>, u64), E> {
        let Some(rate) = rate else { return Ok((None, 1)) };
        let (hz, span) = (*rate.get_ref(), rate.span());
        let key = format!("{}sample_rate", self.prefix);
        if !(hz.is_finite() && hz > 0.0) {
            return Err(self.error(span, format!("`{key}` must be positive and finite (Hz), found {}", crate::machine::readable_number(hz))));
        }
        if hz * self.time_step > 1.0 + WHOLE_STEPS_TOLERANCE {
            let message = format!("`{key}` = {hz} Hz is faster than the time steps ({} Hz): the controller acts at the steps only", 1.0 / self.time_step);
            return Err(self.error(span, message));
        }
        let steps = self.whole_steps(1.0 / hz, span, &format!("`{key}` = {hz} Hz: its period"))?;
        Ok((Some(hz), steps.max(1)))
    }

    /// The latency (s) and its time steps; 0 when absent.
    fn latency(&self, latency: &Option<Spanned<f64>>) -> Result<(f64, u64), E> {
        let Some(latency) = latency else { return Ok((0.0, 0)) };
        let (seconds, span) = (*latency.get_ref(), latency.span());
        let key = format!("`{}latency`", self.prefix);
        if !(seconds.is_finite() && seconds >= 0.0) {
            return Err(self.error(span, format!("{key} must be finite and not negative (s), found {}", crate::machine::readable_number(seconds))));
        }
        Ok((seconds, self.whole_steps(seconds, span, &key)?))
    }

    /// Three standard deviations under `key` (each finite, not negative), times `scale`.
    fn deviations(&self, value: &Spanned<Deviations>, key: &str, scale: f64) -> Result<[f64; 3], E> {
        let sigmas = match value.get_ref() {
            Deviations::All(sigma) => [*sigma; 3],
            Deviations::Each(sigmas) => *sigmas,
        };
        if let Some(bad) = sigmas.iter().find(|s| !(s.is_finite() && **s >= 0.0)) {
            return Err(self.error(value.span(), format!("`{}{key}`: a standard deviation must be finite and not negative, found {}", self.prefix, crate::machine::readable_number(*bad))));
        }
        Ok(sigmas.map(|s| s * scale))
    }

    /// The standard deviations of a translational quantity (`key`), zeros when absent.
    fn translational(&self, value: &Option<Spanned<Deviations>>, key: &str) -> Result<[f64; 3], E> {
        value.as_ref().map_or(Ok([0.0; 3]), |v| self.deviations(v, key, 1.0))
    }

    /// The standard deviations of an angular quantity, in rad (`key`) or degrees (`key_deg`),
    /// not both; zeros when absent.
    fn angular(&self, radians: &Option<Spanned<Deviations>>, degrees: &Option<Spanned<Deviations>>, key: &str) -> Result<[f64; 3], E> {
        match (radians, degrees) {
            (Some(_), Some(d)) => Err(self.error(d.span(), format!("give at most one of `{0}{key}` and `{0}{key}_deg`", self.prefix))),
            (Some(r), None) => self.deviations(r, key, 1.0),
            (None, Some(d)) => self.deviations(d, &format!("{key}_deg"), 1f64.to_radians()),
            (None, None) => Ok([0.0; 3]),
        }
    }
}

/// Six values from a translational and an angular three.
fn six(translational: [f64; 3], angular: [f64; 3]) -> [f64; 6] {
    [translational[0], translational[1], translational[2], angular[0], angular[1], angular[2]]
}

impl Sensing {
    /// Checks `spec` for a run of time steps `time_step` (s); `prefix` (`sensing.`) starts the
    /// keys errors name, `place` puts an error at a span of the file.
    pub fn check<E>(spec: &SensingSpec, prefix: &str, time_step: f64, place: Place<E>) -> Result<Sensing, E> {
        let checker = Checker { prefix, time_step, place };
        let (sample_rate, steps_per_sample) = checker.sample_rate(&spec.sample_rate)?;
        let (latency, latency_steps) = checker.latency(&spec.latency)?;
        let noise = Noise {
            pose: six(
                checker.translational(&spec.noise_position, "noise_position")?,
                checker.angular(&spec.noise_angle, &spec.noise_angle_deg, "noise_angle")?,
            ),
            rate: six(
                checker.translational(&spec.noise_velocity, "noise_velocity")?,
                checker.angular(&spec.noise_angular_rate, &spec.noise_angular_rate_deg, "noise_angular_rate")?,
            ),
            acceleration: six(
                checker.translational(&spec.noise_acceleration, "noise_acceleration")?,
                checker.angular(&spec.noise_angular_acceleration, &spec.noise_angular_acceleration_deg, "noise_angular_acceleration")?,
            ),
        };
        let seed = match &spec.seed {
            Some(s) if *s.get_ref() < 0 => return Err(checker.error(s.span(), format!("`{prefix}seed` must not be negative, found {}", s.get_ref()))),
            Some(s) => *s.get_ref() as u64,
            None => DEFAULT_SEED,
        };
        Ok(Sensing { sample_rate, steps_per_sample, latency, latency_steps, noise, seed })
    }

    /// Whether the unit reports the true motion at every step, at once and exactly: the
    /// compensation then acts on the true motion itself, to the bit.
    pub fn is_perfect(&self) -> bool {
        self.steps_per_sample == 1 && self.latency_steps == 0 && self.noise.is_zero()
    }

    /// What `summary.json` says of the unit on a run of time steps `time_step` (s): the sample
    /// rate the step rate when the table gives none.
    pub fn json(&self, time_step: f64) -> Value {
        json!({
            "sample_rate": self.sample_rate.unwrap_or(1.0 / time_step),
            "steps_per_sample": self.steps_per_sample,
            "latency": self.latency,
            "latency_steps": self.latency_steps,
            "noise": {
                "pose": self.noise.pose,
                "rate": self.noise.rate,
                "acceleration": self.noise.acceleration,
            },
            "seed": self.seed,
            "random_generator": "SplitMix64, Box-Muller",
        })
    }
}

/// One report of the unit as the controller holds it: the deck's measured motion, and its
/// orientation on time jets when the ship's motion formed it and no noise changed it.
#[derive(Clone, Debug)]
pub(super) struct Report {
    pub(super) deck: DeckMotion,
    pub(super) rotation: Option<Matrix3<Jet>>,
}

/// The unit over one pass through time: its noise's generator and the report held.
pub(super) struct Sensor {
    sensing: Sensing,
    random: SplitMix64,
    held: Option<Report>,
    /// The step asked for last, which the next must follow.
    last_step: Option<u64>,
}

impl Sensor {
    pub(super) fn new(sensing: &Sensing) -> Sensor {
        Sensor { sensing: *sensing, random: SplitMix64::new(sensing.seed), held: None, last_step: None }
    }

    /// The report the controller holds at step `number` of `ship`'s motion in steps of
    /// `time_step` (s), asked for step by step from 0; None when the unit is perfect
    /// ([`Sensing::is_perfect`]), the controller then acting on the true motion.
    pub(super) fn report(&mut self, ship: &ShipMotion, time_step: f64, number: u64) -> Option<&Report> {
        if self.sensing.is_perfect() {
            return None;
        }
        debug_assert_eq!(number, self.last_step.map_or(0, |s| s + 1), "a sensor is asked step by step");
        self.last_step = Some(number);
        if number % self.sensing.steps_per_sample == 0 || self.held.is_none() {
            let measured = number.saturating_sub(self.sensing.latency_steps);
            let (mut deck, mut rotation) = ship.deck_and_rotation(measured, time_step);
            let noise = &self.sensing.noise;
            if !noise.is_zero() {
                // Eighteen normals a report, in the order pose, rate, acceleration, each
                // surge to yaw: the same draws whichever deviations are zero.
                let mut normals = [0.0; 18];
                for pair in normals.chunks_exact_mut(2) {
                    (pair[0], pair[1]) = self.random.next_normal_pair();
                }
                for k in 0..6 {
                    deck.pose[k] += noise.pose[k] * normals[k];
                    deck.rate[k] += noise.rate[k] * normals[6 + k];
                    deck.acceleration[k] += noise.acceleration[k] * normals[12 + k];
                }
                // The orientation follows from the noisy angles.
                rotation = None;
            }
            self.held = Some(Report { deck, rotation });
        }
        self.held.as_ref()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(text: &str, time_step: f64) -> Result<Sensing, String> {
        #[derive(Deserialize)]
        struct File {
            sensing: SensingSpec,
        }
        let file: File = toml::from_str(text).map_err(|e| e.message().to_owned())?;
        let place = |span: Range<usize>, message: String| format!("{}: {message}", text[..span.start].matches('\n').count() + 1);
        Sensing::check(&file.sensing, "sensing.", time_step, &place)
    }

    #[test]
    fn an_empty_table_is_the_perfect_unit_and_whole_steps_are_counted() {
        assert_eq!(check("[sensing]\n", 0.01).unwrap(), Sensing::default());
        assert!(Sensing::default().is_perfect());
        let s = check("[sensing]\nsample_rate = 20.0\nlatency = 0.07\nnoise_position = [0, 0, 0.01]\nnoise_angle_deg = 1.0\nseed = 9\n", 0.01).unwrap();
        assert_eq!((s.steps_per_sample, s.latency_steps, s.seed), (5, 7, 9));
        assert_eq!(s.noise.pose[..3], [0.0, 0.0, 0.01]);
        assert!((s.noise.pose[4] - 1f64.to_radians()).abs() < 1e-18);
        assert!(!s.is_perfect());
        // The step rate and no latency or noise: perfect.
        assert!(check("[sensing]\nsample_rate = 100.0\nlatency = 0\n", 0.01).unwrap().is_perfect());
    }

    #[test]
    fn bad_values_name_the_key_and_its_line() {
        let error = |text: &str| check(text, 0.01).unwrap_err();
        assert!(error("[sensing]\nsample_rate = -2.0\n").starts_with("2: `sensing.sample_rate` must be positive"));
        assert!(error("[sensing]\nsample_rate = 30.0\n").contains("not a whole number of time steps"));
        assert!(error("[sensing]\nsample_rate = 200.0\n").contains("faster than the time steps"));
        assert!(error("[sensing]\n\nlatency = 0.015\n").starts_with("3: `sensing.latency` = 0.015 s is not a whole number"));
        assert!(error("[sensing]\nlatency = -0.01\n").contains("must be finite and not negative"));
        assert!(error("[sensing]\nnoise_position = [0.0, -1.0, 0.0]\n").starts_with("2: `sensing.noise_position`: a standard deviation"));
        assert!(error("[sensing]\nnoise_angle = 0.1\nnoise_angle_deg = 1.0\n").starts_with("3: give at most one of `sensing.noise_angle`"));
        assert!(error("[sensing]\nseed = -3\n").starts_with("2: `sensing.seed` must not be negative"));
        assert!(error("[sensing]\nrate = 3\n").contains("unknown field `rate`"));
    }
}
