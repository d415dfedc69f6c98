//! The records of a CSV text as the csv crate reads them with its defaults — fields between
//! commas, `"` quoting (`""` a quote inside), a record ended by `\r`, `\n` or `\r\n`, empty lines
//! skipped, a UTF-8 byte order mark at the start dropped — read a line at a time, and quickly
//! for the plain lines a table of numbers has.
//!
//! A line with no quote, and no carriage return but one before its line feed, is split at its
//! commas (found many bytes a step); any other line, with the lines a quoted field runs on to,
//! goes through csv_core's parser, whose state machine takes every byte in turn (when measured,
//! on 12-22, about 13 instructions a byte: a third of `gangway solve`'s reading of a row). Each
//! record knows the line it starts on: the csv crate's position is where the record before it
//! ended, a line early after `\r\n` and short of any empty lines between. It depends on nothing
//! else in the crate, so every layer reading CSV may use it (states, duty series, RAO tables).
//!
//! Where it differs from the csv crate, it is in the input's delivery, not its text: a byte
//! order mark is dropped even when the first read brings only part of it, a read interrupted by
//! a signal is retried, and after an input error there are no more records (the csv crate's
//! reader ends there too).

mod line_scan;

use std::io::{self, BufRead};

use csv_core::ReadRecordResult;

/// Reads up to and including the next line feed (or to the end of the input) onto `line`:
/// `BufRead::read_until(b'\n', line)`, with each buffer's line feed found by the memchr crate
/// (many bytes a step, by the processor's widest vectors) where the standard library's searches
/// a word at a time: that search was 470 instructions a row of `gangway solve`'s states, and
/// the whole run is now about 300 a row (1.6 %) fewer. A
/// read interrupted by a signal is retried; an error comes after the bytes read before it, which
/// stay on `line`. The number of bytes read, 0 at the end of the input.
fn read_line(input: &mut impl BufRead, line: &mut Vec<u8>) -> io::Result<usize> {
    let mut read = 0;
    loop {
        let available = match input.fill_buf() {
            Ok(available) => available,
            Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(e),
        };
        let (used, ended) = match memchr::memchr(b'\n', available) {
            Some(end) => (end + 1, true),
            None => (available.len(), available.is_empty()),
        };
        line.extend_from_slice(&available[..used]);
        input.consume(used);
        read += used;
        if ended {
            return Ok(read);
        }
    }
}

/// A UTF-8 byte order mark.
const BYTE_ORDER_MARK: &[u8] = b"\xEF\xBB\xBF";

/// Reads records one at a time from a buffered text ([`CsvRecords::read`]).
pub struct CsvRecords<R> {
    input: R,
    /// The line being read, its line feed kept, and how much of it the records before used.
    line: Vec<u8>,
    used: usize,
    /// The number of the line in `line` (1 first; 0 before the first is read).
    line_number: u64,
    /// The current record: where each field is in `line` (a plain line's) or in the parser's
    /// output (`parsed`), which one it is, and its first line.
    fields: Vec<(usize, usize)>,
    from_parser: bool,
    record_line: u64,
    /// Every byte of the record read is ASCII (known for a plain line, which is scanned whole;
    /// not claimed for a parsed one).
    ascii: bool,
    /// csv_core's parser for the lines that are not plain, the room it writes fields into (its
    /// length is the room: it only grows) and where it writes their ends.
    parser: csv_core::Reader,
    parsed: Vec<u8>,
    parser_ends: Vec<usize>,
    /// An input error ended the reading.
    failed: bool,
}

impl<R: BufRead> CsvRecords<R> {
    pub fn new(input: R) -> CsvRecords<R> {
        let mut parser = csv_core::Reader::new();
        // A line feed first, which it skips as an empty line: a parser that has read something
        // drops no byte order mark later in the text, as the csv crate's single parser does not.
        let _ = parser.read_record(b"\n", &mut [0; 1], &mut [0; 1]);
        CsvRecords {
            input,
            line: Vec::new(),
            used: 0,
            line_number: 0,
            fields: Vec::new(),
            from_parser: false,
            record_line: 0,
            ascii: false,
            parser,
            parsed: vec![0; 256],
            parser_ends: vec![0; 64],
            failed: false,
        }
    }

    /// Reads the next record: `false` at the end of the text, an input error as it came (and
    /// `false` from then on). Unless a record was read, the record has no fields.
    pub fn read(&mut self) -> io::Result<bool> {
        if self.failed {
            self.fields.clear();
            self.ascii = false;
            return Ok(false);
        }
        let read = self.read_next();
        self.failed = read.is_err();
        if !matches!(read, Ok(true)) {
            self.fields.clear();
            self.ascii = false;
        }
        read
    }

