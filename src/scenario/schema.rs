//! Scenario files: an operation described in TOML (`models/scenarios/`), checked with errors that
//! name the key and its line.
//!
//! ```toml
//! description = "A person crossing in a moderate sea"
//! duration = 60.0            # s
//! time_step = 0.01           # s
//! load = "full"              # full | equivalent-cog | static
//! platform = "level"         # level | locked | hold (the hexapod: T still in the world)
//! gangway = "track"          # track | frozen
//!
//! [ship]                     # sums of sinusoids at the deck origin, per degree of freedom
//! heave = [{ amplitude = 0.8, period = 9.0, phase = 0.0 }]
//! roll = [{ amplitude_deg = 3.0, period = 8.0, phase_deg = 30.0 }, { constant_deg = 1.0 }]
//!
//! [landing]                  # the point the gangway's tip must stay on
//! frame = "world"            # world (fixed in W) | ship (moving relative to the deck, the paper's P_e)
//! position = [2.3, 0.3, 1.0] # m, in W or S
//! x = [{ amplitude = 0.1, period = 6.0 }]   # optional sinusoids added per axis (ship frame only)
//!
//! [person]
//! mass = 80.0                # kg
//! start_time = 5.0           # s
//! start = 0.2                # m from the pitch axis
//! end = 2.0                  # m
//! speed = 0.5                # m/s
//!
//! [parameters]               # overrides of docs/model.md's parameters
//! m_main = 30.0
//!
//! [sweep]                    # optional: one run per value
//! m_pp = [10, 40, 70, 100]
//!
//! [duty]                     # optional: the actuators' duty analysis (see `crate::duty`)
//! slopes = [3, 4, 5, 10]     # Wöhler slopes (default)
//! sn_curves = { F4 = { k = 1e20, m = 3 } }
//!
//! [sensing]                  # optional: the motion reference unit (see `sensing`)
//! sample_rate = 20.0         # Hz (default: every time step)
//! latency = 0.05             # s (default 0)
//! noise_position = 0.01      # m, σ (default 0)
//! ```
//!
//! Angles are in radians except in keys ending `_deg`. An entry `{ constant = … }` (or
//! `constant_deg` for an angle) adds a constant term, such as a list of the ship.

use std::collections::BTreeMap;
use std::ops::Range;

use serde::Deserialize;
use thiserror::Error;
use toml::Spanned;

use crate::duty::{DutySettings, DutySpec};
use crate::machine::readable_number;
use super::sea_table::SeaSpec;
use super::sensing::{Sensing, SensingSpec};
use super::ship_motion::ShipMotion;
use super::sinusoids::{Motion, Sinusoid};
pub use super::source::ScenarioError;
use super::source::Source;
use crate::machine::{DeckMotion, LoadModel, ParameterError, ParameterValueError, Parameters, PlatformKind, UnknownLoadModel};
use crate::math::Trajectory;

/// The actuators whose duty a run reports: the legs' forces, the luffing cylinder's and the
/// telescope's forces, the slewing torque.
pub const DUTY_ACTUATORS: [&str; 6] = ["F1", "F2", "F3", "F4", "F5", "T1"];

/// The actuators whose duty a run on the hexapod reports: its six legs' forces, then those of
/// [`DUTY_ACTUATORS`] beyond the legs.
pub const HEXAPOD_DUTY_ACTUATORS: [&str; 9] = ["F_leg1", "F_leg2", "F_leg3", "F_leg4", "F_leg5", "F_leg6", "F4", "F5", "T1"];

/// The actuators whose duty a run on `kind` reports, the legs first.
pub fn duty_actuators(kind: PlatformKind) -> &'static [&'static str] {
    match kind {
        PlatformKind::ThreeUpuUp => &DUTY_ACTUATORS,
        PlatformKind::Hexapod => &HEXAPOD_DUTY_ACTUATORS,
    }
}

/// Most time steps one scenario runs (ten hours at 100 Hz).
pub const MAX_STEPS: u64 = 3_600_000;

/// Most samples a run computes in all its cases together (a sweep's values times the samples of
/// each): the memory and the disk a run takes stay those of one longest scenario.
pub const MAX_SAMPLES: u64 = MAX_STEPS + 1;

