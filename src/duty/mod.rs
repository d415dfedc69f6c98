//! Actuator duty: what a run's whole history asks of each actuator, beyond its peak force.
//!
//! Rainflow cycles per ASTM E1049-85 ([`rainflow`]), their range histogram, damage-equivalent
//! loads and Miner damage ([`fatigue`]), the mechanical power `P = F·v` and a hydraulic
//! actuator's flow ([`power`]), asked for by [`DutySettings`] and gathered per actuator by
//! [`duty`]. `gangway run` adds the result to its summary; `gangway duty` computes it for series
//! from elsewhere ([`read_series`], [`write_duty`]).

mod analysis;
mod error;
mod fatigue;
mod plot;
mod power;
mod rainflow;
mod series_file;
mod settings;

use std::path::Path;

pub use analysis::{duty, ActuatorDuty, ActuatorSeries, Duty};
pub use error::DutyError;
pub use fatigue::{damage_equivalent_load, miner_damage, RangeHistogram, SnCurve};
pub use power::{FlowStatistics, HydraulicActuator, PowerStatistics};
pub use rainflow::{rainflow, Cycle, Rainflow};
pub use series_file::{read_series, SeriesTable, MAX_SERIES_SAMPLES};
pub use settings::{DutySettings, DutySpec, Place, DEFAULT_BINS, DEFAULT_SLOPES};

/// The unit of an actuator's force by its docs/model.md name: torques `T…` in N·m, forces in N;
/// another tool's column keeps no unit.
pub fn force_unit(name: &str) -> &'static str {
    if name.starts_with('T') && name[1..].chars().all(|c| c.is_ascii_digit()) && name.len() > 1 {
        "N·m"
    } else if name.starts_with('F') {
        "N"
    } else {
        ""
    }
}

/// Writes `duty.json` and one range histogram `duty_<actuator>.svg` per actuator into
/// `directory`.
pub fn write_duty(directory: &Path, duty: &Duty) -> Result<(), DutyError> {
    let path = directory.join("duty.json");
    let text = serde_json::to_string_pretty(&duty.json())? + "\n";
    std::fs::write(&path, text).map_err(|source| DutyError::Output { path: path.clone(), source })?;
    write_histograms(directory, duty)
}

/// One range histogram `duty_<actuator>.svg` per actuator, into `directory`.
pub fn write_histograms(directory: &Path, duty: &Duty) -> Result<(), DutyError> {
    for actuator in &duty.actuators {
        plot::histogram(&directory.join(format!("duty_{}.svg", file_stem(&actuator.name))), actuator)?;
    }
    Ok(())
}

/// An actuator's name as part of a file name.
pub fn file_stem(name: &str) -> String {
    name.chars().map(|c| if c.is_ascii_alphanumeric() || c == '_' || c == '-' { c } else { '_' }).collect()
}

/// Reads a settings file for `gangway duty` for the actuators `actuators`.
pub fn load_settings(path: &Path, actuators: &[&str]) -> Result<DutySettings, DutyError> {
    let file = path.display().to_string();
    let unreadable = |message: String| DutyError::Unreadable { file: file.clone(), message };
    let opened = std::fs::File::open(path).map_err(|e| unreadable(format!("opening: {e}")))?;
    // A settings file is a few hundred bytes: one above 1 MiB is refused without being read whole.
    let mut bytes = Vec::new();
    std::io::Read::read_to_end(&mut std::io::Read::take(opened, (1 << 20) + 1), &mut bytes).map_err(|e| unreadable(format!("reading: {e}")))?;
    if bytes.len() > 1 << 20 {
        return Err(unreadable("longer than 1048576 bytes, the most a settings file may be".to_owned()));
    }
    let text = String::from_utf8(bytes).map_err(|e| unreadable(format!("not UTF-8 text (byte {})", e.utf8_error().valid_up_to())))?;
    let line_of = |offset: usize| text[..offset.min(text.len())].matches('\n').count() + 1;
    let spec: DutySpec = toml::from_str(&text).map_err(|e| DutyError::Settings {
        file: file.clone(),
        line: e.span().map_or(1, |s| line_of(s.start)),
        message: e.message().to_owned(),
    })?;
    let place = |span: std::ops::Range<usize>, message: String| DutyError::Settings { file: file.clone(), line: line_of(span.start), message };
    DutySettings::check(&spec, "", actuators, &[], &place)
}

/// A `--column` argument: a force column, or `FORCE:SPEED` with its actuator's speed column.
pub fn column_argument(argument: &str) -> Result<(String, Option<String>), DutyError> {
    let bad = || DutyError::ColumnArgument(argument.to_owned());
    let mut parts = argument.split(':');
    let force = parts.next().filter(|f| !f.is_empty()).ok_or_else(bad)?;
    let speed = parts.next();
    if parts.next().is_some() || speed.is_some_and(str::is_empty) {
        return Err(bad());
    }
    Ok((force.to_owned(), speed.map(str::to_owned)))
}

/// What `gangway duty` is asked for: each force with its speed column when paired
/// (`FORCE:SPEED`), the settings, and every column to read; checked before anything is read.
struct DutyRequest {
    pairs: Vec<(String, Option<String>)>,
    settings: DutySettings,
    wanted: Vec<String>,
}

