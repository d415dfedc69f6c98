//! The machine's parameters: the stabilising platform's and the gangway's, with docs/model.md's
//! names and defaults, loaded from TOML files that override any subset of them.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};
use thiserror::Error;

use super::hexapod_joints::{HexapodJoints, HexapodRestError};
use super::platform_kind::PlatformKind;

/// The gangway's own parameters, as the generated dynamics take them (names, units and defaults
/// in `models/gangway.toml`).
pub type GangwayParameters = crate::generated::gangway::Parameters<f64>;

/// Every parameter of the machine. Field names are docs/model.md's parameter names; SI units, radians
/// except the keys ending `_deg`. Both platform kinds' parameters are in every set; `platform_kind`
/// says which platform stands on the deck.
#[allow(non_snake_case)]
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Parameters {
    /// Gravitational acceleration (m/s²).
    pub g: f64,
    /// Radius of the base-joint circle on the deck (m).
    pub r_base: f64,
    /// Radius of the top-joint circle on the top platform (m).
    pub r_top: f64,
    /// Angles of legs 1, 2, 3 around both circles, from x (degrees).
    pub leg_angles_deg: [f64; 3],
    /// Height of the top platform above the deck when not commanded (m).
    pub h0: f64,
    /// Shortest leg, joint to joint (m).
    pub leg_min: f64,
    /// Longest leg, joint to joint (m).
    pub leg_max: f64,
    /// Mass of the top platform (kg).
    pub m_top: f64,
    /// Height of the top platform's centre of mass above the T origin, along z_T (m).
    pub top_cg_z: f64,
    /// Central inertia of the top platform, diagonal in T (kg·m²).
    pub I_top: [f64; 3],
    /// Mass of each leg's lower part (kg).
    pub m_leg_lower: f64,
    /// Distance of the lower part's centre of mass from the base joint (m).
    pub d_leg_lower: f64,
    /// Transverse central inertia of the lower part (kg·m²).
    pub I_leg_lower: f64,
    /// Mass of each leg's upper part (kg).
    pub m_leg_upper: f64,
    /// Distance of the upper part's centre of mass from the top joint (m).
    pub d_leg_upper: f64,
    /// Transverse central inertia of the upper part (kg·m²).
    pub I_leg_upper: f64,
    /// The stabilising platform: the 3UPU/UP (`"3upu-up"`) or the hexapod (`"6ups"`).
    pub platform_kind: PlatformKind,
    /// The hexapod's base-joint circle radius on the deck (m).
    pub hex_r_base: f64,
    /// The hexapod's top-joint circle radius on the top platform (m).
    pub hex_r_top: f64,
    /// The angle between the two base joints of a pair, about 0°, 120° and 240° (degrees).
    pub hex_beta_base_deg: f64,
    /// The angle between the two top joints of a pair, about 60°, 180° and 300° (degrees).
    pub hex_beta_top_deg: f64,
    /// Shortest telescoping length (m).
    pub l5_min: f64,
    /// Longest telescoping length (m).
    pub l5_max: f64,
    /// Optional slew range (rad): scenarios hold γ within it; absent means no limit.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gamma_min: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gamma_max: Option<f64>,
    /// Optional luff range (rad): scenarios hold α within it; absent means no limit.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub alpha_min: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub alpha_max: Option<f64>,
    /// The gangway's parameters (names as in `models/gangway.toml`).
    #[serde(flatten)]
    pub gangway: GangwayParameters,
}

impl Default for Parameters {
    /// docs/model.md's defaults.
    fn default() -> Self {
        Parameters {
            g: 9.81,
            r_base: 0.50,
            r_top: 0.40,
            leg_angles_deg: [-150.0, -30.0, 90.0],
            h0: 0.65,
            leg_min: 0.55,
            leg_max: 0.80,
            m_top: 23.34,
            top_cg_z: 0.0,
            I_top: [1.2, 1.2, 2.3],
            m_leg_lower: 6.81,
            d_leg_lower: 0.20,
            I_leg_lower: 0.12,
            m_leg_upper: 1.47,
            d_leg_upper: 0.15,
            I_leg_upper: 0.015,
            platform_kind: PlatformKind::ThreeUpuUp,
            hex_r_base: 0.50,
            hex_r_top: 0.40,
            hex_beta_base_deg: 20.0,
            hex_beta_top_deg: 20.0,
            l5_min: 1.6,
            l5_max: 2.8,
            gamma_min: None,
            gamma_max: None,
            alpha_min: None,
            alpha_max: None,
            gangway: GangwayParameters::default(),
        }
    }
}

