//! States in and forces out as CSV, one row at a time (docs/model.md's command-line contract).
//!
//! Input columns, in any order: `t`; the ship `surge sway heave roll pitch yaw`, each also with
//! `_d` and `_dd`; the platform `h h_d h_dd` and optionally `a b` with `_d _dd` (without `a` the
//! platform levels), and on the hexapod `tx ty c` with `_d _dd` (only with `a`); the gangway
//! `gamma alpha l5` with `_d _dd` (`gamma alpha l5` required); the person `l_pp l_pp_d l_pp_dd
//! m_pp`. A missing column counts as 0, or `h0` for `h`. With [`PlatformSource::Hold`] (the
//! hexapod's `--platform hold`) no platform column may be given.

use std::io::{BufRead, Read, Write};
use std::num::NonZeroUsize;
use std::ops::ControlFlow;
use std::path::Path;

use thiserror::Error;

use super::number_rows::NumberRows;
use super::round_robin;
use super::row_batch::{RowBatch, RowFields};
use super::spares::Spares;
use crate::csv_records::CsvRecords;
use crate::line_cap::LineCap;
use crate::machine::{Column, DeckColumns, Forces, GangwayColumns, LoadModel, Machine, PlatformColumns, PlatformKind, SolveError, StateColumns, TrajectoryColumns};

/// Output columns of the 3UPU/UP, in order.
pub const OUTPUT_COLUMNS: [&str; 18] = [
    "t", "T1", "T2", "F4", "F5", "F_pp", "F1", "F2", "F3", "l1", "l2", "l3", "load_fx", "load_fy", "load_fz", "load_mx", "load_my",
    "load_mz",
];

/// Output columns of the hexapod, in order.
pub const HEXAPOD_OUTPUT_COLUMNS: [&str; 24] = [
    "t", "T1", "T2", "F4", "F5", "F_pp", "F_leg1", "F_leg2", "F_leg3", "F_leg4", "F_leg5", "F_leg6", "l_leg1", "l_leg2", "l_leg3",
    "l_leg4", "l_leg5", "l_leg6", "load_fx", "load_fy", "load_fz", "load_mx", "load_my", "load_mz",
];

/// The output columns of `kind`, in order.
pub fn output_columns(kind: PlatformKind) -> &'static [&'static str] {
    match kind {
        PlatformKind::ThreeUpuUp => &OUTPUT_COLUMNS,
        PlatformKind::Hexapod => &HEXAPOD_OUTPUT_COLUMNS,
    }
}

const SHIP: [&str; 6] = ["surge", "sway", "heave", "roll", "pitch", "yaw"];
const WITH_RATES: [&str; 7] = ["h", "a", "b", "gamma", "alpha", "l5", "l_pp"];
const REQUIRED: [&str; 3] = ["gamma", "alpha", "l5"];
/// The hexapod's coordinates beyond the 3UPU/UP's h, a, b.
const HEXAPOD_ONLY: [&str; 3] = ["tx", "ty", "c"];

/// Every accepted input column of the 3UPU/UP.
pub fn input_columns() -> Vec<String> {
    let mut names = vec!["t".to_owned(), "m_pp".to_owned()];
    for base in SHIP.iter().chain(&WITH_RATES) {
        for suffix in ["", "_d", "_dd"] {
            names.push(format!("{base}{suffix}"));
        }
    }
    names
}

/// Every accepted input column of `kind`: the hexapod's add `tx ty c` with `_d _dd`.
pub fn input_columns_of(kind: PlatformKind) -> Vec<String> {
    let mut names = input_columns();
    if kind == PlatformKind::Hexapod {
        names.extend(with_rates(&HEXAPOD_ONLY));
    }
    names
}

/// `names` each with its rate and acceleration: `x x_d x_dd`.
fn with_rates(names: &[&str]) -> Vec<String> {
    names.iter().flat_map(|base| ["", "_d", "_dd"].map(|suffix| format!("{base}{suffix}"))).collect()
}