/// The largest scenario file read (bytes); every real one is a few kilobytes.
pub const MAX_FILE_BYTES: u64 = 1 << 20;

/// One sinusoid `amplitude·sin(2π·t/period + phase)` as written in a file.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
struct SinusoidSpec {
    amplitude: Option<f64>,
    amplitude_deg: Option<f64>,
    period: Option<f64>,
    phase: Option<f64>,
    phase_deg: Option<f64>,
    /// A constant term instead of a sinusoid (m or rad).
    constant: Option<f64>,
    constant_deg: Option<f64>,
}

fn no_motion() -> Spanned<Vec<SinusoidSpec>> {
    Spanned::new(0..0, Vec::new())
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ShipSpec {
    #[serde(default = "no_motion")]
    surge: Spanned<Vec<SinusoidSpec>>,
    #[serde(default = "no_motion")]
    sway: Spanned<Vec<SinusoidSpec>>,
    #[serde(default = "no_motion")]
    heave: Spanned<Vec<SinusoidSpec>>,
    #[serde(default = "no_motion")]
    roll: Spanned<Vec<SinusoidSpec>>,
    #[serde(default = "no_motion")]
    pitch: Spanned<Vec<SinusoidSpec>>,
    #[serde(default = "no_motion")]
    yaw: Spanned<Vec<SinusoidSpec>>,
}

/// Where the landing point is given.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum LandingFrame {
    /// Fixed in the world W.
    World,
    /// Moving with the ship: a position in the deck frame S plus sinusoids (the paper's P_e).
    Ship,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct LandingSpec {
    frame: LandingFrame,
    position: Spanned<[f64; 3]>,
    #[serde(default = "no_motion")]
    x: Spanned<Vec<SinusoidSpec>>,
    #[serde(default = "no_motion")]
    y: Spanned<Vec<SinusoidSpec>>,
    #[serde(default = "no_motion")]
    z: Spanned<Vec<SinusoidSpec>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PersonSpec {
    mass: Spanned<f64>,
    start_time: Spanned<f64>,
    start: Spanned<f64>,
    end: Spanned<f64>,
    speed: Spanned<f64>,
}

#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum PlatformMode {
    /// The platform levels against the deck's roll and pitch.
    Level,
    /// The platform stays at h0, parallel to the deck.
    Locked,
    /// The hexapod holds the top platform still in the world at (0, 0, h0) with the world's
    /// axes (its full compensation); the 3UPU/UP cannot.
    Hold,
}

impl PlatformMode {
    /// The name scenario files use.
    pub fn name(self) -> &'static str {
        match self {
            PlatformMode::Level => "level",
            PlatformMode::Locked => "locked",
            PlatformMode::Hold => "hold",
        }
    }
}

#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum GangwayMode {
    /// The gangway keeps its tip on the landing point.
    Track,
    /// The gangway keeps its initial joints.
    Frozen,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ScenarioSpec {
    description: String,
    duration: Spanned<f64>,
    time_step: Spanned<f64>,
    #[serde(default)]
    load: Option<Spanned<String>>,
    platform: Spanned<PlatformMode>,
    gangway: GangwayMode,
    #[serde(default)]
    // Not Spanned: toml cannot give the span of a table made only by its subtables' headers
    // (`[[ship.heave]]` without `[ship]`), and refuses such a table when a span is asked for.
    ship: Option<ShipSpec>,
    #[serde(default)]
    sea: Option<Spanned<SeaSpec>>,
    landing: LandingSpec,
    person: PersonSpec,
    #[serde(default)]
    parameters: Option<Spanned<toml::Table>>,
    #[serde(default)]
    sweep: Option<Spanned<BTreeMap<String, Vec<f64>>>>,
    #[serde(default)]
    duty: Option<DutySpec>,
    #[serde(default)]
    sensing: Option<SensingSpec>,
}

/// The person walking the gangway: at rest at `start` until `start_time`, then at `speed`
/// towards `end`, where they stay.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Person {
    /// Mass (kg).
    pub mass: f64,
    /// Time the walk begins (s).
    pub start_time: f64,
    /// Distance from the pitch axis at the start (m).
    pub start: f64,
    /// Distance from the pitch axis at the end (m).
    pub end: f64,
    /// Walking speed (m/s).
    pub speed: f64,
}