impl DutyRequest {
    /// The columns `columns` (each `FORCE` or `FORCE:SPEED`, as the command line takes them)
    /// with the settings file `settings` (the defaults without one): a force asked twice and
    /// hydraulics without a speed are refused.
    fn new(columns: &[String], settings: Option<&Path>) -> Result<DutyRequest, DutyError> {
        let pairs = columns.iter().map(|c| column_argument(c)).collect::<Result<Vec<_>, _>>()?;
        let forces: Vec<&str> = pairs.iter().map(|(force, _)| force.as_str()).collect();
        let mut stems = std::collections::BTreeSet::new();
        if let Some(twice) = forces.iter().find(|f| !stems.insert(file_stem(f))) {
            return Err(DutyError::DuplicateColumn((*twice).to_owned()));
        }
        let settings = match settings {
            Some(path) => load_settings(path, &forces)?,
            None => DutySettings::default(),
        };
        if let Some(without) = settings.hydraulics.keys().find(|name| pairs.iter().any(|(f, speed)| f == *name && speed.is_none())) {
            return Err(DutyError::NoSpeed(without.clone()));
        }
        let mut wanted: Vec<String> = Vec::new();
        for (force, speed) in &pairs {
            for name in std::iter::once(force).chain(speed) {
                if !wanted.contains(name) {
                    wanted.push(name.clone());
                }
            }
        }
        Ok(DutyRequest { pairs, settings, wanted })
    }

    /// The duty of `table` (which holds every wanted column); a non-finite result is refused.
    fn duty_of(&self, table: &SeriesTable) -> Result<(Duty, usize), DutyError> {
        let actuators: Vec<ActuatorSeries> = self
            .pairs
            .iter()
            .map(|(force, speed)| ActuatorSeries { name: force, unit: force_unit(force), force: table.column(force), speed: speed.as_deref().map(|s| (s, table.column(s))) })
            .collect();
        let result = duty(&table.time, &actuators, &self.settings)?;
        if let Some(quantity) = result.first_non_finite() {
            return Err(DutyError::NonFinite(quantity));
        }
        Ok((result, table.time.len()))
    }
}

/// `gangway duty`'s work before anything is written: the duty of the columns `columns` of the
/// series file `series` (each `FORCE` or `FORCE:SPEED`, as the command line takes them), with
/// the settings file `settings` (the defaults without one). Every argument is checked first: a
/// force asked twice, hydraulics without a speed, a column the file lacks, a non-finite result
/// are refused with what and where. Returns the duty and the number of samples read.
pub fn duty_of_series_file(series: &Path, columns: &[String], settings: Option<&Path>) -> Result<(Duty, usize), DutyError> {
    let request = DutyRequest::new(columns, settings)?;
    request.duty_of(&read_series(series, &request.wanted)?)
}

/// [`duty_of_series_file`] of a series given as columns: `names[k]` holds `values[k]`, one value
/// per sample, with the time `t` (s) among them; checked as a file's are (every value finite,
/// the times increasing, at least two samples), errors naming the row (from 1) and column.
pub fn duty_of_columns(names: &[String], values: &[&[f64]], columns: &[String], settings: Option<&Path>) -> Result<(Duty, usize), DutyError> {
    let request = DutyRequest::new(columns, settings)?;
    request.duty_of(&SeriesTable::of_columns(names, values, &request.wanted)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn torques_are_in_newton_metres_forces_in_newtons_and_other_columns_have_no_unit() {
        // docs/model.md's names: T1, T2 are torques (N·m); F1…F5, F_pp forces (N).
        for (name, unit) in [("T1", "N·m"), ("T2", "N·m"), ("T12", "N·m"), ("F1", "N"), ("F_pp", "N"), ("F", "N")] {
            assert_eq!(force_unit(name), unit, "{name}");
        }
        // Not a torque: `T` alone, `T` followed by other than digits; other columns.
        for name in ["T", "Tx", "T1a", "t", "l5_d", "pressure", "1T"] {
            assert_eq!(force_unit(name), "", "{name}");
        }
    }

    #[test]
    fn a_settings_file_of_one_mebibyte_is_read_and_one_byte_more_is_refused() {
        let path = std::env::temp_dir().join(format!("gangway-duty-settings-{}.toml", std::process::id()));
        let body = "slopes = [3.0]\n";
        let padded = |size: usize| format!("{body}{}\n", "#".repeat(size - body.len() - 1));
        std::fs::write(&path, padded(1 << 20)).unwrap();
        assert_eq!(load_settings(&path, &["F1"]).unwrap().slopes, [3.0]);
        std::fs::write(&path, padded((1 << 20) + 1)).unwrap();
        assert!(load_settings(&path, &["F1"]).unwrap_err().to_string().contains("longer than 1048576 bytes"));
        std::fs::remove_file(path).unwrap();
    }

    #[test]
    fn a_series_duration_is_its_last_time_less_its_first() {
        // From t = 100 s to 110 s: ten seconds, and one reference cycle per second of it.
        let names = ["t".to_owned(), "F1".to_owned()];
        let (time, force) = ([100.0, 104.0, 110.0], [0.0, 5.0, 0.0]);
        let (duty, samples) = duty_of_columns(&names, &[&time, &force], &["F1".to_owned()], None).unwrap();
        assert_eq!((duty.duration, duty.reference_cycles, samples), (10.0, 10.0, 3));
    }

    #[test]
    fn a_file_stem_keeps_letters_digits_underscores_and_hyphens() {
        assert_eq!(file_stem("F_pp"), "F_pp");
        assert_eq!(file_stem("leg-1"), "leg-1");
        assert_eq!(file_stem("a/b c.d"), "a_b_c_d");
        assert_eq!(file_stem("F°1"), "F_1");
        // Two forces whose stems are the same would write one histogram: refused.
        let twice = DutyRequest::new(&["a/b".to_owned(), "a.b".to_owned()], None).err().map(|e| e.to_string());
        assert!(twice.is_some_and(|e| e.contains("a.b")), "a repeated stem is refused");
    }
}
