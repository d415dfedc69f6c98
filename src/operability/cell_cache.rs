//! Finished cells kept between runs (`gangway operability --resume`): each cell's outcome in a
//! file named by a hash of everything it was computed from, its numbers as their bits, so that a
//! resumed study gives the same results to the bit.
//!
//! A cached file is trusted only as far as it proves itself: it carries its cell (heading, Hs,
//! period, Tp, as bits) and the hash of the study's context, and its outcome must have the
//! study's shape (a utilisation per limit, each the cell's maximum over its limit to the bit, a
//! duty per actuator and slope), every number finite and not negative. A file that fails any of
//! these (tampered with, swapped with another cell's, truncated) is counted and its cell
//! computed again.

use std::path::{Path, PathBuf};

use serde_json::{json, Value};
use thiserror::Error;

use super::cells::{Cell, CellDuty, Outcome};
use super::criteria::Maxima;
use super::hashing::content_hash;
use super::study::Study;

/// The form of the cache's files (each carrying its cell and the context's hash since 2).
const CACHE_FORMAT: &str = "cell-cache-2";

/// A directory of finished cells.
pub struct CellCache {
    directory: PathBuf,
    /// What every cell of the study shares: the inputs' contents and settings.
    context: String,
}

/// The cache beside the output directory `out`: `<out>.cells`.
pub fn cache_directory(out: &Path) -> PathBuf {
    let name = out.file_name().map_or_else(|| "study".into(), |n| n.to_string_lossy().into_owned());
    out.with_file_name(format!("{name}.cells"))
}

fn bits(values: &[f64]) -> Value {
    Value::Array(values.iter().map(|v| json!(v.to_bits())).collect())
}

fn from_bits(value: &Value) -> Option<Vec<f64>> {
    value.as_array()?.iter().map(|v| v.as_u64().map(f64::from_bits)).collect()
}

impl CellCache {
    /// The cache in `directory` for `study`, created if absent.
    pub fn open(directory: PathBuf, study: &Study) -> std::io::Result<CellCache> {
        std::fs::create_dir_all(&directory)?;
        let read_hash = |path: &Path| std::fs::read(path).map(|bytes| content_hash(&bytes)).unwrap_or_default();
        let context = format!(
            "{} {} {} {} {} {:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?}",
            env!("CARGO_PKG_VERSION"),
            // The files' own form: those of an earlier form are other files, not rejected ones.
            CACHE_FORMAT,
            read_hash(&study.vessel_file),
            read_hash(&crate::vessel::rao_table_file(&study.vessel_file).unwrap_or_else(|| study.vessel_file.with_extension("csv"))),
            study.p_base,
            study.parameters,
            study.load,
            study.platform,
            study.gangway,
            study.landing,
            study.person,
            study.limits,
            study.spectrum,
            study.gamma,
            study.spreading,
            study.duration,
            study.time_step,
            study.seeds,
            study.frequencies,
            study.amplitudes,
            study.max_tail_energy,
            study.duty,
            study.scatter.kind,
            study.sensing,
        );
        Ok(CellCache { directory, context })
    }

    /// The directory the cells are kept in.
    pub fn directory(&self) -> &Path {
        &self.directory
    }

    /// The hash of what every cell of the study shares.
    fn context_hash(&self) -> String {
        content_hash(self.context.as_bytes())
    }

    /// `cell`'s coordinates as the cache writes them: heading, Hs, period and Tp, as bits.
    fn cell_key(cell: &Cell) -> Value {
        json!([cell.heading_deg.to_bits(), cell.hs.to_bits(), cell.period.to_bits(), cell.tp.to_bits()])
    }

    /// The file of `cell`'s outcome.
    pub fn path(&self, cell: &Cell) -> PathBuf {
        let key = format!("{} {:?} {:?} {:?} {:?}", self.context, cell.heading_deg.to_bits(), cell.hs.to_bits(), cell.period.to_bits(), cell.tp.to_bits());
        self.directory.join(format!("{}.json", content_hash(key.as_bytes())))
    }

    /// `cell`'s outcome from an earlier run of `study`, if one finished with the same inputs
    /// and its file proves it ([`CachedCell`]).
    pub fn load(&self, study: &Study, cell: &Cell) -> CachedCell {
        let path = self.path(cell);
        let text = match std::fs::read_to_string(&path) {
            Ok(text) => text,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return CachedCell::Absent,
            Err(e) => return CachedCell::Rejected { path, reason: RecordError::Unreadable(e.to_string()) },
        };
        let checked = serde_json::from_str::<Value>(&text).map_err(|e| RecordError::NotJson(e.to_string())).and_then(|value| {
            if value.get("cell") != Some(&CellCache::cell_key(cell)) {
                return Err(RecordError::OtherCell);
            }
            if value.get("context").and_then(Value::as_str) != Some(self.context_hash().as_str()) {
                return Err(RecordError::OtherStudy);
            }
            checked_outcome(study, value.get("outcome").ok_or(RecordError::NotARecord)?)
        });
        match checked {
            Ok(outcome) => CachedCell::Found(outcome),
            Err(reason) => CachedCell::Rejected { path, reason },
        }
    }

    /// Keeps `cell`'s outcome, written to a temporary file and renamed so that an interrupted
    /// write leaves nothing a later run would read (the temporary is removed when either
    /// fails, and on an interrupt).
    pub fn store(&self, cell: &Cell, outcome: &Outcome) -> std::io::Result<()> {
        // The time domain's cells, which are the ones kept, have their duty.
        if matches!(outcome, Outcome::Evaluated { duty: None, .. }) {
            return Ok(());
        }
        let value = json!({ "cell": CellCache::cell_key(cell), "context": self.context_hash(), "outcome": outcome_record(outcome) });
        let path = self.path(cell);
        let partial = path.with_extension(format!("partial-{}", std::process::id()));
        crate::io::register_partial(&partial);
        let written = std::fs::write(&partial, value.to_string()).and_then(|()| std::fs::rename(&partial, &path));
        if written.is_err() {
            let _ = std::fs::remove_file(&partial);
        }
        crate::io::unregister_partial(&partial);
        written
    }
}