/// A parameter file that cannot be used.
#[derive(Debug, Error, PartialEq)]
pub enum ParameterError {
    #[error("{file}: {message}")]
    Unreadable { file: String, message: String },
    #[error("{file}{}: unknown parameter `{key}`", line_suffix(*line))]
    UnknownKey { file: String, line: usize, key: String },
    #[error("{file}{}: parameter `{key}`: {message}", line_suffix(*line))]
    Invalid { file: String, line: usize, key: String, message: String },
}

/// One parameter value that cannot be set ([`Parameters::with`]): what is wrong, without a
/// file's name and line (the caller knows where the value came from).
#[derive(Debug, Error, PartialEq)]
pub enum ParameterValueError {
    #[error("unknown parameter `{key}`")]
    UnknownKey { key: String },
    #[error("{message}")]
    Invalid { key: String, message: String },
    /// The parameter set could not be written as TOML to be checked again.
    #[error("{0}")]
    Unwritable(String),
}

impl From<toml::ser::Error> for ParameterValueError {
    fn from(e: toml::ser::Error) -> ParameterValueError {
        ParameterValueError::Unwritable(e.to_string())
    }
}

/// `:<line>`, or nothing when the line is unknown (0).
fn line_suffix(line: usize) -> String {
    if line == 0 {
        String::new()
    } else {
        format!(":{line}")
    }
}

/// Parameters without a default: absent means no limit.
const OPTIONAL: [&str; 4] = ["gamma_min", "gamma_max", "alpha_min", "alpha_max"];

/// What a parameter's value must be.
#[derive(Clone, Copy)]
enum Kind {
    /// Finite, any sign: angles, heights.
    Any,
    /// Strictly positive: lengths, g.
    Positive,
    /// Zero or positive: masses, inertias, distances.
    NonNegative,
}

fn kind_of(key: &str) -> Kind {
    match key {
        "g" | "r_base" | "r_top" | "h0" | "leg_min" | "leg_max" | "l5_min" | "l5_max" | "l_b1" | "l_b2" | "hex_r_base" | "hex_r_top" => {
            Kind::Positive
        }
        _ if key.starts_with("m_") || key.starts_with("I_") || key.starts_with("d_") => Kind::NonNegative,
        "l_m1" | "l_m2" | "h_b" => Kind::NonNegative,
        _ => Kind::Any,
    }
}

/// The physically plausible range of a parameter, inclusive, and its unit: what a gangway of
/// this kind (a platform of metres, parts of up to tens of tonnes) can be. Values outside it
/// are refused rather than solved into numbers that overflow. docs/model.md's defaults and every
/// shipped file lie well inside.
pub fn plausible_range(key: &str) -> (f64, f64, &'static str) {
    const LENGTH: f64 = 10.0; // m: the platform and the gangway's lever parts
    const MASS: f64 = 1e5; // kg
    const INERTIA: f64 = 1e6; // kg·m²
    const TURN: f64 = 2.0 * std::f64::consts::TAU; // rad: two turns either way
    match key {
        "g" => (0.1, 100.0, "m/s²"),
        "leg_angles_deg" => (-720.0, 720.0, "°"),
        "r_base" | "r_top" | "h0" | "leg_min" | "leg_max" | "l_b1" | "l_b2" | "hex_r_base" | "hex_r_top" => (1e-3, LENGTH, "m"),
        // The two joints of a pair lie within their 120° sector of the circle.
        "hex_beta_base_deg" | "hex_beta_top_deg" => (0.0, 120.0, "°"),
        "l5_min" | "l5_max" => (1e-3, 100.0, "m"),
        "sigma" | "psi_c" | "gamma_min" | "gamma_max" | "alpha_min" | "alpha_max" => (-TURN, TURN, "rad"),
        _ if key.starts_with("m_") => (0.0, MASS, "kg"),
        _ if key.starts_with("I_") => (0.0, INERTIA, "kg·m²"),
        _ if key.starts_with("d_") || key == "l_m1" || key == "l_m2" || key == "h_b" => (0.0, LENGTH, "m"),
        _ => (-LENGTH, LENGTH, "m"), // top_cg_z, z_slew: offsets along an axis
    }
}

