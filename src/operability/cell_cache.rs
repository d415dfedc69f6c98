//! Finished cells kept between runs (`gangway operability --resume`): each cell's outcome in a
//! file named by a hash of everything it was computed from, its numbers as their bits, so that a
//! resumed study gives the same results to the bit.

use std::path::{Path, PathBuf};

use serde_json::{json, Value};

use super::cells::{Cell, CellDuty, Outcome};
use super::criteria::Maxima;
use super::hashing::content_hash;
use super::study::Study;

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
            "{} {} {} {} {:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?}",
            env!("CARGO_PKG_VERSION"),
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

    /// The file of `cell`'s outcome.
    fn path(&self, cell: &Cell) -> PathBuf {
        let key = format!("{} {:?} {:?} {:?} {:?}", self.context, cell.heading_deg.to_bits(), cell.hs.to_bits(), cell.period.to_bits(), cell.tp.to_bits());
        self.directory.join(format!("{}.json", content_hash(key.as_bytes())))
    }

    /// `cell`'s outcome from an earlier run, if one finished with the same inputs.
    pub fn load(&self, cell: &Cell) -> Option<Outcome> {
        let text = std::fs::read_to_string(self.path(cell)).ok()?;
        outcome_from_record(&serde_json::from_str(&text).ok()?)
    }

    /// Keeps `cell`'s outcome, written to a temporary file and renamed so that an interrupted
    /// write leaves nothing a later run would read.
    pub fn store(&self, cell: &Cell, outcome: &Outcome) -> std::io::Result<()> {
        // The time domain's cells, which are the ones kept, have their duty.
        if matches!(outcome, Outcome::Evaluated { duty: None, .. }) {
            return Ok(());
        }
        let value = outcome_record(outcome);
        let path = self.path(cell);
        let partial = path.with_extension(format!("partial-{}", std::process::id()));
        std::fs::write(&partial, value.to_string())?;
        std::fs::rename(&partial, &path).inspect_err(|_| {
            let _ = std::fs::remove_file(&partial);
        })
    }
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