    /// [`CsvRecords::read`] before an error.
    fn read_next(&mut self) -> io::Result<bool> {
        loop {
            if self.used == self.line.len() && !self.next_line()? {
                return Ok(false);
            }
            // Line ends before a record are empty lines: skipped.
            let rest = &self.line[self.used..];
            let ends = rest.iter().take_while(|b| matches!(b, b'\n' | b'\r')).count();
            self.used += ends;
            if self.used == self.line.len() {
                continue;
            }
            self.record_line = self.line_number;
            let rest = &self.line[self.used..];
            let body = rest.strip_suffix(b"\n").map_or(rest, |body| body.strip_suffix(b"\r").unwrap_or(body));
            // The fields of a plain line stay in `line`, which the next read replaces.
            self.fields.clear();
            match line_scan::plain_fields(body, self.used, &mut self.fields) {
                Some(ascii) => {
                    self.from_parser = false;
                    self.ascii = ascii;
                    self.used = self.line.len();
                    return Ok(true);
                }
                None => return self.read_by_parser(),
            }
        }
    }

    /// The number of fields of the record read.
    pub fn len(&self) -> usize {
        self.fields.len()
    }

    /// Field `k` of the record read (from 0), or `None` beyond its last.
    pub fn get(&self, k: usize) -> Option<&[u8]> {
        let text = self.record_text();
        self.fields.get(k).map(|&(start, end)| &text[start..end])
    }

    /// The text the fields of the record read are in, and each field's range in it: for a plain
    /// line the line itself (commas between the fields), for another the parser's output.
    pub fn fields_in(&self) -> (&[u8], &[(usize, usize)]) {
        (self.record_text(), &self.fields)
    }

    /// Whether every byte of the record read is known to be ASCII: found so for a plain line,
    /// which is scanned whole; never claimed for a record the parser read.
    pub fn is_ascii(&self) -> bool {
        self.ascii
    }

    /// The fields of the record read, in order.
    pub fn iter(&self) -> impl Iterator<Item = &[u8]> {
        let text = self.record_text();
        self.fields.iter().map(move |&(start, end)| &text[start..end])
    }

    /// The text the fields of the record read are in.
    fn record_text(&self) -> &[u8] {
        if self.from_parser { &self.parsed } else { &self.line }
    }

    /// Reads the first record as the column names, each without the whitespace around it (text
    /// not UTF-8 shown with replacement characters): none when the text is empty.
    /// A header that is not text (bytes that are not UTF-8, control characters: a binary file
    /// given as CSV) is refused, rather than quoted back as a column name.
    pub fn read_header(&mut self) -> io::Result<Vec<String>> {
        let named = self.read()?;
        if !named {
            return Ok(Vec::new());
        }
        let mut names = Vec::with_capacity(self.len());
        for (k, name) in self.iter().enumerate() {
            let text = std::str::from_utf8(name).ok().filter(|t| !t.chars().any(|c| c.is_control() && c != '\t'));
            let Some(text) = text else {
                let message = format!("line 1 is not a CSV header: column {} holds bytes that are not text (is this a CSV file?)", k + 1);
                return Err(io::Error::new(io::ErrorKind::InvalidData, message));
            };
            names.push(text.trim().to_owned());
        }
        Ok(names)
    }

    /// The line the record read starts on (1 first).
    pub fn line(&self) -> u64 {
        self.record_line
    }

    /// Reads the next line into `line` (a byte order mark dropped from the first): `false` at
    /// the end of the text.
    fn next_line(&mut self) -> io::Result<bool> {
        self.line.clear();
        self.used = 0;
        if read_line(&mut self.input, &mut self.line)? == 0 {
            return Ok(false);
        }
        self.line_number += 1;
        if self.line_number == 1 && self.line.starts_with(BYTE_ORDER_MARK) {
            self.used = BYTE_ORDER_MARK.len();
        }
        Ok(true)
    }