/// `x` as the shortest text that reads back to it: plain digits (`10`, `0.55`) while that is
/// short, scientific (`1e300`) for very large or small magnitudes.
pub fn readable_number(x: f64) -> String {
    let plain = format!("{x}");
    if plain.len() <= 21 {
        plain
    } else {
        format!("{x:e}")
    }
}

/// The largest parameter file read (bytes); a whole parameter set takes about one kilobyte.
pub const MAX_FILE_BYTES: u64 = 1 << 20;

/// The text of the file at `path`, refused without reading it whole when it is longer than
/// `limit` bytes (memory stays bounded whatever the file); the message says what failed.
pub fn read_text_file(path: &std::path::Path, limit: u64) -> Result<String, String> {
    use std::io::Read;
    let file = std::fs::File::open(path).map_err(|e| format!("opening: {e}"))?;
    let mut bytes = Vec::new();
    file.take(limit + 1).read_to_end(&mut bytes).map_err(|e| format!("reading: {e}"))?;
    if bytes.len() as u64 > limit {
        return Err(format!("longer than {limit} bytes, the most a file of this kind may be"));
    }
    String::from_utf8(bytes).map_err(|e| format!("not UTF-8 text (byte {})", e.utf8_error().valid_up_to()))
}

/// The smallest angle between two legs around the joint circles (degrees): three legs closer
/// than this do not make a platform that can hold a moment.
pub const MIN_LEG_SEPARATION_DEG: f64 = 10.0;

/// The text of a parameter file: the line a key is set on, for errors.
struct ParameterText<'a> {
    file: &'a str,
    source: &'a str,
}

impl ParameterText<'_> {
    /// The line `key = …` (or `key.x = …`, or a table `[key]`) is on, or 0 when it is not
    /// written out.
    fn line_of(&self, key: &str) -> usize {
        let sets = |line: &str| {
            let line = line.trim_start();
            let assigned = line.strip_prefix(key).is_some_and(|rest| rest.trim_start().starts_with('=') || rest.starts_with('.'));
            let table = line.trim_start_matches('[').trim_start().strip_prefix(key).is_some_and(|rest| rest.trim_start().starts_with([']', '.']));
            assigned || (line.starts_with('[') && table)
        };
        self.source.lines().position(sets).map_or(0, |k| k + 1)
    }
}

/// `value` set for `key` in place of `default`, checked: as many numbers as the default holds,
/// each finite and of the key's sign ([`Kind`]); `invalid` makes the error from its message.
fn checked_value(
    key: &str,
    default: &toml::Value,
    value: &toml::Value,
    invalid: impl Fn(String) -> ParameterError,
) -> Result<toml::Value, ParameterError> {
    let number = |v: &toml::Value| match v {
        toml::Value::Float(x) => Some(*x),
        toml::Value::Integer(i) => Some(*i as f64),
        _ => None,
    };
    let values: Vec<f64> = match (default, value) {
        (toml::Value::Array(d), toml::Value::Array(v)) => {
            if v.len() != d.len() {
                return Err(invalid(format!("expected {} numbers, found {}", d.len(), v.len())));
            }
            v.iter().map(|x| number(x).ok_or_else(|| invalid(format!("`{x}` is not a number")))).collect::<Result<_, _>>()?
        }
        (toml::Value::Array(d), _) => return Err(invalid(format!("expected an array of {} numbers", d.len()))),
        (_, v) => vec![number(v).ok_or_else(|| invalid(format!("`{v}` is not a number")))?],
    };
    for x in &values {
        let bad = match kind_of(key) {
            _ if !x.is_finite() => Some("must be finite"),
            Kind::Positive if *x <= 0.0 => Some("must be positive"),
            Kind::NonNegative if *x < 0.0 => Some("must not be negative"),
            _ => None,
        };
        if let Some(bad) = bad {
            return Err(invalid(format!("{bad}, found {x}")));
        }
        let (low, high, unit) = plausible_range(key);
        if !(low..=high).contains(x) {
            let (x, low, high) = (readable_number(*x), readable_number(low), readable_number(high));
            return Err(invalid(format!("{x} {unit} is outside the plausible range [{low}, {high}] {unit}")));
        }
    }
    Ok(if values.len() == 1 && !matches!(default, toml::Value::Array(_)) {
        toml::Value::Float(values[0])
    } else {
        toml::Value::Array(values.into_iter().map(toml::Value::Float).collect())
    })
}