/// What the cache holds for a cell.
#[derive(Debug)]
pub enum CachedCell {
    /// A finished outcome of this cell of this study, checked.
    Found(Outcome),
    /// Nothing kept for it.
    Absent,
    /// A file that is not this cell's valid outcome: the cell is computed again.
    Rejected { path: PathBuf, reason: RecordError },
}

/// Why a cell's record (cached, or sent back by a worker) is not taken.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum RecordError {
    #[error("unreadable: {0}")]
    Unreadable(String),
    #[error("not JSON: {0}")]
    NotJson(String),
    #[error("not a cell's record")]
    NotARecord,
    #[error("the record of another cell")]
    OtherCell,
    #[error("the record of another study, settings or version")]
    OtherStudy,
    #[error("{found} utilisations for a study of {limits} limits")]
    Utilisations { found: usize, limits: usize },
    #[error("the utilisation of `{criterion}` is {found}, not its maximum {maximum} over its limit {limit}")]
    Utilisation { criterion: &'static str, found: f64, maximum: f64, limit: f64 },
    #[error("a maximum that is not a finite number at least 0 ({0})")]
    Maximum(f64),
    #[error("a duty that is not {actuators} actuators by {slopes} slopes")]
    DutyShape { actuators: usize, slopes: usize },
    #[error("a duty value that is not a finite number at least 0 ({0})")]
    DutyValue(f64),
}

/// The outcome in `value` (as [`outcome_record`] writes it), checked against `study`: a
/// utilisation per limit, each the cell's maximum over the limit to the bit, every maximum and
/// duty value finite and not negative, a duty per actuator and slope.
pub fn checked_outcome(study: &Study, value: &Value) -> Result<Outcome, RecordError> {
    let outcome = outcome_from_record(value).ok_or(RecordError::NotARecord)?;
    let Outcome::Evaluated { maxima, utilisations, duty } = &outcome else { return Ok(outcome) };
    if let Some(bad) = maxima.0.iter().find(|m| !(m.is_finite() && **m >= 0.0)) {
        return Err(RecordError::Maximum(*bad));
    }
    if utilisations.len() != study.limits.len() {
        return Err(RecordError::Utilisations { found: utilisations.len(), limits: study.limits.len() });
    }
    for ((criterion, limit), found) in study.limits.iter().zip(utilisations) {
        let maximum = maxima.get(*criterion);
        if found.to_bits() != (maximum / limit).to_bits() {
            return Err(RecordError::Utilisation { criterion: criterion.name(), found: *found, maximum, limit: *limit });
        }
    }
    if let Some(duty) = duty {
        let actuators = crate::scenario::duty_actuators(study.parameters.platform_kind).len();
        let slopes = study.duty.slopes.len();
        if duty.range_sums.len() != actuators || duty.range_sums.iter().any(|r| r.len() != slopes) || duty.damage_rates.len() != actuators {
            return Err(RecordError::DutyShape { actuators, slopes });
        }
        let values = duty.range_sums.iter().flatten().copied().chain(duty.damage_rates.iter().flatten().copied());
        if let Some(bad) = values.into_iter().find(|v| !(v.is_finite() && *v >= 0.0)) {
            return Err(RecordError::DutyValue(bad));
        }
    }
    Ok(outcome)
}

/// `outcome` as JSON with every number as its bits, so that [`outcome_from_record`] gives it
/// back to the bit: how finished cells are kept, and how they travel from the workers of a
/// distributed study.
pub fn outcome_record(outcome: &Outcome) -> Value {
    match outcome {
        Outcome::NotEvaluated { reason } => json!({ "not_evaluated": reason }),
        Outcome::Evaluated { maxima, utilisations, duty } => {
            let mut value = json!({ "maxima": bits(&maxima.0), "utilisations": bits(utilisations) });
            if let Some(duty) = duty {
                value["range_sums"] = duty.range_sums.iter().map(|r| bits(r)).collect();
                value["damage_rates"] = duty.damage_rates.iter().map(|d| d.map_or(Value::Null, |d| json!(d.to_bits()))).collect();
            }
            value
        }
    }
}

/// The outcome [`outcome_record`] wrote; None when `value` is not such a record.
pub fn outcome_from_record(value: &Value) -> Option<Outcome> {
    if let Some(reason) = value.get("not_evaluated") {
        return Some(Outcome::NotEvaluated { reason: reason.as_str()?.to_owned() });
    }
    let maxima: [f64; 8] = from_bits(value.get("maxima")?)?.try_into().ok()?;
    let utilisations = from_bits(value.get("utilisations")?)?;
    let duty = match value.get("range_sums") {
        None => None,
        Some(range_sums) => {
            let range_sums = range_sums.as_array()?.iter().map(from_bits).collect::<Option<Vec<_>>>()?;
            let damage_rates = value.get("damage_rates")?.as_array()?;
            let damage_rates = damage_rates.iter().map(|d| if d.is_null() { Some(None) } else { d.as_u64().map(|b| Some(f64::from_bits(b))) }).collect::<Option<Vec<_>>>()?;
            Some(CellDuty { range_sums, damage_rates })
        }
    };
    Some(Outcome::Evaluated { maxima: Maxima(maxima), utilisations, duty })
}