impl Person {
    /// The person's distance from the pitch axis (m) with its rate (m/s) and acceleration
    /// (m/s²) at time `t` (s).
    pub fn distance(&self, t: f64) -> Trajectory {
        let direction = (self.end - self.start).signum();
        let walked = (t - self.start_time).max(0.0) * self.speed;
        let span = (self.end - self.start).abs();
        if t < self.start_time || walked >= span {
            Trajectory::at_rest(if walked >= span { self.end } else { self.start })
        } else {
            Trajectory::new(self.start + direction * walked, direction * self.speed, 0.0)
        }
    }
}

/// A checked scenario in SI units.
#[derive(Clone, Debug, PartialEq)]
pub struct Scenario {
    pub description: String,
    /// Duration (s) and time step (s); `steps` samples after t = 0.
    pub duration: f64,
    pub time_step: f64,
    pub steps: u64,
    pub load: LoadModel,
    pub platform: PlatformMode,
    pub gangway: GangwayMode,
    /// What moves the deck: sinusoids (`[ship]`) or a sea on a vessel (`[sea]`).
    pub ship: ShipMotion,
    pub landing_frame: LandingFrame,
    /// Landing point (m) in W or S, and the sinusoids added to each axis (ship frame).
    pub landing_position: [f64; 3],
    pub landing_motion: [Motion; 3],
    pub person: Person,
    pub parameters: Parameters,
    /// The swept parameter (a docs/model.md name or `m_pp`) and its values.
    pub sweep: Option<(String, Vec<f64>)>,
    /// What the actuators' duty analysis of the scenario's own scheme uses (`[duty]`; the
    /// defaults without one).
    pub duty: DutySettings,
    /// The motion reference unit the compensation acts through (`[sensing]`; without one, the
    /// true motion at every step).
    pub sensing: Sensing,
    /// The files the scenario was read from: the scenario file (when read by
    /// [`Scenario::load`]) and, with a `[sea]`, its vessel file and the vessel's RAO table. A
    /// run never replaces an output directory that holds one of them.
    pub inputs: Vec<std::path::PathBuf>,
}

/// The largest constant or amplitude of a length a motion takes (m): a kilometre, far beyond
/// any ship's or landing's motion.
pub const MAX_MOTION_LENGTH: f64 = 1000.0;

/// The largest constant or amplitude of an angle a motion takes (degrees): a whole turn.
pub const MAX_MOTION_ANGLE_DEG: f64 = 360.0;

/// The shortest and longest period of a motion's sinusoid (s).
pub const MIN_MOTION_PERIOD: f64 = 1e-3;
pub const MAX_MOTION_PERIOD: f64 = 1e6;

/// Refuses a `what` (constant or amplitude) of a motion beyond its quantity's largest.
fn check_size(quantity: Quantity, what: &str, value: f64) -> Result<(), String> {
    match quantity {
        Quantity::Length if value.abs() > MAX_MOTION_LENGTH => {
            Err(format!("`{what}` must be within ±{MAX_MOTION_LENGTH} m, found {}", readable_number(value)))
        }
        Quantity::Angle if value.abs() > MAX_MOTION_ANGLE_DEG.to_radians() * (1.0 + 1e-12) => Err(format!(
            "`{what}` must be within ±{MAX_MOTION_ANGLE_DEG}° ({} rad), found {} rad",
            readable_number(MAX_MOTION_ANGLE_DEG.to_radians()),
            readable_number(value)
        )),
        _ => Ok(()),
    }
}

/// What a motion in a scenario file moves: a length (m) takes no `_deg` keys.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Quantity {
    Length,
    Angle,
}