    /// Reads the record that starts at `used` through csv_core's parser, with as many lines as
    /// it takes (a quoted field may hold line ends), up to the end of the text.
    fn read_by_parser(&mut self) -> io::Result<bool> {
        let (mut written, mut ended) = (0, 0);
        loop {
            // An empty input is the end of the text to the parser: only given at the end.
            let input = &self.line[self.used..];
            let (result, read, more_written, more_ended) =
                self.parser.read_record(input, &mut self.parsed[written..], &mut self.parser_ends[ended..]);
            self.used += read;
            written += more_written;
            ended += more_ended;
            match result {
                ReadRecordResult::InputEmpty => {
                    self.next_line()?;
                }
                ReadRecordResult::OutputFull => {
                    let longer = 2 * self.parsed.len();
                    self.parsed.resize(longer, 0);
                }
                ReadRecordResult::OutputEndsFull => {
                    let longer = 2 * self.parser_ends.len();
                    self.parser_ends.resize(longer, 0);
                }
                ReadRecordResult::Record => {
                    self.from_parser = true;
                    self.ascii = false;
                    self.fields.clear();
                    let mut start = 0;
                    for &end in &self.parser_ends[..ended] {
                        self.fields.push((start, end));
                        start = end;
                    }
                    return Ok(true);
                }
                // Not reached: the parser is given a record's first byte (no line end), so it
                // ends a record before the end of the text.
                ReadRecordResult::End => return Ok(false),
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every record of `text` by [`CsvRecords`]: its fields and first line.
    fn records(text: &[u8]) -> Vec<(Vec<Vec<u8>>, u64)> {
        // A small buffer: lines are assembled from several of its reads.
        let mut records = CsvRecords::new(io::BufReader::with_capacity(7, text));
        let mut all = Vec::new();
        while records.read().unwrap() {
            assert_eq!(records.len(), records.iter().count());
            all.push((records.iter().map(<[u8]>::to_vec).collect(), records.line()));
        }
        all
    }

    /// Every record of `text` by the csv crate (no header, any number of fields).
    fn csv_crate_records(text: &[u8]) -> Vec<Vec<Vec<u8>>> {
        let mut reader = csv::ReaderBuilder::new().has_headers(false).flexible(true).from_reader(text);
        reader.byte_records().map(|record| record.unwrap().iter().map(<[u8]>::to_vec).collect()).collect()
    }

    #[test]
    fn random_texts_split_into_the_csv_crates_records() {
        // Texts of the bytes that matter (quotes, commas, both line ends, a byte order mark's
        // bytes, spaces) and a plain one: the same records, field for field, as the csv crate.
        let alphabet = b"1a,,\"\r\n \xEF\xBB\xBF";
        let mut state = 7u64;
        for case in 0..40_000 {
            state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
            let length = (state >> 33) as usize % 40;
            let mut text = Vec::with_capacity(length + 3);
            if case % 5 == 0 {
                text.extend_from_slice(BYTE_ORDER_MARK);
            }
            for _ in 0..length {
                state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
                text.push(alphabet[(state >> 33) as usize % alphabet.len()]);
            }
            let ours: Vec<_> = records(&text).into_iter().map(|(fields, _)| fields).collect();
            assert_eq!(ours, csv_crate_records(&text), "{:?}", String::from_utf8_lossy(&text));
        }
    }

    #[test]
    fn each_record_knows_the_line_it_starts_on() {
        let text = b"t,x\n1,2\n\n\n3,4\r\n5,6\r\n\"7\n8\",9\n10,\"11\"\r12,13\n14,15";
        let lines: Vec<u64> = records(text).into_iter().map(|(_, line)| line).collect();
        assert_eq!(lines, [1, 2, 5, 6, 7, 9, 9, 10]);
        let fields: Vec<Vec<Vec<u8>>> = records(text).into_iter().map(|(fields, _)| fields).collect();
        assert_eq!(fields, csv_crate_records(text));
        assert_eq!(records(b"\xEF\xBB\xBFt,x\n")[0].0, [b"t".to_vec(), b"x".to_vec()]);
        assert!(records(b"").is_empty() && records(b"\n\r\n\r").is_empty());
    }

    #[test]
    fn long_quoted_records_grow_the_parsers_room() {
        // Over 256 bytes and over 64 fields in quoted records, between plain lines.
        let long_field = "x".repeat(700);
        let many_fields: Vec<String> = (0..150).map(|k| format!("\"{k}\"")).collect();
        let text = format!("a,b\n\"{long_field}\",\"{long_field}\n\"\n{}\n1,2\n", many_fields.join(","));
        let ours: Vec<_> = records(text.as_bytes()).into_iter().map(|(fields, _)| fields).collect();
        assert_eq!(ours, csv_crate_records(text.as_bytes()));
        assert_eq!((ours[1][0].len(), ours[2].len()), (700, 150));
    }

    /// A reader that hands out `chunks` one per read, then fails with `error` if given.
    struct Chunks(Vec<&'static [u8]>, Option<&'static str>);

    impl io::Read for Chunks {
        fn read(&mut self, buffer: &mut [u8]) -> io::Result<usize> {
            if self.0.is_empty() {
                return match self.1.take() {
                    Some(message) => Err(io::Error::other(message)),
                    None => Ok(0),
                };
            }
            let chunk = self.0.remove(0);
            buffer[..chunk.len()].copy_from_slice(chunk);
            Ok(chunk.len())
        }
    }

    #[test]
    fn an_input_error_is_handed_on_and_ends_the_records() {
        // An error in the middle of a line: the part read before it is no record.
        let mut records = CsvRecords::new(io::BufReader::new(Chunks(vec![b"t,x\n1,2\n3,", b"4"], Some("the disk is gone"))));
        assert!(records.read().unwrap() && records.read().unwrap());
        assert_eq!(records.read().unwrap_err().to_string(), "the disk is gone");
        assert_eq!(records.len(), 0, "no record is left to read after the error");
        assert!(!records.read().unwrap());
    }

    /// A reader that hands out its text in pieces of the given lengths in turn, failing with
    /// `Interrupted` before every third piece, then with an error of its own at the end when
    /// `fails`.
    struct Pieces {
        text: Vec<u8>,
        lengths: Vec<usize>,
        reads: usize,
        fails: bool,
    }

    impl io::Read for Pieces {
        fn read(&mut self, buffer: &mut [u8]) -> io::Result<usize> {
            self.reads += 1;
            if self.reads % 3 == 0 {
                return Err(io::ErrorKind::Interrupted.into());
            }
            if self.text.is_empty() {
                return match std::mem::take(&mut self.fails) {
                    true => Err(io::Error::other("the disk is gone")),
                    false => Ok(0),
                };
            }
            let length = self.lengths[self.reads % self.lengths.len()].min(self.text.len()).min(buffer.len());
            buffer[..length].copy_from_slice(&self.text[..length]);
            self.text.drain(..length);
            Ok(length)
        }
    }

    #[test]
    fn lines_are_read_as_read_until_reads_them() {
        // Lines with and without a last line feed, empty lines, lines longer than the buffer,
        // delivered in pieces of every size with interruptions, with and without a final error:
        // the same lines, counts and error as `BufRead::read_until`.
        let texts: [&[u8]; 5] = [b"", b"\n", b"t,x\n1,2\n\n3,4", b"a\r\nbb\n\n\nccc\n", &[b'x'; 100]];
        for text in texts {
            for lengths in [vec![1], vec![2, 5], vec![7, 1, 3], vec![64]] {
                for fails in [false, true] {
                    for capacity in [1, 4, 1000] {
                        let pieces = || Pieces { text: text.to_vec(), lengths: lengths.clone(), reads: 0, fails };
                        let (mut ours, mut theirs) = (io::BufReader::with_capacity(capacity, pieces()), io::BufReader::with_capacity(capacity, pieces()));
                        loop {
                            let (mut our_line, mut their_line) = (Vec::new(), Vec::new());
                            let (our_read, their_read) = (read_line(&mut ours, &mut our_line), theirs.read_until(b'\n', &mut their_line));
                            assert_eq!(our_line, their_line);
                            match (our_read, their_read) {
                                (Ok(a), Ok(b)) if a == b && a > 0 => {}
                                (Ok(0), Ok(0)) => break,
                                (Err(a), Err(b)) if a.to_string() == b.to_string() => break,
                                (a, b) => panic!("{a:?} against {b:?} on {text:?} in pieces of {lengths:?}"),
                            }
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn a_byte_order_mark_delivered_in_parts_is_dropped() {
        let mut records = CsvRecords::new(io::BufReader::new(Chunks(vec![b"\xEF", b"\xBB\xBFt,x\n"], None)));
        assert!(records.read().unwrap());
        assert_eq!(records.iter().collect::<Vec<_>>(), [b"t", b"x"]);
    }

    #[test]
    fn a_record_is_ascii_when_its_plain_line_is() {
        // Plain and ASCII; plain with UTF-8 beyond ASCII; plain with bytes that are not UTF-8;
        // quoted (parsed), with and without such bytes; ASCII beyond the scan's first step.
        let text = b"1.5,x\n\xc3\xa9,2\n\xff,3\n\"4\",\xfe\n\"a\",5\n0123456789abcdef0123456789abcdef0123456789abcdef0123456789abcdef,1\n";
        let mut records = CsvRecords::new(io::BufReader::new(&text[..]));
        let mut ascii = Vec::new();
        while records.read().unwrap() {
            ascii.push(records.is_ascii());
        }
        assert_eq!(ascii, [true, false, false, false, false, true]);
    }
}
