//! The duty of a series, from a file or from columns, as `gangway duty` computes and writes it.

use std::path::PathBuf;

use pyo3::prelude::*;
use pyo3::types::PyBytes;

use crate::columns::values_of;
use crate::errors::{raise, DutyError};

/// The duty of the columns `columns` (`FORCE` or `FORCE:SPEED`) of the series file `series`,
/// with the settings file `settings`, written into `out` as `gangway duty` does.
#[pyfunction]
#[pyo3(signature = (series, columns, out, settings = None))]
pub fn duty_of_series(py: Python<'_>, series: PathBuf, columns: Vec<String>, out: PathBuf, settings: Option<PathBuf>) -> PyResult<()> {
    py.detach(|| -> Result<(), String> {
        let inputs: Vec<PathBuf> = std::iter::once(series.clone()).chain(settings.clone()).collect();
        gangway::io::check_output_directory(&out, &inputs).map_err(|e| e.to_string())?;
        let (result, _) = gangway::duty::duty_of_series_file(&series, &columns, settings.as_deref()).map_err(|e| e.to_string())?;
        write_duty_whole(&out, &inputs, &result)
    })
    .map_err(raise::<DutyError>)
}

/// The duty of the columns `columns` (`FORCE` or `FORCE:SPEED`) of a series given as columns
/// (`names[k]` → `values[k]`, native f64 bytes, with the time `t`), checked as a series file's
/// are; `duty.json`'s contents as JSON, and with `out` its files written there as
/// `gangway duty` writes them.
#[pyfunction]
#[pyo3(signature = (names, values, columns, out = None, settings = None))]
pub fn duty_of_columns(py: Python<'_>, names: Vec<String>, values: Vec<Bound<'_, PyBytes>>, columns: Vec<String>, out: Option<PathBuf>, settings: Option<PathBuf>) -> PyResult<String> {
    let values: Vec<Vec<f64>> = values.iter().zip(&names).map(|(v, name)| values_of(v.as_bytes(), name)).collect::<PyResult<_>>()?;
    py.detach(|| -> Result<String, String> {
        let inputs: Vec<PathBuf> = settings.iter().cloned().collect();
        if let Some(out) = &out {
            gangway::io::check_output_directory(out, &inputs).map_err(|e| e.to_string())?;
        }
        let slices: Vec<&[f64]> = values.iter().map(Vec::as_slice).collect();
        let (result, _) = gangway::duty::duty_of_columns(&names, &slices, &columns, settings.as_deref()).map_err(|e| e.to_string())?;
        if let Some(out) = &out {
            write_duty_whole(out, &inputs, &result)?;
        }
        serde_json::to_string(&result.json()).map_err(|e| e.to_string())
    })
    .map_err(raise::<DutyError>)
}

/// What went wrong writing the duty's files, as its text.
struct Failed(String);

impl From<gangway::io::StagingError> for Failed {
    fn from(error: gangway::io::StagingError) -> Failed {
        Failed(error.to_string())
    }
}

/// `duty.json` and the histograms written into `out` whole, as `gangway duty` writes them.
fn write_duty_whole(out: &std::path::Path, inputs: &[PathBuf], result: &gangway::duty::Duty) -> Result<(), String> {
    gangway::io::write_whole(out, inputs, |staging| gangway::duty::write_duty(staging, result).map_err(|e| Failed(e.to_string()))).map_err(|Failed(message)| message)
}
