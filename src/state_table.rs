//! States in and forces out as CSV, one row at a time (MODEL.md's command-line contract).
//!
//! Input columns, in any order: `t`; the ship `surge sway heave roll pitch yaw`, each also with
//! `_d` and `_dd`; the platform `h h_d h_dd` and optionally `a b` with `_d _dd` (without `a` the
//! platform levels); the gangway `gamma alpha l5` with `_d _dd` (`gamma alpha l5` required); the
//! person `l_pp l_pp_d l_pp_dd m_pp`. A missing column counts as 0, or `h0` for `h`.

use std::collections::BTreeMap;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};

use thiserror::Error;

use crate::deck::DeckMotion;
use crate::gangway::GangwayState;
use crate::solver::{Forces, Gangway, LoadModel, PlatformCommand, SolveError, State};

/// Output columns, in order.
pub const OUTPUT_COLUMNS: [&str; 18] = [
    "t", "T1", "T2", "F4", "F5", "F_pp", "F1", "F2", "F3", "l1", "l2", "l3", "load_fx", "load_fy", "load_fz", "load_mx", "load_my",
    "load_mz",
];

const SHIP: [&str; 6] = ["surge", "sway", "heave", "roll", "pitch", "yaw"];
const WITH_RATES: [&str; 7] = ["h", "a", "b", "gamma", "alpha", "l5", "l_pp"];
const REQUIRED: [&str; 3] = ["gamma", "alpha", "l5"];

/// Every accepted input column.
pub fn input_columns() -> Vec<String> {
    let mut names = vec!["t".to_owned(), "m_pp".to_owned()];
    for base in SHIP.iter().chain(&WITH_RATES) {
        for suffix in ["", "_d", "_dd"] {
            names.push(format!("{base}{suffix}"));
        }
    }
    names
}

/// A table that cannot be solved, with the place in the file.
#[derive(Debug, Error)]
pub enum TableError {
    #[error("{file}: {message}")]
    Unreadable { file: String, message: String },
    #[error("{file}: header: {message}")]
    Header { file: String, message: String },
    #[error("{file}: line {line} (row {row}): column `{column}`: {message}")]
    Value { file: String, line: u64, row: u64, column: String, message: String },
    #[error("{file}: line {line} (row {row}): {source}")]
    Unsolvable { file: String, line: u64, row: u64, source: SolveError },
    #[error("{file}: {message}")]
    Output { file: String, message: String },
}

/// Where each input column is in a row.
struct Layout {
    index: BTreeMap<String, usize>,
    header: Vec<String>,
}

impl Layout {
    fn new(file: &str, header: &csv::StringRecord) -> Result<Layout, TableError> {
        let known = input_columns();
        let mut index = BTreeMap::new();
        let error = |message: String| TableError::Header { file: file.to_owned(), message };
        for (k, name) in header.iter().enumerate() {
            let name = name.trim();
            if !known.iter().any(|n| n == name) {
                return Err(error(format!("unknown column `{name}` (column {})", k + 1)));
            }
            if index.insert(name.to_owned(), k).is_some() {
                return Err(error(format!("duplicate column `{name}`")));
            }
        }
        for required in REQUIRED {
            if !index.contains_key(required) {
                return Err(error(format!("missing required column `{required}`")));
            }
        }
        if !index.contains_key("a") {
            if let Some(orphan) = ["a_d", "a_dd", "b", "b_d", "b_dd"].iter().find(|c| index.contains_key(**c)) {
                return Err(error(format!("column `{orphan}` without `a`: give `a` to command the platform, or drop `{orphan}` to level it")));
            }
        }
        Ok(Layout { index, header: header.iter().map(|s| s.trim().to_owned()).collect() })
    }

    fn state(&self, file: &str, record: &csv::StringRecord, h0: f64, row: u64) -> Result<State, TableError> {
        let line = record.position().map_or(0, |p| p.line());
        let value = |name: &str, default: f64| -> Result<f64, TableError> {
            let Some(&k) = self.index.get(name) else { return Ok(default) };
            let field = record.get(k).unwrap_or("").trim();
            let bad = |message: String| TableError::Value { file: file.to_owned(), line, row, column: name.to_owned(), message };
            let x: f64 = field.parse().map_err(|_| bad(format!("malformed number `{field}`")))?;
            if x.is_finite() {
                Ok(x)
            } else {
                Err(bad(format!("non-finite value `{field}`")))
            }
        };
        let triple = |name: &str, default: f64| -> Result<[f64; 3], TableError> {
            Ok([value(name, default)?, value(&format!("{name}_d"), 0.0)?, value(&format!("{name}_dd"), 0.0)?])
        };
        let mut deck = DeckMotion::still();
        for (k, name) in SHIP.iter().enumerate() {
            [deck.pose[k], deck.rate[k], deck.acceleration[k]] = triple(name, 0.0)?;
        }
        let h = triple("h", h0)?;
        let platform = if self.index.contains_key("a") {
            PlatformCommand::Commanded { h, a: triple("a", 0.0)?, b: triple("b", 0.0)? }
        } else {
            PlatformCommand::Level { h }
        };
        let gangway = GangwayState {
            gamma: triple("gamma", 0.0)?,
            alpha: triple("alpha", 0.0)?,
            l5: triple("l5", 0.0)?,
            l_pp: triple("l_pp", 0.0)?,
            m_pp: value("m_pp", 0.0)?,
        };
        if record.len() != self.header.len() {
            return Err(TableError::Value {
                file: file.to_owned(),
                line,
                row,
                column: self.header.last().cloned().unwrap_or_default(),
                message: format!("{} fields where the header has {}", record.len(), self.header.len()),
            });
        }
        Ok(State { t: value("t", 0.0)?, deck, platform, gangway })
    }
}

