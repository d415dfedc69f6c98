//! Series from elsewhere for `gangway duty`: a CSV file with a header, a time column `t` and the
//! columns asked for (a measured log, another tool's output, or a `gangway run` time series).

use std::path::Path;

use super::error::DutyError;
use crate::csv_records::CsvRecords;
use crate::line_cap::LineCap;


/// The columns read from a series file: time (s) and each asked-for column's values, in the
/// order asked.
#[derive(Clone, Debug, PartialEq)]
pub struct SeriesTable {
    pub time: Vec<f64>,
    pub columns: Vec<(String, Vec<f64>)>,
}

impl SeriesTable {
    /// The time `t` and `wanted` of the series given as columns (`names[k]` holding
    /// `values[k]`), checked as [`read_series`] checks a file's: every value finite, the times
    /// strictly increasing, at least two samples.
    pub fn of_columns(names: &[String], values: &[&[f64]], wanted: &[String]) -> Result<SeriesTable, DutyError> {
        let series = |message: String| DutyError::Series { file: "series".to_owned(), message };
        if let Some((name, first, second)) = repeated_name(names) {
            return Err(series(format!("column `{}` appears twice (columns {first} and {second}): which one is the series?", name.escape_debug())));
        }
        let column = |name: &str| -> Result<&[f64], DutyError> {
            names.iter().position(|n| n == name).map(|k| values[k]).ok_or_else(|| series(format!("no column `{name}` (the series has {})", names.join(", "))))
        };
        let time = column("t")?;
        let mut table = SeriesTable { time: time.to_vec(), columns: Vec::new() };
        for name in wanted {
            let values = column(name)?;
            if values.len() != time.len() {
                return Err(series(format!("column `{name}` has {} values where `t` has {}", values.len(), time.len())));
            }
            table.columns.push((name.clone(), values.to_vec()));
        }
        let bad = |row: usize, column: &str, message: String| DutyError::ColumnValue { row: row as u64 + 1, column: column.to_owned(), message };
        for (k, t) in time.iter().enumerate() {
            if !t.is_finite() {
                return Err(bad(k, "t", format!("non-finite value `{t}`")));
            }
            if k > 0 && *t <= time[k - 1] {
                return Err(bad(k, "t", format!("time {t} s does not increase (the row before is at {} s)", time[k - 1])));
            }
        }
        for (name, values) in &table.columns {
            if let Some(k) = values.iter().position(|x| !x.is_finite()) {
                return Err(bad(k, name, format!("non-finite value `{}`", values[k])));
            }
        }
        if table.time.len() < 2 {
            return Err(DutyError::TooFewSamples { file: "series".to_owned(), samples: table.time.len() });
        }
        Ok(table)
    }

    /// The values of `name` (asked for when read).
    pub fn column(&self, name: &str) -> &[f64] {
        &self.columns.iter().find(|(n, _)| n == name).expect("a column asked for").1
    }
}

/// The most samples a duty series may hold: its time and each column are held in memory as
/// 8 bytes a sample (a series of 20 million samples and one column takes 320 MB), so a longer
/// one is refused as it is read rather than left to exhaust the memory. Twenty million samples
/// are 11 days at 20 Hz, or 5.5 hours at 1 kHz.
pub const MAX_SERIES_SAMPLES: u64 = 20_000_000;

/// The first name of `names` that appears twice, with its two positions (from 1).
pub(crate) fn repeated_name(names: &[String]) -> Option<(&str, usize, usize)> {
    names.iter().enumerate().find_map(|(k, name)| names[..k].iter().position(|n| n == name).map(|first| (name.as_str(), first + 1, k + 1)))
}

/// Reads `t` and `columns` from the CSV file at `path`: every value finite, at least two rows,
/// times strictly increasing, no column name twice in the header, at most
/// [`MAX_SERIES_SAMPLES`] rows; an error names the file, line, row and column.
pub fn read_series(path: &Path, columns: &[String]) -> Result<SeriesTable, DutyError> {
    read_series_at_most(path, columns, MAX_SERIES_SAMPLES)
}

