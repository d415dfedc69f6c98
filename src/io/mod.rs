//! Tables in and out: states read from CSV and solved into rows of forces (docs/model.md's
//! command-line contract) on every core, in order; rows of numbers written as CSV text; and
//! output directories that appear whole or not at all, also when the run is interrupted.

mod interrupt;
mod number_rows;
mod round_robin;
mod row_batch;
mod spares;
mod staging;
mod state_table;
mod threads;

pub use interrupt::remove_partials_on_interrupt;
pub use threads::MAX_THREADS;

/// Registers `path` as a partial output of this process, removed on an interrupt.
pub(crate) fn register_partial(path: &std::path::Path) {
    staging::register(path);
}

/// `path` is no partial output any more (moved into place or removed).
pub(crate) fn unregister_partial(path: &std::path::Path) {
    staging::unregister(&mut staging::partials(), path);
}
pub use number_rows::NumberRows;
pub use staging::{check_output_directory, write_whole, Staging, StagingError, OUTPUT_MARKER};
pub use crate::line_cap::MAX_LINE_BYTES;
pub use state_table::{
    input_columns, input_columns_of, output_columns, solve_columns, solve_file, solve_file_with, solve_stream, solve_stream_with, ColumnsError, PlatformSource, TableError,
    HEXAPOD_OUTPUT_COLUMNS, OUTPUT_COLUMNS,
};