/// `value` for `platform_kind`: one of docs/model.md's names, as text.
fn checked_kind(value: &toml::Value, invalid: impl Fn(String) -> ParameterError) -> Result<toml::Value, ParameterError> {
    match value {
        toml::Value::String(name) => name.parse::<PlatformKind>().map(|_| value.clone()).map_err(|e| invalid(e.to_string())),
        other => Err(invalid(format!("`{other}` is not a platform kind: use \"3upu-up\" or \"6ups\""))),
    }
}

impl Parameters {
    /// The defaults overridden by the keys of the TOML text `source`; `file` names it in errors.
    pub fn from_toml(file: &str, source: &str) -> Result<Parameters, ParameterError> {
        let text = ParameterText { file, source };
        let overrides: toml::Table = toml::from_str(source).map_err(|e| {
            let line = e.span().map_or(0, |s| source[..s.start.min(source.len())].matches('\n').count() + 1);
            ParameterError::Unreadable { file: file.to_owned(), message: format!("line {line}: {}", e.message()) }
        })?;
        let mut merged = toml::Table::try_from(Parameters::default()).expect("the defaults serialise");
        for (key, value) in overrides {
            let line = text.line_of(&key);
            let optional = toml::Value::Float(0.0);
            let default = match merged.get(&key) {
                Some(default) => default,
                None if OPTIONAL.contains(&key.as_str()) => &optional,
                None => return Err(ParameterError::UnknownKey { file: file.to_owned(), line, key }),
            };
            let invalid = |message: String| ParameterError::Invalid { file: file.to_owned(), line, key: key.clone(), message };
            let value = if key == "platform_kind" { checked_kind(&value, invalid)? } else { checked_value(&key, default, &value, invalid)? };
            merged.insert(key, value);
        }
        let parameters: Parameters = merged
            .try_into()
            .map_err(|e: toml::de::Error| ParameterError::Unreadable { file: file.to_owned(), message: e.message().to_owned() })?;
        parameters.check_ranges(&text)?;
        Ok(parameters)
    }

    /// Every lower bound is below its upper bound: the legs' and the telescope's strokes, and the
    /// optional slew and luff ranges.
    fn check_ranges(&self, text: &ParameterText) -> Result<(), ParameterError> {
        let pair = |low: &str, high: &str, l: f64, h: f64| {
            if l < h {
                Ok(())
            } else {
                Err(ParameterError::Invalid {
                    file: text.file.to_owned(),
                    line: text.line_of(low).max(text.line_of(high)),
                    key: low.to_owned(),
                    message: format!("{low} = {l} is not below {high} = {h}"),
                })
            }
        };
        pair("leg_min", "leg_max", self.leg_min, self.leg_max)?;
        let angles = self.leg_angles_deg;
        for (i, j) in [(0, 1), (1, 2), (0, 2)] {
            let apart = (angles[i] - angles[j]).rem_euclid(360.0);
            let apart = apart.min(360.0 - apart);
            if apart < MIN_LEG_SEPARATION_DEG {
                return Err(ParameterError::Invalid {
                    file: text.file.to_owned(),
                    line: text.line_of("leg_angles_deg"),
                    key: "leg_angles_deg".to_owned(),
                    message: format!(
                        "legs {} and {} are {apart}° apart around the circles; the accepted range is [{MIN_LEG_SEPARATION_DEG}, 180]°",
                        i + 1,
                        j + 1
                    ),
                });
            }
        }
        pair("l5_min", "l5_max", self.l5_min, self.l5_max)?;
        if let (Some(low), Some(high)) = (self.gamma_min, self.gamma_max) {
            pair("gamma_min", "gamma_max", low, high)?;
        }
        if let (Some(low), Some(high)) = (self.alpha_min, self.alpha_max) {
            pair("alpha_min", "alpha_max", low, high)?;
        }
        if self.platform_kind == PlatformKind::Hexapod {
            self.check_hexapod_at_rest(text)?;
        }
        Ok(())
    }

