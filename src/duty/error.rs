//! What goes wrong in a duty analysis, with the place it went wrong.

use std::path::PathBuf;

use thiserror::Error;

/// A duty analysis that cannot be made or written.
#[derive(Debug, Error)]
pub enum DutyError {
    /// A settings file that cannot be used: the file, the line and what is wrong.
    #[error("{file}:{line}: {message}")]
    Settings { file: String, line: usize, message: String },
    /// A series file that cannot be read, or a column it lacks.
    #[error("{file}: {message}")]
    Series { file: String, message: String },
    /// A value of a series file that cannot be used.
    #[error("{file}: line {line} (row {row}): column `{column}`: {message}")]
    Value { file: String, line: u64, row: u64, column: String, message: String },
    /// A value of a series given as columns: its row (from 1) and column.
    #[error("series: row {row}: column `{column}`: {message}")]
    ColumnValue { row: u64, column: String, message: String },
    /// A series handed to the library that cannot be analysed: its column and sample.
    #[error("column `{column}`, sample {sample}: {message}")]
    Sample { column: String, sample: usize, message: String },
    /// A settings file that cannot be read.
    #[error("{file}: {message}")]
    Unreadable { file: String, message: String },
    /// Hydraulics given for an actuator whose speed is not given.
    #[error("hydraulics for `{0}` need its speed: give --column {0}:SPEED")]
    NoSpeed(String),
    /// Two columns named alike: the same force twice, or names whose plots share a file.
    #[error("`--column {0}` is given twice, or shares its plot's file name with another column")]
    DuplicateColumn(String),
    #[error("{file}: {samples} sample(s): a duty analysis needs at least two")]
    TooFewSamples { file: String, samples: usize },
    /// A series longer than [`crate::duty::MAX_SERIES_SAMPLES`]: refused as it is read, before
    /// its columns fill the memory.
    #[error("{file}: more than {limit} samples, the most a duty series may hold (split it, or thin it to the rate its actuators need)")]
    TooManySamples { file: String, limit: u64 },
    /// A `--column` argument that is not `FORCE` or `FORCE:SPEED`.
    #[error("`--column {0}`: give a force column, or FORCE:SPEED with its actuator's speed column")]
    ColumnArgument(String),
    #[error("writing {}: {source}", path.display())]
    Output { path: PathBuf, source: std::io::Error },
    #[error("{}: {message}", path.display())]
    Plot { path: PathBuf, message: String },
    #[error(transparent)]
    Json(#[from] serde_json::Error),
    /// A number of the duty came out NaN or infinite (`F4.power.energy`): the series are too
    /// large for it, and nothing is written.
    #[error("duty `{0}` is not finite: the series are too large for a finite result; nothing was written")]
    NonFinite(String),
}