/// A swept value that cannot be set ([`Scenario::with_value`]).
#[derive(Debug, Error, PartialEq)]
pub enum SweepValueError {
    #[error("a mass must not be negative, found {value}")]
    NegativeMass { value: f64 },
    #[error(transparent)]
    Parameter(#[from] ParameterValueError),
}

/// Where `key = …` (or a table `[key]`) starts in `text`, a TOML table's text.
fn key_offset(text: &str, key: &str) -> Option<usize> {
    let mut offset = 0;
    for line in text.split_inclusive('\n') {
        let trimmed = line.trim_start();
        let sets = trimmed.strip_prefix(key).is_some_and(|rest| rest.trim_start().starts_with('=') || rest.starts_with('.'));
        if sets {
            return Some(offset + line.len() - trimmed.len());
        }
        offset += line.len();
    }
    None
}

impl Source<'_> {
    fn positive(&self, value: &Spanned<f64>, key: &str) -> Result<f64, ScenarioError> {
        if value.get_ref().is_finite() && *value.get_ref() > 0.0 {
            Ok(*value.get_ref())
        } else {
            Err(self.error(value.span(), format!("`{key}` must be positive, found {}", readable_number(*value.get_ref()))))
        }
    }

    fn non_negative(&self, value: &Spanned<f64>, key: &str) -> Result<f64, ScenarioError> {
        if value.get_ref().is_finite() && *value.get_ref() >= 0.0 {
            Ok(*value.get_ref())
        } else {
            Err(self.error(value.span(), format!("`{key}` must not be negative, found {}", readable_number(*value.get_ref()))))
        }
    }

    /// Duration (s), time step (s) and the number of steps after t = 0: the step must divide
    /// the duration, and the steps be at most [`MAX_STEPS`].
    fn steps(&self, duration: &Spanned<f64>, time_step: &Spanned<f64>) -> Result<(f64, f64, u64), ScenarioError> {
        let (duration_s, time_step_s) = (self.positive(duration, "duration")?, self.positive(time_step, "time_step")?);
        let ratio = duration_s / time_step_s;
        let steps = ratio.round();
        if steps > MAX_STEPS as f64 {
            return Err(self.error(duration.span(), format!("{steps} steps: at most {MAX_STEPS} are run (a shorter or coarser scenario)")));
        }
        if steps < 1.0 {
            return Err(self.error(time_step.span(), format!("`time_step` = {time_step_s} s is longer than `duration` = {duration_s} s: a run needs at least one step")));
        }
        if (ratio - steps).abs() > 1e-6 * ratio.max(1.0) {
            return Err(self.error(
                time_step.span(),
                format!("`time_step` = {time_step_s} s does not divide `duration` = {duration_s} s ({ratio} steps)"),
            ));
        }
        Ok((duration_s, time_step_s, steps as u64))
    }

    /// The load model named in the file, `full` when absent.
    fn load(&self, name: &Option<Spanned<String>>) -> Result<LoadModel, ScenarioError> {
        match name {
            Some(name) => name.get_ref().parse().map_err(|e: UnknownLoadModel| self.error(name.span(), e.to_string())),
            None => Ok(LoadModel::Full),
        }
    }

