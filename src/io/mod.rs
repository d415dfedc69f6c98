//! Tables in and out: states read from CSV and solved into rows of forces (MODEL.md's
//! command-line contract), and rows of numbers written as CSV text.

mod number_rows;
mod state_table;

pub use number_rows::NumberRows;
pub use state_table::{input_columns, solve_file, solve_stream, TableError, OUTPUT_COLUMNS};
