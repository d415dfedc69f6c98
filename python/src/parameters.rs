//! `Parameters`: a checked parameter set (docs/model.md's names and defaults).

use pyo3::prelude::*;

use crate::errors::{raise, ParameterError};

/// A machine's parameters, checked as the command line checks a parameter file.
#[pyclass(frozen, module = "gangway._native")]
#[derive(Clone)]
pub struct Parameters {
    pub inner: gangway::Parameters,
}

#[pymethods]
impl Parameters {
    /// The defaults (docs/model.md).
    #[new]
    fn new() -> Parameters {
        Parameters { inner: gangway::Parameters::default() }
    }

    /// The parameter file at `path` (TOML): the defaults with the file's values.
    #[staticmethod]
    fn load(path: std::path::PathBuf) -> PyResult<Parameters> {
        gangway::Parameters::load(&path).map(|inner| Parameters { inner }).map_err(raise::<ParameterError>)
    }

    /// A parameter file's text `text`, named `name` in errors.
    #[staticmethod]
    #[pyo3(signature = (text, name = "parameters"))]
    fn from_toml(text: &str, name: &str) -> PyResult<Parameters> {
        gangway::Parameters::from_toml(name, text).map(|inner| Parameters { inner }).map_err(raise::<ParameterError>)
    }

    /// Every parameter as JSON (what `gangway params` prints).
    fn to_json(&self) -> PyResult<String> {
        serde_json::to_string(&self.inner).map_err(raise::<ParameterError>)
    }

    /// `3upu-up` or `6ups`.
    #[getter]
    fn platform_kind(&self) -> String {
        self.inner.platform_kind.to_string()
    }

    fn __eq__(&self, other: &Parameters) -> bool {
        self.inner == other.inner
    }
}