/// Where the platform's motion in `gangway solve` comes from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum PlatformSource {
    /// The platform columns: commanded with `a`, levelled without.
    #[default]
    Columns,
    /// `--platform hold`: the hexapod holds T still in the world; no platform column is given.
    Hold,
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
    /// The output stream refused a write; [`solve_file_with`] names the output it was.
    #[error("writing the output: {0}")]
    Written(std::io::Error),
    /// The reader of standard output closed it (`gangway solve --out - | head`): not a failure,
    /// the command line stops quietly.
    #[error("standard output was closed by its reader")]
    ClosedOutput,
    /// No solving thread asked for (`--threads 0`), or the solving threads could not be started.
    #[error("--threads {count}: {message}")]
    Threads { count: usize, message: String },
    /// `--platform hold` asked of the 3UPU/UP.
    #[error("--platform hold: holding the top platform still in the world is a motion of the 6ups hexapod: the {kind} platform (platform_kind) cannot move so")]
    HoldNotThisPlatform { kind: PlatformKind },
}

/// Where each input column is in a row, in the order of [`input_columns`].
struct Layout {
    /// The known columns present, as their slot in [`input_columns_of`] and their position in
    /// the row, in the order of the slots.
    present: Vec<(usize, usize)>,
    names: Vec<String>,
    commanded: bool,
    /// The platform held still in the world (`--platform hold`).
    held: bool,
    /// The hexapod: commanded states take six coordinates.
    hexapod: bool,
    width: usize,
}

/// Index of `name` in the hexapod's [`input_columns_of`], which holds every known column.
fn slot(name: &str) -> usize {
    input_columns_of(PlatformKind::Hexapod).iter().position(|n| n == name).expect("a known column")
}

impl Layout {
    fn new(file: &str, header: &[String], kind: PlatformKind, platform: PlatformSource) -> Result<Layout, TableError> {
        Layout::of_names(header, kind, platform).map_err(|message| TableError::Header { file: file.to_owned(), message })
    }

    /// The layout of columns named `header` (in their order), checked by the rules of the
    /// module's header: known, once each, the required ones present, the platform's columns
    /// consistent with `kind` and `platform`.
    fn of_names(header: &[String], kind: PlatformKind, platform: PlatformSource) -> Result<Layout, String> {
        let names = input_columns_of(PlatformKind::Hexapod);
        let mut positions = vec![None; names.len()];
        for (k, name) in header.iter().enumerate() {
            let Some(slot) = names.iter().position(|n| n == name) else {
                return Err(format!("unknown column `{name}` (column {})", k + 1));
            };
            if positions[slot].replace(k).is_some() {
                return Err(format!("duplicate column `{name}`"));
            }
        }
        let present = |name: &str| positions[slot(name)].is_some();
        for required in REQUIRED {
            if !present(required) {
                return Err(format!("missing required column `{required}`"));
            }
        }
        let hexapod_only = with_rates(&HEXAPOD_ONLY);
        if kind != PlatformKind::Hexapod {
            if let Some(column) = hexapod_only.iter().find(|c| present(c)) {
                return Err(format!("column `{column}` is a coordinate of the 6ups hexapod: the {kind} platform (platform_kind) cannot move so"));
            }
        }
        let held = platform == PlatformSource::Hold;
        if held {
            let platform_columns = with_rates(&["h", "a", "b"]).into_iter().chain(hexapod_only.iter().cloned());
            if let Some(column) = platform_columns.into_iter().find(|c| present(c)) {
                return Err(format!("column `{column}` with --platform hold: a platform held still in the world takes no platform column"));
            }
        }
        let commanded = present("a");
        if !commanded {
            let orphans = ["a_d", "a_dd", "b", "b_d", "b_dd"].iter().map(|c| c.to_string()).chain(hexapod_only.iter().cloned());
            if let Some(orphan) = orphans.into_iter().find(|c| present(c)) {
                return Err(format!("column `{orphan}` without `a`: give `a` to command the platform, or drop `{orphan}` to level it"));
            }
        }
        let columns_present = positions.iter().enumerate().filter_map(|(slot, position)| position.map(|k| (slot, k))).collect();
        Ok(Layout { present: columns_present, names, commanded, held, hexapod: kind == PlatformKind::Hexapod, width: header.len() })
    }

    /// Reads a row, which has the header's number of fields ([`read_batches`] refuses any
    /// other), into `values`: the j-th present column's value at `values[j * stride + row]`.
    fn read_row(&self, file: &str, record: &RowFields, values: &mut [f64], stride: usize, row: usize) -> Result<(), TableError> {
        let bad = |slot: usize, message: String| TableError::Value { file: file.to_owned(), line: record.line, row: record.row, column: self.names[slot].clone(), message };
        debug_assert_eq!(record.len(), self.width, "a row of the header's width");
        for (j, &(slot, k)) in self.present.iter().enumerate() {
            let text = record.get_text(k).unwrap_or(Ok("")).map_err(|_| bad(slot, "not UTF-8 text".to_owned()))?;
            let field = trimmed(text);
            let x: f64 = field.parse().map_err(|_| bad(slot, format!("malformed number `{field}`")))?;
            if !x.is_finite() {
                return Err(bad(slot, format!("non-finite value `{field}`")));
            }
            values[j * stride + row] = x;
        }
        Ok(())
    }

