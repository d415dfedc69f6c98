//! Vessel files (docs/vessels.md): a TOML description and its RAO table in a CSV file beside it,
//! checked with errors that name the file, the line (or row) and the key (or column).

use std::path::{Path, PathBuf};

use rustfft::num_complex::Complex64;
use serde::Deserialize;
use thiserror::Error;
use toml::Spanned;

use super::rao_table::{HeadingSymmetry, RaoTable, DEGREES_OF_FREEDOM};
use crate::csv_records::CsvRecords;
use crate::machine::read_text_file;

/// The first line of every vessel file this tool writes: a later write replaces the file (and
/// the table it names) only when it starts so.
pub const WRITTEN_MARKER: &str = "# Written by gangway (a vessel import): a later import into this name replaces this file and its table.";

/// Refuses to write the vessel file `path` (and its table beside it, `.csv`) over anything this
/// tool did not write or over one of `inputs`: an existing vessel file must start with
/// [`WRITTEN_MARKER`], an existing table must be the one it names, and neither may be an input
/// (by any path, link or hard link to it).
pub fn check_vessel_output(path: &Path, inputs: &[PathBuf]) -> Result<(), VesselError> {
    let refused = |target: &Path, reason: &str| VesselError { file: target.display().to_string(), line: 0, message: format!("{reason}: not replaced") };
    let table = path.with_extension("csv");
    let identity = |p: &Path| {
        use std::os::unix::fs::MetadataExt;
        std::fs::metadata(p).ok().map(|m| (m.dev(), m.ino()))
    };
    for target in [path, table.as_path()] {
        if let Some(id) = identity(target) {
            if inputs.iter().any(|input| identity(input) == Some(id)) {
                return Err(refused(target, "is an input of this command"));
            }
        }
        match std::fs::symlink_metadata(target) {
            Ok(m) if m.file_type().is_symlink() => return Err(refused(target, "is a symbolic link")),
            Ok(m) if !m.is_file() => return Err(refused(target, "exists and is not a regular file")),
            _ => {}
        }
    }
    let ours = match std::fs::symlink_metadata(path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => None,
        _ => match read_text_file(path, MAX_VESSEL_BYTES) {
            Err(_) => return Err(refused(path, "exists and cannot be read to tell whether this tool wrote it")),
            Ok(text) if text.lines().next() == Some(WRITTEN_MARKER) => Some(text),
            Ok(_) => return Err(refused(path, "exists and was not written by an import of this version (its first line is not the import's)")),
        },
    };
    if table.exists() {
        let named = ours.as_deref().and_then(|text| toml::from_str::<toml::Table>(text).ok()).and_then(|t| t.get("rao_table").and_then(|n| n.as_str()).map(str::to_owned));
        let own = named.is_some_and(|name| path.parent().unwrap_or(Path::new(".")).join(name) == table);
        if !own {
            return Err(refused(&table, "exists and is not the table of a vessel file this tool wrote"));
        }
    }
    Ok(())
}

/// The conventions every vessel file is written in (docs/vessels.md).
pub const CONVENTIONS: &str = "gangway-1";

/// The largest vessel description or RAO table read (bytes): a fine table of 200 frequencies and
/// 73 headings is about 4 MB.
pub const MAX_VESSEL_BYTES: u64 = 64 << 20;

/// A vessel file or RAO table that cannot be used: the file, its line (0 when the file cannot be
/// read at all) and what is wrong.
#[derive(Debug, Error, PartialEq)]
#[error("{file}:{line}: {message}")]
pub struct VesselError {
    pub file: String,
    pub line: usize,
    pub message: String,
}

/// Where the sea floor is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum WaterDepth {
    Infinite,
    /// Depth (m).
    Finite(f64),
}