    /// The hexapod's joints, from `hex_r_base`, `hex_r_top`, `hex_beta_base_deg` and
    /// `hex_beta_top_deg`.
    pub fn hexapod_joints(&self) -> HexapodJoints {
        HexapodJoints::new(self.hex_r_base, self.hex_r_top, self.hex_beta_base_deg, self.hex_beta_top_deg)
    }

    /// A hexapod that cannot stand at rest is refused with the parameters that make it so:
    /// coincident joints, a singular pose at rest, or strokes that do not hold the legs at rest.
    fn check_hexapod_at_rest(&self, text: &ParameterText) -> Result<(), ParameterError> {
        let invalid = |keys: &[&str], message: String| ParameterError::Invalid {
            file: text.file.to_owned(),
            line: keys.iter().map(|k| text.line_of(k)).max().unwrap_or(0),
            key: keys[0].to_owned(),
            message,
        };
        let rest = self.hexapod_joints().check_at_rest(self.hex_r_base, self.hex_r_top, self.h0, self.leg_min, self.leg_max);
        match rest {
            Ok(()) => Ok(()),
            Err(e @ HexapodRestError::CoincidentJoints { platform, .. }) => {
                let (angle, radius) = if platform == "base" { ("hex_beta_base_deg", "hex_r_base") } else { ("hex_beta_top_deg", "hex_r_top") };
                let beta = if platform == "base" { self.hex_beta_base_deg } else { self.hex_beta_top_deg };
                Err(invalid(&[angle, radius], format!("6ups hexapod: {e} with {angle} = {beta}: the pair's two joints must be apart (0 < {angle} < 120)")))
            }
            Err(e @ HexapodRestError::SingularAtRest { .. }) => Err(invalid(
                &["hex_r_base", "hex_r_top", "hex_beta_base_deg", "hex_beta_top_deg", "h0"],
                format!(
                    "6ups hexapod: {e} with hex_r_base = {}, hex_r_top = {}, hex_beta_base_deg = {}, hex_beta_top_deg = {}, h0 = {}",
                    self.hex_r_base, self.hex_r_top, self.hex_beta_base_deg, self.hex_beta_top_deg, self.h0
                ),
            )),
            Err(e @ HexapodRestError::RestOutsideStroke { .. }) => Err(invalid(
                &["leg_min", "leg_max", "h0"],
                format!("6ups hexapod: {e} (leg_min, leg_max) at h0 = {} m: the strokes must hold the pose at rest", self.h0),
            )),
        }
    }

    /// Reads a parameter file (see [`Parameters::from_toml`]).
    pub fn load(path: &std::path::Path) -> Result<Parameters, ParameterError> {
        let file = path.display().to_string();
        let source =
            read_text_file(path, MAX_FILE_BYTES).map_err(|message| ParameterError::Unreadable { file: file.clone(), message })?;
        Parameters::from_toml(&file, &source)
    }