    /// The states of `rows` rows side by side, the j-th present column's values `column(j)`
    /// (`rows` of them); a missing column is 0 in every row, `h` is `h0` (m).
    fn columns<'a>(&self, rows: usize, h0: f64, column: impl Fn(usize) -> &'a [f64]) -> StateColumns<'a> {
        let mut slots = [Column::All(0.0); INPUT_COUNT];
        slots[H] = Column::All(h0);
        for (j, &(slot, _)) in self.present.iter().enumerate() {
            slots[slot] = Column::Each(column(j));
        }
        let triple = |first: usize| TrajectoryColumns { value: slots[first], rate: slots[first + 1], acceleration: slots[first + 2] };
        let mut deck = DeckColumns::still();
        for k in 0..6 {
            let ship = triple(SHIP_FIRST + 3 * k);
            (deck.pose[k], deck.rate[k], deck.acceleration[k]) = (ship.value, ship.rate, ship.acceleration);
        }
        let h = triple(H);
        let platform = match (self.held, self.commanded, self.hexapod) {
            (true, _, _) => PlatformColumns::Hold,
            (false, true, true) => PlatformColumns::CommandedPose {
                tx: triple(TX),
                ty: triple(TX + 3),
                h,
                a: triple(H + 3),
                b: triple(H + 6),
                c: triple(TX + 6),
            },
            (false, true, false) => PlatformColumns::Commanded { h, a: triple(H + 3), b: triple(H + 6) },
            (false, false, _) => PlatformColumns::Level { h },
        };
        let gangway = GangwayColumns {
            gamma: triple(H + 9),
            alpha: triple(H + 12),
            l5: triple(H + 15),
            l_pp: triple(H + 18),
            m_pp: slots[M_PP],
        };
        StateColumns { rows, t: slots[T], deck, platform, gangway }
    }
}

/// A field's text without the whitespace around it: `str::trim`'s result. A number's text
/// begins and ends with a visible ASCII character, which is not whitespace, so it is itself
/// without `str::trim`'s decoding of its first and last characters.
fn trimmed(text: &str) -> &str {
    match (text.as_bytes().first(), text.as_bytes().last()) {
        (Some(first), Some(last)) if first.is_ascii_graphic() && last.is_ascii_graphic() => text,
        _ => text.trim(),
    }
}

/// Positions in the hexapod's [`input_columns_of`]: `t`, `m_pp`, then the ship's six coordinates
/// and `h a b gamma alpha l5 l_pp`, then `tx ty c`, each with `_d` and `_dd`.
const T: usize = 0;
const M_PP: usize = 1;
const SHIP_FIRST: usize = 2;
const H: usize = SHIP_FIRST + 18;
const TX: usize = H + 21;
const INPUT_COUNT: usize = TX + 9;

/// The output row of `f` in the order of [`output_columns`]: `t T1 T2 F4 F5 F_pp`, each leg's
/// force, each leg's length, the load; the row's first `12 + 2·legs` values.
fn output_row(f: &Forces) -> ([f64; HEXAPOD_OUTPUT_COLUMNS.len()], usize) {
    let mut values = [0.0; HEXAPOD_OUTPUT_COLUMNS.len()];
    let legs = f.legs.len();
    values[..6].copy_from_slice(&[f.t, f.T1, f.T2, f.F4, f.F5, f.F_pp]);
    values[6..6 + legs].copy_from_slice(&f.legs);
    values[6 + legs..6 + 2 * legs].copy_from_slice(&f.leg_lengths);
    let load = [f.load.force.x, f.load.force.y, f.load.force.z, f.load.moment.x, f.load.moment.y, f.load.moment.z];
    values[6 + 2 * legs..12 + 2 * legs].copy_from_slice(&load);
    (values, 12 + 2 * legs)
}

/// Writes the output row of `f` ([`output_row`]).
fn write_forces(out: &mut impl Write, f: &Forces, rows: &mut NumberRows) -> std::io::Result<()> {
    let (values, width) = output_row(f);
    rows.write(out, &values[..width])
}

