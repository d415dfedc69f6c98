//! Columns of numbers between Python and the crate: f64 slices as native-endian bytes, and a
//! numeric CSV file read into columns.

use pyo3::prelude::*;
use pyo3::types::PyByteArray;

use crate::errors::{raise, GangwayError};

/// The f64 values of `bytes` (native endian), as numpy's `tobytes()` gives them.
pub fn values_of(bytes: &[u8], name: &str) -> PyResult<Vec<f64>> {
    if bytes.len() % 8 != 0 {
        return Err(raise::<GangwayError>(format!("column `{name}`: {} bytes is not a whole number of 8-byte floats", bytes.len())));
    }
    Ok(bytes.chunks_exact(8).map(|b| f64::from_ne_bytes(b.try_into().expect("eight bytes"))).collect())
}

/// `values` as native-endian bytes, for numpy's `frombuffer` (a bytearray: the array it gives
/// is writable, with no copy).
pub fn bytes_of<'py>(py: Python<'py>, values: &[f64]) -> Bound<'py, PyByteArray> {
    PyByteArray::new_with(py, values.len() * 8, |buffer| {
        for (chunk, value) in buffer.chunks_exact_mut(8).zip(values) {
            chunk.copy_from_slice(&value.to_ne_bytes());
        }
        Ok(())
    })
    .expect("filling bytes cannot fail")
}

/// The header and the columns (native f64 bytes) of the numeric CSV file at `path`, such as a
/// run's `timeseries.csv` or a solve's output: every field a number, parsed to the nearest f64
/// (so a file the crate wrote gives back its values to the bit).
#[pyfunction]
pub fn read_numeric_csv<'py>(py: Python<'py>, path: std::path::PathBuf) -> PyResult<(Vec<String>, Vec<Bound<'py, PyByteArray>>)> {
    let read = py.detach(|| -> Result<(Vec<String>, Vec<Vec<f64>>), String> {
        let file = path.display().to_string();
        let mut reader = csv::ReaderBuilder::new().has_headers(true).from_path(&path).map_err(|e| format!("{file}: {e}"))?;
        let names: Vec<String> = reader.headers().map_err(|e| format!("{file}: {e}"))?.iter().map(|h| h.trim().to_owned()).collect();
        let mut columns = vec![Vec::new(); names.len()];
        for (row, record) in reader.records().enumerate() {
            let record = record.map_err(|e| format!("{file}: {e}"))?;
            for (k, (column, field)) in columns.iter_mut().zip(record.iter()).enumerate() {
                let value: f64 = field.trim().parse().map_err(|_| format!("{file}: row {}: column `{}`: malformed number `{field}`", row + 1, names[k]))?;
                column.push(value);
            }
        }
        Ok((names, columns))
    });
    let (names, columns) = read.map_err(raise::<GangwayError>)?;
    Ok((names, columns.iter().map(|c| bytes_of(py, c)).collect()))
}