    /// The motion under `key`: constants and sinusoids in SI units (`_deg` keys for angles only),
    /// each within [`MAX_MOTION_LENGTH`] or [`MAX_MOTION_ANGLE_DEG`] and each period within
    /// [[`MIN_MOTION_PERIOD`], [`MAX_MOTION_PERIOD`]], so that every motion and its first two
    /// derivatives are finite (and an overflow is refused at its key, not at a step of the run).
    fn motion(&self, sinusoids: &Spanned<Vec<SinusoidSpec>>, key: &str, quantity: Quantity) -> Result<Motion, ScenarioError> {
        let mut out = Motion::default();
        for s in sinusoids.get_ref() {
            let bad = |message: String| self.error(sinusoids.span(), format!("`{key}`: {message}"));
            if quantity == Quantity::Length && (s.amplitude_deg.is_some() || s.constant_deg.is_some()) {
                return Err(bad("`amplitude_deg` and `constant_deg` are for angles only: give `amplitude` or `constant` in m".to_owned()));
            }
            let constant = match (s.constant, s.constant_deg) {
                (Some(c), None) => Some(c),
                (None, Some(d)) => Some(d.to_radians()),
                (None, None) => None,
                _ => return Err(bad("give at most one of `constant` and `constant_deg`".to_owned())),
            };
            if let Some(c) = constant {
                let sinusoid = s.amplitude.is_some() || s.amplitude_deg.is_some() || s.period.is_some() || s.phase.is_some() || s.phase_deg.is_some();
                if sinusoid || !c.is_finite() {
                    return Err(bad("a constant term is `{ constant = … }` alone, and finite".to_owned()));
                }
                check_size(quantity, "constant", c).map_err(bad)?;
                out.constant += c;
                continue;
            }
            let amplitude = match (s.amplitude, s.amplitude_deg) {
                (Some(a), None) => a,
                (None, Some(d)) => d.to_radians(),
                _ => return Err(bad("give exactly one of `amplitude` and `amplitude_deg`".to_owned())),
            };
            let phase = match (s.phase, s.phase_deg) {
                (Some(p), None) => p,
                (None, Some(d)) => d.to_radians(),
                (None, None) => 0.0,
                _ => return Err(bad("give at most one of `phase` and `phase_deg`".to_owned())),
            };
            let period = s.period.unwrap_or(f64::NAN);
            if !(period.is_finite() && period > 0.0 && amplitude.is_finite() && phase.is_finite()) {
                return Err(bad(format!("a sinusoid needs a positive `period` and finite values, found period {}", readable_number(period))));
            }
            check_size(quantity, "amplitude", amplitude).map_err(bad)?;
            if !(MIN_MOTION_PERIOD..=MAX_MOTION_PERIOD).contains(&period) {
                return Err(bad(format!("`period` must be from {MIN_MOTION_PERIOD} s to {MAX_MOTION_PERIOD} s, found {}", readable_number(period))));
            }
            out.sinusoids.push(Sinusoid { amplitude, period, phase });
        }
        Ok(out)
    }

    /// Surge, sway, heave (m), roll, pitch, yaw (rad) of the deck; still without a `[ship]`.
    fn ship(&self, ship: &ShipSpec) -> Result<[Motion; 6], ScenarioError> {
        Ok([
            self.motion(&ship.surge, "ship.surge", Quantity::Length)?,
            self.motion(&ship.sway, "ship.sway", Quantity::Length)?,
            self.motion(&ship.heave, "ship.heave", Quantity::Length)?,
            self.motion(&ship.roll, "ship.roll", Quantity::Angle)?,
            self.motion(&ship.pitch, "ship.pitch", Quantity::Angle)?,
            self.motion(&ship.yaw, "ship.yaw", Quantity::Angle)?,
        ])
    }

    /// The landing point's motion per axis (m); only a point moving with the ship has one.
    fn landing_motion(&self, landing: &LandingSpec) -> Result<[Motion; 3], ScenarioError> {
        let motion = [
            self.motion(&landing.x, "landing.x", Quantity::Length)?,
            self.motion(&landing.y, "landing.y", Quantity::Length)?,
            self.motion(&landing.z, "landing.z", Quantity::Length)?,
        ];
        if landing.frame == LandingFrame::World && motion.iter().any(|m| *m != Motion::default()) {
            return Err(self.error(landing.position.span(), "a landing point fixed in the world has no motion: use frame = \"ship\"".to_owned()));
        }
        Ok(motion)
    }

    fn person(&self, person: &PersonSpec) -> Result<Person, ScenarioError> {
        Ok(Person {
            mass: self.non_negative(&person.mass, "person.mass")?,
            start_time: self.non_negative(&person.start_time, "person.start_time")?,
            start: self.non_negative(&person.start, "person.start")?,
            end: self.non_negative(&person.end, "person.end")?,
            speed: self.positive(&person.speed, "person.speed")?,
        })
    }

    /// The defaults overridden by the `[parameters]` table, through a parameter file's checks.
    fn parameters(&self, table: &Option<Spanned<toml::Table>>) -> Result<Parameters, ScenarioError> {
        let Some(table) = table else { return Ok(Parameters::default()) };
        let text = toml::to_string(table.get_ref()).map_err(|e| self.error(table.span(), e.to_string()))?;
        Parameters::from_toml(self.file, &text).map_err(|e| {
            // The error names the key; its line is the key's own line in the scenario's table.
            let (key, message) = match &e {
                ParameterError::UnknownKey { key, .. } => (Some(key.as_str()), format!("unknown parameter `{key}`")),
                ParameterError::Invalid { key, message, .. } => (Some(key.as_str()), format!("parameter `{key}`: {message}")),
                ParameterError::Unreadable { message, .. } => (None, message.clone()),
            };
            let span = table.span();
            let start = key.and_then(|key| key_offset(&self.text[span.clone()], key)).map_or(span.start, |offset| span.start + offset);
            self.error(start..start, format!("[parameters]: {message}"))
        })
    }