    /// These parameters with `key` set to `value`, through the same checks as a parameter file;
    /// the error says what is wrong with the value.
    pub fn with(&self, key: &str, value: f64) -> Result<Parameters, ParameterValueError> {
        let mut table = toml::Table::try_from(self)?;
        table.insert(key.to_owned(), toml::Value::Float(value));
        let text = toml::to_string(&table)?;
        Parameters::from_toml("", &text).map_err(|e| match e {
            ParameterError::Invalid { message, .. } | ParameterError::Unreadable { message, .. } => {
                ParameterValueError::Invalid { key: key.to_owned(), message }
            }
            ParameterError::UnknownKey { key, .. } => ParameterValueError::UnknownKey { key },
        })
    }

    /// The resolved parameters by name, for reports.
    pub fn to_map(&self) -> BTreeMap<String, serde_json::Value> {
        match serde_json::to_value(self) {
            Ok(serde_json::Value::Object(map)) => map.into_iter().collect(),
            _ => BTreeMap::new(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_empty_file_gives_the_defaults() {
        assert_eq!(Parameters::from_toml("p.toml", "").unwrap(), Parameters::default());
    }

    #[test]
    fn keys_override_defaults_of_both_platform_and_gangway() {
        let p = Parameters::from_toml("p.toml", "h0 = 0.7\nm_main = 30\nI_top = [1, 2, 3]\n").unwrap();
        assert_eq!((p.h0, p.gangway.m_main, p.I_top), (0.7, 30.0, [1.0, 2.0, 3.0]));
    }

    #[test]
    fn slew_and_luff_ranges_are_optional() {
        let p = Parameters::from_toml("p.toml", "alpha_min = -0.3\nalpha_max = 0.4\n").unwrap();
        assert_eq!((p.alpha_min, p.alpha_max, p.gamma_min), (Some(-0.3), Some(0.4), None));
        let error = Parameters::from_toml("p.toml", "gamma_min = 1\ngamma_max = -1\n").unwrap_err().to_string();
        assert!(error.contains("gamma_min = 1 is not below gamma_max = -1"), "{error}");
    }

    #[test]
    fn bad_files_are_refused_with_the_key_named() {
        let error = |text: &str| Parameters::from_toml("p.toml", text).unwrap_err().to_string();
        assert_eq!(error("h0 = 0.7\nlength = 3\n"), "p.toml:2: unknown parameter `length`");
        assert_eq!(error("m_top = -1\n"), "p.toml:1: parameter `m_top`: must not be negative, found -1");
        assert_eq!(error("r_top = 0\n"), "p.toml:1: parameter `r_top`: must be positive, found 0");
        assert_eq!(error("leg_min = 0.9\n"), "p.toml:1: parameter `leg_min`: leg_min = 0.9 is not below leg_max = 0.8");
        assert_eq!(error("I_top = [1, 2]\n"), "p.toml:1: parameter `I_top`: expected 3 numbers, found 2");
        assert_eq!(error("g = \"fast\"\n"), "p.toml:1: parameter `g`: `\"fast\"` is not a number");
        assert!(error("g = \n").starts_with("p.toml: line 1:"));
    }

    #[test]
    fn the_platform_kind_is_a_name_and_the_hexapods_dimensions_have_plausible_ranges() {
        let p = Parameters::from_toml("p.toml", "platform_kind = \"6ups\"\nhex_r_top = 0.35\n").unwrap();
        assert_eq!((p.platform_kind, p.hex_r_top, p.hex_beta_base_deg), (PlatformKind::Hexapod, 0.35, 20.0));
        let error = |text: &str| Parameters::from_toml("p.toml", text).unwrap_err().to_string();
        assert_eq!(error("platform_kind = \"stewart\"\n"), "p.toml:1: parameter `platform_kind`: unknown platform kind `stewart`: use \"3upu-up\" or \"6ups\"");
        assert!(error("platform_kind = 6\n").contains("`6` is not a platform kind"));
        assert_eq!(error("hex_beta_top_deg = 130\n"), "p.toml:1: parameter `hex_beta_top_deg`: 130 ° is outside the plausible range [0, 120] °");
        assert_eq!(error("hex_r_base = 0\n"), "p.toml:1: parameter `hex_r_base`: must be positive, found 0");
    }

    #[test]
    fn a_hexapod_that_cannot_stand_at_rest_is_refused_naming_its_parameters() {
        let error = |text: &str| Parameters::from_toml("p.toml", text).unwrap_err().to_string();
        let coincident = error("platform_kind = \"6ups\"\nhex_beta_base_deg = 0\n");
        assert!(coincident.starts_with("p.toml:2: parameter `hex_beta_base_deg`: 6ups hexapod: the base joints of legs 1 and 2 coincide"), "{coincident}");
        let top = error("platform_kind = \"6ups\"\nhex_beta_top_deg = 120\n");
        assert!(top.contains("parameter `hex_beta_top_deg`") && top.contains("top joints of legs"), "{top}");
        let singular = error("platform_kind = \"6ups\"\nhex_r_top = 0.5\nhex_beta_base_deg = 60\nhex_beta_top_deg = 60\n");
        assert!(singular.starts_with("p.toml:4: parameter `hex_r_base`: 6ups hexapod: the pose at rest is singular"), "{singular}");
        assert!(singular.contains("hex_r_top = 0.5, hex_beta_base_deg = 60, hex_beta_top_deg = 60, h0 = 0.65"), "{singular}");
        // Legs of about 0.725 m at rest: a stroke ending at 0.7 m cannot hold them.
        let stroke = error("platform_kind = \"6ups\"\nleg_max = 0.7\n");
        assert!(stroke.starts_with("p.toml:2: parameter `leg_min`: 6ups hexapod: the legs at rest are 0.725"), "{stroke}");
        assert!(stroke.contains("outside the stroke [0.55, 0.7] m (leg_min, leg_max) at h0 = 0.65 m"), "{stroke}");
        // The same dimensions on the 3UPU/UP are not its geometry, and are accepted.
        assert!(Parameters::from_toml("p.toml", "hex_beta_base_deg = 0\nleg_max = 0.7\n").is_ok());
    }

    /// The project's own model document (`docs/model.md`) lists every parameter with its default,
    /// and nothing else: a parameter added, renamed or given another default without the
    /// document fails here.
    #[test]
    fn the_model_document_lists_every_parameter_with_its_default() {
        let document = include_str!("../../docs/model.md");
        let rows: std::collections::BTreeMap<String, Vec<f64>> = document
            .lines()
            .filter_map(|line| {
                let cells: Vec<&str> = line.split('|').map(str::trim).collect();
                let name = cells.get(1)?.strip_prefix('`')?.strip_suffix('`')?;
                let numbers = cells.get(2)?.trim_matches(|c| c == '[' || c == ']');
                let values: Option<Vec<f64>> = numbers.split(',').map(|x| x.trim().parse().ok()).collect();
                Some((name.to_owned(), values?))
            })
            .collect();
        let texts: std::collections::BTreeMap<String, String> = document
            .lines()
            .filter_map(|line| {
                let cells: Vec<&str> = line.split('|').map(str::trim).collect();
                let name = cells.get(1)?.strip_prefix('`')?.strip_suffix('`')?;
                Some((name.to_owned(), cells.get(2)?.to_string()))
            })
            .collect();
        let parameters = Parameters::default().to_map();
        for (name, value) in &parameters {
            if let serde_json::Value::String(text) = value {
                // A name, such as the platform kind: written out in quotes.
                assert_eq!(texts.get(name), Some(&format!("`\"{text}\"`")), "docs/model.md's default of `{name}`");
                continue;
            }
            let expected: Vec<f64> = match value {
                serde_json::Value::Array(items) => items.iter().filter_map(|v| v.as_f64()).collect(),
                other => other.as_f64().into_iter().collect(),
            };
            if expected.is_empty() {
                // An optional range, absent by default: named in the text.
                assert!(document.contains(&format!("`{name}`")), "docs/model.md does not name `{name}`");
                continue;
            }
            assert_eq!(rows.get(name), Some(&expected), "docs/model.md's default of `{name}`");
        }
        for name in rows.keys().chain(texts.keys().filter(|name| texts[*name].starts_with("`\""))) {
            assert!(parameters.contains_key(name), "docs/model.md lists `{name}`, which is not a parameter");
        }
    }
}