/// A vessel: its RAOs at the reference point O and what they were computed from.
#[derive(Clone, Debug, PartialEq)]
pub struct Vessel {
    /// How errors and summaries name the vessel.
    pub name: String,
    pub description: String,
    /// Where the RAOs come from.
    pub source: String,
    /// O in the hull's own coordinates (m), for the record.
    pub reference_point: [f64; 3],
    pub water_depth: WaterDepth,
    pub symmetry: HeadingSymmetry,
    pub table: RaoTable,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct VesselSpec {
    name: Spanned<String>,
    #[serde(default)]
    description: String,
    source: String,
    conventions: Spanned<String>,
    reference_point: Spanned<[f64; 3]>,
    water_depth: Spanned<toml::Value>,
    heading_symmetry: Spanned<String>,
    rao_table: Spanned<String>,
}

/// The RAO table's columns after `omega` and `heading_deg`: real and imaginary part per degree of
/// freedom.
pub fn rao_columns() -> Vec<String> {
    DEGREES_OF_FREEDOM.iter().flat_map(|dof| [format!("{dof}_re"), format!("{dof}_im")]).collect()
}

impl Vessel {
    /// Reads the vessel file at `path` and the RAO table it names (relative to it).
    pub fn load(path: &Path) -> Result<Vessel, VesselError> {
        let file = path.display().to_string();
        let text = read_text_file(path, MAX_VESSEL_BYTES).map_err(|message| VesselError { file: file.clone(), line: 0, message })?;
        let at = |span: std::ops::Range<usize>, message: String| VesselError {
            file: file.clone(),
            line: text[..span.start.min(text.len())].matches('\n').count() + 1,
            message,
        };
        let spec: VesselSpec = toml::from_str(&text).map_err(|e| at(e.span().unwrap_or(0..0), e.message().to_owned()))?;
        if spec.name.get_ref().trim().is_empty() {
            return Err(at(spec.name.span(), "`name` must not be empty".to_owned()));
        }
        if spec.conventions.get_ref() != CONVENTIONS {
            let message = format!(
                "`conventions` = \"{}\": this version reads vessel files in \"{CONVENTIONS}\" (docs/vessels.md); convert with `gangway vessel import-wamit` or the Capytaine script",
                spec.conventions.get_ref()
            );
            return Err(at(spec.conventions.span(), message));
        }
        if spec.reference_point.get_ref().iter().any(|x| !x.is_finite()) {
            return Err(at(spec.reference_point.span(), "`reference_point` must be three finite numbers (m)".to_owned()));
        }
        let water_depth = match spec.water_depth.get_ref() {
            toml::Value::String(s) if s == "infinite" => WaterDepth::Infinite,
            toml::Value::Float(d) if d.is_finite() && *d > 0.0 => WaterDepth::Finite(*d),
            toml::Value::Integer(d) if *d > 0 => WaterDepth::Finite(*d as f64),
            other => return Err(at(spec.water_depth.span(), format!("`water_depth` must be \"infinite\" or a positive depth in m, found {other}"))),
        };
        let symmetry = match spec.heading_symmetry.get_ref().as_str() {
            "none" => HeadingSymmetry::None,
            "port-starboard" => HeadingSymmetry::PortStarboard,
            other => return Err(at(spec.heading_symmetry.span(), format!("`heading_symmetry` = \"{other}\": use \"none\" or \"port-starboard\""))),
        };
        let table_path: PathBuf = path.parent().unwrap_or(Path::new(".")).join(spec.rao_table.get_ref());
        let table_text = read_text_file(&table_path, MAX_VESSEL_BYTES).map_err(|message| at(spec.rao_table.span(), format!("`rao_table`: {message}")))?;
        let table = read_rao_table(&table_path.display().to_string(), &table_text, symmetry)?;
        Ok(Vessel {
            name: spec.name.into_inner(),
            description: spec.description,
            source: spec.source,
            reference_point: spec.reference_point.into_inner(),
            water_depth,
            symmetry,
            table,
        })
    }
}

/// The RAO table the vessel file at `path` names (`rao_table`, relative to the file), if the
/// file can be read and names one.
pub fn rao_table_file(path: &Path) -> Option<PathBuf> {
    let text = read_text_file(path, MAX_VESSEL_BYTES).ok()?;
    let table: toml::Table = toml::from_str(&text).ok()?;
    let name = table.get("rao_table")?.as_str()?;
    Some(path.parent().unwrap_or(Path::new(".")).join(name))
}

impl Vessel {
    /// Writes the vessel as `path` (TOML) and its RAO table beside it (the same name with
    /// `.csv`), each through a temporary file renamed into place, so that neither is ever left
    /// half written. A symmetric table is written from 0° to 180°.
    pub fn write(&self, path: &Path) -> Result<(), VesselError> {
        let mut csv = format!("omega,heading_deg,{}\n", rao_columns().join(","));
        let frequencies = self.table.frequencies();
        for (i, heading) in self.table.headings().iter().enumerate() {
            if self.symmetry == HeadingSymmetry::PortStarboard && *heading > std::f64::consts::PI + 1e-12 {
                continue;
            }
            for (j, omega) in frequencies.iter().enumerate() {
                csv.push_str(&format!("{omega:?},{:?}", heading.to_degrees()));
                for h in self.table.node(i, j) {
                    csv.push_str(&format!(",{:?},{:?}", h.re, h.im));
                }
                csv.push('\n');
            }
        }
        self.write_with_table(path, &csv)
    }