    /// The `[duty]` table for the platform's legs and the gangway's actuators (`legs` stands
    /// for the 3UPU/UP's three or the hexapod's six).
    fn duty(&self, spec: &Option<DutySpec>, kind: PlatformKind) -> Result<DutySettings, ScenarioError> {
        let Some(spec) = spec else { return Ok(DutySettings::default()) };
        let place = |span: Range<usize>, message: String| self.error(span, message);
        let actuators = duty_actuators(kind);
        DutySettings::check(spec, "duty.", actuators, &actuators[..kind.leg_count()], &place)
    }

    /// The platform mode, which must be one the platform kind can make: `hold` is the hexapod's.
    fn platform(&self, mode: &Spanned<PlatformMode>, kind: PlatformKind) -> Result<PlatformMode, ScenarioError> {
        if *mode.get_ref() == PlatformMode::Hold && kind != PlatformKind::Hexapod {
            let message = format!(
                "`platform = \"hold\"` holds the top platform still in the world, a motion of the 6ups hexapod: the {kind} platform (platform_kind) cannot move so; use \"level\" or \"locked\", or set platform_kind = \"6ups\" in [parameters]"
            );
            return Err(self.error(mode.span(), message));
        }
        Ok(*mode.get_ref())
    }

    /// The swept name (a parameter or `m_pp`) and its distinct finite values.
    fn sweep(
        &self,
        sweep: &Option<Spanned<BTreeMap<String, Vec<f64>>>>,
        parameters: &Parameters,
    ) -> Result<Option<(String, Vec<f64>)>, ScenarioError> {
        let Some(table) = sweep else { return Ok(None) };
        let entries: Vec<(&String, &Vec<f64>)> = table.get_ref().iter().collect();
        let [(name, values)] = entries.as_slice() else {
            return Err(self.error(table.span(), format!("a sweep varies exactly one value, found {}", entries.len())));
        };
        let known = parameters.to_map();
        if name.as_str() != "m_pp" && !known.contains_key(name.as_str()) {
            return Err(self.error(table.span(), format!("sweep over unknown name `{name}`: use a parameter name or `m_pp`")));
        }
        if values.is_empty() || values.iter().any(|v| !v.is_finite()) {
            return Err(self.error(table.span(), format!("sweep `{name}` needs one or more finite values")));
        }
        let mut sorted = (*values).clone();
        sorted.sort_by(f64::total_cmp);
        if sorted.windows(2).any(|w| w[0] == w[1]) {
            return Err(self.error(table.span(), format!("sweep `{name}` repeats a value")));
        }
        Ok(Some(((*name).clone(), (*values).clone())))
    }
}

