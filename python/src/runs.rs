//! Scenario runs, the duty of a series, and vessel files: each as its command does it, into an
//! output written whole or not at all.

use std::path::PathBuf;

use pyo3::prelude::*;
use pyo3::types::PyBytes;

use crate::columns::values_of;

use crate::errors::{raise, DutyError, GangwayError, ScenarioError, VesselError};
use gangway::scenario::{run_scenario_with, RunOptions, Scenario};
use gangway::vessel::{import_wamit as import_wamit_text, read_rao_table, HeadingSymmetry, Vessel, WamitImport, WaterDepth};

/// Runs a scenario into the directory `out` as `gangway run` does: from the file `path`, or
/// from the TOML text `text` (relative paths in it from the working directory; `name` names it
/// in errors). The GIL is released while it runs.
#[pyfunction]
#[pyo3(signature = (out, path = None, text = None, name = "scenario", summary_only = false))]
pub fn run_scenario(py: Python<'_>, out: PathBuf, path: Option<PathBuf>, text: Option<String>, name: &str, summary_only: bool) -> PyResult<()> {
    py.detach(|| -> Result<(), String> {
        gangway::io::check_output_directory(&out).map_err(|e| e.to_string())?;
        let scenario = match (&path, &text) {
            (Some(path), None) => Scenario::load(path).map_err(|e| e.to_string())?,
            (None, Some(text)) => Scenario::from_toml(name, text).map_err(|e| e.to_string())?,
            _ => return Err("a scenario is run from a file or from its text, one of the two".to_owned()),
        };
        run_scenario_with(&scenario, &out, RunOptions { summary_only }).map_err(|e| e.to_string())
    })
    .map_err(raise::<ScenarioError>)
}

/// The duty of the columns `columns` (`FORCE` or `FORCE:SPEED`) of the series file `series`,
/// with the settings file `settings`, written into `out` as `gangway duty` does.
#[pyfunction]
#[pyo3(signature = (series, columns, out, settings = None))]
pub fn duty_of_series(py: Python<'_>, series: PathBuf, columns: Vec<String>, out: PathBuf, settings: Option<PathBuf>) -> PyResult<()> {
    py.detach(|| -> Result<(), String> {
        gangway::io::check_output_directory(&out).map_err(|e| e.to_string())?;
        let (result, _) = gangway::duty::duty_of_series_file(&series, &columns, settings.as_deref()).map_err(|e| e.to_string())?;
        let staging = gangway::io::Staging::create(&out).map_err(|e| e.to_string())?;
        if let Err(e) = gangway::duty::write_duty(staging.path(), &result) {
            staging.discard();
            return Err(e.to_string());
        }
        staging.move_into(&out).map_err(|e| e.to_string())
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
        if let Some(out) = &out {
            gangway::io::check_output_directory(out).map_err(|e| e.to_string())?;
        }
        let slices: Vec<&[f64]> = values.iter().map(Vec::as_slice).collect();
        let (result, _) = gangway::duty::duty_of_columns(&names, &slices, &columns, settings.as_deref()).map_err(|e| e.to_string())?;
        if let Some(out) = &out {
            let staging = gangway::io::Staging::create(out).map_err(|e| e.to_string())?;
            if let Err(e) = gangway::duty::write_duty(staging.path(), &result) {
                staging.discard();
                return Err(e.to_string());
            }
            staging.move_into(out).map_err(|e| e.to_string())?;
        }
        serde_json::to_string(&result.json()).map_err(|e| e.to_string())
    })
    .map_err(raise::<DutyError>)
}

fn water_depth(depth: Option<f64>) -> PyResult<WaterDepth> {
    match depth {
        None => Ok(WaterDepth::Infinite),
        Some(d) if d.is_finite() && d > 0.0 => Ok(WaterDepth::Finite(d)),
        Some(d) => Err(raise::<VesselError>(format!("water_depth {d}: a depth is positive (m); leave it out (None) for deep water"))),
    }
}

/// Imports WAMIT `.4` RAOs into the vessel file `out` (and its table beside it), as
/// `gangway vessel import-wamit` does.
#[pyfunction]
#[pyo3(signature = (file, out, ulen, name, reference_point, port_starboard_symmetric = false, water_depth = None))]
#[allow(clippy::too_many_arguments)]
pub fn import_wamit(file: PathBuf, out: PathBuf, ulen: f64, name: String, reference_point: [f64; 3], port_starboard_symmetric: bool, water_depth: Option<f64>) -> PyResult<()> {
    let text = gangway::machine::read_text_file(&file, gangway::vessel::MAX_VESSEL_BYTES).map_err(raise::<VesselError>)?;
    let settings = WamitImport { name, ulen, port_starboard_symmetric, reference_point, water_depth: self::water_depth(water_depth)? };
    let (vessel, _) = import_wamit_text(&file.display().to_string(), &text, &settings).map_err(raise::<VesselError>)?;
    vessel.write(&out).map_err(raise::<VesselError>)
}