    /// Writes the vessel as `path` with `table`, the text its RAO table was read from, as its
    /// table beside it: the table's numbers as they were given (headings in degrees as written,
    /// not turned into radians and back). Each file through a temporary file renamed into place;
    /// an existing file is replaced only when this tool wrote it ([`check_vessel_output`]).
    pub fn write_with_table(&self, path: &Path, table: &str) -> Result<(), VesselError> {
        let failed = |path: &Path, e: std::io::Error| VesselError { file: path.display().to_string(), line: 0, message: e.to_string() };
        let table_path = path.with_extension("csv");
        let table_name = table_path.file_name().and_then(|n| n.to_str()).ok_or_else(|| VesselError {
            file: path.display().to_string(),
            line: 0,
            message: "the vessel file needs a name in UTF-8".to_owned(),
        })?;
        let depth = match self.water_depth {
            WaterDepth::Infinite => "\"infinite\"".to_owned(),
            WaterDepth::Finite(d) => format!("{d:?}"),
        };
        let symmetry = if self.symmetry == HeadingSymmetry::PortStarboard { "port-starboard" } else { "none" };
        let quoted = |text: &str| toml::Value::String(text.to_owned()).to_string();
        let [x, y, z] = self.reference_point;
        check_vessel_output(path, &[])?;
        let description = format!(
            "{WRITTEN_MARKER}\nname = {}\ndescription = {}\nsource = {}\nconventions = \"{CONVENTIONS}\"\nreference_point = [{x:?}, {y:?}, {z:?}]\nwater_depth = {depth}\nheading_symmetry = \"{symmetry}\"\nrao_table = {}\n",
            quoted(&self.name),
            quoted(&self.description),
            quoted(&self.source),
            quoted(table_name)
        );
        if table_path == path {
            return Err(VesselError { file: path.display().to_string(), line: 0, message: "the vessel file is the TOML file: its RAO table goes beside it with the extension .csv".to_owned() });
        }
        // Both written in full before either is moved into place; the table first, so that a
        // vessel file never names a table that is not there.
        let files = [(&table_path, table), (&path.to_path_buf(), description.as_str())];
        // Hidden temporaries of this process beside each file, removed on an interrupt.
        let temporaries: Vec<PathBuf> = files
            .iter()
            .map(|(target, _)| {
                let name = target.file_name().map_or_else(|| "vessel".into(), |n| n.to_string_lossy().into_owned());
                target.with_file_name(format!(".{name}.partial-{}", std::process::id()))
            })
            .collect();
        temporaries.iter().for_each(|t| crate::io::register_partial(t));
        let remove = || {
            temporaries.iter().for_each(|t| {
                let _ = std::fs::remove_file(t);
                crate::io::unregister_partial(t);
            })
        };
        for ((_, text), temporary) in files.iter().zip(&temporaries) {
            if let Err(e) = std::fs::write(temporary, text) {
                remove();
                return Err(failed(temporary, e));
            }
        }
        for ((target, _), temporary) in files.iter().zip(&temporaries) {
            if let Err(e) = std::fs::rename(temporary, target) {
                remove();
                return Err(failed(target, e));
            }
        }
        temporaries.iter().for_each(|t| crate::io::unregister_partial(t));
        Ok(())
    }
}

/// Parses an RAO table (docs/vessels.md): a header `omega,heading_deg,<dof>_re,<dof>_im,…`, then
/// blocks of rows per heading (headings increasing), each with the same increasing frequencies.
pub fn read_rao_table(file: &str, text: &str, symmetry: HeadingSymmetry) -> Result<RaoTable, VesselError> {
    let error = |line: usize, message: String| VesselError { file: file.to_owned(), line, message };
    let mut records = CsvRecords::new(text.as_bytes());
    let header = records.read_header().map_err(|e| error(1, e.to_string()))?;
    // A field's text without the whitespace around it (every text here is UTF-8 already).
    let field = |bytes: &[u8]| String::from_utf8_lossy(bytes).trim().to_owned();
    let mut expected = vec!["omega".to_owned(), "heading_deg".to_owned()];
    expected.extend(rao_columns());
    let mut index = Vec::with_capacity(expected.len());
    for name in &expected {
        match header.iter().filter(|h| *h == name).count() {
            0 => return Err(error(1, format!("column `{name}` is missing (the columns are {})", expected.join(","))))?,
            1 => index.push(header.iter().position(|h| h == name).unwrap()),
            _ => return Err(error(1, format!("column `{name}` appears twice"))),
        }
    }
    if let Some(unknown) = header.iter().find(|h| !expected.contains(h)) {
        return Err(error(1, format!("unknown column `{unknown}`")));
    }
    let (mut frequencies, mut headings, mut values) = (Vec::<f64>::new(), Vec::<f64>::new(), Vec::new());
    // The current heading's frequencies so far.
    let mut block: Vec<f64> = Vec::new();
    let finish_block = |block: &mut Vec<f64>, frequencies: &mut Vec<f64>, line: usize, heading: f64| -> Result<(), VesselError> {
        if frequencies.is_empty() {
            *frequencies = std::mem::take(block);
        } else if *block != *frequencies {
            let message = format!("heading {heading}° has frequencies {} where the first heading has {}", list(block), list(frequencies));
            return Err(error(line, message));
        }
        block.clear();
        Ok(())
    };
    let mut last_line = 1;
    loop {
        match records.read() {
            Ok(true) => {}
            Ok(false) => break,
            Err(e) => return Err(error(records.line() as usize, e.to_string())),
        }
        let line = records.line() as usize;
        last_line = line;
        if records.len() != header.len() {
            return Err(error(line, format!("{} fields where the header has {}", records.len(), header.len())));
        }
        let number = |column: usize| -> Result<f64, VesselError> {
            let name = &expected[column];
            let text = field(records.get(index[column]).unwrap_or(b""));
            match text.parse::<f64>() {
                Ok(x) if x.is_finite() => Ok(x),
                _ => Err(error(line, format!("column `{name}`: `{text}` is not a finite number"))),
            }
        };
        let (omega, heading) = (number(0)?, number(1)?);
        if omega <= 0.0 {
            return Err(error(line, format!("column `omega`: {omega} rad/s: frequencies must be positive")));
        }
        let inside = match symmetry {
            HeadingSymmetry::None => (0.0..360.0).contains(&heading),
            HeadingSymmetry::PortStarboard => (0.0..=180.0).contains(&heading),
        };
        if !inside {
            let range = if symmetry == HeadingSymmetry::None { "[0, 360)" } else { "[0, 180] (the vessel declares port–starboard symmetry)" };
            return Err(error(line, format!("column `heading_deg`: {heading}° is outside {range}")));
        }
        match headings.last() {
            Some(&last) if heading == last => {
                if block.last().is_some_and(|&w| omega <= w) {
                    return Err(error(line, format!("frequency {omega} rad/s after {} rad/s at heading {heading}°: frequencies must increase within a heading", block.last().unwrap())));
                }
            }
            Some(&last) if heading < last => {
                return Err(error(line, format!("heading {heading}° after {last}°: headings must increase from block to block")));
            }
            Some(&last) => finish_block(&mut block, &mut frequencies, line, last)?,
            None => {}
        }
        if headings.last() != Some(&heading) {
            headings.push(heading);
        }
        block.push(omega);
        let mut h = [Complex64::new(0.0, 0.0); 6];
        for (k, value) in h.iter_mut().enumerate() {
            *value = Complex64::new(number(2 + 2 * k)?, number(3 + 2 * k)?);
        }
        values.push(h);
    }
    let Some(&last) = headings.last() else { return Err(error(1, "the RAO table has no rows".to_owned())) };
    finish_block(&mut block, &mut frequencies, last_line, last)?;
    RaoTable::new(frequencies, &headings, values, symmetry).map_err(|e| error(0, e.0))
}

/// Numbers for a message, shortened past eight.
fn list(values: &[f64]) -> String {
    let shown: Vec<String> = values.iter().take(8).map(|v| v.to_string()).collect();
    let more = if values.len() > 8 { format!(", … ({} in all)", values.len()) } else { String::new() };
    format!("[{}{more}]", shown.join(", "))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(rows: &[&str]) -> Result<RaoTable, VesselError> {
        let mut text = format!("omega,heading_deg,{}\n", rao_columns().join(","));
        for row in rows {
            text.push_str(row);
            text.push('\n');
        }
        read_rao_table("t.csv", &text, HeadingSymmetry::PortStarboard)
    }

    const ZEROS: &str = "0,0,1,0,0,0,0,0,0,0,0,0";

    #[test]
    fn a_grid_reads_and_bad_rows_are_named() {
        // Headings at most 90° apart round the circle (mirrored ones included).
        let good = [
            &format!("0.2,0,{ZEROS}"),
            &format!("0.4,0,{ZEROS}"),
            &format!("0.2,90,{ZEROS}"),
            &format!("0.4,90,{ZEROS}"),
            &format!("0.2,180,{ZEROS}"),
            &format!("0.4,180,{ZEROS}"),
        ];
        let t = table(&good.map(String::as_str)).unwrap();
        assert_eq!(t.frequencies(), [0.2, 0.4]);
        let error = |rows: &[String]| table(&rows.iter().map(String::as_str).collect::<Vec<_>>()).unwrap_err().to_string();
        assert!(error(&[format!("0.4,0,{ZEROS}"), format!("0.2,0,{ZEROS}")]).starts_with("t.csv:3: frequency 0.2 rad/s after 0.4 rad/s"));
        assert!(error(&[format!("0.2,90,{ZEROS}"), format!("0.2,0,{ZEROS}")]).starts_with("t.csv:3: heading 0° after 90°"));
        let missing = error(&[format!("0.2,0,{ZEROS}"), format!("0.4,0,{ZEROS}"), format!("0.2,180,{ZEROS}")]);
        assert!(missing.starts_with("t.csv:4: heading 180° has frequencies [0.2] where the first heading has [0.2, 0.4]"), "{missing}");
        assert!(error(&[format!("0.2,0,{}", ZEROS.replacen('1', "NaN", 1))]).starts_with("t.csv:2: column `sway_re`: `NaN` is not a finite number"));
        assert!(error(&[format!("-0.2,0,{ZEROS}")]).contains("frequencies must be positive"));
        assert!(error(&[format!("0.2,200,{ZEROS}")]).starts_with("t.csv:2: column `heading_deg`: 200° is outside [0, 180]"));
        let no_yaw = read_rao_table("t.csv", "omega,heading_deg,surge_re\n", HeadingSymmetry::None).unwrap_err();
        assert!(no_yaw.to_string().starts_with("t.csv:1: column `surge_im` is missing"), "{no_yaw}");
        let short = error(&[format!("0.2,0,{ZEROS}"), "0.4,0,0".to_owned()]);
        assert!(short.starts_with("t.csv:3: 3 fields where the header has 14"), "{short}");
    }

    #[test]
    fn spaces_around_fields_windows_line_ends_and_empty_lines_read_as_before() {
        // Spaces around names and numbers are trimmed; a row's line is the one it is on.
        let header = format!(" omega , heading_deg , {}\r\n", rao_columns().join(" , "));
        let text = format!("{header}0.2, 0 ,{ZEROS}\r\n\r\n 0.4 ,0,{ZEROS}\r\n0.2,90,{ZEROS}\r\n0.4, 90,{ZEROS}\r\n0.2,180 ,{ZEROS}\r\n0.4,180,{ZEROS} \r\n");
        let t = read_rao_table("t.csv", &text, HeadingSymmetry::PortStarboard).unwrap();
        assert_eq!(t.frequencies(), [0.2, 0.4]);
        let bad = format!("{header}0.2,0,{ZEROS}\r\n\r\n0.1,0,{ZEROS}\r\n");
        let error = read_rao_table("t.csv", &bad, HeadingSymmetry::PortStarboard).unwrap_err().to_string();
        assert!(error.starts_with("t.csv:4: frequency 0.1 rad/s after 0.2 rad/s"), "{error}");
    }
}