/// States given as columns that cannot be solved: what and where (`row` counts from 1, as the
/// rows of a file do).
#[derive(Debug, Error)]
pub enum ColumnsError {
    #[error("states: {0}")]
    Columns(String),
    #[error("states: row {row}: column `{column}`: {message}")]
    Value { row: u64, column: String, message: String },
    #[error("states: row {row}: {source}")]
    Unsolvable { row: u64, source: SolveError },
    /// `--platform hold` asked of the 3UPU/UP.
    #[error("platform hold: holding the top platform still in the world is a motion of the 6ups hexapod: the {kind} platform (platform_kind) cannot move so")]
    HoldNotThisPlatform { kind: PlatformKind },
}

/// Solves states given as columns, `names[k]` holding one value per row in `columns[k]`, by the
/// rules of a states file (the same columns, the same defaults, the same checks): the output
/// columns of the machine's platform kind ([`output_columns`]), each with one value per row.
/// The first row that cannot be solved stops it, with its row and reason.
pub fn solve_columns(
    machine: &Machine,
    load: LoadModel,
    platform: PlatformSource,
    names: &[String],
    columns: &[&[f64]],
) -> Result<Vec<Vec<f64>>, ColumnsError> {
    let kind = machine.kind();
    if platform == PlatformSource::Hold && kind != PlatformKind::Hexapod {
        return Err(ColumnsError::HoldNotThisPlatform { kind });
    }
    if names.len() != columns.len() {
        return Err(ColumnsError::Columns(format!("{} names for {} columns", names.len(), columns.len())));
    }
    let layout = Layout::of_names(names, kind, platform).map_err(ColumnsError::Columns)?;
    let rows = columns.first().map_or(0, |c| c.len());
    if let Some((name, column)) = names.iter().zip(columns).find(|(_, c)| c.len() != rows) {
        return Err(ColumnsError::Columns(format!("column `{name}` has {} values where `{}` has {rows}", column.len(), names[0])));
    }
    let mut outputs = vec![Vec::with_capacity(rows); output_columns(kind).len()];
    // The first row with a value that is not finite, and its column (the first in the layout's
    // order in that row): the rows before it are solved, and a row among them that cannot be
    // solved is the one reported.
    let unreadable = layout
        .present
        .iter()
        .filter_map(|&(slot, k)| columns[k].iter().position(|x| !x.is_finite()).map(|row| (row, slot, columns[k][row])))
        .min_by_key(|&(row, _, _)| row);
    let solvable = unreadable.map_or(rows, |(row, _, _)| row);
    let states = layout.columns(rows, machine.parameters().h0, |j| columns[layout.present[j].1]);
    let mut results = Vec::with_capacity(BATCH_ROWS);
    // The rows in batches solved together, in order: the first row that cannot be solved stops it.
    for first in (0..solvable).step_by(BATCH_ROWS) {
        let batch = states.states_in(first..solvable.min(first + BATCH_ROWS));
        machine.solve_batch_columns_into(&batch, load, &mut results).expect("every column has the table's rows");
        for (k, solved) in results.drain(..).enumerate() {
            let forces = solved.map_err(|source| ColumnsError::Unsolvable { row: (first + k) as u64 + 1, source })?;
            let (row_values, width) = output_row(&forces);
            for (output, value) in outputs.iter_mut().zip(&row_values[..width]) {
                output.push(*value);
            }
        }
    }
    if let Some((row, slot, x)) = unreadable {
        return Err(ColumnsError::Value { row: row as u64 + 1, column: layout.names[slot].clone(), message: format!("non-finite value `{x}`") });
    }
    Ok(outputs)
}


/// Rows per batch handed from the reading thread to a solving one.
const BATCH_ROWS: usize = 1024;
/// The text a batch is handed on with at most, beyond its last row's (bytes): with the line
/// cap, what keeps a batch of long lines in memory bounded.
const BATCH_TEXT_BYTES: usize = 1 << 20;
/// Bytes to reserve for a number's text, read or written.
const NUMBER_BYTES: usize = 24;

/// What the reading thread hands over: rows as read, and the error that stopped the reading
/// after them, if one did.
struct Batch {
    rows: RowBatch,
    failed: Option<TableError>,
}

/// What a solving thread hands back: the CSV text of a batch's rows up to the first that
/// failed, the last of those rows (0 for none), and the first failure of the batch, if any.
struct Solved {
    text: Vec<u8>,
    last_row: u64,
    failed: Option<TableError>,
}