impl Scenario {
    /// Parses and checks the scenario in `source`; `file` names it in errors.
    pub fn from_toml(file: &str, source: &str) -> Result<Scenario, ScenarioError> {
        let text = Source { file, text: source };
        let spec: ScenarioSpec = toml::from_str(source).map_err(|e| text.error(e.span().unwrap_or(0..0), e.message().to_owned()))?;
        let (duration, time_step, steps) = text.steps(&spec.duration, &spec.time_step)?;
        let load = text.load(&spec.load)?;
        let ship = match (&spec.ship, &spec.sea) {
            (Some(_), Some(sea)) => return Err(text.error(sea.span(), "give the deck's motion as `[ship]` sinusoids or as a `[sea]`, not both".to_owned())),
            (Some(ship), None) => ShipMotion::Sinusoids(text.ship(ship)?),
            (None, Some(sea)) => ShipMotion::Sea(text.sea(sea.get_ref(), steps, time_step)?),
            (None, None) => ShipMotion::default(),
        };
        let landing_motion = text.landing_motion(&spec.landing)?;
        let person = text.person(&spec.person)?;
        let parameters = text.parameters(&spec.parameters)?;
        let sweep = text.sweep(&spec.sweep, &parameters)?;
        let sweep_span = spec.sweep.as_ref().map_or(0..0, |table| table.span());
        if let Some((name, values)) = &sweep {
            let total = (steps + 1).saturating_mul(values.len() as u64);
            if total > MAX_SAMPLES {
                let message = format!(
                    "sweep `{name}`: {} cases of {} samples make {total} samples; a run computes at most {MAX_SAMPLES} in all (fewer values, or a shorter or coarser scenario)",
                    values.len(),
                    steps + 1
                );
                return Err(text.error(sweep_span, message));
            }
        }
        let duty = text.duty(&spec.duty, parameters.platform_kind)?;
        let platform = text.platform(&spec.platform, parameters.platform_kind)?;
        let sensing = match &spec.sensing {
            None => Sensing::default(),
            Some(sensing) => Sensing::check(sensing, "sensing.", time_step, &|span, message| text.error(span, message))?,
        };
        let scenario = Scenario {
            description: spec.description,
            duration,
            time_step,
            steps,
            load,
            platform,
            gangway: spec.gangway,
            landing_frame: spec.landing.frame,
            landing_position: *spec.landing.position.get_ref(),
            landing_motion,
            person,
            parameters,
            sweep,
            duty,
            sensing,
            inputs: match &ship {
                ShipMotion::Sea(sea) => {
                    let vessel = std::path::Path::new(file).parent().unwrap_or(std::path::Path::new("")).join(&sea.vessel_file);
                    crate::vessel::rao_table_file(&vessel).into_iter().chain([vessel]).collect()
                }
                ShipMotion::Sinusoids(_) => Vec::new(),
            },
            ship,
        };
        // Each swept value goes through the checks now, not half way through a run.
        if let Some((name, values)) = &scenario.sweep {
            for value in values {
                scenario.with_value(name, *value).map_err(|e| text.error(sweep_span.clone(), format!("sweep `{name}` = {value}: {e}")))?;
            }
        }
        Ok(scenario)
    }

    /// This scenario, without its sweep, with the swept `name` (a parameter or `m_pp`) set to
    /// `value`.
    pub fn with_value(&self, name: &str, value: f64) -> Result<Scenario, SweepValueError> {
        let mut case = self.clone();
        case.sweep = None;
        if name == "m_pp" {
            // NaN is refused too.
            if value.is_nan() || value < 0.0 {
                return Err(SweepValueError::NegativeMass { value });
            }
            case.person.mass = value;
        } else {
            case.parameters = self.parameters.with(name, value)?;
        }
        Ok(case)
    }

    /// Reads a scenario file (see [`Scenario::from_toml`]).
    pub fn load(path: &std::path::Path) -> Result<Scenario, ScenarioError> {
        let file = path.display().to_string();
        let unreadable = |message: String| ScenarioError { file: file.clone(), line: 0, message };
        let source = crate::machine::read_text_file(path, MAX_FILE_BYTES).map_err(unreadable)?;
        let mut scenario = Scenario::from_toml(&file, &source)?;
        scenario.inputs.insert(0, path.to_path_buf());
        Ok(scenario)
    }