/// Writes the vessel file `out` (and its RAO table beside it) from a table's CSV text
/// (`omega,heading_deg,surge_re,surge_im,…`, docs/vessels.md), checked as a vessel file's table
/// is; `table_name` names the table in errors.
#[pyfunction]
#[pyo3(signature = (out, name, description, source, reference_point, table, symmetry = "none", water_depth = None, table_name = "rao table"))]
#[allow(clippy::too_many_arguments)]
pub fn vessel_from_table(
    out: PathBuf,
    name: String,
    description: String,
    source: String,
    reference_point: [f64; 3],
    table: &str,
    symmetry: &str,
    water_depth: Option<f64>,
    table_name: &str,
) -> PyResult<()> {
    let symmetry = match symmetry {
        "none" => HeadingSymmetry::None,
        "port-starboard" => HeadingSymmetry::PortStarboard,
        other => return Err(raise::<VesselError>(format!("heading_symmetry `{other}`: use \"none\" or \"port-starboard\""))),
    };
    if let Some(bad) = reference_point.iter().find(|x| !x.is_finite()) {
        return Err(raise::<VesselError>(format!("reference_point: {bad} is not a finite coordinate (m)")));
    }
    let rao_table = read_rao_table(table_name, table, symmetry).map_err(raise::<VesselError>)?;
    let vessel = Vessel { name, description, source, reference_point, water_depth: self::water_depth(water_depth)?, symmetry, table: rao_table };
    vessel.write_with_table(&out, table).map_err(raise::<VesselError>)
}

/// What the vessel file at `path` holds, as JSON: its name, description, source, reference
/// point, water depth, symmetry, frequencies (rad/s) and headings (degrees, towards).
#[pyfunction]
pub fn show_vessel(path: PathBuf) -> PyResult<String> {
    let vessel = Vessel::load(&path).map_err(raise::<VesselError>)?;
    let depth = match vessel.water_depth {
        WaterDepth::Infinite => serde_json::Value::from("infinite"),
        WaterDepth::Finite(d) => serde_json::Value::from(d),
    };
    let symmetry = if vessel.symmetry == HeadingSymmetry::PortStarboard { "port-starboard" } else { "none" };
    let headings: Vec<f64> = vessel.table.headings().iter().map(|h| h.to_degrees()).collect();
    Ok(serde_json::json!({
        "name": vessel.name,
        "description": vessel.description,
        "source": vessel.source,
        "reference_point": vessel.reference_point,
        "water_depth": depth,
        "heading_symmetry": symmetry,
        "frequencies": vessel.table.frequencies(),
        "headings_deg": headings,
    })
    .to_string())
}

/// The TOML text of a JSON object (a Python dict through `json.dumps`), for a scenario or
/// parameters given as a dict: its plain values first, then each table as `[name]` with its own
/// tables and lists of tables written inline, the way the shipped files write them.
#[pyfunction]
pub fn json_to_toml(json: &str) -> PyResult<String> {
    let value: serde_json::Value = serde_json::from_str(json).map_err(raise::<GangwayError>)?;
    let serde_json::Value::Object(top) = value else {
        return Err(raise::<GangwayError>("a scenario or parameter set is a mapping of keys to values"));
    };
    let mut text = String::new();
    for (key, value) in top.iter().filter(|(_, v)| !v.is_object()) {
        text += &format!("{} = {}\n", toml_key(key), inline(key, value)?);
    }
    for (key, value) in top.iter().filter(|(_, v)| v.is_object()) {
        text += &format!("\n[{}]\n", toml_key(key));
        for (inner, value) in value.as_object().expect("an object") {
            text += &format!("{} = {}\n", toml_key(inner), inline(inner, value)?);
        }
    }
    Ok(text)
}

/// `key` bare when TOML allows, quoted otherwise.
fn toml_key(key: &str) -> String {
    if !key.is_empty() && key.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-') {
        key.to_owned()
    } else {
        toml::Value::String(key.to_owned()).to_string()
    }
}

/// `value` as an inline TOML value; `key` names it when it has none (null).
fn inline(key: &str, value: &serde_json::Value) -> PyResult<String> {
    use serde_json::Value;
    Ok(match value {
        Value::Null => return Err(raise::<GangwayError>(format!("`{key}` is None: TOML has no None; leave the key out"))),
        Value::Bool(b) => b.to_string(),
        Value::Number(n) if n.is_i64() || n.is_u64() => n.to_string(),
        Value::Number(n) => format!("{:?}", n.as_f64().expect("a JSON number")),
        Value::String(s) => toml::Value::String(s.clone()).to_string(),
        Value::Array(items) => format!("[{}]", items.iter().map(|v| inline(key, v)).collect::<PyResult<Vec<_>>>()?.join(", ")),
        Value::Object(entries) => {
            let fields = entries.iter().map(|(k, v)| Ok(format!("{} = {}", toml_key(k), inline(k, v)?))).collect::<PyResult<Vec<_>>>()?;
            format!("{{ {} }}", fields.join(", "))
        }
    })
}
