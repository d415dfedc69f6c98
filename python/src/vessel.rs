//! Vessel files: a WAMIT import, a table given as text, and what a vessel file holds.

use std::path::PathBuf;

use pyo3::prelude::*;

use crate::errors::{raise, VesselError};
use gangway::vessel::{import_wamit as import_wamit_text, read_rao_table, HeadingSymmetry, Vessel, WamitImport, WaterDepth};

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
    let text = gangway::machine::read_text_file(&file, gangway::vessel::MAX_VESSEL_BYTES).map_err(|e| raise::<VesselError>(format!("{}: {e}", file.display())))?;
    let settings = WamitImport { name, ulen, port_starboard_symmetric, reference_point, water_depth: self::water_depth(water_depth)? };
    let (vessel, _) = import_wamit_text(&file.display().to_string(), &text, &settings).map_err(raise::<VesselError>)?;
    gangway::vessel::check_vessel_output(&out, std::slice::from_ref(&file)).map_err(raise::<VesselError>)?;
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
