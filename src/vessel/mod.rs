//! Vessels: their RAOs at a reference point in this project's conventions (docs/vessels.md),
//! read from vessel files ([`Vessel::load`]), interpolated in frequency and heading
//! ([`RaoTable::at`]).

mod file;
mod rao_table;

pub use file::{rao_columns, read_rao_table, Vessel, VesselError, WaterDepth, CONVENTIONS, MAX_VESSEL_BYTES};
pub use rao_table::{HeadingSymmetry, RaoTable, TableError, DEGREES_OF_FREEDOM};
