//! Vessels: their RAOs at a reference point in this project's conventions (docs/vessels.md),
//! read from vessel files ([`Vessel::load`]), interpolated in frequency and heading
//! ([`RaoTable::at`]), checked against the long-wave limits ([`long_wave_checks`]), imported
//! from WAMIT ([`import_wamit`]).

mod file;
mod long_wave;
mod rao_table;
mod wamit;

pub use file::{check_vessel_output, rao_columns, rao_table_file, read_rao_table, Vessel, VesselError, WaterDepth, CONVENTIONS, MAX_VESSEL_BYTES, WRITTEN_MARKER};
pub use long_wave::{long_wave_checks, wave_number, LongWaveCheck};
pub use rao_table::{HeadingSymmetry, RaoTable, TableError, DEGREES_OF_FREEDOM};
pub use wamit::{import_wamit, WamitImport};