/// A batch's rows parsed: the values (each present column's [`BATCH_ROWS`] in turn), each row's
/// line and row, and room for the results.
type ParsedRows = (Vec<f64>, Vec<(u64, u64)>, Vec<Result<Forces, SolveError>>);

/// The buffers a stream's batches reuse: the rows read, their numbers parsed (with each row's
/// line and row, and its result) and the text formatted.
struct StreamSpares {
    rows: Spares<RowBatch>,
    parsed: Spares<ParsedRows>,
    texts: Spares<Vec<u8>>,
}

/// A row with `fields` fields where the header has `width`.
fn wrong_width(file: &str, line: u64, row: u64, fields: usize, width: usize) -> TableError {
    let message = format!("{fields} fields where the header has {width}");
    TableError::Value { file: file.to_owned(), line, row, column: "*".to_owned(), message }
}

/// Reads every row of `records` into batches handed over by `hand` (which gives `false` when
/// nothing takes them any more), each of [`BATCH_ROWS`] rows or about [`BATCH_TEXT_BYTES`] of
/// text; an input error, or a row with more or fewer fields than the header's `width`, ends
/// the reading and goes with the batch of the rows before it. The rows are parsed where they
/// are solved ([`solve_batch`]); their buffers come from `spares` when there are some.
fn read_batches(records: &mut CsvRecords<impl BufRead>, file: &str, width: usize, spares: &Spares<RowBatch>, hand: &mut dyn FnMut(Batch) -> bool) {
    let mut rows = 0;
    let new_batch = || {
        let mut rows = spares.take(|| RowBatch::with_capacity(BATCH_ROWS, width, NUMBER_BYTES));
        rows.clear();
        Batch { rows, failed: None }
    };
    let mut batch = new_batch();
    loop {
        let failed = match records.read() {
            Ok(false) => break,
            Ok(true) if records.len() == width => {
                rows += 1;
                batch.rows.push(records, rows);
                None
            }
            Ok(true) => Some(wrong_width(file, records.line(), rows + 1, records.len(), width)),
            Err(e) => Some(unreadable(file, e)),
        };
        if failed.is_some() {
            batch.failed = failed;
            hand(batch);
            return;
        }
        let full = batch.rows.len() == BATCH_ROWS || batch.rows.text_len() >= BATCH_TEXT_BYTES;
        if full && !hand(std::mem::replace(&mut batch, new_batch())) {
            return; // the solving side stopped
        }
    }
    hand(batch);
}

/// The states file `file` could not be read: `error`.
fn unreadable(file: &str, error: std::io::Error) -> TableError {
    TableError::Unreadable { file: file.to_owned(), message: error.to_string() }
}

/// The rows of `batch` parsed into columns, solved together (`Machine::solve_batch_columns`:
/// on SIMD lanes, each row's result that of its own solve) and formatted, up to the first that
/// fails: the first row that cannot be parsed ends the parsing, and a row before it that cannot
/// be solved comes first. The batch's buffers go back to `spares`; the text's come from it.
fn solve_batch(machine: &Machine, load: LoadModel, layout: &Layout, file: &str, batch: Batch, spares: &StreamSpares) -> Solved {
    let h0 = machine.parameters().h0;
    let (mut values, mut places, mut results) = spares.parsed.take(|| (vec![0.0; layout.present.len() * BATCH_ROWS], Vec::with_capacity(BATCH_ROWS), Vec::with_capacity(BATCH_ROWS)));
    places.clear();
    let mut failed = batch.failed;
    for row in batch.rows.rows() {
        match layout.read_row(file, &row, &mut values, BATCH_ROWS, places.len()) {
            Ok(()) => places.push((row.line, row.row)),
            Err(error) => {
                failed = Some(error);
                break;
            }
        }
    }
    spares.rows.give(batch.rows);
    let columns = output_columns(machine.kind()).len();
    let mut text = spares.texts.take(|| Vec::with_capacity(BATCH_ROWS * NUMBER_BYTES * columns));
    text.clear();
    let mut solved = Solved { text, last_row: 0, failed: None };
    let mut rows = NumberRows::new(columns);
    let parsed = places.len();
    let states = layout.columns(parsed, h0, |j| &values[j * BATCH_ROWS..j * BATCH_ROWS + parsed]);
    machine.solve_batch_columns_into(&states, load, &mut results).expect("every column has the batch's rows");
    for (result, &(line, row)) in results.drain(..).zip(&places) {
        match result {
            Ok(forces) => {
                write_forces(&mut solved.text, &forces, &mut rows).expect("writing to memory");
                solved.last_row = row;
            }
            Err(source) => {
                solved.failed = Some(TableError::Unsolvable { file: file.to_owned(), line, row, source });
                break;
            }
        }
    }
    spares.parsed.give((values, places, results));
    // A row that cannot be solved comes before the batch's parse or reading failure.
    solved.failed = solved.failed.or(failed);
    solved
}