fn write_forces(out: &mut impl Write, f: &Forces, buffer: &mut ryu::Buffer) -> std::io::Result<()> {
    let values = [
        f.t, f.T1, f.T2, f.F4, f.F5, f.F_pp, f.legs[0], f.legs[1], f.legs[2], f.leg_lengths[0], f.leg_lengths[1], f.leg_lengths[2],
        f.load.force.x, f.load.force.y, f.load.force.z, f.load.moment.x, f.load.moment.y, f.load.moment.z,
    ];
    for (k, v) in values.iter().enumerate() {
        if k > 0 {
            out.write_all(b",")?;
        }
        // `+ 0.0` writes −0 as 0.
        out.write_all(buffer.format(*v + 0.0).as_bytes())?;
    }
    out.write_all(b"\n")
}

/// Solves every row of `input` into `output`, streaming; returns the number of rows.
pub fn solve_stream(
    machine: &Gangway,
    load: LoadModel,
    file: &str,
    input: impl Read,
    output: &mut impl Write,
) -> Result<u64, TableError> {
    let mut reader = csv::ReaderBuilder::new().has_headers(true).flexible(true).from_reader(input);
    let header = reader.headers().map_err(|e| TableError::Unreadable { file: file.to_owned(), message: e.to_string() })?.clone();
    let layout = Layout::new(file, &header)?;
    let io = |e: std::io::Error| TableError::Output { file: file.to_owned(), message: e.to_string() };
    output.write_all(OUTPUT_COLUMNS.join(",").as_bytes()).map_err(io)?;
    output.write_all(b"\n").map_err(io)?;
    let mut record = csv::StringRecord::new();
    let mut buffer = ryu::Buffer::new();
    let mut rows = 0;
    let h0 = machine.parameters().h0;
    loop {
        match reader.read_record(&mut record) {
            Ok(false) => break,
            Ok(true) => {}
            Err(e) => return Err(TableError::Unreadable { file: file.to_owned(), message: e.to_string() }),
        }
        rows += 1;
        let state = layout.state(file, &record, h0, rows)?;
        let line = record.position().map_or(0, |p| p.line());
        let forces =
            machine.solve(&state, load).map_err(|source| TableError::Unsolvable { file: file.to_owned(), line, row: rows, source })?;
        write_forces(output, &forces, &mut buffer).map_err(io)?;
    }
    Ok(rows)
}

/// Solves the CSV file `states` into `out`: written to a temporary file beside `out` and
/// renamed only when every row is solved, so an error leaves no output file behind.
pub fn solve_file(machine: &Gangway, load: LoadModel, states: &Path, out: &Path) -> Result<u64, TableError> {
    let file = states.display().to_string();
    let input = std::fs::File::open(states).map_err(|e| TableError::Unreadable { file: file.clone(), message: e.to_string() })?;
    let directory = out.parent().filter(|p| !p.as_os_str().is_empty()).map_or_else(|| PathBuf::from("."), Path::to_path_buf);
    let name = out.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| "out.csv".to_owned());
    let partial = directory.join(format!(".{name}.partial-{}", std::process::id()));
    let out_name = out.display().to_string();
    let created = std::fs::File::create(&partial).map_err(|e| TableError::Output { file: out_name.clone(), message: e.to_string() })?;
    let mut writer = std::io::BufWriter::with_capacity(1 << 16, created);
    let result = solve_stream(machine, load, &file, std::io::BufReader::with_capacity(1 << 16, input), &mut writer).and_then(|rows| {
        let file = writer.into_inner().map_err(|e| TableError::Output { file: out_name.clone(), message: e.error().to_string() })?;
        file.sync_all().map_err(|e| TableError::Output { file: out_name.clone(), message: e.to_string() })?;
        std::fs::rename(&partial, out).map_err(|e| TableError::Output { file: out_name.clone(), message: e.to_string() })?;
        Ok(rows)
    });
    if result.is_err() {
        let _ = std::fs::remove_file(&partial);
    }
    result
}