    /// The deck's motion at step `step` (t = step·time_step).
    pub fn deck(&self, step: u64) -> DeckMotion {
        self.ship.deck(step, self.time_step)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = r#"
description = "test"
duration = 10.0
time_step = 0.01
platform = "level"
gangway = "track"

[ship]
heave = [{ amplitude = 0.8, period = 9.0 }]
roll = [{ amplitude_deg = 3.0, period = 8.0, phase_deg = 90.0 }]

[landing]
frame = "world"
position = [2.3, 0.3, 1.0]

[person]
mass = 80.0
start_time = 2.0
start = 0.2
end = 2.0
speed = 0.5

[sweep]
m_pp = [10, 40, 70, 100]
"#;

    fn error(text: &str) -> String {
        Scenario::from_toml("s.toml", text).unwrap_err().to_string()
    }

    #[test]
    fn sinusoids_written_as_tables_of_their_own_are_the_same_motion() {
        let tables = GOOD.replace(
            "[ship]\nheave = [{ amplitude = 0.8, period = 9.0 }]\nroll = [{ amplitude_deg = 3.0, period = 8.0, phase_deg = 90.0 }]\n",
            "[[ship.heave]]\namplitude = 0.8\nperiod = 9.0\n\n[[ship.roll]]\namplitude_deg = 3.0\nperiod = 8.0\nphase_deg = 90.0\n",
        );
        assert_ne!(tables, GOOD);
        let (a, b) = (Scenario::from_toml("s.toml", GOOD).unwrap(), Scenario::from_toml("s.toml", &tables).unwrap());
        let (ShipMotion::Sinusoids(a), ShipMotion::Sinusoids(b)) = (&a.ship, &b.ship) else { panic!("sinusoids") };
        assert_eq!(a, b);
    }

    #[test]
    fn a_good_scenario_parses_with_degrees_converted() {
        let s = Scenario::from_toml("s.toml", GOOD).unwrap();
        assert_eq!(s.steps, 1000);
        let ShipMotion::Sinusoids(ship) = &s.ship else { panic!("sinusoids") };
        assert_eq!(ship[3].sinusoids[0], Sinusoid { amplitude: 3f64.to_radians(), period: 8.0, phase: std::f64::consts::FRAC_PI_2 });
        assert_eq!(s.sweep, Some(("m_pp".to_owned(), vec![10.0, 40.0, 70.0, 100.0])));
        assert_eq!(s.load, LoadModel::Full);
    }

    #[test]
    fn the_person_walks_at_speed_between_start_and_end() {
        let p = Person { mass: 80.0, start_time: 2.0, start: 0.2, end: 2.0, speed: 0.5 };
        assert_eq!(p.distance(1.0).to_array(), [0.2, 0.0, 0.0]);
        assert_eq!(p.distance(3.0).to_array(), [0.7, 0.5, 0.0]);
        assert_eq!(p.distance(20.0).to_array(), [2.0, 0.0, 0.0]);
    }

    #[test]
    fn bad_scenarios_name_the_key_and_its_line() {
        assert!(error(&GOOD.replace("speed = 0.5", "speed = 0.5\ncolour = 1")).starts_with("s.toml:22: unknown field `colour`"));
        assert_eq!(error(&GOOD.replace("duration = 10.0", "duration = -1.0")), "s.toml:3: `duration` must be positive, found -1");
        assert!(error(&GOOD.replace("time_step = 0.01", "time_step = 0.03")).starts_with("s.toml:4: `time_step` = 0.03 s does not divide"));
        assert!(error(&GOOD.replace("m_pp = [", "m_people = [")).contains("sweep over unknown name `m_people`"));
        assert!(error(&GOOD.replace("amplitude = 0.8", "amplitude_deg = 0.8")).contains("`ship.heave`: `amplitude_deg` and `constant_deg` are for angles only"));
        assert!(error(&GOOD.replace("gangway = \"track\"", "gangway = \"track\"\nload = \"heavy\"")).contains("unknown load model `heavy`"));
        assert!(error(&GOOD.replace("m_pp = [10, 40, 70, 100]", "m_pp = [10, 40, 10]")).contains("sweep `m_pp` repeats a value"));
        assert!(error(&GOOD.replace("m_pp = [10, 40, 70, 100]", "m_pp = [10, -4]")).contains("must not be negative"));
        assert!(error(&GOOD.replace("m_pp = [10, 40, 70, 100]", "I_top = [1, 2]")).contains("sweep `I_top`"));
        assert!(error(&GOOD.replace("m_pp = [10, 40, 70, 100]", "m_top = [10, -2]")).contains("sweep `m_top` = -2: must not be negative"));
        assert!(error(&GOOD.replace("duration = 10.0", "duration = 1e9")).contains("at most 3600000"));
        // A step longer than the run leaves one sample: nothing to differentiate or count.
        let one_sample = error(&GOOD.replace("time_step = 0.01", "time_step = 1e12"));
        assert!(one_sample.starts_with("s.toml:4: `time_step` = 1000000000000 s is longer than `duration`"), "{one_sample}");
    }
}