/// Solves every row of `input` into `output`, streaming, on every core; returns the number of
/// rows.
///
/// Reading runs on its own thread, a few batches ahead, and finds each row's fields; the
/// batches are parsed, solved and formatted on as many threads as the machine has cores
/// ([`solve_stream_with`] takes a number) and written in order by this one, so the rate grows
/// with the cores until the reading bounds it. The first failing row, whether it fails to parse
/// or to solve, stops the run. The output is the same, to the byte, whatever the number of
/// threads.
pub fn solve_stream(
    machine: &Machine,
    load: LoadModel,
    file: &str,
    input: impl Read + Send,
    output: &mut impl Write,
) -> Result<u64, TableError> {
    solve_stream_with(machine, load, PlatformSource::Columns, None, file, input, output)
}

/// The threads [`solve_stream_with`] solves on: `threads`, or one per core when `None`; none
/// (`Some(0)`) is refused.
fn solving_threads(threads: Option<usize>) -> Result<NonZeroUsize, TableError> {
    match threads {
        None => Ok(std::thread::available_parallelism().unwrap_or(NonZeroUsize::MIN)),
        Some(count) if count > super::threads::MAX_THREADS => {
            Err(TableError::Threads { count, message: format!("at most {} threads are taken (one per core is the fastest)", super::threads::MAX_THREADS) })
        }
        Some(count) => NonZeroUsize::new(count).ok_or(TableError::Threads { count, message: "give at least one thread".to_owned() }),
    }
}

/// [`solve_stream`] with the platform's motion from `platform` (the columns, or held still in
/// the world: the hexapod only, refused for the 3UPU/UP before anything is read) and the
/// batches solved on `threads` threads (one per core when `None`; 0 is refused before anything
/// is read).
pub fn solve_stream_with(
    machine: &Machine,
    load: LoadModel,
    platform: PlatformSource,
    threads: Option<usize>,
    file: &str,
    input: impl Read + Send,
    output: &mut impl Write,
) -> Result<u64, TableError> {
    let kind = machine.kind();
    if platform == PlatformSource::Hold && kind != PlatformKind::Hexapod {
        return Err(TableError::HoldNotThisPlatform { kind });
    }
    let threads = solving_threads(threads)?;
    let mut records = CsvRecords::new(std::io::BufReader::with_capacity(1 << 16, LineCap::new(input)));
    let header = records.read_header().map_err(|e| unreadable(file, e))?;
    let layout = Layout::new(file, &header, kind, platform)?;
    let io = TableError::Written;
    let columns = output_columns(kind);
    output.write_all(columns.join(",").as_bytes()).map_err(io)?;
    output.write_all(b"\n").map_err(io)?;
    let mut written = 0;
    let width = layout.width;
    let spares = StreamSpares { rows: Spares::new(), parsed: Spares::new(), texts: Spares::new() };
    let stopped = round_robin::in_order(
        threads,
        |hand| read_batches(&mut records, file, width, &spares.rows, hand),
        |batch| solve_batch(machine, load, &layout, file, batch, &spares),
        |solved| {
            // The rows in order, up to the first that failed.
            if let Err(e) = output.write_all(&solved.text) {
                return ControlFlow::Break(io(e));
            }
            written = written.max(solved.last_row);
            spares.texts.give(solved.text);
            solved.failed.map_or(ControlFlow::Continue(()), ControlFlow::Break)
        },
    );
    match stopped {
        Ok(None) => Ok(written),
        Ok(Some(error)) => Err(error),
        Err(e) => Err(TableError::Threads { count: threads.get(), message: format!("starting the threads that solve the rows: {e}") }),
    }
}