/// [`read_series`] with at most `limit` rows.
fn read_series_at_most(path: &Path, columns: &[String], limit: u64) -> Result<SeriesTable, DutyError> {
    let file = path.display().to_string();
    let unreadable = |message: String| DutyError::Series { file: file.clone(), message };
    let opened = std::fs::File::open(path).map_err(|e| unreadable(format!("opening the series: {e}")))?;
    let mut records = CsvRecords::new(std::io::BufReader::new(LineCap::new(opened)));
    let names = records.read_header().map_err(|e| unreadable(e.to_string()))?;
    if let Some((name, first, second)) = repeated_name(&names) {
        return Err(unreadable(format!("header: column `{}` appears twice (columns {first} and {second}): which one is the series?", name.escape_debug())));
    }
    let position = |name: &str| -> Result<usize, DutyError> {
        names.iter().position(|n| n == name).ok_or_else(|| {
            DutyError::Series { file: file.clone(), message: format!("header: no column `{name}` (the header has {})", names.join(", ")) }
        })
    };
    let time_position = position("t")?;
    let positions: Vec<usize> = columns.iter().map(|c| position(c)).collect::<Result<_, _>>()?;
    let mut table = SeriesTable { time: Vec::new(), columns: columns.iter().map(|c| (c.clone(), Vec::new())).collect() };
    let mut row = 0u64;
    loop {
        match records.read() {
            Ok(false) => break,
            Ok(true) => {}
            Err(e) => return Err(unreadable(e.to_string())),
        }
        row += 1;
        if row > limit {
            return Err(DutyError::TooManySamples { file, limit });
        }
        let line = records.line();
        if records.len() != names.len() {
            let message = format!("{} fields where the header has {}", records.len(), names.len());
            return Err(DutyError::Value { file: file.clone(), line, row, column: "*".to_owned(), message });
        }
        let value = |k: usize, column: &str| -> Result<f64, DutyError> {
            let bad = |message: String| DutyError::Value { file: file.clone(), line, row, column: column.to_owned(), message };
            // Every field is there: the row's width is the header's.
            let bytes = records.get(k).unwrap_or(b"");
            let field = std::str::from_utf8(bytes).map(str::trim).map_err(|_| bad("not UTF-8 text".to_owned()))?;
            let x: f64 = field.parse().map_err(|_| bad(format!("malformed number `{field}`")))?;
            if x.is_finite() {
                Ok(x)
            } else {
                Err(bad(format!("non-finite value `{field}`")))
            }
        };
        let t = value(time_position, "t")?;
        if let Some(previous) = table.time.last() {
            if t <= *previous {
                let message = format!("time {t} s does not increase (the row before is at {previous} s)");
                return Err(DutyError::Value { file: file.clone(), line, row, column: "t".to_owned(), message });
            }
        }
        table.time.push(t);
        for ((name, values), &k) in table.columns.iter_mut().zip(&positions) {
            values.push(value(k, name)?);
        }
    }
    if table.time.len() < 2 {
        return Err(DutyError::TooFewSamples { file, samples: table.time.len() });
    }
    Ok(table)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn file(case: &str, text: &str) -> std::path::PathBuf {
        let path = std::env::temp_dir().join(format!("gangway-series-{}-{case}.csv", std::process::id()));
        std::fs::write(&path, text).unwrap();
        path
    }

    #[test]
    fn two_samples_are_a_series_and_one_is_not() {
        // The fewest a duty analysis takes is two samples, from a file or from columns.
        let f = vec!["F".to_owned()];
        let two = file("two", "t,F\n0,1\n1,2\n");
        assert_eq!(read_series(&two, &f).unwrap().time, [0.0, 1.0]);
        let one = file("one", "t,F\n0,1\n");
        assert!(matches!(read_series(&one, &f), Err(DutyError::TooFewSamples { samples: 1, .. })));
        let names = ["t".to_owned(), "F".to_owned()];
        assert_eq!(SeriesTable::of_columns(&names, &[&[0.0, 1.0], &[1.0, 2.0]], &f).unwrap().time, [0.0, 1.0]);
        assert!(matches!(SeriesTable::of_columns(&names, &[&[0.0], &[1.0]], &f), Err(DutyError::TooFewSamples { samples: 1, .. })));
        std::fs::remove_file(two).unwrap();
        std::fs::remove_file(one).unwrap();
    }

    #[test]
    fn a_series_of_the_most_samples_is_read_and_one_more_is_refused() {
        let f = vec!["F".to_owned()];
        let path = file("cap", "t,F\n0,1\n1,2\n2,1\n");
        assert_eq!(read_series_at_most(&path, &f, 3).unwrap().time.len(), 3);
        assert!(matches!(read_series_at_most(&path, &f, 2), Err(DutyError::TooManySamples { limit: 2, .. })));
        std::fs::remove_file(path).unwrap();
    }
}
