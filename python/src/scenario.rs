//! Scenario runs, as `gangway run` does them: into an output directory written whole or not at
//! all.

use std::path::PathBuf;

use pyo3::prelude::*;

use crate::errors::{raise, ScenarioError};
use gangway::scenario::{run_scenario_with, RunOptions, Scenario};

/// Runs a scenario into the directory `out` as `gangway run` does: from the file `path`, or
/// from the TOML text `text` (relative paths in it from the working directory; `name` names it
/// in errors). The GIL is released while it runs.
#[pyfunction]
#[pyo3(signature = (out, path = None, text = None, name = "scenario", summary_only = false))]
pub fn run_scenario(py: Python<'_>, out: PathBuf, path: Option<PathBuf>, text: Option<String>, name: &str, summary_only: bool) -> PyResult<()> {
    py.detach(|| -> Result<(), String> {
        gangway::io::check_output_directory(&out, &path.iter().cloned().collect::<Vec<_>>()).map_err(|e| e.to_string())?;
        let scenario = match (&path, &text) {
            (Some(path), None) => Scenario::load(path).map_err(|e| e.to_string())?,
            (None, Some(text)) => Scenario::from_toml(name, text).map_err(|e| e.to_string())?,
            _ => return Err("a scenario is run from a file or from its text, one of the two".to_owned()),
        };
        gangway::io::check_output_directory(&out, &scenario.inputs).map_err(|e| e.to_string())?;
        run_scenario_with(&scenario, &out, RunOptions { summary_only }).map_err(|e| e.to_string())
    })
    .map_err(raise::<ScenarioError>)
}