/// Refuses an `--out` that `solve` must not replace: the input itself (by any spelling, link
/// or hard link), a symbolic link, or anything but a regular file (a FIFO, a device, a
/// directory). Returns the permissions of an existing output, which the new one keeps.
fn check_output_file(states: &Path, out: &Path, out_name: &str) -> Result<Option<std::fs::Permissions>, TableError> {
    let refused = |message: &str| TableError::Output { file: out_name.to_owned(), message: format!("{message}: not replaced") };
    #[cfg(unix)]
    let same_file = |a: &std::fs::Metadata, b: &std::fs::Metadata| {
        use std::os::unix::fs::MetadataExt;
        (a.dev(), a.ino()) == (b.dev(), b.ino())
    };
    #[cfg(not(unix))]
    let same_file = |_: &std::fs::Metadata, _: &std::fs::Metadata| false;
    let metadata = match std::fs::symlink_metadata(out) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(TableError::Output { file: out_name.to_owned(), message: format!("inspecting the output: {e}") }),
        Ok(m) => m,
    };
    let target = std::fs::metadata(out).ok();
    let input = std::fs::metadata(states).ok();
    if let (Some(target), Some(input)) = (&target, &input) {
        if same_file(target, input) || std::fs::canonicalize(out).ok() == std::fs::canonicalize(states).ok() {
            return Err(refused("is the input `--states` itself"));
        }
    }
    if metadata.file_type().is_symlink() {
        return Err(refused("is a symbolic link (give the file it points to)"));
    }
    if !metadata.is_file() {
        let what = if metadata.is_dir() { "a directory" } else { "not a regular file (a FIFO, device or socket; `--out -` writes to standard output)" };
        return Err(refused(&format!("is {what}")));
    }
    Ok(Some(metadata.permissions()))
}

/// Solves the CSV file `states` into `out`: written to a temporary file `.OUT.partial-PID`
/// beside `out` and renamed only when every row is solved, so an error or an interrupt leaves
/// no output file behind. `out` is refused when it is the input, a symbolic link or not a
/// regular file; an existing output's permissions are kept. `-` writes to standard output
/// (rows as they are solved: an error stops it part way).
pub fn solve_file(machine: &Machine, load: LoadModel, states: &Path, out: &Path) -> Result<u64, TableError> {
    solve_file_with(machine, load, PlatformSource::Columns, None, states, out)
}

