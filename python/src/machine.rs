//! `Machine`: states solved into every actuator force, from columns or a states file.

use pyo3::prelude::*;
use pyo3::types::{PyByteArray, PyBytes};

use crate::columns::{bytes_of, values_of};
use crate::errors::{raise, StatesError};
use crate::parameters::Parameters;
use gangway::io::{output_columns, solve_columns, solve_file_with, PlatformSource};
use gangway::LoadModel;

/// The whole machine of a parameter set.
#[pyclass(frozen, module = "gangway._native")]
pub struct Machine {
    inner: gangway::Machine,
}

fn load_model(load: &str) -> PyResult<LoadModel> {
    load.parse().map_err(raise::<StatesError>)
}

fn platform_source(platform: Option<&str>) -> PyResult<PlatformSource> {
    match platform {
        None => Ok(PlatformSource::Columns),
        Some("hold") => Ok(PlatformSource::Hold),
        Some(other) => Err(raise::<StatesError>(format!("platform `{other}`: the only platform motion given by name is \"hold\" (leave it out to take the columns)"))),
    }
}

#[pymethods]
impl Machine {
    #[new]
    fn new(parameters: &Parameters) -> Machine {
        Machine { inner: gangway::Machine::new(parameters.inner) }
    }

    #[getter]
    fn parameters(&self) -> Parameters {
        Parameters { inner: *self.inner.parameters() }
    }

    /// The columns a states table may have on this machine's platform kind.
    #[getter]
    fn input_columns(&self) -> Vec<String> {
        gangway::io::input_columns_of(self.inner.kind())
    }

    /// The output columns, in order.
    #[getter]
    fn output_columns(&self) -> Vec<&'static str> {
        output_columns(self.inner.kind()).to_vec()
    }

    /// Solves the states given as columns `names[k]` → `columns[k]` (native f64 bytes, one
    /// value per row) with the `load` model; `platform="hold"` holds the hexapod's top still.
    /// Returns the output columns' values in [`Machine::output_columns`]' order. The GIL is
    /// released while it solves.
    #[pyo3(signature = (names, columns, load = "full", platform = None))]
    fn solve_columns<'py>(&self, py: Python<'py>, names: Vec<String>, columns: Vec<Bound<'py, PyBytes>>, load: &str, platform: Option<&str>) -> PyResult<Vec<Bound<'py, PyByteArray>>> {
        let load = load_model(load)?;
        let platform = platform_source(platform)?;
        let values: Vec<Vec<f64>> = columns.iter().zip(&names).map(|(c, name)| values_of(c.as_bytes(), name)).collect::<PyResult<_>>()?;
        let solved = py.detach(|| {
            let slices: Vec<&[f64]> = values.iter().map(Vec::as_slice).collect();
            solve_columns(&self.inner, load, platform, &names, &slices)
        });
        let solved = solved.map_err(raise::<StatesError>)?;
        Ok(solved.iter().map(|column| bytes_of(py, column)).collect())
    }

    /// Solves the states file `states` into `out` exactly as `gangway solve` does (the same
    /// checks, messages and output file), on `threads` threads (all cores when `None`); returns
    /// the number of rows.
    #[pyo3(signature = (states, out, load = "full", platform = None, threads = None))]
    fn solve_file(
        &self,
        py: Python<'_>,
        states: std::path::PathBuf,
        out: std::path::PathBuf,
        load: &str,
        platform: Option<&str>,
        threads: Option<usize>,
    ) -> PyResult<u64> {
        let load = load_model(load)?;
        let platform = platform_source(platform)?;
        py.detach(|| solve_file_with(&self.inner, load, platform, threads, &states, &out)).map_err(raise::<StatesError>)
    }
}