/// [`solve_file`] with the platform's motion from `platform` and the batches solved on `threads`
/// threads (one per core when `None`), as [`solve_stream_with`] takes them.
pub fn solve_file_with(
    machine: &Machine,
    load: LoadModel,
    platform: PlatformSource,
    threads: Option<usize>,
    states: &Path,
    out: &Path,
) -> Result<u64, TableError> {
    let kind = machine.kind();
    if platform == PlatformSource::Hold && kind != PlatformKind::Hexapod {
        return Err(TableError::HoldNotThisPlatform { kind });
    }
    // Refused before any file is opened or made.
    solving_threads(threads)?;
    let file = states.display().to_string();
    let out_name = out.display().to_string();
    let input = std::fs::File::open(states).map_err(|e| TableError::Unreadable { file: file.clone(), message: format!("opening the states: {e}") })?;
    let reader = std::io::BufReader::with_capacity(1 << 16, input);
    let failed = |operation: &str| {
        let out_name = out_name.clone();
        let operation = operation.to_owned();
        move |e: std::io::Error| TableError::Output { file: out_name, message: format!("{operation}: {e}") }
    };
    if out == Path::new("-") {
        // A write error is standard output's, not the input's; a reader that closed it
        // (`| head`) has all it wanted.
        let standard_output = |e: std::io::Error| match e.kind() {
            std::io::ErrorKind::BrokenPipe => TableError::ClosedOutput,
            _ => TableError::Output { file: "standard output".to_owned(), message: format!("writing: {e}") },
        };
        let mut writer = std::io::BufWriter::with_capacity(1 << 16, std::io::stdout().lock());
        let rows = solve_stream_with(machine, load, platform, threads, &file, reader, &mut writer).map_err(|e| match e {
            TableError::Written(e) => standard_output(e),
            other => other,
        })?;
        writer.flush().map_err(standard_output)?;
        return Ok(rows);
    }
    let permissions = check_output_file(states, out, &out_name)?;
    let (directory, name) = super::staging::place_of(out, "out.csv");
    super::staging::remove_stale_partials(&directory, &name);
    let partial = directory.join(format!(".{name}.partial-{}", std::process::id()));
    super::staging::register(&partial);
    let result = std::fs::File::create(&partial).map_err(failed("creating the output")).and_then(|created| {
        if let Some(permissions) = permissions {
            created.set_permissions(permissions).map_err(failed("keeping the output's permissions"))?;
        }
        let mut writer = std::io::BufWriter::with_capacity(1 << 16, created);
        let rows = solve_stream_with(machine, load, platform, threads, &file, reader, &mut writer).map_err(|e| match e {
            TableError::Written(e) => failed("writing the output")(e),
            other => other,
        })?;
        let file = writer.into_inner().map_err(|e| failed("writing the output")(e.into_error()))?;
        file.sync_data().map_err(failed("writing the output"))?;
        let mut registry = super::staging::partials();
        std::fs::rename(&partial, out).map_err(failed("moving the output into place"))?;
        super::staging::landed(&mut registry, &partial);
        Ok(rows)
    });
    if result.is_err() {
        let mut registry = super::staging::partials();
        let _ = std::fs::remove_file(&partial);
        super::staging::unregister(&mut registry, &partial);
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_fields_text_is_trimmed_as_str_trim_trims_it() {
        // Every ASCII whitespace that `str::trim` removes (vertical tab and form feed too), and
        // non-ASCII text through the same `str::trim` (a no-break space is whitespace there).
        for text in ["1.5", " 1.5 ", "\t\x0b\x0c\r\n1e3\x0b", "   ", "", "\u{a0}2\u{a0}", "é", " -0 ", "1\u{a0}", "\u{2003}1", "1 x", "~"] {
            assert_eq!(trimmed(text), text.trim(), "{text:?}");
        }
    }

    /// The batches `read_batches` hands on for `text` (a header, then rows of three fields):
    /// each one's row count and failure.
    fn batches_of(text: &[u8]) -> Vec<(usize, Option<String>)> {
        let mut records = CsvRecords::new(std::io::BufReader::new(text));
        assert!(records.read().unwrap(), "a header");
        let mut handed = Vec::new();
        read_batches(&mut records, "in.csv", 3, &Spares::new(), &mut |batch| {
            handed.push((batch.rows.len(), batch.failed.map(|e| e.to_string())));
            true
        });
        handed
    }

    #[test]
    fn a_batch_is_handed_on_at_its_row_count_or_its_text_budget_whichever_comes_first() {
        let short = "0.1,0.2,2.2\n".repeat(2 * BATCH_ROWS + 5);
        assert_eq!(batches_of(format!("gamma,alpha,l5\n{short}").as_bytes()), [(BATCH_ROWS, None), (BATCH_ROWS, None), (5, None)]);
        // Rows of 300 kB (a number padded with spaces): four pass the budget of 1 MiB.
        let long = format!("0.1{},0.2,2.2\n", " ".repeat(300_000)).repeat(10);
        assert_eq!(batches_of(format!("gamma,alpha,l5\n{long}").as_bytes()), [(4, None), (4, None), (2, None)]);
    }

    #[test]
    fn a_row_of_another_width_ends_the_reading_after_the_rows_before_it() {
        let text = "gamma,alpha,l5\n0,0,2.2\n\n0,0,2.2\n0,0,2.2,7\n0,0,2.2\n";
        assert_eq!(batches_of(text.as_bytes()), [(2, Some("in.csv: line 5 (row 3): column `*`: 4 fields where the header has 3".to_owned()))]);
    }

    #[test]
    fn column_slots_follow_the_order_of_input_columns() {
        let names = input_columns_of(PlatformKind::Hexapod);
        assert_eq!(names[..TX], input_columns()[..]);
        assert_eq!((names[TX].as_str(), names[TX + 3].as_str(), names[TX + 6].as_str(), names[TX + 8].as_str()), ("tx", "ty", "c", "c_dd"));
        assert_eq!(names.len(), INPUT_COUNT);
        assert_eq!((names[T].as_str(), names[M_PP].as_str()), ("t", "m_pp"));
        assert_eq!((names[SHIP_FIRST].as_str(), names[SHIP_FIRST + 17].as_str()), ("surge", "yaw_dd"));
        assert_eq!((names[H].as_str(), names[H + 3].as_str(), names[H + 6].as_str()), ("h", "a", "b"));
        assert_eq!((names[H + 9].as_str(), names[H + 12].as_str(), names[H + 15].as_str()), ("gamma", "alpha", "l5"));
        assert_eq!((names[H + 18].as_str(), names[H + 20].as_str()), ("l_pp", "l_pp_dd"));
    }
}
